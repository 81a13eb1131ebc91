//! Point-to-vertex shape functions as tensor products of per-axis factors, fused for the
//! per-point kernels: trilinear S1 (2 vertices per axis), nearest-grid-point S0, and
//! uniform GIMP (Bardenhagen & Kober 2004, "The generalized interpolation material point
//! method", CMES 5:477; 3 vertices per axis) against cell-crossing noise, with mirror
//! images of the support at symmetry planes ([`for_each_gimp_mirrored`]).
//!
//! The grid crate's stencils are the reference definitions; these kernels compute the same
//! numbers from six (or nine) 1D factors so that a point's 8 (or 27) weights and gradients
//! cost a few multiplications.

use grid::Grid;

use crate::tensor3::Vec3;

/// Which shape function carries point data to the vertices and back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShapeFunction {
    /// Trilinear S1 (Sulsky & Schreyer): 8 vertices, gradients jump at cell faces.
    #[default]
    Linear,
    /// Uniform GIMP with the point's half-width `h / (2 n)` per axis (n points per cell per
    /// axis, fixed at seeding): 27 vertices, continuous gradients.
    Gimp,
}

/// How the vertex mass that divides the force is gathered (METHOD step 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VertexMassRule {
    /// The same shape function as the momentum: consistent, conserves momentum exactly.
    #[default]
    SameAsMomentum,
    /// Nearest grid point S0, as the seed does (vertices without S0 mass take the S1 mass).
    NearestVertex,
}

/// The per-axis factors of one point: `count` vertices from `first`, weights and derivative
/// of the 1D function along that axis.
#[derive(Debug, Clone, Copy)]
pub struct AxisFactors<const N: usize> {
    /// First vertex index along the axis (may be -1 for GIMP near the lower edge).
    pub first: isize,
    /// 1D weights.
    pub w: [f64; N],
    /// 1D derivatives (already divided by the spacing).
    pub dw: [f64; N],
}

/// Trilinear factors along one axis; `None` if the coordinate is outside `[0, cells]`.
#[inline]
pub fn linear_axis(xi: f64, cells: usize, inv_h: f64) -> Option<AxisFactors<2>> {
    // (32-bit conversions: a grid has far fewer than 2^32 cells per axis, and they are
    // single instructions on x86-64 where the 64-bit unsigned ones are not)
    let n = cells as u32;
    if !(xi >= 0.0 && xi <= f64::from(n)) {
        return None;
    }
    // xi >= 0 here: truncation is the floor (and avoids a libm call)
    let c = (xi as u32).min(n - 1);
    let t = xi - f64::from(c);
    Some(AxisFactors {
        first: c as isize,
        w: [1.0 - t, t],
        dw: [-inv_h, inv_h],
    })
}

/// Uniform-GIMP 1D function of `r = (x_p - x_v)/h` for a half-width `l = l_p/h <= 1/2`,
/// and its derivative with respect to `r` (Bardenhagen & Kober 2004, eq. 41).
#[inline]
pub fn gimp_1d(r: f64, l: f64) -> (f64, f64) {
    let a = r.abs();
    let s = if r < 0.0 { -1.0 } else { 1.0 };
    if a < l {
        (1.0 - (r * r + l * l) / (2.0 * l), -r / l)
    } else if a < 1.0 - l {
        (1.0 - a, -s)
    } else if a < 1.0 + l {
        let q = 1.0 + l - a;
        (q * q / (4.0 * l), -s * q / (2.0 * l))
    } else {
        (0.0, 0.0)
    }
}

/// GIMP factors along one axis: the nearest vertex and its two neighbours. `None` if the
/// point's support leaves `[0, cells]` on an axis with more than one cell.
#[inline]
pub fn gimp_axis(xi: f64, cells: usize, inv_h: f64, l: f64) -> Option<AxisFactors<3>> {
    if !(xi >= 0.0 && xi <= cells as f64) {
        return None;
    }
    // xi >= 0: rounding half up by truncation (f64::round is a libm call on baseline x86-64)
    let nearest = (xi + 0.5) as u32 as isize;
    let first = nearest - 1;
    let mut w = [0.0; 3];
    let mut dw = [0.0; 3];
    for a in 0..3 {
        let v = first + a as isize;
        let (f, df) = gimp_1d(xi - v as f64, l);
        if v < 0 || v > cells as isize {
            if f > 1e-14 {
                return None;
            }
            continue;
        }
        w[a] = f;
        dw[a] = df * inv_h;
    }
    Some(AxisFactors { first, w, dw })
}

