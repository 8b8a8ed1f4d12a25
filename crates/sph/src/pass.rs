//! The interaction pass: one gather over each particle's neighbours that produces, at once,
//! the density rate (continuity + δ-SPH diffusion), the acceleration (pressure or full stress,
//! artificial viscosity, artificial stress, wall slip and Coulomb friction, gravity) and,
//! when the constitutive stage needs it, the velocity gradient.
//!
//! Each particle sums over its own neighbour list in a fixed order and writes only its own
//! outputs (no scatter, no atomics), so results are bit-identical for any thread count.
//! What a scene does not need is removed at compile time through the const-generic flags
//! (`STRESS`: full-stress laws, `GRAD`: velocity gradient, `SLIP`: slip/friction walls,
//! `VISC`: viscous stress of EOS laws, `MULTI`: the soil–water form), chosen once per pass,
//! never per pair.
//!
//! **Multiphase form** (`MULTI`, scenes with saturated soil; [`interact_multi`]): the pressure
//! and stress terms are `Σ_j m_j (σ_i + σ_j)/(ρ_i ρ_j)·∇W = (1/ρ_i) Σ_j V_j (σ_i + σ_j)·∇W`
//! (DualSPHysics' form, used by Fourtakas & Rogers 2016 for liquid–sediment flows), which
//! vanishes for a uniform stress over a full support whatever the densities of the
//! neighbours (`Σ_j V_j ∇W ≈ 0`), so a density jump of 1.3–2.7 across the interface leaves
//! no spurious force; the viscous pair viscosity between two materials is the harmonic mean
//! `2 η_i η_j/(η_i + η_j)` (Hu & Adams 2006); the velocity gradient of a particle sums over
//! its own phase and the walls only (the water–soil velocity jump is the interface's slip,
//! not a deformation of either); and each particle computes only the terms its own law
//! needs (velocity gradient for soil laws, viscous term where its apparent viscosity is
//! non-zero: with the harmonic mean a particle with η = 0 feels no viscous force at all).

use crate::kernel::{Kernel, Shape};
use crate::runs::split_runs;
use landslide_core::neighbour::{NeighbourList, Periodic};
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;
use std::ops::Range;

/// What the pass reads of a neighbour, packed in one record so a neighbour costs one
/// contiguous read (neighbours are mostly adjacent in memory after the sort by cell).
#[derive(Clone, Copy, Debug)]
pub struct Pd<const D: usize> {
    pub x: SVector<f64, D>,
    pub v: SVector<f64, D>,
    pub m: f64,
    pub rho: f64,
    /// m/ρ.
    pub vol: f64,
    /// p/ρ² (standard form); p itself in the multiphase form (`MULTI`), whose pair factor
    /// 1/(ρ_i ρ_j) the pass applies.
    pub pr2: f64,
    /// The particle's own term in its pairs with wall particles: p/ρ² for EOS laws,
    /// max(p, 0)/ρ² for full-stress laws (a wall pushes, it never pulls; see `moving_particle`);
    /// without the 1/ρ² in the multiphase form.
    pub pw2: f64,
    /// Sound speed of the particle's material.
    pub c: f64,
    /// 1 for moving particles and no-slip walls, 0 for slip/friction walls.
    pub full: f64,
    /// Diffusion group: material index for moving particles, `u32::MAX` for walls; in
    /// multiphase scenes water particles also carry [`WATER_BIT`].
    pub group: u32,
    /// 0 for dry Adami walls (beyond the material's free surface: no pressure force), else 1.
    pub wet: f32,
}

/// Bit of `Pd::group` that marks water particles in multiphase scenes (material indices are
/// far below it), so a pair's phases are compared without another field.
pub const WATER_BIT: u32 = 1 << 30;

impl<const D: usize> Pd<D> {
    /// Is the particle a fixed wall particle.
    #[inline]
    pub fn wall(&self) -> bool {
        self.group == u32::MAX
    }
}

impl<const D: usize> Default for Pd<D> {
    fn default() -> Self {
        Self {
            x: SVector::zeros(),
            v: SVector::zeros(),
            m: 0.0,
            rho: 1.0,
            vol: 0.0,
            pr2: 0.0,
            pw2: 0.0,
            c: 0.0,
            full: 1.0,
            group: 0,
            wet: 1.0,
        }
    }
}

