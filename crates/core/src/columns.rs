//! The column registry: every per-particle column of [`crate::ParticleStore`] declared once.
//!
//! A column is one [`Column`] variant with its [`ColumnSpec`] (name, element type and
//! components, when it is allocated, whether the VTK snapshot shows it, whether a checkpoint
//! saves it, how reordering moves it, its rest value). Everything that has to visit every
//! column iterates [`Column::ALL`]: allocation and `push` (rest values), reordering by cell
//! ([`crate::ParticleStore::permute`]), the VTK writer, the summary's allocated and absent
//! lists, the memory report and checkpoints.
//!
//! Adding a column is one variant, one arm in [`Column::spec`], one field in the store and one
//! arm in each of the store's two accessors ([`crate::ParticleStore::column`] and
//! `column_vec`); the matches are exhaustive, so a column without storage or without a spec
//! does not compile, and the VTK writer's exhaustive match does the same for outputs. The
//! store's tests fill every column with distinct values and check that allocation, permutation,
//! the VTK writer and the flat f64 round trip (the checkpoint's encoding) handle each one.

use crate::phase::Phase;
use nalgebra::SMatrix;

/// One per-particle column of the store.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Column {
    Id,
    Material,
    Phase,
    Position,
    InitialPosition,
    Velocity,
    Mass,
    Volume,
    Density,
    Pressure,
    Stress,
    PlasticState,
    PorePressure,
    WaterVelocity,
    Porosity,
    DeformationGradient,
    Affine,
    SleepClock,
}

/// What one element (one particle's entry) of a column is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementKind {
    F64,
    U16,
    U32,
    Phase,
    /// `SVector<f64, D>`.
    Vector,
    /// `SMatrix<f64, D, D>`.
    Matrix,
    /// `Matrix3<f64>` in 2D and 3D (plane-strain stress keeps σ_zz).
    Tensor3,
    /// `block` f64 values per particle (law state; its length is set when allocated).
    Block,
}

impl ElementKind {
    /// f64 values per particle in dimension `d` (`block` for [`ElementKind::Block`]).
    pub const fn components(self, d: usize, block: usize) -> usize {
        match self {
            ElementKind::F64 | ElementKind::U16 | ElementKind::U32 | ElementKind::Phase => 1,
            ElementKind::Vector => d,
            ElementKind::Matrix => d * d,
            ElementKind::Tensor3 => 9,
            ElementKind::Block => block,
        }
    }
}

/// When a column exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Allocation {
    /// In every store.
    Always,
    /// Only when a method asks for it because a material of the scene needs it.
    WhenNeeded,
}

/// The value a new particle (or a newly allocated column) gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rest {
    /// Set explicitly by `push` (the always-allocated columns).
    Given,
    Zero,
    Identity,
}

/// How reordering moves a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reorder {
    /// Element `k` of the new order is element `order[k]` of the old.
    Gather,
    /// The same, a block of values at a time.
    GatherBlock,
}

/// The declaration of one column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ColumnSpec {
    /// Name in summaries, checkpoints and (for raw columns) VTK.
    pub name: &'static str,
    pub element: ElementKind,
    pub allocation: Allocation,
    pub rest: Rest,
    /// Written (itself or as derived arrays) to VTK snapshots.
    pub vtk: bool,
    /// Saved by checkpoints: everything a step reads and cannot rebuild.
    pub checkpoint: bool,
    pub reorder: Reorder,
    /// What it holds, for the docs and the summary.
    pub meaning: &'static str,
}

impl Column {
    /// Every column, in the order the consumers visit them.
    pub const ALL: [Column; 18] = [
        Column::Id,
        Column::Material,
        Column::Phase,
        Column::Position,
        Column::InitialPosition,
        Column::Velocity,
        Column::Mass,
        Column::Volume,
        Column::Density,
        Column::Pressure,
        Column::Stress,
        Column::PlasticState,
        Column::PorePressure,
        Column::WaterVelocity,
        Column::Porosity,
        Column::DeformationGradient,
        Column::Affine,
        Column::SleepClock,
    ];

