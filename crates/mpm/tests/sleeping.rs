//! Sleeping material points (`numerics.sleep`, `landslide_core::sleep`, `crate::sleep` of
//! the MPM): a point slow with every point sharing a node of its stencil for the hold time
//! leaves G2P and the constitutive update, still acts on the grid, and wakes when a fast
//! point reaches its nodes. References and tolerances, stated before the runs:
//! * a block at rest in a free-slip box (geostatic start; 2D and 3D, two sizes each, elastic
//!   and Mohr–Coulomb): every point asleep after `rest.min_time + hold + 0.05 s`; every
//!   point's stress within 1 % (of the largest |σ| of the off run) of the run with sleeping
//!   off at the same time (reference: the off run);
//! * a block sliding down a slope steeper than its friction angle (θ = 30°, 35°, μ = 0.2):
//!   never a point asleep, positions bit-identical to sleeping off (reference: the off run;
//!   tolerance: none);
//! * a block dropped on a sleeping block: the struck top row wakes (clock 0) once the falling
//!   points share its nodes; at the end each block's mean position is within v_b·t_end of the
//!   off run (a sleeper is frozen at speeds below v_b, so it can lag by at most that) and the
//!   lower block's mean σ_yy within 5 % (the impact's elastic waves meet a deposit woken one
//!   stencil per step, not one that crept at < v_b: a bound, not an identity);
//! * sleeping on with nothing asleep (min_time past the end): bit-identical to off, and the
//!   off plan has no sleep stage and lists sleeping as skipped;
//! * hold 0 and a speed bound above every speed: everything asleep one step after min_time,
//!   and no position changes afterwards (exact);
//! * checkpointed and resumed with sleeping on: bit for bit (`check_resume`).

mod common;
use common::*;
use landslide_core::driver::check_resume;
use landslide_core::scene::Scene;
use landslide_core::Solver;
use landslide_mpm::Mpm;

const RHO: f64 = 2000.0;

/// A `w × h` (× w in 3D) block of `law` in a free-slip box open at the top, plus an optional
/// second block `drop` (its bottom height) of the same width above it; sleeping from `sleep`.
fn box_scene(dim: usize, w: f64, h: f64, law: &str, drop: Option<f64>, sleep: &str) -> String {
    let dp = 0.05;
    let rheology = match law {
        "elastic" => {
            r#"{"law": "mohr_coulomb", "young_modulus": 1e7, "poisson_ratio": 0.3, "cohesion": 1e12, "friction_angle": 30}"#
        }
        _ => {
            r#"{"law": "mohr_coulomb", "young_modulus": 1e7, "poisson_ratio": 0.3, "cohesion": 0, "friction_angle": 35}"#
        }
    };
    let v = |x: f64, y: f64, z: f64| {
        if dim == 2 {
            format!("[{x}, {y}]")
        } else {
            format!("[{x}, {z}, {y}]")
        }
    };
    let mut bodies = vec![format!(
        r#"{{"shape": {{"box": {{"min": {}, "max": {}}}}}, "material": "soil"}}"#,
        v(0.0, 0.0, 0.0),
        v(w, h, w)
    )];
    if let Some(y0) = drop {
        bodies.push(format!(
            r#"{{"shape": {{"box": {{"min": {}, "max": {}}}}}, "material": "soil"}}"#,
            v(0.0, y0, 0.0),
            v(w, y0 + 0.2, w)
        ));
    }
    let gravity = if dim == 2 {
        "[0, -9.81]"
    } else {
        "[0, 0, -9.81]"
    };
    format!(
        r#"{{
      "name": "sleep-box", "dimension": {dim}, "gravity": {gravity}, "dp": {dp},
      "domain": {{"min": {}, "max": {}}},
      "materials": {{"soil": {{"density": {RHO}, "rheology": {rheology}}}}},
      "bodies": [{}],
      "boundaries": [{{"geometry": {{"container": {{"min": {}, "max": {}, "open_top": true}}}},
                      "contact": "free_slip"}}],
      "rest": {{"enabled": false, "min_time_s": 0.05}},
      "end_time": 1.0, "output": {{"interval": 0.05}},
      "numerics": {{"sleep": {sleep}}}
    }}"#,
        v(-0.5, -0.5, -0.5),
        v(w + 0.5, 2.5, w + 0.5),
        bodies.join(", "),
        v(0.0, 0.0, 0.0),
        v(w, 2.0, w),
    )
}

