//! Scene parsing, validation and seeding. Every bad-scene case of issue 3 must give its one-line
//! error `file: json.path: message` with the right path; good scenes must seed exactly the
//! lattice counts computed by hand in the comments.

use landslide_core::scene::SceneError;
use landslide_core::seed::{count_particles, seed_particles, WATER_WALL_CLEARANCE};
use landslide_core::validate::{
    load_scene, load_scene_str, parse_scene_str, read_scene_file, AnyScene, SceneSource,
};
use landslide_core::Phase;
use serde_json::{json, Value};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The example format: the 2D dam break of issue 3 (DualSPHysics geometry: a 1 m × 2 m water
/// column at the left wall of a 4 m wide tank).
const DAM_BREAK: &str = r#"{
  "name": "dam-break-2d",
  "dimension": 2,
  "gravity": [0, -9.81],
  "dp": 0.01,
  "domain": {"min": [-0.1, -0.1], "max": [4.1, 3.0]},
  "materials": {"water": {"density": 1000, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
  "bodies": [{"shape": {"box": {"min": [0, 0], "max": [1, 2]}}, "material": "water", "phase": "water"}],
  "boundaries": [{"geometry": {"container": {"min": [0, 0], "max": [4, 3], "open_top": true}}}],
  "end_time": 1.0
}"#;

fn src() -> SceneSource {
    SceneSource::new("scene.json", std::env::temp_dir())
}

fn dam() -> Value {
    serde_json::from_str(DAM_BREAK).unwrap()
}

/// Validate a JSON value; return the error (the case must fail).
fn fails(v: &Value) -> SceneError {
    let text = serde_json::to_string_pretty(v).unwrap();
    match load_scene_str(&text, &src()) {
        Ok(_) => panic!("scene unexpectedly valid"),
        Err(e) => {
            assert!(!e.to_string().contains('\n'), "error is not one line: {e}");
            e
        }
    }
}

fn temp_path(name: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let k = N.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!("landslide-scene-{}-{k}-{name}", std::process::id()))
}

#[test]
fn dam_break_seeds_20000_water_particles() {
    let AnyScene::Two(scene) = load_scene_str(DAM_BREAK, &src()).unwrap() else {
        panic!("2D")
    };
    let store = seed_particles(&scene).unwrap();
    // 1 m × 2 m at dp 0.01 → 100 × 200 lattice points (none inside the tank walls: the
    // nearest are at φ = dp/2).
    assert_eq!(store.len(), 20_000);
    // mass = ρ0·dp² = 1000 × 1e-4 kg (per metre of depth), volume dp².
    assert!((store.mass[0] - 0.1).abs() < 1e-12);
    assert!((store.volume[0] - 1e-4).abs() < 1e-16);
    assert_eq!(store.phase[0], Phase::Water);
    assert_eq!(store.id, (0..20_000u32).collect::<Vec<_>>());
    assert!(store.stress.is_none() && store.plastic_state.is_none());
    // Deterministic: a second seeding is identical.
    let again = seed_particles(&scene).unwrap();
    assert_eq!(again.position, store.position);
}

#[test]
fn unknown_field_is_reported_at_its_path() {
    let mut v = dam();
    v["bodies"][0]["colour"] = json!("red");
    let e = fails(&v);
    assert_eq!(e.file, "scene.json");
    assert!(e.path.starts_with("bodies[0]"), "{e}");
    assert!(e.message.contains("unknown field `colour`"), "{e}");
    // An unknown top-level key too.
    let mut v = dam();
    v["gravity_m_s2"] = json!([0, -9.81]);
    assert!(fails(&v).message.contains("unknown field `gravity_m_s2`"));
}

#[test]
fn wrong_type_names_the_path_and_expectation() {
    let mut v = dam();
    v["bodies"][0]["shape"] = json!({"sphere": {"radius": 1}});
    let e = fails(&v);
    assert_eq!(e.path, "bodies[0].shape", "{e}");
    assert!(e.message.contains("unknown variant `sphere`"), "{e}");
    let mut v = dam();
    v["dp"] = json!("fine");
    assert_eq!(fails(&v).path, "dp");
}

#[test]
fn unknown_material_lists_the_known_ones() {
    let mut v = dam();
    v["materials"]["clay"] =
        json!({"density": 1800, "rheology": {"law": "newtonian", "viscosity": 10}});
    v["bodies"] = json!([
        {"shape": {"box": {"min": [0, 0], "max": [1, 1]}}, "material": "water", "phase": "water"},
        {"shape": {"box": {"min": [2, 0], "max": [3, 1]}}, "material": "sand"}
    ]);
    let e = fails(&v);
    assert_eq!(
        e.to_string(),
        "scene.json: bodies[1].material: no material named \"sand\" (known: clay, water)"
    );
}

#[test]
fn negative_density_and_bad_law_parameters() {
    let mut v = dam();
    v["materials"]["sand"] =
        json!({"density": -1900, "rheology": {"law": "newtonian", "viscosity": 1}});
    assert_eq!(
        fails(&v).to_string(),
        "scene.json: materials.sand.density: must be > 0, got -1900"
    );
    let mut v = dam();
    v["materials"]["water"]["rheology"]["viscosity"] = json!(-1.0);
    assert_eq!(fails(&v).path, "materials.water.rheology.viscosity");
}

#[test]
fn body_outside_the_domain() {
    let mut v = dam();
    v["bodies"][0]["shape"] = json!({"box": {"min": [3.5, 0], "max": [4.5, 1]}});
    let e = fails(&v);
    assert_eq!(e.path, "bodies[0].shape");
    assert!(e.message.contains("lie outside the domain"), "{e}");
}

#[test]
fn empty_bodies() {
    // Smaller than the spacing: no lattice point at all.
    let mut v = dam();
    v["bodies"][0]["shape"] = json!({"box": {"min": [0.011, 0.011], "max": [0.014, 0.014]}});
    let e = fails(&v);
    assert_eq!(e.path, "bodies[0].shape");
    assert!(e.message.contains("contains no lattice point"), "{e}");
    // Entirely inside a wall (below the tank floor): seeds nothing.
    let mut v = dam();
    v["bodies"][0]["shape"] = json!({"box": {"min": [1, -0.09], "max": [2, -0.01]}});
    let e = fails(&v);
    assert_eq!(e.path, "bodies[0].shape");
    assert!(e.message.contains("seeds no particles"), "{e}");
    // Fully covered by an earlier body.
    let mut v = dam();
    let b = v["bodies"][0].clone();
    v["bodies"] = json!([b.clone(), b]);
    assert_eq!(fails(&v).path, "bodies[1].shape");
}

#[test]
fn wrong_vector_lengths_and_dimension() {
    let mut v = dam();
    v["gravity"] = json!([0, 0, -9.81]);
    assert_eq!(
        fails(&v).to_string(),
        "scene.json: gravity: expected 2 components (the scene is 2D), got 3"
    );
    let mut v = dam();
    v["bodies"][0]["shape"]["box"]["min"] = json!([0, 0, 0]);
    assert_eq!(fails(&v).path, "bodies[0].shape.box.min");
    let mut v = dam();
    v["bodies"][0]["velocity"] = json!([1]);
    assert_eq!(fails(&v).path, "bodies[0].velocity");
    let mut v = dam();
    v["dimension"] = json!(4);
    assert_eq!(
        fails(&v).to_string(),
        "scene.json: dimension: must be 2 or 3, got 4"
    );
    // A polyline in 3D / a heightfield in 2D are rejected at the geometry.
    let mut v = dam();
    v["boundaries"] = json!([{"geometry": {"heightfield": {"origin": [0, 0], "spacing": 1, "heights": [[0, 0], [0, 0]]}}}]);
    assert_eq!(fails(&v).path, "boundaries[0].geometry.heightfield");
}

#[test]
fn other_scalar_checks() {
    for (key, value, path) in [
        ("dp", json!(0), "dp"),
        ("end_time", json!(-1), "end_time"),
        ("output", json!({"interval": 0}), "output.interval"),
        ("domain", json!({"min": [0, 0], "max": [4, -1]}), "domain"),
    ] {
        let mut v = dam();
        v[key] = value;
        assert_eq!(fails(&v).path, path);
    }
    let mut v = dam();
    v["boundaries"][0]["contact"] = json!({"friction": {"coefficient": -0.1}});
    assert_eq!(fails(&v).path, "boundaries[0].contact.friction.coefficient");
    let mut v = dam();
    v["probes"] = json!({"tracked": [
        {"name": "a", "initial_position": [0.5, 0.5]},
        {"name": "a", "initial_position": [0.5, 1.5]}
    ]});
    assert_eq!(fails(&v).path, "probes.tracked[1].name");
    let mut v = dam();
    v["probes"] = json!({"gauges": [{"name": "g", "position": [1.0, 2.0]}]});
    assert_eq!(fails(&v).path, "probes.gauges[0].position");
    let mut v = dam();
    v["boundaries"] = json!([{"geometry": {"polyline": {"points": [[0, 0]]}}}]);
    assert_eq!(fails(&v).path, "boundaries[0].geometry.polyline.points");
}

#[test]
fn unreadable_file_has_empty_path() {
    let p = temp_path("missing.json");
    let e = read_scene_file(&p).unwrap_err();
    assert_eq!(e.path, "");
    assert!(e.message.contains("cannot read"), "{e}");
    assert_eq!(e.file, p.display().to_string());
}

/// A 3D scene on an asc terrain written next to the scene file.
fn terrain_scene(asc_name: &str) -> Value {
    json!({
        "name": "slope-3d",
        "dimension": 3,
        "gravity": [0, 0, -9.81],
        "dp": 0.25,
        "domain": {"min": [0, 0, -1], "max": [4, 4, 6]},
        "materials": {"soil": {"density": 1975, "rheology": {"law": "newtonian", "viscosity": 100}}},
        "bodies": [{
            "shape": {"heightfield_layer": {"depth": 0.5, "footprint": [[1, 1], [3, 1], [3, 3], [1, 3]]}},
            "material": "soil"
        }],
        "boundaries": [{"geometry": {"asc": {"path": asc_name}}, "contact": {"friction": {"coefficient": 0.3}}}],
        "end_time": 5.0
    })
}

fn write_scene_with_asc(asc_text: &str) -> PathBuf {
    let asc = temp_path("terrain.asc");
    std::fs::write(&asc, asc_text).unwrap();
    let scene = temp_path("scene.json");
    let name = asc.file_name().unwrap().to_str().unwrap().to_string();
    std::fs::write(
        &scene,
        serde_json::to_string(&terrain_scene(&name)).unwrap(),
    )
    .unwrap();
    scene
}

#[test]
fn asc_terrain_good_truncated_and_non_numeric() {
    // A plane z = 0.5·x on a 5 × 5 grid of 1 m cells, cell centres from (0, 0) to (4, 4)
    // (xllcorner −0.5). Rows are north → south but the plane does not depend on y.
    let good = "ncols 5\nnrows 5\nxllcorner -0.5\nyllcorner -0.5\ncellsize 1\nNODATA_value -9999\n\
                0 0.5 1 1.5 2\n0 0.5 1 1.5 2\n0 0.5 1 1.5 2\n0 0.5 1 1.5 2\n0 0.5 1 1.5 2\n";
    let path = write_scene_with_asc(good);
    let AnyScene::Three(scene) = load_scene(&path).unwrap() else {
        panic!("3D")
    };
    let store = seed_particles(&scene).unwrap();
    // Footprint [1, 3]² on the lattice (k + 1/2)·0.25: 8 × 8 columns; a 0.5 m layer ON the
    // terrain (terrain ≤ z < terrain + 0.5) holds exactly 2 lattice points per column
    // (a half-open interval of length 2·dp).
    assert_eq!(store.len(), 128);
    assert!(store.position.iter().all(|p| {
        let h = 0.5 * p[0];
        p[2] >= h && p[2] < h + 0.5
    }));
    assert!((store.mass[0] - 1975.0 * 0.25f64.powi(3)).abs() < 1e-9);

    let truncated =
        "ncols 5\nnrows 5\nxllcorner -0.5\nyllcorner -0.5\ncellsize 1\n0 0.5 1 1.5 2\n0 0.5 1\n";
    let e = load_scene(&write_scene_with_asc(truncated)).unwrap_err();
    assert_eq!(e.path, "boundaries[0].geometry.asc.path");
    assert!(
        e.message.contains("line 7: file ends after 8 of 25 values"),
        "{e}"
    );
    assert!(!e.to_string().contains('\n'));

    let non_numeric = "ncols 5\nnrows 5\nxllcorner -0.5\nyllcorner -0.5\ncellsize 1\n\
                       0 0.5 1 1.5 2\n0 0.5 one 1.5 2\n0 0.5 1 1.5 2\n0 0.5 1 1.5 2\n0 0.5 1 1.5 2\n";
    let e = load_scene(&write_scene_with_asc(non_numeric)).unwrap_err();
    assert_eq!(e.path, "boundaries[0].geometry.asc.path");
    assert!(e.message.contains("line 7: 'one' is not a number"), "{e}");

    let nodata = good.replace(
        "0 0.5 1 1.5 2\n0 0.5 1 1.5 2\n0 0.5 1",
        "0 0.5 1 1.5 2\n0 0.5 1 1.5 2\n0 -9999 1",
    );
    let e = load_scene(&write_scene_with_asc(&nodata)).unwrap_err();
    assert!(e.message.contains("line 9: NODATA value -9999"), "{e}");

    // Missing asc file.
    let mut v = terrain_scene("does-not-exist.asc");
    v["name"] = json!("x");
    let e = load_scene_str(&v.to_string(), &src()).unwrap_err();
    assert_eq!(e.path, "boundaries[0].geometry.asc.path");
}

#[test]
fn water_fill_avoids_bodies_and_keeps_clear_of_walls() {
    // 2D tank [0, 1] × [0, 1] (open top), a soil box in the lower left corner and water up to
    // 0.5 m everywhere, on a 45° polyline floor in the right half... kept simple: a ramp from
    // (0.5, 0) to (1, 0.5) (material above-left) inside the tank.
    let v = json!({
        "name": "fill",
        "dimension": 2,
        "gravity": [0, -9.81],
        "dp": 0.05,
        "domain": {"min": [-0.2, -0.2], "max": [1.2, 1.2]},
        "materials": {
            "soil": {"density": 1800, "rheology": {"law": "newtonian", "viscosity": 1}},
            "water": {"density": 1000, "rheology": {"law": "newtonian", "viscosity": 0.001}}
        },
        "bodies": [{"shape": {"box": {"min": [0, 0], "max": [0.2, 0.2]}}, "material": "soil", "velocity": [0.5, 0]}],
        "water": {"material": "water", "level": 0.5, "region": {"min": [0, 0], "max": [1, 1]}},
        "boundaries": [
            {"geometry": {"container": {"min": [0, 0], "max": [1, 1], "open_top": true}}},
            {"geometry": {"polyline": {"points": [[0.5, 0], [1, 0.5]]}}}
        ],
        "end_time": 1
    });
    let AnyScene::Two(scene) = load_scene_str(&v.to_string(), &src()).unwrap() else {
        panic!()
    };
    let store = seed_particles(&scene).unwrap();
    let counts = count_particles(&scene).unwrap();
    assert_eq!(counts.total(), store.len());
    // Soil box 0.2 × 0.2 at dp 0.05: 4 × 4 points, material index 0 (alphabetical: soil, water).
    assert_eq!(counts.bodies, vec![16]);
    assert!((0..16).all(|i| store.material[i] == 0 && store.phase[i] == Phase::Soil));
    assert_eq!(store.velocity[0][0], 0.5);
    let water: Vec<usize> = (0..store.len())
        .filter(|&i| store.phase[i] == Phase::Water)
        .collect();
    assert_eq!(water.len(), counts.water);
    for &i in &water {
        let p = store.position[i];
        assert_eq!(store.material[i], 1);
        assert!(p[1] < 0.5);
        // Not on a soil point, and at least dp/2 from both walls.
        assert!(!(p[0] < 0.2 && p[1] < 0.2));
        for b in &scene.boundaries {
            assert!(b.signed_distance(&p) >= (WATER_WALL_CLEARANCE - 1e-6) * 0.05);
        }
    }
    // Hand count: lattice columns x = 0.025 + 0.05 k (k = 0..19), rows y < 0.5 (10 rows);
    // left of the ramp foot (x < 0.5) all 10 rows except the 4 × 4 soil block; right of it only
    // rows whose distance to the line y = x − 0.5 is ≥ 0.025, i.e. y − x + 0.5 ≥ 0.025·√2.
    let mut expected = 0;
    for k in 0..20 {
        let x = 0.025 + 0.05 * k as f64;
        for r in 0..10 {
            let y = 0.025 + 0.05 * r as f64;
            let soil = x < 0.2 && y < 0.2;
            let clear = x <= 0.5 || (y - x + 0.5) / 2f64.sqrt() >= 0.025 - 1e-12;
            if !soil && clear {
                expected += 1;
            }
        }
    }
    assert_eq!(counts.water, expected);
}

#[test]
fn parse_only_keeps_defaults() {
    let f = parse_scene_str(DAM_BREAK, &src()).unwrap();
    assert_eq!(f.output.interval, 0.1);
    assert!(f.rest.enabled);
    assert!(f.water.is_none());
}

/// Every numeric leaf of a JSON value, as a JSON pointer.
fn numeric_leaves(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Number(_) => out.push(at),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| numeric_leaves(x, format!("{at}/{i}"), out)),
        Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| numeric_leaves(x, format!("{at}/{k}"), out)),
        _ => {}
    }
}

