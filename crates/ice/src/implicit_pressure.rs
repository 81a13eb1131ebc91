//! The implicit pressure system of implicit ICE (METHOD 5a.3; Uintah's implicitPressSolve.tex
//! derives the same matrix): with face velocities `u_f = u*_f - dt vh_f grad_f(Dp)`,
//!
//! `(V sum theta kappa / dt^2) Dp_c + sum_f w_f (Dp_c - Dp_nb) = -(1/dt) sum_f A_f U*_f n_f`,
//! `w_f = (A_f / dx) sum_m theta_m,f vh_m,f`,
//!
//! a symmetric positive-definite 7-point system (the mixture compressibility makes it strictly
//! diagonally dominant). Walls, symmetry planes and outflow faces have no coupling (zero
//! normal gradient of Dp). Cavitated cells hold `Dp = 0` (their rows are the identity and their
//! columns are dropped from the neighbours' rows).
//!
//! Solved with faer's preconditioned conjugate gradients
//! (`faer::matrix_free::conjugate_gradient`, run with `Par::Seq`, so its reductions are summed
//! in one fixed order). The system is assembled once per solve into a `Level` (per cell the
//! diagonal and the couplings to the upper neighbours), which is the `faer` `LinOp`; the
//! preconditioner (a `faer` `Precond`, chosen by [`crate::PressurePreconditioner`]) is one of
//! - Jacobi: the inverse diagonal;
//! - line: the average over the active axes of the block-Jacobi preconditioners whose blocks
//!   are the grid lines along that axis (each block the tridiagonal part of the matrix on the
//!   line, factored once per solve by Thomas' algorithm). Exact in 1D (CG stops after one
//!   iteration); averaging over the axes keeps it symmetric positive definite and invariant
//!   under a permutation of the axes;
//! - multigrid (the default): one symmetric V-cycle of aggregation multigrid. Aggregates of
//!   2 x 2 x 2 cells (fewer at odd edges and along axes of one cell) down to a single cell;
//!   piecewise-constant prolongation, restriction its transpose, coarse operators the
//!   Galerkin products with the couplings between aggregates halved (the operator
//!   rediscretised on the doubled spacing: the plain Galerkin product of a piecewise-constant
//!   prolongation is twice too stiff; Braess 1995, "Towards algebraic multigrid for elliptic
//!   problems of second order", Computing 55); one red-black Gauss-Seidel sweep (red, black)
//!   before and (black, red) after the coarse correction, so the cycle is a symmetric positive
//!   definite operator. Its iteration count hardly grows with the acoustic Courant number
//!   (18 iterations at 64^3 and Courant 40, where Jacobi takes about 400).
//!
//! At large steps the matrix is dominated by the couplings (`w / (V sum theta kappa / dt^2)` is
//! the acoustic Courant number squared), so the preconditioner matters. The operator and the
//! preconditioners are applied element-wise (rayon over rows or lines, every entry computed by
//! one fixed sequence of operations; the red-black colouring is invariant under a permutation
//! of the axes), so the iterates are identical for every thread count. A failed solve (no
//! convergence within the iteration cap, or a matrix or preconditioner found not positive
//! definite, reported with a NaN residual) is [`IceError::PressureSolve`].

use crate::config::PressurePreconditioner;
use crate::error::IceError;
use crate::layout::Layout;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::matrix_free::conjugate_gradient::{
    CgError, CgParams, conjugate_gradient, conjugate_gradient_scratch,
};
use faer::matrix_free::{InitialGuessStatus, LinOp, Precond};
use faer::reborrow::*;
use faer::{MatMut, MatRef, Par};
use rayon::prelude::*;
use std::sync::Mutex;

const MIN_LEN: usize = 512;

/// The system as the step hands it over: face weights and the mass term per cell.
#[derive(Debug)]
pub(crate) struct PressureSystem<'a> {
    pub layout: &'a Layout,
    /// Face weights `w_f` per axis.
    pub face_weight: &'a [Vec<f64>; 3],
    /// `V sum theta kappa / dt^2` per cell; `INFINITY` marks a fixed (cavitated) cell.
    pub diag_extra: &'a [f64],
}

