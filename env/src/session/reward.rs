//! The reward: a choice of signal (retention, or dense learning progress) plus an assistance cost.
//!
//! Each environment's docs (`doc/*.md`, the Reward row) define the terms for its task.

use super::{InfoValue, TrialInfo, TrialKind};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Weight of the newest unassisted trial in the running unassisted error.
const SMOOTHING: f64 = 0.2;

/// Which signal the reward pays (`doc/reward.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RewardMode {
    /// Improvement of the running unassisted error on unassisted and test trials, 0 on coached trials, plus
    /// the retention gain on the last trial (the env's v0 reward). The default.
    #[default]
    Retention,
    /// Dense: after every trial, the drop of the learner's probe error (a noise-free unassisted trial run on
    /// a copy of the learner after the copy has practised [`RewardOptions::probe_settle`] such trials), with
    /// the last trial closing on the measured retention.
    Progress,
}

impl RewardMode {
    /// The mode's name as Python and files spell it.
    pub fn name(&self) -> &'static str {
        match self {
            RewardMode::Retention => "retention",
            RewardMode::Progress => "progress",
        }
    }
}

/// Most practice trials a probe may run first ([`RewardOptions::probe_settle`]).
pub const MAX_PROBE_SETTLE: u32 = 100;

/// Default [`RewardOptions::probe_settle`]: 10 trials, the PV paper's "rapidly decreased over 10 trials" for
/// the rebound after guidance stops.
pub const DEFAULT_PROBE_SETTLE: u32 = 10;

fn default_probe_settle() -> u32 {
    DEFAULT_PROBE_SETTLE
}

/// [`RewardOptions`] as a saved episode holds them: an episode saved before `probe_settle` existed ran the
/// former probe, so there an absent `probe_settle` is 0.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SavedOptions {
    #[serde(default)]
    mode: RewardMode,
    #[serde(default)]
    assist_cost: f64,
    #[serde(default)]
    probe_settle: u32,
}

fn saved_options<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<RewardOptions, D::Error> {
    let s = SavedOptions::deserialize(d)?;
    Ok(RewardOptions {
        mode: s.mode,
        assist_cost: s.assist_cost,
        probe_settle: s.probe_settle,
    })
}

/// Checks a number of probe practice trials ([`RewardOptions::probe_settle`]): a whole number in
/// `[0, MAX_PROBE_SETTLE]`.
pub fn probe_settle(trials: i64) -> Result<u32> {
    u32::try_from(trials)
        .ok()
        .filter(|&t| t <= MAX_PROBE_SETTLE)
        .ok_or_else(|| Error::Invalid {
            name: "probe_settle",
            reason: format!(
                "must be a whole number of trials in [0, {MAX_PROBE_SETTLE}], got {trials}"
            ),
        })
}

/// The reward's settings: its signal and the cost of help.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RewardOptions {
    /// The signal. Default [`RewardMode::Retention`].
    #[serde(default)]
    pub mode: RewardMode,
    /// Cost per unit of `alpha` on each coached trial (reward units, >= 0): the reward adds
    /// `-assist_cost * alpha`. Default 0.
    #[serde(default)]
    pub assist_cost: f64,
    /// Progress mode: unassisted practice trials (noise-free plans, `c = 1`, on the probe's condition) that
    /// the copy of the learner runs and learns from before its probe trial, in `[0, 100]`. What help changes
    /// only while it is given (a slacking learner's effort, the fast process) then settles as it would once
    /// help stops, so the probe measures what the learner keeps; with 0 the probe is the learner as it is,
    /// and a slacking learner's probe worsens during help and recovers only at the test trials. The episode's
    /// sum is `(P_0 - retention) / error_ref` either way. Costs `probe_settle + 1` extra trials per step.
    /// Default [`DEFAULT_PROBE_SETTLE`] (but 0 where a saved episode lacks it: see [`Reward`]).
    #[serde(default = "default_probe_settle")]
    pub probe_settle: u32,
}

impl Default for RewardOptions {
    fn default() -> Self {
        Self {
            mode: RewardMode::default(),
            assist_cost: 0.0,
            probe_settle: DEFAULT_PROBE_SETTLE,
        }
    }
}

impl RewardOptions {
    /// Checks `assist_cost` (finite, >= 0) and `probe_settle` (at most [`MAX_PROBE_SETTLE`]).
    pub fn validate(&self) -> Result<()> {
        if !(self.assist_cost.is_finite() && self.assist_cost >= 0.0) {
            return Err(Error::Invalid {
                name: "assist_cost",
                reason: format!("must be finite and >= 0, got {}", self.assist_cost),
            });
        }
        probe_settle(i64::from(self.probe_settle))?;
        Ok(())
    }

    /// Whether an episode with these options pays what one with `other` pays: the same mode and cost, and
    /// the same `probe_settle` where the mode probes (a restored episode must continue as it was saved).
    pub fn pays_as(&self, other: &Self) -> bool {
        self.mode == other.mode
            && self.assist_cost == other.assist_cost
            && (!self.needs_probe() || self.probe_settle == other.probe_settle)
    }

    /// Whether the environment must run a probe trial after each trial (and at reset).
    pub fn needs_probe(&self) -> bool {
        self.mode == RewardMode::Progress
    }
}

