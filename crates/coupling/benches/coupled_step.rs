//! The coupled step on the `advect` scene (a copper block and the air around it moving at
//! 10 m/s, 50^3 cells, 8000 points), and the cost the coupling adds to a fluid-only scene.
#[path = "common/advect_scene.rs"]
mod advect_scene;
#[path = "common/compressed_block.rs"]
mod compressed_block;
use advect_scene::{advect_scene, ice};
use compressed_block::compressed_copper_block;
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
    // fluid only: the ice crate alone against the same solver through the coupling, each
    // stepping on as in a run (buffers warm, no clone per step)
    let grid = Grid::from_spacing([0.0; 3], [0.01; 3], [50, 50, 50]).unwrap();
    let alone = ice(&grid, &vec![0.0; grid.num_cells()], [10.0, 0.0, 0.0]);
    let mut s = alone.clone();
    g.bench_function("fluid only 50^3: ice alone (stable_dt + step)", |b| {
        b.iter(|| {
            let dt = s.stable_dt().unwrap();
            s.step(dt, &mut []).unwrap();
        })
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
        let mut s = sim;
        g.bench_function(
            format!("fluid only 50^3: through the coupling (step_towards, max_retries {retries})"),
            |b| b.iter(|| s.step_towards(1.0).map(|_| ()).unwrap()),
        );
    }
    // solid only: the mpm crate alone against the same body through the coupling
    let grid = Grid::from_spacing([0.0; 3], [0.01; 3], [30, 30, 30]).unwrap();
    let body = compressed_copper_block(&grid);
    let eos = body.model.solid_eos(8930.0, 0.0).unwrap();
    let mut alone = body.clone();
    let cfl = Numerics::default().solid_cfl;
    g.bench_function(
        "solid only, 64 000 points: mpm alone (stable_time_step + step)",
        |b| {
            b.iter(|| {
                let dt = alone.stable_time_step(cfl);
                alone.step(dt, [0.0; 3]).unwrap();
            })
        },
    );
    for retries in [0usize, 4] {
        let mut s = SimulationBuilder::new(grid, Boundaries::uniform(BoundaryKind::Outflow))
            .solid("copper", body.clone(), eos)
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
            format!(
                "solid only, 64 000 points: through the coupling (step_towards, max_retries {retries})"
            ),
            |b| b.iter(|| s.step_towards(1.0).map(|_| ()).unwrap()),
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
