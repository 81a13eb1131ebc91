//! # constitutive
//!
//! Equations of state and solid response models as pure functions of state, for the
//! multi-material ICE solver (fluids, equilibration pressure) and the material-point and plate
//! solvers (stress update in the innermost loop).
//!
//! It must not depend on the grid, on any solver crate, on the scene format or on I/O:
//! `nalgebra` (and `thiserror`) only. Everything is `Copy`, allocation-free, and returns an
//! error (never NaN, never a panic) outside its valid range.
//!
//! ## Equations of state ([`Eos`], enum dispatch)
//! | model | form | valid range / tension | reference |
//! |---|---|---|---|
//! | [`IdealGas`] | `p = (gamma-1) rho e`, or isentrope `p_ref (rho/rho_ref)^gamma` | `p > 0` | textbook; `c^2 = gamma p/rho` |
//! | [`StiffenedGas`] | `p = (gamma-1) rho e - gamma p_inf`, or its isentrope | `p > -p_inf` (tension allowed) | Harlow & Amsden (1971) LA-4700; Toro (2009) *Riemann Solvers*, s. 1.2; Le Metayer, Massoni & Saurel (2004) Int. J. Therm. Sci. 43 |
//! | [`Tait`] | `p = B[(rho/rho0)^n - 1] + p0` | `p > p0 - B` (tension allowed) | Tait (1888); Cole (1948) *Underwater Explosions* |
//! | [`MieGruneisen`] | `p = p_H (1 - Gamma0 eta/2) + Gamma0 rho0 e`, linear Us-Up Hugoniot, or `p = p_H(rho)` | `-1/s < eta < 1/s` | Meyers (1994) *Dynamic Behavior of Materials* ch. 4-5; Steinberg (1996) LLNL UCRL-MA-106439 |
//! | [`LinearBulk`] | `p = p_ref + K ln(rho/rho_ref)` (`beta = 1/K`) | every `p` | volumetric part of solids |
//!
//! Each gives `pressure(rho, e)`, `density(p, e)`, `sound_speed(rho, e)`, the isentropic
//! `compressibility(p, e) = beta = -(1/v) dv/dp = 1/(rho c^2)`, `drho_dp_const_e(p, e)`,
//! `partials(rho, e)` (dp/drho, dp/de) and, for thermal forms, `temperature`, `specific_energy`,
//! `specific_energy_from_pressure`, `cv`; [`Eos::at_pressure`] gives everything one Newton
//! step of the equilibration needs.
//! [`Eos::is_barotropic`] tells whether `e` is used. A barotropic model's stored specific
//! energy `e(rho) = int_{rho_ref}^{rho} p/r^2 dr` (closed forms, from the reference state of
//! [`Eos::barotropic_reference`]) is [`Eos::barotropic_energy`]. See the [`eos`] module for
//! conventions.
//!
//! ## Solid response ([`SolidModel`], rate form)
//! - isotropic hypoelastic law (`G`, `K`), objective through the Dienes rotation below;
//! - J2 plasticity with linear isotropic hardening, closed-form radial return: Simo & Hughes
//!   (1998) *Computational Inelasticity*, s. 3.3 ([`LinearHardening`]);
//! - Johnson-Cook plasticity (strain, rate, temperature terms): Johnson & Cook (1983), Proc. 7th
//!   Int. Symp. Ballistics, 541-547; Johnson & Cook (1985), Eng. Fract. Mech. 21, 31-48
//!   ([`JohnsonCook`]), optional adiabatic heating ([`AdiabaticHeating`]);
//! - failure by equivalent plastic strain with linear softening to zero strength over a stated
//!   strain and a `failed` flag (the seed's model, [`Softening`]);
//! - the volumetric part from the bulk modulus or any barotropic [`Eos`] ([`Volumetric`]);
//! - the plane-stress update of plate layers, returning the normal strain rate
//!   ([`SolidModel::update_plane_stress`]): for J2 the plane-stress projected return of
//!   Simo & Taylor (1986), Int. J. Numer. Meth. Eng. 22, 649-670 (Simo & Hughes 1998, s. 3.4),
//!   solved by a monotone Newton iteration in the plastic strain increment that gives an answer
//!   for every input: the smallest root of the yield condition, or, when softening leaves none
//!   (snap-back), the failed zero-stress limit;
//! - the solid's micro-density versus cell pressure, with a tension floor, for the
//!   equilibration ([`SolidEos`]).
//!
//! Per-point state lives in [`History`]. Update: [`SolidModel::update`] (unrotated frame), or
//! [`SolidModel::update_with_dienes_rotation`] (update with `sym(L)`, then the rotation).
//!
//! ## Rotation
//! Dienes (1979), Acta Mech. 32, 217-232: [`polar_rotation`] (R of F = RU, Higham 1986
//! iteration), [`incremental_rotation`] (`polar_rotation(I + dt L)`), [`rotate_stress`]
//! (`R sigma R^T`).

//! ## Example
//! ```
//! use constitutive::{Eos, History, SolidModel, Tait};
//! use nalgebra::Matrix3;
//!
//! // ICE: one material's contribution to the equilibration Newton step at a trial pressure.
//! let water = Eos::Tait(Tait::water());
//! let st = water.at_pressure(2.0e5, 0.0)?;        // density, c, kappa, d rho/d p
//! let bulk_density = 990.0;                        // m_k / V of the cell
//! let theta = bulk_density / st.density;           // volume fraction
//! let dtheta_dp = -theta * st.drho_dp_const_e / st.density;
//! assert!(theta < 1.0 && dtheta_dp < 0.0);
//!
//! // MPM: one objective stress update of a point (J2, the seed's projectile).
//! let steel = SolidModel::j2(200e9, 0.29, 248e6, 202e6)?;
//! let mut history = History::default();
//! let velocity_gradient = Matrix3::new(1e3, 50.0, 0.0, -50.0, -300.0, 0.0, 0.0, 0.0, -300.0);
//! let sigma = steel.update_with_dienes_rotation(
//!     &Matrix3::zeros(), &mut history, &velocity_gradient, 1e-6)?;
//! assert!(sigma[(0, 0)] > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod eos;
mod error;
mod johnson_cook;
mod linear_hardening;
mod plane_stress;
mod rotation;
mod softening;
mod solid;
mod solid_eos;

pub use eos::{
    Closure, Eos, IdealGas, LinearBulk, MieGruneisen, PressurePartials, StateAtPressure,
    StiffenedGas, Tait,
};
pub use error::{EosError, SolidError};
pub use johnson_cook::JohnsonCook;
pub use linear_hardening::LinearHardening;
pub use plane_stress::PlaneStressUpdate;
pub use rotation::{incremental_rotation, polar_rotation, rotate_stress};
pub use softening::Softening;
pub use solid::{
    AdiabaticHeating, History, Plasticity, SolidModel, Volumetric, deviator, mean_pressure,
    shear_and_bulk_moduli, von_mises_stress,
};
pub use solid_eos::SolidEos;
