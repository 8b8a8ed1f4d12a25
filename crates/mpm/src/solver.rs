//! `Mpm<D>`: the explicit MPM solver. [`Mpm::new`] assembles it once from the scene (material
//! models, columns, initial stress, contact, volumetric smoothing, the stage plan, the facts);
//! [`Solver::step`] runs the plan, timing every stage. The stages themselves live in their own
//! files (crate docs, "Layout").

use crate::constitutive::VolumetricSmoothing;
use crate::contact::{Contact, ContactCache};
use crate::geostatic;
use crate::grid::Grid;
use crate::health;
use crate::materials::{self, MaterialModel};
use crate::numerics::{MpmNumerics, Transfer};
use crate::periodic::PeriodicGrid;
use crate::plan::{build_plan, Plan};
use crate::report;
use crate::shape::Shape1;
use crate::sleep::Sleep;
use crate::transfer::{Slabs, Stencil};
use crate::water::{Carrier, TwoPhase, WaterGrid, WaterState};
use landslide_core::columns::Column;
use landslide_core::geometry::Aabb;
use landslide_core::scene::{Scene, SceneError};
use landslide_core::sleep::SleepBounds;
use landslide_core::stages::StageClock;
use landslide_core::{MethodReport, OptionalColumns, ParticleStore, Solver, StepError};
use nalgebra::SVector;

/// The stage enum lives with the plan; re-exported here, where it always was.
pub use crate::plan::Stage;

/// Explicit MPM over the shared particle store.
pub struct Mpm<const D: usize> {
    // The points and what they are made of.
    pub(crate) store: ParticleStore<D>,
    pub(crate) num: MpmNumerics,
    pub(crate) models: Vec<MaterialModel>,
    pub(crate) gravity: SVector<f64, D>,
    pub(crate) domain: Aabb<D>,
    // The grid and the transfers.
    pub(crate) dx: f64,
    pub(crate) inv_dx: f64,
    pub(crate) shape: Shape1,
    pub(crate) grid: Grid<D>,
    pub(crate) stencils: Vec<Stencil<D>>,
    pub(crate) slabs: Slabs,
    /// Nodes lighter than this are empty (a relative cut on the mean point mass).
    pub(crate) mass_cut: f64,
    /// Σ N_i v_i per point (the move velocity), scratch.
    pub(crate) v_move: Vec<SVector<f64, D>>,
    /// The points' velocities before this step's G2P (kept only when local damping is on).
    pub(crate) v_before_g2p: Vec<SVector<f64, D>>,
    // The boundaries: the rules and, per grid box, which nodes they act on.
    pub(crate) contact: Option<Contact<D>>,
    pub(crate) contact_cache: ContactCache<D>,
    /// The periodic direction (`numerics.mpm.periodic`) and its ghost nodes.
    pub(crate) periodic: Option<PeriodicGrid>,
    /// `Σ m g·Δx` of the periodic wraps so far (J): the potential energy the wraps took out
    /// of the positions ([`Solver::potential_energy_offset_j`]).
    pub(crate) wrapped_potential_j: f64,
    // The constitutive update.
    pub(crate) smoothing: VolumetricSmoothing,
    /// Per-point zero state when no law carries state (keeps the parallel zip uniform).
    pub(crate) no_state: Vec<f64>,
    // The water field of a two-phase scene (None: dry or water-only, nothing allocated).
    pub(crate) water: Option<WaterState<D>>,
    /// Sleeping points (`numerics.sleep`; None when off, `crate::sleep`).
    pub(crate) sleep: Option<Sleep>,
    /// Whether the store was reordered since the stencils were last built.
    pub(crate) reordered: bool,
    // The plan and the run's bookkeeping.
    pub(crate) plan: Plan,
    pub(crate) clock: StageClock,
    pub(crate) facts: serde_json::Map<String, serde_json::Value>,
    pub(crate) steps: u64,
    pub(crate) dt_last: f64,
}

