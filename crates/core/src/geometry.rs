//! Geometry: axis-aligned boxes, the particle lattice, and terrain/walls with signed
//! distance and normal.
//!
//! # Conventions
//!
//! * **Lattice.** Every body, the water fill and the SPH boundary particles are seeded on one
//!   global lattice `x_k = (i_k + 1/2)·dp`, `i_k ∈ ℤ` ([`lattice_coord`]), so a wall face at an
//!   integer multiple of `dp` sits exactly half a spacing from the first material point and
//!   half a spacing from the first boundary particle.
//! * **Signed distance** `φ(x)` is positive on the material side, zero on the surface and
//!   negative inside the wall; the normal `n = ∇φ` is a unit vector pointing toward the
//!   material side. `φ` is the exact Euclidean distance (so it is 1-Lipschitz, which
//!   [`boundary_particles`] relies on to skip empty blocks).
//!
//! # Surfaces
//!
//! * **Polyline (2D).** Segments `P_s → P_{s+1}`, material to the LEFT of the direction of
//!   travel: the unit segment normal is `n_s = (−t_y, t_x)` for the unit tangent `t`. The
//!   polyline is treated as *open and extended*: the first segment continues backwards and the
//!   last one forwards as rays, so a point beyond an end is classified by the end segment's
//!   supporting line. `|φ|` is the distance to the nearest segment/ray; when the nearest point
//!   is an interior vertex the sign comes from the angle-weighted pseudo-normal
//!   `n_{s−1} + n_s` (Bærentzen & Aanæs 2005, which in 2D reduces to the sum of the two
//!   segment normals).
//! * **Heightfield (3D)**, material above: the bilinear surface
//!   `z = h(x, y) = z00 (1−u)(1−v) + z10 u (1−v) + z01 (1−u) v + z11 u v` on each cell.
//!   The sign is `sign(z − h(x, y))`; the magnitude is the **exact** Euclidean distance to the
//!   bilinear surface (not the vertical distance), found by a branch-and-bound over cells
//!   (each cell's lower bound is the distance to its bounding box) and, inside a cell, by
//!   minimising `g(u) = min_v |p − S(u, v)|²` (closed form in `v`, because `S` is linear in `v`
//!   at fixed `u`) with a 9-point scan, refined by a box-constrained Newton iteration on
//!   `|p − S(u, v)|²` (monotone: steps are halved until the distance decreases). Near steep
//!   slopes and in valleys this differs from the vertical distance by the cosine of the slope or
//!   more, which matters for contact. Outside the grid footprint the terrain is extended by
//!   clamping `(x, y)` to the footprint, i.e. `φ(x, y, z) = φ(clamp(x), clamp(y), z)`
//!   (still 1-Lipschitz; keep the domain over the grid for exact distances).
//! * **Container** (2D/3D box), material inside: inside, `φ` is the distance to the nearest
//!   wall face; outside, `−φ` is the distance to the box. With `open_top` the box is unbounded
//!   upward along the last axis (`y` in 2D, `z` in 3D), so the side walls continue up.
//!
//! Ties (a point equidistant from two container faces) pick the first face in the order
//! `min_0, max_0, min_1, max_1, …`; a point exactly on several faces (an edge or corner)
//! gets the normalised sum of their normals.

use crate::schema::{ContactSpec, HeightfieldSpec};
use nalgebra::SVector;

/// Axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb<const D: usize> {
    pub min: SVector<f64, D>,
    pub max: SVector<f64, D>,
}

impl<const D: usize> Aabb<D> {
    pub fn new(min: SVector<f64, D>, max: SVector<f64, D>) -> Self {
        Self { min, max }
    }

    /// Closed-box membership (points on a face are inside).
    pub fn contains(&self, x: &SVector<f64, D>) -> bool {
        (0..D).all(|k| x[k] >= self.min[k] && x[k] <= self.max[k])
    }

    /// The box grown by `by` on every side (shrunk for negative `by`).
    pub fn expanded(&self, by: f64) -> Self {
        Self {
            min: self.min.add_scalar(-by),
            max: self.max.add_scalar(by),
        }
    }

    /// `max − min`.
    pub fn extent(&self) -> SVector<f64, D> {
        self.max - self.min
    }

    /// Smallest box holding both.
    pub fn union(&self, other: &Self) -> Self {
        Self {
            min: self.min.inf(&other.min),
            max: self.max.sup(&other.max),
        }
    }

    /// Smallest box holding every point; `None` for no points.
    pub fn from_points(points: &[SVector<f64, D>]) -> Option<Self> {
        let first = points.first()?;
        let mut b = Self {
            min: *first,
            max: *first,
        };
        for p in &points[1..] {
            b.min = b.min.inf(p);
            b.max = b.max.sup(p);
        }
        Some(b)
    }
}

