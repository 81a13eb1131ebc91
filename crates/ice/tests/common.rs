//! Shared set-ups of the verification tests.
#![allow(dead_code)]

use constitutive::{Closure, Eos, IdealGas, StiffenedGas};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::exact_riemann::{self, RiemannSide};
use ice::{AdvectionOrder, CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit};

pub fn ideal(gamma: f64) -> Eos {
    Eos::IdealGas(IdealGas::new(gamma, 717.5, Closure::Energy).unwrap())
}

pub fn stiffened(gamma: f64, p_inf: f64) -> Eos {
    Eos::StiffenedGas(StiffenedGas::new(gamma, p_inf, 4186.0, Closure::Energy).unwrap())
}

pub fn eos_of(s: &RiemannSide) -> Eos {
    if s.p_inf == 0.0 {
        ideal(s.gamma)
    } else {
        stiffened(s.gamma, s.p_inf)
    }
}

/// A 1D shock tube on [0, len] with outflow ends. `two_materials`: the left and right states are
/// different materials (needed when their EOSs differ).
pub fn shock_tube(
    n: usize,
    len: f64,
    x0: f64,
    l: RiemannSide,
    r: RiemannSide,
    two_materials: bool,
    config: IceConfig,
) -> IceSolver {
    let grid = Grid::new([0.0; 3], [len, 1.0, 1.0], [n, 1, 1]).unwrap();
    let mats = if two_materials {
        vec![
            FluidMaterial::new("left", eos_of(&l)),
            FluidMaterial::new("right", eos_of(&r)),
        ]
    } else {
        vec![FluidMaterial::new("gas", eos_of(&l))]
    };
    let mut s = IceSolver::new(
        &grid,
        Boundaries::uniform(BoundaryKind::Outflow),
        mats,
        config,
    )
    .unwrap();
    s.initialize(|x| {
        let left = x[0] < x0;
        let st = if left { l } else { r };
        let mi = |frac: f64, side: &RiemannSide| MaterialInit {
            volume_fraction: frac,
            density: side.rho,
            velocity: [side.u, 0.0, 0.0],
        };
        let materials = if two_materials {
            if left {
                vec![mi(1.0, &l), mi(0.0, &r)]
            } else {
                vec![mi(0.0, &l), mi(1.0, &r)]
            }
        } else {
            vec![mi(1.0, &st)]
        };
        CellInit {
            pressure: st.p,
            materials,
        }
    })
    .unwrap();
    s
}

/// L1 error of the mixture density (and velocity, pressure) against the exact solution,
/// sampled at the cell centres: sum |q - q_exact| dx.
pub fn l1_errors(s: &IceSolver, l: RiemannSide, r: RiemannSide, x0: f64) -> [f64; 3] {
    let sol = exact_riemann::solve(l, r).unwrap();
    let t = s.state.time;
    let lay = s.layout();
    let dx = lay.spacing()[0];
    let mut e = [0.0; 3];
    for c in 0..lay.num_cells() {
        let x = lay.center(c)[0];
        let ex = sol.sample(x, t, x0);
        e[0] += (s.density(c) - ex.rho).abs() * dx;
        e[1] += (s.velocity(c)[0] - ex.u).abs() * dx;
        e[2] += (s.pressure(c) - ex.p).abs() * dx;
    }
    e
}

pub fn config_second() -> IceConfig {
    IceConfig {
        advection: AdvectionOrder::Second,
        ..IceConfig::default()
    }
}

/// Observed order between successive resolutions (each doubles).
pub fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// Runs steps of `stable_dt` to `t_end`; returns the steps, the mean ratio of the step to
/// the acoustic (explicit) limit of the same state and the mean pressure-solve iterations.
pub fn run_with_dt_ratio(s: &mut IceSolver, t_end: f64) -> (usize, f64, f64) {
    let (mut steps, mut ratio, mut iterations) = (0usize, 0.0, 0usize);
    while s.state.time < t_end * (1.0 - 1e-12) {
        let acoustic = s.dt_limits().unwrap().acoustic;
        let dt = s.stable_dt().unwrap().min(t_end - s.state.time);
        iterations += s.step_eulerian(dt).unwrap().pressure_iterations;
        ratio += dt / acoustic;
        steps += 1;
    }
    let k = steps.max(1) as f64;
    (steps, ratio / k, iterations as f64 / k)
}
