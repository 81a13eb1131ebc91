//! One Eulerian step at 64^3 and 128^3 with 1 and 3 materials on 1 and 2 threads (explicit),
//! and the implicit step at 64^3 at its own (advective) step with both preconditioners. Throughput is reported in cell-updates per second counted
//! per material (cells x materials per step). Memory per cell and the implicit solver's
//! iterations are printed once per case. Run: `cargo bench -p ice --bench ice_step`.

use constitutive::{Closure, Eos, IdealGas, StiffenedGas};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use grid::{Boundaries, BoundaryKind, Grid};
use ice::{
    CellInit, FluidMaterial, IceConfig, IceSolver, MaterialInit, PressureFormulation,
    PressurePreconditioner,
};
use std::time::Duration;

fn solver(n: usize, materials: usize, config: IceConfig) -> IceSolver {
    let gentle = matches!(config.pressure, PressureFormulation::Implicit { .. });
    let grid = Grid::new([0.0; 3], [1.0; 3], [n; 3]).unwrap();
    let gas = |g: f64| Eos::IdealGas(IdealGas::new(g, 717.5, Closure::Energy).unwrap());
    let water = Eos::StiffenedGas(StiffenedGas::new(4.4, 6e8, 4186.0, Closure::Energy).unwrap());
    let mats = match materials {
        1 => vec![FluidMaterial::new("gas", gas(1.4))],
        _ => vec![
            FluidMaterial::new("water", water),
            FluidMaterial::new("air", gas(1.4)),
            FluidMaterial::new("helium", gas(1.67)),
        ],
    };
    let nm = mats.len();
    let mut s =
        IceSolver::new(&grid, Boundaries::uniform(BoundaryKind::Wall), mats, config).unwrap();
    s.initialize(|x| {
        let r = ((x[0] - 0.3).powi(2) + (x[1] - 0.4).powi(2) + (x[2] - 0.5).powi(2)).sqrt();
        if gentle {
            // Low-Mach case for the implicit form: a 1% pressure bump in air moving at 1 m/s.
            let p = 1e5 * (1.0 + 0.01 * (-r * r / 0.01).exp());
            return CellInit {
                pressure: p,
                materials: vec![MaterialInit {
                    volume_fraction: 1.0,
                    density: 1.2,
                    velocity: [1.0, 0.0, 0.0],
                }],
            };
        }
        if nm == 1 {
            let (rho, p) = if r < 0.25 { (1.0, 1e6) } else { (0.125, 1e5) };
            return CellInit {
                pressure: p,
                materials: vec![MaterialInit {
                    volume_fraction: 1.0,
                    density: rho,
                    velocity: [1.0, 0.0, 0.0],
                }],
            };
        }
        // Water drop, a helium bubble and air: every cell holds all three materials (fractions
        // at least 1e-3), the worst case of the multi-material path.
        let rh = ((x[0] - 0.7).powi(2) + (x[1] - 0.6).powi(2) + (x[2] - 0.5).powi(2)).sqrt();
        let fw: f64 = if r < 0.25 { 0.998 } else { 0.001 };
        let fh: f64 = if rh < 0.2 && r >= 0.25 { 0.998 } else { 0.001 };
        let fa = 1.0 - fw - fh;
        let m = |f: f64, rho: f64| MaterialInit {
            volume_fraction: f,
            density: rho,
            velocity: [1.0, 0.0, 0.0],
        };
        CellInit {
            pressure: 1e5,
            materials: vec![m(fw, 1000.0), m(fa, 1.2), m(fh, 0.17)],
        }
    })
    .unwrap();
    s
}

fn bench_explicit(c: &mut Criterion) {
    for n in [64usize, 128] {
        for materials in [1usize, 3] {
            for threads in [1usize, 2] {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let mut s = pool.install(|| solver(n, materials, IceConfig::default()));
                let dt = pool.install(|| s.stable_dt().unwrap()) * 0.5;
                pool.install(|| s.step_eulerian(dt).unwrap());
                // Bytes moved per cell-update: at least every byte of the state and work
                // arrays read once and written once per step; the implied bandwidth is that
                // times criterion's throughput / materials, against the machine's 94 GB/s.
                eprintln!(
                    "ice explicit {n}^3, {materials} material(s): {:.0} bytes per cell, >= {:.0} bytes moved per cell-update",
                    s.memory_per_cell(),
                    2.0 * s.memory_per_cell()
                );
                let mut g = c.benchmark_group(format!("ice explicit step {n}^3"));
                g.sample_size(10)
                    .warm_up_time(Duration::from_secs(1))
                    .measurement_time(Duration::from_secs(if n == 128 { 20 } else { 8 }));
                g.throughput(Throughput::Elements((n * n * n * materials) as u64));
                g.bench_function(
                    format!("{materials} material(s), {threads} thread(s)"),
                    |b| b.iter(|| pool.install(|| s.step_eulerian(dt).unwrap())),
                );
                g.finish();
            }
        }
    }
}

fn bench_implicit(c: &mut Criterion) {
    let n = 64;
    let all = [
        PressurePreconditioner::Multigrid,
        PressurePreconditioner::Jacobi,
        PressurePreconditioner::Line,
    ];
    for preconditioner in all {
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let cfg = IceConfig {
                pressure: PressureFormulation::Implicit {
                    tolerance: 1e-10,
                    max_iterations: 5000,
                    preconditioner,
                },
                ..IceConfig::default()
            };
            let mut s = pool.install(|| solver(n, 1, cfg));
            // The implicit formulation's own (advective) step, against the acoustic one.
            let lim = pool.install(|| s.dt_limits().unwrap());
            let dt = pool.install(|| s.stable_dt().unwrap());
            let r = pool.install(|| s.step_eulerian(dt).unwrap());
            eprintln!(
                "ice implicit {n}^3 {preconditioner:?}, {threads} thread(s): dt = {dt:.3e} s = {:.1} acoustic steps (acoustic Courant {:.1}): {} CG iterations per solve (relative residual {:.1e}), {:.0} bytes per cell",
                dt / lim.acoustic,
                dt / lim.acoustic * s.config().cfl,
                r.pressure_iterations,
                r.pressure_residual,
                s.memory_per_cell()
            );
            // The line preconditioner is for 1D (exact there); in 3D its iterations are printed
            // but its steps (several seconds) are not timed.
            if preconditioner == PressurePreconditioner::Line {
                continue;
            }
            let mut g = c.benchmark_group(format!("ice implicit step {n}^3"));
            g.sample_size(10)
                .warm_up_time(Duration::from_secs(1))
                .measurement_time(Duration::from_secs(10));
            g.throughput(Throughput::Elements((n * n * n) as u64));
            g.bench_function(
                format!("1 material, {preconditioner:?}, {threads} thread(s)"),
                |b| b.iter(|| pool.install(|| s.step_eulerian(dt).unwrap())),
            );
            g.finish();
        }
    }
}

criterion_group!(benches, bench_explicit, bench_implicit);
criterion_main!(benches);
