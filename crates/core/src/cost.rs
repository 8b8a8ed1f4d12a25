//! What a run will cost, checked before the work starts: memory (particles, wall particles,
//! neighbour pairs, grid nodes), steps (from the first stable step and the end time) and the
//! output volume (series rows, snapshots). A scene beyond what the machine can do is refused
//! with the estimate in the message (exit 2), instead of an allocation failure, a hang or a
//! disk filled with snapshots; `--allow-large` lifts the limits.
//!
//! The limits of this machine ([`Limits::machine`]):
//! * memory: 80 % of the physical memory (`/proc/meminfo` MemTotal; 8 GiB where unknown);
//! * time: the steps × particles at [`OPTIMISTIC_RATE`] particle-steps/s (faster than either
//!   method runs on 2 cores) must fit in [`MAX_WALL_S`] (30 days);
//! * output: at most [`MAX_OUTPUTS`] output times and [`MAX_OUTPUT_BYTES`] written.

use crate::scene::{compact_number, Scene};

/// Particle-steps per second assumed when estimating wall time: about 3× the fastest measured
/// here (SPH 3.9 M/s Verlet on 1 thread, 6.9 M/s on 2; MPM 9.5 M/s), so a refusal never
/// comes from a pessimistic rate.
pub const OPTIMISTIC_RATE: f64 = 3e7;
/// Longest estimated wall time accepted without `--allow-large`: 30 days.
pub const MAX_WALL_S: f64 = 30.0 * 86400.0;
/// Most output times (series rows and snapshots) a run may write.
pub const MAX_OUTPUTS: f64 = 1e5;
/// Most bytes a run may write (series, energy log and VTK snapshots): 100 GB.
pub const MAX_OUTPUT_BYTES: f64 = 1e11;
/// Bytes a particle takes in a VTK snapshot: 3 point coordinates, `id`, `material`, `phase`,
/// velocity (3), speed, displacement (3), density, pressure in base64 (4/3 of 8 bytes each),
/// plus the optional arrays: about 170 bytes; 256 is the bound used.
pub const VTK_BYTES_PER_PARTICLE: f64 = 256.0;

/// What this machine (or the user) accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    pub memory_bytes: f64,
    pub wall_s: f64,
    pub outputs: f64,
    pub output_bytes: f64,
}

impl Limits {
    /// The limits of the machine this runs on.
    pub fn machine() -> Self {
        Self {
            memory_bytes: 0.8 * physical_memory_bytes().unwrap_or(8.0 * 1024f64.powi(3)),
            wall_s: MAX_WALL_S,
            outputs: MAX_OUTPUTS,
            output_bytes: MAX_OUTPUT_BYTES,
        }
    }

    /// No limit (`--allow-large`): the user takes the risk.
    pub fn unlimited() -> Self {
        Self {
            memory_bytes: f64::INFINITY,
            wall_s: f64::INFINITY,
            outputs: f64::INFINITY,
            output_bytes: f64::INFINITY,
        }
    }
}

/// Physical memory from `/proc/meminfo` (Linux), bytes.
pub fn physical_memory_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// One item of a memory estimate: what it is, how many, and the bytes they take.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub what: String,
    pub count: f64,
    pub bytes: f64,
}

/// A method's memory estimate for a scene, item by item.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MemoryEstimate {
    pub items: Vec<Item>,
}

impl MemoryEstimate {
    pub fn add(&mut self, what: impl Into<String>, count: f64, bytes_each: f64) {
        self.items.push(Item {
            what: what.into(),
            count,
            bytes: count * bytes_each,
        });
    }

    pub fn bytes(&self) -> f64 {
        self.items.iter().map(|i| i.bytes).sum()
    }

    /// `Err` with the estimate in the message when it exceeds `limits`.
    pub fn check(&self, limits: &Limits) -> Result<(), String> {
        let total = self.bytes();
        if total <= limits.memory_bytes {
            return Ok(());
        }
        let parts: Vec<String> = self
            .items
            .iter()
            .map(|i| format!("{} {} ({})", sig3(i.count), i.what, human_bytes(i.bytes)))
            .collect();
        Err(format!(
            "the run would need about {} of memory ({}), more than the {} this machine allows \
             (80 % of its memory); coarsen dp, shrink the scene, or pass --allow-large",
            human_bytes(total),
            parts.join(", "),
            human_bytes(limits.memory_bytes)
        ))
    }
}

/// Steps to the end time from the first stable step, and the wall time at
/// [`OPTIMISTIC_RATE`]; `Err` with both when beyond `limits`.
pub fn check_steps(
    end_time: f64,
    dt0: f64,
    particles: usize,
    limits: &Limits,
) -> Result<(), String> {
    let steps = end_time / dt0;
    let wall = steps * particles as f64 / OPTIMISTIC_RATE;
    if wall <= limits.wall_s {
        return Ok(());
    }
    Err(format!(
        "the first stable time step is {} s, so the end time {} s needs about {} steps of {} \
         particles: at least {} of wall time even at {} particle-steps/s, more than the {} \
         allowed; check the material parameters and numerics (a tiny density, a huge stiffness \
         or a tiny cfl) or pass --allow-large",
        sig3(dt0),
        compact_number(end_time),
        sig3(steps),
        particles,
        human_seconds(wall),
        compact_number(OPTIMISTIC_RATE),
        human_seconds(limits.wall_s)
    ))
}

