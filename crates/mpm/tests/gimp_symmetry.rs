//! GIMP next to a symmetry plane: the point's support is mirrored across the plane (the
//! ghost vertices' weights folded onto their mirror vertices, vector data reflected), so the
//! half problem must reproduce the full problem, made of the points and their mirror images,
//! to round-off. Across a face that is not a symmetry plane the support may not leave the
//! grid: that stays an error naming the point.

use grid::Grid;
use mpm::shape_functions::Lattice;
use mpm::{
    DomainFaces, FaceCondition, IsotropicSolid, MpmError, ShapeFunction, SolidBody, SolidPoints,
    SolidSettings, VertexConstraints,
};

const A: f64 = 0.5; // half-width of the block along x
const H: f64 = 0.05; // grid spacing

/// Initial velocity: `u_x` odd and `u_y` even in `x`, so the motion is symmetric about x = 0.
fn velocity(x: [f64; 3]) -> [f64; 3] {
    let s = std::f64::consts::PI * x[0] / (2.0 * A);
    [0.4 * s.sin(), 0.25 * s.cos() + 0.1 * (x[1] - 0.5), 0.0]
}

fn settings() -> SolidSettings {
    SolidSettings {
        shape: ShapeFunction::Gimp,
        points_per_cell: [2, 2, 1],
        sort_interval: 0,
        ..SolidSettings::default()
    }
}

/// A block `[x0, A] x [0.3, 0.7]` on a grid from `lower_x`, 2 x 2 points per cell, one cell
/// along z (symmetric there).
fn block(x0: f64, lower_x: f64, faces: DomainFaces) -> SolidBody<IsotropicSolid> {
    let cells_x = ((1.0 - lower_x) / H).round() as usize;
    let grid = Grid::from_spacing([lower_x, 0.0, 0.0], [H; 3], [cells_x, 20, 1]).unwrap();
    let lat = Lattice::new(&grid);
    let pts = SolidPoints::fill_box(
        &lat,
        [x0, 0.3, 0.0],
        [A, 0.7, H],
        [2, 2, 1],
        1000.0,
        |_| true,
        velocity,
    )
    .unwrap();
    let faces = faces.with_inactive_axes_symmetric(&grid);
    SolidBody::new(
        &grid,
        pts,
        IsotropicSolid::elastic(1e5, 0.3),
        1000.0,
        settings(),
        VertexConstraints::from_faces(&grid, &faces),
    )
    .unwrap()
}

#[test]
fn gimp_block_at_a_symmetry_plane_matches_the_full_mirrored_problem() {
    let mut sym = DomainFaces::free();
    sym.lower[0] = FaceCondition::Symmetry;
    let mut half = block(0.0, 0.0, sym);
    let mut full = block(-A, -1.0, DomainFaces::free());
    // the full problem's point for each point of the half problem (same initial position)
    let key = |x: [f64; 3]| {
        [
            (x[0] / H * 4.0).round() as i64,
            (x[1] / H * 4.0).round() as i64,
        ]
    };
    let partner: Vec<usize> = half
        .points
        .position
        .iter()
        .map(|x| {
            full.points
                .position
                .iter()
                .position(|y| key(*y) == key(*x))
                .unwrap()
        })
        .collect();
    assert_eq!(full.points.len(), 2 * half.points.len());
    let start = half.points.position.clone();
    let dt = half.stable_time_step(0.3);
    let steps = 300;
    for _ in 0..steps {
        half.step(dt, [0.0; 3]).unwrap();
        full.step(dt, [0.0; 3]).unwrap();
    }
    // the block has deformed: a comparison of something that moved
    let moved = half
        .points
        .position
        .iter()
        .zip(&start)
        .map(|(x, x0)| (x[0] - x0[0]).abs().max((x[1] - x0[1]).abs()))
        .fold(0.0_f64, f64::max);
    assert!(moved > 0.1 * H, "{moved}");
    let (mut dx, mut du, mut ds) = (0.0_f64, 0.0_f64, 0.0_f64);
    let s_scale = half
        .points
        .stress
        .iter()
        .flat_map(|s| s.iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(s_scale > 0.0);
    for (p, &q) in partner.iter().enumerate() {
        for a in 0..3 {
            dx = dx.max((half.points.position[p][a] - full.points.position[q][a]).abs());
            du = du.max((half.points.velocity[p][a] - full.points.velocity[q][a]).abs());
        }
        for c in 0..6 {
            ds = ds.max((half.points.stress[p][c] - full.points.stress[q][c]).abs() / s_scale);
        }
    }
    println!(
        "verify: GIMP block at a symmetry plane vs the full problem after {steps} steps: max |dx| = {dx:.2e} m, max |du| = {du:.2e} m/s, max |dsigma|/max|sigma| = {ds:.2e}"
    );
    assert!(dx < 1e-12, "{dx}");
    assert!(du < 1e-11, "{du}");
    assert!(ds < 1e-10, "{ds}");
}

#[test]
fn gimp_support_across_a_face_that_is_not_a_symmetry_plane_is_an_error() {
    // the block touches the free face x = 0 and moves away from the grid through it: its
    // first points' supports leave the grid within a step or two
    let mut body = block(0.0, 0.0, DomainFaces::free());
    for u in body.points.velocity.iter_mut() {
        *u = [-0.5, 0.0, 0.0];
    }
    let dt = body.stable_time_step(0.3);
    let mut result = Ok(());
    for _ in 0..20 {
        result = body.step(dt, [0.0; 3]);
        if result.is_err() {
            break;
        }
    }
    match result {
        Err(MpmError::PointOutsideGrid { position, .. }) => assert!(position[0] < H),
        other => panic!("expected PointOutsideGrid, got {other:?}"),
    }
}
