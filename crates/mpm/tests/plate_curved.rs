//! Plate points on curved surfaces, without fluid: an octant of a thin steel sphere (and a
//! quarter of a long cylinder) under a suddenly applied uniform internal pressure `q`,
//! handed to the plate as point forces `q A_p n_p`.
//!
//! Membrane theory of a thin sphere: the static radial displacement is
//! `w_s = q R^2 (1 - nu) / (2 E h)` and the breathing mode has
//! `omega^2 = 2 E / ((1 - nu) rho R^2)`; suddenly loaded, `w(t) = w_s (1 - cos omega t)`.
//! A long thin cylinder in plane strain along its axis: `w_s = q R^2 (1 - nu^2) / (E h)`,
//! `omega^2 = E / ((1 - nu^2) rho R^2)`.
//! (Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, 1959; Soedel, Vibrations
//! of Shells and Plates, 2004, the breathing modes.)
//!
//! The measured radial displacement is the mean over the points of the distance from the
//! axis (cylinder) or centre (sphere) minus `R`.
//!
//! Points sit at the centroids of a subdivided octahedron face projected onto the sphere,
//! each with its exact spherical area (as in the coupled inflated-shell case), about a
//! third of a cell apart; symmetry planes x = y = z = 0. With points half a cell apart (the
//! coupled case's seeding) the runs are stable but the mean radius drifts outwards by
//! about a third of `w_s` per period with little membrane strain (the area and thickness
//! of the points follow `w_s`, their positions do not): an under-sampled surface cutting
//! 3D cells. The cylinder, one cell long with symmetry planes at both ends, shows the same
//! drift even with points a third of a cell apart, so only its stability is asserted.

use std::f64::consts::PI;

use constitutive::SolidModel;
use grid::Grid;
use mpm::{
    DomainFaces, FaceCondition, LayerPlacement, Layers, PlateBody, PlatePoints, PlateSettings,
    ShearIntegration, VertexConstraints,
};

const E: f64 = 200e9;
const NU: f64 = 0.3;
const RHO: f64 = 7800.0;
const RADIUS: f64 = 0.1;
const H: f64 = 0.002;
const Q: f64 = 1.0e6;

fn unit(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / l, v[1] / l, v[2] / l]
}

/// Solid angle of the spherical triangle of unit vectors a, b, c (Van Oosterom & Strackee
/// 1983).
fn solid_angle(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let bxc = [
        b[1] * c[2] - b[2] * c[1],
        b[2] * c[0] - b[0] * c[2],
        b[0] * c[1] - b[1] * c[0],
    ];
    2.0 * dot(a, bxc)
        .abs()
        .atan2(1.0 + dot(a, b) + dot(b, c) + dot(c, a))
}

/// Points on the octant of the sphere: the face (1,0,0), (0,1,0), (0,0,1) of the octahedron
/// cut into `n^2` triangles, one point each (centroid direction, exact spherical area).
fn octant_points(r: f64, n: usize) -> Vec<([f64; 3], f64)> {
    let e = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let node = |i: usize, j: usize| -> [f64; 3] {
        let (a, b, c) = ((n - i - j) as f64, i as f64, j as f64);
        unit(std::array::from_fn(|k| {
            (a * e[0][k] + b * e[1][k] + c * e[2][k]) / n as f64
        }))
    };
    let mut out = Vec::new();
    for i in 0..n {
        for j in 0..n - i {
            let mut tri = vec![[node(i, j), node(i + 1, j), node(i, j + 1)]];
            if i + j + 1 < n {
                tri.push([node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)]);
            }
            for [a, b, c] in tri {
                let d = unit(std::array::from_fn(|k| a[k] + b[k] + c[k]));
                out.push((d, solid_angle(a, b, c) * r * r));
            }
        }
    }
    out
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    /// Octant of a sphere, symmetry planes x = y = z = 0.
    Sphere,
    /// Quarter of a cylinder along z, one cell long, symmetry planes x = y = 0 and both
    /// z faces (plane strain along the axis).
    Cylinder,
}

