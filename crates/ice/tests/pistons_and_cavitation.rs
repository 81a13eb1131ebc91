//! Verification 5 (cavitation), 6 (water hammer, strong Hugoniot) and the coupling interface
//! driven by a fake rigid Lagrangian slab (a piston).
mod common;
use common::*;
use constitutive::{Closure, Eos, IdealGas, StiffenedGas};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::exact_riemann::{self, RiemannSide};
use ice::{
    Cavitation, CellInit, FluidMaterial, IceConfig, IceSolver, LagrangianMaterial, MaterialInit,
    PressureFormulation,
};

const P0: f64 = 1e5;

fn water_isentrope() -> Eos {
    Eos::StiffenedGas(
        StiffenedGas::new(
            4.4,
            6e8,
            4186.0,
            Closure::Isentrope {
                rho_ref: 1000.0,
                p_ref: P0,
            },
        )
        .unwrap(),
    )
}

fn rho_c() -> f64 {
    1000.0 * (4.4 * (P0 + 6e8) / 1000.0f64).sqrt()
}

fn mean_over(s: &IceSolver, a: f64, b: f64, q: impl Fn(usize) -> f64) -> f64 {
    let lay = s.layout();
    let cells: Vec<usize> = (0..lay.num_cells())
        .filter(|&c| (a..b).contains(&lay.center(c)[0]))
        .collect();
    cells.iter().map(|&c| q(c)).sum::<f64>() / cells.len() as f64
}

/// Fills the slab [a, b] of a rigid body of density `rho_s` moving at `u`.
fn slab_cells(
    lay: &ice::Layout,
    slab: &mut LagrangianMaterial,
    a: f64,
    b: f64,
    rho_s: f64,
    u: f64,
) {
    let dx = lay.spacing();
    for c in 0..lay.num_cells() {
        let x = lay.center(c)[0];
        let overlap = ((x + 0.5 * dx[0]).min(b) - (x - 0.5 * dx[0]).max(a)).max(0.0);
        let vol = overlap * dx[1] * dx[2];
        slab.volume[c] = vol;
        slab.mass[c] = rho_s * vol;
        slab.momentum[c] = [rho_s * vol * u, 0.0, 0.0];
        slab.pressure[c] = P0;
    }
}

