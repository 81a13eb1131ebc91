//! Stiffened gas: `p = (gamma - 1) rho e - gamma p_inf` (thermal form) or its isentrope
//! `p + p_inf = (p_ref + p_inf) (rho/rho_ref)^gamma` (barotropic form).
//!
//! References: Harlow & Amsden (1971), Los Alamos LA-4700 (the form); Toro, *Riemann Solvers
//! and Numerical Methods for Fluid Dynamics* (3rd ed., 2009), section 1.2 (covolume/stiffened
//! EOS in Riemann solvers); Le Metayer, Massoni & Saurel (2004), Int. J. Therm. Sci. 43, 265
//! (the caloric closure `e = cv T + p_inf/rho`, here with q = 0).
//!
//! Sound speed `c^2 = gamma (p + p_inf)/rho` in both forms.
//!
//! **Stored energy of the isentrope** (from `rho_ref`):
//! `e(rho) = int_{rho_ref}^{rho} p/r^2 dr = (p + gamma p_inf)/((gamma - 1) rho)
//! - (p_ref + gamma p_inf)/((gamma - 1) rho_ref)`, i.e. the thermal form's energy along the
//! isentrope, measured from the reference state (the Tait form with `B = p_ref + p_inf`,
//! `n = gamma`, evaluated without cancellation).
//!
//! **Valid range and tension:** the model holds for `p > -p_inf` (c^2 > 0); tension down to
//! `-p_inf` is allowed (water with p_inf = 6e8 Pa accepts p = -100 MPa), at and below `-p_inf`
//! every function returns [`EosError::OutOfRange`]. In the thermal form `e > 0` is also required
//! for the density inversion. A physical cavitation cut-off (vapour pressure) is a solver choice,
//! not part of this model.

use super::{
    Closure, PressurePartials, check_density, check_finite, check_param, finite_result,
    power_law_energy,
};
use crate::error::EosError;

/// Stiffened-gas parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffenedGas {
    /// Ratio of specific heats (> 1).
    pub gamma: f64,
    /// Stiffening pressure p_inf (Pa, >= 0).
    pub p_inf: f64,
    /// Specific heat at constant volume (J/(kg K), > 0), used for the temperature.
    pub cv: f64,
    /// Thermal or isentropic form.
    pub closure: Closure,
}

const NAME: &str = "stiffened gas";

impl StiffenedGas {
    /// Builds and validates a stiffened gas.
    pub fn new(gamma: f64, p_inf: f64, cv: f64, closure: Closure) -> Result<Self, EosError> {
        let m = Self {
            gamma,
            p_inf,
            cv,
            closure,
        };
        m.validate()?;
        Ok(m)
    }

    /// Water, gamma = 4.4, p_inf = 6.0e8 Pa, isentrope through (1000 kg/m^3, 101325 Pa);
    /// c = 1625 m/s there. cv = 4186 J/(kg K) is only used by thermal queries.
    pub fn water() -> Self {
        Self {
            gamma: 4.4,
            p_inf: 6.0e8,
            cv: 4186.0,
            closure: Closure::Isentrope {
                rho_ref: 1000.0,
                p_ref: 101_325.0,
            },
        }
    }

