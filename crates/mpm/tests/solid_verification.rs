//! Verification of the solid-point solver: bar vibration (Bardenhagen 2002), two colliding
//! discs (Sulsky, Chen & Schreyer 1994), thread-count independence and conservation.

use grid::Grid;
use mpm::contact::step_in_contact;
use mpm::shape_functions::Lattice;
use mpm::{
    Dilatation, DomainFaces, FaceCondition, IsotropicSolid, ShapeFunction, SolidBody, SolidPoints,
    SolidSettings, UpdateOrder, VertexConstraints, VertexMassRule,
};

/// The bar of Bardenhagen (2002) section 4.2: L = 25, E = 100, rho = 1, fixed at x = 0,
/// free at x = L, v(x, 0) = 0.1 sin(pi x / (2L)); period exactly 4 L / c = 10.
struct BarRun {
    period: f64,
    energy_drift: f64,
}

fn bar(cells_per_length: usize, flip: f64, order: UpdateOrder, periods: f64) -> BarRun {
    bar_with(
        cells_per_length,
        flip,
        order,
        periods,
        VertexMassRule::SameAsMomentum,
        ShapeFunction::Linear,
    )
}

/// The bar with `shape`: for GIMP the grid has one more cell below the fixed end, whose two
/// vertex planes (x = -h and 0) are held, so that the first points' supports stay inside
/// the grid.
fn bar_with(
    cells_per_length: usize,
    flip: f64,
    order: UpdateOrder,
    periods: f64,
    mass_rule: VertexMassRule,
    shape: ShapeFunction,
) -> BarRun {
    let length = 25.0;
    let h = length / cells_per_length as f64;
    let cells_x = cells_per_length + cells_per_length / 5;
    let gimp = shape == ShapeFunction::Gimp;
    let below = if gimp { 1 } else { 0 };
    let grid = Grid::from_spacing(
        [-(below as f64) * h, 0.0, 0.0],
        [h, h, h],
        [cells_x + below, 1, 1],
    )
    .unwrap();
    let lat = Lattice::new(&grid);
    let pts = SolidPoints::fill_box(
        &lat,
        [0.0; 3],
        [length, h, h],
        [2, 1, 1],
        1.0,
        |_| true,
        |x| {
            [
                0.1 * (std::f64::consts::PI * x[0] / (2.0 * length)).sin(),
                0.0,
                0.0,
            ]
        },
    )
    .unwrap();
    let mut faces = DomainFaces::free().with_inactive_axes_symmetric(&grid);
    if !gimp {
        faces.lower[0] = FaceCondition::Fixed;
    }
    let mut constraints = VertexConstraints::from_faces(&grid, &faces);
    if gimp {
        for k in 0..2 {
            for j in 0..2 {
                for i in 0..2 {
                    constraints
                        .fix_velocity(lat.vertex(i, j, k), [true, false, false])
                        .unwrap();
                }
            }
        }
    }
    let settings = SolidSettings {
        flip_fraction: flip,
        order,
        mass_rule,
        shape,
        points_per_cell: [2, 1, 1],
        ..SolidSettings::default()
    };
    let mut body = SolidBody::new(
        &grid,
        pts,
        IsotropicSolid::elastic(100.0, 0.0),
        1.0,
        settings,
        constraints,
    )
    .unwrap();
    let dt = body.stable_time_step(0.2);
    let t_end = periods * 10.0;
    let steps = (t_end / dt).ceil() as usize;
    let e0 = body.points.kinetic_energy() + body.points.strain_energy();
    let mut t = 0.0;
    let mut last = body.points.momentum()[0];
    let mut crossings = Vec::new();
    for _ in 0..steps {
        if let Err(e) = body.step(dt, [0.0; 3]) {
            println!(
                "verify: bar N={cells_per_length} flip {flip} {order:?}: failed at t = {t:.3}: {e}"
            );
            return BarRun {
                period: f64::NAN,
                energy_drift: f64::NAN,
            };
        }
        t += dt;
        let p = body.points.momentum()[0];
        if (p > 0.0) != (last > 0.0) {
            // linear interpolation of the zero crossing
            crossings.push(t - dt * p / (p - last));
        }
        last = p;
    }
    let e1 = body.points.kinetic_energy() + body.points.strain_energy();
    let n = crossings.len();
    assert!(n >= 3, "only {n} zero crossings");
    let period = 2.0 * (crossings[n - 1] - crossings[0]) / (n - 1) as f64;
    BarRun {
        period,
        energy_drift: (e1 - e0) / e0,
    }
}

