//! Cell-linked-list neighbour search, generic in the dimension `D`.
//!
//! Particles are binned into cubic cells of edge `cell_size` covering only the bounding box
//! of the particles (cells only where particles are). The bins are built by a parallel,
//! stable counting sort over the linear cell index (x fastest), which yields the
//! permutation `order` that sorts particles by cell. Queries return the caller's particle
//! indices; a caller that wants memory locality applies the order with
//! `ParticleStore::permute(list.order())` and then calls [`CellList::mark_permuted`], after
//! which indices are the permuted ones (the list keeps its own sorted copy of the positions,
//! so the caller may also reorder only every few rebuilds).
//!
//! A query with radius `r ≤ reach·cell_size` visits the (2·reach + 1)^D cells around the
//! point's cell. Because particles are sorted by linear cell index with x fastest, the cells
//! of one x-row are one contiguous index range: for reach 1, 3 ranges in 2D and 9 in 3D.
//! Cells of half the radius (reach 2) scan 25/36 of the area of cells of the radius in 2D
//! (≈ 2.0 instead of 2.9 candidates per neighbour). Every
//! `j` with `|x_i − x_j| < r` is returned, `i` itself included, in increasing index order
//! within each row and rows in a fixed order, so the output is deterministic and identical
//! for any number of threads.
//!
//! Cell storage. Dense over the particle bounding box (one `u32` start offset per cell)
//! when that box holds at most `max(8 N, 2^16)` cells, which is the usual case for SPH and
//! MPM scenes (particles fill their box with a density within a small factor of one per
//! cell); otherwise (a thin sheet of soil over a large terrain) the occupied cells are kept
//! as a sorted list of keys and a row is found by binary search, so memory stays O(N) in
//! every case. Both layouts give the same order and the same neighbours.
//!
//! Robustness on cell faces: cell coordinates are `floor((x − min)/cell_size·(1 − 1e-9))`,
//! i.e. the cells are a hair larger than `cell_size`. Then rounding of the division can
//! never put two points closer than `cell_size` into cells two apart (for fewer than ~10^6
//! cells per axis), and particles exactly at integer multiples of the cell size are found.

use nalgebra::SVector;
use rayon::prelude::*;

/// Shrink factor on `1/cell_size` (see the module docs: robustness on cell faces).
const CELL_SHRINK: f64 = 1.0 - 1e-9;

/// How occupied cells are looked up.
#[derive(Clone, Debug)]
enum Cells {
    /// `start[c]..start[c+1]` are the particles of linear cell `c` (box-dense).
    Dense { start: Vec<u32> },
    /// Sorted occupied keys and the first particle of each; `start` has one extra entry.
    Sparse { keys: Vec<u64>, start: Vec<u32> },
}

/// A cell list over a set of positions, sorted by cell.
#[derive(Clone, Debug)]
pub struct CellList<const D: usize> {
    min: SVector<f64, D>,
    inv_cell: f64,
    cell_size: f64,
    dims: [usize; D],
    cells: Cells,
    /// `order[k]` = original index of the particle at sorted index `k`.
    order: Vec<usize>,
    /// Positions in sorted order (contiguous per cell row, for the distance tests).
    sorted: Vec<SVector<f64, D>>,
    /// Whether `order` is the identity (the caller applied it: see [`CellList::mark_permuted`]).
    identity: bool,
}

