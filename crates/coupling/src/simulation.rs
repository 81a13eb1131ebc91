//! The simulation: the Eulerian solver, the solid and plate bodies, the stage plan, the time
//! loop with its retries, and the conservation ledger. Built with [`SimulationBuilder`] from
//! plain parts (grid, boundaries, an [`ice::IceSolver`], [`mpm`] bodies, gravity, numerics);
//! it knows nothing of the scene format.
//!
//! The coupled step (METHOD section 5) per Lagrangian material:
//! 1. the cell pressure of the last step is averaged to the vertices and interpolated to the
//!    points (S1); the body deposits mass, volume, momentum and the internal force of
//!    `sigma + p I` on its vertices (steps 1 and 3); the vertex sums go to the cells with the
//!    shares `1/n_cells(v)` ([`crate::lagrangian_to_cells`]); the solid's mean stress pressure
//!    and EOS give its cell volume and reference pressure ([`crate::solid_in_equilibration`]);
//! 2. to 4. and 7.: the Eulerian step with the Lagrangian materials as cell materials
//!    (equilibration, face velocities, pressure change, pressure force, stress acceleration,
//!    gravity, implicit exchange, advection: [`ice::IceSolver::step`]);
//! 5. the per-cell velocity changes to the vertices (mean over the cells holding the
//!    material, [`crate::cells_to_points`]) and to the points (FLIP), positions moved;
//! 6. the stress update at the points (the body's USL update with the Dienes rotation).
//!
//! The pressure in `sigma + p I` is the cell pressure at the end of the previous step (the
//! seed's explicit form; Uintah interpolates the current step's pressure because its tasks
//! interleave the two solvers, which the ice crate's single step call does not allow).

use constitutive::{SolidEos, SolidModel};
use grid::{Boundaries, Grid, cell_to_vertex_average};
use ice::{IceSolver, LagrangianMaterial, PressureFormulation};
use mpm::plate_body::PlateBody;
use mpm::{MpmError, SolidBody};
use tracing::info_span;

use crate::cells_to_points::cell_change_to_vertices;
use crate::conservation::{ConservationLedger, Totals};
use crate::constraint_impulse;
use crate::error::CouplingError;
use crate::lagrangian_to_cells::{
    CellSums, VertexShare, deposit_point_domains_to_cells, interpolate_vertex_scalar_to_points,
    vertex_sums_to_cells,
};
use crate::plate_wall_faces::plate_wall_faces;
use crate::retry_start::RetryStart;
use crate::solid_face_flux::{PointToCellRule, add_face_volume_fluxes};
use crate::solid_in_equilibration::{
    SolidInEquilibration, mass_weighted_cell_mean, mean_stress_pressure,
};
use crate::solid_slip::solid_slip_normals;
use crate::stage_plan::{PlanInputs, StagePlan, StepKind};
use crate::time_step_control::{StageLimit, TimeStepChoice, TimeStepControl};

/// A solid body with its name and its volumetric response in the equilibration.
#[derive(Debug, Clone)]
pub struct SolidMaterial {
    /// Name (diagnostics).
    pub name: String,
    /// The body.
    pub body: SolidBody<SolidModel>,
    /// Its EOS in the equilibration.
    pub equilibration: SolidInEquilibration,
}

/// A plate body with its name and its volumetric response in the equilibration.
#[derive(Debug, Clone)]
pub struct PlateMaterial {
    /// Name (diagnostics).
    pub name: String,
    /// The body.
    pub body: PlateBody<SolidModel>,
    /// Its EOS in the equilibration.
    pub equilibration: SolidInEquilibration,
}

/// Numerical choices of the coupled loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Numerics {
    /// Time-step policy.
    pub time_step: TimeStepControl,
    /// Courant number of the solid wave-speed limit.
    pub solid_cfl: f64,
    /// Safety factor on the plates' explicit limits (membrane and rotation).
    pub plate_cfl: f64,
    /// How solid points reach the cells (METHOD step 1).
    pub solid_to_cells: SolidToCells,
    /// Plates close the cell faces their mid-surfaces cross to the fluids
    /// ([`crate::plate_wall_faces`]): fluid crosses them only at the plate's velocity, so
    /// it does not leak through the plate. `false` is the seed's plain mixture cells.
    pub plate_walls: bool,
    /// Fluids slip freely along the surfaces of solid bodies (not plates) under the infinite
    /// exchange ([`crate::solid_slip`]): they share only the normal velocity component with
    /// the solid. `false` is the seed's exchange, locked in every component.
    pub solid_slip: bool,
    /// A solid's internal force acts on its own vertices, and the cells hand back only the
    /// rest of their change (pressure force, gravity, exchange), as Uintah's MPMICE splits
    /// it (the default). `false` is the seed's: the whole cell change, the stress
    /// acceleration included, goes back to the vertices by the mean of the cells around
    /// each. The seed's way smooths the force while the points' rate of deformation is not
    /// smoothed, and the two no longer pair: a steel cylinder driven through water onto a
    /// wall stores more energy than it loses (the ledger shows up to 8.1e3 J created of
    /// 9.4e3 J). The vertex way pairs them (MPM's own discrete work identity). It does not
    /// share the force on a vertex that a body barely reaches with the fluid of its cells
    /// (the exchange acts on cell means): the lone points at the rim of a projectile one cell
    /// in radius (the finer wing-tank preset) ring with pure FLIP from 0.3 ms, and again with
    /// a 5% PIC share once the crushed projectile lies on the domain's floor; that preset
    /// sets a 20% PIC share.
    pub solid_force_at_vertices: bool,
}

/// How a solid's mass, volume and momentum reach the cells (METHOD step 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolidToCells {
    /// The seed's two-part transfer: point -> vertex (S1), vertex -> cell (shares 1/n).
    #[default]
    ShapeFunctions,
    /// Exact overlap of each point's domain (half the seeding spacing per axis) with the
    /// cells ([`crate::lagrangian_to_cells::deposit_point_domains_to_cells`]): a tiled body
    /// gets its geometric volume fraction with a sharp face. The stress acceleration is
    /// still the S1 vertex force over the S1 cell mass.
    PointDomains,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics {
            time_step: TimeStepControl::default(),
            solid_cfl: 0.4,
            plate_cfl: 0.4,
            solid_to_cells: SolidToCells::ShapeFunctions,
            plate_walls: true,
            solid_slip: true,
            solid_force_at_vertices: true,
        }
    }
}

/// Assembles a [`Simulation`] from plain parts.
#[derive(Debug, Clone)]
pub struct SimulationBuilder {
    grid: Grid,
    boundaries: Boundaries,
    ice: Option<IceSolver>,
    solids: Vec<SolidMaterial>,
    plates: Vec<PlateMaterial>,
    gravity: Option<[f64; 3]>,
    numerics: Numerics,
}

impl SimulationBuilder {
    /// An empty simulation on `grid` with `boundaries`.
    pub fn new(grid: Grid, boundaries: Boundaries) -> SimulationBuilder {
        SimulationBuilder {
            grid,
            boundaries,
            ice: None,
            solids: Vec::new(),
            plates: Vec::new(),
            gravity: None,
            numerics: Numerics::default(),
        }
    }

    /// The Eulerian materials and their solver (initialized).
    pub fn ice(mut self, solver: IceSolver) -> Self {
        self.ice = Some(solver);
        self
    }

    /// A solid body, with the EOS its volume follows in the equilibration.
    pub fn solid(
        mut self,
        name: impl Into<String>,
        body: SolidBody<SolidModel>,
        eos: SolidEos,
    ) -> Self {
        self.solids.push(SolidMaterial {
            name: name.into(),
            body,
            equilibration: SolidInEquilibration::new(eos),
        });
        self
    }

    /// A plate body, with the EOS its volume follows in the equilibration.
    pub fn plate(
        mut self,
        name: impl Into<String>,
        body: PlateBody<SolidModel>,
        eos: SolidEos,
    ) -> Self {
        self.plates.push(PlateMaterial {
            name: name.into(),
            body,
            equilibration: SolidInEquilibration::new(eos),
        });
        self
    }

