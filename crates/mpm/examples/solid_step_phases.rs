//! CPU time (of the one worker thread) of the phases of a solid step (10^6 points, S1, lean J2, USL, Dienes) on the
//! benchmark's case: `cargo run --release -p mpm --example solid_step_phases [threads] [dienes|hw|none]
//! [usl|usf|musl] [cells] [steps] [untracked]` (`cells` per axis of the filled box, 2^3 points
//! each; default 50; `steps` timed, default 10, 200 for fewer than 10^5 points; `untracked`:
//! the deformation gradient left alone).

use grid::Grid;
use mpm::shape_functions::Lattice;
use mpm::{
    FrameRotation, IsotropicSolid, SolidBody, SolidPoints, SolidSettings, UpdateOrder,
    VertexConstraints,
};

/// CPU time of the calling thread in seconds (`/proc/thread-self/schedstat`, Linux), so
/// that other load on the machine does not count; 0 where unavailable.
fn thread_cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

fn main() {
    let threads: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    // cells per axis of the filled box (50: 10^6 points; a small box runs from the caches)
    let cells: usize = std::env::args()
        .nth(4)
        .and_then(|s| s.parse().ok())
        .unwrap_or(50);
    let nc = cells + 14;
    let grid = Grid::new([0.0; 3], [1.0; 3], [nc, nc, nc]).expect("grid");
    let lat = Lattice::new(&grid);
    let h = 1.0 / nc as f64;
    let pts = SolidPoints::fill_box(
        &lat,
        [7.0 * h; 3],
        [(7 + cells) as f64 * h; 3],
        [2, 2, 2],
        7800.0,
        |_| true,
        |x| {
            [
                50.0 * (x[1] - 0.5),
                -50.0 * (x[0] - 0.5),
                100.0 * (x[2] - 0.5),
            ]
        },
    )
    .expect("points");
    let rotation = match std::env::args().nth(2).as_deref() {
        Some("none") => FrameRotation::None,
        Some("hw") => FrameRotation::HughesWinget,
        _ => FrameRotation::Dienes,
    };
    let order = match std::env::args().nth(3).as_deref() {
        Some("usf") => UpdateOrder::Usf,
        Some("musl") => UpdateOrder::Musl,
        _ => UpdateOrder::Usl,
    };
    // a sixth argument `untracked`: the deformation gradient left alone
    let track_deformation_gradient = std::env::args().nth(6).as_deref() != Some("untracked");
    let settings = SolidSettings {
        sort_interval: 0,
        rotation,
        order,
        track_deformation_gradient,
        ..SolidSettings::default()
    };
    let n = pts.len();
    let mut body = SolidBody::new(
        &grid,
        pts,
        IsotropicSolid::j2_linear(200e9, 0.3, 1e12, 1e9),
        7800.0,
        settings,
        VertexConstraints::none(grid.num_vertices()),
    )
    .expect("body");
    let dt = body.stable_time_step(0.3);
    // steps timed (after one untimed): the fifth argument, else 200 for a small case, 10
    let steps: usize = std::env::args()
        .nth(5)
        .and_then(|s| s.parse().ok())
        .unwrap_or(if n < 100_000 { 200 } else { 10 });
    // a small case takes less than the clock's resolution per step: its mean over the steps
    let mean = n < 100_000;
    let mut t = [if mean { 0.0 } else { f64::INFINITY }; 4];
    // the mean over the steps of every case (the thread's CPU time advances in scheduler
    // ticks, of a few ms: the fastest step of a large case is rounded to a tick per phase)
    let mut sum = [0.0; 4];
    pool.install(|| {
        for s in 0..=steps {
            let t0 = thread_cpu_seconds();
            body.points.sort_by_cell(&lat);
            let t1 = thread_cpu_seconds();
            body.project_to_vertices(dt, None).expect("project");
            let t2 = thread_cpu_seconds();
            body.advance_vertices(dt, [0.0; 3]);
            let t3 = thread_cpu_seconds();
            body.interpolate_to_points(dt).expect("interpolate");
            let t4 = thread_cpu_seconds();
            if s > 0 {
                let dts = [t1 - t0, t2 - t1, t3 - t2, t4 - t3];
                for (acc, d) in sum.iter_mut().zip(dts) {
                    *acc += d / steps as f64;
                }
                for (acc, d) in t.iter_mut().zip(dts) {
                    *acc = if mean {
                        *acc + d / steps as f64
                    } else {
                        acc.min(d)
                    };
                }
            }
        }
    });
    // a hash of the final state's bits: equal hashes mean the same results bit for bit
    let pts = &body.points;
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    let mut eat = |v: f64| hash = (hash ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
    for p in 0..n {
        pts.position[p].iter().for_each(|&v| eat(v));
        pts.velocity[p].iter().for_each(|&v| eat(v));
        pts.stress[p].iter().for_each(|&v| eat(v));
        pts.deformation_gradient[p]
            .iter()
            .flatten()
            .for_each(|&v| eat(v));
        eat(pts.volume[p]);
        eat(pts.internal_energy[p]);
        eat(pts.history[p].plastic_strain);
    }
    println!("state hash {hash:016x}");
    let per = |x: f64| x / n as f64 * 1e9;
    println!(
        "{threads} threads, {n} points, ns per point-step ({} of {steps} steps): sort {:.1}, project {:.1}, advance {:.1}, interpolate {:.1}; total without sort {:.1} ({:.2} M point-steps/s)",
        if mean { "mean" } else { "fastest" },
        per(t[0]),
        per(t[1]),
        per(t[2]),
        per(t[3]),
        per(t[1] + t[2] + t[3]),
        1e3 / per(t[1] + t[2] + t[3])
    );
    println!(
        "mean of {steps} steps: sort {:.1}, project {:.1}, advance {:.1}, interpolate {:.1}; total without sort {:.1} ({:.2} M point-steps/s)",
        per(sum[0]),
        per(sum[1]),
        per(sum[2]),
        per(sum[3]),
        per(sum[1] + sum[2] + sum[3]),
        1e3 / per(sum[1] + sum[2] + sum[3])
    );
}
