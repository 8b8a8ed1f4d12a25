//! Per-material set-up: each material's EOS, sound speed and law parameters (viscosity cap,
//! negligible viscous stress), the walls' material, and the hydrostatic start.
//!
//! Sound speed c0: the P-wave speed of elastoplastic laws, the EOS's own `sound_speed` if it
//! fixes one, else `coefsound·√(|g| H)` with H the height of the moving material. In a scene
//! with saturated soil every EOS phase (water and EOS soils) takes one sound speed, the
//! largest of these over all materials: the time step is bounded by the largest anyway
//! (`dt ∝ h/c_max`), so it costs nothing and keeps each phase's relative compression
//! p/(ρ0 c²) at or below what its own choice would give.

use crate::numerics::{DensityDiffusion, SphNumerics};
use crate::stress::LawParams;
use landslide_core::scene::{Material, Scene, SceneError};
use landslide_core::{OptionalColumns, ParticleStore, Phase};
use landslide_rheology::{Eos, PressureSource, Rheology};
use nalgebra::{Matrix3, SVector};

/// EOS and sound speed of one material (the last entry is the walls').
#[derive(Clone, Copy, Debug)]
pub(super) struct MatParams {
    pub rho0: f64,
    pub c0: f64,
    pub eos: Eos,
    pub full_stress: bool,
    /// Fourtakas hydrostatic factor ρ0/c0² (0 with Molteni).
    pub khyd: f64,
    /// Saturated soil in a multiphase scene: its laws read the effective stress (the pore
    /// pressure is added to the total pressure of full-stress laws, subtracted from the EOS
    /// pressure of pressure-dependent EOS laws).
    pub pore: bool,
}

impl MatParams {
    /// Pressure of a particle of this material: −tr σ/3 for full-stress laws (σ = 0 when the
    /// store has no stress column), the EOS at density `rho` for the others.
    #[inline]
    pub fn pressure(&self, rho: f64, stress: Option<&Matrix3<f64>>) -> f64 {
        if self.full_stress {
            stress.map_or(0.0, |s| -s.trace() / 3.0)
        } else {
            self.eos.pressure(rho, self.rho0, self.c0)
        }
    }

    /// Density at pressure `p` (inverse EOS).
    pub fn density_at(&self, p: f64) -> f64 {
        self.eos.density(p, self.rho0, self.c0)
    }
}

/// The scene's materials as the solver uses them.
#[derive(Clone, Debug)]
pub(super) struct Materials {
    /// EOS and sound speed per material, then the walls' entry (index `wall`).
    pub params: Vec<MatParams>,
    /// Law parameters per material (no walls' entry).
    pub laws: Vec<LawParams>,
    /// Material names (no walls' entry).
    pub names: Vec<String>,
    pub wall: usize,
    /// The material of most moving particles: the walls take its density and index.
    pub major: usize,
    /// Largest sound speed (the walls' c0).
    pub c_max: f64,
    /// H of `coefsound·√(|g| H)`.
    pub height_scale: f64,
    /// Any full-stress (elastoplastic) law.
    pub any_full_stress: bool,
    /// Any EOS law with a non-negligible viscous stress.
    pub any_eos_viscous: bool,
    /// Viscous stresses left out as negligible, in words (the plan's `skipped`).
    pub skipped: Vec<String>,
    /// The scene has saturated soil (and so water): soil and water as two phases.
    pub multiphase: bool,
    /// Multiphase: the one sound speed of the EOS phases, and the rule it came from.
    pub common_sound_speed: Option<f64>,
    /// Multiphase: artificial viscosity α of each material (empty otherwise; the pass then
    /// uses the scene's one α).
    pub alpha: Vec<f64>,
}

impl Materials {
    /// Parameters of every material of `scene` for smoothing length `h`.
    pub fn new<const D: usize>(
        scene: &Scene<D>,
        store: &ParticleStore<D>,
        num: &SphNumerics,
        h: f64,
    ) -> Result<Self, SceneError> {
        let file = scene.file_label.as_str();
        let height_scale = num
            .height_scale
            .unwrap_or_else(|| moving_height(store, &scene.gravity, scene.dp));
        let c_auto = num.coefsound * (scene.gravity.norm() * height_scale).sqrt();
        let multiphase = scene.has_saturated_soil();
        let common_sound_speed = multiphase.then(|| {
            scene
                .materials
                .iter()
                .map(|m| own_sound_speed::<D>(m, c_auto))
                .fold(0.0, f64::max)
        });
        let mut params = Vec::new();
        let mut laws = Vec::new();
        let (mut any_full_stress, mut any_eos_viscous) = (false, false);
        let mut skipped = Vec::new();
        for m in scene.materials.iter() {
            let (mut mp, law, skip) = material::<D>(m, num, h, c_auto, common_sound_speed, file)?;
            mp.pore = multiphase && m.pore_water.is_some();
            any_full_stress |= mp.full_stress;
            any_eos_viscous |= !mp.full_stress && law.active;
            skipped.extend(skip);
            params.push(mp);
            laws.push(law);
        }
        // Walls: the material of most moving particles gives ρ0; the stiffest c0.
        let major = majority_material(store, scene.materials.len(), file)?;
        let c_max = params.iter().map(|m| m.c0).fold(0.0, f64::max);
        let wall = params.len();
        params.push(MatParams {
            rho0: params[major].rho0,
            c0: c_max,
            eos: Eos::default(),
            full_stress: false,
            khyd: 0.0,
            pore: false,
        });
        Ok(Self {
            params,
            laws,
            names: scene.materials.iter().map(|m| m.name.clone()).collect(),
            wall,
            major,
            c_max,
            height_scale,
            any_full_stress,
            any_eos_viscous,
            skipped,
            multiphase,
            common_sound_speed,
            alpha: Vec::new(),
        })
    }

