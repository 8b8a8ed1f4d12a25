//! The stage plan: which optional terms the scene needs (`Flags`), the named stages of a
//! step (`Stage`), the list built once from the scene (`Plan::new`), the terms it leaves out
//! (reported as `skipped`) and the timing of every stage.

use crate::numerics::{Integrator, SphNumerics};
use landslide_core::stages::StageClock;

/// Which optional terms the pass computes.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Flags {
    /// Deviatoric / full stress in the momentum equation.
    pub stress: bool,
    /// Any EOS law with a non-negligible viscous stress.
    pub eos_dev: bool,
    /// Any full-stress (elastoplastic) law.
    pub full: bool,
    /// Slip or friction walls.
    pub slip: bool,
    /// Artificial stress.
    pub art: bool,
    /// Saturated soil: soil and water as two phases (pore pressure, effective stress, the
    /// multiphase pair form).
    pub multi: bool,
}

impl Flags {
    /// From the laws the scene uses (`full`, `eos_dev`), its walls (`slip`), whether it has
    /// saturated soil (`multi`) and the numerics.
    pub fn new(full: bool, eos_dev: bool, slip: bool, multi: bool, num: &SphNumerics) -> Self {
        Self {
            stress: full || eos_dev,
            eos_dev,
            full,
            slip,
            art: full && num.artificial_stress > 0.0,
            multi,
        }
    }
}

/// One named stage of a step (the list is built once from the scene).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Cell list, sort particles by cell (store permuted), neighbour lists.
    Bin,
    /// Pore pressure of saturated soil particles (hydrostatic + the water's excess at the
    /// interface; multiphase scenes only).
    PorePressure,
    /// Pressure from the EOS (or −tr σ/3), and the per-particle inputs of the pass.
    Pressure,
    /// Artificial stress of full-stress laws (tensile-instability remedy).
    ArtificialStress,
    /// Interaction pass; `grad` = also the velocity gradient.
    Interact { grad: bool },
    /// Interaction pass in the multiphase form (`pass::interact_multi`); `grad` = also the
    /// velocity gradient of the particles whose law needs it.
    InteractMulti { grad: bool },
    /// Symplectic predictor (half step).
    Predict,
    /// Full-stress laws under the symplectic integrator: the stress to the half step.
    PredictStress,
    /// Constitutive update with the velocity gradient of the last pass.
    Constitutive,
    /// Symplectic corrector.
    Correct,
    /// Verlet update.
    Verlet,
    /// Shepard smoothing of the mean stress (every `stress_smoothing_interval` steps) and of
    /// the whole tensor (every `deviatoric_smoothing_interval`-th time).
    SmoothStress,
    /// Kinematic wall contact of moving particles (see `Sph::wall_contact`).
    WallContact,
    /// Sleep clocks, waking, the periodic sleep check (`numerics.sleep` only; `sleeping.rs`).
    Sleep,
    /// Non-finite check.
    Check,
}

impl Stage {
    pub(super) fn name(self) -> &'static str {
        match self {
            Stage::Bin => "neighbour lists (skin check; when due: cell list, sort by cell, lists)",
            Stage::PorePressure => "pore pressure of saturated soil (soil–water terms)",
            Stage::Pressure => "EOS pressure / stress inputs",
            Stage::ArtificialStress => "artificial stress (tensile instability)",
            Stage::Interact { grad: false } => "interactions (continuity, momentum)",
            Stage::Interact { grad: true } => {
                "interactions (continuity, momentum, velocity gradient)"
            }
            Stage::InteractMulti { grad: false } => {
                "interactions, soil–water form (continuity, momentum)"
            }
            Stage::InteractMulti { grad: true } => {
                "interactions, soil–water form (continuity, momentum, velocity gradient)"
            }
            Stage::Predict => "symplectic predictor",
            Stage::PredictStress => "symplectic stress predictor (full-stress laws, half step)",
            Stage::Constitutive => "constitutive update (rheology)",
            Stage::Correct => "symplectic corrector",
            Stage::Verlet => "Verlet update",
            Stage::SmoothStress => "stress smoothing",
            Stage::WallContact => "kinematic wall contact (moving particles)",
            Stage::Sleep => "sleep clocks and waking (numerics.sleep)",
            Stage::Check => "non-finite check",
        }
    }
}

/// The stages of a step, what the scene skips, and the seconds spent in each stage.
#[derive(Clone, Debug)]
pub(super) struct Plan {
    pub stages: Vec<Stage>,
    pub skipped: Vec<String>,
    pub clock: StageClock,
}

