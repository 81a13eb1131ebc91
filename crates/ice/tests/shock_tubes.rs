//! Verification 1-3: Sod, Toro's tests 1-5 and the water-air tube against the exact solver.
mod common;
use common::*;
use ice::exact_riemann::{self, RiemannSide};
use ice::{IceConfig, IceSolver, PressureFormulation};

/// Implicit pressure at its own (advective) step. Shock tubes have no slow advective scale:
/// behind the waves the flow speed is a fraction of the sound speed, so the step is about
/// 1.3 to 5 acoustic steps (printed per case). The implicit step smears the acoustic waves
/// over more cells than the explicit one (its acoustic damping grows with the acoustic
/// Courant number), so the L1 bounds are looser than explicit where stated.
fn implicit_config() -> IceConfig {
    IceConfig {
        pressure: PressureFormulation::implicit(),
        ..config_second()
    }
}

fn sod() -> (RiemannSide, RiemannSide) {
    (
        RiemannSide::ideal(1.0, 0.0, 1.0, 1.4),
        RiemannSide::ideal(0.125, 0.0, 0.1, 1.4),
    )
}

/// Mean pressure and velocity over the star region [a, b].
fn star_means(s: &IceSolver, a: f64, b: f64) -> (f64, f64) {
    let lay = s.layout();
    let (mut p, mut u, mut n) = (0.0, 0.0, 0.0);
    for c in 0..lay.num_cells() {
        let x = lay.center(c)[0];
        if x > a && x < b {
            p += s.pressure(c);
            u += s.velocity(c)[0];
            n += 1.0;
        }
    }
    (p / n, u / n)
}

fn sod_case(cells: &[usize], config: IceConfig, label: &str) -> Vec<f64> {
    let (l, r) = sod();
    let exact = exact_riemann::solve(l, r).unwrap();
    let mut errs = Vec::new();
    for &n in cells {
        let mut s = shock_tube(n, 1.0, 0.5, l, r, false, config.clone());
        let (steps, ratio, iters) = run_with_dt_ratio(&mut s, 0.2);
        let e = l1_errors(&s, l, r, 0.5);
        errs.push(e[0]);
        // Star region between the rarefaction tail (0.486) and the shock (0.850), away from both.
        let (p, u) = star_means(&s, 0.52, 0.82);
        let (ep, eu) = (
            (p - exact.p_star) / exact.p_star,
            (u - exact.u_star) / exact.u_star,
        );
        println!(
            "verify: ice sod {label} N={n} steps {steps} (mean dt / acoustic dt {ratio:.2}, {iters:.1} CG iterations per step): L1(rho) = {:.3e}, L1(u) = {:.3e}, L1(p) = {:.3e}, p* err {:+.2}%, u* err {:+.2}%",
            e[0],
            e[1],
            e[2],
            100.0 * ep,
            100.0 * eu
        );
        if n == 400 {
            assert!(
                ep.abs() < 0.01 && eu.abs() < 0.01,
                "star state off at 400: {ep} {eu}"
            );
        }
    }
    let o = orders(&errs);
    println!(
        "verify: ice sod {label} observed orders L1(rho) {:?}",
        o.iter()
            .map(|x| (x * 100.0).round() / 100.0)
            .collect::<Vec<_>>()
    );
    errs
}

/// Sod at 100, 200, 400: L1(rho) decreasing with order > 0.6, star state within 1% at 400.
#[test]
fn sod_explicit_converges_and_star_state_within_one_percent() {
    let errs = sod_case(&[100, 200, 400], config_second(), "explicit 2nd order");
    assert!(errs[2] < 5e-3, "L1(rho) at 400 = {}", errs[2]);
    assert!(orders(&errs).iter().all(|o| *o > 0.6));
}