#[test]
fn hostile_inputs_never_panic() {
    // Every prefix of the example scene is rejected with a one-line error (never a panic).
    for end in 0..DAM_BREAK.len() - 1 {
        if DAM_BREAK.is_char_boundary(end) {
            let e = load_scene_str(&DAM_BREAK[..end], &src()).unwrap_err();
            assert!(!e.to_string().contains('\n'));
        }
    }
    // Every number replaced by 0, −1, ±1e300 or 0.37: Ok or a one-line error, never a panic or
    // a runaway allocation (coarse dp so that valid variants seed quickly).
    let mut base = dam();
    base["dp"] = json!(0.05);
    let mut leaves = Vec::new();
    numeric_leaves(&base, String::new(), &mut leaves);
    assert!(leaves.len() > 15);
    for leaf in &leaves {
        for value in [
            json!(0),
            json!(-1),
            json!(1e300),
            json!(-1e300),
            json!(0.37),
        ] {
            let mut v = base.clone();
            *v.pointer_mut(leaf).unwrap() = value;
            if let Err(e) = load_scene_str(&v.to_string(), &src()) {
                assert!(!e.to_string().contains('\n'), "{e}");
                assert!(!e.message.is_empty());
            }
        }
    }
    // A typo'd huge body is a clear error about its size or the domain.
    let mut v = dam();
    v["domain"]["max"] = json!([1e6, 1e6]);
    v["bodies"][0]["shape"]["box"]["max"] = json!([1e6, 1e6]);
    let e = fails(&v);
    assert_eq!(e.path, "bodies[0].shape");
    assert!(e.message.contains("lattice points at dp"), "{e}");
}

