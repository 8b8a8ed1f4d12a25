//! Sleeping (`numerics.sleep`, default off): a particle (SPH) or material point (MPM) that has
//! been slower than a speed bound, together with everything around it, for a hold time leaves
//! integration and the constitutive update; it still acts on the others (as an SPH neighbour,
//! as MPM grid mass and stress) and wakes as soon as something around it is fast again.
//!
//! The rule, the same in both methods so that what a result owes to it is the same:
//! * each particle carries a clock ([`crate::ParticleStore::sleep_clock`], shown in VTK): after
//!   a step, the clock advances by dt when the particle **and its whole neighbourhood** (SPH:
//!   the neighbour list; MPM: every point sharing a grid cell of its stencil) move slower than
//!   `speed_m_s`, and is set to 0 otherwise;
//! * a particle is **asleep** while its clock is at least `hold_time_s` (and positive): its
//!   velocity is set to zero and its position, density and stress stay as they are;
//! * it **wakes** (clock 0) when any particle of its neighbourhood is faster than the bound
//!   again, i.e. when moving material reaches it;
//! * nothing sleeps before `rest.min_time_s`, so a body released from rest can start moving.
//!
//! Why these bounds. The defaults are the scene's own definition of rest (`rest.speed_m_s`,
//! `rest.hold_time_s`): the rest detector stops the whole run when the RMS speed of all moving
//! mass stays below that bound for that long; sleeping applies the same bound locally, so a
//! deposit that has come to rest by the scene's definition stops costing work while the rest
//! of the slide still moves. The neighbourhood condition bounds the strain rate as well: every
//! neighbour within the kernel support (2h) or the stencil (2 cells) moves slower than v, so
//! the relative speed over that distance is below 2v and the strain rate below v/h — a sleeping
//! particle's law sees no more deformation than a step at the bound would give it. Freezing
//! such a particle removes at most its kinetic energy at the bound, ½ m v², and the creep it
//! would have made; the speed table (`benchmarks/results/speed.md`) compares runout and peak
//! speed with the switch on and off.

use crate::scene::Scene;

/// The bounds of the sleeping rule of a scene (None: sleeping is off).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SleepBounds {
    /// A particle is slow below this speed (m/s).
    pub speed_m_s: f64,
    /// Asleep after this long (s) slow with its whole neighbourhood.
    pub hold_time_s: f64,
    /// No clock runs before this time (s): the scene's `rest.min_time_s`.
    pub min_time_s: f64,
}

impl SleepBounds {
    /// The scene's sleeping bounds, `None` when `numerics.sleep.enabled` is false.
    pub fn of<const D: usize>(scene: &Scene<D>) -> Option<Self> {
        let s = &scene.numerics.sleep;
        s.enabled.then(|| Self {
            speed_m_s: s.speed_m_s.unwrap_or(scene.rest.speed_m_s),
            hold_time_s: s.hold_time_s.unwrap_or(scene.rest.hold_time_s),
            min_time_s: scene.rest.min_time_s,
        })
    }

    /// The clock after a step of `dt` ending at `t`: advanced when the particle and its
    /// neighbourhood were all `calm` (slower than the bound), else 0.
    #[inline]
    pub fn tick(&self, clock: f64, calm: bool, dt: f64, t: f64) -> f64 {
        if calm && t >= self.min_time_s {
            clock + dt
        } else {
            0.0
        }
    }

    /// Whether a particle with this clock is asleep.
    #[inline]
    pub fn asleep(&self, clock: f64) -> bool {
        clock > 0.0 && clock >= self.hold_time_s
    }

    /// Whether a particle of this speed is slow (`|v|² < v_bound²`).
    #[inline]
    pub fn slow_sq(&self, speed_sq: f64) -> bool {
        speed_sq < self.speed_m_s * self.speed_m_s
    }

    /// How many particles of `clocks` are asleep.
    pub fn count(&self, clocks: &[f64]) -> usize {
        clocks.iter().filter(|&&c| self.asleep(c)).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> SleepBounds {
        SleepBounds {
            speed_m_s: 0.01,
            hold_time_s: 0.5,
            min_time_s: 1.0,
        }
    }

    #[test]
    fn the_clock_runs_only_while_calm_and_after_the_min_time() {
        let b = bounds();
        // Before min_time nothing counts, however calm.
        assert_eq!(b.tick(0.3, true, 0.1, 0.9), 0.0);
        // Calm after it: the clock advances by dt; one fast step resets it.
        let c = b.tick(0.0, true, 0.1, 1.0);
        assert_eq!(c, 0.1);
        assert_eq!(b.tick(c, false, 0.1, 1.1), 0.0);
        // Asleep from the hold time on, never at 0 (a zero hold time needs one calm step).
        assert!(!b.asleep(0.49));
        assert!(b.asleep(0.5));
        let zero_hold = SleepBounds {
            hold_time_s: 0.0,
            ..b
        };
        assert!(!zero_hold.asleep(0.0));
        assert!(zero_hold.asleep(1e-6));
        assert_eq!(b.count(&[0.0, 0.6, 0.5, 0.2]), 2);
        // Slow is strictly below the bound.
        assert!(b.slow_sq(0.0099 * 0.0099));
        assert!(!b.slow_sq(0.01 * 0.01));
    }
}