#[derive(Debug, Clone, Copy)]
struct Case {
    shape: Shape,
    cells_per_radius: usize,
    shear: ShearIntegration,
    /// Rotary inertia scaled to the membrane limit.
    scaled: bool,
    /// Breathing periods to run.
    periods: f64,
    /// Fraction of the explicit limit used as the step.
    cfl: f64,
    /// Point spacing over the grid spacing.
    spacing: f64,
    /// Use the membrane limit `h_grid / c` without the seeding factor (as before it was
    /// introduced) for the step and the rotary-inertia scaling.
    uncorrected_membrane: bool,
    /// Instead, the step as this fraction of `h_grid / c` and this rotary-inertia scale.
    fixed_step: Option<(f64, f64)>,
    /// [`PlateSettings::small_mass_fraction`].
    small_mass_fraction: f64,
}

#[derive(Debug, Clone)]
struct Outcome {
    /// The run went through (no non-finite state, no point outside the grid).
    finished: bool,
    /// Steps taken.
    steps: usize,
    dt: f64,
    /// Largest `|r| dt` seen (a growing rotation-rate mode shows here first).
    max_r_dt: f64,
    /// Step at which `max |r| dt` first exceeded 1e-3 (blow-up onset), if ever.
    blowup_step: Option<usize>,
    w_static: f64,
    /// Half the first maximum of the mean radial displacement.
    half_first_peak: f64,
    /// Mean period from the up-crossings of `w - w_s`.
    period: f64,
    exact_period: f64,
    /// Largest and smallest `w / w_s` over the run (bounded breathing: 0 .. 2).
    w_max: f64,
    w_min: f64,
    rotary_inertia_scale: f64,
    /// Time mean of `w / w_s` (the discrete static response).
    w_mean: f64,
    /// The same with the area-weighted mean displacement: half its first peak over w_s.
    half_first_peak_area: f64,
    w_mean_area: f64,
}

fn build(case: &Case) -> PlateBody<SolidModel> {
    let dx = RADIUS / case.cells_per_radius as f64;
    let n = 2 * case.cells_per_radius;
    let layers = Layers::new(LayerPlacement::Gauss, 3).unwrap();
    let mut pts = PlatePoints::new(layers);
    let mut faces = DomainFaces::free();
    let grid = match case.shape {
        Shape::Sphere => {
            let grid = Grid::from_spacing([0.0; 3], [dx; 3], [n; 3]).unwrap();
            // an octant of area pi R^2 / 2 cut into ntri^2 triangles about `spacing` apart
            let ntri = ((PI / 2.0).sqrt() * case.cells_per_radius as f64 / case.spacing).ceil();
            for (d, a) in octant_points(RADIUS, ntri as usize) {
                let x = [RADIUS * d[0], RADIUS * d[1], RADIUS * d[2]];
                pts.push(RHO, a, H, x, [0.0; 3], d).unwrap();
            }
            for a in 0..3 {
                faces.lower[a] = FaceCondition::Symmetry;
            }
            grid
        }
        Shape::Cylinder => {
            let grid = Grid::from_spacing([0.0; 3], [dx; 3], [n, n, 1]).unwrap();
            // points about `spacing` apart around the quarter circle and along z
            let na = (PI / 2.0 * RADIUS / (case.spacing * dx)).ceil() as usize;
            let rows = (1.0 / case.spacing).round() as usize;
            let dphi = PI / 2.0 / na as f64;
            for i in 0..na {
                let phi = (i as f64 + 0.5) * dphi;
                let d = [phi.cos(), phi.sin(), 0.0];
                for k in 0..rows {
                    let x = [
                        RADIUS * d[0],
                        RADIUS * d[1],
                        (k as f64 + 0.5) / rows as f64 * dx,
                    ];
                    let a = RADIUS * dphi * dx / rows as f64;
                    pts.push(RHO, a, H, x, [0.0; 3], d).unwrap();
                }
            }
            faces.lower = [FaceCondition::Symmetry; 3];
            faces.upper[2] = FaceCondition::Symmetry;
            grid
        }
    };
    let settings = PlateSettings {
        shear_integration: case.shear,
        small_mass_fraction: case.small_mass_fraction,
        ..PlateSettings::default()
    };
    let mut body = PlateBody::new(
        &grid,
        pts,
        SolidModel::elastic(E, NU).unwrap(),
        RHO,
        settings,
        VertexConstraints::from_faces(&grid, &faces),
    )
    .unwrap();
    if case.scaled {
        body.settings.rotary_inertia_scale = limits(case, &body).scale_to_membrane(1.0);
    }
    if let Some((_, scale)) = case.fixed_step {
        body.settings.rotary_inertia_scale = scale;
    }
    body
}

