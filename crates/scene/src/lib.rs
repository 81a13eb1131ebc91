//! # scene
//!
//! The RON scene file of hydroram: serde types with stated defaults, validation, conversion to
//! SI, and diagnostics that name the file, line, column and field path of every error, in the
//! compiler-like form
//! `scene.ron:12:7: error: materials["steel"].density: expected a positive number, found -7800`.
//!
//! It must not depend on any solver crate, on geometry or on output: `serde`, `ron` and
//! `thiserror` only. It describes a simulation; it computes nothing.
//!
//! ## How a scene is read
//! 1. [`source_spans`] walks the text once and records the span of every value with how it is
//!    reached (field, map key, index, variant), so that a [`FieldPath`] maps to a line and
//!    column and a position maps back to a path.
//! 2. ron deserializes the [`Scene`] (`deny_unknown_fields` everywhere; `implicit_some` on, so
//!    optional values are written plainly). Its syntax and type errors get their path from 1.
//! 3. [`validate`] checks values and references in the file's units (all errors at once,
//!    each located), records warnings and which defaults were taken.
//! 4. `si` converts lengths to metres ([`units`] says what counts as a length) and resolves
//!    mesh paths against the scene file's directory.
//!
//! The types follow the method of the project (METHOD.md): Eulerian fluids with equations of
//! state (ideal and stiffened gas, Tait, Mie-Gruneisen, linear bulk); Lagrangian solids and
//! thin plates (Sulsky & Schreyer 1996) with elastic, J2 and Johnson-Cook (1983) responses and
//! softening failure; effects that switch on physics; probes that mirror the gauges of the
//! wing-tank experiment (Lewis, Kashiwa & Rauenzahn).

//! ## The format at a glance
//!
//! Every struct and struct variant rejects unknown fields. `[f64; 3]` values are RON tuples
//! `(x, y, z)`. Optional values are written plainly (`temperature: 300.0`) or as `Some(..)`.
//! Defaults in brackets; `*` marks a length (or length per second, per second squared) in the
//! scene's unit, everything else is SI.
//!
//! ```text
//! Scene(                                  // or just (...)
//!   name: "..",                           [the file name]
//!   units: (length: Metre | Millimetre | Inch),                         [Metre]
//!   grid: (lower: (x,y,z)*, upper: (x,y,z)*, cells: (nx,ny,nz)),      cells > 0, upper > lower
//!   boundaries: (x_lower: Symmetry | Wall | Outflow, x_upper, y_lower, y_upper, z_lower, z_upper),  [Wall]
//!   materials: { "name": Material, ... },                             at least one; names unique
//!   regions: [ (shape, fill, pressure [101325], velocity* [(0,0,0)], temperature [293.15],
//!               density [from the EOS; single-material fills only]), ... ],   first is Everywhere
//!   bodies: [ Solid(name [material's], material, shape, velocity* [0], points_per_cell [2]),
//!             Plate(name [material's], material, surface, velocity* [0], points_per_cell [2],
//!                   supports [none]: [(face: XLower|..|ZUpper, kind: Clamped | SimplySupported)]) ],
//!   effects: [ MomentumExchange(Infinite | Finite(k)), Thermal, Viscosity(mu), Gravity((gx,gy,gz)*),
//!              Cavitation(p), Failure, RotaryInertiaScaling(factor >= 1) | PlateSubcycling ],
//!              [with several materials and no MomentumExchange: Infinite; Finite(k), k in
//!               kg/(m^3 s), couples fluids with fluids and with solids; pairs with a plate
//!               and between solids stay locked]
//!   probes: [ Pressure(name, at*), PlateVelocity(name, plate, near*, component: X|Y|Z),
//!             PlateAcceleration(..same..), PlateStrain(name, plate, near*, surface: Top|Bottom,
//!             component: XX|YY|ZZ|XY|YZ|XZ) ],                        [names: pressure_0, ...]
//!   output: (fields [Count(20)], probes [EveryStep], checkpoints [Never]),
//!             each EveryStep | Every(seconds) | Count(n) | Never
//!   end_time: seconds > 0,
//!   cfl: (0, 1]                                                        [0.5]
//!   numerics: (pressure: Explicit | Implicit [Explicit], advection: FirstOrder | SecondOrder
//!              [SecondOrder], mpm_shape: S1 | Gimp [S1], flip_blend: [0, 1] [1.0],
//!              solid_force: ThroughCells | AtVertices [AtVertices]),
//! )
//! Material: Fluid(eos)
//!         | Solid(density, eos [linear in the response's bulk modulus], response, failure [none])
//!         | Plate(density, thickness*, layers [5], layer_placement: Gauss | Lobatto [Gauss],
//!                 response, failure [none])
//! eos:      IdealGas(gamma > 1, cv [717.5]) | StiffenedGas(gamma, p_inf, cv [4186])
//!         | Tait(rho0, b, n >= 1, p0 [101325]) | MieGruneisen(rho0, c0, s, gamma0)
//!         | LinearBulk(rho0, k, p0 [0])
//! response: Elastic(e, nu) | J2(e, nu, yield, hardening)
//!         | JohnsonCook(e, nu, a, b, n, c, m, t_room [294], t_melt, eps_dot0 [1])
//! failure:  Softening(strain, over)            (acts only with the Failure effect)
//! region shape: Everywhere | Box(lower*, upper*) | Sphere(center*, radius*)
//!         | Cylinder(base*, axis, radius*, length*) | HalfSpace(point*, normal) | Mesh(file)
//! fill:     Material("water") | Fractions({"water": 0.99, "air": 0.01})  (sum 1 within 1e-9)
//! solid shape: Box | Sphere | Cylinder (as above)
//!         | Projectile(nose_at*, heading, radius*, length*, nose: Flat | Ogive(length*)) | Mesh(file)
//! surface:  Rectangle(corner*, edge_u*, edge_v*)   (perpendicular edges; normal edge_u x edge_v)
//!         | OpenBox(lower*, upper*, walls [all six]: [(face: XLower|..|ZUpper,
//!                   thickness* [material's], material [body's]), ...])
//!         | Mesh(file)
//! ```
//! Mesh paths are relative to the scene file's directory; mesh coordinates are in the scene's
//! length unit.

pub mod body;
pub mod diagnostic;
pub mod domain;
pub mod effect;
pub mod field_path;
mod load;
pub mod material;
pub mod named_map;
pub mod probe;
pub mod region;
mod ron_errors;
pub mod run_control;
mod scene;
mod si;
pub mod source_spans;
pub mod units;
pub mod validate;

pub use body::{Body, EdgeSupport, Nose, PlateSurface, SolidShape, SupportKind, Wall};
pub use diagnostic::{Diagnostic, SceneError, Severity};
pub use domain::{Boundaries, BoundaryKind, Face, GridSpec, Vec3};
pub use effect::{Effect, Exchange};
pub use field_path::{FieldPath, Segment};
pub use load::{LoadedScene, load_file, load_file_with_meshes, load_str, load_str_with_meshes};
pub use material::{Eos, FailureModel, LayerPlacement, Material, MaterialClass, Response};
pub use named_map::NamedMap;
pub use probe::{Component, PlateSide, Probe, StrainComponent};
pub use region::{Fill, Region, RegionShape};
pub use run_control::{
    AdvectionOrder, Interval, MpmShape, Numerics, Output, PressureSolve, SolidForce,
};
pub use scene::{DEFAULT_CFL, Scene};
pub use units::{LengthUnit, Units};
pub use validate::{DefaultUsed, MeshInspector, MeshUse};
