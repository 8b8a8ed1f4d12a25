//! Plots of several runs at once (`compare`) and of a sweep's factor ranges (`sweep merge`),
//! drawn with plotters and the bundled DejaVu Sans font, like [`crate::plot`]:
//!
//! * [`lines`]: curves of every run on shared axes, with published points marked;
//! * [`snapshots_side_by_side`]: final particle states on common axes and one speed scale;
//! * [`grouped_bars`]: one bar per factor and series (ours, the paper's).

use crate::plot::{colour_bar, err, finite_range, padded, register_font, viridis, Particles};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Tableau-10 colours: one per run.
pub const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
];

pub fn colour(k: usize) -> RGBColor {
    COLOURS[k % COLOURS.len()]
}

/// One curve: label, colour index, points; `dashed` draws it thin and pale (e.g. an initial profile).
pub struct Curve {
    pub label: String,
    pub colour: usize,
    pub points: Vec<(f64, f64)>,
    pub pale: bool,
}

/// One panel of [`lines`].
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub curves: Vec<Curve>,
    /// Published points, drawn as black crosses: (label, points).
    pub marks: Option<(String, Vec<(f64, f64)>)>,
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    p: &Panel,
    path: &Path,
) -> Result<(), String> {
    let xs = p
        .curves
        .iter()
        .flat_map(|c| c.points.iter().map(|q| q.0))
        .chain(p.marks.iter().flat_map(|(_, m)| m.iter().map(|q| q.0)));
    let (x0, x1) = finite_range(xs).unwrap_or((0.0, 1.0));
    let (x0, x1) = if x1 > x0 { (x0, x1) } else { padded((x0, x1)) };
    let ys = p
        .curves
        .iter()
        .flat_map(|c| c.points.iter().map(|q| q.1))
        .chain(p.marks.iter().flat_map(|(_, m)| m.iter().map(|q| q.1)));
    let y = padded(finite_range(ys).unwrap_or((0.0, 1.0)));
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y.0..y.1)
        .map_err(err(path))?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .draw()
        .map_err(err(path))?;
    for c in &p.curves {
        let col = colour(c.colour);
        let style = if c.pale {
            col.mix(0.45).stroke_width(1)
        } else {
            col.stroke_width(2)
        };
        // NaN (undefined) splits a curve into segments rather than being skipped over.
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for &(a, b) in &c.points {
            if a.is_finite() && b.is_finite() {
                segments.last_mut().expect("non-empty").push((a, b));
            } else if !segments.last().expect("non-empty").is_empty() {
                segments.push(Vec::new());
            }
        }
        let mut first = true;
        for seg in segments.into_iter().filter(|s| !s.is_empty()) {
            let drawn = chart
                .draw_series(LineSeries::new(seg, style))
                .map_err(err(path))?;
            if first {
                drawn
                    .label(c.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                first = false;
            }
        }
    }
    if let Some((label, marks)) = &p.marks {
        if !marks.is_empty() {
            chart
                .draw_series(
                    marks
                        .iter()
                        .filter(|(a, b)| a.is_finite() && b.is_finite())
                        .map(|&q| Cross::new(q, 7, BLACK.stroke_width(3))),
                )
                .map_err(err(path))?
                .label(label.as_str())
                .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
        }
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(err(path))?;
    Ok(())
}

/// Panels stacked vertically, one PNG.
pub fn lines(panels: &[Panel], title: &str, path: &Path) -> Result<(), String> {
    crate::plot::atomic_png(path, |tmp| lines_to(panels, title, tmp))
}

/// Panels stacked vertically, one PNG.
fn lines_to(panels: &[Panel], title: &str, path: &Path) -> Result<(), String> {
    register_font()?;
    let n = panels.len().max(1);
    let root = BitMapBackend::new(path, (1200, 380 * n as u32 + 50)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err(path))?;
    for (area, p) in root.split_evenly((n, 1)).iter().zip(panels) {
        draw_panel(area, p, path)?;
    }
    root.present().map_err(err(path))?;
    Ok(())
}

/// Largest number of particles drawn per panel (a regular stride thins larger runs).
const MAX_DRAWN: usize = 200_000;

/// Final states side by side: one panel per run (`None` = the run folder has no snapshot),
/// common axes and one speed colour scale so the panels compare directly. 3D runs are shown
/// as a side view (x–z).
pub fn snapshots_side_by_side(
    runs: &[(String, Option<Particles>)],
    dp: f64,
    title: &str,
    path: &Path,
) -> Result<(), String> {
    crate::plot::atomic_png(path, |tmp| snapshots_side_by_side_to(runs, dp, title, tmp))
}

/// Final states side by side: one panel per run (`None` = the run folder has no snapshot),
/// common axes and one speed colour scale so the panels compare directly. 3D runs are shown
/// as a side view (x–z).
fn snapshots_side_by_side_to(
    runs: &[(String, Option<Particles>)],
    dp: f64,
    title: &str,
    path: &Path,
) -> Result<(), String> {
    register_font()?;
    let b_axis = |p: &Particles| if p.dimension == 3 { 2 } else { 1 };
    let all = || runs.iter().filter_map(|(_, p)| p.as_ref());
    let xr = padded(
        finite_range(all().flat_map(|p| p.points.iter().map(|q| q[0]))).unwrap_or((0.0, 1.0)),
    );
    let yr = padded(
        finite_range(all().flat_map(|p| {
            let b = b_axis(p);
            p.points.iter().map(move |q| q[b])
        }))
        .unwrap_or((0.0, 1.0)),
    );
    let v_max = finite_range(all().flat_map(|p| {
        p.speed
            .iter()
            .zip(&p.moving)
            .filter(|(_, m)| **m)
            .map(|(s, _)| *s)
    }))
    .map(|(_, hi)| hi)
    .filter(|v| *v > 0.0)
    .unwrap_or(1.0);
    let n = runs.len().max(1) as u32;
    let panel_w: u32 = if n > 2 { 600 } else { 800 };
    let plot_h =
        (f64::from(panel_w - 100) * (yr.1 - yr.0) / (xr.1 - xr.0)).clamp(250.0, 800.0) as u32 + 110;
    let root = BitMapBackend::new(path, (panel_w * n + 150, plot_h + 50)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err(path))?;
    let (panels, bar) = root.split_horizontally(panel_w * n);
    let names = ["x (m)", "y (m)", "z (m)"];
    for (area, (label, p)) in panels.split_evenly((1, n as usize)).iter().zip(runs) {
        let b = p.as_ref().map_or(1, b_axis);
        let mut chart = ChartBuilder::on(area)
            .caption(label, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(err(path))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(names[0])
            .y_desc(names[b])
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .draw()
            .map_err(err(path))?;
        let Some(p) = p else {
            chart
                .draw_series(std::iter::once(Text::new(
                    "no VTK snapshot in this run folder",
                    (xr.0 + 0.05 * (xr.1 - xr.0), 0.5 * (yr.0 + yr.1)),
                    ("sans-serif", 18).into_font(),
                )))
                .map_err(err(path))?;
            continue;
        };
        let px_per_m = f64::from(panel_w - 100) / (xr.1 - xr.0);
        let r = (0.5 * dp * px_per_m).round().clamp(1.0, 5.0) as i32;
        let stride = p.points.len().div_ceil(MAX_DRAWN).max(1);
        let ok = |i: &usize| p.points[*i][0].is_finite() && p.points[*i][b].is_finite();
        let grey = RGBColor(170, 170, 170);
        chart
            .draw_series(
                (0..p.points.len())
                    .step_by(stride)
                    .filter(|i| !p.moving[*i] && ok(i))
                    .map(|i| Circle::new((p.points[i][0], p.points[i][b]), r, grey.filled())),
            )
            .map_err(err(path))?;
        // Slow particles first so the fast front stays visible.
        let mut order: Vec<usize> = (0..p.points.len())
            .step_by(stride)
            .filter(|i| p.moving[*i] && ok(i))
            .collect();
        order.sort_by(|&i, &j| p.speed[i].total_cmp(&p.speed[j]));
        chart
            .draw_series(order.into_iter().map(|i| {
                Circle::new(
                    (p.points[i][0], p.points[i][b]),
                    r,
                    viridis(p.speed[i] / v_max).filled(),
                )
            }))
            .map_err(err(path))?;
    }
    colour_bar(&bar, v_max, path)?;
    root.present().map_err(err(path))?;
    Ok(())
}

/// One panel of grouped bars: categories along x, one bar per series in each group.
pub struct BarPanel {
    pub title: String,
    pub y_label: String,
    pub categories: Vec<String>,
    /// (series label, one value per category; NaN = no bar).
    pub series: Vec<(String, Vec<f64>)>,
}

/// Grouped bar charts stacked vertically, one PNG.
pub fn grouped_bars(panels: &[BarPanel], title: &str, path: &Path) -> Result<(), String> {
    crate::plot::atomic_png(path, |tmp| grouped_bars_to(panels, title, tmp))
}

/// Grouped bar charts stacked vertically, one PNG.
fn grouped_bars_to(panels: &[BarPanel], title: &str, path: &Path) -> Result<(), String> {
    register_font()?;
    let n = panels.len().max(1);
    let root = BitMapBackend::new(path, (1200, 420 * n as u32 + 50)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err(path))?;
    for (area, p) in root.split_evenly((n, 1)).iter().zip(panels) {
        let m = p.categories.len().max(1);
        let top = finite_range(p.series.iter().flat_map(|(_, v)| v.iter().copied()))
            .map(|(_, hi)| hi)
            .filter(|h| *h > 0.0)
            .unwrap_or(1.0)
            * 1.1;
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..m as f64, 0.0..top)
            .map_err(err(path))?;
        let cats = p.categories.clone();
        let label = move |x: &f64| {
            let k = x.floor();
            // Category names sit under the middle of their group.
            if (x - k - 0.5).abs() < 1e-6 && k >= 0.0 {
                cats.get(k as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(2 * m + 1)
            .x_label_formatter(&label)
            .y_desc(p.y_label.as_str())
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16))
            .draw()
            .map_err(err(path))?;
        let s = p.series.len().max(1) as f64;
        let w = 0.8 / s;
        for (k, (name, values)) in p.series.iter().enumerate() {
            let col = colour(k);
            chart
                .draw_series(
                    values
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| v.is_finite())
                        .map(|(j, &v)| {
                            let x0 = j as f64 + 0.1 + k as f64 * w;
                            Rectangle::new([(x0, 0.0), (x0 + 0.9 * w, v)], col.filled())
                        }),
                )
                .map_err(err(path))?
                .label(name.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], col.filled()));
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(err(path))?;
    }
    root.present().map_err(err(path))?;
    Ok(())
}
