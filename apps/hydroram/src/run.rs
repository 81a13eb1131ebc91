//! The time loop of `hydroram run`: steps the assembled [`coupling::Simulation`] to the scene's
//! end time with [`coupling::Simulation::step_towards`], landing exactly on every output time,
//! and writes
//!
//! - `DIR/probes.csv`: one row per probe time ([`output::probes::ProbeWriter`]);
//! - `DIR/energy.csv`: at the same times, the energy account: kinetic and internal energy of
//!   the fluids and of each solid and plate (by name), their sum, and the ledger's energy
//!   imbalance (what the named sources do not explain: `<= 0` dissipated and not stored,
//!   `> 0` created, an error), so that its history shows when and where energy goes;
//! - `DIR/fields_NNNN.vti` (cell fields: mixture density, velocity, pressure, each fluid's
//!   volume fraction), with solids `DIR/fields_NNNN_points.vtp` (point positions, velocity,
//!   mass, body index), with plates `DIR/fields_NNNN_plates.vtp` (mid-surface positions,
//!   velocity, normal, rotation rate, thickness, mass, plastic strain, failed, plate index),
//!   and `DIR/fields.pvd` listing the cell files with their times;
//! - `DIR/checkpoint.ckpt` at every checkpoint time, and after a step failed every retry
//!   ([`crate::restart`]): the whole state, so that `hydroram resume` continues the run from
//!   it and produces the same numbers as the uninterrupted run, bit for bit (an interrupted
//!   run loses at most one checkpoint interval).
//!
//! A resumed run ([`RunOptions::resume`]) restores the checkpoint into the freshly assembled
//! simulation, keeps the probe rows and field files up to the checkpoint's time (later ones,
//! written before the interruption, are dropped or overwritten) and continues.
//!
//! A progress line goes to stderr every `progress_every` steps; the summary at the end gives
//! steps, wall time, how often each stage limited the step, and the conservation totals.

use crate::gauges::Gauges;
use crate::restart::{self, OutputProgress};
use coupling::Simulation;
use output::probes::ProbeWriter;
use output::vtk::{self, Field, UniformGrid};
use scene::{Interval, Scene};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of a run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory.
    pub out_dir: PathBuf,
    /// A progress line every this many steps (0: none).
    pub progress_every: usize,
    /// Continue from `out_dir/checkpoint.ckpt` instead of starting at t = 0.
    pub resume: bool,
    /// Stop after this many steps (counted from t = 0) without writing anything more, as an
    /// interrupted run would; `resume` then continues from the last checkpoint.
    pub stop_after_steps: Option<usize>,
}

/// What a finished run did.
#[derive(Debug, Clone)]
pub struct RunSummary {
    /// Steps taken.
    pub steps: usize,
    /// Simulated time reached (s).
    pub time: f64,
    /// Wall-clock time of the loop (s).
    pub wall_seconds: f64,
    /// How many steps each stage limited.
    pub limited_by: BTreeMap<String, usize>,
    /// Retried attempts.
    pub retries: usize,
    /// Field files written (relative names).
    pub field_files: Vec<String>,
    /// Probe rows written.
    pub probe_rows: usize,
    /// Checkpoints written.
    pub checkpoints: usize,
    /// The conservation ledger's summary.
    pub conservation: String,
    /// Wall-clock seconds per stage of the step (of this session of the run).
    pub stage_seconds: Vec<(String, f64)>,
}

impl std::fmt::Display for RunSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "run summary: {} steps to t = {:e} s in {:.3} s wall time ({} retried attempts)",
            self.steps, self.time, self.wall_seconds, self.retries
        )?;
        let total: f64 = self.stage_seconds.iter().map(|e| e.1).sum();
        if total > 0.0 {
            writeln!(f, "  wall time per stage:")?;
            for (stage, t) in &self.stage_seconds {
                writeln!(f, "    {stage}: {t:.3} s ({:.1}%)", 100.0 * t / total)?;
            }
        }
        writeln!(f, "  time step limited by:")?;
        for (k, n) in &self.limited_by {
            writeln!(f, "    {k}: {n} steps")?;
        }
        writeln!(
            f,
            "  output: {} field files, {} probe rows, {} checkpoints",
            self.field_files.len(),
            self.probe_rows,
            self.checkpoints
        )?;
        for l in self.conservation.lines() {
            writeln!(f, "  {l}")?;
        }
        Ok(())
    }
}

