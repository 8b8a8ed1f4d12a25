//! `landslide compare` end to end on two tiny run folders (a 100-particle water column run
//! for 0.05 s through SPH and MPM): the table's values and relative errors come from the
//! folders' summary.json, the reference is found from the scene name or given, the PNGs
//! are written, and bad input is one line with exit 2.

mod common;

use common::{assert_one_line_error, landslide, stderr, tmp, WATER_COLUMN as SCENE};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The folder holding `sph/` and `mpm/` run folders of the scene (run once per test binary).
fn runs() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = tmp("runs");
        std::fs::write(d.join("small.json"), SCENE).unwrap();
        for m in ["sph", "mpm"] {
            let o = landslide(
                &[
                    "run",
                    "small.json",
                    "--method",
                    m,
                    "--out",
                    m,
                    "--threads",
                    "1",
                ],
                &d,
            );
            assert_eq!(o.status.code(), Some(0), "{m}: {}", stderr(&o));
        }
        d
    })
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// Cells of the markdown table row starting with `| {name} |`.
fn row(md: &str, name: &str) -> Vec<String> {
    let line = md
        .lines()
        .find(|l| l.starts_with(&format!("| {name} |")))
        .unwrap_or_else(|| panic!("no row {name:?} in\n{md}"));
    line.trim_matches('|')
        .split('|')
        .map(|c| c.trim().to_string())
        .collect()
}

fn pct(cell: &str) -> f64 {
    cell.trim_end_matches('%').trim().parse().unwrap()
}

fn assert_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[1..4], b"PNG", "{}", path.display());
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

#[test]
fn compare_tabulates_each_run_against_the_given_reference() {
    let d = runs();
    // Synthetic reference: runout 0.02 m observed (0.025 m simulated), peak speed 0.3 m/s
    // simulated, and three published points.
    let reference = r#"{"case": "small", "source": "synthetic test values",
      "metrics": {"runout_m": {"field": 0.02, "paper_sim": 0.025}, "peak_speed_m_s": {"paper_sim": 0.3}},
      "series": [{"time_s": 0.0, "runout_m": 0.0, "speed_m_s": 0.0}, {"time_s": 0.03, "speed_m_s": 0.25},
                 {"time_s": 0.05, "runout_m": 0.02}]}"#;
    std::fs::write(d.join("ref.json"), reference).unwrap();
    let o = landslide(
        &[
            "compare",
            "sph",
            "mpm",
            "--reference",
            "ref.json",
            "--out",
            "cmp",
        ],
        d,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let md = std::fs::read_to_string(d.join("cmp/compare.md")).unwrap();
    assert!(
        md.contains(
            // Runs named as a reader names them: method and spacing.
            "| metric | field | paper simulation | SPH dp 0.02 m | error | MPM dp 0.02 m | error |"
        ),
        "{md}"
    );
    // Values are printed to 4 significant digits and errors to 0.1 %: tolerances 5e-4
    // relative and 0.051 percentage points. Errors are against the field value when
    // published (runout), else the paper's simulation (peak speed).
    for (name, key, target) in [
        ("runout (m)", "runout_m", 0.02),
        ("peak speed (m/s)", "peak_speed_m_s", 0.3),
    ] {
        let cells = row(&md, name);
        assert_eq!(cells.len(), 7, "{cells:?}");
        for (k, method) in ["sph", "mpm"].iter().enumerate() {
            let v = summary(&d.join(method))[key].as_f64().unwrap();
            let shown: f64 = cells[3 + 2 * k].parse().unwrap();
            assert!(
                (shown - v).abs() <= 5e-4 * v.abs(),
                "{method} {key}: {shown} vs {v}"
            );
            let e = 100.0 * (v - target) / target;
            let shown_e = pct(&cells[4 + 2 * k]);
            assert!(
                (shown_e - e).abs() <= 0.051,
                "{method} {key}: {shown_e} % vs {e} %"
            );
        }
    }
    // No published sliding time: no error.
    let cells = row(&md, "sliding time (s)");
    assert_eq!((cells[1].as_str(), cells[4].as_str()), ("–", "–"));
    // Runs table and the snapshots compare reads (the last VTU of each folder).
    assert!(row(&md, "SPH dp 0.02 m")[1] == "sph" && row(&md, "MPM dp 0.02 m")[1] == "mpm");
    // Each run folder keeps the scene that ran, which the snapshots draw their walls from.
    for m in ["sph", "mpm"] {
        let scene = std::fs::read_to_string(d.join(m).join("scene.json")).unwrap();
        let parse = |t: &str| serde_json::from_str::<serde_json::Value>(t).unwrap();
        assert_eq!(parse(&scene), parse(SCENE), "{m}/scene.json");
    }
    assert_eq!(md.matches("vtk/snapshot_00005.vtu").count(), 2, "{md}");
    for png in [
        "compare_series.png",
        "compare_deposit.png",
        "compare_snapshots.png",
    ] {
        assert_png(&d.join("cmp").join(png));
        assert!(md.contains(&format!("]({png})")), "{png} not linked");
    }
}

