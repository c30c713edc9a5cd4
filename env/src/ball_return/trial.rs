//! One ball-return trial at 1 kHz: ball, camera, controller, operator, hand, robot arm, contact, apex.
//!
//! Tick n (t = n ms after release): the ball is on its exact parabola; the camera samples it (plus noise); the
//! controller turns the sample and the stylus position into a force; the racket position at t is known (from the
//! arm, or set to the ideal for a rigid operator) and the tick [t - 1 ms, t] is checked for the ball reaching
//! the racket (exact parabola against the racket's straight segment); then the operator states its intent and
//! the hand, stylus and arm advance to t + 1 ms. The trial ends at the first crossing (a hit if the ball is on
//! the face, a miss if it passes beside it) or at the time limit (a miss). After a hit the flight to the apex
//! is closed form. Nothing in the loop allocates; a caller-provided slice receives per-tick traces.

use rand::Rng;
use rand_distr::{Distribution, Normal};

use super::config::{BallReturnConfig, DT_S};
use super::controller::{Controller, Measurement};
use super::devices::{HandDevice, RobotArm};
use super::operator::{Operator, OperatorObs};
use super::physics::{apex, apex_error, crossing, rebound, BallState, Crossing};
use super::planner::Plan;
use crate::error::{in_range, Error, Result};

/// The conditions of one trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialSetup {
    /// Horizontal release position of the ball, m (the paper's are 0.45 and 0.55); the height is the scene's.
    pub fall_x_m: f64,
    /// Apex target, m.
    pub target_m: [f64; 2],
    /// Assist ratio alpha, 0 <= alpha <= 1. Default 0.5 (paper).
    pub alpha: f64,
}

impl Default for TrialSetup {
    fn default() -> Self {
        Self {
            fall_x_m: 0.45,
            target_m: [0.3, 1.2],
            alpha: 0.5,
        }
    }
}

/// One tick of a trial, for plots and logs. Unknown quantities are NaN.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TickTrace {
    /// Time since release, s.
    pub t_s: f64,
    /// True ball centre, m.
    pub ball_m: [f64; 2],
    /// The estimator's ball centre at this tick, m (NaN during warm-up).
    pub ball_estimate_m: [f64; 2],
    /// Racket position, m.
    pub racket_m: [f64; 2],
    /// Ideal racket position p_i, m (NaN before vision starts).
    pub ideal_racket_m: [f64; 2],
    /// Stylus position, device frame, m.
    pub device_m: [f64; 2],
    /// Guidance force, N.
    pub force_n: [f64; 2],
}

/// Why a trial has no apex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Miss {
    /// The ball came down past the racket face: `x_offset_m` = ball x - racket x at the racket's level.
    PassedRacket {
        /// Horizontal offset from the face centre, m.
        x_offset_m: f64,
    },
    /// The ball never reached the racket's level within the time limit.
    Timeout,
}

/// A returned ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Highest point of the returned ball, m.
    pub apex_m: [f64; 2],
    /// Euclidean distance apex-target, m (the paper's evaluation index).
    pub error_m: f64,
    /// Ball velocity just before contact, m/s.
    pub v_in_m_per_s: [f64; 2],
    /// Ball velocity just after contact, m/s.
    pub v_out_m_per_s: [f64; 2],
}

/// The trial's outcome: a hit with an apex, or a miss without one (the paper discards misses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// The ball was returned.
    Hit(Hit),
    /// The ball was not returned.
    Miss(Miss),
}

