//! Diagnose material points that gain kinetic energy from nowhere (the "fling" of a few
//! points off a Bingham mass).
//!
//! `cargo run --release -p landslide-mpm --example diag_fling -- SCENE.json DP [ID T0 T1]`
//!
//! Without ID: every 0.5 s, the largest point speed, the largest specific energy gain
//! `e_p = ½|v_p|² − g·(z0_p − z_p)` (J/kg; a point can gain some through its neighbours'
//! stress, but not hundreds of J/kg while it is alone), and the points they belong to.
//! With ID: for every step with T0 ≤ t ≤ T1, that point's state and its stencil's nodes
//! (mass relative to a full node ρ dx^D, f/m, interpolated and final velocities).
//! With `BOX=x0,x1,z0,z1,T`: the points in that box at the first step at or after T (cell,
//! pressure, velocity), to see how a sparse region's pressures and velocities scatter.
//! The time stepping lands on the scene's output times like the driver does.

use landslide_core::driver::step_towards;
use landslide_core::{parse_scene_str, seed_particles, AnyScene, SceneSource, Solver};
use landslide_mpm::shape::Shape1;
use landslide_mpm::{Mpm, ShapeKind};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let path = a.get(1).expect("usage: diag_fling SCENE DP [ID T0 T1]");
    let dp: f64 = a.get(2).and_then(|s| s.parse().ok()).expect("DP");
    let watch: Option<u32> = a.get(3).and_then(|s| s.parse().ok());
    let t0: f64 = a.get(4).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let t1: f64 = a
        .get(5)
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::INFINITY);
    let text = std::fs::read_to_string(path).expect("read scene");
    let source = SceneSource::of_path(std::path::Path::new(path));
    let mut file = parse_scene_str(&text, &source).expect("parse");
    file.dp = dp;
    let scene = match file.validate_any(&source).expect("valid") {
        AnyScene::Two(s) => s,
        AnyScene::Three(_) => panic!("2D scenes only"),
    };
    let mut mpm = Mpm::new(&scene, seed_particles(&scene).expect("seed")).expect("mpm");
    let dx = mpm.cell_size();
    let g = scene.gravity.norm();
    let rho0 = scene.materials.first().map(|m| m.density).unwrap_or(1.0);
    let full_node = rho0 * dx * dx;
    let shape = Shape1::new(ShapeKind::Gimp, dp, dx);
    let interval = scene.output.interval;
    let (mut t, mut step, mut next_out, mut next_print) = (0.0f64, 0u64, 1u64, 0.5f64);
    let mut peak = (0.0f64, 0.0f64, 0u32); // speed, time, id
    while t < scene.end_time - 1e-9 {
        let target = (next_out as f64 * interval).min(scene.end_time);
        let dts = mpm.stable_dt();
        let (dt, lands) = step_towards(target - t, dts);
        let res = mpm.step(dt);
        step += 1;
        t = if lands { target } else { t + dt };
        if lands {
            next_out += 1;
        }
        let s = mpm.store();
        if let Err(e) = res {
            println!("t = {t:.4} step {step}: {e}");
            break;
        }
        let mut vmax = (0.0f64, 0usize);
        let mut emax = (f64::NEG_INFINITY, 0usize);
        for p in 0..s.len() {
            let v = s.velocity[p].norm();
            if v > vmax.0 {
                vmax = (v, p);
            }
            let e = 0.5 * v * v - g * (s.initial_position[p][1] - s.position[p][1]);
            if e > emax.0 {
                emax = (e, p);
            }
        }
        if let Ok(b) = std::env::var("BOX") {
            let b: Vec<f64> = b.split(',').map(|x| x.parse().unwrap()).collect();
            if t >= b[4] && t < b[4] + dt * 0.99 {
                let mut rows: Vec<(i64, i64, f64, f64, f64, u32)> = (0..s.len())
                    .filter(|&p| {
                        let x = s.position[p];
                        x[0] >= b[0] && x[0] <= b[1] && x[1] >= b[2] && x[1] <= b[3]
                    })
                    .map(|p| {
                        let x = s.position[p];
                        (
                            (x[0] / dx).floor() as i64,
                            (x[1] / dx).floor() as i64,
                            s.pressure[p],
                            s.velocity[p][0],
                            s.velocity[p][1],
                            s.id[p],
                        )
                    })
                    .collect();
                rows.sort_by_key(|r| (r.1, r.0));
                for r in rows {
                    println!(
                        "cell ({:4},{:3}) p {:10.3e} v ({:7.2},{:7.2}) id {}",
                        r.0, r.1, r.2, r.3, r.4, r.5
                    );
                }
            }
        }
        if vmax.0 > peak.0 {
            peak = (vmax.0, t, s.id[vmax.1]);
        }
        if watch.is_none() && t >= next_print - 1e-9 {
            next_print += 0.5;
            let (p, q) = (vmax.1, emax.1);
            println!(
                "t {t:6.2}  vmax {:6.2} id {:4} at ({:7.2},{:7.2})  emax {:8.1} J/kg id {:4} |v| {:6.2} at ({:7.2},{:7.2}) J {:.3}",
                vmax.0,
                s.id[p],
                s.position[p][0],
                s.position[p][1],
                emax.0,
                s.id[q],
                s.velocity[q].norm(),
                s.position[q][0],
                s.position[q][1],
                s.volume[q] / (dp * dp)
            );
        }
        if let Some(id) = watch {
            if t >= t0 && t <= t1 {
                let p = s.id.iter().position(|&i| i == id).expect("id");
                let x = s.position[p];
                let v = s.velocity[p];
                let sig = s.stress.as_ref().map(|st| st[p]).unwrap_or_default();
                // Other points within 1.5 dx (neighbours sharing nodes).
                let nb = s
                    .position
                    .iter()
                    .filter(|y| (*y - x).norm() < 1.5 * dx)
                    .count()
                    - 1;
                println!(
                    "step {step} t {t:.4} dt {dt:.2e} x ({:.3},{:.3}) v ({:.3},{:.3}) |v| {:.3} e {:.1} J {:.4} p {:.3e} sxx {:.3e} syy {:.3e} sxy {:.3e} nb {nb}",
                    x[0],
                    x[1],
                    v[0],
                    v[1],
                    v.norm(),
                    0.5 * v.norm_squared() - g * (s.initial_position[p][1] - x[1]),
                    s.volume[p] / (dp * dp),
                    s.pressure[p],
                    sig[(0, 0)],
                    sig[(1, 1)],
                    sig[(0, 1)]
                );
                let grid = mpm.grid();
                let lay = &grid.layout;
                let ax = [shape.eval(x[0] / dx), shape.eval(x[1] / dx)];
                for i in 0..3 {
                    for j in 0..3 {
                        let w = ax[0].w[i] * ax[1].w[j];
                        if w == 0.0 {
                            continue;
                        }
                        let gi = ax[0].base + i as i64 - lay.lo[0];
                        let gj = ax[1].base + j as i64 - lay.lo[1];
                        let k = gi as usize * lay.stride[0] + gj as usize * lay.stride[1];
                        let n = &grid.nodes[k];
                        let f_m = if n.mass > 0.0 {
                            n.force / n.mass
                        } else {
                            n.force * 0.0
                        };
                        println!(
                            "   node ({:4},{:4}) w {:.3} m/m_full {:.4} f/m ({:9.2},{:9.2}) v_old ({:7.2},{:7.2}) v_final ({:7.2},{:7.2})",
                            ax[0].base + i as i64,
                            ax[1].base + j as i64,
                            w,
                            n.mass / full_node,
                            f_m[0],
                            f_m[1],
                            n.velocity_old[0],
                            n.velocity_old[1],
                            n.velocity[0],
                            n.velocity[1]
                        );
                    }
                }
            }
            if t > t1 {
                break;
            }
        }
    }
    println!(
        "peak particle speed {:.2} m/s at t = {:.3} s (id {})",
        peak.0, peak.1, peak.2
    );
}
