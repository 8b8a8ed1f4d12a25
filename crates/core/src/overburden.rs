//! The weight above each particle of its lattice column: the total vertical stress of a body
//! at rest under gravity, which both methods' geostatic starts build on (SPH's layered
//! hydrostatic + K0 start, MPM's K0 and hydrostatic-water starts).
//!
//! For a particle p with ĝ the unit gravity direction,
//! `p_v = |g| (Σ_{q above p in its column} m_q + m_p/2) / dp^(D−1)` (compression positive):
//! columns are the seeding lattice's lines of width dp along the axis most aligned with
//! gravity, keyed by the lattice's own index ([`crate::geometry::lattice_index`]) so that two
//! neighbouring columns are never merged (rounding `x/dp` put the centres (k + ½) dp on ties:
//! measured, twice the hydrostatic pressure in some columns of a 1 m × 0.5 m tank at dp 0.025).
//! The half mass of p itself puts its stress at its centre, so a layer filled to level H on
//! the lattice gets `ρ g (H − z)` at every centre.

use crate::geometry::lattice_index;
use nalgebra::SVector;
use std::collections::BTreeMap;

/// `p_v ≥ 0` of every particle for which `carries(i)` holds (0 for the others, which neither
/// carry nor load anything: walls are not material).
pub fn overburden_pressure<const D: usize>(
    position: &[SVector<f64, D>],
    mass: &[f64],
    carries: impl Fn(usize) -> bool,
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
        if !carries(i) {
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
        let p = overburden_pressure(&x, &m, |i| i < 7, &SVector::<f64, 2>::new(0.0, -9.81), dp);
        let top = 3.0 * 1000.0 * dp;
        assert!((p[6] - 9.81 * 1000.0 * dp / 2.0).abs() < 1e-9);
        assert!((p[3] - 9.81 * (top + 2000.0 * dp / 2.0)).abs() < 1e-9);
        assert!((p[0] - 9.81 * (top + 3.5 * 2000.0 * dp)).abs() < 1e-9);
        assert_eq!(p[7], 0.0);
    }

    /// Columns side by side stay apart: two columns of 5 and 3 particles (3D, gravity along
    /// −z, centres on the lattice at (k + ½) dp) carry 5 and 3 particle weights at the bottom.
    #[test]
    fn neighbouring_columns_are_not_merged() {
        let dp = 0.025;
        let mut x = Vec::new();
        for (i, n) in [(0, 5), (1, 3)] {
            for k in 0..n {
                x.push(SVector::<f64, 3>::new(
                    (i as f64 + 0.5) * dp,
                    0.5 * dp,
                    (k as f64 + 0.5) * dp,
                ));
            }
        }
        let m = vec![1.0; x.len()];
        let p = overburden_pressure(
            &x,
            &m,
            |_| true,
            &SVector::<f64, 3>::new(0.0, 0.0, -1.0),
            dp,
        );
        let area = dp * dp;
        assert!((p[0] - 4.5 / area).abs() < 1e-9 / area, "{}", p[0] * area);
        assert!((p[5] - 2.5 / area).abs() < 1e-9 / area, "{}", p[5] * area);
    }
}
