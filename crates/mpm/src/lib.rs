//! # mpm
//!
//! Lagrangian material points for solids (Sulsky & Schreyer's MPM) and plate points for thin
//! walls (normal, rotation rate, through-thickness stress layers) on the common grid.
//!
//! It depends on `grid` and `constitutive`. It must not depend on `ice`, on the coupling
//! layer, on the scene format or on output.
//!
//! Models and algorithms, with their references:
//! - explicit MPM, USF / USL / MUSL orders: Sulsky, Chen & Schreyer (1994) CMAME 118:179
//!   (MUSL re-projects the updated momenta with the step's shape functions and vertex
//!   masses); Sulsky & Schreyer (1996) CMAME 139:409; Bardenhagen (2002) J. Comput. Phys.
//!   180:383 (energy conservation of the orders) — [`solid_body`];
//! - FLIP transfers with an optional PIC blend: Brackbill & Ruppel (1986) JCP 65:314;
//! - cell-averaged dilatation against volumetric locking, with the cell-mean pressure in the
//!   internal force as its work-conjugate (mean dilatation / B-bar: Nagtegaal, Parks & Rice
//!   1974, Hughes 1980; cell-based F-bar MPM: Coombs et al. 2018 Comput. Geotech. 97:54)
//!   and a minimum-mass rule for the USL velocity gradient at
//!   vertices that a point has only just reached (for plates too) —
//!   [`solid_body::Dilatation`], [`SolidSettings::small_mass_fraction`],
//!   [`PlateSettings::small_mass_fraction`];
//! - Dienes rotation of the stress: Dienes (1979) Acta Mech. 32:217; Hughes & Winget
//!   (1980) IJNME 15:1862 — over batches of points in [`incremental_kinematics`]; the
//!   whole stress update of a batch (constitutive update, rotation, `F`, volume, stress
//!   power) laid out component by component so that it vectorises across points —
//!   [`batch_stress_update`]; the point kernels compiled for the widest vector instructions
//!   the processor has, chosen at run time (same results bit for bit on any x86-64);
//! - uniform GIMP shape functions: Bardenhagen & Kober (2004) CMES 5:477, with the point's
//!   support mirrored across symmetry planes (ghost-vertex weights folded onto their mirror
//!   vertices, vector data reflected: the half problem equals the full mirrored one); across
//!   a face that is not a symmetry plane the support may not leave the grid (an error) —
//!   [`shape_functions`];
//! - plate points (METHOD sections 4 and 5b: layers at `z_l`, the normal, the rotation
//!   rate with rotational inertia, Mindlin kinematics): Sulsky & Schreyer's plate MPM as
//!   restated in the project's design — [`plate_kinematics`], [`thickness_integration`];
//! - J2 radial return: Simo & Hughes (1998) box 3.2; Johnson & Cook (1983) flow stress —
//!   [`material_response`];
//! - deterministic parallel point-to-vertex transfer by slabs (for S1 into records of a
//!   vertex and its +x neighbour, so a point adds to a row's two vertices with packed
//!   arithmetic) — [`parallel_deposit`].
//!
//! ## Use from a coupling layer
//!
//! Each body ([`SolidBody`], [`PlateBody`]) owns its vertex fields (one per body, so an
//! exchange can act between them). One step, METHOD section 5:
//! 1. `project_to_vertices(..)` — per-vertex mass, volume, momentum and the internal force
//!    (`sigma + p I` with an optional per-point pressure) in `field.sums`; the vertex
//!    velocity in `field.velocity`; point data stays readable in `points` (SoA);
//! 2. add vertex forces to `field.external_force` and call `advance_vertices(dt, g)`, or
//!    hand over a per-vertex velocity change with `set_velocity_change(..)`;
//! 3. `interpolate_to_points(dt)` — FLIP/PIC update, positions, stress update.
//!
//! Standalone solid-only runs use `step` per body or [`contact::step_in_contact`] for
//! several bodies in contact (no-slip where they approach, free to separate: Bardenhagen
//! et al. 2000).

// Tensor-component formulas read best as index loops over the components.
#![allow(clippy::needless_range_loop)]

pub mod batch_stress_update;
pub mod contact;
pub mod error;
pub mod incremental_kinematics;
mod instruction_set;
pub mod material_response;
pub mod parallel_deposit;
pub mod plate_body;
pub mod plate_kinematics;
pub mod plate_points;
pub mod shape_functions;
pub mod solid_body;
pub mod solid_points;
pub mod tensor3;
pub mod thickness_integration;
pub mod vertex_boundary;
pub mod vertex_fields;

pub use error::MpmError;
pub use material_response::{Failure, Hardening, IsotropicSolid, PointHistory, StressUpdate};
pub use plate_body::{PlateBody, PlateSettings, PlateTimeSteps, ShearIntegration};
pub use plate_points::{LayerPlacement, Layers, PlatePoints};
pub use shape_functions::{ShapeFunction, VertexMassRule};
pub use solid_body::{Dilatation, FrameRotation, SolidBody, SolidSettings, UpdateOrder};
pub use solid_points::SolidPoints;
pub use vertex_boundary::{DomainFaces, FaceCondition, VertexConstraints};
pub use vertex_fields::{VertexField, VertexSums};
