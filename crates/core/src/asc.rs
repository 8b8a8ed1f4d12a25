//! ESRI ASCII grid (`.asc`) import into a [`Heightfield`].
//!
//! Format (ESRI "ASCII raster"): a header of `key value` lines — `ncols`, `nrows`,
//! `xllcorner` or `xllcenter`, `yllcorner` or `yllcenter`, `cellsize`, optionally
//! `NODATA_value` (keys case-insensitive, any order) — then `nrows × ncols` numbers, rows
//! from NORTH to SOUTH, each row west to east. Values are usually one row per line; any
//! whitespace layout is accepted as long as the total count is right.
//!
//! The grid is cell-registered: with `xllcorner`, the value of column `i` sits at the cell
//! centre `xllcorner + (i + 1/2)·cellsize` (with `xllcenter`, at `xllcenter + i·cellsize`), and
//! likewise in y. The heightfield's nodes are these cell centres, with `j` increasing
//! NORTHWARD, so file row `r` becomes `j = nrows − 1 − r`.
//!
//! A NODATA value inside the grid is rejected (the terrain would have a hole): fill or crop
//! the grid before use. Every error carries the 1-based line number.

use crate::geometry::Heightfield;
use std::path::Path;

/// Why an `.asc` file cannot be used as terrain.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AscError {
    #[error("cannot read {path}: {message}")]
    Io { path: String, message: String },
    /// `line` is 1-based.
    #[error("line {line}: {message}")]
    Format { line: usize, message: String },
}

fn fmt_err(line: usize, message: impl Into<String>) -> AscError {
    AscError::Format {
        line,
        message: message.into(),
    }
}

