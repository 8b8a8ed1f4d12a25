//! The numerical-stability stress suite (issue 6): where SPH and MPM hold with each law,
//! and what happens past it.
//!
//! ```text
//! cargo build --release -p landslide-cli -p landslide-benchmarks
//! cargo run --release -p landslide-benchmarks -- stability [--quick] [--out benchmarks/results/stability]
//! ```
//!
//! Every run is `landslide run <scene> --method M --out DIR --no-vtk --threads 1` on a small
//! 2D scene of `benchmarks/stability/` with one change written into the run folder's
//! `scene.json`; two runs go at a time. A run is **stable** when the driver's health checks
//! (`landslide_core::health`: NaN/inf, leaving the domain, penetration of the terrain beyond
//! one dp, ρ/ρ0 outside [0.5, 2] (MPM elastoplastic: 1/J outside [0.01, 2]), kinetic + potential energy
//! growing beyond 20 % of E_kin(0) + M|g|H, time-step collapse) never fired; the failure mode
//! is the check that stopped it.
//!
//! * **Time-step factor sweep**: `numerics.<method>.cfl` from 0.05 upward on the law's scene
//!   (Newtonian: dam break; Bingham, HBP: slump on a 30° slope; Coulomb yield, Mohr–Coulomb
//!   with softening, Drucker–Prager: granular collapse) until the first failure. The largest
//!   stable factor is the last one before it.
//! * **Stable/unstable map**: factor × one parameter per law at its extremes (density ratio
//!   of a column released over a water layer up to 3; yield stress 0 to freezing; the
//!   Papanastasiou m from 10 to 10⁵; friction angle 0–45° with c = 0; Young's modulus
//!   10³–10⁹ Pa; Poisson's ratio up to 0.49).
//! * **Extremes** at the default factor: Bingham viscosity 10⁶ Pa·s, Drucker–Prager φ = 0 and
//!   45°, E = 10³ and 10⁹ Pa, Mohr–Coulomb ν = 0.49.
//! * **Resolution**: very coarse (3 particles across the mass) and fine (dp/2).
//! * **At rest**: a water and a sand column in a box for a fixed number of steps: creep of
//!   the top point, RMS speed at the end, energy drift.
//!
//! Runs whose time step is tiny (stiff or very viscous extremes) are shortened to a step
//! budget (`max_steps`, estimated from the methods' own step rules); the table says so.
//!
//! Outputs in `--out`: `stability.md` (a table per method and the other tables),
//! `stability.json` (every run), `map-<law>.png`, `energy-drift-<method>.png`,
//! `energy-drift-at-rest.png`, and the run folders under `runs/`.

use anyhow::{Context, Result};
use landslide_benchmarks::suite::find_landslide;
use landslide_core::driver::DT_COLLAPSE_FACTOR;
use landslide_core::health::HealthLimits;
use landslide_core::output::series::Series;
use plotters::prelude::*;
use plotters::style::FontStyle;
use serde::Serialize;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, Once};

static FONT: &[u8] = include_bytes!("../../crates/cli/assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // A missing font only degrades the labels; the drawing below still reports errors.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

pub const METHODS: [&str; 2] = ["sph", "mpm"];
/// Default factors of the methods (`numerics.sph.cfl` 0.2, `numerics.mpm.cfl` 0.3).
fn default_cfl(method: &str) -> f64 {
    if method == "sph" {
        0.2
    } else {
        0.3
    }
}

/// MPM's least stable accepted scheme, swept on the dam break besides the default one.
const MPM_WEAK_SCHEME_LABEL: &str = "USL, linear shape functions, pure FLIP";

fn mpm_weak_scheme() -> Value {
    json!({"scheme": "usl", "shape": "linear", "flip_fraction": 1.0})
}

/// MPM's default `viscous_cfl` over its default `cfl` (0.125 / 0.3).
const MPM_VISCOUS_PER_CFL: f64 = 0.125 / 0.3;

/// The laws in the order of the tables.
pub const LAWS: [&str; 6] = [
    "newtonian",
    "bingham",
    "herschel_bulkley",
    "coulomb_yield",
    "mohr_coulomb",
    "drucker_prager",
];

/// Scene file (in `benchmarks/stability/`), mass width across (for "3 particles across")
/// and the law's base rheology.
fn law_case(law: &str) -> (&'static str, f64, Value) {
    match law {
        "newtonian" => (
            "dam-break",
            0.2,
            json!({"law": "newtonian", "viscosity": 0.001}),
        ),
        "bingham" => (
            "bingham-slump",
            0.1,
            json!({"law": "bingham", "viscosity": 5.0, "yield_stress": 50.0, "regularisation": 100.0}),
        ),
        "herschel_bulkley" => (
            "bingham-slump",
            0.1,
            json!({"law": "herschel_bulkley", "consistency": 5.0, "flow_index": 0.6, "yield_stress": 50.0, "regularisation": 100.0}),
        ),
        "coulomb_yield" => (
            "granular-collapse",
            0.1,
            json!({"law": "coulomb_yield", "cohesion": 0.0, "friction_angle": 30.0, "regularisation": 1000.0, "max_viscosity": 1000.0}),
        ),
        "mohr_coulomb" => (
            "granular-collapse",
            0.1,
            json!({"law": "mohr_coulomb", "young_modulus": 2.0e6, "poisson_ratio": 0.3, "cohesion": 200.0, "friction_angle": 30.0, "dilatancy_angle": 0.0,
                   "softening": {"sensitivity": 4.0, "strain_95": 0.5, "residual_friction_angle": 20.0}}),
        ),
        _ => (
            "granular-collapse",
            0.1,
            json!({"law": "drucker_prager", "young_modulus": 2.0e6, "poisson_ratio": 0.3, "cohesion": 0.0, "friction_angle": 30.0, "dilatancy_angle": 0.0}),
        ),
    }
}

/// The map parameter of a law: label and values (full, quick).
fn law_param(law: &str, quick: bool) -> (&'static str, Vec<f64>) {
    match law {
        "newtonian" => ("density ratio over a water layer", vec![1.0, 2.0, 3.0]),
        "bingham" => (
            "yield stress (Pa)",
            if quick {
                vec![0.0, 50.0, 5000.0]
            } else {
                vec![0.0, 50.0, 500.0, 5000.0]
            },
        ),
        "herschel_bulkley" => (
            "Papanastasiou m (s)",
            if quick {
                vec![10.0, 1e5]
            } else {
                vec![10.0, 1e3, 1e5]
            },
        ),
        "coulomb_yield" => (
            "friction angle (deg), c = 0",
            if quick {
                vec![0.0, 45.0]
            } else {
                vec![0.0, 20.0, 45.0]
            },
        ),
        "mohr_coulomb" => (
            "Young's modulus (Pa)",
            if quick {
                vec![1e3, 1e9]
            } else {
                vec![1e3, 1e5, 1e7, 1e9]
            },
        ),
        _ => (
            "Poisson's ratio",
            if quick {
                vec![0.3, 0.49]
            } else {
                vec![0.2, 0.3, 0.45, 0.49]
            },
        ),
    }
}

/// Set the map parameter `v` of `law` in the scene.
fn apply_param(law: &str, scene: &mut Value, v: f64) {
    match law {
        "newtonian" => {
            // A column of density ratio·1000 released over a 0.06 m water layer.
            scene["materials"]["heavy"] = json!({"density": 1000.0 * v, "rheology": {"law": "newtonian", "viscosity": 0.001}});
            scene["bodies"][0]["material"] = json!("heavy");
            scene["bodies"]
                .as_array_mut()
                .expect("bodies is an array")
                .push(json!({"name": "layer", "shape": {"box": {"min": [0.2, 0.0], "max": [1.0, 0.06]}}, "material": "water", "phase": "water"}));
        }
        "bingham" => set_law(scene, "yield_stress", v),
        "herschel_bulkley" => set_law(scene, "regularisation", v),
        "coulomb_yield" => set_law(scene, "friction_angle", v),
        "mohr_coulomb" => set_law(scene, "young_modulus", v),
        _ => set_law(scene, "poisson_ratio", v),
    }
}

fn first_material(scene: &mut Value) -> &mut Value {
    let mats = scene["materials"]
        .as_object_mut()
        .expect("materials is an object");
    let key = mats.keys().next().expect("one material").clone();
    mats.get_mut(&key).expect("key exists")
}

fn set_law(scene: &mut Value, field: &str, v: f64) {
    first_material(scene)["rheology"][field] = json!(v);
}

/// One planned run.
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    pub id: String,
    pub group: String,
    pub method: String,
    pub law: String,
    pub case: String,
    pub cfl: f64,
    pub param: Option<(String, f64)>,
    pub dp: f64,
    pub end_time: f64,
    /// End time shortened to the step budget.
    pub shortened: bool,
    #[serde(skip)]
    pub scene: Value,
}