/// GIMP factors along one axis where a grid face may be a mirror (symmetry) plane: the
/// weight of a slot beyond a mirror face belongs to a ghost vertex, the mirror image of the
/// vertex `target` inside (`flip` set: vector data there is reflected).
#[derive(Debug, Clone, Copy)]
pub struct MirroredAxis {
    /// 1D weights per slot.
    pub w: [f64; 3],
    /// 1D derivatives per slot (divided by the spacing).
    pub dw: [f64; 3],
    /// The vertex each slot's weight goes to.
    pub target: [usize; 3],
    /// Whether the slot is a ghost (mirror image of `target`).
    pub flip: [bool; 3],
}

/// [`gimp_axis`] with mirror planes at the lower and upper faces where `mirror` says so: a
/// point whose support crosses a mirror face keeps its ghost weights (folded onto the
/// mirror vertices, [`MirroredAxis`]); across a face that is not a mirror, `None` as there.
#[inline]
pub fn gimp_axis_mirrored(
    xi: f64,
    cells: usize,
    inv_h: f64,
    l: f64,
    mirror: [bool; 2],
) -> Option<MirroredAxis> {
    if !(xi >= 0.0 && xi <= cells as f64) {
        return None;
    }
    // xi >= 0: rounding half up by truncation
    let first = (xi + 0.5) as u32 as isize - 1;
    let n = cells as isize;
    let mut out = MirroredAxis {
        w: [0.0; 3],
        dw: [0.0; 3],
        target: [0; 3],
        flip: [false; 3],
    };
    for a in 0..3 {
        let v = first + a as isize;
        let (f, df) = gimp_1d(xi - v as f64, l);
        let (target, flip) = if v < 0 {
            if !mirror[0] {
                if f > 1e-14 {
                    return None;
                }
                continue;
            }
            (-v, true)
        } else if v > n {
            if !mirror[1] {
                if f > 1e-14 {
                    return None;
                }
                continue;
            }
            (2 * n - v, true)
        } else {
            (v, false)
        };
        if !(0..=n).contains(&target) {
            // (a ghost beyond a one-cell axis' far face carries no weight)
            if f > 1e-14 {
                return None;
            }
            continue;
        }
        out.w[a] = f;
        out.dw[a] = df * inv_h;
        out.target[a] = target as usize;
        out.flip[a] = flip;
    }
    Some(out)
}

/// Calls `f(vertex, weight, gradient, flip)` for each GIMP vertex of `x` with non-zero
/// weight, the grid faces marked in `mirror` (`[axis][lower, upper]`) being mirror planes:
/// the weight of a ghost vertex beyond such a plane goes to its mirror vertex inside, with
/// `flip` the bit mask of the axes across which it is mirrored (the kernel reflects vector
/// data: a ghost's velocity is the reflection of its mirror vertex's, and what the point
/// adds to the ghost its mirror image adds, reflected, to the mirror vertex). This is the
/// point's support mirrored across the plane, the same sums as the full problem with the
/// mirror image of every point. Returns false if the support leaves the grid through a
/// face that is not a mirror.
#[inline(always)]
pub fn for_each_gimp_mirrored<F: FnMut(usize, f64, Vec3, u8)>(
    lat: &Lattice,
    map: &VertexMap,
    x: Vec3,
    l: Vec3,
    mirror: [[bool; 2]; 3],
    mut f: F,
) -> bool {
    let r = lat.reduced(x);
    let (Some(ax), Some(ay), Some(az)) = (
        gimp_axis_mirrored(r[0], lat.cells[0], lat.inv_h[0], l[0], mirror[0]),
        gimp_axis_mirrored(r[1], lat.cells[1], lat.inv_h[1], l[1], mirror[1]),
        gimp_axis_mirrored(r[2], lat.cells[2], lat.inv_h[2], l[2], mirror[2]),
    ) else {
        return false;
    };
    for c in 0..3 {
        if az.w[c] == 0.0 && az.dw[c] == 0.0 {
            continue;
        }
        for b in 0..3 {
            if ay.w[b] == 0.0 && ay.dw[b] == 0.0 {
                continue;
            }
            let wyz = ay.w[b] * az.w[c];
            let dyz = ay.dw[b] * az.w[c];
            let ydz = ay.w[b] * az.dw[c];
            let flip_yz = ((ay.flip[b] as u8) << 1) | ((az.flip[c] as u8) << 2);
            for a in 0..3 {
                if ax.w[a] == 0.0 && ax.dw[a] == 0.0 {
                    continue;
                }
                f(
                    map.index(ax.target[a], ay.target[b], az.target[c]),
                    ax.w[a] * wyz,
                    [ax.dw[a] * wyz, ax.w[a] * dyz, ax.w[a] * ydz],
                    flip_yz | ax.flip[a] as u8,
                );
            }
        }
    }
    true
}

