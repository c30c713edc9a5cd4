//! `coachgym._core.sweep`: a whole sweep (`coach::sweep::execute` + `summarise`), results as NumPy arrays
//! and the summary as plain dicts. Ctrl-C in Python stops it the way the CLI's does (finished chunks saved).
//! Beside it, the chunk seam (`coach::sweep::chunk`) for drivers that spread chunks over processes:
//! `sweep_chunk`, `sweep_append`, `sweep_done`, `sweep_summary`.

use crate::error::{guard, Error};
use coachgym_coach::sweep::{
    chunk, execute, summarise, ExecuteOptions, LearnerRecord, SweepConfig, SweepResults,
};
use numpy::{PyArray1, PyArrayMethods as _};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

fn json_loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

fn to_json<T: serde::Serialize>(value: &T) -> Result<String, Error> {
    serde_json::to_string(value).map_err(|e| Error::from(coachgym_coach::Error::from(e)))
}

/// The config from `None` (the embedded default), TOML or JSON text, or a dict (as JSON).
pub(crate) fn config(config: Option<&Bound<'_, PyAny>>) -> PyResult<SweepConfig> {
    let Some(config) = config else {
        return Ok(SweepConfig::default_config());
    };
    let parsed = match config.extract::<String>() {
        Ok(text) => SweepConfig::from_text(&text),
        Err(_) => {
            let text: String = config
                .py()
                .import("json")?
                .call_method1("dumps", (config,))?
                .extract()?;
            SweepConfig::from_json(&text)
        }
    };
    Ok(parsed.map_err(Error::from)?)
}

/// One schedule's records as arrays: one row per learner, one column per trial.
fn schedule<'py>(
    py: Python<'py>,
    results: &SweepResults,
    records: &[LearnerRecord],
    s: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let sc = &results.config.schedules[s];
    let rows = records.len();
    let width = records.iter().map(|r| r.score.len()).max().unwrap_or(0);
    let matrix = |f: &dyn Fn(&LearnerRecord, usize) -> Option<f64>| {
        let mut v = vec![f64::NAN; rows * width];
        for (i, r) in records.iter().enumerate() {
            for t in 0..r.score.len() {
                v[i * width + t] = f(r, t).unwrap_or(f64::NAN);
            }
        }
        PyArray1::from_vec(py, v).reshape([rows, width])
    };
    let d = PyDict::new(py);
    d.set_item("name", &sc.name)?;
    d.set_item("task", sc.task.name())?;
    d.set_item("policy", json_loads(py, &to_json(&sc.policy)?)?)?;
    d.set_item("error_m", matrix(&|r, t| r.error_m[t])?)?;
    d.set_item("score", matrix(&|r, t| Some(r.score[t]))?)?;
    d.set_item("alpha", matrix(&|r, t| Some(r.alpha[t]))?)?;
    d.set_item("c", matrix(&|r, t| Some(r.c[t]))?)?;
    let per = |f: fn(&LearnerRecord) -> f64| -> Vec<f64> { records.iter().map(f).collect() };
    d.set_item(
        "total_reward",
        PyArray1::from_vec(py, per(|r| r.total_reward)),
    )?;
    let learners: Vec<u64> = records.iter().map(|r| r.learner).collect();
    d.set_item("learner", PyArray1::from_vec(py, learners))?;
    let ticks: Vec<u64> = records.iter().map(|r| r.ticks).collect();
    d.set_item("ticks", PyArray1::from_vec(py, ticks))?;
    Ok(d)
}