fn limits(case: &Case, body: &PlateBody<SolidModel>) -> mpm::PlateTimeSteps {
    let mut t = body.time_steps();
    if case.uncorrected_membrane {
        t.membrane /= body.membrane_seeding_factor();
    }
    t
}

fn radial(shape: Shape, x: [f64; 3]) -> f64 {
    match shape {
        Shape::Sphere => (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt(),
        Shape::Cylinder => (x[0] * x[0] + x[1] * x[1]).sqrt(),
    }
}

fn run(case: &Case) -> Outcome {
    let mut body = build(case);
    let (w_static, omega) = match case.shape {
        Shape::Sphere => (
            Q * RADIUS * RADIUS * (1.0 - NU) / (2.0 * E * H),
            (2.0 * E / ((1.0 - NU) * RHO * RADIUS * RADIUS)).sqrt(),
        ),
        Shape::Cylinder => (
            Q * RADIUS * RADIUS * (1.0 - NU * NU) / (E * H),
            (E / ((1.0 - NU * NU) * RHO * RADIUS * RADIUS)).sqrt(),
        ),
    };
    let exact_period = 2.0 * PI / omega;
    let dt = match case.fixed_step {
        Some((f, _)) => f * body.time_steps().membrane / body.membrane_seeding_factor(),
        None => case.cfl * limits(case, &body).limit(),
    };
    let steps = (case.periods * exact_period / dt).ceil() as usize;
    let np = body.points.len();
    let mut out = Outcome {
        finished: false,
        steps: 0,
        dt,
        max_r_dt: 0.0,
        blowup_step: None,
        w_static,
        half_first_peak: f64::NAN,
        period: f64::NAN,
        exact_period,
        w_max: f64::MIN,
        w_min: f64::MAX,
        rotary_inertia_scale: body.settings.rotary_inertia_scale,
        w_mean: 0.0,
        half_first_peak_area: f64::NAN,
        w_mean_area: 0.0,
    };
    let (mut peak_a, mut peak_a_done) = (0.0f64, false);
    let mut forces = vec![[0.0; 3]; np];
    let (mut peak, mut peak_done) = (0.0f64, false);
    let mut last = -w_static;
    let mut ups: Vec<f64> = Vec::new();
    for s in 0..steps {
        if body.project_to_vertices(None).is_err() {
            return out;
        }
        for ((f, a), nrm) in forces
            .iter_mut()
            .zip(&body.points.area)
            .zip(&body.points.normal)
        {
            *f = std::array::from_fn(|k| Q * a * nrm[k]);
        }
        body.add_point_forces(&forces).unwrap();
        body.advance_vertices(dt, [0.0; 3]);
        if body.interpolate_to_points(dt).is_err() {
            return out;
        }
        out.steps = s + 1;
        let r_dt = body
            .points
            .rotation_rate
            .iter()
            .map(|r| (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt() * dt)
            .fold(0.0f64, f64::max);
        out.max_r_dt = out.max_r_dt.max(r_dt);
        if r_dt > 1e-3 && out.blowup_step.is_none() {
            out.blowup_step = Some(s + 1);
        }
        if !r_dt.is_finite() || r_dt > 1.0 {
            return out;
        }
        let w = body
            .points
            .position
            .iter()
            .map(|x| radial(case.shape, *x) - RADIUS)
            .sum::<f64>()
            / np as f64;
        let wa = body
            .points
            .position
            .iter()
            .zip(&body.points.area)
            .map(|(x, a)| a * (radial(case.shape, *x) - RADIUS))
            .sum::<f64>()
            / body.points.area.iter().sum::<f64>();
        out.w_mean += w / w_static / steps as f64;
        out.w_mean_area += wa / w_static / steps as f64;
        if !peak_a_done {
            if wa >= peak_a {
                peak_a = wa;
            } else if wa < 0.9 * peak_a {
                peak_a_done = true;
            }
        }
        out.w_max = out.w_max.max(w / w_static);
        out.w_min = out.w_min.min(w / w_static);
        if !peak_done {
            if w >= peak {
                peak = w;
            } else if w < 0.9 * peak {
                peak_done = true;
            }
        }
        let d = w - w_static;
        if last < 0.0 && d >= 0.0 {
            let t = (s as f64 + 1.0 - d / (d - last)) * dt;
            ups.push(t);
        }
        last = d;
    }
    out.finished = true;
    out.half_first_peak = 0.5 * peak;
    out.half_first_peak_area = 0.5 * peak_a / w_static;
    if ups.len() >= 2 {
        out.period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    }
    out
}

fn print(case: &Case, o: &Outcome) {
    println!(
        "verify: plate {:?} R/dx={} points {:.2} dx apart, {:?} {}, minimum-mass fraction {}: finished {} after {} steps (dt {:.3e}, \
         rotary-inertia scale {:.1}), max |r| dt {:.2e}, blow-up step {:?}; half first peak / w_s \
         {:.4}, period / exact {:.4}, w/w_s in [{:.3}, {:.3}], time mean {:.4}; area weighted: \
         half first peak {:.4}, time mean {:.4}",
        case.shape,
        case.cells_per_radius,
        case.spacing,
        case.shear,
        if case.scaled { "scaled" } else { "unscaled" },
        case.small_mass_fraction,
        o.finished,
        o.steps,
        o.dt,
        o.rotary_inertia_scale,
        o.max_r_dt,
        o.blowup_step,
        o.half_first_peak / o.w_static,
        o.period / o.exact_period,
        o.w_min,
        o.w_max,
        o.w_mean,
        o.half_first_peak_area,
        o.w_mean_area,
    );
}

fn case(shape: Shape, cells_per_radius: usize, shear: ShearIntegration, scaled: bool) -> Case {
    Case {
        shape,
        cells_per_radius,
        shear,
        scaled,
        periods: 5.0,
        cfl: 0.5,
        spacing: 1.0 / 3.0,
        uncorrected_membrane: false,
        fixed_step: None,
        small_mass_fraction: PlateSettings::default().small_mass_fraction,
    }
}

/// Stable over the run, half the first peak within 5% of `w_s` and the period within 5%.
fn assert_breathes(case: &Case, o: &Outcome) {
    assert!(o.finished, "{case:?}: unstable at step {:?}", o.blowup_step);
    let peak = o.half_first_peak / o.w_static - 1.0;
    let period = o.period / o.exact_period - 1.0;
    assert!(peak.abs() < 0.05, "{case:?}: half first peak off by {peak}");
    assert!(period.abs() < 0.05, "{case:?}: period off by {period}");
    // bounded breathing: no growing mode hides behind the first peak
    assert!(o.w_max < 2.3 && o.w_min > -0.3, "{case:?}: {o:?}");
}

#[test]
fn a_sphere_breathes_as_membrane_theory_with_the_default_shear() {
    for scaled in [false, true] {
        let c = case(Shape::Sphere, 8, ShearIntegration::CellCentre, scaled);
        let o = run(&c);
        print(&c, &o);
        assert_breathes(&c, &o);
    }
}

#[test]
fn a_cylinder_breathes_stably_with_the_default_shear() {
    for scaled in [false, true] {
        let c = case(Shape::Cylinder, 8, ShearIntegration::CellCentre, scaled);
        let o = run(&c);
        print(&c, &o);
        // stable and bounded; the mean displacement drifts outwards by a few tenths of w_s
        // per period (a known limitation, see the module docs), so the period and the peak
        // are reported, not asserted
        assert!(o.finished, "{c:?}: unstable at step {:?}", o.blowup_step);
        assert!(o.w_max < 4.0 && o.w_min > -0.5, "{c:?}: {o:?}");
    }
}

/// The one-cell-long cylinder at R/dx = 16 (points dx/3 apart, half the explicit limit),
/// 2 periods: with the default minimum-mass rule of the gradients it breathes stably,
/// unscaled and scaled; without it, it blows up (unscaled at step 312, scaled at 219).
#[test]
fn the_fine_cylinder_needs_the_minimum_mass_rule_to_stay_stable() {
    for scaled in [false, true] {
        let mut c = case(Shape::Cylinder, 16, ShearIntegration::CellCentre, scaled);
        c.periods = 2.0;
        let o = run(&c);
        print(&c, &o);
        assert!(o.finished, "{c:?}: unstable at step {:?}", o.blowup_step);
        assert!(o.blowup_step.is_none(), "{c:?}: {o:?}");
        assert!(o.w_max < 2.5 && o.w_min > -0.3, "{c:?}: {o:?}");
        c.small_mass_fraction = 0.0;
        let o = run(&c);
        print(&c, &o);
        assert!(!o.finished, "{c:?}: stable without the rule");
    }
}

#[test]
fn the_former_cell_centre_stencil_blows_up_on_a_sphere_where_the_cell_mean_does_not() {
    // R/dx = 12, unscaled: the former stencil's rotation rate grows about tenfold per step
    // within ten steps; the cell mean stays at the size of the breathing motion
    let mut legacy = case(
        Shape::Sphere,
        12,
        ShearIntegration::CellCentreStencil,
        false,
    );
    legacy.spacing = 0.5;
    legacy.periods = 0.1;
    let o = run(&legacy);
    print(&legacy, &o);
    assert!(
        !o.finished && o.blowup_step.is_some_and(|s| s < 30),
        "{o:?}"
    );
    let fixed = Case {
        shear: ShearIntegration::CellCentre,
        ..legacy
    };
    let o = run(&fixed);
    print(&fixed, &o);
    assert!(o.finished && o.max_r_dt < 1e-4, "{o:?}");
}

#[test]
fn curved_plate_results_are_identical_with_one_and_two_threads() {
    let run_with = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let c = case(Shape::Sphere, 8, ShearIntegration::CellCentre, true);
            let mut body = build(&c);
            let dt = 0.5 * body.time_steps().limit();
            let np = body.points.len();
            for _ in 0..100 {
                body.project_to_vertices(None).unwrap();
                let f: Vec<[f64; 3]> = (0..np)
                    .map(|p| {
                        let (a, n) = (body.points.area[p], body.points.normal[p]);
                        [Q * a * n[0], Q * a * n[1], Q * a * n[2]]
                    })
                    .collect();
                body.add_point_forces(&f).unwrap();
                body.advance_vertices(dt, [0.0; 3]);
                body.interpolate_to_points(dt).unwrap();
            }
            (
                body.points.position.clone(),
                body.points.rotation_rate.clone(),
                body.points.stress.clone(),
            )
        })
    };
    let (x1, r1, s1) = run_with(1);
    let (x2, r2, s2) = run_with(2);
    let same3 = |a: &[[f64; 3]], b: &[[f64; 3]]| {
        a.iter()
            .zip(b)
            .all(|(u, v)| (0..3).all(|k| u[k].to_bits() == v[k].to_bits()))
    };
    assert!(same3(&x1, &x2) && same3(&r1, &r2));
    assert!(
        s1.iter()
            .zip(&s2)
            .all(|(a, b)| (0..6).all(|k| a[k].to_bits() == b[k].to_bits()))
    );
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn verify_curved_plates_breathe_as_membrane_theory() {
    for cpr in [8usize, 12, 16] {
        for scaled in [false, true] {
            let c = case(Shape::Sphere, cpr, ShearIntegration::CellCentre, scaled);
            let o = run(&c);
            print(&c, &o);
            assert_breathes(&c, &o);
        }
    }
    for cpr in [8usize, 16] {
        for scaled in [false, true] {
            let c = case(Shape::Cylinder, cpr, ShearIntegration::CellCentre, scaled);
            let o = run(&c);
            print(&c, &o);
            // stable; the period and the peak are reported (the mean radius drifts, see
            // the module docs)
            assert!(o.finished, "{c:?}");
        }
    }
    // the seeding of the coupled inflated-shell case (points dx/2 apart): stable, reported
    for cpr in [8usize, 12, 16] {
        for scaled in [false, true] {
            let mut c = case(Shape::Sphere, cpr, ShearIntegration::CellCentre, scaled);
            c.spacing = 0.5;
            let o = run(&c);
            print(&c, &o);
            assert!(o.finished, "{c:?}");
        }
    }
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn stability_former_cell_centre_stencil_on_a_sphere() {
    // the reproduction of the instability: the former stencil, points dx/2 apart as in the
    // coupled case, 0.2 periods; it must blow up at R/dx 12 and 16 (unscaled and scaled)
    for cpr in [8usize, 12, 16] {
        for scaled in [false, true] {
            let mut c = case(
                Shape::Sphere,
                cpr,
                ShearIntegration::CellCentreStencil,
                scaled,
            );
            c.spacing = 0.5;
            c.periods = 0.2;
            c.uncorrected_membrane = true;
            let o = run(&c);
            print(&c, &o);
            if cpr > 8 {
                assert!(!o.finished, "{c:?}");
            }
            // the cell mean in the same configuration (the rotary inertia scaled to the
            // uncorrected membrane limit), stepped at half the corrected limit: stable
            let probe = build(&c);
            let t = probe.time_steps();
            let hc = t.membrane / probe.membrane_seeding_factor();
            let fixed = Case {
                shear: ShearIntegration::CellCentre,
                scaled: false,
                periods: 2.0,
                uncorrected_membrane: false,
                fixed_step: Some((0.5 * t.limit() / hc, probe.settings.rotary_inertia_scale)),
                ..c
            };
            let o = run(&fixed);
            print(&fixed, &o);
            assert!(o.finished && o.max_r_dt < 1e-3, "{fixed:?}");
        }
    }
}

#[test]
#[ignore = "full size: cargo xtask verify"]
fn stability_membrane_limit_on_a_sphere_predicted_and_observed() {
    // the rotary inertia scaled far up (the rotational mode out of the way), the step
    // a fraction of h_grid / c: the largest stable fraction against the seeding factor
    for cpr in [8usize, 12, 16] {
        let mut pc = case(Shape::Sphere, cpr, ShearIntegration::CellCentre, false);
        pc.spacing = 0.5;
        let probe = build(&pc);
        let factor = probe.membrane_seeding_factor();
        let t = probe.time_steps();
        let hc = t.membrane / factor;
        let scale = 16.0 * (hc / t.rotational).powi(2);
        let mut stable = 0.0f64;
        for f in [1.0, 0.7, 0.5, 0.35, 0.25, 0.18, 0.125, 0.09, 0.0625] {
            let mut c = case(Shape::Sphere, cpr, ShearIntegration::CellCentre, false);
            c.spacing = 0.5;
            c.periods = 1.0;
            c.fixed_step = Some((f, scale));
            let o = run(&c);
            if o.finished && o.max_r_dt < 1e-3 && o.w_max < 3.0 {
                stable = f;
                break;
            }
        }
        println!(
            "verify: sphere R/dx={cpr} points dx/2 apart: membrane limit predicted {factor:.3} h/c \
             (seeding factor), largest stable step tried {stable:.3} h/c"
        );
        // Gershgorin's bound over the vertices holding at least 1% of a mean point's
        // volume: the observed limit (on the coarse list of fractions tried) is at least 80%
        // of the predicted one (at R/dx = 12 it is 0.35 against 0.405: the vertices left out
        // make it slightly optimistic; the coupling applies a safety factor of 0.4 on top)
        assert!(stable >= 0.8 * factor, "{stable} vs {factor}");
    }
}
