//! PNG of relative runout error against wall time (log–log), both methods on one plot per
//! case, drawn with plotters and the DejaVu Sans font bundled in `landslide-report`.

use crate::records::RunRecord;
use crate::report::runs_of;
use landslide_report::plotting::register_font;
use landslide_report::reference::{rel_error, Reference};
use plotters::coord::combinators::BindKeyPoints;
use plotters::prelude::*;
use std::path::Path;

/// Smallest error drawn: an exact hit would sit at −∞ on a log axis.
const ERROR_FLOOR: f64 = 1e-4;

/// One plotted point: (wall time s, |relative runout error|, dp m).
pub type ErrorPoint = (f64, f64, f64);

/// Points `(wall time, |relative runout error|, dp)` of one case and method, coarse first.
pub fn error_points(
    records: &[RunRecord],
    reference: &Reference,
    case: &str,
    method: &str,
) -> Vec<ErrorPoint> {
    runs_of(records, case, method)
        .into_iter()
        .filter_map(|r| {
            let e = rel_error(r.value("runout_m")?, reference.target("runout_m")?)?;
            let t = r.wall_time().filter(|t| *t > 0.0)?;
            Some((t, e.abs().max(ERROR_FLOOR), r.dp))
        })
        .collect()
}

/// Short tick label: up to 3 significant decimals, trailing zeros dropped (log axes put
/// ticks at values such as 0.7000000000000001).
fn tick(v: f64) -> String {
    let s = if v.abs() >= 100.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    };
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Tick values of a log axis over `[lo, hi]`: 1, 2 and 5 times every power of ten, so every
/// decade and the values between carry a labelled tick.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo) {
        return Vec::new();
    }
    let mut ticks = Vec::new();
    for k in lo.log10().floor() as i32..=hi.log10().ceil() as i32 {
        for m in [1.0, 2.0, 5.0] {
            let v = m * 10f64.powi(k);
            if v >= lo && v <= hi {
                ticks.push(v);
            }
        }
    }
    ticks
}

/// Draw the error-versus-wall-time plot; returns `Ok(false)` (nothing written) when no
/// method has a plottable point.
pub fn error_vs_time(
    records: &[RunRecord],
    reference: &Reference,
    case: &str,
    methods: &[String],
    path: &Path,
) -> Result<bool, String> {
    let series: Vec<(String, Vec<ErrorPoint>)> = methods
        .iter()
        .map(|m| (m.clone(), error_points(records, reference, case, m)))
        .collect();
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|(_, p)| p.iter().map(|&(t, e, _)| (t, e)))
        .collect();
    if all.is_empty() {
        return Ok(false);
    }
    register_font()?;
    let err = |e: String| format!("{}: cannot draw: {e}", path.display());
    let (tmin, tmax) = all.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &(t, _)| {
        (a.min(t), b.max(t))
    });
    let (emin, emax) = all.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &(_, e)| {
        (a.min(e), b.max(e))
    });
    let (t0, t1) = (tmin / 2.0, tmax * 2.0);
    let (e0, e1) = ((emin / 2.0).min(0.05), (emax * 2.0).max(0.2));
    let root = BitMapBackend::new(path, (900, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("{case}: runout error against wall time"),
            ("sans-serif", 24),
        )
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(
            (t0..t1).log_scale().with_key_points(log_ticks(t0, t1)),
            (e0..e1).log_scale().with_key_points(log_ticks(e0, e1)),
        )
        .map_err(|e| err(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("wall time (s)")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .light_line_style(WHITE.mix(0.0))
        .y_desc("|relative runout error|")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|e| err(e.to_string()))?;
    // The 10 % target as a dashed-looking thin line.
    chart
        .draw_series(LineSeries::new(
            vec![(t0, 0.1), (t1, 0.1)],
            BLACK.mix(0.4).stroke_width(1),
        ))
        .map_err(|e| err(e.to_string()))?
        .label("10 % target")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.4)));
    for (k, (method, pts)) in series.iter().enumerate() {
        if pts.is_empty() {
            continue;
        }
        let colour = landslide_report::plotting::categorical(k);
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|&(t, e, _)| (t, e)),
                colour.stroke_width(2),
            ))
            .map_err(|e| err(e.to_string()))?
            .label(method.to_uppercase())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        chart
            .draw_series(
                pts.iter()
                    .map(|&(t, e, _)| Circle::new((t, e), 5, colour.filled())),
            )
            .map_err(|e| err(e.to_string()))?;
        chart
            .draw_series(pts.iter().map(|&(t, e, dp)| {
                Text::new(
                    format!(" dp {dp} m"),
                    (t, e),
                    ("sans-serif", 14).into_font(),
                )
            }))
            .map_err(|e| err(e.to_string()))?;
    }
    landslide_report::plotting::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
        .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_label_every_decade_and_between() {
        assert_eq!(log_ticks(0.03, 0.6), vec![0.05, 0.1, 0.2, 0.5]);
        let t = log_ticks(1.5, 400.0);
        assert_eq!(t.len(), 7, "{t:?}"); // 2, 5, 10, 20, 50, 100, 200
        assert!(log_ticks(0.0, 1.0).is_empty());
    }
    use crate::records::Summary;
    use landslide_report::reference::RefMetric;

    #[test]
    fn draws_a_png_for_synthetic_runs() {
        let mk = |method: &str, dp: f64, runout: f64, wall: f64| {
            RunRecord::completed(
                "c",
                method,
                dp,
                Summary {
                    runout_m: Some(runout),
                    wall_time_s: Some(wall),
                    ..Default::default()
                },
            )
        };
        let recs = vec![
            mk("sph", 2.0, 90.0, 1.0),
            mk("sph", 1.0, 95.0, 8.0),
            mk("mpm", 2.0, 100.0, 0.5),
        ];
        let mut reference = Reference::default();
        reference.metrics.insert(
            "runout_m".into(),
            RefMetric {
                field: Some(100.0),
                paper_sim: None,
                source: String::new(),
            },
        );
        // Exact hit is floored, not dropped.
        assert_eq!(
            error_points(&recs, &reference, "c", "mpm"),
            vec![(0.5, ERROR_FLOOR, 2.0)]
        );
        let dir = std::env::temp_dir().join(format!("landslide-bench-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.png");
        let methods = vec!["sph".to_string(), "mpm".to_string()];
        assert!(error_vs_time(&recs, &reference, "c", &methods, &path).unwrap());
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert_eq!(tick(0.7000000000000001), "0.7");
        assert_eq!(tick(2.0), "2");
        assert_eq!(tick(0.0125), "0.013");
        // Nothing to plot: no file.
        let empty = dir.join("none.png");
        assert!(!error_vs_time(&[], &reference, "c", &methods, &empty).unwrap());
        assert!(!empty.exists());
        std::fs::remove_dir_all(&dir).ok();
    }
}