impl<const D: usize> Mpm<D> {
    /// Build the solver for `scene` from its seeded points (one per lattice point of spacing
    /// dp, volume dp^D). Reads `numerics.mpm`, allocates the store columns the scene needs and
    /// sets the initial stress.
    pub fn new(scene: &Scene<D>, mut store: ParticleStore<D>) -> Result<Self, SceneError> {
        let file = scene.file_label.as_str();
        let num = MpmNumerics::from_value(&scene.numerics.mpm, file)?;
        health::check_seeded(scene, &store)?;
        let mut models = materials::build(scene, &store, num.sound_speed_factor)?;
        let mut two_phase = TwoPhase::new(scene, &num, &mut models)?;
        if let Some(tp) = two_phase.as_mut() {
            tp.level = geostatic::still_water_level(scene, tp, &store);
        }
        if two_phase.is_some() && num.transfer == Transfer::Apic {
            return Err(SceneError::new(
                file,
                "numerics.mpm.transfer",
                "apic is not available with saturated soil (the two-phase step blends FLIP/PIC per field): use flip_pic",
            ));
        }
        let dx = num
            .cell_size
            .unwrap_or(scene.dp * num.particles_per_direction as f64);
        let periodic = match &num.periodic {
            None => None,
            Some(_) if two_phase.is_some() => {
                return Err(SceneError::new(
                    file,
                    "numerics.mpm.periodic",
                    "a periodic direction is not available with saturated soil (the water field is not wrapped)",
                ))
            }
            Some(spec) => Some(PeriodicGrid::new(spec, dx, &scene.domain, file)?),
        };
        landslide_core::nonlocal::check_scene(
            scene,
            periodic.as_ref().map(|_| "numerics.mpm.periodic"),
        )?;
        if let Some(p) = &periodic {
            // Seeded points outside the period start at their image inside it (the grid box
            // is the period; the driver's energy starts from these positions).
            for x in store.position.iter_mut() {
                *x = p.wrap_position(*x);
            }
        }
        let sleep_bounds = SleepBounds::of(scene);
        if sleep_bounds.is_some() {
            let why = if two_phase.is_some() {
                Some("sleeping is not available in MPM with saturated soil (the pore pressure of a resting skeleton still changes): set it to false")
            } else if periodic.is_some() {
                Some("sleeping is not available in MPM with a periodic direction (numerics.mpm.periodic): set it to false")
            } else {
                None
            };
            if let Some(why) = why {
                return Err(SceneError::new(file, "numerics.sleep.enabled", why));
            }
        }
        let state_len = allocate_columns(&mut store, &models, &num, two_phase.as_ref());
        if sleep_bounds.is_some() {
            store.allocate(Column::SleepClock, 0);
        }
        let k0 = match &two_phase {
            Some(tp) => {
                geostatic::set_two_phase_initial_state(scene, &num, &models, tp, &mut store)?
            }
            None => {
                geostatic::set_hydrostatic_water(scene, &num, &models, &mut store);
                geostatic::set_initial_stress(scene, &num, &models, &mut store)?
            }
        };
        let contact = Contact::from_scene(scene, &num, dx);
        let smoothing = match &two_phase {
            Some(_) => VolumetricSmoothing::none(models.len()),
            None => VolumetricSmoothing::new(&models, &num, dx),
        };
        let plan = build_plan(
            scene,
            &num,
            &models,
            &smoothing.materials,
            two_phase.is_some(),
            sleep_bounds.is_some(),
        );
        let initial = geostatic::initial_stress_kind(scene, &num);
        let mut facts = report::scene_facts(&num, dx, initial, &models, &smoothing.materials, &k0);
        if let Some(tp) = &two_phase {
            report::two_phase_facts(&mut facts, tp, &models);
        }
        let n = store.len();
        let mean_mass = store.mass.iter().sum::<f64>() / n as f64;
        let mpm = Self {
            no_state: if state_len == 0 {
                vec![0.0; n]
            } else {
                Vec::new()
            },
            store,
            models,
            gravity: scene.gravity,
            domain: scene.domain,
            dx,
            inv_dx: 1.0 / dx,
            shape: Shape1::new(num.shape, scene.dp, dx),
            grid: Grid::new(dx),
            stencils: Vec::new(),
            slabs: Slabs::default(),
            mass_cut: 1e-9 * mean_mass,
            v_move: Vec::new(),
            v_before_g2p: Vec::new(),
            contact_cache: ContactCache::new(contact.as_ref(), &num, dx),
            contact,
            periodic,
            wrapped_potential_j: 0.0,
            smoothing,
            water: two_phase.map(|setup| WaterState {
                setup,
                grid: WaterGrid::default(),
                cell_means: Default::default(),
                exchange_unmatched: 0.0,
                exchange_scratch: Vec::new(),
                node_outflow: Vec::new(),
                node_target: Vec::new(),
                node_exchange: Vec::new(),
                equalise: Default::default(),
            }),
            sleep: sleep_bounds.map(Sleep::new),
            reordered: true,
            clock: StageClock::new(plan.stages.len()),
            plan,
            facts,
            steps: 0,
            dt_last: 0.0,
            num,
        };
        mpm.check_initial_state(file)?;
        Ok(mpm)
    }

    /// The stages a step runs, in order.
    pub fn stages(&self) -> &[Stage] {
        &self.plan.stages
    }

    /// The store, for set-ups a scene file cannot state (a test's or a study's initial
    /// excess pore pressure, say). The caller keeps it consistent: same points, same order,
    /// the columns the solver allocated.
    pub fn store_mut(&mut self) -> &mut ParticleStore<D> {
        &mut self.store
    }

    /// The two-phase set-up (None for a dry or water-only scene).
    pub fn two_phase(&self) -> Option<&TwoPhase> {
        self.water.as_ref().map(|w| &w.setup)
    }

    /// The parsed `numerics.mpm`.
    pub fn numerics(&self) -> &MpmNumerics {
        &self.num
    }

    /// Grid cell size dx (m).
    pub fn cell_size(&self) -> f64 {
        self.dx
    }

    /// The grid of the last step (nodes with mass are the active grid).
    pub fn grid(&self) -> &Grid<D> {
        &self.grid
    }

