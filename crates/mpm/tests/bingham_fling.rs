//! No material point of the Aso Bridge slide (paper 001's Bingham soil on the shipped terrain,
//! `benchmarks/cases/aso-bridge-2d.json`, dp 3.5 m) may move faster than free fall from the
//! crown (regression: points at the sparse front were flung at 72 m/s at dp 3.5 and 109 m/s at
//! dp 1.75 and left the domain; crate docs of the bulk viscosity in `solver`, README).
//!
//! Reference: energy. The slide is dissipative (Bingham, no-slip terrain), so no point can have
//! more kinetic energy per unit mass than the whole drop from the crown (z = 235 m) to the
//! lowest terrain point (the gorge floor, z = 0): `|v| ≤ √(2 g · 235 m)` = 67.87 m/s. The mass-
//! mean speed peaks at ~18 m/s (paper 001: 14.1 m/s), so the bound is generous.
//! Tolerance, set before running: none beyond the bound itself. A floor on the peak mass-mean
//! speed (≥ 10 m/s) keeps a fix from passing by stopping the slide.
//! Measured (dev profile, this loop): peak point speed 83.4 m/s at t = 16.9 s with
//! `MPM_NUM='{"bulk_viscosity":0}'` (bit-identical to the solver before the fix), 47.8 m/s at t = 17.3 s with the default b1 = 1.

mod common;
use common::*;
use landslide_core::{parse_scene_str, seed_particles, AnyScene, SceneSource, Solver};
use landslide_mpm::Mpm;

const T_END: f64 = 19.0;
const G: f64 = 9.8;
const DROP: f64 = 235.0;

#[test]
fn no_point_outruns_free_fall_from_the_crown() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../benchmarks/cases/aso-bridge-2d.json");
    let text = std::fs::read_to_string(&path).expect("shipped scene");
    let source = SceneSource::of_path(&path);
    let mut file = parse_scene_str(&text, &source).expect("parse");
    file.dp = 3.5;
    let scene = match file.validate_any(&source).expect("valid") {
        AnyScene::Two(s) => s,
        AnyScene::Three(_) => unreachable!(),
    };
    let scene = with_env_numerics(&scene);
    let mut mpm = Mpm::new(&scene, seed_particles(&scene).expect("seed")).expect("mpm");
    let (mut peak, mut peak_t, mut peak_mean) = (0.0f64, 0.0, 0.0f64);
    run_until(&mut mpm, T_END, |t, m| {
        let v = m
            .store()
            .velocity
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max);
        if v > peak {
            (peak, peak_t) = (v, t);
        }
        peak_mean = peak_mean.max(mean(m, |i| m.store().velocity[i].norm()));
    });
    let bound = (2.0 * G * DROP).sqrt();
    println!(
        "peak point speed {peak:.2} m/s at t = {peak_t:.3} s (bound {bound:.2}); peak mass-mean speed {peak_mean:.2} m/s"
    );
    assert!(
        peak <= bound,
        "a point reached {peak:.2} m/s at t = {peak_t:.3} s, faster than free fall from the crown ({bound:.2} m/s)"
    );
    assert!(
        peak_mean >= 10.0,
        "peak mass-mean speed {peak_mean:.2} m/s: the slide must still run"
    );
}
