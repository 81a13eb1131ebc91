//! Stability of the implicit formulation at its advective step where a trace of air sits in a
//! stiff material (the mixture compressibility is then dominated by the trace, and changes by
//! orders of magnitude with the pressure): a weak pressure pulse in a slow flow must not grow.
mod common;
use common::*;
use constitutive::Eos;
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit, PressureFormulation};

const P0: f64 = 1e5;

/// A stiff material holding `air` volume fraction of air everywhere, flowing at `u` through
/// an open tube (or a box of `cells`), with a Gaussian pressure pulse of relative amplitude
/// `amp` at the centre. Runs `steps` implicit steps at the advective step. Returns (largest
/// relative pressure deviation over the run after the first step, the same at the end, mean
/// dt / acoustic dt, all finite).
fn pulse(
    cells: [usize; 3],
    stiff: Eos,
    rho_s: f64,
    air: f64,
    u: f64,
    amp: f64,
    steps: usize,
) -> (f64, f64, f64, bool) {
    let grid = Grid::new([0.0; 3], [1.0, 1.0, 1.0], cells).unwrap();
    let mats = vec![
        FluidMaterial::new("stiff", stiff),
        FluidMaterial::new("air", ideal(1.4)),
    ];
    let cfg = IceConfig {
        pressure: PressureFormulation::implicit(),
        ..config_second()
    };
    let mut s =
        IceSolver::new(&grid, Boundaries::uniform(BoundaryKind::Outflow), mats, cfg).unwrap();
    let active: Vec<usize> = (0..3).filter(|&a| cells[a] > 1).collect();
    s.initialize(|x| {
        let r2: f64 = active.iter().map(|&a| (x[a] - 0.5).powi(2)).sum();
        let p = P0 * (1.0 + amp * (-r2 / 0.01).exp());
        CellInit {
            pressure: p,
            materials: vec![
                MaterialInit {
                    volume_fraction: 1.0 - air,
                    density: rho_s,
                    velocity: [u, 0.0, 0.0],
                },
                MaterialInit {
                    volume_fraction: air,
                    density: 1.2 * p / P0,
                    velocity: [u, 0.0, 0.0],
                },
            ],
        }
    })
    .unwrap();
    let nc = s.layout().num_cells();
    let dev = |s: &IceSolver| {
        (0..nc)
            .map(|c| ((s.pressure(c) - P0) / P0).abs())
            .fold(0.0, f64::max)
    };
    let (mut worst, mut ratio, mut finite) = (0.0f64, 0.0, true);
    for step in 0..steps {
        let acoustic = s.dt_limits().unwrap().acoustic;
        let dt = s.stable_dt().unwrap();
        s.step_eulerian(dt).unwrap();
        ratio += dt / acoustic;
        let d = dev(&s);
        finite &= d.is_finite();
        if step > 0 {
            worst = worst.max(d);
        }
    }
    (worst, dev(&s), ratio / steps as f64, finite)
}

fn water() -> Eos {
    stiffened(4.4, 6e8)
}

fn steel_like() -> Eos {
    stiffened(4.22, 3.2e10)
}

fn report(cells: [usize; 3], steps: usize) {
    for (name, eos, rho) in [
        ("water", water(), 1000.0),
        ("steel-like", steel_like(), 8000.0),
    ] {
        for air in [1e-3, 1e-6] {
            let (worst, end, ratio, finite) = pulse(cells, eos, rho, air, 1.0, 0.01, steps);
            println!(
                "verify: ice implicit stability {name} with air fraction {air:.0e} {cells:?}, u = 1 m/s, 1% pulse, {steps} steps (mean dt / acoustic dt {ratio:.0}): largest |p - p0|/p0 after step 1 = {worst:.2e}, at the end {end:.2e}"
            );
            // The implicit step damps acoustic waves: the pulse (1%) must not grow.
            assert!(finite, "{name} {air}: not finite");
            assert!(worst < 0.01, "{name} {air}: pulse grew to {worst:e}");
        }
    }
}

#[test]
fn trace_air_in_stiff_material_stays_stable() {
    report([100, 1, 1], 40);
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn stability_trace_air_in_stiff_material() {
    report([400, 1, 1], 400);
    report([32, 32, 32], 40);
}
