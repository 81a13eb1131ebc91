//! Equations of state: the pressure of a material as a function of its micro-density (and,
//! for the thermal forms, its specific internal energy), and the inverse needed by the
//! equilibration-pressure solve of the multi-material ICE step.
//!
//! # Conventions
//! - `rho` is the micro-density (kg/m^3), `p` the pressure (Pa, compression positive),
//!   `e` the specific internal energy (J/kg). Barotropic models ignore `e` (pass anything
//!   finite, e.g. 0.0): their pressure depends on density alone, along their stated reference
//!   curve (an isentrope, or for Mie-Gruneisen the Hugoniot).
//! - `sound_speed` is the isentropic one, `c^2 = dp/drho|_e + (p/rho^2) dp/de|_rho`.
//! - `compressibility(p, e)` is `beta = -(1/v) dv/dp = 1/(rho c^2)` along the isentrope
//!   (the `kappa` of METHOD 5a; barotropic models: along their reference curve, which is then
//!   also the exact derivative of `density(p)`).
//! - `drho_dp_const_e(p, e)` is `d rho/d p` at constant `e` (the exact derivative of
//!   `density(p, e)` in its first argument), for a Newton solve at frozen energies. For
//!   barotropic models it equals `rho * compressibility`.
//! - Every function checks its inputs and its valid range and returns [`EosError`] outside it,
//!   never NaN. Tension (negative pressure) is allowed where the model allows it, see each model.
//!
//! # Stored energy of a barotropic model
//! A barotropic fluid stores the work done on it along its reference curve:
//! [`Eos::barotropic_energy`] gives `e(rho) = int_{rho_ref}^{rho} p(r)/r^2 dr` (J/kg), so that
//! `de/drho = p/rho^2`, i.e. `de = -p dv`. Conventions:
//! - the lower limit is the model's own reference density ([`Eos::barotropic_reference`]:
//!   Tait `rho0`, linear bulk and the gas isentropes `rho_ref`, Mie-Gruneisen `rho0`), so
//!   `e(rho_ref) = 0`;
//! - the integrand is the absolute pressure, so with `p_ref` the pressure at `rho_ref`
//!   `e = e_el + p_ref (1/rho_ref - 1/rho)`: the elastic part `e_el = int (p - p_ref)/r^2 dr >= 0`
//!   (zero only at `rho_ref`) plus the work against the reference pressure, `p_ref dV` per unit
//!   mass, which is negative for expansion. The split matters only for the reading of one
//!   number: an energy account uses differences of `sum m e`, and in a closed domain whose
//!   fluids share one `p_ref` and keep their total volume the `p_ref` parts of those
//!   differences cancel;
//! - closed forms with the cancellation near `rho_ref` removed (`expm1`, `ln_1p` and short
//!   series), so the elastic part keeps its accuracy at small strains (tests: 1e-12 of the
//!   scale against a quadrature, and `c^2 x^2/2` at strains `x` of 1e-9). Thermal forms have
//!   none (`None`): their energy is a state variable.

mod ideal_gas;
mod linear_bulk;
mod mie_gruneisen;
mod stiffened_gas;
mod tait;

pub use ideal_gas::{AIR_GAS_CONSTANT, IdealGas};
pub use linear_bulk::LinearBulk;
pub use mie_gruneisen::MieGruneisen;
pub use stiffened_gas::StiffenedGas;
pub use tait::Tait;

use crate::error::EosError;

/// How a gas-type model (ideal gas, stiffened gas) closes its pressure law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Closure {
    /// Full thermal form: the pressure depends on density and specific internal energy.
    Energy,
    /// Barotropic form: the isentrope through the reference state `(rho_ref, p_ref)`;
    /// the energy argument is ignored.
    Isentrope {
        /// Reference micro-density (kg/m^3), > 0.
        rho_ref: f64,
        /// Reference pressure (Pa) on the isentrope.
        p_ref: f64,
    },
}

/// Pressure and its partial derivatives at a state `(rho, e)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressurePartials {
    /// Pressure p(rho, e) (Pa).
    pub pressure: f64,
    /// dp/drho at constant e (m^2/s^2). Barotropic: the slope along the reference curve.
    pub dp_drho: f64,
    /// dp/de at constant rho (kg/m^3; equals Gruneisen Gamma times rho). Zero if barotropic.
    pub dp_de: f64,
}

impl PressurePartials {
    /// Isentropic sound speed squared `dp/drho + p/rho^2 dp/de`.
    #[inline]
    pub fn sound_speed_squared(&self, rho: f64) -> f64 {
        self.dp_drho + self.pressure / (rho * rho) * self.dp_de
    }
}

