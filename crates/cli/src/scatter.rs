//! One view of a particle state, as drawn by `snapshot.png` (one run) and
//! `compare_snapshots.png` / `compare_plan.png` (several runs side by side):
//!
//! * walls and terrain as dark lines from the scene's [`Outline`] when the run folder has
//!   one (so an SPH and an MPM panel show the same walls), else the boundary particles grey;
//! * rigid particles grey; water in one flat blue (its own colour, not on the soil's scale);
//! * soil by the view's [`Colouring`] on the viridis scale, slow particles first so the fast
//!   front stays visible;
//! * the still-water level dashed over the water fill's extent (side views);
//! * in plan views, the terrain's contour lines (labelled) and the source's footprint.

use crate::outline::{contour_levels, contours, Outline};
use crate::plot::{err, viridis, Particles};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// The chart type every view draws on.
pub type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Names of the axes 0, 1, 2 of the 3-vectors.
pub const AXIS_NAMES: [&str; 3] = ["x (m)", "y (m)", "z (m)"];

/// The chart of one view panel: `caption` above, axes `axes` of the 3-vectors over the ranges
/// `xr`, `yr`, tick labels of `label_px` pixels (axis names one larger), no grid.
pub fn panel<'a, 'b>(
    area: &'a DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>,
    caption: &str,
    axes: (usize, usize),
    (xr, yr): ((f64, f64), (f64, f64)),
    label_px: u32,
    path: &Path,
) -> Result<Chart<'a, 'b>, String> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(err(path))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(AXIS_NAMES[axes.0])
        .y_desc(AXIS_NAMES[axes.1])
        .label_style(("sans-serif", label_px))
        .axis_desc_style(("sans-serif", label_px + 1))
        .draw()
        .map_err(err(path))?;
    Ok(chart)
}

/// Largest number of particles drawn per view (a regular stride thins larger runs).
const MAX_DRAWN: usize = 300_000;

/// Phase codes of the VTK `phase` array.
const WATER: u8 = 1;
const BOUNDARY: u8 = 2;

/// What the soil particles' colour shows; the maximum sets the top of the scale.
#[derive(Clone, Copy, Debug)]
pub enum Colouring {
    /// Speed (m/s).
    Speed(f64),
    /// Height of the particle's top above the terrain under it (m): in a plan view, the
    /// local deposit thickness where the particle is the top one.
    AboveTerrain(f64),
}

impl Colouring {
    pub fn caption(&self) -> &'static str {
        match self {
            Colouring::Speed(_) => "speed (m/s)",
            Colouring::AboveTerrain(_) => "above terrain (m)",
        }
    }
    pub fn max(&self) -> f64 {
        match self {
            Colouring::Speed(m) | Colouring::AboveTerrain(m) => *m,
        }
    }
}

/// Everything one view draws besides the axes.
#[derive(Clone)]
pub struct View<'a> {
    pub particles: &'a Particles,
    /// Plot axes as indices of the 3-vectors: (0, 1) 2D or plan, (0, 2) 3D side view.
    pub axes: (usize, usize),
    pub outline: Option<&'a Outline>,
    /// Plan views: the source's outline (polylines).
    pub source: Option<&'a [Vec<(f64, f64)>]>,
    pub colouring: Colouring,
    /// Marker radius (px).
    pub radius: i32,
}

impl View<'_> {
    fn is_plan(&self) -> bool {
        self.particles.dimension == 3 && self.axes == (0, 1)
    }

    /// Whether [`draw`] labels anything (water, the still-water level, the source), so the
    /// caller knows to draw a [`legend`].
    pub fn has_legend(&self) -> bool {
        let p = self.particles;
        let water = (0..p.points.len()).any(|i| p.moving[i] && p.phase[i] == WATER);
        let level = !self.is_plan() && self.outline.is_some_and(|o| o.still_water.is_some());
        water || level || self.source.is_some_and(|s| !s.is_empty())
    }
}

/// The value a soil particle is coloured by (NaN when it cannot be computed).
fn colour_value(v: &View<'_>, i: usize) -> f64 {
    let p = v.particles;
    match v.colouring {
        Colouring::Speed(_) => p.speed[i],
        Colouring::AboveTerrain(_) => v
            .outline
            .and_then(|o| o.terrain.as_ref())
            .map_or(f64::NAN, |h| {
                p.points[i][2] - h.height(p.points[i][0], p.points[i][1])
            }),
    }
}

/// The largest soil colour value of several views' particles (one scale across panels).
pub fn common_max(views: &[View<'_>]) -> f64 {
    views
        .iter()
        .flat_map(|v| {
            (0..v.particles.points.len())
                .filter(|&i| v.particles.moving[i] && v.particles.phase[i] != WATER)
                .map(move |i| colour_value(v, i))
        })
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE)
}

