//! The stages that apply the laws (`stress.rs`): the constitutive update with the velocity
//! gradient of the last pass, the artificial stress of full-stress laws, and the Shepard
//! stress smoothing.

use super::Sph;
use crate::stress::{artificial_stress, smooth_stress, update_eos_laws, update_full_stress_laws};

impl<const D: usize> Sph<D> {
    pub(super) fn artificial_stress(&mut self) {
        if let Some(stress) = &self.store.stress {
            artificial_stress(
                &self.mats.laws,
                &self.store.material,
                &self.work.is_wall,
                stress,
                &self.store.density,
                self.num.artificial_stress,
                &mut self.work.art,
            );
        }
    }

    /// EOS laws: apparent viscosities (and the viscous time-step bound); full-stress laws:
    /// the stress and plastic state over `dt`.
    pub(super) fn constitutive(&mut self, dt: f64) {
        let st = &mut self.store;
        let mut nu = 0.0;
        if self.flags.eos_dev {
            nu = update_eos_laws(
                &self.mats.laws,
                &st.material,
                &self.work.is_wall,
                &self.vgrad,
                &st.pressure,
                if self.flags.multi {
                    st.pore_pressure.as_deref()
                } else {
                    None
                },
                &st.density,
                dt,
                &mut self.cols.eta,
            );
        }
        if self.flags.full {
            let k = st.plastic_state_len;
            let mut empty = Vec::new();
            let state = st.plastic_state.as_mut().unwrap_or(&mut empty);
            if let Some(stress) = st.stress.as_mut() {
                let deriv = &self.deriv;
                update_full_stress_laws(
                    &self.mats.laws,
                    &st.material,
                    &self.work.is_wall,
                    &|i| deriv[i].support,
                    &self.vgrad,
                    &st.density,
                    dt,
                    stress,
                    state,
                    k,
                );
            }
        }
        self.bounds.max_nu = nu;
    }

    /// The mean stress every `stress_smoothing_interval` steps, the whole tensor every
    /// `deviatoric_smoothing_interval`-th time.
    pub(super) fn smooth_stress(&mut self) {
        let every = self.num.stress_smoothing_interval;
        if !self.steps.is_multiple_of(every) {
            return;
        }
        let dev = self.num.deviatoric_smoothing_interval;
        let mean_only = dev == 0 || !(self.steps / every).is_multiple_of(dev);
        let st = &mut self.store;
        if let Some(stress) = st.stress.as_mut() {
            // The full-stress mask of this step's `Pressure` stage (`wall_pair_stress`).
            smooth_stress(
                &self.kernel,
                &self.lists.list,
                &st.position,
                &st.volume,
                &st.material,
                &self.work.fs,
                self.multi.as_ref().map(|m| &m.masks.water[..]),
                &self.periodic,
                mean_only,
                stress,
            );
        }
    }
}
