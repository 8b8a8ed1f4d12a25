//! What the suite reads from a run folder: its `summary.json`, leniently by field name
//! (missing fields are `None`), so the suite keeps working when the run folder grows new
//! fields and reports what is missing instead of failing. Reference files are read by
//! `landslide_report::reference` (shared with `landslide compare` and `sweep merge`).

use serde::Serialize;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// The metrics of one run that the suite compares (from `summary.json`).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    pub method: Option<String>,
    pub particles: Option<f64>,
    /// Soil and water particles (SPH's `particles` also counts its wall particles).
    pub moving_particles: Option<f64>,
    pub steps: Option<f64>,
    pub simulated_time_s: Option<f64>,
    pub wall_time_s: Option<f64>,
    pub particle_steps_per_s: Option<f64>,
    pub stop_reason: Option<String>,
    /// `end_time`, `rest` or `blow_up`.
    pub stopped_by: Option<String>,
    pub failed: Option<bool>,
    pub runout_m: Option<f64>,
    /// Robust runout (99.5th-percentile front, end minus start).
    pub runout_p995_m: Option<f64>,
    pub front_position_m: Option<f64>,
    pub peak_speed_m_s: Option<f64>,
    pub peak_speed_time_s: Option<f64>,
    pub sliding_time_s: Option<f64>,
    pub particles_lost: Option<f64>,
    /// The scene's end time (s): with `simulated_time_s` it shows the time saved by stopping at rest.
    pub end_time_s: Option<f64>,
    /// Tracked points' final displacement along `x` (m), by probe name.
    pub tracked_dx_m: BTreeMap<String, f64>,
    /// Stages and terms the method left out for this scene (`method_report.skipped`).
    pub skipped: Vec<String>,
    /// Optional particle-store columns that were allocated (`allocated_columns`).
    pub allocated_columns: Vec<String>,
    /// Heap bytes of the particle store.
    pub store_heap_bytes: Option<f64>,
    /// The wave the run raised (scenes with a free-surface probe).
    pub wave: Option<crate::wave_records::Wave>,
}

fn strings(v: Option<&Value>) -> Vec<String> {
    v.and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|x| x.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default()
}

fn num(v: &Value, key: &str) -> Option<f64> {
    v.get(key).and_then(Value::as_f64).filter(|x| x.is_finite())
}

fn text(v: &Value, key: &str) -> Option<String> {
    match v.get(key)? {
        Value::String(s) => Some(s.clone()),
        Value::Null => None,
        other => Some(other.to_string()),
    }
}

impl Summary {
    pub fn from_value(v: &Value) -> Self {
        Self {
            method: text(v, "method"),
            particles: num(v, "particles"),
            moving_particles: num(v, "moving_particles"),
            steps: num(v, "steps"),
            simulated_time_s: num(v, "simulated_time_s"),
            wall_time_s: num(v, "wall_time_s"),
            particle_steps_per_s: num(v, "particle_steps_per_s"),
            stop_reason: text(v, "stop_reason"),
            stopped_by: text(v, "stopped_by"),
            failed: v.get("failed").and_then(Value::as_bool),
            runout_m: num(v, "runout_m"),
            runout_p995_m: num(v, "runout_p995_m"),
            front_position_m: num(v, "front_position_m"),
            peak_speed_m_s: num(v, "peak_speed_m_s"),
            peak_speed_time_s: num(v, "peak_speed_time_s"),
            sliding_time_s: num(v, "sliding_time_s"),
            particles_lost: num(v, "particles_lost"),
            end_time_s: num(v, "end_time_s"),
            tracked_dx_m: v
                .get("probes")
                .and_then(Value::as_object)
                .map(|m| {
                    m.iter()
                        .filter(|(_, p)| p.get("kind").and_then(Value::as_str) == Some("tracked"))
                        .filter_map(|(k, p)| {
                            let dx = p.get("final_displacement_m")?.get(0)?.as_f64()?;
                            Some((k.clone(), dx))
                        })
                        .collect()
                })
                .unwrap_or_default(),
            skipped: strings(v.get("method_report").and_then(|m| m.get("skipped"))),
            allocated_columns: strings(v.get("allocated_columns")),
            store_heap_bytes: num(v, "store_heap_bytes"),
            wave: crate::wave_records::Wave::from_summary(v),
        }
    }

