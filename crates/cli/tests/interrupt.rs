//! Interruption (issue 12 item 4, issue 18 item 2): SIGINT or SIGTERM stops the run after its
//! step with exit 128 + signal and a complete run folder (summary.json with stop reason
//! "interrupted", series.csv, deposit.csv, plots), so `plot` and `compare` work on it.

mod common;

use common::{landslide, tmp, WATER_COLUMN};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The test column run for 100 s of simulated time: far longer than the test waits.
fn long_scene() -> String {
    WATER_COLUMN.replace("\"end_time\": 0.05", "\"end_time\": 100.0")
}

/// Start the long scene in `d` into `out` and return once it is stepping (series rows written).
/// Through SPH (~0.7 s of wall per simulated second here): the MPM run of this 100-point
/// column stops itself at t = 1.23 s ("energy grew", step 2 333; the same at 16944cb), which
/// it reaches in 0.07 s of wall since the MPM hand-off fix, before the test's signal.
fn start_long_run(d: &std::path::Path, out: &std::path::Path) -> std::process::Child {
    std::fs::write(d.join("long.json"), long_scene()).unwrap();
    start_run(d, "long.json", "sph", out)
}

/// Start `landslide run SCENE --method METHOD` (one thread, no VTK) into `out` and return
/// once it is stepping.
fn start_run(
    d: &std::path::Path,
    scene: &str,
    method: &str,
    out: &std::path::Path,
) -> std::process::Child {
    let child = Command::new(env!("CARGO_BIN_EXE_landslide"))
        .args([
            "run",
            scene,
            "--method",
            method,
            "--no-vtk",
            "--threads",
            "1",
        ])
        .arg("--out")
        .arg(out)
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the run has written a few series rows (it is stepping), at most 60 s.
    let started = Instant::now();
    loop {
        let rows = std::fs::read_to_string(out.join("series.csv"))
            .map(|s| s.lines().count())
            .unwrap_or(0);
        if rows >= 4 {
            break;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the run never started stepping"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    child
}

fn interrupted_by(signal: &str, code: i32) {
    let d = tmp(&format!("interrupt-{signal}"));
    let out = d.join("run");
    let child = start_long_run(&d, &out);
    let killed = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "stderr: {err}");
    assert!(err.contains("interrupted at t = "), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["stopped_by"], "interrupted");
    assert_eq!(summary["failed"], false);
    let t = summary["simulated_time_s"].as_f64().unwrap();
    assert!(t > 0.0 && t < 100.0, "{t}");
    for f in ["series.csv", "deposit.csv", "energy.csv", "series.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    // The folder is a complete run folder: `plot` redraws it.
    let o = landslide(&["plot", out.to_str().unwrap()], &d);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn sigint_stops_after_the_step_with_a_complete_run_folder() {
    interrupted_by("INT", 130);
}

#[test]
fn sigterm_is_an_interruption_too() {
    interrupted_by("TERM", 143);
}

/// Issue 18 item 4: a live run's folder is locked; a second run there is refused with exit 2
/// naming the holder's process id, and the first run is not disturbed.
#[test]
fn a_second_run_into_a_live_runs_folder_is_refused() {
    let d = tmp("lock");
    let out = d.join("run");
    let first = start_long_run(&d, &out);
    let pid = first.id();
    let o = landslide(
        &[
            "run",
            "long.json",
            "--method",
            "sph",
            "--out",
            out.to_str().unwrap(),
        ],
        &d,
    );
    common::assert_one_line_error(&o, &["in use by process", &pid.to_string()]);
    Command::new("kill")
        .args(["-INT", &pid.to_string()])
        .status()
        .unwrap();
    let o = first.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130));
    // The lock is gone with the run: the folder takes a new run.
    assert!(!out.join(".landslide.lock").exists());
}

/// Issue 18 item 1, end to end: a run stopped by SIGINT writes a checkpoint, `landslide
/// resume RUN_DIR` continues it, and the folder then holds what the run in one go writes,
/// byte for byte (series.csv, energy.csv, deposit.csv; summary.json but for wall times),
/// through both methods. Reference: the uninterrupted run; tolerance: none.
#[test]
fn an_interrupted_run_resumed_matches_the_run_in_one_go() {
    // Seconds of wall time each, interrupted within the first 0.05 s simulated. (MPM's
    // column is run to 0.9 s: to 6 s at dp 0.02 it stops at t = 0.95 s with "energy grew", a
    // defect of MPM water sloshing recorded for the verification issue.)
    for (method, end, dp) in [("sph", "6.0", "0.02"), ("mpm", "0.9", "0.01")] {
        let d = tmp(&format!("resume-{method}"));
        let scene = WATER_COLUMN
            .replace("\"end_time\": 0.05", &format!("\"end_time\": {end}"))
            .replace("\"dp\": 0.02", &format!("\"dp\": {dp}"));
        std::fs::write(d.join("six.json"), scene).unwrap();
        let whole = landslide(
            &[
                "run",
                "six.json",
                "--method",
                method,
                "--no-vtk",
                "--threads",
                "1",
                "--out",
                "whole",
            ],
            &d,
        );
        assert!(
            whole.status.success(),
            "{}",
            String::from_utf8_lossy(&whole.stderr)
        );
        let part = d.join("part");
        let child = start_run(&d, "six.json", method, &part);
        let killed = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(130), "{method}: {err}");
        assert!(err.contains("landslide resume"), "{method}: {err}");
        let o = landslide(&["resume", "part", "--threads", "1"], &d);
        assert!(
            o.status.success(),
            "{method}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        for f in ["series.csv", "energy.csv", "deposit.csv"] {
            let a = std::fs::read(d.join("whole").join(f)).unwrap();
            let b = std::fs::read(part.join(f)).unwrap();
            assert!(a == b, "{method}: {f} differs after resume");
        }
        let physics = |dir: &std::path::Path| {
            let mut v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                    .unwrap();
            let o = v.as_object_mut().unwrap();
            for k in [
                "wall_time_s",
                "step_wall_time_s",
                "particle_steps_per_s",
                "peak_rss_bytes",
                "method_report",
                "store_heap_bytes",
            ] {
                o.remove(k);
            }
            v
        };
        assert_eq!(physics(&d.join("whole")), physics(&part), "{method}");
    }
}
