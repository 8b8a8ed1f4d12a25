//! Reading and validating a scene file, before any run.
//!
//! Two stages:
//! 1. [`parse_scene_str`]: serde_json through `serde_path_to_error`, so a syntax error, a wrong
//!    type or an unknown field is reported at its JSON path (`bodies[1].shape`) with serde's
//!    message of what was expected (`load.rs`);
//! 2. [`SceneFile::validate`]: every semantic check, one file per section of the scene,
//!    producing a [`Scene<D>`]:
//!    * `domain.rs`: the declared dimension, a positive dp, the domain box (and gravity, a
//!      vector of the scene's dimension of at most 1000 g);
//!    * `materials.rs`: densities, law parameters, equations of state; known material names;
//!    * `boundaries.rs`: geometry that compiles for the dimension, asc terrain that reads;
//!    * `bodies.rs`: shapes inside the domain that fill at least one lattice point;
//!    * `water.rs`: the fill's material, level (inside the domain) and region; a saturated
//!      material (`pore_water`) needs water in the scene, lighter than itself;
//!    * `times.rs`: end time, output interval, the rest rule;
//!    * `probes.rs`: direction, measured materials, tracked points, gauges, deposit bin;
//!    * last, the seeding rules themselves ([`crate::seed::count_particles`]), which can
//!      still leave a body empty.
//!
//!    `numerics.sph` / `numerics.mpm` pass through untouched: the method crates check them.
//!
//! Every failure is one [`SceneError`] whose Display is `file: json.path: what was expected`;
//! the sections run in the order above, so a file with several faults reports the first.

mod bodies;
mod boundaries;
mod context;
mod domain;
mod load;
mod materials;
mod probes;
mod times;
mod water;

use crate::geometry::first_heightfield;
use crate::scene::{Scene, SceneError, SceneFile};
use context::Ctx;
use materials::MaterialNames;

pub use load::{
    load_scene, load_scene_str, parse_scene_str, read_scene_file, AnyScene, SceneSource,
};

impl SceneFile {
    /// Validate in the dimension the file declares (2 or 3; anything else is an error at
    /// `dimension`).
    pub fn validate_any(&self, source: &SceneSource) -> Result<AnyScene, SceneError> {
        match self.dimension {
            2 => self.validate::<2>(source).map(AnyScene::Two),
            3 => self.validate::<3>(source).map(AnyScene::Three),
            d => Err(SceneError::new(
                &source.label,
                "dimension",
                format!("must be 2 or 3, got {d}"),
            )),
        }
    }

    /// Check everything a run needs and build the scene in dimension `D`.
    pub fn validate<const D: usize>(&self, source: &SceneSource) -> Result<Scene<D>, SceneError> {
        let cx = Ctx {
            file: &source.label,
        };
        domain::dimension::<D>(&cx, self.dimension)?;
        let gravity = cx.vector::<D>(&self.gravity, "gravity")?;
        domain::gravity::<D>(&cx, &gravity)?;
        let domain = domain::domain::<D>(&cx, self.dp, &self.domain)?;
        let materials = materials::materials(&cx, &self.materials)?;
        let names = MaterialNames {
            specs: &self.materials,
        };
        let boundaries = boundaries::boundaries::<D>(&cx, &self.boundaries, &source.base_dir)?;
        let terrain = first_heightfield(&boundaries);
        let bodies = bodies::bodies::<D>(&cx, &self.bodies, &names, self.dp, &domain, terrain)?;
        if let Some(w) = &self.water {
            water::water::<D>(&cx, w, &names, self.dp, &domain)?;
        }
        let water_material = match &self.water {
            Some(w) => Some(names.index(&cx, &w.material, "water.material")?),
            None => bodies
                .iter()
                .find(|b| b.phase == crate::store::Phase::Water)
                .map(|b| b.material),
        };
        let water_density = water_material.map(|m| materials[m as usize].density);
        water::saturated_soils(&cx, &materials, water_density)?;
        times::times(
            &cx,
            self.end_time,
            &self.output,
            &self.rest,
            &self.numerics.sleep,
        )?;
        probes::probes::<D>(&cx, &self.probes, &names, self.water.is_some())?;

        let scene = Scene::<D> {
            name: self.name.clone(),
            base_dir: source.base_dir.clone(),
            file_label: source.label.clone(),
            gravity,
            dp: self.dp,
            domain,
            materials,
            bodies,
            water: self.water.clone(),
            boundaries,
            end_time: self.end_time,
            output: self.output.clone(),
            rest: self.rest.clone(),
            probes: self.probes.clone(),
            numerics: self.numerics.clone(),
        };
        // Seeding rules (walls, overlaps, water clearance) can still leave a body empty:
        // run them now so that the run never starts with such a scene.
        crate::seed::count_particles(&scene)?;
        Ok(scene)
    }
}