/// Read-only per-particle inputs of the pass (all indexed like the store).
pub struct PassInput<'a, const D: usize> {
    pub pd: &'a [Pd<D>],
    /// σ/ρ² of full-stress particles, −p/ρ² I of the others (D×D block; `STRESS` only);
    /// without the 1/ρ² (total stress σ′ − p_w I of saturated soil) in the multiphase form.
    pub sr2: &'a [SMatrix<f64, D, D>],
    /// Velocity for the viscous term and the velocity gradient: own velocity for moving
    /// particles, no-slip ghost velocity for walls (`VISC` or `GRAD` only).
    pub vg: &'a [SVector<f64, D>],
    /// Apparent viscosity of EOS laws (Pa·s; `VISC` only).
    pub eta: &'a [f64],
    /// Artificial stress R (already divided by ρ²; `ART` only).
    pub art: &'a [SMatrix<f64, D, D>],
    /// Wall normal toward the material (zero for moving particles; `SLIP` only).
    pub normal: &'a [SVector<f64, D>],
    /// Friction coefficient of friction walls (0 elsewhere; `SLIP` only).
    pub mu: &'a [f64],
    /// Fourtakas hydrostatic factor ρ0/c0² of the particle's material (0 = Molteni).
    pub khyd: &'a [f64],
    /// Full-stress (elastoplastic) moving particle (`STRESS` only).
    pub fs: &'a [bool],
    /// Stress over ρ² in the pairs of full-stress particles with walls: compressive part of
    /// the particle's own stress, and of the wall's extrapolated stress
    /// (`stress::wall_pair_stress`; `STRESS` only); without the 1/ρ² in the multiphase form.
    pub wc: &'a [SMatrix<f64, D, D>],
    /// Multiphase form only: the particle's law needs its velocity gradient (an active EOS
    /// law or a full-stress law; empty otherwise).
    pub needs_grad: &'a [bool],
    /// Multiphase form only: artificial viscosity α of the particle's material (empty
    /// otherwise).
    pub alpha: &'a [f64],
    /// The particles to compute, as sorted disjoint runs of indices (`src/runs.rs`): all of
    /// them in pieces, or all but the wall particles out of reach of the moving material,
    /// whose list is empty and whose outputs keep the wall defaults the solver set at the list
    /// build.
    pub runs: &'a [Range<usize>],
}

/// Constants of the pass.
#[derive(Clone, Copy, Debug)]
pub struct PassParams<const D: usize> {
    pub kernel: Kernel,
    pub gravity: SVector<f64, D>,
    /// Monaghan α.
    pub alpha: f64,
    /// δ of the density diffusion (0 = off).
    pub delta: f64,
    /// η² = (0.1 h)² regularisation of 1/r².
    pub eta2: f64,
    /// Step used to limit the friction impulse (friction never reverses the sliding).
    pub dt: f64,
    /// Artificial stress: 1/W(dp) and exponent n.
    pub inv_wdp: f64,
    pub art_n: i32,
    pub kernel_correction: bool,
    /// Artificial stress on (full-stress laws only, so only read with `STRESS`).
    pub art: bool,
    /// Dynamic boundary: wall densities evolve by continuity (false with Adami walls).
    pub wall_continuity: bool,
    /// Periodic direction: pair separations are minimum images.
    pub periodic: Option<Periodic>,
}

/// `x_i − x_j`, the minimum image across a periodic direction.
#[inline]
pub fn delta<const D: usize>(
    periodic: &Option<Periodic>,
    xi: &SVector<f64, D>,
    xj: &SVector<f64, D>,
) -> SVector<f64, D> {
    match periodic {
        None => xi - xj,
        Some(p) => p.wrap_delta(xi - xj),
    }
}

/// Per-particle outputs.
#[derive(Clone, Copy, Debug)]
pub struct Deriv<const D: usize> {
    pub acc: SVector<f64, D>,
    pub drho: f64,
    /// max_j |h v_ij·x_ij/(r²+η²)| (acoustic–viscous time-step bound).
    pub visc: f64,
    /// Kernel support filled by material of the particle's own kind, Σ_j V_j W_ij over
    /// same-material moving neighbours including itself (≈ 1 inside, 0.77 in the top row of
    /// a body, 0.28 alone; `STRESS` only, else 1). A full-stress particle with little support
    /// has left the body (see `stress::DETACHED_SUPPORT`).
    pub support: f64,
}

