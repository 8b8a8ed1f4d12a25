//! `speed` (issue 16): every paper case at the paper's resolution through each method, each
//! run twice back to back on the same binary, once with the defaults and once with every
//! work-saving switch of that method turned off (SPH: `numerics.sph.active_walls = false`, all
//! wall particles stepped; MPM has no such switch yet, so it runs once). Back to back because
//! this machine is shared: only a ratio measured side by side means anything, and the load
//! average before and after each pair is in the table.
//!
//! `results/speed.md` has per row the particles (all, and the moving ones: soil and water),
//! steps, wall time, moving particle-steps per second (moving × steps / wall) of both runs,
//! their wall-time ratio, and how far the defaults moved the runout and the peak speed from
//! the run with the switches off (a speed switch must not move them by 1 %).

use crate::records::RunRecord;
use serde_json::Value;
use std::fmt::Write;

/// The `numerics.<method>` fields that turn a method's work-saving switches off (None: the
/// method has none).
pub fn switches_off(method: &str) -> Option<Value> {
    match method {
        "sph" => Some(serde_json::json!({ "active_walls": false })),
        _ => None,
    }
}

/// The scene text with `fields` merged into its `numerics.<method>` (created if missing).
pub fn with_numerics(scene: &str, method: &str, fields: &Value) -> Result<String, String> {
    let mut v: Value = serde_json::from_str(scene).map_err(|e| format!("scene: {e}"))?;
    let root = v.as_object_mut().ok_or("scene: expected a JSON object")?;
    let numerics = root
        .entry("numerics")
        .or_insert_with(|| Value::Object(Default::default()));
    let slot = numerics
        .as_object_mut()
        .ok_or("numerics: expected an object")?
        .entry(method)
        .or_insert_with(|| Value::Object(Default::default()));
    let slot = slot
        .as_object_mut()
        .ok_or_else(|| format!("numerics.{method}: expected an object"))?;
    for (k, val) in fields.as_object().ok_or("fields: expected an object")? {
        slot.insert(k.clone(), val.clone());
    }
    serde_json::to_string_pretty(&v).map_err(|e| e.to_string())
}

/// The scene text with sleeping on (`numerics.sleep.enabled = true`, the scene's rest bounds).
pub fn with_sleep(scene: &str) -> Result<String, String> {
    let mut v: Value = serde_json::from_str(scene).map_err(|e| format!("scene: {e}"))?;
    let root = v.as_object_mut().ok_or("scene: expected a JSON object")?;
    let numerics = root
        .entry("numerics")
        .or_insert_with(|| Value::Object(Default::default()))
        .as_object_mut()
        .ok_or("numerics: expected an object")?;
    let sleep = numerics
        .entry("sleep")
        .or_insert_with(|| Value::Object(Default::default()))
        .as_object_mut()
        .ok_or("numerics.sleep: expected an object")?;
    sleep.insert("enabled".into(), Value::Bool(true));
    serde_json::to_string_pretty(&v).map_err(|e| e.to_string())
}

/// One row: a case and method at one dp, with the defaults and (if the method has switches)
/// with them off, and the load average around the pair.
#[derive(Clone, Debug)]
pub struct SpeedRow {
    pub default: RunRecord,
    pub plain: Option<RunRecord>,
    pub load_before: Option<f64>,
    pub load_after: Option<f64>,
}

/// Moving particle-steps per second of a run.
pub fn moving_rate(r: &RunRecord) -> Option<f64> {
    let s = r.summary.as_ref()?;
    let (moving, steps, wall) = (s.moving_particles?, s.steps?, s.wall_time_s?);
    (wall > 0.0).then(|| moving * steps / wall)
}

fn rel(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    let (a, b) = (a?, b?);
    (b.abs() > 0.0).then(|| (a - b) / b)
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.filter(|x| x.is_finite())
        .map_or("–".into(), |x| format!("{x:.digits$}"))
}

fn pct(v: Option<f64>) -> String {
    v.map_or("–".into(), |x| format!("{:+.2} %", 100.0 * x))
}