/// The reflection of a vector across the planes whose normal axes are set in `flip`.
#[inline(always)]
pub fn reflect(v: Vec3, flip: u8) -> Vec3 {
    if flip == 0 {
        return v;
    }
    std::array::from_fn(|a| if flip & (1 << a) != 0 { -v[a] } else { v[a] })
}

/// Reduced coordinates `(x - lower)/h` of a position.
#[inline]
pub fn reduced(grid: &Grid, x: Vec3) -> Vec3 {
    let lo = grid.lower();
    let h = grid.spacing();
    [
        (x[0] - lo[0]) / h[0],
        (x[1] - lo[1]) / h[1],
        (x[2] - lo[2]) / h[2],
    ]
}

/// A point's complete stencil: up to 27 vertices with weights and gradients. Built by the
/// kernels through [`for_each_linear`] and [`for_each_gimp`]; this struct is the convenient
/// (slower) form.
#[derive(Debug, Clone, PartialEq)]
pub struct Stencil {
    /// Flat vertex indices.
    pub vertices: Vec<usize>,
    /// Weights (sum to one inside the grid).
    pub weights: Vec<f64>,
    /// Gradients of the weights.
    pub gradients: Vec<Vec3>,
}

/// Precomputed grid constants used by the per-point kernels.
#[derive(Debug, Clone, Copy)]
pub struct Lattice {
    /// Cells per axis.
    pub cells: [usize; 3],
    /// Vertices per axis.
    pub nv: [usize; 3],
    /// `1/h` per axis.
    pub inv_h: Vec3,
    /// Lower corner.
    pub lower: Vec3,
    /// Spacing.
    pub h: Vec3,
    /// Cells per axis as numbers (the reduced coordinate's upper bound).
    pub extent: Vec3,
}

impl Lattice {
    /// The constants of a grid.
    pub fn new(grid: &Grid) -> Lattice {
        let h = grid.spacing();
        Lattice {
            cells: grid.cells(),
            nv: grid.vertices(),
            inv_h: [1.0 / h[0], 1.0 / h[1], 1.0 / h[2]],
            lower: grid.lower(),
            h,
            extent: grid.cells().map(|c| c as f64),
        }
    }

    /// Whether reduced coordinates `r` lie in the grid (faces included): one test for the
    /// three axes, without an early exit per axis.
    #[inline(always)]
    pub fn holds_reduced(&self, r: Vec3) -> bool {
        (r[0] >= 0.0)
            & (r[0] <= self.extent[0])
            & (r[1] >= 0.0)
            & (r[1] <= self.extent[1])
            & (r[2] >= 0.0)
            & (r[2] <= self.extent[2])
    }

    /// Reduced coordinates.
    #[inline]
    pub fn reduced(&self, x: Vec3) -> Vec3 {
        [
            (x[0] - self.lower[0]) * self.inv_h[0],
            (x[1] - self.lower[1]) * self.inv_h[1],
            (x[2] - self.lower[2]) * self.inv_h[2],
        ]
    }

    /// Flat vertex index.
    #[inline]
    pub fn vertex(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.nv[0] * (j + self.nv[1] * k)
    }

    /// Number of vertices.
    pub fn num_vertices(&self) -> usize {
        self.nv[0] * self.nv[1] * self.nv[2]
    }

    /// Flat index of the cell containing `x` (clamped to the grid), or `None` outside.
    #[inline]
    pub fn cell_of(&self, x: Vec3) -> Option<usize> {
        let r = self.reduced(x);
        let mut c = [0usize; 3];
        for a in 0..3 {
            let n = self.cells[a] as u32;
            if !(r[a] >= 0.0 && r[a] <= f64::from(n)) {
                return None;
            }
            c[a] = (r[a] as u32).min(n - 1) as usize;
        }
        Some(c[0] + self.cells[0] * (c[1] + self.cells[1] * c[2]))
    }

