//! One Eulerian (cell-centred ICE) time step, METHOD section 5a, on state stored as flat
//! arrays per quantity (mass, momentum, material volume, total energy), cell-major with the
//! materials of a cell adjacent: `q[c * N + k]`, vectors `q[(c * N + k) * 3 + d]`.
//!
//! Sub-steps (Kashiwa, Padial, Rauenzahn & VanderHeyden 1994, LA-UR-93-3922; Uintah's
//! ICE_EQ.tex and implicitPressSolve.tex describe the same sequence):
//! 1. equilibration pressure per cell ([`crate::equilibration`]);
//! 2. face velocities `u*_m = (rho u)_LR / rho_LR - dt vh_m grad p + dt g`, `vh` the harmonic
//!    mean of the micro specific volumes, then the face-wise exchange;
//! 3. pressure change, explicit `Dp = -dt div(sum_m theta_m,up u*_m) / sum_m theta_m kappa_m`
//!    or implicit (face velocities carry `-dt vh grad Dp`, [`crate::implicit_pressure`]);
//! 4. density-weighted face pressure `p_f = (p_L rho_R + p_R rho_L)/(rho_L + rho_R)`, momentum
//!    `-dt V theta_m grad p_f + dt m g (+ stress acceleration)`, cell-wise exchange;
//! 5. Lagrangian volume `V theta_m (1 - kappa_m Dp)` (eq. 4) and, when thermal, energy: the
//!    cell's total-energy change is the conservative face work `-dt sum_f A_f p_f U_f`
//!    (`U_f` the face volume flux of all materials), so shocks have the right speed. Each
//!    material gets its own isentropic work `V theta_m kappa_m p Dp` (METHOD 5a.5, p at mid-step)
//!    plus its kinetic-energy change, and the remainder (the dissipated part) is shared in
//!    proportion to mass; in cells holding Lagrangian material only the `p dV` work is used;
//! 6. advection of mass, momentum, volume and energy with the face velocities: donor cell or
//!    piecewise-linear upwind with van Leer's limiter and the Fromm/van Leer time-centred face
//!    value; volume fractions reconstructed, renormalised to the donor's sum, mass fluxes
//!    `rho0_f theta_f u A dt`, the others the mass flux times the reconstructed specific value.
//!    Every face flux is one pure function of the face, evaluated once into the face arrays of
//!    its axis and then summed per cell (lower face in, upper face out, axis by axis):
//!    conservative to round-off, independent of the thread count.
//!
//! A time-step estimate without Lagrangian materials leaves its equilibration in the work
//! arrays; the next step reuses it when it finds the state bit-identical (masses, specific
//! energies, pressure guess), so [`IceSolver::run_until`] equilibrates once per step.

use crate::config::{AdvectionOrder, IceConfig, MomentumExchange, PressureFormulation};
use crate::coupling::LagrangianMaterial;
use crate::equilibration::{CellInput, MaterialOut, SolidInCell, equilibrate_cell};
use crate::error::{IceError, MaterialCellState};
use crate::implicit_pressure::{PressureSystem, solve_pressure_system};
use crate::layout::Layout;
use crate::momentum_exchange::{exchange_face_with_slip, exchange_velocities, exchange_with_slip};
use crate::step_start::StepStart;
use constitutive::Eos;
use grid::{Boundaries, Grid};
use rayon::prelude::*;

/// Most materials (Eulerian plus Lagrangian) one step can carry.
pub const MAX_MATERIALS: usize = 8;

const MIN_LEN: usize = 512;

/// An Eulerian material: a name and an equation of state.
#[derive(Debug, Clone, PartialEq)]
pub struct FluidMaterial {
    /// Name (error messages, output).
    pub name: String,
    /// Equation of state: thermal form when the solver is thermal, else barotropic.
    pub eos: Eos,
}

impl FluidMaterial {
    /// A material.
    pub fn new(name: impl Into<String>, eos: impl Into<Eos>) -> Self {
        FluidMaterial {
            name: name.into(),
            eos: eos.into(),
        }
    }
}

/// Initial state of one material in one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialInit {
    /// Volume fraction (the fractions of a cell should sum to 1).
    pub volume_fraction: f64,
    /// Micro-density; ignored by barotropic EOSs (their density follows from the pressure).
    pub density: f64,
    /// Velocity.
    pub velocity: [f64; 3],
}

/// Initial state of one cell: common pressure and one entry per Eulerian material.
#[derive(Debug, Clone, PartialEq)]
pub struct CellInit {
    /// Pressure (Pa).
    pub pressure: f64,
    /// Per material, in the solver's material order.
    pub materials: Vec<MaterialInit>,
}

/// The conserved Eulerian state.
#[derive(Debug, PartialEq)]
pub struct IceState {
    /// Simulated time.
    pub time: f64,
    /// Mass per cell and material, `[c * N + k]`.
    pub mass: Vec<f64>,
    /// Momentum, `[(c * N + k) * 3 + d]`.
    pub momentum: Vec<f64>,
    /// Volume of the material in the cell (mass times specific volume), `[c * N + k]`.
    pub volume: Vec<f64>,
    /// Total energy `m (e + u^2/2)`, `[c * N + k]`; empty when not thermal.
    pub energy: Vec<f64>,
    /// Cell pressure at the end of the last step (`p_eq + Dp`), or the initial pressure.
    pub pressure: Vec<f64>,
    /// Void (cavitation) volume fraction from the last equilibration.
    pub void_fraction: Vec<f64>,
}

/// Field by field, so that `clone_from` reuses the arrays' memory.
impl Clone for IceState {
    fn clone(&self) -> Self {
        IceState {
            time: self.time,
            mass: self.mass.clone(),
            momentum: self.momentum.clone(),
            volume: self.volume.clone(),
            energy: self.energy.clone(),
            pressure: self.pressure.clone(),
            void_fraction: self.void_fraction.clone(),
        }
    }

    fn clone_from(&mut self, o: &Self) {
        self.time = o.time;
        self.mass.clone_from(&o.mass);
        self.momentum.clone_from(&o.momentum);
        self.volume.clone_from(&o.volume);
        self.energy.clone_from(&o.energy);
        self.pressure.clone_from(&o.pressure);
        self.void_fraction.clone_from(&o.void_fraction);
    }
}

/// What a step reports.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepReport {
    /// Conjugate-gradient iterations of the implicit pressure solve (0 when explicit).
    pub pressure_iterations: usize,
    /// Final relative residual of that solve.
    pub pressure_residual: f64,
    /// Largest number of equilibration iterations in a cell.
    pub max_equilibration_iterations: usize,
    /// Largest void fraction after the equilibration.
    pub max_void_fraction: f64,
}

/// The two time-step limits; the coupled time loop takes the one of its formulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DtLimits {
    /// Acoustic: `cfl / max sum_a (|u_a| + c) / dx_a` (explicit pressure).
    pub acoustic: f64,
    /// Advective (implicit pressure): the largest `dt` with
    /// `dt sum_a (|u_a| + dt |a_a|) / dx_a <= cfl` in every cell, `a` the acceleration of the
    /// mixture by the pressure gradient (over the lighter neighbour's density) and gravity, so
    /// the velocity reached within the step counts; infinite for a fluid at rest in
    /// equilibrium.
    pub advective: f64,
}

/// Per-step work arrays.
#[derive(Debug, Default, Clone)]
struct Scratch {
    nmt: usize,
    mass_all: Vec<f64>,
    vel: Vec<f64>,
    espec: Vec<f64>,
    rho0: Vec<f64>,
    theta: Vec<f64>,
    kappa: Vec<f64>,
    sound: Vec<f64>,
    p_eq: Vec<f64>,
    void: Vec<f64>,
    rho_mix: Vec<f64>,
    sum_tk: Vec<f64>,
    eq_iters: Vec<u32>,
    uf: [Vec<f64>; 3],
    vh: [Vec<f64>; 3],
    vflux: [Vec<f64>; 3],
    pf: [Vec<f64>; 3],
    dp: Vec<f64>,
    p_new: Vec<f64>,
    vel_l: Vec<f64>,
    mom_l: Vec<f64>,
    vol_l: Vec<f64>,
    en_l: Vec<f64>,
    solid_vol: Vec<f64>,
    solid_pref: Vec<f64>,
    solid_acc: Vec<f64>,
    solid_kappa: Vec<f64>,
    solid_dvel: Vec<f64>,
    solid_dvol: Vec<f64>,
    solid_any: Vec<bool>,
    /// Per cell and Lagrangian material, the free-slip surface normal (zero: locked); empty
    /// when no Lagrangian material gives one ([`LagrangianMaterial::slip_normal`]).
    solid_normal: Vec<[f64; 3]>,
    /// The equilibration in the work arrays is that of the current state (set by the
    /// time-step estimate without Lagrangian materials, used once by the next step).
    eq_valid: bool,
    /// The pressure guess of that equilibration.
    eq_guess: Vec<f64>,
    /// Specific values of the Lagrangian state per cell and material (advection).
    spec: Vec<f64>,
    /// Advective face fluxes per axis, `[(f * N + k) * 6 + j]`.
    adv_flux: [Vec<f64>; 3],
    /// The step begun by `step_to_advection` (its dt), waiting for `finish_step`.
    pending_dt: Option<f64>,
    /// Volume of each Lagrangian material crossing each face during the step, per axis
    /// `[f * ns + q]`, when every one of them gives it; empty otherwise.
    solid_face_flux: [Vec<f64>; 3],
    /// Faces closed by a thin-wall Lagrangian material this step, per axis `(face, q)`,
    /// sorted (a face closed by several walls takes the first).
    wall_faces: [Vec<(usize, usize)>; 3],
}

/// The multi-material Eulerian solver.
#[derive(Debug, Clone)]
pub struct IceSolver {
    layout: Layout,
    materials: Vec<FluidMaterial>,
    eos: Vec<Eos>,
    config: IceConfig,
    /// The conserved state.
    pub state: IceState,
    absent_energy: Vec<f64>,
    /// Accumulated impulse of the domain boundaries on the Eulerian materials,
    /// `-sum dt A p_f n` over boundary faces (Cartesian geometry).
    pub boundary_impulse: [f64; 3],
    /// Accumulated flow out through the open (outflow) domain faces (negative for inflow).
    pub boundary_outflow: BoundaryOutflow,
    /// Energy added so far to keep ideal gases' internal energy positive after advection (J):
    /// see [`IceSolver::step_eulerian`]'s advection; a named source of the energy ledger.
    pub energy_floor_added: f64,
    scratch: Scratch,
    step_start: StepStart,
}

/// What has left the domain through its open faces (Cartesian geometry), accumulated over
/// the steps: mass and momentum advected out, and energy (advected total energy when thermal,
/// advected kinetic energy otherwise, plus the pressure work `p_f U A dt` the fluid inside does
/// on the outside when thermal). Inflow counts negative.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BoundaryOutflow {
    /// Mass (kg).
    pub mass: f64,
    /// Momentum (kg m/s).
    pub momentum: [f64; 3],
    /// Energy (J).
    pub energy: f64,
}

/// The micro-densities a face sees on its two sides. A Lagrangian material absent from one
/// side has only a placeholder micro-density there; the present side's value stands for both.
#[inline]
fn lagrangian_face_densities(
    lagrangian: bool,
    m_left: f64,
    m_right: f64,
    rho_left: f64,
    rho_right: f64,
) -> (f64, f64) {
    if !lagrangian || (m_left > 0.0) == (m_right > 0.0) {
        (rho_left, rho_right)
    } else if m_left > 0.0 {
        (rho_left, rho_left)
    } else {
        (rho_right, rho_right)
    }
}

fn van_leer(a: f64, b: f64) -> f64 {
    if a * b > 0.0 {
        2.0 * a * b / (a + b)
    } else {
        0.0
    }
}

impl IceSolver {
    /// A solver on `grid` with `boundaries`, the Eulerian `materials` and options `config`.
    /// The state starts empty: call [`IceSolver::initialize`].
    pub fn new(
        grid: &Grid,
        boundaries: Boundaries,
        materials: Vec<FluidMaterial>,
        config: IceConfig,
    ) -> Result<Self, IceError> {
        let layout = Layout::new(grid, boundaries, config.geometry)?;
        if materials.is_empty() || materials.len() > MAX_MATERIALS {
            return Err(IceError::Setup(format!(
                "need 1 to {MAX_MATERIALS} Eulerian materials, got {}",
                materials.len()
            )));
        }
        for m in &materials {
            m.eos
                .validate()
                .map_err(|e| IceError::Setup(format!("material '{}': {e}", m.name)))?;
            if !config.thermal && !m.eos.is_barotropic() {
                return Err(IceError::Setup(format!(
                    "material '{}' has a thermal EOS but the solver is barotropic (thermal = false)",
                    m.name
                )));
            }
        }
        if !(config.cfl > 0.0 && config.cfl <= 1.0) {
            return Err(IceError::Setup(format!(
                "cfl must be in (0, 1], got {}",
                config.cfl
            )));
        }
        if let MomentumExchange::Finite(k) = &config.exchange
            && k.iter().any(|x| !(*x >= 0.0) || !x.is_finite())
        {
            return Err(IceError::Setup(
                "finite exchange coefficients must be finite and >= 0".into(),
            ));
        }
        let nm = materials.len();
        let n = layout.num_cells();
        let eos = materials.iter().map(|m| m.eos).collect();
        Ok(IceSolver {
            layout,
            materials,
            eos,
            config,
            state: IceState {
                time: 0.0,
                mass: vec![0.0; n * nm],
                momentum: vec![0.0; n * nm * 3],
                volume: vec![0.0; n * nm],
                energy: Vec::new(),
                pressure: vec![0.0; n],
                void_fraction: vec![0.0; n],
            },
            absent_energy: vec![0.0; nm],
            boundary_impulse: [0.0; 3],
            boundary_outflow: BoundaryOutflow::default(),
            energy_floor_added: 0.0,
            scratch: Scratch::default(),
            step_start: StepStart::default(),
        })
    }

