//! Restart files: everything a run needs to continue exactly where a checkpoint left it, in an
//! [`output::checkpoint::Checkpoint`] (named arrays, versioned and checksummed, written to a
//! temporary file and renamed, so an interruption while writing leaves the previous one).
//!
//! Contents: the loop's counters and conservation ledger ([`coupling::RunCounters`],
//! [`coupling::conservation::ConservationLedger`]), the Eulerian conserved state with its
//! pressure (the next equilibration's starting guess) and accumulated boundary impulse, every
//! solid body's points (mass, volume, position, velocity, stress, deformation gradient,
//! history, internal energy) and step count, every plate body's points (mass, area, thickness,
//! position, velocity, normal, rotation rate, layer stresses and histories, failed flags,
//! internal energy), and the output bookkeeping (probe rows, field file times, checkpoints
//! written). Derived and work arrays are rebuilt by the next step.
//!
//! A restart assembles the simulation from the same scene, then [`restore`] overwrites its
//! state. Every array's length is checked against the assembled simulation, so a checkpoint
//! of another scene (other grid, materials or point counts) is refused with the array named.

use coupling::Simulation;
use coupling::conservation::{ConservationLedger, Totals};
use output::checkpoint::Checkpoint;
use std::path::Path;

/// What the output side of the loop had written when the checkpoint was taken.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OutputProgress {
    /// Probe rows written (including the one at t = 0).
    pub probe_rows: usize,
    /// Times of the field files written, in order (file `n` is `fields_{n:04}.vti`).
    pub field_times: Vec<f64>,
    /// Checkpoints written before this one.
    pub checkpoints: usize,
}

fn totals_array(t: &Totals) -> [f64; 6] {
    [
        t.mass,
        t.momentum[0],
        t.momentum[1],
        t.momentum[2],
        t.kinetic_energy,
        t.internal_energy,
    ]
}

fn totals_from(a: &[f64]) -> Totals {
    Totals {
        mass: a[0],
        momentum: [a[1], a[2], a[3]],
        kinetic_energy: a[4],
        internal_energy: a[5],
    }
}

