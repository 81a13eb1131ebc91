//! The coupled step on the `advect` scene (a copper block and the air around it moving at
//! 10 m/s, 50^3 cells, 8000 points), and the cost the coupling adds to a fluid-only scene.
#[path = "common/advect_scene.rs"]
mod advect_scene;
use advect_scene::{advect_scene, ice};
use coupling::{Numerics, SimulationBuilder, TimeStepControl};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use grid::{Boundaries, BoundaryKind, Grid};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("coupled step");
    g.sample_size(10);
    // advect, 50^3 cells, a 10^3-cell block with 2^3 points per cell = 8000 points
    let sim = advect_scene(50, 10, 0);
    assert_eq!(sim.solids[0].body.points.len(), 8000);
    g.bench_function(
        "advect 50^3 cells 8000 points: one coupled step (fixed dt 1e-7)",
        |b| {
            b.iter_batched(
                || sim.clone(),
                |mut s| s.advance(1e-7).unwrap(),
                BatchSize::LargeInput,
            )
        },
    );
    g.bench_function(
        "advect 50^3 cells 8000 points: step_towards (dt choice, no snapshot)",
        |b| {
            b.iter_batched(
                || sim.clone(),
                |mut s| s.step_towards(1.0).map(|_| ()).unwrap(),
                BatchSize::LargeInput,
            )
        },
    );
    // fluid only: the ice crate alone against the same solver through the coupling
    let grid = Grid::from_spacing([0.0; 3], [0.01; 3], [50, 50, 50]).unwrap();
    let alone = ice(&grid, &vec![0.0; grid.num_cells()], [10.0, 0.0, 0.0]);
    g.bench_function("fluid only 50^3: ice alone (stable_dt + step)", |b| {
        b.iter_batched(
            || alone.clone(),
            |mut s| {
                let dt = s.stable_dt().unwrap();
                s.step(dt, &mut []).unwrap();
            },
            BatchSize::LargeInput,
        )
    });
    for retries in [0usize, 4] {
        let sim = SimulationBuilder::new(grid, Boundaries::uniform(BoundaryKind::Outflow))
            .ice(alone.clone())
            .numerics(Numerics {
                time_step: TimeStepControl {
                    max_retries: retries,
                    ..TimeStepControl::default()
                },
                ..Numerics::default()
            })
            .build()
            .unwrap();
        g.bench_function(
            format!("fluid only 50^3: through the coupling (step_towards, max_retries {retries})"),
            |b| {
                b.iter_batched(
                    || sim.clone(),
                    |mut s| s.step_towards(1.0).map(|_| ()).unwrap(),
                    BatchSize::LargeInput,
                )
            },
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
