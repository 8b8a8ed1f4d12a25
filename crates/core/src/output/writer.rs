//! The run's output writer: at every output time a `series.csv` row and (when asked for) a
//! VTK snapshot listed in `snapshots.pvd`; and the one-off snapshots (the failure's).

use super::{series, vtk, OutputError, RunFolder};
use crate::probes::{Probes, Sample};
use crate::sleep::SleepBounds;
use crate::store::ParticleStore;

/// Writes the outputs at output times.
pub(crate) struct Writer {
    folder: RunFolder,
    series: series::SeriesWriter,
    collection: vtk::Collection,
    write_vtk: bool,
    /// Title of every VTK snapshot: `scene (method)`.
    title: String,
    last_output_time: Option<f64>,
    /// Sleeping on: the series counts the sleeping particles.
    sleep: Option<SleepBounds>,
}

impl Writer {
    /// Start `series.csv` in `folder` with the columns of these probes.
    pub(crate) fn create<const D: usize>(
        folder: RunFolder,
        probes: &Probes<D>,
        write_vtk: bool,
        title: String,
        sleep: Option<SleepBounds>,
    ) -> Result<Self, OutputError> {
        Ok(Self {
            series: series::SeriesWriter::create(
                folder.series(),
                &series::columns(probes, sleep.is_some()),
                probes.report_centre,
                sleep.is_some(),
            )?,
            folder,
            collection: vtk::Collection::default(),
            write_vtk,
            title,
            last_output_time: None,
            sleep,
        })
    }

    /// The writer of a resumed run: `series.csv` cut to the checkpoint's length, the snapshot
    /// list and the last output time as they were.
    pub(crate) fn resume<const D: usize>(
        folder: RunFolder,
        probes: &Probes<D>,
        write_vtk: bool,
        title: String,
        sleep: Option<SleepBounds>,
        state: &crate::checkpoint::DriverState,
    ) -> Result<Self, OutputError> {
        let series = series::SeriesWriter::resume(
            folder.series(),
            &series::columns(probes, sleep.is_some()),
            probes.report_centre,
            sleep.is_some(),
            state.series_bytes,
            state.series_rows,
        )?;
        let mut collection = vtk::Collection::default();
        for (t, f) in &state.snapshots {
            collection.push(t.0, f.clone());
        }
        Ok(Self {
            series,
            folder,
            collection,
            write_vtk,
            title,
            last_output_time: state.last_output_time.map(|b| b.0),
            sleep,
        })
    }

    /// What a checkpoint records of the writer: series bytes and rows, snapshots, last output.
    pub(crate) fn position(&self) -> (u64, usize, Vec<(f64, String)>, Option<f64>) {
        (
            self.series.bytes(),
            self.series.rows(),
            self.collection.entries.clone(),
            self.last_output_time,
        )
    }

    /// The outputs of one output time: a series row and, with VTK on, a snapshot.
    pub(crate) fn output<const D: usize>(
        &mut self,
        store: &ParticleStore<D>,
        probes: &Probes<D>,
        sample: &Sample<D>,
        dt: f64,
    ) -> Result<(), OutputError> {
        let sleeping = self
            .sleep
            .zip(store.sleep_clock.as_deref())
            .map(|(b, clocks)| b.count(clocks));
        self.series
            .write(sample, dt, probes.robust_front(store), sleeping)?;
        if self.write_vtk {
            let k = self.collection.entries.len();
            let name = format!("snapshot_{k:05}.vtu");
            self.snapshot(store, sample.time, &name)?;
        }
        self.last_output_time = Some(sample.time);
        Ok(())
    }

    /// Rewrite `free_surface.csv` with the profiles kept so far (nothing without the probe).
    pub(crate) fn free_surface<const D: usize>(
        &self,
        probes: &Probes<D>,
    ) -> Result<(), OutputError> {
        match &probes.free_surface {
            Some(fs) => super::free_surface::write(&self.folder.free_surface(), fs),
            None => Ok(()),
        }
    }

    /// The outputs of `sample` unless the last output was at its time (within `eps`): the
    /// final state of a run is always an output (a rest stop falls between output times).
    pub(crate) fn output_unless_written<const D: usize>(
        &mut self,
        store: &ParticleStore<D>,
        probes: &Probes<D>,
        sample: &Sample<D>,
        dt: f64,
        eps: f64,
    ) -> Result<(), OutputError> {
        if self
            .last_output_time
            .is_none_or(|last| (last - sample.time).abs() > eps)
        {
            self.output(store, probes, sample, dt)?;
        }
        Ok(())
    }

    /// A snapshot `vtk/<name>` of `store` at `time`, added to `snapshots.pvd` (written even
    /// with VTK output off: the failure snapshot).
    pub(crate) fn snapshot<const D: usize>(
        &mut self,
        store: &ParticleStore<D>,
        time: f64,
        name: &str,
    ) -> Result<(), OutputError> {
        let dir = self.folder.vtk_dir();
        std::fs::create_dir_all(&dir).map_err(|e| OutputError::new(&dir, e))?;
        vtk::write_snapshot(store, dir.join(name), &self.title)?;
        self.collection
            .push(time, format!("{}/{name}", RunFolder::VTK_DIR));
        self.collection.write(self.folder.pvd())
    }

    pub(crate) fn folder(&self) -> &RunFolder {
        &self.folder
    }

    pub(crate) fn series_rows(&self) -> usize {
        self.series.rows()
    }

    pub(crate) fn snapshots(&self) -> usize {
        self.collection.entries.len()
    }
}
