//! The ideal racket motion (PV Eqs. 5-14): hit time and place, contact velocities, hitting and reaching splines, replanned every tick.
//!
//! Splines. Each instruction has two knots, so a cubic needs two more conditions; we use zero end slopes
//! (clamped), the smoothstep `s(u) = 3u^2 - 2u^3`:
//! - hitting (PV Eq. 11): `v_r(t) = v_r(t_2) s((t - t_1)/T)`, T = t_2 - t_1: it starts at rest (matching the end
//!   of reaching) and has zero acceleration at contact, so the racket's velocity is steady through the impact;
//! - reaching (PV Eq. 14): `p_r(t) = p_r(t_0) + (p_bar - p_r(t_0)) s((t - t_0)/(t_1 - t_0))`, at rest at both ends.
//!
//! PV Eq. 13: `Delta p = v_r(t_2) T / 2` (the integral of the smoothstep is 1/2), so `p_bar = p_h - Delta p`.
//!
//! PV Eq. 12 as printed, `y_r(t) = -g dt^2/2 + v_ry dt + y_r(t - dt)`, does not belong and is not used: it is
//! the ballistic update of a body in free fall, but the racket is not falling; its velocity is the commanded
//! spline, with no gravity in it, and PV Eq. 13 (which fixes where the swing starts) integrates that velocity
//! without the term. Keeping it would put the racket `n g dt^2 / 2` below the hit point at t_2 after n ticks of
//! hitting (0.98 mm for a 0.2 s swing at 1 kHz), and the rectangle rule itself adds an O(v dt) error. We use
//! the exact integral of the velocity spline instead: `p_r(t) = p_bar + v_r(t_2) T (u^3 - u^4/2)`, which is
//! PV Eq. 12 with the exact increment. A unit test shows both errors.
//!
//! Replanning. Every tick the plan is recomputed from the newest (latency-compensated) estimate, with t_0 and
//! `p_r(t_0)` fixed when vision starts. t_1 = t_2 - T_h (nominal T_h divided by c), not before t_0. Once the
//! tick time reaches the planned t_2 the plan is latched: after contact the ball's estimate is meaningless.

use super::config::{BallReturnConfig, ContactConfig};
use super::physics::{racket_velocity_for, BallState};

/// The quantities of PV Eqs. 5-14 for one replanning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// Time the plan was made from, s.
    pub t_s: f64,
    /// Start of predictive vision t_0, s.
    pub t_0: f64,
    /// Racket position at t_0, m.
    pub p_0_m: [f64; 2],
    /// Start of the hitting instruction t_1, s.
    pub t_1: f64,
    /// Hit time t_2 (PV Eq. 5), s.
    pub t_2: f64,
    /// Apex time t_3 (PV Eq. 8), s.
    pub t_3: f64,
    /// Hit point [x_h (PV Eq. 7), y_h], m.
    pub p_h_m: [f64; 2],
    /// Ball velocity just before contact v_hat (PV Eq. 6), m/s.
    pub v_hat_m_per_s: [f64; 2],
    /// Ball velocity wanted just after contact v_check (PV Eq. 9), m/s.
    pub v_check_m_per_s: [f64; 2],
    /// Racket velocity wanted at contact v_r(t_2) (PV Eq. 10), m/s.
    pub v_r2_m_per_s: [f64; 2],
    /// Racket travel during the hitting instruction Delta p (PV Eq. 13), m.
    pub delta_p_m: [f64; 2],
    /// How long the racket keeps v_r(t_2) after t_2, s.
    pub follow_through_s: f64,
}

/// Which instruction is active at a time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Before vision starts, or reaching (PV Eq. 14).
    Reaching,
    /// Hitting (PV Eqs. 11-12).
    Hitting,
    /// After t_2: follow-through, then hold.
    After,
}

fn smoothstep(u: f64) -> f64 {
    u * u * (3.0 - 2.0 * u)
}

