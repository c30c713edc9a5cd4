//! The CMA-ES driver (`cmaes` crate): minimises an objective over a [`Space`], one checkpoint per generation.
//!
//! CMA-ES searches the unit cube of the space. A candidate outside it is evaluated at its repair (each
//! coordinate clamped to `[0, 1]`), and the optimiser sees that value plus `bound_penalty` times the squared
//! distance outside (the repair-and-penalise boundary handling of Hansen 2016, "The CMA evolution strategy:
//! a tutorial", arXiv:1604.00772, appendix B), so the distribution is drawn back inside. Candidates of a
//! generation are evaluated in parallel on the caller's rayon pool; the objective must be a pure function of
//! its parameters (the same learners for every call: common random numbers), so the run is the same bits for
//! any thread count. The state update is sequential (`parallel_update(false)`): a parallel reduction would
//! change the last bits with the thread count.

use super::checkpoint::Checkpoint;
use super::space::Space;
use crate::{Error, Result};
use cmaes::{CMAESOptions, DVector, ParallelObjectiveFunction};
use indicatif::ProgressBar;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// What the optimiser minimises.
pub trait Objective: Sync {
    /// The objective at parameters `x` (natural units, inside the space's ranges); lower is better. It must
    /// depend on `x` alone, evaluated on one fixed set of learners for every call (common random numbers),
    /// and give the same bits whatever the thread count. NaN is an error.
    fn evaluate(&self, x: &[f64]) -> Result<f64>;
}

/// Evaluates a whole generation's points somewhere else (Ray workers, one task per point) instead of
/// [`Objective::evaluate`] on the pool. It must return, in order, exactly the values the objective gives at
/// those points; CMA-ES then sees the same numbers, so the run is the same bits as a local one.
pub trait Evaluate {
    /// The objective at every point of `xs` (natural units), in the same order.
    fn evaluate_all(&self, xs: &[Vec<f64>]) -> Result<Vec<f64>>;
}

/// CMA-ES settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Candidates per generation (lambda), `[2, 1000]`. Default `4 + floor(3 ln d)` for `d` parameters
    /// (Hansen's default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub population: Option<usize>,
    /// Most generations, `[1, 10000]`; CMA-ES may stop earlier on its own criteria (TolFun, TolX...).
    /// Default 20.
    #[serde(default = "default_generations")]
    pub generations: usize,
    /// Initial step size in unit-cube coordinates (a fraction of every range), `(0, 1]`. Default 0.3.
    #[serde(default = "default_sigma")]
    pub sigma: f64,
    /// Seed of CMA-ES's own sampling. Default 1.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Penalty per squared unit-cube distance outside the space, in objective units, `>= 0`. Default 1.
    #[serde(default = "default_penalty")]
    pub bound_penalty: f64,
}

fn default_generations() -> usize {
    20
}
fn default_sigma() -> f64 {
    0.3
}
fn default_seed() -> u64 {
    1
}
fn default_penalty() -> f64 {
    1.0
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            population: None,
            generations: default_generations(),
            sigma: default_sigma(),
            seed: default_seed(),
            bound_penalty: default_penalty(),
        }
    }
}

impl Settings {
    /// Checks every setting, naming the first bad one (`prefix.name`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let bad = |k: &str, m: String| Err(Error::Config(format!("{prefix}.{k}: {m}")));
        if let Some(p) = self.population {
            if !(2..=1000).contains(&p) {
                return bad(
                    "population",
                    format!("population = {p} is out of range: 2 <= population <= 1000"),
                );
            }
        }
        if !(1..=10_000).contains(&self.generations) {
            return bad(
                "generations",
                format!(
                    "generations = {} is out of range: 1 <= generations <= 10000",
                    self.generations
                ),
            );
        }
        if !(self.sigma > 0.0 && self.sigma <= 1.0) {
            return bad(
                "sigma",
                format!("sigma = {} is out of range: 0 < sigma <= 1", self.sigma),
            );
        }
        if !(self.bound_penalty >= 0.0 && self.bound_penalty.is_finite()) {
            return bad(
                "bound_penalty",
                format!(
                    "bound_penalty = {} must be finite and >= 0",
                    self.bound_penalty
                ),
            );
        }
        Ok(())
    }
}

