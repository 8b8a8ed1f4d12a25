//! `ParticleStore<D>`: every particle of a run, as a struct of arrays.
//!
//! Both methods keep their material points here, so the probes and outputs read one
//! layout. Columns that only some scenes need are `Option`s, allocated by
//! [`ParticleStore::allocate_optional`] only when a material of the scene needs them.

use nalgebra::{Matrix3, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// What a particle is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[repr(u8)]
pub enum Phase {
    Soil = 0,
    Water = 1,
    /// Fixed wall/terrain particle (SPH only); never moves, never measured by probes.
    Boundary = 2,
    Rigid = 3,
}

impl Phase {
    /// Moving material that probes measure (soil and water, not walls or rigid bodies).
    pub fn is_fluid_or_soil(self) -> bool {
        matches!(self, Phase::Soil | Phase::Water)
    }
}

/// Which optional columns to allocate.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OptionalColumns {
    pub stress: bool,
    /// Per-point law state, `plastic_state_len` f64 per particle.
    pub plastic_state_len: usize,
    pub pore_pressure: bool,
    pub water_velocity: bool,
    pub deformation_gradient: bool,
    pub affine: bool,
}

/// Struct-of-arrays particle storage, generic in the dimension.
#[derive(Clone, Debug, Default)]
pub struct ParticleStore<const D: usize> {
    pub position: Vec<SVector<f64, D>>,
    pub velocity: Vec<SVector<f64, D>>,
    pub mass: Vec<f64>,
    pub density: Vec<f64>,
    /// Current volume (m³ in 3D, m² per metre of depth in 2D).
    pub volume: Vec<f64>,
    /// Pressure (Pa, compression positive): EOS pressure or −tr(σ)/3.
    pub pressure: Vec<f64>,
    /// Index into the scene's material list.
    pub material: Vec<u16>,
    pub phase: Vec<Phase>,
    /// Stable particle id, unchanged by reordering.
    pub id: Vec<u32>,
    pub initial_position: Vec<SVector<f64, D>>,
    /// Cauchy stress, 3×3 in 2D (plane strain) and 3D, tension positive.
    pub stress: Option<Vec<Matrix3<f64>>>,
    /// Law state, `plastic_state_len` values per particle, flat.
    pub plastic_state: Option<Vec<f64>>,
    pub plastic_state_len: usize,
    pub pore_pressure: Option<Vec<f64>>,
    pub water_velocity: Option<Vec<SVector<f64, D>>>,
    pub deformation_gradient: Option<Vec<SMatrix<f64, D, D>>>,
    /// APIC affine velocity matrix.
    pub affine: Option<Vec<SMatrix<f64, D, D>>>,
}

impl<const D: usize> ParticleStore<D> {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Append one particle; optional columns (if allocated) get their rest values.
    pub fn push(
        &mut self,
        position: SVector<f64, D>,
        velocity: SVector<f64, D>,
        mass: f64,
        density: f64,
        material: u16,
        phase: Phase,
    ) {
        let id = self.position.len() as u32;
        self.position.push(position);
        self.velocity.push(velocity);
        self.mass.push(mass);
        self.density.push(density);
        self.volume.push(mass / density);
        self.pressure.push(0.0);
        self.material.push(material);
        self.phase.push(phase);
        self.id.push(id);
        self.initial_position.push(position);
        if let Some(s) = &mut self.stress {
            s.push(Matrix3::zeros());
        }
        if let Some(s) = &mut self.plastic_state {
            s.extend(std::iter::repeat_n(0.0, self.plastic_state_len));
        }
        if let Some(s) = &mut self.pore_pressure {
            s.push(0.0);
        }
        if let Some(s) = &mut self.water_velocity {
            s.push(SVector::zeros());
        }
        if let Some(s) = &mut self.deformation_gradient {
            s.push(SMatrix::identity());
        }
        if let Some(s) = &mut self.affine {
            s.push(SMatrix::zeros());
        }
    }

    /// Allocate the optional columns that are asked for (existing ones are kept).
    pub fn allocate_optional(&mut self, columns: OptionalColumns) {
        let n = self.len();
        if columns.stress && self.stress.is_none() {
            self.stress = Some(vec![Matrix3::zeros(); n]);
        }
        if columns.plastic_state_len > 0 && self.plastic_state.is_none() {
            self.plastic_state_len = columns.plastic_state_len;
            self.plastic_state = Some(vec![0.0; n * columns.plastic_state_len]);
        }
        if columns.pore_pressure && self.pore_pressure.is_none() {
            self.pore_pressure = Some(vec![0.0; n]);
        }
        if columns.water_velocity && self.water_velocity.is_none() {
            self.water_velocity = Some(vec![SVector::zeros(); n]);
        }
        if columns.deformation_gradient && self.deformation_gradient.is_none() {
            self.deformation_gradient = Some(vec![SMatrix::identity(); n]);
        }
        if columns.affine && self.affine.is_none() {
            self.affine = Some(vec![SMatrix::zeros(); n]);
        }
    }

