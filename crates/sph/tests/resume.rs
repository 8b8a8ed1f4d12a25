//! Issue 18: an SPH run interrupted after step k, checkpointed, restored into a new solver
//! and resumed writes the same run folder byte for byte as the run in one go
//! (`landslide_core::driver::check_resume`: series, energy, deposit, every VTK snapshot, the
//! summary's physics). Reference: the uninterrupted run itself; tolerance: none (bit for
//! bit). Over the solver's paths: a water dam break (EOS law, symplectic, Adami walls, list
//! reorders every build), a Drucker–Prager collapse (full stress and plastic state, Verlet
//! with its reset cadence, friction walls, stress smoothing, reorder every third build), a 3D
//! dam break and a saturated sand wedge under water (multiphase, pore pressure, wave probes);
//! k before the first list rebuild, between and just before the end.

mod common;
use common::*;
use landslide_core::driver::check_resume;
use landslide_core::Solver;

fn check<const D: usize>(json: &str, stops: &[u64], tag: &str) {
    let scene = scene::<D>(json);
    let make = || -> Box<dyn Solver<D>> { Box::new(solver(&scene)) };
    let dir = std::env::temp_dir().join(format!("sph-resume-{tag}-{}", std::process::id()));
    let steps = check_resume(&scene, &make, stops, &dir).unwrap_or_else(|e| panic!("{tag}: {e}"));
    println!("{tag}: {steps} steps, resumed identically after steps {stops:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_water_dam_break_resumes_bit_for_bit() {
    let json = r#"{
      "name": "dam", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.02,
      "domain": {"min": [-0.2, -0.2], "max": [1.2, 0.8]},
      "materials": {"water": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.3, 0.4]}}, "material": "water", "phase": "water"}],
      "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0], "max": [1.0, 0.6], "open_top": true}}}],
      "end_time": 0.12, "output": {"interval": 0.04},
      "probes": {"tracked": [{"name": "toe", "initial_position": [0.3, 0.0]}]}
    }"#;
    check::<2>(json, &[1, 61, 180], "dam");
}

#[test]
fn a_plastic_collapse_with_verlet_resumes_bit_for_bit() {
    let json = r#"{
      "name": "collapse", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.01,
      "domain": {"min": [-0.1, -0.1], "max": [0.8, 0.4]},
      "materials": {"sand": {"density": 1800.0, "rheology": {"law": "drucker_prager",
        "young_modulus": 2.0e6, "poisson_ratio": 0.3, "cohesion": 0.0, "friction_angle": 30.0, "dilatancy_angle": 0.0}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.1, 0.2]}}, "material": "sand", "phase": "soil"}],
      "boundaries": [{"geometry": {"polyline": {"points": [[0.0, 0.3], [0.0, 0.0], [0.7, 0.0]]}},
                      "contact": {"friction": {"coefficient": 0.5}}}],
      "end_time": 0.08, "output": {"interval": 0.02},
      "numerics": {"sph": {"integrator": "verlet", "reorder_interval": 3}}
    }"#;
    check::<2>(json, &[1, 77, 230], "collapse");
}

#[test]
fn a_3d_dam_break_resumes_bit_for_bit() {
    let json = r#"{
      "name": "dam3", "dimension": 3, "gravity": [0.0, 0.0, -9.81], "dp": 0.04,
      "domain": {"min": [-0.2, -0.2, -0.2], "max": [0.8, 0.4, 0.6]},
      "materials": {"water": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0, 0.0], "max": [0.2, 0.2, 0.24]}}, "material": "water", "phase": "water"}],
      "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0, 0.0], "max": [0.6, 0.2, 0.4], "open_top": true}}}],
      "end_time": 0.06, "output": {"interval": 0.03}
    }"#;
    check::<3>(json, &[1, 41], "dam3");
}

/// A saturated Mohr–Coulomb sand wedge collapsing under a free surface (soil and water, pore
/// pressure, wave probes: gauges, a free-surface profile between output times); the same
/// scene file as MPM's resume test reads, at dp 0.02 m to 0.06 s.
const SUBMERGED_WEDGE: &str = include_str!("../../core/tests/scenes/submerged-wedge.json");

#[test]
fn a_submerged_soil_and_water_scene_resumes_bit_for_bit() {
    const STOPS: [u64; 3] = [1, 45, 150];
    check::<2>(SUBMERGED_WEDGE, &STOPS, "wedge");
}

#[test]
fn a_periodic_channel_resumes_bit_for_bit() {
    // The wraps' potential energy is solver state: the energy log after the resume must
    // continue from it (energy.csv is compared byte for byte).
    let json = r#"{
      "name": "channel", "dimension": 2, "gravity": [4.0, 0.0], "dp": 0.02,
      "domain": {"min": [-0.3, -0.1], "max": [1.3, 0.3]},
      "materials": {"fluid": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 1.0}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.3, 0.2]}}, "material": "fluid", "phase": "soil"}],
      "boundaries": [
        {"name": "bottom", "geometry": {"polyline": {"points": [[-0.3, 0.0], [1.3, 0.0]]}}},
        {"name": "top", "geometry": {"polyline": {"points": [[1.3, 0.2], [-0.3, 0.2]]}}}
      ],
      "end_time": 0.3, "output": {"interval": 0.05},
      "numerics": {"sph": {"hydrostatic_init": false, "periodic": {"axis": 0, "min": 0.0, "max": 0.3}}}
    }"#;
    check::<2>(json, &[1, 900, 1150], "channel");
}
