//! The energy ledger of barotropic runs (no energy equation): the fluids' internal energy is
//! the compression energy their equations of state store, `sum m_k e_k(m_k / V_k)` with
//! `e(rho) = int_{rho_ref}^{rho} p/r^2 dr`, so kinetic plus stored energy is conserved while
//! the flow is smooth, and what the scheme dissipates is reported as such (never created).
//!
//! - the totals of a state at rest against an independent quadrature of each EOS's pressure;
//! - a small-amplitude acoustic pulse in Tait water between two walls (1D): kinetic energy
//!   and compression energy trade places (each about half of the pulse's energy), their sum
//!   stays constant to a small, measured dissipation that falls with the resolution;
//! - a column of compressed air (isentropic) pushing a column of water (Tait) between walls:
//!   the air's stored energy becomes the water's kinetic energy, balanced to a measured
//!   dissipation at the mixed interface;
//! - a steel piston (MPM) running into a column of isentropic air closed by a wall: the
//!   piston's kinetic energy becomes the air's compression energy and comes back as the air
//!   pushes it out again; the remainder is what the coupled step dissipates.
mod common;
use common::{P_ATM, air, coupled_with, solid_box, solid_eos, solid_material};
use constitutive::{Eos, IdealGas, MieGruneisen, SolidModel, Tait};
use coupling::SimulationBuilder;
use coupling::conservation::barotropic_fluid_energy;
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit, MomentumExchange};
use mpm::DomainFaces;

/// `int_a^b p(r)/r^2 dr` by composite Simpson with 2000 intervals (independent of the
/// closed forms; relative error far below 1e-12 on these smooth integrands).
fn quadrature(eos: &Eos, a: f64, b: f64) -> f64 {
    let n = 2000;
    let h = (b - a) / n as f64;
    let f = |r: f64| eos.pressure(r, 0.0).unwrap() / (r * r);
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + i as f64 * h);
    }
    s * h / 3.0
}

fn barotropic() -> IceConfig {
    IceConfig {
        thermal: false,
        ..IceConfig::default()
    }
}

fn still(fraction: f64) -> MaterialInit {
    MaterialInit {
        volume_fraction: fraction,
        density: 0.0,
        velocity: [0.0; 3],
    }
}

