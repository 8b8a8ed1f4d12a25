//! Issue 18: an MPM run interrupted after step k, checkpointed, restored into a new solver
//! and resumed writes the same run folder byte for byte as the run in one go
//! (`landslide_core::driver::check_resume`: series, energy, deposit, every VTK snapshot, the
//! summary's physics). Reference: the uninterrupted run itself; tolerance: none (bit for
//! bit). Over the solver's paths: a Drucker–Prager collapse (plastic state, friction
//! boundary, FLIP/PIC, reorder cadence 3), a Bingham slump with APIC (affine column, EOS
//! law), a 3D elastoplastic block, a saturated sand wedge under water (two-phase, wave
//! probes) and a periodic body-force channel (the wraps' potential energy is solver
//! state); k early, between output times and near the end.

mod common;
use common::*;
use landslide_core::driver::check_resume;
use landslide_core::scene::Scene;
use landslide_core::Solver;

fn check<const D: usize>(scene: Scene<D>, stops: &[u64], tag: &str) {
    let make = || -> Box<dyn Solver<D>> { Box::new(build(&scene)) };
    let dir = std::env::temp_dir().join(format!("mpm-resume-{tag}-{}", std::process::id()));
    let steps = check_resume(&scene, &make, stops, &dir).unwrap_or_else(|e| panic!("{tag}: {e}"));
    println!("{tag}: {steps} steps, resumed identically after steps {stops:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_plastic_collapse_resumes_bit_for_bit() {
    let json = r#"{
      "name": "collapse", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.01,
      "domain": {"min": [-0.1, -0.1], "max": [0.8, 0.4]},
      "materials": {"sand": {"density": 1800.0, "rheology": {"law": "drucker_prager",
        "young_modulus": 2.0e6, "poisson_ratio": 0.3, "cohesion": 0.0, "friction_angle": 30.0, "dilatancy_angle": 0.0}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.1, 0.2]}}, "material": "sand", "phase": "soil"}],
      "boundaries": [{"geometry": {"polyline": {"points": [[0.0, 0.3], [0.0, 0.0], [0.7, 0.0]]}},
                      "contact": {"friction": {"coefficient": 0.5}}}],
      "end_time": 0.1, "output": {"interval": 0.025},
      "numerics": {"mpm": {"reorder_interval": 3}}
    }"#;
    check(scene2(json), &[1, 50, 140], "collapse");
}

#[test]
fn an_apic_bingham_slump_resumes_bit_for_bit() {
    let json = r#"{
      "name": "slump", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.02,
      "domain": {"min": [-0.1, -0.1], "max": [1.6, 1.1]},
      "materials": {"mud": {"density": 1800.0, "rheology": {"law": "bingham", "viscosity": 5.0, "yield_stress": 50.0, "regularisation": 100.0}}},
      "bodies": [{"shape": {"polygon": {"vertices": [[0.0, 0.5], [0.3, 0.32679], [0.3, 0.47679], [0.0, 0.65]]}}, "material": "mud", "phase": "soil"}],
      "boundaries": [{"geometry": {"polyline": {"points": [[0.0, 1.0], [0.0, 0.5], [0.866025, 0.0], [1.5, 0.0]]}}, "contact": "no_slip"}],
      "end_time": 0.1, "output": {"interval": 0.05},
      "numerics": {"mpm": {"transfer": "apic"}}
    }"#;
    check(scene2(json), &[1, 33, 90], "slump");
}

#[test]
fn a_3d_plastic_block_resumes_bit_for_bit() {
    let json = r#"{
      "name": "block3", "dimension": 3, "gravity": [0.0, 0.0, -9.81], "dp": 0.025,
      "domain": {"min": [-0.1, -0.1, -0.1], "max": [0.6, 0.3, 0.4]},
      "materials": {"sand": {"density": 1800.0, "rheology": {"law": "drucker_prager",
        "young_modulus": 2.0e6, "poisson_ratio": 0.3, "cohesion": 0.0, "friction_angle": 30.0, "dilatancy_angle": 0.0}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0, 0.0], "max": [0.1, 0.1, 0.2]}}, "material": "sand", "phase": "soil"}],
      "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0, 0.0], "max": [0.5, 0.2, 0.3], "open_top": true}}, "contact": {"friction": {"coefficient": 0.5}}}],
      "end_time": 0.05, "output": {"interval": 0.025}
    }"#;
    check(scene3(json), &[1, 30], "block3");
}

/// A saturated Mohr–Coulomb sand wedge collapsing under a free surface (soil and water, pore
/// pressure, wave probes: gauges, a free-surface profile between output times); the same
/// scene file as SPH's resume test reads (dp 0.02 m there, 0.01 m here).
const SUBMERGED_WEDGE: &str = include_str!("../../core/tests/scenes/submerged-wedge.json");

#[test]
fn a_submerged_soil_and_water_scene_resumes_bit_for_bit() {
    const STOPS: [u64; 3] = [1, 45, 150];
    let json = SUBMERGED_WEDGE.replace(r#""dp": 0.02"#, r#""dp": 0.01"#);
    assert_ne!(json, SUBMERGED_WEDGE, "the scene file sets dp 0.02");
    check(scene2(&json), &STOPS, "wedge");
}

#[test]
fn a_periodic_channel_resumes_bit_for_bit() {
    // The wraps' potential energy is solver state: the energy log after the resume must
    // continue from it (energy.csv is compared byte for byte).
    let json = r#"{
      "name": "channel", "dimension": 2, "gravity": [4.0, 0.0], "dp": 0.02,
      "domain": {"min": [-0.3, -0.1], "max": [1.3, 0.3]},
      "materials": {"fluid": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 1.0}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.32, 0.2]}}, "material": "fluid", "phase": "soil"}],
      "boundaries": [
        {"name": "bottom", "geometry": {"polyline": {"points": [[-0.3, 0.0], [1.3, 0.0]]}}},
        {"name": "top", "geometry": {"polyline": {"points": [[1.3, 0.2], [-0.3, 0.2]]}}}
      ],
      "end_time": 0.3, "output": {"interval": 0.05},
      "numerics": {"mpm": {"periodic": {"axis": 0, "min": 0.0, "max": 0.32}}}
    }"#;
    check(scene2(json), &[1, 200, 400], "channel");
}
