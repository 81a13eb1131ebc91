//! A step that keeps failing is retried a bounded number of times at smaller steps; then the
//! run stops after the checkpoint hook has seen the last good state, with a diagnostic that
//! names the point and its state.
mod common;
use common::*;
use constitutive::SolidModel;
use coupling::{CheckpointReason, CouplingError, Numerics, SimulationBuilder, TimeStepControl};
use grid::{Boundaries, BoundaryKind, Grid};
use mpm::DomainFaces;

/// A block touching the upper x face of a 4^3 grid, flying out of it at 1 km/s.
fn flying_block() -> (Grid, SolidModel, mpm::SolidBody<SolidModel>) {
    let grid = Grid::new([0.0; 3], [1.0, 1.0, 1.0], [4, 4, 4]).unwrap();
    let model = SolidModel::elastic(1e6, 0.3).unwrap();
    let body = solid_box(
        &grid,
        [0.5, 0.25, 0.25],
        [1.0, 0.75, 0.75],
        1000.0,
        model,
        [1e3, 0.0, 0.0],
        0.0,
        DomainFaces::free(),
    );
    (grid, model, body)
}

#[test]
fn a_point_leaving_the_grid_stops_the_run_after_bounded_retries_with_a_checkpoint() {
    let (grid, model, body) = flying_block();
    let control = TimeStepControl {
        max_retries: 3,
        ..TimeStepControl::default()
    };
    let mut sim = SimulationBuilder::new(grid, Boundaries::uniform(BoundaryKind::Outflow))
        .solid("block", body, solid_eos(&model, 1000.0))
        .numerics(Numerics {
            time_step: control,
            ..Numerics::default()
        })
        .build()
        .unwrap();
    let before = sim.solids[0].body.points.position.clone();
    let mut saved = None;
    let err = sim
        .run_until(1.0, |reason, s| {
            assert_eq!(reason, CheckpointReason::Failure);
            saved = Some(s.solids[0].body.points.position.clone());
            Ok(())
        })
        .unwrap_err();
    match &err {
        CouplingError::StepFailed {
            attempts,
            last,
            step,
            ..
        } => {
            assert_eq!(*attempts, 4);
            // the first step moves the points out; the next one finds them outside
            assert_eq!(*step, 1);
            let text = last.to_string();
            assert!(
                text.contains("block") && text.contains("outside the grid"),
                "{text}"
            );
        }
        e => panic!("unexpected error {e}"),
    }
    // the checkpoint saw the state before the failing step, and the simulation is left in it
    let saved = saved.unwrap();
    assert_eq!(sim.solids[0].body.points.position, saved);
    assert_ne!(saved, before);
    assert_eq!(sim.steps(), 1);
    assert_eq!(sim.retries(), 4);
    println!("diagnostic: {err}");
}

/// The flying block of the test above with air around it, with retries at most
/// `max_retries` times per step and a retry copy every `every` steps.
fn block_in_air(max_retries: usize, every: usize) -> coupling::Simulation {
    let (grid, model, body) = flying_block();
    let numerics = Numerics {
        time_step: TimeStepControl {
            max_retries,
            retry_copy_every: every,
            ..TimeStepControl::default()
        },
        ..Numerics::default()
    };
    coupled_with_numerics(
        &grid,
        Boundaries::uniform(BoundaryKind::Outflow),
        air(),
        ice::IceConfig::default(),
        solid_material("block", body, solid_eos(&model, 1000.0)),
        |_| 101325.0,
        [0.0; 3],
        numerics,
    )
}

#[test]
fn a_failed_coupled_step_leaves_the_air_as_the_last_accepted_step_left_it() {
    // every retry of a step fails (a point outside the grid), and the air must stay as the
    // step before left it
    let mut sim = block_in_air(3, 32);
    let mut reference = sim.clone();
    let mut saved = None;
    let err = sim
        .run_until(1.0, |_, s| {
            saved = Some(s.ice.as_ref().unwrap().state.clone());
            Ok(())
        })
        .unwrap_err();
    let CouplingError::StepFailed { step, .. } = err else {
        panic!("unexpected error {err}")
    };
    assert!(step >= 1);
    for _ in 0..step {
        reference.step_towards(1.0).unwrap();
    }
    let accepted = &reference.ice.as_ref().unwrap().state;
    assert_eq!(saved.as_ref(), Some(accepted));
    assert_eq!(&sim.ice.as_ref().unwrap().state, accepted);
    // the earlier steps were retried too (and succeeded), the same in both runs
    assert_eq!(sim.retries(), reference.retries() + 4);
    println!(
        "failed at step {step}; retries before it {}",
        reference.retries()
    );
}

#[test]
fn retries_from_a_copy_some_steps_back_give_the_numbers_of_a_copy_every_step() {
    // the steps of the flying block are retried at several steps; putting back a copy
    // several steps old and taking the steps since again must reproduce the state before
    // the failed step exactly, as a copy taken every step does
    let runs: Vec<_> = [1usize, 2, 32]
        .into_iter()
        .map(|every| {
            let mut sim = block_in_air(12, every);
            let mut states = Vec::new();
            let mut retries = Vec::new();
            while let Ok(step) = sim.step_towards(1.0) {
                retries.push(step.retries);
                states.push((
                    sim.ice.as_ref().unwrap().state.clone(),
                    sim.solids[0].body.points.clone(),
                ));
            }
            (states, retries, sim.ice.as_ref().unwrap().state.clone())
        })
        .collect();
    let (states, retries, end) = &runs[0];
    println!("retries per accepted step: {retries:?}");
    // a step after the first was retried: its retries replayed the steps before it
    assert!(retries.iter().skip(1).any(|&r| r > 0), "{retries:?}");
    for (other, every) in runs[1..].iter().zip([2, 32]) {
        assert_eq!(&other.1, retries, "copy every {every}");
        assert!(&other.0 == states, "copy every {every}: states differ");
        assert!(
            &other.2 == end,
            "copy every {every}: state after the failure differs"
        );
    }
}

#[test]
fn a_state_changed_from_outside_and_announced_is_where_the_retries_start() {
    // the points are given a sideways push between steps 3 and 4; the later retries must
    // start from the pushed state, as they do with a copy every step
    let run = |every: usize| {
        let mut sim = block_in_air(12, every);
        for _ in 0..3 {
            sim.step_towards(1.0).unwrap();
        }
        for u in sim.solids[0].body.points.velocity.iter_mut() {
            u[1] += 1.0;
        }
        sim.state_replaced();
        let mut states = Vec::new();
        while sim.step_towards(1.0).is_ok() {
            states.push(sim.solids[0].body.points.clone());
        }
        (states, sim.retries())
    };
    let (every_step, retries) = run(1);
    let (every_64, retries_64) = run(64);
    assert!(retries > 3, "{retries}");
    assert_eq!(retries_64, retries);
    assert!(
        every_64 == every_step,
        "the retries started from a stale copy"
    );
}
