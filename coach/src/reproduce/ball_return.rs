//! The PV paper's experiment: 3 sets of 104 trials; the assisted group gets alpha = 0.5 guidance in set 2 only.

use super::subjects::{checks as six_subject_checks, SubjectCheck};
use super::{complete, finite_mean, finite_sd, two_groups, StatisticDef};
use crate::rollout::{pool, SessionRecord};
use crate::Result;
use coachgym_baselines::Constant;
use coachgym_baselines::PolicySpec;
use coachgym_env::learner::TaskPopulation;
use coachgym_env::session::{Protocol, Segment, Task, TrialKind};
use coachgym_stats::{fit_learning_curve, two_way_anova, FitSummary};
use serde::Serialize;

/// Trials per set.
pub const SET: usize = 104;

/// The PV paper's Table 1 "All data": improvements (m) control set 2, set 3, assisted set 2, set 3.
pub const PAPER_IMPROVEMENT: [f64; 4] = [0.0520, 0.0637, 0.133, 0.0533];

/// Improvement of the mean error from set 1, m.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Improvement {
    /// Set 1 minus set 2.
    pub set2: f64,
    /// Set 1 minus set 3.
    pub set3: f64,
}

/// The PV paper's Table 1 "All data": between-subject SDs of the improvements (m), in the same order.
pub const PAPER_IMPROVEMENT_SD: [f64; 4] = [0.032, 0.022, 0.072, 0.026];

/// The assisted group's washout rebound (m, trials), from its group-mean error curve.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Washout {
    /// Mean error of the last 5 trials of set 2 (guided).
    pub end_of_set2_m: f64,
    /// Error of the first washout (set-3) trial.
    pub first_trial_m: f64,
    /// Set-3 plateau: mean error of set-3 trials 21-40.
    pub plateau_m: f64,
    /// Trials after the first washout trial until the 3-trial mean of the error (from that trial on) is at
    /// or below half way from the first trial's error to the plateau; 0 if the first trial is already there
    /// (no rebound above the plateau); the set's length if never.
    pub half_way_trials: usize,
}

impl Washout {
    /// The rebound of a set-3 curve `set3` after a set-2 curve `set2`.
    pub fn of(set2: &[f64], set3: &[f64]) -> Self {
        let end_of_set2_m = finite_mean(set2[set2.len().saturating_sub(5)..].iter().copied());
        let first_trial_m = set3[0];
        let plateau_m = finite_mean(set3[20..40.min(set3.len())].iter().copied());
        let half = plateau_m + 0.5 * (first_trial_m - plateau_m);
        let half_way_trials = (0..set3.len().saturating_sub(2))
            .find(|&k| finite_mean(set3[k..k + 3].iter().copied()) <= half)
            .unwrap_or(set3.len());
        Self {
            end_of_set2_m,
            first_trial_m,
            plateau_m,
            half_way_trials,
        }
    }

    /// The done-when criterion: the first washout trial is above the end of set 2 and above the plateau,
    /// and the error is half way back to the plateau within 10 trials.
    pub fn rebounds_and_recovers(&self) -> bool {
        self.first_trial_m > self.end_of_set2_m
            && self.first_trial_m > self.plateau_m
            && self.half_way_trials <= 10
    }
}

/// PV Eq. 1 fit of a group's mean learning curve in one set (m, 1/trial).
pub type Fit = FitSummary;

/// A value per group.
#[derive(Debug, Clone, Serialize)]
pub struct ByGroup<T> {
    /// Group A (no guidance).
    pub control: T,
    /// Group B (alpha = 0.5 in set 2).
    pub assisted: T,
}

/// Two-way ANOVA (group x set) on per-learner improvements, as the paper ran it.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Anova {
    /// F and p of the group factor.
    pub group: [f64; 2],
    /// F and p of the set factor.
    pub set: [f64; 2],
    /// F and p of the interaction.
    pub interaction: [f64; 2],
}

