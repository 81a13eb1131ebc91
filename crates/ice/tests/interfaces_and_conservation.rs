//! Verification 4 (Abgrall's interface condition) and 8 (conservation, thread independence).
mod common;
use common::*;
use constitutive::{Closure, Eos, IdealGas, StiffenedGas};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{
    AdvectionOrder, CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit, MomentumExchange,
    PressureFormulation,
};

/// A slab of `heavy` (density `rho_h`) on [0.1, 0.3] in air on [0, 2] (long enough that no
/// slab material reaches the open ends), all at p0 = 1e5 Pa moving at u0 = 100 m/s,
/// advected until it has moved 0.5 m. Returns (max relative pressure deviation,
/// max relative velocity deviation, relative change of the slab's mass).
fn abgrall(n: usize, heavy: Eos, rho_h: f64, air: Eos, config: IceConfig) -> (f64, f64, f64) {
    let (p0, u0) = (1e5, 100.0);
    let grid = Grid::new([0.0; 3], [2.0, 0.1, 0.1], [2 * n, 1, 1]).unwrap();
    let n = 2 * n;
    let mats = vec![
        FluidMaterial::new("slab", heavy),
        FluidMaterial::new("air", air),
    ];
    let mut s = IceSolver::new(
        &grid,
        Boundaries::uniform(BoundaryKind::Outflow),
        mats,
        config,
    )
    .unwrap();
    s.initialize(|x| {
        let inside = x[0] > 0.1 && x[0] < 0.3;
        let f = if inside { 1.0 } else { 0.0 };
        CellInit {
            pressure: p0,
            materials: vec![
                MaterialInit {
                    volume_fraction: f,
                    density: rho_h,
                    velocity: [u0, 0.0, 0.0],
                },
                MaterialInit {
                    volume_fraction: 1.0 - f,
                    density: 1.0,
                    velocity: [u0, 0.0, 0.0],
                },
            ],
        }
    })
    .unwrap();
    let m0 = s.total_mass(0);
    let t_end = 0.5 / u0;
    let (mut dp, mut du) = (0.0f64, 0.0f64);
    while s.state.time < t_end * (1.0 - 1e-12) {
        let dt = s.stable_dt().unwrap().min(t_end - s.state.time);
        s.step_eulerian(dt).unwrap();
        for c in 0..n {
            dp = dp.max(((s.pressure(c) - p0) / p0).abs());
            du = du.max(((s.velocity(c)[0] - u0) / u0).abs());
        }
    }
    // The slab has moved: its centre of mass is at 0.2 + 0.5.
    let xc: f64 = (0..n)
        .map(|c| s.state.mass[c * 2] * s.layout().center(c)[0])
        .sum::<f64>()
        / s.total_mass(0);
    assert!((xc - 0.7).abs() < 1.0 / n as f64, "slab centre at {xc}");
    (dp, du, (s.total_mass(0) - m0) / m0)
}

fn water() -> Eos {
    stiffened(4.4, 6e8)
}

/// Illustrative stiff dense material (steel-like density 8000 and sound speed about 4100 m/s).
fn steel_like() -> Eos {
    stiffened(4.22, 3.2e10)
}

/// Density ratios 1000 and 8000, with the water stiffness and with a steel-like stiffness
/// (rho c^2 = 1.35e11 Pa at p = 1e5 Pa, which amplifies density round-off by 1.35e6).
fn abgrall_report(n: usize, config: IceConfig, label: &str) {
    let cases = [
        ("water", water(), 1000.0, 1e-8),
        ("steel-density", water(), 8000.0, 1e-8),
        ("steel-like stiffness", steel_like(), 8000.0, 1e-8),
    ];
    for (name, eos, rho, tol) in cases {
        let (dp, du, dm) = abgrall(n, eos, rho, ideal(1.4), config.clone());
        println!(
            "verify: ice abgrall {name} slab (rho {rho}) in air {label} N={n}: max |dp|/p = {dp:.2e}, max |du|/u = {du:.2e}, slab mass change {dm:.1e}"
        );
        assert!(
            dp < tol && du < 1e-8,
            "{name}: pressure/velocity not uniform: {dp:e} {du:e}"
        );
        assert!(dm.abs() < 1e-13, "{name}: slab mass changed by {dm:e}");
    }
}

#[test]
fn abgrall_interface_condition_holds() {
    abgrall_report(50, config_second(), "explicit 2nd order");
    abgrall_report(50, implicit(), "implicit (advective step)");
    let (dp, du, dm) = abgrall(
        50,
        water(),
        1000.0,
        ideal(1.4),
        IceConfig {
            advection: AdvectionOrder::First,
            ..config_second()
        },
    );
    println!(
        "verify: ice abgrall water slab explicit 1st order N=50: max |dp|/p = {dp:.2e}, max |du|/u = {du:.2e}, slab mass change {dm:.1e}"
    );
    assert!(dp < 1e-8 && du < 1e-8 && dm.abs() < 1e-13);
}

