//! What a sweep keeps of one learner's session: per trial the error (`None` for a miss), score, knobs and the
//! papers' own outcome measures (the skill, timing, and VT Eq. 16's velocity RMSE), measured values in single
//! precision.

use crate::rollout::SessionRecord;
use serde::{Deserialize, Serialize};

/// One learner's session, reduced to what the metrics read. Stored in the results file; JSON floats
/// round-trip exactly (serde_json's `float_roundtrip`), so numbers read back equal those computed.
///
/// The measured values (error, score, skill, timing error, velocity RMSE) are rounded once, here, to the
/// nearest `f32` (a relative step of 2^-24: 6 nm on a 0.1 m error, far below the camera's millimetres), which
/// is how the Parquet dataset stores them, in half the bytes of a double. So every format, backend and
/// resume sees the same numbers, and the statistics, tuner objective and plots are computed from them. The
/// knobs (`alpha`, `c`), the session reward and the ticks stay exact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearnerRecord {
    /// The learner's index in the population.
    pub learner: u64,
    /// Task error per trial, m; `None` for a trial without outcome (a miss).
    pub error_m: Vec<Option<f64>>,
    /// Score per trial, `[0, 1]`.
    pub score: Vec<f64>,
    /// Assist ratio applied per trial.
    pub alpha: Vec<f64>,
    /// Time-scale constant applied per trial.
    pub c: Vec<f64>,
    /// The trial's skill per trial (target hitting: `(theta* rad, v* m/s)` at contact, VT paper; ball return:
    /// the apex `(x, z)` m, PV paper); `None` where not measured (a miss). Empty in files written before it.
    #[serde(default)]
    pub skill: Vec<[Option<f64>; 2]>,
    /// Timing error per trial, s (target hitting: hand-velocity peak minus contact, virtual s; ball return:
    /// racket-level crossing minus the planner's `t_2`); `None` where not measured.
    #[serde(default)]
    pub timing_error_s: Vec<Option<f64>>,
    /// VT Eq. 16 velocity RMSE before contact against the primitive reference per trial, m/s (target hitting
    /// at `c = 1`); `None` elsewhere.
    #[serde(default)]
    pub velocity_rmse_m_per_s: Vec<Option<f64>>,
    /// Sum of the environment's rewards.
    pub total_reward: f64,
    /// 1 kHz ticks simulated over the session.
    pub ticks: u64,
}

impl From<&SessionRecord> for LearnerRecord {
    fn from(s: &SessionRecord) -> Self {
        Self {
            learner: s.learner,
            error_m: s
                .trials
                .iter()
                .map(|t| t.error_m.filter(|e| e.is_finite()).map(single))
                .collect(),
            score: s.trials.iter().map(|t| single(t.score)).collect(),
            alpha: s.trials.iter().map(|t| t.alpha).collect(),
            c: s.trials.iter().map(|t| t.c).collect(),
            skill: s.trials.iter().map(|t| t.skill.map(finite)).collect(),
            timing_error_s: s.trials.iter().map(|t| finite(t.timing_error_s)).collect(),
            velocity_rmse_m_per_s: s
                .trials
                .iter()
                .map(|t| finite(t.velocity_rmse_m_per_s))
                .collect(),
            total_reward: s.total_reward,
            ticks: s.trials.iter().map(|t| t.ticks as u64).sum(),
        }
    }
}

/// A measured value as the dataset stores it: the nearest `f32`, widened back (exactly).
fn single(x: f64) -> f64 {
    x as f32 as f64
}

/// A finite measured value in single precision, `None` where not measured (NaN).
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(single(x))
}

/// Mean of the values present among `trials` of `v`, `None` when there are none (or `v` is shorter).
fn mean_present(v: &[Option<f64>], trials: std::ops::Range<usize>) -> Option<f64> {
    let x: Vec<f64> = v.get(trials)?.iter().flatten().copied().collect();
    (!x.is_empty()).then(|| x.iter().sum::<f64>() / x.len() as f64)
}

impl LearnerRecord {
    /// Mean VT Eq. 16 velocity RMSE over the measured trials among `trials`, m/s.
    pub fn mean_velocity_rmse(&self, trials: std::ops::Range<usize>) -> Option<f64> {
        mean_present(&self.velocity_rmse_m_per_s, trials)
    }

    /// Mean timing error over the measured trials among `trials`, s.
    pub fn mean_timing_error(&self, trials: std::ops::Range<usize>) -> Option<f64> {
        mean_present(&self.timing_error_s, trials)
    }

    /// Mean skill component `k` (0 or 1) over the measured trials among `trials`.
    pub fn mean_skill(&self, k: usize, trials: std::ops::Range<usize>) -> Option<f64> {
        let v: Vec<Option<f64>> = self
            .skill
            .get(trials.clone())?
            .iter()
            .map(|s| s[k])
            .collect();
        mean_present(&v, 0..v.len())
    }

