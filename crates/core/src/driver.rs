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
//! * **Lost particles** are never dropped: those outside the domain at the stop are
//!   counted, with those the method reports, in `particles_lost`.

use crate::health::{Monitor, ENERGY_FILE};
use crate::output::summary::{peak_rss_bytes, Failure, ProbeResult, RunSummary, StopKind};
use crate::output::{deposit, series, vtk, OutputError, RunFolder};
use crate::probes::{Probes, Sample};
use crate::scene::{Scene, SceneError};
use crate::solver::Solver;
use crate::store::ParticleStore;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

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

/// A run that could not write its outputs (or whose probes do not fit the scene).
#[derive(Debug, thiserror::Error)]
pub enum DriverError {
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Scene(#[from] SceneError),
}

/// `energy.csv` of the run folder: the health monitor's energy at every output time.
struct EnergyLog {
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    /// Step of the last row (a state is written once).
    last_step: Option<u64>,
}

impl EnergyLog {
    fn create(path: PathBuf) -> Result<Self, OutputError> {
        use std::io::Write;
        let f = std::fs::File::create(&path).map_err(|e| OutputError::new(&path, e))?;
        let mut file = std::io::BufWriter::new(f);
        writeln!(
            file,
            "time_s,step,kinetic_j,potential_j,total_j,growth_j,growth_fraction,\
             min_density_ratio,max_density_ratio,max_depth_dp"
        )
        .map_err(|e| OutputError::new(&path, e))?;
        Ok(Self {
            path,
            file,
            last_step: None,
        })
    }

    fn row<const D: usize>(
        &mut self,
        monitor: &Monitor<D>,
        store: &ParticleStore<D>,
        time: f64,
        step: u64,
    ) -> Result<(), OutputError> {
        use std::io::Write;
        if self.last_step == Some(step) {
            return Ok(());
        }
        self.last_step = Some(step);
        let (k, p) = monitor.energies(store);
        let growth = k + p - monitor.initial_energy_j;
        let frac = if monitor.energy_scale_j > 0.0 {
            growth / monitor.energy_scale_j
        } else {
            0.0
        };
        // Extremes of the state last checked (empty when it has no moving particle).
        let (lo, hi, depth) = match &monitor.last {
            Some(r) if r.density_ratio.0 <= r.density_ratio.1 => (
                format!("{:.6e}", r.density_ratio.0),
                format!("{:.6e}", r.density_ratio.1),
                format!("{:.4e}", r.max_depth_m / monitor.dp),
            ),
            _ => (String::new(), String::new(), String::new()),
        };
        writeln!(
            self.file,
            "{time:.9e},{step},{k:.9e},{p:.9e},{:.9e},{growth:.9e},{frac:.9e},{lo},{hi},{depth}",
            k + p
        )
        .and_then(|_| self.file.flush())
        .map_err(|e| OutputError::new(&self.path, e))
    }
}

/// Writes the outputs at output times.
struct Writer {
    folder: RunFolder,
    series: series::SeriesWriter,
    collection: vtk::Collection,
    write_vtk: bool,
    title: String,
    last_output_time: Option<f64>,
}

impl Writer {
    fn output<const D: usize>(
        &mut self,
        store: &ParticleStore<D>,
        probes: &Probes<D>,
        sample: &Sample<D>,
        dt: f64,
    ) -> Result<(), OutputError> {
        self.series.write(sample, dt, probes.robust_front(store))?;
        if self.write_vtk {
            let k = self.collection.entries.len();
            let name = format!("snapshot_{k:05}.vtu");
            self.snapshot(store, sample.time, &name)?;
        }
        self.last_output_time = Some(sample.time);
        Ok(())
    }