    /// Nearest vertex (S0) of `x`, or `None` outside.
    #[inline]
    pub fn nearest_vertex(&self, x: Vec3) -> Option<usize> {
        let r = self.reduced(x);
        let mut c = [0usize; 3];
        for a in 0..3 {
            let n = self.cells[a] as u32;
            if !(r[a] >= 0.0 && r[a] <= f64::from(n)) {
                return None;
            }
            c[a] = ((r[a] + 0.5) as u32).min(n) as usize;
        }
        Some(self.vertex(c[0], c[1], c[2]))
    }
}

/// Where vertex `(i, j, k)` lives in an array: `offset + i sx + j sy + k sz`. The global
/// vertex array has offset 0 and strides `(1, nx, nx ny)`; a slab buffer of the parallel
/// point-to-vertex transfer holds a sub-box of vertex layers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VertexMap {
    /// Offset (may be negative for a slab that starts above layer 0).
    pub offset: isize,
    /// Strides per axis.
    pub stride: [usize; 3],
}

impl VertexMap {
    /// The map of the global vertex array.
    pub fn global(lat: &Lattice) -> VertexMap {
        VertexMap {
            offset: 0,
            stride: [1, lat.nv[0], lat.nv[0] * lat.nv[1]],
        }
    }

    /// Array index of vertex `(i, j, k)`.
    #[inline(always)]
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        (self.offset + (i * self.stride[0] + j * self.stride[1] + k * self.stride[2]) as isize)
            as usize
    }
}

/// The trilinear frame of `x`: the cell's lowest vertex `(i, j, k)` and the offset `t` of `x`
/// in the cell (fractions of the spacing, in `[0, 1]`), as [`linear_axis`] forms them;
/// `None` outside the grid.
#[inline(always)]
pub fn linear_frame(lat: &Lattice, x: Vec3) -> Option<([usize; 3], Vec3)> {
    let r = lat.reduced(x);
    if !lat.holds_reduced(r) {
        return None;
    }
    let mut c = [0usize; 3];
    let mut t = [0.0; 3];
    for a in 0..3 {
        let i = (r[a] as u32).min(lat.cells[a] as u32 - 1);
        c[a] = i as usize;
        t[a] = r[a] - f64::from(i);
    }
    Some((c, t))
}

/// [`linear_frame`] with the cell's lowest vertex as its index through `map`: the same cell
/// and offset bit for bit, formed with the cell per axis as the number `floor(r)` clamped to
/// the grid's cells (an exact integer: the cell [`linear_frame`] finds by conversion, and
/// the same `t`), and the index `i sx + j sy + k sz` as an exact sum of such numbers
/// converted once, then offset as [`VertexMap::index`] does. Fewer instructions than three
/// conversions to integers and back where the processor rounds down in one instruction
/// (SSE4.1 and later, as in the point kernels compiled for the widest vector instructions;
/// for the baseline x86-64 `floor` is a library call and [`linear_frame`] is the faster).
#[inline(always)]
pub fn linear_frame_mapped(lat: &Lattice, map: &VertexMap, x: Vec3) -> Option<(usize, Vec3)> {
    let r = lat.reduced(x);
    if !lat.holds_reduced(r) {
        return None;
    }
    let cell: Vec3 = std::array::from_fn(|a| {
        // (a reduced coordinate of -0 has the cell +0, as the conversion gives it)
        let f = r[a].floor();
        let f = if f > 0.0 { f } else { 0.0 };
        let last = lat.extent[a] - 1.0;
        if f < last { f } else { last }
    });
    let t = std::array::from_fn(|a| r[a] - cell[a]);
    let within = cell[0] * map.stride[0] as f64
        + cell[1] * map.stride[1] as f64
        + cell[2] * map.stride[2] as f64;
    Some(((map.offset + within as usize as isize) as usize, t))
}

