//! Health of the state: the per-step check (a NaN, a non-positive volume or a point outside
//! the scene domain stops the run with the point's id), and the checks of the seeded points
//! when the solver is built.

use crate::parallel::POINTS_PER_TASK;
use crate::solver::Mpm;
use landslide_core::scene::{Scene, SceneError};
use landslide_core::{ParticleStore, Phase, StepError};
use rayon::prelude::*;

/// The seeded points are something the MPM can run: some points, no boundary or rigid
/// particles (the MPM's walls are the scene's boundaries), every material index in range.
pub fn check_seeded<const D: usize>(
    scene: &Scene<D>,
    store: &ParticleStore<D>,
) -> Result<(), SceneError> {
    let file = scene.file_label.as_str();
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
    Ok(())
}

impl<const D: usize> Mpm<D> {
    /// The built solver's initial state passes the step check, and no point starts deeper
    /// behind a boundary than the penetration tolerance.
    pub(crate) fn check_initial_state(&self, file: &str) -> Result<(), SceneError> {
        if let Err(e) = self.check_detailed() {
            return Err(SceneError::new(
                file,
                "bodies",
                format!("initial state: {e}"),
            ));
        }
        if let Some(c) = &self.contact {
            let tol = self.num.penetration_tolerance * self.dx;
            for (i, x) in self.store.position.iter().enumerate() {
                for b in &c.boundaries {
                    let (d, _) = b.distance_and_normal(x);
                    if d < -tol {
                        return Err(SceneError::new(
                            file,
                            "bodies",
                            format!(
                                "particle id {} starts {:.3e} m behind boundary {:?}",
                                self.store.id[i], -d, b.name
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// First offending point (lowest index, so the report is thread-count independent).
    /// A cheap pass first (a NaN or ∞ in any component makes the sum of the components
    /// non-finite); the detailed search runs only when it finds something.
    #[inline(never)]
    pub(crate) fn check(&self) -> Result<(), StepError> {
        let st = &self.store;
        let domain = &self.domain;
        let stress = st.stress.as_deref().expect("allocated in new");
        // Zipped columns rather than indexing each by point: no bounds check per column.
        let suspect = st
            .position
            .par_iter()
            .with_min_len(POINTS_PER_TASK)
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
    pub(crate) fn check_detailed(&self) -> Result<(), StepError> {
        let st = &self.store;
        let domain = &self.domain;
        let bad = (0..st.len())
            .into_par_iter()
            .with_min_len(POINTS_PER_TASK)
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
