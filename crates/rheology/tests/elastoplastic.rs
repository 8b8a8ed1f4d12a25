//! Mohr–Coulomb and Drucker–Prager: return maps, analytic peak strengths, softening,
//! objectivity. Principal stresses in these tests come from nalgebra directly (not from
//! the crate's own decomposition), tension positive, sorted σ1 ≥ σ2 ≥ σ3.

use landslide_rheology::drucker_prager::plane_strain_constants;
use landslide_rheology::{DruckerPrager, MohrCoulomb, Rheology, Softening, StressInput};
use nalgebra::{Matrix2, Matrix3, SMatrix, Vector3};

const E: f64 = 1e7;
const NU: f64 = 0.3;

fn mc(c: f64, phi: f64, psi: f64, t: Option<f64>) -> MohrCoulomb {
    MohrCoulomb {
        young_modulus: E,
        poisson_ratio: NU,
        cohesion: c,
        friction_angle: phi,
        dilatancy_angle: psi,
        tensile_strength: t,
        softening: None,
        rate_effect: None,
    }
}

fn dp(c: f64, phi: f64, psi: f64) -> DruckerPrager {
    DruckerPrager {
        young_modulus: E,
        poisson_ratio: NU,
        cohesion: c,
        friction_angle: phi,
        dilatancy_angle: psi,
        softening: None,
        rate_effect: None,
    }
}

fn input<const D: usize>(stress: Matrix3<f64>, l: SMatrix<f64, D, D>, dt: f64) -> StressInput<D> {
    StressInput {
        velocity_gradient: l,
        dt,
        stress,
        pressure: 0.0,
        density: 2000.0,
    }
}

/// The law's stress for a trial state `s` (L = 0, so the elastic trial is `s` itself).
fn returned<R: Rheology<3>>(law: &R, s: Matrix3<f64>) -> Matrix3<f64> {
    law.update(&input::<3>(s, Matrix3::zeros(), 1e-3), &mut [0.0])
        .stress
}

fn principal(s: &Matrix3<f64>) -> [f64; 3] {
    let mut v: Vec<f64> = s.symmetric_eigen().eigenvalues.iter().copied().collect();
    v.sort_by(|a, b| b.partial_cmp(a).unwrap());
    [v[0], v[1], v[2]]
}

fn f_mc(law: &MohrCoulomb, s: &Matrix3<f64>) -> f64 {
    let p = principal(s);
    let (sp, cp) = law.friction_angle.to_radians().sin_cos();
    (p[0] - p[2]) + (p[0] + p[2]) * sp - 2.0 * law.cohesion * cp
}

fn diag(a: f64, b: f64, c: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(a, b, c))
}

/// An arbitrary rotation, to test states that are not diagonal in the lab frame.
fn rotation() -> Matrix3<f64> {
    nalgebra::Rotation3::from_axis_angle(
        &nalgebra::Unit::new_normalize(Vector3::new(1.0, -2.0, 0.5)),
        0.7,
    )
    .into_inner()
}

/// Principal elastic matrix times a flow vector: (K − 2G/3) tr(b) + 2G b.
fn de(b: [f64; 3]) -> Vector3<f64> {
    let k = E / (3.0 * (1.0 - 2.0 * NU));
    let g = E / (2.0 * (1.0 + NU));
    let tr = (k - 2.0 / 3.0 * g) * (b[0] + b[1] + b[2]);
    Vector3::new(
        tr + 2.0 * g * b[0],
        tr + 2.0 * g * b[1],
        tr + 2.0 * g * b[2],
    )
}

/// Non-negative coefficients (x, y) with x·a + y·b = v (least squares), and the residual.
fn two_cone(v: Vector3<f64>, a: Vector3<f64>, b: Vector3<f64>) -> (f64, f64, f64) {
    let m = nalgebra::Matrix3x2::from_columns(&[a, b]);
    let x = (m.transpose() * m).try_inverse().unwrap() * m.transpose() * v;
    ((x[0]), x[1], (m * x - v).norm() / v.norm())
}

