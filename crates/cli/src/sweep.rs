//! `landslide sweep SWEEP.json` runs a parametric design (see `landslide_report::study` for
//! the sweep file: a base scene, factors written at JSON paths, one row of level numbers per
//! run); `landslide sweep merge DIR...` joins the shards and analyses them.
//!
//! # Running
//!
//! Every run is the base scene with its factor levels applied (`SweepFile::apply_run`), then
//! `--dp` / `--end-time` if given. All runs are checked before the first one starts, so a
//! misspelt path fails at once (exit 2). The runs of this shard go to `--jobs J` workers
//! (default: one per core); each worker runs one scene at a time on `max(1, cores / J)`
//! threads, because independent runs scale better than threads inside a small run.
//!
//! A sweep survives interruption: a run whose folder already holds a finished `row.json`
//! (completed or failed, same method, factor values and scene) is skipped, so running the same
//! command again continues where it stopped; a run that blows up or cannot start is recorded
//! as a row and the sweep goes on; SIGINT/SIGTERM stop the runs in flight after their step
//! (their rows say "interrupted" and they run again next time) and start no new one (exit
//! 130/143); `sweep merge` lists the runs missing from the folders it is given.
//!
//! A shard `K/N` (1-based) takes the runs `k` (0-based) with `k mod N = K − 1`: round robin,
//! so shards get a similar mix of cheap and costly runs. Without `--shard`, a Slurm job array
//! task is its own shard: `K = (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP + 1`,
//! `N = SLURM_ARRAY_TASK_COUNT` (see `benchmarks/slurm/`).
//!
//! ```text
//! <out>/sweep.json             the design (identical in every shard; merge checks it)
//! <out>/run-03/                a full run folder (summary.json, series.csv, …, PNGs)
//! <out>/run-03/scene.json      the scene that ran
//! <out>/run-03/row.json        the run's row: levels, values, status, responses
//! <out>/shard-1-of-2.csv       the rows of this shard
//! ```
//!
//! # Merging
//!
//! `merge` reads `sweep.json` and every `*/row.json` of the folders given (shards may share
//! one folder or have their own), and writes `runs.csv`, `sweep.md` (the runs table, then for
//! each response the range analysis `K_i`, `R` and the variance analysis `SS`, dof, `F`,
//! computed by `landslide_report::study::analyse`, with the paper's values beside ours when
//! the reference file has them), `analysis.json` and `factor_ranges.png`. The responses are
//! the front runout `runout_m` (paper 002's "sliding distance") and the peak mass-weighted
//! mean speed `peak_speed_m_s` (its "maximum velocity").

use crate::figures::{self, BarPanel};
use crate::numfmt::{sig, sig_opt};
use crate::reference::{find_reference, Reference};
use crate::run::{run_file, Method, RunSpec};
use crate::{cases, CliError};
use clap::{Args, Subcommand};
use landslide_core::output::summary::StopKind;
use landslide_core::validate::{parse_scene_str, SceneSource};
use landslide_report::study::{Analysis, FDenominator, StudyError, SweepFile};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The sweep file (JSON: name, base scene, factors, runs).
    #[arg(required = true, value_name = "SWEEP.json")]
    pub sweep: Option<PathBuf>,
    /// Discretisation.
    #[arg(long, value_enum, default_value_t = Method::Sph)]
    pub method: Method,
    /// Run only shard K of N (1-based): the runs k (0-based) with k mod N = K−1. Default:
    /// SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT when set (a job-array task), else all runs.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Output folder [default: runs/<sweep name>-<method>].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Runs at a time [default: the number of cores]; each gets max(1, cores/J) threads.
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// Override every run's particle spacing dp (m).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub dp: Option<f64>,
    /// Override every run's end time (s).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub end_time: Option<f64>,
    /// Run even when a run's estimated memory, wall time or output volume is beyond this
    /// machine's limits.
    #[arg(long)]
    pub allow_large: bool,
    /// Do not write VTK snapshots.
    #[arg(long)]
    pub no_vtk: bool,
}

#[derive(Subcommand, Debug)]
pub enum SweepCommand {
    /// Join shard folders: runs table (markdown + CSV), range and variance analysis, PNG of
    /// the factor ranges.
    Merge(MergeArgs),
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Output folders of `landslide sweep` (one per shard, or one shared folder).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Where to write the merged tables [default: the first DIR].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Reference file with the paper's tables [default: benchmarks/reference/<sweep name>.json].
    #[arg(long, value_name = "FILE")]
    pub reference: Option<PathBuf>,
    /// Significance level of the critical F value.
    #[arg(long, default_value_t = 0.05)]
    pub alpha: f64,
}

