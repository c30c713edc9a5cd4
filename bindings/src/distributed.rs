//! `coachgym._core` for `coachgym.distributed` (Ray): converts the sweep's chunk seam
//! (`coach::sweep::chunk`) and the tune's candidate seam (`coach::tune::remote`); Python only schedules.

use crate::error::{guard, Error};
use coachgym_coach::sweep::{
    chunk_ids, compute_chunk, config_from_wire, config_to_wire, ChunkStore, SweepConfig,
};
use coachgym_coach::tune::{
    evaluate_candidate, run, tune_config_from_wire, tune_config_to_wire, CandidateEvaluator,
    TuneConfig, TuneOptions,
};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Mutex;

fn json_loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// The sweep config as sent to workers (JSON text): from the file `path` (TOML, or JSON when it ends in
/// `.json`; population files relative to it), else from `config` (`None`: the embedded default; TOML or JSON
/// text; a dict), as `coachgym sweep --config` reads it.
#[pyfunction]
#[pyo3(signature = (config = None, path = None))]
pub fn sweep_wire_config(
    config: Option<&Bound<'_, PyAny>>,
    path: Option<PathBuf>,
) -> PyResult<String> {
    let c = match (&path, config) {
        (Some(_), Some(_)) => return Err(Error::invalid("give config or path, not both").into()),
        (Some(p), None) => {
            let c = SweepConfig::load(p).map_err(Error::from)?;
            c.validate_as(&p.display().to_string())
                .map_err(Error::from)?;
            c
        }
        (None, c) => crate::sweep::config(c)?,
    };
    Ok(config_to_wire(&c).map_err(Error::from)?)
}

/// One chunk as Python sees it: `(schedule, chunk, schedule name, first learner, end learner)`.
type ChunkRow = (usize, u64, String, u64, u64);

/// Every chunk of the wire config as a [`ChunkRow`], schedule by schedule.
#[pyfunction]
pub fn sweep_chunks(config: &str) -> PyResult<Vec<ChunkRow>> {
    let c = config_from_wire(config).map_err(Error::from)?;
    Ok(chunk_ids(&c)
        .into_iter()
        .map(|(s, k)| {
            let r = c.chunk_learners(k);
            (s, k, c.schedules[s].name.clone(), r.start, r.end)
        })
        .collect())
}

/// Computes chunk `chunk` of schedule `schedule` of the wire config on `threads` threads with the GIL
/// released; returns its record (bytes) for `SweepStore.append`.
#[pyfunction]
#[pyo3(signature = (config, schedule, chunk, threads = 1))]
pub fn sweep_compute_chunk<'py>(
    py: Python<'py>,
    config: &str,
    schedule: usize,
    chunk: u64,
    threads: usize,
) -> PyResult<Bound<'py, PyBytes>> {
    let record = py.detach(|| {
        guard(|| {
            let c = config_from_wire(config)?;
            Ok(compute_chunk(&c, (schedule, chunk), threads)?)
        })
    })?;
    Ok(PyBytes::new(py, &record))
}

/// An out dir filled with chunk records computed elsewhere, locked while open: the results file of
/// `coachgym sweep --out`.
#[pyclass(module = "coachgym._core", name = "SweepStore")]
pub struct PySweepStore {
    inner: Mutex<Option<ChunkStore>>,
}

impl PySweepStore {
    fn with<T>(&self, f: impl FnOnce(&mut ChunkStore) -> Result<T, Error>) -> PyResult<T> {
        let mut g = self.inner.lock().expect("store lock");
        let store = g
            .as_mut()
            .ok_or_else(|| Error::invalid("the sweep store is closed"))?;
        Ok(guard(|| f(store))?)
    }
}

#[pymethods]
impl PySweepStore {
    /// `SweepStore(out, config, resume=False, progress=False)`: locks `out` and starts its results file for
    /// the wire config, or continues it with `resume`; `progress` draws a bar on stderr (learners, learners
    /// per second, ETA, chunks).
    #[new]
    #[pyo3(signature = (out, config, resume = false, progress = false))]
    fn new(out: PathBuf, config: &str, resume: bool, progress: bool) -> PyResult<Self> {
        let store = guard(|| {
            let c = config_from_wire(config)?;
            Ok(ChunkStore::open(&out, &c, resume, progress)?)
        })?;
        Ok(Self {
            inner: Mutex::new(Some(store)),
        })
    }

    /// The chunks saved, as `(schedule, chunk)` pairs.
    fn done(&self) -> PyResult<Vec<(usize, u64)>> {
        self.with(|s| Ok(s.done()))
    }

    /// The chunks still to compute, as `(schedule, chunk)` pairs.
    fn missing(&self) -> PyResult<Vec<(usize, u64)>> {
        self.with(|s| Ok(s.missing()))
    }

    /// Learner sessions saved.
    fn sessions(&self) -> PyResult<u64> {
        self.with(|s| Ok(s.sessions()))
    }

    /// Saves one record durably; returns `(schedule, chunk, new)`, `new` false for a chunk already saved.
    fn append(&self, record: &[u8]) -> PyResult<(usize, u64, bool)> {
        self.with(|s| {
            let ((schedule, chunk), new) = s.append(record)?;
            Ok((schedule, chunk, new))
        })
    }