#[test]
fn mc_inside_is_untouched() {
    let law = mc(1e4, 30.0, 0.0, None);
    let r = rotation();
    let s = r * diag(-1e5, -1.2e5, -1.5e5) * r.transpose();
    assert!(f_mc(&law, &s) < 0.0);
    assert_eq!(returned(&law, s), s);
}

#[test]
fn mc_main_plane_return_is_exact_and_non_associated() {
    // c = 10 kPa, φ = 30°, ψ = 10°: trial σ = (−1e5, −2e5, −6e5) has f = 1.33e5 Pa > 0.
    let law = mc(1e4, 30.0, 10.0, None);
    let r = rotation();
    let trial = diag(-1e5, -2e5, -6e5);
    let out = returned(&law, r * trial * r.transpose());
    let p = principal(&out);
    // On the surface: |f| ≤ 1e-9 · |σ| (issue tolerance).
    assert!(
        f_mc(&law, &out).abs() < 1e-9 * 6e5,
        "f = {}",
        f_mc(&law, &out)
    );
    // Corrector along Dᵉ b with b = (1 + sinψ, 0, −(1 − sinψ)) (flow from g, not f).
    let sq = 10f64.to_radians().sin();
    let dir = de([1.0 + sq, 0.0, sq - 1.0]);
    let corr = Vector3::new(-1e5 - p[0], -2e5 - p[1], -6e5 - p[2]);
    assert!(corr.cross(&dir).norm() < 1e-9 * corr.norm() * dir.norm());
    assert!(corr.dot(&dir) > 0.0);
    // Principal directions unchanged: R diag(p) Rᵀ.
    assert!((out - r * diag(p[0], p[1], p[2]) * r.transpose()).norm() < 1e-9 * 6e5);
}

#[test]
fn mc_edge_returns() {
    let law = mc(1e4, 30.0, 10.0, None);
    let sq = 10f64.to_radians().sin();
    // Triaxial-compression edge σ1 = σ2 (b13 and b23 active), from a trial on and near it.
    for trial in [[-1e5, -1e5, -6e5], [-1e5, -1.02e5, -6e5]] {
        let out = returned(&law, diag(trial[0], trial[1], trial[2]));
        let p = principal(&out);
        assert!(f_mc(&law, &out).abs() < 1e-9 * 6e5);
        assert!((p[0] - p[1]).abs() < 1e-9 * 6e5, "{p:?}");
        let corr = Vector3::new(trial[0] - p[0], trial[1] - p[1], trial[2] - p[2]);
        let (x, y, res) = two_cone(
            corr,
            de([1.0 + sq, 0.0, sq - 1.0]),
            de([0.0, 1.0 + sq, sq - 1.0]),
        );
        assert!(x >= 0.0 && y >= 0.0 && res < 1e-9, "{x} {y} {res}");
    }
    // Triaxial-extension edge σ2 = σ3 (b13 and b12 active).
    for trial in [[-1e5, -6e5, -6e5], [-1e5, -5.9e5, -6e5]] {
        let out = returned(&law, diag(trial[0], trial[1], trial[2]));
        let p = principal(&out);
        assert!(f_mc(&law, &out).abs() < 1e-9 * 6e5);
        assert!((p[1] - p[2]).abs() < 1e-9 * 6e5, "{p:?}");
        let corr = Vector3::new(trial[0] - p[0], trial[1] - p[1], trial[2] - p[2]);
        let (x, y, res) = two_cone(
            corr,
            de([1.0 + sq, 0.0, sq - 1.0]),
            de([1.0 + sq, sq - 1.0, 0.0]),
        );
        assert!(x >= 0.0 && y >= 0.0 && res < 1e-9, "{x} {y} {res}");
    }
}

