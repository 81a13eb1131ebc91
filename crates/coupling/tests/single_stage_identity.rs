//! Verification 1: a fluid-only simulation through the coupling is the ice crate's own run,
//! and a solid-only one the mpm crate's, bit for bit.
mod common;
use common::*;
use constitutive::{Closure, Eos, IdealGas, SolidModel};
use coupling::{SimulationBuilder, StepKind};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit};
use mpm::{DomainFaces, FaceCondition};

fn shock_tube() -> IceSolver {
    let grid = Grid::new([0.0; 3], [1.0, 0.01, 0.01], [200, 1, 1]).unwrap();
    let gas = |g: f64| Eos::IdealGas(IdealGas::new(g, 718.0, Closure::Energy).unwrap());
    let mats = vec![
        FluidMaterial::new("air", gas(1.4)),
        FluidMaterial::new("helium", gas(1.66)),
    ];
    let mut s = IceSolver::new(
        &grid,
        Boundaries::uniform(BoundaryKind::Wall),
        mats,
        IceConfig::default(),
    )
    .unwrap();
    s.initialize(|x| {
        let left = x[0] < 0.5;
        CellInit {
            pressure: if left { 1e5 } else { 1e4 },
            materials: vec![
                MaterialInit {
                    volume_fraction: if left { 1.0 } else { 0.0 },
                    density: 1.0,
                    velocity: [0.0; 3],
                },
                MaterialInit {
                    volume_fraction: if left { 0.0 } else { 1.0 },
                    density: 0.125,
                    velocity: [0.0; 3],
                },
            ],
        }
    })
    .unwrap();
    s
}

#[test]
fn a_fluid_only_run_through_the_coupling_is_the_ice_run_bit_for_bit() {
    let t_end = 3e-4;
    let mut alone = shock_tube();
    let steps = alone.run_until(t_end).unwrap();
    let ice = shock_tube();
    let grid = Grid::new([0.0; 3], [1.0, 0.01, 0.01], [200, 1, 1]).unwrap();
    let mut sim = SimulationBuilder::new(grid, Boundaries::uniform(BoundaryKind::Wall))
        .ice(ice)
        .build()
        .unwrap();
    assert_eq!(sim.plan().kind, StepKind::FluidOnly);
    let n = sim.run_until(t_end, |_, _| Ok(())).unwrap();
    assert_eq!(n, steps);
    let coupled = sim.ice.as_ref().unwrap();
    assert_eq!(coupled.state, alone.state, "states differ");
    assert!(steps > 20);
    let mass0 = sim.ledger().initial.mass;
    assert!(
        sim.ledger().mass_drift() < 1e-14 * 200.0,
        "mass {} {mass0}",
        sim.ledger().current.mass
    );
}

#[test]
fn a_solid_only_run_through_the_coupling_is_the_mpm_run_bit_for_bit() {
    // a 1D elastic bar, fixed at x = 0, vibrating in its first mode
    let grid = Grid::new([0.0; 3], [25.0, 1.0, 1.0], [25, 1, 1]).unwrap();
    let model = SolidModel::elastic(100.0, 0.0).unwrap();
    let mut faces = DomainFaces::free().with_inactive_axes_symmetric(&grid);
    faces.lower[0] = FaceCondition::Fixed;
    let make = || {
        let mut b = solid_box(
            &grid,
            [0.0; 3],
            [25.0, 1.0, 1.0],
            1.0,
            model,
            [0.0; 3],
            0.0,
            faces,
        );
        for (x, u) in b.points.position.iter().zip(b.points.velocity.iter_mut()) {
            u[0] = 0.1 * (std::f64::consts::PI * x[0] / 50.0).sin();
        }
        b
    };
    let t_end = 2.5;
    let mut alone = make();
    let mut t = 0.0;
    let mut steps = 0;
    while t < t_end * (1.0 - 1e-12) {
        let dt = alone.stable_time_step(0.4).min(t_end - t);
        alone.step(dt, [0.0; 3]).unwrap();
        t += dt;
        steps += 1;
    }
    let mut sim = SimulationBuilder::new(grid, Boundaries::uniform(BoundaryKind::Wall))
        .solid("bar", make(), solid_eos(&model, 1.0))
        .build()
        .unwrap();
    assert_eq!(sim.plan().kind, StepKind::LagrangianOnly);
    assert_eq!(sim.run_until(t_end, |_, _| Ok(())).unwrap(), steps);
    let b = &sim.solids[0].body.points;
    assert_eq!(b.position, alone.points.position);
    assert_eq!(b.velocity, alone.points.velocity);
    assert_eq!(b.stress, alone.points.stress);
    assert_eq!(sim.time(), t);
    assert!(
        sim.last_step().unwrap().limited_by.contains("end time")
            || sim.last_step().unwrap().limited_by.contains("bar")
    );
    // the fixed end's impulse is booked: the momentum balances to round-off
    let l = sim.ledger();
    let (wall, imbalance) = (l.constraint_impulse[0], l.momentum_imbalance()[0]);
    println!("solid-only bar: the fixed end's impulse {wall:.4e}, imbalance {imbalance:.1e}");
    assert!(wall.abs() > 0.1, "{wall}");
    assert!(
        imbalance.abs() < 1e-12 * wall.abs().max(1.0),
        "{imbalance} of {wall}"
    );
}

