//! The periodic direction itself (`numerics.mpm.periodic`): what the wrap must keep.
//!
//! References (exact, so tolerances are round-off): a body filling the period and falling
//! freely along it (gravity along the axis, no walls) moves as a rigid body, `v = v0 + g t`
//! for every point, so (1) no point's velocity differs from that by more than 1e-9 m/s
//! (without the fold, the nodes at the period's ends would get half their mass and force, and
//! a stress or velocity error there shows at once), (2) the total mass and
//! momentum are `M` and `M (v0 + g t)` to 1e-9 relative, (3) every position lies in
//! `[min, max)` and equals its unwrapped position `x0 + Σ dt (v0 + g t_k)` (the move's
//! symplectic Euler) modulo the period to 1e-9 m, and (4) kinetic + potential energy (positions as wrapped) + the solver's
//! `potential_energy_offset_j` stays at its initial value to 1e-9 relative of the kinetic
//! energy gained. Over periods that start on a node and between nodes, and along x and y.
//! A second check: the body-force channel flow does not depend on x, so its mean speed must
//! be the same (to 1e-9 relative) whether its period starts on a grid line or half a cell off
//! it (the points sit at the same places relative to the grid; the straddling cell of the
//! volumetric smoothing is one cell) and whether the period is 0.1 or 0.2 m (without the
//! fold the period's ends would be free surfaces with half-mass nodes).

mod common;
use common::*;
use landslide_core::Solver;

fn falling_block(axis: usize, min: f64, material: &str) {
    let (dp, len, g, v0) = (0.0125, 0.1, 3.0, 0.7);
    let (mut lo, mut hi) = ([0.0, 0.0], [0.05, 0.05]);
    lo[axis] = min;
    hi[axis] = min + len;
    let mut gravity = [0.0, 0.0];
    gravity[axis] = g;
    let mut velocity = [0.0, 0.0];
    velocity[axis] = v0;
    let json = format!(
        r#"{{
      "name": "fall", "dimension": 2, "gravity": {gravity:?}, "dp": {dp},
      "domain": {{"min": [-0.5, -0.5], "max": [0.5, 0.5]}},
      "materials": {{"m": {{"density": 1000.0, "rheology": {material}}}}},
      "bodies": [{{"shape": {{"box": {{"min": {lo:?}, "max": {hi:?}}}}}, "material": "m", "velocity": {velocity:?}}}],
      "end_time": 1.0,
      "numerics": {{"mpm": {{"periodic": {{"axis": {axis}, "min": {min}, "max": {}}}}}}}
    }}"#,
        min + len
    );
    let mut mpm = build(&scene2(&json));
    let mass0 = mpm.store().mass.iter().sum::<f64>();
    // The move uses the updated grid velocity (symplectic Euler): x advances by dt·(v0 + g t_k)
    // with t_k the time at the end of step k.
    let (mut travelled, mut t_prev) = (0.0, 0.0);
    let t = run_until(&mut mpm, 0.3, |t, _| {
        travelled += (t - t_prev) * (v0 + g * t);
        t_prev = t;
    });
    let s = mpm.store();
    let v = v0 + g * t;
    let tag = format!("axis {axis}, min {min}, {material}");
    let worst_v = (0..s.len())
        .map(|i| {
            (s.velocity[i][axis] - v)
                .abs()
                .max(s.velocity[i][1 - axis].abs())
        })
        .fold(0.0, f64::max);
    assert!(worst_v < 1e-9, "{tag}: velocity off by {worst_v:e}");
    let mass: f64 = s.mass.iter().sum();
    let momentum: f64 = (0..s.len()).map(|i| s.mass[i] * s.velocity[i][axis]).sum();
    assert!(
        (mass / mass0 - 1.0).abs() < 1e-12,
        "{tag}: mass {mass} vs {mass0}"
    );
    assert!(
        (momentum / (mass * v) - 1.0).abs() < 1e-9,
        "{tag}: momentum {momentum}"
    );
    for i in 0..s.len() {
        let x = s.position[i][axis];
        assert!(x >= min && x < min + len, "{tag}: point at {x}");
        let unwrapped = s.initial_position[i][axis] + travelled;
        let d = (x - unwrapped).rem_euclid(len);
        assert!(
            d.min(len - d) < 1e-9,
            "{tag}: point {i} off its image by {d}"
        );
    }
    // Potential energy −Σ m g·x of the wrapped positions plus the offset against that of the
    // unwrapped ones; relative to the potential energy released.
    let wrapped: f64 = (0..s.len())
        .map(|i| -s.mass[i] * g * s.position[i][axis])
        .sum::<f64>()
        + mpm.potential_energy_offset_j();
    let unwrapped: f64 = (0..s.len())
        .map(|i| -s.mass[i] * g * (s.initial_position[i][axis] + travelled))
        .sum();
    let released = mass * g * travelled;
    let drift = (wrapped - unwrapped).abs() / released;
    assert!(
        mpm.potential_energy_offset_j() != 0.0,
        "{tag}: no wrap happened"
    );
    assert!(
        drift < 1e-9,
        "{tag}: potential energy off by {drift:e} of that released"
    );
    eprintln!(
        "{tag}: {:.2} periods travelled, worst velocity error {worst_v:.1e}, potential energy error {drift:.1e}",
        travelled / len
    );
}

