//! The two soil-and-water cases as scene files: paper 000's submarine sand slide and its wave
//! (Rzadkiewicz et al. 1997), and paper 002's underwater sand-column collapse. Every number is
//! from the paper (cited beside it) or marked **assumed** here and in
//! `benchmarks/cases/ASSUMPTIONS.md`. Written by `landslide-benchmarks generate-cases` with
//! the paper cases of [`crate::cases`]; the same test keeps the files equal to this module.
//!
//! Coordinates: `x` along the tank, `y` up; still water to `y = level`.

use serde_json::{json, Value};

/// Paper 000: Rzadkiewicz et al. (1997) submarine sand slide on a 45° slope.
///
/// Geometry (paper 000 gives only the sand density; the tank is the one the public codes use
/// for this experiment: GPUSPH's SubmarineLandslide problem, 4 m × 1.6 m water, 0.65 m × 0.65 m
/// sand, 45° chute; Thetis' Assier-Rzadkiewicz example: bed 0.1 m below the surface for
/// x ≤ 0, the 45° slope y = 1.5 − x down to the flat bottom at x = 1.5, tank x ∈ [−1, 3], sand
/// x ∈ [0, 0.65] up to 0.1 m below the surface, sediment fraction 0.58 of ρ_s = 2650).
pub mod rzadkiewicz {
    use super::*;

    /// Still-water level above the flat bottom (m).
    pub const LEVEL: f64 = 1.6;
    /// Sand saturated density (paper 000: ρ = 1950 kg/m³).
    pub const SAND_DENSITY: f64 = 1950.0;
    /// Porosity: 1 − 0.58 (Thetis' sediment fraction) = 0.42; with ρ_s = 2650 this gives
    /// ρ_sat = 1957, within 0.4 % of the paper's 1950.
    pub const POROSITY: f64 = 0.42;
    /// Hydraulic conductivity (m/s) of a medium sand: **assumed** 1e-3 (the experiment's
    /// sand is not described beyond its density; 1e-4…1e-2 is the range of clean sands).
    pub const CONDUCTIVITY: f64 = 1e-3;
    /// Default resolution: 65 particles along the sand's legs.
    pub const DP: f64 = 0.01;

    fn scene(name: &str, description: &str, sand_law: Value) -> Value {
        json!({
            "name": name,
            "description": description,
            "dimension": 2,
            "gravity": [0.0, -9.81],
            "dp": DP,
            "domain": { "min": [-1.1, -0.1], "max": [3.1, 2.6] },
            "materials": {
                "water": { "density": 1000.0, "rheology": { "law": "newtonian", "viscosity": 0.001 } },
                "sand": {
                    "density": SAND_DENSITY,
                    "pore_water": { "porosity": POROSITY, "hydraulic_conductivity": CONDUCTIVITY },
                    "rheology": sand_law
                }
            },
            // The right triangle on the slope: hypotenuse on the bed, top 0.1 m below the
            // surface, vertical face (0.65 m) towards the deep water.
            "bodies": [{ "name": "sand", "shape": { "triangle": { "vertices": [[0.0, 1.5], [0.65, 1.5], [0.65, 0.85]] } },
                         "material": "sand", "phase": "soil" }],
            "water": { "material": "water", "level": LEVEL, "region": { "min": [-1.0, 0.0], "max": [3.0, 2.5] } },
            // Tank walls and bed in one polyline, material on its left: left wall, shelf,
            // 45° slope, flat bottom, right wall (walls 0.9 m above the still water).
            "boundaries": [{ "name": "tank", "geometry": { "polyline": { "points":
                [[-1.0, 2.5], [-1.0, 1.5], [0.0, 1.5], [1.5, 0.0], [3.0, 0.0], [3.0, 2.5]] } },
                "contact": "no_slip" }],
            "end_time": 1.0,
            "output": { "interval": 0.05 },
            // The wave keeps moving after the slide stops: run to the end time.
            "rest": { "enabled": false },
            "probes": {
                "direction": [1.0, 0.0],
                "materials": ["sand"],
                "tracked": [ { "name": "toe", "initial_position": [0.65, 0.85] },
                             { "name": "top", "initial_position": [0.0, 1.5] } ],
                "gauges": [ { "name": "x=0.5", "position": [0.5] }, { "name": "x=1.0", "position": [1.0] },
                            { "name": "x=1.5", "position": [1.5] }, { "name": "x=2.0", "position": [2.0] },
                            { "name": "x=2.5", "position": [2.5] } ],
                // Paper 000 Fig. 3 compares the wave profile at 0.8 s.
                "free_surface": { "times": [0.4, 0.8], "bin": 0.02, "x_range": [-1.0, 3.0] }
            }
        })
    }