/// Where and when the ball met the racket's level, compared with the planner's ideal (what a coach can see).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactReport {
    /// Time of the crossing, s.
    pub t_s: f64,
    /// Ball centre at the crossing, m.
    pub ball_m: [f64; 2],
    /// Racket position at the crossing, m.
    pub racket_m: [f64; 2],
    /// Racket velocity at the crossing, m/s.
    pub racket_v_m_per_s: [f64; 2],
    /// Crossing time - planned t_2, s (`None` without a plan).
    pub hit_time_error_s: Option<f64>,
    /// Ball centre at the crossing - planned hit point (x_h, y_h), m.
    pub hit_position_error_m: Option<[f64; 2]>,
    /// Racket velocity - planned v_r(t_2), m/s.
    pub racket_velocity_error_m_per_s: Option<[f64; 2]>,
}

/// Everything a trial produces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialOutcome {
    /// Hit (with apex) or miss.
    pub outcome: Outcome,
    /// The crossing of the racket's level, if the ball got there (for hits and pass-by misses).
    pub contact: Option<ContactReport>,
    /// Largest per-axis guidance force over the trial, N (PV Eq. 16 bounds it by the peak).
    pub max_force_n: f64,
    /// Largest guidance-force vector norm over the trial, N.
    pub max_force_norm_n: f64,
    /// The plan in force at the end.
    pub final_plan: Option<Plan>,
    /// Ticks simulated.
    pub ticks: usize,
    /// Ticks written into the trace slice (at most its length).
    pub traced: usize,
}

impl TrialOutcome {
    /// The apex, `None` for a miss.
    pub fn apex_m(&self) -> Option<[f64; 2]> {
        match self.outcome {
            Outcome::Hit(h) => Some(h.apex_m),
            Outcome::Miss(_) => None,
        }
    }

    /// The apex error, `None` for a miss.
    pub fn error_m(&self) -> Option<f64> {
        match self.outcome {
            Outcome::Hit(h) => Some(h.error_m),
            Outcome::Miss(_) => None,
        }
    }

    /// The contact time, `None` if the ball never met the face.
    pub fn contact_t_s(&self) -> Option<f64> {
        match self.outcome {
            Outcome::Hit(_) => self.contact.map(|c| c.t_s),
            Outcome::Miss(_) => None,
        }
    }
}

fn report(c: &Crossing, plan: Option<Plan>) -> ContactReport {
    ContactReport {
        t_s: c.t_s,
        ball_m: c.ball.p_m,
        racket_m: c.racket_m,
        racket_v_m_per_s: c.racket_v_m_per_s,
        hit_time_error_s: plan.map(|p| c.t_s - p.t_2),
        hit_position_error_m: plan
            .map(|p| [c.ball.p_m[0] - p.p_h_m[0], c.ball.p_m[1] - p.p_h_m[1]]),
        racket_velocity_error_m_per_s: plan.map(|p| {
            [
                c.racket_v_m_per_s[0] - p.v_r2_m_per_s[0],
                c.racket_v_m_per_s[1] - p.v_r2_m_per_s[1],
            ]
        }),
    }
}

/// `max(max_norm, |f|)` with `|f|` by `hypot`, skipping the `hypot` call when the squared norm shows it cannot
/// exceed `max_norm` (its rounding is far inside the 1e-9 margin), so the result is the same to the bit.
#[inline]
fn max_norm_update(max_norm: f64, f: [f64; 2]) -> f64 {
    let sq = f[0] * f[0] + f[1] * f[1];
    if sq < max_norm * max_norm * (1.0 - 1e-9) || (max_norm == 0.0 && f[0] == 0.0 && f[1] == 0.0) {
        return max_norm;
    }
    max_norm.max(f[0].hypot(f[1]))
}

