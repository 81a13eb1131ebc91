//! Assembly: a validated [`scene::Scene`] (SI) becomes a [`coupling::Simulation`] holding only
//! the stages the scene needs (ARCHITECTURE.md, "simulate only the effects a scene calls
//! for").
//!
//! - grid and boundaries: the scene's grid spec and per-face kinds, one to one;
//! - fluids: each fluid material in use becomes an [`ice::FluidMaterial`] with its
//!   [`constitutive::Eos`]; the regions are painted in order onto the cell centres (a later
//!   region overwrites an earlier one) with their volume fractions, pressure, velocity and
//!   temperature (or density);
//! - effects and numerics: momentum exchange, gravity, cavitation, pressure formulation,
//!   advection order and CFL map to [`ice::IceConfig`]; the energy equation runs when the scene
//!   asks for `Thermal` or when a fluid's equation of state is a thermal one (the ideal and
//!   stiffened gases of the scene format are written as `p = (gamma - 1) rho e ...`, so their
//!   states off one isentrope, like Sod's two sides, need the energy);
//! - solids: each `Solid` body (primitive or closed mesh) is seeded by
//!   [`geometry::seed_solid`] in SI, clipped to the Symmetry faces by
//!   [`geometry::clip_solid_points`], and becomes part of an [`mpm::SolidBody`] with its
//!   [`constitutive::SolidModel`] (Elastic, J2, Johnson-Cook; softening failure when the
//!   scene has the `Failure` effect); bodies of one material share one body;
//!   with fluids, the solids' volume (from [`coupling::solid_volume_fractions`]) is taken out
//!   of the fluid fill so that the first equilibration finds the region pressure;
//! - plates: each `Plate` body is seeded and split by wall material into [`mpm::PlateBody`]s
//!   by [`crate::plate_bodies`] (layers, J2 response, softening failure with `Failure`,
//!   rotary-inertia scaling, symmetry and wall conditions on u and the rotation rate); their
//!   volume is taken out of the fluid fill like the solids'. `PlateSubcycling` is refused:
//!   the coupled step advances every plate once per step.
//!
//! Everything the scene asks for that this build cannot do is collected into
//! [`AssemblyError::NotSupported`] before anything runs: nothing is skipped silently.

use constitutive::{Closure, Eos, IdealGas, LinearBulk, MieGruneisen, StiffenedGas, Tait};
use coupling::{Simulation, SimulationBuilder};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{
    AdvectionOrder, Cavitation, CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit,
    MomentumExchange, PressureFormulation,
};
use scene::{Effect, Exchange, FieldPath, Fill, Material, Region, RegionShape, Scene};
use std::fmt;

/// One thing a scene asks for that this build cannot simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct Unsupported {
    /// The scene entry (`effects[3]`, `bodies[0]`, ...), for locating it in the file.
    pub path: FieldPath,
    /// What it is and what is missing, starting with the entry (`effects[3]: ...`).
    pub message: String,
}

impl fmt::Display for Unsupported {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Why a scene could not be assembled.
#[derive(Debug)]
pub enum AssemblyError {
    /// The scene asks for things this build cannot simulate; each entry names the scene entry
    /// and what is missing.
    NotSupported(Vec<Unsupported>),
    /// A part of the simulation rejected its set-up (the message names the scene entry).
    Setup(String),
}

impl fmt::Display for AssemblyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AssemblyError::NotSupported(v) => {
                writeln!(
                    f,
                    "the scene asks for {} thing{} this build cannot simulate:",
                    v.len(),
                    if v.len() == 1 { "" } else { "s" }
                )?;
                for s in v {
                    writeln!(f, "  - {s}")?;
                }
                write!(f, "nothing was simulated")
            }
            AssemblyError::Setup(s) => write!(f, "{s}"),
        }
    }
}

impl std::error::Error for AssemblyError {}

/// What the assembly decided, for the run header.
#[derive(Debug, Clone, PartialEq)]
pub struct AssemblyNotes {
    /// Whether the Eulerian energy equation runs, and why.
    pub energy_equation: Option<String>,
    /// Lagrangian points seeded per body: (body label, points).
    pub seeded: Vec<(String, usize)>,
    /// Per plate of the simulation (in `Simulation::plates` order): the scene body index and
    /// name it belongs to.
    pub plates: Vec<(usize, String)>,
    /// Warnings of the seeding (coarse plate meshes).
    pub warnings: Vec<String>,
}