/// Everything the equilibration-pressure Newton step needs of one material at a trial pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateAtPressure {
    /// Micro-density rho(p, e) (kg/m^3).
    pub density: f64,
    /// Isentropic sound speed c (m/s).
    pub sound_speed: f64,
    /// Isentropic compressibility `kappa = beta = 1/(rho c^2)` (1/Pa).
    pub compressibility: f64,
    /// `d rho/d p` at constant e (s^2/m^2); the exact derivative of `density(p, e)`.
    pub drho_dp_const_e: f64,
}

/// An equation of state (enum dispatch: `Copy`, no allocation).
///
/// See the individual models for their formulas and valid ranges:
/// [`IdealGas`], [`StiffenedGas`], [`Tait`], [`MieGruneisen`], [`LinearBulk`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Eos {
    /// Ideal gas, thermal or isentropic.
    IdealGas(IdealGas),
    /// Stiffened gas, thermal or isentropic.
    StiffenedGas(StiffenedGas),
    /// Tait liquid (barotropic).
    Tait(Tait),
    /// Mie-Gruneisen with a linear Us-Up Hugoniot, thermal or on the Hugoniot.
    MieGruneisen(MieGruneisen),
    /// Constant bulk modulus (barotropic), for the volumetric response of solids.
    LinearBulk(LinearBulk),
}

macro_rules! dispatch {
    ($self:ident, $m:ident => $body:expr) => {
        match $self {
            Eos::IdealGas($m) => $body,
            Eos::StiffenedGas($m) => $body,
            Eos::Tait($m) => $body,
            Eos::MieGruneisen($m) => $body,
            Eos::LinearBulk($m) => $body,
        }
    };
}

