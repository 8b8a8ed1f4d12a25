//! The water fields on the grid and their node stages: the nodal velocities and gravity of
//! the pore water and of the free water, the coupled integration of the solid and pore-water
//! momenta with the Darcy drag taken implicitly, the free water's own integration, and the
//! water's contact with the boundaries. The free water meets the saturated soil through the
//! interface condition of [`super::interface`].
//!
//! Per node `i` (lumped, Σ over the points of its stencil with weights N_ip; solid entries
//! live in the ordinary [`crate::grid::Node`], whose `mass` is then the solid mass):
//! * `M_s = Σ N m_s` (saturated and dry points), pore water `M_w = Σ N ρ_w V`,
//!   `M̄_w = Σ N n ρ_w V` (saturated points), free water `M_f = Σ N m` (water points);
//! * drag coefficient `Q = Σ N V n ρ_w g/k` (saturated points);
//! * mixture force `F = −Σ V (σ′ − p_w I) ∇N + (M_s + M̄_w) g` (dry points: their total
//!   stress), pore-water force `F_w = Σ V p_w ∇N + M_w g`, free-water force
//!   `F_f = −Σ V σ ∇N + M_f g` (its pressure and viscous stress);
//! * the interface's geometry: the solid's and the free water's area vectors
//!   `A_s = Σ V ∇N` (saturated and dry points), `A_f = Σ V ∇N` (water points), the pore
//!   water's `A_n = Σ n V ∇N`, and the two bodies' volumes `V_s = Σ N V`, `V_f = Σ N V`.
//!
//! The pore water's momentum balance per unit volume of water (paper 002 eq. 12 divided by
//! n, as Anura3D writes it: no ∇n term, so a soil–water interface is in equilibrium under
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
//! k = 10⁻⁵ m/s): the implicit one has no bound and costs the same. The free water
//! integrates alone, `v_f' = v_f + dt F_f/M_f`, then meets the soil ([`super::interface`]).

use super::interface;
use crate::contact::{apply_condition, Condition};
use crate::parallel::NODES_PER_TASK;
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
    /// `A_n = Σ n V ∇N` (saturated points): the pore water's outward area vector, whose
    /// product with `v_w − v_s` is the Darcy outflow through the node's share of the soil's
    /// surface ([`super::interface`]).
    pub pore_area: SVector<f64, D>,
    /// `A_s = Σ V ∇N` over the points that carry solid (saturated and dry): the soil's
    /// outward area vector.
    pub solid_area: SVector<f64, D>,
    /// `V_s = Σ N V` over the same points: the soil's volume at the node.
    pub solid_volume: f64,
    /// The free water of the node (water points).
    pub free: FreeWaterNode<D>,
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
            pore_area: SVector::zeros(),
            solid_area: SVector::zeros(),
            solid_volume: 0.0,
            free: FreeWaterNode::default(),
        }
    }
}

/// The free-water field of one node: its own mass, momentum and velocities (a field of its
/// own, not the pore water's: `super::interface` says why).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeWaterNode<const D: usize> {
    /// `M_f = Σ N m`.
    pub mass: f64,
    /// `V_f = Σ N V`: the free water's volume at the node (the exchange's weights).
    pub volume: f64,
    /// `A_f = Σ V ∇N`: the free water's outward area vector.
    pub area: SVector<f64, D>,
    pub momentum: SVector<f64, D>,
    pub force: SVector<f64, D>,
    pub velocity_old: SVector<f64, D>,
    pub velocity: SVector<f64, D>,
}

