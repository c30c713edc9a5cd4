//! Each task's trial record ([`TrialInfo`]) from what a rig can measure: one definition for the envs and the rig.
//!
//! The coaching envs and the rig runtime both call these, so a trial's error, score, skill errors and timing
//! mean the same thing in training and on the rig. Only what a rig can measure goes in: ball return, the apex
//! and the crossing of the racket's level (not the simulated learner's own felt lateness); target hitting,
//! the contact, the wall error and points, and the handle velocity every sample.

use super::{Action, TrialInfo, TrialKind};
use crate::target_hitting::config::Skill;
use crate::target_hitting::trial::rmse;

/// What a ball-return trial measured (PV paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallReturnTrial {
    /// Trial index, from 0.
    pub trial: usize,
    /// Its kind in the protocol.
    pub kind: TrialKind,
    /// The action applied (`Action::UNASSISTED` off coached trials).
    pub applied: Action,
    /// The apex target shown, m.
    pub target_m: [f64; 2],
    /// The returned ball's apex, m (`None`: a miss).
    pub apex_m: Option<[f64; 2]>,
    /// When the ball reached the racket's level, s since release (`None`: it never did).
    pub crossing_t_s: Option<f64>,
    /// The robot planner's hit time `t_2` in force at the end, s since release (`None`: no plan).
    pub planned_t_2_s: Option<f64>,
    /// Largest per-axis guidance force commanded, N.
    pub max_force_n: f64,
    /// 1 kHz ticks the trial ran.
    pub ticks: usize,
}

/// The ball-return trial record: `error_m` the apex-to-target distance (PV paper's evaluation index), `score`
/// `1 - tanh(error / error_ref_m)` (0 for a miss), `skill` the apex, `skill_error` apex minus target,
/// `timing_error_s` the crossing minus the planner's `t_2` (NaN without both), `velocity_rmse_m_per_s` NaN.
pub fn ball_return_info(m: &BallReturnTrial, error_ref_m: f64) -> TrialInfo {
    let t = m.target_m;
    let error = m
        .apex_m
        .map(|a| crate::ball_return::physics::apex_error(a, t));
    let apex = m.apex_m.unwrap_or([f64::NAN; 2]);
    TrialInfo {
        trial: m.trial,
        kind: m.kind,
        alpha: m.applied.alpha,
        c: m.applied.c,
        hit: error.is_some(),
        error_m: error,
        score: error.map_or(0.0, |e| 1.0 - (e / error_ref_m).tanh()),
        skill: apex,
        skill_error: [apex[0] - t[0], apex[1] - t[1]],
        timing_error_s: match (m.crossing_t_s, m.planned_t_2_s) {
            (Some(c), Some(t_2)) => c - t_2,
            _ => f64::NAN,
        },
        velocity_rmse_m_per_s: f64::NAN,
        max_force_n: m.max_force_n,
        ticks: m.ticks,
    }
}

/// What a target-hitting trial measured (VT paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetHittingTrial<'a> {
    /// Trial index, from 0.
    pub trial: usize,
    /// Its kind in the protocol.
    pub kind: TrialKind,
    /// The action applied (`Action::UNASSISTED` off coached trials).
    pub applied: Action,
    /// The desired skill `(Theta_d, V_d)` the errors are taken against.
    pub desired: Skill,
    /// Contact `(t_c s, theta* rad, v* m/s)`, real time, if the racket met the ball.
    pub contact: Option<[f64; 3]>,
    /// Index of the last velocity sample at or before contact, if there was contact.
    pub contact_sample: Option<usize>,
    /// The wall error e_p, m, for a wall hit.
    pub e_p_m: Option<f64>,
    /// Points, 0..=10.
    pub points: u8,
    /// Handle velocity every `dt_s` from hand onset, m/s (the samples the trial ran).
    pub velocity: &'a [f64],
    /// Sample period, s.
    pub dt_s: f64,
    /// The primitive reference's velocity every `dt_s` at `c = 1` (VT Eq. 16's reference), m/s.
    pub primitive_v: &'a [f64],
    /// Largest force commanded, N (NaN where not measured).
    pub max_force_n: f64,
    /// Samples the trial ran.
    pub ticks: usize,
}

/// Time of the largest handle velocity (the first, if several), s after hand onset.
pub fn velocity_peak_s(velocity: &[f64], dt_s: f64) -> f64 {
    let peak = velocity
        .iter()
        .enumerate()
        .fold((0, f64::MIN), |b, (k, &x)| if x > b.1 { (k, x) } else { b });
    peak.0 as f64 * dt_s
}

