//! Free water against saturated soil: the interface condition between the free-water field
//! and the soil's fields on the nodes they share, and the exchange of water between the free
//! water points and the pores through that interface. Only with
//! `numerics.mpm.free_water_field = true` (`MpmNumerics::free_water_field` says why it is not
//! the default); without it the free water shares the pore water's field (`transfer.rs`) and
//! nothing here runs.
//!
//! **Why two water fields.** With one water velocity per node shared by the pore water and
//! the free water (the committed formulation up to 0c6a781), the water velocity is continuous
//! across the soil's surface; but the interstitial velocity of the pore water is not the free
//! water's: mass conservation across a surface that moves with the grains (velocity v_s)
//! asks for `(v_f − v_s)·ν = n (v_w − v_s)·ν`, so where water flows into the pores at a flux
//! q the pore water moves at q/n and the free water at q. A shared nodal field smears that
//! jump over the interface nodes, and the free-water points there take the difference as
//! their own divergence: they expanded to ρ/ρ0 = 0.5 and the driver stopped the run
//! (rzadkiewicz-2d at 0.71 s, submerged-column-2d with k = 1e-3 m/s at 1.43 s). Here the free
//! water has its own field (`grid.rs`), its density follows that field's divergence only, and
//! the two meet through the condition below: a Bardenhagen et al. (2000) multi-velocity-field
//! contact between the free water and the saturated mixture, with the impenetrability of two
//! solids replaced by the flux continuity of a permeable surface.
//!
//! **The interface condition** (per node that carries free water and solid). The normal
//! ν is the direction of `A_s V_f − A_f V_s`, minus the gradient of the soil's volume share
//! `V_s/(V_s + V_f)` (out of the soil, into the free water; the stash's choice, and the
//! two-body form of Bardenhagen's mass-gradient normal): where a wall truncates both
//! bodies' stencils, their area vectors take a wall component in proportion to their
//! volumes, which cancels here (measured with `A_s − A_f` instead, Nairn 2013's mean of the
//! two normals: tilted by 56° at the corner nodes of a column under water, and the at-rest
//! column's water ran at 9 mm/s). The
//! mixture's volume-flux velocity `v_m = (1 − n̄) v_s + n̄ v_w`, `n̄ = M̄_w/M_w` the node's
//! porosity (0 where the node has no pore water: a dry solid is impermeable), is the
//! velocity whose normal component the free water must share (mass balance above, for any
//! direction of the flow):
//!
//! ```text
//! v_f·ν = v_m·ν          (normal components, in compression and in tension alike)
//! ```
//!
//! Tangentially the free water slips (its boundary layer is unresolved, as at the walls).
//! The condition is imposed by an impulse `J ν` on the free water and `−J ν` on the soil,
//! so momentum is conserved. The soil takes it as a surface traction: on the mixture's
//! balance and on the pore water's (per unit volume of water, eq. 12/n: the whole traction,
//! as a drained boundary's water pressure), through the same implicit drag solve as the
//! step, whose response to a unit impulse is
//! `δs = (1 − M̄_w/A)/(M_s + M̄_w dt Q/A)`, `δw = (1 + dt Q δs)/A`, `A = M_w + dt Q`
//! (drained limit: δs = (1 − n)/M_s, the grains' share; undrained: δs = δw = 1/(M_s + M̄_w)).
//! With `β = (1 − n̄) δs + n̄ δw`, `J = (v_m·ν − v_f·ν)/(1/M_f + β)` solves the condition
//! exactly. In still water the mixture's and the free water's boundary forces at a shared
//! node are equal and opposite, and J cancels them: the at-rest test is unchanged.
//!
//! **The exchange.** Single-point pore water is not carried by points: a saturated point's
//! water is `n V` with `n = 1 − (1 − n0)/J`, and what flows out of (into) the pores leaves
//! (enters) the model through the pore-pressure equation. Summed over the saturated points,
//! that equation (eq. 3–5, `ṗ_w = −(K_w/n)[(1 − n)∇·v_s + n ∇·v_w]`, with `V̇ = V ∇·v_s`)
//! gives exactly, to first order in dt,
//!
//! ```text
//! d/dt Σ_p n V (1 + p_w/K_w) = −Σ_i (v_w,i − v_s,i)·A_n,i ,   A_n,i = Σ_p n_p V_p ∇N_ip
//! ```
//!
//! (`Σ_p V_p ∇·v_p = Σ_i v_i·Σ_p V_p ∇N_ip`): the outflow of the pores is a sum over nodes.
//! The surface terms sit on the nodes whose stencils cross the soil's surface, a band of
//! two node rows, and only the outer row reaches the free-water points' stencils (measured
//! in `tests/free_water_exchange.rs`: the inner row held 8–10 % of a consolidating layer's
//! outflow). So a node with pore water and no free water hands its term to the neighbour it
//! faces, `i + round(A_n,i/|A_n,i|)` per axis (the next node out of the soil), if that one
//! carries free water. Each node's term is then given to (taken from) the free-water points
//! of its stencil, each in proportion to its share `N_ip V_p / V_f,i` of the node's free
//! water, as mass at the point's own density (its volume grows with its mass, its pressure
//! is unchanged). So the water's volume `Σ_free m/ρ_w + Σ_sat n V (1 + p_w/K_w)` is
//! conserved, to first order, but for what flows through soil surfaces that face no free
//! water (walls, where the normal flow vanishes but for a grain skeleton leaving the wall; a
//! soil surface in air) and for what a free-water point at its least mass
//! ([`MIN_FREE_MASS`] of its seeded mass; points are never deleted) cannot give: both are
//! counted in the report's fact `water_exchange_unmatched_m3` (m³, m² per unit width in 2D).
//!
//! **What this does not do**: tie the free water's pressure to the pores'. Free water that
//! the soil closes over has its velocity set by the soil around it and no free water to push
//! against; its pressure continuity with the pores is the next stage's (`super::equalise`).

