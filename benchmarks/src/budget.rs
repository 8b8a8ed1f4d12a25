//! A run's projected wall time, so the suite can leave out what a session cannot afford and
//! say so (`papers --budget S`): the case's measured cost at its own dp in
//! `benchmarks/results/case_costs.json` (written by `costs`), scaled
//!
//! * to the case's end time when the measurement stopped short of it (a `--end-time` cap or a
//!   blow-up: cost ∝ simulated time at a steady step), not when it stopped at rest, and
//! * to the run's dp as (dp_case / dp)^(D + 1): D for the number of particles, one more for
//!   the number of steps (the CFL step ∝ dp).
//!
//! It is an estimate from one machine and one load (the entry's load average is in the file):
//! a projection to decide what to run, never a reported result.

use serde_json::Value;

/// Projected wall seconds of `case` by `method` at `dp` in dimension `dim`, from the parsed
/// `case_costs.json` (None when the case or method has no entry).
pub fn projected_wall_s(
    costs: &Value,
    case: &str,
    method: &str,
    dp: f64,
    case_dp: f64,
    dim: u32,
) -> Option<f64> {
    let e = costs.get("cases")?.get(case)?.get(method)?;
    let num = |k: &str| e.get(k).and_then(Value::as_f64);
    let wall = num("wall_s")?;
    let simulated = num("simulated_s")?;
    let at_rest = e.get("stopped_by").and_then(Value::as_str) == Some("rest");
    let to_end = match num("end_time_s") {
        Some(end) if !at_rest && simulated > 0.0 && end > simulated => end / simulated,
        _ => 1.0,
    };
    Some(wall * to_end * (case_dp / dp).powi(dim as i32 + 1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn projection_scales_with_end_time_and_resolution() {
        let costs = json!({"cases": {
            "capped": {"sph": {"wall_s": 10.0, "simulated_s": 0.05, "end_time_s": 5.0, "stopped_by": "end_time"}},
            "rested": {"mpm": {"wall_s": 10.0, "simulated_s": 40.0, "end_time_s": 120.0, "stopped_by": "rest"}},
            "old": {"mpm": {"wall_s": 4.0, "simulated_s": 60.0}}
        }});
        // 0.05 s of 5 s measured: ×100; half the dp in 2D: ×2³.
        let p = projected_wall_s(&costs, "capped", "sph", 0.005, 0.01, 2).unwrap();
        assert!((p - 8000.0).abs() < 1e-9, "{p}");
        assert!(
            (projected_wall_s(&costs, "capped", "sph", 0.02, 0.01, 2).unwrap() - 125.0).abs()
                < 1e-9
        );
        // A run that stopped at rest is not stretched to the end time; 3D: ×2⁴ at half dp.
        assert!(
            (projected_wall_s(&costs, "rested", "mpm", 0.5, 1.0, 3).unwrap() - 160.0).abs() < 1e-9
        );
        // An entry without an end time is taken as it is.
        assert_eq!(
            projected_wall_s(&costs, "old", "mpm", 1.0, 1.0, 2),
            Some(4.0)
        );
        assert_eq!(projected_wall_s(&costs, "capped", "mpm", 1.0, 1.0, 2), None);
        assert_eq!(projected_wall_s(&costs, "none", "sph", 1.0, 1.0, 2), None);
    }
}
