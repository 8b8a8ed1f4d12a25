//! Pressure continuity between the free water and the pores: each free-water point next to
//! saturated soil exchanges water with the pores around it at the Darcy rate of the pressure
//! difference between them, integrated exactly over the step. The second half of the free
//! water's interface with the soil (`super::interface` has the first: the flux condition
//! and the pores' own outflow).
//!
//! **Why.** The interface condition makes the free water's *normal velocity* follow the
//! mixture's volume flux, and the exchange hands the free water what the pore-pressure
//! equation lets out of the pores. Neither ties the free water's *pressure* to the pores':
//! a free-water point that the soil closes over has its velocity set by the soil around it
//! and no path for its water, so its pressure departs from the pores' without limit.
//! Measured on submerged-column-2d (dp 0.005, k = 1e-4 m/s, free-water field, main adb4da8):
//! free-water point 3101, inside the sand at the left wall (0.015, 0.100) m, with 99 % of
//! its nodes' volume soil, had given all but 1 % of its mass to the dilating sand
//! (`MIN_FREE_MASS`), and its nodal field (free tangentially, its own mass 1e-3 of the
//! node's) diverged at +10 s⁻¹: it expanded at a pressure of −14.9 MPa (the stress held at
//! cavitation) beside pores at −0.8…+1.0 kPa, to ρ/ρ0 = 0.4999 and the driver stopped the run
//! at 1.406 s; in the earlier build a point trapped under the toe was squeezed to 2.04 ρ0 at
//! 13.9 MPa the same way. At a permeable interface between free fluid and a porous medium
//! the fluid pressure is continuous (open pores: Deresiewicz & Skalak 1963; Biot's drained
//! boundary, the Terzaghi test's u = 0): water flows between the two at the Darcy rate until
//! they agree, which for a pocket of one point is a time of order
//! `ρ_w g ℓ V/(K_w k a)` ≈ 3e-5 s here, one or two steps.
//!
//! **The exchange.** For free-water point p, with the nodes i of its stencil, its share of a
//! node's free water `s_ip = N_ip V_p/V_f,i` (as in the exchange), the nodes' pore volume
//! `P_i = Σ_q N_iq n_q V_q` and excess pore pressure times it `E_i = Σ_q N_iq n_q V_q e_q`
//! (saturated points q, `e = p_w − ρ_w |g| (h − z)` the excess over hydrostatic at the
//! point's own height, so that still water exchanges nothing):
//!
//! ```text
//! P_p = Σ_i s_ip P_i                    pore volume the point meets
//! ē_p = Σ_i s_ip E_i / P_p              their mean excess pressure
//! S_f = V_p/K_w,  S_s = P_p/K_w         the two storages (volume per pressure)
//! C_p = (k/(ρ_w g)) · a_p/ℓ             Darcy conductance, a_p/ℓ = 2D φ_p V_p^((D−2)/D)
//! ΔV  = (e_p − ē_p) S_f S_s/(S_f + S_s) · (1 − exp(−C_p dt (1/S_f + 1/S_s)))
//! ```
//!
//! `ΔV` (m³, m² per unit width in 2D) leaves the point (enters it if negative): the exact
//! solution over dt of two storages joined by a conductance, so it never overshoots the
//! common pressure whatever the step. `a_p/ℓ` is the surface over the distance of a pocket
//! of the point's volume (its 2D faces at a distance of its size; the 2D potential flow out
//! of a circular cavity into the stencil's ring gives 2π/ln 4 ≈ 4.5 against this 4), times
//! the share of that surface the soil closes over, `clamp(2 φ_p − 1, 0, 1)` with
//! `φ_p = Σ_i N_ip V_s,i/(V_s,i + V_f,i)` the soil's share of the point's surroundings: 0 in
//! open water and up to a plane interface (φ ≤ ½), 1 inside the soil. Why not φ itself: at
//! a plane interface the grid already carries the Darcy flow between the pores and the free
//! water (the pores' outflow, `super::interface`), and a second path there doubles it;
//! measured in `tests/free_water_exchange.rs` with the weight φ, the free water next to a
//! consolidating layer took 23–33 % of u0 as excess pressure (7.4, 6.1, 5.3 % without the
//! term); with `2φ − 1` that test gives the numbers it gave without the term, to the printed
//! digit, and the pockets of `tests/trapped_free_water.rs` follow their pores' pressure. `k/(ρ_w g) = P_p/Σ_i s_ip Q_i` from the nodes' drag coefficients. The
//! point keeps its volume and gives mass `ρ_p ΔV`, so its pressure falls by `K_w ΔV/V_p` (the
//! same law as its pressure rate `ṗ = −K_w ∇·v`); node i receives `ΔV s_ip P_i/P_p`, and each
//! saturated point q of its stencil the share `N_iq n_q V_q/P_i` of it, as a pore-pressure
//! rise `K_w ΔV_q/(n_q V_q)` (its pore water content `n V (1 + p_w/K_w)` grows by ΔV_q). So
//! the water volume of `super::interface` is conserved exactly, to first order in the
//! pressures. A point gives at most all but [`MIN_FREE_MASS_EQUALISED`] of its seeded mass
//! (it is never deleted); what it cannot give stays in it.

