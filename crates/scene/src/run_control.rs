//! Output and checkpoint intervals and the numerical choices of a run.

use serde::Deserialize;

/// How often something is written.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Interval {
    /// After every time step.
    EveryStep,
    /// Every so many seconds of simulated time (> 0).
    Every(f64),
    /// This many times, evenly spaced over `end_time` (> 0).
    Count(usize),
    /// Never.
    Never,
}

/// `output: (fields: Every(5e-5), probes: EveryStep, checkpoints: Never)`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Field files (VTK). Default `Count(20)`.
    #[serde(default = "default_fields")]
    pub fields: Interval,
    /// Probe samples. Default `EveryStep`.
    #[serde(default = "default_probes")]
    pub probes: Interval,
    /// Checkpoints for `resume`. Default `Never`.
    #[serde(default = "default_checkpoints")]
    pub checkpoints: Interval,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            fields: default_fields(),
            probes: default_probes(),
            checkpoints: default_checkpoints(),
        }
    }
}

fn default_fields() -> Interval {
    Interval::Count(20)
}
fn default_probes() -> Interval {
    Interval::EveryStep
}
fn default_checkpoints() -> Interval {
    Interval::Never
}

/// The pressure solve of the Eulerian step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum PressureSolve {
    /// Explicit, acoustic CFL (the seed's; the default).
    #[default]
    Explicit,
    /// Implicit (sparse SPD system), advective CFL.
    Implicit,
}

/// Order of the Eulerian advection.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum AdvectionOrder {
    FirstOrder,
    /// Limited second order (the default).
    #[default]
    SecondOrder,
}

/// Shape functions of the material-point transfers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum MpmShape {
    /// Trilinear (the seed's; the default).
    #[default]
    S1,
    /// Generalised interpolation material point.
    Gimp,
}

/// Where a solid body's internal force acts in the coupled step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum SolidForce {
    /// Through the cells, with the rest of their change (the seed's). A solid pressed against
    /// a wall through water can then store more energy than it loses.
    ThroughCells,
    /// On the body's own vertices; the cells hand back pressure, gravity and exchange
    /// (Uintah's split; the default). Pairs the force's work with the stored stress power.
    #[default]
    AtVertices,
}

/// `numerics: (pressure: Implicit, advection: FirstOrder, mpm_shape: Gimp, flip_blend: 0.95,
/// solid_force: ThroughCells)`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Default `Explicit`.
    #[serde(default)]
    pub pressure: PressureSolve,
    /// Default `SecondOrder`.
    #[serde(default)]
    pub advection: AdvectionOrder,
    /// Default `S1`.
    #[serde(default)]
    pub mpm_shape: MpmShape,
    /// Point velocity update: 1 = pure FLIP (the default), 0 = pure PIC; in [0, 1].
    #[serde(default = "default_flip")]
    pub flip_blend: f64,
    /// Default `AtVertices`.
    #[serde(default)]
    pub solid_force: SolidForce,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            pressure: PressureSolve::default(),
            advection: AdvectionOrder::default(),
            mpm_shape: MpmShape::default(),
            flip_blend: default_flip(),
            solid_force: SolidForce::default(),
        }
    }
}

fn default_flip() -> f64 {
    1.0
}