/// Two solid bodies of different materials (a steel and an aluminium block, 4 mm cubes on a
/// 1 mm grid, thrown together at +-50 m/s): through the coupling they step in contact as
/// `mpm::contact::step_in_contact` steps them, bit for bit; they conserve momentum to
/// round-off, create no energy and come apart (measured: steel on at 13.7 m/s, aluminium
/// back at 55.5 m/s, E/E0 0.39 of kinetic and stored energy: the shared-velocity contact
/// is inelastic, and part of the energy stays in the blocks' vibration).
#[test]
fn solid_bodies_of_different_materials_meet_in_contact_and_rebound() {
    let h = 1e-3;
    let grid = Grid::from_spacing([0.0; 3], [h; 3], [24, 8, 8]).unwrap();
    let steel = SolidModel::elastic(200e9, 0.3).unwrap();
    let alu = SolidModel::elastic(70e9, 0.33).unwrap();
    let free = DomainFaces::free();
    let make = || {
        [
            solid_box(
                &grid,
                [6.0 * h, 2.0 * h, 2.0 * h],
                [10.0 * h, 6.0 * h, 6.0 * h],
                7850.0,
                steel,
                [50.0, 0.0, 0.0],
                0.0,
                free,
            ),
            solid_box(
                &grid,
                [12.0 * h, 2.0 * h, 2.0 * h],
                [16.0 * h, 6.0 * h, 6.0 * h],
                2700.0,
                alu,
                [-50.0, 0.0, 0.0],
                0.0,
                free,
            ),
        ]
    };
    let energy = |b: &[&mpm::SolidBody<SolidModel>]| -> f64 {
        b.iter()
            .map(|b| {
                let p = &b.points;
                (0..p.len())
                    .map(|i| {
                        let u = p.velocity[i];
                        0.5 * p.mass[i] * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
                    })
                    .sum::<f64>()
                    + p.internal_energy.iter().sum::<f64>()
            })
            .sum()
    };
    let t_end = 4e-5;
    let mut alone = make();
    let e0 = energy(&[&alone[0], &alone[1]]);
    let p0 = alone[0].points.momentum()[0] + alone[1].points.momentum()[0];
    let mut t = 0.0;
    let mut steps = 0;
    while t < t_end * (1.0 - 1e-12) {
        let dt = alone
            .iter()
            .map(|b| b.stable_time_step(0.4))
            .fold(f64::INFINITY, f64::min)
            .min(t_end - t);
        mpm::contact::step_in_contact(&mut alone, dt, [0.0; 3]).unwrap();
        t += dt;
        steps += 1;
    }
    let [a, b] = make();
    let mut sim = SimulationBuilder::new(grid, Boundaries::uniform(BoundaryKind::Wall))
        .solid("steel block", a, solid_eos(&steel, 7850.0))
        .solid("aluminium block", b, solid_eos(&alu, 2700.0))
        .build()
        .unwrap();
    assert_eq!(sim.plan().kind, StepKind::LagrangianOnly);
    assert_eq!(sim.run_until(t_end, |_, _| Ok(())).unwrap(), steps);
    for (s, b) in sim.solids.iter().zip(&alone) {
        assert_eq!(s.body.points.position, b.points.position);
        assert_eq!(s.body.points.velocity, b.points.velocity);
    }
    let (a, b) = (&sim.solids[0].body.points, &sim.solids[1].body.points);
    let p: f64 = a.momentum()[0] + b.momentum()[0];
    let scale = 50.0 * (a.total_mass() + b.total_mass());
    let e1 = energy(&[&sim.solids[0].body, &sim.solids[1].body]);
    let va = a.momentum()[0] / a.total_mass();
    let vb = b.momentum()[0] / b.total_mass();
    let gap = b
        .position
        .iter()
        .map(|x| x[0])
        .fold(f64::INFINITY, f64::min)
        - a.position
            .iter()
            .map(|x| x[0])
            .fold(f64::NEG_INFINITY, f64::max);
    println!(
        "verify: coupling solid-only contact steel/aluminium: {steps} steps, E/E0 {:.4}, momentum change {:.1e} of M v, velocities {va:.2} / {vb:.2} m/s, gap {:.2} cells",
        e1 / e0,
        (p - p0).abs() / scale,
        gap / h
    );
    assert!((p - p0).abs() < 1e-12 * scale, "momentum {p} from {p0}");
    assert!(e1 <= 1.02 * e0, "energy {e1} of {e0}");
    // the heavier steel block goes on slowly, the aluminium one flies back: they separate
    assert!(vb > va + 10.0, "no rebound: {va} {vb}");
    assert!(gap > 0.0, "gap {gap}");
}