/// The grid of the scene.
pub fn grid_of(s: &Scene) -> Result<Grid, AssemblyError> {
    Grid::new(s.grid.lower, s.grid.upper, s.grid.cells)
        .map_err(|e| AssemblyError::Setup(format!("grid: {e}")))
}

fn kind(k: scene::BoundaryKind) -> BoundaryKind {
    match k {
        scene::BoundaryKind::Symmetry => BoundaryKind::Symmetry,
        scene::BoundaryKind::Wall => BoundaryKind::Wall,
        scene::BoundaryKind::Outflow => BoundaryKind::Outflow,
    }
}

/// The domain boundaries of the scene.
pub fn boundaries_of(s: &Scene) -> Boundaries {
    let b = &s.boundaries;
    Boundaries {
        lower: [kind(b.x_lower), kind(b.y_lower), kind(b.z_lower)],
        upper: [kind(b.x_upper), kind(b.y_upper), kind(b.z_upper)],
    }
}

/// Whether the Eulerian energy equation is needed, and the reason.
pub fn energy_equation(s: &Scene) -> Option<String> {
    if let Some(i) = s.effect_index("Thermal") {
        return Some(format!("effects[{i}]: Thermal"));
    }
    let gases: Vec<&str> = s
        .fluids_in_use()
        .into_iter()
        .filter(|n| {
            matches!(
                s.materials.get(n),
                Some(Material::Fluid {
                    eos: scene::Eos::IdealGas { .. } | scene::Eos::StiffenedGas { .. }
                })
            )
        })
        .collect();
    (!gases.is_empty()).then(|| {
        format!(
            "thermal equation of state (p = (gamma - 1) rho e ...) of {}",
            gases.join(", ")
        )
    })
}

/// The constitutive EOS of a scene fluid. `thermal`: the solver carries the energy.
pub fn fluid_eos(name: &str, eos: &scene::Eos, thermal: bool) -> Result<Eos, AssemblyError> {
    let err = |e: constitutive::EosError| AssemblyError::Setup(format!("material '{name}': {e}"));
    Ok(match *eos {
        scene::Eos::IdealGas { gamma, cv } => {
            Eos::IdealGas(IdealGas::new(gamma, cv, Closure::Energy).map_err(err)?)
        }
        scene::Eos::StiffenedGas { gamma, p_inf, cv } => {
            Eos::StiffenedGas(StiffenedGas::new(gamma, p_inf, cv, Closure::Energy).map_err(err)?)
        }
        scene::Eos::Tait { rho0, b, n, p0 } => Eos::Tait(Tait::new(rho0, b, n, p0).map_err(err)?),
        scene::Eos::MieGruneisen {
            rho0,
            c0,
            s,
            gamma0,
        } => {
            // The scene gives no specific heat: water's (4186 J/(kg K)) for the temperature
            // output only; the pressure does not depend on it.
            Eos::MieGruneisen(
                MieGruneisen::new(rho0, c0, s, gamma0, 4186.0, 293.15, thermal).map_err(err)?,
            )
        }
        scene::Eos::LinearBulk { rho0, k, p0 } => {
            Eos::LinearBulk(LinearBulk::new(rho0, p0, k).map_err(err)?)
        }
    })
}

/// Micro-density of a thermal EOS at pressure `p` and temperature `t` (bisection in log rho on
/// `p(rho, e(rho, T)) = p`, monotone for the gas and Mie-Gruneisen forms).
fn density_at(eos: &Eos, p: f64, t: f64) -> Result<f64, String> {
    let f = |rho: f64| -> Result<f64, String> {
        let e = eos.specific_energy(rho, t).map_err(|e| e.to_string())?;
        Ok(eos.pressure(rho, e).map_err(|e| e.to_string())? - p)
    };
    let (mut lo, mut hi) = (1e-10f64.ln(), 1e6f64.ln());
    let (flo, fhi) = (f(lo.exp())?, f(hi.exp())?);
    if flo > 0.0 || fhi < 0.0 {
        return Err(format!(
            "no density between 1e-10 and 1e6 kg/m^3 gives {p} Pa at {t} K"
        ));
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid.exp())? < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((0.5 * (lo + hi)).exp())
}

