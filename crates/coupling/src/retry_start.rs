//! Where a failed step's retries start from, at a small cost per step.
//!
//! A retried step must start from the state before it. Copying the whole state every step
//! costs as much as half a step of the material points, so:
//! - a scene of Eulerian materials alone copies nothing: the Eulerian solver keeps the state
//!   its step started from and puts it back ([`ice::IceSolver::undo_step`]);
//! - a scene with material points or plates copies the Eulerian state and the points only
//!   every [`TimeStepControl::retry_copy_every`] accepted steps, and keeps the steps accepted
//!   since. A failed step puts that copy back and takes those steps again: the step is a
//!   function of the state and `dt` alone (the same property that makes a restart continue
//!   bit for bit), so this reproduces the state before the failed step exactly. The state
//!   reached is then copied, so the next retry of the same step need not replay again.
//!   (The cell views of the Lagrangian materials, which the Eulerian stage's time-step limit
//!   reads, are then those of the step taken again rather than the failed attempt's; the
//!   retried step is the same either way unless that limit falls below the retry's cap.)
//!
//! [`TimeStepControl::retry_copy_every`]: crate::TimeStepControl::retry_copy_every

use crate::simulation::{PlateMaterial, SolidMaterial};

/// The Eulerian state with the accumulators its step changes: boundary impulse, outflow,
/// energy added by the floor.
type EulerianCopy = (ice::IceState, [f64; 3], ice::BoundaryOutflow, f64);

/// A copy of the state some accepted steps ago and those steps (module docs).
#[derive(Debug, Clone, Default)]
pub(crate) struct RetryStart {
    /// Whether the copy below is of a state this run passed through (none yet, or the state
    /// was replaced from outside since).
    valid: bool,
    eulerian: Option<EulerianCopy>,
    /// Per solid: its points and its step count.
    solids: Vec<(mpm::SolidPoints, usize)>,
    plates: Vec<mpm::plate_points::PlatePoints>,
    /// The steps accepted since the copy, in order.
    since: Vec<f64>,
}

impl RetryStart {
    /// Forgets the copy (the state was replaced from outside).
    pub(crate) fn invalidate(&mut self) {
        self.valid = false;
        self.since.clear();
    }

    /// Before a step: copies the state when there is no valid copy or `every` steps have
    /// been accepted since the last one, reusing the copy's memory.
    pub(crate) fn refresh(
        &mut self,
        every: usize,
        ice: Option<&ice::IceSolver>,
        solids: &[SolidMaterial],
        plates: &[PlateMaterial],
    ) {
        if self.valid && self.since.len() < every.max(1) {
            return;
        }
        self.copy(ice, solids, plates);
    }

    /// Copies the state now.
    pub(crate) fn copy(
        &mut self,
        ice: Option<&ice::IceSolver>,
        solids: &[SolidMaterial],
        plates: &[PlateMaterial],
    ) {
        match (ice, &mut self.eulerian) {
            (None, e) => *e = None,
            (Some(ice), Some(e)) => {
                e.0.clone_from(&ice.state);
                e.1 = ice.boundary_impulse;
                e.2 = ice.boundary_outflow;
                e.3 = ice.energy_floor_added;
            }
            (Some(ice), e) => {
                *e = Some((
                    ice.state.clone(),
                    ice.boundary_impulse,
                    ice.boundary_outflow,
                    ice.energy_floor_added,
                ))
            }
        }
        self.solids.resize_with(solids.len(), Default::default);
        for (to, b) in self.solids.iter_mut().zip(solids) {
            to.0.clone_from(&b.body.points);
            to.1 = b.body.steps_taken();
        }
        self.plates.truncate(plates.len());
        for (i, b) in plates.iter().enumerate() {
            match self.plates.get_mut(i) {
                Some(to) => to.clone_from(&b.body.points),
                None => self.plates.push(b.body.points.clone()),
            }
        }
        self.since.clear();
        self.valid = true;
    }

    /// A step of `dt` was accepted.
    pub(crate) fn accepted(&mut self, dt: f64) {
        if self.valid {
            self.since.push(dt);
        }
    }

    /// Puts the copy back; returns the steps to take again to reach the state before the
    /// failed step, or `None` without a valid copy.
    pub(crate) fn put_back(
        &self,
        ice: Option<&mut ice::IceSolver>,
        solids: &mut [SolidMaterial],
        plates: &mut [PlateMaterial],
    ) -> Option<&[f64]> {
        if !self.valid {
            return None;
        }
        if let (Some(ice), Some(e)) = (ice, &self.eulerian) {
            ice.state.clone_from(&e.0);
            ice.boundary_impulse = e.1;
            ice.boundary_outflow = e.2;
            ice.energy_floor_added = e.3;
            ice.commit_step();
        }
        for (b, (points, steps)) in solids.iter_mut().zip(&self.solids) {
            b.body.points.clone_from(points);
            b.body.set_steps_taken(*steps);
        }
        for (b, points) in plates.iter_mut().zip(&self.plates) {
            b.body.points.clone_from(points);
        }
        Some(&self.since)
    }
}
