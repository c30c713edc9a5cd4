//! Streaming reduction of one schedule's records into its metrics: two passes over the learners in learner
//! order (sums, then squared deviations from the means), so memory holds a few numbers per trial and measure
//! plus the paired tests' three per-learner values, and the numbers are those of the whole-vector formulas
//! bit for bit.

use super::config::{test_len, ScheduleConfig};
use super::metrics::{
    policy_kind, CurvePoint, Fit, Interval, LearnerValues, Outcomes, Retention, ScheduleMetrics,
    SegmentMetrics, IMMEDIATE_TRIALS, RECOVERY_WINDOW,
};
use super::record::LearnerRecord;
use coachgym_env::session::Protocol;
use coachgym_stats::fit_learning_curve_at;

/// What `x.iter().sum::<f64>()` starts from, so sums taken value by value give the same bits.
fn zero() -> f64 {
    std::iter::empty::<f64>().sum()
}

/// Moments of a stream of values read twice in the same order: count and sum on the first pass, the sum of
/// squared deviations from the mean on the second. [`Moments::interval`] then equals [`Interval::of`] on the
/// same values bit for bit.
#[derive(Debug, Clone, Copy)]
pub struct Moments {
    n: usize,
    sum: f64,
    ss: f64,
    finite: bool,
}

impl Default for Moments {
    fn default() -> Self {
        Self {
            n: 0,
            sum: zero(),
            ss: zero(),
            finite: true,
        }
    }
}

impl Moments {
    /// First pass: counts `x` (`None` values are skipped).
    pub fn first(&mut self, x: Option<f64>) {
        if let Some(x) = x {
            self.n += 1;
            self.sum += x;
            self.finite &= x.is_finite();
        }
    }

    /// The mean after the first pass (NaN for no values).
    fn mean(&self) -> f64 {
        self.sum / self.n as f64
    }

    /// Second pass: the same values in the same order.
    pub fn second(&mut self, x: Option<f64>) {
        if let Some(x) = x {
            let m = self.mean();
            self.ss += (x - m) * (x - m);
        }
    }

    /// Mean and `level` interval, as [`Interval::of`] gives them.
    pub fn interval(&self, level: f64) -> Interval {
        let ci = self
            .finite
            .then(|| coachgym_stats::mean_ci_from_moments(self.n, self.mean(), self.ss, level).ok())
            .flatten();
        match (self.n, ci) {
            (n, Some(ci)) => Interval {
                n,
                mean: Some(ci.mean),
                lower: Some(ci.lower),
                upper: Some(ci.upper),
            },
            (0, None) => Interval {
                n: 0,
                mean: None,
                lower: None,
                upper: None,
            },
            (n, None) => Interval {
                n,
                mean: Some(self.mean()),
                lower: None,
                upper: None,
            },
        }
    }
}

/// Number of per-learner measures kept per segment: mean error, improvement over segment 0, and the four
/// outcome measures.
const PER_SEGMENT: usize = 6;

/// The four outcome measures of `r` over `t`.
fn outcomes(r: &LearnerRecord, t: std::ops::Range<usize>) -> [Option<f64>; 4] {
    [
        r.mean_velocity_rmse(t.clone()),
        r.mean_timing_error(t.clone()),
        r.mean_skill(0, t.clone()),
        r.mean_skill(1, t),
    ]
}

fn outcome_intervals(m: &[Moments], level: f64) -> Outcomes {
    Outcomes {
        velocity_rmse_m_per_s: m[0].interval(level),
        timing_error_s: m[1].interval(level),
        skill_0: m[2].interval(level),
        skill_1: m[3].interval(level),
    }
}

/// One schedule's metrics, built from its records fed in learner order: every record to
/// [`ScheduleReducer::first`], then every record again, in the same order, to [`ScheduleReducer::second`],
/// then [`ScheduleReducer::finish`].
#[derive(Debug)]
pub struct ScheduleReducer {
    schedule: ScheduleConfig,
    protocol: Protocol,
    /// Per trial: hit errors, summed alpha, summed c.
    hits: Vec<Moments>,
    alpha: Vec<f64>,
    c: Vec<f64>,
    /// Per-learner measures: [`PER_SEGMENT`] per segment, then immediate, plateau, the plateau's four
    /// outcomes and the session reward.
    measures: Vec<Moments>,
    learners: usize,
    misses: usize,
    values: LearnerValues,
}