use super::Carrier;
use crate::grid::Layout;
use crate::parallel::{NODES_PER_TASK, POINTS_PER_TASK};
use crate::solver::Mpm;
use nalgebra::SVector;
use rayon::prelude::*;

use super::grid::WaterNode;

/// Least mass a free-water point keeps, in units of its seeded mass ρ_w dp^D: water drawn
/// into the pores past it is not taken (and is counted as unmatched).
pub const MIN_FREE_MASS: f64 = 0.01;

/// The soil's velocities `(δs, δw)` per unit impulse on the mixture's and the pore water's
/// balances of a node (module docs), for solid mass `ms`, the node's pore water `w` and the
/// drag taken over `dt` (0: the start-of-step velocities, no drag acts).
#[inline]
fn response<const D: usize>(ms: f64, w: &WaterNode<D>, dt: f64) -> (f64, f64) {
    if w.mass <= 0.0 {
        return (1.0 / ms, 0.0);
    }
    let a = w.mass + dt * w.drag;
    let ds = (1.0 - w.partial_mass / a) / (ms + w.partial_mass * dt * w.drag / a);
    (ds, (1.0 + dt * w.drag * ds) / a)
}

/// The interface condition on one node (module docs) for the solid velocity `vs`, the pore
/// water's `vw` and the free water's `vf`: their normal flux velocities made equal by one
/// impulse along ν. The caller has checked that the node carries solid (`ms > 0`) and free
/// water. Nothing happens where the two bodies' area vectors cancel (no interface normal).
#[inline]
pub(crate) fn bond<const D: usize>(
    ms: f64,
    w: &WaterNode<D>,
    dt: f64,
    vs: &mut SVector<f64, D>,
    vw: &mut SVector<f64, D>,
    vf: &mut SVector<f64, D>,
) {
    let normal = w.solid_area * w.free.volume - w.free.area * w.solid_volume;
    let len = normal.norm();
    if len.is_nan() || len <= 0.0 {
        return;
    }
    let nu = normal / len;
    let n = if w.mass > 0.0 {
        w.partial_mass / w.mass
    } else {
        0.0
    };
    let (ds, dw) = response(ms, w, dt);
    let beta = (1.0 - n) * ds + n * dw;
    let mixture = ((1.0 - n) * vs.dot(&nu)) + n * vw.dot(&nu);
    let j = (mixture - vf.dot(&nu)) / (1.0 / w.free.mass + beta);
    *vf += nu * (j / w.free.mass);
    *vs -= nu * (j * ds);
    if w.mass > 0.0 {
        *vw -= nu * (j * dw);
    }
}

/// The node a surface node hands its outflow to: one step along each axis on which its
/// pore area vector `a` has at least half its length (the nearest lattice direction), or
/// `None` at the grid's edge or for a zero vector.
#[inline]
fn facing<const D: usize>(k: usize, a: &SVector<f64, D>, layout: &Layout<D>) -> Option<usize> {
    let len = a.norm();
    if len.is_nan() || len <= 0.0 {
        return None;
    }
    let mut r = k;
    let mut target = k as i64;
    for ax in 0..D {
        let i = (r / layout.stride[ax]) as i64;
        r %= layout.stride[ax];
        let step = (a[ax] / len).round() as i64;
        if i + step < 0 || i + step >= layout.n[ax] as i64 {
            return None;
        }
        target += step * layout.stride[ax] as i64;
    }
    (target != k as i64).then_some(target as usize)
}

