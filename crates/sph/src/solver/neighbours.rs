//! The `Bin` stage: neighbour lists with a Verlet skin (`numerics.sph.neighbour_skin`), kept
//! while no pair can have come within the kernel support unseen, else rebuilt from a cell
//! list, with the particles sorted by cell every `reorder_interval`-th build (store and the
//! solver's columns permuted together).

use super::active::{masked_lists, reached, ActiveCount};
use super::Sph;
use crate::pass::delta;
use landslide_core::neighbour::{CellList, NeighbourList};
use landslide_core::Phase;
use nalgebra::SVector;
use rayon::prelude::*;

/// The neighbour lists and what the skin check needs of the last build.
#[derive(Clone, Debug, Default)]
pub(super) struct Neighbours<const D: usize> {
    /// Lists of radius 2h(1 + skin), without wall–wall pairs.
    pub list: NeighbourList,
    /// Positions at the last build.
    pub x_built: Vec<SVector<f64, D>>,
    /// Moving particles with a wall neighbour at the last build (kinematic contact candidates).
    pub near_wall: Vec<bool>,
    /// Number of builds.
    pub builds: usize,
    /// Wall particles whose lists were built (`active.rs`; all of them with
    /// `numerics.sph.active_walls: false`).
    pub active: ActiveCount,
}

impl<const D: usize> Sph<D> {
    /// Neighbour lists with a Verlet skin (`numerics.sph.neighbour_skin`): kept while no pair
    /// can have come within the support unseen, else rebuilt (cell list, reorder by cell,
    /// lists of radius 2h(1 + skin)).
    pub(super) fn bin(&mut self, dt: f64) {
        let support = self.kernel.support();
        let skin = self.num.neighbour_skin * support;
        let st = &self.store;
        if skin > 0.0 && self.lists.x_built.len() == st.len() {
            let periodic = self.periodic;
            let (d2, v2) = st
                .position
                .par_iter()
                .zip(self.lists.x_built.par_iter())
                .zip(st.velocity.par_iter())
                .with_min_len(4096)
                .map(|((x, x0), v)| (delta(&periodic, x, x0).norm_squared(), v.norm_squared()))
                .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
            let coming = v2.sqrt() * dt + 0.5 * self.bounds.max_acc * dt * dt;
            if 2.0 * (d2.sqrt() + coming) < skin {
                return;
            }
        }
        let radius = support + skin;
        // Cells of half the list radius: 5×5 cells scanned in 2D, ≈ 2 candidates a neighbour.
        let mut cl = CellList::build(&self.store.position, 0.5 * radius);
        if self.lists.builds.is_multiple_of(self.num.reorder_interval) {
            let order = cl.order().to_vec();
            self.store.permute(&order);
            self.cols.permute(&order);
            cl.mark_permuted();
        }
        let lists = &mut self.lists;
        let phase = &self.store.phase;
        let position = &self.store.position;
        if self.num.active_walls {
            // Lists for the moving particles and the wall particles within reach only, each
            // as the full build below gives it (`active.rs`).
            let mask = reached(position, phase, radius, self.periodic);
            lists.list = masked_lists(&cl, position, phase, &mask, radius, self.periodic);
            let walls = (0..phase.len())
                .filter(|&i| mask[i] && phase[i] == Phase::Boundary)
                .count();
            lists.active.built(walls, lists.builds == 0);
        } else {
            lists.list = match &self.periodic {
                None => cl.neighbour_list(radius),
                Some(p) => cl.neighbour_list_periodic(radius, p),
            };
            let walls = phase.iter().filter(|&&p| p == Phase::Boundary).count();
            lists.active.built(walls, lists.builds == 0);
        }
        // Moving particles with a wall particle in their list: only they can reach a wall face
        // before the next build (the others are more than 2h(1 + skin) − dp/2 from every face
        // and move less than half the skin meanwhile), so only they need the kinematic contact.
        {
            let nl = &lists.list;
            lists.near_wall.clear();
            lists
                .near_wall
                .par_extend((0..phase.len()).into_par_iter().map(|i| {
                    phase[i] != Phase::Boundary
                        && nl
                            .of(i)
                            .iter()
                            .any(|&j| phase[j as usize] == Phase::Boundary)
                }));
        }
        // Wall particles only ever sum over moving neighbours (Adami extrapolation, ghost
        // velocities, continuity of dynamic walls): wall–wall pairs are dropped once per build
        // instead of skipped at every stage of every step (the active build never keeps them).
        if !self.num.active_walls {
            lists
                .list
                .retain(|i, j| phase[i] != Phase::Boundary || phase[j] != Phase::Boundary);
        }
        lists.x_built.clone_from(&self.store.position);
        lists.builds += 1;
    }
}