/// Which runs of the design one invocation does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based.
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parse `K/N` with `1 ≤ K ≤ N`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let bad =
            || format!("--shard: expected K/N with whole numbers 1 ≤ K ≤ N (e.g. 2/4), got {s:?}");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { index: k, count: n })
    }

    /// From a Slurm job array task's environment; `None` when not in an array task.
    pub fn from_slurm(get: impl Fn(&str) -> Option<String>) -> Result<Option<Self>, String> {
        let id = get("SLURM_ARRAY_TASK_ID");
        let count = get("SLURM_ARRAY_TASK_COUNT");
        let (id, count) = match (id, count) {
            (None, None) => return Ok(None),
            (Some(i), Some(c)) => (i, c),
            (Some(_), None) => return Err(
                "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not: pass --shard K/N"
                    .into(),
            ),
            (None, Some(_)) => return Err(
                "SLURM_ARRAY_TASK_COUNT is set but SLURM_ARRAY_TASK_ID is not: pass --shard K/N"
                    .into(),
            ),
        };
        let num = |name: &str, v: &str| -> Result<usize, String> {
            v.trim()
                .parse()
                .map_err(|_| format!("{name}: expected a whole number, got {v:?}"))
        };
        let id = num("SLURM_ARRAY_TASK_ID", &id)?;
        let count = num("SLURM_ARRAY_TASK_COUNT", &count)?;
        let min = match get("SLURM_ARRAY_TASK_MIN") {
            Some(v) => num("SLURM_ARRAY_TASK_MIN", &v)?,
            None => 0,
        };
        let step = match get("SLURM_ARRAY_TASK_STEP") {
            Some(v) => num("SLURM_ARRAY_TASK_STEP", &v)?.max(1),
            None => 1,
        };
        if count == 0 || id < min || (id - min) % step != 0 || (id - min) / step >= count {
            return Err(format!(
                "SLURM_ARRAY_TASK_ID={id} is not one of the SLURM_ARRAY_TASK_COUNT={count} tasks \
                 (min {min}, step {step}): pass --shard K/N"
            ));
        }
        Ok(Some(Shard {
            index: (id - min) / step + 1,
            count,
        }))
    }

    /// 0-based run indices of this shard.
    pub fn runs(&self, total: usize) -> Vec<usize> {
        (0..total)
            .filter(|k| k % self.count == self.index - 1)
            .collect()
    }
}

/// One run's row (`row.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub sweep: String,
    pub method: String,
    /// 1-based run number of the design.
    pub run: usize,
    pub label: String,
    pub levels: Vec<usize>,
    pub values: Vec<f64>,
    /// `completed`, `failed` (the solver stopped it: blow-up) or `error` (no run).
    pub status: String,
    pub message: String,
    pub runout_m: Option<f64>,
    pub peak_speed_m_s: Option<f64>,
    pub peak_speed_time_s: Option<f64>,
    pub sliding_time_s: Option<f64>,
    pub wall_time_s: Option<f64>,
    pub particles: Option<usize>,
    pub steps: Option<u64>,
}

impl Row {
    fn response(&self, key: &str) -> Option<f64> {
        if self.status != "completed" {
            return None;
        }
        match key {
            "runout_m" => self.runout_m,
            "peak_speed_m_s" => self.peak_speed_m_s,
            _ => None,
        }
        .filter(|x| x.is_finite())
    }
}

/// The responses analysed, with the keys paper 002's tables use in the reference file
/// (`benchmarks/reference/mediterranean-l25.json`: `table3`, `table4_paper`, `table5_paper`
/// by `paper_key`, `ranking_paper` by `ranking_key`).
struct Response {
    key: &'static str,
    title: &'static str,
    unit: &'static str,
    paper_key: &'static str,
    ranking_key: &'static str,
}

const RESPONSES: [Response; 2] = [
    Response {
        key: "runout_m",
        title: "Sliding distance (front runout)",
        unit: "m",
        paper_key: "sliding_distance_m",
        ranking_key: "sliding_distance",
    },
    Response {
        key: "peak_speed_m_s",
        title: "Maximum velocity (peak mass-weighted mean speed)",
        unit: "m/s",
        paper_key: "max_velocity_m_s",
        ranking_key: "max_velocity",
    },
];

fn input(m: impl Into<String>) -> CliError {
    CliError::Input(m.into())
}

fn output(path: &Path, e: impl std::fmt::Display) -> CliError {
    CliError::Output(format!("{}: {e}", path.display()))
}

/// Write a file through a temporary name and a rename, so a reader (or another shard
/// writing the same file) never sees it half-written.
fn write_atomic(path: &Path, text: &str) -> Result<(), CliError> {
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    std::fs::write(&tmp, text).map_err(|e| output(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| output(path, e))
}

/// Read and check a sweep file: errors name the file and the JSON path.
pub fn read_sweep(path: &Path) -> Result<SweepFile, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("{}: cannot read: {e}", path.display())))?;
    SweepFile::parse(&text).map_err(|e| input(format!("{}: {e}", path.display())))
}

/// The base scene: a path relative to the sweep file (with or without `.json`), else a
/// shipped case. Returns its JSON and the directory its relative paths resolve against.
fn load_base(sweep_path: &Path, sweep: &SweepFile) -> Result<(Value, String, PathBuf), CliError> {
    let dir = sweep_path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let candidates = [
        dir.join(&sweep.base),
        dir.join(format!("{}.json", sweep.base)),
    ];
    let (text, label, base_dir) = match candidates.iter().find(|p| p.is_file()) {
        Some(p) => (
            std::fs::read_to_string(p).map_err(|e| input(format!("{}: cannot read: {e}", p.display())))?,
            p.display().to_string(),
            p.parent().unwrap_or(Path::new(".")).to_path_buf(),
        ),
        None => match cases::find(&sweep.base) {
            Some(c) => (c.text.to_string(), c.path.to_string(), cases::base_dir()),
            None => {
                return Err(input(format!(
                    "{}: base: {:?} is neither a scene file next to the sweep file nor a shipped case (cases: {})",
                    sweep_path.display(),
                    sweep.base,
                    cases::names().join(", ")
                )))
            }
        },
    };
    let v: Value =
        serde_json::from_str(&text).map_err(|e| input(format!("{label}: not JSON: {e}")))?;
    Ok((v, label, base_dir))
}