/// The page.
pub fn markdown(rows: &[SpeedRow], header: &str) -> String {
    let mut md = String::from("# Speed at the papers' resolutions\n\n");
    md.push_str(header);
    md.push_str(
        "\n\nEach row: the defaults, then (SPH) the same run with `numerics.sph.active_walls = false` \
         right after it. \"moving\" = soil and water particles; rate = moving particle-steps per \
         second (moving × steps / wall). Runout and peak-speed change: defaults against switches \
         off (a speed switch must move neither by 1 %). Target (issue 16): every paper case at \
         the paper's resolution under 60 s wall on 2 cores.\n\n\
         | case | method | dp (m) | particles | moving | steps | stop | wall (s) | rate (M/s) | wall, switches off (s) | rate, switches off (M/s) | time saved (off / default) | runout change | peak speed change | under 60 s | load before / after |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for row in rows {
        let d = &row.default;
        let s = d.summary.as_ref();
        let num = |f: fn(&crate::records::Summary) -> Option<f64>| s.and_then(f);
        let wall = d.wall_time();
        let plain_wall = row.plain.as_ref().and_then(RunRecord::wall_time);
        let ratio = plain_wall.zip(wall).map(|(p, w)| p / w);
        let plain = row.plain.as_ref();
        let change = |key: &str| pct(rel(d.value(key), plain.and_then(|p| p.value(key))));
        let stop = s
            .and_then(|s| s.stopped_by.clone())
            .unwrap_or_else(|| "failed".into());
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {stop} | {} | {} | {} | {} | {} | {} | {} | {} | {} / {} |",
            d.case,
            d.method.to_uppercase(),
            d.dp,
            opt(num(|s| s.particles), 0),
            opt(num(|s| s.moving_particles), 0),
            opt(num(|s| s.steps), 0),
            opt(wall, 1),
            opt(moving_rate(d).map(|r| r / 1e6), 3),
            opt(plain_wall, 1),
            opt(plain.and_then(moving_rate).map(|r| r / 1e6), 3),
            ratio.map_or("–".into(), |r| format!("{r:.2}×")),
            change("runout_m"),
            change("peak_speed_m_s"),
            wall.map_or("–", |w| if w < 60.0 { "✓" } else { "✗" }),
            opt(row.load_before, 1),
            opt(row.load_after, 1),
        );
    }
    md.push_str("\nRunout and peak speed of each run, and its command line, are in its folder's `summary.json` and `command.txt`.\n");
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::records::Summary;

    #[test]
    fn switches_are_merged_into_the_methods_numerics() {
        let scene = r#"{"name": "x", "numerics": {"sph": {"damping": 0.05}}}"#;
        let out = with_numerics(scene, "sph", &switches_off("sph").unwrap()).unwrap();
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["numerics"]["sph"]["damping"], 0.05);
        assert_eq!(v["numerics"]["sph"]["active_walls"], false);
        let bare = with_numerics(r#"{"name": "y"}"#, "sph", &serde_json::json!({"a": 1})).unwrap();
        let slept: Value = serde_json::from_str(&with_sleep(scene).unwrap()).unwrap();
        assert_eq!(slept["numerics"]["sleep"]["enabled"], true);
        assert_eq!(slept["numerics"]["sph"]["damping"], 0.05);
        assert_eq!(
            serde_json::from_str::<Value>(&bare).unwrap()["numerics"]["sph"]["a"],
            1
        );
        assert!(switches_off("mpm").is_none());
        assert!(with_numerics("[1]", "sph", &serde_json::json!({})).is_err());
    }

    #[test]
    fn the_row_carries_rates_the_ratio_and_the_changes() {
        let run = |wall: f64, runout: f64| {
            RunRecord::completed(
                "c",
                "sph",
                7.0,
                Summary {
                    particles: Some(10_000.0),
                    moving_particles: Some(1_000.0),
                    steps: Some(2_000.0),
                    wall_time_s: Some(wall),
                    runout_m: Some(runout),
                    peak_speed_m_s: Some(10.0),
                    stopped_by: Some("rest".into()),
                    ..Summary::default()
                },
            )
        };
        // 1000 moving × 2000 steps / 40 s = 0.05 M/s; switches off 80 s: 2.00× and 0.025 M/s;
        // runout 101 against 100: +1.00 %.
        let rows = [SpeedRow {
            default: run(40.0, 101.0),
            plain: Some(run(80.0, 100.0)),
            load_before: Some(2.0),
            load_after: Some(2.5),
        }];
        let md = markdown(&rows, "made by test");
        assert!(
            md.contains("| c | SPH | 7 | 10000 | 1000 | 2000 | rest | 40.0 | 0.050 | 80.0 | 0.025 | 2.00× | +1.00 % | +0.00 % | ✓ | 2.0 / 2.5 |"),
            "{md}"
        );
    }
}
