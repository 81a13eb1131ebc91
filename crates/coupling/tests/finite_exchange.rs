//! The coupled step with a finite momentum-exchange coefficient (drag) between the air and a
//! copper block, against the same step with the infinite (common-velocity) exchange: a block
//! moving through still air in a closed box conserves total momentum to round-off (the
//! ledger's imbalance, which counts the walls' impulse), hands momentum to the air, and less
//! of it the weaker the drag; and a block translating together with the air stays with it.
mod common;
use common::*;
use constitutive::SolidModel;
use coupling::Simulation;
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{IceConfig, MomentumExchange};
use mpm::DomainFaces;

fn block_in_air(block_u: f64, air_u: f64, exchange: MomentumExchange, wall: bool) -> Simulation {
    let h = 0.01;
    let n = 12;
    let grid = Grid::from_spacing([0.0; 3], [h; 3], [n, n, n]).unwrap();
    let copper = SolidModel::j2(117e9, 0.35, 70e6, 100e6).unwrap();
    let rho = 8930.0;
    let body = solid_box(
        &grid,
        [4.0 * h; 3],
        [8.0 * h; 3],
        rho,
        copper,
        [block_u, 0.0, 0.0],
        P_ATM,
        DomainFaces::free(),
    );
    let solid = solid_material("copper", body, solid_eos(&copper, rho));
    let config = IceConfig {
        thermal: false,
        exchange,
        ..IceConfig::default()
    };
    let kind = if wall {
        BoundaryKind::Wall
    } else {
        BoundaryKind::Outflow
    };
    coupled(
        &grid,
        Boundaries::uniform(kind),
        air(),
        config,
        solid,
        |_| P_ATM,
        [air_u, 0.0, 0.0],
    )
}

fn finite(k: f64) -> MomentumExchange {
    MomentumExchange::Finite(vec![0.0, k, k, 0.0])
}

fn block_momentum(sim: &Simulation) -> f64 {
    let p = &sim.solids[0].body.points;
    p.mass.iter().zip(&p.velocity).map(|(m, v)| m * v[0]).sum()
}

#[test]
fn a_block_dragging_through_still_air_conserves_momentum() {
    let mut handed = Vec::new();
    for (label, exchange) in [
        ("K = 1e7", finite(1e7)),
        ("K = 1e10", finite(1e10)),
        ("infinite", MomentumExchange::Infinite),
    ] {
        let mut sim = block_in_air(10.0, 0.0, exchange, true);
        let p0 = block_momentum(&sim);
        for _ in 0..40 {
            sim.step_towards(1.0).unwrap();
        }
        let imbalance = sim.ledger().momentum_imbalance();
        let given = p0 - block_momentum(&sim);
        println!(
            "verify: coupling finite exchange {label}, block through still air: block gave {given:.4e} of {p0:.4e} kg m/s, momentum imbalance {:.2e}",
            imbalance[0]
        );
        assert!(
            imbalance.iter().all(|x| x.abs() < 1e-10 * p0),
            "{label}: imbalance {imbalance:?}"
        );
        assert!(given > 0.0, "{label}: the block gained momentum ({given})");
        handed.push(given);
    }
    assert!(
        handed[0] < handed[1] && handed[1] < handed[2],
        "weaker drag must hand less momentum: {handed:?}"
    );
}

/// A block and the air around it translating together at 10 m/s under a finite exchange stay
/// together: over 500 steps no point of the block departs from 10 m/s by more than 1e-4 of
/// it (K = 1e7) or 1e-8 of it (K = 1e10). Measured: 6.7e-4 and 1.4e-9 m/s. (With a trace of 1e-8 of a cell of air left inside the block, the trace was not held
/// to it and the pair went unstable within about 20 steps at K = 1e7; the block's cells now
/// start without air.)
#[test]
fn a_block_and_air_translating_together_stay_together_under_a_finite_exchange() {
    for (k, tolerance) in [(1e7, 1e-4), (1e10, 1e-8)] {
        let mut sim = block_in_air(10.0, 10.0, finite(k), false);
        let mut worst = 0.0f64;
        for _ in 0..500 {
            sim.step_towards(1.0).unwrap();
            for u in &sim.solids[0].body.points.velocity {
                worst = worst.max((u[0] - 10.0).abs().max(u[1].abs()).max(u[2].abs()));
            }
        }
        println!(
            "verify: coupling finite exchange K = {k:e}, block and air translating together at 10 m/s: 500 steps, largest block velocity error {worst:.3e} m/s"
        );
        assert!(worst < tolerance * 10.0, "K {k}: velocity error {worst}");
    }
}
