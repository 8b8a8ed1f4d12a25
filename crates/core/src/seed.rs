//! Seeding a validated scene into particles.
//!
//! All particles sit on the global lattice `(i + 1/2)·dp` (see [`crate::geometry`]).
//!
//! 1. Bodies, in file order: the lattice points of each shape ([`crate::shapes::fill_shape`]),
//!    skipping a point already taken by an earlier body and a point inside a wall
//!    (`φ < 0` for any boundary; a point exactly on a wall surface, `φ = 0`, is kept).
//! 2. The water fill: lattice points of `water.region ∩ domain` whose vertical coordinate
//!    (the last axis) is strictly below `water.level`, not taken by a body, and at least
//!    [`WATER_WALL_CLEARANCE`]·dp from every boundary (`φ ≥ dp/2`, with a 1e-9·dp rounding
//!    allowance). Half a spacing is what a body touching a wall face on the lattice has
//!    anyway, so water poured against a wall starts exactly like a body placed there, and
//!    against a sloping terrain no water particle starts closer than half a spacing to it
//!    (SPH boundary particles lie at `φ < 0`, so the gap to them is at least dp/2 as well).
//!
//! Each particle gets mass `ρ0·dp^D`, density `ρ0`, volume `dp^D`, its body's velocity (water:
//! at rest) and phase; ids are `0..n` in seeding order. No optional column is allocated: each
//! method allocates what its laws need. The result is deterministic (sequential, fixed order).

use crate::geometry::{first_heightfield, lattice_coord, lattice_index, lattice_range};
use crate::scene::{Scene, SceneError};
use crate::shapes::fill_shape;
use crate::store::{ParticleStore, Phase};
use nalgebra::SVector;

/// Minimum distance of a water-fill particle from every boundary, in units of dp.
pub const WATER_WALL_CLEARANCE: f64 = 0.5;

/// How many particles each part of the scene seeds.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SeedCounts {
    /// One entry per body, in file order.
    pub bodies: Vec<usize>,
    pub water: usize,
}

impl SeedCounts {
    pub fn total(&self) -> usize {
        self.bodies.iter().sum::<usize>() + self.water
    }
}

/// Who a seeded point belongs to.
#[derive(Clone, Copy)]
enum Owner {
    Body(usize),
    Water,
}

/// Seed the scene's bodies and water into a new particle store.
pub fn seed_particles<const D: usize>(scene: &Scene<D>) -> Result<ParticleStore<D>, SceneError> {
    let cell = scene.dp.powi(D as i32);
    let mut store = ParticleStore::<D>::new();
    let water_material = water_material_index(scene)?;
    seed_with(scene, |x, owner| {
        let (material, phase, velocity) = match owner {
            Owner::Body(b) => {
                let body = &scene.bodies[b];
                (body.material, body.phase, body.velocity)
            }
            Owner::Water => (water_material.unwrap_or(0), Phase::Water, SVector::zeros()),
        };
        let rho0 = scene
            .materials
            .get(material as usize)
            .map_or(f64::NAN, |m| m.density);
        store.push(x, velocity, rho0 * cell, rho0, material, phase);
    })?;
    Ok(store)
}

/// Run the seeding rules without building a store (validation uses it to reject a body or a
/// water fill that would seed nothing).
pub fn count_particles<const D: usize>(scene: &Scene<D>) -> Result<SeedCounts, SceneError> {
    water_material_index(scene)?;
    let mut counts = SeedCounts {
        bodies: vec![0; scene.bodies.len()],
        water: 0,
    };
    seed_with(scene, |_, owner| match owner {
        Owner::Body(b) => counts.bodies[b] += 1,
        Owner::Water => counts.water += 1,
    })?;
    Ok(counts)
}

fn water_material_index<const D: usize>(scene: &Scene<D>) -> Result<Option<u16>, SceneError> {
    let Some(w) = &scene.water else {
        return Ok(None);
    };
    scene
        .materials
        .iter()
        .position(|m| m.name == w.material)
        .map(|i| Some(i as u16))
        .ok_or_else(|| {
            SceneError::new(
                &scene.file_label,
                "water.material",
                format!("no material named \"{}\"", w.material),
            )
        })
}

/// Occupied lattice points: a bitmap over the bodies' index box when that box is small, a hash
/// set when it is mostly empty (two small bodies far apart would otherwise need a bitmap of
/// the whole box between them: 10⁶ m at dp 0.01 in 2D is gigabytes).
enum LatticeSet<const D: usize> {
    Dense {
        lo: [i64; D],
        dims: [usize; D],
        bits: Vec<u64>,
    },
    Sparse(std::collections::HashSet<[i64; D]>),
}

/// A bitmap is used while it takes at most this many bits per point that can be inserted
/// (64 bits: one u64 of bitmap per point, the size of a hashed entry).
const DENSE_BITS_PER_POINT: f64 = 64.0;

impl<const D: usize> LatticeSet<D> {
    /// A set for at most `points` points inside the index box `lo..=hi`.
    fn new(lo: [i64; D], hi: [i64; D], points: usize) -> Self {
        let dims: [usize; D] = std::array::from_fn(|k| (hi[k] - lo[k] + 1).max(0) as usize);
        let cells: f64 = dims.iter().map(|&d| d as f64).product();
        if cells <= DENSE_BITS_PER_POINT * points.max(1) as f64 {
            let n = cells as usize;
            LatticeSet::Dense {
                lo,
                dims,
                bits: vec![0; n.div_ceil(64)],
            }
        } else {
            LatticeSet::Sparse(std::collections::HashSet::with_capacity(points))
        }
    }

