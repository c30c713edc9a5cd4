//! The coaching environment: a training session as a gym-style step/reset environment.
//!
//! One step is one trial simulated tick by tick; one episode is a training session (by default the seed
//! paper's protocol for the task) ending in unassisted test trials that measure retention. The action is the
//! coaching knobs `(alpha, c)`. The task environments implementing [`Env`] live beside this file, and
//! [`VectorEnv`], which steps many copies as one batch with gymnasium's vector semantics.

mod action;
mod any;
mod ball_return;
mod episode;
mod info_fields;
mod observation;
mod policy;
mod protocol;
mod reward;
mod scene;
mod state;
mod target_hitting;
mod trial_info;
mod vector;
mod vector_state;

pub use action::{Action, ActionScale, ActionSpace};
pub use any::{parse_name, AnyEnv, EnvOptions};
pub use ball_return::{BallReturnEnv, BallReturnEnvConfig};
pub use info_fields::InfoValue;
pub use observation::{
    Observation, ObservationBuilder, ObservationScales, OBS_DIM, OBS_DOC, OBS_NAMES,
    TARGET_HITTING_SKILL_REF,
};
pub use policy::{Context, Policy};
pub use protocol::{Protocol, Segment, TrialKind, MAX_TRIALS};
pub use reward::{
    probe_settle, Reward, RewardMode, RewardOptions, RewardTerms, DEFAULT_PROBE_SETTLE,
    MAX_PROBE_SETTLE,
};
pub use scene::{NextTrial, Scene, SceneSample, Stage, TrialScene, FLIGHT_SAMPLES, SCENE_SAMPLES};
pub use state::{STATE_FORMAT, STATE_VERSION};
pub use target_hitting::{TargetHittingEnv, TargetHittingEnvConfig};
pub use trial_info::{
    ball_return_info, target_hitting_info, velocity_peak_s, BallReturnTrial, TargetHittingTrial,
};
pub use vector::{Autoreset, Outcome, Slot, VectorConfig, VectorEnv};
pub use vector_state::VECTOR_STATE_FORMAT;

use crate::Result;
use serde::{Deserialize, Serialize};

/// The two tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Task {
    /// The VT paper's virtual-tennis target hitting on the 1-DOF manipulandum.
    TargetHitting,
    /// The PV paper's ball return with predictive-vision haptic guidance.
    BallReturn,
}

impl Task {
    /// The task's name as the CLI and files spell it.
    pub fn name(&self) -> &'static str {
        match self {
            Task::TargetHitting => "target-hitting",
            Task::BallReturn => "ball-return",
        }
    }

    /// The task's paper protocol, every environment's default: the VT paper's 55 trials for group I
    /// ([`Protocol::vra`]), the PV paper's 3 x 104 trials ([`Protocol::ball_return`]).
    pub fn paper_protocol(&self) -> Protocol {
        match self {
            Task::TargetHitting => Protocol::vra(),
            Task::BallReturn => Protocol::ball_return(),
        }
    }

    /// The task environment's docs, Markdown: what it models, its action, observation, reward, start, end,
    /// arguments, task-specific info and version history (the Rust module docs of the env and the docstring
    /// of Python's env class, with [`OBS_DOC`] and [`TrialInfo::FIELD_DOC`]).
    pub fn env_doc(&self) -> &'static str {
        match self {
            Task::TargetHitting => include_str!("doc/target_hitting.md"),
            Task::BallReturn => include_str!("doc/ball_return.md"),
        }
    }
}

/// What the coach learns about one trial: the same fields the rig logs per trial.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrialInfo {
    /// Index of the trial in the session, from 0.
    pub trial: usize,
    /// What kind of trial the protocol made it.
    pub kind: TrialKind,
    /// The assist ratio applied (0 on unassisted and test trials).
    pub alpha: f64,
    /// The time-scale constant applied (1 on unassisted and test trials).
    pub c: f64,
    /// Whether the trial had an outcome (the ball met the racket and reached the wall / its apex).
    pub hit: bool,
    /// The task error in metres (target hitting: `e_p`; ball return: apex-to-target distance); `None` for a
    /// trial with no outcome.
    pub error_m: Option<f64>,
    /// Score in `[0, 1]` (target hitting: points / 10; ball return: `1 - tanh(error / error_ref)`, 0 for a
    /// miss).
    pub score: f64,
    /// The task's two skill features at contact (target hitting: `(theta*, v*)` in rad and m/s; ball return:
    /// the apex `(x, y)` in m); NaN where the trial had no contact.
    pub skill: [f64; 2],
    /// Signed error of the skill features against their ideal (target hitting: `(theta* - Theta_d,
    /// v* - V_d)`; ball return: apex minus target), same units as `skill`; NaN without contact.
    pub skill_error: [f64; 2],
    /// Timing error of the learner's swing in seconds (target hitting: hand-velocity peak minus ball contact,
    /// virtual s; ball return: how late the swing reached its hit point against the ball's crossing); NaN
    /// without contact.
    pub timing_error_s: f64,
    /// Velocity-profile RMSE before contact against the reference (target hitting, VT Eq. 16), m/s; NaN for
    /// the ball return task.
    pub velocity_rmse_m_per_s: f64,
    /// Largest per-axis guidance force on the hand during the trial, N (ball return); NaN where the task's
    /// runner does not report it (target hitting's teaching PID).
    pub max_force_n: f64,
    /// 1 kHz control ticks the trial simulated (benchmarks count these). Default 0 when absent from a file.
    #[serde(default)]
    pub ticks: usize,
}

/// Why an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EndReason {
    /// The protocol's last trial was run.
    ProtocolComplete,
}

/// The result of one [`Env::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The observation after the trial.
    pub observation: Observation,
    /// The reward for the trial (see each environment's table): `terms.total`.
    pub reward: f64,
    /// The reward's components (Python's info keys `reward_*`).
    pub terms: RewardTerms,
    /// The session is over (the protocol ran out). Time limits belong to the registration, not here.
    pub terminated: bool,
    /// Always false from the environment itself; a wrapper's time limit sets it.
    pub truncated: bool,
    /// What happened in the trial.
    pub info: TrialInfo,
    /// Set when `terminated` is.
    pub end: Option<EndReason>,
}

impl Step {
    /// The info of the step by name: the trial's fields, then the reward's terms.
    pub fn fields(&self) -> impl Iterator<Item = (&'static str, InfoValue)> + '_ {
        self.info.fields().chain(self.terms.fields())
    }
}

/// A coaching environment.
pub trait Env {
    /// The bounds of the action this environment accepts.
    fn action_space(&self) -> ActionSpace;

    /// The session protocol (number and kinds of trials).
    fn protocol(&self) -> &Protocol;

    /// Starts a new session with learner `learner` of the population drawn with master seed `seed`; every
    /// random draw of the episode derives from `(seed, learner, trial)`. Returns the first observation.
    fn reset_learner(&mut self, seed: u64, learner: u64) -> Observation;

    /// Starts a new session with learner 0 of seed `seed`.
    fn reset(&mut self, seed: u64) -> Observation {
        self.reset_learner(seed, 0)
    }

    /// Runs one trial with the coach's `action`. On unassisted and test trials the action is validated but not
    /// applied (the protocol says no help). An invalid action, or a step after the episode ended, is an error
    /// and changes nothing.
    fn step(&mut self, action: Action) -> Result<Step>;
}
