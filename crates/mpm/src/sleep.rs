//! Sleeping material points (`numerics.sleep`, default off; the rule and its bounds are
//! `landslide_core::sleep`). The MPM side of the rule:
//!
//! * **Neighbourhood** = the points sharing a grid node of the point's stencil (a node where
//!   both have a non-zero weight). After a step
//!   ([`Stage::Sleep`](crate::Stage::Sleep)) every node of a non-slow point's stencil is
//!   marked; a point is *calm* when it is slow and no node of its stencil is marked; its
//!   clock ticks (`SleepBounds::tick`). A point whose clock reaches the hold time has its
//!   velocity (and APIC affine matrix) set to zero: it is asleep.
//! * **A sleeping point** skips G2P (its position, velocity, F = J, affine stay), the
//!   constitutive update (stress, volume, density, pressure, law state stay; in the
//!   volumetric smoothing it counts with ΔJ = 1 and its own pressure), the remap (it would
//!   add zero momentum), the move and the projection.
//! * **Which points scatter** (`Stage::Stencils`): the nodes of the awake points' stencils
//!   are *live*; a sleeping point scatters its mass, its (zero) momentum and its stress and
//!   gravity forces in P2G when one of its nodes is live, so every live node holds exactly
//!   the mass, momentum and force it would hold without sleeping and the awake points feel
//!   the deposit as before. A sleeping point with no live node scatters nothing: the nodes
//!   only sleepers touch carry no mass (or the partial mass of a border sleeper), are read by
//!   no awake point (an awake point's nodes are live by definition) and by no sleeper (a
//!   sleeper gathers nothing), so what they would compute is never used: that is the saving.
//!   Their cost is then the mass test of the dense node passes, and a deep deposit costs no
//!   scatter, gather or return map.
//! * **Waking**: a fast point reaching a sleeper's nodes marks them, the sleeper's clock is
//!   reset to 0 and it takes part again from the next step (with zero velocity, its stress
//!   as it was).
//!
//! Not offered with saturated soil (the pore pressure of a resting skeleton still
//! consolidates) nor with a periodic direction (a ghost node and its image would have to be
//! marked together): `Mpm::new` refuses them with the path.

use crate::solver::Mpm;
use crate::transfer::Stencil;
use landslide_core::sleep::SleepBounds;
use nalgebra::SVector;
use rayon::prelude::*;

use crate::grid::Layout;
use crate::parallel::POINTS_PER_HEAVY_TASK;

/// What the solver keeps for sleeping (None when `numerics.sleep` is off).
#[derive(Clone, Debug)]
pub(crate) struct Sleep {
    pub bounds: SleepBounds,
    /// Simulated time at the end of the last step (s): the rule starts at `rest.min_time_s`.
    pub time: f64,
    /// Per point: asleep during this step (from the clock at the start of the step).
    pub asleep: Vec<bool>,
    /// Whether any point is asleep this step.
    pub any: bool,
    /// Per node of this step's box: marked (touched by an awake point in `Stencils`, by a
    /// non-slow point in `Sleep`); scratch.
    marks: Vec<bool>,
    /// Most points asleep at once so far, and after the last step.
    pub most_asleep: usize,
    pub last_asleep: usize,
}

impl Sleep {
    pub fn new(bounds: SleepBounds) -> Self {
        Self {
            bounds,
            time: 0.0,
            asleep: Vec::new(),
            any: false,
            marks: Vec::new(),
            most_asleep: 0,
            last_asleep: 0,
        }
    }

    pub fn heap_bytes(&self) -> usize {
        self.asleep.capacity() + self.marks.capacity()
    }

    /// Mark the nodes of the stencils of the points `p` with `pick(p)`.
    fn mark<const D: usize>(
        &mut self,
        stencils: &[Stencil<D>],
        layout: &Layout<D>,
        pick: impl Fn(usize) -> bool,
    ) {
        self.marks.clear();
        self.marks.resize(nodes_of(layout), false);
        for (p, s) in stencils.iter().enumerate() {
            if pick(p) {
                for_each_node(s, layout, |k| self.marks[k] = true);
            }
        }
    }

