//! Explicit MPM for one plate (METHOD sections 4 and 5b): plate points carry a mid-surface
//! velocity `u`, a unit normal `n`, a rotation rate `r = dn/dt` and layer stresses; the
//! plate has its own vertex fields for the velocity and for the rotation rate.
//!
//! Per step:
//! 1. to the vertices: mass, momentum, rotational inertia `J_v = a sum m h^2/12 S`
//!    (`a >= 1` the rotary-inertia scaling), the mass-weighted rotation rate
//!    `r_v = sum m r S / m_v`, the force `f_v = -sum V [sigma_m . grad S + n (Q . grad S)]`
//!    and the moment force `g_v = -sum V [M . grad S + Q S]`, with `sigma_m = I_s sigma_bar I_s`
//!    the membrane stress, `M` and `Q` the thickness resultants (per unit thickness);
//! 2. the vertex update `u^L = u + dt f/m`, `r^L = r + dt g/J`, boundary conditions on both;
//! 3. back to the points (FLIP for u and r), the layer rates of strain
//!    `L_l = grad_s u + z_l grad_s r + r (x) n`, the plane-stress update of each layer in
//!    the local frame, the Dienes rotation of the mid-surface, the thickness and area
//!    changes, the normal update `n <- (n + dt r)/|n + dt r|` and the frame term
//!    `r <- r - dt |r|^2 n` that keeps `r` perpendicular to the new normal.
//!
//! Transverse shear, by default, with selective reduced integration (Hughes, Cohen & Haroun
//! 1978, Nucl. Eng. Des. 46:203), which removes the shear locking of linear shape functions
//! for thin plates: the points of each grid cell share the volume-weighted mean of their
//! shear strain rates `I_s grad u^T n + I_s r` (each point's own, with its own weights; the
//! mean is made perpendicular to each point's normal), and, as its work conjugate, each point
//! hands the cell-mean shear stress to its own vertices with its own weights. For a flat
//! cell seeded 2 x 2 at Gauss positions this is the value at the cell centre. Because every
//! point's shear forces use its own shape-function weights, the shear stiffness a vertex
//! receives is bounded by its mass and rotary inertia, as with full integration (for the
//! shear alone the row sums bound `omega^2` by `12 k_s G / (rho h^2 a)`). Evaluating the shear with the
//! cell centre's shape-function factors instead (the former scheme, still selectable as
//! [`ShearIntegration::CellCentreStencil`]) gives a vertex that a curved surface reaches only
//! with small weights a shear stiffness up to hundreds of times its inertia: a rotation-rate
//! mode far above the rotational limit, growing tenfold per step on a sphere.
//!
//! The membrane limit `h_grid / c` holds for evenly seeded flat plates; where a curved
//! surface reaches vertices with small weights it is shrunk by Gershgorin's bound
//! ([`PlateBody::membrane_seeding_factor`]).
//!
//! The power of the plane-stress layers has no normal part (`sigma_nn = 0`), so the normal
//! strain rate only updates the thickness.
//!
//! The force uses the in-surface gradient of the shape function: it is the work conjugate
//! of the in-surface kinematics, so a flat plate's vertex layers above and below move alike.

use grid::Grid;
use rayon::prelude::*;

use crate::error::MpmError;
use crate::material_response::StressUpdate;
use crate::parallel_deposit::{Accumulator, SlabPartition};
use crate::plate_kinematics::plate_strain_rate_parts;
use crate::plate_points::PlatePoints;
use crate::shape_functions::{AxisFactors, Lattice, VertexMap, linear_axis};
use crate::solid_body::{FrameRotation, hughes_winget};
use crate::tensor3::{
    IDENTITY, Mat3, Sym3, Vec3, add_scaled, cross, dot, in_surface_projector, mul, mul_vec, norm,
    outer, polar_rotation, sym, sym_contract, sym_mul_vec, sym_rotate, transpose,
};
use crate::thickness_integration::thickness_resultants;
use crate::vertex_boundary::VertexConstraints;

/// How the transverse shear is integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShearIntegration {
    /// At the point, like the rest (locks for thin plates with linear shape functions).
    Full,
    /// Selective reduced integration: the points of each grid cell share the
    /// volume-weighted mean of their shear strain rates (for a cell evenly seeded with
    /// 2 x 2 points at Gauss positions: the value at the cell centre), and each hands the
    /// cell-mean shear stress to its own vertices with its own weights.
    #[default]
    CellCentre,
    /// The former reduced integration: the shear kinematics and forces taken with the
    /// trilinear factors of the cell centre along the two axes farthest from the normal.
    /// Kept to reproduce its instability on curved surfaces: there the shear stiffness it
    /// gives a vertex that the points reach only with small weights far exceeds that
    /// vertex's rotary inertia and mass (Gershgorin ratios up to ~500 on a sphere at
    /// R/dx = 12). Do not use.
    CellCentreStencil,
}

