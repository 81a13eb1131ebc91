//! Verification case 8: the seed's wing-tank quarter model (`wing_tank_quarter.ron`, the
//! embedded default scene) through the app's assembly and the coupled time loop.
//!
//! Checked, with the measured numbers printed as `verify:` lines:
//! - it reaches its end time with every cell and point finite (the loop's own check stops a
//!   run at the first non-finite value, and the deep pressure gauge is read every step);
//! - total mass (fluids, projectile, plates) is conserved to round-off: relative change below
//!   1e-12 (the transfers and the advection move mass, they never make or lose it); total
//!   momentum balances its sources (the walls' and symmetry planes' impulse on the fluids and
//!   on the bodies' vertices) to 1e-9 of the projectile's initial momentum;
//! - the projectile perforates the top panel: the top-panel points around the entry (within
//!   two projectile radii of the shot line) have failed and the projectile's nose has passed
//!   the panel's mid-surface (fast version), or is more than two radii below it with every
//!   top-panel point within two radii of the shot line failed (full version);
//! - the shock reaches the bottom panel: the bottom panel's points move (more than 1 mm), and
//!   the gauge at (0, 0, -5.5) in rises above ten atmospheres, not before a sound wave from
//!   the impact could have got there (the acoustic travel time through the
//!   water at 1538 m/s, less 25% for the numerical spreading of the front over a cell or two).
//!
//! Printed, not asserted: the projectile's mean speed at the end against the drag law
//! `v = v0 exp(-rho C_d A x / (2 m))` with `C_d = 1` for a flat nose. At the seed's resolution
//! the projectile shares its cells with the top panel from the start (the nose is 0.5 in above
//! the panel, a cell is 1.34 in tall), so the infinite exchange ties it to the panel and the
//! water column below it before contact: it loses most of its speed within the first 50 us.
//!
//! The results do not depend on the thread count (40 steps with 1 and 2 threads, bit for
//! bit).
//!
//! The full case runs to the scene's 2 ms under the verify runner; the fast version stops at
//! 0.2 ms, after the impact (21 us) and after the sound has reached the bottom panel (the
//! water is 6.5 in deep: 107 us more).

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

const INCH: f64 = 0.0254;
/// Atmospheric pressure (Pa), the initial pressure everywhere.
const P0: f64 = 101_325.0;
/// Sound speed of the scene's Tait water at 1 atm (m/s): sqrt(n (p0 + B) / rho0).
const C_WATER: f64 = 1538.0;
/// Projectile speed (m/s) and the nose's initial height above the top panel (m).
const V0: f64 = 609.6;
const NOSE_GAP: f64 = 0.5 * INCH;
const RADIUS: f64 = 0.452756 * INCH;
/// Top panel mid-surface, bottom panel (m).
const TOP_Z: f64 = -0.0515 * INCH;
const BOTTOM_Z: f64 = -6.5 * INCH;
/// The deep pressure gauge.
const GAUGE: [f64; 3] = [0.0, 0.0, -5.5 * INCH];

#[derive(Debug)]
struct Outcome {
    steps: usize,
    wall: f64,
    mass_change: f64,
    nose_z: f64,
    failed_near_entry: usize,
    failed_top: usize,
    top_points_near_entry: usize,
    gauge_max: f64,
    gauge_arrival: Option<f64>,
    bottom_displacement: f64,
    projectile_speed: f64,
    projectile_mass: f64,
    limited_by: Vec<(String, usize)>,
    /// The largest energy the ledger found created over the run, and the initial energy (J).
    max_energy_created: f64,
    /// The largest rise of the ledger's imbalance over any part of the run (J): energy created
    /// then, even where earlier dissipation keeps the imbalance below zero.
    max_energy_rise: f64,
    initial_energy: f64,
    /// The ledger's momentum imbalance at the end (largest component) and the initial
    /// momentum's magnitude (kg m/s).
    momentum_imbalance: f64,
    initial_momentum: f64,
}

