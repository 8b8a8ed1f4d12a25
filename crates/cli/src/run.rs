//! `landslide run` and `landslide plot`.

use crate::plot::{draw_run_plots, Particles};
use crate::progress::Reporter;
use crate::{cases, CliError};
use clap::{Args, ValueEnum};
use landslide_core::checkpoint::Checkpoint;
use landslide_core::cost::{check_outputs, check_steps, Limits, MemoryEstimate};
use landslide_core::driver::{self, restore_solver, Control, DriverError, Identity, RunOptions};
use landslide_core::output::lock::{LockError, RunLock};
use landslide_core::output::summary::{RunSummary, StopKind};
use landslide_core::output::vtk::{read_snapshot, Collection};
use landslide_core::output::RunFolder;
use landslide_core::scene::{Scene, SceneError, SceneFile};
use landslide_core::seed::{count_particles, seed_particles};
use landslide_core::validate::{parse_scene_str, read_scene_file, SceneSource};
use landslide_core::Solver;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Weakly compressible smoothed particle hydrodynamics.
    Sph,
    /// Material point method.
    Mpm,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::Sph => "sph",
            Method::Mpm => "mpm",
        }
    }
}

#[derive(Args, Debug)]
pub struct RunArgs {
    /// Scene file (JSON) or the name of a shipped case (see `landslide cases`); an existing
    /// path wins over a case of the same name.
    pub scene: String,
    /// Discretisation.
    #[arg(long, value_enum, default_value_t = Method::Sph)]
    pub method: Method,
    /// Run folder [default: runs/<scene name>-<method>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override the particle spacing dp (m) of the scene.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub dp: Option<f64>,
    /// Worker threads [default: all cores].
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Override the end time (s) of the scene.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub end_time: Option<f64>,
    /// Do not write VTK snapshots (the failure snapshot of a blow-up is still written).
    #[arg(long)]
    pub no_vtk: bool,
    /// Run even when the estimated memory, wall time or output volume is beyond this
    /// machine's limits (by default such a scene is refused before anything is allocated).
    #[arg(long)]
    pub allow_large: bool,
    /// Write a checkpoint (RUN_DIR/checkpoint.bin, replaced each time) at the first output
    /// time after every S simulated seconds [default: a tenth of the end time; 0: none]. A
    /// signal always writes one; `landslide resume RUN_DIR` continues from it.
    #[arg(long, value_name = "S")]
    pub checkpoint_every: Option<f64>,
}

/// `landslide resume RUN_DIR`: continue a run from its checkpoint.
#[derive(Args, Debug)]
pub struct ResumeArgs {
    /// The run folder (holds checkpoint.bin).
    pub run_dir: PathBuf,
    /// Worker threads [default: all cores]; results do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// As `run --checkpoint-every` (default: as the run had).
    #[arg(long, value_name = "S")]
    pub checkpoint_every: Option<f64>,
    /// As `run --allow-large`.
    #[arg(long)]
    pub allow_large: bool,
}

/// The program's identity in checkpoints: version and the commit it was built from.
pub fn build_id() -> String {
    format!(
        "landslide {} ({})",
        env!("CARGO_PKG_VERSION"),
        env!("LANDSLIDE_COMMIT")
    )
}

/// The scene's text with `--dp` / `--end-time` applied (a checkpoint records the scene as it
/// ran); the text as it is when it is not a JSON object.
fn with_overrides(text: &str, dp: Option<f64>, end_time: Option<f64>) -> String {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let Ok(mut v) = serde_json::from_str::<serde_json::Value>(text) else {
        return text.to_string();
    };
    if let Some(o) = v.as_object_mut() {
        if let Some(dp) = dp {
            o.insert("dp".into(), serde_json::json!(dp));
        }
        if let Some(t) = end_time {
            o.insert("end_time".into(), serde_json::json!(t));
        }
    }
    v.to_string()
}

/// `--threads N`: the size of the global thread pool (at least 1; default: one per core).
fn set_threads(threads: Option<usize>) -> Result<(), CliError> {
    if let Some(n) = threads {
        if n == 0 {
            return Err(CliError::Input("--threads: expected at least 1".into()));
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| CliError::Input(format!("--threads: {e}")))?;
    }
    Ok(())
}

