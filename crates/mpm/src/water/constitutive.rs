//! The constitutive stage of a two-phase step, per point, from this step's final nodal
//! velocities of the point's field(s) (remapped under MUSL):
//!
//! * **saturated**: `L_s = Σ v_s,i ⊗ ∇N_i`, `L_w = Σ v_w,i ⊗ ∇N_i`; the volume follows the
//!   skeleton, `V ← V det(I + dt L_s)`, `J = V ρ_sat/m`;
//!   porosity from the solid's mass balance with incompressible grains (paper 002 eq. 1–2,
//!   `dn/dt = (1 − n) ∇·v_s`, integrated exactly): `n = 1 − (1 − n0)/J`;
//!   pore pressure from the water's mass balance (eq. 3–5):
//!   `ṗ_w = −(K_w/n) [(1 − n) ∇·v_s + n ∇·v_w]` (compression positive);
//!   effective stress σ′ from the material's law with `L_s`: an elastoplastic law integrates
//!   σ′ itself (its yield surface sees σ′, Terzaghi's principle, eq. 14–15); a viscous or
//!   viscoplastic law (HBP, Coulomb yield) gets its pressure from the skeleton, whose effective
//!   pressure follows `ṗ′ = −M′ ∇·v_s` with `M′ = ρ_sat c0²` (the one-phase EOS stiffness) and
//!   `p′ ≥ 0` (a granular skeleton carries no tension), and returns `σ′ = −p′ I + 2η D′`; the
//!   point's `pressure` is p′ and its `density` the mixture's `m_s/V + n ρ_w`;
//! * **water** (n = 1): from the free water's own nodal field (`grid.rs`, `interface.rs`),
//!   `L_f = Σ v_f,i ⊗ ∇N_i`, `V ← V det(I + dt L_f)`, `ṗ_w = −K_w ∇·v_f`,
//!   `σ = −max(p_w, p_cav) I + 2μ D′_w` from its (Newtonian) law: free water carries
//!   tension down to cavitation ([`super::CAVITATION_PRESSURE`], one atmosphere below gauge
//!   zero), and p_w itself is not
//!   clamped, so it remembers an expansion and the point recompresses before it pushes again.
//!   Measured with `p_w ≥ 0` (no tension, p_w clamped): free-water points ratcheted to
//!   ρ/ρ0 = 0.5 and the driver stopped rzadkiewicz-2d at 0.58 s and rzadkiewicz-coulomb-2d
//!   at 0.63 s; with the stress clamped at 0 but p_w not, submerged-column-2d still stopped so
//!   at 1.15 s (a water point beside the soil drawing water in);
//! * **dry**: as in a one-phase step (J, ρ = m/V, EOS pressure or the law's full stress),
//!   without the volumetric smoothing (see the crate docs).
//!
//! **One excess pore pressure per cell.** After the per-point update, the saturated points of
//! a grid cell get the volume-weighted mean of their *excess* pore pressure over the
//! hydrostatic `ρ_w |g| (h − z)` (h the still-water level), added back to each point's own
//! hydrostatic value: `p_w ← ρ_w|g|(h − z_p) + ⟨p_w − ρ_w|g|(h − z)⟩_cell`; an EOS skeleton's
//! p′ is the cell mean too (as the one-phase volumetric smoothing, `constitutive.rs`). Why:
//! with two points per cell and direction, a pressure alternating between a cell's points
//! makes no nodal force (the pressure's null space), so nothing holds it down: measured in the
//! Terzaghi test (`tests/terzaghi.rs`), the per-point update left U right (0.507 against
//! 0.500) but the isochrone alternating between −0.8 u0 and +1.4 u0 from one point to the
//! next. One pressure per cell is the Q1-P0 pair; the hydrostatic part is kept per point so
//! that still water stays exactly in equilibrium (a cell-constant hydrostatic pressure is off
//! by ρ_w g dx/4 at the points) and a point that moves carries no stale offset. Averaging only
//! the increments (Anura3D's strain smoothing, CB-Geo's cell-centroid strain rate in
//! `compute_pore_pressure`) removes the alternation too, but freezes whatever difference a
//! cell's points start with (measured: 7 % of u0 in the Terzaghi isochrones from a smooth
//! initial profile). Free water keeps its per-point pressure, as one-phase water does (a cell
//! pressure leaves its intra-cell motion undamped).
//!
//! **One volumetric strain rate per cell for elastoplastic skeletons** (B-bar, Hughes 1980;
//! Anura3D's strain smoothing): a Mohr–Coulomb or Drucker–Prager skeleton's law gets
//! `L_s + (⟨tr L_s⟩_cell − tr L_s)/D · I`, the cell's volume-weighted mean volumetric rate
//! in place of the point's own (the deviatoric part stays per point). Why: with the
//! per-point rate the skeleton locked under water; measured at dp = 0.005 the
//! submerged-column-2d front stood at 0.077 m after 0.5 s (from 0.075) and a 40° submerged
//! layer on a φ = 35° slope moved at 1.3 mm/s, while the same column with a Coulomb-yield
//! skeleton (whose p′ was already a cell mean) collapsed; with the cell-mean rate the
//! Mohr–Coulomb column's front is at 0.223 m at 0.6 s, and the Terzaghi, at-rest and
//! drained/undrained tests are within their tolerances as before.