    /// Gravity (m/s^2). With an Eulerian solver it must equal the solver's own gravity.
    pub fn gravity(mut self, g: [f64; 3]) -> Self {
        self.gravity = Some(g);
        self
    }

    /// Numerical choices.
    pub fn numerics(mut self, n: Numerics) -> Self {
        self.numerics = n;
        self
    }

    /// Checks the parts and builds the simulation with its stage plan.
    ///
    /// # Errors
    /// [`CouplingError::Setup`] for an empty simulation, mismatched grids, a gravity that
    /// differs from the Eulerian solver's, bad numerics.
    pub fn build(self) -> Result<Simulation, CouplingError> {
        self.numerics.time_step.validate()?;
        for (what, v) in [
            ("solid_cfl", self.numerics.solid_cfl),
            ("plate_cfl", self.numerics.plate_cfl),
        ] {
            if !(v > 0.0 && v <= 1.0) {
                return Err(CouplingError::Setup(format!(
                    "{what} must be in (0, 1], got {v}"
                )));
            }
        }
        let gravity = match (&self.ice, self.gravity) {
            (Some(ice), Some(g)) if ice.config().gravity != g => {
                return Err(CouplingError::Setup(format!(
                    "gravity {g:?} differs from the Eulerian solver's {:?}",
                    ice.config().gravity
                )));
            }
            (Some(ice), _) => ice.config().gravity,
            (None, g) => g.unwrap_or([0.0; 3]),
        };
        let n = self.grid.num_cells();
        if let Some(ice) = &self.ice
            && (ice.layout().cells() != self.grid.cells()
                || ice.layout().spacing() != self.grid.spacing())
        {
            return Err(CouplingError::Setup(
                "the Eulerian solver is on another grid".into(),
            ));
        }
        for s in &self.solids {
            if s.body.grid() != &self.grid {
                return Err(CouplingError::Setup(format!(
                    "solid '{}' is on another grid",
                    s.name
                )));
            }
        }
        for p in &self.plates {
            if p.body.field.sums.len() != self.grid.num_vertices() {
                return Err(CouplingError::Setup(format!(
                    "plate '{}' is on another grid",
                    p.name
                )));
            }
        }
        let plan = StagePlan::new(&PlanInputs {
            fluids: self
                .ice
                .as_ref()
                .map(|i| i.materials().iter().map(|m| m.name.clone()).collect())
                .unwrap_or_default(),
            solids: self.solids.iter().map(|s| s.name.clone()).collect(),
            plates: self.plates.iter().map(|p| p.name.clone()).collect(),
            ice_options: self
                .ice
                .as_ref()
                .map(|i| {
                    let c = i.config();
                    format!(
                        "{:?} pressure, {:?} advection, {:?} exchange, thermal {}, cavitation {:?}",
                        c.pressure, c.advection, c.exchange, c.thermal, c.cavitation
                    )
                })
                .unwrap_or_default(),
            gravity: gravity != [0.0; 3],
        })
        .ok_or_else(|| CouplingError::Setup("the simulation holds no material".into()))?;
        let mut lagrangian = Vec::new();
        for s in &self.solids {
            lagrangian.push(LagrangianMaterial::new(
                s.name.clone(),
                s.equilibration.bulk_modulus()?,
                n,
            ));
        }
        for p in &self.plates {
            lagrangian.push(LagrangianMaterial::new(
                p.name.clone(),
                p.equilibration.bulk_modulus()?,
                n,
            ));
        }
        let mut sim = Simulation {
            share: VertexShare::new(&self.grid),
            stage_seconds: StageSeconds::default(),
            grid: self.grid,
            boundaries: self.boundaries,
            ice: self.ice,
            solids: self.solids,
            plates: self.plates,
            gravity,
            numerics: self.numerics,
            plan,
            time: 0.0,
            steps: 0,
            cap: None,
            retries: 0,
            lagrangian,
            ledger: ConservationLedger::default(),
            boundary_impulse_recorded: [0.0; 3],
            outflow_recorded: ice::BoundaryOutflow::default(),
            step_constraint_impulse: [0.0; 3],
            last: None,
            scratch: Scratch::default(),
            retry_start: RetryStart::default(),
        };
        // Without bodies, a retried step puts the Eulerian state back from the start the
        // solver keeps (no copy of the state per step; `crate::retry_start`).
        let bodies = !(sim.solids.is_empty() && sim.plates.is_empty());
        if let Some(ice) = &mut sim.ice {
            ice.keep_step_start(sim.numerics.time_step.max_retries > 0 && !bodies);
        }
        sim.ledger = ConservationLedger::new(sim.totals());
        sim.boundary_impulse_recorded = sim.ice_boundary_impulse();
        sim.outflow_recorded = sim.ice_outflow();
        Ok(sim)
    }
}

#[derive(Debug, Clone, Default)]
struct Scratch {
    /// Per solid body, then per plate body: its points' positions and volumes at the start
    /// of the step.
    start_positions: Vec<Vec<[f64; 3]>>,
    start_volumes: Vec<Vec<f64>>,
    vertex_pressure: Vec<f64>,
    point_pressure: Vec<f64>,
    cell_sums: CellSums,
    solid_pressure: Vec<f64>,
    dv: Vec<[f64; 3]>,
    dv_cells: Vec<[f64; 3]>,
}

/// What one accepted step did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSummary {
    /// The step taken (s).
    pub dt: f64,
    /// What limited it.
    pub limited_by: String,
    /// Failed attempts before it was accepted.
    pub retries: usize,
    /// Every active stage's limit at the start of the step.
    pub limits: Vec<StageLimit>,
}

/// Why the checkpoint hook is called.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckpointReason {
    /// The run stops after a step that failed every retry; the state is the last good one.
    Failure,
}

/// The assembled simulation.
///
/// The materials are public for reading. A state changed from outside between steps (other
/// than by a restart, which ends with [`Simulation::restore_counters`]) must be announced
/// with [`Simulation::state_replaced`]: a failed step's retries start from a copy of an
/// earlier state ([`crate::retry_start`]).
#[derive(Debug, Clone)]
pub struct Simulation {
    grid: Grid,
    boundaries: Boundaries,
    /// The Eulerian solver, if the scene has Eulerian materials.
    pub ice: Option<IceSolver>,
    /// Solid bodies.
    pub solids: Vec<SolidMaterial>,
    /// Plate bodies.
    pub plates: Vec<PlateMaterial>,
    gravity: [f64; 3],
    numerics: Numerics,
    plan: StagePlan,
    time: f64,
    steps: usize,
    cap: Option<f64>,
    retries: usize,
    lagrangian: Vec<LagrangianMaterial>,
    /// What the steps recorded; its `current` totals leave the barotropic fluids' stored
    /// energy at 0 ([`Simulation::ledger`] fills them in).
    ledger: ConservationLedger,
    /// The Eulerian solver's accumulated boundary impulse when the ledger last recorded it.
    boundary_impulse_recorded: [f64; 3],
    outflow_recorded: ice::BoundaryOutflow,
    /// Momentum the vertex constraints of solids and plates took in the step being taken.
    step_constraint_impulse: [f64; 3],
    last: Option<StepSummary>,
    scratch: Scratch,
    share: VertexShare,
    /// Wall-clock seconds spent in each stage of the step (accepted and failed attempts).
    stage_seconds: StageSeconds,
    /// Where a failed step's retries start from ([`crate::retry_start`]).
    retry_start: RetryStart,
}

/// Wall-clock seconds per stage of the step, in the order the stages first ran.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StageSeconds {
    /// `(stage, seconds)`.
    pub entries: Vec<(&'static str, f64)>,
}

impl StageSeconds {
    fn add(&mut self, stage: &'static str, since: std::time::Instant) {
        let dt = since.elapsed().as_secs_f64();
        match self.entries.iter_mut().find(|e| e.0 == stage) {
            Some(e) => e.1 += dt,
            None => self.entries.push((stage, dt)),
        }
    }

    /// Total over the stages.
    pub fn total(&self) -> f64 {
        self.entries.iter().map(|e| e.1).sum()
    }
}

