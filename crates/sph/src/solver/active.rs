//! Active wall particles (`numerics.sph.active_walls`, default on): the neighbour lists are
//! built for the moving particles and for the wall particles within reach of them only.
//!
//! Why it is exact. A wall particle sums over moving neighbours only (wall–wall pairs are
//! never kept, `neighbours.rs`), and a list holds the particles closer than the list radius
//! R = 2h(1 + skin) at the build, kept until the next build. A wall particle with no moving
//! particle within R at a build therefore has an empty list until the next one: its Adami
//! pressure is 0 (dry), its ghost velocity 0, its pass gives the wall defaults, and no moving
//! particle's list holds it. Not querying it gives every particle the same list, in the same
//! order, as the full build, so every sum of every stage is the same, bit for bit. In the 3D
//! terrain scenes 97 % of the particles are walls the material never comes near; their
//! queries (a scan of 125 cells each) were the bulk of a list build.
//!
//! Which walls are in reach is decided on cells, not by distances: cells of edge R/2 over the
//! moving particles' bounding box; a cell is *reached* when a moving particle's cell lies
//! within two cells of it along every axis (the occupied cells, dilated by two along each
//! axis in turn), and a wall particle is active when its cell is reached. Two points closer
//! than R are at most two cells apart along each axis, so every wall particle within R of a
//! moving particle is active (a superset: an active wall particle is fewer than three cells
//! from the material along each axis, less than 1.5·√D·R away). The lists are refreshed by the skin rule, so the set is too, at each build;
//! the skin is the margin that covers the motion between builds. With a periodic direction a
//! moving particle within R of an end also reaches through its image one period away (the
//! images the periodic list query adds).
//!
//! The same argument lets the per-step loops skip the idle (inactive) walls between builds
//! with the symplectic scheme (`Neighbours::idle_now`): every value a stage gives an idle
//! wall is the same at every stage of the interval, written once by the first `Pressure`
//! stage after the build.

use landslide_core::neighbour::{CellList, NeighbourList, Periodic};
use landslide_core::Phase;
use nalgebra::SVector;
use rayon::prelude::*;

/// Cells along each axis a reached cell may be from a moving particle's cell (cells of edge
/// R/2: two cells hold every point within R).
const REACH: usize = 2;

/// Most cells of the reach grid before its cells are made coarser (each doubling keeps the
/// set a superset of the walls within R): bounded memory for a thin sheet over a large area.
const MAX_CELLS: usize = 1 << 22;

/// How many wall particles had their lists built: at the last build, the least and most over
/// the builds, and the sum over steps (for the mean a step).
#[derive(Clone, Debug, Default)]
pub(super) struct ActiveCount {
    pub last: usize,
    pub min: usize,
    pub max: usize,
    /// Σ over the steps of the active wall particles the step used.
    pub step_sum: u64,
    pub steps: u64,
}

impl ActiveCount {
    /// A build with `n` active wall particles.
    pub fn built(&mut self, n: usize, first: bool) {
        self.last = n;
        if first {
            (self.min, self.max) = (n, n);
        } else {
            self.min = self.min.min(n);
            self.max = self.max.max(n);
        }
    }

    /// A step stepped with the last build's set.
    pub fn stepped(&mut self) {
        self.step_sum += self.last as u64;
        self.steps += 1;
    }

    /// `summary.json`: `method_report.facts.active_wall_particles`.
    pub fn facts(&self, walls: usize) -> serde_json::Value {
        let mean = if self.steps > 0 {
            self.step_sum as f64 / self.steps as f64
        } else {
            self.last as f64
        };
        serde_json::json!({
            "wall_particles": walls,
            "mean_per_step": mean,
            "min": self.min,
            "max": self.max,
            "last": self.last,
        })
    }
}

/// Which particles get a neighbour list: every moving particle, and every wall particle
/// whose cell is reached from a moving particle's (see the module docs).
pub(super) fn reached<const D: usize>(
    position: &[SVector<f64, D>],
    phase: &[Phase],
    radius: f64,
    periodic: Option<Periodic>,
) -> Vec<bool> {
    let mut seeds: Vec<SVector<f64, D>> = Vec::new();
    for (x, p) in position.iter().zip(phase) {
        if *p == Phase::Boundary {
            continue;
        }
        seeds.push(*x);
        if let Some(per) = periodic {
            // The images the periodic list query adds (`CellList::neighbour_list_periodic`).
            let a = per.axis;
            if x[a] - per.min < radius {
                let mut y = *x;
                y[a] += per.len();
                seeds.push(y);
            }
            if per.max - x[a] < radius {
                let mut y = *x;
                y[a] -= per.len();
                seeds.push(y);
            }
        }
    }
    if seeds.is_empty() {
        return phase.iter().map(|&p| p != Phase::Boundary).collect();
    }
    let grid = ReachGrid::new(&seeds, radius);
    position
        .par_iter()
        .zip(phase.par_iter())
        .with_min_len(4096)
        .map(|(x, &p)| p != Phase::Boundary || grid.is_reached(x))
        .collect()
}