/// `landslide resume RUN_DIR`.
pub fn resume(args: &ResumeArgs) -> Result<ExitCode, CliError> {
    let path = args.run_dir.join(landslide_core::checkpoint::FILE);
    if !path.is_file() {
        return Err(CliError::Input(format!(
            "{}: no checkpoint there (a run writes one with --checkpoint-every, and on Ctrl-C)",
            path.display()
        )));
    }
    let c = Checkpoint::read(&path).map_err(CliError::Input)?;
    if c.header.build != build_id() {
        return Err(CliError::Input(format!(
            "{}: written by {}, this is {}: only the same program continues a run bit for bit",
            path.display(),
            c.header.build,
            build_id()
        )));
    }
    set_threads(args.threads)?;
    let source = SceneSource::new(c.header.scene_label.clone(), cases::base_dir());
    let file = parse_scene_str(&c.header.scene_text, &source).map_err(input)?;
    let method = match c.header.method.as_str() {
        "sph" => Method::Sph,
        "mpm" => Method::Mpm,
        m => {
            return Err(CliError::Input(format!(
                "{}: unknown method {m}",
                path.display()
            )))
        }
    };
    let spec = RunSpec {
        method,
        no_vtk: !c.header.write_vtk,
        quiet: false,
        allow_large: args.allow_large,
        checkpoint_every: args.checkpoint_every,
    };
    crate::interrupt::install()
        .map_err(|e| CliError::Output(format!("cannot install the signal handlers: {e}")))?;
    eprintln!(
        "resuming {} at t = {} s (step {})",
        args.run_dir.display(),
        c.header.driver.time.0,
        c.header.driver.steps
    );
    let text = c.header.scene_text.clone();
    let summary = match file.dimension {
        2 => run_scene::<2>(
            &file.validate::<2>(&source).map_err(input)?,
            &text,
            &spec,
            &args.run_dir,
            Some(&c),
        ),
        3 => run_scene::<3>(
            &file.validate::<3>(&source).map_err(input)?,
            &text,
            &spec,
            &args.run_dir,
            Some(&c),
        ),
        d => Err(CliError::Input(format!("dimension {d}"))),
    }?;
    finish(&summary, &args.run_dir)
}

fn input(e: SceneError) -> CliError {
    CliError::Scene(e)
}

/// The `--dp` / `--end-time` overrides: each a positive finite number, checked as a flag (so
/// the message names the flag, not the scene file).
pub fn check_overrides(dp: Option<f64>, end_time: Option<f64>) -> Result<(), CliError> {
    for (flag, v) in [("--dp", dp), ("--end-time", end_time)] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(CliError::Input(format!(
                    "{flag}: expected a positive number, got {}",
                    landslide_core::scene::compact_number(v)
                )));
            }
        }
    }
    Ok(())
}

/// A scene error, blamed on the flag when it is about a value a flag overrode.
fn input_with_flags(e: SceneError, dp: Option<f64>, end_time: Option<f64>) -> CliError {
    let flag = match e.path.as_str() {
        "dp" if dp.is_some() => Some("--dp"),
        "end_time" if end_time.is_some() => Some("--end-time"),
        _ => None,
    };
    match (flag, dp) {
        (Some(f), _) => CliError::Input(format!("{f} (overriding {}): {}", e.file, e.message)),
        // Other checks that depend on dp (lattice sizes, empty shapes) at the spacing asked for.
        (None, Some(dp)) => CliError::Input(format!(
            "{e} (with --dp {})",
            landslide_core::scene::compact_number(dp)
        )),
        (None, None) => input(e),
    }
}

/// Read the scene: an existing path, else a shipped case (labelled by its name in errors).
fn load(arg: &str) -> Result<(SceneFile, SceneSource), CliError> {
    load_with_text(arg).map(|(f, s, _)| (f, s))
}

