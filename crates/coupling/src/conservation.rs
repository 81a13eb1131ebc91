//! Conservation bookkeeping of a run: total mass (exact: every transfer conserves it, so it
//! must stay constant to round-off), total momentum and total energy, each with the sources
//! that change it legitimately, each named: gravity's impulse and work (integrated step by
//! step) and the impulse of the domain boundaries on the Eulerian materials (the pressure
//! force on the domain faces, `-sum dt A p_f n`, as the Eulerian solver accumulates it). What
//! is left after the sources is reported as the imbalance in the run summary.
//!
//! What flows out through open (outflow) faces is a named sink: mass, momentum and energy
//! advected out, and the pressure work on the outside (`ice::BoundaryOutflow`), so the mass
//! balance `M - M0 + M_out` stays exact with open faces too.
//!
//! Internal energy of the Eulerian fluids: with the energy equation, the carried energy
//! (for a barotropic material in such a run it holds the `-p dV` work done on it, and its share
//! of the dissipated heat); without it (every fluid barotropic), the compression energy their
//! equations of state store, `sum m_k e_k(rho_k)` over cells and materials with
//! `e(rho) = int_{rho_ref}^{rho} p/r^2 dr` ([`constitutive::Eos::barotropic_energy`], measured
//! from each EOS's reference density and including the work against its reference pressure)
//! at the carried density `rho_k = m_k / V_k` ([`barotropic_fluid_energy`]).
//!
//! What is left of the energy after the named sources is reported as dissipated, not stored:
//! a barotropic fluid cannot hold the heat its shocks, its advection (mixing of states) and
//! the inelastic momentum exchange make, and the energy equation does not heat the fluid for
//! the exchange in cells holding Lagrangian material; physically it is `<= 0`. A positive
//! remainder is energy created, an error, and the summary shows it as such. (A negative
//! numerical error cannot be told apart from dissipation.)
//!
//! Not counted: the boundary impulse and outflow of non-Cartesian (1D curvilinear)
//! geometry, and the pressure work on open faces in barotropic runs (no energy equation).

/// The compression energy the barotropic Eulerian materials store (see
/// [`barotropic_fluid_energy`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BarotropicFluidEnergy {
    /// `sum m_k e_k(m_k / V_k)` over cells and barotropic materials (J).
    pub energy: f64,
    /// Entries (cell, material) left out because their carried density is outside the
    /// material's EOS range (or not finite); traces are left out without being counted.
    pub out_of_range: usize,
}

/// `sum m_k e_k(rho_k)` over the cells and the barotropic Eulerian materials of `ice`, with
/// `e` the stored specific energy of the material's EOS ([`constitutive::Eos::barotropic_energy`])
/// at the carried density `rho_k = m_k / V_k` (mass over carried volume, the density the
/// time-step limit uses). Fixed-order sum.
///
/// Left out: empty entries, traces (mass at most 1e-12 of the cell's largest Eulerian mass,
/// or carried volume at most 1e-6 of the cell: they carry nothing, and their round-off density
/// means nothing), and, counted in `out_of_range`, entries whose density the EOS rejects.
/// Thermal materials are skipped (their energy is the carried one). Never NaN, never panics.
pub fn barotropic_fluid_energy(ice: &ice::IceSolver) -> BarotropicFluidEnergy {
    let nm = ice.num_materials();
    let st = &ice.state;
    let lay = ice.layout();
    let mut out = BarotropicFluidEnergy::default();
    if !ice.materials().iter().any(|m| m.eos.is_barotropic()) {
        return out;
    }
    for c in 0..lay.num_cells() {
        let masses = &st.mass[c * nm..(c + 1) * nm];
        let m_cell = masses.iter().copied().fold(0.0, f64::max);
        let v_cell = lay.volume(c);
        for (k, &m) in masses.iter().enumerate() {
            let v = st.volume[c * nm + k];
            if m.is_nan() || m <= 1e-12 * m_cell || (v >= 0.0 && v <= 1e-6 * v_cell) {
                continue;
            }
            let eos = &ice.materials()[k].eos;
            match eos.barotropic_energy(m / v) {
                None => {}
                Some(Ok(e)) if (m * e).is_finite() => out.energy += m * e,
                Some(r) => {
                    out.out_of_range += 1;
                    tracing::debug!(
                        "stored energy of '{}' in cell {:?} left out: mass {m:e} kg, volume {v:e} m^3: {r:?}",
                        ice.materials()[k].name,
                        lay.coords(c)
                    );
                }
            }
        }
    }
    out
}

