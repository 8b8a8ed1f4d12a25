//! Particle ↔ grid transfers over cached stencils.
//!
//! * Stencil: per point and axis the base node and the three 1D weights and derivatives,
//!   computed once per step from the positions at the start of the step.
//! * Scatter (P2G) is deterministic without float atomics: points are bucketed (stable
//!   counting sort) into slabs of [`SLAB_ROWS`] axis-0 rows; a slab's stencils touch only its
//!   own rows and the next two, so all even slabs are scattered in parallel into disjoint
//!   slices of the node array, then all odd slabs. Every node therefore sums its
//!   contributions in the same order (even slab, then odd slab, each in point order)
//!   whatever the thread count.
//! * Gathers (G2P) are parallel over points and read the grid only.

use crate::grid::{Grid, Layout, Node, SLAB_ROWS};
use crate::parallel::POINTS_PER_HEAVY_TASK;
use crate::shape::{Axis, Shape1};
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

/// Cached weights of one material point.
#[derive(Clone, Copy, Debug)]
pub struct Stencil<const D: usize> {
    pub axes: [Axis; D],
}

impl<const D: usize> Default for Stencil<D> {
    fn default() -> Self {
        Self {
            axes: [Axis::default(); D],
        }
    }
}

/// Number of nodes in a stencil, 3^D.
pub const fn stencil_len(d: usize) -> usize {
    let mut n = 1;
    let mut k = 0;
    while k < d {
        n *= 3;
        k += 1;
    }
    n
}

/// The loops of the `Stencil::for_each*` visitors: `$row` (given the linear index `$start` of
/// a run of three last-axis nodes) is evaluated once per run, then `$body` once per node
/// with the run, its start, the last-axis offset `j ∈ 0..3`, N, ∇N and `x_i − x_p` (grid
/// units). Node order: axis 0 slowest, the last axis fastest. A macro, not a function taking
/// closures, because a closure cannot hand out borrows of a slice it captures (`$row`).
macro_rules! stencil_rows {
    ($st:expr, $grid:expr, $row_offset:expr, $inv_dx:expr, $xi:expr,
     |$start:ident| $row:expr, |$r:ident, $s:ident, $j:ident, $w:ident, $g:ident, $d:ident| $body:expr) => {{
        let (st, grid, inv_dx, xi) = ($st, $grid, $inv_dx, $xi);
        let mut origin = 0usize;
        let mut d0 = [0.0; D];
        for a in 0..D {
            origin += (st.axes[a].base - grid.lo[a]) as usize * grid.stride[a];
            d0[a] = st.axes[a].base as f64 - xi[a];
        }
        origin -= $row_offset * grid.stride[0];
        let ax = &st.axes;
        // The last axis is contiguous (see `Grid::cover`), which the runs of three rely on.
        debug_assert_eq!(grid.stride[D - 1], 1);
        // Explicit loops for the dimensions a scene can have (D is a constant, so only one arm
        // is compiled per instance).
        match D {
            2 => {
                let s0 = grid.stride[0];
                for i in 0..3 {
                    let (w0, g0) = (ax[0].w[i], ax[0].dw[i] * inv_dx);
                    let $start = origin + i * s0;
                    #[allow(unused_variables)]
                    let $r = $row;
                    for j in 0..3 {
                        let (w1, g1) = (ax[1].w[j], ax[1].dw[j] * inv_dx);
                        let mut g = SVector::<f64, D>::zeros();
                        g[0] = g0 * w1;
                        g[1] = w0 * g1;
                        let mut d = SVector::<f64, D>::zeros();
                        d[0] = d0[0] + i as f64;
                        d[1] = d0[1] + j as f64;
                        #[allow(unused_variables)]
                        let ($s, $j, $w, $g, $d) = ($start, j, w0 * w1, g, d);
                        $body;
                    }
                }
            }
            3 => {
                let (s0, s1) = (grid.stride[0], grid.stride[1]);
                for i in 0..3 {
                    let (w0, g0) = (ax[0].w[i], ax[0].dw[i] * inv_dx);
                    for j in 0..3 {
                        let (w1, g1) = (ax[1].w[j], ax[1].dw[j] * inv_dx);
                        let w01 = w0 * w1;
                        let $start = origin + i * s0 + j * s1;
                        #[allow(unused_variables)]
                        let $r = $row;
                        for k in 0..3 {
                            let (w2, g2) = (ax[2].w[k], ax[2].dw[k] * inv_dx);
                            let mut g = SVector::<f64, D>::zeros();
                            g[0] = g0 * w1 * w2;
                            g[1] = w0 * g1 * w2;
                            g[2] = w01 * g2;
                            let mut d = SVector::<f64, D>::zeros();
                            d[0] = d0[0] + i as f64;
                            d[1] = d0[1] + j as f64;
                            d[2] = d0[2] + k as f64;
                            #[allow(unused_variables)]
                            let ($s, $j, $w, $g, $d) = ($start, k, w01 * w2, g, d);
                            $body;
                        }
                    }
                }
            }
            _ => {
                // D = 1 (and any other): runs of three along the only / last axis as well.
                for run in 0..stencil_len(D) / 3 {
                    let mut r = run;
                    let mut base = origin;
                    let mut o = [0usize; D];
                    for a in (0..D - 1).rev() {
                        o[a] = r % 3;
                        r /= 3;
                        base += o[a] * grid.stride[a];
                    }
                    let $start = base;
                    #[allow(unused_variables)]
                    let $r = $row;
                    for j in 0..3 {
                        o[D - 1] = j;
                        let mut w = 1.0;
                        for a in 0..D {
                            w *= ax[a].w[o[a]];
                        }
                        let mut g = SVector::<f64, D>::zeros();
                        let mut d = SVector::<f64, D>::zeros();
                        for a in 0..D {
                            let mut ga = ax[a].dw[o[a]] * inv_dx;
                            for b in 0..D {
                                if b != a {
                                    ga *= ax[b].w[o[b]];
                                }
                            }
                            g[a] = ga;
                            d[a] = d0[a] + o[a] as f64;
                        }
                        #[allow(unused_variables)]
                        let ($s, $j, $w, $g, $d) = ($start, j, w, g, d);
                        $body;
                    }
                }
            }
        }
    }};
}

