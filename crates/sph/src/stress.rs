//! Constitutive stage: the rheology crate's `Law::update` for every moving particle, with
//! the velocity gradient from the interaction pass.
//!
//! * EOS laws (`PressureSource::EquationOfState`: Newtonian, Bingham, HBP, Coulomb yield) get
//!   the particle's velocity gradient and EOS pressure and return `σ = −p I + 2 η D'`; the
//!   stage keeps the apparent viscosity η (capped at `η_cap`, see the crate docs), which the
//!   interaction pass uses in the Morris viscous operator.
//! * Full-stress laws (Mohr–Coulomb, Drucker–Prager) integrate the whole Cauchy stress in the
//!   store's stress column (Bui et al. 2008); the pressure is `−tr σ/3`.
//! * Artificial stress for full-stress laws (Gray, Monaghan & Swift 2001): principal
//!   components `R'_a = −ε σ'_a/ρ²` where `σ'_a > 0` (tension), rotated back.
//! * Stress smoothing for full-stress laws: Shepard filter over neighbours of the same
//!   material, `σ_i ← Σ V_j σ_j W_ij / max(Σ V_j W_ij, 1 − O_i)` with `O_i` the support of
//!   walls and other materials (empty space enters as σ = 0), of the mean stress only or of
//!   the whole tensor (see [`smooth_stress`]).

use crate::kernel::Kernel;
use landslide_core::neighbour::{NeighbourList, Periodic};
use landslide_rheology::{Law, PressureSource, Rheology, StressInput};
use nalgebra::{Matrix3, SMatrix, SVector};
use rayon::prelude::*;

/// Per-material data for the constitutive stage.
#[derive(Clone, Debug)]
pub struct LawParams {
    pub law: Law,
    pub source: PressureSource,
    pub state_len: usize,
    /// Apparent-viscosity cap (∞ = none).
    pub eta_cap: f64,
    /// False when the scene skips this EOS law's viscous stress (negligible viscosity).
    pub active: bool,
}

/// Apparent viscosities `eta` of EOS laws (viscous and viscoplastic laws are rate laws: the
/// law sees the velocity gradient and the EOS pressure, and its deviatoric stress is
/// `2 η D'`), capped at `η_cap`. Returns max η/ρ over particles (viscous time-step bound).
///
/// With `pore` (multiphase scenes: the pore pressure of saturated soil, 0 elsewhere) the law
/// sees the effective pressure `p′ = p − p_w`, so a pressure-dependent yield stress
/// (`coulomb_yield`: τy = c + p′ tanφ) carries the skeleton's strength, not the water's.
#[allow(clippy::too_many_arguments)]
pub fn update_eos_laws<const D: usize>(
    laws: &[LawParams],
    material: &[u16],
    is_wall: &[bool],
    lgrad: &[SMatrix<f64, D, D>],
    pressure: &[f64],
    pore: Option<&[f64]>,
    density: &[f64],
    dt: f64,
    eta: &mut [f64],
) -> f64 {
    eta.par_iter_mut()
        .enumerate()
        .with_min_len(512)
        .map(|(i, e)| {
            let lp = &laws[material[i] as usize];
            if is_wall[i] || lp.source != PressureSource::EquationOfState || !lp.active {
                *e = 0.0;
                return 0.0;
            }
            let p = match pore {
                None => pressure[i],
                Some(pw) => pressure[i] - pw[i],
            };
            let s3 = Matrix3::identity() * (-p);
            let input = StressInput {
                velocity_gradient: lgrad[i],
                dt,
                stress: s3,
                pressure: p,
                density: density[i],
            };
            let out = Rheology::<D>::update(&lp.law, &input, &mut []);
            *e = out.apparent_viscosity.min(lp.eta_cap);
            *e / density[i]
        })
        .reduce(|| 0.0, f64::max)
}

/// Kernel support `Σ_j V_j W_ij` (same material, self included) below which a full-stress
/// particle counts as detached from its body. On a square lattice (Wendland, h = √2 dp in 2D):
/// 1.006 inside, 0.768 in the top row of a body, 0.586 at a right-angled corner, 0.529 in a
/// lone row of particles, 0.279 for the particle alone; 0.4 means "less than a lone row".
pub const DETACHED_SUPPORT: f64 = 0.4;