/// Coordinate of lattice index `i`: `(i + 1/2)·dp`. Every seeding routine uses exactly this
/// expression so that the same lattice point has bit-identical coordinates everywhere.
#[inline]
pub fn lattice_coord(i: i64, dp: f64) -> f64 {
    (i as f64 + 0.5) * dp
}

/// Lattice index of a lattice coordinate (inverse of [`lattice_coord`]).
#[inline]
pub fn lattice_index(x: f64, dp: f64) -> i64 {
    (x / dp - 0.5).round() as i64
}

/// The largest |coordinate| / dp of a lattice point: below 2⁵³ ≈ 9e15, where f64 indices
/// are exact.
pub const LATTICE_INDEX_LIMIT: f64 = 1e15;

/// Inclusive index range `(first, last)` of the lattice points with `lo ≤ (i + 1/2)·dp ≤ hi`
/// (tested with [`lattice_coord`] itself, so membership is exact), or `None` when empty or
/// when the bounds are not finite.
pub fn lattice_range(lo: f64, hi: f64, dp: f64) -> Option<(i64, i64)> {
    if !(lo.is_finite() && hi.is_finite() && dp > 0.0) || lo > hi {
        return None;
    }
    // Beyond 1e15 spacings f64 indices are no longer exact (and i64 saturates): no lattice
    // point is claimed there (callers that can say why refuse such coordinates first).
    if (lo / dp).abs() > LATTICE_INDEX_LIMIT || (hi / dp).abs() > LATTICE_INDEX_LIMIT {
        return None;
    }
    let mut a = (lo / dp - 0.5).ceil() as i64;
    while lattice_coord(a - 1, dp) >= lo {
        a -= 1;
    }
    while lattice_coord(a, dp) < lo {
        a += 1;
    }
    let mut b = (hi / dp - 0.5).floor() as i64;
    while lattice_coord(b + 1, dp) <= hi {
        b += 1;
    }
    while lattice_coord(b, dp) > hi {
        b -= 1;
    }
    (a <= b).then_some((a, b))
}

/// A terrain or wall of the scene, with its contact condition.
#[derive(Clone, Debug)]
pub struct Boundary<const D: usize> {
    pub name: String,
    pub contact: ContactSpec,
    pub surface: Surface,
}

/// Compiled boundary surface.
#[derive(Clone, Debug)]
pub enum Surface {
    /// 2D polyline, material to the left of the direction of travel.
    Polyline(Vec<[f64; 2]>),
    /// 3D heightfield, material above.
    Heightfield(Heightfield),
    /// Box container, material inside; `open_top` leaves the top face open.
    Container {
        min: Vec<f64>,
        max: Vec<f64>,
        open_top: bool,
    },
}

/// The first heightfield among the boundaries (the terrain a layer body may sit on).
pub fn first_heightfield<const D: usize>(boundaries: &[Boundary<D>]) -> Option<&Heightfield> {
    boundaries.iter().find_map(|b| match &b.surface {
        Surface::Heightfield(h) => Some(h),
        _ => None,
    })
}

/// A geometry input that cannot be compiled: `path` is relative to the geometry's JSON
/// object (e.g. `heights[3]`), `message` says what was expected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct GeometryError {
    pub path: String,
    pub message: String,
}

impl GeometryError {
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            message: message.into(),
        }
    }
}

impl<const D: usize> Boundary<D> {
    /// Signed distance φ(x): positive on the material side, negative inside the wall.
    /// A surface of the wrong dimension for `D` (never produced by validation) is infinitely far.
    pub fn signed_distance(&self, x: &SVector<f64, D>) -> f64 {
        match &self.surface {
            // Cheaper than the full pair for boxes; same value.
            Surface::Container { min, max, open_top } if min.len() == D && max.len() == D => {
                container_sd::<D>(min, max, *open_top, x).0
            }
            _ => self.distance_and_normal(x).0,
        }
    }

    /// `Some((φ(x), n(x)))` when `x` is behind the surface (φ < 0), else `None`: the same
    /// values as [`Boundary::distance_and_normal`], for the many queries (points near a
    /// wall, each step) that only act behind it. A heightfield's sign is the side of the
    /// height at (x, y) (see [`Heightfield::signed_distance_and_normal`]), so a point above
    /// it costs one bilinear height instead of the closest-point search.
    pub fn behind(&self, x: &SVector<f64, D>) -> Option<(f64, SVector<f64, D>)> {
        if let Surface::Heightfield(hf) = &self.surface {
            if D == 3 && hf.nx >= 2 && hf.ny >= 2 && !hf.is_below([x[0], x[1], x[2]]) {
                return None;
            }
        }
        let (d, n) = self.distance_and_normal(x);
        (d < 0.0).then_some((d, n))
    }

