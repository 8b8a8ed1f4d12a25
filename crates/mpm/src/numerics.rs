//! `numerics.mpm`: every MPM-specific setting of a scene, all defaulted.
//!
//! Parsed from the scene's `numerics.mpm` JSON value (`null` or absent = all defaults) with
//! unknown fields rejected; a bad field is reported as `numerics.mpm.<field>`.

pub use crate::periodic::PeriodicSpec;
use landslide_core::scene::SceneError;
use serde::Deserialize;

/// Shape functions `N_i(x_p)` (tensor products of 1D functions).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// Piecewise linear hat functions (support one cell each side; cell-crossing noise).
    Linear,
    /// Uniform GIMP (Bardenhagen & Kober 2004), particle half-width `dp/2` fixed. Default
    /// (the only shape that passes every verification test; crate docs and README).
    Gimp,
    /// Quadratic B-spline (Steffen et al. 2008), C¹: no cell-crossing error, but its support
    /// reaches 1.5 cells past a wall node, so node-imposed walls act on a thicker layer
    /// (measured: K0 column and Bingham channel fail; README).
    QuadraticBspline,
}

/// When the velocity gradient for the stress update is taken (Sulsky et al. 1995; Nairn 2003).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// Update stress last: after G2P the particle momenta are mapped again to the grid and
    /// the gradient is taken from those velocities (more dissipative of null-space noise). Default.
    Musl,
    /// Update stress last with the gradient from the updated grid velocities directly.
    Usl,
}

/// Particle-velocity update in G2P.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Transfer {
    /// `v_p ← θ (v_p + Σ N_i Δv_i) + (1 − θ) Σ N_i v_i` with θ = `flip_fraction`.
    FlipPic,
    /// Affine particle-in-cell (Jiang et al. 2015): particles carry `C_p`; θ is unused.
    Apic,
}

/// What local damping acts on (`numerics.mpm.damping_on`).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DampingOn {
    /// Each grid node's force (internal + gravity) against its velocity, before the update:
    /// Anura3D's and FLAC's place, paper 002's runs. Default.
    Nodes,
    /// Each point's acceleration over the step (after G2P) against its velocity: the quantity
    /// SPH damps per particle, so both methods apply the rule to the same motion.
    Points,
}

/// Initial stress of the full-stress (elastoplastic) materials.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum InitialStress {
    /// Start from σ = 0 (the body sags under gravity, oscillates, and settles if damped).
    Zero,
    /// Geostatic K0 stress: σ_v = overburden weight per area above the point, σ_h = K0 σ_v.
    /// Default when gravity is non-zero.
    Geostatic,
}