/// The same at the implicit formulation's step (about 2 acoustic steps): the star state
/// bound is the same, the L1 bound 6e-3 instead of 5e-3 (measured 4.9e-3 against 3.6e-3: the
/// waves are smeared over more cells), the same order bound.
#[test]
fn sod_implicit_converges_and_star_state_within_one_percent() {
    let errs = sod_case(&[100, 200, 400], implicit_config(), "implicit");
    assert!(errs[2] < 6e-3, "L1(rho) at 400 = {}", errs[2]);
    assert!(orders(&errs).iter().all(|o| *o > 0.6));
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_sod() {
    let e = sod_case(
        &[100, 200, 400, 800, 1600],
        config_second(),
        "explicit 2nd order",
    );
    assert!(e[3] < e[2]);
    let cfg = IceConfig {
        advection: ice::AdvectionOrder::First,
        ..config_second()
    };
    sod_case(&[100, 200, 400, 800], cfg, "explicit 1st order");
    let e = sod_case(&[100, 200, 400, 800], implicit_config(), "implicit");
    assert!(e.windows(2).all(|w| w[1] < w[0]), "{e:?}");
}

/// Toro (2009) Table 4.1 tests 1-5 on [0, 1], diaphragm 0.5.
fn toro_tests() -> Vec<(RiemannSide, RiemannSide, f64)> {
    let g = |r, u, p| RiemannSide::ideal(r, u, p, 1.4);
    vec![
        (g(1.0, 0.0, 1.0), g(0.125, 0.0, 0.1), 0.25),
        (g(1.0, -2.0, 0.4), g(1.0, 2.0, 0.4), 0.15),
        (g(1.0, 0.0, 1000.0), g(1.0, 0.0, 0.01), 0.012),
        (g(1.0, 0.0, 0.01), g(1.0, 0.0, 100.0), 0.035),
        (
            g(5.99924, 19.5975, 460.894),
            g(5.99242, -6.19633, 46.0950),
            0.035,
        ),
    ]
}

fn toro_case(n: usize, config: IceConfig, label: &str) -> Vec<f64> {
    let mut out = Vec::new();
    for (t, (l, r, tend)) in toro_tests().into_iter().enumerate() {
        let mut s = shock_tube(n, 1.0, 0.5, l, r, false, config.clone());
        let mut min_rho = f64::INFINITY;
        let mut min_p = f64::INFINITY;
        let (mut steps, mut ratio) = (0usize, 0.0);
        while s.state.time < tend * (1.0 - 1e-12) {
            let acoustic = s.dt_limits().unwrap().acoustic;
            let dt = s.stable_dt().unwrap().min(tend - s.state.time);
            ratio += dt / acoustic;
            steps += 1;
            s.step_eulerian(dt).unwrap_or_else(|e| {
                panic!("Toro test {} failed at t = {}: {e}", t + 1, s.state.time)
            });
            for c in 0..n {
                min_rho = min_rho.min(s.density(c));
                min_p = min_p.min(s.pressure(c));
            }
        }
        let e = l1_errors(&s, l, r, 0.5);
        let scale = [l.rho.max(r.rho), 1.0, l.p.max(r.p)];
        println!(
            "verify: ice toro test {} {label} N={n} steps {steps} (mean dt / acoustic dt {:.2}): L1(rho) = {:.3e}, L1(u) = {:.3e}, L1(p) = {:.3e} (L1(p)/p_max = {:.2e}), min rho {:.3e}, min p {:.3e}",
            t + 1,
            ratio / steps as f64,
            e[0],
            e[1],
            e[2],
            e[2] / scale[2],
            min_rho,
            min_p
        );
        assert!(
            min_rho > 0.0 && min_p > 0.0,
            "Toro test {}: density or pressure not positive",
            t + 1
        );
        // Loose sanity bound on the density error relative to the density scale.
        assert!(
            e[0] / scale[0] < 0.15,
            "Toro test {}: L1(rho) {}",
            t + 1,
            e[0]
        );
        out.push(e[0]);
    }
    out
}

#[test]
fn toro_tests_1_to_5_stay_positive() {
    toro_case(200, config_second(), "explicit");
}

#[test]
fn toro_tests_1_to_5_implicit_stay_positive() {
    let cfg = implicit_config();
    toro_case(100, cfg, "implicit");
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_toro() {
    for n in [100, 400, 1000] {
        toro_case(n, config_second(), "explicit");
    }
    let cfg = implicit_config();
    toro_case(400, cfg, "implicit");
}

fn water_air() -> (RiemannSide, RiemannSide) {
    (
        RiemannSide::stiffened(1000.0, 0.0, 1e9, 4.4, 6e8),
        RiemannSide::ideal(50.0, 0.0, 1e5, 1.4),
    )
}

fn water_air_case(cells: &[usize], config: IceConfig, label: &str) -> Vec<f64> {
    let (l, r) = water_air();
    let exact = exact_riemann::solve(l, r).unwrap();
    let mut errs = Vec::new();
    for &n in cells {
        let mut s = shock_tube(n, 1.0, 0.7, l, r, true, config.clone());
        let (steps, ratio, iters) = run_with_dt_ratio(&mut s, 240e-6);
        let e = l1_errors(&s, l, r, 0.7);
        // Star region between the water rarefaction tail (0.376) and the contact (0.816).
        let (p, u) = star_means(&s, 0.42, 0.78);
        println!(
            "verify: ice water-air {label} N={n} steps {steps} (mean dt / acoustic dt {ratio:.2}, {iters:.1} CG iterations per step): L1(rho) = {:.3e} kg/m^2, L1(u) = {:.3e}, L1(p) = {:.3e}, star p err {:+.2}%, u err {:+.2}%, water mass drift {:.1e}",
            e[0],
            e[1],
            e[2],
            100.0 * (p - exact.p_star) / exact.p_star,
            100.0 * (u - exact.u_star) / exact.u_star,
            (s.total_mass(0) - 700.0) / 700.0,
        );
        errs.push(e[0]);
    }
    println!(
        "verify: ice water-air {label} observed orders L1(rho) {:?}",
        orders(&errs)
            .iter()
            .map(|x| (x * 100.0).round() / 100.0)
            .collect::<Vec<_>>()
    );
    errs
}

/// Two materials, four resolutions; errors decrease and the finest is within 1.5% of the
/// density scale (the exact-solution L1 norm of rho is about 600 kg/m^2).
#[test]
fn water_air_two_materials_converge() {
    let e = water_air_case(&[50, 100, 200, 400], config_second(), "explicit");
    assert!(e.windows(2).all(|w| w[1] < w[0]), "{e:?}");
    assert!(e[3] < 10.0, "L1(rho) at 400 = {}", e[3]);
}

/// Implicit at its advective step (about 4.5 acoustic steps): the same four
/// resolutions with decreasing errors; the bound at 400 is 1.5 times the explicit one (the
/// water rarefaction is smeared over more cells at that acoustic Courant number).
#[test]
fn water_air_two_materials_converge_implicit() {
    let e = water_air_case(&[50, 100, 200, 400], implicit_config(), "implicit");
    assert!(e.windows(2).all(|w| w[1] < w[0]), "{e:?}");
    assert!(e[3] < 15.0, "L1(rho) at 400 = {}", e[3]);
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_water_air() {
    let e = water_air_case(&[100, 200, 400, 800, 1600], config_second(), "explicit");
    assert!(e.windows(2).all(|w| w[1] < w[0]), "{e:?}");
    let e = water_air_case(&[100, 200, 400, 800], implicit_config(), "implicit");
    assert!(e.windows(2).all(|w| w[1] < w[0]), "{e:?}");
}
