//! The run folder: what a run leaves behind, in formats other tools read.
//!
//! ```text
//! <out>/summary.json   named metrics of the run (see [`summary::RunSummary`])
//! <out>/series.csv     one row per output time (see [`series`]), flushed as written
//! <out>/energy.csv     energy and density-ratio extremes per output time (`energy.rs`)
//! <out>/deposit.csv    initial and final deposit surface profile
//! <out>/free_surface.csv  the water's free-surface profiles η(x) at requested times (waves)
//! <out>/snapshots.pvd  ParaView collection of the VTK snapshots, with their times
//! <out>/vtk/*.vtu      particle snapshots (VTK XML unstructured grid, base64 binary)
//! <out>/*.png          plots drawn by the `landslide` command
//! <out>/.landslide.lock held by the live run (one run per folder, see [`lock`])
//! ```
//!
//! Writers return [`OutputError`] naming the file, so an I/O failure reads as one line.

pub mod deposit;
pub(crate) mod energy;
pub mod free_surface;
pub mod lock;
pub mod series;
pub mod summary;
pub mod vtk;
pub(crate) mod writer;

use std::path::{Path, PathBuf};

/// Open `path` for appending after cutting it to `bytes` (a resumed run continues a file from
/// the checkpoint's length; a file shorter than that means the folder is not the one the
/// checkpoint was written in).
pub(crate) fn open_cut(path: &Path, bytes: u64) -> Result<std::fs::File, OutputError> {
    let f = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .map_err(|e| OutputError::new(path, e))?;
    let len = f.metadata().map_err(|e| OutputError::new(path, e))?.len();
    if len < bytes {
        return Err(OutputError::new(
            path,
            format!("{len} bytes, shorter than the {bytes} the checkpoint recorded"),
        ));
    }
    f.set_len(bytes).map_err(|e| OutputError::new(path, e))?;
    let mut f = f;
    std::io::Seek::seek(&mut f, std::io::SeekFrom::End(0))
        .map_err(|e| OutputError::new(path, e))?;
    Ok(f)
}

/// An output file could not be written or read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct OutputError {
    pub path: PathBuf,
    pub message: String,
}

impl OutputError {
    pub fn new(path: impl AsRef<Path>, message: impl std::fmt::Display) -> Self {
        Self {
            path: path.as_ref().to_path_buf(),
            message: message.to_string(),
        }
    }
}

/// File names inside a run folder.
#[derive(Clone, Debug)]
pub struct RunFolder {
    pub root: PathBuf,
}

impl RunFolder {
    pub const SUMMARY: &'static str = "summary.json";
    pub const SERIES: &'static str = "series.csv";
    pub const DEPOSIT: &'static str = "deposit.csv";
    pub const PVD: &'static str = "snapshots.pvd";
    pub const VTK_DIR: &'static str = "vtk";
    /// The scene that ran (its JSON text with any command-line overrides), so that plots made
    /// later from the folder can draw its walls, terrain and still-water level.
    pub const SCENE: &'static str = "scene.json";

    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into() }
    }

    /// Create the folder (and `vtk/`), removing snapshots a previous run left there so that
    /// the folder describes exactly one run.
    pub fn create(root: impl Into<PathBuf>, with_vtk: bool) -> Result<Self, OutputError> {
        let f = Self::new(root);
        std::fs::create_dir_all(&f.root).map_err(|e| OutputError::new(&f.root, e))?;
        let vtk = f.vtk_dir();
        if vtk.is_dir() {
            let entries = std::fs::read_dir(&vtk).map_err(|e| OutputError::new(&vtk, e))?;
            for entry in entries.flatten() {
                let p = entry.path();
                if p.extension().is_some_and(|e| e == "vtu") {
                    std::fs::remove_file(&p).map_err(|e| OutputError::new(&p, e))?;
                }
            }
        }
        let pvd = f.pvd();
        if pvd.is_file() {
            std::fs::remove_file(&pvd).map_err(|e| OutputError::new(&pvd, e))?;
        }
        if with_vtk {
            std::fs::create_dir_all(&vtk).map_err(|e| OutputError::new(&vtk, e))?;
        }
        Ok(f)
    }

    /// The folder of a run being resumed: nothing is removed, `vtk/` is made if asked for.
    pub fn reopen(root: impl Into<PathBuf>, with_vtk: bool) -> Result<Self, OutputError> {
        let f = Self::new(root);
        if with_vtk {
            let vtk = f.vtk_dir();
            std::fs::create_dir_all(&vtk).map_err(|e| OutputError::new(&vtk, e))?;
        }
        Ok(f)
    }

    pub fn summary(&self) -> PathBuf {
        self.root.join(Self::SUMMARY)
    }
    pub fn series(&self) -> PathBuf {
        self.root.join(Self::SERIES)
    }
    pub fn deposit(&self) -> PathBuf {
        self.root.join(Self::DEPOSIT)
    }
    pub fn pvd(&self) -> PathBuf {
        self.root.join(Self::PVD)
    }
    pub fn vtk_dir(&self) -> PathBuf {
        self.root.join(Self::VTK_DIR)
    }
    pub fn checkpoint(&self) -> PathBuf {
        self.root.join(crate::checkpoint::FILE)
    }
    pub fn free_surface(&self) -> PathBuf {
        self.root.join(free_surface::FILE)
    }
    pub fn scene(&self) -> PathBuf {
        self.root.join(Self::SCENE)
    }
}

/// Format an optional number for CSV (empty field when absent).
pub(crate) fn csv_opt(v: Option<f64>) -> String {
    v.map(csv_num).unwrap_or_default()
}

/// Shortest round-trip formatting of a float for CSV (`NaN`/`inf` as Rust prints them).
pub(crate) fn csv_num(v: f64) -> String {
    format!("{v}")
}