#[test]
fn bodies_skip_walls_and_earlier_bodies() {
    // Box [0, 1]² at dp 0.1 (10 × 10 lattice points) cut by a floor polyline at y = 0.5
    // (material above): the 5 rows below are inside the wall → 50 points. A second box
    // [0.5, 1.5] × [0.5, 1] overlaps the first on x ∈ {0.55..0.95}, y ∈ {0.55..0.95}: 5 × 5 of
    // its 10 × 5 points are taken → 25 points.
    let v = json!({
        "name": "cut", "dimension": 2, "gravity": [0, -9.81], "dp": 0.1,
        "domain": {"min": [-1, -1], "max": [2, 2]},
        "materials": {"soil": {"density": 2000, "rheology": {"law": "newtonian", "viscosity": 1}}},
        "bodies": [
            {"shape": {"box": {"min": [0, 0], "max": [1, 1]}}, "material": "soil"},
            {"shape": {"box": {"min": [0.5, 0.5], "max": [1.5, 1]}}, "material": "soil", "velocity": [0, -1]}
        ],
        "boundaries": [{"geometry": {"polyline": {"points": [[-1, 0.5], [2, 0.5]]}}}],
        "end_time": 1
    });
    let AnyScene::Two(scene) = load_scene_str(&v.to_string(), &src()).unwrap() else {
        panic!()
    };
    assert_eq!(count_particles(&scene).unwrap().bodies, vec![50, 25]);
    let store = seed_particles(&scene).unwrap();
    assert!(store.position.iter().all(|p| p[1] > 0.5));
    assert!((50..75).all(|i| store.velocity[i][1] == -1.0));
    assert_eq!(store.id[74], 74);
}