fn run_wing_tank(file: &str, end_time: f64) -> Outcome {
    let path = root().join("fixtures/scenes").join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("end_time: 2e-3,"));
    let text = text.replace("end_time: 2e-3,", &format!("end_time: {end_time:e},"));
    let l = scene::load_str(&text, file, &root().join("fixtures/scenes"))
        .unwrap_or_else(|e| panic!("{e}"));
    let (mut sim, _) = hydroram::assembly::assemble(&l.scene).unwrap_or_else(|e| panic!("{e}"));
    let gauge = hydroram::gauges::cell_of(&sim, GAUGE);
    // The bottom panel's points: the plate points on z = -6.5 in, by their initial position.
    let tank = &sim.plates[0].body.points;
    let bottom: Vec<(usize, f64)> = (0..tank.len())
        .filter(|&i| (tank.position[i][2] - BOTTOM_Z).abs() < 1e-9)
        .map(|i| (i, tank.position[i][2]))
        .collect();
    let top: Vec<usize> = (0..tank.len())
        .filter(|&i| (tank.position[i][2] - TOP_Z).abs() < 1e-9)
        .collect();
    let near_entry: Vec<usize> = top
        .iter()
        .copied()
        .filter(|&i| tank.position[i][0].hypot(tank.position[i][1]) < 2.0 * RADIUS)
        .collect();
    assert!(!bottom.is_empty() && !near_entry.is_empty());
    let start = std::time::Instant::now();
    let (mut gauge_max, mut gauge_arrival) = (0.0f64, None);
    let mut limited: Vec<(String, usize)> = Vec::new();
    let mut max_energy_created = 0.0f64;
    let (mut lowest_imbalance, mut max_energy_rise) = (0.0f64, 0.0f64);
    while sim.time() < end_time * (1.0 - 1e-12) {
        let s = sim
            .step_towards(end_time)
            .unwrap_or_else(|e| panic!("wing tank: {e}"));
        match limited.iter_mut().find(|(k, _)| *k == s.limited_by) {
            Some(e) => e.1 += 1,
            None => limited.push((s.limited_by.clone(), 1)),
        }
        let ledger = sim.ledger();
        let imbalance = ledger.energy_imbalance();
        max_energy_created = max_energy_created.max(ledger.energy_created());
        lowest_imbalance = lowest_imbalance.min(imbalance);
        max_energy_rise = max_energy_rise.max(imbalance - lowest_imbalance);
        let p = sim.ice.as_ref().unwrap().pressure(gauge);
        assert!(p.is_finite());
        gauge_max = gauge_max.max(p);
        if gauge_arrival.is_none() && p > 10.0 * P0 {
            gauge_arrival = Some(sim.time());
        }
    }
    let l0 = sim.ledger();
    let mass_change = (l0.current.mass - l0.initial.mass).abs() / l0.initial.mass;
    let nose_z = sim.solids[0]
        .body
        .points
        .position
        .iter()
        .map(|x| x[2])
        .fold(f64::INFINITY, f64::min);
    let pts = &sim.solids[0].body.points;
    let projectile_mass: f64 = pts.mass.iter().sum();
    let projectile_speed = -pts.momentum()[2] / projectile_mass;
    let tank = &sim.plates[0].body.points;
    let bottom_displacement = bottom
        .iter()
        .map(|&(i, z0)| (tank.position[i][2] - z0).abs())
        .fold(0.0, f64::max);
    Outcome {
        steps: sim.steps(),
        wall: start.elapsed().as_secs_f64(),
        mass_change,
        nose_z,
        failed_near_entry: near_entry.iter().filter(|&&i| tank.failed[i]).count(),
        failed_top: top.iter().filter(|&&i| tank.failed[i]).count(),
        top_points_near_entry: near_entry.len(),
        gauge_max,
        gauge_arrival,
        bottom_displacement,
        projectile_speed,
        projectile_mass,
        limited_by: limited,
        max_energy_created,
        max_energy_rise,
        initial_energy: l0.initial.energy(),
        momentum_imbalance: l0
            .momentum_imbalance()
            .iter()
            .fold(0.0, |m: f64, x| m.max(x.abs())),
        initial_momentum: l0
            .initial
            .momentum
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt(),
    }
}

/// What a wing-tank run is checked for.
#[derive(Clone, Copy, PartialEq)]
enum Checks {
    /// The verification to 0.2 ms: the nose past the panel, the shock at the gauge no sooner
    /// than sound could bring it.
    Fast,
    /// The verification to the end: the panel perforated (the nose two radii below it, every
    /// point around the entry failed), the shock no sooner than sound.
    Full,
    /// A hard variant: it stays stable (the run's own checks), conserves mass, creates no
    /// energy, breaks the panel at the entry and loads the bottom panel; how far the
    /// projectile gets and when the shock arrives are printed, not asserted.
    Stable,
}

