//! `Mpm<D>`: the explicit MPM solver, assembled once from the scene as a list of stages.

use crate::contact::{apply_all, Condition, Contact};
use crate::geostatic;
use crate::grid::Grid;
use crate::materials::{self, MaterialModel};
use crate::numerics::{InitialStress, MpmNumerics, Scheme, ShapeKind, Transfer};
use crate::shape::Shape1;
use crate::transfer::{gradient, scatter, Slabs, Stencil};
use landslide_core::geometry::Aabb;
use landslide_core::scene::{Scene, SceneError};
use landslide_core::{MethodReport, OptionalColumns, ParticleStore, Phase, Solver, StepError};
use landslide_rheology::{PressureSource, Rheology, StressInput};
use nalgebra::{Matrix3, SMatrix, SVector};
use rayon::prelude::*;

/// One named stage of a step (the list is fixed when the solver is built).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Reorder the store by grid cell every `reorder_interval` steps (memory locality).
    Reorder,
    /// Bounding box → active grid; shape-function stencils; slab buckets.
    Stencils,
    /// P2G: mass, momentum, internal force −Σ V σ ∇N.
    P2g,
    /// Nodal velocity p/m and gravity m g.
    NodalVelocity,
    /// Terrain and wall contact on the interpolated nodal velocities p/m.
    InterpolatedContact,
    /// Local (Cundall) damping of the unbalanced nodal force.
    Damping,
    /// v_i ← v_i + dt f_i/m_i.
    Integrate,
    /// Terrain and wall contact on the nodes.
    Contact,
    /// G2P: particle velocity (FLIP/PIC blend or APIC) and grid velocity for the move.
    G2p,
    /// MUSL: map the updated particle momenta back to the grid.
    Remap,
    /// MUSL: contact again on the remapped nodal velocities.
    RemapContact,
    /// Velocity gradient L = Σ v_i ⊗ ∇N_i, volume ratio J, density, EOS pressure, stress
    /// update through the rheology trait.
    Constitutive,
    /// x_p ← x_p + dt Σ N_i v_i.
    Move,
    /// Points slightly behind a boundary are put back on it (deep ones stop the run).
    Project,
    /// NaN, domain and penetration checks.
    Check,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Reorder => "reorder points by cell",
            Stage::Stencils => "active grid + shape-function stencils",
            Stage::P2g => "P2G (mass, momentum, internal force)",
            Stage::NodalVelocity => "nodal velocity + gravity",
            Stage::InterpolatedContact => "grid contact on interpolated velocities",
            Stage::Damping => "local damping",
            Stage::Integrate => "grid integrate",
            Stage::Contact => "grid contact (terrain, walls)",
            Stage::G2p => "G2P (particle velocity)",
            Stage::Remap => "MUSL remap of momenta",
            Stage::RemapContact => "grid contact on remapped velocities",
            Stage::Constitutive => "velocity gradient + constitutive update (rheology)",
            Stage::Move => "move points",
            Stage::Project => "project points onto boundaries",
            Stage::Check => "checks (NaN, domain, penetration)",
        }
    }
}

/// Explicit MPM over the shared particle store.
pub struct Mpm<const D: usize> {
    store: ParticleStore<D>,
    num: MpmNumerics,
    models: Vec<MaterialModel>,
    gravity: SVector<f64, D>,
    domain: Aabb<D>,
    dx: f64,
    inv_dx: f64,
    shape: Shape1,
    contact: Option<Contact<D>>,
    grid: Grid<D>,
    stencils: Vec<Stencil<D>>,
    /// Contact cache, rebuilt once per step: nodes in a boundary's band (`contact_nodes`),
    /// the end of each one's run in `conds`, and whether it stuck in this step's contact
    /// (read by the MUSL remap contact).
    contact_nodes: Vec<u32>,
    contact_end: Vec<u32>,
    conds: Vec<Condition<D>>,
    stuck: Vec<bool>,
    /// Per node: within `near_distance` of a boundary (only near points are projected).
    near: Vec<bool>,
    near_distance: f64,
    /// Grid box the contact cache was built for.
    cache_layout: Option<crate::grid::Layout<D>>,
    slabs: Slabs,
    /// Σ N_i v_i per point (the move velocity), scratch.
    v_move: Vec<SVector<f64, D>>,
    /// Volumetric smoothing: per material whether it is smoothed (EOS laws only; see
    /// `MpmNumerics::volumetric_smoothing`), whether any is, per point the step's volume ratio
    /// and cell, and per cell Σ V ΔJ (then Σ V p) and Σ V.
    smooth_mat: Vec<bool>,
    smooth: bool,
    dj: Vec<f64>,
    cell_of: Vec<u32>,
    cell_sum: Vec<[f64; 2]>,
    /// Per-point zero state when no law carries state (keeps the parallel zip uniform).
    no_state: Vec<f64>,
    stages: Vec<Stage>,
    skipped: Vec<String>,
    facts: serde_json::Map<String, serde_json::Value>,
    mass_cut: f64,
    steps: u64,
    dt_last: f64,
    /// Wall seconds per stage (same order as `stages`) when profiling is on.
    stage_seconds: Option<Vec<f64>>,
}