/// Issue 12's error messages: a BOM is accepted, text after the object is refused, top-level
/// errors say "(top level)", an enum given a number lists its values, a huge number prints in
/// compact notation, a huge gravity is refused as such.
#[test]
fn first_hour_error_messages() {
    // A UTF-8 byte-order mark (written by some Windows editors) is accepted.
    let with_bom = format!("\u{feff}{DAM_BREAK}");
    assert!(load_scene_str(&with_bom, &src()).is_ok());
    // Two scenes pasted one after the other: refused, not silently the first.
    let e = parse_scene_str(&format!("{DAM_BREAK}\n{DAM_BREAK}"), &src()).unwrap_err();
    assert_eq!(e.path, "");
    assert!(
        e.to_string()
            .starts_with("scene.json: (top level): text after the scene's closing brace"),
        "{e}"
    );
    // A missing top-level field.
    let mut v = dam();
    v.as_object_mut().unwrap().remove("name");
    let e = parse_scene_str(&v.to_string(), &src()).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("scene.json: (top level): missing field `name`"),
        "{e}"
    );
    // `phase: 1`: serde_json alone says "expected value".
    let mut v = dam();
    v["bodies"][0]["phase"] = json!(1);
    let e = parse_scene_str(&v.to_string(), &src()).unwrap_err();
    assert_eq!(e.path, "bodies[0].phase");
    assert_eq!(
        e.message,
        "got 1, expected one of `soil`, `water`, `boundary`, `rigid`"
    );
    // The same for a boundary contact given an array.
    let mut v = dam();
    v["boundaries"][0]["contact"] = json!([1, 2]);
    let e = parse_scene_str(&v.to_string(), &src()).unwrap_err();
    assert!(
        e.message
            .contains("expected one of `no_slip`, `free_slip`, `friction`"),
        "{e}"
    );
    // Huge numbers in compact notation, not 309 digits.
    let mut v = dam();
    v["dp"] = json!(-1e308);
    assert_eq!(fails(&v).message, "must be > 0, got -1e308");
    let mut v = dam();
    v["materials"]["water"]["rheology"]["viscosity"] = json!(-2.5e-12);
    assert!(fails(&v).message.ends_with("got -2.5e-12"), "{}", fails(&v));
    // Gravity beyond any physical value (1000 g) is named as such.
    for g in [json!([0.0, 1e308]), json!([2e4, 0.0]), json!([0.0, -1e5])] {
        let mut v = dam();
        v["gravity"] = g;
        let e = fails(&v);
        assert_eq!(e.path, "gravity");
        assert!(e.message.contains("beyond any physical gravity"), "{e}");
    }
    // A 3-vector in a 2D scene names the scene's dimension.
    let mut v = dam();
    v["gravity"] = json!([0.0, -9.81, 0.0]);
    assert_eq!(
        fails(&v).message,
        "expected 2 components (the scene is 2D), got 3"
    );
}

