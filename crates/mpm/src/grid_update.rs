//! The grid update stages: nodal velocity and gravity, local damping on the nodes, the explicit integration
//! `v_i* = v_i + dt f_i/m_i`, and the three contact passes on the nodes (on the interpolated,
//! the updated and the MUSL-remapped velocities; the rules and their cache are in
//! `contact.rs`).

use crate::contact::apply_all;
use crate::parallel::NODES_PER_TASK;
use crate::solver::Mpm;
use landslide_core::damping::cundall;
use nalgebra::SVector;
use rayon::prelude::*;

impl<const D: usize> Mpm<D> {
    #[inline(never)]
    pub(crate) fn nodal_velocity(&mut self) {
        let (g, cut) = (self.gravity, self.mass_cut);
        self.grid
            .nodes
            .par_iter_mut()
            .with_min_len(NODES_PER_TASK)
            .for_each(|n| {
                if n.mass > cut {
                    n.velocity_old = n.momentum / n.mass;
                    n.force += g * n.mass;
                } else {
                    n.mass = 0.0;
                }
            });
    }

    /// Local damping (Cundall 1987) of each node's unbalanced force against its velocity at
    /// the start of the step.
    #[inline(never)]
    pub(crate) fn nodal_damping(&mut self) {
        let alpha = self.num.damping;
        self.grid
            .for_each_node_with_mass(|n| cundall(alpha, &mut n.force, &n.velocity_old));
    }

    #[inline(never)]
    pub(crate) fn integrate(&mut self, dt: f64) {
        self.grid
            .for_each_node_with_mass(|n| n.velocity = n.velocity_old + n.force * (dt / n.mass));
    }

    /// Contact on the interpolated velocities p/m, before the forces (the first of the two
    /// contact passes of Bardenhagen et al. 2000). On a node the wall constrains, the FLIP
    /// increment `v_i* − v_i` is then the change of the constrained velocity only. Without
    /// it, a no-slip node's increment is `−p_i/m_i` every step, and FLIP's fixed point
    /// forces the particles around it to a zero mass-weighted mean velocity (measured: the
    /// wall row of a Bingham channel ran backwards, −0.064 m/s against +0.072; README).
    /// The first contact pass of a step, so it brings the contact cache to this step's box.
    #[inline(never)]
    pub(crate) fn interpolated_contact(&mut self) {
        if let Some(contact) = &self.contact {
            self.contact_cache.refresh(contact, &self.grid);
        }
        let cache = &self.contact_cache;
        for r in 0..cache.nodes.len() {
            let k = cache.nodes[r] as usize;
            if self.grid.nodes[k].mass > 0.0 {
                let range = cache.conds_of(r);
                apply_all(&cache.conds[range], &mut self.grid.nodes[k].velocity_old);
            }
        }
    }

    /// Contact on the updated nodal velocities; remembers which nodes stick.
    #[inline(never)]
    pub(crate) fn grid_contact(&mut self) {
        let cache = &mut self.contact_cache;
        for r in 0..cache.nodes.len() {
            let k = cache.nodes[r] as usize;
            if self.grid.nodes[k].mass > 0.0 {
                let range = cache.conds_of(r);
                cache.stuck[r] = apply_all(&cache.conds[range], &mut self.grid.nodes[k].velocity);
            }
        }
    }

    /// Contact on the MUSL-remapped velocities. A node that stuck in [`Self::grid_contact`]
    /// stays stuck (zero velocity relative to the wall): the friction impulse of this step
    /// was decided there from the approach velocity, and re-deciding it from the remapped
    /// velocity (whose normal part that contact already removed) would allow almost no
    /// friction and let a stuck node slip.
    #[inline(never)]
    pub(crate) fn remap_contact(&mut self) {
        let cache = &self.contact_cache;
        for r in 0..cache.nodes.len() {
            let k = cache.nodes[r] as usize;
            if self.grid.nodes[k].mass == 0.0 {
                continue;
            }
            if cache.stuck[r] {
                self.grid.nodes[k].velocity = SVector::zeros();
            } else {
                let range = cache.conds_of(r);
                apply_all(&cache.conds[range], &mut self.grid.nodes[k].velocity);
            }
        }
    }
}
