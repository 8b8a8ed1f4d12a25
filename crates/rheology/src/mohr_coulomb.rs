//! Elastoplastic Mohr–Coulomb: non-associated (dilatancy ψ), with tension cut-off, exact
//! return map in principal stresses, Jaumann-objective elastic trial
//! ([`crate::elastic::trial_stress`]) and optional strain softening.
//!
//! With ordered principal stresses `σ1 ≥ σ2 ≥ σ3` (tension positive) the yield functions are
//!
//! ```text
//! f   = (σ1 − σ3) + (σ1 + σ3) sinφ − 2 c cosφ ≤ 0          (Mohr–Coulomb)
//! g   = (σ1 − σ3) + (σ1 + σ3) sinψ                          (plastic potential, ψ ≤ φ)
//! f_t = σ1 − σt ≤ 0                                        (Rankine tension cut-off, associated)
//! ```
//!
//! `σt` defaults to the apex `c cotφ` (no extra cut-off) and is clamped to it.
//!
//! **Return map** (Clausen, Damkilde & Andersen 2006, 2007; de Souza Neto, Perić & Owen 2008,
//! Boxes 8.4–8.5). Isotropic elasticity keeps the principal directions, so the return is a
//! 3-vector problem `σ = σ_tr − Σ Δλ_k Dᵉ b_k` with `Dᵉ` the principal elastic matrix
//! (`K + 4G/3` on, `K − 2G/3` off the diagonal) and `b_k` the flow vectors of the active
//! surfaces. All surfaces are planes in principal space, so each candidate active set — the
//! main plane, the two MC edges (`σ1 = σ2`: triaxial compression; `σ2 = σ3`: triaxial
//! extension), the apex, and with a cut-off the tension plane, the tension edge
//! `σ1 = σ2 = σt`, the MC–tension line and its two corners and the tension apex — is a small
//! linear solve. The first candidate whose multipliers are non-negative and whose stress is
//! admissible and still ordered is the exact solution. For corner points the plastic
//! corrector `σ_tr − σ` must lie in the cone of the flow vectors of the faces meeting there
//! (at the apex: all six Mohr–Coulomb faces). If none matches — only at the apex with ψ = 0,
//! whose flow cone is purely deviatoric and cannot absorb hydrostatic tension — the stress
//! returns to the apex, as de Souza Neto et al. do. `tests/elastoplastic.rs` checks on
//! random trial states that every other case finds an exact candidate.
//!
//! State: none without softening; with softening `state[0]` = accumulated plastic shear
//! strain `ξ += √(2 Δe_p : Δe_p)` (`Δe_p` the deviator of `Δε_p = Dᵉ⁻¹(σ_tr − σ)`).

use crate::elastic::{trial_stress, Moduli};
use crate::frictional::Frictional;
use crate::law::{LawError, Parameters, PressureSource, Rheology, StressInput, StressOutput};
use crate::principal::{eigenvalues, eigenvectors, reassemble};
use crate::softening::{RateEffect, Softening};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// `{"law": "mohr_coulomb", "young_modulus": 2e6, "poisson_ratio": 0.3, "cohesion": 0, "friction_angle": 33}`
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MohrCoulomb {
    /// Young's modulus E (Pa).
    pub young_modulus: f64,
    /// Poisson's ratio ν (−1 < ν < ½).
    pub poisson_ratio: f64,
    /// Cohesion c (Pa; peak value when softening).
    pub cohesion: f64,
    /// Friction angle φ (degrees, 0 ≤ φ < 90).
    pub friction_angle: f64,
    /// Dilatancy angle ψ (degrees, 0 ≤ ψ ≤ φ; default 0).
    #[serde(default)]
    pub dilatancy_angle: f64,
    /// Tensile strength σt (Pa, ≥ 0); default and upper limit: the apex `c cotφ`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tensile_strength: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub softening: Option<Softening>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_effect: Option<RateEffect>,
}

impl Parameters for MohrCoulomb {
    fn validate(&self) -> Result<(), LawError> {
        self.frictional().validate()
    }
}