/// The study's results.
#[derive(Debug, Clone, Serialize)]
pub struct BallReturnStudy {
    /// Master seed.
    pub seed: u64,
    /// Learners per group.
    pub learners: u64,
    /// Mean of per-learner improvements (misses discarded, as the paper did).
    pub improvement: ByGroup<Improvement>,
    /// The paper's Table 1 "All data".
    pub paper_improvement: ByGroup<Improvement>,
    /// Between-learner SD of the per-learner improvements (misses discarded).
    pub improvement_sd: ByGroup<Improvement>,
    /// The paper's Table 1 SDs.
    pub paper_improvement_sd: ByGroup<Improvement>,
    /// The assisted group's washout rebound.
    pub washout: Washout,
    /// Mean error per set, m.
    pub set_mean_error_m: ByGroup<[f64; 3]>,
    /// PV Eq. 1 fit of the group-mean curve per set (T = 1..104).
    pub fit: ByGroup<[Fit; 3]>,
    /// Trials after washout until the assisted group's error has recovered from the rebound: the first set-3
    /// trial from which the 3-trial moving average of the group-mean error is within 10% of the post-rebound
    /// level (the mean of set-3 trials 21-40; later trials include slow learning, not the rebound).
    pub rebound_recovery_trials: usize,
    /// The same recovery read off the set-3 PV Eq. 1 fit: trials until `E(T)` is within 10% of its asymptote
    /// `c` (0 if it starts there). One exponential must carry both the rebound and the slow learning, so
    /// this is longer.
    pub eq1_fit_recovery_trials: f64,
    /// Trials after washout until the assisted group's mean error is back within its set-2 (guided) mean plus
    /// 10%; `None` if it never is in set 3.
    pub recovery_to_set2_level_trials: Option<usize>,
    /// Share of trials without an apex (discarded) per set, per group.
    pub miss_rate: ByGroup<[f64; 3]>,
    /// Group-mean error per trial, m (misses discarded): the learning curves of Fig. 8.
    pub mean_error_by_trial: ByGroup<Vec<f64>>,
    /// ANOVA on improvements.
    pub anova: Anova,
    /// Table 1's statistics of six subjects (means, SDs, SD ratio, the Fig. 9 correlation) placed among
    /// six-learner samples of each simulated group (learners with all three sets).
    pub six_subjects: ByGroup<Vec<SubjectCheck>>,
}

/// Per-learner mean error of each set (misses discarded).
fn set_means(r: &SessionRecord) -> [f64; 3] {
    std::array::from_fn(|s| {
        finite_mean(
            r.trials[s * SET..(s + 1) * SET]
                .iter()
                .map(|t| t.error_m.unwrap_or(f64::NAN)),
        )
    })
}

/// Group-mean error per trial (misses discarded).
fn curve(g: &[SessionRecord]) -> Vec<f64> {
    (0..3 * SET)
        .map(|n| finite_mean(g.iter().map(|r| r.trials[n].error_m.unwrap_or(f64::NAN))))
        .collect()
}

/// Trials (from 1) until the 3-trial moving average of `set3` is within 10% of its post-rebound level (the
/// mean of trials 21-40); the set's length if it never is.
pub fn rebound_recovery(set3: &[f64]) -> usize {
    let level = finite_mean(set3[20..40.min(set3.len())].iter().copied()) * 1.1;
    (0..set3.len().saturating_sub(2))
        .find(|&k| finite_mean(set3[k..k + 3].iter().copied()) <= level)
        .map_or(set3.len(), |k| k + 1)
}

/// The PV paper's protocol for the control group: 312 trials, none coached, set 3 the test.
pub fn control_protocol() -> Protocol {
    Protocol {
        segments: vec![
            Segment {
                kind: TrialKind::Unassisted,
                trials: 2 * SET,
            },
            Segment {
                kind: TrialKind::Test,
                trials: SET,
            },
        ],
    }
}

/// The statistics `coachgym calibrate` fits, with the PV paper's values: Table 1's mean improvements and
/// their SDs ("All data", m), and the share of the washout rebound gone after 10 set-3 trials. The paper only
/// says the rebound "rapidly decreased over 10 trials", no figure; the target is 0.5, the Done-when criterion
/// (half way back to the set-3 plateau within 10 trials). An earlier target of 0.9 made the fit trade Table 1
/// for a faster washout than the paper documents. The criterion is one-sided, so [`statistics`] reports the
/// share capped at 0.5: any washout at least half way back after 10 trials meets it and costs nothing.
pub const STATISTICS: [StatisticDef; 9] = [
    def("control_improvement_set2_m", PAPER_IMPROVEMENT[0]),
    def("control_improvement_set3_m", PAPER_IMPROVEMENT[1]),
    def("assisted_improvement_set2_m", PAPER_IMPROVEMENT[2]),
    def("assisted_improvement_set3_m", PAPER_IMPROVEMENT[3]),
    def("control_improvement_sd_set2_m", 0.032),
    def("control_improvement_sd_set3_m", 0.022),
    def("assisted_improvement_sd_set2_m", 0.072),
    def("assisted_improvement_sd_set3_m", 0.026),
    def("assisted_rebound_recovered_share_10", 0.5),
];

const fn def(name: &'static str, paper: f64) -> StatisticDef {
    StatisticDef {
        name,
        paper,
        scale: None,
    }
}

