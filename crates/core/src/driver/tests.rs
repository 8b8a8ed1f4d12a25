//! The driver's tests: scripted solvers whose exact motion is known, run to each kind of stop.

use super::*;
use crate::output::series::Series;
use crate::output::summary::ProbeResult;
use crate::output::vtk;
use crate::solver::{MethodReport, StepError};
use crate::store::{ParticleStore, Phase};
use crate::test_support::scene_2d;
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
    fn store_mut(&mut self) -> Option<&mut ParticleStore<2>> {
        Some(&mut self.store)
    }
    fn save_state(&self, out: &mut crate::checkpoint::StateWriter) -> Result<(), String> {
        out.f64("t", self.t);
        out.u64("steps", self.steps);
        Ok(())
    }
    fn restore_state(
        &mut self,
        input: &mut crate::checkpoint::StateReader<'_>,
    ) -> Result<(), String> {
        self.t = input.f64("t")?;
        self.steps = input.u64("steps")?;
        Ok(())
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

/// A stable step that is tiny from the start (a density of 1e-300, a cfl of 1e-300) never
/// shrinks relative to itself: the absolute floor end_time / 1e12 stops it before the first step.
#[test]
fn a_step_below_the_absolute_floor_is_a_blow_up_at_once() {
    struct Tiny(ParticleStore<2>);
    impl Solver<2> for Tiny {
        fn method(&self) -> &'static str {
            "test"
        }
        fn store(&self) -> &ParticleStore<2> {
            &self.0
        }
        fn stable_dt(&self) -> f64 {
            // end time 1 s / 1e13: below the floor 1 s / 1e12.
            1e-13
        }
        fn step(&mut self, _dt: f64) -> Result<(), StepError> {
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
        Vector2::zeros(),
        1.0,
        1000.0,
        0,
        Phase::Water,
    );
    let dir = out_dir("tiny-dt");
    let sum = run(
        &scene,
        &mut Tiny(store),
        &RunOptions {
            out_dir: dir.clone(),
            write_vtk: false,
        },
        &mut |_| {},
    )
    .unwrap();
    assert!(sum.failed);
    assert_eq!(sum.steps, 0);
    assert!(
        sum.stop_reason.contains("end time / 1e12"),
        "{}",
        sum.stop_reason
    );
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

/// Issue 18 item 1: a run interrupted (with a checkpoint) at step k and resumed from it writes
/// the same series.csv, energy.csv and summary numbers as the run in one go, byte for byte,
/// whatever k (before, on and between output times; a rest stop at the end).
#[test]
fn a_resumed_run_is_byte_identical_to_one_in_one_go() {
    use crate::checkpoint::Checkpoint;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let mut scene = scene_2d(0.1);
    scene.end_time = 3.0;
    scene.output.interval = 0.1;
    scene.rest = crate::scene::RestSpec {
        enabled: true,
        speed_m_s: 1e-3,
        hold_time_s: 0.5,
        min_time_s: 0.0,
    };
    scene.probes.tracked = vec![crate::scene::TrackedSpec {
        name: "tip".into(),
        initial_position: vec![0.2, 0.0],
    }];
    // dt 0.03 does not divide the 0.1 s cadence: landings and slivers on the way.
    let solver = || Decelerating::new(4, 1.0, 1.0, 0.03);
    let identity = Identity {
        build: "test".into(),
        scene_text: "{}".into(),
        scene_label: "test.json".into(),
    };
    let whole_dir = out_dir("whole");
    let whole = run(
        &scene,
        &mut solver(),
        &RunOptions {
            out_dir: whole_dir.clone(),
            write_vtk: true,
        },
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(whole.stopped_by, StopKind::Rest);
    let read = |d: &PathBuf, f: &str| std::fs::read(d.join(f)).unwrap();
    let physics = |d: &PathBuf| {
        let mut v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(d.join("summary.json")).unwrap()).unwrap();
        for k in [
            "wall_time_s",
            "step_wall_time_s",
            "particle_steps_per_s",
            "peak_rss_bytes",
        ] {
            v.as_object_mut().unwrap().remove(k);
        }
        v
    };
    for stop_after in [1u64, 3, 4, 17, 40] {
        let dir = out_dir(&format!("part-{stop_after}"));
        let signal = AtomicUsize::new(0);
        let control = Control {
            interrupt: &signal,
            checkpoint_every: None,
            identity: Some(&identity),
            resume: None,
        };
        let first = run_controlled(
            &scene,
            &mut solver(),
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: true,
            },
            &mut |p| {
                if p.step == stop_after {
                    signal.store(2, Ordering::Relaxed);
                }
            },
            &control,
        )
        .unwrap();
        assert_eq!(first.stopped_by, StopKind::Interrupted, "k = {stop_after}");
        let c = Checkpoint::read(&dir.join(crate::checkpoint::FILE)).unwrap();
        assert_eq!(c.header.driver.steps, stop_after);
        let mut resumed = solver();
        restore_solver(&mut resumed, &c).unwrap();
        let never = AtomicUsize::new(0);
        let again = Control {
            interrupt: &never,
            checkpoint_every: None,
            identity: Some(&identity),
            resume: Some(&c),
        };
        let sum = run_controlled(
            &scene,
            &mut resumed,
            &RunOptions {
                out_dir: dir.clone(),
                write_vtk: true,
            },
            &mut |_| {},
            &again,
        )
        .unwrap();
        assert_eq!(sum.steps, whole.steps, "k = {stop_after}");
        for f in ["series.csv", "energy.csv", "deposit.csv", "snapshots.pvd"] {
            if read(&dir, f) != read(&whole_dir, f) {
                let _ = std::fs::copy(
                    dir.join(f),
                    std::env::temp_dir().join(format!("ckpt-part-{f}")),
                );
                let _ = std::fs::copy(
                    whole_dir.join(f),
                    std::env::temp_dir().join(format!("ckpt-whole-{f}")),
                );
                panic!("k = {stop_after}: {f} differs");
            }
        }
        assert_eq!(physics(&dir), physics(&whole_dir), "k = {stop_after}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
    std::fs::remove_dir_all(&whole_dir).unwrap();
}
