//! The verification families: scenes with a known answer over a range of their parameters,
//! each metric with its reference, the reference's source and a tolerance fixed before any
//! run (issue 13's targets where it states them).

use super::outputs::{upward_crossings, RunOutputs};
use super::{Case, Metric, Tolerance};
use serde_json::{json, Value};

/// Family names, in the table's order.
pub const NAMES: &[&str] = &[
    "still-water",
    "dam-break",
    "granular-collapse",
    "slope-release",
    "elastic-bar",
    "bingham-channel",
];

const G: f64 = 9.81;

/// Every case of every family.
pub fn all() -> Vec<Case> {
    let mut v = Vec::new();
    for contact in ["free_slip", "no_slip"] {
        for (w, h, dp) in [(1.0, 0.5, 0.025), (0.4, 1.0, 0.025), (1.0, 1.0, 0.05)] {
            v.push(still_water(w, h, dp, contact));
        }
    }
    // Inviscid and scale-free: Z(T) is the same for every a at a fixed dp/a (measured: equal
    // to 4 digits at a = 0.25, 0.5, 1), so the range is over size and resolution.
    for (a, per) in [(0.5, 25.0), (1.0, 25.0), (1.0, 50.0)] {
        v.push(dam_break(a, per));
    }
    for a in [0.5, 1.0, 2.0, 3.0] {
        v.push(granular_collapse(a));
    }
    for (theta, mu) in [(20.0, 0.3), (30.0, 0.3), (40.0, 0.3), (40.0, 0.5)] {
        v.push(slope_release(theta, mu));
    }
    for (l, e) in [(0.5, 1.0e6), (1.0, 1.0e6), (1.0, 4.0e6)] {
        v.push(elastic_bar(l, e));
    }
    for (frac, dp) in [(0.2, 0.0125), (0.5, 0.0125), (0.8, 0.0125), (0.5, 0.00625)] {
        v.push(bingham_channel(frac, dp));
    }
    v
}

fn metric(
    quantity: impl Into<String>,
    reference: f64,
    source: &'static str,
    tolerance: Tolerance,
    measure: impl Fn(&RunOutputs) -> Result<f64, String> + Send + Sync + 'static,
) -> Metric {
    Metric {
        quantity: quantity.into(),
        reference,
        source,
        tolerance,
        measure: Box::new(measure),
    }
}

fn no_blow_up(out: &RunOutputs) -> Result<(), String> {
    if out.blew_up() {
        Err("the run blew up".into())
    } else {
        Ok(())
    }
}

