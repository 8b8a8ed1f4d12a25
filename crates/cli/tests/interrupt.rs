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
fn start_long_run(d: &std::path::Path, out: &std::path::Path) -> std::process::Child {
    std::fs::write(d.join("long.json"), long_scene()).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_landslide"))
        .args([
            "run",
            "long.json",
            "--method",
            "mpm",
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
