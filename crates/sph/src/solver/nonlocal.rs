//! The non-local plastic strain of softening laws with an internal length
//! (`softening.internal_length`): before each step's stress updates, every soil particle of
//! such a material gets the strain its strength is read at, `state[1] = ξ*`, from the local
//! strains of the material's particles within ℓ (`landslide_core::nonlocal`, the same helper
//! the MPM calls over its points). Scenes without an internal length skip it entirely.

use super::Sph;
use landslide_core::nonlocal::{fill_strength_strain, per_material};

impl<const D: usize> Sph<D> {
    /// `state[1] = ξ*` of every soil particle whose law has an internal length, at the
    /// start-of-step positions, volumes and strains (one step of lag, like the explicit
    /// softening itself; the symplectic predictor saves and restores it with the state).
    pub(super) fn nonlocal_strain(&mut self) {
        if let Some(per) = per_material(self.mats.laws.iter().map(|l| l.law.nonlocal())) {
            fill_strength_strain(&mut self.store, &per);
        }
    }
}