#[test]
fn mc_apex_returns() {
    // Apex σ = c cotφ I (c = 10 kPa, φ = 30° ⇒ 17320.5 Pa), for ψ = φ (reachable by the flow)
    // and ψ = 0 (deviatoric flow: the documented fallback to the apex).
    let apex = 1e4 / 30f64.to_radians().tan();
    for psi in [30.0, 0.0] {
        let law = mc(1e4, 30.0, psi, None);
        for trial in [diag(1e5, 1e5, 1e5), diag(5e4, 4e4, 3e4)] {
            let out = returned(&law, trial);
            assert!(
                (out - Matrix3::identity() * apex).norm() < 1e-9 * apex,
                "ψ = {psi}: {out}"
            );
        }
    }
    // c = 0: the apex is the origin; no NaN, stress returns to zero.
    let law = mc(0.0, 30.0, 0.0, None);
    for trial in [diag(1e5, 1e5, 1e5), diag(1e3, -1e3, -2e3), Matrix3::zeros()] {
        let out = returned(&law, trial);
        assert!(out.iter().all(|v| v.is_finite()));
        assert!(f_mc(&law, &out) <= 1e-9 * 1e5);
    }
    assert!(returned(&law, diag(1e5, 1e5, 1e5)).norm() < 1e-9 * 1e5);
}

#[test]
fn mc_tension_cut_off() {
    // σt = 1 kPa < apex 17.3 kPa. Trial with only σ1 above σt (f < 0): Rankine return,
    // σ1 = σt, corrector along Dᵉ e1 = (λ + 2G, λ, λ).
    let law = mc(1e4, 30.0, 0.0, Some(1e3));
    let trial = [5e3, -1e4, -1.2e4];
    let out = returned(&law, diag(trial[0], trial[1], trial[2]));
    let p = principal(&out);
    assert!((p[0] - 1e3).abs() < 1e-9 * 1.2e4);
    let corr = Vector3::new(trial[0] - p[0], trial[1] - p[1], trial[2] - p[2]);
    assert!(
        corr.cross(&de([1.0, 0.0, 0.0])).norm() < 1e-9 * corr.norm() * de([1.0, 0.0, 0.0]).norm()
    );
    // Hydrostatic tension returns to the tension apex σt I.
    let out = returned(&law, diag(1e5, 1e5, 1e5));
    assert!((out - Matrix3::identity() * 1e3).norm() < 1e-9 * 1e5);
    // Every returned state is admissible and a fixed point of the return.
    let r = rotation();
    for trial in [
        [5e3, 4e3, -1e4],
        [5e3, -1e4, -6e4],
        [2e4, 1e4, -3e5],
        [1e5, -2e5, -2e5],
        [3e3, 3e3, 3e3],
        [-1e4, -1e4, -9e4],
    ] {
        let out = returned(&law, r * diag(trial[0], trial[1], trial[2]) * r.transpose());
        let p = principal(&out);
        assert!(
            f_mc(&law, &out) <= 1e-9 * 3e5 && p[0] <= 1e3 * (1.0 + 1e-9),
            "{trial:?} → {p:?}"
        );
        let again = returned(&law, out);
        assert!(
            (again - out).norm() <= 1e-9 * out.norm().max(1.0),
            "{trial:?}"
        );
    }
}

/// Drive a 3D point with axial strain rate −ε̇ on z and lateral stress held at `sr` on x and y
/// (secant iteration on the lateral rate). Returns the final stress.
fn triaxial<R: Rheology<3>>(law: &R, sr: f64, steps: usize) -> Matrix3<f64> {
    let dt = 1e-4; // strain increment per step with ε̇ = 1
    let mut s = Matrix3::identity() * sr;
    let mut state = [0.0];
    for _ in 0..steps {
        let run = |er: f64, st: &mut [f64; 1]| {
            let l = diag(er, er, -1.0);
            law.update(&input::<3>(s, l, dt), st).stress
        };
        let (mut a, mut b) = (0.0, NU);
        let (mut fa, mut fb) = (
            run(a, &mut state.clone())[(0, 0)] - sr,
            run(b, &mut state.clone())[(0, 0)] - sr,
        );
        for _ in 0..60 {
            if fb.abs() < 1e-11 * sr.abs() || fb == fa {
                break;
            }
            let c = b - fb * (b - a) / (fb - fa);
            (a, fa) = (b, fb);
            b = c;
            fb = run(b, &mut state.clone())[(0, 0)] - sr;
        }
        s = run(b, &mut state);
    }
    s
}

