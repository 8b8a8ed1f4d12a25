//! Geostatic (K0) initial stress for the full-stress materials, so that a slope starts from
//! the weight of its overburden instead of from zero stress (Potts & Zdravković 1999, §"K0
//! procedure"; the same stage Anura3D runs before its dynamic phase, paper 002).
//!
//! For a point with ĝ the unit gravity direction:
//! `σ_v = −|g| (Σ_{q above p in its column} m_q + m_p/2) / A_col` (compression negative),
//! `σ = σ_v [K0 I + (1 − K0) ĝĝᵀ]` (3×3; in 2D plane strain σ_zz = K0 σ_v, which is the
//! elastic plane-strain value ν(σ_xx + σ_yy) when K0 = ν/(1 − ν)).
//! Columns are the seeding lattice lines of width dp along gravity, A_col = dp^(D−1).
//!
//! K0 defaults to the law's own response to a uniaxial-strain increment along ĝ,
//! `K0 = Δσ_h/Δσ_v`, which is ν/(1 − ν) for an isotropic elastic range (and the active
//! pressure ratio if that increment already yields).
//!
//! Free water of an equation-of-state law starts hydrostatic ([`set_hydrostatic_water`]).
//!
//! [`set_initial_stress`] is the solver's set-up step that applies it to the store; in a scene
//! with saturated soil [`set_two_phase_initial_state`] replaces it: hydrostatic pore and free
//! water pressure under the still-water level and Terzaghi's effective stress
//! `σ′_v = σ_v + p_w` from the same overburden (WATER.md, "Initial state").

use crate::materials::MaterialModel;
use crate::numerics::{InitialStress, MpmNumerics};
use crate::water::{Carrier, TwoPhase};
use landslide_core::overburden::overburden_pressure;
use landslide_core::scene::{Scene, SceneError};
use landslide_core::ParticleStore;
use landslide_rheology::{k0_stress, measured_k0, PressureSource};
use nalgebra::{Matrix3, SVector};

/// The initial stress the scene asks for: `numerics.mpm.initial_stress`, by default geostatic
/// when gravity is non-zero.
pub fn initial_stress_kind<const D: usize>(scene: &Scene<D>, num: &MpmNumerics) -> InitialStress {
    num.initial_stress.unwrap_or(if scene.gravity.norm() > 0.0 {
        InitialStress::Geostatic
    } else {
        InitialStress::Zero
    })
}

/// Whether the geostatic stress is set: asked for, under gravity, and some full-stress material
/// to set it on.
pub fn is_set<const D: usize>(
    scene: &Scene<D>,
    num: &MpmNumerics,
    models: &[MaterialModel],
) -> bool {
    let any_full = models
        .iter()
        .any(|m| m.source == PressureSource::FullStress);
    initial_stress_kind(scene, num) == InitialStress::Geostatic
        && any_full
        && scene.gravity.norm() > 0.0
}

/// Set the geostatic K0 stress (and the pressure −tr σ/3) of every full-stress point when
/// [`is_set`]; the store's stress column must be allocated. Returns the K0 used per
/// full-stress material (`numerics.mpm.k0`, else [`measured_k0`]), empty when nothing was set.
pub fn set_initial_stress<const D: usize>(
    scene: &Scene<D>,
    num: &MpmNumerics,
    models: &[MaterialModel],
    store: &mut ParticleStore<D>,
) -> Result<Vec<(String, f64)>, SceneError> {
    if !is_set(scene, num, models) {
        return Ok(Vec::new());
    }
    let g_hat = scene.gravity / scene.gravity.norm();
    let (k0s, used) = k0_per_material(scene, num, models)?;
    let sv = overburden(&store.position, &store.mass, &scene.gravity, scene.dp);
    let stress = store.stress.as_mut().expect("allocated by the solver");
    for i in 0..sv.len() {
        let m = store.material[i] as usize;
        if models[m].source == PressureSource::FullStress {
            stress[i] = k0_stress(sv[i], k0s[m], &g_hat);
            store.pressure[i] = -stress[i].trace() / 3.0;
        }
    }
    Ok(used)
}