/// `sum_b block(b)` over `blocks` blocks: each block computed in parallel, the block sums
/// added in block order (the same bits for any number of threads).
fn ordered_block_sums(blocks: usize, block: impl Fn(usize) -> [f64; 6] + Sync + Send) -> [f64; 6] {
    use rayon::prelude::*;
    let sums: Vec<[f64; 6]> = (0..blocks).into_par_iter().map(block).collect();
    sums.iter()
        .fold([0.0; 6], |a, b| std::array::from_fn(|j| a[j] + b[j]))
}

/// Cells per block of the sums in [`eulerian_totals`].
const SUM_BLOCK_CELLS: usize = 2048;

/// Mass, momentum, kinetic energy and (with the energy equation) internal energy of the
/// Eulerian materials of `ice`; the internal energy is 0 without the energy equation (the
/// barotropic stored energy is [`barotropic_fluid_energy`]'s). One pass over the cells, in
/// blocks of a fixed number of cells summed in parallel and the block sums added in order:
/// the same bits for any number of threads.
pub fn eulerian_totals(ice: &ice::IceSolver) -> Totals {
    let nm = ice.num_materials();
    let st = &ice.state;
    let thermal = !st.energy.is_empty();
    // [mass, px, py, pz, kinetic, total energy]
    let block = |b: usize| -> [f64; 6] {
        let lo = b * SUM_BLOCK_CELLS * nm;
        let hi = (lo + SUM_BLOCK_CELLS * nm).min(st.mass.len());
        let mut t = [0.0; 6];
        for i in lo..hi {
            let m = st.mass[i];
            let p = &st.momentum[3 * i..3 * i + 3];
            t[0] += m;
            t[1] += p[0];
            t[2] += p[1];
            t[3] += p[2];
            if m > 0.0 {
                t[4] += 0.5 * (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) / m;
            }
            if thermal {
                t[5] += st.energy[i];
            }
        }
        t
    };
    let t = ordered_block_sums(st.mass.len().div_ceil(SUM_BLOCK_CELLS * nm), block);
    Totals {
        mass: t[0],
        momentum: [t[1], t[2], t[3]],
        kinetic_energy: t[4],
        internal_energy: if thermal { t[5] - t[4] } else { 0.0 },
    }
}

/// Points per block of the sums in [`solid_totals`].
const SUM_BLOCK_POINTS: usize = 4096;

/// Mass, momentum, kinetic energy and internal (strain) energy of a solid's points, in one
/// pass: blocks of a fixed number of points summed in parallel and the block sums added in
/// order (the same bits for any number of threads).
pub fn solid_totals(points: &mpm::SolidPoints) -> Totals {
    let n = points.len();
    // [mass, px, py, pz, kinetic, internal]
    let block = |b: usize| -> [f64; 6] {
        let lo = b * SUM_BLOCK_POINTS;
        let hi = (lo + SUM_BLOCK_POINTS).min(n);
        let mut t = [0.0; 6];
        for p in lo..hi {
            let (m, u) = (points.mass[p], points.velocity[p]);
            t[0] += m;
            t[1] += m * u[0];
            t[2] += m * u[1];
            t[3] += m * u[2];
            t[4] += 0.5 * m * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            t[5] += points.internal_energy[p];
        }
        t
    };
    let t = ordered_block_sums(n.div_ceil(SUM_BLOCK_POINTS), block);
    Totals {
        mass: t[0],
        momentum: [t[1], t[2], t[3]],
        kinetic_energy: t[4],
        internal_energy: t[5],
    }
}

/// Totals of a simulation at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Totals {
    /// Total mass (kg).
    pub mass: f64,
    /// Total momentum (kg m/s).
    pub momentum: [f64; 3],
    /// Total kinetic energy (J).
    pub kinetic_energy: f64,
    /// Total internal energy (J): stored and dissipated strain energy of solids, the
    /// fluids' carried energy with the energy equation, or without it the compression energy
    /// their barotropic equations of state store (module docs).
    pub internal_energy: f64,
}

