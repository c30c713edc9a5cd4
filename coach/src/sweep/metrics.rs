//! Per-schedule metrics: learning curve, per-segment means and PV Eq. 1 fits, improvements over the first
//! unassisted segment (the PV paper's Table 1), retention after washout, miss rate. Misses are discarded, as the
//! papers did, and counted.

use super::config::ScheduleConfig;
use super::record::LearnerRecord;
use super::reduce::ScheduleReducer;
use coachgym_env::session::{Task, TrialKind};
use coachgym_stats::{mean_ci, FitSummary};
use serde::Serialize;

/// Trials at the start of the test whose mean is the immediate retention: the first 3 test trials.
pub const IMMEDIATE_TRIALS: usize = 3;

/// Window of the rebound-recovery diagnostic, trials.
pub const RECOVERY_WINDOW: usize = 3;

/// A mean over learners with its interval; `None` fields when there are too few values (mean needs 1, the
/// interval 2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    /// Number of values (learners).
    pub n: usize,
    /// Their mean.
    pub mean: Option<f64>,
    /// Lower end of the Student-t interval at the sweep's level.
    pub lower: Option<f64>,
    /// Upper end.
    pub upper: Option<f64>,
}

impl Interval {
    /// Mean and `level` interval of the values.
    pub fn of(x: &[f64], level: f64) -> Self {
        match (x.len(), mean_ci(x, level)) {
            (n, Ok(ci)) => Self {
                n,
                mean: Some(ci.mean),
                lower: Some(ci.lower),
                upper: Some(ci.upper),
            },
            (0, Err(_)) => Self {
                n: 0,
                mean: None,
                lower: None,
                upper: None,
            },
            (n, Err(_)) => Self {
                n,
                mean: Some(x.iter().sum::<f64>() / n as f64),
                lower: None,
                upper: None,
            },
        }
    }
}

/// One trial of the learning curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurvePoint {
    /// Trial index in the session, from 0.
    pub trial: usize,
    /// Its kind.
    pub kind: TrialKind,
    /// Mean error over the learners that hit, m, with its interval (`n` = hits).
    pub error_m: Interval,
    /// Fraction of learners that missed.
    pub miss_rate: f64,
    /// Mean assist ratio applied.
    pub alpha: f64,
    /// Mean time-scale constant applied.
    pub c: f64,
}

/// The PV Eq. 1 fit of a segment's mean curve (`T` = trial number within the segment, from 1; m).
pub type Fit = FitSummary;

/// One protocol segment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentMetrics {
    /// Index of the segment in the protocol.
    pub index: usize,
    /// Its kind.
    pub kind: TrialKind,
    /// Its first trial.
    pub first_trial: usize,
    /// Its number of trials.
    pub trials: usize,
    /// Per-learner mean error over the segment's hits, m, averaged over learners.
    pub error_m: Interval,
    /// Fraction of the segment's trials that missed.
    pub miss_rate: f64,
    /// Improvement over the first (unassisted) segment, per learner `mean(seg 0) - mean(this)`, m; `None` for
    /// segment 0.
    pub improvement_m: Option<Interval>,
    /// PV Eq. 1 fit of the mean curve, `None` when it could not be fitted (see `fit_note`).
    pub fit: Option<Fit>,
    /// Why there is no fit.
    pub fit_note: Option<String>,
    /// The papers' own outcome measures over the segment.
    pub outcomes: Outcomes,
}

/// The papers' own outcome measures over a range of trials: per-learner means over the trials where each was
/// measured, averaged over learners (`n` = learners with a value; `n` 0 where the task does not measure it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Outcomes {
    /// VT Eq. 16 velocity RMSE before contact (trials at `c = 1`), m/s: the VT paper's main outcome.
    pub velocity_rmse_m_per_s: Interval,
    /// Timing error, s (target hitting: hand-velocity peak minus contact, virtual s).
    pub timing_error_s: Interval,
    /// The skill's first component (target hitting: `theta*` at contact, rad; ball return: apex x, m).
    pub skill_0: Interval,
    /// The skill's second component (target hitting: `v*` at contact, m/s; ball return: apex height, m).
    pub skill_1: Interval,
}

/// Retention after washout, from the protocol's last (test) segment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Retention {
    /// Per-learner mean error over the first [`IMMEDIATE_TRIALS`] test trials, m.
    pub immediate_m: Interval,
    /// Per-learner mean error over the test trials after the first `rebound_trials` (the plateau), m. The
    /// sweep's ranking key: lower is better.
    pub plateau_m: Interval,
    /// Test trials taken as the rebound (config `rebound_trials`).
    pub rebound_trials: usize,
    /// Diagnostic: the first test trial (from 0) from which the mean curve, averaged over
    /// [`RECOVERY_WINDOW`] trials, is within 10% of the plateau mean; `None` if never.
    pub recovery_trial: Option<usize>,
    /// The papers' own outcome measures over the plateau trials (the VT paper's test block).
    pub plateau_outcomes: Outcomes,
}

/// Everything measured on one schedule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScheduleMetrics {
    /// The schedule's name.
    pub name: String,
    /// Its task.
    pub task: Task,
    /// Its policy kind.
    pub policy: String,
    /// Learners run.
    pub learners: usize,
    /// Fraction of all trials that missed.
    pub miss_rate: f64,
    /// Mean session reward with its interval.
    pub total_reward: Interval,
    /// Per protocol segment.
    pub segments: Vec<SegmentMetrics>,
    /// Retention after washout.
    pub retention: Retention,
    /// The learning curve, per trial.
    pub curve: Vec<CurvePoint>,
}

