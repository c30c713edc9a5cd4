//! `coachgym._core.paired`: the paired comparison of `coachgym-stats` (`paired`), its result as a dict.

use crate::error::{guard, Error};
use coachgym_stats::{paired, PMethod};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Paired comparison of `x` against `y` measured on the same learners (differences `x - y`), at confidence
/// `level` (default 0.95): `n`, `mean_diff` with its Student-t interval `lower`/`upper`, the two-sided Wilcoxon
/// signed-rank `statistic` and `p` (`p_method` `"exact"` or `"normal"`), the matched-pairs `rank_biserial`
/// correlation, Cohen's `cohen_dz`, and `x_lower`/`x_higher`, the pairs where `x` is below/above `y`
/// (Rust `coachgym_stats::paired`, which matches R's `t.test` and `wilcox.test` with `paired = TRUE`).
#[pyfunction(name = "paired")]
#[pyo3(signature = (x, y, level = 0.95))]
pub fn py_paired<'py>(
    py: Python<'py>,
    x: Vec<f64>,
    y: Vec<f64>,
    level: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = guard(|| paired(&x, &y, level).map_err(|e| Error::invalid(format!("paired: {e}"))))?;
    let d = PyDict::new(py);
    d.set_item("n", p.n)?;
    d.set_item("mean_diff", p.mean_diff)?;
    d.set_item("lower", p.lower)?;
    d.set_item("upper", p.upper)?;
    d.set_item("level", level)?;
    d.set_item("statistic", p.test.statistic)?;
    d.set_item("p", p.test.p)?;
    let method = match p.test.method {
        PMethod::Exact => "exact",
        PMethod::Normal { .. } => "normal",
    };
    d.set_item("p_method", method)?;
    d.set_item("rank_biserial", p.rank_biserial)?;
    d.set_item("cohen_dz", p.cohen_dz)?;
    d.set_item("x_lower", p.x_lower)?;
    d.set_item("x_higher", p.x_higher)?;
    Ok(d)
}