impl<const D: usize> Default for Deriv<D> {
    fn default() -> Self {
        Self {
            acc: SVector::zeros(),
            drho: 0.0,
            visc: 0.0,
            support: 1.0,
        }
    }
}

/// Run the pass for every particle.
pub fn interact<
    const D: usize,
    S: Shape,
    const STRESS: bool,
    const GRAD: bool,
    const SLIP: bool,
    const VISC: bool,
>(
    inp: &PassInput<'_, D>,
    nl: &NeighbourList,
    prm: &PassParams<D>,
    out: &mut [Deriv<D>],
    vgrad: &mut [SMatrix<f64, D, D>],
) {
    let runs = inp.runs;
    (
        runs.par_iter(),
        split_runs(out, runs),
        split_runs(vgrad, runs),
    )
        .into_par_iter()
        .for_each(|(r, o, l)| {
            for (k, i) in r.clone().enumerate() {
                o[k] = if inp.pd[i].wall() {
                    wall_particle::<D, S>(i, inp, nl, prm)
                } else {
                    moving_particle::<D, S, STRESS, GRAD, SLIP, VISC, false>(
                        i, inp, nl, prm, &mut l[k],
                    )
                };
            }
        });
}

/// Run the multiphase pass (`MULTI`) for every particle: each moving particle computes the
/// velocity gradient only if its law needs it (`needs_grad`, and the pass asks for `GRAD`)
/// and the viscous term only if its apparent viscosity is non-zero (`eta`; empty = none).
/// Particles that skip the gradient get L = 0 (never read).
pub fn interact_multi<
    const D: usize,
    S: Shape,
    const STRESS: bool,
    const GRAD: bool,
    const SLIP: bool,
>(
    inp: &PassInput<'_, D>,
    nl: &NeighbourList,
    prm: &PassParams<D>,
    out: &mut [Deriv<D>],
    vgrad: &mut [SMatrix<f64, D, D>],
) {
    let runs = inp.runs;
    (
        runs.par_iter(),
        split_runs(out, runs),
        split_runs(vgrad, runs),
    )
        .into_par_iter()
        .for_each(|(r, o, lv)| {
            for (k, i) in r.clone().enumerate() {
                let l = &mut lv[k];
                if inp.pd[i].wall() {
                    o[k] = wall_particle::<D, S>(i, inp, nl, prm);
                    continue;
                }
                let grad = GRAD && inp.needs_grad[i];
                let visc = inp.eta.get(i).is_some_and(|&e| e > 0.0);
                o[k] = match (grad, visc) {
                    (false, false) => moving_particle::<D, S, STRESS, false, SLIP, false, true>(
                        i, inp, nl, prm, l,
                    ),
                    (false, true) => {
                        moving_particle::<D, S, STRESS, false, SLIP, true, true>(i, inp, nl, prm, l)
                    }
                    (true, false) => {
                        moving_particle::<D, S, STRESS, true, SLIP, false, true>(i, inp, nl, prm, l)
                    }
                    (true, true) => {
                        moving_particle::<D, S, STRESS, true, SLIP, true, true>(i, inp, nl, prm, l)
                    }
                };
                if !grad {
                    *l = SMatrix::zeros();
                }
            }
        });
}

/// Wall particles only evolve their density (dynamic boundary): continuity with the
/// moving neighbours (their own velocity is zero).
#[inline]
fn wall_particle<const D: usize, S: Shape>(
    i: usize,
    inp: &PassInput<'_, D>,
    nl: &NeighbourList,
    prm: &PassParams<D>,
) -> Deriv<D> {
    let pi = &inp.pd[i];
    let mut div = 0.0;
    if !prm.wall_continuity {
        return Deriv::default();
    }
    for &j in nl.of(i) {
        let pj = &inp.pd[j as usize];
        let dx = delta(&prm.periodic, &pi.x, &pj.x);
        let r = dx.norm_squared().sqrt();
        let f = prm.kernel.f_of::<S>(r);
        div += pj.vol * f * (-pj.v).dot(&dx);
    }
    Deriv {
        acc: SVector::zeros(),
        drho: pi.rho * div,
        visc: 0.0,
        support: 1.0,
    }
}

#[inline]
fn moving_particle<
    const D: usize,
    S: Shape,
    const STRESS: bool,
    const GRAD: bool,
    const SLIP: bool,
    const VISC: bool,
    const MULTI: bool,
