//! Explicit MPM for one solid body (Sulsky, Chen & Schreyer 1994; Sulsky & Schreyer 1996):
//! points -> vertices (mass, momentum, volume, internal force), the vertex update, vertices
//! -> points (FLIP with an optional PIC blend, Brackbill & Ruppel 1986), positions from the
//! vertex velocity, and the stress update at the points with the Dienes rotation
//! (Dienes 1979) of the incremental deformation `I + dt L` (METHOD steps 1, 3, 5, 6).
//!
//! The step is split into phases so that a coupling layer can act between them:
//! [`SolidBody::project_to_vertices`] (METHOD step 1 and 3), then either
//! [`SolidBody::advance_vertices`] (standalone) or [`SolidBody::set_velocity_change`]
//! (coupled, METHOD step 5), then [`SolidBody::interpolate_to_points`].

use grid::Grid;
use rayon::prelude::*;

use crate::batch_stress_update::{BATCH, update_chunk_stress, update_slices_stress};
use crate::error::MpmError;
use crate::incremental_kinematics::BatchMat;
use crate::instruction_set::with_widest_vectors;
use crate::material_response::StressUpdate;
use crate::parallel_deposit::{Accumulator, PairRecord, SlabPartition};
use crate::shape_functions::{
    GROUP, Lanes, Lattice, ShapeFunction, VertexMap, VertexMassRule, for_each_gimp_mirrored,
    for_each_linear_mapped, interpolate_linear_lanes, linear_frame, linear_frame_mapped,
    linear_row_lanes, linear_rows, reflect,
};
use crate::solid_points::SolidPoints;
use crate::tensor3::{Mat3, Sym3, Vec3, dot, sym_mul_vec};
use crate::vertex_boundary::VertexConstraints;
use crate::vertex_fields::{VertexField, VertexSums};

/// When the stress is updated within the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpdateOrder {
    /// Update stress first: from the projected (start-of-step) vertex velocity, before the
    /// internal force is formed.
    Usf,
    /// Update stress last: from the end-of-step vertex velocity (one fused gather).
    #[default]
    Usl,
    /// Modified USL (Sulsky et al. 1994): the updated point momenta are projected again
    /// and the stress is updated from that mass-weighted vertex velocity (robust where a
    /// vertex holds little mass).
    Musl,
}

/// How the stress is carried with the material's rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FrameRotation {
    /// Dienes: `R` from the polar decomposition of `I + dt L`, `sigma <- R sigma R^T`.
    #[default]
    Dienes,
    /// Hughes-Winget: `R = (I - dt W/2)^-1 (I + dt W/2)`, `W` the spin (cheaper).
    HughesWinget,
    /// No rotation (small-rotation problems).
    None,
}

/// Numerical choices of a solid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolidSettings {
    /// Shape function of the transfers.
    pub shape: ShapeFunction,
    /// Mass that divides the force.
    pub mass_rule: VertexMassRule,
    /// Stress update order.
    pub order: UpdateOrder,
    /// FLIP fraction: 1 is pure FLIP, 0 pure PIC.
    pub flip_fraction: f64,
    /// Points per cell per axis at seeding (sets the GIMP half-width `h / (2 n)`).
    pub points_per_cell: [usize; 3],
    /// Reorder the points by cell every this many steps (0: never).
    pub sort_interval: usize,
    /// Frame rotation of the stress.
    pub rotation: FrameRotation,
    /// Volumetric locking treatment of the rate of deformation.
    pub dilatation: Dilatation,
    /// USL: vertices holding less than this fraction of the mean point mass, or less than
    /// the stability threshold below, enter the velocity gradient of the stress update with
    /// their projected (start-of-step) velocity `sum m_p u_p S / m_v` instead of the updated
    /// one. A vertex that a point has only just reached (a free surface crossing a vertex
    /// plane) has an acceleration `f / m_v` of order `1 / S` while its weight `S` in the
    /// point's FLIP increment and position is small, so those stay bounded (and are left
    /// exact: momentum is conserved), but its shape-function gradient is not small, and the
    /// gradient `L` of the points nearby blows up. A minimum-mass rule in the spirit of
    /// Uintah's `min_mass_for_acceleration`, applied to the gradient only. 0 disables it
    /// (both parts). The default is 5 %: at 1 % the top points on the axis of the Taylor
    /// bar (USL, cell-averaged dilatation, 2^3 points per cell, R0/h = 8) were crushed to a
    /// negative volume at 64 us by the gradient of a vertex just above them holding a few
    /// per cent of a point's mass (5 % and 20 % both complete, 17.22 and 17.21 mm at 70 us).
    ///
    /// The stability threshold: a layer of points at the distance `t h` behind a vertex
    /// plane that they alone reach gives the vertex the mass `t m_full / 2` (`m_full =
    /// rho V_cell`, an interior vertex's) and multiplies the stress of those points by
    /// `1 - C^2 / t` per USL step (`C = c dt / h`, `c^2 = M / rho`, `M` the p-wave
    /// modulus): it grows for `t < C^2 / 2`, i.e. `m_v < M dt^2 V_cell / (4 h^2)` (the
    /// density cancels). A fixed fraction of the point mass covers that only for small
    /// `C` (with `2^3` points per cell, 5 % of a point's mass is `t = 1.25 %`, enough for
    /// `C < 0.16`): a rigidly translating block at CFL 0.4 grew a spurious stress from
    /// round-off to 1e8 Pa in a few hundred steps. So a vertex below `M dt^2 V_cell /
    /// (4 h^2)` (halved per axis on which it lies on a grid face that is not a mirror
    /// plane) counts as small too. Flagging more than that (up to 4x) made the block
    /// unstable at CFL 0.5 to 0.6: the start-of-step velocity is itself a lagged,
    /// inconsistent value at a vertex that holds real mass; with the threshold above the
    /// block stays at round-off up to CFL 0.7.
    pub small_mass_fraction: f64,
    /// Whether the points' deformation gradient `F` is updated, `F <- (I + dt L) F`
    /// (default true). No response of this crate reads it (the J2 updates are rate forms
    /// rotated with the increment's own rotation, and the volume follows `det(I + dt L)`),
    /// so a run whose outputs do not need `F` may leave it alone: it then stays as it was
    /// (the identity for new points), and the step saves about 8 ns per point (of 157 on
    /// the benchmark's case). The other results are the same bit for bit.
    pub track_deformation_gradient: bool,
}

/// How the volumetric part of the velocity gradient is taken at a point.
///
/// With linear shape functions and `2 x 2 x 2` points per cell every point imposes its own
/// volume-change constraint: nearly incompressible (plastic) flow then locks, as the
/// trilinear hexahedron does under full integration. Averaging the dilatation over the cell
/// leaves one volumetric constraint per cell, the mean-dilatation (B-bar) idea of Nagtegaal,
/// Parks & Rice (1974) and Hughes (1980) carried to MPM as in the cell-based F-bar of
/// Coombs, Charlton, Cortis & Augarde (2018) Comput. Geotech. 97:54 (here in rate form on
/// `L`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Dilatation {
    /// Each point's own `tr L` (standard MPM).
    #[default]
    PerPoint,
    /// `L <- L + (tr_c - tr L) I / 3`, `tr_c` the volume-weighted mean `tr L` of the points
    /// in the point's cell (summed in point order: independent of the thread count); and,
    /// its work-conjugate, the internal force from the stress with each point's mean stress
    /// replaced by the volume-weighted mean of its cell (the B-bar pairing, Hughes 1980), so
    /// that the averaging does not feed energy into the relative motion of the points of a
    /// cell that carry different pressures.
    CellAverage,
}

