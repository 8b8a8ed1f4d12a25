//! Viscous and viscoplastic laws in simple shear `v_x = γ̇ y` (so `L_xy = γ̇`, `|γ̇| = γ̇`,
//! `τ = σ_xy`), against their closed forms. Tolerances are stated per test.

use landslide_rheology::{
    Bingham, CoulombYield, Eos, HerschelBulkley, Newtonian, Rheology, Softening, StressInput,
};
use nalgebra::{Matrix2, Matrix3};

fn shear2(rate: f64, pressure: f64) -> StressInput<2> {
    StressInput {
        velocity_gradient: Matrix2::new(0.0, rate, 0.0, 0.0),
        dt: 1e-3,
        stress: Matrix3::zeros(),
        pressure,
        density: 1000.0,
    }
}

fn tau<R: Rheology<2>>(law: &R, rate: f64, pressure: f64) -> f64 {
    law.update(&shear2(rate, pressure), &mut []).stress[(0, 1)]
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

const RATES: [f64; 7] = [1e-6, 1e-3, 0.05, 1.0, 7.5, 1e2, 1e4];

#[test]
fn newtonian_simple_shear() {
    // τ = μ γ̇ and σ_xx = σ_yy = −p (D' has no normal part in simple shear), to 1e-12.
    let law = Newtonian { viscosity: 1e-3 };
    for g in RATES {
        let out = law.update(&shear2(g, 2e3), &mut []);
        assert!(rel(out.stress[(0, 1)], 1e-3 * g) < 1e-12);
        assert!(rel(out.stress[(0, 0)], -2e3) < 1e-12 && rel(out.stress[(2, 2)], -2e3) < 1e-12);
    }
}

#[test]
fn bingham_simple_shear_closed_form() {
    // Closed form: τ = μ γ̇ + τy (1 − e^(−mγ̇)); paper 001 parameters τy = 20 kPa, μ = 100 Pa·s.
    let law = Bingham {
        viscosity: 100.0,
        yield_stress: 20e3,
        regularisation: 100.0,
    };
    for g in RATES {
        let expect = 100.0 * g + 20e3 * (-(-100.0 * g).exp_m1());
        assert!(rel(tau(&law, g, 0.0), expect) < 1e-12, "γ̇ = {g}");
    }
    // Exact zero-rate limit μ + τy m, with no division by zero.
    let out = law.update(&shear2(0.0, 0.0), &mut []);
    assert_eq!(out.apparent_viscosity, 100.0 + 20e3 * 100.0);
    assert_eq!(
        Rheology::<2>::max_apparent_viscosity(&law),
        100.0 + 20e3 * 100.0
    );
    assert_eq!(out.stress[(0, 1)], 0.0);
}

#[test]
fn herschel_bulkley_simple_shear_closed_form() {
    // Closed form: τ = K γ̇ⁿ + τy (1 − e^(−mγ̇)), to 1e-12 (paper 000: n = 2, m = 100).
    for n in [2.0, 1.0, 0.5] {
        let law = HerschelBulkley {
            consistency: 3.0,
            flow_index: n,
            yield_stress: 50.0,
            regularisation: 100.0,
            shear_rate_floor: 1e-3,
            max_viscosity: None,
        };
        for g in RATES.iter().copied().filter(|&g| g >= 1e-3) {
            let expect = 3.0 * g.powf(n) + 50.0 * (-(-100.0 * g).exp_m1());
            assert!(rel(tau(&law, g, 0.0), expect) < 1e-12, "n = {n}, γ̇ = {g}");
        }
    }
    // n < 1 below the floor: the power-law part is K γ̇_floor^(n−1) (documented floor).
    let thin = HerschelBulkley {
        consistency: 3.0,
        flow_index: 0.5,
        yield_stress: 0.0,
        regularisation: 100.0,
        shear_rate_floor: 1e-3,
        max_viscosity: None,
    };
    let eta0 = thin.apparent_viscosity(0.0);
    assert!(rel(eta0, 3.0 * 1e-3f64.powf(-0.5)) < 1e-12);
    assert!(rel(Rheology::<2>::max_apparent_viscosity(&thin), eta0) < 1e-12);
    // Shear thickening without a cap is unbounded; with one it is the cap.
    let thick = HerschelBulkley {
        flow_index: 2.0,
        max_viscosity: Some(10.0),
        ..thin
    };
    assert_eq!(Rheology::<2>::max_apparent_viscosity(&thick), 10.0);
    assert_eq!(thick.apparent_viscosity(1e6), 10.0);
}

/// Mean relative error of the regularised shear stress against the ideal law
/// `τ = τy + μ γ̇` over log-spaced rates 1e-3 … 10 s⁻¹ (error is τy e^(−mγ̇) in closed form).
fn bingham_error(m: f64) -> f64 {
    let law = Bingham {
        viscosity: 10.0,
        yield_stress: 1e3,
        regularisation: m,
    };
    let n = 41;
    (0..n)
        .map(|i| {
            let g = 10f64.powf(-3.0 + 4.0 * i as f64 / (n - 1) as f64);
            let ideal = 1e3 + 10.0 * g;
            (tau(&law, g, 0.0) - ideal).abs() / ideal
        })
        .sum::<f64>()
        / n as f64
}

#[test]
fn regularisation_converges_to_ideal_bingham() {
    // m = 1e2, 1e3, 1e4: the error τy e^(−mγ̇) shrinks as m grows; on log-spaced rates its
    // mean falls roughly ∝ 1/m. Required: each decade of m cuts it by at least 5×.
    let e: Vec<f64> = [1e2, 1e3, 1e4].iter().map(|&m| bingham_error(m)).collect();
    eprintln!("Bingham mean rel. error for m = 1e2, 1e3, 1e4: {e:?}");
    assert!(e[0] / e[1] > 5.0 && e[1] / e[2] > 5.0, "{e:?}");
    // Same for HBP (n = 2) against τy + K γ̇².
    let hbp_err = |m: f64| {
        let law = HerschelBulkley {
            consistency: 2.0,
            flow_index: 2.0,
            yield_stress: 1e3,
            regularisation: m,
            shear_rate_floor: 1e-3,
            max_viscosity: None,
        };
        (0..41)
            .map(|i| {
                let g = 10f64.powf(-3.0 + 0.1 * i as f64);
                let ideal = 1e3 + 2.0 * g * g;
                (tau(&law, g, 0.0) - ideal).abs() / ideal
            })
            .sum::<f64>()
    };
    let h: Vec<f64> = [1e2, 1e3, 1e4].iter().map(|&m| hbp_err(m)).collect();
    assert!(h[0] / h[1] > 5.0 && h[1] / h[2] > 5.0, "{h:?}");
}

fn coulomb(softening: Option<Softening>) -> CoulombYield {
    CoulombYield {
        cohesion: 1e3,
        friction_angle: 30.0,
        viscosity: 0.0,
        regularisation: 1e4,
        max_viscosity: 1e6,
        softening,
        rate_effect: None,
    }
}

#[test]
fn coulomb_yield_above_and_below_yield() {
    let law = coulomb(None);
    let p = 1e4;
    let tau_y = 1e3 + p * 30f64.to_radians().tan(); // paper 000 eq. 6, τ = c + σ tanφ
                                                    // Above yield (m γ̇ = 1e4 ⇒ e^(−mγ̇) = 0, η = τy/γ̇ < cap): τ = c + p tanφ to 1e-9.
    for g in [1.0, 10.0, 100.0] {
        assert!(rel(tau(&law, g, p), tau_y) < 1e-9, "γ̇ = {g}");
    }
    // Below yield: large but bounded apparent viscosity, equal to the cap.
    for g in [0.0, 1e-12, 1e-6] {
        let out = law.update(&shear2(g, p), &mut []);
        assert!(out.apparent_viscosity.is_finite());
        assert!(out.apparent_viscosity <= Rheology::<2>::max_apparent_viscosity(&law));
        assert_eq!(out.apparent_viscosity, 1e6);
    }
    // Tension (p < 0) is clamped: τy = c.
    assert!(rel(tau(&law, 10.0, -5e4), 1e3) < 1e-9);
    assert_eq!(Rheology::<2>::state_len(&law), 0);
}

#[test]
fn coulomb_yield_softening_reaches_residual() {
    // S_t = 40 (paper 002): after ξ ≫ ξ95 the cohesion is c/40; with p = 0, τ = c/40.
    let law = coulomb(Some(Softening {
        sensitivity: 40.0,
        strain_95: 0.1,
        residual_friction_angle: None,
        internal_length: None,
        nonlocal_factor: None,
    }));
    assert_eq!(Rheology::<2>::state_len(&law), 1);
    let mut state = [0.0];
    let input = shear2(10.0, 0.0);
    for _ in 0..300 {
        law.update(&input, &mut state);
    }
    // ξ = Σ |γ̇| dt = 300 · 10 · 1e-3 = 3 (exact sum).
    assert!(rel(state[0], 3.0) < 1e-12);
    let t = law.update(&input, &mut state).stress[(0, 1)];
    assert!(rel(t, 1e3 / 40.0) < 1e-9, "τ = {t}");
}

#[test]
fn two_d_equals_embedded_three_d() {
    // Plane strain: the 2D law equals the 3D law with a zero third row/column of L.
    let law = Bingham {
        viscosity: 5.0,
        yield_stress: 100.0,
        regularisation: 50.0,
    };
    let l2 = Matrix2::new(0.3, 1.2, -0.4, -0.1);
    let mut l3 = Matrix3::zeros();
    l3.fixed_view_mut::<2, 2>(0, 0).copy_from(&l2);
    let i2 = StressInput::<2> {
        velocity_gradient: l2,
        ..shear2(0.0, 10.0)
    };
    let i3 = StressInput::<3> {
        velocity_gradient: l3,
        dt: i2.dt,
        stress: i2.stress,
        pressure: i2.pressure,
        density: i2.density,
    };
    let a = law.update(&i2, &mut []).stress;
    let b = law.update(&i3, &mut []).stress;
    assert!((a - b).norm() < 1e-12 * a.norm());
}

#[test]
fn eos_tait_and_linear() {
    // Tait (paper 000 eq. 3): p = c0² ρ0/γ [(ρ/ρ0)^γ − 1]; linear: p = c0² (ρ − ρ0).
    let tait = Eos::default();
    assert_eq!(tait.pressure(1000.0, 1000.0, 30.0), 0.0);
    let expect = 900.0 * 1000.0 / 7.0 * (1.01f64.powi(7) - 1.0);
    assert!(rel(tait.pressure(1010.0, 1000.0, 30.0), expect) < 1e-12);
    let lin = Eos::Linear {
        sound_speed: Some(20.0),
    };
    assert!(rel(lin.pressure(1010.0, 1000.0, 20.0), 400.0 * 10.0) < 1e-12);
    assert_eq!(lin.fixed_sound_speed(), Some(20.0));
}
