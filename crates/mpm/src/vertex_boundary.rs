//! Vertex boundary conditions for point and plate bodies: fixed vertices, symmetry planes
//! and walls (normal component zero), and for plates clamped edges (u = r = 0), simply
//! supported edges (u = 0) and symmetry of the rotation rate (its component along the
//! plane's normal is zero, so a plate crossing the plane stays symmetric: METHOD 6).

use grid::Grid;

use crate::error::MpmError;
use crate::tensor3::Vec3;

/// What a domain face does to the vertex velocities on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FaceCondition {
    /// Nothing (points may leave: an error is reported when they do).
    #[default]
    Free,
    /// Symmetry plane or slip wall: the normal velocity (and the normal component of a
    /// plate's rotation rate) is zero.
    Symmetry,
    /// No-slip: every velocity component zero (and a plate's rotation rate too).
    Fixed,
}

/// Conditions on the six faces of the grid box, `[x, y, z]` lower and upper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DomainFaces {
    /// Faces at the lower bound of each axis.
    pub lower: [FaceCondition; 3],
    /// Faces at the upper bound of each axis.
    pub upper: [FaceCondition; 3],
}

impl DomainFaces {
    /// Every face free.
    pub fn free() -> DomainFaces {
        DomainFaces::default()
    }

    /// Every face a symmetry plane / slip wall.
    pub fn all_symmetry() -> DomainFaces {
        DomainFaces {
            lower: [FaceCondition::Symmetry; 3],
            upper: [FaceCondition::Symmetry; 3],
        }
    }

    /// Symmetry faces on the inactive (one-cell) axes of the grid, so that a 1D or 2D
    /// problem stays uniaxial-strain or plane-strain; the others as given.
    pub fn with_inactive_axes_symmetric(mut self, grid: &Grid) -> DomainFaces {
        for (a, active) in grid.active_axes().iter().enumerate() {
            if !active {
                self.lower[a] = FaceCondition::Symmetry;
                self.upper[a] = FaceCondition::Symmetry;
            }
        }
        self
    }
}

impl From<&grid::Boundaries> for DomainFaces {
    /// The grid's face kinds as seen by the points: symmetry planes and slip walls hold the
    /// normal velocity at zero, outflow faces leave the points free.
    fn from(b: &grid::Boundaries) -> DomainFaces {
        let map = |k: grid::BoundaryKind| {
            if k.is_reflective() {
                FaceCondition::Symmetry
            } else {
                FaceCondition::Free
            }
        };
        DomainFaces {
            lower: b.lower.map(map),
            upper: b.upper.map(map),
        }
    }
}

/// Per-vertex constraints: for each constrained vertex, a bit mask of velocity components
/// and one of rotation-rate components held at zero.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct VertexConstraints {
    entries: Vec<(usize, u8, u8)>,
    count: usize,
    /// Grid faces that are symmetry planes, `[axis][lower, upper]`: GIMP mirrors a point's
    /// support across them.
    mirror: [[bool; 2]; 3],
}

fn mask(c: [bool; 3]) -> u8 {
    (c[0] as u8) | ((c[1] as u8) << 1) | ((c[2] as u8) << 2)
}

impl VertexConstraints {
    /// No constraints on a grid of `vertex_count` vertices.
    pub fn none(vertex_count: usize) -> VertexConstraints {
        VertexConstraints {
            entries: Vec::new(),
            count: vertex_count,
            mirror: [[false; 2]; 3],
        }
    }

    /// The constraints of the domain faces of `grid`.
    pub fn from_faces(grid: &Grid, faces: &DomainFaces) -> VertexConstraints {
        let nv = grid.vertices();
        let mut c = VertexConstraints::none(grid.num_vertices());
        for a in 0..3 {
            c.mirror[a] = [
                faces.lower[a] == FaceCondition::Symmetry,
                faces.upper[a] == FaceCondition::Symmetry,
            ];
        }
        for k in 0..nv[2] {
            for j in 0..nv[1] {
                for i in 0..nv[0] {
                    let ijk = [i, j, k];
                    let (mut mu, mut mr) = (0u8, 0u8);
                    for a in 0..3 {
                        let cond = if ijk[a] == 0 {
                            faces.lower[a]
                        } else if ijk[a] == nv[a] - 1 {
                            faces.upper[a]
                        } else {
                            FaceCondition::Free
                        };
                        match cond {
                            FaceCondition::Free => {}
                            FaceCondition::Symmetry => {
                                mu |= 1 << a;
                                mr |= 1 << a;
                            }
                            FaceCondition::Fixed => {
                                mu |= 7;
                                mr |= 7;
                            }
                        }
                    }
                    if mu != 0 || mr != 0 {
                        c.entries.push((i + nv[0] * (j + nv[1] * k), mu, mr));
                    }
                }
            }
        }
        c
    }

    fn add(&mut self, v: usize, mu: u8, mr: u8) -> Result<(), MpmError> {
        if v >= self.count {
            return Err(MpmError::VertexIndex {
                index: v,
                count: self.count,
            });
        }
        match self.entries.binary_search_by_key(&v, |e| e.0) {
            Ok(i) => {
                self.entries[i].1 |= mu;
                self.entries[i].2 |= mr;
            }
            Err(i) => self.entries.insert(i, (v, mu, mr)),
        }
        Ok(())
    }

    /// Holds the chosen velocity components of vertex `v` at zero.
    pub fn fix_velocity(&mut self, v: usize, components: [bool; 3]) -> Result<(), MpmError> {
        self.add(v, mask(components), 0)
    }