impl<const D: usize> CellList<D> {
    /// Bin `positions` into cells of edge `cell_size` (> 0, finite). Positions must be finite.
    ///
    /// The returned list is expressed in *sorted* indices: apply [`CellList::order`] to
    /// every per-particle array (e.g. `store.permute(list.order())`) before querying.
    pub fn build(positions: &[SVector<f64, D>], cell_size: f64) -> Self {
        assert!(
            cell_size > 0.0 && cell_size.is_finite(),
            "cell size must be positive"
        );
        let n = positions.len();
        let (min, max) = bounding_box(positions);
        let inv_cell = CELL_SHRINK / cell_size;
        let mut dims = [1usize; D];
        let mut total: u128 = 1;
        for k in 0..D {
            dims[k] = (((max[k] - min[k]) * inv_cell).floor() as usize) + 1;
            total *= dims[k] as u128;
        }
        let mut list = Self {
            min,
            inv_cell,
            cell_size,
            dims,
            cells: Cells::Dense { start: Vec::new() },
            order: Vec::new(),
            sorted: Vec::new(),
            identity: false,
        };
        let keys: Vec<u64> = positions.par_iter().map(|x| list.key_of(x)).collect();
        let dense_limit = (8 * n as u128).max(1 << 16);
        if total <= dense_limit {
            let (order, start) = counting_sort(&keys, total as usize);
            list.order = order;
            list.cells = Cells::Dense { start };
        } else {
            // Stable parallel sort: ties keep the original index order (deterministic).
            let mut pairs: Vec<(u64, u32)> = keys
                .iter()
                .enumerate()
                .map(|(i, &k)| (k, i as u32))
                .collect();
            pairs.par_sort_unstable();
            let order: Vec<usize> = pairs.iter().map(|p| p.1 as usize).collect();
            let mut ukeys = Vec::new();
            let mut start = Vec::new();
            for (k, p) in pairs.iter().enumerate() {
                if ukeys.last() != Some(&p.0) {
                    ukeys.push(p.0);
                    start.push(k as u32);
                }
            }
            start.push(n as u32);
            list.order = order;
            list.cells = Cells::Sparse { keys: ukeys, start };
        }
        list.sorted = list.order.par_iter().map(|&i| positions[i]).collect();
        list
    }

    /// Declare that the caller has reordered its particles with [`CellList::order`]
    /// (e.g. `store.permute(list.order())`): from now on indices returned by queries are the
    /// new (sorted) indices.
    pub fn mark_permuted(&mut self) {
        self.order = (0..self.order.len()).collect();
        self.identity = true;
    }

    /// Permutation that sorts the particles by cell (`new[k] = old[order[k]]`).
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// Edge of the cells (the largest radius a query may use).
    pub fn cell_size(&self) -> f64 {
        self.cell_size
    }

    /// Number of cells of the bounding box per axis.
    pub fn dims(&self) -> [usize; D] {
        self.dims
    }

    /// Number of occupied cells.
    pub fn occupied_cells(&self) -> usize {
        match &self.cells {
            Cells::Dense { start } => start.windows(2).filter(|w| w[1] > w[0]).count(),
            Cells::Sparse { keys, .. } => keys.len(),
        }
    }

    /// Whether the dense (bounding-box indexed) layout is in use.
    pub fn is_dense(&self) -> bool {
        matches!(self.cells, Cells::Dense { .. })
    }

    fn coords_of(&self, x: &SVector<f64, D>) -> [usize; D] {
        let mut c = [0usize; D];
        for k in 0..D {
            let f = ((x[k] - self.min[k]) * self.inv_cell).floor();
            // Clamp: positions outside the built box (moved since the build) go to edge cells.
            c[k] = f.clamp(0.0, (self.dims[k] - 1) as f64) as usize;
        }
        c
    }

    fn linear(&self, c: &[usize; D]) -> u64 {
        let mut key = 0u64;
        for k in (0..D).rev() {
            key = key * self.dims[k] as u64 + c[k] as u64;
        }
        key
    }

    fn key_of(&self, x: &SVector<f64, D>) -> u64 {
        self.linear(&self.coords_of(x))
    }

    /// Sorted-index range of the particles in the cells `key_first..=key_last` of one row.
    fn row_range(&self, key_first: u64, key_last: u64) -> (usize, usize) {
        match &self.cells {
            Cells::Dense { start } => (
                start[key_first as usize] as usize,
                start[key_last as usize + 1] as usize,
            ),
            Cells::Sparse { keys, start } => {
                let a = keys.partition_point(|&k| k < key_first);
                let b = keys.partition_point(|&k| k <= key_last);
                (start[a] as usize, start[b] as usize)
            }
        }
    }

