//! A periodic direction of the MPM grid (`numerics.mpm.periodic`, the same field SPH reads as
//! `numerics.sph.periodic`): along `axis` the scene repeats with period `L = max − min`, a
//! whole number `N` of cells.
//!
//! The grid box always covers the whole period along the axis (plus the stencil padding), so
//! the nodes with global index `i` in `[first, first + N)` (positions in `[min, max)`) are the
//! *canonical* nodes and the padding rows on either side are *ghosts*, images of canonical
//! nodes `N` indices away. The transfers are unchanged (a point's stencil reads and writes
//! the ghost rows as if the grid went on); what makes the grid periodic is:
//! 1. fold after the P2G scatter (and after the MUSL remap scatter): every ghost's mass,
//!    momentum and force are added to its canonical image, and the sum is copied back, so a
//!    node and its image hold the same total (the stencils of the points near either end
//!    both contribute, as on a grid with wrapped node indices);
//! 2. sync before the gathers: each ghost is given its canonical node's state again, so the
//!    per-node stages (contact, damping) cannot leave an image with another velocity;
//! 3. wrap the points after the move: a point past `max` re-enters at `min` (and the reverse),
//!    and the potential energy of the jump, `m g·(x_before − x_after)`, is kept, so the
//!    driver's energy check follows the unwrapped motion
//!    (`Solver::potential_energy_offset_j`, as SPH).
//!
//! The volumetric smoothing's cells are wrapped the same way (a cell that straddles `min`
//! when `min` is not on a node is one cell). Why a whole number of cells: node `i` and node
//! `i + N` must sit exactly one period apart for the image to be the same physical node.

use crate::grid::Grid;
use crate::solver::Mpm;
use landslide_core::geometry::Aabb;
use landslide_core::scene::{compact_number, SceneError};
use nalgebra::SVector;
use serde::Deserialize;

/// `numerics.mpm.periodic` as written: `{"axis": 0, "min": 0.0, "max": 0.3}`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeriodicSpec {
    /// 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// Lower end of the period (m).
    pub min: f64,
    /// Upper end of the period (m).
    pub max: f64,
}

/// Fewest cells a period may have: a stencil spans three nodes and the padding up to three
/// ghost rows per side, so with four or more a ghost's image is always a canonical node.
pub const MIN_CELLS: i64 = 4;

/// The checked periodic direction of a grid of cell size `dx`, with the ghost ↔ canonical
/// pairs of the current grid box.
#[derive(Clone, Debug)]
pub struct PeriodicGrid {
    pub axis: usize,
    pub min: f64,
    pub max: f64,
    /// Cells (and canonical nodes) per period.
    pub cells: i64,
    /// Global index of the first canonical node (the first node at or after `min`).
    first_node: i64,
    /// Global index of the first canonical cell (the cell holding `min`).
    first_cell: i64,
    /// (ghost, canonical) linear node indices of the current box, in ghost order.
    pairs: Vec<(u32, u32)>,
    /// The box the pairs were built for.
    pairs_box: Option<([i64; 3], [usize; 3])>,
}

impl PeriodicGrid {
    /// Check `spec` against the dimension, the cell size `dx` and the scene domain; errors
    /// name `numerics.mpm.periodic[.axis]`.
    pub fn new<const D: usize>(
        spec: &PeriodicSpec,
        dx: f64,
        domain: &Aabb<D>,
        file: &str,
    ) -> Result<Self, SceneError> {
        let err = |path: &str, msg: String| SceneError::new(file, path, msg);
        if spec.axis >= D {
            return Err(err(
                "numerics.mpm.periodic.axis",
                format!("expected an axis index below the dimension {D}"),
            ));
        }
        let len = spec.max - spec.min;
        let ratio = len / dx;
        let cells = ratio.round();
        if (ratio - cells).abs() > 1e-6 * ratio.max(1.0) {
            return Err(err(
                "numerics.mpm.periodic",
                format!(
                    "period {} m is not a whole number of grid cells (cell size {} m: {} cells)",
                    compact_number(len),
                    compact_number(dx),
                    compact_number(ratio)
                ),
            ));
        }
        let cells = cells as i64;
        if cells < MIN_CELLS {
            return Err(err(
                "numerics.mpm.periodic",
                format!(
                    "period {} m is {cells} grid cells, expected at least {MIN_CELLS} (cell size {} m)",
                    compact_number(len),
                    compact_number(dx)
                ),
            ));
        }
        let a = spec.axis;
        if spec.min < domain.min[a] || spec.max > domain.max[a] {
            return Err(err(
                "numerics.mpm.periodic",
                format!(
                    "period [{}, {}] m along axis {a} reaches outside the domain [{}, {}] m",
                    compact_number(spec.min),
                    compact_number(spec.max),
                    compact_number(domain.min[a]),
                    compact_number(domain.max[a])
                ),
            ));
        }
        // A node within a millionth of a cell of `min` is on it (the usual case, `min` on a
        // grid line); the same tolerance puts a point on `min` in the cell that starts there.
        let s = spec.min / dx;
        Ok(Self {
            axis: a,
            min: spec.min,
            max: spec.max,
            cells,
            first_node: (s - 1e-6).ceil() as i64,
            first_cell: (s + 1e-6).floor() as i64,
            pairs: Vec::new(),
            pairs_box: None,
        })
    }