#[test]
fn mc_triaxial_compression_reaches_analytic_peak() {
    // Confining σr = −100 kPa; MC peak (σ1 = σ2 = σr, σ3 = σa on f = 0):
    // σa = (σr (1 + sinφ) − 2c cosφ) / (1 − sinφ) (tension positive). Tolerance 1e-6.
    for (c, phi, psi) in [(1e4, 30.0, 0.0), (0.0, 35.0, 5.0), (5e3, 20.0, 20.0)] {
        let law = mc(c, phi, psi, None);
        let (sp, cp) = f64::to_radians(phi).sin_cos();
        let sr = -1e5;
        let peak = (sr * (1.0 + sp) - 2.0 * c * cp) / (1.0 - sp);
        let s = triaxial(&law, sr, 400);
        assert!(
            (s[(2, 2)] - peak).abs() < 1e-6 * peak.abs(),
            "φ = {phi}: {} vs {peak}",
            s[(2, 2)]
        );
        assert!((s[(0, 0)] - sr).abs() < 1e-9 * sr.abs());
    }
}

/// Plane-strain (2D) compression: ε̇yy = −1, σxx held at `sr`, ε_zz = 0.
fn plane_strain<R: Rheology<2>>(law: &R, sr: f64, steps: usize) -> Matrix3<f64> {
    let dt = 1e-4;
    let mut s = Matrix3::identity() * sr;
    for _ in 0..steps {
        let run = |ex: f64| {
            law.update(
                &input::<2>(s, Matrix2::new(ex, 0.0, 0.0, -1.0), dt),
                &mut [0.0],
            )
            .stress
        };
        let (mut a, mut b) = (0.0, NU);
        let (mut fa, mut fb) = (run(a)[(0, 0)] - sr, run(b)[(0, 0)] - sr);
        for _ in 0..60 {
            if fb.abs() < 1e-11 * sr.abs() || fb == fa {
                break;
            }
            let c = b - fb * (b - a) / (fb - fa);
            (a, fa) = (b, fb);
            b = c;
            fb = run(b)[(0, 0)] - sr;
        }
        s = run(b);
    }
    s
}

#[test]
fn plane_strain_compression_reaches_analytic_peak() {
    // MC plane strain: σzz is intermediate, so the same f = 0 with σ1 = σxx, σ3 = σyy:
    // σyy = (σr (1 + sinφ) − 2c cosφ) / (1 − sinφ). MC tolerance 1e-6.
    let (c, phi) = (1e4, 30.0);
    let (sp, cp) = f64::to_radians(phi).sin_cos();
    let sr = -1e5;
    let peak = (sr * (1.0 + sp) - 2.0 * c * cp) / (1.0 - sp);
    for psi in [0.0, 10.0] {
        let s = plane_strain(&mc(c, phi, psi, None), sr, 400);
        assert!(
            (s[(1, 1)] - peak).abs() < 1e-6 * peak.abs(),
            "ψ = {psi}: {} vs {peak}",
            s[(1, 1)]
        );
        assert!(s[(2, 2)] <= sr && s[(2, 2)] >= peak, "σzz intermediate");
    }
    // Drucker–Prager with the plane-strain match for its flow rule has the same plane-strain
    // limit (drucker_prager.rs, module docs; for ψ = φ de Souza Neto et al. 2008, §6.4.3);
    // reached asymptotically once the elastic out-of-plane strain rate has died out.
    // Tolerance 1e-6.
    let s = plane_strain(&dp(c, phi, phi), sr, 3000);
    assert!(
        (s[(1, 1)] - peak).abs() < 1e-6 * peak.abs(),
        "DP: {} vs {peak}",
        s[(1, 1)]
    );
}

