//! Signed distance and normal of polylines, containers and heightfields, and the boundary
//! particle band. References are closed-form distances from elementary geometry (stated at
//! each check); tolerance 1e-12 m for closed forms unless stated otherwise.

use landslide_core::geometry::{boundary_particles, Aabb, Boundary, Heightfield, Surface};
use landslide_core::scene::{ContactSpec, HeightfieldSpec};
use nalgebra::{SVector, Vector2, Vector3};

const TOL: f64 = 1e-12;

fn boundary<const D: usize>(surface: Surface) -> Boundary<D> {
    Boundary {
        name: String::new(),
        contact: ContactSpec::NoSlip,
        surface,
    }
}

fn close<const D: usize>(a: &SVector<f64, D>, b: &SVector<f64, D>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

#[test]
fn polyline_floor_faces_vertices_and_ends() {
    // Floor from (0,0) to (1,0), then a 45° ramp up to (2,1): material above/left.
    let b = boundary::<2>(Surface::Polyline(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 1.0]]));
    // Above the flat part: φ = y, n = +y.
    let (d, n) = b.distance_and_normal(&Vector2::new(0.5, 0.3));
    assert!((d - 0.3).abs() < TOL && close(&n, &Vector2::new(0.0, 1.0), TOL));
    // Below: φ = −0.2 (inside the wall), normal still toward the material (+y).
    let (d, n) = b.distance_and_normal(&Vector2::new(0.5, -0.2));
    assert!((d + 0.2).abs() < TOL && close(&n, &Vector2::new(0.0, 1.0), TOL));
    // Exactly on a face and exactly on the interior vertex: φ = 0.
    assert_eq!(b.signed_distance(&Vector2::new(0.25, 0.0)), 0.0);
    let (d, n) = b.distance_and_normal(&Vector2::new(1.0, 0.0));
    assert_eq!(d, 0.0);
    // Pseudo-normal at the vertex: (0,1) + (−1,1)/√2, normalised.
    let pn = Vector2::new(
        -std::f64::consts::FRAC_1_SQRT_2,
        1.0 + std::f64::consts::FRAC_1_SQRT_2,
    )
    .normalize();
    assert!(close(&n, &pn, TOL));
    // Below the convex (wall-side) corner: nearest point is the vertex, φ = −|p − v|.
    let p = Vector2::new(1.3, -0.4);
    let (d, n) = b.distance_and_normal(&p);
    assert!((d + 0.5).abs() < TOL, "d = {d}");
    assert!(close(&n, &(Vector2::new(1.0, 0.0) - p).normalize(), TOL));
    // On the ramp's material side: distance to the line y = x − 1 is |x − y − 1|/√2.
    let p = Vector2::new(1.5, 0.9);
    assert!((b.signed_distance(&p) - 0.4 / 2f64.sqrt()).abs() < TOL);
    // Beyond the left end: the first segment extends as a line (y = 0): φ = y.
    assert!((b.signed_distance(&Vector2::new(-3.0, 0.7)) - 0.7).abs() < TOL);
    assert!((b.signed_distance(&Vector2::new(-3.0, -0.7)) + 0.7).abs() < TOL);
    // Beyond the right end: the ramp's supporting line y = x − 1 extends upward; (5, 3) is
    // below it (wall side), (5, 5) above it, both 1/√2 away.
    let p = Vector2::new(5.0, 3.0);
    assert!((b.signed_distance(&p) + 1.0 / 2f64.sqrt()).abs() < TOL);
    let p = Vector2::new(5.0, 5.0);
    assert!((b.signed_distance(&p) - 1.0 / 2f64.sqrt()).abs() < TOL);
}

#[test]
fn polyline_direction_sets_the_material_side() {
    // The same floor drawn right to left has its material BELOW.
    let b = boundary::<2>(Surface::Polyline(vec![[1.0, 0.0], [0.0, 0.0]]));
    let (d, n) = b.distance_and_normal(&Vector2::new(0.5, 0.3));
    assert!((d + 0.3).abs() < TOL && close(&n, &Vector2::new(0.0, -1.0), TOL));
}

