//! Plots of several runs at once (`compare`) and of a sweep's factor ranges (`sweep merge`),
//! drawn with plotters and the bundled DejaVu Sans font, like [`crate::plot`]:
//!
//! * [`lines`]: curves of every run on shared axes, with published points marked;
//! * [`snapshots_side_by_side`]: final particle states on common axes and one colour scale,
//!   from the side or (3D) from above, with the scenes' walls and terrain as lines;
//! * [`grouped_bars`]: one bar per factor and series (ours, the paper's).

use crate::outline::Outline;
use crate::plot::{colour_bar, err, finite_range, padded, register_font, Particles};
use crate::scatter::{self, Colouring, View};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One colour per run, in the shared categorical order.
pub use landslide_report::plotting::categorical as colour;

/// One curve: label, colour, points; `pale` draws it thin and pale (e.g. an initial profile).
pub struct Curve {
    pub label: String,
    pub colour: RGBColor,
    pub points: Vec<(f64, f64)>,
    pub pale: bool,
}

/// A published value that holds at every time (a field measurement), drawn as a line with
/// a shaded band of the comparison's tolerance around it.
pub struct Band {
    pub label: String,
    pub value: f64,
    /// Half the band's width as a fraction of `value`.
    pub relative_half_width: f64,
}

/// One panel of [`lines`].
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub curves: Vec<Curve>,
    /// Published points, drawn as black crosses where they apply: (label, points).
    pub marks: Option<(String, Vec<(f64, f64)>)>,
    /// Published values that hold at every time.
    pub bands: Vec<Band>,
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
        .chain(p.marks.iter().flat_map(|(_, m)| m.iter().map(|q| q.1)))
        .chain(p.bands.iter().flat_map(|b| {
            let w = b.relative_half_width * b.value.abs();
            [b.value - w, b.value + w]
        }));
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
    for b in &p.bands {
        let w = b.relative_half_width * b.value.abs();
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, b.value - w), (x1, b.value + w)],
                grey.mix(0.18).filled(),
            )))
            .map_err(err(path))?;
        chart
            .draw_series(DashedLineSeries::new(
                [(x0, b.value), (x1, b.value)],
                10,
                6,
                BLACK.stroke_width(2),
            ))
            .map_err(err(path))?
            .label(b.label.as_str())
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 5), (x + 20, y + 5)],
                    RGBColor(120, 120, 120).mix(0.3).filled(),
                )
            });
    }
    for c in &p.curves {
        let col = c.colour;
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
    landslide_report::plotting::draw_legend(&mut chart, legend_corner(p, (x0, x1), y))
        .map_err(|e| format!("{}: cannot draw: {e}", path.display()))?;
    Ok(())
}