/// Update full-stress laws in the store's stress column and plastic state.
///
/// A detached particle (support below `DETACHED_SUPPORT`) is a free clod: its faces carry no
/// traction, so its stress is zero. Without this its stress stays frozen at the value it had
/// when it separated (its velocity gradient from one or two neighbours is meaningless), and the
/// one-sided kernel sum next to a wall or the body turns that frozen stress into a repulsion that
/// does work on every contact: in `granular-collapse-2d` front particles kept up to 240 kPa
/// (30 × ρgH) at ρ/ρ0 ≈ 0.35 and one was shot out of the domain at 9 m/s.
#[allow(clippy::too_many_arguments)]
pub fn update_full_stress_laws<const D: usize>(
    laws: &[LawParams],
    material: &[u16],
    is_wall: &[bool],
    support: &(dyn Fn(usize) -> f64 + Sync),
    lgrad: &[SMatrix<f64, D, D>],
    density: &[f64],
    dt: f64,
    stress: &mut [Matrix3<f64>],
    state: &mut [f64],
    state_len: usize,
) {
    let body = |i: usize, s: &mut Matrix3<f64>, st: &mut [f64]| {
        let lp = &laws[material[i] as usize];
        if is_wall[i] || lp.source != PressureSource::FullStress {
            return;
        }
        if support(i) < DETACHED_SUPPORT {
            *s = Matrix3::zeros();
            return;
        }
        let input = StressInput {
            velocity_gradient: lgrad[i],
            dt,
            stress: *s,
            pressure: 0.0,
            density: density[i],
        };
        let k = lp.state_len.min(st.len());
        *s = Rheology::<D>::update(&lp.law, &input, &mut st[..k]).stress;
    };
    if state_len == 0 {
        stress
            .par_iter_mut()
            .enumerate()
            .with_min_len(512)
            .for_each(|(i, s)| body(i, s, &mut []));
    } else {
        stress
            .par_iter_mut()
            .zip(state.par_chunks_mut(state_len))
            .enumerate()
            .with_min_len(512)
            .for_each(|(i, (s, st))| body(i, s, st));
    }
}

/// Artificial stress R/ρ² (D×D) for full-stress particles (zero elsewhere).
pub fn artificial_stress<const D: usize>(
    laws: &[LawParams],
    material: &[u16],
    is_wall: &[bool],
    stress: &[Matrix3<f64>],
    density: &[f64],
    eps: f64,
    out: &mut [SMatrix<f64, D, D>],
) {
    out.par_iter_mut()
        .enumerate()
        .with_min_len(512)
        .for_each(|(i, r)| {
            *r = SMatrix::zeros();
            if is_wall[i] || laws[material[i] as usize].source != PressureSource::FullStress {
                return;
            }
            // In-plane block only (2D: the zz component does not act on the 2D momentum).
            let rho2 = density[i] * density[i];
            *r =
                map_principal_block::<D>(
                    &stress[i],
                    |sa| {
                        if sa > 0.0 {
                            -eps * sa / rho2
                        } else {
                            0.0
                        }
                    },
                );
        });
}

/// Shepard smoothing of the stress over same-material moving neighbours, with empty space
/// counted as stress-free material; with `mean_only` only the mean stress is replaced and each
/// particle keeps its own deviator.
///
/// `σ̄_i = Σ_j σ_j W_ij V_j / max(S_i, 1 − O_i)` over same-material full-stress neighbours `j`
/// (self included), where `S_i = Σ_j W_ij V_j` is their kernel support and `O_i` that of every
/// other neighbour (walls, other materials). In the interior `S_i ≈ 1 − O_i` (partition of
/// unity) and this is the plain Shepard average; next to a wall or another material too. At a
/// free surface the empty part of the support enters with σ = 0, the traction-free condition:
/// the plain average gave a surface particle the stress of the rows below it (at dp 5 in
/// mediterranean-2d, 76–120 kPa where the lithostatic stress is ≈ 13 kPa), its own stress term
/// then pushed it off the surface at up to 100 m/s², and the particles thrown out this way
/// ended the run (one left the domain at t = 41.3 s).
///
/// `mean_only`: `σ_i ← σ_i + (tr σ̄_i − tr σ_i)/3 · I`, the volumetric analogue of the MPM
/// solver's volumetric smoothing; see `SphNumerics::deviatoric_smoothing_interval` for why the
/// deviator is smoothed only now and then.
///
/// `empty` (multiphase scenes: the water particles) marks neighbours that count as empty space
/// (σ = 0), not as other material: under water the skeleton's effective stress is
/// traction-free at the soil surface, the water carrying only the pore pressure.
#[allow(clippy::too_many_arguments)]
pub fn smooth_stress<const D: usize>(
    kernel: &Kernel,
    nl: &NeighbourList,
    x: &[SVector<f64, D>],
    vol: &[f64],
    material: &[u16],
    is_full_stress: &[bool],
    empty: Option<&[bool]>,
    periodic: &Option<Periodic>,
    mean_only: bool,
    stress: &mut [Matrix3<f64>],
) {
    let old = stress.to_vec();
    stress
        .par_iter_mut()
        .enumerate()
        .with_min_len(512)
        .for_each(|(i, s)| {
            if !is_full_stress[i] {
                return;
            }
            let mut acc = Matrix3::zeros();
            let mut same = 0.0;
            let mut other = 0.0;
            for &j in nl.of(i) {
                let j = j as usize;
                if empty.is_some_and(|e| e[j]) {
                    continue;
                }
                let wij = kernel.w(crate::pass::delta(periodic, &x[i], &x[j]).norm()) * vol[j];
                if !is_full_stress[j] || material[j] != material[i] {
                    other += wij;
                    continue;
                }
                acc += old[j] * wij;
                same += wij;
            }
            let norm = same.max(1.0 - other);
            if norm > 0.0 {
                let avg = acc / norm;
                if mean_only {
                    let own = old[i];
                    let m_own = own.trace() / 3.0;
                    let m_avg = avg.trace() / 3.0;
                    *s = own + Matrix3::identity() * (m_avg - m_own);
                } else {
                    *s = avg;
                }
            }
        });
}

