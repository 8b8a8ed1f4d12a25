//! `ParticleStore<D>`: every particle of a run, as a struct of arrays.
//!
//! Both methods keep their material points here, so the probes and outputs read one
//! layout. Every column is declared once in [`crate::columns`]; columns that only some scenes
//! need are `Option`s, allocated by [`ParticleStore::allocate`] only when a material of the
//! scene needs them. Solvers read and write the typed fields directly (hot loops); whatever
//! has to visit every column (push, permute, outputs, checkpoints) goes through
//! [`ParticleStore::column`] / [`ParticleStore::column_vec`], whose matches are exhaustive.

use crate::columns::{Allocation, Column, Element, Rest};
pub use crate::phase::Phase;
use nalgebra::{Matrix3, SMatrix, SVector};

/// Which optional columns to allocate (the flags the methods have used so far; new columns are
/// allocated with [`ParticleStore::allocate`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OptionalColumns {
    pub stress: bool,
    /// Per-point law state, `plastic_state_len` f64 per particle.
    pub plastic_state_len: usize,
    pub pore_pressure: bool,
    pub water_velocity: bool,
    pub deformation_gradient: bool,
    pub affine: bool,
    /// Sleeping (`numerics.sleep`): the per-particle sleep clock.
    pub sleep_clock: bool,
}

impl OptionalColumns {
    /// The registry columns these flags ask for.
    pub fn columns(&self) -> Vec<Column> {
        let wanted = [
            (self.stress, Column::Stress),
            (self.plastic_state_len > 0, Column::PlasticState),
            (self.pore_pressure, Column::PorePressure),
            (self.water_velocity, Column::WaterVelocity),
            (self.deformation_gradient, Column::DeformationGradient),
            (self.affine, Column::Affine),
            (self.sleep_clock, Column::SleepClock),
        ];
        wanted.into_iter().filter(|w| w.0).map(|w| w.1).collect()
    }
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
    pub porosity: Option<Vec<f64>>,
    pub deformation_gradient: Option<Vec<SMatrix<f64, D, D>>>,
    /// APIC affine velocity matrix.
    pub affine: Option<Vec<SMatrix<f64, D, D>>>,
    /// Sleeping (`numerics.sleep`, [`crate::sleep`]): how long (s) the particle and its
    /// neighbourhood have been slower than the sleep bound; asleep from the hold time on.
    pub sleep_clock: Option<Vec<f64>>,
}

