//! The suite's PNGs: `map-<law>.png` (stable/unstable over factor × the law's map parameter,
//! SPH and MPM side by side), `energy-drift-<method>.png` (every law's sweep run at the
//! method's default factor) and `energy-drift-at-rest.png`.

use super::execute::Outcome;
use super::plan::{law_case, DRY_BED};
use super::report::fmt_num;
use super::{default_cfl, Settings, METHODS};
use anyhow::Result;
use landslide_core::health::HealthLimits;
use landslide_core::output::series::Series;
use landslide_report::plotting::register_font;
use landslide_rheology::Law;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Every PNG of the suite into `set.out`, each announced as it is written.
pub fn draw_all(outcomes: &[Outcome], set: &Settings) -> Result<()> {
    for &law in Law::NAMES {
        let p = set.out.join(format!("map-{law}.png"));
        draw_map(outcomes, law, set, &p)?;
        println!("wrote {}", p.display());
    }
    let energy_file = |o: &Outcome| set.out.join("runs").join(&o.run.id).join("run/energy.csv");
    for method in METHODS {
        let c0 = default_cfl(method);
        let curves: Vec<(String, PathBuf)> = outcomes
            .iter()
            .filter(|o| o.run.group == "sweep" && o.run.method == method && o.run.cfl == c0)
            .map(|o| (format!("{} ({})", o.run.law, o.run.case), energy_file(o)))
            .collect();
        let p = set.out.join(format!("energy-drift-{method}.png"));
        draw_energy(
            &curves,
            &format!(
                "{}: energy drift at the default factor {c0}",
                method.to_uppercase()
            ),
            true,
            &p,
        )?;
        println!("wrote {}", p.display());
    }
    let curves: Vec<(String, PathBuf)> = outcomes
        .iter()
        .filter(|o| o.run.group == "rest")
        .map(|o| (format!("{} {}", o.run.method, o.run.law), energy_file(o)))
        .collect();
    let p = set.out.join("energy-drift-at-rest.png");
    draw_energy(
        &curves,
        &format!(
            "At rest: energy drift of a settled column (health bound +{:.0} %, off the scale)",
            100.0 * HealthLimits::default().energy_growth
        ),
        false,
        &p,
    )?;
    println!("wrote {}", p.display());
    Ok(())
}

const GREEN: RGBColor = RGBColor(44, 160, 44);
const RED: RGBColor = RGBColor(214, 39, 40);
const GREY: RGBColor = RGBColor(120, 120, 120);

/// Stable/unstable map of one law: factor × parameter, SPH and MPM side by side. The
/// parameter's base value row comes from the sweep.
pub fn draw_map(outcomes: &[Outcome], law: &str, set: &Settings, path: &Path) -> Result<()> {
    register_font()?;
    let case = law_case(law)?;
    let pname = case.map_label;
    let mut values = case.map_values(set.quick).to_vec();
    let base = case.base_value()?;
    if !values.contains(&base) {
        values.push(base);
    }
    values.sort_by(f64::total_cmp);
    let root = BitMapBackend::new(path, (1100, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let root = root
        .titled(
            &format!(
                "{law}: stable (green o) / failed (red x, mode) over time-step factor × {pname}"
            ),
            ("sans-serif", 18),
        )
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let panels = root.split_evenly((1, 2));
    for (panel, method) in panels.iter().zip(METHODS) {
        let pts: Vec<(f64, usize, &Outcome)> = outcomes
            .iter()
            .filter(|o| o.run.method == method && o.run.law == law)
            .filter_map(|o| {
                let v = match (&o.run.group[..], &o.run.param) {
                    ("map", Some((_, v))) => *v,
                    ("sweep", None) => base,
                    _ => return None,
                };
                let k = values.iter().position(|x| *x == v)?;
                Some((o.run.cfl, k, o))
            })
            .collect();

        let mut chart = ChartBuilder::on(panel)
            .caption(method.to_uppercase(), ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(90)
            .build_cartesian_2d(0.0f64..1.08, -0.5f64..(values.len() as f64 - 0.5))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let vals = values.clone();
        chart
            .configure_mesh()
            .x_desc("time-step factor (numerics.cfl)")
            .y_desc(pname)
            .y_labels(values.len() * 2 + 1)
            .y_label_formatter(&move |y| {
                let k = y.round();
                if (y - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < vals.len() {
                    value_label(vals[k as usize])
                } else {
                    String::new()
                }
            })
            .x_labels(12)
            .light_line_style(WHITE.mix(0.0))
            .x_label_formatter(&|x| format!("{x:.1}"))
            .draw()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        for (c, k, o) in &pts {
            let y = *k as f64;
            if o.status == "stable" {
                chart
                    .draw_series(std::iter::once(Circle::new((*c, y), 6, GREEN.filled())))
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
            } else {
                let col = if o.status == "failed" { RED } else { GREY };
                chart
                    .draw_series(std::iter::once(Cross::new((*c, y), 7, col.stroke_width(3))))
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
                let m = if o.status == "failed" {
                    o.mode.clone()
                } else {
                    o.status.clone()
                };
                chart
                    .draw_series(std::iter::once(Text::new(
                        m,
                        (*c * 1.05, y + 0.12),
                        ("sans-serif", 11).into_font().color(&col),
                    )))
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
            }
        }
    }
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}

/// Map row label: the values, with the dam break's dry-bed sweep scene (no water layer) as −1.
fn value_label(v: f64) -> String {
    if v == DRY_BED {
        "1, dry bed".into()
    } else {
        fmt_num(v)
    }
}

/// Energy growth (E − E0)/E_s against time for the given runs.
/// `show_bound`: keep the health bound in view (for the at-rest runs it would squash the
/// drift to a flat line).
pub fn draw_energy(
    curves: &[(String, PathBuf)],
    title: &str,
    show_bound: bool,
    path: &Path,
) -> Result<()> {
    register_font()?;
    let mut data: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (name, file) in curves {
        if let Ok(s) = Series::read(file) {
            if let (Some(t), Some(g)) = (s.column("time_s"), s.column("growth_fraction")) {
                let pts: Vec<(f64, f64)> = t
                    .into_iter()
                    .zip(g)
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .collect();
                if !pts.is_empty() {
                    data.push((name.clone(), pts));
                }
            }
        }
    }
    let tmax = data
        .iter()
        .flat_map(|d| d.1.iter().map(|p| p.0))
        .fold(1e-6, f64::max);
    let (lo, mut hi) = data
        .iter()
        .flat_map(|d| d.1.iter().map(|p| p.1))
        .fold((-0.01f64, 0.01f64), |(a, b), y| (a.min(y), b.max(y)));
    // Keep the health bound in view.
    let bound = HealthLimits::default().energy_growth;
    if show_bound {
        hi = hi.max(1.2 * bound);
    }
    // A run that lost all its energy does not squash the others.
    let lo = lo.max(-1.0);
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let root = BitMapBackend::new(path, (900, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..tmax, lo..hi)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("(E_kin + E_pot − E0) / (E_kin(0) + M|g|H)")
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let bound_line = if show_bound {
        vec![(0.0, bound), (tmax, bound)]
    } else {
        Vec::new()
    };
    chart
        .draw_series(LineSeries::new(bound_line, RED.stroke_width(1)))
        .map_err(|e| anyhow::anyhow!("{e}"))?
        .label(format!("health bound +{:.0} %", 100.0 * bound))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RED));
    for (k, (name, pts)) in data.iter().enumerate() {
        let col = landslide_report::plotting::categorical(k);
        chart
            .draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))
            .map_err(|e| anyhow::anyhow!("{e}"))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerLeft)
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}
