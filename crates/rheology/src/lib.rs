//! Constitutive laws shared by the SPH and MPM solvers of the landslide workbench.
//!
//! A law is a pure function of one material point's inputs: it never sees particles,
//! neighbours or grids, so SPH (velocity gradient from neighbour sums) and MPM (from grid
//! shape-function gradients) call the same code.
//!
//! # The interface
//!
//! ```text
//! pub trait Rheology<const D: usize> {
//!     fn pressure_source(&self) -> PressureSource;        // EquationOfState | FullStress
//!     fn max_apparent_viscosity(&self) -> f64;            // viscous dt bound  dt ≤ C ρ h²/η_max
//!     fn p_wave_speed(&self, density: f64) -> Option<f64>; // elastic dt bound  √((K + 4G/3)/ρ)
//!     fn state_len(&self) -> usize;                       // per-point state, 0 = nothing allocated
//!     fn plastic_strain(&self, state: &[f64]) -> Option<f64>; // state[0] by convention
//!     fn update(&self, input: &StressInput<D>, state: &mut [f64]) -> StressOutput;
//! }
//! ```
//!
//! [`StressInput`] carries the velocity gradient `L` (D×D), `dt`, the Cauchy stress at the
//! start of the step (3×3), the method's EOS pressure and the density; [`StressOutput`] is
//! the full new stress and the apparent viscosity used. Viscous and viscoplastic laws
//! ([`PressureSource::EquationOfState`]) return `σ = −p I + 2 η D'` with the method's `p`
//! (written once, [`viscous::viscous_update`]; a law supplies its η); elastoplastic laws
//! ([`PressureSource::FullStress`]) integrate the stress and ignore `p`, and share their
//! parameter block (elastic constants, strength, dilatancy, softening: [`frictional`]).
//! Every law also implements [`Parameters::validate`], run once by the scene validation.
//!
//! # Conventions (written once, in [`kinematics`])
//!
//! * `D = ½(L + Lᵀ)`, `W = ½(L − Lᵀ)`, `D' = D − tr(D)/3 I`.
//! * **Shear rate** `|γ̇| = √(2 D':D')`. In simple shear `v_x = γ̇ y` this is exactly `γ̇`, so
//!   `τ_xy = η |γ̇|`. Paper 001 (eq. 10) uses `D_II = ½ D_ij D_ij`; for an isochoric flow
//!   `|γ̇| = 2 √D_II`, so its `τy/√D_II · D` is our `2 τy/|γ̇| · D`. Paper 000 (eq. 4) uses
//!   `γ̇ = ∇u + ∇uᵀ = 2D`, the same magnitude.
//! * **Stress sign**: tension positive; pressure `p = −tr(σ)/3` is compression positive.
//! * **Plane strain (D = 2)**: `L` is embedded in the upper-left 2×2 block of a 3×3 with
//!   zero out-of-plane rows and columns; `σzz` is carried and updated like any other
//!   component (`σxz = σyz = 0`). For viscous laws `σzz = −p + 2η D'_zz` with
//!   `D'_zz = −tr(D)/3`.
//! * SI units; angles in degrees in scene files (radians inside).
//!
//! # The laws (scene name → type)
//!
//! | `"law"` | equation | source |
//! |---|---|---|
//! | `newtonian` ([`Newtonian`]) | `σ = −pI + 2μD'` | — |
//! | `bingham` ([`Bingham`]) | `η = μ + τy (1 − e^(−m|γ̇|))/|γ̇|`, `η(0) = μ + τy m` | paper 001 eq. 8–10; Papanastasiou (1987) |
//! | `herschel_bulkley` ([`HerschelBulkley`]) | `η = K max(|γ̇|, γ̇_floor)^(n−1) + τy (1 − e^(−m|γ̇|))/|γ̇|` (floor only for n < 1), optional cap | paper 000 eq. 4–5; Fourtakas & Rogers (2016) |
//! | `coulomb_yield` ([`CoulombYield`]) | `τy = c + max(p,0) tanφ`, `η = min(μ + τy (1 − e^(−m|γ̇|))/|γ̇|, η_max)` | paper 000 eq. 6 |
//! | `mohr_coulomb` ([`MohrCoulomb`]) | `f = (σ1 − σ3) + (σ1 + σ3) sinφ − 2c cosφ`, `g` with ψ, `σ1 ≤ σt`; exact principal-stress return (plane, edges, apex, tension) | Clausen, Damkilde & Andersen (2006, 2007); de Souza Neto, Perić & Owen (2008) Box 8.4–8.5; paper 002 |
//! | `drucker_prager` ([`DruckerPrager`]) | `f = √J2 + η σm − ξ c`, `g = √J2 + η̄ σm`: plane-strain match to Mohr–Coulomb for the flow rule in use, `η̄ = 3tanψ/√(9+12tan²ψ)`, `η = sinφ/(√(1−η̄²/3) + η̄ sinφ/3)`, `ξ = η cotφ` (ψ = φ: `3tanφ/√(9+12tan²φ)`, `3/√(9+12tan²φ)`; ψ = 0: `sinφ`, `cosφ`), cone + apex return | de Souza Neto et al. (2008) eq. 6.123 (ψ = φ), Box 8.9; the general match derived in `drucker_prager.rs` |
//!
//! Elastoplastic laws use the Jaumann rate `σ̇ = C:D + Wσ − σW`, integrated objectively
//! (Hughes & Winget 1980, [`elastic`]). Strain softening ([`softening`]: `c = c_res + (c_peak
//! − c_res) e^(−3ξ/ξ95)`, `c_res = c_peak/S_t`, optionally the same for φ; Einav & Randolph
//! 2005, paper 002 `S_t = 40`) and the strain-rate factor `1 + η log10(max(|γ̇|, γ̇_ref)/γ̇_ref)`
//! (paper 002 `η = 0.0167`) are available to `coulomb_yield`, `mohr_coulomb` and
//! `drucker_prager`. A law carries state (one f64: accumulated plastic shear strain
//! `ξ = Σ √(2 Δe_p:Δe_p)`) only when it softens, so a scene without softening allocates none.
//! With `softening.internal_length` ℓ the softening is regularised: the strength is read at the
//! over-non-local strain `ξ* = max(0, (1 − m) ξ + m ξ̄)` (m = `nonlocal_factor`, default 2;
//! Vermeer & Brinkgreve 1994, Galavi & Schweiger 2010), ξ̄ the average of ξ with the bell weight
//! `(1 − r²/ℓ²)²` (Bažant & Jirásek 2002), kept by the method in `state[1]`
//! (`landslide_core::nonlocal`; [`Law::nonlocal`] tells the method), while `state[0]` keeps the
//! local ξ.
//! Equations of state for the methods: [`Eos`] (Tait, paper 000 eq. 3, γ = 7; linear).
//!
//! # Adding a law: one file and one line
//!
//! Write the law in its own file (`src/my_law.rs`): a serde struct with its SI parameters,
//! [`Parameters`] for the checks and [`Rheology`] for the physics. For example a
//! Newtonian fluid whose viscosity grows linearly with pressure:
//!
//! ```
//! use landslide_rheology::viscous::viscous_update;
//! use landslide_rheology::{LawError, Parameters, PressureSource, Rheology, StressInput, StressOutput};
//! use nalgebra::Matrix3;
//! use serde::{Deserialize, Serialize};
//!
//! /// `{"law": "pressure_viscous", "viscosity": 1.0, "per_pascal": 1e-4}`: η = μ (1 + β max(p, 0)).
//! #[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
//! #[serde(deny_unknown_fields)]
//! pub struct PressureViscous {
//!     pub viscosity: f64,
//!     pub per_pascal: f64,
//!     /// Cap so the viscous time step stays bounded (Pa·s).
//!     pub max_viscosity: f64,
//! }
//!
//! impl Parameters for PressureViscous {
//!     fn validate(&self) -> Result<(), LawError> {
//!         if self.viscosity < 0.0 {
//!             return Err(LawError { field: "viscosity", message: format!("must be ≥ 0, got {}", self.viscosity) });
//!         }
//!         Ok(())
//!     }
//! }
//!
//! impl<const D: usize> Rheology<D> for PressureViscous {
//!     fn pressure_source(&self) -> PressureSource { PressureSource::EquationOfState }
//!     fn max_apparent_viscosity(&self) -> f64 { self.max_viscosity }
//!     fn p_wave_speed(&self, _density: f64) -> Option<f64> { None }
//!     fn state_len(&self) -> usize { 0 }
//!     fn update(&self, input: &StressInput<D>, _state: &mut [f64]) -> StressOutput {
//!         // σ = −p I + 2 η D' with this law's η (it does not depend on D' here).
//!         viscous_update(input, |_d| {
//!             (self.viscosity * (1.0 + self.per_pascal * input.pressure.max(0.0))).min(self.max_viscosity)
//!         })
//!     }
//! }
//!
//! // Use it like any law:
//! let law: PressureViscous = serde_json::from_str(r#"{"viscosity": 2.0, "per_pascal": 1e-3, "max_viscosity": 1e3}"#).unwrap();
//! let input = StressInput::<2> {
//!     velocity_gradient: nalgebra::Matrix2::new(0.0, 1.0, 0.0, 0.0),
//!     dt: 1e-3, stress: Matrix3::zeros(), pressure: 1000.0, density: 1000.0,
//! };
//! let out = law.update(&input, &mut []);
//! assert!((out.stress[(0, 1)] - 4.0).abs() < 1e-12); // τ = η γ̇ = 2·(1 + 1)·1
//! ```
//!
//! then add `pub mod my_law;` here and one line to `register_laws!` in `registry.rs`:
//!
//! ```text
//! PressureViscous = "pressure_viscous" => crate::my_law::PressureViscous,
//! ```
//!
//! Scenes can now say `"rheology": {"law": "pressure_viscous", ...}`; dispatch, names,
//! validation and serde come from the macro.
//!
//! # A reference for verification
//!
//! [`channel_flow`] solves the transient plane channel flow of any η(|γ̇|) in 1D (converged
//! finite volumes), so a method's channel is held to the law it integrates, regularisation
//! included, not to the ideal law the regularisation approximates.

pub mod bingham;
pub mod channel_flow;
mod check;
pub use check::compact_number;
pub mod coulomb_yield;
pub mod drucker_prager;
pub mod elastic;
pub mod eos;
pub mod frictional;
pub mod herschel_bulkley;
pub mod k0;
pub mod kinematics;
pub mod law;
pub mod mohr_coulomb;
pub mod newtonian;
pub mod principal;
pub mod registry;
pub mod regularisation;
pub mod softening;
pub mod viscous;

pub use bingham::Bingham;
pub use coulomb_yield::CoulombYield;
pub use drucker_prager::DruckerPrager;
pub use eos::Eos;
pub use herschel_bulkley::HerschelBulkley;
pub use k0::{k0_stress, measured_k0};
pub use law::{LawError, Parameters, PressureSource, Rheology, StressInput, StressOutput};
pub use mohr_coulomb::MohrCoulomb;
pub use newtonian::Newtonian;
pub use registry::Law;
pub use softening::{Nonlocal, RateEffect, Softening};
