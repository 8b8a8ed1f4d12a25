//! Coulomb-yield viscoplastic fluid (paper 000 eq. 6, `τ = c + σ tanφ`), regularised like
//! Bingham so that it can replace HBP in a scene:
//!
//! ```text
//! τy = c + max(p, 0) tanφ,   η = min(μ + τy (1 − e^(−m|γ̇|)) / |γ̇|, η_max),   σ = −p I + 2 η D'
//! ```
//!
//! `p` is the method's EOS pressure (compression positive), clamped at 0 so tension never
//! gives a negative strength. Because τy grows with p, the zero-rate limit `μ + τy m` is
//! unbounded; `max_viscosity` (η_max, required) caps it, which is also the bound the
//! viscous time step uses. Below yield the material creeps at η_max; above it (`m|γ̇| ≫ 1`,
//! η below the cap) the shear stress is `μ|γ̇| + τy`.
//!
//! With `softening` (see [`crate::softening`]), `c` and optionally `φ` soften with the
//! accumulated shear strain `ξ = ∫|γ̇| dt` (`state[0]`: a viscoplastic fluid has no elastic
//! part, so all its deformation counts); `rate_effect` scales `c`. Without softening the law
//! carries no state.

use crate::check;
use crate::kinematics::shear_rate;
use crate::law::{LawError, Parameters, PressureSource, Rheology, StressInput, StressOutput};
use crate::regularisation::yield_viscosity;
use crate::softening::{self, strength, RateEffect, Softening};
use crate::viscous::viscous_update;
use serde::{Deserialize, Serialize};

/// `{"law": "coulomb_yield", "cohesion": 0, "friction_angle": 30, "regularisation": 1000, "max_viscosity": 1e4}`
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CoulombYield {
    /// Cohesion c (Pa), the peak value when softening.
    pub cohesion: f64,
    /// Friction angle φ (degrees, 0 ≤ φ < 90).
    pub friction_angle: f64,
    /// Viscosity μ added to the yield part (Pa·s, default 0).
    #[serde(default)]
    pub viscosity: f64,
    /// Papanastasiou exponent m (s).
    pub regularisation: f64,
    /// Cap η_max on the apparent viscosity (Pa·s).
    pub max_viscosity: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub softening: Option<Softening>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_effect: Option<RateEffect>,
}

impl Parameters for CoulombYield {
    fn validate(&self) -> Result<(), LawError> {
        check::non_negative("cohesion", self.cohesion)?;
        check::in_range("friction_angle", self.friction_angle, 0.0, 90.0, "°")?;
        check::non_negative("viscosity", self.viscosity)?;
        check::positive("regularisation", self.regularisation)?;
        check::positive("max_viscosity", self.max_viscosity)?;
        softening::validate_options(
            self.softening.as_ref(),
            self.rate_effect.as_ref(),
            self.friction_angle,
        )
    }
}

impl CoulombYield {
    /// Yield stress `τy = c + max(p,0) tanφ` at pressure `p`, strain `xi` and rate `g`.
    #[inline]
    pub fn yield_stress(&self, pressure: f64, xi: f64, g: f64) -> f64 {
        let s = strength(
            self.cohesion,
            self.friction_angle,
            self.softening.as_ref(),
            self.rate_effect.as_ref(),
            xi,
            g,
        );
        s.cohesion + pressure.max(0.0) * s.friction.tan()
    }
}

impl<const D: usize> Rheology<D> for CoulombYield {
    fn pressure_source(&self) -> PressureSource {
        PressureSource::EquationOfState
    }
    fn max_apparent_viscosity(&self) -> f64 {
        self.max_viscosity
    }
    fn p_wave_speed(&self, _density: f64) -> Option<f64> {
        None
    }
    fn state_len(&self) -> usize {
        self.softening.map_or(0, |s| s.state_len())
    }
    #[inline]
    fn update(&self, input: &StressInput<D>, state: &mut [f64]) -> StressOutput {
        viscous_update(input, |d| {
            let g = shear_rate(d);
            // ξ (or, with an internal length, the method's non-local ξ* in state[1]).
            let xi = match &self.softening {
                Some(s) => s.strength_strain(state),
                None => 0.0,
            };
            let tau_y = self.yield_stress(input.pressure, xi, g);
            if self.softening.is_some() {
                state[0] += g * input.dt;
            }
            (self.viscosity + yield_viscosity(tau_y, self.regularisation, g))
                .min(self.max_viscosity)
        })
    }
}
