//! The scene file as written: the serde types of its JSON, physics and geometry of one
//! problem, shared by every method.
//!
//! Parsed with serde (unknown fields rejected, `serde_path_to_error` for the JSON path),
//! then validated into [`crate::scene::Scene`] before any run ([`crate::validate`]). Vectors
//! are JSON arrays of length `dimension` (`Vec<f64>` here: the file is dimension-free). SI
//! units; angles in degrees. Method-specific settings live in `numerics.sph` /
//! `numerics.mpm` and are parsed by the method crates, not here.

use crate::store::Phase;
use landslide_rheology::{Eos, Law};
use serde::Deserialize;
use std::collections::BTreeMap;

/// The file as written (dimension-free: vectors are `Vec<f64>`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// 2 or 3.
    pub dimension: usize,
    /// m/s², e.g. [0, -9.81] in 2D or [0, 0, -9.81] in 3D.
    pub gravity: Vec<f64>,
    /// Particle spacing (m): SPH particle size and MPM material-point spacing.
    pub dp: f64,
    /// Axis-aligned box every particle must stay inside (leaving it stops the run).
    pub domain: BoxSpec,
    pub materials: BTreeMap<String, MaterialSpec>,
    pub bodies: Vec<BodySpec>,
    #[serde(default)]
    pub water: Option<WaterSpec>,
    /// Terrain and walls (material side: see [`GeometrySpec`]).
    #[serde(default)]
    pub boundaries: Vec<BoundarySpec>,
    pub end_time: f64,
    #[serde(default)]
    pub output: OutputSpec,
    #[serde(default)]
    pub rest: RestSpec,
    #[serde(default)]
    pub probes: ProbeSpec,
    /// Per-method settings: `{"sph": {...}, "mpm": {...}}`, every field defaulted.
    #[serde(default)]
    pub numerics: NumericsSpec,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Rest (reference) density ρ0 (kg/m³). With `pore_water`, the saturated bulk density ρ_sat
    /// of the soil–water mixture; for total-stress submarine analyses, the buoyant density.
    pub density: f64,
    pub rheology: Law,
    /// Equation of state for laws that take pressure from one (default: Tait, γ = 7).
    #[serde(default)]
    pub eos: Eos,
    /// A saturated soil: its pores are full of the scene's water (effective-stress analysis).
    #[serde(default)]
    pub pore_water: Option<PoreWaterSpec>,
}

/// The pore water of a saturated soil material.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PoreWaterSpec {
    /// Porosity n: volume of pores / total volume, 0 < n < 1.
    pub porosity: f64,
    /// Hydraulic conductivity k (m/s) of Darcy's law, q = −k ∇h: the Darcy drag between the
    /// water and the skeleton is n² ρ_w g / k (v_w − v_s) (paper 002, eq. 8).
    pub hydraulic_conductivity: f64,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    #[serde(default)]
    pub name: String,
    pub shape: ShapeSpec,
    pub material: String,
    #[serde(default = "default_soil")]
    pub phase: Phase,
    #[serde(default)]
    pub velocity: Option<Vec<f64>>,
}

fn default_soil() -> Phase {
    Phase::Soil
}

/// Fill shapes (the lattice of spacing dp keeps the points whose centre is inside).
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// 2D or 3D axis-aligned box.
    Box { min: Vec<f64>, max: Vec<f64> },
    /// 2D simple polygon (vertices in order).
    Polygon { vertices: Vec<[f64; 2]> },
    /// 2D triangle.
    Triangle { vertices: [[f64; 2]; 3] },
    /// 3D: a polygon in the x–z plane extruded along y over `[y_min, y_max]`.
    ExtrudedPolygon {
        vertices: Vec<[f64; 2]>,
        y_min: f64,
        y_max: f64,
    },
    /// 3D: the material between a surface heightfield and `depth` below it
    /// (`surface − depth ≤ z < surface`), inside an x–y polygon footprint. Without `surface`
    /// the layer lies ON the scene's heightfield/asc terrain: `terrain ≤ z < terrain + depth`.
    HeightfieldLayer {
        #[serde(default)]
        surface: Option<HeightfieldSpec>,
        depth: f64,
        footprint: Vec<[f64; 2]>,
    },
}

/// Water fill: lattice points below `level` (vertical coordinate) inside `region` that are
/// not already occupied by a body or inside a wall.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaterSpec {
    pub material: String,
    pub level: f64,
    pub region: BoxSpec,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    #[serde(default)]
    pub name: String,
    pub geometry: GeometrySpec,
    #[serde(default)]
    pub contact: ContactSpec,
}

