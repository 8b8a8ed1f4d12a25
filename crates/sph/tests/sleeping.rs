//! Issue 16 item 2: sleeping particles (`numerics.sleep`, `landslide_core::sleep`,
//! `src/solver/sleeping.rs`). References and tolerances, fixed before the runs:
//! * off is off: without `numerics.sleep` (or with it disabled) no `Sleep` stage, no
//!   `sleep_clock` column, no `sleeping_particles` column in series.csv;
//! * still water (2D and 3D, two depths and spacings) with sleeping on: every water particle is
//!   asleep after min_time + hold + the margin of one sleep check, and from then on positions
//!   do not move at all (bit for bit) and no pressure changes;
//! * a block released on a slope steeper than its wall friction (θ 35° and 45°, μ 0.3)
//!   accelerates from the first steps, never sleeps, and its particles' positions are bit for
//!   bit those of the run with sleeping off (a scene where nothing sleeps is not changed);
//! * waking: a water column dropped onto a pool, a third or more of it asleep before the impact,
//!   wakes the pool (the pool's particles under the impact are awake after it) and the pool's kinetic energy after the
//!   impact is within 10 % of the run with sleeping off (the frozen particles act as walls
//!   until the wake reaches them, at least 2h a step, ten times the sound's c·dt = 0.2 h);
//! * a checkpointed run with sleeping on resumes bit for bit (`driver::check_resume`).

mod common;
use common::*;
use landslide_core::driver::check_resume;
use landslide_core::{Phase, Solver};

fn with_sleep(json: &str, sleep: serde_json::Value) -> String {
    let mut v: serde_json::Value = serde_json::from_str(json).expect("scene json");
    v["numerics"]["sleep"] = sleep;
    v.to_string()
}

fn tank<const D: usize>(depth: f64, dp: f64) -> String {
    let (gravity, lo, hi, tank_max, body_max) = if D == 2 {
        (
            "[0.0, -9.81]".to_string(),
            "[-0.2, -0.2]".to_string(),
            "[0.8, 1.0]".to_string(),
            "[0.6, 0.8]".to_string(),
            format!("[0.6, {depth}]"),
        )
    } else {
        (
            "[0.0, 0.0, -9.81]".to_string(),
            "[-0.2, -0.2, -0.2]".to_string(),
            "[0.6, 0.6, 1.0]".to_string(),
            "[0.4, 0.4, 0.8]".to_string(),
            format!("[0.4, 0.4, {depth}]"),
        )
    };
    let zero = if D == 2 {
        "[0.0, 0.0]"
    } else {
        "[0.0, 0.0, 0.0]"
    };
    format!(
        r#"{{
      "name": "pool", "dimension": {D}, "gravity": {gravity}, "dp": {dp},
      "domain": {{"min": {lo}, "max": {hi}}},
      "materials": {{"water": {{"density": 1000.0, "rheology": {{"law": "newtonian", "viscosity": 0.001}}}}}},
      "bodies": [{{"shape": {{"box": {{"min": {zero}, "max": {body_max}}}}}, "material": "water", "phase": "water"}}],
      "boundaries": [{{"geometry": {{"container": {{"min": {zero}, "max": {tank_max}, "open_top": true}}}}}}],
      "end_time": 0.6, "output": {{"interval": 0.1}}, "rest": {{"enabled": false}}
    }}"#
    )
}

#[test]
fn off_is_off() {
    let json = tank::<2>(0.2, 0.02);
    for j in [
        json.clone(),
        with_sleep(&json, serde_json::json!({"enabled": false})),
    ] {
        let s = solver::<2>(&scene::<2>(&j));
        let rep = s.report();
        assert!(!rep.stages.iter().any(|n| n.contains("sleep")));
        assert!(rep.skipped.iter().any(|n| n.contains("numerics.sleep off")));
        assert!(s.store().sleep_clock.is_none());
        assert_eq!(s.sleeping_particles(), None);
    }
    let on = solver::<2>(&scene::<2>(&with_sleep(
        &json,
        serde_json::json!({"enabled": true}),
    )));
    assert!(on.report().stages.iter().any(|n| n.contains("sleep")));
    assert!(on.store().sleep_clock.is_some());
}