    /// Multiphase scenes: each material's artificial viscosity. The scene's
    /// `artificial_viscosity` for all when it sets one; else each phase its own default, 0.1
    /// for elastoplastic soil (Bui et al. 2008) and 0.01 for water and EOS soils
    /// (DualSPHysics). With one α = 0.1 for the whole scene (the single-phase soil default)
    /// the water had ν_art = α h c0/8 ≈ 6.5e-3 m²/s at dp = 0.01, 6500 times its viscosity: a
    /// sand face at 50° under water crept at 2 mm/s instead of sliding. Between two materials
    /// the pass takes the harmonic mean of their α, as of their viscosities.
    pub fn set_phase_artificial_viscosity(&mut self, num: &SphNumerics, alpha_set: bool) {
        if !self.multiphase {
            return;
        }
        self.alpha = self.params[..self.laws.len()]
            .iter()
            .map(|mp| match (alpha_set, mp.full_stress) {
                (true, _) => num.alpha(),
                (false, true) => SphNumerics::SOIL_ARTIFICIAL_VISCOSITY,
                (false, false) => SphNumerics::WATER_ARTIFICIAL_VISCOSITY,
            })
            .collect();
    }

    /// Parameters of particle `i`'s material (the walls' entry for a wall particle).
    #[inline]
    pub fn of(&self, phase: &[Phase], material: &[u16], i: usize) -> &MatParams {
        if phase[i] == Phase::Boundary {
            &self.params[self.wall]
        } else {
            &self.params[material[i] as usize]
        }
    }

    /// Moving particle of a full-stress (elastoplastic) law.
    #[inline]
    pub fn is_full_stress(&self, phase: Phase, material: u16) -> bool {
        phase != Phase::Boundary && self.params[material as usize].full_stress
    }

    /// The store's optional columns: the stress for full-stress laws, the plastic state as
    /// long as the longest of theirs.
    pub fn optional_columns(&self) -> OptionalColumns {
        let state_len = self
            .laws
            .iter()
            .filter(|l| l.source == PressureSource::FullStress)
            .map(|l| l.state_len)
            .max()
            .unwrap_or(0);
        OptionalColumns {
            stress: self.any_full_stress,
            plastic_state_len: state_len,
            ..Default::default()
        }
    }

    /// Hydrostatic start for EOS materials: ρ from p = ρ0 g (z_top − z) by inverting the EOS.
    /// Wall particles get the pressure of the majority material at their height (zero above
    /// its top), so the dynamic boundary starts in equilibrium instead of letting the fluid
    /// sink into it during the first acoustic periods.
    pub fn hydrostatic_density<const D: usize>(
        &self,
        store: &mut ParticleStore<D>,
        gravity: &SVector<f64, D>,
        dp: f64,
    ) {
        let (mats, wall_mat, major) = (&self.params, self.wall, self.major);
        let g = gravity.norm();
        let up = up_direction(gravity);
        let mut top = vec![f64::NEG_INFINITY; mats.len()];
        for i in store.moving_indices() {
            let k = store.material[i] as usize;
            top[k] = top[k].max(store.position[i].dot(&up) + 0.5 * dp);
        }
        for i in 0..store.len() {
            let z = store.position[i].dot(&up);
            let rho = if store.phase[i] == Phase::Boundary {
                if mats[major].full_stress {
                    continue;
                }
                let p = (mats[major].rho0 * g * (top[major] - z)).max(0.0);
                mats[wall_mat].density_at(p)
            } else {
                let mp = &mats[store.material[i] as usize];
                if mp.full_stress {
                    continue;
                }
                mp.density_at(mp.rho0 * g * (top[store.material[i] as usize] - z))
            };
            store.density[i] = rho;
            store.volume[i] = store.mass[i] / rho;
        }
    }
}

/// Unit vector against gravity (zero without gravity).
fn up_direction<const D: usize>(gravity: &SVector<f64, D>) -> SVector<f64, D> {
    let g = gravity.norm();
    if g > 0.0 {
        -gravity / g
    } else {
        SVector::zeros()
    }
}

