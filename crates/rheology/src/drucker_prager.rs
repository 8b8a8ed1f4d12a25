//! Elastoplastic Drucker–Prager, the smooth cone matched to Mohr–Coulomb in plane strain
//! (for the flow rule it is used with), with Jaumann-objective elastic trial, non-associated
//! flow, apex return and optional strain softening.
//!
//! ```text
//! f = √J2 + η σm − ξ c ≤ 0,      g = √J2 + η̄ σm,      σm = tr σ / 3 (tension positive)
//! ```
//!
//! **Plane-strain match for the flow rule in use.** In plane strain the plastic strain rate
//! out of the plane is zero, `∂g/∂σzz = 0`, so at yield `s_zz = −(2/3) η̄ √J2`. With the in-plane
//! radius and centre `τ = (σ1 − σ3)/2`, `p = (σ1 + σ3)/2` that gives `√J2 = τ/√(1 − η̄²/3)` and
//! `σm = p − η̄ √J2/3`, so `f = 0` reads `τ A + η p = ξ c` with `A = (1 − η η̄/3)/√(1 − η̄²/3)`.
//! Mohr–Coulomb in plane strain is `τ + p sinφ = c cosφ`; the two have the same plane-strain
//! limit when `η/A = sinφ` and `ξ/A = cosφ`, and the same plane-strain dilatancy
//! `ε̇v/(ε̇1 − ε̇3) = sinψ` when `η̄/√(1 − η̄²/3) = sinψ`:
//!
//! ```text
//! η̄ = 3 tanψ / √(9 + 12 tan²ψ)                 (= sinψ / √(1 + sin²ψ/3))
//! η  = sinφ / (√(1 − η̄²/3) + η̄ sinφ / 3)
//! ξ  = cosφ (1 − η η̄/3) / √(1 − η̄²/3)          (= η cotφ: the apex stays at c cotφ)
//! ```
//!
//! For associated flow (ψ = φ) this is the usual `η = 3 tanφ/√(9 + 12 tan²φ)`,
//! `ξ = 3/√(9 + 12 tan²φ)` (de Souza Neto, Perić & Owen 2008, eq. 6.123; Chen & Mizuno 1990;
//! it "matches Mohr–Coulomb exactly for plane strain with ψ = φ" only, OptumGX manual §7.2.4);
//! for ψ = 0 (plastic flow without volume change) it is `η = sinφ`, `ξ = cosφ`. Using the
//! associated constants with ψ = 0, as this law did before, gives a cone weaker than
//! Mohr–Coulomb in plane strain: at φ = 30° `η = 0.480` instead of `sinφ = 0.5`, a plane-strain
//! friction angle of 28.7° (measured on issue 13's granular collapses, φ 30°, ψ 0: MPM ran
//! 4.5 / 7.8 / 21 % further at a = 1 / 2 / 3 than with `mohr_coulomb`, SPH 12 % at a = 1;
//! crates/mpm/GRANULAR.md). `tests/elastoplastic.rs` checks the
//! plane-strain limit against Mohr–Coulomb's over φ = 10–40° and ψ = 0, φ/2, φ.
//!
//! **Return map** (de Souza Neto et al. 2008, Box 8.9, perfect plasticity at the current
//! strength): with the elastic trial `(s_tr, σm_tr)`,
//! `Δγ = f_tr / (G + K η η̄)`, `s = (1 − G Δγ / √J2_tr) s_tr`, `σm = σm_tr − K η̄ Δγ`; if
//! `√J2_tr − G Δγ < 0` the state returns to the apex `σ = c cotφ I` (`ξ c / η = c cotφ`).
//!
//! There is no separate tension cut-off: the apex `c cotφ` bounds hydrostatic tension (use
//! `mohr_coulomb` with `tensile_strength` for a lower tensile strength).
//!
//! State: none without softening; with softening `state[0]` = accumulated plastic shear strain
//! `√(2 Δe_p : Δe_p)` (= Δγ on the cone, `√J2_tr / G` at the apex).

use crate::elastic::{trial_stress, Moduli};
use crate::frictional::Frictional;
use crate::kinematics::deviator;
use crate::law::{LawError, Parameters, PressureSource, Rheology, StressInput, StressOutput};
use crate::softening::{RateEffect, Softening};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// `{"law": "drucker_prager", "young_modulus": 2e6, "poisson_ratio": 0.3, "cohesion": 1e3, "friction_angle": 30}`
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DruckerPrager {
    /// Young's modulus E (Pa).
    pub young_modulus: f64,
    /// Poisson's ratio ν (−1 < ν < ½).
    pub poisson_ratio: f64,
    /// Cohesion c (Pa; peak value when softening).
    pub cohesion: f64,
    /// Friction angle φ (degrees, 0 ≤ φ < 90).
    pub friction_angle: f64,
    /// Dilatancy angle ψ (degrees, 0 ≤ ψ ≤ φ; default 0).
    #[serde(default)]
    pub dilatancy_angle: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub softening: Option<Softening>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_effect: Option<RateEffect>,
}

impl Parameters for DruckerPrager {
    fn validate(&self) -> Result<(), LawError> {
        self.frictional().validate()
    }
}

