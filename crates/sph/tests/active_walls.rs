//! Issue 16 item 1: wall particles out of reach of the moving material are not stepped
//! (`numerics.sph.active_walls`, default on; `src/solver/active.rs`). Reference: the same
//! scene with the switch off, every wall particle stepped. Tolerance: none — the run folders
//! (series.csv, energy.csv, deposit.csv and every VTK snapshot, wall particles included) must
//! be equal byte for byte, since an inactive wall particle's list would have been empty and
//! every list keeps its order, and with the symplectic scheme the per-step loops that skip the
//! idle walls leave them the values the full loops give them. Over the solver's paths: a 2D
//! dam break in a tank (EOS water, symplectic, Adami; and on dynamic walls), a Mohr–Coulomb block on a friction slope (full stress, artificial
//! stress), a Bingham block sliding down a 3D heightfield (the terrain scenes' case), water at
//! rest in a 3D tank, a Drucker–Prager collapse with Verlet and dynamic walls (wall densities
//! by continuity), a periodic channel (images across the ends) and a saturated sand wedge
//! under water (multiphase). Each scene must also leave walls out (else the test is vacuous).

mod common;
use common::*;
use landslide_core::driver::{run, RunOptions};
use landslide_core::Solver;
use std::path::Path;

fn with_switch(json: &str, on: bool) -> String {
    let v: serde_json::Value = serde_json::from_str(json).expect("scene json");
    let mut v = v;
    let sph = &mut v["numerics"]["sph"];
    if sph.is_null() {
        *sph = serde_json::json!({});
    }
    sph["active_walls"] = serde_json::json!(on);
    v.to_string()
}

/// Run the scene with the switch on and off; the run folders must be equal, and some wall
/// particles must have been left out. Returns (wall particles, least active, mean active).
fn check<const D: usize>(json: &str, tag: &str) -> (usize, usize, f64) {
    let root = std::env::temp_dir().join(format!("sph-active-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let mut facts = None;
    for on in [true, false] {
        let scene = scene::<D>(&with_switch(json, on));
        let mut s = solver(&scene);
        let dir = root.join(if on { "on" } else { "off" });
        let opts = RunOptions {
            out_dir: dir,
            write_vtk: true,
        };
        run(&scene, &mut s, &opts, &mut |_| {}).unwrap_or_else(|e| panic!("{tag}: {e}"));
        if on {
            facts = Some((
                s.wall_particles(),
                s.report().facts["active_wall_particles"].clone(),
            ));
        }
    }
    compare_folders(&root.join("off"), &root.join("on"), tag);
    let (walls, f) = facts.expect("on run");
    let min = f["min"].as_u64().expect("min") as usize;
    let mean = f["mean_per_step"].as_f64().expect("mean");
    println!(
        "{tag}: {walls} wall particles, active min {min}, mean {mean:.1} a step: same run folder"
    );
    assert!(
        min < walls,
        "{tag}: every wall particle was active ({min} of {walls})"
    );
    let _ = std::fs::remove_dir_all(&root);
    (walls, min, mean)
}

/// Every file of the reference folder except summary.json (its machine fields and the
/// active counts differ by design) must exist in the other, byte for byte.
fn compare_folders(a: &Path, b: &Path, tag: &str) {
    let mut files = 0;
    let mut snapshots = 0;
    for entry in walk(a) {
        let rel = entry.strip_prefix(a).expect("inside");
        if rel == Path::new("summary.json") {
            continue;
        }
        let (x, y) = (
            std::fs::read(&entry).expect("read"),
            std::fs::read(b.join(rel)),
        );
        let y = y.unwrap_or_else(|_| panic!("{tag}: {} missing with the switch on", rel.display()));
        assert!(x == y, "{tag}: {} differs", rel.display());
        files += 1;
        snapshots += entry.extension().is_some_and(|e| e == "vtu") as usize;
    }
    assert!(
        files >= 3 && snapshots >= 2,
        "{tag}: only {files} files compared"
    );
}

fn walk(d: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(d).expect("dir") {
        let p = e.expect("entry").path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out.sort();
    out
}

#[test]
fn a_dam_break_in_a_tank_is_the_same() {
    let json = r#"{
      "name": "dam", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.02,
      "domain": {"min": [-0.2, -0.2], "max": [1.6, 0.8]},
      "materials": {"water": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.3, 0.4]}}, "material": "water", "phase": "water"}],
      "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0], "max": [1.4, 0.6], "open_top": true}}}],
      "end_time": 0.25, "output": {"interval": 0.05},
      "probes": {"tracked": [{"name": "toe", "initial_position": [0.3, 0.0]}]}
    }"#;
    check::<2>(json, "dam");
}