impl<const D: usize> Mpm<D> {
    /// The exchange of water through the interface over this step (module docs): per node the
    /// pores' outflow `(v_w,i − v_s,i)·A_n,i`, handed on by the nodes that carry no free water
    /// to the node they face; per free-water point `Δm = ρ_w dt Σ_i N_ip V_p e_i / V_f,i`,
    /// with its volume scaled with its mass.
    #[inline(never)]
    pub(crate) fn water_exchange(&mut self, dt: f64) {
        let inv = self.inv_dx;
        let (grid, stencils) = (&self.grid, &self.stencils);
        let layout = grid.layout;
        let ws = self.water.as_mut().expect("two-phase plan");
        let (setup, wnodes) = (&ws.setup, &ws.grid.nodes);
        let (rho_w, floor) = (setup.water_density, MIN_FREE_MASS * setup.free_point_mass);
        // 1. Per node: its own outflow and, for a node without free water, where it goes.
        let outflow = &mut ws.node_outflow;
        outflow.clear();
        outflow.par_extend(
            grid.nodes
                .par_iter()
                .with_min_len(NODES_PER_TASK)
                .zip(wnodes.par_iter())
                .map(|(n, w)| {
                    if w.mass > 0.0 {
                        (w.velocity - n.velocity).dot(&w.pore_area)
                    } else {
                        0.0
                    }
                }),
        );
        let target = &mut ws.node_target;
        target.clear();
        target.par_extend(
            wnodes
                .par_iter()
                .with_min_len(NODES_PER_TASK)
                .enumerate()
                .map(|(k, w)| {
                    if w.mass > 0.0 && w.free.volume == 0.0 {
                        facing(k, &w.pore_area, &layout).map_or(u32::MAX, |t| t as u32)
                    } else {
                        u32::MAX
                    }
                }),
        );
        // 2. Per node with free water: its own outflow and what its neighbours hand it, in a
        //    fixed neighbour order (deterministic).
        let exchange = &mut ws.node_exchange;
        exchange.clear();
        exchange.par_extend(
            wnodes
                .par_iter()
                .with_min_len(NODES_PER_TASK)
                .enumerate()
                .map(|(k, w)| {
                    if w.free.volume == 0.0 {
                        return 0.0;
                    }
                    let mut e = outflow[k];
                    for_each_neighbour(k, &layout, |j| {
                        if target[j] == k as u32 {
                            e += outflow[j];
                        }
                    });
                    e
                }),
        );
        // What no free water takes: the outflow of nodes without free water that face none.
        let mut unmatched = 0.0;
        for (j, w) in wnodes.iter().enumerate() {
            if w.mass > 0.0 && w.free.volume == 0.0 && outflow[j] != 0.0 {
                let t = target[j];
                if t == u32::MAX || wnodes[t as usize].free.volume == 0.0 {
                    unmatched += outflow[j] * dt;
                }
            }
        }
        // 3. Per free-water point: its share of its nodes' exchange.
        let exchange = &ws.node_exchange;
        let st = &mut self.store;
        let (pos, phase, material) = (&st.position, &st.phase, &st.material);
        let short = &mut ws.exchange_scratch;
        short.resize(st.mass.len(), 0.0);
        st.mass
            .par_iter_mut()
            .with_min_len(POINTS_PER_TASK)
            .zip(st.volume.par_iter_mut())
            .zip(short.par_iter_mut())
            .enumerate()
            .for_each(|(p, ((m, v), short))| {
                *short = 0.0;
                if setup.carrier(phase[p], material[p]) != Carrier::Water {
                    return;
                }
                let xi = pos[p] * inv;
                let mut share = 0.0;
                stencils[p].for_each(&layout, 0, inv, &xi, |k, w, _, _| {
                    let vf = wnodes[k].free.volume;
                    if vf > 0.0 {
                        share += w * exchange[k] / vf;
                    }
                });
                if share == 0.0 {
                    return;
                }
                let dm = rho_w * dt * *v * share;
                let new = (*m + dm).max(floor.min(*m));
                *short = (new - (*m + dm)) / rho_w;
                *v *= new / *m;
                *m = new;
            });
        // In point order, so the sum is the same whatever the thread count.
        let shortfall: f64 = short.iter().sum();
        ws.exchange_unmatched += unmatched + shortfall;
    }
}

/// Call `f(j)` for the 3^D − 1 lattice neighbours `j` of node `k` inside the grid box, in a
/// fixed order.
#[inline]
fn for_each_neighbour<const D: usize>(k: usize, layout: &Layout<D>, mut f: impl FnMut(usize)) {
    let mut idx = [0i64; D];
    let mut r = k;
    for ax in 0..D {
        idx[ax] = (r / layout.stride[ax]) as i64;
        r %= layout.stride[ax];
    }
    let count = 3usize.pow(D as u32);
    'next: for c in 0..count {
        let mut code = c;
        let mut j = 0i64;
        let mut centre = true;
        for ax in 0..D {
            let off = (code % 3) as i64 - 1;
            code /= 3;
            let i = idx[ax] + off;
            if i < 0 || i >= layout.n[ax] as i64 {
                continue 'next;
            }
            centre &= off == 0;
            j += i * layout.stride[ax] as i64;
        }
        if !centre {
            f(j as usize);
        }
    }
}
