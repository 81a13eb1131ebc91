//! Equilibration pressure of one cell (METHOD step 2, section 5a.1).
//!
//! Find the pressure `p` at which the materials of the cell exactly fill it,
//! `r(p) = sum_k theta_k(p) - 1 = 0`, with `theta_k = m_k / (V rho_k(p, e_k))` for Eulerian
//! materials (the EOS inverted at frozen specific energy, barotropic: along the reference curve)
//! and `theta_s(p) = theta_s0 exp(-(p - p_s)/K_s)` for Lagrangian materials (their volume from
//! the points at their own mean pressure `p_s`, answering the cell pressure through their bulk
//! modulus). `r` decreases monotonically in `p`; Newton steps use
//! `d theta_k/dp = -theta_k (d rho_k/dp)/rho_k`, safeguarded by a bracket that is bisected when
//! a Newton step leaves it or the EOS leaves its valid range (Kashiwa & Rauenzahn 1994;
//! Uintah ICE_EQ.tex "computeEquilibrationPressure" describes the same Newton iteration).
//!
//! With a [`crate::Cavitation`] cut-off the bracket starts at `p_cav`; if the materials do not
//! fill the cell even at `p_cav`, the pressure stays there and the rest is void.

use constitutive::Eos;

/// A Lagrangian material's contribution to one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SolidInCell {
    /// Volume fraction at its own pressure.
    pub theta0: f64,
    /// 1 / bulk modulus (0 for rigid).
    pub kappa: f64,
    /// The pressure at which `theta0` holds.
    pub p_ref: f64,
    /// Mass in the cell.
    pub mass: f64,
}

/// Why an equilibration failed (the caller adds cell and material names).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct EquilibrationFailure {
    pub iterations: usize,
    pub last_pressure: f64,
    pub residual: f64,
    pub reason: String,
}

/// Result of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CellEquilibrium {
    pub pressure: f64,
    pub void_fraction: f64,
}

/// Outputs per material (Eulerian first, then Lagrangian).
pub(crate) struct MaterialOut<'a> {
    pub rho0: &'a mut [f64],
    pub theta: &'a mut [f64],
    pub kappa: &'a mut [f64],
    pub sound: &'a mut [f64],
}

/// Inputs of one cell.
pub(crate) struct CellInput<'a> {
    pub eos: &'a [Eos],
    pub mass: &'a [f64],
    /// Specific internal energy per Eulerian material (ignored by barotropic EOSs).
    pub energy: &'a [f64],
    /// Energy used for materials absent from the cell.
    pub absent_energy: &'a [f64],
    pub solids: &'a [SolidInCell],
    pub volume: f64,
    pub guess: f64,
    pub cavitation: Option<f64>,
    pub max_iterations: usize,
    /// A cell without any material keeps `guess` (used for time-step estimates without the
    /// Lagrangian materials that fill such cells).
    pub allow_empty: bool,
}

/// Lowest pressure each EOS admits (a starting bracket; the EOS itself has the last word).
pub(crate) fn pressure_floor(eos: &Eos) -> f64 {
    match eos {
        Eos::IdealGas(_) => 0.0,
        Eos::StiffenedGas(s) => -s.p_inf,
        Eos::Tait(t) => t.p0 - t.b,
        Eos::MieGruneisen(_) | Eos::LinearBulk(_) => f64::NEG_INFINITY,
    }
}