/// Water at rest in a tank of width `w`, depth `h`, walls `contact`: after 1 s the pressure is
/// hydrostatic and the water still (issue 13's targets: pressure within 1 % of ρgH, RMS speed
/// below 1 % of √(g dp)).
fn still_water(w: f64, h: f64, dp: f64, contact: &str) -> Case {
    let rho = 1000.0;
    let scene = json!({
        "name": "verify-still-water", "dimension": 2, "gravity": [0.0, -G], "dp": dp,
        "domain": {"min": [-0.2, -0.2], "max": [w + 0.2, 1.5 * h + 0.2]},
        "materials": {"water": {"density": rho, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
        "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [w, h]}}, "material": "water", "phase": "water"}],
        "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0], "max": [w, 1.5 * h], "open_top": true}}, "contact": contact}],
        "end_time": 1.0, "output": {"interval": 0.5, "vtk": true}, "rest": {"enabled": false}
    });
    let speed_scale = (G * dp).sqrt();
    Case {
        family: "still-water",
        params: format!("W {w} m, H {h} m, dp {dp} m, {}", contact.replace('_', "-")),
        x: h / w,
        scene,
        metrics: vec![
            metric(
                "RMS speed at 1 s / √(g dp)",
                0.0,
                "at rest: no motion (issue 13: below 1 % of √(g dp))",
                Tolerance::Below(0.01),
                move |o| Ok(o.at_time("rms_speed_moving_m_s", 1.0)? / speed_scale),
            ),
            metric(
                "RMS of (p − ρg(H − z)) / ρgH at 1 s",
                0.0,
                "hydrostatics p = ρ g (H − z) (issue 13: within 1 %)",
                Tolerance::Below(0.01),
                move |o| {
                    no_blow_up(o)?;
                    hydrostatic_error(o, rho, h)
                },
            ),
        ],
        unavailable: vec![],
    }
}

/// RMS over the water particles of the last snapshot of (p − ρ g (H − z)) / (ρ g H).
fn hydrostatic_error(o: &RunOutputs, rho: f64, h: f64) -> Result<f64, String> {
    let snap = o.last_snapshot()?;
    let p = snap.scalar("pressure").ok_or("snapshot has no pressure")?;
    let phase = snap.scalar("phase").ok_or("snapshot has no phase")?;
    let (mut se, mut n) = (0.0, 0usize);
    for (k, x) in snap.points.iter().enumerate() {
        if phase[k] == 1.0 {
            let e = (p[k] - rho * G * (h - x[1])) / (rho * G * h);
            se += e * e;
            n += 1;
        }
    }
    if n == 0 {
        return Err("no water particle in the snapshot".into());
    }
    Ok((se / n as f64).sqrt())
}

/// Martin & Moyce (1952), Phil. Trans. R. Soc. A 244, Fig. 3, column n² = 2 (height 2a, width
/// a): surge front Z = x/a at T = t √(2g/a), digitised as in PySPH's `db_exp_data.py`.
const MARTIN_MOYCE: &[(f64, f64)] = &[(1.997, 2.292), (2.547, 2.995)];
const MARTIN_MOYCE_SOURCE: &str = "Martin & Moyce 1952, Fig. 3, n² = 2 (issue 13: within 10 %)";

/// The dam break of a water column `a` wide and `2a` high in a tank `4a` long, free-slip
/// walls, dp = a/`per`.
fn dam_break(a: f64, per: f64) -> Case {
    let dp = a / per;
    let t_of = |tt: f64| tt / (2.0 * G / a).sqrt();
    let end = t_of(2.6);
    let scene = json!({
        "name": "verify-dam-break", "dimension": 2, "gravity": [0.0, -G], "dp": dp,
        "domain": {"min": [-0.2 * a, -0.2 * a], "max": [4.2 * a, 3.5 * a]},
        "materials": {"water": {"density": 1000.0, "rheology": {"law": "newtonian", "viscosity": 0.001}}},
        "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [a, 2.0 * a]}}, "material": "water", "phase": "water"}],
        "boundaries": [{"geometry": {"container": {"min": [0.0, 0.0], "max": [4.0 * a, 3.0 * a], "open_top": true}}, "contact": "free_slip"}],
        "end_time": end, "output": {"interval": end / 52.0, "vtk": false}, "rest": {"enabled": false}
    });
    let metrics = MARTIN_MOYCE
        .iter()
        .map(|&(tt, z)| {
            let t = t_of(tt);
            metric(
                format!("front Z = x/a at T = {tt}"),
                z,
                MARTIN_MOYCE_SOURCE,
                Tolerance::Relative(0.10),
                move |o| Ok(o.at_time("front_m", t)? / a),
            )
        })
        .collect();
    Case {
        family: "dam-break",
        params: format!("a {a} m, column a × 2a, dp a/{per}"),
        x: per,
        scene,
        metrics,
        unavailable: vec![],
    }
}

/// Dry granular collapse against a wall, aspect ratio `a = H0/L0`, L0 = 0.2 m, dp = L0/20;
/// the shipped case's Drucker–Prager sand (φ = 30°, c = 0) and wall friction 0.5.
fn granular_collapse(a: f64) -> Case {
    let (l0, dp) = (0.2, 0.01);
    let h0 = a * l0;
    let len = 10.0 * l0 + 0.4;
    // Lube, Huppert, Sparks & Freundt (2005), Phys. Rev. E 72, 041301: ΔL/L0 = 1.2 a below
    // a ≈ 1.8 and 1.9 a^(2/3) above a ≈ 2.8; between the two, the mean of both laws with a
    // tolerance that covers both. ±30 %: the scatter of their quasi-2D data about the fits.
    let (reference, source) = if a < 1.8 {
        (
            1.2 * a,
            "Lube et al. 2005: ΔL/L0 = 1.2 a (a < 1.8); ±30 % their data's scatter",
        )
    } else if a > 2.8 {
        (
            1.9 * a.powf(2.0 / 3.0),
            "Lube et al. 2005: ΔL/L0 = 1.9 a^(2/3) (a > 2.8); ±30 % their data's scatter",
        )
    } else {
        (
            0.5 * (1.2 * a + 1.9 * a.powf(2.0 / 3.0)),
            "Lube et al. 2005, transition 1.8 < a < 2.8: mean of 1.2 a and 1.9 a^(2/3); ±30 %",
        )
    };
    let scene = json!({
        "name": "verify-granular-collapse", "dimension": 2, "gravity": [0.0, -G], "dp": dp,
        "domain": {"min": [-0.1, -0.1], "max": [len + 0.1, h0 + 0.3]},
        "materials": {"sand": {"density": 1800.0, "rheology": {"law": "drucker_prager", "young_modulus": 2.0e6,
            "poisson_ratio": 0.3, "cohesion": 0.0, "friction_angle": 30.0, "dilatancy_angle": 0.0}}},
        "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [l0, h0]}}, "material": "sand", "phase": "soil"}],
        "boundaries": [{"geometry": {"polyline": {"points": [[0.0, h0 + 0.2], [0.0, 0.0], [len, 0.0]]}},
                        "contact": {"friction": {"coefficient": 0.5}}}],
        // 4 s: the metric is the deposit at rest; MPM's a = 3 column comes to rest at 2.22 s
        // (measured, crates/mpm/GRANULAR.md), so a 2 s end read a column still moving. The rest
        // detector ends every run that stops earlier.
        "end_time": 4.0, "output": {"interval": 0.05, "vtk": false},
        "rest": {"enabled": true, "speed_m_s": 0.005, "hold_time_s": 0.1, "min_time_s": 0.2}
    });
    Case {
        family: "granular-collapse",
        params: format!("a {a}, L0 {l0} m, dp {dp} m, φ 30°"),
        x: a,
        scene,
        metrics: vec![
            metric(
                "runout ΔL/L0 at rest",
                reference,
                source,
                Tolerance::Relative(0.30),
                move |o| {
                    no_blow_up(o)?;
                    let r = o.summary["runout_m"].as_f64().ok_or("no runout in summary")?;
                    Ok(r / l0)
                },
            ),
            // The same reference read at the robust front (the 99.5th percentile of the
            // front coordinate, `runout_p995_m`): the farthest particle is a one-to-two-grain
            // tail in SPH that lengthens with refinement (crates/sph/GRANULAR_RESULTS.md),
            // while Lube et al. measured the edge of the deposit; both rows are kept.
            metric(
                "runout ΔL/L0 at rest, 99.5 % front",
                reference,
                source,
                Tolerance::Relative(0.30),
                move |o| {
                    no_blow_up(o)?;
                    let r = o.summary["runout_p995_m"]
                        .as_f64()
                        .ok_or("no robust runout in summary")?;
                    Ok(r / l0)
                },
            ),
            metric(
                "fastest particle / √(2 g H0)",
                0.0,
                "energy: no grain falls faster than free fall from the top, √(2 g H0) (issue 13: no flung points)",
                Tolerance::Below(1.0),
                move |o| {
                    let v = o.summary["peak_particle_speed_m_s"]
                        .as_f64()
                        .ok_or("no peak particle speed in summary")?;
                    Ok(v / (2.0 * G * h0).sqrt())
                },
            ),
        ],
        unavailable: vec![],
    }
}

/// A stiff block (0.2 m × 0.1 m) released on a slope of `theta` degrees with Coulomb friction
/// `mu`, as a flat floor under gravity tilted by θ.
fn slope_release(theta: f64, mu: f64) -> Case {
    let t = f64::to_radians(theta);
    let a_ref = G * (t.sin() - mu * t.cos());
    let (y0, height) = (0.05, 0.1);
    let scene = json!({
        "name": "verify-slope-release", "dimension": 2, "gravity": [G * t.sin(), -G * t.cos()], "dp": 0.01,
        "domain": {"min": [-0.1, -0.1], "max": [2.5, 0.5]},
        "materials": {"block": {"density": 2000.0, "rheology": {"law": "mohr_coulomb", "young_modulus": 1.0e7,
            "poisson_ratio": 0.3, "cohesion": 1.0e5, "friction_angle": 30.0}}},
        "bodies": [{"shape": {"box": {"min": [0.1, 0.0], "max": [0.3, height]}}, "material": "block", "phase": "soil"}],
        "boundaries": [{"geometry": {"polyline": {"points": [[0.0, 0.0], [2.4, 0.0]]}},
                        "contact": {"friction": {"coefficient": mu}}}],
        "end_time": 0.6, "output": {"interval": 0.02, "vtk": false}, "rest": {"enabled": false},
        "probes": {"direction": [1.0, 0.0], "tracked": [{"name": "centre", "initial_position": [0.2, y0]}]}
    });
    Case {
        family: "slope-release",
        params: format!("θ {theta}°, μ {mu}"),
        x: theta,
        scene,
        metrics: vec![
            metric(
                "acceleration along the slope (m/s²), fit 0.1–0.6 s",
                a_ref,
                "rigid block: a = g (sin θ − μ cos θ); ±3 %",
                Tolerance::Relative(0.03),
                move |o| {
                    no_blow_up(o)?;
                    quadratic_acceleration(&o.column("time_s")?, &o.column("centre_x_m")?, 0.1)
                },
            ),
            metric(
                "largest rise of the centre / block height",
                0.0,
                "a sliding block stays on the plane (no hop); ≤ 5 % of its height",
                Tolerance::Below(0.05),
                move |o| {
                    // From the tracked point's own start (the lattice point nearest to the
                    // centre is dp/2 off it).
                    let y = o.column("centre_y_m")?;
                    let top = y.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                    Ok((top - y[0]) / height)
                },
            ),
        ],
        unavailable: vec![],
    }
}

/// Twice the quadratic coefficient of the least-squares fit x = c0 + c1 t + c2 t² over t ≥ t0.
pub fn quadratic_acceleration(times: &[f64], x: &[f64], t0: f64) -> Result<f64, String> {
    let pts: Vec<(f64, f64)> = times
        .iter()
        .zip(x)
        .filter(|(t, v)| **t >= t0 && v.is_finite())
        .map(|(t, v)| (*t, *v))
        .collect();
    if pts.len() < 4 {
        return Err(format!("{} samples after t = {t0} s, need 4", pts.len()));
    }
    // Normal equations of the 3-parameter fit.
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut b = nalgebra::Vector3::<f64>::zeros();
    for (t, v) in pts {
        let row = nalgebra::Vector3::new(1.0, t, t * t);
        m += row * row.transpose();
        b += row * v;
    }
    let c = m.lu().solve(&b).ok_or("singular fit")?;
    Ok(2.0 * c[2])
}

/// A free–free elastic bar of length 2L (plane strain, ν = 0 so M = E and the strip is 1D),
/// its halves moving towards each other at v0: every mode is a harmonic of the first, so the
/// end moves with period T = 2 (2L)/c = 4L/c, c = √(E/ρ) (the free–free modes of the 1D wave
/// equation, f_n = n c/(2 · 2L)). Ten periods. Elastic: Mohr–Coulomb with a cohesion that never yields.
fn elastic_bar(l: f64, e: f64) -> Case {
    let (rho, v0) = (1000.0, 0.01);
    let c = (e / rho).sqrt();
    let period = 4.0 * l / c;
    let dp = l / 20.0;
    let h = 4.0 * dp;
    let law = json!({"law": "mohr_coulomb", "young_modulus": e, "poisson_ratio": 0.0,
                     "cohesion": 1.0e12, "friction_angle": 30.0});
    let scene = json!({
        "name": "verify-elastic-bar", "dimension": 2, "gravity": [0.0, 0.0], "dp": dp,
        "domain": {"min": [-2.0 * l, -l], "max": [2.0 * l, l]},
        "materials": {"bar": {"density": rho, "rheology": law}},
        "bodies": [
            {"shape": {"box": {"min": [-l, 0.0], "max": [0.0, h]}}, "material": "bar", "phase": "soil", "velocity": [v0, 0.0]},
            {"shape": {"box": {"min": [0.0, 0.0], "max": [l, h]}}, "material": "bar", "phase": "soil", "velocity": [-v0, 0.0]}
        ],
        "end_time": 10.0 * period, "output": {"interval": period / 40.0, "vtk": false}, "rest": {"enabled": false},
        "probes": {"direction": [1.0, 0.0], "tracked": [{"name": "end", "initial_position": [l, 0.5 * h]}]},
        // MPM: pure FLIP. The default blend θ = 0.999 loses its PIC share every step (chosen
        // to damp grid-scale ringing in landslides; crates/mpm docs); here that takes 5 % of
        // the energy in ten periods, all from the higher harmonics of the released halves,
        // while θ = 1 keeps it within 1 % (crates/mpm/tests/elastic_bar.rs).
        "numerics": {"mpm": {"flip_fraction": 1.0}}
    });
    // The first mode's amplitude: |(2/T_m) ∫ (x − x̄) e^(−2πit/T_m) dt| over one measured
    // period T_m (trapezoidal). Why not the peak-to-peak: released halves start a square
    // velocity wave, all odd modes at once, and the grid's dispersion (the 3rd, 5th… harmonics
    // run at other speeds on 20 cells) rounds the triangle's corners without taking energy
    // (measured in MPM at θ = 1: energy within 1 %, peak-to-peak −5 %); the harmonics are
    // orthogonal to the fundamental over a period, so this measures the first mode alone.
    let fundamental = move |o: &RunOutputs, from: f64, tm: f64| -> Result<f64, String> {
        let t = o.column("time_s")?;
        let x = o.column("end_x_m")?;
        let inside: Vec<(f64, f64)> = t
            .iter()
            .zip(&x)
            .filter(|(tt, _)| **tt >= from - 1e-12 && **tt <= from + tm + 1e-12)
            .map(|(tt, v)| (*tt, *v))
            .collect();
        if inside.len() < 10 {
            return Err(format!(
                "{} samples in [{from:.3}, {:.3}] s",
                inside.len(),
                from + tm
            ));
        }
        let mean = inside.iter().map(|p| p.1).sum::<f64>() / inside.len() as f64;
        let w = 2.0 * std::f64::consts::PI / tm;
        let (mut re, mut im) = (0.0, 0.0);
        for p in inside.windows(2) {
            let dt = p[1].0 - p[0].0;
            let f =
                |(tt, v): (f64, f64)| ((v - mean) * (w * tt).cos(), -(v - mean) * (w * tt).sin());
            let (a, b) = (f(p[0]), f(p[1]));
            re += 0.5 * (a.0 + b.0) * dt;
            im += 0.5 * (a.1 + b.1) * dt;
        }
        Ok(2.0 / tm * (re * re + im * im).sqrt())
    };
    let measured_period = |o: &RunOutputs| -> Result<f64, String> {
        let up = upward_crossings(&o.column("time_s")?, &o.column("end_x_m")?);
        if up.len() < 3 {
            return Err(format!("{} upward crossings, need 3", up.len()));
        }
        Ok((up[up.len() - 1] - up[0]) / (up.len() - 1) as f64)
    };
    Case {
        family: "elastic-bar",
        params: format!("2L {} m, E {e:.0e} Pa, ρ {rho}, dp L/20", 2.0 * l),
        x: period,
        scene,
        metrics: vec![
            metric(
                "period of the end's motion (s)",
                period,
                "free–free bar: T = 4L/c, c = √(E/ρ); ±2 % (issue 13)",
                Tolerance::Relative(0.02),
                move |o| {
                    no_blow_up(o)?;
                    measured_period(o)
                },
            ),
            metric(
                "end's first-mode amplitude in the last period / the 1st",
                1.0,
                "linear elasticity conserves each mode's energy (∝ amplitude²); ±0.5 % ≈ energy ±1 % (issue 13)",
                Tolerance::Relative(0.005),
                move |o| {
                    no_blow_up(o)?;
                    let tm = measured_period(o)?;
                    let t_end = *o.column("time_s")?.last().ok_or("no samples")?;
                    Ok(fundamental(o, t_end - tm, tm)? / fundamental(o, 0.0, tm)?)
                },
            ),
        ],
        unavailable: vec![],
    }
}

/// Plane Bingham Poiseuille flow in a periodic channel (half-width H = 0.1 m, body force g =
/// 2 m/s², μ = 20 Pa·s), plug fraction y0/H = `frac`: τy = frac ρ g H.
fn bingham_channel(frac: f64, dp: f64) -> Case {
    let (rho, mu, g, hh) = (1000.0, 20.0, 2.0, 0.1);
    let ty = frac * rho * g * hh;
    let y0 = frac * hh;
    let ideal = rho * g / (2.0 * mu) * (hh - y0).powi(2);
    // The reference is the law as run (Papanastasiou m = 10 s) at the measured time, not the
    // ideal plug speed: the regularised law's own plug moves faster than the ideal one (+40 %
    // at y0/H 0.8 at steady state), which no method can remove. Both are in the source text.
    let m = 10.0;
    let law = landslide_rheology::channel_flow::centre_speed(
        rho,
        g,
        hh,
        1.0,
        landslide_rheology::channel_flow::papanastasiou_viscosity(mu, ty, m),
    );
    let scene: Value = json!({
        "name": "verify-bingham-channel", "dimension": 2, "gravity": [g, 0.0], "dp": dp,
        "domain": {"min": [-0.3, -0.1], "max": [1.3, 0.3]},
        "materials": {"mud": {"density": rho, "rheology": {"law": "bingham", "viscosity": mu, "yield_stress": ty, "regularisation": m}}},
        "bodies": [{"shape": {"box": {"min": [0.0, 0.0], "max": [0.3, 2.0 * hh]}}, "material": "mud", "phase": "soil"}],
        "boundaries": [
            {"name": "bottom", "geometry": {"polyline": {"points": [[-0.3, 0.0], [1.3, 0.0]]}}},
            {"name": "top", "geometry": {"polyline": {"points": [[1.3, 2.0 * hh], [-0.3, 2.0 * hh]]}}}
        ],
        "end_time": 1.0, "output": {"interval": 0.05, "vtk": false}, "rest": {"enabled": false},
        "probes": {"direction": [1.0, 0.0], "tracked": [{"name": "centre", "initial_position": [0.15, hh]}]},
        "numerics": {
            "sph": {"hydrostatic_init": false, "periodic": {"axis": 0, "min": 0.0, "max": 0.3}},
            // MPM: pure FLIP. The default θ = 0.999 loses its PIC share every step, and at the
            // viscous step (dt ∝ dx²/η) that is a drag that does not go away with resolution:
            // −4 to −21 % against the law's own plug speed (crates/mpm/tests/bingham_poiseuille.rs).
            "mpm": {"periodic": {"axis": 0, "min": 0.0, "max": 0.3}, "flip_fraction": 1.0}
        }
    });
    Case {
        family: "bingham-channel",
        params: format!(
            "plug y0/H {frac}, τy {ty} Pa, dp {dp} m ({} across; ideal plug speed {ideal:.4} m/s)",
            (2.0 * hh / dp).round()
        ),
        x: frac,
        scene,
        metrics: vec![metric(
            "centre-line (plug) speed at 1 s (m/s)",
            law,
            "the same regularised law (Papanastasiou m = 10 s) from rest to 1 s, converged 1D \
             solve (landslide_rheology::channel_flow); the ideal plug speed ρg (H − y0)²/(2μ) \
             (Bird, Armstrong & Hassager 1987) is in the parameters; ±3 % (issue 13)",
            Tolerance::Relative(0.03),
            move |o| {
                no_blow_up(o)?;
                o.at_time("centre_speed_m_s", 1.0)
            },
        )],
        unavailable: vec![],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_family_has_cases_over_a_range_and_valid_names() {
        let cases = all();
        for f in NAMES {
            let n = cases.iter().filter(|c| c.family == *f).count();
            assert!(n >= 3, "{f}: {n} cases");
        }
        assert!(cases.iter().all(|c| NAMES.contains(&c.family)));
    }

    #[test]
    fn the_quadratic_fit_recovers_a_known_acceleration() {
        let t: Vec<f64> = (0..30).map(|k| k as f64 * 0.02).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&t| 0.2 + 0.1 * t + 0.5 * 2.356 * t * t)
            .collect();
        let a = quadratic_acceleration(&t, &x, 0.1).unwrap();
        assert!((a - 2.356).abs() < 1e-9, "{a}");
    }
}