    /// Holds the chosen rotation-rate components of vertex `v` at zero (plates).
    pub fn fix_rotation(&mut self, v: usize, components: [bool; 3]) -> Result<(), MpmError> {
        self.add(v, 0, mask(components))
    }

    /// Clamped plate edge vertex: `u = r = 0`.
    pub fn clamp(&mut self, v: usize) -> Result<(), MpmError> {
        self.add(v, 7, 7)
    }

    /// Simply supported plate edge vertex: `u = 0`, rotation free.
    pub fn simply_support(&mut self, v: usize) -> Result<(), MpmError> {
        self.add(v, 7, 0)
    }

    /// Hard simple support on an edge running along `axis`: `u = 0` and the rotation-rate
    /// component along the edge zero (the supported edge stays straight, so the normal
    /// cannot turn about the plate's normal-edge plane: `dw/ds = 0` along the edge). This is
    /// the support of Navier's and Mindlin's closed-form solutions; [`Self::simply_support`]
    /// is the soft one.
    pub fn simply_support_edge(&mut self, v: usize, axis: usize) -> Result<(), MpmError> {
        self.add(v, 7, 1u8 << axis.min(2))
    }

    /// Vertex on a symmetry plane of normal `axis`: `u_axis = r_axis = 0`.
    pub fn symmetry(&mut self, v: usize, axis: usize) -> Result<(), MpmError> {
        let m = 1u8 << axis.min(2);
        self.add(v, m, m)
    }

    /// Zeroes the constrained velocity components.
    pub fn apply_velocity(&self, u: &mut [Vec3]) {
        for &(v, m, _) in &self.entries {
            for (a, c) in u[v].iter_mut().enumerate() {
                if m & (1 << a) != 0 {
                    *c = 0.0;
                }
            }
        }
    }

    /// Zeroes the constrained rotation-rate components.
    pub fn apply_rotation(&self, r: &mut [Vec3]) {
        for &(v, _, m) in &self.entries {
            for (a, c) in r[v].iter_mut().enumerate() {
                if m & (1 << a) != 0 {
                    *c = 0.0;
                }
            }
        }
    }

    /// Declares the grid face of `axis` (`upper` or lower) a symmetry plane: its vertices
    /// keep a zero normal velocity (and rotation-rate) component, and GIMP mirrors a
    /// point's support across it ([`crate::shape_functions::for_each_gimp_mirrored`]).
    ///
    /// # Errors
    /// [`MpmError::OutOfRange`] for an axis above 2 or a grid with another vertex count.
    pub fn set_symmetry_face(
        &mut self,
        grid: &Grid,
        axis: usize,
        upper: bool,
    ) -> Result<(), MpmError> {
        if axis > 2 || grid.num_vertices() != self.count {
            return Err(MpmError::OutOfRange {
                what: "symmetry face axis (or grid)",
                value: axis as f64,
                range: "0, 1 or 2 on the grid of the constraints",
            });
        }
        let nv = grid.vertices();
        let layer = if upper { nv[axis] - 1 } else { 0 };
        for k in 0..nv[2] {
            for j in 0..nv[1] {
                for i in 0..nv[0] {
                    if [i, j, k][axis] == layer {
                        self.symmetry(i + nv[0] * (j + nv[1] * k), axis)?;
                    }
                }
            }
        }
        self.mirror[axis][upper as usize] = true;
        Ok(())
    }

    /// The grid faces that are symmetry planes, `[axis][lower, upper]` (from
    /// [`Self::from_faces`] or [`Self::set_symmetry_face`]).
    pub fn symmetry_faces(&self) -> [[bool; 2]; 3] {
        self.mirror
    }

    /// Number of grid vertices the constraints were built for.
    pub fn vertex_count(&self) -> usize {
        self.count
    }

    /// The constrained vertices, each once, in increasing order.
    pub fn vertices(&self) -> impl Iterator<Item = usize> + '_ {
        self.entries.iter().map(|e| e.0)
    }

    /// Number of constrained vertices.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether nothing is constrained.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_and_explicit_constraints_combine() {
        let g = Grid::new([0.0; 3], [1.0; 3], [2, 2, 1]).unwrap();
        let faces = DomainFaces {
            lower: [
                FaceCondition::Symmetry,
                FaceCondition::Free,
                FaceCondition::Free,
            ],
            upper: [
                FaceCondition::Free,
                FaceCondition::Fixed,
                FaceCondition::Free,
            ],
        };
        let mut c = VertexConstraints::from_faces(&g, &faces);
        c.fix_velocity(4, [false, false, true]).unwrap(); // centre vertex of layer 0
        let mut u = vec![[1.0; 3]; g.num_vertices()];
        c.apply_velocity(&mut u);
        assert_eq!(u[0], [0.0, 1.0, 1.0]); // x = 0 symmetry
        assert_eq!(u[4], [1.0, 1.0, 0.0]);
        assert_eq!(u[6], [0.0; 3]); // (0, 2, 0): symmetry and fixed
        assert_eq!(u[7], [0.0; 3]);
        assert!(c.fix_velocity(99, [true; 3]).is_err());
    }

    #[test]
    fn grid_boundaries_map_to_point_conditions() {
        let mut b = grid::Boundaries::uniform(grid::BoundaryKind::Outflow);
        b.lower[0] = grid::BoundaryKind::Symmetry;
        b.upper[2] = grid::BoundaryKind::Wall;
        let f = DomainFaces::from(&b);
        assert_eq!(
            f.lower,
            [
                FaceCondition::Symmetry,
                FaceCondition::Free,
                FaceCondition::Free
            ]
        );
        assert_eq!(
            f.upper,
            [
                FaceCondition::Free,
                FaceCondition::Free,
                FaceCondition::Symmetry
            ]
        );
    }
}
