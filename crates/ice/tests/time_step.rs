//! The time-step limits: the acoustic one of the explicit formulation and the advective one
//! of the implicit formulation, which counts the acceleration within the step, against
//! values computed by hand.
mod common;
use common::*;
use ice::exact_riemann::RiemannSide;
use ice::{IceConfig, PressureFormulation};

fn implicit(max_dt: f64) -> IceConfig {
    IceConfig {
        pressure: PressureFormulation::implicit(),
        max_dt,
        ..config_second()
    }
}

/// Sod at t = 0 (at rest): no advective speed, but the diaphragm accelerates the light side
/// at `dp / (dx rho_light)`: `dt^2 a / dx = cfl`.
#[test]
fn shock_tube_at_rest_starts_with_the_acceleration_limit() {
    let n = 100;
    let dx = 1.0 / n as f64;
    let l = RiemannSide::ideal(1.0, 0.0, 1.0, 1.4);
    let r = RiemannSide::ideal(0.125, 0.0, 0.1, 1.4);
    let mut s = shock_tube(n, 1.0, 0.5, l, r, false, implicit(f64::INFINITY));
    let lim = s.dt_limits().unwrap();
    let a = (1.0 - 0.1) / (dx * 0.125);
    let want = (0.4 * dx / a).sqrt();
    assert!(
        ((lim.advective - want) / want).abs() < 1e-12,
        "{} vs {want}",
        lim.advective
    );
    let acoustic = 0.4 * dx / 1.4f64.sqrt();
    assert!(((lim.acoustic - acoustic) / acoustic).abs() < 1e-12);
    assert_eq!(s.stable_dt().unwrap(), lim.advective);
}

/// Uniform flow: the plain advective CFL `cfl dx / |u|`; at rest: unbounded unless `max_dt`.
#[test]
fn uniform_flow_and_rest() {
    let n = 50;
    let dx = 1.0 / n as f64;
    let g = RiemannSide::ideal(1.0, 2.0, 1.0, 1.4);
    let mut s = shock_tube(n, 1.0, 0.5, g, g, false, implicit(f64::INFINITY));
    let want = 0.4 * dx / 2.0;
    let dt = s.stable_dt().unwrap();
    assert!(((dt - want) / want).abs() < 1e-12, "{dt} vs {want}");
    let rest = RiemannSide { u: 0.0, ..g };
    let mut s = shock_tube(n, 1.0, 0.5, rest, rest, false, implicit(f64::INFINITY));
    assert_eq!(s.stable_dt().unwrap(), f64::INFINITY);
    let mut s = shock_tube(n, 1.0, 0.5, rest, rest, false, implicit(1e-3));
    assert_eq!(s.stable_dt().unwrap(), 1e-3);
    // The explicit formulation keeps the acoustic limit.
    let mut s = shock_tube(n, 1.0, 0.5, g, g, false, config_second());
    let acoustic = 0.4 * dx / (2.0 + 1.4f64.sqrt());
    let dt = s.stable_dt().unwrap();
    assert!(
        ((dt - acoustic) / acoustic).abs() < 1e-12,
        "{dt} vs {acoustic}"
    );
}