fn check(file: &str, name: &str, end_time: f64, checks: Checks) {
    let o = run_wing_tank(file, end_time);
    let t_impact = NOSE_GAP / V0;
    let t_sound = t_impact + (TOP_Z - GAUGE[2]) / C_WATER;
    // The drag law over the depth the nose reached below the panel (the quarter's mass and
    // area are both a quarter of the whole projectile's).
    let depth = (TOP_Z - o.nose_z).max(0.0);
    let area = std::f64::consts::PI * RADIUS * RADIUS / 4.0;
    let drag = V0 * (-1000.0 * 1.0 * area * depth / (2.0 * o.projectile_mass)).exp();
    println!(
        "verify: wing tank {name}: {} steps to t = {end_time:e} s in {:.1} s wall, limited by {:?}",
        o.steps, o.wall, o.limited_by
    );
    println!(
        "verify: wing tank {name}: mass relative change {:.2e} (tolerance 1e-12)",
        o.mass_change
    );
    println!(
        "verify: wing tank {name}: largest energy created {:.3e} J, largest rise of the \
         ledger's imbalance {:.3e} J, of the initial {:.3e} J (tolerance 1e-3 of it, both)",
        o.max_energy_created, o.max_energy_rise, o.initial_energy
    );
    println!(
        "verify: wing tank {name}: projectile nose at z = {:.3} in (top panel {:.4} in); \
         failed top-panel points within 2 radii of the shot line {} of {}, in the whole top panel {}",
        o.nose_z / INCH,
        TOP_Z / INCH,
        o.failed_near_entry,
        o.top_points_near_entry,
        o.failed_top
    );
    println!(
        "verify: wing tank {name}: projectile mean speed {:.1} m/s (drag law with C_d = 1 at \
         that depth: {drag:.1} m/s; initial {V0} m/s; not asserted)",
        o.projectile_speed
    );
    println!(
        "verify: wing tank {name}: gauge (0, 0, -5.5) in: max {:.3e} Pa, above 10 atm at {} \
         (sound from the impact: {:.3e} s); bottom panel max displacement {:.3} mm",
        o.gauge_max,
        o.gauge_arrival
            .map_or("never".to_string(), |t| format!("{t:.3e} s")),
        t_sound,
        o.bottom_displacement * 1e3
    );
    println!(
        "verify: wing tank {name}: momentum imbalance {:.2e} kg m/s of the initial {:.3e} \
         (tolerance 1e-9 of it)",
        o.momentum_imbalance, o.initial_momentum
    );
    assert!(o.mass_change < 1e-12, "{o:?}");
    assert!(
        o.momentum_imbalance < 1e-9 * o.initial_momentum,
        "momentum not balanced: {o:?}"
    );
    assert!(
        o.max_energy_created < 1e-3 * o.initial_energy,
        "energy created: {o:?}"
    );
    assert!(
        o.max_energy_rise < 1e-3 * o.initial_energy,
        "energy created over a part of the run: {o:?}"
    );
    assert!(
        o.failed_near_entry > 0,
        "no failed points at the entry: {o:?}"
    );
    assert!(
        o.bottom_displacement > 1e-3,
        "the bottom panel did not move: {o:?}"
    );
    let arrival = o
        .gauge_arrival
        .unwrap_or_else(|| panic!("no shock at the gauge: {o:?}"));
    if checks == Checks::Stable {
        return;
    }
    assert!(
        arrival > t_impact + 0.75 * (t_sound - t_impact),
        "the pressure rose before sound could arrive: {o:?}"
    );
    if checks == Checks::Full {
        assert!(o.nose_z < TOP_Z - 2.0 * RADIUS, "no perforation: {o:?}");
        assert_eq!(o.failed_near_entry, o.top_points_near_entry, "{o:?}");
    } else {
        assert!(o.nose_z < TOP_Z, "the nose has not passed the panel: {o:?}");
    }
}