/// Times at which an interval is due over `(0, end]` (t = 0 is written separately).
struct Schedule {
    every: Option<f64>,
    each_step: bool,
    next: f64,
}

impl Schedule {
    fn new(i: &Interval, end: f64) -> Schedule {
        let (every, each_step) = match i {
            Interval::EveryStep => (None, true),
            Interval::Every(dt) => (Some(*dt), false),
            Interval::Count(n) => (Some(end / (*n).max(1) as f64), false),
            Interval::Never => (None, false),
        };
        Schedule {
            every,
            each_step,
            next: every.unwrap_or(f64::INFINITY),
        }
    }

    fn active(&self) -> bool {
        self.each_step || self.every.is_some()
    }

    /// A restart at `t`: the next output is the first one after `t`.
    fn skip_to(&mut self, t: f64) {
        if let Some(dt) = self.every {
            while self.next <= t * (1.0 + 1e-9) {
                self.next += dt;
            }
        }
    }

    /// Whether output is due at `t`; advances past it.
    fn due(&mut self, t: f64) -> bool {
        if self.each_step {
            return true;
        }
        let Some(dt) = self.every else { return false };
        if t >= self.next * (1.0 - 1e-9) {
            while self.next <= t * (1.0 + 1e-9) {
                self.next += dt;
            }
            true
        } else {
            false
        }
    }
}

/// One row of `energy.csv`: kinetic and internal energy of each component, their sum, the
/// ledger's energy imbalance.
fn energy_row(sim: &Simulation) -> Vec<f64> {
    let parts = sim.totals_by_component();
    let total: f64 = parts.iter().map(|(_, t)| t.energy()).sum();
    parts
        .iter()
        .flat_map(|(_, t)| [t.kinetic_energy, t.internal_energy])
        .chain([total, sim.ledger().energy_imbalance()])
        .collect()
}

fn io(e: output::OutputError) -> String {
    e.to_string()
}

/// The name of the `n`-th cell field file.
fn field_file_name(n: usize) -> String {
    format!("fields_{n:04}.vti")
}

fn write_fields(sim: &Simulation, dir: &Path, n: usize) -> Result<String, String> {
    let g = sim.grid();
    let grid = UniformGrid {
        lower: g.lower(),
        spacing: g.spacing(),
        cells: g.cells(),
    };
    let name = field_file_name(n);
    let mut owned: Vec<(String, usize, Vec<f64>)> = Vec::new();
    if let Some(ice) = &sim.ice {
        let nc = g.num_cells();
        owned.push((
            "density".into(),
            1,
            (0..nc).map(|c| ice.density(c)).collect(),
        ));
        owned.push((
            "velocity".into(),
            3,
            (0..nc).flat_map(|c| ice.velocity(c)).collect(),
        ));
        owned.push((
            "pressure".into(),
            1,
            (0..nc).map(|c| ice.pressure(c)).collect(),
        ));
        for (k, m) in ice.materials().iter().enumerate() {
            owned.push((
                format!("volume_fraction_{}", m.name),
                1,
                (0..nc).map(|c| ice.volume_fraction(k, c)).collect(),
            ));
        }
    }
    let fields: Vec<Field<'_>> = owned
        .iter()
        .map(|(name, components, values)| Field {
            name,
            components: *components,
            values,
        })
        .collect();
    let text = vtk::image_data(&grid, &fields).map_err(io)?;
    vtk::write_text(&dir.join(&name), &text).map_err(io)?;
    if !sim.solids.is_empty() {
        let (mut x, mut u, mut m, mut body) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (b, solid) in sim.solids.iter().enumerate() {
            let p = &solid.body.points;
            for i in 0..p.len() {
                x.extend_from_slice(&p.position[i]);
                u.extend_from_slice(&p.velocity[i]);
                m.push(p.mass[i]);
                body.push(b as f64);
            }
        }
        let f = [
            Field {
                name: "velocity",
                components: 3,
                values: &u,
            },
            Field {
                name: "mass",
                components: 1,
                values: &m,
            },
            Field {
                name: "body",
                components: 1,
                values: &body,
            },
        ];
        let text = vtk::poly_points(&x, &f).map_err(io)?;
        vtk::write_text(&dir.join(format!("fields_{n:04}_points.vtp")), &text).map_err(io)?;
    }
    if !sim.plates.is_empty() {
        write_plate_points(sim, &dir.join(format!("fields_{n:04}_plates.vtp")))?;
    }
    Ok(name)
}

