//! Ball physics: free fall, the racket contact with restitution (e_v, e_h), flight to the apex, the apex error.
//!
//! Drag and spin (Magnus) are left out, as the paper's planner leaves them out: the simulated world is the one
//! the predictive-vision planner assumes, so the planner and the physics can agree exactly.

use super::config::ContactConfig;

/// A ball's position (m) and velocity (m/s) at a time (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallState {
    /// Time, s.
    pub t_s: f64,
    /// Centre position [x, y], m.
    pub p_m: [f64; 2],
    /// Velocity [v_x, v_y], m/s (y up).
    pub v_m_per_s: [f64; 2],
}

impl BallState {
    /// The ballistic state at time `t_s` under gravity `g` (m/s^2): exact, no integration error.
    pub fn at(&self, t_s: f64, g: f64) -> BallState {
        let dt = t_s - self.t_s;
        BallState {
            t_s,
            p_m: [
                self.p_m[0] + self.v_m_per_s[0] * dt,
                self.p_m[1] + self.v_m_per_s[1] * dt - 0.5 * g * dt * dt,
            ],
            v_m_per_s: [self.v_m_per_s[0], self.v_m_per_s[1] - g * dt],
        }
    }
}

/// The ball velocity just after contact with a racket moving at `v_r` (m/s), from the incoming `v_in`.
///
/// Vertical: `v_out_y = v_ry - e_v (v_in_y - v_ry)`; horizontal: `v_out_x = v_rx + e_h (v_in_x - v_rx)`
/// (see [`ContactConfig`]). The racket's velocity is unchanged by the impact (paper).
pub fn rebound(contact: &ContactConfig, v_in: [f64; 2], v_r: [f64; 2]) -> [f64; 2] {
    [
        v_r[0] + contact.e_h * (v_in[0] - v_r[0]),
        v_r[1] - contact.e_v * (v_in[1] - v_r[1]),
    ]
}

/// The racket velocity that turns the incoming `v_hat` into the outgoing `v_check`: the exact inverse of
/// [`rebound`]. This is PV Eq. 10 written for our sign convention (y up, so the incoming v_hat_y is negative):
/// `v_ry = (v_check_y + e_v v_hat_y) / (1 + e_v)`, `v_rx = (v_check_x - e_h v_hat_x) / (1 - e_h)`.
///
/// The paper prints `(v_check - e v_hat) / (1 + e)` for both axes; that is right for the vertical axis only if
/// v_hat_y is the downward speed (the text calls it "the vertical downward velocity"), and for the horizontal
/// axis it would model a sideways reversal. With v_hat_x = 0 (a ball dropped from rest) the two readings
/// differ only in the tangential factor, (1 + e_h) versus our physically derived (1 - e_h).
pub fn racket_velocity_for(
    contact: &ContactConfig,
    v_hat: [f64; 2],
    v_check: [f64; 2],
) -> [f64; 2] {
    [
        (v_check[0] - contact.e_h * v_hat[0]) / (1.0 - contact.e_h),
        (v_check[1] + contact.e_v * v_hat[1]) / (1.0 + contact.e_v),
    ]
}

/// The highest point of the returned ball, m: the parabola's vertex if it leaves upward, else the contact point.
pub fn apex(p_contact: [f64; 2], v_out: [f64; 2], g: f64) -> [f64; 2] {
    if v_out[1] > 0.0 {
        let t_up = v_out[1] / g;
        [
            p_contact[0] + v_out[0] * t_up,
            p_contact[1] + 0.5 * v_out[1] * t_up,
        ]
    } else {
        p_contact
    }
}

/// Euclidean distance between the apex and the target (the paper's evaluation index), m.
pub fn apex_error(apex_m: [f64; 2], target_m: [f64; 2]) -> f64 {
    (apex_m[0] - target_m[0]).hypot(apex_m[1] - target_m[1])
}

/// Where, within one tick, the falling ball's centre first reaches the racket's level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Time of the crossing, s.
    pub t_s: f64,
    /// Ball state at the crossing.
    pub ball: BallState,
    /// Racket position at the crossing, m.
    pub racket_m: [f64; 2],
    /// Racket velocity over the tick, m/s.
    pub racket_v_m_per_s: [f64; 2],
}