/// The loop's own state besides the materials: what a restart restores with
/// [`Simulation::restore_counters`] after putting back the Eulerian state, the points and the
/// ledger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunCounters {
    /// Simulated time (s).
    pub time: f64,
    /// Steps accepted.
    pub steps: usize,
    /// Failed attempts so far.
    pub retries: usize,
    /// The time-step cap left by the last retry (relaxed step by step), if any.
    pub dt_cap: Option<f64>,
}

impl Simulation {
    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The domain boundaries.
    pub fn boundaries(&self) -> &Boundaries {
        &self.boundaries
    }

    /// The stage plan.
    pub fn plan(&self) -> &StagePlan {
        &self.plan
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps accepted.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Failed attempts so far (all steps).
    pub fn retries(&self) -> usize {
        self.retries
    }

    /// Gravity.
    pub fn gravity(&self) -> [f64; 3] {
        self.gravity
    }

    /// The conservation ledger, its current totals those of the state now.
    ///
    /// The step records what the ledger accumulates (mass, momentum and the sources); the
    /// compression energy the barotropic fluids store is summed only here, when the ledger is
    /// read, not at every step.
    pub fn ledger(&self) -> ConservationLedger {
        let mut l = self.ledger.clone();
        l.current = self.totals();
        l
    }

    /// Wall-clock time spent per stage so far (the time-step estimate, the Eulerian step, the
    /// transfers and point updates).
    pub fn stage_seconds(&self) -> &StageSeconds {
        &self.stage_seconds
    }

    /// The loop's counters, for a checkpoint.
    pub fn counters(&self) -> RunCounters {
        RunCounters {
            time: self.time,
            steps: self.steps,
            retries: self.retries,
            dt_cap: self.cap,
        }
    }

    /// Restart: sets the loop's counters and the ledger of a checkpoint. Call it after the
    /// Eulerian state (`ice.state`, `ice.boundary_impulse`) and the points have been put back
    /// into a simulation assembled from the same scene; the next step then continues the run
    /// as if it had not been interrupted (the same numbers, bit for bit).
    pub fn restore_counters(&mut self, counters: RunCounters, ledger: ConservationLedger) {
        self.time = counters.time;
        self.steps = counters.steps;
        self.retries = counters.retries;
        self.cap = counters.dt_cap;
        self.ledger = ledger;
        self.state_replaced();
        self.boundary_impulse_recorded = self
            .ice
            .as_ref()
            .map(|ice| ice.boundary_impulse)
            .unwrap_or_default();
        self.outflow_recorded = self.ice_outflow();
        self.last = None;
    }

    /// Announces that the materials' state was changed from outside since the last step:
    /// the copy a failed step's retries would start from is dropped (the next step takes a
    /// new one).
    pub fn state_replaced(&mut self) {
        if let Some(ice) = &mut self.ice {
            ice.commit_step();
        }
        self.retry_start.invalidate();
    }

    /// The last accepted step.
    pub fn last_step(&self) -> Option<&StepSummary> {
        self.last.as_ref()
    }

    /// The coupling view of Lagrangian material `q` (solids first, then plates) as handed to
    /// the Eulerian step in the last coupled step: cell mass, volume, pressure, momentum,
    /// stress acceleration, and the velocity and volume changes it got back.
    pub fn lagrangian_cells(&self, q: usize) -> Option<&LagrangianMaterial> {
        self.lagrangian.get(q)
    }

    /// Totals over every material.
    pub fn totals(&self) -> Totals {
        self.totals_by_component()
            .iter()
            .fold(Totals::default(), |t, (_, c)| t.plus(c))
    }

    /// The totals of each component: `"fluids"` (every Eulerian material) when there are
    /// any, then each solid and each plate under its name, in that order.
    pub fn totals_by_component(&self) -> Vec<(String, Totals)> {
        self.components(true)
    }

    /// [`Simulation::totals_by_component`]; without `stored_energy` the barotropic fluids'
    /// compression energy is left at 0 (it is finite by construction, and the finiteness check
    /// after each step need not pay for it).
    fn components(&self, stored_energy: bool) -> Vec<(String, Totals)> {
        let mut out = Vec::with_capacity(1 + self.solids.len() + self.plates.len());
        if let Some(ice) = &self.ice {
            let mut e = crate::conservation::eulerian_totals(ice);
            if stored_energy && ice.state.energy.is_empty() {
                // barotropic fluids: the compression energy their EOS stores
                e.internal_energy = crate::conservation::barotropic_fluid_energy(ice).energy;
            }
            out.push(("fluids".to_string(), e));
        }
        for s in &self.solids {
            out.push((
                s.name.clone(),
                crate::conservation::solid_totals(&s.body.points),
            ));
        }
        for q in &self.plates {
            let p = &q.body.points;
            out.push((
                q.name.clone(),
                Totals {
                    mass: p.mass.iter().sum(),
                    momentum: p.momentum(),
                    kinetic_energy: q.body.kinetic_energy(),
                    internal_energy: p.internal_energy.iter().sum(),
                },
            ));
        }
        out
    }

    /// The impulse the domain boundaries have given the Eulerian materials so far (zero
    /// without them).
    fn ice_boundary_impulse(&self) -> [f64; 3] {
        self.ice
            .as_ref()
            .map_or([0.0; 3], |ice| ice.boundary_impulse)
    }

    /// What has left the domain through its open faces so far (zero without an Eulerian
    /// solver).
    fn ice_outflow(&self) -> ice::BoundaryOutflow {
        self.ice
            .as_ref()
            .map_or_else(Default::default, |ice| ice.boundary_outflow)
    }

    /// Every active stage's stability limit.
    ///
    /// # Errors
    /// The Eulerian solver's (its limits equilibrate the current state).
    pub fn stage_limits(&mut self) -> Result<Vec<StageLimit>, CouplingError> {
        let mut out = Vec::new();
        if let Some(ice) = &mut self.ice {
            let what = match ice.config().pressure {
                PressureFormulation::Explicit => "ice (acoustic CFL)",
                PressureFormulation::Implicit { .. } => "ice (advective CFL)",
            };
            let dt = if self.solids.is_empty() && self.plates.is_empty() {
                ice.stable_dt()?
            } else {
                coupled_ice_limit(ice, &self.lagrangian)?
            };
            out.push(StageLimit {
                stage: what.into(),
                dt,
            });
        }
        for s in &self.solids {
            out.push(StageLimit {
                stage: format!("solid '{}' (wave speed)", s.name),
                dt: s.body.stable_time_step(self.numerics.solid_cfl),
            });
        }
        for p in &self.plates {
            let t = p.body.time_steps();
            let (dt, what) = if t.rotational < t.membrane {
                (t.rotational, "rotation")
            } else {
                (t.membrane, "membrane wave speed")
            };
            out.push(StageLimit {
                stage: format!("plate '{}' ({what})", p.name),
                dt: self.numerics.plate_cfl * dt,
            });
        }
        Ok(out)
    }

    /// Back to the state before the failing step ([`crate::retry_start`]): the Eulerian
    /// solver undoes its step in a scene without bodies; otherwise the copy is put back and
    /// the steps accepted since it are taken again (then the state reached is copied).
    ///
    /// # Errors
    /// [`CouplingError::RetryReplay`] when a step taken again fails (it did not before: the
    /// step would not be a function of the state and `dt`).
    fn back_to_step_start(&mut self) -> Result<(), CouplingError> {
        if self.solids.is_empty() && self.plates.is_empty() {
            if let Some(ice) = &mut self.ice {
                ice.undo_step();
            }
            return Ok(());
        }
        let mut start = std::mem::take(&mut self.retry_start);
        let mut result = Ok(());
        if let Some(steps) = start.put_back(self.ice.as_mut(), &mut self.solids, &mut self.plates) {
            let replayed = !steps.is_empty();
            for &dt in steps {
                if let Err(e) = self.advance(dt) {
                    result = Err(CouplingError::RetryReplay {
                        dt,
                        last: Box::new(e),
                    });
                    break;
                }
            }
            if result.is_ok() && replayed {
                start.copy(self.ice.as_ref(), &self.solids, &self.plates);
            }
        }
        self.retry_start = start;
        result
    }

    /// One accepted step towards `t_end`: the step from the stage limits, retried at smaller
    /// steps when it fails (equilibration failure, a point leaving the grid, NaN), at most
    /// `max_retries` times.
    ///
    /// # Errors
    /// [`CouplingError::StepFailed`] with the last failure (which names the cell or point and
    /// its state) once the retries are used up; the state is then the one before the step.
    pub fn step_towards(&mut self, t_end: f64) -> Result<&StepSummary, CouplingError> {
        let control = self.numerics.time_step;
        let bodies = !(self.solids.is_empty() && self.plates.is_empty());
        let copies = control.max_retries > 0 && bodies;
        if control.max_retries > 0 && !bodies {
            // (also when the Eulerian solver was replaced from outside since the last step)
            if let Some(ice) = &mut self.ice {
                ice.keep_step_start(true);
            }
        }
        if copies {
            self.retry_start.refresh(
                control.retry_copy_every,
                self.ice.as_ref(),
                &self.solids,
                &self.plates,
            );
        }
        let mut attempts = 0;
        let mut cap = self.cap;
        loop {
            let t0 = std::time::Instant::now();
            let limits = self.stage_limits()?;
            self.stage_seconds.add("time-step estimate", t0);
            let choice = match control.choose(&limits, cap, t_end - self.time) {
                Err(CouplingError::TimeStepTooSmall { dt, min, stage }) => {
                    // name the cell that limits the Eulerian step and its state
                    let stage = match &self.ice {
                        Some(ice) if stage.starts_with("ice") && !self.lagrangian.is_empty() => {
                            format!("{stage}; {}", describe_ice_limit(ice, &self.lagrangian))
                        }
                        _ => stage,
                    };
                    return Err(CouplingError::TimeStepTooSmall { dt, min, stage });
                }
                other => other?,
            };
            let result = self.advance(choice.dt).and_then(|()| self.check_finite());
            match result {
                Ok(totals) => {
                    let stable = limits.iter().map(|l| l.dt).fold(control.dt_max, f64::min);
                    self.cap = control.relax(cap, choice.dt, stable);
                    if copies {
                        self.retry_start.accepted(choice.dt);
                    }
                    self.accept(choice, attempts, limits, totals);
                    return Ok(self.last.as_ref().expect("set by accept"));
                }
                Err(e) => {
                    attempts += 1;
                    self.retries += 1;
                    tracing::warn!(step = self.steps, dt = choice.dt, "step failed: {e}");
                    if control.max_retries > 0 {
                        self.back_to_step_start()?;
                    }
                    if attempts > control.max_retries {
                        return Err(CouplingError::StepFailed {
                            step: self.steps,
                            time: self.time,
                            attempts,
                            dt: choice.dt,
                            last: Box::new(e),
                        });
                    }
                    cap = Some(choice.dt * control.retry_factor);
                }
            }
        }
    }

    /// Books an accepted step that led to `totals` (without the barotropic stored energy).
    fn accept(
        &mut self,
        choice: TimeStepChoice,
        retries: usize,
        limits: Vec<StageLimit>,
        totals: Totals,
    ) {
        self.time += choice.dt;
        self.steps += 1;
        if let Some(ice) = &mut self.ice {
            ice.commit_step();
        }
        let total = self.ice_boundary_impulse();
        let step: [f64; 3] = std::array::from_fn(|a| total[a] - self.boundary_impulse_recorded[a]);
        self.boundary_impulse_recorded = total;
        let now = self.ice_outflow();
        let was = self.outflow_recorded;
        let outflow = ice::BoundaryOutflow {
            mass: now.mass - was.mass,
            momentum: std::array::from_fn(|a| now.momentum[a] - was.momentum[a]),
            energy: now.energy - was.energy,
        };
        self.outflow_recorded = now;
        if let Some(ice) = &self.ice {
            self.ledger.energy_floor = ice.energy_floor_added;
        }
        self.ledger.record(
            choice.dt,
            self.gravity,
            step,
            self.step_constraint_impulse,
            outflow,
            totals,
        );
        self.last = Some(StepSummary {
            dt: choice.dt,
            limited_by: choice.limited_by,
            retries,
            limits,
        });
    }

    /// Runs until `t_end`. When a step fails every retry, `checkpoint` is called with the
    /// last good state before the error is returned.
    ///
    /// # Errors
    /// As [`Simulation::step_towards`]; [`CouplingError::Checkpoint`] if the hook fails.
    pub fn run_until(
        &mut self,
        t_end: f64,
        mut checkpoint: impl FnMut(CheckpointReason, &Simulation) -> Result<(), String>,
    ) -> Result<usize, CouplingError> {
        let mut n = 0;
        while self.time < t_end * (1.0 - 1e-12) {
            if let Err(e) = self.step_towards(t_end) {
                // (after a failed replay the state is not one the run passed through)
                if !matches!(e, CouplingError::RetryReplay { .. }) {
                    checkpoint(CheckpointReason::Failure, self)
                        .map_err(CouplingError::Checkpoint)?;
                }
                return Err(e);
            }
            n += 1;
        }
        Ok(n)
    }

    /// Advances every stage by `dt` (no retry, no bookkeeping).
    ///
    /// # Errors
    /// The failing stage's error.
    pub fn advance(&mut self, dt: f64) -> Result<(), CouplingError> {
        self.step_constraint_impulse = [0.0; 3];
        match self.plan.kind {
            StepKind::FluidOnly => {
                let _s = info_span!("ice step").entered();
                let t0 = std::time::Instant::now();
                if let Some(ice) = &mut self.ice {
                    ice.step(dt, &mut [])?;
                }
                self.stage_seconds.add("Eulerian step", t0);
                Ok(())
            }
            StepKind::LagrangianOnly => {
                let g = self.gravity;
                let t0 = std::time::Instant::now();
                if self.solids.len() > 1 {
                    // several bodies (one per material): contact where they approach
                    // (Bardenhagen et al. 2000, `mpm::contact`), free to separate
                    let _s = info_span!("mpm solid step in contact").entered();
                    let names: Vec<&str> = self.solids.iter().map(|s| s.name.as_str()).collect();
                    let names = names.join("', '");
                    let mut bodies: Vec<&mut SolidBody<SolidModel>> =
                        self.solids.iter_mut().map(|s| &mut s.body).collect();
                    mpm::contact::step_in_contact(&mut bodies, dt, g)
                        .map_err(|e| mpm_error(&format!("one of '{names}' in contact"), e))?;
                } else {
                    // `SolidBody::step` phase by phase, to book what the constraints took
                    for s in &mut self.solids {
                        let _s = info_span!("mpm solid step").entered();
                        let err = |e| mpm_error(&s.name, e);
                        s.body.project_to_vertices(dt, None).map_err(err)?;
                        s.body.advance_vertices(dt, g);
                        constraint_impulse::solid_alone(
                            &s.body,
                            dt,
                            g,
                            &mut self.step_constraint_impulse,
                        );
                        s.body.interpolate_to_points(dt).map_err(err)?;
                    }
                }
                self.stage_seconds.add("solid points step", t0);
                let t0 = std::time::Instant::now();
                for p in &mut self.plates {
                    // `PlateBody::step` phase by phase, to book what the constraints took
                    let _s = info_span!("mpm plate step").entered();
                    let err = |e| mpm_error(&p.name, e);
                    p.body.project_to_vertices(None).map_err(err)?;
                    p.body.advance_vertices(dt, g);
                    constraint_impulse::plate_alone(
                        &p.body,
                        dt,
                        g,
                        &mut self.step_constraint_impulse,
                    );
                    p.body.interpolate_to_points(dt).map_err(err)?;
                }
                if !self.plates.is_empty() {
                    self.stage_seconds.add("plate points step", t0);
                }
                Ok(())
            }
            StepKind::Coupled => self.coupled_step(dt),
        }
    }

    fn coupled_step(&mut self, dt: f64) -> Result<(), CouplingError> {
        let grid = self.grid;
        let Some(ice) = self.ice.as_mut() else {
            return Err(CouplingError::Setup(
                "coupled step without an Eulerian solver".into(),
            ));
        };
        let sc = &mut self.scratch;
        let times = &mut self.stage_seconds;
        let t0 = std::time::Instant::now();
        {
            let _s = info_span!("1+3 lagrangian to cells").entered();
            sc.vertex_pressure.resize(grid.num_vertices(), 0.0);
            let nl = self.solids.len() + self.plates.len();
            sc.start_positions.resize(nl, Vec::new());
            sc.start_volumes.resize(nl, Vec::new());
            cell_to_vertex_average(&grid, &ice.state.pressure, &mut sc.vertex_pressure)
                .map_err(|e| CouplingError::Setup(format!("grid: {e}")))?;
            let ns = self.solids.len();
            for (q, s) in self.solids.iter_mut().enumerate() {
                interpolate_vertex_scalar_to_points(
                    &grid,
                    &sc.vertex_pressure,
                    &s.body.points.position,
                    &mut sc.point_pressure,
                )
                .map_err(|e| name_point(e, &s.name))?;
                s.body
                    .project_to_vertices(dt, Some(&sc.point_pressure))
                    .map_err(|e| mpm_error(&s.name, e))?;
                let sums = &s.body.field.sums;
                vertex_sums_to_cells(&grid, &self.share, sums, &mut sc.cell_sums)?;
                let pts = &s.body.points;
                // The solid's reference pressure per cell: the cell pressure plus the mean
                // excess of its points' stress pressure over the fluid pressure where they
                // are (points that reach a cell from elsewhere carry their own depth's
                // pressure; their excess is what the solid adds).
                let pp = &sc.point_pressure;
                let excess = |p: usize| mean_stress_pressure(&pts.stress[p]) - pp[p];
                mass_weighted_cell_mean(
                    &grid,
                    &self.share,
                    &pts.mass,
                    &pts.position,
                    excess,
                    &sc.cell_sums.mass,
                    &mut sc.solid_pressure,
                )
                .map_err(|e| name_point(e, &s.name))?;
                if self.numerics.solid_to_cells == SolidToCells::PointDomains {
                    let ppc = s.body.settings.points_per_cell;
                    let hs = grid.spacing();
                    let half: [f64; 3] = std::array::from_fn(|a| 0.5 * hs[a] / ppc[a] as f64);
                    // the S1 acceleration, then mass, volume, momentum by point domains
                    let acc = sc.cell_sums.stress_acceleration();
                    deposit_point_domains_to_cells(
                        &grid,
                        half,
                        &pts.mass,
                        &pts.volume,
                        &pts.position,
                        &pts.velocity,
                        excess,
                        &mut sc.cell_sums,
                        &mut sc.solid_pressure,
                    )
                    .map_err(|e| name_point(e, &s.name))?;
                    for c in 0..acc.len() {
                        let m = sc.cell_sums.mass[c];
                        sc.cell_sums.force[c] = [m * acc[c][0], m * acc[c][1], m * acc[c][2]];
                    }
                }
                for (sp, (m, p)) in sc
                    .solid_pressure
                    .iter_mut()
                    .zip(sc.cell_sums.mass.iter().zip(&ice.state.pressure))
                {
                    if *m > 0.0 {
                        *sp += p;
                    }
                }
                fill_lagrangian(
                    &mut self.lagrangian[q],
                    &sc.cell_sums,
                    &sc.solid_pressure,
                    &s.equilibration,
                    &s.name,
                )?;
                if self.numerics.solid_slip {
                    let lm = &mut self.lagrangian[q];
                    solid_slip_normals(&grid, &lm.volume, &mut lm.slip_normal);
                }
                // The points before they move: their motion gives the volume the body
                // carries across each face.
                sc.start_positions[q].clone_from(&pts.position);
                sc.start_volumes[q].clone_from(&pts.volume);
            }
            for (q, p) in self.plates.iter_mut().enumerate() {
                interpolate_vertex_scalar_to_points(
                    &grid,
                    &sc.vertex_pressure,
                    &p.body.points.position,
                    &mut sc.point_pressure,
                )
                .map_err(|e| name_point(e, &p.name))?;
                p.body
                    .project_to_vertices(Some(&sc.point_pressure))
                    .map_err(|e| mpm_error(&p.name, e))?;
                let sums: Vec<mpm::VertexSums> = p
                    .body
                    .field
                    .sums
                    .iter()
                    .map(|s| mpm::VertexSums {
                        mass: s.mass,
                        nearest_mass: 0.0,
                        volume: s.volume,
                        momentum: s.momentum,
                        internal_force: s.force,
                    })
                    .collect();
                vertex_sums_to_cells(&grid, &self.share, &sums, &mut sc.cell_sums)?;
                let pts = &p.body.points;
                let nl = pts.num_layers();
                let w = pts.layers.weight.clone();
                let pp = &sc.point_pressure;
                mass_weighted_cell_mean(
                    &grid,
                    &self.share,
                    &pts.mass,
                    &pts.position,
                    |i| {
                        let mut s = 0.0;
                        for l in 0..nl {
                            s += w[l] * mean_stress_pressure(&pts.stress[i * nl + l]);
                        }
                        s - pp[i]
                    },
                    &sc.cell_sums.mass,
                    &mut sc.solid_pressure,
                )
                .map_err(|e| name_point(e, &p.name))?;
                for (sp, (m, p)) in sc
                    .solid_pressure
                    .iter_mut()
                    .zip(sc.cell_sums.mass.iter().zip(&ice.state.pressure))
                {
                    if *m > 0.0 {
                        *sp += p;
                    }
                }
                fill_lagrangian(
                    &mut self.lagrangian[ns + q],
                    &sc.cell_sums,
                    &sc.solid_pressure,
                    &p.equilibration,
                    &p.name,
                )?;
                // The plate's internal forces act on its own vertices (step 5), not through
                // the cells: see `coupled_step`'s plate update.
                for a in self.lagrangian[ns + q].stress_acceleration.iter_mut() {
                    *a = [0.0; 3];
                }
                let walls = &mut self.lagrangian[ns + q].wall_faces;
                if self.numerics.plate_walls {
                    plate_wall_faces(&grid, &pts.position, &pts.normal, &pts.failed, walls);
                } else {
                    walls.iter_mut().for_each(Vec::clear);
                }
                sc.start_positions[ns + q].clone_from(&pts.position);
                sc.start_volumes[ns + q].clear();
                sc.start_volumes[ns + q].extend((0..pts.len()).map(|i| pts.volume(i)));
            }
        }
        times.add("1+3 points to cells", t0);
        let t0 = std::time::Instant::now();
        {
            let _s = info_span!("2+4 ice step to the advection, lagrangian materials").entered();
            ice.step_to_advection(dt, &mut self.lagrangian)?;
        }
        times.add("2+4 Eulerian step", t0);
        let t0 = std::time::Instant::now();
        {
            let _s = info_span!("5+6 cells to points, stress update").entered();
            sc.dv.resize(grid.num_vertices(), [0.0; 3]);
            let ns = self.solids.len();
            for (q, s) in self.solids.iter_mut().enumerate() {
                let lm = &self.lagrangian[q];
                if self.numerics.solid_force_at_vertices {
                    // The body's internal force on its own vertices (the work it does on
                    // them is the stress power the points store), the cells' change less
                    // the stress acceleration they carried ([`Numerics`]).
                    sc.dv_cells.clear();
                    sc.dv_cells.extend(
                        lm.velocity_change
                            .iter()
                            .zip(&lm.stress_acceleration)
                            .map(|(d, a)| std::array::from_fn(|k| d[k] - dt * a[k])),
                    );
                    cell_change_to_vertices(&grid, &sc.dv_cells, Some(&lm.mass), &mut sc.dv)?;
                    let rule = s.body.settings.mass_rule;
                    for (d, v) in sc.dv.iter_mut().zip(&s.body.field.sums) {
                        let m = v.force_mass(rule);
                        if v.mass > 0.0 {
                            for k in 0..3 {
                                d[k] += dt * v.internal_force[k] / m;
                            }
                        }
                    }
                } else {
                    cell_change_to_vertices(
                        &grid,
                        &lm.velocity_change,
                        Some(&lm.mass),
                        &mut sc.dv,
                    )?;
                }
                s.body
                    .set_velocity_change(&sc.dv)
                    .map_err(|e| mpm_error(&s.name, e))?;
                // what the vertex constraints (symmetry planes, walls, fixed faces) took
                constraint_impulse::solid_coupled(
                    &s.body,
                    &sc.dv,
                    &mut self.step_constraint_impulse,
                );
                s.body
                    .interpolate_to_points(dt)
                    .map_err(|e| mpm_error(&s.name, e))?;
            }
            for (q, p) in self.plates.iter_mut().enumerate() {
                let lm = &self.lagrangian[ns + q];
                cell_change_to_vertices(&grid, &lm.velocity_change, Some(&lm.mass), &mut sc.dv)?;
                // The plate's own vertex update with its internal forces (membrane, bending
                // shear, moments; `sigma + p I` in the surface) on its own vertex masses, plus
                // what the cells gave it (pressure force, gravity, exchange with the fluid
                // that shares its cells). Handing its internal forces to the cells instead
                // (diluted by the fluid's mass and smoothed by the cell averages) breaks the
                // pairing of the transverse shear with the rotation rate, and a clamped
                // plate's rotation rate then grows about 1% per step.
                p.body.advance_vertices(dt, [0.0; 3]);
                let f = &mut p.body.field;
                for (v, d) in f.velocity_new.iter_mut().zip(&sc.dv) {
                    for a in 0..3 {
                        v[a] += d[a];
                    }
                }
                p.body.constraints.apply_velocity(&mut f.velocity_new);
                // what the vertex constraints took
                constraint_impulse::plate_coupled(
                    &p.body,
                    dt,
                    &sc.dv,
                    &mut self.step_constraint_impulse,
                );
                p.body
                    .interpolate_to_points(dt)
                    .map_err(|e| mpm_error(&p.name, e))?;
            }
        }
        times.add("5+6 cells to points, stress update", t0);
        let t0 = std::time::Instant::now();
        {
            let _s = info_span!("7 advection").entered();
            // The volume each body carried across each face (plates by their S1 transfer).
            let bodies = self
                .solids
                .iter()
                .map(|s| {
                    let ppc = s.body.settings.points_per_cell;
                    let rule = PointToCellRule {
                        shape: s.body.settings.shape,
                        transfer: self.numerics.solid_to_cells,
                        half_width: std::array::from_fn(|a| 0.5 / ppc[a] as f64),
                    };
                    (s.name.as_str(), rule, &s.body.points.position)
                })
                .chain(self.plates.iter().map(|p| {
                    let rule = PointToCellRule {
                        shape: mpm::ShapeFunction::Linear,
                        transfer: SolidToCells::ShapeFunctions,
                        half_width: [0.25; 3],
                    };
                    (p.name.as_str(), rule, &p.body.points.position)
                }));
            for (q, (name, rule, position)) in bodies.enumerate() {
                let lm = &mut self.lagrangian[q];
                for f in lm.face_volume_flux.iter_mut() {
                    f.iter_mut().for_each(|x| *x = 0.0);
                }
                add_face_volume_fluxes(
                    &grid,
                    &rule,
                    &sc.start_volumes[q],
                    &sc.start_positions[q],
                    position,
                    &mut lm.face_volume_flux,
                )
                .map_err(|p| CouplingError::PointOutside {
                    body: name.to_string(),
                    point: p,
                    position: position[p],
                })?;
            }
            ice.finish_step(&self.lagrangian)?;
        }
        times.add("7 advection", t0);
        Ok(())
    }

    /// Finds the first non-finite cell or point value and names it with its state.
    /// The totals after a step without the barotropic fluids' stored energy, when they and
    /// the state are finite; otherwise an error naming the first cell or point that is not.
    fn check_finite(&self) -> Result<Totals, CouplingError> {
        let parts = self.components(false);
        if parts.iter().all(|(_, t)| t.is_finite()) {
            return Ok(parts.iter().fold(Totals::default(), |t, (_, c)| t.plus(c)));
        }
        if let Some(ice) = &self.ice {
            let nm = ice.num_materials();
            let st = &ice.state;
            for c in 0..ice.layout().num_cells() {
                let bad = !st.pressure[c].is_finite()
                    || (0..nm).any(|k| {
                        let i = c * nm + k;
                        !st.mass[i].is_finite()
                            || !st.volume[i].is_finite()
                            || st.momentum[3 * i..3 * i + 3].iter().any(|x| !x.is_finite())
                    });
                if bad {
                    let mats: Vec<String> = (0..nm)
                        .map(|k| {
                            let i = c * nm + k;
                            format!(
                                "{}: mass {:e}, volume {:e}, momentum {:?}",
                                ice.materials()[k].name,
                                st.mass[i],
                                st.volume[i],
                                &st.momentum[3 * i..3 * i + 3]
                            )
                        })
                        .collect();
                    return Err(CouplingError::NonFinite {
                        what: format!(
                            "state in cell {:?} at {:?}: pressure {:e}; {}",
                            ice.layout().coords(c),
                            ice.layout().center(c),
                            st.pressure[c],
                            mats.join("; ")
                        ),
                    });
                }
            }
        }
        for s in &self.solids {
            let p = &s.body.points;
            for i in 0..p.len() {
                if p.velocity[i]
                    .iter()
                    .chain(&p.position[i])
                    .chain(&p.stress[i])
                    .any(|x| !x.is_finite())
                {
                    return Err(CouplingError::NonFinite {
                        what: format!(
                            "state of point {i} of solid '{}': position {:?}, velocity {:?}, stress {:?}, volume {:e}",
                            s.name, p.position[i], p.velocity[i], p.stress[i], p.volume[i]
                        ),
                    });
                }
            }
        }
        for q in &self.plates {
            let p = &q.body.points;
            for i in 0..p.len() {
                if p.velocity[i]
                    .iter()
                    .chain(&p.position[i])
                    .chain(&p.rotation_rate[i])
                    .any(|x| !x.is_finite())
                {
                    return Err(CouplingError::NonFinite {
                        what: format!(
                            "state of point {i} of plate '{}': position {:?}, velocity {:?}, rotation rate {:?}",
                            q.name, p.position[i], p.velocity[i], p.rotation_rate[i]
                        ),
                    });
                }
            }
        }
        // the fields are finite: an energy is not (a square that overflowed, a thickness)
        if let Some(ice) = &self.ice {
            let nm = ice.num_materials();
            let st = &ice.state;
            for (i, &m) in st.mass.iter().enumerate() {
                let p = &st.momentum[3 * i..3 * i + 3];
                let ke = 0.5 * (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) / m;
                if m > 0.0 && !ke.is_finite() {
                    return Err(CouplingError::NonFinite {
                        what: format!(
                            "kinetic energy of '{}' in cell {:?}: mass {m:e}, momentum {p:?}",
                            ice.materials()[i % nm].name,
                            ice.layout().coords(i / nm)
                        ),
                    });
                }
            }
        }
        for s in &self.solids {
            let p = &s.body.points;
            let bad = (0..p.len()).find(|&i| {
                let u = p.velocity[i];
                !p.internal_energy[i].is_finite()
                    || !(p.mass[i] * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])).is_finite()
            });
            if let Some(i) = bad {
                return Err(CouplingError::NonFinite {
                    what: format!(
                        "point {i} of solid '{}': internal energy {:e}, velocity {:?}, position {:?}",
                        s.name, p.internal_energy[i], p.velocity[i], p.position[i]
                    ),
                });
            }
        }
        for q in &self.plates {
            let p = &q.body.points;
            for i in 0..p.len() {
                let (u, r, h) = (p.velocity[i], p.rotation_rate[i], p.thickness[i]);
                let ke = p.mass[i] * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
                    + p.mass[i] * h * h * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
                if !p.internal_energy[i].is_finite() || !h.is_finite() || !ke.is_finite() {
                    return Err(CouplingError::NonFinite {
                        what: format!(
                            "point {i} of plate '{}': internal energy {:e}, thickness {:e}, velocity {:?}, rotation rate {:?}, position {:?}, failed {}",
                            q.name, p.internal_energy[i], h, u, r, p.position[i], p.failed[i]
                        ),
                    });
                }
            }
        }
        Err(CouplingError::NonFinite {
            what: format!("a conserved total: {:?}", self.totals()),
        })
    }
}

