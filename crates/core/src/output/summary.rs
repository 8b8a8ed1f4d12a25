//! `summary.json`: the named metrics of one run, the same for every method, so that runs
//! can be compared by name (see [`crate::probes`] for the definitions of the probe metrics),
//! and their assembly from what the driver holds at the stop ([`RunRecord`]).

use super::writer::Writer;
use super::OutputError;
use crate::probes::{Probes, Sample};
use crate::scene::Scene;
use crate::solver::Solver;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

/// Why the run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopKind {
    EndTime,
    Rest,
    BlowUp,
    /// Stopped on request (a signal) after a completed step; the state is consistent.
    Interrupted,
}

/// Where and why a run blew up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// The step that failed (1-based: the first step is step 1).
    pub step: u64,
    /// Simulated time the failed step was heading to.
    pub time_s: f64,
    pub reason: String,
    /// The VTK snapshot of the bad state, relative to the run folder.
    pub snapshot: Option<String>,
}

/// One named probe's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ProbeResult {
    Tracked {
        particle_id: u32,
        initial_position_m: Vec<f64>,
        final_position_m: Vec<f64>,
        /// x − x0 at the end.
        final_displacement_m: Vec<f64>,
        displacement_magnitude_m: f64,
        peak_speed_m_s: f64,
        peak_speed_time_s: f64,
    },
    Gauge {
        position_m: Vec<f64>,
        max_elevation_m: Option<f64>,
        max_elevation_time_s: Option<f64>,
        final_elevation_m: Option<f64>,
    },
}

/// Everything `summary.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    pub scene: String,
    pub method: String,
    pub dimension: usize,
    /// Every particle, boundary particles included.
    pub particles: usize,
    /// Soil and water particles.
    pub moving_particles: usize,
    /// Particles the probes measure, and their phase.
    pub measured_particles: usize,
    pub measured_phase: String,
    /// Material names; the VTK `material` array indexes this list.
    pub materials: Vec<String>,
    pub dp_m: f64,
    pub end_time_s: f64,
    pub threads: usize,
    pub steps: u64,
    pub simulated_time_s: f64,
    /// Wall time of the whole run (outputs included).
    pub wall_time_s: f64,
    /// Wall time spent inside `Solver::step`.
    pub step_wall_time_s: f64,
    /// particles × steps / step_wall_time_s.
    pub particle_steps_per_s: f64,
    pub dt_min_s: f64,
    pub dt_max_s: f64,
    pub stop_reason: String,
    pub stopped_by: StopKind,
    pub failed: bool,
    pub failure: Option<Failure>,
    /// Front `max x·d + dp/2` at the end (last good state when the run failed).
    pub front_position_m: Option<f64>,
    /// 99.5th-percentile front at the end.
    pub front_position_p995_m: Option<f64>,
    pub initial_front_m: Option<f64>,
    pub runout_m: Option<f64>,
    /// Robust runout: 99.5th-percentile front at the end minus the same at the start
    /// ([`crate::probes`]); absent in summaries written before it existed.
    #[serde(default)]
    pub runout_p995_m: Option<f64>,
    /// Max over time of the mass-weighted mean speed of the measured mass.
    pub peak_speed_m_s: f64,
    pub peak_speed_time_s: f64,
    /// Max over time of the largest particle speed.
    pub peak_particle_speed_m_s: f64,
    pub peak_particle_speed_time_s: f64,
    pub peak_kinetic_energy_j: f64,
    pub final_kinetic_energy_j: f64,
    /// Last time the measured mean speed was at or above the rest speed.
    pub sliding_time_s: f64,
    /// True when the measured mass was still moving at the end (sliding time = end).
    pub moving_at_end: bool,
    /// Particles outside the domain at the end plus any the method removed.
    pub particles_lost: usize,
    /// Named probes (tracked points and gauges).
    pub probes: BTreeMap<String, ProbeResult>,
    /// The method's stages, skipped terms and facts.
    pub method_report: serde_json::Value,
    /// Optional store columns this run allocated, and those it did not need (the column
    /// registry's optional columns, `crate::columns`).
    pub allocated_columns: Vec<String>,
    #[serde(default)]
    pub absent_columns: Vec<String>,
    /// Heap bytes of the particle store.
    pub store_heap_bytes: usize,
    /// Peak resident memory of the process (Linux `VmHWM`), when known.
    pub peak_rss_bytes: Option<u64>,
    pub series_rows: usize,
    pub snapshots: usize,
    /// The wave: still-water level, highest crest and deepest trough (with where and when),
    /// the profile times of `free_surface.csv` (only with `probes.free_surface`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wave: Option<crate::waves::WaveSummary>,
}