impl ScheduleReducer {
    /// An empty reduction of schedule `s`.
    pub fn new(s: &ScheduleConfig) -> Self {
        let protocol = s.protocol();
        let n = protocol.len();
        let measures = PER_SEGMENT * protocol.segments.len() + 7;
        Self {
            schedule: s.clone(),
            protocol,
            hits: vec![Moments::default(); n],
            alpha: vec![zero(); n],
            c: vec![zero(); n],
            measures: vec![Moments::default(); measures],
            learners: 0,
            misses: 0,
            values: LearnerValues {
                segment_means: vec![Vec::new()],
                plateau: Vec::new(),
                plateau_velocity_rmse: Vec::new(),
            },
        }
    }

    /// Trials of the test segment, of the immediate retention and of the plateau.
    fn ranges(&self) -> [std::ops::Range<usize>; 2] {
        let n = self.protocol.len();
        let n_test = test_len(&self.protocol);
        let start = n - n_test;
        [
            start..start + IMMEDIATE_TRIALS.min(n_test),
            start + self.schedule.rebound_trials()..n,
        ]
    }

    /// The per-learner measures of `r`, in the order of `measures`.
    fn learner(&self, r: &LearnerRecord) -> Vec<Option<f64>> {
        let mut v = Vec::with_capacity(self.measures.len());
        let mut start = 0;
        let mut base = None;
        for (g, seg) in self.protocol.segments.iter().enumerate() {
            let range = start..start + seg.trials;
            let mean = r.mean_error(range.clone());
            if g == 0 {
                base = mean;
            }
            v.push(mean);
            v.push((g > 0).then(|| Some(base? - mean?)).flatten());
            v.extend(outcomes(r, range));
            start += seg.trials;
        }
        let [immediate, plateau] = self.ranges();
        v.push(r.mean_error(immediate));
        v.push(r.mean_error(plateau.clone()));
        v.extend(outcomes(r, plateau));
        v.push(Some(r.total_reward));
        v
    }

    /// First pass over learner `r` (learner order).
    pub fn first(&mut self, r: &LearnerRecord) {
        let v = self.learner(r);
        for (m, x) in self.measures.iter_mut().zip(&v) {
            m.first(*x);
        }
        for t in 0..self.hits.len() {
            self.hits[t].first(r.error_m[t]);
            self.alpha[t] += r.alpha[t];
            self.c[t] += r.c[t];
        }
        self.learners += 1;
        self.misses += r.error_m.iter().filter(|e| e.is_none()).count();
        let plateau = PER_SEGMENT * self.protocol.segments.len() + 1;
        self.values.segment_means[0].push(v[0]);
        self.values.plateau.push(v[plateau]);
        self.values.plateau_velocity_rmse.push(v[plateau + 1]);
    }

    /// Second pass over learner `r`, after every learner's first.
    pub fn second(&mut self, r: &LearnerRecord) {
        let v = self.learner(r);
        for (m, x) in self.measures.iter_mut().zip(&v) {
            m.second(*x);
        }
        for t in 0..self.hits.len() {
            self.hits[t].second(r.error_m[t]);
        }
    }