#[test]
fn the_totals_hold_the_compression_energy_of_each_barotropic_fluid() {
    // 8 cells of water (Tait) and isentropic air, fractions and pressures varying by cell;
    // a second run with a trace of Mie-Gruneisen water squeezed out of its range
    let grid = Grid::new([0.0; 3], [0.8, 0.1, 0.1], [8, 1, 1]).unwrap();
    let water = Eos::Tait(Tait::water());
    let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, P_ATM));
    let mg = Eos::MieGruneisen(MieGruneisen::water(false));
    let mut ice = IceSolver::new(
        &grid,
        Boundaries::uniform(BoundaryKind::Wall),
        vec![
            FluidMaterial::new("water", water),
            FluidMaterial::new("air", air),
            FluidMaterial::new("mg water", mg),
        ],
        barotropic(),
    )
    .unwrap();
    let pressure = |x: [f64; 3]| P_ATM + 4.0e7 * x[0] - 1.0e7 * x[0] * x[0];
    let air_fraction = |x: [f64; 3]| if x[0] < 0.4 { 0.25 } else { 0.0 };
    ice.initialize(|x| CellInit {
        pressure: pressure(x),
        materials: vec![
            still(1.0 - air_fraction(x)),
            still(air_fraction(x)),
            still(0.0),
        ],
    })
    .unwrap();
    let v_cell = 0.1 * 0.1 * 0.1;
    let mut want = 0.0;
    for c in 0..8 {
        let x = [0.05 + 0.1 * c as f64, 0.05, 0.05];
        let p = pressure(x);
        for (eos, theta) in [(water, 1.0 - air_fraction(x)), (air, air_fraction(x))] {
            let (rho_ref, _) = eos.barotropic_reference().unwrap();
            let rho = eos.density(p, 0.0).unwrap();
            want += theta * v_cell * rho * quadrature(&eos, rho_ref, rho);
        }
    }
    let got = barotropic_fluid_energy(&ice);
    println!(
        "stored energy: {:.12e} J, quadrature {want:.12e} J",
        got.energy
    );
    assert!(
        (got.energy - want).abs() <= 1e-10 * want.abs(),
        "{got:?} vs {want}"
    );
    assert_eq!(got.out_of_range, 0);
    let sim = SimulationBuilder::new(grid, Boundaries::uniform(BoundaryKind::Wall))
        .ice(ice.clone())
        .build()
        .unwrap();
    assert!((sim.totals().internal_energy - want).abs() <= 1e-10 * want.abs());

    // a trace of the Mie-Gruneisen water (1e-3 of the cell's mass) at half its reference
    // density (eta = -1 < -1/s): left out and counted, not NaN; the rest is unchanged
    let (nm, c) = (3, 6);
    ice.state.mass[c * nm + 2] = 1e-3 * ice.state.mass[c * nm];
    ice.state.volume[c * nm + 2] = ice.state.mass[c * nm + 2] / 500.0;
    let got = barotropic_fluid_energy(&ice);
    assert_eq!(got.out_of_range, 1, "{got:?}");
    assert!((got.energy - want).abs() <= 1e-10 * want.abs(), "{got:?}");
    // a round-off trace (1e-13 of the cell's mass) at any density is left out, uncounted
    ice.state.mass[c * nm + 2] = 1e-13 * ice.state.mass[c * nm];
    ice.state.volume[c * nm + 2] = 1e-30;
    let got = barotropic_fluid_energy(&ice);
    assert_eq!(got.out_of_range, 0, "{got:?}");
    assert!((got.energy - want).abs() <= 1e-10 * want.abs(), "{got:?}");
}

struct Pulse {
    steps: usize,
    /// The energy the pulse can give up: initial energy minus that of the same water at rest
    /// and uniform.
    available: f64,
    /// Largest kinetic energy over the run, relative to `available`.
    max_kinetic: f64,
    /// Kinetic energy at the end, relative to `available`.
    final_kinetic: f64,
    /// The ledger's `E(t_end) - E0` relative to `available` (<= 0: dissipated).
    remainder: f64,
    /// Largest growth of the total energy in one step, relative to `available`.
    max_created: f64,
    /// The same loss from the pressure field alone, by the linear acoustic energy
    /// `sum V (p - p_mean)^2 / (2 rho0 c0^2)` at the start and the end (plus the kinetic
    /// energy), relative to its initial value (`p_mean` that of the water at rest, uniform).
    acoustic_loss: f64,
    /// Peak overpressure at the end relative to the initial one.
    peak: f64,
}

