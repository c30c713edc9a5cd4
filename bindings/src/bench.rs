//! `coachgym._core.bench`: one `coachgym bench` measurement (`coach::bench::measure`) as a dict.

use crate::error::{guard, Error};
use coachgym_coach::bench::measure;
use pyo3::prelude::*;

/// Runs `sessions` default-protocol sessions of `task` (learners `0..sessions` of seed 1, constant
/// alpha = 0.5 guidance) on `threads` threads (0: one per core) after one warm-up session, with the GIL
/// released; returns the figure `coachgym bench --json` prints for it (`ticks`, `seconds`, `ticks_per_s`, ...).
#[pyfunction(name = "bench")]
#[pyo3(signature = (task, sessions = 32, threads = 1))]
pub fn py_bench<'py>(
    py: Python<'py>,
    task: &str,
    sessions: u64,
    threads: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let task = crate::options::task(task)?;
    if !(1..=100_000).contains(&sessions) {
        return Err(Error::invalid(format!("sessions = {sessions}: expected 1 to 100000")).into());
    }
    let figure = py.detach(|| {
        guard(|| {
            let f = measure(task, sessions, threads)?;
            Ok(serde_json::to_string(&f).map_err(coachgym_coach::Error::from)?)
        })
    })?;
    py.import("json")?.call_method1("loads", (figure,))
}
