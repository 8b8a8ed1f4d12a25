//! `landslide`: run a landslide scene through SPH or MPM and get a run folder with
//! `summary.json`, `series.csv`, `deposit.csv`, VTK snapshots and PNG plots; compare run
//! folders with each other and the papers' values (`compare`); run a parametric design,
//! sharded over a cluster's job array, and analyse it (`sweep`, `sweep merge`).
//!
//! Exit codes: 0 success, 1 an output could not be written, 2 bad input (scene file,
//! case name, arguments; one line `error: ...` on stderr), 3 the run blew up (the reason
//! is printed, every output written so far is kept), 130 / 143 interrupted by SIGINT /
//! SIGTERM (the run stopped after its step and wrote its summary; a second signal exits at
//! once).

/// `println!` that does not panic when stdout is closed (`landslide cases | head`): a write
/// error on stdout only means nobody reads the rest.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

mod case_costs;
mod cases;
mod compare;
mod figures;
mod interrupt;
mod numfmt;
mod outline;
mod plot;
mod progress;
mod reference;
mod run;
mod scatter;
mod sweep;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "landslide",
    version,
    about = "Landslide workbench: one scene file, two discretisations (SPH and MPM), the same measurements",
    long_about = None
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scene file (or a shipped case by name) and write a run folder.
    Run(run::RunArgs),
    /// Continue a run from its checkpoint (RUN_DIR/checkpoint.bin): the same numbers as if it
    /// had never stopped.
    Resume(run::ResumeArgs),
    /// Check a scene without running it: the file, both methods' numerics, the particle count
    /// and each method's memory estimate (exit 0 when it would run, 2 otherwise).
    Check(run::CheckArgs),
    /// List the scenes shipped with the binary (benchmarks/cases).
    Cases,
    /// Redraw the PNG plots of a run folder.
    Plot {
        /// The run folder (holds summary.json and series.csv).
        run_dir: PathBuf,
    },
    /// Compare run folders with each other and with the case's published values
    /// (compare.md and PNGs; reads the folders, never recomputes physics).
    Compare(compare::CompareArgs),
    /// Run a parametric design (a sweep file), optionally one shard of it; `sweep merge`
    /// joins the shards and writes the runs table and the range and variance analysis.
    Sweep(sweep::SweepArgs),
}

/// What went wrong, and which exit code it maps to.
#[derive(Debug)]
pub enum CliError {
    /// Bad scene, case name or argument: exit 2.
    Input(String),
    /// A scene that cannot be run (kept typed so a caller can tell which value failed): exit 2.
    Scene(landslide_core::scene::SceneError),
    /// An output could not be written or read: exit 1.
    Output(String),
}

impl CliError {
    fn code(&self) -> u8 {
        match self {
            CliError::Input(_) | CliError::Scene(_) => 2,
            CliError::Output(_) => 1,
        }
    }
    fn message(&self) -> String {
        match self {
            CliError::Input(m) | CliError::Output(m) => m.clone(),
            CliError::Scene(e) => e.to_string(),
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Check(args) => run::check(&args),
        Command::Resume(args) => run::resume(&args),
        Command::Cases => {
            list_cases();
            Ok(ExitCode::SUCCESS)
        }
        Command::Plot { run_dir } => run::plot_command(&run_dir).map(|()| ExitCode::SUCCESS),
        Command::Compare(args) => compare::compare(&args).map(|()| ExitCode::SUCCESS),
        Command::Sweep(args) => sweep::sweep(&args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            // One line, no backtrace: the message names the file, the JSON path and what was expected.
            let msg = e.message().replace('\n', " ");
            eprintln!("error: {msg}");
            ExitCode::from(e.code())
        }
    }
}

fn list_cases() {
    let all: Vec<_> = cases::all().collect();
    if all.is_empty() {
        say!("no shipped cases (benchmarks/cases was empty at build time)");
        return;
    }
    let costs = case_costs::document();
    let width = all.iter().map(|c| c.name.len()).max().unwrap_or(0);
    say!(
        "{:<width$}  dim  {:>22}  {:>22}  description",
        "case",
        "SPH particles / wall",
        "MPM particles / wall"
    );
    for c in all {
        // Only the header fields are read here; the full scene is validated when it runs.
        let v: serde_json::Value = serde_json::from_str(c.text).unwrap_or(serde_json::Value::Null);
        let dim = v
            .get("dimension")
            .and_then(|d| d.as_u64())
            .map(|d| format!("{d}D"))
            .unwrap_or("?".into());
        let desc = v.get("description").and_then(|d| d.as_str()).unwrap_or("");
        let first = desc.split(". ").next().unwrap_or("");
        // One line a case: the first sentence, cut at 60 characters.
        let first = match first.char_indices().nth(60) {
            Some((k, _)) => format!("{}…", &first[..k]),
            None => first.to_string(),
        };
        let cost = |method: &str| {
            case_costs::measured(&costs, c.name, method)
                .map(|m| m.cell())
                .unwrap_or_else(|| "not measured".into())
        };
        say!(
            "{:<width$}  {dim:<3}  {:>22}  {:>22}  {first}",
            c.name,
            cost("sph"),
            cost("mpm")
        );
    }
    if let Some(settings) = costs["settings"].as_str() {
        say!(
            "\nwall times: {settings}, on the project's 2-core machine ({}).",
            costs["command"]
                .as_str()
                .unwrap_or("landslide-benchmarks costs")
        );
    }
    if let Some(when) = costs["measured"].as_str() {
        say!("measured: {when}");
    }
}