#[test]
fn abgrall_interface_condition_holds_barotropic() {
    let water = Eos::StiffenedGas(
        StiffenedGas::new(
            4.4,
            6e8,
            4186.0,
            Closure::Isentrope {
                rho_ref: 1000.0,
                p_ref: 1e5,
            },
        )
        .unwrap(),
    );
    let air = Eos::IdealGas(
        IdealGas::new(
            1.4,
            717.5,
            Closure::Isentrope {
                rho_ref: 1.0,
                p_ref: 1e5,
            },
        )
        .unwrap(),
    );
    let cfg = IceConfig {
        thermal: false,
        ..config_second()
    };
    let (dp, du, dm) = abgrall(50, water, 1000.0, air, cfg);
    println!(
        "verify: ice abgrall water slab barotropic N=50: max |dp|/p = {dp:.2e}, max |du|/u = {du:.2e}, slab mass change {dm:.1e}"
    );
    assert!(dp < 1e-8 && du < 1e-8 && dm.abs() < 1e-13);
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_abgrall() {
    abgrall_report(200, config_second(), "explicit 2nd order");
    abgrall_report(200, implicit(), "implicit (advective step)");
}

/// A closed box (walls) with a moving water blob in air and a pressure jump.
/// Implicit pressure at its own (advective) step, which counts the acceleration within the
/// step (the box has a strong pressure jump in air at rest).
fn implicit() -> IceConfig {
    IceConfig {
        pressure: PressureFormulation::implicit(),
        ..config_second()
    }
}

fn closed_box(cells: [usize; 3], config: IceConfig) -> IceSolver {
    let grid = Grid::new([0.0; 3], [1.0, 0.8, 0.6], cells).unwrap();
    let mats = vec![
        FluidMaterial::new("water", water()),
        FluidMaterial::new("air", ideal(1.4)),
    ];
    let mut s =
        IceSolver::new(&grid, Boundaries::uniform(BoundaryKind::Wall), mats, config).unwrap();
    s.initialize(|x| {
        let r2 = (x[0] - 0.4).powi(2) + (x[1] - 0.4).powi(2) + (x[2] - 0.3).powi(2);
        let f = if r2 < 0.04 {
            1.0
        } else if r2 < 0.06 {
            0.5
        } else {
            0.0
        };
        let p = if x[0] > 0.7 { 5e5 } else { 1e5 };
        CellInit {
            pressure: p,
            materials: vec![
                MaterialInit {
                    volume_fraction: f,
                    density: 1000.0,
                    velocity: [30.0, -10.0, 5.0],
                },
                MaterialInit {
                    volume_fraction: 1.0 - f,
                    density: 1.2 * p / 1e5,
                    velocity: [0.0, 20.0 * x[0], 0.0],
                },
            ],
        }
    })
    .unwrap();
    s
}

fn conservation_case(cells: [usize; 3], config: IceConfig, steps: usize, label: &str) {
    let mut s = closed_box(cells, config);
    let m0 = [s.total_mass(0), s.total_mass(1)];
    let p0 = s.total_momentum();
    let e0 = s.total_energy();
    for _ in 0..steps {
        let dt = s.stable_dt().unwrap();
        s.step_eulerian(dt).unwrap();
    }
    let dm = [0, 1].map(|k| ((s.total_mass(k) - m0[k]) / m0[k]).abs());
    let p = s.total_momentum();
    let j = s.boundary_impulse;
    let scale: f64 = s.state.momentum.iter().map(|x| x.abs()).sum::<f64>()
        + j.iter().map(|x| x.abs()).sum::<f64>();
    let dp = (0..3)
        .map(|d| (p[d] - p0[d] - j[d]).abs())
        .fold(0.0, f64::max)
        / scale;
    let de = ((s.total_energy() - e0) / e0).abs();
    println!(
        "verify: ice conservation {label} {cells:?} {steps} steps: mass {:.1e} / {:.1e}, momentum - wall impulse {dp:.1e} (of sum |m u|), total energy {de:.1e}",
        dm[0], dm[1]
    );
    assert!(dm[0] < 1e-12 && dm[1] < 1e-12, "mass drift {dm:?}");
    assert!(dp < 1e-12, "momentum balance off by {dp:e}");
    assert!(de < 1e-12, "energy drift {de:e}");
}

#[test]
fn conservation_in_a_closed_box() {
    conservation_case([24, 16, 1], config_second(), 60, "2D explicit");
    conservation_case([12, 10, 8], config_second(), 30, "3D explicit");
    conservation_case([24, 16, 1], implicit(), 30, "2D implicit");
    let finite = IceConfig {
        exchange: MomentumExchange::Finite(vec![0.0, 1e6, 1e6, 0.0]),
        ..config_second()
    };
    conservation_case([24, 16, 1], finite, 30, "2D finite exchange");
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_conservation() {
    conservation_case([64, 48, 32], config_second(), 200, "3D explicit");
    conservation_case([64, 48, 32], implicit(), 100, "3D implicit");
}

fn run_in_pool(threads: usize, config: IceConfig) -> ice::IceState {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut s = closed_box([20, 14, 10], config);
        for _ in 0..15 {
            let dt = s.stable_dt().unwrap();
            s.step_eulerian(dt).unwrap();
        }
        s.state
    })
}

