//! `landslide-benchmarks`: the paper suite.
//!
//! ```text
//! cargo build --release -p landslide-cli -p landslide-benchmarks
//! cargo run --release -p landslide-benchmarks -- papers [--quick] [--methods sph,mpm] [--out benchmarks/results]
//! cargo run --release -p landslide-benchmarks -- l25 [--method mpm] [--jobs J] [--out benchmarks/results]
//! cargo run --release -p landslide-benchmarks -- generate-cases
//! cargo run --release -p landslide-benchmarks -- costs [--cases a,b]
//! cargo run --release -p landslide-benchmarks -- stability [--quick] [--out benchmarks/results/stability]
//! cargo run --release -p landslide-benchmarks -- verify [--families a,b] [--methods sph,mpm]
//! ```
//!
//! The `landslide` binary is looked up next to this executable (same `target/release/`),
//! or given with `--landslide PATH` / `LANDSLIDE_BIN`.

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use landslide_benchmarks::records::{RunRecord, RunStatus};
use landslide_benchmarks::{cases, costs, l25, plot, report, suite, summary_page};
use landslide_report::reference::Reference;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

mod stability;

#[derive(Parser)]
#[command(
    name = "landslide-benchmarks",
    about = "The papers' landslide cases through SPH and MPM"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run every paper case through each method at three resolutions; write papers.md and PNGs.
    Papers {
        /// 2D cases only, at dp and dp/2 (a few minutes on 2 cores).
        #[arg(long)]
        quick: bool,
        /// Comma-separated methods.
        #[arg(long, default_value = "sph,mpm", value_delimiter = ',')]
        methods: Vec<String>,
        /// Only these cases (comma-separated scene names).
        #[arg(long, value_delimiter = ',')]
        cases: Vec<String>,
        #[arg(long, default_value = default_out())]
        out: PathBuf,
        /// Override every run's end time (s); by default runs stop at rest or at the scene's end.
        #[arg(long)]
        end_time: Option<f64>,
        /// Reuse run folders that already hold a summary.json.
        #[arg(long)]
        resume: bool,
        /// Print the runs without starting them.
        #[arg(long)]
        dry_run: bool,
        /// Ask every run not to write VTK snapshots.
        #[arg(long)]
        no_vtk: bool,
        /// Leave out (and list as not run) every run whose wall time projected from
        /// `results/case_costs.json` exceeds this many seconds; a run folder that already holds
        /// a summary is still used with `--resume`.
        #[arg(long)]
        budget: Option<f64>,
        #[arg(long)]
        landslide: Option<PathBuf>,
        #[arg(long, default_value = default_benchmarks())]
        benchmarks_dir: PathBuf,
    },
    /// Every paper case at the paper's resolution through each method, with the defaults and
    /// with the method's work-saving switches off, back to back: writes `results/speed.md`
    /// (wall time, moving particle-steps per second, the ratio, runout and peak-speed change).
    Speed {
        /// Comma-separated methods.
        #[arg(long, default_value = "sph,mpm", value_delimiter = ',')]
        methods: Vec<String>,
        /// Only these cases (comma-separated scene names).
        #[arg(long, value_delimiter = ',')]
        cases: Vec<String>,
        /// Override every run's end time (s), the same for both runs of a pair.
        #[arg(long)]
        end_time: Option<f64>,
        /// Leave out every pair whose default run is projected (case_costs.json) over this
        /// many seconds.
        #[arg(long)]
        budget: Option<f64>,
        /// Run the first of each pair with sleeping on (`numerics.sleep.enabled = true`, the
        /// scene's rest bounds) and the second with it off (and the method's switches off), for
        /// both methods.
        #[arg(long)]
        sleep: bool,
        #[arg(long, default_value = default_out())]
        out: PathBuf,
        #[arg(long)]
        landslide: Option<PathBuf>,
        #[arg(long, default_value = default_benchmarks())]
        benchmarks_dir: PathBuf,
    },
    /// Run paper 002's 25-run orthogonal study through `landslide sweep` and `landslide sweep
    /// merge` (runs' table, range and variance analysis beside paper 002's Tables 3–5).
    L25 {
        #[arg(long, default_value = "mpm")]
        method: String,
        /// Material-point spacing (m); default the base scene's.
        #[arg(long)]
        dp: Option<f64>,
        /// Runs at a time; default one per core.
        #[arg(long)]
        jobs: Option<usize>,
        #[arg(long, default_value = default_out())]
        out: PathBuf,
        #[arg(long)]
        landslide: Option<PathBuf>,
        #[arg(long, default_value = default_benchmarks())]
        benchmarks_dir: PathBuf,
    },
    /// Verification families over parameter ranges through both methods (still water, dam
    /// break, granular collapse, slope release, elastic bar, Bingham channel): writes
    /// `results/verify/verify.md` and one PNG per family (see `src/verify/mod.rs`).
    Verify {
        /// Only these families (comma-separated; default all).
        #[arg(long, value_delimiter = ',')]
        families: Vec<String>,
        #[arg(long, default_value = "sph,mpm", value_delimiter = ',')]
        methods: Vec<String>,
        #[arg(long, default_value_t = 2)]
        threads: usize,
        #[arg(long, default_value = concat!(env!("CARGO_MANIFEST_DIR"), "/results/verify"))]
        out: PathBuf,
        #[arg(long)]
        landslide: Option<PathBuf>,
    },
    /// Numerical-stability stress suite: time-step factor sweeps, parameter and resolution
    /// extremes and at-rest runs for SPH and MPM with every registered law (see `stability/mod.rs`).
    Stability {
        /// Fewer factors and parameter values, shorter at-rest runs (under ~10 min on 2 cores).
        #[arg(long)]
        quick: bool,
        /// Step count of the at-rest runs (default 2·10⁴ with --quick, 10⁵ without), e.g.
        /// `--quick --rest-steps 100000` for the issue's 10⁵-step at-rest check in a quick suite.
        #[arg(long)]
        rest_steps: Option<u64>,
        #[arg(long, default_value = concat!(env!("CARGO_MANIFEST_DIR"), "/results/stability"))]
        out: PathBuf,
        #[arg(long)]
        landslide: Option<PathBuf>,
        #[arg(long, default_value = default_benchmarks())]
        benchmarks_dir: PathBuf,
    },
    /// Run every shipped case to its stop through both methods and write
    /// `results/case_costs.json` (particles, steps, wall time), which `landslide cases` prints.
    Costs {
        /// Only these cases (comma-separated scene names); the others keep their entries.
        #[arg(long, value_delimiter = ',')]
        cases: Vec<String>,
        #[arg(long, default_value = "sph,mpm", value_delimiter = ',')]
        methods: Vec<String>,
        /// Measure only to this simulated time (for cases that take hours); the entry says so
        /// and `landslide cases` prints the wall time projected to the case's end.
        #[arg(long)]
        end_time: Option<f64>,
        #[arg(long)]
        landslide: Option<PathBuf>,
        #[arg(long, default_value = default_benchmarks())]
        benchmarks_dir: PathBuf,
    },
    /// Write the paper-case scenes, the sweep file and the reference files from `cases.rs`.
    GenerateCases {
        #[arg(long, default_value = default_benchmarks())]
        benchmarks_dir: PathBuf,
    },
}

