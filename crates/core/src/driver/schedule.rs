//! The output schedule: output times `k·interval` (k = 1, 2, ...), the extra landing times
//! the probes ask for (free-surface profile times) and the end time, each hit exactly by the
//! step that lands on it ([`step_towards`]).

/// The step to take with `remaining` seconds left to the next output time and a stable step
/// `dt_stable`, and whether it lands on that time: the whole remainder when it fits (up to a
/// rounding of 1e-12), half of it when less than two stable steps remain (so the last step
/// before an output is never a sliver), else the stable step. Diagnostic examples use it to
/// reproduce a run step for step.
pub fn step_towards(remaining: f64, dt_stable: f64) -> (f64, bool) {
    if remaining <= dt_stable * (1.0 + 1e-12) {
        (remaining, true)
    } else if remaining < 2.0 * dt_stable {
        (0.5 * remaining, false)
    } else {
        (dt_stable, false)
    }
}

/// The output times of a run and the next one to land on.
pub(super) struct OutputSchedule {
    end: f64,
    interval: f64,
    has_interval: bool,
    /// `1/interval`, and whether it is an integer (see [`OutputSchedule::time`]).
    per_second: f64,
    integral_rate: bool,
    /// Times within this of each other are the same output time.
    pub(super) eps: f64,
    /// Index `k` of the next output time.
    next: u64,
    /// Extra output times (sorted), and the index of the next one.
    extra: Vec<f64>,
    next_extra: usize,
}

impl OutputSchedule {
    pub(super) fn new(end: f64, interval: f64) -> Self {
        let has_interval = interval.is_finite() && interval > 0.0;
        let eps = 1e-9
            * if has_interval {
                interval.min(end.abs().max(1e-300))
            } else {
                end.abs().max(1e-300)
            };
        let per_second = if has_interval { 1.0 / interval } else { 0.0 };
        let integral_rate =
            has_interval && (per_second - per_second.round()).abs() < 1e-9 * per_second;
        Self {
            end,
            interval,
            has_interval,
            per_second,
            integral_rate,
            eps,
            next: 1,
            extra: Vec::new(),
            next_extra: 0,
        }
    }

    /// Also land on (and output at) these times; those at or before 0 or past the end are
    /// dropped.
    pub(super) fn with_landings(mut self, mut times: Vec<f64>) -> Self {
        times.retain(|&t| t > self.eps && t < self.end - self.eps);
        times.sort_by(f64::total_cmp);
        times.dedup();
        self.extra = times;
        self
    }

    /// Output time `k`, never past the end. `k/f` with `f = 1/interval` when that is an
    /// integer (0.1 → 10 outputs a second), so the times are the correctly rounded decimals
    /// (3/10 = 0.3, where 3·0.1 = 0.30000000000000004).
    fn time(&self, k: u64) -> f64 {
        if !self.has_interval {
            self.end
        } else if self.integral_rate {
            (k as f64 / self.per_second.round()).min(self.end)
        } else {
            (k as f64 * self.interval).min(self.end)
        }
    }

    /// Whether `t` is the end time.
    pub(super) fn at_end(&self, t: f64) -> bool {
        t >= self.end - self.eps
    }

    /// The stop reason of a run that reached the end time.
    pub(super) fn end_reason(&self) -> String {
        format!("end time {} s reached", self.end)
    }

    /// The step from `t` with stable step `dt_stable` ([`step_towards`] the next output time,
    /// or the end when that is within `eps` of it), and the time it lands on, if it does.
    pub(super) fn step(&self, t: f64, dt_stable: f64) -> (f64, Option<f64>) {
        let mut target = self.time(self.next);
        if let Some(&x) = self.extra.get(self.next_extra) {
            target = target.min(x);
        }
        if self.end - target <= self.eps {
            target = self.end;
        }
        let (dt, lands) = step_towards(target - t, dt_stable);
        (dt, lands.then_some(target))
    }

    /// Indices of the next output time and the next extra landing time (for a checkpoint).
    pub(super) fn position(&self) -> (u64, usize) {
        (self.next, self.next_extra)
    }

    /// Continue from a checkpoint's [`OutputSchedule::position`].
    pub(super) fn resume(&mut self, next: u64, next_extra: usize) {
        self.next = next;
        self.next_extra = next_extra;
    }

    /// An output was written at `t`: the next output time is the first one after it.
    pub(super) fn landed(&mut self, t: f64) {
        while self.time(self.next) <= t + self.eps && t < self.end - self.eps {
            self.next += 1;
        }
        while self
            .extra
            .get(self.next_extra)
            .is_some_and(|&x| x <= t + self.eps)
        {
            self.next_extra += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_times_are_the_rounded_decimals_and_stop_at_the_end() {
        // 1/0.1 = 10 is an integer: k/10, so the third time is 0.3 exactly (3·0.1 is not).
        let s = OutputSchedule::new(0.35, 0.1);
        let times: Vec<f64> = (1..=5).map(|k| s.time(k)).collect();
        assert_eq!(times, vec![0.1, 0.2, 0.3, 0.35, 0.35]);
        // 1/0.3 is not an integer: k·0.3 as multiplied.
        let s = OutputSchedule::new(1.0, 0.3);
        assert_eq!(s.time(3), 3.0 * 0.3);
    }

    #[test]
    fn steps_land_on_each_output_time_then_move_to_the_next() {
        let mut s = OutputSchedule::new(0.35, 0.1);
        // 0.1 left with a stable step of 0.03: a full stable step, no landing.
        assert_eq!(s.step(0.0, 0.03), (0.03, None));
        // 0.01 left: the remainder, landing on 0.1.
        let (dt, landing) = s.step(0.09, 0.03);
        assert_eq!(landing, Some(0.1));
        assert!((dt - 0.01).abs() < 1e-15);
        s.landed(0.1);
        assert_eq!(s.step(0.1, 0.5), (0.2 - 0.1, Some(0.2)));
        assert!(!s.at_end(0.3) && s.at_end(0.35));
        assert_eq!(s.end_reason(), "end time 0.35 s reached");
    }

    #[test]
    fn extra_landing_times_are_hit_between_the_cadence() {
        // Cadence 0.1 with extra times 0.25 and 0.05 (given out of order) and one past the end.
        let mut s = OutputSchedule::new(0.3, 0.1).with_landings(vec![0.25, 0.05, 0.4]);
        let mut t = 0.0;
        let mut landings = Vec::new();
        while !s.at_end(t) {
            let (dt, landing) = s.step(t, 0.02);
            t = landing.unwrap_or(t + dt);
            if let Some(x) = landing {
                landings.push(x);
                s.landed(x);
            }
        }
        // Exactly these output times (tolerance 0: landings are the requested values).
        assert_eq!(landings, vec![0.05, 0.1, 0.2, 0.25, 0.3]);
    }
}
