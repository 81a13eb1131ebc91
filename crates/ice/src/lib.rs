//! # ice
//!
//! The multi-material compressible Eulerian finite-volume solver (Kashiwa's cell-centred
//! ICE): per-cell equilibration pressure over all materials, explicit or implicit pressure
//! evolution, face velocities, cell-wise implicit momentum exchange, and conservative
//! advection of mass, momentum, specific volume (and energy when thermal).
//!
//! It depends on `grid` (cells, faces, boundary kinds), `constitutive` (equations of state),
//! `nalgebra` (the exchange solves), `faer` (the conjugate gradients of the implicit pressure
//! solve) and `rayon`. It must not depend on `mpm`, on the coupling
//! layer, on the scene format or on output: Lagrangian materials reach it only through its
//! coupling interface ([`coupling::LagrangianMaterial`]: cell-level mass, volume, momentum and
//! stress-acceleration sources in, velocity and volume changes out).
//!
//! Models and references:
//! - multimaterial formalism, pressure evolution (eq. 3) and specific-volume change (eq. 4):
//!   Kashiwa & Rauenzahn (1994), ASME FED-185;
//! - the cell-centred ICE step (face velocities, exchange, advection): Kashiwa, Padial,
//!   Rauenzahn & VanderHeyden (1994), LA-UR-93-3922; Uintah's ICE documentation
//!   (ICE_EQ.tex, implicitPressSolve.tex) as the behavioural reference;
//! - limiter: van Leer (1977), J. Comput. Phys. 23;
//! - cavitation cut-off: Bleich & Sandler (1970), Int. J. Solids Struct. 6;
//! - exact Riemann solver (the verification oracle): Toro (2009), ch. 4, generalised to
//!   stiffened gases with different `(gamma, p_inf)` per side.
//!
//! Modules: [`exact_riemann`], [`equilibration`], [`momentum_exchange`],
//! [`implicit_pressure`], [`solver`] (the step), [`coupling`], [`config`], [`layout`].

// Numerical kernels index several parallel arrays with one loop variable, and `!(x > 0.0)` is
// used on purpose so that NaN takes the rejecting branch.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod config;
pub mod coupling;
pub mod equilibration;
pub mod error;
pub mod exact_riemann;
pub mod implicit_pressure;
pub mod layout;
pub mod momentum_exchange;
pub mod solver;
mod step_start;

pub use config::{
    AdvectionOrder, Cavitation, Geometry, IceConfig, MomentumExchange, PressureFormulation,
    PressurePreconditioner,
};
pub use coupling::LagrangianMaterial;
pub use error::{IceError, MaterialCellState};
pub use exact_riemann::{Primitive, RiemannError, RiemannSide, RiemannSolution};
pub use layout::Layout;
pub use solver::{
    BoundaryOutflow, CellInit, DtLimits, FluidMaterial, IceSolver, IceState, MAX_MATERIALS,
    MaterialInit, StepReport, internal_energy,
};