impl<const D: usize> Default for FreeWaterNode<D> {
    fn default() -> Self {
        Self {
            mass: 0.0,
            volume: 0.0,
            area: SVector::zeros(),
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
    /// Per contact node of the contact cache: the pore water stuck in this step's contact.
    pub stuck: Vec<bool>,
    /// The same for the free water.
    pub free_stuck: Vec<bool>,
}

impl<const D: usize> WaterGrid<D> {
    /// Zeroed nodes for a grid box of `len` nodes.
    pub fn reset(&mut self, len: usize) {
        self.nodes.clear();
        self.nodes.resize(len, WaterNode::default());
    }

    pub fn heap_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<WaterNode<D>>()
            + self.stuck.capacity()
            + self.free_stuck.capacity()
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

/// A wall gives no water: where a node carries solid, the pore water may not leave one of
/// the node's walls faster than the solid does (`(v_w − v_s)·n ≤ 0`, n into the material),
/// or the pores at the wall would fill from it. Measured without it in
/// `tests/free_water_exchange.rs`: a swelling layer's pore water ran off its side walls at
/// 2.5–5 cm/s with the skeleton on them, and 99.9 % of the water it drew in came through
/// the walls instead of from the free water above it. Only the MUSL pass (the velocities the
/// pore-pressure update reads): imposed on all three passes it slowed the Terzaghi test.
#[inline]
fn no_wall_inflow<const D: usize>(
    conds: &[Condition<D>],
    solid: &SVector<f64, D>,
    v: &mut SVector<f64, D>,
) {
    for c in conds {
        let rel = (*v - solid).dot(&c.normal);
        if c.spec != ContactSpec::NoSlip && rel > 0.0 {
            *v -= c.normal * rel;
        }
    }
}

impl<const D: usize> Mpm<D> {
    /// Water nodal velocities `v_w = p_w/M_w`, `v_f = p_f/M_f` and gravity: `F_w += M_w g`,
    /// `F += M̄_w g` (the solid's `M_s g` is added by the ordinary nodal-velocity stage),
    /// `F_f += M_f g`; then the interface condition on these start-of-step velocities (as
    /// the walls' first contact pass, so the FLIP increment of an interface node is that of
    /// the constrained velocity). Fields lighter than the mass cut are emptied.
    #[inline(never)]
    pub(crate) fn water_nodal_velocity(&mut self) {
        let (g, cut) = (self.gravity, self.mass_cut);
        let water = &mut self.water.as_mut().expect("two-phase plan").grid;
        self.grid
            .nodes
            .par_iter_mut()
            .with_min_len(NODES_PER_TASK)
            .zip(water.nodes.par_iter_mut())
            .for_each(|(n, w)| {
                if w.mass > cut {
                    w.velocity_old = w.momentum / w.mass;
                    w.force += g * w.mass;
                    n.force += g * w.partial_mass;
                } else {
                    let (free, area, volume) = (w.free, w.solid_area, w.solid_volume);
                    *w = WaterNode::default();
                    w.free = free;
                    w.solid_area = area;
                    w.solid_volume = volume;
                }
                let f = &mut w.free;
                if f.mass > cut {
                    f.velocity_old = f.momentum / f.mass;
                    f.force += g * f.mass;
                } else {
                    *f = FreeWaterNode::default();
                }
                if n.mass > 0.0 && w.free.mass > 0.0 {
                    let (mut vs, mut vw, mut vf) =
                        (n.velocity_old, w.velocity_old, w.free.velocity_old);
                    interface::bond(n.mass, w, 0.0, &mut vs, &mut vw, &mut vf);
                    n.velocity_old = vs;
                    w.velocity_old = vw;
                    w.free.velocity_old = vf;
                }
            });
    }

    /// All velocities at the end of the step: solid and pore water with the drag implicit,
    /// the free water alone, then the interface condition (module docs).
    #[inline(never)]
    pub(crate) fn drag_integrate(&mut self, dt: f64) {
        let water = &mut self.water.as_mut().expect("two-phase plan").grid;
        self.grid
            .nodes
            .par_iter_mut()
            .with_min_len(NODES_PER_TASK)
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
                let f = &mut w.free;
                if f.mass > 0.0 {
                    f.velocity = f.velocity_old + f.force * (dt / f.mass);
                    if ms > 0.0 {
                        let (mut vs, mut vw, mut vf) = (n.velocity, w.velocity, w.free.velocity);
                        interface::bond(ms, w, dt, &mut vs, &mut vw, &mut vf);
                        n.velocity = vs;
                        w.velocity = vw;
                        w.free.velocity = vf;
                    }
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
        water.free_stuck.clear();
        water.free_stuck.resize(cache.nodes.len(), false);
        for r in 0..cache.nodes.len() {
            let k = cache.nodes[r] as usize;
            let conds = &cache.conds[cache.conds_of(r)];
            let w = &mut water.nodes[k];
            if w.mass > 0.0 {
                apply_all_water(conds, &mut w.velocity_old);
            }
            if w.free.mass > 0.0 {
                apply_all_water(conds, &mut w.free.velocity_old);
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
            let conds = &cache.conds[cache.conds_of(r)];
            let w = &mut water.nodes[k];
            if w.mass > 0.0 {
                water.stuck[r] = apply_all_water(conds, &mut w.velocity);
            }
            if w.free.mass > 0.0 {
                water.free_stuck[r] = apply_all_water(conds, &mut w.free.velocity);
            }
        }
    }

    /// Water contact on the MUSL-remapped water velocities (a node that stuck stays stuck, as
    /// for the solid: `Mpm::remap_contact`).
    #[inline(never)]
    pub(crate) fn water_remap_contact(&mut self) {
        let cache = &self.contact_cache;
        let ws = self.water.as_mut().expect("two-phase plan");
        let (free_field, water) = (ws.setup.free_field, &mut ws.grid);
        for r in 0..cache.nodes.len() {
            let k = cache.nodes[r] as usize;
            let conds = &cache.conds[cache.conds_of(r)];
            let w = &mut water.nodes[k];
            if w.mass > 0.0 {
                if water.stuck[r] {
                    w.velocity = SVector::zeros();
                } else {
                    apply_all_water(conds, &mut w.velocity);
                    if free_field {
                        no_wall_inflow(conds, &self.grid.nodes[k].velocity, &mut w.velocity);
                    }
                }
            }
            if w.free.mass > 0.0 {
                if water.free_stuck[r] {
                    w.free.velocity = SVector::zeros();
                } else {
                    apply_all_water(conds, &mut w.free.velocity);
                }
            }
        }
    }
}
