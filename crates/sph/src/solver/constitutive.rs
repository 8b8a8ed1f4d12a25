//! The stages that apply the laws (`stress.rs`): the constitutive update with the velocity
//! gradient of the last pass, the artificial stress of full-stress laws, and the Shepard
//! stress smoothing.

use super::Sph;
use crate::numerics::Integrator;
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
    /// the stress and plastic state over `dt`, from the start of the step (symplectic: from
    /// the state the stress predictor saved).
    pub(super) fn constitutive(&mut self, dt: f64) {
        // Walls, and the sleepers with sleeping on (`sleeping.rs`).
        let frozen = match &self.sleep {
            Some(sl) if sl.frozen.len() == self.store.len() => &sl.frozen,
            _ => &self.work.is_wall,
        };
        let st = &mut self.store;
        let mut nu = 0.0;
        if self.flags.eos_dev {
            nu = update_eos_laws(
                &self.mats.laws,
                &st.material,
                frozen,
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
        self.bounds.max_nu = nu;
        if self.flags.full {
            if self.num.integrator == Integrator::Symplectic && self.num.stress_predictor {
                if let Some(s) = self.store.stress.as_mut() {
                    s.copy_from_slice(&self.saved.stress);
                }
                if let Some(s) = self.store.plastic_state.as_mut() {
                    s.copy_from_slice(&self.saved.state);
                }
            }
            self.full_stress_update(dt);
        }
    }

    /// Symplectic integrator, full-stress laws: save the stress and plastic state of the start
    /// of the step and move the store's to the half step with the velocity gradient of the
    /// first pass, `σ^{n+½} = σ^n + ½dt σ̇(L^n)`, so that the second pass evaluates the stress
    /// at the same half step as the positions (`Predict`). The stress is a configuration
    /// variable like x and ρ: evaluating the second pass with σ^n instead lags it by half a
    /// step, and for an elastic body the scheme then multiplies the energy of a mode of
    /// frequency ω by 1 + (ω dt)²/2 every step (the free–free bar of the verify family
    /// `elastic-bar` gained 20 % of its energy within 939 steps at CFL 0.2, the same step
    /// count at every length and modulus). With the predicted stress the growth is
    /// (ω dt)⁴/4 a step, the order of the density's in the same predictor–corrector
    /// (DualSPHysics), which the artificial viscosity removes at the highest modes.
    pub(super) fn predict_stress(&mut self, dt: f64) {
        if let Some(s) = self.store.stress.as_ref() {
            self.saved.stress.clone_from(s);
        }
        if let Some(s) = self.store.plastic_state.as_ref() {
            self.saved.state.clone_from(s);
        }
        self.full_stress_update(0.5 * dt);
    }

    /// Full-stress laws: the stress and plastic state over `dt` with the last velocity gradient.
    fn full_stress_update(&mut self, dt: f64) {
        let st = &mut self.store;
        let k = st.plastic_state_len;
        let mut empty = Vec::new();
        let state = st.plastic_state.as_mut().unwrap_or(&mut empty);
        let frozen = match &self.sleep {
            Some(sl) if sl.frozen.len() == st.position.len() => &sl.frozen,
            _ => &self.work.is_wall,
        };
        if let Some(stress) = st.stress.as_mut() {
            let deriv = &self.deriv;
            update_full_stress_laws(
                &self.mats.laws,
                &st.material,
                frozen,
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

    /// The mean stress every `stress_smoothing_interval` steps, the whole tensor every
    /// `deviatoric_smoothing_interval`-th time.
    pub(super) fn smooth_stress(&mut self) {
        let every = self.num.stress_smoothing_interval;
        if !self.steps.is_multiple_of(every) {
            return;
        }
        let dev = self.num.deviatoric_smoothing_interval;
        let mean_only = dev == 0 || !(self.steps / every).is_multiple_of(dev);
        // Sleepers keep their stress (`sleeping.rs`).
        let keep = self.sleepers_stress();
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
            for (i, s) in keep {
                stress[i] = s;
            }
        }
    }
}