/// Numerical choices of a plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateSettings {
    /// FLIP fraction for u and r (1 pure FLIP, 0 pure PIC).
    pub flip_fraction: f64,
    /// Rotary-inertia scaling `a >= 1`: `J = a m h^2 / 12`.
    pub rotary_inertia_scale: f64,
    /// Mindlin shear-correction factor (5/6).
    pub shear_correction: f64,
    /// Transverse-shear integration.
    pub shear_integration: ShearIntegration,
    /// Frame rotation of the layer stresses (from the mid-surface spin).
    pub rotation: FrameRotation,
    /// Velocity damping `c` (1/s): `u^L <- u^L / (1 + c dt)` at the vertices, for dynamic
    /// relaxation to static solutions; 0 for dynamics.
    pub damping: f64,
    /// Vertices holding less than this fraction of the mean point mass enter the velocity
    /// gradients of the stress update (the layers' rates of deformation and the transverse
    /// shear) with their projected, start-of-step velocity instead of the updated one: the
    /// solids' rule against vertices that points reach only with small weights
    /// ([`crate::SolidSettings::small_mass_fraction`]), whose acceleration is of order
    /// `1 / S` while their gradient weight is not small. The FLIP increments and positions
    /// keep the updated velocity (momentum stays exact). 0 disables it. The default is 5 %:
    /// without it the one-cell-long quarter cylinder under internal pressure (R/dx = 16,
    /// points dx/3 apart) blew up within 320 steps at half the explicit limit, unscaled and
    /// with rotary-inertia scaling; with it, it breathes for 5 periods, and the sphere's
    /// half first peak moves closer to membrane theory (R/dx 16: 1.030 to 1.020 of `w_s`).
    pub small_mass_fraction: f64,
}

impl Default for PlateSettings {
    fn default() -> Self {
        PlateSettings {
            flip_fraction: 1.0,
            rotary_inertia_scale: 1.0,
            shear_correction: 5.0 / 6.0,
            shear_integration: ShearIntegration::CellCentre,
            rotation: FrameRotation::Dienes,
            damping: 0.0,
            small_mass_fraction: 5e-2,
        }
    }
}

/// What a plate's points deposit at one vertex.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlateVertexSums {
    /// `sum m S`.
    pub mass: f64,
    /// `sum V S`.
    pub volume: f64,
    /// `sum m u S`.
    pub momentum: Vec3,
    /// Internal force.
    pub force: Vec3,
    /// Rotational inertia `sum a m h^2/12 S`.
    pub inertia: f64,
    /// `sum m r S`.
    pub rotation_momentum: Vec3,
    /// Moment force `g_v`.
    pub moment_force: Vec3,
}

impl Accumulator for PlateVertexSums {
    #[inline]
    fn accumulate(&mut self, o: &Self) {
        self.mass += o.mass;
        self.volume += o.volume;
        self.inertia += o.inertia;
        for a in 0..3 {
            self.momentum[a] += o.momentum[a];
            self.force[a] += o.force[a];
            self.rotation_momentum[a] += o.rotation_momentum[a];
            self.moment_force[a] += o.moment_force[a];
        }
    }
}

/// A plate's vertex fields.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlateVertexField {
    /// Deposited sums.
    pub sums: Vec<PlateVertexSums>,
    /// External force (fluid pressure, loads), cleared by each deposit.
    pub external_force: Vec<Vec3>,
    /// Velocity after the deposit.
    pub velocity: Vec<Vec3>,
    /// End-of-step velocity.
    pub velocity_new: Vec<Vec3>,
    /// Rotation rate after the deposit (mass weighted).
    pub rotation_rate: Vec<Vec3>,
    /// End-of-step rotation rate.
    pub rotation_rate_new: Vec<Vec3>,
}

impl PlateVertexField {
    fn new(n: usize) -> PlateVertexField {
        PlateVertexField {
            sums: vec![PlateVertexSums::default(); n],
            external_force: vec![[0.0; 3]; n],
            velocity: vec![[0.0; 3]; n],
            velocity_new: vec![[0.0; 3]; n],
            rotation_rate: vec![[0.0; 3]; n],
            rotation_rate_new: vec![[0.0; 3]; n],
        }
    }
}

/// The two explicit limits of a plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateTimeSteps {
    /// Membrane (in-plane wave) limit `min h_grid / c_plate`, times
    /// [`PlateBody::membrane_seeding_factor`].
    pub membrane: f64,
    /// Rotational-mode limit `2 / omega_rot`, `omega_rot^2 = 12 k_s G / (rho h^2 a)`.
    pub rotational: f64,
}

impl PlateTimeSteps {
    /// The smaller of the two.
    pub fn limit(&self) -> f64 {
        self.membrane.min(self.rotational)
    }

    /// The rotary-inertia scale that lifts the rotational limit to the membrane one
    /// (1 if it is already above), for a plate currently scaled by `current`.
    pub fn scale_to_membrane(&self, current: f64) -> f64 {
        (current * (self.membrane / self.rotational).powi(2)).max(1.0)
    }
}

/// One plate: points, material, its own vertex fields.
#[derive(Debug, Clone)]
pub struct PlateBody<M: StressUpdate> {
    /// The points.
    pub points: PlatePoints,
    /// Layer stress update (plane stress).
    pub model: M,
    /// Density.
    pub density: f64,
    /// Numerical choices.
    pub settings: PlateSettings,
    /// The plate's vertex fields.
    pub field: PlateVertexField,
    /// Boundary conditions on u and r.
    pub constraints: VertexConstraints,
    lat: Lattice,
    partition: SlabPartition,
    buffers: Vec<Vec<PlateVertexSums>>,
    shear_cells: CellShear,
    resultants: Vec<PointResultants>,
}

/// A point's thickness resultants as the deposit uses them: the membrane stress
/// `I_s (sigma_bar + p I) I_s`, the transverse shear `Q_bar` and the moment `M_bar`.
type PointResultants = (Sym3, Vec3, Mat3);