    /// The cell/face layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The Eulerian materials.
    pub fn materials(&self) -> &[FluidMaterial] {
        &self.materials
    }

    /// The options.
    pub fn config(&self) -> &IceConfig {
        &self.config
    }

    /// Number of Eulerian materials.
    pub fn num_materials(&self) -> usize {
        self.materials.len()
    }

    /// Sets the state from a function of the cell centre.
    pub fn initialize(&mut self, mut f: impl FnMut([f64; 3]) -> CellInit) -> Result<(), IceError> {
        let nm = self.num_materials();
        let n = self.layout.num_cells();
        let thermal = self.config.thermal;
        self.scratch.eq_valid = false;
        if thermal {
            self.state.energy = vec![0.0; n * nm];
        }
        let mut absent_set = vec![false; nm];
        for c in 0..n {
            let x = self.layout.center(c);
            let init = f(x);
            let cell = self.layout.coords(c);
            if init.materials.len() != nm {
                return Err(IceError::Setup(format!(
                    "cell {cell:?}: {} material entries for {nm} materials",
                    init.materials.len()
                )));
            }
            let v = self.layout.volume(c);
            let p = init.pressure;
            for (k, mi) in init.materials.iter().enumerate() {
                let eos = &self.eos[k];
                let name = &self.materials[k].name;
                let err = |source| IceError::Eos {
                    material: name.clone(),
                    cell,
                    source,
                };
                let (rho, e) = if eos.is_barotropic() {
                    (eos.density(p, 0.0).map_err(err)?, 0.0)
                } else {
                    let e = internal_energy(eos, mi.density, p).map_err(err)?;
                    (mi.density, e)
                };
                if !(mi.volume_fraction >= -1e-12 && mi.volume_fraction <= 1.0 + 1e-12) {
                    return Err(IceError::Setup(format!(
                        "cell {cell:?}, material '{name}': volume fraction {} not in [0, 1]",
                        mi.volume_fraction
                    )));
                }
                let i = c * nm + k;
                let frac = mi.volume_fraction.clamp(0.0, 1.0);
                let m = frac * rho * v;
                self.state.mass[i] = m;
                self.state.volume[i] = frac * v;
                let u = mi.velocity;
                for d in 0..3 {
                    self.state.momentum[i * 3 + d] = m * u[d];
                }
                if thermal {
                    let ke = 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
                    self.state.energy[i] = m * (e + ke);
                }
                if !absent_set[k] && (m > 0.0 || c == n - 1) {
                    self.absent_energy[k] = if thermal && m <= 0.0 {
                        // Never present: any admissible energy at this pressure.
                        internal_energy(eos, mi.density.max(1e-6), p).unwrap_or(1.0)
                    } else {
                        e
                    };
                    absent_set[k] = m > 0.0;
                }
            }
            self.state.pressure[c] = p;
        }
        self.state.time = 0.0;
        Ok(())
    }

    /// Bytes allocated per cell by the state and the step's work arrays (after one step).
    pub fn memory_per_cell(&self) -> f64 {
        let st = &self.state;
        let s = &self.scratch;
        let mut f = st.mass.len()
            + st.momentum.len()
            + st.volume.len()
            + st.energy.len()
            + st.pressure.len()
            + st.void_fraction.len();
        for v in [
            &s.mass_all,
            &s.vel,
            &s.espec,
            &s.rho0,
            &s.theta,
            &s.kappa,
            &s.sound,
            &s.p_eq,
            &s.void,
            &s.rho_mix,
            &s.sum_tk,
            &s.dp,
            &s.p_new,
            &s.vel_l,
            &s.mom_l,
            &s.vol_l,
            &s.en_l,
            &s.spec,
        ] {
            f += v.len();
        }
        for a in 0..3 {
            f += s.uf[a].len()
                + s.vh[a].len()
                + s.vflux[a].len()
                + s.pf[a].len()
                + s.adv_flux[a].len();
        }
        let bytes = 8 * f + 4 * s.eq_iters.len() + s.solid_any.len();
        bytes as f64 / self.layout.num_cells() as f64
    }

    /// Total mass of Eulerian material `k` (fixed-order sum).
    pub fn total_mass(&self, k: usize) -> f64 {
        let nm = self.num_materials();
        self.state.mass.iter().skip(k).step_by(nm).sum()
    }

    /// Total momentum of all Eulerian materials (fixed-order sum).
    pub fn total_momentum(&self) -> [f64; 3] {
        let mut s = [0.0; 3];
        for (i, m) in self.state.momentum.iter().enumerate() {
            s[i % 3] += m;
        }
        s
    }

    /// Total energy of all Eulerian materials (thermal only; fixed-order sum).
    pub fn total_energy(&self) -> f64 {
        self.state.energy.iter().sum()
    }

    /// Mixture density `sum_k m_k / V` of cell `c`.
    pub fn density(&self, c: usize) -> f64 {
        let nm = self.num_materials();
        self.state.mass[c * nm..(c + 1) * nm].iter().sum::<f64>() / self.layout.volume(c)
    }

    /// Mass-weighted velocity of cell `c`.
    pub fn velocity(&self, c: usize) -> [f64; 3] {
        let nm = self.num_materials();
        let m: f64 = self.state.mass[c * nm..(c + 1) * nm].iter().sum();
        let mut u = [0.0; 3];
        if m > 0.0 {
            for k in 0..nm {
                for (d, ud) in u.iter_mut().enumerate() {
                    *ud += self.state.momentum[(c * nm + k) * 3 + d];
                }
            }
            u = u.map(|x| x / m);
        }
        u
    }

    /// Pressure of cell `c` (end of the last step).
    pub fn pressure(&self, c: usize) -> f64 {
        self.state.pressure[c]
    }

    /// Volume fraction of material `k` in cell `c` from the carried material volume.
    pub fn volume_fraction(&self, k: usize, c: usize) -> f64 {
        self.state.volume[c * self.num_materials() + k] / self.layout.volume(c)
    }

    /// Time-step limits of the current state (equilibrates a copy of the primitives; the
    /// Lagrangian materials' own limits are the coupling layer's business).
    pub fn dt_limits(&mut self) -> Result<DtLimits, IceError> {
        self.dt_limits_with(&[])
    }

    /// Time-step limits with the Lagrangian materials in the cells (their mass and
    /// compressibility enter the mixture sound speed of the pressure equation).
    pub fn dt_limits_with(&mut self, solids: &[LagrangianMaterial]) -> Result<DtLimits, IceError> {
        self.scratch.eq_valid = false;
        self.prepare(solids)?;
        self.equilibrate(solids, true)?;
        // The next step may reuse this equilibration when it sees the same state, no
        // Lagrangian materials and no empty cell (which the step itself must reject).
        if solids.is_empty() {
            let s = &mut self.scratch;
            let nmt = s.nmt;
            let no_empty = s
                .mass_all
                .par_chunks(nmt)
                .with_min_len(MIN_LEN)
                .all(|m| m.iter().any(|&x| x > 0.0));
            if no_empty {
                s.eq_guess.clone_from(&self.state.pressure);
                s.eq_valid = true;
            }
        }
        let nm = self.num_materials();
        let l = &self.layout;
        let s = &self.scratch;
        let nmt = s.nmt;
        let g = self.config.gravity;
        let cfl = self.config.cfl;
        let (ac, ad) = (0..l.num_cells())
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .map(|c| {
                let mut acoustic = 0.0f64;
                let mut advective = 0.0f64;
                let mut accel = 0.0f64;
                let mut cmax = 0.0f64;
                let mut umax = [0.0f64; 3];
                for k in 0..nm {
                    let i = c * nmt + k;
                    if s.theta[i] > 1e-6 {
                        cmax = cmax.max(s.sound[i]);
                    }
                    if s.mass_all[i] > 0.0 {
                        for d in 0..3 {
                            umax[d] = umax[d].max(s.vel[i * 3 + d].abs());
                        }
                    }
                }
                // Mixture (Wood) sound speed, the speed of the pressure equation.
                // (A void makes the cell infinitely compressible: no Wood speed there.)
                let wood = if s.sum_tk[c] > 0.0 && s.void[c] == 0.0 {
                    (1.0 / (s.rho_mix[c] * s.sum_tk[c])).sqrt()
                } else {
                    0.0
                };
                let c_cell = cmax.max(wood);
                let ijk = l.coords(c);
                for a in 0..3 {
                    if l.active[a] {
                        acoustic += (umax[a] + c_cell) / l.dx[a];
                        advective += umax[a] / l.dx[a];
                        // Acceleration of the mixture across the interior faces of the cell
                        // (pressure gradient over the lighter side's density, and gravity).
                        let mut am = 0.0f64;
                        let lower = (ijk[a] > 0).then(|| c - l.stride[a]);
                        let upper = (ijk[a] + 1 < l.n[a]).then(|| c + l.stride[a]);
                        for (lo, hi) in [lower.map(|nb| (nb, c)), upper.map(|nb| (c, nb))]
                            .into_iter()
                            .flatten()
                        {
                            let rho = s.rho_mix[lo].min(s.rho_mix[hi]);
                            if rho > 0.0 {
                                let grad = (s.p_eq[hi] - s.p_eq[lo]) / l.dx[a];
                                am = am.max((g[a] - grad / rho).abs());
                            }
                        }
                        accel += am / l.dx[a];
                    }
                }
                // The largest dt with dt (U + dt A) <= cfl, U = sum |u_a| / dx_a,
                // A = sum |a_a| / dx_a.
                let dt_adv = if advective > 0.0 || accel > 0.0 {
                    2.0 * cfl / (advective + (advective * advective + 4.0 * cfl * accel).sqrt())
                } else {
                    f64::INFINITY
                };
                (acoustic, dt_adv)
            })
            .reduce(|| (0.0, f64::INFINITY), |x, y| (x.0.max(y.0), x.1.min(y.1)));
        Ok(DtLimits {
            acoustic: if ac > 0.0 { cfl / ac } else { f64::INFINITY },
            advective: ad,
        })
    }

    /// The stable step of the configured formulation: the acoustic limit for explicit, the
    /// advective limit (which counts the acceleration within the step, see
    /// [`DtLimits::advective`]) for implicit; either at most [`IceConfig::max_dt`]. Infinite
    /// for a fluid at rest in equilibrium under the implicit formulation without `max_dt`
    /// (the caller clips the step to its output time).
    pub fn stable_dt(&mut self) -> Result<f64, IceError> {
        self.stable_dt_with(&[])
    }

    /// [`IceSolver::stable_dt`] with Lagrangian materials present.
    pub fn stable_dt_with(&mut self, solids: &[LagrangianMaterial]) -> Result<f64, IceError> {
        let lim = self.dt_limits_with(solids)?;
        let dt = match self.config.pressure {
            PressureFormulation::Explicit => lim.acoustic,
            PressureFormulation::Implicit { .. } => lim.advective,
        };
        Ok(dt.min(self.config.max_dt))
    }

    /// Advances the Eulerian materials by `dt` without Lagrangian materials.
    pub fn step_eulerian(&mut self, dt: f64) -> Result<StepReport, IceError> {
        self.step(dt, &mut [])
    }

    /// Runs steps of [`IceSolver::stable_dt`] (of the configured formulation) until `t_end`.
    pub fn run_until(&mut self, t_end: f64) -> Result<usize, IceError> {
        let mut steps = 0;
        while self.state.time < t_end * (1.0 - 1e-12) {
            let dt = self.stable_dt()?.min(t_end - self.state.time);
            self.step_eulerian(dt)?;
            steps += 1;
        }
        Ok(steps)
    }

