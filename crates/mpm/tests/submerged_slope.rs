//! The submerged cohesionless slope: a layer of saturated sand (c = 0, φ = 35°, drained:
//! k = 1e-3 m/s) of uniform thickness on a rough (no-slip) slope of angle θ, under still water.
//!
//! Reference (the infinite slope, e.g. Lambe & Whitman 1969 §24; under still water the
//! effective normal and shear stresses on a slope-parallel plane at depth d are
//! `ρ′ g d cos²θ` and `ρ′ g d sinθ cosθ`, so the buoyant weight cancels and the factor of
//! safety is `tanφ/tanθ` as for a dry slope): the layer holds for tanθ < tanφ and flows
//! for tanθ > tanφ. A total-stress strength (the water pressure counted as confinement) would
//! hold it at every angle here, so the test also checks Terzaghi's principle in the law.
//!
//! Measured on the middle third of the layer (away from its ends: the upper end rests against
//! a riser of the terrain, the lower one is a free face that slumps whatever θ), the mean
//! down-slope speed after 0.5 s. Criteria, fixed beforehand: holds: below 5 mm/s; flows: above
//! 20 mm/s (the rigid-block estimate `(ρ′/ρ_sat) g (sinθ − cosθ tanφ) t` is 0.25 m/s at 40°).
//! A range: θ = 25° and 30° (hold), 40° and 45° (flow).
//!
//! **Ignored: it fails today, for two reasons measured (crates/mpm/WATER_RESULTS.md).** The
//! saturated layer locks: after 0.5 s it moves at 2.5, 0.5 and 1.3 mm/s at θ = 25°, 30° and
//! 40° (k = 1e-3; 2.2 mm/s at 40° with k = 1 m/s, so not the drag), with the pore pressure in
//! a cell checkerboard (−495 to +18 kPa against 5 kPa hydrostatic) and σ′ = 0 at every other
//! point. And the dry control of this geometry (the same layer without water) does not
//! hold at 30°: 0.12 m/s (dp 0.02) and 0.16 m/s (dp 0.01) after 0.5 s, against 0.40 and
//! 0.59 m/s at 40°, so the layer with a free toe is not a hold/flow discriminator either and
//! needs a different set-up (a longer layer, or a toe supported against a wall).

mod common;

use common::{build, scene2};
use landslide_core::{Phase, Solver};

const PHI: f64 = 35.0;
const DP: f64 = 0.02;
const THICK: f64 = 0.08;
/// Along-slope lengths (m): the slope, and the layer on it from its top.
const SLOPE: f64 = 0.8;
const LAYER: f64 = 0.6;

fn scene(theta_deg: f64) -> String {
    let th = theta_deg.to_radians();
    let (c, s) = (th.cos(), th.sin());
    let y0 = SLOPE * s + 0.1;
    let (x1, y1) = (SLOPE * c, y0 - SLOPE * s);
    let x_end = x1 + 0.3;
    let rise = THICK / c;
    let level = y0 + rise + 2.0 * DP;
    let top = level + 0.2;
    // The layer: vertical ends (the upper one on the terrain's riser at x = 0).
    let (lx, ly) = (LAYER * c, -LAYER * s);
    format!(
        r#"{{
        "name": "submerged-slope", "dimension": 2, "gravity": [0.0, -9.81], "dp": {DP},
        "domain": {{ "min": [-0.1, -0.1], "max": [{xd}, {td}] }},
        "materials": {{
            "water": {{ "density": 1000.0, "rheology": {{ "law": "newtonian", "viscosity": 0.001 }} }},
            "sand": {{ "density": 1950.0, "pore_water": {{ "porosity": 0.42, "hydraulic_conductivity": 1e-3 }},
                      "rheology": {{ "law": "mohr_coulomb", "young_modulus": 2e6, "poisson_ratio": 0.3,
                                     "cohesion": 0.0, "friction_angle": {PHI}, "dilatancy_angle": 0.0 }} }}
        }},
        "bodies": [{{ "name": "layer", "material": "sand", "phase": "soil", "shape": {{ "polygon": {{ "vertices":
            [[0.0, {y0}], [{lx}, {yl}], [{lx}, {ylt}], [0.0, {yt}]] }} }} }}],
        "water": {{ "material": "water", "level": {level}, "region": {{ "min": [0.0, 0.0], "max": [{x_end}, {top}] }} }},
        "boundaries": [{{ "name": "bed", "contact": "no_slip", "geometry": {{ "polyline": {{ "points":
            [[0.0, {top}], [0.0, {y0}], [{x1}, {y1}], [{x_end}, {y1}], [{x_end}, {top}]] }} }} }}],
        "end_time": 0.5,
        "numerics": {{ "mpm": {{ "damping": 0.1 }} }}
    }}"#,
        xd = x_end + 0.1,
        td = top + 0.1,
        yl = y0 + ly,
        ylt = y0 + ly + rise,
        yt = y0 + rise,
    )
}

/// Mean down-slope speed (m/s) of the middle third of the layer.
fn middle_speed(mpm: &landslide_mpm::Mpm<2>, theta_deg: f64) -> f64 {
    let th = theta_deg.to_radians();
    let down = nalgebra::Vector2::new(th.cos(), -th.sin());
    let s = mpm.store();
    let (mut sum, mut count) = (0.0, 0.0);
    for i in 0..s.len() {
        let x0 = s.initial_position[i][0] / th.cos();
        if s.phase[i] == Phase::Soil && x0 > LAYER / 3.0 && x0 < 2.0 * LAYER / 3.0 {
            sum += s.velocity[i].dot(&down);
            count += 1.0;
        }
    }
    sum / count
}

#[test]
#[ignore = "fails: the two-phase layer locks, and the dry control flows at 30° (module docs)"]
fn submerged_slope_holds_below_the_friction_angle_and_flows_above() {
    for (theta, holds) in [(25.0, true), (30.0, true), (40.0, false), (45.0, false)] {
        let mut mpm = build(&scene2(&scene(theta)));
        let mut t = 0.0;
        while t < 0.5 {
            let dt = mpm.stable_dt();
            mpm.step(dt).expect("step");
            t += dt;
        }
        let v = middle_speed(&mpm, theta);
        println!(
            "theta = {theta} deg, phi = {PHI} deg (tan ratio {:.2}): middle-third down-slope speed {v:.4} m/s after 0.5 s",
            theta.to_radians().tan() / PHI.to_radians().tan()
        );
        if holds {
            assert!(
                v.abs() < 5e-3,
                "theta {theta} should hold, moves at {v} m/s"
            );
        } else {
            assert!(v > 2e-2, "theta {theta} should flow, moves at {v} m/s");
        }
    }
}
