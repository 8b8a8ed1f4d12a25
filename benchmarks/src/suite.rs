//! Planning and running the suite: every paper case × method × resolution through the
//! `landslide` binary (`landslide run SCENE --method M --out DIR --dp DP [--end-time S]`),
//! one run at a time (each run uses every core itself), reading each run's `summary.json`.
//!
//! Resolutions are the scene's dp divided by the case's divisors (each halving dp):
//! 2D cases 1, 2, 4 (dp, dp/2, dp/4); the 3D cases 0.25, 0.5, 1 (4dp, 2dp, dp), since on 2
//! cores the paper's dp is the finest 3D resolution that fits a session: SPH `aso-bridge-3d`
//! at dp 7 (1.7k moving particles, 120 s simulated) takes ≈ 17 min and every halving costs
//! 16× (8× particles, 2× steps). The water cases run at their scene's dp and coarser (paper
//! 000's tank also at dp/2); `papers --budget S` leaves out runs projected above S seconds
//! (see [`crate::budget`]) and lists them as not run. Quick mode runs the 2D cases only at dp and dp/2 with the full simulated time (they
//! stop at rest), which is a few minutes on 2 cores.

use crate::records::{RunRecord, RunStatus, Summary};
use std::path::{Path, PathBuf};
use std::process::Command;

/// One case of the suite and its resolution divisors.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSpec {
    pub name: String,
    pub divisors: Vec<f64>,
    /// Run in quick mode (with the quick divisors).
    pub quick: bool,
}

/// The paper cases with their resolution divisors (see the module docs).
pub fn paper_cases() -> Vec<CaseSpec> {
    let c = |name: &str, divisors: &[f64], quick: bool| CaseSpec {
        name: name.into(),
        divisors: divisors.to_vec(),
        quick,
    };
    vec![
        c("aso-bridge-2d", &[1.0, 2.0, 4.0], true),
        c("aso-lab-2d", &[1.0, 2.0, 4.0], true),
        c("mediterranean-2d", &[1.0, 2.0, 4.0], true),
        c("aso-bridge-3d", &[0.25, 0.5, 1.0], false),
        c("aso-lab-3d", &[0.25, 0.5, 1.0], false),
        // Paper 000's tank at dp 0.02, 0.01, 0.005 m (the issue's three resolutions; the
        // scene's 0.01 is paper 000's particle size), its two sand models.
        c("rzadkiewicz-2d", &[0.5, 1.0, 2.0], false),
        c("rzadkiewicz-coulomb-2d", &[0.5, 1.0, 2.0], false),
        // Paper 002's underwater column at 4, 2 and 1 × its dp of 2.5 mm (30 particles across
        // the 7.5 cm column): 5 s at 2.5 mm is hours of wall time on 2 cores.
        c("submerged-column-2d", &[0.25, 0.5, 1.0], false),
    ]
}

/// Divisors used in quick mode.
pub const QUICK_DIVISORS: [f64; 2] = [1.0, 2.0];

/// One planned run.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    pub case: String,
    pub scene: PathBuf,
    pub method: String,
    pub dp: f64,
    pub end_time: Option<f64>,
    pub out_dir: PathBuf,
    /// Pass `--no-vtk` (no VTK snapshots; keeps a full suite's folders small).
    pub no_vtk: bool,
}

/// Folder name of a resolution: `dp-7`, `dp-3.5`, `dp-1.75`.
pub fn dp_label(dp: f64) -> String {
    let s = format!("{dp:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("dp-{s}")
}

/// Read a scene file's `dp` (the base resolution of the divisors).
pub fn scene_dp(path: &Path) -> Result<f64, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    v.get("dp")
        .and_then(serde_json::Value::as_f64)
        .filter(|d| *d > 0.0)
        .ok_or_else(|| format!("{}: dp: expected a positive number", path.display()))
}

/// The run list: cases × methods × resolutions, coarse first.
pub fn plan(
    cases: &[CaseSpec],
    methods: &[String],
    quick: bool,
    cases_dir: &Path,
    out: &Path,
    end_time: Option<f64>,
) -> Result<Vec<Job>, String> {
    let mut jobs = Vec::new();
    for case in cases.iter().filter(|c| !quick || c.quick) {
        let scene = cases_dir.join(format!("{}.json", case.name));
        let base = scene_dp(&scene)?;
        let divisors: &[f64] = if quick {
            &QUICK_DIVISORS
        } else {
            &case.divisors
        };
        for method in methods {
            for d in divisors {
                let dp = base / d;
                jobs.push(Job {
                    case: case.name.clone(),
                    scene: scene.clone(),
                    method: method.clone(),
                    dp,
                    end_time,
                    out_dir: out
                        .join("runs")
                        .join(&case.name)
                        .join(method)
                        .join(dp_label(dp)),
                    no_vtk: false,
                });
            }
        }
    }
    Ok(jobs)
}