/// The S1 weights and gradients of the two vertices `(i, j, k)`, `(i + 1, j, k)` of each of
/// the four vertex rows `(j + b, k + c)` of a point's cell (row `b + 2 c`), as pairs over
/// `i`: `w`, and the three gradient components `g`. The same numbers as
/// [`for_each_linear_mapped`] gives, arranged for packed arithmetic over a pair.
#[derive(Debug, Clone, Copy)]
pub struct LinearRows {
    /// Weight pairs per row.
    pub w: [[f64; 2]; 4],
    /// Gradient pairs per row and component.
    pub g: [[[f64; 2]; 3]; 4],
}

/// [`LinearRows`] of the offset `t` in a cell.
#[inline(always)]
pub fn linear_rows(lat: &Lattice, t: Vec3) -> LinearRows {
    let wx = [1.0 - t[0], t[0]];
    let wy = [1.0 - t[1], t[1]];
    let wz = [1.0 - t[2], t[2]];
    let ih = lat.inv_h;
    let dwx = [-ih[0], ih[0]];
    let dwy = [-ih[1], ih[1]];
    let dwz = [-ih[2], ih[2]];
    let mut rows = LinearRows {
        w: [[0.0; 2]; 4],
        g: [[[0.0; 2]; 3]; 4],
    };
    for c in 0..2 {
        for b in 0..2 {
            let wyz = wy[b] * wz[c];
            let dyz = dwy[b] * wz[c];
            let ydz = wy[b] * dwz[c];
            let r = b + 2 * c;
            for a in 0..2 {
                rows.w[r][a] = wx[a] * wyz;
                rows.g[r][0][a] = dwx[a] * wyz;
                rows.g[r][1][a] = wx[a] * dyz;
                rows.g[r][2][a] = wx[a] * ydz;
            }
        }
    }
    rows
}

/// Points per group of the S1 kernels that treat several points of one cell at once: one
/// point per vector lane (four `f64` lanes of AVX2).
pub const GROUP: usize = 4;

/// One value per point of a [`GROUP`].
pub type Lanes = [f64; GROUP];

/// [`LinearRows`] of the points of a group, one per lane: `w[row][a][lane]` and
/// `g[row][component][a][lane]` (the same operations as [`linear_rows`], lane by lane).
#[derive(Debug, Clone, Copy)]
pub struct LinearRowLanes {
    /// Weights per row, vertex of the row and lane.
    pub w: [[Lanes; 2]; 4],
    /// Gradients per row, component, vertex of the row and lane.
    pub g: [[[Lanes; 2]; 3]; 4],
}

/// [`LinearRowLanes`] of the offsets `t[axis][lane]` in one cell.
#[inline(always)]
pub fn linear_row_lanes(lat: &Lattice, t: &[Lanes; 3]) -> LinearRowLanes {
    let ih = lat.inv_h;
    let mut rows = LinearRowLanes {
        w: [[[0.0; GROUP]; 2]; 4],
        g: [[[[0.0; GROUP]; 2]; 3]; 4],
    };
    for q in 0..GROUP {
        let wx = [1.0 - t[0][q], t[0][q]];
        let wy = [1.0 - t[1][q], t[1][q]];
        let wz = [1.0 - t[2][q], t[2][q]];
        let dwx = [-ih[0], ih[0]];
        let dwy = [-ih[1], ih[1]];
        let dwz = [-ih[2], ih[2]];
        for c in 0..2 {
            for b in 0..2 {
                let wyz = wy[b] * wz[c];
                let dyz = dwy[b] * wz[c];
                let ydz = wy[b] * dwz[c];
                let r = b + 2 * c;
                for a in 0..2 {
                    rows.w[r][a][q] = wx[a] * wyz;
                    rows.g[r][0][a][q] = dwx[a] * wyz;
                    rows.g[r][1][a][q] = wx[a] * dyz;
                    rows.g[r][2][a][q] = wx[a] * ydz;
                }
            }
        }
    }
    rows
}