impl Plan {
    /// The plan of a scene with these `flags`; `material_skips` are the materials' own notes
    /// (negligible viscous stresses), listed first.
    pub fn new(
        num: &SphNumerics,
        flags: &Flags,
        boundaries_empty: bool,
        sleeping: bool,
        material_skips: &[String],
    ) -> Self {
        let mut stages = build_plan(num, flags, boundaries_empty);
        let mut skipped = skipped_terms(flags, material_skips);
        if sleeping {
            // After the step's last change of the state, before the check.
            stages.insert(stages.len() - 1, Stage::Sleep);
        } else {
            skipped.push("sleeping (numerics.sleep off)".into());
        }
        let clock = StageClock::new(stages.len());
        Self {
            stages,
            skipped,
            clock,
        }
    }
}

fn build_plan(num: &SphNumerics, f: &Flags, boundaries_empty: bool) -> Vec<Stage> {
    // Multiphase scenes: the pore pressure before every pressure stage (the pressures of
    // saturated soil read it) and the multiphase pass.
    let pressure = |p: &mut Vec<Stage>| {
        if f.multi {
            p.push(Stage::PorePressure);
        }
        p.push(Stage::Pressure);
    };
    let interact = |grad: bool| {
        if f.multi {
            Stage::InteractMulti { grad }
        } else {
            Stage::Interact { grad }
        }
    };
    let mut p = vec![Stage::Bin];
    pressure(&mut p);
    if f.art {
        p.push(Stage::ArtificialStress);
    }
    match num.integrator {
        Integrator::Symplectic => {
            // Full-stress laws: the first pass also gives the velocity gradient, from which
            // the stress is predicted to the half step (`Sph::predict_stress`).
            p.push(interact(f.full && num.stress_predictor));
            p.push(Stage::Predict);
            if f.full && num.stress_predictor {
                p.push(Stage::PredictStress);
            }
            pressure(&mut p);
            if f.art && num.stress_predictor {
                p.push(Stage::ArtificialStress);
            }
            p.push(interact(f.stress));
            if f.stress {
                p.push(Stage::Constitutive);
            }
            p.push(Stage::Correct);
        }
        Integrator::Verlet => {
            p.push(interact(f.stress));
            if f.stress {
                p.push(Stage::Constitutive);
            }
            p.push(Stage::Verlet);
        }
    }
    if f.full && num.stress_smoothing_interval > 0 {
        p.push(Stage::SmoothStress);
    }
    if !boundaries_empty {
        p.push(Stage::WallContact);
    }
    p.push(Stage::Check);
    p
}

/// What the plan leaves out, in words (the run report's `skipped`).
fn skipped_terms(f: &Flags, material_skips: &[String]) -> Vec<String> {
    let mut s = material_skips.to_vec();
    if !f.slip {
        s.push("slip/friction wall terms (all walls no-slip)".into());
    }
    if !f.full {
        s.push("stress column and artificial stress (no elastoplastic law)".into());
    }
    if !f.stress {
        s.push("velocity gradient and constitutive update (no non-negligible stress)".into());
    }
    if !f.multi {
        s.push("soil–water terms (no saturated soil)".into());
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(full: bool, predictor: bool, integrator: Integrator) -> Vec<Stage> {
        let num = SphNumerics {
            stress_predictor: predictor,
            integrator,
            ..SphNumerics::default()
        };
        let flags = Flags::new(full, false, true, false, &num);
        build_plan(&num, &flags, false)
    }

    /// The switch adds the half-step stress (after the predictor, before the second pressure
    /// stage and artificial stress) and a velocity gradient in the first pass, for
    /// elastoplastic scenes under the symplectic integrator only; otherwise the plan is
    /// the default's stage for stage.
    #[test]
    fn stress_predictor_adds_its_stages_only_where_it_applies() {
        let on = plan(true, true, Integrator::Symplectic);
        let k = on
            .iter()
            .position(|s| *s == Stage::PredictStress)
            .expect("PredictStress");
        assert_eq!(on[k - 1], Stage::Predict);
        assert_eq!(on[k - 2], Stage::Interact { grad: true });
        assert_eq!(
            &on[k + 1..k + 3],
            &[Stage::Pressure, Stage::ArtificialStress]
        );
        let off = plan(true, false, Integrator::Symplectic);
        assert!(!off.contains(&Stage::PredictStress));
        assert!(off.contains(&Stage::Interact { grad: false }));
        assert_eq!(on.len(), off.len() + 2);
        assert_eq!(
            plan(false, true, Integrator::Symplectic),
            plan(false, false, Integrator::Symplectic)
        );
        assert_eq!(
            plan(true, true, Integrator::Verlet),
            plan(true, false, Integrator::Verlet)
        );
    }
}
