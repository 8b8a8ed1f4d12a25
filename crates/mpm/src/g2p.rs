//! Grid to particle: the G2P gather of the particle velocities (FLIP/PIC blend or APIC) and
//! of the move velocity, the move of the points, and their projection back onto a boundary
//! they ended slightly behind (the point side of the contact; deep ones stop the run).

use crate::numerics::{DampingOn, ShapeKind, Transfer};
use crate::parallel::{POINTS_PER_HEAVY_TASK, POINTS_PER_TASK};
use crate::solver::Mpm;
use landslide_core::damping::cundall;
use landslide_core::StepError;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

impl<const D: usize> Mpm<D> {
    #[inline(never)]
    pub(crate) fn g2p(&mut self) {
        let inv = self.inv_dx;
        let grid = &self.grid;
        let stencils = &self.stencils;
        let n = self.store.len();
        self.v_move.resize(n, SVector::zeros());
        if self.num.damping > 0.0 && self.num.damping_on == DampingOn::Points {
            self.v_before_g2p.clone_from(&self.store.velocity);
        }
        let pos = &self.store.position;
        // Sleeping points (`crate::sleep`) keep their velocity (zero) and affine matrix and
        // do not move.
        let asleep = self.sleep.as_ref().filter(|s| s.any).map(|s| &s.asleep[..]);
        match self.num.transfer {
            Transfer::FlipPic => {
                let theta = self.num.flip_fraction;
                self.store
                    .velocity
                    .par_iter_mut()
                    .with_min_len(POINTS_PER_HEAVY_TASK)
                    .zip(self.v_move.par_iter_mut())
                    .enumerate()
                    .for_each(|(p, (v, vm))| {
                        if asleep.is_some_and(|a| a[p]) {
                            *vm = SVector::zeros();
                            return;
                        }
                        let xi = pos[p] * inv;
                        let mut vg = SVector::<f64, D>::zeros();
                        let mut dv = SVector::<f64, D>::zeros();
                        stencils[p].for_each_ref(
                            &grid.nodes,
                            &grid.layout,
                            inv,
                            &xi,
                            |node, w, _g, _d| {
                                vg += node.velocity * w;
                                dv += (node.velocity - node.velocity_old) * w;
                            },
                        );
                        *v = (*v + dv) * theta + vg * (1.0 - theta);
                        *vm = vg;
                    });
            }
            Transfer::Apic => {
                // C_p = B_p D_p⁻¹ with D_p = dx²/4 I for the quadratic B-spline (Jiang et al.
                // 2015, eq. 8); for linear and GIMP, C_p = Σ v_i ∇N_iᵀ (their §5.3 choice).
                let quadratic = self.num.shape == ShapeKind::QuadraticBspline;
                let affine = self.store.affine.as_mut().expect("allocated for APIC");
                self.store
                    .velocity
                    .par_iter_mut()
                    .with_min_len(POINTS_PER_HEAVY_TASK)
                    .zip(self.v_move.par_iter_mut())
                    .zip(affine.par_iter_mut())
                    .enumerate()
                    .for_each(|(p, ((v, vm), c))| {
                        if asleep.is_some_and(|a| a[p]) {
                            *vm = SVector::zeros();
                            return;
                        }
                        let xi = pos[p] * inv;
                        let mut vg = SVector::<f64, D>::zeros();
                        let mut cm = SMatrix::<f64, D, D>::zeros();
                        stencils[p].for_each_ref(
                            &grid.nodes,
                            &grid.layout,
                            inv,
                            &xi,
                            |node, w, g, d| {
                                let vel = node.velocity;
                                vg += vel * w;
                                if quadratic {
                                    cm += vel * d.transpose() * (4.0 * w * inv);
                                } else {
                                    cm += vel * g.transpose();
                                }
                            },
                        );
                        *v = vg;
                        *vm = vg;
                        *c = cm;
                    });
            }
        }
    }

