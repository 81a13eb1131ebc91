//! A plate between water and air (issue requirement: fluid pressure acts on plates from both
//! faces, and a plate does not leak fluid through itself).
//!
//! A free steel plate spans a column of cells (symmetry planes on the four sides, so it is
//! an infinite plate and translates rigidly) with water at `p1` above it and air at `p0`
//! below, both at rest. The plate starts to move into the air. Acoustically (velocities far
//! below the sound speeds), with the water and air impedances `Z_w = rho_w c_w`,
//! `Z_a = rho_a c_a` and the plate's mass per area `m`,
//!
//! `m du/dt = (p1 - Z_w u) - (p0 + Z_a u)`, so `u(t) = u_inf (1 - exp(-t/tau))`,
//! `u_inf = (p1 - p0) / (Z_w + Z_a)`, `tau = m / (Z_w + Z_a)`,
//!
//! until the waves come back from the column's ends. The plate's velocity must approach
//! `u_inf`, which does not depend on its mass (the difference of the two pressures is what
//! drives it; a plate that felt only one side would not reach it). In the discrete model the
//! fluid that shares the plate's two cells moves with it (infinite exchange), so the plate's
//! effective mass is `m_eff = m + m_cells`, the fluid mass of those cells per area, computed
//! from the initial state; the early velocity is compared with the closed form for `m_eff`.
//!
//! No leak: the water that reaches the cells below the plate's two cells is measured with the
//! plate closing the faces its mid-surface crosses (`Numerics::plate_walls`, the default)
//! and without (the seed's plain mixture cells).
mod common;
use common::*;
use constitutive::{Eos, SolidModel, Tait};
use coupling::{Numerics, SimulationBuilder};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{IceConfig, MomentumExchange};
use mpm::{
    DomainFaces, FaceCondition, LayerPlacement, Layers, PlateBody, PlatePoints, PlateSettings,
    VertexConstraints,
};

struct Run {
    /// (time, plate velocity) every step.
    history: Vec<(f64, f64)>,
    u_inf: f64,
    m_eff: f64,
    m_plate: f64,
    z_total: f64,
    /// Water mass gained by the cells below the plate's two cells, over the total water mass.
    leak: f64,
    mass_drift: f64,
    steps: usize,
    /// Largest in-surface rotation rate seen (1/s).
    max_rotation: f64,
    /// Momentum imbalance of the ledger over the impulse the clamped edges took (z).
    momentum_imbalance: f64,
    constraint_impulse: f64,
}

fn plate_between_water_and_air(walls: bool, clamped: bool, rho_p: f64, h: f64, t_end: f64) -> Run {
    plate_between_water_and_air_with(walls, clamped, rho_p, h, t_end, MomentumExchange::Infinite)
}

