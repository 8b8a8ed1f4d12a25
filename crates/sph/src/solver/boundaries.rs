//! Boundaries: the periodic direction, the wall particles and their contact columns, and the
//! wall terms of a step — Adami wall pressure, no-slip ghost velocities, wall-pair stresses
//! of full-stress particles, the dynamic walls' density floor and the kinematic wall contact
//! of moving particles (the models are described in the crate docs, "Boundaries").

use super::columns::Columns;
use super::materials::Materials;
use super::Sph;
use crate::kernel::Kernel;
use crate::numerics::{BoundaryModel, SphNumerics};
use crate::pass::delta;
use crate::runs::split_runs;
use crate::stress::wall_pair_stress;
use crate::walls::{wall_points, WallContact};
use landslide_core::geometry::Boundary;
use landslide_core::neighbour::Periodic;
use landslide_core::scene::{ContactSpec, Scene, SceneError};
use landslide_core::{ParticleStore, Phase};
use nalgebra::SVector;
use rayon::prelude::*;

/// What the Adami walk gives a particle: pressure, density, dry, and the no-slip ghost
/// velocity (zero unless asked for; a moving particle's own velocity).
pub(super) type WallState<const D: usize> = (f64, f64, bool, SVector<f64, D>);

/// `numerics.sph.periodic`, checked: an axis of the scene and a period of two kernel supports
/// (so a pair is seen once).
pub(super) fn periodic_direction<const D: usize>(
    num: &SphNumerics,
    kernel: &Kernel,
    file: &str,
) -> Result<Option<Periodic>, SceneError> {
    let Some(p) = num.periodic else {
        return Ok(None);
    };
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
    Ok(Some(per))
}

/// The scene's boundaries and what the wall particles sampled from them did.
#[derive(Clone, Debug)]
pub(super) struct Walls<const D: usize> {
    /// The scene's boundaries (kinematic wall contact).
    pub boundaries: Vec<Boundary<D>>,
    /// Wall particles added from them.
    pub particles: usize,
    /// Particle-steps on which `wall_contact` moved a particle back onto a wall face.
    pub contacts: usize,
}

impl<const D: usize> Walls<D> {
    /// Append the wall particles of the scene's boundaries to the store, after the moving
    /// ones (⌈2h/dp⌉ layers unless `boundary_layers` says otherwise), and their contact
    /// columns to `cols`. With a periodic direction only one period of wall is kept and the
    /// moving particles are wrapped into it.
    pub fn add(
        scene: &Scene<D>,
        num: &SphNumerics,
        h: f64,
        periodic: Option<Periodic>,
        mats: &Materials,
        store: &mut ParticleStore<D>,
        cols: &mut Columns<D>,
    ) -> Result<Self, SceneError> {
        let dp = scene.dp;
        let layers = num
            .boundary_layers
            .unwrap_or((2.0 * h / dp - 1e-9).ceil() as usize);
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
        let rho_w = mats.params[mats.wall].rho0;
        let m_w = rho_w * dp.powi(D as i32);
        for w in &walls {
            store.push(
                w.position,
                SVector::zeros(),
                m_w,
                rho_w,
                mats.major as u16,
                Phase::Boundary,
            );
            let (f, m) = match w.contact {
                WallContact::NoSlip => (1.0, 0.0),
                WallContact::FreeSlip => (0.0, 0.0),
                WallContact::Friction(c) => (0.0, c),
            };
            if !(m.is_finite() && m >= 0.0) {
                return Err(SceneError::new(
                    scene.file_label.as_str(),
                    "boundaries",
                    "friction coefficient must be ≥ 0",
                ));
            }
            cols.full.push(f);
            cols.normal.push(w.normal);
            cols.mu.push(m);
        }
        Ok(Self {
            boundaries: scene.boundaries.clone(),
            particles: walls.len(),
            contacts: 0,
        })
    }
}

