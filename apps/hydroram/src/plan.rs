//! The run plan: which stages a scene needs, in the order of one time step (METHOD.md section
//! 5, the seven steps of the seed), and for each the scene entry that asks for it.
//!
//! "Simulate only the effects a scene calls for": no solid or plate bodies -> no material-point
//! stages; no fluid -> no Eulerian stages; a single material -> no equilibration and no
//! exchange; no `Thermal` and no thermal fluid EOS -> no energy equation. The app's assembly
//! executes it through the coupling crate; `Stage::available` says which stages are wired in.

use scene::{
    Body, Effect, Exchange, Interval, Material, MaterialClass, PlateSurface, PressureSolve, Scene,
};
use std::fmt;

/// When a stage runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Once, before the first step.
    Setup,
    /// In every time step, in order.
    EveryStep,
    /// After a step, when its interval is due.
    Output,
}

/// A stage of the simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum Stage {
    /// Fill the cells from the regions (masses, velocities, specific volumes).
    InitialFluidState,
    /// Seed material points in the solid bodies.
    SeedSolidPoints,
    /// Seed plate points on the plate surfaces (normals, thickness, layers).
    SeedPlatePoints,
    /// Choose dt from every active stage's stability limit.
    TimeStepSize,
    /// Step 1: point data -> vertices (S1) -> cells (1/8).
    PointsToGrid,
    /// Step 2: per-cell Newton for the common pressure of several materials.
    EquilibrationPressure,
    /// A single fluid: pressure straight from its equation of state.
    EquationOfStatePressure,
    /// Face velocities of each Eulerian material (section 5a, 2).
    FaceVelocities,
    /// Step 2: pressure change over the step.
    PressureChange(PressureSolve),
    /// Step 3: divergence of the solid and plate stress at the vertices.
    StressAcceleration,
    /// Plate moments and transverse shear drive the vertex rotation rate.
    PlateRotationalForces,
    /// Step 4: pressure-gradient momentum source of the fluid.
    PressureGradient,
    /// Body force.
    Gravity,
    /// Viscous stress of the fluid.
    Viscosity,
    /// Step 4: cell-wise implicit momentum exchange.
    MomentumExchange(Exchange),
    /// Lagrangian specific-volume change of each material (equation 4).
    SpecificVolumeChange,
    /// Internal energy of each material.
    EnergyEquation,
    /// Cavitation limit on the liquid pressure.
    Cavitation,
    /// Step 5: grid changes -> points (FLIP/PIC), positions moved.
    GridToPoints,
    /// Step 6: solid point stress, with the Dienes rotation.
    SolidStressUpdate,
    /// Step 6: per-layer plate stress under plane stress.
    PlateStressUpdate,
    /// Step 6: plate normal and rotation rate (rotational inertia).
    PlateRotation,
    /// Failure and softening of solids and plates.
    Failure,
    /// Step 7: conservative advection of the Eulerian state.
    Advection(scene::AdvectionOrder),
    /// Probe samples.
    Probes,
    /// Field files.
    FieldOutput,
    /// Checkpoints.
    Checkpoints,
}

