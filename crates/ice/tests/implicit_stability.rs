//! Stability of the implicit formulation at its advective step where a trace of air sits in a
//! stiff material (the mixture compressibility is then dominated by the trace, and changes by
//! orders of magnitude with the pressure): a weak pressure pulse in a slow or fast flow must
//! not grow.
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

/// Slow flow (1 m/s: thousands of acoustic steps per step) and fast flow (a tenth of the pure
/// material's sound speed: about ten acoustic steps per step, where the waves are damped
/// least). With 0.1% air the mixture (Wood) sound speed is far below the stiff material's
/// (133 m/s in the steel-like one), so the fast pulse is carried along supersonically and
/// decays only slowly (1.0e-2 to 0.75e-2 over 40 steps), but it never grows.
fn report(cells: [usize; 3], steps: usize) {
    let cases = [
        ("water", water(), 1000.0, 150.0),
        ("steel-like", steel_like(), 8000.0, 400.0),
    ];
    for (name, eos, rho, fast) in cases {
        for u in [1.0, fast] {
            for air in [1e-3, 1e-6] {
                let (worst, end, ratio, finite) = pulse(cells, eos, rho, air, u, 0.01, steps);
                println!(
                    "verify: ice implicit stability {name} with air fraction {air:.0e} {cells:?}, u = {u} m/s, 1% pulse, {steps} steps (mean dt / acoustic dt {ratio:.1}): largest |p - p0|/p0 after step 1 = {worst:.2e}, at the end {end:.2e}"
                );
                // The implicit step damps acoustic waves: the pulse (1%) must not grow (5%
                // margin: the supersonically carried pulse keeps 0.997% after its first step).
                assert!(finite, "{name} {air}: not finite");
                assert!(
                    worst < 0.0105,
                    "{name} {air} u = {u}: pulse grew to {worst:e}"
                );
            }
        }
    }
}

/// A water drop holding 0.1% air and 0.1% helium, a helium bubble holding 0.1% water and
/// air, in air holding 0.1% of each, all at 1e5 Pa moving at 1 m/s through a closed box
/// (walls): the advective step is about 1000 acoustic steps in the water. Returns (largest
/// relative pressure deviation, mean dt / acoustic dt).
fn three_materials(n: usize, steps: usize) -> (f64, f64) {
    let grid = Grid::new([0.0; 3], [1.0; 3], [n; 3]).unwrap();
    let mats = vec![
        FluidMaterial::new("water", water()),
        FluidMaterial::new("air", ideal(1.4)),
        FluidMaterial::new("helium", ideal(1.67)),
    ];
    let cfg = IceConfig {
        pressure: PressureFormulation::implicit(),
        ..config_second()
    };
    let mut s = IceSolver::new(&grid, Boundaries::uniform(BoundaryKind::Wall), mats, cfg).unwrap();
    s.initialize(|x| {
        let r = ((x[0] - 0.3).powi(2) + (x[1] - 0.4).powi(2) + (x[2] - 0.5).powi(2)).sqrt();
        let rh = ((x[0] - 0.7).powi(2) + (x[1] - 0.6).powi(2) + (x[2] - 0.5).powi(2)).sqrt();
        let fw: f64 = if r < 0.25 { 0.998 } else { 0.001 };
        let fh: f64 = if rh < 0.2 && r >= 0.25 { 0.998 } else { 0.001 };
        let m = |f: f64, rho: f64| MaterialInit {
            volume_fraction: f,
            density: rho,
            velocity: [1.0, 0.0, 0.0],
        };
        CellInit {
            pressure: P0,
            materials: vec![m(fw, 1000.0), m(1.0 - fw - fh, 1.2), m(fh, 0.17)],
        }
    })
    .unwrap();
    let nc = s.layout().num_cells();
    let (mut worst, mut ratio) = (0.0f64, 0.0);
    for _ in 0..steps {
        let acoustic = s.dt_limits().unwrap().acoustic;
        let dt = s.stable_dt().unwrap();
        s.step_eulerian(dt).unwrap();
        ratio += dt / acoustic;
        for c in 0..nc {
            let d = ((s.pressure(c) - P0) / P0).abs();
            worst = worst.max(if d.is_finite() { d } else { f64::INFINITY });
        }
    }
    (worst, ratio / steps as f64)
}

fn three_materials_report(n: usize, steps: usize) {
    let (worst, ratio) = three_materials(n, steps);
    println!(
        "verify: ice implicit stability three materials with traces, closed box {n}^3, u = 1 m/s, {steps} steps (mean dt / acoustic dt {ratio:.0}): largest |p - p0|/p0 = {worst:.2e}"
    );
    // The walls stop the air flowing into them (rho c u about 400 Pa = 4e-3 p0; the drop and
    // the bubble stay clear of the walls). The bound is that hammer with a margin: a growing
    // mode would exceed it.
    assert!(worst < 1e-2, "pressure deviation grew to {worst:e}");
}

#[test]
fn trace_air_in_stiff_material_stays_stable() {
    report([100, 1, 1], 40);
    three_materials_report(12, 10);
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn stability_trace_air_in_stiff_material() {
    report([400, 1, 1], 400);
    report([32, 32, 32], 40);
    three_materials_report(32, 60);
}