/// The pressure of the last region containing `x` (the regions are painted in order).
pub(crate) fn region_pressure_at(s: &Scene, x: [f64; 3]) -> f64 {
    s.regions
        .iter()
        .rposition(|r| inside(&r.shape, x))
        .map(|k| s.regions[k].pressure)
        .unwrap_or(0.0)
}

fn inside(shape: &RegionShape, x: [f64; 3]) -> bool {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    match shape {
        RegionShape::Everywhere => true,
        RegionShape::Box { lower, upper } => (0..3).all(|a| x[a] >= lower[a] && x[a] <= upper[a]),
        RegionShape::Sphere { center, radius } => {
            let d = sub(x, *center);
            dot(d, d) <= radius * radius
        }
        RegionShape::Cylinder {
            base,
            axis,
            radius,
            length,
        } => {
            let n = dot(*axis, *axis).sqrt();
            let a = [axis[0] / n, axis[1] / n, axis[2] / n];
            let d = sub(x, *base);
            let h = dot(d, a);
            let r2 = dot(d, d) - h * h;
            (0.0..=*length).contains(&h) && r2 <= radius * radius
        }
        RegionShape::HalfSpace { point, normal } => dot(sub(x, *point), *normal) <= 0.0,
        // Rejected before painting (see `unsupported`).
        RegionShape::Mesh { .. } => false,
    }
}

/// Everything the scene asks for that this build cannot simulate.
pub fn unsupported(s: &Scene) -> Vec<Unsupported> {
    let mut v = Vec::new();
    let mut add = |path: FieldPath, message: String| v.push(Unsupported { path, message });
    let root = FieldPath::root();
    for (i, r) in s.regions.iter().enumerate() {
        if let RegionShape::Mesh { file } = &r.shape {
            add(
                root.field("regions").index(i).field("shape"),
                format!(
                    "regions[{i}]: Mesh region ({}): filling cells from a closed surface is not supported by this build",
                    file.display()
                ),
            );
        }
    }
    for (i, b) in s.bodies.iter().enumerate() {
        if let scene::Body::Solid { material, .. } = b
            && let Some(Material::Solid { eos, response, .. }) = s.materials.get(material)
        {
            let m = root.field("materials").key(material);
            if eos.is_some() {
                add(
                    m.field("eos"),
                    format!(
                        "materials[\"{material}\"].eos: a solid's own equation of state is not mapped by this build"
                    ),
                );
            }
            if let Err(e) = solid_model(material, response) {
                add(m.field("response"), format!("bodies[{i}]: {e}"));
            }
        }
    }
    for (i, e) in s.effects.iter().enumerate() {
        let path = root.field("effects").index(i);
        match e {
            Effect::Viscosity(_) => add(
                path,
                format!("effects[{i}]: Viscosity: the Eulerian solver has no viscous stress"),
            ),
            Effect::PlateSubcycling => add(
                path,
                format!(
                    "effects[{i}]: PlateSubcycling: the time loop advances every plate once per \
                     step (coupled and plate-only steps alike), so plates cannot be sub-cycled by \
                     this build; write RotaryInertiaScaling(a) instead to lift the plates' \
                     rotational limit (`hydroram check` prints the limits and the factor that \
                     lifts the rotational one to the membrane one)"
                ),
            ),
            _ => {}
        }
    }
    for (i, p) in s.probes.iter().enumerate() {
        if p.plate().is_none() && s.fluids_in_use().is_empty() {
            add(
                root.field("probes").index(i),
                format!("probes[{i}]: {}: a pressure probe needs a fluid", p.kind()),
            );
        }
    }
    v
}

/// The finite exchange coefficient (kg/(m^3 s)) that stands for the infinite one in a scene
/// with a finite K: between a plate and anything else, and between two solids. A plate is a
/// wall, not a dispersed phase: under a finite K the fluid that follows it across its face
/// into the cell behind it drifts on into the fluid there (a water-air plate test leaked
/// 1.8e-7 of the water with K = 1e10 on the plate, 3.6e-10 with 1e15, as with the infinite
/// exchange); and two bodies under a finite K would pass through each other.
pub const LOCKING_EXCHANGE: f64 = 1e15;