/// Where in the sweep file a scene path comes from (for error messages).
fn origin_of(sweep: &SweepFile, scene_path: &str) -> String {
    for (j, f) in sweep.factors.iter().enumerate() {
        if let Some(t) = f.targets.iter().position(|t| t.path == scene_path) {
            return format!("factors[{j}].targets[{t}].path");
        }
        if let Some(i) = f
            .level_overrides
            .iter()
            .position(|m| m.contains_key(scene_path))
        {
            return format!("factors[{j}].level_overrides[{i}].{scene_path}");
        }
    }
    "factors".into()
}

/// One run's scene as JSON, with the overrides applied.
fn run_scene_value(
    sweep_path: &Path,
    sweep: &SweepFile,
    base: &Value,
    k: usize,
    args: &SweepArgs,
) -> Result<Value, CliError> {
    let mut scene = sweep.apply_run(base, k).map_err(|e: StudyError| {
        input(format!(
            "{}: {}: {}: {}",
            sweep_path.display(),
            origin_of(sweep, &e.path),
            e.path,
            e.message
        ))
    })?;
    if let Some(obj) = scene.as_object_mut() {
        if let Some(dp) = args.dp {
            obj.insert("dp".into(), serde_json::json!(dp));
        }
        if let Some(t) = args.end_time {
            obj.insert("end_time".into(), serde_json::json!(t));
        }
    }
    Ok(scene)
}

/// `landslide sweep …`
pub fn sweep(args: &SweepArgs) -> Result<ExitCode, CliError> {
    match &args.command {
        Some(SweepCommand::Merge(m)) => merge(m).map(|()| ExitCode::SUCCESS),
        None => run_sweep(args),
    }
}

