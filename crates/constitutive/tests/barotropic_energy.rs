//! The stored specific energy of the barotropic models, `e(rho) = int_{rho_ref}^{rho} p/r^2 dr`
//! ([`Eos::barotropic_energy`]), against an independent quadrature of the models' own
//! `pressure(rho)`, against the closed forms of the gas isentropes (the thermal form's energy
//! `(p + gamma p_inf)/((gamma - 1) rho)` along the isentrope), its derivative against
//! `p/rho^2`, and its small-amplitude limit.

use constitutive::{
    Closure, Eos, EosError, IdealGas, LinearBulk, MieGruneisen, StiffenedGas, Tait,
};

/// Every barotropic model with a density range `[lo, hi]` (factors of its reference density)
/// well inside its valid range.
fn models() -> Vec<(&'static str, Eos, f64, f64)> {
    vec![
        ("Tait water", Eos::Tait(Tait::water()), 0.9, 1.15),
        (
            "Tait, p0 = 0",
            Eos::Tait(Tait::new(1000.0, 3.0e8, 7.0, 0.0).unwrap()),
            0.8,
            1.3,
        ),
        (
            "linear bulk (steel)",
            Eos::LinearBulk(LinearBulk::new(7850.0, 101_325.0, 160e9).unwrap()),
            0.9,
            1.1,
        ),
        (
            "ideal gas isentrope",
            Eos::IdealGas(IdealGas::air_isentrope(1.2, 101_325.0)),
            0.05,
            20.0,
        ),
        (
            "stiffened gas water isentrope",
            Eos::StiffenedGas(StiffenedGas::water()),
            0.9,
            1.2,
        ),
        (
            "Mie-Gruneisen water (Hugoniot)",
            Eos::MieGruneisen(MieGruneisen::water(false)),
            0.8,
            1.6,
        ),
        (
            "Mie-Gruneisen steel (Hugoniot)",
            Eos::MieGruneisen(MieGruneisen::steel(false)),
            0.85,
            1.4,
        ),
    ]
}

fn energy(eos: &Eos, rho: f64) -> f64 {
    eos.barotropic_energy(rho)
        .expect("barotropic")
        .unwrap_or_else(|e| panic!("{rho}: {e}"))
}

/// Composite 8-point Gauss-Legendre quadrature of `p(r)/r^2` on `[a, b]` with `n` panels.
fn quadrature(eos: &Eos, a: f64, b: f64, n: usize) -> f64 {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let h = (b - a) / n as f64;
    let mut sum = 0.0;
    for i in 0..n {
        let mid = a + (i as f64 + 0.5) * h;
        for (x, w) in X.iter().zip(W) {
            for r in [mid - 0.5 * h * x, mid + 0.5 * h * x] {
                sum += w * eos.pressure(r, 0.0).unwrap() / (r * r);
            }
        }
    }
    0.5 * h * sum
}

/// The energy scale of a model over `[rho_ref, rho]`: `int |p|/r^2 dr` (quadrature).
fn scale(eos: &Eos, a: f64, b: f64) -> f64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    let n = 400;
    let h = (hi - lo) / n as f64;
    (0..n)
        .map(|i| {
            let r = lo + (i as f64 + 0.5) * h;
            h * eos.pressure(r, 0.0).unwrap().abs() / (r * r)
        })
        .sum()
}