fn plate_between_water_and_air_with(
    walls: bool,
    clamped: bool,
    rho_p: f64,
    h: f64,
    t_end: f64,
    exchange: MomentumExchange,
) -> Run {
    let (dz, nz, k_plate) = (0.01, 40usize, 20usize);
    let nx = if clamped { 4 } else { 2 };
    let grid = Grid::from_spacing([0.0; 3], [dz, dz, dz], [nx, nx, nz]).unwrap();
    let zp = k_plate as f64 * dz;
    let (p0, p1) = (1.0e5, 1.0e6);
    let water = Eos::Tait(Tait::new(1000.0, 3.31e8, 7.15, P_ATM).unwrap());
    let air = air();
    // plate points, 2 x 2 per cell at the cells' quarter points, on the face z = zp
    let mut pts = PlatePoints::new(Layers::new(LayerPlacement::Gauss, 3).unwrap());
    for j in 0..2 * nx {
        for i in 0..2 * nx {
            let x = [(i as f64 + 0.5) * dz / 2.0, (j as f64 + 0.5) * dz / 2.0, zp];
            pts.push(rho_p, dz * dz / 4.0, h, x, [0.0; 3], [0.0, 0.0, 1.0])
                .unwrap();
        }
    }
    let steel = SolidModel::elastic(200e9, 0.29).unwrap();
    let mut faces = DomainFaces::free();
    for a in 0..2 {
        let c = if clamped {
            FaceCondition::Fixed
        } else {
            FaceCondition::Symmetry
        };
        faces.lower[a] = c;
        faces.upper[a] = c;
    }
    let plate = PlateBody::new(
        &grid,
        pts,
        steel,
        rho_p,
        PlateSettings::default(),
        VertexConstraints::from_faces(&grid, &faces),
    )
    .unwrap();
    // S1 with the 1/8 vertex-to-cell share puts half the plate's volume in each of the
    // cells k_plate - 1 and k_plate.
    let theta_plate = 0.5 * h / dz;
    let mut b = Boundaries::uniform(BoundaryKind::Symmetry);
    b.lower[2] = BoundaryKind::Wall;
    b.upper[2] = BoundaryKind::Wall;
    let config = IceConfig {
        thermal: false,
        exchange,
        ..IceConfig::default()
    };
    let ice = two_fluids_with(&grid, b, ("water", water), ("air", air), config, |x, _| {
        let k = (x[2] / dz).floor() as usize;
        let above = x[2] > zp;
        TwoFluidCell {
            pressure: if above { p1 } else { p0 },
            first: above,
            free: if k + 1 == k_plate || k == k_plate {
                1.0 - theta_plate
            } else {
                1.0
            },
            velocity: [0.0; 3],
        }
    });
    let eos = steel.solid_eos(rho_p, 0.0).unwrap();
    let ncol = nx * nx; // cells per layer
    let cell = |k: usize, m: usize| -> f64 {
        (0..ncol)
            .map(|c| ice.state.mass[(k * ncol + c) * 2 + m])
            .sum::<f64>()
            / ((nx as f64 * dz).powi(2))
    };
    let m_cells = cell(k_plate, 0) + cell(k_plate, 1) + cell(k_plate - 1, 0) + cell(k_plate - 1, 1);
    let rho_w = water.density(p1, 0.0).unwrap();
    let c_w = water.sound_speed(rho_w, 0.0).unwrap();
    let rho_a = air.density(p0, 0.0).unwrap();
    let c_a = air.sound_speed(rho_a, 0.0).unwrap();
    let z_total = rho_w * c_w + rho_a * c_a;
    let m_plate = rho_p * h;
    let mut sim = SimulationBuilder::new(grid, b)
        .ice(ice)
        .plate("plate", plate, eos)
        .numerics(Numerics {
            plate_walls: walls,
            ..Numerics::default()
        })
        .build()
        .unwrap();
    let water_total = sim.ice.as_ref().unwrap().total_mass(0);
    let water_below = |sim: &coupling::Simulation| -> f64 {
        let ice = sim.ice.as_ref().unwrap();
        (0..(k_plate - 1) * ncol)
            .map(|c| ice.state.mass[c * 2])
            .sum()
    };
    let below0 = water_below(&sim);
    let mass0 = sim.totals().mass;
    let mut history = Vec::new();
    let mut steps = 0;
    let mut max_rotation = 0.0f64;
    while sim.time() < t_end * (1.0 - 1e-12) {
        sim.step_towards(t_end).unwrap();
        steps += 1;
        let p = &sim.plates[0].body.points;
        let u = p.velocity.iter().map(|v| v[2]).sum::<f64>() / p.len() as f64;
        max_rotation = p
            .rotation_rate
            .iter()
            .map(|r| r[0].hypot(r[1]))
            .fold(max_rotation, f64::max);
        history.push((sim.time(), -u));
    }
    let below = water_below(&sim) - below0;
    Run {
        history,
        u_inf: (p1 - p0) / z_total,
        m_eff: m_plate + m_cells,
        m_plate,
        z_total,
        leak: below / water_total,
        mass_drift: (sim.totals().mass - mass0).abs() / mass0,
        steps,
        max_rotation,
        momentum_imbalance: sim.ledger().momentum_imbalance()[2],
        constraint_impulse: sim.ledger().constraint_impulse[2],
    }
}

fn closed_form(u_inf: f64, tau: f64, t: f64) -> f64 {
    u_inf * (1.0 - (-t / tau).exp())
}

#[test]
fn a_free_plate_between_water_and_air_feels_both_pressures() {
    // the waves come back from the column's ends after 2 x 0.2 m / c_w = 260 us
    let t_end = 2.0e-4;
    let run = plate_between_water_and_air(true, false, 7800.0, 0.008, t_end);
    let tau_eff = run.m_eff / run.z_total;
    let tau = run.m_plate / run.z_total;
    let mut worst = 0.0f64;
    for &(t, u) in &run.history {
        let e = (u - closed_form(run.u_inf, tau_eff, t)).abs() / run.u_inf;
        worst = worst.max(e);
    }
    let (t, u) = *run.history.last().unwrap();
    let end = (u - closed_form(run.u_inf, tau_eff, t)) / run.u_inf;
    println!(
        "verify: coupling plate in fluid: free plate, u_inf {:.4} m/s, tau {:.2} us (plate \
         alone {:.2} us), {} steps; u(t_end) {:.4} m/s, {:+.2}% of u_inf from the closed form; \
         worst {:.2}% of u_inf; water leaked below {:.1e}; mass drift {:.1e}",
        run.u_inf,
        tau_eff * 1e6,
        tau * 1e6,
        run.steps,
        u,
        100.0 * end,
        100.0 * worst,
        run.leak,
        run.mass_drift
    );
    assert!(end.abs() < 0.01, "end {end}");
    assert!(worst < 0.05, "worst {worst}");
    assert!(run.mass_drift < 1e-12);
    assert!(run.leak < 1e-8, "leak {}", run.leak);
}

