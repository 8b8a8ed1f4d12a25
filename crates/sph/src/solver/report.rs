//! The run report's SPH part: the numerical set-up, counts of what the run did, the stage
//! list, what the scene skips and the wall-clock seconds of every stage.

use super::Sph;
use landslide_core::MethodReport;

impl<const D: usize> Sph<D> {
    pub(super) fn method_report(&self) -> MethodReport {
        let mut facts = serde_json::Map::new();
        let mut put = |k: &str, v: serde_json::Value| {
            facts.insert(k.to_string(), v);
        };
        put(
            "kernel",
            serde_json::json!(format!("{:?}", self.num.kernel)),
        );
        put("h_m", serde_json::json!(self.kernel.h));
        put("sound_speed_m_s", serde_json::json!(self.mats.c_max));
        put("height_scale_m", serde_json::json!(self.mats.height_scale));
        put("cell_size_m", serde_json::json!(self.kernel.h));
        put("wall_particles", serde_json::json!(self.walls.particles));
        put(
            "active_wall_particles",
            self.lists.active.facts(self.walls.particles),
        );
        put(
            "neighbour_list_builds",
            serde_json::json!(self.lists.builds),
        );
        put(
            "kinematic_wall_contacts",
            serde_json::json!(self.walls.contacts),
        );
        put(
            "integrator",
            serde_json::json!(format!("{:?}", self.num.integrator)),
        );
        put(
            "boundary",
            serde_json::json!(format!("{:?}", self.num.boundary)),
        );
        put("cfl", serde_json::json!(self.num.cfl));
        put("artificial_viscosity", serde_json::json!(self.num.alpha()));
        put(
            "density_diffusion",
            serde_json::json!(format!(
                "{:?} δ={}",
                self.num.density_diffusion, self.num.delta
            )),
        );
        put(
            "neighbour_pairs",
            serde_json::json!(self.lists.list.total_pairs()),
        );
        put("heap_bytes", serde_json::json!(self.heap_bytes()));
        let caps: Vec<f64> = self
            .mats
            .laws
            .iter()
            .map(|l| l.eta_cap)
            .filter(|c| c.is_finite() && *c > 0.0)
            .collect();
        if !caps.is_empty() && self.flags.eos_dev {
            put("viscosity_cap_pa_s", serde_json::json!(caps));
        }
        if let Some(m) = &self.multi {
            put("multiphase", m.facts(&self.mats));
        }
        if let Some(sl) = &self.sleep {
            put("sleeping", sl.facts());
        }
        let names = || self.plan.stages.iter().map(|s| s.name());
        facts.insert(
            "stage_wall_seconds".into(),
            serde_json::Value::Object(self.plan.clock.report(names())),
        );
        MethodReport {
            stages: names().map(String::from).collect(),
            skipped: self.plan.skipped.clone(),
            facts,
        }
    }
}