impl Plan {
    /// The start point of the hitting instruction p_bar = p_h - Delta p, m.
    pub fn p_bar_m(&self) -> [f64; 2] {
        [
            self.p_h_m[0] - self.delta_p_m[0],
            self.p_h_m[1] - self.delta_p_m[1],
        ]
    }

    /// The active instruction at `t_s`.
    pub fn phase(&self, t_s: f64) -> Phase {
        if t_s < self.t_1 {
            Phase::Reaching
        } else if t_s <= self.t_2 {
            Phase::Hitting
        } else {
            Phase::After
        }
    }

    /// The ideal racket position p_r(t), m (PV Eqs. 12 and 14).
    #[inline]
    pub fn racket_at(&self, t_s: f64) -> [f64; 2] {
        let p_bar = self.p_bar_m();
        match self.phase(t_s) {
            Phase::Reaching => {
                let span = self.t_1 - self.t_0;
                let u = if span > 0.0 {
                    ((t_s - self.t_0) / span).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                let s = smoothstep(u);
                [
                    self.p_0_m[0] + (p_bar[0] - self.p_0_m[0]) * s,
                    self.p_0_m[1] + (p_bar[1] - self.p_0_m[1]) * s,
                ]
            }
            Phase::Hitting => {
                let big_t = self.t_2 - self.t_1;
                let u = ((t_s - self.t_1) / big_t).clamp(0.0, 1.0);
                let w = big_t * (u * u * u - 0.5 * u * u * u * u);
                [
                    p_bar[0] + self.v_r2_m_per_s[0] * w,
                    p_bar[1] + self.v_r2_m_per_s[1] * w,
                ]
            }
            Phase::After => {
                let dt = (t_s - self.t_2).min(self.follow_through_s);
                [
                    self.p_h_m[0] + self.v_r2_m_per_s[0] * dt,
                    self.p_h_m[1] + self.v_r2_m_per_s[1] * dt,
                ]
            }
        }
    }

    /// The ideal racket velocity v_r(t), m/s (PV Eq. 11 while hitting).
    #[inline]
    pub fn velocity_at(&self, t_s: f64) -> [f64; 2] {
        match self.phase(t_s) {
            Phase::Reaching => {
                let span = self.t_1 - self.t_0;
                if span <= 0.0 || t_s < self.t_0 {
                    return [0.0; 2];
                }
                let u = (t_s - self.t_0) / span;
                let ds = 6.0 * u * (1.0 - u) / span;
                let p_bar = self.p_bar_m();
                [
                    (p_bar[0] - self.p_0_m[0]) * ds,
                    (p_bar[1] - self.p_0_m[1]) * ds,
                ]
            }
            Phase::Hitting => {
                let s = smoothstep(((t_s - self.t_1) / (self.t_2 - self.t_1)).clamp(0.0, 1.0));
                [self.v_r2_m_per_s[0] * s, self.v_r2_m_per_s[1] * s]
            }
            Phase::After if t_s - self.t_2 <= self.follow_through_s => self.v_r2_m_per_s,
            Phase::After => [0.0; 2],
        }
    }
}

/// The fixed inputs of the planner for one trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerParams {
    /// Gravity of the simulated world `c^2 g`, m/s^2.
    pub g: f64,
    /// Hit height y_h, m.
    pub y_h_m: f64,
    /// Hitting duration in real time (nominal / c), s.
    pub hitting_duration_s: f64,
    /// Follow-through in real time (nominal / c), s.
    pub follow_through_s: f64,
    /// The contact model the plan inverts.
    pub contact: ContactConfig,
    /// The apex target [x_tilde, y_tilde], m.
    pub target_m: [f64; 2],
}

impl PlannerParams {
    /// The planner inputs for `cfg` and apex target `target_m`.
    pub fn new(cfg: &BallReturnConfig, target_m: [f64; 2]) -> Self {
        let c = cfg.c;
        Self {
            g: cfg.g_eff(),
            y_h_m: cfg.planner.y_h_m,
            hitting_duration_s: cfg.planner.hitting_duration_s / c,
            follow_through_s: cfg.planner.follow_through_s / c,
            contact: cfg.contact,
            target_m,
        }
    }
}