    fn snapshot<const D: usize>(
        &mut self,
        store: &ParticleStore<D>,
        time: f64,
        name: &str,
    ) -> Result<(), OutputError> {
        let dir = self.folder.vtk_dir();
        std::fs::create_dir_all(&dir).map_err(|e| OutputError::new(&dir, e))?;
        vtk::write_snapshot(store, dir.join(name), &self.title)?;
        self.collection
            .push(time, format!("{}/{name}", RunFolder::VTK_DIR));
        self.collection.write(self.folder.pvd())
    }
}

/// The step to take with `remaining` seconds left to the next output time and a stable step
/// `dt_stable`, and whether it lands on that time: the whole remainder when it fits (up to a
/// rounding of 1e-12), half of it when less than two stable steps remain (so the last step
/// before an output is never a sliver), else the stable step. Diagnostic examples use it to
/// reproduce a run step for step.
pub fn step_towards(remaining: f64, dt_stable: f64) -> (f64, bool) {
    if remaining <= dt_stable * (1.0 + 1e-12) {
        (remaining, true)
    } else if remaining < 2.0 * dt_stable {
        (0.5 * remaining, false)
    } else {
        (dt_stable, false)
    }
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
    let wall = Instant::now();
    let folder = RunFolder::create(&options.out_dir, options.write_vtk)?;
    let mut probes = Probes::new(scene, solver.store())?;
    let columns = series::columns(&probes);
    let mut writer = Writer {
        series: series::SeriesWriter::create(folder.series(), &columns)?,
        folder,
        collection: vtk::Collection::default(),
        write_vtk: options.write_vtk,
        title: format!("{} ({})", scene.name, solver.method()),
        last_output_time: None,
    };

    let end = scene.end_time;
    let interval = scene.output.interval;
    let has_interval = interval.is_finite() && interval > 0.0;
    // Times within this of each other are the same output time.
    let eps = 1e-9
        * if has_interval {
            interval.min(end.abs().max(1e-300))
        } else {
            end.abs().max(1e-300)
        };
    let mut next_output: u64 = 1;
    // k/f with f = 1/interval when that is an integer (0.1 → 10 outputs a second), so the
    // times are the correctly rounded decimals (3/10 = 0.3, where 3·0.1 = 0.30000000000000004).
    let per_second = if has_interval { 1.0 / interval } else { 0.0 };
    let integral_rate = has_interval && (per_second - per_second.round()).abs() < 1e-9 * per_second;
    let output_time = |k: u64| {
        if !has_interval {
            end
        } else if integral_rate {
            (k as f64 / per_second.round()).min(end)
        } else {
            (k as f64 * interval).min(end)
        }
    };

    let mut t = 0.0;
    let mut step: u64 = 0;
    let mut step_wall = 0.0;
    let mut dt_min = f64::INFINITY;
    let mut dt_max: f64 = 0.0;
    let mut last_dt = 0.0;
    let mut below_rest_since: Option<f64> = None;
    let mut failure: Option<Failure> = None;
    let mut stop: Option<(StopKind, String)> = None;

    for w in crate::health::cfl_warnings(scene, solver.method()) {
        eprintln!("warning: {w}");
    }
    let mut monitor = Monitor::new(scene, solver.store(), solver.health_limits());
    let mut energy_log = EnergyLog::create(options.out_dir.join(ENERGY_FILE))?;
    let mut sample = probes.observe(solver.store(), t);
    writer.output(solver.store(), &probes, &sample, 0.0)?;
    let mut fail_now: Option<String> = monitor
        .check(scene, solver.store())
        .issue
        .map(|i| i.message)
        .or_else(|| solver.health().map(|i| i.message));
    energy_log.row(&monitor, solver.store(), t, step)?;
    let dt0 = solver.stable_dt();
    if fail_now.is_none() && !(dt0.is_finite() && dt0 > 0.0) {
        fail_now = Some(format!("initial stable time step is {dt0:e} s"));
    }
    let dt_floor = DT_COLLAPSE_FACTOR * dt0;

    while failure.is_none() && stop.is_none() {
        if let Some(reason) = fail_now.take() {
            failure = Some(Failure {
                step,
                time_s: t,
                reason,
                snapshot: None,
            });
            break;
        }
        if t >= end - eps {
            stop = Some((StopKind::EndTime, format!("end time {end} s reached")));
            break;
        }
        let dt_stable = solver.stable_dt();
        if !(dt_stable.is_finite() && dt_stable >= dt_floor) {
            failure = Some(Failure {
                step: step + 1,
                time_s: t,
                reason: format!(
                    "time step collapsed to {dt_stable:e} s (floor {dt_floor:e} s = {DT_COLLAPSE_FACTOR:e} × initial {dt0:e} s)"
                ),
                snapshot: None,
            });
            break;
        }
        let mut target = output_time(next_output);
        if end - target <= eps {
            target = end;
        }
        let (dt, lands) = step_towards(target - t, dt_stable);
        let ts = Instant::now();
        let result = solver.step(dt);
        step_wall += ts.elapsed().as_secs_f64();
        step += 1;
        let t_new = if lands { target } else { t + dt };
        if let Err(e) = result {
            failure = Some(Failure {
                step,
                time_s: t_new,
                reason: e.to_string(),
                snapshot: None,
            });
            break;
        }
        t = t_new;
        last_dt = dt;
        dt_min = dt_min.min(dt);
        dt_max = dt_max.max(dt);
        let issue = monitor
            .check(scene, solver.store())
            .issue
            .or_else(|| solver.health());
        if let Some(issue) = issue {
            failure = Some(Failure {
                step,
                time_s: t,
                reason: issue.message,
                snapshot: None,
            });
            break;
        }
        sample = probes.observe(solver.store(), t);
        progress(&Progress {
            step,
            time_s: t,
            end_time_s: end,
            dt_s: dt,
            rms_speed_m_s: sample.rms_speed_moving_m_s,
            front_m: sample.front_m,
            particles: solver.store().len(),
            wall_s: wall.elapsed().as_secs_f64(),
        });
        if lands {
            writer.output(solver.store(), &probes, &sample, dt)?;
            energy_log.row(&monitor, solver.store(), t, step)?;
            while output_time(next_output) <= t + eps && t < end - eps {
                next_output += 1;
            }
        }
        if scene.rest.enabled {
            if sample.rms_speed_moving_m_s < scene.rest.speed_m_s {
                let since = *below_rest_since.get_or_insert(t);
                if t >= scene.rest.min_time_s && t - since >= scene.rest.hold_time_s {
                    stop = Some((
                        StopKind::Rest,
                        format!(
                            "rest at t = {t:.4} s (rms speed < {} m/s for {} s)",
                            scene.rest.speed_m_s, scene.rest.hold_time_s
                        ),
                    ));
                }
            } else {
                below_rest_since = None;
            }
        }
    }

    let store = solver.store();
    let outside = monitor.check(scene, store).outside;
    // The last row is the state the run stopped in (for a blow-up: the bad state).
    energy_log.row(
        &monitor,
        store,
        failure.as_ref().map_or(t, |f| f.time_s),
        step,
    )?;
    let (stopped_by, stop_reason) = match &mut failure {
        Some(f) => {
            let name = format!("failed_step_{:06}.vtu", f.step);
            writer.snapshot(store, f.time_s, &name)?;
            f.snapshot = Some(format!("{}/{name}", RunFolder::VTK_DIR));
            (
                StopKind::BlowUp,
                format!(
                    "blow-up at step {}, t = {:.6} s: {}",
                    f.step, f.time_s, f.reason
                ),
            )
        }
        None => {
            let (kind, reason) = stop
                .take()
                .unwrap_or((StopKind::EndTime, format!("end time {end} s reached")));
            // The final state is always an output (rest stops fall between output times).
            if writer
                .last_output_time
                .is_none_or(|lt| (lt - t).abs() > eps)
            {
                writer.output(store, &probes, &sample, last_dt)?;
            }
            (kind, reason)
        }
    };
    deposit::write(writer.folder.deposit(), &probes.deposit_profile(store))?;

    // Tracked and gauge results from the last good sample.
    let mut named = BTreeMap::new();
    for (k, tp) in probes.tracked.iter().enumerate() {
        let last = sample.tracked.get(k);
        let pos: Vec<f64> = last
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
                final_elevation_m: sample.gauges.get(k).copied().flatten(),
            },
        );
    }

    let particles = store.len();
    let moving = store.moving_indices().count();
    let failed = failure.is_some();
    let moving_at_end = probes.moving_at_last_observation;
    let summary = RunSummary {
        scene: scene.name.clone(),
        method: solver.method().to_string(),
        dimension: D,
        particles,
        moving_particles: moving,
        measured_particles: sample.measured,
        measured_phase: format!("{:?}", probes.measured_phase()).to_lowercase(),
        materials: scene.materials.iter().map(|m| m.name.clone()).collect(),
        dp_m: scene.dp,
        end_time_s: end,
        threads: rayon::current_num_threads(),
        steps: step,
        simulated_time_s: t,
        wall_time_s: wall.elapsed().as_secs_f64(),
        step_wall_time_s: step_wall,
        particle_steps_per_s: if step_wall > 0.0 {
            particles as f64 * step as f64 / step_wall
        } else {
            0.0
        },
        dt_min_s: if dt_min.is_finite() { dt_min } else { 0.0 },
        dt_max_s: dt_max,
        stop_reason,
        stopped_by,
        failed,
        failure,
        front_position_m: sample.front_m,
        front_position_p995_m: if failed {
            None
        } else {
            probes.robust_front(store)
        },
        initial_front_m: probes.initial_front_m,
        runout_m: sample.runout_m,
        peak_speed_m_s: probes.peak_speed_m_s,
        peak_speed_time_s: probes.peak_speed_time_s,
        peak_particle_speed_m_s: probes.peak_particle_speed_m_s,
        peak_particle_speed_time_s: probes.peak_particle_speed_time_s,
        peak_kinetic_energy_j: probes.peak_kinetic_energy_j,
        final_kinetic_energy_j: sample.kinetic_energy_j,
        sliding_time_s: if moving_at_end {
            t
        } else {
            probes.last_moving_time_s
        },
        moving_at_end,
        particles_lost: outside + solver.particles_lost(),
        probes: named,
        method_report: serde_json::to_value(solver.report()).unwrap_or(serde_json::Value::Null),
        allocated_columns: store
            .allocated_optional_columns()
            .iter()
            .map(|s| s.to_string())
            .collect(),
        store_heap_bytes: store.heap_bytes(),
        peak_rss_bytes: peak_rss_bytes(),
        series_rows: writer.series.rows(),
        snapshots: writer.collection.entries.len(),
    };
    summary.write(writer.folder.summary())?;
    Ok(summary)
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

