//! `coachgym calibrate`: fit a task's free population parameters to target statistics with CMA-ES, and
//! re-evaluate a population file's loss.
//!
//! Every candidate population meets the same learners (indices `0..2 learners` of each calibration seed:
//! common random numbers) through the reproduction studies' own runs (`reproduce::*::groups`), on the
//! optimiser's pool, so a fit is the same bits for any thread count and resumes from its checkpoint.

pub mod free;
mod lab;
pub mod targets;

use crate::optimise::{minimise, Objective, RunOptions, Settings};
use crate::reproduce::{ball_return, vra};
use crate::rollout::pool;
use crate::Result;
use coachgym_baselines::population::{typed_population, untagged};
use coachgym_baselines::{PopulationFile, Provenance, Statistic};
use coachgym_env::learner::TaskPopulation;
use coachgym_env::session::Task;
use free::Free;
use indicatif::ProgressBar;
use serde_json::Value;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use targets::{loss, measure, Target};

/// The calibration seeds (the seed policy: fits use population seeds 1, 2, 3 only).
pub const SEEDS: [u64; 3] = [1, 2, 3];

/// Default learners per group on each seed.
pub const DEFAULT_LEARNERS: u64 = 50;

/// The statistics of `population` on `task`: the mean over `seeds` of each study statistic, `learners` per
/// group, on `pool`.
pub fn achieved(
    pool: &rayon::ThreadPool,
    population: &TaskPopulation,
    seeds: &[u64],
    learners: u64,
) -> Result<Vec<f64>> {
    let task = population.task();
    let mut sum: Vec<f64> = Vec::new();
    for &seed in seeds {
        let (a, b) = match task {
            Task::BallReturn => ball_return::groups(pool, Some(population), learners, seed)?,
            Task::TargetHitting => vra::groups(pool, Some(population), learners, seed)?,
        };
        let v = measure(task, &a, &b);
        if sum.is_empty() {
            sum = v;
        } else {
            sum.iter_mut().zip(v).for_each(|(s, x)| *s += x);
        }
    }
    Ok(sum.into_iter().map(|s| s / seeds.len() as f64).collect())
}

/// What a fit runs on.
pub struct Fit<'a> {
    /// The task.
    pub task: Task,
    /// The start population (`Population` serde, untagged).
    pub start: Value,
    /// The free parameters.
    pub free: &'a [Free],
    /// The targets.
    pub targets: Vec<Target>,
    /// Population seeds.
    pub seeds: Vec<u64>,
    /// Learners per group per seed.
    pub learners: u64,
}

struct LossObjective<'a> {
    fit: &'a Fit<'a>,
    pool: &'a rayon::ThreadPool,
}

impl Fit<'_> {
    /// The population at free-parameter values `x`, validated.
    pub fn population(&self, x: &[f64]) -> Result<TaskPopulation> {
        let v = free::apply(self.free, &self.start, x)?;
        Ok(typed_population(self.task, &v)?)
    }

    /// Statistics and loss of `population`.
    pub fn score(&self, pool: &rayon::ThreadPool, p: &TaskPopulation) -> Result<(Vec<f64>, f64)> {
        let a = achieved(pool, p, &self.seeds, self.learners)?;
        let l = loss(&self.targets, &a);
        Ok((a, l))
    }
}

impl Objective for LossObjective<'_> {
    fn evaluate(&self, x: &[f64]) -> Result<f64> {
        let p = self.fit.population(x)?;
        Ok(self.fit.score(self.pool, &p)?.1)
    }
}

/// How to run a fit.
pub struct FitOptions<'a> {
    /// Candidate evaluations CMA-ES may make (the start point is evaluated besides); 0: none.
    pub budget: u64,
    /// CMA-ES's own seed.
    pub seed: u64,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Checkpoint file (one generation per write).
    pub checkpoint: Option<&'a Path>,
    /// Continue from the checkpoint.
    pub resume: bool,
    /// Progress bar.
    pub bar: &'a ProgressBar,
    /// Ctrl-C.
    pub stop: &'a AtomicBool,
}

/// The result of a fit.
pub struct Fitted {
    /// The best population found (the start when nothing beat it), with its provenance filled but for
    /// `targets_from`, `note`, `command`.
    pub file: PopulationFile,
    /// The start point's loss.
    pub start_loss: f64,
    /// Candidates evaluated by CMA-ES (replayed ones included).
    pub evaluations: usize,
}

/// CMA-ES's initial step, unit-cube units: 0.1 of every range. The free ranges span up to two decades, so the
/// optimiser's default 0.3 spent a short budget far from the start (every candidate of the first generations
/// worse than the start); calibrate refines populations that already near their targets.
pub const SIGMA: f64 = 0.1;

/// Candidates per generation for `d` free parameters and a `budget`: Hansen's `4 + floor(3 ln d)`, at most
/// the budget, at least 2.
pub fn lambda(d: usize, budget: u64) -> usize {
    let default = 4 + (3.0 * (d as f64).ln()).floor() as usize;
    default.min(budget as usize).max(2)
}

