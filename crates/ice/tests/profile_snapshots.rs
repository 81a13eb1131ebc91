//! Snapshots of computed profiles (insta), as a guard against unnoticed changes of the
//! numbers: Sod's tube and the water-air tube at 100 cells, explicit, second order. Values are
//! rounded to 4 significant digits so that round-off differences between builds do not show.
//! Accuracy itself is checked against the exact solutions in `shock_tubes.rs`; a changed
//! snapshot means the scheme's output changed and needs a reason.

mod common;

use common::{config_second, shock_tube};
use ice::IceSolver;
use ice::exact_riemann::RiemannSide;

fn sig4(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    format!("{x:.3e}")
}

/// Every fifth cell: x, mixture density, velocity, pressure, volume fraction of material 0.
fn profile(s: &IceSolver) -> String {
    let lay = s.layout();
    let mut out = String::from("x rho u p theta0\n");
    for c in (2..lay.num_cells()).step_by(5) {
        out += &format!(
            "{:.3} {} {} {} {}\n",
            lay.center(c)[0],
            sig4(s.density(c)),
            sig4(s.velocity(c)[0]),
            sig4(s.pressure(c)),
            sig4(s.volume_fraction(0, c)),
        );
    }
    out
}

#[test]
fn sod_profile_at_100_cells() {
    let l = RiemannSide::ideal(1.0, 0.0, 1.0, 1.4);
    let r = RiemannSide::ideal(0.125, 0.0, 0.1, 1.4);
    let mut s = shock_tube(100, 1.0, 0.5, l, r, false, config_second());
    s.run_until(0.2).unwrap();
    insta::assert_snapshot!(profile(&s));
}

#[test]
fn water_air_profile_at_100_cells() {
    let l = RiemannSide::stiffened(1000.0, 0.0, 1e9, 4.4, 6e8);
    let r = RiemannSide::ideal(50.0, 0.0, 1e5, 1.4);
    let mut s = shock_tube(100, 1.0, 0.7, l, r, true, config_second());
    s.run_until(2.4e-4).unwrap();
    insta::assert_snapshot!(profile(&s));
}
