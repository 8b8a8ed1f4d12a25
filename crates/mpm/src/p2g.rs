//! Particle to grid: the P2G scatter of mass, momentum and internal force, and the MUSL remap
//! (the updated particle momenta scattered again). Both use the coloured deterministic scatter
//! of `transfer.rs`.

use crate::parallel::NODES_PER_TASK;
use crate::solver::Mpm;
use crate::transfer::scatter;
use nalgebra::{Matrix3, SMatrix, SVector};
use rayon::prelude::*;

impl<const D: usize> Mpm<D> {
    #[inline(never)]
    pub(crate) fn p2g(&mut self) {
        let inv = self.inv_dx;
        let dx = self.dx;
        let st = &self.store;
        let stencils = &self.stencils;
        let stress = st.stress.as_deref().expect("allocated in new");
        let affine = st.affine.as_deref();
        let layout = self.grid.layout;
        scatter(&mut self.grid, &self.slabs, |p, chunk, row_offset| {
            let m = st.mass[p];
            let v = st.velocity[p];
            let xi = st.position[p] * inv;
            let a: SMatrix<f64, D, D> = stress_block::<D>(&stress[p]) * (-st.volume[p]);
            // One loop per transfer, not a match per node: the APIC-free loop then has no
            // offset `d` to compute and no branch.
            match affine.map(|c| c[p]) {
                Some(c) => stencils[p].for_each_mut(
                    chunk,
                    &layout,
                    row_offset,
                    inv,
                    &xi,
                    |node, w, g, d| {
                        let wm = w * m;
                        node.mass += wm;
                        node.momentum += (v + c * d * dx) * wm;
                        node.force += a * g;
                    },
                ),
                None => stencils[p].for_each_mut(
                    chunk,
                    &layout,
                    row_offset,
                    inv,
                    &xi,
                    |node, w, g, _| {
                        let wm = w * m;
                        node.mass += wm;
                        node.momentum += v * wm;
                        node.force += a * g;
                    },
                ),
            }
        });
    }

    /// MUSL: nodal momentum from the updated particle velocities, v_i = p_i/m_i.
    #[inline(never)]
    pub(crate) fn remap(&mut self) {
        self.grid
            .nodes
            .par_iter_mut()
            .with_min_len(NODES_PER_TASK)
            .for_each(|n| n.momentum = SVector::zeros());
        let inv = self.inv_dx;
        let dx = self.dx;
        let st = &self.store;
        let stencils = &self.stencils;
        let affine = st.affine.as_deref();
        let layout = self.grid.layout;
        // A sleeping point's momentum is zero (`crate::sleep`): nothing to add.
        let asleep = self.sleep.as_ref().filter(|s| s.any).map(|s| &s.asleep[..]);
        scatter(&mut self.grid, &self.slabs, |p, chunk, row_offset| {
            if asleep.is_some_and(|a| a[p]) {
                return;
            }
            let m = st.mass[p];
            let v = st.velocity[p];
            let xi = st.position[p] * inv;
            // One loop per transfer (see `p2g`).
            match affine.map(|c| c[p]) {
                Some(c) => stencils[p].for_each_mut(
                    chunk,
                    &layout,
                    row_offset,
                    inv,
                    &xi,
                    |node, w, _, d| node.momentum += (v + c * d * dx) * (w * m),
                ),
                None => stencils[p].for_each_mut(
                    chunk,
                    &layout,
                    row_offset,
                    inv,
                    &xi,
                    |node, w, _, _| node.momentum += v * (w * m),
                ),
            }
        });
        if let Some(p) = &self.periodic {
            // The ghosts' remapped momenta onto their images and back (masses were folded
            // after P2G already).
            p.fold(
                &mut self.grid,
                |c, g| c.momentum += g.momentum,
                |g, c| g.momentum = c.momentum,
            );
        }
        self.grid
            .for_each_node_with_mass(|n| n.velocity = n.momentum / n.mass);
    }
}

/// The D×D block of a 3×3 stress (the in-plane part that drives the grid in 2D).
#[inline(always)]
pub(crate) fn stress_block<const D: usize>(s: &Matrix3<f64>) -> SMatrix<f64, D, D> {
    SMatrix::from_fn(|i, j| s[(i, j)])
}
