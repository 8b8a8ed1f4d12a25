//! Bingham (Papanastasiou) plane Poiseuille flow between no-slip plates, driven by a body
//! force g along the channel; a long strip with free ends, measured in its middle.
//!
//! Reference: the steady momentum balance gives the shear stress `τ(s) = ρ g s` at distance
//! s from the centre line; the ideal Bingham solution has a plug `|s| ≤ y0 = τy/(ρg)` moving
//! at `u_p = ρg (h − y0)²/(2μ)`, h the half-width. The law as run is regularised,
//! `τ = μγ̇ + τy (1 − e^(−mγ̇))`, so the profile reference is the exact steady solution of that
//! law: invert τ(γ̇) = ρ g s by bisection and integrate u(s) = ∫_s^h γ̇ ds' (it tends to the
//! ideal profile as m → ∞; here it differs from it by under 5 % of u_p).
//! Tolerances, set before running: every row's mean velocity within 5 % of u_max of the
//! reference; the plug width (band where u ≥ 0.98 u_max) within two dp of the reference's,
//! and within three dp of the ideal 2 y0 plus the reference's 0.98 band.
//!
//! The periodic channel (`numerics.mpm.periodic`; the verify family `bingham-channel`):
//! half-width 0.1 m, g = 2 m/s², μ = 20 Pa·s, m = 10, y0/H = 0.2, 0.5, 0.8, at 8 and 16
//! cells across. Reference: the transient solution of the same regularised law at the same
//! time ([`law_centre_speed`], a converged 1D solve), not the ideal plug speed, because the
//! law's own plug speed differs from it: at 1 s by −0.06/+3.8/+40 % (y0/H = 0.2/0.5/0.8) at
//! m = 10, −0.6/+0.2/+4.0 % at m = 100, −0.7/−0.2/+0.4 % at m = 1000 (steady: +0.6/+4.0/+40,
//! +0.06/+0.4/+4.0, +0.01/+0.04/+0.4 %; the negative ones are the flow still accelerating).
//! Tolerance, set before running: 3 % (issue 13).

mod common;
use common::*;
use landslide_core::Solver;

const RHO: f64 = 1000.0;
const G: f64 = 10.0;
const MU: f64 = 1000.0;
const TAU_Y: f64 = 2000.0;
const M: f64 = 5.0;
const H: f64 = 1.0;
const DP: f64 = 0.05;