fn mpm_error(name: &str, e: MpmError) -> CouplingError {
    CouplingError::Mpm {
        body: name.to_string(),
        source: e,
    }
}

fn name_point(e: CouplingError, name: &str) -> CouplingError {
    match e {
        CouplingError::PointOutside {
            point, position, ..
        } => CouplingError::PointOutside {
            body: name.to_string(),
            point,
            position,
        },
        e => e,
    }
}

fn fill_lagrangian(
    lm: &mut LagrangianMaterial,
    sums: &CellSums,
    solid_pressure: &[f64],
    eq: &SolidInEquilibration,
    name: &str,
) -> Result<(), CouplingError> {
    for c in 0..sums.mass.len() {
        let m = sums.mass[c];
        lm.mass[c] = m;
        lm.momentum[c] = sums.momentum[c];
        if m > 0.0 {
            let st = eq
                .cell_state(m, solid_pressure[c])
                .map_err(|e| CouplingError::Setup(format!("material '{name}', cell {c}: {e}")))?;
            lm.volume[c] = st.volume;
            lm.pressure[c] = st.pressure;
            let f = sums.force[c];
            lm.stress_acceleration[c] = [f[0] / m, f[1] / m, f[2] / m];
        } else {
            lm.volume[c] = 0.0;
            lm.pressure[c] = 0.0;
            lm.stress_acceleration[c] = [0.0; 3];
        }
    }
    Ok(())
}