/// The plate points of every plate: mid-surface position, velocity, normal, rotation rate,
/// thickness, mass, the largest equivalent plastic strain over the layers, whether the point
/// has failed (every layer), and the plate's index.
fn write_plate_points(sim: &Simulation, path: &Path) -> Result<(), String> {
    let mut x = Vec::new();
    let mut cols: [Vec<f64>; 8] = Default::default();
    for (b, plate) in sim.plates.iter().enumerate() {
        let p = &plate.body.points;
        let nl = p.num_layers();
        for i in 0..p.len() {
            x.extend_from_slice(&p.position[i]);
            cols[0].extend_from_slice(&p.velocity[i]);
            cols[1].extend_from_slice(&p.normal[i]);
            cols[2].extend_from_slice(&p.rotation_rate[i]);
            cols[3].push(p.thickness[i]);
            cols[4].push(p.mass[i]);
            cols[5].push(
                p.history[i * nl..(i + 1) * nl]
                    .iter()
                    .map(|h| h.plastic_strain)
                    .fold(0.0, f64::max),
            );
            cols[6].push(if p.failed[i] { 1.0 } else { 0.0 });
            cols[7].push(b as f64);
        }
    }
    let names = [
        ("velocity", 3),
        ("normal", 3),
        ("rotation_rate", 3),
        ("thickness", 1),
        ("mass", 1),
        ("plastic_strain", 1),
        ("failed", 1),
        ("plate", 1),
    ];
    let f: Vec<Field<'_>> = names
        .iter()
        .zip(&cols)
        .map(|((name, components), values)| Field {
            name,
            components: *components,
            values,
        })
        .collect();
    let text = vtk::poly_points(&x, &f).map_err(io)?;
    vtk::write_text(path, &text).map_err(io)
}

