//! PNG plots of a run folder, drawn with plotters and the DejaVu Sans font bundled in
//! `landslide-report` (no system fonts needed):
//!
//! * `series.png`: front and runout, mean and max speed, kinetic energy (and gauge
//!   elevations when the scene has gauges) against time, from `series.csv`;
//! * `snapshot.png`: the last state, particles coloured by speed (viridis scale, walls in
//!   grey); 2D as x–y, 3D as a side view (x–z) above a plan view (x–y).

use crate::outline::Outline;
use crate::scatter::{self, Colouring, View};
use landslide_core::output::series::Series;
use landslide_core::output::vtk::Snapshot;
use landslide_core::ParticleStore;
pub(crate) use landslide_report::plotting::register_font;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Draw a PNG to a temporary name in the same folder (`<stem>.partial.png`: plotters picks
/// the format from the extension) and rename it into place, so a reader never sees half an
/// image and an interrupted plot leaves the previous one.
pub(crate) fn atomic_png(
    path: &Path,
    draw: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), String> {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("plot");
    let tmp = path.with_file_name(format!("{stem}.partial.png"));
    let result = draw(&tmp)
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display())));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

pub(crate) fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> String + '_ {
    move |e| format!("{}: cannot draw: {e}", path.display())
}

/// Particles to draw: coordinates (z = 0 in 2D), speed, phase (the VTK codes: 0 soil,
/// 1 water, 2 boundary, 3 rigid) and whether each one moves (soil or water).
#[derive(Clone, Debug, Default)]
pub struct Particles {
    pub dimension: usize,
    pub points: Vec<[f64; 3]>,
    pub speed: Vec<f64>,
    pub phase: Vec<u8>,
    pub moving: Vec<bool>,
}

impl Particles {
    pub fn from_store<const D: usize>(store: &ParticleStore<D>) -> Self {
        let points = store
            .position
            .iter()
            .map(|x| {
                let mut p = [0.0; 3];
                for k in 0..D.min(3) {
                    p[k] = x[k];
                }
                p
            })
            .collect();
        Self {
            dimension: D,
            points,
            speed: store.velocity.iter().map(|v| v.norm()).collect(),
            phase: store.phase.iter().map(|&p| p as u8).collect(),
            moving: store.phase.iter().map(|p| p.is_fluid_or_soil()).collect(),
        }
    }

    /// Where a 3D terrain is cut for a side view: the mean y of the moving particles (the
    /// deposit's centre line), 0 when none move.
    pub fn section_y(&self) -> f64 {
        let ys: Vec<f64> = (0..self.points.len())
            .filter(|&i| self.moving[i] && self.points[i][1].is_finite())
            .map(|i| self.points[i][1])
            .collect();
        if ys.is_empty() {
            0.0
        } else {
            ys.iter().sum::<f64>() / ys.len() as f64
        }
    }

    /// From a VTK snapshot written by the driver (`speed` and `phase` arrays).
    pub fn from_snapshot(snap: &Snapshot, dimension: usize) -> Result<Self, String> {
        let n = snap.points.len();
        let speed = match snap.scalar("speed") {
            Some(s) => s.to_vec(),
            None => {
                let (c, v) = snap
                    .arrays
                    .get("velocity")
                    .ok_or("snapshot has no speed or velocity")?;
                v.chunks_exact(*c)
                    .map(|u| u.iter().map(|x| x * x).sum::<f64>().sqrt())
                    .collect()
            }
        };
        // Phase 0 soil, 1 water (moving); 2 boundary, 3 rigid.
        let phase: Vec<u8> = match snap.scalar("phase") {
            Some(p) => p
                .iter()
                .map(|&p| p.round().clamp(0.0, 255.0) as u8)
                .collect(),
            None => vec![0; n],
        };
        let moving = phase.iter().map(|&p| p <= 1).collect::<Vec<_>>();
        if speed.len() != n || phase.len() != n {
            return Err("snapshot arrays do not match its point count".into());
        }
        Ok(Self {
            dimension,
            points: snap.points.clone(),
            speed,
            phase,
            moving,
        })
    }
}

