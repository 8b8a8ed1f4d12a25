//! `Sph<D>`: the solver's state, its assembly from the scene and the plan loop of a step.
//!
//! Each part of the solver lives in its own file of `solver/`, and each stage of the plan is
//! a method there (the table is in the crate docs, "Layout").

mod active;
mod boundaries;
mod checkpoint;
mod columns;
mod constitutive;
mod health;
mod integrate;
mod interact;
mod materials;
mod multiphase;
mod neighbours;
mod nonlocal;
mod plan;
mod pressure;
mod report;
mod sleeping;
mod timestep;

pub use plan::Stage;

use crate::kernel::Kernel;
use crate::numerics::{Integrator, SphNumerics};
use crate::pass::Deriv;
use boundaries::{periodic_direction, Walls};
use columns::{cap, Columns};
use integrate::Saved;
use landslide_core::neighbour::Periodic;
use landslide_core::scene::{Scene, SceneError};
use landslide_core::{MethodReport, ParticleStore, Solver, StepError};
use landslide_rheology::{PressureSource, Rheology};
use materials::Materials;
use multiphase::Multiphase;
use nalgebra::{SMatrix, SVector};
use neighbours::Neighbours;
use plan::{Flags, Plan};
use pressure::Work;
use rayon::prelude::*;
use sleeping::Sleeping;
use timestep::StepBounds;

/// Weakly compressible SPH solver (see the crate docs for the equations).
pub struct Sph<const D: usize> {
    store: ParticleStore<D>,
    num: SphNumerics,
    kernel: Kernel,
    gravity: SVector<f64, D>,
    periodic: Option<Periodic>,
    /// Per-material EOS and law parameters (`materials.rs`).
    mats: Materials,
    /// Soil and water as two phases, in scenes with saturated soil (`multiphase.rs`).
    multi: Option<Multiphase<D>>,
    /// The optional terms the scene needs, and the plan built from them (`plan.rs`).
    flags: Flags,
    plan: Plan,
    /// The solver's per-particle columns, permuted with the store (`columns.rs`).
    cols: Columns<D>,
    /// The scene's boundaries and the wall-particle counts (`boundaries.rs`).
    walls: Walls<D>,
    /// Neighbour lists and their skin bookkeeping (`neighbours.rs`).
    lists: Neighbours<D>,
    /// Inputs of the interaction pass, rebuilt every step (`pressure.rs`).
    work: Work<D>,
    /// Outputs of the last interaction pass.
    deriv: Vec<Deriv<D>>,
    vgrad: Vec<SMatrix<f64, D, D>>,
    /// The symplectic predictor's start-of-step state (`integrate.rs`).
    saved: Saved<D>,
    /// What bounds the next time step (`timestep.rs`).
    bounds: StepBounds,
    /// Steps taken.
    steps: usize,
    /// `Σ m g·Δx` of the periodic wraps so far (J): the potential energy the wraps took out
    /// of the positions ([`Solver::potential_energy_offset_j`]).
    wrapped_potential_j: f64,
    /// Sleeping particles (`numerics.sleep`, `sleeping.rs`); None when it is off.
    sleep: Option<Sleeping>,
}