/// Hand-built scenes for the core's unit tests (no parser needed).
#[cfg(test)]
pub(crate) mod test_support {
    use crate::geometry::Aabb;
    use crate::scene::{Material, NumericsSpec, OutputSpec, ProbeSpec, RestSpec, Scene};
    use landslide_rheology::newtonian::Newtonian;
    use landslide_rheology::{Eos, Law};
    use nalgebra::SVector;

    pub fn scene<const D: usize>(dp: f64) -> Scene<D> {
        let mut gravity = SVector::<f64, D>::zeros();
        gravity[D - 1] = -9.81;
        Scene {
            name: "test".into(),
            base_dir: ".".into(),
            file_label: "test.json".into(),
            gravity,
            dp,
            domain: Aabb {
                min: SVector::repeat(-1e3),
                max: SVector::repeat(1e3),
            },
            materials: vec![
                Material {
                    name: "water".into(),
                    density: 1000.0,
                    law: Law::Newtonian(Newtonian { viscosity: 1e-3 }),
                    eos: Eos::default(),
                },
                Material {
                    name: "mud".into(),
                    density: 1800.0,
                    law: Law::Newtonian(Newtonian { viscosity: 1.0 }),
                    eos: Eos::default(),
                },
            ],
            bodies: Vec::new(),
            water: None,
            boundaries: Vec::new(),
            end_time: 1.0,
            output: OutputSpec {
                interval: 0.1,
                vtk: true,
            },
            rest: RestSpec {
                enabled: true,
                speed_m_s: 1e-3,
                hold_time_s: 0.5,
                min_time_s: 0.0,
            },
            probes: ProbeSpec::default(),
            numerics: NumericsSpec::default(),
        }
    }

