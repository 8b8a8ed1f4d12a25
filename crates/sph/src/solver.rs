//! `Sph<D>`: assembly from the scene, the named stages of a step, and the time-step rule.

use crate::kernel::Kernel;
use crate::kernel::{Cubic, KernelKind, Wendland};
use crate::numerics::{BoundaryModel, DensityDiffusion, Integrator, SphNumerics};
use crate::pass::{delta, interact, Deriv, PassInput, PassParams, Pd};
use crate::stress::{
    artificial_stress, smooth_stress, update_eos_laws, update_full_stress_laws, wall_pair_stress,
    LawParams,
};
use crate::walls::{wall_points, WallContact};
use landslide_core::geometry::Boundary;
use landslide_core::neighbour::{CellList, NeighbourList, Periodic};
use landslide_core::scene::{ContactSpec, Scene, SceneError};
use landslide_core::{MethodReport, OptionalColumns, ParticleStore, Phase, Solver, StepError};
use landslide_rheology::{Eos, PressureSource, Rheology};
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

/// One named stage of a step (the list is built once from the scene).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Cell list, sort particles by cell (store permuted), neighbour lists.
    Bin,
    /// Pressure from the EOS (or −tr σ/3), and the per-particle inputs of the pass.
    Pressure,
    /// Artificial stress of full-stress laws (tensile-instability remedy).
    ArtificialStress,
    /// Interaction pass; `grad` = also the velocity gradient.
    Interact { grad: bool },
    /// Symplectic predictor (half step).
    Predict,
    /// Constitutive update with the velocity gradient of the last pass.
    Constitutive,
    /// Symplectic corrector.
    Correct,
    /// Verlet update.
    Verlet,
    /// Shepard smoothing of the mean stress (every `stress_smoothing_interval` steps) and of
    /// the whole tensor (every `deviatoric_smoothing_interval`-th time).
    SmoothStress,
    /// Kinematic wall contact of moving particles (see `Sph::wall_contact`).
    WallContact,
    /// Non-finite check.
    Check,
}

impl Stage {
    fn name(self) -> &'static str {
        match self {
            Stage::Bin => "neighbour lists (skin check; when due: cell list, sort by cell, lists)",
            Stage::Pressure => "EOS pressure / stress inputs",
            Stage::ArtificialStress => "artificial stress (tensile instability)",
            Stage::Interact { grad: false } => "interactions (continuity, momentum)",
            Stage::Interact { grad: true } => {
                "interactions (continuity, momentum, velocity gradient)"
            }
            Stage::Predict => "symplectic predictor",
            Stage::Constitutive => "constitutive update (rheology)",
            Stage::Correct => "symplectic corrector",
            Stage::Verlet => "Verlet update",
            Stage::SmoothStress => "stress smoothing",
            Stage::WallContact => "kinematic wall contact (moving particles)",
            Stage::Check => "non-finite check",
        }
    }
}

/// EOS and sound speed of one material (the last entry is the walls').
#[derive(Clone, Copy, Debug)]
struct MatParams {
    rho0: f64,
    c0: f64,
    eos: Eos,
    full_stress: bool,
    /// Fourtakas hydrostatic factor ρ0/c0² (0 with Molteni).
    khyd: f64,
}

impl MatParams {
    /// Density at pressure `p` (inverse EOS).
    fn density_at(&self, p: f64) -> f64 {
        match self.eos {
            Eos::Tait { gamma, .. } => {
                if p == 0.0 {
                    return self.rho0; // most wall particles: dry or unloaded
                }
                let b = self.c0 * self.c0 * self.rho0 / gamma;
                self.rho0 * (p / b + 1.0).max(1e-6).powf(1.0 / gamma)
            }
            Eos::Linear { .. } => self.rho0 + p / (self.c0 * self.c0),
        }
    }
}

/// Which optional terms the pass computes.
#[derive(Clone, Copy, Debug, Default)]
struct Flags {
    /// Deviatoric / full stress in the momentum equation.
    stress: bool,
    /// Any EOS law with a non-negligible viscous stress.
    eos_dev: bool,
    /// Any full-stress (elastoplastic) law.
    full: bool,
    /// Slip or friction walls.
    slip: bool,
    /// Artificial stress.
    art: bool,
}

/// Per-particle inputs rebuilt at every `Pressure` stage.
#[derive(Clone, Debug)]
struct Work<const D: usize> {
    pd: Vec<Pd<D>>,
    sr2: Vec<SMatrix<f64, D, D>>,
    /// Velocity seen by the viscous term and the velocity gradient: the particle's own for
    /// moving particles, the no-slip ghost velocity for walls (Adami et al. 2012).
    vg: Vec<SVector<f64, D>>,
    is_wall: Vec<bool>,
    khyd: Vec<f64>,
    /// Full-stress moving particle, and the stresses of full-stress–wall pairs (`flags.full`).
    fs: Vec<bool>,
    wc: Vec<SMatrix<f64, D, D>>,
    /// (p, ρ, dry) of every particle from the Adami extrapolation (reused buffer).
    wall_state: Vec<(f64, f64, bool)>,
}

impl<const D: usize> Default for Work<D> {
    fn default() -> Self {
        Self {
            pd: Vec::new(),
            sr2: Vec::new(),
            vg: Vec::new(),
            is_wall: Vec::new(),
            khyd: Vec::new(),
            fs: Vec::new(),
            wc: Vec::new(),
            wall_state: Vec::new(),
        }
    }
}

/// Weakly compressible SPH solver (see the crate docs for the equations).
pub struct Sph<const D: usize> {
    store: ParticleStore<D>,
    num: SphNumerics,
    kernel: Kernel,
    gravity: SVector<f64, D>,
    c_max: f64,
    mats: Vec<MatParams>,
    laws: Vec<LawParams>,
    wall_mat: usize,
    flags: Flags,
    plan: Vec<Stage>,
    skipped: Vec<String>,
    // Per-particle private columns, permuted with the store.
    full: Vec<f64>,
    normal: Vec<SVector<f64, D>>,
    mu: Vec<f64>,
    /// Adami walls beyond the material's free surface (no pressure force; see
    /// `wall_pressure_adami`). Recomputed at every `Pressure` stage.
    dry: Vec<bool>,
    /// Apparent viscosity of EOS (viscous/viscoplastic) laws from the last constitutive
    /// stage, capped (Pa·s; 0 for walls and other laws).
    eta: Vec<f64>,
    prev_v: Vec<SVector<f64, D>>,
    prev_rho: Vec<f64>,
    // Scratch.
    saved_x: Vec<SVector<f64, D>>,
    saved_v: Vec<SVector<f64, D>>,
    saved_rho: Vec<f64>,
    art: Vec<SMatrix<f64, D, D>>,
    work: Work<D>,
    deriv: Vec<Deriv<D>>,
    vgrad: Vec<SMatrix<f64, D, D>>,
    nl: NeighbourList,
    // Time-step data from the last pass.
    max_acc: f64,
    max_visc: f64,
    max_nu: f64,
    steps: usize,
    /// Wall-clock seconds spent in each stage of `plan` (reported).
    stage_seconds: Vec<f64>,
    n_wall: usize,
    height_scale: f64,
    periodic: Option<Periodic>,
    /// The scene's boundaries (kinematic wall contact of full-stress particles).
    boundaries: Vec<Boundary<D>>,
    /// Particle-steps on which `wall_contact` moved a particle back onto a wall face.
    wall_contacts: usize,
    /// Positions at the last neighbour-list build, and the number of builds.
    x_built: Vec<SVector<f64, D>>,
    /// Moving particles with a wall neighbour at the last build (kinematic contact candidates).
    near_wall: Vec<bool>,
    list_builds: usize,
}

