//! Softening with an internal length (`softening.internal_length`, `crates/rheology/src/
//! softening.rs`): the law reads its strength at the method's ξ* (`state[1]`) and keeps
//! accumulating the local plastic strain in `state[0]`; without ℓ nothing changes.

use landslide_rheology::{Law, Nonlocal, Rheology, StressInput};
use nalgebra::{Matrix3, SMatrix};

/// The three softening laws of the workbench with a softening block `softening` (JSON).
fn laws(softening: &str) -> Vec<Law> {
    [
        format!(
            r#"{{"law": "mohr_coulomb", "young_modulus": 3e6, "poisson_ratio": 0.49,
                "cohesion": 15000, "friction_angle": 0, "softening": {softening}}}"#
        ),
        format!(
            r#"{{"law": "mohr_coulomb", "young_modulus": 2e6, "poisson_ratio": 0.3,
                "cohesion": 5000, "friction_angle": 30, "dilatancy_angle": 5,
                "softening": {softening}}}"#
        ),
        format!(
            r#"{{"law": "drucker_prager", "young_modulus": 2e6, "poisson_ratio": 0.3,
                "cohesion": 5000, "friction_angle": 25, "softening": {softening}}}"#
        ),
        format!(
            r#"{{"law": "coulomb_yield", "cohesion": 5000, "friction_angle": 20,
                "regularisation": 100, "max_viscosity": 1e6, "softening": {softening}}}"#
        ),
    ]
    .iter()
    .map(|j| serde_json::from_str(j).unwrap())
    .collect()
}

/// A shear-dominated step from a stressed state that yields at peak strength.
fn input<const D: usize>() -> StressInput<D> {
    let mut l = SMatrix::<f64, D, D>::zeros();
    l[(0, 1)] = 2.0;
    l[(0, 0)] = -0.3;
    l[(1, 1)] = 0.3;
    let mut stress = Matrix3::identity() * -2e4;
    stress[(0, 1)] = 1.4e4;
    stress[(1, 0)] = 1.4e4;
    StressInput {
        velocity_gradient: l,
        dt: 2e-3,
        stress,
        pressure: 2e4,
        density: 1800.0,
    }
}