#[test]
fn container_faces_corners_and_open_top() {
    let c = boundary::<2>(Surface::Container {
        min: vec![0.0, 0.0],
        max: vec![4.0, 3.0],
        open_top: false,
    });
    // Inside: distance to the nearest face.
    let (d, n) = c.distance_and_normal(&Vector2::new(0.5, 1.0));
    assert!((d - 0.5).abs() < TOL && close(&n, &Vector2::new(1.0, 0.0), TOL));
    let (d, n) = c.distance_and_normal(&Vector2::new(2.0, 2.9));
    assert!((d - 0.1).abs() < 1e-12 && close(&n, &Vector2::new(0.0, -1.0), TOL));
    // On a face: φ = 0, normal inward.
    let (d, n) = c.distance_and_normal(&Vector2::new(0.0, 1.0));
    assert_eq!(d, 0.0);
    assert_eq!(n, Vector2::new(1.0, 0.0));
    // On a corner: φ = 0, normal the diagonal (sum of the two face normals).
    let (d, n) = c.distance_and_normal(&Vector2::new(4.0, 0.0));
    assert_eq!(d, 0.0);
    assert!(close(&n, &Vector2::new(-1.0, 1.0).normalize(), TOL));
    // Outside a face: φ = −0.2; outside a corner: φ = −√(0.3² + 0.4²) = −0.5 toward the corner.
    assert!((c.signed_distance(&Vector2::new(-0.2, 1.0)) + 0.2).abs() < TOL);
    let (d, n) = c.distance_and_normal(&Vector2::new(-0.3, -0.4));
    assert!((d + 0.5).abs() < TOL && close(&n, &Vector2::new(0.6, 0.8), TOL));
    // Closed top: above the box is wall.
    assert!((c.signed_distance(&Vector2::new(2.0, 3.5)) + 0.5).abs() < TOL);
    // Open top: above the box is material, the side walls continue upward.
    let o = boundary::<2>(Surface::Container {
        min: vec![0.0, 0.0],
        max: vec![4.0, 3.0],
        open_top: true,
    });
    assert!((o.signed_distance(&Vector2::new(2.0, 3.5)) - 2.0).abs() < TOL);
    assert!((o.signed_distance(&Vector2::new(0.1, 10.0)) - 0.1).abs() < TOL);
    assert!((o.signed_distance(&Vector2::new(-0.1, 10.0)) + 0.1).abs() < TOL);
    // 3D corner of a box: φ = 0 and the normal is (1,1,1)/√3.
    let c3 = boundary::<3>(Surface::Container {
        min: vec![0.0; 3],
        max: vec![1.0; 3],
        open_top: false,
    });
    let (d, n) = c3.distance_and_normal(&Vector3::new(0.0, 0.0, 0.0));
    assert_eq!(d, 0.0);
    assert!(close(&n, &Vector3::new(1.0, 1.0, 1.0).normalize(), TOL));
}

fn plane_heightfield(a: f64, b: f64, c: f64, n: usize, s: f64) -> Heightfield {
    // z = a x + b y + c on an n × n grid of spacing s from the origin.
    let heights = (0..n)
        .map(|j| {
            (0..n)
                .map(|i| a * i as f64 * s + b * j as f64 * s + c)
                .collect()
        })
        .collect();
    Heightfield::from_spec(&HeightfieldSpec {
        origin: [0.0, 0.0],
        spacing: s,
        heights,
    })
    .unwrap()
}

#[test]
fn heightfield_plane_is_exact() {
    // A steep plane z = 1.5 x + 0.5 y: the exact distance is (z − h)/√(1 + 1.5² + 0.5²), which
    // is much smaller than the vertical offset (a vertical-distance method would be 87 % off).
    let hf = plane_heightfield(1.5, 0.5, 0.0, 11, 1.0);
    let b = boundary::<3>(Surface::Heightfield(hf.clone()));
    let k = (1.0f64 + 2.25 + 0.25).sqrt();
    let nref = Vector3::new(-1.5, -0.5, 1.0) / k;
    // The feet of the perpendiculars lie inside the grid, so the plane formula is exact;
    // tolerance 1e-9 m (golden-section search to |Δu| < 1e-11 inside a cell).
    for p in [
        Vector3::new(4.3, 5.1, 9.5),
        Vector3::new(5.0, 5.0, 5.0),
        Vector3::new(2.7, 6.2, 2.0),
    ] {
        let h = 1.5 * p[0] + 0.5 * p[1];
        let (d, n) = b.distance_and_normal(&p);
        assert!(
            (d - (p[2] - h) / k).abs() < 1e-9,
            "d = {d}, ref {}",
            (p[2] - h) / k
        );
        // The normal points to the material side (up the plane normal) on both sides.
        assert!(close(&n, &nref, 1e-9), "n = {n:?}");
    }
    // On the surface, including on a grid node (a cell corner): φ = 0, n = plane normal.
    for p in [Vector3::new(3.0, 4.0, 6.5), Vector3::new(3.25, 4.5, 7.125)] {
        let (d, n) = b.distance_and_normal(&p);
        assert_eq!(d, 0.0);
        assert!(close(&n, &nref, TOL));
    }
    let g = hf.gradient(3.3, 2.2);
    assert!((g[0] - 1.5).abs() < TOL && (g[1] - 0.5).abs() < TOL);
}

