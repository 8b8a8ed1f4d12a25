//! The driver: advances a [`Solver`] from `t = 0` to a stop, measures it with the
//! [`Probes`] after every step and writes the run folder (see [`crate::output`]).
//!
//! * **Time step**: `dt = solver.stable_dt()` (the method's own CFL/viscous/elastic rules),
//!   shortened so that every output time `k·output.interval` and the end time are hit
//!   exactly; when the remaining gap is between one and two stable steps it is split in
//!   two equal steps, so no sliver step is ever taken.
//! * **Stop at end time**, or **at rest**: the RMS speed of all moving (soil + water) mass
//!   `√(Σ m|v|²/Σ m)` stays below `rest.speed_m_s` for `rest.hold_time_s` (simulated), and
//!   `t ≥ rest.min_time_s`.
//! * **Blow-up detection** after every step, one O(N) pass ([`crate::health::Monitor`]):
//!   the step's own [`crate::StepError`], a non-finite value in any column, a moving
//!   particle outside `scene.domain` or inside the terrain, a density ratio `ρ/ρ0` (MPM:
//!   `1/J`) outside its sane range, kinetic + potential energy grown beyond its bound
//!   without a source, the method's own [`Solver::health`], or the stable step collapsing
//!   below [`DT_COLLAPSE_FACTOR`] × the initial stable step. The run stops with a one-line
//!   reason naming the step, the time and the first offending particle's stable id,
//!   `failed = true`, every output written so far kept, and a last VTK snapshot of the bad
//!   state written (`vtk/failed_step_<n>.vtu`).
//! * **Energy log**: `energy.csv` holds `E_kin`, `E_pot` and the growth `E − E(0)` at every
//!   output time and at the stop (the stability suite plots its drift).
//! * **Time-step factor warnings**: a `numerics.<method>.cfl` above the factor the
//!   stability suite measured stable for one of the scene's laws is run, with a warning on
//!   stderr naming the measured limit ([`crate::health::cfl_warnings`]).
//! * **Interruption** ([`run_until`]): a non-zero interrupt value stops the run after the
//!   current step, with stop kind `interrupted`, the final output, deposit and summary.
//! * **Lost particles** are never dropped: those outside the domain at the stop are
//!   counted, with those the method reports, in `particles_lost`.
//!
//! The parts: `schedule.rs` (output times and the landing step), `rest.rs` (the rest
//! detector), `failure.rs` (the failure checks and the one failure path); the outputs are
//! written by [`crate::output`] (the writer, `energy.csv`, the summary's assembly).

mod checkpoints;
mod failure;
mod rest;
mod resume_check;
mod schedule;

use crate::health::{cfl_warnings, Monitor, ENERGY_FILE};
use crate::output::energy::EnergyLog;
use crate::output::summary::{RunRecord, RunSummary, StepStats, StopKind};
use crate::output::writer::Writer;
use crate::output::{deposit, OutputError, RunFolder};
use crate::probes::{Probes, Sample};
use crate::scene::{Scene, SceneError};
use crate::solver::Solver;
use checkpoints::{write_checkpoint, CheckpointClock, LoopState};
use failure::{health_issue, record_failure, Outcome, StepFloor};
use rest::RestDetector;
use schedule::OutputSchedule;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

pub use checkpoints::{restore_solver, Control, Identity};
pub use resume_check::check_resume;
pub use schedule::step_towards;

/// A stable step below this fraction of the initial stable step is a blow-up.
///
/// 1e-4: SPH's step is `CFL·min(√(h/|a|), h/(c0 + v))` and MPM's `C·dx/(c + |v|)`, so a
/// 10⁴ × shorter step needs speeds of 10⁴ c0 or accelerations of 10⁸ c0²/h: only a
/// broken state gets there (a dam-break impact shortens the step by less than 10 ×).
pub const DT_COLLAPSE_FACTOR: f64 = 1e-4;

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The run folder (created if missing).
    pub out_dir: PathBuf,
    /// Write VTK snapshots at the output cadence (the failure snapshot is always written).
    pub write_vtk: bool,
}

/// Reported to the caller after every step (the CLI throttles what it shows).
#[derive(Clone, Debug)]
pub struct Progress {
    pub step: u64,
    pub time_s: f64,
    pub end_time_s: f64,
    pub dt_s: f64,
    pub rms_speed_m_s: f64,
    pub front_m: Option<f64>,
    pub particles: usize,
    pub wall_s: f64,
}

