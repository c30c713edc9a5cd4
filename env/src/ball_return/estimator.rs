//! Predictive vision (PV Eqs. 2-4): 41-point moving average, complementary velocity filter, gravity prediction, latency compensation.
//!
//! Timing. A 41-point moving average of samples n-40..n is centred on sample n-20: for a free-falling ball it is
//! the position 20 ms ago (the paper's "apparent latency"), biased down by `g/2 * mean(tau^2) = g/2 * 140 dt^2`
//! (0.69 mm at 1 g) because the parabola curves inside the window. PV Eq. 2's difference of two consecutive
//! averages is `(z_n - z_{n-41}) / (41 dt)`, which for a parabola is exactly the velocity at n-20.5. PV Eq. 4's
//! gravity prediction keeps that 20.5 ms lag: with PV Eq. 3's correction it converges to the velocity 20.5 ms ago.
//!
//! Latency compensation (on by default). The estimator knows the ball is in free fall, so it adds back the
//! curvature bias and predicts the filtered state forward ballistically to the newest sample's time:
//! `v(t_n) = v_b - g * 20.5 ms`, `p(t_n) = P_b + v(t_n - 20 ms) * 20 ms - g/2 (20 ms)^2`. For a noise-free
//! parabola this is exact; with noise it adds no lag and no bias.
//!
//! Warm-up: the first average needs 41 samples and PV Eq. 2 needs 42, so the first estimate comes at the 42nd
//! sample (41 ms after the first); the filter state `v_bar` starts at that first PV Eq. 2 velocity.
//! A non-finite sample (a frame where the ball was not found) is skipped: the previous estimate stands, and
//! [`Estimate::predict`] carries it forward by gravity. A finite sample so large that the average overflows
//! leaves the previous estimate standing and restarts the velocity filter.

use super::physics::BallState;

/// Length of the moving-average window, samples (paper: forty-one points).
pub const WINDOW: usize = 41;

/// `mean(k^2)` over k = -20..=20: the window's second moment in samples^2 (= 140).
const WINDOW_M2: f64 = 140.0;

/// The estimator's output for the newest sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The ball state the planner uses, at the newest sample's time: latency compensated if configured,
    /// else the raw filtered position (PV Eq. 2's 41-point average) and PV Eq. 4's velocity stamped with the newest time.
    pub state: BallState,
    /// PV Eq. 4's velocity `v_b(t_n)` as published (20.5 ms old), m/s.
    pub v_b_m_per_s: [f64; 2],
    /// PV Eq. 2's raw velocity from the filtered positions `v_tilde(t_n)`, m/s.
    pub v_tilde_m_per_s: [f64; 2],
}

impl Estimate {
    /// The estimated ball state carried ballistically to time `t_s` under gravity `g`.
    pub fn predict(&self, t_s: f64, g: f64) -> BallState {
        self.state.at(t_s, g)
    }
}

/// The PV Eqs. 2-4 estimator with a fixed-size ring buffer; no allocation.
#[derive(Debug, Clone, Copy)]
pub struct Estimator {
    k: [f64; 2],
    g: f64,
    f: f64,
    compensate: bool,
    buf: [[f64; 2]; WINDOW],
    /// Running sum of `buf`, re-added from scratch each time the ring wraps so rounding cannot drift.
    sum: [f64; 2],
    head: usize,
    count: usize,
    prev_avg: Option<[f64; 2]>,
    v_bar: Option<[f64; 2]>,
    last: Option<Estimate>,
    /// Per-tick constants, computed once with the operations `update` would repeat: `g / f` (PV Eq. 4's
    /// gravity step), the 20 ms lag, the curvature bias `g/2 * 140 dt^2` and `g * 0.5 dt`.
    g_step: f64,
    lag_p: f64,
    bias: f64,
    dv_half: f64,
}