    /// Copies the state into the per-step primitives (velocities, specific energies) and the
    /// Lagrangian materials' cell data into the all-material arrays.
    /// Returns whether the equilibration inputs (masses, specific energies) differ bit-wise
    /// from the ones already in the work arrays.
    fn prepare(&mut self, solids: &[LagrangianMaterial]) -> Result<bool, IceError> {
        let nm = self.num_materials();
        let ns = solids.len();
        let nmt = nm + ns;
        if nmt > MAX_MATERIALS {
            return Err(IceError::Setup(format!(
                "{nm} Eulerian + {ns} Lagrangian materials exceed {MAX_MATERIALS}"
            )));
        }
        if let MomentumExchange::Finite(k) = &self.config.exchange
            && k.len() != nmt * nmt
        {
            return Err(IceError::Setup(format!(
                "finite exchange needs {nmt} x {nmt} coefficients, got {}",
                k.len()
            )));
        }
        let n = self.layout.num_cells();
        for s in solids {
            s.validate(n, self.layout.nfaces)?;
        }
        let s = &mut self.scratch;
        s.nmt = nmt;
        for a in 0..3 {
            s.wall_faces[a].clear();
            for (q, m) in solids.iter().enumerate() {
                s.wall_faces[a].extend(m.wall_faces[a].iter().map(|&f| (f, q)));
            }
            s.wall_faces[a].sort_unstable();
            s.wall_faces[a].dedup_by_key(|x| x.0);
        }
        let resize = |v: &mut Vec<f64>, len: usize| {
            if v.len() != len {
                *v = vec![0.0; len];
            }
        };
        let fresh = s.mass_all.len() != n * nmt || s.espec.len() != n * nm;
        resize(&mut s.mass_all, n * nmt);
        resize(&mut s.vel, n * nmt * 3);
        resize(&mut s.espec, n * nm);
        resize(&mut s.rho0, n * nmt);
        resize(&mut s.theta, n * nmt);
        resize(&mut s.kappa, n * nmt);
        resize(&mut s.sound, n * nmt);
        resize(&mut s.p_eq, n);
        resize(&mut s.void, n);
        resize(&mut s.rho_mix, n);
        resize(&mut s.sum_tk, n);
        if s.eq_iters.len() != n {
            s.eq_iters = vec![0; n];
        }
        resize(&mut s.solid_vol, n * ns);
        resize(&mut s.solid_pref, n * ns);
        resize(&mut s.solid_acc, n * ns * 3);
        resize(&mut s.solid_dvel, n * ns * 3);
        resize(&mut s.solid_dvol, n * ns);
        s.solid_kappa = solids.iter().map(|m| m.compressibility()).collect();
        if s.solid_any.len() != n {
            s.solid_any = vec![false; n];
        }
        for c in 0..n {
            let mut any = false;
            for (q, m) in solids.iter().enumerate() {
                let i = c * nmt + nm + q;
                let j = c * ns + q;
                s.mass_all[i] = m.mass[c];
                s.solid_vol[j] = m.volume[c];
                s.solid_pref[j] = m.pressure[c];
                let inv = if m.mass[c] > 0.0 {
                    1.0 / m.mass[c]
                } else {
                    0.0
                };
                for d in 0..3 {
                    s.vel[i * 3 + d] = m.momentum[c][d] * inv;
                    s.solid_acc[j * 3 + d] = m.stress_acceleration[c][d];
                }
                any |= m.mass[c] > 0.0;
            }
            s.solid_any[c] = any;
        }
        let slip = matches!(self.config.exchange, MomentumExchange::Infinite)
            && solids.iter().any(|m| !m.slip_normal.is_empty());
        s.solid_normal.clear();
        if slip {
            s.solid_normal.resize(n * ns, [0.0; 3]);
            for (q, m) in solids.iter().enumerate() {
                if !m.slip_normal.is_empty() {
                    for c in 0..n {
                        s.solid_normal[c * ns + q] = m.slip_normal[c];
                    }
                }
            }
        }
        let st = &self.state;
        let thermal = self.config.thermal;
        let absent = &self.absent_energy;
        let mass_all = &mut s.mass_all;
        let vel = &mut s.vel;
        let espec = &mut s.espec;
        let changed = (
            mass_all.par_chunks_mut(nmt),
            vel.par_chunks_mut(3 * nmt),
            espec.par_chunks_mut(nm),
        )
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .enumerate()
            .map(|(c, (ma, ve, es))| {
                let mut changed = false;
                for k in 0..nm {
                    let i = c * nm + k;
                    let m = st.mass[i];
                    let (m_old, e_old) = (ma[k].to_bits(), es[k].to_bits());
                    ma[k] = m;
                    let inv = if m > 0.0 { 1.0 / m } else { 0.0 };
                    let mut ke = 0.0;
                    for d in 0..3 {
                        let u = st.momentum[i * 3 + d] * inv;
                        ve[k * 3 + d] = u;
                        ke += u * u;
                    }
                    es[k] = if thermal && m > 0.0 {
                        st.energy[i] * inv - 0.5 * ke
                    } else {
                        absent[k]
                    };
                    if thermal && m > 0.0 && !(es[k] > 0.0) {
                        // A trace of a material (below 1e-3 of the cell's mass, the
                        // Lagrangian materials' included) whose carried energy went
                        // non-positive through round-off of its small mass: it takes part in
                        // this equilibration at its reference energy (the state is not
                        // changed, so energy stays conserved). Seen: 6e-10 kg of air at
                        // -2.9e8 J/kg beside 1.2e-6 kg of water in a cell the water's jet
                        // had nearly emptied; 1e-9 kg of air beside 16 g of steel.
                        let cell_mass: f64 = st.mass[c * nm..(c + 1) * nm].iter().sum::<f64>()
                            + ma[nm..].iter().sum::<f64>();
                        if m < 1e-3 * cell_mass {
                            es[k] = absent[k];
                        }
                    }
                    changed |= m_old != m.to_bits() || e_old != es[k].to_bits();
                }
                changed
            })
            .reduce(|| false, |a, b| a || b);
        Ok(changed || fresh)
    }

    /// Equilibration of every cell (parallel); fills theta, rho0, kappa, sound, p_eq, void,
    /// rho_mix, sum_tk. The lowest failing cell is reported.
    fn equilibrate(
        &mut self,
        solids: &[LagrangianMaterial],
        allow_empty: bool,
    ) -> Result<(), IceError> {
        let nm = self.num_materials();
        let ns = solids.len();
        let l = &self.layout;
        let s = &mut self.scratch;
        let nmt = s.nmt;
        let eos = &self.eos;
        let absent = &self.absent_energy;
        let guess = &self.state.pressure;
        let cav = self.config.cavitation.map(|c| c.pressure);
        let max_it = self.config.equilibration_max_iterations;
        let (mass_all, espec, solid_vol, solid_pref, solid_kappa) = (
            &s.mass_all,
            &s.espec,
            &s.solid_vol,
            &s.solid_pref,
            &s.solid_kappa,
        );
        let materials = &self.materials;
        let state_volume = &self.state.volume;
        let fill_solids = |sol: &mut [SolidInCell; MAX_MATERIALS], c: usize, v: f64| {
            for q in 0..ns {
                let j = c * ns + q;
                sol[q] = SolidInCell {
                    theta0: solid_vol[j] / v,
                    kappa: solid_kappa[q],
                    p_ref: solid_pref[j],
                    mass: mass_all[c * nmt + nm + q],
                };
            }
        };
        let cell = |c: usize,
                    rho0: &mut [f64],
                    theta: &mut [f64],
                    kappa: &mut [f64],
                    sound: &mut [f64],
                    p_eq: &mut f64,
                    void: &mut f64,
                    rho_mix: &mut f64,
                    sum_tk: &mut f64,
                    iters: &mut u32|
         -> Option<(usize, IceError)> {
            let v = l.volume(c);
            // One Eulerian material, nothing else: its EOS at (m / V, e) is the cell's
            // state (the same arithmetic as `equilibrate_cell`, which handles every failure).
            if nmt == 1 && cav.is_none() && mass_all[c] > 0.0 {
                let rho = mass_all[c] / v;
                if let Ok(pp) = eos[0].partials(rho, espec[c]) {
                    let c2 = pp.sound_speed_squared(rho);
                    if c2 > 0.0 && c2.is_finite() {
                        rho0[0] = rho;
                        kappa[0] = 1.0 / (rho * c2);
                        sound[0] = c2.sqrt();
                        theta[0] = 1.0;
                        *p_eq = pp.pressure;
                        *void = 0.0;
                        *iters = 0;
                        *rho_mix = mass_all[c] / v;
                        *sum_tk = kappa[0];
                        return None;
                    }
                }
            }
            let mut sol = [SolidInCell {
                theta0: 0.0,
                kappa: 0.0,
                p_ref: 0.0,
                mass: 0.0,
            }; MAX_MATERIALS];
            if ns > 0 {
                fill_solids(&mut sol, c, v);
            }
            let inp = CellInput {
                eos,
                mass: &mass_all[c * nmt..c * nmt + nm],
                energy: &espec[c * nm..(c + 1) * nm],
                absent_energy: absent,
                solids: &sol[..ns],
                volume: v,
                guess: guess[c],
                cavitation: cav,
                max_iterations: max_it,
                allow_empty,
            };
            let mut out = MaterialOut {
                rho0,
                theta,
                kappa,
                sound,
            };
            match equilibrate_cell(&inp, &mut out) {
                Ok(r) => {
                    *p_eq = r.pressure;
                    *void = r.void_fraction;
                    *iters = 0;
                    let mut rm = 0.0;
                    let mut tk = 0.0;
                    for k in 0..nmt {
                        rm += mass_all[c * nmt + k];
                        tk += out.theta[k] * out.kappa[k];
                    }
                    *rho_mix = rm / v;
                    *sum_tk = tk;
                    None
                }
                Err(f) => {
                    let mats = (0..nm)
                        .filter(|&k| mass_all[c * nmt + k] > 0.0)
                        .map(|k| MaterialCellState {
                            name: materials[k].name.clone(),
                            mass: mass_all[c * nmt + k],
                            specific_energy: if eos[k].is_barotropic() {
                                f64::NAN
                            } else {
                                espec[c * nm + k]
                            },
                            volume_fraction: state_volume[c * nm + k] / v,
                        })
                        .collect();
                    Some((
                        c,
                        IceError::Equilibration {
                            cell: l.coords(c),
                            iterations: f.iterations,
                            last_pressure: f.last_pressure,
                            residual: f.residual,
                            reason: {
                                // the Lagrangian materials' part of the cell and the guess
                                let mut r = f.reason;
                                for q in sol[..ns].iter().filter(|q| q.theta0 > 0.0) {
                                    r += &format!(
                                        "; solid: volume fraction {:e} at {:e} Pa, \
                                         compressibility {:e} 1/Pa, mass {:e} kg",
                                        q.theta0, q.p_ref, q.kappa, q.mass
                                    );
                                }
                                r + &format!("; starting pressure {:e} Pa", guess[c])
                            },
                            materials: mats,
                        },
                    ))
                }
            }
        };
        // Blocks of cells: little per-item overhead of the parallel iterator.
        const BLOCK: usize = 128;
        let failure = (
            s.rho0.par_chunks_mut(nmt * BLOCK),
            s.theta.par_chunks_mut(nmt * BLOCK),
            s.kappa.par_chunks_mut(nmt * BLOCK),
            s.sound.par_chunks_mut(nmt * BLOCK),
            s.p_eq.par_chunks_mut(BLOCK),
            s.void.par_chunks_mut(BLOCK),
            s.rho_mix.par_chunks_mut(BLOCK),
            s.sum_tk.par_chunks_mut(BLOCK),
            s.eq_iters.par_chunks_mut(BLOCK),
        )
            .into_par_iter()
            .with_min_len((MIN_LEN / BLOCK).max(1))
            .enumerate()
            .filter_map(
                |(b, (rho0, theta, kappa, sound, p_eq, void, rho_mix, sum_tk, iters))| {
                    for j in 0..p_eq.len() {
                        let r = j * nmt..(j + 1) * nmt;
                        if let Some(e) = cell(
                            b * BLOCK + j,
                            &mut rho0[r.clone()],
                            &mut theta[r.clone()],
                            &mut kappa[r.clone()],
                            &mut sound[r],
                            &mut p_eq[j],
                            &mut void[j],
                            &mut rho_mix[j],
                            &mut sum_tk[j],
                            &mut iters[j],
                        ) {
                            return Some(e);
                        }
                    }
                    None
                },
            )
            .min_by_key(|(c, _)| *c);
        match failure {
            Some((_, e)) => Err(e),
            None => Ok(()),
        }
    }

    /// Advances the Eulerian materials by `dt`, with the Lagrangian materials `solids` taking
    /// part in the equilibration, the pressure change, the pressure force and the exchange;
    /// their `velocity_change` and `volume_change` are written (see [`crate::coupling`]).
    /// The same as [`IceSolver::step_to_advection`] followed by [`IceSolver::finish_step`].
    pub fn step(
        &mut self,
        dt: f64,
        solids: &mut [LagrangianMaterial],
    ) -> Result<StepReport, IceError> {
        let report = self.step_to_advection(dt, solids)?;
        self.finish_step(solids)?;
        Ok(report)
    }

