//! `landslide sweep` and `sweep merge` end to end: a tiny 2-factor orthogonal design (a
//! 2 × 2 full factorial of gravity and column height on a 100-particle water column run for
//! 0.05 s) sharded 1/2 and 2/2 into two folders, then merged; the merged analysis must be
//! `landslide_report::study::analyse` of the merged values. Also: paper 002's Table 3 as rows
//! reproduces the range analysis recomputed from it, and bad input is one line, exit 2.

use landslide_report::study::{analyse, SweepFile};
use serde_json::{json, Value};
mod common;

use common::{assert_one_line_error, landslide, landslide_env, stderr, tmp, WATER_COLUMN as BASE};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// 2 × 2 full factorial (orthogonal): gravity 9.81 / 5 m/s², column height 0.2 / 0.3 m.
fn tiny_sweep(gravity_path: &str) -> String {
    json!({
        "name": "tiny", "base": "small", "source": "test design",
        "factors": [
            {"name": "gravity", "unit": "m/s2", "levels": [9.81, 5.0],
             "targets": [{"path": gravity_path, "scale": -1.0}]},
            {"name": "height", "unit": "m", "levels": [0.2, 0.3],
             "targets": [{"path": "bodies[0].shape.box.max[1]"}]}
        ],
        "runs": [[1, 1], [1, 2], [2, 1], [2, 2]]
    })
    .to_string()
}

/// A folder with the base scene, the sweep file and shards 1/2 (`s1/`) and 2/2 (`s2/`) run.
fn sharded() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = tmp("shards");
        std::fs::write(d.join("small.json"), BASE).unwrap();
        std::fs::write(d.join("tiny.sweep.json"), tiny_sweep("gravity[1]")).unwrap();
        for (shard, out) in [("1/2", "s1"), ("2/2", "s2")] {
            let o = landslide(
                &[
                    "sweep",
                    "tiny.sweep.json",
                    "--shard",
                    shard,
                    "--out",
                    out,
                    "--no-vtk",
                ],
                &d,
            );
            assert_eq!(o.status.code(), Some(0), "{shard}: {}", stderr(&o));
        }
        d
    })
}

