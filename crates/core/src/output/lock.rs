//! One run per folder: a live run holds `RUN_DIR/.landslide.lock` (its process id), so a second
//! run into the same folder is refused instead of interleaving `series.csv` rows and
//! overwriting snapshots. The lock is created atomically (`create_new`) and removed when the
//! run ends (also on an error return: [`Drop`]); a lock left by a process that no longer runs
//! (killed, machine rebooted) is taken over with a warning.

use std::io::Write;
use std::path::{Path, PathBuf};

/// File name of the lock inside the run folder.
pub const LOCK_FILE: &str = ".landslide.lock";

/// A held run-folder lock; released on drop.
#[derive(Debug)]
pub struct RunLock {
    path: PathBuf,
}

/// Why the folder cannot be locked.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum LockError {
    #[error("{}: the run folder is in use by process {pid} (another landslide run); wait for it or choose another --out", dir.display())]
    Busy { dir: PathBuf, pid: u32 },
    #[error("{}: cannot lock the run folder: {message}", dir.display())]
    Io { dir: PathBuf, message: String },
}

/// Whether a process with this id is alive (Linux: `/proc/<pid>` exists).
fn alive(pid: u32) -> bool {
    Path::new("/proc").join(pid.to_string()).exists()
}

impl RunLock {
    /// Lock `dir` (created if missing) for this process. `Ok((lock, Some(warning)))` when a
    /// stale lock was taken over.
    pub fn acquire(dir: &Path) -> Result<(Self, Option<String>), LockError> {
        let io = |e: std::io::Error| LockError::Io {
            dir: dir.to_path_buf(),
            message: e.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(io)?;
        let path = dir.join(LOCK_FILE);
        let mut warning = None;
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    writeln!(f, "{}", std::process::id()).map_err(io)?;
                    return Ok((Self { path }, warning));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let text = std::fs::read_to_string(&path).unwrap_or_default();
                    match text.trim().parse::<u32>() {
                        Ok(pid) if pid != std::process::id() && alive(pid) => {
                            return Err(LockError::Busy {
                                dir: dir.to_path_buf(),
                                pid,
                            });
                        }
                        holder => {
                            warning = Some(format!(
                                "{}: took over the stale lock of {} (no such process now)",
                                dir.display(),
                                holder
                                    .map(|p| format!("process {p}"))
                                    .unwrap_or_else(|_| "an unknown process".into())
                            ));
                            std::fs::remove_file(&path).map_err(io)?;
                        }
                    }
                }
                Err(e) => return Err(io(e)),
            }
        }
        Err(LockError::Io {
            dir: dir.to_path_buf(),
            message: "the lock file keeps reappearing".into(),
        })
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("landslide-lock-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_live_holder_refuses_a_second_run_and_release_frees_the_folder() {
        let d = dir("live");
        let (lock, warning) = RunLock::acquire(&d).unwrap();
        assert_eq!(warning, None);
        // A holder that is alive: pid 1 (init) always runs.
        drop(lock);
        std::fs::write(d.join(LOCK_FILE), "1\n").unwrap();
        assert_eq!(
            RunLock::acquire(&d).unwrap_err(),
            LockError::Busy {
                dir: d.clone(),
                pid: 1
            }
        );
        std::fs::remove_file(d.join(LOCK_FILE)).unwrap();
        let (lock, _) = RunLock::acquire(&d).unwrap();
        assert!(d.join(LOCK_FILE).is_file());
        drop(lock);
        assert!(!d.join(LOCK_FILE).exists(), "released on drop");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_stale_lock_is_taken_over_with_a_warning() {
        let d = dir("stale");
        std::fs::create_dir_all(&d).unwrap();
        // Process ids are below 2^22 on Linux: this one cannot be running.
        std::fs::write(d.join(LOCK_FILE), "4294967\n").unwrap();
        let (_lock, warning) = RunLock::acquire(&d).unwrap();
        assert!(warning.unwrap().contains("stale lock of process 4294967"));
        std::fs::remove_dir_all(&d).unwrap();
    }
}