impl<const D: usize> Stencil<D> {
    #[inline]
    pub fn new(shape: Shape1, x: &SVector<f64, D>, inv_dx: f64) -> Self {
        let mut s = Self::default();
        for a in 0..D {
            s.axes[a] = shape.eval(x[a] * inv_dx);
        }
        s
    }

    /// Call `f(local node index, N, ∇N, offset x_i − x_p in grid units)` for the 3^D nodes.
    /// `origin` is the linear index of the stencil's first node relative to the slice
    /// the caller indexes; `xi` is the point's position in grid units.
    #[inline(always)]
    pub fn for_each(
        &self,
        grid: &Layout<D>,
        row_offset: usize,
        inv_dx: f64,
        xi: &SVector<f64, D>,
        mut f: impl FnMut(usize, f64, SVector<f64, D>, SVector<f64, D>),
    ) {
        stencil_rows!(
            self,
            grid,
            row_offset,
            inv_dx,
            xi,
            |start| (),
            |_row, start, j, w, g, d| f(start + j, w, g, d)
        );
    }

    /// [`Self::for_each`] handing out the nodes of `nodes` (the slice the indices refer to)
    /// mutably. Why: the last axis has stride 1, so the stencil is 3^(D−1) runs of three
    /// consecutive nodes; slicing each run once leaves one bounds check per three nodes
    /// instead of one per node in the scatters (same values, same order).
    #[inline(always)]
    pub fn for_each_mut(
        &self,
        nodes: &mut [Node<D>],
        grid: &Layout<D>,
        row_offset: usize,
        inv_dx: f64,
        xi: &SVector<f64, D>,
        mut f: impl FnMut(&mut Node<D>, f64, SVector<f64, D>, SVector<f64, D>),
    ) {
        stencil_rows!(
            self,
            grid,
            row_offset,
            inv_dx,
            xi,
            |start| &mut nodes[start..start + 3],
            |row, _start, j, w, g, d| f(&mut row[j], w, g, d)
        );
    }

