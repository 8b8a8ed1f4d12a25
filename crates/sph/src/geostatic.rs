//! The at-rest initial state of scenes with saturated soil: total vertical stress from the
//! overburden of each particle's column (water above the soil surface + ρ_sat g × depth),
//! and the K0 effective stress of saturated elastoplastic soil.
//!
//! For a moving particle with ĝ the unit gravity direction:
//! `p_v = |g| (Σ_{q above it in its column} m_q + m_p/2) / dp^(D−1)` (compression positive),
//! columns being the seeding lattice lines of width dp along the axis most aligned with
//! gravity (walls are not material and carry nothing). Every EOS particle then starts at the
//! density of its own EOS at p_v, which is the hydrostatic pressure of a layered fluid
//! (Σ ρ_k g h_k), so a heavy layer under a light one starts in equilibrium.
//!
//! Saturated full-stress (elastoplastic) soil starts from the effective stress
//! `σ′ = σ′_v [K0 I + (1 − K0) ĝĝᵀ]`, `σ′_v = −(p_v − p_h)` with p_h the hydrostatic pore
//! pressure ([`crate::pore::Hydrostatic`]), so the total vertical stress σ′_v − p_h equals the
//! overburden. K0 is the law's own response to a uniaxial-strain increment along ĝ,
//! `Δσ_h/Δσ_v`, which is ν/(1 − ν) in its elastic range: the at-rest state of a laterally
//! confined elastic layer, so a level soil bed starts in equilibrium (Potts & Zdravković
//! 1999, the "K0 procedure"; the MPM solver of the workbench sets the same state).

use landslide_core::geometry::lattice_index;
use landslide_rheology::{Law, Rheology, StressInput};
use nalgebra::{Matrix3, SVector, Vector3};
use std::collections::BTreeMap;

/// Total vertical stress p_v ≥ 0 of every particle from the overburden of its lattice column
/// (0 for particles that are not `moving`).
pub fn overburden<const D: usize>(
    position: &[SVector<f64, D>],
    mass: &[f64],
    moving: &[bool],
    gravity: &SVector<f64, D>,
    dp: f64,
) -> Vec<f64> {
    let g = gravity.norm();
    let mut out = vec![0.0; position.len()];
    if g == 0.0 {
        return out;
    }
    let up = -gravity / g;
    let vertical = (0..D)
        .max_by(|&a, &b| up[a].abs().total_cmp(&up[b].abs()))
        .unwrap_or(D - 1);
    let mut columns: BTreeMap<Vec<i64>, Vec<usize>> = BTreeMap::new();
    for (i, x) in position.iter().enumerate() {
        if !moving[i] {
            continue;
        }
        let key: Vec<i64> = (0..D)
            .filter(|&a| a != vertical)
            .map(|a| lattice_index(x[a], dp))
            .collect();
        columns.entry(key).or_default().push(i);
    }
    let area = dp.powi(D as i32 - 1);
    for idx in columns.values_mut() {
        idx.sort_by(|&a, &b| position[b].dot(&up).total_cmp(&position[a].dot(&up)));
        let mut above = 0.0;
        for &i in idx.iter() {
            out[i] = g * (above + 0.5 * mass[i]) / area;
            above += mass[i];
        }
    }
    out
}

/// K0 = Δσ_h/Δσ_v of the law under a small uniaxial compression along `g_hat` from σ = 0;
/// `None` if the law does not answer with a compressive vertical stress.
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
    // A horizontal direction: out of plane in 2D, else the axis most normal to ĝ.
    let h = if D == 2 {
        Vector3::new(0.0, 0.0, 1.0)
    } else {
        (0..3)
            .map(|a| {
                let e = Vector3::ith(a, 1.0);
                e - gv * gv.dot(&e)
            })
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or_else(Vector3::x)
            .normalize()
    };
    let sv = gv.dot(&(out.stress * gv));
    let k0 = h.dot(&(out.stress * h)) / sv;
    (sv < 0.0 && k0.is_finite() && k0 > 0.0).then_some(k0)
}

/// `σ_v [K0 I + (1 − K0) ĝĝᵀ]` (σ_v < 0 in compression).
pub fn k0_stress<const D: usize>(sigma_v: f64, k0: f64, g_hat: &SVector<f64, D>) -> Matrix3<f64> {
    let gv = embed(g_hat);
    (Matrix3::identity() * k0 + gv * gv.transpose() * (1.0 - k0)) * sigma_v
}

fn embed<const D: usize>(v: &SVector<f64, D>) -> Vector3<f64> {
    Vector3::from_fn(|a, _| if a < D { v[a] } else { 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overburden_of_a_layered_column_is_the_sum_of_rho_g_h() {
        // Reference: two layers on one lattice column, 4 particles of ρ = 2000 under 3 of
        // ρ = 1000 (dp = 0.1, 2D: m = ρ dp²): p at the k-th particle from the top is
        // g (Σ_above ρ dp + ρ_k dp/2); exact to round-off. A wall particle carries nothing.
        let dp = 0.1;
        let mut x = Vec::new();
        let mut m = Vec::new();
        for k in 0..7 {
            x.push(SVector::<f64, 2>::new(0.05, 0.05 + k as f64 * dp));
            m.push(if k < 4 { 2000.0 } else { 1000.0 } * dp * dp);
        }
        x.push(SVector::<f64, 2>::new(0.05, -0.05));
        m.push(1000.0 * dp * dp);
        let moving: Vec<bool> = (0..8).map(|k| k < 7).collect();
        let p = overburden(&x, &m, &moving, &SVector::<f64, 2>::new(0.0, -9.81), dp);
        let top = 3.0 * 1000.0 * dp;
        assert!((p[6] - 9.81 * 1000.0 * dp / 2.0).abs() < 1e-9);
        assert!((p[3] - 9.81 * (top + 2000.0 * dp / 2.0)).abs() < 1e-9);
        assert!((p[0] - 9.81 * (top + 3.5 * 2000.0 * dp)).abs() < 1e-9);
        assert_eq!(p[7], 0.0);
    }

    #[test]
    fn elastic_k0_is_nu_over_one_minus_nu() {
        // Reference: uniaxial strain of an isotropic elastic solid, K0 = ν/(1 − ν), for
        // ν = 0.2, 0.3, 0.4 (tolerance 1e-6: the elastic trial is linear). φ = 40° keeps that
        // state inside the cohesionless Mohr–Coulomb cone ((1 − K0)/(1 + K0) < sin φ).
        for nu in [0.2, 0.3, 0.4] {
            let law: Law = serde_json::from_value(serde_json::json!({
                "law": "mohr_coulomb", "young_modulus": 2e6, "poisson_ratio": nu,
                "cohesion": 0.0, "friction_angle": 40.0
            }))
            .unwrap();
            let g = SVector::<f64, 2>::new(0.0, -1.0);
            let k0 = measured_k0::<2>(&law, 2000.0, &g).unwrap();
            assert!((k0 - nu / (1.0 - nu)).abs() < 1e-6, "ν {nu}: K0 {k0}");
        }
    }
}
