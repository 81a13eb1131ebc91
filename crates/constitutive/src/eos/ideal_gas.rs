//! Ideal gas: `p = (gamma - 1) rho e`, `e = cv T` (thermal form), or the isentrope
//! `p = p_ref (rho/rho_ref)^gamma` (barotropic form). Sound speed `c^2 = gamma p/rho`.
//!
//! It is the stiffened gas with `p_inf = 0` and is evaluated by that code.
//!
//! **Stored energy of the isentrope** (from `rho_ref`):
//! `e(rho) = int_{rho_ref}^{rho} p/r^2 dr = (p/rho - p_ref/rho_ref)/(gamma - 1)`.
//!
//! **Valid range:** `p > 0` and `rho > 0` (thermal form: `e > 0`); no tension.

use super::{Closure, PressurePartials, StiffenedGas};
use crate::error::EosError;

/// Ideal-gas parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealGas {
    /// Ratio of specific heats (> 1).
    pub gamma: f64,
    /// Specific heat at constant volume (J/(kg K), > 0); gas constant `R = (gamma - 1) cv`.
    pub cv: f64,
    /// Thermal or isentropic form.
    pub closure: Closure,
}

/// Specific gas constant of dry air (J/(kg K)): 8.314462618 / 0.0289647.
pub const AIR_GAS_CONSTANT: f64 = 287.05;

impl IdealGas {
    /// Builds and validates an ideal gas.
    pub fn new(gamma: f64, cv: f64, closure: Closure) -> Result<Self, EosError> {
        let m = Self { gamma, cv, closure };
        m.validate()?;
        Ok(m)
    }

    /// Dry air, thermal form: gamma = 1.4, cv = R/(gamma - 1) with R = 287.05 J/(kg K).
    pub fn air() -> Self {
        Self {
            gamma: 1.4,
            cv: AIR_GAS_CONSTANT / 0.4,
            closure: Closure::Energy,
        }
    }

    /// Dry air, isentrope through `(rho_ref, p_ref)`, gamma = 1.4.
    pub fn air_isentrope(rho_ref: f64, p_ref: f64) -> Self {
        Self {
            closure: Closure::Isentrope { rho_ref, p_ref },
            ..Self::air()
        }
    }

    /// Specific gas constant `R = (gamma - 1) cv`.
    pub fn gas_constant(&self) -> f64 {
        (self.gamma - 1.0) * self.cv
    }

    #[inline]
    fn as_stiffened(&self) -> StiffenedGas {
        StiffenedGas {
            gamma: self.gamma,
            p_inf: 0.0,
            cv: self.cv,
            closure: self.closure,
        }
    }

    pub(crate) fn name(&self) -> &'static str {
        "ideal gas"
    }

    /// True for the isentropic form.
    pub fn is_barotropic(&self) -> bool {
        matches!(self.closure, Closure::Isentrope { .. })
    }

    /// Checks gamma > 1, cv > 0, and the reference state.
    pub fn validate(&self) -> Result<(), EosError> {
        self.as_stiffened().validate()
    }

    /// Pressure and partials; errors unless `p > 0`.
    pub fn partials(&self, rho: f64, e: f64) -> Result<PressurePartials, EosError> {
        self.as_stiffened().partials(rho, e)
    }

    /// Micro-density at `(p, e)`; errors unless `p > 0` (and `e > 0` in the thermal form).
    pub fn density(&self, p: f64, e: f64) -> Result<f64, EosError> {
        self.as_stiffened().density(p, e)
    }

    /// Temperature `T = e/cv` (thermal form only).
    pub fn temperature(&self, rho: f64, e: f64) -> Result<f64, EosError> {
        self.as_stiffened().temperature(rho, e)
    }

    /// Specific energy `e = cv T` (thermal form only).
    pub fn specific_energy(&self, rho: f64, temperature: f64) -> Result<f64, EosError> {
        self.as_stiffened().specific_energy(rho, temperature)
    }

    /// Stored specific energy of the isentropic form (module docs); `None` for the thermal one.
    pub(crate) fn barotropic_energy(&self, rho: f64) -> Option<Result<f64, EosError>> {
        self.as_stiffened().barotropic_energy(rho)
    }

    pub(crate) fn cv_thermal(&self) -> Result<f64, EosError> {
        self.as_stiffened().cv_thermal()
    }
}