/// The parts of PV Eqs. 5-13 that depend only on the [`PlannerParams`] (the target's rise and gravity), computed
/// once per trial with the very operations [`plan`] would use per tick, so a plan made with them is the same
/// to the bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanConstants {
    /// `2 g`, m/s^2.
    two_g: f64,
    /// `sqrt(g / (2 (y_t - y_h)))` of PV Eq. 9, 1/s.
    x_gain: f64,
    /// `v_check_y = sqrt(2 g (y_t - y_h))` of PV Eq. 9, m/s.
    v_check_y: f64,
    /// `v_check_y / g`: the rise time of PV Eq. 8, s.
    t_up: f64,
}

impl PlanConstants {
    /// The constants of `pp`.
    pub fn new(pp: &PlannerParams) -> Self {
        let g = pp.g;
        let rise = pp.target_m[1] - pp.y_h_m;
        let v_check_y = (2.0 * g * rise).sqrt();
        Self {
            two_g: 2.0 * g,
            x_gain: (g / (2.0 * rise)).sqrt(),
            v_check_y,
            t_up: v_check_y / g,
        }
    }
}

/// PV Eqs. 5-13 from the ball state `ball` (at `ball.t_s`), with vision started at `t_0` with the racket at `p_0`.
/// `None` if the ball will not come down to y_h (PV Eq. 5's root is not real or lies in the past).
/// The straightforward form (constants computed on the spot); the tick uses [`plan_with`].
#[cfg_attr(not(test), allow(dead_code))]
pub fn plan(pp: &PlannerParams, ball: &BallState, t_0: f64, p_0_m: [f64; 2]) -> Option<Plan> {
    plan_with(pp, &PlanConstants::new(pp), ball, t_0, p_0_m)
}

/// [`plan`] with the per-trial constants `k` (of the same `pp`) computed beforehand: the per-tick form.
#[inline]
pub fn plan_with(
    pp: &PlannerParams,
    k: &PlanConstants,
    ball: &BallState,
    t_0: f64,
    p_0_m: [f64; 2],
) -> Option<Plan> {
    let g = pp.g;
    let [x_b, y_b] = ball.p_m;
    let [v_bx, v_by] = ball.v_m_per_s;
    let disc = v_by * v_by + k.two_g * (y_b - pp.y_h_m);
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    let t_2 = v_by / g + disc.sqrt() / g + ball.t_s; // PV Eq. 5
    if !t_2.is_finite() || t_2 < ball.t_s {
        return None;
    }
    let dt = t_2 - ball.t_s;
    let v_hat = [v_bx, -g * dt + v_by]; // PV Eq. 6
    let x_h = x_b + v_bx * dt; // PV Eq. 7
    let v_check = [(pp.target_m[0] - x_h) * k.x_gain, k.v_check_y]; // PV Eq. 9
    let t_3 = k.t_up + t_2; // PV Eq. 8
    let v_r2 = racket_velocity_for(&pp.contact, v_hat, v_check); // PV Eq. 10
    let t_1 = (t_2 - pp.hitting_duration_s).max(t_0);
    let half_t = 0.5 * (t_2 - t_1);
    Some(Plan {
        t_s: ball.t_s,
        t_0,
        p_0_m,
        t_1,
        t_2,
        t_3,
        p_h_m: [x_h, pp.y_h_m],
        v_hat_m_per_s: v_hat,
        v_check_m_per_s: v_check,
        v_r2_m_per_s: v_r2,
        delta_p_m: [v_r2[0] * half_t, v_r2[1] * half_t], // PV Eq. 13
        follow_through_s: pp.follow_through_s,
    })
}

