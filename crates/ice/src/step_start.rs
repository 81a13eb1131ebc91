//! The state a step started from, kept without a copy so that a failed step can be undone.
//!
//! The advection writes every entry of the conserved arrays (mass, momentum, volume and, with
//! the energy equation, energy) from the Lagrangian-phase values alone; it never reads the old
//! ones. So instead of overwriting them it can write into a second set of buffers and swap
//! those in: the arrays swapped out are then the state the step started from. The end-of-step
//! pressure is already swapped in from a work array, and the void fraction is swapped the same
//! way. Undoing a step swaps everything back and restores the few scalars the step changed.
//! Nothing is copied; the cost is the memory of a second state.

use crate::solver::{BoundaryOutflow, IceState};

/// What a step changes besides the arrays: the scalars it started from.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct StartScalars {
    time: f64,
    boundary_impulse: [f64; 3],
    boundary_outflow: BoundaryOutflow,
    energy_floor_added: f64,
}

/// The state before the step begun last (see the module docs).
#[derive(Debug, Clone, Default)]
pub(crate) struct StepStart {
    /// Whether steps keep their start at all.
    pub(crate) keep: bool,
    /// Whether a step has begun since the last commit or undo.
    begun: bool,
    scalars: StartScalars,
    /// The conserved arrays were swapped out by the advection (they hold the start).
    arrays_swapped: bool,
    /// The energy array was among them (energy equation on).
    energy_swapped: bool,
    /// The pressure was swapped with the solver's new-pressure work array.
    pressure_swapped: bool,
    /// The void fraction was swapped out.
    void_swapped: bool,
    mass: Vec<f64>,
    momentum: Vec<f64>,
    volume: Vec<f64>,
    energy: Vec<f64>,
    void_fraction: Vec<f64>,
}

impl StepStart {
    /// A step begins from these scalars (the arrays are still the state's own).
    pub(crate) fn begin(
        &mut self,
        time: f64,
        boundary_impulse: [f64; 3],
        boundary_outflow: BoundaryOutflow,
        energy_floor_added: f64,
    ) {
        if !self.keep {
            return;
        }
        self.begun = true;
        self.scalars = StartScalars {
            time,
            boundary_impulse,
            boundary_outflow,
            energy_floor_added,
        };
        self.arrays_swapped = false;
        self.energy_swapped = false;
        self.pressure_swapped = false;
        self.void_swapped = false;
    }

    /// Before the advection writes the new conserved arrays: when kept, the state's arrays
    /// are swapped out (they become the start) and buffers of the same lengths swapped in,
    /// their contents to be overwritten entry by entry. `energy` says whether the energy
    /// array is written too.
    pub(crate) fn swap_out_arrays(&mut self, state: &mut IceState, energy: bool) {
        if !(self.keep && self.begun) || self.arrays_swapped {
            return;
        }
        let fit = |v: &mut Vec<f64>, len: usize| {
            if v.len() != len {
                *v = vec![0.0; len];
            }
        };
        fit(&mut self.mass, state.mass.len());
        fit(&mut self.momentum, state.momentum.len());
        fit(&mut self.volume, state.volume.len());
        std::mem::swap(&mut self.mass, &mut state.mass);
        std::mem::swap(&mut self.momentum, &mut state.momentum);
        std::mem::swap(&mut self.volume, &mut state.volume);
        if energy {
            fit(&mut self.energy, state.energy.len());
            std::mem::swap(&mut self.energy, &mut state.energy);
            self.energy_swapped = true;
        }
        self.arrays_swapped = true;
    }

    /// The end-of-step pressure was swapped in from `new_pressure` (which now holds the
    /// start's).
    pub(crate) fn pressure_swapped(&mut self) {
        if self.keep && self.begun {
            self.pressure_swapped = true;
        }
    }

    /// Sets the state's void fraction to `void`; when kept, the start's is swapped out first.
    pub(crate) fn set_void_fraction(&mut self, state: &mut IceState, void: &[f64]) {
        if self.keep && self.begun && !self.void_swapped {
            std::mem::swap(&mut self.void_fraction, &mut state.void_fraction);
            self.void_swapped = true;
            state.void_fraction.clear();
            state.void_fraction.extend_from_slice(void);
        } else {
            state.void_fraction.copy_from_slice(void);
        }
    }

    /// Forgets the start: the step is accepted.
    pub(crate) fn commit(&mut self) {
        self.begun = false;
    }

    /// Puts the start back into `state` (and the start's pressure from `new_pressure`);
    /// returns the boundary impulse, outflow and energy floor to restore, or `None` when no step has begun since the last commit
    /// (or the start is not kept).
    pub(crate) fn undo(
        &mut self,
        state: &mut IceState,
        new_pressure: &mut Vec<f64>,
    ) -> Option<([f64; 3], BoundaryOutflow, f64)> {
        if !(self.keep && self.begun) {
            return None;
        }
        if self.arrays_swapped {
            std::mem::swap(&mut self.mass, &mut state.mass);
            std::mem::swap(&mut self.momentum, &mut state.momentum);
            std::mem::swap(&mut self.volume, &mut state.volume);
            if self.energy_swapped {
                std::mem::swap(&mut self.energy, &mut state.energy);
            }
        }
        if self.pressure_swapped {
            std::mem::swap(new_pressure, &mut state.pressure);
        }
        if self.void_swapped {
            std::mem::swap(&mut self.void_fraction, &mut state.void_fraction);
        }
        self.begun = false;
        let s = self.scalars;
        state.time = s.time;
        Some((s.boundary_impulse, s.boundary_outflow, s.energy_floor_added))
    }
}