/// Coupling interface: a rigid slab (a Lagrangian material driven by the test) moving at
/// u = 10 m/s through water pushes it like a piston: p - p0 = +rho c u ahead, -rho c u behind
/// (within 2% of the exact piston states), and the force read back through `velocity_change`
/// is the pressure difference times the area (within 2%). The test drives the slab's cell
/// data and the volume it carries across each face, as the coupling layer does.
fn piston_case(n: usize, config: IceConfig, label: &str) {
    let u = 10.0;
    let grid = Grid::new([0.0; 3], [1.0, 0.01, 0.01], [n, 1, 1]).unwrap();
    let mats = vec![FluidMaterial::new("water", water_isentrope())];
    let mut s = IceSolver::new(
        &grid,
        Boundaries::uniform(BoundaryKind::Outflow),
        mats,
        config,
    )
    .unwrap();
    let (a0, b0) = (0.4, 0.5);
    s.initialize(|x| {
        let dx = 1.0 / n as f64;
        let overlap = ((x[0] + 0.5 * dx).min(b0) - (x[0] - 0.5 * dx).max(a0)).max(0.0) / dx;
        CellInit {
            pressure: P0,
            materials: vec![MaterialInit {
                volume_fraction: 1.0 - overlap,
                density: 1000.0,
                velocity: [u * (overlap > 0.999) as u8 as f64, 0.0, 0.0],
            }],
        }
    })
    .unwrap();
    let lay = s.layout().clone();
    // Rigid kinematics imposed by the test; steel's bulk modulus for its volume response (an
    // infinitely stiff body would make cells nearly full of it infinitely stiff acoustically).
    let mut slab = LagrangianMaterial::new("rigid slab", 160e9, lay.num_cells());
    let t_end = 1.2e-4; // the wave runs 0.2 m ahead of the slab
    let mut force = 0.0;
    let mut steps = 0.0;
    while s.state.time < t_end * (1.0 - 1e-12) {
        let t = s.state.time;
        slab_cells(&lay, &mut slab, a0 + u * t, b0 + u * t, 7800.0, u);
        let dt = s
            .stable_dt_with(std::slice::from_ref(&slab))
            .unwrap()
            .min(t_end - t);
        // The slab's volume crossing each x face during the step: the part of [a, b] within
        // u dt behind the face.
        let area = lay.spacing()[1] * lay.spacing()[2];
        let (a, b) = (a0 + u * t, b0 + u * t);
        slab.face_volume_flux[0] = (0..=n)
            .map(|f| {
                let xf = f as f64 / n as f64;
                area * (b.min(xf) - a.max(xf - u * dt)).max(0.0)
            })
            .collect();
        s.step(dt, std::slice::from_mut(&mut slab)).unwrap();
        if s.state.time > 0.5 * t_end {
            force += (0..lay.num_cells())
                .map(|c| slab.mass[c] * slab.velocity_change[c][0])
                .sum::<f64>()
                / dt;
            steps += 1.0;
        }
    }
    force /= steps;
    let ct = 1625.0 * t_end;
    let (front, back) = (b0 + u * t_end, a0 + u * t_end);
    let p_ahead = mean_over(&s, front + 0.2 * ct, front + 0.7 * ct, |c| s.pressure(c));
    let p_behind = mean_over(&s, back - 0.7 * ct, back - 0.2 * ct, |c| s.pressure(c));
    let u_ahead = mean_over(&s, front + 0.2 * ct, front + 0.7 * ct, |c| s.velocity(c)[0]);
    let u_behind = mean_over(&s, back - 0.7 * ct, back - 0.2 * ct, |c| s.velocity(c)[0]);
    // Exact piston states (weak waves: Hugoniot and isentrope agree to third order).
    let w = RiemannSide::stiffened(1000.0, u, P0, 4.4, 6e8);
    let comp = exact_riemann::solve(w, RiemannSide { u: -u, ..w })
        .unwrap()
        .p_star
        - P0;
    let expa = exact_riemann::solve(RiemannSide { u: -u, ..w }, w)
        .unwrap()
        .p_star
        - P0;
    let want = rho_c() * u;
    let (ea, eb) = ((p_ahead - P0 - comp) / comp, (p_behind - P0 - expa) / expa);
    let area = lay.spacing()[1] * lay.spacing()[2];
    let want_force = (p_behind - p_ahead) * area;
    let ef = (force - want_force) / want_force;
    println!(
        "verify: ice piston (coupled rigid slab) {label} N={n}: p-p0 ahead {:.4e} ({:+.2}% of exact, {:+.2}% of rho c u), behind {:.4e} ({:+.2}% of exact), fluid u ahead {u_ahead:.3} behind {u_behind:.3} (slab {u}), slab force {:+.2}% of (p_behind - p_ahead) A",
        p_ahead - P0,
        100.0 * ea,
        100.0 * ((p_ahead - P0) / want - 1.0),
        p_behind - P0,
        100.0 * eb,
        100.0 * ef
    );
    // Ahead and behind within 2% of the exact piston states, the force read back within 2%
    // (the slab hands the Eulerian step the volume it carries across each face, so the water
    // keeps exactly the room the slab leaves it).
    assert!(
        ea.abs() < 0.02 && eb.abs() < 0.02,
        "piston pressures off: {ea} {eb}"
    );
    assert!(ef.abs() < 0.02, "slab force off by {ef}");
}