impl<const D: usize> Sph<D> {
    /// Adami et al. (2012) eq. 27 for walls at rest: pressure extrapolated from the moving
    /// neighbours with the hydrostatic correction, density from the walls' inverse EOS.
    ///
    /// Multiphase scenes: from the neighbours of the wall particle's nearest material only.
    /// The hydrostatic correction ρ_f g·(x_w − x_f) assumes the neighbour's density all the
    /// way to the wall particle; across a layer interface it is off by (ρ_h − ρ_l) g times
    /// the part of the path in the other layer (up to 670 Pa for sand under water within one
    /// support), which drove a circulation at the side walls of a layered tank at rest
    /// (RMS speed 1e-2 m/s after 1 s at ratio 2.7 with h = 1.2·√2 dp).
    ///
    /// When the pass needs velocities (`flags.stress`) the same loop over a wall particle's
    /// list also gives its no-slip ghost velocity (`ghost_velocities` then leaves the walls
    /// alone): the two sums share the pairs, the kernel weights and their order, and nothing
    /// moves between them, so one walk over the list gives both bit for bit.
    pub(super) fn wall_pressure_adami(&mut self) {
        let st = &mut self.store;
        let (mats, kernel, g) = (&self.mats, self.kernel, self.gravity);
        let wall = &mats.params[mats.wall];
        let periodic = self.periodic;
        let stress = st.stress.as_deref();
        // Multiphase: saturated full-stress soil adds its pore pressure to −tr σ′/3.
        let pore = if self.flags.multi {
            st.pore_pressure.as_deref()
        } else {
            None
        };
        let (phase, material, position) = (&st.phase, &st.material, &st.position);
        // Moving particles first (walls read them); they all lie in the busy runs.
        let runs = self.lists.runs_now(st.len());
        let density = &st.density;
        (runs.par_iter(), split_runs(&mut st.pressure, &runs))
            .into_par_iter()
            .flat_map_iter(|(r, p)| r.clone().zip(p.iter_mut()))
            .for_each(|(i, p)| {
                let rho = density[i];
                if phase[i] != Phase::Boundary {
                    let mp = &mats.params[material[i] as usize];
                    *p = mp.pressure(rho, stress.map(|s| &s[i]));
                    if let Some(pw) = pore {
                        if mp.full_stress && mp.pore {
                            *p += pw[i];
                        }
                    }
                }
            });
        let nl = &self.lists.list;
        let (pres, dens, velocity) = (&st.pressure, &st.density, &st.velocity);
        // Multiphase: each wall particle's nearest material (`Masks::wall_material`).
        let nearest = self.multi.as_ref().map(|m| &m.masks.wall_material[..]);
        // No-slip walls' ghost velocities in the same walk (see above); zero for the others.
        let ghost = self.flags.stress;
        let no_slip = &self.cols.full;
        let wall_state = |i: usize| -> WallState<D> {
            let only = nearest.map(|m| m[i]);
            let with_v = ghost && no_slip[i] != 0.0;
            let (mut sw, mut sp, mut sg) = (0.0, 0.0, 0.0);
            let mut sv = SVector::<f64, D>::zeros();
            for &j in nl.of(i) {
                let j = j as usize;
                if phase[j] == Phase::Boundary || only.is_some_and(|m| material[j] != m) {
                    continue;
                }
                let r = delta(&periodic, &position[i], &position[j]);
                let w = kernel.w(r.norm());
                sw += w;
                sp += pres[j] * w;
                sg += dens[j] * g.dot(&r) * w;
                if with_v {
                    sv += velocity[j] * w;
                }
            }
            if sw == 0.0 {
                return (0.0, wall.rho0, true, SVector::zeros());
            }
            // Adami et al. (2012) eqs. 22–23, walls at rest (as `ghost_velocities`).
            let vg = if with_v { -sv / sw } else { SVector::zeros() };
            let (p_f, p_g) = (sp / sw, sg / sw);
            // Dry: the hydrostatic extrapolation puts this wall particle above the material
            // it sees (p_g < 0) and the total is negative. Such a particle stands where the
            // material has a free surface, so it must act like the missing material beyond
            // that surface (no pressure force), not like material at p = 0, which pushes
            // the surface particles next to a wall down and away from it.
            let dry = p_f + p_g < 0.0 && p_g < 0.0;
            let p = (p_f + p_g).max(0.0);
            (p, wall.density_at(p), dry, vg)
        };
        let mut walls = std::mem::take(&mut self.work.wall_state);
        let n = st.len();
        let vg = &mut self.work.vg;
        if ghost {
            vg.resize(n, SVector::zeros());
        }
        if self.lists.idle_now().is_empty() {
            (0..n)
                .into_par_iter()
                .with_min_len(1024)
                .map(|i| {
                    if phase[i] != Phase::Boundary {
                        (pres[i], dens[i], false, velocity[i])
                    } else {
                        wall_state(i)
                    }
                })
                .collect_into_vec(&mut walls);
            (
                st.pressure.par_iter_mut(),
                st.density.par_iter_mut(),
                self.work.dry.par_iter_mut(),
                walls.par_iter(),
            )
                .into_par_iter()
                .with_min_len(4096)
                .for_each(|(p, r, d, w)| (*p, *r, *d) = (w.0, w.1, w.2));
            if ghost {
                vg.par_iter_mut()
                    .zip(walls.par_iter())
                    .with_min_len(4096)
                    .for_each(|(v, w)| *v = w.3);
            }
        } else {
            // Idle walls keep what the first stage after the build gave them (`Neighbours::idle_now`);
            // moving particles keep their pressure, density and dry = false.
            let busy = &self.lists.busy_walls;
            busy.par_iter()
                .with_min_len(256)
                .map(|&i| wall_state(i as usize))
                .collect_into_vec(&mut walls);
            let dry = &mut self.work.dry;
            for (&i, &(p, r, d, v)) in busy.iter().zip(walls.iter()) {
                let i = i as usize;
                (st.pressure[i], st.density[i], dry[i]) = (p, r, d);
                if ghost {
                    vg[i] = v;
                }
            }
        }
        self.work.wall_state = walls;
    }

