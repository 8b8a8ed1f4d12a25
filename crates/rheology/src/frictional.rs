//! The parameter block the elastoplastic laws share — elastic constants (E, ν), peak strength
//! (c, φ), dilatancy ψ, tension cut-off, optional softening and rate effect — and what is done
//! with it the same way by [`MohrCoulomb`](crate::MohrCoulomb) and
//! [`DruckerPrager`](crate::DruckerPrager): its checks (one order, one set of messages),
//! the moduli, the current strength and the plastic-strain state.
//!
//! Each law keeps these parameters as its own flat serde fields, so the scene format
//! (`{"law": "drucker_prager", "young_modulus": …, "friction_angle": …}`) and the laws' struct
//! literals stay as they are; each lends a [`Frictional`] view of them to the code here.
//! (A `#[serde(flatten)]` struct would drop the list of expected fields from the
//! `deny_unknown_fields` error and turn the laws' parameters into nested structs.)

use crate::check;
use crate::elastic::{validate_elastic, Moduli};
use crate::kinematics::shear_rate;
use crate::law::LawError;
use crate::softening::{self, strength, RateEffect, Softening, Strength, LOCAL_STRAIN};
use nalgebra::Matrix3;

/// The shared parameters of one elastoplastic law, borrowed from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frictional<'a> {
    /// Young's modulus E (Pa).
    pub young_modulus: f64,
    /// Poisson's ratio ν (−1 < ν < ½).
    pub poisson_ratio: f64,
    /// Peak cohesion c (Pa).
    pub cohesion: f64,
    /// Peak friction angle φ (degrees, 0 ≤ φ < 90).
    pub friction_angle: f64,
    /// Dilatancy angle ψ (degrees, 0 ≤ ψ ≤ φ).
    pub dilatancy_angle: f64,
    /// Tension cut-off σt (Pa, ≥ 0), for the laws that have one (Drucker–Prager: `None`,
    /// its apex `c cotφ` is its only tension limit).
    pub tensile_strength: Option<f64>,
    pub softening: Option<&'a Softening>,
    pub rate_effect: Option<&'a RateEffect>,
}