/// [`load`], with the scene's JSON text (what a checkpoint records as the scene that ran).
fn load_with_text(arg: &str) -> Result<(SceneFile, SceneSource, String), CliError> {
    let path = Path::new(arg);
    if path.exists() {
        let (file, source) = read_scene_file(path).map_err(input)?;
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
        return Ok((file, source, text));
    }
    match cases::find(arg) {
        Some(case) => {
            let label = format!("{}.json (shipped case)", case.name);
            let source = SceneSource::new(label, cases::base_dir());
            Ok((
                parse_scene_str(case.text, &source).map_err(input)?,
                source,
                case.text.to_string(),
            ))
        }
        None => Err(CliError::Input(format!(
            "{arg}: no such scene file, and no shipped case of that name (cases: {})",
            cases::names().join(", ")
        ))),
    }
}

pub fn run(args: &RunArgs) -> Result<ExitCode, CliError> {
    check_overrides(args.dp, args.end_time)?;
    if let Some(c) = args.checkpoint_every {
        if !(c.is_finite() && c >= 0.0) {
            return Err(CliError::Input(format!(
                "--checkpoint-every: expected seconds ≥ 0 (0: none), got {}",
                landslide_core::scene::compact_number(c)
            )));
        }
    }
    let (mut file, source, text) = load_with_text(&args.scene)?;
    warn_known_early_stop(&args.scene, args.method);
    // Overrides are applied before validation, so they are checked like the file's values.
    if let Some(dp) = args.dp {
        file.dp = dp;
    }
    if let Some(t) = args.end_time {
        file.end_time = t;
    }
    let text = with_overrides(&text, args.dp, args.end_time);
    set_threads(args.threads)?;
    let out = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("runs").join(format!("{}-{}", file.name, args.method.name()))
    });
    let spec = RunSpec {
        method: args.method,
        no_vtk: args.no_vtk,
        quiet: false,
        allow_large: args.allow_large,
        checkpoint_every: args.checkpoint_every,
    };
    crate::interrupt::install()
        .map_err(|e| CliError::Output(format!("cannot install the signal handlers: {e}")))?;
    let summary = run_file(&file, &source, &text, &spec, &out, None).map_err(|e| match e {
        CliError::Scene(e) => input_with_flags(e, args.dp, args.end_time),
        other => other,
    })?;
    finish(&summary, &out)
}

/// Say up front when a shipped case (named, not a file path) blew up in this method when its
/// cost was measured: the user learns it before the run, not after it.
fn warn_known_early_stop(arg: &str, method: Method) {
    if Path::new(arg).exists() {
        return;
    }
    let Some(case) = cases::find(arg) else {
        return;
    };
    let label = method.name().to_uppercase();
    if let Some(note) =
        crate::case_costs::measured(&crate::case_costs::document(), case.name, method.name())
            .and_then(|m| m.early_stop_note(case.name, &label))
    {
        eprintln!("{note}");
    }
}

/// Print the summary and map the stop to the exit code (shared by `run` and `resume`).
fn finish(summary: &RunSummary, out: &Path) -> Result<ExitCode, CliError> {
    print_summary(summary, out);
    if let (StopKind::Interrupted, Some(sig)) = (summary.stopped_by, crate::interrupt::signal()) {
        let how = if out.join(landslide_core::checkpoint::FILE).is_file() {
            format!("continue with: landslide resume {}", out.display())
        } else {
            format!("outputs so far are in {}", out.display())
        };
        eprintln!(
            "interrupted at t = {:.6} s; summary.json, series.csv and the plots are written; {how}",
            summary.simulated_time_s
        );
        return Ok(ExitCode::from((128 + sig) as u8));
    }
    if summary.failed {
        eprintln!("blow-up: {}", summary.stop_reason);
        eprintln!("outputs so far are kept in {}", out.display());
        return Ok(ExitCode::from(3));
    }
    Ok(ExitCode::SUCCESS)
}

/// `landslide check SCENE`: everything `run` checks before it starts, for both methods, without
/// running: the scene, both `numerics` blocks, the particles and each method's memory estimate.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Scene file (JSON) or the name of a shipped case.
    pub scene: String,
    /// Check at this particle spacing (m) instead of the scene's.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub dp: Option<f64>,
    /// Accept estimates beyond this machine's limits (as `run --allow-large`).
    #[arg(long)]
    pub allow_large: bool,
}

