//! Equations of state for laws that take their pressure from the method.
//!
//! * Tait (paper 000 eq. 3; Monaghan 1994): `p = B[(ρ/ρ0)^γ − 1]`, `B = c0² ρ0 / γ`, γ = 7.
//! * Linear: `p = c0² (ρ − ρ0)`.
//!
//! `c0` is chosen by the method (SPH: coefsound·√(g H); MPM: from the material), so it is
//! an argument, not a scene parameter, unless the scene fixes it.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Eos {
    Tait {
        #[serde(default = "default_gamma")]
        gamma: f64,
        /// Fixed speed of sound (m/s); when absent the method chooses it.
        #[serde(default)]
        sound_speed: Option<f64>,
    },
    Linear {
        #[serde(default)]
        sound_speed: Option<f64>,
    },
}

fn default_gamma() -> f64 {
    7.0
}

impl Default for Eos {
    fn default() -> Self {
        Eos::Tait {
            gamma: 7.0,
            sound_speed: None,
        }
    }
}

impl Eos {
    /// Pressure (Pa, compression positive) at density `rho` for rest density `rho0` and sound speed `c0`.
    pub fn pressure(&self, rho: f64, rho0: f64, c0: f64) -> f64 {
        match *self {
            Eos::Tait { gamma, .. } => {
                let b = c0 * c0 * rho0 / gamma;
                let x = rho / rho0;
                // Integer exponents (the usual γ = 7) by multiplication: powf costs several
                // times a whole SPH particle update of the pressure stage.
                let xg = if gamma.fract() == 0.0 && gamma.abs() <= 32.0 {
                    x.powi(gamma as i32)
                } else {
                    x.powf(gamma)
                };
                b * (xg - 1.0)
            }
            Eos::Linear { .. } => c0 * c0 * (rho - rho0),
        }
    }

    /// The scene's fixed sound speed, if any.
    pub fn fixed_sound_speed(&self) -> Option<f64> {
        match *self {
            Eos::Tait { sound_speed, .. } | Eos::Linear { sound_speed } => sound_speed,
        }
    }
}