#[test]
fn the_stored_energy_equals_a_quadrature_of_p_over_rho_squared() {
    // Gauss-Legendre with 64 and 128 panels agree to 1e-14 of the scale on these smooth
    // integrands (checked below), so the closed forms must agree with it to 1e-12 of the
    // scale `int |p|/r^2 dr` over the interval.
    for (name, eos, lo, hi) in models() {
        let (rho_ref, _) = eos.barotropic_reference().unwrap();
        let mut worst = 0.0f64;
        for i in 0..=24 {
            let rho = rho_ref * (lo + (hi - lo) * i as f64 / 24.0);
            let q64 = quadrature(&eos, rho_ref, rho, 64);
            let q128 = quadrature(&eos, rho_ref, rho, 128);
            let s = scale(&eos, rho_ref, rho).max(f64::MIN_POSITIVE);
            assert!(
                (q64 - q128).abs() <= 1e-14 * s + 1e-300,
                "{name} rho {rho}: quadrature not converged {q64} {q128}"
            );
            let rel = (energy(&eos, rho) - q128).abs() / s;
            worst = worst.max(if rho == rho_ref { 0.0 } else { rel });
            assert!(
                rel <= 1e-12 || rho == rho_ref,
                "{name} rho {rho}: e = {}, quadrature {q128}, scale {s}",
                energy(&eos, rho)
            );
        }
        println!("{name}: closed form vs quadrature, worst {worst:.1e} of the scale");
    }
}

#[test]
fn the_stored_energy_vanishes_at_the_reference_and_its_elastic_part_is_positive() {
    for (name, eos, lo, hi) in models() {
        let (rho_ref, p_ref) = eos.barotropic_reference().unwrap();
        assert_eq!(energy(&eos, rho_ref), 0.0, "{name}");
        for i in 0..=40 {
            let rho = rho_ref * (lo + (hi - lo) * i as f64 / 40.0);
            if rho == rho_ref {
                continue;
            }
            let elastic = energy(&eos, rho) - p_ref * (1.0 / rho_ref - 1.0 / rho);
            assert!(elastic > 0.0, "{name} rho {rho}: elastic part {elastic}");
        }
    }
}

#[test]
fn the_derivative_of_the_stored_energy_is_p_over_rho_squared() {
    // Richardson-extrapolated central differences (steps 1e-3 and 5e-4 of rho): truncation
    // O(h^4) ~ 1e-12 of c^2/rho; tolerance 1e-8 of max(|p|, 1e-3 rho c^2)/rho^2
    let d = |eos: &Eos, rho: f64, h: f64| {
        (energy(eos, rho * (1.0 + h)) - energy(eos, rho * (1.0 - h))) / (2.0 * h * rho)
    };
    let mut worst = 0.0f64;
    for (name, eos, lo, hi) in models() {
        let (rho_ref, _) = eos.barotropic_reference().unwrap();
        for i in 0..=20 {
            let rho = rho_ref * (lo + (hi - lo) * i as f64 / 20.0);
            let de = (4.0 * d(&eos, rho, 5e-4) - d(&eos, rho, 1e-3)) / 3.0;
            let p = eos.pressure(rho, 0.0).unwrap();
            let c = eos.sound_speed(rho, 0.0).unwrap();
            let want = p / (rho * rho);
            let s = p.abs().max(1e-3 * rho * c * c) / (rho * rho);
            worst = worst.max((de - want).abs() / s);
            assert!(
                (de - want).abs() <= 1e-8 * s,
                "{name} rho {rho}: de/drho {de}, p/rho^2 {want}"
            );
        }
    }
    println!("de/drho vs p/rho^2: worst {worst:.1e} of the scale");
}