    /// [`Self::for_each_mut`] for reading (the gathers).
    #[inline(always)]
    pub fn for_each_ref(
        &self,
        nodes: &[Node<D>],
        grid: &Layout<D>,
        inv_dx: f64,
        xi: &SVector<f64, D>,
        mut f: impl FnMut(&Node<D>, f64, SVector<f64, D>, SVector<f64, D>),
    ) {
        stencil_rows!(
            self,
            grid,
            0,
            inv_dx,
            xi,
            |start| &nodes[start..start + 3],
            |row, _start, j, w, g, d| f(&row[j], w, g, d)
        );
    }
    /// [`Self::for_each_mut`] over two node arrays of the same layout at once (the two-phase
    /// scatter: solid nodes and water nodes), so the stencil is walked once for both fields.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn for_each_mut2<W>(
        &self,
        nodes: &mut [Node<D>],
        water: &mut [W],
        grid: &Layout<D>,
        row_offset: usize,
        inv_dx: f64,
        xi: &SVector<f64, D>,
        mut f: impl FnMut(&mut Node<D>, &mut W, f64, SVector<f64, D>, SVector<f64, D>),
    ) {
        stencil_rows!(
            self,
            grid,
            row_offset,
            inv_dx,
            xi,
            |start| (&mut nodes[start..start + 3], &mut water[start..start + 3]),
            |row, _start, j, w, g, d| f(&mut row.0[j], &mut row.1[j], w, g, d)
        );
    }

    /// [`Self::for_each_ref`] over two node arrays of the same layout at once (the two-phase
    /// gathers).
    #[inline(always)]
    pub fn for_each_ref2<W>(
        &self,
        nodes: &[Node<D>],
        water: &[W],
        grid: &Layout<D>,
        inv_dx: f64,
        xi: &SVector<f64, D>,
        mut f: impl FnMut(&Node<D>, &W, f64, SVector<f64, D>, SVector<f64, D>),
    ) {
        stencil_rows!(
            self,
            grid,
            0,
            inv_dx,
            xi,
            |start| (&nodes[start..start + 3], &water[start..start + 3]),
            |row, _start, j, w, g, d| f(&row.0[j], &row.1[j], w, g, d)
        );
    }

    /// [`Self::for_each_ref`] over any node array of the grid's layout (the water nodes).
    #[inline(always)]
    pub fn for_each_in<W>(
        &self,
        nodes: &[W],
        grid: &Layout<D>,
        inv_dx: f64,
        xi: &SVector<f64, D>,
        mut f: impl FnMut(&W, f64, SVector<f64, D>, SVector<f64, D>),
    ) {
        stencil_rows!(
            self,
            grid,
            0,
            inv_dx,
            xi,
            |start| &nodes[start..start + 3],
            |row, _start, j, w, g, d| f(&row[j], w, g, d)
        );
    }
}

/// Points bucketed by axis-0 slab for the coloured scatter.
#[derive(Clone, Debug, Default)]
pub struct Slabs {
    /// Point indices ordered by slab (stable: point order inside a slab).
    pub order: Vec<u32>,
    /// `order[start[s]..start[s+1]]` are the points of slab `s`.
    pub start: Vec<usize>,
}

impl Slabs {
    pub fn build<const D: usize>(&mut self, stencils: &[Stencil<D>], grid: &Layout<D>) {
        self.build_of(stencils, grid, None);
    }

    /// [`Self::build`] of the points `p` with `keep[p]` only (all when `keep` is None): the
    /// scatters then visit only those (sleeping points that share no node with an awake one
    /// scatter nothing, `crate::sleep`). Same order among the kept points.
    pub fn build_of<const D: usize>(
        &mut self,
        stencils: &[Stencil<D>],
        grid: &Layout<D>,
        keep: Option<&[bool]>,
    ) {
        let nslab = grid.n[0].div_ceil(SLAB_ROWS);
        let slab_of = |s: &Stencil<D>| (s.axes[0].base - grid.lo[0]) as usize / SLAB_ROWS;
        let kept = |p: usize| keep.is_none_or(|k| k[p]);
        self.start.clear();
        self.start.resize(nslab + 1, 0);
        for (p, s) in stencils.iter().enumerate() {
            if kept(p) {
                self.start[slab_of(s) + 1] += 1;
            }
        }
        for k in 0..nslab {
            self.start[k + 1] += self.start[k];
        }
        let mut fill = self.start.clone();
        self.order.clear();
        self.order.resize(self.start[nslab], 0);
        for (p, s) in stencils.iter().enumerate() {
            if kept(p) {
                let b = slab_of(s);
                self.order[fill[b]] = p as u32;
                fill[b] += 1;
            }
        }
    }
}

/// Slabs a thread scatters in one piece: all of them (no hand-off) when the scene has fewer
/// points than [`POINTS_PER_HEAVY_TASK`], else one (the slabs hold very different numbers of points).
fn slabs_per_task(slabs: &Slabs) -> usize {
    if slabs.order.len() < POINTS_PER_HEAVY_TASK {
        usize::MAX
    } else {
        1
    }
}

/// Coloured deterministic scatter: `f(point, chunk, row_offset)` adds point `point`'s
/// contributions into `chunk`, which starts at axis-0 row `row_offset`.
pub fn scatter<const D: usize, F>(grid: &mut Grid<D>, slabs: &Slabs, f: F)
where
    F: Fn(usize, &mut [Node<D>], usize) + Sync,
{
    let row = grid.layout.stride[0];
    let span = 2 * SLAB_ROWS * row;
    for colour in 0..2 {
        let skip = colour * SLAB_ROWS * row;
        if skip >= grid.nodes.len() {
            continue;
        }
        grid.nodes[skip..]
            .par_chunks_mut(span)
            .with_min_len(slabs_per_task(slabs))
            .enumerate()
            .for_each(|(j, chunk)| {
                let slab = 2 * j + colour;
                if slab + 1 >= slabs.start.len() {
                    return;
                }
                let row_offset = slab * SLAB_ROWS;
                for &p in &slabs.order[slabs.start[slab]..slabs.start[slab + 1]] {
                    f(p as usize, chunk, row_offset);
                }
            });
    }
}