    /// The step up to the advection (equilibration, face velocities, pressure change,
    /// pressure force, exchange): the Lagrangian materials' `velocity_change` and
    /// `volume_change` are written. The coupling layer then moves its points and may set each
    /// material's `face_volume_flux` from their actual motion before [`IceSolver::finish_step`]
    /// advects the Eulerian materials.
    pub fn step_to_advection(
        &mut self,
        dt: f64,
        solids: &mut [LagrangianMaterial],
    ) -> Result<StepReport, IceError> {
        self.scratch.pending_dt = None;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(IceError::Setup(format!(
                "time step must be finite and > 0, got {dt}"
            )));
        }
        let _span = tracing::trace_span!("ice_step", dt).entered();
        self.step_start.begin(
            self.state.time,
            self.boundary_impulse,
            self.boundary_outflow,
            self.energy_floor_added,
        );
        let changed = self.prepare(solids)?;
        let reuse = self.scratch.eq_valid
            && !changed
            && solids.is_empty()
            && self.scratch.eq_guess.len() == self.state.pressure.len()
            && self
                .scratch
                .eq_guess
                .iter()
                .zip(&self.state.pressure)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        self.scratch.eq_valid = false;
        if !reuse {
            self.equilibrate(solids, false)?;
        }
        let mut report = StepReport {
            max_void_fraction: self.scratch.void.iter().cloned().fold(0.0, f64::max),
            ..StepReport::default()
        };
        self.face_velocities(dt);
        self.pressure_change(dt, &mut report)?;
        self.face_pressures();
        self.lagrangian_step(dt);
        // Hand back the Lagrangian materials' changes.
        let ns = solids.len();
        let s = &self.scratch;
        for (q, m) in solids.iter_mut().enumerate() {
            for c in 0..self.layout.num_cells() {
                let j = c * ns + q;
                m.velocity_change[c] = [
                    s.solid_dvel[j * 3],
                    s.solid_dvel[j * 3 + 1],
                    s.solid_dvel[j * 3 + 2],
                ];
                m.volume_change[c] = s.solid_dvol[j];
            }
        }
        self.scratch.pending_dt = Some(dt);
        Ok(report)
    }

    /// Completes the step begun by [`IceSolver::step_to_advection`]: the advection of the
    /// Eulerian materials (with the Lagrangian materials' `face_volume_flux` where every one
    /// of them gives it) and the end-of-step pressure. `solids` are the same materials.
    pub fn finish_step(&mut self, solids: &[LagrangianMaterial]) -> Result<(), IceError> {
        let dt = self.scratch.pending_dt.take().ok_or_else(|| {
            IceError::Setup("finish_step without a step_to_advection before it".into())
        })?;
        let (n, ns) = (self.layout.num_cells(), solids.len());
        if self.scratch.nmt != self.num_materials() + ns {
            return Err(IceError::Setup(format!(
                "finish_step with {ns} Lagrangian materials, the step began with {}",
                self.scratch.nmt - self.num_materials()
            )));
        }
        for m in solids {
            m.validate(n, self.layout.nfaces)?;
        }
        let s = &mut self.scratch;
        let all_fluxes = !solids.is_empty()
            && solids
                .iter()
                .all(|m| m.face_volume_flux.iter().any(|f| !f.is_empty()));
        for a in 0..3 {
            s.solid_face_flux[a].clear();
            if all_fluxes {
                let nf = self.layout.nfaces[a];
                s.solid_face_flux[a].resize(nf * ns, 0.0);
                for (q, m) in solids.iter().enumerate() {
                    for (f, x) in m.face_volume_flux[a].iter().enumerate() {
                        s.solid_face_flux[a][f * ns + q] = *x;
                    }
                }
            }
        }
        self.advect(dt)?;
        std::mem::swap(&mut self.state.pressure, &mut self.scratch.p_new);
        self.step_start.pressure_swapped();
        self.step_start
            .set_void_fraction(&mut self.state, &self.scratch.void);
        self.state.time += dt;
        Ok(())
    }

    /// Whether each step keeps the state it started from, so that [`IceSolver::undo_step`]
    /// can put it back. Nothing is copied (the advection writes the new state into a second
    /// set of arrays and swaps them in); the cost is the memory of a second state. Off by
    /// default.
    pub fn keep_step_start(&mut self, keep: bool) {
        self.step_start.keep = keep;
        self.step_start.commit();
    }

    /// Puts back the state, boundary impulse, outflow and energy floor from before the step
    /// begun last ([`IceSolver::step`] or [`IceSolver::step_to_advection`]), whether it failed
    /// part way or completed, when the start is kept ([`IceSolver::keep_step_start`]) and no
    /// [`IceSolver::commit_step`] came after it. Returns whether it did.
    pub fn undo_step(&mut self) -> bool {
        let Some((impulse, outflow, floor)) = self
            .step_start
            .undo(&mut self.state, &mut self.scratch.p_new)
        else {
            return false;
        };
        self.boundary_impulse = impulse;
        self.boundary_outflow = outflow;
        self.energy_floor_added = floor;
        self.scratch.pending_dt = None;
        self.scratch.eq_valid = false;
        true
    }

    /// Accepts the step begun last: [`IceSolver::undo_step`] has nothing to undo until the
    /// next step begins.
    pub fn commit_step(&mut self) {
        self.step_start.commit();
    }

    /// Face velocities per material (METHOD 5a.2) and the face volume fluxes.
    fn face_velocities(&mut self, dt: f64) {
        let nm = self.materials.len();
        let l = &self.layout;
        let s = &mut self.scratch;
        let nmt = s.nmt;
        let implicit = matches!(self.config.pressure, PressureFormulation::Implicit { .. });
        let g = self.config.gravity;
        let exchange = &self.config.exchange;
        // The face weights of the exchange (and of the implicit mixture volume).
        let need_face_weights = nmt > 1 || implicit;
        for a in 0..3 {
            let nf = l.nfaces[a];
            if s.uf[a].len() != nf * nmt {
                s.uf[a] = vec![0.0; nf * nmt];
            }
            if s.vflux[a].len() != nf {
                s.vflux[a] = vec![0.0; nf];
            }
            let vh_len = if implicit { nf * nmt } else { 0 };
            if s.vh[a].len() != vh_len {
                s.vh[a] = vec![0.0; vh_len];
            }
            if nf == 0 {
                continue;
            }
            let (mass_all, vel, rho0, theta, p_eq) =
                (&s.mass_all, &s.vel, &s.rho0, &s.theta, &s.p_eq);
            let (solid_normal, solid_any) = (&s.solid_normal, &s.solid_any);
            let ns = nmt - nm;
            let (uf, vflux, vh) = (&mut s.uf[a], &mut s.vflux[a], &mut s.vh[a]);
            let dx = l.dx[a];
            let inv_dx = 1.0 / dx;
            let body = |ijk: [usize; 3], ufc: &mut [f64], vfl: &mut f64, vhc: &mut [f64]| {
                let (left, right) = l.face_cells(a, ijk);
                let mut flux = 0.0;
                match (left, right) {
                    (Some(lc), Some(rc)) if nmt == 1 && !implicit => {
                        // One material, explicit: the same formulas without the exchange.
                        let (vl, vr) = (l.volume(lc), l.volume(rc));
                        let (rl, rr) = (mass_all[lc] * vr, mass_all[rc] * vl);
                        let adv = if rl + rr > 0.0 {
                            (rl * vel[lc * 3 + a] + rr * vel[rc * 3 + a]) / (rl + rr)
                        } else {
                            0.0
                        };
                        let vhk = 2.0 / (rho0[lc] + rho0[rc]);
                        let w = adv - dt * vhk * ((p_eq[rc] - p_eq[lc]) * inv_dx) + dt * g[a];
                        ufc[0] = w;
                        flux = w * if w > 0.0 { theta[lc] } else { theta[rc] };
                    }
                    (Some(lc), Some(rc)) => {
                        let (vl, vr) = (l.volume(lc), l.volume(rc));
                        let dpdx = (p_eq[rc] - p_eq[lc]) * inv_dx;
                        let mut u = [0.0f64; MAX_MATERIALS];
                        let mut wmass = [0.0; MAX_MATERIALS];
                        for k in 0..nmt {
                            let (il, ir) = (lc * nmt + k, rc * nmt + k);
                            let (ml, mr) = (mass_all[il], mass_all[ir]);
                            // Density-weighted advected velocity (cell densities m / V).
                            let (rl, rr) = (ml * vr, mr * vl);
                            let adv = if rl + rr > 0.0 {
                                (rl * vel[il * 3 + a] + rr * vel[ir * 3 + a]) / (rl + rr)
                            } else {
                                0.0
                            };
                            // Harmonic mean of the specific volumes, 2 / (rho0_l + rho0_r).
                            // A Lagrangian material absent on one side (its micro-density
                            // there is a placeholder) takes the present side's alone.
                            let (rl0, rr0) =
                                lagrangian_face_densities(k >= nm, ml, mr, rho0[il], rho0[ir]);
                            let vhk = 2.0 / (rl0 + rr0);
                            if implicit {
                                vhc[k] = vhk;
                            }
                            u[k] = adv - dt * vhk * dpdx + dt * g[a];
                            if need_face_weights {
                                wmass[k] = 0.5 * (ml / vl + mr / vr);
                            }
                        }
                        let slip_here =
                            !solid_normal.is_empty() && (solid_any[lc] || solid_any[rc]);
                        // A single material has nothing to exchange with.
                        if nmt > 1 && !slip_here && matches!(exchange, MomentumExchange::Infinite) {
                            // the mass-weighted common velocity (as `exchange_velocities`,
                            // in the face-normal component only)
                            let mt: f64 = wmass[..nmt].iter().sum();
                            if mt > 0.0 {
                                let mut sum = 0.0;
                                for k in 0..nmt {
                                    sum += wmass[k] * u[k];
                                }
                                let common = sum / mt;
                                for v in u[..nmt].iter_mut() {
                                    *v = common;
                                }
                            }
                        } else if nmt > 1 {
                            let mut wth = [0.0; MAX_MATERIALS];
                            let mut wrho = [0.0; MAX_MATERIALS];
                            let mut u3 = [[0.0f64; 3]; MAX_MATERIALS];
                            for k in 0..nmt {
                                let (il, ir) = (lc * nmt + k, rc * nmt + k);
                                wth[k] = 0.5 * (theta[il] + theta[ir]);
                                let (rl0, rr0) = lagrangian_face_densities(
                                    k >= nm,
                                    mass_all[il],
                                    mass_all[ir],
                                    rho0[il],
                                    rho0[ir],
                                );
                                wrho[k] = 0.5 * (rl0 + rr0);
                                u3[k][0] = u[k];
                            }
                            if slip_here {
                                let mut weight = [1.0; MAX_MATERIALS];
                                // the locked group: the fluids and the Lagrangian materials
                                // locked on both sides (plates, bodies' interiors)
                                let locked = |k: usize| {
                                    k < nm
                                        || (solid_normal[lc * ns + k - nm] == [0.0; 3]
                                            && solid_normal[rc * ns + k - nm] == [0.0; 3])
                                };
                                let (mf, tf) = (0..nmt)
                                    .filter(|&k| locked(k))
                                    .fold((0.0, 0.0), |acc, k| (acc.0 + wmass[k], acc.1 + wth[k]));
                                let rho_fluid = if tf > 0.0 { mf / tf } else { 0.0 };
                                for q in 0..ns {
                                    if !slips_against(rho_fluid, tf, wrho[nm + q]) {
                                        continue;
                                    }
                                    weight[nm + q] = surface_reach(wth[nm + q])
                                        * face_slip_weight(
                                            a,
                                            [
                                                (
                                                    mass_all[lc * nmt + nm + q],
                                                    solid_normal[lc * ns + q],
                                                ),
                                                (
                                                    mass_all[rc * nmt + nm + q],
                                                    solid_normal[rc * ns + q],
                                                ),
                                            ],
                                        );
                                }
                                exchange_face_with_slip(
                                    &wmass[..nmt],
                                    &weight[..nmt],
                                    &mut u3[..nmt],
                                );
                            } else {
                                exchange_velocities(
                                    exchange,
                                    dt,
                                    &wmass[..nmt],
                                    &wth[..nmt],
                                    &wrho[..nmt],
                                    &mut u3[..nmt],
                                );
                            }
                            for k in 0..nmt {
                                u[k] = u3[k][0];
                            }
                        }
                        if implicit && matches!(exchange, MomentumExchange::Infinite) {
                            // Infinite exchange moves the materials together: the Dp gradient
                            // acts on the common velocity through the mass-weighted specific
                            // volume (1 / mixture density).
                            let (mut num, mut den) = (0.0, 0.0);
                            for k in 0..nmt {
                                num += wmass[k] * vhc[k];
                                den += wmass[k];
                            }
                            if den > 0.0 {
                                for v in vhc[..nmt].iter_mut() {
                                    *v = num / den;
                                }
                            }
                        }
                        for k in 0..nmt {
                            let w = u[k];
                            ufc[k] = w;
                            let th = if w > 0.0 {
                                theta[lc * nmt + k]
                            } else {
                                theta[rc * nmt + k]
                            };
                            flux += th * w;
                        }
                    }
                    (Some(cc), None) | (None, Some(cc)) => {
                        let upper = right.is_none();
                        if l.boundary(a, upper).is_reflective() {
                            for k in 0..nmt {
                                ufc[k] = 0.0;
                                if implicit {
                                    vhc[k] = 0.0;
                                }
                            }
                        } else {
                            // Outflow: zero-gradient ghost, no pressure gradient across the face.
                            let mut w0 = [[0.0f64; 3]; MAX_MATERIALS];
                            let mut wmass = [0.0; MAX_MATERIALS];
                            for k in 0..nmt {
                                let i = cc * nmt + k;
                                w0[k][0] = vel[i * 3 + a] + dt * g[a];
                                wmass[k] = mass_all[i];
                            }
                            exchange_velocities(
                                exchange,
                                dt,
                                &wmass[..nmt],
                                &theta[cc * nmt..cc * nmt + nmt],
                                &rho0[cc * nmt..cc * nmt + nmt],
                                &mut w0[..nmt],
                            );
                            for k in 0..nmt {
                                ufc[k] = w0[k][0];
                                flux += theta[cc * nmt + k] * w0[k][0];
                                if implicit {
                                    vhc[k] = 0.0;
                                }
                            }
                        }
                    }
                    (None, None) => {}
                }
                *vfl = flux;
            };
            // Rows of faces along x: contiguous access, one index division per row.
            let [d0, d1, _] = l.fdim[a];
            let rows = (MIN_LEN / d0).max(1);
            if implicit {
                (
                    uf.par_chunks_mut(nmt * d0),
                    vflux.par_chunks_mut(d0),
                    vh.par_chunks_mut(nmt * d0),
                )
                    .into_par_iter()
                    .with_min_len(rows)
                    .enumerate()
                    .for_each(|(r, (ufr, vfr, vhr))| {
                        let (j, kk) = (r % d1, r / d1);
                        for (i, ((ufc, vfl), vhc)) in ufr
                            .chunks_mut(nmt)
                            .zip(vfr.iter_mut())
                            .zip(vhr.chunks_mut(nmt))
                            .enumerate()
                        {
                            body([i, j, kk], ufc, vfl, vhc);
                        }
                    });
            } else {
                (uf.par_chunks_mut(nmt * d0), vflux.par_chunks_mut(d0))
                    .into_par_iter()
                    .with_min_len(rows)
                    .enumerate()
                    .for_each(|(r, (ufr, vfr))| {
                        let (j, kk) = (r % d1, r / d1);
                        for (i, (ufc, vfl)) in ufr.chunks_mut(nmt).zip(vfr.iter_mut()).enumerate() {
                            body([i, j, kk], ufc, vfl, &mut []);
                        }
                    });
            }
            // Thin walls: every material crosses a closed face at the wall's own velocity,
            // and the pressure change cannot drive flow through it.
            for &(f, q) in &s.wall_faces[a] {
                let ijk = l.face_coords(a, f);
                let (Some(lc), Some(rc)) = l.face_cells(a, ijk) else {
                    continue;
                };
                let k = nm + q;
                let (il, ir) = (lc * nmt + k, rc * nmt + k);
                let (ml, mr) = (s.mass_all[il], s.mass_all[ir]);
                if !(ml + mr > 0.0) {
                    continue;
                }
                let w = (ml * s.vel[il * 3 + a] + mr * s.vel[ir * 3 + a]) / (ml + mr) + dt * g[a];
                let mut flux = 0.0;
                for k in 0..nmt {
                    s.uf[a][f * nmt + k] = w;
                    if implicit {
                        s.vh[a][f * nmt + k] = 0.0;
                    }
                    let th = if w > 0.0 {
                        s.theta[lc * nmt + k]
                    } else {
                        s.theta[rc * nmt + k]
                    };
                    flux += th * w;
                }
                s.vflux[a][f] = flux;
            }
        }
    }

    /// Net outward volume flux `sum_f A_f U_f n_f` of cell `c` (times dt: the volume change).
    #[inline]
    fn net_volume_flux(l: &Layout, vflux: &[Vec<f64>; 3], c: usize) -> f64 {
        let ijk = l.coords(c);
        let mut div = 0.0;
        for a in 0..3 {
            if l.active[a] {
                let mut hi = ijk;
                hi[a] += 1;
                div += l.face_area(a, hi) * vflux[a][l.face(a, hi)]
                    - l.face_area(a, ijk) * vflux[a][l.face(a, ijk)];
            }
        }
        div
    }

    /// Pressure change (explicit, or implicit with the face-velocity correction).
    fn pressure_change(&mut self, dt: f64, report: &mut StepReport) -> Result<(), IceError> {
        let l = &self.layout;
        let n = l.num_cells();
        let s = &mut self.scratch;
        if s.dp.len() != n {
            s.dp = vec![0.0; n];
            s.p_new = vec![0.0; n];
        }
        let cav = self.config.cavitation.map(|c| c.pressure);
        match self.config.pressure {
            PressureFormulation::Explicit => {
                let (vflux, sum_tk, void) = (&s.vflux, &s.sum_tk, &s.void);
                s.dp.par_iter_mut()
                    .with_min_len(MIN_LEN)
                    .enumerate()
                    .for_each(|(c, dp)| {
                        *dp = if void[c] > 0.0 || !(sum_tk[c] > 0.0) {
                            0.0
                        } else {
                            -dt * Self::net_volume_flux(l, vflux, c) / (l.volume(c) * sum_tk[c])
                        };
                    });
            }
            PressureFormulation::Implicit {
                tolerance,
                max_iterations,
                preconditioner,
            } => {
                let nmt = s.nmt;
                // Face coefficients w_f = A_f / dx sum_m theta_m,up vh_m.
                let mut wf: [Vec<f64>; 3] = Default::default();
                for a in 0..3 {
                    let nf = l.nfaces[a];
                    let mut w = vec![0.0; nf];
                    if nf > 0 {
                        let (uf, vh, theta) = (&s.uf[a], &s.vh[a], &s.theta);
                        w.par_iter_mut()
                            .with_min_len(MIN_LEN)
                            .enumerate()
                            .for_each(|(f, wv)| {
                                let ijk = l.face_coords(a, f);
                                if let (Some(lc), Some(rc)) = l.face_cells(a, ijk) {
                                    let mut sum = 0.0;
                                    for k in 0..nmt {
                                        let u = uf[f * nmt + k];
                                        let th = if u > 0.0 {
                                            theta[lc * nmt + k]
                                        } else if u < 0.0 {
                                            theta[rc * nmt + k]
                                        } else {
                                            0.5 * (theta[lc * nmt + k] + theta[rc * nmt + k])
                                        };
                                        sum += th * vh[f * nmt + k];
                                    }
                                    *wv = l.face_area(a, ijk) / l.dx[a] * sum;
                                }
                            });
                    }
                    wf[a] = w;
                }
                let diag: Vec<f64> = (0..n)
                    .into_par_iter()
                    .with_min_len(MIN_LEN)
                    .map(|c| {
                        if s.void[c] > 0.0 {
                            f64::INFINITY
                        } else {
                            l.volume(c) * s.sum_tk[c] / (dt * dt)
                        }
                    })
                    .collect();
                let rhs: Vec<f64> = (0..n)
                    .into_par_iter()
                    .with_min_len(MIN_LEN)
                    .map(|c| {
                        if s.void[c] > 0.0 {
                            0.0
                        } else {
                            -Self::net_volume_flux(l, &s.vflux, c) / dt
                        }
                    })
                    .collect();
                let system = PressureSystem {
                    layout: l,
                    face_weight: &wf,
                    diag_extra: &diag,
                };
                let (iters, res) = solve_pressure_system(
                    &system,
                    preconditioner,
                    &rhs,
                    &mut s.dp,
                    tolerance,
                    max_iterations,
                )?;
                report.pressure_iterations = iters;
                report.pressure_residual = res;
                // Correct the face velocities and fluxes with the gradient of Dp.
                for a in 0..3 {
                    if l.nfaces[a] == 0 {
                        continue;
                    }
                    let (dp, theta) = (&s.dp, &s.theta);
                    let dx = l.dx[a];
                    (
                        s.uf[a].par_chunks_mut(nmt),
                        s.vflux[a].par_iter_mut(),
                        s.vh[a].par_chunks(nmt),
                    )
                        .into_par_iter()
                        .with_min_len(MIN_LEN)
                        .enumerate()
                        .for_each(|(f, (ufc, vfl, vhc))| {
                            let ijk = l.face_coords(a, f);
                            if let (Some(lc), Some(rc)) = l.face_cells(a, ijk) {
                                let g = (dp[rc] - dp[lc]) / dx;
                                let mut flux = 0.0;
                                for k in 0..nmt {
                                    let w = ufc[k] - dt * vhc[k] * g;
                                    ufc[k] = w;
                                    let th = if w > 0.0 {
                                        theta[lc * nmt + k]
                                    } else {
                                        theta[rc * nmt + k]
                                    };
                                    flux += th * w;
                                }
                                *vfl = flux;
                            }
                        });
                }
            }
        }
        // p^{n+1} = p_eq + Dp, kept within the admissible range of the cell's materials (the
        // linearised Dp can overshoot below, e.g., zero when a gas is present) and above p_cav.
        let (p_eq, dp, void, mass_all) = (&s.p_eq, &s.dp, &s.void, &s.mass_all);
        let nmt = s.nmt;
        let eos = &self.eos;
        s.p_new
            .par_iter_mut()
            .with_min_len(MIN_LEN)
            .enumerate()
            .for_each(|(c, p)| {
                let dpc = if void[c] > 0.0 { 0.0 } else { dp[c] };
                let mut v = p_eq[c] + dpc;
                for (k, e) in eos.iter().enumerate() {
                    if mass_all[c * nmt + k] > 0.0 {
                        v = v.max(crate::equilibration::pressure_floor(e));
                    }
                }
                if let Some(pc) = cav {
                    v = v.max(pc);
                }
                *p = v;
            });
        Ok(())
    }

    /// Density-weighted face pressures of p^{n+1} (METHOD 5a.4) and the boundary impulse.
    fn face_pressures(&mut self) {
        let l = &self.layout;
        let g = self.config.gravity;
        let s = &mut self.scratch;
        for a in 0..3 {
            let nf = l.nfaces[a];
            if s.pf[a].len() != nf {
                s.pf[a] = vec![0.0; nf];
            }
            let (p, rho) = (&s.p_new, &s.rho_mix);
            if nf == 0 {
                continue;
            }
            let [d0, d1, _] = l.fdim[a];
            let face_pressure = |ijk: [usize; 3]| -> f64 {
                match l.face_cells(a, ijk) {
                    (Some(lc), Some(rc)) => {
                        let (rl, rr) = (rho[lc], rho[rc]);
                        if rl + rr > 0.0 {
                            (p[lc] * rr + p[rc] * rl) / (rl + rr)
                        } else {
                            0.5 * (p[lc] + p[rc])
                        }
                    }
                    // Boundary face: the cell pressure extrapolated hydrostatically half a
                    // cell (a fluid at rest under gravity is then in discrete equilibrium).
                    (Some(cc), None) => p[cc] + 0.5 * rho[cc] * g[a] * l.dx[a],
                    (None, Some(cc)) => p[cc] - 0.5 * rho[cc] * g[a] * l.dx[a],
                    (None, None) => 0.0,
                }
            };
            s.pf[a]
                .par_chunks_mut(d0)
                .with_min_len((MIN_LEN / d0).max(1))
                .enumerate()
                .for_each(|(r, row)| {
                    let (j, kk) = (r % d1, r / d1);
                    for (i, pf) in row.iter_mut().enumerate() {
                        *pf = face_pressure([i, j, kk]);
                    }
                });
        }
    }

    /// Momentum sources and exchange, Lagrangian volume and energy (METHOD 5a.4-5).
    fn lagrangian_step(&mut self, dt: f64) {
        let nm = self.num_materials();
        let l = &self.layout;
        let n = l.num_cells();
        let thermal = self.config.thermal;
        let g = self.config.gravity;
        let exchange = &self.config.exchange;
        let s = &mut self.scratch;
        let nmt = s.nmt;
        let ns = nmt - nm;
        let resize = |v: &mut Vec<f64>, len: usize| {
            if v.len() != len {
                *v = vec![0.0; len];
            }
        };
        resize(&mut s.vel_l, n * nmt * 3);
        resize(&mut s.mom_l, n * nm * 3);
        resize(&mut s.vol_l, n * nm);
        resize(&mut s.en_l, if thermal { n * nm } else { 0 });
        let st = &self.state;
        let void = &s.void;
        let (mass_all, vel, theta, kappa, rho0, pf, vflux, dp, p_eq, solid_acc, solid_any) = (
            &s.mass_all,
            &s.vel,
            &s.theta,
            &s.kappa,
            &s.rho0,
            &s.pf,
            &s.vflux,
            &s.dp,
            &s.p_eq,
            &s.solid_acc,
            &s.solid_any,
        );
        let solid_normal = &s.solid_normal;
        let en_chunk = if thermal { nm } else { 1 };
        // Placeholders for absent per-cell data (one untouched element per cell; calloc'd
        // zero pages, so they cost neither page faults nor bandwidth).
        let mut dummy = Vec::new();
        let en_l: &mut Vec<f64> = if thermal { &mut s.en_l } else { &mut dummy };
        if !thermal {
            *en_l = vec![0.0; n];
        }
        let dvel_chunk = (3 * ns).max(1);
        let dvol_chunk = ns.max(1);
        let (mut dvel_dummy, mut dvol_dummy) = if ns > 0 {
            (Vec::new(), Vec::new())
        } else {
            (vec![0.0; n], vec![0.0; n])
        };
        let (solid_dvel, solid_dvol): (&mut Vec<f64>, &mut Vec<f64>) = if ns > 0 {
            (&mut s.solid_dvel, &mut s.solid_dvol)
        } else {
            (&mut dvel_dummy, &mut dvol_dummy)
        };
        let inv_dx = l.dx.map(|d| 1.0 / d);
        let mut barotropic = [false; MAX_MATERIALS];
        for (k, m) in self.materials.iter().enumerate() {
            barotropic[k] = m.eos.is_barotropic();
        }
        let cell = |c: usize,
                    vl: &mut [f64],
                    ml: &mut [f64],
                    vol: &mut [f64],
                    en: &mut [f64],
                    sdv: &mut [f64],
                    sdvol: &mut [f64]| {
            let v = l.volume(c);
            let ijk = l.coords(c);
            let base = c * nmt;
            let mut grad = [0.0; 3];
            let mut work = 0.0;
            for a in 0..3 {
                if l.active[a] {
                    let mut hi = ijk;
                    hi[a] += 1;
                    let (fl, fh) = (l.face(a, ijk), l.face(a, hi));
                    grad[a] = (pf[a][fh] - pf[a][fl]) * inv_dx[a];
                    work -= dt
                        * (l.face_area(a, hi) * pf[a][fh] * vflux[a][fh]
                            - l.face_area(a, ijk) * pf[a][fl] * vflux[a][fl]);
                }
            }
            // The pressure force on the cell is shared by volume fraction. In a cavitated
            // cell the void takes its share (and transmits no force): a trace of liquid
            // left in a void must not receive the whole cell's force.
            let theta_sum: f64 = if void[c] > 0.0 {
                1.0
            } else {
                theta[base..base + nmt].iter().sum()
            };
            let mut u = [[0.0f64; 3]; MAX_MATERIALS];
            for k in 0..nmt {
                let i = base + k;
                let m = mass_all[i];
                for d in 0..3 {
                    u[k][d] = vel[i * 3 + d];
                }
                if m > 0.0 {
                    // The material's share of the pressure force per unit mass.
                    let share = -v * (theta[i] / theta_sum) / m;
                    for d in 0..3 {
                        let mut acc = share * grad[d] + g[d];
                        if k >= nm {
                            acc += solid_acc[(c * ns + k - nm) * 3 + d];
                        }
                        u[k][d] += dt * acc;
                    }
                }
            }
            if !solid_normal.is_empty() && solid_any[c] {
                let mut normal = [[0.0; 3]; MAX_MATERIALS];
                normal[nm..nmt].copy_from_slice(&solid_normal[c * ns..(c + 1) * ns]);
                // the locked group: the fluids and the locked Lagrangian materials (plates,
                // bodies' interiors)
                let (mf, tf) = (0..nmt)
                    .filter(|&k| normal[k] == [0.0; 3])
                    .fold((0.0, 0.0), |acc, k| {
                        (acc.0 + mass_all[base + k], acc.1 + theta[base + k])
                    });
                let rho_fluid = if tf > 0.0 { mf / (v * tf) } else { 0.0 };
                let mut reach = [1.0; MAX_MATERIALS];
                for q in nm..nmt {
                    if !slips_against(rho_fluid, tf, rho0[base + q]) {
                        normal[q] = [0.0; 3];
                    }
                    reach[q] = surface_reach(theta[base + q] / theta_sum);
                }
                exchange_with_slip(
                    &mass_all[base..base + nmt],
                    &normal[..nmt],
                    &reach[..nmt],
                    &mut u[..nmt],
                );
            } else {
                exchange_velocities(
                    exchange,
                    dt,
                    &mass_all[base..base + nmt],
                    &theta[base..base + nmt],
                    &rho0[base..base + nmt],
                    &mut u[..nmt],
                );
            }
            let dpc = dp[c];
            let mut dke_total = 0.0;
            for k in 0..nmt {
                for d in 0..3 {
                    vl[k * 3 + d] = u[k][d];
                }
            }
            for k in 0..nm {
                let i = base + k;
                let m = mass_all[i];
                for d in 0..3 {
                    ml[k * 3 + d] = m * u[k][d];
                }
                vol[k] = if m > 0.0 {
                    v * theta[i] * (1.0 - kappa[i] * dpc)
                } else {
                    0.0
                };
            }
            if thermal {
                let mut dke = [0.0; MAX_MATERIALS];
                for k in 0..nm {
                    let i = base + k;
                    let m = mass_all[i];
                    let mut k2 = 0.0;
                    let mut k1 = 0.0;
                    for d in 0..3 {
                        k2 += u[k][d] * u[k][d];
                        k1 += vel[i * 3 + d] * vel[i * 3 + d];
                    }
                    dke[k] = 0.5 * m * (k2 - k1);
                    dke_total += dke[k];
                }
                // Each material's own isentropic work p dV (trapezoidal pressure), the
                // rest of the conservative cell work (dissipation) shared by mass.
                let p_mid = p_eq[c] + 0.5 * dpc;
                let mut pdv = [0.0; MAX_MATERIALS];
                let mut pdv_total = 0.0;
                let mut m_e = 0.0;
                for k in 0..nm {
                    let i = base + k;
                    if mass_all[i] > 0.0 {
                        pdv[k] = v * theta[i] * kappa[i] * p_mid * dpc;
                        pdv_total += pdv[k];
                        m_e += mass_all[i];
                    }
                }
                let rest = work - dke_total - pdv_total;
                let share = dissipation_shares(
                    rest,
                    |k| mass_all[base + k],
                    |k| barotropic[k],
                    |k| {
                        let i = base + k;
                        let mut k1 = 0.0;
                        for d in 0..3 {
                            k1 += vel[i * 3 + d] * vel[i * 3 + d];
                        }
                        st.energy[c * nm + k] - 0.5 * mass_all[i] * k1
                    },
                    nm,
                    m_e,
                );
                for k in 0..nm {
                    let i = base + k;
                    let old = st.energy[c * nm + k];
                    en[k] = if mass_all[i] <= 0.0 {
                        0.0
                    } else if solid_any[c] {
                        old + dke[k] + pdv[k]
                    } else {
                        old + dke[k] + pdv[k] + share[k] * rest
                    };
                }
            }
            for q in 0..ns {
                let i = base + nm + q;
                for d in 0..3 {
                    sdv[q * 3 + d] = u[nm + q][d] - vel[i * 3 + d];
                }
                sdvol[q] = -v * theta[i] * kappa[i] * dpc;
            }
        };
        // Rows of cells: one item of the parallel iterator per row.
        let n0 = l.n[0];
        let sizes = [3 * nmt, 3 * nm, nm, en_chunk, dvel_chunk, dvol_chunk];
        (
            s.vel_l.par_chunks_mut(sizes[0] * n0),
            s.mom_l.par_chunks_mut(sizes[1] * n0),
            s.vol_l.par_chunks_mut(sizes[2] * n0),
            en_l.par_chunks_mut(sizes[3] * n0),
            solid_dvel.par_chunks_mut(sizes[4] * n0),
            solid_dvol.par_chunks_mut(sizes[5] * n0),
        )
            .into_par_iter()
            .with_min_len((MIN_LEN / n0).max(1))
            .enumerate()
            .for_each(|(r, (vl, ml, vol, en, sdv, sdvol))| {
                for i in 0..n0 {
                    cell(
                        i + n0 * r,
                        &mut vl[i * sizes[0]..(i + 1) * sizes[0]],
                        &mut ml[i * sizes[1]..(i + 1) * sizes[1]],
                        &mut vol[i * sizes[2]..(i + 1) * sizes[2]],
                        &mut en[i * sizes[3]..(i + 1) * sizes[3]],
                        &mut sdv[i * sizes[4]..(i + 1) * sizes[4]],
                        &mut sdvol[i * sizes[5]..(i + 1) * sizes[5]],
                    );
                }
            });
    }

    /// Advection of mass, momentum, volume and energy (METHOD step 7).
    fn advect(&mut self, dt: f64) -> Result<(), IceError> {
        let mut spec_arr = std::mem::take(&mut self.scratch.spec);
        let mut adv_flux = std::mem::take(&mut self.scratch.adv_flux);
        let r = self.advect_with(dt, &mut spec_arr, &mut adv_flux);
        self.scratch.spec = spec_arr;
        self.scratch.adv_flux = adv_flux;
        r
    }

    fn advect_with(
        &mut self,
        dt: f64,
        spec_arr: &mut Vec<f64>,
        adv_flux: &mut [Vec<f64>; 3],
    ) -> Result<(), IceError> {
        let nm = self.num_materials();
        let l = &self.layout;
        let thermal = self.config.thermal;
        let second = self.config.advection == AdvectionOrder::Second;
        let s = &self.scratch;
        let nmt = s.nmt;
        let absent = &self.absent_energy;
        let st = &mut self.state;
        let (mass_all, vel_l, mom_l, vol_l, en_l, rho0) =
            (&s.mass_all, &s.vel_l, &s.mom_l, &s.vol_l, &s.en_l, &s.rho0);
        // Specific quantities of the Lagrangian state: q = [theta, rho0, u, v, w, E].
        let spec = |c: usize, k: usize| -> [f64; 6] {
            let i = c * nm + k;
            let m = mass_all[c * nmt + k];
            let v = l.volume(c);
            let ul = &vel_l[(c * nmt + k) * 3..(c * nmt + k) * 3 + 3];
            if m > 0.0 && vol_l[i] > 0.0 {
                let inv = 1.0 / m;
                let e = if thermal { en_l[i] * inv } else { 0.0 };
                [
                    vol_l[i] / v,
                    m / vol_l[i],
                    mom_l[i * 3] * inv,
                    mom_l[i * 3 + 1] * inv,
                    mom_l[i * 3 + 2] * inv,
                    e,
                ]
            } else {
                let e = absent[k] + 0.5 * (ul[0] * ul[0] + ul[1] * ul[1] + ul[2] * ul[2]);
                [0.0, rho0[c * nmt + k], ul[0], ul[1], ul[2], e]
            }
        };
        let present = |c: usize, k: usize| mass_all[c * nmt + k] > 0.0;
        // The specific values once per cell and material.
        let n = l.num_cells();
        if spec_arr.len() != n * nm * 6 {
            *spec_arr = vec![0.0; n * nm * 6];
        }
        spec_arr
            .par_chunks_mut(nm * 6)
            .with_min_len(MIN_LEN)
            .enumerate()
            .for_each(|(c, out)| {
                for k in 0..nm {
                    out[k * 6..k * 6 + 6].copy_from_slice(&spec(c, k));
                }
            });
        let spec_arr: &Vec<f64> = spec_arr;
        let spec = |c: usize, k: usize| -> [f64; 6] {
            let b = (c * nm + k) * 6;
            let q = &spec_arr[b..b + 6];
            [q[0], q[1], q[2], q[3], q[4], q[5]]
        };
        // Flux through face `ijk` of axis `a`, per material: [mass, mx, my, mz, volume, energy].
        let face_flux = |a: usize, ijk: [usize; 3], out: &mut [f64]| {
            let f = l.face(a, ijk);
            let (left, right) = l.face_cells(a, ijk);
            let area = l.face_area(a, ijk);
            let dx = l.dx[a];
            let uf = &s.uf[a];
            let solid_flux = &s.solid_face_flux[a];
            if nm == 1 && solid_flux.is_empty() {
                // One material: no volume-fraction reconstruction, the face carries the
                // donor's volume fraction.
                let w = uf[f * nmt];
                let u_cell = match (left, right, w > 0.0) {
                    _ if w == 0.0 => None,
                    (Some(lc), _, true) => Some((lc, true)),
                    (None, Some(rc), true) => Some((rc, false)),
                    (_, Some(rc), false) => Some((rc, false)),
                    (Some(lc), None, false) => Some((lc, true)),
                    (None, None, _) => None,
                };
                let Some((uc, high_side)) = u_cell.filter(|&(c, _)| present(c, 0)) else {
                    out.fill(0.0);
                    return;
                };
                let qu = spec(uc, 0);
                let mut q = qu;
                let t = if high_side { ijk[a] - 1 } else { ijk[a] };
                if second && left.is_some() && right.is_some() && t > 0 && t + 1 < l.n[a] {
                    let (cm, cp) = (uc - l.stride[a], uc + l.stride[a]);
                    let qm = if present(cm, 0) { spec(cm, 0) } else { qu };
                    let qp = if present(cp, 0) { spec(cp, 0) } else { qu };
                    let nu = (w * dt / dx).abs().min(1.0);
                    let sgn = if high_side { 0.5 } else { -0.5 } * (1.0 - nu);
                    for j in 1..6 {
                        q[j] = qu[j] + sgn * van_leer(qu[j] - qm[j], qp[j] - qu[j]);
                    }
                }
                let vf = qu[0] * w * area * dt;
                let mf = q[1] * vf;
                out.copy_from_slice(&[mf, mf * q[2], mf * q[3], mf * q[4], vf, mf * q[5]]);
                return;
            }
            let mut theta_f = [0.0; MAX_MATERIALS];
            let mut theta_donor = [0.0; MAX_MATERIALS];
            let mut donor = [usize::MAX; MAX_MATERIALS];
            // The reconstructed face values q sit in `out` until the fluxes replace them.
            out.fill(0.0);
            for k in 0..nm {
                let w = uf[f * nmt + k];
                if w == 0.0 {
                    continue;
                }
                let (u_cell, high_side) = match (left, right, w > 0.0) {
                    (Some(lc), _, true) => (lc, true),
                    (None, Some(rc), true) => (rc, false),
                    (_, Some(rc), false) => (rc, false),
                    (Some(lc), None, false) => (lc, true),
                    (None, None, _) => continue,
                };
                if !present(u_cell, k) {
                    continue;
                }
                donor[k] = u_cell;
                let qu = spec(u_cell, k);
                theta_donor[k] = qu[0];
                let mut q = qu;
                let t = if high_side { ijk[a] - 1 } else { ijk[a] };
                let boundary_face = left.is_none() || right.is_none();
                if second && !boundary_face && t > 0 && t + 1 < l.n[a] {
                    let cm = u_cell - l.stride[a];
                    let cp = u_cell + l.stride[a];
                    let qm = if present(cm, k) { spec(cm, k) } else { qu };
                    let qp = if present(cp, k) { spec(cp, k) } else { qu };
                    let nu = (w * dt / dx).abs().min(1.0);
                    let sgn = if high_side { 0.5 } else { -0.5 } * (1.0 - nu);
                    // Volume fraction: the absent neighbour has theta 0.
                    let tm = if present(cm, k) { qm[0] } else { 0.0 };
                    let tp = if present(cp, k) { qp[0] } else { 0.0 };
                    q[0] = qu[0] + sgn * van_leer(qu[0] - tm, tp - qu[0]);
                    for j in 1..6 {
                        q[j] = qu[j] + sgn * van_leer(qu[j] - qm[j], qp[j] - qu[j]);
                    }
                }
                theta_f[k] = q[0];
                out[k * 6..k * 6 + 6].copy_from_slice(&q);
            }
            // Renormalise the face volume fractions of materials sharing a donor to its sum.
            for k in 0..nm {
                let dk = donor[k];
                if dk == usize::MAX {
                    continue;
                }
                let mut s_cell = 0.0;
                let mut s_face = 0.0;
                for j in 0..nm {
                    if donor[j] == dk {
                        s_cell += theta_donor[j];
                        s_face += theta_f[j];
                    }
                }
                let mut th = if s_face > 0.0 {
                    theta_f[k] * s_cell / s_face
                } else {
                    0.0
                };
                let w = uf[f * nmt + k];
                if !solid_flux.is_empty() && w * area * dt != 0.0 {
                    // The Lagrangian materials' actual crossing volume replaces their upwind
                    // estimate theta_up u A dt; the difference goes to the fluids (by their
                    // shares of the donor), so that the fluids' cell volumes follow the
                    // materials' moving volume exactly (a translating body: the fluids get
                    // u A dt minus what the body carries across).
                    let face_volume = w * area * dt;
                    let ns = nmt - nm;
                    let mut delta = 0.0;
                    for q in 0..ns {
                        let us = uf[f * nmt + nm + q];
                        let up = if us > 0.0 { left } else { right };
                        let th_up = up.map_or(0.0, |c| s.theta[c * nmt + nm + q]);
                        delta += th_up * us * area * dt - solid_flux[f * ns + q];
                    }
                    let s_fluid: f64 = (0..nm)
                        .filter(|&j| donor[j] == dk)
                        .map(|j| theta_donor[j])
                        .sum();
                    if s_fluid > 0.0 {
                        th += delta * (theta_donor[k] / s_fluid) / face_volume;
                    }
                    th = th.max(0.0);
                    // Never more than the donor holds of this fluid (volume and mass; the
                    // face density of the second-order reconstruction may exceed the donor's).
                    let held = theta_donor[k] * l.volume(dk);
                    let q1 = out[k * 6 + 1];
                    let held = if q1 > 0.0 {
                        held.min(mass_all[dk * nmt + k] / q1)
                    } else {
                        held
                    };
                    th = th.min(held / face_volume.abs());
                }
                let vf = th * w * area * dt;
                let q = &mut out[k * 6..k * 6 + 6];
                let mf = q[1] * vf;
                let flux = [mf, mf * q[2], mf * q[3], mf * q[4], vf, mf * q[5]];
                q.copy_from_slice(&flux);
            }
        };
        // Each face flux once, into the face arrays of its axis.
        for a in 0..3 {
            let nf = l.nfaces[a];
            if adv_flux[a].len() != nf * nm * 6 {
                adv_flux[a] = vec![0.0; nf * nm * 6];
            }
            if nf == 0 {
                continue;
            }
            let [d0, d1, _] = l.fdim[a];
            adv_flux[a]
                .par_chunks_mut(nm * 6 * d0)
                .with_min_len((MIN_LEN / d0).max(1))
                .enumerate()
                .for_each(|(r, row)| {
                    let (j, kk) = (r % d1, r / d1);
                    for (i, out) in row.chunks_mut(nm * 6).enumerate() {
                        face_flux(a, [i, j, kk], out);
                    }
                });
        }
        if !s.solid_face_flux[0].is_empty()
            || !s.solid_face_flux[1].is_empty()
            || !s.solid_face_flux[2].is_empty()
        {
            limit_outflow(l, nm, nmt, mass_all, adv_flux);
        }
        let adv_flux: &[Vec<f64>; 3] = adv_flux;
        // What leaves through the open faces, summed in face order (thread-independent).
        if l.cartesian {
            let out = &mut self.boundary_outflow;
            for a in 0..3 {
                if !l.active[a] {
                    continue;
                }
                let d = l.fdim[a];
                let mut hi = d;
                hi[a] = 1;
                for (upper, sign) in [(false, -1.0), (true, 1.0)] {
                    if l.boundary(a, upper).is_reflective() {
                        continue;
                    }
                    for kk in 0..hi[2] {
                        for j in 0..hi[1] {
                            for i in 0..hi[0] {
                                let mut ijk = [i, j, kk];
                                if upper {
                                    ijk[a] = l.n[a];
                                }
                                let f = l.face(a, ijk);
                                let mut volume = 0.0;
                                for k in 0..nm {
                                    let q = &adv_flux[a][(f * nm + k) * 6..(f * nm + k) * 6 + 6];
                                    out.mass += sign * q[0];
                                    for c in 0..3 {
                                        out.momentum[c] += sign * q[1 + c];
                                    }
                                    out.energy += sign
                                        * if thermal {
                                            q[5]
                                        } else if q[0] != 0.0 {
                                            0.5 * (q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) / q[0]
                                        } else {
                                            0.0
                                        };
                                    volume += q[4];
                                }
                                if thermal {
                                    out.energy += sign * s.pf[a][f] * volume;
                                }
                            }
                        }
                    }
                }
            }
        }
        // Every entry of the conserved arrays is written below from the Lagrangian-phase
        // values; a kept step start takes the old arrays (`step_start`).
        self.step_start.swap_out_arrays(st, thermal);
        let energy_chunk = if thermal { nm } else { 1 };
        let mut dummy = Vec::new();
        let energy: &mut Vec<f64> = if thermal { &mut st.energy } else { &mut dummy };
        if !thermal {
            *energy = vec![0.0; n];
        }
        // Cell c = i + n0 r (row r = j + n1 k) has its lower faces at c + r (x faces),
        // c + n0 k (y faces) and c (z faces); the upper ones one face stride further.
        let n0 = l.n[0];
        let n1 = l.n[1];
        let fs = [0, 1, 2].map(|a| l.face_stride(a) * nm * 6);
        let bad = (
            st.mass.par_chunks_mut(nm * n0),
            st.momentum.par_chunks_mut(3 * nm * n0),
            st.volume.par_chunks_mut(nm * n0),
            energy.par_chunks_mut(energy_chunk * n0),
        )
            .into_par_iter()
            .with_min_len((MIN_LEN / n0).max(1))
            .enumerate()
            .filter_map(|(r, (mass_r, mom_r, vol_r, en_r))| {
                let kk = r / n1;
                let mut problem = None;
                for i in 0..n0 {
                    let c = i + n0 * r;
                    let (mass, mom, vol) = (
                        &mut mass_r[i * nm..(i + 1) * nm],
                        &mut mom_r[i * 3 * nm..(i + 1) * 3 * nm],
                        &mut vol_r[i * nm..(i + 1) * nm],
                    );
                    let en = &mut en_r[i * energy_chunk..(i + 1) * energy_chunk];
                    // Net inflow: old value, then per active axis + lower face - upper face.
                    let face_lo = [c + r, c + n0 * kk, c];
                    let mut lo: [&[f64]; 3] = [&[], &[], &[]];
                    let mut hi: [&[f64]; 3] = [&[], &[], &[]];
                    for a in 0..3 {
                        if l.active[a] {
                            let b = face_lo[a] * nm * 6;
                            lo[a] = &adv_flux[a][b..b + nm * 6];
                            hi[a] = &adv_flux[a][b + fs[a]..b + fs[a] + nm * 6];
                        }
                    }
                    let net = |k: usize, j: usize, old: f64| -> f64 {
                        let mut v = old;
                        for a in 0..3 {
                            if l.active[a] {
                                v += lo[a][k * 6 + j];
                                v -= hi[a][k * 6 + j];
                            }
                        }
                        v
                    };
                    let mut new_mass = [0.0f64; MAX_MATERIALS];
                    for k in 0..nm {
                        new_mass[k] = net(k, 0, mass_all[c * nmt + k]);
                    }
                    // Round-off residues (negative or below 1e-100 of the cell's mass, where
                    // specific values would overflow) are dropped. The scale is the larger of
                    // the fluids' mass after and before the step: a cell whose trace of fluid
                    // all left through its faces keeps a round-off residue of what it held;
                    // for the positive ones also all the cell holds, Lagrangian materials
                    // included (seen: 1e-305 kg of water in a cell a solid block fills).
                    let cell_mass: f64 = new_mass[..nm]
                        .iter()
                        .map(|x| x.max(0.0))
                        .sum::<f64>()
                        .max(mass_all[c * nmt..c * nmt + nm].iter().sum::<f64>());
                    // A fluid below 1e-12 of all the cell holds (its Lagrangian materials
                    // included) is what round-off left of fluxes that cancel: its momentum
                    // and energy are residues of sums 1e12 times larger, and their quotients
                    // no velocity (seen: 1e26 m/s for 1e-35 kg of water in a cell a solid
                    // block fills, which then made a slipping block's velocity non-finite).
                    // Such a residue moves with the cell's Lagrangian-phase velocity, in its
                    // material's reference state.
                    let all_mass: f64 = mass_all[c * nmt..(c + 1) * nmt].iter().sum();
                    let residue = 1e-12 * cell_mass.max(all_mass);
                    let mut cell_velocity = [0.0; 3];
                    if all_mass > 0.0 {
                        for k in 0..nmt {
                            let i = c * nmt + k;
                            for d in 0..3 {
                                cell_velocity[d] += mass_all[i] * vel_l[i * 3 + d];
                            }
                        }
                        cell_velocity = cell_velocity.map(|x| x / all_mass);
                    }
                    for k in 0..nm {
                        let ik = c * nm + k;
                        let q = [
                            new_mass[k],
                            net(k, 1, mom_l[ik * 3]),
                            net(k, 2, mom_l[ik * 3 + 1]),
                            net(k, 3, mom_l[ik * 3 + 2]),
                            net(k, 4, vol_l[ik]),
                            net(k, 5, if thermal { en_l[ik] } else { 0.0 }),
                        ];
                        let (mut m, mut v) = (q[0], q[4]);
                        if (m < 0.0 && m > -1e-13 * cell_mass)
                            || (m > 0.0 && m < 1e-100 * cell_mass.max(all_mass))
                        {
                            m = 0.0;
                        }
                        let mut q = q;
                        if m > 0.0 && m < residue {
                            let u = cell_velocity;
                            for d in 0..3 {
                                q[1 + d] = m * u[d];
                            }
                            q[5] =
                                m * (absent[k] + 0.5 * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
                        }
                        if m <= 0.0 || v <= 0.0 {
                            v = v.max(0.0);
                        }
                        if problem.is_none() && (!(m >= 0.0) || !m.is_finite() || !q[5].is_finite())
                        {
                            problem = Some((
                                c,
                                k,
                                format!("mass {m:e}, energy {:e} after advection", q[5]),
                            ));
                        }
                        mass[k] = m;
                        vol[k] = if m > 0.0 { v } else { 0.0 };
                        for d in 0..3 {
                            mom[k * 3 + d] = if m > 0.0 { q[1 + d] } else { 0.0 };
                        }
                        if thermal {
                            en[k] = if m > 0.0 { q[5] } else { 0.0 };
                        }
                    }
                }
                problem
            })
            .min_by_key(|x| x.0);
        if let Some((c, k, what)) = bad {
            return Err(IceError::Unphysical {
                cell: l.coords(c),
                material: self.materials[k].name.clone(),
                what,
            });
        }
        // The ideal gases' internal energy stays positive: total energy and momentum are
        // advected separately, so `E/m - u^2/2` of a gas beside a fast liquid jet can come
        // out negative (seen: air at -270 Pa below the ruptured bottom panel of the finer
        // wing tank), where its equation of state has no state at all. Such an entry is
        // raised to 1e-3 of the gas's reference specific energy (a fraction of a kelvin for
        // air) and the energy added is counted (sequentially: the same sum for any thread
        // count).
        if thermal {
            let mut added = 0.0;
            for k in 0..nm {
                if !matches!(self.materials[k].eos, Eos::IdealGas(_)) {
                    continue;
                }
                let floor = 1e-3 * self.absent_energy[k].max(0.0);
                let st = &mut self.state;
                for c in 0..l.num_cells() {
                    let i = c * nm + k;
                    let m = st.mass[i];
                    if m > 0.0 {
                        let p = &st.momentum[3 * i..3 * i + 3];
                        let ke = 0.5 * (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) / m;
                        let e_min = m * floor + ke;
                        if st.energy[i] < e_min {
                            added += e_min - st.energy[i];
                            st.energy[i] = e_min;
                        }
                    }
                }
            }
            self.energy_floor_added += added;
        }
        // Boundary impulse (Cartesian): -dt sum over boundary faces of A p_f n.
        if l.cartesian {
            for a in 0..3 {
                if !l.active[a] {
                    continue;
                }
                let pf = &s.pf[a];
                let mut lower = 0.0;
                let mut upper = 0.0;
                // The boundary faces in increasing face index.
                let d = l.fdim[a];
                let mut hi = d;
                hi[a] = 1;
                for kk in 0..hi[2] {
                    for j in 0..hi[1] {
                        for i in 0..hi[0] {
                            let mut ijk = [i, j, kk];
                            lower += pf[l.face(a, ijk)];
                            ijk[a] = l.n[a];
                            upper += pf[l.face(a, ijk)];
                        }
                    }
                }
                self.boundary_impulse[a] += dt * l.area[a] * (lower - upper);
            }
        }
        Ok(())
    }
}