/// Writes the restart state of `sim` and the output progress to `path`.
///
/// # Errors
/// The file could not be written.
pub fn write(sim: &Simulation, progress: &OutputProgress, path: &Path) -> Result<(), String> {
    let mut c = Checkpoint::default();
    let k = sim.counters();
    c.put_f64("time", &[k.time]);
    c.put_u64("steps", &[k.steps as u64]);
    c.put_u64("retries", &[k.retries as u64]);
    c.put_f64("dt_cap", &[k.dt_cap.unwrap_or(f64::NAN)]);
    let l = sim.ledger();
    c.put_f64("ledger.initial", &totals_array(&l.initial));
    c.put_f64("ledger.current", &totals_array(&l.current));
    c.put_f64("ledger.gravity_impulse", &l.gravity_impulse);
    c.put_f64("ledger.gravity_work", &[l.gravity_work]);
    c.put_f64("ledger.boundary_impulse", &l.boundary_impulse);
    c.put_u64("ledger.steps", &[l.steps as u64]);
    c.put_f64("ledger.max_mass_drift", &[l.max_mass_drift]);
    c.put_f64("ledger.outflow", &outflow_array(&l.outflow));
    c.put_f64("ledger.energy_floor", &[l.energy_floor]);
    c.put_f64("ledger.constraint_impulse", &l.constraint_impulse);
    if let Some(ice) = &sim.ice {
        let st = &ice.state;
        c.put_f64("ice.time", &[st.time]);
        c.put_f64("ice.mass", &st.mass);
        c.put_f64("ice.momentum", &st.momentum);
        c.put_f64("ice.volume", &st.volume);
        c.put_f64("ice.energy", &st.energy);
        c.put_f64("ice.pressure", &st.pressure);
        c.put_f64("ice.void_fraction", &st.void_fraction);
        c.put_f64("ice.boundary_impulse", &ice.boundary_impulse);
        c.put_f64(
            "ice.boundary_outflow",
            &outflow_array(&ice.boundary_outflow),
        );
        c.put_f64("ice.energy_floor_added", &[ice.energy_floor_added]);
    }
    for (b, s) in sim.solids.iter().enumerate() {
        let p = &s.body.points;
        let name = |q: &str| format!("solid{b}.{q}");
        c.put_u64(&name("steps"), &[s.body.steps_taken() as u64]);
        c.put_f64(&name("mass"), &p.mass);
        c.put_f64(&name("volume"), &p.volume);
        c.put_f64(&name("position"), &p.position.concat());
        c.put_f64(&name("velocity"), &p.velocity.concat());
        c.put_f64(&name("stress"), &p.stress.concat());
        let f: Vec<f64> = p
            .deformation_gradient
            .iter()
            .flat_map(|m| m.iter().flatten().copied())
            .collect();
        c.put_f64(&name("deformation_gradient"), &f);
        c.put_f64(&name("history"), &history_array(&p.history));
        c.put_f64(&name("internal_energy"), &p.internal_energy);
    }
    for (b, q) in sim.plates.iter().enumerate() {
        let p = &q.body.points;
        let name = |x: &str| format!("plate{b}.{x}");
        c.put_f64(&name("mass"), &p.mass);
        c.put_f64(&name("area"), &p.area);
        c.put_f64(&name("thickness"), &p.thickness);
        c.put_f64(&name("position"), &p.position.concat());
        c.put_f64(&name("velocity"), &p.velocity.concat());
        c.put_f64(&name("normal"), &p.normal.concat());
        c.put_f64(&name("rotation_rate"), &p.rotation_rate.concat());
        c.put_f64(&name("stress"), &p.stress.concat());
        c.put_f64(&name("history"), &history_array(&p.history));
        let failed: Vec<f64> = p
            .failed
            .iter()
            .map(|&f| if f { 1.0 } else { 0.0 })
            .collect();
        c.put_f64(&name("failed"), &failed);
        c.put_f64(&name("internal_energy"), &p.internal_energy);
    }
    c.put_u64("output.probe_rows", &[progress.probe_rows as u64]);
    c.put_f64("output.field_times", &progress.field_times);
    c.put_u64("output.checkpoints", &[progress.checkpoints as u64]);
    c.write(path).map_err(|e| e.to_string())
}