impl Estimator {
    /// A fresh estimator: gains `k = [k_x, k_y]`, gravity `g` (m/s^2, the simulated world's `c^2 g`),
    /// sampling frequency `f` (Hz), and whether to compensate the latency.
    pub fn new(k: [f64; 2], g: f64, f: f64, compensate: bool) -> Self {
        let dt = 1.0 / f;
        let lag_p = (WINDOW / 2) as f64 * dt; // 20 ms
        let lag_v = lag_p + 0.5 * dt; // 20.5 ms
        Self {
            k,
            g,
            f,
            compensate,
            buf: [[0.0; 2]; WINDOW],
            sum: [0.0; 2],
            head: 0,
            count: 0,
            prev_avg: None,
            v_bar: None,
            last: None,
            g_step: g / f,
            lag_p,
            bias: 0.5 * g * WINDOW_M2 * dt * dt,
            dv_half: g * (lag_v - lag_p),
        }
    }

    /// Forgets every sample (start of a trial).
    pub fn reset(&mut self) {
        *self = Self::new(self.k, self.g, self.f, self.compensate);
    }

    /// The newest estimate, if warmed up.
    pub fn last(&self) -> Option<Estimate> {
        self.last
    }

    /// [`Estimator::last`] by reference.
    pub fn last_ref(&self) -> Option<&Estimate> {
        self.last.as_ref()
    }

    /// Feeds the camera sample `z` (ball centre, m) taken at `t_s` and returns the newest estimate
    /// (`None` during the warm-up). Samples are assumed 1/f apart.
    pub fn update(&mut self, t_s: f64, z: [f64; 2]) -> Option<Estimate> {
        self.update_ref(t_s, z).copied()
    }