/// The volume fraction a plate takes in each cell, as the coupled step will hand it to the
/// equilibration (points -> vertices S1 -> cells, the volume `A h` of each point, from the
/// plate's EOS at the reference pressure: with `cell_pressure` the cell pressure plus the
/// mean excess of the points' thickness-averaged stress pressure over the fluid pressure at
/// them; without it, that stress pressure). An assembly fills the rest of each cell with the
/// fluids.
///
/// # Errors
/// As [`solid_volume_fractions`].
pub fn plate_volume_fractions(
    grid: &Grid,
    plate: &PlateMaterial,
    cell_pressure: Option<&[f64]>,
) -> Result<Vec<f64>, CouplingError> {
    let pts = &plate.body.points;
    let nl = pts.num_layers();
    let w = &pts.layers.weight;
    let stress_pressure: Vec<f64> = (0..pts.len())
        .map(|i| {
            (0..nl)
                .map(|l| w[l] * mean_stress_pressure(&pts.stress[i * nl + l]))
                .sum()
        })
        .collect();
    let volume: Vec<f64> = (0..pts.len()).map(|i| pts.volume(i)).collect();
    let points = PointsInCells {
        name: &plate.name,
        mass: &pts.mass,
        volume: &volume,
        position: &pts.position,
        velocity: &pts.velocity,
        stress_pressure: &stress_pressure,
    };
    volume_fractions(grid, &points, &plate.equilibration, None, cell_pressure)
}