/// Reads `path` and puts its state into `sim` (assembled from the same scene); returns the
/// output progress recorded with it.
///
/// # Errors
/// The file is unreadable or corrupt, or an array is missing or has the wrong length for this
/// simulation (the message names it).
pub fn restore(sim: &mut Simulation, path: &Path) -> Result<OutputProgress, String> {
    if !path.exists() {
        return Err(format!(
            "no checkpoint to resume from: {} does not exist (the scene's output.checkpoints sets how often one is written)",
            path.display()
        ));
    }
    let c = Checkpoint::read(path).map_err(|e| e.to_string())?;
    let where_ = path.display().to_string();
    let f64s = |name: &str, len: Option<usize>| -> Result<Vec<f64>, String> {
        let a = c
            .f64(name)
            .ok_or_else(|| format!("{where_}: the checkpoint has no array `{name}`"))?;
        if let Some(n) = len
            && a.len() != n
        {
            return Err(format!(
                "{where_}: array `{name}` has {} values, this scene needs {n} (a checkpoint of another scene?)",
                a.len()
            ));
        }
        Ok(a.to_vec())
    };
    let u64_1 = |name: &str| -> Result<usize, String> {
        match c.u64(name) {
            Some([v]) => Ok(*v as usize),
            _ => Err(format!("{where_}: the checkpoint has no count `{name}`")),
        }
    };
    let one = |name: &str| -> Result<f64, String> { Ok(f64s(name, Some(1))?[0]) };
    let counters = coupling::RunCounters {
        time: one("time")?,
        steps: u64_1("steps")?,
        retries: u64_1("retries")?,
        dt_cap: Some(one("dt_cap")?).filter(|v| !v.is_nan()),
    };
    let ledger = ConservationLedger {
        initial: totals_from(&f64s("ledger.initial", Some(6))?),
        current: totals_from(&f64s("ledger.current", Some(6))?),
        gravity_impulse: to3(&f64s("ledger.gravity_impulse", Some(3))?),
        gravity_work: one("ledger.gravity_work")?,
        boundary_impulse: to3(&f64s("ledger.boundary_impulse", Some(3))?),
        steps: u64_1("ledger.steps")?,
        max_mass_drift: one("ledger.max_mass_drift")?,
        outflow: outflow_from(&f64s("ledger.outflow", Some(5))?),
        constraint_impulse: to3(&f64s("ledger.constraint_impulse", Some(3))?),
        // absent from checkpoints written before the energy floor existed
        energy_floor: one("ledger.energy_floor").unwrap_or(0.0),
    };
    if let Some(ice) = &mut sim.ice {
        let st = &ice.state;
        let lens = [
            st.mass.len(),
            st.momentum.len(),
            st.volume.len(),
            st.energy.len(),
            st.pressure.len(),
            st.void_fraction.len(),
        ];
        let time = one("ice.time")?;
        let mass = f64s("ice.mass", Some(lens[0]))?;
        let momentum = f64s("ice.momentum", Some(lens[1]))?;
        let volume = f64s("ice.volume", Some(lens[2]))?;
        let energy = f64s("ice.energy", Some(lens[3]))?;
        let pressure = f64s("ice.pressure", Some(lens[4]))?;
        let void_fraction = f64s("ice.void_fraction", Some(lens[5]))?;
        let impulse = to3(&f64s("ice.boundary_impulse", Some(3))?);
        let outflow = outflow_from(&f64s("ice.boundary_outflow", Some(5))?);
        let floor = one("ice.energy_floor_added").unwrap_or(0.0);
        let st = &mut ice.state;
        st.time = time;
        st.mass = mass;
        st.momentum = momentum;
        st.volume = volume;
        st.energy = energy;
        st.pressure = pressure;
        st.void_fraction = void_fraction;
        ice.boundary_impulse = impulse;
        ice.boundary_outflow = outflow;
        ice.energy_floor_added = floor;
    } else if c.f64("ice.mass").is_some() {
        return Err(format!(
            "{where_}: the checkpoint has Eulerian materials, this scene has none"
        ));
    }
    for (b, s) in sim.solids.iter_mut().enumerate() {
        let name = |q: &str| format!("solid{b}.{q}");
        let n = s.body.points.len();
        let steps = u64_1(&name("steps"))?;
        let mass = f64s(&name("mass"), Some(n))?;
        let volume = f64s(&name("volume"), Some(n))?;
        let position = f64s(&name("position"), Some(3 * n))?;
        let velocity = f64s(&name("velocity"), Some(3 * n))?;
        let stress = f64s(&name("stress"), Some(6 * n))?;
        let defgrad = f64s(&name("deformation_gradient"), Some(9 * n))?;
        let history = f64s(&name("history"), Some(5 * n))?;
        let internal = f64s(&name("internal_energy"), Some(n))?;
        let p = &mut s.body.points;
        p.mass = mass;
        p.volume = volume;
        p.position = position.chunks_exact(3).map(to3).collect();
        p.velocity = velocity.chunks_exact(3).map(to3).collect();
        p.stress = stress
            .chunks_exact(6)
            .map(|v| std::array::from_fn(|i| v[i]))
            .collect();
        p.deformation_gradient = defgrad
            .chunks_exact(9)
            .map(|v| std::array::from_fn(|i| std::array::from_fn(|j| v[3 * i + j])))
            .collect();
        set_history(&mut p.history, &history);
        p.internal_energy = internal;
        s.body.set_steps_taken(steps);
    }
    for (b, q) in sim.plates.iter_mut().enumerate() {
        let name = |x: &str| format!("plate{b}.{x}");
        let p = &mut q.body.points;
        let n = p.len();
        let nl = p.num_layers();
        let mass = f64s(&name("mass"), Some(n))?;
        let area = f64s(&name("area"), Some(n))?;
        let thickness = f64s(&name("thickness"), Some(n))?;
        let position = f64s(&name("position"), Some(3 * n))?;
        let velocity = f64s(&name("velocity"), Some(3 * n))?;
        let normal = f64s(&name("normal"), Some(3 * n))?;
        let rotation_rate = f64s(&name("rotation_rate"), Some(3 * n))?;
        let stress = f64s(&name("stress"), Some(6 * n * nl))?;
        let history = f64s(&name("history"), Some(5 * n * nl))?;
        let failed = f64s(&name("failed"), Some(n))?;
        let internal = f64s(&name("internal_energy"), Some(n))?;
        p.mass = mass;
        p.area = area;
        p.thickness = thickness;
        p.position = position.chunks_exact(3).map(to3).collect();
        p.velocity = velocity.chunks_exact(3).map(to3).collect();
        p.normal = normal.chunks_exact(3).map(to3).collect();
        p.rotation_rate = rotation_rate.chunks_exact(3).map(to3).collect();
        p.stress = stress
            .chunks_exact(6)
            .map(|v| std::array::from_fn(|i| v[i]))
            .collect();
        set_history(&mut p.history, &history);
        p.failed = failed.iter().map(|&f| f != 0.0).collect();
        p.internal_energy = internal;
    }
    if c.f64(&format!("plate{}.mass", sim.plates.len())).is_some() {
        return Err(format!(
            "{where_}: the checkpoint has more plate bodies than this scene ({})",
            sim.plates.len()
        ));
    }
    if c.f64(&format!("solid{}.mass", sim.solids.len())).is_some() {
        return Err(format!(
            "{where_}: the checkpoint has more solid bodies than this scene ({})",
            sim.solids.len()
        ));
    }
    sim.restore_counters(counters, ledger);
    Ok(OutputProgress {
        probe_rows: u64_1("output.probe_rows")?,
        field_times: f64s("output.field_times", None)?,
        checkpoints: u64_1("output.checkpoints")?,
    })
}

