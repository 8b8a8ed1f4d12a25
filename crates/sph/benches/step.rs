//! Particle-steps per second of one full SPH step (every stage of `Sph::step`: binning and
//! reordering, EOS, interaction passes, integration, checks), at 1 and 2 threads side by side.
//!
//! Cases:
//! * `dam-break-2d` — the shipped `benchmarks/cases/dam-break-2d.json` (DualSPHysics' geometry:
//!   1 m × 2 m water column at the left wall of a 4 m tank, free-slip walls, h = √2·dp,
//!   CFL 0.2) at dp 0.01 (≈ 20k fluid particles) with `verlet` (one force pass a step, as
//!   DualSPHysics' benchmark run) and the default `symplectic` (two passes a step).
//! * `dam-break-3d` — the same column in 3D (0.5 m × 0.3 m × 1 m at the left of a 2 m long,
//!   0.3 m wide tank) at dp 0.02 (≈ 19k fluid particles), Verlet.
//!
//! The state is first advanced 200 steps so the column is moving and the neighbour counts are
//! those of a running case. Elements (criterion's `thrpt`) = all particles including walls,
//! so the throughput line is particle-steps/s.
//!
//! Run: `cargo bench -p landslide-sph --bench step`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use landslide_core::{parse_scene_str, seed_particles, SceneSource, Solver};
use landslide_sph::Sph;
use std::time::Duration;

const DAM_BREAK_2D: &str = include_str!("../../../benchmarks/cases/dam-break-2d.json");

const DAM_BREAK_3D: &str = r#"{
  "name": "dam-break-3d", "dimension": 3, "gravity": [0.0, 0.0, -9.81], "dp": 0.02,
  "domain": {"min": [-0.1, -0.1, -0.1], "max": [2.1, 0.4, 1.1]},
  "materials": {"water": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
  "bodies": [{"shape": {"box": {"min": [0.0, 0.0, 0.0], "max": [0.5, 0.3, 1.0]}}, "material": "water", "phase": "water"}],
  "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0, 0.0], "max": [2.0, 0.3, 1.2], "open_top": true}}, "contact": "free_slip"}],
  "end_time": 1.0
}"#;

/// The scene text with `dp` and `numerics.sph.integrator` replaced.
fn with_numerics(json: &str, dp: f64, integrator: &str) -> String {
    let mut v: serde_json::Value = serde_json::from_str(json).expect("case JSON");
    v["dp"] = serde_json::json!(dp);
    v["numerics"] = serde_json::json!({"sph": {"integrator": integrator}});
    v.to_string()
}

fn solver<const D: usize>(json: &str) -> Sph<D> {
    let src = SceneSource::new("bench.json", ".");
    let scene = parse_scene_str(json, &src)
        .unwrap()
        .validate::<D>(&src)
        .unwrap();
    let store = seed_particles(&scene).unwrap();
    Sph::new(&scene, store).unwrap()
}

fn run_case<const D: usize>(c: &mut Criterion, name: &str, json: &str) {
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut s = pool.install(|| {
            let mut s = solver::<D>(json);
            for _ in 0..200 {
                let dt = s.stable_dt();
                s.step(dt).unwrap();
            }
            s
        });
        let n = s.store().len() as u64;
        let mut g = c.benchmark_group(format!("sph_step/{name}"));
        g.throughput(Throughput::Elements(n));
        g.sample_size(10)
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(4));
        g.bench_function(format!("{n}_particles/threads{threads}"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let dt = s.stable_dt();
                    s.step(dt).unwrap();
                })
            })
        });
        g.finish();
    }
}

fn bench(c: &mut Criterion) {
    for integ in ["verlet", "symplectic"] {
        let json = with_numerics(DAM_BREAK_2D, 0.01, integ);
        run_case::<2>(c, &format!("dam-break-2d/dp0.01/{integ}"), &json);
    }
    // The issue's second resolution (≈ 82k fluid particles), Verlet as DualSPHysics.
    let json = with_numerics(DAM_BREAK_2D, 0.005, "verlet");
    run_case::<2>(c, "dam-break-2d/dp0.005/verlet", &json);
    let json = with_numerics(DAM_BREAK_3D, 0.02, "verlet");
    run_case::<3>(c, "dam-break-3d/dp0.02/verlet", &json);
}

criterion_group!(benches, bench);
criterion_main!(benches);