/// Read an ESRI ASCII grid file.
pub fn read_asc(path: &Path) -> Result<Heightfield, AscError> {
    let text = std::fs::read_to_string(path).map_err(|e| AscError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    parse_asc(&text)
}

/// Parse the text of an ESRI ASCII grid (see the module doc).
pub fn parse_asc(text: &str) -> Result<Heightfield, AscError> {
    let mut ncols: Option<(usize, usize)> = None; // (value, line)
    let mut nrows: Option<(usize, usize)> = None;
    let mut xll: Option<(f64, bool)> = None; // (value, is_corner)
    let mut yll: Option<(f64, bool)> = None;
    let mut cellsize: Option<f64> = None;
    let mut nodata: Option<f64> = None;

    let mut lines = text.lines().enumerate().peekable();
    let mut last_line = 0;
    // Header: lines whose first token starts with a letter.
    while let Some(&(idx, line)) = lines.peek() {
        let lineno = idx + 1;
        let mut tok = line.split_whitespace();
        let Some(key) = tok.next() else {
            lines.next();
            last_line = lineno;
            continue;
        };
        // Data starts at the first line that does not begin with a letter, or, once the five
        // required keys are known, at any line other than NODATA_value (so a non-numeric first
        // value is reported as such, not as an unknown key).
        let complete = ncols.is_some()
            && nrows.is_some()
            && xll.is_some()
            && yll.is_some()
            && cellsize.is_some();
        if !key.starts_with(|c: char| c.is_ascii_alphabetic())
            || (complete && !key.eq_ignore_ascii_case("nodata_value"))
        {
            break;
        }
        lines.next();
        last_line = lineno;
        let Some(val) = tok.next() else {
            return Err(fmt_err(lineno, format!("header key '{key}' has no value")));
        };
        if let Some(extra) = tok.next() {
            return Err(fmt_err(
                lineno,
                format!("unexpected '{extra}' after '{key} {val}'"),
            ));
        }
        let num = |what: &str| -> Result<f64, AscError> {
            val.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| fmt_err(lineno, format!("{what}: '{val}' is not a finite number")))
        };
        let count = |what: &str| -> Result<usize, AscError> {
            val.parse::<usize>().map_err(|_| {
                fmt_err(
                    lineno,
                    format!("{what}: '{val}' is not a non-negative integer"),
                )
            })
        };
        match key.to_ascii_lowercase().as_str() {
            "ncols" => ncols = Some((count("ncols")?, lineno)),
            "nrows" => nrows = Some((count("nrows")?, lineno)),
            "xllcorner" => xll = Some((num("xllcorner")?, true)),
            "xllcenter" => xll = Some((num("xllcenter")?, false)),
            "yllcorner" => yll = Some((num("yllcorner")?, true)),
            "yllcenter" => yll = Some((num("yllcenter")?, false)),
            "cellsize" => cellsize = Some(num("cellsize")?),
            "nodata_value" => {
                nodata = Some(val.parse::<f64>().map_err(|_| {
                    fmt_err(lineno, format!("NODATA_value: '{val}' is not a number"))
                })?)
            }
            other => {
                return Err(fmt_err(
                    lineno,
                    format!(
                        "unknown header key '{other}' (expected ncols, nrows, xllcorner|xllcenter, \
                         yllcorner|yllcenter, cellsize, NODATA_value)"
                    ),
                ))
            }
        }
    }
    let header_end = last_line.max(1);
    let missing = |k: &str| fmt_err(header_end, format!("header has no '{k}'"));
    let (ncols, ncols_line) = ncols.ok_or_else(|| missing("ncols"))?;
    let (nrows, nrows_line) = nrows.ok_or_else(|| missing("nrows"))?;
    let (xll, x_corner) = xll.ok_or_else(|| missing("xllcorner or xllcenter"))?;
    let (yll, y_corner) = yll.ok_or_else(|| missing("yllcorner or yllcenter"))?;
    let cellsize = cellsize.ok_or_else(|| missing("cellsize"))?;
    if ncols < 2 {
        return Err(fmt_err(
            ncols_line,
            format!("ncols must be ≥ 2 for a terrain, got {ncols}"),
        ));
    }
    if nrows < 2 {
        return Err(fmt_err(
            nrows_line,
            format!("nrows must be ≥ 2 for a terrain, got {nrows}"),
        ));
    }
    if cellsize <= 0.0 {
        return Err(fmt_err(
            header_end,
            format!("cellsize must be > 0, got {cellsize}"),
        ));
    }
    let total = ncols
        .checked_mul(nrows)
        .ok_or_else(|| fmt_err(ncols_line, "grid too large"))?;
    // Every value takes at least two bytes (a digit and a separator): a header declaring more
    // cells than the file can hold is refused before anything is allocated for them.
    let room = text.len() / 2 + 1;
    if total > room {
        return Err(fmt_err(
            ncols_line,
            format!(
                "nrows × ncols = {nrows} × {ncols} = {total:.3e} values declared, but the file \
                 ({} bytes) can hold at most {room:.3e}",
                text.len()
            ),
        ));
    }

    // Data: tokens in file order (north row first).
    let mut values: Vec<f64> = Vec::with_capacity(total);
    for (idx, line) in lines {
        let lineno = idx + 1;
        last_line = lineno;
        for tok in line.split_whitespace() {
            let k = values.len();
            if k >= total {
                return Err(fmt_err(
                    lineno,
                    format!(
                        "more values than nrows × ncols = {nrows} × {ncols} = {total} (extra '{tok}')"
                    ),
                ));
            }
            let (r, c) = (k / ncols, k % ncols);
            let v: f64 = tok.parse().map_err(|_| {
                fmt_err(
                    lineno,
                    format!(
                        "'{tok}' is not a number (row {} of {nrows}, column {} of {ncols})",
                        r + 1,
                        c + 1
                    ),
                )
            })?;
            if nodata == Some(v) {
                return Err(fmt_err(
                    lineno,
                    format!(
                        "NODATA value {v} at row {} column {}: the terrain must be complete \
                         (fill or crop the grid)",
                        r + 1,
                        c + 1
                    ),
                ));
            }
            if !v.is_finite() {
                return Err(fmt_err(lineno, format!("'{tok}' is not a finite height")));
            }
            values.push(v);
        }
    }
    if values.len() < total {
        return Err(fmt_err(
            last_line.max(1),
            format!(
                "file ends after {} of {total} values (nrows × ncols = {nrows} × {ncols}): truncated",
                values.len()
            ),
        ));
    }

    let x0 = if x_corner { xll + 0.5 * cellsize } else { xll };
    let y0 = if y_corner { yll + 0.5 * cellsize } else { yll };
    let mut z = vec![0.0; total];
    for r in 0..nrows {
        let j = nrows - 1 - r;
        z[j * ncols..(j + 1) * ncols].copy_from_slice(&values[r * ncols..(r + 1) * ncols]);
    }
    Ok(Heightfield {
        origin: [x0, y0],
        spacing: cellsize,
        nx: ncols,
        ny: nrows,
        z,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Write `text` to a unique temporary file and return its path.
    fn temp_file(text: &str) -> std::path::PathBuf {
        static N: AtomicUsize = AtomicUsize::new(0);
        let k = N.fetch_add(1, Ordering::Relaxed);
        let p =
            std::env::temp_dir().join(format!("landslide-asc-test-{}-{k}.asc", std::process::id()));
        std::fs::write(&p, text).unwrap();
        p
    }

    const GOOD: &str = "ncols 3\nnrows 2\nxllcorner 100.0\nyllcorner 200.0\ncellsize 10\n\
                        NODATA_value -9999\n1 2 3\n4 5 6\n";

    #[test]
    fn good_file_rows_north_to_south() {
        let p = temp_file(GOOD);
        let hf = read_asc(&p).unwrap();
        std::fs::remove_file(&p).ok();
        // Cell centres: x0 = xllcorner + cellsize/2 (ESRI cell registration).
        assert_eq!(hf.origin, [105.0, 205.0]);
        assert_eq!((hf.nx, hf.ny, hf.spacing), (3, 2, 10.0));
        // The first file row (1 2 3) is the northern one, j = 1.
        assert_eq!(hf.z, vec![4.0, 5.0, 6.0, 1.0, 2.0, 3.0]);
        // Column 1 (x = 115), halfway between the rows (y = 210): bilinear h = (5 + 2)/2.
        assert_eq!(hf.height(115.0, 210.0), 3.5);
    }

    #[test]
    fn xllcenter_and_wrapped_rows() {
        let hf = parse_asc("NCOLS 2\nNROWS 2\nXLLCENTER 0\nYLLCENTER 0\nCELLSIZE 1\n7\n8 9\n10\n")
            .unwrap();
        assert_eq!(hf.origin, [0.0, 0.0]);
        assert_eq!(hf.z, vec![9.0, 10.0, 7.0, 8.0]);
    }

    #[test]
    fn truncated_file_names_last_line() {
        let p = temp_file("ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5 6\n");
        let e = read_asc(&p).unwrap_err();
        std::fs::remove_file(&p).ok();
        assert_eq!(
            e.to_string(),
            "line 7: file ends after 6 of 9 values (nrows × ncols = 3 × 3): truncated"
        );
    }

    #[test]
    fn non_numeric_value_names_its_line() {
        let e = parse_asc("ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 x4\n")
            .unwrap_err();
        assert_eq!(
            e,
            fmt_err(7, "'x4' is not a number (row 2 of 2, column 2 of 2)")
        );
    }

    #[test]
    fn non_numeric_first_value_is_data_not_header() {
        let e = parse_asc("ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nabc 2\n3 4\n")
            .unwrap_err();
        assert_eq!(
            e,
            fmt_err(6, "'abc' is not a number (row 1 of 2, column 1 of 2)")
        );
    }

    #[test]
    fn nodata_inside_is_rejected() {
        let e = parse_asc(
            "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nnodata_value -9999\n1 -9999\n3 4\n",
        )
        .unwrap_err();
        let AscError::Format { line, message } = e else {
            panic!("not a format error")
        };
        assert_eq!(line, 7);
        assert!(
            message.contains("NODATA value -9999 at row 1 column 2"),
            "{message}"
        );
    }

    #[test]
    fn wrong_counts_and_header_errors() {
        let extra =
            parse_asc("ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4 5\n")
                .unwrap_err();
        assert!(matches!(extra, AscError::Format { line: 7, .. }), "{extra}");
        let no_cell =
            parse_asc("ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\n1 2\n3 4\n").unwrap_err();
        assert_eq!(no_cell.to_string(), "line 4: header has no 'cellsize'");
        let small = parse_asc("ncols 1\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1\n2\n")
            .unwrap_err();
        assert!(matches!(small, AscError::Format { line: 1, .. }), "{small}");
        let missing = read_asc(Path::new("/nonexistent/landslide.asc")).unwrap_err();
        assert!(matches!(missing, AscError::Io { .. }));
    }
}
