//! Constant bulk modulus: `p = p_ref + K ln(rho/rho_ref)` (barotropic), i.e. `rho dp/drho = K`
//! exactly, so `beta = 1/K` at every pressure and `c^2 = K/rho`. To first order in the
//! volumetric strain it is the linear law `p - p_ref = K (rho/rho_ref - 1)`; the logarithmic
//! form is used because it is valid (and invertible) for every `rho > 0` and every pressure,
//! tension included, with `rho = rho_ref exp((p - p_ref)/K)`.
//!
//! Used for the volumetric response of solids (K = E / (3 (1 - 2 nu))).
//!
//! **Stored energy** (from `rho_ref`), with `s = ln(rho/rho_ref)`:
//! `e(rho) = int_{rho_ref}^{rho} p/r^2 dr = p_ref/rho_ref (1 - e^-s) + K/rho_ref (1 - (1 + s) e^-s)`,
//! the elastic part `K s^2/(2 rho_ref) + O(s^3)`.

use super::{
    PressurePartials, check_density, check_finite, check_param, expm1_minus_x, finite_result,
};
use crate::error::EosError;

/// Constant-bulk-modulus parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearBulk {
    /// Reference density (kg/m^3, > 0), the density at `p_ref`.
    pub rho_ref: f64,
    /// Reference pressure (Pa).
    pub p_ref: f64,
    /// Bulk modulus K (Pa, > 0).
    pub bulk_modulus: f64,
}

const NAME: &str = "linear bulk";

impl LinearBulk {
    /// Builds and validates.
    pub fn new(rho_ref: f64, p_ref: f64, bulk_modulus: f64) -> Result<Self, EosError> {
        let m = Self {
            rho_ref,
            p_ref,
            bulk_modulus,
        };
        m.validate()?;
        Ok(m)
    }

    pub(crate) fn name(&self) -> &'static str {
        NAME
    }

    /// Always true.
    pub fn is_barotropic(&self) -> bool {
        true
    }

    /// Checks rho_ref > 0, K > 0.
    pub fn validate(&self) -> Result<(), EosError> {
        check_param(
            NAME,
            "rho_ref",
            self.rho_ref,
            self.rho_ref > 0.0,
            "rho_ref > 0",
        )?;
        check_param(NAME, "p_ref", self.p_ref, true, "finite")?;
        check_param(
            NAME,
            "bulk_modulus",
            self.bulk_modulus,
            self.bulk_modulus > 0.0,
            "K > 0",
        )
    }

    /// Pressure and slope at `rho` (`e` ignored).
    pub fn partials(&self, rho: f64, _e: f64) -> Result<PressurePartials, EosError> {
        check_density(NAME, rho)?;
        Ok(PressurePartials {
            pressure: self.p_ref + self.bulk_modulus * (rho / self.rho_ref).ln(),
            dp_drho: self.bulk_modulus / rho,
            dp_de: 0.0,
        })
    }

    /// Density at `p` (`e` ignored); valid for every finite `p` whose density is representable.
    pub fn density(&self, p: f64, _e: f64) -> Result<f64, EosError> {
        check_finite(NAME, "pressure", p)?;
        let rho = finite_result(
            NAME,
            "density",
            self.rho_ref * ((p - self.p_ref) / self.bulk_modulus).exp(),
        )?;
        check_density(NAME, rho)?;
        Ok(rho)
    }

    /// Stored specific energy `int_{rho_ref}^{rho} p/r^2 dr` (J/kg), see the module docs.
    pub(crate) fn barotropic_energy(&self, rho: f64) -> Option<Result<f64, EosError>> {
        Some(check_density(NAME, rho).and_then(|_| {
            let s = (rho / self.rho_ref).ln();
            let em = (-s).exp_m1(); // e^-s - 1
            // 1 - (1 + s) e^-s = -E(-s) - s expm1(-s), both O(s^2), no cancellation
            let elastic = self.bulk_modulus / self.rho_ref * (-expm1_minus_x(-s) - s * em);
            finite_result(
                NAME,
                "stored energy",
                elastic - self.p_ref / self.rho_ref * em,
            )
        }))
    }

    pub(crate) fn temperature(&self, _rho: f64, _e: f64) -> Result<f64, EosError> {
        Err(EosError::NotThermal {
            model: NAME,
            quantity: "temperature",
        })
    }

    pub(crate) fn specific_energy(&self, _rho: f64, _t: f64) -> Result<f64, EosError> {
        Err(EosError::NotThermal {
            model: NAME,
            quantity: "specific energy",
        })
    }

    pub(crate) fn cv_thermal(&self) -> Result<f64, EosError> {
        Err(EosError::NotThermal {
            model: NAME,
            quantity: "cv",
        })
    }
}
