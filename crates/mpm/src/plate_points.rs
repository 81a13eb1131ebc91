//! Plate points in structure-of-arrays form (METHOD section 2 and 5b): mass, mid-surface
//! area, thickness, position, velocity, unit normal, rotation rate (perpendicular to the
//! normal), and per layer the stress and history; the layers' positions through the
//! thickness and their quadrature weights (Gauss or Lobatto placement).

use crate::error::MpmError;
use crate::material_response::PointHistory;
use crate::tensor3::{Sym3, Vec3, dot, norm};

/// Where the layers sit through the thickness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LayerPlacement {
    /// Gauss-Legendre points (exact for polynomials of degree `2L - 1` in z; no layer on
    /// the surfaces).
    #[default]
    Gauss,
    /// Gauss-Lobatto points (layers on both surfaces, where plasticity and failure start;
    /// exact to degree `2L - 3`).
    Lobatto,
}

/// Layer positions `z_l / h` in `[-1/2, 1/2]` and weights `w_l / h` (summing to one).
#[derive(Debug, Clone, PartialEq)]
pub struct Layers {
    /// `z_l / h`.
    pub position: Vec<f64>,
    /// `w_l / h`.
    pub weight: Vec<f64>,
}

impl Layers {
    /// `count` layers with the given placement.
    ///
    /// # Errors
    /// [`MpmError::TooFewLayers`] / [`MpmError::TooManyLayers`] outside 1..=7 (Gauss) or
    /// 2..=7 (Lobatto).
    pub fn new(placement: LayerPlacement, count: usize) -> Result<Layers, MpmError> {
        // nodes and weights on [-1, 1]
        let (x, w): (Vec<f64>, Vec<f64>) = match placement {
            LayerPlacement::Gauss => {
                let t: &[(f64, f64)] = match count {
                    1 => &[(0.0, 2.0)],
                    2 => &[
                        (-0.577_350_269_189_625_8, 1.0),
                        (0.577_350_269_189_625_8, 1.0),
                    ],
                    3 => &[
                        (-0.774_596_669_241_483_4, 5.0 / 9.0),
                        (0.0, 8.0 / 9.0),
                        (0.774_596_669_241_483_4, 5.0 / 9.0),
                    ],
                    4 => &[
                        (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
                        (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
                        (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
                        (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
                    ],
                    5 => &[
                        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
                        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
                        (0.0, 0.568_888_888_888_888_9),
                        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
                        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
                    ],
                    6 => &[
                        (-0.932_469_514_203_152, 0.171_324_492_379_170_3),
                        (-0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
                        (-0.238_619_186_083_196_9, 0.467_913_934_572_691),
                        (0.238_619_186_083_196_9, 0.467_913_934_572_691),
                        (0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
                        (0.932_469_514_203_152, 0.171_324_492_379_170_3),
                    ],
                    7 => &[
                        (-0.949_107_912_342_758_5, 0.129_484_966_168_869_7),
                        (-0.741_531_185_599_394_4, 0.279_705_391_489_276_7),
                        (-0.405_845_151_377_397_2, 0.381_830_050_505_118_9),
                        (0.0, 0.417_959_183_673_469_4),
                        (0.405_845_151_377_397_2, 0.381_830_050_505_118_9),
                        (0.741_531_185_599_394_4, 0.279_705_391_489_276_7),
                        (0.949_107_912_342_758_5, 0.129_484_966_168_869_7),
                    ],
                    0 => {
                        return Err(MpmError::TooFewLayers {
                            placement: "Gauss",
                            min: 1,
                            found: 0,
                        });
                    }
                    _ => {
                        return Err(MpmError::TooManyLayers {
                            placement: "Gauss",
                            max: 7,
                            found: count,
                        });
                    }
                };
                t.iter().copied().unzip()
            }
            LayerPlacement::Lobatto => {
                let s5 = 5f64.sqrt();
                let t: Vec<(f64, f64)> = match count {
                    2 => vec![(-1.0, 1.0), (1.0, 1.0)],
                    3 => vec![(-1.0, 1.0 / 3.0), (0.0, 4.0 / 3.0), (1.0, 1.0 / 3.0)],
                    4 => vec![
                        (-1.0, 1.0 / 6.0),
                        (-1.0 / s5, 5.0 / 6.0),
                        (1.0 / s5, 5.0 / 6.0),
                        (1.0, 1.0 / 6.0),
                    ],
                    5 => {
                        let a = (3.0f64 / 7.0).sqrt();
                        vec![
                            (-1.0, 0.1),
                            (-a, 49.0 / 90.0),
                            (0.0, 32.0 / 45.0),
                            (a, 49.0 / 90.0),
                            (1.0, 0.1),
                        ]
                    }
                    6 => {
                        let s7 = 7f64.sqrt();
                        let a = (1.0 / 3.0 - 2.0 * s7 / 21.0).sqrt();
                        let b = (1.0 / 3.0 + 2.0 * s7 / 21.0).sqrt();
                        let wa = (14.0 + s7) / 30.0;
                        let wb = (14.0 - s7) / 30.0;
                        vec![
                            (-1.0, 1.0 / 15.0),
                            (-b, wb),
                            (-a, wa),
                            (a, wa),
                            (b, wb),
                            (1.0, 1.0 / 15.0),
                        ]
                    }
                    7 => {
                        let s = (5.0f64 / 3.0).sqrt();
                        let a = (5.0 / 11.0 - 2.0 / 11.0 * s).sqrt();
                        let b = (5.0 / 11.0 + 2.0 / 11.0 * s).sqrt();
                        let s15 = 15f64.sqrt();
                        let wa = (124.0 + 7.0 * s15) / 350.0;
                        let wb = (124.0 - 7.0 * s15) / 350.0;
                        vec![
                            (-1.0, 1.0 / 21.0),
                            (-b, wb),
                            (-a, wa),
                            (0.0, 256.0 / 525.0),
                            (a, wa),
                            (b, wb),
                            (1.0, 1.0 / 21.0),
                        ]
                    }
                    0 | 1 => {
                        return Err(MpmError::TooFewLayers {
                            placement: "Lobatto",
                            min: 2,
                            found: count,
                        });
                    }
                    _ => {
                        return Err(MpmError::TooManyLayers {
                            placement: "Lobatto",
                            max: 7,
                            found: count,
                        });
                    }
                };
                t.into_iter().unzip()
            }
        };
        Ok(Layers {
            position: x.iter().map(|x| 0.5 * x).collect(),
            weight: w.iter().map(|w| 0.5 * w).collect(),
        })
    }

    /// Number of layers.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are no layers.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// The points of one plate.
#[derive(Debug, PartialEq)]
pub struct PlatePoints {
    /// Through-thickness layers (shared by every point of the plate).
    pub layers: Layers,
    /// Mass `m_p`.
    pub mass: Vec<f64>,
    /// Mid-surface area `A_p`.
    pub area: Vec<f64>,
    /// Thickness `h_p`.
    pub thickness: Vec<f64>,
    /// Mid-surface position `x_p`.
    pub position: Vec<Vec3>,
    /// Mid-surface velocity `u_p`.
    pub velocity: Vec<Vec3>,
    /// Unit normal `n_p`.
    pub normal: Vec<Vec3>,
    /// Rotation rate `r_p = dn/dt`, perpendicular to `n_p`.
    pub rotation_rate: Vec<Vec3>,
    /// Layer stresses, point-major: `stress[p * L + l]`.
    pub stress: Vec<Sym3>,
    /// Layer histories, point-major.
    pub history: Vec<PointHistory>,
    /// Set when every layer of the point has failed: it then carries no load, and its
    /// neighbours separate freely (a crack opens).
    pub failed: Vec<bool>,
    /// Stress power integrated over the step (strain energy plus dissipation).
    pub internal_energy: Vec<f64>,
}

/// Field by field, so that `clone_from` reuses the arrays' memory (a retried step's
/// snapshot is taken every step).
impl Clone for PlatePoints {
    fn clone(&self) -> Self {
        PlatePoints {
            layers: self.layers.clone(),
            mass: self.mass.clone(),
            area: self.area.clone(),
            thickness: self.thickness.clone(),
            position: self.position.clone(),
            velocity: self.velocity.clone(),
            normal: self.normal.clone(),
            rotation_rate: self.rotation_rate.clone(),
            stress: self.stress.clone(),
            history: self.history.clone(),
            failed: self.failed.clone(),
            internal_energy: self.internal_energy.clone(),
        }
    }

    fn clone_from(&mut self, o: &Self) {
        self.layers.clone_from(&o.layers);
        self.mass.clone_from(&o.mass);
        self.area.clone_from(&o.area);
        self.thickness.clone_from(&o.thickness);
        self.position.clone_from(&o.position);
        self.velocity.clone_from(&o.velocity);
        self.normal.clone_from(&o.normal);
        self.rotation_rate.clone_from(&o.rotation_rate);
        self.stress.clone_from(&o.stress);
        self.history.clone_from(&o.history);
        self.failed.clone_from(&o.failed);
        self.internal_energy.clone_from(&o.internal_energy);
    }
}

impl PlatePoints {
    /// No points, with the given layers.
    pub fn new(layers: Layers) -> PlatePoints {
        PlatePoints {
            layers,
            mass: Vec::new(),
            area: Vec::new(),
            thickness: Vec::new(),
            position: Vec::new(),
            velocity: Vec::new(),
            normal: Vec::new(),
            rotation_rate: Vec::new(),
            stress: Vec::new(),
            history: Vec::new(),
            failed: Vec::new(),
            internal_energy: Vec::new(),
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.mass.len()
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.mass.is_empty()
    }

    /// Number of layers.
    pub fn num_layers(&self) -> usize {
        self.layers.len()
    }

    /// Adds a stress-free point of density `rho`, area `area`, thickness `h`, normal `n`
    /// (normalised here).
    ///
    /// # Errors
    /// [`MpmError::NonPositive`] for a bad density, area or thickness,
    /// [`MpmError::BadNormal`] for a zero or non-finite normal.
    pub fn push(
        &mut self,
        rho: f64,
        area: f64,
        h: f64,
        position: Vec3,
        velocity: Vec3,
        n: Vec3,
    ) -> Result<(), MpmError> {
        let point = self.len();
        for (what, value) in [("density", rho), ("area", area), ("thickness", h)] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(MpmError::NonPositive { what, point, value });
            }
        }
        let len = norm(n);
        if !(len > 0.0 && len.is_finite()) {
            return Err(MpmError::BadNormal { point, normal: n });
        }
        let n = [n[0] / len, n[1] / len, n[2] / len];
        self.mass.push(rho * area * h);
        self.area.push(area);
        self.thickness.push(h);
        self.position.push(position);
        self.velocity.push(velocity);
        self.normal.push(n);
        self.rotation_rate.push([0.0; 3]);
        for _ in 0..self.layers.len() {
            self.stress.push([0.0; 6]);
            self.history.push(PointHistory::default());
        }
        self.failed.push(false);
        self.internal_energy.push(0.0);
        Ok(())
    }

    /// Volume `A_p h_p` of point `p`.
    pub fn volume(&self, p: usize) -> f64 {
        self.area[p] * self.thickness[p]
    }

    /// Kinetic energy, translational plus rotational `m (h^2/12) |r|^2 / 2`.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|p| {
                let m = self.mass[p];
                let h = self.thickness[p];
                let u = self.velocity[p];
                let r = self.rotation_rate[p];
                0.5 * m * dot(u, u) + 0.5 * m * h * h / 12.0 * dot(r, r)
            })
            .sum()
    }

    /// Total momentum.
    pub fn momentum(&self) -> Vec3 {
        let mut s = [0.0; 3];
        for p in 0..self.len() {
            for a in 0..3 {
                s[a] += self.mass[p] * self.velocity[p][a];
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clone_from_copies_every_field() {
        let mut a = PlatePoints::new(Layers::new(LayerPlacement::Lobatto, 3).unwrap());
        for i in 0..3 {
            let x = i as f64;
            a.push(
                7800.0,
                1e-4,
                1e-3,
                [x, 0.0, 0.0],
                [0.0, x, 0.0],
                [0.0, 0.0, 1.0],
            )
            .unwrap();
        }
        a.failed[1] = true;
        let mut b = PlatePoints::new(Layers::new(LayerPlacement::Gauss, 5).unwrap());
        b.clone_from(&a);
        assert_eq!(a, b);
        assert_eq!(a, a.clone());
    }

    #[test]
    fn layer_rules_integrate_polynomials_through_the_thickness() {
        // integral of z^k over [-1/2, 1/2] = 0 (odd), 1 / (2^k (k+1)) (even)
        for (placement, counts) in [
            (LayerPlacement::Gauss, 1..=7usize),
            (LayerPlacement::Lobatto, 2..=7usize),
        ] {
            for count in counts {
                let l = Layers::new(placement, count).unwrap();
                let exact_degree = match placement {
                    LayerPlacement::Gauss => 2 * count - 1,
                    LayerPlacement::Lobatto => 2 * count - 3,
                };
                for k in 0..=exact_degree {
                    let q: f64 = l
                        .position
                        .iter()
                        .zip(&l.weight)
                        .map(|(z, w)| w * z.powi(k as i32))
                        .sum();
                    let exact = if k % 2 == 1 {
                        0.0
                    } else {
                        1.0 / (2f64.powi(k as i32) * (k as f64 + 1.0))
                    };
                    assert!(
                        (q - exact).abs() < 1e-14,
                        "{placement:?} {count} z^{k}: {q}"
                    );
                }
            }
        }
        assert!(Layers::new(LayerPlacement::Lobatto, 1).is_err());
        assert!(Layers::new(LayerPlacement::Gauss, 8).is_err());
    }
}
