//! Vibrating elastic bar, first free–free mode (1D wave in a 2D plane-strain strip).
//!
//! Reference (e.g. Bardenhagen 2002; Sulsky et al. 1994 §5): a free–free bar of length 2L,
//! centred at x = 0, with initial velocity `v(x) = v0 sin(πx/(2L))` vibrates in its first mode
//! with period `T = 4L/c`, `c = √(M/ρ)`. With ν = 0 the plane-strain P-wave modulus M equals E
//! and no lateral stress arises, so the strip is exactly 1D. The end velocity is
//! `v0 cos(2πt/T)` and the end displacement amplitude `v0 T/(2π)`.
//! Elastic law: Mohr–Coulomb with a cohesion so large (1e12 Pa) that it never yields.
//! Tolerances, set before running: period within 2 %, end-displacement amplitude within 5 %
//! (coarse grid: 20 cells along the bar).
//!
//! Second test: the verify family's released halves for ten periods (below).

mod common;
use common::*;
use landslide_core::Solver;

fn bar(transfer: &str) -> (f64, f64, f64, f64) {
    let (l, e, rho, v0): (f64, f64, f64, f64) = (1.0, 1.0e6, 1000.0, 0.01);
    let json = format!(
        r#"{{
      "name": "bar", "dimension": 2, "gravity": [0, 0], "dp": 0.05,
      "domain": {{"min": [-2, -1], "max": [2, 1]}},
      "materials": {{"steel": {{"density": {rho}, "rheology": {{"law": "mohr_coulomb",
          "young_modulus": {e}, "poisson_ratio": 0.0, "cohesion": 1e12, "friction_angle": 30}}}}}},
      "bodies": [{{"shape": {{"box": {{"min": [-{l}, 0], "max": [{l}, 0.2]}}}}, "material": "steel"}}],
      "end_time": 1.0,
      "numerics": {{"mpm": {transfer}}}
    }}"#
    );
    let scene = with_env_numerics(&scene2(&json));
    let mut store = landslide_core::seed_particles(&scene).unwrap();
    for i in 0..store.len() {
        let x = store.position[i][0];
        store.velocity[i][0] = v0 * (std::f64::consts::PI * x / (2.0 * l)).sin();
    }
    let mut mpm = landslide_mpm::Mpm::new(&scene, store).unwrap();
    let c = (e / rho).sqrt();
    let period = 4.0 * l / c;
    // Right half's mean velocity ∝ cos(2πt/T): its downward zero crossings give the period.
    let mut prev = (0.0, mean_right(&mpm));
    let mut crossings = Vec::new();
    let mut umax: f64 = 0.0;
    run_until(&mut mpm, 2.25 * period, |t, m| {
        let v = mean_right(m);
        if prev.1 > 0.0 && v <= 0.0 {
            crossings.push(prev.0 + (t - prev.0) * prev.1 / (prev.1 - v));
        }
        prev = (t, v);
        let s = m.store();
        let u = (0..s.len())
            .filter(|&i| s.initial_position[i][0] > 0.9 * l)
            .map(|i| s.position[i][0] - s.initial_position[i][0]);
        umax = umax.max(u.fold(f64::NEG_INFINITY, f64::max));
    });
    assert!(crossings.len() >= 2, "crossings {crossings:?}");
    let measured = crossings[1] - crossings[0];
    // End points at x ∈ (0.9L, L): mean of sin(πx/2L) there ≈ 0.9969.
    let amp = v0 * period / (2.0 * std::f64::consts::PI) * 0.9969;
    (measured, period, umax, amp)
}

fn mean_right(m: &landslide_mpm::Mpm<2>) -> f64 {
    let s = m.store();
    let (mut a, mut n) = (0.0, 0.0);
    for i in 0..s.len() {
        if s.initial_position[i][0] > 0.0 {
            a += s.velocity[i][0];
            n += 1.0;
        }
    }
    a / n
}