/// Draw a view onto a chart whose axes are already set.
pub fn draw(chart: &mut Chart<'_, '_>, v: &View<'_>, path: &Path) -> Result<(), String> {
    let p = v.particles;
    let (a, b) = v.axes;
    let stride = p.points.len().div_ceil(MAX_DRAWN).max(1);
    let ok = |i: &usize| p.points[*i][a].is_finite() && p.points[*i][b].is_finite();
    let at = |i: usize| (p.points[i][a], p.points[i][b]);
    let r = v.radius;
    let grey = RGBColor(170, 170, 170);
    let wall = RGBColor(60, 60, 60);
    if v.is_plan() {
        draw_contours(chart, v, path)?;
    }
    // Walls: the scene's lines if known (contours from above), else the method's wall
    // particles.
    let lines = v.outline.filter(|_| !v.is_plan());
    chart
        .draw_series(
            (0..p.points.len())
                .step_by(stride)
                .filter(|i| {
                    !p.moving[*i] && ok(i) && !(v.outline.is_some() && p.phase[*i] == BOUNDARY)
                })
                .map(|i| Circle::new(at(i), r, grey.filled())),
        )
        .map_err(err(path))?;
    let water: Vec<usize> = (0..p.points.len())
        .step_by(stride)
        .filter(|i| p.moving[*i] && p.phase[*i] == WATER && ok(i))
        .collect();
    if !water.is_empty() {
        let blue = RGBColor(120, 170, 225);
        chart
            .draw_series(water.iter().map(|&i| Circle::new(at(i), r, blue.filled())))
            .map_err(err(path))?
            .label("water")
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, blue.filled()));
    }
    let mut soil: Vec<(usize, f64)> = (0..p.points.len())
        .step_by(stride)
        .filter(|i| p.moving[*i] && p.phase[*i] != WATER && ok(i))
        .map(|i| (i, colour_value(v, i)))
        .collect();
    soil.sort_by(|x, y| x.1.total_cmp(&y.1));
    let top = v.colouring.max();
    chart
        .draw_series(
            soil.into_iter()
                .map(|(i, c)| Circle::new(at(i), r, viridis(c / top).filled())),
        )
        .map_err(err(path))?;
    if let Some(o) = lines {
        for line in &o.side {
            chart
                .draw_series(LineSeries::new(line.iter().copied(), wall.stroke_width(2)))
                .map_err(err(path))?;
        }
        if let (Some(level), Some((x0, x1))) = (o.still_water, o.water_x) {
            let blue = RGBColor(30, 90, 200);
            chart
                .draw_series(DashedLineSeries::new(
                    [(x0, level), (x1, level)],
                    8,
                    5,
                    blue.stroke_width(2),
                ))
                .map_err(err(path))?
                .label(format!("still-water level {level} m"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], blue.stroke_width(2))
                });
        }
    }
    if let Some(edges) = v.source {
        let red = RGBColor(200, 30, 30);
        for (k, e) in edges.iter().enumerate() {
            let s = chart
                .draw_series(LineSeries::new(e.iter().copied(), red.stroke_width(2)))
                .map_err(err(path))?;
            if k == 0 {
                s.label("source outline").legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], red.stroke_width(2))
                });
            }
        }
    }
    Ok(())
}

/// Terrain contour lines of a plan view, each level labelled once.
fn draw_contours(chart: &mut Chart<'_, '_>, v: &View<'_>, path: &Path) -> Result<(), String> {
    let Some(h) = v.outline.and_then(|o| o.terrain.as_ref()) else {
        return Ok(());
    };
    let (lo, hi) =
        h.z.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| {
                (a.min(z), b.max(z))
            });
    let line = RGBColor(150, 150, 150);
    for (level, segs) in contours(h, &contour_levels(lo, hi, 10)) {
        chart
            .draw_series(
                segs.iter()
                    .map(|s| PathElement::new(vec![s[0], s[1]], line.stroke_width(1))),
            )
            .map_err(err(path))?;
        // The label at the segment farthest along x, where the view is usually empty.
        if let Some(s) = segs.iter().max_by(|a, b| a[0].0.total_cmp(&b[0].0)) {
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{level}"),
                    s[0],
                    ("sans-serif", 12).into_font().color(&line),
                )))
                .map_err(err(path))?;
        }
    }
    Ok(())
}

/// The legend of a view, if it drew labelled series (water, still-water level, source).
pub fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, path: &Path) -> Result<(), String> {
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err(path))
}