pub fn check(args: &CheckArgs) -> Result<ExitCode, CliError> {
    check_overrides(args.dp, None)?;
    let (mut file, source) = load(&args.scene)?;
    if let Some(dp) = args.dp {
        file.dp = dp;
    }
    let result = match file.dimension {
        2 => file
            .validate::<2>(&source)
            .map_err(input)
            .and_then(|scene| check_scene::<2>(&scene, args)),
        3 => file
            .validate::<3>(&source)
            .map_err(input)
            .and_then(|scene| check_scene::<3>(&scene, args)),
        d => Err(CliError::Input(format!(
            "{}: dimension: expected 2 or 3, got {d}",
            source.label
        ))),
    };
    result
        .map_err(|e| match e {
            CliError::Scene(e) => input_with_flags(e, args.dp, None),
            other => other,
        })
        .map(|()| ExitCode::SUCCESS)
}

fn check_scene<const D: usize>(scene: &Scene<D>, args: &CheckArgs) -> Result<(), CliError> {
    let limits = if args.allow_large {
        Limits::unlimited()
    } else {
        Limits::machine()
    };
    check_numerics(scene)?;
    let seeded = count_particles(scene).map_err(input)?.total();
    let mut first = MemoryEstimate::default();
    first.add(
        "particles",
        seeded as f64,
        landslide_sph::estimate::BYTES_PER_PARTICLE,
    );
    first.check(&limits).map_err(|e| too_large(scene, e))?;
    let store = seed_particles(scene).map_err(input)?;
    let sph = landslide_sph::estimate::memory(scene, store.len()).map_err(input)?;
    let mpm = landslide_mpm::estimate::memory(scene, &store).map_err(input)?;
    let line = |e: &MemoryEstimate| {
        e.items
            .iter()
            .map(|i| format!("{:.0} {}", i.count, i.what))
            .collect::<Vec<_>>()
            .join(", ")
    };
    say!(
        "{}: {}D, {} particles at dp = {} m, end time {} s",
        scene.file_label,
        D,
        seeded,
        scene.dp,
        scene.end_time
    );
    for (name, e) in [("sph", &sph), ("mpm", &mpm)] {
        let verdict = match e.check(&limits) {
            Ok(()) => "ok".to_string(),
            Err(_) => "beyond this machine's memory".to_string(),
        };
        say!(
            "  {name}: {} ({}): {verdict}",
            landslide_core::cost::human_bytes(e.bytes()),
            line(e)
        );
    }
    for e in [&sph, &mpm] {
        e.check(&limits).map_err(|e| too_large(scene, e))?;
    }
    Ok(())
}

/// Checkpoints a run writes by default over its end time.
const DEFAULT_CHECKPOINTS: f64 = 10.0;

/// How one scene is run into a folder (shared by `run` and `sweep`).
#[derive(Clone, Copy, Debug)]
pub struct RunSpec {
    pub method: Method,
    /// Do not write VTK snapshots (the failure snapshot of a blow-up is still written).
    pub no_vtk: bool,
    /// No banner and no progress output (runs in parallel would interleave them).
    pub quiet: bool,
    /// Lift the machine's cost limits (`--allow-large`).
    pub allow_large: bool,
    /// Simulated seconds between checkpoints (None: a tenth of the end time; 0: none).
    pub checkpoint_every: Option<f64>,
}

impl RunSpec {
    fn limits(&self) -> Limits {
        if self.allow_large {
            Limits::unlimited()
        } else {
            Limits::machine()
        }
    }
}

/// Validate a parsed scene in its dimension, run it into `out` (run folder + PNG plots) and
/// return its summary; a blow-up is a summary with `failed`, not an error.
pub fn run_file(
    file: &SceneFile,
    source: &SceneSource,
    text: &str,
    spec: &RunSpec,
    out: &Path,
    resume: Option<&Checkpoint>,
) -> Result<RunSummary, CliError> {
    match file.dimension {
        2 => run_scene::<2>(
            &file.validate::<2>(source).map_err(input)?,
            text,
            spec,
            out,
            resume,
        ),
        3 => run_scene::<3>(
            &file.validate::<3>(source).map_err(input)?,
            text,
            spec,
            out,
            resume,
        ),
        d => Err(CliError::Input(format!(
            "{}: dimension: expected 2 or 3, got {d}",
            source.label
        ))),
    }
}