/// Equilibrates one cell, filling `out` for every material.
pub(crate) fn equilibrate_cell(
    inp: &CellInput<'_>,
    out: &mut MaterialOut<'_>,
) -> Result<CellEquilibrium, EquilibrationFailure> {
    let ne = inp.eos.len();
    let v = inp.volume;
    let present = |k: usize| inp.mass[k] > 0.0;
    let n_present = (0..ne).filter(|&k| present(k)).count();
    let fail = |it: usize, p: f64, r: f64, reason: String| EquilibrationFailure {
        iterations: it,
        last_pressure: p,
        residual: r,
        reason,
    };
    // Residual r(p) = sum theta - 1 and its derivative.
    let residual = |p: f64| -> Result<(f64, f64), String> {
        let mut r = -1.0;
        let mut dr = 0.0;
        for k in 0..ne {
            if !present(k) {
                continue;
            }
            let s = inp.eos[k]
                .at_pressure(p, inp.energy[k])
                .map_err(|e| e.to_string())?;
            let th = inp.mass[k] / (v * s.density);
            r += th;
            dr -= th * s.drho_dp_const_e / s.density;
        }
        for s in inp.solids {
            if s.theta0 > 0.0 {
                let th = s.theta0 * (-(p - s.p_ref) * s.kappa).exp();
                r += th;
                dr -= th * s.kappa;
            }
        }
        Ok((r, dr))
    };

    let mut p;
    let mut void = 0.0;
    let mut iterations = 0;
    let solids_present = inp.solids.iter().any(|s| s.theta0 > 0.0);
    // The partials of a single material filling the cell, reused for its outputs.
    let mut single = None;
    if n_present == 1 && !solids_present {
        // One material fills the cell: invert its EOS directly.
        let k = (0..ne).find(|&k| present(k)).unwrap_or(0);
        let rho = inp.mass[k] / v;
        // With a cut-off, a density too low for the EOS (a nearly empty cell) is cavitated.
        p = match (inp.eos[k].partials(rho, inp.energy[k]), inp.cavitation) {
            (Ok(pp), _) => {
                single = Some(pp);
                pp.pressure
            }
            (Err(_), Some(pc)) => pc - 1.0,
            (Err(e), None) => return Err(fail(0, f64::NAN, f64::NAN, e.to_string())),
        };
        if let Some(pc) = inp.cavitation
            && p < pc
        {
            p = pc;
            let s = inp.eos[k]
                .at_pressure(pc, inp.energy[k])
                .map_err(|e| fail(0, pc, f64::NAN, e.to_string()))?;
            void = (1.0 - inp.mass[k] / (v * s.density)).max(0.0);
        }
    } else if n_present == 0 && !solids_present {
        if !inp.allow_empty {
            return Err(fail(
                0,
                f64::NAN,
                f64::NAN,
                "the cell holds no material".into(),
            ));
        }
        p = inp.guess;
    } else {
        let mut lo = f64::NEG_INFINITY;
        for k in 0..ne {
            if present(k) {
                lo = lo.max(pressure_floor(&inp.eos[k]));
            }
        }
        let mut lo_open = true; // lo itself is not admissible
        if let Some(pc) = inp.cavitation
            && pc > lo
        {
            lo = pc;
            lo_open = false;
        }
        let mut hi = f64::INFINITY;
        let mut done = false;
        p = inp.guess;
        if !lo_open {
            // Cavitation: does the cell fill at p_cav?
            match residual(lo) {
                Ok((r, _)) if r <= 0.0 => {
                    p = lo;
                    void = -r;
                    done = true;
                }
                Ok(_) => {}
                Err(e) => {
                    return Err(fail(
                        0,
                        lo,
                        f64::NAN,
                        format!("EOS at the cavitation pressure: {e}"),
                    ));
                }
            }
        }
        if !done {
            let scale = p.abs().max(1.0);
            if !(p > lo) || !p.is_finite() {
                p = if lo.is_finite() {
                    lo + scale.max(lo.abs()) * 1e-3
                } else {
                    0.0
                };
            }
            let mut last_r = f64::NAN;
            let mut last_p = f64::NAN;
            let mut last_step = f64::INFINITY;
            loop {
                if iterations >= inp.max_iterations {
                    // A cell whose volume is matched to 1e-9 has converged for every physical
                    // purpose (e.g. a cell a solid fills but for fluid traces of 1e-30 kg,
                    // whose residual stalls near 1e-11 as the bracket closes on p = 0).
                    if last_r.abs() <= 1e-9 {
                        break;
                    }
                    // Still short of volume with the pressure fallen to within 1e-12 Pa of the
                    // cavitation cut-off (a gas trace of 1e-190 kg in a cell a solid nearly
                    // fills has its root below any representable pressure): the cell has
                    // cavitated, the rest is void.
                    if let Some(pc) = inp.cavitation
                        && last_r < 0.0
                        && last_p - pc <= 1e-12 * pc.abs().max(1.0)
                    {
                        p = last_p;
                        void = -last_r;
                        break;
                    }
                    return Err(fail(iterations, p, last_r, "iteration cap reached".into()));
                }
                iterations += 1;
                let next = match residual(p) {
                    Err(_) => {
                        // Outside a material's valid range: below the admissible pressures.
                        lo = p;
                        lo_open = true;
                        bisect(lo, hi, p)
                    }
                    Ok((r, dr)) => {
                        last_r = r;
                        last_p = p;
                        if r > 0.0 {
                            lo = p;
                            lo_open = false;
                        } else {
                            hi = p;
                        }
                        if r.abs() <= 1e-15 {
                            break;
                        }
                        let newton = p - r / dr;
                        // Newton inside the bracket, unless it crawls (a step over half the
                        // one before it, as in Numerical Recipes' `rtsafe`): a gas trace's
                        // volume goes as p^(-1/gamma), and Newton from the low side of its
                        // root gains only a factor 2.4 in p per step.
                        let crawling = (newton - p).abs() > 0.5 * last_step;
                        if newton > lo && newton < hi && newton.is_finite() && !crawling {
                            newton
                        } else {
                            bisect(lo, hi, p)
                        }
                    }
                };
                last_step = (next - p).abs();
                let tol = 1e-15 * (p.abs() + next.abs()) + f64::MIN_POSITIVE;
                if (next - p).abs() <= tol && !lo_open {
                    p = next;
                    break;
                }
                if hi.is_finite()
                    && lo.is_finite()
                    && hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(lo.abs())
                {
                    p = if lo_open { hi } else { next };
                    break;
                }
                p = next;
            }
            // However the iteration ended: still short of volume with the pressure within
            // 1e-12 Pa of the cavitation cut-off (the root of a gas trace of 1e-190 kg lies
            // below any representable pressure; the bracket closes among subnormal numbers),
            // the cell has cavitated, the rest is void.
            if let Some(pc) = inp.cavitation
                && void == 0.0
                && last_r < -1e-12
                && last_p - pc <= 1e-12 * pc.abs().max(1.0)
            {
                p = last_p;
                void = -last_r;
            }
            let _ = lo_open;
        }
    }

    // Fill the per-material outputs at the final pressure.
    let mut theta_sum = 0.0;
    if n_present == 1 && !solids_present && void == 0.0 {
        // One material filling the cell: its state is (m / V, e); no density inversion.
        let k = (0..ne).find(|&k| present(k)).unwrap_or(0);
        let rho = inp.mass[k] / v;
        let pp = match single {
            Some(pp) => pp,
            None => inp.eos[k]
                .partials(rho, inp.energy[k])
                .map_err(|e| fail(0, p, f64::NAN, e.to_string()))?,
        };
        let c2 = pp.sound_speed_squared(rho);
        if !(c2 > 0.0) || !c2.is_finite() {
            return Err(fail(
                0,
                p,
                f64::NAN,
                format!("sound speed squared {c2:e} of material {k}"),
            ));
        }
        for j in 0..ne {
            if j == k {
                out.rho0[j] = rho;
                out.kappa[j] = 1.0 / (rho * c2);
                out.sound[j] = c2.sqrt();
                out.theta[j] = 1.0;
            } else {
                let e = inp.absent_energy[j];
                match inp.eos[j].at_pressure(p, e) {
                    Ok(s) => {
                        out.rho0[j] = s.density;
                        out.kappa[j] = s.compressibility;
                        out.sound[j] = s.sound_speed;
                    }
                    Err(_) => {
                        out.rho0[j] = 1.0;
                        out.kappa[j] = 0.0;
                        out.sound[j] = 0.0;
                    }
                }
                out.theta[j] = 0.0;
            }
        }
        for (s, solid) in inp.solids.iter().enumerate() {
            out.theta[ne + s] = 0.0;
            out.kappa[ne + s] = solid.kappa;
            out.rho0[ne + s] = 1.0;
            out.sound[ne + s] = 0.0;
        }
        return Ok(CellEquilibrium {
            pressure: p,
            void_fraction: 0.0,
        });
    }
    for k in 0..ne {
        let e = if present(k) {
            inp.energy[k]
        } else {
            inp.absent_energy[k]
        };
        match inp.eos[k].at_pressure(p, e) {
            Ok(s) => {
                out.rho0[k] = s.density;
                out.kappa[k] = s.compressibility;
                out.sound[k] = s.sound_speed;
                out.theta[k] = if present(k) {
                    inp.mass[k] / (v * s.density)
                } else {
                    0.0
                };
            }
            Err(err) => {
                if present(k) {
                    return Err(fail(
                        iterations,
                        p,
                        f64::NAN,
                        format!("EOS of material {k} at the final pressure: {err}"),
                    ));
                }
                out.rho0[k] = 1.0;
                out.kappa[k] = 0.0;
                out.sound[k] = 0.0;
                out.theta[k] = 0.0;
            }
        }
        theta_sum += out.theta[k];
    }
    for (s, solid) in inp.solids.iter().enumerate() {
        let k = ne + s;
        let th = if solid.theta0 > 0.0 {
            solid.theta0 * (-(p - solid.p_ref) * solid.kappa).exp()
        } else {
            0.0
        };
        out.theta[k] = th;
        out.kappa[k] = solid.kappa;
        out.rho0[k] = if th > 0.0 { solid.mass / (v * th) } else { 1.0 };
        out.sound[k] = if solid.kappa > 0.0 && th > 0.0 {
            (1.0 / (solid.kappa * out.rho0[k])).sqrt()
        } else {
            0.0
        };
        theta_sum += th;
    }
    if !theta_sum.is_finite() {
        return Err(fail(
            iterations,
            p,
            f64::NAN,
            "non-finite volume fractions".into(),
        ));
    }
    Ok(CellEquilibrium {
        pressure: p,
        void_fraction: void,
    })
}