/// The hydrostatic start of free water (one-phase scenes): under the geostatic initial state
/// every water point of an equation-of-state law gets `p = −σ_v` from the overburden of its
/// lattice column (`ρ0 g d` for water alone), the density the EOS gives at that pressure,
/// `ρ = EOS⁻¹(p)`, and the volume `V = m/ρ`, so its pressure is the weight above it from the
/// first step. Starting at p = 0 instead, the column falls onto its own compression and rings
/// by ±ρgH (measured before: RMS pressure error 15–53 % of ρgH after 1 s, issue 13). SPH starts
/// the same way (`numerics.sph.hydrostatic_init`). Returns the number of points set.
pub fn set_hydrostatic_water<const D: usize>(
    scene: &Scene<D>,
    num: &MpmNumerics,
    models: &[MaterialModel],
    store: &mut ParticleStore<D>,
) -> usize {
    if initial_stress_kind(scene, num) != InitialStress::Geostatic || scene.gravity.norm() == 0.0 {
        return 0;
    }
    let is_eos_water = |i: usize, st: &ParticleStore<D>| {
        st.phase[i] == landslide_core::Phase::Water
            && models[st.material[i] as usize].source == PressureSource::EquationOfState
    };
    if !(0..store.len()).any(|i| is_eos_water(i, store)) {
        return 0;
    }
    let sv = overburden(&store.position, &store.mass, &scene.gravity, scene.dp);
    let mut set = 0;
    for (i, &s_v) in sv.iter().enumerate() {
        if !is_eos_water(i, store) {
            continue;
        }
        let m = &models[store.material[i] as usize];
        let p = -s_v;
        let rho = m.eos.density(p, m.rho0, m.c0);
        store.density[i] = rho;
        store.volume[i] = store.mass[i] / rho;
        store.pressure[i] = p;
        if let Some(stress) = store.stress.as_mut() {
            stress[i] = -Matrix3::identity() * p;
        }
        set += 1;
    }
    set
}

/// K0 of every material (`numerics.mpm.k0`, else [`measured_k0`] for a full-stress law, 1 for
/// the others) and the list of the full-stress ones, `(name, K0)`, for the report.
#[allow(clippy::type_complexity)]
fn k0_per_material<const D: usize>(
    scene: &Scene<D>,
    num: &MpmNumerics,
    models: &[MaterialModel],
) -> Result<(Vec<f64>, Vec<(String, f64)>), SceneError> {
    let g_hat = scene.gravity / scene.gravity.norm();
    let mut used = Vec::new();
    let mut k0s = Vec::with_capacity(models.len());
    for m in models {
        let k0 = match num.k0 {
            Some(k) => k,
            None if m.source == PressureSource::FullStress => {
                measured_k0::<D>(&m.law, m.rho0, &g_hat).ok_or_else(|| {
                    SceneError::new(
                        &scene.file_label,
                        "numerics.mpm.k0",
                        format!(
                            "cannot measure K0 from law {} of material {}: set numerics.mpm.k0",
                            m.law.name(),
                            m.name
                        ),
                    )
                })?
            }
            None => 1.0,
        };
        k0s.push(k0);
        if m.source == PressureSource::FullStress {
            used.push((m.name.clone(), k0));
        }
    }
    Ok((k0s, used))
}

/// The still-water level of a two-phase scene: the water fill's `level`, else the top of the
/// points that carry water (their highest centre + dp/2).
pub fn still_water_level<const D: usize>(
    scene: &Scene<D>,
    water: &TwoPhase,
    store: &ParticleStore<D>,
) -> f64 {
    scene.still_water_level().unwrap_or_else(|| {
        (0..store.len())
            .filter(|&i| {
                !matches!(
                    water.carrier(store.phase[i], store.material[i]),
                    Carrier::Dry
                )
            })
            .map(|i| store.position[i][D - 1] + 0.5 * scene.dp)
            .fold(f64::NEG_INFINITY, f64::max)
    })
}