/// The fast version: to 0.2 ms (the panel failing at the entry, the bottom panel moving).
#[test]
fn wing_tank_perforates_the_top_panel_and_the_shock_reaches_the_bottom() {
    check("wing_tank_quarter.ron", "to 0.2 ms", 2e-4, Checks::Fast);
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_wing_tank() {
    check(
        "wing_tank_quarter.ron",
        "to its end time 2 ms",
        2e-3,
        Checks::Full,
    );
}

/// The 2x finer preset to 2 ms (3090 steps, 8 to 20 minutes on two cores): the projectile
/// crosses the water fast enough to hit the domain's bottom wall below the bottom panel at
/// about 400 m/s, is crushed there, and the water jets out of the ruptured bottom panel into
/// the nearly emptied air there, the hard part of this case. With the preset's 20% PIC share
/// the ledger's imbalance rises by at most 7.1 J (with 5% the crushed projectile's lone rim
/// points rang on the floor and it rose by 2.6e3 J between 0.64 and 0.69 ms).
#[test]
#[ignore = "hard case, full size: cargo xtask stability"]
fn stability_wing_tank_fine() {
    check(
        "wing_tank_quarter_fine.ron",
        "2x finer, to its end time 2 ms",
        2e-3,
        Checks::Full,
    );
}

/// The seed model with the plates' rotary inertia unscaled (about 8x more steps, the plate
/// layers' plane-stress return with softening through the perforation at their true
/// rotational limit), to 2 ms.
#[test]
#[ignore = "hard case, full size: cargo xtask stability"]
fn stability_wing_tank_unscaled() {
    check(
        "wing_tank_quarter_unscaled.ron",
        "unscaled rotary inertia, to its end time 2 ms",
        2e-3,
        Checks::Stable,
    );
}

/// The seed model with pure water that cavitates at its vapour pressure instead of the 1% air
/// mixture (the variant the seed could not run), to 2 ms. Measured: 8672 steps, mass change
/// 3.0e-14, no energy created; the projectile stops in the panel (nose 0.79 in below it,
/// 7.4 m/s at the end); the deep gauge passes 10 atm at 28 us, before sound from the impact
/// could be there (111 us). That is the grid, not the water: at the seed's cells the
/// projectile's spread pushes the top water cell from the start (a cell below its nose), and
/// pure water answers with a water hammer of about 1e8 Pa (7e7 Pa in the second cell at
/// 12 us) whose first-order front reaches two to three cells ahead at 1e-2 to 1e-3 of it
/// (1.1e7, 7.8e5 and 1.4e5 Pa in the next three cells), so 10 atm comes early. With the 1%
/// air of the seed's mixture the same front carries about 1e7 Pa.
#[test]
#[ignore = "hard case, full size: cargo xtask stability"]
fn stability_wing_tank_cavitation() {
    check(
        "wing_tank_cavitation.ron",
        "cavitation model, to its end time 2 ms",
        2e-3,
        Checks::Stable,
    );
}

/// The wing tank's first 40 steps with 1 and with 2 threads: the same state, bit for bit
/// (fixed-order reductions and colour batches in the solvers).
#[test]
fn wing_tank_results_do_not_depend_on_the_thread_count() {
    let path = root().join("fixtures/scenes/wing_tank_quarter.ron");
    let l = scene::load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let state = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (mut sim, _) = hydroram::assembly::assemble(&l.scene).unwrap();
            for _ in 0..40 {
                sim.step_towards(l.scene.end_time).unwrap();
            }
            let mut v: Vec<f64> = sim.ice.as_ref().unwrap().state.pressure.clone();
            v.extend(sim.ice.as_ref().unwrap().state.momentum.iter());
            let p = &sim.plates[0].body.points;
            v.extend(p.position.iter().flatten());
            v.extend(p.velocity.iter().flatten());
            v.extend(p.rotation_rate.iter().flatten());
            v.extend(p.stress.iter().flatten());
            v.extend(sim.solids[0].body.points.position.iter().flatten());
            v.push(sim.time());
            v
        })
    };
    let (one, two) = (state(1), state(2));
    assert_eq!(one.len(), two.len());
    let differing = one
        .iter()
        .zip(&two)
        .filter(|(a, b)| a.to_bits() != b.to_bits())
        .count();
    println!(
        "verify: wing tank 40 steps, 1 vs 2 threads: {differing} of {} values differ",
        one.len()
    );
    assert_eq!(differing, 0);
}
