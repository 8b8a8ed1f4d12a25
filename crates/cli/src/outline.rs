//! The walls, terrain and still-water level of a run's scene as lines for plots, read from
//! the `scene.json` that `landslide run` writes into every run folder. Drawing the scene's
//! geometry (rather than a method's wall particles) gives SPH and MPM panels the same walls:
//! SPH represents walls by particles, MPM by grid conditions, and a reader comparing the two
//! should see neither.
//!
//! * side view (x against the vertical): 2D polylines and containers as they are; a 3D
//!   heightfield as its section at one `y` (the caller passes the section, e.g. the mass
//!   centre of the deposit), a 3D container as its x–z rectangle;
//! * plan view (3D): contour lines of the heightfield ([`contours`], marching squares on the
//!   terrain grid) and the soil bodies' outlines from above (the source); for a folder
//!   without a scene, the outline of a set of points ([`footprint_edges`]);
//! * the still-water level of the scene's water fill.

use landslide_core::geometry::{Heightfield, Surface};
use landslide_core::output::RunFolder;
use landslide_core::schema::ShapeSpec;
use landslide_core::validate::{read_scene_file, AnyScene};
use landslide_core::Phase;
use std::path::Path;

/// A line segment in plot coordinates.
pub type Segment = [(f64, f64); 2];

/// What the plots draw of a scene besides its particles.
#[derive(Clone, Debug, Default)]
pub struct Outline {
    /// Side-view lines (x, vertical): walls and terrain.
    pub side: Vec<Vec<(f64, f64)>>,
    /// The y at which a 3D terrain was cut for the side view.
    pub section_y: Option<f64>,
    /// Still-water level (vertical coordinate) of the scene's water fill.
    pub still_water: Option<f64>,
    /// The x range of the water fill (where the level line is drawn).
    pub water_x: Option<(f64, f64)>,
    /// The 3D terrain, for plan-view contours.
    pub terrain: Option<Heightfield>,
    /// 3D: the soil bodies' outlines seen from above (closed polylines in x–y).
    pub source_plan: Vec<Vec<(f64, f64)>>,
}

impl Outline {
    /// The outline of the scene in `dir/scene.json`; `section_y` is where a 3D terrain is cut
    /// for the side view. `Ok(None)` when the folder has no scene (a run from before the file
    /// was written); an error when it has one that no longer loads (e.g. a terrain file given
    /// by a relative path that does not resolve from the run folder).
    pub fn of_run(dir: &Path, section_y: f64) -> Result<Option<Self>, String> {
        let path = RunFolder::new(dir).scene();
        if !path.is_file() {
            return Ok(None);
        }
        let (file, source) = read_scene_file(&path).map_err(|e| e.to_string())?;
        let scene = file.validate_any(&source).map_err(|e| e.to_string())?;
        Ok(Some(match scene {
            AnyScene::Two(s) => {
                let mut o = Self::default();
                for b in &s.boundaries {
                    o.side.extend(side_lines(&b.surface, section_y));
                }
                if let Some(w) = &s.water {
                    o.still_water = Some(w.level);
                    o.water_x = Some((w.region.min[0], w.region.max[0]));
                }
                o
            }
            AnyScene::Three(s) => {
                let mut o = Self {
                    section_y: Some(section_y),
                    ..Self::default()
                };
                for b in &s.boundaries {
                    o.side.extend(side_lines(&b.surface, section_y));
                    if let (Surface::Heightfield(h), None) = (&b.surface, &o.terrain) {
                        o.terrain = Some(h.clone());
                    }
                }
                o.source_plan = s
                    .bodies
                    .iter()
                    .filter(|b| b.phase == Phase::Soil)
                    .filter_map(|b| plan_outline(&b.shape))
                    .collect();
                if let Some(w) = &s.water {
                    o.still_water = Some(w.level);
                    o.water_x = Some((w.region.min[0], w.region.max[0]));
                }
                o
            }
        }))
    }
}