/// The cell-mean transverse shear of the reduced integration: the points of each grid cell
/// (failed points excepted) share the volume-weighted mean of their shear strain rates,
/// and the mean of their shear stresses is what each of them hands to its own vertices.
/// Sums run in point order, so the result does not depend on the thread count.
#[derive(Debug, Clone, Default)]
struct CellShear {
    /// The point's cell, `usize::MAX` when it takes no part (failed or outside).
    cell: Vec<usize>,
    /// Per cell: `sum V a` and `sum V`.
    sums: Vec<[f64; 4]>,
}

impl CellShear {
    /// Groups the points by cell.
    fn group(&mut self, lat: &Lattice, positions: &[Vec3], failed: &[bool]) {
        let nc = lat.cells[0] * lat.cells[1] * lat.cells[2];
        if self.sums.len() != nc {
            self.sums = vec![[0.0; 4]; nc];
        }
        self.cell.clear();
        self.cell.extend(
            positions
                .iter()
                .zip(failed)
                .map(|(x, &f)| match lat.cell_of(*x) {
                    Some(c) if !f => c,
                    _ => usize::MAX,
                }),
        );
    }

    /// Replaces each grouped point's value `a_p` (given as `[V a, V]`) by the perpendicular
    /// to its normal of its cell's mean `sum V a / sum V`; other points keep `a_p`.
    fn share(&mut self, values: &[[f64; 4]], normals: &[Vec3], out: &mut [Vec3]) {
        for &c in &self.cell {
            if c != usize::MAX {
                self.sums[c] = [0.0; 4];
            }
        }
        for (&c, v) in self.cell.iter().zip(values) {
            if c != usize::MAX {
                for k in 0..4 {
                    self.sums[c][k] += v[k];
                }
            }
        }
        for (p, o) in out.iter_mut().enumerate() {
            let c = self.cell[p];
            let v = values[p];
            let (a, vol) = if c == usize::MAX || self.sums[c][3] <= 0.0 {
                (v, v[3])
            } else {
                (self.sums[c], self.sums[c][3])
            };
            if vol > 0.0 {
                let m = [a[0] / vol, a[1] / vol, a[2] / vol];
                let n = normals[p];
                let d = dot(m, n);
                *o = [m[0] - d * n[0], m[1] - d * n[1], m[2] - d * n[2]];
            } else {
                *o = [0.0; 3];
            }
        }
    }
}

const CHUNK: usize = 256;

/// The point's trilinear factors.
#[inline(always)]
fn stencils(lat: &Lattice, x: Vec3) -> Option<[AxisFactors<2>; 3]> {
    let r = lat.reduced(x);
    Some([
        linear_axis(r[0], lat.cells[0], lat.inv_h[0])?,
        linear_axis(r[1], lat.cells[1], lat.inv_h[1])?,
        linear_axis(r[2], lat.cells[2], lat.inv_h[2])?,
    ])
}

/// The trilinear factors of the point's cell centre along the two axes farthest from the
/// normal, the point's own along the third ([`ShearIntegration::CellCentreStencil`]).
#[inline(always)]
fn cell_centre_stencil(p: &[AxisFactors<2>; 3], n: Vec3) -> [AxisFactors<2>; 3] {
    let na = (0..3)
        .max_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
        .unwrap_or(2);
    let mut c = *p;
    for a in 0..3 {
        if a != na {
            c[a].w = [0.5, 0.5];
        }
    }
    c
}

/// As [`visit`], with the weights and gradients of a second stencil `c` alongside.
#[inline(always)]
fn visit_pair<F: FnMut(usize, f64, Vec3, f64, Vec3)>(
    map: &VertexMap,
    p: &[AxisFactors<2>; 3],
    c: &[AxisFactors<2>; 3],
    mut f: F,
) {
    let base = map.index(
        p[0].first as usize,
        p[1].first as usize,
        p[2].first as usize,
    );
    for k in 0..2 {
        for j in 0..2 {
            for i in 0..2 {
                let v = base + i * map.stride[0] + j * map.stride[1] + k * map.stride[2];
                let w = p[0].w[i] * p[1].w[j] * p[2].w[k];
                let g = [
                    p[0].dw[i] * p[1].w[j] * p[2].w[k],
                    p[0].w[i] * p[1].dw[j] * p[2].w[k],
                    p[0].w[i] * p[1].w[j] * p[2].dw[k],
                ];
                let wc = c[0].w[i] * c[1].w[j] * c[2].w[k];
                let gc = [
                    c[0].dw[i] * c[1].w[j] * c[2].w[k],
                    c[0].w[i] * c[1].dw[j] * c[2].w[k],
                    c[0].w[i] * c[1].w[j] * c[2].dw[k],
                ];
                f(v, w, g, wc, gc);
            }
        }
    }
}

#[inline(always)]
fn visit<F: FnMut(usize, f64, Vec3)>(map: &VertexMap, p: &[AxisFactors<2>; 3], mut f: F) {
    let base = map.index(
        p[0].first as usize,
        p[1].first as usize,
        p[2].first as usize,
    );
    for k in 0..2 {
        for j in 0..2 {
            for i in 0..2 {
                let v = base + i * map.stride[0] + j * map.stride[1] + k * map.stride[2];
                let w = p[0].w[i] * p[1].w[j] * p[2].w[k];
                let g = [
                    p[0].dw[i] * p[1].w[j] * p[2].w[k],
                    p[0].w[i] * p[1].dw[j] * p[2].w[k],
                    p[0].w[i] * p[1].w[j] * p[2].dw[k],
                ];
                f(v, w, g);
            }
        }
    }
}

