//! A kept step start ([`IceSolver::keep_step_start`]) lets a step be undone without a copy:
//! the state, boundary impulse, outflow and energy floor come back bit for bit, whether the
//! step completed, stopped before its advection, or failed in it; and a kept start changes no
//! result.
mod common;
use common::*;
use ice::IceSolver;
use ice::exact_riemann::RiemannSide;

/// Sod's tube, two materials (thermal), with outflow ends.
fn sod() -> IceSolver {
    let l = RiemannSide {
        rho: 1.0,
        u: 0.0,
        p: 1e5,
        gamma: 1.4,
        p_inf: 0.0,
    };
    let r = RiemannSide {
        rho: 0.125,
        p: 1e4,
        ..l
    };
    shock_tube(100, 1.0, 0.5, l, r, true, ice::IceConfig::default())
}

/// Everything a step changes.
fn record(s: &IceSolver) -> (ice::IceState, [f64; 3], ice::BoundaryOutflow, f64) {
    (
        s.state.clone(),
        s.boundary_impulse,
        s.boundary_outflow,
        s.energy_floor_added,
    )
}

fn step(s: &mut IceSolver) -> f64 {
    let dt = s.stable_dt().unwrap();
    s.step_eulerian(dt).unwrap();
    dt
}

#[test]
fn a_completed_step_is_undone_bit_for_bit_and_the_run_goes_on_as_without_the_start_kept() {
    let mut plain = sod();
    let mut kept = sod();
    kept.keep_step_start(true);
    for n in 0..40 {
        let before = record(&kept);
        let dt = step(&mut kept);
        if n % 3 == 0 {
            // undo and take the step again: the same numbers as the plain run's step
            assert!(kept.undo_step());
            assert_eq!(record(&kept), before, "step {n} not undone");
            kept.step_eulerian(dt).unwrap();
        }
        kept.commit_step();
        step(&mut plain);
        assert_eq!(record(&kept), record(&plain), "step {n}");
    }
    // the waves have reached the open ends: something has flowed out
    assert!(plain.state.time > 0.0 && plain.boundary_impulse[0] != 0.0);
}

#[test]
fn a_step_stopped_before_its_advection_is_undone() {
    let mut s = sod();
    s.keep_step_start(true);
    for _ in 0..5 {
        step(&mut s);
        s.commit_step();
    }
    let before = record(&s);
    let dt = s.stable_dt().unwrap();
    s.step_to_advection(dt, &mut []).unwrap();
    assert!(s.undo_step());
    assert_eq!(record(&s), before);
    // the step taken afterwards is the one the undone step would have been
    let mut reference = s.clone();
    s.step_eulerian(dt).unwrap();
    reference.keep_step_start(false);
    reference.step_eulerian(dt).unwrap();
    assert_eq!(record(&s), record(&reference));
}

#[test]
fn a_step_that_fails_in_its_advection_is_undone() {
    // a step 40 times the stable one empties cells faster than they hold: the advection
    // finds a negative mass after it has begun writing the new state
    let mut s = sod();
    s.keep_step_start(true);
    for _ in 0..10 {
        step(&mut s);
        s.commit_step();
    }
    let before = record(&s);
    let dt = 40.0 * s.stable_dt().unwrap();
    let err = s.step_eulerian(dt).unwrap_err();
    println!("failure: {err}");
    assert!(s.undo_step());
    assert_eq!(record(&s), before);
    let mut reference = s.clone();
    let dt = s.stable_dt().unwrap();
    s.step_eulerian(dt).unwrap();
    reference.keep_step_start(false);
    reference.step_eulerian(dt).unwrap();
    assert_eq!(record(&s), record(&reference));
}

#[test]
fn nothing_is_undone_without_a_kept_start_or_after_a_commit() {
    let mut s = sod();
    step(&mut s);
    let after = record(&s);
    assert!(!s.undo_step());
    assert_eq!(record(&s), after);
    s.keep_step_start(true);
    step(&mut s);
    s.commit_step();
    let after = record(&s);
    assert!(!s.undo_step());
    assert_eq!(record(&s), after);
}