/// A 3D body's outline seen from above, closed.
fn plan_outline(shape: &ShapeSpec) -> Option<Vec<(f64, f64)>> {
    let rect =
        |x0: f64, x1: f64, y0: f64, y1: f64| vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
    match shape {
        ShapeSpec::Box { min, max } if min.len() == 3 => Some(rect(min[0], max[0], min[1], max[1])),
        ShapeSpec::ExtrudedPolygon {
            vertices,
            y_min,
            y_max,
        } => {
            let (x0, x1) = vertices
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v[0]), b.max(v[0]))
                });
            Some(rect(x0, x1, *y_min, *y_max))
        }
        ShapeSpec::HeightfieldLayer { footprint, .. } if !footprint.is_empty() => {
            let mut line: Vec<(f64, f64)> = footprint.iter().map(|p| (p[0], p[1])).collect();
            line.push(line[0]);
            Some(line)
        }
        _ => None,
    }
}

/// Side-view lines of one boundary surface.
fn side_lines(surface: &Surface, section_y: f64) -> Vec<Vec<(f64, f64)>> {
    match surface {
        Surface::Polyline(points) => vec![points.iter().map(|p| (p[0], p[1])).collect()],
        Surface::Heightfield(h) => {
            // Half the grid spacing resolves every kink of the bilinear surface's section.
            let x1 = h.max_xy()[0];
            let step = 0.5 * h.spacing;
            let n = ((x1 - h.origin[0]) / step).round() as usize;
            vec![(0..=n)
                .map(|k| {
                    let x = (h.origin[0] + k as f64 * step).min(x1);
                    (x, h.height(x, section_y))
                })
                .collect()]
        }
        Surface::Container { min, max, open_top } => {
            // The vertical axis is the last one: y in 2D, z in 3D.
            let (x0, x1) = (min[0], max[0]);
            let (z0, z1) = (min[min.len() - 1], max[max.len() - 1]);
            let mut sides = vec![(x0, z1), (x0, z0), (x1, z0), (x1, z1)];
            if !open_top {
                sides.push((x0, z1));
            }
            vec![sides]
        }
    }
}