    /// The stage methods are `#[inline(never)]`: one symbol per stage, so callgrind's inclusive
    /// counts read per stage (one call per step, so the call costs nothing measurable).
    fn run_stage(&mut self, stage: Stage, dt: f64) -> Result<(), StepError> {
        match stage {
            Stage::Reorder => {
                if self.steps.is_multiple_of(self.num.reorder_interval as u64) {
                    self.reorder();
                }
            }
            Stage::Stencils => self.build_stencils(),
            Stage::P2g => self.p2g(),
            Stage::NodalVelocity => self.nodal_velocity(),
            Stage::Damping => self.nodal_damping(),
            Stage::PointDamping => self.point_damping(),
            Stage::Integrate => self.integrate(dt),
            Stage::InterpolatedContact => self.interpolated_contact(),
            Stage::Contact => self.grid_contact(),
            Stage::G2p => self.g2p(),
            Stage::Remap => self.remap(),
            Stage::RemapContact => self.remap_contact(),
            Stage::Constitutive => self.constitutive(dt),
            Stage::Move => self.move_points(dt),
            Stage::Project => self.project()?,
            Stage::Check => self.check()?,
            Stage::P2gTwoPhase => self.p2g_two_phase(),
            Stage::WaterNodalVelocity => self.water_nodal_velocity(),
            Stage::WaterInterpolatedContact => self.water_interpolated_contact(),
            Stage::DragIntegrate => self.drag_integrate(dt),
            Stage::WaterContact => self.water_contact(),
            Stage::G2pTwoPhase => self.g2p_two_phase(),
            Stage::RemapTwoPhase => self.remap_two_phase(dt),
            Stage::WaterRemapContact => self.water_remap_contact(),
            Stage::ConstitutiveTwoPhase => self.constitutive_two_phase(dt),
            Stage::WaterExchange => self.water_exchange(dt),
            Stage::WaterEqualise => self.water_equalise(dt),
            Stage::PeriodicFold => self.periodic_fold(),
            Stage::PeriodicSync => self.periodic_sync(),
            Stage::PeriodicWrap => self.periodic_wrap(),
            Stage::Sleep => self.tick_sleep(dt),
        }
        Ok(())
    }
}

/// Columns: stress always (the internal force reads it; EOS laws keep −pI + 2ηD'); law state
/// only if a law carries some; affine only for APIC. J lives in `volume`. A two-phase scene
/// also gets `pore_pressure`, `water_velocity` (the bodies' initial velocity for the points
/// that carry water) and `porosity` (n0 for saturated points, 1 for water points, 0 for dry
/// ones). Returns the law state length per point.
fn allocate_columns<const D: usize>(
    store: &mut ParticleStore<D>,
    models: &[MaterialModel],
    num: &MpmNumerics,
    two_phase: Option<&TwoPhase>,
) -> usize {
    let state_len = models.iter().map(|m| m.state_len).max().unwrap_or(0);
    store.allocate_optional(OptionalColumns {
        stress: true,
        plastic_state_len: state_len,
        affine: num.transfer == Transfer::Apic,
        pore_pressure: two_phase.is_some(),
        water_velocity: two_phase.is_some(),
        ..Default::default()
    });
    if let Some(tp) = two_phase {
        store.allocate(Column::Porosity, 0);
        let porosity = store.porosity.as_mut().expect("just allocated");
        let water_velocity = store.water_velocity.as_mut().expect("just allocated");
        for i in 0..store.phase.len() {
            let (n, carries) = match tp.carrier(store.phase[i], store.material[i]) {
                Carrier::Dry => (0.0, false),
                Carrier::Saturated(p) => (p.porosity, true),
                Carrier::Water => (1.0, true),
            };
            porosity[i] = n;
            if carries {
                water_velocity[i] = store.velocity[i];
            }
        }
    }
    state_len
}

impl<const D: usize> Solver<D> for Mpm<D> {
    fn method(&self) -> &'static str {
        "mpm"
    }

    fn store(&self) -> &ParticleStore<D> {
        &self.store
    }

    /// The time-step rule (`timestep.rs`).
    fn stable_dt(&self) -> f64 {
        self.stable_time_step()
    }

    fn step(&mut self, dt: f64) -> Result<(), StepError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::Other(format!(
                "time step must be positive and finite, got {dt}"
            )));
        }
        for k in 0..self.plan.stages.len() {
            let started = std::time::Instant::now();
            self.run_stage(self.plan.stages[k], dt)?;
            self.clock.lap(k, started);
        }
        self.steps += 1;
        self.dt_last = dt;
        Ok(())
    }

    fn potential_energy_offset_j(&self) -> f64 {
        -self.wrapped_potential_j
    }

    /// Stage names, skipped terms and facts (`report.rs`), with `stage_wall_seconds`.
    fn report(&self) -> MethodReport {
        self.method_report()
    }

    fn store_mut(&mut self) -> Option<&mut ParticleStore<D>> {
        Some(&mut self.store)
    }

    /// The step counter and the last dt (`checkpoint.rs`).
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
