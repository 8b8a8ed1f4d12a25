//! A validated scene in dimension `D` ([`Scene<D>`]): what every method and the driver run
//! on, built from the file ([`crate::schema::SceneFile`]) by [`crate::validate`], and the
//! error a scene that cannot be run is reported with ([`SceneError`]).

use crate::geometry::{first_heightfield, Aabb, Boundary, Heightfield};
use crate::store::Phase;
use landslide_rheology::{Eos, Law};
use nalgebra::SVector;

pub use crate::schema::{
    BodySpec, BoundarySpec, BoxSpec, ContactSpec, FreeSurfaceSpec, GaugeSpec, GeometrySpec,
    HeightfieldSpec, MaterialSpec, NumericsSpec, OutputSpec, PoreWaterSpec, ProbeSpec, RestSpec,
    SceneFile, ShapeSpec, TrackedSpec, WaterSpec,
};

/// A validated scene in dimension `D`.
#[derive(Clone, Debug)]
pub struct Scene<const D: usize> {
    pub name: String,
    /// Directory of the scene file (relative paths resolve against it).
    pub base_dir: std::path::PathBuf,
    /// Name of the scene file for error messages.
    pub file_label: String,
    pub gravity: SVector<f64, D>,
    pub dp: f64,
    pub domain: Aabb<D>,
    /// Materials in a fixed order; `ParticleStore::material` indexes this list.
    pub materials: Vec<Material>,
    pub bodies: Vec<Body<D>>,
    pub water: Option<WaterSpec>,
    pub boundaries: Vec<Boundary<D>>,
    pub end_time: f64,
    pub output: OutputSpec,
    pub rest: RestSpec,
    pub probes: ProbeSpec,
    pub numerics: NumericsSpec,
}

impl<const D: usize> Scene<D> {
    /// Index of the material called `name` in [`Scene::materials`] (alphabetical order).
    pub fn material_index(&self, name: &str) -> Option<u16> {
        self.materials
            .iter()
            .position(|m| m.name == name)
            .map(|i| i as u16)
    }

    /// The scene's water material: the water fill's, else that of the first body of phase
    /// water.
    pub fn water_material(&self) -> Option<u16> {
        match &self.water {
            Some(w) => self.material_index(&w.material),
            None => self
                .bodies
                .iter()
                .find(|b| b.phase == Phase::Water)
                .map(|b| b.material),
        }
    }

    /// ρ_w of the water material.
    pub fn water_density(&self) -> Option<f64> {
        self.water_material()
            .map(|m| self.materials[m as usize].density)
    }

    /// Whether any particle of the scene is water.
    pub fn has_water(&self) -> bool {
        self.water_material().is_some()
    }

    /// Whether any material is a saturated soil (has `pore_water`).
    pub fn has_saturated_soil(&self) -> bool {
        self.materials.iter().any(|m| m.pore_water.is_some())
    }

    /// The still-water level (vertical coordinate) of the water fill, if the scene has one.
    pub fn still_water_level(&self) -> Option<f64> {
        self.water.as_ref().map(|w| w.level)
    }

    /// The pore water of material `m`, with its derived densities (None for a dry material).
    pub fn pore_water(&self, m: u16) -> Option<PoreWater> {
        let mat = &self.materials[m as usize];
        let spec = mat.pore_water.as_ref()?;
        Some(PoreWater::new(spec, mat.density, self.water_density()?))
    }

    /// The first heightfield (or asc) terrain among the boundaries, if any.
    pub fn terrain(&self) -> Option<&Heightfield> {
        first_heightfield(&self.boundaries)
    }
}

#[derive(Clone, Debug)]
pub struct Material {
    pub name: String,
    /// ρ0 (kg/m³); the saturated bulk density ρ_sat when `pore_water` is set.
    pub density: f64,
    pub law: Law,
    pub eos: Eos,
    /// Saturated soil (validated: the scene has water, 0 < n < 1, k > 0, ρ_sat > ρ_w).
    pub pore_water: Option<PoreWaterSpec>,
}

/// A saturated soil material's pore water with the derived densities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoreWater {
    /// Porosity n.
    pub porosity: f64,
    /// Hydraulic conductivity k (m/s).
    pub hydraulic_conductivity: f64,
    /// ρ_w of the scene's water material.
    pub water_density: f64,
    /// ρ_sat = (1 − n) ρ_s + n ρ_w, the material's `density`.
    pub saturated_density: f64,
    /// ρ_s = (ρ_sat − n ρ_w) / (1 − n), the grains' density.
    pub solid_density: f64,
    /// ρ′ = ρ_sat − ρ_w: the submerged unit weight over g, which effective stresses carry.
    pub buoyant_density: f64,
}

impl PoreWater {
    pub fn new(spec: &PoreWaterSpec, saturated_density: f64, water_density: f64) -> Self {
        let n = spec.porosity;
        Self {
            porosity: n,
            hydraulic_conductivity: spec.hydraulic_conductivity,
            water_density,
            saturated_density,
            solid_density: (saturated_density - n * water_density) / (1.0 - n),
            buoyant_density: saturated_density - water_density,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Body<const D: usize> {
    pub name: String,
    pub shape: ShapeSpec,
    pub material: u16,
    pub phase: Phase,
    pub velocity: SVector<f64, D>,
}

/// A scene that cannot be run: one line naming the file, the JSON path and what was expected,
/// e.g. `scene.json: bodies[1].material: no material named "sand" (known: clay, water)`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: {}: {message}", if path.is_empty() { "(top level)" } else { path.as_str() })]
pub struct SceneError {
    pub file: String,
    /// JSON path such as `bodies[1].material` or `numerics.sph.cfl`.
    pub path: String,
    pub message: String,
}

impl SceneError {
    pub fn new(
        file: impl Into<String>,
        path: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            path: path.into(),
            message: message.into(),
        }
    }
}

pub use landslide_rheology::compact_number;