impl Progress {
    /// The progress after the step that produced `sample`.
    fn after_step<const D: usize>(
        sample: &Sample<D>,
        steps: &StepStats,
        scene: &Scene<D>,
        solver: &dyn Solver<D>,
        started: Instant,
    ) -> Self {
        Self {
            step: steps.count,
            time_s: sample.time,
            end_time_s: scene.end_time,
            dt_s: steps.last_dt_s,
            rms_speed_m_s: sample.rms_speed_moving_m_s,
            front_m: sample.front_m,
            particles: solver.store().len(),
            wall_s: started.elapsed().as_secs_f64(),
        }
    }
}

/// A run that could not write its outputs (or whose probes do not fit the scene).
#[derive(Debug, thiserror::Error)]
pub enum DriverError {
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Scene(#[from] SceneError),
}

/// Run `solver` on `scene` to a stop, writing the run folder `options.out_dir`.
///
/// Returns the summary (also written as `summary.json`); a blow-up is not an `Err` but a
/// summary with `failed = true`. `Err` means an output could not be written.
pub fn run<const D: usize>(
    scene: &Scene<D>,
    solver: &mut dyn Solver<D>,
    options: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<RunSummary, DriverError> {
    run_until(scene, solver, options, progress, &AtomicUsize::new(0))
}

/// [`run`], stopping cleanly after the current step once `interrupt` holds a non-zero value
/// (the CLI stores the number of the signal that arrived): the stop is
/// [`StopKind::Interrupted`], and the final output, deposit and summary are written as for
/// any other stop.
pub fn run_until<const D: usize>(
    scene: &Scene<D>,
    solver: &mut dyn Solver<D>,
    options: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
    interrupt: &AtomicUsize,
) -> Result<RunSummary, DriverError> {
    let control = Control {
        interrupt,
        checkpoint_every: None,
        identity: None,
        resume: None,
    };
    run_controlled(scene, solver, options, progress, &control)
}

/// [`run`] under `control`: interruption, periodic checkpoints, resuming from a checkpoint
/// (the solver already restored with [`restore_solver`], the run folder the checkpoint's).
/// A resumed run continues exactly where the checkpoint was written: the same steps, rows
/// and summary numbers as the run would have had without the break.
pub fn run_controlled<const D: usize>(
    scene: &Scene<D>,
    solver: &mut dyn Solver<D>,
    options: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
    control: &Control<'_>,
) -> Result<RunSummary, DriverError> {
    let started = Instant::now();
    let resume = control.resume.map(|c| &c.header.driver);
    let folder = match resume {
        Some(_) => RunFolder::reopen(&options.out_dir, options.write_vtk)?,
        None => RunFolder::create(&options.out_dir, options.write_vtk)?,
    };
    let mut probes = Probes::new(scene, solver.store())?;
    let title = format!("{} ({})", scene.name, solver.method());
    let sleep = crate::sleep::SleepBounds::of(scene);
    let mut writer = match resume {
        Some(d) => Writer::resume(folder, &probes, options.write_vtk, title, sleep, d)?,
        None => Writer::create(folder, &probes, options.write_vtk, title, sleep)?,
    };
    let mut schedule = OutputSchedule::new(scene.end_time, scene.output.interval)
        .with_landings(probes.landing_times());
    let mut rest = RestDetector::new(&scene.rest);
    let mut steps = StepStats::default();
    if resume.is_none() {
        for w in cfl_warnings(scene, solver.method()) {
            eprintln!("warning: {w}");
        }
    }

    // The initial state: an output, a health check, the stable step later ones are held to
    // (or, resuming, all of that as the checkpoint holds it).
    let mut t = 0.0;
    let mut monitor = Monitor::new(scene, solver.store(), solver.health_limits());
    let energy_path = options.out_dir.join(ENERGY_FILE);
    let (mut energy_log, mut sample, initial_issue, floor, prior_wall) = match resume {
        None => {
            let mut energy_log = EnergyLog::create(energy_path)?;
            let sample = probes.observe(solver.store(), t);
            writer.output(solver.store(), &probes, &sample, 0.0)?;
            writer.free_surface(&probes)?;
            let issue = health_issue(&mut monitor, scene, &*solver);
            energy_log.row(&monitor, solver.store(), t, steps.count)?;
            let floor = StepFloor::new(solver.stable_dt(), scene.end_time);
            (energy_log, sample, issue, floor, 0.0)
        }
        Some(d) => {
            t = d.time.0;
            steps.count = d.steps;
            steps.dt_min_s = d.dt_min.0;
            steps.dt_max_s = d.dt_max.0;
            steps.last_dt_s = d.last_dt.0;
            steps.wall_s = d.step_wall_s.0;
            schedule.resume(d.next_output, d.next_extra);
            rest.resume(d.below_rest_since.map(|b| b.0));
            monitor.initial_energy_j = d.initial_energy.0;
            monitor.energy_scale_j = d.energy_scale.0;
            monitor.max_energy_growth_j = d.max_energy_growth.0;
            probes
                .restore(&d.probes)
                .map_err(|e| OutputError::new(writer.folder().checkpoint(), e))?;
            writer.free_surface(&probes)?;
            let energy_log = EnergyLog::resume(energy_path, d.energy_bytes, d.energy_last_step)?;
            let sample = probes.sample(solver.store(), t);
            (
                energy_log,
                sample,
                None,
                StepFloor::new(d.dt0.0, scene.end_time),
                d.wall_s.0,
            )
        }
    };
    let mut clock = CheckpointClock::new(control.checkpoint_every, t);
    // Step, check, measure, write at output times: until the end time, rest or a failure.
    let outcome = 'run: {
        if let Some(reason) = initial_issue.or_else(|| floor.initial_problem()) {
            break 'run Outcome::failed(0, t, reason);
        }
        loop {
            if schedule.at_end(t) {
                break 'run Outcome::stopped(StopKind::EndTime, schedule.end_reason());
            }
            let dt_stable = solver.stable_dt();
            if let Some(reason) = floor.collapse(dt_stable) {
                break 'run Outcome::failed(steps.count + 1, t, reason);
            }
            let (dt, landing) = schedule.step(t, dt_stable);
            let result = steps.timed(|| solver.step(dt));
            let t_new = landing.unwrap_or(t + dt);
            if let Err(e) = result {
                break 'run Outcome::failed(steps.count, t_new, e.to_string());
            }
            t = t_new;
            steps.completed(dt);
            if let Some(reason) = health_issue(&mut monitor, scene, &*solver) {
                break 'run Outcome::failed(steps.count, t, reason);
            }
            sample = probes.observe(solver.store(), t);
            let report = Progress::after_step(&sample, &steps, scene, &*solver, started);
            progress(&report);
            if landing.is_some() {
                writer.output(solver.store(), &probes, &sample, dt)?;
                if probes.observe_output(solver.store(), t, schedule.eps) {
                    writer.free_surface(&probes)?;
                }
                energy_log.row(&monitor, solver.store(), t, steps.count)?;
                schedule.landed(t);
            }
            if let Some(reason) = rest.at_rest(t, sample.rms_speed_moving_m_s) {
                break 'run Outcome::stopped(StopKind::Rest, reason);
            }
            // The state is complete here (the next iteration starts from it): the place to
            // checkpoint, on a signal or when one is due at an output time.
            let signal = control.interrupt.load(Ordering::Relaxed);
            let due = landing.is_some() && clock.due(t, schedule.eps);
            if let (Some(identity), true) = (control.identity, signal != 0 || due) {
                let state = LoopState {
                    t,
                    dt0: floor.dt0(),
                    steps: &steps,
                    schedule: &schedule,
                    rest: &rest,
                    monitor: &monitor,
                    probes: &probes,
                    writer: &writer,
                    energy_log: &energy_log,
                    wall_s: prior_wall + started.elapsed().as_secs_f64(),
                };
                write_checkpoint(&*solver, identity, options.write_vtk, state)?;
            }
            if signal != 0 {
                let reason = format!("interrupted by signal {signal} at t = {t:.6} s");
                break 'run Outcome::stopped(StopKind::Interrupted, reason);
            }
        }
    };

    // The stop: the last energy row is the state the run stopped in (a blow-up: the bad
    // state), the final state of a clean stop is an output, then deposit and summary.
    let store = solver.store();
    monitor.potential_offset_j = solver.potential_energy_offset_j();
    let outside = monitor.check(scene, store).outside;
    energy_log.row(&monitor, store, outcome.time_s(t), steps.count)?;
    let stop = match outcome {
        Outcome::Failed(failed) => record_failure(&mut writer, store, failed)?,
        Outcome::Stopped(stop) => {
            writer.output_unless_written(store, &probes, &sample, steps.last_dt_s, schedule.eps)?;
            stop
        }
    };
    deposit::write(writer.folder().deposit(), &probes.deposit_profile(store))?;
    let summary = RunSummary::assemble(RunRecord {
        scene,
        solver: &*solver,
        probes: &probes,
        last: &sample,
        steps: &steps,
        stop,
        simulated_time_s: t,
        outside,
        writer: &writer,
        started,
        prior_wall_s: prior_wall,
    });
    summary.write(writer.folder().summary())?;
    Ok(summary)
}

#[cfg(test)]
mod tests;