impl<const D: usize> Sph<D> {
    /// Assemble the solver: wall particles from the scene's boundaries, optional columns,
    /// `numerics.sph`, the stage list, and a first force evaluation (for the first dt).
    pub fn new(scene: &Scene<D>, mut store: ParticleStore<D>) -> Result<Self, SceneError> {
        let file = scene.file_label.as_str();
        let mut num = SphNumerics::from_value(&scene.numerics.sph, file)?;
        num.resolve_defaults(
            scene
                .materials
                .iter()
                .any(|m| Rheology::<D>::pressure_source(&m.law) == PressureSource::FullStress),
        );
        if scene.materials.is_empty() {
            return Err(SceneError::new(
                file,
                "materials",
                "SPH needs at least one material",
            ));
        }
        if store.moving_indices().next().is_none() {
            return Err(SceneError::new(
                file,
                "bodies",
                "no soil or water particles to simulate",
            ));
        }
        let dp = scene.dp;
        let h = num.coefh * (D as f64).sqrt() * dp;
        let kernel = Kernel::new(num.kernel, h, D);
        let g = scene.gravity.norm();
        // Height scale: extent of the moving particles along gravity (+ one dp: centres sit
        // half a spacing inside the body on both ends).
        let up = if g > 0.0 {
            -scene.gravity / g
        } else {
            SVector::zeros()
        };
        let (lo, hi) = store
            .moving_indices()
            .map(|i| store.position[i].dot(&up))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), z| {
                (a.min(z), b.max(z))
            });
        let height_scale = num.height_scale.unwrap_or((hi - lo + dp).max(dp));
        let c_auto = num.coefsound * (g * height_scale).sqrt();

        // Materials: c0 from the EOS, the elastic wave speed, or coefsound·√(gH).
        let mut mats = Vec::new();
        let mut laws = Vec::new();
        let mut flags = Flags::default();
        let mut skipped = Vec::new();
        for m in scene.materials.iter() {
            if !(m.density.is_finite() && m.density > 0.0) {
                return Err(SceneError::new(
                    file,
                    format!("materials.{}.density", m.name),
                    "expected a positive density",
                ));
            }
            let source = Rheology::<D>::pressure_source(&m.law);
            let full_stress = source == PressureSource::FullStress;
            let c0 = if full_stress {
                Rheology::<D>::p_wave_speed(&m.law, m.density).unwrap_or(c_auto)
            } else {
                m.eos.fixed_sound_speed().unwrap_or(c_auto)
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
            mats.push(MatParams {
                rho0: m.density,
                c0,
                eos: m.eos,
                full_stress,
                khyd,
            });
            let eta_max = Rheology::<D>::max_apparent_viscosity(&m.law);
            // Viscous stress below 1 % of the artificial viscosity's equivalent dynamic
            // viscosity ρ0 α h c0 / 8 (Monaghan 2005) changes nothing measurable: skip it.
            let nu_art = m.density * num.alpha() * h * c0 / 8.0;
            let negligible = !full_stress && num.alpha() > 0.0 && eta_max < 0.01 * nu_art;
            if full_stress {
                flags.full = true;
            } else if negligible {
                skipped.push(format!(
                    "viscous stress of material {} ({} Pa·s < 1 % of the artificial viscosity's {:.3e} Pa·s)",
                    m.name, eta_max, nu_art
                ));
            } else {
                flags.eos_dev = true;
            }
            let eta_cap = if num.viscosity_cap_factor > 0.0 {
                num.viscosity_cap_factor * 0.125 * m.density * h * c0 / num.cfl
            } else {
                f64::INFINITY
            };
            laws.push(LawParams {
                law: m.law.clone(),
                source,
                state_len: Rheology::<D>::state_len(&m.law),
                eta_cap,
                active: !negligible,
            });
        }
        flags.stress = flags.full || flags.eos_dev;
        flags.art = flags.full && num.artificial_stress > 0.0;

        // Walls: the material of most moving particles gives ρ0; the stiffest c0.
        let mut counts = vec![0usize; scene.materials.len()];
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
        let major = (0..counts.len())
            .max_by_key(|&k| (counts[k], std::cmp::Reverse(k)))
            .unwrap_or(0);
        let c_max = mats.iter().map(|m| m.c0).fold(0.0, f64::max);
        let wall_mat = mats.len();
        mats.push(MatParams {
            rho0: mats[major].rho0,
            c0: c_max,
            eos: Eos::default(),
            full_stress: false,
            khyd: 0.0,
        });

        let layers = num
            .boundary_layers
            .unwrap_or((2.0 * h / dp - 1e-9).ceil() as usize);
        let periodic = match num.periodic {
            None => None,
            Some(p) => {
                if p.axis >= D {
                    return Err(SceneError::new(
                        file,
                        "numerics.sph.periodic.axis",
                        format!("expected an axis index below the dimension {D}"),
                    ));
                }
                let per = Periodic {
                    axis: p.axis,
                    min: p.min,
                    max: p.max,
                };
                // The period must hold two kernel supports, so a pair is seen once.
                if per.len() < 2.0 * kernel.support() {
                    return Err(SceneError::new(
                        file,
                        "numerics.sph.periodic",
                        format!(
                            "period {} m shorter than two kernel supports ({} m)",
                            per.len(),
                            2.0 * kernel.support()
                        ),
                    ));
                }
                Some(per)
            }
        };
        let mut walls = wall_points(&scene.boundaries, &scene.domain, dp, layers);
        if let Some(p) = periodic {
            // One period of wall: the lattice rows outside [min, max) are images of those inside.
            let eps = 1e-9 * dp;
            walls.retain(|w| {
                let x = w.position[p.axis];
                x >= p.min - eps && x < p.max - eps
            });
            for i in 0..store.len() {
                store.position[i] = p.wrap_position(store.position[i]);
            }
        }
        let n_move = store.len();
        let rho_w = mats[wall_mat].rho0;
        let m_w = rho_w * dp.powi(D as i32);
        let mut full = vec![1.0; n_move];
        let mut normal = vec![SVector::zeros(); n_move];
        let mut mu = vec![0.0; n_move];
        for w in &walls {
            store.push(
                w.position,
                SVector::zeros(),
                m_w,
                rho_w,
                major as u16,
                Phase::Boundary,
            );
            let (f, m) = match w.contact {
                WallContact::NoSlip => (1.0, 0.0),
                WallContact::FreeSlip => (0.0, 0.0),
                WallContact::Friction(c) => (0.0, c),
            };
            if !(m.is_finite() && m >= 0.0) {
                return Err(SceneError::new(
                    file,
                    "boundaries",
                    "friction coefficient must be ≥ 0",
                ));
            }
            full.push(f);
            normal.push(w.normal);
            mu.push(m);
        }
        flags.slip = full.contains(&0.0);
        if !flags.slip {
            skipped.push("slip/friction wall terms (all walls no-slip)".into());
        }

        // Optional columns: stress only for full-stress laws, state for laws that carry it.
        let state_len = scene
            .materials
            .iter()
            .filter(|m| Rheology::<D>::pressure_source(&m.law) == PressureSource::FullStress)
            .map(|m| Rheology::<D>::state_len(&m.law))
            .max()
            .unwrap_or(0);
        store.allocate_optional(OptionalColumns {
            stress: flags.full,
            plastic_state_len: state_len,
            ..Default::default()
        });
        // Full-stress laws start from σ = 0 (the scene seeds no initial stress; an isotropic
        // geostatic start was tried and made mediterranean-2d fail earlier, step ≈ 400 vs 590).
        if !flags.full {
            skipped.push("stress column and artificial stress (no elastoplastic law)".into());
        }
        if !flags.stress {
            skipped.push(
                "velocity gradient and constitutive update (no non-negligible stress)".into(),
            );
        }

        if num.hydrostatic_init && g > 0.0 {
            hydrostatic_density(&mut store, &mats, wall_mat, major, up, g, dp);
        }
        let plan = Self::build_plan(&num, &flags, scene.boundaries.is_empty());
        let n = store.len();
        let n_stages = plan.len();
        let mut sph = Sph {
            store,
            num,
            kernel,
            gravity: scene.gravity,
            c_max,
            mats,
            laws,
            wall_mat,
            flags,
            plan,
            skipped,
            full,
            normal,
            mu,
            dry: vec![false; n],
            eta: if flags.eos_dev {
                vec![0.0; n]
            } else {
                Vec::new()
            },
            prev_v: Vec::new(),
            prev_rho: Vec::new(),
            saved_x: Vec::new(),
            saved_v: Vec::new(),
            saved_rho: Vec::new(),
            art: if flags.art {
                vec![SMatrix::zeros(); n]
            } else {
                Vec::new()
            },
            work: Work::default(),
            deriv: vec![Deriv::default(); n],
            vgrad: vec![SMatrix::zeros(); n],
            nl: NeighbourList::default(),
            max_acc: 0.0,
            max_visc: 0.0,
            max_nu: 0.0,
            steps: 0,
            stage_seconds: vec![0.0; n_stages],
            n_wall: walls.len(),
            height_scale,
            periodic,
            boundaries: scene.boundaries.clone(),
            wall_contacts: 0,
            x_built: Vec::new(),
            near_wall: Vec::new(),
            list_builds: 0,
        };
        for i in 0..n {
            sph.store.volume[i] = sph.store.mass[i] / sph.store.density[i];
        }
        if sph.num.integrator == Integrator::Verlet {
            sph.prev_v = sph.store.velocity.clone();
            sph.prev_rho = sph.store.density.clone();
        }
        // First evaluation so that stable_dt() has data before the first step.
        let dt0 = sph.num.cfl * h / c_max;
        sph.bin(0.0);
        sph.pressure();
        if sph.flags.art {
            sph.artificial_stress();
        }
        sph.interact(false, dt0);
        Ok(sph)
    }

    fn build_plan(num: &SphNumerics, f: &Flags, boundaries_empty: bool) -> Vec<Stage> {
        let mut p = vec![Stage::Bin, Stage::Pressure];
        if f.art {
            p.push(Stage::ArtificialStress);
        }
        match num.integrator {
            Integrator::Symplectic => {
                p.push(Stage::Interact { grad: false });
                p.push(Stage::Predict);
                p.push(Stage::Pressure);
                p.push(Stage::Interact { grad: f.stress });
                if f.stress {
                    p.push(Stage::Constitutive);
                }
                p.push(Stage::Correct);
            }
            Integrator::Verlet => {
                p.push(Stage::Interact { grad: f.stress });
                if f.stress {
                    p.push(Stage::Constitutive);
                }
                p.push(Stage::Verlet);
            }
        }
        if f.full && num.stress_smoothing_interval > 0 {
            p.push(Stage::SmoothStress);
        }
        if !boundaries_empty {
            p.push(Stage::WallContact);
        }
        p.push(Stage::Check);
        p
    }

    /// Smoothing length h.
    pub fn h(&self) -> f64 {
        self.kernel.h
    }

    /// Largest sound speed used (m/s).
    pub fn sound_speed(&self) -> f64 {
        self.c_max
    }

    /// Number of wall (boundary) particles added from the scene's boundaries.
    pub fn wall_particles(&self) -> usize {
        self.n_wall
    }

    /// Heap bytes held by the store, the solver's own columns, scratch buffers and the
    /// neighbour list (capacities, so what is really allocated).
    pub fn heap_bytes(&self) -> usize {
        fn cap<T>(v: &Vec<T>) -> usize {
            v.capacity() * std::mem::size_of::<T>()
        }
        let w = &self.work;
        self.store.heap_bytes()
            + cap(&self.full)
            + cap(&self.normal)
            + cap(&self.mu)
            + cap(&self.dry)
            + cap(&self.eta)
            + cap(&self.prev_v)
            + cap(&self.prev_rho)
            + cap(&self.saved_x)
            + cap(&self.saved_v)
            + cap(&self.saved_rho)
            + cap(&self.art)
            + cap(&w.pd)
            + cap(&w.sr2)
            + cap(&w.vg)
            + cap(&w.is_wall)
            + cap(&w.khyd)
            + cap(&self.deriv)
            + cap(&self.vgrad)
            + self.nl.heap_bytes()
    }

    /// The stage list of a step.
    pub fn stages(&self) -> &[Stage] {
        &self.plan
    }

    /// The parsed numerics.
    pub fn numerics(&self) -> &SphNumerics {
        &self.num
    }

    /// Velocity gradients of the last pass that computed them (indexed like the store).
    pub fn velocity_gradients(&self) -> &[SMatrix<f64, D, D>] {
        &self.vgrad
    }

    /// Derivatives of the last force pass (acceleration, density rate, kernel support sums),
    /// indexed like the store; for diagnostics.
    pub fn derivatives(&self) -> &[Deriv<D>] {
        &self.deriv
    }

    /// Neighbour lists with a Verlet skin (`numerics.sph.neighbour_skin`): kept while no pair
    /// can have come within the support unseen, else rebuilt (cell list, reorder by cell,
    /// lists of radius 2h(1 + skin)).
    fn bin(&mut self, dt: f64) {
        let support = self.kernel.support();
        let skin = self.num.neighbour_skin * support;
        let st = &self.store;
        if skin > 0.0 && self.x_built.len() == st.len() {
            let periodic = self.periodic;
            let (d2, v2) = st
                .position
                .par_iter()
                .zip(self.x_built.par_iter())
                .zip(st.velocity.par_iter())
                .with_min_len(4096)
                .map(|((x, x0), v)| (delta(&periodic, x, x0).norm_squared(), v.norm_squared()))
                .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
            let coming = v2.sqrt() * dt + 0.5 * self.max_acc * dt * dt;
            if 2.0 * (d2.sqrt() + coming) < skin {
                return;
            }
        }
        let radius = support + skin;
        // Cells of half the list radius: 5×5 cells scanned in 2D, ≈ 2 candidates a neighbour.
        let mut cl = CellList::build(&self.store.position, 0.5 * radius);
        if self.list_builds % self.num.reorder_interval == 0 {
            let order = cl.order().to_vec();
            self.store.permute(&order);
            permute(&mut self.full, &order);
            permute(&mut self.normal, &order);
            permute(&mut self.mu, &order);
            permute(&mut self.eta, &order);
            permute(&mut self.prev_v, &order);
            permute(&mut self.prev_rho, &order);
            cl.mark_permuted();
        }
        self.nl = match &self.periodic {
            None => cl.neighbour_list(radius),
            Some(p) => cl.neighbour_list_periodic(radius, p),
        };
        // Moving particles with a wall particle in their list: only they can reach a wall face
        // before the next build (the others are more than 2h(1 + skin) − dp/2 from every face
        // and move less than half the skin meanwhile), so only they need the kinematic contact.
        {
            let phase = &self.store.phase;
            let nl = &self.nl;
            self.near_wall.clear();
            self.near_wall
                .par_extend((0..phase.len()).into_par_iter().map(|i| {
                    phase[i] != Phase::Boundary
                        && nl
                            .of(i)
                            .iter()
                            .any(|&j| phase[j as usize] == Phase::Boundary)
                }));
        }
        // Wall particles only ever sum over moving neighbours (Adami extrapolation, ghost
        // velocities, continuity of dynamic walls): wall–wall pairs are dropped once per build
        // instead of skipped at every stage of every step.
        let phase = &self.store.phase;
        self.nl
            .retain(|i, j| phase[i] != Phase::Boundary || phase[j] != Phase::Boundary);
        self.x_built.clone_from(&self.store.position);
        self.list_builds += 1;
    }

    /// Adami et al. (2012) eq. 27 for walls at rest: pressure extrapolated from the moving
    /// neighbours with the hydrostatic correction, density from the walls' inverse EOS.
    fn wall_pressure_adami(&mut self) {
        let st = &mut self.store;
        let (mats, wall_mat, kernel, g) = (&self.mats, self.wall_mat, self.kernel, self.gravity);
        let periodic = self.periodic;
        let stress = st.stress.as_deref();
        let (phase, material, position) = (&st.phase, &st.material, &st.position);
        // Moving particles first (walls read them).
        st.pressure
            .par_iter_mut()
            .zip(st.density.par_iter())
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, (p, &rho))| {
                if phase[i] != Phase::Boundary {
                    let mp = &mats[material[i] as usize];
                    *p = if mp.full_stress {
                        stress.map_or(0.0, |s| -s[i].trace() / 3.0)
                    } else {
                        mp.eos.pressure(rho, mp.rho0, mp.c0)
                    };
                }
            });
        let nl = &self.nl;
        let (pres, dens) = (&st.pressure, &st.density);
        let mut walls = std::mem::take(&mut self.work.wall_state);
        (0..st.len())
            .into_par_iter()
            .with_min_len(1024)
            .map(|i| {
                if phase[i] != Phase::Boundary {
                    return (pres[i], dens[i], false);
                }
                let (mut sw, mut sp, mut sg) = (0.0, 0.0, 0.0);
                for &j in nl.of(i) {
                    let j = j as usize;
                    if phase[j] == Phase::Boundary {
                        continue;
                    }
                    let r = delta(&periodic, &position[i], &position[j]);
                    let w = kernel.w(r.norm());
                    sw += w;
                    sp += pres[j] * w;
                    sg += dens[j] * g.dot(&r) * w;
                }
                if sw == 0.0 {
                    return (0.0, mats[wall_mat].rho0, true);
                }
                let (p_f, p_g) = (sp / sw, sg / sw);
                // Dry: the hydrostatic extrapolation puts this wall particle above the material
                // it sees (p_g < 0) and the total is negative. Such a particle stands where the
                // material has a free surface, so it must act like the missing material beyond
                // that surface (no pressure force), not like material at p = 0, which pushes
                // the surface particles next to a wall down and away from it.
                let dry = p_f + p_g < 0.0 && p_g < 0.0;
                let p = (p_f + p_g).max(0.0);
                (p, mats[wall_mat].density_at(p), dry)
            })
            .collect_into_vec(&mut walls);
        (
            st.pressure.par_iter_mut(),
            st.density.par_iter_mut(),
            self.dry.par_iter_mut(),
            walls.par_iter(),
        )
            .into_par_iter()
            .with_min_len(4096)
            .for_each(|(p, r, d, w)| (*p, *r, *d) = *w);
        self.work.wall_state = walls;
    }

    fn pressure(&mut self) {
        let adami = self.num.boundary == BoundaryModel::Adami;
        if adami {
            self.wall_pressure_adami();
        }
        let n = self.store.len();
        let w = &mut self.work;
        w.pd.resize(n, Pd::default());
        w.is_wall.resize(n, false);
        w.khyd.resize(n, 0.0);
        let st = &mut self.store;
        let mats = &self.mats;
        let wall_mat = self.wall_mat;
        let stress = st.stress.as_deref();
        let (phase, material, density, mass) = (&st.phase, &st.material, &st.density, &st.mass);
        let (position, velocity, full, dry) = (&st.position, &st.velocity, &self.full, &self.dry);
        (
            st.pressure.par_iter_mut(),
            st.volume.par_iter_mut(),
            w.pd.par_iter_mut(),
            w.is_wall.par_iter_mut(),
            w.khyd.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, (p, vol, pd, isw, kh))| {
                let wall = phase[i] == Phase::Boundary;
                let mi = if wall { wall_mat } else { material[i] as usize };
                let mp = &mats[mi];
                let rho = density[i];
                // With Adami walls `wall_pressure_adami` has just set every pressure.
                if !adami {
                    *p = if mp.full_stress {
                        stress.map_or(0.0, |s| -s[i].trace() / 3.0)
                    } else {
                        mp.eos.pressure(rho, mp.rho0, mp.c0)
                    };
                }
                *vol = mass[i] / rho;
                *pd = Pd {
                    x: position[i],
                    v: velocity[i],
                    m: mass[i],
                    rho,
                    vol: *vol,
                    pr2: *p / (rho * rho),
                    pw2: if mp.full_stress {
                        p.max(0.0) / (rho * rho)
                    } else {
                        *p / (rho * rho)
                    },
                    c: mp.c0,
                    full: full[i],
                    group: if wall { u32::MAX } else { material[i] as u32 },
                    wet: if dry[i] { 0.0 } else { 1.0 },
                };
                *isw = wall;
                *kh = mp.khyd;
            });
        if self.flags.full {
            // σ/ρ² of full-stress particles, −p/ρ² I of the others (walls included).
            w.sr2.resize(n, SMatrix::zeros());
            let pr = &st.pressure;
            w.sr2
                .par_iter_mut()
                .enumerate()
                .with_min_len(1024)
                .for_each(|(i, s)| {
                    let wall = phase[i] == Phase::Boundary;
                    let rho = density[i];
                    let inv = 1.0 / (rho * rho);
                    let mi = if wall { wall_mat } else { material[i] as usize };
                    if mats[mi].full_stress {
                        let s3 = stress.map_or(nalgebra::Matrix3::zeros(), |s| s[i]);
                        for a in 0..D {
                            for b in 0..D {
                                s[(a, b)] = s3[(a, b)] * inv;
                            }
                        }
                    } else {
                        *s = SMatrix::<f64, D, D>::identity() * (-pr[i] * inv);
                    }
                });
        }
        if self.flags.full {
            self.wall_pair_stress();
        }
        if self.flags.stress {
            self.ghost_velocities();
        }
    }

    /// Stresses of full-stress particles in their wall pairs (`stress::wall_pair_stress`).
    fn wall_pair_stress(&mut self) {
        let st = &self.store;
        let Some(stress) = st.stress.as_deref() else {
            return;
        };
        let (mats, w) = (&self.mats, &mut self.work);
        w.fs.clear();
        w.fs.extend(
            (0..st.len()).map(|i| {
                st.phase[i] != Phase::Boundary && mats[st.material[i] as usize].full_stress
            }),
        );
        wall_pair_stress(
            &self.kernel,
            &self.nl,
            &st.position,
            &st.density,
            &w.is_wall,
            &w.fs,
            &self.gravity,
            &self.periodic,
            stress,
            &mut w.wc,
        );
    }

    /// Velocities for the viscous term and the velocity gradient. No-slip Adami walls get the
    /// ghost velocity v_w = 2 v_wall − ṽ_w, ṽ_w = Σ_f v_f W_wf / Σ_f W_wf (Adami, Hu & Adams
    /// 2012, eqs. 22–23; walls at rest), which puts the no-slip condition on the wall face
    /// instead of on the wall particles; dynamic-boundary walls keep their zero velocity.
    fn ghost_velocities(&mut self) {
        let st = &self.store;
        let n = st.len();
        let (phase, position, velocity, full) = (&st.phase, &st.position, &st.velocity, &self.full);
        let (kernel, nl, periodic) = (self.kernel, &self.nl, self.periodic);
        let adami = self.num.boundary == BoundaryModel::Adami;
        self.work.vg.resize(n, SVector::zeros());
        self.work
            .vg
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, vg)| {
                if phase[i] != Phase::Boundary {
                    *vg = velocity[i];
                    return;
                }
                *vg = SVector::zeros();
                if !adami || full[i] == 0.0 {
                    return;
                }
                let (mut sw, mut sv) = (0.0, SVector::<f64, D>::zeros());
                for &j in nl.of(i) {
                    let j = j as usize;
                    if phase[j] == Phase::Boundary {
                        continue;
                    }
                    let w = kernel.w(delta(&periodic, &position[i], &position[j]).norm());
                    sw += w;
                    sv += velocity[j] * w;
                }
                if sw > 0.0 {
                    *vg = -sv / sw;
                }
            });
    }

    fn artificial_stress(&mut self) {
        if let Some(stress) = &self.store.stress {
            artificial_stress(
                &self.laws,
                &self.store.material,
                &self.work.is_wall,
                stress,
                &self.store.density,
                self.num.artificial_stress,
                &mut self.art,
            );
        }
    }

    fn interact(&mut self, grad: bool, dt: f64) {
        let inp = PassInput {
            pd: &self.work.pd,
            sr2: &self.work.sr2,
            vg: &self.work.vg,
            eta: &self.eta,
            art: &self.art,
            normal: &self.normal,
            mu: &self.mu,
            khyd: &self.work.khyd,
            fs: &self.work.fs,
            wc: &self.work.wc,
        };
        let h = self.kernel.h;
        let f = self.flags;
        let prm = PassParams {
            kernel: self.kernel,
            gravity: self.gravity,
            alpha: self.num.alpha(),
            delta: if self.num.density_diffusion == DensityDiffusion::None {
                0.0
            } else {
                self.num.delta
            },
            eta2: 0.01 * h * h,
            dt,
            inv_wdp: 1.0 / self.kernel.w(self.store_dp()),
            art_n: self.num.artificial_stress_exponent,
            kernel_correction: self.num.kernel_correction,
            art: f.art,
            wall_continuity: self.num.boundary == BoundaryModel::Dynamic,
            periodic: self.periodic,
        };
        let (d, l, nl) = (&mut self.deriv, &mut self.vgrad, &self.nl);
        macro_rules! run {
            ($s:expr, $g:expr, $sl:expr, $v:expr) => {
                match prm.kernel.kind {
                    KernelKind::WendlandC2 => {
                        interact::<D, Wendland, $s, $g, $sl, $v>(&inp, nl, &prm, d, l)
                    }
                    KernelKind::CubicSpline => {
                        interact::<D, Cubic, $s, $g, $sl, $v>(&inp, nl, &prm, d, l)
                    }
                }
            };
        }
        // The velocity gradient is only requested when a stress term needs it.
        let grad = grad && f.stress;
        match (f.full, grad, f.slip, f.eos_dev) {
            (false, false, false, false) => run!(false, false, false, false),
            (false, false, true, false) => run!(false, false, true, false),
            (false, false, false, true) => run!(false, false, false, true),
            (false, false, true, true) => run!(false, false, true, true),
            (false, true, false, _) => run!(false, true, false, true),
            (false, true, true, _) => run!(false, true, true, true),
            (true, false, false, false) => run!(true, false, false, false),
            (true, false, true, false) => run!(true, false, true, false),
            (true, false, false, true) => run!(true, false, false, true),
            (true, false, true, true) => run!(true, false, true, true),
            (true, true, false, false) => run!(true, true, false, false),
            (true, true, true, false) => run!(true, true, true, false),
            (true, true, false, true) => run!(true, true, false, true),
            (true, true, true, true) => run!(true, true, true, true),
        }
        if self.num.damping > 0.0 {
            local_damping(
                self.num.damping,
                &self.work.is_wall,
                &self.store.velocity,
                &mut self.deriv,
            );
        }
        let (ma, mv) = self
            .deriv
            .par_iter()
            .with_min_len(4096)
            .map(|d| (d.acc.norm_squared(), d.visc))
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
        self.max_acc = ma.sqrt();
        self.max_visc = mv;
    }

    fn store_dp(&self) -> f64 {
        self.kernel.h / (self.num.coefh * (D as f64).sqrt())
    }

    fn constitutive(&mut self, dt: f64) {
        let st = &mut self.store;
        let mut nu = 0.0;
        if self.flags.eos_dev {
            nu = update_eos_laws(
                &self.laws,
                &st.material,
                &self.work.is_wall,
                &self.vgrad,
                &st.pressure,
                &st.density,
                dt,
                &mut self.eta,
            );
        }
        if self.flags.full {
            let k = st.plastic_state_len;
            let mut empty = Vec::new();
            let state = st.plastic_state.as_mut().unwrap_or(&mut empty);
            if let Some(stress) = st.stress.as_mut() {
                let deriv = &self.deriv;
                update_full_stress_laws(
                    &self.laws,
                    &st.material,
                    &self.work.is_wall,
                    &|i| deriv[i].support,
                    &self.vgrad,
                    &st.density,
                    dt,
                    stress,
                    state,
                    k,
                );
            }
        }
        self.max_nu = nu;
    }

    fn predict(&mut self, dt: f64) {
        let st = &mut self.store;
        self.saved_x.clone_from(&st.position);
        self.saved_v.clone_from(&st.velocity);
        self.saved_rho.clone_from(&st.density);
        let hdt = 0.5 * dt;
        let d = &self.deriv;
        let isw = &self.work.is_wall;
        (
            st.position.par_iter_mut(),
            st.velocity.par_iter_mut(),
            st.density.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(2048)
            .for_each(|(i, (x, v, rho))| {
                if !isw[i] {
                    *x += *v * hdt;
                    *v += d[i].acc * hdt;
                }
                *rho += d[i].drho * hdt;
            });
        self.clamp_wall_density();
    }

    fn correct(&mut self, dt: f64) {
        let st = &mut self.store;
        let d = &self.deriv;
        let isw = &self.work.is_wall;
        let (x0, v0, r0) = (&self.saved_x, &self.saved_v, &self.saved_rho);
        (
            st.position.par_iter_mut(),
            st.velocity.par_iter_mut(),
            st.density.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(2048)
            .for_each(|(i, (x, v, rho))| {
                if !isw[i] {
                    let vn = v0[i] + d[i].acc * dt;
                    *x = x0[i] + (v0[i] + vn) * (0.5 * dt);
                    *v = vn;
                }
                // ρ^{n+1} = ρ^n (2 − ε)/(2 + ε), ε = −(dρ/dt)/ρ · dt (DualSPHysics).
                let eps = -d[i].drho / *rho * dt;
                *rho = r0[i] * (2.0 - eps) / (2.0 + eps);
            });
        self.clamp_wall_density();
    }

    fn verlet(&mut self, dt: f64) {
        self.steps_verlet_update(dt);
        self.clamp_wall_density();
    }

    fn steps_verlet_update(&mut self, dt: f64) {
        let reset = (self.steps + 1) % self.num.verlet_reset_steps == 0;
        let st = &mut self.store;
        let d = &self.deriv;
        let isw = &self.work.is_wall;
        (
            st.position.par_iter_mut(),
            st.velocity.par_iter_mut(),
            st.density.par_iter_mut(),
            self.prev_v.par_iter_mut(),
            self.prev_rho.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .with_min_len(2048)
            .for_each(|(i, (x, v, rho, pv, pr))| {
                let (vn, rn) = if reset {
                    (*v + d[i].acc * dt, *rho + d[i].drho * dt)
                } else {
                    (*pv + d[i].acc * (2.0 * dt), *pr + d[i].drho * (2.0 * dt))
                };
                *pr = *rho;
                *rho = rn;
                if !isw[i] {
                    *x += *v * dt + d[i].acc * (0.5 * dt * dt);
                    *pv = *v;
                    *v = vn;
                }
            });
    }

    /// Wall particles never pull (ρ ≥ ρ0), as in DualSPHysics' dynamic boundaries.
    fn clamp_wall_density(&mut self) {
        if self.num.boundary != BoundaryModel::Dynamic {
            return;
        }
        let rho0 = self.mats[self.wall_mat].rho0;
        let isw = &self.work.is_wall;
        self.store
            .density
            .par_iter_mut()
            .enumerate()
            .with_min_len(4096)
            .for_each(|(i, r)| {
                if isw[i] && *r < rho0 {
                    *r = rho0;
                }
            });
    }

    fn smooth_stress(&mut self) {
        let every = self.num.stress_smoothing_interval;
        if self.steps % every != 0 {
            return;
        }
        let dev = self.num.deviatoric_smoothing_interval;
        let mean_only = dev == 0 || (self.steps / every) % dev != 0;
        let st = &mut self.store;
        let is_fs: Vec<bool> = (0..st.len())
            .map(|i| {
                st.phase[i] != Phase::Boundary && self.mats[st.material[i] as usize].full_stress
            })
            .collect();
        if let Some(stress) = st.stress.as_mut() {
            smooth_stress(
                &self.kernel,
                &self.nl,
                &st.position,
                &st.volume,
                &st.material,
                &is_fs,
                &self.periodic,
                mean_only,
                stress,
            );
        }
    }

    /// Kinematic contact of moving particles with the scene's boundaries, after the position
    /// update: a particle found behind a wall face (φ < 0) is put back on it and loses
    /// its velocity into the wall, and with a friction wall its tangential velocity is reduced
    /// by at most μ times the normal velocity removed (Bardenhagen et al. 2001; the MPM grid
    /// contact of this workbench). The wall-pair stresses keep particles off the face almost
    /// always; this is the guarantee the stress pairs cannot give at a toe whose particles are
    /// in tension or detached (no compressive stress to push with): mediterranean-2d's front
    /// particles crossed the base after 10–13 s without it. EOS materials get it too: their wall
    /// pressure keeps them off the face in 2D, but the Bingham front of aso-bridge-3d went 1 dp into
    /// the heightfield at t = 7 s (dp 7). Counted in `report()`.
    fn wall_contact(&mut self) {
        let st = &mut self.store;
        let boundaries = &self.boundaries;
        let near_wall = &self.near_wall;
        let hits: usize = st
            .position
            .par_iter_mut()
            .zip(st.velocity.par_iter_mut())
            .enumerate()
            .with_min_len(1024)
            .map(|(i, (x, v))| {
                if !near_wall[i] {
                    return 0;
                }
                let mut hit = 0;
                for b in boundaries {
                    // The distance alone first (cheaper for containers); the normal only for
                    // the rare particle behind a face.
                    let phi = b.signed_distance(x);
                    if phi >= 0.0 || !phi.is_finite() {
                        continue;
                    }
                    let (phi, n) = b.distance_and_normal(x);
                    hit = 1;
                    *x += n * (-phi);
                    let vn = v.dot(&n);
                    if vn < 0.0 {
                        *v -= n * vn;
                        if let ContactSpec::Friction { coefficient } = b.contact {
                            let vt = *v;
                            let vtn = vt.norm();
                            if vtn > 0.0 {
                                *v -= vt * ((coefficient * -vn).min(vtn) / vtn);
                            }
                        } else if b.contact == ContactSpec::NoSlip {
                            *v = SVector::zeros();
                        }
                    }
                }
                hit
            })
            .sum();
        self.wall_contacts += hits;
    }

    fn check(&self) -> Result<(), StepError> {
        let st = &self.store;
        // x·0 is 0 for finite x and NaN for NaN or ±inf, so one vectorisable sum over the
        // columns is NaN exactly when a value is not finite; only then look for the particle.
        let probe: f64 = st
            .position
            .par_chunks(4096)
            .zip(st.velocity.par_chunks(4096))
            .zip(st.density.par_chunks(4096))
            .map(|((x, v), r)| {
                let mut acc = 0.0;
                for k in 0..x.len() {
                    acc += (x[k].sum() + v[k].sum() + r[k]) * 0.0;
                    // ρ ≤ 0 is as bad as NaN: √(1/ρ) is then inf or NaN.
                    acc += (1.0 / r[k]).sqrt() * 0.0;
                }
                acc
            })
            .sum();
        if probe == 0.0 {
            return Ok(());
        }
        let bad = (0..st.len())
            .into_par_iter()
            .with_min_len(4096)
            .find_first(|&i| {
                !(st.density[i].is_finite()
                    && st.density[i] > 0.0
                    && st.position[i].iter().all(|v| v.is_finite())
                    && st.velocity[i].iter().all(|v| v.is_finite()))
            });
        match bad {
            None => Ok(()),
            Some(i) => {
                let field = if !st.density[i].is_finite() || st.density[i] <= 0.0 {
                    "density"
                } else if !st.position[i].iter().all(|v| v.is_finite()) {
                    "position"
                } else {
                    "velocity"
                };
                Err(StepError::NonFinite {
                    field,
                    particle_id: st.id[i],
                })
            }
        }
    }
}

/// Hydrostatic start for EOS materials: ρ from p = ρ0 g (z_top − z) by inverting the EOS.
/// Wall particles get the pressure of the majority material at their height (zero above its
/// top), so the dynamic boundary starts in equilibrium instead of letting the fluid sink into
/// it during the first acoustic periods.
fn hydrostatic_density<const D: usize>(
    store: &mut ParticleStore<D>,
    mats: &[MatParams],
    wall_mat: usize,
    major: usize,
    up: SVector<f64, D>,
    g: f64,
    dp: f64,
) {
    let mut top = vec![f64::NEG_INFINITY; mats.len()];
    for i in store.moving_indices() {
        let k = store.material[i] as usize;
        top[k] = top[k].max(store.position[i].dot(&up) + 0.5 * dp);
    }
    let invert = |mp: &MatParams, p: f64| mp.density_at(p);
    for i in 0..store.len() {
        let z = store.position[i].dot(&up);
        let rho = if store.phase[i] == Phase::Boundary {
            if mats[major].full_stress {
                continue;
            }
            let p = (mats[major].rho0 * g * (top[major] - z)).max(0.0);
            invert(&mats[wall_mat], p)
        } else {
            let mp = &mats[store.material[i] as usize];
            if mp.full_stress {
                continue;
            }
            invert(mp, mp.rho0 * g * (top[store.material[i] as usize] - z))
        };
        store.density[i] = rho;
        store.volume[i] = store.mass[i] / rho;
    }
}

fn permute<T: Clone + Send + Sync>(v: &mut Vec<T>, order: &[usize]) {
    if v.is_empty() {
        return;
    }
    let out: Vec<T> = order.par_iter().map(|&i| v[i].clone()).collect();
    *v = out;
}

impl<const D: usize> Solver<D> for Sph<D> {
    fn method(&self) -> &'static str {
        "sph"
    }

    fn store(&self) -> &ParticleStore<D> {
        &self.store
    }

    /// dt = CFL·min(√(h/|a|max), h/(c0 + max h v·r/(r²+η²))), and ≤ 0.125 h²/(η/ρ)max.
    fn stable_dt(&self) -> f64 {
        let h = self.kernel.h;
        let dt_f = if self.max_acc > 0.0 {
            (h / self.max_acc).sqrt()
        } else {
            f64::INFINITY
        };
        let dt_cv = h / (self.c_max + self.max_visc);
        let mut dt = self.num.cfl * dt_f.min(dt_cv);
        if self.max_nu > 0.0 {
            dt = dt.min(0.125 * h * h / self.max_nu);
        }
        dt
    }

    fn step(&mut self, dt: f64) -> Result<(), StepError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::Other(format!("invalid time step {dt}")));
        }
        for k in 0..self.plan.len() {
            let t0 = std::time::Instant::now();
            match self.plan[k] {
                Stage::Bin => self.bin(dt),
                Stage::Pressure => self.pressure(),
                Stage::ArtificialStress => self.artificial_stress(),
                Stage::Interact { grad } => self.interact(grad, dt),
                Stage::Predict => self.predict(dt),
                Stage::Constitutive => self.constitutive(dt),
                Stage::Correct => self.correct(dt),
                Stage::Verlet => self.verlet(dt),
                Stage::SmoothStress => self.smooth_stress(),
                Stage::WallContact => self.wall_contact(),
                Stage::Check => self.check()?,
            }
            self.stage_seconds[k] += t0.elapsed().as_secs_f64();
        }
        if let Some(p) = self.periodic {
            // Particles that left at one end re-enter at the other.
            self.store
                .position
                .par_iter_mut()
                .with_min_len(4096)
                .for_each(|x| *x = p.wrap_position(*x));
        }
        self.steps += 1;
        Ok(())
    }

    /// As MPM, elastoplastic materials get the wide density-ratio range
    /// `MPM_FULL_STRESS_DENSITY_RATIO_RANGE` (0.01–2): their stress is integrated from the
    /// velocity gradient, never from ρ, so a particle whose density falls only carries a large
    /// volume m/ρ. At the front of a spreading granular flow the particles separate (the
    /// shipped `granular-collapse-2d`, Drucker–Prager c = 0, has front particles at the cone
    /// apex, σ = 0, below ρ/ρ0 = 0.5 by t = 0.22 s while nothing else is wrong); EOS materials
    /// keep the default range, where ρ is the pressure.
    fn health_limits(&self) -> landslide_core::HealthLimits {
        let mut l = landslide_core::HealthLimits::default();
        let (lo, hi) = landslide_core::health::MPM_FULL_STRESS_DENSITY_RATIO_RANGE;
        l.full_stress_density_ratio_min = lo;
        l.full_stress_density_ratio_max = hi;
        l
    }

    fn report(&self) -> MethodReport {
        let mut facts = serde_json::Map::new();
        let mut put = |k: &str, v: serde_json::Value| {
            facts.insert(k.to_string(), v);
        };
        put(
            "kernel",
            serde_json::json!(format!("{:?}", self.num.kernel)),
        );
        put("h_m", serde_json::json!(self.kernel.h));
        put("sound_speed_m_s", serde_json::json!(self.c_max));
        put("height_scale_m", serde_json::json!(self.height_scale));
        put("cell_size_m", serde_json::json!(self.kernel.h));
        put("wall_particles", serde_json::json!(self.n_wall));
        put("neighbour_list_builds", serde_json::json!(self.list_builds));
        put(
            "kinematic_wall_contacts",
            serde_json::json!(self.wall_contacts),
        );
        put(
            "integrator",
            serde_json::json!(format!("{:?}", self.num.integrator)),
        );
        put(
            "boundary",
            serde_json::json!(format!("{:?}", self.num.boundary)),
        );
        put("cfl", serde_json::json!(self.num.cfl));
        put("artificial_viscosity", serde_json::json!(self.num.alpha()));
        put(
            "density_diffusion",
            serde_json::json!(format!(
                "{:?} δ={}",
                self.num.density_diffusion, self.num.delta
            )),
        );
        put("neighbour_pairs", serde_json::json!(self.nl.total_pairs()));
        put("heap_bytes", serde_json::json!(self.heap_bytes()));
        let caps: Vec<f64> = self
            .laws
            .iter()
            .map(|l| l.eta_cap)
            .filter(|c| c.is_finite() && *c > 0.0)
            .collect();
        if !caps.is_empty() && self.flags.eos_dev {
            put("viscosity_cap_pa_s", serde_json::json!(caps));
        }
        let mut stages = Vec::new();
        let mut times = serde_json::Map::new();
        for (k, s) in self.plan.iter().enumerate() {
            stages.push(s.name().to_string());
            let key = format!("{k:02} {}", s.name());
            times.insert(key, serde_json::json!(self.stage_seconds[k]));
        }
        facts.insert(
            "stage_wall_seconds".into(),
            serde_json::Value::Object(times),
        );
        MethodReport {
            stages,
            skipped: self.skipped.clone(),
            facts,
        }
    }
}