/// Drucker–Prager's plane-strain limit equals Mohr–Coulomb's over a range of friction and
/// dilatancy angles, not only for associated flow. Reference: the Mohr–Coulomb plane-strain
/// peak `σyy = (σr (1 + sinφ) − 2c cosφ)/(1 − sinφ)` (σzz intermediate), which the
/// `mohr_coulomb` law reaches to 1e-6 (test above). Tolerance 1e-4 relative: the cone with
/// ψ < φ reaches the limit only as the elastic out-of-plane strain rate decays (8000 steps of
/// 1e-4 strain; at 3000, φ 40° ψ 0 was still 1.2e-4 short). With the associated constants
/// used for every ψ (the law before), φ 30° ψ 0 gives σyy = −3.219e5 against −3.346e5
/// (η = 0.480 instead of sin 30° = 0.5, ξ = 0.961 instead of cos 30°): 3.8 % weaker.
#[test]
fn dp_plane_strain_limit_matches_mohr_coulomb_for_any_dilatancy() {
    let (c, sr) = (1e4, -1e5);
    for phi in [10.0, 20.0, 30.0, 40.0] {
        let (sp, cp) = f64::to_radians(phi).sin_cos();
        let peak = (sr * (1.0 + sp) - 2.0 * c * cp) / (1.0 - sp);
        for psi in [0.0, 0.5 * phi, phi] {
            let s = plane_strain(&dp(c, phi, psi), sr, 8000);
            assert!(
                (s[(1, 1)] - peak).abs() < 1e-4 * peak.abs(),
                "φ {phi}, ψ {psi}: σyy {} vs Mohr–Coulomb {peak}",
                s[(1, 1)]
            );
        }
    }
}

/// The general match reduces to its two closed forms: ψ = φ gives de Souza Neto et al.'s
/// eq. 6.123 constants, ψ = 0 gives (sinφ, cosφ, 0); the apex ξ/η stays cotφ. Tolerance 1e-14.
#[test]
fn dp_match_reduces_to_associated_and_isochoric_forms() {
    use landslide_rheology::drucker_prager::plane_strain_match;
    for phi_deg in [5.0f64, 15.0, 30.0, 45.0, 60.0] {
        let phi = phi_deg.to_radians();
        let (eta_a, xi_a) = plane_strain_constants(phi);
        let (eta, xi, eta_bar) = plane_strain_match(phi, phi);
        assert!(
            (eta - eta_a).abs() < 1e-14
                && (xi - xi_a).abs() < 1e-14
                && (eta_bar - eta_a).abs() < 1e-14
        );
        let (eta, xi, eta_bar) = plane_strain_match(phi, 0.0);
        assert!(
            (eta - phi.sin()).abs() < 1e-14 && (xi - phi.cos()).abs() < 1e-14 && eta_bar == 0.0
        );
        for psi in [0.0, 0.3 * phi, phi] {
            let (eta, xi, _) = plane_strain_match(phi, psi);
            assert!(
                (xi / eta - 1.0 / phi.tan()).abs() < 1e-13,
                "φ {phi_deg}, ψ/φ {}",
                psi / phi
            );
        }
    }
}

#[test]
fn mc_softening_reaches_residual_cohesion() {
    // Tresca (φ = 0), c_peak = 10 kPa, S_t = 40 (paper 002), ξ95 = 0.05; plane-strain simple
    // shear to γ = 1. Residual: (σ1 − σ3)/2 = c_peak/S_t = 250 Pa, to 1e-6.
    let mut law = mc(1e4, 0.0, 0.0, None);
    law.softening = Some(Softening {
        sensitivity: 40.0,
        strain_95: 0.05,
        residual_friction_angle: None,
        internal_length: None,
        nonlocal_factor: None,
    });
    assert_eq!(Rheology::<2>::state_len(&law), 1);
    let mut s = Matrix3::identity() * -1e5;
    let mut state = [0.0];
    let l = Matrix2::new(0.0, 1.0, 0.0, 0.0);
    for _ in 0..10_000 {
        s = law.update(&input::<2>(s, l, 1e-4), &mut state).stress;
    }
    let p = principal(&s);
    assert!(((p[0] - p[2]) / 2.0 - 250.0).abs() < 1e-6 * 250.0, "{p:?}");
    // Nearly all of γ = 1 is plastic: ξ within the elastic strain 2c/G ≈ 5e-3 of it.
    assert!(
        state[0] > 0.99 && state[0] <= 1.0 + 1e-9,
        "ξ = {}",
        state[0]
    );
    assert_eq!(Rheology::<2>::plastic_strain(&law, &state), Some(state[0]));
}