#[test]
fn period_and_amplitude_match_the_first_mode() {
    for transfer in [r#"null"#, r#"{"transfer": "apic"}"#] {
        let (t, t_ref, u, u_ref) = bar(transfer);
        eprintln!("{transfer}: period {t:.5} vs {t_ref:.5}, amplitude {u:.5e} vs {u_ref:.5e}");
        assert!(
            (t / t_ref - 1.0).abs() < 0.02,
            "{transfer}: period {t} vs {t_ref}"
        );
        assert!(
            (u / u_ref - 1.0).abs() < 0.05,
            "{transfer}: amplitude {u} vs {u_ref}"
        );
    }
}

/// Kinetic plus elastic energy, `Σ ½ m v² + Σ V σ:σ/(2E)` (ν = 0: `W = σ:σ/(2E)`, the
/// shear terms counted twice in σ:σ as `σ_xy²/E = σ_xy²/(2G)`).
fn energy(m: &landslide_mpm::Mpm<2>, e: f64) -> f64 {
    let s = m.store();
    let stress = s.stress.as_ref().expect("stress column");
    (0..s.len())
        .map(|i| {
            0.5 * s.mass[i] * s.velocity[i].norm_squared()
                + s.volume[i] * stress[i].norm_squared() / (2.0 * e)
        })
        .sum()
}

/// The verify family's set-up (benchmarks `elastic_bar`): halves of a free–free bar 2L × 4 dp
/// at ±v0 toward each other, dp = L/20, for ten periods. Returns each period's mean energy
/// over the initial one (a mean, not a snapshot: a snapshot reads the phase of the dispersed
/// harmonics, whose kinetic/elastic split the point quadrature weighs slightly differently;
/// snapshots at the period ends measured 0.9900–1.0034 at θ = 1), the peak-to-peak ratio and the first-mode ratio ([`fundamental`])
/// of the end column's motion, last period over the first.
fn released_halves(l: f64, e: f64, numerics: &str) -> (Vec<f64>, f64, f64) {
    let (rho, v0) = (1000.0, 0.01);
    let dp = l / 20.0;
    let h = 4.0 * dp;
    let json = format!(
        r#"{{
      "name": "bar", "dimension": 2, "gravity": [0, 0], "dp": {dp},
      "domain": {{"min": [{}, {}], "max": [{}, {l}]}},
      "materials": {{"bar": {{"density": {rho}, "rheology": {{"law": "mohr_coulomb",
          "young_modulus": {e}, "poisson_ratio": 0.0, "cohesion": 1e12, "friction_angle": 30}}}}}},
      "bodies": [
        {{"shape": {{"box": {{"min": [-{l}, 0], "max": [0, {h}]}}}}, "material": "bar", "velocity": [{v0}, 0]}},
        {{"shape": {{"box": {{"min": [0, 0], "max": [{l}, {h}]}}}}, "material": "bar", "velocity": [-{v0}, 0]}}
      ],
      "end_time": 1.0,
      "numerics": {{"mpm": {numerics}}}
    }}"#,
        -2.0 * l,
        -l,
        2.0 * l
    );
    let mut mpm = build(&scene2(&json));
    let period = 4.0 * l / (e / rho).sqrt();
    let e0 = energy(&mpm, e);
    let mut energies = Vec::new();
    let (mut first, mut last) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
    let mut next = period;
    let mut track = Vec::new();
    let (mut sum, mut t_prev) = (0.0, 0.0);
    run_until(&mut mpm, 10.0 * period, |t, m| {
        // The end column (points are reordered by cell, so found by their initial position).
        let s = m.store();
        let end: Vec<usize> = (0..s.len())
            .filter(|&i| s.initial_position[i][0] > l - dp)
            .collect();
        let x = end.iter().map(|&i| s.position[i][0]).sum::<f64>() / end.len() as f64;
        track.push((t, x));
        if t <= period {
            first = (first.0.min(x), first.1.max(x));
        }
        if t >= 9.0 * period - 1e-12 {
            last = (last.0.min(x), last.1.max(x));
        }
        sum += energy(m, e) / e0 * (t - t_prev);
        t_prev = t;
        if t >= next - 1e-12 {
            energies.push(sum / period);
            sum = 0.0;
            next += period;
        }
    });
    let (_, a_first, a_last) = fundamental(&track);
    (
        energies,
        (last.1 - last.0) / (first.1 - first.0),
        a_last / a_first,
    )
}

