//! The time-step rule: the stable dt of the next step from the fastest wave, the fastest
//! point, the bulk viscosity of the smoothed EOS materials and the viscous bound.

use crate::parallel::POINTS_PER_TASK;
use crate::solver::Mpm;
use crate::water::Carrier;
use rayon::prelude::*;

impl<const D: usize> Mpm<D> {
    /// `dt = C dx / (c_p + |v|max)` with c_p the largest wave speed of the scene's materials
    /// (EOS c0 or √((K + 4G/3)/ρ); two-phase: at the least porosity of the saturated points
    /// when it is below the initial one), and `dt ≤ C_ν ρ0 dx²/η_max` for viscous laws.
    pub(crate) fn stable_time_step(&self) -> f64 {
        let vmax = self
            .store
            .velocity
            .par_iter()
            .with_min_len(POINTS_PER_TASK)
            .map(|v| v.norm())
            .reduce(|| 0.0, f64::max);
        // Two-phase: the pore water may outrun its skeleton (the materials' wave speeds are
        // the two-phase ones there, `crate::water::TwoPhase::wave_speed`).
        let vmax = match (&self.water, &self.store.water_velocity) {
            (Some(_), Some(w)) => w
                .par_iter()
                .with_min_len(POINTS_PER_TASK)
                .map(|v| v.norm())
                .reduce(|| vmax, f64::max),
            _ => vmax,
        };
        let mut c = self.models.iter().map(|m| m.wave_speed).fold(0.0, f64::max);
        // Two-phase: a skeleton compressed below its initial porosity stiffens its pore
        // water (`crate::water::TwoPhase::wave_speed_at`); the least porosity of the
        // saturated points bounds the wave speed of every saturated material it is below.
        if let (Some(ws), Some(porosity)) = (&self.water, &self.store.porosity) {
            let setup = &ws.setup;
            let (phase, material) = (&self.store.phase, &self.store.material);
            let least = porosity
                .par_iter()
                .with_min_len(POINTS_PER_TASK)
                .enumerate()
                .filter(|&(p, _)| {
                    matches!(setup.carrier(phase[p], material[p]), Carrier::Saturated(_))
                })
                .map(|(_, &n)| n)
                .reduce(|| f64::INFINITY, f64::min);
            for (m, carrier) in setup.carriers.iter().enumerate() {
                if let Carrier::Saturated(pore) = carrier {
                    if least < pore.porosity {
                        c = c.max(setup.wave_speed_at(m, least).unwrap_or(0.0));
                    }
                }
            }
        }
        let mut dt = self.num.cfl * self.dx / (c + vmax);
        // With the linear bulk viscosity Q = b1 c0 the stable step of a smoothed EOS material is
        // dx / (Q + √(Q² + c0²)) (Wilkins 1980; LS-DYNA theory manual, bulk viscosity): 0.41 dx/c0
        // for b1 = 1, above the default cfl·dx/c0 = 0.3 dx/c0, so the default step is unchanged.
        if self.smoothing.any && self.num.bulk_viscosity > 0.0 {
            let b1 = self.num.bulk_viscosity;
            for (m, &on) in self.models.iter().zip(&self.smoothing.materials) {
                if on {
                    dt = dt.min(self.dx / (m.c0 * (b1 + (1.0 + b1 * b1).sqrt())));
                }
            }
        }
        for m in &self.models {
            if m.eta_max > 0.0 && m.eta_max.is_finite() {
                dt = dt.min(self.num.viscous_cfl * m.rho0 * self.dx * self.dx / m.eta_max);
            }
        }
        dt
    }
}