    /// Stresses of full-stress particles in their wall pairs (`stress::wall_pair_stress`); in
    /// multiphase scenes of the total stresses (σ′ − p_w I of saturated soil), without 1/ρ².
    pub(super) fn wall_pair_stress(&mut self) {
        let st = &self.store;
        let Some(stress) = st.stress.as_deref() else {
            return;
        };
        let (mats, w) = (&self.mats, &mut self.work);
        w.fs.clear();
        w.fs.extend((0..st.len()).map(|i| mats.is_full_stress(st.phase[i], st.material[i])));
        let multi = self.flags.multi;
        let stress = if multi { &w.total[..] } else { stress };
        wall_pair_stress(
            &self.kernel,
            &self.lists.list,
            &st.position,
            &st.density,
            &w.is_wall,
            &w.fs,
            &self.gravity,
            &self.periodic,
            stress,
            !multi,
            &mut w.wc,
        );
    }

    /// Velocities for the viscous term and the velocity gradient. No-slip Adami walls get the
    /// ghost velocity v_w = 2 v_wall − ṽ_w, ṽ_w = Σ_f v_f W_wf / Σ_f W_wf (Adami, Hu & Adams
    /// 2012, eqs. 22–23; walls at rest), which puts the no-slip condition on the wall face
    /// instead of on the wall particles; dynamic-boundary walls keep their zero velocity.
    /// Multiphase scenes: from the nearest material's neighbours only (a no-slip wall under a
    /// sliding sand takes the sand's velocity, not the water's above it).
    pub(super) fn ghost_velocities(&mut self) {
        let st = &self.store;
        let n = st.len();
        let (phase, position, velocity) = (&st.phase, &st.position, &st.velocity);
        let full = &self.cols.full;
        let (kernel, nl, periodic) = (self.kernel, &self.lists.list, self.periodic);
        let adami = self.num.boundary == BoundaryModel::Adami;
        let material = &st.material;
        let nearest = self.multi.as_ref().map(|m| &m.masks.wall_material[..]);
        // Idle walls keep the zero ghost velocity of an empty list: the busy runs only.
        let runs = self.lists.runs_now(n);
        self.work.vg.resize(n, SVector::zeros());
        (runs.par_iter(), split_runs(&mut self.work.vg, &runs))
            .into_par_iter()
            .flat_map_iter(|(r, vg)| r.clone().zip(vg.iter_mut()))
            .for_each(|(i, vg)| {
                if phase[i] != Phase::Boundary {
                    *vg = velocity[i];
                    return;
                }
                if adami {
                    // Written by the walk of `wall_pressure_adami` just before (same sums).
                    return;
                }
                *vg = SVector::zeros();
                if full[i] == 0.0 {
                    return;
                }
                let only = nearest.map(|m| m[i]);
                let (mut sw, mut sv) = (0.0, SVector::<f64, D>::zeros());
                for &j in nl.of(i) {
                    let j = j as usize;
                    if phase[j] == Phase::Boundary || only.is_some_and(|m| material[j] != m) {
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

    /// Wall particles never pull (ρ ≥ ρ0), as in DualSPHysics' dynamic boundaries.
    pub(super) fn clamp_wall_density(&mut self) {
        if self.num.boundary != BoundaryModel::Dynamic {
            return;
        }
        let rho0 = self.mats.params[self.mats.wall].rho0;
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
    pub(super) fn wall_contact(&mut self) {
        let st = &mut self.store;
        let boundaries = &self.walls.boundaries;
        let near_wall = &self.lists.near_wall;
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
        self.walls.contacts += hits;
    }
}

/// Material of wall particle `i`'s nearest moving neighbour (the first in list order among
/// equals; `u16::MAX` when it has none).
pub(super) fn nearest_material<const D: usize>(
    i: usize,
    nl: &landslide_core::neighbour::NeighbourList,
    phase: &[Phase],
    material: &[u16],
    position: &[SVector<f64, D>],
    periodic: &Option<Periodic>,
) -> u16 {
    let mut best = (f64::INFINITY, u16::MAX);
    for &j in nl.of(i) {
        let j = j as usize;
        if phase[j] == Phase::Boundary {
            continue;
        }
        let d2 = delta(periodic, &position[i], &position[j]).norm_squared();
        if d2 < best.0 {
            best = (d2, material[j]);
        }
    }
    best.1
}