/// Midpoint of the bracket, or an expansion away from the finite end.
fn bisect(lo: f64, hi: f64, p: f64) -> f64 {
    match (lo.is_finite(), hi.is_finite()) {
        // A positive bracket spanning orders of magnitude is bisected in ln p: a cell a
        // solid fills but for a 1e-30 kg trace of gas has its root near 1e-30 Pa, which
        // arithmetic halving from 1e5 Pa reaches only after about 115 steps. From a bracket
        // open down to 0 the descent is by 1e-16 per step: a root near 1e-176 Pa (a gas
        // trace of 1e-142 kg) is then bracketed after 12 steps, where 1e-4 took 45 and
        // left too few for the bisection in ln p.
        (true, true) if lo >= 0.0 && hi > 4.0 * lo => {
            if lo > 0.0 {
                // (not sqrt(lo hi): the product of 2.6e-186 and 1.1e-170 underflows to 0)
                lo.sqrt() * hi.sqrt()
            } else {
                hi * 1e-16
            }
        }
        (true, true) => 0.5 * (lo + hi),
        (true, false) => lo + 2.0 * (p - lo).abs().max(lo.abs()).max(1.0),
        (false, true) => hi - 2.0 * (hi - p).abs().max(hi.abs()).max(1.0),
        (false, false) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use constitutive::{Closure, IdealGas, StiffenedGas};

    fn run(
        eos: &[Eos],
        mass: &[f64],
        energy: &[f64],
        solids: &[SolidInCell],
        cav: Option<f64>,
    ) -> (CellEquilibrium, Vec<f64>) {
        run_from(1e5, 100, eos, mass, energy, solids, cav)
    }

    /// One cell from `guess` within `max_iterations`: its equilibrium and volume fractions.
    fn run_from(
        guess: f64,
        max_iterations: usize,
        eos: &[Eos],
        mass: &[f64],
        energy: &[f64],
        solids: &[SolidInCell],
        cav: Option<f64>,
    ) -> (CellEquilibrium, Vec<f64>) {
        let n = eos.len() + solids.len();
        let (mut a, mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let inp = CellInput {
            eos,
            mass,
            energy,
            absent_energy: energy,
            solids,
            volume: 1.0,
            guess,
            cavitation: cav,
            max_iterations,
            allow_empty: false,
        };
        let mut out = MaterialOut {
            rho0: &mut a,
            theta: &mut b,
            kappa: &mut c,
            sound: &mut d,
        };
        let r = equilibrate_cell(&inp, &mut out).unwrap();
        (r, b)
    }

    #[test]
    fn water_air_mixture_fills_the_cell_at_the_common_pressure() {
        let water =
            Eos::StiffenedGas(StiffenedGas::new(4.4, 6e8, 4186.0, Closure::Energy).unwrap());
        let air = Eos::IdealGas(IdealGas::new(1.4, 717.5, Closure::Energy).unwrap());
        // Both materials at p = 2e6 Pa: water rho 1000 (theta 0.3), air rho 20 (theta 0.7).
        let p = 2e6;
        let ew = (p + 4.4 * 6e8) / (3.4 * 1000.0);
        let ea = p / (0.4 * 20.0);
        let (r, th) = run(&[water, air], &[300.0, 14.0], &[ew, ea], &[], None);
        assert!(((r.pressure - p) / p).abs() < 1e-12, "p = {}", r.pressure);
        assert!((th[0] - 0.3).abs() < 1e-13 && (th[1] - 0.7).abs() < 1e-13);
    }

    #[test]
    fn rigid_solid_takes_its_volume_and_cavitation_opens_a_void() {
        let water = Eos::StiffenedGas(StiffenedGas::water());
        // Half the cell is a rigid solid: water of mass 500 fills the rest at 1 atm.
        let solid = SolidInCell {
            theta0: 0.5,
            kappa: 0.0,
            p_ref: 0.0,
            mass: 3900.0,
        };
        let (r, th) = run(&[water], &[500.0], &[0.0], &[solid], None);
        assert!((r.pressure - 101_325.0).abs() < 1e-3, "p = {}", r.pressure);
        assert!((th[0] + th[1] - 1.0).abs() < 1e-15);
        // Less water than fills the cell at p_cav = 0: the pressure is held and a void opens.
        let (r, th) = run(&[water], &[990.0], &[0.0], &[], Some(0.0));
        assert_eq!(r.pressure, 0.0);
        assert!(r.void_fraction > 0.0 && (th[0] + r.void_fraction - 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_cell_a_solid_fills_but_for_fluid_traces_converges() {
        // A solid fills the cell but for 5e-11 at p = 0, with 3e-30 kg of air: the air fills
        // the rest only near 1e-22 Pa, which bracketing from the 1e5 Pa guess does not reach
        // within the iteration cap (the air's volume goes as p^(-1/gamma)); the cell is
        // accepted with its volume matched to 1e-9 (before: "iteration cap reached").
        let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, 101_325.0));
        let solid = SolidInCell {
            theta0: 1.0 - 5e-11,
            kappa: 1.0 / 1.6e11,
            p_ref: 0.0,
            mass: 7800.0,
        };
        let (r, th) = run(&[air], &[3e-30], &[0.0], &[solid], Some(0.0));
        let sum: f64 = th.iter().sum::<f64>() + r.void_fraction;
        assert!((sum - 1.0).abs() <= 1e-9, "sum {sum}, p {}", r.pressure);
        assert!(r.pressure.is_finite() && r.pressure >= 0.0);
    }

    #[test]
    fn a_gas_trace_filling_a_solid_cell_converges_to_its_tiny_pressure() {
        // A solid cell leaving 0.2% of the volume to a 3e-27 kg trace of air (the state a
        // 4 mm grid reached inside a steel projectile): the air fills the gap only near
        // p ~ 1e-24 Pa. Bisection in ln p reaches it within the cap and matches the volume
        // to round-off; before, arithmetic halving stopped at the cap with a residual of
        // -2e-3.
        let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, 101_325.0));
        let solid = SolidInCell {
            theta0: 0.998,
            kappa: 1.0 / 1.6e11,
            p_ref: 0.0,
            mass: 7800.0,
        };
        for cav in [Some(0.0), None] {
            let (r, th) = run(&[air], &[3e-27], &[0.0], &[solid], cav);
            let sum: f64 = th.iter().sum::<f64>() + r.void_fraction;
            assert!((sum - 1.0).abs() <= 1e-12, "sum {sum}, p {}", r.pressure);
            assert!(r.pressure > 0.0 && r.pressure < 1e-20, "p {}", r.pressure);
        }
    }

    #[test]
    fn a_gas_trace_too_thin_to_fill_a_solid_cell_cavitates() {
        // 7e-191 kg of air with a solid leaving 1.7e-5 of the cell: the air's root lies
        // below any representable pressure. With a cut-off at 0 the cell cavitates, and the
        // void takes the rest (before: "iteration cap reached" at p = 0).
        let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, 101_325.0));
        let solid = SolidInCell {
            theta0: 1.0 - 1.7e-5,
            kappa: 1.0 / 1.6e11,
            p_ref: 0.0,
            mass: 7800.0,
        };
        let (r, th) = run(&[air], &[7e-191 / 6.4e-8], &[0.0], &[solid], Some(0.0));
        let sum: f64 = th.iter().sum::<f64>() + r.void_fraction;
        assert!((sum - 1.0).abs() <= 1e-12, "sum {sum}, p {}", r.pressure);
        assert!(r.pressure >= 0.0 && r.pressure <= 1e-12, "p {}", r.pressure);
        assert!(
            (r.void_fraction - 1.7e-5).abs() < 1e-9,
            "void {}",
            r.void_fraction
        );
    }

    #[test]
    fn a_gas_trace_from_far_below_its_root_converges() {
        // 2.3e-16 kg of air and 9.4e-19 kg of water (per 6.4e-8 m^3) in a cell a solid
        // fills but for 4.6e-4 (a 4 mm grid inside a projectile), with the iteration at
        // 1e-29 Pa, far below the root near 6e-3 Pa: plain Newton gains a factor 2.4 in p
        // per step and needs over 70 steps; safeguarded, it converges within 60.
        let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, 101_325.0));
        let water = Eos::Tait(constitutive::Tait::new(1000.0, 3.31e8, 7.15, 101_325.0).unwrap());
        let solid = SolidInCell {
            theta0: 1.0 - 4.6e-4,
            kappa: 1.0 / 1.6e11,
            p_ref: 0.0,
            mass: 7800.0,
        };
        let v = 6.4e-8;
        let mass = [9.4e-19 / v, 2.3e-16 / v];
        for guess in [1e5, 1e-29] {
            let (r, th) = run_from(
                guess,
                60,
                &[water, air],
                &mass,
                &[0.0, 0.0],
                &[solid],
                Some(0.0),
            );
            let sum: f64 = th.iter().sum::<f64>() + r.void_fraction;
            assert!(
                (sum - 1.0).abs() <= 1e-12,
                "guess {guess}: sum {sum}, p {}",
                r.pressure
            );
        }
    }

    #[test]
    fn a_gas_trace_with_its_root_near_1e_minus_176_pa_converges() {
        // Captured (a 3 mm grid inside a steel cylinder): 7.65e-142 kg of air in a cell of
        // 2.7e-8 m^3 that the solid fills but for 2.1e-5 at 0 Pa, from a starting pressure
        // of 1.08e6 Pa. The root is near 1e-186 Pa: the geometric mean of the bracket
        // underflowed to 0 there, and the iteration cycled between 0 and 1e-186 Pa.
        let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, 101_325.0));
        let solid = SolidInCell {
            theta0: 9.99974951473916e-1,
            kappa: 6.3e-12,
            p_ref: 5.779161870477223e5,
            mass: 2.1148647245593962e-4 / 2.7e-8,
        };
        let (r, th) = run_from(
            1.0780098903960153e6,
            100,
            &[air],
            &[7.653830200678648e-142 / 2.7e-8],
            &[0.0],
            &[solid],
            Some(0.0),
        );
        let sum: f64 = th.iter().sum::<f64>() + r.void_fraction;
        assert!((sum - 1.0).abs() <= 1e-12, "sum {sum}, p {}", r.pressure);
        assert!(r.pressure >= 0.0 && r.pressure < 1e-100, "p {}", r.pressure);
    }
}
