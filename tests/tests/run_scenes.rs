//! End-to-end: `hydroram run` through the app's library API on the fixture scenes, checking
//! the written files against exact solutions.
//!
//! - Sod's shock tube (`sod_1d.ron` as written, 100 cells, t = 0.2): the final density profile
//!   read back from the last `fields_NNNN.vti` against the exact Riemann solution of the ice
//!   crate, in the L1 norm; `fields.pvd`, `checkpoint.ckpt` present and readable.
//! - The water-air shock tube (`water_air_shock_tube.ron` on 400 instead of 1000 cells): the
//!   interface probe in `probes.csv` against the exact star pressure.
//! - Scenes this build cannot simulate are refused with every missing part named and located
//!   (`file:line:column: error: effects[2]: ...`).

use ice::exact_riemann::{RiemannSide, solve};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn load(name: &str) -> scene::LoadedScene {
    let path = root().join("fixtures/scenes").join(name);
    scene::load_file(&path).unwrap_or_else(|e| panic!("{name}: {e:?}"))
}

/// A fresh output directory under the system's temporary directory.
fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hydroram-e2e-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(l: &scene::LoadedScene, dir: &Path) -> (i32, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = hydroram::run_loaded(
        l,
        &hydroram::run_options(dir, 0, false, None),
        &mut out,
        &mut err,
    );
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

/// The values of the cell array `name` in a `.vti` file written by the run.
fn vti_array(path: &Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let tag = format!("Name=\"{name}\"");
    let at = text
        .find(&tag)
        .unwrap_or_else(|| panic!("{}: no array {name}", path.display()));
    let body_start = at + text[at..].find('>').unwrap() + 1;
    let body_end = body_start + text[body_start..].find("</DataArray>").unwrap();
    text[body_start..body_end]
        .split_whitespace()
        .map(|v| v.parse::<f64>().unwrap())
        .collect()
}

/// The `(timestep, file)` entries of a `.pvd` collection.
fn pvd_entries(path: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter(|l| l.contains("<DataSet"))
        .map(|l| {
            let attr = |a: &str| {
                let s = l.find(&format!("{a}=\"")).unwrap() + a.len() + 2;
                let e = s + l[s..].find('"').unwrap();
                l[s..e].to_string()
            };
            (attr("timestep").parse().unwrap(), attr("file"))
        })
        .collect()
}

/// L1 distance of a density profile on [0, 1] from Sod's exact solution at t = 0.2.
fn sod_l1(rho: &[f64]) -> f64 {
    let exact = solve(
        RiemannSide::ideal(1.0, 0.0, 1.0, 1.4),
        RiemannSide::ideal(0.125, 0.0, 0.1, 1.4),
    )
    .unwrap();
    let dx = 1.0 / rho.len() as f64;
    rho.iter()
        .enumerate()
        .map(|(i, r)| (r - exact.sample((i as f64 + 0.5) * dx, 0.2, 0.5).rho).abs() * dx)
        .sum()
}

#[test]
fn sod_run_matches_the_exact_riemann_solution() {
    let mut l = load("sod_1d.ron");
    l.scene.output.checkpoints = scene::Interval::Count(2);
    let dir = out_dir("sod");
    let (code, out, err) = run(&l, &dir);
    assert_eq!(code, hydroram::EXIT_OK, "stdout:\n{out}\nstderr:\n{err}");
    assert!(out.contains("run summary:"), "{out}");
    assert!(out.contains("step: FluidOnly"), "{out}");

    let entries = pvd_entries(&dir.join("fields.pvd"));
    assert_eq!(entries.len(), 21, "t = 0 and 20 output times");
    let (t_last, file) = entries.last().unwrap().clone();
    assert!((t_last - 0.2).abs() < 1e-12, "last field time {t_last}");
    let rho = vti_array(&dir.join(&file), "density");
    let n = l.scene.grid.cells[0];
    assert_eq!(rho.len(), n);
    assert_eq!(vti_array(&dir.join(&file), "velocity").len(), 3 * n);

    let l1 = sod_l1(&rho);
    println!("verify: app sod_1d.ron L1(rho) N={n} t=0.2 = {l1:.3e}");
    // Measured 1.18e-2 when this test was written; the bound leaves 25% for harmless changes
    // and fails on a first-order or broken run.
    assert!(l1 < 1.5e-2, "L1(rho) = {l1:e}");

    // The same scene on 200 cells converges at the order the ice crate's own Sod test asks.
    let mut fine = l.clone();
    fine.scene.grid.cells[0] = 2 * n;
    fine.scene.output.checkpoints = scene::Interval::Never;
    let fdir = out_dir("sod_fine");
    let (code, out, err) = run(&fine, &fdir);
    assert_eq!(code, hydroram::EXIT_OK, "stdout:\n{out}\nstderr:\n{err}");
    let (_, ffile) = pvd_entries(&fdir.join("fields.pvd"))
        .last()
        .unwrap()
        .clone();
    let l1_fine = sod_l1(&vti_array(&fdir.join(&ffile), "density"));
    let order = (l1 / l1_fine).log2();
    println!(
        "verify: app sod_1d.ron L1(rho) N={} = {l1_fine:.3e}, order {order:.2}",
        2 * n
    );
    assert!(order > 0.6, "order {order}");
    let _ = std::fs::remove_dir_all(&fdir);

    let ck = output::checkpoint::Checkpoint::read(&dir.join("checkpoint.ckpt")).unwrap();
    let t = ck.f64("time").unwrap()[0];
    assert!((t - 0.2).abs() < 1e-12, "checkpoint time {t}");
    assert_eq!(ck.f64("ice.mass").unwrap().len(), n);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn water_air_interface_probe_reads_the_exact_star_pressure() {
    let mut l = load("water_air_shock_tube.ron");
    l.scene.grid.cells = [400, 1, 1];
    let dir = out_dir("water_air");
    let (code, out, err) = run(&l, &dir);
    assert_eq!(code, hydroram::EXIT_OK, "stdout:\n{out}\nstderr:\n{err}");
    let csv = std::fs::read_to_string(dir.join("probes.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "time,p_interface");
    let rows: Vec<(f64, f64)> = lines
        .map(|r| {
            let mut f = r.split(',').map(|v| v.parse::<f64>().unwrap());
            (f.next().unwrap(), f.next().unwrap())
        })
        .collect();
    // At t = 0 the probe sits on the interface: the cell it falls in holds either side.
    assert_eq!(rows[0].0, 0.0);
    assert!(rows[0].1 == 1e9 || rows[0].1 == 1e5, "{:?}", rows[0]);
    let (t, p) = *rows.last().unwrap();
    assert!((t - 240e-6).abs() < 1e-15);
    let exact = solve(
        RiemannSide::stiffened(1000.0, 0.0, 1e9, 4.4, 6e8),
        RiemannSide::ideal(50.0, 0.0, 1e5, 1.4),
    )
    .unwrap();
    // x = 0.7 lies between the water rarefaction's tail and the contact at t = 240 us.
    let p_star = exact.sample(0.7, 240e-6, 0.7).p;
    let rel = (p - p_star).abs() / p_star;
    println!(
        "verify: app water_air N=400 p(0.7, 240us) = {p:.5e}, exact {p_star:.5e}, rel {rel:.2e}"
    );
    assert!(rel < 0.03, "p = {p:e}, exact {p_star:e}");
    assert_eq!(pvd_entries(&dir.join("fields.pvd")).len(), 25);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A `.vtp` array by name (positions are the array named "position").
fn vtp_array(path: &Path, name: &str) -> Vec<f64> {
    vti_array(path, name)
}

#[test]
fn two_discs_collide_and_rebound() {
    let l = load("two_discs.ron");
    let dir = out_dir("two_discs");
    let (code, out, err) = run(&l, &dir);
    assert_eq!(code, hydroram::EXIT_OK, "stdout:\n{out}\nstderr:\n{err}");
    assert!(out.contains("step: LagrangianOnly"), "{out}");
    let entries = pvd_entries(&dir.join("fields.pvd"));
    assert!((entries.last().unwrap().0 - 4.0).abs() < 1e-12);
    // Mass-weighted mean velocity of each disc (the lower-left one has x + y < 1) at an output.
    let velocities = |k: usize| {
        let points = dir.join(entries[k].1.replace(".vti", "_points.vtp"));
        let x = vtp_array(&points, "position");
        let u = vtp_array(&points, "velocity");
        let m = vtp_array(&points, "mass");
        let mut sums = [[0.0f64; 3]; 2];
        for p in 0..m.len() {
            let d = usize::from(x[3 * p] + x[3 * p + 1] > 1.0);
            sums[d][0] += m[p] * u[3 * p];
            sums[d][1] += m[p] * u[3 * p + 1];
            sums[d][2] += m[p];
        }
        let p = (sums[0][0] + sums[1][0]).abs() + (sums[0][1] + sums[1][1]).abs();
        (
            [
                [sums[0][0] / sums[0][2], sums[0][1] / sums[0][2]],
                [sums[1][0] / sums[1][2], sums[1][1] / sums[1][2]],
            ],
            p,
        )
    };
    // The discs touch at t ~ 1.1 (gap 0.307 closing at 0.283) and separate before t = 2.6
    // (output 13 of 20), before the lower-left one reaches the walls.
    let k = entries
        .iter()
        .position(|(t, _)| (t - 2.6).abs() < 1e-9)
        .unwrap();
    let (v0, _) = velocities(0);
    let (v, p) = velocities(k);
    let restitution = -v[0][0] / v0[0][0];
    println!(
        "verify: app two_discs t=2.6 velocities {v:?}, restitution {restitution:.3}, |p| {p:.1e}"
    );
    // An elastic collision in single-field MPM (Sulsky, Chen & Schreyer 1994, fig. 4: the
    // energy is nearly conserved): the discs move apart at nearly their approach speed.
    assert!((0.8..=1.02).contains(&restitution), "{v:?}");
    assert!(v[1][0] > 0.0 && v[1][1] > 0.0 && v[0][1] < 0.0, "{v:?}");
    // Equal and opposite: total momentum stays zero.
    assert!(p < 1e-9, "momentum {p:e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn scenes_this_build_cannot_simulate_are_refused_with_located_reasons() {
    // The wing tank asking for sub-cycled plates, which the time loop does not do.
    let text = std::fs::read_to_string(root().join("fixtures/scenes/wing_tank_quarter.ron"))
        .unwrap()
        .replace(
            "effects: [MomentumExchange(Infinite), Failure, RotaryInertiaScaling(46.0)],",
            "effects: [MomentumExchange(Infinite), Failure,\n        PlateSubcycling],",
        );
    let subcycled = scene::load_str(&text, "wing_tank_subcycled.ron", Path::new(".")).unwrap();
    let line = text
        .lines()
        .position(|l| l.trim() == "PlateSubcycling],")
        .unwrap()
        + 1;
    for (name, l, expect) in [
        (
            "wing_tank_subcycled.ron",
            subcycled,
            format!("wing_tank_subcycled.ron:{line}:9: error: effects[2]: PlateSubcycling: "),
        ),
        (
            "plate_in_water.ron",
            load("plate_in_water.ron"),
            "error: effects[2]: Viscosity: the Eulerian solver has no viscous stress".to_string(),
        ),
    ] {
        let dir = out_dir(name);
        let (code, _, err) = run(&l, &dir);
        assert_eq!(code, hydroram::EXIT_NOT_SUPPORTED, "{name}: {err}");
        assert!(err.contains(&expect), "{name}: {expect}\n{err}");
        assert!(err.contains("nothing was simulated"), "{name}: {err}");
        assert!(!dir.exists(), "{name}: nothing may be written");
    }
}

/// A copper block at rest in still air (coupled: the seven-step step with one solid and one
/// fluid): nothing may move and the pressure must stay at the initial 1 atm.
const BLOCK_IN_AIR: &str = r#"(
    name: "copper block at rest in air",
    grid: (lower: (0.0, 0.0, 0.0), upper: (0.1, 0.1, 0.01), cells: (10, 10, 1)),
    boundaries: (x_lower: Wall, x_upper: Wall, y_lower: Wall, y_upper: Wall,
                 z_lower: Symmetry, z_upper: Symmetry),
    materials: {
        "air": Fluid(eos: IdealGas(gamma: 1.4)),
        "copper": Solid(density: 8900.0, response: Elastic(e: 1.17e11, nu: 0.35)),
    },
    regions: [(shape: Everywhere, fill: Material("air"), pressure: 101325.0)],
    bodies: [Solid(name: "block", material: "copper",
                   shape: Box(lower: (0.03, 0.03, 0.0), upper: (0.07, 0.07, 0.01)))],
    output: (fields: Count(2), checkpoints: Count(1)),
    end_time: 2e-5,
)"#;

#[test]
fn block_at_rest_in_still_air_stays_at_rest() {
    let l = scene::load_str(BLOCK_IN_AIR, "block_in_air.ron", Path::new(".")).unwrap();
    let dir = out_dir("block_in_air");
    let (code, out, err) = run(&l, &dir);
    assert_eq!(code, hydroram::EXIT_OK, "stdout:\n{out}\nstderr:\n{err}");
    assert!(out.contains("step: Coupled"), "{out}");
    let (_, file) = pvd_entries(&dir.join("fields.pvd")).last().unwrap().clone();
    let p = vti_array(&dir.join(&file), "pressure");
    let u = vti_array(&dir.join(&file), "velocity");
    let dp = p
        .iter()
        .map(|p| (p / 101325.0 - 1.0).abs())
        .fold(0.0, f64::max);
    let umax = u.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let points = dir.join(file.replace(".vti", "_points.vtp"));
    let up = vtp_array(&points, "velocity")
        .iter()
        .map(|v| v.abs())
        .fold(0.0, f64::max);
    println!(
        "verify: app block_in_air max |p/p0 - 1| = {dp:.2e}, max |u| cells {umax:.2e}, points {up:.2e} m/s"
    );
    assert!(dp < 1e-6, "pressure drift {dp:e}");
    assert!(umax < 1e-6 && up < 1e-6, "velocities {umax:e} {up:e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A square steel plate under its own weight (plate points only), its four edges on the
/// domain's faces either clamped or simply supported (the plate's `supports`).
fn plate_under_gravity(kind: &str) -> String {
    format!(
        r#"(
    name: "square plate under gravity, {kind} edges",
    grid: (lower: (0.0, 0.0, 0.0), upper: (0.1, 0.1, 0.01), cells: (10, 10, 2)),
    materials: {{
        "steel": Plate(density: 7850.0, thickness: 0.002, layers: 3,
                       response: Elastic(e: 200e9, nu: 0.3)),
    }},
    bodies: [Plate(name: "plate", material: "steel",
                   surface: Rectangle(corner: (0.0, 0.0, 0.005), edge_u: (0.1, 0.0, 0.0),
                                      edge_v: (0.0, 0.1, 0.0)),
                   supports: [(face: XLower, kind: {kind}), (face: XUpper, kind: {kind}),
                              (face: YLower, kind: {kind}), (face: YUpper, kind: {kind})])],
    effects: [Gravity((0.0, 0.0, -9.81)), RotaryInertiaScaling(100.0)],
    probes: [PlateVelocity(name: "w", plate: "plate", near: (0.05, 0.05, 0.005), component: Z)],
    output: (fields: Count(60), probes: Never, checkpoints: Never),
    end_time: 1.2e-3,
)"#
    )
}

/// The largest deflection of the plate's centre over the run's field files (m).
fn peak_centre_deflection(dir: &Path) -> f64 {
    let entries = pvd_entries(&dir.join("fields.pvd"));
    let mut peak = 0.0f64;
    let mut centre = None;
    for (_, file) in &entries {
        let x = vtp_array(&dir.join(file.replace(".vti", "_plates.vtp")), "position");
        let c = *centre.get_or_insert_with(|| {
            (0..x.len() / 3)
                .min_by(|&a, &b| {
                    let d = |p: usize| (x[3 * p] - 0.05).hypot(x[3 * p + 1] - 0.05);
                    d(a).total_cmp(&d(b))
                })
                .unwrap()
        });
        peak = peak.max((x[3 * c + 2] - 0.005).abs());
    }
    peak
}

#[test]
fn clamped_and_simply_supported_plates_sag_in_the_ratio_of_kirchhoff_plate_theory() {
    // Kirchhoff plate, uniform load q, square of side a: w_max = alpha q a^4 / D with
    // alpha = 0.00406 simply supported (Navier) and 0.00126 clamped (Timoshenko &
    // Woinowsky-Krieger, tables 8 and 35): ratio 3.2. Suddenly applied, each peaks at about
    // twice its static deflection.
    let q = 7850.0 * 0.002 * 9.81;
    let d = 200e9 * 0.002f64.powi(3) / (12.0 * (1.0 - 0.09));
    let mut peaks = Vec::new();
    for kind in ["SimplySupported", "Clamped"] {
        let l = scene::load_str(&plate_under_gravity(kind), "plate.ron", Path::new("."))
            .unwrap_or_else(|e| panic!("{e}"));
        let dir = out_dir(&format!("plate-{kind}"));
        let (code, out, err) = run(&l, &dir);
        assert_eq!(code, hydroram::EXIT_OK, "stdout:\n{out}\nstderr:\n{err}");
        assert!(out.contains("step: LagrangianOnly"), "{out}");
        // the supports' impulse is booked: the momentum balances gravity's and theirs
        let line = out
            .lines()
            .find(|l| l.trim_start().starts_with("momentum ["))
            .unwrap_or_else(|| panic!("no momentum line: {out}"));
        let three = |after: &str| -> Vec<f64> {
            let i = line.find(after).unwrap_or_else(|| panic!("{line}")) + after.len();
            let j = i + line[i..].find(']').unwrap();
            line[i..j]
                .split(',')
                .map(|x| x.trim().parse().unwrap())
                .collect()
        };
        let (gravity, imbalance) = (three("gravity impulse ["), three("; imbalance ["));
        let scale = gravity.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let worst = imbalance.iter().map(|x| x.abs()).fold(0.0, f64::max);
        println!("{kind} plate: momentum imbalance {worst:.1e} of gravity's impulse {scale:.3e}");
        assert!(scale > 0.0 && worst < 1e-9 * scale, "{line}");
        peaks.push(peak_centre_deflection(&dir));
        let _ = std::fs::remove_dir_all(&dir);
    }
    let statics = [0.00406 * q * 1e-4 / d, 0.00126 * q * 1e-4 / d];
    let ratio = peaks[0] / peaks[1];
    println!(
        "verify: app plate supports: peak centre deflection simply supported {:.3e} m \
         (2 x static {:.3e}), clamped {:.3e} m (2 x static {:.3e}), ratio {ratio:.2} (theory 3.22)",
        peaks[0],
        2.0 * statics[0],
        peaks[1],
        2.0 * statics[1]
    );
    // Linear shape functions on 10 x 10 cells, the field-output sampling of the peak and
    // the rotary-inertia scaling: within 10% (measured: 1.5% and 3%).
    for k in 0..2 {
        let r = peaks[k] / (2.0 * statics[k]);
        assert!(
            (0.9..1.1).contains(&r),
            "support {k}: peak / (2 static) = {r}"
        );
    }
    assert!((2.9..3.5).contains(&ratio), "ratio {ratio}");
}

/// The wing tank's plates as the primitive `OpenBox` (seeded at element centroids) and as the
/// fixture mesh of the same walls (seeded at its nodes, areas lumped): both carry the quarter
/// tank's exact mass (the surfaces end on the symmetry planes, so nothing is clipped or
/// halved there), and the mesh variant steps.
#[test]
fn wing_tank_plates_from_the_primitive_and_from_the_mesh_carry_the_exact_mass() {
    let inch = 0.0254;
    // top and bottom panels 23 x 20 in, walls x = 23 and y = 20 from z = -6.5 to -0.0515 in
    let depth = 6.5 - 0.0515;
    let area = (2.0 * 23.0 * 20.0 + 20.0 * depth + 23.0 * depth) * inch * inch;
    let exact = 1600.0 * 0.103 * inch * area;
    let text =
        std::fs::read_to_string(root().join("fixtures/scenes/wing_tank_quarter.ron")).unwrap();
    let start = text.find("            surface: OpenBox(").unwrap();
    let end = start + text[start..].find("            ),\n").unwrap() + "            ),\n".len();
    let meshed = format!(
        "{}            surface: Mesh(file: \"../meshes/wing_tank_quarter.obj\"),\n{}",
        &text[..start],
        &text[end..]
    );
    for (name, src) in [("primitive", text.clone()), ("mesh", meshed)] {
        let l = scene::load_str(&src, "wing_tank.ron", &root().join("fixtures/scenes"))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let (mut sim, notes) =
            hydroram::assembly::assemble(&l.scene).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(sim.plates.len(), 1, "{name}");
        let p = &sim.plates[0].body.points;
        let mass: f64 = p.mass.iter().sum();
        println!(
            "verify: app wing-tank plates from the {name}: {} points, mass {mass:.12e} kg, exact {exact:.12e}",
            p.len()
        );
        assert!(
            (mass / exact - 1.0).abs() < 1e-12,
            "{name}: {mass} vs {exact}"
        );
        assert!(notes.warnings.is_empty(), "{name}: {:?}", notes.warnings);
        for _ in 0..2 {
            sim.step_towards(l.scene.end_time)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}

/// A copper block and the air around it moving together at 10 m/s (Uintah's MPMICE `advect`
/// in small) under a finite exchange K, through the app's assembly: `{exchange}` is replaced
/// by the effect.
const BLOCK_WITH_AIR: &str = r#"(
    name: "copper block translating with the air",
    grid: (lower: (0.0, 0.0, 0.0), upper: (0.12, 0.12, 0.12), cells: (12, 12, 12)),
    boundaries: (x_lower: Outflow, x_upper: Outflow, y_lower: Outflow, y_upper: Outflow,
                 z_lower: Outflow, z_upper: Outflow),
    materials: {
        "air": Fluid(eos: IdealGas(gamma: 1.4, cv: 717.5)),
        "copper": Solid(density: 8930.0,
                        response: J2(e: 1.17e11, nu: 0.35, yield: 7e7, hardening: 1e8)),
    },
    regions: [(shape: Everywhere, fill: Material("air"), pressure: 101325.0,
               velocity: (10.0, 0.0, 0.0))],
    bodies: [Solid(name: "block", material: "copper",
                   shape: Box(lower: (0.04, 0.04, 0.04), upper: (0.08, 0.08, 0.08)),
                   velocity: (10.0, 0.0, 0.0))],
    effects: [MomentumExchange({exchange})],
    end_time: 1.0,
)"#;

/// The block translates with the air under a finite exchange as under the infinite one: over
/// 300 steps (about 0.26 ms, the block moving 2.6 mm) no point departs from 10 m/s by more
/// than 1e-8 m/s, the pressure stays at 1 atm within 1e-5, the ledger creates no energy
/// (below 1e-10 of the initial) and keeps the momentum (the open faces' flux counted).
/// Measured with K = 1e10 and 1e12 kg/(m^3 s) and infinite: 6.5e-10, 6.6e-10 and 6.6e-10 m/s,
/// 1.3e-6 each, no energy created of 450 J, momentum imbalance 6e-14. (A weak
/// K = 1e7, which a continuous body does not call for, lets the air of the block's surface
/// cells slide off it: 2e-3 m/s, 5 atm in a surface cell.)
#[test]
fn a_block_translating_with_the_air_stays_with_it_under_a_finite_exchange() {
    for k in ["1e10", "1e12", "Infinite"] {
        let exchange = if k == "Infinite" {
            "Infinite".to_string()
        } else {
            format!("Finite({k})")
        };
        let text = BLOCK_WITH_AIR.replace("{exchange}", &exchange);
        let l = scene::load_str(&text, "block_with_air.ron", Path::new("."))
            .unwrap_or_else(|e| panic!("{e}"));
        let (mut sim, _) = hydroram::assembly::assemble(&l.scene).unwrap_or_else(|e| panic!("{e}"));
        let (mut du, mut dp) = (0.0f64, 0.0f64);
        for _ in 0..300 {
            sim.step_towards(1.0).unwrap_or_else(|e| panic!("{e}"));
            for v in &sim.solids[0].body.points.velocity {
                du = du.max((v[0] - 10.0).abs().max(v[1].abs()).max(v[2].abs()));
            }
            for p in &sim.ice.as_ref().unwrap().state.pressure {
                dp = dp.max((p / 101325.0 - 1.0).abs());
            }
        }
        let ledger = sim.ledger();
        let e0 = ledger.initial.energy();
        let created = ledger.energy_created();
        let dm = ledger.momentum_imbalance();
        println!(
            "verify: app block with air, exchange {exchange}: max |u - 10 m/s| {du:.2e} m/s, max |p/p0 - 1| {dp:.2e}, energy created {created:.2e} of {e0:.3e} J, momentum imbalance {:.2e}",
            dm[0]
        );
        assert!(du < 1e-8, "{exchange}: block velocity error {du:e}");
        assert!(dp < 1e-5, "{exchange}: pressure error {dp:e}");
        assert!(
            created < 1e-10 * e0,
            "{exchange}: energy created {created:e}"
        );
        assert!(dm.iter().all(|m| m.abs() < 1e-10), "{exchange}: {dm:?}");
    }
}