#[test]
fn bar_axial_vibration_period_within_one_percent_and_energy_drifts() {
    for (name, flip) in [("FLIP", 1.0), ("PIC", 0.0), ("blend 0.95", 0.95)] {
        let r = bar(25, flip, UpdateOrder::Usl, 10.0);
        println!(
            "verify: bar L=25 N=25 {name} USL period = {:.5} (exact 10), energy drift over 10 periods = {:.3e}",
            r.period, r.energy_drift
        );
        assert!((r.period - 10.0).abs() < 0.1, "{name}: period {}", r.period);
        match flip {
            1.0 => assert!(r.energy_drift.abs() < 0.02, "FLIP drift {}", r.energy_drift),
            // PIC dissipates: it must lose energy, not gain it
            _ => assert!(r.energy_drift < 0.0 && r.energy_drift > -1.0),
        }
    }
    // the seed's nearest-vertex (S0) mass dividing the force
    let r = bar_with(
        25,
        1.0,
        UpdateOrder::Usl,
        10.0,
        VertexMassRule::NearestVertex,
        ShapeFunction::Linear,
    );
    println!(
        "verify: bar L=25 N=25 FLIP USL, S0 vertex mass: period = {:.5}, energy drift over 10 periods = {:.3e}",
        r.period, r.energy_drift
    );
    assert!((r.period - 10.0).abs() < 0.1, "S0: period {}", r.period);
    for order in [UpdateOrder::Usf, UpdateOrder::Musl] {
        let r = bar(25, 1.0, order, 10.0);
        println!(
            "verify: bar L=25 N=25 FLIP {order:?} period = {:.5}, energy drift over 10 periods = {:.3e}",
            r.period, r.energy_drift
        );
        assert!(
            (r.period - 10.0).abs() < 0.1,
            "{order:?}: period {}",
            r.period
        );
        assert!(
            r.energy_drift.abs() < 0.05,
            "{order:?}: drift {}",
            r.energy_drift
        );
    }
}

/// The free end's energy error of S1 is its cell-crossing error: with GIMP every order
/// with pure FLIP keeps the bar's energy to 1e-3 over 10 periods where its last points
/// cross vertex planes (N = 50 and 100; S1 drifts there by +3.0 % and +14.5 % with USF,
/// -7.1 % and -18 % with USL), and the period within 1 %.
#[test]
fn with_gimp_every_order_keeps_the_bar_energy_where_its_end_crosses_cells() {
    for cells in [50, 100] {
        for order in [UpdateOrder::Usf, UpdateOrder::Usl, UpdateOrder::Musl] {
            let r = bar_with(
                cells,
                1.0,
                order,
                10.0,
                VertexMassRule::SameAsMomentum,
                ShapeFunction::Gimp,
            );
            println!(
                "verify: bar L=25 N={cells} FLIP {order:?} GIMP period = {:.5} (exact 10), energy drift over 10 periods = {:.3e}",
                r.period, r.energy_drift
            );
            assert!(
                (r.period - 10.0).abs() < 0.1,
                "{order:?} N={cells}: period {}",
                r.period
            );
            assert!(
                r.energy_drift.abs() < 1e-3,
                "{order:?} N={cells}: drift {}",
                r.energy_drift
            );
        }
    }
}

