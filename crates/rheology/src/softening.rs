//! Strain softening and strain-rate dependence of strength, shared by
//! [`CoulombYield`](crate::CoulombYield), [`MohrCoulomb`](crate::MohrCoulomb) and
//! [`DruckerPrager`](crate::DruckerPrager).
//!
//! **Softening** (Einav & Randolph 2005; used by Dong et al. 2017 and paper 002 with
//! sensitivity `S_t = 40`): with `ξ` the accumulated plastic shear strain (`state[0]`),
//!
//! ```text
//! c(ξ) = c_res + (c_peak − c_res) · exp(−3 ξ / ξ95),     c_res = c_peak / S_t
//! φ(ξ) = φ_res + (φ_peak − φ_res) · exp(−3 ξ / ξ95)      (only if residual_friction_angle is given)
//! ```
//!
//! `ξ95` is the strain at which 95 % of the loss has happened (`e^(−3) = 0.0498`).
//! `S_t = 1` keeps the peak strength while still tracking `ξ` (useful for output).
//!
//! **Rate effect** (same sources, paper 002: `η = 0.0167`): the cohesion is multiplied by
//! `1 + η · log10(max(|γ̇|, γ̇_ref) / γ̇_ref)`, with `|γ̇|` the shear rate of
//! [`kinematics::shear_rate`](crate::kinematics::shear_rate). It scales the cohesion only
//! (for the undrained `φ = 0` analyses it was written for, that is the whole strength).
//!
//! Softening is explicit: a step uses the strength at the strain of the start of the
//! step, then adds its plastic increment. With the small explicit time steps of SPH and
//! MPM the lag is one step and it keeps every return map exact and non-iterative.
//!
//! **Internal length** (optional `internal_length` ℓ, m). Local softening has no length
//! scale: the plastic strain localises into a band one particle or cell wide and the
//! softened volume, hence the runout, changes with the resolution (Bažant & Jirásek 2002,
//! J. Eng. Mech. 128(11), §2). With ℓ set the strength is read at the *over-non-local*
//! strain (Vermeer & Brinkgreve 1994; Brinkgreve 1994 thesis; Galavi & Schweiger 2010,
//! Int. J. Geomech. 10(1))
//!
//! ```text
//! ξ*  = max(0, (1 − m) ξ + m ξ̄),      ξ̄(x) = Σ_j w(|x − x_j|) V_j ξ_j / Σ_j w(|x − x_j|) V_j
//! w(r) = (1 − r²/ℓ²)²  for r < ℓ, else 0          (Bažant & Jirásek 2002, eq. 9: bell function,
//!                                                  interaction radius R = ℓ)
//! ```
//!
//! with `m = nonlocal_factor` (default 2; `m = 1` is the plain non-local average, which
//! delays but does not stop localisation in softening plasticity: Jirásek & Rolshoven 2003,
//! Int. J. Eng. Sci. 41; Galavi & Schweiger 2010 use m = 2). In 2D the bell of radius ℓ
//! has the second moment of the Gaussian `exp(−(r/ℓ_G)²)` with `ℓ_G = ℓ/2` (in 3D with
//! `ℓ_G = √2 ℓ/3 ≈ 0.47 ℓ`). `state[0]` keeps
//! accumulating the *local* increments; `state[1]` holds ξ*, filled by the method before
//! each stress update (it knows the neighbours: `landslide_core::nonlocal`), so the law
//! stays a pure function of one point. Without `internal_length` the law carries one state
//! entry and reads ξ = `state[0]`, as before.

use crate::check;
use crate::law::LawError;
use serde::{Deserialize, Serialize};

/// Exponential strain softening from peak to residual strength.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Softening {
    /// Sensitivity `S_t = c_peak / c_res` (≥ 1; paper 002: 40).
    pub sensitivity: f64,
    /// Plastic shear strain at 95 % strength loss, `ξ95` (> 0, dimensionless).
    pub strain_95: f64,
    /// Residual friction angle (degrees); when absent the friction angle does not soften.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual_friction_angle: Option<f64>,
    /// Internal length ℓ (m, > 0): interaction radius of the non-local average of ξ; when
    /// absent softening is local (module docs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub internal_length: Option<f64>,
    /// Over-non-local factor m (≥ 1, default 2) in `ξ* = (1 − m) ξ + m ξ̄`; only with
    /// `internal_length`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nonlocal_factor: Option<f64>,
}