/// A Gaussian pressure pulse (amplitude `amp`, 1/e half-width 0.05 m) at rest in the middle of
/// a 1 m column of Tait water between two walls, on `n` cells, run for one round trip of its
/// two halves (`2 L/c`, when they meet again in the middle).
fn acoustic_pulse(n: usize, amp: f64) -> Pulse {
    let len = 1.0;
    let grid = Grid::new([0.0; 3], [len, 0.01, 0.01], [n, 1, 1]).unwrap();
    let b = Boundaries::uniform(BoundaryKind::Wall);
    let water = Eos::Tait(Tait::water());
    let mut ice = IceSolver::new(
        &grid,
        b,
        vec![FluidMaterial::new("water", water)],
        barotropic(),
    )
    .unwrap();
    let sigma = 0.05;
    ice.initialize(|x| CellInit {
        pressure: P_ATM + amp * (-((x[0] - 0.5 * len) / sigma).powi(2)).exp(),
        materials: vec![still(1.0)],
    })
    .unwrap();
    let mut sim = SimulationBuilder::new(grid, b).ice(ice).build().unwrap();
    let (rho_ref, _) = water.barotropic_reference().unwrap();
    let c0 = water.sound_speed(rho_ref, 0.0).unwrap();
    let volume = len * 0.01 * 0.01;
    let t0 = sim.totals();
    // the pressure of the same water at rest and uniform (its mean density is conserved)
    let p_mean = water.pressure(t0.mass / volume, 0.0).unwrap();
    let acoustic = |sim: &coupling::Simulation| {
        let ice = sim.ice.as_ref().unwrap();
        let lay = ice.layout();
        (0..lay.num_cells())
            .map(|c| {
                let dp = water
                    .pressure(ice.state.mass[c] / lay.volume(c), 0.0)
                    .unwrap()
                    - p_mean;
                lay.volume(c) * dp * dp / (2.0 * rho_ref * c0 * c0)
            })
            .sum::<f64>()
    };
    let ac0 = acoustic(&sim);
    let uniform = t0.mass * quadrature(&water, rho_ref, t0.mass / volume);
    let available = t0.energy() - uniform;
    let t_end = 2.0 * len / c0;
    let (mut max_kinetic, mut max_created, mut before) = (0.0f64, f64::MIN, t0.energy());
    while sim.time() < t_end * (1.0 - 1e-12) {
        sim.step_towards(t_end).unwrap();
        let t = sim.totals();
        max_kinetic = max_kinetic.max(t.kinetic_energy / available);
        max_created = max_created.max((t.energy() - before) / available);
        before = t.energy();
    }
    let t = sim.totals();
    let ice = sim.ice.as_ref().unwrap();
    let peak = (0..n).map(|c| ice.pressure(c)).fold(f64::MIN, f64::max) - P_ATM;
    Pulse {
        steps: sim.steps(),
        available,
        max_kinetic,
        final_kinetic: t.kinetic_energy / available,
        remainder: sim.ledger().energy_imbalance() / available,
        max_created,
        acoustic_loss: (acoustic(&sim) + t.kinetic_energy - ac0) / ac0,
        peak: peak / amp,
    }
}

#[test]
fn an_acoustic_pulse_keeps_kinetic_plus_compression_energy_less_what_the_scheme_dissipates() {
    // 1 MPa in water (strain 4e-4): the shock-formation distance c sigma / (beta u'), with
    // beta = (n + 1)/2 and u' = p'/(rho c), is about 29 m, so the pulse stays smooth over its
    // 2 m of travel. Measured (one round trip, CFL 0.4, explicit pressure, second-order
    // advection): the scheme dissipates 72%, 59%, 43% of the pulse's energy on 100, 200,
    // 400 cells (5, 10, 20 cells per half-width), the peak falling to 0.36, 0.49, 0.62 of
    // its initial value. It is the time step that sets it, not the cells: 100 cells at CFL
    // 0.2 and 0.1 lose 58.5% and 43.3%, as 200 and 400 cells do at 0.4 (and first-order
    // advection changes nothing): the explicit pressure step's acoustic damping, tending to
    // first order in dt (the logarithm of the energy kept falls by 1.46 and 1.55 per halving
    // of dt). Asserted:
    // - kinetic and compression energy trade places (kinetic energy peaks at about half of
    //   the available energy, and is back to under 1e-3 of it when the halves meet again):
    //   without the stored energy the ledger would miss half of the pulse's energy;
    // - the total never grows in any step (by under 1e-9 of the available energy);
    // - the ledger's dissipation equals the loss of the linear acoustic energy measured from
    //   the pressure field alone within 2e-3 of the available energy (measured: 2e-4, 3e-4,
    //   4e-4; the nonlinear terms are of the order of the strain times n, 3e-3);
    // - the dissipation falls with the resolution.
    let mut last = None;
    for n in [100, 200, 400] {
        let p = acoustic_pulse(n, 1.0e6);
        println!(
            "verify: coupling barotropic ledger, Tait acoustic pulse N = {n}: {} steps, \
             available {:.4e} J, largest kinetic {:.3} of it (at the end {:.1e}), dissipated \
             {:.3e} of it (acoustic energy from the pressure field: {:.3e}), peak {:.3} of the \
             initial, largest growth in a step {:.1e}",
            p.steps,
            p.available,
            p.max_kinetic,
            p.final_kinetic,
            -p.remainder,
            -p.acoustic_loss,
            p.peak,
            p.max_created
        );
        assert!(
            p.max_kinetic > 0.4 && p.max_kinetic < 0.6,
            "{}",
            p.max_kinetic
        );
        assert!(p.final_kinetic < 1e-3, "{}", p.final_kinetic);
        assert!(p.max_created < 1e-9, "energy created: {}", p.max_created);
        assert!(
            (p.remainder - p.acoustic_loss).abs() < 2e-3,
            "ledger {} vs acoustic {}",
            p.remainder,
            p.acoustic_loss
        );
        if let Some(prev) = last {
            assert!(p.remainder > prev, "{} after {prev}", p.remainder);
        }
        last = Some(p.remainder);
    }
}