    /// Whether a node of stencil `s` is marked.
    fn touches_mark<const D: usize>(&self, s: &Stencil<D>, layout: &Layout<D>) -> bool {
        let mut any = false;
        for_each_node(s, layout, |k| any |= self.marks[k]);
        any
    }
}

fn nodes_of<const D: usize>(layout: &Layout<D>) -> usize {
    layout.n.iter().product()
}

/// `f(k)` for the linear index of each node of stencil `s` with a non-zero weight (the nodes
/// the point actually shares: GIMP's support is narrower than its three nodes, and a node
/// outside it neither gives nor takes anything from the point).
#[inline]
fn for_each_node<const D: usize>(s: &Stencil<D>, layout: &Layout<D>, mut f: impl FnMut(usize)) {
    // N_i = Π_a w_a(i_a): non-zero exactly where every axis weight is, so the nodes are the
    // product of each axis' nodes of non-zero weight (no weight product needed).
    let mut len = [0usize; D];
    let mut origin = 0usize;
    for a in 0..D {
        let ax = &s.axes[a];
        let first = ax.w.iter().position(|&w| w > 0.0).unwrap_or(3);
        let last = ax.w.iter().rposition(|&w| w > 0.0).map_or(0, |l| l + 1);
        if first >= last {
            return;
        }
        len[a] = last - first;
        origin += ((ax.base - layout.lo[a]) as usize + first) * layout.stride[a];
    }
    let mut o = [0usize; D];
    loop {
        let mut k = origin;
        for a in 0..D {
            k += o[a] * layout.stride[a];
        }
        f(k);
        // Odometer over the axes, the last fastest.
        let mut a = D;
        loop {
            if a == 0 {
                return;
            }
            a -= 1;
            o[a] += 1;
            if o[a] < len[a] {
                break;
            }
            o[a] = 0;
        }
    }
}

impl<const D: usize> Mpm<D> {
    /// In `Stencils`, before the stencils: the points that slept through the last step, so
    /// have not moved since their stencil (a function of the position only) was built, when
    /// the store was not reordered since (`reordered`). None when every stencil is rebuilt.
    pub(crate) fn points_keeping_stencils(&self, reordered: bool) -> Option<Vec<bool>> {
        let sleep = self.sleep.as_ref().filter(|s| s.any)?;
        if reordered || self.stencils.len() != self.store.len() {
            return None;
        }
        Some(sleep.asleep.clone())
    }

    /// In `Stencils`, after the stencils: which points are asleep this step, and which of
    /// them scatter (those with a node an awake point shares). Returns the points to scatter,
    /// or None when every point scatters (nobody asleep, or sleeping off).
    pub(crate) fn sleeping_scatter(&mut self) -> Option<Vec<bool>> {
        let sleep = self.sleep.as_mut()?;
        let clocks = self.store.sleep_clock.as_deref().expect("allocated in new");
        let bounds = sleep.bounds;
        sleep.asleep.clear();
        sleep
            .asleep
            .extend(clocks.iter().map(|&c| bounds.asleep(c)));
        sleep.any = sleep.asleep.iter().any(|&a| a);
        if !sleep.any {
            return None;
        }
        if sleep.asleep.iter().all(|&a| a) {
            // Nobody awake: no node is read, nobody scatters.
            return Some(vec![false; sleep.asleep.len()]);
        }
        let layout = self.grid.layout;
        let asleep = std::mem::take(&mut sleep.asleep);
        sleep.mark(&self.stencils, &layout, |p| !asleep[p]);
        let scatters = self
            .stencils
            .iter()
            .zip(&asleep)
            .map(|(s, &a)| !a || sleep.touches_mark(s, &layout))
            .collect();
        sleep.asleep = asleep;
        Some(scatters)
    }