/// Whether a two-phase scene starts from the geostatic state: asked for and under gravity.
pub fn is_set_two_phase<const D: usize>(scene: &Scene<D>, num: &MpmNumerics) -> bool {
    initial_stress_kind(scene, num) == InitialStress::Geostatic && scene.gravity.norm() > 0.0
}

/// The initial state of a two-phase scene (saturated soil, free water, dry soil), when
/// [`is_set_two_phase`]; otherwise everything starts at zero stress and zero pore pressure.
///
/// * Pore and free-water pressure hydrostatic under the still-water level h (the water fill's
///   `level`; without a fill, the top of the water-carrying points):
///   `p_w = ρ_w |g| (h − z)₊` (z the last coordinate).
/// * Total vertical stress σ_v from the overburden of each point's lattice column (the same
///   column sum as the dry K0 procedure: water above the soil and the soil above the point).
/// * Saturated points: Terzaghi's effective stress `σ′_v = σ_v + p_w` (tension positive; under
///   still water `−ρ′ g d`, d the depth below the soil surface), then `σ′ = σ′_v [K0 I + (1 −
///   K0) ĝĝᵀ]` for an elastoplastic law; an EOS law's skeleton pressure `p′ = −σ′_v`
///   (isotropic: its deviator is memoryless). Their `pressure` is the mean effective stress.
/// * Water points: `σ = −p_w I`, `pressure = p_w`.
/// * Dry points: as in [`set_initial_stress`] (total stress, K0).
///
/// Returns the K0 used per full-stress material (as [`set_initial_stress`]).
pub fn set_two_phase_initial_state<const D: usize>(
    scene: &Scene<D>,
    num: &MpmNumerics,
    models: &[MaterialModel],
    water: &TwoPhase,
    store: &mut ParticleStore<D>,
) -> Result<Vec<(String, f64)>, SceneError> {
    if !is_set_two_phase(scene, num) {
        return Ok(Vec::new());
    }
    let g = scene.gravity.norm();
    let g_hat = scene.gravity / g;
    let (k0s, used) = k0_per_material(scene, num, models)?;
    let sv = overburden(&store.position, &store.mass, &scene.gravity, scene.dp);
    let carries_water = |i: usize| {
        !matches!(
            water.carrier(store.phase[i], store.material[i]),
            Carrier::Dry
        )
    };
    let level = water.level;
    let rho_w = water.water_density;
    let mut pore = vec![0.0; store.len()];
    for (i, p) in pore.iter_mut().enumerate() {
        if carries_water(i) {
            *p = rho_w * g * (level - store.position[i][D - 1]).max(0.0);
        }
    }
    let stress = store.stress.as_mut().expect("allocated by the solver");
    for i in 0..sv.len() {
        let m = store.material[i] as usize;
        let full = models[m].source == PressureSource::FullStress;
        match water.carrier(store.phase[i], store.material[i]) {
            Carrier::Water => {
                stress[i] = -Matrix3::identity() * pore[i];
                store.pressure[i] = pore[i];
            }
            Carrier::Saturated(_) => {
                let effective = (sv[i] + pore[i]).min(0.0);
                if full {
                    stress[i] = k0_stress(effective, k0s[m], &g_hat);
                    store.pressure[i] = -stress[i].trace() / 3.0;
                } else {
                    stress[i] = Matrix3::identity() * effective;
                    store.pressure[i] = -effective;
                }
            }
            Carrier::Dry => {
                if full {
                    stress[i] = k0_stress(sv[i], k0s[m], &g_hat);
                    store.pressure[i] = -stress[i].trace() / 3.0;
                }
            }
        }
    }
    store
        .pore_pressure
        .as_mut()
        .expect("allocated by the solver")
        .copy_from_slice(&pore);
    Ok(used)
}

/// Vertical stress σ_v (negative) of every point from the overburden of its lattice column
/// ([`landslide_core::overburden`], shared with SPH).
fn overburden<const D: usize>(
    position: &[SVector<f64, D>],
    mass: &[f64],
    gravity: &SVector<f64, D>,
    dp: f64,
) -> Vec<f64> {
    overburden_pressure(position, mass, |_| true, gravity, dp)
        .into_iter()
        .map(|p| -p)
        .collect()
}
