//! Local damping (Cundall 1987) on the nodes (default) or on the points
//! (`numerics.mpm.damping_on`).
//!
//! * Where it sits in the step: `nodes` damps the nodal force before the grid update
//!   (`Stage::Damping` before `Stage::Integrate`), `points` the points' accelerations after
//!   G2P (`Stage::PointDamping` right after `Stage::G2p`); α = 0 builds neither.
//! * What it does to a body whose every part has the same unbalanced force: a stiff block in
//!   free fall (no boundary, stress stays ~0) has per node `f_i = m_i g` and per point
//!   `Δv_p = g dt`, so both rules give `a = (1 − α) g` (Cundall's rule takes α of the force
//!   against the motion). Tolerance 0.5 % on the mean velocity at 0.2 s, for α 0.05, 0.2, 0.5
//!   and gravity along one axis and oblique (each component is damped on its own).

mod common;

use common::{build, mean, run_until, scene2};
use landslide_core::Solver;
use landslide_mpm::Stage;

fn scene(gravity: [f64; 2], alpha: f64, on: &str) -> String {
    format!(
        r#"{{
      "name": "fall", "dimension": 2, "gravity": [{}, {}], "dp": 0.02,
      "domain": {{"min": [-5, -5], "max": [5, 5]}},
      "materials": {{"block": {{"density": 2000, "rheology": {{"law": "mohr_coulomb",
          "young_modulus": 5e7, "poisson_ratio": 0.3, "cohesion": 1e12, "friction_angle": 30}}}}}},
      "bodies": [{{"shape": {{"box": {{"min": [0, 0], "max": [0.2, 0.1]}}}}, "material": "block"}}],
      "end_time": 0.2,
      "numerics": {{"mpm": {{"initial_stress": "zero", "damping": {alpha}, "damping_on": "{on}"}}}}
    }}"#,
        gravity[0], gravity[1]
    )
}

#[test]
fn each_rule_builds_its_stage_in_its_place() {
    for (alpha, on) in [
        (0.0, "nodes"),
        (0.0, "points"),
        (0.05, "nodes"),
        (0.05, "points"),
    ] {
        let mpm = build(&scene2(&scene([0.0, -9.81], alpha, on)));
        let st = mpm.stages();
        let at = |s: Stage| st.iter().position(|&x| x == s);
        match (alpha > 0.0, on) {
            (false, _) => {
                assert_eq!(at(Stage::Damping), None, "α 0 {on}");
                assert_eq!(at(Stage::PointDamping), None, "α 0 {on}");
            }
            (true, "nodes") => {
                assert!(at(Stage::Damping).unwrap() < at(Stage::Integrate).unwrap());
                assert_eq!(at(Stage::PointDamping), None);
            }
            _ => {
                assert_eq!(at(Stage::PointDamping), Some(at(Stage::G2p).unwrap() + 1));
                assert_eq!(at(Stage::Damping), None);
            }
        }
    }
}

#[test]
fn a_block_in_free_fall_keeps_one_minus_alpha_of_gravity_with_either_rule() {
    let t_end = 0.2;
    for on in ["nodes", "points"] {
        for alpha in [0.05, 0.2, 0.5] {
            for g in [[0.0, -9.81], [3.0, -6.0]] {
                let mut mpm = build(&scene2(&scene(g, alpha, on)));
                run_until(&mut mpm, t_end, |_, _| {});
                for (c, gc) in g.iter().enumerate() {
                    let v = mean(&mpm, |i| mpm.store().velocity[i][c]);
                    let v_ref = (1.0 - alpha) * gc * t_end;
                    if *gc == 0.0 {
                        assert!(v.abs() < 1e-9, "{on} α {alpha}: v[{c}] = {v}");
                    } else {
                        assert!(
                            (v / v_ref - 1.0).abs() < 0.005,
                            "{on} α {alpha} g {g:?}: v[{c}] = {v} vs {v_ref}"
                        );
                    }
                }
            }
        }
    }
}