    /// `(φ(x), n(x))` with `n` a unit vector pointing toward the material side.
    pub fn distance_and_normal(&self, x: &SVector<f64, D>) -> (f64, SVector<f64, D>) {
        let far = (f64::INFINITY, SVector::<f64, D>::zeros());
        match &self.surface {
            Surface::Polyline(points) => {
                if D != 2 || points.len() < 2 {
                    return far;
                }
                let (d, n) = polyline_sd(points, [x[0], x[1]]);
                let mut out = SVector::<f64, D>::zeros();
                out[0] = n[0];
                out[1] = n[1];
                (d, out)
            }
            Surface::Heightfield(hf) => {
                if D != 3 || hf.nx < 2 || hf.ny < 2 {
                    return far;
                }
                let (d, n) = hf.signed_distance_and_normal([x[0], x[1], x[2]]);
                let mut out = SVector::<f64, D>::zeros();
                out[0] = n[0];
                out[1] = n[1];
                out[2] = n[2];
                (d, out)
            }
            Surface::Container { min, max, open_top } => {
                if min.len() != D || max.len() != D {
                    return far;
                }
                let (d, n) = container_sd::<D>(min, max, *open_top, x);
                (d, n)
            }
        }
    }

    /// `φ(x) < 0`, with a cheap exact test for heightfields (`z < h(x, y)`) and boxes.
    pub fn is_inside_wall(&self, x: &SVector<f64, D>) -> bool {
        match &self.surface {
            Surface::Heightfield(hf) if D == 3 && hf.nx >= 2 && hf.ny >= 2 => {
                x[2] < hf.height(x[0], x[1])
            }
            _ => self.signed_distance(x) < 0.0,
        }
    }
}

/// Container signed distance and inward normal (see the module doc for ties and corners).
fn container_sd<const D: usize>(
    min: &[f64],
    max: &[f64],
    open_top: bool,
    x: &SVector<f64, D>,
) -> (f64, SVector<f64, D>) {
    let top = D - 1;
    let hi = |k: usize| {
        if open_top && k == top {
            f64::INFINITY
        } else {
            max[k]
        }
    };
    let inside = (0..D).all(|k| x[k] >= min[k] && x[k] <= hi(k));
    if inside {
        let mut best = f64::INFINITY;
        let mut normal = SVector::<f64, D>::zeros();
        for k in 0..D {
            let d_lo = x[k] - min[k];
            if d_lo < best {
                best = d_lo;
                normal = SVector::zeros();
                normal[k] = 1.0;
            }
            let d_hi = hi(k) - x[k];
            if d_hi < best {
                best = d_hi;
                normal = SVector::zeros();
                normal[k] = -1.0;
            }
        }
        if best == 0.0 {
            // On one or more faces: sum the normals of every face the point lies on.
            let mut sum = SVector::<f64, D>::zeros();
            for k in 0..D {
                if x[k] == min[k] {
                    sum[k] += 1.0;
                }
                if x[k] == hi(k) {
                    sum[k] -= 1.0;
                }
            }
            let len = sum.norm();
            if len > 0.0 {
                normal = sum / len;
            }
        }
        (best, normal)
    } else {
        let mut e = SVector::<f64, D>::zeros();
        for k in 0..D {
            if x[k] < min[k] {
                e[k] = x[k] - min[k];
            } else if x[k] > hi(k) {
                e[k] = x[k] - hi(k);
            }
        }
        let d = e.norm();
        (-d, -e / d)
    }
}

/// Polyline signed distance and normal in 2D (see the module doc).
fn polyline_sd(points: &[[f64; 2]], p: [f64; 2]) -> (f64, [f64; 2]) {
    let nseg = points.len() - 1;
    let unit_normal = |s: usize| -> Option<[f64; 2]> {
        let a = points[s];
        let b = points[s + 1];
        let t = [b[0] - a[0], b[1] - a[1]];
        let len = (t[0] * t[0] + t[1] * t[1]).sqrt();
        (len > 0.0).then(|| [-t[1] / len, t[0] / len])
    };
    // Nearest segment (first one wins ties), its clamped parameter.
    let mut best_d2 = f64::INFINITY;
    let mut best_s = usize::MAX;
    let mut best_t = 0.0;
    for s in 0..nseg {
        let a = points[s];
        let b = points[s + 1];
        let t = [b[0] - a[0], b[1] - a[1]];
        let l2 = t[0] * t[0] + t[1] * t[1];
        if l2 == 0.0 {
            continue;
        }
        let w = [p[0] - a[0], p[1] - a[1]];
        let mut u = (w[0] * t[0] + w[1] * t[1]) / l2;
        // The first and last segments extend to infinity (open polyline extended).
        if s > 0 {
            u = u.max(0.0);
        }
        if s + 1 < nseg {
            u = u.min(1.0);
        }
        let q = if u == 0.0 {
            a
        } else if u == 1.0 {
            b
        } else {
            [a[0] + u * t[0], a[1] + u * t[1]]
        };
        let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
        if d2 < best_d2 {
            best_d2 = d2;
            best_s = s;
            best_t = u;
        }
    }
    if best_s == usize::MAX {
        return (f64::INFINITY, [0.0, 0.0]);
    }
    let s = best_s;
    let n_s = unit_normal(s).unwrap_or([0.0, 0.0]);
    // Nearest point at an interior vertex?
    let vertex = if best_t == 0.0 && s > 0 {
        Some(s)
    } else if best_t == 1.0 && s + 1 < nseg {
        Some(s + 1)
    } else {
        None
    };
    match vertex {
        None => {
            // Interior of a segment (or of an end ray): signed projection on its normal.
            let a = points[s];
            let d = (p[0] - a[0]) * n_s[0] + (p[1] - a[1]) * n_s[1];
            (d, n_s)
        }
        Some(v) => {
            // Pseudo-normal: sum of the unit normals of the (non-degenerate) segments at v,
            // searching past zero-length segments.
            let before = (0..v).rev().find_map(unit_normal);
            let after = (v..nseg).find_map(unit_normal);
            let mut pn = [0.0, 0.0];
            for n in [before, after].into_iter().flatten() {
                pn[0] += n[0];
                pn[1] += n[1];
            }
            let len = (pn[0] * pn[0] + pn[1] * pn[1]).sqrt();
            let pn = if len > 0.0 {
                [pn[0] / len, pn[1] / len]
            } else {
                n_s
            };
            let q = points[v];
            let w = [p[0] - q[0], p[1] - q[1]];
            let dist = best_d2.sqrt();
            if dist == 0.0 {
                return (0.0, pn);
            }
            let sign = if w[0] * pn[0] + w[1] * pn[1] >= 0.0 {
                1.0
            } else {
                -1.0
            };
            (sign * dist, [sign * w[0] / dist, sign * w[1] / dist])
        }
    }
}