/// Contour segments of a heightfield at `levels`, by marching squares over its grid cells
/// (the bilinear surface's level set is approximated by straight segments in each cell).
pub fn contours(h: &Heightfield, levels: &[f64]) -> Vec<(f64, Vec<Segment>)> {
    let at = |i: usize, j: usize| h.z[j * h.nx + i];
    let xy = |i: f64, j: f64| (h.origin[0] + i * h.spacing, h.origin[1] + j * h.spacing);
    levels
        .iter()
        .map(|&level| {
            let mut segs = Vec::new();
            for j in 0..h.ny - 1 {
                for i in 0..h.nx - 1 {
                    // Corners counter-clockwise from (i, j); crossings on the four edges.
                    let c = [
                        (i as f64, j as f64, at(i, j)),
                        (i as f64 + 1.0, j as f64, at(i + 1, j)),
                        (i as f64 + 1.0, j as f64 + 1.0, at(i + 1, j + 1)),
                        (i as f64, j as f64 + 1.0, at(i, j + 1)),
                    ];
                    let mut hits = Vec::with_capacity(4);
                    for e in 0..4 {
                        let (a, b) = (c[e], c[(e + 1) % 4]);
                        if (a.2 < level) != (b.2 < level) {
                            let t = (level - a.2) / (b.2 - a.2);
                            hits.push(xy(a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
                        }
                    }
                    // Two crossings: one segment; four (a saddle): pair them in order.
                    for pair in hits.chunks_exact(2) {
                        segs.push([pair[0], pair[1]]);
                    }
                }
            }
            (level, segs)
        })
        .collect()
}

/// About `n` round contour levels spanning `[lo, hi]` (steps of 1, 2 or 5 × 10^k).
pub fn contour_levels(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) || n == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / n as f64;
    let decade = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * decade);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// The outline of the area covered by `points` in the plane: the edges between occupied and
/// empty cells of a grid of cell size `cell` (a lattice body seeded at spacing dp, with
/// `cell = dp`, gives its exact footprint).
pub fn footprint_edges(points: &[(f64, f64)], cell: f64) -> Vec<Segment> {
    use std::collections::HashSet;
    let key = |(x, y): (f64, f64)| ((x / cell).floor() as i64, (y / cell).floor() as i64);
    let occupied: HashSet<(i64, i64)> = points
        .iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|&p| key(p))
        .collect();
    let mut cells: Vec<&(i64, i64)> = occupied.iter().collect();
    cells.sort();
    let c = |k: i64| k as f64 * cell;
    let mut edges = Vec::new();
    for &&(i, j) in &cells {
        if !occupied.contains(&(i - 1, j)) {
            edges.push([(c(i), c(j)), (c(i), c(j + 1))]);
        }
        if !occupied.contains(&(i + 1, j)) {
            edges.push([(c(i + 1), c(j)), (c(i + 1), c(j + 1))]);
        }
        if !occupied.contains(&(i, j - 1)) {
            edges.push([(c(i), c(j)), (c(i + 1), c(j))]);
        }
        if !occupied.contains(&(i, j + 1)) {
            edges.push([(c(i), c(j + 1)), (c(i + 1), c(j + 1))]);
        }
    }
    edges
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane(nx: usize, ny: usize, slope: f64) -> Heightfield {
        Heightfield {
            origin: [0.0, 0.0],
            spacing: 1.0,
            nx,
            ny,
            z: (0..ny)
                .flat_map(|_| (0..nx).map(move |i| slope * i as f64))
                .collect(),
        }
    }

    /// A plane z = 2x has its level-z contour on the line x = z/2, across the whole grid.
    #[test]
    fn contours_of_a_plane_are_straight_lines_at_the_right_place() {
        let h = plane(6, 4, 2.0);
        for (level, segs) in contours(&h, &[3.0, 5.0]) {
            assert_eq!(segs.len(), 3, "one segment per cell row");
            for s in segs {
                for (x, _) in s {
                    assert!((x - level / 2.0).abs() < 1e-12, "{x} at level {level}");
                }
            }
        }
    }

    #[test]
    fn contour_levels_are_round_and_inside_the_range() {
        assert_eq!(contour_levels(12.0, 58.0, 5), vec![20.0, 30.0, 40.0, 50.0]);
        assert_eq!(contour_levels(0.0, 1.0, 4), vec![0.0, 0.5, 1.0]);
        assert!(contour_levels(1.0, 1.0, 4).is_empty());
    }

    /// A 3 × 2 block of lattice points at spacing 1 has a rectangular footprint of perimeter
    /// 2 (3 + 2) = 10 cell edges.
    #[test]
    fn footprint_of_a_block_is_its_rectangle() {
        let pts: Vec<(f64, f64)> = (0..3)
            .flat_map(|i| (0..2).map(move |j| (i as f64 + 0.5, j as f64 + 0.5)))
            .collect();
        let edges = footprint_edges(&pts, 1.0);
        assert_eq!(edges.len(), 10);
        let len: f64 = edges
            .iter()
            .map(|[a, b]| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt())
            .sum();
        assert!((len - 10.0).abs() < 1e-12);
    }

    /// The side view of an open container is its two walls and floor, of a closed one all four.
    #[test]
    fn containers_are_drawn_open_or_closed() {
        let open = Surface::Container {
            min: vec![0.0, 0.0],
            max: vec![2.0, 1.0],
            open_top: true,
        };
        assert_eq!(side_lines(&open, 0.0)[0].len(), 4);
        let closed = Surface::Container {
            min: vec![0.0, 0.0],
            max: vec![2.0, 1.0],
            open_top: false,
        };
        assert_eq!(side_lines(&closed, 0.0)[0].len(), 5);
    }

    /// A heightfield's section follows its bilinear height at the requested y.
    #[test]
    fn heightfield_section_follows_the_surface() {
        let h = plane(5, 3, 1.5);
        let line = &side_lines(&Surface::Heightfield(h.clone()), 1.0)[0];
        assert_eq!(line.first().unwrap().0, 0.0);
        assert_eq!(line.last().unwrap().0, 4.0);
        for &(x, z) in line {
            assert!((z - 1.5 * x).abs() < 1e-12);
        }
    }
}
