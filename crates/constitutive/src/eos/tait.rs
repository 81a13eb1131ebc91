//! Tait liquid: `p = B [(rho/rho0)^n - 1] + p0` (barotropic; the energy argument is ignored).
//!
//! Reference: Tait (1888); the form as used for water in underwater-explosion work, Cole,
//! *Underwater Explosions* (Princeton, 1948), ch. 2. Sound speed
//! `c^2 = n B/rho0 (rho/rho0)^(n-1) = n (p - p0 + B)/rho`.
//!
//! **Valid range and tension:** every `rho > 0`, i.e. every `p > p0 - B`; tension is allowed
//! down to (excluding) `p0 - B` (about -331 MPa for the water set), where the density goes to
//! zero. At or below `p0 - B` every function returns [`EosError::OutOfRange`].
//!
//! **Stored energy** (from `rho0`): `e(rho) = int_{rho0}^{rho} p/r^2 dr =
//! B/(rho0 (n-1)) [(rho/rho0)^(n-1) - 1] + (p0 - B)(1/rho0 - 1/rho)`; for small
//! `x = rho/rho0 - 1` it is `p0 x/rho0 + (c0^2/2 - p0/rho0) x^2 + O(x^3)`.

use super::{
    PressurePartials, check_density, check_finite, check_param, finite_result, power_law_energy,
};
use crate::error::EosError;

/// Tait parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tait {
    /// Reference density rho0 (kg/m^3, > 0), the density at p = p0.
    pub rho0: f64,
    /// Tait constant B (Pa, > 0).
    pub b: f64,
    /// Exponent n (> 1).
    pub n: f64,
    /// Reference pressure p0 (Pa).
    pub p0: f64,
}

const NAME: &str = "Tait";

impl Tait {
    /// Builds and validates a Tait liquid.
    pub fn new(rho0: f64, b: f64, n: f64, p0: f64) -> Result<Self, EosError> {
        let m = Self { rho0, b, n, p0 };
        m.validate()?;
        Ok(m)
    }

    /// Water: rho0 = 1000 kg/m^3, B = 3.31e8 Pa, n = 7.15, p0 = 101325 Pa
    /// (c0 = sqrt(n B/rho0) = 1538 m/s).
    pub fn water() -> Self {
        Self {
            rho0: 1000.0,
            b: 3.31e8,
            n: 7.15,
            p0: 101_325.0,
        }
    }

    pub(crate) fn name(&self) -> &'static str {
        NAME
    }

    /// Always true.
    pub fn is_barotropic(&self) -> bool {
        true
    }

    /// Checks rho0 > 0, B > 0, n > 1.
    pub fn validate(&self) -> Result<(), EosError> {
        check_param(NAME, "rho0", self.rho0, self.rho0 > 0.0, "rho0 > 0")?;
        check_param(NAME, "b", self.b, self.b > 0.0, "B > 0")?;
        check_param(NAME, "n", self.n, self.n > 1.0, "n > 1")?;
        check_param(NAME, "p0", self.p0, true, "finite")
    }

    /// Pressure and slope at `rho` (`e` ignored).
    pub fn partials(&self, rho: f64, _e: f64) -> Result<PressurePartials, EosError> {
        check_density(NAME, rho)?;
        let r = finite_result(NAME, "pressure", (rho / self.rho0).powf(self.n))?;
        let shifted = self.b * r; // p - p0 + B > 0
        Ok(PressurePartials {
            pressure: shifted - self.b + self.p0,
            dp_drho: self.n * shifted / rho,
            dp_de: 0.0,
        })
    }

    /// Density at `p` (`e` ignored); errors unless `p > p0 - B`.
    pub fn density(&self, p: f64, _e: f64) -> Result<f64, EosError> {
        check_finite(NAME, "pressure", p)?;
        let x = (p - self.p0) / self.b + 1.0;
        if !(x > 0.0 && x.is_finite()) {
            return Err(EosError::OutOfRange {
                model: NAME,
                quantity: "pressure",
                value: p,
                valid: "p > p0 - B",
            });
        }
        let rho = finite_result(NAME, "density", self.rho0 * x.powf(1.0 / self.n))?;
        check_density(NAME, rho)?;
        Ok(rho)
    }

    /// Stored specific energy `int_{rho0}^{rho} p/r^2 dr` (J/kg), see the module docs.
    pub(crate) fn barotropic_energy(&self, rho: f64) -> Option<Result<f64, EosError>> {
        Some(
            self.partials(rho, 0.0)
                .and_then(|_| power_law_energy(NAME, self.rho0, self.b, self.n, self.p0, rho)),
        )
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