impl PressureSystem<'_> {
    fn neighbours(&self, c: usize, mut f: impl FnMut(usize, f64)) {
        let l = self.layout;
        let ijk = l.coords(c);
        for a in 0..3 {
            if !l.active[a] {
                continue;
            }
            if ijk[a] > 0 {
                f(c - l.stride[a], self.face_weight[a][l.face(a, ijk)]);
            }
            if ijk[a] + 1 < l.n[a] {
                let mut hi = ijk;
                hi[a] += 1;
                f(c + l.stride[a], self.face_weight[a][l.face(a, hi)]);
            }
        }
    }

    fn fixed(&self, c: usize) -> bool {
        self.diag_extra[c].is_infinite()
    }

    fn diagonal(&self, c: usize) -> f64 {
        if self.fixed(c) {
            return 1.0;
        }
        let mut d = self.diag_extra[c];
        self.neighbours(c, |_, w| d += w);
        d
    }

    /// Coupling of cell `c` to its upper neighbour along `a` (0 when either is fixed or `c` is
    /// the last cell of its line).
    fn upper_weight(&self, a: usize, c: usize) -> f64 {
        let l = self.layout;
        let mut hi = l.coords(c);
        if hi[a] + 1 >= l.n[a] {
            return 0.0;
        }
        hi[a] += 1;
        if self.fixed(c) || self.fixed(c + l.stride[a]) {
            return 0.0;
        }
        self.face_weight[a][l.face(a, hi)]
    }

    /// The stencil applied directly (the reference of the assembled [`Level`] in the tests).
    #[cfg(test)]
    fn apply_slice(&self, x: &[f64], y: &mut [f64]) {
        y.par_iter_mut()
            .with_min_len(MIN_LEN)
            .enumerate()
            .for_each(|(c, yc)| {
                if self.fixed(c) {
                    *yc = x[c];
                    return;
                }
                let mut s = self.diag_extra[c] * x[c];
                self.neighbours(c, |nb, w| {
                    let xn = if self.fixed(nb) { 0.0 } else { x[nb] };
                    s += w * (x[c] - xn);
                });
                *yc = s;
            });
    }
}

/// Applies `f(input, output)` to every column of `rhs` into `out`, through contiguous copies
/// when a column is strided (faer's work vectors are contiguous: no copy in practice).
fn per_column(out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, f: impl Fn(&[f64], &mut [f64])) {
    let mut out = out;
    for j in 0..rhs.ncols() {
        let input = rhs.col(j);
        let contiguous_in = input.try_as_col_major().map(|v| v.as_slice());
        let copied_in: Vec<f64>;
        let x = match contiguous_in {
            Some(s) => s,
            None => {
                copied_in = input.iter().copied().collect();
                &copied_in
            }
        };
        let mut col = out.rb_mut().col_mut(j);
        match col.rb_mut().try_as_col_major_mut() {
            Some(y) => f(x, y.as_slice_mut()),
            None => {
                let mut y = vec![0.0; x.len()];
                f(x, &mut y);
                for (i, v) in y.into_iter().enumerate() {
                    col[i] = v;
                }
            }
        }
    }
}

impl LinOp<f64> for Level {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        self.len()
    }
    fn ncols(&self) -> usize {
        self.len()
    }
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _: &mut MemStack) {
        per_column(out, rhs, |x, y| self.apply_to(x, y));
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, s: &mut MemStack) {
        // Real symmetric.
        self.apply(out, rhs, par, s);
    }
}

/// The cells of the grid lines along one axis, line after line (`lines * len` entries), and
/// the Thomas factors of the tridiagonal block of each line: `lower[i]` the multiplier of the
/// entry below the diagonal, `inv_pivot[i]` the inverse pivot.
#[derive(Debug)]
struct LineFactors {
    len: usize,
    cells: Vec<usize>,
    position: Vec<usize>,
    lower: Vec<f64>,
    inv_pivot: Vec<f64>,
}

/// A preconditioner of the pressure system (see the module documentation).
#[derive(Debug)]
enum Preconditioner<'a> {
    /// Inverse diagonal.
    Jacobi(Vec<f64>),
    /// Average of the line block-Jacobi inverses over the active axes.
    Line(Vec<LineFactors>),
    /// One aggregation V-cycle: the system's own level, then the coarse ones.
    Multigrid {
        fine: &'a Level,
        coarse: Vec<Level>,
        /// Work vectors per level (finest first), reused by every application.
        work: Mutex<Vec<Work>>,
    },
}

