//! `BallReturn-v0`: a PV-paper training session on a synthetic learner, one ball-return trial per step.
#![doc = include_str!("doc/ball_return.md")]

use super::episode::{started, validate_common, Episode};
use super::scene::{BallReturnRecorder, NextTrial, Scene, Stage};
use super::{ball_return_info, BallReturnTrial};
use super::{Action, ActionSpace, Env, Observation, Protocol, RewardOptions, Step};
use crate::ball_return::config::BallReturnConfig;
use crate::ball_return::scene::{condition, Condition};
use crate::ball_return::trial::{run_trial, TickTrace, TrialOutcome, TrialSetup};
use crate::learner::ball_return::{
    moved, population, reliance, sensed, BallReturnLearner, LearnerOperator, FEATURES,
};
use crate::learner::{Feedback, Plan, Population, Preset};
use crate::rng::Purpose;
use crate::Result;

/// Everything that defines a ball-return coaching environment.
#[derive(Debug, Clone, PartialEq)]
pub struct BallReturnEnvConfig {
    /// The task (scene, camera, devices...). Its `c` is overridden per trial by the action. Default: the PV paper.
    pub task: BallReturnConfig,
    /// The learners. Default: [`population`]`(Preset::Novice)`.
    pub population: Population<FEATURES>,
    /// The session. Default: [`Protocol::ball_return`].
    pub protocol: Protocol,
    /// Bounds of `c`. Default `[0.5, 1]` (the ball can be slowed, not sped up: [`BallReturnConfig`] takes
    /// `0.1 <= c <= 1`).
    pub space: ActionSpace,
    /// Error scale for observations and reward, m (> 0). Default 0.3 (about a novice's set-1 error).
    pub error_ref_m: f64,
    /// Error a miss counts as in the reward, m (> 0). Default 0.5.
    pub miss_error_m: f64,
    /// The reward's signal and assistance cost. Default: retention, no cost.
    pub reward: RewardOptions,
}

impl Default for BallReturnEnvConfig {
    fn default() -> Self {
        Self {
            task: BallReturnConfig::default(),
            population: population(Preset::Novice),
            protocol: Protocol::ball_return(),
            space: ActionSpace {
                c_min: 0.5,
                c_max: 1.0,
            },
            error_ref_m: 0.3,
            miss_error_m: 0.5,
            reward: RewardOptions::default(),
        }
    }
}

impl BallReturnEnvConfig {
    /// Checks every part, naming the first problem.
    pub fn validate(&self) -> Result<()> {
        self.task.validate()?;
        self.population.validate()?;
        validate_common(
            &self.protocol,
            &self.space,
            self.error_ref_m,
            self.miss_error_m,
            &self.reward,
        )
    }
}

/// The ball-return coaching environment.
#[derive(Debug, Clone)]
pub struct BallReturnEnv {
    config: BallReturnEnvConfig,
    episode: Option<Episode<FEATURES>>,
    /// The scene recorder, while recording (`record_scenes`).
    scenes: Option<Box<BallReturnRecorder>>,
}

impl BallReturnEnv {
    /// An environment with `config` (validated here).
    pub fn new(config: BallReturnEnvConfig) -> Result<Self> {
        config.validate()?;
        Ok(Self {
            config,
            episode: None,
            scenes: None,
        })
    }

    /// Starts (`true`, allocating the trace of the longest trial once) or stops recording each trial's scene
    /// for [`Self::scene`]. Default off.
    pub fn record_scenes(&mut self, on: bool) {
        let c = &self.config;
        self.scenes = on.then(|| Box::new(BallReturnRecorder::new(&c.task, c.space.c_min)));
    }

    /// What a frame shows now: the PV scene, the next trial's target and release point, the last trial's path
    /// (while recording).
    pub fn scene(&self) -> Scene {
        let task = &self.config.task;
        let protocol = &self.config.protocol;
        let next = self.episode.as_ref().and_then(|ep| {
            let cond = condition(&task.scene, ep.trial);
            protocol.kind(ep.trial).map(|kind| NextTrial {
                trial: ep.trial,
                kind,
                target_m: cond.target_m,
                release_m: cond.fall_m,
            })
        });
        let s = &task.scene;
        Scene {
            stage: Stage::BallReturn {
                targets_m: crate::ball_return::scene::targets_ccw(s),
                release_m: [0, 1].map(|i| crate::ball_return::scene::fall_point(s, i)),
                racket_start_m: s.racket_start_m,
                racket_half_width_m: task.contact.racket_half_width_m,
                force_peak_n: task.force.f_peak_n,
            },
            trials: protocol.len(),
            next,
            last: self.scenes.as_ref().and_then(|r| r.last),
        }
    }

    /// The configuration.
    pub fn config(&self) -> &BallReturnEnvConfig {
        &self.config
    }

    /// The learner of the current episode, if one was reset.
    pub fn learner(&self) -> Option<&BallReturnLearner> {
        self.episode.as_ref().map(|e| &e.learner)
    }

    /// The episode in progress, for saving (`state.rs`).
    pub(super) fn episode(&self) -> Option<&Episode<FEATURES>> {
        self.episode.as_ref()
    }