/// The volume fraction a solid takes in each cell, exactly as the coupled step will hand it
/// to the equilibration (points -> vertices -> cells, volume from the solid's EOS at its
/// reference pressure with the tension floor). With `cell_pressure` (the fluid's initial cell
/// pressures) the reference pressure is the cell pressure plus the mean excess of the points'
/// stress pressure over the fluid pressure interpolated to them, as in the step; without it,
/// the mean stress pressure of the points. An assembly fills the rest of each cell with the
/// fluids, so that the first equilibration finds the intended pressure.
///
/// # Errors
/// [`CouplingError::PointOutside`] for a point outside the grid, [`CouplingError::Length`]
/// for a pressure array of another grid, or the EOS's error.
pub fn solid_volume_fractions(
    grid: &Grid,
    solid: &SolidMaterial,
    transfer: SolidToCells,
    cell_pressure: Option<&[f64]>,
) -> Result<Vec<f64>, CouplingError> {
    let pts = &solid.body.points;
    let stress_pressure: Vec<f64> = pts.stress.iter().map(mean_stress_pressure).collect();
    let points = PointsInCells {
        name: &solid.name,
        mass: &pts.mass,
        volume: &pts.volume,
        position: &pts.position,
        velocity: &pts.velocity,
        stress_pressure: &stress_pressure,
    };
    let domains = (transfer == SolidToCells::PointDomains).then(|| {
        let ppc = solid.body.settings.points_per_cell;
        let hs = grid.spacing();
        std::array::from_fn(|a| 0.5 * hs[a] / ppc[a] as f64)
    });
    volume_fractions(grid, &points, &solid.equilibration, domains, cell_pressure)
}