/// Regular heightfield z(x, y): `z[j * nx + i]` at (x0 + i·spacing, y0 + j·spacing).
#[derive(Clone, Debug, PartialEq)]
pub struct Heightfield {
    pub origin: [f64; 2],
    pub spacing: f64,
    pub nx: usize,
    pub ny: usize,
    pub z: Vec<f64>,
}

impl Heightfield {
    /// Compile a scene heightfield, checking that it is rectangular, at least 2×2, with a
    /// finite positive spacing and finite heights. `heights[j][i]` is at (x0 + i·dx, y0 + j·dy).
    pub fn from_spec(spec: &HeightfieldSpec) -> Result<Self, GeometryError> {
        if !(spec.spacing.is_finite() && spec.spacing > 0.0) {
            return Err(GeometryError::new(
                "spacing",
                format!("must be a finite number > 0, got {}", spec.spacing),
            ));
        }
        if !(spec.origin[0].is_finite() && spec.origin[1].is_finite()) {
            return Err(GeometryError::new("origin", "must be finite"));
        }
        let ny = spec.heights.len();
        if ny < 2 {
            return Err(GeometryError::new(
                "heights",
                format!("needs at least 2 rows (a 2×2 grid), got {ny}"),
            ));
        }
        let nx = spec.heights[0].len();
        if nx < 2 {
            return Err(GeometryError::new(
                "heights[0]",
                format!("needs at least 2 values (a 2×2 grid), got {nx}"),
            ));
        }
        let mut z = Vec::with_capacity(nx * ny);
        for (j, row) in spec.heights.iter().enumerate() {
            if row.len() != nx {
                return Err(GeometryError::new(
                    format!("heights[{j}]"),
                    format!(
                        "has {} values, expected {nx} like heights[0] (rectangular grid)",
                        row.len()
                    ),
                ));
            }
            for (i, &h) in row.iter().enumerate() {
                if !h.is_finite() {
                    return Err(GeometryError::new(
                        format!("heights[{j}][{i}]"),
                        format!("must be finite, got {h}"),
                    ));
                }
            }
            z.extend_from_slice(row);
        }
        Ok(Self {
            origin: spec.origin,
            spacing: spec.spacing,
            nx,
            ny,
            z,
        })
    }

    /// Largest x and y of the grid.
    pub fn max_xy(&self) -> [f64; 2] {
        [
            self.origin[0] + (self.nx - 1) as f64 * self.spacing,
            self.origin[1] + (self.ny - 1) as f64 * self.spacing,
        ]
    }

    #[inline]
    fn at(&self, i: usize, j: usize) -> f64 {
        self.z[j * self.nx + i]
    }

    /// Cell index and local coordinate in [0, 1] along one axis (clamped to the grid; a
    /// point on an interior grid line belongs to the cell above it).
    #[inline]
    fn locate(x: f64, x0: f64, s: f64, n: usize) -> (usize, f64) {
        let t = ((x - x0) / s).clamp(0.0, (n - 1) as f64);
        let i = (t.floor() as usize).min(n - 2);
        (i, t - i as f64)
    }