>(
    i: usize,
    inp: &PassInput<'_, D>,
    nl: &NeighbourList,
    prm: &PassParams<D>,
    lgrad: &mut SMatrix<f64, D, D>,
) -> Deriv<D> {
    let h = prm.kernel.h;
    let pi = inp.pd[i];
    let sri = if STRESS { inp.sr2[i] } else { SMatrix::zeros() };
    let fsi = STRESS && inp.fs[i];
    let wci = if fsi { inp.wc[i] } else { SMatrix::zeros() };
    let art = STRESS && prm.art;
    let ari = if art { inp.art[i] } else { SMatrix::zeros() };
    let (vgi, etai) = if VISC || GRAD {
        (inp.vg[i], if VISC { inp.eta[i] } else { 0.0 })
    } else {
        (pi.v, 0.0)
    };
    let khi = inp.khyd[i];
    let diffuse = prm.delta > 0.0;
    let support2 = prm.kernel.support() * prm.kernel.support();
    let mut div = 0.0;
    let mut diff = 0.0;
    let mut visc: f64 = 0.0;
    let mut acc = SVector::<f64, D>::zeros();
    // Multiphase form: Σ_j V_j (σ_i + σ_j)·∇W, divided by ρ_i after the sum.
    let mut acc_v = SVector::<f64, D>::zeros();
    let mut acc_slip = SVector::<f64, D>::zeros();
    let mut nsum = SVector::<f64, D>::zeros();
    let mut musum = 0.0;
    let mut wslip = 0.0;
    let mut a_m = SMatrix::<f64, D, D>::zeros();
    let mut b_m = SMatrix::<f64, D, D>::zeros();
    let mut support = if STRESS {
        pi.vol * prm.kernel.w_of::<S>(0.0)
    } else {
        1.0
    };
    for &j in nl.of(i) {
        let j = j as usize;
        if j == i {
            continue; // ∇W(0) = 0: the self pair adds nothing
        }
        let pj = &inp.pd[j];
        let dx = delta(&prm.periodic, &pi.x, &pj.x);
        let r2 = dx.norm_squared();
        if r2 >= support2 {
            continue; // a Verlet-skin pair outside the support: W = ∇W = 0
        }
        let r = r2.sqrt();
        let f = prm.kernel.f_of::<S>(r);
        let gw = dx * f;
        let dv = pi.v - pj.v;
        // Continuity (volume form, valid across phases): dρ_i/dt = ρ_i Σ V_j v_ij·∇W.
        div += pj.vol * dv.dot(&gw);
        // Artificial viscosity (Monaghan 1992): Π = −α c̄ μ/ρ̄ for approaching pairs.
        let inv_r2e = 1.0 / (r2 + prm.eta2);
        let muij = h * dv.dot(&dx) * inv_r2e;
        visc = visc.max(muij.abs());
        let alpha = if MULTI {
            // Each material its own α; between two, the harmonic mean; a wall takes the
            // particle's.
            let (ai, aj) = (
                inp.alpha[i],
                if pj.wall() {
                    inp.alpha[i]
                } else {
                    inp.alpha[j]
                },
            );
            if ai == aj {
                ai
            } else if ai + aj > 0.0 {
                2.0 * ai * aj / (ai + aj)
            } else {
                0.0
            }
        } else {
            prm.alpha
        };
        let pi_ij = -alpha * (pi.c + pj.c) * muij.min(0.0) / (pi.rho + pj.rho);
        let full = pj.full;
        // A dry wall (p_j = 0) acts like the missing material beyond a free surface: the
        // particle's own stress term is dropped too (wet = 0).
        let wet = pj.wet as f64;
        // Full-stress particle against a wall: the pair's stress term, used by the momentum sum
        // and by the slip/friction projection below (computed once).
        let wall_pair = if STRESS && fsi && pj.wall() {
            (wci * wet + inp.wc[j]) * gw
        } else {
            SVector::zeros()
        };
        if MULTI {
            // (σ_i + σ_j) V_j ∇W (pr2, sr2, wc hold stresses without 1/ρ²); the artificial
            // viscosity keeps its m_j form. Same pair choices as the standard form below.
            if STRESS && pj.group == pi.group {
                support += pj.vol * prm.kernel.w_of::<S>(r);
            }
            let stress_term = if STRESS {
                if pj.wall() && fsi {
                    wall_pair
                } else if pj.wall() {
                    gw * (-(pi.pw2 * wet + pj.pr2))
                } else {
                    (sri * wet + inp.sr2[j]) * gw
                }
            } else {
                gw * (-(pi.pr2 * wet + pj.pr2))
            };
            // EOS particles take a slip or friction wall's pressure force whole: its component
            // along the wall is the hydrostatic support of the kernel sum, not a shear (the
            // standard form's projection on the normal let a column at rest sink along free-slip
            // walls, 0.2 m/s RMS after 1 s). The artificial viscosity stays off with them.
            let w_p = if fsi { full } else { 1.0 };
            acc_v += stress_term * (pj.vol * w_p);
            acc -= gw * (pi_ij * pj.m * full);
        } else {
            if STRESS && pj.group == pi.group {
                support += pj.vol * prm.kernel.w_of::<S>(r);
            }
            if pj.wall() && fsi {
                // Full-stress particle against a wall: the compressive parts of its own
                // stress and of the wall's extrapolated stress (see
                // `stress::wall_pair_stress`): the particle's own term cancels over a full
                // support as in the interior, and neither side pulls. (With σ_i in this pair
                // under tension, the one-sided wall sum pulled the toe particle of
                // mediterranean-2d *into* the seabed.) Slip and friction walls: projected on
                // the normal after the sum.
                acc += (wall_pair - gw * pi_ij) * (pj.m * full);
            } else if pj.wall() {
                // EOS particles take a wall's pressure force whole, slip and friction walls
                // too: its component along the wall is the hydrostatic support of the kernel
                // sum (the wall particles below a particle next to a side wall carry part of
                // its weight), not a shear. Projecting it on the normal let still water sink
                // along free-slip side walls (RMS speed 0.36 √(g dp) after 1 s in a 1 m × 0.5 m
                // tank at dp 0.025, the wall column fastest; `tests/still_water.rs`). The artificial viscosity stays off with
                // slip and friction walls (`full` = 0).
                let p_term = -(if STRESS { pi.pw2 } else { pi.pr2 } * wet + pj.pr2);
                acc += gw * (p_term - pi_ij * full) * pj.m;
            } else if STRESS {
                acc += ((sri * wet + inp.sr2[j]) * gw - gw * pi_ij) * pj.m;
            } else {
                acc += gw * (-(pi.pr2 * wet + pj.pr2) - pi_ij) * pj.m;
            }
        }
        if VISC || GRAD {
            // Viscous velocity difference: walls contribute their no-slip ghost velocity.
            let dvg = vgi - inp.vg[j];
            if VISC {
                // Morris, Fox & Zhu (1997) operator with the apparent viscosities of the pair
                // (Shao & Lo 2003): Σ m_j (η_i + η_j)/(ρ_i ρ_j) (x_ij·∇W)/(r² + η²) v_ij,
                // x_ij·∇W = f r². A wall takes the material's own viscosity.
                let etaj = if pj.wall() { etai } else { inp.eta[j] };
                // Multiphase: between two materials the pair viscosity is the harmonic mean
                // (Hu & Adams 2006), 2·η̄ = 4 η_i η_j/(η_i + η_j): a nearly inviscid water
                // next to a viscoplastic sand shears freely instead of being glued to it.
                let eta_pair = if MULTI && pj.group != pi.group {
                    let s = etai + etaj;
                    if s > 0.0 {
                        4.0 * etai * etaj / s
                    } else {
                        0.0
                    }
                } else {
                    etai + etaj
                };
                acc += dvg * (pj.m * full * eta_pair / (pi.rho * pj.rho) * f * r2 * inv_r2e);
            }
            if GRAD {
                // L = Σ V_j (v_j − v_i) ⊗ ∇W, B = Σ V_j (x_j − x_i) ⊗ ∇W (Bonet & Lok 1999).
                // Slip and friction walls carry the mirror ghost velocity of the particle
                // when it moves toward them (tangential part kept, normal part reversed:
                // v_i − v_g = 2 (v_i·n) n, v_i·n < 0), so the velocity gradient sees the
                // impermeable wall (compression) but no wall shear; a particle moving away
                // sees the wall move with it (a wall cannot pull, so no tension from it).
                // Leaving these walls out made L one-sided next to the wall; leaving them out
                // of A and B only while the particle recedes made B jump whenever v_i·n changed
                // sign, and the toe particle resting on the base of mediterranean-2d then
                // oscillated between 0.7 MPa compression and 4 MPa tension within 50 steps.
                let dvg = if SLIP && full == 0.0 {
                    let n = inp.normal[j];
                    n * (2.0 * pi.v.dot(&n).min(0.0))
                } else {
                    dvg
                };
                // Multiphase: own phase and walls only (the water–soil velocity jump is the
                // interface's slip, not a deformation of the particle's material).
                let wg = if MULTI && !pj.wall() && (pi.group ^ pj.group) & WATER_BIT != 0 {
                    0.0
                } else {
                    pj.vol
                };
                a_m -= dvg * gw.transpose() * wg;
                b_m -= dx * gw.transpose() * wg;
            }
        }
        if art {
            let fw = (prm.kernel.w_of::<S>(r) * prm.inv_wdp).powi(prm.art_n);
            acc += (ari + inp.art[j]) * gw * (pj.m * fw * full);
        }
        if SLIP {
            // Slip and friction walls: normal pressure force only (projected after the sum);
            // multiphase EOS particles: the sum only gives the normal traction for friction,
            // their wall pressure force is already whole in `acc_v`.
            let slip = 1.0 - full;
            // (Multiphase: V_j instead of m_j; the sum is divided by ρ_i below.)
            let w_j = if MULTI { pj.vol } else { pj.m };
            acc_slip += if fsi {
                wall_pair * (w_j * slip)
            } else {
                gw * (-(pi.pw2 * wet + pj.pr2) * w_j * slip)
            };
            nsum += inp.normal[j] * (-f * slip);
            musum += inp.mu[j] * (-f);
            wslip += -f * slip;
        }
        if diffuse {
            // δ-SPH (Molteni & Colagrossi 2009; Fourtakas et al. 2019 with khyd > 0):
            // 2 δ h c0 Σ V_j [(ρ_i − ρ_j) − ρ0/c0² g·x_ij] x_ij·∇W/(r² + η²), one material only.
            let same = (pj.group == pi.group) as u8 as f64;
            let drho_t = (pi.rho - pj.rho) - khi * prm.gravity.dot(&dx);
            diff += same * pj.vol * drho_t * f * r2 * inv_r2e;
        }
    }
    if MULTI {
        acc += acc_v / pi.rho;
        acc_slip /= pi.rho;
    }
    let mut a = acc + prm.gravity;
    if SLIP && wslip > 0.0 {
        let nn = nsum.norm();
        if nn > 0.0 {
            let n = nsum / nn;
            let fnorm = acc_slip.dot(&n);
            // EOS particles: the wall pressure force is already whole in `acc`.
            if fsi {
                a += n * fnorm;
            }
            let mu = musum / wslip;
            if mu > 0.0 {
                // Coulomb: tangential traction ≤ μ × compressive normal traction, and never
                // more than what stops the tangential motion within this step.
                let vtrial = pi.v + a * prm.dt;
                let vt = vtrial - n * vtrial.dot(&n);
                let vtn = vt.norm();
                if vtn > 0.0 {
                    let fmax = mu * fnorm.max(0.0);
                    a -= vt * (fmax.min(vtn / prm.dt) / vtn);
                }
            }
        }
    }
    if GRAD {
        *lgrad = if prm.kernel_correction {
            // Full-stress particles: the energy-consistency bound; EOS laws only need B to be
            // invertible (their stress is a rate law, nothing accumulates).
            let min_det = if fsi {
                MIN_CORRECTION_DET
            } else {
                EOS_MIN_CORRECTION_DET
            };
            a_m * inverse_or_identity(&b_m, min_det)
        } else {
            a_m
        };
    }
    // Full-stress particles keep their volume m/ρ0: their volumetric state is in the stress,
    // integrated from the corrected velocity gradient. Continuity with the uncorrected
    // gradient let it drift (ρ/ρ0 down to 0.5 at the spreading back of mediterranean-2d while
    // |p|/K < 1 %), which inflated the particle's volume, hid its separation from the body
    // (the kernel support Σ V_j W_ij grew with it) and scaled its σ/ρ² force by 4.
    let drho = if fsi {
        0.0
    } else {
        pi.rho * div + 2.0 * prm.delta * h * pi.c * diff
    };
    Deriv {
        acc: a,
        drho,
        visc,
        support,
    }
}