struct Slug {
    steps: usize,
    /// Kinetic energy at its largest (J) and when.
    max_kinetic: f64,
    t_max_kinetic: f64,
    /// Change of the air's and the water's stored energy from the start to the time of the
    /// largest kinetic energy (J).
    air_stored_change: f64,
    water_stored_change: f64,
    /// The ledger's remainder at that time and at the end (J).
    remainder_at_max: f64,
    remainder: f64,
    /// Largest growth of the total in one step (J).
    max_created: f64,
}

/// A slug of Tait water (x in [0.03, 0.05] m) between air at `p_left` (left, x < 0.03) and air
/// at 1 atm (right), both on the isentrope through (1.2 kg/m^3, 1 atm), walls at both ends of
/// the 0.1 m tube, on `n` cells, run to `t_end`.
fn water_slug(n: usize, p_left: f64, t_end: f64) -> Slug {
    let grid = Grid::new([0.0; 3], [0.1, 0.01, 0.01], [n, 1, 1]).unwrap();
    let b = Boundaries::uniform(BoundaryKind::Wall);
    let water = Eos::Tait(Tait::water());
    let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, P_ATM));
    let mut ice = IceSolver::new(
        &grid,
        b,
        vec![
            FluidMaterial::new("water", water),
            FluidMaterial::new("air", air),
        ],
        barotropic(),
    )
    .unwrap();
    ice.initialize(|x| {
        let in_water = x[0] > 0.03 && x[0] < 0.05;
        CellInit {
            pressure: if x[0] < 0.03 { p_left } else { P_ATM },
            materials: vec![
                still(if in_water { 1.0 } else { 0.0 }),
                still(if in_water { 0.0 } else { 1.0 }),
            ],
        }
    })
    .unwrap();
    let mut sim = SimulationBuilder::new(grid, b).ice(ice).build().unwrap();
    let stored = |sim: &coupling::Simulation, k: usize| {
        let ice = sim.ice.as_ref().unwrap();
        let mut only = ice.clone();
        for c in 0..ice.layout().num_cells() {
            only.state.mass[2 * c + 1 - k] = 0.0;
        }
        barotropic_fluid_energy(&only).energy
    };
    let (air0, water0) = (stored(&sim, 1), stored(&sim, 0));
    let mut out = Slug {
        steps: 0,
        max_kinetic: 0.0,
        t_max_kinetic: 0.0,
        air_stored_change: 0.0,
        water_stored_change: 0.0,
        remainder_at_max: 0.0,
        remainder: 0.0,
        max_created: f64::MIN,
    };
    let mut before = sim.totals().energy();
    while sim.time() < t_end * (1.0 - 1e-12) {
        sim.step_towards(t_end).unwrap();
        let t = sim.totals();
        out.max_created = out.max_created.max(t.energy() - before);
        before = t.energy();
        if t.kinetic_energy > out.max_kinetic {
            out.max_kinetic = t.kinetic_energy;
            out.t_max_kinetic = sim.time();
            out.air_stored_change = stored(&sim, 1) - air0;
            out.water_stored_change = stored(&sim, 0) - water0;
            out.remainder_at_max = sim.ledger().energy_imbalance();
        }
    }
    out.steps = sim.steps();
    out.remainder = sim.ledger().energy_imbalance();
    out
}