    /// Bilinear height h(x, y); outside the footprint, the height at the clamped point.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let (i, u) = Self::locate(x, self.origin[0], self.spacing, self.nx);
        let (j, v) = Self::locate(y, self.origin[1], self.spacing, self.ny);
        let z00 = self.at(i, j);
        let z10 = self.at(i + 1, j);
        let z01 = self.at(i, j + 1);
        let z11 = self.at(i + 1, j + 1);
        z00 * (1.0 - u) * (1.0 - v) + z10 * u * (1.0 - v) + z01 * (1.0 - u) * v + z11 * u * v
    }

    /// Gradient (∂h/∂x, ∂h/∂y) of the bilinear height (of the clamped extension outside the
    /// footprint, where the outward component is zero). On an interior grid line the cell above
    /// is used.
    pub fn gradient(&self, x: f64, y: f64) -> [f64; 2] {
        let s = self.spacing;
        let (i, u) = Self::locate(x, self.origin[0], s, self.nx);
        let (j, v) = Self::locate(y, self.origin[1], s, self.ny);
        let z00 = self.at(i, j);
        let z10 = self.at(i + 1, j);
        let z01 = self.at(i, j + 1);
        let z11 = self.at(i + 1, j + 1);
        let mut gx = ((z10 - z00) * (1.0 - v) + (z11 - z01) * v) / s;
        let mut gy = ((z01 - z00) * (1.0 - u) + (z11 - z10) * u) / s;
        let [xm, ym] = self.max_xy();
        if x < self.origin[0] || x > xm {
            gx = 0.0;
        }
        if y < self.origin[1] || y > ym {
            gy = 0.0;
        }
        [gx, gy]
    }

    /// Upward unit normal of the surface at (x, y): (−h_x, −h_y, 1)/√(1 + |∇h|²).
    pub fn normal(&self, x: f64, y: f64) -> [f64; 3] {
        let [gx, gy] = self.gradient(x, y);
        let l = (1.0 + gx * gx + gy * gy).sqrt();
        [-gx / l, -gy / l, 1.0 / l]
    }

    /// Smallest and largest height of cell (i, j) (a bilinear patch attains both at corners).
    #[inline]
    fn cell_range(&self, i: usize, j: usize) -> (f64, f64) {
        let c = [
            self.at(i, j),
            self.at(i + 1, j),
            self.at(i, j + 1),
            self.at(i + 1, j + 1),
        ];
        (
            c.iter().copied().fold(f64::INFINITY, f64::min),
            c.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }

    /// Lower bound of the squared distance from `p` to the patch of cell (i, j): the patch
    /// `z = z00 + bu·u + bv·v + c·u·v` lies between the parallel planes with offsets
    /// `min(0, c)` and `max(0, c)` (since `u v ∈ [0, 1]`), so the distance to that slab bounds
    /// the distance to the patch from below.
    #[inline]
    fn slab_bound2(&self, i: usize, j: usize, p: [f64; 3]) -> f64 {
        let s = self.spacing;
        let cx = self.origin[0] + i as f64 * s;
        let cy = self.origin[1] + j as f64 * s;
        let z00 = self.at(i, j);
        let bu = self.at(i + 1, j) - z00;
        let bv = self.at(i, j + 1) - z00;
        let c = self.at(i + 1, j + 1) - self.at(i + 1, j) - self.at(i, j + 1) + z00;
        let plane = z00 + bu * (p[0] - cx) / s + bv * (p[1] - cy) / s;
        let gap = (p[2] - plane - c.max(0.0))
            .max(plane + c.min(0.0) - p[2])
            .max(0.0);
        let g2 = (bu * bu + bv * bv) / (s * s);
        gap * gap / (1.0 + g2)
    }

    /// Squared distance from `p` to the bilinear patch of cell (i, j) and the closest point.
    fn patch_closest(&self, i: usize, j: usize, p: [f64; 3]) -> (f64, [f64; 3]) {
        let s = self.spacing;
        let cx = self.origin[0] + i as f64 * s;
        let cy = self.origin[1] + j as f64 * s;
        let z00 = self.at(i, j);
        let bu = self.at(i + 1, j) - z00;
        let bv = self.at(i, j + 1) - z00;
        let c = self.at(i + 1, j + 1) - self.at(i + 1, j) - self.at(i, j + 1) + z00;
        // Local coordinates relative to the cell's corner (i, j) and its height.
        let px = p[0] - cx;
        let py = p[1] - cy;
        let pz = p[2] - z00;
        // Planar patch: orthogonal projection when it falls inside the cell.
        if c == 0.0 {
            let n = [-bu / s, -bv / s, 1.0];
            let nn = n[0] * n[0] + n[1] * n[1] + 1.0;
            let k = (px * n[0] + py * n[1] + pz) / nn;
            let qx = px - k * n[0];
            let qy = py - k * n[1];
            let (u, v) = (qx / s, qy / s);
            if (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v) {
                let q = [cx + qx, cy + qy, z00 + pz - k];
                return (k * k * nn, q);
            }
        }
        // g(u) = min over v of |p − S(u, v)|², with S(u, v) = (u s, v s, bu u + (bv + c u) v)
        // linear in v at fixed u, so the inner minimum is a clamped projection.
        let eval = |u: f64| -> (f64, f64) {
            let tz = bv + c * u;
            let wz = pz - bu * u;
            let wx = px - u * s;
            let v = ((py * s + wz * tz) / (s * s + tz * tz)).clamp(0.0, 1.0);
            let dy = py - v * s;
            let dz = wz - v * tz;
            (wx * wx + dy * dy + dz * dz, v)
        };
        const SAMPLES: usize = 8;
        let mut best_k = 0;
        let mut best = f64::INFINITY;
        for k in 0..=SAMPLES {
            let g = eval(k as f64 / SAMPLES as f64).0;
            if g < best {
                best = g;
                best_k = k;
            }
        }
        // Refine from the best sample with a box-constrained Newton iteration on
        // f(u, v) = |S(u, v) − p|² (exact Hessian when positive definite, Gauss–Newton otherwise;
        // a coordinate on its bound with the gradient pushing outward is held fixed; steps are
        // halved until f decreases, so f never increases).
        let f = |u: f64, v: f64| -> f64 {
            let rx = u * s - px;
            let ry = v * s - py;
            let rz = bu * u + bv * v + c * u * v - pz;
            rx * rx + ry * ry + rz * rz
        };
        let u0 = best_k as f64 / SAMPLES as f64;
        let (mut u, mut v) = (u0, eval(u0).1);
        let mut g = f(u, v);
        let mut converged = false;
        for _ in 0..30 {
            let rx = u * s - px;
            let ry = v * s - py;
            let rz = bu * u + bv * v + c * u * v - pz;
            let a = bu + c * v;
            let b = bv + c * u;
            let gu = s * rx + a * rz;
            let gv = s * ry + b * rz;
            let huu = s * s + a * a;
            let hvv = s * s + b * b;
            let mut huv = a * b + rz * c;
            if huu * hvv - huv * huv <= 0.0 {
                huv = a * b;
            }
            let fix_u = (u <= 0.0 && gu > 0.0) || (u >= 1.0 && gu < 0.0);
            let fix_v = (v <= 0.0 && gv > 0.0) || (v >= 1.0 && gv < 0.0);
            let (du, dv) = match (fix_u, fix_v) {
                (true, true) => (0.0, 0.0),
                (true, false) => (0.0, -gv / hvv),
                (false, true) => (-gu / huu, 0.0),
                (false, false) => {
                    let det = huu * hvv - huv * huv;
                    (-(hvv * gu - huv * gv) / det, -(huu * gv - huv * gu) / det)
                }
            };
            let mut t = 1.0;
            let mut moved = false;
            for _ in 0..30 {
                let (un, vn) = ((u + t * du).clamp(0.0, 1.0), (v + t * dv).clamp(0.0, 1.0));
                let gn = f(un, vn);
                if gn <= g {
                    moved = (un - u).abs() + (vn - v).abs() > 0.0;
                    let small = (un - u).abs() < 1e-12 && (vn - v).abs() < 1e-12;
                    u = un;
                    v = vn;
                    g = gn;
                    converged = small;
                    break;
                }
                t *= 0.5;
            }
            if converged || !moved {
                converged = true;
                break;
            }
        }
        if !converged {
            // Fallback (never needed in the tests): golden section on g(u) around the sample.
            let mut lo = (best_k.saturating_sub(1)) as f64 / SAMPLES as f64;
            let mut hi = ((best_k + 1).min(SAMPLES)) as f64 / SAMPLES as f64;
            let r = 0.5 * (5f64.sqrt() - 1.0);
            while hi - lo > 1e-11 {
                let a = hi - r * (hi - lo);
                let b = lo + r * (hi - lo);
                if eval(a).0 < eval(b).0 {
                    hi = b;
                } else {
                    lo = a;
                }
            }
            let um = 0.5 * (lo + hi);
            let (gm, vm) = eval(um);
            if gm < g {
                (u, v, g) = (um, vm, gm);
            }
        }
        let q = [cx + u * s, cy + v * s, z00 + bu * u + (bv + c * u) * v];
        (g, q)
    }

    /// Whether `p` is strictly below the surface (its signed distance is negative): the test
    /// [`Heightfield::signed_distance_and_normal`] takes its sign from, at the footprint-clamped
    /// (x, y).
    #[inline]
    pub fn is_below(&self, p: [f64; 3]) -> bool {
        let [xm, ym] = self.max_xy();
        let px = p[0].clamp(self.origin[0], xm);
        let py = p[1].clamp(self.origin[1], ym);
        p[2] < self.height(px, py)
    }

    /// Exact signed distance to the bilinear surface and the unit normal toward the material
    /// (upper) side; see the module doc.
    pub fn signed_distance_and_normal(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let s = self.spacing;
        let [xm, ym] = self.max_xy();
        // Clamped extension outside the footprint.
        let px = p[0].clamp(self.origin[0], xm);
        let py = p[1].clamp(self.origin[1], ym);
        let pc = [px, py, p[2]];
        let h = self.height(px, py);
        if p[2] == h {
            return (0.0, self.normal(px, py));
        }
        let sign = if p[2] > h { 1.0 } else { -1.0 };
        let (ic, _) = Self::locate(px, self.origin[0], s, self.nx);
        let (jc, _) = Self::locate(py, self.origin[1], s, self.ny);
        let (mut best, mut q) = self.patch_closest(ic, jc, pc);
        // Rings of cells around (ic, jc): every cell of ring r is at least (r − 1)·s away
        // horizontally from pc, which lies in cell (ic, jc).
        let max_r = self.nx.max(self.ny);
        for r in 1..max_r {
            let lb = (r - 1) as f64 * s;
            if lb * lb >= best {
                break;
            }
            let i0 = ic as i64 - r as i64;
            let i1 = ic as i64 + r as i64;
            let j0 = jc as i64 - r as i64;
            let j1 = jc as i64 + r as i64;
            for j in j0..=j1 {
                if j < 0 || j > self.ny as i64 - 2 {
                    continue;
                }
                let on_edge_row = j == j0 || j == j1;
                let step = if on_edge_row { 1 } else { (i1 - i0) as usize };
                let mut i = i0;
                while i <= i1 {
                    if i >= 0 && i <= self.nx as i64 - 2 {
                        let (iu, ju) = (i as usize, j as usize);
                        // Lower bound: distance to the cell's bounding box.
                        let bx0 = self.origin[0] + iu as f64 * s;
                        let by0 = self.origin[1] + ju as f64 * s;
                        let (zmin, zmax) = self.cell_range(iu, ju);
                        let ex = (bx0 - pc[0]).max(pc[0] - bx0 - s).max(0.0);
                        let ey = (by0 - pc[1]).max(pc[1] - by0 - s).max(0.0);
                        let ez = (zmin - pc[2]).max(pc[2] - zmax).max(0.0);
                        if ex * ex + ey * ey + ez * ez < best && self.slab_bound2(iu, ju, pc) < best
                        {
                            let (d2, qq) = self.patch_closest(iu, ju, pc);
                            if d2 < best {
                                best = d2;
                                q = qq;
                            }
                        }
                    }
                    i += step as i64;
                }
            }
        }
        let dist = best.sqrt();
        let w = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
        let wl = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        // Tiny distances: the direction p − q is rounding noise; use the surface normal there.
        let n = if wl > 1e-9 * s && px == p[0] && py == p[1] {
            [sign * w[0] / wl, sign * w[1] / wl, sign * w[2] / wl]
        } else if wl > 1e-9 * s {
            let wc = [pc[0] - q[0], pc[1] - q[1], pc[2] - q[2]];
            let l = (wc[0] * wc[0] + wc[1] * wc[1] + wc[2] * wc[2]).sqrt();
            [sign * wc[0] / l, sign * wc[1] / l, sign * wc[2] / l]
        } else {
            self.normal(px, py)
        };
        (sign * dist, n)
    }
}

