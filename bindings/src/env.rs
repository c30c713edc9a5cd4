//! `coachgym._core.Env`: one coaching environment (`AnyEnv`), stepped from Python.

use crate::error::guard;
use crate::{info, options};
use coachgym_env::session::{AnyEnv, EnvOptions};
use coachgym_env::session::{Env as _, Observation, ObservationBuilder};
use coachgym_render::SessionLog;
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A new `(n,)` float32 array holding `obs`.
pub fn obs_array<'py>(py: Python<'py>, obs: &Observation) -> Bound<'py, PyArray1<f32>> {
    PyArray1::from_slice(py, obs)
}

/// One coaching session environment: `reset(seed, learner)` starts learner `learner` of the population drawn
/// with `seed`; `step(a0, a1)` runs one trial.
#[pyclass(module = "coachgym._core", name = "Env")]
pub struct PyEnv {
    env: AnyEnv,
    options: EnvOptions,
    /// The session so far for `render`, when made with `render=True`.
    log: Option<SessionLog>,
}

#[pymethods]
impl PyEnv {
    /// `Env(task, preset="novice", protocol=None, population=None, reward="retention", assist_cost=0.0,
    /// probe_settle=DEFAULT_PROBE_SETTLE, render=False)`: `task` is `"ball-return"` or `"target-hitting"`, `protocol` a list of
    /// `(kind, trials)` with kind `"unassisted"`, `"coached"` or `"test"` (default the task's paper's),
    /// `population` a population file's path or JSON text, `reward` `"retention"` or `"progress"`,
    /// `assist_cost` the cost per unit of `alpha` on coached trials (>= 0), `probe_settle` the practice trials
    /// before each progress probe (0-100); `render` records each trial's scene for `render()` (default off).
    #[new]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (task, preset = "novice", protocol = None, population = None, reward = "retention",
                        assist_cost = 0.0,
                        probe_settle = coachgym_env::session::DEFAULT_PROBE_SETTLE as i64, render = false))]
    fn new(
        task: &str,
        preset: &str,
        protocol: Option<Vec<(String, usize)>>,
        population: Option<&str>,
        reward: &str,
        assist_cost: f64,
        probe_settle: i64,
        render: bool,
    ) -> PyResult<Self> {
        let mut options = options::env_options(task, preset, protocol.as_deref(), population)?;
        options.reward = options::reward(reward, assist_cost, probe_settle)?;
        let mut env = options::build(&options)?;
        env.record_scenes(render);
        let log = render.then(|| SessionLog::new(env.protocol(), env.action_space()));
        Ok(Self { env, options, log })
    }

    /// The task's name.
    #[getter]
    fn task(&self) -> &'static str {
        self.options.task.name()
    }

    /// The learner preset's name.
    #[getter]
    fn preset(&self) -> String {
        serde_json::to_value(self.options.preset)
            .ok()
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap_or_default()
    }

    /// `(c_min, c_max)`, the range of the time-scale constant; `alpha` always spans `[0, 1]`.
    #[getter]
    fn c_range(&self) -> (f64, f64) {
        let s = self.env.action_space();
        (s.c_min, s.c_max)
    }

    /// The reward's mode (`"retention"` or `"progress"`).
    #[getter]
    fn reward(&self) -> &'static str {
        self.options.reward.mode.name()
    }

    /// The reward's cost per unit of `alpha` on coached trials.
    #[getter]
    fn assist_cost(&self) -> f64 {
        self.options.reward.assist_cost
    }

    /// The practice trials before each progress probe.
    #[getter]
    fn probe_settle(&self) -> u32 {
        self.options.reward.probe_settle
    }

    /// The protocol as `(kind, trials)` pairs.
    #[getter]
    fn protocol(&self) -> Vec<(&'static str, usize)> {
        options::segments(self.env.protocol())
    }

    /// Number of trials in a session.
    #[getter]
    fn protocol_len(&self) -> usize {
        self.env.protocol().len()
    }

    /// The session in progress as JSON text (Rust `AnyEnv::save_state`).
    fn save_state(&self) -> String {
        self.env.save_state()
    }

    /// Continues a session saved by `save_state` on an env made with the same arguments, bit for bit
    /// (Rust `AnyEnv::restore_state`).
    fn restore_state(&mut self, state: &str) -> PyResult<()> {
        Ok(guard(|| Ok(self.env.restore_state(state)?))?)
    }

    /// Starts learner `learner` of seed `seed`; returns the first observation (float32, shape `(12,)`).
    #[pyo3(signature = (seed, learner = 0))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: u64,
        learner: u64,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let obs = guard(|| Ok(self.env.reset_learner(seed, learner)))?;
        if let Some(log) = &mut self.log {
            log.reset();
        }
        Ok(obs_array(py, &obs))
    }

    /// Runs one trial with action `(a0, a1)`: `(alpha, c)`, or with `unit=True` the `[-1, 1]^2` action
    /// mapped linearly onto `[0, 1] x [c_min, c_max]`. Returns `(obs, reward, terminated, truncated, info)`
    /// with Python `float` and `bool`. An invalid action raises `InvalidArgumentError` and changes nothing.
    #[pyo3(signature = (a0, a1, unit = false))]
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        a0: f64,
        a1: f64,
        unit: bool,
    ) -> PyResult<(
        Bound<'py, PyArray1<f32>>,
        f64,
        bool,
        bool,
        Bound<'py, PyDict>,
    )> {
        let env = &mut self.env;
        let step = guard(|| {
            let action = env.action_space().action([a0, a1], options::scale(unit))?;
            Ok(env.step(action)?)
        })?;
        if let Some(log) = &mut self.log {
            log.record(&step.info);
        }
        Ok((
            obs_array(py, &step.observation),
            step.reward,
            step.terminated,
            step.truncated,
            info::dict(py, &step)?,
        ))
    }

    /// The observation bounds `(low, high)`, float32 arrays of shape `(12,)`.
    #[staticmethod]
    fn observation_bounds(py: Python<'_>) -> (Bound<'_, PyArray1<f32>>, Bound<'_, PyArray1<f32>>) {
        let (lo, hi) = ObservationBuilder::bounds();
        (obs_array(py, &lo), obs_array(py, &hi))
    }

    /// The frame now, uint8 `(HEIGHT, WIDTH, 3)` (`coachgym_render::draw`): the task's scene, labels and the
    /// session's progress. An `InvalidArgumentError` if the env was made without `render=True`.
    fn render<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<u8>>> {
        use numpy::PyArrayMethods;
        let pixels = guard(|| {
            let log = self
                .log
                .as_ref()
                .ok_or_else(|| coachgym_env::Error::Invalid {
                    name: "render",
                    reason: "this Env was made with render=False".into(),
                })?;
            Ok(coachgym_render::draw(&self.env.scene(), log)?)
        })?;
        let (h, w) = (coachgym_render::HEIGHT, coachgym_render::WIDTH);
        PyArray1::from_vec(py, pixels).reshape([h, w, 3])
    }

    /// The session log `render()` draws the progress from, as JSON text (`None` without `render=True`).
    fn save_render_state(&self) -> PyResult<Option<String>> {
        let text = self.log.as_ref().map(serde_json::to_string).transpose();
        Ok(text.map_err(|e| crate::error::Error::invalid(format!("render_state: {e}")))?)
    }

    /// Restores a log saved by `save_render_state` (ignored without `render=True`). The last trial's path is
    /// not saved: the next frame shows the scene without it until the next trial.
    fn restore_render_state(&mut self, state: &str) -> PyResult<()> {
        if let Some(log) = &mut self.log {
            *log = serde_json::from_str(state)
                .map_err(|e| crate::error::Error::invalid(format!("render_state: {e}")))?;
        }
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!(
            "Env(task={:?}, preset={:?}, trials={})",
            self.task(),
            self.preset(),
            self.protocol_len()
        )
    }
}

/// A new `(n, OBS_DIM)` float32 array from flat observations.
pub fn obs_matrix<'py>(py: Python<'py>, flat: &[f32]) -> PyResult<Bound<'py, PyArray2<f32>>> {
    use numpy::PyArrayMethods;
    let n = flat.len() / coachgym_env::session::OBS_DIM;
    PyArray1::from_slice(py, flat).reshape([n, coachgym_env::session::OBS_DIM])
}