/// An orthonormal frame `[e1, e2, n]` (rows) for a unit normal.
#[inline]
fn local_frame(n: Vec3) -> Mat3 {
    let a = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let e1 = cross(a, n);
    let l = norm(e1);
    let e1 = [e1[0] / l, e1[1] / l, e1[2] / l];
    let e2 = cross(n, e1);
    [e1, e2, n]
}

impl<M: StressUpdate> PlateBody<M> {
    /// A plate on `grid`.
    ///
    /// # Errors
    /// [`MpmError::OutOfRange`] for settings out of range, [`MpmError::PointOutsideGrid`],
    /// [`MpmError::VertexArrayLength`] for constraints of another grid.
    pub fn new(
        grid: &Grid,
        points: PlatePoints,
        model: M,
        density: f64,
        settings: PlateSettings,
        constraints: VertexConstraints,
    ) -> Result<PlateBody<M>, MpmError> {
        if !(0.0..=1.0).contains(&settings.flip_fraction) {
            return Err(MpmError::OutOfRange {
                what: "flip_fraction",
                value: settings.flip_fraction,
                range: "[0, 1]",
            });
        }
        if !(settings.rotary_inertia_scale >= 1.0 && settings.rotary_inertia_scale.is_finite()) {
            return Err(MpmError::OutOfRange {
                what: "rotary_inertia_scale",
                value: settings.rotary_inertia_scale,
                range: "[1, inf)",
            });
        }
        if !(settings.shear_correction > 0.0 && settings.shear_correction <= 1.0) {
            return Err(MpmError::OutOfRange {
                what: "shear_correction",
                value: settings.shear_correction,
                range: "(0, 1]",
            });
        }
        if !(settings.damping >= 0.0 && settings.damping.is_finite()) {
            return Err(MpmError::OutOfRange {
                what: "damping",
                value: settings.damping,
                range: "[0, inf)",
            });
        }
        let lat = Lattice::new(grid);
        for (p, x) in points.position.iter().enumerate() {
            if lat.cell_of(*x).is_none() {
                return Err(MpmError::PointOutsideGrid {
                    point: p,
                    position: *x,
                });
            }
        }
        let n = grid.num_vertices();
        if constraints.vertex_count() != n {
            return Err(MpmError::VertexArrayLength {
                what: "vertex constraints",
                expected: n,
                found: constraints.vertex_count(),
            });
        }
        Ok(PlateBody {
            points,
            model,
            density,
            settings,
            field: PlateVertexField::new(n),
            constraints,
            lat,
            partition: SlabPartition::new(&lat),
            buffers: Vec::new(),
            shear_cells: CellShear::default(),
            resultants: Vec::new(),
        })
    }

    /// Kinetic energy with the rotational inertia as the step uses it,
    /// `sum m |u|^2 / 2 + a (m h^2 / 12) |r|^2 / 2` (`a` the rotary-inertia scale).
    pub fn kinetic_energy(&self) -> f64 {
        let a = self.settings.rotary_inertia_scale;
        let p = &self.points;
        (0..p.len())
            .map(|i| {
                let (m, h) = (p.mass[i], p.thickness[i]);
                let (u, r) = (p.velocity[i], p.rotation_rate[i]);
                0.5 * m * dot(u, u) + 0.5 * a * m * h * h / 12.0 * dot(r, r)
            })
            .sum()
    }

    /// The explicit limits (no safety factor).
    pub fn time_steps(&self) -> PlateTimeSteps {
        let g = self.model.shear_modulus();
        let e = self.model.young_modulus();
        let nu = e / (2.0 * g) - 1.0;
        let c = (e / (self.density * (1.0 - nu * nu))).sqrt();
        let hg = self.lat.h[0].min(self.lat.h[1]).min(self.lat.h[2]);
        // failed points carry no stress: their thinning does not limit the step
        let hmin = self
            .points
            .thickness
            .iter()
            .zip(&self.points.failed)
            .filter(|(_, failed)| !**failed)
            .fold(f64::INFINITY, |a, (&b, _)| a.min(b));
        let k = self.settings.shear_correction;
        let a = self.settings.rotary_inertia_scale;
        let omega = (12.0 * k * g / (self.density * hmin * hmin * a)).sqrt();
        PlateTimeSteps {
            membrane: hg / c * self.membrane_seeding_factor(),
            rotational: 2.0 / omega,
        }
    }

