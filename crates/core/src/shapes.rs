//! Filling body shapes with lattice points.
//!
//! Every shape is sampled on the global lattice `x_k = (i_k + 1/2)·dp`
//! ([`crate::geometry::lattice_coord`]); a lattice point belongs to the shape when it lies
//! inside. Points are returned in a deterministic order (axis 0 fastest, then axis 1, then 2).
//! A box `[0, 1] × [0, 2]` at dp = 0.01 therefore holds exactly 100 × 200 points, and a
//! general shape of area `A` holds `A/dp² + O(perimeter/dp)` points.
//!
//! Boundary rules (deterministic):
//! * boxes and polygons are CLOSED: a point exactly on a face/edge/vertex is inside. For a
//!   polygon, "exactly on an edge" means the edge's cross product with the point is exactly
//!   zero in floating point and the point is within the edge's bounding box; any other point
//!   is classified by the even–odd crossing rule with a ray toward +x (edges counted
//!   half-open in y, so a ray through a vertex is counted once);
//! * a heightfield layer is half-open vertically: `surface(x, y) − depth ≤ z < surface(x, y)`,
//!   inside a closed x–y footprint polygon. When the layer has no `surface`, it lies ON the
//!   scene's terrain: `terrain(x, y) ≤ z < terrain(x, y) + depth`.

use crate::geometry::{lattice_coord, lattice_range, Heightfield};
use crate::schema::ShapeSpec;
use nalgebra::SVector;

/// Closed point-in-polygon test (see the module doc for the edge rule).
pub fn point_in_polygon(p: [f64; 2], vertices: &[[f64; 2]]) -> bool {
    let n = vertices.len();
    let mut inside = false;
    for k in 0..n {
        let a = vertices[k];
        let b = vertices[(k + 1) % n];
        let cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        if cross == 0.0
            && p[0] >= a[0].min(b[0])
            && p[0] <= a[0].max(b[0])
            && p[1] >= a[1].min(b[1])
            && p[1] <= a[1].max(b[1])
        {
            return true;
        }
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x_cross = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x_cross {
                inside = !inside;
            }
        }
    }
    inside
}

/// Signed area (positive when counter-clockwise) of a polygon, shoelace formula.
pub fn polygon_area(vertices: &[[f64; 2]]) -> f64 {
    let n = vertices.len();
    let mut a = 0.0;
    for k in 0..n {
        let p = vertices[k];
        let q = vertices[(k + 1) % n];
        a += p[0] * q[1] - q[0] * p[1];
    }
    0.5 * a
}

fn check_polygon(vertices: &[[f64; 2]], what: &str) -> Result<(), String> {
    if vertices.len() < 3 {
        return Err(format!(
            "{what} needs at least 3 vertices, got {}",
            vertices.len()
        ));
    }
    if vertices.iter().flatten().any(|v| !v.is_finite()) {
        return Err(format!("{what} vertices must be finite"));
    }
    if polygon_area(vertices) == 0.0 {
        return Err(format!("{what} has zero area"));
    }
    Ok(())
}

/// Largest number of candidate lattice points a shape may span: 2·10⁸ (about 5 GB of
/// positions), far above what this workbench runs, so that a typo such as `1e30` in a shape is
/// a clear error rather than an allocation failure.
pub const MAX_SHAPE_POINTS: f64 = 2e8;

/// Reject shapes whose bounding box spans more lattice points than [`MAX_SHAPE_POINTS`]
/// (or lies beyond the range where f64 lattice indices are exact), before allocating anything.
fn check_extent(lo: &[f64], hi: &[f64], dp: f64) -> Result<(), String> {
    let mut n = 1.0;
    for k in 0..lo.len() {
        if lo[k].abs() / dp > 1e15 || hi[k].abs() / dp > 1e15 {
            return Err(format!(
                "coordinates beyond 1e15·dp on axis {k} (lattice indices overflow)"
            ));
        }
        n *= ((hi[k] - lo[k]) / dp).floor() + 1.0;
    }
    if n > MAX_SHAPE_POINTS {
        return Err(format!(
            "spans about {n:.3e} lattice points at dp = {}, more than the limit of \
             {MAX_SHAPE_POINTS:.0e} per shape",
            landslide_rheology::compact_number(dp)
        ));
    }
    Ok(())
}