impl<'a> Preconditioner<'a> {
    fn new(sys: &PressureSystem<'_>, fine: &'a Level, kind: PressurePreconditioner) -> Self {
        let l = sys.layout;
        let n = l.num_cells();
        let diag = &fine.diag;
        match kind {
            PressurePreconditioner::Multigrid => {
                let mut coarse: Vec<Level> = Vec::new();
                while let Some(next) = coarse.last().unwrap_or(fine).coarsen() {
                    coarse.push(next);
                }
                let mut work = Vec::new();
                let mut size = fine.len();
                for c in &coarse {
                    work.push(Work {
                        t: vec![0.0; size],
                        bc: vec![0.0; c.len()],
                        xc: vec![0.0; c.len()],
                    });
                    size = c.len();
                }
                Preconditioner::Multigrid {
                    fine,
                    coarse,
                    work: Mutex::new(work),
                }
            }
            PressurePreconditioner::Jacobi => {
                Preconditioner::Jacobi(diag.iter().map(|d| 1.0 / d).collect())
            }
            PressurePreconditioner::Line => {
                let mut axes = Vec::new();
                for a in 0..3 {
                    if !l.active[a] {
                        continue;
                    }
                    let len = l.n[a];
                    // The other two axes, lower first.
                    let (b, c2) = match a {
                        0 => (1, 2),
                        1 => (0, 2),
                        _ => (0, 1),
                    };
                    let mut cells = vec![0; n];
                    cells
                        .par_chunks_mut(len)
                        .with_min_len((MIN_LEN / len).max(1))
                        .enumerate()
                        .for_each(|(line, row)| {
                            let mut ijk = [0; 3];
                            ijk[b] = line % l.n[b];
                            ijk[c2] = line / l.n[b];
                            for (t, cell) in row.iter_mut().enumerate() {
                                ijk[a] = t;
                                *cell = l.index(ijk);
                            }
                        });
                    let mut lower = vec![0.0; n];
                    let mut inv_pivot = vec![0.0; n];
                    (
                        cells.par_chunks(len),
                        lower.par_chunks_mut(len),
                        inv_pivot.par_chunks_mut(len),
                    )
                        .into_par_iter()
                        .with_min_len((MIN_LEN / len).max(1))
                        .for_each(|(row, lo, ip)| {
                            let mut pivot = diag[row[0]];
                            ip[0] = 1.0 / pivot;
                            lo[0] = 0.0;
                            for t in 1..len {
                                // Off-diagonal entry -w between cells t-1 and t of the line.
                                let e = -sys.upper_weight(a, row[t - 1]);
                                let m = e / pivot;
                                pivot = diag[row[t]] - m * e;
                                lo[t] = m;
                                ip[t] = 1.0 / pivot;
                            }
                        });
                    let mut position = vec![0; n];
                    for (pos, &cell) in cells.iter().enumerate() {
                        position[cell] = pos;
                    }
                    axes.push(LineFactors {
                        len,
                        cells,
                        position,
                        lower,
                        inv_pivot,
                    });
                }
                Preconditioner::Line(axes)
            }
        }
    }

