//! `verify.md` and one PNG per family: every row's error in units of its tolerance (≤ 1
//! passes) against the family's varied parameter, SPH and MPM side by side.

use super::{Row, Tolerance};
use landslide_report::plotting::register_font;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A number for the table: 4 significant digits, compact scientific outside [1e-3, 1e5).
pub fn fmt(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The error in units of the tolerance (≤ 1 passes); `None` without a measured value.
pub fn tolerance_units(r: &Row) -> Option<f64> {
    let e = r.error?;
    Some(match r.tolerance {
        Tolerance::Relative(f) => e.abs() / f,
        Tolerance::Below(b) => e.max(0.0) / b,
    })
}

/// The markdown report.
pub fn markdown(rows: &[Row], command: &str, when: &str) -> String {
    let mut s = String::new();
    let passed = rows.iter().filter(|r| r.pass).count();
    let _ = writeln!(s, "# Verification over parameter ranges\n");
    let _ = writeln!(
        s,
        "Made by `{command}` ({when}). Every tolerance was fixed before the runs (issue 13); \
         a failing row stays until its defect is fixed. {passed} of {} rows pass.\n",
        rows.len()
    );
    let _ = writeln!(
        s,
        "Error: relative (measured − reference)/|reference| for ± tolerances, the measured value \
         itself for ≤ bounds. PNG per family: `<family>.png` (error in units of the tolerance).\n"
    );
    let mut family = "";
    for r in rows {
        if r.family != family {
            family = r.family;
            let _ = writeln!(s, "\n## {family}\n");
            let _ = writeln!(
                s,
                "| parameters | method | quantity | reference | source | measured | error | tolerance | pass | run |"
            );
            let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
        }
        let err = match (r.error, r.tolerance) {
            (Some(e), Tolerance::Relative(_)) => format!("{:+.2} %", 100.0 * e),
            (Some(e), Tolerance::Below(_)) => fmt(e),
            (None, _) => "-".into(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {err} | {} | {} | {} |",
            r.params,
            r.method.to_uppercase(),
            r.quantity,
            fmt(r.reference),
            r.source,
            r.measured.map(fmt).unwrap_or("-".into()),
            r.tolerance.describe(),
            if r.pass { "yes" } else { "**no**" },
            r.note.replace('|', "/"),
        );
    }
    s
}

/// Smallest value drawn on the log axis.
const FLOOR: f64 = 1e-3;

/// One PNG per family in `dir`; returns the files written.
pub fn draw_families(rows: &[Row], dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut families: Vec<&str> = rows.iter().map(|r| r.family).collect();
    families.dedup();
    let mut written = Vec::new();
    for f in families {
        let mine: Vec<&Row> = rows.iter().filter(|r| r.family == f).collect();
        let path = dir.join(format!("{f}.png"));
        if draw_family(f, &mine, &path)? {
            written.push(path);
        }
    }
    Ok(written)
}

fn draw_family(family: &str, rows: &[&Row], path: &Path) -> Result<bool, String> {
    let pts: Vec<(&Row, f64)> = rows
        .iter()
        .filter_map(|r| tolerance_units(r).map(|u| (*r, u.max(FLOOR))))
        .collect();
    if pts.is_empty() {
        return Ok(false);
    }
    register_font()?;
    let err = |e: String| format!("{}: cannot draw: {e}", path.display());
    let (x0, x1) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (r, _)| {
            (a.min(r.x), b.max(r.x))
        });
    let pad = ((x1 - x0) * 0.1).max(0.05 * x1.abs().max(1e-6));
    let ymax = pts.iter().map(|p| p.1).fold(2.0, f64::max) * 2.0;
    let root = BitMapBackend::new(path, (1000, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("{family}: error in units of its tolerance (≤ 1 passes)"),
            ("sans-serif", 22),
        )
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d((x0 - pad)..(x1 + pad), (FLOOR..ymax).log_scale())
        .map_err(|e| err(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc(x_label(family))
        .y_desc("|error| / tolerance")
        .y_label_formatter(&|v| fmt(*v))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|e| err(e.to_string()))?;
    chart
        .draw_series(LineSeries::new(
            vec![(x0 - pad, 1.0), (x1 + pad, 1.0)],
            BLACK.mix(0.5).stroke_width(1),
        ))
        .map_err(|e| err(e.to_string()))?
        .label("tolerance")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5)));
    let mut quantities: Vec<&str> = rows.iter().map(|r| r.quantity.as_str()).collect();
    quantities.sort();
    quantities.dedup();
    for (method, colour) in
        ["sph", "mpm"].map(|m| (m, landslide_report::plotting::method_colour(m)))
    {
        for (k, q) in quantities.iter().enumerate() {
            let mine: Vec<(f64, f64)> = pts
                .iter()
                .filter(|(r, _)| r.method == method && r.quantity == *q)
                .map(|(r, u)| (r.x, *u))
                .collect();
            if mine.is_empty() {
                continue;
            }
            let label = format!("{} {q}", method.to_uppercase());
            // One marker per quantity of the family (circle, cross, triangle, in turn).
            match k % 3 {
                0 => chart
                    .draw_series(mine.iter().map(|&p| Circle::new(p, 6, colour.filled())))
                    .map_err(|e| err(e.to_string()))?
                    .label(label)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 5, colour.filled())),
                1 => chart
                    .draw_series(
                        mine.iter()
                            .map(|&p| Cross::new(p, 7, colour.stroke_width(2))),
                    )
                    .map_err(|e| err(e.to_string()))?
                    .label(label)
                    .legend(move |(x, y)| Cross::new((x + 10, y), 5, colour.stroke_width(2))),
                _ => chart
                    .draw_series(
                        mine.iter()
                            .map(|&p| TriangleMarker::new(p, 7, colour.stroke_width(2))),
                    )
                    .map_err(|e| err(e.to_string()))?
                    .label(label)
                    .legend(move |(x, y)| {
                        TriangleMarker::new((x + 10, y), 5, colour.stroke_width(2))
                    }),
            };
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(true)
}

fn x_label(family: &str) -> &'static str {
    match family {
        "still-water" => "depth / width H/W",
        "dam-break" => "resolution a/dp",
        "granular-collapse" => "aspect ratio a = H0/L0",
        "slope-release" => "slope angle θ (deg)",
        "elastic-bar" => "analytic period 4L/c (s)",
        "bingham-channel" => "plug fraction y0/H",
        _ => "parameter",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_compactly() {
        assert_eq!(fmt(2.292), "2.292");
        assert_eq!(fmt(0.012345), "0.01235");
        assert_eq!(fmt(1.0e-5), "1.000e-5");
        assert_eq!(fmt(0.0), "0");
        assert_eq!(fmt(123.0), "123");
    }
}