/// Both methods' `numerics` blocks, whichever runs: a misspelt or mistyped field of the other
/// method is an error now, not when someone later runs the scene with it.
pub fn check_numerics<const D: usize>(scene: &Scene<D>) -> Result<(), CliError> {
    let file = &scene.file_label;
    landslide_sph::numerics::SphNumerics::from_value(&scene.numerics.sph, file).map_err(input)?;
    landslide_mpm::numerics::MpmNumerics::from_value(&scene.numerics.mpm, file).map_err(input)?;
    Ok(())
}

/// A cost refused before the work starts: one line naming the scene file.
fn too_large<const D: usize>(scene: &Scene<D>, why: String) -> CliError {
    CliError::Input(format!("{}: {why}", scene.file_label))
}

/// Seed the scene and build the method's solver, checking the cost at each stage before the
/// next allocation (`landslide_core::cost`): the particles before seeding, the method's walls,
/// neighbour pairs or grid before building, the steps and the output volume before stepping.
fn build_solver<const D: usize>(
    scene: &Scene<D>,
    spec: &RunSpec,
) -> Result<Box<dyn Solver<D>>, CliError> {
    let limits = spec.limits();
    check_numerics(scene)?;
    let seeded = count_particles(scene).map_err(input)?.total();
    let mut first = MemoryEstimate::default();
    let per_particle = match spec.method {
        Method::Sph => landslide_sph::estimate::BYTES_PER_PARTICLE,
        Method::Mpm => landslide_mpm::estimate::BYTES_PER_POINT,
    };
    first.add("particles", seeded as f64, per_particle);
    first.check(&limits).map_err(|e| too_large(scene, e))?;
    let store = seed_particles(scene).map_err(input)?;
    let estimate = match spec.method {
        Method::Sph => landslide_sph::estimate::memory(scene, store.len()),
        Method::Mpm => landslide_mpm::estimate::memory(scene, &store),
    }
    .map_err(input)?;
    estimate.check(&limits).map_err(|e| too_large(scene, e))?;
    let solver: Box<dyn Solver<D>> = match spec.method {
        Method::Sph => Box::new(landslide_sph::Sph::<D>::new(scene, store).map_err(input)?),
        Method::Mpm => Box::new(landslide_mpm::Mpm::<D>::new(scene, store).map_err(input)?),
    };
    let dt0 = solver.stable_dt();
    if dt0.is_finite() && dt0 > 0.0 {
        check_steps(scene.end_time, dt0, solver.store().len(), &limits)
            .map_err(|e| too_large(scene, e))?;
    }
    let write_vtk = scene.output.vtk && !spec.no_vtk;
    check_outputs(scene, solver.store().len(), write_vtk, &limits)
        .map_err(|e| too_large(scene, e))?;
    Ok(solver)
}

fn run_scene<const D: usize>(
    scene: &Scene<D>,
    text: &str,
    spec: &RunSpec,
    out: &Path,
    resume: Option<&Checkpoint>,
) -> Result<RunSummary, CliError> {
    rayon::scope(|_| run_scene_on_worker(scene, text, spec, out, resume))
}