    fn apply_slice(&self, r: &[f64], z: &mut [f64]) {
        match self {
            Preconditioner::Multigrid { fine, coarse, work } => {
                // Only this solve uses the preconditioner; a poisoned lock still holds
                // valid work vectors (they are overwritten before use).
                let mut work = work.lock().unwrap_or_else(|e| e.into_inner());
                v_cycle(fine, coarse, &mut work, r, z);
            }
            Preconditioner::Jacobi(inv) => {
                z.par_iter_mut()
                    .with_min_len(MIN_LEN)
                    .zip(r)
                    .zip(inv)
                    .for_each(|((zi, ri), di)| *zi = ri * di);
            }
            Preconditioner::Line(axes) => {
                // One line-ordered solution per axis, then the average per cell in axis order.
                let sols: Vec<Vec<f64>> = axes
                    .iter()
                    .map(|f| {
                        let mut y = vec![0.0; r.len()];
                        (
                            y.par_chunks_mut(f.len),
                            f.cells.par_chunks(f.len),
                            f.lower.par_chunks(f.len),
                            f.inv_pivot.par_chunks(f.len),
                        )
                            .into_par_iter()
                            .with_min_len((MIN_LEN / f.len).max(1))
                            .for_each(|(y, cells, lo, ip)| {
                                // L z = r (unit lower), then D L^T y = z.
                                y[0] = r[cells[0]];
                                for t in 1..f.len {
                                    y[t] = r[cells[t]] - lo[t] * y[t - 1];
                                }
                                let last = f.len - 1;
                                y[last] *= ip[last];
                                for t in (0..last).rev() {
                                    y[t] = y[t] * ip[t] - lo[t + 1] * y[t + 1];
                                }
                            });
                        y
                    })
                    .collect();
                let weight = 1.0 / axes.len() as f64;
                match sols.len() {
                    1 => {
                        let f = &axes[0];
                        // One axis: scatter back.
                        z.par_chunks_mut(MIN_LEN).enumerate().for_each(|(ch, zc)| {
                            for (i, zi) in zc.iter_mut().enumerate() {
                                *zi = sols[0][line_position(f, ch * MIN_LEN + i)];
                            }
                        });
                    }
                    _ => {
                        z.par_chunks_mut(MIN_LEN).enumerate().for_each(|(ch, zc)| {
                            for (i, zi) in zc.iter_mut().enumerate() {
                                let c = ch * MIN_LEN + i;
                                let mut s = 0.0;
                                for (f, y) in axes.iter().zip(&sols) {
                                    s += y[line_position(f, c)];
                                }
                                *zi = s * weight;
                            }
                        });
                    }
                }
            }
        }
    }
}

/// Index of cell `c` in the line-major order of `f` (the inverse of `f.cells`).
#[inline]
fn line_position(f: &LineFactors, c: usize) -> usize {
    f.position[c]
}

/// One level of the aggregation multigrid: a 7-point system on an `n[0] x n[1] x n[2]` grid
/// of unknowns, `A x = diag x - sum_a (up_a x_(c + s_a) + up_a(c - s_a) x_(c - s_a))`.
#[derive(Debug)]
struct Level {
    n: [usize; 3],
    stride: [usize; 3],
    /// Coupling of each cell to its upper neighbour along each axis (0 at the last cell of a
    /// line and where either cell is fixed).
    up: [Vec<f64>; 3],
    /// The diagonal less the couplings to free neighbours (the mass term, plus the couplings
    /// to fixed neighbours).
    extra: Vec<f64>,
    diag: Vec<f64>,
    fixed: Vec<bool>,
}

impl Level {
    /// The assembled system.
    fn finest(sys: &PressureSystem<'_>) -> Self {
        let l = sys.layout;
        let n = l.num_cells();
        let diag: Vec<f64> = (0..n)
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .map(|c| sys.diagonal(c))
            .collect();
        let mut up: [Vec<f64>; 3] = Default::default();
        for a in 0..3 {
            up[a] = if l.n[a] > 1 {
                (0..n)
                    .into_par_iter()
                    .with_min_len(MIN_LEN)
                    .map(|c| sys.upper_weight(a, c))
                    .collect()
            } else {
                Vec::new()
            };
        }
        let fixed: Vec<bool> = (0..n).map(|c| sys.fixed(c)).collect();
        // The mass term plus the couplings to fixed neighbours (summed directly: the
        // difference diag - sum w would cancel at large time steps).
        let extra: Vec<f64> = (0..n)
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .map(|c| {
                if fixed[c] {
                    return 0.0;
                }
                let mut e = sys.diag_extra[c];
                sys.neighbours(c, |nb, w| {
                    if fixed[nb] {
                        e += w;
                    }
                });
                e
            })
            .collect();
        Level {
            n: l.n,
            stride: l.stride,
            up,
            extra,
            diag,
            fixed,
        }
    }

    fn len(&self) -> usize {
        self.diag.len()
    }

    fn coords(&self, c: usize) -> [usize; 3] {
        [
            c % self.n[0],
            (c / self.n[0]) % self.n[1],
            c / (self.n[0] * self.n[1]),
        ]
    }

    /// Calls `f(neighbour, coupling)` for the free neighbours of `c`, axis by axis, lower
    /// first.
    #[inline]
    fn neighbours(&self, c: usize, mut f: impl FnMut(usize, f64)) {
        let ijk = self.coords(c);
        for a in 0..3 {
            if self.n[a] == 1 {
                continue;
            }
            let s = self.stride[a];
            if ijk[a] > 0 {
                f(c - s, self.up[a][c - s]);
            }
            if ijk[a] + 1 < self.n[a] {
                f(c + s, self.up[a][c]);
            }
        }
    }

