//! What both coaching environments share: checking the common settings, and the episode's bookkeeping
//! (which trial is next, what action applies, reward and observation after it).

use super::{
    Action, ActionSpace, EndReason, Observation, ObservationBuilder, Protocol, Reward,
    RewardOptions, Step,
};
use super::{TrialInfo, TrialKind};
use crate::learner::{Learner, LearnerParams};
use crate::rng::{stream, Purpose, Rng};
use crate::{positive, Error, Result};

/// Checks the settings every environment has: protocol, `c` range, error scale, miss error, reward.
pub(super) fn validate_common(
    protocol: &Protocol,
    space: &ActionSpace,
    error_ref_m: f64,
    miss_error_m: f64,
    reward: &RewardOptions,
) -> Result<()> {
    protocol.validate()?;
    reward.validate()?;
    positive("c_min", space.c_min)?;
    if !(space.c_max >= space.c_min && space.c_max.is_finite()) {
        let reason = format!("must be finite and >= c_min = {}", space.c_min);
        return Err(Error::Invalid {
            name: "c_max",
            reason,
        });
    }
    positive("error_ref_m", error_ref_m)?;
    positive("miss_error_m", miss_error_m).map(|_| ())
}

/// One session in progress with a learner of `N` features (serialisable: see `state.rs`).
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub(super) struct Episode<const N: usize> {
    seed: u64,
    learner_index: u64,
    /// The learner.
    pub learner: Learner<N>,
    /// Index of the next trial.
    pub trial: usize,
    observation: ObservationBuilder,
    reward: Reward,
}

impl<const N: usize> Episode<N> {
    /// A fresh session of `protocol` with learner `params`, keyed `(seed, learner_index)`; `probe` is the
    /// fresh learner's probe error (m) when the reward needs it.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        seed: u64,
        learner_index: u64,
        params: LearnerParams<N>,
        protocol: &Protocol,
        space: ActionSpace,
        error_ref_m: f64,
        skill_ref: [f64; 2],
        miss_error_m: f64,
        reward: RewardOptions,
        probe: Option<f64>,
    ) -> Self {
        Self {
            seed,
            learner_index,
            learner: Learner::new(params),
            trial: 0,
            observation: ObservationBuilder::new(
                protocol,
                error_ref_m,
                skill_ref,
                space.c_min,
                space.c_max,
            ),
            reward: Reward::new(error_ref_m, miss_error_m, reward, probe),
        }
    }

    /// Whether `saved` can continue in the environment that made this fresh episode: the same learner
    /// `(seed, learner)` with the same parameters (so the same population and configuration) and reward
    /// options, with at most `protocol_len` trials done.
    pub fn accepts(&self, saved: &Self, protocol_len: usize) -> bool {
        (self.seed, self.learner_index) == (saved.seed, saved.learner_index)
            && self.learner.params == saved.learner.params
            && self.reward.options().pays_as(&saved.reward.options())
            && saved.trial <= protocol_len
    }

    /// The learner `(seed, learner)` this episode runs.
    pub fn key(&self) -> (u64, u64) {
        (self.seed, self.learner_index)
    }

    /// The observation now.
    pub fn observation(&self) -> Observation {
        self.observation.observation()
    }

    /// The next trial's kind and the action that applies to it (the coach's on coached trials, none
    /// otherwise); an error once the protocol has run out.
    pub fn next(&self, protocol: &Protocol, action: Action) -> Result<(TrialKind, Action)> {
        let kind = protocol.kind(self.trial).ok_or_else(|| Error::Invalid {
            name: "step",
            reason: format!(
                "the episode ended after {} trials; call reset",
                protocol.len()
            ),
        })?;
        Ok((
            kind,
            if kind == TrialKind::Coached {
                action
            } else {
                Action::UNASSISTED
            },
        ))
    }

    /// The random stream of the next trial for `purpose`.
    pub fn stream(&self, purpose: Purpose) -> Rng {
        stream(self.seed, self.learner_index, self.trial as u64, purpose)
    }

    /// Whether the reward needs the learner's probe error after each trial.
    pub fn needs_probe(&self) -> bool {
        self.reward.options().needs_probe()
    }

    /// Closes the trial `info` describes: reward (with the learner's `probe` error after it, m, when the
    /// reward needs it), observation, end of episode.
    pub fn finish(&mut self, protocol: &Protocol, info: TrialInfo, probe: Option<f64>) -> Step {
        self.trial += 1;
        let terminated = self.trial == protocol.len();
        let terms = self.reward.trial(&info, terminated, probe);
        self.observation.record(protocol, &info);
        Step {
            observation: self.observation.observation(),
            reward: terms.total,
            terms,
            terminated,
            truncated: false,
            info,
            end: terminated.then_some(EndReason::ProtocolComplete),
        }
    }
}

/// The episode, or the error of stepping before reset.
pub(super) fn started<const N: usize>(episode: &mut Option<Episode<N>>) -> Result<&mut Episode<N>> {
    episode.as_mut().ok_or_else(|| Error::Invalid {
        name: "step",
        reason: "call reset before step".into(),
    })
}