use super::{Carrier, CAVITATION_PRESSURE, MIN_POROSITY};
use crate::constitutive::det;
use crate::parallel::{POINTS_PER_HEAVY_TASK, POINTS_PER_TASK};
use crate::solver::Mpm;
use landslide_rheology::{PressureSource, Rheology, StressInput};
use nalgebra::SMatrix;
use rayon::prelude::*;

/// Per-step scratch of the cell means: per point its cell, its updated excess pore pressure
/// and p′ (before the mean) and, for EOS skeletons, the skeleton's velocity gradient (their
/// law runs after the mean); per cell Σ V (p_w − p_hydro), Σ V p′, Σ V.
#[derive(Clone, Debug, Default)]
pub struct CellMeans<const D: usize> {
    cell_of: Vec<u32>,
    increments: Vec<[f64; 2]>,
    gradient: Vec<SMatrix<f64, D, D>>,
    sums: Vec<[f64; 5]>,
}

impl<const D: usize> CellMeans<D> {
    pub fn heap_bytes(&self) -> usize {
        self.cell_of.capacity() * 4
            + self.increments.capacity() * 16
            + self.gradient.capacity() * std::mem::size_of::<SMatrix<f64, D, D>>()
            + self.sums.capacity() * 40
    }
}

impl<const D: usize> Mpm<D> {
    #[inline(never)]
    pub(crate) fn constitutive_two_phase(&mut self, dt: f64) {
        self.nonlocal_strain();
        let models = &self.models;
        let (inv, grid, stencils) = (self.inv_dx, &self.grid, &self.stencils);
        let layout = &grid.layout;
        let ws = self.water.as_mut().expect("two-phase plan");
        let (setup, wnodes, scratch) = (&ws.setup, &ws.grid.nodes, &mut ws.cell_means);
        let kw = setup.bulk_modulus;
        let (level, rho_w_g) = (setup.level, setup.water_density * setup.gravity);
        let st = &mut self.store;
        let n_points = st.len();
        scratch.cell_of.resize(n_points, 0);
        scratch.increments.resize(n_points, [0.0; 2]);
        scratch.gradient.resize(n_points, SMatrix::zeros());
        let (pos, phase, material, mass) = (&st.position, &st.phase, &st.material, &st.mass);
        let k = st.plastic_state_len.max(1);
        let state: &mut [f64] = match &mut st.plastic_state {
            Some(s) => s,
            None => &mut self.no_state,
        };
        let stress = st.stress.as_mut().expect("allocated in new");
        let pore = st.pore_pressure.as_mut().expect("allocated in new");
        let porosity = st.porosity.as_mut().expect("allocated in new");
        let identity = SMatrix::<f64, D, D>::identity();

        // 1. Per point: gradients, volume, porosity, the updated pressures of the saturated
        //    points (their cell mean is taken next), and every stress update that does not
        //    wait for it.
        stress
            .par_iter_mut()
            .with_min_len(POINTS_PER_HEAVY_TASK)
            .zip(st.volume.par_iter_mut())
            .zip(st.density.par_iter_mut())
            .zip(st.pressure.par_iter_mut())
            .zip(pore.par_iter_mut())
            .zip(porosity.par_iter_mut())
            .zip(state.par_chunks_mut(k))
            .zip(scratch.cell_of.par_iter_mut())
            .zip(scratch.increments.par_iter_mut())
            .zip(scratch.gradient.par_iter_mut())
            .enumerate()
            .for_each(
                |(p, (((((((((sig, vol), rho), pres), pw), por), s), cell), inc), grad))| {
                    let mm = &models[material[p] as usize];
                    let xi = pos[p] * inv;
                    let st_len = mm.state_len;
                    match setup.carrier(phase[p], material[p]) {
                        Carrier::Dry => {
                            let l = crate::transfer::gradient(&stencils[p], grid, inv, &xi, |n| {
                                n.velocity
                            });
                            *vol *= det(&(identity + l * dt));
                            *rho = mass[p] / *vol;
                            let p_eos = match mm.source {
                                PressureSource::EquationOfState => {
                                    mm.eos.pressure(*rho, mm.rho0, mm.c0)
                                }
                                PressureSource::FullStress => 0.0,
                            };
                            let out = mm.law.update(
                                &StressInput {
                                    velocity_gradient: l,
                                    dt,
                                    stress: *sig,
                                    pressure: p_eos,
                                    density: *rho,
                                },
                                &mut s[..st_len],
                            );
                            *sig = out.stress;
                            *pres = match mm.source {
                                PressureSource::EquationOfState => p_eos,
                                PressureSource::FullStress => -sig.trace() / 3.0,
                            };
                        }
                        Carrier::Saturated(pore_water) => {
                            let mut ls = SMatrix::<f64, D, D>::zeros();
                            let mut lw = SMatrix::<f64, D, D>::zeros();
                            stencils[p].for_each_ref2(
                                &grid.nodes,
                                wnodes,
                                layout,
                                inv,
                                &xi,
                                |node, wn, _w, g, _d| {
                                    ls += node.velocity * g.transpose();
                                    lw += wn.velocity * g.transpose();
                                },
                            );
                            *vol *= det(&(identity + ls * dt));
                            let j = *vol * pore_water.saturated_density / mass[p];
                            let n = (1.0 - (1.0 - pore_water.porosity) / j)
                                .clamp(MIN_POROSITY, 1.0 - MIN_POROSITY);
                            *por = n;
                            *rho = mass[p] * pore_water.solid_fraction / *vol
                                + n * pore_water.water_density;
                            let (div_s, div_w) = (ls.trace(), lw.trace());
                            let hydro = rho_w_g * (level - pos[p][D - 1]);
                            inc[0] = *pw - dt * kw / n * ((1.0 - n) * div_s + n * div_w) - hydro;
                            let mut c = 0usize;
                            for a in 0..D {
                                c += (xi[a].floor() as i64 - layout.lo[a]) as usize
                                    * layout.stride[a];
                            }
                            *cell = c as u32;
                            match mm.source {
                                PressureSource::EquationOfState => {
                                    inc[1] = *pres - dt * pore_water.skeleton_modulus * div_s;
                                    *grad = ls;
                                }
                                PressureSource::FullStress => {
                                    // The law runs after the cell mean of tr L (step 3).
                                    inc[1] = ls.trace();
                                    *grad = ls;
                                }
                            }
                        }
                        Carrier::Water => {
                            let mut lw = SMatrix::<f64, D, D>::zeros();
                            stencils[p].for_each_in(wnodes, layout, inv, &xi, |wn, _w, g, _d| {
                                let v = if setup.free_field {
                                    wn.free.velocity
                                } else {
                                    wn.velocity
                                };
                                lw += v * g.transpose();
                            });
                            *vol *= det(&(identity + lw * dt));
                            *rho = mass[p] / *vol;
                            // p_w keeps the volume's history (it may go below zero, a water
                            // point expanded past its rest volume); the stress takes no
                            // tension. Clamping p_w itself forgets the expansion, so an
                            // expanded point never recompresses (measured: free water at
                            // ρ/ρ0 = 0.5 and a blow-up in rzadkiewicz-2d at 0.58 s).
                            *pw -= dt * kw * lw.trace();
                            let p = pw.max(CAVITATION_PRESSURE);
                            let out = mm.law.update(
                                &StressInput {
                                    velocity_gradient: lw,
                                    dt,
                                    stress: *sig,
                                    pressure: p,
                                    density: *rho,
                                },
                                &mut s[..st_len],
                            );
                            *sig = out.stress;
                            *pres = p;
                        }
                    }
                },
            );

        // 2. Cell sums over the saturated points, serially in point order (deterministic).
        scratch.sums.clear();
        scratch.sums.resize(grid.nodes.len(), [0.0; 5]);
        for p in 0..n_points {
            if let Carrier::Saturated(_) = setup.carrier(phase[p], material[p]) {
                let c = &mut scratch.sums[scratch.cell_of[p] as usize];
                let v = st.volume[p];
                c[0] += v * scratch.increments[p][0];
                c[2] += v;
                if models[material[p] as usize].source == PressureSource::EquationOfState {
                    c[1] += v * scratch.increments[p][1];
                } else {
                    c[3] += v * scratch.increments[p][1];
                    c[4] += v;
                }
            }
        }

        // 3. The cell means, and the EOS skeletons' stress with their new p′.
        let (sums, cell_of, gradient) = (&scratch.sums, &scratch.cell_of, &scratch.gradient);
        stress
            .par_iter_mut()
            .with_min_len(POINTS_PER_TASK)
            .zip(st.density.par_iter())
            .zip(st.pressure.par_iter_mut())
            .zip(pore.par_iter_mut())
            .zip(state.par_chunks_mut(k))
            .enumerate()
            .for_each(|(p, ((((sig, rho), pres), pw), s))| {
                if let Carrier::Saturated(_) = setup.carrier(phase[p], material[p]) {
                    let c = sums[cell_of[p] as usize];
                    *pw = rho_w_g * (level - pos[p][D - 1]) + c[0] / c[2];
                    let mm = &models[material[p] as usize];
                    if mm.source == PressureSource::FullStress {
                        let mut l = gradient[p];
                        let shift = (c[3] / c[4] - l.trace()) / D as f64;
                        for a in 0..D {
                            l[(a, a)] += shift;
                        }
                        let out = mm.law.update(
                            &StressInput {
                                velocity_gradient: l,
                                dt,
                                stress: *sig,
                                pressure: 0.0,
                                density: *rho,
                            },
                            &mut s[..mm.state_len],
                        );
                        *sig = out.stress;
                        *pres = -sig.trace() / 3.0;
                    } else {
                        *pres = (c[1] / (c[2] - c[4])).max(0.0);
                        let out = mm.law.update(
                            &StressInput {
                                velocity_gradient: gradient[p],
                                dt,
                                stress: *sig,
                                pressure: *pres,
                                density: *rho,
                            },
                            &mut s[..mm.state_len],
                        );
                        *sig = out.stress;
                    }
                }
            });
    }
}
