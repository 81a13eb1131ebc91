//! Where the 1D bar of the verification (Bardenhagen 2002 section 4.2: L = 25, E = 100,
//! rho = 1, fixed at x = 0, free at x = L, v(x, 0) = 0.1 sin(pi x / (2L)), 2 points per cell)
//! gains or loses energy over 10 periods: the change of the total energy (kinetic + the
//! integrated stress power) summed over the steps by what reaches the free end's vertices
//! at the end of the step: the last point beyond x = L (alone in the cell beyond the body's
//! initial end), the last point alone in the end cell `[L - h, L]` (the one before it has
//! crossed x = L - h), or more points in the end cell.
//!
//! `cargo run --release -p mpm --example bar_free_end_energy [cells per length] [usf|usl|musl]
//! [flip fraction] [cfl] [points per cell along x] [s1|gimp]` (defaults 100, usf, 1, 0.2, 2,
//! s1).

use grid::Grid;
use mpm::shape_functions::Lattice;
use mpm::{
    DomainFaces, FaceCondition, IsotropicSolid, ShapeFunction, SolidBody, SolidPoints,
    SolidSettings, UpdateOrder, VertexConstraints,
};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cells_per_length: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(100);
    let order = match args.get(2).map(String::as_str) {
        Some("usl") => UpdateOrder::Usl,
        Some("musl") => UpdateOrder::Musl,
        _ => UpdateOrder::Usf,
    };
    let flip: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let cfl: f64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(0.2);
    let per_cell: usize = args.get(5).and_then(|s| s.parse().ok()).unwrap_or(2);
    let shape = match args.get(6).map(String::as_str) {
        Some("gimp") => ShapeFunction::Gimp,
        _ => ShapeFunction::Linear,
    };
    let length = 25.0;
    let h = length / cells_per_length as f64;
    let cells_x = cells_per_length + cells_per_length / 5;
    // GIMP: one cell of grid below the fixed end, whose two vertex planes (x = -h, 0) are
    // held, so that the first points' supports stay inside the grid
    let gimp = shape == ShapeFunction::Gimp;
    let below = if gimp { 1 } else { 0 };
    let grid = Grid::from_spacing(
        [-(below as f64) * h, 0.0, 0.0],
        [h, h, h],
        [cells_x + below, 1, 1],
    )
    .expect("grid");
    let lat = Lattice::new(&grid);
    let pts = SolidPoints::fill_box(
        &lat,
        [0.0; 3],
        [length, h, h],
        [per_cell, 1, 1],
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
    .expect("points");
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
                        .expect("vertex");
                }
            }
        }
    }
    let settings = SolidSettings {
        flip_fraction: flip,
        order,
        points_per_cell: [per_cell, 1, 1],
        shape,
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
    .expect("body");
    let dt = body.stable_time_step(cfl);
    let steps = (100.0 / dt).ceil() as usize;
    let energy =
        |b: &SolidBody<IsotropicSolid>| b.points.kinetic_energy() + b.points.strain_energy();
    let e0 = energy(&body);
    let n = body.points.len();
    let mut e = e0;
    let mut change = [0.0; 3];
    let mut count = [0usize; 3];
    for _ in 0..steps {
        body.step(dt, [0.0; 3]).expect("step");
        let e1 = energy(&body);
        let last = body.points.position[n - 1][0];
        let before = body.points.position[n - 2][0];
        let state = if last > length {
            0
        } else if before < length - h {
            1
        } else {
            2
        };
        change[state] += (e1 - e) / e0;
        count[state] += 1;
        e = e1;
    }
    println!(
        "N={cells_per_length} ({per_cell} points per cell, {shape:?}) {order:?} flip {flip} CFL {cfl}: energy drift over 10 periods {:+.3e}; of it with the last point beyond x = L {:+.3e} ({} steps), alone in the end cell {:+.3e} ({} steps), more points in the end cell {:+.3e} ({} steps)",
        (e - e0) / e0,
        change[0],
        count[0],
        change[1],
        count[1],
        change[2],
        count[2]
    );
}