fn reference_u(s: f64) -> f64 {
    // γ̇(s') solves μγ̇ + τy(1 − e^(−mγ̇)) = ρ g s'; integrate from the wall (s = h) inward.
    let rate = |tau: f64| {
        let (mut lo, mut hi) = (0.0, 1e3);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if MU * mid + TAU_Y * (1.0 - (-M * mid).exp()) < tau {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let h = 0.5 * H;
    let n = 2000;
    let ds = (h - s) / n as f64;
    (0..n)
        .map(|k| rate(RHO * G * (s + (k as f64 + 0.5) * ds)) * ds)
        .sum()
}

fn plug_width(profile: &[(f64, f64)]) -> f64 {
    let umax = profile.iter().map(|p| p.1).fold(0.0, f64::max);
    let inside: Vec<f64> = profile
        .iter()
        .filter(|p| p.1 >= 0.98 * umax)
        .map(|p| p.0)
        .collect();
    inside.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
        - inside.iter().fold(f64::INFINITY, |a, &b| a.min(b))
        + DP
}

#[test]
fn plug_and_profile_match_the_steady_solution() {
    let json = format!(
        r#"{{
      "name": "poiseuille", "dimension": 2, "gravity": [{G}, 0], "dp": {DP},
      "domain": {{"min": [-1, -0.5], "max": [8, 1.5]}},
      "materials": {{"mud": {{"density": {RHO}, "rheology": {{"law": "bingham",
          "viscosity": {MU}, "yield_stress": {TAU_Y}, "regularisation": {M}}}}}}},
      "bodies": [{{"shape": {{"box": {{"min": [0, 0], "max": [4, {H}]}}}}, "material": "mud"}}],
      "boundaries": [
        {{"geometry": {{"polyline": {{"points": [[-1, 0], [8, 0]]}}}}, "contact": "no_slip"}},
        {{"geometry": {{"polyline": {{"points": [[8, {H}], [-1, {H}]]}}}}, "contact": "no_slip"}}
      ],
      "end_time": 1.0,
      "numerics": {{"mpm": null}}
    }}"#
    );
    let mut mpm = build(&scene2(&json));
    run_until(&mut mpm, 0.6, |_, _| {});
    let s = mpm.store();
    let xc = mean(&mpm, |i| s.position[i][0]);
    let rows = (H / DP).round() as usize;
    let mut acc = vec![(0.0, 0.0); rows];
    for i in 0..s.len() {
        if (s.position[i][0] - xc).abs() < 0.5 {
            let r = ((s.position[i][1] / DP).floor() as usize).min(rows - 1);
            acc[r].0 += s.velocity[i][0];
            acc[r].1 += 1.0;
        }
    }
    let numeric: Vec<(f64, f64)> = acc
        .iter()
        .enumerate()
        .map(|(r, a)| ((r as f64 + 0.5) * DP, a.0 / a.1))
        .collect();
    let reference: Vec<(f64, f64)> = numeric
        .iter()
        .map(|&(y, _)| (y, reference_u((y - 0.5 * H).abs())))
        .collect();
    let umax = reference.iter().map(|p| p.1).fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (n, r) in numeric.iter().zip(&reference) {
        worst = worst.max((n.1 - r.1).abs() / umax);
    }
    let (wn, wr) = (plug_width(&numeric), plug_width(&reference));
    let y0 = TAU_Y / (RHO * G);
    let u_ideal = RHO * G * (0.5 * H - y0).powi(2) / (2.0 * MU);
    eprintln!("u_max ref {umax:.4} (ideal plug {u_ideal:.4}), worst row error {worst:.4}; plug {wn:.3} vs {wr:.3} (ideal 2y0 = {:.3})", 2.0 * y0);
    for (n, r) in numeric.iter().zip(&reference) {
        eprintln!("  y {:.3}: {:.4} vs {:.4}", n.0, n.1, r.1);
    }
    assert!(worst < 0.05, "profile error {worst}");
    assert!((wn - wr).abs() <= 2.0 * DP + 1e-9, "plug {wn} vs {wr}");
    assert!(
        (wr - 2.0 * y0).abs() <= 3.0 * DP + 1e-9,
        "regularised plug {wr} vs ideal {}",
        2.0 * y0
    );
}

/// Centre-line speed at time `t_end` of the transient plane Poiseuille flow of the
/// Papanastasiou–Bingham law as run, from rest (`landslide_rheology::channel_flow`, a
/// converged 1D solve). Tends to the ideal plug speed ρ g (h − y0)²/(2μ) as m → ∞ and t → ∞.
fn law_centre_speed(rho: f64, mu: f64, ty: f64, m: f64, g: f64, h: f64, t_end: f64) -> f64 {
    use landslide_rheology::channel_flow::{centre_speed, papanastasiou_viscosity};
    centre_speed(rho, g, h, t_end, papanastasiou_viscosity(mu, ty, m))
}