/// Fixed boundary particles for `boundary`: the lattice points `(i + 1/2)·dp` inside
/// `domain.expanded(layers·dp)` with `−layers·dp ≤ φ < 0` (inside the wall, within `layers`
/// spacings of its surface), in a deterministic order.
///
/// Only the band near the surface is visited: the index box is split recursively and a block
/// is skipped when `|φ(centre)|` shows (φ being 1-Lipschitz) that no point of the block can lie
/// in the band, so the cost scales with the band, not with the box.
pub fn boundary_particles<const D: usize>(
    boundary: &Boundary<D>,
    domain: &Aabb<D>,
    dp: f64,
    layers: usize,
) -> Vec<SVector<f64, D>> {
    let mut out = Vec::new();
    visit_boundary_particles(boundary, domain, dp, layers, &mut |x| {
        out.push(x);
        true
    });
    out
}

/// How many particles [`boundary_particles`] would give, without keeping them: `None` when
/// there are more than `cap` (counting stops there, so a 2000 km polyline or a million wall
/// layers cost at most `cap` distance evaluations, not the allocation).
pub fn count_boundary_particles<const D: usize>(
    boundary: &Boundary<D>,
    domain: &Aabb<D>,
    dp: f64,
    layers: usize,
    cap: usize,
) -> Option<usize> {
    let mut n = 0usize;
    let done = visit_boundary_particles(boundary, domain, dp, layers, &mut |_| {
        n += 1;
        n <= cap
    });
    done.then_some(n)
}

