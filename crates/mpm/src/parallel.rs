//! How finely the per-point and per-node loops are split across threads.
//!
//! Handing a piece of a loop to another thread costs about 5–20 µs on this kind of machine
//! (a futex wake and the steal), while the lightest per-point loops (moving a point, the
//! speed bound) take 20–50 ns a point and the constitutive update ~0.3 µs. A loop of fewer
//! items than these runs on the calling thread in one piece, so a small scene does not pay a
//! hand-off per stage per step (measured: `aso-bridge-2d` at dp 7, 76 points and ~900 nodes,
//! spent most of its step time in hand-offs; see `crates/mpm/README.md`, "Speed"). Splitting
//! never changes a result: every parallel loop of the crate either writes its own item or
//! reduces with an exact operation (max, min, any, ordered collect).

/// Fewest material points a thread is given in one piece of a light loop (a few flops a
/// point: moving, the speed bound, the checks).
pub(crate) const POINTS_PER_TASK: usize = 512;
/// The same for a loop with a stencil gather or scatter, a return map or a distance query
/// per point (0.1–1 µs a point: worth a hand-off from a few dozen points).
pub(crate) const POINTS_PER_HEAVY_TASK: usize = 64;
/// Fewest grid nodes a thread is given in one piece.
pub(crate) const NODES_PER_TASK: usize = 2048;
