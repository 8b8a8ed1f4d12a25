//! The water field on the grid and its node stages: water nodal velocity and gravity, the
//! coupled integration of the solid and water momenta with the Darcy drag taken implicitly,
//! and the water's contact with the boundaries.
//!
//! Per node `i` (lumped, Σ over the points of its stencil with weights N_ip; solid entries
//! live in the ordinary [`crate::grid::Node`], whose `mass` is then the solid mass):
//! * `M_s = Σ N m_s`, `M_w = Σ N ρ_w V` (free water: `Σ N m`), `M̄_w = Σ N n ρ_w V`;
//! * drag coefficient `Q = Σ N V n ρ_w g/k` (saturated points only);
//! * mixture force `F = −Σ V (σ′ − p_w I) ∇N + (M_s + M̄_w) g` (free water: `σ` total, dry
//!   points: their total stress), water force `F_w = Σ V p_w ∇N + M_w g` (free water:
//!   `−Σ V σ ∇N` with its viscous stress).
//!
//! The water's momentum balance per unit volume of water (paper 002 eq. 12 divided by n, as
//! Anura3D writes it: no ∇n term, so a soil–water interface is in equilibrium under
//! hydrostatic p_w) and the mixture's (eq. 13), with the drag backward in time:
//!
//! ```text
//! M_w (v_w' − v_w)/dt = F_w − Q (v_w' − v_s')
//! M_s (v_s' − v_s)/dt + M̄_w (v_w' − v_w)/dt = F
//! ```
//!
//! solved exactly per node: with `A = M_w + dt Q` and `W = M_w v_w + dt F_w`,
//! `v_s' = (M_s v_s + M̄_w v_w + dt F − M̄_w W/A) / (M_s + M̄_w dt Q/A)`,
//! `v_w' = (W + dt Q v_s')/A`. For Q → 0 (k → ∞) this is the explicit drained update of
//! CB-Geo and GeoTaichi (`a_w = F_w/M_w`, `a_s = (F − M̄_w a_w)/M_s`); for Q → ∞ (k → 0) it
//! gives `v_w' = v_s' = (M_s v_s + M̄_w v_w + dt F)/(M_s + M̄_w)`, the undrained mixture. The
//! explicit drag of Anura3D and CB-Geo needs `dt < 2 M_w/Q ≈ 2k/(n g)` (5·10⁻⁶ s for
//! k = 10⁻⁵ m/s): the implicit one has no bound and costs the same.

use crate::contact::{apply_condition, Condition};
use crate::solver::Mpm;
use landslide_core::scene::ContactSpec;
use nalgebra::SVector;
use rayon::prelude::*;

/// One water node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterNode<const D: usize> {
    /// `M_w = Σ N ρ_w V`: the water's inertia in its own momentum balance.
    pub mass: f64,
    /// `M̄_w = Σ N n ρ_w V`: the water's inertia in the mixture's momentum balance.
    pub partial_mass: f64,
    /// Drag coefficient `Q = Σ N V n ρ_w g/k`.
    pub drag: f64,
    pub momentum: SVector<f64, D>,
    pub force: SVector<f64, D>,
    /// Water velocity at the start of the step, momentum/M_w.
    pub velocity_old: SVector<f64, D>,
    /// Water velocity at the end of the step.
    pub velocity: SVector<f64, D>,
}

impl<const D: usize> Default for WaterNode<D> {
    fn default() -> Self {
        Self {
            mass: 0.0,
            partial_mass: 0.0,
            drag: 0.0,
            momentum: SVector::zeros(),
            force: SVector::zeros(),
            velocity_old: SVector::zeros(),
            velocity: SVector::zeros(),
        }
    }
}

/// The water nodes (same layout and indices as the solid grid's nodes) and which of them
/// stuck in this step's contact.
#[derive(Clone, Debug, Default)]
pub struct WaterGrid<const D: usize> {
    pub nodes: Vec<WaterNode<D>>,
    /// Per contact node of the contact cache: stuck in this step's water contact.
    pub stuck: Vec<bool>,
}

impl<const D: usize> WaterGrid<D> {
    /// Zeroed nodes for a grid box of `len` nodes.
    pub fn reset(&mut self, len: usize) {
        self.nodes.clear();
        self.nodes.resize(len, WaterNode::default());
    }

    pub fn heap_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<WaterNode<D>>() + self.stuck.capacity()
    }
}

/// The boundary condition a wall sets on the water: walls are impermeable (inward normal
/// velocity removed); a no-slip wall also holds the water, a frictional one does not (Coulomb
/// friction is the grains' contact law; the pore water flows past the grains and free water
/// slips at this resolution, its viscous boundary layer unresolved).
#[inline]
fn water_condition(spec: ContactSpec) -> ContactSpec {
    match spec {
        ContactSpec::NoSlip => ContactSpec::NoSlip,
        _ => ContactSpec::FreeSlip,
    }
}