#[test]
fn a_falling_block_wraps_keeping_mass_momentum_and_energy() {
    let fluid = r#"{"law": "newtonian", "viscosity": 1.0}"#;
    let mud =
        r#"{"law": "bingham", "viscosity": 20.0, "yield_stress": 50.0, "regularisation": 10.0}"#;
    for (axis, min) in [(0, 0.0), (0, 0.0125), (1, -0.2), (1, 0.01)] {
        falling_block(axis, min, fluid);
    }
    // The smoothed (cell-mean) pressure path, with a period that starts half a cell off.
    falling_block(0, 0.0125, mud);
}

fn channel_speed(min: f64, len: f64) -> f64 {
    let json = format!(
        r#"{{
      "name": "channel", "dimension": 2, "gravity": [2.0, 0], "dp": 0.0125,
      "domain": {{"min": [-0.3, -0.1], "max": [1.3, 0.3]}},
      "materials": {{"mud": {{"density": 1000.0, "rheology": {{"law": "bingham",
          "viscosity": 20.0, "yield_stress": 100.0, "regularisation": 10.0}}}}}},
      "bodies": [{{"shape": {{"box": {{"min": [{min}, 0], "max": [{}, 0.2]}}}}, "material": "mud"}}],
      "boundaries": [
        {{"geometry": {{"polyline": {{"points": [[-0.3, 0], [1.3, 0]]}}}}}},
        {{"geometry": {{"polyline": {{"points": [[1.3, 0.2], [-0.3, 0.2]]}}}}}}
      ],
      "end_time": 1.0,
      "numerics": {{"mpm": {{"periodic": {{"axis": 0, "min": {min}, "max": {}}}}}}}
    }}"#,
        min + len,
        min + len
    );
    let mut mpm = build(&scene2(&json));
    run_until(&mut mpm, 0.2, |_, _| {});
    mean(&mpm, |i| mpm.store().velocity[i][0])
}

#[test]
fn a_channel_does_not_see_where_its_period_starts_or_its_length() {
    let (on, off, long) = (
        channel_speed(0.0, 0.1),
        channel_speed(0.0125, 0.1),
        channel_speed(0.0, 0.2),
    );
    eprintln!(
        "mean speed at 0.2 s: period 0.1 m on a grid line {on:.12}, half a cell off {off:.12}, period 0.2 m {long:.12}"
    );
    assert!((on / off - 1.0).abs() < 1e-9, "{on} vs {off}");
    assert!((on / long - 1.0).abs() < 1e-9, "{on} vs {long}");
}

/// The three periodic stages are in the plan only with a periodic direction (fold after P2G,
/// sync before G2P and after the remap contact, wrap after the move), and a saturated soil
/// (whose water field is not wrapped) is refused with a one-line error naming the path.
#[test]
fn periodic_stages_only_when_asked_and_refused_with_saturated_soil() {
    use landslide_mpm::Stage;
    let channel = |periodic: bool, pore: &str, water: &str| {
        let num = if periodic {
            r#"{"periodic": {"axis": 0, "min": 0.0, "max": 0.1}}"#
        } else {
            "null"
        };
        format!(
            r#"{{
          "name": "plan", "dimension": 2, "gravity": [0.0, -9.81], "dp": 0.0125,
          "domain": {{"min": [-0.1, -0.1], "max": [0.3, 0.3]}},
          "materials": {{"water": {{"density": 1000.0, "rheology": {{"law": "newtonian", "viscosity": 0.001}}}},
              "sand": {{"density": 2000.0, {pore} "rheology": {{"law": "mohr_coulomb",
              "young_modulus": 1e6, "poisson_ratio": 0.3, "cohesion": 0.0, "friction_angle": 30.0}}}}}},
          {water}
          "bodies": [{{"shape": {{"box": {{"min": [0, 0], "max": [0.1, 0.05]}}}}, "material": "sand"}}],
          "boundaries": [{{"geometry": {{"polyline": {{"points": [[-0.1, 0], [0.3, 0]]}}}}}}],
          "end_time": 0.1,
          "numerics": {{"mpm": {num}}}
        }}"#
        )
    };
    let stages = |json: &str| build(&scene2(json)).stages().to_vec();
    let plain = stages(&channel(false, "", ""));
    let with = stages(&channel(true, "", ""));
    let periodic = [
        Stage::PeriodicFold,
        Stage::PeriodicSync,
        Stage::PeriodicWrap,
    ];
    assert!(plain.iter().all(|s| !periodic.contains(s)), "{plain:?}");
    let at = |s: Stage| with.iter().position(|&x| x == s).unwrap();
    assert_eq!(at(Stage::PeriodicFold), at(Stage::P2g) + 1, "{with:?}");
    assert_eq!(at(Stage::PeriodicSync), at(Stage::G2p) - 1, "{with:?}");
    assert_eq!(at(Stage::PeriodicWrap), at(Stage::Move) + 1, "{with:?}");
    assert_eq!(with.last(), Some(&Stage::Check));
    let syncs = with.iter().filter(|&&s| s == Stage::PeriodicSync).count();
    assert_eq!(syncs, 2, "{with:?}");
    let pore = r#""pore_water": {"porosity": 0.4, "hydraulic_conductivity": 1e-4},"#;
    let water = r#""water": {"material": "water", "level": 0.08, "region": {"min": [0.0, 0.0], "max": [0.1, 0.1]}},"#;
    let scene = scene2(&channel(true, pore, water));
    let store = landslide_core::seed_particles(&scene).unwrap();
    let e = landslide_mpm::Mpm::new(&scene, store)
        .err()
        .expect("refused");
    let line = e.to_string();
    assert!(
        line.starts_with("test.json: numerics.mpm.periodic: ") && !line.contains('\n'),
        "{line}"
    );
}