    /// The declaration of this column.
    pub const fn spec(self) -> ColumnSpec {
        use Allocation::*;
        use ElementKind as E;
        const fn always(
            name: &'static str,
            element: ElementKind,
            vtk: bool,
            meaning: &'static str,
        ) -> ColumnSpec {
            ColumnSpec {
                name,
                element,
                allocation: Always,
                rest: Rest::Given,
                vtk,
                checkpoint: true,
                reorder: Reorder::Gather,
                meaning,
            }
        }
        const fn needed(
            name: &'static str,
            element: ElementKind,
            rest: Rest,
            vtk: bool,
            meaning: &'static str,
        ) -> ColumnSpec {
            ColumnSpec {
                name,
                element,
                allocation: WhenNeeded,
                rest,
                vtk,
                checkpoint: true,
                reorder: match element {
                    E::Block => Reorder::GatherBlock,
                    _ => Reorder::Gather,
                },
                meaning,
            }
        }
        match self {
            Column::Id => always(
                "id",
                E::U32,
                true,
                "stable particle id, unchanged by reordering",
            ),
            Column::Material => {
                always("material", E::U16, true, "index into the scene's materials")
            }
            Column::Phase => always("phase", E::Phase, true, "soil, water, boundary or rigid"),
            Column::Position => always("position", E::Vector, true, "position (m)"),
            Column::InitialPosition => {
                always("initial_position", E::Vector, true, "position at t = 0 (m)")
            }
            Column::Velocity => always("velocity", E::Vector, true, "velocity (m/s)"),
            Column::Mass => always("mass", E::F64, false, "mass (kg; kg/m in 2D)"),
            Column::Volume => always("volume", E::F64, false, "current volume (m³; m² in 2D)"),
            Column::Density => always("density", E::F64, true, "density (kg/m³)"),
            Column::Pressure => always(
                "pressure",
                E::F64,
                true,
                "pressure (Pa, compression positive)",
            ),
            Column::Stress => needed(
                "stress",
                E::Tensor3,
                Rest::Zero,
                true,
                "Cauchy stress, 3×3, tension positive",
            ),
            Column::PlasticState => needed(
                "plastic_state",
                E::Block,
                Rest::Zero,
                true,
                "law state (first value: accumulated plastic shear strain)",
            ),
            Column::PorePressure => needed(
                "pore_pressure",
                E::F64,
                Rest::Zero,
                true,
                "pore-water pressure (Pa, compression positive)",
            ),
            Column::WaterVelocity => needed(
                "water_velocity",
                E::Vector,
                Rest::Zero,
                true,
                "velocity of the pore water (m/s)",
            ),
            Column::Porosity => needed(
                "porosity",
                E::F64,
                Rest::Zero,
                true,
                "porosity n of a saturated soil point (volume of pores / total volume)",
            ),
            Column::DeformationGradient => needed(
                "deformation_gradient",
                E::Matrix,
                Rest::Identity,
                false,
                "deformation gradient F",
            ),
            Column::Affine => needed(
                "affine",
                E::Matrix,
                Rest::Zero,
                false,
                "APIC affine velocity matrix",
            ),
            Column::SleepClock => needed(
                "sleep_clock",
                E::F64,
                Rest::Zero,
                true,
                "time (s) the particle and its neighbourhood have been slower than the sleep \
                 bound; asleep from the hold time on (`numerics.sleep`, crate::sleep)",
            ),
        }
    }

    /// Position of this column in [`Column::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The columns that exist only when a method asks for them.
    pub fn optional() -> impl Iterator<Item = Column> {
        Column::ALL
            .into_iter()
            .filter(|c| c.spec().allocation == Allocation::WhenNeeded)
    }

