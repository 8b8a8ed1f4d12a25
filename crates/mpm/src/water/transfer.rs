//! Particle ↔ grid transfers of the two-phase step: the P2G of both fields (solid mass and
//! momentum, mixture force; water masses, momentum, force and drag coefficient), the G2P of
//! both velocities (FLIP/PIC blend per field) and the MUSL remap of both momenta. One walk of
//! each point's stencil serves both fields (`Stencil::for_each_mut2`/`for_each_ref2`); the
//! scatter is the coloured deterministic one of `transfer.rs`.
//!
//! What a point gives each field ([`Carrier`]; the nodal sums are listed in [`super::grid`]):
//! * dry: solid mass m, momentum m v, force −V σ ∇N, solid area V ∇N;
//! * saturated: solid m_s = m (1 − n0) ρ_s/ρ_sat, momentum m_s v_s, mixture force
//!   −V (σ′ − p_w I) ∇N, solid area V ∇N; pore water M_w += ρ_w V, M̄_w += n ρ_w V,
//!   Q += V n ρ_w g/k, momentum ρ_w V v_w, force V p_w ∇N, pore area n V ∇N;
//! * water: free water only: M_f += m, V_f += V, area V ∇N, momentum m v, force −V σ ∇N.
//!
//! A soil point moves with the solid grid velocity, a water point with the free water's.

use super::{interface, Carrier};
use crate::p2g::stress_block;
use crate::parallel::{NODES_PER_TASK, POINTS_PER_HEAVY_TASK};
use crate::solver::Mpm;
use crate::transfer::scatter2;
use nalgebra::SVector;
use rayon::prelude::*;

impl<const D: usize> Mpm<D> {
    #[inline(never)]
    pub(crate) fn p2g_two_phase(&mut self) {
        let inv = self.inv_dx;
        let st = &self.store;
        let stencils = &self.stencils;
        let stress = st.stress.as_deref().expect("allocated in new");
        let pore = st.pore_pressure.as_deref().expect("allocated in new");
        let water_velocity = st.water_velocity.as_deref().expect("allocated in new");
        let porosity = st.porosity.as_deref().expect("allocated in new");
        let layout = self.grid.layout;
        let ws = self.water.as_mut().expect("two-phase plan");
        let setup = &ws.setup;
        ws.grid.reset(self.grid.nodes.len());
        scatter2(
            &mut self.grid,
            &mut ws.grid.nodes,
            &self.slabs,
            |p, chunk, wchunk, row_offset| {
                let xi = st.position[p] * inv;
                let vol = st.volume[p];
                let v = st.velocity[p];
                match setup.carrier(st.phase[p], st.material[p]) {
                    Carrier::Dry => {
                        let m = st.mass[p];
                        let a = stress_block::<D>(&stress[p]) * (-vol);
                        stencils[p].for_each_mut2(
                            chunk,
                            wchunk,
                            &layout,
                            row_offset,
                            inv,
                            &xi,
                            |node, wn, w, g, _| {
                                let wm = w * m;
                                node.mass += wm;
                                node.momentum += v * wm;
                                node.force += a * g;
                                wn.solid_area += g * vol;
                                wn.solid_volume += w * vol;
                            },
                        );
                    }
                    Carrier::Saturated(pw) => {
                        let ms = st.mass[p] * pw.solid_fraction;
                        let n = porosity[p];
                        let mw = pw.water_density * vol;
                        let mwn = n * mw;
                        let q = n * pw.drag * vol;
                        let u = water_velocity[p];
                        let mut total = stress_block::<D>(&stress[p]);
                        for k in 0..D {
                            total[(k, k)] -= pore[p];
                        }
                        let a = total * (-vol);
                        let fw = vol * pore[p];
                        let nv = n * vol;
                        stencils[p].for_each_mut2(
                            chunk,
                            wchunk,
                            &layout,
                            row_offset,
                            inv,
                            &xi,
                            |node, wn, w, g, _| {
                                let wms = w * ms;
                                node.mass += wms;
                                node.momentum += v * wms;
                                node.force += a * g;
                                let wmw = w * mw;
                                wn.mass += wmw;
                                wn.partial_mass += w * mwn;
                                wn.drag += w * q;
                                wn.momentum += u * wmw;
                                wn.force += g * fw;
                                wn.pore_area += g * nv;
                                wn.solid_area += g * vol;
                                wn.solid_volume += w * vol;
                            },
                        );
                    }
                    Carrier::Water if !setup.free_field => {
                        // The shared field: the water point's mass and force on the pore
                        // water's field and on the mixture.
                        let m = st.mass[p];
                        let a = stress_block::<D>(&stress[p]) * (-vol);
                        stencils[p].for_each_mut2(
                            chunk,
                            wchunk,
                            &layout,
                            row_offset,
                            inv,
                            &xi,
                            |node, wn, w, g, _| {
                                let f = a * g;
                                node.force += f;
                                let wm = w * m;
                                wn.mass += wm;
                                wn.partial_mass += wm;
                                wn.momentum += v * wm;
                                wn.force += f;
                            },
                        );
                    }
                    Carrier::Water => {
                        let m = st.mass[p];
                        let a = stress_block::<D>(&stress[p]) * (-vol);
                        stencils[p].for_each_mut2(
                            chunk,
                            wchunk,
                            &layout,
                            row_offset,
                            inv,
                            &xi,
                            |_, wn, w, g, _| {
                                let f = &mut wn.free;
                                let wm = w * m;
                                f.mass += wm;
                                f.volume += w * vol;
                                f.area += g * vol;
                                f.momentum += v * wm;
                                f.force += a * g;
                            },
                        );
                    }
                }
            },
        );
    }