    /// Call `f(first, end)` for each of the (2 reach + 1)^(D−1) contiguous *sorted* index
    /// ranges that together hold every particle of the cells within `reach` cells of the cell
    /// of `x` (fixed lexicographic row order).
    pub fn for_each_candidate_range(
        &self,
        x: &SVector<f64, D>,
        reach: usize,
        mut f: impl FnMut(usize, usize),
    ) {
        let c = self.coords_of(x);
        let x_lo = c[0].saturating_sub(reach);
        let x_hi = (c[0] + reach).min(self.dims[0] - 1);
        let w = 2 * reach + 1;
        let rows = w.pow(D as u32 - 1);
        for r in 0..rows {
            let mut cc = c;
            let mut rr = r;
            let mut valid = true;
            for k in 1..D {
                let off = (rr % w) as isize - reach as isize;
                rr /= w;
                let v = c[k] as isize + off;
                if v < 0 || v >= self.dims[k] as isize {
                    valid = false;
                    break;
                }
                cc[k] = v as usize;
            }
            if !valid {
                continue;
            }
            cc[0] = x_lo;
            let k0 = self.linear(&cc);
            let k1 = k0 + (x_hi - x_lo) as u64;
            let (a, b) = self.row_range(k0, k1);
            if b > a {
                f(a, b);
            }
        }
    }

    /// Cells to scan on each side for a query radius.
    fn reach_for(&self, radius: f64) -> usize {
        // Exact multiples stay exact: radius = 2·cell gives reach 2 (see CELL_SHRINK).
        ((radius / self.cell_size) * (1.0 - 1e-12)).ceil().max(1.0) as usize
    }

    /// Append to `out` every particle `j` with `|x_j − x| < radius` (any radius; cost grows
    /// with radius/cell_size). Deterministic order (cell order, then index order).
    pub fn neighbours_of_point(&self, x: &SVector<f64, D>, radius: f64, out: &mut Vec<u32>) {
        let r2 = radius * radius;
        let reach = self.reach_for(radius);
        let pos = &self.sorted;
        self.for_each_candidate_range(x, reach, |a, b| {
            // Branch-free compaction into a stack buffer: write every candidate, advance only
            // for hits (no data-dependent branch), then append the hits.
            let mut buf = [0u32; 256];
            let mut lo = a;
            while lo < b {
                let hi = (lo + buf.len()).min(b);
                let mut k = 0;
                if self.identity {
                    for (j, p) in pos[lo..hi].iter().enumerate() {
                        buf[k] = (lo + j) as u32;
                        k += ((p - x).norm_squared() < r2) as usize;
                    }
                } else {
                    for (j, p) in pos[lo..hi].iter().enumerate() {
                        buf[k] = self.order[lo + j] as u32;
                        k += ((p - x).norm_squared() < r2) as usize;
                    }
                }
                out.extend_from_slice(&buf[..k]);
                lo = hi;
            }
        });
    }

    /// Neighbours (itself included) of every particle, by the particle's index, built in
    /// parallel over fixed-size chunks (layout independent of the thread count).
    pub fn neighbour_list(&self, radius: f64) -> NeighbourList {
        self.neighbour_list_with(radius, None)
    }

    /// As [`CellList::neighbour_list`] with one periodic direction: a particle within
    /// `radius` of either end of the period also gets the neighbours of its image one period
    /// away (the query point shifted by ±L; points outside the binned box are clamped to its
    /// edge cells, whose scan still holds every particle within `radius` of the image).
    /// Positions must lie in `[min, max)` along the axis ([`Periodic::wrap_position`]) and the
    /// period must be at least `2·radius`, so a pair is found once, through the direct or the
    /// image query; distances for such pairs come from [`Periodic::wrap_delta`].
    pub fn neighbour_list_periodic(&self, radius: f64, periodic: &Periodic) -> NeighbourList {
        assert!(
            periodic.len() >= 2.0 * radius,
            "period {} shorter than twice the search radius {radius}",
            periodic.len()
        );
        self.neighbour_list_with(radius, Some(periodic))
    }