/// The S1 interpolation at the points of one cell (one per lane) from the records of the
/// cell's eight vertices (`recs[2 r + a]`: vertex `a` of row `r = b + 2 c`, as in
/// [`LinearRows`]): the first `NW` fields weighted, `sum_v S_v f_v`, into
/// `weighted[field][lane]`; the last `NG` fields (if `with_gradient`) contracted with the
/// gradient, `sum_v f_v grad S_v`, into `gradient[field][axis][lane]`. Each sum is formed
/// per vertex of a row over the rows in order, then the two vertices added: the operations
/// of a point-by-point loop over [`LinearRows`], lane by lane.
///
/// Measured and left: the gradient from the differences across the cell's twelve edges
/// (four products per point and axis instead of eight) made the gather with the stress
/// update slower (104 against 96 ns per point): the differences, formed once per group of
/// at most [`GROUP`] points, cost what the lanes save.
#[inline(always)]
pub fn interpolate_linear_lanes<const NF: usize, const NW: usize, const NG: usize>(
    rows: &LinearRowLanes,
    recs: [&[f64; NF]; 8],
    with_gradient: bool,
    weighted: &mut [Lanes; NW],
    gradient: &mut [[Lanes; 3]; NG],
) {
    for (f, out) in weighted.iter_mut().enumerate() {
        let mut s = [[0.0; GROUP]; 2];
        for r in 0..4 {
            for a in 0..2 {
                let v = recs[2 * r + a][f];
                for q in 0..GROUP {
                    s[a][q] += rows.w[r][a][q] * v;
                }
            }
        }
        for q in 0..GROUP {
            out[q] = s[0][q] + s[1][q];
        }
    }
    if !with_gradient {
        return;
    }
    for (f, out) in gradient.iter_mut().enumerate() {
        for (d, out) in out.iter_mut().enumerate() {
            let mut s = [[0.0; GROUP]; 2];
            for r in 0..4 {
                for a in 0..2 {
                    let v = recs[2 * r + a][NW + f];
                    for q in 0..GROUP {
                        s[a][q] += rows.g[r][d][a][q] * v;
                    }
                }
            }
            for q in 0..GROUP {
                out[q] = s[0][q] + s[1][q];
            }
        }
    }
}

/// Calls `f(vertex, weight, gradient)` for each of the 8 trilinear vertices of `x`, with
/// global vertex indices. Returns false (and calls nothing) if `x` is outside the grid.
#[inline(always)]
pub fn for_each_linear<F: FnMut(usize, f64, Vec3)>(lat: &Lattice, x: Vec3, f: F) -> bool {
    for_each_linear_mapped(lat, &VertexMap::global(lat), x, f)
}

/// [`for_each_linear`] with vertex indices through `map`.
#[inline(always)]
pub fn for_each_linear_mapped<F: FnMut(usize, f64, Vec3)>(
    lat: &Lattice,
    map: &VertexMap,
    x: Vec3,
    mut f: F,
) -> bool {
    let r = lat.reduced(x);
    let (Some(ax), Some(ay), Some(az)) = (
        linear_axis(r[0], lat.cells[0], lat.inv_h[0]),
        linear_axis(r[1], lat.cells[1], lat.inv_h[1]),
        linear_axis(r[2], lat.cells[2], lat.inv_h[2]),
    ) else {
        return false;
    };
    let base = map.index(ax.first as usize, ay.first as usize, az.first as usize);
    let sy = map.stride[1];
    let sz = map.stride[2];
    for c in 0..2 {
        for b in 0..2 {
            let wyz = ay.w[b] * az.w[c];
            let dyz = ay.dw[b] * az.w[c];
            let ydz = ay.w[b] * az.dw[c];
            let row = base + b * sy + c * sz;
            for a in 0..2 {
                f(
                    row + a * map.stride[0],
                    ax.w[a] * wyz,
                    [ax.dw[a] * wyz, ax.w[a] * dyz, ax.w[a] * ydz],
                );
            }
        }
    }
    true
}

/// Calls `f(vertex, weight, gradient)` for each GIMP vertex of `x` with non-zero weight,
/// for the half-widths `l` (fractions of the spacing, per axis). Returns false if the
/// point's support leaves the grid.
#[inline(always)]
pub fn for_each_gimp<F: FnMut(usize, f64, Vec3)>(lat: &Lattice, x: Vec3, l: Vec3, f: F) -> bool {
    for_each_gimp_mapped(lat, &VertexMap::global(lat), x, l, f)
}

