//! Drained, undrained and in between from the same code: a saturated elastic column under a
//! thin layer of free water, started from zero stress and zero pore pressure, takes its own
//! weight when gravity acts (a quick load) and comes to rest (local damping).
//!
//! References:
//! * undrained (k → 0, no water leaves a point): the mixture deforms as one body, the pore
//!   water's volumetric stiffness K_w/n and the skeleton's oedometric modulus M′ share the
//!   one-dimensional load, so the pore water carries
//!   `B₁ = Δp_w/Δσ_v = (K_w/n)/(K_w/n + M′)` of the total vertical stress at every depth
//!   (Skempton's B for a confined column; → 1 for K_w/n ≫ M′);
//! * drained (k → ∞): the water drains as fast as it is loaded, `p_w = ρ_w g (h − z)`
//!   (hydrostatic under the still-water level h).
//!
//! Tolerances, fixed beforehand: undrained, the mean of `p_w/(p_w − σ′_yy)` over the points of
//! the lower three quarters of the column within 5 % of B₁, for K_w/(n M′) = 1, 4, 20 and 100
//! (B₁ = 0.50, 0.80, 0.95, 0.99); drained, every soil point's p_w within 5 % of the base's
//! hydrostatic value, for k = 1 and 10 m/s.

mod common;

use common::{build, scene2};
use landslide_core::{Phase, Solver};

const G: f64 = 9.81;
const RHO_W: f64 = 1000.0;
const N: f64 = 0.4;
const E: f64 = 1e6;
const NU: f64 = 0.3;
const H: f64 = 0.4;
const DP: f64 = 0.02;

fn oedometric() -> f64 {
    E * (1.0 - NU) / ((1.0 + NU) * (1.0 - 2.0 * NU))
}

fn scene(k: f64, kw: f64) -> String {
    let level = H + 2.0 * DP;
    format!(
        r#"{{
        "name": "quick-load", "dimension": 2, "gravity": [0.0, -{G}], "dp": {DP},
        "domain": {{ "min": [-0.1, -0.1], "max": [0.2, 0.8] }},
        "materials": {{
            "water": {{ "density": {RHO_W}, "rheology": {{ "law": "newtonian", "viscosity": 0.001 }} }},
            "soil": {{ "density": 2000.0, "pore_water": {{ "porosity": {N}, "hydraulic_conductivity": {k} }},
                      "rheology": {{ "law": "mohr_coulomb", "young_modulus": {E}, "poisson_ratio": {NU},
                                     "cohesion": 1e9, "friction_angle": 0.0, "dilatancy_angle": 0.0 }} }}
        }},
        "bodies": [{{ "name": "column", "shape": {{ "box": {{ "min": [0.0, 0.0], "max": [0.08, {H}] }} }},
                      "material": "soil", "phase": "soil" }}],
        "water": {{ "material": "water", "level": {level}, "region": {{ "min": [0.0, 0.0], "max": [0.08, 0.7] }} }},
        "boundaries": [{{ "name": "box", "geometry": {{ "container": {{ "min": [0.0, 0.0], "max": [0.08, 0.7], "open_top": true }} }},
                          "contact": "free_slip" }}],
        "end_time": 1.0,
        "numerics": {{ "mpm": {{ "initial_stress": "zero", "damping": 0.2, "water_bulk_modulus": {kw} }} }}
    }}"#
    )
}

fn settle(mpm: &mut landslide_mpm::Mpm<2>, t_end: f64) {
    let mut t = 0.0;
    while t < t_end {
        let dt = mpm.stable_dt();
        mpm.step(dt).expect("step");
        t += dt;
    }
}

#[test]
fn undrained_column_carries_its_weight_in_the_pore_water() {
    for ratio in [1.0, 4.0, 20.0, 100.0] {
        let kw = ratio * N * oedometric();
        let mut mpm = build(&scene2(&scene(1e-12, kw)));
        settle(&mut mpm, 0.6);
        let s = mpm.store();
        let (pw, sig) = (
            s.pore_pressure.as_ref().unwrap(),
            s.stress.as_ref().unwrap(),
        );
        let (mut sum, mut count, mut vmax) = (0.0, 0.0, 0.0f64);
        for i in 0..s.len() {
            vmax = vmax.max(s.velocity[i].norm());
            if s.phase[i] == Phase::Soil && s.initial_position[i][1] < 0.75 * H {
                sum += pw[i] / (pw[i] - sig[i][(1, 1)]);
                count += 1.0;
            }
        }
        let b = sum / count;
        let b_ref = ratio / (ratio + 1.0);
        println!(
            "K_w/(n M') = {ratio}: B = {b:.4} (ref {b_ref:.4}, {:+.2} %), v_max {vmax:.1e} m/s",
            100.0 * (b - b_ref) / b_ref
        );
        assert!((b - b_ref).abs() <= 0.05 * b_ref, "B = {b} against {b_ref}");
    }
}

#[test]
fn drained_column_keeps_a_hydrostatic_pore_pressure() {
    let level = H + 2.0 * DP;
    for k in [1.0, 10.0] {
        let mut mpm = build(&scene2(&scene(k, 20.0 * N * oedometric())));
        settle(&mut mpm, 0.6);
        let s = mpm.store();
        let pw = s.pore_pressure.as_ref().unwrap();
        let base = RHO_W * G * level;
        let mut worst = 0.0f64;
        for i in 0..s.len() {
            if s.phase[i] == Phase::Soil {
                let z = s.position[i][1];
                worst = worst.max((pw[i] - RHO_W * G * (level - z)).abs() / base);
            }
        }
        println!(
            "k = {k} m/s: worst |p_w - hydrostatic| = {:.2} % of the base value",
            100.0 * worst
        );
        assert!(
            worst <= 0.05,
            "p_w off hydrostatic by {worst} of the base value"
        );
    }
}