/// The point data the initial volume fractions are made from.
struct PointsInCells<'a> {
    name: &'a str,
    mass: &'a [f64],
    volume: &'a [f64],
    position: &'a [[f64; 3]],
    velocity: &'a [[f64; 3]],
    /// Each point's own stress pressure.
    stress_pressure: &'a [f64],
}

/// Points -> vertices (S1) -> cells (or by point domains of half-widths `domains`), then each
/// cell's volume from the EOS at the reference pressure of the coupled step.
fn volume_fractions(
    grid: &Grid,
    pts: &PointsInCells,
    eq: &SolidInEquilibration,
    domains: Option<[f64; 3]>,
    cell_pressure: Option<&[f64]>,
) -> Result<Vec<f64>, CouplingError> {
    let point_pressure = match cell_pressure {
        Some(cp) => {
            if cp.len() != grid.num_cells() {
                return Err(CouplingError::Length {
                    what: "cell pressure",
                    expected: grid.num_cells(),
                    found: cp.len(),
                });
            }
            let mut vp = vec![0.0; grid.num_vertices()];
            cell_to_vertex_average(grid, cp, &mut vp)
                .map_err(|e| CouplingError::Setup(format!("grid: {e}")))?;
            let mut pp = Vec::new();
            interpolate_vertex_scalar_to_points(grid, &vp, pts.position, &mut pp)
                .map_err(|e| name_point(e, pts.name))?;
            pp
        }
        None => vec![0.0; pts.mass.len()],
    };
    let excess = |p: usize| pts.stress_pressure[p] - point_pressure[p];
    let mut vs = vec![mpm::VertexSums::default(); grid.num_vertices()];
    crate::lagrangian_to_cells::deposit_points_to_vertices(
        grid,
        pts.mass,
        pts.volume,
        pts.position,
        pts.velocity,
        None,
        None,
        &mut vs,
    )
    .map_err(|e| name_point(e, pts.name))?;
    let share = VertexShare::new(grid);
    let mut sums = CellSums::zeros(grid.num_cells());
    vertex_sums_to_cells(grid, &share, &vs, &mut sums)?;
    let mut sp = Vec::new();
    mass_weighted_cell_mean(
        grid,
        &share,
        pts.mass,
        pts.position,
        excess,
        &sums.mass,
        &mut sp,
    )
    .map_err(|e| name_point(e, pts.name))?;
    if let Some(half) = domains {
        crate::lagrangian_to_cells::deposit_point_domains_to_cells(
            grid,
            half,
            pts.mass,
            pts.volume,
            pts.position,
            pts.velocity,
            excess,
            &mut sums,
            &mut sp,
        )
        .map_err(|e| name_point(e, pts.name))?;
    }
    if let Some(cp) = cell_pressure {
        for ((s, m), p) in sp.iter_mut().zip(&sums.mass).zip(cp) {
            if *m > 0.0 {
                *s += p;
            }
        }
    }
    let v = grid.cell_volume();
    let mut out = vec![0.0; grid.num_cells()];
    for c in 0..out.len() {
        if sums.mass[c] > 0.0 {
            out[c] = eq.cell_state(sums.mass[c], sp[c])?.volume / v;
        }
    }
    Ok(out)
}