/// Water: a saturated soil needs water and a sane porosity and conductivity; the still-water
/// level lies inside the domain; free-surface profiles need a level.
#[test]
fn water_and_saturated_soil_are_checked() {
    let submerged = || {
        let mut v = dam();
        v["materials"]["sand"] = json!({
            "density": 1950.0,
            "pore_water": { "porosity": 0.42, "hydraulic_conductivity": 1e-3 },
            "rheology": { "law": "newtonian", "viscosity": 1.0 }
        });
        v["bodies"][0]["material"] = json!("sand");
        v["bodies"][0]["phase"] = json!("soil");
        v["bodies"][0]["shape"] = json!({ "box": { "min": [0, 0], "max": [1, 0.5] } });
        v["water"] = json!({ "material": "water", "level": 1.5,
                             "region": { "min": [0, 0], "max": [4, 2] } });
        v
    };
    let AnyScene::Two(scene) = load_scene_str(&submerged().to_string(), &src()).unwrap() else {
        panic!("2D")
    };
    let pw = scene
        .pore_water(scene.material_index("sand").unwrap())
        .unwrap();
    // ρ_s = (1950 − 0.42·1000)/0.58 = 2637.93…, ρ′ = 950 (exact arithmetic, 1e-9).
    assert!((pw.solid_density - 1530.0 / 0.58).abs() < 1e-9);
    assert!((pw.buoyant_density - 950.0).abs() < 1e-9);
    assert_eq!(scene.still_water_level(), Some(1.5));
    assert!(scene.has_saturated_soil() && scene.has_water());

    for (n, path) in [(0.0, "porosity"), (1.0, "porosity"), (f64::NAN, "porosity")] {
        let mut v = submerged();
        v["materials"]["sand"]["pore_water"]["porosity"] = json!(n);
        if n.is_nan() {
            v["materials"]["sand"]["pore_water"]["porosity"] = json!(-0.1);
        }
        assert_eq!(fails(&v).path, format!("materials.sand.pore_water.{path}"));
    }
    let mut v = submerged();
    v["materials"]["sand"]["pore_water"]["hydraulic_conductivity"] = json!(0.0);
    assert_eq!(
        fails(&v).path,
        "materials.sand.pore_water.hydraulic_conductivity"
    );
    // No water at all: the soil cannot be saturated.
    let mut v = submerged();
    v.as_object_mut().unwrap().remove("water");
    let e = fails(&v);
    assert_eq!(e.path, "materials.sand.pore_water");
    assert!(e.message.contains("needs water in the scene"), "{e}");
    // Lighter than water.
    let mut v = submerged();
    v["materials"]["sand"]["density"] = json!(900.0);
    assert_eq!(fails(&v).path, "materials.sand.density");
    // A level above the domain.
    let mut v = submerged();
    v["water"]["level"] = json!(3.5);
    let e = fails(&v);
    assert_eq!(e.path, "water.level");
    assert!(e.message.contains("inside the domain"), "{e}");
    // Profiles without a still-water level.
    let mut v = dam();
    v["probes"] = json!({ "free_surface": { "times": [0.5] } });
    assert_eq!(fails(&v).path, "probes.free_surface");
    let mut v = submerged();
    v["probes"] = json!({ "free_surface": { "times": [0.5], "x_range": [2.0, 1.0] } });
    assert_eq!(fails(&v).path, "probes.free_surface.x_range");
}