fn scene_of<const D: usize>(json: &str) -> Scene<D> {
    let s = match landslide_core::load_scene_str(
        json,
        &landslide_core::SceneSource::new("test.json", "."),
    )
    .expect("valid scene")
    {
        landslide_core::AnyScene::Two(s) => Box::new(s) as Box<dyn std::any::Any>,
        landslide_core::AnyScene::Three(s) => Box::new(s) as Box<dyn std::any::Any>,
    };
    *s.downcast::<Scene<D>>().expect("dimension")
}

const ON: &str = r#"{"enabled": true, "speed_m_s": 0.01, "hold_time_s": 0.05}"#;
const OFF: &str = r#"{"enabled": false}"#;

fn asleep<const D: usize>(mpm: &Mpm<D>, hold: f64) -> usize {
    let c = mpm.store().sleep_clock.as_ref().expect("sleep column");
    c.iter().filter(|&&c| c > 0.0 && c >= hold).count()
}

/// Runs the resting block with sleeping on and off to the same time; returns (points asleep,
/// points, max |Δσ| / max |σ_off|).
fn resting<const D: usize>(w: f64, h: f64, law: &str) -> (usize, usize, f64) {
    let t_end = 0.05 + 0.05 + 0.05;
    let mut on = build(&scene_of::<D>(&box_scene(D, w, h, law, None, ON)));
    let mut off = build(&scene_of::<D>(&box_scene(D, w, h, law, None, OFF)));
    run_until(&mut on, t_end, |_, _| {});
    run_until(&mut off, t_end, |_, _| {});
    let (s_on, s_off) = (on.store(), off.store());
    // By particle id (the solver reorders its points by cell).
    let by_id = |s: &landslide_core::ParticleStore<D>| {
        let mut v = vec![Default::default(); s.len()];
        for (p, sig) in s.stress.as_ref().unwrap().iter().enumerate() {
            v[s.id[p] as usize] = *sig;
        }
        v
    };
    let (a, b): (Vec<nalgebra::Matrix3<f64>>, Vec<_>) = (by_id(s_on), by_id(s_off));
    let scale = b.iter().map(|s| s.abs().max()).fold(0.0, f64::max);
    let diff = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs().max())
        .fold(0.0, f64::max);
    (asleep(&on, 0.05), s_on.len(), diff / scale)
}

#[test]
fn a_resting_block_falls_asleep_and_keeps_its_stress() {
    for (w, h, law) in [(0.5, 0.5, "elastic"), (1.0, 0.8, "mohr_coulomb")] {
        let (n_asleep, n, rel) = resting::<2>(w, h, law);
        println!("2D {w}x{h} {law}: {n_asleep}/{n} asleep, stress difference {rel:.2e}");
        assert_eq!(n_asleep, n, "2D {w}x{h} {law}: all asleep");
        assert!(rel <= 0.01, "2D {w}x{h} {law}: stress within 1 %: {rel}");
    }
    for (w, h, law) in [(0.3, 0.3, "mohr_coulomb"), (0.4, 0.5, "elastic")] {
        let (n_asleep, n, rel) = resting::<3>(w, h, law);
        println!("3D {w}x{h} {law}: {n_asleep}/{n} asleep, stress difference {rel:.2e}");
        assert_eq!(n_asleep, n, "3D {w}x{h} {law}: all asleep");
        assert!(rel <= 0.01, "3D {w}x{h} {law}: stress within 1 %: {rel}");
    }
}

/// The block on a tilted floor (gravity tilted by θ, floor friction μ), as in `incline.rs`.
fn slope_scene(theta_deg: f64, mu: f64, sleep: &str) -> String {
    let th = theta_deg.to_radians();
    format!(
        r#"{{
      "name": "slope", "dimension": 2, "gravity": [{:.12}, {:.12}], "dp": 0.025,
      "domain": {{"min": [-1, -1], "max": [6, 2]}},
      "materials": {{"block": {{"density": 2000, "rheology": {{"law": "mohr_coulomb",
          "young_modulus": 5e7, "poisson_ratio": 0.3, "cohesion": 1e12, "friction_angle": 30}}}}}},
      "bodies": [{{"shape": {{"box": {{"min": [0.2, 0], "max": [0.6, 0.2]}}}}, "material": "block"}}],
      "boundaries": [{{"geometry": {{"polyline": {{"points": [[-1, 0], [6, 0]]}}}},
                      "contact": {{"friction": {{"coefficient": {mu}}}}}}}],
      "rest": {{"enabled": false}},
      "end_time": 1.0,
      "numerics": {{"sleep": {sleep}}}
    }}"#,
        9.81 * th.sin(),
        -9.81 * th.cos()
    )
}

