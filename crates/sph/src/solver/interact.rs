//! The `Interact` stage: the pass of `pass.rs` in the variant the scene needs (chosen once
//! per pass from `Flags`; the multiphase form in scenes with saturated soil), then the local
//! damping of the moving particles' accelerations and the maxima the time-step rule reads.

use super::Sph;
use crate::kernel::{Cubic, KernelKind, Wendland};
use crate::numerics::{BoundaryModel, DensityDiffusion};
use crate::pass::{interact, interact_multi, Deriv, PassInput, PassParams};
use landslide_core::damping::cundall;
use nalgebra::SVector;
use rayon::prelude::*;

impl<const D: usize> Sph<D> {
    /// One interaction pass with step `dt` (friction impulse limit); `grad`: also the
    /// velocity gradient (when a stress term needs it).
    pub(super) fn interact(&mut self, grad: bool, dt: f64) {
        // Idle walls are skipped (`Neighbours::idle_now`; their outputs are the defaults).
        let runs = self.lists.runs_now(self.store.len());
        let inp = PassInput {
            pd: &self.work.pd,
            sr2: &self.work.sr2,
            vg: &self.work.vg,
            eta: &self.cols.eta,
            art: &self.work.art,
            normal: &self.cols.normal,
            mu: &self.cols.mu,
            khyd: &self.work.khyd,
            fs: &self.work.fs,
            wc: &self.work.wc,
            needs_grad: self.multi.as_ref().map_or(&[], |m| &m.masks.needs_grad[..]),
            alpha: self.multi.as_ref().map_or(&[], |m| &m.masks.alpha[..]),
            runs: &runs,
        };
        let h = self.kernel.h;
        let f = self.flags;
        let prm = PassParams {
            kernel: self.kernel,
            gravity: self.gravity,
            alpha: self.num.alpha(),
            delta: if self.num.density_diffusion == DensityDiffusion::None {
                0.0
            } else {
                self.num.delta
            },
            eta2: 0.01 * h * h,
            dt,
            inv_wdp: 1.0 / self.kernel.w(self.store_dp()),
            art_n: self.num.artificial_stress_exponent,
            kernel_correction: self.num.kernel_correction,
            art: f.art,
            wall_continuity: self.num.boundary == BoundaryModel::Dynamic,
            periodic: self.periodic,
        };
        // The velocity gradient is only requested when a stress term needs it.
        let grad = grad && f.stress;
        let (d, l, nl) = (&mut self.deriv, &mut self.vgrad, &self.lists.list);
        macro_rules! run_multi {
            ($s:expr, $g:expr, $sl:expr) => {
                match prm.kernel.kind {
                    KernelKind::WendlandC2 => {
                        interact_multi::<D, Wendland, $s, $g, $sl>(&inp, nl, &prm, d, l)
                    }
                    KernelKind::CubicSpline => {
                        interact_multi::<D, Cubic, $s, $g, $sl>(&inp, nl, &prm, d, l)
                    }
                }
            };
        }
        if f.multi {
            // Per particle: the velocity gradient where its law needs it, the viscous term
            // where its apparent viscosity is non-zero (`pass::interact_multi`).
            match (f.full, grad, f.slip) {
                (false, false, false) => run_multi!(false, false, false),
                (false, false, true) => run_multi!(false, false, true),
                (false, true, false) => run_multi!(false, true, false),
                (false, true, true) => run_multi!(false, true, true),
                (true, false, false) => run_multi!(true, false, false),
                (true, false, true) => run_multi!(true, false, true),
                (true, true, false) => run_multi!(true, true, false),
                (true, true, true) => run_multi!(true, true, true),
            }
        } else {
            interact_standard(f, grad, &inp, &prm, nl, d, l);
        }
        self.finish_interact();
    }
}