/// The Eulerian solver of the scene's fluids, initialized from the regions, or `None` without
/// fluids.
///
/// `solid_fraction`: per cell, the volume fraction the solids take (empty without solids); the
/// fluids fill the rest in their region proportions (none where the solids fill the cell).
/// `solids`, `plates`: the numbers of solid and plate bodies that will share the cells, in
/// the simulation's order (solids, then plates). A finite exchange couples the fluids with
/// each other and with the solids by the scene's K; every pair with a plate, and two solids,
/// stay locked ([`LOCKING_EXCHANGE`]).
pub fn ice_of(
    s: &Scene,
    grid: &Grid,
    solid_fraction: &[f64],
    solids: usize,
    plates: usize,
) -> Result<Option<IceSolver>, AssemblyError> {
    let fluids = s.fluids_in_use();
    if fluids.is_empty() {
        return Ok(None);
    }
    let thermal = energy_equation(s).is_some();
    let mut mats = Vec::new();
    for name in &fluids {
        let Some(Material::Fluid { eos }) = s.materials.get(name) else {
            return Err(AssemblyError::Setup(format!("fluid '{name}' not found")));
        };
        mats.push(FluidMaterial::new(*name, fluid_eos(name, eos, thermal)?));
    }
    let n = fluids.len();
    // One fluid and no solid: nothing to exchange with.
    let exchange = if n == 1 && solid_fraction.is_empty() {
        MomentumExchange::None
    } else {
        match s.momentum_exchange() {
            None | Some((_, Exchange::Infinite)) => MomentumExchange::Infinite,
            Some((_, Exchange::Finite(k))) => {
                let nf = n;
                let n = nf + solids + plates;
                let mut m = vec![0.0; n * n];
                for a in 0..n {
                    for b in 0..n {
                        if a != b {
                            // a fluid with a fluid or a solid: the scene's drag
                            let drag = (a < nf || b < nf) && a.max(b) < nf + solids;
                            m[a * n + b] = if drag { *k } else { LOCKING_EXCHANGE.max(*k) };
                        }
                    }
                }
                MomentumExchange::Finite(m)
            }
        }
    };
    let mut gravity = [0.0; 3];
    let mut cavitation = None;
    for e in &s.effects {
        match e {
            Effect::Gravity(g) => gravity = *g,
            Effect::Cavitation(pc) => cavitation = Some(Cavitation { pressure: *pc }),
            _ => {}
        }
    }
    let config = IceConfig {
        pressure: match s.numerics.pressure {
            scene::PressureSolve::Explicit => PressureFormulation::Explicit,
            scene::PressureSolve::Implicit => PressureFormulation::implicit(),
        },
        advection: match s.numerics.advection {
            scene::AdvectionOrder::FirstOrder => AdvectionOrder::First,
            scene::AdvectionOrder::SecondOrder => AdvectionOrder::Second,
        },
        exchange,
        gravity,
        thermal,
        cavitation,
        cfl: s.cfl,
        ..IceConfig::default()
    };
    let eos: Vec<Eos> = mats.iter().map(|m| m.eos).collect();
    let mut ice = IceSolver::new(grid, boundaries_of(s), mats, config)
        .map_err(|e| AssemblyError::Setup(format!("Eulerian solver: {e}")))?;

    // The cell state of every region (per fluid: volume fraction, density), computed once.
    let mut painted = Vec::with_capacity(s.regions.len());
    for (i, r) in s.regions.iter().enumerate() {
        painted.push(region_cell(i, r, &fluids, &eos)?);
    }
    // The solver visits the cells in index order.
    let mut cell = 0usize;
    ice.initialize(|x| {
        let k = s
            .regions
            .iter()
            .rposition(|r| inside(&r.shape, x))
            .unwrap_or(0);
        let mut init = painted[k].clone();
        if let Some(&sf) = solid_fraction.get(cell) {
            // what the Lagrangian materials leave, and no trace where they fill the cell:
            // a trace there overfills it, and the solid takes the excess up as a
            // compression (1e-8 of a cell is 1.6 kPa in steel)
            let left = (1.0 - sf).max(0.0);
            for m in &mut init.materials {
                m.volume_fraction *= left;
            }
        }
        cell += 1;
        init
    })
    .map_err(|e| AssemblyError::Setup(format!("initial fluid state: {e}")))?;
    Ok(Some(ice))
}