#[test]
fn coupled_rigid_slab_pushes_water_like_a_piston() {
    piston_case(
        200,
        IceConfig {
            thermal: false,
            ..config_second()
        },
        "explicit",
    );
    // The implicit formulation with a user maximum step of about 2.5 acoustic steps
    // (0.4 dx / c = 1.2e-6 s): the whole run (1.2e-4 s) is shorter than one advective step
    // (0.4 dx / 10 m/s = 2e-4 s), and, as in the water hammer, the fronts need many steps to
    // leave a plateau behind. Measured p - p0 ahead: -0.4% of exact at 2.5, -1.3% at 5, -2.5%
    // at 10 and at 40, -31% at 80 acoustic steps per step (1.5 steps in the run).
    let imp = IceConfig {
        thermal: false,
        pressure: PressureFormulation::implicit(),
        max_dt: 3e-6,
        ..config_second()
    };
    piston_case(200, imp, "implicit");
}

/// Water flowing at `u` into a wall at x = 0 (the frame in which the wall moves into still
/// water at `u`): the reflected wave's plateau against the exact solution (the Riemann
/// problem of the flow against its mirror image: acoustic limit rho c u, and the Hugoniot),
/// measured over [0.1, 0.4] when the shock has run `transits` metres (0.5: half the tube).
fn water_hammer(
    n: usize,
    u: f64,
    thermal: bool,
    pressure: PressureFormulation,
    transits: f64,
    label: &str,
) -> (f64, f64) {
    let eos = if thermal {
        stiffened(4.4, 6e8)
    } else {
        water_isentrope()
    };
    let grid = Grid::new([0.0; 3], [1.0, 0.01, 0.01], [n, 1, 1]).unwrap();
    let mut b = Boundaries::uniform(BoundaryKind::Outflow);
    b.lower[0] = BoundaryKind::Wall;
    let cfg = IceConfig {
        thermal,
        pressure,
        ..config_second()
    };
    let mut s = IceSolver::new(&grid, b, vec![FluidMaterial::new("water", eos)], cfg).unwrap();
    s.initialize(|_| CellInit {
        pressure: P0,
        materials: vec![MaterialInit {
            volume_fraction: 1.0,
            density: 1000.0,
            velocity: [-u, 0.0, 0.0],
        }],
    })
    .unwrap();
    let w = RiemannSide::stiffened(1000.0, u, P0, 4.4, 6e8);
    let exact = exact_riemann::solve(w, RiemannSide { u: -u, ..w }).unwrap();
    let shock_speed = exact.wave_positions(1.0, 0.0)[3];
    let t_end = transits / shock_speed;
    let (steps, ratio, iters) = run_with_dt_ratio(&mut s, t_end);
    let p = mean_over(&s, 0.1, 0.4, |c| s.pressure(c));
    let rho = mean_over(&s, 0.1, 0.4, |c| s.density(c));
    let ep = (p - exact.p_star) / (exact.p_star - P0);
    let er = (rho - exact.rho_star_left) / (exact.rho_star_left - 1000.0);
    println!(
        "verify: ice water hammer {label} u={u} N={n} t={t_end:.3e} steps {steps} (mean dt / acoustic dt {ratio:.1}, {iters:.1} CG iterations per step): plateau p - p0 = {:.4e} Pa (exact {:.4e}, acoustic rho c u {:.4e}), error {:+.2}% of the jump, density jump error {:+.2}%",
        p - P0,
        exact.p_star - P0,
        rho_c() * u,
        100.0 * ep,
        100.0 * er
    );
    (ep, er)
}

#[test]
fn water_hammer_acoustic_and_strong_hugoniot() {
    let exp = PressureFormulation::Explicit;
    let (ep, _) = water_hammer(200, 10.0, false, exp, 0.5, "barotropic");
    assert!(ep.abs() < 0.02);
    // Acoustic: the exact jump itself is within 1% of rho c u at 10 m/s.
    let w = RiemannSide::stiffened(1000.0, 10.0, P0, 4.4, 6e8);
    let ex = exact_riemann::solve(w, RiemannSide { u: -10.0, ..w }).unwrap();
    assert!(((ex.p_star - P0) / (rho_c() * 10.0) - 1.0).abs() < 0.01);
    let (ep, er) = water_hammer(200, 10.0, true, exp, 0.5, "thermal");
    assert!(ep.abs() < 0.02 && er.abs() < 0.03);
    // Strong: 500 m/s into the wall, p* about 1.6 GPa: Hugoniot (thermal stiffened gas).
    let (ep, er) = water_hammer(200, 500.0, true, exp, 0.5, "thermal strong");
    assert!(
        ep.abs() < 0.02 && er.abs() < 0.02,
        "strong hammer off: {ep} {er}"
    );
}