fn bit_identical(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn results_identical_with_one_and_two_threads() {
    for config in [config_second(), implicit()] {
        let a = run_in_pool(1, config.clone());
        let b = run_in_pool(2, config);
        assert!(bit_identical(&a.mass, &b.mass));
        assert!(bit_identical(&a.momentum, &b.momentum));
        assert!(bit_identical(&a.volume, &b.volume));
        assert!(bit_identical(&a.energy, &b.energy));
        assert!(bit_identical(&a.pressure, &b.pressure));
    }
}

/// Gravity: a water column of height 10 m in hydrostatic equilibrium (barotropic water,
/// p = p0 + rho g (H - x)) between walls stays at rest: after 0.05 s the largest velocity is
/// below 1 mm/s (the discrete face-pressure balance is not exact) and the bottom pressure is
/// within 0.1% of p0 + rho g H.
#[test]
fn hydrostatic_column_stays_at_rest() {
    let water = Eos::StiffenedGas(
        StiffenedGas::new(
            4.4,
            6e8,
            4186.0,
            Closure::Isentrope {
                rho_ref: 1000.0,
                p_ref: 1e5,
            },
        )
        .unwrap(),
    );
    let (h, g, n) = (10.0, 9.81, 50);
    let grid = Grid::new([0.0; 3], [h, 1.0, 1.0], [n, 1, 1]).unwrap();
    let cfg = IceConfig {
        thermal: false,
        gravity: [-g, 0.0, 0.0],
        ..config_second()
    };
    let mut s = IceSolver::new(
        &grid,
        Boundaries::uniform(BoundaryKind::Wall),
        vec![FluidMaterial::new("water", water)],
        cfg,
    )
    .unwrap();
    s.initialize(|x| CellInit {
        pressure: 1e5 + 1000.0 * g * (h - x[0]),
        materials: vec![MaterialInit {
            volume_fraction: 1.0,
            density: 1000.0,
            velocity: [0.0; 3],
        }],
    })
    .unwrap();
    s.run_until(0.05).unwrap();
    let umax = (0..n).map(|c| s.velocity(c)[0].abs()).fold(0.0, f64::max);
    let p_bottom = s.pressure(0);
    let want = 1e5 + 1000.0 * g * (h - 0.5 * h / n as f64);
    println!(
        "verify: ice hydrostatic column: max |u| = {umax:.2e} m/s, bottom p error {:.2e}",
        (p_bottom - want) / want
    );
    assert!(umax < 1e-3 && ((p_bottom - want) / want).abs() < 1e-3);
}

/// The step reuses the equilibration of a preceding `stable_dt` only for the very same
/// state: with and without the estimate, and after the state was changed in between, the
/// results are bit-identical to a solver that never estimated.
#[test]
fn equilibration_reuse_is_exact() {
    let grid = Grid::new([0.0; 3], [1.0, 0.5, 0.1], [24, 12, 1]).unwrap();
    let gas = Eos::IdealGas(IdealGas::new(1.4, 717.5, Closure::Energy).unwrap());
    let water = Eos::StiffenedGas(StiffenedGas::new(4.4, 6e8, 4186.0, Closure::Energy).unwrap());
    let mats = vec![
        FluidMaterial::new("water", water),
        FluidMaterial::new("gas", gas),
    ];
    let mut a = IceSolver::new(
        &grid,
        Boundaries::uniform(BoundaryKind::Wall),
        mats,
        IceConfig::default(),
    )
    .unwrap();
    a.initialize(|x| {
        let w = if x[0] < 0.4 { 0.99 } else { 0.01 };
        let p = if x[1] < 0.25 { 2e5 } else { 1e5 };
        CellInit {
            pressure: p,
            materials: vec![
                MaterialInit {
                    volume_fraction: w,
                    density: 1000.0,
                    velocity: [0.0; 3],
                },
                MaterialInit {
                    volume_fraction: 1.0 - w,
                    density: 1.2,
                    velocity: [0.0; 3],
                },
            ],
        }
    })
    .unwrap();
    let mut b = a.clone();
    let dt = 0.5 * a.stable_dt().unwrap();
    for step in 0..6 {
        a.stable_dt().unwrap();
        if step == 3 {
            // A change of the state between the estimate and the step (as a coupling layer
            // may make) must be seen.
            a.state.energy[5] *= 1.001;
            b.state.energy[5] *= 1.001;
        }
        a.step_eulerian(dt).unwrap();
        b.step_eulerian(dt).unwrap();
        assert_eq!(a.state, b.state, "step {step}");
    }
}
