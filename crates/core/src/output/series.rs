//! `series.csv`: one row per output time, every probe in its own column.
//!
//! Columns: `time_s, dt_s, kinetic_energy_j, front_m, front_p995_m, runout_m,
//! mean_speed_m_s, max_speed_m_s, rms_speed_moving_m_s`, then for each tracked point
//! `<name>_x_m, <name>_y_m[, <name>_z_m], <name>_speed_m_s`, then for each gauge
//! `<name>_elevation_m`, then, in scenes with soil and water, the measured (soil) mass's centre
//! `centre_x_m, centre_y_m[, centre_z_m]`, then, with sleeping on (`numerics.sleep`),
//! `sleeping_particles` (how many are asleep). An empty field means "not defined" (no particle measured, dry
//! gauge). Every row is flushed when written, so a run that stops keeps its rows.

use super::{csv_num, csv_opt, OutputError};
use crate::probes::{Probes, Sample};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The fixed leading columns.
pub const BASE_COLUMNS: [&str; 9] = [
    "time_s",
    "dt_s",
    "kinetic_energy_j",
    "front_m",
    "front_p995_m",
    "runout_m",
    "mean_speed_m_s",
    "max_speed_m_s",
    "rms_speed_moving_m_s",
];

/// Header of a run's series for these probes (`sleeping`: with the sleeping count).
pub fn columns<const D: usize>(probes: &Probes<D>, sleeping: bool) -> Vec<String> {
    let mut c: Vec<String> = BASE_COLUMNS.iter().map(|s| s.to_string()).collect();
    const AXES: [&str; 3] = ["x", "y", "z"];
    for t in &probes.tracked {
        for axis in AXES.iter().take(D) {
            c.push(format!("{}_{axis}_m", t.name));
        }
        c.push(format!("{}_speed_m_s", t.name));
    }
    for g in &probes.gauges {
        c.push(format!("{}_elevation_m", g.name));
    }
    if probes.report_centre {
        for axis in AXES.iter().take(D) {
            c.push(format!("centre_{axis}_m"));
        }
    }
    if sleeping {
        c.push("sleeping_particles".to_string());
    }
    c
}

/// Appends rows to `series.csv`.
pub struct SeriesWriter {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    columns: usize,
    rows: usize,
    /// Rows end with the measured mass's centre ([`Probes::report_centre`]).
    centre: bool,
    /// Rows end with the number of sleeping particles (sleeping on).
    sleeping: bool,
}

impl SeriesWriter {
    /// Create the file and write the header (`centre`: rows end with the centre columns,
    /// `sleeping`: then with the sleeping count).
    pub fn create(
        path: impl AsRef<Path>,
        columns: &[String],
        centre: bool,
        sleeping: bool,
    ) -> Result<Self, OutputError> {
        let path = path.as_ref().to_path_buf();
        let f = std::fs::File::create(&path).map_err(|e| OutputError::new(&path, e))?;
        let mut w = Self {
            path,
            out: std::io::BufWriter::new(f),
            columns: columns.len(),
            rows: 0,
            centre,
            sleeping,
        };
        w.write_line(&columns.join(","))?;
        Ok(w)
    }

    /// Continue `path` from a checkpoint: cut it to the `bytes` it had (rows written after the
    /// checkpoint are written again by the resumed run), `rows` rows so far.
    pub fn resume(
        path: impl AsRef<Path>,
        columns: &[String],
        centre: bool,
        sleeping: bool,
        bytes: u64,
        rows: usize,
    ) -> Result<Self, OutputError> {
        let path = path.as_ref().to_path_buf();
        let f = super::open_cut(&path, bytes)?;
        Ok(Self {
            path,
            out: std::io::BufWriter::new(f),
            columns: columns.len(),
            rows,
            centre,
            sleeping,
        })
    }

    /// Bytes written so far (all flushed).
    pub fn bytes(&self) -> u64 {
        self.out.get_ref().metadata().map(|m| m.len()).unwrap_or(0)
    }

    fn write_line(&mut self, line: &str) -> Result<(), OutputError> {
        writeln!(self.out, "{line}")
            .and_then(|_| self.out.flush())
            .map_err(|e| OutputError::new(&self.path, e))
    }

    /// Write one row for a sample (`dt` = the step that led to it, 0 at the start;
    /// `sleeping`: the number of sleeping particles, written when the writer has its column).
    pub fn write<const D: usize>(
        &mut self,
        sample: &Sample<D>,
        dt: f64,
        front_p995: Option<f64>,
        sleeping: Option<usize>,
    ) -> Result<(), OutputError> {
        let mut f: Vec<String> = vec![
            csv_num(sample.time),
            csv_num(dt),
            csv_num(sample.kinetic_energy_j),
            csv_opt(sample.front_m),
            csv_opt(front_p995),
            csv_opt(sample.runout_m),
            csv_num(sample.mean_speed_m_s),
            csv_num(sample.max_speed_m_s),
            csv_num(sample.rms_speed_moving_m_s),
        ];
        for t in &sample.tracked {
            f.extend(t.position.iter().map(|&x| csv_num(x)));
            f.push(csv_num(t.speed));
        }
        f.extend(sample.gauges.iter().map(|&g| csv_opt(g)));
        if self.centre {
            for a in 0..D {
                f.push(csv_opt(sample.centre.map(|c| c[a])));
            }
        }
        if self.sleeping {
            f.push(sleeping.unwrap_or(0).to_string());
        }
        debug_assert_eq!(f.len(), self.columns, "series row width");
        self.write_line(&f.join(","))?;
        self.rows += 1;
        Ok(())
    }

    /// Rows written so far (header excluded).
    pub fn rows(&self) -> usize {
        self.rows
    }
}

/// A `series.csv` read back (for plots and comparisons): empty fields are NaN.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    pub fn read(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| OutputError::new(path, e))?;
        Self::parse(&text).map_err(|m| OutputError::new(path, m))
    }

    pub fn parse(text: &str) -> Result<Self, String> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines.next().ok_or("empty file: expected a header line")?;
        let columns: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let row: Vec<f64> = line
                .split(',')
                .map(|s| {
                    let s = s.trim();
                    if s.is_empty() {
                        Ok(f64::NAN)
                    } else {
                        s.parse::<f64>()
                            .map_err(|_| format!("line {}: not a number: {s:?}", k + 2))
                    }
                })
                .collect::<Result<_, _>>()?;
            if row.len() != columns.len() {
                return Err(format!(
                    "line {}: {} fields, expected {}",
                    k + 2,
                    row.len(),
                    columns.len()
                ));
            }
            rows.push(row);
        }
        Ok(Self { columns, rows })
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_reads_empty_fields_as_nan_and_rejects_ragged_rows() {
        let s = Series::parse("time_s,front_m\n0,1.5\n0.1,\n").unwrap();
        assert_eq!(s.column("time_s").unwrap(), vec![0.0, 0.1]);
        let f = s.column("front_m").unwrap();
        assert_eq!(f[0], 1.5);
        assert!(f[1].is_nan());
        assert!(Series::parse("a,b\n1\n")
            .unwrap_err()
            .contains("1 fields, expected 2"));
        assert!(Series::parse("a\nx\n")
            .unwrap_err()
            .contains("not a number"));
    }
}