use super::Carrier;
use crate::parallel::POINTS_PER_TASK;
use crate::solver::Mpm;
use rayon::prelude::*;

/// Least mass a free-water point keeps when it gives its excess water to the pores, in units
/// of its seeded mass: small enough that a point squeezed to nothing by the soil has given
/// practically all of its water (its density follows its pressure whatever its mass).
pub const MIN_FREE_MASS_EQUALISED: f64 = 1e-9;

/// Scratch of the pressure exchange: per node the pore volume, the pore volume times the
/// excess pore pressure and the volume delivered to the pores; per point the volume it gave.
#[derive(Clone, Debug, Default)]
pub struct EqualiseScratch {
    pub pore_volume: Vec<f64>,
    pub pore_excess: Vec<f64>,
    pub delivered: Vec<f64>,
    pub given: Vec<f64>,
}

impl EqualiseScratch {
    pub fn heap_bytes(&self) -> usize {
        8 * (self.pore_volume.capacity()
            + self.pore_excess.capacity()
            + self.delivered.capacity()
            + self.given.capacity())
    }
}

/// The share of a free-water point's surface that the soil closes over, from the soil's
/// share φ of its surroundings (module docs): 0 up to a plane interface (φ ≤ ½), whose
/// flow the grid resolves, 1 for a point inside the soil.
#[inline]
fn closed_share(soil: f64) -> f64 {
    (2.0 * soil - 1.0).clamp(0.0, 1.0)
}

