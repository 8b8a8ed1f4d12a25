//! What a checkpoint holds of the SPH solver beyond the store's columns, so that a restored
//! run continues bit for bit: the step and list-build counters (the Verlet reset and the
//! reorder cadence count them), the potential energy of the periodic wraps, the last pass's step bounds (the skin check and the next dt
//! read them), the neighbour list as built (its order is the summation order; a rebuild at
//! the restored positions would sum in another order), the positions it was built at, and
//! the solver's own per-particle columns (wall normals and contact kinds, permuted with the
//! store; EOS viscosities; Verlet history) and, last, the counts of active wall particles
//! (`active.rs`; optional, so that a checkpoint written before them still restores), and with
//! sleeping on its time, pending check and mask (`sleeping.rs`). The idle walls' mask is not
//! kept: a restored run steps every wall particle until its next list build, which gives the
//! same values. Everything else is rebuilt every step.

use super::Sph;
use landslide_core::checkpoint::{StateReader, StateWriter};
use landslide_core::neighbour::NeighbourList;
use nalgebra::SVector;

impl<const D: usize> Sph<D> {
    pub(super) fn write_state(&self, w: &mut StateWriter) {
        w.u64("steps", self.steps as u64);
        w.u64("list_builds", self.lists.builds as u64);
        w.f64("wrapped_potential_j", self.wrapped_potential_j);
        w.f64("max_acc", self.bounds.max_acc);
        w.f64("max_visc", self.bounds.max_visc);
        w.f64("max_nu", self.bounds.max_nu);
        let (counts, indices) = self.lists.list.to_flat();
        w.u32s("list_counts", &counts);
        w.u32s("list_indices", &indices);
        w.f64s("x_built", &flatten(&self.lists.x_built));
        let near: Vec<u32> = self.lists.near_wall.iter().map(|&b| b as u32).collect();
        w.u32s("near_wall", &near);
        w.f64s("full", &self.cols.full);
        w.f64s("normal", &flatten(&self.cols.normal));
        w.f64s("mu", &self.cols.mu);
        w.f64s("eta", &self.cols.eta);
        w.f64s("prev_v", &flatten(&self.cols.prev_v));
        w.f64s("prev_rho", &self.cols.prev_rho);
        // Last: a checkpoint written before the active walls has no such field.
        let a = &self.lists.active;
        w.u64("active_last", a.last as u64);
        w.u64("active_min", a.min as u64);
        w.u64("active_max", a.max as u64);
        w.u64("active_step_sum", a.step_sum);
        w.u64("active_steps", a.steps);
        // Sleeping on: its time, counts, pending check and mask (the clock is a store column).
        if let Some(sl) = &self.sleep {
            w.f64("sleep_t", sl.t);
            w.u64("sleep_most", sl.most as u64);
            w.u64("sleep_due", sl.due as u64);
            let asleep: Vec<u32> = sl.asleep.iter().map(|&b| b as u32).collect();
            w.u32s("sleep_asleep", &asleep);
        }
    }

    pub(super) fn read_state(&mut self, r: &mut StateReader<'_>) -> Result<(), String> {
        let n = self.store.len();
        self.steps = r.u64("steps")? as usize;
        self.lists.builds = r.u64("list_builds")? as usize;
        self.wrapped_potential_j = r.f64("wrapped_potential_j")?;
        self.bounds.max_acc = r.f64("max_acc")?;
        self.bounds.max_visc = r.f64("max_visc")?;
        self.bounds.max_nu = r.f64("max_nu")?;
        let counts = r.u32s("list_counts")?;
        let indices = r.u32s("list_indices")?;
        self.lists.list = NeighbourList::from_flat(&counts, &indices)?;
        self.lists.x_built = vectors(r.f64s("x_built")?, "x_built")?;
        self.lists.near_wall = r.u32s("near_wall")?.into_iter().map(|b| b != 0).collect();
        // No idle walls until the next build: the full loops give every particle its values.
        self.lists.idle.clear();
        self.lists.idle_walls.clear();
        self.lists.busy_walls.clear();
        self.lists.moving.clear();
        self.cols.full = r.f64s("full")?;
        self.cols.normal = vectors(r.f64s("normal")?, "normal")?;
        self.cols.mu = r.f64s("mu")?;
        self.cols.eta = r.f64s("eta")?;
        self.cols.prev_v = vectors(r.f64s("prev_v")?, "prev_v")?;
        self.cols.prev_rho = r.f64s("prev_rho")?;
        if !r.finished() {
            let a = &mut self.lists.active;
            a.last = r.u64("active_last")? as usize;
            a.min = r.u64("active_min")? as usize;
            a.max = r.u64("active_max")? as usize;
            a.step_sum = r.u64("active_step_sum")?;
            a.steps = r.u64("active_steps")?;
        }
        if let Some(sl) = self.sleep.as_mut() {
            sl.t = r.f64("sleep_t")?;
            sl.most = r.u64("sleep_most")? as usize;
            sl.due = r.u64("sleep_due")? != 0;
            sl.asleep = r
                .u32s("sleep_asleep")?
                .into_iter()
                .map(|b| b != 0)
                .collect();
            if sl.asleep.len() != n {
                return Err(format!(
                    "solver state: sleep_asleep has {} rows, the store {n}",
                    sl.asleep.len()
                ));
            }
            // The sleepers keep their pass inputs: the first `Pressure` stage runs over every
            // particle, as after the step that put them to sleep.
            self.sleep_set_changed();
            self.lists.fresh = true;
        }
        for (name, len) in [
            ("list", self.lists.list.len()),
            ("full", self.cols.full.len()),
            ("normal", self.cols.normal.len()),
            ("mu", self.cols.mu.len()),
        ] {
            if len != n && !(name == "list" && len == 0) {
                return Err(format!(
                    "solver state: {name} has {len} rows, the store {n}"
                ));
            }
        }
        Ok(())
    }
}

fn flatten<const D: usize>(v: &[SVector<f64, D>]) -> Vec<f64> {
    v.iter().flat_map(|x| x.iter().copied()).collect()
}

fn vectors<const D: usize>(flat: Vec<f64>, name: &str) -> Result<Vec<SVector<f64, D>>, String> {
    if !flat.len().is_multiple_of(D) {
        return Err(format!("solver state: {name} is not a list of {D}-vectors"));
    }
    Ok(flat
        .chunks_exact(D)
        .map(SVector::<f64, D>::from_column_slice)
        .collect())
}
