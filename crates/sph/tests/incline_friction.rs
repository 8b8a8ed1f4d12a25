//! A soil block on an incline with Coulomb basal friction.
//!
//! The incline is modelled by tilting gravity over a flat floor (g = |g|(sin θ, −cos θ)), which
//! is exactly an incline of angle θ and keeps the wall lattice aligned. The block is a very
//! viscous (η = 1000 Pa·s) soil body, so it stays compact; its centre of mass obeys
//! M dv/dt = M g sin θ − μ N with N = M g cos θ while the base slides forward.
//!
//! References (rigid-block mechanics):
//! * acceleration a = g (sin θ − μ cos θ) (θ = 30°, μ = 0.3: a = 2.356 m/s²), measured from the
//!   centre-of-mass velocity between 0.3 s and 0.5 s; tolerance 5 %.
//! * stopping distance from the energy balance ½ v0² = (μ g cos θ − g sin θ) s
//!   (θ = 10°, μ = 0.4, v0 = 1 m/s: s = 0.2313 m); tolerance 10 % (the viscous block also
//!   spreads a little, which the energy balance of a rigid block ignores), and the block is at
//!   rest afterwards (static friction holds: μ > tan θ): centre speed < 1 cm/s.

mod common;
use common::*;
use landslide_core::Solver;
use landslide_sph::Sph;

fn scene_json(theta_deg: f64, mu: f64, v0: f64) -> String {
    let t = theta_deg.to_radians();
    let (gx, gy) = (9.81 * t.sin(), -9.81 * t.cos());
    format!(
        r#"{{
      "name": "incline", "dimension": 2, "gravity": [{gx}, {gy}], "dp": 0.02,
      "domain": {{"min": [-1.0, -0.5], "max": [4.0, 1.0]}},
      "materials": {{"block": {{"density": 2000.0, "rheology": {{"law": "newtonian", "viscosity": 1000.0}}}}}},
      "bodies": [{{"shape": {{"box": {{"min": [0.0, 0.0], "max": [0.4, 0.1]}}}}, "material": "block", "phase": "soil", "velocity": [{v0}, 0.0]}}],
      "boundaries": [{{"geometry": {{"polyline": {{"points": [[-1.0, 0.0], [4.0, 0.0]]}}}}, "contact": {{"friction": {{"coefficient": {mu}}}}}}}],
      "end_time": 1.0
    }}"#
    )
}

fn centre<const D: usize>(s: &Sph<D>) -> (f64, f64, f64) {
    let st = s.store();
    let idx = moving(s);
    let m: f64 = idx.iter().map(|&i| st.mass[i]).sum();
    let x = idx
        .iter()
        .map(|&i| st.mass[i] * st.position[i][0])
        .sum::<f64>()
        / m;
    let v = idx
        .iter()
        .map(|&i| st.mass[i] * st.velocity[i][0])
        .sum::<f64>()
        / m;
    let ymin = idx
        .iter()
        .map(|&i| st.position[i][1])
        .fold(f64::INFINITY, f64::min);
    (x, v, ymin)
}

#[test]
fn sliding_block_accelerates_at_g_sin_minus_mu_cos() {
    let (theta, mu) = (30f64, 0.3);
    let scene = scene::<2>(&scene_json(theta, mu, 0.0));
    let mut s = solver(&scene);
    let mut t = 0.0;
    advance(&mut s, &mut t, 0.3);
    let (_, v1, _) = centre(&s);
    advance(&mut s, &mut t, 0.5);
    let (_, v2, ymin) = centre(&s);
    let a = (v2 - v1) / 0.2;
    let th = theta.to_radians();
    let a_ref = 9.81 * (th.sin() - mu * th.cos());
    println!("a = {a:.4} m/s², reference {a_ref:.4}, lowest particle y = {ymin:.4}");
    assert!((a - a_ref).abs() < 0.05 * a_ref, "a = {a}");
    assert!(ymin > 0.0, "block sank into the floor");
}

#[test]
fn sliding_block_stops_where_energy_balance_says() {
    let (theta, mu, v0) = (10f64, 0.4, 1.0);
    let scene = scene::<2>(&scene_json(theta, mu, v0));
    let mut s = solver(&scene);
    let (x0, _, _) = centre(&s);
    let mut t = 0.0;
    advance(&mut s, &mut t, 0.8);
    let (x1, v, _) = centre(&s);
    let th = theta.to_radians();
    let decel = 9.81 * (mu * th.cos() - th.sin());
    let s_ref = v0 * v0 / (2.0 * decel);
    println!(
        "stopping distance {:.4} m, reference {s_ref:.4}; final speed {v:.2e}",
        x1 - x0
    );
    assert!(
        ((x1 - x0) - s_ref).abs() < 0.10 * s_ref,
        "distance {}",
        x1 - x0
    );
    assert!(v.abs() < 0.01, "still moving at {v}");
}

/// The shipped `incline-block-2d` scene: the same incline (θ = 30°, μ = 0.3) with an
/// elastoplastic Mohr–Coulomb block (E = 10 MPa, c = 100 kPa, so it stays elastic), i.e. the
/// full-stress path with its wall-pair stresses. Same reference a = g (sin θ − μ cos θ) =
/// 2.356 m/s² and the same 5 % tolerance; the block must stay out of the floor (its lowest
/// particle starts dp/2 = 5 mm above the face; bound: above the face). Before the full-stress
/// wall pairs carried the extrapolated stress tensor and the stress was smoothed every step,
/// this block drove its bottom row into the floor and blew up before t = 0.08 s.
#[test]
fn elastoplastic_block_accelerates_at_g_sin_minus_mu_cos() {
    let json = include_str!("../../../benchmarks/cases/incline-block-2d.json");
    let scene = scene::<2>(json);
    let mut s = solver(&scene);
    let mut t = 0.0;
    advance(&mut s, &mut t, 0.2);
    let (_, v1, _) = centre(&s);
    advance(&mut s, &mut t, 0.4);
    let (_, v2, ymin) = centre(&s);
    let a = (v2 - v1) / 0.2;
    let th = 30f64.to_radians();
    let a_ref = 9.81 * (th.sin() - 0.3 * th.cos());
    println!("a = {a:.4} m/s², reference {a_ref:.4}, lowest particle y = {ymin:.4}");
    assert!((a - a_ref).abs() < 0.05 * a_ref, "a = {a}");
    assert!(ymin > 0.0, "block sank into the floor");
}