    /// `out[c] = f(c, ijk)` for every cell, in parallel over the rows along x.
    fn for_rows(&self, out: &mut [f64], f: impl Fn(usize, [usize; 3]) -> f64 + Sync) {
        let [n0, n1, _] = self.n;
        out.par_chunks_mut(n0)
            .with_min_len((MIN_LEN / n0).max(1))
            .enumerate()
            .for_each(|(r, row)| {
                let (j, k) = (r % n1, r / n1);
                let base = r * n0;
                for (i, o) in row.iter_mut().enumerate() {
                    *o = f(base + i, [i, j, k]);
                }
            });
    }

    /// For every row along x (in parallel): `out = sum_nb w x_nb` over the free neighbours of
    /// each cell, summed axis by axis, lower neighbour first (one fixed order), then
    /// `f(first cell of the row, [j, k], out row)`.
    fn with_coupled(
        &self,
        x: &[f64],
        out: &mut [f64],
        f: impl Fn(usize, [usize; 2], &mut [f64]) + Sync,
    ) {
        let [n0, n1, n2] = self.n;
        let [_, s1, s2] = self.stride;
        out.par_chunks_mut(n0)
            .with_min_len((MIN_LEN / n0).max(1))
            .enumerate()
            .for_each(|(r, o)| {
                let (j, k) = (r % n1, r / n1);
                let base = r * n0;
                let xr = &x[base..base + n0];
                o.fill(0.0);
                if n0 > 1 {
                    let up = &self.up[0][base..base + n0];
                    // x-: cell i gets up[i-1] x[i-1]; x+: cell i gets up[i] x[i+1].
                    o[0] = up[0] * xr[1];
                    for i in 1..n0 - 1 {
                        o[i] = up[i - 1] * xr[i - 1] + up[i] * xr[i + 1];
                    }
                    o[n0 - 1] = up[n0 - 2] * xr[n0 - 2];
                }
                for (a, st, idx, len) in [(1, s1, j, n1), (2, s2, k, n2)] {
                    if len == 1 {
                        continue;
                    }
                    let up = &self.up[a];
                    if idx > 0 {
                        let lo = base - st;
                        for ((oi, w), xv) in o.iter_mut().zip(&up[lo..lo + n0]).zip(&x[lo..lo + n0])
                        {
                            *oi += w * xv;
                        }
                    }
                    if idx + 1 < len {
                        let hi = base + st;
                        for ((oi, w), xv) in
                            o.iter_mut().zip(&up[base..base + n0]).zip(&x[hi..hi + n0])
                        {
                            *oi += w * xv;
                        }
                    }
                }
                f(base, [j, k], o);
            });
    }

    /// `y = A x`.
    fn apply_to(&self, x: &[f64], y: &mut [f64]) {
        self.with_coupled(x, y, |base, _, o| {
            let n0 = o.len();
            for ((oi, d), xv) in o
                .iter_mut()
                .zip(&self.diag[base..base + n0])
                .zip(&x[base..base + n0])
            {
                *oi = d * xv - *oi;
            }
        });
    }

    /// Half a red-black Gauss-Seidel sweep: the cells of `colour` ((i + j + k) mod 2) solve
    /// their row with the neighbours of `x`, the others keep `x`.
    fn half_sweep(&self, colour: usize, b: &[f64], x: &[f64], out: &mut [f64]) {
        self.with_coupled(x, out, |base, [j, k], o| {
            let first = (colour + j + k) % 2;
            for i in 0..o.len() {
                let c = base + i;
                o[i] = if i % 2 == first {
                    (b[c] + o[i]) / self.diag[c]
                } else {
                    x[c]
                };
            }
        });
    }