#[test]
fn the_gas_isentropes_store_the_thermal_energy_along_them() {
    // closed form from the thermal form's own code: e_thermal(rho, p(rho)) - e_thermal(ref);
    // agreement to 1e-13 of the thermal energy at the reference
    let gases: Vec<(Eos, Eos)> = vec![
        (
            Eos::IdealGas(IdealGas::air_isentrope(1.2, 101_325.0)),
            Eos::IdealGas(IdealGas::air()),
        ),
        (
            Eos::StiffenedGas(StiffenedGas::water()),
            Eos::StiffenedGas(StiffenedGas {
                closure: Closure::Energy,
                ..StiffenedGas::water()
            }),
        ),
        (
            Eos::StiffenedGas(
                StiffenedGas::new(
                    1.9,
                    2.0e7,
                    1000.0,
                    Closure::Isentrope {
                        rho_ref: 50.0,
                        p_ref: 3.0e6,
                    },
                )
                .unwrap(),
            ),
            Eos::StiffenedGas(StiffenedGas::new(1.9, 2.0e7, 1000.0, Closure::Energy).unwrap()),
        ),
    ];
    for (isentrope, thermal) in gases {
        let (rho_ref, p_ref) = isentrope.barotropic_reference().unwrap();
        let e_ref = thermal
            .specific_energy_from_pressure(rho_ref, p_ref)
            .unwrap();
        for f in [0.3, 0.7, 0.95, 0.999, 1.001, 1.2, 2.0, 5.0] {
            let rho = f * rho_ref;
            let p = isentrope.pressure(rho, 0.0).unwrap();
            let want = thermal.specific_energy_from_pressure(rho, p).unwrap() - e_ref;
            let got = energy(&isentrope, rho);
            assert!(
                (got - want).abs() <= 1e-13 * e_ref,
                "{} rho {rho}: {got} vs {want}",
                isentrope.name()
            );
        }
    }
}

#[test]
fn the_acoustic_limit_is_half_c_squared_strain_squared_plus_the_reference_work() {
    // e = p_ref x/rho_ref + (c0^2/2 - p_ref/rho_ref) x^2 + O(x^3), x = rho/rho_ref - 1: the
    // elastic part (e minus the reference work p_ref (1/rho_ref - 1/rho)) is
    // c0^2 x^2/2 (1 + O(x)); checked to 1e-6 relative at x = +-1e-9 (where the textbook
    // form, whose first-order terms of size B x/rho0 cancel, is off by about the elastic part
    // itself for Tait water), 1e-4 at 1e-6, 1e-3 at 1e-4
    for (name, eos, _, _) in models() {
        let (rho_ref, p_ref) = eos.barotropic_reference().unwrap();
        let c0 = eos.sound_speed(rho_ref, 0.0).unwrap();
        for x0 in [1e-9, -1e-9, 1e-6, -1e-6, 1e-4, -1e-4] {
            // x from the rounded density itself (exact: Sterbenz), and the reference work
            // p_ref (1/rho_ref - 1/rho) = p_ref x/(rho_ref q) without its cancellation
            let rho = rho_ref * (1.0 + x0);
            let q = rho / rho_ref;
            let x = q - 1.0;
            let elastic = energy(&eos, rho) - p_ref / rho_ref * (x / q);
            let want = 0.5 * c0 * c0 * x * x;
            let tol = if x.abs() < 1e-8 {
                1e-6
            } else if x.abs() < 1e-5 {
                1e-4
            } else {
                1e-3
            };
            assert!(
                ((elastic - want) / want).abs() < tol,
                "{name} x {x}: elastic {elastic:e}, c0^2 x^2/2 = {want:e}"
            );
        }
    }
}

#[test]
fn thermal_forms_have_no_stored_energy_function_and_bad_states_are_errors() {
    assert!(
        Eos::IdealGas(IdealGas::air())
            .barotropic_energy(1.0)
            .is_none()
    );
    assert!(
        Eos::MieGruneisen(MieGruneisen::water(true))
            .barotropic_energy(1000.0)
            .is_none()
    );
    assert!(
        Eos::IdealGas(IdealGas::air())
            .barotropic_reference()
            .is_none()
    );
    for (name, eos, _, _) in models() {
        for rho in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let r = eos.barotropic_energy(rho).unwrap();
            assert!(
                matches!(r, Err(EosError::OutOfRange { .. })),
                "{name} rho {rho}: {r:?}"
            );
        }
    }
    // outside the Hugoniot's range (eta >= 1/s) and a Tait power that overflows
    let mg = Eos::MieGruneisen(MieGruneisen::water(false));
    assert!(mg.barotropic_energy(10_000.0).unwrap().is_err());
    let tait = Eos::Tait(Tait::water());
    assert!(tait.barotropic_energy(1e300).unwrap().is_err());
}
