//! Mie-Gruneisen equation of state with a linear `Us = c0 + s Up` Hugoniot as reference curve.
//!
//! With the compression `eta = 1 - rho0/rho`, the Hugoniot pressure and energy (from the
//! state `rho0, e = 0, p = 0`) are
//! `p_H = rho0 c0^2 eta / (1 - s eta)^2` and `e_H = p_H eta / (2 rho0)`, and, with
//! `Gamma rho = Gamma0 rho0` constant,
//! - thermal form: `p = p_H + Gamma0 rho0 (e - e_H) = p_H (1 - Gamma0 eta/2) + Gamma0 rho0 e`;
//! - barotropic form (`thermal = false`): `p = p_H(rho)`, the Hugoniot used as the reference
//!   curve (it agrees with the principal isentrope to second order in eta); `e` is ignored.
//!
//! The same formula is used in tension (`eta < 0`).
//!
//! **Stored energy of the barotropic form** (from `rho0`, where `p = 0`): with `d eta =
//! rho0 drho/rho^2`, `e(rho) = int_{rho0}^{rho} p_H/r^2 dr = (1/rho0) int_0^eta p_H d eta'
//! = (c0^2/s^2) [y/(1 - y) + ln(1 - y)]`, `y = s eta` (`c0^2 eta^2/2` to leading order). It is
//! the area under the Hugoniot, not the Hugoniot energy `e_H` (the Rayleigh-line area): the
//! barotropic form follows the Hugoniot reversibly.
//!
//! References: Meyers, *Dynamic Behavior of Materials* (Wiley, 1994), ch. 4-5 (Us-Up Hugoniot,
//! Mie-Gruneisen form); Steinberg (1996), *Equation of State and Strength Properties of Selected
//! Materials*, LLNL UCRL-MA-106439 (parameter sets, Gruneisen form with `Gamma rho` constant).
//!
//! **Valid range:** `-1/s < eta < min(1/s, 1)` (where `dp_H/deta > 0` and `p_H` is finite),
//! i.e. `p > -rho0 c0^2/(4 s)` on the Hugoniot, and `c^2 > 0` in the thermal form; outside it
//! every function returns [`EosError::OutOfRange`].
//! Temperature (thermal form) uses the crude caloric closure `e = cv (T - t0)` (the energy is
//! measured from the reference state `(rho0, t0)`; the cold compression energy is ignored).

use super::{PressurePartials, check_density, check_finite, check_param};
use crate::error::EosError;

/// Mie-Gruneisen parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MieGruneisen {
    /// Reference density rho0 (kg/m^3, > 0), zero pressure.
    pub rho0: f64,
    /// Bulk sound speed c0, the Us intercept (m/s, > 0).
    pub c0: f64,
    /// Us-Up slope s (> 0).
    pub s: f64,
    /// Gruneisen coefficient Gamma0 at rho0 (>= 0).
    pub gamma0: f64,
    /// Specific heat at constant volume (J/(kg K), > 0), for the temperature.
    pub cv: f64,
    /// Reference temperature t0 (K) at e = 0.
    pub t0: f64,
    /// Thermal form (p depends on e) if true; barotropic form `p = p_H(rho)` if false.
    pub thermal: bool,
}

const NAME: &str = "Mie-Gruneisen";