    fn neighbour_list_with(&self, radius: f64, periodic: Option<&Periodic>) -> NeighbourList {
        let n = self.sorted.len();
        // Visit particles in sorted order (locality), store by caller index.
        let mut inverse = vec![0u32; n];
        for (k, &o) in self.order.iter().enumerate() {
            inverse[o] = k as u32;
        }
        let parts: Vec<NeighbourPart> = (0..n.div_ceil(NeighbourList::CHUNK))
            .into_par_iter()
            .map(|c| {
                let lo = c * NeighbourList::CHUNK;
                let hi = (lo + NeighbourList::CHUNK).min(n);
                let mut offsets = Vec::with_capacity(hi - lo + 1);
                let mut indices = Vec::with_capacity((hi - lo) * 32);
                offsets.push(0u32);
                for i in lo..hi {
                    let x = self.sorted[inverse[i] as usize];
                    self.neighbours_of_point(&x, radius, &mut indices);
                    if let Some(p) = periodic {
                        let a = p.axis;
                        if x[a] - p.min < radius {
                            let mut y = x;
                            y[a] += p.len();
                            self.neighbours_of_point(&y, radius, &mut indices);
                        }
                        if p.max - x[a] < radius {
                            let mut y = x;
                            y[a] -= p.len();
                            self.neighbours_of_point(&y, radius, &mut indices);
                        }
                    }
                    offsets.push(indices.len() as u32);
                }
                NeighbourPart { offsets, indices }
            })
            .collect();
        NeighbourList { parts, len: n }
    }
}

/// One periodic direction: along `axis` the space repeats with period `L = max − min`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Periodic {
    pub axis: usize,
    pub min: f64,
    pub max: f64,
}

impl Periodic {
    /// Period length L.
    #[inline]
    pub fn len(&self) -> f64 {
        self.max - self.min
    }

    /// Minimum-image separation: the axis component of `d` shifted by a multiple of L into
    /// `[−L/2, L/2]`.
    #[inline]
    pub fn wrap_delta<const D: usize>(&self, mut d: SVector<f64, D>) -> SVector<f64, D> {
        let l = self.len();
        d[self.axis] -= l * (d[self.axis] / l).round();
        d
    }

    /// The position moved by a multiple of L into `[min, max)` along the axis.
    #[inline]
    pub fn wrap_position<const D: usize>(&self, mut x: SVector<f64, D>) -> SVector<f64, D> {
        let a = self.axis;
        let mut v = self.min + (x[a] - self.min).rem_euclid(self.len());
        if v >= self.max {
            // rem_euclid of a tiny negative number rounds up to L.
            v = self.min;
        }
        x[a] = v;
        x
    }
}

/// One fixed-size chunk of a [`NeighbourList`] (CSR).
#[derive(Clone, Debug, Default)]
struct NeighbourPart {
    offsets: Vec<u32>,
    indices: Vec<u32>,
}

/// Neighbour indices of every particle, stored in chunks of [`NeighbourList::CHUNK`]
/// particles (chunk size fixed, so the layout does not depend on the thread count).
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    parts: Vec<NeighbourPart>,
    len: usize,
}

impl NeighbourList {
    /// Particles per chunk.
    pub const CHUNK: usize = 1024;

    /// Neighbours of particle `i` (itself included), in deterministic order.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        let p = &self.parts[i / Self::CHUNK];
        let l = i % Self::CHUNK;
        &p.indices[p.offsets[l] as usize..p.offsets[l + 1] as usize]
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Total number of stored (i, j) pairs, self pairs included.
    pub fn total_pairs(&self) -> usize {
        self.parts.iter().map(|p| p.indices.len()).sum()
    }