    pub fn scene_2d(dp: f64) -> Scene<2> {
        scene(dp)
    }

    pub fn scene_3d(dp: f64) -> Scene<3> {
        scene(dp)
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::scene_2d;
    use super::*;
    use crate::output::series::Series;
    use crate::solver::{MethodReport, StepError};
    use crate::store::Phase;
    use nalgebra::Vector2;

    #[test]
    fn step_towards_lands_on_the_output_time_without_slivers() {
        // Whole remainder when it fits, half of it when 1–2 stable steps remain, else dt.
        assert_eq!(step_towards(0.5, 1.0), (0.5, true));
        assert_eq!(step_towards(1.0 + 1e-13, 1.0), (1.0 + 1e-13, true));
        assert_eq!(step_towards(1.5, 1.0), (0.75, false));
        assert_eq!(step_towards(3.0, 1.0), (1.0, false));
    }

    /// Particles moving with `v(t) = v0·max(1 − t/t_stop, 0)` along x (uniform deceleration
    /// to rest at `t_stop`), integrated exactly: x(t) = x0 + v0·(t − t²/(2 t_stop)) until
    /// t_stop. Optional faults for the blow-up tests.
    struct Decelerating {
        store: ParticleStore<2>,
        t: f64,
        v0: f64,
        t_stop: f64,
        dt: f64,
        nan_at_step: Option<u64>,
        escape_at_step: Option<u64>,
        steps: u64,
        dt_history: Vec<f64>,
    }

    impl Decelerating {
        fn new(n: usize, v0: f64, t_stop: f64, dt: f64) -> Self {
            let mut store = ParticleStore::new();
            for k in 0..n {
                store.push(
                    Vector2::new(0.1 * k as f64, 0.0),
                    Vector2::new(v0, 0.0),
                    1.0,
                    1000.0,
                    0,
                    Phase::Soil,
                );
            }
            // A wall particle: never moves, never measured.
            store.push(
                Vector2::new(-1.0, -1.0),
                Vector2::zeros(),
                1.0,
                1000.0,
                0,
                Phase::Boundary,
            );
            Self {
                store,
                t: 0.0,
                v0,
                t_stop,
                dt,
                nan_at_step: None,
                escape_at_step: None,
                steps: 0,
                dt_history: Vec::new(),
            }
        }
        fn displacement(&self, t: f64) -> f64 {
            let t = t.min(self.t_stop);
            self.v0 * (t - t * t / (2.0 * self.t_stop))
        }
    }

    impl Solver<2> for Decelerating {
        fn method(&self) -> &'static str {
            "test"
        }
        fn store(&self) -> &ParticleStore<2> {
            &self.store
        }
        fn stable_dt(&self) -> f64 {
            self.dt
        }
        fn step(&mut self, dt: f64) -> Result<(), StepError> {
            self.steps += 1;
            self.dt_history.push(dt);
            let t1 = self.t + dt;
            let dx = self.displacement(t1) - self.displacement(self.t);
            let v = self.v0 * (1.0 - t1 / self.t_stop).max(0.0);
            for i in 0..self.store.len() {
                if self.store.phase[i] == Phase::Soil {
                    self.store.position[i][0] += dx;
                    self.store.velocity[i][0] = v;
                }
            }
            self.t = t1;
            if self.nan_at_step == Some(self.steps) {
                self.store.velocity[1][1] = f64::NAN;
            }
            if self.escape_at_step == Some(self.steps) {
                self.store.position[2][0] = 5e3;
            }
            Ok(())
        }
        fn report(&self) -> MethodReport {
            MethodReport {
                stages: vec!["move".into()],
                ..Default::default()
            }
        }
    }

