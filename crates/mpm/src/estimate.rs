//! What an MPM run of a scene will need in memory, before the solver allocates anything
//! (`landslide_core::cost`): the material points and the background grid over their bounding
//! box (the grid covers only where the points are, plus the shape functions' padding), at the
//! cell size `numerics.mpm` gives; a cell size of a micrometre over a metre of material is
//! refused with the node count instead of an allocation failure.
//!
//! Bytes: 400 a point (measured 329 B a point with the grid at 1.05 M points, dam break), and
//! twice a `Node` a grid node (the node and its contact cache entry).

use crate::grid::Node;
use crate::numerics::MpmNumerics;
use landslide_core::cost::MemoryEstimate;
use landslide_core::scene::{Scene, SceneError};
use landslide_core::ParticleStore;

/// Heap bytes of a material point besides the grid.
pub const BYTES_PER_POINT: f64 = 400.0;
/// Padding nodes on each side of the points' box (the widest shape function's reach + 1).
const PAD_NODES: f64 = 4.0;

/// The estimate for `scene` with its seeded points `store`.
pub fn memory<const D: usize>(
    scene: &Scene<D>,
    store: &ParticleStore<D>,
) -> Result<MemoryEstimate, SceneError> {
    let num = MpmNumerics::from_value(&scene.numerics.mpm, &scene.file_label)?;
    let dx = num
        .cell_size
        .unwrap_or(scene.dp * num.particles_per_direction as f64);
    let mut nodes = 1.0;
    for a in 0..D {
        let (lo, hi) = store
            .position
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x[a]), hi.max(x[a]))
            });
        let extent = if hi >= lo { hi - lo } else { 0.0 };
        nodes *= extent / dx + 2.0 * PAD_NODES + 1.0;
    }
    let mut e = MemoryEstimate::default();
    e.add("material points", store.len() as f64, BYTES_PER_POINT);
    e.add(
        format!(
            "grid nodes (cell size {} m)",
            landslide_core::scene::compact_number(dx)
        ),
        nodes,
        2.0 * std::mem::size_of::<Node<D>>() as f64,
    );
    Ok(e)
}