/// [`for_each_gimp`] with vertex indices through `map`.
#[inline(always)]
pub fn for_each_gimp_mapped<F: FnMut(usize, f64, Vec3)>(
    lat: &Lattice,
    map: &VertexMap,
    x: Vec3,
    l: Vec3,
    mut f: F,
) -> bool {
    let r = lat.reduced(x);
    let (Some(ax), Some(ay), Some(az)) = (
        gimp_axis(r[0], lat.cells[0], lat.inv_h[0], l[0]),
        gimp_axis(r[1], lat.cells[1], lat.inv_h[1], l[1]),
        gimp_axis(r[2], lat.cells[2], lat.inv_h[2], l[2]),
    ) else {
        return false;
    };
    for c in 0..3 {
        if az.w[c] == 0.0 && az.dw[c] == 0.0 {
            continue;
        }
        let k = (az.first + c as isize) as usize;
        for b in 0..3 {
            if ay.w[b] == 0.0 && ay.dw[b] == 0.0 {
                continue;
            }
            let j = (ay.first + b as isize) as usize;
            let wyz = ay.w[b] * az.w[c];
            let dyz = ay.dw[b] * az.w[c];
            let ydz = ay.w[b] * az.dw[c];
            for a in 0..3 {
                if ax.w[a] == 0.0 && ax.dw[a] == 0.0 {
                    continue;
                }
                let i = (ax.first + a as isize) as usize;
                f(
                    map.index(i, j, k),
                    ax.w[a] * wyz,
                    [ax.dw[a] * wyz, ax.w[a] * dyz, ax.w[a] * ydz],
                );
            }
        }
    }
    true
}