impl Stage {
    /// What the stage does, in a few words.
    pub fn title(&self) -> String {
        match self {
            Stage::InitialFluidState => "initial fluid state".into(),
            Stage::SeedSolidPoints => "seed solid points".into(),
            Stage::SeedPlatePoints => "seed plate points".into(),
            Stage::TimeStepSize => "time-step size".into(),
            Stage::PointsToGrid => "points to grid".into(),
            Stage::EquilibrationPressure => "equilibration pressure".into(),
            Stage::EquationOfStatePressure => "pressure from the equation of state".into(),
            Stage::FaceVelocities => "face velocities".into(),
            Stage::PressureChange(PressureSolve::Explicit) => "pressure change, explicit".into(),
            Stage::PressureChange(PressureSolve::Implicit) => "pressure change, implicit".into(),
            Stage::StressAcceleration => "stress acceleration".into(),
            Stage::PlateRotationalForces => "plate moments and shear".into(),
            Stage::PressureGradient => "pressure-gradient momentum".into(),
            Stage::Gravity => "gravity".into(),
            Stage::Viscosity => "viscosity".into(),
            Stage::MomentumExchange(Exchange::Infinite) => "momentum exchange, infinite".into(),
            Stage::MomentumExchange(Exchange::Finite(k)) => {
                format!("momentum exchange, finite K = {} kg/(m^3 s)", sig(*k))
            }
            Stage::SpecificVolumeChange => "specific-volume change".into(),
            Stage::EnergyEquation => "energy equation".into(),
            Stage::Cavitation => "cavitation".into(),
            Stage::GridToPoints => "grid to points".into(),
            Stage::SolidStressUpdate => "solid stress update".into(),
            Stage::PlateStressUpdate => "plate stress update".into(),
            Stage::PlateRotation => "plate normal and rotation rate".into(),
            Stage::Failure => "failure".into(),
            Stage::Advection(scene::AdvectionOrder::FirstOrder) => "advection, first order".into(),
            Stage::Advection(scene::AdvectionOrder::SecondOrder) => {
                "advection, second order (limited)".into()
            }
            Stage::Probes => "probes".into(),
            Stage::FieldOutput => "field output".into(),
            Stage::Checkpoints => "checkpoints".into(),
        }
    }

    /// The crate that implements (or will implement) the stage.
    pub fn owner(&self) -> &'static str {
        match self {
            Stage::InitialFluidState
            | Stage::EquilibrationPressure
            | Stage::EquationOfStatePressure
            | Stage::FaceVelocities
            | Stage::PressureChange(_)
            | Stage::PressureGradient
            | Stage::Viscosity
            | Stage::SpecificVolumeChange
            | Stage::EnergyEquation
            | Stage::Cavitation
            | Stage::Advection(_) => "ice",
            Stage::SeedSolidPoints | Stage::SeedPlatePoints => "geometry",
            Stage::StressAcceleration
            | Stage::PlateRotationalForces
            | Stage::SolidStressUpdate
            | Stage::PlateStressUpdate
            | Stage::PlateRotation
            | Stage::Failure => "mpm",
            Stage::TimeStepSize
            | Stage::PointsToGrid
            | Stage::Gravity
            | Stage::MomentumExchange(_)
            | Stage::GridToPoints => "coupling",
            Stage::Probes | Stage::FieldOutput | Stage::Checkpoints => "output",
        }
    }

    /// Whether this build can execute the stage: the Eulerian stages, the solid-point and
    /// plate-point stages (seeding of primitives and meshes, transfers, stress updates, the
    /// plates' rotation and failure), the time-step choice and the output are wired into the
    /// app (modules `assembly` and `plate_bodies`); viscosity is not.
    pub fn available(&self) -> bool {
        !matches!(self, Stage::Viscosity)
    }
}

/// One stage of the plan, with why it is there.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedStage {
    pub phase: Phase,
    pub stage: Stage,
    /// The scene entries that ask for it, e.g. `effects[0]` or `bodies[0]: Plate "tank"`.
    pub because: String,
}

/// The ordered stages of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// In execution order: setup stages, then the stages of every step, then output.
    pub stages: Vec<PlannedStage>,
}

impl Plan {
    /// Whether the plan contains a stage (compared by kind, ignoring its parameters).
    pub fn has(&self, stage: &Stage) -> bool {
        self.stages
            .iter()
            .any(|s| std::mem::discriminant(&s.stage) == std::mem::discriminant(stage))
    }

    /// Stages of one phase, in order.
    pub fn phase(&self, phase: Phase) -> impl Iterator<Item = &PlannedStage> {
        self.stages.iter().filter(move |s| s.phase == phase)
    }
}

/// `x` with 6 significant digits (plans and snapshots print this).
pub fn sig(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    let a = rounded.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        format!("{rounded:e}")
    } else {
        rounded.to_string()
    }
}

/// `name[0]` for one entry, `name[0..n-1]` for several.
fn range(name: &str, n: usize) -> String {
    if n == 1 {
        format!("{name}[0]")
    } else {
        format!("{name}[0..{}]", n - 1)
    }
}

fn list(names: &[&str]) -> String {
    names.join(", ")
}

fn body_label(i: usize, b: &Body) -> String {
    format!("bodies[{i}]: {} {:?}", b.kind(), b.name())
}