#[test]
fn a_dam_break_on_dynamic_walls_is_the_same() {
    // Dynamic boundaries with the symplectic scheme: idle walls keep their continuity density.
    let json = r#"{
      "name": "dam-dyn", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.02,
      "domain": {"min": [-0.2, -0.2], "max": [1.6, 0.8]},
      "materials": {"water": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.3, 0.4]}}, "material": "water", "phase": "water"}],
      "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0], "max": [1.4, 0.6], "open_top": true}}}],
      "end_time": 0.25, "output": {"interval": 0.05},
      "numerics": {"sph": {"boundary": "dynamic"}}
    }"#;
    check::<2>(json, "dam-dyn");
}

#[test]
fn a_block_on_a_friction_slope_is_the_same() {
    // incline-block-2d at dp 0.02: gravity tilted 30°, a Mohr–Coulomb block on a friction floor.
    let json = r#"{
      "name": "block", "dimension": 2, "gravity": [4.905, -8.49571], "dp": 0.02,
      "domain": {"min": [-0.1, -0.1], "max": [2.5, 0.5]},
      "materials": {"block": {"density": 2000.0, "rheology": {"law": "mohr_coulomb",
        "young_modulus": 1.0e7, "poisson_ratio": 0.3, "cohesion": 1.0e5, "friction_angle": 30.0}}},
      "bodies": [{"shape": {"box": {"min": [0.1, 0.0], "max": [0.3, 0.1]}}, "material": "block", "phase": "soil"}],
      "boundaries": [{"geometry": {"polyline": {"points": [[0.0, 0.0], [2.4, 0.0]]}},
                      "contact": {"friction": {"coefficient": 0.3}}}],
      "end_time": 0.15, "output": {"interval": 0.05}, "rest": {"enabled": false},
      "probes": {"direction": [1.0, 0.0], "tracked": [{"name": "c", "initial_position": [0.2, 0.05]}]}
    }"#;
    check::<2>(json, "block");
}

#[test]
fn a_bingham_block_on_a_3d_terrain_slope_is_the_same() {
    // A heightfield falling 0.5 m a metre along x (26.6°), no-slip; a Bingham block on it.
    let json = r#"{
      "name": "terrain", "dimension": 3, "gravity": [0.0, 0.0, -9.81], "dp": 0.05,
      "domain": {"min": [-0.2, -0.5, -1.2], "max": [2.2, 0.5, 0.6]},
      "materials": {"mud": {"density": 1800.0, "rheology": {"law": "bingham",
        "viscosity": 1.0, "yield_stress": 20.0, "regularisation": 100.0}}},
      "bodies": [{"shape": {"box": {"min": [0.1, -0.15, 0.0], "max": [0.4, 0.15, 0.15]}}, "material": "mud", "phase": "soil"}],
      "boundaries": [{"geometry": {"heightfield": {"origin": [-0.2, -0.5], "spacing": 0.6,
        "heights": [[0.1, -0.2, -0.5, -0.8, -1.1], [0.1, -0.2, -0.5, -0.8, -1.1]]}}}],
      "end_time": 0.08, "output": {"interval": 0.04}
    }"#;
    check::<3>(json, "terrain");
}