    /// The sleep stage, last of a step: advance the simulated time, tick every point's clock
    /// (calm: slow with no non-slow point on a node of its stencil) and put to sleep those
    /// whose clock reached the hold time (velocity and affine matrix zero).
    #[inline(never)]
    pub(crate) fn tick_sleep(&mut self, dt: f64) {
        let Some(sleep) = self.sleep.as_mut() else {
            return;
        };
        sleep.time += dt;
        let (bounds, t) = (sleep.bounds, sleep.time);
        let layout = self.grid.layout;
        let st = &mut self.store;
        let clocks = st.sleep_clock.as_mut().expect("allocated in new");
        if t < bounds.min_time_s {
            // Nothing counts yet (`SleepBounds::tick`): no neighbourhood to look at.
            clocks.iter_mut().for_each(|c| *c = 0.0);
            return;
        }
        let slow: Vec<bool> = st
            .velocity
            .iter()
            .map(|v| bounds.slow_sq(v.norm_squared()))
            .collect();
        // Everyone slow: no node is marked, so no neighbourhood to look at.
        let any_fast = slow.iter().any(|&s| !s);
        if any_fast {
            sleep.mark(&self.stencils, &layout, |p| !slow[p]);
        }
        let sleep = &*sleep;
        let stencils = &self.stencils;
        let clocks = st.sleep_clock.as_mut().expect("allocated in new");
        let fell_asleep: Vec<usize> = clocks
            .par_iter_mut()
            .with_min_len(POINTS_PER_HEAVY_TASK)
            .enumerate()
            .filter_map(|(p, c)| {
                let calm = slow[p] && !(any_fast && sleep.touches_mark(&stencils[p], &layout));
                let was = sleep.asleep.get(p).copied().unwrap_or(false);
                *c = bounds.tick(*c, calm, dt, t);
                (bounds.asleep(*c) && !was).then_some(p)
            })
            .collect();
        for &p in &fell_asleep {
            st.velocity[p] = SVector::zeros();
            if let Some(c) = st.affine.as_mut() {
                c[p] = nalgebra::SMatrix::zeros();
            }
        }
        let clocks = st.sleep_clock.as_deref().expect("allocated in new");
        let n = bounds.count(clocks);
        let sleep = self.sleep.as_mut().expect("checked above");
        sleep.last_asleep = n;
        sleep.most_asleep = sleep.most_asleep.max(n);
    }

    /// The report's facts of sleeping (on only; off, the plan's skipped list says so): the
    /// bounds, the most points asleep at once and the number asleep after the last step.
    pub(crate) fn sleep_facts(&self, facts: &mut serde_json::Map<String, serde_json::Value>) {
        if let Some(s) = &self.sleep {
            facts.insert(
                "sleep".into(),
                serde_json::json!({
                    "enabled": true,
                    "speed_m_s": s.bounds.speed_m_s,
                    "hold_time_s": s.bounds.hold_time_s,
                    "min_time_s": s.bounds.min_time_s,
                    "most_asleep": s.most_asleep,
                    "last_asleep": s.last_asleep,
                }),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use crate::shape::Shape1;

    /// The nodes [`for_each_node`] visits are exactly those of the stencil with N > 0, in the
    /// same order (reference: `Stencil::for_each`, the scatter's own visitor), for GIMP (whose
    /// support leaves some of the three nodes at zero weight), the linear hat and the
    /// quadratic B-spline, in 2D and 3D.
    fn nodes_agree<const D: usize>() {
        let dx = 0.1;
        let mut grid = Grid::<D>::new(dx);
        grid.cover(&SVector::repeat(-0.33), &SVector::repeat(0.71));
        for shape in [
            Shape1::Gimp { l: 0.25 },
            Shape1::Linear,
            Shape1::QuadraticBspline,
        ] {
            for t in 0..60 {
                let x =
                    SVector::<f64, D>::from_fn(|a, _| -0.3 + (0.0173 * (t * (a + 2)) as f64) % 1.0);
                let st = Stencil::new(shape, &x, 1.0 / dx);
                let mut reference = Vec::new();
                st.for_each(&grid.layout, 0, 1.0, &SVector::zeros(), |k, w, _, _| {
                    if w > 0.0 {
                        reference.push(k)
                    }
                });
                let mut visited = Vec::new();
                for_each_node(&st, &grid.layout, |k| visited.push(k));
                assert_eq!(visited, reference, "{shape:?}, D = {D}, point {t}");
            }
        }
    }

    #[test]
    fn the_marked_nodes_are_the_nodes_of_non_zero_weight() {
        nodes_agree::<2>();
        nodes_agree::<3>();
    }
}
