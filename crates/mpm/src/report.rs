//! What the solver reports (`MethodReport`): the plan's stage names and skipped terms, the
//! facts fixed when it was built (cell size, numerics, wave speeds, K0, smoothing), the
//! counters of the run, every stage's wall seconds, and the heap it holds.

use crate::materials::MaterialModel;
use crate::numerics::{InitialStress, MpmNumerics, Transfer};
use crate::solver::Mpm;
use crate::transfer::Stencil;
use crate::water::{Carrier, TwoPhase, CONDUCTIVITY_GRAVITY};
use landslide_core::MethodReport;
use landslide_rheology::PressureSource;
use nalgebra::SVector;

/// The facts fixed when the solver is built: `k0` as set by the geostatic stress (per
/// material), the cell size `dx`, the numerics, the initial stress asked for, each material's
/// wave speed and, for the EOS materials, whether they are smoothed (`smoothed`, per material).
pub fn scene_facts(
    num: &MpmNumerics,
    dx: f64,
    initial: InitialStress,
    models: &[MaterialModel],
    smoothed: &[bool],
    k0: &[(String, f64)],
) -> serde_json::Map<String, serde_json::Value> {
    let mut facts = serde_json::Map::new();
    for (name, k) in k0 {
        facts.insert(format!("k0.{name}"), (*k).into());
    }
    facts.insert("cell_size_m".into(), dx.into());
    facts.insert("shape".into(), format!("{:?}", num.shape).into());
    facts.insert("scheme".into(), format!("{:?}", num.scheme).into());
    facts.insert("transfer".into(), format!("{:?}", num.transfer).into());
    if num.transfer == Transfer::FlipPic {
        facts.insert("flip_fraction".into(), num.flip_fraction.into());
    }
    facts.insert("cfl".into(), num.cfl.into());
    facts.insert("damping".into(), num.damping.into());
    facts.insert("initial_stress".into(), format!("{initial:?}").into());
    if let Some(p) = &num.periodic {
        facts.insert(
            "periodic".into(),
            serde_json::json!({"axis": p.axis, "min": p.min, "max": p.max}),
        );
    }
    for m in models {
        facts.insert(format!("wave_speed_m_s.{}", m.name), m.wave_speed.into());
    }
    if smoothed.iter().any(|&b| b) {
        facts.insert("bulk_viscosity".into(), num.bulk_viscosity.into());
    }
    for (m, &on) in models.iter().zip(smoothed) {
        if m.source == PressureSource::EquationOfState {
            facts.insert(format!("volumetric_smoothing.{}", m.name), on.into());
        }
    }
    facts
}

/// The facts of a two-phase scene (added to [`scene_facts`]; a one-phase scene has none of
/// them): K_w, and per saturated material its porosity, hydraulic conductivity and the share of
/// a one-dimensional undrained load its pore water carries.
pub fn two_phase_facts(
    facts: &mut serde_json::Map<String, serde_json::Value>,
    tp: &TwoPhase,
    models: &[MaterialModel],
) {
    facts.insert("water_bulk_modulus_pa".into(), tp.bulk_modulus.into());
    for (m, model) in models.iter().enumerate() {
        if let Carrier::Saturated(p) = tp.carriers[m] {
            facts.insert(format!("porosity.{}", model.name), p.porosity.into());
            facts.insert(
                format!("hydraulic_conductivity_m_s.{}", model.name),
                (p.water_density * CONDUCTIVITY_GRAVITY / p.drag).into(),
            );
            if let Some(b) = tp.undrained_ratio(m) {
                facts.insert(
                    format!("undrained_pore_pressure_ratio.{}", model.name),
                    b.into(),
                );
            }
        }
    }
}

impl<const D: usize> Mpm<D> {
    /// The `Solver::report` of the run so far.
    pub(crate) fn method_report(&self) -> MethodReport {
        let mut facts = self.facts.clone();
        facts.insert("steps".into(), self.steps.into());
        facts.insert("grid_nodes".into(), self.grid.nodes.len().into());
        facts.insert("active_grid_nodes".into(), self.grid.active_nodes().into());
        facts.insert("heap_bytes".into(), self.heap_bytes().into());
        if let Some(ws) = self.water.as_ref().filter(|w| w.setup.free_field) {
            facts.insert(
                "water_exchange_unmatched_m3".into(),
                ws.exchange_unmatched.into(),
            );
        }
        self.sleep_facts(&mut facts);
        let names = self.plan.stages.iter().map(|s| s.name());
        facts.insert(
            "stage_wall_seconds".into(),
            serde_json::Value::Object(self.clock.report(names)),
        );
        MethodReport {
            stages: self
                .plan
                .stages
                .iter()
                .map(|s| s.name().to_string())
                .collect(),
            skipped: self.plan.skipped.clone(),
            facts,
        }
    }

    /// Heap bytes of the store, the per-point scratch and the grid.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.store.heap_bytes()
            + self.stencils.capacity() * size_of::<Stencil<D>>()
            + self.contact_cache.heap_bytes()
            + self.slabs.order.capacity() * 4
            + self.slabs.start.capacity() * 8
            + self.v_move.capacity() * size_of::<SVector<f64, D>>()
            + self.no_state.capacity() * 8
            + self.smoothing.heap_bytes()
            + self.grid.heap_bytes()
            + self.sleep.as_ref().map_or(0, |s| s.heap_bytes())
            + self.water.as_ref().map_or(0, |w| {
                w.grid.heap_bytes()
                    + w.cell_means.heap_bytes()
                    + (w.exchange_scratch.capacity()
                        + w.node_outflow.capacity()
                        + w.node_exchange.capacity())
                        * 8
                    + w.node_target.capacity() * 4
                    + w.equalise.heap_bytes()
            })
    }
}
