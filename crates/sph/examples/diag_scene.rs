//! Diagnostic run of a scene file with the SPH solver: prints, every `every` steps, the time
//! step, the fastest moving particle (speed, position, pressure) and the lowest moving particle.
//! `cargo run --release -p landslide-sph --example diag_scene -- scene.json steps [every] [id] [from]`
//! (with `id`, that particle is printed instead of the fastest one, with its kernel support,
//! acceleration and velocity gradient; with `from`, nothing is printed before t = from).
//! Steps land on the scene's output times as `landslide run` does, so a run is reproduced step
//! for step.

use landslide_core::driver::step_towards;
use landslide_core::{parse_scene_str, seed_particles, Phase, SceneSource, Solver};
use landslide_sph::Sph;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .expect("usage: diag_scene scene.json steps [every] [id]");
    let steps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let every: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    // Optional stable id to follow instead of the fastest particle.
    let follow: Option<u64> = args.get(4).and_then(|s| s.parse().ok());
    let from: f64 = args.get(5).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let text = std::fs::read_to_string(path).expect("read scene");
    let src = SceneSource::new(path, ".");
    let scene = parse_scene_str(&text, &src)
        .expect("parse")
        .validate::<2>(&src)
        .expect("validate");
    let store = seed_particles(&scene).expect("seed");
    let mut s = Sph::<2>::new(&scene, store).expect("sph");
    println!(
        "h {} c {} walls {}",
        s.h(),
        s.sound_speed(),
        s.wall_particles()
    );
    let interval = scene.output.interval;
    let mut next_output = 1.0;
    let mut t = 0.0;
    for k in 0..steps {
        // Same landing rule as the driver.
        let dt_stable = s.stable_dt();
        let (dt, lands) = step_towards(next_output * interval - t, dt_stable);
        if let Err(e) = s.step(dt) {
            println!("step {k}: {e}");
            break;
        }
        if lands {
            t = next_output * interval;
            next_output += 1.0;
        } else {
            t += dt;
        }
        if k % every == 0 && t >= from {
            let st = s.store();
            let mut best = (0.0, 0usize);
            for i in 0..st.len() {
                if st.phase[i] != Phase::Boundary {
                    let v = st.velocity[i].norm();
                    if v > best.0 {
                        best = (v, i);
                    }
                }
            }
            let i = match follow {
                Some(id) => (0..st.len())
                    .find(|&k| st.id[k] as u64 == id)
                    .unwrap_or(best.1),
                None => best.1,
            };
            let best = (st.velocity[i].norm(), i);
            let sig = st.stress.as_ref().map(|s| s[i]);
            println!(
                "step {k} t {t:.4} dt {dt:.3e} vmax {:.3} at {:?} id {} p {:.3e} rho {:.1} sig {:?}",
                best.0,
                st.position[i].as_slice(),
                st.id[i],
                st.pressure[i],
                st.density[i],
                sig.map(|m| [m[(0, 0)], m[(1, 1)], m[(0, 1)], m[(2, 2)]])
            );
            if follow.is_some() {
                let d = &s.derivatives()[i];
                println!(
                    "    support {:.3} acc {:?} L {:?}",
                    d.support,
                    d.acc.as_slice(),
                    s.velocity_gradients()[i].as_slice()
                );
            }
        }
    }
}
