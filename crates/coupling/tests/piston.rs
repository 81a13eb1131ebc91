//! Verification 4 (Uintah's pistonValidation): a stiff, heavy solid piston moving at 10 m/s
//! compresses a column of ideal gas closed by a wall. The column-mean pressure must follow
//! the adiabat `p = p0 (h0 / h)^gamma` (h the actual gap between piston face and wall; with
//! the prescribed speed `h = h0 - v t`) within 2% until it stops.
mod common;
use common::*;
use constitutive::{Closure, Eos, IdealGas, SolidModel};
use coupling::SolidToCells;
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{IceConfig, MomentumExchange};
use mpm::DomainFaces;

struct Measured {
    steps: usize,
    worst: f64,
    compression: f64,
    piston_speed_change: f64,
    mass_drift: f64,
}

fn piston(cells_per_m: usize, travel: f64, transfer: SolidToCells) -> Measured {
    let gamma = 1.4;
    let h = 1.0 / cells_per_m as f64;
    let (behind, thick, h0) = (0.2, 0.04, 0.5);
    let length = behind + thick + h0;
    let n = (length / h).round() as usize;
    let grid = Grid::from_spacing([0.0; 3], [h, h, h], [n, 1, 1]).unwrap();
    let v = 10.0;
    let steel = SolidModel::elastic(200e9, 0.29).unwrap();
    let rho = 1e7; // heavy: the gas barely slows it
    let faces = DomainFaces::free().with_inactive_axes_symmetric(&grid);
    let body = solid_box(
        &grid,
        [behind, 0.0, 0.0],
        [behind + thick, h, h],
        rho,
        steel,
        [v, 0.0, 0.0],
        P_ATM,
        faces,
    );
    let solid = solid_material("piston", body, solid_eos(&steel, rho));
    let gas = Eos::IdealGas(
        IdealGas::new(
            gamma,
            718.0,
            Closure::Isentrope {
                rho_ref: 1.2,
                p_ref: P_ATM,
            },
        )
        .unwrap(),
    );
    let config = IceConfig {
        thermal: false,
        exchange: MomentumExchange::Infinite,
        ..IceConfig::default()
    };
    let b = Boundaries::uniform(BoundaryKind::Wall);
    let mut sim = coupled_with(&grid, b, gas, config, solid, |_| P_ATM, [0.0; 3], transfer);
    let face0 = behind + thick;
    let t_end = travel * h0 / v;
    let mut worst = 0.0f64;
    let mut steps = 0;
    let mut next = 0.1 * t_end;
    while sim.time() < t_end * (1.0 - 1e-12) {
        sim.step_towards(t_end).unwrap();
        steps += 1;
        if sim.time() >= next {
            next += 0.1 * t_end;
            let pts = &sim.solids[0].body.points;
            let front = pts.position.iter().map(|x| x[0]).fold(f64::MIN, f64::max) + 0.25 * h;
            let gap = length - front;
            let want = P_ATM * (h0 / gap).powf(gamma);
            // column mean over the cells wholly in the gas ahead of the piston (one cell of margin)
            let ice = sim.ice.as_ref().unwrap();
            let lay = ice.layout();
            let cells: Vec<usize> = (0..lay.num_cells())
                .filter(|&c| lay.center(c)[0] > front + 1.5 * h)
                .collect();
            let mean = cells.iter().map(|&c| ice.pressure(c)).sum::<f64>() / cells.len() as f64;
            let err = (mean - want).abs() / want;
            let gas_mass: f64 = (0..lay.num_cells())
                .filter(|&c| lay.center(c)[0] > front - 1.0 * h)
                .map(|c| ice.state.mass[c])
                .sum();
            let behind_mass: f64 = (0..lay.num_cells())
                .filter(|&c| lay.center(c)[0] < front - thick - 1.0 * h)
                .map(|c| ice.state.mass[c])
                .sum();
            println!(
                "piston   gas ahead {gas_mass:.6e} kg (initially {:.6e}), behind {behind_mass:.6e} (initially {:.6e})",
                1.2 * h0 * h * h,
                1.2 * behind * h * h
            );
            println!(
                "piston t = {:.4e} s gap {:.4} m (prescribed {:.4}) p = {:.6e} Pa, adiabat {:.6e}, error {:.3e}",
                sim.time(),
                gap,
                h0 - v * sim.time(),
                mean,
                want,
                err
            );
            assert!(
                (face0 + v * sim.time() - front).abs() < 0.5 * h,
                "the piston does not follow its prescribed path"
            );
            worst = worst.max(err);
        }
    }
    let vmean = sim.solids[0].body.points.momentum()[0] / sim.solids[0].body.points.total_mass();
    Measured {
        steps,
        worst,
        compression: h0 / (h0 - v * t_end),
        piston_speed_change: (vmean - v).abs() / v,
        mass_drift: sim.ledger().mass_drift(),
    }
}

fn report(label: &str, m: &Measured) {
    println!(
        "verify: coupling piston {label}: {} steps to compression h0/h = {:.3}, worst |p_mean/p_adiabat - 1| = {:.3e}, piston speed change {:.2e}, mass drift {:.2e}",
        m.steps, m.compression, m.worst, m.piston_speed_change, m.mass_drift
    );
}

/// Fast size: the coupled run is stable, conserves mass to round-off and the heavy piston keeps
/// its speed (within 0.1%); the pressure follows the adiabat within 2%. `verify_piston` checks
/// the adiabat at 5 mm.
#[test]
fn a_heavy_piston_runs_into_a_gas_column_conserving_mass() {
    let m = piston(100, 0.5, SolidToCells::ShapeFunctions);
    report("dx = 1 cm", &m);
    assert!(m.mass_drift < 1e-12, "mass drift {}", m.mass_drift);
    assert!(
        m.piston_speed_change < 1e-3,
        "piston speed change {}",
        m.piston_speed_change
    );
    assert!(m.worst < 0.02, "worst relative error {}", m.worst);
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_piston() {
    let m = piston(200, 0.5, SolidToCells::ShapeFunctions);
    report("dx = 5 mm, S1 transfer", &m);
    assert!(m.worst < 0.02, "worst relative error {}", m.worst);
    assert!(m.mass_drift < 1e-12, "mass drift {}", m.mass_drift);
}