/// Every MPM setting (scene path `numerics.mpm`).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct MpmNumerics {
    /// Grid cell size (m). Default: `dp · particles_per_direction`.
    pub cell_size: Option<f64>,
    /// Material points per cell per direction used for the default cell size. Default 2.
    pub particles_per_direction: usize,
    /// Shape functions. Default `gimp`.
    pub shape: ShapeKind,
    /// USL or MUSL. Default `musl`.
    pub scheme: Scheme,
    /// FLIP/PIC blend or APIC. Default `flip_pic` (see the crate docs for the measurement).
    pub transfer: Transfer,
    /// FLIP fraction θ of the blend (1 = pure FLIP, 0 = pure PIC). Default 0.999: the PIC
    /// share is lost every step, so at the small time steps of stiff or viscous materials
    /// 0.99–0.995 already over-damps (measured in the README: granular runout −35 %, Bingham
    /// profile error 7–14 %, a block that should stop still creeping).
    pub flip_fraction: f64,
    /// Courant number C in `dt = C·dx/(c_p + |v|max)`. Default 0.3.
    pub cfl: f64,
    /// Factor of the viscous bound `dt ≤ C_ν ρ dx²/η_max`. Default 0.125.
    pub viscous_cfl: f64,
    /// EOS laws without a fixed sound speed: `c0 = factor · max(√(2 g H), |v0|max)` with H the
    /// vertical extent of the material. Default 10 (SPH practice: 10–20 × the expected top
    /// speed keeps density errors near 1 %).
    pub sound_speed_factor: f64,
    /// Local (Cundall) damping α in `f_i ← f_i − α |f_i| sign(v_i)` per component. Default 0.
    pub damping: f64,
    /// What the damping acts on: `nodes` (default) or `points` (see [`DampingOn`] and the
    /// README's "Damping" for what each takes off `mediterranean-2d`).
    pub damping_on: DampingOn,
    /// Initial stress of full-stress materials. Default `geostatic` (zero when gravity is zero).
    pub initial_stress: Option<InitialStress>,
    /// Override K0 for the geostatic stress. Default: measured from the law's own response
    /// to a uniaxial strain increment (ν/(1 − ν) for an isotropic elastic range).
    pub k0: Option<f64>,
    /// Grid nodes closer than `contact_distance · dx` to a free-slip or frictional boundary (or
    /// behind it) get the boundary's contact condition. Default 1.0.
    pub contact_distance: f64,
    /// Grid nodes closer than `no_slip_distance · dx` to a no-slip boundary (or on or behind
    /// it) are held at zero velocity. Default 0: only the nodes on the surface or behind it
    /// (no slip holds every node of its band whatever the approach, so a band in front of a
    /// sloping terrain glues a whole layer of material to it; see [`crate::contact`]).
    pub no_slip_distance: f64,
    /// A point deeper than `penetration_tolerance · dx` behind a boundary stops the run
    /// (`StepError::Penetration`); shallower ones are projected back onto the surface. Default 0.5.
    pub penetration_tolerance: f64,
    /// Volume change of equation-of-state materials averaged over each grid cell (mean of
    /// `det(I + dt L)` and of the EOS pressure, weighted by point volume; one pressure per
    /// cell, as Q1-P0 elements / the volumetric strain smoothing of Anura3D). Default (absent):
    /// per material, on when the cell acoustic Reynolds number `Re = ρ0 c0 dx / η_max ≤ 100`,
    /// i.e. when viscosity damps cell-scale motion at ≥ 1 % of its acoustic frequency
    /// (Bingham and HBP soils, whose at-rest viscosity is μ + τy m). Measured: stable for the
    /// paper-001 soil at Re 0.9, 1.9, 7.1 (aso-lab-2d at dp 1.5 and 3, aso-bridge-2d at
    /// dp 7); water (hydrostatic-2d, Re ≈ 1.8·10⁶) is not; the threshold 100 is a choice
    /// inside that gap, not a measured edge. Why on there: without it a no-slip terrain that
    /// is not a grid line locks the nearly incompressible layer on it (crate docs). Why not for thin fluids: one
    /// pressure per cell leaves the points' motion inside a cell without pressure stiffness,
    /// and with no viscosity to damp it that motion grows (measured: water at rest in a
    /// no-slip tank, hydrostatic-2d, peak speed 0.36 m/s after 5 s against 0.11 without).
    pub volumetric_smoothing: Option<bool>,
    /// Linear bulk-viscosity coefficient b1 of the volumetrically smoothed EOS materials: the
    /// cell pressure gets `q = −b1 ρ0 c0 dx ε̇_v` with `ε̇_v` the cell's volumetric strain rate
    /// (artificial bulk viscosity, von Neumann & Richtmyer 1950, Wilkins 1980 J. Comput. Phys.
    /// 36; the linear term of Anura3D's bulk viscosity damping and of LS-DYNA's, whose default
    /// is 0.06). Default 1.0; 0 switches it off. Only smoothed materials get it (other EOS
    /// materials, e.g. water in a tank, and elastoplastic laws are unchanged). Why 1 and not
    /// 0.06: c0 of a weakly compressible soil is numerical (10 × the free-fall speed), so its
    /// acoustic modes carry no physics; measured on aso-bridge-2d (README), points at the
    /// sparse front ring with J ± 4–6 % and pressures ± 10–40 MPa and are flung at up to
    /// 109 m/s unless b1 ≳ 1 (b1 = 0.06 and 0.4 still blew up at dp 1.75).
    pub bulk_viscosity: f64,
    /// Steps between reorderings of the particle store by grid cell (memory locality). Default 50.
    pub reorder_interval: usize,
    /// Bulk modulus K_w of the water (Pa) in a scene with saturated soil (pore water and free
    /// water alike; ignored elsewhere). Default (absent): the larger of the free water's EOS
    /// bulk modulus ρ_w c0² and 20 max(n M′) over the saturated soils (M′ the skeleton's
    /// P-wave modulus), so the pore water carries ≥ 95 % of a one-dimensional undrained load
    /// ([`crate::water::default_bulk_modulus`]; real water, 2.2·10⁹ Pa, makes the step 10–100×
    /// smaller for no change in the drained or consolidating response: README, "Water").
    pub water_bulk_modulus: Option<f64>,
    /// Free water as its own grid field, meeting the saturated soil through the interface
    /// condition, exchanging water with the pores (`crate::water::interface`) and, where the
    /// soil closes over it, keeping the pores' pressure (`crate::water::equalise`). Default
    /// false: free and pore water share one water field (the formulation up to d3cd0af). Not
    /// yet the default: measured (crates/mpm/WATER_RESULTS.md, dp 0.005), submerged-column-2d
    /// now runs to 3 s with it (before the pressure exchange it stopped at 1.41 s, a free-water
    /// point closed over by the sand expanded to ρ0/2), but its runout at 1.5 s is 0.138 m
    /// against 0.170 m with the shared field and 0.192 m measured by paper 002.
    pub free_water_field: bool,
    /// One periodic direction (default none): `{"axis": 0, "min": 0.0, "max": 0.3}`, the
    /// shape of `numerics.sph.periodic`. Points leaving at one end re-enter at the other and
    /// the grid wraps its node indices along the axis (`crate::periodic`); the period must be
    /// a whole number of grid cells, at least four, inside the domain. Not with saturated soil.
    pub periodic: Option<PeriodicSpec>,
}