/// Finds the first time in `(ball.t_s, ball.t_s + dt]` at which the ball's centre height meets the racket
/// reference height, with the ball on its exact parabola and the racket moving linearly from `r0` (at
/// `ball.t_s`) to `r1` (at `ball.t_s + dt`). `None` if the ball stays above. Requires the ball above the racket
/// at the start of the tick.
pub fn crossing(ball: &BallState, r0: [f64; 2], r1: [f64; 2], dt: f64, g: f64) -> Option<Crossing> {
    let h0 = ball.p_m[1] - r0[1];
    if h0 <= 0.0 {
        return None;
    }
    let v_r = [(r1[0] - r0[0]) / dt, (r1[1] - r0[1]) / dt];
    let b = ball.v_m_per_s[1] - v_r[1];
    // h is concave (g > 0) and positive at s = 0, so if it is still clearly positive at s = dt there is no root
    // in the tick: skip the square root. The margin (1e-9 of the terms) is far wider than the rounding of
    // either this test or the root below, so the answer is the one the root gives, to the bit.
    if g > 0.0 {
        let fall = 0.5 * g * dt * dt;
        let h1 = h0 + b * dt - fall;
        if h1 > 1e-9 * (h0 + (b * dt).abs() + fall) {
            return None;
        }
    }
    // h(s) = h0 + b s - g/2 s^2 = 0, positive root in the form that does not cancel when b < 0.
    let root = (b * b + 2.0 * g * h0).sqrt();
    let s = if b <= 0.0 {
        2.0 * h0 / (root - b)
    } else {
        (b + root) / g
    };
    if !(s > 0.0 && s <= dt) {
        return None;
    }
    let t = ball.t_s + s;
    Some(Crossing {
        t_s: t,
        ball: ball.at(t, g),
        racket_m: [r0[0] + v_r[0] * s, r0[1] + v_r[1] * s],
        racket_v_m_per_s: v_r,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    const G: f64 = 9.81;

    #[test]
    fn free_fall_from_rest_takes_sqrt_2h_over_g() {
        let b = BallState {
            t_s: 0.0,
            p_m: [0.45, 1.9],
            v_m_per_s: [0.0, 0.0],
        };
        let t = (2.0 * 1.0 / G).sqrt();
        let s = b.at(t, G);
        assert!((s.p_m[1] - 0.9).abs() < 1e-12);
        assert!((s.v_m_per_s[1] + (2.0 * G).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn rebound_on_a_still_racket_reverses_with_e_v_and_keeps_e_h_of_the_slip() {
        let c = ContactConfig::default();
        let out = rebound(&c, [1.0, -4.0], [0.0, 0.0]);
        assert!((out[1] - 4.0 * c.e_v).abs() < 1e-12);
        assert!((out[0] - c.e_h).abs() < 1e-12);
    }

    #[test]
    fn eq10_racket_velocity_inverts_the_rebound() {
        let c = ContactConfig::default();
        for (v_hat, v_check) in [([0.0, -4.43], [0.8, 2.4]), ([0.1, -3.0], [-1.0, 3.7])] {
            let v_r = racket_velocity_for(&c, v_hat, v_check);
            let out = rebound(&c, v_hat, v_r);
            assert!((out[0] - v_check[0]).abs() < 1e-12 && (out[1] - v_check[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn apex_of_eq9_velocity_is_the_target() {
        // PV Eq. 9 velocity from (0.5, 0.9) toward (0.7, 1.6).
        let (xh, yh, xt, yt) = (0.5, 0.9, 0.7, 1.6);
        let v = [
            (xt - xh) * (G / (2.0 * (yt - yh))).sqrt(),
            (2.0 * G * (yt - yh)).sqrt(),
        ];
        let a = apex([xh, yh], v, G);
        assert!(apex_error(a, [xt, yt]) < 1e-12);
        // A ball leaving downward peaks where it was hit.
        assert_eq!(apex([0.2, 0.9], [1.0, -0.5], G), [0.2, 0.9]);
    }

    #[test]
    fn crossing_is_exact_within_the_tick() {
        let b0 = BallState {
            t_s: 0.0,
            p_m: [0.45, 1.9],
            v_m_per_s: [0.0, 0.0],
        };
        let t_hit = (2.0 / G).sqrt(); // the ball reaches 0.9 m
        let t0 = (t_hit * 1000.0).floor() / 1000.0;
        let b = b0.at(t0, G);
        let c = crossing(&b, [0.5, 0.9], [0.5, 0.9], 1e-3, G).expect("crosses this tick");
        assert!((c.t_s - t_hit).abs() < 1e-12);
        assert!(crossing(&b0.at(t0 - 1e-3, G), [0.5, 0.9], [0.5, 0.9], 1e-3, G).is_none());
    }
}