impl<const D: usize> Mpm<D> {
    /// Build the solver for `scene` from its seeded points (one per lattice point of spacing
    /// dp, volume dp^D). Reads `numerics.mpm`, allocates the store columns the scene needs and
    /// sets the initial stress.
    pub fn new(scene: &Scene<D>, mut store: ParticleStore<D>) -> Result<Self, SceneError> {
        let file = scene.file_label.as_str();
        let num = MpmNumerics::from_value(&scene.numerics.mpm, file)?;
        if store.is_empty() {
            return Err(SceneError::new(
                file,
                "bodies",
                "no material points were seeded",
            ));
        }
        if let Some(i) = store
            .phase
            .iter()
            .position(|p| matches!(p, Phase::Boundary | Phase::Rigid))
        {
            return Err(SceneError::new(
                file,
                "bodies",
                format!(
                    "particle id {} has phase {:?}, which the MPM does not model",
                    store.id[i], store.phase[i]
                ),
            ));
        }
        if let Some(&m) = store
            .material
            .iter()
            .find(|&&m| m as usize >= scene.materials.len())
        {
            return Err(SceneError::new(
                file,
                "materials",
                format!("material index {m} out of range"),
            ));
        }
        let models = materials::build(scene, &store, num.sound_speed_factor)?;
        let dx = num
            .cell_size
            .unwrap_or(scene.dp * num.particles_per_direction as f64);
        let shape = Shape1::new(num.shape, scene.dp, dx);

        // Columns: stress always (the internal force reads it; EOS laws keep −pI + 2ηD');
        // law state only if a law carries some; affine only for APIC. J lives in `volume`.
        let state_len = models.iter().map(|m| m.state_len).max().unwrap_or(0);
        store.allocate_optional(OptionalColumns {
            stress: true,
            plastic_state_len: state_len,
            affine: num.transfer == Transfer::Apic,
            ..Default::default()
        });

        let g = scene.gravity.norm();
        let mut facts = serde_json::Map::new();
        let initial = num.initial_stress.unwrap_or(if g > 0.0 {
            InitialStress::Geostatic
        } else {
            InitialStress::Zero
        });
        let any_full = models
            .iter()
            .any(|m| m.source == PressureSource::FullStress);
        let mut skipped = Vec::new();
        if initial == InitialStress::Geostatic && any_full && g > 0.0 {
            let g_hat = scene.gravity / g;
            let mut k0s = Vec::with_capacity(models.len());
            for m in &models {
                let k0 = match num.k0 {
                    Some(k) => k,
                    None if m.source == PressureSource::FullStress => {
                        geostatic::measured_k0::<D>(&m.law, m.rho0, &g_hat).ok_or_else(|| {
                            SceneError::new(
                                file,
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
                    facts.insert(format!("k0.{}", m.name), k0.into());
                }
            }
            let sv = geostatic::overburden(&store.position, &store.mass, &scene.gravity, scene.dp);
            let stress = store.stress.as_mut().expect("allocated above");
            for i in 0..sv.len() {
                let m = store.material[i] as usize;
                if models[m].source == PressureSource::FullStress {
                    stress[i] = geostatic::k0_stress(sv[i], k0s[m], &g_hat);
                    store.pressure[i] = -stress[i].trace() / 3.0;
                }
            }
        } else if any_full {
            skipped.push(
                "geostatic initial stress (numerics.mpm.initial_stress = zero or no gravity)"
                    .to_string(),
            );
        }

        let contact = if scene.boundaries.is_empty() {
            skipped.push("grid contact (no boundaries)".to_string());
            None
        } else {
            // A hair under the nominal band, so a node exactly one band away (a wall on a grid
            // line) is outside it whatever the rounding of its coordinate; the no-slip band is
            // a hair over its nominal value, so a node on the surface (distance 0) is held.
            Some(Contact {
                boundaries: scene.boundaries.clone(),
                band: num.contact_distance * dx * (1.0 - 1e-9),
                no_slip_band: num.no_slip_distance * dx * (1.0 - 1e-9) + 1e-9 * dx,
            })
        };

        // A point behind a boundary at the end of a step is within √D dx/2 (to its stencil's
        // centre node at the step's start) + |v| dt ≤ cfl dx of that node, and the signed
        // distance is 1-Lipschitz, so that node is within this distance of the boundary.
        let near_distance = contact.as_ref().map_or(0.0, |c| {
            c.band.max((0.5 * (D as f64).sqrt() + num.cfl) * dx * 1.01)
        });
        let mut stages = vec![
            Stage::Reorder,
            Stage::Stencils,
            Stage::P2g,
            Stage::NodalVelocity,
        ];
        if contact.is_some() {
            stages.push(Stage::InterpolatedContact);
        }
        if num.damping > 0.0 {
            stages.push(Stage::Damping);
        } else {
            skipped.push("local damping (numerics.mpm.damping = 0)".to_string());
        }
        stages.push(Stage::Integrate);
        if contact.is_some() {
            stages.push(Stage::Contact);
        }
        stages.push(Stage::G2p);
        if num.scheme == Scheme::Musl {
            stages.push(Stage::Remap);
            if contact.is_some() {
                stages.push(Stage::RemapContact);
            }
        } else {
            skipped.push("MUSL remap (numerics.mpm.scheme = usl)".to_string());
        }
        stages.extend([Stage::Constitutive, Stage::Move]);
        if contact.is_some() {
            stages.push(Stage::Project);
        }
        stages.push(Stage::Check);

        facts.insert("cell_size_m".into(), dx.into());
        facts.insert("shape".into(), format!("{:?}", num.shape).into());
        facts.insert("scheme".into(), format!("{:?}", num.scheme).into());
        facts.insert("transfer".into(), format!("{:?}", num.transfer).into());
        if num.transfer == Transfer::FlipPic {
            facts.insert("flip_fraction".into(), num.flip_fraction.into());
        }
        facts.insert("cfl".into(), num.cfl.into());
        facts.insert("damping".into(), num.damping.into());
        facts.insert("initial_stress".into(), format!("{initial:?}").into());
        for m in &models {
            facts.insert(format!("wave_speed_m_s.{}", m.name), m.wave_speed.into());
        }
        let smooth_mat: Vec<bool> = models
            .iter()
            .map(|m| {
                m.source == PressureSource::EquationOfState
                    && num
                        .volumetric_smoothing
                        .unwrap_or(m.eta_max > 0.0 && m.rho0 * m.c0 * dx / m.eta_max <= 100.0)
            })
            .collect();
        let smooth = smooth_mat.iter().any(|&b| b);
        if smooth {
            facts.insert("bulk_viscosity".into(), num.bulk_viscosity.into());
            if num.bulk_viscosity == 0.0 {
                skipped.push("bulk viscosity (numerics.mpm.bulk_viscosity = 0)".to_string());
            }
        }
        for (m, &on) in models.iter().zip(&smooth_mat) {
            if m.source == PressureSource::EquationOfState {
                facts.insert(format!("volumetric_smoothing.{}", m.name), on.into());
                if !on {
                    skipped.push(format!(
                        "volumetric smoothing of {} (cell acoustic Reynolds number ρ0 c0 dx/η_max > 100, or numerics.mpm.volumetric_smoothing = false)",
                        m.name
                    ));
                }
            }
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
            shape,
            contact,
            grid: Grid::new(dx),
            stencils: Vec::new(),
            contact_nodes: Vec::new(),
            contact_end: Vec::new(),
            conds: Vec::new(),
            stuck: Vec::new(),
            near: Vec::new(),
            near_distance,
            cache_layout: None,
            slabs: Slabs::default(),
            v_move: Vec::new(),
            smooth_mat,
            smooth,
            dj: Vec::new(),
            cell_of: Vec::new(),
            cell_sum: Vec::new(),
            stages,
            skipped,
            facts,
            mass_cut: 1e-9 * mean_mass,
            steps: 0,
            dt_last: 0.0,
            stage_seconds: None,
            num,
        };
        if let Err(e) = mpm.check_detailed() {
            return Err(SceneError::new(
                file,
                "bodies",
                format!("initial state: {e}"),
            ));
        }
        if let Some(c) = &mpm.contact {
            let tol = mpm.num.penetration_tolerance * dx;
            for (i, x) in mpm.store.position.iter().enumerate() {
                for b in &c.boundaries {
                    let (d, _) = b.distance_and_normal(x);
                    if d < -tol {
                        return Err(SceneError::new(
                            file,
                            "bodies",
                            format!(
                                "particle id {} starts {:.3e} m behind boundary {:?}",
                                mpm.store.id[i], -d, b.name
                            ),
                        ));
                    }
                }
            }
        }
        Ok(mpm)
    }

    /// The stages a step runs, in order.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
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

    /// Heap bytes of the store, the per-point scratch and the grid.
    /// Start (or restart) accumulating the wall time of every stage (see [`Self::stage_seconds`]).
    pub fn enable_stage_timing(&mut self) {
        self.stage_seconds = Some(vec![0.0; self.stages.len()]);
    }

    /// Accumulated wall seconds per stage since [`Self::enable_stage_timing`] (empty if off).
    pub fn stage_seconds(&self) -> Vec<(Stage, f64)> {
        match &self.stage_seconds {
            Some(s) => self.stages.iter().copied().zip(s.iter().copied()).collect(),
            None => Vec::new(),
        }
    }

    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.store.heap_bytes()
            + self.stencils.capacity() * size_of::<Stencil<D>>()
            + self.stuck.capacity()
            + self.near.capacity()
            + (self.contact_nodes.capacity() + self.contact_end.capacity()) * 4
            + self.conds.capacity() * size_of::<Condition<D>>()
            + self.slabs.order.capacity() * 4
            + self.slabs.start.capacity() * 8
            + self.v_move.capacity() * size_of::<SVector<f64, D>>()
            + self.no_state.capacity() * 8
            + self.dj.capacity() * 8
            + self.cell_of.capacity() * 4
            + self.cell_sum.capacity() * 16
            + self.grid.heap_bytes()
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
            Stage::Damping => self.damping(),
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
        }
        Ok(())
    }

    /// Sort the store by grid cell (axis 0 slowest), stable, so the scatter and gathers walk
    /// memory in grid order.
    #[inline(never)]
    fn reorder(&mut self) {
        let inv = self.inv_dx;
        let keys: Vec<[i64; D]> = self
            .store
            .position
            .iter()
            .map(|x| std::array::from_fn(|a| (x[a] * inv).floor() as i64))
            .collect();
        let mut order: Vec<usize> = (0..keys.len()).collect();
        order.sort_by_key(|&i| keys[i]);
        if order.iter().enumerate().any(|(k, &i)| k != i) {
            self.store.permute(&order);
        }
    }

    #[inline(never)]
    fn build_stencils(&mut self) {
        let (min, max) = self
            .store
            .position
            .par_iter()
            .fold(
                || {
                    (
                        SVector::<f64, D>::repeat(f64::INFINITY),
                        SVector::<f64, D>::repeat(f64::NEG_INFINITY),
                    )
                },
                |(lo, hi), x| (lo.inf(x), hi.sup(x)),
            )
            .reduce(
                || {
                    (
                        SVector::repeat(f64::INFINITY),
                        SVector::repeat(f64::NEG_INFINITY),
                    )
                },
                |a, b| (a.0.inf(&b.0), a.1.sup(&b.1)),
            );
        self.grid.cover(&min, &max);
        let (shape, inv) = (self.shape, self.inv_dx);
        self.stencils.resize(self.store.len(), Stencil::default());
        self.stencils
            .par_iter_mut()
            .zip(self.store.position.par_iter())
            .for_each(|(s, x)| *s = Stencil::new(shape, x, inv));
        self.slabs.build(&self.stencils, &self.grid.layout);
    }

    #[inline(never)]
    fn p2g(&mut self) {
        let inv = self.inv_dx;
        let dx = self.dx;
        let st = &self.store;
        let stencils = &self.stencils;
        let stress = st.stress.as_deref().expect("allocated in new");
        let affine = st.affine.as_deref();
        let layout = self.grid.layout;
        scatter(&mut self.grid, &self.slabs, |p, chunk, row_offset| {
            let m = st.mass[p];
            let v = st.velocity[p];
            let xi = st.position[p] * inv;
            let a: SMatrix<f64, D, D> = stress_block::<D>(&stress[p]) * (-st.volume[p]);
            // One loop per transfer, not a match per node: the APIC-free loop then has no
            // offset `d` to compute and no branch.
            match affine.map(|c| c[p]) {
                Some(c) => stencils[p].for_each_mut(
                    chunk,
                    &layout,
                    row_offset,
                    inv,
                    &xi,
                    |node, w, g, d| {
                        let wm = w * m;
                        node.mass += wm;
                        node.momentum += (v + c * d * dx) * wm;
                        node.force += a * g;
                    },
                ),
                None => stencils[p].for_each_mut(
                    chunk,
                    &layout,
                    row_offset,
                    inv,
                    &xi,
                    |node, w, g, _| {
                        let wm = w * m;
                        node.mass += wm;
                        node.momentum += v * wm;
                        node.force += a * g;
                    },
                ),
            }
        });
    }

    #[inline(never)]
    fn nodal_velocity(&mut self) {
        let (g, cut) = (self.gravity, self.mass_cut);
        self.grid.nodes.par_iter_mut().for_each(|n| {
            if n.mass > cut {
                n.velocity_old = n.momentum / n.mass;
                n.force += g * n.mass;
            } else {
                n.mass = 0.0;
            }
        });
    }

    #[inline(never)]
    fn damping(&mut self) {
        let alpha = self.num.damping;
        self.grid.nodes.par_iter_mut().for_each(|n| {
            if n.mass > 0.0 {
                for a in 0..D {
                    let v = n.velocity_old[a];
                    if v != 0.0 {
                        n.force[a] -= alpha * n.force[a].abs() * v.signum();
                    }
                }
            }
        });
    }

    #[inline(never)]
    fn integrate(&mut self, dt: f64) {
        self.grid.nodes.par_iter_mut().for_each(|n| {
            if n.mass > 0.0 {
                n.velocity = n.velocity_old + n.force * (dt / n.mass);
            }
        });
    }

    /// Geometry of the contact for the current grid box: for every node, the boundary
    /// conditions acting on it (nodes within the band) and whether it is near a boundary.
    /// The boundaries are static and nodes keep their global positions, so this is rebuilt
    /// only when the box changes (when the material's bounding box crosses a cell line);
    /// the three contact passes and the projection reuse it.
    fn build_contact_cache(&mut self) {
        let Some(contact) = &self.contact else { return };
        if self.cache_layout == Some(self.grid.layout) {
            self.stuck.iter_mut().for_each(|s| *s = false);
            return;
        }
        const BLOCK: usize = 2048;
        let layout = self.grid.layout;
        let near_d = self.near_distance;
        let total = self.grid.nodes.len();
        self.near.clear();
        self.near.resize(total, false);
        let parts: Vec<(Vec<u32>, Vec<u32>, Vec<Condition<D>>)> = self
            .near
            .par_chunks_mut(BLOCK)
            .enumerate()
            .map(|(blk, near)| {
                let (mut idx, mut ends, mut conds) = (Vec::new(), Vec::new(), Vec::new());
                for (j, flag) in near.iter_mut().enumerate() {
                    let k = blk * BLOCK + j;
                    let before = conds.len();
                    *flag = contact.conditions(&layout.node_position(k), near_d, &mut conds);
                    if conds.len() > before {
                        idx.push(k as u32);
                        ends.push(conds.len() as u32);
                    }
                }
                (idx, ends, conds)
            })
            .collect();
        self.contact_nodes.clear();
        self.contact_end.clear();
        self.conds.clear();
        for (idx, ends, conds) in parts {
            let off = self.conds.len() as u32;
            self.contact_nodes.extend_from_slice(&idx);
            self.contact_end.extend(ends.iter().map(|e| e + off));
            self.conds.extend_from_slice(&conds);
        }
        self.stuck.clear();
        self.stuck.resize(self.contact_nodes.len(), false);
        self.cache_layout = Some(layout);
    }

    /// The conditions of contact node `r` (index into `contact_nodes`).
    #[inline]
    fn conds_of(&self, r: usize) -> std::ops::Range<usize> {
        let start = if r == 0 {
            0
        } else {
            self.contact_end[r - 1] as usize
        };
        start..self.contact_end[r] as usize
    }

    /// Contact on the interpolated velocities p/m, before the forces (the first of the two
    /// contact passes of Bardenhagen et al. 2000). On a node the wall constrains, the FLIP
    /// increment `v_i* − v_i` is then the change of the constrained velocity only. Without
    /// it, a no-slip node's increment is `−p_i/m_i` every step, and FLIP's fixed point
    /// forces the particles around it to a zero mass-weighted mean velocity (measured: the
    /// wall row of a Bingham channel ran backwards, −0.064 m/s against +0.072; README).
    #[inline(never)]
    fn interpolated_contact(&mut self) {
        self.build_contact_cache();
        for r in 0..self.contact_nodes.len() {
            let k = self.contact_nodes[r] as usize;
            if self.grid.nodes[k].mass > 0.0 {
                let range = self.conds_of(r);
                apply_all(&self.conds[range], &mut self.grid.nodes[k].velocity_old);
            }
        }
    }

    /// Contact on the updated nodal velocities; remembers which nodes stick.
    #[inline(never)]
    fn grid_contact(&mut self) {
        for r in 0..self.contact_nodes.len() {
            let k = self.contact_nodes[r] as usize;
            if self.grid.nodes[k].mass > 0.0 {
                let range = self.conds_of(r);
                self.stuck[r] = apply_all(&self.conds[range], &mut self.grid.nodes[k].velocity);
            }
        }
    }

    /// Contact on the MUSL-remapped velocities. A node that stuck in [`Self::grid_contact`]
    /// stays stuck (zero velocity relative to the wall): the friction impulse of this step
    /// was decided there from the approach velocity, and re-deciding it from the remapped
    /// velocity (whose normal part that contact already removed) would allow almost no
    /// friction and let a stuck node slip.
    #[inline(never)]
    fn remap_contact(&mut self) {
        for r in 0..self.contact_nodes.len() {
            let k = self.contact_nodes[r] as usize;
            if self.grid.nodes[k].mass == 0.0 {
                continue;
            }
            if self.stuck[r] {
                self.grid.nodes[k].velocity = SVector::zeros();
            } else {
                let range = self.conds_of(r);
                apply_all(&self.conds[range], &mut self.grid.nodes[k].velocity);
            }
        }
    }

    #[inline(never)]
    fn g2p(&mut self) {
        let inv = self.inv_dx;
        let grid = &self.grid;
        let stencils = &self.stencils;
        let n = self.store.len();
        self.v_move.resize(n, SVector::zeros());
        let pos = &self.store.position;
        match self.num.transfer {
            Transfer::FlipPic => {
                let theta = self.num.flip_fraction;
                self.store
                    .velocity
                    .par_iter_mut()
                    .zip(self.v_move.par_iter_mut())
                    .enumerate()
                    .for_each(|(p, (v, vm))| {
                        let xi = pos[p] * inv;
                        let mut vg = SVector::<f64, D>::zeros();
                        let mut dv = SVector::<f64, D>::zeros();
                        stencils[p].for_each_ref(
                            &grid.nodes,
                            &grid.layout,
                            inv,
                            &xi,
                            |node, w, _g, _d| {
                                vg += node.velocity * w;
                                dv += (node.velocity - node.velocity_old) * w;
                            },
                        );
                        *v = (*v + dv) * theta + vg * (1.0 - theta);
                        *vm = vg;
                    });
            }
            Transfer::Apic => {
                // C_p = B_p D_p⁻¹ with D_p = dx²/4 I for the quadratic B-spline (Jiang et al.
                // 2015, eq. 8); for linear and GIMP, C_p = Σ v_i ∇N_iᵀ (their §5.3 choice).
                let quadratic = self.num.shape == ShapeKind::QuadraticBspline;
                let affine = self.store.affine.as_mut().expect("allocated for APIC");
                self.store
                    .velocity
                    .par_iter_mut()
                    .zip(self.v_move.par_iter_mut())
                    .zip(affine.par_iter_mut())
                    .enumerate()
                    .for_each(|(p, ((v, vm), c))| {
                        let xi = pos[p] * inv;
                        let mut vg = SVector::<f64, D>::zeros();
                        let mut cm = SMatrix::<f64, D, D>::zeros();
                        stencils[p].for_each_ref(
                            &grid.nodes,
                            &grid.layout,
                            inv,
                            &xi,
                            |node, w, g, d| {
                                let vel = node.velocity;
                                vg += vel * w;
                                if quadratic {
                                    cm += vel * d.transpose() * (4.0 * w * inv);
                                } else {
                                    cm += vel * g.transpose();
                                }
                            },
                        );
                        *v = vg;
                        *vm = vg;
                        *c = cm;
                    });
            }
        }
    }

    /// MUSL: nodal momentum from the updated particle velocities, v_i = p_i/m_i.
    #[inline(never)]
    fn remap(&mut self) {
        self.grid
            .nodes
            .par_iter_mut()
            .for_each(|n| n.momentum = SVector::zeros());
        let inv = self.inv_dx;
        let dx = self.dx;
        let st = &self.store;
        let stencils = &self.stencils;
        let affine = st.affine.as_deref();
        let layout = self.grid.layout;
        scatter(&mut self.grid, &self.slabs, |p, chunk, row_offset| {
            let m = st.mass[p];
            let v = st.velocity[p];
            let xi = st.position[p] * inv;
            // One loop per transfer (see `p2g`).
            match affine.map(|c| c[p]) {
                Some(c) => stencils[p].for_each_mut(
                    chunk,
                    &layout,
                    row_offset,
                    inv,
                    &xi,
                    |node, w, _, d| node.momentum += (v + c * d * dx) * (w * m),
                ),
                None => stencils[p].for_each_mut(
                    chunk,
                    &layout,
                    row_offset,
                    inv,
                    &xi,
                    |node, w, _, _| node.momentum += v * (w * m),
                ),
            }
        });
        self.grid.nodes.par_iter_mut().for_each(|n| {
            if n.mass > 0.0 {
                n.velocity = n.momentum / n.mass;
            }
        });
    }

    /// Per point: the velocity gradient `L = Σ v_i ⊗ ∇N_i` from this step's final nodal
    /// velocities (remapped under MUSL), `J ← J det(I + dt L)` (kept as V = V0 J), ρ = m/V,
    /// then the law's stress update. The gradient is taken here, not in a pass of its own,
    /// so no per-point L is stored.
    #[inline(never)]
    fn constitutive(&mut self, dt: f64) {
        if self.smooth {
            self.smoothed_pressure(dt);
        }
        let smooth_mat = &self.smooth_mat;
        let models = &self.models;
        let (inv, grid, stencils) = (self.inv_dx, &self.grid, &self.stencils);
        let st = &mut self.store;
        let pos = &st.position;
        let k = st.plastic_state_len.max(1);
        let state: &mut [f64] = match &mut st.plastic_state {
            Some(s) => s,
            None => &mut self.no_state,
        };
        let stress = st.stress.as_mut().expect("allocated in new");
        stress
            .par_iter_mut()
            .zip(st.volume.par_iter_mut())
            .zip(st.density.par_iter_mut())
            .zip(st.pressure.par_iter_mut())
            .zip(state.par_chunks_mut(k))
            .enumerate()
            .for_each(|(p, ((((sig, vol), rho), pres), s))| {
                let mm = &models[st.material[p] as usize];
                let l = gradient(&stencils[p], grid, inv, &(pos[p] * inv), |n| n.velocity);
                // Smoothed EOS points: volume, density and the cell pressure are already set.
                let p_eos = if smooth_mat[st.material[p] as usize] {
                    *pres
                } else {
                    *vol *= det(&(SMatrix::<f64, D, D>::identity() + l * dt));
                    *rho = st.mass[p] / *vol;
                    match mm.source {
                        PressureSource::EquationOfState => mm.eos.pressure(*rho, mm.rho0, mm.c0),
                        PressureSource::FullStress => 0.0,
                    }
                };
                let out = mm.law.update(
                    &StressInput {
                        velocity_gradient: l,
                        dt,
                        stress: *sig,
                        pressure: p_eos,
                        density: *rho,
                    },
                    &mut s[..mm.state_len],
                );
                *sig = out.stress;
                *pres = match mm.source {
                    PressureSource::EquationOfState => p_eos,
                    PressureSource::FullStress => -sig.trace() / 3.0,
                };
            });
    }

    /// Volumetric smoothing of the EOS materials (a B-bar / Q1-P0 pair per grid cell):
    /// 1. the volume change `ΔJ_p = det(I + dt L_p)` is replaced by its V_p-weighted mean over
    ///    the EOS points of the point's grid cell (the cell's total volume change is kept);
    /// 2. each point's EOS pressure from its own density is replaced by the V_p-weighted mean
    ///    pressure of the cell.
    ///
    /// Both are needed: with (1) alone the internal force works on each point's own
    /// divergence with its own pressure while the stored energy follows the mean divergence,
    /// and the difference feeds energy in (measured: a free-slip slab blew up after 6–8 s);
    /// with both, the work `Σ V_p p̄ div_p = p̄ Σ V_p div_p` equals the stored-energy rate.
    ///
    /// Why: with no slip on a surface that is not a grid line the held nodes form a staircase,
    /// the interpolated velocity in the cells along it is not divergence-free, and every point
    /// there is compressed or dilated at its own rate; with the stiff EOS (c0 ≈ 300 m/s) the
    /// layer locks (measured on the paper-001 slab: density ±3 %, pressures ±5 MPa against
    /// 60 kPa hydrostatic, the slab stopped within 2 s). Same idea as Q1-P0 elements and the
    /// strain smoothing of Anura3D (paper 002's code). The cell is the grid cell, not the dual
    /// cell of the nearest node, whose mean misses the node-checkerboard (hourglass) mode.
    /// Sums run serially in point order, so results are thread-count independent.
    ///
    /// 3. artificial bulk viscosity (`numerics.mpm.bulk_viscosity` b1, default 1): the cell
    ///    pressure gets `q = −b1 ρ0 c0 dx ε̇_v` with `ε̇_v = (ΔJ̄ − 1)/dt` the cell's volumetric
    ///    strain rate (von Neumann & Richtmyer 1950; Wilkins 1980, J. Comput. Phys. 36; the
    ///    linear term of Anura3D's bulk viscosity damping). The stored pressure includes q.
    ///    Why: nothing else damps the volumetric modes of the weakly compressible soil (its
    ///    viscosity is deviatoric, FLIP 0.999 keeps the particle velocities' null space), and
    ///    at a sparse front (nodes with 10–25 % of a full node's mass) the ringing grew until
    ///    points were flung (measured on aso-bridge-2d: J ± 4–6 %, p ± 10–40 MPa against
    ///    0.5 MPa hydrostatic, point speeds swinging by 50 m/s in 20 steps, up to 109 m/s
    ///    against the 68 m/s free fall from the crown; README).
    #[inline(never)]
    fn smoothed_pressure(&mut self, dt: f64) {
        let (inv, grid, stencils) = (self.inv_dx, &self.grid, &self.stencils);
        let models = &self.models;
        let st = &mut self.store;
        let n = st.len();
        let layout = &grid.layout;
        self.dj.resize(n, 1.0);
        self.cell_of.resize(n, 0);
        {
            let pos = &st.position;
            self.dj
                .par_iter_mut()
                .zip(self.cell_of.par_iter_mut())
                .enumerate()
                .for_each(|(p, (dj, cell))| {
                    let x = pos[p] * inv;
                    let l = gradient(&stencils[p], grid, inv, &x, |n| n.velocity);
                    *dj = det(&(SMatrix::<f64, D, D>::identity() + l * dt));
                    let mut k = 0usize;
                    for a in 0..D {
                        k += (x[a].floor() as i64 - layout.lo[a]) as usize * layout.stride[a];
                    }
                    *cell = k as u32;
                });
        }
        let eos = &self.smooth_mat;
        let is_eos = |p: usize| eos[st.material[p] as usize];
        self.cell_sum.clear();
        self.cell_sum.resize(grid.nodes.len(), [0.0; 2]);
        for p in 0..n {
            if is_eos(p) {
                let c = &mut self.cell_sum[self.cell_of[p] as usize];
                c[0] += st.volume[p] * self.dj[p];
                c[1] += st.volume[p];
            }
        }
        let (cell_sum, cell_of) = (&self.cell_sum, &self.cell_of);
        let mass = &st.mass;
        let material = &st.material;
        st.volume
            .par_iter_mut()
            .zip(st.density.par_iter_mut())
            .zip(st.pressure.par_iter_mut())
            .zip(self.dj.par_iter_mut())
            .enumerate()
            .for_each(|(p, (((vol, rho), pres), dj))| {
                let mm = &models[material[p] as usize];
                if eos[material[p] as usize] {
                    let c = cell_sum[cell_of[p] as usize];
                    // The cell's mean volume ratio of this step (read by the bulk viscosity).
                    *dj = c[0] / c[1];
                    *vol *= *dj;
                    *rho = mass[p] / *vol;
                    *pres = mm.eos.pressure(*rho, mm.rho0, mm.c0);
                }
            });
        let mut sums = std::mem::take(&mut self.cell_sum);
        sums.iter_mut().for_each(|c| *c = [0.0; 2]);
        for p in 0..n {
            if eos[st.material[p] as usize] {
                let c = &mut sums[self.cell_of[p] as usize];
                c[0] += st.volume[p] * st.pressure[p];
                c[1] += st.volume[p];
            }
        }
        // Artificial bulk viscosity on the cell's volumetric strain rate (one value per cell,
        // like the pressure it is added to): q = −b1 ρ0 c0 dx ε̇_v, ε̇_v = (ΔJ̄ − 1)/dt.
        let (b1, dx) = (self.num.bulk_viscosity, self.dx);
        st.pressure
            .par_iter_mut()
            .zip(st.material.par_iter())
            .zip(self.cell_of.par_iter())
            .zip(self.dj.par_iter())
            .for_each(|(((pres, &m), &cell), &dj)| {
                if eos[m as usize] {
                    let c = sums[cell as usize];
                    *pres = c[0] / c[1];
                    if b1 > 0.0 {
                        let mm = &models[m as usize];
                        *pres -= b1 * mm.rho0 * mm.c0 * dx * (dj - 1.0) / dt;
                    }
                }
            });
        self.cell_sum = sums;
    }

    #[inline(never)]
    fn move_points(&mut self, dt: f64) {
        self.store
            .position
            .par_iter_mut()
            .zip(self.v_move.par_iter())
            .for_each(|(x, v)| *x += v * dt);
    }

    /// Points that ended a step slightly behind a boundary (less than the penetration
    /// tolerance) are put back on the surface and lose their inward normal velocity.
    #[inline(never)]
    fn project(&mut self) -> Result<(), StepError> {
        let Some(contact) = &self.contact else {
            return Ok(());
        };
        let tol = self.num.penetration_tolerance * self.dx;
        let ids = &self.store.id;
        let (stencils, near, layout) = (&self.stencils, &self.near, &self.grid.layout);
        let first_bad = self
            .store
            .position
            .par_iter_mut()
            .zip(self.store.velocity.par_iter_mut())
            .enumerate()
            .filter_map(|(p, (x, v))| {
                // Only points whose nearest node of this step is near a boundary can be behind
                // one (see `near_distance`).
                let mut centre = 0usize;
                for a in 0..D {
                    centre +=
                        (stencils[p].axes[a].base + 1 - layout.lo[a]) as usize * layout.stride[a];
                }
                if !near[centre] {
                    return None;
                }
                for b in &contact.boundaries {
                    let (d, n) = b.distance_and_normal(x);
                    if d < 0.0 {
                        if d < -tol {
                            return Some((p, -d));
                        }
                        *x -= n * d;
                        let vn = v.dot(&n);
                        if vn < 0.0 {
                            *v -= n * vn;
                        }
                    }
                }
                None
            })
            .min_by_key(|&(p, _)| p);
        match first_bad {
            Some((p, depth)) => Err(StepError::Penetration {
                particle_id: ids[p],
                depth_m: depth,
            }),
            None => Ok(()),
        }
    }

    /// First offending point (lowest index, so the report is thread-count independent).
    /// A cheap pass first (a NaN or ∞ in any component makes the sum of the components
    /// non-finite); the detailed search runs only when it finds something.
    #[inline(never)]
    fn check(&self) -> Result<(), StepError> {
        let st = &self.store;
        let domain = &self.domain;
        let stress = st.stress.as_deref().expect("allocated in new");
        // Zipped columns rather than indexing each by point: no bounds check per column.
        let suspect = st
            .position
            .par_iter()
            .zip(&st.velocity)
            .zip(&st.volume)
            .zip(stress)
            .any(|(((x, v), vol), s)| {
                let sum = x.sum() + v.sum() + s.sum();
                !(sum.is_finite() && *vol > 0.0 && domain.contains(x))
            });
        if !suspect {
            return Ok(());
        }
        self.check_detailed()
    }

    /// The first offending point and what is wrong with it.
    fn check_detailed(&self) -> Result<(), StepError> {
        let st = &self.store;
        let domain = &self.domain;
        let bad = (0..st.len())
            .into_par_iter()
            .filter_map(|p| {
                let id = st.id[p];
                let x = &st.position[p];
                if !x.iter().all(|c| c.is_finite()) {
                    return Some((
                        p,
                        StepError::NonFinite {
                            field: "position",
                            particle_id: id,
                        },
                    ));
                }
                if !st.velocity[p].iter().all(|c| c.is_finite()) {
                    return Some((
                        p,
                        StepError::NonFinite {
                            field: "velocity",
                            particle_id: id,
                        },
                    ));
                }
                if let Some(s) = &st.stress {
                    if !s[p].iter().all(|c| c.is_finite()) {
                        return Some((
                            p,
                            StepError::NonFinite {
                                field: "stress",
                                particle_id: id,
                            },
                        ));
                    }
                }
                if !(st.volume[p].is_finite() && st.volume[p] > 0.0) {
                    return Some((
                        p,
                        StepError::OutOfRange {
                            quantity: "volume",
                            particle_id: id,
                            value: st.volume[p],
                        },
                    ));
                }
                if !domain.contains(x) {
                    return Some((
                        p,
                        StepError::LeftDomain {
                            particle_id: id,
                            position: x.iter().copied().collect(),
                        },
                    ));
                }
                None
            })
            .min_by_key(|(p, _)| *p);
        match bad {
            Some((_, e)) => Err(e),
            None => Ok(()),
        }
    }
}

impl<const D: usize> Solver<D> for Mpm<D> {
    fn method(&self) -> &'static str {
        "mpm"
    }

    fn store(&self) -> &ParticleStore<D> {
        &self.store
    }

    /// `dt = C dx / (c_p + |v|max)` with c_p the largest wave speed of the scene's materials
    /// (EOS c0 or √((K + 4G/3)/ρ)), and `dt ≤ C_ν ρ0 dx²/η_max` for viscous laws.
    fn stable_dt(&self) -> f64 {
        let vmax = self
            .store
            .velocity
            .par_iter()
            .map(|v| v.norm())
            .reduce(|| 0.0, f64::max);
        let c = self.models.iter().map(|m| m.wave_speed).fold(0.0, f64::max);
        let mut dt = self.num.cfl * self.dx / (c + vmax);
        // With the linear bulk viscosity Q = b1 c0 the stable step of a smoothed EOS material is
        // dx / (Q + √(Q² + c0²)) (Wilkins 1980; LS-DYNA theory manual, bulk viscosity): 0.41 dx/c0
        // for b1 = 1, above the default cfl·dx/c0 = 0.3 dx/c0, so the default step is unchanged.
        if self.smooth && self.num.bulk_viscosity > 0.0 {
            let b1 = self.num.bulk_viscosity;
            for (m, &on) in self.models.iter().zip(&self.smooth_mat) {
                if on {
                    dt = dt.min(self.dx / (m.c0 * (b1 + (1.0 + b1 * b1).sqrt())));
                }
            }
        }
        for m in &self.models {
            if m.eta_max > 0.0 && m.eta_max.is_finite() {
                dt = dt.min(self.num.viscous_cfl * m.rho0 * self.dx * self.dx / m.eta_max);
            }
        }
        dt
    }

    fn step(&mut self, dt: f64) -> Result<(), StepError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(StepError::Other(format!(
                "time step must be positive and finite, got {dt}"
            )));
        }
        for k in 0..self.stages.len() {
            let stage = self.stages[k];
            match self.stage_seconds.is_some() {
                false => self.run_stage(stage, dt)?,
                true => {
                    let t0 = std::time::Instant::now();
                    self.run_stage(stage, dt)?;
                    let t = t0.elapsed().as_secs_f64();
                    if let Some(s) = &mut self.stage_seconds {
                        s[k] += t;
                    }
                }
            }
        }
        self.steps += 1;
        self.dt_last = dt;
        Ok(())
    }

    fn report(&self) -> MethodReport {
        let mut facts = self.facts.clone();
        facts.insert("steps".into(), self.steps.into());
        facts.insert("grid_nodes".into(), self.grid.nodes.len().into());
        facts.insert("active_grid_nodes".into(), self.grid.active_nodes().into());
        facts.insert("heap_bytes".into(), self.heap_bytes().into());
        MethodReport {
            stages: self.stages.iter().map(|s| s.name().to_string()).collect(),
            skipped: self.skipped.clone(),
            facts,
        }
    }
}

/// The D×D block of a 3×3 stress (the in-plane part that drives the grid in 2D).
#[inline(always)]
fn stress_block<const D: usize>(s: &Matrix3<f64>) -> SMatrix<f64, D, D> {
    SMatrix::from_fn(|i, j| s[(i, j)])
}

/// Determinant for D = 1, 2, 3 (the dimensions a scene can have).
#[inline(always)]
fn det<const D: usize>(m: &SMatrix<f64, D, D>) -> f64 {
    match D {
        1 => m[(0, 0)],
        2 => m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)],
        _ => {
            m[(0, 0)] * (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)])
                - m[(0, 1)] * (m[(1, 0)] * m[(2, 2)] - m[(1, 2)] * m[(2, 0)])
                + m[(0, 2)] * (m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)])
        }
    }
}
