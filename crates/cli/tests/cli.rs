//! The `landslide` binary end to end: help, cases, bad scenes (exit 2, one line), a small
//! run through each method (exit 0, run folder complete), a blow-up (exit 3, outputs kept)
//! and `plot` on the folder it left.

mod common;

use common::{assert_one_line_error, landslide, stderr, tmp};
use std::path::Path;

/// A 0.2 m × 0.2 m water column (dp 0.02 → 100 particles) in a 0.6 m × 0.4 m open tank.
fn small_scene(extra_body_field: &str, material: &str) -> String {
    format!(
        r#"{{
  "name": "small",
  "dimension": 2,
  "gravity": [0.0, -9.81],
  "dp": 0.02,
  "domain": {{ "min": [-0.1, -0.1], "max": [0.7, 0.6] }},
  "materials": {{ "water": {{ "density": 1000.0, "rheology": {{ "law": "newtonian", "viscosity": 0.001 }} }} }},
  "bodies": [ {{ "name": "column", "shape": {{ "box": {{ "min": [0.0, 0.0], "max": [0.2, 0.2] }} }}, "material": "{material}", "phase": "water"{extra_body_field} }} ],
  "boundaries": [ {{ "name": "tank", "geometry": {{ "container": {{ "min": [0.0, 0.0], "max": [0.6, 0.4], "open_top": true }} }}, "contact": "free_slip" }} ],
  "end_time": 0.02,
  "output": {{ "interval": 0.01 }},
  "rest": {{ "enabled": false }},
  "probes": {{ "gauges": [ {{ "name": "g", "position": [0.1] }} ] }}
}}"#
    )
}

#[test]
fn help_works_on_every_command() {
    let d = tmp("help");
    for args in [
        &["--help"][..],
        &["run", "--help"],
        &["cases", "--help"],
        &["plot", "--help"],
    ] {
        let o = landslide(args, &d);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("Usage"),
            "{args:?}"
        );
    }
    let run_help = String::from_utf8_lossy(&landslide(&["run", "--help"], &d).stdout).into_owned();
    for flag in [
        "--method",
        "--out",
        "--dp",
        "--threads",
        "--end-time",
        "--no-vtk",
    ] {
        assert!(run_help.contains(flag), "{flag} missing from run --help");
    }
}

#[test]
fn cases_lists_the_shipped_dam_break() {
    let o = landslide(&["cases"], &tmp("cases"));
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.lines()
            .any(|l| l.starts_with("dam-break-2d ") && l.contains("2D")),
        "{out}"
    );
}