/// Still water with sleeping on: all asleep by min_time + hold + one check, then frozen. The
/// bound is 5 % of √(g dp): SPH still water in 3D moves at up to 4 % of √(g dp) in its first
/// 0.4 s (0.026 m/s at dp 0.04, measured without sleeping; 2D: below 0.4 %), the start-up
/// motion issue 13 lists.
fn still_water_sleeps<const D: usize>(depth: f64, dp: f64) {
    let bound = 0.05 * (9.81 * dp).sqrt();
    let json = with_sleep(
        &tank::<D>(depth, dp),
        serde_json::json!({"enabled": true, "speed_m_s": bound, "hold_time_s": 0.1}),
    );
    let sc = scene::<D>(&json);
    let mut s = solver(&sc);
    let water = moving(&s);
    let mut t = 0.0;
    // Hold 0.1 s, plus one sleep check (20 steps of dt ≈ 0.2 h/c ≈ 1e-4 s each) and margin.
    advance(&mut s, &mut t, 0.3);
    let asleep = s.sleeping_particles().expect("sleeping on");
    assert_eq!(
        asleep,
        water.len(),
        "D {D}, H {depth}, dp {dp}: {asleep} of {} asleep at t = 0.3 s",
        water.len()
    );
    let x0: Vec<_> = water.iter().map(|&i| s.store().position[i]).collect();
    let p0: Vec<_> = water.iter().map(|&i| s.store().pressure[i]).collect();
    let ids0: Vec<_> = water.iter().map(|&i| s.store().id[i]).collect();
    advance(&mut s, &mut t, 0.4);
    // Reordering by cell may move indices: compare by id.
    let st = s.store();
    for (k, &id) in ids0.iter().enumerate() {
        let i = (0..st.len()).find(|&i| st.id[i] == id).expect("id");
        assert_eq!(
            st.position[i], x0[k],
            "D {D}: particle {id} moved while asleep"
        );
        assert_eq!(
            st.pressure[i], p0[k],
            "D {D}: particle {id} pressure changed"
        );
        assert_eq!(st.velocity[i].norm(), 0.0);
    }
}

#[test]
fn still_water_falls_asleep_and_stays_put_2d() {
    for (depth, dp) in [(0.2, 0.02), (0.4, 0.025)] {
        still_water_sleeps::<2>(depth, dp);
    }
}

#[test]
fn still_water_falls_asleep_and_stays_put_3d() {
    still_water_sleeps::<3>(0.16, 0.04);
}

fn block_on_slope(theta_deg: f64) -> String {
    let th = theta_deg.to_radians();
    let (gx, gy) = (9.81 * th.sin(), -9.81 * th.cos());
    format!(
        r#"{{
      "name": "block", "dimension": 2, "gravity": [{gx}, {gy}], "dp": 0.02,
      "domain": {{"min": [-0.1, -0.1], "max": [2.5, 0.5]}},
      "materials": {{"block": {{"density": 2000.0, "rheology": {{"law": "mohr_coulomb",
        "young_modulus": 1.0e7, "poisson_ratio": 0.3, "cohesion": 1.0e5, "friction_angle": 30.0}}}}}},
      "bodies": [{{"shape": {{"box": {{"min": [0.1, 0.0], "max": [0.3, 0.1]}}}}, "material": "block", "phase": "soil"}}],
      "boundaries": [{{"geometry": {{"polyline": {{"points": [[0.0, 0.0], [2.4, 0.0]]}}}},
                      "contact": {{"friction": {{"coefficient": 0.3}}}}}}],
      "end_time": 0.15, "output": {{"interval": 0.05}}, "rest": {{"enabled": false}}
    }}"#
    )
}

#[test]
fn a_block_sliding_down_a_steep_slope_never_sleeps_and_is_unchanged() {
    for theta in [35.0, 45.0] {
        let json = block_on_slope(theta);
        let on = with_sleep(
            &json,
            serde_json::json!({"enabled": true, "speed_m_s": 0.01, "hold_time_s": 0.02}),
        );
        let mut end = Vec::new();
        for j in [json, on] {
            let mut s = solver::<2>(&scene::<2>(&j));
            let mut t = 0.0;
            advance(&mut s, &mut t, 0.15);
            if let Some(n) = s.sleeping_particles() {
                assert_eq!(n, 0, "θ {theta}: {n} asleep on a slope steeper than μ");
            }
            let st = s.store();
            let mut xs: Vec<_> = (0..st.len())
                .filter(|&i| st.phase[i] == Phase::Soil)
                .map(|i| (st.id[i], st.position[i]))
                .collect();
            xs.sort_by_key(|a| a.0);
            end.push(xs);
        }
        assert_eq!(
            end[0], end[1],
            "θ {theta}: positions differ with sleeping on"
        );
    }
}

/// A 2D pool (0.6 m × 0.1 m) and a water column 0.1 × 0.1 m whose base is 0.25 m above it.
fn drop_onto_pool() -> String {
    r#"{
      "name": "drop", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.01,
      "domain": {"min": [-0.2, -0.2], "max": [0.8, 0.8]},
      "materials": {"water": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
      "bodies": [
        {"shape": {"box": {"min": [0.0, 0.0], "max": [0.6, 0.1]}}, "material": "water", "phase": "water"},
        {"shape": {"box": {"min": [0.25, 0.35], "max": [0.35, 0.45]}}, "material": "water", "phase": "water"}],
      "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0], "max": [0.6, 0.6], "open_top": true}}}],
      "end_time": 0.4, "output": {"interval": 0.1}, "rest": {"enabled": false}
    }"#
    .to_string()
}

/// Kinetic energy of the particles that started in the pool (y0 < 0.1 m).
fn pool_energy(s: &landslide_sph::Sph<2>) -> f64 {
    let st = s.store();
    (0..st.len())
        .filter(|&i| st.phase[i] == Phase::Water && st.initial_position[i][1] < 0.1)
        .map(|i| 0.5 * st.mass[i] * st.velocity[i].norm_squared())
        .sum()
}

