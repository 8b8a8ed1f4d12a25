//! A method's checkpoint conformance check: a run interrupted after step k, checkpointed,
//! restored into a freshly built solver and resumed must write the same run folder, byte for
//! byte, as the run in one go (series, energy, deposit, snapshot index and every VTK snapshot,
//! and the physics of `summary.json`). Each method's tests call it on its own scenes (dry,
//! water, plastic state) for several k; a plugin method can call it too.

use super::{restore_solver, run, run_controlled, Control, Identity, RunOptions};
use crate::checkpoint::{Checkpoint, FILE};
use crate::output::summary::StopKind;
use crate::scene::Scene;
use crate::solver::Solver;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Run `scene` with solvers from `make` in one go into `scratch/whole`, then, for each k of
/// `stops`, interrupted after step k into `scratch/k` and resumed; `Err` names the first k
/// and the first file that differ (both folders are kept for a look), `Ok` the steps of the
/// whole run.
pub fn check_resume<const D: usize>(
    scene: &Scene<D>,
    make: &dyn Fn() -> Box<dyn Solver<D>>,
    stops: &[u64],
    scratch: &Path,
) -> Result<u64, String> {
    let _ = std::fs::remove_dir_all(scratch);
    let options = |d: &Path| RunOptions {
        out_dir: d.to_path_buf(),
        write_vtk: true,
    };
    let whole_dir = scratch.join("whole");
    let whole = run(scene, make().as_mut(), &options(&whole_dir), &mut |_| {})
        .map_err(|e| format!("the whole run failed: {e}"))?;
    let identity = Identity {
        build: "resume-check".into(),
        scene_text: scene.name.clone(),
        scene_label: scene.file_label.clone(),
    };
    for &k in stops {
        if k >= whole.steps {
            return Err(format!(
                "k = {k}: the whole run has only {} steps",
                whole.steps
            ));
        }
        let dir = scratch.join(k.to_string());
        let signal = AtomicUsize::new(0);
        let first = run_controlled(
            scene,
            make().as_mut(),
            &options(&dir),
            &mut |p| {
                if p.step == k {
                    signal.store(2, Ordering::Relaxed);
                }
            },
            &Control {
                interrupt: &signal,
                checkpoint_every: None,
                identity: Some(&identity),
                resume: None,
            },
        )
        .map_err(|e| format!("k = {k}: the first part failed: {e}"))?;
        if first.stopped_by != StopKind::Interrupted {
            return Err(format!(
                "k = {k}: the first part was not interrupted ({:?})",
                first.stopped_by
            ));
        }
        let c = Checkpoint::read(&dir.join(FILE)).map_err(|e| format!("k = {k}: {e}"))?;
        let mut resumed = make();
        restore_solver(resumed.as_mut(), &c).map_err(|e| format!("k = {k}: restore: {e}"))?;
        let never = AtomicUsize::new(0);
        let second = run_controlled(
            scene,
            resumed.as_mut(),
            &options(&dir),
            &mut |_| {},
            &Control {
                interrupt: &never,
                checkpoint_every: None,
                identity: Some(&identity),
                resume: Some(&c),
            },
        )
        .map_err(|e| format!("k = {k}: the resumed part failed: {e}"))?;
        if second.steps != whole.steps {
            return Err(format!(
                "k = {k}: {} steps resumed, {} in one go",
                second.steps, whole.steps
            ));
        }
        compare_folders(&dir, &whole_dir).map_err(|e| format!("k = {k}: {e}"))?;
        std::fs::remove_dir_all(&dir).map_err(|e| e.to_string())?;
    }
    std::fs::remove_dir_all(&whole_dir).map_err(|e| e.to_string())?;
    Ok(whole.steps)
}

/// The files of a run folder that must match byte for byte, and the summary's physics.
fn compare_folders(a: &Path, b: &Path) -> Result<(), String> {
    let mut files: Vec<PathBuf> = ["series.csv", "energy.csv", "deposit.csv", "snapshots.pvd"]
        .iter()
        .map(PathBuf::from)
        .collect();
    let vtk = b.join("vtk");
    if let Ok(entries) = std::fs::read_dir(&vtk) {
        let mut names: Vec<PathBuf> = entries
            .flatten()
            .map(|e| PathBuf::from("vtk").join(e.file_name()))
            .collect();
        names.sort();
        files.extend(names);
    }
    for f in &files {
        let (x, y) = (std::fs::read(a.join(f)), std::fs::read(b.join(f)));
        match (x, y) {
            (Ok(x), Ok(y)) if x == y => {}
            (Ok(_), Ok(_)) => return Err(format!("{} differs", f.display())),
            (Err(e), _) => return Err(format!("{}: {e}", a.join(f).display())),
            (_, Err(e)) => return Err(format!("{}: {e}", b.join(f).display())),
        }
    }
    let physics = |d: &Path| -> Result<serde_json::Value, String> {
        let text = std::fs::read(d.join("summary.json")).map_err(|e| e.to_string())?;
        let mut v: serde_json::Value = serde_json::from_slice(&text).map_err(|e| e.to_string())?;
        strip(&mut v);
        Ok(v)
    };
    if physics(a)? != physics(b)? {
        return Err("summary.json physics differ".into());
    }
    Ok(())
}

/// Drop what measures the machine or the allocator rather than the physics, at any depth
/// (the keys `benchmarks/regression/compare.py` ignores too).
fn strip(v: &mut serde_json::Value) {
    const MACHINE: [&str; 9] = [
        "wall_time_s",
        "step_wall_time_s",
        "particle_steps_per_s",
        "peak_rss_bytes",
        "threads",
        "stage_wall_seconds",
        "heap_bytes",
        "store_heap_bytes",
        "estimated_wall_s",
    ];
    match v {
        serde_json::Value::Object(o) => {
            for k in MACHINE {
                o.remove(k);
            }
            o.values_mut().for_each(strip);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
        _ => {}
    }
}