/// The stencil of `x` for a shape function, as vectors (for tests and for coupling code that
/// wants explicit weights). `half_width` is used by GIMP only. `None` outside the grid.
pub fn stencil(grid: &Grid, shape: ShapeFunction, x: Vec3, half_width: Vec3) -> Option<Stencil> {
    let lat = Lattice::new(grid);
    let mut s = Stencil {
        vertices: Vec::new(),
        weights: Vec::new(),
        gradients: Vec::new(),
    };
    let push = |v: usize, w: f64, g: Vec3| {
        s.vertices.push(v);
        s.weights.push(w);
        s.gradients.push(g);
    };
    let inside = match shape {
        ShapeFunction::Linear => for_each_linear(&lat, x, push),
        ShapeFunction::Gimp => for_each_gimp(&lat, x, half_width, push),
    };
    inside.then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid::new([0.0, -1.0, 0.5], [2.0, 1.0, 1.5], [4, 5, 1]).unwrap()
    }

    #[test]
    fn the_mapped_linear_frame_is_the_linear_frame_bit_for_bit() {
        let g = Grid::new([0.0, -1.0, 0.5], [2.0, 1.0, 1.5], [4, 5, 3]).unwrap();
        let lat = Lattice::new(&g);
        let maps = [
            VertexMap::global(&lat),
            VertexMap {
                offset: -37,
                stride: [1, 6, 42],
            },
        ];
        // vertex planes, the faces (and -0 on the lower x face), just inside and outside,
        // and points all over the grid
        let mut xs: Vec<Vec3> = vec![
            [0.0, -1.0, 0.5],
            [-0.0, -1.0, 0.5],
            [2.0, 1.0, 1.5],
            [0.5, 0.2, 5.0 / 6.0],
            [2.0 + 1e-15, 0.0, 1.0],
            [-1e-300, 0.0, 1.0],
            [1.0, -1.0 - 1e-16, 1.0],
            [f64::NAN, 0.0, 1.0],
        ];
        xs.extend((0..2000).map(|p| {
            let t = p as f64 * 0.618_033_988_7;
            [
                2.2 * t.fract() - 0.1,
                2.2 * (t * 1.7).fract() - 1.1,
                0.5 + 1.1 * (t * 2.3).fract() - 0.05,
            ]
        }));
        for map in &maps {
            for x in &xs {
                let old = linear_frame(&lat, *x).map(|(c, t)| (map.index(c[0], c[1], c[2]), t));
                let new = linear_frame_mapped(&lat, map, *x);
                assert_eq!(
                    old.map(|(i, t)| (i, t.map(f64::to_bits))),
                    new.map(|(i, t)| (i, t.map(f64::to_bits))),
                    "{x:?}"
                );
            }
        }
    }

    #[test]
    fn linear_weights_are_a_partition_of_unity_reproducing_linears() {
        let g = grid();
        let x = [0.73, 0.21, 0.9];
        let s = stencil(&g, ShapeFunction::Linear, x, [0.0; 3]).unwrap();
        assert_eq!(s.vertices.len(), 8);
        let lat = Lattice::new(&g);
        let sum: f64 = s.weights.iter().sum();
        assert!((sum - 1.0).abs() < 1e-14);
        // reproduces x and grad x = I
        let mut xr = [0.0; 3];
        let mut gr = [[0.0; 3]; 3];
        for (n, &v) in s.vertices.iter().enumerate() {
            let i = v % lat.nv[0];
            let j = (v / lat.nv[0]) % lat.nv[1];
            let k = v / (lat.nv[0] * lat.nv[1]);
            let xv = [
                lat.lower[0] + i as f64 * lat.h[0],
                lat.lower[1] + j as f64 * lat.h[1],
                lat.lower[2] + k as f64 * lat.h[2],
            ];
            for a in 0..3 {
                xr[a] += s.weights[n] * xv[a];
                for b in 0..3 {
                    gr[a][b] += xv[a] * s.gradients[n][b];
                }
            }
        }
        for a in 0..3 {
            assert!((xr[a] - x[a]).abs() < 1e-13);
            for b in 0..3 {
                let e = if a == b { 1.0 } else { 0.0 };
                assert!((gr[a][b] - e).abs() < 1e-12, "{gr:?}");
            }
        }
    }

    #[test]
    fn gimp_weights_are_a_partition_of_unity_with_zero_gradient_sum() {
        let g = grid();
        for x in [[0.73, 0.21, 1.0], [1.0, 0.0, 1.0], [0.26, -0.59, 1.0]] {
            let s = stencil(&g, ShapeFunction::Gimp, x, [0.25, 0.25, 0.5]).unwrap();
            let sum: f64 = s.weights.iter().sum();
            assert!((sum - 1.0).abs() < 1e-14, "{sum}");
            for a in 0..3 {
                let gs: f64 = s.gradients.iter().map(|g| g[a]).sum();
                assert!(gs.abs() < 1e-12, "{gs}");
            }
        }
    }

    #[test]
    fn gimp_1d_is_continuous_and_its_derivative_matches_differences() {
        let l = 0.25;
        for i in 0..300 {
            let r = -1.4 + i as f64 * 0.00937;
            let (f, df) = gimp_1d(r, l);
            let e = 1e-6;
            let num = (gimp_1d(r + e, l).0 - gimp_1d(r - e, l).0) / (2.0 * e);
            assert!((num - df).abs() < 1e-4, "r {r}: {num} vs {df}");
            assert!((0.0..=1.0).contains(&f));
        }
    }

    #[test]
    fn fused_kernels_match_the_grid_crates_stencils() {
        let g = Grid::new([0.0, -1.0, 0.5], [2.0, 1.0, 2.5], [4, 5, 4]).unwrap();
        for x in [[0.73, 0.21, 0.9], [1.26, -0.59, 2.01], [0.5, 0.0, 1.5]] {
            let mine = stencil(&g, ShapeFunction::Linear, x, [0.0; 3]).unwrap();
            let theirs = grid::s1_weights(&g, x).unwrap();
            for (n, v) in mine.vertices.iter().enumerate() {
                let m = theirs.vertices.iter().position(|t| t == v).unwrap();
                assert!((mine.weights[n] - theirs.weights[m]).abs() < 1e-14);
                for a in 0..3 {
                    assert!((mine.gradients[n][a] - theirs.gradients[m][a]).abs() < 1e-12);
                }
            }
            let half = [0.125, 0.1, 0.25];
            let mine = stencil(&g, ShapeFunction::Gimp, x, [0.25, 0.25, 0.5]).unwrap();
            let theirs = grid::gimp_weights(&g, x, half).unwrap().unwrap();
            for (n, v) in mine.vertices.iter().enumerate() {
                let m = theirs.vertices.iter().position(|t| t == v).unwrap();
                assert!((mine.weights[n] - theirs.weights[m]).abs() < 1e-13, "{x:?}");
                for a in 0..3 {
                    assert!((mine.gradients[n][a] - theirs.gradients[m][a]).abs() < 1e-11);
                }
            }
        }
    }

    #[test]
    fn outside_points_have_no_stencil() {
        let g = grid();
        assert!(stencil(&g, ShapeFunction::Linear, [2.1, 0.0, 1.0], [0.0; 3]).is_none());
        assert!(stencil(&g, ShapeFunction::Linear, [f64::NAN, 0.0, 1.0], [0.0; 3]).is_none());
    }
}