impl Totals {
    /// Sum of two sets of totals.
    pub fn plus(&self, o: &Totals) -> Totals {
        Totals {
            mass: self.mass + o.mass,
            momentum: std::array::from_fn(|a| self.momentum[a] + o.momentum[a]),
            kinetic_energy: self.kinetic_energy + o.kinetic_energy,
            internal_energy: self.internal_energy + o.internal_energy,
        }
    }

    /// Kinetic plus internal energy.
    pub fn energy(&self) -> f64 {
        self.kinetic_energy + self.internal_energy
    }

    /// Whether every total is finite.
    pub fn is_finite(&self) -> bool {
        self.mass.is_finite()
            && self.momentum.iter().all(|m| m.is_finite())
            && self.kinetic_energy.is_finite()
            && self.internal_energy.is_finite()
    }
}

/// The running account.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ConservationLedger {
    /// Totals at the start of the run.
    pub initial: Totals,
    /// Totals after the last step.
    pub current: Totals,
    /// Momentum added by gravity, `sum dt M g`.
    pub gravity_impulse: [f64; 3],
    /// Work done by gravity, `sum dt g . P` (P at mid-step).
    pub gravity_work: f64,
    /// Momentum added through the domain boundaries: the pressure force on the domain faces,
    /// `-sum dt A p_f n` over boundary faces.
    pub boundary_impulse: [f64; 3],
    /// Momentum the vertex constraints of solids and plates (symmetry planes, walls, fixed
    /// and clamped faces) gave them ([`crate::constraint_impulse`]; every step but those of
    /// several solids in contact, whose constraints are not booked).
    pub constraint_impulse: [f64; 3],
    /// What left through the open faces (negative: came in).
    pub outflow: ice::BoundaryOutflow,
    /// Energy added to keep ideal gases' internal energy positive after advection
    /// ([`ice::IceSolver::energy_floor_added`]), a source.
    pub energy_floor: f64,
    /// Steps recorded.
    pub steps: usize,
    /// Largest relative mass change seen at any step.
    pub max_mass_drift: f64,
}

impl ConservationLedger {
    /// A ledger starting from `initial`.
    pub fn new(initial: Totals) -> ConservationLedger {
        ConservationLedger {
            initial,
            current: initial,
            ..Default::default()
        }
    }

    /// Records a step of `dt` under gravity `g`, in which the domain boundaries added the
    /// impulse `boundary_impulse` and `outflow` left through the open faces, that led to
    /// `after`.
    pub fn record(
        &mut self,
        dt: f64,
        g: [f64; 3],
        boundary_impulse: [f64; 3],
        constraint_impulse: [f64; 3],
        outflow: ice::BoundaryOutflow,
        after: Totals,
    ) {
        let before = self.current;
        self.outflow.mass += outflow.mass;
        self.outflow.energy += outflow.energy;
        for a in 0..3 {
            self.outflow.momentum[a] += outflow.momentum[a];
            self.constraint_impulse[a] += constraint_impulse[a];
            self.boundary_impulse[a] += boundary_impulse[a];
            self.gravity_impulse[a] += dt * before.mass * g[a];
            self.gravity_work += dt * g[a] * 0.5 * (before.momentum[a] + after.momentum[a]);
        }
        self.current = after;
        self.steps += 1;
        let drift = self.mass_drift();
        if drift > self.max_mass_drift {
            self.max_mass_drift = drift;
        }
    }

    /// `|M - M0 + M_out| / M0`.
    pub fn mass_drift(&self) -> f64 {
        let d = self.current.mass - self.initial.mass + self.outflow.mass;
        if self.initial.mass > 0.0 {
            d.abs() / self.initial.mass
        } else {
            d.abs()
        }
    }

    /// `P - P0 - gravity impulse - boundary impulse - constraint impulse + outflow`
    /// (numerics).
    pub fn momentum_imbalance(&self) -> [f64; 3] {
        std::array::from_fn(|a| {
            self.current.momentum[a]
                - self.initial.momentum[a]
                - self.gravity_impulse[a]
                - self.boundary_impulse[a]
                - self.constraint_impulse[a]
                + self.outflow.momentum[a]
        })
    }