    /// G2P of both fields: per field `v ← θ (v + Σ N Δv_i) + (1 − θ) Σ N v_i` (FLIP/PIC blend,
    /// the one-phase rule), and the move velocity of the point's own field.
    #[inline(never)]
    pub(crate) fn g2p_two_phase(&mut self) {
        let inv = self.inv_dx;
        let theta = self.num.flip_fraction;
        let (grid, stencils) = (&self.grid, &self.stencils);
        let ws = self.water.as_ref().expect("two-phase plan");
        let (setup, wnodes) = (&ws.setup, &ws.grid.nodes);
        let free_field = setup.free_field;
        if self.num.damping > 0.0 && self.num.damping_on == crate::numerics::DampingOn::Points {
            self.v_before_g2p.clone_from(&self.store.velocity);
        }
        let st = &mut self.store;
        let n = st.len();
        self.v_move.resize(n, SVector::zeros());
        let (pos, phase, material) = (&st.position, &st.phase, &st.material);
        let water_velocity = st.water_velocity.as_mut().expect("allocated in new");
        st.velocity
            .par_iter_mut()
            .with_min_len(POINTS_PER_HEAVY_TASK)
            .zip(water_velocity.par_iter_mut())
            .zip(self.v_move.par_iter_mut())
            .enumerate()
            .for_each(|(p, ((v, u), vm))| {
                let xi = pos[p] * inv;
                let mut vg = SVector::<f64, D>::zeros();
                let mut dv = SVector::<f64, D>::zeros();
                match setup.carrier(phase[p], material[p]) {
                    Carrier::Dry => {
                        stencils[p].for_each_ref(
                            &grid.nodes,
                            &grid.layout,
                            inv,
                            &xi,
                            |node, w, _, _| {
                                vg += node.velocity * w;
                                dv += (node.velocity - node.velocity_old) * w;
                            },
                        );
                        *v = (*v + dv) * theta + vg * (1.0 - theta);
                        *vm = vg;
                    }
                    Carrier::Saturated(_) => {
                        let mut ug = SVector::<f64, D>::zeros();
                        let mut du = SVector::<f64, D>::zeros();
                        stencils[p].for_each_ref2(
                            &grid.nodes,
                            wnodes,
                            &grid.layout,
                            inv,
                            &xi,
                            |node, wn, w, _, _| {
                                vg += node.velocity * w;
                                dv += (node.velocity - node.velocity_old) * w;
                                ug += wn.velocity * w;
                                du += (wn.velocity - wn.velocity_old) * w;
                            },
                        );
                        *v = (*v + dv) * theta + vg * (1.0 - theta);
                        *u = (*u + du) * theta + ug * (1.0 - theta);
                        *vm = vg;
                    }
                    Carrier::Water => {
                        let field = |wn: &super::WaterNode<D>| {
                            if free_field {
                                (wn.free.velocity, wn.free.velocity_old)
                            } else {
                                (wn.velocity, wn.velocity_old)
                            }
                        };
                        stencils[p].for_each_in(wnodes, &grid.layout, inv, &xi, |wn, w, _, _| {
                            let (new, old) = field(wn);
                            vg += new * w;
                            dv += (new - old) * w;
                        });
                        *v = (*v + dv) * theta + vg * (1.0 - theta);
                        *u = *v;
                        *vm = vg;
                    }
                }
            });
    }

