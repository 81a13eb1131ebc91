//! The coupling interface: Lagrangian materials (solids, plates) as cell-level materials of the
//! Eulerian step.
//!
//! The coupling layer gathers its points to the grid (METHOD step 1) and fills, per cell, the
//! material's mass, volume (at the pressure `pressure` of its points), momentum and the stress
//! acceleration of step 3 (`-div(theta (sigma + p I))/rho`, computed on its own vertices and
//! averaged to cells). [`crate::IceSolver::step`] then treats the material like any other in the
//! equilibration (its volume answers the cell pressure through `bulk_modulus`), in the face
//! volume fluxes (the solid displaces fluid), in the pressure force and in the momentum
//! exchange, and writes back what step 5 needs: the per-cell change of the material's velocity
//! over the step (`velocity_change`) and of its volume (`volume_change`, eq. 4). The
//! Lagrangian material is not advected by the Eulerian step: its points move it. A coupling
//! that moves its points within the step calls [`crate::IceSolver::step_to_advection`], moves
//! them, sets `face_volume_flux` from their motion, then [`crate::IceSolver::finish_step`].

use crate::error::IceError;

/// One Lagrangian material as seen by the Eulerian step. Arrays are per cell, in the grid's
/// cell order `i + nx (j + ny k)`.
#[derive(Debug, Clone, PartialEq)]
pub struct LagrangianMaterial {
    /// Name, used in error messages.
    pub name: String,
    /// Bulk modulus of the material (Pa) for its volume response in the equilibration;
    /// `f64::INFINITY` for a rigid body.
    pub bulk_modulus: f64,
    /// Input: mass in each cell (kg).
    pub mass: Vec<f64>,
    /// Input: volume in each cell (m^3) at the material's own pressure `pressure`.
    pub volume: Vec<f64>,
    /// Input: pressure of the material in each cell (Pa, `-tr(sigma)/3` of its points).
    pub pressure: Vec<f64>,
    /// Input: momentum in each cell (kg m/s).
    pub momentum: Vec<[f64; 3]>,
    /// Input: stress acceleration in each cell (m/s^2), METHOD step 3.
    pub stress_acceleration: Vec<[f64; 3]>,
    /// Output: change of the material's cell velocity over the step (pressure force, stress
    /// acceleration, gravity and exchange), METHOD steps 4-5.
    pub velocity_change: Vec<[f64; 3]>,
    /// Output: change of the material's volume in each cell over the step
    /// (`-V theta kappa Dp`, eq. 4), m^3.
    pub volume_change: Vec<f64>,
    /// Optional input: per axis, the volume of this material (m^3) that crosses each face in
    /// the +axis direction during the step, as its points move. Faces normal to axis `a` are
    /// indexed `i + d0 (j + d1 k)` with `(d0, d1, d2)` the cell counts plus one along `a`
    /// (inactive axes: empty). Empty vectors: not given. When given, the fluids crossing a face
    /// share only the part of it the material does not occupy, so that the fluids' cell
    /// volumes follow this material's moving volume exactly (without it, donor-cell fluxes
    /// smear the fluid across the material's edge and trace fluid is trapped in its cells).
    pub face_volume_flux: [Vec<f64>; 3],
    /// Optional input: per axis, the faces (indexed as in `face_volume_flux`) that this
    /// material closes as a thin wall (a plate whose mid-surface crosses the segment between
    /// the two cell centres). Every material crosses such a face only at this material's
    /// normal velocity there (the mass-weighted mean of its cell velocities on the two
    /// sides, plus gravity over the step), and the pressure change does not drive flow
    /// through it: fluid does not leak through the wall, while the pressure on its two sides
    /// still loads it through the face pressures. Empty: no wall faces.
    pub wall_faces: [Vec<usize>; 3],
    /// Optional input, with [`crate::MomentumExchange::Infinite`] only: per cell, the unit
    /// normal of this material's surface where the fluids slip past it freely (the inviscid
    /// wall condition: only the velocity component along the normal is shared with the
    /// cell's other materials, [`crate::momentum_exchange`]); a zero vector where the
    /// material is locked to the others in every component (inside a body, where no
    /// surface crosses the cell). Empty: locked everywhere (the seed's exchange).
    pub slip_normal: Vec<[f64; 3]>,
}