/// Reference: with ℓ the update must equal the local law's update at ξ = ξ* (same
/// `softening::strength`, so bit for bit), and the local strain `state[0]` must grow by the
/// same increment the local law adds (to 1e-12 relative, the rounding of ξ + Δξ at different
/// ξ). Over ξ* from peak to residual, four laws, 2D and 3D.
fn strength_at_state_1<const D: usize>() {
    let local = laws(r#"{"sensitivity": 40, "strain_95": 2.0}"#);
    let nonlocal = laws(r#"{"sensitivity": 40, "strain_95": 2.0, "internal_length": 10}"#);
    let input = input::<D>();
    for (a, b) in local.iter().zip(&nonlocal) {
        assert_eq!(Rheology::<D>::state_len(a), 1);
        assert_eq!(Rheology::<D>::state_len(b), 2);
        assert!(a.nonlocal().is_none());
        for xi_star in [0.0, 0.3, 1.0, 2.0, 5.0, 40.0] {
            let mut sa = [xi_star];
            let oa = a.update(&input, &mut sa);
            let xi_local = 0.123;
            let mut sb = [xi_local, xi_star];
            let ob = b.update(&input, &mut sb);
            assert_eq!(oa, ob, "{} ξ* = {xi_star}", a.name());
            let (da, db) = (sa[0] - xi_star, sb[0] - xi_local);
            assert!(da > 0.0, "{} ξ* = {xi_star}: the step must yield", a.name());
            assert!(
                (da - db).abs() <= 1e-12 * (1.0 + xi_star),
                "{} ξ* = {xi_star}: Δξ {da} vs {db}",
                a.name()
            );
            assert_eq!(sb[1], xi_star, "the law leaves ξ* to the method");
            assert_eq!(Rheology::<D>::plastic_strain(b, &sb), Some(sb[0]));
        }
    }
}

#[test]
fn strength_is_read_at_the_nonlocal_strain_2d() {
    strength_at_state_1::<2>();
}

#[test]
fn strength_is_read_at_the_nonlocal_strain_3d() {
    strength_at_state_1::<3>();
}

/// Reference: `ξ* = max(0, (1 − m) ξ + m ξ̄)` (Vermeer & Brinkgreve 1994); m = 1 is ξ̄.
#[test]
fn over_nonlocal_strain() {
    for m in [1.0, 1.5, 2.0, 3.0] {
        let n = Nonlocal {
            length: 5.0,
            factor: m,
        };
        for (xi, avg) in [(0.0, 0.0), (1.0, 1.0), (0.2, 0.6), (2.0, 0.5), (4.0, 3.9)] {
            let expected = ((1.0 - m) * xi + m * avg).max(0.0);
            assert!((n.strength_strain(xi, avg) - expected).abs() < 1e-15);
        }
        // A uniform field is its own average: ξ* = ξ for every m.
        assert!((n.strength_strain(0.7, 0.7) - 0.7).abs() < 1e-15);
    }
    // m = 2 at the peak of a band (ξ ≫ ξ̄): clamped at 0, the point keeps its peak strength.
    let n = Nonlocal {
        length: 5.0,
        factor: 2.0,
    };
    assert_eq!(n.strength_strain(3.0, 1.0), 0.0);
    // Bell weight (Bažant & Jirásek 2002 eq. 9): 1 at r = 0, (1 − ¼)² at r = ℓ/2, 0 at ℓ.
    assert_eq!(n.weight(0.0), 1.0);
    assert!((n.weight(6.25) - 0.5625).abs() < 1e-15);
    assert_eq!(n.weight(25.0), 0.0);
    assert_eq!(n.weight(30.0), 0.0);
}

/// Absent ℓ the law serialises as before (no new key), so scenes and run records without it
/// are unchanged; with ℓ the default m is 2 and the values round-trip.
#[test]
fn schema_absent_and_present() {
    let text = r#"{"law":"mohr_coulomb","young_modulus":3000000.0,"poisson_ratio":0.49,"cohesion":15000.0,"friction_angle":0.0,"dilatancy_angle":0.0,"softening":{"sensitivity":40.0,"strain_95":10.0}}"#;
    let law: Law = serde_json::from_str(text).unwrap();
    assert_eq!(serde_json::to_string(&law).unwrap(), text);
    assert!(law.nonlocal().is_none());
    let with = text.replace(
        r#""strain_95":10.0"#,
        r#""strain_95":10.0,"internal_length":10.0"#,
    );
    let law: Law = serde_json::from_str(&with).unwrap();
    assert_eq!(serde_json::to_string(&law).unwrap(), with);
    assert_eq!(
        law.nonlocal(),
        Some(Nonlocal {
            length: 10.0,
            factor: 2.0
        })
    );
    let m3 = with.replace(
        r#""internal_length":10.0"#,
        r#""internal_length":10.0,"nonlocal_factor":3.0"#,
    );
    let law: Law = serde_json::from_str(&m3).unwrap();
    assert_eq!(law.nonlocal().unwrap().factor, 3.0);
    // A misspelt key is still refused (deny_unknown_fields).
    assert!(serde_json::from_str::<Law>(&text.replace("strain_95", "strain95")).is_err());
}

/// Bad values: one typed error naming the key, for every softening law.
#[test]
fn bad_internal_length_and_factor() {
    for (softening, field, message) in [
        (
            r#"{"sensitivity": 40, "strain_95": 2, "internal_length": 0}"#,
            "softening.internal_length",
            "must be > 0, got 0",
        ),
        (
            r#"{"sensitivity": 40, "strain_95": 2, "internal_length": -3}"#,
            "softening.internal_length",
            "must be > 0, got -3",
        ),
        (
            r#"{"sensitivity": 40, "strain_95": 2, "internal_length": 5, "nonlocal_factor": 0.5}"#,
            "softening.nonlocal_factor",
            "must be ≥ 1 (1 = plain non-local average), got 0.5",
        ),
        (
            r#"{"sensitivity": 40, "strain_95": 2, "nonlocal_factor": 2}"#,
            "softening.nonlocal_factor",
            "needs softening.internal_length (the averaging radius)",
        ),
    ] {
        for law in laws(softening) {
            let e = law.validate().unwrap_err();
            assert_eq!(
                (e.field, e.message.as_str()),
                (field, message),
                "{}",
                law.name()
            );
        }
    }
}