/// Per-learner values the group tests read (index = learner; `None` where a learner had no hit).
#[derive(Debug, Clone, PartialEq)]
pub struct LearnerValues {
    /// `segment_means[0][i]`: learner `i`'s mean error over the first segment (the one segment kept: the
    /// baseline skill the tune report splits learners by).
    pub segment_means: Vec<Vec<Option<f64>>>,
    /// Learner's plateau retention error.
    pub plateau: Vec<Option<f64>>,
    /// Learner's mean VT Eq. 16 velocity RMSE over the plateau trials, m/s (`None` where not measured).
    pub plateau_velocity_rmse: Vec<Option<f64>>,
}

/// The policy kind of a schedule, as its config spells it.
pub fn policy_kind(s: &ScheduleConfig) -> String {
    serde_json::to_value(&s.policy)
        .ok()
        .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(String::from))
        .unwrap_or_default()
}

/// Computes a schedule's metrics and per-learner values from its records (learner order): the two passes of
/// [`ScheduleReducer`] over the slice.
pub fn schedule_metrics(
    s: &ScheduleConfig,
    records: &[LearnerRecord],
    level: f64,
) -> (ScheduleMetrics, LearnerValues) {
    let mut r = ScheduleReducer::new(s);
    records.iter().for_each(|x| r.first(x));
    records.iter().for_each(|x| r.second(x));
    r.finish(level)
}

#[cfg(test)]
mod tests {
    use super::*;
    use coachgym_baselines::PolicySpec;
    use coachgym_env::session::{Protocol, Segment};

    fn schedule() -> ScheduleConfig {
        let seg = |kind, trials| Segment { kind, trials };
        ScheduleConfig {
            name: "s".into(),
            task: Task::BallReturn,
            preset: Default::default(),
            population: None,
            loaded: None,
            protocol: Some(Protocol {
                segments: vec![
                    seg(TrialKind::Unassisted, 4),
                    seg(TrialKind::Coached, 4),
                    seg(TrialKind::Test, 6),
                ],
            }),
            policy: PolicySpec::NoAssist,
            rebound_trials: Some(2),
        }
    }

    fn record(learner: u64, e: &[Option<f64>]) -> LearnerRecord {
        LearnerRecord {
            learner,
            error_m: e.to_vec(),
            score: vec![0.5; e.len()],
            alpha: vec![0.0; e.len()],
            c: vec![1.0; e.len()],
            skill: vec![[None; 2]; e.len()],
            timing_error_s: vec![None; e.len()],
            velocity_rmse_m_per_s: e.to_vec(),
            total_reward: learner as f64,
            ticks: 0,
        }
    }

    #[test]
    fn segments_retention_and_misses_follow_their_definitions() {
        let s = Some;
        // Learner 0: set 1 mean 0.4, coached 0.2, test 0.3 0.3 0.3 | 0.1 0.1 0.1.
        let a = record(
            0,
            &[
                s(0.4),
                s(0.4),
                s(0.4),
                s(0.4),
                s(0.2),
                s(0.2),
                None,
                s(0.2),
                s(0.3),
                s(0.3),
                s(0.3),
                s(0.1),
                s(0.1),
                s(0.1),
            ],
        );
        // Learner 1: set 1 mean 0.6 (one miss), coached 0.4, test 0.5 x3 | 0.3 x3.
        let b = record(
            1,
            &[
                s(0.6),
                None,
                s(0.6),
                s(0.6),
                s(0.4),
                s(0.4),
                s(0.4),
                s(0.4),
                s(0.5),
                s(0.5),
                s(0.5),
                s(0.3),
                s(0.3),
                s(0.3),
            ],
        );
        let (m, v) = schedule_metrics(&schedule(), &[a, b], 0.95);
        let close =
            |x: Option<f64>, y: f64| assert!((x.unwrap() - y).abs() < 1e-12, "{x:?} vs {y}");
        close(m.segments[0].error_m.mean, 0.5);
        close(m.segments[1].improvement_m.unwrap().mean, 0.2);
        // Immediate: first 3 test trials; plateau: after the 2 rebound trials (test trials 2..6).
        close(m.retention.immediate_m.mean, 0.4);
        close(
            m.retention.plateau_m.mean,
            (0.3 + 0.1 * 3.0 + 0.5 + 0.3 * 3.0) / 4.0 / 2.0,
        );
        close(Some(m.miss_rate), 2.0 / 28.0);
        close(Some(m.segments[1].miss_rate), 1.0 / 8.0);
        assert_eq!(m.curve[1].error_m.n, 1);
        assert_eq!(m.curve[1].error_m.lower, None);
        assert_eq!(v.plateau.len(), 2);
        // Mean test curve 0.4 0.4 0.4 0.2 0.2 0.2, plateau 0.25: 3-trial windows 0.4, 0.4, 0.267 <= 0.275.
        assert_eq!(m.retention.recovery_trial, Some(2));
        assert!(m.segments[2].fit.is_some(), "{:?}", m.segments[2].fit_note);
    }
}