fn run_sweep(args: &SweepArgs) -> Result<ExitCode, CliError> {
    let sweep_path = args
        .sweep
        .as_deref()
        .ok_or_else(|| input("sweep: expected a sweep file"))?;
    // The shard is checked first: it is the cheapest mistake to report.
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(input)?,
        None => Shard::from_slurm(|k| std::env::var(k).ok())
            .map_err(input)?
            .unwrap_or(Shard::ALL),
    };
    crate::run::check_overrides(args.dp, args.end_time)?;
    if args.jobs == Some(0) {
        return Err(input("--jobs: expected at least 1"));
    }
    let sweep = read_sweep(sweep_path)?;
    let (base, base_label, base_dir) = load_base(sweep_path, &sweep)?;
    // Check every run of the design before starting any.
    let mut scenes = Vec::with_capacity(sweep.runs.len());
    for k in 0..sweep.runs.len() {
        let value = run_scene_value(sweep_path, &sweep, &base, k, args)?;
        let source = SceneSource::new(
            format!(
                "{} {} (base {base_label})",
                sweep_path.display(),
                sweep.run_label(k)
            ),
            &base_dir,
        );
        let file =
            parse_scene_str(&value.to_string(), &source).map_err(|e| input(e.to_string()))?;
        file.validate_any(&source)
            .map_err(|e| input(e.to_string()))?;
        scenes.push((value, file, source));
    }
    let out = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("runs").join(format!("{}-{}", sweep.name, args.method.name()))
    });
    std::fs::create_dir_all(&out).map_err(|e| output(&out, e))?;
    let design = serde_json::to_string_pretty(&sweep).map_err(|e| output(&out, e))?;
    write_atomic(&out.join("sweep.json"), &(design + "\n"))?;

    let mine = shard.runs(sweep.runs.len());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = args.jobs.unwrap_or(cores).clamp(1, mine.len().max(1));
    let threads = (cores / jobs).max(1);
    eprintln!(
        "sweep {}: shard {}/{}: {} of {} runs through {}, {jobs} at a time on {threads} thread(s) each -> {}",
        sweep.name,
        shard.index,
        shard.count,
        mine.len(),
        sweep.runs.len(),
        args.method.name(),
        out.display()
    );
    let spec = RunSpec {
        method: args.method,
        no_vtk: args.no_vtk,
        quiet: true,
        allow_large: args.allow_large,
        checkpoint_every: None,
    };
    crate::interrupt::install()
        .map_err(|e| CliError::Output(format!("cannot install the signal handlers: {e}")))?;
    let next = AtomicUsize::new(0);
    let rows: Mutex<Vec<Row>> = Mutex::new(Vec::new());
    let fatal: Mutex<Option<CliError>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| {
                let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
                    Ok(p) => p,
                    Err(e) => {
                        *fatal.lock().expect("lock") =
                            Some(CliError::Output(format!("thread pool: {e}")));
                        return;
                    }
                };
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&k) = mine.get(i) else { break };
                    if fatal.lock().expect("lock").is_some() || crate::interrupt::signal().is_some()
                    {
                        break;
                    }
                    let (value, file, source) = &scenes[k];
                    match pool.install(|| one_run(&sweep, k, value, file, source, &spec, &out)) {
                        Ok(row) => {
                            say!("{}", row_line(&row, i + 1, mine.len()));
                            rows.lock().expect("lock").push(row);
                        }
                        Err(e) => {
                            *fatal.lock().expect("lock") = Some(e);
                            break;
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = fatal.into_inner().expect("lock") {
        return Err(e);
    }
    let mut rows = rows.into_inner().expect("lock");
    rows.sort_by_key(|r| r.run);
    let csv_path = out.join(format!("shard-{}-of-{}.csv", shard.index, shard.count));
    write_atomic(&csv_path, &rows_csv(&sweep, &rows))?;
    say!("{}", csv_path.display());
    if let Some(sig) = crate::interrupt::signal() {
        eprintln!(
            "interrupted: {} of {} runs of this shard finished; run the same command again to continue (finished runs are skipped)",
            rows.iter().filter(|r| r.status != "interrupted").count(),
            mine.len()
        );
        return Ok(ExitCode::from((128 + sig) as u8));
    }
    let failed = rows.iter().filter(|r| r.status != "completed").count();
    if failed > 0 {
        eprintln!("{failed} run(s) did not complete: see their row.json");
        return Ok(ExitCode::from(3));
    }
    Ok(ExitCode::SUCCESS)
}

/// Run `k` (0-based) into `<out>/<label>/` and write its row. Only output errors are fatal;
/// a run that blows up or cannot start is a row with its status.
fn one_run(
    sweep: &SweepFile,
    k: usize,
    value: &Value,
    file: &landslide_core::scene::SceneFile,
    source: &SceneSource,
    spec: &RunSpec,
    out: &Path,
) -> Result<Row, CliError> {
    let label = sweep.run_label(k);
    let dir = out.join(&label);
    if let Some(done) = finished_row(&dir, sweep, k, value, spec) {
        return Ok(done);
    }
    std::fs::create_dir_all(&dir).map_err(|e| output(&dir, e))?;
    let scene_text = serde_json::to_string_pretty(value).map_err(|e| output(&dir, e))?;
    write_atomic(&dir.join("scene.json"), &(scene_text + "\n"))?;
    let mut row = Row {
        sweep: sweep.name.clone(),
        method: spec.method.name().to_string(),
        run: k + 1,
        label,
        levels: sweep.runs[k].clone(),
        values: sweep.run_values(k).map_err(|e| input(e.to_string()))?,
        status: "error".into(),
        message: String::new(),
        runout_m: None,
        peak_speed_m_s: None,
        peak_speed_time_s: None,
        sliding_time_s: None,
        wall_time_s: None,
        particles: None,
        steps: None,
    };
    let text = value.to_string();
    match run_file(file, source, &text, spec, &dir) {
        Ok(s) => {
            row.status = match s.stopped_by {
                StopKind::Interrupted => "interrupted",
                _ if s.failed => "failed",
                _ => "completed",
            }
            .into();
            row.message = s.stop_reason.clone();
            row.runout_m = s.runout_m;
            row.peak_speed_m_s = Some(s.peak_speed_m_s);
            row.peak_speed_time_s = Some(s.peak_speed_time_s);
            row.sliding_time_s = Some(s.sliding_time_s);
            row.wall_time_s = Some(s.wall_time_s);
            row.particles = Some(s.particles);
            row.steps = Some(s.steps);
        }
        Err(CliError::Input(m)) => row.message = m,
        Err(e) => return Err(e),
    }
    let text = serde_json::to_string_pretty(&row).map_err(|e| output(&dir, e))?;
    write_atomic(&dir.join("row.json"), &(text + "\n"))?;
    Ok(row)
}

/// The row of a run that already finished in `dir` (completed or failed, with the same method,
/// factor values and scene, overrides included): a sweep started again skips it. An
/// interrupted or unreadable run is run again.
fn finished_row(
    dir: &Path,
    sweep: &SweepFile,
    k: usize,
    scene: &Value,
    spec: &RunSpec,
) -> Option<Row> {
    let text = std::fs::read_to_string(dir.join("row.json")).ok()?;
    let row: Row = serde_json::from_str(&text).ok()?;
    let ran: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("scene.json")).ok()?).ok()?;
    let same = row.method == spec.method.name()
        && row.run == k + 1
        && sweep.run_values(k).ok().as_ref() == Some(&row.values)
        && &ran == scene;
    (same && matches!(row.status.as_str(), "completed" | "failed")).then_some(row)
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

fn row_line(r: &Row, i: usize, n: usize) -> String {
    let f = |v: Option<f64>| sig_opt(v);
    format!(
        "[{i}/{n}] {} {}: runout {} m, peak speed {} m/s, {} s wall{}",
        r.label,
        r.status,
        f(r.runout_m),
        f(r.peak_speed_m_s),
        f(r.wall_time_s),
        if r.status == "completed" {
            String::new()
        } else {
            format!(" ({})", r.message)
        }
    )
}