fn check_slug(n: usize, t_end: f64) {
    let s = water_slug(n, 5.0 * P_ATM, t_end);
    println!(
        "verify: coupling barotropic ledger, water slug between air at 5 and 1 atm N = {n}: \
         {} steps, largest kinetic {:.5e} J at {:.3e} s, air stored energy change {:.5e} J, \
         water {:.3e} J, remainder {:.3e} J ({:.2e} of the kinetic energy), at {:.1e} s \
         {:.3e} J, largest growth in a step {:.1e} J",
        s.steps,
        s.max_kinetic,
        s.t_max_kinetic,
        s.air_stored_change,
        s.water_stored_change,
        s.remainder_at_max,
        s.remainder_at_max / s.max_kinetic,
        t_end,
        s.remainder,
        s.max_created
    );
    // the slug takes up the air's energy: about 0.42 J, the largest kinetic energy a
    // quarter period in (1.69 ms)
    assert!(s.max_kinetic > 0.4, "{}", s.max_kinetic);
    assert!(s.t_max_kinetic > 1.5e-3 && s.t_max_kinetic < 1.8e-3);
    assert!(-s.air_stored_change > 0.99 * s.max_kinetic);
    // without the air's stored energy the ledger would show the slug's kinetic energy as
    // created; with it, what is left is dissipation
    assert!(
        s.remainder_at_max <= 0.0 && s.remainder <= 0.0,
        "{}",
        s.remainder
    );
    assert!(
        -s.remainder_at_max < 2e-3 * s.max_kinetic,
        "{}",
        s.remainder_at_max
    );
    assert!(s.max_created < 1e-7 * s.max_kinetic, "{}", s.max_created);
}