fn region_cell(
    i: usize,
    r: &Region,
    fluids: &[&str],
    eos: &[Eos],
) -> Result<CellInit, AssemblyError> {
    let fractions = r.fill.fractions();
    let single = matches!(r.fill, Fill::Material(_));
    let mut materials = Vec::with_capacity(fluids.len());
    for (k, name) in fluids.iter().enumerate() {
        let frac = fractions
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, f)| *f)
            .unwrap_or(0.0);
        let density = if eos[k].is_barotropic() {
            0.0
        } else if frac <= 0.0 {
            // Absent here: any admissible state at the region's pressure (its mass is zero).
            density_at(&eos[k], r.pressure, r.temperature).unwrap_or(1.0)
        } else if let (true, Some(rho)) = (single, r.density) {
            rho
        } else {
            density_at(&eos[k], r.pressure, r.temperature).map_err(|e| {
                AssemblyError::Setup(format!(
                    "regions[{i}]: fluid '{name}' at {} Pa and {} K: {e}",
                    r.pressure, r.temperature
                ))
            })?
        };
        materials.push(MaterialInit {
            volume_fraction: frac,
            density,
            velocity: r.velocity,
        });
    }
    Ok(CellInit {
        pressure: r.pressure,
        materials,
    })
}

/// Assembles the simulation of a validated scene.
///
/// # Errors
/// [`AssemblyError::NotSupported`] listing every scene entry this build cannot simulate (before
/// anything is built), or [`AssemblyError::Setup`] when a part rejects its set-up.
pub fn assemble(s: &Scene) -> Result<(Simulation, AssemblyNotes), AssemblyError> {
    let missing = unsupported(s);
    if !missing.is_empty() {
        return Err(AssemblyError::NotSupported(missing));
    }
    let grid = grid_of(s)?;
    let numerics = coupling::Numerics {
        solid_cfl: s.cfl,
        plate_cfl: s.cfl,
        solid_force_at_vertices: s.numerics.solid_force == scene::SolidForce::AtVertices,
        ..coupling::Numerics::default()
    };
    let mut b = SimulationBuilder::new(grid, boundaries_of(s));
    let mut seeded = Vec::new();
    let mut warnings = Vec::new();
    let solids = solids_of(s, &grid, &mut seeded)?;
    let plates = crate::plate_bodies::plates_of(s, &grid, &mut seeded, &mut warnings)?;
    let mut solid_fraction = Vec::new();
    let mut take = |f: Vec<f64>| {
        solid_fraction.resize(f.len(), 0.0);
        for (a, b) in solid_fraction.iter_mut().zip(f) {
            *a = (*a + b).min(1.0);
        }
    };
    for m in &solids {
        take(
            coupling::solid_volume_fractions(&grid, m, numerics.solid_to_cells, None)
                .map_err(|e| AssemblyError::Setup(format!("solid '{}': {e}", m.name)))?,
        );
    }
    if !s.fluids_in_use().is_empty() {
        for p in &plates {
            take(crate::plate_bodies::plate_volume_fractions(
                s, &grid, &p.plate,
            )?);
        }
    }
    if let Some(ice) = ice_of(s, &grid, &solid_fraction, solids.len(), plates.len())? {
        b = b.ice(ice);
    }
    for m in solids {
        b = b.solid(m.name, m.body, m.equilibration.eos);
    }
    let mut plate_of = Vec::new();
    for p in plates {
        plate_of.push((p.body, p.body_name));
        b = b.plate(p.plate.name, p.plate.body, p.plate.equilibration.eos);
    }
    if let Some(g) = s.effects.iter().find_map(|e| match e {
        Effect::Gravity(g) => Some(*g),
        _ => None,
    }) {
        b = b.gravity(g);
    }
    b = b.numerics(numerics);
    let sim = b
        .build()
        .map_err(|e| AssemblyError::Setup(format!("simulation: {e}")))?;
    Ok((
        sim,
        AssemblyNotes {
            energy_equation: energy_equation(s),
            seeded,
            plates: plate_of,
            warnings,
        },
    ))
}

