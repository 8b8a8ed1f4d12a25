//! A saturated soil column under still water, started from the two-phase geostatic state
//! (`geostatic.rs`), stays at rest for 10⁴ steps with the hydrostatic pore pressure and the
//! buoyant effective stress.
//!
//! References (WATER.md "Initial state"; Terzaghi's effective stress):
//! * pore pressure `p_w = ρ_w g (H_w − z)`, H_w the still-water level;
//! * vertical effective stress `σ′_v = (ρ_sat − ρ_w) g (H − z)`, H the soil's top.
//!
//! Tolerances, fixed beforehand: every point within 1 % (p_w) and 3 % (σ′_v) of the value at
//! the column's base after 10⁴ steps; no drift: the fastest point below 1 mm/s and the
//! base's pore pressure within 1 % of its initial value. A range: column heights 0.3–0.6 m,
//! free water 2 dp to 0.2 m above it, an elastoplastic (Mohr–Coulomb) and a viscoplastic
//! (Coulomb yield, EOS skeleton) soil, porosity 0.3–0.45.

mod common;

use common::{build, scene2};
use landslide_core::{Phase, Solver};

const G: f64 = 9.81;
const RHO_W: f64 = 1000.0;

struct Column {
    height: f64,
    water_above: f64,
    porosity: f64,
    rho_sat: f64,
    law: &'static str,
}

fn scene(c: &Column) -> String {
    let dp = 0.02;
    let level = c.height + c.water_above;
    format!(
        r#"{{
        "name": "saturated-column", "dimension": 2, "gravity": [0.0, -{G}], "dp": {dp},
        "domain": {{ "min": [-0.1, -0.1], "max": [0.3, {top}] }},
        "materials": {{
            "water": {{ "density": {RHO_W}, "rheology": {{ "law": "newtonian", "viscosity": 0.001 }} }},
            "soil": {{ "density": {rho}, "pore_water": {{ "porosity": {n}, "hydraulic_conductivity": 1e-4 }},
                      "rheology": {law} }}
        }},
        "bodies": [{{ "name": "column", "shape": {{ "box": {{ "min": [0.0, 0.0], "max": [0.2, {h}] }} }},
                      "material": "soil", "phase": "soil" }}],
        "water": {{ "material": "water", "level": {level}, "region": {{ "min": [0.0, 0.0], "max": [0.2, {top}] }} }},
        "boundaries": [{{ "name": "box", "geometry": {{ "container": {{ "min": [0.0, 0.0], "max": [0.2, {top}], "open_top": true }} }},
                          "contact": "free_slip" }}],
        "end_time": 1.0
    }}"#,
        top = level + 0.2,
        rho = c.rho_sat,
        n = c.porosity,
        h = c.height,
        law = c.law,
    )
}

const MOHR_COULOMB: &str = r#"{ "law": "mohr_coulomb", "young_modulus": 1e7, "poisson_ratio": 0.3,
    "cohesion": 0.0, "friction_angle": 30.0, "dilatancy_angle": 0.0 }"#;
const COULOMB_YIELD: &str = r#"{ "law": "coulomb_yield", "cohesion": 0.0, "friction_angle": 30.0,
    "regularisation": 100.0, "max_viscosity": 500.0 }"#;

/// (max |p_w − ref| / ref_base, max |σ′_v − ref| / ref_base, fastest point, base p_w).
fn errors(mpm: &landslide_mpm::Mpm<2>, c: &Column) -> (f64, f64, f64, f64) {
    let s = mpm.store();
    let level = c.height + c.water_above;
    let pw = s.pore_pressure.as_ref().unwrap();
    let sig = s.stress.as_ref().unwrap();
    let (p_base, s_base) = (RHO_W * G * level, (c.rho_sat - RHO_W) * G * c.height);
    let (mut ep, mut es, mut vmax, mut base) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for i in 0..s.len() {
        vmax = vmax.max(s.velocity[i].norm());
        if s.phase[i] != Phase::Soil {
            continue;
        }
        let z = s.position[i][1];
        ep = ep.max((pw[i] - RHO_W * G * (level - z)).abs() / p_base);
        es = es.max((-sig[i][(1, 1)] - (c.rho_sat - RHO_W) * G * (c.height - z)).abs() / s_base);
        base = base.max(pw[i]);
    }
    (ep, es, vmax, base)
}

#[test]
fn saturated_column_stays_hydrostatic_and_geostatic_for_ten_thousand_steps() {
    let cases = [
        Column {
            height: 0.5,
            water_above: 0.1,
            porosity: 0.4,
            rho_sat: 2000.0,
            law: MOHR_COULOMB,
        },
        Column {
            height: 0.3,
            water_above: 0.04,
            porosity: 0.3,
            rho_sat: 2150.0,
            law: MOHR_COULOMB,
        },
        Column {
            height: 0.6,
            water_above: 0.2,
            porosity: 0.45,
            rho_sat: 1900.0,
            law: MOHR_COULOMB,
        },
        Column {
            height: 0.4,
            water_above: 0.1,
            porosity: 0.42,
            rho_sat: 1950.0,
            law: COULOMB_YIELD,
        },
    ];
    for c in &cases {
        let mut mpm = build(&scene2(&scene(c)));
        let (ep0, es0, _, base0) = errors(&mpm, c);
        for _ in 0..10_000 {
            let dt = mpm.stable_dt();
            mpm.step(dt).expect("step");
        }
        let (ep, es, vmax, base) = errors(&mpm, c);
        println!(
            "H = {} m, water above {} m, n = {}, {}: p_w err {ep0:.2e} -> {ep:.2e}, sigma'_v err {es0:.2e} -> {es:.2e}, v_max {vmax:.2e} m/s, base p_w {base0:.1} -> {base:.1} Pa",
            c.height,
            c.water_above,
            c.porosity,
            if c.law == MOHR_COULOMB { "Mohr-Coulomb" } else { "Coulomb yield" }
        );
        assert!(
            ep < 0.01,
            "pore pressure off hydrostatic by {ep:.3e} of the base value"
        );
        assert!(
            es < 0.03,
            "effective stress off geostatic by {es:.3e} of the base value"
        );
        assert!(vmax < 1e-3, "column moves at {vmax:.3e} m/s");
        assert!(
            (base - base0).abs() < 0.01 * base0,
            "base pore pressure drifted {base0} -> {base}"
        );
    }
}
