//! The impulse the vertex constraints give a body is booked whole, with a PIC share in the
//! points' update too: a copper block in air sliding along a slip wall (the domain face, a
//! symmetry plane for the points) and pushed into it keeps the ledger's momentum balance to
//! round-off. (The PIC share carries the start-of-step vertex velocity, which the constraints
//! set as well as the end-of-step one.)
mod common;
use common::*;
use constitutive::SolidModel;
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{IceConfig, MomentumExchange};
use mpm::{DomainFaces, FaceCondition};

fn momentum_imbalance(flip_fraction: f64) -> (f64, f64, f64) {
    let h = 0.01;
    let grid = Grid::from_spacing([0.0; 3], [h; 3], [10, 10, 10]).unwrap();
    let copper = SolidModel::j2(117e9, 0.35, 70e6, 100e6).unwrap();
    let rho = 8930.0;
    let mut faces = DomainFaces::free();
    faces.lower[0] = FaceCondition::Symmetry;
    let u = [-10.0, 5.0, 0.0];
    let mut body = solid_box(
        &grid,
        [0.0, 3.0 * h, 3.0 * h],
        [4.0 * h, 7.0 * h, 7.0 * h],
        rho,
        copper,
        u,
        P_ATM,
        faces,
    );
    body.settings.flip_fraction = flip_fraction;
    let solid = solid_material("copper", body, solid_eos(&copper, rho));
    let config = IceConfig {
        thermal: false,
        exchange: MomentumExchange::Infinite,
        ..IceConfig::default()
    };
    let mut sim = coupled(
        &grid,
        Boundaries::uniform(BoundaryKind::Wall),
        air(),
        config,
        solid,
        |_| P_ATM,
        [0.0; 3],
    );
    let p0 = sim.solids[0].body.points.momentum();
    let scale = p0[0].hypot(p0[1]);
    for _ in 0..100 {
        sim.step_towards(1.0).unwrap();
    }
    let l = sim.ledger();
    let imbalance = l.momentum_imbalance();
    let worst = imbalance.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    (worst / scale, l.constraint_impulse[0] / scale, scale)
}

#[test]
fn a_block_pushed_along_a_slip_wall_keeps_the_momentum_balance_with_and_without_pic() {
    for flip in [1.0, 0.8, 0.0] {
        let (imbalance, constraint, scale) = momentum_imbalance(flip);
        println!(
            "FLIP fraction {flip}: momentum imbalance {imbalance:.2e} of |P0| = {scale:.3e} kg m/s, \
             the wall's impulse {constraint:.3e} of it"
        );
        // the wall took a real share of the block's momentum
        assert!(constraint > 1e-3, "{constraint}");
        assert!(imbalance < 1e-10, "FLIP fraction {flip}: {imbalance:e}");
    }
}
