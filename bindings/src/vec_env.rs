//! `coachgym._core.VecEnv`: a Rust `VectorEnv<AnyEnv>` stepped on rayon with the GIL released, NumPy in/out.

use crate::error::{guard, Error};
use crate::{info, options};
use coachgym_env::session::{AnyEnv, Autoreset, Env as _, Outcome, Slot, VectorConfig, VectorEnv};
use numpy::{PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// `num_envs` environments of one task, stepped in parallel.
#[pyclass(module = "coachgym._core", name = "VecEnv")]
pub struct PyVecEnv {
    inner: VectorEnv<AnyEnv>,
    pool: rayon::ThreadPool,
}

type StepResult<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyDict>,
);

#[pymethods]
impl PyVecEnv {
    /// `VecEnv(num_envs, task, preset="novice", protocol=None, max_episode_steps=None,
    /// autoreset_mode="next-step", unit_actions=False, threads=0, population=None, reward="retention",
    /// assist_cost=0.0, probe_settle=DEFAULT_PROBE_SETTLE)`; `threads=0` uses one thread per core, at most one per
    /// sub-environment; `population` is a population file's path or JSON text; `reward`, `assist_cost` and
    /// `probe_settle` as `Env`'s.
    #[new]
    #[pyo3(signature = (num_envs, task, preset = "novice", protocol = None, max_episode_steps = None,
                        autoreset_mode = "next-step", unit_actions = false, threads = 0, population = None,
                        reward = "retention", assist_cost = 0.0,
                        probe_settle = coachgym_env::session::DEFAULT_PROBE_SETTLE as i64))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        num_envs: usize,
        task: &str,
        preset: &str,
        protocol: Option<Vec<(String, usize)>>,
        max_episode_steps: Option<usize>,
        autoreset_mode: &str,
        unit_actions: bool,
        threads: usize,
        population: Option<&str>,
        reward: &str,
        assist_cost: f64,
        probe_settle: i64,
    ) -> PyResult<Self> {
        let config = VectorConfig {
            autoreset: Autoreset::parse(autoreset_mode).map_err(Error::from)?,
            max_episode_steps,
            scale: options::scale(unit_actions),
        };
        let mut opts = options::env_options(task, preset, protocol.as_deref(), population)?;
        opts.reward = options::reward(reward, assist_cost, probe_settle)?;
        let env = options::build(&opts)?;
        let inner = VectorEnv::new(env, num_envs, config).map_err(Error::from)?;
        let pool = coachgym_coach::rollout::pool_for(threads, num_envs).map_err(Error::from)?;
        Ok(Self { inner, pool })
    }

    /// Every sub-environment's episode and bookkeeping as JSON text (Rust `VectorEnv::save_state`).
    fn save_state(&self) -> PyResult<String> {
        Ok(guard(|| Ok(self.inner.save_state()?))?)
    }

    /// Continues a vector env saved by `save_state` on one made with the same arguments, bit for bit (Rust
    /// `VectorEnv::restore_state`).
    fn restore_state(&mut self, state: &str) -> PyResult<()> {
        Ok(guard(|| Ok(self.inner.restore_state(state)?))?)
    }

    /// Number of sub-environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.inner.num_envs()
    }

    /// The autoreset mode: `"next-step"`, `"same-step"` or `"disabled"`.
    #[getter]
    fn autoreset_mode(&self) -> &'static str {
        self.inner.config().autoreset.name()
    }

    /// Threads in the pool.
    #[getter]
    fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// `(c_min, c_max)` of the time-scale constant.
    #[getter]
    fn c_range(&self) -> (f64, f64) {
        let s = self.env().action_space();
        (s.c_min, s.c_max)
    }

    /// Number of trials in a session.
    #[getter]
    fn protocol_len(&self) -> usize {
        self.env().protocol().len()
    }

    /// Whether each sub-environment has been seeded (reset with a seed at least once).
    fn seeded(&self) -> Vec<bool> {
        self.inner
            .slots()
            .iter()
            .map(|s| s.learner().is_some())
            .collect()
    }

    /// The learner `(seed, learner)` each sub-environment is running (`None` before its first reset), the
    /// same pair Rust's `Env::reset_learner` and `rollouts` take.
    fn learners(&self) -> Vec<Option<(u64, u64)>> {
        self.inner.learners()
    }

    /// Resets the sub-environments where `mask` is true (all without a mask): `seeds[i]` a seed starts learner
    /// `(seed, 0)`, `None` the sub-environment's next learner; `learners[i]` picks the learner index instead.
    /// Returns every sub-environment's observation.
    #[pyo3(signature = (seeds, mask = None, learners = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seeds: Vec<Option<u64>>,
        mask: Option<Vec<bool>>,
        learners: Option<Vec<u64>>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let inner = &mut self.inner;
        guard(|| Ok(inner.reset(&seeds, mask.as_deref(), learners.as_deref())?))?;
        self.observations(py)
    }

    /// Steps every sub-environment with its row of `actions` (shape `(num_envs, 2)`, float64). Returns
    /// `(obs, rewards, terminations, truncations, infos)`, all new arrays. Actions are checked before any
    /// sub-environment moves: an invalid one raises `InvalidArgumentError` naming its row and changes nothing.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<StepResult<'py>> {
        let n = self.inner.num_envs();
        let a = actions.as_array();
        if a.shape() != [n, 2] {
            let message = format!(
                "actions: expected shape ({n}, 2), got ({}, {})",
                a.nrows(),
                a.ncols()
            );
            return Err(Error::invalid(message).into());
        }
        let rows: Vec<[f64; 2]> = a.rows().into_iter().map(|r| [r[0], r[1]]).collect();
        // A panic in one sub-environment is caught there and reported with its index; the vector env then
        // sees that slot unadvanced and refuses to step until a full reset.
        let mut panics: Vec<Option<Error>> = vec![None; n];
        let (inner, pool) = (&mut self.inner, &self.pool);
        let stepped = py.detach(|| {
            inner.step_with(&rows, |slots| {
                if pool.current_num_threads() == 1 {
                    // One thread: step in place, without handing the work to the pool.
                    return slots
                        .iter_mut()
                        .zip(&mut panics)
                        .for_each(|(slot, panic)| advance(slot, panic));
                }
                pool.install(|| {
                    slots
                        .par_iter_mut()
                        .zip(&mut panics)
                        .for_each(|(slot, panic)| advance(slot, panic))
                })
            })
        });
        match stepped {
            Ok(outcomes) => self.results(py, &outcomes),
            Err(e) => Err(match panics
                .into_iter()
                .enumerate()
                .find_map(|(i, p)| Some((i, p?)))
            {
                Some((i, p)) => p.context(format_args!("sub-environment {i}")),
                None => Error::from(e),
            }
            .into()),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "VecEnv(num_envs={}, task={:?}, autoreset_mode={:?}, threads={})",
            self.inner.num_envs(),
            self.env().task().name(),
            self.autoreset_mode(),
            self.threads()
        )
    }
}

