//! Cost of the soil–water terms: particle-steps per second of the shipped `rzadkiewicz-2d`
//! (saturated HBP sand + water: pore-pressure stages, multiphase pass, constitutive update of
//! the sand) side by side with the same scene made water-only (the sand body turned into water:
//! the same particles, the same tank, the standard pass), measured in alternating blocks so a
//! shared machine's drift hits both alike.
//!
//! `cargo run --release -p landslide-sph --example water_cost -- [dp] [steps a block] [blocks]
//! [threads]` (defaults 0.02, 200, 5, 2). Both runs first advance 300 steps (the slide is
//! moving, the neighbour counts are a running case's). Prints each block's rate, the medians
//! and their ratio (soil + water / water-only, per particle-step).

use landslide_core::{parse_scene_str, seed_particles, SceneSource, Solver};
use landslide_sph::Sph;
use std::time::Instant;

const CASE: &str = include_str!("../../../benchmarks/cases/rzadkiewicz-2d.json");

fn solver(json: &str) -> Sph<2> {
    let src = SceneSource::new("water_cost.json", ".");
    let scene = parse_scene_str(json, &src)
        .expect("parse")
        .validate::<2>(&src)
        .expect("validate");
    Sph::new(&scene, seed_particles(&scene).expect("seed")).expect("sph")
}

fn scenes(dp: f64) -> (String, String) {
    let mut soil: serde_json::Value = serde_json::from_str(CASE).expect("case");
    soil["dp"] = serde_json::json!(dp);
    let mut water = soil.clone();
    water["bodies"][0]["material"] = serde_json::json!("water");
    water["bodies"][0]["phase"] = serde_json::json!("water");
    water["materials"]
        .as_object_mut()
        .expect("materials")
        .remove("sand");
    water["probes"]["materials"] = serde_json::json!(["water"]);
    (soil.to_string(), water.to_string())
}

fn block(s: &mut Sph<2>, steps: usize) -> f64 {
    let t0 = Instant::now();
    for _ in 0..steps {
        let dt = s.stable_dt();
        s.step(dt).expect("step");
    }
    (s.store().len() * steps) as f64 / t0.elapsed().as_secs_f64()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |k: usize, d: f64| args.get(k).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (dp, steps, blocks, threads) = (
        arg(1, 0.02),
        arg(2, 200.0) as usize,
        arg(3, 5.0) as usize,
        arg(4, 2.0) as usize,
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        let (soil_json, water_json) = scenes(dp);
        let mut soil = solver(&soil_json);
        let mut water = solver(&water_json);
        println!(
            "dp {dp}: soil + water {} particles ({} stages), water-only {} particles ({} stages), {threads} threads",
            soil.store().len(),
            soil.stages().len(),
            water.store().len(),
            water.stages().len()
        );
        block(&mut soil, 300);
        block(&mut water, 300);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for k in 0..blocks {
            let ra = block(&mut soil, steps);
            let rb = block(&mut water, steps);
            println!(
                "block {k}: soil + water {:.3} M, water-only {:.3} M particle-steps/s",
                ra / 1e6,
                rb / 1e6
            );
            a.push(ra);
            b.push(rb);
        }
        for (name, s) in [("soil + water", &soil), ("water-only", &water)] {
            println!("{name}: stage seconds (all steps, warm-up included)");
            if let Some(serde_json::Value::Object(m)) = s.report().facts.get("stage_wall_seconds") {
                for (k, v) in m {
                    println!("  {:8.3}  {k}", v.as_f64().unwrap_or(0.0));
                }
            }
        }
        let (ma, mb) = (median(&mut a), median(&mut b));
        println!(
            "median: soil + water {:.3} M, water-only {:.3} M particle-steps/s; cost ratio (per particle-step) {:.3}",
            ma / 1e6,
            mb / 1e6,
            mb / ma
        );
    });
}