impl Default for MpmNumerics {
    fn default() -> Self {
        Self {
            cell_size: None,
            particles_per_direction: 2,
            shape: ShapeKind::Gimp,
            scheme: Scheme::Musl,
            transfer: Transfer::FlipPic,
            flip_fraction: 0.999,
            cfl: 0.3,
            viscous_cfl: 0.125,
            sound_speed_factor: 10.0,
            damping: 0.0,
            damping_on: DampingOn::Nodes,
            initial_stress: None,
            k0: None,
            contact_distance: 1.0,
            no_slip_distance: 0.0,
            penetration_tolerance: 0.5,
            volumetric_smoothing: None,
            bulk_viscosity: 1.0,
            reorder_interval: 50,
            water_bulk_modulus: None,
            free_water_field: false,
            periodic: None,
        }
    }
}

impl MpmNumerics {
    /// Parse and check `numerics.mpm`; errors name the field as `numerics.mpm.<field>`.
    pub fn from_value(value: &serde_json::Value, file: &str) -> Result<Self, SceneError> {
        let n: MpmNumerics = if value.is_null() {
            MpmNumerics::default()
        } else {
            serde_path_to_error::deserialize(value.clone()).map_err(|e| {
                let p = e.path().to_string();
                let path = if p == "." || p.is_empty() {
                    "numerics.mpm".to_string()
                } else {
                    format!("numerics.mpm.{p}")
                };
                SceneError::new(file, path, e.into_inner().to_string())
            })?
        };
        n.check(file)?;
        Ok(n)
    }