#[test]
fn heightfield_valley_uses_the_true_distance() {
    // V valley z = |x − 5| (cells of 1 m, kink on the grid line x = 5). Above the valley floor
    // at (5, y, 1): both faces are at distance 1/√2 (the vertical distance would be 1).
    let heights = (0..11)
        .map(|_| (0..11).map(|i| (i as f64 - 5.0).abs()).collect())
        .collect();
    let hf = Heightfield::from_spec(&HeightfieldSpec {
        origin: [0.0, 0.0],
        spacing: 1.0,
        heights,
    })
    .unwrap();
    let b = boundary::<3>(Surface::Heightfield(hf));
    let (d, n) = b.distance_and_normal(&Vector3::new(5.0, 4.0, 1.0));
    assert!(
        (d - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9,
        "d = {d}"
    );
    assert!((n.norm() - 1.0).abs() < 1e-12);
    // Below the valley's kink (wall side): the perpendicular feet on both faces fall on the
    // other side of the kink, so the nearest point is the kink line itself: φ = −0.5.
    assert!((b.signed_distance(&Vector3::new(5.0, 4.0, -0.5)) + 0.5).abs() < 1e-9);
}

#[test]
fn heightfield_ridge_uses_the_true_distance() {
    // Ridge z = 5 − |x − 5|. Above it at (5.2, 4, 6) the perpendicular foot on the right face
    // x + z = 10 would be at x = 4.6 (outside that face), so the nearest point is the ridge line
    // (5, y, 5): φ = √(0.2² + 1²) = 1.0198. A vertical distance corrected by the local slope
    // would give (6 − 4.8)/√2 = 0.8485 (17 % short).
    let heights = (0..11)
        .map(|_| (0..11).map(|i| 5.0 - (i as f64 - 5.0).abs()).collect())
        .collect();
    let hf = Heightfield::from_spec(&HeightfieldSpec {
        origin: [0.0, 0.0],
        spacing: 1.0,
        heights,
    })
    .unwrap();
    let b = boundary::<3>(Surface::Heightfield(hf));
    let p = Vector3::new(5.2, 4.0, 6.0);
    let (d, n) = b.distance_and_normal(&p);
    assert!((d - 1.04f64.sqrt()).abs() < 1e-9, "d = {d}");
    // Normal = (p − q)/|p − q| with q = (5, 4, 5).
    assert!(
        close(&n, &Vector3::new(0.2, 0.0, 1.0).normalize(), 1e-6),
        "n = {n:?}"
    );
}

#[test]
fn heightfield_bilinear_height_and_extension() {
    // One cell with corner heights 0, 1, 2, 4: h(u, v) = u + 2v + u v (bilinear formula).
    let hf = Heightfield::from_spec(&HeightfieldSpec {
        origin: [10.0, 20.0],
        spacing: 2.0,
        heights: vec![vec![0.0, 1.0], vec![2.0, 4.0]],
    })
    .unwrap();
    let (u, v) = (0.25, 0.5);
    assert!((hf.height(10.0 + 2.0 * u, 20.0 + 2.0 * v) - (u + 2.0 * v + u * v)).abs() < TOL);
    // Gradient: ∂h/∂x = (1 + v)/2, ∂h/∂y = (2 + u)/2 for spacing 2.
    let g = hf.gradient(10.5, 21.0);
    assert!((g[0] - 0.75).abs() < TOL && (g[1] - 1.125).abs() < TOL);
    // Outside the footprint the height is clamped.
    assert_eq!(hf.height(0.0, 0.0), 0.0);
    assert_eq!(hf.height(100.0, 100.0), 4.0);
    // Exact distance of a point above the twisted patch: check against brute force sampling of
    // the patch on a 2001² grid (reference within (Δ·s)² ≈ 1e-6 m).
    let b = boundary::<3>(Surface::Heightfield(hf.clone()));
    let p = Vector3::new(10.7, 20.9, 3.0);
    let mut best = f64::INFINITY;
    for a in 0..=2000 {
        for c in 0..=2000 {
            let (x, y) = (
                10.0 + 2.0 * a as f64 / 2000.0,
                20.0 + 2.0 * c as f64 / 2000.0,
            );
            let q = Vector3::new(x, y, hf.height(x, y));
            best = best.min((p - q).norm());
        }
    }
    let d = b.signed_distance(&p);
    assert!(
        d > 0.0 && d <= best + 1e-12 && best - d < 1e-5,
        "d = {d}, brute {best}"
    );
    // Rectangularity, size and finiteness are checked.
    let bad = |heights: Vec<Vec<f64>>| {
        Heightfield::from_spec(&HeightfieldSpec {
            origin: [0.0, 0.0],
            spacing: 1.0,
            heights,
        })
    };
    assert_eq!(bad(vec![vec![0.0, 1.0]]).unwrap_err().path, "heights");
    assert_eq!(
        bad(vec![vec![0.0, 1.0], vec![0.0]]).unwrap_err().path,
        "heights[1]"
    );
    assert_eq!(
        bad(vec![vec![0.0, 1.0], vec![0.0, f64::NAN]])
            .unwrap_err()
            .path,
        "heights[1][1]"
    );
}

#[test]
fn boundary_band_of_a_tank_and_a_polyline() {
    // 2D tank [0, 4] × [0, 3] (closed), dp 0.1, 3 layers, domain = the tank: the lattice points
    // of [−0.3, 4.3] × [−0.3, 3.3] (46 × 36) minus the interior (40 × 30) minus, at each corner,
    // the one point (−0.25, −0.25) whose distance √2·0.25 = 0.354 exceeds 3·dp.
    let tank = boundary::<2>(Surface::Container {
        min: vec![0.0, 0.0],
        max: vec![4.0, 3.0],
        open_top: false,
    });
    let domain = Aabb::new(Vector2::new(0.0, 0.0), Vector2::new(4.0, 3.0));
    let pts = boundary_particles(&tank, &domain, 0.1, 3);
    assert_eq!(pts.len(), 46 * 36 - 40 * 30 - 4);
    assert!(pts.iter().all(|p| {
        let d = tank.signed_distance(p);
        (-0.3..0.0).contains(&d)
    }));
    // Polyline floor y = 0 across x ∈ [0, 1] at dp 0.1 with 2 layers: x-lattice of
    // [−0.2, 1.2] has 14 points, y ∈ {−0.05, −0.15}: 28 points.
    let floor = boundary::<2>(Surface::Polyline(vec![[0.0, 0.0], [1.0, 0.0]]));
    let dom = Aabb::new(Vector2::new(0.0, 0.0), Vector2::new(1.0, 1.0));
    assert_eq!(boundary_particles(&floor, &dom, 0.1, 2).len(), 28);
}

#[test]
fn boundary_band_matches_brute_force_on_a_terrain() {
    // Sloping, curved terrain; the recursive band search must find exactly the points a full
    // scan finds (same φ, same lattice).
    let heights = (0..9)
        .map(|j| {
            (0..9)
                .map(|i| 0.4 * i as f64 + 0.05 * ((i * j) as f64).sin())
                .collect()
        })
        .collect();
    let hf = Heightfield::from_spec(&HeightfieldSpec {
        origin: [0.0, 0.0],
        spacing: 0.5,
        heights,
    })
    .unwrap();
    let b = boundary::<3>(Surface::Heightfield(hf));
    let domain = Aabb::new(Vector3::new(0.0, 0.0, -0.5), Vector3::new(4.0, 4.0, 2.0));
    let (dp, layers) = (0.1, 3);
    let mut fast = boundary_particles(&b, &domain, dp, layers);
    let band = layers as f64 * dp;
    let region = domain.expanded(band);
    let mut brute = Vec::new();
    for k in -9..=22 {
        for j in -4..=43 {
            for i in -4..=43 {
                let p = Vector3::new(
                    (i as f64 + 0.5) * dp,
                    (j as f64 + 0.5) * dp,
                    (k as f64 + 0.5) * dp,
                );
                let d = b.signed_distance(&p);
                if region.contains(&p) && (-band..0.0).contains(&d) {
                    brute.push(p);
                }
            }
        }
    }
    let key = |p: &Vector3<f64>| (p[2].to_bits(), p[1].to_bits(), p[0].to_bits());
    fast.sort_by_key(key);
    brute.sort_by_key(key);
    assert!(!brute.is_empty());
    assert_eq!(fast, brute);
}

#[test]
fn boundary_band_of_a_large_terrain_is_fast() {
    // 400 m × 400 m terrain at dp 7 m (brief's size): 41 × 41 nodes, spacing 10 m, 30° slope
    // with bumps; the whole band must take well under a second (measured below in the report).
    let heights = (0..41)
        .map(|j| {
            (0..41)
                .map(|i| 0.577 * 10.0 * i as f64 + 5.0 * ((i + 2 * j) as f64 * 0.3).sin())
                .collect()
        })
        .collect();
    let hf = Heightfield::from_spec(&HeightfieldSpec {
        origin: [0.0, 0.0],
        spacing: 10.0,
        heights,
    })
    .unwrap();
    let b = boundary::<3>(Surface::Heightfield(hf));
    let domain = Aabb::new(
        Vector3::new(0.0, 0.0, -10.0),
        Vector3::new(400.0, 400.0, 300.0),
    );
    let t = std::time::Instant::now();
    let pts = boundary_particles(&b, &domain, 7.0, 3);
    let secs = t.elapsed().as_secs_f64();
    // About 3 layers / cos(30°) per column over ~63² columns: 10⁴..2·10⁴ points.
    assert!(
        pts.len() > 8_000 && pts.len() < 30_000,
        "{} points",
        pts.len()
    );
    assert!(secs < 2.0, "{secs} s");
    eprintln!("terrain band: {} points in {secs:.3} s", pts.len());
}

/// Small deterministic generator (64-bit LCG, Knuth's constants) for reproducible samples.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn heightfield_distance_matches_brute_force_sampling() {
    // Random 4 × 4 node heights in [0, 1.5] on 1 m cells (slopes up to ~1.5, twisted cells).
    // Reference: the minimum distance to 301 × 301 samples per cell. Sampling only
    // overestimates the true distance t, by at most the offset of the nearest sample from the
    // true foot (≤ √2/2 · 1/300 m horizontally) times √(1 + slope²) ≤ 1.8: brute − t ≤ 4.3e-3 m.
    // Our value d is a realised distance, so d ≥ t; the test is d ≤ brute + 1e-9 (the global
    // search found the nearest cell) and brute − d ≤ 5e-3 m.
    let mut rng = Lcg(42);
    let heights: Vec<Vec<f64>> = (0..4)
        .map(|_| (0..4).map(|_| 1.5 * rng.next()).collect())
        .collect();
    let hf = Heightfield::from_spec(&HeightfieldSpec {
        origin: [0.0, 0.0],
        spacing: 1.0,
        heights,
    })
    .unwrap();
    let n = 300;
    let mut samples = Vec::new();
    for a in 0..=3 * n {
        for c in 0..=3 * n {
            let (x, y) = (a as f64 / n as f64, c as f64 / n as f64);
            samples.push(Vector3::new(x, y, hf.height(x, y)));
        }
    }
    let b = boundary::<3>(Surface::Heightfield(hf.clone()));
    for _ in 0..12 {
        let p = Vector3::new(
            0.2 + 2.6 * rng.next(),
            0.2 + 2.6 * rng.next(),
            -0.5 + 2.5 * rng.next(),
        );
        let brute = samples
            .iter()
            .map(|q| (p - q).norm())
            .fold(f64::INFINITY, f64::min);
        let (d, n) = b.distance_and_normal(&p);
        let sign = if p[2] >= hf.height(p[0], p[1]) {
            1.0
        } else {
            -1.0
        };
        assert_eq!(d.signum(), sign, "sign at {p:?}");
        assert!(
            d.abs() <= brute + 1e-9 && brute - d.abs() <= 5e-3,
            "d = {d}, brute {brute} at {p:?}"
        );
        assert!((n.norm() - 1.0).abs() < 1e-12);
        // Moving along the normal by a small step changes φ by that step (∇φ = n).
        let (d2, _) = b.distance_and_normal(&(p + n * 1e-4));
        assert!((d2 - d - 1e-4).abs() < 1e-6, "{d2} vs {d}");
    }
}

