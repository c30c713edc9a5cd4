//! The seam for evaluating a tune's candidates elsewhere (Ray workers): the objective of one search at one
//! point, computed from the config alone, and the evaluator a driver supplies for a whole generation.

use super::config::TuneConfig;
use super::objective::{Measure, RetentionObjective};
use crate::optimise::{Evaluate, Objective};
use crate::rollout::pool;
use crate::{Error, Result};
use coachgym_baselines::PolicySpec;
use coachgym_env::session::TrialKind;

/// Evaluates a generation's candidates of one search somewhere else: `search` indexes the config's
/// `search` list, each point is in that search's space (natural units). It must return, in order, the values
/// [`evaluate_candidate`] gives, so the tune is the same bits as a local one.
pub trait CandidateEvaluator {
    /// The objective at every point of `xs`, in order.
    fn evaluate(&self, search: usize, xs: &[Vec<f64>]) -> Result<Vec<f64>>;
}

/// The objective of search `search` of `c` on `pool`: the one `tune` minimises (the training learners,
/// common random numbers).
pub(crate) fn search_objective<'a>(
    c: &'a TuneConfig,
    search: usize,
    pool: &'a rayon::ThreadPool,
) -> RetentionObjective<'a> {
    let probe = c.schedule("probe", PolicySpec::NoAssist);
    RetentionObjective {
        pool,
        family: &c.search[search].policy,
        coached: c.protocol().count(TrialKind::Coached),
        options: probe.env_options(),
        measure: Measure::new(&probe, c.assist_penalty_m),
        seed: c.seed,
        learners: c.learners,
    }
}

/// The objective of search `search` of `c` at `x` (natural units) on `threads` threads (0: one per core):
/// what a worker computes for one candidate.
pub fn evaluate_candidate(c: &TuneConfig, search: usize, x: &[f64], threads: usize) -> Result<f64> {
    let Some(s) = c.search.get(search) else {
        return Err(Error::Argument(format!(
            "search {search} is not in the config ({} searches)",
            c.search.len()
        )));
    };
    let dims = s
        .policy
        .space(c.protocol().count(TrialKind::Coached))
        .dims
        .len();
    if x.len() != dims {
        return Err(Error::Argument(format!(
            "search {:?} has {dims} parameters, the candidate {}",
            s.name,
            x.len()
        )));
    }
    let pool = pool(threads)?;
    search_objective(c, search, &pool).evaluate(x)
}

/// The resolved config as sent to workers (JSON, population learners included: a worker reads no file).
pub fn tune_config_to_wire(c: &TuneConfig) -> Result<String> {
    Ok(serde_json::to_string(c)?)
}

/// The config a worker received from [`tune_config_to_wire`], validated.
pub fn tune_config_from_wire(text: &str) -> Result<TuneConfig> {
    let c: TuneConfig = serde_json::from_str(text)
        .map_err(|e| Error::Config(format!("tune config (as sent to a worker): {e}")))?;
    c.validate()?;
    Ok(c)
}

/// One search's view of a [`CandidateEvaluator`], as the optimiser asks for it.
pub(crate) struct Search<'a>(pub &'a dyn CandidateEvaluator, pub usize);

impl Evaluate for Search<'_> {
    fn evaluate_all(&self, xs: &[Vec<f64>]) -> Result<Vec<f64>> {
        self.0.evaluate(self.1, xs)
    }
}