impl RunSummary {
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), OutputError> {
        let path = path.as_ref();
        let text = serde_json::to_string_pretty(self).map_err(|e| OutputError::new(path, e))?;
        // Written to a temporary name and renamed: a reader never sees half a summary.
        let tmp = path.with_extension("json.tmp");
        std::fs::write(&tmp, text + "\n")
            .and_then(|()| std::fs::rename(&tmp, path))
            .map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                OutputError::new(path, e)
            })
    }

    pub fn read(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| OutputError::new(path, e))?;
        serde_json::from_str(&text).map_err(|e| OutputError::new(path, e))
    }
}

/// How a run ended: the kind of stop, its one-line reason and, for a blow-up, the failure.
#[derive(Clone, Debug)]
pub(crate) struct Stop {
    pub kind: StopKind,
    pub reason: String,
    pub failure: Option<Failure>,
}

/// The steps a run took, counted and timed as they are taken.
#[derive(Clone, Debug)]
pub(crate) struct StepStats {
    /// Steps attempted (a step that failed counts: it is the failure's step).
    pub count: u64,
    /// Wall time spent inside `Solver::step`.
    pub wall_s: f64,
    /// Shortest and longest step completed (∞ and 0 before the first).
    pub dt_min_s: f64,
    pub dt_max_s: f64,
    /// The last step completed (0 before the first).
    pub last_dt_s: f64,
}

impl Default for StepStats {
    fn default() -> Self {
        Self {
            count: 0,
            wall_s: 0.0,
            dt_min_s: f64::INFINITY,
            dt_max_s: 0.0,
            last_dt_s: 0.0,
        }
    }
}

impl StepStats {
    /// Take one step (`step` runs it): counted and its wall time added, whatever it returns.
    pub(crate) fn timed<T>(&mut self, step: impl FnOnce() -> T) -> T {
        let started = Instant::now();
        let result = step();
        self.wall_s += started.elapsed().as_secs_f64();
        self.count += 1;
        result
    }

    /// The step of length `dt` completed.
    pub(crate) fn completed(&mut self, dt: f64) {
        self.last_dt_s = dt;
        self.dt_min_s = self.dt_min_s.min(dt);
        self.dt_max_s = self.dt_max_s.max(dt);
    }
}

/// Everything `summary.json` is read from, at the stop.
pub(crate) struct RunRecord<'a, const D: usize> {
    pub scene: &'a Scene<D>,
    /// The solver in its final state (the bad state after a blow-up).
    pub solver: &'a dyn Solver<D>,
    pub probes: &'a Probes<D>,
    /// The last good sample (for a blow-up: the state before the failed step).
    pub last: &'a Sample<D>,
    pub steps: &'a StepStats,
    pub stop: Stop,
    pub simulated_time_s: f64,
    /// Particles outside the domain at the stop.
    pub outside: usize,
    pub writer: &'a Writer,
    /// When the run (or, resumed, this part of it) started.
    pub started: Instant,
    /// Wall seconds of the run before a resume (0 for a run in one go).
    pub prior_wall_s: f64,
}

