//! The sweep's summary: the metrics of every schedule, the paired group tests and the ranking by retention.

use super::config::SweepConfig;
use super::execute::SweepResults;
use super::groups::TaskTests;
use super::metrics::ScheduleMetrics;
use coachgym_env::session::Task;
use serde::Serialize;

/// One schedule's line in the ranking.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ranked {
    /// Schedule name.
    pub name: String,
    /// Task.
    pub task: Task,
    /// Policy kind.
    pub policy: String,
    /// Rank within its task by retention error, from 1 (best).
    pub rank: usize,
    /// Plateau retention error after washout, m (mean over learners; lower is better).
    pub retention_error: Option<f64>,
    /// Its interval `[lower, upper]` at the sweep's level (95% by default), m.
    pub retention_ci95: Option<[f64; 2]>,
    /// Immediate retention error (first 3 test trials), m.
    pub immediate_error: Option<f64>,
    /// Its interval, m.
    pub immediate_ci95: Option<[f64; 2]>,
    /// Improvement of the test segment over the first unassisted segment, m.
    pub test_improvement: Option<f64>,
    /// Fraction of all trials that missed (discarded from the errors).
    pub miss_rate: f64,
}

/// Everything a sweep found; the same numbers bit for bit whatever the thread count and however often the
/// sweep was interrupted and resumed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Master seed.
    pub seed: u64,
    /// Learners per schedule.
    pub learners: u64,
    /// Interval level.
    pub level: f64,
    /// The ranking, task by task (tasks in config order), best first.
    pub schedules: Vec<Ranked>,
    /// The group tests per task (paired: every schedule runs the same learners).
    pub tests: Vec<TaskTests>,
    /// Full metrics per schedule (config order).
    pub metrics: Vec<ScheduleMetrics>,
}

fn ci(i: &super::metrics::Interval) -> Option<[f64; 2]> {
    Some([i.lower?, i.upper?])
}

/// Computes the summary of finished results, reading them back from their out dir one chunk at a time
/// ([`super::chunk::summary`]).
pub fn summarise(results: &SweepResults) -> crate::Result<Summary> {
    super::chunk::summary_in(&results.out, &results.config, results.format)
}

/// The summary from every schedule's metrics (config order) and the group tests: the ranking per task.
pub(crate) fn rank(
    c: &SweepConfig,
    metrics: Vec<ScheduleMetrics>,
    tests: Vec<TaskTests>,
) -> Summary {
    let mut schedules = Vec::new();
    for t in &tests {
        let mut rows: Vec<Ranked> = metrics
            .iter()
            .filter(|m| m.task == t.task)
            .map(|m| Ranked {
                name: m.name.clone(),
                task: m.task,
                policy: m.policy.clone(),
                rank: 0,
                retention_error: m.retention.plateau_m.mean,
                retention_ci95: ci(&m.retention.plateau_m),
                immediate_error: m.retention.immediate_m.mean,
                immediate_ci95: ci(&m.retention.immediate_m),
                test_improvement: m
                    .segments
                    .last()
                    .and_then(|g| g.improvement_m.and_then(|i| i.mean)),
                miss_rate: m.miss_rate,
            })
            .collect();
        rows.sort_by(|a, b| {
            let key = |r: &Ranked| r.retention_error.unwrap_or(f64::INFINITY);
            key(a).total_cmp(&key(b))
        });
        for (k, r) in rows.iter_mut().enumerate() {
            r.rank = k + 1;
        }
        schedules.extend(rows);
    }
    Summary {
        seed: c.seed,
        learners: c.learners,
        level: c.level,
        schedules,
        tests,
        metrics,
    }
}

#[cfg(test)]
pub(crate) mod testing {
    use super::{summarise, Summary};
    use crate::sweep::{execute, ExecuteOptions, SweepConfig};
    use std::sync::atomic::AtomicBool;

    /// The summary of the sweep `config` (TOML) run on `learners` learners, in a scratch dir.
    pub(crate) fn sweep(config: &str, learners: u64) -> Summary {
        let mut c = SweepConfig::from_toml(config).unwrap();
        c.learners = learners;
        let dir = std::env::temp_dir().join(format!(
            "coachgym-summary-{}-{:x}",
            std::process::id(),
            config.len() as u64 * 1000 + learners
        ));
        let _ = std::fs::remove_dir_all(&dir);
        let stop = AtomicBool::new(false);
        let options = ExecuteOptions {
            out: &dir,
            threads: 2,
            resume: false,
            stop: &stop,
            format: Default::default(),
        };
        let r = execute(&c, &options, &mut |_, _| {}).unwrap();
        let s = summarise(&r).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        s
    }

    /// 13 ball-return schedules with long names on a short protocol (6 + 6 + 6 trials), the first no assist.
    pub(crate) fn many_schedules() -> String {
        let mut text = String::from("seed = 3\n");
        let alphas = [
            0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 0.45, 0.55,
        ];
        for (k, a) in alphas.iter().enumerate() {
            let policy = if k == 0 {
                "{ kind = \"no-assist\" }".to_string()
            } else {
                format!("{{ kind = \"constant\", alpha = {a}, c = 1.0 }}")
            };
            text.push_str(&format!(
                "[[schedules]]\nname = \"ball-return constant alpha {a} with a rather long name {k}\"\n\
                 task = \"ball-return\"\npolicy = {policy}\nprotocol = {{ segments = [{{ kind = \"unassisted\", \
                 trials = 6 }}, {{ kind = \"coached\", trials = 6 }}, {{ kind = \"test\", trials = 6 }}] }}\n"
            ));
        }
        text
    }
}