impl Default for SolidSettings {
    fn default() -> Self {
        SolidSettings {
            shape: ShapeFunction::Linear,
            mass_rule: VertexMassRule::SameAsMomentum,
            order: UpdateOrder::Usl,
            flip_fraction: 1.0,
            points_per_cell: [2, 2, 2],
            sort_interval: 20,
            rotation: FrameRotation::Dienes,
            dilatation: Dilatation::PerPoint,
            small_mass_fraction: 5e-2,
            track_deformation_gradient: true,
        }
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct VectorSum(Vec3);

impl Accumulator for VectorSum {
    #[inline]
    fn accumulate(&mut self, o: &Self) {
        for a in 0..3 {
            self.0[a] += o.0[a];
        }
    }
}

/// One solid body: its points, its material, its own vertex fields.
#[derive(Debug, Clone)]
pub struct SolidBody<M: StressUpdate> {
    /// The points.
    pub points: SolidPoints,
    /// The stress update.
    pub model: M,
    /// Reference density (for the wave speed).
    pub density: f64,
    /// Numerical choices.
    pub settings: SolidSettings,
    /// This body's vertex fields.
    pub field: VertexField,
    /// Vertex boundary conditions.
    pub constraints: VertexConstraints,
    grid: Grid,
    lat: Lattice,
    partition: SlabPartition,
    buffers: Vec<Vec<VertexSums>>,
    vector_buffers: Vec<Vec<VectorSum>>,
    vector_out: Vec<VectorSum>,
    velocity_gradient: Vec<Mat3>,
    cell_dilatation: Vec<[f64; 2]>,
    gather_vertex: Vec<GatherVertex>,
    gather_pairs: Vec<[[f64; 2]; 9]>,
    start_positions: Vec<Vec3>,
    force_pressure: Vec<f64>,
    point_cell: Vec<Option<usize>>,
    field_buffers: Vec<Vec<PairRecord<8>>>,
    stiffness_mass: f64,
    steps: usize,
}

const CHUNK: usize = 1024;

/// What the vertex-to-point gather reads at a vertex, interleaved so that one point touches
/// one record per vertex: the end-of-step velocity, its change over the step, and the
/// velocity that enters the velocity gradient (the start-of-step one at small-mass
/// vertices, see [`SolidSettings::small_mass_fraction`]).
#[derive(Debug, Clone, Copy, Default)]
struct GatherVertex {
    velocity: Vec3,
    change: Vec3,
    gradient_velocity: Vec3,
}

/// A per-point stencil visitor: shape function and half-widths.
#[derive(Clone, Copy)]
struct Shape {
    kind: ShapeFunction,
    half: Vec3,
    /// Grid faces that are mirror (symmetry) planes for GIMP, `[axis][lower, upper]`.
    mirror: [[bool; 2]; 3],
    /// The stability part of the small-mass threshold of an interior vertex,
    /// `M dt^2 V_cell / (4 h^2)` (see [`SolidSettings::small_mass_fraction`]), set for the
    /// step by [`SolidBody::interpolate_to_points`]; 0 unless the order is USL.
    stiffness_mass: f64,
}

impl Shape {
    /// Calls `f(vertex, weight, gradient, flip)` over the stencil of `x` (`flip`: the axes
    /// across which a GIMP ghost vertex is mirrored, see [`for_each_gimp_mirrored`]; 0 for
    /// S1). False outside the grid.
    #[inline(always)]
    fn visit<F: FnMut(usize, f64, Vec3, u8)>(
        &self,
        lat: &Lattice,
        map: &VertexMap,
        x: Vec3,
        mut f: F,
    ) -> bool {
        match self.kind {
            ShapeFunction::Linear => for_each_linear_mapped(lat, map, x, |v, w, g| f(v, w, g, 0)),
            ShapeFunction::Gimp => for_each_gimp_mirrored(lat, map, x, self.half, self.mirror, f),
        }
    }
}

impl Shape {
    /// Whether vertex `v` holding `mass` is a small-mass vertex ([`SolidSettings::
    /// small_mass_fraction`]) as the full, mirrored problem sees it: a vertex on a symmetry
    /// plane of an active axis also holds the mass of the points' mirror images there (twice
    /// its own per plane), so a half problem decides as the full one does. Small: below
    /// `min_mass` (the fraction of the mean point mass), or below the stability threshold
    /// [`Shape::stiffness_mass`], halved for each axis on which the vertex lies on a grid face
    /// that is not a mirror plane (its support there is half a full vertex's).
    #[inline]
    fn small_mass(&self, lat: &Lattice, v: usize, mass: f64, min_mass: f64) -> bool {
        if mass >= min_mass && mass >= self.stiffness_mass {
            return false;
        }
        let ijk = [
            v % lat.nv[0],
            (v / lat.nv[0]) % lat.nv[1],
            v / (lat.nv[0] * lat.nv[1]),
        ];
        let mut m = mass;
        let mut stiff = self.stiffness_mass;
        for a in 0..3 {
            let lower = ijk[a] == 0;
            let upper = ijk[a] == lat.cells[a];
            let on_mirror = (lower && self.mirror[a][0]) || (upper && self.mirror[a][1]);
            if lat.cells[a] > 1 && on_mirror {
                m *= 2.0;
            } else if lower || upper {
                stiff *= 0.5;
            }
        }
        m < min_mass || m < stiff
    }
}

/// `L = sum_v u_v (x) grad S_v` at `x`.
#[inline(always)]
fn velocity_gradient_at(
    lat: &Lattice,
    gmap: &VertexMap,
    shape: Shape,
    vel: &[Vec3],
    small_mass: Option<(&[VertexSums], f64, &[Vec3])>,
    x: Vec3,
) -> Mat3 {
    let mut l = [[0.0; 3]; 3];
    shape.visit(lat, gmap, x, |v, _, g, flip| {
        let vn = reflect(
            match small_mass {
                Some((sums, min_mass, projected))
                    if shape.small_mass(lat, v, sums[v].mass, min_mass) =>
                {
                    projected[v]
                }
                _ => vel[v],
            },
            flip,
        );
        for a in 0..3 {
            l[a][0] += vn[a] * g[0];
            l[a][1] += vn[a] * g[1];
            l[a][2] += vn[a] * g[2];
        }
    });
    l
}

/// `sum m` in four interleaved partial sums (a fixed order: the same for any thread count),
/// for the small-mass threshold: four independent additions per step instead of one chain.
fn summed_mass(mass: &[f64]) -> f64 {
    let (quads, rest) = mass.as_chunks::<4>();
    let mut acc = [0.0; 4];
    for q in quads {
        for l in 0..4 {
            acc[l] += q[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest.iter().sum::<f64>()
}

/// The vertex velocity `momentum / mass` (zero without mass).
#[inline(always)]
fn vertex_velocity(s: &VertexSums) -> Vec3 {
    if s.mass > 0.0 {
        [
            s.momentum[0] / s.mass,
            s.momentum[1] / s.mass,
            s.momentum[2] / s.mass,
        ]
    } else {
        [0.0; 3]
    }
}

/// Why a point kernel stopped.
#[derive(Debug, Clone, PartialEq)]
enum PointFault {
    Outside,
    NonFinite,
    Model(constitutive::SolidError),
}

fn fault_error(points: &SolidPoints, p: usize, fault: PointFault) -> MpmError {
    match fault {
        PointFault::Outside => MpmError::PointOutsideGrid {
            point: p,
            position: points.position[p],
        },
        PointFault::NonFinite => MpmError::NonFinite {
            what: "velocity",
            point: p,
        },
        PointFault::Model(source) => MpmError::Constitutive { point: p, source },
    }
}

/// `(I - dt W/2)^-1 (I + dt W/2)` for the spin `W = skew(L)`: the Cayley transform of the
/// skew `A = dt W / 2` with axial vector `w`, in closed form
/// `I + 2 (A + A^2) / (1 + w.w)` with `A^2 = w w^T - (w.w) I` (one division, no inverse).
#[inline(always)]
pub(crate) fn hughes_winget(l: &Mat3, dt: f64) -> Mat3 {
    let h = 0.25 * dt;
    // A = dt/2 (L - L^T)/2: A[2][1] = w0, A[0][2] = w1, A[1][0] = w2
    let w = [
        h * (l[2][1] - l[1][2]),
        h * (l[0][2] - l[2][0]),
        h * (l[1][0] - l[0][1]),
    ];
    let ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    let c = 2.0 / (1.0 + ww);
    let a = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let e = if i == j { 1.0 } else { 0.0 };
            e + c * (a[i][j] + (w[i] * w[j] - e * ww))
        })
    })
}

/// What the vertex-to-point stencil gives for a batch of [`BATCH`] points, component by
/// component: the PIC velocity `sum S u^L`, the FLIP increment `sum S (u^L - u)` and the
/// velocity gradient.
struct GatherBatch {
    pic: [[f64; BATCH]; 3],
    change: [[f64; BATCH]; 3],
    gradient: BatchMat,
}

/// A per-point stencil `f(x) -> (PIC velocity, FLIP increment, velocity gradient)` (`None`
/// outside the grid) as a batch stencil for [`gather_points`].
#[inline(always)]
fn point_by_point(
    f: impl Fn(Vec3) -> Option<(Vec3, Vec3, Mat3)> + Sync,
) -> impl Fn(&[Vec3], &mut GatherBatch) -> usize + Sync {
    move |xs, out| {
        for (q, x) in xs.iter().enumerate() {
            let Some((vpic, dv, l)) = f(*x) else {
                return q;
            };
            for a in 0..3 {
                out.pic[a][q] = vpic[a];
                out.change[a][q] = dv[a];
            }
            for i in 0..3 {
                for j in 0..3 {
                    out.gradient[i][j][q] = l[i][j];
                }
            }
        }
        xs.len()
    }
}

/// The vertex-to-point update of every point: `stencil(xs, out)` gives, for a batch of at
/// most [`BATCH`] positions, the PIC velocity `sum S u^L`, the FLIP increment
/// `sum S (u^L - u)` and the velocity gradient at each (into `out`), and returns how many
/// leading points of the batch are inside the grid (and computed); then the FLIP/PIC
/// velocity, the position and (with `with_stress`) the stress update, batch by batch. The
/// first fault in point order, if any.
fn gather_points<M, G>(
    pts: &mut SolidPoints,
    model: &M,
    settings: &SolidSettings,
    dt: f64,
    with_stress: bool,
    stencil: G,
) -> Option<(usize, PointFault)>
where
    M: StressUpdate,
    G: Fn(&[Vec3], &mut GatherBatch) -> usize + Sync,
{
    let alpha = settings.flip_fraction;
    let beta = 1.0 - alpha;
    let rotation = settings.rotation;
    let track_f = settings.track_deformation_gradient;
    (
        pts.position.par_chunks_mut(CHUNK),
        pts.velocity.par_chunks_mut(CHUNK),
        pts.stress.par_chunks_mut(CHUNK),
        pts.history.par_chunks_mut(CHUNK),
        pts.deformation_gradient.par_chunks_mut(CHUNK),
        pts.volume.par_chunks_mut(CHUNK),
        pts.internal_energy.par_chunks_mut(CHUNK),
    )
        .into_par_iter()
        .enumerate()
        .filter_map(|(c, (xs, us, ss, hs, fs, vs, es))| {
            // compiled for the widest vector instructions the processor has (the same
            // IEEE operations whatever it picks: the results do not depend on it)
            with_widest_vectors(
                #[inline(always)]
                || {
                    let mut out = GatherBatch {
                        pic: [[0.0; BATCH]; 3],
                        change: [[0.0; BATCH]; 3],
                        gradient: [[[0.0; BATCH]; 3]; 3],
                    };
                    let mut g0 = 0;
                    while g0 < xs.len() {
                        let g1 = (g0 + BATCH).min(xs.len());
                        let inside = stencil(&xs[g0..g1], &mut out);
                        // the new velocities and positions formed in registers (no store
                        // read back), their finiteness gathered over the batch
                        let mut finite = [true; BATCH];
                        for (q, ((u, x), ok)) in us[g0..g0 + inside]
                            .iter_mut()
                            .zip(&mut xs[g0..g0 + inside])
                            .zip(&mut finite)
                            .enumerate()
                        {
                            let un: Vec3 = std::array::from_fn(|a| {
                                alpha * (u[a] + out.change[a][q]) + beta * out.pic[a][q]
                            });
                            *x = std::array::from_fn(|a| x[a] + dt * out.pic[a][q]);
                            *ok = (un[0].abs() < f64::INFINITY)
                                & (un[1].abs() < f64::INFINITY)
                                & (un[2].abs() < f64::INFINITY);
                            *u = un;
                        }
                        if let Some(q) = finite[..inside].iter().position(|ok| !ok) {
                            return Some((c * CHUNK + g0 + q, PointFault::NonFinite));
                        }
                        if inside < g1 - g0 {
                            return Some((c * CHUNK + g0 + inside, PointFault::Outside));
                        }
                        if with_stress
                            && let Err((q, e)) = update_slices_stress(
                                model,
                                rotation,
                                track_f,
                                dt,
                                &out.gradient,
                                &mut ss[g0..g1],
                                &mut hs[g0..g1],
                                &mut fs[g0..g1],
                                &mut vs[g0..g1],
                                &mut es[g0..g1],
                            )
                        {
                            return Some((c * CHUNK + g0 + q, PointFault::Model(e)));
                        }
                        g0 = g1;
                    }
                    None
                },
            )
        })
        .min_by_key(|(p, _)| *p)
}

impl<M: StressUpdate> SolidBody<M> {
    /// A body on `grid`.
    ///
    /// # Errors
    /// [`MpmError::OutOfRange`] for a FLIP fraction outside `[0, 1]` or zero points per
    /// cell, [`MpmError::NonPositive`] for a bad density, [`MpmError::PointOutsideGrid`] for
    /// a point outside the grid, [`MpmError::VertexIndex`] if the constraints were built for
    /// another grid.
    pub fn new(
        grid: &Grid,
        points: SolidPoints,
        model: M,
        density: f64,
        settings: SolidSettings,
        constraints: VertexConstraints,
    ) -> Result<SolidBody<M>, MpmError> {
        if !(0.0..=1.0).contains(&settings.flip_fraction) {
            return Err(MpmError::OutOfRange {
                what: "flip_fraction",
                value: settings.flip_fraction,
                range: "[0, 1]",
            });
        }
        if !(settings.small_mass_fraction >= 0.0 && settings.small_mass_fraction < 1.0) {
            return Err(MpmError::OutOfRange {
                what: "small_mass_fraction",
                value: settings.small_mass_fraction,
                range: "[0, 1)",
            });
        }
        if settings.points_per_cell.contains(&0) {
            return Err(MpmError::OutOfRange {
                what: "points_per_cell",
                value: 0.0,
                range: ">= 1 on every axis",
            });
        }
        if !(density > 0.0 && density.is_finite()) {
            return Err(MpmError::NonPositive {
                what: "density",
                point: 0,
                value: density,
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
        Ok(SolidBody {
            points,
            model,
            density,
            settings,
            field: VertexField::new(n),
            constraints,
            grid: *grid,
            lat,
            partition: SlabPartition::new(&lat),
            buffers: Vec::new(),
            vector_buffers: Vec::new(),
            vector_out: vec![VectorSum::default(); n],
            velocity_gradient: Vec::new(),
            cell_dilatation: Vec::new(),
            gather_vertex: Vec::new(),
            gather_pairs: Vec::new(),
            start_positions: Vec::new(),
            force_pressure: Vec::new(),
            point_cell: Vec::new(),
            field_buffers: Vec::new(),
            stiffness_mass: 0.0,
            steps: 0,
        })
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    fn shape(&self) -> Shape {
        let n = self.settings.points_per_cell;
        Shape {
            kind: self.settings.shape,
            half: std::array::from_fn(|a| 0.5 / n[a] as f64),
            mirror: self.constraints.symmetry_faces(),
            stiffness_mass: self.stiffness_mass,
        }
    }

    /// The stability threshold of the USL small-mass rule for a step `dt` (see
    /// [`SolidSettings::small_mass_fraction`]): `M dt^2 V_cell / (4 h^2)`, `M` the p-wave
    /// modulus and `h` the smallest spacing of the active axes; 0 with the rule disabled.
    fn usl_stiffness_mass(&self, dt: f64) -> f64 {
        if self.settings.small_mass_fraction == 0.0 {
            return 0.0;
        }
        let active = self.grid.active_axes();
        let h = (0..3)
            .filter(|&a| active[a] || !active.contains(&true))
            .map(|a| self.lat.h[a])
            .fold(f64::INFINITY, f64::min);
        let cell = self.lat.h[0] * self.lat.h[1] * self.lat.h[2];
        0.25 * self.model.p_wave_modulus() * dt * dt * cell / (h * h)
    }

    /// Largest stable time step: `cfl * min h / (c + max |u|)` with `c` the p-wave speed
    /// at the current density of the stiffest point.
    pub fn stable_time_step(&self, cfl: f64) -> f64 {
        let m = self.model.p_wave_modulus();
        let mut rho_min = self.density;
        let mut umax = 0.0_f64;
        for p in 0..self.points.len() {
            rho_min = rho_min.min(self.points.mass[p] / self.points.volume[p]);
            umax = umax.max(dot(self.points.velocity[p], self.points.velocity[p]).sqrt());
        }
        let c = (m / rho_min).sqrt();
        let h = self.lat.h[0].min(self.lat.h[1]).min(self.lat.h[2]);
        cfl * h / (c + umax)
    }

    /// METHOD steps 1 and 3: bins the points, deposits mass, volume and momentum, sets the
    /// vertex velocity (with boundary conditions), and the internal force
    /// `-sum V_p (sigma_p + p_p I) . grad S_pv`, `pressure` an optional per-point pressure.
    /// With [`UpdateOrder::Usf`] the stress is updated here, over `dt`, before the force.
    /// External forces are cleared. The same as [`Self::project_momentum`] followed by
    /// [`Self::finish_projection`] with no gradient velocity given.
    ///
    /// # Errors
    /// [`MpmError::PointArrayLength`] if `pressure` has the wrong length.
    pub fn project_to_vertices(
        &mut self,
        dt: f64,
        pressure: Option<&[f64]>,
    ) -> Result<(), MpmError> {
        self.project_momentum(dt, pressure)?;
        self.finish_projection(dt, pressure, None)
    }

    /// A per-point pressure, when given, has one value per point.
    fn check_point_pressure(&self, pressure: Option<&[f64]>) -> Result<(), MpmError> {
        match pressure {
            Some(p) if p.len() != self.points.len() => Err(MpmError::PointArrayLength {
                what: "point pressure",
                expected: self.points.len(),
                found: p.len(),
            }),
            _ => Ok(()),
        }
    }

    /// The first part of [`Self::project_to_vertices`]: bins the points, deposits mass,
    /// volume and momentum (and, unless the order is [`UpdateOrder::Usf`], the internal
    /// force) and sets the vertex velocity `field.velocity`. For USF the stress update and
    /// the force follow in [`Self::finish_projection`], which a contact between bodies can
    /// hand the contact-corrected velocity to take the gradient from.
    ///
    /// # Errors
    /// [`MpmError::PointArrayLength`] if `pressure` has the wrong length,
    /// [`MpmError::BadTimeStep`] for a non-positive step.
    pub fn project_momentum(&mut self, dt: f64, pressure: Option<&[f64]>) -> Result<(), MpmError> {
        self.check_point_pressure(pressure)?;
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(MpmError::BadTimeStep(dt));
        }
        if self.settings.sort_interval > 0 && self.steps.is_multiple_of(self.settings.sort_interval)
        {
            self.points.sort_by_cell(&self.lat);
        }
        let halo = match self.settings.shape {
            ShapeFunction::Linear => 0,
            ShapeFunction::Gimp => 1,
        };
        if self.partition.halo() != halo {
            self.partition = SlabPartition::with_halo(&self.lat, halo);
        }
        self.partition.bin(&self.lat, &self.points.position);
        let with_force = self.settings.order != UpdateOrder::Usf;
        let averaged = self.settings.dilatation == Dilatation::CellAverage;
        let mut shifted = std::mem::take(&mut self.force_pressure);
        if with_force && averaged {
            self.cell_mean_pressure(pressure, &mut shifted);
            self.deposit(with_force, Some(&shifted));
        } else {
            self.deposit(with_force, pressure);
        }
        self.force_pressure = shifted;
        if self.linear_pairs() {
            // (the merge of the S1 deposit has set the velocity)
            self.constraints.apply_velocity(&mut self.field.velocity);
        } else {
            self.set_velocity_from_momentum();
        }
        Ok(())
    }

    /// After [`Self::project_momentum`]: the end-of-step vertex velocity that the current
    /// (not yet updated) stress would give, `u + dt (f_int / m + g)` with the boundary
    /// conditions, into `out` (one per vertex; zero where the body has no mass). For a
    /// contact decided before the USF stress update. The internal force it deposits is
    /// replaced by [`Self::finish_projection`].
    pub fn predicted_velocity(&mut self, dt: f64, gravity: Vec3, out: &mut Vec<Vec3>) {
        if self.settings.order == UpdateOrder::Usf {
            self.deposit_force(None);
        }
        let f = &self.field;
        out.clear();
        out.extend(f.sums.iter().zip(&f.velocity).map(|(s, v)| {
            if s.mass > 0.0 {
                std::array::from_fn(|a| v[a] + dt * (s.internal_force[a] / s.mass + gravity[a]))
            } else {
                [0.0; 3]
            }
        }));
        self.constraints.apply_velocity(out);
    }

    /// The second part of [`Self::project_to_vertices`]: with [`UpdateOrder::Usf`] the
    /// stress update over `dt` from the gradient of `gradient_velocity` (one per vertex;
    /// `None`: the projected `field.velocity`), then the internal force; then the external
    /// forces are cleared. `pressure` as given to [`Self::project_momentum`].
    ///
    /// # Errors
    /// [`MpmError::VertexArrayLength`] if `gradient_velocity` is not one per vertex,
    /// [`MpmError::PointArrayLength`] for a `pressure` of the wrong length, the stress
    /// update's errors.
    pub fn finish_projection(
        &mut self,
        dt: f64,
        pressure: Option<&[f64]>,
        gradient_velocity: Option<&[Vec3]>,
    ) -> Result<(), MpmError> {
        if let Some(g) = gradient_velocity
            && g.len() != self.field.len()
        {
            return Err(MpmError::VertexArrayLength {
                what: "gradient velocity",
                expected: self.field.len(),
                found: g.len(),
            });
        }
        self.check_point_pressure(pressure)?;
        if self.settings.order == UpdateOrder::Usf {
            self.update_stress_from_vertex_velocity(dt, false, gradient_velocity)?;
            let mut shifted = std::mem::take(&mut self.force_pressure);
            if self.settings.dilatation == Dilatation::CellAverage {
                self.cell_mean_pressure(pressure, &mut shifted);
                self.deposit_force(Some(&shifted));
            } else {
                self.deposit_force(pressure);
            }
            self.force_pressure = shifted;
        }
        for f in self.field.external_force.iter_mut() {
            *f = [0.0; 3];
        }
        Ok(())
    }

    /// [`Dilatation::CellAverage`]: the per-point pressure `out` that, added to a point's
    /// stress (and to the optional `pressure`), replaces its mean stress in the internal
    /// force by the volume-weighted mean of its cell's points (summed in point order). The
    /// force is then the work-conjugate of the cell-averaged rate of deformation (the
    /// B-bar pairing of Hughes 1980): `sum V sigma_f : L = sum V sigma : d_bar`, so the
    /// averaging neither creates nor destroys energy. With the point's own mean stress the
    /// two differ by `sum V (p_p - p_cell)(tr L_p - tr_cell)`, which does not vanish when
    /// points of one cell carry different pressures (points that came from other cells) and
    /// can feed energy into the points' relative motion.
    fn cell_mean_pressure(&mut self, pressure: Option<&[f64]>, out: &mut Vec<f64>) {
        let lat = self.lat;
        let pts = &self.points;
        let np = pts.len();
        let mean = |p: usize| {
            let s = &pts.stress[p];
            (s[0] + s[1] + s[2]) / 3.0 + pressure.map_or(0.0, |pr| pr[p])
        };
        let ncell = lat.cells[0] * lat.cells[1] * lat.cells[2];
        self.cell_dilatation.clear();
        self.cell_dilatation.resize(ncell, [0.0; 2]);
        out.clear();
        out.resize(np, 0.0);
        let mut cell_of = std::mem::take(&mut self.point_cell);
        cell_of.clear();
        for p in 0..np {
            let c = lat.cell_of(pts.position[p]);
            if let Some(c) = c {
                let acc = &mut self.cell_dilatation[c];
                acc[0] += pts.volume[p] * mean(p);
                acc[1] += pts.volume[p];
            }
            cell_of.push(c);
        }
        for p in 0..np {
            let own = pressure.map_or(0.0, |pr| pr[p]);
            out[p] = match cell_of[p] {
                Some(c) => {
                    let [sm, vol] = self.cell_dilatation[c];
                    own + (sm / vol - mean(p))
                }
                None => own,
            };
        }
        self.point_cell = cell_of;
    }

    /// Whether the deposit takes the S1 path of [`Self::deposit_linear`].
    fn linear_pairs(&self) -> bool {
        self.settings.shape == ShapeFunction::Linear
            && self.settings.mass_rule != VertexMassRule::NearestVertex
    }

    fn deposit(&mut self, with_force: bool, pressure: Option<&[f64]>) {
        let nearest = self.settings.mass_rule == VertexMassRule::NearestVertex;
        if self.linear_pairs() {
            self.deposit_linear(with_force, pressure);
            return;
        }
        let lat = self.lat;
        let shape = self.shape();
        let pts = &self.points;
        self.partition
            .deposit(&mut self.buffers, &mut self.field.sums, |p, map, buf| {
                let x = pts.position[p];
                let m = pts.mass[p];
                let vol = pts.volume[p];
                let u = pts.velocity[p];
                let mut s = pts.stress[p];
                if let Some(pr) = pressure {
                    s[0] += pr[p];
                    s[1] += pr[p];
                    s[2] += pr[p];
                }
                // -V sigma, once per point
                let vs: Sym3 = std::array::from_fn(|c| -vol * s[c]);
                let mu = [m * u[0], m * u[1], m * u[2]];
                shape.visit(&lat, map, x, |v, w, g, flip| {
                    let b = &mut buf[v];
                    b.mass += m * w;
                    b.volume += vol * w;
                    let mu = reflect(mu, flip);
                    b.momentum[0] += w * mu[0];
                    b.momentum[1] += w * mu[1];
                    b.momentum[2] += w * mu[2];
                    if with_force {
                        let sg = reflect(sym_mul_vec(&vs, g), flip);
                        b.internal_force[0] += sg[0];
                        b.internal_force[1] += sg[1];
                        b.internal_force[2] += sg[2];
                    }
                });
                if nearest {
                    // S0 on the active axes; on an inactive (one-cell) axis the nearest vertex
                    // plane is ambiguous for the mid-plane points, so the mass is split
                    // linearly there (a 1D or 2D problem then matches its 3D extrusion)
                    let r = lat.reduced(x);
                    let mut first = [0usize; 3];
                    let mut f = [[0.0; 2]; 3];
                    for a in 0..3 {
                        let c = (r[a].max(0.0) as u32 as usize).min(lat.cells[a] - 1);
                        let t = r[a] - c as f64;
                        first[a] = c;
                        f[a] = if lat.cells[a] == 1 {
                            [1.0 - t, t]
                        } else if t < 0.5 {
                            [1.0, 0.0]
                        } else {
                            [0.0, 1.0]
                        };
                    }
                    for k in 0..2 {
                        for j in 0..2 {
                            for i in 0..2 {
                                let w = f[0][i] * f[1][j] * f[2][k];
                                if w != 0.0 {
                                    buf[map.index(first[0] + i, first[1] + j, first[2] + k)]
                                        .nearest_mass += m * w;
                                }
                            }
                        }
                    }
                }
            });
    }

    /// [`Self::deposit`] for S1 with the consistent mass: the eight sums of a vertex row's
    /// two vertices at once, in one [`PairRecord`] (the same terms as the general kernel).
    ///
    /// Measured and left: summing a run of points of one cell first (mass, volume and
    /// momentum per vertex, the force per gradient axis as four sums per stress row, in
    /// explicitly packed 4-lane registers: 40 % fewer operations) and adding the sums to
    /// the records once per cell took 44 ns per point on the benchmark's case against 45.5
    /// for this kernel; the arithmetic is not what bounds it. Compiled for AVX2 (run-time
    /// dispatch) with each record read as four 4-lane quadruples (`[m m V V]`, `[px px py
    /// py]`, `[pz pz fx fx]`, `[fy fy fz fz]`, the weights formed in registers; the same sums
    /// bit for bit), the projection took 68 ns per point against 58 for this kernel in SSE2,
    /// and 85 with a cell's run of points summed first (61 in SSE2): this processor splits a
    /// 256-bit access in two, and a record written by one point is read back by the next.
    fn deposit_linear(&mut self, with_force: bool, pressure: Option<&[f64]>) {
        let lat = self.lat;
        let pts = &self.points;
        self.partition.deposit_pairs(
            &mut self.field_buffers,
            &mut self.field.sums,
            &mut self.field.velocity,
            #[inline(always)]
            |p, map, buf| {
                let Some((c, t)) = linear_frame(&lat, pts.position[p]) else {
                    return;
                };
                let m = pts.mass[p];
                let vol = pts.volume[p];
                let u = pts.velocity[p];
                let mut s = pts.stress[p];
                if let Some(pr) = pressure {
                    s[0] += pr[p];
                    s[1] += pr[p];
                    s[2] += pr[p];
                }
                // -V sigma, once per point, by rows of the symmetric matrix
                let vs: Sym3 = std::array::from_fn(|c| -vol * s[c]);
                let vs_rows = [
                    [vs[0], vs[5], vs[4]],
                    [vs[5], vs[1], vs[3]],
                    [vs[4], vs[3], vs[2]],
                ];
                let values = [m, vol, m * u[0], m * u[1], m * u[2]];
                let rows = linear_rows(&lat, t);
                let base = map.index(c[0], c[1], c[2]);
                let (sy, sz) = (map.stride[1], map.stride[2]);
                for r in 0..4 {
                    let rec = &mut buf[base + (r & 1) * sy + (r >> 1) * sz];
                    let w = rows.w[r];
                    for (f, value) in values.iter().enumerate() {
                        rec[f][0] += value * w[0];
                        rec[f][1] += value * w[1];
                    }
                    if with_force {
                        let g = rows.g[r];
                        for (i, row) in vs_rows.iter().enumerate() {
                            for a in 0..2 {
                                rec[5 + i][a] +=
                                    row[0] * g[0][a] + row[1] * g[1][a] + row[2] * g[2][a];
                            }
                        }
                    }
                }
            },
            // the sums, and the velocity `momentum / mass` (as set_velocity_from_momentum)
            |f, s, v| {
                *s = VertexSums {
                    mass: f[0],
                    nearest_mass: 0.0,
                    volume: f[1],
                    momentum: [f[2], f[3], f[4]],
                    internal_force: [f[5], f[6], f[7]],
                };
                *v = vertex_velocity(s);
            },
        );
    }

    fn deposit_force(&mut self, pressure: Option<&[f64]>) {
        let lat = self.lat;
        let shape = self.shape();
        let pts = &self.points;
        self.partition.deposit(
            &mut self.vector_buffers,
            &mut self.vector_out,
            |p, map, buf| {
                let mut s = pts.stress[p];
                if let Some(pr) = pressure {
                    s[0] += pr[p];
                    s[1] += pr[p];
                    s[2] += pr[p];
                }
                let vol = pts.volume[p];
                shape.visit(&lat, map, pts.position[p], |v, _, g, flip| {
                    let sg = reflect(sym_mul_vec(&s, g), flip);
                    for a in 0..3 {
                        buf[v].0[a] -= vol * sg[a];
                    }
                });
            },
        );
        for (s, f) in self.field.sums.iter_mut().zip(&self.vector_out) {
            s.internal_force = f.0;
        }
    }

    fn set_velocity_from_momentum(&mut self) {
        let f = &mut self.field;
        f.velocity
            .par_iter_mut()
            .zip(f.sums.par_iter())
            .for_each(|(v, s)| *v = vertex_velocity(s));
        self.constraints.apply_velocity(&mut f.velocity);
    }

    /// Standalone vertex update: `u^L = u + dt ((f_int + f_ext) / m + g)` where the vertex
    /// has mass, then the boundary conditions.
    pub fn advance_vertices(&mut self, dt: f64, gravity: Vec3) {
        let rule = self.settings.mass_rule;
        let f = &mut self.field;
        f.velocity_new
            .par_iter_mut()
            .zip(f.sums.par_iter())
            .zip(f.velocity.par_iter().zip(f.external_force.par_iter()))
            .for_each(|((vn, s), (v, fe))| {
                let m = s.force_mass(rule);
                if s.mass > 0.0 {
                    for a in 0..3 {
                        vn[a] = v[a] + dt * ((s.internal_force[a] + fe[a]) / m + gravity[a]);
                    }
                } else {
                    *vn = [0.0; 3];
                }
            });
        self.constraints.apply_velocity(&mut f.velocity_new);
    }

    /// Coupled vertex update (METHOD step 5): `u^L_v = u_v + dv[v]`, then the boundary
    /// conditions.
    ///
    /// # Errors
    /// [`MpmError::VertexArrayLength`] if `dv` is not one per vertex.
    pub fn set_velocity_change(&mut self, dv: &[Vec3]) -> Result<(), MpmError> {
        let f = &mut self.field;
        if dv.len() != f.len() {
            return Err(MpmError::VertexArrayLength {
                what: "vertex velocity change",
                expected: f.len(),
                found: dv.len(),
            });
        }
        for ((vn, v), d) in f.velocity_new.iter_mut().zip(&f.velocity).zip(dv) {
            *vn = [v[0] + d[0], v[1] + d[1], v[2] + d[2]];
        }
        self.constraints.apply_velocity(&mut f.velocity_new);
        Ok(())
    }

    /// METHOD steps 5 and 6: vertex velocities back to the points (FLIP increment blended
    /// with PIC), positions moved with the end-of-step vertex velocity, then (USL, MUSL)
    /// the stress update. The same as [`Self::interpolate_velocities`] followed by
    /// [`Self::finish_interpolation`].
    ///
    /// # Errors
    /// [`MpmError::PointOutsideGrid`] if a point left the grid, [`MpmError::NonFinite`] if a
    /// velocity became non-finite.
    pub fn interpolate_to_points(&mut self, dt: f64) -> Result<(), MpmError> {
        self.interpolate_velocities(dt)?;
        self.finish_interpolation(dt)
    }

    /// The first part of [`Self::interpolate_to_points`]: the point velocities and
    /// positions (and, for USL with the per-point dilatation, the stress, in the same
    /// gather); for [`UpdateOrder::Musl`] the updated point momenta are then projected
    /// again into `field.velocity_new`, which a contact between bodies may correct before
    /// [`Self::finish_interpolation`] takes the stress update from it.
    ///
    /// # Errors
    /// As [`Self::interpolate_to_points`].
    pub fn interpolate_velocities(&mut self, dt: f64) -> Result<(), MpmError> {
        let averaged = self.settings.dilatation == Dilatation::CellAverage;
        let fused = self.settings.order == UpdateOrder::Usl && !averaged;
        if self.later_stress() {
            // the stress update after the gather evaluates the shape functions where the
            // projection did: at the start-of-step positions
            self.start_positions.clone_from(&self.points.position);
        }
        // the stability part of the small-mass rule (it acts on the USL gradient only)
        self.stiffness_mass = if self.settings.order == UpdateOrder::Usl {
            self.usl_stiffness_mass(dt)
        } else {
            0.0
        };
        self.gather(dt, fused)?;
        if self.settings.order == UpdateOrder::Musl {
            self.reproject_velocity();
        }
        Ok(())
    }

    /// The second part of [`Self::interpolate_to_points`]: the stress update from
    /// `field.velocity_new` where it comes after the gather (MUSL; USL with the
    /// cell-averaged dilatation), and the step count.
    ///
    /// # Errors
    /// The stress update's errors.
    pub fn finish_interpolation(&mut self, dt: f64) -> Result<(), MpmError> {
        if self.later_stress() {
            self.update_stress_from_vertex_velocity(dt, true, None)?;
        }
        self.steps += 1;
        Ok(())
    }

    fn later_stress(&self) -> bool {
        let averaged = self.settings.dilatation == Dilatation::CellAverage;
        self.settings.order == UpdateOrder::Musl
            || (self.settings.order == UpdateOrder::Usl && averaged)
    }

    /// One standalone step: project, advance with gravity, interpolate.
    ///
    /// # Errors
    /// As the phases.
    pub fn step(&mut self, dt: f64, gravity: Vec3) -> Result<(), MpmError> {
        self.project_to_vertices(dt, None)?;
        self.advance_vertices(dt, gravity);
        self.interpolate_to_points(dt)
    }

    fn gather(&mut self, dt: f64, with_stress: bool) -> Result<(), MpmError> {
        let lat = self.lat;
        let shape = self.shape();
        let gmap = VertexMap::global(&lat);
        let n = self.points.len().max(1) as f64;
        let min_mass = self.settings.small_mass_fraction * summed_mass(&self.points.mass) / n;
        let field = &self.field;
        // what a point reads at a vertex: the end-of-step velocity, its change over the step,
        // and the velocity that enters the velocity gradient (the start-of-step one at
        // small-mass vertices; an empty vertex has zero velocity in both fields)
        let record = |v: usize| {
            let (s, vo, vn) = (&field.sums[v], field.velocity[v], field.velocity_new[v]);
            let small = with_stress && s.mass > 0.0 && shape.small_mass(&lat, v, s.mass, min_mass);
            GatherVertex {
                velocity: vn,
                change: [vn[0] - vo[0], vn[1] - vo[1], vn[2] - vo[2]],
                gradient_velocity: if small { vo } else { vn },
            }
        };
        let bad = if shape.kind == ShapeFunction::Linear {
            // the nine values of each vertex, flat in the buffer (two vertices per element)
            let nv = field.len();
            let nx = lat.nv[0];
            self.gather_pairs.resize(nv.div_ceil(2), [[0.0; 2]; 9]);
            let (verts, _) = self
                .gather_pairs
                .as_flattened_mut()
                .as_flattened_mut()
                .as_chunks_mut::<9>();
            verts[..nv]
                .par_chunks_mut(nx)
                .enumerate()
                .for_each(|(row, out)| {
                    for (i, o) in out.iter_mut().enumerate() {
                        let g = record(row * nx + i);
                        o[..3].copy_from_slice(&g.velocity);
                        o[3..6].copy_from_slice(&g.change);
                        o[6..].copy_from_slice(&g.gradient_velocity);
                    }
                });
            let (verts, _) = self
                .gather_pairs
                .as_flattened()
                .as_flattened()
                .as_chunks::<9>();
            let sy = lat.nv[0];
            let sz = lat.nv[0] * lat.nv[1];
            gather_points(
                &mut self.points,
                &self.model,
                &self.settings,
                dt,
                with_stress,
                #[inline(always)]
                |xs: &[Vec3], out: &mut GatherBatch| {
                    // the cell (its lowest vertex) and the offset in it of each point
                    let mut base = [0usize; BATCH];
                    let mut t = [[0.0; BATCH]; 3];
                    let mut inside = xs.len();
                    for (q, x) in xs.iter().enumerate() {
                        let Some((b, tq)) = linear_frame_mapped(&lat, &gmap, *x) else {
                            inside = q;
                            break;
                        };
                        base[q] = b;
                        for a in 0..3 {
                            t[a][q] = tq[a];
                        }
                    }
                    // groups of consecutive points of one cell, one point per lane (the
                    // cell's records read once per group; a short group repeats its last
                    // point in the spare lanes)
                    let mut q0 = 0;
                    while q0 < inside {
                        let b = base[q0];
                        let mut q1 = q0 + 1;
                        while q1 < inside && q1 < q0 + GROUP && base[q1] == b {
                            q1 += 1;
                        }
                        let tg: [Lanes; 3] = std::array::from_fn(|a| {
                            std::array::from_fn(|l| t[a][(q0 + l).min(q1 - 1)])
                        });
                        let rows = linear_row_lanes(&lat, &tg);
                        let recs = [
                            &verts[b],
                            &verts[b + 1],
                            &verts[b + sy],
                            &verts[b + sy + 1],
                            &verts[b + sz],
                            &verts[b + sz + 1],
                            &verts[b + sy + sz],
                            &verts[b + sy + sz + 1],
                        ];
                        let mut weighted = [[0.0; GROUP]; 6];
                        let mut gradient = [[[0.0; GROUP]; 3]; 3];
                        interpolate_linear_lanes::<9, 6, 3>(
                            &rows,
                            recs,
                            with_stress,
                            &mut weighted,
                            &mut gradient,
                        );
                        if q1 - q0 == GROUP {
                            // a full group: its lanes stored whole
                            let lanes = q0..q0 + GROUP;
                            for a in 0..3 {
                                out.pic[a][lanes.clone()].copy_from_slice(&weighted[a]);
                                out.change[a][lanes.clone()].copy_from_slice(&weighted[3 + a]);
                                for d in 0..3 {
                                    out.gradient[a][d][lanes.clone()]
                                        .copy_from_slice(&gradient[a][d]);
                                }
                            }
                        } else {
                            for l in 0..q1 - q0 {
                                let q = q0 + l;
                                for a in 0..3 {
                                    out.pic[a][q] = weighted[a][l];
                                    out.change[a][q] = weighted[3 + a][l];
                                    for d in 0..3 {
                                        out.gradient[a][d][q] = gradient[a][d][l];
                                    }
                                }
                            }
                        }
                        q0 = q1;
                    }
                    inside
                },
            )
        } else {
            self.gather_vertex
                .resize(self.field.len(), GatherVertex::default());
            self.gather_vertex
                .par_iter_mut()
                .enumerate()
                .for_each(|(v, g)| *g = record(v));
            let gv = &self.gather_vertex;
            gather_points(
                &mut self.points,
                &self.model,
                &self.settings,
                dt,
                with_stress,
                point_by_point(
                    #[inline(always)]
                    |x| {
                        let mut vpic = [0.0; 3];
                        let mut dv = [0.0; 3];
                        let mut l = [[0.0; 3]; 3];
                        let inside = shape.visit(&lat, &gmap, x, |v, w, g, flip| {
                            let r = &gv[v];
                            let vn = reflect(r.velocity, flip);
                            let change = reflect(r.change, flip);
                            for a in 0..3 {
                                vpic[a] += w * vn[a];
                                dv[a] += w * change[a];
                            }
                            if with_stress {
                                let vg = reflect(r.gradient_velocity, flip);
                                for a in 0..3 {
                                    l[a][0] += vg[a] * g[0];
                                    l[a][1] += vg[a] * g[1];
                                    l[a][2] += vg[a] * g[2];
                                }
                            }
                        });
                        inside.then_some((vpic, dv, l))
                    },
                ),
            )
        };
        match bad {
            None => Ok(()),
            Some((p, fault)) => Err(fault_error(&self.points, p, fault)),
        }
    }

    /// MUSL (Sulsky, Chen & Schreyer 1994): `u^L_v = sum m_p u_p S_pv / m_v` from the
    /// updated point velocities, with the step's shape functions (at the start-of-step
    /// positions, binned by the projection) and the step's vertex mass `m_v`; then the
    /// boundary conditions.
    fn reproject_velocity(&mut self) {
        let lat = self.lat;
        let shape = self.shape();
        let pts = &self.points;
        let xs = &self.start_positions;
        self.partition.deposit(
            &mut self.vector_buffers,
            &mut self.vector_out,
            |p, map, buf| {
                let m = pts.mass[p];
                let u = pts.velocity[p];
                shape.visit(&lat, map, xs[p], |v, w, _, flip| {
                    let u = reflect(u, flip);
                    for a in 0..3 {
                        buf[v].0[a] += m * w * u[a];
                    }
                });
            },
        );
        for ((vn, p), s) in self
            .field
            .velocity_new
            .iter_mut()
            .zip(&self.vector_out)
            .zip(&self.field.sums)
        {
            let m = s.mass;
            *vn = if m > 0.0 {
                [p.0[0] / m, p.0[1] / m, p.0[2] / m]
            } else {
                [0.0; 3]
            };
        }
        self.constraints
            .apply_velocity(&mut self.field.velocity_new);
    }

    /// Stress update from the gradient of a vertex velocity (`velocity` for USF,
    /// `velocity_new` for USL with averaging and MUSL, or the `given` one).
    fn update_stress_from_vertex_velocity(
        &mut self,
        dt: f64,
        use_new: bool,
        given: Option<&[Vec3]>,
    ) -> Result<(), MpmError> {
        if self.settings.dilatation == Dilatation::CellAverage {
            return self.update_stress_cell_averaged(dt, use_new, given);
        }
        let lat = self.lat;
        let shape = self.shape();
        let gmap = VertexMap::global(&lat);
        let rotation = self.settings.rotation;
        let track_f = self.settings.track_deformation_gradient;
        let vel = given.unwrap_or(if use_new {
            &self.field.velocity_new
        } else {
            &self.field.velocity
        });
        let model = &self.model;
        let pts = &mut self.points;
        // (after the gather: the start-of-step positions)
        let positions = if use_new {
            &self.start_positions
        } else {
            &pts.position
        };
        let bad = (
            positions.par_chunks(CHUNK),
            pts.stress.par_chunks_mut(CHUNK),
            pts.history.par_chunks_mut(CHUNK),
            pts.deformation_gradient.par_chunks_mut(CHUNK),
            pts.volume.par_chunks_mut(CHUNK),
            pts.internal_energy.par_chunks_mut(CHUNK),
        )
            .into_par_iter()
            .enumerate()
            .filter_map(|(c, (xs, ss, hs, fs, vs, es))| {
                let ls: Vec<Mat3> = xs
                    .iter()
                    .map(|x| velocity_gradient_at(&lat, &gmap, shape, vel, None, *x))
                    .collect();
                update_chunk_stress(model, rotation, track_f, dt, &ls, ss, hs, fs, vs, es)
                    .err()
                    .map(|(q, e)| (c * CHUNK + q, PointFault::Model(e)))
            })
            .min_by_key(|(p, _)| *p);
        match bad {
            None => Ok(()),
            Some((p, fault)) => Err(fault_error(&self.points, p, fault)),
        }
    }

    /// [`Dilatation::CellAverage`]: the velocity gradients first, then the cell means of
    /// `tr L` (a sequential sum in point order), then the stress update.
    fn update_stress_cell_averaged(
        &mut self,
        dt: f64,
        use_new: bool,
        given: Option<&[Vec3]>,
    ) -> Result<(), MpmError> {
        let lat = self.lat;
        let shape = self.shape();
        let gmap = VertexMap::global(&lat);
        let rotation = self.settings.rotation;
        let track_f = self.settings.track_deformation_gradient;
        let vel = given.unwrap_or(if use_new {
            &self.field.velocity_new
        } else {
            &self.field.velocity
        });
        let np = self.points.len();
        let min_mass =
            self.settings.small_mass_fraction * summed_mass(&self.points.mass) / np.max(1) as f64;
        let small_mass = (use_new && self.settings.order == UpdateOrder::Usl).then_some((
            &self.field.sums[..],
            min_mass,
            &self.field.velocity[..],
        ));
        self.velocity_gradient.resize(np, [[0.0; 3]; 3]);
        let positions = if use_new {
            &self.start_positions
        } else {
            &self.points.position
        };
        self.velocity_gradient
            .par_chunks_mut(CHUNK)
            .zip(positions.par_chunks(CHUNK))
            .for_each(|(ls, xs)| {
                for (l, x) in ls.iter_mut().zip(xs) {
                    *l = velocity_gradient_at(&lat, &gmap, shape, vel, small_mass, *x);
                }
            });
        let ncell = lat.cells[0] * lat.cells[1] * lat.cells[2];
        self.cell_dilatation.clear();
        self.cell_dilatation.resize(ncell, [0.0; 2]);
        let mut cell_of = Vec::with_capacity(np);
        for p in 0..np {
            let Some(c) = lat.cell_of(positions[p]) else {
                return Err(fault_error(&self.points, p, PointFault::Outside));
            };
            let l = &self.velocity_gradient[p];
            let v = self.points.volume[p];
            let acc = &mut self.cell_dilatation[c];
            acc[0] += v * (l[0][0] + l[1][1] + l[2][2]);
            acc[1] += v;
            cell_of.push(c);
        }
        for (l, c) in self.velocity_gradient.iter_mut().zip(&cell_of) {
            let [sv, vol] = self.cell_dilatation[*c];
            let shift = (sv / vol - (l[0][0] + l[1][1] + l[2][2])) / 3.0;
            for a in 0..3 {
                l[a][a] += shift;
            }
        }
        let model = &self.model;
        let grads = &self.velocity_gradient;
        let pts = &mut self.points;
        let bad = (
            grads.par_chunks(CHUNK),
            pts.stress.par_chunks_mut(CHUNK),
            pts.history.par_chunks_mut(CHUNK),
            pts.deformation_gradient.par_chunks_mut(CHUNK),
            pts.volume.par_chunks_mut(CHUNK),
            pts.internal_energy.par_chunks_mut(CHUNK),
        )
            .into_par_iter()
            .enumerate()
            .filter_map(|(c, (ls, ss, hs, fs, vs, es))| {
                update_chunk_stress(model, rotation, track_f, dt, ls, ss, hs, fs, vs, es)
                    .err()
                    .map(|(q, e)| (c * CHUNK + q, PointFault::Model(e)))
            })
            .min_by_key(|(p, _)| *p);
        match bad {
            None => Ok(()),
            Some((p, fault)) => Err(fault_error(&self.points, p, fault)),
        }
    }

    /// Number of steps taken.
    pub fn steps_taken(&self) -> usize {
        self.steps
    }

    /// Restart: sets the step count (it fixes when the points are next sorted, so a restored
    /// body continues with the same point order as the uninterrupted run).
    pub fn set_steps_taken(&mut self, steps: usize) {
        self.steps = steps;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tensor3::{IDENTITY, add_scaled, det, mul, transpose};

    #[test]
    fn hughes_winget_is_the_cayley_transform_of_the_half_step_spin() {
        let l = [[0.3, -2.0, 0.7], [1.7, -0.2, 0.05], [-0.4, 0.9, 0.6]];
        let dt = 0.37;
        let r = hughes_winget(&l, dt);
        // (I - A) R = I + A for A = dt skew(L) / 2
        let w = crate::tensor3::skew(&l);
        let minus = add_scaled(&IDENTITY, -0.5 * dt, &w);
        let plus = add_scaled(&IDENTITY, 0.5 * dt, &w);
        let lhs = mul(&minus, &r);
        let rrt = mul(&r, &transpose(&r));
        for i in 0..3 {
            for j in 0..3 {
                assert!((lhs[i][j] - plus[i][j]).abs() < 1e-15, "{lhs:?}");
                assert!((rrt[i][j] - IDENTITY[i][j]).abs() < 1e-15, "{rrt:?}");
            }
        }
        assert!((det(&r) - 1.0).abs() < 1e-15);
    }

    /// A spinning, stretching steel block, 30 steps, with and without `F` tracked: the
    /// positions, velocities, stresses, volumes and energies agree bit for bit; tracked, `F`
    /// is the product of the increments (its determinant the volume ratio), untracked it
    /// stays the identity. For the fused USL gather, USF and the cell-averaged dilatation.
    #[test]
    fn leaving_the_deformation_gradient_alone_changes_nothing_else() {
        use crate::material_response::IsotropicSolid;
        let grid = Grid::new([0.0; 3], [1.0; 3], [10, 10, 10]).unwrap();
        let lat = Lattice::new(&grid);
        let run = |order: UpdateOrder, dilatation: Dilatation, track: bool| {
            let pts = SolidPoints::fill_box(
                &lat,
                [0.3; 3],
                [0.7; 3],
                [2, 2, 2],
                7800.0,
                |_| true,
                |x| [3.0 * (x[1] - 0.5), -3.0 * (x[0] - 0.5), 2.0 * (x[2] - 0.5)],
            )
            .unwrap();
            let settings = SolidSettings {
                order,
                dilatation,
                track_deformation_gradient: track,
                ..SolidSettings::default()
            };
            let mut body = SolidBody::new(
                &grid,
                pts,
                IsotropicSolid::j2_linear(200e9, 0.3, 1e8, 1e9),
                7800.0,
                settings,
                VertexConstraints::none(grid.num_vertices()),
            )
            .unwrap();
            let dt = body.stable_time_step(0.3);
            for _ in 0..30 {
                body.step(dt, [0.0; 3]).unwrap();
            }
            body.points
        };
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for (order, dilatation) in [
            (UpdateOrder::Usl, Dilatation::PerPoint),
            (UpdateOrder::Usf, Dilatation::PerPoint),
            (UpdateOrder::Usl, Dilatation::CellAverage),
        ] {
            let tracked = run(order, dilatation, true);
            let alone = run(order, dilatation, false);
            assert_eq!(
                bits(tracked.position.as_flattened()),
                bits(alone.position.as_flattened())
            );
            assert_eq!(
                bits(tracked.velocity.as_flattened()),
                bits(alone.velocity.as_flattened())
            );
            assert_eq!(
                bits(tracked.stress.as_flattened()),
                bits(alone.stress.as_flattened())
            );
            assert_eq!(bits(&tracked.volume), bits(&alone.volume));
            assert_eq!(bits(&tracked.internal_energy), bits(&alone.internal_energy));
            assert!(alone.deformation_gradient.iter().all(|f| *f == IDENTITY));
            let v0 = 0.05f64.powi(3);
            for (f, v) in tracked.deformation_gradient.iter().zip(&tracked.volume) {
                assert!(*f != IDENTITY);
                assert!((det(f) - v / v0).abs() < 1e-12, "{order:?} {}", det(f));
            }
        }
    }
}