/// Runs the sweep `config` (`None`: the CLI's default config; TOML or JSON text; or a dict), saving its
/// results as the Parquet dataset `out/results/` (created; `resume=True` continues an interrupted one), on
/// `threads` threads with the GIL released. Returns `{"summary": ..., "schedules": [...], "out": ...,
/// "dataset": ...}`: the summary as the CLI's JSON (ranking, group tests, metrics) in plain dicts, and with
/// `arrays=True` (the default) per schedule its `name`, `task`, `policy` and arrays `error_m` (NaN for a
/// miss), `score`, `alpha`, `c` (learners x trials), `learner`, `total_reward`, `ticks` (the whole sweep in
/// memory: pass `arrays=False` for a large one and read the dataset with polars or pyarrow).
#[pyfunction(name = "sweep")]
#[pyo3(signature = (config, out, threads = 0, resume = false, arrays = true))]
pub fn py_sweep<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
    out: PathBuf,
    threads: usize,
    resume: bool,
    arrays: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let config = self::config(config)?;
    let stop = AtomicBool::new(false);
    let results = py.detach(|| {
        guard(|| {
            let options = ExecuteOptions {
                out: &out,
                threads,
                resume,
                stop: &stop,
                format: Default::default(),
            };
            // Called on this thread after every saved chunk: a pending Ctrl-C stops the sweep.
            let mut progress = |_: u64, _: u64| {
                if Python::attach(|py| py.check_signals()).is_err() {
                    stop.store(true, Ordering::SeqCst);
                }
            };
            Ok(execute(&config, &options, &mut progress)?)
        })
    });
    let results = match results {
        Ok(r) => r,
        Err(e) if stop.load(Ordering::SeqCst) => {
            return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(e.message));
        }
        Err(e) => return Err(e.into()),
    };
    let summary = py.detach(|| guard(|| to_json(&summarise(&results)?)))?;
    let d = PyDict::new(py);
    d.set_item("summary", json_loads(py, &summary)?)?;
    let schedules = PyList::empty(py);
    if arrays {
        let records = py.detach(|| guard(|| Ok(results.records()?)))?;
        for (s, r) in records.iter().enumerate() {
            schedules.append(schedule(py, &results, r, s)?)?;
        }
    }
    d.set_item("schedules", schedules)?;
    d.set_item("dataset", out.join(coachgym_coach::sweep::DATASET_DIR))?;
    d.set_item("out", out)?;
    Ok(d)
}

/// The config, checked.
fn checked(config: Option<&Bound<'_, PyAny>>) -> PyResult<SweepConfig> {
    let c = self::config(config)?;
    guard(|| Ok(c.validate()?))?;
    Ok(c)
}

/// Computes chunk `chunk` of schedule `schedule` of `config` on `threads` threads (GIL released) and returns
/// the bytes of its Parquet file (`coach::sweep::chunk::run_chunk` + `encode_chunk`): what `sweep_append`
/// saves, the same bytes on any machine.
#[pyfunction(name = "sweep_chunk")]
#[pyo3(signature = (config, schedule, chunk, threads = 0))]
pub fn py_sweep_chunk<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
    schedule: usize,
    chunk: u64,
    threads: usize,
) -> PyResult<Bound<'py, PyBytes>> {
    let config = checked(config)?;
    let bytes = py.detach(|| {
        guard(|| {
            let c = chunk::run_chunk(&config, schedule, chunk, threads)?;
            Ok(chunk::encode_chunk(&config, &c)?)
        })
    })?;
    Ok(PyBytes::new(py, &bytes))
}

/// Saves a chunk file's bytes (from `sweep_chunk`, checked against `config`) into the dataset of the out dir
/// `out`, atomically. Returns `False` when that chunk was already saved (nothing written).
#[pyfunction(name = "sweep_append")]
pub fn py_sweep_append(
    py: Python<'_>,
    config: Option<&Bound<'_, PyAny>>,
    out: PathBuf,
    data: &[u8],
) -> PyResult<bool> {
    let config = checked(config)?;
    let saved = py.detach(|| {
        guard(|| {
            let c = chunk::decode_chunk(&config, data.to_vec())?;
            Ok(chunk::append_chunk(&out, &config, &c)?)
        })
    })?;
    Ok(saved)
}

/// The `(schedule, chunk)` ids of the chunks of `config` saved whole in the out dir `out`, sorted.
#[pyfunction(name = "sweep_done")]
pub fn py_sweep_done(
    py: Python<'_>,
    config: Option<&Bound<'_, PyAny>>,
    out: PathBuf,
) -> PyResult<Vec<(usize, u64)>> {
    let config = checked(config)?;
    let done = py.detach(|| guard(|| Ok(chunk::done_chunks(&out, &config)?)))?;
    Ok(done)
}

/// The summary of the finished sweep `config` in the out dir `out`, as the CLI's JSON in plain dicts.
#[pyfunction(name = "sweep_summary")]
pub fn py_sweep_summary<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
    out: PathBuf,
) -> PyResult<Bound<'py, PyAny>> {
    let config = checked(config)?;
    let text = py.detach(|| guard(|| to_json(&chunk::summary(&out, &config)?)))?;
    json_loads(py, &text)
}
