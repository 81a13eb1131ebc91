//! Times single-stage steps through the coupling against the crate's own, interleaved step by
//! step so that both see the same machine load:
//! `cargo run --release -p coupling --example single_stage_overhead -- [fluid|solid] [steps] [max_retries]`.
//! Fluid: 50^3 cells of air at 10 m/s with a 1% pressure wave (`ice` alone). Solid: a copper
//! block of 64 000 points under compression (`mpm` alone). The states are compared at the end.
use constitutive::{Eos, IdealGas};
use coupling::{Numerics, SimulationBuilder, TimeStepControl};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit, MomentumExchange};
use std::time::Instant;
#[path = "../benches/common/compressed_block.rs"]
mod compressed_block;
use compressed_block::compressed_copper_block;

fn main() {
    let arg = |i: usize| std::env::args().nth(i);
    let case = arg(1).unwrap_or_else(|| "fluid".into());
    let steps: usize = arg(2).and_then(|s| s.parse().ok()).unwrap_or(40);
    let max_retries: usize = arg(3).and_then(|s| s.parse().ok()).unwrap_or(4);
    let numerics = Numerics {
        time_step: TimeStepControl {
            max_retries,
            ..TimeStepControl::default()
        },
        ..Numerics::default()
    };
    let b = Boundaries::uniform(BoundaryKind::Outflow);
    let grid;
    let mut alone_step: Box<dyn FnMut()>;
    let mut sim;
    let alone_state: Box<dyn Fn() -> String>;
    match case.as_str() {
        "fluid" => {
            grid = Grid::from_spacing([0.0; 3], [0.01; 3], [50, 50, 50]).unwrap();
            let config = IceConfig {
                thermal: false,
                exchange: MomentumExchange::Infinite,
                ..IceConfig::default()
            };
            let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, 101325.0));
            let mut ice =
                IceSolver::new(&grid, b, vec![FluidMaterial::new("air", air)], config).unwrap();
            ice.initialize(|x| CellInit {
                pressure: 101325.0 * (1.0 + 0.01 * (x[0] * 20.0).sin()),
                materials: vec![MaterialInit {
                    volume_fraction: 1.0,
                    density: 1.2,
                    velocity: [10.0, 0.0, 0.0],
                }],
            })
            .unwrap();
            sim = SimulationBuilder::new(grid, b)
                .ice(ice.clone())
                .numerics(numerics)
                .build()
                .unwrap();
            let alone = std::rc::Rc::new(std::cell::RefCell::new(ice));
            let a = alone.clone();
            alone_step = Box::new(move || {
                let mut s = a.borrow_mut();
                let dt = s.stable_dt().unwrap();
                s.step(dt, &mut []).unwrap();
            });
            alone_state = Box::new(move || format!("{:?}", alone.borrow().state));
        }
        "solid" => {
            grid = Grid::from_spacing([0.0; 3], [0.01; 3], [30, 30, 30]).unwrap();
            let body = compressed_copper_block(&grid);
            let eos = body.model.solid_eos(8930.0, 0.0).unwrap();
            sim = SimulationBuilder::new(grid, b)
                .solid("copper", body.clone(), eos)
                .numerics(numerics)
                .build()
                .unwrap();
            let cfl = numerics.solid_cfl;
            let alone = std::rc::Rc::new(std::cell::RefCell::new(body));
            let a = alone.clone();
            alone_step = Box::new(move || {
                let mut s = a.borrow_mut();
                let dt = s.stable_time_step(cfl);
                s.step(dt, [0.0; 3]).unwrap();
            });
            alone_state = Box::new(move || format!("{:?}", alone.borrow().points));
        }
        other => {
            eprintln!("unknown case '{other}': fluid or solid");
            std::process::exit(2);
        }
    }
    let (mut ta, mut tc) = (0.0, 0.0);
    for _ in 0..steps {
        let t0 = Instant::now();
        alone_step();
        ta += t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        sim.step_towards(1.0).unwrap();
        tc += t0.elapsed().as_secs_f64();
    }
    let coupled = match case.as_str() {
        "fluid" => format!("{:?}", sim.ice.as_ref().unwrap().state),
        _ => format!("{:?}", sim.solids[0].body.points),
    };
    assert!(coupled == alone_state(), "the states differ");
    println!(
        "{case} only, {steps} steps, max_retries {max_retries}: alone {:.2} ms/step, through the \
         coupling {:.2} ms/step ({:+.1}%), states identical",
        1e3 * ta / steps as f64,
        1e3 * tc / steps as f64,
        100.0 * (tc / ta - 1.0)
    );
    for (stage, t) in &sim.stage_seconds().entries {
        println!(
            "  through the coupling, {stage}: {:.2} ms/step",
            1e3 * t / steps as f64
        );
    }
}
