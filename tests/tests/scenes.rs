//! End-to-end: `hydroram check` logic (the app's library API) on every fixture scene, with
//! snapshots of every invalid scene's diagnostics and of the wing-tank plan.

use hydroram::plan::{Phase, Stage, plan};
use std::path::{Path, PathBuf};

/// The workspace root (this member is one level below it).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn scenes_in(dir: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    v.sort();
    v
}

/// Runs the CLI logic with `args` and returns (exit code, stdout, stderr), with the workspace
/// root stripped from paths so that snapshots read `fixtures/scenes/...`.
fn hydroram(args: &[&str]) -> (i32, String, String) {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let mut argv = vec!["hydroram"];
    argv.extend_from_slice(args);
    let code = hydroram::main_with_args(argv, &mut out, &mut err);
    let prefix = format!("{}/", root().display());
    let clean = |b: Vec<u8>| String::from_utf8(b).unwrap().replace(&prefix, "");
    (code, clean(out), clean(err))
}

/// `file:line:column: error:` at the start of a line.
fn has_located_error(text: &str, file: &str) -> bool {
    text.lines().any(|l| {
        let Some(rest) = l.strip_prefix(file).and_then(|r| r.strip_prefix(':')) else {
            return false;
        };
        let mut parts = rest.splitn(3, ':');
        let line = parts.next().and_then(|s| s.parse::<usize>().ok());
        let col = parts.next().and_then(|s| s.parse::<usize>().ok());
        let tail = parts.next().unwrap_or("");
        line.is_some_and(|l| l > 0) && col.is_some_and(|c| c > 0) && tail.starts_with(" error: ")
    })
}

#[test]
fn every_invalid_scene_fails_with_file_line_column_and_a_snapshot() {
    let files = scenes_in("fixtures/scenes/invalid");
    assert!(files.len() >= 10, "{} invalid fixtures", files.len());
    for f in files {
        let rel = f.strip_prefix(root()).unwrap().display().to_string();
        let (code, out, err) = hydroram(&["check", f.to_str().unwrap()]);
        assert_eq!(code, hydroram::EXIT_INVALID_SCENE, "{rel}: {out}{err}");
        assert!(out.is_empty(), "{rel}: no plan for an invalid scene: {out}");
        assert!(has_located_error(&err, &rel), "{rel}: {err}");
        let name = f.file_stem().unwrap().to_string_lossy().into_owned();
        insta::assert_snapshot!(format!("invalid__{name}"), err);
    }
}

/// A scene that is valid in itself but names a broken mesh: `check` reads the mesh, and the
/// error is located at the scene entry and carries the mesh's own `file:line`.
#[test]
fn every_scene_with_a_broken_mesh_fails_with_the_mesh_file_and_line() {
    let files = scenes_in("fixtures/scenes/invalid_mesh");
    assert!(files.len() >= 2, "{} broken-mesh fixtures", files.len());
    for f in files {
        let rel = f.strip_prefix(root()).unwrap().display().to_string();
        // valid as a scene: only reading its mesh makes it fail
        scene::load_file(&f).unwrap_or_else(|e| panic!("{rel} should be a valid scene: {e}"));
        let (code, out, err) = hydroram(&["check", f.to_str().unwrap()]);
        assert_eq!(code, hydroram::EXIT_INVALID_SCENE, "{rel}: {out}{err}");
        assert!(has_located_error(&err, &rel), "{rel}: {err}");
        let mesh_line = err
            .split("fixtures/meshes/broken/")
            .nth(1)
            .and_then(|rest| {
                let mut parts = rest.splitn(3, ':');
                parts.next()?;
                parts.next()?.parse::<usize>().ok()
            });
        assert!(
            mesh_line.is_some_and(|l| l > 0),
            "{rel}: mesh file:line missing in {err}"
        );
        let name = f.file_stem().unwrap().to_string_lossy().into_owned();
        insta::assert_snapshot!(format!("invalid_mesh__{name}"), err);
    }
}