/// Advances one slot, turning a panic into an error kept in `panic`.
fn advance(slot: &mut Slot<AnyEnv>, panic: &mut Option<Error>) {
    if let Err(e) = guard(|| {
        slot.advance();
        Ok(())
    }) {
        *panic = Some(e);
    }
}

impl PyVecEnv {
    fn env(&self) -> &AnyEnv {
        self.inner.slots()[0].env()
    }

    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let flat: Vec<f32> = self.inner.observations().flatten().copied().collect();
        crate::env::obs_matrix(py, &flat)
    }

    fn results<'py>(&self, py: Python<'py>, outcomes: &[Outcome]) -> PyResult<StepResult<'py>> {
        let rewards: Vec<f64> = outcomes.iter().map(Outcome::reward).collect();
        let terms: Vec<bool> = outcomes.iter().map(Outcome::terminated).collect();
        let truncs: Vec<bool> = outcomes.iter().map(Outcome::truncated).collect();
        let infos: Vec<_> = outcomes
            .iter()
            .map(|o| match o {
                Outcome::Stepped(s) => Some(s),
                Outcome::Reset | Outcome::Final(_) => None,
            })
            .collect();
        let finals: Vec<_> = outcomes.iter().map(Outcome::final_step).collect();
        let d = PyDict::new(py);
        if finals.iter().any(Option::is_some) {
            let objects: Vec<Py<PyAny>> = finals
                .iter()
                .map(|f| match f {
                    Some(s) => crate::env::obs_array(py, &s.observation)
                        .into_any()
                        .unbind(),
                    None => py.None(),
                })
                .collect();
            let mask: Vec<bool> = finals.iter().map(Option::is_some).collect();
            d.set_item("final_obs", PyArray1::from_vec(py, objects))?;
            d.set_item("_final_obs", PyArray1::from_slice(py, &mask))?;
            let fd = PyDict::new(py);
            let final_infos: Vec<_> = finals.to_vec();
            info::stack_into(py, &fd, &final_infos)?;
            d.set_item("final_info", fd)?;
            d.set_item("_final_info", PyArray1::from_vec(py, mask))?;
        }
        info::stack_into(py, &d, &infos)?;
        Ok((
            self.observations(py)?,
            PyArray1::from_vec(py, rewards),
            PyArray1::from_vec(py, terms),
            PyArray1::from_vec(py, truncs),
            d,
        ))
    }
}