/// One evaluated candidate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Candidate {
    /// The point CMA-ES sampled, unit-cube coordinates (may lie outside the cube).
    pub u: Vec<f64>,
    /// The parameters evaluated (the repaired point), natural units.
    pub x: Vec<f64>,
    /// The objective at `x`.
    pub value: f64,
    /// What CMA-ES saw: `value` plus the boundary penalty.
    pub fitness: f64,
}

/// One generation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Generation {
    /// Index, from 0.
    pub generation: usize,
    /// Its candidates, best fitness first (ties by `u`).
    pub candidates: Vec<Candidate>,
    /// CMA-ES's step size after the generation's update (unit-cube units).
    pub sigma: f64,
    /// The distribution's mean after the update, natural units (repaired).
    pub mean: Vec<f64>,
}

impl Generation {
    /// The candidate of lowest objective value (the first such in candidate order).
    pub fn best(&self) -> &Candidate {
        self.candidates
            .iter()
            .reduce(|a, b| if b.value < a.value { b } else { a })
            .expect("a generation has candidates")
    }
}

/// A finished run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// Every generation, in order.
    pub generations: Vec<Generation>,
    /// The best candidate over all generations (lowest value; earliest on ties).
    pub best: Candidate,
    /// The generation it came from.
    pub best_generation: usize,
    /// Candidates per generation.
    pub population: usize,
    /// Why CMA-ES stopped (`MaxGenerations`, `TolFun`...).
    pub termination: Vec<String>,
    /// Generations replayed from the checkpoint rather than evaluated (0 without `--resume`). Not part of
    /// the result's identity: callers leave it out of their reports.
    #[serde(skip)]
    pub replayed: usize,
}

/// How to run.
pub struct RunOptions<'a> {
    /// The pool candidates (and whatever the objective runs in parallel) use.
    pub pool: &'a rayon::ThreadPool,
    /// Where the checkpoint goes after every generation (`None`: no checkpoint).
    pub checkpoint: Option<&'a Path>,
    /// Continue from the checkpoint by replaying its generations.
    pub resume: bool,
    /// The caller's description of the objective (learners, seed, task...), stored in the checkpoint; a
    /// resume with a different one is refused.
    pub identity: serde_json::Value,
    /// Advanced once per generation; its message shows the best value so far through `describe`.
    pub bar: &'a ProgressBar,
    /// Formats an objective value for the bar (`best 214.3 mm`).
    pub describe: &'a dyn Fn(f64) -> String,
    /// Set (by Ctrl-C) to stop after the running generation's checkpoint, with [`Error::Interrupted`].
    pub stop: &'a AtomicBool,
    /// Evaluates each generation's candidates elsewhere instead of on `pool` (`None`: on `pool`).
    pub external: Option<&'a dyn Evaluate>,
}

struct Adapter<'a, O: ?Sized> {
    space: &'a Space,
    objective: &'a O,
    penalty: f64,
    replay: Mutex<Option<HashMap<Vec<u64>, Candidate>>>,
    /// Outside a replayed generation, record the sampled points (valued 0) instead of evaluating them.
    asking: bool,
    seen: Mutex<Vec<Candidate>>,
    error: Mutex<Option<Error>>,
}

fn bits(u: &[f64]) -> Vec<u64> {
    u.iter().map(|v| v.to_bits()).collect()
}