/// The non-local regularisation of a softening law: what the method needs to fill the
/// strength strain `state[1]` (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nonlocal {
    /// Interaction radius ℓ of the bell weight (m).
    pub length: f64,
    /// Over-non-local factor m.
    pub factor: f64,
}

/// Default over-non-local factor m (Vermeer & Brinkgreve 1994; Galavi & Schweiger 2010).
pub const DEFAULT_NONLOCAL_FACTOR: f64 = 2.0;

/// Index of the local accumulated plastic shear strain ξ in a softening law's state.
pub const LOCAL_STRAIN: usize = 0;
/// Index of the strain the strength is read at, ξ*, when the law has an internal length.
pub const STRENGTH_STRAIN: usize = 1;

impl Nonlocal {
    /// Bell weight `(1 − r²/ℓ²)²` for `r² < ℓ²`, else 0 (Bažant & Jirásek 2002, eq. 9).
    #[inline]
    pub fn weight(&self, r2: f64) -> f64 {
        let q = 1.0 - r2 / (self.length * self.length);
        if q > 0.0 {
            q * q
        } else {
            0.0
        }
    }

    /// `ξ* = max(0, (1 − m) ξ + m ξ̄)` from the local strain and its non-local average.
    #[inline]
    pub fn strength_strain(&self, local: f64, average: f64) -> f64 {
        ((1.0 - self.factor) * local + self.factor * average).max(0.0)
    }
}

/// Strain-rate factor `1 + η log10(max(|γ̇|, γ̇_ref)/γ̇_ref)` on the cohesion.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RateEffect {
    /// `η` per decade of shear rate (≥ 0; paper 002: 0.0167).
    pub coefficient: f64,
    /// Reference shear rate `γ̇_ref` (s⁻¹, > 0) below which there is no rate effect.
    pub reference_rate: f64,
}

impl Softening {
    /// The non-local regularisation, if `internal_length` is set.
    #[inline]
    pub fn nonlocal(&self) -> Option<Nonlocal> {
        self.internal_length.map(|length| Nonlocal {
            length,
            factor: self.nonlocal_factor.unwrap_or(DEFAULT_NONLOCAL_FACTOR),
        })
    }

    /// Per-point state: ξ, and ξ* with an internal length.
    #[inline]
    pub fn state_len(&self) -> usize {
        if self.internal_length.is_some() {
            2
        } else {
            1
        }
    }

    /// The strain the strength is read at: ξ* (`state[1]`) with an internal length, else ξ.
    #[inline]
    pub fn strength_strain(&self, state: &[f64]) -> f64 {
        if self.internal_length.is_some() {
            state[STRENGTH_STRAIN]
        } else {
            state[LOCAL_STRAIN]
        }
    }

    /// Fraction of the peak-to-residual gap that remains at strain `xi`: `exp(−3 ξ/ξ95)`.
    #[inline]
    pub fn remaining(&self, xi: f64) -> f64 {
        (-3.0 * xi.max(0.0) / self.strain_95).exp()
    }

    /// Cohesion at strain `xi` for peak cohesion `c_peak`.
    #[inline]
    pub fn cohesion(&self, c_peak: f64, xi: f64) -> f64 {
        let c_res = c_peak / self.sensitivity;
        c_res + (c_peak - c_res) * self.remaining(xi)
    }

    /// Friction angle (degrees) at strain `xi` for peak angle `phi_peak`.
    #[inline]
    pub fn friction_angle(&self, phi_peak: f64, xi: f64) -> f64 {
        match self.residual_friction_angle {
            Some(phi_res) => phi_res + (phi_peak - phi_res) * self.remaining(xi),
            None => phi_peak,
        }
    }