    /// The probe error of `learner`, m: the apex error of a noise-free unassisted trial at `c = 1` on the
    /// first trial's target and fall point, run on a copy (the learner learns nothing from it), after the
    /// copy has practised `probe_settle` such trials and learned from them (camera noise and learning from
    /// the `(seed, index, trial)` probe streams); `None` for a probe with no apex or a trial that fails (the
    /// reward counts either as a miss).
    fn probe(
        &self,
        learner: &BallReturnLearner,
        seed: u64,
        index: u64,
        trial: usize,
    ) -> Option<f64> {
        let mut task = self.config.task;
        task.c = 1.0;
        let cond = condition(&task.scene, 0);
        let mut camera = crate::rng::stream(seed, index, trial as u64, Purpose::Probe);
        let mut learning = crate::rng::stream(seed, index, trial as u64, Purpose::ProbeLearning);
        let mut copy = *learner;
        let mut last = None;
        for _ in 0..=self.config.reward.probe_settle {
            let plan = copy.noise_free_plan();
            let rngs = [&mut camera, &mut learning];
            last = Some(practise(&task, &cond, &mut copy, &plan, 0.0, rngs, &mut []).ok()?);
        }
        last?.error_m()
    }

    /// Replaces the episode in progress (a restored state, checked by `state.rs`).
    pub(super) fn set_episode(&mut self, episode: Option<Episode<FEATURES>>) {
        self.episode = episode;
        if let Some(r) = &mut self.scenes {
            r.last = None;
        }
    }
}

impl Env for BallReturnEnv {
    fn action_space(&self) -> ActionSpace {
        self.config.space
    }

    fn protocol(&self) -> &Protocol {
        &self.config.protocol
    }

    fn reset_learner(&mut self, seed: u64, learner: u64) -> Observation {
        let c = &self.config;
        let params = c.population.sample(seed, learner);
        let skill_ref = [c.error_ref_m; 2];
        let probe = c
            .reward
            .needs_probe()
            .then(|| self.probe(&crate::learner::Learner::new(params), seed, learner, 0))
            .flatten();
        let episode = Episode::new(
            seed,
            learner,
            params,
            &c.protocol,
            c.space,
            c.error_ref_m,
            skill_ref,
            c.miss_error_m,
            c.reward,
            probe,
        );
        self.episode = Some(episode);
        if let Some(r) = &mut self.scenes {
            r.last = None;
        }
        episode.observation()
    }

    fn step(&mut self, action: Action) -> Result<Step> {
        let action = self.config.space.check(action)?;
        let cfg = &self.config;
        let ep = started(&mut self.episode)?;
        let (kind, applied) = ep.next(&cfg.protocol, action)?;
        let mut task = cfg.task;
        task.c = applied.c;
        let cond = condition(&task.scene, ep.trial);
        let mut rng = ep.stream(Purpose::Trial);
        let mut camera = ep.stream(Purpose::Camera);
        let plan = ep.learner.plan(applied.c, &mut rng);
        let out = practise(
            &task,
            &cond,
            &mut ep.learner,
            &plan,
            applied.alpha,
            [&mut camera, &mut rng],
            self.scenes.as_mut().map_or(&mut [], |r| r.trace()),
        )?;

        let info = ball_return_info(
            &BallReturnTrial {
                trial: ep.trial,
                kind,
                applied,
                target_m: cond.target_m,
                apex_m: out.apex_m(),
                crossing_t_s: out.contact.map(|c| c.t_s),
                planned_t_2_s: out.final_plan.map(|p| p.t_2),
                max_force_n: out.max_force_n,
                ticks: out.ticks,
            },
            cfg.error_ref_m,
        );
        if let Some(r) = &mut self.scenes {
            r.finish(&task, cond.target_m, &out, &info);
        }
        let (learner, key, trial) = (ep.learner, ep.key(), ep.trial + 1);
        let probe = ep.needs_probe();
        let probe = probe
            .then(|| self.probe(&learner, key.0, key.1, trial))
            .flatten();
        let ep = started(&mut self.episode)?;
        Ok(ep.finish(&self.config.protocol, info, probe))
    }
}

/// One ball-return trial of `learner` with `plan` under `alpha` (at the task's `c`) on condition `cond`, and
/// what the learner learns from it: camera noise from `rngs[0]`, learning from `rngs[1]`; `trace` receives the
/// ticks. The one home of a trial's run-then-learn, for [`BallReturnEnv`]'s steps and its probe's practice.
fn practise(
    task: &BallReturnConfig,
    cond: &Condition,
    learner: &mut BallReturnLearner,
    plan: &Plan<FEATURES>,
    alpha: f64,
    rngs: [&mut crate::rng::Rng; 2],
    trace: &mut [TickTrace],
) -> Result<TrialOutcome> {
    let [camera, learning] = rngs;
    let mut operator = LearnerOperator::new(task, cond.target_m, plan, alpha, reliance(learner));
    let setup = TrialSetup {
        fall_x_m: cond.fall_m[0],
        target_m: cond.target_m,
        alpha,
    };
    let out = run_trial(task, &setup, &mut operator, camera, trace)?;
    let felt = sensed(&out, cond.target_m, &operator);
    let feedback = Feedback {
        sensed: felt,
        moved: moved(plan, &felt, alpha),
        error: out.error_m().unwrap_or(f64::NAN),
        c: task.c,
        own_share: operator.own_share(),
    };
    learner.learn_from(plan, &feedback, learning);
    Ok(out)
}