impl<O: Objective + ?Sized> Adapter<'_, O> {
    fn candidate(&self, u: Vec<f64>) -> Result<Candidate> {
        let replay = self
            .replay
            .lock()
            .expect("replay lock")
            .as_ref()
            .map(|m| m.get(&bits(&u)).cloned());
        match replay {
            Some(Some(c)) => Ok(c),
            Some(None) => Err(Error::Argument(
                "--resume: the checkpoint does not match this run (CMA-ES sampled a point it does not hold); \
                 run without --resume to start over"
                    .into(),
            )),
            None if self.asking => {
                let x = self.space.from_unit(&u);
                Ok(Candidate {
                    u,
                    x,
                    value: 0.0,
                    fitness: 0.0,
                })
            }
            None => {
                let x = self.space.from_unit(&u);
                let value = self.objective.evaluate(&x)?;
                if value.is_nan() {
                    return Err(Error::Argument(format!("the objective is NaN at {x:?}")));
                }
                let fitness = value + self.penalty * Space::outside2(&u);
                Ok(Candidate { u, x, value, fitness })
            }
        }
    }
}

impl<O: Objective + ?Sized> ParallelObjectiveFunction for &Adapter<'_, O> {
    fn evaluate_parallel(&self, u: &DVector<f64>) -> f64 {
        if self.error.lock().expect("error lock").is_some() {
            return f64::NAN;
        }
        match self.candidate(u.iter().copied().collect()) {
            Ok(c) => {
                let f = c.fitness;
                self.seen.lock().expect("seen lock").push(c);
                f
            }
            Err(e) => {
                self.error.lock().expect("error lock").get_or_insert(e);
                f64::NAN
            }
        }
    }
}

impl<'a, O: Objective + ?Sized> Adapter<'a, O> {
    fn new(space: &'a Space, objective: &'a O, settings: &Settings, asking: bool) -> Self {
        Self {
            space,
            objective,
            penalty: settings.bound_penalty,
            replay: Mutex::new(None),
            asking,
            seen: Mutex::new(Vec::new()),
            error: Mutex::new(None),
        }
    }
}

/// A CMA-ES state at its start, sampling through `adapter`.
fn build<'b, O: Objective + ?Sized>(
    space: &Space,
    settings: &Settings,
    adapter: &'b Adapter<'_, O>,
) -> Result<cmaes::CMAES<&'b Adapter<'b, O>>> {
    let mut builder = CMAESOptions::new(space.init_unit(), settings.sigma)
        .seed(settings.seed)
        .max_generations(settings.generations)
        .parallel_update(false);
    if let Some(p) = settings.population {
        builder = builder.population_size(p);
    }
    builder
        .build(adapter)
        .map_err(|e| Error::Config(format!("optimiser: CMA-ES refused its options: {e:?}")))
}

fn by_point(candidates: &[Candidate]) -> HashMap<Vec<u64>, Candidate> {
    candidates.iter().map(|c| (bits(&c.u), c.clone())).collect()
}

/// The candidates of the generation after `done`, evaluated by `external`: a fresh CMA-ES replays `done`
/// (CMA-ES is deterministic, so it reaches the running state) and samples the next generation, whose points
/// go out in one batch. (`cmaes` has no ask/tell interface; replaying costs a few updates of a small state.)
fn ask_and_evaluate<O: Objective + ?Sized>(
    space: &Space,
    settings: &Settings,
    objective: &O,
    done: &[Generation],
    external: &dyn Evaluate,
) -> Result<Vec<Candidate>> {
    let adapter = Adapter::new(space, objective, settings, true);
    let mut cma = build(space, settings, &adapter)?;
    for g in done.iter().map(Some).chain([None]) {
        *adapter.replay.lock().expect("replay lock") = g.map(|g| by_point(&g.candidates));
        adapter.seen.lock().expect("seen lock").clear();
        let _ = cma.next_parallel();
        if let Some(e) = adapter.error.lock().expect("error lock").take() {
            return Err(e);
        }
    }
    let mut asked = std::mem::take(&mut *adapter.seen.lock().expect("seen lock"));
    asked.sort_by(order);
    let xs: Vec<Vec<f64>> = asked.iter().map(|c| c.x.clone()).collect();
    let values = external.evaluate_all(&xs)?;
    if values.len() != xs.len() {
        return Err(Error::Argument(format!(
            "the external evaluator returned {} values for {} candidates",
            values.len(),
            xs.len()
        )));
    }
    asked
        .into_iter()
        .zip(values)
        .map(|(c, value)| {
            if value.is_nan() {
                return Err(Error::Argument(format!(
                    "the objective is NaN at {:?}",
                    c.x
                )));
            }
            let fitness = value + settings.bound_penalty * Space::outside2(&c.u);
            Ok(Candidate {
                value,
                fitness,
                ..c
            })
        })
        .collect()
}