/// How the rest of a mixed cell's conservative work (`rest`, the work less every material's
/// kinetic-energy change and isentropic `p dV`) is shared among its Eulerian materials:
/// fractions summing to one.
///
/// Heating (`rest >= 0`, the dissipation of shocks and of the exchange) goes in proportion to
/// mass, the same specific heating for all. Cooling (`rest < 0`, a round-off-level residue
/// of the conservative form) must not drive a gas's internal energy negative: it goes to the
/// barotropic materials (whose carried energy enters no equation of state) in proportion to
/// mass when there are any, else in proportion to each material's internal energy (the same
/// relative cooling for all). Seen without this: air jetted into a cell with 2000 times its
/// mass of water took the water's specific share of the cooling and reached -2.9e8 J/kg.
fn dissipation_shares(
    rest: f64,
    mass: impl Fn(usize) -> f64,
    barotropic: impl Fn(usize) -> bool,
    internal_energy: impl Fn(usize) -> f64,
    nm: usize,
    total_mass: f64,
) -> [f64; MAX_MATERIALS] {
    let mut share = [0.0; MAX_MATERIALS];
    let by_mass = |share: &mut [f64; MAX_MATERIALS], pick: &dyn Fn(usize) -> bool| -> bool {
        let total: f64 = (0..nm).filter(|&k| pick(k)).map(|k| mass(k).max(0.0)).sum();
        if total > 0.0 {
            for k in 0..nm {
                if pick(k) {
                    share[k] = mass(k).max(0.0) / total;
                }
            }
        }
        total > 0.0
    };
    if rest >= 0.0 {
        if !by_mass(&mut share, &|_| true) && total_mass > 0.0 {
            for k in 0..nm {
                share[k] = mass(k) / total_mass;
            }
        }
        return share;
    }
    if by_mass(&mut share, &|k| barotropic(k) && mass(k) > 0.0) {
        return share;
    }
    let total: f64 = (0..nm)
        .filter(|&k| mass(k) > 0.0)
        .map(|k| internal_energy(k).max(0.0))
        .sum();
    if total > 0.0 {
        for k in 0..nm {
            if mass(k) > 0.0 {
                share[k] = internal_energy(k).max(0.0) / total;
            }
        }
    } else {
        by_mass(&mut share, &|_| true);
    }
    share
}