/// [`scatter`] into two node arrays of the same layout (solid and water nodes of the
/// two-phase grid): `f(point, solid chunk, water chunk, row_offset)`, the chunks covering the
/// same rows of both arrays. Same colouring, same order, so as deterministic as [`scatter`].
pub fn scatter2<const D: usize, W, F>(grid: &mut Grid<D>, water: &mut [W], slabs: &Slabs, f: F)
where
    W: Send,
    F: Fn(usize, &mut [Node<D>], &mut [W], usize) + Sync,
{
    let row = grid.layout.stride[0];
    let span = 2 * SLAB_ROWS * row;
    debug_assert_eq!(water.len(), grid.nodes.len());
    for colour in 0..2 {
        let skip = colour * SLAB_ROWS * row;
        if skip >= grid.nodes.len() {
            continue;
        }
        grid.nodes[skip..]
            .par_chunks_mut(span)
            .with_min_len(slabs_per_task(slabs))
            .zip(water[skip..].par_chunks_mut(span))
            .enumerate()
            .for_each(|(j, (chunk, wchunk))| {
                let slab = 2 * j + colour;
                if slab + 1 >= slabs.start.len() {
                    return;
                }
                let row_offset = slab * SLAB_ROWS;
                for &p in &slabs.order[slabs.start[slab]..slabs.start[slab + 1]] {
                    f(p as usize, chunk, wchunk, row_offset);
                }
            });
    }
}

/// `Σ_i v_i ⊗ ∇N_i` (the velocity gradient L_ab = Σ v_a ∂N/∂x_b) from the given node velocity.
#[inline]
pub fn gradient<const D: usize>(
    st: &Stencil<D>,
    grid: &Grid<D>,
    inv_dx: f64,
    xi: &SVector<f64, D>,
    vel: impl Fn(&Node<D>) -> SVector<f64, D>,
) -> SMatrix<f64, D, D> {
    let mut l = SMatrix::<f64, D, D>::zeros();
    st.for_each_ref(&grid.nodes, &grid.layout, inv_dx, xi, |node, _w, g, _d| {
        l += vel(node) * g.transpose();
    });
    l
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The node-handing visitors visit the same nodes in the same order with the same N, ∇N
    /// and offsets as the index visitor (reference: [`Stencil::for_each`], exact equality), in
    /// 1D, 2D and 3D, including a non-zero scatter row offset.
    fn visitors_agree<const D: usize>() {
        let dx = 0.1;
        let inv = 1.0 / dx;
        let mut grid = Grid::<D>::new(dx);
        grid.cover(&SVector::repeat(-0.33), &SVector::repeat(0.71));
        // Tag each node with its linear index so a visited node can be identified.
        for (k, n) in grid.nodes.iter_mut().enumerate() {
            n.mass = k as f64;
        }
        let shape = Shape1::Gimp { l: 0.25 };
        for t in 0..50 {
            let x = SVector::<f64, D>::from_fn(|a, _| -0.3 + 0.0197 * (t * (a + 1)) as f64 % 1.0);
            let st = Stencil::new(shape, &x, inv);
            let xi = x * inv;
            let row_offset = (st.axes[0].base - grid.layout.lo[0]) as usize;
            let shift = row_offset * grid.layout.stride[0];
            let mut by_index = Vec::new();
            st.for_each(&grid.layout, row_offset, inv, &xi, |k, w, g, d| {
                by_index.push((k + shift, w, g, d))
            });
            assert_eq!(by_index.len(), stencil_len(D));
            let mut by_ref = Vec::new();
            st.for_each_ref(&grid.nodes, &grid.layout, inv, &xi, |n, w, g, d| {
                by_ref.push((n.mass as usize, w, g, d))
            });
            let mut by_mut = Vec::new();
            let tail = &mut grid.nodes[shift..];
            st.for_each_mut(tail, &grid.layout, row_offset, inv, &xi, |n, w, g, d| {
                by_mut.push((n.mass as usize, w, g, d))
            });
            assert_eq!(by_index, by_ref, "D = {D}, point {t}");
            assert_eq!(by_index, by_mut, "D = {D}, point {t}");
        }
    }

    #[test]
    fn node_visitors_match_index_visitor() {
        visitors_agree::<1>();
        visitors_agree::<2>();
        visitors_agree::<3>();
    }
}