/// Quote a CSV field when it needs it (RFC 4180).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The runs as CSV: run, label, the factor values, status and responses (numbers in
/// shortest round-trip form, so reading them back gives the same values).
pub fn rows_csv(sweep: &SweepFile, rows: &[Row]) -> String {
    let mut s = String::from("run,label,");
    for f in &sweep.factors {
        s.push_str(&csv_field(&f.name));
        s.push(',');
    }
    s.push_str("method,status,runout_m,peak_speed_m_s,peak_speed_time_s,sliding_time_s,wall_time_s,particles,steps,message\n");
    for r in rows {
        let _ = write!(s, "{},{},", r.run, r.label);
        for v in &r.values {
            let _ = write!(s, "{v},");
        }
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{}",
            r.method,
            r.status,
            opt(r.runout_m),
            opt(r.peak_speed_m_s),
            opt(r.peak_speed_time_s),
            opt(r.sliding_time_s),
            opt(r.wall_time_s),
            r.particles.map(|x| x.to_string()).unwrap_or_default(),
            r.steps.map(|x| x.to_string()).unwrap_or_default(),
            csv_field(&r.message)
        );
    }
    s
}

/// Merged rows by 1-based run number, with the file each came from.
type Rows = BTreeMap<usize, (PathBuf, Row)>;

/// Rows of the folders, checked against the design; one row per run at most.
fn collect_rows(dirs: &[PathBuf]) -> Result<(SweepFile, Rows), CliError> {
    let mut design: Option<(PathBuf, SweepFile)> = None;
    let mut rows = Rows::new();
    let mut seen_dirs: Vec<PathBuf> = Vec::new();
    for dir in dirs {
        let canon = dir
            .canonicalize()
            .map_err(|e| input(format!("{}: {e}", dir.display())))?;
        if seen_dirs.contains(&canon) {
            continue;
        }
        seen_dirs.push(canon);
        let sweep_path = dir.join("sweep.json");
        if !sweep_path.is_file() {
            return Err(input(format!(
                "{}: no sweep.json: not an output folder of `landslide sweep`",
                dir.display()
            )));
        }
        let sweep = read_sweep(&sweep_path)?;
        match &design {
            None => design = Some((sweep_path.clone(), sweep.clone())),
            Some((first, d)) if *d != sweep => {
                return Err(input(format!(
                    "{}: not the same design as {}: merge shards of one sweep only",
                    sweep_path.display(),
                    first.display()
                )))
            }
            Some(_) => {}
        }
        let sweep = &design.as_ref().expect("set above").1;
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|e| input(format!("{}: {e}", dir.display())))?
            .flatten()
            .map(|e| e.path().join("row.json"))
            .filter(|p| p.is_file())
            .collect();
        entries.sort();
        for path in entries {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| input(format!("{}: {e}", path.display())))?;
            let mut de = serde_json::Deserializer::from_str(&text);
            let row: Row = serde::Deserialize::deserialize(&mut de)
                .map_err(|e| input(format!("{}: {e}", path.display())))?;
            if row.sweep != sweep.name {
                return Err(input(format!(
                    "{}: sweep: expected {:?}, got {:?}",
                    path.display(),
                    sweep.name,
                    row.sweep
                )));
            }
            if row.run == 0 || row.run > sweep.runs.len() || row.levels != sweep.runs[row.run - 1] {
                return Err(input(format!(
                    "{}: run {} with levels {:?} is not a run of the design in sweep.json",
                    path.display(),
                    row.run,
                    row.levels
                )));
            }
            if let Some((_, first)) = rows.values().next() {
                if first.method != row.method {
                    return Err(input(format!(
                        "{}: method: expected {:?} like the other rows, got {:?}",
                        path.display(),
                        first.method,
                        row.method
                    )));
                }
            }
            match rows.get(&row.run) {
                Some((p, r)) if *r != row => {
                    return Err(input(format!(
                        "{}: run {} is also in {} with other results: merge each run once",
                        path.display(),
                        row.run,
                        p.display()
                    )))
                }
                Some(_) => {}
                None => {
                    rows.insert(row.run, (path, row));
                }
            }
        }
    }
    let (_, sweep) = design.ok_or_else(|| input("merge: expected at least one folder"))?;
    Ok((sweep, rows))
}

/// A paper table row as numbers: `reference[table][response][key]`.
fn paper_numbers(
    reference: Option<&Value>,
    table: &str,
    response: &str,
    key: &str,
) -> Option<Vec<Value>> {
    reference?
        .get(table)?
        .get(response)?
        .get(key)?
        .as_array()
        .cloned()
}

/// Index of our factor `j` in the paper's factor list (by name; same order when the
/// reference lists no names).
fn paper_index(reference: Option<&Value>, sweep: &SweepFile, j: usize) -> Option<usize> {
    match reference
        .and_then(|r| r.get("factors"))
        .and_then(Value::as_array)
    {
        Some(names) => names
            .iter()
            .position(|n| n.as_str() == Some(sweep.factors[j].name.as_str())),
        None => Some(j),
    }
}

fn num_text(v: Option<&Value>) -> String {
    v.and_then(Value::as_f64)
        .map_or("–".into(), |x| format!("{x}"))
}

/// The paper's per-run values of a response (`table3[k][paper_key]`), when the table has
/// exactly one row per run of the design.
fn paper_runs(reference: Option<&Value>, n: usize, paper_key: &str) -> Option<Vec<Option<f64>>> {
    let rows = reference?.get("table3")?.as_array()?;
    (rows.len() == n).then(|| {
        rows.iter()
            .map(|r| r.get(paper_key).and_then(Value::as_f64))
            .collect()
    })
}