/// Point histories as 5 numbers each: plastic strain, damage, failed, temperature, log volume
/// ratio.
fn history_array(h: &[mpm::PointHistory]) -> Vec<f64> {
    h.iter()
        .flat_map(|h| {
            [
                h.plastic_strain,
                h.damage,
                if h.failed { 1.0 } else { 0.0 },
                h.temperature,
                h.log_volume_ratio,
            ]
        })
        .collect()
}

fn set_history(h: &mut [mpm::PointHistory], v: &[f64]) {
    for (h, v) in h.iter_mut().zip(v.chunks_exact(5)) {
        h.plastic_strain = v[0];
        h.damage = v[1];
        h.failed = v[2] != 0.0;
        h.temperature = v[3];
        h.log_volume_ratio = v[4];
    }
}

fn to3(v: &[f64]) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

/// `[mass, momentum x, y, z, energy]`.
fn outflow_array(o: &ice::BoundaryOutflow) -> [f64; 5] {
    [
        o.mass,
        o.momentum[0],
        o.momentum[1],
        o.momentum[2],
        o.energy,
    ]
}

fn outflow_from(a: &[f64]) -> ice::BoundaryOutflow {
    ice::BoundaryOutflow {
        mass: a[0],
        momentum: [a[1], a[2], a[3]],
        energy: a[4],
    }
}