    /// The schedule's metrics and the per-learner values the group tests read (`segment_means` holds the
    /// first segment's only).
    pub fn finish(self, level: f64) -> (ScheduleMetrics, LearnerValues) {
        let protocol = &self.protocol;
        let n_trials = protocol.len();
        let n = self.learners.max(1) as f64;
        let curve: Vec<CurvePoint> = (0..n_trials)
            .map(|t| CurvePoint {
                trial: t,
                kind: protocol.kind(t).expect("trial inside the protocol"),
                error_m: self.hits[t].interval(level),
                miss_rate: 1.0 - self.hits[t].n as f64 / n,
                alpha: self.alpha[t] / n,
                c: self.c[t] / n,
            })
            .collect();
        let mut start = 0;
        let mut segments = Vec::new();
        for (index, seg) in protocol.segments.iter().enumerate() {
            let range = start..start + seg.trials;
            let m = &self.measures[PER_SEGMENT * index..PER_SEGMENT * (index + 1)];
            let misses = curve[range.clone()]
                .iter()
                .map(|p| p.miss_rate)
                .sum::<f64>()
                / seg.trials as f64;
            let (t, e): (Vec<f64>, Vec<f64>) = curve[range.clone()]
                .iter()
                .enumerate()
                .filter_map(|(k, p)| Some(((k + 1) as f64, p.error_m.mean?)))
                .unzip();
            let (fit, fit_note) = match fit_learning_curve_at(&t, &e) {
                Ok(f) => (Some(Fit::from(f)), None),
                Err(err) => (None, Some(err.to_string())),
            };
            segments.push(SegmentMetrics {
                index,
                kind: seg.kind,
                first_trial: start,
                trials: seg.trials,
                error_m: m[0].interval(level),
                miss_rate: misses,
                improvement_m: (index > 0).then(|| m[1].interval(level)),
                fit,
                fit_note,
                outcomes: outcome_intervals(&m[2..], level),
            });
            start += seg.trials;
        }
        let n_test = test_len(protocol);
        let test_start = n_trials - n_test;
        let tail = &self.measures[PER_SEGMENT * protocol.segments.len()..];
        let plateau_m = tail[1].interval(level);
        let recovery_trial = plateau_m.mean.and_then(|p| {
            let test = &curve[test_start..];
            (0..n_test.saturating_sub(RECOVERY_WINDOW - 1)).find(|&k| {
                let w: Vec<f64> = test[k..k + RECOVERY_WINDOW]
                    .iter()
                    .filter_map(|q| q.error_m.mean)
                    .collect();
                !w.is_empty() && w.iter().sum::<f64>() / w.len() as f64 <= 1.1 * p
            })
        });
        let s = &self.schedule;
        let metrics = ScheduleMetrics {
            name: s.name.clone(),
            task: s.task,
            policy: policy_kind(s),
            learners: self.learners,
            miss_rate: self.misses as f64 / (n * n_trials as f64),
            total_reward: tail[6].interval(level),
            segments,
            retention: Retention {
                immediate_m: tail[0].interval(level),
                plateau_m,
                rebound_trials: s.rebound_trials(),
                recovery_trial,
                plateau_outcomes: outcome_intervals(&tail[2..6], level),
            },
            curve,
        };
        (metrics, self.values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The two-pass moments give the whole-vector interval bit for bit, on awkward values and counts.
    #[test]
    fn streamed_moments_equal_the_whole_vector_interval_bit_for_bit() {
        let mut x = 0.123456789_f64;
        for n in [0usize, 1, 2, 3, 17, 1000] {
            let v: Vec<Option<f64>> = (0..n)
                .map(|i| {
                    x = (x * 3.7 + 0.1).fract();
                    (i % 5 != 3).then_some(x * 1e-3 + 0.2)
                })
                .collect();
            let mut m = Moments::default();
            v.iter().for_each(|x| m.first(*x));
            v.iter().for_each(|x| m.second(*x));
            let present: Vec<f64> = v.iter().flatten().copied().collect();
            let want = Interval::of(&present, 0.95);
            let got = m.interval(0.95);
            assert_eq!(format!("{got:?}"), format!("{want:?}"), "n = {n}");
            assert_eq!(got.mean.map(f64::to_bits), want.mean.map(f64::to_bits));
            assert_eq!(got.lower.map(f64::to_bits), want.lower.map(f64::to_bits));
        }
        let mut m = Moments::default();
        for x in [Some(1.0), Some(f64::INFINITY)] {
            m.first(x);
        }
        assert_eq!(m.interval(0.95), Interval::of(&[1.0, f64::INFINITY], 0.95));
    }
}