/// Terrain and wall geometry. Signed distance is positive on the material side.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum GeometrySpec {
    /// 2D open polyline; material lies to the LEFT of the direction of travel
    /// (e.g. a floor drawn from left to right has material above it).
    Polyline { points: Vec<[f64; 2]> },
    /// 3D heightfield; material above.
    Heightfield(HeightfieldSpec),
    /// 3D heightfield from an ESRI ASCII grid file (path relative to the scene file); material above.
    Asc { path: String },
    /// Box container (2D or 3D): material inside; all faces are walls unless `open_top`.
    Container {
        min: Vec<f64>,
        max: Vec<f64>,
        #[serde(default)]
        open_top: bool,
    },
}

/// Regular grid of heights z(x, y): `heights[j][i]` at (x0 + i·dx, y0 + j·dy).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeightfieldSpec {
    pub origin: [f64; 2],
    pub spacing: f64,
    pub heights: Vec<Vec<f64>>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ContactSpec {
    #[default]
    NoSlip,
    FreeSlip,
    /// Coulomb friction with coefficient μ = tan(δ).
    Friction {
        coefficient: f64,
    },
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Simulated seconds between VTK snapshots and series rows.
    #[serde(default = "default_interval")]
    pub interval: f64,
    #[serde(default = "default_true")]
    pub vtk: bool,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            interval: default_interval(),
            vtk: true,
        }
    }
}

fn default_interval() -> f64 {
    0.1
}
fn default_true() -> bool {
    true
}

/// Stop-at-rest: kinetic energy per unit moving mass below `speed_m_s²/2` for `hold_time_s`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestSpec {
    #[serde(default = "default_true")]
    pub enabled: bool,
    /// Rest when the RMS speed of the moving mass is below this (m/s). Default 1e-3.
    #[serde(default = "default_rest_speed")]
    pub speed_m_s: f64,
    /// ... for this long (s). Default 0.5.
    #[serde(default = "default_hold")]
    pub hold_time_s: f64,
    /// Never stop at rest before this time (s), so a body that starts at rest can start moving.
    #[serde(default)]
    pub min_time_s: f64,
}

impl Default for RestSpec {
    fn default() -> Self {
        Self {
            enabled: true,
            speed_m_s: default_rest_speed(),
            hold_time_s: default_hold(),
            min_time_s: 0.0,
        }
    }
}
fn default_rest_speed() -> f64 {
    1e-3
}
fn default_hold() -> f64 {
    0.5
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    /// Direction (unit vector after normalisation) along which front and runout are measured.
    /// Default +x.
    #[serde(default)]
    pub direction: Option<Vec<f64>>,
    /// Only particles of these materials are measured (default: all soil; water if no soil).
    #[serde(default)]
    pub materials: Vec<String>,
    /// Tracked points: the particle nearest to each initial position.
    #[serde(default)]
    pub tracked: Vec<TrackedSpec>,
    /// Free-surface elevation gauges at these horizontal positions (x in 2D, [x, y] in 3D).
    #[serde(default)]
    pub gauges: Vec<GaugeSpec>,
    /// Deposit surface profile bin width (m); default 2·dp.
    #[serde(default)]
    pub deposit_bin: Option<f64>,
    /// Free-surface profiles of the water, η(x) at given times, and the wave's extremes.
    #[serde(default)]
    pub free_surface: Option<FreeSurfaceSpec>,
}

/// Free-surface elevation profiles η(x, t) of the water (2D: along x; 3D: along x at the
/// centre line y of `line_y`, default the water's mid-width).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FreeSurfaceSpec {
    /// Times (s) at which the whole profile is written; t = 0 is always written.
    #[serde(default)]
    pub times: Vec<f64>,
    /// Bin width along x (m); default 2·dp; never below dp (a narrower one is widened to dp:
    /// every other bin would miss the top row of particles).
    #[serde(default)]
    pub bin: Option<f64>,
    /// `[x_min, x_max]` of the profile; default the water's extent at t = 0.
    #[serde(default)]
    pub x_range: Option<[f64; 2]>,
    /// 3D only: the profile samples water within `bin/2` of this y (default: mid-width of the
    /// water at t = 0).
    #[serde(default)]
    pub line_y: Option<f64>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackedSpec {
    pub name: String,
    pub initial_position: Vec<f64>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugeSpec {
    pub name: String,
    pub position: Vec<f64>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NumericsSpec {
    #[serde(default)]
    pub sph: serde_json::Value,
    #[serde(default)]
    pub mpm: serde_json::Value,
    /// Sleeping, the same rule for both methods (`crate::sleep`).
    #[serde(default)]
    pub sleep: SleepSpec,
}

/// `numerics.sleep`: particles (SPH) or points (MPM) that stayed slow, with everything around
/// them, leave integration until something fast reaches them (`crate::sleep`).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SleepSpec {
    /// Default off: a run is then the same, byte for byte, as without the feature.
    #[serde(default)]
    pub enabled: bool,
    /// Speed bound (m/s); default the scene's `rest.speed_m_s`.
    #[serde(default)]
    pub speed_m_s: Option<f64>,
    /// Hold time (s); default the scene's `rest.hold_time_s`.
    #[serde(default)]
    pub hold_time_s: Option<f64>,
}
