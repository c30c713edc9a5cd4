//! Synthetic learners: small state-space models of a person practising a task, drawn from a seeded population.
//!
//! The core here is task-agnostic: a learner is `N` task features (timing, racket angle, hand velocity, ...),
//! each with a fast, a slow and a use-dependent process (Smith et al. 2006; Diedrichsen et al. 2010), plus one
//! effort state for slacking (Emken et al. 2007). Each task supplies an adapter that turns the learner's plan
//! into a hand command for the tick-level simulation and turns what the trial sensed back into feature errors;
//! see `target_hitting` and `ball_return` beside this file.
//!
//! One trial, for every feature `k`:
//! 1. plan `d_k = b_k - (x_f + x_s + x_u)` (deviation from the ideal), executed `m_k = d_k + eps_k`,
//!    `eps_k ~ N(0, sigma_k(c)^2)` (execution noise, smaller in a slowed task);
//! 2. the trial runs at tick level; the adapter reports the sensed error `y_k` (what the learner saw of the
//!    outcome, smaller when the robot helped) and the executed deviation `r_k` (where the hand actually went,
//!    closer to the ideal when the robot moved it);
//! 3. saturating error signal `g_k = e_s tanh(y_k / e_s)` (Herzfeld et al. 2014);
//! 4. `x_f <- A_f x_f + B_f g`, `x_s <- A_s x_s + G(c) B_s g + eta N(0, 1)`,
//!    `x_u <- A_u x_u + G(c) B_u (m_k - r_k)` (the plan drifts toward the movement made), where `G(c)` is the
//!    transfer of what is learned at time scale `c` to the real task;
//! 5. effort `u <- clamp(f u + gain |y| / e_ref, u_min, 1)` (slacking when errors are small).
//!
//! Mechanisms by which help can help, or harm, each in its own file (all off in `Mechanisms::default()`):
//! `relevance` (errors far outside what the learner expects teach little), `reward` (a success reinforces
//! the movement made, into a well-retained process `x_r`), `guidance` (effort gates what being moved
//! teaches, optionally more for a learner far off (novelty), and a slacking learner expresses less of what it
//! has learned), `rate_decay` (the error-learning
//! rates fall with practice, per feature; off in every default population), `discovery` (an explicit
//! strategy corrects part of the deviation at once, at a different trial for each learner; off in every
//! default population), `fluctuation` (execution noise waxes and wanes over tens of trials; off in every
//! default population).

pub mod ball_return;
mod discovery;
mod effort;
mod feature;
mod fluctuation;
mod guidance;
mod population;
mod rate_decay;
mod relevance;
mod reward;
pub mod target_hitting;
mod task_population;
mod transfer;

pub use effort::EffortParams;
pub use feature::{Drive, FeatureParams, FeatureState};
pub use fluctuation::FluctuationParams;
pub use guidance::GuidanceParams;
pub use population::{Population, Preset, Spread};
pub use rate_decay::RateDecay;
pub use relevance::relevance;
pub use reward::{reinforcement, RewardParams};
pub use task_population::TaskPopulation;
pub use transfer::transfer;

use crate::rng::Rng;
use crate::{in_range, Result};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// The learner-level settings of the mechanisms by which help helps or harms. Default: all off.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mechanisms {
    /// What counts as a success for reward-based learning.
    #[serde(default)]
    pub reward: RewardParams,
    /// How effort (and, optionally, novelty) gates guidance's information and the learner's own correction.
    #[serde(default)]
    pub guidance: GuidanceParams,
    /// Slow fluctuations of execution noise (off by default; left out of files while at its default).
    #[serde(default, skip_serializing_if = "FluctuationParams::is_default")]
    pub fluctuation: FluctuationParams,
}

impl Mechanisms {
    /// Checks every field, naming the first that is out of range.
    pub fn validate(&self) -> Result<()> {
        self.reward.validate()?;
        self.guidance.validate()?;
        self.fluctuation.validate()
    }
}

/// What a learner takes from one finished trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feedback<const N: usize> {
    /// The error it perceived per feature (same sign as the deviation; NaN: not sensed).
    pub sensed: [f64; N],
    /// The deviation its hand actually executed per feature (guidance included).
    pub moved: [f64; N],
    /// The scalar task error it was told (task units; NaN: none), for effort and success.
    pub error: f64,
    /// The trial's time scale `c` (> 0).
    pub c: f64,
    /// The share of the movement that was the learner's own, in `[0, 1]` (1 unassisted): its credit for a
    /// success.
    pub own_share: f64,
}