#[test]
fn a_water_slug_takes_up_the_compression_energy_of_the_air_that_pushes_it() {
    // Measured, N = 100 (1 mm cells), to 1.8 ms: the air's stored energy falls by 0.41995 J,
    // the slug's kinetic energy peaks at 0.41971 J at 1.686 ms, the water stores 1.8e-5 J,
    // the ledger's remainder is -2.3e-4 J (5.4e-4 of the kinetic energy: the mixed cells at
    // the two interfaces and the weak shocks of the start); single steps add at most 4e-9 J.
    // N = 200 (verify_): remainder 2.7e-4 of the kinetic energy (first order).
    check_slug(100, 1.8e-3);
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_water_slug_energy_ledger() {
    check_slug(200, 3e-3);
}

struct Piston {
    steps: usize,
    /// The piston's kinetic energy at the start (J) and its smallest over the run.
    ke0: f64,
    min_ke: f64,
    /// The air's stored energy at its largest, less at the start (J).
    max_stored_gain: f64,
    /// The piston's speed at the end (m/s, negative: pushed back).
    final_speed: f64,
    /// The ledger's remainder at the end (J).
    remainder: f64,
    /// Largest growth of the total in one step (J).
    max_created: f64,
}

/// A 4 cm piston of steel's density (7850 kg/m^3; Young's modulus 2 GPa, a hundredth of
/// steel's, so that its wave speed does not make the step tiny: still 14000 times the air's
/// bulk modulus) at 10 m/s (from x = 0.2 m) into 0.5 m of air at 1 atm closed by a wall, air
/// at 1 atm behind it too (the isentrope through 1.2 kg/m^3, 1 atm), walls at both ends,
/// infinite exchange, cells of `h`; run to `t_end`.
fn piston_into_air(h: f64, t_end: f64) -> Piston {
    let (behind, thick, h0) = (0.2, 0.04, 0.5);
    let n = ((behind + thick + h0) / h).round() as usize;
    let grid = Grid::from_spacing([0.0; 3], [h, h, h], [n, 1, 1]).unwrap();
    let steel = SolidModel::elastic(2e9, 0.29).unwrap();
    let rho = 7850.0;
    let faces = DomainFaces::free().with_inactive_axes_symmetric(&grid);
    let body = solid_box(
        &grid,
        [behind, 0.0, 0.0],
        [behind + thick, h, h],
        rho,
        steel,
        [10.0, 0.0, 0.0],
        P_ATM,
        faces,
    );
    let solid = solid_material("piston", body, solid_eos(&steel, rho));
    let gas = air();
    let config = IceConfig {
        thermal: false,
        exchange: MomentumExchange::Infinite,
        ..IceConfig::default()
    };
    let b = Boundaries::uniform(BoundaryKind::Wall);
    let mut sim = coupled_with(
        &grid,
        b,
        gas,
        config,
        solid,
        |_| P_ATM,
        [0.0; 3],
        coupling::SolidToCells::ShapeFunctions,
    );
    let ke0 = sim.solids[0].body.points.kinetic_energy();
    let stored0 = barotropic_fluid_energy(sim.ice.as_ref().unwrap()).energy;
    let (mut min_ke, mut max_stored_gain) = (ke0, 0.0f64);
    let (mut before, mut max_created) = (sim.totals().energy(), f64::MIN);
    while sim.time() < t_end * (1.0 - 1e-12) {
        sim.step_towards(t_end).unwrap();
        let e = sim.totals().energy();
        max_created = max_created.max(e - before);
        before = e;
        min_ke = min_ke.min(sim.solids[0].body.points.kinetic_energy());
        let stored = barotropic_fluid_energy(sim.ice.as_ref().unwrap()).energy;
        max_stored_gain = max_stored_gain.max(stored - stored0);
    }
    let pts = &sim.solids[0].body.points;
    Piston {
        steps: sim.steps(),
        ke0,
        min_ke,
        max_stored_gain,
        final_speed: pts.momentum()[0] / pts.total_mass(),
        remainder: sim.ledger().energy_imbalance(),
        max_created,
    }
}

fn check_piston(h: f64) -> Piston {
    let p = piston_into_air(h, 0.06);
    println!(
        "verify: coupling barotropic ledger, piston into air h = {h} m: {} steps, piston \
         kinetic energy {:.4e} J (smallest {:.1e}), air stored energy gain at most {:.4e} J, \
         speed at 60 ms {:.3} m/s, remainder {:.3e} J ({:.2e} of the piston's kinetic \
         energy), largest growth in a step {:.1e} J",
        p.steps,
        p.ke0,
        p.min_ke,
        p.max_stored_gain,
        p.final_speed,
        p.remainder,
        p.remainder / p.ke0,
        p.max_created
    );
    // the piston stops (its energy is in the air), and the air throws it back
    assert!(p.min_ke < 1e-3 * p.ke0, "{}", p.min_ke);
    assert!(p.max_stored_gain > 0.95 * p.ke0, "{}", p.max_stored_gain);
    assert!(p.final_speed < -9.0, "{}", p.final_speed);
    assert!(p.remainder <= 0.0, "energy created: {}", p.remainder);
    // single steps are not all dissipative in the coupled step: measured up to 1.7e-5 (1 cm)
    // and 5e-6 (5 mm) of the piston's energy gained in one step, against a total loss a
    // thousand times larger
    assert!(p.max_created < 1e-4 * p.ke0, "{}", p.max_created);
    p
}

#[test]
fn a_piston_bouncing_off_an_air_column_gives_back_its_energy_less_the_dissipated() {
    // Measured: the piston comes back at 9.878 m/s (1 cm cells) and 9.931 m/s (5 mm,
    // verify_); the ledger's remainder is -1.74e-2 and -6.9e-3 of its kinetic energy (the
    // air stores at most 0.990 and 0.9955 of it): about first order in the cell size.
    let p = check_piston(0.01);
    assert!(-p.remainder < 3e-2 * p.ke0, "{}", p.remainder);
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_piston_into_air_energy_ledger() {
    let p = check_piston(0.005);
    assert!(-p.remainder < 1e-2 * p.ke0, "{}", p.remainder);
}