fn analysis_md(
    md: &mut String,
    sweep: &SweepFile,
    resp: &Response,
    a: &Analysis,
    reference: Option<&Value>,
) {
    let levels = sweep
        .factors
        .iter()
        .map(|f| f.levels.len())
        .max()
        .unwrap_or(0);
    let pk = paper_numbers(reference, "table4_paper", resp.paper_key, "K");
    let pr = paper_numbers(reference, "table4_paper", resp.paper_key, "range");
    let has_paper = pk.is_some() || pr.is_some();
    let _ = writeln!(md, "### {}: range analysis\n", resp.title);
    let _ = writeln!(
        md,
        "K_i = mean {} over the runs with the factor at level i; range R = max K − min K.{}\n",
        resp.key,
        if has_paper {
            " Paper values: the reference's `table4_paper`."
        } else {
            ""
        }
    );
    md.push_str("| factor |");
    for i in 1..=levels {
        let _ = write!(md, " K{i} |");
    }
    md.push_str(" range |");
    if has_paper {
        md.push_str(" paper K | paper range |");
    }
    md.push('\n');
    md.push_str(&"|---".repeat(2 + levels + if has_paper { 2 } else { 0 }));
    md.push_str("|\n");
    for (j, r) in a.ranges.iter().enumerate() {
        let _ = write!(md, "| {} |", r.factor);
        for i in 0..levels {
            let _ = write!(
                md,
                " {} |",
                r.level_means.get(i).map_or("–".into(), |k| sig(*k))
            );
        }
        let _ = write!(md, " {} |", sig(r.range));
        if has_paper {
            let p = paper_index(reference, sweep, j);
            let k = p
                .and_then(|p| pk.as_ref()?.get(p)?.as_array().cloned())
                .map_or("–".into(), |ks| {
                    ks.iter()
                        .map(|v| num_text(Some(v)))
                        .collect::<Vec<_>>()
                        .join(", ")
                });
            let range = num_text(p.and_then(|p| pr.as_ref()?.get(p)));
            let _ = write!(md, " {k} | {range} |");
        }
        md.push('\n');
    }
    let ours = a.ranking();
    let _ = writeln!(md, "\nRanking by range (ours): {}.", ours.join(" > "));
    if let Some(p) = reference
        .and_then(|r| r.get("ranking_paper"))
        .and_then(|r| r.get(resp.ranking_key))
        .and_then(Value::as_array)
    {
        let paper: Vec<String> = p
            .iter()
            .filter_map(Value::as_str)
            .map(String::from)
            .collect();
        let agree = ours.iter().zip(&paper).filter(|(a, b)| a == b).count();
        let _ = writeln!(
            md,
            "Ranking (paper): {}. Same factor at {agree} of {} places{}.",
            paper.join(" > "),
            paper.len().min(ours.len()),
            if ours.first() == paper.first() {
                "; same most influential factor"
            } else {
                "; a different most influential factor"
            }
        );
    }
    let _ = writeln!(md, "\n### {}: variance analysis\n", resp.title);
    let den = match &a.denominator {
        FDenominator::Error { dof } => format!("the residual mean square SS_e/dof_e ({dof} dof)"),
        FDenominator::SmallestFactor { factor, dof } => format!(
            "the smallest factor's mean square ({factor}, {dof} dof), since the factors use every degree of freedom (dof_e = 0), as paper 002 does"
        ),
    };
    // With no residual degree of freedom SS_e is only the round-off of SS_T − Σ SS_j.
    let residual = if a.error_dof == 0 {
        "no residual (dof_e = 0)".to_string()
    } else {
        format!(
            "SS_e = {} with {} dof",
            sig(a.error_sum_of_squares),
            a.error_dof
        )
    };
    let _ = writeln!(
        md,
        "Grand mean {} {}; SS_T = {}, {residual}. F divides by {den}; F crit = F_(1−α)(dof, dof_den) at α = {}, computed for even degrees of freedom only.\n",
        sig(a.grand_mean),
        resp.unit,
        sig(a.total_sum_of_squares),
        a.alpha
    );
    let pss = paper_numbers(reference, "table5_paper", resp.paper_key, "ss");
    let pf = paper_numbers(reference, "table5_paper", resp.paper_key, "f");
    let pfc = reference
        .and_then(|r| {
            r.get("table5_paper")?
                .get(resp.paper_key)?
                .get("f_critical")
        })
        .and_then(Value::as_f64);
    let has_paper = pss.is_some() || pf.is_some();
    md.push_str("| factor | SS | dof | F | F crit |");
    if has_paper {
        md.push_str(" paper SS | paper F | paper F crit |");
    }
    md.push('\n');
    md.push_str(&"|---".repeat(5 + if has_paper { 3 } else { 0 }));
    md.push_str("|\n");
    for (j, v) in a.variance.iter().enumerate() {
        let _ = write!(
            md,
            "| {} | {} | {} | {} | {} |",
            v.factor,
            sig(v.sum_of_squares),
            v.dof,
            sig(v.f_value),
            sig_opt(v.f_critical)
        );
        if has_paper {
            let p = paper_index(reference, sweep, j);
            let _ = write!(
                md,
                " {} | {} | {} |",
                num_text(p.and_then(|p| pss.as_ref()?.get(p))),
                num_text(p.and_then(|p| pf.as_ref()?.get(p))),
                pfc.map_or("–".into(), |x| format!("{x}"))
            );
        }
        md.push('\n');
    }
    md.push('\n');
}