    /// Period length L (m).
    pub fn len(&self) -> f64 {
        self.max - self.min
    }

    /// The position moved by a multiple of L into `[min, max)` along the axis (the same wrap
    /// as SPH's periodic neighbour search, `landslide_core::neighbour::Periodic`).
    #[inline]
    pub fn wrap_position<const D: usize>(&self, x: SVector<f64, D>) -> SVector<f64, D> {
        landslide_core::neighbour::Periodic {
            axis: self.axis,
            min: self.min,
            max: self.max,
        }
        .wrap_position(x)
    }

    /// The bounding box of the points widened to the whole period along the axis, so every
    /// canonical node is in the grid box.
    pub fn cover_bounds<const D: usize>(
        &self,
        min: &mut SVector<f64, D>,
        max: &mut SVector<f64, D>,
    ) {
        let a = self.axis;
        min[a] = min[a].min(self.min);
        max[a] = max[a].max(self.max);
    }

    /// Global cell index along the axis wrapped into the canonical cells.
    #[inline]
    pub fn wrap_cell(&self, c: i64) -> i64 {
        self.first_cell + (c - self.first_cell).rem_euclid(self.cells)
    }

    /// Rebuild the (ghost, canonical) pairs if the box changed since the last step.
    pub fn refresh<const D: usize>(&mut self, grid: &Grid<D>) {
        let l = &grid.layout;
        let mut key = ([0i64; 3], [0usize; 3]);
        for a in 0..D.min(3) {
            key.0[a] = l.lo[a];
            key.1[a] = l.n[a];
        }
        if self.pairs_box == Some(key) {
            return;
        }
        self.pairs.clear();
        let a = self.axis;
        let (stride, n) = (l.stride[a], l.n[a]);
        // Linear index k = outer·(n·stride) + i·stride + inner, i the axis index in the box.
        let outer = grid.nodes.len() / (n * stride);
        for i in 0..n {
            let g = l.lo[a] + i as i64;
            let c = self.first_node + (g - self.first_node).rem_euclid(self.cells);
            if c == g {
                continue;
            }
            let ic = (c - l.lo[a]) as usize;
            for o in 0..outer {
                for inner in 0..stride {
                    let base = o * n * stride + inner;
                    self.pairs
                        .push(((base + i * stride) as u32, (base + ic * stride) as u32));
                }
            }
        }
        self.pairs_box = Some(key);
    }

    /// Fold after a scatter: `add(canonical, ghost)` for every ghost (in a fixed order, so the
    /// sums do not depend on the thread count), then `copy(ghost, canonical)`.
    pub fn fold<const D: usize, N>(
        &self,
        grid: &mut Grid<D>,
        add: impl Fn(&mut crate::grid::Node<D>, &crate::grid::Node<D>),
        copy: N,
    ) where
        N: Fn(&mut crate::grid::Node<D>, &crate::grid::Node<D>),
    {
        let nodes = &mut grid.nodes;
        for &(g, c) in &self.pairs {
            let ghost = nodes[g as usize];
            add(&mut nodes[c as usize], &ghost);
        }
        for &(g, c) in &self.pairs {
            let canonical = nodes[c as usize];
            copy(&mut nodes[g as usize], &canonical);
        }
    }

    /// Every ghost gets its canonical node's whole state.
    pub fn sync<const D: usize>(&self, grid: &mut Grid<D>) {
        let nodes = &mut grid.nodes;
        for &(g, c) in &self.pairs {
            nodes[g as usize] = nodes[c as usize];
        }
    }
}

