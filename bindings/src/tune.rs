//! `coachgym._core.tune`: a whole `coachgym tune` (`coach::tune::run`), its report as the CLI's JSON in dicts.

use crate::error::{guard, Error};
use coachgym_coach::tune::{run, TuneConfig, TuneOptions};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

/// The config from TOML or JSON text, a dict (as JSON), or `None` with `task` (that task's embedded default).
pub(crate) fn config(
    config: Option<&Bound<'_, PyAny>>,
    task: Option<&str>,
) -> PyResult<TuneConfig> {
    let parsed = match (config, task) {
        (Some(_), Some(_)) => {
            return Err(Error::invalid("tune: give config or task, not both").into());
        }
        (None, None) => return Err(Error::invalid("tune: give config or task").into()),
        (None, Some(t)) => return Ok(TuneConfig::default_for(crate::options::task(t)?)),
        (Some(c), None) => match c.extract::<String>() {
            Ok(text) => TuneConfig::from_text(&text),
            Err(_) => {
                let text: String = c
                    .py()
                    .import("json")?
                    .call_method1("dumps", (c,))?
                    .extract()?;
                TuneConfig::from_json(&text)
            }
        },
    };
    Ok(parsed.map_err(Error::from)?)
}

/// Runs `coachgym tune` on `config` (TOML or JSON text, or a dict) or on `task`'s embedded default, writing
/// its files (checkpoints, sweeps, plots, `report.json`, the policy file) to `out`, on `threads` threads with
/// the GIL released; `seed` overrides the training seed; `resume=True` continues an interrupted tune in `out`.
/// Returns the report, the same object `coachgym tune --json` prints.
#[pyfunction(name = "tune")]
#[pyo3(signature = (config, out, task = None, seed = None, threads = 0, resume = false))]
pub fn py_tune<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
    out: PathBuf,
    task: Option<&str>,
    seed: Option<u64>,
    threads: usize,
    resume: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let mut config = self::config(config, task)?;
    if let Some(s) = seed {
        config.seed = s;
    }
    let stop = AtomicBool::new(false);
    let report = py.detach(|| {
        guard(|| {
            config.validate()?;
            let options = TuneOptions {
                out: &out,
                threads,
                resume,
                stop: &stop,
                progress: false,
                evaluator: None,
            };
            let report = run(&config, &options)?;
            Ok(serde_json::to_string(&report).map_err(coachgym_coach::Error::from)?)
        })
    })?;
    py.import("json")?.call_method1("loads", (report,))
}