/// Viridis colour map at `t ∈ [0, 1]` (piecewise linear through 5 of its reference colours).
pub(crate) fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        1.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

pub(crate) fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

/// Pad a range by 5 % (and give an empty range a width).
pub(crate) fn padded((lo, hi): (f64, f64)) -> (f64, f64) {
    let w = hi - lo;
    let pad = if w > 0.0 {
        0.05 * w
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// One panel of the series plot: several named columns against time.
fn series_panel(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    series: &Series,
    time: &[f64],
    columns: &[(&str, &str)],
    title: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), String> {
    let cols: Vec<(&str, Vec<f64>)> = columns
        .iter()
        .filter_map(|(c, label)| series.column(c).map(|v| (*label, v)))
        .collect();
    let (t0, t1) = finite_range(time.iter().copied()).unwrap_or((0.0, 1.0));
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let y = padded(
        finite_range(cols.iter().flat_map(|(_, v)| v.iter().copied())).unwrap_or((0.0, 1.0)),
    );
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(t0..t1, y.0..y.1)
        .map_err(err(path))?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .draw()
        .map_err(err(path))?;
    for (k, (label, v)) in cols.iter().enumerate() {
        let colour = landslide_report::plotting::categorical(k);
        let pts: Vec<(f64, f64)> = time
            .iter()
            .zip(v)
            .filter(|(t, y)| t.is_finite() && y.is_finite())
            .map(|(t, y)| (*t, *y))
            .collect();
        chart
            .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
            .map_err(err(path))?
            .label(*label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    landslide_report::plotting::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
        .map_err(|e| format!("{}: cannot draw: {e}", path.display()))?;
    Ok(())
}

/// Draw `series.png` from a series.
pub fn plot_series(
    series: &Series,
    title: &str,
    dimension: usize,
    path: &Path,
) -> Result<(), String> {
    crate::plot::atomic_png(path, |tmp| plot_series_to(series, title, dimension, tmp))
}

/// Draw `series.png` from a series.
fn plot_series_to(
    series: &Series,
    title: &str,
    dimension: usize,
    path: &Path,
) -> Result<(), String> {
    register_font()?;
    let time = series
        .column("time_s")
        .ok_or("series has no time_s column")?;
    let gauges: Vec<(String, String)> = series
        .columns
        .iter()
        .filter_map(|c| {
            c.strip_suffix("_elevation_m")
                .map(|g| (c.clone(), g.to_string()))
        })
        .collect();
    let panels = if gauges.is_empty() { 3 } else { 4 };
    let root = BitMapBackend::new(path, (1200, 330 * panels as u32 + 50)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let root = root.titled(title, ("sans-serif", 28)).map_err(err(path))?;
    let areas = root.split_evenly((panels, 1));
    series_panel(
        &areas[0],
        series,
        &time,
        &[("front_m", "front"), ("runout_m", "runout")],
        "Front and runout",
        "m",
        path,
    )?;
    series_panel(
        &areas[1],
        series,
        &time,
        &[
            ("mean_speed_m_s", "mean speed (mass-weighted)"),
            ("max_speed_m_s", "max particle speed"),
        ],
        "Speed of the measured mass",
        "m/s",
        path,
    )?;
    let energy_unit = if dimension == 2 { "J/m" } else { "J" };
    series_panel(
        &areas[2],
        series,
        &time,
        &[("kinetic_energy_j", "kinetic energy")],
        "Kinetic energy",
        energy_unit,
        path,
    )?;
    if !gauges.is_empty() {
        let cols: Vec<(&str, &str)> = gauges
            .iter()
            .map(|(c, g)| (c.as_str(), g.as_str()))
            .collect();
        series_panel(
            &areas[3],
            series,
            &time,
            &cols,
            "Free-surface elevation at gauges",
            "m",
            path,
        )?;
    }
    root.present().map_err(err(path))?;
    Ok(())
}

/// One scatter view of the particles: axes `(a, b)` of the 3-vectors.
#[allow(clippy::too_many_arguments)]
fn scatter_view(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    p: &Particles,
    axes: (usize, usize),
    caption: &str,
    dp: f64,
    colouring: Colouring,
    outline: Option<&Outline>,
    path: &Path,
) -> Result<(), String> {
    let (a, b) = axes;
    let xr = padded(finite_range(p.points.iter().map(|q| q[a])).unwrap_or((0.0, 1.0)));
    let yr = padded(finite_range(p.points.iter().map(|q| q[b])).unwrap_or((0.0, 1.0)));
    let mut chart = scatter::panel(area, caption, axes, (xr, yr), 15, path)?;
    let (w, _) = area.dim_in_pixel();
    let px_per_m = (w as f64 - 100.0).max(1.0) / (xr.1 - xr.0);
    let view = View {
        particles: p,
        axes,
        outline,
        source: None,
        colouring,
        radius: (0.5 * dp * px_per_m).round().clamp(1.0, 6.0) as i32,
    };
    scatter::draw(&mut chart, &view, path)?;
    if view.has_legend() {
        scatter::legend(&mut chart, path)?;
    }
    Ok(())
}

/// Colour bar for values 0..v_max (speeds unless `caption` says otherwise).
pub(crate) fn colour_bar(
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    v_max: f64,
    caption: &str,
    path: &Path,
) -> Result<(), String> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(40)
        .margin_left(10)
        .right_y_label_area_size(90)
        .caption(caption, ("sans-serif", 16))
        .build_cartesian_2d(0.0..1.0, 0.0..v_max)
        .map_err(err(path))?;
    // Small or large speeds in scientific notation, so labels stay short.
    let fmt = move |v: &f64| {
        if !(0.01..1e4).contains(&v_max) {
            format!("{v:.2e}")
        } else {
            format!("{v:.3}")
        }
    };
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&fmt)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(err(path))?;
    let n = 100;
    chart
        .draw_series((0..n).map(|k| {
            let lo = v_max * k as f64 / n as f64;
            let hi = v_max * (k + 1) as f64 / n as f64;
            Rectangle::new(
                [(0.0, lo), (1.0, hi)],
                viridis((k as f64 + 0.5) / n as f64).filled(),
            )
        }))
        .map_err(err(path))?;
    Ok(())
}

/// Draw `snapshot.png`: particles coloured by speed, the scene's walls from `outline`.
pub fn plot_snapshot(
    p: &Particles,
    outline: Option<&Outline>,
    title: &str,
    dp: f64,
    path: &Path,
) -> Result<(), String> {
    crate::plot::atomic_png(path, |tmp| plot_snapshot_to(p, outline, title, dp, tmp))
}

/// Draw `snapshot.png`: particles coloured by speed, the scene's walls from `outline`.
fn plot_snapshot_to(
    p: &Particles,
    outline: Option<&Outline>,
    title: &str,
    dp: f64,
    path: &Path,
) -> Result<(), String> {
    register_font()?;
    let v_max = finite_range(
        p.speed
            .iter()
            .zip(&p.moving)
            .filter(|(_, m)| **m)
            .map(|(s, _)| *s),
    )
    .map(|(_, hi)| hi)
    .filter(|&v| v > 0.0)
    .unwrap_or(1.0);
    // Keep the physical aspect ratio roughly: height from the data extent (clamped).
    let extent = |a: usize| {
        finite_range(p.points.iter().map(|q| q[a]))
            .map(|(lo, hi)| (hi - lo).max(1e-9))
            .unwrap_or(1.0)
    };
    let plot_w = 1100.0;
    let view_h = |b: usize| (plot_w * extent(b) / extent(0)).clamp(260.0, 900.0) + 100.0;
    let views: Vec<((usize, usize), &str)> = if p.dimension == 3 {
        vec![((0, 2), "side view (x–z)"), ((0, 1), "plan view (x–y)")]
    } else {
        vec![((0, 1), "x–y")]
    };
    let heights: Vec<f64> = views.iter().map(|((_, b), _)| view_h(*b)).collect();
    let total_h = heights.iter().sum::<f64>() as u32 + 50;
    let root = BitMapBackend::new(path, (plot_w as u32 + 330, total_h)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err(path))?;
    let (plots, bar) = root.split_horizontally(plot_w as u32 + 180);
    let mut rest = plots;
    for (k, (axes, caption)) in views.iter().enumerate() {
        let (this, below) = if k + 1 < views.len() {
            rest.split_vertically(heights[k] as u32)
        } else {
            (rest.clone(), rest.clone())
        };
        let caption = match outline.and_then(|o| o.section_y) {
            Some(y) if *axes == (0, 2) => {
                format!("{caption}, terrain at y = {:.0} m", y.round() + 0.0)
            }
            _ => caption.to_string(),
        };
        scatter_view(
            &this,
            p,
            *axes,
            &caption,
            dp,
            Colouring::Speed(v_max),
            outline,
            path,
        )?;
        rest = below;
    }
    colour_bar(&bar, v_max, "speed (m/s)", path)?;
    root.present().map_err(err(path))?;
    Ok(())
}

/// Draw every plot of a run folder; returns the files written.
pub fn draw_run_plots(
    run_dir: &Path,
    title: &str,
    dimension: usize,
    dp: f64,
    particles: Option<&Particles>,
) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    let series_path = run_dir.join(landslide_core::output::RunFolder::SERIES);
    let series = Series::read(&series_path).map_err(|e| e.to_string())?;
    let out = run_dir.join("series.png");
    plot_series(&series, title, dimension, &out)?;
    written.push(out);
    if let Some(p) = particles {
        let out = run_dir.join("snapshot.png");
        let outline = Outline::of_run(run_dir, p.section_y())?;
        plot_snapshot(
            p,
            outline.as_ref(),
            &format!("{title}: last state"),
            dp,
            &out,
        )?;
        written.push(out);
    }
    let profiles = run_dir.join(landslide_core::output::free_surface::FILE);
    if profiles.is_file() {
        let out = run_dir.join("free_surface.png");
        plot_free_surface(&profiles, title, &out)?;
        written.push(out);
    }
    Ok(written)
}

/// `free_surface.png`: η(x) of every profile in `free_surface.csv`, the still-water level
/// (η = 0) drawn as a pale line.
pub fn plot_free_surface(csv: &Path, title: &str, out: &Path) -> Result<(), String> {
    let s = Series::read(csv).map_err(|e| e.to_string())?;
    let x = s
        .column("x_m")
        .ok_or_else(|| format!("{}: no x_m column", csv.display()))?;
    let mut curves = Vec::new();
    for (k, name) in s.columns.iter().enumerate().skip(1) {
        let t = name.strip_prefix("eta_m_t=").unwrap_or(name);
        let eta = s.column(name).unwrap_or_default();
        curves.push(crate::figures::Curve {
            label: format!("t = {t} s"),
            colour: crate::figures::colour(k - 1),
            points: x.iter().copied().zip(eta).collect(),
            pale: false,
        });
    }
    if let (Some(lo), Some(hi)) = (x.first(), x.last()) {
        curves.push(crate::figures::Curve {
            label: "still-water level".into(),
            colour: crate::figures::colour(5),
            points: vec![(*lo, 0.0), (*hi, 0.0)],
            pale: true,
        });
    }
    let panel = crate::figures::Panel {
        title: "Free-surface elevation η above the still-water level".into(),
        x_label: "x (m)".into(),
        y_label: "η (m)".into(),
        curves,
        marks: None,
        bands: Vec::new(),
    };
    crate::figures::lines(&[panel], title, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_are_the_reference_colours() {
        // Endpoints of matplotlib's viridis: #440154 and #fde725.
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), RGBColor(253, 231, 37));
    }

    #[test]
    fn padded_gives_an_empty_range_a_width() {
        assert_eq!(padded((2.0, 2.0)), (1.0, 3.0));
        let (lo, hi) = padded((0.0, 10.0));
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
    }
}