impl Eos {
    /// Model name, as used in error messages.
    pub fn name(&self) -> &'static str {
        dispatch!(self, m => m.name())
    }

    /// True if the pressure depends on density alone (the energy argument is ignored).
    pub fn is_barotropic(&self) -> bool {
        dispatch!(self, m => m.is_barotropic())
    }

    /// Checks the parameters (e.g. gamma > 1, positive moduli).
    pub fn validate(&self) -> Result<(), EosError> {
        dispatch!(self, m => m.validate())
    }

    /// Pressure p(rho, e) (Pa).
    pub fn pressure(&self, rho: f64, e: f64) -> Result<f64, EosError> {
        Ok(self.partials(rho, e)?.pressure)
    }

    /// Micro-density at pressure `p` and specific internal energy `e` (barotropic: `e` ignored).
    pub fn density(&self, p: f64, e: f64) -> Result<f64, EosError> {
        dispatch!(self, m => m.density(p, e))
    }

    /// Pressure and its partial derivatives at `(rho, e)`.
    pub fn partials(&self, rho: f64, e: f64) -> Result<PressurePartials, EosError> {
        dispatch!(self, m => m.partials(rho, e))
    }

    /// Isentropic sound speed c(rho, e) (m/s).
    pub fn sound_speed(&self, rho: f64, e: f64) -> Result<f64, EosError> {
        let pp = self.partials(rho, e)?;
        checked_sound_speed(self.name(), &pp, rho)
    }

    /// Isentropic compressibility `beta = -(1/v) dv/dp = 1/(rho c^2)` at pressure `p`, energy `e`.
    pub fn compressibility(&self, p: f64, e: f64) -> Result<f64, EosError> {
        Ok(self.at_pressure(p, e)?.compressibility)
    }

    /// `d rho/d p` at constant `e`, at pressure `p`.
    pub fn drho_dp_const_e(&self, p: f64, e: f64) -> Result<f64, EosError> {
        Ok(self.at_pressure(p, e)?.drho_dp_const_e)
    }

    /// Density, sound speed, compressibility and `d rho/d p|_e` at pressure `p`, energy `e`,
    /// in one call (one density inversion).
    pub fn at_pressure(&self, p: f64, e: f64) -> Result<StateAtPressure, EosError> {
        let rho = self.density(p, e)?;
        let pp = self.partials(rho, e)?;
        let c = checked_sound_speed(self.name(), &pp, rho)?;
        if !(pp.dp_drho > 0.0 && pp.dp_drho.is_finite()) {
            return Err(EosError::OutOfRange {
                model: self.name(),
                quantity: "dp/drho at constant e",
                value: pp.dp_drho,
                valid: "dp/drho > 0 (density must increase with pressure)",
            });
        }
        Ok(StateAtPressure {
            density: rho,
            sound_speed: c,
            compressibility: 1.0 / (rho * c * c),
            drho_dp_const_e: 1.0 / pp.dp_drho,
        })
    }

    /// Temperature T(rho, e) (K), thermal models only.
    pub fn temperature(&self, rho: f64, e: f64) -> Result<f64, EosError> {
        dispatch!(self, m => m.temperature(rho, e))
    }

    /// Specific internal energy e(rho, T) (J/kg), thermal models only.
    pub fn specific_energy(&self, rho: f64, temperature: f64) -> Result<f64, EosError> {
        dispatch!(self, m => m.specific_energy(rho, temperature))
    }

    /// Specific internal energy at density `rho` and pressure `p`, the inverse of
    /// `pressure(rho, e)` in `e` (thermal models only; closed form, every thermal model here is
    /// linear in `e`). Errors for barotropic models ([`EosError::NotThermal`]), for states outside
    /// the range, and for Mie-Gruneisen with `Gamma0 = 0` (pressure independent of `e`).
    pub fn specific_energy_from_pressure(&self, rho: f64, p: f64) -> Result<f64, EosError> {
        let not_thermal = EosError::NotThermal {
            model: self.name(),
            quantity: "specific energy from pressure",
        };
        if self.is_barotropic() {
            return Err(not_thermal);
        }
        check_density(self.name(), rho)?;
        check_finite(self.name(), "pressure", p)?;
        let e = match self {
            Eos::IdealGas(m) => p / ((m.gamma - 1.0) * rho),
            Eos::StiffenedGas(m) => (p + m.gamma * m.p_inf) / ((m.gamma - 1.0) * rho),
            Eos::MieGruneisen(m) => {
                let g = m.gamma0 * m.rho0;
                if g <= 0.0 {
                    return Err(EosError::InvalidParameter {
                        model: self.name(),
                        parameter: "gamma0",
                        value: m.gamma0,
                        valid: "Gamma0 > 0 to invert p(rho, e) in e",
                    });
                }
                let p_cold = m.partials(rho, 0.0)?.pressure;
                (p - p_cold) / g
            }
            Eos::Tait(_) | Eos::LinearBulk(_) => return Err(not_thermal),
        };
        // Validates the state (range, c^2 > 0).
        let pp = self.partials(rho, e)?;
        checked_sound_speed(self.name(), &pp, rho)?;
        Ok(e)
    }

    /// Specific heat at constant volume (J/(kg K)), thermal models only.
    pub fn cv(&self) -> Result<f64, EosError> {
        dispatch!(self, m => m.cv_thermal())
    }

    /// The reference state `(rho_ref, p_ref)` from which [`Eos::barotropic_energy`] is
    /// measured (`p_ref = p(rho_ref)`); `None` for the thermal forms.
    pub fn barotropic_reference(&self) -> Option<(f64, f64)> {
        match *self {
            Eos::IdealGas(m) => match m.closure {
                Closure::Isentrope { rho_ref, p_ref } => Some((rho_ref, p_ref)),
                Closure::Energy => None,
            },
            Eos::StiffenedGas(m) => match m.closure {
                Closure::Isentrope { rho_ref, p_ref } => Some((rho_ref, p_ref)),
                Closure::Energy => None,
            },
            Eos::Tait(m) => Some((m.rho0, m.p0)),
            Eos::MieGruneisen(m) => (!m.thermal).then_some((m.rho0, 0.0)),
            Eos::LinearBulk(m) => Some((m.rho_ref, m.p_ref)),
        }
    }

    /// Stored specific energy of a barotropic model at micro-density `rho` (J/kg):
    /// `e(rho) = int_{rho_ref}^{rho} p(r)/r^2 dr`, the work `-int p dv` done on unit mass from
    /// the reference state of [`Eos::barotropic_reference`] (module docs: conventions).
    ///
    /// `None` for the thermal forms (their energy is carried by the solver); `Some(Err)` for a
    /// density outside the model's range (the same range as [`Eos::partials`]).
    pub fn barotropic_energy(&self, rho: f64) -> Option<Result<f64, EosError>> {
        dispatch!(self, m => m.barotropic_energy(rho))
    }
}

