//! Times a fluid-only step through the coupling against the ice crate alone, interleaved so
//! that both see the same machine load: `cargo run --release -p coupling --example fluid_only_overhead`.
use constitutive::{Eos, IdealGas};
use coupling::SimulationBuilder;
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit, MomentumExchange};
use std::time::Instant;

fn main() {
    let n = 50;
    let grid = Grid::from_spacing([0.0; 3], [0.01; 3], [n, n, n]).unwrap();
    let config = IceConfig {
        thermal: false,
        exchange: MomentumExchange::Infinite,
        ..IceConfig::default()
    };
    let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, 101325.0));
    let b = Boundaries::uniform(BoundaryKind::Outflow);
    let mut alone = IceSolver::new(&grid, b, vec![FluidMaterial::new("air", air)], config).unwrap();
    alone
        .initialize(|x| CellInit {
            pressure: 101325.0 * (1.0 + 0.01 * (x[0] * 20.0).sin()),
            materials: vec![MaterialInit {
                volume_fraction: 1.0,
                density: 1.2,
                velocity: [10.0, 0.0, 0.0],
            }],
        })
        .unwrap();
    let mut sim = SimulationBuilder::new(grid, b)
        .ice(alone.clone())
        .build()
        .unwrap();
    let (mut ta, mut tc) = (0.0, 0.0);
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10);
    let order = std::env::args().nth(2).unwrap_or_default();
    let mut step_alone = |ta: &mut f64| {
        let t0 = Instant::now();
        let dt = alone.stable_dt().unwrap();
        alone.step(dt, &mut []).unwrap();
        *ta += t0.elapsed().as_secs_f64();
    };
    let mut step_coupled = |tc: &mut f64| {
        let t0 = Instant::now();
        sim.step_towards(1.0).unwrap();
        *tc += t0.elapsed().as_secs_f64();
    };
    if order == "alone-first" {
        for _ in 0..steps {
            step_alone(&mut ta);
        }
        for _ in 0..steps {
            step_coupled(&mut tc);
        }
    } else if order == "coupled-first" {
        for _ in 0..steps {
            step_coupled(&mut tc);
        }
        for _ in 0..steps {
            step_alone(&mut ta);
        }
    } else {
        for _ in 0..steps {
            step_alone(&mut ta);
            step_coupled(&mut tc);
        }
    }
    assert_eq!(&sim.ice.as_ref().unwrap().state, &alone.state);
    for (stage, t) in &sim.stage_seconds().entries {
        println!(
            "  through the coupling, {stage}: {:.2} ms/step",
            1e3 * t / steps as f64
        );
    }
    println!(
        "fluid only {n}^3: ice alone {:.1} ms/step, through the coupling {:.1} ms/step ({:+.1}%), states identical",
        1e3 * ta / steps as f64,
        1e3 * tc / steps as f64,
        100.0 * (tc / ta - 1.0)
    );
}
