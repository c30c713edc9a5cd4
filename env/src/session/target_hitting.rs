//! `TargetHitting-v0`: a VT-paper training session on a synthetic learner, one virtual-tennis trial per step.
#![doc = include_str!("doc/target_hitting.md")]

use super::episode::{started, validate_common, Episode};
use super::scene::{NextTrial, Scene, Stage, TargetHittingRecorder};
use super::{target_hitting_info, TargetHittingTrial, TARGET_HITTING_SKILL_REF};
use super::{Action, ActionSpace, Env, Observation, Protocol, RewardOptions, Step};
use crate::learner::target_hitting::{
    feedback, hand_plan, hand_share, learn, population, Desired, LearnerHand, TargetHittingLearner,
    FEATURES,
};
use crate::learner::{Learner, Plan, Population, Preset};
use crate::rng::Purpose;
use crate::target_hitting::config::{Skill, TaskConfig, TRAINING_TARGET};
use crate::target_hitting::manipulandum::PidGains;
use crate::target_hitting::trial::{Teaching, TrialResult, TrialRunner, TrialSettings};
use crate::target_hitting::MinJerkReference;
use crate::{positive, Result};

/// Everything that defines a target-hitting coaching environment.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetHittingEnvConfig {
    /// The task (section 2.4 and the calibration). Default: [`TaskConfig::default`].
    pub task: TaskConfig,
    /// The learners. Default: [`population`]`(Preset::Novice)`.
    pub population: Population<FEATURES>,
    /// The session. Default: [`Protocol::vra`].
    pub protocol: Protocol,
    /// The skill to teach. Default: the training experiment's (0.7 rad, 0.461 m/s).
    pub desired: Skill,
    /// Bounds of `c`. Default `[0.5, 1.5]` (the VT paper's Table 1 spans 0.66-1.22).
    pub space: ActionSpace,
    /// Teaching PID gains at `alpha = 1`. Default [`PidGains::default`].
    pub teaching_gains: PidGains,
    /// Error scale for observations and reward, m (> 0). Default 0.3 (the 6-point ring).
    pub error_ref_m: f64,
    /// Error a trial without a wall hit counts as in the reward, m (> 0). Default 1.0.
    pub miss_error_m: f64,
    /// The reward's signal and assistance cost. Default: retention, no cost.
    pub reward: RewardOptions,
}

impl Default for TargetHittingEnvConfig {
    fn default() -> Self {
        Self {
            task: TaskConfig::default(),
            population: population(Preset::Novice),
            protocol: Protocol::vra(),
            desired: TRAINING_TARGET,
            space: ActionSpace {
                c_min: 0.5,
                c_max: 1.5,
            },
            teaching_gains: PidGains::default(),
            error_ref_m: 0.3,
            miss_error_m: 1.0,
            reward: RewardOptions::default(),
        }
    }
}

impl TargetHittingEnvConfig {
    /// Checks every part, naming the first problem.
    pub fn validate(&self) -> Result<()> {
        self.task.validate()?;
        self.population.validate()?;
        self.teaching_gains.validate()?;
        validate_common(
            &self.protocol,
            &self.space,
            self.error_ref_m,
            self.miss_error_m,
            &self.reward,
        )?;
        crate::finite("desired.theta_rad", self.desired.theta_rad)?;
        positive("desired.v_m_per_s", self.desired.v_m_per_s).map(|_| ())
    }
}

/// The target-hitting coaching environment. Its buffers are allocated once, at construction.
#[derive(Debug, Clone)]
pub struct TargetHittingEnv {
    config: TargetHittingEnvConfig,
    /// The desired movement (contact and end times, onset).
    desired: Desired,
    /// The primitive reference's velocity every tick from 0 to `t_f` (for VT Eq. 16).
    primitive_v: Vec<f64>,
    velocity: Vec<f64>,
    episode: Option<Episode<FEATURES>>,
    /// The scene recorder, while recording (`record_scenes`).
    scenes: Option<Box<TargetHittingRecorder>>,
}