    fn slot(lo: &[i64; D], dims: &[usize; D], idx: &[i64; D]) -> Option<usize> {
        let mut flat = 0usize;
        for k in (0..D).rev() {
            let o = idx[k] - lo[k];
            if o < 0 || o as usize >= dims[k] {
                return None;
            }
            flat = flat * dims[k] + o as usize;
        }
        Some(flat)
    }

    /// Insert; `false` when it was already present (or lies outside a dense box).
    fn insert(&mut self, idx: &[i64; D]) -> bool {
        match self {
            LatticeSet::Dense { lo, dims, bits } => {
                let Some(f) = Self::slot(lo, dims, idx) else {
                    return false;
                };
                let (w, b) = (f / 64, 1u64 << (f % 64));
                let fresh = bits[w] & b == 0;
                bits[w] |= b;
                fresh
            }
            LatticeSet::Sparse(set) => set.insert(*idx),
        }
    }

    fn contains(&self, idx: &[i64; D]) -> bool {
        match self {
            LatticeSet::Dense { lo, dims, bits } => {
                Self::slot(lo, dims, idx).is_some_and(|f| bits[f / 64] & (1u64 << (f % 64)) != 0)
            }
            LatticeSet::Sparse(set) => set.contains(idx),
        }
    }
}

/// The seeding loop shared by [`seed_particles`] and [`count_particles`].
fn seed_with<const D: usize>(
    scene: &Scene<D>,
    mut emit: impl FnMut(SVector<f64, D>, Owner),
) -> Result<(), SceneError> {
    let dp = scene.dp;
    let err = |path: String, msg: String| SceneError::new(&scene.file_label, path, msg);
    let terrain = first_heightfield(&scene.boundaries);
    let key =
        |x: &SVector<f64, D>| -> [i64; D] { std::array::from_fn(|k| lattice_index(x[k], dp)) };

    let mut filled = Vec::with_capacity(scene.bodies.len());
    let mut lo = [i64::MAX; D];
    let mut hi = [i64::MIN; D];
    for (b, body) in scene.bodies.iter().enumerate() {
        let points = fill_shape::<D>(&body.shape, dp, terrain)
            .map_err(|m| err(format!("bodies[{b}].shape"), m))?;
        for x in &points {
            let idx = key(x);
            for k in 0..D {
                lo[k] = lo[k].min(idx[k]);
                hi[k] = hi[k].max(idx[k]);
            }
        }
        filled.push(points);
    }
    // Occupied lattice points, over the bodies' index box (water never lands outside it on a
    // body point); only needed when something is seeded after the first body.
    let track = scene.bodies.len() > 1 || scene.water.is_some();
    let points: usize = filled.iter().map(|p| p.len()).sum();
    let mut taken = if track && lo[0] <= hi[0] {
        LatticeSet::new(lo, hi, points)
    } else {
        LatticeSet::new([0; D], [-1; D], 0)
    };

    for (b, points) in filled.into_iter().enumerate() {
        let total = points.len();
        let mut seeded = 0usize;
        for x in points {
            if scene.boundaries.iter().any(|w| w.is_inside_wall(&x)) {
                continue;
            }
            if track && !taken.insert(&key(&x)) {
                continue;
            }
            emit(x, Owner::Body(b));
            seeded += 1;
        }
        if seeded == 0 {
            return Err(err(
                format!("bodies[{b}].shape"),
                format!(
                    "seeds no particles: all {total} lattice points are inside a wall or taken by \
                     an earlier body"
                ),
            ));
        }
    }
    if let Some(w) = &scene.water {
        let mut ranges = [(0i64, 0i64); D];
        let mut empty = false;
        for k in 0..D {
            let lo = w
                .region
                .min
                .get(k)
                .copied()
                .unwrap_or(f64::NAN)
                .max(scene.domain.min[k]);
            let mut hi = w
                .region
                .max
                .get(k)
                .copied()
                .unwrap_or(f64::NAN)
                .min(scene.domain.max[k]);
            if k == D - 1 {
                hi = hi.min(w.level);
            }
            match lattice_range(lo, hi, dp) {
                Some(r) => ranges[k] = r,
                None => empty = true,
            }
        }
        let clearance = WATER_WALL_CLEARANCE * dp - 1e-9 * dp;
        let mut seeded = 0usize;
        if !empty {
            let mut idx: [i64; D] = std::array::from_fn(|k| ranges[k].0);
            'outer: loop {
                let x = SVector::<f64, D>::from_fn(|k, _| lattice_coord(idx[k], dp));
                let below = x[D - 1] < w.level;
                if below
                    && !taken.contains(&idx)
                    && scene
                        .boundaries
                        .iter()
                        .all(|b| b.signed_distance(&x) >= clearance)
                {
                    emit(x, Owner::Water);
                    seeded += 1;
                }
                for k in 0..D {
                    if idx[k] < ranges[k].1 {
                        idx[k] += 1;
                        continue 'outer;
                    }
                    idx[k] = ranges[k].0;
                }
                break;
            }
        }
        if seeded == 0 {
            return Err(err(
                "water".to_string(),
                "seeds no particles: no lattice point below the level inside the region is clear \
                 of walls and bodies"
                    .to_string(),
            ));
        }
    }
    Ok(())
}