    /// The level of aggregates of up to 2 x 2 x 2 cells (None when nothing is left to
    /// coarsen). Galerkin coarse operator of the piecewise-constant prolongation, with the
    /// couplings between aggregates halved: that is the operator rediscretised on the
    /// doubled spacing, where the plain Galerkin one is twice too stiff.
    fn coarsen(&self) -> Option<Level> {
        if self.n.iter().all(|&m| m == 1) {
            return None;
        }
        let nc = self.n.map(|m| m.div_ceil(2));
        let stride = [1, nc[0], nc[0] * nc[1]];
        let total = nc[0] * nc[1] * nc[2];
        let children = |ci: usize| -> ([usize; 8], usize) {
            let ijk = [ci % nc[0], (ci / nc[0]) % nc[1], ci / (nc[0] * nc[1])];
            let mut out = [0; 8];
            let mut m = 0;
            for dk in 0..2 {
                for dj in 0..2 {
                    for di in 0..2 {
                        let f = [2 * ijk[0] + di, 2 * ijk[1] + dj, 2 * ijk[2] + dk];
                        if f[0] < self.n[0] && f[1] < self.n[1] && f[2] < self.n[2] {
                            out[m] = f[0] + self.stride[1] * f[1] + self.stride[2] * f[2];
                            m += 1;
                        }
                    }
                }
            }
            (out, m)
        };
        let fixed: Vec<bool> = (0..total)
            .map(|ci| {
                let (ch, m) = children(ci);
                ch[..m].iter().all(|&c| self.fixed[c])
            })
            .collect();
        let mut up: [Vec<f64>; 3] = Default::default();
        for a in 0..3 {
            if nc[a] == 1 {
                continue;
            }
            up[a] = (0..total)
                .into_par_iter()
                .with_min_len(MIN_LEN)
                .map(|ci| {
                    let ia = (ci / stride[a]) % nc[a];
                    if ia + 1 >= nc[a] {
                        return 0.0;
                    }
                    let (ch, m) = children(ci);
                    let mut w = 0.0;
                    for &c in &ch[..m] {
                        // Fine cells on the upper layer of the aggregate along a.
                        if (c / self.stride[a]) % self.n[a] == 2 * ia + 1 {
                            w += self.up[a][c];
                        }
                    }
                    0.5 * w
                })
                .collect();
        }
        let extra: Vec<f64> = (0..total)
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .map(|ci| {
                let (ch, m) = children(ci);
                ch[..m]
                    .iter()
                    .filter(|&&c| !self.fixed[c])
                    .map(|&c| self.extra[c])
                    .sum()
            })
            .collect();
        let mut lev = Level {
            n: nc,
            stride,
            up,
            extra,
            diag: Vec::new(),
            fixed,
        };
        lev.diag = (0..total)
            .into_par_iter()
            .with_min_len(MIN_LEN)
            .map(|ci| {
                if lev.fixed[ci] {
                    return 1.0;
                }
                let mut d = lev.extra[ci];
                lev.neighbours(ci, |_, w| d += w);
                d
            })
            .collect();
        Some(lev)
    }
}

/// One symmetric V-cycle from zero: red-black Gauss-Seidel (red, black) before the coarse
/// correction and (black, red) after it, the coarsest level (one cell) solved exactly. It is
/// a symmetric positive-definite approximation of the inverse (the smoother converges and
/// the coarse operators are symmetric positive definite).
fn v_cycle(lev: &Level, coarser: &[Level], work: &mut [Work], b: &[f64], x: &mut [f64]) {
    let n = lev.len();
    let (Some((coarse, rest)), Some((w, work_rest))) =
        (coarser.split_first(), work.split_first_mut())
    else {
        // The coarsest level: a single cell, or cells without couplings.
        for c in 0..n {
            x[c] = b[c] / lev.diag[c];
        }
        return;
    };
    let Work { t, bc, xc } = w;
    // Pre-smoothing from zero: the red half-sweep is b / diag on red cells.
    lev.for_rows(t, |c, [i, j, k]| {
        if (i + j + k) % 2 == 0 {
            b[c] / lev.diag[c]
        } else {
            0.0
        }
    });
    lev.half_sweep(1, b, t, x);
    // The residual b - A x into t, restricted to the aggregates (each sums its children in
    // one order).
    lev.with_coupled(x, t, |base, _, o| {
        for (i, oi) in o.iter_mut().enumerate() {
            let c = base + i;
            *oi = b[c] - (lev.diag[c] * x[c] - *oi);
        }
    });
    let r = &*t;
    coarse.for_rows(bc, |ci, ijk| {
        if coarse.fixed[ci] {
            return 0.0;
        }
        let mut s = 0.0;
        for dk in 0..2 {
            for dj in 0..2 {
                for di in 0..2 {
                    let f = [2 * ijk[0] + di, 2 * ijk[1] + dj, 2 * ijk[2] + dk];
                    if f[0] < lev.n[0] && f[1] < lev.n[1] && f[2] < lev.n[2] {
                        s += r[f[0] + lev.stride[1] * f[1] + lev.stride[2] * f[2]];
                    }
                }
            }
        }
        s
    });
    v_cycle(coarse, rest, work_rest, bc, xc);
    // Prolongation (piecewise constant), then the post-smoothing (black, red).
    let [n0, n1, _] = lev.n;
    x.par_chunks_mut(n0)
        .with_min_len((MIN_LEN / n0).max(1))
        .enumerate()
        .for_each(|(row, xr)| {
            let (j, k) = (row % n1, row / n1);
            let base = row * n0;
            let cbase = coarse.stride[1] * (j / 2) + coarse.stride[2] * (k / 2);
            for (i, xv) in xr.iter_mut().enumerate() {
                if !lev.fixed[base + i] {
                    *xv += xc[cbase + i / 2];
                }
            }
        });
    lev.half_sweep(1, b, x, t);
    lev.half_sweep(0, b, t, x);
}