/// The replanning state: t_0 and p_r(t_0) once vision starts, the newest plan, and the latch at t_2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planner {
    params: PlannerParams,
    constants: PlanConstants,
    start: Option<(f64, [f64; 2])>,
    newest: Option<Plan>,
    latched: bool,
}

impl Planner {
    /// A planner for one trial.
    pub fn new(params: PlannerParams) -> Self {
        Self {
            params,
            constants: PlanConstants::new(&params),
            start: None,
            newest: None,
            latched: false,
        }
    }

    /// Back to before vision started.
    pub fn reset(&mut self) {
        *self = Self::new(self.params);
    }

    /// Replans at `t_s` from the ball estimate carried to `t_s` (if any), with the operator's racket command
    /// `racket_m`. Returns the plan in force (by reference: the tick copies nothing it does not need).
    #[inline]
    pub fn update(
        &mut self,
        t_s: f64,
        ball: Option<BallState>,
        racket_m: [f64; 2],
    ) -> Option<&Plan> {
        if let Some(p) = &self.newest {
            if t_s >= p.t_2 {
                self.latched = true;
            }
        }
        if self.latched {
            return self.newest.as_ref();
        }
        let ball = ball?;
        if self.start.is_none() {
            if !(racket_m[0].is_finite() && racket_m[1].is_finite()) {
                return self.newest.as_ref();
            }
            self.start = Some((t_s, racket_m));
        }
        let (t_0, p_0) = self.start.expect("set above");
        if let Some(p) = plan_with(&self.params, &self.constants, &ball, t_0, p_0) {
            self.newest = Some(p);
        }
        self.newest.as_ref()
    }