fn poly_bounds(vertices: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for v in vertices {
        for k in 0..2 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    (lo, hi)
}

/// Lattice points of a 2D polygon, as (x, y) pairs, y slowest.
fn polygon_points(vertices: &[[f64; 2]], dp: f64) -> Vec<[f64; 2]> {
    let (lo, hi) = poly_bounds(vertices);
    let mut out = Vec::new();
    let (Some((i0, i1)), Some((j0, j1))) = (
        lattice_range(lo[0], hi[0], dp),
        lattice_range(lo[1], hi[1], dp),
    ) else {
        return out;
    };
    for j in j0..=j1 {
        let y = lattice_coord(j, dp);
        for i in i0..=i1 {
            let x = lattice_coord(i, dp);
            if point_in_polygon([x, y], vertices) {
                out.push([x, y]);
            }
        }
    }
    out
}

/// The lattice points inside `shape` (see the module doc). `terrain` is the scene's
/// heightfield terrain, used by a heightfield layer without its own `surface`.
/// Errors (wrong dimension, degenerate shape) are one-line messages about the shape.
pub fn fill_shape<const D: usize>(
    shape: &ShapeSpec,
    dp: f64,
    terrain: Option<&Heightfield>,
) -> Result<Vec<SVector<f64, D>>, String> {
    if !(dp.is_finite() && dp > 0.0) {
        return Err(format!(
            "dp must be > 0, got {}",
            landslide_rheology::compact_number(dp)
        ));
    }
    let need_dim = |d: usize, name: &str| -> Result<(), String> {
        if D == d {
            Ok(())
        } else {
            Err(format!("a {name} is a {d}D shape but the scene is {D}D"))
        }
    };
    match shape {
        ShapeSpec::Box { min, max } => {
            if min.len() != D || max.len() != D {
                return Err(format!(
                    "box min and max need {D} components, got {} and {}",
                    min.len(),
                    max.len()
                ));
            }
            let mut ranges = [(0i64, 0i64); D];
            for k in 0..D {
                if !(min[k].is_finite() && max[k].is_finite()) {
                    return Err("box coordinates must be finite".to_string());
                }
            }
            check_extent(min, max, dp)?;
            for k in 0..D {
                if !(min[k].is_finite() && max[k].is_finite()) || min[k] >= max[k] {
                    return Err(format!(
                        "box needs finite min < max on every axis, axis {k} has {} .. {}",
                        min[k], max[k]
                    ));
                }
                match lattice_range(min[k], max[k], dp) {
                    Some(r) => ranges[k] = r,
                    None => return Ok(Vec::new()),
                }
            }
            let n: usize = ranges.iter().map(|(a, b)| (b - a + 1) as usize).product();
            let mut out = Vec::with_capacity(n);
            let mut idx: [i64; D] = std::array::from_fn(|k| ranges[k].0);
            'outer: loop {
                out.push(SVector::<f64, D>::from_fn(|k, _| lattice_coord(idx[k], dp)));
                for k in 0..D {
                    if idx[k] < ranges[k].1 {
                        idx[k] += 1;
                        continue 'outer;
                    }
                    idx[k] = ranges[k].0;
                }
                break;
            }
            Ok(out)
        }
        ShapeSpec::Polygon { vertices } => {
            need_dim(2, "polygon")?;
            check_polygon(vertices, "polygon")?;
            let (lo, hi) = poly_bounds(vertices);
            check_extent(&lo, &hi, dp)?;
            Ok(polygon_points(vertices, dp)
                .into_iter()
                .map(|p| SVector::<f64, D>::from_fn(|k, _| p[k]))
                .collect())
        }
        ShapeSpec::Triangle { vertices } => {
            need_dim(2, "triangle")?;
            check_polygon(vertices, "triangle")?;
            let (lo, hi) = poly_bounds(vertices);
            check_extent(&lo, &hi, dp)?;
            Ok(polygon_points(vertices, dp)
                .into_iter()
                .map(|p| SVector::<f64, D>::from_fn(|k, _| p[k]))
                .collect())
        }
        ShapeSpec::ExtrudedPolygon {
            vertices,
            y_min,
            y_max,
        } => {
            need_dim(3, "extruded polygon")?;
            check_polygon(vertices, "extruded polygon (x–z)")?;
            if !(y_min.is_finite() && y_max.is_finite()) || y_min >= y_max {
                return Err(format!(
                    "extruded polygon needs y_min < y_max, got {y_min} .. {y_max}"
                ));
            }
            let (lo, hi) = poly_bounds(vertices);
            check_extent(&[lo[0], *y_min, lo[1]], &[hi[0], *y_max, hi[1]], dp)?;
            // Polygon points are (x, z), z slowest; insert y between x and z.
            let xz = polygon_points(vertices, dp);
            let Some((j0, j1)) = lattice_range(*y_min, *y_max, dp) else {
                return Ok(Vec::new());
            };
            let mut out = Vec::with_capacity(xz.len() * (j1 - j0 + 1) as usize);
            let mut start = 0;
            while start < xz.len() {
                // One z row of the polygon at a time, so that the order is x, then y, then z.
                let z = xz[start][1];
                let end = start + xz[start..].iter().take_while(|p| p[1] == z).count();
                for j in j0..=j1 {
                    let y = lattice_coord(j, dp);
                    for p in &xz[start..end] {
                        out.push(SVector::<f64, D>::from_fn(|k, _| [p[0], y, z][k]));
                    }
                }
                start = end;
            }
            Ok(out)
        }
        ShapeSpec::HeightfieldLayer {
            surface,
            depth,
            footprint,
        } => {
            need_dim(3, "heightfield layer")?;
            check_polygon(footprint, "heightfield layer footprint")?;
            if !(depth.is_finite() && *depth > 0.0) {
                return Err(format!("heightfield layer depth must be > 0, got {depth}"));
            }
            let compiled;
            let (hf, on_terrain) = match surface {
                Some(spec) => {
                    compiled = Heightfield::from_spec(spec)
                        .map_err(|e| format!("heightfield layer surface.{e}"))?;
                    (&compiled, false)
                }
                None => match terrain {
                    Some(t) => (t, true),
                    None => {
                        return Err(
                            "heightfield layer without `surface` needs a heightfield or \
                                    asc terrain among the boundaries"
                                .to_string(),
                        )
                    }
                },
            };
            let (lo, hi) = poly_bounds(footprint);
            let [xm, ym] = hf.max_xy();
            if lo[0] < hf.origin[0] || lo[1] < hf.origin[1] || hi[0] > xm || hi[1] > ym {
                return Err(format!(
                    "heightfield layer footprint [{}, {}]..[{}, {}] extends beyond its surface grid \
                     [{}, {}]..[{xm}, {ym}]",
                    lo[0], lo[1], hi[0], hi[1], hf.origin[0], hf.origin[1]
                ));
            }
            // Columns of the footprint × the points of one column (the layer's thickness).
            check_extent(&[lo[0], lo[1], 0.0], &[hi[0], hi[1], *depth], dp)?;
            let mut out = Vec::new();
            for p in polygon_points(footprint, dp) {
                let h = hf.height(p[0], p[1]);
                let (z_lo, z_hi) = if on_terrain {
                    (h, h + depth)
                } else {
                    (h - depth, h)
                };
                if h.is_nan() || h.abs() / dp > crate::geometry::LATTICE_INDEX_LIMIT {
                    return Err(format!(
                        "heightfield layer surface height {} at ({}, {}) is beyond 1e15·dp \
                         from the origin",
                        landslide_rheology::compact_number(h),
                        landslide_rheology::compact_number(p[0]),
                        landslide_rheology::compact_number(p[1])
                    ));
                }
                if let Some((k0, k1)) = lattice_range(z_lo, z_hi, dp) {
                    for k in k0..=k1 {
                        let z = lattice_coord(k, dp);
                        if z < z_hi {
                            out.push(SVector::<f64, D>::from_fn(|c, _| [p[0], p[1], z][c]));
                        }
                    }
                }
            }
            Ok(out)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::HeightfieldSpec;

    #[test]
    fn box_1_by_2_at_dp_0_01_has_exactly_20000_points() {
        // Reference: the lattice (i + 1/2)·0.01 has 100 points in [0, 1] and 200 in [0, 2].
        let pts = fill_shape::<2>(
            &ShapeSpec::Box {
                min: vec![0.0, 0.0],
                max: vec![1.0, 2.0],
            },
            0.01,
            None,
        )
        .unwrap();
        assert_eq!(pts.len(), 20_000);
        assert_eq!(pts[0], SVector::<f64, 2>::new(0.005, 0.005));
        // Axis 0 fastest.
        assert_eq!(pts[1], SVector::<f64, 2>::new(0.015, 0.005));
        let b = crate::geometry::Aabb::from_points(&pts).unwrap();
        assert!(b.min.iter().all(|&v| v > 0.0) && b.max[0] < 1.0 && b.max[1] < 2.0);
    }

    #[test]
    fn box_3d_count() {
        // 0.3/0.05 × 0.2/0.05 × 0.1/0.05 = 6 × 4 × 2 lattice points.
        let pts = fill_shape::<3>(
            &ShapeSpec::Box {
                min: vec![0.0, 0.0, 0.0],
                max: vec![0.3, 0.2, 0.1],
            },
            0.05,
            None,
        )
        .unwrap();
        assert_eq!(pts.len(), 48);
    }

    #[test]
    fn triangle_count_matches_area() {
        // Right triangle of legs 1 and 0.6: area 0.3. The count differs from A/dp² by at most
        // the points within one spacing of the boundary: |n·dp² − A| ≤ perimeter·dp
        // (perimeter = 1 + 0.6 + √1.36 ≈ 2.766), a bound stated before running.
        let dp = 0.01;
        let tri = ShapeSpec::Triangle {
            vertices: [[0.0, 0.0], [1.0, 0.0], [0.0, 0.6]],
        };
        let n = fill_shape::<2>(&tri, dp, None).unwrap().len();
        let perimeter = 1.6 + 1.36f64.sqrt();
        assert!(
            ((n as f64) * dp * dp - 0.3).abs() <= perimeter * dp,
            "n = {n}"
        );
        // Triangles are 2D only.
        assert!(fill_shape::<3>(&tri, dp, None).is_err());
    }

    #[test]
    fn polygon_edge_points_are_inside() {
        // Square with vertices on lattice coordinates: points on its edges are inside (closed).
        let sq = [[0.05, 0.05], [0.25, 0.05], [0.25, 0.25], [0.05, 0.25]];
        assert!(point_in_polygon([0.05, 0.15], &sq));
        assert!(point_in_polygon([0.25, 0.25], &sq));
        assert!(point_in_polygon([0.15, 0.05], &sq));
        assert!(!point_in_polygon([0.2500001, 0.15], &sq));
        // Lattice at dp 0.1: x, y ∈ {0.05, 0.15, 0.25} → 3 × 3 points, edges included.
        let pts = fill_shape::<2>(
            &ShapeSpec::Polygon {
                vertices: sq.to_vec(),
            },
            0.1,
            None,
        )
        .unwrap();
        assert_eq!(pts.len(), 9);
        // Concave L-shape of area 3 (unit squares) at dp 0.5: 12 points, exactly A/dp².
        let l = vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ];
        let n = fill_shape::<2>(&ShapeSpec::Polygon { vertices: l }, 0.5, None)
            .unwrap()
            .len();
        assert_eq!(n, 12);
    }

    #[test]
    fn extruded_polygon_and_layer_counts() {
        // Square 1 × 1 in x–z extruded over y ∈ [0, 0.5] at dp 0.1: 10 × 5 × 10 points.
        let ext = ShapeSpec::ExtrudedPolygon {
            vertices: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            y_min: 0.0,
            y_max: 0.5,
        };
        let pts = fill_shape::<3>(&ext, 0.1, None).unwrap();
        assert_eq!(pts.len(), 500);
        // Order: x fastest, then y, then z.
        assert!(pts[1][0] > pts[0][0] && pts[10][1] > pts[0][1] && pts[50][2] > pts[0][2]);

        // Flat surface z = 1.0 over [0, 2]², layer depth 0.3 in the footprint [0, 1]² at
        // dp 0.1: z ∈ {0.75, 0.85, 0.95} → 10 × 10 × 3 points.
        let surface = HeightfieldSpec {
            origin: [0.0, 0.0],
            spacing: 1.0,
            heights: vec![vec![1.0; 3]; 3],
        };
        let layer = ShapeSpec::HeightfieldLayer {
            surface: Some(surface.clone()),
            depth: 0.3,
            footprint: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        };
        let pts = fill_shape::<3>(&layer, 0.1, None).unwrap();
        assert_eq!(pts.len(), 300);
        assert!(pts.iter().all(|p| p[2] >= 0.7 && p[2] < 1.0));
        // On the terrain instead: z ∈ {1.05, 1.15, 1.25}.
        let on = ShapeSpec::HeightfieldLayer {
            surface: None,
            depth: 0.3,
            footprint: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        };
        assert!(fill_shape::<3>(&on, 0.1, None).is_err());
        let t = Heightfield::from_spec(&surface).unwrap();
        let pts = fill_shape::<3>(&on, 0.1, Some(&t)).unwrap();
        assert_eq!(pts.len(), 300);
        assert!(pts.iter().all(|p| p[2] >= 1.0 && p[2] < 1.3));
    }
}