/// The share of the rebound gone after 10 trials of `set3`: `(e_1 - e_10) / (e_1 - level)`, with `e_10` the
/// mean of trials 9-11, the level the mean of trials 21-40; 1 when there is no rebound above the level.
pub fn rebound_recovered_share(set3: &[f64]) -> f64 {
    let level = finite_mean(set3[20..40.min(set3.len())].iter().copied());
    let first = set3[0];
    let tenth = finite_mean(set3[8..11].iter().copied());
    if first - level > 1e-9 {
        (first - tenth) / (first - level)
    } else {
        1.0
    }
}

/// [`STATISTICS`] of one run of the study's two groups (every learner's 312 trials), in that order.
pub fn statistics(control: &[SessionRecord], assisted: &[SessionRecord]) -> Vec<f64> {
    let (mc, ma) = (
        control.iter().map(set_means).collect::<Vec<_>>(),
        assisted.iter().map(set_means).collect::<Vec<_>>(),
    );
    let imp = |m: &[[f64; 3]], s: usize| m.iter().map(move |x| x[0] - x[s]).collect::<Vec<_>>();
    let mut out = Vec::with_capacity(STATISTICS.len());
    for m in [&mc, &ma] {
        out.extend([1, 2].map(|s| finite_mean(imp(m, s))));
    }
    for m in [&mc, &ma] {
        out.extend([1, 2].map(|s| finite_sd(imp(m, s))));
    }
    // Capped at the target: "at least half way back" (see STATISTICS).
    out.push(rebound_recovered_share(&curve(assisted)[2 * SET..]).min(STATISTICS[8].paper));
    out
}

/// Both groups' sessions: the control group is learners `0..learners` of `seed`, the assisted group (alpha
/// = 0.5 in set 2) learners `learners..2 learners`, drawn from `population` (default: the novice preset).
pub fn groups(
    pool: &rayon::ThreadPool,
    population: Option<&TaskPopulation>,
    learners: u64,
    seed: u64,
) -> Result<(Vec<SessionRecord>, Vec<SessionRecord>)> {
    let guidance = PolicySpec::Constant(Constant { alpha: 0.5, c: 1.0 });
    two_groups(
        pool,
        Task::BallReturn,
        population,
        (learners, seed),
        [
            (Some(control_protocol()), PolicySpec::NoAssist),
            (None, guidance),
        ],
    )
}