/// The merged report. `analyses[i]` is the analysis of `RESPONSES[i]` or why there is none.
fn merged_md(
    sweep: &SweepFile,
    rows: &Rows,
    analyses: &[Result<Analysis, String>],
    reference: Option<&Reference>,
    dirs: &[PathBuf],
) -> String {
    let raw = reference.map(|r| &r.raw);
    let method = rows.values().next().map_or("?", |(_, r)| r.method.as_str());
    let mut md = String::new();
    let _ = writeln!(md, "# Sweep {} through {method}\n", sweep.name);
    if !sweep.description.is_empty() {
        let _ = writeln!(md, "{}\n", sweep.description);
    }
    let _ = writeln!(
        md,
        "Design: {} runs of {} factors{}; {}an orthogonal array of strength 2. Base scene: `{}`. Merged by `landslide sweep merge` from {}.\n",
        sweep.runs.len(),
        sweep.factors.len(),
        if sweep.source.is_empty() { String::new() } else { format!(" ({})", sweep.source) },
        if sweep.is_orthogonal() { "" } else { "not " },
        sweep.base,
        dirs.iter().map(|d| format!("`{}`", d.display())).collect::<Vec<_>>().join(", ")
    );
    match reference {
        Some(r) => {
            let _ = writeln!(
                md,
                "Paper values: `{}`{}.\n",
                r.path.display(),
                if r.source.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", r.source)
                }
            );
        }
        None => md.push_str("No reference file: our values only.\n\n"),
    }
    md.push_str(
        "Responses: `runout_m`, the front travel F(end) − F(0) of each run's summary.json (paper 002's \
         sliding distance is monitoring point P_A's displacement, see the reference file's notes), and \
         `peak_speed_m_s`, the peak over time of the mass-weighted mean speed.\n\n",
    );
    let inert: Vec<&str> = sweep
        .factors
        .iter()
        .filter(|f| f.is_inert())
        .map(|f| f.name.as_str())
        .collect();
    if !inert.is_empty() {
        let _ = writeln!(
            md,
            "Inert factors (in the design, not in the scene; their range and SS measure the noise): {}.\n",
            inert.join(", ")
        );
    }
    md.push_str("## Runs\n\n| run |");
    for f in &sweep.factors {
        if f.unit.is_empty() || f.unit == "-" {
            let _ = write!(md, " {} |", f.name);
        } else {
            let _ = write!(md, " {} ({}) |", f.name, f.unit);
        }
    }
    let paper: Vec<Option<Vec<Option<f64>>>> = RESPONSES
        .iter()
        .map(|r| paper_runs(raw, sweep.runs.len(), r.paper_key))
        .collect();
    md.push_str(" status |");
    for (r, p) in RESPONSES.iter().zip(&paper) {
        let _ = write!(md, " {} ({}) |", r.key, r.unit);
        if p.is_some() {
            md.push_str(" paper |");
        }
    }
    md.push_str(" wall (s) |\n");
    let cols = 1 + sweep.factors.len() + 1 + RESPONSES.len() + paper.iter().flatten().count() + 1;
    md.push_str(&"|---".repeat(cols));
    md.push_str("|\n");
    let f = |v: Option<f64>| v.filter(|x| x.is_finite()).map_or("–".into(), sig);
    for k in 0..sweep.runs.len() {
        let _ = write!(md, "| {} |", k + 1);
        let values = sweep.run_values(k).unwrap_or_default();
        for v in values {
            let _ = write!(md, " {v} |");
        }
        let row = rows.get(&(k + 1)).map(|(_, r)| r);
        let status = row.map_or("missing".to_string(), |r| {
            if r.status == "completed" {
                r.status.clone()
            } else {
                format!("{}: {}", r.status, r.message.replace('|', "/"))
            }
        });
        let _ = write!(md, " {status} |");
        for (resp, p) in RESPONSES.iter().zip(&paper) {
            let ours = row.and_then(|r| match resp.key {
                "runout_m" => r.runout_m,
                _ => r.peak_speed_m_s,
            });
            let _ = write!(md, " {} |", f(ours));
            if let Some(p) = p {
                let _ = write!(md, " {} |", f(p[k]));
            }
        }
        let _ = writeln!(md, " {} |", f(row.and_then(|r| r.wall_time_s)));
    }
    md.push_str("\n## Analysis\n\n");
    for (resp, a) in RESPONSES.iter().zip(analyses) {
        match a {
            Ok(a) => analysis_md(&mut md, sweep, resp, a, raw),
            Err(why) => {
                let _ = writeln!(md, "### {}\n\nNot analysed: {why}\n", resp.title);
            }
        }
    }
    md.push_str("![factor ranges](factor_ranges.png)\n");
    md
}