/// Scales the face fluxes leaving a cell so that no fluid leaves with more mass than the cell
/// holds (a trace of fluid next to a Lagrangian material can be asked for more through several
/// faces at once). Each face has one donor per fluid, so the scaling is per donor and the same
/// for every thread count. Fluxes of one face: `[(f * nm + k) * 6 + j]`, `j = 0` the mass.
fn limit_outflow(
    l: &Layout,
    nm: usize,
    nmt: usize,
    mass_all: &[f64],
    adv_flux: &mut [Vec<f64>; 3],
) {
    let n = l.num_cells();
    let factor: Vec<f64> = (0..n * nm)
        .into_par_iter()
        .with_min_len(MIN_LEN)
        .map(|ck| {
            let (c, k) = (ck / nm, ck % nm);
            let ijk = l.coords(c);
            let mut out = 0.0;
            for a in 0..3 {
                if !l.active[a] {
                    continue;
                }
                let lo = l.face(a, ijk);
                let hi = lo + l.face_stride(a);
                out += (-adv_flux[a][(lo * nm + k) * 6]).max(0.0);
                out += adv_flux[a][(hi * nm + k) * 6].max(0.0);
            }
            let held = mass_all[c * nmt + k];
            if out > held && out > 0.0 {
                held / out
            } else {
                1.0
            }
        })
        .collect();
    for a in 0..3 {
        if !l.active[a] {
            continue;
        }
        adv_flux[a]
            .par_chunks_mut(nm * 6)
            .with_min_len(MIN_LEN)
            .enumerate()
            .for_each(|(f, q)| {
                let ijk = l.face_coords(a, f);
                let (left, right) = l.face_cells(a, ijk);
                for k in 0..nm {
                    let m = q[k * 6];
                    let donor = if m > 0.0 { left } else { right };
                    if let Some(dc) = donor {
                        let s = factor[dc * nm + k];
                        if s < 1.0 {
                            q[k * 6..k * 6 + 6].iter_mut().for_each(|x| *x *= s);
                        }
                    }
                }
            });
    }
}

