//! Progress of a run: an indicatif bar when stderr is a terminal, otherwise a plain line
//! every few seconds (CI logs, pipes); once, after the first steps, an estimate of the steps
//! and wall time to the end time.

use indicatif::{ProgressBar, ProgressStyle};
use landslide_core::driver::Progress;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Seconds between plain progress lines.
const LINE_EVERY: Duration = Duration::from_secs(5);
/// Bar resolution: the bar counts 1/1000 of the end time.
const TICKS: u64 = 1000;
/// The estimate is printed once this much wall time has passed (enough steps for a rate).
const ESTIMATE_AFTER: Duration = Duration::from_secs(2);

pub struct Reporter {
    bar: Option<ProgressBar>,
    last_line: Instant,
    started: Instant,
    estimated: bool,
}

/// Steps and wall seconds to the end time at the mean step and rate so far.
pub fn estimate(p: &Progress) -> Option<(f64, f64)> {
    if p.step == 0 || p.time_s <= 0.0 {
        return None;
    }
    let steps = p.step as f64;
    let remaining = (p.end_time_s - p.time_s).max(0.0) / (p.time_s / steps);
    Some((steps + remaining, remaining * p.wall_s / steps))
}

fn estimate_line(p: &Progress) -> Option<String> {
    let (total, wall) = estimate(p)?;
    Some(format!(
        "estimate: about {total:.3e} steps to t = {} s (mean dt {:.2e} s so far), {} of wall time at the current rate; a run with stop-at-rest may end sooner",
        p.end_time_s,
        p.time_s / p.step as f64,
        human_duration(wall)
    ))
}

/// `42 s`, `3.5 min`, `2.1 h`.
pub fn human_duration(s: f64) -> String {
    if s < 90.0 {
        format!("{s:.0} s")
    } else if s < 5400.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

fn line(p: &Progress) -> String {
    let front = p
        .front_m
        .map(|f| format!("  front {f:.3} m"))
        .unwrap_or_default();
    format!(
        "t = {:.4} / {} s  step {}  dt {:.2e} s  rms speed {:.3e} m/s{front}  ({:.1} s wall)",
        p.time_s, p.end_time_s, p.step, p.dt_s, p.rms_speed_m_s, p.wall_s
    )
}

impl Reporter {
    pub fn new() -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(TICKS);
            b.set_style(
                ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:30}] {percent:>3}% eta {eta} {msg}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            b
        });
        Self {
            bar,
            last_line: Instant::now(),
            started: Instant::now(),
            estimated: false,
        }
    }

    pub fn update(&mut self, p: &Progress) {
        if !self.estimated && self.started.elapsed() >= ESTIMATE_AFTER {
            self.estimated = true;
            if let Some(l) = estimate_line(p) {
                match &self.bar {
                    Some(b) => b.println(l),
                    None => eprintln!("{l}"),
                }
            }
        }
        match &self.bar {
            Some(b) => {
                // Cheap: indicatif redraws at most ~20 times a second.
                let frac = if p.end_time_s > 0.0 {
                    p.time_s / p.end_time_s
                } else {
                    1.0
                };
                b.set_position((frac.clamp(0.0, 1.0) * TICKS as f64) as u64);
                if p.step.is_multiple_of(16) {
                    b.set_message(format!(
                        "t {:.4} s  step {}  dt {:.1e} s  rms {:.2e} m/s",
                        p.time_s, p.step, p.dt_s, p.rms_speed_m_s
                    ));
                }
            }
            None => {
                if self.last_line.elapsed() >= LINE_EVERY {
                    eprintln!("{}", line(p));
                    self.last_line = Instant::now();
                }
            }
        }
    }

    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimate_extrapolates_the_mean_step_and_rate() {
        // 100 steps to t = 0.1 s in 2 s of wall: dt 1e-3, 900 steps left, 18 s more.
        let p = Progress {
            step: 100,
            time_s: 0.1,
            end_time_s: 1.0,
            dt_s: 1e-3,
            rms_speed_m_s: 0.0,
            front_m: None,
            particles: 10,
            wall_s: 2.0,
        };
        let (steps, wall) = estimate(&p).unwrap();
        assert!((steps - 1000.0).abs() < 1e-9 && (wall - 18.0).abs() < 1e-9);
        assert_eq!(human_duration(18.0), "18 s");
        assert_eq!(human_duration(600.0), "10.0 min");
        assert_eq!(human_duration(9000.0), "2.5 h");
    }
}