#[test]
fn a_drop_wakes_the_sleeping_pool() {
    let json = drop_onto_pool();
    // 5 % of √(g dp), as for still water: the pool's start-up motion reaches 0.01 m/s.
    let bound = 0.05 * (9.81f64 * 0.01).sqrt();
    let on = with_sleep(
        &json,
        serde_json::json!({"enabled": true, "speed_m_s": bound, "hold_time_s": 0.05}),
    );
    // Off first: the reference energy of the pool after the impact (the column lands at
    // t = √(2·0.25/g) ≈ 0.23 s).
    let mut off = solver::<2>(&scene::<2>(&json));
    let mut t = 0.0;
    advance(&mut off, &mut t, 0.35);
    let e_off = pool_energy(&off);
    let mut s = solver::<2>(&scene::<2>(&on));
    let mut t = 0.0;
    // At 0.15 s the column's base is 0.14 m above the pool, out of every list's reach.
    advance(&mut s, &mut t, 0.15);
    let pool = {
        let st = s.store();
        (0..st.len())
            .filter(|&i| st.phase[i] == Phase::Water && st.initial_position[i][1] < 0.1)
            .count()
    };
    let before = s.sleeping_particles().expect("on");
    // SPH's pool is not still (start-up motion at the bound's order, issue 13): at least a
    // third of it asleep makes the wake-up a real test.
    assert!(
        before * 3 >= pool,
        "before the impact at least a third of the pool should sleep: {before} of {pool}"
    );
    let t_before = t;
    assert!(t_before < 0.2);
    advance(&mut s, &mut t, 0.35);
    let st = s.store();
    let clock = st.sleep_clock.as_ref().expect("clock");
    // Under the impact (|x − 0.3| < 0.05, the top 3 rows of the pool): awake.
    let under: Vec<usize> = (0..st.len())
        .filter(|&i| {
            st.phase[i] == Phase::Water
                && st.initial_position[i][1] > 0.07
                && st.initial_position[i][1] < 0.1
                && (st.initial_position[i][0] - 0.3).abs() < 0.05
        })
        .collect();
    assert!(!under.is_empty());
    let awake = under
        .iter()
        .filter(|&&i| clock[i] < 0.05 && st.velocity[i].norm() > 0.0)
        .count();
    assert_eq!(
        awake,
        under.len(),
        "{awake} of {} under the impact awake",
        under.len()
    );
    let e_on = pool_energy(&s);
    let rel = (e_on - e_off).abs() / e_off;
    println!("pool kinetic energy at 0.35 s: off {e_off:.4e} J/m, on {e_on:.4e} J/m ({rel:.3})");
    assert!(rel < 0.10, "pool energy off {e_off}, on {e_on}: {rel}");
}

#[test]
fn a_sleeping_run_resumes_bit_for_bit() {
    let json = with_sleep(
        &drop_onto_pool(),
        serde_json::json!({"enabled": true, "speed_m_s": 0.0157, "hold_time_s": 0.05}),
    )
    .replace("\"end_time\": 0.4", "\"end_time\": 0.3");
    let sc = scene::<2>(&json);
    let make = || -> Box<dyn Solver<2>> { Box::new(solver(&sc)) };
    let dir = std::env::temp_dir().join(format!("sph-sleep-resume-{}", std::process::id()));
    // Before anything sleeps, after the pool fell asleep, after the impact.
    let steps = check_resume(&sc, &make, &[10, 1500, 2600], &dir).unwrap_or_else(|e| panic!("{e}"));
    println!("{steps} steps, resumed identically");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sleeping_is_refused_with_verlet_and_with_saturated_soil() {
    // Verlet: its update reads every particle's previous step; saturated soil: a sleeper's
    // pass inputs would keep a stale pore pressure. Both: one error at numerics.sleep.enabled.
    let src = landslide_core::SceneSource::new("test.json", ".");
    let refused = |json: &str| {
        let sc = landslide_core::parse_scene_str(json, &src)
            .expect("parse")
            .validate::<2>(&src)
            .expect("validate");
        let store = landslide_core::seed_particles(&sc).expect("seed");
        match landslide_sph::Sph::new(&sc, store) {
            Ok(_) => panic!("sleeping accepted"),
            Err(e) => e,
        }
    };
    let on = serde_json::json!({"enabled": true, "speed_m_s": 0.01});
    let mut verlet: serde_json::Value = serde_json::from_str(&tank::<2>(0.2, 0.02)).unwrap();
    verlet["numerics"] = serde_json::json!({"sph": {"integrator": "verlet"}, "sleep": on});
    let e = refused(&verlet.to_string());
    assert_eq!(e.path, "numerics.sleep.enabled", "{e}");
    assert!(e.to_string().contains("symplectic"), "{e}");
    let wedge = r#"{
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
      "numerics": {"sleep": {"enabled": true}}
    }"#;
    let e = refused(wedge);
    assert_eq!(e.path, "numerics.sleep.enabled", "{e}");
    assert!(e.to_string().contains("saturated soil"), "{e}");
    assert!(!e.to_string().contains('\n'));
}