/// Local (Cundall 1987) damping of each moving particle's unbalanced force, per component:
/// `a_c ← a_c − α |a_c| sign(v_c)`, the same rule as the MPM solver applies to its nodal forces
/// (paper 002's Anura3D runs use α = 0.05). It removes a fraction α of the work of the net
/// force on every particle and leaves a particle at rest, or one whose forces balance, alone.
fn local_damping<const D: usize>(
    alpha: f64,
    is_wall: &[bool],
    velocity: &[SVector<f64, D>],
    deriv: &mut [Deriv<D>],
) {
    deriv
        .par_iter_mut()
        .zip(velocity.par_iter())
        .zip(is_wall.par_iter())
        .with_min_len(2048)
        .for_each(|((d, v), &wall)| {
            if wall {
                return;
            }
            for c in 0..D {
                // f64::signum(0.0) is 1: a component at rest is left alone.
                if v[c] != 0.0 {
                    d.acc[c] -= alpha * d.acc[c].abs() * v[c].signum();
                }
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_damping_removes_alpha_of_the_force_along_the_motion() {
        // Cundall (1987): a_c − α |a_c| sign(v_c). Falling particle with a = g: a(1 − α);
        // rising against gravity: |a|(1 + α); at rest or a wall: untouched.
        let g = -9.81;
        let mut d = vec![
            Deriv::<2> {
                acc: SVector::<f64, 2>::new(2.0, g),
                ..Default::default()
            };
            4
        ];
        let v = vec![
            SVector::<f64, 2>::new(1.0, -3.0),
            SVector::<f64, 2>::new(-1.0, 3.0),
            SVector::<f64, 2>::new(0.0, 0.0),
            SVector::<f64, 2>::new(1.0, -3.0),
        ];
        let wall = vec![false, false, false, true];
        local_damping(0.05, &wall, &v, &mut d);
        assert_eq!(d[0].acc, SVector::<f64, 2>::new(2.0 * 0.95, g * 0.95));
        assert_eq!(d[1].acc, SVector::<f64, 2>::new(2.0 * 1.05, g * 1.05));
        assert_eq!(d[2].acc, SVector::<f64, 2>::new(2.0, g));
        assert_eq!(d[3].acc, SVector::<f64, 2>::new(2.0, g));
    }
}