/// Everything that defines one learner with `N` task features.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearnerParams<const N: usize> {
    /// Per-feature parameters.
    #[serde(with = "serde_big_array::BigArray")]
    pub features: [FeatureParams; N],
    /// Slacking.
    pub effort: EffortParams,
    /// Width `w` of the time-scale transfer `G(c) = exp(-(ln c)^2 / (2 w^2))`, in `[0.05, 10]`. Default 0.6
    /// (a width of 0.4-1 is the plausible range): learning at `c = 0.66` transfers about 76% to `c = 1`.
    pub transfer_width: f64,
    /// Guidance acceptance `lambda` in `[0, 1]`: the fraction of the correction the robot asks for that the
    /// person goes along with, beyond what the force itself pushes (people read haptic guidance as information
    /// and yield to it; Marchal-Crespo & Reinkensmeyer 2009). Default 0.8. Each task says how it applies it.
    pub guidance_acceptance: f64,
    /// Exponent `p` of the time-scale effect on execution noise, `sigma(c) = sigma c^p`, in `[0, 3]`.
    /// Default 1: signal-dependent noise grows with the motor command (Harris & Wolpert 1998), and the
    /// command's speed scales with `c`.
    pub noise_speed_exponent: f64,
    /// Relevance, reward and guidance settings. Default: all off.
    #[serde(default)]
    pub mechanisms: Mechanisms,
}

impl<const N: usize> LearnerParams<N> {
    /// Checks every field, naming the first that is out of range.
    pub fn validate(&self) -> Result<()> {
        for f in &self.features {
            f.validate()?;
        }
        self.effort.validate()?;
        in_range("transfer_width", self.transfer_width, 0.05, 10.0)?;
        in_range("guidance_acceptance", self.guidance_acceptance, 0.0, 1.0)?;
        in_range("noise_speed_exponent", self.noise_speed_exponent, 0.0, 3.0)?;
        self.mechanisms.validate()
    }
}

/// A learner: parameters and state. `Copy`, fixed-size: stepping it allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Learner<const N: usize> {
    /// The learner's parameters (fixed for its life).
    pub params: LearnerParams<N>,
    /// Per-feature process states.
    #[serde(with = "serde_big_array::BigArray")]
    pub state: [FeatureState; N],
    /// Effort in `[floor, 1]`; starts at 1.
    pub effort: f64,
    /// Log factor of the execution noise ([`FluctuationParams`]); starts at its `start`, unused while it is
    /// off (left out of saved states while 0).
    #[serde(default, skip_serializing_if = "feature::is_zero")]
    pub noise_log_factor: f64,
}

/// What one trial's plan is: the deviation the learner means to execute and what it will actually execute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan<const N: usize> {
    /// Planned deviation from the ideal per feature, `d = b - z` (task units).
    pub planned: [f64; N],
    /// Executed deviation per feature, `m = d + eps` (task units): what the hand is commanded to do.
    pub executed: [f64; N],
    /// Effort for this trial, in `[floor, 1]`.
    pub effort: f64,
}

impl<const N: usize> Learner<N> {
    /// A fresh learner (no learning yet, full effort).
    pub fn new(params: LearnerParams<N>) -> Self {
        Self {
            params,
            state: [FeatureState::default(); N],
            effort: 1.0,
            noise_log_factor: params.mechanisms.fluctuation.start,
        }
    }

    /// Current planned deviation from the ideal per feature, `d = b - e z`, without noise, where `e` is the
    /// share of what it learned that the learner expresses at its effort (1 unless it slacks; see
    /// [`GuidanceParams::expressed`]).
    pub fn deviation(&self) -> [f64; N] {
        let e = self.params.mechanisms.guidance.expressed(self.effort);
        std::array::from_fn(|k| self.params.features[k].bias - e * self.state[k].total())
    }

    /// The plan without noise at the current effort: planned and executed both [`Learner::deviation`] (what
    /// the progress reward's probe runs).
    pub fn noise_free_plan(&self) -> Plan<N> {
        let d = self.deviation();
        Plan {
            planned: d,
            executed: d,
            effort: self.effort,
        }
    }