/// `f` applied to the principal values of the in-plane block of `s`, rotated back: the block is
/// embedded in 3×3 (2D: the zz row is zero, an eigenvalue 0 along z) and the D×D block of the
/// result returned. Shared by the artificial stress and the wall-pair stress.
fn map_principal_block<const D: usize>(
    s: &Matrix3<f64>,
    f: impl Fn(f64) -> f64,
) -> SMatrix<f64, D, D> {
    let mut m = Matrix3::zeros();
    for a in 0..D {
        for c in 0..D {
            m[(a, c)] = s[(a, c)];
        }
    }
    let eig = m.symmetric_eigen();
    let d = Matrix3::from_diagonal(&eig.eigenvalues.map(f));
    let full = eig.eigenvectors * d * eig.eigenvectors.transpose();
    let mut b = SMatrix::<f64, D, D>::zeros();
    for a in 0..D {
        for c in 0..D {
            b[(a, c)] = full[(a, c)];
        }
    }
    b
}

/// Compressive part of the in-plane block of `s` (positive principal stresses dropped).
fn compressive_block<const D: usize>(s: &Matrix3<f64>) -> SMatrix<f64, D, D> {
    map_principal_block::<D>(s, |l| l.min(0.0))
}

/// Stresses (over ρ²) that full-stress particles and walls use in their pairs, `wc`:
///
/// * a moving full-stress particle: the compressive part of its own stress, σ_i⁻/ρ_i²;
/// * a wall particle: the compressive part of the stress extrapolated from its moving
///   full-stress neighbours, the tensor form of Adami, Hu & Adams (2012) eq. 27,
///   σ_w = Σ_f σ_f W_wf / Σ_f W_wf − (Σ_f ρ_f g·(x_w − x_f) W_wf / Σ_f W_wf) I (tension
///   positive), so a wall below the material carries the overburden of the layer between;
/// * anything else: zero (EOS particles keep their scalar wall pressures).
///
/// `over_rho2 = false` (the multiphase pair form) leaves out the division by ρ².
///
/// Why a tensor: a full-stress particle next to a wall sums its own σ_i over its material
/// neighbours and its wall neighbours. If the wall pairs carry only pressures, that sum does
/// not cancel (σ_yy ≠ −p under K0 ≠ 1), the remainder pulls the particle into the wall, the
/// wall compresses it, σ_yy grows faster than p and the particle sinks: the block of
/// `incline-block-2d` drove its bottom row into the floor at σ_yy = 75 × ρgH within 0.007 s.
/// With σ_i and σ_w in every pair the particle's own term cancels over a full support, as in
/// the interior. Only compressive parts enter, so a wall never pulls the material.
#[allow(clippy::too_many_arguments)]
pub fn wall_pair_stress<const D: usize>(
    kernel: &Kernel,
    nl: &NeighbourList,
    x: &[SVector<f64, D>],
    density: &[f64],
    is_wall: &[bool],
    is_full_stress: &[bool],
    gravity: &SVector<f64, D>,
    periodic: &Option<Periodic>,
    stress: &[Matrix3<f64>],
    over_rho2: bool,
    out: &mut Vec<SMatrix<f64, D, D>>,
) {
    out.resize(x.len(), SMatrix::zeros());
    out.par_iter_mut()
        .enumerate()
        .with_min_len(512)
        .for_each(|(i, wc)| {
            *wc = SMatrix::zeros();
            let rho2 = if over_rho2 {
                density[i] * density[i]
            } else {
                1.0
            };
            if is_full_stress[i] {
                *wc = compressive_block::<D>(&stress[i]) / rho2;
                return;
            }
            if !is_wall[i] {
                return;
            }
            let (mut sw, mut ss, mut sg) = (0.0, Matrix3::zeros(), 0.0);
            for &j in nl.of(i) {
                let j = j as usize;
                if !is_full_stress[j] {
                    continue;
                }
                let r = crate::pass::delta(periodic, &x[i], &x[j]);
                let w = kernel.w(r.norm());
                sw += w;
                ss += stress[j] * w;
                sg += density[j] * gravity.dot(&r) * w;
            }
            if sw > 0.0 {
                let s = ss / sw - Matrix3::identity() * (sg / sw);
                *wc = compressive_block::<D>(&s) / rho2;
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::KernelKind;
    use landslide_core::neighbour::CellList;

    /// A 12 × 12 square lattice (dp = 1, V = 1), rows 0–2 walls (not full-stress), the rest one
    /// material; Wendland C2 with h = √2 dp as the solver uses in 2D.
    fn lattice() -> (Kernel, NeighbourList, Vec<SVector<f64, 2>>, Vec<bool>) {
        let mut x = Vec::new();
        let mut fs = Vec::new();
        for r in 0..12 {
            for c in 0..12 {
                x.push(SVector::<f64, 2>::new(c as f64 + 0.5, r as f64 + 0.5));
                fs.push(r >= 3);
            }
        }
        let kernel = Kernel::new(KernelKind::WendlandC2, 2f64.sqrt(), 2);
        let nl = CellList::build(&x, kernel.support()).neighbour_list(kernel.support());
        (kernel, nl, x, fs)
    }

    fn at(r: usize, c: usize) -> usize {
        12 * r + c
    }

    fn sigma0() -> Matrix3<f64> {
        Matrix3::new(-3.0, 1.0, 0.0, 1.0, -5.0, 0.0, 0.0, 0.0, -4.0)
    }

    #[test]
    fn uniform_stress_is_kept_inside_and_at_walls_and_relaxed_at_a_free_surface() {
        let (kernel, nl, x, fs) = lattice();
        let vol = vec![1.0; x.len()];
        let mat = vec![0u16; x.len()];
        let mut s = vec![sigma0(); x.len()];
        smooth_stress(
            &kernel, &nl, &x, &vol, &mat, &fs, None, &None, false, &mut s,
        );
        // Interior and first row above the walls: the plain Shepard average of a uniform
        // field is the field; the lattice sum Σ V W differs from 1 by < 1 % (partition of
        // unity of Wendland C2 at h = 1.41 dp), which is the tolerance.
        for i in [at(7, 6), at(3, 6)] {
            assert!(
                (s[i] - sigma0()).norm() < 0.01 * sigma0().norm(),
                "{i}: {}",
                s[i]
            );
        }
        // Top row (free surface half a spacing above): the empty part of the support counts
        // as σ = 0, so the result is S_i σ0 with S_i = Σ_j V_j W_ij over the material, 0.768
        // on this lattice (direct sum of W over the half-plane rows, interior 1.006).
        let top = at(11, 6);
        let support: f64 = nl
            .of(top)
            .iter()
            .map(|&j| kernel.w((x[top] - x[j as usize]).norm()))
            .sum();
        assert!((0.75..0.78).contains(&support), "surface support {support}");
        assert!((s[top] - sigma0() * support).norm() < 1e-12 * sigma0().norm());
        // Walls are not touched.
        assert_eq!(s[at(0, 0)], sigma0());
    }

    #[test]
    fn mean_only_smoothing_keeps_each_particles_deviator() {
        let (kernel, nl, x, fs) = lattice();
        let vol = vec![1.0; x.len()];
        let mat = vec![0u16; x.len()];
        // A checkerboard of pressure and shear: the fields smoothing is meant for.
        let field: Vec<Matrix3<f64>> = (0..x.len())
            .map(|i| sigma0() * (1.0 + 0.5 * ((i % 12 + i / 12) % 2) as f64))
            .collect();
        let mut full = field.clone();
        smooth_stress(
            &kernel, &nl, &x, &vol, &mat, &fs, None, &None, false, &mut full,
        );
        let mut mean = field.clone();
        smooth_stress(
            &kernel, &nl, &x, &vol, &mat, &fs, None, &None, true, &mut mean,
        );
        let dev = |m: &Matrix3<f64>| m - Matrix3::identity() * (m.trace() / 3.0);
        for i in [at(7, 6), at(7, 7), at(11, 3)] {
            assert!((dev(&mean[i]) - dev(&field[i])).norm() < 1e-12);
            assert!((mean[i].trace() - full[i].trace()).abs() < 1e-12);
            // and the smoothing did change the mean stress of the checkerboard
            assert!((mean[i].trace() - field[i].trace()).abs() > 0.1);
        }
    }
}