    /// Drop every pair `(i, j)` for which `keep(i, j)` is false, in place, keeping the order of
    /// the others (e.g. wall–wall pairs a method never evaluates).
    pub fn retain(&mut self, keep: impl Fn(usize, usize) -> bool + Sync) {
        self.parts.par_iter_mut().enumerate().for_each(|(c, p)| {
            let base = c * Self::CHUNK;
            let n = p.offsets.len().saturating_sub(1);
            let (mut w, mut start) = (0usize, 0usize);
            for l in 0..n {
                // offsets[l + 1] is still the old end of particle l; offsets[l] is rewritten.
                let end = p.offsets[l + 1] as usize;
                p.offsets[l] = w as u32;
                for k in start..end {
                    let j = p.indices[k];
                    if keep(base + l, j as usize) {
                        p.indices[w] = j;
                        w += 1;
                    }
                }
                start = end;
            }
            if n > 0 {
                p.offsets[n] = w as u32;
            }
            p.indices.truncate(w);
        });
    }

    /// The list as one count per particle and all indices in order (a checkpoint's form).
    pub fn to_flat(&self) -> (Vec<u32>, Vec<u32>) {
        let counts = (0..self.len).map(|i| self.of(i).len() as u32).collect();
        let indices = self
            .parts
            .iter()
            .flat_map(|p| p.indices.iter().copied())
            .collect();
        (counts, indices)
    }

    /// The list [`NeighbourList::to_flat`] gave, chunked as a build chunks it (so every
    /// `of(i)` is the same slice); an index beyond the particles is refused.
    pub fn from_flat(counts: &[u32], indices: &[u32]) -> Result<Self, String> {
        let len = counts.len();
        let total: u64 = counts.iter().map(|&c| c as u64).sum();
        if total != indices.len() as u64 {
            return Err(format!(
                "neighbour list: {total} pairs counted, {} stored",
                indices.len()
            ));
        }
        if let Some(j) = indices.iter().find(|&&j| j as usize >= len) {
            return Err(format!("neighbour list: index {j} of {len} particles"));
        }
        let mut parts = Vec::with_capacity(len.div_ceil(Self::CHUNK));
        let mut at = 0usize;
        for chunk in counts.chunks(Self::CHUNK) {
            let mut offsets = Vec::with_capacity(chunk.len() + 1);
            offsets.push(0u32);
            let mut end = 0u32;
            for &c in chunk {
                end += c;
                offsets.push(end);
            }
            let n = end as usize;
            parts.push(NeighbourPart {
                offsets,
                indices: indices[at..at + n].to_vec(),
            });
            at += n;
        }
        Ok(Self { parts, len })
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.parts
            .iter()
            .map(|p| 4 * (p.indices.capacity() + p.offsets.capacity()))
            .sum()
    }
}

fn bounding_box<const D: usize>(
    positions: &[SVector<f64, D>],
) -> (SVector<f64, D>, SVector<f64, D>) {
    if positions.is_empty() {
        return (SVector::zeros(), SVector::zeros());
    }
    positions
        .par_iter()
        .fold(
            || {
                (
                    SVector::repeat(f64::INFINITY),
                    SVector::repeat(f64::NEG_INFINITY),
                )
            },
            |(lo, hi): (SVector<f64, D>, SVector<f64, D>), x| (lo.inf(x), hi.sup(x)),
        )
        .reduce(
            || {
                (
                    SVector::repeat(f64::INFINITY),
                    SVector::repeat(f64::NEG_INFINITY),
                )
            },
            |a, b| (a.0.inf(&b.0), a.1.sup(&b.1)),
        )
}