/// `(sin φ, cos φ, sin min(ψ, φ))`, memoised per thread on the bits of (φ, ψ).
///
/// Why: the surface is rebuilt at every point and step, and without softening of φ (or with
/// only a rate effect, which scales c alone) the angles never change, so the two `sin_cos`
/// calls (≈ 6 % of an MPM step, callgrind; crates/mpm/README.md) are recomputed for the same
/// argument every time. A two-word comparison replaces them; a changing φ (softening) just
/// misses the memo and computes as before, so the result is bit-identical either way. A
/// per-thread cell, not a field of [`MohrCoulomb`], so the law's parameters (its JSON form
/// and struct literal) are unchanged.
#[inline]
fn angle_trig(phi: f64, psi: f64) -> (f64, f64, f64) {
    use std::cell::Cell;
    thread_local! {
        // Key (φ, ψ) bits, value (sin φ, cos φ, sin min(ψ, φ)); NaN keys never match.
        static MEMO: Cell<([u64; 2], [f64; 3])> =
            const { Cell::new(([f64::NAN.to_bits(), f64::NAN.to_bits()], [0.0; 3])) };
    }
    let key = [phi.to_bits(), psi.to_bits()];
    MEMO.with(|m| {
        let (k, v) = m.get();
        if k == key {
            return (v[0], v[1], v[2]);
        }
        let (sp, cp) = phi.sin_cos();
        let spsi = psi.min(phi).sin();
        m.set((key, [sp, cp, spsi]));
        (sp, cp, spsi)
    })
}

/// The Mohr–Coulomb surface at the current strength, in ordered principal space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct McSurface {
    /// Cohesion (Pa).
    pub cohesion: f64,
    /// sin φ, cos φ, sin ψ.
    pub sin_phi: f64,
    pub cos_phi: f64,
    pub sin_psi: f64,
    /// Effective tension cut-off (Pa), `+∞` if none; always ≤ the apex.
    pub tension: f64,
}

impl McSurface {
    /// Surface for cohesion `c`, friction `phi` and dilatancy `psi` (radians), cut-off `t`.
    pub fn new(c: f64, phi: f64, psi: f64, t: Option<f64>) -> Self {
        let (sin_phi, cos_phi, sin_psi) = angle_trig(phi, psi);
        let apex = if sin_phi > 0.0 {
            c * cos_phi / sin_phi
        } else {
            f64::INFINITY
        };
        let tension = t.unwrap_or(f64::INFINITY).min(apex);
        McSurface {
            cohesion: c,
            sin_phi,
            cos_phi,
            sin_psi,
            tension,
        }
    }

    /// Hydrostatic apex `c cotφ` (`+∞` for φ = 0).
    pub fn apex(&self) -> f64 {
        if self.sin_phi > 0.0 {
            self.cohesion * self.cos_phi / self.sin_phi
        } else {
            f64::INFINITY
        }
    }

    /// Mohr–Coulomb function `f` for ordered principal stresses (Pa).
    #[inline]
    pub fn yield_function(&self, s: &[f64; 3]) -> f64 {
        (s[0] - s[2]) + (s[0] + s[2]) * self.sin_phi - 2.0 * self.cohesion * self.cos_phi
    }
}

type V3 = [f64; 3];

#[inline]
fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Determinant of the 3×3 matrix with columns `c0, c1, c2`.
#[inline]
fn det3(c0: &V3, c1: &V3, c2: &V3) -> f64 {
    c0[0] * (c1[1] * c2[2] - c1[2] * c2[1]) - c1[0] * (c0[1] * c2[2] - c0[2] * c2[1])
        + c2[0] * (c0[1] * c1[2] - c0[2] * c1[1])
}

/// Solve `Σ_j x_j col_j = rhs` (n ≤ 3 columns in an n-dimensional space) by Cramer's rule;
/// `None` if the matrix is (numerically) singular.
#[inline]
fn solve(n: usize, m: &[[f64; 3]; 3], rhs: &V3) -> Option<V3> {
    // m[i][j]: row i, column j.
    match n {
        1 => {
            let d = m[0][0];
            (d.abs() > 0.0).then(|| [rhs[0] / d, 0.0, 0.0])
        }
        2 => {
            let d = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            let scale = (m[0][0].abs() + m[0][1].abs()) * (m[1][0].abs() + m[1][1].abs());
            (d.abs() > 1e-12 * scale).then(|| {
                [
                    (rhs[0] * m[1][1] - m[0][1] * rhs[1]) / d,
                    (m[0][0] * rhs[1] - rhs[0] * m[1][0]) / d,
                    0.0,
                ]
            })
        }
        _ => {
            let col = |j: usize| [m[0][j], m[1][j], m[2][j]];
            let (c0, c1, c2) = (col(0), col(1), col(2));
            let d = det3(&c0, &c1, &c2);
            let scale = (dot(&c0, &c0) * dot(&c1, &c1) * dot(&c2, &c2)).sqrt();
            (d.abs() > 1e-12 * scale).then(|| {
                [
                    det3(rhs, &c1, &c2) / d,
                    det3(&c0, rhs, &c2) / d,
                    det3(&c0, &c1, rhs) / d,
                ]
            })
        }
    }
}