    /// Whether every per-trial field has `n` entries (the outcome fields may also be empty: older files).
    pub fn has_trials(&self, n: usize) -> bool {
        let outcome = |len: usize| len == n || len == 0;
        self.error_m.len() == n
            && self.score.len() == n
            && self.alpha.len() == n
            && self.c.len() == n
            && outcome(self.skill.len())
            && outcome(self.timing_error_s.len())
            && outcome(self.velocity_rmse_m_per_s.len())
    }

    /// Mean error over the hits among `trials`, `None` when none of them hit.
    pub fn mean_error(&self, trials: std::ops::Range<usize>) -> Option<f64> {
        let hits: Vec<f64> = self.error_m[trials].iter().flatten().copied().collect();
        (!hits.is_empty()).then(|| hits.iter().sum::<f64>() / hits.len() as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_error_discards_misses() {
        let r = LearnerRecord {
            learner: 0,
            error_m: vec![Some(0.1), None, Some(0.3), None],
            score: vec![0.0; 4],
            alpha: vec![0.0; 4],
            c: vec![1.0; 4],
            skill: vec![
                [Some(0.7), Some(0.4)],
                [None, None],
                [Some(0.5), Some(0.6)],
                [None; 2],
            ],
            timing_error_s: vec![Some(0.01), None, Some(-0.03), None],
            velocity_rmse_m_per_s: vec![None, Some(0.05), Some(0.07), None],
            total_reward: 0.0,
            ticks: 0,
        };
        assert!((r.mean_error(0..4).unwrap() - 0.2).abs() < 1e-15);
        assert_eq!(r.mean_error(1..2), None);
        assert_eq!(r.mean_error(3..4), None);
        assert!((r.mean_velocity_rmse(0..4).unwrap() - 0.06).abs() < 1e-15);
        assert!((r.mean_timing_error(0..3).unwrap() + 0.01).abs() < 1e-15);
        assert!((r.mean_skill(1, 0..4).unwrap() - 0.5).abs() < 1e-15);
        assert_eq!(r.mean_velocity_rmse(3..4), None);
        assert!(r.has_trials(4) && !r.has_trials(3));
    }

    /// The papers' outcome measures come from each trial's record, NaN (not measured) as `None`, measured
    /// values rounded to single precision.
    #[test]
    fn records_carry_the_papers_outcome_measures_per_trial() {
        use coachgym_env::session::{TrialInfo, TrialKind};
        let t = |rmse: f64| TrialInfo {
            trial: 0,
            kind: TrialKind::Unassisted,
            alpha: 0.0,
            c: 1.0,
            hit: true,
            error_m: Some(0.1),
            score: 0.9,
            skill: [0.69, f64::NAN],
            skill_error: [0.0; 2],
            timing_error_s: 0.02,
            velocity_rmse_m_per_s: rmse,
            max_force_n: f64::NAN,
            ticks: 10,
        };
        let s = SessionRecord {
            learner: 3,
            trials: vec![t(0.05), t(f64::NAN)],
            total_reward: 0.0,
        };
        let r = LearnerRecord::from(&s);
        let f = |x: f32| Some(x as f64);
        assert_eq!(r.skill, vec![[f(0.69), None]; 2]);
        assert_eq!(r.timing_error_s, vec![f(0.02); 2]);
        assert_eq!(r.velocity_rmse_m_per_s, vec![f(0.05), None]);
        assert_eq!((r.error_m[0], r.score[0]), (f(0.1), 0.9f32 as f64));
        assert_eq!((r.alpha[0], r.c[0]), (0.0, 1.0));
    }

    #[test]
    fn records_written_before_the_outcome_fields_still_read() {
        let old = r#"{"learner":1,"error_m":[0.1],"score":[0.5],"alpha":[0.0],"c":[1.0],"total_reward":0.0,"ticks":3}"#;
        let r: LearnerRecord = serde_json::from_str(old).unwrap();
        assert!(r.velocity_rmse_m_per_s.is_empty() && r.has_trials(1));
    }

    #[test]
    fn records_round_trip_through_json_bit_for_bit() {
        let r = LearnerRecord {
            learner: 7,
            error_m: vec![Some(0.1 + 0.2), None, Some(1.0 / 3.0), Some(5e-324)],
            score: vec![0.1 + 0.7, 0.0, 1.0, std::f64::consts::PI],
            alpha: vec![0.5; 4],
            c: vec![0.7777777777777777; 4],
            skill: vec![[Some(0.1 + 0.2), None]; 4],
            timing_error_s: vec![Some(-1.0 / 3.0); 4],
            velocity_rmse_m_per_s: vec![None, Some(0.07), None, Some(1e-300)],
            total_reward: -1.0 / 7.0,
            ticks: 1234,
        };
        let back: LearnerRecord =
            serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
        assert_eq!(back, r);
    }
}