/// The `landslide` binary: `explicit`, else `$LANDSLIDE_BIN`, else next to this executable
/// (both are built into the same `target/<profile>/` by
/// `cargo build --release -p landslide-cli -p landslide-benchmarks`).
pub fn find_landslide(explicit: Option<&Path>) -> Result<PathBuf, String> {
    if let Some(p) = explicit {
        return Ok(p.to_path_buf());
    }
    if let Some(p) = std::env::var_os("LANDSLIDE_BIN") {
        return Ok(PathBuf::from(p));
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot locate this executable: {e}"))?;
    let dir = exe
        .parent()
        .ok_or("this executable has no parent directory")?;
    let candidate = dir.join(format!("landslide{}", std::env::consts::EXE_SUFFIX));
    if candidate.is_file() {
        Ok(candidate)
    } else {
        Err(format!(
            "no `landslide` binary at {} — build it with `cargo build --release -p landslide-cli`, \
             or pass --landslide PATH / set LANDSLIDE_BIN",
            candidate.display()
        ))
    }
}

/// The command line of a job (without the program).
pub fn job_args(job: &Job) -> Vec<String> {
    let mut args = vec![
        "run".to_string(),
        job.scene.display().to_string(),
        "--method".into(),
        job.method.clone(),
        "--out".into(),
        job.out_dir.display().to_string(),
        "--dp".into(),
        format!("{}", job.dp),
    ];
    if let Some(t) = job.end_time {
        args.push("--end-time".into());
        args.push(format!("{t}"));
    }
    if job.no_vtk {
        args.push("--no-vtk".into());
    }
    args
}

/// Turn an exit code and the run folder into a record (exit 3 = stopped by the solver
/// with its outputs kept; 0 = completed; anything else = error).
pub fn record_from(job: &Job, exit_code: Option<i32>, stderr_tail: &str) -> RunRecord {
    let summary_path = job.out_dir.join("summary.json");
    let summary = Summary::read(&summary_path).ok();
    let status = match (exit_code, &summary) {
        (Some(0), Some(s)) if s.failed != Some(true) => RunStatus::Completed,
        (Some(0), Some(s)) | (Some(3), Some(s)) => RunStatus::Stopped {
            reason: s.stop_reason.clone().unwrap_or_else(|| "stopped".into()),
        },
        (Some(0), None) => RunStatus::Error {
            message: format!("no readable {}", summary_path.display()),
        },
        (code, _) => RunStatus::Error {
            message: format!(
                "exit code {}{}",
                code.map_or("none (killed)".to_string(), |c| c.to_string()),
                if stderr_tail.is_empty() {
                    String::new()
                } else {
                    format!(": {stderr_tail}")
                }
            ),
        },
    };
    RunRecord {
        case: job.case.clone(),
        method: job.method.clone(),
        dp: job.dp,
        run_dir: job.out_dir.display().to_string(),
        status,
        summary,
    }
}

/// Run one job (or reuse its folder when `resume` and a summary exists), logging to
/// `stdout.log` / `stderr.log` in the run folder.
pub fn run_job(landslide: &Path, job: &Job, resume: bool) -> Result<RunRecord, String> {
    if resume && job.out_dir.join("summary.json").is_file() {
        return Ok(record_from(job, Some(0), ""));
    }
    std::fs::create_dir_all(&job.out_dir).map_err(|e| format!("{}: {e}", job.out_dir.display()))?;
    // The exact command, so every number of the report can be re-made from its folder.
    let _ = std::fs::write(
        job.out_dir.join("command.txt"),
        format!("landslide {}\n", job_args(job).join(" ")),
    );
    let output = Command::new(landslide)
        .args(job_args(job))
        .output()
        .map_err(|e| format!("cannot start {}: {e}", landslide.display()))?;
    let _ = std::fs::write(job.out_dir.join("stdout.log"), &output.stdout);
    let _ = std::fs::write(job.out_dir.join("stderr.log"), &output.stderr);
    let stderr = String::from_utf8_lossy(&output.stderr);
    let tail = stderr
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("")
        .trim()
        .to_string();
    Ok(record_from(job, output.status.code(), &tail))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cases_dir() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases")
    }

    #[test]
    fn plan_halves_dp_per_case_and_quick_mode_is_2d_coarse() {
        let methods = vec!["sph".to_string(), "mpm".to_string()];
        let out = PathBuf::from("/tmp/out");
        let full = plan(&paper_cases(), &methods, false, &cases_dir(), &out, None).unwrap();
        // Five dry cases and three water cases, two methods, three resolutions each.
        assert_eq!(full.len(), 8 * 2 * 3);
        let tank: Vec<f64> = full
            .iter()
            .filter(|j| j.case == "rzadkiewicz-2d" && j.method == "mpm")
            .map(|j| j.dp)
            .collect();
        assert_eq!(tank, vec![0.02, 0.01, 0.005]);
        let column: Vec<String> = full
            .iter()
            .filter(|j| j.case == "submerged-column-2d" && j.method == "sph")
            .map(|j| dp_label(j.dp))
            .collect();
        assert_eq!(column, vec!["dp-0.01", "dp-0.005", "dp-0.0025"]);
        let bridge: Vec<f64> = full
            .iter()
            .filter(|j| j.case == "aso-bridge-2d" && j.method == "sph")
            .map(|j| j.dp)
            .collect();
        assert_eq!(bridge, vec![7.0, 3.5, 1.75]);
        let bridge3: Vec<f64> = full
            .iter()
            .filter(|j| j.case == "aso-bridge-3d" && j.method == "mpm")
            .map(|j| j.dp)
            .collect();
        assert_eq!(bridge3, vec![28.0, 14.0, 7.0]);
        let quick = plan(
            &paper_cases(),
            &methods,
            true,
            &cases_dir(),
            &out,
            Some(5.0),
        )
        .unwrap();
        assert_eq!(quick.len(), 3 * 2 * 2);
        assert!(quick
            .iter()
            .all(|j| !j.case.ends_with("3d") && j.end_time == Some(5.0)));
        let j = &quick[1];
        assert_eq!(j.out_dir, out.join("runs/aso-bridge-2d/sph/dp-3.5"));
        let args = job_args(j);
        assert_eq!(args[0], "run");
        assert_eq!(&args[2..4], &["--method".to_string(), "sph".to_string()]);
        assert_eq!(
            &args[6..],
            &[
                "--dp".to_string(),
                "3.5".to_string(),
                "--end-time".to_string(),
                "5".to_string()
            ]
        );
    }

    #[test]
    fn dp_labels() {
        assert_eq!(dp_label(7.0), "dp-7");
        assert_eq!(dp_label(1.75), "dp-1.75");
        assert_eq!(dp_label(0.625), "dp-0.625");
    }

    #[test]
    fn records_from_exit_codes() {
        let dir =
            std::env::temp_dir().join(format!("landslide-bench-suite-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let job = Job {
            case: "c".into(),
            scene: PathBuf::from("c.json"),
            method: "sph".into(),
            dp: 1.0,
            end_time: None,
            out_dir: dir.clone(),
            no_vtk: true,
        };
        assert_eq!(job_args(&job).last().map(String::as_str), Some("--no-vtk"));
        // No summary and exit 2 (bad scene): error naming the code and the message.
        let r = record_from(&job, Some(2), "c.json: dp: bad");
        assert_eq!(
            r.status,
            RunStatus::Error {
                message: "exit code 2: c.json: dp: bad".into()
            }
        );
        std::fs::write(
            dir.join("summary.json"),
            r#"{"runout_m": 10.0, "stop_reason": "rest", "failed": false}"#,
        )
        .unwrap();
        assert_eq!(record_from(&job, Some(0), "").status, RunStatus::Completed);
        assert_eq!(record_from(&job, Some(0), "").value("runout_m"), Some(10.0));
        std::fs::write(
            dir.join("summary.json"),
            r#"{"runout_m": 10.0, "stop_reason": "NaN at step 5", "failed": true}"#,
        )
        .unwrap();
        let r = record_from(&job, Some(3), "");
        assert_eq!(
            r.status,
            RunStatus::Stopped {
                reason: "NaN at step 5".into()
            }
        );
        assert_eq!(r.value("runout_m"), None);
        std::fs::remove_dir_all(&dir).ok();
    }
}