#[test]
fn dp_return_inside_and_apex() {
    let law = dp(1e4, 30.0, 10.0);
    let r = rotation();
    // Inside: untouched.
    let inside = r * diag(-1e5, -1.1e5, -1.2e5) * r.transpose();
    assert!(law.yield_function(&inside, 0.0, 0.0) < 0.0);
    assert_eq!(returned(&law, inside), inside);
    // Outside: onto the cone, |f| ≤ 1e-9 |σ|, deviator direction kept.
    let trial = r * diag(-1e5, -2e5, -6e5) * r.transpose();
    let out = returned(&law, trial);
    assert!(law.yield_function(&out, 0.0, 0.0).abs() < 1e-9 * 6e5);
    let dev = |m: &Matrix3<f64>| m - Matrix3::identity() * (m.trace() / 3.0);
    assert!((dev(&out).normalize() - dev(&trial).normalize()).norm() < 1e-12);
    // Apex: ξc/η = c cotφ.
    let (eta, xi) = plane_strain_constants(30f64.to_radians());
    assert!((xi / eta - 1.0 / 30f64.to_radians().tan()).abs() < 1e-14);
    let out = returned(&law, diag(1e5, 1e5, 1.2e5));
    let apex = 1e4 / 30f64.to_radians().tan();
    assert!((out - Matrix3::identity() * apex).norm() < 1e-9 * apex);
    // c = 0, φ = 30: apex at the origin, no NaN.
    let out = returned(&dp(0.0, 30.0, 0.0), diag(1e5, 1e4, 1e5));
    assert!(out.norm() < 1e-9 * 1e5);
}

/// φ = 0 and c = 0 (a frictionless, cohesionless limit the stability suite sweeps): the cone
/// degenerates to the hydrostatic axis, so the return keeps the mean stress and removes the
/// whole deviator. Many random-ish trial states, because the failure this guards against came
/// from rounding (the cone/apex test a hair negative, then 0/0 at the apex).
#[test]
fn dp_without_friction_or_cohesion_returns_to_the_mean_stress() {
    let law = dp(0.0, 0.0, 0.0);
    let r = rotation();
    for k in 1..200 {
        let a = k as f64;
        let trial = r * diag(-1e3 * a, -1.7e3 * a + 0.3, -0.9e3 * a - 1e-3 * a * a) * r.transpose();
        let out = returned(&law, trial);
        assert!(out.iter().all(|v| v.is_finite()), "NaN for trial {k}");
        let mean = trial.trace() / 3.0;
        assert!(
            (out - Matrix3::identity() * mean).norm() <= 1e-9 * trial.norm(),
            "{k}"
        );
    }
}

#[test]
fn rigid_rotation_keeps_invariants() {
    // Pure spin for 5000 steps (ω dt = 0.01, 50 rad): eigenvalues unchanged to 1e-10 relative,
    // for MC and DP, in 3D and in plane strain.
    let r = rotation();
    let s0 = r * diag(-1e5, -1.5e5, -2.5e5) * r.transpose();
    let e0 = principal(&s0);
    let axis = Vector3::new(0.3, -1.0, 2.0).normalize();
    let w = axis.cross_matrix(); // ω = 1 rad/s
    let check = |s: &Matrix3<f64>, e0: &[f64; 3]| {
        let e = principal(s);
        for k in 0..3 {
            assert!(
                (e[k] - e0[k]).abs() < 1e-10 * e0[2].abs(),
                "{e:?} vs {e0:?}"
            );
        }
    };
    let mc_law = mc(1e6, 30.0, 0.0, None);
    let dp_law = dp(1e6, 30.0, 0.0);
    let (mut a, mut b) = (s0, s0);
    for _ in 0..5000 {
        a = mc_law.update(&input::<3>(a, w, 0.01), &mut []).stress;
        b = dp_law.update(&input::<3>(b, w, 0.01), &mut []).stress;
    }
    check(&a, &e0);
    check(&b, &e0);
    // The stress really rotated (it is not the initial tensor).
    assert!((a - s0).norm() > 1e3);
    // Plane strain.
    let s2 = Matrix3::new(-1e5, 3e4, 0.0, 3e4, -2e5, 0.0, 0.0, 0.0, -1.4e5);
    let e2 = principal(&s2);
    let w2 = Matrix2::new(0.0, -1.0, 1.0, 0.0);
    let mut c = s2;
    for _ in 0..5000 {
        c = mc_law.update(&input::<2>(c, w2, 0.01), &mut []).stress;
    }
    check(&c, &e2);
    assert_eq!(c[(0, 2)], 0.0);
}