#[test]
fn polyline_sign_and_lipschitz_on_random_graphs() {
    // Random polylines drawn left to right (strictly increasing x) are graphs y = f(x) with the
    // material above: the sign must be sign(y − f(x)) with f extended linearly beyond the ends,
    // and φ must be 1-Lipschitz (|φ(p) − φ(q)| ≤ |p − q| + 1e-12).
    let mut rng = Lcg(7);
    for _ in 0..50 {
        let m = 2 + (rng.next() * 5.0) as usize;
        let mut x = 0.0;
        let pts: Vec<[f64; 2]> = (0..m)
            .map(|_| {
                x += 0.1 + rng.next();
                [x, 2.0 * rng.next() - 1.0]
            })
            .collect();
        let f = |x: f64| -> f64 {
            let s = (0..m - 1).find(|&s| x <= pts[s + 1][0]).unwrap_or(m - 2);
            let (a, b) = (pts[s], pts[s + 1]);
            a[1] + (x - a[0]) * (b[1] - a[1]) / (b[0] - a[0])
        };
        let b = boundary::<2>(Surface::Polyline(pts.clone()));
        let mut prev: Option<(Vector2<f64>, f64)> = None;
        for _ in 0..40 {
            let p = Vector2::new(-2.0 + (x + 4.0) * rng.next(), -3.0 + 6.0 * rng.next());
            let (d, n) = b.distance_and_normal(&p);
            let above = p[1] - f(p[0]);
            if above.abs() > 1e-9 {
                assert_eq!(d > 0.0, above > 0.0, "sign at {p:?}, d = {d}, pts {pts:?}");
            }
            assert!((n.norm() - 1.0).abs() < 1e-12);
            if let Some((q, dq)) = prev {
                assert!((d - dq).abs() <= (p - q).norm() + 1e-12);
            }
            prev = Some((p, d));
        }
    }
}