fn run_scene_on_worker<const D: usize>(
    scene: &Scene<D>,
    text: &str,
    spec: &RunSpec,
    out: &Path,
    resume: Option<&Checkpoint>,
) -> Result<RunSummary, CliError> {
    let (_lock, warning) = RunLock::acquire(out).map_err(|e| match e {
        LockError::Busy { .. } => CliError::Input(e.to_string()),
        LockError::Io { .. } => CliError::Output(e.to_string()),
    })?;
    if let Some(w) = warning {
        eprintln!("warning: {w}");
    }
    // The scene beside its results: `plot` and `compare` draw its walls and terrain from it.
    let scene_copy = RunFolder::new(out).scene();
    let pretty = serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .and_then(|v| serde_json::to_string_pretty(&v).ok())
        .unwrap_or_else(|| text.to_string());
    std::fs::write(&scene_copy, pretty)
        .map_err(|e| CliError::Output(format!("{}: {e}", scene_copy.display())))?;
    let mut solver = build_solver(scene, spec)?;
    if let Some(c) = resume {
        restore_solver(solver.as_mut(), c)
            .map_err(|e| CliError::Input(format!("{}: {e}", out.display())))?;
    }
    let options = RunOptions {
        out_dir: out.to_path_buf(),
        write_vtk: scene.output.vtk && !spec.no_vtk,
    };
    let identity = Identity {
        build: build_id(),
        scene_text: text.to_string(),
        scene_label: scene.file_label.clone(),
    };
    let control = Control {
        interrupt: crate::interrupt::flag(),
        checkpoint_every: Some(
            spec.checkpoint_every
                .unwrap_or(scene.end_time / DEFAULT_CHECKPOINTS),
        ),
        identity: Some(&identity),
        resume,
    };
    let result = if spec.quiet {
        driver::run_controlled(scene, solver.as_mut(), &options, &mut |_| {}, &control)
    } else {
        eprintln!(
            "landslide: {} ({}, {}D): {} particles, end time {} s -> {}",
            scene.name,
            spec.method.name(),
            D,
            solver.store().len(),
            scene.end_time,
            out.display()
        );
        let mut reporter = Reporter::new();
        let result = driver::run_controlled(
            scene,
            solver.as_mut(),
            &options,
            &mut |p| reporter.update(p),
            &control,
        );
        reporter.finish();
        result
    };
    let summary = result.map_err(|e| match e {
        DriverError::Scene(s) => CliError::Input(s.to_string()),
        DriverError::Output(o) => CliError::Output(o.to_string()),
    })?;
    let particles = Particles::from_store(solver.store());
    let title = format!("{} ({}, {}D)", summary.scene, summary.method, D);
    // A plot that cannot be drawn is reported but does not change the run's outcome.
    if let Err(e) = draw_run_plots(out, &title, D, scene.dp, Some(&particles)) {
        eprintln!("warning: {e}");
    }
    Ok(summary)
}

fn print_summary(s: &RunSummary, out: &Path) {
    let opt = |v: Option<f64>| {
        v.map(|x| format!("{x:.4} m"))
            .unwrap_or_else(|| "n/a".into())
    };
    say!(
        "{} ({}, {}D): {} particles, {} steps, t = {:.4} s in {:.2} s wall ({:.3} M particle-steps/s, {} threads)",
        s.scene,
        s.method,
        s.dimension,
        s.particles,
        s.steps,
        s.simulated_time_s,
        s.wall_time_s,
        s.particle_steps_per_s / 1e6,
        s.threads
    );
    say!("stop: {}", s.stop_reason);
    say!(
        "runout {}, front {}, peak speed {:.4} m/s at {:.4} s (peak particle speed {:.4} m/s), sliding time {:.4} s",
        opt(s.runout_m),
        opt(s.front_position_m),
        s.peak_speed_m_s,
        s.peak_speed_time_s,
        s.peak_particle_speed_m_s,
        s.sliding_time_s
    );
    say!("particles lost: {}", s.particles_lost);
    say!("run folder: {}", out.display());
}

/// `landslide plot RUN_DIR`: redraw the plots from the files of a run folder.
pub fn plot_command(run_dir: &Path) -> Result<(), CliError> {
    let folder = RunFolder::new(run_dir);
    let summary = RunSummary::read(folder.summary()).map_err(|e| CliError::Input(e.to_string()))?;
    let title = format!(
        "{} ({}, {}D)",
        summary.scene, summary.method, summary.dimension
    );
    let particles = if folder.pvd().is_file() {
        let entries = Collection::read(folder.pvd()).map_err(|e| CliError::Input(e.to_string()))?;
        match entries.last() {
            Some((_, file)) => {
                let snap = read_snapshot(file).map_err(|e| CliError::Input(e.to_string()))?;
                Some(
                    Particles::from_snapshot(&snap, summary.dimension)
                        .map_err(|e| CliError::Input(format!("{}: {e}", file.display())))?,
                )
            }
            None => None,
        }
    } else {
        None
    };
    if particles.is_none() {
        eprintln!(
            "note: no VTK snapshot in {}: drawing the time series only",
            run_dir.display()
        );
    }
    let written = draw_run_plots(
        run_dir,
        &title,
        summary.dimension,
        summary.dp_m,
        particles.as_ref(),
    )
    .map_err(CliError::Output)?;
    for w in written {
        say!("{}", w.display());
    }
    Ok(())
}