/// Smallest det B for which the kernel correction of EOS (viscous, viscoplastic) laws is
/// applied: B only has to be invertible. Their stress is a rate law, nothing accumulates, and
/// the corrected shear rate at the free surface matters: with 0.5 here too the thin Bingham slab
/// of aso-lab-2d (2–4 particles deep) ran out 39.6 / 59.3 m at dp 3 / 1.5 instead of 83.2 / 67.2 m.
pub const EOS_MIN_CORRECTION_DET: f64 = 1e-3;

/// Smallest det B for which the kernel correction of full-stress (elastoplastic) particles is
/// applied. B ≈ I inside a body, det B ≈ 0.25
/// on a flat free surface and ≈ 0.06 at a right-angled corner (2D). Near a surface B⁻¹ amplifies
/// the velocity differences of the few neighbours on one side (up to 1000× with the former
/// bound 1e-3), and the corrected L is no longer the rate conjugate to the symmetric force sum,
/// so stress work is not balanced by kinetic energy there: a detached particle of
/// mediterranean-2d re-joining the mass took −250 kPa within a few steps and was thrown back up
/// the slope at 42 m/s. Surface particles therefore get the uncorrected (conjugate) gradient.
/// Measured on mediterranean-2d (SPH, dp 5, with the other elastoplastic fixes of this crate):
/// bound 0.1 → blow-up at t = 24 s, 0.5 → at 41 s.
pub const MIN_CORRECTION_DET: f64 = 0.5;