/// Specific internal energy at density `rho` and pressure `p` (thermal EOS forms; 0 for
/// barotropic ones, which ignore it).
pub fn internal_energy(eos: &Eos, rho: f64, p: f64) -> Result<f64, constitutive::EosError> {
    if eos.is_barotropic() {
        Ok(0.0)
    } else {
        eos.specific_energy_from_pressure(rho, p)
    }
}

/// The slip weight of a Lagrangian material at a face normal to axis `a` from its two
/// cells' `(mass, slip normal)`: 1 (locked) if a side holding it is locked (zero normal),
/// else the square of the `a` component of the mean normal of the sides that hold it.
fn face_slip_weight(a: usize, sides: [(f64, [f64; 3]); 2]) -> f64 {
    let mut n = [0.0; 3];
    for (m, side) in sides {
        if m > 0.0 {
            if side == [0.0; 3] {
                return 1.0;
            }
            for d in 0..3 {
                n[d] += side[d];
            }
        }
    }
    let len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if len2 > 1e-24 {
        n[a] * n[a] / len2
    } else {
        1.0
    }
}

/// Whether a solid of micro-density `rho_solid` lets the locked group of its cell (the
/// fluids with the locked Lagrangian materials, e.g. a plate) of volume-averaged
/// micro-density `rho_fluid` slip past it: only a group of at least 1% of its density. A gas
/// (air is 1.5e-4 of steel) carries too little momentum for slip to matter, and locked it
/// cannot run away from the solid: the near-vacuum gas of a cavity behind a projectile,
/// free to slip, reached 1e5 m/s from its own pressure gradient (`-grad p / rho` with
/// `rho` near 0), which the step then had to follow.
///
/// And only a group that holds at least 1e-3 of the cell (or face): a trace of fluid in a
/// cell a body fills is part of the body. Free to slip, such a trace (2e-5 of a cell of
/// water inside a steel cylinder, where the point noise of the body's volume fraction made
/// a surface normal) was accelerated tangentially to 2.4e11 m/s and took the time step to
/// 5e-15 s.
///
/// (Cells a body fills to 9/10 or more were once kept locked as well, against water and
/// air pockets of 1-5% near the axis of a cylinder 3.8 cells in radius that ran at
/// 2-9 km/s. Since the solid's internal force acts on its own vertices and cells a solid
/// fills start without a fluid trace, the same cylinder runs without the rule with the
/// fluids below 1 km/s, and the rule raised the drag of a cylinder pushing a plate's debris
/// into water by a third.)
fn slips_against(rho_fluid: f64, theta_fluid: f64, rho_solid: f64) -> bool {
    rho_fluid >= 0.01 * rho_solid && theta_fluid >= 1e-3
}