/// The CSV as header + rows of fields (no quoted commas in the columns read here).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    // The analysis is recomputed from the same numbers (CSV and JSON round-trip f64
    // exactly), so only summation-order round-off may differ: 1e-12 relative.
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn shards_split_the_runs_and_merge_reproduces_study_analyse() {
    let d = sharded();
    // Round robin: shard 1/2 has runs 1 and 3, shard 2/2 runs 2 and 4.
    for (dir, mine, other) in [("s1", [1, 3], [2, 4]), ("s2", [2, 4], [1, 3])] {
        for k in mine {
            assert!(
                d.join(format!("{dir}/run-{k}/row.json")).is_file(),
                "{dir} run {k}"
            );
            assert!(d.join(format!("{dir}/run-{k}/summary.json")).is_file());
        }
        for k in other {
            assert!(
                !d.join(format!("{dir}/run-{k}")).exists(),
                "{dir} has run {k}"
            );
        }
    }
    let (_, shard_rows) = read_csv(&d.join("s1/shard-1-of-2.csv"));
    assert_eq!(shard_rows.len(), 2);
    // The factor values reached the scene at their JSON paths: run 3 = gravity level 2
    // (5 m/s², written as −5 at gravity[1]), height level 1 (0.2 m).
    let scene: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("s1/run-3/scene.json")).unwrap())
            .unwrap();
    assert_eq!(scene["gravity"], json!([0.0, -5.0]));
    assert_eq!(scene["bodies"][0]["shape"]["box"]["max"][1], json!(0.2));

    let o = landslide(&["sweep", "merge", "s1", "s2", "--out", "merged"], d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (header, rows) = read_csv(&d.join("merged/runs.csv"));
    assert_eq!(
        rows.len(),
        4,
        "every run of the design is in the merged table"
    );
    let (run, status) = (col(&header, "run"), col(&header, "status"));
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[run], (k + 1).to_string());
        assert_eq!(r[status], "completed");
    }
    let sweep = SweepFile::parse(&tiny_sweep("gravity[1]")).unwrap();
    let analysis: Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("merged/analysis.json")).unwrap())
            .unwrap();
    for key in ["runout_m", "peak_speed_m_s"] {
        let values: Vec<f64> = rows
            .iter()
            .map(|r| r[col(&header, key)].parse().unwrap())
            .collect();
        let expected = analyse(
            &sweep.factor_names(),
            &sweep.level_counts(),
            &sweep.runs,
            key,
            &values,
            0.05,
        )
        .unwrap();
        let got = &analysis[key];
        assert!(close(
            got["grand_mean"].as_f64().unwrap(),
            expected.grand_mean
        ));
        assert!(close(
            got["total_sum_of_squares"].as_f64().unwrap(),
            expected.total_sum_of_squares
        ));
        assert_eq!(got["error_dof"], json!(expected.error_dof));
        for (j, (r, v)) in expected.ranges.iter().zip(&expected.variance).enumerate() {
            assert_eq!(got["ranges"][j]["factor"], json!(r.factor));
            assert!(close(got["ranges"][j]["range"].as_f64().unwrap(), r.range));
            for (i, k) in r.level_means.iter().enumerate() {
                assert!(close(
                    got["ranges"][j]["level_means"][i].as_f64().unwrap(),
                    *k
                ));
            }
            let gv = &got["variance"][j];
            assert!(close(
                gv["sum_of_squares"].as_f64().unwrap(),
                v.sum_of_squares
            ));
            assert_eq!(gv["dof"], json!(v.dof));
            assert!(close(gv["f_value"].as_f64().unwrap(), v.f_value));
        }
        // Physics sanity, independent of the bookkeeping: a column under 9.81 m/s² spreads
        // faster than under 5 m/s², so gravity's level-1 mean exceeds its level-2 mean.
        assert!(
            expected.ranges[0].level_means[0] > expected.ranges[0].level_means[1],
            "{key}: {:?}",
            expected.ranges[0].level_means
        );
    }
    let md = std::fs::read_to_string(d.join("merged/sweep.md")).unwrap();
    assert!(md.contains("an orthogonal array of strength 2"), "{md}");
    assert_eq!(md.matches("| completed |").count(), 4, "{md}");
    assert!(md.contains("range analysis") && md.contains("variance analysis"));
    assert!(md.contains("No reference file"), "{md}");
    let png = std::fs::read(d.join("merged/factor_ranges.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn merging_one_shard_lists_the_missing_runs_and_skips_the_analysis() {
    let d = sharded();
    let o = landslide(&["sweep", "merge", "s1", "--out", "half"], d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("2 of 4 runs missing (run-2, run-4)"),
        "{}",
        stderr(&o)
    );
    let md = std::fs::read_to_string(d.join("half/sweep.md")).unwrap();
    assert_eq!(md.matches("| missing |").count(), 2, "{md}");
    assert!(md.contains("Not analysed: 2 run(s) missing"), "{md}");
    // A folder of another design cannot be merged in.
    let other = d.join("other");
    std::fs::create_dir_all(&other).unwrap();
    let mut v: Value = serde_json::from_str(&tiny_sweep("gravity[1]")).unwrap();
    v["factors"][1]["levels"] = json!([0.2, 0.25]);
    std::fs::write(other.join("sweep.json"), v.to_string()).unwrap();
    let o = landslide(&["sweep", "merge", "s1", "other"], d);
    assert_one_line_error(&o, &["other/sweep.json", "not the same design"]);
}

#[test]
fn bad_shards_paths_and_slurm_variables_are_one_line_exit_2() {
    let d = tmp("bad");
    std::fs::write(d.join("small.json"), BASE).unwrap();
    std::fs::write(d.join("tiny.sweep.json"), tiny_sweep("gravity[1]")).unwrap();
    for bad in ["3/2", "0/2", "two/3", "1"] {
        let o = landslide(
            &["sweep", "tiny.sweep.json", "--shard", bad, "--out", "o"],
            &d,
        );
        assert_one_line_error(&o, &["--shard: expected K/N", bad]);
    }
    let o = landslide_env(
        &["sweep", "tiny.sweep.json", "--out", "o"],
        &d,
        &[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ],
    );
    assert_one_line_error(&o, &["SLURM_ARRAY_TASK_ID=7", "SLURM_ARRAY_TASK_COUNT=4"]);
    // A target path the base scene lacks: named in the sweep file, nothing is run.
    std::fs::write(d.join("typo.sweep.json"), tiny_sweep("gravty[1]")).unwrap();
    let o = landslide(&["sweep", "typo.sweep.json", "--out", "o"], &d);
    assert_one_line_error(
        &o,
        &["typo.sweep.json", "factors[0].targets[0].path", "gravty"],
    );
    // A level number outside the factor's levels: the sweep file's JSON path.
    let mut v: Value = serde_json::from_str(&tiny_sweep("gravity[1]")).unwrap();
    v["runs"][2][1] = json!(3);
    std::fs::write(d.join("level.sweep.json"), v.to_string()).unwrap();
    let o = landslide(&["sweep", "level.sweep.json", "--out", "o"], &d);
    assert_one_line_error(&o, &["level.sweep.json", "runs[2][1]"]);
    assert!(!d.join("o").exists(), "nothing may run on bad input");
    let o = landslide(&["sweep", "merge", "nowhere"], &d);
    assert_one_line_error(&o, &["nowhere"]);
    let help = String::from_utf8_lossy(&landslide(&["sweep", "--help"], &d).stdout).into_owned();
    for flag in ["--method", "--shard", "--out", "--jobs", "merge"] {
        assert!(help.contains(flag), "{flag} missing from sweep --help");
    }
}

#[test]
fn table3_as_rows_reproduces_the_recomputed_range_analysis_beside_the_paper() {
    // Synthetic shard folder: the L25 design and paper 002's Table 3 responses as rows
    // (no physics). The merge must give the range analysis recomputed from Table 3.
    let bench = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benchmarks");
    let sweep_text =
        std::fs::read_to_string(bench.join("cases/mediterranean-l25.sweep.json")).unwrap();
    let sweep = SweepFile::parse(&sweep_text).unwrap();
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(bench.join("reference/mediterranean-l25.json")).unwrap(),
    )
    .unwrap();
    let d = tmp("l25");
    let dir = d.join("shard");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("sweep.json"), &sweep_text).unwrap();
    let table3 = reference["table3"].as_array().unwrap();
    for (k, t) in table3.iter().enumerate() {
        let label = sweep.run_label(k);
        std::fs::create_dir_all(dir.join(&label)).unwrap();
        let row = json!({
            "sweep": sweep.name, "method": "mpm", "run": k + 1, "label": label,
            "levels": sweep.runs[k], "values": sweep.run_values(k).unwrap(),
            "status": "completed", "message": "rest",
            "runout_m": t["sliding_distance_m"], "peak_speed_m_s": t["max_velocity_m_s"],
            "peak_speed_time_s": null, "sliding_time_s": null, "wall_time_s": 1.0,
            "particles": 100, "steps": 10
        });
        std::fs::write(dir.join(&label).join("row.json"), row.to_string()).unwrap();
    }
    let o = landslide(&["sweep", "merge", "shard"], &d);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let a: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("analysis.json")).unwrap()).unwrap();
    // shared/papers/README.md (Table 3 recomputed, printed to 0.1 m): distance ranges
    // 28.5, 44.6, 48.5, 377.9, 37.9, 266.2 m; tolerance half the last digit, 0.05 m.
    let expected = reference["table3_recomputed"]["sliding_distance_range"]
        .as_array()
        .unwrap();
    for (j, e) in expected.iter().enumerate() {
        let r = a["runout_m"]["ranges"][j]["range"].as_f64().unwrap();
        assert!(
            (r - e.as_f64().unwrap()).abs() <= 0.05,
            "factor {j}: {r} vs {e}"
        );
    }
    // Six five-level factors use all 24 dof: F divides by the smallest factor's mean square
    // (porosity for distance), as paper 002 Table 5 does; F_0.95(4, 4) = 6.388 (F tables).
    assert_eq!(
        a["runout_m"]["denominator"],
        json!({"smallest_factor": {"factor": "porosity", "dof": 4}})
    );
    let fc = a["runout_m"]["variance"][3]["f_critical"].as_f64().unwrap();
    assert!((fc - 6.388).abs() < 5e-4, "{fc}");
    let md = std::fs::read_to_string(dir.join("sweep.md")).unwrap();
    // The paper's values beside ours: Table 3 per run, Table 4 ranges, Table 5 SS.
    assert!(md.contains("reference/mediterranean-l25.json"), "{md}");
    assert!(md.contains("| paper K | paper range |"), "{md}");
    assert!(md.contains("| paper SS | paper F | paper F crit |"), "{md}");
    assert!(md.contains("| friction_coefficient | 707.4 | 542.6 | 421.8 | 375.6 | 329.5 | 377.9 | 707.4, 542.58, 422.2, 375.6, 329.52 | 377.88 |"), "{md}");
    assert!(
        md.contains("Ranking (paper): friction_coefficient > slope_angle"),
        "{md}"
    );
    assert!(md.contains("same most influential factor"), "{md}");
    assert_eq!(md.matches("| completed |").count(), 25);
    let png = std::fs::read(dir.join("factor_ranges.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

/// Issue 18 item 8: a sweep started again skips the runs that finished (their folders are not
/// touched), reruns a run whose row says it was interrupted, and reruns everything when an
/// override changes the scenes.
#[test]
fn a_sweep_started_again_skips_finished_runs_and_reruns_the_rest() {
    let d = tmp("resume-sweep");
    std::fs::write(d.join("small.json"), BASE).unwrap();
    std::fs::write(d.join("tiny.sweep.json"), tiny_sweep("gravity[1]")).unwrap();
    let sweep = |extra: &[&str]| {
        let mut args = vec!["sweep", "tiny.sweep.json", "--out", "o", "--no-vtk"];
        args.extend_from_slice(extra);
        let o = landslide(&args, &d);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    };
    sweep(&[]);
    let summary = |run: &str| d.join("o").join(run).join("summary.json");
    let stamp = |run: &str| std::fs::metadata(summary(run)).unwrap().modified().unwrap();
    let before: Vec<_> = ["run-1", "run-2", "run-3", "run-4"]
        .iter()
        .map(|r| stamp(r))
        .collect();
    // Mark run 3 as interrupted: only it runs again.
    let row_path = d.join("o/run-3/row.json");
    let mut row: Value =
        serde_json::from_str(&std::fs::read_to_string(&row_path).unwrap()).unwrap();
    row["status"] = json!("interrupted");
    std::fs::write(&row_path, row.to_string()).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(20));
    sweep(&[]);
    let after: Vec<_> = ["run-1", "run-2", "run-3", "run-4"]
        .iter()
        .map(|r| stamp(r))
        .collect();
    assert_eq!(after[0], before[0], "run 1 finished: skipped");
    assert_eq!(after[1], before[1]);
    assert_eq!(after[3], before[3]);
    assert!(after[2] > before[2], "run 3 was interrupted: run again");
    let row: Value = serde_json::from_str(&std::fs::read_to_string(&row_path).unwrap()).unwrap();
    assert_eq!(row["status"], "completed");
    // Another end time is another scene: every run is run again.
    std::thread::sleep(std::time::Duration::from_millis(20));
    sweep(&["--end-time", "0.03"]);
    for (k, r) in ["run-1", "run-2", "run-3", "run-4"].iter().enumerate() {
        assert!(stamp(r) > after[k], "{r} kept its old scene");
    }
}