    /// The factor on execution noise from [`FluctuationParams`] (1 while it is off).
    fn noise_factor(&self) -> f64 {
        let f = &self.params.mechanisms.fluctuation;
        if f.on() {
            f.factor(self.noise_log_factor)
        } else {
            1.0
        }
    }

    /// Draws this trial's plan at time scale `c` (> 0), from the trial's random stream.
    pub fn plan(&self, c: f64, rng: &mut Rng) -> Plan<N> {
        let planned = self.deviation();
        let speed = c.powf(self.params.noise_speed_exponent) * self.noise_factor();
        let executed = std::array::from_fn(|k| {
            let z: f64 = StandardNormal.sample(rng);
            planned[k] + z * self.params.features[k].sigma_exec * speed
        });
        Plan {
            planned,
            executed,
            effort: self.effort,
        }
    }

    /// Learns from one trial: `sensed` is the error the learner perceived per feature (same sign as the
    /// deviation), `moved` the deviation its hand actually executed, `error` the scalar task error it was told
    /// (for effort), `c` the trial's time scale. The learner takes the whole movement as its own
    /// ([`Learner::learn_from`] with `own_share` 1).
    pub fn learn(
        &mut self,
        plan: &Plan<N>,
        sensed: &[f64; N],
        moved: &[f64; N],
        error: f64,
        c: f64,
        rng: &mut Rng,
    ) {
        let fb = Feedback {
            sensed: *sensed,
            moved: *moved,
            error,
            c,
            own_share: 1.0,
        };
        self.learn_from(plan, &fb, rng);
    }