/// Apply a node's boundary conditions, as the water sees them, to a water velocity; returns
/// whether it sticks (then it is zero).
#[inline]
fn apply_all_water<const D: usize>(conds: &[Condition<D>], v: &mut SVector<f64, D>) -> bool {
    let mut stuck = false;
    for c in conds {
        stuck |= apply_condition(water_condition(c.spec), &c.normal, v);
    }
    if stuck {
        *v = SVector::zeros();
    }
    stuck
}

impl<const D: usize> Mpm<D> {
    /// Water nodal velocity `v_w = p_w/M_w` and gravity on both balances: `F_w += M_w g`,
    /// `F += M̄_w g` (the solid's `M_s g` is added by the ordinary nodal-velocity stage). Water
    /// nodes lighter than the mass cut are emptied.
    #[inline(never)]
    pub(crate) fn water_nodal_velocity(&mut self) {
        let (g, cut) = (self.gravity, self.mass_cut);
        let water = &mut self.water.as_mut().expect("two-phase plan").grid;
        self.grid
            .nodes
            .par_iter_mut()
            .zip(water.nodes.par_iter_mut())
            .for_each(|(n, w)| {
                if w.mass > cut {
                    w.velocity_old = w.momentum / w.mass;
                    w.force += g * w.mass;
                    n.force += g * w.partial_mass;
                } else {
                    *w = WaterNode::default();
                }
            });
    }

    /// Both velocities at the end of the step, with the drag implicit (module docs).
    #[inline(never)]
    pub(crate) fn drag_integrate(&mut self, dt: f64) {
        let water = &mut self.water.as_mut().expect("two-phase plan").grid;
        self.grid
            .nodes
            .par_iter_mut()
            .zip(water.nodes.par_iter_mut())
            .for_each(|(n, w)| {
                let (ms, mw) = (n.mass, w.mass);
                if ms > 0.0 && mw > 0.0 {
                    let a = mw + dt * w.drag;
                    let free = w.velocity_old * mw + w.force * dt;
                    let mixture =
                        n.velocity_old * ms + w.velocity_old * w.partial_mass + n.force * dt;
                    let vs = (mixture - free * (w.partial_mass / a))
                        / (ms + w.partial_mass * dt * w.drag / a);
                    n.velocity = vs;
                    w.velocity = (free + vs * (dt * w.drag)) / a;
                } else if ms > 0.0 {
                    n.velocity = n.velocity_old + n.force * (dt / ms);
                } else if mw > 0.0 {
                    w.velocity = w.velocity_old + w.force * (dt / mw);
                }
            });
    }

    /// Water contact on the interpolated water velocities (the first pass, as for the solid:
    /// see `Mpm::interpolated_contact`, which has refreshed the contact cache this step).
    #[inline(never)]
    pub(crate) fn water_interpolated_contact(&mut self) {
        let cache = &self.contact_cache;
        let water = &mut self.water.as_mut().expect("two-phase plan").grid;
        water.stuck.clear();
        water.stuck.resize(cache.nodes.len(), false);
        for r in 0..cache.nodes.len() {
            let k = cache.nodes[r] as usize;
            if water.nodes[k].mass > 0.0 {
                let range = cache.conds_of(r);
                apply_all_water(&cache.conds[range], &mut water.nodes[k].velocity_old);
            }
        }
    }

    /// Water contact on the updated water velocities; remembers which nodes stick.
    #[inline(never)]
    pub(crate) fn water_contact(&mut self) {
        let cache = &self.contact_cache;
        let water = &mut self.water.as_mut().expect("two-phase plan").grid;
        for r in 0..cache.nodes.len() {
            let k = cache.nodes[r] as usize;
            if water.nodes[k].mass > 0.0 {
                let range = cache.conds_of(r);
                water.stuck[r] = apply_all_water(&cache.conds[range], &mut water.nodes[k].velocity);
            }
        }
    }

    /// Water contact on the MUSL-remapped water velocities (a node that stuck stays stuck, as
    /// for the solid: `Mpm::remap_contact`).
    #[inline(never)]
    pub(crate) fn water_remap_contact(&mut self) {
        let cache = &self.contact_cache;
        let water = &mut self.water.as_mut().expect("two-phase plan").grid;
        for r in 0..cache.nodes.len() {
            let k = cache.nodes[r] as usize;
            if water.nodes[k].mass == 0.0 {
                continue;
            }
            if water.stuck[r] {
                water.nodes[k].velocity = SVector::zeros();
            } else {
                let range = cache.conds_of(r);
                apply_all_water(&cache.conds[range], &mut water.nodes[k].velocity);
            }
        }
    }
}
