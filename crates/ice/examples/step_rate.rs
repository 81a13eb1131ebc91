//! Cell-update rate of the explicit step measured in process CPU time (not wall time), so
//! that a loaded machine does not distort it: `cargo run --release -p ice --example step_rate`.
//! 10 steps; arguments `[materials (1..=3, default 1)] [threads (default 1)] [cells per axis
//! (default 64)]`: one thermal ideal gas, or three ideal gases (gamma 1.4, 1.67, 1.3) mixed in
//! every cell.

use constitutive::{Closure, Eos, IdealGas};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit};

/// User + system CPU seconds of this process (Linux /proc/self/stat, 100 ticks per second).
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = s
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let t = |i: usize| {
        fields
            .get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (t(11) + t(12)) / 100.0
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let nm = args.first().copied().unwrap_or(1).clamp(1, 3);
    let threads = args.get(1).copied().unwrap_or(1).max(1);
    let n = args.get(2).copied().unwrap_or(64).max(2);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let grid = Grid::new([0.0; 3], [1.0; 3], [n; 3]).unwrap();
        let mats: Vec<FluidMaterial> = [1.4, 1.67, 1.3][..nm]
            .iter()
            .enumerate()
            .map(|(k, &g)| {
                let eos = Eos::IdealGas(IdealGas::new(g, 717.5, Closure::Energy).unwrap());
                FluidMaterial::new(format!("gas{k}"), eos)
            })
            .collect();
        let mut s = IceSolver::new(&grid, Boundaries::uniform(BoundaryKind::Wall), mats, IceConfig::default()).unwrap();
        s.initialize(|x| {
            let r = ((x[0] - 0.3).powi(2) + (x[1] - 0.4).powi(2) + (x[2] - 0.5).powi(2)).sqrt();
            let (rho, p) = if r < 0.25 { (1.0, 1e6) } else { (0.125, 1e5) };
            let frac = [1.0 / nm as f64; 3];
            CellInit {
                pressure: p,
                materials: (0..nm)
                    .map(|k| MaterialInit { volume_fraction: frac[k], density: rho * (1.0 + 0.1 * k as f64), velocity: [1.0, 0.0, 0.0] })
                    .collect(),
            }
        })
        .unwrap();
        let dt = 0.5 * s.stable_dt().unwrap();
        s.step_eulerian(dt).unwrap();
        let steps = 10;
        let (c0, w0) = (cpu_seconds(), std::time::Instant::now());
        for _ in 0..steps {
            s.step_eulerian(dt).unwrap();
        }
        let (cpu, wall) = (cpu_seconds() - c0, w0.elapsed().as_secs_f64());
        let updates = (n * n * n * steps) as f64;
        println!("explicit step {n}^3, {nm} material(s), {threads} thread(s): {:.2} M cell-updates per CPU-second ({:.2} M per wall-second)", updates / cpu / 1e6, updates / wall / 1e6);
        // Bytes moved: at least every byte of the state and work arrays read once and written
        // once per step (the face arrays are streamed, neighbours come from cache).
        let bytes = 2.0 * s.memory_per_cell();
        let gbs = bytes * updates / wall / 1e9;
        println!("  {:.0} bytes per cell, >= {bytes:.0} bytes moved per cell-update: {gbs:.1} GB/s, {:.1}% of the 94 GB/s STREAM triad (2 threads)", s.memory_per_cell(), 100.0 * gbs / 94.0);
    });
}