const fn default_benchmarks() -> &'static str {
    env!("CARGO_MANIFEST_DIR")
}

const fn default_out() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/results")
}

fn main() -> Result<()> {
    match Cli::parse().command {
        Cmd::GenerateCases { benchmarks_dir } => {
            for (rel, value) in cases::generated_files() {
                let path = benchmarks_dir.join(&rel);
                if let Some(dir) = path.parent() {
                    std::fs::create_dir_all(dir)?;
                }
                std::fs::write(&path, cases::to_pretty(&value))
                    .with_context(|| path.display().to_string())?;
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Cmd::Speed {
            methods,
            cases: only,
            end_time,
            budget,
            sleep,
            out,
            landslide,
            benchmarks_dir,
        } => speed_command(
            &methods,
            &only,
            end_time,
            budget,
            sleep,
            &out,
            landslide.as_deref(),
            &benchmarks_dir,
        ),
        Cmd::Papers {
            quick,
            methods,
            cases: only,
            out,
            end_time,
            resume,
            dry_run,
            no_vtk,
            budget,
            landslide,
            benchmarks_dir,
        } => {
            let mut specs = suite::paper_cases();
            if !only.is_empty() {
                specs.retain(|c| only.contains(&c.name));
                if specs.is_empty() {
                    bail!("--cases: none of {only:?} is a paper case");
                }
            }
            let mut jobs = suite::plan(
                &specs,
                &methods,
                quick,
                &benchmarks_dir.join("cases"),
                &out,
                end_time,
            )
            .map_err(anyhow::Error::msg)?;
            for j in &mut jobs {
                j.no_vtk = no_vtk;
            }
            if dry_run {
                for j in &jobs {
                    println!("landslide {}", suite::job_args(j).join(" "));
                }
                return Ok(());
            }
            let bin = suite::find_landslide(landslide.as_deref()).map_err(anyhow::Error::msg)?;
            let costs = budget
                .map(|_| read_costs(&benchmarks_dir))
                .transpose()
                .map_err(anyhow::Error::msg)?;
            let mut records: Vec<RunRecord> = Vec::new();
            for (k, job) in jobs.iter().enumerate() {
                eprintln!(
                    "[{}/{}] {} {} dp {}",
                    k + 1,
                    jobs.len(),
                    job.case,
                    job.method,
                    job.dp
                );
                let done = resume && job.out_dir.join("summary.json").is_file();
                let over = match (&costs, budget) {
                    (Some(costs), Some(limit)) if !done => over_budget(costs, job, limit),
                    _ => None,
                };
                if let Some(reason) = over {
                    eprintln!("    not run: {reason}");
                    records.push(RunRecord {
                        case: job.case.clone(),
                        method: job.method.clone(),
                        dp: job.dp,
                        run_dir: job.out_dir.display().to_string(),
                        status: RunStatus::Skipped { reason },
                        summary: None,
                    });
                    continue;
                }
                let r = suite::run_job(&bin, job, resume).map_err(anyhow::Error::msg)?;
                if let RunStatus::Error { message } | RunStatus::Stopped { reason: message } =
                    &r.status
                {
                    eprintln!("    {message}");
                }
                records.push(r);
            }
            write_papers(&records, &methods, quick, &benchmarks_dir, &out)?;
            compare_wave_runs(&bin, &records, &out);
            Ok(())
        }
        Cmd::Costs {
            cases,
            methods,
            end_time,
            landslide,
            benchmarks_dir,
        } => {
            let bin = suite::find_landslide(landslide.as_deref()).map_err(anyhow::Error::msg)?;
            let scratch =
                std::env::temp_dir().join(format!("landslide-costs-{}", std::process::id()));
            let path = landslide_benchmarks::costs::run(
                &bin,
                &benchmarks_dir.join("cases"),
                &cases,
                &methods,
                &benchmarks_dir.join("results").join("case_costs.json"),
                &scratch,
                end_time,
            )
            .map_err(anyhow::Error::msg)?;
            let _ = std::fs::remove_dir_all(&scratch);
            println!("wrote {}", path.display());
            Ok(())
        }
        Cmd::Verify {
            families,
            methods,
            threads,
            out,
            landslide,
        } => {
            use landslide_benchmarks::verify;
            let set = verify::Settings {
                landslide: suite::find_landslide(landslide.as_deref())
                    .map_err(anyhow::Error::msg)?,
                families,
                methods,
                out,
                threads,
            };
            std::fs::create_dir_all(&set.out)
                .with_context(|| format!("cannot create {}", set.out.display()))?;
            let started = landslide_benchmarks::costs::utc_now();
            let rows = verify::run(&set).map_err(anyhow::Error::msg)?;
            let mut command = String::from("cargo run --release -p landslide-benchmarks -- verify");
            if !set.families.is_empty() {
                command += &format!(" --families {}", set.families.join(","));
            }
            let when = format!(
                "{started} to {}, --threads {}, methods {}",
                landslide_benchmarks::costs::utc_now(),
                set.threads,
                set.methods.join(",")
            );
            let md = set.out.join("verify.md");
            std::fs::write(&md, verify::report::markdown(&rows, &command, &when))
                .with_context(|| format!("cannot write {}", md.display()))?;
            println!("wrote {}", md.display());
            for p in verify::report::draw_families(&rows, &set.out).map_err(anyhow::Error::msg)? {
                println!("wrote {}", p.display());
            }
            let failed = rows.iter().filter(|r| !r.pass).count();
            println!("{} of {} rows pass", rows.len() - failed, rows.len());
            Ok(())
        }
        Cmd::Stability {
            quick,
            rest_steps,
            out,
            landslide,
            benchmarks_dir,
        } => stability::run_suite(
            &stability::Settings {
                quick,
                rest_steps,
                stability_dir: benchmarks_dir.join("stability"),
                out,
            },
            landslide.as_deref(),
        ),
        Cmd::L25 {
            method,
            dp,
            jobs,
            out,
            landslide,
            benchmarks_dir,
        } => {
            let bin = suite::find_landslide(landslide.as_deref()).map_err(anyhow::Error::msg)?;
            let study = l25::Study {
                benchmarks_dir,
                method,
                dp,
                jobs,
                out,
            };
            let md = study.run(&bin).map_err(anyhow::Error::msg)?;
            println!("wrote {}", md.display());
            Ok(())
        }
    }
}

/// Every water case's runs (both methods, all resolutions) through `landslide compare` into
/// `<out>/compare/<case>/suite/`: `compare_free_surface.png` is the free-surface profiles at
/// the scene's profile times, SPH and MPM and the resolutions on one panel per time. A failed
/// comparison is reported and does not stop the suite (its tables are written already).
fn compare_wave_runs(bin: &Path, records: &[RunRecord], out: &Path) {
    let mut cases: Vec<&str> = Vec::new();
    for r in records {
        let has_wave = r.summary.as_ref().is_some_and(|s| s.wave.is_some());
        if has_wave && !cases.contains(&r.case.as_str()) {
            cases.push(&r.case);
        }
    }
    for case in cases {
        let dirs: Vec<&str> = records
            .iter()
            .filter(|r| r.case == case && r.summary.is_some())
            .map(|r| r.run_dir.as_str())
            .collect();
        let dest = out.join("compare").join(case).join("suite");
        let status = std::process::Command::new(bin)
            .arg("compare")
            .args(&dirs)
            .arg("--out")
            .arg(&dest)
            .stdout(std::process::Stdio::null())
            .status();
        match status {
            Ok(s) if s.success() => println!("wrote {}", dest.join("compare.md").display()),
            Ok(s) => eprintln!("warning: landslide compare of {case} exited with {s}"),
            Err(e) => eprintln!("warning: cannot start {}: {e}", bin.display()),
        }
    }
}

/// The `speed` command: see [`landslide_benchmarks::speed`].
fn speed_command(
    methods: &[String],
    only: &[String],
    end_time: Option<f64>,
    budget: Option<f64>,
    sleep: bool,
    out: &Path,
    landslide: Option<&Path>,
    benchmarks_dir: &Path,
) -> Result<()> {
    use landslide_benchmarks::speed;
    let mut specs = suite::paper_cases();
    if !only.is_empty() {
        specs.retain(|c| only.contains(&c.name));
        if specs.is_empty() {
            bail!("--cases: none of {only:?} is a paper case");
        }
    }
    let bin = suite::find_landslide(landslide).map_err(anyhow::Error::msg)?;
    let costs = budget
        .map(|_| read_costs(benchmarks_dir))
        .transpose()
        .map_err(anyhow::Error::msg)?;
    let runs_dir = out.join("speed");
    let mut rows = Vec::new();
    let mut skipped = Vec::new();
    // The command line's selection, for the page's header.
    let mut selection = String::new();
    if methods != ["sph", "mpm"] {
        selection.push_str(&format!(" --methods {}", methods.join(",")));
    }
    if !only.is_empty() {
        selection.push_str(&format!(" --cases {}", only.join(",")));
    }
    for spec in &specs {
        let scene = benchmarks_dir
            .join("cases")
            .join(format!("{}.json", spec.name));
        let dp = suite::scene_dp(&scene).map_err(anyhow::Error::msg)?;
        for method in methods {
            let job = |variant: &str, scene: PathBuf| suite::Job {
                case: spec.name.clone(),
                scene,
                method: method.clone(),
                dp,
                end_time,
                out_dir: runs_dir.join(&spec.name).join(method).join(variant),
                no_vtk: true,
            };
            let mut default = job("default", scene.clone());
            if sleep {
                // The scene with sleeping on, beside the run folder.
                let dir = runs_dir.join(&spec.name).join(method);
                std::fs::create_dir_all(&dir)?;
                let derived = dir.join("scene-sleep.json");
                let text = std::fs::read_to_string(&scene)?;
                std::fs::write(
                    &derived,
                    speed::with_sleep(&text).map_err(anyhow::Error::msg)?,
                )?;
                default.scene = derived;
            }
            if let (Some(costs), Some(limit)) = (&costs, budget) {
                if let Some(reason) = over_budget(costs, &default, limit) {
                    eprintln!("{} {method}: not run: {reason}", spec.name);
                    skipped.push(format!(
                        "- {} {}: {reason}",
                        spec.name,
                        method.to_uppercase()
                    ));
                    continue;
                }
            }
            eprintln!("{} {method} dp {dp}", spec.name);
            let load_before = costs::load_average();
            let default = suite::run_job(&bin, &default, false).map_err(anyhow::Error::msg)?;
            let plain = match speed::switches_off(method) {
                None if sleep => Some(
                    suite::run_job(&bin, &job("switches-off", scene.clone()), false)
                        .map_err(anyhow::Error::msg)?,
                ),
                Some(fields) => {
                    let dir = runs_dir.join(&spec.name).join(method).join("switches-off");
                    std::fs::create_dir_all(&dir)?;
                    let text = std::fs::read_to_string(&scene)?;
                    let derived = dir.join("scene.json");
                    std::fs::write(
                        &derived,
                        speed::with_numerics(&text, method, &fields).map_err(anyhow::Error::msg)?,
                    )?;
                    let plain = job("switches-off", derived);
                    Some(suite::run_job(&bin, &plain, false).map_err(anyhow::Error::msg)?)
                }
                None => None,
            };
            rows.push(speed::SpeedRow {
                default,
                plain,
                load_before,
                load_after: costs::load_average(),
            });
            // After every pair, so a session cut short keeps what it measured.
            write_speed_page(out, &rows, &skipped, &selection, end_time, budget, sleep)?;
        }
    }
    write_speed_page(out, &rows, &skipped, &selection, end_time, budget, sleep)
}

fn write_speed_page(
    out: &Path,
    rows: &[landslide_benchmarks::speed::SpeedRow],
    skipped: &[String],
    selection: &str,
    end_time: Option<f64>,
    budget: Option<f64>,
    sleep: bool,
) -> Result<()> {
    let mut header = format!(
        "Made by `cargo run --release -p landslide-benchmarks -- speed{selection}{}{}{}` on {}, {} threads available; run folders under `speed/` (not committed: rerun to get them back).",
        end_time.map_or(String::new(), |t| format!(" --end-time {t}")),
        budget.map_or(String::new(), |b| format!(" --budget {b}")),
        if sleep { " --sleep" } else { "" },
        costs::utc_now(),
        std::thread::available_parallelism().map_or(0, |n| n.get()),
    );
    if sleep {
        header.push_str(
            " With `--sleep` the first run of each pair has sleeping on (`numerics.sleep.enabled = \
             true`, bounds: the scene's `rest.speed_m_s` and `rest.hold_time_s`) and the second \
             has it off, with the method's switches off too.",
        );
    }
    if !skipped.is_empty() {
        header.push_str("\n\nNot run (over the budget):\n");
        header.push_str(&skipped.join("\n"));
    }
    let path = out.join("speed.md");
    std::fs::write(&path, landslide_benchmarks::speed::markdown(rows, &header))?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `results/case_costs.json`, parsed.
fn read_costs(benchmarks_dir: &Path) -> Result<serde_json::Value, String> {
    let path = benchmarks_dir.join("results").join("case_costs.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Why `job` is left out under a budget of `limit` seconds (None: it fits, or its cost is
/// unknown and it runs).
fn over_budget(costs: &serde_json::Value, job: &suite::Job, limit: f64) -> Option<String> {
    let case_dp = suite::scene_dp(&job.scene).ok()?;
    let dim = std::fs::read_to_string(&job.scene)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v.get("dimension").and_then(serde_json::Value::as_u64))? as u32;
    let projected = landslide_benchmarks::budget::projected_wall_s(
        costs,
        &job.case,
        &job.method,
        job.dp,
        case_dp,
        dim,
    )?;
    (projected > limit).then(|| {
        format!(
            "projected {projected:.0} s of wall time (case_costs.json scaled to dp {} and the end time) > --budget {limit:.0} s",
            job.dp
        )
    })
}

fn read_references(benchmarks_dir: &Path, records: &[RunRecord]) -> BTreeMap<String, Reference> {
    let mut refs = BTreeMap::new();
    for r in records {
        if !refs.contains_key(&r.case) {
            let path = benchmarks_dir
                .join("reference")
                .join(format!("{}.json", r.case));
            match Reference::read(&path) {
                Ok(reference) => {
                    refs.insert(r.case.clone(), reference);
                }
                Err(e) => eprintln!("warning: {e}"),
            }
        }
    }
    refs
}

/// Shipped paper cases the suite does not run yet, and where their results are (none: all
/// shipped paper cases are in `suite::paper_cases`).
const NOT_IN_SUITE: &[(&str, &str)] = &[];

/// The paper's particle size of each case: its scene's dp (the scenes are written at the
/// papers' resolution).
fn paper_resolutions(benchmarks_dir: &Path, records: &[RunRecord]) -> BTreeMap<String, f64> {
    let mut dps = BTreeMap::new();
    for r in records {
        if dps.contains_key(&r.case) {
            continue;
        }
        let path = benchmarks_dir
            .join("cases")
            .join(format!("{}.json", r.case));
        let dp = std::fs::read_to_string(&path)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v.get("dp").and_then(serde_json::Value::as_f64));
        if let Some(dp) = dp {
            dps.insert(r.case.clone(), dp);
        }
    }
    dps
}

fn write_papers(
    records: &[RunRecord],
    methods: &[String],
    quick: bool,
    benchmarks_dir: &Path,
    out: &Path,
) -> Result<()> {
    std::fs::create_dir_all(out)?;
    let refs = read_references(benchmarks_dir, records);
    // The command as it was given, so every number below can be traced to it.
    let args: Vec<String> = std::env::args().skip(1).collect();
    let header = format!(
        "Made by `cargo run --release -p landslide-benchmarks -- {}` \
         (methods {}; resolutions: {}). Each run is `landslide run benchmarks/cases/<case>.json --method M --dp DP` \
         (its exact command line and log are in its folder under `runs/`). Terrain and source bodies are idealised \
         from the papers' numbers: see `benchmarks/cases/ASSUMPTIONS.md`, and `FINDINGS.md` beside this file for \
         the explanation of each difference from the published values.\n",
        args.join(" "),
        methods.join(","),
        if quick { "2D cases at dp and dp/2" } else { "2D dry cases at dp, dp/2, dp/4; 3D cases at 4dp, 2dp, dp; paper 000's tank at 2dp, dp, dp/2; the underwater column at 4dp, 2dp, dp" }
    );
    let md = report::markdown(records, &refs, &header);
    let md_path = out.join("papers.md");
    std::fs::write(&md_path, md)?;
    std::fs::write(
        out.join("papers.json"),
        serde_json::to_string_pretty(records)?,
    )?;
    println!("wrote {}", md_path.display());
    let summary_path = out.join("SUMMARY.md");
    std::fs::write(
        &summary_path,
        summary_page::markdown(
            records,
            &refs,
            &paper_resolutions(benchmarks_dir, records),
            NOT_IN_SUITE,
            &header,
        ),
    )?;
    println!("wrote {}", summary_path.display());
    let mut cases_seen: Vec<&str> = Vec::new();
    for r in records {
        if !cases_seen.contains(&r.case.as_str()) {
            cases_seen.push(&r.case);
        }
    }
    for case in cases_seen {
        if let Some(reference) = refs.get(case) {
            let png = out.join(format!("{case}-error-vs-time.png"));
            if plot::error_vs_time(records, reference, case, methods, &png)
                .map_err(anyhow::Error::msg)?
            {
                println!("wrote {}", png.display());
            }
        }
    }
    Ok(())
}
