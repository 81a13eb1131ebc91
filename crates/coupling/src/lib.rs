//! # coupling
//!
//! The seven-step immersed-boundary time step of the method (METHOD.md section 5): moves data
//! between the Lagrangian points (solids, plates) and the Eulerian cells on the common grid,
//! drives `ice` and `mpm`, assembles only the stages a simulation needs, and owns the time
//! loop, the time-step choice and the conservation bookkeeping.
//!
//! It depends on `grid`, `constitutive`, `ice` and `mpm`. It must not depend on the scene
//! format, on output or on the app: the app turns a scene into a [`Simulation`] through
//! [`SimulationBuilder`].
//!
//! Models and algorithms, with their references:
//! - the two-way step: Lewis, Kashiwa & Rauenzahn, "Hydrodynamic ram modeling with the
//!   immersed boundary method" (the seed); Guilkey, Harman & Banerjee (2007) Comput. Struct.
//!   85, the MPM-ICE step (Uintah's MPMICE task order is the public reference) —
//!   [`simulation`];
//! - point -> vertex (S1) -> cell transfers, mass-conservative at the domain faces, and the
//!   mass-weighted stress acceleration: Sulsky, Chen & Schreyer (1994) CMAME 118 —
//!   [`lagrangian_to_cells`];
//! - cell -> vertex (mean) -> point (FLIP) transfers: Brackbill & Ruppel (1986) JCP 65 —
//!   [`cells_to_points`];
//! - the volume a solid carries across each face, consistent with its cell volumes, which the
//!   fluids' face fluxes leave to it — [`solid_face_flux`];
//! - free slip of the fluids along solid surfaces, the inviscid wall condition as an option
//!   of the infinite exchange — [`solid_slip`];
//! - the solid's micro-density in the equilibration from its EOS, with a tension floor
//!   (a modified solid EOS) — [`solid_in_equilibration`];
//! - the stage plan ("simulate only the effects a scene asks for") — [`stage_plan`];
//! - the adaptive time step with retries — [`time_step_control`];
//! - conservation of mass, momentum and energy with their sources — [`conservation`].

// Index loops over the three axes and the layers read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod cells_to_points;
pub mod conservation;
pub mod constraint_impulse;
pub mod error;
pub mod lagrangian_to_cells;
pub mod plate_wall_faces;
mod retry_start;
pub mod simulation;
pub mod solid_face_flux;
pub mod solid_in_equilibration;
pub mod solid_slip;
pub mod stage_plan;
pub mod time_step_control;

pub use conservation::{ConservationLedger, Totals};
pub use error::CouplingError;
pub use simulation::{
    CheckpointReason, Numerics, PlateMaterial, RunCounters, Simulation, SimulationBuilder,
    SolidMaterial, SolidToCells, StageSeconds, StepSummary, plate_volume_fractions,
    solid_volume_fractions,
};
pub use solid_in_equilibration::SolidInEquilibration;
pub use stage_plan::{PlannedStage, StagePlan, StepKind};
pub use time_step_control::{StageLimit, TimeStepChoice, TimeStepControl};