fn material_kind(m: &Material) -> String {
    match m {
        Material::Fluid { eos } => format!("{eos:?}")
            .split([' ', '{', '('])
            .next()
            .unwrap_or("")
            .to_string(),
        Material::Solid { response, .. } | Material::Plate { response, .. } => {
            response.name().to_string()
        }
    }
}

/// The plan of a validated scene.
pub fn plan(s: &Scene) -> Plan {
    let mut stages = Vec::new();
    let mut add = |phase, stage, because: String| {
        stages.push(PlannedStage {
            phase,
            stage,
            because,
        })
    };
    let fluids = s.fluids_in_use();
    let lagrangian = s.lagrangian_materials_in_use();
    let all = s.materials_in_use();
    let solids: Vec<(usize, &Body)> = s
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| matches!(b, Body::Solid { .. }))
        .collect();
    let plates: Vec<(usize, &Body)> = s
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| matches!(b, Body::Plate { .. }))
        .collect();
    let has_fluid = !fluids.is_empty();
    let has_points = !s.bodies.is_empty();
    let regions_label = format!("{}: {}", range("regions", s.regions.len()), list(&fluids));
    let bodies_label = |v: &[(usize, &Body)]| {
        v.iter()
            .map(|(i, b)| body_label(*i, b))
            .collect::<Vec<_>>()
            .join("; ")
    };
    let all_bodies: Vec<(usize, &Body)> = s.bodies.iter().enumerate().collect();
    let effect = |name: &str| s.effect_index(name);

    // setup
    if has_fluid {
        add(
            Phase::Setup,
            Stage::InitialFluidState,
            regions_label.clone(),
        );
    }
    if !solids.is_empty() {
        let why = solids
            .iter()
            .map(|(i, b)| match b {
                Body::Solid { shape, .. } => {
                    format!("{} ({}, {})", body_label(*i, b), shape.name(), b.material())
                }
                Body::Plate { .. } => body_label(*i, b),
            })
            .collect::<Vec<_>>()
            .join("; ");
        add(Phase::Setup, Stage::SeedSolidPoints, why);
    }
    if !plates.is_empty() {
        let why = plates
            .iter()
            .map(|(i, b)| match b {
                Body::Plate { surface, .. } => {
                    let what = match surface {
                        PlateSurface::OpenBox { walls, .. } => {
                            format!("OpenBox of {} walls", walls.len())
                        }
                        other => other.name().to_string(),
                    };
                    format!("{} ({what}, {})", body_label(*i, b), b.material())
                }
                Body::Solid { .. } => body_label(*i, b),
            })
            .collect::<Vec<_>>()
            .join("; ");
        add(Phase::Setup, Stage::SeedPlatePoints, why);
    }

    // every step
    let mut limits = Vec::new();
    if has_fluid {
        limits.push(match s.numerics.pressure {
            PressureSolve::Explicit => "fluid sound speed (explicit pressure)",
            PressureSolve::Implicit => "fluid velocity (implicit pressure)",
        });
    }
    if !solids.is_empty() {
        limits.push("solid wave speed");
    }
    if !plates.is_empty() {
        limits.push(if effect("RotaryInertiaScaling").is_some() {
            "plate wave speed and scaled rotational mode"
        } else if effect("PlateSubcycling").is_some() {
            "plate wave speed (rotational mode sub-cycled)"
        } else {
            "plate wave speed and rotational mode"
        });
    }
    add(
        Phase::EveryStep,
        Stage::TimeStepSize,
        format!("cfl = {}; limits: {}", sig(s.cfl), limits.join(", ")),
    );
    if has_points {
        add(
            Phase::EveryStep,
            Stage::PointsToGrid,
            bodies_label(&all_bodies),
        );
    }
    if has_fluid {
        if all.len() > 1 {
            let why = if lagrangian.is_empty() {
                "more than one Eulerian material"
            } else {
                "more than one material in the cells"
            };
            add(
                Phase::EveryStep,
                Stage::EquilibrationPressure,
                format!("materials: {} — {why}", list(&all)),
            );
        } else {
            add(
                Phase::EveryStep,
                Stage::EquationOfStatePressure,
                format!("materials: {} — a single material", list(&all)),
            );
        }
        add(
            Phase::EveryStep,
            Stage::FaceVelocities,
            regions_label.clone(),
        );
        add(
            Phase::EveryStep,
            Stage::PressureChange(s.numerics.pressure),
            format!("numerics.pressure = {:?}", s.numerics.pressure),
        );
    }
    if has_points {
        add(
            Phase::EveryStep,
            Stage::StressAcceleration,
            bodies_label(&all_bodies),
        );
    }
    if !plates.is_empty() {
        add(
            Phase::EveryStep,
            Stage::PlateRotationalForces,
            bodies_label(&plates),
        );
    }
    if has_fluid {
        add(
            Phase::EveryStep,
            Stage::PressureGradient,
            regions_label.clone(),
        );
    }
    for (i, e) in s.effects.iter().enumerate() {
        match e {
            Effect::Gravity(g) => add(
                Phase::EveryStep,
                Stage::Gravity,
                format!(
                    "effects[{i}]: Gravity (({}, {}, {}) m/s^2)",
                    sig(g[0]),
                    sig(g[1]),
                    sig(g[2])
                ),
            ),
            Effect::Viscosity(mu) if has_fluid => add(
                Phase::EveryStep,
                Stage::Viscosity,
                format!("effects[{i}]: Viscosity ({} Pa s)", sig(*mu)),
            ),
            _ => {}
        }
    }
    if all.len() > 1 {
        match s.momentum_exchange() {
            Some((i, x)) => {
                let solids = s
                    .bodies
                    .iter()
                    .filter(|b| matches!(b, scene::Body::Solid { .. }))
                    .count();
                let plates = s.bodies.len() - solids;
                let locked = if matches!(x, Exchange::Finite(_)) && (plates > 0 || solids > 1) {
                    format!(
                        "; the pairs with a plate and between solids stay locked (K = {})",
                        sig(crate::assembly::LOCKING_EXCHANGE)
                    )
                } else {
                    String::new()
                };
                add(
                    Phase::EveryStep,
                    Stage::MomentumExchange(x.clone()),
                    format!("effects[{i}]{locked}"),
                )
            }
            None => add(
                Phase::EveryStep,
                Stage::MomentumExchange(Exchange::Infinite),
                format!(
                    "default: more than one material ({}) and no MomentumExchange in effects",
                    list(&all)
                ),
            ),
        }
    }
    if has_fluid {
        add(
            Phase::EveryStep,
            Stage::SpecificVolumeChange,
            format!("materials: {}", list(&all)),
        );
    }
    if has_fluid && let Some(why) = crate::assembly::energy_equation(s) {
        add(Phase::EveryStep, Stage::EnergyEquation, why);
    }
    for (i, e) in s.effects.iter().enumerate() {
        if let Effect::Cavitation(pc) = e
            && has_fluid
        {
            add(
                Phase::EveryStep,
                Stage::Cavitation,
                format!("effects[{i}]: Cavitation (below {} Pa)", sig(*pc)),
            );
        }
    }
    if has_points {
        add(Phase::EveryStep, Stage::GridToPoints, {
            let blend = if s.numerics.flip_blend == 1.0 {
                "FLIP".to_string()
            } else {
                format!("FLIP fraction {}", sig(s.numerics.flip_blend))
            };
            let force = if solids.is_empty() || !has_fluid {
                ""
            } else if s.numerics.solid_force == scene::SolidForce::AtVertices {
                "; solids' internal force on their own vertices"
            } else {
                "; solids' internal force through the cells (the seed's)"
            };
            format!(
                "{}; {blend}, {:?} shape functions{force}",
                bodies_label(&all_bodies),
                s.numerics.mpm_shape
            )
        });
    }
    if !solids.is_empty() {
        let why = solids
            .iter()
            .map(|(i, b)| {
                let kind = s.materials.get(b.material()).map(material_kind);
                format!(
                    "{} ({}, {})",
                    body_label(*i, b),
                    b.material(),
                    kind.unwrap_or_default()
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        add(Phase::EveryStep, Stage::SolidStressUpdate, why);
    }
    if !plates.is_empty() {
        let why = plates
            .iter()
            .map(|(i, b)| {
                let detail = match s.materials.get(b.material()) {
                    Some(
                        m @ Material::Plate {
                            layers,
                            layer_placement,
                            ..
                        },
                    ) => format!(
                        "{}, {}, {layers} {layer_placement:?} layers",
                        b.material(),
                        material_kind(m)
                    ),
                    _ => b.material().to_string(),
                };
                format!("{} ({detail})", body_label(*i, b))
            })
            .collect::<Vec<_>>()
            .join("; ");
        add(Phase::EveryStep, Stage::PlateStressUpdate, why);
        let remedy = s
            .effects
            .iter()
            .enumerate()
            .find_map(|(i, e)| match e {
                Effect::RotaryInertiaScaling(f) => Some(format!(
                    "; rotary inertia scaled by {} (effects[{i}])",
                    sig(*f)
                )),
                Effect::PlateSubcycling => Some(format!("; sub-cycled (effects[{i}])")),
                _ => None,
            })
            .unwrap_or_default();
        add(
            Phase::EveryStep,
            Stage::PlateRotation,
            format!("{}{remedy}", bodies_label(&plates)),
        );
    }
    if let Some(i) = effect("Failure") {
        let failing: Vec<String> = s
            .materials
            .iter()
            .filter(|(n, m)| m.class() != MaterialClass::Fluid && lagrangian.contains(n))
            .filter_map(|(n, m)| {
                m.failure().map(|f| match f {
                    scene::FailureModel::Softening { strain, over } => {
                        format!("{n}: Softening at {} over {}", sig(*strain), sig(*over))
                    }
                })
            })
            .collect();
        add(
            Phase::EveryStep,
            Stage::Failure,
            format!("effects[{i}]: Failure; materials: {}", failing.join(", ")),
        );
    }
    if has_fluid {
        add(
            Phase::EveryStep,
            Stage::Advection(s.numerics.advection),
            format!("numerics.advection = {:?}", s.numerics.advection),
        );
    }

    // output
    if !s.probes.is_empty() {
        add(
            Phase::Output,
            Stage::Probes,
            format!(
                "{}, {}",
                range("probes", s.probes.len()),
                interval(&s.output.probes)
            ),
        );
    }
    if s.output.fields != Interval::Never {
        add(
            Phase::Output,
            Stage::FieldOutput,
            format!("output.fields: {}", interval(&s.output.fields)),
        );
    }
    if s.output.checkpoints != Interval::Never {
        add(
            Phase::Output,
            Stage::Checkpoints,
            format!("output.checkpoints: {}", interval(&s.output.checkpoints)),
        );
    }
    Plan { stages }
}

fn interval(i: &Interval) -> String {
    match i {
        Interval::EveryStep => "every step".into(),
        Interval::Every(dt) => format!("every {} s", sig(*dt)),
        Interval::Count(n) => format!("{n} times over the run"),
        Interval::Never => "never".into(),
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (phase, title) in [
            (Phase::Setup, "setup (once)"),
            (Phase::EveryStep, "every time step"),
            (Phase::Output, "output"),
        ] {
            let stages: Vec<&PlannedStage> = self.phase(phase).collect();
            if stages.is_empty() {
                continue;
            }
            writeln!(f, "  {title}:")?;
            for (n, s) in stages.iter().enumerate() {
                let avail = if s.stage.available() {
                    ""
                } else {
                    ", not yet available"
                };
                writeln!(
                    f,
                    "  {:>3}. {} ({}) [{}{avail}]",
                    n + 1,
                    s.stage.title(),
                    s.because,
                    s.stage.owner()
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::sig;

    #[test]
    fn sig_rounds_to_six_digits_and_uses_exponents_far_from_one() {
        assert_eq!(sig(0.6543039999999999), "0.654304");
        assert_eq!(sig(25.76 * 0.0254), "0.654304");
        assert_eq!(sig(1e9), "1e9");
        assert_eq!(sig(5e-5), "5e-5");
        assert_eq!(sig(123456.7), "123457");
        assert_eq!(sig(0.0), "0");
        assert_eq!(sig(-9.81), "-9.81");
    }
}