    /// How much the membrane limit `h_grid / c` shrinks for the way the points reach their
    /// vertices (1 for a flat plate seeded evenly, e.g. 2 x 2 per cell at Gauss positions;
    /// below 1 where a curved surface reaches vertices only with small weights).
    ///
    /// Gershgorin's bound on the membrane frequencies, per vertex `v`,
    /// `omega_v^2 <= (E' / rho) sum_p V_p |I_s g_pv| S_p / sum_p V_p w_pv`
    /// (`S_p = sum_u |I_s g_pu|`, `w`, `g` the trilinear weights and gradients), is compared
    /// with its value for the evenly seeded flat plate, for which `h_grid / c` is the verified
    /// limit: the factor is `sqrt(reference / max_v bound_v)`, at most 1.
    pub fn membrane_seeding_factor(&self) -> f64 {
        let lat = self.lat;
        let gmap = VertexMap::global(&lat);
        let pts = &self.points;
        let mut sums = vec![[0.0f64; 2]; lat.num_vertices()];
        for p in 0..pts.len() {
            let Some(s) = stencils(&lat, pts.position[p]) else {
                continue;
            };
            let n = pts.normal[p];
            let vol = pts.area[p] * pts.thickness[p];
            let mut gs = [(0usize, 0.0, 0.0); 8];
            let mut k = 0;
            visit(&gmap, &s, |v, w, g| {
                let d = dot(g, n);
                let gi = [g[0] - d * n[0], g[1] - d * n[1], g[2] - d * n[2]];
                gs[k] = (v, w, norm(gi));
                k += 1;
            });
            let sp: f64 = gs.iter().map(|g| g.2).sum();
            let loaded = !pts.failed[p];
            for (v, w, gl) in gs {
                if loaded {
                    sums[v][0] += vol * gl * sp;
                }
                sums[v][1] += vol * w;
            }
        }
        // vertices a point has only just reached (less than 1% of a mean point's volume) do
        // not set the bound: moving plates reach new vertices every step (without this the
        // perforated wing-tank panel took 15 times as many steps), and their weight in the
        // points' update is as small
        let mean_volume = (0..pts.len())
            .map(|p| pts.area[p] * pts.thickness[p])
            .sum::<f64>()
            / pts.len().max(1) as f64;
        let worst = sums
            .iter()
            .filter(|s| s[1] > 0.01 * mean_volume)
            .map(|s| s[0] / s[1])
            .fold(0.0f64, f64::max);
        // the evenly seeded flat plate: four points per cell at the 2-point Gauss positions
        let a = 0.5 + 0.5 / 3f64.sqrt();
        let b = 1.0 - a;
        let s4 = std::f64::consts::SQRT_2 + 2.0 * (a * a + b * b).sqrt();
        let hg = lat.h[0].min(lat.h[1]).min(lat.h[2]);
        let reference = s4 * s4 / (hg * hg);
        // round-off above the reference (the flat plate itself) changes nothing
        if worst > reference * (1.0 + 1e-9) {
            (reference / worst).sqrt()
        } else {
            1.0
        }
    }

    /// Deposits mass, momentum, rotation rate, inertia and the forces (METHOD 5b steps 1-2),
    /// sets the vertex velocity and rotation rate (with boundary conditions), clears the
    /// external force. `pressure` adds `p I` to the mean stress of each point (immersed
    /// plates, METHOD step 3).
    ///
    /// # Errors
    /// [`MpmError::PointArrayLength`] for a pressure of the wrong length.
    pub fn project_to_vertices(&mut self, pressure: Option<&[f64]>) -> Result<(), MpmError> {
        if let Some(p) = pressure
            && p.len() != self.points.len()
        {
            return Err(MpmError::PointArrayLength {
                what: "point pressure",
                expected: self.points.len(),
                found: p.len(),
            });
        }
        self.partition.bin(&self.lat, &self.points.position);
        let lat = self.lat;
        let st = self.settings;
        let centre = st.shear_integration == ShearIntegration::CellCentre;
        let legacy = st.shear_integration == ShearIntegration::CellCentreStencil;
        let pts = &self.points;
        let nl = pts.num_layers();
        let mut res = std::mem::take(&mut self.resultants);
        res.resize(pts.len(), ([0.0; 6], [0.0; 3], [[0.0; 3]; 3]));
        res.par_iter_mut().enumerate().for_each(|(p, out)| {
            *out = if pts.failed[p] {
                ([0.0; 6], [0.0; 3], [[0.0; 3]; 3])
            } else {
                let n = pts.normal[p];
                let r = thickness_resultants(
                    &pts.layers,
                    &pts.stress[p * nl..(p + 1) * nl],
                    pts.thickness[p],
                    n,
                    st.shear_correction,
                );
                let is = in_surface_projector(n);
                let mut sb = r.mean_stress;
                if let Some(pr) = pressure {
                    sb[0] += pr[p];
                    sb[1] += pr[p];
                    sb[2] += pr[p];
                }
                let full = crate::tensor3::sym_to_mat(&sb);
                (sym(&mul(&mul(&is, &full), &is)), r.shear, r.moment)
            };
        });
        if centre {
            // the cell-mean shear stress, work conjugate of the cell-mean shear strain rate
            self.shear_cells.group(&lat, &pts.position, &pts.failed);
            let values: Vec<[f64; 4]> = (0..pts.len())
                .map(|p| {
                    let v = pts.area[p] * pts.thickness[p];
                    let t = res[p].1;
                    [v * t[0], v * t[1], v * t[2], v]
                })
                .collect();
            let mut shared = vec![[0.0; 3]; pts.len()];
            self.shear_cells.share(&values, &pts.normal, &mut shared);
            for (r, t) in res.iter_mut().zip(&shared) {
                r.1 = *t;
            }
        }
        let res_ref = &res;
        self.partition
            .deposit(&mut self.buffers, &mut self.field.sums, |p, map, buf| {
                let x = pts.position[p];
                let n = pts.normal[p];
                let Some(s) = stencils(&lat, x) else {
                    return;
                };
                let m = pts.mass[p];
                let h = pts.thickness[p];
                let vol = pts.area[p] * h;
                let u = pts.velocity[p];
                let r = pts.rotation_rate[p];
                let j = st.rotary_inertia_scale * m * h * h / 12.0;
                let (sm, tau, mo) = res_ref[p];
                let c = if legacy {
                    cell_centre_stencil(&s, n)
                } else {
                    s
                };
                visit_pair(map, &s, &c, |v, w, g, wc, gc| {
                    let b = &mut buf[v];
                    let mw = m * w;
                    b.mass += mw;
                    b.volume += vol * w;
                    b.inertia += j * w;
                    let smg = sym_mul_vec(&sm, g);
                    let tg = dot(tau, gc);
                    let mg = mul_vec(&mo, g);
                    for a in 0..3 {
                        b.momentum[a] += mw * u[a];
                        b.rotation_momentum[a] += mw * r[a];
                        b.force[a] -= vol * (smg[a] + n[a] * tg);
                        b.moment_force[a] -= vol * (mg[a] + tau[a] * wc);
                    }
                });
            });
        self.resultants = res;
        let f = &mut self.field;
        f.velocity
            .par_iter_mut()
            .zip(f.rotation_rate.par_iter_mut())
            .zip(f.sums.par_iter())
            .for_each(|((v, r), s)| {
                if s.mass > 0.0 {
                    *v = std::array::from_fn(|a| s.momentum[a] / s.mass);
                    *r = std::array::from_fn(|a| s.rotation_momentum[a] / s.mass);
                } else {
                    *v = [0.0; 3];
                    *r = [0.0; 3];
                }
            });
        self.constraints.apply_velocity(&mut f.velocity);
        self.constraints.apply_rotation(&mut f.rotation_rate);
        for e in f.external_force.iter_mut() {
            *e = [0.0; 3];
        }
        Ok(())
    }

