//! The rest detector: a run is at rest when the RMS speed of all moving (soil + water) mass
//! `√(Σ m|v|²/Σ m)` has stayed below `rest.speed_m_s` for `rest.hold_time_s` (simulated)
//! and `t ≥ rest.min_time_s`.

use crate::scene::RestSpec;

pub(super) struct RestDetector<'a> {
    spec: &'a RestSpec,
    /// Since when the speed has been below the bound (None while above it).
    below_since: Option<f64>,
}

impl<'a> RestDetector<'a> {
    pub(super) fn new(spec: &'a RestSpec) -> Self {
        Self {
            spec,
            below_since: None,
        }
    }

    /// Since when the speed has been below the bound (for a checkpoint), and its restore.
    pub(super) fn below_since(&self) -> Option<f64> {
        self.below_since
    }
    pub(super) fn resume(&mut self, below_since: Option<f64>) {
        self.below_since = below_since;
    }

    /// The state at `t` moves with RMS speed `rms_speed`: the stop reason if it is at rest.
    pub(super) fn at_rest(&mut self, t: f64, rms_speed: f64) -> Option<String> {
        let spec = self.spec;
        if !spec.enabled {
            return None;
        }
        if rms_speed < spec.speed_m_s {
            let since = *self.below_since.get_or_insert(t);
            if t >= spec.min_time_s && t - since >= spec.hold_time_s {
                return Some(format!(
                    "rest at t = {t:.4} s (rms speed < {} m/s for {} s)",
                    spec.speed_m_s, spec.hold_time_s
                ));
            }
        } else {
            // Above the bound, or NaN (which is not below it).
            self.below_since = None;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(min_time_s: f64) -> RestSpec {
        RestSpec {
            enabled: true,
            speed_m_s: 1e-3,
            hold_time_s: 0.5,
            min_time_s,
        }
    }

    #[test]
    fn rest_needs_the_hold_time_below_the_bound_and_the_min_time() {
        let spec = spec(0.0);
        let mut rest = RestDetector::new(&spec);
        assert_eq!(rest.at_rest(1.0, 1e-4), None);
        assert_eq!(rest.at_rest(1.4, 1e-4), None);
        // Moving again resets the clock: 0.5 s below the bound counts from 1.6 s on.
        assert_eq!(rest.at_rest(1.5, 1.0), None);
        assert_eq!(rest.at_rest(1.6, 1e-4), None);
        assert_eq!(rest.at_rest(2.0, 1e-4), None);
        assert_eq!(
            rest.at_rest(2.1, 1e-4).as_deref(),
            Some("rest at t = 2.1000 s (rms speed < 0.001 m/s for 0.5 s)")
        );
        // A NaN speed is not below the bound.
        let mut rest = RestDetector::new(&spec);
        assert_eq!(rest.at_rest(0.0, 1e-4), None);
        assert_eq!(rest.at_rest(0.3, f64::NAN), None);
        assert_eq!(rest.at_rest(0.6, 1e-4), None);
    }

    #[test]
    fn no_rest_before_the_min_time_nor_when_disabled() {
        let late = spec(3.0);
        let mut rest = RestDetector::new(&late);
        assert_eq!(rest.at_rest(0.0, 0.0), None);
        assert_eq!(rest.at_rest(2.9, 0.0), None);
        assert!(rest.at_rest(3.0, 0.0).is_some());
        let off = RestSpec {
            enabled: false,
            ..spec(0.0)
        };
        let mut rest = RestDetector::new(&off);
        assert_eq!(rest.at_rest(0.0, 0.0), None);
        assert_eq!(rest.at_rest(10.0, 0.0), None);
    }
}
