//! Baseline returns: the mean episode return of every default-sweep baseline, per task and reward option.
//!
//! These are the reference scores of the gymnasium environments (their `reward_threshold` is the best
//! baseline's mean under the default reward); Python's `coachgym.baseline_returns` and
//! `bindings/examples/baseline_returns.py` call [`baseline_returns`].

use crate::rollout::rollouts;
use crate::sweep::config::SweepConfig;
use crate::{Error, Result};
use coachgym_env::session::{AnyEnv, EnvOptions, RewardOptions, Task};

/// One baseline's returns under one reward option.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineReturn {
    /// The schedule's name in the default sweep (`coach/sweep-default.toml`).
    pub name: String,
    /// Mean episode return (sum of the rewards of one session) over every episode.
    pub mean: f64,
    /// Standard error of that mean: sample SD / sqrt(episodes).
    pub se: f64,
    /// Episodes run: learners `0..learners` of each seed.
    pub episodes: usize,
}

/// Runs every default-sweep baseline of `task` (novice learners, the paper protocol) for learners
/// `0..learners` of each of `seeds` with the reward `reward`, on `pool`; one row per baseline in the sweep's
/// order. The same arguments give the same bits on any thread count.
pub fn baseline_returns(
    pool: &rayon::ThreadPool,
    task: Task,
    reward: RewardOptions,
    seeds: &[u64],
    learners: u64,
) -> Result<Vec<BaselineReturn>> {
    if seeds.is_empty() || learners == 0 {
        return Err(Error::Argument(
            "baseline_returns: needs at least one seed and one learner".into(),
        ));
    }
    let options = EnvOptions {
        reward,
        ..EnvOptions::new(task)
    };
    let env = AnyEnv::new(&options)?;
    let config = SweepConfig::default_config();
    config
        .schedules
        .iter()
        .filter(|s| s.task == task)
        .map(|s| {
            let mut returns = Vec::new();
            for &seed in seeds {
                let records = rollouts(
                    pool,
                    || Ok::<_, Error>(env.clone()),
                    &s.policy,
                    seed,
                    0..learners,
                )?;
                returns.extend(records.iter().map(|r| r.total_reward));
            }
            let (mean, se) = mean_se(&returns);
            Ok(BaselineReturn {
                name: s.name.clone(),
                mean,
                se,
                episodes: returns.len(),
            })
        })
        .collect()
}

/// Mean and standard error of `x` (SE 0 for fewer than two values).
fn mean_se(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    if x.len() < 2 {
        return (mean, 0.0);
    }
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use coachgym_env::session::RewardMode;

    #[test]
    fn every_target_hitting_baseline_is_scored_the_same_on_any_thread_count() {
        let reward = RewardOptions {
            mode: RewardMode::Progress,
            ..RewardOptions::default()
        };
        let run = |threads| {
            let pool = crate::rollout::pool(threads).unwrap();
            baseline_returns(&pool, Task::TargetHitting, reward, &[1, 2], 2).unwrap()
        };
        let one = run(1);
        let names = SweepConfig::default_config()
            .schedules
            .iter()
            .filter(|s| s.task == Task::TargetHitting)
            .count();
        assert_eq!(one.len(), names);
        assert!(one
            .iter()
            .all(|r| r.episodes == 4 && r.mean.is_finite() && r.se.is_finite()));
        assert_eq!(one, run(2));
    }

    #[test]
    fn mean_and_standard_error() {
        let (m, se) = mean_se(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m, 2.5);
        assert!((se - (5.0f64 / 3.0 / 4.0).sqrt()).abs() < 1e-12);
    }
}
