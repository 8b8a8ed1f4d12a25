//! Non-local averaging of the plastic strain for softening laws with an internal length,
//! shared by SPH and MPM (both call [`fill_strength_strain`] over their particles or
//! material points before the stress update).
//!
//! A softening law with `softening.internal_length` ℓ reads its strength at
//! `ξ* = max(0, (1 − m) ξ + m ξ̄)` (`landslide_rheology::softening`, Vermeer & Brinkgreve
//! 1994), where the local strain ξ is `state[0]` and
//!
//! ```text
//! ξ̄_i = Σ_j w(|x_i − x_j|) V_j ξ_j / Σ_j w(|x_i − x_j|) V_j,    w(r) = (1 − r²/ℓ²)² for r < ℓ
//! ```
//!
//! over the points `j` of the same material (`i` included), the bell weight of Bažant &
//! Jirásek (2002, J. Eng. Mech. 128(11), eqs. 8–9). Normalising by the local `Σ w V` (their
//! eq. 8) keeps a constant field constant also next to a free surface or the bed, where the
//! neighbourhood is cut. The sum runs over the material's current positions and volumes
//! (updated Lagrangian), so it is the same formula for SPH particles and MPM points.
//!
//! Cost: one cell list of the material's points (cells of ℓ/2) and `≈ π ℓ²/dp²` (2D) or
//! `4/3 π ℓ³/dp³` (3D) pairs per point. Each point's sum is independent and in the cell
//! list's fixed order, so the result does not depend on the thread count.

use crate::neighbour::CellList;
use crate::scene::{Scene, SceneError};
use crate::store::ParticleStore;
use landslide_rheology::softening::{LOCAL_STRAIN, STRENGTH_STRAIN};
use landslide_rheology::Nonlocal;
use nalgebra::SVector;
use rayon::prelude::*;

/// `ξ̄_i = Σ_j w_ij V_j v_j / Σ_j w_ij V_j` for every point `i` of `positions`, with the bell
/// weight of radius `nonlocal.length` (module docs). `volumes` and `values` are per point.
pub fn nonlocal_average<const D: usize>(
    positions: &[SVector<f64, D>],
    volumes: &[f64],
    values: &[f64],
    nonlocal: &Nonlocal,
) -> Vec<f64> {
    assert_eq!(positions.len(), volumes.len());
    assert_eq!(positions.len(), values.len());
    if positions.is_empty() {
        return Vec::new();
    }
    let radius = nonlocal.length;
    // Cells of half the radius: the (2·2 + 1)^D cells around a point hold every point within
    // ℓ (the cell list's cells are a hair larger than asked) and scan less area than 3^D
    // cells of ℓ. The sums run over the cells' contiguous (sorted) copies, branch-free.
    let cells = CellList::build(positions, 0.5 * radius);
    let order = cells.order();
    let x_sorted: Vec<SVector<f64, D>> = order.iter().map(|&i| positions[i]).collect();
    let v_sorted: Vec<f64> = order.iter().map(|&i| volumes[i]).collect();
    let vf_sorted: Vec<f64> = order.iter().map(|&i| volumes[i] * values[i]).collect();
    let inv_l2 = 1.0 / (radius * radius);
    positions
        .par_iter()
        .with_min_len(64)
        .map(|x| {
            let (mut num, mut den) = (0.0, 0.0);
            cells.for_each_candidate_range(x, 2, |a, b| {
                for k in a..b {
                    // Bell weight (1 − r²/ℓ²)², zero beyond ℓ (`Nonlocal::weight`).
                    let q = (1.0 - (x_sorted[k] - x).norm_squared() * inv_l2).max(0.0);
                    let w = q * q;
                    num += w * vf_sorted[k];
                    den += w * v_sorted[k];
                }
            });
            // `den ≥ w(0) V_i = V_i > 0`: the point itself is always in its neighbourhood.
            num / den
        })
        .collect()
}

/// Per material its non-local regularisation (`None`: local softening or none), for
/// [`fill_strength_strain`]; built once by the method from the scene's laws.
pub fn per_material(
    laws: impl IntoIterator<Item = Option<Nonlocal>>,
) -> Option<Vec<Option<Nonlocal>>> {
    let v: Vec<Option<Nonlocal>> = laws.into_iter().collect();
    v.iter().any(Option::is_some).then_some(v)
}

