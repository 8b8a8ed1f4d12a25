//! Cost of a two-phase step against a dry one of the same points, side by side in one run:
//! `cargo run --release -p landslide-mpm --example water_step_cost -- [DP] [STEPS] [ROUNDS]`.
//!
//! The scene is a soil block under still water in a box (the submerged column's layout).
//! The two-phase run has the soil saturated (`pore_water`: solid and water fields on the
//! grid, drag, pore pressure); the dry run is the same scene with `pore_water` removed, so
//! the same points (soil and water) and grid, one field. Both run STEPS steps at the same dt
//! (the smaller of their stable steps), alternated ROUNDS times, and the best round of each
//! is quoted as particle-steps/s (this machine is shared and noisy). Target (issue 15): the
//! two-phase step costs at most 2× the dry one.

use landslide_core::{load_scene_str, seed_particles, AnyScene, SceneSource, Solver};
use landslide_mpm::Mpm;

fn scene(dp: f64, saturated: bool) -> String {
    let pore = if saturated {
        r#""pore_water": { "porosity": 0.4, "hydraulic_conductivity": 1e-4 },"#
    } else {
        ""
    };
    format!(
        r#"{{
        "name": "water-step-cost", "dimension": 2, "gravity": [0.0, -9.81], "dp": {dp},
        "domain": {{ "min": [-0.05, -0.05], "max": [0.55, 0.35] }},
        "materials": {{
            "water": {{ "density": 1000.0, "rheology": {{ "law": "newtonian", "viscosity": 0.001 }} }},
            "sand": {{ "density": 2000.0, {pore}
                      "rheology": {{ "law": "mohr_coulomb", "young_modulus": 2e6, "poisson_ratio": 0.3,
                                     "cohesion": 0.0, "friction_angle": 33.0, "dilatancy_angle": 0.0 }} }}
        }},
        "bodies": [{{ "name": "column", "material": "sand", "phase": "soil",
                      "shape": {{ "box": {{ "min": [0.0, 0.0], "max": [0.15, 0.15] }} }} }}],
        "water": {{ "material": "water", "level": 0.25, "region": {{ "min": [0.0, 0.0], "max": [0.5, 0.3] }} }},
        "boundaries": [{{ "name": "box", "geometry": {{ "container": {{ "min": [0.0, 0.0], "max": [0.5, 0.3], "open_top": true }} }},
                          "contact": "free_slip" }}],
        "end_time": 1.0
    }}"#
    )
}

fn build(dp: f64, saturated: bool) -> Mpm<2> {
    let text = scene(dp, saturated);
    let AnyScene::Two(s) =
        load_scene_str(&text, &SceneSource::new("cost.json", ".")).expect("scene")
    else {
        panic!("2D scene");
    };
    let store = seed_particles(&s).expect("seed");
    Mpm::new(&s, store).expect("mpm")
}

/// Wall seconds of `steps` steps of `dt`.
fn time_steps(mpm: &mut Mpm<2>, dt: f64, steps: usize) -> f64 {
    let wall = std::time::Instant::now();
    for _ in 0..steps {
        mpm.step(dt).expect("step");
    }
    wall.elapsed().as_secs_f64()
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let dp: f64 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(0.0025);
    let steps: usize = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(300);
    let rounds: usize = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(3);
    let mut two = build(dp, true);
    let mut dry = build(dp, false);
    assert!(two.two_phase().is_some() && dry.two_phase().is_none());
    let n = two.store().len();
    assert_eq!(n, dry.store().len(), "same points");
    let dt = two.stable_dt().min(dry.stable_dt());
    let (mut best_two, mut best_dry) = (f64::INFINITY, f64::INFINITY);
    for r in 0..rounds {
        let t_dry = time_steps(&mut dry, dt, steps);
        let t_two = time_steps(&mut two, dt, steps);
        println!(
            "round {r}: dry {:.3} M particle-steps/s, two-phase {:.3} M particle-steps/s",
            n as f64 * steps as f64 / t_dry / 1e6,
            n as f64 * steps as f64 / t_two / 1e6
        );
        best_dry = best_dry.min(t_dry);
        best_two = best_two.min(t_two);
    }
    let rate = |t: f64| n as f64 * steps as f64 / t / 1e6;
    println!(
        "points {n}, dt {dt:.3e} s, {steps} steps x {rounds} rounds, threads {}: dry {:.3} M particle-steps/s, two-phase {:.3} M particle-steps/s, two-phase step = {:.2} x dry step (target <= 2)",
        rayon::current_num_threads(),
        rate(best_dry),
        rate(best_two),
        best_two / best_dry
    );
}