impl<const D: usize> Sph<D> {
    /// Assemble the solver: `numerics.sph`, the materials, wall particles from the scene's
    /// boundaries, optional columns, the stage plan, and a first force evaluation (for the
    /// first dt).
    pub fn new(scene: &Scene<D>, mut store: ParticleStore<D>) -> Result<Self, SceneError> {
        let file = scene.file_label.as_str();
        let (num, alpha_set) = numerics(scene)?;
        require_material_and_particles(scene, &store)?;
        let kernel = Kernel::new(num.kernel, num.coefh * (D as f64).sqrt() * scene.dp, D);
        let mut mats = Materials::new(scene, &store, &num, kernel.h)?;
        mats.set_phase_artificial_viscosity(&num, alpha_set);
        let periodic = periodic_direction::<D>(&num, &kernel, file)?;
        landslide_core::nonlocal::check_scene(
            scene,
            periodic.as_ref().map(|_| "numerics.sph.periodic"),
        )?;
        let mut cols = Columns::moving(store.len());
        let walls = Walls::add(
            scene, &num, kernel.h, periodic, &mats, &mut store, &mut cols,
        )?;
        let slip = cols.full.contains(&0.0);
        let multi = Multiphase::new(scene, &store, &mats)?;
        if multi.is_some() {
            num.check_multiphase(file)?;
        }
        let flags = Flags::new(
            mats.any_full_stress,
            mats.any_eos_viscous,
            slip,
            multi.is_some(),
            &num,
        );
        // Dry full-stress laws start from σ = 0 (the scene seeds no initial stress; an isotropic
        // geostatic start was tried and made mediterranean-2d fail earlier, step ≈ 400 vs 590);
        // saturated ones from the K0 effective stress (`multiphase.rs`).
        let sleep = landslide_core::sleep::SleepBounds::of(scene).map(Sleeping::new);
        if sleep.is_some() && multi.is_some() {
            // A sleeper's pass inputs would keep a pore pressure the water around it changes
            // (and a restored run would recompute them from the new one); MPM refuses it too.
            return Err(SceneError::new(
                file,
                "numerics.sleep.enabled",
                "sleeping is not supported with saturated soil (soil and water as two phases)",
            ));
        }
        if sleep.is_some() && num.integrator != Integrator::Symplectic {
            return Err(SceneError::new(
                file,
                "numerics.sleep.enabled",
                "sleeping needs numerics.sph.integrator \"symplectic\" (Verlet's update reads \
                 every particle's previous step)",
            ));
        }
        let mut optional = mats.optional_columns();
        optional.pore_pressure = multi.is_some();
        optional.sleep_clock = sleep.is_some();
        store.allocate_optional(optional);
        if num.hydrostatic_init && scene.gravity.norm() > 0.0 {
            mats.hydrostatic_density(&mut store, &scene.gravity, scene.dp);
            if let Some(m) = &multi {
                m.initial_state(&mats, &mut store, &scene.gravity, scene.dp);
            }
        }
        let plan = Plan::new(
            &num,
            &flags,
            scene.boundaries.is_empty(),
            sleep.is_some(),
            &mats.skipped,
        );
        let n = store.len();
        if flags.eos_dev {
            cols.eta = vec![0.0; n];
        }
        let mut sph = Sph {
            store,
            num,
            kernel,
            gravity: scene.gravity,
            periodic,
            mats,
            multi,
            flags,
            plan,
            cols,
            walls,
            lists: Neighbours::default(),
            work: Work::new(n, flags.art),
            deriv: vec![Deriv::default(); n],
            vgrad: vec![SMatrix::zeros(); n],
            saved: Saved::default(),
            bounds: StepBounds::default(),
            steps: 0,
            wrapped_potential_j: 0.0,
            sleep,
        };
        sph.start();
        Ok(sph)
    }

    /// Volumes from the seeded densities, the Verlet history, and a first evaluation so that
    /// `stable_dt()` has data before the first step.
    fn start(&mut self) {
        let st = &mut self.store;
        for i in 0..st.len() {
            st.volume[i] = st.mass[i] / st.density[i];
        }
        if self.num.integrator == Integrator::Verlet {
            self.cols.prev_v = st.velocity.clone();
            self.cols.prev_rho = st.density.clone();
        }
        let dt0 = self.num.cfl * self.kernel.h / self.mats.c_max;
        self.bin(0.0);
        self.pore_pressure();
        self.pressure();
        if self.flags.art {
            self.artificial_stress();
        }
        self.interact(false, dt0);
    }

    /// Smoothing length h.
    pub fn h(&self) -> f64 {
        self.kernel.h
    }

    /// Largest sound speed used (m/s).
    pub fn sound_speed(&self) -> f64 {
        self.mats.c_max
    }

    /// Number of wall (boundary) particles added from the scene's boundaries.
    pub fn wall_particles(&self) -> usize {
        self.walls.particles
    }

    /// Wall particles whose neighbour lists the last build made (those within reach of the
    /// moving material, `numerics.sph.active_walls`; all of them when it is off).
    pub fn active_wall_particles(&self) -> usize {
        self.lists.active.last
    }

    /// Heap bytes held by the store, the solver's own columns, scratch buffers and the
    /// neighbour list (capacities, so what is really allocated).
    pub fn heap_bytes(&self) -> usize {
        self.store.heap_bytes()
            + self.cols.heap_bytes()
            + self.saved.heap_bytes()
            + self.work.heap_bytes()
            + cap(&self.deriv)
            + cap(&self.vgrad)
            + self.lists.list.heap_bytes()
            + self.multi.as_ref().map_or(0, |m| m.masks.heap_bytes())
    }