#[test]
fn unknown_field_is_one_line_exit_2() {
    let d = tmp("unknown-field");
    std::fs::write(
        d.join("bad.json"),
        small_scene(r#", "colour": "red""#, "water"),
    )
    .unwrap();
    let o = landslide(&["run", "bad.json"], &d);
    assert_one_line_error(&o, &["bad.json", "bodies[0]", "unknown field `colour`"]);
}

#[test]
fn unknown_material_is_one_line_exit_2() {
    let d = tmp("unknown-material");
    std::fs::write(d.join("bad.json"), small_scene("", "sand")).unwrap();
    let o = landslide(&["run", "bad.json"], &d);
    assert_one_line_error(
        &o,
        &[
            "bad.json",
            "bodies[0].material",
            "no material named \"sand\"",
            "water",
        ],
    );
}

#[test]
fn unknown_case_and_bad_override_are_exit_2() {
    let d = tmp("unknown-case");
    let o = landslide(&["run", "no-such-case"], &d);
    assert_one_line_error(&o, &["no-such-case", "dam-break-2d"]);
    std::fs::write(d.join("ok.json"), small_scene("", "water")).unwrap();
    // A bad flag is named as the flag, not blamed on the scene file.
    let o = landslide(&["run", "ok.json", "--dp", "-1"], &d);
    assert_one_line_error(&o, &["--dp", "expected a positive number, got -1"]);
    assert!(!stderr(&o).contains("ok.json"), "{}", stderr(&o));
    let o = landslide(&["run", "ok.json", "--end-time", "0"], &d);
    assert_one_line_error(&o, &["--end-time", "got 0"]);
    // A spacing the scene cannot take names the flag it came from.
    let o = landslide(&["run", "ok.json", "--dp", "1e308"], &d);
    assert_one_line_error(
        &o,
        &[
            "ok.json",
            "bodies[0].shape",
            "dp = 1e308",
            "(with --dp 1e308)",
        ],
    );
}

fn check_run_folder(dir: &Path, method: &str) {
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["method"], method);
    assert_eq!(summary["dimension"], 2);
    assert_eq!(summary["failed"], false);
    // 0.02 s at an output interval of 0.01 s: rows at 0, 0.01, 0.02.
    assert_eq!(summary["simulated_time_s"], 0.02);
    assert_eq!(summary["series_rows"], 3);
    for key in [
        "particles",
        "steps",
        "wall_time_s",
        "particle_steps_per_s",
        "stop_reason",
        "runout_m",
        "front_position_m",
        "peak_speed_m_s",
        "peak_speed_time_s",
        "sliding_time_s",
        "particles_lost",
        "method_report",
        "allocated_columns",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(summary["probes"]["g"]["kind"], "gauge");
    for f in [
        "series.csv",
        "deposit.csv",
        "snapshots.pvd",
        "series.png",
        "snapshot.png",
        "vtk/snapshot_00002.vtu",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing in {}", dir.display());
    }
}

#[test]
fn small_runs_through_both_methods_and_plot_redraws() {
    let d = tmp("runs");
    std::fs::write(d.join("small.json"), small_scene("", "water")).unwrap();
    for method in ["sph", "mpm"] {
        let o = landslide(
            &["run", "small.json", "--method", method, "--threads", "1"],
            &d,
        );
        assert_eq!(o.status.code(), Some(0), "{method}: {}", stderr(&o));
        check_run_folder(&d.join(format!("runs/small-{method}")), method);
    }
    // `plot` redraws from the folder alone.
    let folder = d.join("runs/small-sph");
    std::fs::remove_file(folder.join("series.png")).unwrap();
    std::fs::remove_file(folder.join("snapshot.png")).unwrap();
    let o = landslide(&["plot", folder.to_str().unwrap()], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(folder.join("series.png").is_file() && folder.join("snapshot.png").is_file());
}

#[test]
fn a_body_falling_out_of_the_domain_is_exit_3_with_outputs_kept() {
    // No walls: the column falls freely and leaves the domain through its floor at y = −0.1
    // after √(2·0.1/9.81) ≈ 0.14 s, well before the end time of 1 s.
    let d = tmp("blowup");
    let text = small_scene("", "water")
        .replace(r#"{ "name": "tank", "geometry": { "container": { "min": [0.0, 0.0], "max": [0.6, 0.4], "open_top": true } }, "contact": "free_slip" }"#, "")
        .replace(r#""end_time": 0.02"#, r#""end_time": 1.0"#)
        .replace(r#""interval": 0.01"#, r#""interval": 0.05"#);
    std::fs::write(d.join("fall.json"), text).unwrap();
    let o = landslide(&["run", "fall.json", "--out", "out", "--threads", "1"], &d);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("left the domain"), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("out/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["failed"], true);
    assert!(summary["particles_lost"].as_u64().unwrap() >= 1);
    let t = summary["simulated_time_s"].as_f64().unwrap();
    assert!(t > 0.1 && t < 0.3, "left at t = {t}");
    // Rows at 0, 0.05, 0.1 at least were kept, and the bad state was written.
    let series = std::fs::read_to_string(d.join("out/series.csv")).unwrap();
    assert!(series.lines().count() >= 4, "{series}");
    assert!(summary["failure"]["snapshot"]
        .as_str()
        .is_some_and(|s| d.join("out").join(s).is_file()));
}

/// Issue 18 item 5: a scene beyond the machine is refused before anything is allocated, with
/// the estimate in the one-line message (exit 2); `--allow-large` is named as the way out.
#[test]
fn costs_beyond_the_machine_are_refused_up_front() {
    let d = tmp("costs");
    let base: serde_json::Value = serde_json::from_str(common::WATER_COLUMN).unwrap();
    let variant = |name: &str, f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = base.clone();
        f(&mut v);
        std::fs::write(d.join(name), v.to_string()).unwrap();
    };
    // An MPM cell of a micrometre over a 0.2 m column: ~4e10 grid nodes.
    variant("cell.json", &|v| {
        v["numerics"] = serde_json::json!({"mpm": {"cell_size": 1e-6}})
    });
    let o = landslide(&["run", "cell.json", "--method", "mpm"], &d);
    assert_one_line_error(&o, &["cell.json", "grid nodes", "--allow-large"]);
    // A million SPH wall layers.
    variant("layers.json", &|v| {
        v["numerics"] = serde_json::json!({"sph": {"boundary_layers": 1000000}})
    });
    let o = landslide(&["run", "layers.json", "--method", "sph"], &d);
    assert_one_line_error(&o, &["layers.json", "wall particles", "memory"]);
    // A snapshot every nanosecond: 5e7 output times.
    variant("interval.json", &|v| {
        v["output"]["interval"] = serde_json::json!(1e-9)
    });
    for m in ["sph", "mpm"] {
        let o = landslide(&["run", "interval.json", "--method", m], &d);
        assert_one_line_error(&o, &["interval.json", "output times", "output.interval"]);
    }
    // A density of 1e-300 makes the first MPM step ~1e-150 s.
    variant("density.json", &|v| {
        v["materials"]["water"]["density"] = serde_json::json!(1e-300)
    });
    let o = landslide(&["run", "density.json", "--method", "mpm"], &d);
    assert_one_line_error(&o, &["density.json", "first stable time step", "steps"]);
}

/// Issue 18 item 6: the other method's `numerics` block is validated too.
#[test]
fn both_numerics_blocks_are_validated_whatever_the_method() {
    let d = tmp("numerics-both");
    let mut v: serde_json::Value = serde_json::from_str(common::WATER_COLUMN).unwrap();
    v["numerics"] = serde_json::json!({"sph": {"cfl": "0.2"}});
    std::fs::write(d.join("s.json"), v.to_string()).unwrap();
    let o = landslide(&["run", "s.json", "--method", "mpm"], &d);
    assert_one_line_error(&o, &["s.json", "numerics.sph.cfl"]);
    v["numerics"] = serde_json::json!({"mpm": {"cell_sise": 0.1}});
    std::fs::write(d.join("m.json"), v.to_string()).unwrap();
    let o = landslide(&["run", "m.json", "--method", "sph"], &d);
    assert_one_line_error(&o, &["m.json", "numerics.mpm.cell_sise", "unknown field"]);
}

/// A 0.2 m soil block on a floor with the given rheology and `numerics` (for the refusals of
/// laws a method cannot run as given).
fn soil_scene(rheology: &str, numerics: &str) -> String {
    format!(
        r#"{{
  "name": "soil", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.02,
  "domain": {{ "min": [-0.1, -0.1], "max": [0.7, 0.6] }},
  "materials": {{ "clay": {{ "density": 1800.0, "rheology": {rheology} }} }},
  "bodies": [ {{ "shape": {{ "box": {{ "min": [0.0, 0.0], "max": [0.2, 0.2] }} }}, "material": "clay", "phase": "soil" }} ],
  "boundaries": [ {{ "geometry": {{ "polyline": {{ "points": [[-0.1, 0.0], [0.7, 0.0]] }} }}, "contact": "no_slip" }} ],
  "end_time": 0.01, "output": {{ "interval": 0.01 }}, "rest": {{ "enabled": false }},
  "numerics": {numerics}
}}"#
    )
}

#[test]
fn softening_a_method_cannot_run_as_given_is_one_line_exit_2() {
    let d = tmp("softening-refusals");
    let mc = |extra: &str| {
        format!(
            r#"{{ "law": "mohr_coulomb", "young_modulus": 1e6, "poisson_ratio": 0.3, "cohesion": 5000.0,
                 "friction_angle": 0.0, "softening": {{ "sensitivity": 4.0, "strain_95": 1.0{extra} }} }}"#
        )
    };
    // SPH runs rate laws without per-particle state: a softening coulomb_yield is refused
    // there (it indexed a state it was never given), and runs through MPM.
    let cy = r#"{ "law": "coulomb_yield", "cohesion": 100.0, "friction_angle": 20.0, "viscosity": 1.0, "regularisation": 100.0, "max_viscosity": 1e4,
                 "softening": { "sensitivity": 4.0, "strain_95": 1.0 } }"#;
    std::fs::write(d.join("cy.json"), soil_scene(cy, "{}")).unwrap();
    let o = landslide(
        &["run", "cy.json", "--method", "sph", "--out", "cy-sph"],
        &d,
    );
    assert_one_line_error(
        &o,
        &[
            "cy.json",
            "materials.clay.rheology.softening",
            "not supported by SPH",
        ],
    );
    let o = landslide(
        &["run", "cy.json", "--method", "mpm", "--out", "cy-mpm"],
        &d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // An internal length below dp averages nothing; with a periodic direction the average
    // would not wrap. Both methods refuse both.
    std::fs::write(
        d.join("short.json"),
        soil_scene(&mc(r#", "internal_length": 0.01"#), "{}"),
    )
    .unwrap();
    let periodic = r#"{ "sph": { "periodic": { "axis": 0, "min": -0.1, "max": 0.7 } },
                        "mpm": { "periodic": { "axis": 0, "min": -0.1, "max": 0.7 } } }"#;
    std::fs::write(
        d.join("wrap.json"),
        soil_scene(&mc(r#", "internal_length": 0.08"#), periodic),
    )
    .unwrap();
    for method in ["sph", "mpm"] {
        let o = landslide(&["run", "short.json", "--method", method], &d);
        assert_one_line_error(
            &o,
            &[
                "short.json",
                "materials.clay.rheology.softening.internal_length",
                "at least dp = 0.02",
            ],
        );
        let o = landslide(&["run", "wrap.json", "--method", method], &d);
        assert_one_line_error(
            &o,
            &[
                "wrap.json",
                "materials.clay.rheology.softening.internal_length",
                &format!("numerics.{method}.periodic"),
            ],
        );
    }
}