/// Fits `fit` with CMA-ES under `o`.
pub fn run(fit: &Fit<'_>, o: &FitOptions<'_>) -> Result<Fitted> {
    let pool = pool(o.threads)?;
    let space = free::space(fit.free, &fit.start)?;
    let start_x: Vec<f64> = space.dims.iter().map(|d| d.init).collect();
    let start_pop = fit.population(&start_x)?;
    let (start_stats, start_loss) = fit.score(&pool, &start_pop)?;
    let lambda = lambda(space.len(), o.budget);
    let generations = (o.budget as usize) / lambda;
    let mut best = (start_pop, start_stats, start_loss);
    let mut evaluations = 0;
    if generations > 0 {
        let settings = Settings {
            population: Some(lambda),
            generations,
            seed: o.seed,
            sigma: SIGMA,
            ..Settings::default()
        };
        let objective = LossObjective { fit, pool: &pool };
        let identity = serde_json::json!({
            "calibrate": fit.task.name(),
            "start": fit.start,
            "targets": fit.targets,
            "seeds": fit.seeds,
            "learners": fit.learners,
        });
        let describe = |v: f64| format!("best loss {v:.4} (start {start_loss:.4})");
        let options = RunOptions {
            pool: &pool,
            checkpoint: o.checkpoint,
            resume: o.resume,
            identity,
            bar: o.bar,
            describe: &describe,
            stop: o.stop,
            external: None,
        };
        let out = minimise(&space, &settings, &objective, &options)?;
        evaluations = out.generations.len() * out.population;
        if out.best.value < start_loss {
            let p = fit.population(&out.best.x)?;
            let (stats, l) = fit.score(&pool, &p)?;
            best = (p, stats, l);
        }
    }
    let (p, stats, l) = best;
    let provenance = Provenance {
        targets_from: String::new(),
        note: String::new(),
        targets: statistics(&fit.targets, &stats),
        loss: l,
        seeds: fit.seeds.clone(),
        learners: fit.learners,
        budget: o.budget,
        free_parameters: fit.free.iter().map(|f| f.name.to_string()).collect(),
        command: String::new(),
        coachgym_version: env!("CARGO_PKG_VERSION").into(),
    };
    Ok(Fitted {
        file: PopulationFile::new(&p, provenance),
        start_loss,
        evaluations,
    })
}

/// The provenance's statistics: each target beside what was achieved.
pub fn statistics(targets: &[Target], achieved: &[f64]) -> Vec<Statistic> {
    targets
        .iter()
        .zip(achieved)
        .map(|(t, &a)| Statistic {
            name: t.name.into(),
            target: t.value,
            achieved: a,
        })
        .collect()
}

/// What `calibrate --evaluate` finds.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Evaluation {
    /// The population seeds the loss was recomputed on (the file's, or `--seeds`).
    pub seeds: Vec<u64>,
    /// The loss the file records.
    pub recorded: f64,
    /// The loss recomputed with the file's seeds, learners and targets.
    pub recomputed: f64,
    /// Whether they agree (relative difference at most 1e-9); on other seeds than the file's, false.
    pub matches: bool,
    /// The statistics recomputed.
    pub achieved: Vec<f64>,
}

/// Recomputes the loss of `file` with the learners and targets its provenance records, on its seeds or on
/// `seeds` (an out-of-sample check).
pub fn evaluate(
    file: &PopulationFile,
    threads: usize,
    seeds: Option<&[u64]>,
) -> Result<Evaluation> {
    let p = file.population()?;
    let pr = &file.provenance;
    let defs = targets::definitions(file.task);
    let names: Vec<&str> = pr.targets.iter().map(|s| s.name.as_str()).collect();
    let expected: Vec<&str> = defs.iter().map(|d| d.name).collect();
    if names != expected {
        return Err(crate::Error::Argument(format!(
            "--evaluate: provenance.targets names {names:?}; this build's {} statistics are {expected:?}",
            file.task.name()
        )));
    }
    let values: Vec<f64> = pr.targets.iter().map(|s| s.target).collect();
    let t = targets::targets(file.task, &values);
    let seeds = seeds.unwrap_or(&pr.seeds).to_vec();
    let a = achieved(&pool(threads)?, &p, &seeds, pr.learners)?;
    let recomputed = loss(&t, &a);
    let matches =
        seeds == pr.seeds && (recomputed - pr.loss).abs() <= 1e-9 * pr.loss.abs().max(1e-12);
    Ok(Evaluation {
        seeds,
        recorded: pr.loss,
        recomputed,
        matches,
        achieved: a,
    })
}

/// The start population of a fit: `population`, else the default of `task` (what its embedded file holds).
pub fn start(task: Task, population: Option<&TaskPopulation>) -> Value {
    match population {
        Some(p) => untagged(p),
        None => untagged(&coachgym_baselines::population::code_default(task)),
    }
}

#[cfg(test)]
mod tests;