/// One trial's reward and its components (each recorded in Python's `info`). Equality is bitwise, so
/// identical runs compare equal although absent terms are NaN.
#[derive(Debug, Clone, Copy, Default)]
pub struct RewardTerms {
    /// The reward paid: the mode's term plus `assist`.
    pub total: f64,
    /// The retention term (computed in every mode).
    pub retention: f64,
    /// The progress term; NaN unless the mode is progress.
    pub progress: f64,
    /// The assistance cost, `-assist_cost * alpha` (<= 0; 0 off coached trials).
    pub assist: f64,
    /// The learner's probe error after the trial, m; NaN unless the mode is progress.
    pub probe_error_m: f64,
}

impl RewardTerms {
    /// The info keys of the terms, in [`RewardTerms::fields`] order (documented after the trial's keys in
    /// [`TrialInfo::FIELD_DOC`]).
    pub const FIELD_NAMES: [&'static str; 5] = [
        "reward",
        "reward_retention",
        "reward_progress",
        "reward_assist",
        "probe_error_m",
    ];

    /// The defined terms by name (NaN terms left out).
    pub fn fields(&self) -> impl Iterator<Item = (&'static str, InfoValue)> {
        let values = [
            self.total,
            self.retention,
            self.progress,
            self.assist,
            self.probe_error_m,
        ];
        Self::FIELD_NAMES
            .into_iter()
            .zip(values)
            .filter(|(_, v)| v.is_finite())
            .map(|(k, v)| (k, InfoValue::Float(v)))
    }
}

impl PartialEq for RewardTerms {
    fn eq(&self, other: &Self) -> bool {
        let bits = |t: &Self| {
            [t.total, t.retention, t.progress, t.assist, t.probe_error_m].map(f64::to_bits)
        };
        bits(self) == bits(other)
    }
}

/// Tracks a session's errors and pays each trial's reward.
///
/// A trial without an outcome counts as `miss_error` (m), in every term.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Reward {
    error_ref: f64,
    miss_error: f64,
    running: Option<f64>,
    baseline: (f64, usize, bool),
    test: (f64, usize),
    /// The settings (absent in states saved before the option existed: the default; within them, an absent
    /// `probe_settle` is 0, the probe such a state ran).
    #[serde(default, deserialize_with = "saved_options")]
    options: RewardOptions,
    /// The last probe error, m (progress mode).
    #[serde(default)]
    probe: Option<f64>,
}

impl Reward {
    /// A fresh tracker with error scale `error_ref` and miss error `miss_error`, both m; `probe` is the
    /// learner's probe error at the start (m; needed by the progress mode, else ignored).
    pub fn new(
        error_ref: f64,
        miss_error: f64,
        options: RewardOptions,
        probe: Option<f64>,
    ) -> Self {
        Self {
            error_ref,
            miss_error,
            running: None,
            baseline: (0.0, 0, true),
            test: (0.0, 0),
            options,
            probe: options
                .needs_probe()
                .then(|| probe.unwrap_or(miss_error).min(miss_error)),
        }
    }

    /// The settings.
    pub fn options(&self) -> RewardOptions {
        self.options
    }

    /// The reward for one finished trial; `last` marks the session's last trial, `probe` the learner's probe
    /// error after it (m; `None` for a probe without an outcome, or when the mode needs none).
    pub fn trial(&mut self, info: &TrialInfo, last: bool, probe: Option<f64>) -> RewardTerms {
        let e = info.error_m.unwrap_or(self.miss_error);
        let mut r = 0.0;
        match info.kind {
            TrialKind::Coached => self.baseline.2 = false,
            TrialKind::Unassisted | TrialKind::Test => {
                if self.baseline.2 && info.kind == TrialKind::Unassisted {
                    self.baseline.0 += e;
                    self.baseline.1 += 1;
                } else {
                    self.baseline.2 = false;
                }
                if info.kind == TrialKind::Test {
                    self.test.0 += e;
                    self.test.1 += 1;
                }
                let before = self.running.unwrap_or(e);
                let after = before + SMOOTHING * (e - before);
                self.running = Some(after);
                r += (before - after) / self.error_ref;
            }
        }
        let retention = (self.test.1 > 0).then(|| self.test.0 / self.test.1 as f64);
        if let (true, true, Some(retention)) = (last, self.baseline.1 > 0, retention) {
            let baseline = self.baseline.0 / self.baseline.1 as f64;
            r += (baseline - retention) / self.error_ref;
        }
        let (progress, probe_error_m) = match self.options.mode {
            RewardMode::Retention => (f64::NAN, f64::NAN),
            RewardMode::Progress => {
                let after = probe.unwrap_or(self.miss_error).min(self.miss_error);
                let before = self.probe.unwrap_or(after);
                self.probe = Some(after);
                // The last trial closes on the measured retention, so the episode's sum telescopes to
                // (first probe - retention) / error_ref.
                let end = if last {
                    retention.unwrap_or(after)
                } else {
                    after
                };
                ((before - end) / self.error_ref, after)
            }
        };
        let assist = if info.kind == TrialKind::Coached {
            -self.options.assist_cost * info.alpha
        } else {
            0.0
        };
        let signal = match self.options.mode {
            RewardMode::Retention => r,
            RewardMode::Progress => progress,
        };
        RewardTerms {
            total: signal + assist,
            retention: r,
            progress,
            assist,
            probe_error_m,
        }
    }
}

#[cfg(test)]
#[path = "reward_tests.rs"]
mod tests;