/// `Dᵉ b` in principal space (`λ tr b + 2G b`, λ = K − 2G/3).
#[inline]
fn elastic_flow(m: &Moduli, b: V3) -> V3 {
    let lam = m.bulk - 2.0 / 3.0 * m.shear;
    let two_g = 2.0 * m.shear;
    let tr = lam * (b[0] + b[1] + b[2]);
    [tr + two_g * b[0], tr + two_g * b[1], tr + two_g * b[2]]
}

/// Normal `(1 + sin, 0, sin − 1)` of the main Mohr–Coulomb plane (with sin φ), and its flow
/// direction (with sin ψ).
#[inline]
fn main_normal(sin: f64) -> V3 {
    [1.0 + sin, 0.0, sin - 1.0]
}

/// The six planes of the ordered sextant: 0 = main MC plane (1–3), 1 = MC plane (1–2),
/// 2 = MC plane (2–3), 3..6 = tension planes σ1, σ2, σ3 = σt.
struct Planes {
    normal: [V3; 6],
    level: [f64; 6],
    /// `Dᵉ b` for each plane's flow vector; 6..9 are the flows of the three MC faces of the
    /// other orderings (2–1, 3–1, 3–2), which also meet at the apex.
    flow: [V3; 9],
}

const MAIN: usize = 0;
const EDGE12: usize = 1;
const EDGE23: usize = 2;
const T1: usize = 3;
const T2: usize = 4;
const T3: usize = 5;