impl<const D: usize> Mpm<D> {
    /// The pressure exchange of this step (module docs).
    #[inline(never)]
    pub(crate) fn water_equalise(&mut self, dt: f64) {
        let inv = self.inv_dx;
        let (grid, stencils) = (&self.grid, &self.stencils);
        let layout = grid.layout;
        let ws = self.water.as_mut().expect("two-phase plan");
        let (setup, wnodes, sc) = (&ws.setup, &ws.grid.nodes, &mut ws.equalise);
        let kw = setup.bulk_modulus;
        let (level, rho_w_g) = (setup.level, setup.water_density * setup.gravity);
        let floor = MIN_FREE_MASS_EQUALISED * setup.free_point_mass;
        let st = &mut self.store;
        let n_points = st.len();
        let pore = st.pore_pressure.as_mut().expect("allocated in new");
        let porosity = st.porosity.as_deref().expect("allocated in new");
        let (pos, phase, material) = (&st.position, &st.phase, &st.material);
        let saturated =
            |p: usize| matches!(setup.carrier(phase[p], material[p]), Carrier::Saturated(_));

        // 1. The nodes' pore volume and excess pore pressure, serially in point order.
        let len = grid.nodes.len();
        for v in [&mut sc.pore_volume, &mut sc.pore_excess, &mut sc.delivered] {
            v.clear();
            v.resize(len, 0.0);
        }
        for q in 0..n_points {
            if !saturated(q) {
                continue;
            }
            let nv = porosity[q] * st.volume[q];
            let e = nv * (pore[q] - rho_w_g * (level - pos[q][D - 1]));
            let xi = pos[q] * inv;
            let (pv, pe) = (&mut sc.pore_volume, &mut sc.pore_excess);
            stencils[q].for_each(&layout, 0, inv, &xi, |k, w, _, _| {
                pv[k] += w * nv;
                pe[k] += w * e;
            });
        }

        // 2. Per free-water point: the volume it gives (mass at fixed volume, pressure).
        let (pv, pe) = (&sc.pore_volume, &sc.pore_excess);
        sc.given.resize(n_points, 0.0);
        let dims = D as f64;
        st.mass
            .par_iter_mut()
            .with_min_len(POINTS_PER_TASK)
            .zip(st.volume.par_iter())
            .zip(st.density.par_iter_mut())
            .zip(pore.par_iter_mut())
            .zip(st.pressure.par_iter_mut())
            .zip(st.stress.as_mut().expect("allocated in new").par_iter_mut())
            .zip(sc.given.par_iter_mut())
            .enumerate()
            .for_each(|(p, ((((((m, v), rho), pw), pres), sig), given))| {
                *given = 0.0;
                if setup.carrier(phase[p], material[p]) != Carrier::Water {
                    return;
                }
                let xi = pos[p] * inv;
                let (mut pores, mut excess, mut drag, mut soil) = (0.0, 0.0, 0.0, 0.0);
                stencils[p].for_each(&layout, 0, inv, &xi, |k, w, _, _| {
                    let wn = &wnodes[k];
                    let vf = wn.free.volume;
                    if vf > 0.0 && pv[k] > 0.0 {
                        let s = w * *v / vf;
                        pores += s * pv[k];
                        excess += s * pe[k];
                        drag += s * wn.drag;
                    }
                    let all = wn.solid_volume + vf;
                    if all > 0.0 {
                        soil += w * wn.solid_volume / all;
                    }
                });
                if pores <= 0.0 || drag <= 0.0 {
                    return;
                }
                let e_free = *pw - rho_w_g * (level - pos[p][D - 1]);
                let e_pores = excess / pores;
                let (sf, ss) = (*v / kw, pores / kw);
                let conductance =
                    (pores / drag) * 2.0 * dims * closed_share(soil) * v.powf((dims - 2.0) / dims);
                let rate = conductance * dt * (1.0 / sf + 1.0 / ss);
                let mut dv = (e_free - e_pores) * sf * ss / (sf + ss) * (-(-rate).exp_m1());
                // Mass at the point's own density; it keeps at least `floor`.
                let r = *m / *v;
                if *m - r * dv < floor {
                    dv = (*m - floor) / r;
                }
                if dv == 0.0 {
                    return;
                }
                *m -= r * dv;
                *rho = *m / *v;
                let before = pw.max(super::CAVITATION_PRESSURE);
                *pw -= kw * dv / *v;
                let after = pw.max(super::CAVITATION_PRESSURE);
                for a in 0..D {
                    sig[(a, a)] -= after - before;
                }
                *pres = after;
                *given = dv;
            });

        // 3. The given volume to the nodes, in proportion to the pore volume the point met
        //    there (serially in point order: deterministic).
        for p in 0..n_points {
            let dv = sc.given[p];
            if dv == 0.0 {
                continue;
            }
            let xi = pos[p] * inv;
            let v = st.volume[p];
            let mut pores = 0.0;
            stencils[p].for_each(&layout, 0, inv, &xi, |k, w, _, _| {
                let vf = wnodes[k].free.volume;
                if vf > 0.0 && pv[k] > 0.0 {
                    pores += w * v / vf * pv[k];
                }
            });
            let del = &mut sc.delivered;
            stencils[p].for_each(&layout, 0, inv, &xi, |k, w, _, _| {
                let vf = wnodes[k].free.volume;
                if vf > 0.0 && pv[k] > 0.0 {
                    del[k] += dv * w * v / vf * pv[k] / pores;
                }
            });
        }

        // 4. Each saturated point's share of its nodes' delivery, as pore pressure.
        let del = &sc.delivered;
        pore.par_iter_mut()
            .with_min_len(POINTS_PER_TASK)
            .enumerate()
            .for_each(|(q, pw)| {
                if !saturated(q) {
                    return;
                }
                let xi = pos[q] * inv;
                let mut rise = 0.0;
                stencils[q].for_each(&layout, 0, inv, &xi, |k, w, _, _| {
                    if del[k] != 0.0 {
                        rise += w * del[k] / pv[k];
                    }
                });
                *pw += kw * rise;
            });
    }
}
