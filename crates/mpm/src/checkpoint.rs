//! What a checkpoint holds of the MPM solver beyond the store's columns: the step counter
//! (the reorder cadence counts it), the last step's dt and, in a two-phase scene, the water
//! exchange's running unmatched volume (`water::interface`) and, with a periodic direction,
//! the potential energy of the wraps so far (`crate::periodic`; the energy log continues from
//! it). The grid, the stencils and the
//! contact cache are rebuilt from the points every step, and the law state, the deformation
//! (J in `volume`), APIC's affine matrices and the stresses are store columns.

use crate::solver::Mpm;
use landslide_core::checkpoint::{StateReader, StateWriter};

impl<const D: usize> Mpm<D> {
    pub(crate) fn write_state(&self, w: &mut StateWriter) {
        w.u64("steps", self.steps);
        w.f64("dt_last", self.dt_last);
        if let Some(ws) = &self.water {
            w.f64("water_exchange_unmatched", ws.exchange_unmatched);
        }
        if self.periodic.is_some() {
            w.f64("wrapped_potential_j", self.wrapped_potential_j);
        }
    }

    pub(crate) fn read_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        self.steps = r.u64("steps")?;
        self.dt_last = r.f64("dt_last")?;
        if let Some(ws) = &mut self.water {
            ws.exchange_unmatched = r.f64("water_exchange_unmatched")?;
        }
        if self.periodic.is_some() {
            self.wrapped_potential_j = r.f64("wrapped_potential_j")?;
        }
        Ok(())
    }
}
