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
use landslide_benchmarks::{cases, l25, plot, report, suite, summary_page};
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
        Cmd::Papers {
            quick,
            methods,
            cases: only,
            out,
            end_time,
            resume,
            dry_run,
            no_vtk,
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
                let r = suite::run_job(&bin, job, resume).map_err(anyhow::Error::msg)?;
                if let RunStatus::Error { message } | RunStatus::Stopped { reason: message } =
                    &r.status
                {
                    eprintln!("    {message}");
                }
                records.push(r);
            }
            write_papers(&records, &methods, quick, &benchmarks_dir, &out)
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

/// Shipped paper cases the suite does not run yet, and where their results are.
const NOT_IN_SUITE: &[(&str, &str)] = &[
    ("rzadkiewicz-2d", "paper 000, HBP sand: SPH in `crates/sph/WATER_RESULTS.md`, MPM in `crates/mpm/WATER_RESULTS.md` (MPM stops at 0.740 s with the default shared water field)"),
    ("rzadkiewicz-coulomb-2d", "paper 000, Coulomb sand: SPH and MPM in the same two files"),
    ("submerged-column-2d", "paper 002's underwater column: SPH runout 0.397 m, MPM 0.187-0.189 m against 0.192 m measured (the same two files)"),
];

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
        if quick { "2D cases at dp and dp/2" } else { "2D cases at dp, dp/2, dp/4; 3D cases at 4dp, 2dp, dp" }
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
