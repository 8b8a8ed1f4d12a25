//! Which scenes run the soil–water terms, what SPH's store gives the wave probes, and the
//! SPH-specific checks of a water scene.
//!
//! * Every shipped case without saturated soil (dry or water-only) builds a plan with no
//!   multiphase stage and lists "soil–water terms (no saturated soil)" in the report's
//!   `skipped`; the water cases build the pore-pressure stage and the multiphase pass, and
//!   report one sound speed for every EOS phase.
//! * The store seen by the core's free-surface probe: at t = 0 every water bin of
//!   rzadkiewicz-2d reads η = 0 (still water filled to the level on the lattice; reference:
//!   `waves.rs`, η = top water centre + dp/2 − level, exact to round-off), so no wall particle
//!   (the tank walls reach 0.9 m above the water) and no sand particle is counted as water.
//! * Bad input: a pressure-dependent law without its friction angle is one line naming the
//!   JSON path; dynamic boundaries with saturated soil are refused at `numerics.sph.boundary`;
//!   saturated soil with no water and a water level above the domain (core's checks) too.

mod common;
use common::*;
use landslide_core::waves::FreeSurface;
use landslide_core::{parse_scene_str, seed_particles, Phase, SceneSource, Solver};
use landslide_sph::{Sph, Stage};

const CASES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../benchmarks/cases");

fn case(name: &str, dp: Option<f64>) -> String {
    let text = std::fs::read_to_string(format!("{CASES}/{name}.json")).expect("case file");
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    if let Some(dp) = dp {
        v["dp"] = serde_json::json!(dp);
    }
    v.to_string()
}

fn multiphase_stages(s: &[Stage]) -> usize {
    s.iter()
        .filter(|st| matches!(st, Stage::PorePressure | Stage::InteractMulti { .. }))
        .count()
}

const NOTE: &str = "soil–water terms (no saturated soil)";

#[test]
fn dry_and_water_only_cases_have_no_soil_water_stage() {
    for (name, dp) in [
        ("dam-break-2d", Some(0.04)),
        ("hydrostatic-2d", None),
        ("bingham-slump-2d", None),
        ("granular-collapse-2d", None),
        ("incline-block-2d", None),
        ("mediterranean-2d", None),
        ("aso-lab-2d", None),
    ] {
        let scene = scene::<2>(&case(name, dp));
        let s = solver(&scene);
        assert_eq!(multiphase_stages(s.stages()), 0, "{name}: {:?}", s.stages());
        let rep = s.report();
        assert!(
            rep.skipped.iter().any(|k| k == NOTE),
            "{name}: {:?}",
            rep.skipped
        );
        assert!(!rep.facts.contains_key("multiphase"), "{name}");
    }
}

#[test]
fn water_cases_run_the_soil_water_stages_with_one_sound_speed() {
    for (name, dp) in [
        ("rzadkiewicz-2d", 0.04),
        ("rzadkiewicz-coulomb-2d", 0.04),
        ("submerged-column-2d", 0.01),
    ] {
        let scene = scene::<2>(&case(name, Some(dp)));
        let s = solver(&scene);
        // A pore-pressure stage before each pressure stage and every pass in the multiphase
        // form: two of each with the symplectic integrator (submerged-column-2d), one of each
        // with Verlet (the rzadkiewicz cases ask for it).
        let passes = s
            .stages()
            .iter()
            .filter(|st| matches!(st, Stage::Pressure))
            .count();
        assert!(passes >= 1, "{name}: {:?}", s.stages());
        assert_eq!(
            multiphase_stages(s.stages()),
            2 * passes,
            "{name}: {:?}",
            s.stages()
        );
        let rep = s.report();
        assert!(!rep.skipped.iter().any(|k| k == NOTE), "{name}");
        let m = &rep.facts["multiphase"];
        let c = m["common_sound_speed_m_s"].as_f64().unwrap();
        for ph in m["phases"].as_array().unwrap() {
            if ph["law"] == "EOS (Tait)" {
                assert_eq!(ph["sound_speed_m_s"].as_f64().unwrap(), c, "{name}: {ph}");
            }
        }
        assert!(
            s.store().pore_pressure.is_some(),
            "{name}: pore pressure column"
        );
    }
}