impl MieGruneisen {
    /// Builds and validates.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        rho0: f64,
        c0: f64,
        s: f64,
        gamma0: f64,
        cv: f64,
        t0: f64,
        thermal: bool,
    ) -> Result<Self, EosError> {
        let m = Self {
            rho0,
            c0,
            s,
            gamma0,
            cv,
            t0,
            thermal,
        };
        m.validate()?;
        Ok(m)
    }

    /// Water, Steinberg's set (Steinberg 1987, LLNL UCID-20974) keeping only the linear
    /// Us-Up term: rho0 = 1000, c0 = 1647 m/s, s = 1.921, Gamma0 = 0.35; cv = 4186, t0 = 293.15.
    pub fn water(thermal: bool) -> Self {
        Self {
            rho0: 1000.0,
            c0: 1647.0,
            s: 1.921,
            gamma0: 0.35,
            cv: 4186.0,
            t0: 293.15,
            thermal,
        }
    }

    /// Stainless steel 304 (Marsh 1980, LASL Shock Hugoniot Data, as tabulated by Meyers 1994,
    /// table 4.1): rho0 = 7900, c0 = 4570 m/s, s = 1.49, Gamma0 = 2.17; cv = 452, t0 = 293.15.
    pub fn steel(thermal: bool) -> Self {
        Self {
            rho0: 7900.0,
            c0: 4570.0,
            s: 1.49,
            gamma0: 2.17,
            cv: 452.0,
            t0: 293.15,
            thermal,
        }
    }

    pub(crate) fn name(&self) -> &'static str {
        NAME
    }

    /// True for the barotropic (Hugoniot) form.
    pub fn is_barotropic(&self) -> bool {
        !self.thermal
    }

    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), EosError> {
        check_param(NAME, "rho0", self.rho0, self.rho0 > 0.0, "rho0 > 0")?;
        check_param(NAME, "c0", self.c0, self.c0 > 0.0, "c0 > 0")?;
        check_param(NAME, "s", self.s, self.s > 0.0, "s > 0")?;
        check_param(
            NAME,
            "gamma0",
            self.gamma0,
            self.gamma0 >= 0.0,
            "Gamma0 >= 0",
        )?;
        check_param(NAME, "cv", self.cv, self.cv > 0.0, "cv > 0")?;
        check_param(NAME, "t0", self.t0, self.t0 > 0.0, "t0 > 0")
    }

    /// `rho0 c0^2`.
    #[inline]
    fn k(&self) -> f64 {
        self.rho0 * self.c0 * self.c0
    }

    #[inline]
    fn eta_max(&self) -> f64 {
        (1.0 / self.s).min(1.0)
    }

    #[inline]
    fn eta_min(&self) -> f64 {
        -1.0 / self.s
    }

    /// `(p_H, dp_H/deta)` at `eta` (no range check).
    #[inline]
    fn hugoniot(&self, eta: f64) -> (f64, f64) {
        let d = 1.0 - self.s * eta;
        let k = self.k();
        (k * eta / (d * d), k * (1.0 + self.s * eta) / (d * d * d))
    }

    /// `(f, df/deta)` with `f = p - Gamma0 rho0 e` (thermal) or `p` (barotropic) at `eta`.
    #[inline]
    fn reference(&self, eta: f64) -> (f64, f64) {
        let (ph, dph) = self.hugoniot(eta);
        if self.thermal {
            let w = 1.0 - 0.5 * self.gamma0 * eta;
            (ph * w, dph * w - 0.5 * self.gamma0 * ph)
        } else {
            (ph, dph)
        }
    }

    fn check_eta(&self, eta: f64, rho: f64) -> Result<(), EosError> {
        if eta > self.eta_min() && eta < self.eta_max() {
            Ok(())
        } else {
            Err(EosError::OutOfRange {
                model: NAME,
                quantity: "density",
                value: rho,
                valid: "-1/s < 1 - rho0/rho < 1/s",
            })
        }
    }

    /// Pressure and partial derivatives at `(rho, e)`.
    pub fn partials(&self, rho: f64, e: f64) -> Result<PressurePartials, EosError> {
        check_density(NAME, rho)?;
        let eta = 1.0 - self.rho0 / rho;
        self.check_eta(eta, rho)?;
        let (f, df) = self.reference(eta);
        let deta_drho = self.rho0 / (rho * rho);
        if self.thermal {
            check_finite(NAME, "specific energy", e)?;
            let g = self.gamma0 * self.rho0;
            Ok(PressurePartials {
                pressure: f + g * e,
                dp_drho: df * deta_drho,
                dp_de: g,
            })
        } else {
            Ok(PressurePartials {
                pressure: f,
                dp_drho: df * deta_drho,
                dp_de: 0.0,
            })
        }
    }

    /// Density at `(p, e)`. Barotropic: closed form; thermal: safeguarded Newton in eta.
    pub fn density(&self, p: f64, e: f64) -> Result<f64, EosError> {
        check_finite(NAME, "pressure", p)?;
        let k = self.k();
        let s = self.s;
        let eta = if !self.thermal {
            // p s^2 eta^2 - (2 p s + K) eta + p = 0, smaller root, in the cancellation-free form.
            let disc = k * (k + 4.0 * p * s);
            if !(disc > 0.0 && disc.is_finite()) {
                return Err(EosError::OutOfRange {
                    model: NAME,
                    quantity: "pressure",
                    value: p,
                    valid: "p > -rho0 c0^2 / (4 s)",
                });
            }
            2.0 * p / ((2.0 * p * s + k) + disc.sqrt())
        } else {
            check_finite(NAME, "specific energy", e)?;
            let target = p - self.gamma0 * self.rho0 * e;
            self.solve_eta(target, p)?
        };
        let rho = self.rho0 / (1.0 - eta);
        check_density(NAME, rho)?;
        self.check_eta(eta, rho)?;
        Ok(rho)
    }

    /// Solves `reference(eta) = target` on the valid eta interval (safeguarded Newton).
    fn solve_eta(&self, target: f64, p: f64) -> Result<f64, EosError> {
        let margin = 1e-12;
        let mut lo = self.eta_min() * (1.0 - margin);
        let mut hi = self.eta_max() * (1.0 - margin);
        let (f_lo, _) = self.reference(lo);
        let (f_hi, _) = self.reference(hi);
        if !(target > f_lo && target < f_hi) {
            return Err(EosError::OutOfRange {
                model: NAME,
                quantity: "pressure",
                value: p,
                valid: "p - Gamma0 rho0 e within the Hugoniot range of eta (-1/s, 1/s)",
            });
        }
        let mut eta = 0.0_f64.clamp(lo, hi);
        for _ in 0..200 {
            let (f, df) = self.reference(eta);
            let r = f - target;
            if r == 0.0 {
                return Ok(eta);
            }
            if r > 0.0 {
                hi = eta;
            } else {
                lo = eta;
            }
            let mut next = if df > 0.0 { eta - r / df } else { f64::NAN };
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - eta).abs() <= 1e-16 * (1.0 + eta.abs()) || hi - lo <= 1e-16 {
                return Ok(next);
            }
            eta = next;
        }
        Err(EosError::NoConvergence {
            model: NAME,
            what: "density at given pressure and energy",
        })
    }

    /// Stored specific energy of the barotropic form (module docs); `None` for the thermal one.
    pub(crate) fn barotropic_energy(&self, rho: f64) -> Option<Result<f64, EosError>> {
        if self.thermal {
            return None;
        }
        Some(self.partials(rho, 0.0).map(|_| {
            let y = self.s * (1.0 - self.rho0 / rho);
            // y/(1 - y) + ln(1 - y) = sum_{k>=2} (1 - 1/k) y^k: the series below |y| = 0.05
            // (14 terms, truncation under 1e-16 of the sum), the closed form above
            let f = if y.abs() < 0.05 {
                let mut acc = 0.0;
                for k in (2..=16).rev() {
                    acc = acc * y + (1.0 - 1.0 / k as f64);
                }
                acc * y * y
            } else {
                y / (1.0 - y) + (-y).ln_1p()
            };
            self.c0 * self.c0 / (self.s * self.s) * f
        }))
    }

    /// Temperature `T = t0 + e/cv` (thermal form only).
    pub fn temperature(&self, rho: f64, e: f64) -> Result<f64, EosError> {
        if !self.thermal {
            return Err(EosError::NotThermal {
                model: NAME,
                quantity: "temperature",
            });
        }
        check_density(NAME, rho)?;
        check_finite(NAME, "specific energy", e)?;
        Ok(self.t0 + e / self.cv)
    }

    /// Specific energy `e = cv (T - t0)` (thermal form only).
    pub fn specific_energy(&self, rho: f64, temperature: f64) -> Result<f64, EosError> {
        if !self.thermal {
            return Err(EosError::NotThermal {
                model: NAME,
                quantity: "specific energy",
            });
        }
        check_density(NAME, rho)?;
        if !(temperature > 0.0 && temperature.is_finite()) {
            return Err(EosError::OutOfRange {
                model: NAME,
                quantity: "temperature",
                value: temperature,
                valid: "finite T > 0",
            });
        }
        Ok(self.cv * (temperature - self.t0))
    }

    pub(crate) fn cv_thermal(&self) -> Result<f64, EosError> {
        if self.thermal {
            Ok(self.cv)
        } else {
            Err(EosError::NotThermal {
                model: NAME,
                quantity: "cv",
            })
        }
    }
}