/// What a run gave.
#[derive(Clone, Debug, Serialize)]
pub struct Outcome {
    pub run: Run,
    /// "stable", "failed", "refused" (the scene was rejected: a factor or parameter outside
    /// the accepted range) or "error" (the binary did not produce a summary).
    pub status: String,
    pub mode: String,
    pub reason: String,
    pub steps: u64,
    pub particles: u64,
    pub wall_s: f64,
    pub simulated_s: f64,
    /// Largest (E − E0)/E_s over the energy log (negative: the run only dissipated).
    pub max_energy_growth: f64,
    /// Largest |E − E0|/E_s over the energy log (the drift either way).
    pub max_abs_energy_drift: f64,
    /// Smallest and largest ρ/ρ0 over the energy log's rows.
    pub density_ratio: (f64, f64),
    /// Deepest penetration behind a boundary over the log's rows (dp).
    pub max_depth_dp: f64,
    /// Displacement of the tracked "top" point (m), at-rest runs.
    pub creep_m: Option<f64>,
    /// RMS speed of the moving mass at the last series row (m/s).
    pub final_rms_speed: Option<f64>,
    /// A NaN/inf in series.csv or energy.csv (the failure VTK snapshot holds the bad state on purpose).
    pub nan_in_outputs: bool,
}

/// Failure mode from a stop reason (the health checks' wording).
pub fn classify(reason: &str) -> &'static str {
    let r = reason.to_lowercase();
    if r.contains("non-finite") {
        "NaN/inf"
    } else if r.contains("left the domain") {
        "left domain"
    } else if r.contains("terrain") {
        "penetration"
    } else if r.contains("density ratio") || r.contains("out of range") {
        "density/J range"
    } else if r.contains("energy grew") {
        "energy growth"
    } else if r.contains("time step collapsed") {
        "dt collapse"
    } else {
        "other"
    }
}

/// Elastic P-wave speed √(E(1−ν)/((1+ν)(1−2ν)ρ)) of an elastoplastic rheology, if it is one.
fn p_wave(rheology: &Value, rho: f64) -> Option<f64> {
    let e = rheology.get("young_modulus")?.as_f64()?;
    let nu = rheology.get("poisson_ratio")?.as_f64()?;
    Some((e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu) * rho)).sqrt())
}

/// Largest apparent viscosity of a viscous/viscoplastic rheology (the viscous step bound).
fn eta_max(r: &Value) -> f64 {
    let f = |k: &str| r.get(k).and_then(Value::as_f64).unwrap_or(0.0);
    match r.get("law").and_then(Value::as_str).unwrap_or("") {
        "newtonian" => f("viscosity"),
        // η = μ + τy (1 − e^{−m γ̇})/γ̇ → μ + τy m as γ̇ → 0.
        "bingham" => f("viscosity") + f("yield_stress") * f("regularisation"),
        // K γ̇_floor^{n−1} + τy m, with the law's default floor 1e-3 s⁻¹.
        "herschel_bulkley" => {
            let floor = r
                .get("shear_rate_floor")
                .and_then(Value::as_f64)
                .unwrap_or(1e-3);
            let pl = f("consistency") * floor.powf(f("flow_index") - 1.0);
            let cap = r
                .get("max_viscosity")
                .and_then(Value::as_f64)
                .unwrap_or(f64::INFINITY);
            (pl + f("yield_stress") * f("regularisation")).min(cap)
        }
        "coulomb_yield" => f("max_viscosity"),
        _ => 0.0,
    }
}