/// A light composite plate (2.6 mm, 1600 kg/m^3, as the seed's tank) clamped on its four
/// edges holds the pressure difference: it stays stable (with its internal forces handed to
/// the cells instead of its own vertices, its rotation rate grew about 1% per step and the
/// run failed after 1190 steps), its deflection velocity stays small, and no water reaches
/// the air side, with the wall faces and without them.
#[test]
fn a_clamped_plate_holds_the_pressure_difference_stably_without_leaking() {
    let t_end = 2.0e-4;
    for walls in [true, false] {
        let run = plate_between_water_and_air(walls, true, 1600.0, 0.0026, t_end);
        let u_max = run.history.iter().map(|h| h.1.abs()).fold(0.0, f64::max);
        let u_end = run.history.last().unwrap().1;
        println!(
            "verify: coupling plate in fluid: clamped composite plate, wall faces {walls}: {} \
             steps, mean plate velocity max {u_max:.3} m/s, at the end {u_end:.4} m/s (a free \
             plate would reach {:.3}), largest rotation rate {:.1} 1/s, water leaked below \
             {:.1e}, mass drift {:.1e}",
            run.steps, run.u_inf, run.max_rotation, run.leak, run.mass_drift
        );
        assert!(u_max < 0.5 * run.u_inf, "u_max {u_max}");
        assert!(run.max_rotation < 200.0, "rotation {}", run.max_rotation);
        assert!(run.leak < 1e-8, "leak {}", run.leak);
        assert!(run.mass_drift < 1e-12);
        // the clamped edges hold the plate: their impulse is a named source of the ledger
        println!(
            "clamped plate: impulse of the clamped edges {:.4e} kg m/s, momentum imbalance \
             {:.1e}",
            run.constraint_impulse, run.momentum_imbalance
        );
        assert!(
            run.momentum_imbalance.abs() < 1e-9 * run.constraint_impulse.abs(),
            "{} of {}",
            run.momentum_imbalance,
            run.constraint_impulse
        );
    }
}

/// The clamped composite plate of the test above under a finite exchange, K = 1e10 kg/(m^3 s)
/// between water and air and the locking 1e15 with the plate (as a scene's Finite(k) maps
/// it): the plate still holds the pressure difference and no water reaches the air side,
/// with the wall faces. Measured: leak 3.6e-10 (as with the infinite exchange), mean plate
/// velocity at most 0.265 m/s.
#[test]
fn a_clamped_plate_under_a_finite_exchange_holds_the_pressure_without_leaking() {
    // water-air K; every pair with the plate at the locking 1e15 (a scene's Finite(k) does
    // the same): with K = 1e10 for the plate too, the water that follows the plate across
    // its face into the cell below drifts on into the air there (leak 1.8e-7; 2.4e-9 with
    // 1e12 for the plate, 3.6e-10 with 1e15 and 1e18, as with the infinite exchange).
    let k = 1e10;
    let kp = 1e15;
    let exchange = MomentumExchange::Finite(vec![0.0, k, kp, k, 0.0, kp, kp, kp, 0.0]);
    let run = plate_between_water_and_air_with(true, true, 1600.0, 0.0026, 2.0e-4, exchange);
    let u_max = run.history.iter().map(|h| h.1.abs()).fold(0.0, f64::max);
    println!(
        "verify: coupling plate in fluid: clamped composite plate, finite exchange K = {k:e}: {} \
         steps, mean plate velocity max {u_max:.3} m/s (a free plate would reach {:.3}), \
         largest rotation rate {:.1} 1/s, water leaked below {:.1e}, mass drift {:.1e}",
        run.steps, run.u_inf, run.max_rotation, run.leak, run.mass_drift
    );
    assert!(u_max < 0.5 * run.u_inf, "u_max {u_max}");
    assert!(run.max_rotation < 200.0, "rotation {}", run.max_rotation);
    assert!(run.leak < 1e-8, "leak {}", run.leak);
    assert!(run.mass_drift < 1e-12);
}