    /// Spreads per-point forces (e.g. a surface load `-q A n`) to the vertices with S1, into
    /// the external force. Call after [`PlateBody::project_to_vertices`].
    ///
    /// # Errors
    /// [`MpmError::PointArrayLength`] if `forces` is not one per point.
    pub fn add_point_forces(&mut self, forces: &[Vec3]) -> Result<(), MpmError> {
        if forces.len() != self.points.len() {
            return Err(MpmError::PointArrayLength {
                what: "point forces",
                expected: self.points.len(),
                found: forces.len(),
            });
        }
        let gmap = VertexMap::global(&self.lat);
        for (p, fp) in forces.iter().enumerate() {
            if let Some(s) = stencils(&self.lat, self.points.position[p]) {
                visit(&gmap, &s, |v, w, _| {
                    for a in 0..3 {
                        self.field.external_force[v][a] += w * fp[a];
                    }
                });
            }
        }
        Ok(())
    }

    /// Vertex update (METHOD 5b step 3) with gravity; boundary conditions on u and r.
    pub fn advance_vertices(&mut self, dt: f64, gravity: Vec3) {
        let damp = 1.0 / (1.0 + self.settings.damping * dt);
        let f = &mut self.field;
        for v in 0..f.sums.len() {
            let s = f.sums[v];
            if s.mass > 0.0 {
                for a in 0..3 {
                    f.velocity_new[v][a] = damp
                        * (f.velocity[v][a]
                            + dt * ((s.force[a] + f.external_force[v][a]) / s.mass + gravity[a]));
                    f.rotation_rate_new[v][a] =
                        damp * (f.rotation_rate[v][a] + dt * s.moment_force[a] / s.inertia);
                }
            } else {
                f.velocity_new[v] = [0.0; 3];
                f.rotation_rate_new[v] = [0.0; 3];
            }
        }
        self.constraints.apply_velocity(&mut f.velocity_new);
        self.constraints.apply_rotation(&mut f.rotation_rate_new);
    }

    /// Coupled vertex update: `u^L = u + dv` (the rotation rate advances with its own
    /// moment force as in [`PlateBody::advance_vertices`]).
    ///
    /// # Errors
    /// [`MpmError::VertexArrayLength`] if `dv` is not one per vertex.
    pub fn set_velocity_change(&mut self, dt: f64, dv: &[Vec3]) -> Result<(), MpmError> {
        if dv.len() != self.field.sums.len() {
            return Err(MpmError::VertexArrayLength {
                what: "vertex velocity change",
                expected: self.field.sums.len(),
                found: dv.len(),
            });
        }
        self.advance_vertices(dt, [0.0; 3]);
        let f = &mut self.field;
        for v in 0..dv.len() {
            for a in 0..3 {
                f.velocity_new[v][a] = f.velocity[v][a] + dv[v][a];
            }
        }
        self.constraints.apply_velocity(&mut f.velocity_new);
        Ok(())
    }