/// The constitutive model of a scene response.
pub fn solid_model(name: &str, r: &scene::Response) -> Result<constitutive::SolidModel, String> {
    use constitutive::SolidModel;
    let m = match *r {
        scene::Response::Elastic { e, nu } => SolidModel::elastic(e, nu),
        scene::Response::J2 {
            e,
            nu,
            yield_stress,
            hardening,
        } => SolidModel::j2(e, nu, yield_stress, hardening),
        scene::Response::JohnsonCook {
            e,
            nu,
            a,
            b,
            n,
            c,
            m,
            t_room,
            t_melt,
            eps_dot0,
        } => SolidModel::johnson_cook(
            e,
            nu,
            constitutive::JohnsonCook {
                a,
                b,
                n,
                c,
                m,
                reference_strain_rate: eps_dot0,
                room_temperature: t_room,
                melt_temperature: t_melt,
            },
        ),
    };
    m.map_err(|e| format!("material '{name}': {e}"))
}

fn geometry_solid(shape: &scene::SolidShape) -> Option<geometry::Solid> {
    Some(match *shape {
        scene::SolidShape::Box { lower, upper } => geometry::Solid::Box { lower, upper },
        scene::SolidShape::Sphere { center, radius } => geometry::Solid::Sphere {
            centre: center,
            radius,
        },
        scene::SolidShape::Cylinder {
            base,
            axis,
            radius,
            length,
        } => geometry::Solid::Cylinder {
            base,
            axis,
            radius,
            length,
        },
        scene::SolidShape::Projectile {
            nose_at,
            heading,
            radius,
            length,
            ref nose,
        } => {
            let n = (heading[0] * heading[0] + heading[1] * heading[1] + heading[2] * heading[2])
                .sqrt();
            let d = [heading[0] / n, heading[1] / n, heading[2] / n];
            geometry::Solid::Projectile {
                tail: [
                    nose_at[0] - length * d[0],
                    nose_at[1] - length * d[1],
                    nose_at[2] - length * d[2],
                ],
                direction: d,
                radius,
                length,
                nose: match *nose {
                    scene::Nose::Flat => geometry::Nose::Flat,
                    scene::Nose::Ogive { length } => geometry::Nose::Ogive { length },
                },
            }
        }
        scene::SolidShape::Mesh { .. } => return None,
    })
}

/// The closed surface of a mesh solid, read and converted to metres.
fn mesh_surface(s: &Scene, file: &std::path::Path) -> Result<geometry::ClosedSurface, String> {
    let mesh = geometry::read_surface_mesh(file).map_err(|e| e.to_string())?;
    let mesh = mesh
        .scaled(s.units.length.metres())
        .map_err(|e| e.to_string())?;
    geometry::ClosedSurface::new(&mesh).map_err(|e| e.to_string())
}

/// The symmetry planes of the domain: one per Symmetry face, keeping the inside.
pub fn symmetry_planes(s: &Scene) -> Vec<geometry::SymmetryPlane> {
    let b = boundaries_of(s);
    let mut v = Vec::new();
    for a in 0..3 {
        if b.lower[a] == BoundaryKind::Symmetry {
            v.push(geometry::SymmetryPlane::keep_above(a, s.grid.lower[a]));
        }
        if b.upper[a] == BoundaryKind::Symmetry {
            v.push(geometry::SymmetryPlane::keep_below(a, s.grid.upper[a]));
        }
    }
    v
}

