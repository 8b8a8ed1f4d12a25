//! Health: the `Check` stage (no non-finite position, velocity or density, no ρ ≤ 0) and the
//! density-ratio limits the driver's health check applies to SPH particles.

use super::Sph;
use landslide_core::{HealthLimits, StepError};
use rayon::prelude::*;

impl<const D: usize> Sph<D> {
    pub(super) fn check(&self) -> Result<(), StepError> {
        let st = &self.store;
        // x·0 is 0 for finite x and NaN for NaN or ±inf, so one vectorisable sum over the
        // columns is NaN exactly when a value is not finite; only then look for the particle.
        // Idle walls (`Neighbours::idle_now`) were not touched by the step: the busy runs only.
        let runs = self.lists.runs(st.len());
        let probe: f64 = runs
            .par_iter()
            .map(|rn| {
                let (x, v, r) = (
                    &st.position[rn.clone()],
                    &st.velocity[rn.clone()],
                    &st.density[rn.clone()],
                );
                let mut acc = 0.0;
                for k in 0..x.len() {
                    acc += (x[k].sum() + v[k].sum() + r[k]) * 0.0;
                    // ρ ≤ 0 is as bad as NaN: √(1/ρ) is then inf or NaN.
                    acc += (1.0 / r[k]).sqrt() * 0.0;
                }
                acc
            })
            .sum();
        if probe == 0.0 {
            return Ok(());
        }
        let bad = (0..st.len())
            .into_par_iter()
            .with_min_len(4096)
            .find_first(|&i| {
                !(st.density[i].is_finite()
                    && st.density[i] > 0.0
                    && st.position[i].iter().all(|v| v.is_finite())
                    && st.velocity[i].iter().all(|v| v.is_finite()))
            });
        match bad {
            None => Ok(()),
            Some(i) => {
                let field = if !st.density[i].is_finite() || st.density[i] <= 0.0 {
                    "density"
                } else if !st.position[i].iter().all(|v| v.is_finite()) {
                    "position"
                } else {
                    "velocity"
                };
                Err(StepError::NonFinite {
                    field,
                    particle_id: st.id[i],
                })
            }
        }
    }
}

/// As MPM, elastoplastic materials get the wide density-ratio range
/// `MPM_FULL_STRESS_DENSITY_RATIO_RANGE` (0.01–2): their stress is integrated from the
/// velocity gradient, never from ρ, so a particle whose density falls only carries a large
/// volume m/ρ. At the front of a spreading granular flow the particles separate (the
/// shipped `granular-collapse-2d`, Drucker–Prager c = 0, has front particles at the cone
/// apex, σ = 0, below ρ/ρ0 = 0.5 by t = 0.22 s while nothing else is wrong); EOS materials
/// keep the default range, where ρ is the pressure.
pub(super) fn health_limits() -> HealthLimits {
    let mut l = HealthLimits::default();
    let (lo, hi) = landslide_core::health::MPM_FULL_STRESS_DENSITY_RATIO_RANGE;
    l.full_stress_density_ratio_min = lo;
    l.full_stress_density_ratio_max = hi;
    l
}