/// Runs `sim` to the scene's end time, writing into `opts.out_dir`.
///
/// # Errors
/// A message naming what failed: an output file, or the step (with the cell or point and its
/// state, after a checkpoint of the last good state was written).
pub fn run(
    s: &Scene,
    sim: &mut Simulation,
    plate_of: &[(usize, String)],
    opts: &RunOptions,
    log: &mut dyn std::io::Write,
) -> Result<RunSummary, String> {
    let mut gauges = Gauges::new(s, sim, plate_of);
    let dir = &opts.out_dir;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let end = s.end_time;
    let mut probes_at = Schedule::new(&s.output.probes, end);
    let mut fields_at = Schedule::new(&s.output.fields, end);
    let mut ckpt_at = Schedule::new(&s.output.checkpoints, end);
    let names: Vec<String> = s
        .probes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            p.written_name()
                .map(str::to_string)
                .unwrap_or_else(|| p.default_name(i))
        })
        .collect();
    let ckpt_path = dir.join("checkpoint.ckpt");
    let probes_path = dir.join("probes.csv");
    let energy_path = dir.join("energy.csv");
    let want_probes = !s.probes.is_empty() && probes_at.active();
    let energy_names: Vec<String> = sim
        .totals_by_component()
        .iter()
        .flat_map(|(c, _)| [format!("{c} kinetic"), format!("{c} internal")])
        .chain(["energy".to_string(), "energy imbalance".to_string()])
        .collect();
    let mut energy_log: Option<ProbeWriter>;
    let (mut probes, mut probe_rows, mut fields, mut checkpoints);
    if opts.resume {
        let done = restart::restore(sim, &ckpt_path)?;
        gauges.restart(sim);
        let t = sim.time();
        // The schedules continue after the checkpoint's time.
        for sch in [&mut probes_at, &mut fields_at, &mut ckpt_at] {
            sch.skip_to(t);
        }
        probes = if want_probes {
            Some(ProbeWriter::resume(&probes_path, &names, t).map_err(io)?)
        } else {
            None
        };
        energy_log = if probes_at.active() {
            Some(ProbeWriter::resume(&energy_path, &energy_names, t).map_err(io)?)
        } else {
            None
        };
        probe_rows = done.probe_rows;
        fields = done
            .field_times
            .iter()
            .enumerate()
            .map(|(n, &ft)| (ft, field_file_name(n)))
            .collect::<Vec<_>>();
        if fields_at.active() {
            vtk::write_text(&dir.join("fields.pvd"), &vtk::collection(&fields)).map_err(io)?;
        }
        // The checkpoint being resumed from counts as written.
        checkpoints = done.checkpoints + 1;
        let _ = writeln!(
            log,
            "resuming from {} at t = {t:e} s, step {}",
            ckpt_path.display(),
            sim.steps()
        );
    } else {
        probes = if want_probes {
            Some(ProbeWriter::create(&probes_path, &names).map_err(io)?)
        } else {
            None
        };
        energy_log = if probes_at.active() {
            Some(ProbeWriter::create(&energy_path, &energy_names).map_err(io)?)
        } else {
            None
        };
        if let Some(w) = &mut energy_log {
            w.record(0.0, &energy_row(sim)).map_err(io)?;
        }
        probe_rows = 0;
        fields = Vec::new();
        checkpoints = 0;
        if let Some(w) = &mut probes {
            w.record(0.0, &gauges.values(sim)).map_err(io)?;
            probe_rows += 1;
        }
        if fields_at.active() {
            let f = write_fields(sim, dir, 0)?;
            fields.push((0.0, f));
            vtk::write_text(&dir.join("fields.pvd"), &vtk::collection(&fields)).map_err(io)?;
        }
    }
    let progress =
        |probe_rows: usize, fields: &[(f64, String)], checkpoints: usize| OutputProgress {
            probe_rows,
            field_times: fields.iter().map(|(t, _)| *t).collect(),
            checkpoints,
        };
    let mut limited: BTreeMap<String, usize> = BTreeMap::new();
    let start = Instant::now();
    while sim.time() < end * (1.0 - 1e-12) {
        let target = [probes_at.next, fields_at.next, ckpt_at.next]
            .into_iter()
            .fold(end, f64::min);
        let summary = match sim.step_towards(target) {
            Ok(st) => st.clone(),
            Err(e @ coupling::CouplingError::RetryReplay { .. }) => {
                // the state is not one the run passed through: the last checkpoint stays
                return Err(format!(
                    "{e}; the last checkpoint ({}) is left as it was",
                    ckpt_path.display()
                ));
            }
            Err(e) => {
                let saved =
                    restart::write(sim, &progress(probe_rows, &fields, checkpoints), &ckpt_path)
                        .map(|()| format!("the last good state is in {}", ckpt_path.display()))
                        .unwrap_or_else(|c| format!("and the checkpoint failed too: {c}"));
                return Err(format!("{e}; {saved}"));
            }
        };
        gauges.after_step(sim, summary.dt);
        *limited.entry(summary.limited_by.clone()).or_default() += 1;
        let t = sim.time();
        let n = sim.steps();
        if opts.progress_every > 0 && n.is_multiple_of(opts.progress_every) {
            let _ = writeln!(
                log,
                "step {n}: t = {t:.6e} s of {end:.6e} ({:.1}%), dt = {:.3e} s limited by {}, wall {:.1} s",
                100.0 * t / end,
                summary.dt,
                summary.limited_by,
                start.elapsed().as_secs_f64()
            );
        }
        if probes_at.active() && probes_at.due(t) {
            if let Some(w) = &mut probes {
                w.record(t, &gauges.values(sim)).map_err(io)?;
                probe_rows += 1;
            }
            if let Some(w) = &mut energy_log {
                w.record(t, &energy_row(sim)).map_err(io)?;
            }
        }
        if fields_at.due(t) {
            let f = write_fields(sim, dir, fields.len())?;
            fields.push((t, f));
            vtk::write_text(&dir.join("fields.pvd"), &vtk::collection(&fields)).map_err(io)?;
        }
        if ckpt_at.due(t) {
            restart::write(sim, &progress(probe_rows, &fields, checkpoints), &ckpt_path)?;
            checkpoints += 1;
        }
        if opts.stop_after_steps.is_some_and(|k| n >= k) {
            let _ = writeln!(log, "stopped after step {n} (--stop-after-steps)");
            break;
        }
    }
    Ok(RunSummary {
        steps: sim.steps(),
        time: sim.time(),
        wall_seconds: start.elapsed().as_secs_f64(),
        limited_by: limited,
        retries: sim.retries(),
        field_files: fields.into_iter().map(|(_, f)| f).collect(),
        probe_rows,
        checkpoints,
        conservation: sim.ledger().summary(),
        stage_seconds: sim
            .stage_seconds()
            .entries
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect(),
    })
}