/// `landslide sweep merge DIR...`
pub fn merge(args: &MergeArgs) -> Result<(), CliError> {
    if !(args.alpha > 0.0 && args.alpha < 1.0) {
        return Err(input(format!(
            "--alpha: expected 0 < alpha < 1, got {}",
            args.alpha
        )));
    }
    let (sweep, rows) = collect_rows(&args.dirs)?;
    let reference = match &args.reference {
        Some(p) => Some(Reference::read(p)?),
        None => find_reference(&sweep.name)
            .map(|p| Reference::read(&p))
            .transpose()?,
    };
    let missing: Vec<String> = (1..=sweep.runs.len())
        .filter(|k| !rows.contains_key(k))
        .map(|k| sweep.run_label(k - 1))
        .collect();
    if !missing.is_empty() {
        eprintln!(
            "warning: {} of {} runs missing ({}): merge every shard's folder for the analysis",
            missing.len(),
            sweep.runs.len(),
            missing.join(", ")
        );
    }
    let analyses: Vec<Result<Analysis, String>> = RESPONSES
        .iter()
        .map(|resp| {
            let values: Option<Vec<f64>> = (1..=sweep.runs.len())
                .map(|k| rows.get(&k).and_then(|(_, r)| r.response(resp.key)))
                .collect();
            match values {
                None if !missing.is_empty() => Err(format!("{} run(s) missing", missing.len())),
                None => Err("some runs did not complete, and the analysis needs every run".into()),
                Some(v) => sweep
                    .analyse(resp.key, &v, args.alpha)
                    .map_err(|e| e.to_string()),
            }
        })
        .collect();
    let out = args.out.clone().unwrap_or_else(|| args.dirs[0].clone());
    std::fs::create_dir_all(&out).map_err(|e| output(&out, e))?;
    let all_rows: Vec<Row> = rows.values().map(|(_, r)| r.clone()).collect();
    let csv = out.join("runs.csv");
    write_atomic(&csv, &rows_csv(&sweep, &all_rows))?;
    let ok: BTreeMap<&str, &Analysis> = RESPONSES
        .iter()
        .zip(&analyses)
        .filter_map(|(r, a)| Some((r.key, a.as_ref().ok()?)))
        .collect();
    let json = out.join("analysis.json");
    write_atomic(
        &json,
        &(serde_json::to_string_pretty(&ok).map_err(|e| output(&json, e))? + "\n"),
    )?;
    let md_path = out.join("sweep.md");
    write_atomic(
        &md_path,
        &merged_md(&sweep, &rows, &analyses, reference.as_ref(), &args.dirs),
    )?;
    let png = out.join("factor_ranges.png");
    let raw = reference.as_ref().map(|r| &r.raw);
    let panels: Vec<BarPanel> = RESPONSES
        .iter()
        .zip(&analyses)
        .filter_map(|(resp, a)| {
            let a = a.as_ref().ok()?;
            let method = rows.values().next().map_or("?", |(_, r)| r.method.as_str());
            let mut series = vec![(
                format!("ours ({method})"),
                a.ranges.iter().map(|r| r.range).collect::<Vec<f64>>(),
            )];
            if let Some(pr) = paper_numbers(raw, "table4_paper", resp.paper_key, "range") {
                series.push((
                    "paper".to_string(),
                    (0..sweep.factors.len())
                        .map(|j| {
                            paper_index(raw, &sweep, j)
                                .and_then(|p| pr.get(p)?.as_f64())
                                .unwrap_or(f64::NAN)
                        })
                        .collect(),
                ));
            }
            Some(BarPanel {
                title: format!("{}: range of the level means K", resp.title),
                y_label: format!("range ({})", resp.unit),
                categories: sweep.factor_names(),
                series,
            })
        })
        .collect();
    if panels.is_empty() {
        eprintln!("note: no complete response, so no {}", png.display());
    } else {
        figures::grouped_bars(&panels, &format!("{}: factor ranges", sweep.name), &png)
            .map_err(CliError::Output)?;
        say!("{}", png.display());
    }
    say!("{}", csv.display());
    say!("{}", md_path.display());
    say!("{}", json.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_specs() {
        assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
        for bad in ["0/2", "3/2", "1/0", "a/b", "2", "1/2/3", "-1/2", ""] {
            let e = Shard::parse(bad).unwrap_err();
            assert!(e.starts_with("--shard: expected K/N"), "{bad}: {e}");
        }
        // Round robin: 5 runs over 2 shards.
        assert_eq!(Shard { index: 1, count: 2 }.runs(5), vec![0, 2, 4]);
        assert_eq!(Shard { index: 2, count: 2 }.runs(5), vec![1, 3]);
        assert_eq!(Shard::ALL.runs(3), vec![0, 1, 2]);
    }

    #[test]
    fn slurm_array_environment() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                pairs
                    .iter()
                    .find(|(a, _)| *a == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        assert_eq!(Shard::from_slurm(env(&[])).unwrap(), None);
        // `--array=1-4`: Slurm sets MIN = 1, so task 3 is shard 3/4.
        let s = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ]))
        .unwrap();
        assert_eq!(s, Some(Shard { index: 3, count: 4 }));
        // `--array=0-6:2` (tasks 0, 2, 4, 6): task 4 is shard 3/4.
        let s = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
        ]))
        .unwrap();
        assert_eq!(s, Some(Shard { index: 3, count: 4 }));
        let e = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]))
        .unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_ID=4"), "{e}");
        let e = Shard::from_slurm(env(&[("SLURM_ARRAY_TASK_ID", "1")])).unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_COUNT is not"), "{e}");
        let e = Shard::from_slurm(env(&[
            ("SLURM_ARRAY_TASK_ID", "x"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
        ]))
        .unwrap_err();
        assert!(
            e.starts_with("SLURM_ARRAY_TASK_ID: expected a whole number"),
            "{e}"
        );
    }

    #[test]
    fn csv_quotes_fields_that_need_it() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
        assert_eq!(csv_field("plain"), "plain");
    }
}