    fn check(&self, file: &str) -> Result<(), SceneError> {
        let bad = |field: &str, msg: String| {
            Err(SceneError::new(file, format!("numerics.mpm.{field}"), msg))
        };
        if let Some(h) = self.cell_size {
            if !(h.is_finite() && h > 0.0) {
                return bad("cell_size", format!("expected a positive length, got {h}"));
            }
        }
        if self.particles_per_direction == 0 || self.particles_per_direction > 8 {
            return bad(
                "particles_per_direction",
                format!("expected 1..=8, got {}", self.particles_per_direction),
            );
        }
        if !(0.0..=1.0).contains(&self.flip_fraction) {
            return bad(
                "flip_fraction",
                format!("expected 0..=1, got {}", self.flip_fraction),
            );
        }
        if !(self.cfl > 0.0 && self.cfl <= 1.0) {
            return bad("cfl", format!("expected 0 < cfl <= 1, got {}", self.cfl));
        }
        if !(self.viscous_cfl > 0.0 && self.viscous_cfl <= 0.5) {
            return bad(
                "viscous_cfl",
                format!("expected 0 < viscous_cfl <= 0.5, got {}", self.viscous_cfl),
            );
        }
        if !(self.sound_speed_factor.is_finite() && self.sound_speed_factor > 0.0) {
            return bad(
                "sound_speed_factor",
                format!(
                    "expected a positive factor, got {}",
                    self.sound_speed_factor
                ),
            );
        }
        if !(0.0..1.0).contains(&self.damping) {
            return bad(
                "damping",
                format!("expected 0 <= damping < 1, got {}", self.damping),
            );
        }
        if let Some(k0) = self.k0 {
            if !(k0.is_finite() && k0 > 0.0) {
                return bad("k0", format!("expected a positive ratio, got {k0}"));
            }
        }
        if !(self.contact_distance.is_finite() && self.contact_distance >= 0.0) {
            return bad(
                "contact_distance",
                format!(
                    "expected a non-negative multiple of dx, got {}",
                    self.contact_distance
                ),
            );
        }
        if !(self.no_slip_distance.is_finite() && self.no_slip_distance >= 0.0) {
            return bad(
                "no_slip_distance",
                format!(
                    "expected a non-negative multiple of dx, got {}",
                    self.no_slip_distance
                ),
            );
        }
        if !(self.penetration_tolerance.is_finite() && self.penetration_tolerance > 0.0) {
            return bad(
                "penetration_tolerance",
                format!(
                    "expected a positive multiple of dx, got {}",
                    self.penetration_tolerance
                ),
            );
        }
        if !(self.bulk_viscosity.is_finite() && self.bulk_viscosity >= 0.0) {
            return bad(
                "bulk_viscosity",
                format!(
                    "expected a non-negative coefficient, got {}",
                    self.bulk_viscosity
                ),
            );
        }
        if self.reorder_interval == 0 {
            return bad("reorder_interval", "expected at least 1".to_string());
        }
        if let Some(k) = self.water_bulk_modulus {
            if !(k.is_finite() && k > 0.0) {
                return bad(
                    "water_bulk_modulus",
                    format!(
                        "expected a positive bulk modulus in Pa, got {}",
                        landslide_core::scene::compact_number(k)
                    ),
                );
            }
        }
        if let Some(p) = self.periodic {
            if !(p.min.is_finite() && p.max.is_finite() && p.max > p.min) {
                return bad("periodic", "expected finite min < max (m)".to_string());
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn null_is_all_defaults() {
        let n = MpmNumerics::from_value(&serde_json::Value::Null, "s.json").unwrap();
        assert_eq!(n, MpmNumerics::default());
    }

    #[test]
    fn unknown_and_bad_fields_name_their_path() {
        let v = serde_json::json!({"cfl": 0.2, "shpae": "linear"});
        let e = MpmNumerics::from_value(&v, "s.json").unwrap_err();
        assert!(e.path.starts_with("numerics.mpm"), "{e}");
        assert!(e.message.contains("shpae"), "{e}");
        let v = serde_json::json!({"shape": "cubic"});
        let e = MpmNumerics::from_value(&v, "s.json").unwrap_err();
        assert_eq!(e.path, "numerics.mpm.shape");
        let v = serde_json::json!({"flip_fraction": 1.5});
        let e = MpmNumerics::from_value(&v, "s.json").unwrap_err();
        assert_eq!(e.path, "numerics.mpm.flip_fraction");
        for bad in [0.0, -2.2e9] {
            let v = serde_json::json!({ "water_bulk_modulus": bad });
            let e = MpmNumerics::from_value(&v, "s.json").unwrap_err();
            assert_eq!(e.path, "numerics.mpm.water_bulk_modulus", "{e}");
            let line = e.to_string();
            assert!(
                !line.contains('\n')
                    && line.starts_with(
                        "s.json: numerics.mpm.water_bulk_modulus: expected a positive bulk modulus"
                    ),
                "{line}"
            );
        }
        let v = serde_json::json!({ "water_bulk_modulus": "stiff" });
        let e = MpmNumerics::from_value(&v, "s.json").unwrap_err();
        assert_eq!(e.path, "numerics.mpm.water_bulk_modulus", "{e}");
        let v = serde_json::json!({ "water_bulk_modulus": 2.2e9 });
        assert_eq!(
            MpmNumerics::from_value(&v, "s.json")
                .unwrap()
                .water_bulk_modulus,
            Some(2.2e9)
        );
        let v = serde_json::json!({"shape": "gimp", "scheme": "usl", "transfer": "apic"});
        let n = MpmNumerics::from_value(&v, "s.json").unwrap();
        assert_eq!(
            (n.shape, n.scheme, n.transfer),
            (ShapeKind::Gimp, Scheme::Usl, Transfer::Apic)
        );
    }
}
