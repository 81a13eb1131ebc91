//! Verification 2 (Uintah MPMICE `advect`): an elastic-plastic copper block and the air
//! around it all moving at 10 m/s. The block must translate exactly, the pressure stay at
//! 101325 Pa, and no spurious velocities appear.
mod common;
use common::*;
use constitutive::SolidModel;
use coupling::SolidToCells;
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{IceConfig, MomentumExchange};
use mpm::DomainFaces;

struct Measured {
    steps: usize,
    max_dp_rel: f64,
    max_point_dx: f64,
    max_point_du: f64,
    max_fluid_du: f64,
    mass_drift: f64,
}

fn advect(
    n: usize,
    block: [usize; 2],
    t_end: f64,
    speed: f64,
    boundary: BoundaryKind,
    transfer: SolidToCells,
) -> Measured {
    let h = 0.01;
    let grid = Grid::from_spacing([0.0; 3], [h; 3], [n, n, n]).unwrap();
    let u = [speed, 0.0, 0.0];
    let copper = SolidModel::j2(117e9, 0.35, 70e6, 100e6).unwrap();
    let rho = 8930.0;
    let lo = [block[0] as f64 * h; 3];
    let hi = [block[1] as f64 * h; 3];
    let body = solid_box(&grid, lo, hi, rho, copper, u, P_ATM, DomainFaces::free());
    let x0 = body.points.position.clone();
    let solid_mass0 = body.points.total_mass();
    let solid = solid_material("copper", body, solid_eos(&copper, rho));
    let config = IceConfig {
        thermal: false,
        exchange: MomentumExchange::Infinite,
        ..IceConfig::default()
    };
    let b = Boundaries::uniform(boundary);
    let mut sim = coupled_with(&grid, b, air(), config, solid, |_| P_ATM, u, transfer);
    let steps = sim.run_until(t_end, |_, _| Ok(())).unwrap();
    let t = sim.time();
    let ice = sim.ice.as_ref().unwrap();
    let mut max_dp_rel = 0.0f64;
    let mut max_fluid_du = 0.0f64;
    for c in 0..grid.num_cells() {
        max_dp_rel = max_dp_rel.max((ice.pressure(c) / P_ATM - 1.0).abs());
        let v = ice.velocity(c);
        max_fluid_du =
            max_fluid_du.max(((v[0] - u[0]).powi(2) + v[1].powi(2) + v[2].powi(2)).sqrt());
    }
    let pts = &sim.solids[0].body.points;
    let mut max_point_dx = 0.0f64;
    let mut max_point_du = 0.0f64;
    for (p, x) in pts.position.iter().enumerate() {
        let want = [x0[p][0] + u[0] * t, x0[p][1], x0[p][2]];
        for a in 0..3 {
            max_point_dx = max_point_dx.max((x[a] - want[a]).abs());
            max_point_du = max_point_du.max((pts.velocity[p][a] - u[a]).abs());
        }
    }
    Measured {
        steps,
        max_dp_rel,
        max_point_dx,
        max_point_du,
        max_fluid_du,
        mass_drift: (sim.solids[0].body.points.total_mass() / solid_mass0 - 1.0).abs(),
    }
}

fn report(label: &str, m: &Measured) {
    println!(
        "verify: coupling advect {label}: {} steps, max |p/101325 - 1| = {:.3e}, block position error {:.3e} m, block |du| {:.3e} m/s, air |du| {:.3e} m/s, solid mass drift {:.2e}",
        m.steps, m.max_dp_rel, m.max_point_dx, m.max_point_du, m.max_fluid_du, m.mass_drift
    );
}

/// At rest, a prestressed copper block in air at 1 atm: nothing may move and the pressure
/// stays exactly at 101325 Pa (the solid's volume from its EOS at its own pressure matches the
/// fluid's share cell by cell; `sigma + p I` vanishes).
#[test]
fn a_copper_block_at_rest_in_air_stays_exactly_at_rest() {
    let m = advect(
        12,
        [4, 8],
        1e-4,
        0.0,
        BoundaryKind::Wall,
        SolidToCells::ShapeFunctions,
    );
    report("12^3 at rest", &m);
    assert!(m.max_dp_rel < 1e-12, "pressure error {}", m.max_dp_rel);
    assert!(
        m.max_point_du < 1e-12 && m.max_fluid_du < 1e-12,
        "velocities {} {}",
        m.max_point_du,
        m.max_fluid_du
    );
    assert!(m.max_point_dx < 1e-15, "block moved {}", m.max_point_dx);
    assert!(m.mass_drift < 1e-14);
}

/// The issue's `advect` case: block and air at 10 m/s, with the seed's S1 transfer: the block
/// translates to 1e-9 m, pressure stays at 101325 Pa within 1e-6 and no velocity departs by
/// 1e-6 m/s. The air shares each face with the volume the block carries across it
/// (`coupling::solid_face_flux`), so the air's cell volumes follow the block's exactly. The
/// point-domain transfer is reported too (not asserted).
#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_advect() {
    let d = advect(
        20,
        [6, 14],
        2e-4,
        10.0,
        BoundaryKind::Outflow,
        SolidToCells::PointDomains,
    );
    report("20^3 at 10 m/s, point-domain transfer", &d);
    let m = advect(
        20,
        [6, 14],
        2e-4,
        10.0,
        BoundaryKind::Outflow,
        SolidToCells::ShapeFunctions,
    );
    report("20^3 at 10 m/s, S1 transfer", &m);
    assert!(
        m.max_point_dx < 1e-9,
        "block position error {}",
        m.max_point_dx
    );
    assert!(
        m.max_point_du < 1e-6,
        "block velocity error {}",
        m.max_point_du
    );
    assert!(
        m.max_fluid_du < 1e-6,
        "air velocity error {}",
        m.max_fluid_du
    );
    assert!(m.max_dp_rel < 1e-6, "pressure error {}", m.max_dp_rel);
}