#[test]
fn compare_finds_the_shipped_reference_from_the_scene_name() {
    let d = runs();
    // The same run folder, relabelled as the shipped case aso-lab-2d (only summary.json's
    // scene name changes), must pick up benchmarks/reference/aso-lab-2d.json by itself.
    let lab = d.join("as-lab");
    let _ = std::fs::remove_dir_all(&lab);
    copy_dir(&d.join("sph"), &lab);
    let mut s = summary(&lab);
    s["scene"] = serde_json::json!("aso-lab-2d");
    // A summary from before runout_p995_m existed: compare takes it from series.csv.
    let robust = s["runout_p995_m"].as_f64().unwrap();
    s.as_object_mut().unwrap().remove("runout_p995_m");
    std::fs::write(lab.join("summary.json"), s.to_string()).unwrap();
    // No snapshot in the folder: the side-by-side panel says so instead of failing.
    std::fs::remove_dir_all(lab.join("vtk")).unwrap();
    std::fs::remove_file(lab.join("snapshots.pvd")).unwrap();
    let o = landslide(&["compare", "as-lab", "mpm", "--out", "cmp-lab"], d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let md = std::fs::read_to_string(d.join("cmp-lab/compare.md")).unwrap();
    assert!(md.contains("reference/aso-lab-2d.json"), "{md}");
    // Paper 001 (reference file): runout 65 m field, 70.3 m simulated; peak 6.2 m/s at 7.5 s.
    let cells = row(&md, "runout (m)");
    assert_eq!((cells[1].as_str(), cells[2].as_str()), ("65.00", "70.30"));
    let cells = row(&md, "time of peak speed (s)");
    assert_eq!(cells[2], "7.500");
    // Printed to 4 significant digits (tolerance 5e-4 relative, as above).
    let shown: f64 = row(&md, "robust runout, 99.5th percentile (m)")[3]
        .parse()
        .unwrap();
    assert!(
        (shown - robust).abs() <= 5e-4 * robust.abs(),
        "{shown} vs {robust}"
    );
    assert!(
        md.contains("- SPH dp 0.02 m: no VTK snapshot in the folder"),
        "{md}"
    );
    assert_png(&d.join("cmp-lab/compare_snapshots.png"));
}

#[test]
fn bad_folders_and_references_are_one_line_exit_2() {
    let d = runs();
    let empty = d.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = landslide(&["compare", "sph", "empty"], d);
    assert_one_line_error(&o, &["empty", "summary.json"]);
    let o = landslide(&["compare", "no-such-dir"], d);
    assert_one_line_error(&o, &["no-such-dir", "no such run folder"]);
    std::fs::write(
        d.join("bad-ref.json"),
        r#"{"metrics": {"runout_m": {"field": "far"}}}"#,
    )
    .unwrap();
    let o = landslide(&["compare", "sph", "--reference", "bad-ref.json"], d);
    assert_one_line_error(
        &o,
        &[
            "bad-ref.json",
            "metrics.runout_m.field",
            "expected a number",
        ],
    );
    let o = landslide(&["compare", "--help"], d);
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(
        help.contains("--reference") && help.contains("--out"),
        "{help}"
    );
}