    /// The stage list of a step.
    pub fn stages(&self) -> &[Stage] {
        &self.plan.stages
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
}

/// `numerics.sph` with the defaults that depend on the scene (soil scenes: see
/// `SphNumerics::resolve_defaults`).
/// Also returns whether the scene set the artificial viscosity itself (multiphase scenes then
/// use it for every phase; otherwise each phase takes its own default).
fn numerics<const D: usize>(scene: &Scene<D>) -> Result<(SphNumerics, bool), SceneError> {
    let mut num = SphNumerics::from_value(&scene.numerics.sph, scene.file_label.as_str())?;
    let alpha_set = num.artificial_viscosity.is_some();
    num.resolve_defaults(
        scene
            .materials
            .iter()
            .any(|m| Rheology::<D>::pressure_source(&m.law) == PressureSource::FullStress),
    );
    Ok((num, alpha_set))
}

fn require_material_and_particles<const D: usize>(
    scene: &Scene<D>,
    store: &ParticleStore<D>,
) -> Result<(), SceneError> {
    let file = scene.file_label.as_str();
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
    Ok(())
}

impl<const D: usize> Solver<D> for Sph<D> {
    fn method(&self) -> &'static str {
        "sph"
    }

    fn store(&self) -> &ParticleStore<D> {
        &self.store
    }

    fn stable_dt(&self) -> f64 {
        self.bounds
            .stable_dt(self.kernel.h, self.mats.c_max, self.num.cfl)
    }

    fn step(&mut self, dt: f64) -> Result<(), StepError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::Other(format!("invalid time step {dt}")));
        }
        self.nonlocal_strain();
        for k in 0..self.plan.stages.len() {
            let t0 = std::time::Instant::now();
            match self.plan.stages[k] {
                Stage::Bin => self.bin(dt),
                Stage::PorePressure => self.pore_pressure(),
                Stage::Pressure => self.pressure(),
                Stage::ArtificialStress => self.artificial_stress(),
                Stage::Interact { grad } | Stage::InteractMulti { grad } => self.interact(grad, dt),
                Stage::Predict => self.predict(dt),
                Stage::PredictStress => self.predict_stress(dt),
                Stage::Constitutive => self.constitutive(dt),
                Stage::Correct => self.correct(dt),
                Stage::Verlet => self.verlet(dt),
                Stage::SmoothStress => self.smooth_stress(),
                Stage::WallContact => self.wall_contact(),
                Stage::Sleep => self.sleep_stage(dt),
                Stage::Check => self.check()?,
            }
            self.plan.clock.lap(k, t0);
        }
        if let Some(p) = self.periodic {
            // Particles that left at one end re-enter at the other; the potential energy of
            // the jump is kept, so the energy check follows the unwrapped motion.
            let g = self.gravity;
            let (mass, phase) = (&self.store.mass, &self.store.phase);
            self.wrapped_potential_j += self
                .store
                .position
                .par_iter_mut()
                .enumerate()
                .with_min_len(4096)
                .map(|(i, x)| {
                    let before = *x;
                    *x = p.wrap_position(before);
                    if phase[i].is_fluid_or_soil() && *x != before {
                        mass[i] * g.dot(&(before - *x))
                    } else {
                        0.0
                    }
                })
                .sum::<f64>();
        }
        self.steps += 1;
        self.lists.active.stepped();
        Ok(())
    }

    fn potential_energy_offset_j(&self) -> f64 {
        -self.wrapped_potential_j
    }

    fn health_limits(&self) -> landslide_core::HealthLimits {
        health::health_limits()
    }

    fn report(&self) -> MethodReport {
        self.method_report()
    }

    fn store_mut(&mut self) -> Option<&mut ParticleStore<D>> {
        Some(&mut self.store)
    }

    /// Counters, step bounds, the neighbour list and the solver's columns (`checkpoint.rs`).
    fn save_state(&self, out: &mut landslide_core::checkpoint::StateWriter) -> Result<(), String> {
        self.write_state(out);
        Ok(())
    }

    fn restore_state(
        &mut self,
        input: &mut landslide_core::checkpoint::StateReader<'_>,
    ) -> Result<(), String> {
        self.read_state(input)
    }
}