    /// Local damping (Cundall 1987) of each point's acceleration over the step
    /// (`numerics.mpm.damping_on = "points"`), `Δv_p = v_p(G2P) − v_p(before)`: per component
    /// `Δv ← Δv − α |Δv| sign(v_before)`, the rule SPH applies to each particle's acceleration
    /// (`landslide_core::damping`), so both methods damp the same thing. With FLIP/PIC the
    /// change also holds the PIC share's pull toward the grid velocity, `(1 − θ)(Σ N v_i −
    /// v_p)` (negligible at the default θ = 0.999), and with APIC the whole transfer's: those
    /// are not accelerations and SPH has no counterpart, so `points` is meant for FLIP.
    ///
    /// On the nodes (the default) the rule meets forces that cancel between nodes (the shear
    /// that carries a sliding body's basal friction into it is +F on the base nodes and −F
    /// above), and it takes α of each |f_i|: α Σ|f_i| ≫ α |Σ f_i|. Measured (README,
    /// "Damping"): `mediterranean-2d` loses 177 / 316 m of runout to α = 0.05 at dp 5 / 2.5 on
    /// the nodes, 102 / 187 m on the points, SPH 50 / 87 m. The move velocity of this step
    /// (`v_move`) is the grid's; the damped velocities reach the grid through the MUSL remap
    /// and the next P2G.
    #[inline(never)]
    pub(crate) fn point_damping(&mut self) {
        let alpha = self.num.damping;
        self.store
            .velocity
            .par_iter_mut()
            .with_min_len(POINTS_PER_TASK)
            .zip(self.v_before_g2p.par_iter())
            .for_each(|(v, v0)| {
                let mut dv = *v - v0;
                cundall(alpha, &mut dv, v0);
                *v = v0 + dv;
            });
    }

    #[inline(never)]
    pub(crate) fn move_points(&mut self, dt: f64) {
        self.store
            .position
            .par_iter_mut()
            .with_min_len(POINTS_PER_TASK)
            .zip(self.v_move.par_iter())
            .for_each(|(x, v)| *x += v * dt);
    }

    /// Points that ended a step slightly behind a boundary (less than the penetration
    /// tolerance) are put back on the surface and lose their inward normal velocity.
    #[inline(never)]
    pub(crate) fn project(&mut self) -> Result<(), StepError> {
        let Some(contact) = &self.contact else {
            return Ok(());
        };
        let tol = self.num.penetration_tolerance * self.dx;
        let ids = &self.store.id;
        let asleep = self.sleep.as_ref().filter(|s| s.any).map(|s| &s.asleep[..]);
        let (stencils, near, layout) =
            (&self.stencils, &self.contact_cache.near, &self.grid.layout);
        let first_bad = self
            .store
            .position
            .par_iter_mut()
            .with_min_len(POINTS_PER_HEAVY_TASK)
            .zip(self.store.velocity.par_iter_mut())
            .enumerate()
            .filter_map(|(p, (x, v))| {
                // A sleeping point has not moved since it was projected.
                if asleep.is_some_and(|a| a[p]) {
                    return None;
                }
                // Only points whose nearest node of this step is near a boundary can be behind
                // one (see `near_distance`).
                let mut centre = 0usize;
                for a in 0..D {
                    centre +=
                        (stencils[p].axes[a].base + 1 - layout.lo[a]) as usize * layout.stride[a];
                }
                if !near[centre] {
                    return None;
                }
                for b in &contact.boundaries {
                    if let Some((d, n)) = b.behind(x) {
                        if d < -tol {
                            return Some((p, -d));
                        }
                        *x -= n * d;
                        let vn = v.dot(&n);
                        if vn < 0.0 {
                            *v -= n * vn;
                        }
                    }
                }
                None
            })
            .min_by_key(|&(p, _)| p);
        match first_bad {
            Some((p, depth)) => Err(StepError::Penetration {
                particle_id: ids[p],
                depth_m: depth,
            }),
            None => Ok(()),
        }
    }
}
