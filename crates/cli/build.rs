//! Embeds the shipped scenes `benchmarks/cases/<name>.json` (stems without a dot) in the
//! binary: generates `$OUT_DIR/cases.rs` with a sorted table `(case name = file stem, file
//! path, include_str!)`, so `landslide run dam-break-2d` works without a path; and the measured
//! cost of each (`benchmarks/results/case_costs.json`), which `landslide cases` prints.

use std::path::PathBuf;

/// The commit the binary is built from (checkpoints name it: only the same program resumes a
/// run bit for bit), or "unknown commit" outside a git checkout.
fn commit() -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match git(&["rev-parse", "--short=12", "HEAD"]) {
        Some(c) => {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty {
                format!("{c}, modified")
            } else {
                c
            }
        }
        None => "unknown commit".into(),
    }
}

fn main() {
    println!("cargo:rustc-env=LANDSLIDE_COMMIT={}", commit());
    // A new commit re-runs this script (the HEAD file and the ref it names change).
    let manifest_dir =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let git_dir = manifest_dir.join("../../.git");
    println!("cargo:rerun-if-changed={}", git_dir.join("HEAD").display());
    if let Ok(head) = std::fs::read_to_string(git_dir.join("HEAD")) {
        if let Some(r) = head.trim().strip_prefix("ref: ") {
            println!("cargo:rerun-if-changed={}", git_dir.join(r).display());
        }
    }
    println!("cargo:rerun-if-changed={}", git_dir.join("index").display());
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let cases = manifest.join("../../benchmarks/cases");
    // Cargo rescans a directory given here for any change inside it (added/edited/removed files).
    println!("cargo:rerun-if-changed={}", cases.display());
    println!("cargo:rerun-if-changed=build.rs");
    let mut entries: Vec<(String, PathBuf)> = Vec::new();
    if let Ok(dir) = std::fs::read_dir(&cases) {
        for e in dir.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "json") && p.is_file() {
                // Scenes are `<name>.json`; other specs there (`<name>.sweep.json`) are not cases.
                let stem = p
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .filter(|s| !s.contains('.'));
                if let Some(stem) = stem {
                    let abs = p.canonicalize().unwrap_or(p.clone());
                    println!("cargo:rerun-if-changed={}", abs.display());
                    entries.push((stem.to_string(), abs));
                }
            }
        }
    }
    entries.sort();
    let dir = cases.canonicalize().unwrap_or(cases);
    let mut src =
        String::from("/// Shipped scenes: (case name, source file at build time, JSON text).\n");
    src.push_str(&format!(
        "pub const CASES_DIR: &str = {:?};\n",
        dir.display().to_string()
    ));
    src.push_str("pub static CASES: &[(&str, &str, &str)] = &[\n");
    for (name, path) in &entries {
        let p = path.display().to_string();
        src.push_str(&format!("    ({name:?}, {p:?}, include_str!({p:?})),\n"));
    }
    src.push_str("];\n");
    // What each case costs, measured by `landslide-benchmarks costs` (empty when not measured).
    let costs = manifest.join("../../benchmarks/results/case_costs.json");
    println!("cargo:rerun-if-changed={}", costs.display());
    let costs_text = std::fs::read_to_string(&costs).unwrap_or_else(|_| "{}".into());
    src.push_str(&format!(
        "/// `benchmarks/results/case_costs.json` at build time.\npub const CASE_COSTS: &str = {costs_text:?};\n"
    ));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR")).join("cases.rs");
    std::fs::write(out, src).expect("write cases.rs");
}