    /// With every chunk saved, writes the summary, tables and plots as `coachgym sweep` does and closes the
    /// store; returns `{"summary": ..., "table": text, "files": [...]}`. Missing chunks raise, keeping the
    /// out dir for `resume=True`.
    fn finish<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let store = self
            .inner
            .lock()
            .expect("store lock")
            .take()
            .ok_or_else(|| Error::invalid("the sweep store is closed"))?;
        let (summary, table, files) = py.detach(|| {
            guard(|| {
                let f = store.finish()?;
                let summary = serde_json::to_string(&f.summary)
                    .map_err(|e| Error::from(coachgym_coach::Error::from(e)))?;
                Ok((summary, f.table, f.files))
            })
        })?;
        let d = PyDict::new(py);
        d.set_item("summary", json_loads(py, &summary)?)?;
        d.set_item("table", table)?;
        d.set_item("files", files)?;
        Ok(d)
    }

    /// Closes the store (releasing the out dir's lock), keeping every saved chunk.
    fn close(&self) {
        if let Some(s) = self.inner.lock().expect("store lock").take() {
            drop(s);
        }
    }
}

/// The tune config as sent to workers (JSON text): from the file `path`, else `config` (TOML or JSON text, a
/// dict) or `task`'s embedded default; `seed` overrides the training seed.
#[pyfunction]
#[pyo3(signature = (config = None, path = None, task = None, seed = None))]
pub fn tune_wire_config(
    config: Option<&Bound<'_, PyAny>>,
    path: Option<PathBuf>,
    task: Option<&str>,
    seed: Option<u64>,
) -> PyResult<String> {
    let mut c = match (&path, config, task) {
        (Some(p), None, None) => TuneConfig::load(p).map_err(Error::from)?,
        (Some(_), _, _) => {
            return Err(Error::invalid("tune: give path, config or task, one of them").into())
        }
        (None, c, t) => crate::tune::config(c, t)?,
    };
    if let Some(s) = seed {
        c.seed = s;
    }
    c.validate().map_err(Error::from)?;
    Ok(tune_config_to_wire(&c).map_err(Error::from)?)
}

/// The number of searches of the wire tune config and each one's name.
#[pyfunction]
pub fn tune_searches(config: &str) -> PyResult<Vec<String>> {
    let c = tune_config_from_wire(config).map_err(Error::from)?;
    Ok(c.search.iter().map(|s| s.name.clone()).collect())
}

/// The objective of search `search` of the wire tune config at `x`, on `threads` threads with the GIL
/// released: what one Ray task computes for one candidate.
#[pyfunction]
#[pyo3(signature = (config, search, x, threads = 1))]
pub fn tune_evaluate(
    py: Python<'_>,
    config: &str,
    search: usize,
    x: Vec<f64>,
    threads: usize,
) -> PyResult<f64> {
    Ok(py.detach(|| {
        guard(|| {
            let c = tune_config_from_wire(config)?;
            Ok(evaluate_candidate(&c, search, &x, threads)?)
        })
    })?)
}

/// Calls a Python function `evaluate(search, xs) -> list[float]` for each generation; keeps its exception.
struct PyEvaluator {
    evaluate: Py<PyAny>,
    raised: Mutex<Option<PyErr>>,
}

impl CandidateEvaluator for PyEvaluator {
    fn evaluate(&self, search: usize, xs: &[Vec<f64>]) -> coachgym_coach::Result<Vec<f64>> {
        Python::attach(|py| {
            self.evaluate
                .call1(py, (search, xs.to_vec()))
                .and_then(|r| r.extract::<Vec<f64>>(py))
        })
        .map_err(|e| {
            let m = e.to_string();
            *self.raised.lock().expect("raised lock") = Some(e);
            coachgym_coach::Error::Interrupted(format!("the candidates' evaluation failed: {m}"))
        })
    }
}

/// Runs `coachgym tune` on the wire config into `out` with every generation's candidates evaluated by
/// `evaluate(search, xs) -> list[float]` (Ray tasks), the rest (sweeps, report, policy file) on `threads`
/// local threads with the GIL released; `resume=True` continues an interrupted tune. An exception raised by
/// `evaluate` (KeyboardInterrupt too) comes back unchanged, the finished generations checkpointed.
/// Returns the report, the object `coachgym tune --json` prints.
#[pyfunction]
#[pyo3(signature = (config, out, evaluate, threads = 0, resume = false, progress = false))]
pub fn tune_with<'py>(
    py: Python<'py>,
    config: &str,
    out: PathBuf,
    evaluate: Py<PyAny>,
    threads: usize,
    resume: bool,
    progress: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let c = tune_config_from_wire(config).map_err(Error::from)?;
    let evaluator = PyEvaluator {
        evaluate,
        raised: Mutex::new(None),
    };
    let stop = AtomicBool::new(false);
    let report = py.detach(|| {
        guard(|| {
            let options = TuneOptions {
                out: &out,
                threads,
                resume,
                stop: &stop,
                progress,
                evaluator: Some(&evaluator),
            };
            let report = run(&c, &options)?;
            Ok(serde_json::to_string(&report).map_err(coachgym_coach::Error::from)?)
        })
    });
    match report {
        Ok(r) => json_loads(py, &r),
        Err(e) => Err(evaluator
            .raised
            .lock()
            .expect("raised lock")
            .take()
            .unwrap_or_else(|| e.into())),
    }
}