#[test]
fn behind_is_the_distance_where_negative_and_none_elsewhere() {
    // `Boundary::behind` must give exactly `distance_and_normal` where φ < 0 and None where
    // φ ≥ 0 (it answers the projection's question without the closest-point search above a
    // heightfield). Reference: `distance_and_normal` itself, compared bit for bit; cases:
    // three random terrains of 3–6 nodes a side (slopes up to 2), points inside and outside
    // the footprint, on the surface (φ = 0 exactly) and within 1e-9 m of it; a polyline and a
    // container for the generic path.
    let mut rng = Lcg(7);
    for n in [3usize, 4, 6] {
        let heights: Vec<Vec<f64>> = (0..n)
            .map(|_| (0..n).map(|_| 2.0 * rng.next()).collect())
            .collect();
        let hf = Heightfield::from_spec(&HeightfieldSpec {
            origin: [-1.0, 2.0],
            spacing: 1.0,
            heights,
        })
        .unwrap();
        let b = boundary::<3>(Surface::Heightfield(hf.clone()));
        let span = (n - 1) as f64;
        let (mut below, mut above) = (0, 0);
        for k in 0..400 {
            let (x, y) = (
                -2.0 + (span + 2.0) * rng.next(),
                1.0 + (span + 2.0) * rng.next(),
            );
            let (cx, cy) = (x.clamp(-1.0, -1.0 + span), y.clamp(2.0, 2.0 + span));
            let z = match k % 4 {
                0 => hf.height(cx, cy),
                1 => hf.height(cx, cy) - 1e-9,
                _ => -0.5 + 3.0 * rng.next(),
            };
            let p = Vector3::new(x, y, z);
            let (d, nrm) = b.distance_and_normal(&p);
            match b.behind(&p) {
                Some((db, nb)) => {
                    assert!(d < 0.0, "behind at φ = {d} ({p:?})");
                    assert_eq!((db, nb), (d, nrm));
                    below += 1;
                }
                None => {
                    assert!(d >= 0.0, "not behind at φ = {d} ({p:?})");
                    above += 1;
                }
            }
        }
        assert!(below > 50 && above > 50, "{below} below, {above} above");
    }
    let line = boundary::<2>(Surface::Polyline(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 1.0]]));
    assert_eq!(line.behind(&Vector2::new(0.5, 0.3)), None);
    assert_eq!(
        line.behind(&Vector2::new(0.5, -0.2)),
        Some(line.distance_and_normal(&Vector2::new(0.5, -0.2)))
    );
    let tank = boundary::<2>(Surface::Container {
        min: vec![0.0, 0.0],
        max: vec![1.0, 1.0],
        open_top: true,
    });
    assert_eq!(tank.behind(&Vector2::new(0.5, 0.5)), None);
    let out = Vector2::new(-0.1, 0.5);
    assert_eq!(tank.behind(&out), Some(tank.distance_and_normal(&out)));
}
