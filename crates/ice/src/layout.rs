//! Cell and face indexing of the Eulerian step on a [`grid::Grid`]: cells `i + nx (j + ny k)`
//! (the grid's map), faces normal to axis `a` indexed like cells on a grid with one more
//! layer along `a`; cell volumes and face areas (with the radial factors of the 1D curvilinear
//! geometries). Axes with one cell are inactive: they have no faces and no fluxes.

use crate::config::Geometry;
use crate::error::IceError;
use grid::{Boundaries, BoundaryKind, Grid};

/// Division by a fixed divisor with one 64x64->128 multiply instead of a hardware division
/// (Lemire, Kaser & Kurz 2019, "Faster remainder by direct computation", Softw. Pract. Exp.
/// 49): with `M = floor((2^64 - 1) / d) + 1`, `floor(n / d) = (M n) >> 64` exactly for all
/// `n, d < 2^32`. The cell and face counts are checked against that bound.
#[derive(Debug, Clone, Copy)]
pub(crate) struct InvariantDivisor {
    d: u64,
    m: u64,
}

impl InvariantDivisor {
    pub(crate) fn new(d: usize) -> Self {
        let d = d.max(1) as u64;
        // d = 1 would need M = 2^64; it is special-cased in `div`.
        let m = if d == 1 { 0 } else { u64::MAX / d + 1 };
        InvariantDivisor { d, m }
    }

    /// `(n / d, n % d)` for `n < 2^32`.
    #[inline]
    pub(crate) fn div_rem(self, n: usize) -> (usize, usize) {
        if self.d == 1 {
            return (n, 0);
        }
        let q = ((self.m as u128 * n as u128) >> 64) as u64;
        (q as usize, n - (q * self.d) as usize)
    }
}

/// Precomputed geometry of the step.
#[derive(Debug, Clone)]
pub struct Layout {
    pub(crate) n: [usize; 3],
    pub(crate) dx: [f64; 3],
    pub(crate) lower: [f64; 3],
    pub(crate) active: [bool; 3],
    pub(crate) stride: [usize; 3],
    pub(crate) ncells: usize,
    /// Face-array dimensions per axis (n with one more along the axis).
    pub(crate) fdim: [[usize; 3]; 3],
    /// Number of faces per axis (0 for inactive axes).
    pub(crate) nfaces: [usize; 3],
    pub(crate) boundaries: Boundaries,
    pub(crate) cartesian: bool,
    /// Cell volume per x index.
    pub(crate) volume_x: Vec<f64>,
    /// Area of x faces per x face index.
    pub(crate) area_x: Vec<f64>,
    /// Areas of y and z faces (Cartesian only; index by axis).
    pub(crate) area: [f64; 3],
    /// Divisors by n[0], n[1] (cell coordinates) and by fdim[a][0], fdim[a][1] (faces).
    cell_div: [InvariantDivisor; 2],
    face_div: [[InvariantDivisor; 2]; 3],
}

impl Layout {
    /// Builds the layout; curvilinear geometries need one cell in y and z and `lower_x >= 0`.
    pub fn new(grid: &Grid, boundaries: Boundaries, geometry: Geometry) -> Result<Self, IceError> {
        let n = grid.cells();
        let dx = grid.spacing();
        let lower = grid.lower();
        let active = [n[0] > 1, n[1] > 1, n[2] > 1];
        let stride = [1, n[0], n[0] * n[1]];
        let ncells = n[0] * n[1] * n[2];
        let mut fdim = [n; 3];
        let mut nfaces = [0; 3];
        for a in 0..3 {
            fdim[a][a] += 1;
            if active[a] {
                nfaces[a] = fdim[a][0] * fdim[a][1] * fdim[a][2];
            }
        }
        let alpha = match geometry {
            Geometry::Cartesian => 0,
            Geometry::Cylindrical => 1,
            Geometry::Spherical => 2,
        };
        if alpha > 0 && (n[1] > 1 || n[2] > 1 || lower[0] < 0.0) {
            return Err(IceError::Setup(format!(
                "{geometry:?} geometry needs 1 cell in y and z and x_lower >= 0 (got cells {n:?}, x_lower {})",
                lower[0]
            )));
        }
        let largest = (0..3)
            .map(|a| fdim[a][0] * fdim[a][1] * fdim[a][2])
            .max()
            .unwrap_or(0);
        if largest >= 1 << 32 {
            return Err(IceError::Setup(format!(
                "{ncells} cells exceed the 2^32 faces per axis this solver indexes"
            )));
        }
        let perp = dx[1] * dx[2];
        let mut volume_x = Vec::with_capacity(n[0]);
        let mut area_x = Vec::with_capacity(n[0] + 1);
        let r = |i: usize| lower[0] + i as f64 * dx[0];
        for i in 0..=n[0] {
            area_x.push(perp * r(i).powi(alpha));
        }
        for i in 0..n[0] {
            let v = if alpha == 0 {
                perp * dx[0]
            } else {
                perp * (r(i + 1).powi(alpha + 1) - r(i).powi(alpha + 1)) / (alpha as f64 + 1.0)
            };
            volume_x.push(v);
        }
        Ok(Layout {
            n,
            dx,
            lower,
            active,
            stride,
            ncells,
            fdim,
            nfaces,
            boundaries,
            cartesian: alpha == 0,
            volume_x,
            area_x,
            area: [dx[1] * dx[2], dx[0] * dx[2], dx[0] * dx[1]],
            cell_div: [InvariantDivisor::new(n[0]), InvariantDivisor::new(n[1])],
            face_div: fdim.map(|d| [InvariantDivisor::new(d[0]), InvariantDivisor::new(d[1])]),
        })
    }