/// The solid bodies of the scene as coupling materials. Bodies of the same material share
/// one body (one velocity field, the single-field MPM of Sulsky, Chen & Schreyer 1994, in
/// which bodies meet through the common grid); bodies of different materials are separate
/// coupling materials.
pub fn solids_of(
    s: &Scene,
    grid: &Grid,
    seeded: &mut Vec<(String, usize)>,
) -> Result<Vec<coupling::SolidMaterial>, AssemblyError> {
    use mpm::{SolidSettings, VertexConstraints};
    let mut by_material: Vec<(String, Vec<String>, mpm::SolidPoints, usize)> = Vec::new();
    let lattice = geometry::CellLattice {
        origin: s.grid.lower,
        spacing: grid.spacing(),
    };
    let planes = symmetry_planes(s);
    for (i, b) in s.bodies.iter().enumerate() {
        let scene::Body::Solid {
            material,
            shape,
            velocity,
            points_per_cell,
            ..
        } = b
        else {
            continue;
        };
        let Some(Material::Solid { density, .. }) = s.materials.get(material) else {
            return Err(AssemblyError::Setup(format!(
                "bodies[{i}]: solid material '{material}' not found"
            )));
        };
        let opts = geometry::SolidSeedOptions {
            points_per_cell: *points_per_cell,
            ..Default::default()
        };
        let seeding_error =
            |e: geometry::MeshError| AssemblyError::Setup(format!("bodies[{i}]: seeding: {e}"));
        let pts = match (geometry_solid(shape), shape) {
            (Some(prim), _) => geometry::seed_solid(
                geometry::SolidBody::Primitive(&prim),
                &lattice,
                &opts,
                *density,
            )
            .map_err(seeding_error)?,
            (None, scene::SolidShape::Mesh { file }) => {
                let surface = mesh_surface(s, file).map_err(|e| {
                    AssemblyError::Setup(format!("bodies[{i}]: {}: {e}", file.display()))
                })?;
                geometry::seed_solid(
                    geometry::SolidBody::Surface(&surface),
                    &lattice,
                    &opts,
                    *density,
                )
                .map_err(seeding_error)?
            }
            (None, other) => {
                return Err(AssemblyError::Setup(format!(
                    "bodies[{i}]: {} solids are not seeded by this build",
                    other.name()
                )));
            }
        };

        let pts = geometry::clip_solid_points(&pts, &planes, 1e-9 * grid.spacing()[0]);
        let label = format!("bodies[{i}]: Solid {:?}", b.name());
        seeded.push((label, pts.len()));
        let entry = match by_material.iter().position(|(m, ..)| m == material) {
            Some(k) => k,
            None => {
                by_material.push((
                    material.clone(),
                    Vec::new(),
                    mpm::SolidPoints::new(),
                    *points_per_cell,
                ));
                by_material.len() - 1
            }
        };
        let (_, names, mp, _) = &mut by_material[entry];
        names.push(b.name().to_string());
        for p in 0..pts.len() {
            mp.mass.push(pts.masses[p]);
            mp.volume.push(pts.volumes[p]);
            mp.position.push(pts.positions[p]);
            mp.velocity.push(*velocity);
            // In a fluid the solid starts in equilibrium with it: stress -p I at the region
            // pressure around the point (zero without fluid).
            let p0 = if s.fluids_in_use().is_empty() {
                0.0
            } else {
                region_pressure_at(s, pts.positions[p])
            };
            mp.stress.push([-p0, -p0, -p0, 0.0, 0.0, 0.0]);
            mp.deformation_gradient
                .push([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
            mp.history.push(Default::default());
            mp.internal_energy.push(0.0);
        }
    }
    // Walls and symmetry planes hold the normal vertex velocity; outflow faces leave it free.
    let faces = crate::plate_bodies::domain_faces(s, grid);
    let mut out = Vec::new();
    for (material, names, pts, ppc) in by_material {
        let Some(Material::Solid {
            density, response, ..
        }) = s.materials.get(&material)
        else {
            continue;
        };
        let mut model = solid_model(&material, response).map_err(AssemblyError::Setup)?;
        // Failure only where the scene switches it on with the `Failure` effect.
        if s.effect_index("Failure").is_some()
            && let Some(scene::FailureModel::Softening { strain, over }) =
                s.materials.get(&material).and_then(Material::failure)
        {
            model = constitutive::Softening::new(*strain, *over)
                .and_then(|f| model.with_failure(f))
                .map_err(|e| {
                    AssemblyError::Setup(format!("material '{material}': failure: {e}"))
                })?;
        }
        let eos = model
            .solid_eos(*density, 0.0)
            .map_err(|e| AssemblyError::Setup(format!("material '{material}': {e}")))?;
        let settings = SolidSettings {
            flip_fraction: s.numerics.flip_blend,
            points_per_cell: [ppc; 3],
            // no response, output or probe of a scene reads the deformation gradient
            track_deformation_gradient: false,
            ..SolidSettings::default()
        };
        let body = mpm::SolidBody::new(
            grid,
            pts,
            model,
            *density,
            settings,
            VertexConstraints::from_faces(grid, &faces),
        )
        .map_err(|e| AssemblyError::Setup(format!("solid '{}': {e}", names.join("+"))))?;
        out.push(coupling::SolidMaterial {
            name: names.join("+"),
            body,
            equilibration: coupling::SolidInEquilibration::new(eos),
        });
    }
    Ok(out)
}