/// Estimated time step of a run from the methods' rules (SPH: CFL·h/c with h = √2 dp,
/// c0 = 20√(gH); MPM: C·dx/c with dx = 2 dp, c0 = 10√(2gH), and 0.125 ρ dx²/η_max). Only
/// used to fit stiff runs into the step budget.
fn estimate_dt(method: &str, scene: &Value, dp: f64, cfl: f64) -> f64 {
    let h_mass = 0.4_f64;
    let g = 9.81_f64;
    let mut dt = f64::INFINITY;
    for (_, m) in scene["materials"].as_object().into_iter().flatten() {
        let rho = m["density"].as_f64().unwrap_or(1000.0);
        let r = &m["rheology"];
        let (len, c_eos) = if method == "sph" {
            (2f64.sqrt() * dp, 20.0 * (g * h_mass).sqrt())
        } else {
            (2.0 * dp, 10.0 * (2.0 * g * h_mass).sqrt())
        };
        let c = p_wave(r, rho).unwrap_or(c_eos);
        dt = dt.min(cfl * len / c);
        let eta = eta_max(r);
        if method == "mpm" && eta > 0.0 {
            dt = dt.min(0.125 * rho * len * len / eta);
        }
    }
    dt
}

/// Everything the suite runs.
pub struct Plan {
    pub sweeps: Vec<Vec<Run>>,
    pub singles: Vec<Run>,
}

pub struct Settings {
    pub quick: bool,
    /// At-rest step count instead of the mode's default.
    pub rest_steps: Option<u64>,
    pub stability_dir: PathBuf,
    pub out: PathBuf,
}