#[test]
fn bad_sleep_bounds_name_their_path() {
    // numerics.sleep: a non-positive speed bound, a negative hold time, an unknown field, and
    // sleeping on with neither its own bound nor a positive rest bound.
    let mut v = dam();
    v["numerics"] = json!({"sleep": {"enabled": true, "speed_m_s": 0.0}});
    assert_eq!(
        fails(&v).to_string(),
        "scene.json: numerics.sleep.speed_m_s: must be > 0, got 0"
    );
    let mut v = dam();
    v["numerics"] = json!({"sleep": {"enabled": true, "hold_time_s": -1.0}});
    assert_eq!(fails(&v).path, "numerics.sleep.hold_time_s");
    let mut v = dam();
    v["numerics"] = json!({"sleep": {"enabled": true, "speedy": 1.0}});
    assert!(fails(&v).to_string().contains("speedy"));
    let mut v = dam();
    v["rest"] = json!({"speed_m_s": 0.0});
    v["numerics"] = json!({"sleep": {"enabled": true}});
    assert_eq!(fails(&v).path, "numerics.sleep.speed_m_s");
    // The defaults: the scene's rest bounds.
    let mut v = dam();
    v["rest"] = json!({"speed_m_s": 0.02, "hold_time_s": 2.0, "min_time_s": 1.0});
    v["numerics"] = json!({"sleep": {"enabled": true}});
    let text = serde_json::to_string(&v).unwrap();
    let AnyScene::Two(scene) = load_scene_str(&text, &src()).unwrap() else {
        panic!("2D")
    };
    let b = landslide_core::sleep::SleepBounds::of(&scene).expect("on");
    assert_eq!((b.speed_m_s, b.hold_time_s, b.min_time_s), (0.02, 2.0, 1.0));
}
