//! Small parameter checks shared by the laws' `validate` (messages read
//! `must be ≥ 0, got -5`, the field name is added by [`LawError`]).

use crate::law::LawError;

fn fail(field: &'static str, message: String) -> Result<(), LawError> {
    Err(LawError { field, message })
}

/// `v` is a finite number.
pub fn finite(field: &'static str, v: f64) -> Result<(), LawError> {
    if v.is_finite() {
        Ok(())
    } else {
        fail(
            field,
            format!("must be a finite number, got {}", compact_number(v)),
        )
    }
}

/// `v ≥ 0` and finite.
pub fn non_negative(field: &'static str, v: f64) -> Result<(), LawError> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        fail(field, format!("must be ≥ 0, got {}", compact_number(v)))
    }
}

/// `v > 0` and finite.
pub fn positive(field: &'static str, v: f64) -> Result<(), LawError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        fail(field, format!("must be > 0, got {}", compact_number(v)))
    }
}

/// `lo ≤ v < hi` (half-open), finite.
pub fn in_range(field: &'static str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), LawError> {
    finite(field, v)?;
    if v >= lo && v < hi {
        Ok(())
    } else {
        fail(
            field,
            format!(
                "must be in [{}, {}){unit}, got {}",
                compact_number(lo),
                compact_number(hi),
                compact_number(v)
            ),
        )
    }
}

/// `lo < v < hi` (open), finite.
pub fn in_open_range(field: &'static str, v: f64, lo: f64, hi: f64) -> Result<(), LawError> {
    finite(field, v)?;
    if v > lo && v < hi {
        Ok(())
    } else {
        fail(
            field,
            format!(
                "must be in ({}, {}), got {}",
                compact_number(lo),
                compact_number(hi),
                compact_number(v)
            ),
        )
    }
}

/// `v ≤ bound`, with the bound's name in the message.
pub fn at_most(field: &'static str, v: f64, bound: f64, bound_name: &str) -> Result<(), LawError> {
    if v <= bound {
        Ok(())
    } else {
        fail(
            field,
            format!(
                "must be ≤ {bound_name} ({}), got {}",
                compact_number(bound),
                compact_number(v)
            ),
        )
    }
}

/// A number as an error message shows it: the shortest decimal that reads back exactly for
/// everyday magnitudes (1e-3 ≤ |x| < 1e7, e.g. `0.2`, `2500`), compact scientific notation
/// otherwise (`1e308`, `-2.5e-12`), so a huge input never prints as a 309-digit decimal.
/// Every crate's messages use it (core re-exports it as `scene::compact_number`).
pub fn compact_number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-3..1e7).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod compact_tests {
    use super::compact_number;

    #[test]
    fn everyday_numbers_stay_decimal_and_extremes_go_scientific() {
        assert_eq!(compact_number(0.2), "0.2");
        assert_eq!(compact_number(2500.0), "2500");
        assert_eq!(compact_number(1e308), "1e308");
        assert_eq!(compact_number(-2.5e-12), "-2.5e-12");
        assert_eq!(compact_number(0.0), "0");
        assert_eq!(compact_number(f64::INFINITY), "inf");
    }
}
