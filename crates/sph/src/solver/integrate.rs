//! The integrators: symplectic predictor and corrector (two force passes a step, the
//! default) and Verlet (one pass, with a plain Euler step every `verlet_reset_steps`). Wall
//! particles keep their positions and velocities; their densities follow the same update.

use super::columns::cap;
use super::Sph;
use crate::runs::split_runs;
use nalgebra::{Matrix3, SVector};
use rayon::prelude::*;

/// State at the start of a symplectic step, kept by the predictor for the corrector.
#[derive(Clone, Debug, Default)]
pub(super) struct Saved<const D: usize> {
    pub x: Vec<SVector<f64, D>>,
    pub v: Vec<SVector<f64, D>>,
    pub rho: Vec<f64>,
    /// Full-stress laws: the stress and plastic state at the start of the step (the stress
    /// predictor moves the store's to the half step; the constitutive stage restarts from
    /// these).
    pub stress: Vec<Matrix3<f64>>,
    pub state: Vec<f64>,
}

impl<const D: usize> Saved<D> {
    pub fn heap_bytes(&self) -> usize {
        cap(&self.x) + cap(&self.v) + cap(&self.rho) + cap(&self.stress) + cap(&self.state)
    }
}

impl<const D: usize> Sph<D> {
    /// Symplectic predictor: half a step with the derivatives of the first pass.
    pub(super) fn predict(&mut self, dt: f64) {
        let st = &mut self.store;
        let n = st.len();
        // Idle walls (`Neighbours::idle_now`): dρ/dt = 0 leaves them as they are, bit for bit,
        // so the loop walks the runs of the others only (`runs.rs`).
        let runs = self.lists.runs(n);
        let sv = &mut self.saved;
        sv.x.resize(n, SVector::zeros());
        sv.v.resize(n, SVector::zeros());
        sv.rho.resize(n, 0.0);
        let hdt = 0.5 * dt;
        let d = &self.deriv;
        let isw = &self.work.is_wall;
        (
            runs.par_iter(),
            split_runs(&mut st.position, &runs),
            split_runs(&mut st.velocity, &runs),
            split_runs(&mut st.density, &runs),
            split_runs(&mut sv.x, &runs),
            split_runs(&mut sv.v, &runs),
            split_runs(&mut sv.rho, &runs),
        )
            .into_par_iter()
            .for_each(|(r, x, v, rho, x0, v0, r0)| {
                for (k, i) in r.clone().enumerate() {
                    (x0[k], v0[k], r0[k]) = (x[k], v[k], rho[k]);
                    if !isw[i] {
                        x[k] += v[k] * hdt;
                        v[k] += d[i].acc * hdt;
                    }
                    rho[k] += d[i].drho * hdt;
                }
            });
        self.clamp_wall_density();
    }

    /// Symplectic corrector: the whole step from the saved state with the derivatives of the
    /// second pass.
    pub(super) fn correct(&mut self, dt: f64) {
        let st = &mut self.store;
        let runs = self.lists.runs(st.len());
        let d = &self.deriv;
        let isw = &self.work.is_wall;
        let (x0, v0, r0) = (&self.saved.x, &self.saved.v, &self.saved.rho);
        (
            runs.par_iter(),
            split_runs(&mut st.position, &runs),
            split_runs(&mut st.velocity, &runs),
            split_runs(&mut st.density, &runs),
        )
            .into_par_iter()
            .for_each(|(r, x, v, rho)| {
                for (k, i) in r.clone().enumerate() {
                    if !isw[i] {
                        let vn = v0[i] + d[i].acc * dt;
                        x[k] = x0[i] + (v0[i] + vn) * (0.5 * dt);
                        v[k] = vn;
                    }
                    // ρ^{n+1} = ρ^n (2 − ε)/(2 + ε), ε = −(dρ/dt)/ρ · dt (DualSPHysics).
                    let eps = -d[i].drho / rho[k] * dt;
                    rho[k] = r0[i] * (2.0 - eps) / (2.0 + eps);
                }
            });
        self.clamp_wall_density();
    }

    /// Verlet: v^{n+1} = v^{n−1} + 2 dt a^n (ρ alike), x^{n+1} = x^n + dt v^n + ½ dt² a^n.
    pub(super) fn verlet(&mut self, dt: f64) {
        let reset = (self.steps + 1).is_multiple_of(self.num.verlet_reset_steps);
        let st = &mut self.store;
        let d = &self.deriv;
        let isw = &self.work.is_wall;
        (
            st.position.par_iter_mut(),
            st.velocity.par_iter_mut(),
            st.density.par_iter_mut(),
            self.cols.prev_v.par_iter_mut(),
            self.cols.prev_rho.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(2048)
            .for_each(|(i, (x, v, rho, pv, pr))| {
                let (vn, rn) = if reset {
                    (*v + d[i].acc * dt, *rho + d[i].drho * dt)
                } else {
                    (*pv + d[i].acc * (2.0 * dt), *pr + d[i].drho * (2.0 * dt))
                };
                *pr = *rho;
                *rho = rn;
                if !isw[i] {
                    *x += *v * dt + d[i].acc * (0.5 * dt * dt);
                    *pv = *v;
                    *v = vn;
                }
            });
        self.clamp_wall_density();
    }
}