/// Stable counting sort of `keys` (each `< ncells`): returns the sorting permutation and the
/// cell start offsets (`ncells + 1` entries). Parallel over contiguous chunks of particles;
/// a stable sort has a unique result, so the chunking (thread count) cannot change it.
fn counting_sort(keys: &[u64], ncells: usize) -> (Vec<usize>, Vec<u32>) {
    let n = keys.len();
    let nchunks = rayon::current_num_threads().min(n / 4096).max(1);
    let chunk = n.div_ceil(nchunks).max(1);
    // Per-chunk histograms.
    let mut hist: Vec<Vec<u32>> = keys
        .par_chunks(chunk)
        .map(|ks| {
            let mut h = vec![0u32; ncells];
            for &k in ks {
                h[k as usize] += 1;
            }
            h
        })
        .collect();
    // Exclusive prefix over (cell, chunk): chunk c of cell k starts after all chunks < c of k.
    let mut start = vec![0u32; ncells + 1];
    let mut acc = 0u32;
    for cell in 0..ncells {
        start[cell] = acc;
        for h in hist.iter_mut() {
            let c = h[cell];
            h[cell] = acc;
            acc += c;
        }
    }
    start[ncells] = acc;
    // Scatter: each chunk writes to disjoint slots; collect (slot, index) then place serially
    // would cost a second pass, so each chunk returns its slots and we fill in order.
    let slots: Vec<Vec<u32>> = keys
        .par_chunks(chunk)
        .zip(hist.par_iter_mut())
        .map(|(ks, h)| {
            ks.iter()
                .map(|&k| {
                    let s = h[k as usize];
                    h[k as usize] += 1;
                    s
                })
                .collect()
        })
        .collect();
    let mut order = vec![0usize; n];
    for (c, sl) in slots.iter().enumerate() {
        for (l, &s) in sl.iter().enumerate() {
            order[s as usize] = c * chunk + l;
        }
    }
    (order, start)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers (xorshift) so the tests need no extra crate.
    fn rng(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    fn brute<const D: usize>(p: &[SVector<f64, D>], i: usize, r: f64) -> Vec<u32> {
        let mut v: Vec<u32> = (0..p.len())
            .filter(|&j| (p[j] - p[i]).norm() < r)
            .map(|j| j as u32)
            .collect();
        v.sort();
        v
    }

    #[test]
    fn flat_round_trip_gives_every_list_back_for_several_sizes() {
        // Sizes below, at and across the 1024-particle chunk boundary.
        for n in [0usize, 1, 1023, 1024, 1025, 2500] {
            let mut seed = 11u64 + n as u64;
            let pts: Vec<SVector<f64, 2>> = (0..n)
                .map(|_| SVector::<f64, 2>::new(rng(&mut seed), rng(&mut seed)))
                .collect();
            let mut nl = CellList::build(&pts, 0.04).neighbour_list(0.04);
            nl.retain(|i, j| (i + 2 * j) % 3 != 0);
            let (counts, indices) = nl.to_flat();
            let back = NeighbourList::from_flat(&counts, &indices).unwrap();
            assert_eq!(back.len(), n);
            assert_eq!(back.total_pairs(), nl.total_pairs());
            for i in 0..n {
                assert_eq!(back.of(i), nl.of(i), "n = {n}, particle {i}");
            }
        }
        assert!(NeighbourList::from_flat(&[2], &[0]).is_err());
        assert!(NeighbourList::from_flat(&[1], &[5]).is_err());
    }

    #[test]
    fn retain_keeps_exactly_the_selected_pairs_in_order() {
        // 3000 points (three chunks of 1024) in a unit square; keep pairs with i + j even.
        let mut seed = 7u64;
        let pts: Vec<SVector<f64, 2>> = (0..3000)
            .map(|_| SVector::<f64, 2>::new(rng(&mut seed), rng(&mut seed)))
            .collect();
        let nl = CellList::build(&pts, 0.03).neighbour_list(0.03);
        let mut kept = nl.clone();
        kept.retain(|i, j| (i + j).is_multiple_of(2));
        let mut total = 0;
        for i in 0..pts.len() {
            let want: Vec<u32> = nl
                .of(i)
                .iter()
                .copied()
                .filter(|&j| (i + j as usize).is_multiple_of(2))
                .collect();
            assert_eq!(kept.of(i), &want[..], "particle {i}");
            total += want.len();
        }
        assert_eq!(kept.total_pairs(), total);
        assert!(total < nl.total_pairs());
    }

    /// Check both flows (caller keeps its order / caller permutes) against brute force.
    fn check<const D: usize>(pts: Vec<SVector<f64, D>>, cell: f64, radius: f64) -> usize {
        let list = CellList::build(&pts, cell);
        let nl = list.neighbour_list(radius);
        for i in 0..pts.len() {
            let mut got = nl.of(i).to_vec();
            got.sort();
            assert_eq!(got, brute(&pts, i, radius), "unpermuted particle {i}");
        }
        let mut list = list;
        let sorted: Vec<_> = list.order().iter().map(|&k| pts[k]).collect();
        list.mark_permuted();
        // Sorted by cell: keys must be non-decreasing.
        let keys: Vec<u64> = sorted.iter().map(|x| list.key_of(x)).collect();
        assert!(keys.windows(2).all(|w| w[0] <= w[1]), "not sorted by cell");
        let nl = list.neighbour_list(radius);
        let mut total = 0;
        for i in 0..sorted.len() {
            let mut got = nl.of(i).to_vec();
            got.sort();
            assert_eq!(got, brute(&sorted, i, radius), "particle {i}");
            total += got.len();
        }
        total
    }

    #[test]
    fn periodic_neighbours_match_brute_force_with_minimum_image() {
        // Brute force with the minimum-image distance over a period along x (2D) and y (3D);
        // points fill the period [0, 1) (wrapped), radius 0.15, cells of half the radius.
        let mut s = 0x2545F4914F6CDD1Du64;
        for (axis, d3) in [(0usize, false), (1usize, true)] {
            let per = Periodic {
                axis,
                min: 0.0,
                max: 1.0,
            };
            let pts2: Vec<SVector<f64, 3>> = (0..700)
                .map(|_| {
                    let z = if d3 { rng(&mut s) * 0.6 } else { 0.0 };
                    per.wrap_position(SVector::from([
                        rng(&mut s) * 1.2 - 0.1,
                        rng(&mut s) * 1.2 - 0.1,
                        z,
                    ]))
                })
                .collect();
            let r = 0.15;
            let list = CellList::build(&pts2, 0.5 * r);
            let nl = list.neighbour_list_periodic(r, &per);
            let mut wrapped_pairs = 0;
            for i in 0..pts2.len() {
                let mut got = nl.of(i).to_vec();
                got.sort();
                let want: Vec<u32> = (0..pts2.len())
                    .filter(|&j| per.wrap_delta(pts2[j] - pts2[i]).norm() < r)
                    .map(|j| j as u32)
                    .collect();
                assert_eq!(got, want, "particle {i}, axis {axis}");
                wrapped_pairs += want
                    .iter()
                    .filter(|&&j| (pts2[j as usize] - pts2[i]).norm() >= r)
                    .count();
            }
            // The test must exercise the images: many pairs are neighbours only across the ends.
            assert!(
                wrapped_pairs > 100,
                "only {wrapped_pairs} pairs across the period"
            );
        }
    }

    #[test]
    fn wrap_position_and_delta() {
        let per = Periodic {
            axis: 0,
            min: -1.0,
            max: 2.0,
        };
        let x = per.wrap_position(SVector::from([2.5, 7.0]));
        assert!((x[0] + 0.5).abs() < 1e-12 && x[1] == 7.0);
        assert_eq!(per.wrap_position(SVector::from([-1.0, 0.0]))[0], -1.0);
        assert!(per.wrap_position(SVector::from([-1e-18 - 1.0, 0.0]))[0] < 2.0);
        let d = per.wrap_delta(SVector::from([2.9, 0.3]));
        assert!((d[0] + 0.1).abs() < 1e-12 && d[1] == 0.3);
    }

    #[test]
    fn random_points_match_brute_force_2d_and_3d() {
        let mut s = 0x9E3779B97F4A7C15u64;
        let p2: Vec<SVector<f64, 2>> = (0..600)
            .map(|_| SVector::from([rng(&mut s) * 3.0 - 1.0, rng(&mut s) * 2.0]))
            .collect();
        assert!(check(p2, 0.2, 0.2) > 600);
        let p3: Vec<SVector<f64, 3>> = (0..700)
            .map(|_| SVector::from([rng(&mut s), rng(&mut s) * 1.5, rng(&mut s) - 2.0]))
            .collect();
        assert!(check(p3.clone(), 0.25, 0.2) > 700);
        // Cells of half the radius (reach 2) give the same sets.
        check(p3, 0.1, 0.2);
    }

    fn p2_again(cs: f64) -> Vec<SVector<f64, 2>> {
        (0..10)
            .flat_map(|i| (0..7).map(move |j| SVector::from([i as f64 * cs, j as f64 * cs])))
            .collect()
    }

    #[test]
    fn lattice_points_on_cell_faces_2d_and_3d() {
        // Positions at integer multiples of the cell size, radius = cell size: pairs at exactly
        // one spacing are NOT neighbours (strict <), diagonal ones not either; only self.
        let cs = 0.125; // exactly representable, so i·cs are exact multiples
        let p2: Vec<SVector<f64, 2>> = (0..10)
            .flat_map(|i| (0..7).map(move |j| SVector::from([i as f64 * cs, j as f64 * cs])))
            .collect();
        let n2 = p2.len();
        assert_eq!(check(p2.clone(), cs, cs), n2);
        // Radius slightly above the spacing but ≤ cell: the 4 axis neighbours are found.
        let cs2 = 0.125 * (1.0 + 1e-6);
        let total = check(p2, cs2, cs2);
        let interior_deg = 4 * 10 * 7 - 2 * 10 - 2 * 7; // edges counted from both ends
        assert_eq!(total, n2 + interior_deg);
        // Same lattice, cells of half the spacing (reach 2; points on every other face).
        assert_eq!(check(p2_again(cs), 0.5 * cs2, cs2), n2 + interior_deg);
        let p3: Vec<SVector<f64, 3>> = (0..5)
            .flat_map(|i| {
                (0..4).flat_map(move |j| {
                    (0..3)
                        .map(move |k| SVector::from([i as f64 * cs, j as f64 * cs, k as f64 * cs]))
                })
            })
            .collect();
        let n3 = p3.len();
        let total3 = check(p3, cs2, cs2);
        // Axis neighbour pairs in a 5×4×3 lattice: 4·4·3 + 5·3·3 + 5·4·2 = 48 + 45 + 40.
        assert_eq!(total3, n3 + 2 * (48 + 45 + 40));
    }

    #[test]
    fn sparse_layout_gives_the_same_neighbours() {
        // Two clusters far apart: the bounding box holds far more cells than 8 N.
        let mut s = 12345u64;
        let mut p: Vec<SVector<f64, 3>> = Vec::new();
        for c in 0..2 {
            let off = c as f64 * 500.0;
            for _ in 0..300 {
                p.push(SVector::from([
                    off + rng(&mut s),
                    off + rng(&mut s),
                    rng(&mut s),
                ]));
            }
        }
        let list = CellList::build(&p, 0.1);
        assert!(!list.is_dense());
        check(p, 0.1, 0.1);
    }

    #[test]
    fn same_result_on_one_and_two_threads() {
        let mut s = 777u64;
        let p: Vec<SVector<f64, 2>> = (0..20000)
            .map(|_| SVector::from([rng(&mut s) * 10.0, rng(&mut s) * 5.0]))
            .collect();
        let run = |t: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap();
            pool.install(|| {
                let l = CellList::build(&p, 0.04);
                let nl = l.neighbour_list(0.08);
                let flat: Vec<u32> = (0..p.len()).flat_map(|i| nl.of(i).to_vec()).collect();
                (l.order().to_vec(), flat)
            })
        };
        assert_eq!(run(1), run(2));
    }
}
