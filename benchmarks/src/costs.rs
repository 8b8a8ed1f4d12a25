//! What each shipped case costs on this machine kind: every scene of `benchmarks/cases/` run
//! to its own stop (end time or rest) through both methods with the default settings, 2
//! threads, no VTK, one run at a time; particles, steps, simulated and wall seconds and the stop
//! reason of each go to `benchmarks/results/case_costs.json`, which `landslide cases` prints
//! (the CLI embeds the file at build time).
//!
//! ```text
//! cargo run --release -p landslide-benchmarks -- costs [--cases a,b] [--methods sph,mpm]
//! ```

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::Command;

/// One case × method.
#[derive(Clone, Debug, PartialEq)]
pub struct Cost {
    pub particles: u64,
    pub steps: u64,
    pub simulated_s: f64,
    pub wall_s: f64,
    pub stopped_by: String,
}

impl Cost {
    /// From a run folder's `summary.json`.
    pub fn from_summary(v: &Value) -> Option<Self> {
        Some(Self {
            particles: v.get("particles")?.as_u64()?,
            steps: v.get("steps")?.as_u64()?,
            simulated_s: v.get("simulated_time_s")?.as_f64()?,
            wall_s: v.get("wall_time_s")?.as_f64()?,
            stopped_by: v.get("stopped_by")?.as_str()?.to_string(),
        })
    }

    pub fn to_json(&self) -> Value {
        json!({ "particles": self.particles, "steps": self.steps,
                "simulated_s": self.simulated_s, "wall_s": (self.wall_s * 10.0).round() / 10.0,
                "stopped_by": self.stopped_by })
    }
}

/// The shipped scenes (file stems without a dot, as the CLI embeds them), sorted.
pub fn shipped_cases(cases_dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(cases_dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let p = e.path();
            let stem = p.file_stem()?.to_str()?.to_string();
            (p.extension()? == "json" && !stem.contains('.')).then_some(stem)
        })
        .collect();
    v.sort();
    v
}

/// Run `case` through `method` into `out` and read its cost.
pub fn measure(
    landslide: &Path,
    cases_dir: &Path,
    case: &str,
    method: &str,
    out: &Path,
) -> Result<Cost, String> {
    let scene = cases_dir.join(format!("{case}.json"));
    let o = Command::new(landslide)
        .arg("run")
        .arg(&scene)
        .args(["--method", method, "--no-vtk", "--threads", "2", "--out"])
        .arg(out)
        .output()
        .map_err(|e| format!("cannot start {}: {e}", landslide.display()))?;
    let text = std::fs::read_to_string(out.join("summary.json")).map_err(|e| {
        format!(
            "{case} {method}: no summary.json ({e}); stderr: {}",
            String::from_utf8_lossy(&o.stderr).trim()
        )
    })?;
    let v: Value = serde_json::from_str(&text).map_err(|e| format!("{case} {method}: {e}"))?;
    Cost::from_summary(&v).ok_or_else(|| format!("{case} {method}: summary.json lacks a field"))
}

/// Measure every case × method and write `case_costs.json` (keeping entries of cases not run).
pub fn run(
    landslide: &Path,
    cases_dir: &Path,
    cases: &[String],
    methods: &[String],
    json_path: &Path,
    scratch: &Path,
) -> Result<PathBuf, String> {
    let mut doc: Value = std::fs::read_to_string(json_path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_else(|| json!({}));
    let list = if cases.is_empty() {
        shipped_cases(cases_dir)
    } else {
        cases.to_vec()
    };
    for case in &list {
        for method in methods {
            eprintln!("{case} {method} ...");
            let out = scratch.join(format!("{case}-{method}"));
            let _ = std::fs::remove_dir_all(&out);
            let cost = measure(landslide, cases_dir, case, method, &out)?;
            eprintln!(
                "    {} particles, {} steps, {:.1} s wall ({})",
                cost.particles, cost.steps, cost.wall_s, cost.stopped_by
            );
            doc["cases"][case.as_str()][method.as_str()] = cost.to_json();
        }
    }
    doc["command"] = json!("cargo run --release -p landslide-benchmarks -- costs");
    doc["settings"] = json!("each case to its own stop (end time or rest), defaults, --threads 2 --no-vtk, one run at a time");
    let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())? + "\n";
    std::fs::write(json_path, text).map_err(|e| format!("{}: {e}", json_path.display()))?;
    Ok(json_path.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_summary_gives_its_cost_and_the_shipped_cases_exclude_sweeps() {
        let v = json!({ "particles": 10, "steps": 5, "simulated_time_s": 1.5, "wall_time_s": 2.26,
                        "stopped_by": "rest" });
        let c = Cost::from_summary(&v).unwrap();
        assert_eq!(
            (c.particles, c.steps, c.stopped_by.as_str()),
            (10, 5, "rest")
        );
        assert_eq!(c.to_json()["wall_s"], json!(2.3));
        let cases = shipped_cases(&Path::new(env!("CARGO_MANIFEST_DIR")).join("cases"));
        assert!(cases.contains(&"dam-break-2d".to_string()));
        assert!(cases.iter().all(|c| !c.contains('.')), "{cases:?}");
    }
}
