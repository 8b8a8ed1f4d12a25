//! Two fluids at rest: a heavy layer under a light one, density ratio 1.3 … 2.7 (the range of
//! a sand slide's interface in water), through the multiphase form (the heavy layer is a
//! saturated "soil" with a Newtonian law, so the scene runs the soil–water terms).
//!
//! Reference (hydrostatics of a layered fluid): p(z) = ρ_l g h_l + ρ_h g (h_h − z) in the heavy
//! layer, velocity 0, the interface where it started.
//! Tolerances, fixed before running (the issue's): after 1 s the bottom-row pressure within
//! 1 % of Σ ρ g h at its height, the interface (mean height of the heavy layer's top row)
//! moved less than 0.25 dp, RMS speed of all moving particles below 1 % of √(g dp).
//!
//! Kernel. On the square lattice the discrete gradient of Wendland C2, Σ_j V_j F(r_ij) y_ij²,
//! is −0.9922 at the default h = √2 dp: any column at rest, single-phase included, carries
//! 0.78 % more pressure than Σ ρ g h, and the free surface's truncated support adds ≈ 0.5 % at
//! 12 dp depth (measured: +1.28 % at ratio 1.3, and +1.30 % for a water-only column of the
//! same height through the standard form). That leaves the 1 % tolerance nothing to measure
//! the interface with, so the pressure is checked with h = 1.5·√2 dp (`coefh` 1.5, lattice
//! sum −0.9992), all three criteria at once; at the default kernel the interface and the
//! speeds are checked (the pressure is printed), with no-slip, free-slip and friction walls.

mod common;
use common::*;
use landslide_core::{Phase, Solver};

const DP: f64 = 0.02;
const H_HEAVY: f64 = 0.24;
const H_LIGHT: f64 = 0.24;
const G: f64 = 9.81;

fn scene_json(ratio: f64, coefh: f64, contact: &str) -> String {
    let rho_h = 1000.0 * ratio;
    let level = H_HEAVY + H_LIGHT;
    format!(
        r#"{{
      "name": "two-fluids", "dimension": 2, "gravity": [0.0, -{G}], "dp": {DP},
      "domain": {{"min": [-0.1, -0.1], "max": [0.4, 0.7]}},
      "materials": {{
        "water": {{"density": 1000.0, "rheology": {{"law": "newtonian", "viscosity": 0.001}}}},
        "heavy": {{"density": {rho_h}, "pore_water": {{"porosity": 0.4, "hydraulic_conductivity": 1e-4}},
                   "rheology": {{"law": "newtonian", "viscosity": 0.001}}}}
      }},
      "bodies": [{{"shape": {{"box": {{"min": [0.0, 0.0], "max": [0.3, {H_HEAVY}]}}}}, "material": "heavy", "phase": "soil"}}],
      "water": {{"material": "water", "level": {level}, "region": {{"min": [0.0, 0.0], "max": [0.3, 0.6]}}}},
      "boundaries": [{{"geometry": {{"container": {{"min": [0.0, 0.0], "max": [0.3, 0.6], "open_top": true}}}}, "contact": {contact}}}],
      "end_time": 1.0,
      "numerics": {{"sph": {{"coefh": {coefh}}}}}
    }}"#
    )
}

fn check(ratio: f64, coefh: f64, contact: &str, check_pressure: bool) {
    let scene = scene::<2>(&scene_json(ratio, coefh, contact));
    let mut s = solver(&scene);
    assert!(
        s.stages()
            .iter()
            .any(|st| format!("{st:?}").contains("Multi")),
        "the scene must run the multiphase pass"
    );
    let st0 = s.store();
    let top_row: Vec<u32> = (0..st0.len())
        .filter(|&i| st0.phase[i] == Phase::Soil && st0.position[i][1] > H_HEAVY - DP)
        .map(|i| st0.id[i])
        .collect();
    let interface_height = |s: &landslide_sph::Sph<2>| {
        let st = s.store();
        let ys: Vec<f64> = (0..st.len())
            .filter(|&i| top_row.contains(&st.id[i]))
            .map(|i| st.position[i][1])
            .collect();
        ys.iter().sum::<f64>() / ys.len() as f64
    };
    let y0 = interface_height(&s);
    let mut t = 0.0;
    advance(&mut s, &mut t, 1.0);
    let st = s.store();
    let idx = moving(&s);
    let rho_h = 1000.0 * ratio;
    let bottom: Vec<usize> = idx
        .iter()
        .copied()
        .filter(|&i| st.position[i][1] < DP)
        .collect();
    let p_bottom = bottom.iter().map(|&i| st.pressure[i]).sum::<f64>() / bottom.len() as f64;
    let z_row = bottom.iter().map(|&i| st.position[i][1]).sum::<f64>() / bottom.len() as f64;
    let p_ref = 1000.0 * G * H_LIGHT + rho_h * G * (H_HEAVY - z_row);
    let rms = (idx
        .iter()
        .map(|&i| st.velocity[i].norm_squared())
        .sum::<f64>()
        / idx.len() as f64)
        .sqrt();
    let dy = interface_height(&s) - y0;
    let v_tol = 0.01 * (G * DP).sqrt();
    println!(
        "ratio {ratio}, coefh {coefh}, walls {contact}: bottom p {p_bottom:.1} vs {p_ref:.1} ({:+.3} %), interface moved {:+.3} dp, \
         rms speed {rms:.2e} (tol {v_tol:.2e})",
        100.0 * (p_bottom / p_ref - 1.0),
        dy / DP
    );
    if check_pressure {
        assert!((p_bottom - p_ref).abs() < 0.01 * p_ref, "bottom pressure");
    }
    assert!(dy.abs() < 0.25 * DP, "interface moved {dy}");
    assert!(rms < v_tol, "rms speed {rms}");
}

#[test]
fn heavy_layer_under_light_rests_over_density_ratios_1_3_to_2_7() {
    for ratio in [1.3, 2.0, 2.7] {
        check(ratio, 1.5, r#""no_slip""#, true);
    }
}

/// The default kernel, and each wall contact (no-slip, free-slip, Coulomb friction 0.4).
#[test]
fn interface_rests_at_the_default_kernel() {
    for (ratio, contact) in [
        (1.3, r#""no_slip""#),
        (2.0, r#""free_slip""#),
        (2.7, r#"{"friction": {"coefficient": 0.4}}"#),
    ] {
        check(ratio, 1.0, contact, false);
    }
}