    /// MUSL for the three fields: nodal momenta from the updated particle velocities (solid
    /// with m_s, pore water with ρ_w V, free water with the water point's m, as in P2G), then
    /// v = momentum/mass, and the interface condition on them (`super::interface`).
    #[inline(never)]
    pub(crate) fn remap_two_phase(&mut self, dt: f64) {
        let inv = self.inv_dx;
        let st = &self.store;
        let stencils = &self.stencils;
        let water_velocity = st.water_velocity.as_deref().expect("allocated in new");
        let layout = self.grid.layout;
        let ws = self.water.as_mut().expect("two-phase plan");
        let setup = &ws.setup;
        self.grid
            .nodes
            .par_iter_mut()
            .with_min_len(NODES_PER_TASK)
            .zip(ws.grid.nodes.par_iter_mut())
            .for_each(|(n, w)| {
                n.momentum = SVector::zeros();
                w.momentum = SVector::zeros();
                w.free.momentum = SVector::zeros();
            });
        scatter2(
            &mut self.grid,
            &mut ws.grid.nodes,
            &self.slabs,
            |p, chunk, wchunk, row_offset| {
                let xi = st.position[p] * inv;
                let v = st.velocity[p];
                match setup.carrier(st.phase[p], st.material[p]) {
                    Carrier::Dry => {
                        let m = st.mass[p];
                        stencils[p].for_each_mut(
                            chunk,
                            &layout,
                            row_offset,
                            inv,
                            &xi,
                            |node, w, _, _| node.momentum += v * (w * m),
                        );
                    }
                    Carrier::Saturated(pw) => {
                        let ms = st.mass[p] * pw.solid_fraction;
                        let mw = pw.water_density * st.volume[p];
                        let u = water_velocity[p];
                        stencils[p].for_each_mut2(
                            chunk,
                            wchunk,
                            &layout,
                            row_offset,
                            inv,
                            &xi,
                            |node, wn, w, _, _| {
                                node.momentum += v * (w * ms);
                                wn.momentum += u * (w * mw);
                            },
                        );
                    }
                    Carrier::Water => {
                        let m = st.mass[p];
                        stencils[p].for_each_mut2(
                            chunk,
                            wchunk,
                            &layout,
                            row_offset,
                            inv,
                            &xi,
                            |_, wn, w, _, _| {
                                if setup.free_field {
                                    wn.free.momentum += v * (w * m)
                                } else {
                                    wn.momentum += v * (w * m)
                                }
                            },
                        );
                    }
                }
            },
        );
        self.grid
            .nodes
            .par_iter_mut()
            .with_min_len(NODES_PER_TASK)
            .zip(ws.grid.nodes.par_iter_mut())
            .for_each(|(n, w)| {
                if n.mass > 0.0 {
                    n.velocity = n.momentum / n.mass;
                }
                if w.mass > 0.0 {
                    w.velocity = w.momentum / w.mass;
                }
                if w.free.mass > 0.0 {
                    w.free.velocity = w.free.momentum / w.free.mass;
                    if n.mass > 0.0 {
                        let (mut vs, mut vw, mut vf) = (n.velocity, w.velocity, w.free.velocity);
                        interface::bond(n.mass, w, dt, &mut vs, &mut vw, &mut vf);
                        n.velocity = vs;
                        w.velocity = vw;
                        w.free.velocity = vf;
                    }
                }
            });
    }
}
