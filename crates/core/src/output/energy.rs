//! `energy.csv`: the health monitor's kinetic and potential energy, their growth since the
//! start and the extremes of the density ratio and of the terrain penetration, one row per
//! output time and one at the stop (the stability suite plots the drift). Flushed per row.

use super::OutputError;
use crate::health::Monitor;
use crate::store::ParticleStore;
use std::path::PathBuf;

/// `energy.csv` of the run folder: the health monitor's energy at every output time.
pub(crate) struct EnergyLog {
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    /// Step of the last row (a state is written once).
    last_step: Option<u64>,
}

impl EnergyLog {
    pub(crate) fn create(path: PathBuf) -> Result<Self, OutputError> {
        use std::io::Write;
        let f = std::fs::File::create(&path).map_err(|e| OutputError::new(&path, e))?;
        let mut file = std::io::BufWriter::new(f);
        writeln!(
            file,
            "time_s,step,kinetic_j,potential_j,total_j,growth_j,growth_fraction,\
             min_density_ratio,max_density_ratio,max_depth_dp"
        )
        .map_err(|e| OutputError::new(&path, e))?;
        Ok(Self {
            path,
            file,
            last_step: None,
        })
    }

    /// Continue the log from a checkpoint (cut to `bytes`, `last_step` the step of its last row).
    pub(crate) fn resume(
        path: PathBuf,
        bytes: u64,
        last_step: Option<u64>,
    ) -> Result<Self, OutputError> {
        let f = super::open_cut(&path, bytes)?;
        Ok(Self {
            path,
            file: std::io::BufWriter::new(f),
            last_step,
        })
    }

    /// Bytes written so far (every row is flushed) and the step of the last row.
    pub(crate) fn position(&self) -> (u64, Option<u64>) {
        let bytes = self.file.get_ref().metadata().map(|m| m.len()).unwrap_or(0);
        (bytes, self.last_step)
    }

    pub(crate) fn row<const D: usize>(
        &mut self,
        monitor: &Monitor<D>,
        store: &ParticleStore<D>,
        time: f64,
        step: u64,
    ) -> Result<(), OutputError> {
        use std::io::Write;
        if self.last_step == Some(step) {
            return Ok(());
        }
        self.last_step = Some(step);
        let (k, p) = monitor.energies(store);
        let growth = k + p - monitor.initial_energy_j;
        let frac = if monitor.energy_scale_j > 0.0 {
            growth / monitor.energy_scale_j
        } else {
            0.0
        };
        // Extremes of the state last checked (empty when it has no moving particle).
        let (lo, hi, depth) = match &monitor.last {
            Some(r) if r.density_ratio.0 <= r.density_ratio.1 => (
                format!("{:.6e}", r.density_ratio.0),
                format!("{:.6e}", r.density_ratio.1),
                format!("{:.4e}", r.max_depth_m / monitor.dp),
            ),
            _ => (String::new(), String::new(), String::new()),
        };
        writeln!(
            self.file,
            "{time:.9e},{step},{k:.9e},{p:.9e},{:.9e},{growth:.9e},{frac:.9e},{lo},{hi},{depth}",
            k + p
        )
        .and_then(|_| self.file.flush())
        .map_err(|e| OutputError::new(&self.path, e))
    }
}