impl<const D: usize> Mpm<D> {
    /// After P2G: ghosts' mass, momentum and force onto their canonical images and back.
    #[inline(never)]
    pub(crate) fn periodic_fold(&mut self) {
        if let Some(p) = &self.periodic {
            p.fold(
                &mut self.grid,
                |c, g| {
                    c.mass += g.mass;
                    c.momentum += g.momentum;
                    c.force += g.force;
                },
                |g, c| *g = *c,
            );
        }
    }

    /// Before a gather: every ghost node as its canonical image.
    #[inline(never)]
    pub(crate) fn periodic_sync(&mut self) {
        if let Some(p) = &self.periodic {
            p.sync(&mut self.grid);
        }
    }

    /// After the move: points past an end re-enter at the other; `m g·(x_before − x_after)`
    /// of each jump is added to the wrapped potential energy (serial sum in point order, so
    /// it does not depend on the thread count).
    #[inline(never)]
    pub(crate) fn periodic_wrap(&mut self) {
        let Some(p) = &self.periodic else {
            return;
        };
        let g = self.gravity;
        let mut jumped = 0.0;
        for (x, &m) in self.store.position.iter_mut().zip(&self.store.mass) {
            let before = *x;
            let after = p.wrap_position(before);
            if after != before {
                *x = after;
                jumped += m * g.dot(&(before - after));
            }
        }
        self.wrapped_potential_j += jumped;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn domain() -> Aabb<2> {
        Aabb {
            min: SVector::from([-1.0, -1.0]),
            max: SVector::from([2.0, 1.0]),
        }
    }

    fn spec(axis: usize, min: f64, max: f64) -> PeriodicSpec {
        PeriodicSpec { axis, min, max }
    }

    #[test]
    fn bad_periods_are_one_line_errors_naming_the_path() {
        let cases = [
            (
                spec(2, 0.0, 0.3),
                "numerics.mpm.periodic.axis",
                "below the dimension",
            ),
            (
                spec(0, 0.0, 0.31),
                "numerics.mpm.periodic",
                "not a whole number of grid cells",
            ),
            (
                spec(0, 0.0, 0.075),
                "numerics.mpm.periodic",
                "expected at least 4",
            ),
            (
                spec(0, 0.0, 3.0),
                "numerics.mpm.periodic",
                "outside the domain",
            ),
        ];
        for (s, path, what) in cases {
            let e = PeriodicGrid::new(&s, 0.025, &domain(), "s.json").unwrap_err();
            let line = e.to_string();
            assert_eq!(e.path, path, "{line}");
            assert!(line.contains(what) && !line.contains('\n'), "{line}");
            assert!(line.starts_with(&format!("s.json: {path}: ")), "{line}");
        }
        let p = PeriodicGrid::new(&spec(0, 0.0, 0.3), 0.025, &domain(), "s.json").unwrap();
        assert_eq!(p.cells, 12);
    }

    /// Every ghost of a box maps to the node one period away (exact: a property of the
    /// indices), for a period that starts on a node and one that does not.
    #[test]
    fn ghosts_map_to_the_node_one_period_away() {
        for (min, axis) in [(0.0, 0), (0.0125, 0), (-0.3, 1), (0.01, 1)] {
            let dx = 0.025;
            let mut p =
                PeriodicGrid::new(&spec(axis, min, min + 0.2), dx, &domain(), "s.json").unwrap();
            let mut grid = Grid::<2>::new(dx);
            let (mut lo, mut hi) = (SVector::from([0.05, 0.05]), SVector::from([0.1, 0.1]));
            lo[axis] = min + 0.001;
            hi[axis] = min + 0.199;
            p.cover_bounds(&mut lo, &mut hi);
            grid.cover(&lo, &hi);
            p.refresh(&grid);
            assert!(!p.pairs.is_empty());
            for &(g, c) in &p.pairs {
                let (xg, xc) = (
                    grid.layout.node_position(g as usize),
                    grid.layout.node_position(c as usize),
                );
                let d = xg - xc;
                assert!((d[axis].abs() - 0.2).abs() < 1e-12, "{xg} {xc}");
                assert_eq!(d[1 - axis], 0.0);
                assert!(
                    xc[axis] >= min - 1e-9 && xc[axis] < min + 0.2 - 1e-9,
                    "{xc}"
                );
            }
        }
    }
}
