//! The papers' protocols as runnable studies on synthetic populations: `coachgym reproduce vra` and
//! `coachgym reproduce ball-return`.
//!
//! Each group is its own learners (group I: learners `0..n`, group II: `n..2n` of the same seed), every learner
//! is a draw from the population defaults, nothing is tuned per seed or per check.

pub mod ball_return;
pub mod coaching;
pub mod subjects;
pub mod vra;

use crate::rollout::{rollouts, SessionRecord};
use crate::Result;
use coachgym_baselines::PolicySpec;
use coachgym_env::learner::TaskPopulation;
use coachgym_env::session::{AnyEnv, EnvOptions, Protocol, Task};

/// Default learners per group (the issue asks for at least 100).
pub const DEFAULT_LEARNERS: u64 = 100;

/// Most learners per group: 10 000, a thousand times the papers' groups. Both groups' sessions are held in
/// memory (about 130 bytes a trial: some 0.8 GB for ball return's 312 trials) and run in minutes on a few
/// cores; `reproduce --learners 18446744073709551615` ran for ever.
pub const MAX_LEARNERS: u64 = 10_000;

/// A target statistic a study computes, for `coachgym calibrate`: its name, the paper's value and the scale
/// its error is measured against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatisticDef {
    /// Name, as population files and `calibrate` print it.
    pub name: &'static str,
    /// The paper's value.
    pub paper: f64,
    /// Scale of the error in the loss: `Some(s)` divides the error by `s` (for values near 1, such as `c`);
    /// `None` divides it by the target (a relative error).
    pub scale: Option<f64>,
}

/// The environment options of a study's group: `options` with the population, when one is given.
pub(crate) fn with_population(
    options: EnvOptions,
    population: Option<&TaskPopulation>,
) -> EnvOptions {
    EnvOptions {
        population: population.copied(),
        ..options
    }
}

/// A paper's two-group design, each group its own people: `groups[0]` runs on learners `0..learners` of `seed`,
/// `groups[1]` on `learners..2 learners`, each a policy on `task` with its protocol (`None`: the paper's), the
/// learners drawn from `population` (default: the novice preset).
pub(crate) fn two_groups(
    pool: &rayon::ThreadPool,
    task: Task,
    population: Option<&TaskPopulation>,
    (learners, seed): (u64, u64),
    groups: [(Option<Protocol>, PolicySpec); 2],
) -> Result<(Vec<SessionRecord>, Vec<SessionRecord>)> {
    let [(p0, s0), (p1, s1)] = groups;
    let env = |protocol: Option<Protocol>| EnvOptions {
        protocol,
        ..with_population(EnvOptions::new(task), population)
    };
    let first = run_group(pool, &env(p0), &s0, seed, 0, learners)?;
    let second = run_group(pool, &env(p1), &s1, seed, learners, learners)?;
    Ok((first, second))
}

/// Runs `spec` on learners `first..first + n` of `seed` in the environment `options` describe, on `pool`.
pub(crate) fn run_group(
    pool: &rayon::ThreadPool,
    options: &EnvOptions,
    spec: &PolicySpec,
    seed: u64,
    first: u64,
    n: u64,
) -> Result<Vec<SessionRecord>> {
    if !(2..=MAX_LEARNERS).contains(&n) {
        return Err(crate::Error::Argument(format!(
            "--learners: {n} is out of range: 2 <= learners <= {MAX_LEARNERS}"
        )));
    }
    AnyEnv::new(options)?;
    rollouts(pool, || AnyEnv::new(options), spec, seed, first..first + n)
}

/// Mean of the finite values, NaN if there are none.
pub(crate) fn finite_mean<I: IntoIterator<Item = f64>>(values: I) -> f64 {
    let (sum, n) = values
        .into_iter()
        .filter(|x| x.is_finite())
        .fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        sum / n as f64
    }
}

/// Sample SD of the finite values (`coachgym_stats::sample_sd`), NaN with fewer than 2.
pub(crate) fn finite_sd<I: IntoIterator<Item = f64>>(values: I) -> f64 {
    let v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
    coachgym_stats::sample_sd(&v).unwrap_or(f64::NAN)
}

/// The rows of `rows` whose every value is finite (learners measured in every set or block).
pub(crate) fn complete<const K: usize>(rows: &[[f64; K]]) -> Vec<[f64; K]> {
    rows.iter()
        .filter(|r| r.iter().all(|x| x.is_finite()))
        .copied()
        .collect()
}
