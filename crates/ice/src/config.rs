//! Solver options chosen per scene: pressure formulation, advection order, momentum exchange,
//! gravity, thermal effects, cavitation, 1D geometry.

/// How the pressure change of a step is computed (METHOD step 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PressureFormulation {
    /// The seed's: `Dp` from the time-n face velocities; acoustic CFL.
    Explicit,
    /// Implicit ICE: the face velocities carry the unknown `Dp` gradient; one symmetric
    /// positive-definite 7-point system per step, solved by faer's preconditioned conjugate
    /// gradients ([`crate::implicit_pressure`]); advective CFL (see [`IceConfig::cfl`]).
    Implicit {
        /// Relative residual tolerance (2-norm) of the conjugate-gradient solve.
        tolerance: f64,
        /// Iteration cap of the solve.
        max_iterations: usize,
        /// Preconditioner of the solve.
        preconditioner: PressurePreconditioner,
    },
}

impl PressureFormulation {
    /// The implicit formulation with tolerance 1e-10, at most 5000 iterations and the
    /// multigrid preconditioner.
    pub fn implicit() -> Self {
        PressureFormulation::Implicit {
            tolerance: 1e-10,
            max_iterations: 5000,
            preconditioner: PressurePreconditioner::Multigrid,
        }
    }
}

/// Preconditioner of the implicit pressure solve ([`crate::implicit_pressure`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PressurePreconditioner {
    /// The inverse diagonal.
    Jacobi,
    /// Line block-Jacobi (tridiagonal blocks along the grid lines), averaged over the active
    /// axes: exact in 1D, symmetric under a permutation of the axes.
    Line,
    /// One symmetric V-cycle of aggregation multigrid (aggregates of 2 x 2 x 2 cells down to
    /// one cell, red-black Gauss-Seidel smoothing): iterations almost independent of the
    /// step. The default.
    Multigrid,
}

/// Advection scheme (METHOD step 7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AdvectionOrder {
    /// Donor cell (first-order upwind).
    First,
    /// Piecewise-linear upwind with van Leer's harmonic limiter (second order, TVD).
    Second,
}

/// Momentum exchange between the materials of a cell (and of a face).
#[derive(Debug, Clone, PartialEq)]
pub enum MomentumExchange {
    /// No exchange (each material moves under its own pressure force).
    None,
    /// Infinite coefficients: all materials of a cell move with the mass-weighted velocity.
    Infinite,
    /// Finite coefficients `K_mn` (kg/(m^3 s)), row-major `N x N` over all materials of the
    /// step (Eulerian ones first, then Lagrangian ones in the order they are passed).
    Finite(Vec<f64>),
}

/// The cavitation model: pressure cut-off with a void volume fraction.
///
/// Bleich & Sandler (1970), "Interaction between structures and bilinear fluids", Int. J.
/// Solids Struct. 6, 617-639, and Felippa & DeRuntz (1984), "Finite element analysis of shock-
/// induced hull cavitation", CMAME 44, 297-337: the liquid cannot carry a pressure below
/// `p_cav`. When the equilibrated pressure of a cell would fall below it, the pressure is held
/// at `p_cav` and the volume the materials no longer fill is a massless void (vapour) fraction
/// `theta_void = 1 - sum_k theta_k(p_cav)`; the cell is then infinitely compressible (the
/// pressure change of the step is zero there). When compression returns, the void closes
/// (`sum_k theta_k(p_cav) >= 1`) and the ordinary equilibration takes over again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cavitation {
    /// Cavitation (cut-off) pressure (Pa), e.g. the vapour pressure or 0.
    pub pressure: f64,
}

/// One-dimensional geometry: x is the radius for the curvilinear cases (only with 1 cell in
/// y and z). Face areas scale as `r^alpha`, cell volumes as `r^(alpha+1)/(alpha+1)`: the
/// geometric source of the radial equations comes out of the finite-volume form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Geometry {
    /// Plane (1D/2D/3D Cartesian).
    Cartesian,
    /// Cylindrical radial (alpha = 1).
    Cylindrical,
    /// Spherical radial (alpha = 2).
    Spherical,
}

/// All options of the Eulerian solver.
#[derive(Debug, Clone, PartialEq)]
pub struct IceConfig {
    /// Explicit or implicit pressure.
    pub pressure: PressureFormulation,
    /// Advection order.
    pub advection: AdvectionOrder,
    /// Momentum exchange.
    pub exchange: MomentumExchange,
    /// Gravity (m/s^2).
    pub gravity: [f64; 3],
    /// Carry the specific internal energy (thermal EOS forms). Without it every material must
    /// have a barotropic EOS.
    pub thermal: bool,
    /// Cavitation cut-off, if the scene asks for it.
    pub cavitation: Option<Cavitation>,
    /// Courant number of [`crate::IceSolver::stable_dt`]: of the acoustic limit with the
    /// explicit formulation, of the advective limit with the implicit one. The advective limit
    /// counts the velocity a cell reaches within the step under its pressure-gradient and
    /// gravity acceleration `a`: `dt sum_a (|u_a| + dt |a_a|) / dx_a <= cfl` (see
    /// [`crate::DtLimits`]), so a fluid at rest with a pressure jump (a shock tube at t = 0)
    /// starts with a finite step.
    pub cfl: f64,
    /// 1D geometry.
    pub geometry: Geometry,
    /// Equilibration: iteration cap.
    pub equilibration_max_iterations: usize,
    /// Largest step [`crate::IceSolver::stable_dt`] returns (s), for either formulation; by
    /// default unbounded. A fluid at rest in equilibrium (uniform pressure, or hydrostatic)
    /// has no advective limit at all: the implicit formulation then takes this step.
    pub max_dt: f64,
}

impl Default for IceConfig {
    fn default() -> Self {
        IceConfig {
            pressure: PressureFormulation::Explicit,
            advection: AdvectionOrder::Second,
            exchange: MomentumExchange::Infinite,
            gravity: [0.0; 3],
            thermal: true,
            cavitation: None,
            cfl: 0.4,
            geometry: Geometry::Cartesian,
            equilibration_max_iterations: 100,
            max_dt: f64::INFINITY,
        }
    }
}
