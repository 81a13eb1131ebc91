//! Point-updates per second (points x steps / s) of one explicit step: 10^6 solid points in
//! 3D (S1, J2 stress update, USL, Dienes rotation; with the deformation gradient tracked,
//! the default, and untracked, as the app's scenes run) and plate points with 5 layers
//! (plane-stress J2), on 1 and 2 threads.

use std::hint::black_box;
use std::time::Duration;

use constitutive::SolidModel;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use grid::Grid;
use mpm::shape_functions::Lattice;
use mpm::{
    FrameRotation, IsotropicSolid, LayerPlacement, Layers, PlateBody, PlatePoints, PlateSettings,
    SolidBody, SolidPoints, SolidSettings, StressUpdate, VertexConstraints,
};

fn solid_body<M: StressUpdate + Clone>(
    model: M,
    rotation: FrameRotation,
    track_deformation_gradient: bool,
) -> SolidBody<M> {
    // 50^3 cells filled with 2^3 points each = 10^6 points, in a 64^3 grid
    let grid = Grid::new([0.0; 3], [1.0; 3], [64, 64, 64]).unwrap();
    let lat = Lattice::new(&grid);
    let h = 1.0 / 64.0;
    let lo = 7.0 * h;
    let hi = 57.0 * h;
    let pts = SolidPoints::fill_box(
        &lat,
        [lo; 3],
        [hi; 3],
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
    .unwrap();
    let settings = SolidSettings {
        rotation,
        track_deformation_gradient,
        ..SolidSettings::default()
    };
    SolidBody::new(
        &grid,
        pts,
        model,
        7800.0,
        settings,
        VertexConstraints::none(grid.num_vertices()),
    )
    .unwrap()
}

fn plate_body() -> PlateBody<SolidModel> {
    // 256 x 256 cells with 2 x 2 points = 262144 plate points, 5 Gauss layers
    let n = 256;
    let h = 1.0 / n as f64;
    let grid = Grid::from_spacing([0.0; 3], [h; 3], [n + 8, n + 8, 8]).unwrap();
    let mut pts = PlatePoints::new(Layers::new(LayerPlacement::Gauss, 5).unwrap());
    for j in 0..2 * n {
        for i in 0..2 * n {
            let x = [
                (4.0 + (i as f64 + 0.5) / 2.0) * h,
                (4.0 + (j as f64 + 0.5) / 2.0) * h,
                4.5 * h,
            ];
            let v = [0.0, 0.0, (x[0] * 7.0).sin() * (x[1] * 5.0).sin()];
            pts.push(2700.0, h * h / 4.0, 0.002, x, v, [0.0, 0.0, 1.0])
                .unwrap();
        }
    }
    let model = SolidModel::j2(70e9, 0.33, 250e6, 1e9).unwrap();
    let mut body = PlateBody::new(
        &grid,
        pts,
        model,
        2700.0,
        PlateSettings::default(),
        VertexConstraints::none(grid.num_vertices()),
    )
    .unwrap();
    body.settings.rotary_inertia_scale = body.time_steps().scale_to_membrane(1.0);
    body
}

/// CPU time of this process (user + system) in seconds, from `/proc/self/stat` (clock
/// ticks of 1/100 s); `None` where that file does not exist.
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// Point-steps per CPU-second over `steps` steps (the machine may be shared: wall time
/// alone then understates the rate).
fn report_cpu_rate(name: &str, threads: usize, points: usize, steps: usize, run: impl FnOnce()) {
    let (Some(t0), w0) = (process_cpu_seconds(), std::time::Instant::now()) else {
        return;
    };
    run();
    if let Some(t1) = process_cpu_seconds() {
        let cpu = t1 - t0;
        let wall = w0.elapsed().as_secs_f64();
        let work = (points * steps) as f64;
        println!(
            "cpu: {name} {threads} threads: {:.3} M point-steps per CPU-second, {:.3} M per wall-second ({steps} steps, {cpu:.2} s CPU, {wall:.2} s wall)",
            work / cpu / 1e6,
            work / wall / 1e6
        );
    }
}

fn bench(c: &mut Criterion) {
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut group = c.benchmark_group(format!("point_steps_{threads}_threads"));
        group.sample_size(10);
        group.warm_up_time(Duration::from_secs(1));
        group.measurement_time(Duration::from_secs(6));
        {
            // (name, rotation, the lean J2 of this crate or the constitutive crate's, F
            // tracked)
            let cases: Vec<(&str, FrameRotation, bool, bool)> = vec![
                (
                    "solid_1e6_S1_J2lean_USL_Dienes",
                    FrameRotation::Dienes,
                    true,
                    true,
                ),
                (
                    "solid_1e6_S1_J2lean_USL_Dienes_untrackedF",
                    FrameRotation::Dienes,
                    true,
                    false,
                ),
                (
                    "solid_1e6_S1_J2lean_USL_HughesWinget",
                    FrameRotation::HughesWinget,
                    true,
                    true,
                ),
                (
                    "solid_1e6_S1_J2constitutive_USL_Dienes",
                    FrameRotation::Dienes,
                    false,
                    true,
                ),
            ];
            for (name, rotation, lean, track) in cases {
                if lean {
                    let mut body = solid_body(
                        IsotropicSolid::j2_linear(200e9, 0.3, 1e12, 1e9),
                        rotation,
                        track,
                    );
                    let dt = body.stable_time_step(0.3);
                    report_cpu_rate(name, threads, body.points.len(), 10, || {
                        pool.install(|| {
                            for _ in 0..10 {
                                body.step(dt, [0.0; 3]).unwrap();
                            }
                        })
                    });
                    group.throughput(Throughput::Elements(body.points.len() as u64));
                    group.bench_function(name, |b| {
                        b.iter(|| pool.install(|| body.step(black_box(dt), [0.0; 3]).unwrap()))
                    });
                } else {
                    let mut body = solid_body(
                        SolidModel::j2(200e9, 0.3, 1e12, 1e9).unwrap(),
                        rotation,
                        track,
                    );
                    let dt = body.stable_time_step(0.3);
                    report_cpu_rate(name, threads, body.points.len(), 5, || {
                        pool.install(|| {
                            for _ in 0..5 {
                                body.step(dt, [0.0; 3]).unwrap();
                            }
                        })
                    });
                    group.throughput(Throughput::Elements(body.points.len() as u64));
                    group.bench_function(name, |b| {
                        b.iter(|| pool.install(|| body.step(black_box(dt), [0.0; 3]).unwrap()))
                    });
                }
            }
            let mut plate = plate_body();
            let dt = 0.5 * plate.time_steps().limit();
            report_cpu_rate(
                "plate_262k_5layers_J2constitutive",
                threads,
                plate.points.len(),
                5,
                || {
                    pool.install(|| {
                        for _ in 0..5 {
                            plate.step(dt, [0.0; 3]).unwrap();
                        }
                    })
                },
            );
            group.throughput(Throughput::Elements(plate.points.len() as u64));
            group.bench_function("plate_262k_5layers_J2constitutive", |b| {
                b.iter(|| pool.install(|| plate.step(black_box(dt), [0.0; 3]).unwrap()))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
