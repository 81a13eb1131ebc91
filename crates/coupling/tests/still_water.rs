//! Verification 3: still water with an immersed, neutrally buoyant elastic block at rest,
//! with gravity: the velocities stay below 1e-6 m/s over 1000 steps and the pressure stays
//! hydrostatic within 0.5%.
mod common;
use common::*;
use constitutive::{Closure, Eos, SolidModel, StiffenedGas};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{IceConfig, MomentumExchange};
use mpm::DomainFaces;

fn still_water(n: [usize; 3], steps: usize, with_block: bool, slip: bool) -> (f64, f64, f64) {
    let h = 0.01;
    let grid = Grid::from_spacing([0.0; 3], [h; 3], n).unwrap();
    let g = -9.81;
    let water = StiffenedGas::new(
        4.4,
        6e8,
        4186.0,
        Closure::Isentrope {
            rho_ref: 1000.0,
            p_ref: P_ATM,
        },
    )
    .unwrap();
    let height = n[2] as f64 * h;
    // hydrostatic pressure with the water's own density, integrated from the free top at 1 atm
    let hydro = |z: f64| {
        let mut p = P_ATM;
        let m = 200;
        let dz = (height - z) / m as f64;
        for _ in 0..m {
            let rho = water.density(p, 0.0).unwrap();
            let mid = p + 0.5 * rho * (-g) * dz;
            p += water.density(mid, 0.0).unwrap() * (-g) * dz;
        }
        p
    };
    let zc = 0.5 * height;
    let rho_b = water.density(hydro(zc), 0.0).unwrap();
    let rubber = SolidModel::elastic(1e8, 0.45).unwrap();
    let faces = DomainFaces::all_symmetry().with_inactive_axes_symmetric(&grid);
    let lo = [2.0 * h, 0.0, zc - 2.0 * h];
    let hi = [(n[0] as f64 - 2.0) * h, n[1] as f64 * h, zc + 2.0 * h];
    let mut body = solid_box(&grid, lo, hi, rho_b, rubber, [0.0; 3], 0.0, faces);
    for (x, s) in body
        .points
        .position
        .iter()
        .zip(body.points.stress.iter_mut())
    {
        let p = hydro(x[2]);
        *s = [-p, -p, -p, 0.0, 0.0, 0.0];
    }
    // the equilibration EOS through (rho_b, p(zc)) with the rubber's bulk modulus
    let k = 1e8 / (3.0 * (1.0 - 2.0 * 0.45));
    let bulk = constitutive::LinearBulk::new(rho_b, hydro(zc), k).unwrap();
    // The block at rest under its hydrostatic prestress: each point's density is the EOS's
    // at its own pressure (compressed below the centre, expanded above), as the water's is.
    for (m, (v, x)) in body
        .points
        .mass
        .iter_mut()
        .zip(body.points.volume.iter().zip(&body.points.position))
    {
        *m = v * bulk.density(hydro(x[2]), 0.0).unwrap();
    }
    let eos = constitutive::SolidEos::new(Eos::LinearBulk(bulk), 0.0).unwrap();
    let solid = solid_material("block", body, eos);
    let config = IceConfig {
        thermal: false,
        exchange: MomentumExchange::Infinite,
        gravity: [0.0, 0.0, g],
        ..IceConfig::default()
    };
    let b = Boundaries::uniform(BoundaryKind::Wall);
    let mut sim = if with_block {
        coupled_with_numerics(
            &grid,
            b,
            Eos::StiffenedGas(water),
            config,
            solid,
            |x| hydro(x[2]),
            [0.0; 3],
            coupling::Numerics {
                solid_slip: slip,
                ..coupling::Numerics::default()
            },
        )
    } else {
        let ice = ice_around(
            &grid,
            b,
            Eos::StiffenedGas(water),
            config,
            &vec![0.0; grid.num_cells()],
            |x| hydro(x[2]),
            [0.0; 3],
            0.0,
        );
        coupling::SimulationBuilder::new(grid, b)
            .ice(ice)
            .build()
            .unwrap()
    };
    // the largest speeds and pressure error over every step, not only at the end
    let (mut umax, mut umax_s, mut dp) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..steps {
        sim.step_towards(1.0).unwrap();
        let ice = sim.ice.as_ref().unwrap();
        for c in 0..grid.num_cells() {
            // where there is water: the cells the block fills start without any, and what
            // advection leaves there (1e-30 kg/m3, its velocity the quotient of two
            // round-off residues) is no water
            let u = ice.velocity(c);
            if ice.volume_fraction(0, c) >= 1e-6 {
                umax = umax.max((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt());
            }
            let z = ice.layout().center(c)[2];
            dp = dp.max((ice.pressure(c) / hydro(z) - 1.0).abs());
        }
        if let Some(s) = sim.solids.first() {
            for u in &s.body.points.velocity {
                umax_s = umax_s.max((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt());
            }
        }
    }
    (umax, umax_s, dp)
}

/// Fast size. The pressure must be hydrostatic within the 0.5%, the water alone must
/// stay at rest (below 1e-9 m/s: the Eulerian solver balances its hydrostatic column), and
/// with the block the velocities of water and block stay below the 1e-6 m/s at every
/// step, with the seed's locked exchange and with free slip (the default). The block is
/// seeded at rest under its hydrostatic prestress (each point's density the EOS's at its own
/// depth), and its reference pressure in a cell is the cell pressure plus its points' excess
/// over the fluid pressure around them, so points that reach a cell from another depth do not
/// push on it. The cells the block fills hold no water: a trace of 1e-8 of a cell there
/// overfilled them, the rubber took it up as a compression of 1e-8 (3.3 Pa), and the block
/// rang at 1.1e-6 m/s and the water in its skin cells at 2.3e-6 m/s. The water's speed is
/// taken where it holds at least 1e-6 of a cell.
///
/// Measured: 1.7e-10 m/s (water) and 2.2e-10 m/s (block) with free slip, 8.4e-11 and
/// 1.2e-10 m/s locked.
#[test]
fn still_water_with_an_immersed_block_stays_nearly_at_rest() {
    let (u0, _, dp0) = still_water([8, 1, 12], 1000, false, true);
    println!(
        "verify: ice alone, still water 8x12, 1000 steps: max |u| {u0:.3e} m/s, max |p/p_hydro - 1| {dp0:.3e}"
    );
    let (uf, us, dp) = still_water([8, 1, 12], 1000, true, false);
    println!(
        "verify: coupling still water 8x12, locked exchange, 1000 steps: max |u| fluid {uf:.3e} m/s, block {us:.3e} m/s, max |p/p_hydro - 1| {dp:.3e}"
    );
    let (sf, ss, sp) = still_water([8, 1, 12], 1000, true, true);
    println!(
        "verify: coupling still water 8x12, free slip, 1000 steps: max |u| fluid {sf:.3e} m/s, block {ss:.3e} m/s, max |p/p_hydro - 1| {sp:.3e}"
    );
    assert!(
        dp < 5e-3 && dp0 < 5e-3 && sp < 5e-3,
        "pressure {dp} {sp} (ice alone {dp0})"
    );
    assert!(u0 < 1e-9, "water alone moves: {u0}");
    assert!(uf < 1e-6 && us < 1e-6, "velocities {uf} {us}");
    assert!(sf < 1e-6 && ss < 1e-6, "velocities with slip {sf} {ss}");
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_still_water() {
    for slip in [false, true] {
        let (uf, us, dp) = still_water([16, 1, 24], 1000, true, slip);
        let exchange = if slip { "free slip" } else { "locked exchange" };
        println!(
            "verify: coupling still water 16x24, {exchange}, 1000 steps: max |u| fluid {uf:.3e} m/s, block {us:.3e} m/s, max |p/p_hydro - 1| {dp:.3e}"
        );
        assert!(dp < 5e-3, "pressure {dp}");
        assert!(uf < 1e-6 && us < 1e-6, "velocities {uf} {us}");
    }
}