impl RunSummary {
    /// The summary of a finished run (see the field docs for each metric's definition).
    pub(crate) fn assemble<const D: usize>(run: RunRecord<'_, D>) -> Self {
        let RunRecord {
            scene,
            solver,
            probes,
            last,
            steps,
            stop,
            simulated_time_s: t,
            outside,
            writer,
            started,
            prior_wall_s,
        } = run;
        let store = solver.store();
        let particles = store.len();
        let failed = stop.failure.is_some();
        let moving_at_end = probes.moving_at_last_observation;
        RunSummary {
            scene: scene.name.clone(),
            method: solver.method().to_string(),
            dimension: D,
            particles,
            moving_particles: store.moving_indices().count(),
            measured_particles: last.measured,
            measured_phase: format!("{:?}", probes.measured_phase()).to_lowercase(),
            materials: scene.materials.iter().map(|m| m.name.clone()).collect(),
            dp_m: scene.dp,
            end_time_s: scene.end_time,
            threads: rayon::current_num_threads(),
            steps: steps.count,
            simulated_time_s: t,
            wall_time_s: prior_wall_s + started.elapsed().as_secs_f64(),
            step_wall_time_s: steps.wall_s,
            particle_steps_per_s: if steps.wall_s > 0.0 {
                particles as f64 * steps.count as f64 / steps.wall_s
            } else {
                0.0
            },
            dt_min_s: if steps.dt_min_s.is_finite() {
                steps.dt_min_s
            } else {
                0.0
            },
            dt_max_s: steps.dt_max_s,
            stop_reason: stop.reason,
            stopped_by: stop.kind,
            failed,
            failure: stop.failure,
            front_position_m: last.front_m,
            front_position_p995_m: if failed {
                None
            } else {
                probes.robust_front(store)
            },
            initial_front_m: probes.initial_front_m,
            runout_m: last.runout_m,
            runout_p995_m: if failed {
                None
            } else {
                probes
                    .robust_front(store)
                    .zip(probes.initial_robust_front(store))
                    .map(|(f, f0)| f - f0)
            },
            peak_speed_m_s: probes.peak_speed_m_s,
            peak_speed_time_s: probes.peak_speed_time_s,
            peak_particle_speed_m_s: probes.peak_particle_speed_m_s,
            peak_particle_speed_time_s: probes.peak_particle_speed_time_s,
            peak_kinetic_energy_j: probes.peak_kinetic_energy_j,
            final_kinetic_energy_j: last.kinetic_energy_j,
            sliding_time_s: if moving_at_end {
                t
            } else {
                probes.last_moving_time_s
            },
            moving_at_end,
            particles_lost: outside + solver.particles_lost(),
            probes: probe_results(probes, last),
            method_report: serde_json::to_value(solver.report()).unwrap_or(serde_json::Value::Null),
            allocated_columns: store
                .allocated_optional_columns()
                .iter()
                .map(|s| s.to_string())
                .collect(),
            absent_columns: store
                .absent_optional_columns()
                .iter()
                .map(|s| s.to_string())
                .collect(),
            store_heap_bytes: store.heap_bytes(),
            peak_rss_bytes: peak_rss_bytes(),
            series_rows: writer.series_rows(),
            snapshots: writer.snapshots(),
            wave: probes.free_surface.as_ref().map(|f| f.summary()),
        }
    }
}

/// Tracked and gauge results from the last good sample, by name.
fn probe_results<const D: usize>(
    probes: &Probes<D>,
    last: &Sample<D>,
) -> BTreeMap<String, ProbeResult> {
    let mut named = BTreeMap::new();
    for (k, tp) in probes.tracked.iter().enumerate() {
        let pos: Vec<f64> = last
            .tracked
            .get(k)
            .map(|s| s.position.iter().copied().collect())
            .unwrap_or_default();
        let disp: Vec<f64> = pos
            .iter()
            .zip(tp.initial_position.iter())
            .map(|(x, x0)| x - x0)
            .collect();
        let mag = disp.iter().map(|d| d * d).sum::<f64>().sqrt();
        insert_unique(
            &mut named,
            &tp.name,
            ProbeResult::Tracked {
                particle_id: tp.id,
                initial_position_m: tp.initial_position.iter().copied().collect(),
                final_position_m: pos,
                final_displacement_m: disp,
                displacement_magnitude_m: mag,
                peak_speed_m_s: tp.peak_speed_m_s,
                peak_speed_time_s: tp.peak_speed_time_s,
            },
        );
    }
    for (k, g) in probes.gauges.iter().enumerate() {
        insert_unique(
            &mut named,
            &g.name,
            ProbeResult::Gauge {
                position_m: g.position.clone(),
                max_elevation_m: g.max_elevation_m,
                max_elevation_time_s: g.max_elevation_m.map(|_| g.max_elevation_time_s),
                final_elevation_m: last.gauges.get(k).copied().flatten(),
            },
        );
    }
    named
}

/// Insert under `name`, or `name#2`, `name#3`, ... if a probe of that name exists.
fn insert_unique(map: &mut BTreeMap<String, ProbeResult>, name: &str, value: ProbeResult) {
    let mut key = name.to_string();
    let mut k = 2;
    while map.contains_key(&key) {
        key = format!("{name}#{k}");
        k += 1;
    }
    map.insert(key, value);
}

/// Peak resident set size of this process in bytes (Linux; None elsewhere).
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
