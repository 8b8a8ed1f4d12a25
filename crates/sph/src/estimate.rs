//! What an SPH run of a scene will need in memory, before the solver allocates anything
//! (`landslide_core::cost`): the seeded particles, the wall particles the boundaries will give
//! (counted band by band, stopping at a cap, so a 2000 km polyline or a million wall layers are
//! refused, not allocated) and the neighbour pairs of the kernel support with its Verlet skin.
//!
//! Bytes per particle: 500, the solver's measured heap per particle without the neighbour
//! lists (`heap_bytes` of `aso-lab-2d`: 493 B a particle with its 13 pairs, dam break 591 B
//! with 28), and 4 bytes per listed pair (a `u32` neighbour index).

use crate::numerics::SphNumerics;
use landslide_core::cost::MemoryEstimate;
use landslide_core::geometry::count_boundary_particles;
use landslide_core::scene::{Scene, SceneError};

/// Heap bytes of a particle besides its neighbour list.
pub const BYTES_PER_PARTICLE: f64 = 500.0;
/// Bytes of one listed pair.
pub const BYTES_PER_PAIR: f64 = 4.0;
/// Wall particles are counted up to this many per boundary (beyond it the estimate alone is
/// tens of gigabytes).
pub const WALL_COUNT_CAP: usize = 100_000_000;

/// The estimate for `scene` with `seeded` moving particles.
pub fn memory<const D: usize>(
    scene: &Scene<D>,
    seeded: usize,
) -> Result<MemoryEstimate, SceneError> {
    let num = SphNumerics::from_value(&scene.numerics.sph, &scene.file_label)?;
    let dp = scene.dp;
    let h = num.coefh * (D as f64).sqrt() * dp;
    let layers = num
        .boundary_layers
        .unwrap_or((2.0 * h / dp - 1e-9).ceil() as usize);
    let mut walls = 0.0;
    for b in &scene.boundaries {
        walls += match count_boundary_particles(b, &scene.domain, dp, layers, WALL_COUNT_CAP) {
            Some(n) => n as f64,
            None => WALL_COUNT_CAP as f64,
        };
    }
    // Neighbours within the list radius 2h(1 + skin): the lattice points in a disc or ball.
    let r = 2.0 * h * (1.0 + num.neighbour_skin) / dp;
    let pairs_each = match D {
        2 => std::f64::consts::PI * r * r,
        _ => 4.0 / 3.0 * std::f64::consts::PI * r * r * r,
    };
    let n = seeded as f64 + walls;
    let mut e = MemoryEstimate::default();
    e.add("particles", seeded as f64, BYTES_PER_PARTICLE);
    e.add("wall particles", walls, BYTES_PER_PARTICLE);
    e.add("neighbour pairs", n * pairs_each, BYTES_PER_PAIR);
    Ok(e)
}