/// Adapter: the Eulerian limit of a coupled step. [`IceSolver::stable_dt`] equilibrates the
/// cells without the Lagrangian materials, which fails in a cell that a solid fills but for
/// a trace of liquid (the trace alone cannot fill the cell). This estimate takes each fluid's
/// sound speed at its carried density `m / V` (and specific energy when thermal) and the
/// fluid velocities: `cfl / max_c sum_a (|u_a| + c) / dx_a` (acoustic, explicit pressure) or
/// `cfl / max_c sum_a |u_a| / dx_a` (implicit). The solver's own implicit limit also counts
/// the acceleration within the step; this adapter does not, so it caps the implicit step at
/// 100 acoustic steps instead; both obey the configuration's `max_dt`.
fn coupled_ice_limit(
    ice: &IceSolver,
    lagrangian: &[LagrangianMaterial],
) -> Result<f64, CouplingError> {
    Ok(coupled_ice_limit_at(ice, lagrangian)?.0)
}

/// The Eulerian limit with Lagrangian materials present (their cells' fluid traces are
/// skipped below 1e-6 of the cell's volume), and the cell that gives it.
fn coupled_ice_limit_at(
    ice: &IceSolver,
    lagrangian: &[LagrangianMaterial],
) -> Result<(f64, usize), CouplingError> {
    let nm = ice.num_materials();
    let st = &ice.state;
    let lay = ice.layout();
    let dx = lay.spacing();
    let n = lay.cells();
    let active: [bool; 3] = std::array::from_fn(|a| n[a] > 1);
    let thermal = !st.energy.is_empty();
    let (mut ac, mut ad) = ((0.0f64, 0usize), (0.0f64, 0usize));
    for c in 0..lay.num_cells() {
        let mut cmax = 0.0f64;
        let mut umax = [0.0f64; 3];
        // A trace far below the cell's other materials (e.g. 1e-30 kg of air in a cell a
        // projectile fills with 1e-4 kg of steel) has its velocity from the round-off of
        // the advected momentum over the advected mass: it neither moves nor carries
        // anything and must not limit the step. (The Lagrangian masses are the last
        // step's.)
        let m_cell = (0..nm)
            .map(|k| st.mass[c * nm + k])
            .chain(
                lagrangian
                    .iter()
                    .map(|l| l.mass.get(c).copied().unwrap_or(0.0)),
            )
            .fold(0.0, f64::max);
        for k in 0..nm {
            let i = c * nm + k;
            let m = st.mass[i];
            if m <= 1e-12 * m_cell || m.is_nan() || st.volume[i] <= 1e-6 * lay.volume(c) {
                continue;
            }
            let u: [f64; 3] = std::array::from_fn(|d| st.momentum[3 * i + d] / m);
            let e = if thermal {
                st.energy[i] / m - 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
            } else {
                0.0
            };
            let eos = &ice.materials()[k].eos;
            let sound = match eos.sound_speed(m / st.volume[i], e) {
                Ok(c) => c,
                // a trace (under 1e-3 of the cell) whose advected state left the EOS's
                // range carries nothing the step must follow; the next equilibration
                // settles its state
                Err(_) if st.volume[i] < 1e-3 * lay.volume(c) => continue,
                Err(err) => {
                    return Err(CouplingError::Setup(format!(
                        "sound speed of '{}' in cell {:?}: {err}",
                        ice.materials()[k].name,
                        lay.coords(c)
                    )));
                }
            };
            cmax = cmax.max(sound);
            for d in 0..3 {
                umax[d] = umax[d].max(u[d].abs());
            }
        }
        let (mut a1, mut a2) = (0.0, 0.0);
        for a in 0..3 {
            if active[a] {
                a1 += (umax[a] + cmax) / dx[a];
                a2 += umax[a] / dx[a];
            }
        }
        if a1 > ac.0 {
            ac = (a1, c);
        }
        if a2 > ad.0 {
            ad = (a2, c);
        }
    }
    let cfl = ice.config().cfl;
    let acoustic = if ac.0 > 0.0 {
        cfl / ac.0
    } else {
        f64::INFINITY
    };
    let advective = if ad.0 > 0.0 {
        cfl / ad.0
    } else {
        f64::INFINITY
    };
    let (dt, cell) = match ice.config().pressure {
        PressureFormulation::Explicit => (acoustic, ac.1),
        PressureFormulation::Implicit { .. } if advective <= 100.0 * acoustic => (advective, ad.1),
        PressureFormulation::Implicit { .. } => (100.0 * acoustic, ac.1),
    };
    Ok((dt.min(ice.config().max_dt), cell))
}

/// The state of the cell that limits the Eulerian step, for a diagnostic: per material
/// present its mass, volume, velocity and sound speed.
fn describe_ice_limit(ice: &IceSolver, lagrangian: &[LagrangianMaterial]) -> String {
    let Ok((_, c)) = coupled_ice_limit_at(ice, lagrangian) else {
        return String::new();
    };
    let nm = ice.num_materials();
    let st = &ice.state;
    let lay = ice.layout();
    let thermal = !st.energy.is_empty();
    let mut out = format!(
        "cell {:?}, pressure {:e} Pa, void {:e}:",
        lay.coords(c),
        st.pressure[c],
        st.void_fraction[c]
    );
    for k in 0..nm {
        let i = c * nm + k;
        let m = st.mass[i];
        if m.is_nan() || m <= 0.0 {
            continue;
        }
        let u: [f64; 3] = std::array::from_fn(|d| st.momentum[3 * i + d] / m);
        let e = if thermal {
            st.energy[i] / m - 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
        } else {
            0.0
        };
        let sound = ice.materials()[k]
            .eos
            .sound_speed(m / st.volume[i], e)
            .unwrap_or(f64::NAN);
        out.push_str(&format!(
            " '{}' mass {m:e} kg, volume fraction {:e}, velocity {u:?} m/s, sound speed {sound:e} m/s;",
            ice.materials()[k].name,
            st.volume[i] / lay.volume(c)
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use constitutive::{Eos, IdealGas};
    use grid::BoundaryKind;
    use ice::{CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit};

    /// A 1D tube of air with a pressure step, through the coupling with retries on.
    fn tube() -> Simulation {
        let grid = Grid::new([0.0; 3], [1.0, 0.01, 0.01], [50, 1, 1]).unwrap();
        let b = Boundaries::uniform(BoundaryKind::Wall);
        let air = Eos::IdealGas(IdealGas::air_isentrope(1.2, 101325.0));
        let config = IceConfig {
            thermal: false,
            ..IceConfig::default()
        };
        let mut ice =
            IceSolver::new(&grid, b, vec![FluidMaterial::new("air", air)], config).unwrap();
        ice.initialize(|x| CellInit {
            pressure: if x[0] < 0.5 { 2e5 } else { 1e5 },
            materials: vec![MaterialInit {
                volume_fraction: 1.0,
                density: 0.0,
                velocity: [0.0; 3],
            }],
        })
        .unwrap();
        SimulationBuilder::new(grid, b).ice(ice).build().unwrap()
    }

    #[test]
    fn a_retry_that_fails_before_the_eulerian_step_leaves_the_accepted_step_alone() {
        let mut sim = tube();
        for _ in 0..3 {
            sim.step_towards(1.0).unwrap();
        }
        let accepted = sim.ice.as_ref().unwrap().state.clone();
        // what a retry does when the attempt failed before the Eulerian step began
        sim.back_to_step_start().unwrap();
        assert_eq!(sim.ice.as_ref().unwrap().state, accepted);
    }

    #[test]
    fn a_retry_after_the_eulerian_step_puts_the_start_back() {
        let mut sim = tube();
        sim.step_towards(1.0).unwrap();
        let start = sim.ice.as_ref().unwrap().state.clone();
        sim.advance(1e-6).unwrap();
        assert_ne!(sim.ice.as_ref().unwrap().state, start);
        sim.back_to_step_start().unwrap();
        assert_eq!(sim.ice.as_ref().unwrap().state, start);
    }
}