/// Work vectors of one level of the V-cycle: a fine-level vector and the right-hand side and
/// solution of the next coarser level.
#[derive(Debug)]
struct Work {
    t: Vec<f64>,
    bc: Vec<f64>,
    xc: Vec<f64>,
}

impl LinOp<f64> for Preconditioner<'_> {
    fn apply_scratch(&self, _rhs_ncols: usize, _par: Par) -> StackReq {
        StackReq::EMPTY
    }
    fn nrows(&self) -> usize {
        match self {
            Preconditioner::Jacobi(v) => v.len(),
            Preconditioner::Line(axes) => axes.first().map_or(0, |f| f.cells.len()),
            Preconditioner::Multigrid { fine, .. } => fine.len(),
        }
    }
    fn ncols(&self) -> usize {
        self.nrows()
    }
    fn apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, _par: Par, _: &mut MemStack) {
        per_column(out, rhs, |r, z| self.apply_slice(r, z));
    }
    fn conj_apply(&self, out: MatMut<'_, f64>, rhs: MatRef<'_, f64>, par: Par, s: &mut MemStack) {
        self.apply(out, rhs, par, s);
    }
}

impl Precond<f64> for Preconditioner<'_> {}

/// Solves `A x = b` from `x = 0` to the relative residual `tolerance` (2-norm); returns the
/// iterations and the final relative residual.
pub(crate) fn solve_pressure_system(
    sys: &PressureSystem<'_>,
    preconditioner: PressurePreconditioner,
    b: &[f64],
    x: &mut [f64],
    tolerance: f64,
    max_iterations: usize,
) -> Result<(usize, f64), IceError> {
    let n = b.len();
    let fine = Level::finest(sys);
    let precond = Preconditioner::new(sys, &fine, preconditioner);
    // faer 0.24.4 leaves its residual vector uninitialised with `InitialGuessStatus::Zero`:
    // start from an explicit zero instead (one more operator application).
    x.iter_mut().for_each(|v| *v = 0.0);
    let params = CgParams {
        initial_guess: InitialGuessStatus::MaybeNonZero,
        abs_tolerance: 0.0,
        rel_tolerance: tolerance,
        max_iters: max_iterations,
        ..CgParams::default()
    };
    let mut buf = MemBuffer::new(conjugate_gradient_scratch(&precond, &fine, 1, Par::Seq));
    let mut iterations = 0;
    let result = conjugate_gradient(
        MatMut::from_column_major_slice_mut(x, n, 1),
        &precond,
        &fine,
        MatRef::from_column_major_slice(b, n, 1),
        params,
        |_| iterations += 1,
        Par::Seq,
        MemStack::new(&mut buf),
    );
    match result {
        Ok(info) => Ok((info.iter_count, info.rel_residual)),
        Err(CgError::NoConvergence { rel_residual, .. }) => Err(IceError::PressureSolve {
            iterations,
            residual: rel_residual,
        }),
        Err(CgError::NonPositiveDefiniteOperator | CgError::NonPositiveDefinitePreconditioner) => {
            Err(IceError::PressureSolve {
                iterations,
                residual: f64::NAN,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Geometry;
    use grid::{Boundaries, BoundaryKind, Grid};

    fn layout(n: [usize; 3]) -> Layout {
        let g = Grid::new([0.0; 3], [1.0; 3], n).unwrap();
        Layout::new(
            &g,
            Boundaries::uniform(BoundaryKind::Wall),
            Geometry::Cartesian,
        )
        .unwrap()
    }

    /// Varying weights and diagonal, one fixed cell.
    fn system_data(l: &Layout) -> ([Vec<f64>; 3], Vec<f64>) {
        let mut w: [Vec<f64>; 3] = Default::default();
        for a in 0..3 {
            w[a] = (0..l.nfaces[a])
                .map(|f| 1.0 + 0.5 * ((f * 7 + a) % 5) as f64)
                .collect();
        }
        let mut d: Vec<f64> = (0..l.num_cells())
            .map(|c| 1e-3 * (1.0 + (c % 3) as f64))
            .collect();
        d[l.num_cells() / 2] = f64::INFINITY;
        (w, d)
    }

    #[test]
    fn line_positions_invert_the_line_order() {
        let l = layout([4, 3, 5]);
        let (w, d) = system_data(&l);
        let sys = PressureSystem {
            layout: &l,
            face_weight: &w,
            diag_extra: &d,
        };
        let fine = Level::finest(&sys);
        let Preconditioner::Line(axes) =
            Preconditioner::new(&sys, &fine, PressurePreconditioner::Line)
        else {
            panic!("line preconditioner expected")
        };
        assert_eq!(axes.len(), 3);
        for f in &axes {
            for (pos, &c) in f.cells.iter().enumerate() {
                assert_eq!(line_position(f, c), pos);
            }
        }
    }

    /// Both preconditioners solve a 3D system to the tolerance (checked with the operator
    /// itself), and agree with each other; in 1D the line preconditioner is exact.
    #[test]
    fn both_preconditioners_solve_the_system() {
        for n in [[6, 5, 4], [40, 1, 1]] {
            let l = layout(n);
            let (w, d) = system_data(&l);
            let sys = PressureSystem {
                layout: &l,
                face_weight: &w,
                diag_extra: &d,
            };
            let nc = l.num_cells();
            let b: Vec<f64> = (0..nc)
                .map(|c| if sys.fixed(c) { 0.0 } else { (c as f64).sin() })
                .collect();
            let mut sols = Vec::new();
            for kind in [
                PressurePreconditioner::Jacobi,
                PressurePreconditioner::Line,
                PressurePreconditioner::Multigrid,
            ] {
                let mut x = vec![0.0; nc];
                let (it, res) = solve_pressure_system(&sys, kind, &b, &mut x, 1e-12, 1000)
                    .unwrap_or_else(|e| panic!("{kind:?} {n:?}: {e}"));
                let mut ax = vec![0.0; nc];
                sys.apply_slice(&x, &mut ax);
                let r: f64 = ax
                    .iter()
                    .zip(&b)
                    .map(|(p, q)| (p - q).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let bn: f64 = b.iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!(
                    r / bn < 1e-11 && res < 1e-12,
                    "{kind:?} {n:?}: {} {res}",
                    r / bn
                );
                assert_eq!(x[nc / 2], 0.0, "fixed cell moved");
                if n[1] == 1 && kind == PressurePreconditioner::Line {
                    assert!(it <= 2, "1D line preconditioner took {it} iterations");
                }
                sols.push(x);
            }
            let diff = sols[1..]
                .iter()
                .flat_map(|s| s.iter().zip(&sols[0]).map(|(a, b)| (a - b).abs()))
                .fold(0.0, f64::max);
            let scale = sols[0].iter().map(|a| a.abs()).fold(0.0, f64::max);
            assert!(diff < 1e-9 * scale, "solutions differ by {diff}");
        }
    }

    #[test]
    fn no_convergence_is_reported() {
        let l = layout([30, 30, 1]);
        let (w, d) = system_data(&l);
        let sys = PressureSystem {
            layout: &l,
            face_weight: &w,
            diag_extra: &d,
        };
        let b = vec![1.0; l.num_cells()];
        let mut x = vec![0.0; l.num_cells()];
        let e = solve_pressure_system(&sys, PressurePreconditioner::Jacobi, &b, &mut x, 1e-14, 3)
            .unwrap_err();
        assert!(matches!(e, IceError::PressureSolve { iterations: 3, .. }));
    }
}
