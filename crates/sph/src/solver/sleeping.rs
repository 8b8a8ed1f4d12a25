//! The `Sleep` stage (`numerics.sleep`, default off; the rule is core's `landslide_core::sleep`):
//! particles that stayed slow with their whole neighbour list leave the per-step loops, as the
//! idle walls do (`Neighbours::idle_now`), and wake when a fast particle is in their list.
//!
//! A sleeping particle keeps its position, density, pressure, stress and law state, and has
//! zero velocity; its pass inputs (`Work`) are those of the `Pressure` stage that ran over every
//! particle when it fell asleep, so its neighbours see it as a particle at rest. It is skipped
//! by the `Pressure` stage, the pass, both integrator stages and the constitutive update
//! (`frozen`), and its stress is not smoothed. Its derivatives are zero, so it raises no
//! time-step bound.
//!
//! When: the clocks tick after every step; a particle whose clock has reached the hold time
//! falls asleep at the next neighbour-list build or sleep check (every `CHECK_STEPS` steps),
//! the steps whose `Pressure` stage runs over every particle (`Neighbours::fresh`): that stage
//! gives it, with v = 0, the inputs it keeps while asleep. Waking is immediate: a sleeping
//! particle with a neighbour faster than the bound is back in the loops from the next step
//! (its inputs are recomputed there). Symplectic integrator only: Verlet's density update
//! reads the previous step's value of every particle (refused at set-up). Not with saturated
//! soil: a sleeper's inputs would keep a pore pressure the water around it changes (refused,
//! as by MPM).

use super::Sph;
use crate::pass::Deriv;
use crate::runs::busy_runs;
use landslide_core::sleep::SleepBounds;
use landslide_core::Phase;
use nalgebra::SMatrix;
use rayon::prelude::*;

/// Steps between two sleep checks without a list build. Each check runs one `Pressure` stage
/// over every particle, idle walls included (in the 3D terrain scenes ≈ 9× a normal one: at 20
/// steps that stage cost twice as much, measured on aso-lab-3d); at 200 it adds ≈ 5 % of one
/// stage a step, and a ready particle waits at most 200 steps (0.46 s in aso-lab-3d, against
/// its 1 s hold time) to fall asleep.
pub(super) const CHECK_STEPS: usize = 200;

/// The sleeping state of a run.
#[derive(Clone, Debug)]
pub(super) struct Sleeping {
    pub bounds: SleepBounds,
    /// Simulated time (s): the clocks do not run before `bounds.min_time_s`.
    pub t: f64,
    /// Particles asleep now (indexed like the store).
    pub asleep: Vec<bool>,
    /// Walls or asleep: the mask the constitutive update skips.
    pub frozen: Vec<bool>,
    /// Most particles asleep at once, and now.
    pub most: usize,
    pub now: usize,
    /// A clock reached the hold time since the last check: put them to sleep at the next.
    pub due: bool,
}

impl Sleeping {
    pub fn new(bounds: SleepBounds) -> Self {
        Self {
            bounds,
            t: 0.0,
            asleep: Vec::new(),
            frozen: Vec::new(),
            most: 0,
            now: 0,
            due: false,
        }
    }

    /// `summary.json`: `method_report.facts.sleeping`.
    pub fn facts(&self) -> serde_json::Value {
        serde_json::json!({
            "speed_m_s": self.bounds.speed_m_s,
            "hold_time_s": self.bounds.hold_time_s,
            "min_time_s": self.bounds.min_time_s,
            "most_asleep": self.most,
            "asleep_at_end": self.now,
        })
    }
}

