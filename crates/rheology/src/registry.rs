//! The one list of laws that scene files name. Adding a law = one file + one line here.

use crate::law::{LawError, Parameters, PressureSource, Rheology, StressInput, StressOutput};
use crate::softening::{Nonlocal, Softening};
use serde::{Deserialize, Serialize};

/// Declares the `Law` enum (serde tag `"law"`, each variant renamed to its scene name) and
/// forwards [`Rheology`] and [`Parameters`] to the chosen variant. One line per law:
/// `Variant = "scene_name" => path::Type`.
macro_rules! register_laws {
    ($($(#[$doc:meta])* $variant:ident = $name:literal => $ty:ty),+ $(,)?) => {
        /// Every constitutive law a scene can name, e.g. `{"law": "bingham", ...}`.
        #[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
        #[serde(tag = "law")]
        pub enum Law {
            $($(#[$doc])* #[serde(rename = $name)] $variant($ty),)+
        }

        impl Law {
            /// Every scene-file name, in registration order.
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            /// The scene-file name of the law (the value of `"law"`).
            pub fn name(&self) -> &'static str {
                match self {
                    $(Law::$variant(_) => $name,)+
                }
            }

            /// Check the parameters; the error's `field` is the key inside the law object.
            pub fn validate(&self) -> Result<(), LawError> {
                match self {
                    $(Law::$variant(l) => Parameters::validate(l),)+
                }
            }
        }

        impl<const D: usize> Rheology<D> for Law {
            fn pressure_source(&self) -> PressureSource {
                match self { $(Law::$variant(l) => Rheology::<D>::pressure_source(l),)+ }
            }
            fn max_apparent_viscosity(&self) -> f64 {
                match self { $(Law::$variant(l) => Rheology::<D>::max_apparent_viscosity(l),)+ }
            }
            fn p_wave_speed(&self, density: f64) -> Option<f64> {
                match self { $(Law::$variant(l) => Rheology::<D>::p_wave_speed(l, density),)+ }
            }
            fn state_len(&self) -> usize {
                match self { $(Law::$variant(l) => Rheology::<D>::state_len(l),)+ }
            }
            fn plastic_strain(&self, state: &[f64]) -> Option<f64> {
                match self { $(Law::$variant(l) => Rheology::<D>::plastic_strain(l, state),)+ }
            }
            #[inline]
            fn update(&self, input: &StressInput<D>, state: &mut [f64]) -> StressOutput {
                match self { $(Law::$variant(l) => Rheology::<D>::update(l, input, state),)+ }
            }
        }
    };
}

register_laws! {
    /// Newtonian fluid (water).
    Newtonian = "newtonian" => crate::newtonian::Newtonian,
    /// Bingham plastic, Papanastasiou-regularised (paper 001).
    Bingham = "bingham" => crate::bingham::Bingham,
    /// Herschel–Bulkley–Papanastasiou (paper 000).
    HerschelBulkley = "herschel_bulkley" => crate::herschel_bulkley::HerschelBulkley,
    /// Coulomb-yield viscoplastic fluid (paper 000 eq. 6).
    CoulombYield = "coulomb_yield" => crate::coulomb_yield::CoulombYield,
    /// Elastoplastic Mohr–Coulomb (paper 002).
    MohrCoulomb = "mohr_coulomb" => crate::mohr_coulomb::MohrCoulomb,
    /// Elastoplastic Drucker–Prager, plane-strain matched.
    DruckerPrager = "drucker_prager" => crate::drucker_prager::DruckerPrager,
}

impl Law {
    /// Whether the law integrates the full stress (elastoplastic), so the method must
    /// allocate the stress column and skip the EOS pressure for its points.
    pub fn needs_stress_column(&self) -> bool {
        Rheology::<3>::pressure_source(self) == PressureSource::FullStress
    }

    /// Whether the law is elastoplastic (same as [`Law::needs_stress_column`]).
    pub fn is_elastoplastic(&self) -> bool {
        self.needs_stress_column()
    }

    /// Number of per-point state values (same in 2D and 3D); 0 means no plastic-state column.
    pub fn state_len(&self) -> usize {
        Rheology::<3>::state_len(self)
    }

    /// The non-local regularisation of the law's softening (`softening.internal_length`),
    /// if any: the method then fills `state[1]` with ξ* before each stress update
    /// ([`crate::softening`]).
    pub fn nonlocal(&self) -> Option<Nonlocal> {
        let softening = match self {
            Law::CoulombYield(l) => l.softening.as_ref(),
            Law::MohrCoulomb(l) => l.softening.as_ref(),
            Law::DruckerPrager(l) => l.softening.as_ref(),
            Law::Newtonian(_) | Law::Bingham(_) | Law::HerschelBulkley(_) => None,
        };
        softening.and_then(Softening::nonlocal)
    }

    /// Whether the law has a yield stress (a yield branch in the method is needed).
    pub fn has_yield_stress(&self) -> bool {
        !matches!(self, Law::Newtonian(_))
    }
}