impl Planes {
    fn new(surf: &McSurface, m: &Moduli) -> Self {
        let (sp, sq) = (surf.sin_phi, surf.sin_psi);
        let k_mc = 2.0 * surf.cohesion * surf.cos_phi;
        let de = |b: V3| elastic_flow(m, b);
        let t = surf.tension;
        Planes {
            normal: [
                main_normal(sp),
                [1.0 + sp, sp - 1.0, 0.0],
                [0.0, 1.0 + sp, sp - 1.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
            level: [k_mc, k_mc, k_mc, t, t, t],
            flow: [
                de(main_normal(sq)),
                de([1.0 + sq, sq - 1.0, 0.0]),
                de([0.0, 1.0 + sq, sq - 1.0]),
                de([1.0, 0.0, 0.0]),
                de([0.0, 1.0, 0.0]),
                de([0.0, 0.0, 1.0]),
                de([sq - 1.0, 1.0 + sq, 0.0]),
                de([sq - 1.0, 0.0, 1.0 + sq]),
                de([0.0, sq - 1.0, 1.0 + sq]),
            ],
        }
    }

    /// Return onto the intersection of `set` (1–3 planes), each with its own flow vector.
    fn active(&self, trial: &V3, set: &[usize]) -> Option<(V3, V3)> {
        let n = set.len();
        let mut m = [[0.0; 3]; 3];
        let mut r = [0.0; 3];
        for (i, &pi) in set.iter().enumerate() {
            r[i] = dot(&self.normal[pi], trial) - self.level[pi];
            for (j, &pj) in set.iter().enumerate() {
                m[i][j] = dot(&self.normal[pi], &self.flow[pj]);
            }
        }
        let dl = solve(n, &m, &r)?;
        let mut s = *trial;
        for (j, &pj) in set.iter().enumerate() {
            for i in 0..3 {
                s[i] -= dl[j] * self.flow[pj][i];
            }
        }
        Some((s, dl))
    }

    /// The point where three planes meet.
    fn point(&self, planes: [usize; 3]) -> Option<V3> {
        let mut m = [[0.0; 3]; 3];
        let mut r = [0.0; 3];
        for (i, &p) in planes.iter().enumerate() {
            m[i] = self.normal[p];
            r[i] = self.level[p];
        }
        solve(3, &m, &r)
    }

    /// Whether `corrector` is a non-negative combination of the flows of `gens` (≥ 3).
    fn in_cone(&self, corrector: &V3, gens: &[usize]) -> bool {
        let tol = 1e-10;
        let try3 = |a: usize, b: usize, c: usize| {
            let mut m = [[0.0; 3]; 3];
            for i in 0..3 {
                m[i] = [self.flow[a][i], self.flow[b][i], self.flow[c][i]];
            }
            match solve(3, &m, corrector) {
                Some(x) => {
                    let big = x[0].abs().max(x[1].abs()).max(x[2].abs());
                    x.iter().all(|&v| v >= -tol * big)
                }
                None => false,
            }
        };
        // Carathéodory: in 3D a vector is in the cone of n generators iff it is in the cone
        // of some three of them.
        let n = gens.len();
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    if try3(gens[i], gens[j], gens[k]) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

/// Admissible (f ≤ 0, σ1 ≤ σt) and still ordered, to `tol` (Pa).
#[inline]
fn admissible(surf: &McSurface, s: &V3, tol: f64) -> bool {
    surf.yield_function(s) <= tol
        && s[0] - surf.tension <= tol
        && s[0] >= s[1] - tol
        && s[1] >= s[2] - tol
}

/// Exact return of the ordered principal trial stresses `trial` onto the surface.
/// Returns the new principal values (same order and directions). `trial` must be
/// outside (f > 0 or σ1 > σt); inside states are the caller's elastic branch.
pub fn return_map(trial: [f64; 3], surf: &McSurface, moduli: &Moduli) -> [f64; 3] {
    classified_return(trial, surf, moduli).0
}

/// Which part of the surface a return ended on (for tests and diagnostics).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReturnKind {
    /// Main Mohr–Coulomb plane.
    Plane,
    /// Edge σ2 = σ3 (triaxial extension, tension positive).
    ExtensionEdge,
    /// Edge σ1 = σ2 (triaxial compression, tension positive).
    CompressionEdge,
    /// Tension plane σ1 = σt.
    Tension,
    /// Line where the MC plane meets the tension plane.
    MohrCoulombTensionLine,
    /// Tension edge σ1 = σ2 = σt.
    TensionEdge,
    /// Corner σ1 = σt, σ2 = σ3 on the MC plane.
    ExtensionCorner,
    /// Corner σ1 = σ2 = σt on the MC plane.
    CompressionCorner,
    /// Tension apex σ = σt I.
    TensionApex,
    /// Mohr–Coulomb apex σ = c cotφ I through its flow cone.
    Apex,
    /// No candidate matched: the apex (or σt I, or the trial mean for Tresca) by default.
    Fallback,
}

/// [`return_map`] and the [`ReturnKind`] it ended on.
pub fn classified_return(
    trial: [f64; 3],
    surf: &McSurface,
    moduli: &Moduli,
) -> ([f64; 3], ReturnKind) {
    let scale = trial[0]
        .abs()
        .max(trial[2].abs())
        .max(surf.cohesion)
        .max(f64::MIN_POSITIVE);
    let tol = 1e-10 * scale;
    let ok_multipliers = |dl: &V3, n: usize| {
        let big = dl[..n].iter().fold(0.0f64, |a, &v| a.max(v.abs()));
        dl[..n].iter().all(|&v| v >= -1e-10 * big)
    };
    // The main plane first, without the other eight flows: most returns end there (in the
    // MPM granular collapse all but ~20 %, callgrind), and building all of `Planes` cost
    // about as much as the rest of the return. Same arithmetic as `Planes::active(&[MAIN])`
    // (one-column `solve`), so the result is the same.
    {
        let normal = main_normal(surf.sin_phi);
        let flow = elastic_flow(moduli, main_normal(surf.sin_psi));
        let r = dot(&normal, &trial) - 2.0 * surf.cohesion * surf.cos_phi;
        let d = dot(&normal, &flow);
        if d.abs() > 0.0 {
            let dl = [r / d, 0.0, 0.0];
            let mut s = trial;
            for i in 0..3 {
                s[i] -= dl[0] * flow[i];
            }
            if ok_multipliers(&dl, 1) && admissible(surf, &s, tol) {
                return (s, ReturnKind::Plane);
            }
        }
    }
    let planes = Planes::new(surf, moduli);
    let try_set = |set: &[usize]| -> Option<V3> {
        let (s, dl) = planes.active(&trial, set)?;
        (ok_multipliers(&dl, set.len()) && admissible(surf, &s, tol)).then_some(s)
    };
    let try_point = |pl: [usize; 3], gens: &[usize]| -> Option<V3> {
        let s = planes.point(pl)?;
        let corr = [trial[0] - s[0], trial[1] - s[1], trial[2] - s[2]];
        (admissible(surf, &s, tol) && planes.in_cone(&corr, gens)).then_some(s)
    };
    let apex = surf.apex();
    let cut_off = surf.tension < apex;

    use ReturnKind as K;
    let tag = |k: ReturnKind| move |s: V3| (s, k);
    // (The main plane alone was tried above.)
    let found = try_set(&[MAIN, EDGE12])
        .map(tag(K::ExtensionEdge))
        .or_else(|| try_set(&[MAIN, EDGE23]).map(tag(K::CompressionEdge)))
        .or_else(|| {
            if !cut_off {
                return None;
            }
            try_set(&[T1])
                .map(tag(K::Tension))
                .or_else(|| try_set(&[MAIN, T1]).map(tag(K::MohrCoulombTensionLine)))
                .or_else(|| try_set(&[T1, T2]).map(tag(K::TensionEdge)))
                .or_else(|| {
                    try_point([MAIN, EDGE12, T1], &[MAIN, EDGE12, T1]).map(tag(K::ExtensionCorner))
                })
                .or_else(|| {
                    try_point([MAIN, T1, T2], &[MAIN, EDGE23, T1, T2])
                        .map(tag(K::CompressionCorner))
                })
                .or_else(|| try_point([T1, T2, T3], &[T1, T2, T3]).map(tag(K::TensionApex)))
        })
        .or_else(|| {
            if cut_off || !apex.is_finite() {
                return None;
            }
            // All six MC faces meet at the apex: their six flows span its cone.
            try_point([MAIN, EDGE12, EDGE23], &[MAIN, EDGE12, EDGE23, 6, 7, 8]).map(tag(K::Apex))
        });
    found.unwrap_or_else(|| {
        // Apex (or tension apex): the only admissible point that absorbs any hydrostatic
        // excess. With φ = 0 and no cut-off there is no apex; keep the trial mean stress,
        // which lies inside the (prismatic) Tresca surface.
        let a = if surf.tension.is_finite() {
            surf.tension
        } else {
            (trial[0] + trial[1] + trial[2]) / 3.0
        };
        ([a, a, a], K::Fallback)
    })
}

impl MohrCoulomb {
    /// The parameters shared with Drucker–Prager (see [`crate::frictional`]).
    #[inline]
    pub fn frictional(&self) -> Frictional<'_> {
        Frictional {
            young_modulus: self.young_modulus,
            poisson_ratio: self.poisson_ratio,
            cohesion: self.cohesion,
            friction_angle: self.friction_angle,
            dilatancy_angle: self.dilatancy_angle,
            tensile_strength: self.tensile_strength,
            softening: self.softening.as_ref(),
            rate_effect: self.rate_effect.as_ref(),
        }
    }

    pub fn moduli(&self) -> Moduli {
        self.frictional().moduli()
    }

    /// Surface at accumulated plastic strain `xi` and shear rate `g`.
    #[inline]
    pub fn surface(&self, xi: f64, g: f64) -> McSurface {
        let s = self.frictional().strength(xi, g);
        McSurface::new(
            s.cohesion,
            s.friction,
            self.dilatancy_angle.to_radians(),
            self.tensile_strength,
        )
    }
}

/// Shear measure `√(2 e:e)` of the plastic strain increment `e = dev(Dᵉ⁻¹ Δσ)`
/// for a principal stress corrector `Δσ`: `|dev Δσ| / (√2 G)`.
#[inline]
pub(crate) fn plastic_shear_increment(corrector: &[f64; 3], shear_modulus: f64) -> f64 {
    let mean = (corrector[0] + corrector[1] + corrector[2]) / 3.0;
    let dev2 = (corrector[0] - mean).powi(2)
        + (corrector[1] - mean).powi(2)
        + (corrector[2] - mean).powi(2);
    dev2.sqrt() / (std::f64::consts::SQRT_2 * shear_modulus)
}

/// [`trial_stress`] for plane strain (D = 2 and `σ_xz = σ_yz = 0`), or `None` otherwise.
///
/// Why: there the spin only has the in-plane pair `W_xy = −W_yx`, so `Q` is a rotation about z
/// and `Q σ Qᵀ` touches only the in-plane 2×2 block; the general 3×3 products (≈ 30 % of
/// this law's instructions in the MPM granular-collapse profile, callgrind) mostly multiply
/// and add exact zeros. The non-zero terms are summed in the order of the 3×3 products
/// (`Σ_k a_ik b_kj`, k ascending; a dropped term is an exact `+ 0·x`), so the result is the
/// same (`tests` below compares it with [`trial_stress`] bit for bit).
#[inline]
fn plane_trial_stress<const D: usize>(
    input: &StressInput<D>,
    moduli: &Moduli,
) -> Option<(Matrix3<f64>, Matrix3<f64>)> {
    let s = &input.stress;
    if D != 2 || s[(0, 2)] != 0.0 || s[(1, 2)] != 0.0 || s[(2, 0)] != 0.0 || s[(2, 1)] != 0.0 {
        return None;
    }
    let l = &input.velocity_gradient;
    let (l00, l01, l10, l11) = (l[(0, 0)], l[(0, 1)], l[(1, 0)], l[(1, 1)]);
    let dt = input.dt;
    // D = ½(L + Lᵀ), W = ½(L − Lᵀ) as in `kinematics` (diagonal of W: (x − x)·½ = 0).
    let (d00, d11) = ((l00 + l00) * 0.5, (l11 + l11) * 0.5);
    let (d01, d10) = ((l01 + l10) * 0.5, (l10 + l01) * 0.5);
    let (w01, w10) = ((l01 - l10) * 0.5, (l10 - l01) * 0.5);
    let (r00, r01, r10, r11) = if w01 == 0.0 && w10 == 0.0 {
        (s[(0, 0)], s[(0, 1)], s[(1, 0)], s[(1, 1)])
    } else {
        // `half_step_rotation`: A = ½ dt W, θ² = A_yx², Q = I + (A + A²)·2/(1 + θ²) with
        // (A²)_xx = A_xy A_yx, (A²)_yy = A_yx A_xy and zero off-diagonal.
        let h = 0.5 * dt;
        let (a01, a10) = (w01 * h, w10 * h);
        let k = 2.0 / (1.0 + a10 * a10);
        let (q00, q01, q10, q11) = (
            1.0 + (a01 * a10) * k,
            a01 * k,
            a10 * k,
            1.0 + (a10 * a01) * k,
        );
        // T = Q σ, then R = T Qᵀ.
        let (s00, s01, s10, s11) = (s[(0, 0)], s[(0, 1)], s[(1, 0)], s[(1, 1)]);
        let (t00, t01) = (q00 * s00 + q01 * s10, q00 * s01 + q01 * s11);
        let (t10, t11) = (q10 * s00 + q11 * s10, q10 * s01 + q11 * s11);
        (
            t00 * q00 + t01 * q01,
            t00 * q10 + t01 * q11,
            t10 * q00 + t11 * q01,
            t10 * q10 + t11 * q11,
        )
    };
    let lambda = moduli.bulk - 2.0 / 3.0 * moduli.shear;
    let lt = lambda * (d00 + d11);
    let two_g = 2.0 * moduli.shear;
    let mut trial = *s;
    trial[(0, 0)] = r00 + (lt + d00 * two_g) * dt;
    trial[(0, 1)] = r01 + (d01 * two_g) * dt;
    trial[(1, 0)] = r10 + (d10 * two_g) * dt;
    trial[(1, 1)] = r11 + (lt + d11 * two_g) * dt;
    trial[(2, 2)] = s[(2, 2)] + lt * dt;
    let mut d = Matrix3::zeros();
    d[(0, 0)] = d00;
    d[(0, 1)] = d01;
    d[(1, 0)] = d10;
    d[(1, 1)] = d11;
    Some((trial, d))
}

impl<const D: usize> Rheology<D> for MohrCoulomb {
    fn pressure_source(&self) -> PressureSource {
        PressureSource::FullStress
    }
    fn max_apparent_viscosity(&self) -> f64 {
        0.0
    }
    fn p_wave_speed(&self, density: f64) -> Option<f64> {
        Some(self.moduli().p_wave_speed(density))
    }
    fn state_len(&self) -> usize {
        self.frictional().state_len()
    }
    fn update(&self, input: &StressInput<D>, state: &mut [f64]) -> StressOutput {
        let params = self.frictional();
        let moduli = params.moduli();
        let (trial, d) = match plane_trial_stress(input, &moduli) {
            Some(t) => t,
            None => trial_stress(&input.stress, &input.velocity_gradient, input.dt, &moduli),
        };
        let (xi, g) = params.step_start(state, &d);
        let surf = self.surface(xi, g);
        // Cheap check on the closed-form principal values first (clearly elastic: done);
        // otherwise the full decomposition decides, so the result is exact either way.
        let ev = eigenvalues(&trial);
        let v = ev.values;
        let scale = v[0].abs().max(v[2].abs()).max(surf.cohesion);
        let margin = 1e-7 * scale;
        let clearly_elastic = surf.yield_function(&v) < -margin && v[0] < surf.tension - margin;
        let p = if clearly_elastic {
            None
        } else {
            Some(eigenvectors(&trial, &ev))
        };
        let tol = 1e-12 * scale;
        let stress = match p {
            None => trial,
            Some(p) if surf.yield_function(&p.values) <= tol && p.values[0] <= surf.tension => {
                trial
            }
            Some(p) => {
                let new = return_map(p.values, &surf, &moduli);
                params.add_plastic_strain(state, || {
                    let corr = [
                        p.values[0] - new[0],
                        p.values[1] - new[1],
                        p.values[2] - new[2],
                    ];
                    plastic_shear_increment(&corr, moduli.shear)
                });
                reassemble(&trial, &p, new)
            }
        };
        StressOutput {
            stress,
            apparent_viscosity: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix2;

    /// The plane-strain fast path reproduces [`trial_stress`] exactly (reference: the general
    /// 3×3 Hughes–Winget update in `elastic.rs`), with and without spin, and declines
    /// out-of-plane shear and 3D.
    #[test]
    fn plane_trial_matches_general_trial_bitwise() {
        let moduli = Moduli::from_young_poisson(2e6, 0.3);
        // Deterministic pseudo-random inputs (LCG), so a failure reproduces.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for case in 0..2000 {
            let (sxx, syy, sxy, szz) = (rnd() * 1e4, rnd() * 1e4, rnd() * 1e4, rnd() * 1e4);
            let stress = Matrix3::new(sxx, sxy, 0.0, sxy, syy, 0.0, 0.0, 0.0, szz);
            let mut l = Matrix2::new(rnd(), rnd(), rnd(), rnd()) * 10.0;
            if case % 4 == 0 {
                // Symmetric L: no spin (the unrotated branch).
                l[(1, 0)] = l[(0, 1)];
            }
            let input = StressInput::<2> {
                velocity_gradient: l,
                dt: 1e-4 * (1.0 + rnd()),
                stress,
                pressure: 0.0,
                density: 1500.0,
            };
            let fast = plane_trial_stress(&input, &moduli).expect("plane input");
            let slow = trial_stress(&input.stress, &l, input.dt, &moduli);
            for k in 0..9 {
                assert_eq!(
                    fast.0[k].to_bits(),
                    slow.0[k].to_bits(),
                    "case {case} σ[{k}]"
                );
                assert_eq!(fast.1[k], slow.1[k], "case {case} D[{k}]");
            }
        }
        let mut shear = StressInput::<2> {
            velocity_gradient: Matrix2::zeros(),
            dt: 1e-4,
            stress: Matrix3::identity(),
            pressure: 0.0,
            density: 1500.0,
        };
        shear.stress[(0, 2)] = 1.0;
        assert!(plane_trial_stress(&shear, &moduli).is_none());
        let three = StressInput::<3> {
            velocity_gradient: Matrix3::zeros(),
            dt: 1e-4,
            stress: Matrix3::identity(),
            pressure: 0.0,
            density: 1500.0,
        };
        assert!(plane_trial_stress(&three, &moduli).is_none());
    }
}
