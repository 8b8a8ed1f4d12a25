//! The background grid: a dense box of nodes covering only the current bounding box of the
//! material points (plus padding), rebuilt every step. Nodes sit at `x_i = i·dx` with global
//! integer indices, so a node keeps its position from step to step whatever the box.
//!
//! Memory order: axis 0 is the slowest index, so a slab of axis-0 rows is one contiguous
//! slice. The particle-to-grid scatter writes slabs of rows in two colours (`transfer.rs`).

use crate::parallel::NODES_PER_TASK;
use nalgebra::SVector;
use rayon::prelude::*;

/// Rows of axis 0 per scatter slab. Must be ≥ 2 (a stencil spans 3 rows).
pub const SLAB_ROWS: usize = 4;

/// Padding (nodes) beyond the 3-node stencils of the extreme points.
const PAD: i64 = 1;

/// One grid node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node<const D: usize> {
    pub mass: f64,
    /// Σ N m v (then reused for the MUSL remap).
    pub momentum: SVector<f64, D>,
    /// Internal + external force.
    pub force: SVector<f64, D>,
    /// Velocity at the start of the step, p/m.
    pub velocity_old: SVector<f64, D>,
    /// Velocity at the end of the step (after forces, damping and contact).
    pub velocity: SVector<f64, D>,
}

impl<const D: usize> Default for Node<D> {
    fn default() -> Self {
        Self {
            mass: 0.0,
            momentum: SVector::zeros(),
            force: SVector::zeros(),
            velocity_old: SVector::zeros(),
            velocity: SVector::zeros(),
        }
    }
}

/// Where the nodes are: origin index, counts and strides (copyable, so a scatter can index
/// node slices while the node array is borrowed mutably).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout<const D: usize> {
    pub dx: f64,
    /// Global index of the first node along each axis.
    pub lo: [i64; D],
    /// Nodes along each axis.
    pub n: [usize; D],
    /// Linear-index stride of each axis (axis 0 slowest).
    pub stride: [usize; D],
}

impl<const D: usize> Layout<D> {
    /// Position of the node with linear index `k`.
    #[inline]
    pub fn node_position(&self, k: usize) -> SVector<f64, D> {
        let mut x = SVector::zeros();
        let mut r = k;
        for a in 0..D {
            let i = r / self.stride[a];
            r %= self.stride[a];
            x[a] = (self.lo[a] + i as i64) as f64 * self.dx;
        }
        x
    }
}

#[derive(Clone, Debug)]
pub struct Grid<const D: usize> {
    pub layout: Layout<D>,
    pub nodes: Vec<Node<D>>,
}

impl<const D: usize> Grid<D> {
    pub fn new(dx: f64) -> Self {
        Self {
            layout: Layout {
                dx,
                lo: [0; D],
                n: [0; D],
                stride: [0; D],
            },
            nodes: Vec::new(),
        }
    }

    /// Resize to cover points in `[min, max]` (every 3-node stencil inside) and zero all nodes.
    pub fn cover(&mut self, min: &SVector<f64, D>, max: &SVector<f64, D>) {
        let l = &mut self.layout;
        for a in 0..D {
            let lo = (min[a] / l.dx - 0.5).floor() as i64 - PAD;
            let hi = (max[a] / l.dx - 0.5).floor() as i64 + 2 + PAD;
            l.lo[a] = lo;
            l.n[a] = (hi - lo + 1) as usize;
        }
        let mut s = 1;
        for a in (0..D).rev() {
            l.stride[a] = s;
            s *= l.n[a];
        }
        self.nodes.clear();
        self.nodes.resize(s, Node::default());
    }

    /// Apply `f` to every node that holds mass, in parallel pieces of at least
    /// [`NODES_PER_TASK`] nodes (each node on its own, so the split never changes a result).
    pub fn for_each_node_with_mass(&mut self, f: impl Fn(&mut Node<D>) + Sync + Send) {
        self.nodes
            .par_iter_mut()
            .with_min_len(NODES_PER_TASK)
            .for_each(|n| {
                if n.mass > 0.0 {
                    f(n);
                }
            });
    }

    /// Number of nodes that received mass (the active grid).
    pub fn active_nodes(&self) -> usize {
        self.nodes.iter().filter(|n| n.mass > 0.0).count()
    }

    pub fn heap_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node<D>>()
    }
}
