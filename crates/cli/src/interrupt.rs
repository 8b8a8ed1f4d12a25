//! SIGINT and SIGTERM: the first one asks the running simulation to stop after its current
//! step (the driver then writes the final output, the deposit and `summary.json` with stop
//! reason "interrupted", and the CLI draws the plots and exits 128 + signal: 130 for Ctrl-C,
//! 143 for a scheduler's SIGTERM); a second one exits at once (every file on disk is complete:
//! series rows are flushed one by one and the summary is written by rename).

use signal_hook::consts::{SIGINT, SIGTERM};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

struct Flags {
    /// The number of the first signal that arrived (0: none).
    signal: Arc<AtomicUsize>,
    /// Set by the first signal; a signal arriving while it is set exits the process.
    seen: Arc<AtomicBool>,
}

static FLAGS: OnceLock<Flags> = OnceLock::new();

fn flags() -> &'static Flags {
    FLAGS.get_or_init(|| Flags {
        signal: Arc::new(AtomicUsize::new(0)),
        seen: Arc::new(AtomicBool::new(false)),
    })
}

/// Install the handlers (once per process; later calls do nothing).
pub fn install() -> std::io::Result<()> {
    static INSTALLED: OnceLock<()> = OnceLock::new();
    if INSTALLED.get().is_some() {
        return Ok(());
    }
    let f = flags();
    for sig in [SIGINT, SIGTERM] {
        // Handlers run in registration order: the exit check sees the flag as the previous
        // signal left it, then the flag is set for the next one.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&f.seen))?;
        signal_hook::flag::register(sig, Arc::clone(&f.seen))?;
        signal_hook::flag::register_usize(sig, Arc::clone(&f.signal), sig as usize)?;
    }
    let _ = INSTALLED.set(());
    Ok(())
}

/// The value the driver watches: the signal number once one arrived, else 0.
pub fn flag() -> &'static AtomicUsize {
    &flags().signal
}

/// The signal that interrupted the process, if any.
pub fn signal() -> Option<i32> {
    match flag().load(Ordering::Relaxed) {
        0 => None,
        s => Some(s as i32),
    }
}