    /// Names of every optional column, in the order `allocated_optional_columns` lists them.
    pub const OPTIONAL_COLUMN_NAMES: [&'static str; 6] = [
        "stress",
        "plastic_state",
        "pore_pressure",
        "water_velocity",
        "deformation_gradient",
        "affine",
    ];

    /// Names of the optional columns that are allocated (reported in the run summary).
    pub fn allocated_optional_columns(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        if self.stress.is_some() {
            out.push("stress");
        }
        if self.plastic_state.is_some() {
            out.push("plastic_state");
        }
        if self.pore_pressure.is_some() {
            out.push("pore_pressure");
        }
        if self.water_velocity.is_some() {
            out.push("water_velocity");
        }
        if self.deformation_gradient.is_some() {
            out.push("deformation_gradient");
        }
        if self.affine.is_some() {
            out.push("affine");
        }
        out
    }

    /// Reorder every column so that new index `k` holds old particle `order[k]`
    /// (used by the neighbour search to keep neighbours close in memory).
    pub fn permute(&mut self, order: &[usize]) {
        assert_eq!(order.len(), self.len(), "permutation length");
        fn gather<T: Clone>(v: &mut Vec<T>, order: &[usize]) {
            let out: Vec<T> = order.iter().map(|&i| v[i].clone()).collect();
            *v = out;
        }
        gather(&mut self.position, order);
        gather(&mut self.velocity, order);
        gather(&mut self.mass, order);
        gather(&mut self.density, order);
        gather(&mut self.volume, order);
        gather(&mut self.pressure, order);
        gather(&mut self.material, order);
        gather(&mut self.phase, order);
        gather(&mut self.id, order);
        gather(&mut self.initial_position, order);
        if let Some(v) = &mut self.stress {
            gather(v, order);
        }
        if let Some(v) = &mut self.plastic_state {
            let k = self.plastic_state_len;
            let mut out = Vec::with_capacity(v.len());
            for &i in order {
                out.extend_from_slice(&v[i * k..(i + 1) * k]);
            }
            *v = out;
        }
        if let Some(v) = &mut self.pore_pressure {
            gather(v, order);
        }
        if let Some(v) = &mut self.water_velocity {
            gather(v, order);
        }
        if let Some(v) = &mut self.deformation_gradient {
            gather(v, order);
        }
        if let Some(v) = &mut self.affine {
            gather(v, order);
        }
    }

    /// Law state of particle `i` (empty when none is allocated).
    pub fn state_of(&self, i: usize) -> &[f64] {
        match &self.plastic_state {
            Some(v) => &v[i * self.plastic_state_len..(i + 1) * self.plastic_state_len],
            None => &[],
        }
    }

    /// Indices of the particles that probes measure (soil and water).
    pub fn moving_indices(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| self.phase[i].is_fluid_or_soil())
    }

    /// Approximate heap bytes held by the store (for the memory report).
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        let n = self.len();
        let mut b = n
            * (3 * size_of::<SVector<f64, D>>()
                + 4 * size_of::<f64>()
                + size_of::<u16>()
                + size_of::<Phase>()
                + size_of::<u32>());
        if self.stress.is_some() {
            b += n * size_of::<Matrix3<f64>>();
        }
        if let Some(v) = &self.plastic_state {
            b += v.len() * 8;
        }
        if self.pore_pressure.is_some() {
            b += n * 8;
        }
        if self.water_velocity.is_some() {
            b += n * size_of::<SVector<f64, D>>();
        }
        if self.deformation_gradient.is_some() {
            b += n * size_of::<SMatrix<f64, D, D>>();
        }
        if self.affine.is_some() {
            b += n * size_of::<SMatrix<f64, D, D>>();
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn permute_keeps_rows_together_and_ids_stable() {
        let mut s = ParticleStore::<2>::new();
        s.allocate_optional(OptionalColumns {
            plastic_state_len: 2,
            ..Default::default()
        });
        for k in 0..4 {
            let x = k as f64;
            s.push(
                Vector2::new(x, 0.0),
                Vector2::zeros(),
                x + 1.0,
                1000.0,
                0,
                Phase::Water,
            );
            let st = s.plastic_state.as_mut().unwrap();
            st[2 * k] = x;
            st[2 * k + 1] = -x;
        }
        s.permute(&[3, 1, 0, 2]);
        assert_eq!(s.id, vec![3, 1, 0, 2]);
        assert_eq!(s.mass, vec![4.0, 2.0, 1.0, 3.0]);
        assert_eq!(s.state_of(0), &[3.0, -3.0]);
        assert_eq!(s.position[3][0], 2.0);
    }
}
