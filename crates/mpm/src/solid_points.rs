//! Solid material points in structure-of-arrays form: `{m, V, x, u, sigma, F, history}`
//! per point (METHOD section 2), plus the work done on each point (for energy balances).

use crate::error::MpmError;
use crate::material_response::PointHistory;
use crate::shape_functions::Lattice;
use crate::tensor3::{IDENTITY, Mat3, Sym3, Vec3};

/// The points of one solid body.
#[derive(Debug, Default, PartialEq)]
pub struct SolidPoints {
    /// Mass `m_p`.
    pub mass: Vec<f64>,
    /// Current volume `V_p`.
    pub volume: Vec<f64>,
    /// Position `x_p`.
    pub position: Vec<Vec3>,
    /// Velocity `u_p`.
    pub velocity: Vec<Vec3>,
    /// Cauchy stress (Voigt `[xx, yy, zz, yz, xz, xy]`).
    pub stress: Vec<Sym3>,
    /// Deformation gradient `F` (product of the step increments `I + dt L`).
    pub deformation_gradient: Vec<Mat3>,
    /// Plastic strain and failure state.
    pub history: Vec<PointHistory>,
    /// Internal (strain) energy stored or dissipated in the point, integrated from the
    /// stress power `V sigma : d`.
    pub internal_energy: Vec<f64>,
}

/// Field by field, so that `clone_from` reuses the arrays' memory (a retried step's
/// snapshot is taken every step).
impl Clone for SolidPoints {
    fn clone(&self) -> Self {
        SolidPoints {
            mass: self.mass.clone(),
            volume: self.volume.clone(),
            position: self.position.clone(),
            velocity: self.velocity.clone(),
            stress: self.stress.clone(),
            deformation_gradient: self.deformation_gradient.clone(),
            history: self.history.clone(),
            internal_energy: self.internal_energy.clone(),
        }
    }

    fn clone_from(&mut self, o: &Self) {
        self.mass.clone_from(&o.mass);
        self.volume.clone_from(&o.volume);
        self.position.clone_from(&o.position);
        self.velocity.clone_from(&o.velocity);
        self.stress.clone_from(&o.stress);
        self.deformation_gradient
            .clone_from(&o.deformation_gradient);
        self.history.clone_from(&o.history);
        self.internal_energy.clone_from(&o.internal_energy);
    }
}

impl SolidPoints {
    /// No points.
    pub fn new() -> SolidPoints {
        SolidPoints::default()
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.mass.len()
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.mass.is_empty()
    }

