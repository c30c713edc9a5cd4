//! coachgym-py: the native module `coachgym._core` behind the Python package `coachgym`; converts data, holds
//! no task logic.
//!
//! Each class wraps one Rust type: [`env::PyEnv`] an `AnyEnv`, [`vec_env::PyVecEnv`] a `VectorEnv` stepped on
//! rayon, [`policy::PyPolicyFile`] a `PolicyFile`, [`policy::PyMlp`] an `Mlp`; [`rollout::py_rollouts`] runs
//! `coach::rollout::rollouts`, [`sweep::py_sweep`] a whole `coach::sweep`, [`tune::py_tune`] a whole
//! `coachgym tune`, [`stats::py_paired`] a paired comparison, [`bench::py_bench`] one `coachgym bench`
//! measurement; [`distributed`] holds the chunk and candidate seams `coachgym.distributed` schedules on Ray.
//! The names Python shows (observation fields, trial kinds, paper protocols) come from the Rust constants.
//! Rust errors arrive as the exceptions of [`error`], never as a crash of the interpreter.

pub mod bench;
pub mod distributed;
pub mod env;
pub mod error;
pub mod info;
pub mod options;
pub mod policy;
pub mod returns;
pub mod rollout;
pub mod stats;
pub mod sweep;
pub mod tune;
pub mod vec_env;

use coachgym_env::session::{
    ActionSpace, Protocol, TrialInfo, TrialKind, OBS_DIM, OBS_DOC, OBS_NAMES,
};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// The paper protocol of `task` as `(kind, trials)` pairs (the environments' default).
#[pyfunction]
fn paper_protocol(task: &str) -> PyResult<Vec<(&'static str, usize)>> {
    let task = options::task(task)?;
    Ok(options::segments(&task.paper_protocol()))
}

/// The docs of `task`'s environment (Markdown): what it models, its spaces, reward, start, end, arguments,
/// task-specific info keys and version history (Rust `Task::env_doc`).
#[pyfunction]
fn env_doc(task: &str) -> PyResult<&'static str> {
    Ok(options::task(task)?.env_doc())
}

/// A `(low, high)` pair of float32 arrays.
type Bounds<'py> = (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>);

/// The action box `(low, high)` (float32 arrays of shape `(2,)`) for `c` in `c_range`: native `[0, c_min]`,
/// `[1, c_max]` rounded inwards so every float32 inside is a valid action, or with `unit=True` `[-1, -1]`,
/// `[1, 1]` (Rust `ActionSpace::bounds_f32`).
#[pyfunction]
#[pyo3(signature = (c_range, unit = false))]
fn action_bounds(py: Python<'_>, c_range: (f64, f64), unit: bool) -> PyResult<Bounds<'_>> {
    let space = ActionSpace::new(c_range.0, c_range.1).map_err(error::Error::from)?;
    let (lo, hi) = space.bounds_f32(options::scale(unit));
    Ok((PyArray1::from_slice(py, &lo), PyArray1::from_slice(py, &hi)))
}

/// The paper protocol called `name` (one of `PROTOCOL_NAMES`: `"vra"`, `"ball-return"`) as `(kind, trials)`
/// pairs.
#[pyfunction]
fn named_protocol(name: &str) -> PyResult<Vec<(&'static str, usize)>> {
    let protocol = Protocol::named(name).map_err(error::Error::from)?;
    Ok(options::segments(&protocol))
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    error::register(m)?;
    m.add_class::<env::PyEnv>()?;
    m.add_class::<vec_env::PyVecEnv>()?;
    m.add_class::<policy::PyPolicyFile>()?;
    m.add_class::<policy::PyMlp>()?;
    m.add_function(wrap_pyfunction!(rollout::py_rollouts, m)?)?;
    m.add_function(wrap_pyfunction!(bench::py_bench, m)?)?;
    m.add_function(wrap_pyfunction!(returns::py_baseline_returns, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::py_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::py_sweep_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::py_sweep_append, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::py_sweep_done, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::py_sweep_summary, m)?)?;
    m.add_function(wrap_pyfunction!(tune::py_tune, m)?)?;
    m.add_function(wrap_pyfunction!(stats::py_paired, m)?)?;
    m.add_class::<distributed::PySweepStore>()?;
    for f in [
        wrap_pyfunction!(distributed::sweep_wire_config, m)?,
        wrap_pyfunction!(distributed::sweep_chunks, m)?,
        wrap_pyfunction!(distributed::sweep_compute_chunk, m)?,
        wrap_pyfunction!(distributed::tune_wire_config, m)?,
        wrap_pyfunction!(distributed::tune_searches, m)?,
        wrap_pyfunction!(distributed::tune_evaluate, m)?,
        wrap_pyfunction!(distributed::tune_with, m)?,
    ] {
        m.add_function(f)?;
    }
    m.add_function(wrap_pyfunction!(paper_protocol, m)?)?;
    m.add_function(wrap_pyfunction!(named_protocol, m)?)?;
    m.add_function(wrap_pyfunction!(action_bounds, m)?)?;
    m.add_function(wrap_pyfunction!(env_doc, m)?)?;
    let py = m.py();
    m.add("OBS_DIM", OBS_DIM)?;
    m.add(
        "DEFAULT_PROBE_SETTLE",
        coachgym_env::session::DEFAULT_PROBE_SETTLE,
    )?;
    m.add("OBS_NAMES", PyTuple::new(py, OBS_NAMES)?)?;
    m.add("OBS_DOC", OBS_DOC)?;
    m.add("INFO_DOC", TrialInfo::FIELD_DOC)?;
    m.add(
        "TRIAL_KINDS",
        PyTuple::new(py, TrialKind::ALL.map(TrialKind::name))?,
    )?;
    m.add("PROTOCOL_NAMES", PyTuple::new(py, Protocol::NAMES)?)?;
    m.add(
        "FRAME_SHAPE",
        (coachgym_render::HEIGHT, coachgym_render::WIDTH, 3usize),
    )?;
    m.add("POLICY_FORMAT", coachgym_baselines::FORMAT)?;
    m.add("POLICY_VERSION", coachgym_baselines::VERSION)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