    /// Read a run's `summary.json`. A summary written before `runout_p995_m` existed gets it
    /// from the `front_p995_m` column of the `series.csv` beside it (last row minus first),
    /// which is the same quantity, so older run folders need not be run again.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let v: Value =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut s = Self::from_value(&v);
        if s.runout_p995_m.is_none() && s.failed != Some(true) {
            s.runout_p995_m = path
                .parent()
                .and_then(|d| robust_runout_from_series(&d.join("series.csv")));
        }
        if let Some(dir) = path.parent() {
            s.wave = crate::wave_records::read(&v, dir);
        }
        Ok(s)
    }

    /// A metric by its summary name (the names reference files use).
    pub fn metric(&self, name: &str) -> Option<f64> {
        match name {
            "runout_m" => self.runout_m,
            "runout_p995_m" => self.runout_p995_m,
            "peak_speed_m_s" => self.peak_speed_m_s,
            "peak_speed_time_s" => self.peak_speed_time_s,
            "sliding_time_s" => self.sliding_time_s,
            "front_position_m" => self.front_position_m,
            "wave_trough_m" => Some(self.wave.as_ref()?.max_trough?.0.eta_m),
            "wave_crest_m" => Some(self.wave.as_ref()?.max_crest?.0.eta_m),
            _ => None,
        }
    }
}

/// `front_p995_m` of the last row minus the first in a run's `series.csv`.
fn robust_runout_from_series(path: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut lines = text.lines();
    let col = lines.next()?.split(',').position(|c| c == "front_p995_m")?;
    let value = |line: &str| line.split(',').nth(col)?.parse::<f64>().ok();
    let rows: Vec<&str> = lines.filter(|l| !l.is_empty()).collect();
    Some(value(rows.last()?)? - value(rows.first()?)?)
}

/// How a run ended, from the suite's point of view.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// Exit code 0 and a summary.
    Completed,
    /// The solver stopped the run (exit code 3 or `failed: true`); the summary is partial.
    Stopped { reason: String },
    /// No usable summary (bad scene, crash, binary missing).
    Error { message: String },
    /// Not started: its projected cost is over the suite's `--budget` (the reason says both).
    Skipped { reason: String },
}

/// One run of the suite.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunRecord {
    pub case: String,
    pub method: String,
    pub dp: f64,
    pub run_dir: String,
    pub status: RunStatus,
    pub summary: Option<Summary>,
}

impl RunRecord {
    /// A completed run of `case` by `method` at `dp` with `summary` and no folder: the record
    /// the report tests build their tables and plots from.
    #[cfg(test)]
    pub fn completed(case: &str, method: &str, dp: f64, summary: Summary) -> Self {
        Self {
            case: case.into(),
            method: method.into(),
            dp,
            run_dir: String::new(),
            status: RunStatus::Completed,
            summary: Some(summary),
        }
    }

    /// A completed run with a finite value of `metric`.
    pub fn value(&self, metric: &str) -> Option<f64> {
        match self.status {
            RunStatus::Completed => self.summary.as_ref()?.metric(metric),
            _ => None,
        }
    }
    pub fn wall_time(&self) -> Option<f64> {
        self.summary.as_ref()?.wall_time_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn summary_reads_known_fields_and_tolerates_missing_ones() {
        let s = Summary::from_value(&json!({
            "method": "sph", "particles": 1200, "steps": 5000, "wall_time_s": 2.5,
            "stop_reason": "rest", "failed": false, "runout_m": 351.0, "peak_speed_m_s": null,
            "extra": {"anything": 1}, "end_time_s": 120.0,
            "probes": {"P_A": {"kind": "tracked", "final_displacement_m": [410.5, -20.0]},
                       "g": {"kind": "gauge", "max_elevation_m": 1.0}}
        }));
        assert_eq!(s.end_time_s, Some(120.0));
        assert_eq!(s.tracked_dx_m.len(), 1);
        assert_eq!(s.tracked_dx_m.get("P_A"), Some(&410.5));
        assert_eq!(s.method.as_deref(), Some("sph"));
        assert_eq!(s.particles, Some(1200.0));
        assert_eq!(s.runout_m, Some(351.0));
        assert_eq!(s.peak_speed_m_s, None);
        assert_eq!(s.metric("runout_m"), Some(351.0));
        assert_eq!(s.failed, Some(false));
    }
}