    /// Back to the points and the layer updates (METHOD 5b steps 4-5).
    ///
    /// # Errors
    /// [`MpmError::PointOutsideGrid`], [`MpmError::Constitutive`], [`MpmError::NonFinite`].
    pub fn interpolate_to_points(&mut self, dt: f64) -> Result<(), MpmError> {
        let lat = self.lat;
        let gmap = VertexMap::global(&lat);
        let st = self.settings;
        let centre = st.shear_integration == ShearIntegration::CellCentre;
        let legacy = st.shear_integration == ShearIntegration::CellCentreStencil;
        let alpha = st.flip_fraction;
        let field = &self.field;
        let model = &self.model;
        // the velocity each vertex contributes to the gradients (see
        // `PlateSettings::small_mass_fraction`)
        let min_mass = st.small_mass_fraction * self.points.mass.iter().sum::<f64>()
            / self.points.len().max(1) as f64;
        let gradient_velocity: Vec<Vec3> = field
            .sums
            .par_iter()
            .zip(field.velocity.par_iter().zip(&field.velocity_new))
            .map(|(s, (vo, vn))| {
                if s.mass > 0.0 && s.mass < min_mass {
                    *vo
                } else {
                    *vn
                }
            })
            .collect();
        let gradient_velocity = &gradient_velocity;
        // reduced shear: the cell means of the points' own shear strain rates
        // `I_s grad u^T n + I_s r`, evaluated with the new vertex fields
        let shared_shear = if centre {
            let pts = &self.points;
            let values: Vec<[f64; 4]> = (0..pts.len())
                .into_par_iter()
                .map(|p| {
                    let n = pts.normal[p];
                    let Some(s) = stencils(&lat, pts.position[p]) else {
                        return [0.0; 4];
                    };
                    let mut gun = [0.0; 3];
                    let mut rp = [0.0; 3];
                    visit(&gmap, &s, |v, w, g| {
                        let un = dot(gradient_velocity[v], n);
                        let rn = field.rotation_rate_new[v];
                        for a in 0..3 {
                            gun[a] += un * g[a];
                            rp[a] += w * rn[a];
                        }
                    });
                    let gam: Vec3 = std::array::from_fn(|a| gun[a] + rp[a]);
                    let d = dot(gam, n);
                    let vol = pts.area[p] * pts.thickness[p];
                    [
                        vol * (gam[0] - d * n[0]),
                        vol * (gam[1] - d * n[1]),
                        vol * (gam[2] - d * n[2]),
                        vol,
                    ]
                })
                .collect();
            self.shear_cells.group(&lat, &pts.position, &pts.failed);
            let mut shared = vec![[0.0; 3]; pts.len()];
            self.shear_cells.share(&values, &pts.normal, &mut shared);
            shared
        } else {
            Vec::new()
        };
        let shared_shear = &shared_shear;
        let pts = &mut self.points;
        let nl = pts.layers.len();
        let layers = pts.layers.clone();
        let bad = (
            pts.position.par_chunks_mut(CHUNK),
            pts.velocity.par_chunks_mut(CHUNK),
            pts.normal.par_chunks_mut(CHUNK),
            pts.rotation_rate.par_chunks_mut(CHUNK),
            pts.thickness.par_chunks_mut(CHUNK),
            pts.area.par_chunks_mut(CHUNK),
            pts.stress.par_chunks_mut(CHUNK * nl),
            pts.history.par_chunks_mut(CHUNK * nl),
            pts.failed.par_chunks_mut(CHUNK),
            pts.internal_energy.par_chunks_mut(CHUNK),
        )
            .into_par_iter()
            .enumerate()
            .filter_map(|(c, (xs, us, ns, rs, hs, areas, ss, hist, fails, es))| {
                for q in 0..xs.len() {
                    let p = c * CHUNK + q;
                    let n = ns[q];
                    let Some(s) = stencils(&lat, xs[q]) else {
                        return Some((p, None));
                    };
                    let mut vpic = [0.0; 3];
                    let mut dv = [0.0; 3];
                    let mut rpic = [0.0; 3];
                    let mut dr = [0.0; 3];
                    let mut gu = [[0.0; 3]; 3];
                    let mut gr = [[0.0; 3]; 3];
                    let mut rc = [0.0; 3];
                    let mut guc = [[0.0; 3]; 3];
                    let c = if legacy {
                        cell_centre_stencil(&s, n)
                    } else {
                        s
                    };
                    visit_pair(&gmap, &s, &c, |v, w, g, wc, gc| {
                        let vn = field.velocity_new[v];
                        let vo = field.velocity[v];
                        let rn = field.rotation_rate_new[v];
                        let ro = field.rotation_rate[v];
                        for a in 0..3 {
                            vpic[a] += w * vn[a];
                            dv[a] += w * (vn[a] - vo[a]);
                            rpic[a] += w * rn[a];
                            dr[a] += w * (rn[a] - ro[a]);
                            rc[a] += wc * rn[a];
                            let vg = gradient_velocity[v][a];
                            for b in 0..3 {
                                gu[a][b] += vg * g[b];
                                gr[a][b] += rn[a] * g[b];
                                guc[a][b] += vg * gc[b];
                            }
                        }
                    });
                    let u = us[q];
                    for a in 0..3 {
                        us[q][a] = alpha * (u[a] + dv[a]) + (1.0 - alpha) * vpic[a];
                        xs[q][a] += dt * vpic[a];
                    }
                    let perp = |v: Vec3| {
                        let d = dot(v, n);
                        [v[0] - d * n[0], v[1] - d * n[1], v[2] - d * n[2]]
                    };
                    let rk = perp(rpic);
                    let (mut a_part, b_part) = plate_strain_rate_parts(&gu, &gr, rk, n);
                    if centre {
                        // the cell's mean transverse shear strain rate replaces the point's
                        // own (its symmetric part only: the spin stays the point's)
                        let is = in_surface_projector(n);
                        let q_p = mul_vec(&is, mul_vec(&transpose(&gu), n));
                        let shared = shared_shear[p];
                        let d: Vec3 = std::array::from_fn(|a| 0.5 * (shared[a] - q_p[a] - rk[a]));
                        a_part = add_scaled(&a_part, 1.0, &outer(n, d));
                        a_part = add_scaled(&a_part, 1.0, &outer(d, n));
                    } else if legacy {
                        // transverse shear with the cell centre's factors
                        let is = in_surface_projector(n);
                        let q_p = mul_vec(&is, mul_vec(&transpose(&gu), n));
                        let q_c = mul_vec(&is, mul_vec(&transpose(&guc), n));
                        let rck = perp(rc);
                        let dq = [q_c[0] - q_p[0], q_c[1] - q_p[1], q_c[2] - q_p[2]];
                        let drk = [rck[0] - rk[0], rck[1] - rk[1], rck[2] - rk[2]];
                        a_part = add_scaled(&a_part, 1.0, &outer(n, dq));
                        a_part = add_scaled(&a_part, 1.0, &outer(drk, n));
                    }
                    let rot = match st.rotation {
                        FrameRotation::Dienes => {
                            polar_rotation(&add_scaled(&IDENTITY, dt, &a_part))
                        }
                        FrameRotation::HughesWinget => hughes_winget(&a_part, dt),
                        FrameRotation::None => IDENTITY,
                    };
                    let qf = local_frame(n);
                    let qt = transpose(&qf);
                    let h = hs[q];
                    let vol = areas[q] * h;
                    let mut d33 = 0.0;
                    let mut power = 0.0;
                    let mut all_failed = true;
                    for l in 0..nl {
                        let z = layers.position[l] * h;
                        let lg = add_scaled(&a_part, z, &b_part);
                        let d = sym(&lg);
                        let d_loc = sym_rotate(&qf, &d);
                        let idx = q * nl + l;
                        let old = ss[idx];
                        let mut s_loc = sym_rotate(&qf, &old);
                        match model.update_plane_stress(&mut s_loc, &mut hist[idx], &d_loc, dt) {
                            Ok(x) => d33 += layers.weight[l] * x,
                            Err(e) => return Some((p, Some(e))),
                        }
                        // a failed layer of a plate carries nothing (plane stress leaves
                        // no confined pressure): the crack opens freely
                        let s_new = if hist[idx].failed {
                            [0.0; 6]
                        } else {
                            sym_rotate(&rot, &sym_rotate(&qt, &s_loc))
                        };
                        ss[idx] = s_new;
                        let mid: Sym3 = std::array::from_fn(|k| 0.5 * (old[k] + s_new[k]));
                        power += layers.weight[l] * sym_contract(&mid, &d);
                        all_failed &= hist[idx].failed;
                    }
                    es[q] += vol * power * dt;
                    // A point failed through its thickness is a fragment: it keeps its
                    // thickness and area. (Its plane-stress d33 is no longer a material
                    // response; on the fine wing-tank grid a failed point's thickness grew
                    // as (1 + dt d33) per step to 4e187 m, and its rotary inertia
                    // overflowed.)
                    // Thickness and area grow as exp(dt d33) and exp(dt tr d): the exact
                    // solution over the step at a constant rate, positive however large
                    // the compression (the linear factor 1 + dt d would turn negative past
                    // dt d = -1).
                    if !all_failed {
                        hs[q] = h * (dt * d33).exp();
                        areas[q] *= (dt * (a_part[0][0] + a_part[1][1] + a_part[2][2])).exp();
                    }
                    fails[q] = all_failed;
                    // rotation rate: FLIP/PIC, perpendicular to n, normal update, frame term
                    let r_old = rs[q];
                    let rn: Vec3 = std::array::from_fn(|a| {
                        alpha * (r_old[a] + dr[a]) + (1.0 - alpha) * rpic[a]
                    });
                    let rn = perp(rn);
                    let nn = [n[0] + dt * rn[0], n[1] + dt * rn[1], n[2] + dt * rn[2]];
                    let len = norm(nn);
                    ns[q] = [nn[0] / len, nn[1] / len, nn[2] / len];
                    let r2 = dot(rn, rn);
                    rs[q] = [
                        rn[0] - dt * r2 * n[0],
                        rn[1] - dt * r2 * n[1],
                        rn[2] - dt * r2 * n[2],
                    ];
                    if !(len.is_finite() && us[q].iter().all(|c| c.is_finite())) {
                        return Some((p, None));
                    }
                }
                None
            })
            .min_by_key(|(p, _)| *p);
        match bad {
            None => Ok(()),
            Some((p, Some(e))) => Err(MpmError::Constitutive {
                point: p,
                source: e,
            }),
            Some((p, None)) => {
                let x = self.points.position[p];
                if self.lat.cell_of(x).is_none() {
                    Err(MpmError::PointOutsideGrid {
                        point: p,
                        position: x,
                    })
                } else {
                    Err(MpmError::NonFinite {
                        what: "plate velocity or normal",
                        point: p,
                    })
                }
            }
        }
    }

    /// One standalone step.
    ///
    /// # Errors
    /// As the phases.
    pub fn step(&mut self, dt: f64, gravity: Vec3) -> Result<(), MpmError> {
        self.project_to_vertices(None)?;
        self.advance_vertices(dt, gravity);
        self.interpolate_to_points(dt)
    }

    /// Sub-cycled standalone step: `n = ceil(dt / (cfl * limit))` plate steps of `dt / n`
    /// with the per-point forces `forces` (if any) held over the sub-steps. Returns `n`.
    ///
    /// # Errors
    /// As the phases.
    pub fn step_subcycled(
        &mut self,
        dt: f64,
        cfl: f64,
        gravity: Vec3,
        forces: Option<&[Vec3]>,
    ) -> Result<usize, MpmError> {
        let limit = cfl * self.time_steps().limit();
        let n = (dt / limit).ceil().max(1.0) as usize;
        let sub = dt / n as f64;
        for _ in 0..n {
            self.project_to_vertices(None)?;
            if let Some(f) = forces {
                self.add_point_forces(f)?;
            }
            self.advance_vertices(sub, gravity);
            self.interpolate_to_points(sub)?;
        }
        Ok(n)
    }
}