    /// [`Estimator::update`] returning the estimate by reference: the per-tick form.
    #[inline(always)]
    pub fn update_ref(&mut self, t_s: f64, z: [f64; 2]) -> Option<&Estimate> {
        if !(t_s.is_finite() && z[0].is_finite() && z[1].is_finite()) {
            return self.last.as_ref();
        }
        let old = std::mem::replace(&mut self.buf[self.head], z);
        self.head += 1;
        if self.head == WINDOW {
            self.head = 0;
        }
        self.count += 1;
        if self.head == 0 {
            self.sum = self
                .buf
                .iter()
                .fold([0.0; 2], |a, s| [a[0] + s[0], a[1] + s[1]]);
        } else {
            self.sum = [self.sum[0] + z[0] - old[0], self.sum[1] + z[1] - old[1]];
        }
        if self.count < WINDOW {
            return None;
        }
        let sum = self.sum;
        let avg = [sum[0] / WINDOW as f64, sum[1] / WINDOW as f64];
        let prev = self.prev_avg.replace(avg)?;
        // PV Eq. 2: velocity from consecutive filtered positions.
        let v_tilde = [self.f * (avg[0] - prev[0]), self.f * (avg[1] - prev[1])];
        // PV Eq. 4: gravity prediction from the previous frame's initial velocity (started at v_tilde).
        let v_b = match self.v_bar {
            Some(vb) => [vb[0], vb[1] - self.g_step],
            None => v_tilde,
        };
        // PV Eq. 3: correction toward the camera velocity.
        self.v_bar = Some([
            (1.0 - self.k[0]) * v_b[0] + self.k[0] * v_tilde[0],
            (1.0 - self.k[1]) * v_b[1] + self.k[1] * v_tilde[1],
        ]);
        let state = if self.compensate {
            // Back by the 20 ms lag with the curvature bias added back, then ballistically forward to t_n.
            let p_c = [avg[0], avg[1] + self.bias];
            let v_c = [v_b[0], v_b[1] - self.dv_half]; // velocity at t_n - 20 ms
            BallState {
                t_s: t_s - self.lag_p,
                p_m: p_c,
                v_m_per_s: v_c,
            }
            .at(t_s, self.g)
        } else {
            BallState {
                t_s,
                p_m: avg,
                v_m_per_s: v_b,
            }
        };
        let finite = |a: [f64; 2]| a[0].is_finite() && a[1].is_finite();
        if !(finite(state.p_m) && finite(state.v_m_per_s)) {
            // A wild (finite but huge) sample overflowed: keep the last estimate and restart the velocity filter,
            // which recovers once the sample has left the window.
            self.v_bar = None;
            return self.last.as_ref();
        }
        self.last = Some(Estimate {
            state,
            v_b_m_per_s: v_b,
            v_tilde_m_per_s: v_tilde,
        });
        self.last.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    const G: f64 = 9.81;

    fn ball(t: f64) -> BallState {
        BallState {
            t_s: 0.0,
            p_m: [0.45, 1.9],
            v_m_per_s: [0.0, 0.0],
        }
        .at(t, G)
    }

    #[test]
    fn warm_up_is_42_samples() {
        let mut e = Estimator::new([0.01, 0.15], G, 1000.0, true);
        for n in 0..41 {
            assert!(e
                .update(n as f64 * 1e-3, ball(n as f64 * 1e-3).p_m)
                .is_none());
        }
        assert!(e.update(0.041, ball(0.041).p_m).is_some());
    }

    #[test]
    fn eq2_velocity_is_the_velocity_20_5_ms_ago_and_compensation_removes_the_lag() {
        let mut e = Estimator::new([0.01, 0.15], G, 1000.0, true);
        let mut raw = Estimator::new([0.01, 0.15], G, 1000.0, false);
        for n in 0..300 {
            let t = n as f64 * 1e-3;
            let (a, b) = (e.update(t, ball(t).p_m), raw.update(t, ball(t).p_m));
            if let (Some(a), Some(b)) = (a, b) {
                let truth = ball(t);
                assert!((a.v_tilde_m_per_s[1] - ball(t - 0.0205).v_m_per_s[1]).abs() < 1e-9);
                assert!((a.v_b_m_per_s[1] - ball(t - 0.0205).v_m_per_s[1]).abs() < 1e-9);
                assert!((a.state.v_m_per_s[1] - truth.v_m_per_s[1]).abs() < 1e-9);
                assert!((a.state.p_m[1] - truth.p_m[1]).abs() < 1e-9);
                // Uncompensated: 20.5 ms of gravity behind.
                assert!((b.state.v_m_per_s[1] - truth.v_m_per_s[1] - G * 0.0205).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn eq3_gain_pulls_a_wrong_velocity_toward_the_camera_at_rate_k() {
        // Feed a ball moving at constant 1 m/s in x after a wrong start: the error shrinks by (1 - k_x) a frame.
        let mut e = Estimator::new([0.01, 0.15], 0.0, 1000.0, false);
        let z = |t: f64| [1.0 * t, 0.0];
        for n in 0..42 {
            e.update(n as f64 * 1e-3, z(n as f64 * 1e-3));
        }
        e.v_bar = Some([0.0, 0.0]);
        let mut err_prev = 1.0;
        for n in 42..60 {
            let est = e.update(n as f64 * 1e-3, z(n as f64 * 1e-3)).unwrap();
            let err = 1.0 - est.v_b_m_per_s[0];
            assert!(
                (err - err_prev * if n == 42 { 1.0 } else { 0.99 }).abs() < 1e-9,
                "n {n}: {err} vs {err_prev}"
            );
            err_prev = err;
        }
    }

    #[test]
    fn a_non_finite_sample_is_skipped() {
        let mut e = Estimator::new([0.01, 0.15], G, 1000.0, true);
        for n in 0..50 {
            e.update(n as f64 * 1e-3, ball(n as f64 * 1e-3).p_m);
        }
        let before = e.last();
        assert_eq!(e.update(0.05, [f64::NAN, 1.0]), before);
        assert_eq!(e.update(f64::INFINITY, [0.0, 1.0]), before);
    }
}