/// Visit the band's lattice points in order; `visit` returns `false` to stop. Returns whether
/// every point was visited.
fn visit_boundary_particles<const D: usize>(
    boundary: &Boundary<D>,
    domain: &Aabb<D>,
    dp: f64,
    layers: usize,
    visit: &mut dyn FnMut(SVector<f64, D>) -> bool,
) -> bool {
    if dp.is_nan() || dp <= 0.0 || layers == 0 {
        return true;
    }
    let band = layers as f64 * dp;
    let region = domain.expanded(band);
    let mut lo = [0i64; D];
    let mut hi = [0i64; D];
    for k in 0..D {
        match lattice_range(region.min[k], region.max[k], dp) {
            Some((a, b)) => {
                lo[k] = a;
                hi[k] = b;
            }
            None => return true,
        }
    }
    band_blocks(boundary, dp, band, lo, hi, visit)
}

/// The band's points in block `lo..=hi`; `false` when `visit` asked to stop.
fn band_blocks<const D: usize>(
    boundary: &Boundary<D>,
    dp: f64,
    band: f64,
    lo: [i64; D],
    hi: [i64; D],
    visit: &mut dyn FnMut(SVector<f64, D>) -> bool,
) -> bool {
    let mut count: u64 = 1;
    let mut centre = SVector::<f64, D>::zeros();
    let mut half_diag2 = 0.0;
    let mut widest = 0;
    for k in 0..D {
        let w = hi[k] - lo[k];
        count = count.saturating_mul(w as u64 + 1);
        centre[k] = ((lo[k] + hi[k]) as f64 * 0.5 + 0.5) * dp;
        half_diag2 += (0.5 * w as f64 * dp).powi(2);
        if w > hi[widest] - lo[widest] {
            widest = k;
        }
    }
    if count > 64 {
        // Safety margin for rounding in φ (φ is 1-Lipschitz up to ~1e-13·spacing).
        let hd = half_diag2.sqrt() * (1.0 + 1e-9) + 1e-9 * dp;
        let phi = boundary.signed_distance(&centre);
        if phi - hd > 0.0 || phi + hd < -band {
            return true;
        }
        let mid = lo[widest] + (hi[widest] - lo[widest]) / 2;
        let mut hi_a = hi;
        hi_a[widest] = mid;
        let mut lo_b = lo;
        lo_b[widest] = mid + 1;
        return band_blocks(boundary, dp, band, lo, hi_a, visit)
            && band_blocks(boundary, dp, band, lo_b, hi, visit);
    }
    // Small block: test every point (axis 0 fastest).
    let mut idx = lo;
    loop {
        let mut x = SVector::<f64, D>::zeros();
        for k in 0..D {
            x[k] = lattice_coord(idx[k], dp);
        }
        let phi = boundary.signed_distance(&x);
        if phi < 0.0 && phi >= -band && !visit(x) {
            return false;
        }
        let mut k = 0;
        loop {
            if k == D {
                return true;
            }
            if idx[k] < hi[k] {
                idx[k] += 1;
                break;
            }
            idx[k] = lo[k];
            k += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn lattice_range_is_inclusive_and_exact() {
        // [0, 1] at dp 0.01 holds (i + 1/2)·0.01 for i = 0..=99.
        assert_eq!(lattice_range(0.0, 1.0, 0.01), Some((0, 99)));
        // Bounds ON lattice points are included: 0.005 and 0.995.
        assert_eq!(lattice_range(0.005, 0.995, 0.01), Some((0, 99)));
        // Negative side: [−0.03, 0] holds −0.025, −0.015, −0.005 (i = −3..=−1).
        assert_eq!(lattice_range(-0.03, 0.0, 0.01), Some((-3, -1)));
        assert_eq!(lattice_range(0.001, 0.004, 0.01), None);
        assert_eq!(lattice_range(f64::NAN, 1.0, 0.01), None);
        assert_eq!(lattice_index(lattice_coord(-7, 0.3), 0.3), -7);
    }

    #[test]
    fn aabb_helpers() {
        let a = Aabb::new(Vector2::new(0.0, 1.0), Vector2::new(2.0, 3.0));
        let b = Aabb::new(Vector2::new(-1.0, 2.0), Vector2::new(1.0, 5.0));
        assert_eq!(a.extent(), Vector2::new(2.0, 2.0));
        assert_eq!(a.expanded(0.5).min, Vector2::new(-0.5, 0.5));
        let u = a.union(&b);
        assert_eq!(
            (u.min, u.max),
            (Vector2::new(-1.0, 1.0), Vector2::new(2.0, 5.0))
        );
        let pts = [
            Vector2::new(1.0, 1.0),
            Vector2::new(-2.0, 4.0),
            Vector2::new(0.0, -1.0),
        ];
        let f = Aabb::from_points(&pts).unwrap();
        assert_eq!(
            (f.min, f.max),
            (Vector2::new(-2.0, -1.0), Vector2::new(1.0, 4.0))
        );
        assert!(Aabb::<2>::from_points(&[]).is_none());
        assert!(a.contains(&Vector2::new(2.0, 3.0)) && !a.contains(&Vector2::new(2.1, 3.0)));
    }
}