    /// Checks, with `friction_angle` the law's peak angle (degrees).
    pub fn validate(&self, friction_angle: f64) -> Result<(), LawError> {
        check::finite("softening.sensitivity", self.sensitivity)?;
        if self.sensitivity < 1.0 {
            return Err(LawError {
                field: "softening.sensitivity",
                message: format!("must be ≥ 1 (peak over residual), got {}", self.sensitivity),
            });
        }
        check::positive("softening.strain_95", self.strain_95)?;
        if let Some(r) = self.residual_friction_angle {
            check::in_range("softening.residual_friction_angle", r, 0.0, 90.0, "°")?;
            check::at_most(
                "softening.residual_friction_angle",
                r,
                friction_angle,
                "friction_angle",
            )?;
        }
        if let Some(l) = self.internal_length {
            check::positive("softening.internal_length", l)?;
        }
        if let Some(m) = self.nonlocal_factor {
            check::finite("softening.nonlocal_factor", m)?;
            if self.internal_length.is_none() {
                return Err(LawError {
                    field: "softening.nonlocal_factor",
                    message: "needs softening.internal_length (the averaging radius)".into(),
                });
            }
            if m < 1.0 {
                return Err(LawError {
                    field: "softening.nonlocal_factor",
                    message: format!("must be ≥ 1 (1 = plain non-local average), got {m}"),
                });
            }
        }
        Ok(())
    }
}

impl RateEffect {
    /// `1 + η log10(max(|γ̇|, γ̇_ref)/γ̇_ref)` (≥ 1).
    #[inline]
    pub fn factor(&self, shear_rate: f64) -> f64 {
        1.0 + self.coefficient * (shear_rate.max(self.reference_rate) / self.reference_rate).log10()
    }

    pub fn validate(&self) -> Result<(), LawError> {
        check::non_negative("rate_effect.coefficient", self.coefficient)?;
        check::positive("rate_effect.reference_rate", self.reference_rate)
    }
}

/// Checks of a law's optional `softening` and `rate_effect` blocks, in that order, with
/// `friction_angle` the law's peak angle (degrees); shared by every law that offers them.
pub fn validate_options(
    softening: Option<&Softening>,
    rate_effect: Option<&RateEffect>,
    friction_angle: f64,
) -> Result<(), LawError> {
    if let Some(s) = softening {
        s.validate(friction_angle)?;
    }
    if let Some(r) = rate_effect {
        r.validate()?;
    }
    Ok(())
}

/// Peak strength plus optional softening and rate effect: what a law evaluates per step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Strength {
    /// Cohesion (Pa).
    pub cohesion: f64,
    /// Friction angle (radians).
    pub friction: f64,
}

/// Current strength: peak `(c, φ°)` softened at strain `xi` and scaled by the rate factor.
#[inline]
pub fn strength(
    cohesion: f64,
    friction_angle_deg: f64,
    softening: Option<&Softening>,
    rate: Option<&RateEffect>,
    xi: f64,
    shear_rate: f64,
) -> Strength {
    let (mut c, phi) = match softening {
        Some(s) => (
            s.cohesion(cohesion, xi),
            s.friction_angle(friction_angle_deg, xi),
        ),
        None => (cohesion, friction_angle_deg),
    };
    if let Some(r) = rate {
        c *= r.factor(shear_rate);
    }
    Strength {
        cohesion: c,
        friction: phi.to_radians(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ninety_five_percent_loss_at_strain_95() {
        let s = Softening {
            sensitivity: 40.0,
            strain_95: 0.2,
            residual_friction_angle: Some(20.0),
            internal_length: None,
            nonlocal_factor: None,
        };
        // Peak at ξ = 0.
        assert_eq!(s.cohesion(15e3, 0.0), 15e3);
        // At ξ95 the remaining fraction is e^−3 = 0.049787 (≈ 5 %), by definition.
        let c = s.cohesion(15e3, 0.2);
        let c_res = 15e3 / 40.0;
        assert!(((c - c_res) / (15e3 - c_res) - (-3.0f64).exp()).abs() < 1e-14);
        // Residual c_peak / S_t at large strain (paper 002: S_t = 40).
        assert!((s.cohesion(15e3, 1e3) - c_res).abs() < 1e-9 * c_res);
        assert!((s.friction_angle(30.0, 1e3) - 20.0).abs() < 1e-12);
    }

    #[test]
    fn rate_factor_one_decade() {
        let r = RateEffect {
            coefficient: 0.0167,
            reference_rate: 1e-3,
        };
        // Below the reference rate: factor 1; one decade above: 1 + η.
        assert_eq!(r.factor(0.0), 1.0);
        assert!((r.factor(1e-2) - 1.0167).abs() < 1e-14);
    }
}