/// Plane-strain matched constants `(η, ξ)` for associated flow at friction angle `phi`
/// (radians): `3 tanφ/√(9 + 12 tan²φ)`, `3/√(9 + 12 tan²φ)` (de Souza Neto et al. 2008,
/// eq. 6.123). Its `η` at ψ is also the dilatancy constant `η̄` of [`plane_strain_match`].
#[inline]
pub fn plane_strain_constants(phi: f64) -> (f64, f64) {
    let t = phi.tan();
    let root = (9.0 + 12.0 * t * t).sqrt();
    (3.0 * t / root, 3.0 / root)
}

/// Plane-strain match `(η, ξ, η̄)` for friction angle `phi` and dilatancy `psi ≤ phi`
/// (radians): same plane-strain limit and dilatancy as Mohr–Coulomb with that flow rule
/// (module docs). Equals [`plane_strain_constants`] for `psi = phi`; `(sinφ, cosφ, 0)` for
/// `psi = 0`.
#[inline]
pub fn plane_strain_match(phi: f64, psi: f64) -> (f64, f64, f64) {
    let (eta_bar, _) = plane_strain_constants(psi);
    let (sp, cp) = phi.sin_cos();
    let root = (1.0 - eta_bar * eta_bar / 3.0).sqrt();
    let eta = sp / (root + eta_bar * sp / 3.0);
    let xi = cp * (1.0 - eta * eta_bar / 3.0) / root;
    (eta, xi, eta_bar)
}

impl DruckerPrager {
    /// The parameters shared with Mohr–Coulomb (see [`crate::frictional`]); no tension
    /// cut-off besides the apex.
    #[inline]
    pub fn frictional(&self) -> Frictional<'_> {
        Frictional {
            young_modulus: self.young_modulus,
            poisson_ratio: self.poisson_ratio,
            cohesion: self.cohesion,
            friction_angle: self.friction_angle,
            dilatancy_angle: self.dilatancy_angle,
            tensile_strength: None,
            softening: self.softening.as_ref(),
            rate_effect: self.rate_effect.as_ref(),
        }
    }

    pub fn moduli(&self) -> Moduli {
        self.frictional().moduli()
    }

    /// Yield function `√J2 + η σm − ξ c` at strain `xi` and shear rate `g` (Pa).
    pub fn yield_function(&self, stress: &Matrix3<f64>, xi: f64, g: f64) -> f64 {
        let (c, eta, xi_c, _) = self.constants(xi, g);
        let s = deviator(stress);
        (0.5 * s.norm_squared()).sqrt() + eta * stress.trace() / 3.0 - xi_c * c
    }

    /// `(c, η, ξ, η̄)` at the current strength.
    #[inline]
    fn constants(&self, xi: f64, g: f64) -> (f64, f64, f64, f64) {
        let st = self.frictional().strength(xi, g);
        let psi = self.dilatancy_angle.to_radians().min(st.friction);
        let (eta, xi_c, eta_bar) = plane_strain_match(st.friction, psi);
        (st.cohesion, eta, xi_c, eta_bar)
    }
}

impl<const D: usize> Rheology<D> for DruckerPrager {
    fn pressure_source(&self) -> PressureSource {
        PressureSource::FullStress
    }
    fn max_apparent_viscosity(&self) -> f64 {
        0.0
    }
    fn p_wave_speed(&self, density: f64) -> Option<f64> {
        Some(self.moduli().p_wave_speed(density))
    }
    fn state_len(&self) -> usize {
        self.frictional().state_len()
    }
    fn update(&self, input: &StressInput<D>, state: &mut [f64]) -> StressOutput {
        let params = self.frictional();
        let m = params.moduli();
        let (trial, d) = trial_stress(&input.stress, &input.velocity_gradient, input.dt, &m);
        let (xi, g) = params.step_start(state, &d);
        let (c, eta, xi_c, eta_bar) = self.constants(xi, g);
        let mean = trial.trace() / 3.0;
        let s = trial - Matrix3::identity() * mean;
        let sqrt_j2 = (0.5 * s.norm_squared()).sqrt();
        let f = sqrt_j2 + eta * mean - xi_c * c;
        let tol = 1e-12 * sqrt_j2.max(mean.abs()).max(c);
        if f <= tol {
            return StressOutput {
                stress: trial,
                apparent_viscosity: 0.0,
            };
        }
        let dgamma = f / (m.shear + m.bulk * eta * eta_bar);
        // With η = 0 (φ = 0) the cone return always applies: sqrt_j2 − G·Δγ = ξc·c ≥ 0
        // exactly, but with c = 0 rounding can make it a hair negative, and the apex branch
        // would then divide 0 by 0. The factor is clamped for the same reason.
        let new = if eta == 0.0 || sqrt_j2 - m.shear * dgamma >= 0.0 {
            let factor = if sqrt_j2 > 0.0 {
                (1.0 - m.shear * dgamma / sqrt_j2).max(0.0)
            } else {
                0.0
            };
            s * factor + Matrix3::identity() * (mean - m.bulk * eta_bar * dgamma)
        } else {
            // Apex c cotφ = ξc/η (η > 0 here).
            Matrix3::identity() * (xi_c * c / eta)
        };
        params.add_plastic_strain(state, || {
            let dev = deviator(&(trial - new));
            // √(2 e:e) with e = dev(Δσ)/(2G): |dev Δσ| / (√2 G).
            dev.norm() / (std::f64::consts::SQRT_2 * m.shear)
        });
        StressOutput {
            stress: new,
            apparent_viscosity: 0.0,
        }
    }
}