/// The target-hitting trial record: `error_m` e_p, `score` points / 10, `skill` `(theta*, v*)`,
/// `skill_error` `(theta* - Theta_d, v*/c - V_d)`, `timing_error_s` the handle-velocity peak minus contact in
/// virtual s (`(t_peak - t_c) c`), `velocity_rmse_m_per_s` VT Eq. 16 against the primitive reference up to
/// the contact sample, on trials at `c = 1` only (NaN otherwise).
pub fn target_hitting_info(m: &TargetHittingTrial<'_>) -> TrialInfo {
    let c = m.applied.c;
    let [t_c, theta, v_star] = m.contact.unwrap_or([f64::NAN; 3]);
    let velocity_rmse = match m.contact_sample {
        Some(k) if c == 1.0 && !m.primitive_v.is_empty() && !m.velocity.is_empty() => {
            let n = (k + 1).min(m.primitive_v.len()).min(m.velocity.len());
            rmse(m.velocity, m.primitive_v, n).unwrap_or(f64::NAN)
        }
        _ => f64::NAN,
    };
    TrialInfo {
        trial: m.trial,
        kind: m.kind,
        alpha: m.applied.alpha,
        c,
        hit: m.e_p_m.is_some(),
        error_m: m.e_p_m,
        score: f64::from(m.points) / 10.0,
        skill: [theta, v_star],
        skill_error: [
            theta - m.desired.theta_rad,
            v_star / c - m.desired.v_m_per_s,
        ],
        timing_error_s: (velocity_peak_s(m.velocity, m.dt_s) - t_c) * c,
        velocity_rmse_m_per_s: velocity_rmse,
        max_force_n: m.max_force_n,
        ticks: m.ticks,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ball_return_scores_the_apex_distance_and_times_the_crossing_against_t_2() {
        let m = BallReturnTrial {
            trial: 3,
            kind: TrialKind::Coached,
            applied: Action { alpha: 0.5, c: 1.0 },
            target_m: [0.3, 1.2],
            apex_m: Some([0.6, 1.6]),
            crossing_t_s: Some(0.45),
            planned_t_2_s: Some(0.44),
            max_force_n: 0.2,
            ticks: 451,
        };
        let i = ball_return_info(&m, 0.3);
        assert!((i.error_m.unwrap() - 0.5).abs() < 1e-12);
        assert!((i.score - (1.0 - (0.5f64 / 0.3).tanh())).abs() < 1e-12);
        assert!((i.timing_error_s - 0.01).abs() < 1e-12);
        let miss = ball_return_info(&BallReturnTrial { apex_m: None, ..m }, 0.3);
        assert_eq!((miss.hit, miss.score, miss.error_m), (false, 0.0, None));
        assert!(miss.skill_error[0].is_nan());
    }

    #[test]
    fn target_hitting_scores_points_and_times_the_velocity_peak_against_contact() {
        let v = [0.0, 0.2, 0.5, 0.4, 0.1];
        let m = TargetHittingTrial {
            trial: 0,
            kind: TrialKind::Unassisted,
            applied: Action::UNASSISTED,
            desired: Skill::new(0.7, 0.461),
            contact: Some([0.003, 0.75, 0.5]),
            contact_sample: Some(3),
            e_p_m: Some(0.15),
            points: 8,
            velocity: &v,
            dt_s: 0.001,
            primitive_v: &[0.0, 0.2, 0.5, 0.5, 0.5],
            max_force_n: f64::NAN,
            ticks: 5,
        };
        let i = target_hitting_info(&m);
        assert_eq!((i.hit, i.score), (true, 0.8));
        assert!((i.timing_error_s - (0.002 - 0.003)).abs() < 1e-15);
        assert!((i.skill_error[1] - (0.5 - 0.461)).abs() < 1e-12);
        assert!((i.velocity_rmse_m_per_s - (0.01f64 / 4.0).sqrt()).abs() < 1e-12);
        let slow = target_hitting_info(&TargetHittingTrial {
            applied: Action { alpha: 1.0, c: 0.7 },
            ..m
        });
        assert!(
            slow.velocity_rmse_m_per_s.is_nan(),
            "VT Eq. 16 is reported at c = 1 only"
        );
    }
}
