//! The time step: the smallest stable limit over every active stage (acoustic or advective
//! CFL of the Eulerian step, solid wave speed, plate rotation), with the limiting stage
//! reported; adaptive (recomputed each step); after a failed step the retried step is
//! smaller by a fixed factor, and the following steps grow back towards the stable limit by
//! at most a fixed factor per step. Without failures the step is exactly the smallest limit
//! (clipped to the end time), so a single-stage run takes the same steps as that stage's own
//! driver.

use crate::error::CouplingError;

/// One stage's stability limit.
#[derive(Debug, Clone, PartialEq)]
pub struct StageLimit {
    /// Stage name, e.g. `"ice (acoustic CFL)"` or `"solid 'block' (wave speed)"`.
    pub stage: String,
    /// Largest stable step of that stage (s); `f64::INFINITY` for no limit.
    pub dt: f64,
}

/// Policy of the time-step choice and of retries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepControl {
    /// Largest step (s).
    pub dt_max: f64,
    /// Smallest step (s): a step below it stops the run with a diagnostic.
    pub dt_min: f64,
    /// Factor by which a failed step is shrunk before it is retried.
    pub retry_factor: f64,
    /// Retries of one step before the run stops (0: no retries and nothing kept for them).
    pub max_retries: usize,
    /// Largest growth of the step from one step to the next after a retry.
    pub growth: f64,
    /// With material points or plates: accepted steps between the copies of the state that
    /// a failed step's retries start from (a failure puts the copy back and takes the steps
    /// since again, which reproduces the state before it exactly). A scene of Eulerian
    /// materials alone copies nothing.
    pub retry_copy_every: usize,
}

impl Default for TimeStepControl {
    fn default() -> Self {
        TimeStepControl {
            dt_max: f64::INFINITY,
            dt_min: 1e-14,
            retry_factor: 0.5,
            max_retries: 4,
            growth: 1.2,
            retry_copy_every: 64,
        }
    }
}

/// The step chosen for the next attempt.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeStepChoice {
    /// The step (s).
    pub dt: f64,
    /// What limited it: a stage name, `"end time"`, `"dt_max"` or `"retry"`.
    pub limited_by: String,
}

impl TimeStepControl {
    /// Checks the policy.
    ///
    /// # Errors
    /// [`CouplingError::Setup`] for non-positive bounds or factors outside their ranges.
    pub fn validate(&self) -> Result<(), CouplingError> {
        let bad = |what: &str| Err(CouplingError::Setup(format!("time-step control: {what}")));
        if self.dt_max.is_nan() || self.dt_max <= 0.0 {
            return bad("dt_max must be > 0");
        }
        if !(self.dt_min > 0.0 && self.dt_min <= self.dt_max) {
            return bad("dt_min must be > 0 and <= dt_max");
        }
        if !(self.retry_factor > 0.0 && self.retry_factor < 1.0) {
            return bad("retry_factor must be in (0, 1)");
        }
        if !(self.growth >= 1.0 && self.growth.is_finite()) {
            return bad("growth must be >= 1");
        }
        if self.retry_copy_every == 0 {
            return bad("retry_copy_every must be >= 1");
        }
        Ok(())
    }

    /// The next step from the stage limits, the cap left by earlier retries (if any) and the
    /// time remaining to the end.
    ///
    /// # Errors
    /// [`CouplingError::Setup`] if no limit is finite and `dt_max` is infinite, or a limit is
    /// NaN or not positive; [`CouplingError::TimeStepTooSmall`] below `dt_min` (unless only
    /// the end time makes the step short).
    pub fn choose(
        &self,
        limits: &[StageLimit],
        cap: Option<f64>,
        remaining: f64,
    ) -> Result<TimeStepChoice, CouplingError> {
        let mut dt = self.dt_max;
        let mut by = "dt_max".to_string();
        for l in limits {
            if l.dt.is_nan() || l.dt <= 0.0 {
                return Err(CouplingError::Setup(format!(
                    "stage {} gave the stability limit {:e} s",
                    l.stage, l.dt
                )));
            }
            if l.dt < dt {
                dt = l.dt;
                by.clone_from(&l.stage);
            }
        }
        if let Some(c) = cap
            && c < dt
        {
            dt = c;
            by = format!("retry (recovering towards {by})");
        }
        if !dt.is_finite() {
            return Err(CouplingError::Setup(
                "no stage limits the time step and dt_max is infinite".into(),
            ));
        }
        if dt < self.dt_min {
            return Err(CouplingError::TimeStepTooSmall {
                dt,
                min: self.dt_min,
                stage: by,
            });
        }
        if remaining < dt {
            dt = remaining;
            by = "end time".into();
        }
        Ok(TimeStepChoice { dt, limited_by: by })
    }

    /// The cap for the step after a successful step of `dt` taken under `cap`: grown by
    /// `growth`, dropped once it no longer binds.
    pub fn relax(&self, cap: Option<f64>, dt: f64, stable: f64) -> Option<f64> {
        cap.and_then(|_| {
            let next = dt * self.growth;
            (next < stable).then_some(next)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> Vec<StageLimit> {
        vec![
            StageLimit {
                stage: "ice (acoustic CFL)".into(),
                dt: 2e-6,
            },
            StageLimit {
                stage: "solid 'block' (wave speed)".into(),
                dt: 5e-7,
            },
            StageLimit {
                stage: "plate 'skin' (rotation)".into(),
                dt: f64::INFINITY,
            },
        ]
    }

    #[test]
    fn the_smallest_limit_wins_and_is_named() {
        let c = TimeStepControl::default();
        let ch = c.choose(&limits(), None, 1.0).unwrap();
        assert_eq!(ch.dt, 5e-7);
        assert_eq!(ch.limited_by, "solid 'block' (wave speed)");
        let ch = c.choose(&limits(), None, 1e-7).unwrap();
        assert_eq!(ch.dt, 1e-7);
        assert_eq!(ch.limited_by, "end time");
    }

    #[test]
    fn after_a_retry_the_step_grows_back_geometrically() {
        let c = TimeStepControl::default();
        let mut cap = Some(1e-7);
        let mut taken = vec![];
        for _ in 0..20 {
            let ch = c.choose(&limits(), cap, 1.0).unwrap();
            taken.push(ch.dt);
            cap = c.relax(cap, ch.dt, 5e-7);
        }
        assert_eq!(taken[0], 1e-7);
        assert!((taken[1] / 1.2e-7 - 1.0).abs() < 1e-12);
        assert_eq!(*taken.last().unwrap(), 5e-7);
        assert!(taken.windows(2).all(|w| w[1] <= 1.2 * w[0] * (1.0 + 1e-12)));
    }

    #[test]
    fn bad_limits_and_tiny_steps_are_errors() {
        let c = TimeStepControl::default();
        let nan = vec![StageLimit {
            stage: "x".into(),
            dt: f64::NAN,
        }];
        assert!(c.choose(&nan, None, 1.0).is_err());
        let tiny = vec![StageLimit {
            stage: "x".into(),
            dt: 1e-20,
        }];
        assert!(matches!(
            c.choose(&tiny, None, 1.0),
            Err(CouplingError::TimeStepTooSmall { .. })
        ));
        let none = vec![StageLimit {
            stage: "x".into(),
            dt: f64::INFINITY,
        }];
        assert!(c.choose(&none, None, 1.0).is_err());
        assert!(
            TimeStepControl {
                retry_factor: 1.5,
                ..c
            }
            .validate()
            .is_err()
        );
    }
}