/// One column, read-only, whatever its element type.
#[derive(Clone, Copy, Debug)]
pub enum ColumnRef<'a, const D: usize> {
    F64(&'a [f64]),
    U16(&'a [u16]),
    U32(&'a [u32]),
    Phase(&'a [Phase]),
    Vector(&'a [SVector<f64, D>]),
    Matrix(&'a [SMatrix<f64, D, D>]),
    Tensor3(&'a [Matrix3<f64>]),
    /// `len` values per particle.
    Block(&'a [f64], usize),
}

/// One column's storage, whatever its element type.
#[derive(Debug)]
pub enum ColumnVec<'a, const D: usize> {
    F64(&'a mut Vec<f64>),
    U16(&'a mut Vec<u16>),
    U32(&'a mut Vec<u32>),
    Phase(&'a mut Vec<Phase>),
    Vector(&'a mut Vec<SVector<f64, D>>),
    Matrix(&'a mut Vec<SMatrix<f64, D, D>>),
    Tensor3(&'a mut Vec<Matrix3<f64>>),
    /// `len` values per particle.
    Block(&'a mut Vec<f64>, usize),
}

/// Run `$body` with `$v` bound to the typed slice or Vec of every non-block variant.
macro_rules! typed {
    ($e:expr, $ty:ident, $v:ident => $body:expr, $block:pat => $bbody:expr) => {
        match $e {
            $ty::F64($v) => $body,
            $ty::U16($v) => $body,
            $ty::U32($v) => $body,
            $ty::Phase($v) => $body,
            $ty::Vector($v) => $body,
            $ty::Matrix($v) => $body,
            $ty::Tensor3($v) => $body,
            $block => $bbody,
        }
    };
}

fn flat<T: Element>(v: &[T]) -> Vec<f64> {
    let mut out = Vec::with_capacity(v.len() * T::components());
    for x in v {
        x.write_f64(&mut out);
    }
    out
}

fn unflat<T: Element>(v: &mut [T], values: &[f64]) -> Result<(), String> {
    let k = T::components();
    if values.len() != v.len() * k {
        return Err(format!(
            "expected {} values ({} particles × {k}), got {}",
            v.len() * k,
            v.len(),
            values.len()
        ));
    }
    for (x, c) in v.iter_mut().zip(values.chunks_exact(k)) {
        *x = T::read_f64(c).ok_or_else(|| format!("value {c:?} out of range"))?;
    }
    Ok(())
}

fn gather<T: Clone>(v: &mut Vec<T>, order: &[usize]) {
    let out: Vec<T> = order.iter().map(|&i| v[i].clone()).collect();
    *v = out;
}

fn rest_value<T: Element>(rest: Rest) -> T {
    match rest {
        Rest::Identity => T::identity(),
        Rest::Zero | Rest::Given => T::zero(),
    }
}

impl<const D: usize> ColumnRef<'_, D> {
    /// f64 values per particle.
    pub fn components(&self) -> usize {
        match self {
            ColumnRef::F64(_) | ColumnRef::U16(_) | ColumnRef::U32(_) | ColumnRef::Phase(_) => 1,
            ColumnRef::Vector(_) => D,
            ColumnRef::Matrix(_) => D * D,
            ColumnRef::Tensor3(_) => 9,
            ColumnRef::Block(_, k) => *k,
        }
    }

    /// The column as flat f64 values, particle after particle (exact for every type).
    pub fn to_f64(&self) -> Vec<f64> {
        typed!(self, ColumnRef, v => flat(v), ColumnRef::Block(v, _) => v.to_vec())
    }

    /// Heap bytes of the values.
    pub fn bytes(&self) -> usize {
        fn size<T>(v: &[T]) -> usize {
            std::mem::size_of_val(v)
        }
        typed!(self, ColumnRef, v => size(v), ColumnRef::Block(v, _) => size(v))
    }
}

impl<const D: usize> ColumnVec<'_, D> {
    /// Reorder: element `k` becomes old element `order[k]` (blocks move whole).
    pub fn gather(&mut self, order: &[usize]) {
        typed!(self, ColumnVec, v => gather(v, order), ColumnVec::Block(v, k) => {
            let k = *k;
            let mut out = Vec::with_capacity(v.len());
            for &i in order {
                out.extend_from_slice(&v[i * k..(i + 1) * k]);
            }
            **v = out;
        })
    }

    /// Append one particle's rest value.
    pub fn push_rest(&mut self, rest: Rest) {
        typed!(self, ColumnVec, v => v.push(rest_value(rest)), ColumnVec::Block(v, k) => {
            let k = *k;
            v.extend(std::iter::repeat_n(0.0, k))
        })
    }

    /// Overwrite every value from the flat f64 form of [`ColumnRef::to_f64`] (same length).
    pub fn set_from_f64(&mut self, values: &[f64]) -> Result<(), String> {
        typed!(self, ColumnVec, v => unflat(v, values), ColumnVec::Block(v, _) => {
            if values.len() != v.len() {
                return Err(format!("expected {} values, got {}", v.len(), values.len()));
            }
            v.copy_from_slice(values);
            Ok(())
        })
    }
}

/// A column `Some` with `n` rest values when it is missing (existing ones are kept).
fn fill<T: Element>(slot: &mut Option<Vec<T>>, n: usize, rest: Rest) {
    if slot.is_none() {
        *slot = Some(vec![rest_value(rest); n]);
    }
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
        for c in Column::optional() {
            if let Some(mut v) = self.column_vec(c) {
                v.push_rest(c.spec().rest);
            }
        }
    }

    /// Allocate `column` with its rest value for every particle (kept if it exists; the
    /// always-allocated columns always exist). `block` is the values per particle of a block
    /// column (law state), ignored otherwise.
    pub fn allocate(&mut self, column: Column, block: usize) {
        let n = self.len();
        let rest = column.spec().rest;
        match column {
            Column::Id
            | Column::Material
            | Column::Phase
            | Column::Position
            | Column::InitialPosition
            | Column::Velocity
            | Column::Mass
            | Column::Volume
            | Column::Density
            | Column::Pressure => {}
            Column::Stress => fill(&mut self.stress, n, rest),
            Column::PlasticState => {
                if self.plastic_state.is_none() && block > 0 {
                    self.plastic_state_len = block;
                    self.plastic_state = Some(vec![0.0; n * block]);
                }
            }
            Column::PorePressure => fill(&mut self.pore_pressure, n, rest),
            Column::WaterVelocity => fill(&mut self.water_velocity, n, rest),
            Column::Porosity => fill(&mut self.porosity, n, rest),
            Column::DeformationGradient => fill(&mut self.deformation_gradient, n, rest),
            Column::Affine => fill(&mut self.affine, n, rest),
            Column::SleepClock => fill(&mut self.sleep_clock, n, rest),
        }
    }

    /// Allocate the optional columns that are asked for (existing ones are kept).
    pub fn allocate_optional(&mut self, columns: OptionalColumns) {
        for c in columns.columns() {
            self.allocate(c, columns.plastic_state_len);
        }
    }

    /// Column `c`, if allocated.
    pub fn column(&self, c: Column) -> Option<ColumnRef<'_, D>> {
        Some(match c {
            Column::Id => ColumnRef::U32(&self.id),
            Column::Material => ColumnRef::U16(&self.material),
            Column::Phase => ColumnRef::Phase(&self.phase),
            Column::Position => ColumnRef::Vector(&self.position),
            Column::InitialPosition => ColumnRef::Vector(&self.initial_position),
            Column::Velocity => ColumnRef::Vector(&self.velocity),
            Column::Mass => ColumnRef::F64(&self.mass),
            Column::Volume => ColumnRef::F64(&self.volume),
            Column::Density => ColumnRef::F64(&self.density),
            Column::Pressure => ColumnRef::F64(&self.pressure),
            Column::Stress => ColumnRef::Tensor3(self.stress.as_deref()?),
            Column::PlasticState => {
                ColumnRef::Block(self.plastic_state.as_deref()?, self.plastic_state_len)
            }
            Column::PorePressure => ColumnRef::F64(self.pore_pressure.as_deref()?),
            Column::WaterVelocity => ColumnRef::Vector(self.water_velocity.as_deref()?),
            Column::Porosity => ColumnRef::F64(self.porosity.as_deref()?),
            Column::DeformationGradient => ColumnRef::Matrix(self.deformation_gradient.as_deref()?),
            Column::Affine => ColumnRef::Matrix(self.affine.as_deref()?),
            Column::SleepClock => ColumnRef::F64(self.sleep_clock.as_deref()?),
        })
    }

    /// Column `c`'s storage, if allocated.
    pub fn column_vec(&mut self, c: Column) -> Option<ColumnVec<'_, D>> {
        Some(match c {
            Column::Id => ColumnVec::U32(&mut self.id),
            Column::Material => ColumnVec::U16(&mut self.material),
            Column::Phase => ColumnVec::Phase(&mut self.phase),
            Column::Position => ColumnVec::Vector(&mut self.position),
            Column::InitialPosition => ColumnVec::Vector(&mut self.initial_position),
            Column::Velocity => ColumnVec::Vector(&mut self.velocity),
            Column::Mass => ColumnVec::F64(&mut self.mass),
            Column::Volume => ColumnVec::F64(&mut self.volume),
            Column::Density => ColumnVec::F64(&mut self.density),
            Column::Pressure => ColumnVec::F64(&mut self.pressure),
            Column::Stress => ColumnVec::Tensor3(self.stress.as_mut()?),
            Column::PlasticState => {
                ColumnVec::Block(self.plastic_state.as_mut()?, self.plastic_state_len)
            }
            Column::PorePressure => ColumnVec::F64(self.pore_pressure.as_mut()?),
            Column::WaterVelocity => ColumnVec::Vector(self.water_velocity.as_mut()?),
            Column::Porosity => ColumnVec::F64(self.porosity.as_mut()?),
            Column::DeformationGradient => ColumnVec::Matrix(self.deformation_gradient.as_mut()?),
            Column::Affine => ColumnVec::Matrix(self.affine.as_mut()?),
            Column::SleepClock => ColumnVec::F64(self.sleep_clock.as_mut()?),
        })
    }

    /// Whether column `c` exists in this store.
    pub fn has(&self, c: Column) -> bool {
        self.column(c).is_some()
    }

    /// Names of every optional column, in registry order.
    pub const OPTIONAL_COLUMN_NAMES: [&'static str; 8] = {
        let mut out = [""; 8];
        let (mut k, mut j) = (0, 0);
        while k < Column::ALL.len() {
            let s = Column::ALL[k].spec();
            if matches!(s.allocation, Allocation::WhenNeeded) {
                out[j] = s.name;
                j += 1;
            }
            k += 1;
        }
        assert!(j == 8, "OPTIONAL_COLUMN_NAMES: update its length");
        out
    };

    /// Names of the optional columns that are allocated (reported in the run summary).
    pub fn allocated_optional_columns(&self) -> Vec<&'static str> {
        Column::optional()
            .filter(|&c| self.has(c))
            .map(|c| c.spec().name)
            .collect()
    }

    /// Names of the optional columns this scene did not need (reported in the run summary).
    pub fn absent_optional_columns(&self) -> Vec<&'static str> {
        Column::optional()
            .filter(|&c| !self.has(c))
            .map(|c| c.spec().name)
            .collect()
    }

    /// Reorder every column so that new index `k` holds old particle `order[k]`
    /// (used by the neighbour search to keep neighbours close in memory).
    pub fn permute(&mut self, order: &[usize]) {
        assert_eq!(order.len(), self.len(), "permutation length");
        for c in Column::ALL {
            if let Some(mut v) = self.column_vec(c) {
                v.gather(order);
            }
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

    /// Heap bytes held by the store's columns (for the memory report).
    pub fn heap_bytes(&self) -> usize {
        Column::ALL
            .into_iter()
            .filter_map(|c| self.column(c))
            .map(|c| c.bytes())
            .sum()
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

    /// A store with every column allocated and every value distinct: value = 1000·column +
    /// 10·particle + component (phases and ids cycle through their valid values).
    fn every_column_distinct<const D: usize>(n: usize) -> ParticleStore<D> {
        let mut s = ParticleStore::<D>::new();
        for c in Column::optional() {
            s.allocate(c, 3);
        }
        for _ in 0..n {
            s.push(SVector::zeros(), SVector::zeros(), 1.0, 1.0, 0, Phase::Soil);
        }
        for c in Column::ALL {
            let k = s.column(c).unwrap().components();
            let values: Vec<f64> = (0..n * k)
                .map(|j| match c {
                    Column::Phase => (j % 4) as f64,
                    Column::Id | Column::Material => (j * 7 % 11) as f64,
                    _ => (1000 * c.index() + 10 * (j / k) + j % k) as f64,
                })
                .collect();
            s.column_vec(c).unwrap().set_from_f64(&values).unwrap();
        }
        s
    }

    #[test]
    fn every_registered_column_is_allocated_pushed_permuted_and_round_trips() {
        fn check<const D: usize>() {
            let n = 5;
            let mut s = every_column_distinct::<D>(n);
            assert!(s.absent_optional_columns().is_empty());
            assert_eq!(
                s.allocated_optional_columns(),
                ParticleStore::<D>::OPTIONAL_COLUMN_NAMES.to_vec()
            );
            let before: Vec<Vec<f64>> = Column::ALL
                .iter()
                .map(|&c| s.column(c).unwrap().to_f64())
                .collect();
            let order = [4, 2, 0, 3, 1];
            s.permute(&order);
            for (c, old) in Column::ALL.into_iter().zip(&before) {
                let col = s.column(c).unwrap();
                let k = col.components();
                let new = col.to_f64();
                for (i, &o) in order.iter().enumerate() {
                    assert_eq!(
                        new[i * k..(i + 1) * k],
                        old[o * k..(o + 1) * k],
                        "{c:?} particle {i}"
                    );
                }
            }
            // A pushed particle gets each optional column's rest value.
            s.push(SVector::zeros(), SVector::zeros(), 1.0, 1.0, 0, Phase::Soil);
            for c in Column::ALL {
                let col = s.column(c).unwrap();
                let k = col.components();
                assert_eq!(col.to_f64().len(), (n + 1) * k, "{c:?}");
            }
            let f = s.deformation_gradient.as_ref().unwrap()[n];
            assert_eq!(f, SMatrix::<f64, D, D>::identity());
            assert_eq!(s.state_of(n), &[0.0; 3]);
            // Every column's bytes are counted.
            let bytes: usize = Column::ALL
                .iter()
                .map(|&c| s.column(c).unwrap().bytes())
                .sum();
            assert_eq!(s.heap_bytes(), bytes);
            assert!(bytes >= (n + 1) * 8 * Column::ALL.len());
        }
        check::<2>();
        check::<3>();
    }

    #[test]
    fn a_dry_store_has_only_the_always_columns() {
        let mut s = ParticleStore::<2>::new();
        s.push(Vector2::zeros(), Vector2::zeros(), 1.0, 1.0, 0, Phase::Soil);
        assert!(s.allocated_optional_columns().is_empty());
        assert_eq!(s.absent_optional_columns().len(), 8);
        for c in Column::ALL {
            let always = c.spec().allocation == Allocation::Always;
            assert_eq!(s.has(c), always, "{c:?}");
        }
    }

    #[test]
    fn set_from_f64_refuses_a_wrong_length() {
        let mut s = every_column_distinct::<2>(2);
        let e = s
            .column_vec(Column::Velocity)
            .unwrap()
            .set_from_f64(&[1.0; 3])
            .unwrap_err();
        assert!(e.contains("expected 4 values"), "{e}");
    }
}