/// The standard pass (scenes without saturated soil), in the variant of `Flags`.
fn interact_standard<const D: usize>(
    f: super::plan::Flags,
    grad: bool,
    inp: &PassInput<'_, D>,
    prm: &PassParams<D>,
    nl: &landslide_core::neighbour::NeighbourList,
    d: &mut [Deriv<D>],
    l: &mut [nalgebra::SMatrix<f64, D, D>],
) {
    macro_rules! run {
        ($s:expr, $g:expr, $sl:expr, $v:expr) => {
            match prm.kernel.kind {
                KernelKind::WendlandC2 => {
                    interact::<D, Wendland, $s, $g, $sl, $v>(inp, nl, prm, d, l)
                }
                KernelKind::CubicSpline => {
                    interact::<D, Cubic, $s, $g, $sl, $v>(inp, nl, prm, d, l)
                }
            }
        };
    }
    match (f.full, grad, f.slip, f.eos_dev) {
        (false, false, false, false) => run!(false, false, false, false),
        (false, false, true, false) => run!(false, false, true, false),
        (false, false, false, true) => run!(false, false, false, true),
        (false, false, true, true) => run!(false, false, true, true),
        (false, true, false, _) => run!(false, true, false, true),
        (false, true, true, _) => run!(false, true, true, true),
        (true, false, false, false) => run!(true, false, false, false),
        (true, false, true, false) => run!(true, false, true, false),
        (true, false, false, true) => run!(true, false, false, true),
        (true, false, true, true) => run!(true, false, true, true),
        (true, true, false, false) => run!(true, true, false, false),
        (true, true, true, false) => run!(true, true, true, false),
        (true, true, false, true) => run!(true, true, false, true),
        (true, true, true, true) => run!(true, true, true, true),
    }
}

impl<const D: usize> Sph<D> {
    /// After a pass: local damping and the time-step maxima.
    fn finish_interact(&mut self) {
        if self.num.damping > 0.0 {
            local_damping(
                self.num.damping,
                &self.work.is_wall,
                &self.store.velocity,
                &mut self.deriv,
            );
        }
        // Idle walls hold the pass's wall defaults (zero acceleration and μ), which raise
        // neither maximum: the busy runs only.
        let runs = self.lists.runs_now(self.store.len());
        let deriv = &self.deriv;
        let (ma, mv) = runs
            .par_iter()
            .map(|r| {
                deriv[r.clone()]
                    .iter()
                    .fold((0.0, 0.0), |a: (f64, f64), d| {
                        (a.0.max(d.acc.norm_squared()), a.1.max(d.visc))
                    })
            })
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
        self.bounds.max_acc = ma.sqrt();
        self.bounds.max_visc = mv;
    }

    /// The particle spacing dp, from h = coefh·√D·dp.
    fn store_dp(&self) -> f64 {
        self.kernel.h / (self.num.coefh * (D as f64).sqrt())
    }
}

/// Local (Cundall 1987) damping of each moving particle's unbalanced force
/// (`landslide_core::damping::cundall`, the rule MPM applies to its nodal forces) with the
/// particle's velocity; wall particles are left alone.
fn local_damping<const D: usize>(
    alpha: f64,
    is_wall: &[bool],
    velocity: &[SVector<f64, D>],
    deriv: &mut [Deriv<D>],
) {
    deriv
        .par_iter_mut()
        .zip(velocity.par_iter())
        .zip(is_wall.par_iter())
        .with_min_len(2048)
        .for_each(|((d, v), &wall)| {
            if !wall {
                cundall(alpha, &mut d.acc, v);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_damping_removes_alpha_of_the_force_along_the_motion() {
        // Cundall (1987): a_c − α |a_c| sign(v_c). Falling particle with a = g: a(1 − α);
        // rising against gravity: |a|(1 + α); at rest or a wall: untouched.
        let g = -9.81;
        let mut d = vec![
            Deriv::<2> {
                acc: SVector::<f64, 2>::new(2.0, g),
                ..Default::default()
            };
            4
        ];
        let v = vec![
            SVector::<f64, 2>::new(1.0, -3.0),
            SVector::<f64, 2>::new(-1.0, 3.0),
            SVector::<f64, 2>::new(0.0, 0.0),
            SVector::<f64, 2>::new(1.0, -3.0),
        ];
        let wall = vec![false, false, false, true];
        local_damping(0.05, &wall, &v, &mut d);
        assert_eq!(d[0].acc, SVector::<f64, 2>::new(2.0 * 0.95, g * 0.95));
        assert_eq!(d[1].acc, SVector::<f64, 2>::new(2.0 * 1.05, g * 1.05));
        assert_eq!(d[2].acc, SVector::<f64, 2>::new(2.0, g));
        assert_eq!(d[3].acc, SVector::<f64, 2>::new(2.0, g));
    }
}
