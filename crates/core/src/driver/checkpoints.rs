//! The driver's side of checkpoints ([`crate::checkpoint`]): what a run is asked to do
//! ([`Control`]: stop on a signal, checkpoint every so often, resume from a checkpoint),
//! writing one from the loop's state, and putting a solver back into a checkpoint's state.

use super::rest::RestDetector;
use super::schedule::OutputSchedule;
use crate::checkpoint::{Bits, Checkpoint, DriverState, Header, StateReader, StateWriter, FORMAT};
use crate::columns::Column;
use crate::health::Monitor;
use crate::output::energy::EnergyLog;
use crate::output::summary::StepStats;
use crate::output::writer::Writer;
use crate::output::OutputError;
use crate::probes::Probes;
use crate::solver::Solver;
use std::sync::atomic::AtomicUsize;

/// What a checkpoint must match to be resumed: the program and the scene as it ran.
#[derive(Clone, Debug, PartialEq)]
pub struct Identity {
    /// `landslide <version> (<commit>)`.
    pub build: String,
    /// The scene file's text after `--dp` / `--end-time`.
    pub scene_text: String,
    pub scene_label: String,
}

/// How a run is controlled beyond its scene.
pub struct Control<'a> {
    /// Non-zero (a signal number): stop after the current step, with a checkpoint when
    /// `identity` is set.
    pub interrupt: &'a AtomicUsize,
    /// Checkpoint at the first output time at or after every multiple of this many simulated
    /// seconds (needs `identity`).
    pub checkpoint_every: Option<f64>,
    /// The run's identity, written into its checkpoints (None: no checkpoints).
    pub identity: Option<&'a Identity>,
    /// Continue from this checkpoint: the solver must already be in its state
    /// ([`restore_solver`]) and the run folder the one it was written in.
    pub resume: Option<&'a Checkpoint>,
}

/// Put `solver` into the state of `checkpoint`: every saved store column, then the method's
/// own state.
pub fn restore_solver<const D: usize>(
    solver: &mut dyn Solver<D>,
    checkpoint: &Checkpoint,
) -> Result<(), String> {
    if checkpoint.header.method != solver.method() || checkpoint.header.dimension != D {
        return Err(format!(
            "the checkpoint is of a {}D {} run, not {D}D {}",
            checkpoint.header.dimension,
            checkpoint.header.method,
            solver.method()
        ));
    }
    let method = solver.method();
    let store = solver
        .store_mut()
        .ok_or_else(|| format!("{method} runs cannot be resumed yet"))?;
    for (name, values) in &checkpoint.columns {
        let c = Column::by_name(name).ok_or_else(|| format!("unknown column {name}"))?;
        if c == Column::PlasticState {
            if let Some(len) = values.len().checked_div(store.len()) {
                store.allocate(Column::PlasticState, len);
            }
        } else {
            store.allocate(c, 0);
        }
        store
            .column_vec(c)
            .ok_or_else(|| format!("column {name} is not allocated"))?
            .set_from_f64(values)
            .map_err(|e| format!("column {name}: {e}"))?;
    }
    let mut r = StateReader::new(&checkpoint.solver);
    solver.restore_state(&mut r)?;
    if !r.finished() {
        return Err("the method's state has more fields than this program reads".into());
    }
    Ok(())
}

/// The loop's state at a step boundary, as the parts hold it.
pub(super) struct LoopState<'a, const D: usize> {
    pub t: f64,
    pub dt0: f64,
    pub steps: &'a StepStats,
    pub schedule: &'a OutputSchedule,
    pub rest: &'a RestDetector<'a>,
    pub monitor: &'a Monitor<D>,
    pub probes: &'a Probes<D>,
    pub writer: &'a Writer,
    pub energy_log: &'a EnergyLog,
    pub wall_s: f64,
}

/// A checkpoint of `solver` and the loop's state.
pub(super) fn capture<const D: usize>(
    solver: &dyn Solver<D>,
    identity: &Identity,
    write_vtk: bool,
    s: LoopState<'_, D>,
) -> Result<Checkpoint, String> {
    let store = solver.store();
    let columns = Column::ALL
        .into_iter()
        .filter(|c| c.spec().checkpoint)
        .filter_map(|c| {
            store
                .column(c)
                .map(|v| (c.spec().name.to_string(), v.to_f64()))
        })
        .collect();
    let mut w = StateWriter::default();
    solver.save_state(&mut w)?;
    let (next_output, next_extra) = s.schedule.position();
    let (series_bytes, series_rows, snapshots, last_output) = s.writer.position();
    let (energy_bytes, energy_last_step) = s.energy_log.position();
    let driver = DriverState {
        time: Bits(s.t),
        steps: s.steps.count,
        dt_min: Bits(s.steps.dt_min_s),
        dt_max: Bits(s.steps.dt_max_s),
        last_dt: Bits(s.steps.last_dt_s),
        next_output,
        next_extra,
        below_rest_since: s.rest.below_since().map(Bits),
        initial_energy: Bits(s.monitor.initial_energy_j),
        energy_scale: Bits(s.monitor.energy_scale_j),
        max_energy_growth: Bits(s.monitor.max_energy_growth_j),
        dt0: Bits(s.dt0),
        probes: s.probes.state(),
        series_bytes,
        series_rows,
        energy_bytes,
        energy_last_step,
        snapshots: snapshots.into_iter().map(|(t, f)| (Bits(t), f)).collect(),
        last_output_time: last_output.map(Bits),
        wall_s: Bits(s.wall_s),
        step_wall_s: Bits(s.steps.wall_s),
    };
    Ok(Checkpoint {
        header: Header {
            format: FORMAT,
            build: identity.build.clone(),
            method: solver.method().to_string(),
            dimension: D,
            scene_text: identity.scene_text.clone(),
            scene_label: identity.scene_label.clone(),
            write_vtk,
            driver,
            columns: Vec::new(),
        },
        columns,
        solver: w.into_bytes(),
    })
}

/// Write the checkpoint of `solver` and the loop's state into the run folder (atomically). A
/// method that cannot checkpoint ([`Solver::save_state`] refuses) runs on without one.
pub(super) fn write_checkpoint<const D: usize>(
    solver: &dyn Solver<D>,
    identity: &Identity,
    write_vtk: bool,
    state: LoopState<'_, D>,
) -> Result<(), OutputError> {
    let path = state.writer.folder().checkpoint();
    match capture(solver, identity, write_vtk, state) {
        Ok(c) => c.write(&path).map_err(|e| OutputError::new(&path, e)),
        Err(_) => Ok(()),
    }
}

/// When the next periodic checkpoint is due.
pub(super) struct CheckpointClock {
    every: Option<f64>,
    next: f64,
}

impl CheckpointClock {
    pub(super) fn new(every: Option<f64>, t: f64) -> Self {
        let every = every.filter(|e| e.is_finite() && *e > 0.0);
        let next = every.map_or(f64::INFINITY, |e| ((t / e).floor() + 1.0) * e);
        Self { every, next }
    }

    /// Whether a checkpoint is due at output time `t` (then the next one is scheduled).
    pub(super) fn due(&mut self, t: f64, eps: f64) -> bool {
        match self.every {
            Some(e) if t >= self.next - eps => {
                self.next = ((t / e).floor() + 1.0) * e;
                true
            }
            _ => false,
        }
    }
}