impl TargetHittingEnv {
    /// An environment with `config` (validated here).
    pub fn new(config: TargetHittingEnvConfig) -> Result<Self> {
        config.validate()?;
        let desired = Desired::new(&config.task, config.desired)?;
        let primitive = desired.primitive()?;
        let dt = config.task.dt_s;
        let mut primitive_v = vec![0.0; primitive.sample_count(dt)];
        primitive.fill_velocity(dt, &mut primitive_v);
        // The longest trial: at c_min, or at the probe's c = 1 if that is slower.
        let c_slowest = config.space.c_min.min(1.0);
        let longest = TrialSettings {
            c: c_slowest,
            duration_s: desired.t_f_s / c_slowest,
        };
        let samples = TrialRunner::new(&config.task, &longest)?.samples();
        Ok(Self {
            config,
            desired,
            primitive_v,
            velocity: vec![0.0; samples],
            episode: None,
            scenes: None,
        })
    }

    /// Starts or stops recording each trial's scene for [`Self::scene`]. Default off.
    pub fn record_scenes(&mut self, on: bool) {
        self.scenes = on.then(Box::default);
    }

    /// What a frame shows now: the VT court, the next trial, the last trial's path (while recording).
    pub fn scene(&self) -> Scene {
        let t = &self.config.task;
        let protocol = &self.config.protocol;
        let next = self.episode.as_ref().and_then(|ep| {
            protocol.kind(ep.trial).map(|kind| NextTrial {
                trial: ep.trial,
                kind,
                target_m: t.target_m,
                release_m: t.ball_start_m,
            })
        });
        let d = self.config.desired;
        Scene {
            stage: Stage::TargetHitting {
                pivot_m: t.pivot_m,
                racket_length_m: t.racket_length_m,
                target_m: t.target_m,
                ground_y_m: t.ground_y_m,
                ball_start_m: t.ball_start_m,
                ball_radius_m: t.r_b_m,
                theta_per_x: crate::target_hitting::THETA_PER_X,
                desired: [d.theta_rad, d.v_m_per_s],
            },
            trials: protocol.len(),
            next,
            last: self.scenes.as_ref().and_then(|r| r.last),
        }
    }

    /// The configuration.
    pub fn config(&self) -> &TargetHittingEnvConfig {
        &self.config
    }

    /// The learner of the current episode, if one was reset.
    pub fn learner(&self) -> Option<&TargetHittingLearner> {
        self.episode.as_ref().map(|e| &e.learner)
    }

    /// The desired movement: skill, contact and end times, onset (virtual s after hand onset).
    pub fn desired(&self) -> &Desired {
        &self.desired
    }

    /// The episode in progress, for saving (`state.rs`).
    pub(super) fn episode(&self) -> Option<&Episode<FEATURES>> {
        self.episode.as_ref()
    }

    /// The probe error of `learner`, m: e_p of a noise-free unassisted trial at `c = 1` run on a copy (the
    /// learner learns nothing from it), after the copy has practised `probe_settle` such trials and learned
    /// from them (learning draws from the `(seed, index, trial)` probe stream); `None` without a wall hit or for
    /// a trial that fails (the reward counts either as a miss).
    fn probe(
        &mut self,
        learner: &TargetHittingLearner,
        seed: u64,
        index: u64,
        trial: usize,
    ) -> Option<f64> {
        let mut learning = crate::rng::stream(seed, index, trial as u64, Purpose::ProbeLearning);
        let mut copy = *learner;
        let unassisted = Action { alpha: 0.0, c: 1.0 };
        let mut last = None;
        for _ in 0..=self.config.reward.probe_settle {
            let plan = copy.noise_free_plan();
            let (cfg, desired) = (&self.config, &self.desired);
            let (result, _, _) = practise(
                cfg,
                desired,
                &mut copy,
                &plan,
                unassisted,
                None,
                &mut learning,
                &mut self.velocity,
            )
            .ok()?;
            last = Some(result);
        }
        last?.outcome.e_p_m()
    }

    /// Replaces the episode in progress (a restored state, checked by `state.rs`).
    pub(super) fn set_episode(&mut self, episode: Option<Episode<FEATURES>>) {
        self.episode = episode;
        if let Some(r) = &mut self.scenes {
            r.last = None;
        }
    }
}

impl Env for TargetHittingEnv {
    fn action_space(&self) -> ActionSpace {
        self.config.space
    }

    fn protocol(&self) -> &Protocol {
        &self.config.protocol
    }