/// Dense grid over the seeds' bounding box widened by `REACH` cells, marking the cells
/// within `REACH` cells of a seed's cell along every axis.
struct ReachGrid<const D: usize> {
    origin: SVector<f64, D>,
    inv_cell: f64,
    dims: [usize; D],
    reached: Vec<bool>,
}

impl<const D: usize> ReachGrid<D> {
    fn new(seeds: &[SVector<f64, D>], radius: f64) -> Self {
        let (mut lo, mut hi) = (seeds[0], seeds[0]);
        for x in seeds {
            lo = lo.inf(x);
            hi = hi.sup(x);
        }
        // A hair above R/2, so that rounding can never put two points closer than R three
        // cells apart.
        let mut cell = radius / REACH as f64 * (1.0 + 1e-9);
        let dims = loop {
            let mut dims = [0usize; D];
            let mut total = 1usize;
            for k in 0..D {
                dims[k] = ((hi[k] - lo[k]) / cell).floor() as usize + 1 + 2 * REACH;
                total = total.saturating_mul(dims[k]);
            }
            if total <= MAX_CELLS {
                break dims;
            }
            cell *= 2.0;
        };
        let origin = lo - SVector::repeat(REACH as f64 * cell);
        let mut grid = Self {
            origin,
            inv_cell: 1.0 / cell,
            dims,
            reached: vec![false; dims.iter().product()],
        };
        for x in seeds {
            if let Some(c) = grid.linear(x) {
                grid.reached[c] = true;
            }
        }
        grid.dilate();
        grid
    }

    /// Linear index of the cell of `x` (x fastest), None outside the grid.
    fn linear(&self, x: &SVector<f64, D>) -> Option<usize> {
        let mut key = 0usize;
        for k in (0..D).rev() {
            let c = ((x[k] - self.origin[k]) * self.inv_cell).floor();
            if !(c >= 0.0 && c < self.dims[k] as f64) {
                return None;
            }
            key = key * self.dims[k] + c as usize;
        }
        Some(key)
    }

    fn is_reached(&self, x: &SVector<f64, D>) -> bool {
        self.linear(x).is_some_and(|c| self.reached[c])
    }

    /// Widen the marked cells by `REACH` cells along each axis in turn (a box dilation).
    fn dilate(&mut self) {
        let mut stride = 1usize;
        for k in 0..D {
            let n = self.dims[k];
            let src = self.reached.clone();
            for (c, out) in self.reached.iter_mut().enumerate() {
                if *out {
                    continue;
                }
                let at = (c / stride) % n;
                let (a, b) = (at.saturating_sub(REACH), (at + REACH).min(n - 1));
                let base = c - at * stride;
                *out = (a..=b).any(|m| src[base + m * stride]);
            }
            stride *= n;
        }
    }
}