#[test]
fn every_valid_scene_checks_and_prints_a_plan() {
    let files = scenes_in("fixtures/scenes");
    assert!(files.len() >= 3);
    for f in files {
        let (code, out, err) = hydroram(&["check", f.to_str().unwrap()]);
        assert_eq!(code, hydroram::EXIT_OK, "{}: {err}", f.display());
        assert!(out.contains(": valid scene "), "{out}");
        assert!(out.contains("plan ("), "{out}");
        assert!(out.contains("every time step:"), "{out}");
        assert!(err.is_empty(), "{}: unexpected warnings {err}", f.display());
        let name = f.file_stem().unwrap().to_string_lossy().into_owned();
        if name != "wing_tank_quarter" {
            // numbers in the report are rounded to 6 significant digits
            insta::assert_snapshot!(format!("valid__{name}"), out);
        }
    }
}

#[test]
fn wing_tank_plan_snapshot() {
    let (code, out, _) = hydroram(&[
        "check",
        root()
            .join("fixtures/scenes/wing_tank_quarter.ron")
            .to_str()
            .unwrap(),
    ]);
    assert_eq!(code, 0);
    insta::assert_snapshot!("wing_tank_quarter_check", out);
}

#[test]
fn no_arguments_runs_the_embedded_default() {
    let dir = std::env::temp_dir().join(format!("hydroram-embedded-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (mut out, mut err) = (Vec::new(), Vec::new());
    // The first three steps of the run `hydroram` alone makes.
    let code = hydroram::embedded_default_with(
        &hydroram::run_options(&dir, 0, false, Some(3)),
        &mut out,
        &mut err,
    );
    let (out, err) = (
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    );
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(out.contains("embedded default scene"), "{out}");
    assert!(!out.contains("not yet available"), "{out}");
    assert!(out.contains("wing tank, seed model"), "{out}");
    assert!(out.contains("run summary: 3 steps"), "{out}");
    assert!(dir.join("probes.csv").exists() && dir.join("fields_0000_plates.vtp").exists());
    // the energy account at every probe time (every step here): the components by name,
    // their sum, the ledger's imbalance (zero at the start)
    let energy = std::fs::read_to_string(dir.join("energy.csv")).unwrap();
    let mut lines = energy.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,fluids kinetic,fluids internal,projectile kinetic,projectile internal,tank kinetic,tank internal,energy,energy imbalance"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4, "{energy}");
    for r in &rows {
        let parts: f64 = r[1..7].iter().sum();
        assert!((r[7] - parts).abs() <= 1e-12 * r[7].abs(), "{r:?}");
    }
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[0][8], 0.0);
    assert!(rows[0][3] > 0.0 && rows[0][5] == 0.0, "{:?}", rows[0]);
    let _ = std::fs::remove_dir_all(&dir);
    // the embedded text is the fixture
    let fixture =
        std::fs::read_to_string(root().join("fixtures/scenes/wing_tank_quarter.ron")).unwrap();
    assert_eq!(hydroram::EMBEDDED_SCENE, fixture);
}

#[test]
fn run_of_an_unsupported_scene_says_plainly_that_nothing_was_simulated() {
    let scene = root().join("fixtures/scenes/plate_in_water.ron");
    let (code, _, err) = hydroram(&["run", scene.to_str().unwrap(), "--out", "target/nowhere"]);
    assert_eq!(code, hydroram::EXIT_NOT_SUPPORTED, "{err}");
    assert!(err.contains("nothing was simulated"), "{err}");
    assert!(!Path::new("target/nowhere").exists());
    let bad = root().join("fixtures/scenes/invalid/cfl_2.ron");
    let (code, _, err) = hydroram(&["run", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("cfl_2.ron:"), "{err}");
}

#[test]
fn bad_command_lines_and_missing_files_are_errors_not_panics() {
    let (code, _, err) = hydroram(&["check"]);
    assert_eq!(code, hydroram::EXIT_USAGE, "{err}");
    let (code, _, err) = hydroram(&["frobnicate"]);
    assert_eq!(code, hydroram::EXIT_USAGE, "{err}");
    let (code, _, err) = hydroram(&["check", "no/such/scene.ron"]);
    assert_eq!(code, hydroram::EXIT_INVALID_SCENE);
    assert!(
        err.contains("no/such/scene.ron: error: cannot read the scene file"),
        "{err}"
    );
    let (code, out, _) = hydroram(&["--version"]);
    assert_eq!(code, 0);
    assert_eq!(
        out.trim(),
        format!("hydroram {}", env!("CARGO_PKG_VERSION"))
    );
}

fn load(name: &str) -> scene::Scene {
    scene::load_file(root().join("fixtures/scenes").join(name))
        .unwrap()
        .scene
}

fn stages(name: &str) -> Vec<Stage> {
    plan(&load(name))
        .stages
        .into_iter()
        .map(|s| s.stage)
        .collect()
}

const MPM_STAGES: [Stage; 8] = [
    Stage::SeedSolidPoints,
    Stage::SeedPlatePoints,
    Stage::PointsToGrid,
    Stage::StressAcceleration,
    Stage::GridToPoints,
    Stage::SolidStressUpdate,
    Stage::PlateStressUpdate,
    Stage::PlateRotation,
];

#[test]
fn a_single_fluid_has_no_mpm_no_equilibration_no_exchange() {
    let p = plan(&load("sod_1d.ron"));
    for s in MPM_STAGES {
        assert!(!p.has(&s), "{s:?} in a fluid-only plan");
    }
    assert!(!p.has(&Stage::EquilibrationPressure));
    assert!(!p.has(&Stage::MomentumExchange(scene::Exchange::Infinite)));
    // No Thermal effect, but the ideal gas is written in its thermal form and Sod's two sides
    // lie on different isentropes: the energy equation runs, and the plan says why.
    let energy = p
        .stages
        .iter()
        .find(|s| s.stage == Stage::EnergyEquation)
        .expect("energy equation of the thermal gas");
    assert!(
        energy.because.contains("thermal equation of state"),
        "{}",
        energy.because
    );
    assert!(p.has(&Stage::EquationOfStatePressure));
    assert!(p.has(&Stage::Advection(scene::AdvectionOrder::SecondOrder)));
}

#[test]
fn two_fluids_equilibrate_and_exchange_but_have_no_mpm() {
    let p = plan(&load("water_air_shock_tube.ron"));
    for s in MPM_STAGES {
        assert!(!p.has(&s), "{s:?}");
    }
    let eq = p
        .stages
        .iter()
        .find(|s| s.stage == Stage::EquilibrationPressure)
        .unwrap();
    assert_eq!(
        eq.because,
        "materials: water, air — more than one Eulerian material"
    );
    let x = p
        .stages
        .iter()
        .find(|s| matches!(s.stage, Stage::MomentumExchange(_)))
        .unwrap();
    assert_eq!(x.because, "effects[0]");
    assert_eq!(x.stage.title(), "momentum exchange, infinite");
}

#[test]
fn solids_only_have_no_eulerian_stages() {
    let st = stages("two_discs.ron");
    for s in [
        Stage::InitialFluidState,
        Stage::EquilibrationPressure,
        Stage::EquationOfStatePressure,
        Stage::FaceVelocities,
        Stage::PressureGradient,
        Stage::SpecificVolumeChange,
    ] {
        assert!(!st.contains(&s), "{s:?}");
    }
    assert!(!st.iter().any(|s| matches!(s, Stage::Advection(_))));
    assert!(st.contains(&Stage::SolidStressUpdate));
    assert!(!st.contains(&Stage::PlateStressUpdate));
    // one material: no exchange
    assert!(!st.iter().any(|s| matches!(s, Stage::MomentumExchange(_))));
}

#[test]
fn wing_tank_plan_follows_the_seven_steps_in_order() {
    let p = plan(&load("wing_tank_quarter.ron"));
    let step: Vec<&Stage> = p.phase(Phase::EveryStep).map(|s| &s.stage).collect();
    let pos = |s: &Stage| {
        step.iter()
            .position(|x| std::mem::discriminant(*x) == std::mem::discriminant(s))
            .unwrap_or_else(|| panic!("{s:?} missing"))
    };
    let order = [
        Stage::PointsToGrid,
        Stage::EquilibrationPressure,
        Stage::PressureChange(scene::PressureSolve::Explicit),
        Stage::StressAcceleration,
        Stage::MomentumExchange(scene::Exchange::Infinite),
        Stage::GridToPoints,
        Stage::SolidStressUpdate,
        Stage::PlateStressUpdate,
        Stage::Advection(scene::AdvectionOrder::SecondOrder),
    ];
    for w in order.windows(2) {
        assert!(pos(&w[0]) < pos(&w[1]), "{:?} before {:?}", w[0], w[1]);
    }
    // No Thermal effect: an energy equation only for a thermal-form gas EOS, and then it says so.
    if let Some(e) = p.stages.iter().find(|s| s.stage == Stage::EnergyEquation) {
        assert!(
            e.because.contains("thermal equation of state"),
            "{}",
            e.because
        );
    }
    assert!(p.has(&Stage::Failure));
    let plate = p
        .stages
        .iter()
        .find(|s| s.stage == Stage::PlateStressUpdate)
        .unwrap();
    assert!(plate.because.starts_with("bodies[0]: Plate \"tank\""));
}

#[test]
fn thermal_and_other_effects_add_their_stages() {
    let st = stages("plate_in_water.ron");
    for s in [
        Stage::EnergyEquation,
        Stage::Gravity,
        Stage::Viscosity,
        Stage::Cavitation,
        Stage::Failure,
        Stage::PressureChange(scene::PressureSolve::Implicit),
        Stage::Advection(scene::AdvectionOrder::FirstOrder),
        Stage::MomentumExchange(scene::Exchange::Finite(1e9)),
    ] {
        assert!(st.contains(&s), "{s:?} missing from {st:?}");
    }
}

#[test]
fn several_materials_without_an_exchange_effect_default_to_infinite_exchange() {
    let src = std::fs::read_to_string(root().join("fixtures/scenes/water_air_shock_tube.ron"))
        .unwrap()
        .replace("effects: [MomentumExchange(Infinite)],", "");
    let l = scene::load_str(&src, "t.ron", Path::new(".")).unwrap();
    assert!(
        l.defaults_used()
            .iter()
            .any(|d| d.path == "effects" && d.value.starts_with("MomentumExchange(Infinite)"))
    );
    let p = plan(&l.scene);
    let x = p
        .stages
        .iter()
        .find(|s| matches!(s.stage, Stage::MomentumExchange(scene::Exchange::Infinite)))
        .unwrap();
    assert!(x.because.starts_with("default:"), "{}", x.because);
}

#[test]
fn the_solid_force_option_reaches_the_plan_and_a_wrong_value_is_located() {
    let base = root().join("fixtures/scenes/wing_tank_quarter.ron");
    let text = std::fs::read_to_string(&base).unwrap();
    let from = "numerics: (";
    assert!(text.contains(from), "the fixture names its numerics");
    let dir = std::env::temp_dir().join(format!("hydroram-solid-force-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // the fixture with `solid_force: value` first in its numerics, as `dir/file`
    let variant = |file: &str, value: &str| {
        let path = dir.join(file);
        let numerics = format!("numerics: (solid_force: {value}, ");
        std::fs::write(&path, text.replacen(from, &numerics, 1)).unwrap();
        path
    };
    let at_vertices = variant("at_vertices.ron", "AtVertices");
    let (code, out, err) = hydroram(&["check", at_vertices.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        out.contains("solids' internal force on their own vertices"),
        "{out}"
    );
    let wrong = variant("wrong.ron", "Nowhere");
    let (code, out, err) = hydroram(&["check", wrong.to_str().unwrap()]);
    assert_ne!(code, 0, "{out}\n{err}");
    assert!(
        has_located_error(&err, wrong.to_str().unwrap()) && err.contains("Nowhere"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