    /// The newest plan (the one in force), if any.
    pub fn newest(&self) -> Option<&Plan> {
        self.newest.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ball_return::physics::{apex, apex_error, rebound};

    fn setup() -> (PlannerParams, BallState) {
        let pp = PlannerParams::new(&BallReturnConfig::default(), [0.3, 1.6]);
        let ball = BallState {
            t_s: 0.0,
            p_m: [0.55, 1.9],
            v_m_per_s: [0.0, 0.0],
        }
        .at(0.05, pp.g);
        (pp, ball)
    }

    #[test]
    fn eq5_to_eq7_hit_time_and_place_match_the_fall() {
        let (pp, ball) = setup();
        let p = plan(&pp, &ball, 0.05, [0.5, 0.9]).unwrap();
        assert!((p.t_2 - (2.0 / pp.g).sqrt()).abs() < 1e-12);
        let at = BallState {
            t_s: 0.0,
            p_m: [0.55, 1.9],
            v_m_per_s: [0.0; 2],
        }
        .at(p.t_2, pp.g);
        assert!((p.v_hat_m_per_s[1] - at.v_m_per_s[1]).abs() < 1e-12);
        assert!((p.p_h_m[0] - 0.55).abs() < 1e-12 && (at.p_m[1] - p.p_h_m[1]).abs() < 1e-12);
    }

    #[test]
    fn eq8_to_eq10_the_planned_contact_sends_the_ball_to_the_target() {
        let (pp, ball) = setup();
        let p = plan(&pp, &ball, 0.05, [0.5, 0.9]).unwrap();
        let out = rebound(&pp.contact, p.v_hat_m_per_s, p.v_r2_m_per_s);
        assert!(apex_error(apex(p.p_h_m, out, pp.g), pp.target_m) < 1e-12);
        assert!((p.t_3 - p.t_2 - out[1] / pp.g).abs() < 1e-12);
    }

    #[test]
    fn splines_join_continuously_and_reach_the_hit_point_with_the_contact_velocity() {
        let (pp, ball) = setup();
        let p = plan(&pp, &ball, 0.05, [0.5, 0.9]).unwrap();
        let close = |a: [f64; 2], b: [f64; 2], tol: f64| {
            (a[0] - b[0]).abs() < tol && (a[1] - b[1]).abs() < tol
        };
        assert!(close(p.racket_at(p.t_0), p.p_0_m, 1e-12));
        assert!(close(p.racket_at(p.t_1 - 1e-9), p.p_bar_m(), 1e-8));
        assert!(close(p.racket_at(p.t_1), p.p_bar_m(), 1e-12));
        assert!(close(p.racket_at(p.t_2), p.p_h_m, 1e-12));
        assert!(close(p.velocity_at(p.t_2), p.v_r2_m_per_s, 1e-12));
        assert!(close(p.velocity_at(p.t_1), [0.0; 2], 1e-12));
        // PV Eq. 13: the hitting travel is the integral of PV Eq. 11 (trapezoid on 1e5 steps).
        let n = 100_000;
        let h = (p.t_2 - p.t_1) / n as f64;
        let mut dx = [0.0; 2];
        for i in 0..n {
            let (a, b) = (
                p.velocity_at(p.t_1 + i as f64 * h),
                p.velocity_at(p.t_1 + (i + 1) as f64 * h),
            );
            dx[0] += 0.5 * h * (a[0] + b[0]);
            dx[1] += 0.5 * h * (a[1] + b[1]);
        }
        assert!(close(dx, p.delta_p_m, 1e-9), "{dx:?} vs {:?}", p.delta_p_m);
    }

    #[test]
    fn eq12_as_printed_ends_below_the_hit_point_by_n_g_dt2_over_2() {
        let (pp, ball) = setup();
        let p = plan(&pp, &ball, 0.05, [0.5, 0.9]).unwrap();
        let dt = 1e-3;
        let n = ((p.t_2 - p.t_1) / dt).round() as usize;
        let (mut y_printed, mut y_exact_increment) = (p.p_bar_m()[1], p.p_bar_m()[1]);
        for i in 1..=n {
            let t = p.t_1 + i as f64 * dt;
            y_printed += -0.5 * pp.g * dt * dt + p.velocity_at(t)[1] * dt;
            y_exact_increment += p.racket_at(t)[1] - p.racket_at(t - dt)[1];
        }
        let t_end = p.t_1 + n as f64 * dt;
        assert!((y_exact_increment - p.racket_at(t_end)[1]).abs() < 1e-12);
        let gravity_term = n as f64 * 0.5 * pp.g * dt * dt;
        assert!(
            gravity_term > 0.9e-3,
            "the term alone moves the racket {gravity_term} m"
        );
        // Printed form = exact - gravity term - rectangle-rule error; the rectangle error is O(v dt).
        let rect = y_printed + gravity_term - p.racket_at(t_end)[1];
        assert!(
            rect.abs() < p.v_r2_m_per_s[1].abs() * dt,
            "rectangle error {rect}"
        );
    }

    #[test]
    fn planner_latches_at_t2_and_fixes_t0() {
        let (pp, ball) = setup();
        let mut pl = Planner::new(pp);
        assert!(pl.update(0.04, None, [0.5, 0.9]).is_none());
        let p1 = *pl.update(0.05, Some(ball), [0.5, 0.9]).unwrap();
        assert_eq!(p1.t_0, 0.05);
        let p2 = *pl
            .update(0.06, Some(ball.at(0.06, pp.g)), [0.6, 0.9])
            .unwrap();
        assert_eq!(p2.p_0_m, [0.5, 0.9]);
        let latched = *pl
            .update(
                p2.t_2 + 1e-3,
                Some(ball.at(p2.t_2 + 1e-3, pp.g)),
                [0.0, 0.0],
            )
            .unwrap();
        assert_eq!(latched, p2);
        // A bouncing ball (moving up) would otherwise replan.
        let up = BallState {
            t_s: p2.t_2 + 0.01,
            p_m: [0.5, 1.0],
            v_m_per_s: [0.0, 3.0],
        };
        assert_eq!(*pl.update(up.t_s, Some(up), [0.0, 0.0]).unwrap(), p2);
    }
}