    /// Adds a stress-free point.
    ///
    /// # Errors
    /// [`MpmError::NonPositive`] unless mass and volume are positive and finite.
    pub fn push(
        &mut self,
        mass: f64,
        volume: f64,
        position: Vec3,
        velocity: Vec3,
    ) -> Result<(), MpmError> {
        let point = self.len();
        for (what, value) in [("mass", mass), ("volume", volume)] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(MpmError::NonPositive { what, point, value });
            }
        }
        self.mass.push(mass);
        self.volume.push(volume);
        self.position.push(position);
        self.velocity.push(velocity);
        self.stress.push([0.0; 6]);
        self.deformation_gradient.push(IDENTITY);
        self.history.push(PointHistory::default());
        self.internal_energy.push(0.0);
        Ok(())
    }

    /// Fills the box `[lower, upper]` with `per_cell` points per cell per axis of the grid
    /// lattice (points at the centres of the sub-cells), keeping those for which `inside`
    /// holds, with density `rho` and velocity `velocity(x)`.
    pub fn fill_box(
        lat: &Lattice,
        lower: Vec3,
        upper: Vec3,
        per_cell: [usize; 3],
        rho: f64,
        inside: impl Fn(Vec3) -> bool,
        velocity: impl Fn(Vec3) -> Vec3,
    ) -> Result<SolidPoints, MpmError> {
        let mut pts = SolidPoints::new();
        let d: Vec3 = std::array::from_fn(|a| lat.h[a] / per_cell[a] as f64);
        let n: [usize; 3] =
            std::array::from_fn(|a| ((upper[a] - lower[a]) / d[a]).round() as usize);
        let vol = d[0] * d[1] * d[2];
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let x = [
                        lower[0] + (i as f64 + 0.5) * d[0],
                        lower[1] + (j as f64 + 0.5) * d[1],
                        lower[2] + (k as f64 + 0.5) * d[2],
                    ];
                    if inside(x) {
                        pts.push(rho * vol, vol, x, velocity(x))?;
                    }
                }
            }
        }
        Ok(pts)
    }

    /// Total mass.
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// Total momentum `sum m u`.
    pub fn momentum(&self) -> Vec3 {
        let mut p = [0.0; 3];
        for (m, u) in self.mass.iter().zip(&self.velocity) {
            for a in 0..3 {
                p[a] += m * u[a];
            }
        }
        p
    }

    /// Kinetic energy `sum m |u|^2 / 2`.
    pub fn kinetic_energy(&self) -> f64 {
        self.mass
            .iter()
            .zip(&self.velocity)
            .map(|(m, u)| 0.5 * m * crate::tensor3::dot(*u, *u))
            .sum()
    }

    /// Total internal (strain) energy.
    pub fn strain_energy(&self) -> f64 {
        self.internal_energy.iter().sum()
    }

    /// Reorders the points by the flat index of their cell (stable), for memory locality of
    /// the transfers. Points outside the grid go last.
    ///
    /// A counting sort by cell (the order of a stable sort by cell), then the permutation
    /// applied in place, cycle by cycle, to every array at once: no array is reallocated
    /// (a large fresh allocation costs a page fault per page on its first write).
    pub fn sort_by_cell(&mut self, lat: &Lattice) {
        let n = self.len();
        let ncell = lat.cells[0] * lat.cells[1] * lat.cells[2];
        let cell: Vec<usize> = self
            .position
            .iter()
            .map(|x| lat.cell_of(*x).unwrap_or(ncell))
            .collect();
        if cell.is_sorted() {
            return;
        }
        // perm[i]: the point that goes to place i
        let mut next = vec![0usize; ncell + 2];
        for &c in &cell {
            next[c + 1] += 1;
        }
        for c in 0..=ncell {
            next[c + 1] += next[c];
        }
        let mut perm = vec![0usize; n];
        for (p, &c) in cell.iter().enumerate() {
            perm[next[c]] = p;
            next[c] += 1;
        }
        drop(cell);
        drop(next);
        let mut done = vec![false; n];
        for i in 0..n {
            if done[i] || perm[i] == i {
                continue;
            }
            // the cycle through i: each place takes the point of the next place
            let held = self.point_record(i);
            let mut j = i;
            loop {
                done[j] = true;
                let k = perm[j];
                if k == i {
                    self.set_point_record(j, held);
                    break;
                }
                let moved = self.point_record(k);
                self.set_point_record(j, moved);
                j = k;
            }
        }
    }

    /// Everything of point `p`.
    #[inline]
    fn point_record(&self, p: usize) -> PointRecord {
        PointRecord {
            mass: self.mass[p],
            volume: self.volume[p],
            position: self.position[p],
            velocity: self.velocity[p],
            stress: self.stress[p],
            deformation_gradient: self.deformation_gradient[p],
            history: self.history[p],
            internal_energy: self.internal_energy[p],
        }
    }

    /// Sets everything of point `p`.
    #[inline]
    fn set_point_record(&mut self, p: usize, r: PointRecord) {
        self.mass[p] = r.mass;
        self.volume[p] = r.volume;
        self.position[p] = r.position;
        self.velocity[p] = r.velocity;
        self.stress[p] = r.stress;
        self.deformation_gradient[p] = r.deformation_gradient;
        self.history[p] = r.history;
        self.internal_energy[p] = r.internal_energy;
    }
}

/// The data of one point (for moving points between places).
#[derive(Clone, Copy)]
struct PointRecord {
    mass: f64,
    volume: f64,
    position: Vec3,
    velocity: Vec3,
    stress: Sym3,
    deformation_gradient: Mat3,
    history: PointHistory,
    internal_energy: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clone_from_copies_every_field() {
        let mut a = SolidPoints::new();
        for i in 0..3 {
            let x = i as f64;
            a.push(1.0 + x, 1e-3, [x, 0.0, 0.0], [0.0, x, 0.0]).unwrap();
        }
        a.stress[2][0] = 5.0;
        a.internal_energy[1] = 2.0;
        let mut b = SolidPoints::new();
        b.clone_from(&a);
        assert_eq!(a, b);
        assert_eq!(a, a.clone());
    }
}
