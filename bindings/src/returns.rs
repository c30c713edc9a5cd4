//! `coachgym._core.baseline_returns`: every default-sweep baseline's mean episode return (Rust
//! `coachgym_coach::returns`), for the environments' reference scores.

use crate::error::{guard, Error};
use crate::options;
use coachgym_coach::returns::baseline_returns;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Runs every default-sweep baseline of `task` on novice learners `0..learners` of each seed in `seeds`,
/// one paper-protocol session each, with the reward `reward`, `assist_cost` and `probe_settle` (as `Env`'s), on `threads`
/// threads (0: one per core), the GIL released. Returns one dict per baseline, in the sweep's order: `name`,
/// `mean` and `se` (mean episode return and its standard error), `episodes`.
#[pyfunction(name = "baseline_returns")]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (task, seeds, learners, reward = "retention", assist_cost = 0.0,
                    probe_settle = coachgym_env::session::DEFAULT_PROBE_SETTLE as i64,
                    threads = 0))]
pub fn py_baseline_returns<'py>(
    py: Python<'py>,
    task: &str,
    seeds: Vec<u64>,
    learners: u64,
    reward: &str,
    assist_cost: f64,
    probe_settle: i64,
    threads: usize,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let task = options::task(task)?;
    let reward = options::reward(reward, assist_cost, probe_settle)?;
    let pool = coachgym_coach::rollout::pool(threads).map_err(Error::from)?;
    let rows =
        py.detach(|| guard(|| Ok(baseline_returns(&pool, task, reward, &seeds, learners)?)))?;
    rows.into_iter()
        .map(|r| {
            let d = PyDict::new(py);
            d.set_item("name", r.name)?;
            d.set_item("mean", r.mean)?;
            d.set_item("se", r.se)?;
            d.set_item("episodes", r.episodes)?;
            Ok(d)
        })
        .collect()
}
