//! The at-rest (K0) stress state of a law: `K0 = Δσ_h/Δσ_v` under a small uniaxial
//! compression along gravity from σ = 0, and the stress `σ_v [K0 I + (1 − K0) ĝĝᵀ]` built
//! from it. For an isotropic elastic response K0 = ν/(1 − ν), the state of a laterally
//! confined layer (Potts & Zdravković 1999, the "K0 procedure"); asking the law rather than
//! using the formula keeps any law's own elastic response. Both methods' geostatic starts use
//! these, so an SPH and an MPM run of one scene start from the same stress.

use crate::law::{Rheology, StressInput};
use crate::registry::Law;
use nalgebra::{Matrix3, SVector, Vector3};

/// K0 of `law` at density `rho0` for gravity along `g_hat` (unit); `None` if the law does not
/// answer a uniaxial compression with a compressive vertical stress (e.g. a fluid).
pub fn measured_k0<const D: usize>(law: &Law, rho0: f64, g_hat: &SVector<f64, D>) -> Option<f64> {
    let eps = 1e-7;
    let l = -(g_hat * g_hat.transpose()) * eps;
    let mut state = vec![0.0; Rheology::<D>::state_len(law)];
    let out = Rheology::<D>::update(
        law,
        &StressInput {
            velocity_gradient: l,
            dt: 1.0,
            stress: Matrix3::zeros(),
            pressure: 0.0,
            density: rho0,
        },
        &mut state,
    );
    let gv = embed(g_hat);
    // A horizontal direction: out of plane in 2D (axis 2), else the first axis most normal to ĝ.
    let h = if D == 2 {
        Vector3::new(0.0, 0.0, 1.0)
    } else {
        let mut best = Vector3::zeros();
        for a in 0..3 {
            let e = Vector3::ith(a, 1.0);
            let t = e - gv * gv.dot(&e);
            if t.norm() > best.norm() {
                best = t;
            }
        }
        best.normalize()
    };
    let sv = gv.dot(&(out.stress * gv));
    let k0 = h.dot(&(out.stress * h)) / sv;
    (sv < 0.0 && k0.is_finite() && k0 > 0.0).then_some(k0)
}

/// `σ_v [K0 I + (1 − K0) ĝĝᵀ]` (σ_v < 0 in compression, tension positive as everywhere).
pub fn k0_stress<const D: usize>(sigma_v: f64, k0: f64, g_hat: &SVector<f64, D>) -> Matrix3<f64> {
    let gv = embed(g_hat);
    (Matrix3::identity() * k0 + gv * gv.transpose() * (1.0 - k0)) * sigma_v
}

/// A D-vector in 3D (zeros beyond D).
fn embed<const D: usize>(v: &SVector<f64, D>) -> Vector3<f64> {
    Vector3::from_fn(|a, _| if a < D { v[a] } else { 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elastic_k0_is_nu_over_one_minus_nu_in_2d_and_3d() {
        // Reference: uniaxial strain of an isotropic elastic solid, K0 = ν/(1 − ν), for
        // ν = 0.2, 0.3, 0.4 (tolerance 1e-6: the elastic trial is linear). φ = 40° keeps that
        // state inside the cohesionless Mohr–Coulomb cone ((1 − K0)/(1 + K0) < sin φ).
        for nu in [0.2, 0.3, 0.4] {
            let law: Law = serde_json::from_value(serde_json::json!({
                "law": "mohr_coulomb", "young_modulus": 2e6, "poisson_ratio": nu,
                "cohesion": 0.0, "friction_angle": 40.0
            }))
            .unwrap();
            let k2 = measured_k0::<2>(&law, 2000.0, &SVector::<f64, 2>::new(0.0, -1.0)).unwrap();
            let k3 =
                measured_k0::<3>(&law, 2000.0, &SVector::<f64, 3>::new(0.0, 0.0, -1.0)).unwrap();
            for k0 in [k2, k3] {
                assert!((k0 - nu / (1.0 - nu)).abs() < 1e-6, "ν {nu}: K0 {k0}");
            }
        }
    }

    #[test]
    fn a_fluid_has_no_k0_and_the_stress_is_k0_weighted() {
        let water: Law = serde_json::from_value(serde_json::json!({
            "law": "newtonian", "viscosity": 1e-3
        }))
        .unwrap();
        assert!(measured_k0::<2>(&water, 1000.0, &SVector::<f64, 2>::new(0.0, -1.0)).is_none());
        // σ_v = −100 Pa, K0 = 0.5, ĝ = −e_y: σ_yy = −100, σ_xx = σ_zz = −50, no shear.
        let s = k0_stress(-100.0, 0.5, &SVector::<f64, 2>::new(0.0, -1.0));
        assert_eq!(
            (s[(1, 1)], s[(0, 0)], s[(2, 2)], s[(0, 1)]),
            (-100.0, -50.0, -50.0, 0.0)
        );
    }
}