#[test]
fn musl_bar_is_stable_and_within_one_percent_at_every_resolution() {
    for cells in [25, 50, 100] {
        let r = bar(cells, 1.0, UpdateOrder::Musl, 10.0);
        println!(
            "verify: bar L=25 N={cells} FLIP Musl period = {:.5} (exact 10), energy drift over 10 periods = {:.3e}",
            r.period, r.energy_drift
        );
        assert!(
            (r.period - 10.0).abs() < 0.1,
            "N={cells}: period {}",
            r.period
        );
        assert!(
            r.energy_drift.abs() < 0.05,
            "N={cells}: drift {}",
            r.energy_drift
        );
    }
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_bar_axial_vibration() {
    // From N = 50 on, the free end's last point crosses the vertex plane x = L while it
    // vibrates, and a vertex with almost no mass appears. USL takes that vertex's projected
    // velocity in the velocity gradient (`SolidSettings::small_mass_fraction`, default 5 %
    // of the mean point mass) and is stable: FLIP drift -7 % (N = 50) and -18 % (N = 100)
    // over 10 periods, without the rule +3500 % and +100 %. MUSL re-projects the updated
    // point momenta with the step's shape functions and vertex masses (Sulsky, Chen &
    // Schreyer 1994), a mass-weighted mean that stays bounded at such a vertex: FLIP drift
    // within 2 % at every N (it was unstable at N = 100 while the re-projection used the
    // moved positions and their freshly deposited masses). USF FLIP gains energy: +3.0 %
    // (N = 50), +14.5 % (N = 100); its period stays within 0.25 %. What was measured about
    // the USF gain (N = 100, FLIP, CFL 0.2, velocity amplitude v0):
    // - it needs the last point to cross x = L: v0 = 0.03 (no crossing) drifts by 6e-6,
    //   v0 = 0.045 (the end just crosses) +1.7 %, v0 = 0.06 +46500 %, v0 = 0.1 +14.5 %;
    //   the energy goes into a high-frequency oscillation of the end points (period about
    //   28 steps) while the last point is alone beyond x = L;
    // - it is not a small-mass stiffness instability: with the positions frozen once the
    //   last point is 0.05 h beyond x = L the energy stays within 0.3 % for 100 periods;
    // - it is a time-discretisation error of the moving operator: at v0 = 0.06 the drift
    //   is +0.84 % at CFL 0.05 and +1.9 % at CFL 0.1 (about proportional to dt), unstable
    //   at CFL 0.2;
    // - zeroing the acceleration of the small-mass vertices (not momentum conserving)
    //   throws the end point out of the grid; the neighbours' mass-weighted velocity in
    //   the gradient at small-mass vertices leaves +1260 %;
    // - it is created while a free-end vertex is reached by one point only, not where a
    //   vertex holds a small mass (example `bar_free_end_energy`, the energy change summed
    //   over the steps by the state at their end, N = 100): +3.2 % while the last point is
    //   beyond x = L (7871 steps), +13.3 % while it is alone in the end cell [L - h, L]
    //   (the point before it has crossed x = L - h, 5763 steps: the vertex x = L then holds
    //   up to a whole point's mass, all of it the last point's), -2.0 % with two points in
    //   the end cell (6566 steps); USL loses -12.9 %, -8.1 %, +3.0 % in the same states.
    //   In USF the gradient velocity of such a vertex is that point's own velocity.
    // - it is S1's cell-crossing error: with GIMP the drift of every order with FLIP is
    //   below 2e-4 at N = 50 and 100 (`with_gimp_every_order_keeps_the_bar_energy_...`).
    // Asserted: the period for every order at every N; USL FLIP loses, never gains,
    // energy; MUSL FLIP drifts by less than 5 %.
    for cells in [25, 50, 100] {
        for order in [UpdateOrder::Usl, UpdateOrder::Musl, UpdateOrder::Usf] {
            for (name, flip) in [("FLIP", 1.0), ("PIC", 0.0), ("blend 0.95", 0.95)] {
                let r = bar(cells, flip, order, 10.0);
                println!(
                    "verify: bar L=25 N={cells} {name} {order:?} period = {:.5} (exact 10, err {:.2e}), energy drift 10 periods = {:.3e}",
                    r.period,
                    (r.period - 10.0) / 10.0,
                    r.energy_drift
                );
                if order == UpdateOrder::Usl {
                    assert!(
                        r.energy_drift < 0.0,
                        "USL {name} N={cells}: {}",
                        r.energy_drift
                    );
                }
                if order == UpdateOrder::Musl && flip == 1.0 {
                    assert!(
                        r.energy_drift.abs() < 0.05,
                        "MUSL FLIP N={cells}: {}",
                        r.energy_drift
                    );
                }
                assert!(
                    (r.period - 10.0).abs() < 0.1,
                    "{order:?} {name} N={cells}: {}",
                    r.period
                );
            }
        }
    }
}

/// Two elastic discs, Sulsky, Chen & Schreyer (1994) section 5.1: unit square, 20 x 20
/// cells, 4 points per cell, discs of radius 0.2 centred at (0.25, 0.25) and (0.75, 0.75)
/// moving with (0.1, 0.1) and (-0.1, -0.1), E = 1000, nu = 0.3, rho = 1000.
fn discs(flip: f64) -> Vec<SolidBody<IsotropicSolid>> {
    let grid = Grid::new([0.0; 3], [1.0, 1.0, 0.05], [20, 20, 1]).unwrap();
    let lat = Lattice::new(&grid);
    let faces = DomainFaces::free().with_inactive_axes_symmetric(&grid);
    let settings = SolidSettings {
        flip_fraction: flip,
        points_per_cell: [2, 2, 1],
        ..SolidSettings::default()
    };
    let mut bodies = Vec::new();
    for (c, v) in [([0.25, 0.25], 0.1), ([0.75, 0.75], -0.1)] {
        let pts = SolidPoints::fill_box(
            &lat,
            [c[0] - 0.2, c[1] - 0.2, 0.0],
            [c[0] + 0.2, c[1] + 0.2, 0.05],
            [2, 2, 1],
            1000.0,
            |x| (x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2) <= 0.04,
            |_| [v, v, 0.0],
        )
        .unwrap();
        bodies.push(
            SolidBody::new(
                &grid,
                pts,
                IsotropicSolid::elastic(1000.0, 0.3),
                1000.0,
                settings,
                VertexConstraints::from_faces(&grid, &faces),
            )
            .unwrap(),
        );
    }
    bodies
}

fn step_bodies(bodies: &mut [SolidBody<IsotropicSolid>], dt: f64) {
    step_in_contact(bodies, dt, [0.0; 3]).unwrap();
}

fn energy(bodies: &[SolidBody<IsotropicSolid>]) -> (f64, f64) {
    let k = bodies.iter().map(|b| b.points.kinetic_energy()).sum();
    let s = bodies.iter().map(|b| b.points.strain_energy()).sum();
    (k, s)
}

#[test]
fn two_discs_collide_conserving_momentum_with_an_energy_history() {
    let mut bodies = discs(1.0);
    let dt = 1e-3;
    let (k0, _) = energy(&bodies);
    let mass: f64 = bodies.iter().map(|b| b.points.total_mass()).sum();
    let mut lines = vec!["t, kinetic/E0, strain/E0, total/E0 (rounded to 3 decimals)".to_string()];
    let mut max_p = 0.0_f64;
    let mut min_total = f64::INFINITY;
    for n in 1..=3000 {
        step_bodies(&mut bodies, dt);
        let p: [f64; 3] =
            std::array::from_fn(|a| bodies.iter().map(|b| b.points.momentum()[a]).sum());
        max_p = max_p.max(p[0].abs()).max(p[1].abs());
        let (k, s) = energy(&bodies);
        min_total = min_total.min((k + s) / k0);
        if n % 250 == 0 {
            lines.push(format!(
                "{:.2}, {:.3}, {:.3}, {:.3}",
                n as f64 * dt,
                k / k0,
                s / k0,
                (k + s) / k0
            ));
        }
    }
    let (k, s) = energy(&bodies);
    let p_scale = mass * 0.1;
    println!(
        "verify: discs momentum max |P|/(m v) = {:.2e}; total energy at t=3: {:.4} E0 (min {:.4}), kinetic {:.4}",
        max_p / p_scale,
        (k + s) / k0,
        min_total,
        k / k0
    );
    // equal and opposite: zero momentum to round-off
    assert!(max_p / p_scale < 1e-12, "{max_p}");
    // the discs bounce back (kinetic energy recovered mostly) and energy is not created
    assert!(
        (k + s) / k0 < 1.01 && (k + s) / k0 > 0.8,
        "{}",
        (k + s) / k0
    );
    assert!(k / k0 > 0.6);
    // they separated: the centres move apart again
    let cx = |b: &SolidBody<IsotropicSolid>| {
        b.points.position.iter().map(|x| x[0]).sum::<f64>() / b.points.len() as f64
    };
    assert!(cx(&bodies[0]) < 0.3 && cx(&bodies[1]) > 0.7);
    insta::assert_snapshot!("two_discs_energy", lines.join("\n"));
}

fn run_with_threads(threads: usize, steps: usize) -> Vec<[f64; 3]> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut bodies = discs(0.99);
        for _ in 0..steps {
            step_bodies(&mut bodies, 1e-3);
        }
        bodies
            .iter()
            .flat_map(|b| b.points.position.iter().copied())
            .collect()
    })
}