#[test]
fn water_at_rest_in_a_3d_tank_is_the_same() {
    let json = r#"{
      "name": "rest3", "dimension": 3, "gravity": [0.0, 0.0, -9.81], "dp": 0.04,
      "domain": {"min": [-0.2, -0.2, -0.2], "max": [0.6, 0.6, 1.0]},
      "materials": {"water": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0, 0.0], "max": [0.4, 0.4, 0.2]}}, "material": "water", "phase": "water"}],
      "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0, 0.0], "max": [0.4, 0.4, 0.8], "open_top": true}}}],
      "end_time": 0.05, "output": {"interval": 0.025}
    }"#;
    check::<3>(json, "rest3");
}

#[test]
fn a_verlet_collapse_on_dynamic_walls_is_the_same() {
    let json = r#"{
      "name": "collapse", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.01,
      "domain": {"min": [-0.1, -0.1], "max": [0.8, 0.4]},
      "materials": {"sand": {"density": 1800.0, "rheology": {"law": "drucker_prager",
        "young_modulus": 2.0e6, "poisson_ratio": 0.3, "cohesion": 0.0, "friction_angle": 30.0, "dilatancy_angle": 0.0}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.1, 0.2]}}, "material": "sand", "phase": "soil"}],
      "boundaries": [{"geometry": {"polyline": {"points": [[0.0, 0.3], [0.0, 0.0], [0.7, 0.0]]}},
                      "contact": {"friction": {"coefficient": 0.5}}}],
      "end_time": 0.08, "output": {"interval": 0.02},
      "numerics": {"sph": {"integrator": "verlet", "boundary": "dynamic", "reorder_interval": 3}}
    }"#;
    check::<2>(json, "collapse");
}

#[test]
fn a_periodic_channel_is_the_same() {
    let json = r#"{
      "name": "channel", "dimension": 2, "gravity": [4.0, 0.0], "dp": 0.02,
      "domain": {"min": [-0.3, -0.1], "max": [1.3, 0.7]},
      "materials": {"fluid": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 1.0}}},
      "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.3, 0.2]}}, "material": "fluid", "phase": "soil"}],
      "boundaries": [
        {"name": "bottom", "geometry": {"polyline": {"points": [[-0.3, 0.0], [1.3, 0.0]]}}},
        {"name": "top", "geometry": {"polyline": {"points": [[1.3, 0.6], [-0.3, 0.6]]}}}
      ],
      "end_time": 0.1, "output": {"interval": 0.05},
      "numerics": {"sph": {"hydrostatic_init": false, "periodic": {"axis": 0, "min": 0.0, "max": 0.3}}}
    }"#;
    check::<2>(json, "channel");
}

#[test]
fn a_submerged_soil_and_water_scene_is_the_same() {
    let json = r#"{
      "name": "wedge", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.02,
      "domain": {"min": [-0.05, -0.05], "max": [0.65, 0.8]},
      "materials": {
        "water": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 0.001}},
        "sand": {"density": 2000.0, "pore_water": {"porosity": 0.4, "hydraulic_conductivity": 1e-4},
                 "rheology": {"law": "mohr_coulomb", "young_modulus": 2e6, "poisson_ratio": 0.3,
                              "cohesion": 0.0, "friction_angle": 30.0}}
      },
      "bodies": [{"shape": {"triangle": {"vertices": [[0.0, 0.0], [0.2, 0.0], [0.0, 0.2]]}}, "material": "sand", "phase": "soil"}],
      "water": {"material": "water", "level": 0.25, "region": {"min": [0.0, 0.0], "max": [0.6, 0.35]}},
      "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0], "max": [0.6, 0.7], "open_top": true}}}],
      "end_time": 0.06, "output": {"interval": 0.02},
      "probes": {"materials": ["sand"], "gauges": [{"name": "g", "position": [0.3]}]}
    }"#;
    check::<2>(json, "wedge");
}