    /// `E - E0 - gravity work + outflow - energy floor`: the energy not accounted for by the named sources
    /// (dissipation that no material stores when `<= 0`, energy created, an error, when
    /// `> 0`; and what is not counted: see the module docs).
    pub fn energy_imbalance(&self) -> f64 {
        self.current.energy() - self.initial.energy() - self.gravity_work + self.outflow.energy
            - self.energy_floor
    }

    /// The energy dissipated and not stored, `min(energy_imbalance, 0)` (<= 0).
    pub fn energy_dissipated(&self) -> f64 {
        self.energy_imbalance().min(0.0)
    }

    /// The energy created, `max(energy_imbalance, 0)`: zero unless something is wrong.
    pub fn energy_created(&self) -> f64 {
        self.energy_imbalance().max(0.0)
    }

    /// A few lines for the run summary.
    pub fn summary(&self) -> String {
        let p = self.momentum_imbalance();
        format!(
            "conservation over {} steps:\n  mass     {:.12e} kg (initial {:.12e}, out through open faces {:.6e}, relative imbalance {:.2e}, largest {:.2e})\n  momentum [{:.6e}, {:.6e}, {:.6e}] kg m/s; gravity impulse [{:.6e}, {:.6e}, {:.6e}]; boundary impulse [{:.6e}, {:.6e}, {:.6e}]; vertex constraints [{:.6e}, {:.6e}, {:.6e}]; out through open faces [{:.6e}, {:.6e}, {:.6e}]; imbalance [{:.3e}, {:.3e}, {:.3e}]\n  energy   {:.6e} J (kinetic {:.6e}, internal {:.6e}; initial {:.6e}); gravity work {:.6e}; out through open faces {:.6e}{}; dissipated, not stored {:.3e} (heat of shocks, advection and the inelastic exchange that no material carries; <= 0); imbalance {:.3e}{}",
            self.steps,
            self.current.mass,
            self.initial.mass,
            self.outflow.mass,
            self.mass_drift(),
            self.max_mass_drift,
            self.current.momentum[0],
            self.current.momentum[1],
            self.current.momentum[2],
            self.gravity_impulse[0],
            self.gravity_impulse[1],
            self.gravity_impulse[2],
            self.boundary_impulse[0],
            self.boundary_impulse[1],
            self.boundary_impulse[2],
            self.constraint_impulse[0],
            self.constraint_impulse[1],
            self.constraint_impulse[2],
            self.outflow.momentum[0],
            self.outflow.momentum[1],
            self.outflow.momentum[2],
            p[0],
            p[1],
            p[2],
            self.current.energy(),
            self.current.kinetic_energy,
            self.current.internal_energy,
            self.initial.energy(),
            self.gravity_work,
            self.outflow.energy,
            if self.energy_floor != 0.0 {
                format!(
                    "; added to keep gases' internal energy positive {:.3e}",
                    self.energy_floor
                )
            } else {
                String::new()
            },
            self.energy_dissipated(),
            self.energy_created(),
            if self.energy_created() > 0.0 {
                " (energy created: an error)"
            } else {
                ""
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_free_fall_balances_exactly() {
        // a point mass of 2 kg falling from rest: P = M g t, KE = M g^2 t^2 / 2 (exact for
        // the trapezoidal work with a linear momentum)
        let g = [0.0, 0.0, -9.81];
        let m = 2.0;
        let mut l = ConservationLedger::new(Totals {
            mass: m,
            ..Default::default()
        });
        let dt = 1e-3;
        for n in 1..=1000 {
            let t = n as f64 * dt;
            l.record(
                dt,
                g,
                [0.0; 3],
                [0.0; 3],
                ice::BoundaryOutflow::default(),
                Totals {
                    mass: m,
                    momentum: [0.0, 0.0, m * g[2] * t],
                    kinetic_energy: 0.5 * m * (g[2] * t).powi(2),
                    internal_energy: 0.0,
                },
            );
        }
        let p = l.momentum_imbalance();
        assert!(p.iter().all(|x| x.abs() < 1e-12), "{p:?}");
        assert!(
            l.energy_imbalance().abs() < 1e-10,
            "{}",
            l.energy_imbalance()
        );
        assert_eq!(l.mass_drift(), 0.0);
        assert!(l.summary().contains("1000 steps"));
    }

    #[test]
    fn the_boundary_impulse_is_a_named_source() {
        // 1 kg pushed by a boundary force of 3 N for 10 steps of 0.1 s: P = 3 t
        let mut l = ConservationLedger::new(Totals {
            mass: 1.0,
            ..Default::default()
        });
        for n in 1..=10 {
            l.record(
                0.1,
                [0.0; 3],
                [0.3, 0.0, 0.0],
                [0.0; 3],
                ice::BoundaryOutflow::default(),
                Totals {
                    mass: 1.0,
                    momentum: [0.3 * n as f64, 0.0, 0.0],
                    ..Default::default()
                },
            );
        }
        assert!((l.boundary_impulse[0] - 3.0).abs() < 1e-14);
        assert!(l.momentum_imbalance()[0].abs() < 1e-14);
        assert!(l.summary().contains("boundary impulse [3.000000e0"));
    }

    #[test]
    fn the_remainder_is_named_dissipated_or_created() {
        // 10 J of which 1 J is lost: dissipated, no imbalance; then 1 J too much: created
        let at = |ke: f64| Totals {
            mass: 1.0,
            kinetic_energy: ke,
            internal_energy: 4.0,
            ..Default::default()
        };
        let mut l = ConservationLedger::new(at(6.0));
        let out = ice::BoundaryOutflow::default();
        l.record(0.1, [0.0; 3], [0.0; 3], [0.0; 3], out, at(5.0));
        assert_eq!(l.energy_dissipated(), -1.0);
        assert_eq!(l.energy_created(), 0.0);
        let s = l.summary();
        assert!(s.contains("dissipated, not stored -1.000e0"), "{s}");
        assert!(
            s.contains("imbalance 0.000e0") && !s.contains("energy created"),
            "{s}"
        );
        l.record(0.1, [0.0; 3], [0.0; 3], [0.0; 3], out, at(7.0));
        assert_eq!(l.energy_dissipated(), 0.0);
        assert_eq!(l.energy_created(), 1.0);
        let s = l.summary();
        assert!(
            s.contains("imbalance 1.000e0 (energy created: an error)"),
            "{s}"
        );
    }

    #[test]
    fn mass_drift_is_seen() {
        let mut l = ConservationLedger::new(Totals {
            mass: 1.0,
            ..Default::default()
        });
        l.record(
            1.0,
            [0.0; 3],
            [0.0; 3],
            [0.0; 3],
            ice::BoundaryOutflow::default(),
            Totals {
                mass: 1.0 + 1e-9,
                ..Default::default()
            },
        );
        assert!((l.max_mass_drift - 1e-9).abs() < 1e-15);
    }

    #[test]
    fn what_flows_out_is_a_named_sink() {
        // 1 kg of which 0.1 kg leaves per step with 0.2 kg m/s and 0.5 J
        let mut l = ConservationLedger::new(Totals {
            mass: 1.0,
            momentum: [1.0, 0.0, 0.0],
            kinetic_energy: 10.0,
            ..Default::default()
        });
        for n in 1..=5 {
            let k = n as f64;
            l.record(
                0.1,
                [0.0; 3],
                [0.0; 3],
                [0.0; 3],
                ice::BoundaryOutflow {
                    mass: 0.1,
                    momentum: [0.2, 0.0, 0.0],
                    energy: 0.5,
                },
                Totals {
                    mass: 1.0 - 0.1 * k,
                    momentum: [1.0 - 0.2 * k, 0.0, 0.0],
                    kinetic_energy: 10.0 - 0.5 * k,
                    ..Default::default()
                },
            );
        }
        assert!(l.mass_drift() < 1e-15, "{}", l.mass_drift());
        assert!(l.momentum_imbalance()[0].abs() < 1e-15);
        assert!(l.energy_imbalance().abs() < 1e-14);
        assert!(l.summary().contains("out through open faces 5.000000e-1"));
    }
}
