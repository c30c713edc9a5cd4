//! Input checks shared by the statistics routines: each error names the argument and the problem.

use crate::{Error, Result};

/// Builds an [`Error`] for argument `name`.
pub(crate) fn err(name: &'static str, reason: impl Into<String>) -> Error {
    Error {
        name,
        reason: reason.into(),
    }
}

/// Checks that `x` has at least `min` values and that all are finite.
pub(crate) fn samples(name: &'static str, x: &[f64], min: usize) -> Result<()> {
    if x.len() < min {
        return Err(err(
            name,
            format!("has {} values; need at least {min}", x.len()),
        ));
    }
    finite_all(name, x)
}

/// Checks that every value of `x` is finite, naming the first offending index.
pub(crate) fn finite_all(name: &'static str, x: &[f64]) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(err(
            name,
            format!("value [{i}] is {}; all values must be finite", x[i]),
        )),
        None => Ok(()),
    }
}

/// Checks that argument `name` (of length `len`) has as many values as argument `other` (of length `other_len`).
pub(crate) fn same_length(
    name: &'static str,
    len: usize,
    other: &str,
    other_len: usize,
) -> Result<()> {
    if len == other_len {
        return Ok(());
    }
    Err(err(
        name,
        format!("has {len} values but {other} has {other_len}"),
    ))
}

/// Checks that a confidence `level` lies strictly between 0 and 1.
pub(crate) fn level(name: &'static str, level: f64) -> Result<f64> {
    if level.is_finite() && level > 0.0 && level < 1.0 {
        Ok(level)
    } else {
        Err(err(name, format!("= {level}; must satisfy 0 < {name} < 1")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_argument_and_index() {
        let e = samples("x", &[1.0, f64::NAN], 1).unwrap_err().to_string();
        assert!(
            e.contains("x") && e.contains("[1]") && e.contains("NaN"),
            "{e}"
        );
        let e = samples("y", &[1.0], 2).unwrap_err().to_string();
        assert!(e.starts_with("y:") && e.contains("at least 2"), "{e}");
        assert!(level("level", 1.0).is_err());
        assert!(level("level", f64::NAN).is_err());
        assert_eq!(level("level", 0.95).unwrap(), 0.95);
    }
}
