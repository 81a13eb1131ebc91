//! Per-body fields at the grid vertices (one set per body, METHOD section 2: separate
//! bodies keep their own vertex velocity fields so that an exchange can act between them).

use crate::parallel_deposit::Accumulator;
use crate::shape_functions::VertexMassRule;
use crate::tensor3::Vec3;

/// What a body's points deposit at one vertex (METHOD step 1 and 3).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VertexSums {
    /// `sum m_p S_pv`.
    pub mass: f64,
    /// `sum m_p S0_pv` (nearest vertex), used to divide the force when asked for.
    pub nearest_mass: f64,
    /// `sum V_p S_pv`.
    pub volume: f64,
    /// `sum m_p u_p S_pv`.
    pub momentum: Vec3,
    /// `-sum V_p (sigma_p + p_p I) . grad S_pv`.
    pub internal_force: Vec3,
}

impl VertexSums {
    /// The mass the vertex's internal force is divided by under `rule`: the nearest-vertex
    /// (S0) mass where the rule asks for it and the vertex has one, else the S1 mass.
    #[inline]
    pub fn force_mass(&self, rule: VertexMassRule) -> f64 {
        if rule == VertexMassRule::NearestVertex && self.nearest_mass > 0.0 {
            self.nearest_mass
        } else {
            self.mass
        }
    }
}

impl Accumulator for VertexSums {
    #[inline]
    fn accumulate(&mut self, o: &Self) {
        self.mass += o.mass;
        self.nearest_mass += o.nearest_mass;
        self.volume += o.volume;
        for a in 0..3 {
            self.momentum[a] += o.momentum[a];
            self.internal_force[a] += o.internal_force[a];
        }
    }
}

/// One body's vertex fields.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VertexField {
    /// The deposited sums.
    pub sums: Vec<VertexSums>,
    /// External force per vertex (fluid, contact, loads): cleared by each deposit, added to
    /// by the caller before the vertex update.
    pub external_force: Vec<Vec3>,
    /// Velocity `momentum / mass` after the deposit (with boundary conditions).
    pub velocity: Vec<Vec3>,
    /// End-of-step ("Lagrangian") velocity `u^L_v` after the update (with boundary
    /// conditions), the one interpolated back to the points.
    pub velocity_new: Vec<Vec3>,
}

impl VertexField {
    /// Zeroed fields for `n` vertices.
    pub fn new(n: usize) -> VertexField {
        VertexField {
            sums: vec![VertexSums::default(); n],
            external_force: vec![[0.0; 3]; n],
            velocity: vec![[0.0; 3]; n],
            velocity_new: vec![[0.0; 3]; n],
        }
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.sums.len()
    }

    /// Whether the field has no vertices.
    pub fn is_empty(&self) -> bool {
        self.sums.is_empty()
    }

    /// Total vertex mass.
    pub fn total_mass(&self) -> f64 {
        self.sums.iter().map(|s| s.mass).sum()
    }

    /// Total vertex momentum `sum m_v u_v` (before the update).
    pub fn total_momentum(&self) -> Vec3 {
        let mut p = [0.0; 3];
        for s in &self.sums {
            for a in 0..3 {
                p[a] += s.momentum[a];
            }
        }
        p
    }
}
