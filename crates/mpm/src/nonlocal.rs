//! The non-local plastic strain of softening laws with an internal length
//! (`softening.internal_length`): before the stress update, every point of such a material
//! gets the strain its strength is read at, `state[1] = ξ*`, from the local strains of the
//! material's points within ℓ (`landslide_core::nonlocal`, the same helper the SPH calls
//! over its particles). Scenes without an internal length skip it entirely.

use crate::solver::Mpm;
use landslide_core::nonlocal::{fill_strength_strain, per_material};

impl<const D: usize> Mpm<D> {
    /// `state[1] = ξ*` of every point whose law has an internal length, at the step's
    /// positions (before the move), volumes and strains (one step of lag, like the explicit
    /// softening itself).
    pub(crate) fn nonlocal_strain(&mut self) {
        if let Some(per) = per_material(self.models.iter().map(|m| m.law.nonlocal())) {
            fill_strength_strain(&mut self.store, &per);
        }
    }
}