    /// The column of this name.
    pub fn by_name(name: &str) -> Option<Column> {
        Column::ALL.into_iter().find(|c| c.spec().name == name)
    }
}

/// An element type a column can hold: its rest values and its flat f64 encoding (the
/// checkpoint's and the comparison tests' common form; exact for every type used).
pub trait Element: Clone + Send + Sync + 'static {
    fn zero() -> Self;
    /// The multiplicative identity where one exists (matrices), else zero.
    fn identity() -> Self {
        Self::zero()
    }
    fn write_f64(&self, out: &mut Vec<f64>);
    /// Read one element from exactly its number of values; `None` if they do not encode one.
    fn read_f64(values: &[f64]) -> Option<Self>;
    fn components() -> usize;
}

impl Element for f64 {
    fn zero() -> Self {
        0.0
    }
    fn write_f64(&self, out: &mut Vec<f64>) {
        out.push(*self);
    }
    fn read_f64(v: &[f64]) -> Option<Self> {
        Some(v[0])
    }
    fn components() -> usize {
        1
    }
}

/// Integers round-trip exactly through f64 (u16 and u32 are below 2⁵³).
macro_rules! integer_element {
    ($t:ty) => {
        impl Element for $t {
            fn zero() -> Self {
                0
            }
            fn write_f64(&self, out: &mut Vec<f64>) {
                out.push(*self as f64);
            }
            fn read_f64(v: &[f64]) -> Option<Self> {
                let x = v[0];
                (x.fract() == 0.0 && x >= 0.0 && x <= <$t>::MAX as f64).then(|| x as $t)
            }
            fn components() -> usize {
                1
            }
        }
    };
}
integer_element!(u16);
integer_element!(u32);

impl Element for Phase {
    fn zero() -> Self {
        Phase::Soil
    }
    fn write_f64(&self, out: &mut Vec<f64>) {
        out.push(*self as u8 as f64);
    }
    fn read_f64(v: &[f64]) -> Option<Self> {
        Phase::ALL.into_iter().find(|p| *p as u8 as f64 == v[0])
    }
    fn components() -> usize {
        1
    }
}

/// Vectors (`C = 1`) and matrices, column-major as nalgebra stores them.
impl<const R: usize, const C: usize> Element for SMatrix<f64, R, C> {
    fn zero() -> Self {
        Self::zeros()
    }
    fn identity() -> Self {
        Self::identity()
    }
    fn write_f64(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.as_slice());
    }
    fn read_f64(v: &[f64]) -> Option<Self> {
        Some(Self::from_column_slice(v))
    }
    fn components() -> usize {
        R * C
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_is_listed_once_in_variant_order_with_a_unique_name() {
        for (k, c) in Column::ALL.into_iter().enumerate() {
            assert_eq!(c.index(), k, "{c:?} out of place in Column::ALL");
            assert_eq!(Column::by_name(c.spec().name), Some(c));
        }
        let mut names: Vec<_> = Column::ALL.iter().map(|c| c.spec().name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Column::ALL.len());
    }

    #[test]
    fn given_rest_values_only_for_always_allocated_columns() {
        for c in Column::ALL {
            let s = c.spec();
            assert_eq!(
                s.rest == Rest::Given,
                s.allocation == Allocation::Always,
                "{c:?}"
            );
            assert_eq!(
                s.reorder == Reorder::GatherBlock,
                s.element == ElementKind::Block,
                "{c:?}"
            );
        }
    }

    #[test]
    fn integer_and_phase_encodings_refuse_what_they_cannot_hold() {
        assert_eq!(u16::read_f64(&[65535.0]), Some(65535));
        assert_eq!(u16::read_f64(&[65536.0]), None);
        assert_eq!(u32::read_f64(&[1.5]), None);
        assert_eq!(Phase::read_f64(&[1.0]), Some(Phase::Water));
        assert_eq!(Phase::read_f64(&[7.0]), None);
    }
}
