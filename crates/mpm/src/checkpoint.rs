//! What a checkpoint holds of the MPM solver beyond the store's columns: the step counter
//! (the reorder cadence counts it), the last step's dt and, in a two-phase scene, the water
//! exchange's running unmatched volume (`water::interface`) and, with a periodic direction,
//! the potential energy of the wraps so far (`crate::periodic`; the energy log continues from
//! it) and, with sleeping on, the simulated time and the most points asleep so far
//! (`crate::sleep`; the clocks are a store column). The grid, the stencils and the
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
        if let Some(s) = &self.sleep {
            w.f64("sleep_time", s.time);
            w.u64("sleep_most_asleep", s.most_asleep as u64);
            w.u64("sleep_last_asleep", s.last_asleep as u64);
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
        if let Some(s) = &mut self.sleep {
            s.time = r.f64("sleep_time")?;
            s.most_asleep = r.u64("sleep_most_asleep")? as usize;
            s.last_asleep = r.u64("sleep_last_asleep")? as usize;
        }
        Ok(())
    }
}