#[test]
fn results_are_identical_with_one_and_two_threads_and_conserve_mass_and_momentum() {
    let a = run_with_threads(1, 600);
    let b = run_with_threads(2, 600);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        for c in 0..3 {
            assert_eq!(x[c].to_bits(), y[c].to_bits());
        }
    }
    // a 3D block with several slabs along z, GIMP, J2: bit-identical too
    let block = |threads: usize, dilatation: Dilatation, order: UpdateOrder| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let grid = Grid::new([0.0; 3], [1.0; 3], [10, 10, 20]).unwrap();
            let lat = Lattice::new(&grid);
            let pts = SolidPoints::fill_box(
                &lat,
                [0.2, 0.2, 0.1],
                [0.8, 0.8, 0.9],
                [2, 2, 2],
                8000.0,
                |_| true,
                |x| [200.0 * (x[2] - 0.5), 0.0, 100.0 * (x[0] - 0.5)],
            )
            .unwrap();
            let settings = SolidSettings {
                shape: ShapeFunction::Gimp,
                dilatation,
                order,
                ..SolidSettings::default()
            };
            let mut body = SolidBody::new(
                &grid,
                pts,
                IsotropicSolid::j2_linear(200e9, 0.3, 300e6, 1e9),
                8000.0,
                settings,
                VertexConstraints::none(grid.num_vertices()),
            )
            .unwrap();
            let m0 = body.points.total_mass();
            let p0 = body.points.momentum();
            let dt = body.stable_time_step(0.3);
            for _ in 0..40 {
                body.step(dt, [0.0; 3]).unwrap();
            }
            let p1 = body.points.momentum();
            let scale = m0 * 100.0;
            for a in 0..3 {
                assert!((p1[a] - p0[a]).abs() < 1e-12 * scale, "{p0:?} {p1:?}");
            }
            assert!((body.field.total_mass() - m0).abs() < 1e-12 * m0);
            assert!(body.points.history.iter().any(|h| h.plastic_strain > 0.0));
            body.points.position.clone()
        })
    };
    // and with the cell-averaged dilatation (USL and MUSL)
    for (dilatation, order) in [
        (Dilatation::PerPoint, UpdateOrder::Usl),
        (Dilatation::CellAverage, UpdateOrder::Usl),
        (Dilatation::CellAverage, UpdateOrder::Musl),
    ] {
        let a = block(1, dilatation, order);
        let b = block(2, dilatation, order);
        assert!(
            a.iter()
                .zip(&b)
                .all(|(x, y)| (0..3).all(|c| x[c].to_bits() == y[c].to_bits())),
            "{dilatation:?} {order:?}"
        );
    }
}