impl Frictional<'_> {
    /// Checks in scene order: E, ν, c, φ, ψ (range, then ψ ≤ φ), σt, softening, rate effect.
    pub fn validate(&self) -> Result<(), LawError> {
        validate_elastic(self.young_modulus, self.poisson_ratio)?;
        check::non_negative("cohesion", self.cohesion)?;
        check::in_range("friction_angle", self.friction_angle, 0.0, 90.0, "°")?;
        check::in_range("dilatancy_angle", self.dilatancy_angle, 0.0, 90.0, "°")?;
        check::at_most(
            "dilatancy_angle",
            self.dilatancy_angle,
            self.friction_angle,
            "friction_angle",
        )?;
        if let Some(t) = self.tensile_strength {
            check::non_negative("tensile_strength", t)?;
        }
        softening::validate_options(self.softening, self.rate_effect, self.friction_angle)
    }

    /// Bulk and shear moduli from E and ν.
    #[inline]
    pub fn moduli(&self) -> Moduli {
        Moduli::from_young_poisson(self.young_modulus, self.poisson_ratio)
    }

    /// Per-point state: the accumulated plastic shear strain when the law softens (and the
    /// strength strain ξ* with an internal length: [`crate::softening`]), else none.
    #[inline]
    pub fn state_len(&self) -> usize {
        self.softening.map_or(0, Softening::state_len)
    }

    /// What the strength of this step depends on: the plastic strain `ξ` at the start of the
    /// step (`state[0]`, or the method's over-non-local ξ* in `state[1]` with an internal
    /// length; 0 without softening) and the shear rate `|γ̇|` of the strain-rate tensor `d`
    /// (0 without a rate effect, so the rate is only computed when it is used).
    #[inline]
    pub fn step_start(&self, state: &[f64], d: &Matrix3<f64>) -> (f64, f64) {
        let xi = match self.softening {
            Some(s) => s.strength_strain(state),
            None => 0.0,
        };
        let g = if self.rate_effect.is_some() {
            shear_rate(d)
        } else {
            0.0
        };
        (xi, g)
    }

    /// Current cohesion and friction (radians) at strain `xi` and shear rate `g`.
    #[inline]
    pub fn strength(&self, xi: f64, g: f64) -> Strength {
        strength(
            self.cohesion,
            self.friction_angle,
            self.softening,
            self.rate_effect,
            xi,
            g,
        )
    }

    /// After a plastic return: `state[0] = ξ + Δξ` when the law softens (`increment` is only
    /// evaluated then). The local strain always accumulates the local increment, also when
    /// the strength was read at the non-local ξ* (`state[1]`, left to the method).
    #[inline]
    pub fn add_plastic_strain(&self, state: &mut [f64], increment: impl FnOnce() -> f64) {
        if self.softening.is_some() {
            state[LOCAL_STRAIN] += increment();
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::Law;

    fn error(json: &str) -> (String, String) {
        let law: Law = serde_json::from_str(json).unwrap();
        let e = law.validate().unwrap_err();
        (e.field.to_string(), e.message)
    }

    /// One bad shared parameter gives the same error from both laws (the block is checked by
    /// one function); expected messages written out from `check.rs`'s wording.
    #[test]
    fn both_laws_report_a_bad_shared_parameter_alike() {
        let base =
            r#""young_modulus": 2e6, "poisson_ratio": 0.3, "cohesion": 1e3, "friction_angle": 30"#;
        for (change, field, message) in [
            (
                r#""young_modulus": -1"#,
                "young_modulus",
                "must be > 0, got -1",
            ),
            (
                r#""poisson_ratio": 0.5"#,
                "poisson_ratio",
                "must be in (-1, 0.5), got 0.5",
            ),
            (r#""cohesion": -2"#, "cohesion", "must be ≥ 0, got -2"),
            (
                r#""friction_angle": 90"#,
                "friction_angle",
                "must be in [0, 90)°, got 90",
            ),
            (
                r#""dilatancy_angle": 35"#,
                "dilatancy_angle",
                "must be ≤ friction_angle (30), got 35",
            ),
            (
                r#""softening": {"sensitivity": 0.5, "strain_95": 0.1}"#,
                "softening.sensitivity",
                "must be ≥ 1 (peak over residual), got 0.5",
            ),
            (
                r#""rate_effect": {"coefficient": 0.1, "reference_rate": 0}"#,
                "rate_effect.reference_rate",
                "must be > 0, got 0",
            ),
        ] {
            // The changed key replaces the base's (written twice, a field is a serde error).
            let mut v: serde_json::Value = serde_json::from_str(&format!("{{{base}}}")).unwrap();
            let c: serde_json::Value = serde_json::from_str(&format!("{{{change}}}")).unwrap();
            for (k, x) in c.as_object().unwrap() {
                v[k] = x.clone();
            }
            for law in ["mohr_coulomb", "drucker_prager"] {
                v["law"] = law.into();
                assert_eq!(
                    error(&v.to_string()),
                    (field.to_string(), message.to_string()),
                    "{law} {change}"
                );
            }
        }
    }

    /// The checks run in scene order: Mohr–Coulomb's tension cut-off before its softening.
    #[test]
    fn tension_cut_off_is_checked_before_softening() {
        let (field, _) = error(
            r#"{"law": "mohr_coulomb", "young_modulus": 2e6, "poisson_ratio": 0.3, "cohesion": 0,
                "friction_angle": 30, "tensile_strength": -1,
                "softening": {"sensitivity": 0.5, "strain_95": 0.1}}"#,
        );
        assert_eq!(field, "tensile_strength");
    }
}