impl Settings {
    /// Factors of the sweep: both methods accept `cfl` in (0, 1] only, so the sweep ends at 1.
    fn sweep_factors(&self) -> Vec<f64> {
        if self.quick {
            vec![0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
        } else {
            vec![
                0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75,
                0.8, 0.85, 0.9, 0.95, 1.0,
            ]
        }
    }
    fn map_factors(&self) -> Vec<f64> {
        if self.quick {
            vec![0.1, 0.3, 1.0]
        } else {
            vec![0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0]
        }
    }
    /// Step budget of the map, extreme and resolution runs.
    fn max_steps(&self) -> f64 {
        if self.quick {
            3000.0
        } else {
            20000.0
        }
    }
    /// Step budget of the sweep runs (the sweep's scenes run to their end time unless the
    /// step is tiny: MPM's viscous bound on the viscoplastic laws).
    fn sweep_steps(&self) -> f64 {
        if self.quick {
            25000.0
        } else {
            100000.0
        }
    }
    fn rest_steps(&self) -> f64 {
        if let Some(n) = self.rest_steps {
            n as f64
        } else if self.quick {
            2.0e4
        } else {
            1.0e5
        }
    }
}

fn read_scene(dir: &Path, case: &str) -> Result<Value> {
    let p = dir.join(format!("{case}.json"));
    let text = std::fs::read_to_string(&p).with_context(|| p.display().to_string())?;
    serde_json::from_str(&text).with_context(|| p.display().to_string())
}

fn label(v: f64) -> String {
    let s = format!("{v}");
    s.replace('.', "p")
}

/// Build one run: the law's scene with `rheology`, factor `cfl`, spacing `dp`; the end time is
/// the scene's, shortened to the step budget.
#[allow(clippy::too_many_arguments)]
fn make_run(
    set: &Settings,
    group: &str,
    id: String,
    method: &str,
    law: &str,
    mut scene: Value,
    cfl: f64,
    dp: f64,
    param: Option<(String, f64)>,
    max_steps: f64,
) -> Run {
    // MPM's viscous bound has its own factor (default 0.125 against cfl 0.3): it is scaled
    // with the same multiple, so the factor scales every bound of both methods' step rules
    // (SPH's viscous bound 0.125 h²/ν is not a setting; its viscosity cap follows the CFL).
    let mut block = if method == "mpm" {
        json!({ "cfl": cfl, "viscous_cfl": MPM_VISCOUS_PER_CFL * cfl })
    } else {
        json!({ "cfl": cfl })
    };
    // Settings the scene already carries for this method (a scheme variant) are kept.
    if let Some(extra) = scene["numerics"][method].as_object() {
        for (k, v) in extra {
            if k != "cfl" && k != "viscous_cfl" {
                block[k] = v.clone();
            }
        }
    }
    scene["numerics"] = json!({ method: block });
    scene["dp"] = json!(dp);
    let end = scene["end_time"].as_f64().unwrap_or(0.4);
    let budget = max_steps * estimate_dt(method, &scene, dp, cfl);
    let (end_time, shortened) = if budget < end {
        (budget, true)
    } else {
        (end, false)
    };
    scene["end_time"] = json!(end_time);
    // Outputs at 20 rows over the run.
    scene["output"] = json!({ "interval": end_time / 20.0, "vtk": false });
    let case = scene["name"].as_str().unwrap_or("").to_string();
    let _ = set;
    Run {
        id,
        group: group.into(),
        method: method.into(),
        law: law.into(),
        case,
        cfl,
        param,
        dp,
        end_time,
        shortened,
        scene,
    }
}

fn law_scene(set: &Settings, law: &str) -> Result<(Value, f64, f64)> {
    let (case, width, rheology) = law_case(law);
    let mut scene = read_scene(&set.stability_dir, case)?;
    first_material(&mut scene)["rheology"] = rheology;
    let dp = scene["dp"].as_f64().unwrap_or(0.01);
    Ok((scene, dp, width))
}

pub fn plan(set: &Settings) -> Result<Plan> {
    let mut sweeps = Vec::new();
    let mut singles = Vec::new();
    let ms = set.max_steps();
    let sweep_budget = set.sweep_steps();
    for method in METHODS {
        for law in LAWS {
            let (scene, dp, width) = law_scene(set, law)?;
            // Sweep.
            let sweep: Vec<Run> = set
                .sweep_factors()
                .into_iter()
                .map(|c| {
                    make_run(
                        set,
                        "sweep",
                        format!("sweep/{method}/{law}/cfl-{}", label(c)),
                        method,
                        law,
                        scene.clone(),
                        c,
                        dp,
                        None,
                        sweep_budget,
                    )
                })
                .collect();
            sweeps.push(sweep);
            if method == "mpm" && law == "newtonian" {
                let mut weak = scene.clone();
                weak["numerics"] = json!({ "mpm": mpm_weak_scheme() });
                sweeps.push(
                    set.sweep_factors()
                        .into_iter()
                        .map(|c| {
                            make_run(
                                set,
                                "sweep-usl",
                                format!("sweep-usl/{method}/{law}/cfl-{}", label(c)),
                                method,
                                law,
                                weak.clone(),
                                c,
                                dp,
                                None,
                                sweep_budget,
                            )
                        })
                        .collect(),
                );
            }
            // Map (the base parameter row is the sweep itself).
            let (pname, values) = law_param(law, set.quick);
            for v in values {
                for c in set.map_factors() {
                    let mut s = scene.clone();
                    apply_param(law, &mut s, v);
                    singles.push(make_run(
                        set,
                        "map",
                        format!("map/{method}/{law}/p-{}-cfl-{}", label(v), label(c)),
                        method,
                        law,
                        s,
                        c,
                        dp,
                        Some((pname.to_string(), v)),
                        ms,
                    ));
                }
            }
            // Resolution: 3 particles across the mass, and dp/2.
            let c0 = default_cfl(method);
            for (tag, d) in [("coarse", width / 3.0), ("fine", dp / 2.0)] {
                singles.push(make_run(
                    set,
                    "resolution",
                    format!("resolution/{method}/{law}/{tag}"),
                    method,
                    law,
                    scene.clone(),
                    c0,
                    d,
                    Some((format!("dp ({tag})"), d)),
                    ms,
                ));
            }
        }
        // Extremes at the default factor.
        let c0 = default_cfl(method);
        let mut extremes: Vec<(&str, &str, &str, f64)> = vec![
            ("bingham", "viscosity", "viscosity (Pa s)", 1e6),
            (
                "drucker_prager",
                "friction_angle",
                "friction angle (deg), c = 0",
                0.0,
            ),
            (
                "drucker_prager",
                "friction_angle",
                "friction angle (deg), c = 0",
                45.0,
            ),
            (
                "drucker_prager",
                "young_modulus",
                "Young's modulus (Pa)",
                1e3,
            ),
            ("mohr_coulomb", "poisson_ratio", "Poisson's ratio", 0.49),
        ];
        if !set.quick {
            extremes.push((
                "drucker_prager",
                "young_modulus",
                "Young's modulus (Pa)",
                1e9,
            ));
            extremes.push(("bingham", "regularisation", "Papanastasiou m (s)", 1e5));
            extremes.push((
                "coulomb_yield",
                "friction_angle",
                "friction angle (deg), c = 0",
                20.0,
            ));
        }
        for (law, field, pname, v) in extremes {
            let (mut scene, dp, _) = law_scene(set, law)?;
            set_law(&mut scene, field, v);
            singles.push(make_run(
                set,
                "extreme",
                format!("extreme/{method}/{law}/{field}-{}", label(v)),
                method,
                law,
                scene,
                c0,
                dp,
                Some((pname.to_string(), v)),
                ms,
            ));
        }
        // At rest: water and sand columns, a fixed step count.
        for law in ["newtonian", "drucker_prager"] {
            let mut scene = read_scene(&set.stability_dir, "at-rest")?;
            if law == "drucker_prager" {
                let (_, _, r) = law_case(law);
                scene["materials"] = json!({"sand": {"density": 1800.0, "rheology": r}});
                scene["bodies"][0]["material"] = json!("sand");
                scene["bodies"][0]["phase"] = json!("soil");
            }
            let dp = scene["dp"].as_f64().unwrap_or(0.02);
            let steps = set.rest_steps();
            scene["end_time"] = json!(steps * estimate_dt(method, &scene, dp, c0));
            singles.push(make_run(
                set,
                "rest",
                format!("rest/{method}/{law}"),
                method,
                law,
                scene,
                c0,
                dp,
                None,
                f64::INFINITY,
            ));
        }
    }
    Ok(Plan { sweeps, singles })
}

/// Run one job through the binary and read its folder.
fn execute(bin: &Path, out: &Path, run: &Run) -> Outcome {
    let dir = out.join("runs").join(&run.id);
    let _ = std::fs::remove_dir_all(&dir);
    let mut outcome = Outcome {
        run: run.clone(),
        status: "error".into(),
        mode: String::new(),
        reason: String::new(),
        steps: 0,
        particles: 0,
        wall_s: 0.0,
        simulated_s: 0.0,
        max_energy_growth: 0.0,
        max_abs_energy_drift: 0.0,
        density_ratio: (f64::NAN, f64::NAN),
        max_depth_dp: 0.0,
        creep_m: None,
        final_rms_speed: None,
        nan_in_outputs: false,
    };
    if let Err(e) = std::fs::create_dir_all(&dir) {
        outcome.reason = format!("{}: {e}", dir.display());
        return outcome;
    }
    let scene_path = dir.join("scene.json");
    let text = serde_json::to_string_pretty(&run.scene).unwrap_or_default();
    if let Err(e) = std::fs::write(&scene_path, text) {
        outcome.reason = format!("{}: {e}", scene_path.display());
        return outcome;
    }
    let run_dir = dir.join("run");
    let res = Command::new(bin)
        .arg("run")
        .arg(&scene_path)
        .args([
            "--method",
            &run.method,
            "--no-vtk",
            "--threads",
            "1",
            "--out",
        ])
        .arg(&run_dir)
        .output();
    let o = match res {
        Ok(o) => o,
        Err(e) => {
            outcome.reason = format!("{}: {e}", bin.display());
            return outcome;
        }
    };
    let _ = std::fs::write(dir.join("stderr.log"), &o.stderr);
    // The per-run PNGs (~0.25 MB each, hundreds of runs) are not kept: `landslide plot DIR`
    // redraws them from the files that are.
    if let Ok(entries) = std::fs::read_dir(&run_dir) {
        for e in entries.flatten() {
            if e.path().extension().is_some_and(|x| x == "png") {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    let summary: Option<Value> = std::fs::read_to_string(run_dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    if o.status.code() == Some(2) {
        // The scene was refused (a factor or parameter outside the method's accepted range).
        outcome.status = "refused".into();
        outcome.reason = String::from_utf8_lossy(&o.stderr)
            .lines()
            .last()
            .unwrap_or("")
            .to_string();
        return outcome;
    }
    let Some(s) = summary else {
        let tail = String::from_utf8_lossy(&o.stderr);
        outcome.reason = format!(
            "exit {:?}: {}",
            o.status.code(),
            tail.lines().last().unwrap_or("")
        );
        return outcome;
    };
    let failed = s["failed"].as_bool().unwrap_or(false);
    outcome.status = if failed { "failed" } else { "stable" }.into();
    outcome.reason = s["stop_reason"].as_str().unwrap_or("").to_string();
    if failed {
        outcome.mode = classify(&outcome.reason).into();
    }
    outcome.steps = s["steps"].as_u64().unwrap_or(0);
    outcome.particles = s["particles"].as_u64().unwrap_or(0);
    outcome.wall_s = s["wall_time_s"].as_f64().unwrap_or(0.0);
    outcome.simulated_s = s["simulated_time_s"].as_f64().unwrap_or(0.0);
    if let Some(d) = s["probes"]["top"]["displacement_magnitude_m"].as_f64() {
        outcome.creep_m = Some(d);
    }
    // Energy log and NaN scan of the text outputs.
    for file in ["series.csv", "energy.csv"] {
        if let Ok(t) = std::fs::read_to_string(run_dir.join(file)) {
            let lower = t.to_lowercase();
            if lower.contains("nan") || lower.contains("inf") {
                outcome.nan_in_outputs = true;
            }
        }
    }
    if let Ok(e) = Series::read(run_dir.join("energy.csv")) {
        if let Some(g) = e.column("growth_fraction") {
            outcome.max_energy_growth = g
                .iter()
                .copied()
                .filter(|x| x.is_finite())
                .fold(f64::NEG_INFINITY, f64::max);
            outcome.max_abs_energy_drift = g
                .iter()
                .copied()
                .filter(|x| x.is_finite())
                .fold(0.0, |a, x| a.max(x.abs()));
        }
        let finite = |c: Option<Vec<f64>>| -> Vec<f64> {
            c.unwrap_or_default()
                .into_iter()
                .filter(|x| x.is_finite())
                .collect()
        };
        let lo = finite(e.column("min_density_ratio"));
        let hi = finite(e.column("max_density_ratio"));
        if !lo.is_empty() && !hi.is_empty() {
            outcome.density_ratio = (
                lo.iter().copied().fold(f64::INFINITY, f64::min),
                hi.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
        }
        outcome.max_depth_dp = finite(e.column("max_depth_dp"))
            .into_iter()
            .fold(0.0, f64::max);
    }
    if let Ok(sr) = Series::read(run_dir.join("series.csv")) {
        if let Some(v) = sr.column("rms_speed_moving_m_s") {
            outcome.final_rms_speed = v.last().copied().filter(|x| x.is_finite());
        }
    }
    outcome
}

/// Run the plan, two jobs at a time (each single-threaded); a sweep stops after its first
/// failure (larger factors fail too and would only cost time).
pub fn execute_plan(bin: &Path, set: &Settings, plan: Plan) -> Vec<Outcome> {
    enum Task {
        Sweep(Vec<Run>),
        Single(Run),
    }
    let mut tasks: Vec<Task> = plan.sweeps.into_iter().map(Task::Sweep).collect();
    tasks.extend(plan.singles.into_iter().map(Task::Single));
    let total: usize = tasks
        .iter()
        .map(|t| match t {
            Task::Sweep(v) => v.len(),
            Task::Single(_) => 1,
        })
        .sum();
    tasks.reverse();
    let queue = Mutex::new(tasks);
    let results = Mutex::new(Vec::new());
    let done = Mutex::new(0usize);
    let report = |o: &Outcome| {
        let mut d = done.lock().expect("counter");
        *d += 1;
        eprintln!(
            "[{}/~{total}] {} {}: {} {} ({:.1} s)",
            *d, o.run.id, o.run.method, o.status, o.mode, o.wall_s
        );
    };
    std::thread::scope(|sc| {
        for _ in 0..2 {
            sc.spawn(|| loop {
                let task = queue.lock().expect("queue").pop();
                let Some(task) = task else { break };
                match task {
                    Task::Sweep(runs) => {
                        for r in runs {
                            let o = execute(bin, &set.out, &r);
                            report(&o);
                            let stop = o.status != "stable";
                            results.lock().expect("results").push(o);
                            if stop {
                                break;
                            }
                        }
                    }
                    Task::Single(r) => {
                        let o = execute(bin, &set.out, &r);
                        report(&o);
                        results.lock().expect("results").push(o);
                    }
                }
            });
        }
    });
    let mut v = results.into_inner().expect("results");
    v.sort_by(|a, b| a.run.id.cmp(&b.run.id));
    v
}

/// Largest stable factor of a sweep and what the next factor did.
pub struct SweepResult {
    pub largest_stable: Option<f64>,
    pub first_failure: Option<(f64, String, String)>,
    pub wall_s: f64,
    pub case: String,
}

pub fn sweep_result(outcomes: &[Outcome], group: &str, method: &str, law: &str) -> SweepResult {
    let mut runs: Vec<&Outcome> = outcomes
        .iter()
        .filter(|o| o.run.group == group && o.run.method == method && o.run.law == law)
        .collect();
    runs.sort_by(|a, b| a.run.cfl.total_cmp(&b.run.cfl));
    let mut largest = None;
    let mut failure = None;
    let mut wall = 0.0;
    let mut case = String::new();
    for o in runs {
        case = o.run.case.clone();
        if o.status == "stable" {
            largest = Some(o.run.cfl);
            wall = o.wall_s;
        } else if o.status == "refused" {
            break;
        } else {
            let mode = if o.status == "failed" {
                o.mode.clone()
            } else {
                o.status.clone()
            };
            failure = Some((o.run.cfl, mode, o.reason.clone()));
            break;
        }
    }
    SweepResult {
        largest_stable: largest,
        first_failure: failure,
        wall_s: wall,
        case,
    }
}

fn fmt_param(p: &Option<(String, f64)>) -> String {
    p.as_ref()
        .map(|(n, v)| format!("{n} = {}", fmt_num(*v)))
        .unwrap_or_default()
}

fn fmt_num(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e4 || v.abs() < 1e-2) {
        format!("{v:.0e}")
    } else {
        format!("{v}")
    }
}

/// The markdown report.
pub fn markdown(outcomes: &[Outcome], set: &Settings, total_wall_s: f64) -> String {
    let mut md = String::new();
    let cmd = format!(
        "cargo run --release -p landslide-benchmarks -- stability{}{}",
        if set.quick { " --quick" } else { "" },
        set.rest_steps
            .map(|n| format!(" --rest-steps {n}"))
            .unwrap_or_default()
    );
    md.push_str("# Numerical stability: where each method and law holds\n\n");
    md.push_str(&format!(
        "Made by `{cmd}` ({} runs, {:.0} s wall on this machine, two single-threaded runs at a time). \
         Scenes: `benchmarks/stability/`; every run folder (with its `scene.json`, `summary.json`, \
         `series.csv`, `energy.csv`) is under `runs/`.\n\n",
        outcomes.len(),
        total_wall_s
    ));
    let sph = HealthLimits::for_method("sph");
    let mpm = HealthLimits::for_method("mpm");
    md.push_str(&format!(
        "A run is **stable** when none of the driver's per-step health checks fired \
         (`crates/core/src/health.rs`): NaN/inf in any field, a particle outside the domain, a \
         particle deeper than {} dp inside the terrain (MPM also has its own 0.5 dx check), ρ/ρ0 \
         outside [{}, {}] (MPM elastoplastic laws: [{}, {}], i.e. J in [{}, {}]), kinetic + \
         potential energy grown by more than {} % of E_kin(0) + M|g|H, or the time step \
         collapsing below {:e} × its initial value. The factor is `numerics.<method>.cfl` \
         (defaults: SPH 0.2, MPM 0.3; MPM's `viscous_cfl` is scaled with it from 0.125 at 0.3). \
         The sweep stops at the first failing factor; \"largest stable\" is the factor before \
         it. Runs marked † were shortened to a step budget of {} steps (estimated; sweeps: {}) \
         because their step is tiny (stiff or very viscous).\n\n",
        sph.penetration_dp,
        sph.density_ratio_min,
        sph.density_ratio_max,
        mpm.full_stress_density_ratio_min,
        mpm.full_stress_density_ratio_max,
        1.0 / mpm.full_stress_density_ratio_max,
        1.0 / mpm.full_stress_density_ratio_min,
        100.0 * sph.energy_growth,
        DT_COLLAPSE_FACTOR,
        set.max_steps(),
        set.sweep_steps()
    ));
    for method in METHODS {
        md.push_str(&format!(
            "## {} — time-step factor sweep\n\n",
            method.to_uppercase()
        ));
        md.push_str("| case | law | largest stable factor | first failing factor | failure mode | wall time at largest stable (s) | ρ/ρ0 range at largest stable | max energy growth / E_s at largest stable | first failure reason |\n|---|---|---|---|---|---|---|---|---|\n");
        let mut rows: Vec<(&str, &str, String)> =
            LAWS.iter().map(|l| ("sweep", *l, l.to_string())).collect();
        if method == "mpm" {
            rows.push((
                "sweep-usl",
                "newtonian",
                format!("newtonian, {MPM_WEAK_SCHEME_LABEL}"),
            ));
        }
        for (group, law, law_label) in rows {
            let r = sweep_result(outcomes, group, method, law);
            let (ff, mode, reason) = match &r.first_failure {
                Some((c, m, reason)) => (fmt_num(*c), m.clone(), reason.clone()),
                None => (
                    "none up to 1 (the largest factor the method accepts)".into(),
                    "—".into(),
                    String::new(),
                ),
            };
            let at = outcomes.iter().find(|o| {
                o.run.group == group
                    && o.run.method == method
                    && o.run.law == law
                    && Some(o.run.cfl) == r.largest_stable
            });
            let (range, growth) = at
                .map(|o| {
                    (
                        format!("{:.3}–{:.3}", o.density_ratio.0, o.density_ratio.1),
                        format!("{:+.2e}", o.max_energy_growth),
                    )
                })
                .unwrap_or_default();
            md.push_str(&format!(
                "| {} | {law_label} | {}{} | {ff} | {mode} | {:.2} | {range} | {growth} | {} |\n",
                r.case,
                r.largest_stable
                    .map(fmt_num)
                    .unwrap_or_else(|| "none (fails at 0.05)".into()),
                if at.is_some_and(|o| o.run.shortened) {
                    " †"
                } else {
                    ""
                },
                r.wall_s,
                reason.replace('|', "/")
            ));
        }
        md.push('\n');
    }
    // Other groups.
    for (group, title) in [
        (
            "map",
            "Parameter extremes × factor (the maps `map-<law>.png`)",
        ),
        (
            "extreme",
            "Further parameter extremes at the default factor",
        ),
        ("resolution", "Resolution extremes at the default factor"),
    ] {
        md.push_str(&format!("## {title}\n\n"));
        md.push_str("| method | law | parameter | factor | result | steps | particles | wall (s) | max energy growth / E_s | ρ/ρ0 range | max depth (dp) | reason |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        for o in outcomes.iter().filter(|o| o.run.group == group) {
            md.push_str(&format!(
                "| {} | {} | {} | {}{} | {} | {} | {} | {:.2} | {:+.2e} | {:.3}–{:.3} | {:.2} | {} |\n",
                o.run.method,
                o.run.law,
                fmt_param(&o.run.param),
                fmt_num(o.run.cfl),
                if o.run.shortened {
                    format!(" † (t_end {:.2e} s)", o.run.end_time)
                } else {
                    String::new()
                },
                if o.status == "failed" {
                    format!("failed: {}", o.mode)
                } else {
                    o.status.clone()
                },
                o.steps,
                o.particles,
                o.wall_s,
                o.max_energy_growth,
                o.density_ratio.0,
                o.density_ratio.1,
                o.max_depth_dp,
                if o.status == "stable" {
                    String::new()
                } else {
                    o.reason.replace('|', "/")
                }
            ));
        }
        md.push('\n');
    }
    md.push_str("## At rest: a settled column must stay settled\n\n");
    md.push_str("Creep bound (stated before the runs): the tracked top point moves less than 0.25 dp over the run, and the RMS speed of the column at the end is below 1 % of √(g·dp), the speed scale of a one-spacing disturbance (4.4e-3 m/s for dp = 0.02 m). Mass balance: particles are never removed, and none may be lost (left the domain).\n\n");
    md.push_str("| method | material | steps | simulated (s) | creep of top point (m) | creep / dp | final RMS speed (m/s) | max abs(E − E0) / E_s | within bound | wall (s) |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for o in outcomes.iter().filter(|o| o.run.group == "rest") {
        let creep = o.creep_m.unwrap_or(f64::NAN);
        let vrms = o.final_rms_speed.unwrap_or(f64::NAN);
        let ok = o.status == "stable"
            && creep < 0.25 * o.run.dp
            && vrms < 0.01 * (9.81 * o.run.dp).sqrt();
        md.push_str(&format!(
            "| {} | {} | {} | {:.3} | {:.3e} | {:.3} | {:.3e} | {:.2e} | {} | {:.1} |\n",
            o.run.method,
            if o.run.law == "newtonian" {
                "water"
            } else {
                "sand (Drucker–Prager)"
            },
            o.steps,
            o.simulated_s,
            creep,
            creep / o.run.dp,
            vrms,
            o.max_abs_energy_drift,
            if ok { "yes" } else { "NO" },
            o.wall_s
        ));
    }
    md.push('\n');
    let nan: Vec<&str> = outcomes
        .iter()
        .filter(|o| o.nan_in_outputs)
        .map(|o| o.run.id.as_str())
        .collect();
    md.push_str(&format!(
        "## NaN in outputs\n\nRuns with a NaN or inf in `series.csv` or `energy.csv`: {}. \
         (The failure snapshot `vtk/failed_step_<n>.vtu` of a stopped run holds the bad state on purpose.)\n",
        if nan.is_empty() {
            "none".to_string()
        } else {
            nan.join(", ")
        }
    ));
    md
}

const GREEN: RGBColor = RGBColor(44, 160, 44);
const RED: RGBColor = RGBColor(214, 39, 40);
const GREY: RGBColor = RGBColor(120, 120, 120);

/// Stable/unstable map of one law: factor × parameter, SPH and MPM side by side. The
/// parameter's base value row comes from the sweep.
pub fn draw_map(outcomes: &[Outcome], law: &str, set: &Settings, path: &Path) -> Result<()> {
    register_font();
    let (pname, mut values) = law_param(law, set.quick);
    let base = base_value(law);
    if !values.contains(&base) {
        values.push(base);
    }
    values.sort_by(f64::total_cmp);
    let root = BitMapBackend::new(path, (1100, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let root = root
        .titled(
            &format!(
                "{law}: stable (green o) / failed (red x, mode) over time-step factor × {pname}"
            ),
            ("sans-serif", 18),
        )
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let panels = root.split_evenly((1, 2));
    for (panel, method) in panels.iter().zip(METHODS) {
        let pts: Vec<(f64, usize, &Outcome)> = outcomes
            .iter()
            .filter(|o| o.run.method == method && o.run.law == law)
            .filter_map(|o| {
                let v = match (&o.run.group[..], &o.run.param) {
                    ("map", Some((_, v))) => *v,
                    ("sweep", None) => base,
                    _ => return None,
                };
                let k = values.iter().position(|x| *x == v)?;
                Some((o.run.cfl, k, o))
            })
            .collect();

        let mut chart = ChartBuilder::on(panel)
            .caption(method.to_uppercase(), ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(90)
            .build_cartesian_2d(0.0f64..1.08, -0.5f64..(values.len() as f64 - 0.5))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        let vals = values.clone();
        chart
            .configure_mesh()
            .x_desc("time-step factor (numerics.cfl)")
            .y_desc(pname)
            .y_labels(values.len() * 2 + 1)
            .y_label_formatter(&move |y| {
                let k = y.round();
                if (y - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < vals.len() {
                    value_label(vals[k as usize])
                } else {
                    String::new()
                }
            })
            .x_labels(12)
            .light_line_style(WHITE.mix(0.0))
            .x_label_formatter(&|x| format!("{x:.1}"))
            .draw()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        for (c, k, o) in &pts {
            let y = *k as f64;
            if o.status == "stable" {
                chart
                    .draw_series(std::iter::once(Circle::new((*c, y), 6, GREEN.filled())))
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
            } else {
                let col = if o.status == "failed" { RED } else { GREY };
                chart
                    .draw_series(std::iter::once(Cross::new((*c, y), 7, col.stroke_width(3))))
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
                let m = if o.status == "failed" {
                    o.mode.clone()
                } else {
                    o.status.clone()
                };
                chart
                    .draw_series(std::iter::once(Text::new(
                        m,
                        (*c * 1.05, y + 0.12),
                        ("sans-serif", 11).into_font().color(&col),
                    )))
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
            }
        }
    }
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}

/// Map row label: the values, with the dam break's dry-bed sweep scene (no water layer) as −1.
fn value_label(v: f64) -> String {
    if v == DRY_BED {
        "1, dry bed".into()
    } else {
        fmt_num(v)
    }
}

/// Row of the water map for the sweep's dam break (no water layer; ratio 1).
const DRY_BED: f64 = -1.0;

/// The law's base value of its map parameter (the sweep's scene).
fn base_value(law: &str) -> f64 {
    match law {
        "newtonian" => DRY_BED,
        "bingham" => 50.0,
        "herschel_bulkley" => 100.0,
        "coulomb_yield" => 30.0,
        "mohr_coulomb" => 2e6,
        _ => 0.3,
    }
}

/// Energy growth (E − E0)/E_s against time for the given runs.
/// `show_bound`: keep the health bound in view (for the at-rest runs it would squash the
/// drift to a flat line).
pub fn draw_energy(
    curves: &[(String, PathBuf)],
    title: &str,
    show_bound: bool,
    path: &Path,
) -> Result<()> {
    register_font();
    let mut data: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (name, file) in curves {
        if let Ok(s) = Series::read(file) {
            if let (Some(t), Some(g)) = (s.column("time_s"), s.column("growth_fraction")) {
                let pts: Vec<(f64, f64)> = t
                    .into_iter()
                    .zip(g)
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .collect();
                if !pts.is_empty() {
                    data.push((name.clone(), pts));
                }
            }
        }
    }
    let tmax = data
        .iter()
        .flat_map(|d| d.1.iter().map(|p| p.0))
        .fold(1e-6, f64::max);
    let (lo, mut hi) = data
        .iter()
        .flat_map(|d| d.1.iter().map(|p| p.1))
        .fold((-0.01f64, 0.01f64), |(a, b), y| (a.min(y), b.max(y)));
    // Keep the health bound in view.
    let bound = HealthLimits::default().energy_growth;
    if show_bound {
        hi = hi.max(1.2 * bound);
    }
    // A run that lost all its energy does not squash the others.
    let lo = lo.max(-1.0);
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let root = BitMapBackend::new(path, (900, 540)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..tmax, lo..hi)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("(E_kin + E_pot − E0) / (E_kin(0) + M|g|H)")
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let bound_line = if show_bound {
        vec![(0.0, bound), (tmax, bound)]
    } else {
        Vec::new()
    };
    chart
        .draw_series(LineSeries::new(bound_line, RED.stroke_width(1)))
        .map_err(|e| anyhow::anyhow!("{e}"))?
        .label(format!("health bound +{:.0} %", 100.0 * bound))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RED));
    let palette = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
    ];
    for (k, (name, pts)) in data.iter().enumerate() {
        let col = palette[k % palette.len()];
        chart
            .draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))
            .map_err(|e| anyhow::anyhow!("{e}"))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], col.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerLeft)
        .draw()
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}

/// The whole suite: plan, run, write the report and the PNGs.
pub fn run_suite(set: &Settings, landslide: Option<&Path>) -> Result<()> {
    let bin = find_landslide(landslide).map_err(anyhow::Error::msg)?;
    std::fs::create_dir_all(&set.out)?;
    // The run folders are this suite's own: stale ones from another plan would be misread.
    let runs = set.out.join("runs");
    if runs.is_dir() {
        std::fs::remove_dir_all(&runs).with_context(|| runs.display().to_string())?;
    }
    let wall = std::time::Instant::now();
    let plan = plan(set)?;
    let outcomes = execute_plan(&bin, set, plan);
    let total = wall.elapsed().as_secs_f64();
    let md = markdown(&outcomes, set, total);
    let md_path = set.out.join("stability.md");
    std::fs::write(&md_path, md)?;
    println!("wrote {}", md_path.display());
    std::fs::write(
        set.out.join("stability.json"),
        serde_json::to_string_pretty(&outcomes)?,
    )?;
    for law in LAWS {
        let p = set.out.join(format!("map-{law}.png"));
        draw_map(&outcomes, law, set, &p)?;
        println!("wrote {}", p.display());
    }
    let energy_file = |o: &Outcome| set.out.join("runs").join(&o.run.id).join("run/energy.csv");
    for method in METHODS {
        let c0 = default_cfl(method);
        let curves: Vec<(String, PathBuf)> = outcomes
            .iter()
            .filter(|o| o.run.group == "sweep" && o.run.method == method && o.run.cfl == c0)
            .map(|o| (format!("{} ({})", o.run.law, o.run.case), energy_file(o)))
            .collect();
        let p = set.out.join(format!("energy-drift-{method}.png"));
        draw_energy(
            &curves,
            &format!(
                "{}: energy drift at the default factor {c0}",
                method.to_uppercase()
            ),
            true,
            &p,
        )?;
        println!("wrote {}", p.display());
    }
    let curves: Vec<(String, PathBuf)> = outcomes
        .iter()
        .filter(|o| o.run.group == "rest")
        .map(|o| (format!("{} {}", o.run.method, o.run.law), energy_file(o)))
        .collect();
    let p = set.out.join("energy-drift-at-rest.png");
    draw_energy(
        &curves,
        &format!(
            "At rest: energy drift of a settled column (health bound +{:.0} %, off the scale)",
            100.0 * HealthLimits::default().energy_growth
        ),
        false,
        &p,
    )?;
    println!("wrote {}", p.display());
    // The measured limits, in the form of health.rs's table.
    let mut limits = BTreeMap::new();
    for method in METHODS {
        for law in LAWS {
            if let Some(c) = sweep_result(&outcomes, "sweep", method, law).largest_stable {
                limits.insert((method, law), c);
            }
        }
    }
    println!("measured limits (for landslide_core::health::MEASURED_STABLE_CFL):");
    for ((m, l), c) in limits {
        println!("    (\"{m}\", \"{l}\", {c}),");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use landslide_core::validate::{load_scene_str, SceneSource};

    fn settings(quick: bool) -> Settings {
        Settings {
            quick,
            rest_steps: None,
            stability_dir: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("stability"),
            out: std::env::temp_dir(),
        }
    }

    #[test]
    fn every_planned_scene_validates_and_every_law_is_swept_from_0_05_to_1() {
        for quick in [true, false] {
            let set = settings(quick);
            let plan = plan(&set).unwrap();
            // 6 laws × 2 methods, plus MPM's weak-scheme sweep.
            assert_eq!(plan.sweeps.len(), 13);
            for sweep in &plan.sweeps {
                assert_eq!(sweep.first().unwrap().cfl, 0.05);
                assert_eq!(sweep.last().unwrap().cfl, 1.0);
                assert!(sweep.windows(2).all(|w| w[0].cfl < w[1].cfl));
            }
            for law in LAWS {
                for method in METHODS {
                    assert!(
                        plan.sweeps
                            .iter()
                            .any(|s| s[0].law == law && s[0].method == method),
                        "{method} {law}"
                    );
                }
            }
            for run in plan.sweeps.iter().flatten().chain(plan.singles.iter()) {
                let text = serde_json::to_string(&run.scene).unwrap();
                let src = SceneSource::new(format!("{}/scene.json", run.id), &set.stability_dir);
                if let Err(e) = load_scene_str(&text, &src) {
                    panic!("{e}");
                }
                assert!(run.end_time > 0.0, "{}", run.id);
            }
        }
    }

    #[test]
    fn every_health_reason_has_its_failure_mode() {
        for (reason, mode) in [
            ("non-finite stress at particle id 3", "NaN/inf"),
            (
                "particle id 2 left the domain at [5000.0000, 0.0000]",
                "left domain",
            ),
            (
                "particle id 1 is inside the terrain by 1.2e-1 m (bound 1e-1 m = 1 dp)",
                "penetration",
            ),
            (
                "particle id 1 penetrated the terrain by 1.0e-2 m",
                "penetration",
            ),
            (
                "density ratio rho/rho0 = 2.1 out of [0.5, 2] at particle id 6",
                "density/J range",
            ),
            (
                "volume out of range at particle id 8: -8.6e-4",
                "density/J range",
            ),
            (
                "kinetic + potential energy grew by 1e1 J without a source",
                "energy growth",
            ),
            ("time step collapsed to 1e-12 s", "dt collapse"),
            ("something else", "other"),
        ] {
            assert_eq!(classify(reason), mode, "{reason}");
        }
    }
}