    /// Learns from one trial's feedback: error-based (weighted by relevance), use-dependent toward the
    /// movement made (weighted by participation and novelty) and, on a success, reward-based (weighted by
    /// the learner's own share); then effort follows the error. Draws the slow process's state noise from
    /// `rng`.
    pub fn learn_from(&mut self, plan: &Plan<N>, fb: &Feedback<N>, rng: &mut Rng) {
        let m = &self.params.mechanisms;
        let g_c = transfer(fb.c, self.params.transfer_width);
        let success = m.reward.success(fb.error);
        let take = m.guidance.participation(self.effort);
        let credit = fb.own_share.clamp(0.0, 1.0);
        for k in 0..N {
            let p = &self.params.features[k];
            let eta: f64 = StandardNormal.sample(rng);
            let drive = Drive {
                sensed: fb.sensed[k],
                pulled: take
                    * m.guidance.novelty_factor(plan.planned[k], p.relevance_sd)
                    * (plan.executed[k] - fb.moved[k]),
                reinforced: reinforcement(success, plan.planned[k], fb.moved[k], credit),
            };
            self.state[k].update(p, &drive, g_c, eta);
            if p.discovery > 0.0 && fb.sensed[k].is_finite() {
                let u: f64 = rand::Rng::random(rng);
                discovery::discover(&mut self.state[k], p, credit, u);
            }
        }
        self.effort = self.params.effort.next(self.effort, fb.error);
        if m.fluctuation.on() {
            let xi: f64 = StandardNormal.sample(rng);
            self.noise_log_factor = m.fluctuation.next(self.noise_log_factor, xi);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{stream, Purpose};

    fn params() -> LearnerParams<1> {
        LearnerParams {
            features: [FeatureParams {
                bias: 0.3,
                sigma_exec: 0.0,
                eta: 0.0,
                ..FeatureParams::default()
            }],
            effort: EffortParams {
                error_ref: 0.3,
                ..EffortParams::default()
            },
            transfer_width: 0.6,
            guidance_acceptance: 0.8,
            noise_speed_exponent: 1.0,
            mechanisms: Mechanisms::default(),
        }
    }

    /// Regression guard for the default populations: with fluctuation off, a trial's plan and update draw
    /// exactly what they drew before it existed (one normal for the plan and one for the update, per
    /// feature); with it on, the update draws one more and the noise factor moves.
    #[test]
    fn fluctuation_off_draws_nothing_and_on_moves_the_noise_factor() {
        let run = |p: LearnerParams<1>| {
            let mut l = Learner::new(p);
            let mut rng = stream(3, 0, 0, Purpose::Trial);
            let plan = l.plan(1.0, &mut rng);
            l.learn(&plan, &plan.executed, &plan.executed, 0.1, 1.0, &mut rng);
            (l, rand::Rng::random::<u64>(&mut rng))
        };
        let mut reference = stream(3, 0, 0, Purpose::Trial);
        for _ in 0..2 {
            let _: f64 = StandardNormal.sample(&mut reference);
        }
        let (off, next) = run(params());
        assert_eq!(next, rand::Rng::random::<u64>(&mut reference));
        assert_eq!(off.noise_log_factor, 0.0);
        let mut on = params();
        on.features[0].sigma_exec = 0.05;
        on.mechanisms.fluctuation = FluctuationParams {
            sd: 0.5,
            trials: 30.0,
            start: 0.2,
        };
        assert_eq!(
            Learner::new(on).noise_log_factor,
            0.2,
            "starts at its start"
        );
        let (l, next_on) = run(on);
        assert_ne!(next_on, next);
        assert!(l.noise_log_factor != 0.2);
    }

    /// Practice without help: the error the learner senses is what it executed, and it learns it away.
    #[test]
    fn unassisted_practice_reduces_the_deviation() {
        let mut l = Learner::new(params());
        let mut rng = stream(1, 0, 0, Purpose::Trial);
        for _ in 0..200 {
            let plan = l.plan(1.0, &mut rng);
            let m = plan.executed;
            l.learn(&plan, &m, &m, m[0], 1.0, &mut rng);
        }
        let d = l.deviation()[0];
        assert!(d > 0.0 && d < 0.6 * 0.3, "deviation after 200 trials {d}");
        assert_eq!(l.state[0].x_u, 0.0, "no robot, no use-dependent drift");
    }

    /// Guidance: the robot halves the executed error. The learner senses less, slacks, and its plan drifts
    /// toward the movement it was moved through.
    #[test]
    fn guidance_reduces_sensed_error_effort_and_drives_use_dependent_learning() {
        let mut free = Learner::new(params());
        let mut guided = Learner::new(params());
        let mut rng = stream(1, 0, 0, Purpose::Trial);
        for _ in 0..100 {
            let p = free.plan(1.0, &mut rng);
            free.learn(&p, &p.executed, &p.executed, p.executed[0], 1.0, &mut rng);
            let p = guided.plan(1.0, &mut rng);
            let moved = [0.5 * p.executed[0]];
            guided.learn(&p, &moved, &moved, moved[0], 1.0, &mut rng);
        }
        assert!(guided.state[0].x_u > 0.0);
        assert!(
            guided.state[0].x_s < free.state[0].x_s,
            "less error signal, less slow learning"
        );
        assert!(
            guided.effort < free.effort,
            "slacking: {} vs {}",
            guided.effort,
            free.effort
        );
    }

    /// Learning at c = 0.5 moves the slow and use-dependent processes less than at c = 1.
    #[test]
    fn learning_in_a_slowed_task_transfers_imperfectly() {
        let mut real = Learner::new(params());
        let mut slowed = Learner::new(params());
        let mut rng = stream(1, 0, 0, Purpose::Trial);
        let p = real.plan(1.0, &mut rng);
        real.learn(&p, &[0.3], &[0.1], 0.3, 1.0, &mut rng);
        slowed.learn(&p, &[0.3], &[0.1], 0.3, 0.5, &mut rng);
        assert!((slowed.state[0].x_s / real.state[0].x_s - transfer(0.5, 0.6)).abs() < 1e-12);
        assert_eq!(
            slowed.state[0].x_f, real.state[0].x_f,
            "the fast process learns the task at hand"
        );
    }

    #[test]
    fn execution_noise_is_smaller_in_a_slowed_task() {
        let mut p = params();
        p.features[0].sigma_exec = 0.1;
        let l = Learner::new(p);
        let spread = |c: f64| {
            let mut rng = stream(2, 0, 0, Purpose::Trial);
            let xs: Vec<f64> = (0..4000)
                .map(|_| l.plan(c, &mut rng).executed[0] - 0.3)
                .collect();
            (xs.iter().map(|x| x * x).sum::<f64>() / xs.len() as f64).sqrt()
        };
        let (slow, real) = (spread(0.5), spread(1.0));
        assert!((real - 0.1).abs() < 0.005, "{real}");
        assert!((slow - 0.05).abs() < 0.003, "{slow}");
    }
}