    /// Number of cells.
    pub fn num_cells(&self) -> usize {
        self.ncells
    }

    /// Cells per axis.
    pub fn cells(&self) -> [usize; 3] {
        self.n
    }

    /// Cell spacing.
    pub fn spacing(&self) -> [f64; 3] {
        self.dx
    }

    /// Cell coordinates of cell index `c`.
    #[inline]
    pub fn coords(&self, c: usize) -> [usize; 3] {
        let (r, i) = self.cell_div[0].div_rem(c);
        let (k, j) = self.cell_div[1].div_rem(r);
        [i, j, k]
    }

    /// Cell index of coordinates.
    #[inline]
    pub fn index(&self, ijk: [usize; 3]) -> usize {
        ijk[0] + self.n[0] * (ijk[1] + self.n[1] * ijk[2])
    }

    /// Centre of cell `c`.
    pub fn center(&self, c: usize) -> [f64; 3] {
        let ijk = self.coords(c);
        [0, 1, 2].map(|a| self.lower[a] + (ijk[a] as f64 + 0.5) * self.dx[a])
    }

    /// Volume of cell `c`.
    #[inline]
    pub fn volume(&self, c: usize) -> f64 {
        if self.cartesian {
            self.volume_x[0]
        } else {
            self.volume_x[c % self.n[0]]
        }
    }

    /// Index of the face normal to `axis` whose coordinates are `ijk` (ijk[axis] in 0..=n).
    #[inline]
    pub(crate) fn face(&self, axis: usize, ijk: [usize; 3]) -> usize {
        let d = &self.fdim[axis];
        ijk[0] + d[0] * (ijk[1] + d[1] * ijk[2])
    }

    /// Index distance between the faces normal to `axis` on either side of a cell.
    #[inline]
    pub(crate) fn face_stride(&self, axis: usize) -> usize {
        let d = &self.fdim[axis];
        [1, d[0], d[0] * d[1]][axis]
    }

    /// Face coordinates of face `f` normal to `axis`.
    #[inline]
    pub(crate) fn face_coords(&self, axis: usize, f: usize) -> [usize; 3] {
        let (r, i) = self.face_div[axis][0].div_rem(f);
        let (k, j) = self.face_div[axis][1].div_rem(r);
        [i, j, k]
    }

    /// Area of the face normal to `axis` at face coordinates `ijk`.
    #[inline]
    pub(crate) fn face_area(&self, axis: usize, ijk: [usize; 3]) -> f64 {
        if axis == 0 {
            self.area_x[ijk[0]]
        } else {
            self.area[axis]
        }
    }

    /// The two cells beside face `ijk` normal to `axis` (None outside the domain).
    #[inline]
    pub(crate) fn face_cells(
        &self,
        axis: usize,
        ijk: [usize; 3],
    ) -> (Option<usize>, Option<usize>) {
        let t = ijk[axis];
        // The linear cell index of `ijk` (one layer past the grid when t == n).
        let c = ijk[0] + self.n[0] * (ijk[1] + self.n[1] * ijk[2]);
        let left = if t == 0 {
            None
        } else {
            Some(c - self.stride[axis])
        };
        let right = if t == self.n[axis] { None } else { Some(c) };
        (left, right)
    }

    /// Boundary kind on the lower (upper = false) or upper side of `axis`.
    #[inline]
    pub(crate) fn boundary(&self, axis: usize, upper: bool) -> BoundaryKind {
        self.boundaries.side(axis, upper)
    }
}

#[cfg(test)]
mod tests {
    use super::InvariantDivisor;

    #[test]
    fn invariant_division_is_exact() {
        let divisors = [
            1usize,
            2,
            3,
            7,
            64,
            65,
            100,
            129,
            1000,
            4097,
            65_536,
            1 << 20,
            999_983,
        ];
        let mut numerators: Vec<usize> = (0..5000).collect();
        numerators.extend([
            u32::MAX as usize,
            u32::MAX as usize - 1,
            1 << 31,
            (1 << 31) - 1,
        ]);
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            numerators.push((x >> 32) as usize);
        }
        for &d in &divisors {
            let fd = InvariantDivisor::new(d);
            for &n in &numerators {
                assert_eq!(fd.div_rem(n), (n / d, n % d), "{n} / {d}");
            }
            for m in [d - 1, d, d + 1, 2 * d - 1, 2 * d] {
                assert_eq!(fd.div_rem(m), (m / d, m % d));
            }
        }
    }
}