/// How far the fluids and a slipping solid share their normal velocity in a cell (or at a
/// face) where the solid holds the spread volume fraction `theta`: not at all up to
/// `theta = 1/4`, fully from `theta = 1/2` on, linearly between (`4 theta - 1`).
///
/// The S1 transfer (point to vertex, vertex to cell by eighths) spreads a sharp surface into
/// a ramp three cells wide, symmetric about the surface: a cell whose centre lies on the
/// surface holds `theta = 1/2`, a cell that touches the surface from outside `1/4`, one a
/// cell further out `1/16`. So a cell below `1/4` lies wholly in the fluid and shares
/// nothing; from `1/4` to `1/2` the surface enters it, and it shares in proportion to the
/// part of its volume on the body's side of its centre. Sharing already from `theta = 0`
/// (as `2 theta`) widened the body by about a cell: a steel cylinder of 1.9 cells in radius
/// at 600 m/s into water then decelerated as with C_d = 1.53 against the disc's 0.82; with
/// this rule 0.81 (a step at 1/2, sharing only from the centre on, gives 0.61).
fn surface_reach(theta: f64) -> f64 {
    (4.0 * theta - 1.0).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::dissipation_shares;

    /// The shares of `rest` for masses `m`, barotropic flags `b` and internal energies `u`.
    fn shares(rest: f64, m: &[f64], b: &[bool], u: &[f64]) -> Vec<f64> {
        let total: f64 = m.iter().sum();
        dissipation_shares(rest, |k| m[k], |k| b[k], |k| u[k], m.len(), total)[..m.len()].to_vec()
    }

    #[test]
    fn heating_is_shared_by_mass() {
        let s = shares(1.0, &[3.0, 1.0], &[true, false], &[0.0, 5.0]);
        assert_eq!(s, vec![0.75, 0.25]);
    }

    #[test]
    fn cooling_goes_to_the_barotropic_materials_first() {
        // Water (barotropic) with a little air: the air's internal energy is left alone.
        let s = shares(
            -1.0,
            &[2e-3, 1e-6, 1e-3],
            &[true, false, true],
            &[0.0, 0.2, 0.0],
        );
        assert!((s[0] - 2.0 / 3.0).abs() < 1e-15 && s[1] == 0.0);
        assert!((s[2] - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn cooling_among_gases_keeps_every_internal_energy_positive() {
        // Two gases, the light one with little internal energy: by mass it would lose 0.5 of
        // the 1.0 taken, more than its 0.1; in proportion to internal energy it loses 1/31.
        let (m, u) = ([1.0, 1.0], [3.0, 0.1]);
        let s = shares(-1.0, &m, &[false, false], &u);
        for k in 0..2 {
            let after = u[k] - s[k];
            assert!(
                after > 0.0 && (after / u[k] - 2.1 / 3.1).abs() < 1e-12,
                "{s:?}"
            );
        }
        assert!((s[0] + s[1] - 1.0).abs() < 1e-15);
    }
}