impl<const D: usize> Sph<D> {
    /// After a step of `dt`: tick every moving particle's clock, wake the sleepers a fast
    /// neighbour reached, and note whether any clock reached the hold time.
    pub(super) fn sleep_stage(&mut self, dt: f64) {
        let Some(sl) = self.sleep.as_mut() else {
            return;
        };
        sl.t += dt;
        let st = &mut self.store;
        let Some(clock) = st.sleep_clock.as_mut() else {
            return;
        };
        let b = sl.bounds;
        let (phase, velocity) = (&st.phase, &st.velocity);
        // Slow: moving particles below the bound (the asleep have v = 0); walls never count.
        let slow: Vec<bool> = velocity
            .par_iter()
            .zip(phase.par_iter())
            .with_min_len(4096)
            .map(|(v, &p)| p == Phase::Boundary || b.slow_sq(v.norm_squared()))
            .collect();
        let list = &self.lists.list;
        let t = sl.t;
        let asleep = &sl.asleep;
        // Per moving particle: calm (slow with its whole list), the new clock, and whether it
        // wakes now (asleep with a fast neighbour).
        let (woke, ready) = clock
            .par_iter_mut()
            .enumerate()
            .with_min_len(1024)
            .map(|(i, c)| {
                if phase[i] == Phase::Boundary {
                    return (false, false);
                }
                let calm = slow[i] && list.of(i).iter().all(|&j| slow[j as usize]);
                *c = b.tick(*c, calm, dt, t);
                let wakes = asleep.get(i) == Some(&true) && !calm;
                (
                    wakes,
                    !asleep.get(i).copied().unwrap_or(false) && b.asleep(*c),
                )
            })
            .reduce(|| (false, false), |a, c| (a.0 || c.0, a.1 || c.1));
        sl.due |= ready;
        if woke {
            for (a, &c) in sl.asleep.iter_mut().zip(clock.iter()) {
                if *a && !b.asleep(c) {
                    *a = false;
                }
            }
            self.sleep_set_changed();
        }
        // A check without a list build every CHECK_STEPS steps: the next step's `Pressure`
        // stage runs over every particle (as after a build) and puts the ready ones to sleep.
        if self.sleep.as_ref().is_some_and(|s| s.due)
            && (self.steps + 1).is_multiple_of(CHECK_STEPS)
        {
            self.lists.fresh = true;
            self.fall_asleep();
        }
    }

    /// At a build or a check (before the `Pressure` stage that runs over every particle): the
    /// particles whose clock has reached the hold time fall asleep: v = 0, zero derivatives and
    /// velocity gradient; the loops skip them from now on.
    pub(super) fn fall_asleep(&mut self) {
        let Some(sl) = self.sleep.as_mut() else {
            return;
        };
        let st = &mut self.store;
        let Some(clock) = st.sleep_clock.as_ref() else {
            return;
        };
        let n = st.len();
        sl.asleep.resize(n, false);
        let b = sl.bounds;
        // Every sleeper (not only the new ones): after a reorder by cell the mask and the
        // derivatives were another particle's (the store's columns, the clock among them, are
        // permuted; `deriv` and `vgrad` are not).
        for i in 0..n {
            let now = st.phase[i] != Phase::Boundary && b.asleep(clock[i]);
            if now {
                st.velocity[i].fill(0.0);
                self.deriv[i] = Deriv::default();
                self.vgrad[i] = SMatrix::zeros();
            }
            sl.asleep[i] = now;
        }
        sl.due = false;
        self.sleep_set_changed();
    }

    /// The sleeping set changed: the idle mask and its runs (idle walls and sleepers), the
    /// frozen mask, the counts.
    pub(super) fn sleep_set_changed(&mut self) {
        let Some(sl) = self.sleep.as_mut() else {
            return;
        };
        let n = self.store.len();
        sl.asleep.resize(n, false);
        sl.now = sl.asleep.iter().filter(|&&a| a).count();
        sl.most = sl.most.max(sl.now);
        let lists = &mut self.lists;
        lists.idle.clear();
        if lists.idle_walls.is_empty() && sl.now == 0 {
            lists.runs.clear();
        } else {
            let walls = &lists.idle_walls;
            lists
                .idle
                .extend((0..n).map(|i| sl.asleep[i] || walls.get(i).copied().unwrap_or(false)));
            lists.runs = busy_runs(&lists.idle, n);
        }
        // The Adami stage walks `busy_walls` whenever something is idle: with sleepers but no
        // idle wall (active walls off, or a restored run before its next build) that is every
        // wall particle.
        if lists.idle_walls.is_empty() {
            lists.busy_walls.clear();
            if sl.now > 0 {
                let phase = &self.store.phase;
                lists.busy_walls.extend(
                    (0..n)
                        .filter(|&i| phase[i] == Phase::Boundary)
                        .map(|i| i as u32),
                );
            }
        }
        let phase = &self.store.phase;
        sl.frozen.clear();
        sl.frozen
            .extend((0..n).map(|i| sl.asleep[i] || phase[i] == Phase::Boundary));
    }

    /// Stress smoothing must leave the sleepers' stress as it is: their stresses before it.
    pub(super) fn sleepers_stress(&self) -> Vec<(usize, nalgebra::Matrix3<f64>)> {
        match (&self.sleep, self.store.stress.as_ref()) {
            (Some(sl), Some(s)) if sl.now > 0 => sl
                .asleep
                .iter()
                .enumerate()
                .filter(|(_, &a)| a)
                .map(|(i, _)| (i, s[i]))
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Particles asleep now (None with sleeping off).
    pub fn sleeping_particles(&self) -> Option<usize> {
        self.sleep.as_ref().map(|s| s.now)
    }
}