/// The fundamental of an oscillation `x(t)`: its period T_m from the upward crossings of the
/// mean, and the amplitude `|(2/T_m) ∫ x e^(−2πit/T_m) dt|` over the first and the last
/// whole period (trapezoidal). Harmonics are orthogonal to it over a period, so a start that
/// excites many modes is measured by its first mode only.
fn fundamental(track: &[(f64, f64)]) -> (f64, f64, f64) {
    let mean = track.iter().map(|p| p.1).sum::<f64>() / track.len() as f64;
    let up: Vec<f64> = track
        .windows(2)
        .filter(|w| w[0].1 < mean && w[1].1 >= mean)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (mean - w[0].1) / (w[1].1 - w[0].1))
        .collect();
    let tm = (up[up.len() - 1] - up[0]) / (up.len() - 1) as f64;
    let amp = |from: f64| {
        let w = 2.0 * std::f64::consts::PI / tm;
        let (mut re, mut im) = (0.0, 0.0);
        for p in track.windows(2) {
            let (t0, t1) = (p[0].0.max(from), p[1].0.min(from + tm));
            if t1 <= t0 {
                continue;
            }
            let f = |t: f64, x: f64| ((x - mean) * (w * t).cos(), -(x - mean) * (w * t).sin());
            let (a, b) = (f(p[0].0, p[0].1), f(p[1].0, p[1].1));
            re += 0.5 * (a.0 + b.0) * (t1 - t0);
            im += 0.5 * (a.1 + b.1) * (t1 - t0);
        }
        2.0 / tm * (re * re + im * im).sqrt()
    };
    let t_end = track[track.len() - 1].0;
    (tm, amp(0.0), amp(t_end - tm))
}

/// Ten periods of the released halves over 2 lengths × 2 moduli. Tolerances, set before
/// running (issue 13): with pure FLIP (θ = 1) every period's mean energy within 1 % of the
/// initial one and the first mode's amplitude within 0.5 %; with the default θ = 0.999
/// the first mode within 0.5 % too (its PIC share takes the energy of the higher harmonics:
/// measured −5 % of the total in ten periods, which is why the verify family names θ = 1).
/// The peak-to-peak ratio is printed, not held: the grid's dispersion of the harmonics
/// lowers it by 5 % even at θ = 1 with the energy kept.
#[test]
fn released_halves_keep_their_energy_and_first_mode_over_ten_periods() {
    for (l, e) in [(0.5, 1.0e6), (1.0, 1.0e6), (0.5, 4.0e6), (1.0, 4.0e6)] {
        for (numerics, hold_energy) in [(r#"{"flip_fraction": 1.0}"#, true), ("null", false)] {
            let (energies, p2p, first_mode) = released_halves(l, e, numerics);
            let worst = energies.iter().map(|x| (x - 1.0).abs()).fold(0.0, f64::max);
            eprintln!(
                "L {l} E {e:e} {numerics}: energy/E0 {:.5}..{:.5} (worst {:.3} %), first mode {first_mode:.4}, peak-to-peak {p2p:.4}",
                energies.iter().cloned().fold(f64::MAX, f64::min),
                energies.iter().cloned().fold(f64::MIN, f64::max),
                worst * 100.0
            );
            assert!(
                (first_mode - 1.0).abs() < 0.005,
                "L {l} E {e} {numerics}: first mode {first_mode}"
            );
            if hold_energy {
                assert!(worst < 0.01, "L {l} E {e} {numerics}: energy {energies:?}");
            }
        }
    }
}