#[test]
fn free_surface_probe_sees_the_sph_water_only() {
    let scene = scene::<2>(&case("rzadkiewicz-2d", Some(0.02)));
    let mut s = solver(&scene);
    let mut t = 0.0;
    advance(&mut s, &mut t, 0.002); // a few steps: the store is reordered by cell meanwhile
    let fs = FreeSurface::new(&scene, s.store())
        .expect("probe")
        .expect("the case asks for profiles");
    let profile = fs.profile(s.store());
    let water_bins: Vec<f64> = profile.iter().flatten().copied().collect();
    assert!(
        water_bins.len() > 150,
        "{} bins with water",
        water_bins.len()
    );
    let worst = water_bins.iter().fold(0.0f64, |a, e| a.max(e.abs()));
    // After 2 ms the surface has moved by far less than a spacing (1e-3 dp as the bound).
    assert!(worst < 1e-3 * scene.dp, "largest |η| {worst} m");
    let st = s.store();
    let walls = (0..st.len())
        .filter(|&i| st.phase[i] == Phase::Boundary)
        .count();
    assert_eq!(walls, s.wall_particles());
}

fn scene_error(json: &str) -> String {
    let src = SceneSource::new("bad.json", ".");
    match parse_scene_str(json, &src).and_then(|f| f.validate::<2>(&src)) {
        Ok(scene) => {
            let store = seed_particles(&scene).expect("seed");
            match Sph::new(&scene, store) {
                Ok(_) => panic!("expected an error"),
                Err(e) => e.to_string(),
            }
        }
        Err(e) => e.to_string(),
    }
}

#[test]
fn pressure_dependent_law_without_friction_angle_is_one_line_with_its_path() {
    let mut v: serde_json::Value =
        serde_json::from_str(&case("rzadkiewicz-coulomb-2d", Some(0.04))).unwrap();
    v["materials"]["sand"]["rheology"]
        .as_object_mut()
        .unwrap()
        .remove("friction_angle");
    let msg = scene_error(&v.to_string());
    println!("{msg}");
    assert_eq!(msg.lines().count(), 1, "{msg}");
    assert!(
        msg.starts_with("bad.json: materials.sand.rheology"),
        "{msg}"
    );
    assert!(msg.contains("friction_angle"), "{msg}");
}

#[test]
fn dynamic_boundaries_are_refused_with_saturated_soil() {
    let mut v: serde_json::Value =
        serde_json::from_str(&case("rzadkiewicz-2d", Some(0.04))).unwrap();
    v["numerics"] = serde_json::json!({"sph": {"boundary": "dynamic"}});
    let msg = scene_error(&v.to_string());
    println!("{msg}");
    assert_eq!(msg.lines().count(), 1, "{msg}");
    assert!(
        msg.starts_with("bad.json: numerics.sph.boundary: "),
        "{msg}"
    );
}

/// Core's validation of a water scene, as SPH meets it: saturated soil with no water in the
/// scene and a still-water level above the domain are one line naming the JSON path (the
/// messages are core's, `crates/core/src/validate/{materials,water}.rs`).
#[test]
fn saturated_soil_without_water_and_a_level_above_the_domain_are_one_line_errors() {
    let base: serde_json::Value =
        serde_json::from_str(&case("rzadkiewicz-coulomb-2d", Some(0.04))).unwrap();
    let mut no_water = base.clone();
    no_water.as_object_mut().unwrap().remove("water");
    no_water["probes"]
        .as_object_mut()
        .unwrap()
        .remove("free_surface");
    let mut high = base;
    high["water"]["level"] = serde_json::json!(3.0); // the domain ends at y = 2.6
    for (v, path) in [
        (no_water, "bad.json: materials.sand.pore_water: "),
        (high, "bad.json: water.level: "),
    ] {
        let msg = scene_error(&v.to_string());
        println!("{msg}");
        assert_eq!(msg.lines().count(), 1, "{msg}");
        assert!(msg.starts_with(path), "{msg}");
    }
}