impl From<IdealGas> for Eos {
    fn from(m: IdealGas) -> Self {
        Eos::IdealGas(m)
    }
}
impl From<StiffenedGas> for Eos {
    fn from(m: StiffenedGas) -> Self {
        Eos::StiffenedGas(m)
    }
}
impl From<Tait> for Eos {
    fn from(m: Tait) -> Self {
        Eos::Tait(m)
    }
}
impl From<MieGruneisen> for Eos {
    fn from(m: MieGruneisen) -> Self {
        Eos::MieGruneisen(m)
    }
}
impl From<LinearBulk> for Eos {
    fn from(m: LinearBulk) -> Self {
        Eos::LinearBulk(m)
    }
}

/// `c` from the partials, with a range check (c^2 > 0 and finite).
pub(crate) fn checked_sound_speed(
    model: &'static str,
    pp: &PressurePartials,
    rho: f64,
) -> Result<f64, EosError> {
    let c2 = pp.sound_speed_squared(rho);
    if c2 > 0.0 && c2.is_finite() {
        Ok(c2.sqrt())
    } else {
        Err(EosError::OutOfRange {
            model,
            quantity: "sound speed squared",
            value: c2,
            valid: "c^2 > 0",
        })
    }
}

/// Checks a density argument: finite and > 0.
pub(crate) fn check_density(model: &'static str, rho: f64) -> Result<(), EosError> {
    if rho > 0.0 && rho.is_finite() {
        Ok(())
    } else {
        Err(EosError::OutOfRange {
            model,
            quantity: "density",
            value: rho,
            valid: "finite rho > 0",
        })
    }
}

/// Checks that a value is finite.
pub(crate) fn check_finite(
    model: &'static str,
    quantity: &'static str,
    x: f64,
) -> Result<(), EosError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(EosError::OutOfRange {
            model,
            quantity,
            value: x,
            valid: "finite",
        })
    }
}

/// Checks a parameter against a predicate.
pub(crate) fn check_param(
    model: &'static str,
    parameter: &'static str,
    value: f64,
    ok: bool,
    valid: &'static str,
) -> Result<(), EosError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(EosError::InvalidParameter {
            model,
            parameter,
            value,
            valid,
        })
    }
}

/// Checks a computed result: finite (guards overflow, e.g. huge powers).
pub(crate) fn finite_result(
    model: &'static str,
    quantity: &'static str,
    x: f64,
) -> Result<f64, EosError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(EosError::OutOfRange {
            model,
            quantity,
            value: x,
            valid: "result must be finite (input too extreme)",
        })
    }
}

/// `1 / k!` for `k = 0..=15`.
const INVERSE_FACTORIALS: [f64; 16] = {
    let mut a = [1.0; 16];
    let mut f = 1.0;
    let mut k = 1;
    while k < 16 {
        f *= k as f64;
        a[k] = 1.0 / f;
        k += 1;
    }
    a
};

/// `expm1(x) - x = x^2/2! + x^3/3! + ...`, without the cancellation of the difference for small
/// `|x|` (series below 0.2: 14 terms, truncation under 1e-19 of the sum).
pub(crate) fn expm1_minus_x(x: f64) -> f64 {
    if x.abs() < 0.2 {
        // Horner in x of sum_{k=2}^{15} x^k / k!, with the reciprocal factorials as constants
        // (no division: the energy ledger evaluates this per cell and material every step)
        let mut s = 0.0;
        for c in INVERSE_FACTORIALS[2..].iter().rev() {
            s = s * x + c;
        }
        s * x * x
    } else {
        x.exp_m1() - x
    }
}

/// `int_{rho_ref}^{rho} p(r)/r^2 dr` for the power law `p = b [(rho/rho_ref)^n - 1] + p_ref`
/// (Tait; the gas isentropes with `b = p_ref + p_inf`, `n = gamma`):
/// `b/(rho_ref (n-1)) [(rho/rho_ref)^(n-1) - 1] + (p_ref - b)(1/rho_ref - 1/rho)`, written with
/// `s = ln(rho/rho_ref)` as
/// `b/rho_ref [E((n-1) s)/(n-1) + E(-s)] - p_ref/rho_ref expm1(-s)`, `E(x) = expm1(x) - x`,
/// whose bracket (the elastic part, `n s^2/2` to leading order) has no cancellation.
pub(crate) fn power_law_energy(
    model: &'static str,
    rho_ref: f64,
    b: f64,
    n: f64,
    p_ref: f64,
    rho: f64,
) -> Result<f64, EosError> {
    check_density(model, rho)?;
    let s = (rho / rho_ref).ln();
    let elastic = b / rho_ref * (expm1_minus_x((n - 1.0) * s) / (n - 1.0) + expm1_minus_x(-s));
    let reference_work = -p_ref / rho_ref * (-s).exp_m1();
    finite_result(model, "stored energy", elastic + reference_work)
}