#[test]
fn objective_trial_is_first_order_jaumann() {
    // σ_trial = σ + dt (C:D + Wσ − σW) + O(dt²): halving dt divides the gap by ≈ 4.
    let law = mc(1e8, 30.0, 0.0, None);
    let s = rotation() * diag(-1e5, -1.5e5, -2.5e5) * rotation().transpose();
    let l = Matrix3::new(0.1, -2.0, 0.7, 1.3, -0.2, 0.4, -0.5, 0.9, 0.3);
    let d = (l + l.transpose()) * 0.5;
    let w = (l - l.transpose()) * 0.5;
    let k = E / (3.0 * (1.0 - 2.0 * NU));
    let g = E / (2.0 * (1.0 + NU));
    let rate =
        Matrix3::identity() * ((k - 2.0 * g / 3.0) * d.trace()) + d * (2.0 * g) + w * s - s * w;
    let gap =
        |dt: f64| (law.update(&input::<3>(s, l, dt), &mut []).stress - (s + rate * dt)).norm();
    let ratio = gap(1e-3) / gap(5e-4);
    assert!((ratio - 4.0).abs() < 0.1, "ratio {ratio}");
}

#[test]
fn mc_return_regions_cover_principal_space() {
    // Random ordered trial states all around the surface (deterministic LCG). With a
    // tension cut-off, or with ψ > 0 (apex reachable by the flow), some candidate must match
    // exactly: the fallback is never used. Every result is admissible, ordered and on the
    // boundary (1e-9 of the 100 kPa stress scale).
    use landslide_rheology::elastic::Moduli;
    use landslide_rheology::mohr_coulomb::{classified_return, McSurface, ReturnKind};
    let moduli = Moduli::from_young_poisson(E, NU);
    let mut x = 0.271_828f64;
    let mut next = || {
        x = (x * 7919.0 + 0.2917).fract();
        x
    };
    let surfaces = [
        McSurface::new(1e4, 30f64.to_radians(), 10f64.to_radians(), Some(2e3)),
        McSurface::new(1e4, 30f64.to_radians(), 30f64.to_radians(), None),
        McSurface::new(0.0, 35f64.to_radians(), 5f64.to_radians(), Some(0.0)),
        McSurface::new(1e4, 0.0, 0.0, Some(5e3)),
    ];
    for surf in &surfaces {
        let mut seen = std::collections::HashSet::new();
        for _ in 0..20_000 {
            let mut t = [
                (next() - 0.7) * 1e5,
                (next() - 0.7) * 1e5,
                (next() - 0.7) * 1e5,
            ];
            t.sort_by(|a, b| b.partial_cmp(a).unwrap());
            if surf.yield_function(&t) <= 0.0 && t[0] <= surf.tension {
                continue;
            }
            let (s, kind) = classified_return(t, surf, &moduli);
            seen.insert(format!("{kind:?}"));
            assert_ne!(kind, ReturnKind::Fallback, "{t:?} on {surf:?}");
            let tol = 1e-9 * 1e5;
            assert!(
                surf.yield_function(&s) <= tol && s[0] <= surf.tension + tol,
                "{t:?} → {s:?}"
            );
            assert!(s[0] >= s[1] - tol && s[1] >= s[2] - tol, "{t:?} → {s:?}");
            // On the boundary, not inside: one of the two functions is active.
            let active = surf.yield_function(&s).max(s[0] - surf.tension);
            assert!(active >= -tol, "{t:?} → {s:?} is strictly inside");
        }
        eprintln!("{surf:?}: {seen:?}");
    }
}