/// The low-Mach case of the implicit formulation. At 10 m/s the advective step is about 165
/// acoustic steps (acoustic Courant number about 65): like backward Euler, the implicit step
/// smears the front over a width of about (distance run) / sqrt(2 steps), so at N = 200 and
/// half a transit (2 steps) there is no plateau yet (26% low). The implicit variant therefore
/// uses a finer tube (N = 4000) and lets the shock run 0.8 m (about 50 steps): the window
/// [0.1, 0.4] is then more than three smearing widths behind the front, and the same 2%
/// (pressure) and 3% (density) bounds as explicit hold. The strong hammer (500 m/s, Mach
/// 0.3, about 4 acoustic steps per step) keeps the explicit bounds.
#[test]
fn water_hammer_implicit_at_the_advective_step() {
    let imp = PressureFormulation::implicit();
    let (ep, _) = water_hammer(4000, 10.0, false, imp, 0.8, "implicit barotropic");
    assert!(ep.abs() < 0.02, "implicit hammer off: {ep}");
    let (ep, er) = water_hammer(4000, 10.0, true, imp, 0.8, "implicit thermal");
    assert!(ep.abs() < 0.02 && er.abs() < 0.03, "{ep} {er}");
    let (ep, er) = water_hammer(400, 500.0, true, imp, 0.5, "implicit thermal strong");
    assert!(ep.abs() < 0.02 && er.abs() < 0.02, "{ep} {er}");
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_water_hammer_and_piston() {
    for pressure in [
        PressureFormulation::Explicit,
        PressureFormulation::implicit(),
    ] {
        let f = if pressure == PressureFormulation::Explicit {
            ""
        } else {
            "implicit "
        };
        // Implicit at 10 m/s: the finer tube and longer run of the fast test, refined.
        let (slow_n, slow_run) = if f.is_empty() {
            ([400, 1600], 0.5)
        } else {
            ([4000, 16000], 0.8)
        };
        for (n, slow) in [400, 1600].into_iter().zip(slow_n) {
            let (ep, _) = water_hammer(
                slow,
                10.0,
                false,
                pressure,
                slow_run,
                &format!("{f}barotropic"),
            );
            assert!(ep.abs() < 0.02);
            let (ep, er) =
                water_hammer(n, 500.0, true, pressure, 0.5, &format!("{f}thermal strong"));
            assert!(ep.abs() < 0.02 && er.abs() < 0.02);
            water_hammer(
                n,
                2000.0,
                true,
                pressure,
                0.5,
                &format!("{f}thermal very strong"),
            );
        }
    }
    for n in [800, 1600] {
        piston_case(
            n,
            IceConfig {
                thermal: false,
                ..config_second()
            },
            "explicit",
        );
    }
}

/// Water at p0 pulled apart at -100 | +100 m/s between two walls. With the cut-off model the
/// pressure never goes below p_cav, a void opens at the centre, and it collapses again when the
/// waves reflected at the walls come back. Returns (max void, time the void of the two centre
/// cells vanished under a pressure above 1e7 Pa after having opened (NaN if it did not),
/// min pressure, all finite).
fn pulled_apart(
    n: usize,
    cavitation: bool,
    pressure: PressureFormulation,
    t_end: f64,
) -> (f64, f64, f64, bool) {
    let p_cav = 2340.0; // vapour pressure of water at 20 C
    let grid = Grid::new([0.0; 3], [1.0, 0.01, 0.01], [n, 1, 1]).unwrap();
    let (mats, air) = if cavitation {
        (vec![FluidMaterial::new("water", water_isentrope())], false)
    } else {
        let air = Eos::IdealGas(
            IdealGas::new(
                1.4,
                717.5,
                Closure::Isentrope {
                    rho_ref: 1.2,
                    p_ref: P0,
                },
            )
            .unwrap(),
        );
        (
            vec![
                FluidMaterial::new("water", water_isentrope()),
                FluidMaterial::new("air", air),
            ],
            true,
        )
    };
    let cfg = IceConfig {
        thermal: false,
        cavitation: cavitation.then_some(Cavitation { pressure: p_cav }),
        pressure,
        ..config_second()
    };
    let mut s = IceSolver::new(&grid, Boundaries::uniform(BoundaryKind::Wall), mats, cfg).unwrap();
    s.initialize(|x| {
        let u = if x[0] < 0.5 { -100.0 } else { 100.0 };
        let m = |f: f64, rho: f64| MaterialInit {
            volume_fraction: f,
            density: rho,
            velocity: [u, 0.0, 0.0],
        };
        let materials = if air {
            vec![m(0.99, 1000.0), m(0.01, 1.2)]
        } else {
            vec![m(1.0, 1000.0)]
        };
        CellInit {
            pressure: P0,
            materials,
        }
    })
    .unwrap();
    let (mut vmax, mut pmin, mut closed) = (0.0f64, f64::INFINITY, f64::NAN);
    let mut finite = true;
    while s.state.time < t_end * (1.0 - 1e-12) {
        let dt = s.stable_dt().unwrap().min(t_end - s.state.time);
        s.step_eulerian(dt).unwrap();
        let void = if air {
            (0..n).map(|c| s.volume_fraction(1, c)).fold(0.0, f64::max)
        } else {
            s.state.void_fraction.iter().cloned().fold(0.0, f64::max)
        };
        vmax = vmax.max(void);
        let centre_void = if air {
            s.volume_fraction(1, n / 2)
                .max(s.volume_fraction(1, n / 2 - 1))
        } else {
            s.state.void_fraction[n / 2].max(s.state.void_fraction[n / 2 - 1])
        };
        if vmax > 0.5 && centre_void == 0.0 && s.pressure(n / 2) > 1e7 && closed.is_nan() {
            closed = s.state.time;
        }
        for c in 0..n {
            pmin = pmin.min(s.pressure(c));
            finite &= s.pressure(c).is_finite() && s.density(c).is_finite();
        }
    }
    (vmax, closed, pmin, finite)
}

fn cavitation_case(n: usize, pressure: PressureFormulation, label: &str) {
    // The halves separate at 200 m/s and a void opens at the centre; the wall reflections
    // (rho c u = 1.6e8 Pa) come back after about 0.6 ms and close it with a water hammer.
    let (vmax, closed, pmin, finite) = pulled_apart(n, true, pressure, 1.6e-3);
    println!(
        "verify: ice cavitation cut-off {label} N={n}: max void fraction {vmax:.3e}, void closed at {:.3} ms, min p {pmin:.1} Pa (p_cav 2340)",
        closed * 1e3
    );
    assert!(finite && pmin >= 2340.0 && vmax > 0.5);
    assert!(
        closed > 0.4e-3 && closed < 0.9e-3,
        "void closed at {closed}"
    );
    let (amax, _, pmin, finite) = pulled_apart(n, false, pressure, 1.6e-3);
    println!(
        "verify: ice cavitation seed 1% air {label} N={n}: max air fraction {amax:.3e}, min p {pmin:.3e} Pa"
    );
    assert!(finite && pmin >= 0.0 && amax > 0.02);
}

#[test]
fn cavitation_opens_and_collapses() {
    cavitation_case(100, PressureFormulation::Explicit, "explicit");
}

/// The same bounds at the advective step.
#[test]
fn cavitation_opens_and_collapses_implicit() {
    cavitation_case(100, PressureFormulation::implicit(), "implicit");
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_cavitation() {
    for n in [400, 1600] {
        cavitation_case(n, PressureFormulation::Explicit, "explicit");
        cavitation_case(n, PressureFormulation::implicit(), "implicit");
    }
}