/// Runs the study: `learners` per group, master seed `seed`, on `threads` threads (0: all cores), learners
/// from `population` (default: the novice preset).
pub fn run(
    learners: u64,
    seed: u64,
    threads: usize,
    population: Option<&TaskPopulation>,
) -> Result<BallReturnStudy> {
    let (control, assisted) = groups(&pool(threads)?, population, learners, seed)?;

    let means = |g: &[SessionRecord]| g.iter().map(set_means).collect::<Vec<_>>();
    let (mc, ma) = (means(&control), means(&assisted));
    let improvement = |m: &[[f64; 3]]| Improvement {
        set2: finite_mean(m.iter().map(|s| s[0] - s[1])),
        set3: finite_mean(m.iter().map(|s| s[0] - s[2])),
    };
    let improvement_sd = |m: &[[f64; 3]]| Improvement {
        set2: finite_sd(m.iter().map(|s| s[0] - s[1])),
        set3: finite_sd(m.iter().map(|s| s[0] - s[2])),
    };
    let set_mean = |m: &[[f64; 3]]| std::array::from_fn(|s| finite_mean(m.iter().map(|x| x[s])));
    let (cc, ca) = (curve(&control), curve(&assisted));
    let fits = |c: &[f64]| -> Result<[Fit; 3]> {
        let f = |s: usize| fit_learning_curve(&c[s * SET..(s + 1) * SET]).map(Fit::from);
        Ok([f(0)?, f(1)?, f(2)?])
    };
    let (fc, fa) = (fits(&cc)?, fits(&ca)?);
    let f3 = fa[2];
    let eq1_fit_recovery_trials = if f3.a <= 1.1 * f3.c {
        0.0
    } else {
        ((f3.a - f3.c) / (0.1 * f3.c)).ln() / f3.b
    };
    let rebound_recovery_trials = rebound_recovery(&ca[2 * SET..]);
    let set2_level = set_mean(&ma)[1] * 1.1;
    let recovery_to_set2_level_trials = ca[2 * SET..].iter().position(|&e| e <= set2_level);

    // ANOVA: factor A group (0 control, 1 assisted), factor B set (0: set 2, 1: set 3); learners with a
    // missing set (all misses) are left out of both cells to keep the design balanced.
    let (kc, ka) = (complete(&mc), complete(&ma));
    let n = kc.len().min(ka.len());
    let (mut y, mut a, mut b) = (Vec::new(), Vec::new(), Vec::new());
    for (group, m) in [(0, &kc), (1, &ka)] {
        for s in &m[..n] {
            for (set, imp) in [(0, s[0] - s[1]), (1, s[0] - s[2])] {
                y.push(imp);
                a.push(group);
                b.push(set);
            }
        }
    }
    let t = two_way_anova(&y, &a, &b)?;
    let pairs = |m: &[[f64; 3]]| {
        m.iter()
            .map(|s| [s[0] - s[1], s[0] - s[2]])
            .collect::<Vec<_>>()
    };
    let six_subjects = six_subject_checks(seed, &pairs(&kc), &pairs(&ka))?;
    let miss = |g: &[SessionRecord]| {
        std::array::from_fn(|s| {
            finite_mean(g.iter().flat_map(|r| {
                r.trials[s * SET..(s + 1) * SET]
                    .iter()
                    .map(|t| f64::from(u8::from(!t.hit)))
            }))
        })
    };
    let [pc2, pc3, pa2, pa3] = PAPER_IMPROVEMENT;
    let [sc2, sc3, sa2, sa3] = PAPER_IMPROVEMENT_SD;
    let washout = Washout::of(&ca[SET..2 * SET], &ca[2 * SET..]);
    Ok(BallReturnStudy {
        seed,
        learners,
        improvement: ByGroup {
            control: improvement(&mc),
            assisted: improvement(&ma),
        },
        paper_improvement: ByGroup {
            control: Improvement {
                set2: pc2,
                set3: pc3,
            },
            assisted: Improvement {
                set2: pa2,
                set3: pa3,
            },
        },
        improvement_sd: ByGroup {
            control: improvement_sd(&mc),
            assisted: improvement_sd(&ma),
        },
        paper_improvement_sd: ByGroup {
            control: Improvement {
                set2: sc2,
                set3: sc3,
            },
            assisted: Improvement {
                set2: sa2,
                set3: sa3,
            },
        },
        washout,
        set_mean_error_m: ByGroup {
            control: set_mean(&mc),
            assisted: set_mean(&ma),
        },
        fit: ByGroup {
            control: fc,
            assisted: fa,
        },
        rebound_recovery_trials,
        eq1_fit_recovery_trials,
        recovery_to_set2_level_trials,
        miss_rate: ByGroup {
            control: miss(&control),
            assisted: miss(&assisted),
        },
        mean_error_by_trial: ByGroup {
            control: cc,
            assisted: ca,
        },
        anova: Anova {
            group: [t.a.f, t.a.p],
            set: [t.b.f, t.b.p],
            interaction: [t.ab.f, t.ab.p],
        },
        six_subjects,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rebound_recovery_counts_trials_to_the_post_rebound_level() {
        // A rebound of 0.1 m decaying by half each trial onto a 0.2 m level.
        let set3: Vec<f64> = (0..SET)
            .map(|k| 0.2 + 0.1 * 0.5f64.powi(k as i32))
            .collect();
        // Level ~0.2 (trials 21-40), threshold 0.22: the 3-trial mean starting at trial 3 (1-based) is
        // 0.2 + 0.1 * (1/4 + 1/8 + 1/16) / 3 = 0.2146, the first under it (trial 2's: 0.229).
        assert_eq!(rebound_recovery(&set3), 3);
        assert_eq!(
            rebound_recovery(&[0.2; SET]),
            1,
            "no rebound, recovered at once"
        );
        let never: Vec<f64> = (0..SET)
            .map(|k| if (20..40).contains(&k) { 0.1 } else { 1.0 })
            .collect();
        assert_eq!(
            rebound_recovery(&never),
            21,
            "recovers only when the level itself starts"
        );
    }

    #[test]
    fn washout_half_way_counts_trials_to_half_the_rebound() {
        let set2 = vec![0.1; SET];
        // A rebound of 0.1 m above a 0.2 m plateau, halving every 2 trials.
        let set3: Vec<f64> = (0..SET)
            .map(|k| 0.2 + 0.1 * 0.5f64.powf(k as f64 / 2.0))
            .collect();
        let w = Washout::of(&set2, &set3);
        assert!((w.first_trial_m - 0.3).abs() < 1e-12 && (w.end_of_set2_m - 0.1).abs() < 1e-12);
        // Half way is about 0.25 m; the 3-trial mean from trial k is 0.2 + 0.1 * 2^(-k/2) * 0.736: first
        // below it at k = 2 (0.237; k = 1: 0.252).
        assert_eq!(w.half_way_trials, 2);
        assert!(w.rebounds_and_recovers());
        let flat = Washout::of(&set2, &[0.2; SET]);
        assert!(
            !flat.rebounds_and_recovers(),
            "no rebound above the plateau"
        );
    }
}