    pub(crate) fn name(&self) -> &'static str {
        if self.p_inf == 0.0 { "ideal gas" } else { NAME }
    }

    /// True for the isentropic form.
    pub fn is_barotropic(&self) -> bool {
        matches!(self.closure, Closure::Isentrope { .. })
    }

    /// Checks gamma > 1, p_inf >= 0, cv > 0 and the reference state.
    pub fn validate(&self) -> Result<(), EosError> {
        let n = self.name();
        check_param(n, "gamma", self.gamma, self.gamma > 1.0, "gamma > 1")?;
        check_param(n, "p_inf", self.p_inf, self.p_inf >= 0.0, "p_inf >= 0")?;
        check_param(n, "cv", self.cv, self.cv > 0.0, "cv > 0")?;
        if let Closure::Isentrope { rho_ref, p_ref } = self.closure {
            check_param(n, "rho_ref", rho_ref, rho_ref > 0.0, "rho_ref > 0")?;
            check_param(
                n,
                "p_ref",
                p_ref,
                p_ref + self.p_inf > 0.0,
                "p_ref > -p_inf",
            )?;
        }
        Ok(())
    }

    fn check_pressure(&self, p: f64) -> Result<(), EosError> {
        check_finite(self.name(), "pressure", p)?;
        if p + self.p_inf > 0.0 {
            Ok(())
        } else {
            Err(EosError::OutOfRange {
                model: self.name(),
                quantity: "pressure",
                value: p,
                valid: if self.p_inf == 0.0 {
                    "p > 0"
                } else {
                    "p > -p_inf"
                },
            })
        }
    }

    /// Pressure and partial derivatives at `(rho, e)`; errors unless `p > -p_inf`.
    pub fn partials(&self, rho: f64, e: f64) -> Result<PressurePartials, EosError> {
        let n = self.name();
        check_density(n, rho)?;
        let g = self.gamma;
        let pp = match self.closure {
            Closure::Energy => {
                check_finite(n, "specific energy", e)?;
                PressurePartials {
                    pressure: (g - 1.0) * rho * e - g * self.p_inf,
                    dp_drho: (g - 1.0) * e,
                    dp_de: (g - 1.0) * rho,
                }
            }
            Closure::Isentrope { rho_ref, p_ref } => {
                let shifted = finite_result(
                    n,
                    "pressure",
                    (p_ref + self.p_inf) * (rho / rho_ref).powf(g),
                )?;
                PressurePartials {
                    pressure: shifted - self.p_inf,
                    dp_drho: g * shifted / rho,
                    dp_de: 0.0,
                }
            }
        };
        self.check_pressure(pp.pressure)?;
        Ok(pp)
    }

    /// Micro-density at `(p, e)`; errors unless `p > -p_inf` (and `e > 0` in the thermal form).
    pub fn density(&self, p: f64, e: f64) -> Result<f64, EosError> {
        self.check_pressure(p)?;
        let g = self.gamma;
        let rho = match self.closure {
            Closure::Energy => {
                check_finite(self.name(), "specific energy", e)?;
                if !(e > 0.0 && e.is_finite()) {
                    return Err(EosError::OutOfRange {
                        model: self.name(),
                        quantity: "specific energy",
                        value: e,
                        valid: "e > 0",
                    });
                }
                (p + g * self.p_inf) / ((g - 1.0) * e)
            }
            Closure::Isentrope { rho_ref, p_ref } => {
                rho_ref * ((p + self.p_inf) / (p_ref + self.p_inf)).powf(1.0 / g)
            }
        };
        let rho = finite_result(self.name(), "density", rho)?;
        check_density(self.name(), rho)?;
        Ok(rho)
    }

    /// Stored specific energy of the isentropic form, `int_{rho_ref}^{rho} p/r^2 dr` (J/kg,
    /// module docs); `None` for the thermal form.
    pub(crate) fn barotropic_energy(&self, rho: f64) -> Option<Result<f64, EosError>> {
        match self.closure {
            Closure::Energy => None,
            Closure::Isentrope { rho_ref, p_ref } => Some(self.partials(rho, 0.0).and_then(|_| {
                power_law_energy(
                    self.name(),
                    rho_ref,
                    p_ref + self.p_inf,
                    self.gamma,
                    p_ref,
                    rho,
                )
            })),
        }
    }

    /// Temperature `T = (e - p_inf/rho)/cv` (thermal form only).
    pub fn temperature(&self, rho: f64, e: f64) -> Result<f64, EosError> {
        if self.is_barotropic() {
            return Err(EosError::NotThermal {
                model: self.name(),
                quantity: "temperature",
            });
        }
        check_density(self.name(), rho)?;
        check_finite(self.name(), "specific energy", e)?;
        Ok((e - self.p_inf / rho) / self.cv)
    }

    /// Specific energy `e = cv T + p_inf/rho` (thermal form only; T > 0).
    pub fn specific_energy(&self, rho: f64, temperature: f64) -> Result<f64, EosError> {
        if self.is_barotropic() {
            return Err(EosError::NotThermal {
                model: self.name(),
                quantity: "specific energy",
            });
        }
        check_density(self.name(), rho)?;
        if !(temperature > 0.0 && temperature.is_finite()) {
            return Err(EosError::OutOfRange {
                model: self.name(),
                quantity: "temperature",
                value: temperature,
                valid: "finite T > 0",
            });
        }
        Ok(self.cv * temperature + self.p_inf / rho)
    }

    pub(crate) fn cv_thermal(&self) -> Result<f64, EosError> {
        if self.is_barotropic() {
            Err(EosError::NotThermal {
                model: self.name(),
                quantity: "cv",
            })
        } else {
            Ok(self.cv)
        }
    }
}