fn order(a: &Candidate, b: &Candidate) -> std::cmp::Ordering {
    a.fitness.total_cmp(&b.fitness).then_with(|| {
        a.u.iter()
            .zip(&b.u)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    })
}

/// Minimises `objective` over `space` with CMA-ES. With `options.resume`, the checkpoint's generations are
/// replayed (no evaluation) and the run continues from there; the outcome is the same bits as an
/// uninterrupted run's.
pub fn minimise<O: Objective + ?Sized>(
    space: &Space,
    settings: &Settings,
    objective: &O,
    options: &RunOptions<'_>,
) -> Result<Outcome> {
    space.validate()?;
    settings.validate("optimiser")?;
    let identity = serde_json::json!({
        "space": space,
        "settings": settings,
        "objective": options.identity,
    });
    let recorded = match (options.resume, options.checkpoint) {
        (true, Some(p)) if p.exists() => Checkpoint::load(p, &identity)?.generations,
        _ => Vec::new(),
    };
    let adapter = Adapter::new(space, objective, settings, false);
    let mut cma = build(space, settings, &adapter)?;
    let population = cma.parameters().lambda();
    let bar = options.bar;
    bar.set_length(settings.generations as u64);
    let mut generations: Vec<Generation> = Vec::new();
    let mut best: Option<(Candidate, usize)> = None;
    let termination = loop {
        let g = generations.len();
        let replaying = recorded.get(g);
        *adapter.replay.lock().expect("replay lock") = match (replaying, options.external) {
            (Some(r), _) => Some(by_point(&r.candidates)),
            (None, Some(external)) => Some(by_point(&ask_and_evaluate(
                space,
                settings,
                objective,
                &generations,
                external,
            )?)),
            (None, None) => None,
        };
        let done = options.pool.install(|| cma.next_parallel());
        if let Some(e) = adapter.error.lock().expect("error lock").take() {
            return Err(e);
        }
        let mut candidates = std::mem::take(&mut *adapter.seen.lock().expect("seen lock"));
        candidates.sort_by(order);
        let generation = Generation {
            generation: g,
            candidates,
            sigma: cma.sigma(),
            mean: space.from_unit(cma.mean().as_slice()),
        };
        if let Some(r) = replaying {
            if r.candidates != generation.candidates {
                return Err(Error::Argument(format!(
                    "--resume: generation {g} of the checkpoint does not replay (another build or config?); run \
                     without --resume to start over"
                )));
            }
        }
        let gen_best = generation.best().clone();
        if best.as_ref().is_none_or(|(b, _)| gen_best.value < b.value) {
            best = Some((gen_best, g));
        }
        generations.push(generation);
        if replaying.is_none() {
            if let Some(path) = options.checkpoint {
                Checkpoint {
                    format: super::checkpoint::FORMAT.into(),
                    version: super::checkpoint::VERSION,
                    identity: identity.clone(),
                    generations: generations.clone(),
                }
                .save(path)?;
            }
        }
        bar.set_position(generations.len() as u64);
        if let Some((b, _)) = &best {
            bar.set_message((options.describe)(b.value));
        }
        if let Some(t) = done {
            break t
                .reasons
                .iter()
                .map(|r| format!("{r:?}"))
                .collect::<Vec<_>>();
        }
        if options.stop.load(Ordering::SeqCst) {
            return Err(Error::Interrupted(format!(
                "interrupted after generation {g}; the checkpoint{} keeps it: run the same command with --resume \
                 to continue",
                options.checkpoint.map_or(String::new(), |p| format!(" {}", p.display()))
            )));
        }
    };
    let (best, best_generation) = best.expect("at least one generation ran");
    Ok(Outcome {
        replayed: recorded.len().min(generations.len()),
        generations,
        best,
        best_generation,
        population,
        termination,
    })
}