/// Inverse of a 2×2 or 3×3 matrix; identity when its determinant is below `min_det` (few
/// neighbours, all on one side), which falls back to the uncorrected gradient.
pub fn inverse_or_identity<const D: usize>(
    m: &SMatrix<f64, D, D>,
    min_det: f64,
) -> SMatrix<f64, D, D> {
    let mut inv = SMatrix::<f64, D, D>::identity();
    if D == 2 {
        let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
        if det.abs() > min_det {
            inv[(0, 0)] = m[(1, 1)] / det;
            inv[(1, 1)] = m[(0, 0)] / det;
            inv[(0, 1)] = -m[(0, 1)] / det;
            inv[(1, 0)] = -m[(1, 0)] / det;
        }
    } else if D == 3 {
        let c = |r: usize, s: usize| m[(r, s)];
        let c00 = c(1, 1) * c(2, 2) - c(1, 2) * c(2, 1);
        let c01 = c(1, 2) * c(2, 0) - c(1, 0) * c(2, 2);
        let c02 = c(1, 0) * c(2, 1) - c(1, 1) * c(2, 0);
        let det = c(0, 0) * c00 + c(0, 1) * c01 + c(0, 2) * c02;
        if det.abs() > min_det {
            let id = 1.0 / det;
            inv[(0, 0)] = c00 * id;
            inv[(1, 0)] = c01 * id;
            inv[(2, 0)] = c02 * id;
            inv[(0, 1)] = (c(0, 2) * c(2, 1) - c(0, 1) * c(2, 2)) * id;
            inv[(1, 1)] = (c(0, 0) * c(2, 2) - c(0, 2) * c(2, 0)) * id;
            inv[(2, 1)] = (c(0, 1) * c(2, 0) - c(0, 0) * c(2, 1)) * id;
            inv[(0, 2)] = (c(0, 1) * c(1, 2) - c(0, 2) * c(1, 1)) * id;
            inv[(1, 2)] = (c(0, 2) * c(1, 0) - c(0, 0) * c(1, 2)) * id;
            inv[(2, 2)] = (c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0)) * id;
        }
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Matrix3};

    #[test]
    fn inverse_matches_nalgebra() {
        let m2 = Matrix2::new(1.2, 0.3, -0.1, 0.9);
        let i2 = inverse_or_identity(&m2, EOS_MIN_CORRECTION_DET);
        assert!((i2 * m2 - Matrix2::identity()).norm() < 1e-14);
        let m3 = Matrix3::new(1.1, 0.2, 0.0, -0.3, 0.8, 0.1, 0.05, 0.0, 1.3);
        let i3 = inverse_or_identity(&m3, EOS_MIN_CORRECTION_DET);
        assert!((i3 * m3 - Matrix3::identity()).norm() < 1e-14);
        assert_eq!(
            inverse_or_identity(&Matrix2::zeros(), EOS_MIN_CORRECTION_DET),
            Matrix2::identity()
        );
    }
}