/// Neighbour lists of the particles of `mask` (the others get an empty one), each as the full
/// build gives it (`CellList::neighbour_list[_periodic]`, same query, same order) with the
/// wall–wall pairs left out.
pub(super) fn masked_lists<const D: usize>(
    cl: &CellList<D>,
    position: &[SVector<f64, D>],
    phase: &[Phase],
    mask: &[bool],
    radius: f64,
    periodic: Option<Periodic>,
) -> NeighbourList {
    let n = position.len();
    let chunk = NeighbourList::CHUNK;
    let parts: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(chunk))
        .into_par_iter()
        .map(|c| {
            let (lo, hi) = (c * chunk, ((c + 1) * chunk).min(n));
            let mut counts = Vec::with_capacity(hi - lo);
            let mut indices = Vec::new();
            let mut found = Vec::new();
            for i in lo..hi {
                if !mask[i] {
                    counts.push(0);
                    continue;
                }
                found.clear();
                let x = position[i];
                cl.neighbours_of_point(&x, radius, &mut found);
                if let Some(p) = periodic {
                    // As `CellList::neighbour_list_periodic`: the image one period away of a
                    // particle within the radius of an end.
                    let a = p.axis;
                    if x[a] - p.min < radius {
                        let mut y = x;
                        y[a] += p.len();
                        cl.neighbours_of_point(&y, radius, &mut found);
                    }
                    if p.max - x[a] < radius {
                        let mut y = x;
                        y[a] -= p.len();
                        cl.neighbours_of_point(&y, radius, &mut found);
                    }
                }
                let start = indices.len();
                if phase[i] == Phase::Boundary {
                    indices.extend(
                        found
                            .iter()
                            .filter(|&&j| phase[j as usize] != Phase::Boundary),
                    );
                } else {
                    indices.extend_from_slice(&found);
                }
                counts.push((indices.len() - start) as u32);
            }
            (counts, indices)
        })
        .collect();
    let counts: Vec<u32> = parts.iter().flat_map(|p| p.0.iter().copied()).collect();
    let indices: Vec<u32> = parts.iter().flat_map(|p| p.1.iter().copied()).collect();
    NeighbourList::from_flat(&counts, &indices)
        .expect("lists of the store's own particles, one count each")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rng(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Every wall point within R of a moving point is active (the set is a superset), and a
    /// wall point farther than the cell bound (2 cells of R/2 along each axis plus one cell,
    /// i.e. at most 1.5·√D·R away) is not, over random clouds, radii and dimensions.
    fn check<const D: usize>(seed: u64, radius: f64, periodic: Option<Periodic>) {
        let mut s = seed;
        let mut pos = Vec::new();
        let mut phase = Vec::new();
        for k in 0..3000 {
            let x = SVector::<f64, D>::from_fn(|_, _| 10.0 * rng(&mut s));
            pos.push(x);
            phase.push(if k % 10 == 0 {
                Phase::Soil
            } else {
                Phase::Boundary
            });
        }
        let mask = reached(&pos, &phase, radius, periodic);
        let d = |a: &SVector<f64, D>, b: &SVector<f64, D>| match periodic {
            None => (a - b).norm(),
            Some(p) => p.wrap_delta(a - b).norm(),
        };
        let far = 1.5 * (D as f64).sqrt() * radius * (1.0 + 1e-6);
        for i in 0..pos.len() {
            if phase[i] != Phase::Boundary {
                assert!(mask[i], "moving particles always have a list");
                continue;
            }
            let nearest = (0..pos.len())
                .filter(|&j| phase[j] != Phase::Boundary)
                .map(|j| d(&pos[i], &pos[j]))
                .fold(f64::INFINITY, f64::min);
            if nearest < radius {
                assert!(mask[i], "wall {i} at {nearest} < R = {radius} inactive");
            }
            if periodic.is_none() && nearest > far {
                assert!(!mask[i], "wall {i} at {nearest} > {far} active");
            }
        }
    }

    #[test]
    fn every_wall_within_the_list_radius_is_active_2d_and_3d() {
        for (k, r) in [0.3, 0.7, 1.9].into_iter().enumerate() {
            check::<2>(11 + k as u64, r, None);
            check::<3>(23 + k as u64, r, None);
        }
        let p = Periodic {
            axis: 0,
            min: 0.0,
            max: 10.0,
        };
        check::<2>(5, 0.7, Some(p));
        check::<3>(7, 1.1, Some(p));
    }

    #[test]
    fn lists_match_the_full_build_without_wall_pairs() {
        // The full build with the wall–wall pairs removed (what `neighbours.rs` keeps) against
        // the masked build: equal lists, in the same order, for every particle.
        for (seed, radius) in [(3u64, 0.6), (9, 1.3)] {
            let mut s = seed;
            let pos: Vec<SVector<f64, 3>> = (0..4000)
                .map(|_| SVector::<f64, 3>::from_fn(|_, _| 8.0 * rng(&mut s)))
                .collect();
            // Water in a slab at one side of the box, walls everywhere.
            let phase: Vec<Phase> = (0..pos.len())
                .map(|k| {
                    if k % 3 == 0 && pos[k][0] < 2.5 {
                        Phase::Water
                    } else {
                        Phase::Boundary
                    }
                })
                .collect();
            let cl = CellList::build(&pos, 0.5 * radius);
            let order = cl.order().to_vec();
            let pos: Vec<_> = order.iter().map(|&i| pos[i]).collect();
            let phase: Vec<_> = order.iter().map(|&i| phase[i]).collect();
            let mut cl = cl;
            cl.mark_permuted();
            let mut full = cl.neighbour_list(radius);
            full.retain(|i, j| phase[i] != Phase::Boundary || phase[j] != Phase::Boundary);
            let mask = reached(&pos, &phase, radius, None);
            let part = masked_lists(&cl, &pos, &phase, &mask, radius, None);
            let active = mask.iter().filter(|&&m| m).count();
            assert!(active < pos.len(), "some walls must be out of reach");
            for i in 0..pos.len() {
                assert_eq!(full.of(i), part.of(i), "particle {i}");
            }
        }
    }
}