    fn out_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("landslide-driver-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn stops_exactly_at_end_time_with_outputs_on_the_cadence() {
        let mut scene = scene_2d(0.1);
        scene.rest.enabled = false;
        scene.end_time = 0.35;
        scene.output.interval = 0.1;
        // dt 0.03 does not divide 0.1: outputs must still land on 0.1, 0.2, 0.3 and 0.35.
        let mut s = Decelerating::new(3, 1.0, 10.0, 0.03);
        let dir = out_dir("end");
        let mut calls = 0;
        let sum = run(
            &scene,
            &mut s,
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: true,
            },
            &mut |_| calls += 1,
        )
        .unwrap();
        assert!(!sum.failed);
        assert_eq!(sum.stopped_by, StopKind::EndTime);
        // Exact end time (the last step lands on it): tolerance 0.
        assert_eq!(sum.simulated_time_s, 0.35);
        assert_eq!(calls as u64, sum.steps);
        let series = Series::read(dir.join("series.csv")).unwrap();
        let times = series.column("time_s").unwrap();
        assert_eq!(times, vec![0.0, 0.1, 0.2, 0.3, 0.35]);
        // No step longer than the stable dt, none shorter than half of it except the landing ones.
        assert!(s.dt_history.iter().all(|&dt| dt <= 0.03 * (1.0 + 1e-12)));
        // Runout against the exact displacement (1e-12: exact arithmetic with rounding).
        let exact = s.displacement(0.35);
        assert!(
            (sum.runout_m.unwrap() - exact).abs() < 1e-12,
            "{:?} vs {exact}",
            sum.runout_m
        );
        assert_eq!(sum.snapshots, 5);
        let pvd = vtk::Collection::read(dir.join("snapshots.pvd")).unwrap();
        assert_eq!(pvd.len(), 5);
        assert!(pvd.iter().all(|(_, p)| p.is_file()));
        assert!(dir.join("summary.json").is_file());
        let back = RunSummary::read(dir.join("summary.json")).unwrap();
        assert_eq!(
            (back.steps, &back.stop_reason, back.simulated_time_s),
            (sum.steps, &sum.stop_reason, 0.35)
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn stops_at_rest_early_and_says_so() {
        let mut scene = scene_2d(0.1);
        scene.end_time = 10.0;
        scene.output.interval = 0.5;
        scene.rest = crate::scene::RestSpec {
            enabled: true,
            speed_m_s: 1e-3,
            hold_time_s: 0.5,
            min_time_s: 0.0,
        };
        // v0 = 1, stops at t = 1: rms < 1e-3 from t = 0.999 on, so rest is declared at about
        // 1.5 s (first step end with t − 0.999 ≥ 0.5; dt = 0.01 → within one step).
        let mut s = Decelerating::new(4, 1.0, 1.0, 0.01);
        let dir = out_dir("rest");
        let sum = run(
            &scene,
            &mut s,
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: false,
            },
            &mut |_| {},
        )
        .unwrap();
        assert_eq!(sum.stopped_by, StopKind::Rest);
        assert!(
            sum.stop_reason.starts_with("rest at t = "),
            "{}",
            sum.stop_reason
        );
        assert!(
            sum.stop_reason.contains("rms speed < 0.001 m/s for 0.5 s"),
            "{}",
            sum.stop_reason
        );
        assert!(
            (sum.simulated_time_s - 1.5).abs() <= 0.011,
            "{}",
            sum.simulated_time_s
        );
        // Peak mean speed is v0 at t = 0; sliding time = last time mean speed ≥ 1e-3, i.e. within
        // one step of t = 1 − 1e-3 (v = 1 − t).
        assert_eq!(sum.peak_speed_m_s, 1.0);
        assert_eq!(sum.peak_speed_time_s, 0.0);
        assert!(
            (sum.sliding_time_s - 0.999).abs() <= 0.011,
            "{}",
            sum.sliding_time_s
        );
        assert!(!sum.moving_at_end);
        // Runout of uniform deceleration: v0·t_stop/2 = 0.5 m.
        assert!((sum.runout_m.unwrap() - 0.5).abs() < 1e-9);
        // The rest state is written as the last series row.
        let series = Series::read(dir.join("series.csv")).unwrap();
        assert_eq!(
            *series.column("time_s").unwrap().last().unwrap(),
            sum.simulated_time_s
        );
        assert!(!dir.join("vtk").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn min_time_delays_rest() {
        let mut scene = scene_2d(0.1);
        scene.end_time = 10.0;
        scene.rest.min_time_s = 3.0;
        let mut s = Decelerating::new(2, 1.0, 1.0, 0.01);
        let dir = out_dir("mintime");
        let sum = run(
            &scene,
            &mut s,
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: false,
            },
            &mut |_| {},
        )
        .unwrap();
        assert_eq!(sum.stopped_by, StopKind::Rest);
        // Rest first holds at ~1.5 s but may not stop before 3 s; stops at the first step ≥ 3 s.
        assert!(
            sum.simulated_time_s >= 3.0 && sum.simulated_time_s <= 3.011,
            "{}",
            sum.simulated_time_s
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn nan_stops_the_run_and_keeps_the_outputs() {
        let mut scene = scene_2d(0.1);
        scene.rest.enabled = false;
        scene.end_time = 1.0;
        scene.output.interval = 0.1;
        let mut s = Decelerating::new(3, 1.0, 10.0, 0.01);
        // Step 25 ends at t = 0.25: outputs at 0, 0.1, 0.2 were written before.
        s.nan_at_step = Some(25);
        let dir = out_dir("nan");
        let sum = run(
            &scene,
            &mut s,
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: true,
            },
            &mut |_| {},
        )
        .unwrap();
        assert!(sum.failed);
        assert_eq!(sum.stopped_by, StopKind::BlowUp);
        let f = sum.failure.clone().unwrap();
        assert_eq!(f.step, 25);
        assert!((f.time_s - 0.25).abs() < 1e-12);
        assert_eq!(f.reason, "non-finite velocity at particle id 1");
        assert!(
            sum.stop_reason
                .starts_with("blow-up at step 25, t = 0.250000 s"),
            "{}",
            sum.stop_reason
        );
        let series = Series::read(dir.join("series.csv")).unwrap();
        assert_eq!(series.column("time_s").unwrap(), vec![0.0, 0.1, 0.2]);
        let bad = dir.join(f.snapshot.unwrap());
        assert!(bad.is_file());
        let snap = vtk::read_snapshot(&bad).unwrap();
        assert!(
            snap.arrays["velocity"].1[4].is_nan(),
            "bad state written as it was"
        );
        // 3 cadence snapshots + the failure snapshot, all listed in the collection.
        assert_eq!(
            vtk::Collection::read(dir.join("snapshots.pvd"))
                .unwrap()
                .len(),
            4
        );
        assert!(RunSummary::read(dir.join("summary.json")).unwrap().failed);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_particle_leaving_the_domain_is_caught_and_counted() {
        let mut scene = scene_2d(0.1);
        scene.rest.enabled = false;
        let mut s = Decelerating::new(3, 1.0, 10.0, 0.01);
        s.escape_at_step = Some(7);
        let dir = out_dir("escape");
        let sum = run(
            &scene,
            &mut s,
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: false,
            },
            &mut |_| {},
        )
        .unwrap();
        assert!(sum.failed);
        assert_eq!(sum.failure.as_ref().unwrap().step, 7);
        assert!(
            sum.stop_reason
                .contains("particle id 2 left the domain at [5000.0000, 0.0000]"),
            "{}",
            sum.stop_reason
        );
        assert_eq!(sum.particles_lost, 1);
        // The failure snapshot is written even with VTK output off.
        assert!(dir.join("vtk/failed_step_000007.vtu").is_file());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_collapsing_time_step_is_a_blow_up() {
        struct Shrinking(ParticleStore<2>, f64);
        impl Solver<2> for Shrinking {
            fn method(&self) -> &'static str {
                "test"
            }
            fn store(&self) -> &ParticleStore<2> {
                &self.0
            }
            fn stable_dt(&self) -> f64 {
                self.1
            }
            fn step(&mut self, _dt: f64) -> Result<(), StepError> {
                // Each step the stable dt drops by 5×: 1e-2·0.2^k after k steps.
                self.1 *= 0.2;
                Ok(())
            }
            fn report(&self) -> MethodReport {
                MethodReport::default()
            }
        }
        let mut scene = scene_2d(0.1);
        scene.rest.enabled = false;
        let mut store = ParticleStore::new();
        store.push(
            Vector2::zeros(),
            Vector2::new(1.0, 0.0),
            1.0,
            1000.0,
            0,
            Phase::Water,
        );
        let mut s = Shrinking(store, 1e-2);
        let dir = out_dir("dt");
        let sum = run(
            &scene,
            &mut s,
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: false,
            },
            &mut |_| {},
        )
        .unwrap();
        assert!(sum.failed);
        assert!(
            sum.stop_reason.contains("time step collapsed"),
            "{}",
            sum.stop_reason
        );
        // dt after k steps is 1e-2·0.2^k; first below the floor 1e-4·1e-2 when 0.2^k < 1e-4,
        // i.e. k = 6 (0.2^5 = 3.2e-4, 0.2^6 = 6.4e-5) → the 7th step is refused.
        assert_eq!(sum.failure.unwrap().step, 7);
        assert_eq!(sum.steps, 6);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_step_error_is_reported_with_its_step() {
        struct Failing(ParticleStore<2>);
        impl Solver<2> for Failing {
            fn method(&self) -> &'static str {
                "test"
            }
            fn store(&self) -> &ParticleStore<2> {
                &self.0
            }
            fn stable_dt(&self) -> f64 {
                0.1
            }
            fn step(&mut self, _dt: f64) -> Result<(), StepError> {
                Err(StepError::OutOfRange {
                    quantity: "density",
                    particle_id: 0,
                    value: -1.0,
                })
            }
            fn report(&self) -> MethodReport {
                MethodReport::default()
            }
            fn particles_lost(&self) -> usize {
                2
            }
        }
        let scene = scene_2d(0.1);
        let mut store = ParticleStore::new();
        store.push(
            Vector2::zeros(),
            Vector2::zeros(),
            1.0,
            1000.0,
            0,
            Phase::Water,
        );
        let dir = out_dir("steperr");
        let sum = run(
            &scene,
            &mut Failing(store),
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: false,
            },
            &mut |_| {},
        )
        .unwrap();
        assert!(sum.failed);
        assert_eq!(
            sum.stop_reason,
            "blow-up at step 1, t = 0.100000 s: density out of range at particle id 0: -1.000000e0"
        );
        // The method's own losses are counted.
        assert_eq!(sum.particles_lost, 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn summary_lists_tracked_points_and_gauges() {
        let mut scene = scene_2d(0.1);
        scene.rest.enabled = false;
        scene.end_time = 0.5;
        scene.probes.tracked = vec![crate::scene::TrackedSpec {
            name: "tip".into(),
            initial_position: vec![0.2, 0.0],
        }];
        scene.probes.gauges = vec![crate::scene::GaugeSpec {
            name: "g".into(),
            position: vec![0.0],
        }];
        let mut s = Decelerating::new(3, 1.0, 1.0, 0.01);
        let dir = out_dir("named");
        let sum = run(
            &scene,
            &mut s,
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: false,
            },
            &mut |_| {},
        )
        .unwrap();
        // Displacement at 0.5 s: v0(t − t²/2) = 0.375 m; peak speed v0 = 1 at t = 0 ... after the
        // first step (speeds are observed after steps; the t = 0 sample counts too).
        match &sum.probes["tip"] {
            ProbeResult::Tracked {
                particle_id,
                final_displacement_m,
                peak_speed_m_s,
                ..
            } => {
                assert_eq!(*particle_id, 2);
                assert!((final_displacement_m[0] - 0.375).abs() < 1e-12);
                assert_eq!(*peak_speed_m_s, 1.0);
            }
            other => panic!("{other:?}"),
        }
        // The gauge at x = 0 sees soil (no water in this scene) only at the start: particle at
        // x = 0, y = 0 → 0 + dp/2 = 0.05 m, then the band is empty.
        match &sum.probes["g"] {
            ProbeResult::Gauge {
                max_elevation_m,
                final_elevation_m,
                ..
            } => {
                assert!((max_elevation_m.unwrap() - 0.05).abs() < 1e-12);
                assert_eq!(*final_elevation_m, None);
            }
            other => panic!("{other:?}"),
        }
        let header = std::fs::read_to_string(dir.join("series.csv")).unwrap();
        assert!(header
            .lines()
            .next()
            .unwrap()
            .ends_with("tip_x_m,tip_y_m,tip_speed_m_s,g_elevation_m"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