impl LagrangianMaterial {
    /// An empty material on `num_cells` cells.
    pub fn new(name: impl Into<String>, bulk_modulus: f64, num_cells: usize) -> Self {
        LagrangianMaterial {
            name: name.into(),
            bulk_modulus,
            mass: vec![0.0; num_cells],
            volume: vec![0.0; num_cells],
            pressure: vec![0.0; num_cells],
            momentum: vec![[0.0; 3]; num_cells],
            stress_acceleration: vec![[0.0; 3]; num_cells],
            velocity_change: vec![[0.0; 3]; num_cells],
            volume_change: vec![0.0; num_cells],
            face_volume_flux: Default::default(),
            wall_faces: Default::default(),
            slip_normal: Vec::new(),
        }
    }

    /// Compressibility `1/K` (0 for rigid).
    pub fn compressibility(&self) -> f64 {
        if self.bulk_modulus.is_infinite() {
            0.0
        } else {
            1.0 / self.bulk_modulus
        }
    }

    pub(crate) fn validate(&self, num_cells: usize, num_faces: [usize; 3]) -> Result<(), IceError> {
        let err = |what: String| {
            Err(IceError::Coupling {
                material: self.name.clone(),
                what,
            })
        };
        if !(self.bulk_modulus > 0.0) {
            return err(format!(
                "bulk modulus must be > 0 (got {})",
                self.bulk_modulus
            ));
        }
        let lens = [
            ("mass", self.mass.len()),
            ("volume", self.volume.len()),
            ("pressure", self.pressure.len()),
            ("momentum", self.momentum.len()),
            ("stress_acceleration", self.stress_acceleration.len()),
            ("velocity_change", self.velocity_change.len()),
            ("volume_change", self.volume_change.len()),
        ];
        for (what, n) in lens {
            if n != num_cells {
                return err(format!(
                    "{what} has {n} entries, the grid has {num_cells} cells"
                ));
            }
        }
        let given = self.face_volume_flux.iter().any(|f| !f.is_empty());
        for (a, f) in self.face_volume_flux.iter().enumerate() {
            if given && f.len() != num_faces[a] {
                return err(format!(
                    "face_volume_flux along axis {a} has {} entries, the grid has {} faces",
                    f.len(),
                    num_faces[a]
                ));
            }
            if let Some(x) = f.iter().find(|x| !x.is_finite()) {
                return err(format!("face_volume_flux along axis {a} holds {x}"));
            }
        }
        for (a, f) in self.wall_faces.iter().enumerate() {
            if let Some(x) = f.iter().find(|&&x| x >= num_faces[a]) {
                return err(format!(
                    "wall face {x} along axis {a} is not one of the grid's {} faces",
                    num_faces[a]
                ));
            }
        }
        if !self.slip_normal.is_empty() {
            if self.slip_normal.len() != num_cells {
                return err(format!(
                    "slip_normal has {} entries, the grid has {num_cells} cells",
                    self.slip_normal.len()
                ));
            }
            for (c, n) in self.slip_normal.iter().enumerate() {
                // |n|^2 within 2e-9 of 1 is |n| within 1e-9 of 1 (no square root per cell)
                let len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
                if !(len2.is_finite() && (len2 == 0.0 || (len2 - 1.0).abs() < 2e-9)) {
                    return err(format!(
                        "cell {c}: slip normal {n:?} must be a unit vector or zero"
                    ));
                }
            }
        }
        for c in 0..num_cells {
            let (m, v) = (self.mass[c], self.volume[c]);
            if !(m >= 0.0 && v >= 0.0 && m.is_finite() && v.is_finite()) || ((m > 0.0) != (v > 0.0))
            {
                return err(format!(
                    "cell {c}: mass {m} and volume {v} must be finite, >= 0, and both zero or both positive"
                ));
            }
        }
        Ok(())
    }
}