    fn reset_learner(&mut self, seed: u64, learner: u64) -> Observation {
        let params = self.config.population.sample(seed, learner);
        let probe = self
            .config
            .reward
            .needs_probe()
            .then(|| self.probe(&Learner::new(params), seed, learner, 0))
            .flatten();
        let c = &self.config;
        let episode = Episode::new(
            seed,
            learner,
            params,
            &c.protocol,
            c.space,
            c.error_ref_m,
            TARGET_HITTING_SKILL_REF,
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
        let (kind, Action { alpha, c }) = ep.next(&cfg.protocol, action)?;
        let d = cfg.desired;
        let mut rng = ep.stream(Purpose::Trial);
        let plan = ep.learner.plan(c, &mut rng);
        let teaching = teaching(cfg, &self.desired, alpha, c)?;
        let (result, at_contact, n) = practise(
            cfg,
            &self.desired,
            &mut ep.learner,
            &plan,
            Action { alpha, c },
            teaching.as_ref().map(|(reference, gains)| Teaching {
                reference,
                gains: *gains,
            }),
            &mut rng,
            &mut self.velocity,
        )?;
        let v = &self.velocity[..n];
        let dt = cfg.task.dt_s;
        let e_p = result.outcome.e_p_m();

        let info = target_hitting_info(&TargetHittingTrial {
            trial: ep.trial,
            kind,
            applied: Action { alpha, c },
            desired: d,
            contact: at_contact,
            contact_sample: result.contact_sample,
            e_p_m: e_p,
            points: result.outcome.points(),
            velocity: v,
            dt_s: dt,
            primitive_v: &self.primitive_v,
            max_force_n: f64::NAN,
            ticks: result.samples,
        });
        if let Some(r) = &mut self.scenes {
            let teaching = teaching
                .as_ref()
                .map(|(reference, gains)| (reference, *gains));
            r.finish(&cfg.task, c, teaching, v, &result, &info)?;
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

/// What the manipulandum teaches under `alpha` at time scale `c`: the reference taught at `c`
/// ([`Desired::taught`]) and the gains at that assist ratio; `None` without assistance.
fn teaching(
    cfg: &TargetHittingEnvConfig,
    desired: &Desired,
    alpha: f64,
    c: f64,
) -> Result<Option<(MinJerkReference, PidGains)>> {
    if alpha > 0.0 {
        Ok(Some((
            desired.taught(c)?,
            cfg.teaching_gains.at_assist(alpha),
        )))
    } else {
        Ok(None)
    }
}

/// One target-hitting trial of `learner` with `plan` under `action` (taught by `teaching`, [`teaching`]'s), and
/// what the learner learns from it (from `rng`); `velocity` receives the hand's velocity per sample. Returns
/// the trial, the hand's state at contact `[t_c, theta, v]` and the number of samples. The one home of a
/// trial's run-then-learn, for [`TargetHittingEnv`]'s steps and its probe's practice.
#[allow(clippy::too_many_arguments)]
fn practise(
    cfg: &TargetHittingEnvConfig,
    desired: &Desired,
    learner: &mut TargetHittingLearner,
    plan: &Plan<FEATURES>,
    action: Action,
    teaching: Option<Teaching<'_>>,
    rng: &mut crate::rng::Rng,
    velocity: &mut [f64],
) -> Result<(TrialResult, Option<[f64; 3]>, usize)> {
    let Action { alpha, c } = action;
    let runner = TrialRunner::new(
        &cfg.task,
        &TrialSettings {
            c,
            duration_s: desired.t_f_s / c,
        },
    )?;
    let mut hand = LearnerHand::new(
        &cfg.task,
        hand_plan(cfg.desired, desired.t_c_s, desired.t_f_s, plan, c)?,
        hand_share(learner, alpha),
    )?;
    let n = runner.samples();
    let result = runner.run(&mut hand, teaching, Some(&mut velocity[..n]))?;
    let at_contact = result
        .outcome
        .contact()
        .map(|k| [k.t_c_s, k.theta_rad, k.v_m_per_s]);
    let (sensed, moved) = feedback(
        &cfg.task,
        desired,
        plan,
        alpha,
        c,
        at_contact,
        &velocity[..n],
        cfg.task.dt_s,
    );
    let e = result.outcome.e_p_m().unwrap_or(f64::NAN);
    learn(learner, plan, &sensed, &moved, e, alpha, c, rng);
    Ok((result, at_contact, n))
}