#[test]
fn a_block_sliding_down_a_steep_slope_never_sleeps() {
    for theta in [30.0, 35.0] {
        let mut on = build(&scene2(&slope_scene(theta, 0.2, ON)));
        let mut off = build(&scene2(&slope_scene(theta, 0.2, OFF)));
        let mut most = 0;
        run_until(&mut on, 0.3, |_, m| most = most.max(asleep(m, 0.05)));
        run_until(&mut off, 0.3, |_, _| {});
        let front = |m: &Mpm<2>| {
            m.store()
                .position
                .iter()
                .map(|x| x[0])
                .fold(f64::MIN, f64::max)
        };
        println!(
            "θ = {theta}: most asleep {most}, front {} / {}",
            front(&on),
            front(&off)
        );
        assert_eq!(most, 0, "θ = {theta}: nothing sleeps");
        assert_eq!(on.store().position, off.store().position, "θ = {theta}");
        assert_eq!(front(&on).to_bits(), front(&off).to_bits());
    }
}

/// The 0.5 × 0.4 block in its box with a 0.2 thick block 0.4 m above it. The geostatic
/// start counts the whole lattice column, the upper block too, so the lower block is given
/// the stress of the block alone (which the resting test shows at rest) and starts at rest.
fn dropped_pair(sleep: &str, law: &str, end: f64) -> Mpm<2> {
    let json = box_scene(2, 0.5, 0.4, law, Some(0.8), sleep)
        .replace(r#""end_time": 1.0"#, &format!(r#""end_time": {end}"#));
    let mut pair = build(&scene2(&json));
    let alone = build(&scene2(&box_scene(2, 0.5, 0.4, law, None, sleep)));
    let (a, s) = (alone.store(), Mpm::store_mut(&mut pair));
    for p in 0..a.len() {
        assert_eq!(
            a.position[p], s.position[p],
            "the lower block is seeded first"
        );
        s.stress.as_mut().unwrap()[p] = a.stress.as_ref().unwrap()[p];
        s.pressure[p] = a.pressure[p];
    }
    pair
}

#[test]
fn a_dropped_block_wakes_the_sleeping_block() {
    // Lower block 0.5 × 0.4 asleep from 0.1 s; the upper one falls 0.4 m: contact at
    // t = √(2·0.4/g) ≈ 0.29 s.
    let mut on = dropped_pair(ON, "elastic", 1.0);
    let mut off = dropped_pair(OFF, "elastic", 1.0);
    // By particle id (the solver reorders its points): the lower block, its top row.
    let by_id = |f: &dyn Fn(f64) -> bool| {
        let s = on.store();
        let mut v = vec![false; s.len()];
        for p in 0..s.len() {
            v[s.id[p] as usize] = f(s.initial_position[p][1]);
        }
        v
    };
    let lower_id = by_id(&|y| y < 0.4);
    let top_id = by_id(&|y| y > 0.35 && y < 0.4);
    let lower = |m: &Mpm<2>, p: usize| lower_id[m.store().id[p] as usize];
    let top = |m: &Mpm<2>, p: usize| top_id[m.store().id[p] as usize];
    let (mut asleep_before, mut woke_at) = (false, None::<(f64, f64)>);
    let t_end = 0.45;
    run_until(&mut on, t_end, |t, m| {
        let c = m.store().sleep_clock.as_ref().unwrap();
        let top_asleep = (0..c.len()).filter(|&p| top(m, p)).all(|p| c[p] >= 0.05);
        if t > 0.12 && t < 0.15 {
            asleep_before |= top_asleep;
        }
        if asleep_before && woke_at.is_none() && (0..c.len()).any(|p| top(m, p) && c[p] == 0.0) {
            let x = &m.store().position;
            let low = (0..c.len())
                .filter(|&p| !lower(m, p))
                .map(|p| x[p][1])
                .fold(f64::MAX, f64::min);
            let high = (0..c.len())
                .filter(|&p| top(m, p))
                .map(|p| x[p][1])
                .fold(f64::MIN, f64::max);
            woke_at = Some((t, low - high));
        }
    });
    run_until(&mut off, t_end, |_, _| {});
    let (woke_at, gap) = woke_at.expect("the struck row wakes");
    let mean_y = |m: &Mpm<2>, pick: bool| {
        let s = m.store();
        let idx: Vec<usize> = (0..s.len()).filter(|&p| lower(m, p) == pick).collect();
        idx.iter().map(|&p| s.position[p][1]).sum::<f64>() / idx.len() as f64
    };
    let mean_syy = |m: &Mpm<2>| {
        let s = m.store();
        let st = s.stress.as_ref().unwrap();
        let idx: Vec<usize> = (0..s.len()).filter(|&p| lower(m, p)).collect();
        idx.iter().map(|&p| st[p][(1, 1)]).sum::<f64>() / idx.len() as f64
    };
    let bound = 0.01 * t_end;
    let (dl, du) = (
        (mean_y(&on, true) - mean_y(&off, true)).abs(),
        (mean_y(&on, false) - mean_y(&off, false)).abs(),
    );
    let ds = (mean_syy(&on) - mean_syy(&off)).abs() / mean_syy(&off).abs();
    println!(
        "woke at {woke_at:.4} s at a gap of {gap:.4} m; asleep at end {}; |Δy| lower {dl:.2e}, upper {du:.2e} (bound {bound}); σ_yy {ds:.3e}",
        asleep(&on, 0.05)
    );
    assert!(asleep_before, "the lower block slept before the impact");
    // GIMP support ±(dx + dp/2) = ±1.25 dx about each point: the first node both weigh is
    // reached at a gap below 2.5 dx (+ one step's fall, 3 m/s × 0.4 ms), and before contact.
    let dx = 0.1;
    assert!(
        gap > 0.0 && gap <= 2.5 * dx + 3e-3,
        "woke at {woke_at} s, gap {gap}"
    );
    assert!(dl <= bound && du <= bound);
    assert!(ds <= 0.05, "σ_yy within 5 %: {ds}");
}

#[test]
fn sleeping_off_and_nothing_asleep_change_nothing() {
    let off = build(&scene2(&box_scene(2, 0.5, 0.4, "elastic", Some(0.8), OFF)));
    assert!(!off.stages().contains(&landslide_mpm::Stage::Sleep));
    assert!(off
        .report()
        .skipped
        .iter()
        .any(|s| s.contains("numerics.sleep off")));
    assert!(off.store().sleep_clock.is_none());
    let late = r#"{"enabled": true, "speed_m_s": 0.01, "hold_time_s": 0.05}"#;
    let mut json = box_scene(2, 0.5, 0.4, "elastic", Some(0.8), late);
    json = json.replace(r#""min_time_s": 0.05"#, r#""min_time_s": 5.0"#);
    let mut on = build(&scene2(&json));
    assert_eq!(on.stages().last(), Some(&landslide_mpm::Stage::Sleep));
    let mut off = off;
    run_until(&mut on, 0.35, |_, _| {});
    run_until(&mut off, 0.35, |_, _| {});
    let (a, b) = (on.store(), off.store());
    assert_eq!(a.position, b.position);
    assert_eq!(a.velocity, b.velocity);
    assert_eq!(a.stress, b.stress);
}

#[test]
fn a_zero_hold_and_a_large_bound_freeze_everything() {
    // The falling pair of blocks, bound 1000 m/s, hold 0: asleep from the first step ending
    // at or after min_time = 0.05 s, nothing moves afterwards.
    let s = r#"{"enabled": true, "speed_m_s": 1000.0, "hold_time_s": 0.0}"#;
    let mut mpm = build(&scene2(&box_scene(
        2,
        0.5,
        0.4,
        "mohr_coulomb",
        Some(0.8),
        s,
    )));
    let n = mpm.store().len();
    let mut frozen: Option<(f64, Vec<_>)> = None;
    run_until(&mut mpm, 0.15, |t, m| {
        if t >= 0.05 {
            match &frozen {
                None => {
                    assert_eq!(asleep(m, 0.0), n, "all asleep one step past min_time");
                    frozen = Some((t, m.store().position.clone()));
                }
                Some((_, x)) => {
                    assert_eq!(&m.store().position, x, "at {t}");
                    assert!(m.store().velocity.iter().all(|v| v.norm() == 0.0));
                }
            }
        }
    });
    assert!(frozen.is_some());
}

#[test]
fn a_sleeping_run_resumes_bit_for_bit() {
    let json = box_scene(2, 0.5, 0.4, "elastic", Some(0.8), ON)
        .replace(r#""end_time": 1.0"#, r#""end_time": 0.4"#);
    let scene = scene2(&json);
    let make = || -> Box<dyn Solver<2>> { Box::new(dropped_pair(ON, "elastic", 0.4)) };
    let dir = std::env::temp_dir().join(format!("mpm-sleep-resume-{}", std::process::id()));
    let steps =
        check_resume(&scene, &make, &[100, 400, 900], &dir).unwrap_or_else(|e| panic!("{e}"));
    println!("{steps} steps, resumed identically");
    let _ = std::fs::remove_dir_all(&dir);
}