/// What a method checks before it runs a scene whose laws have an internal length: the
/// average does not wrap a periodic direction (`periodic`: the method has one, named by
/// `periodic_path`), and ℓ is at least dp (below it a point averages only itself and the
/// regularisation silently does nothing, e.g. a length given in the wrong unit).
pub fn check_scene<const D: usize>(
    scene: &Scene<D>,
    periodic_path: Option<&str>,
) -> Result<(), SceneError> {
    for m in &scene.materials {
        let Some(nl) = m.law.nonlocal() else {
            continue;
        };
        let path = format!("materials.{}.rheology.softening.internal_length", m.name);
        if let Some(p) = periodic_path {
            return Err(SceneError::new(
                &scene.file_label,
                path,
                format!("not available with a periodic direction ({p}): the average does not wrap"),
            ));
        }
        if nl.length < scene.dp {
            return Err(SceneError::new(
                &scene.file_label,
                path,
                format!(
                    "expected at least dp = {} m, got {} m (each point would average only itself)",
                    scene.dp, nl.length
                ),
            ));
        }
    }
    Ok(())
}

/// For every material with an internal length: `state[1] = ξ*` of each of its soil points
/// (soil or water phase, whatever the body declares; SPH wall particles are left alone) from
/// the local strains `state[0]` of its points, at the store's current positions and volumes.
pub fn fill_strength_strain<const D: usize>(
    store: &mut ParticleStore<D>,
    per_material: &[Option<Nonlocal>],
) {
    let k = store.plastic_state_len;
    let Some(state) = store.plastic_state.as_mut() else {
        return;
    };
    if k <= STRENGTH_STRAIN {
        return;
    }
    for (m, nonlocal) in per_material.iter().enumerate() {
        let Some(nonlocal) = nonlocal else {
            continue;
        };
        let points: Vec<usize> = (0..store.position.len())
            .filter(|&i| store.material[i] as usize == m && store.phase[i].is_fluid_or_soil())
            .collect();
        let positions: Vec<SVector<f64, D>> = points.iter().map(|&i| store.position[i]).collect();
        let volumes: Vec<f64> = points.iter().map(|&i| store.volume[i]).collect();
        let local: Vec<f64> = points
            .iter()
            .map(|&i| state[i * k + LOCAL_STRAIN])
            .collect();
        let average = nonlocal_average(&positions, &volumes, &local, nonlocal);
        for (n, &i) in points.iter().enumerate() {
            state[i * k + STRENGTH_STRAIN] = nonlocal.strength_strain(local[n], average[n]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::store::Phase;

    /// Points of a regular lattice of spacing `dp`, `n` per side, with volume dp^D.
    fn lattice<const D: usize>(n: usize, dp: f64) -> Vec<SVector<f64, D>> {
        let total = n.pow(D as u32);
        (0..total)
            .map(|mut k| {
                let mut x = SVector::<f64, D>::zeros();
                for a in 0..D {
                    x[a] = (k % n) as f64 * dp;
                    k /= n;
                }
                x
            })
            .collect()
    }

    fn bell(length: f64) -> Nonlocal {
        Nonlocal {
            length,
            factor: 1.0,
        }
    }

    /// Reference: Σ w V c / Σ w V = c exactly for any weights (the normalisation), so a
    /// constant field stays constant, at every point (also the corners and edges, where the
    /// neighbourhood is cut) and for any ℓ/dp. Tolerance 1e-12 relative (rounding of the sums).
    fn constant_field<const D: usize>() {
        for (n, ratio) in [(12usize, 0.7), (12, 1.0), (10, 2.5), (9, 4.0)] {
            let dp = 0.3;
            let x = lattice::<D>(n, dp);
            let v = vec![dp.powi(D as i32); x.len()];
            let c = vec![3.7; x.len()];
            let avg = nonlocal_average(&x, &v, &c, &bell(ratio * dp));
            for (i, a) in avg.iter().enumerate() {
                assert!(
                    (a - 3.7).abs() < 1e-12 * 3.7,
                    "D={D} ℓ/dp={ratio} point {i}: {a}"
                );
            }
        }
    }

    #[test]
    fn constant_field_is_kept_2d() {
        constant_field::<2>();
    }

    #[test]
    fn constant_field_is_kept_3d() {
        constant_field::<3>();
    }

    /// Reference: for a neighbourhood symmetric about `x_i` (lattice points at least ℓ from
    /// the edges) the weights' first moment vanishes, so a linear field `a + b·x` is
    /// reproduced exactly. Tolerance 1e-11 of the field's range (rounding).
    fn linear_field<const D: usize>() {
        for (n, ratio) in [(14usize, 1.5), (16, 3.0), (20, 4.5)] {
            let dp = 0.5;
            let length = ratio * dp;
            let x = lattice::<D>(n, dp);
            let v = vec![dp.powi(D as i32); x.len()];
            let slope: Vec<f64> = (0..D).map(|a| 0.3 + a as f64).collect();
            let f = |p: &SVector<f64, D>| 2.0 + (0..D).map(|a| slope[a] * p[a]).sum::<f64>();
            let vals: Vec<f64> = x.iter().map(f).collect();
            let avg = nonlocal_average(&x, &v, &vals, &bell(length));
            let range = f(&x[x.len() - 1]) - f(&x[0]);
            let edge = (n - 1) as f64 * dp;
            let mut interior = 0;
            for (i, p) in x.iter().enumerate() {
                if (0..D).all(|a| p[a] >= length && p[a] <= edge - length) {
                    interior += 1;
                    assert!(
                        (avg[i] - vals[i]).abs() < 1e-11 * range,
                        "D={D} ℓ/dp={ratio} point {i}: {} vs {}",
                        avg[i],
                        vals[i]
                    );
                }
            }
            assert!(interior > 0);
        }
    }

    #[test]
    fn linear_field_is_exact_in_the_interior_2d() {
        linear_field::<2>();
    }

    #[test]
    fn linear_field_is_exact_in_the_interior_3d() {
        linear_field::<3>();
    }

    /// A band one lattice spacing thick (w = dp) with value `peak`, in an otherwise zero
    /// field, is spread over the radius: at the band's centre the average tends to
    /// `peak · w · W₁(0)/∫W₁` with `W₁` the weight integrated over the band's plane:
    /// 2D `W₁(y) = (16ℓ/15)(1 − y²/ℓ²)^{5/2}`, `∫w dA = πℓ²/3`, ratio `16/(5π) · w/ℓ`;
    /// 3D `W₁(0) = πℓ²/3`, `∫w dV = 32πℓ³/105`, ratio `35/32 · w/ℓ` (integrals of the bell
    /// `(1 − r²/ℓ²)²`). Tolerance 3 % of that value for ℓ/dp ≥ 4 (the lattice sum of the
    /// bell against its integral), and the average far from the band (> ℓ) is exactly 0.
    fn thin_band<const D: usize>(ratios: &[f64], n: usize) {
        let shape = if D == 2 {
            16.0 / (5.0 * std::f64::consts::PI)
        } else {
            35.0 / 32.0
        };
        for &ratio in ratios {
            let dp = 1.0;
            let length = ratio * dp;
            let x = lattice::<D>(n, dp);
            let v = vec![1.0; x.len()];
            let band = (n / 2) as f64 * dp;
            let peak = 5.0;
            let vals: Vec<f64> = x
                .iter()
                .map(|p| if p[D - 1] == band { peak } else { 0.0 })
                .collect();
            let avg = nonlocal_average(&x, &v, &vals, &bell(length));
            let expected = peak * shape * dp / length;
            let centre: SVector<f64, D> = SVector::repeat(band);
            let i = x.iter().position(|p| *p == centre).unwrap();
            let rel = (avg[i] - expected).abs() / expected;
            assert!(
                rel < 0.03,
                "D={D} ℓ/dp={ratio}: {} vs {expected} ({rel})",
                avg[i]
            );
            let mut far = centre;
            far[D - 1] += length + dp;
            let j = x.iter().position(|p| *p == far).unwrap();
            assert_eq!(avg[j], 0.0);
        }
    }

    #[test]
    fn thin_band_is_spread_over_the_length_2d() {
        thin_band::<2>(&[4.0, 6.0, 10.0, 15.0], 41);
    }

    #[test]
    fn thin_band_is_spread_over_the_length_3d() {
        thin_band::<3>(&[4.0, 6.0], 17);
    }

    /// The store filler: only the material with an internal length and only its soil points
    /// get `state[1]`; with m = 2 and a uniform ξ, ξ* = ξ (reference: (1 − m)ξ + mξ = ξ).
    #[test]
    fn fill_writes_the_strength_strain_of_soil_points_only() {
        let mut store = ParticleStore::<2>::default();
        let dp = 1.0;
        for (k, x) in lattice::<2>(6, dp).into_iter().enumerate() {
            let (material, phase) = match k % 3 {
                0 => (0, Phase::Soil),
                1 => (1, Phase::Soil),
                _ => (0, Phase::Boundary),
            };
            store.position.push(x);
            store.volume.push(1.0);
            store.material.push(material);
            store.phase.push(phase);
        }
        let n = store.position.len();
        store.plastic_state_len = 2;
        store.plastic_state = Some((0..n).flat_map(|_| [0.4, -1.0]).collect());
        let nl = Nonlocal {
            length: 2.5,
            factor: 2.0,
        };
        fill_strength_strain(&mut store, &[Some(nl), None]);
        let s = store.plastic_state.as_ref().unwrap();
        for i in 0..n {
            let expected = if i % 3 == 0 { 0.4 } else { -1.0 };
            assert!((s[2 * i + 1] - expected).abs() < 1e-14, "point {i}");
            assert_eq!(s[2 * i], 0.4);
        }
    }
}