    /// Paper 000's first model: Herschel–Bulkley–Papanastasiou with m = 100, n = 2 (paper);
    /// τ_y = 100 Pa and μ = 1 Pa·sⁿ **assumed** (the paper chose them by a parametric study it
    /// does not print).
    pub fn hbp() -> Value {
        let mut v = scene(
            "rzadkiewicz-2d",
            "Submarine sand slide on a 45 deg slope and the wave it raises (paper 000, Rzadkiewicz et al. 1997): \
             saturated sand rho = 1950 kg/m3 as a Herschel-Bulkley-Papanastasiou fluid (m = 100, n = 2; \
             yield stress 100 Pa and consistency 1 assumed), water 1.6 m deep, free-surface profiles at 0.4 and 0.8 s. \
             See benchmarks/cases/ASSUMPTIONS.md.",
            json!({ "law": "herschel_bulkley", "yield_stress": 100.0, "consistency": 1.0,
                    "flow_index": 2.0, "regularisation": 100.0 }),
        );
        // SPH: Verlet (one force pass a step) instead of the symplectic default: at dp 0.02
        // the trough at 0.4 s / 0.8 s and the crest at 0.8 s agree to 0.4 % / 0.4 % / 0.1 %
        // with the symplectic run at 1.7 times the speed (crates/sph/WATER_RESULTS.md). Not
        // for the Coulomb variant: its cohesionless sand has no viscosity where p′ ≤ 0 and
        // blows up under Verlet at dp 0.02 (t = 0.35 s), while the symplectic run reaches 1 s.
        v["numerics"] = json!({ "sph": { "integrator": "verlet" } });
        v
    }

    /// Paper 000's second model: its Coulomb yield criterion τ = c + σ′ tanφ with "typical"
    /// soil values: c = 0 and φ = 30° **assumed** for a loose saturated sand.
    pub fn coulomb() -> Value {
        scene(
            "rzadkiewicz-coulomb-2d",
            "Paper 000's submarine sand slide with its Coulomb yield criterion tau = c + sigma' tan(phi) on the \
             effective stress: c = 0, phi = 30 deg assumed (typical loose saturated sand), Papanastasiou m = 100; \
             otherwise as rzadkiewicz-2d. See benchmarks/cases/ASSUMPTIONS.md.",
            json!({ "law": "coulomb_yield", "cohesion": 0.0, "friction_angle": 30.0,
                    "regularisation": 100.0, "max_viscosity": 500.0 }),
        )
    }

    pub fn reference(case: &str) -> Value {
        json!({
            "case": case,
            "source": "paper 000 (DualSPHysics sediment model), test of the HBP model on Rzadkiewicz et al. (1997)",
            "metrics": {},
            "notes": "Paper 000 shows a particle snapshot and the free-surface profile at 0.8 s against the \
                      experiment (its Figs. 2-3) without printing numbers, and no measured profile is stored \
                      anywhere this project can reach: results are self-convergence of the trough amplitude \
                      and position across resolutions, and the sensitivity to the assumed parameters. To \
                      compare with the experiment a reader needs the measured eta(x) at 0.4 s and 0.8 s \
                      (Rzadkiewicz et al. 1997, Fig. 8)."
        })
    }
}

/// Paper 002 §3: the underwater sand-column collapse (Table 1: porosity 0.4, buoyant density
/// 1368 kg/m³, φ = 33°, E = 2000 kPa, ν = 0.3; box 50 × 25 × 50 cm, column L = 7.5 cm,
/// H = 15 cm against the baffle; sliding distance 19.2 cm measured, 19.1 cm simulated; at rest
/// by t = 5 s).
pub mod submerged_column {
    use super::*;

    pub const L: f64 = 0.075;
    pub const H: f64 = 0.15;
    pub const BOX: f64 = 0.5;
    /// Water depth **assumed** 0.25 m: the paper writes "the water depth is kept at 10 cm to
    /// make sure the whole collapse process occurs under water" beside a 15 cm column; only
    /// 10 cm of water above the column's top keeps the whole collapse under water.
    pub const LEVEL: f64 = 0.25;
    /// ρ_sat **assumed** = the printed buoyant density + ρ_w = 1368 + 1000 = 2368 kg/m³
    /// (taking Table 1's label at its word; the grains would then be 3280 kg/m³, heavy for a
    /// silty sand: ASSUMPTIONS.md gives the other reading and the sensitivity).
    pub const DENSITY: f64 = 2368.0;
    pub const POROSITY: f64 = 0.4;
    /// Hydraulic conductivity **assumed** 1e-4 m/s (silty sand: 1e-6…1e-4).
    pub const CONDUCTIVITY: f64 = 1e-4;
    /// 30 particles across the column's width.
    pub const DP: f64 = 0.0025;