/// Height of the moving material: its extent along gravity, + one dp (centres sit half a
/// spacing inside the body on both ends).
fn moving_height<const D: usize>(
    store: &ParticleStore<D>,
    gravity: &SVector<f64, D>,
    dp: f64,
) -> f64 {
    let up = up_direction(gravity);
    let (lo, hi) = store
        .moving_indices()
        .map(|i| store.position[i].dot(&up))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), z| {
            (a.min(z), b.max(z))
        });
    (hi - lo + dp).max(dp)
}

/// The sound speed a material takes on its own: the elastic P-wave speed of full-stress laws,
/// the EOS's own sound speed, or `c_auto` = coefsound·√(gH).
fn own_sound_speed<const D: usize>(m: &Material, c_auto: f64) -> f64 {
    if Rheology::<D>::pressure_source(&m.law) == PressureSource::FullStress {
        Rheology::<D>::p_wave_speed(&m.law, m.density).unwrap_or(c_auto)
    } else {
        m.eos.fixed_sound_speed().unwrap_or(c_auto)
    }
}

/// One material's EOS and law parameters, and the note for the plan's `skipped` when its
/// viscous stress is negligible. c0: the elastic wave speed of full-stress laws, the EOS's
/// own sound speed, or `c_auto` = coefsound·√(gH); EOS laws take `common` when it is given
/// (multiphase scenes).
fn material<const D: usize>(
    m: &Material,
    num: &SphNumerics,
    h: f64,
    c_auto: f64,
    common: Option<f64>,
    file: &str,
) -> Result<(MatParams, LawParams, Option<String>), SceneError> {
    if !(m.density.is_finite() && m.density > 0.0) {
        return Err(SceneError::new(
            file,
            format!("materials.{}.density", m.name),
            "expected a positive density",
        ));
    }
    let source = Rheology::<D>::pressure_source(&m.law);
    let full_stress = source == PressureSource::FullStress;
    // SPH evaluates rate (EOS) laws twice a symplectic step with no per-particle state, so a
    // rate law that accumulates plastic strain (`coulomb_yield` with `softening`) would index
    // a state it was never given; MPM runs it.
    if !full_stress && Rheology::<D>::state_len(&m.law) > 0 {
        return Err(SceneError::new(
            file,
            format!("materials.{}.rheology.softening", m.name),
            "softening of a rate law (coulomb_yield) is not supported by SPH (MPM runs it): \
             remove `softening` or use mohr_coulomb / drucker_prager",
        ));
    }
    let c0 = match common {
        Some(c) if !full_stress => c,
        _ => own_sound_speed::<D>(m, c_auto),
    };
    if !(c0.is_finite() && c0 > 0.0) {
        return Err(SceneError::new(
            file,
            format!("materials.{}", m.name),
            "sound speed is not positive (gravity zero and no sound_speed in the EOS?)",
        ));
    }
    let khyd = if num.density_diffusion == DensityDiffusion::Fourtakas {
        m.density / (c0 * c0)
    } else {
        0.0
    };
    let eta_max = Rheology::<D>::max_apparent_viscosity(&m.law);
    // Viscous stress below 1 % of the artificial viscosity's equivalent dynamic
    // viscosity ρ0 α h c0 / 8 (Monaghan 2005) changes nothing measurable: skip it.
    let nu_art = m.density * num.alpha() * h * c0 / 8.0;
    let negligible = !full_stress && num.alpha() > 0.0 && eta_max < 0.01 * nu_art;
    let skip = negligible.then(|| {
        format!(
            "viscous stress of material {} ({} Pa·s < 1 % of the artificial viscosity's {:.3e} Pa·s)",
            m.name, eta_max, nu_art
        )
    });
    let eta_cap = if num.viscosity_cap_factor > 0.0 {
        num.viscosity_cap_factor * 0.125 * m.density * h * c0 / num.cfl
    } else {
        f64::INFINITY
    };
    let mp = MatParams {
        rho0: m.density,
        c0,
        eos: m.eos,
        full_stress,
        khyd,
        pore: false,
    };
    let law = LawParams {
        law: m.law.clone(),
        source,
        state_len: Rheology::<D>::state_len(&m.law),
        eta_cap,
        active: !negligible,
    };
    Ok((mp, law, skip))
}

/// The material of most moving particles (the lowest index among equals).
fn majority_material<const D: usize>(
    store: &ParticleStore<D>,
    materials: usize,
    file: &str,
) -> Result<usize, SceneError> {
    let mut counts = vec![0usize; materials];
    for i in store.moving_indices() {
        if let Some(c) = counts.get_mut(store.material[i] as usize) {
            *c += 1;
        } else {
            return Err(SceneError::new(
                file,
                "bodies",
                "particle with an unknown material index",
            ));
        }
    }
    Ok((0..counts.len())
        .max_by_key(|&k| (counts[k], std::cmp::Reverse(k)))
        .unwrap_or(0))
}