/// Output times and bytes a run will write; `Err` with the estimate when beyond `limits`.
pub fn check_outputs<const D: usize>(
    scene: &Scene<D>,
    particles: usize,
    write_vtk: bool,
    limits: &Limits,
) -> Result<(), String> {
    let interval = scene.output.interval;
    let outputs = 1.0
        + (scene.end_time / interval).ceil()
        + scene
            .probes
            .free_surface
            .as_ref()
            .map_or(0, |f| f.times.len()) as f64;
    // A series row: ~ 20 bytes a column, ~ 20 columns plus tracked points and gauges; the
    // energy log the same again.
    let columns = 20 + 4 * scene.probes.tracked.len() + scene.probes.gauges.len();
    let row = 2.0 * 20.0 * columns as f64;
    let snapshot = if write_vtk {
        particles as f64 * VTK_BYTES_PER_PARTICLE
    } else {
        0.0
    };
    let bytes = outputs * (row + snapshot);
    if outputs <= limits.outputs && bytes <= limits.output_bytes {
        return Ok(());
    }
    Err(format!(
        "output.interval {} s over the end time {} s makes {} output times writing about {}{}, \
         more than the {} output times and {} allowed; raise output.interval, pass --no-vtk, \
         or pass --allow-large",
        compact_number(interval),
        compact_number(scene.end_time),
        sig3(outputs),
        human_bytes(bytes),
        if write_vtk { " with VTK snapshots" } else { "" },
        compact_number(limits.outputs),
        human_bytes(limits.output_bytes)
    ))
}

/// `3.2 GB`, `512 MB`, `12 kB` (decimal units).
pub fn human_bytes(b: f64) -> String {
    let units = [(1e12, "TB"), (1e9, "GB"), (1e6, "MB"), (1e3, "kB")];
    for (scale, unit) in units {
        if b >= scale {
            return format!("{} {unit}", sig3(b / scale));
        }
    }
    format!("{} B", b.round())
}

/// `5 s`, `3.2 h`, `41 days`, `2.7e6 years`.
pub fn human_seconds(s: f64) -> String {
    if s < 120.0 {
        format!("{} s", sig3(s))
    } else if s < 2.0 * 3600.0 {
        format!("{} min", sig3(s / 60.0))
    } else if s < 2.0 * 86400.0 {
        format!("{} h", sig3(s / 3600.0))
    } else if s < 730.0 * 86400.0 {
        format!("{} days", sig3(s / 86400.0))
    } else if s.is_finite() {
        format!("{} years", sig3(s / (365.25 * 86400.0)))
    } else {
        "longer than 1e300 years".into()
    }
}

/// Three significant digits, in [`compact_number`]'s style (`121`, `0.25`, `3e301`, `6.34e290`).
fn sig3(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return compact_number(x);
    }
    let a = x.abs();
    if (1e-3..1e7).contains(&a) {
        let p = 10f64.powi(2 - a.log10().floor() as i32);
        return compact_number((x * p).round() / p);
    }
    let s = format!("{x:.2e}");
    match s.split_once('e') {
        Some((m, e)) => {
            let m = m.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{e}")
        }
        None => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::scene_2d;

    #[test]
    fn memory_estimates_beyond_the_limit_name_every_item() {
        let mut e = MemoryEstimate::default();
        e.add("particles", 1.5e8, 800.0);
        e.add("wall particles", 1e6, 800.0);
        let limits = Limits {
            memory_bytes: 20e9,
            ..Limits::unlimited()
        };
        // 1.5e8·800 + 1e6·800 = 120.8 GB > 20 GB.
        let msg = e.check(&limits).unwrap_err();
        assert!(msg.contains("about 121 GB"), "{msg}");
        assert!(msg.contains("1.5e8 particles (120 GB)"), "{msg}");
        assert!(msg.contains("--allow-large"), "{msg}");
        assert!(e.check(&Limits::unlimited()).is_ok());
    }

    #[test]
    fn a_collapsed_first_step_is_refused_with_the_step_count() {
        let l = Limits::machine();
        // 1.5 s at dt 5e-302 with 20 000 particles: ~3e301 steps.
        let msg = check_steps(1.5, 5e-302, 20_000, &l).unwrap_err();
        assert!(
            msg.contains("5e-302 s") && msg.contains("3e301 steps"),
            "{msg}"
        );
        // The dam break: dt 3e-5, 26 634 particles, 1.5 s: 5e4 steps, 44 s at the rate.
        assert!(check_steps(1.5, 3e-5, 26_634, &l).is_ok());
    }

    #[test]
    fn a_tiny_output_interval_is_refused_and_a_normal_one_passes() {
        let mut scene = scene_2d(0.01);
        scene.end_time = 1.5;
        scene.output.interval = 1e-9;
        let msg = check_outputs(&scene, 20_000, true, &Limits::machine()).unwrap_err();
        assert!(msg.contains("1.5e9 output times"), "{msg}");
        scene.output.interval = 0.05;
        assert!(check_outputs(&scene, 20_000, true, &Limits::machine()).is_ok());
    }

    #[test]
    fn human_units() {
        assert_eq!(human_bytes(1.208e11), "121 GB");
        assert_eq!(human_bytes(512.0), "512 B");
        assert_eq!(human_seconds(30.0), "30 s");
        assert_eq!(human_seconds(3.0 * 86400.0), "3 days");
        assert!(human_seconds(1e30).ends_with("years"));
    }
}
