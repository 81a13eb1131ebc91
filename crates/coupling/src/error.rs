//! Errors of the coupled step and the time loop: every failure names what was wrong, where
//! (cell or point) and the state found there.

use thiserror::Error;

/// What went wrong.
#[derive(Debug, Error)]
pub enum CouplingError {
    /// An array does not have the expected length.
    #[error("{what} has length {found}, expected {expected}")]
    Length {
        /// Which array.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Length found.
        found: usize,
    },
    /// A point is outside the grid.
    #[error("point {point} of body '{body}' at {position:?} is outside the grid")]
    PointOutside {
        /// Body name (empty when not known at that level).
        body: String,
        /// Point index.
        point: usize,
        /// Its position.
        position: [f64; 3],
    },
    /// The simulation was assembled inconsistently.
    #[error("invalid coupled set-up: {0}")]
    Setup(String),
    /// The Eulerian solver failed.
    #[error("Eulerian step: {0}")]
    Ice(#[from] ice::IceError),
    /// A Lagrangian body failed.
    #[error("body '{body}': {source}")]
    Mpm {
        /// Body name.
        body: String,
        /// The body's error.
        source: mpm::MpmError,
    },
    /// A non-finite value appeared in a conserved total after a step.
    #[error("non-finite {what} after the step")]
    NonFinite {
        /// Which total or field.
        what: String,
    },
    /// A time step below the smallest allowed one.
    #[error("time step {dt:e} s fell below the minimum {min:e} s (limited by {stage})")]
    TimeStepTooSmall {
        /// The step proposed.
        dt: f64,
        /// The floor.
        min: f64,
        /// The stage whose limit gave it.
        stage: String,
    },
    /// A step failed and kept failing at smaller time steps.
    #[error(
        "step {step} at t = {time:e} s failed {attempts} times (last dt = {dt:e} s); last failure: {last}"
    )]
    StepFailed {
        /// Step number.
        step: usize,
        /// Time at the start of the step.
        time: f64,
        /// Attempts made.
        attempts: usize,
        /// Last dt tried.
        dt: f64,
        /// The last failure, which names the cell or point and its state.
        last: Box<CouplingError>,
    },
    /// The checkpoint hook failed.
    #[error("checkpoint: {0}")]
    Checkpoint(String),
    /// Putting a failed step's start back failed: a step taken again from the retry copy
    /// ([`crate::TimeStepControl::retry_copy_every`]) failed though it had succeeded. The
    /// state is then not one the run passed through, so no checkpoint is written of it.
    #[error(
        "taking a step of {dt:e} s again from the retry copy failed, though it succeeded before: {last}"
    )]
    RetryReplay {
        /// The step taken again.
        dt: f64,
        /// Its failure.
        last: Box<CouplingError>,
    },
}