/// The upper corner whose third of the panel the curves and marks reach least high, so the legend
/// covers as little of them as possible (a runout rises to the right, a speed peaks early).
fn legend_corner(p: &Panel, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> SeriesLabelPosition {
    let third = (x1 - x0) / 3.0;
    let highest = |lo: f64, hi: f64| {
        p.curves
            .iter()
            .flat_map(|c| c.points.iter())
            .chain(p.marks.iter().flat_map(|(_, m)| m.iter()))
            .filter(|q| q.0 >= lo && q.0 <= hi && q.1.is_finite())
            .map(|q| (q.1 - y0) / (y1 - y0))
            .fold(0.0, f64::max)
    };
    if highest(x1 - third, x1) < highest(x0, x0 + third) {
        SeriesLabelPosition::UpperRight
    } else {
        SeriesLabelPosition::UpperLeft
    }
}

/// Line panels stacked vertically, one PNG.
pub fn lines(panels: &[Panel], title: &str, path: &Path) -> Result<(), String> {
    stacked(panels, 380, title, path, draw_panel)
}

/// `panels` stacked vertically in a 1200-pixel-wide PNG written atomically at `path`, each
/// `panel_h` pixels high and drawn by `draw`, under one `title`.
fn stacked<P>(
    panels: &[P],
    panel_h: u32,
    title: &str,
    path: &Path,
    draw: impl Fn(&DrawingArea<BitMapBackend<'_>, Shift>, &P, &Path) -> Result<(), String>,
) -> Result<(), String> {
    crate::plot::atomic_png(path, |tmp| {
        register_font()?;
        let n = panels.len().max(1);
        let root = BitMapBackend::new(tmp, (1200, panel_h * n as u32 + 50)).into_drawing_area();
        root.fill(&WHITE).map_err(err(tmp))?;
        let root = root.titled(title, ("sans-serif", 26)).map_err(err(tmp))?;
        for (area, p) in root.split_evenly((n, 1)).iter().zip(panels) {
            draw(area, p, tmp)?;
        }
        root.present().map_err(err(tmp))?;
        Ok(())
    })
}

/// One run's panel of [`snapshots_side_by_side`].
pub struct SnapshotPanel {
    pub label: String,
    /// `None`: the run folder has no snapshot.
    pub particles: Option<Particles>,
    /// The run's scene walls, terrain and water level (from its `scene.json`).
    pub outline: Option<Outline>,
    /// Plan views: the source's outline (polylines).
    pub source: Option<Vec<Vec<(f64, f64)>>>,
}

/// Which view of the runs [`snapshots_side_by_side`] draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projection {
    /// x against the vertical (2D as it is, 3D from the side), coloured by speed.
    Side,
    /// 3D from above (x–y) over the terrain contours, coloured by height above the terrain.
    Plan,
}

/// States side by side: one panel per run, common axes and one colour scale so the panels
/// compare directly.
pub fn snapshots_side_by_side(
    runs: &[SnapshotPanel],
    projection: Projection,
    dp: f64,
    title: &str,
    path: &Path,
) -> Result<(), String> {
    crate::plot::atomic_png(path, |tmp| {
        snapshots_side_by_side_to(runs, projection, dp, title, tmp)
    })
}

fn snapshots_side_by_side_to(
    runs: &[SnapshotPanel],
    projection: Projection,
    dp: f64,
    title: &str,
    path: &Path,
) -> Result<(), String> {
    register_font()?;
    let axes_of = |p: &Particles| match (projection, p.dimension) {
        (Projection::Plan, _) => (0, 1),
        (Projection::Side, 3) => (0, 2),
        (Projection::Side, _) => (0, 1),
    };
    let all = || runs.iter().filter_map(|r| r.particles.as_ref());
    // Side views also span the drawn walls and terrain; plan views the moving mass.
    let side_lines = || {
        runs.iter()
            .filter(|_| projection == Projection::Side)
            .filter_map(|r| r.outline.as_ref())
            .flat_map(|o| o.side.iter().flatten().copied())
    };
    let shown = |p: &Particles, i: usize| projection == Projection::Side || p.moving[i];
    let sources = || {
        runs.iter()
            .filter_map(|r| r.source.as_ref())
            .flat_map(|s| s.iter().flatten().copied())
    };
    let xr = padded(
        finite_range(
            all()
                .flat_map(|p| {
                    (0..p.points.len())
                        .filter(|&i| shown(p, i))
                        .map(|i| p.points[i][0])
                })
                .chain(side_lines().map(|q| q.0))
                .chain(sources().map(|q| q.0)),
        )
        .unwrap_or((0.0, 1.0)),
    );
    let yr = padded(
        finite_range(
            all()
                .flat_map(|p| {
                    let b = axes_of(p).1;
                    (0..p.points.len())
                        .filter(|&i| shown(p, i))
                        .map(move |i| p.points[i][b])
                })
                .chain(side_lines().map(|q| q.1))
                .chain(sources().map(|q| q.1)),
        )
        .unwrap_or((0.0, 1.0)),
    );
    let n = runs.len().max(1) as u32;
    let panel_w: u32 = if n > 2 { 600 } else { 800 };
    let plot_h =
        (f64::from(panel_w - 100) * (yr.1 - yr.0) / (xr.1 - xr.0)).clamp(250.0, 800.0) as u32 + 110;
    let px_per_m = f64::from(panel_w - 100) / (xr.1 - xr.0);
    let radius = (0.5 * dp * px_per_m).round().clamp(1.0, 5.0) as i32;
    let terrain = runs
        .iter()
        .any(|r| r.outline.as_ref().is_some_and(|o| o.terrain.is_some()));
    let views: Vec<Option<View<'_>>> = runs
        .iter()
        .map(|r| {
            r.particles.as_ref().map(|p| View {
                particles: p,
                axes: axes_of(p),
                outline: r.outline.as_ref(),
                source: r.source.as_deref(),
                colouring: if projection == Projection::Plan && terrain {
                    Colouring::AboveTerrain(1.0)
                } else {
                    Colouring::Speed(1.0)
                },
                radius,
            })
        })
        .collect();
    let top = scatter::common_max(&views.iter().flatten().map(View::clone).collect::<Vec<_>>());
    let views: Vec<Option<View<'_>>> = views
        .into_iter()
        .map(|v| {
            v.map(|v| View {
                colouring: match v.colouring {
                    Colouring::Speed(_) => Colouring::Speed(top),
                    Colouring::AboveTerrain(_) => Colouring::AboveTerrain(top),
                },
                ..v
            })
        })
        .collect();
    let root = BitMapBackend::new(path, (panel_w * n + 150, plot_h + 50)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err(path))?;
    let (panels, bar) = root.split_horizontally(panel_w * n);
    for (area, (run, view)) in panels
        .split_evenly((1, n as usize))
        .iter()
        .zip(runs.iter().zip(&views))
    {
        let b = view.as_ref().map_or(1, |v| v.axes.1);
        let mut chart = scatter::panel(area, &run.label, (0, b), (xr, yr), 14, path)?;
        let Some(view) = view else {
            chart
                .draw_series(std::iter::once(Text::new(
                    "no VTK snapshot in this run folder",
                    (xr.0 + 0.05 * (xr.1 - xr.0), 0.5 * (yr.0 + yr.1)),
                    ("sans-serif", 18).into_font(),
                )))
                .map_err(err(path))?;
            continue;
        };
        scatter::draw(&mut chart, view, path)?;
        if view.has_legend() {
            scatter::legend(&mut chart, path)?;
        }
    }
    let caption = views
        .iter()
        .flatten()
        .next()
        .map_or("speed (m/s)", |v| v.colouring.caption());
    colour_bar(&bar, top, caption, path)?;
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
    stacked(panels, 420, title, path, draw_bars)
}

/// One grouped bar chart: a group of bars per category, one bar per series.
fn draw_bars(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    p: &BarPanel,
    path: &Path,
) -> Result<(), String> {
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
    landslide_report::plotting::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
        .map_err(|e| format!("{}: cannot draw: {e}", path.display()))?;
    Ok(())
}