/// The verify family's channel (benchmarks `bingham_channel`: half-width H = 0.1 m, g = 2 m/s²
/// along it, μ = 20 Pa·s, τy = frac ρ g H, m = 10, no-slip plates on grid lines) made periodic
/// along x with a short period (0.1 m), run to `t_end`; returns the mean speed of the points
/// within dp of the centre line and the points.
fn periodic_channel(frac: f64, dp: f64, t_end: f64, numerics: &str) -> (f64, Mpm2) {
    let (rho, mu, g, hh) = (1000.0, 20.0, 2.0, 0.1);
    let ty = frac * rho * g * hh;
    let json = format!(
        r#"{{
      "name": "channel", "dimension": 2, "gravity": [{g}, 0], "dp": {dp},
      "domain": {{"min": [-0.3, -0.1], "max": [1.3, 0.3]}},
      "materials": {{"mud": {{"density": {rho}, "rheology": {{"law": "bingham",
          "viscosity": {mu}, "yield_stress": {ty}, "regularisation": 10.0}}}}}},
      "bodies": [{{"shape": {{"box": {{"min": [0, 0], "max": [0.1, {}]}}}}, "material": "mud"}}],
      "boundaries": [
        {{"geometry": {{"polyline": {{"points": [[-0.3, 0], [1.3, 0]]}}}}}},
        {{"geometry": {{"polyline": {{"points": [[1.3, {}], [-0.3, {}]]}}}}}}
      ],
      "end_time": 1.0,
      "numerics": {{"mpm": {numerics}}}
    }}"#,
        2.0 * hh,
        2.0 * hh,
        2.0 * hh
    );
    let mut mpm = build(&scene2(&json));
    run_until(&mut mpm, t_end, |_, _| {});
    let s = mpm.store();
    let (mut sum, mut k) = (0.0, 0.0);
    for i in 0..s.len() {
        if (s.position[i][1] - hh).abs() < dp {
            sum += s.velocity[i][0];
            k += 1.0;
        }
    }
    (sum / k, mpm)
}

type Mpm2 = landslide_mpm::Mpm<2>;

/// The numerics of the periodic channel tests: the period and pure FLIP (θ = 1). Why not the
/// default θ = 0.999: its PIC share is lost every step, and the step of a viscous flow is the
/// viscous bound `dt ∝ dx²/η`, so the share lost per unit time grows as 1/dx² while the
/// particle-minus-interpolated velocity it removes shrinks as dx²: a drag that does not go
/// away with resolution (measured, period 0.3 m, 1 s: −4.0 %, −7.7 %, −21 % at y0/H = 0.2,
/// 0.5, 0.8 against the law's own speed, and −7.3 % at y0/H = 0.5 with dp halved).
const PERIODIC: &str = r#"{"periodic": {"axis": 0, "min": 0.0, "max": 0.1}, "flip_fraction": 1.0}"#;

/// Plug speed at 0.5 s within 3 % (issue 13's tolerance, set before running) of the law's
/// own transient solution ([`law_centre_speed`]) at two resolutions, 8 and 16 cells across.
fn plug_speed_within_3_percent(frac: f64, dps: &[f64]) -> Vec<f64> {
    let t_end = 0.5;
    let law = law_centre_speed(1000.0, 20.0, frac * 200.0, 10.0, 2.0, 0.1, t_end);
    let mut errors = Vec::new();
    for &dp in dps {
        let (u, _) = periodic_channel(frac, dp, t_end, PERIODIC);
        let err = u / law - 1.0;
        eprintln!(
            "y0/H {frac}, dp {dp}: centre speed {u:.5} m/s, law {law:.5} ({:+.2} %)",
            err * 100.0
        );
        errors.push(err);
    }
    errors
}

/// Both resolutions within 3 % at a plug fraction where the yielded layer spans cells.
fn wide_plug_matches_the_law(frac: f64) {
    for e in plug_speed_within_3_percent(frac, &[0.0125, 0.00625]) {
        assert!(e.abs() < 0.03, "y0/H {frac}: {:+.2} %", e * 100.0);
    }
}

// One test per plug fraction, so each stays within a test's time budget and they run in
// parallel.
#[test]
fn periodic_channel_wide_plug_0_2_matches_the_law_at_two_resolutions() {
    wide_plug_matches_the_law(0.2);
}

#[test]
fn periodic_channel_plug_0_5_matches_the_law_at_two_resolutions() {
    wide_plug_matches_the_law(0.5);
}

/// At y0/H = 0.8 the yielded layer (H − y0 = 0.02 m) is thinner than a cell at dp 0.0125
/// (dx = 0.025 m), so only the finer grid is held to 3 %; the coarse one must be further off
/// (the error converges).
#[test]
fn periodic_channel_narrow_yielded_layer_converges() {
    let e = plug_speed_within_3_percent(0.8, &[0.0125, 0.00625]);
    assert!(e[1].abs() < 0.03, "dp 0.00625: {:+.2} %", e[1] * 100.0);
    assert!(e[0].abs() > e[1].abs(), "not converging: {e:?}");
}
