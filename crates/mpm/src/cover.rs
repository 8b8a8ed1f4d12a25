//! Each step's grid set-up: the periodic reorder of the points by grid cell, then the active
//! grid (the box of nodes covering the points' bounding box, `Grid::cover`), the points'
//! shape-function stencils and their slab buckets for the deterministic scatter.

use crate::parallel::{POINTS_PER_HEAVY_TASK, POINTS_PER_TASK};
use crate::solver::Mpm;
use crate::transfer::Stencil;
use nalgebra::SVector;
use rayon::prelude::*;

impl<const D: usize> Mpm<D> {
    /// Sort the store by grid cell (axis 0 slowest), stable, so the scatter and gathers walk
    /// memory in grid order.
    #[inline(never)]
    pub(crate) fn reorder(&mut self) {
        let inv = self.inv_dx;
        let keys: Vec<[i64; D]> = self
            .store
            .position
            .iter()
            .map(|x| std::array::from_fn(|a| (x[a] * inv).floor() as i64))
            .collect();
        let mut order: Vec<usize> = (0..keys.len()).collect();
        order.sort_by_key(|&i| keys[i]);
        if order.iter().enumerate().any(|(k, &i)| k != i) {
            self.store.permute(&order);
            self.reordered = true;
        }
    }

    #[inline(never)]
    pub(crate) fn build_stencils(&mut self) {
        let (min, max) = self
            .store
            .position
            .par_iter()
            .with_min_len(POINTS_PER_TASK)
            .fold(
                || {
                    (
                        SVector::<f64, D>::repeat(f64::INFINITY),
                        SVector::<f64, D>::repeat(f64::NEG_INFINITY),
                    )
                },
                |(lo, hi), x| (lo.inf(x), hi.sup(x)),
            )
            .reduce(
                || {
                    (
                        SVector::repeat(f64::INFINITY),
                        SVector::repeat(f64::NEG_INFINITY),
                    )
                },
                |a, b| (a.0.inf(&b.0), a.1.sup(&b.1)),
            );
        let (mut min, mut max) = (min, max);
        if let Some(p) = &self.periodic {
            p.cover_bounds(&mut min, &mut max);
        }
        self.grid.cover(&min, &max);
        if let Some(p) = &mut self.periodic {
            p.refresh(&self.grid);
        }
        let (shape, inv) = (self.shape, self.inv_dx);
        // A sleeping point has not moved: its stencil is the last step's, unless the store
        // was reordered since (`crate::sleep`).
        let reordered = std::mem::take(&mut self.reordered);
        let keep = self.points_keeping_stencils(reordered);
        self.stencils.resize(self.store.len(), Stencil::default());
        self.stencils
            .par_iter_mut()
            .with_min_len(POINTS_PER_HEAVY_TASK)
            .zip(self.store.position.par_iter())
            .enumerate()
            .for_each(|(p, (s, x))| {
                if !keep.as_ref().is_some_and(|k| k[p]) {
                    *s = Stencil::new(shape, x, inv)
                }
            });
        // Sleeping (`crate::sleep`): only the points that act on a node an awake point reads.
        match self.sleeping_scatter() {
            None => self.slabs.build(&self.stencils, &self.grid.layout),
            Some(keep) => self
                .slabs
                .build_of(&self.stencils, &self.grid.layout, Some(&keep)),
        }
    }
}
