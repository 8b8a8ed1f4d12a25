//! The `Bin` stage: neighbour lists with a Verlet skin (`numerics.sph.neighbour_skin`), kept
//! while no pair can have come within the kernel support unseen, else rebuilt from a cell
//! list, with the particles sorted by cell every `reorder_interval`-th build (store and the
//! solver's columns permuted together).

use super::active::{masked_lists, reached, ActiveCount};
use super::Sph;
use crate::numerics::Integrator;
use crate::pass::{delta, Deriv};
use crate::runs::busy_runs;
use landslide_core::neighbour::{CellList, NeighbourList};
use landslide_core::Phase;
use nalgebra::SVector;
use rayon::prelude::*;
use std::borrow::Cow;
use std::ops::Range;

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
    /// Wall particles out of reach at the last build (`active.rs`), skipped by the per-step
    /// loops after the first `Pressure` stage of the build's step; empty when none are
    /// skipped (switch off, Verlet, a restored run before its next build).
    pub idle: Vec<bool>,
    /// The idle walls alone (`idle` also holds the sleepers with `numerics.sleep`,
    /// `sleeping.rs`); empty when no wall is idle.
    pub idle_walls: Vec<bool>,
    /// The non-idle wall particles, in index order (the Adami stage's loop when skipping).
    pub busy_walls: Vec<u32>,
    /// Set by a build: the next `Pressure` stage runs over every particle, which gives the
    /// idle walls their values for the whole interval (see `Neighbours::idle_now`).
    pub fresh: bool,
    /// The moving particles, in index order, for the skin check (wall particles never move);
    /// refreshed at each build (indices are permuted) and after a restore.
    pub moving: Vec<u32>,
    /// The runs of `!idle` (`runs.rs`), made with `idle` (unused while it is empty).
    pub runs: Vec<Range<usize>>,
}

impl<const D: usize> Neighbours<D> {
    /// The idle wall particles the per-step loops skip (empty: skip nothing). An idle wall
    /// particle has an empty list until the next build, so with the symplectic scheme every
    /// value a stage gives it is the same at every stage of the interval: p = 0 and ρ = ρ0
    /// (Adami; a dynamic wall keeps its ρ, since dρ/dt = 0 leaves it unchanged bit for bit),
    /// zero ghost velocity, the wall defaults of the pass (set at the build). The first
    /// `Pressure` stage after a build runs over every particle and writes them; the later
    /// stages skip them.
    pub fn idle_now(&self) -> &[bool] {
        if self.fresh {
            &[]
        } else {
            &self.idle
        }
    }

    /// The runs of particles of `n` that are not `idle_now()` (the whole store in pieces when
    /// none is).
    pub fn runs_now(&self, n: usize) -> Cow<'_, [Range<usize>]> {
        if self.fresh {
            Cow::Owned(busy_runs(&[], n))
        } else {
            self.runs(n)
        }
    }

    /// The runs of particles of `n` that are not `idle` (the integrators, which come after
    /// the first `Pressure` stage of a build's step).
    pub fn runs(&self, n: usize) -> Cow<'_, [Range<usize>]> {
        if self.idle.is_empty() {
            Cow::Owned(busy_runs(&[], n))
        } else {
            Cow::Borrowed(&self.runs)
        }
    }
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
            if self.lists.moving.is_empty() {
                // A restored run: the store's order is the checkpoint's.
                self.lists.moving = moving_indices(&st.phase);
            }
            // The moving particles only: a wall particle keeps its position (Δx = 0) and its
            // zero velocity, so it never raises either maximum.
            let (x, x_built, v) = (&st.position, &self.lists.x_built, &st.velocity);
            let (d2, v2) = self
                .lists
                .moving
                .par_iter()
                .with_min_len(1024)
                .map(|&i| {
                    let i = i as usize;
                    (
                        delta(&periodic, &x[i], &x_built[i]).norm_squared(),
                        v[i].norm_squared(),
                    )
                })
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
            // Symplectic only: with Verlet an idle wall's density still alternates between its
            // two last values (ρ^{n+1} = ρ^{n−1} + 2 dt·0), which only the full loops follow.
            lists.idle.clear();
            lists.idle_walls.clear();
            lists.busy_walls.clear();
            if self.num.integrator == Integrator::Symplectic {
                lists
                    .idle_walls
                    .extend((0..phase.len()).map(|i| phase[i] == Phase::Boundary && !mask[i]));
                lists.idle.clone_from(&lists.idle_walls);
                lists.busy_walls.extend(
                    (0..phase.len())
                        .filter(|&i| phase[i] == Phase::Boundary && mask[i])
                        .map(|i| i as u32),
                );
                lists.runs = busy_runs(&lists.idle, phase.len());
                // The pass skips idle walls: their outputs are what the pass gives a wall
                // without neighbours (indices were permuted, so the old entries are another's).
                let idle = &lists.idle;
                self.deriv
                    .par_iter_mut()
                    .enumerate()
                    .with_min_len(4096)
                    .for_each(|(i, d)| {
                        if idle[i] {
                            *d = Deriv::default();
                        }
                    });
            }
            lists.fresh = true;
        } else {
            lists.list = match &self.periodic {
                None => cl.neighbour_list(radius),
                Some(p) => cl.neighbour_list_periodic(radius, p),
            };
            let walls = phase.iter().filter(|&&p| p == Phase::Boundary).count();
            lists.active.built(walls, lists.builds == 0);
            lists.idle.clear();
            lists.idle_walls.clear();
            lists.busy_walls.clear();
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
        lists.moving = moving_indices(phase);
        lists.builds += 1;
        // Sleeping: the ready particles fall asleep now, before the `Pressure` stage that runs
        // over every particle (`sleeping.rs`); the idle mask gets the sleepers.
        if self.sleep.is_some() {
            self.fall_asleep();
        }
    }
}

/// Indices of the moving (non-wall) particles, in order.
fn moving_indices(phase: &[Phase]) -> Vec<u32> {
    (0..phase.len())
        .filter(|&i| phase[i] != Phase::Boundary)
        .map(|i| i as u32)
        .collect()
}