    pub fn scene() -> Value {
        json!({
            "name": "submerged-column-2d",
            "description": "Underwater sand-column collapse (paper 002 section 3): column 7.5 cm x 15 cm against the \
                left wall of a 50 cm box, fully submerged (water 25 cm deep, assumed), Mohr-Coulomb sand \
                phi = 33 deg, E = 2 MPa, nu = 0.3, porosity 0.4, effective stress; sliding distance 19.2 cm \
                measured, 19.1 cm by the paper's MPM. See benchmarks/cases/ASSUMPTIONS.md.",
            "dimension": 2,
            "gravity": [0.0, -9.81],
            "dp": DP,
            "domain": { "min": [-0.02, -0.02], "max": [BOX + 0.02, BOX + 0.02] },
            "materials": {
                "water": { "density": 1000.0, "rheology": { "law": "newtonian", "viscosity": 0.001 } },
                "sand": {
                    "density": DENSITY,
                    "pore_water": { "porosity": POROSITY, "hydraulic_conductivity": CONDUCTIVITY },
                    "rheology": { "law": "mohr_coulomb", "young_modulus": 2.0e6, "poisson_ratio": 0.3,
                                  "cohesion": 0.0, "friction_angle": 33.0, "dilatancy_angle": 0.0 }
                }
            },
            "bodies": [{ "name": "column", "shape": { "box": { "min": [0.0, 0.0], "max": [L, H] } },
                         "material": "sand", "phase": "soil" }],
            "water": { "material": "water", "level": LEVEL, "region": { "min": [0.0, 0.0], "max": [BOX, BOX] } },
            // The box: floor and walls; wall friction μ = 0.4 assumed (sand on acrylic,
            // δ ≈ 22°; the paper does not give it).
            "boundaries": [{ "name": "box", "geometry": { "container": { "min": [0.0, 0.0], "max": [BOX, BOX], "open_top": true } },
                             "contact": { "friction": { "coefficient": 0.4 } } }],
            "end_time": 5.0,
            "output": { "interval": 0.05 },
            "rest": { "enabled": true, "speed_m_s": 0.002, "hold_time_s": 0.2, "min_time_s": 0.5 },
            "probes": {
                "direction": [1.0, 0.0],
                "materials": ["sand"],
                "tracked": [ { "name": "top-corner", "initial_position": [L, H] } ],
                "free_surface": { "times": [0.5, 1.0], "bin": 0.01 }
            }
        })
    }

    pub fn reference() -> Value {
        json!({
            "case": "submerged-column-2d",
            "source": "paper 002 section 3.3, Fig. 4",
            "metrics": {
                "runout_m": { "field": 0.192, "paper_sim": 0.191,
                              "source": "paper 002: sliding distance 19.2 cm measured, 19.1 cm simulated (Fig. 4)" },
                "sliding_time_s": { "paper_sim": 5.0, "approximate": true,
                                    "source": "paper 002: final equilibrium reached at t = 5.0 s (Fig. 3)" }
            },
            "notes": "The paper's sliding distance is the travel of the deposit's front from the column's foot; \
                      the suite compares runout_m (front travel of the sand)."
        })
    }
}

/// The generated files of this module: (path relative to `benchmarks/`, JSON).
pub fn generated_files() -> Vec<(String, Value)> {
    vec![
        ("cases/rzadkiewicz-2d.json".into(), rzadkiewicz::hbp()),
        (
            "cases/rzadkiewicz-coulomb-2d.json".into(),
            rzadkiewicz::coulomb(),
        ),
        (
            "cases/submerged-column-2d.json".into(),
            submerged_column::scene(),
        ),
        (
            "reference/rzadkiewicz-2d.json".into(),
            rzadkiewicz::reference("rzadkiewicz-2d"),
        ),
        (
            "reference/rzadkiewicz-coulomb-2d.json".into(),
            rzadkiewicz::reference("rzadkiewicz-coulomb-2d"),
        ),
        (
            "reference/submerged-column-2d.json".into(),
            submerged_column::reference(),
        ),
    ]
}