/// Runs one trial. Camera noise is drawn from `rng` (give it `rng::stream(.., Purpose::Camera)`); `trace`
/// receives the first `trace.len()` ticks (pass `&mut []` for none).
pub fn run_trial<O: Operator, R: Rng + ?Sized>(
    cfg: &BallReturnConfig,
    setup: &TrialSetup,
    operator: &mut O,
    rng: &mut R,
    trace: &mut [TickTrace],
) -> Result<TrialOutcome> {
    in_range("fall_x", setup.fall_x_m, -2.0, 2.0)?;
    let mut ctrl = Controller::new(cfg, setup.target_m, setup.alpha)?;
    let g = cfg.g_eff();
    let dt = DT_S;
    let noise = if cfg.camera.noise_m > 0.0 {
        Some(
            Normal::new(0.0, cfg.camera.noise_m).map_err(|e| Error::Invalid {
                name: "camera.noise_m",
                reason: e.to_string(),
            })?,
        )
    } else {
        None
    };
    let ball0 = BallState {
        t_s: 0.0,
        p_m: [setup.fall_x_m, cfg.scene.fall_height_m],
        v_m_per_s: [0.0; 2],
    };
    let teleop = *ctrl.teleop();
    let mut hand = HandDevice::new(&cfg.devices, [0.0; 2]);
    let mut arm = RobotArm::new(&cfg.devices, cfg.scene.racket_start_m);
    let mut racket_prev = arm.r_m;
    let (mut max_f, mut max_norm) = (0.0f64, 0.0f64);
    let mut traced = 0;
    let n_max = (cfg.t_max_s() / dt).ceil() as usize;
    for n in 0..n_max + 1 {
        let t = n as f64 * dt;
        let ball = ball0.at(t, g);
        let z = match &noise {
            Some(d) => [ball.p_m[0] + d.sample(rng), ball.p_m[1] + d.sample(rng)],
            None => ball.p_m,
        };
        let cmd = ctrl.advance(&Measurement {
            t_s: t,
            ball_m: Some(z),
            device_m: hand.x_m,
        });
        if O::RIGID {
            if let (Some(p), Some(d)) = (cmd.ideal_racket_m, cmd.ideal_device_m) {
                hand.v_m_per_s = [(d[0] - hand.x_m[0]) / dt, (d[1] - hand.x_m[1]) / dt];
                hand.x_m = d;
                arm.v_m_per_s = [(p[0] - arm.r_m[0]) / dt, (p[1] - arm.r_m[1]) / dt];
                arm.r_m = p;
            }
        }
        let racket = arm.r_m;
        max_f = max_f.max(cmd.force_n[0].abs()).max(cmd.force_n[1].abs());
        max_norm = max_norm_update(max_norm, cmd.force_n);
        if let Some(slot) = trace.get_mut(n) {
            let nan2 = [f64::NAN; 2];
            *slot = TickTrace {
                t_s: t,
                ball_m: ball.p_m,
                ball_estimate_m: cmd.ball_estimate.map_or(nan2, |b| b.p_m),
                racket_m: racket,
                ideal_racket_m: cmd.ideal_racket_m.unwrap_or(nan2),
                device_m: hand.x_m,
                force_n: cmd.force_n,
            };
            traced = n + 1;
        }
        if n > 0 {
            if let Some(c) = crossing(&ball0.at(t - dt, g), racket_prev, racket, dt, g) {
                let final_plan = ctrl.plan().copied();
                let contact = report(&c, final_plan);
                let x_offset_m = c.ball.p_m[0] - c.racket_m[0];
                let outcome = if x_offset_m.abs() <= cfg.contact.racket_half_width_m {
                    let v_out = rebound(&cfg.contact, c.ball.v_m_per_s, c.racket_v_m_per_s);
                    let apex_m = apex(c.ball.p_m, v_out, g);
                    Outcome::Hit(Hit {
                        apex_m,
                        error_m: apex_error(apex_m, setup.target_m),
                        v_in_m_per_s: c.ball.v_m_per_s,
                        v_out_m_per_s: v_out,
                    })
                } else {
                    Outcome::Miss(Miss::PassedRacket { x_offset_m })
                };
                return Ok(TrialOutcome {
                    outcome,
                    contact: Some(contact),
                    max_force_n: max_f,
                    max_force_norm_n: max_norm,
                    final_plan,
                    ticks: n + 1,
                    traced,
                });
            }
        }
        if !O::RIGID {
            let obs = OperatorObs {
                t_s: t,
                ball_m: ball.p_m,
                ball_v_m_per_s: ball.v_m_per_s,
                device_m: hand.x_m,
                device_v_m_per_s: hand.v_m_per_s,
                racket_m: racket,
                force_n: cmd.force_n,
                ideal_device_m: cmd.ideal_device_m,
            };
            let intent = operator.intent(&obs);
            hand.step(&intent, cmd.force_n, dt);
            arm.step(teleop.to_racket(obs.device_m), dt);
        }
        racket_prev = racket;
    }
    Ok(TrialOutcome {
        outcome: Outcome::Miss(Miss::Timeout),
        contact: None,
        max_force_n: max_f,
        max_force_norm_n: max_norm,
        final_plan: ctrl.plan().copied(),
        ticks: n_max + 1,
        traced,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ball_return::operator::{IdealOperator, StillOperator};
    use crate::rng::{stream, Purpose};

    fn noise_free() -> BallReturnConfig {
        let mut c = BallReturnConfig::default();
        c.camera.noise_m = 0.0;
        c
    }

    #[test]
    fn ideal_noise_free_hit_lands_on_the_target_at_the_planned_time() {
        let cfg = noise_free();
        let setup = TrialSetup {
            fall_x_m: 0.55,
            target_m: [0.3, 1.6],
            alpha: 0.5,
        };
        let out = run_trial(
            &cfg,
            &setup,
            &mut IdealOperator,
            &mut stream(0, 0, 0, Purpose::Camera),
            &mut [],
        )
        .unwrap();
        assert!(out.error_m().unwrap() < 1e-3, "{out:?}");
        let c = out.contact.unwrap();
        assert!(c.hit_time_error_s.unwrap().abs() < 1e-6);
        assert!((c.t_s - (2.0 / cfg.g_eff()).sqrt()).abs() < 1e-6);
    }

    #[test]
    fn a_still_racket_misses_a_ball_dropped_beside_it() {
        let cfg = noise_free();
        let setup = TrialSetup {
            fall_x_m: 0.7,
            target_m: [0.3, 1.6],
            alpha: 0.0,
        };
        let out = run_trial(
            &cfg,
            &setup,
            &mut StillOperator::default(),
            &mut stream(0, 0, 0, Purpose::Camera),
            &mut [],
        )
        .unwrap();
        assert!(
            matches!(out.outcome, Outcome::Miss(Miss::PassedRacket { x_offset_m }) if (x_offset_m - 0.2).abs() < 1e-9)
        );
        assert!(out.apex_m().is_none() && out.error_m().is_none() && out.contact_t_s().is_none());
        assert_eq!(out.max_force_n, 0.0);
    }

    #[test]
    fn trace_fills_the_callers_slice_only() {
        let cfg = noise_free();
        let mut buf = [TickTrace::default(); 100];
        let out = run_trial(
            &cfg,
            &TrialSetup::default(),
            &mut IdealOperator,
            &mut stream(0, 0, 0, Purpose::Camera),
            &mut buf,
        )
        .unwrap();
        assert_eq!(out.traced, 100);
        assert!(out.ticks > 400);
        assert!(buf[40].ideal_racket_m[0].is_nan() && buf[41].ideal_racket_m[0].is_finite());
        assert_eq!(buf[99].t_s, 0.099);
    }

    #[test]
    fn bad_setup_is_an_error_naming_the_field() {
        let cfg = noise_free();
        let s = TrialSetup {
            fall_x_m: f64::NAN,
            ..TrialSetup::default()
        };
        let e = run_trial(
            &cfg,
            &s,
            &mut IdealOperator,
            &mut stream(0, 0, 0, Purpose::Camera),
            &mut [],
        )
        .unwrap_err();
        assert!(e.to_string().contains("fall_x"));
    }
}
