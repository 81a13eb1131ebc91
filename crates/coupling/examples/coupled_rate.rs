//! Cost of the coupled step on the `advect` scene (Uintah MPMICE's `advect`: a copper block
//! and the air around it moving at 10 m/s) at 50^3 cells with 8000 points and at twice the
//! resolution (100^3 cells, 64000 points), in process CPU time, with the time per stage:
//! `cargo run --release -p coupling --example coupled_rate -- [threads (default 1)] [steps]`.
#[path = "../benches/common/advect_scene.rs"]
mod advect_scene;

/// User + system CPU seconds of this process (Linux /proc/self/stat, 100 ticks per second).
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let f: Vec<&str> = s
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let t = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (t(11) + t(12)) / 100.0
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let threads = args.first().copied().unwrap_or(1).max(1);
    let steps = args.get(1).copied().unwrap_or(20).max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        for (n, block) in [(50, 10), (100, 20)] {
            let mut sim = advect_scene::advect_scene(n, block, 4);
            let points = sim.solids[0].body.points.len();
            sim.step_towards(1.0).unwrap();
            let before = sim.stage_seconds().clone();
            let (c0, w0) = (cpu_seconds(), std::time::Instant::now());
            for _ in 0..steps {
                sim.step_towards(1.0).unwrap();
            }
            let (cpu, wall) = (cpu_seconds() - c0, w0.elapsed().as_secs_f64());
            let cells = (n * n * n * steps) as f64;
            println!(
                "advect {n}^3 cells, {points} points, {threads} thread(s): {:.3} M cell-steps per CPU-second ({:.3} M per wall-second); per step {:.1} ns per cell, {:.0} ns per point",
                cells / cpu / 1e6,
                cells / wall / 1e6,
                1e9 * cpu / cells,
                1e9 * cpu / (points * steps) as f64
            );
            let after = sim.stage_seconds();
            let total: f64 = after.total() - before.total();
            for (stage, t) in &after.entries {
                let t0 = before
                    .entries
                    .iter()
                    .find(|e| e.0 == *stage)
                    .map_or(0.0, |e| e.1);
                println!(
                    "  {stage:<36} {:>8.2} ms per step ({:4.1}%)",
                    1e3 * (t - t0) / steps as f64,
                    100.0 * (t - t0) / total
                );
            }
        }
    });
}
