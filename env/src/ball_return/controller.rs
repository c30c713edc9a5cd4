//! The per-tick guidance controller the rig runs: measurement in (camera sample, device position), force command out.

use super::config::{BallReturnConfig, ForceLawConfig, DT_S};
use super::devices::Teleop;
use super::estimator::{Estimate, Estimator};
use super::force_law::{blend, guidance_force};
use super::physics::BallState;
use super::planner::{Plan, Planner, PlannerParams};
use crate::error::{in_range, Compact, Result};

/// Largest distance of an apex target from x = 0, m: 2, the box the fall points may take.
pub const MAX_TARGET_X_M: f64 = 2.0;

/// Highest apex target, m: 4 (about twice the 1.9 m fall height).
pub const MAX_TARGET_Y_M: f64 = 4.0;

/// One tick's sensor readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Time of the readings, s since the ball's release (the camera frame's timestamp).
    pub t_s: f64,
    /// The camera's ball-centre sample, m; `None` if the frame has no ball. Non-finite values count as none.
    pub ball_m: Option<[f64; 2]>,
    /// The Touch stylus position, device frame (origin at its home), m.
    pub device_m: [f64; 2],
}

/// One tick's output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Force to render on the Touch, N per axis, always finite and within the peak (PV Eq. 16).
    pub force_n: [f64; 2],
    /// The operator's racket command p_r (teleoperation of the measured device position), m.
    pub operator_racket_m: [f64; 2],
    /// The ideal racket position p_i (PV Eqs. 12/14), m; `None` before vision starts.
    pub ideal_racket_m: Option<[f64; 2]>,
    /// The ideal stylus position (p_i mapped back to the device), m.
    pub ideal_device_m: Option<[f64; 2]>,
    /// The guided command p_t (PV Eq. 15), m; equals p_r when there is no plan.
    pub guided_racket_m: [f64; 2],
    /// The estimator's ball state at this tick, if warmed up.
    pub ball_estimate: Option<BallState>,
    /// The plan in force.
    pub plan: Option<Plan>,
}

/// Estimator -> planner -> blend -> force law, one call per 1 kHz tick; fixed size, no allocation, no I/O.
#[derive(Debug, Clone, Copy)]
pub struct Controller {
    estimator: Estimator,
    planner: Planner,
    teleop: Teleop,
    law: ForceLawConfig,
    alpha: f64,
    g: f64,
}

impl Controller {
    /// A controller for one trial toward `target_m` with assist ratio `alpha` (0 <= alpha <= 1).
    /// `cfg` is validated here. The target must lie in the scene: `-2 <= x <= 2` m (the box the fall points
    /// may take) and above the hit height up to `y <= 4` m (the PV paper's targets are 0.3 or 0.7 m by 1.2 or
    /// 1.6 m, under a 1.9 m fall height).
    pub fn new(cfg: &BallReturnConfig, target_m: [f64; 2], alpha: f64) -> Result<Self> {
        cfg.validate()?;
        in_range("alpha", alpha, 0.0, 1.0)?;
        in_range("target_x", target_m[0], -MAX_TARGET_X_M, MAX_TARGET_X_M)?;
        crate::error::finite("target_y", target_m[1])?;
        if target_m[1] <= cfg.planner.y_h_m || target_m[1] > MAX_TARGET_Y_M {
            return Err(crate::Error::OutOfRange {
                name: "target_y",
                value: target_m[1],
                expected: format!(
                    "the hit height y_h = {} m < target_y <= {MAX_TARGET_Y_M} m",
                    Compact(cfg.planner.y_h_m)
                ),
            });
        }
        let g = cfg.g_eff();
        let e = &cfg.estimator;
        Ok(Self {
            estimator: Estimator::new([e.k_x, e.k_y], g, 1.0 / DT_S, e.compensate_latency),
            planner: Planner::new(PlannerParams::new(cfg, target_m)),
            teleop: Teleop {
                scale: cfg.devices.scale,
                racket_home_m: cfg.scene.racket_start_m,
            },
            law: cfg.force,
            alpha,
            g,
        })
    }

    /// Ready for a new ball (keeps target and alpha).
    pub fn reset(&mut self) {
        self.estimator.reset();
        self.planner.reset();
    }

    /// Sets the assist ratio (0 <= alpha <= 1).
    pub fn set_alpha(&mut self, alpha: f64) -> Result<()> {
        self.alpha = in_range("alpha", alpha, 0.0, 1.0)?;
        Ok(())
    }

    /// The assist ratio alpha.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The teleoperation mapping in use.
    pub fn teleop(&self) -> &Teleop {
        &self.teleop
    }

    /// The newest estimate.
    pub fn estimate(&self) -> Option<Estimate> {
        self.estimator.last()
    }

    /// One tick. Never panics; the force is finite and within the peak for any input. A non-finite time gives
    /// zero force and leaves the state untouched; a non-finite device position gives zero force.
    pub fn tick(&mut self, m: &Measurement) -> Command {
        let s = self.advance(m);
        Command {
            force_n: s.force_n,
            operator_racket_m: s.operator_racket_m,
            ideal_racket_m: s.ideal_racket_m,
            ideal_device_m: s.ideal_device_m,
            guided_racket_m: s.guided_racket_m,
            ball_estimate: s.ball_estimate,
            plan: if s.planned {
                self.plan().copied()
            } else {
                None
            },
        }
    }

    /// [`Controller::tick`] without copying the plan into the output (read it with [`Controller::plan`]):
    /// the per-tick form the simulated trial and the rig both run.
    #[inline]
    pub fn advance(&mut self, m: &Measurement) -> TickOut {
        let p_r = self.teleop.to_racket(m.device_m);
        let mut out = TickOut {
            force_n: [0.0; 2],
            operator_racket_m: p_r,
            ideal_racket_m: None,
            ideal_device_m: None,
            guided_racket_m: p_r,
            ball_estimate: None,
            planned: false,
        };
        if !m.t_s.is_finite() {
            return out;
        }
        let ball = match m.ball_m {
            Some(z) => self.estimator.update_ref(m.t_s, z),
            None => self.estimator.last_ref(),
        }
        .map(|e| e.predict(m.t_s, self.g));
        let plan = self.planner.update(m.t_s, ball, p_r);
        out.ball_estimate = ball;
        if let Some(plan) = plan {
            out.planned = true;
            let p_i = plan.racket_at(m.t_s);
            if p_i[0].is_finite() && p_i[1].is_finite() {
                out.ideal_racket_m = Some(p_i);
                out.ideal_device_m = Some(self.teleop.to_device(p_i));
                out.guided_racket_m = blend(p_r, p_i, self.alpha);
                out.force_n = guidance_force(&self.law, p_r, p_i, self.alpha);
            }
        }
        out
    }

    /// The plan in force (the newest), if any.
    pub fn plan(&self) -> Option<&Plan> {
        self.planner.newest()
    }
}

/// One tick's output without the plan: [`Command`] less its `plan` field, which [`Controller::plan`] reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickOut {
    /// Force to render on the Touch, N per axis (see [`Command::force_n`]).
    pub force_n: [f64; 2],
    /// The operator's racket command p_r, m.
    pub operator_racket_m: [f64; 2],
    /// The ideal racket position p_i (PV Eqs. 12/14), m; `None` before vision starts.
    pub ideal_racket_m: Option<[f64; 2]>,
    /// The ideal stylus position, m.
    pub ideal_device_m: Option<[f64; 2]>,
    /// The guided command p_t (PV Eq. 15), m.
    pub guided_racket_m: [f64; 2],
    /// The estimator's ball state at this tick, if warmed up.
    pub ball_estimate: Option<BallState>,
    /// Whether a plan is in force this tick ([`Command::plan`] is `Some`).
    pub planned: bool,
}

#[cfg(test)]
mod tests {
    use super::super::estimator::WINDOW;
    use super::*;

    #[test]
    fn bad_alpha_and_target_are_errors_naming_them() {
        let cfg = BallReturnConfig::default();
        assert!(Controller::new(&cfg, [0.3, 1.2], 1.5)
            .unwrap_err()
            .to_string()
            .contains("alpha"));
        assert!(Controller::new(&cfg, [f64::NAN, 1.2], 0.5)
            .unwrap_err()
            .to_string()
            .contains("target_x"));
        assert!(Controller::new(&cfg, [0.3, 0.5], 0.5)
            .unwrap_err()
            .to_string()
            .contains("target"));
    }

    #[test]
    fn absurd_target_coordinates_are_refused() {
        // Regression: `trial --target 1e300,1e300` ran and printed a miss with 1e133-metre offsets.
        let cfg = BallReturnConfig::default();
        let e = Controller::new(&cfg, [1e300, 1e300], 0.5)
            .unwrap_err()
            .to_string();
        assert_eq!(e, "target_x = 1e300 is out of range: -2 <= target_x <= 2");
        let e = Controller::new(&cfg, [0.3, 1e300], 0.5)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "target_y = 1e300 is out of range: the hit height y_h = 0.9 m < target_y <= 4 m"
        );
        for t in [[0.3, 1.2], [0.7, 1.6], [-2.0, 4.0]] {
            Controller::new(&cfg, t, 0.5).unwrap();
        }
        let mut c = Controller::new(&cfg, [0.3, 1.2], 0.5).unwrap();
        assert!(c.set_alpha(f64::NAN).is_err());
        assert_eq!(c.alpha(), 0.5);
    }

    #[test]
    fn no_force_before_vision_starts_then_a_plan() {
        let cfg = BallReturnConfig::default();
        let mut c = Controller::new(&cfg, [0.3, 1.2], 0.5).unwrap();
        let g = cfg.g_eff();
        let ball = BallState {
            t_s: 0.0,
            p_m: [0.45, 1.9],
            v_m_per_s: [0.0; 2],
        };
        for n in 0..60 {
            let t = n as f64 * DT_S;
            let cmd = c.tick(&Measurement {
                t_s: t,
                ball_m: Some(ball.at(t, g).p_m),
                device_m: [0.0; 2],
            });
            if n < 41 {
                assert_eq!(cmd.force_n, [0.0; 2]);
                assert!(cmd.plan.is_none());
            } else {
                assert!(cmd.plan.is_some() && cmd.ideal_racket_m.is_some());
            }
        }
    }

    /// The straightforward tick, written from the equations with every constant computed on the spot (PV
    /// Eqs. 2-4 on a plain sample history, [`super::super::planner::plan`], PV Eqs. 15-16): the reference the
    /// optimised [`Controller::tick`] must match bit for bit (EnvPool-style parity).
    struct Reference {
        cfg: BallReturnConfig,
        target: [f64; 2],
        alpha: f64,
        history: Vec<[f64; 2]>,
        sum: [f64; 2],
        prev_avg: Option<[f64; 2]>,
        v_bar: Option<[f64; 2]>,
        start: Option<(f64, [f64; 2])>,
        plan: Option<Plan>,
    }

    impl Reference {
        fn tick(&mut self, t: f64, z: [f64; 2], device: [f64; 2]) -> ([f64; 2], Option<Plan>) {
            use super::super::planner::plan;
            let (g, f) = (self.cfg.g_eff(), 1.0 / DT_S);
            let scale = self.cfg.devices.scale;
            let home = self.cfg.scene.racket_start_m;
            let p_r = [home[0] + scale * device[0], home[1] + scale * device[1]];
            // The running sum, re-added from scratch each time the window starts over (as the estimator does).
            self.history.push(z);
            let n = self.history.len();
            self.sum = if n % WINDOW == 0 {
                self.history[n - WINDOW..]
                    .iter()
                    .fold([0.0; 2], |a, s| [a[0] + s[0], a[1] + s[1]])
            } else {
                let old = if n > WINDOW {
                    self.history[n - 1 - WINDOW]
                } else {
                    [0.0; 2]
                };
                [self.sum[0] + z[0] - old[0], self.sum[1] + z[1] - old[1]]
            };
            let mut ball = None;
            if n >= WINDOW {
                let avg = [self.sum[0] / WINDOW as f64, self.sum[1] / WINDOW as f64];
                if let Some(prev) = self.prev_avg.replace(avg) {
                    let v_tilde = [f * (avg[0] - prev[0]), f * (avg[1] - prev[1])];
                    let v_b = match self.v_bar {
                        Some(vb) => [vb[0], vb[1] - g / f],
                        None => v_tilde,
                    };
                    let k = [self.cfg.estimator.k_x, self.cfg.estimator.k_y];
                    self.v_bar = Some([
                        (1.0 - k[0]) * v_b[0] + k[0] * v_tilde[0],
                        (1.0 - k[1]) * v_b[1] + k[1] * v_tilde[1],
                    ]);
                    let dt = 1.0 / f;
                    let lag_p = (WINDOW / 2) as f64 * dt;
                    let lag_v = lag_p + 0.5 * dt;
                    let state = BallState {
                        t_s: t - lag_p,
                        p_m: [avg[0], avg[1] + 0.5 * g * 140.0 * dt * dt],
                        v_m_per_s: [v_b[0], v_b[1] - g * (lag_v - lag_p)],
                    }
                    .at(t, g);
                    ball = Some(state.at(t, g));
                }
            }
            if self.plan.is_some_and(|p| t >= p.t_2) {
                return (self.force(p_r, t), self.plan);
            }
            if let Some(ball) = ball {
                let (t_0, p_0) = *self.start.get_or_insert((t, p_r));
                let pp = PlannerParams::new(&self.cfg, self.target);
                if let Some(p) = plan(&pp, &ball, t_0, p_0) {
                    self.plan = Some(p);
                }
            }
            (self.force(p_r, t), self.plan)
        }

        fn force(&self, p_r: [f64; 2], t: f64) -> [f64; 2] {
            let Some(p) = self.plan else { return [0.0; 2] };
            let p_i = p.racket_at(t);
            let p_t = [
                (1.0 - self.alpha) * p_r[0] + self.alpha * p_i[0],
                (1.0 - self.alpha) * p_r[1] + self.alpha * p_i[1],
            ];
            let law = self.cfg.force;
            let spline = |d: f64| {
                let u = (d.abs() / law.d_sat_m).min(1.0);
                (law.f_peak_n * (1.5 * u - 0.5 * u * u * u))
                    .min(law.f_peak_n)
                    .copysign(d)
            };
            [spline(p_t[0] - p_r[0]), spline(p_t[1] - p_r[1])]
        }
    }

    #[test]
    fn the_optimised_tick_matches_the_straightforward_reference_bit_for_bit() {
        use crate::rng::{stream, Purpose};
        use rand_distr::{Distribution, Normal};
        let cfg = BallReturnConfig::default();
        let g = cfg.g_eff();
        let noise = Normal::new(0.0, cfg.camera.noise_m).unwrap();
        for (trial, (fall_x, target, alpha)) in [
            (0.45, [0.3, 1.2], 0.5),
            (0.55, [0.7, 1.6], 1.0),
            (0.55, [0.3, 1.6], 0.2),
        ]
        .into_iter()
        .enumerate()
        {
            let mut rng = stream(7, 0, trial as u64, Purpose::Camera);
            let mut fast = Controller::new(&cfg, target, alpha).unwrap();
            let mut slow = Reference {
                cfg,
                target,
                alpha,
                history: Vec::new(),
                sum: [0.0; 2],
                prev_avg: None,
                v_bar: None,
                start: None,
                plan: None,
            };
            let ball0 = BallState {
                t_s: 0.0,
                p_m: [fall_x, 1.9],
                v_m_per_s: [0.0; 2],
            };
            let mut planned = 0;
            for n in 0..600 {
                let t = n as f64 * DT_S;
                let b = ball0.at(t, g).p_m;
                let z = [b[0] + noise.sample(&mut rng), b[1] + noise.sample(&mut rng)];
                // A stylus drifting about its home, so the force law sees a range of gaps.
                let device = [
                    0.004 * (n as f64 * 0.01).sin(),
                    -0.003 * (n as f64 * 0.013).cos(),
                ];
                let cmd = fast.tick(&Measurement {
                    t_s: t,
                    ball_m: Some(z),
                    device_m: device,
                });
                let (force, plan) = slow.tick(t, z, device);
                assert_eq!(
                    cmd.force_n.map(f64::to_bits),
                    force.map(f64::to_bits),
                    "tick {n}"
                );
                assert_eq!(cmd.plan, plan, "tick {n}");
                planned += usize::from(plan.is_some());
            }
            assert!(planned > 400, "{planned} ticks with a plan");
        }
    }

    mod properties {
        use super::super::*;
        use proptest::prelude::*;

        fn any_f64() -> impl Strategy<Value = f64> {
            prop_oneof![
                Just(f64::NAN),
                Just(f64::INFINITY),
                Just(f64::NEG_INFINITY),
                -5.0..5.0f64,
                proptest::num::f64::ANY,
            ]
        }

        proptest! {
            /// The whole tick (estimator, planner, blend, force law) after a normal warm-up, then fed arbitrary
            /// ball samples (positions implying any velocities), device positions and times, at any valid alpha.
            #[test]
            fn tick_force_is_finite_and_within_the_peak_for_any_measurement(
                alpha in 0.0..=1.0f64,
                junk in proptest::collection::vec(([any_f64(), any_f64()], [any_f64(), any_f64()], any_f64(), any::<bool>()), 1..40)
            ) {
                let cfg = BallReturnConfig::default();
                let mut c = Controller::new(&cfg, [0.7, 1.6], alpha).unwrap();
                let g = cfg.g_eff();
                let ball = BallState { t_s: 0.0, p_m: [0.55, 1.9], v_m_per_s: [0.0; 2] };
                for n in 0..100 {
                    let t = n as f64 * DT_S;
                    c.tick(&Measurement { t_s: t, ball_m: Some(ball.at(t, g).p_m), device_m: [0.0; 2] });
                }
                for (k, (z, dev, dt, seen)) in junk.into_iter().enumerate() {
                    let t = if dt.is_finite() { 0.1 + k as f64 * DT_S + dt } else { dt };
                    let cmd = c.tick(&Measurement { t_s: t, ball_m: seen.then_some(z), device_m: dev });
                    for f in cmd.force_n {
                        prop_assert!(f.is_finite() && f.abs() <= cfg.force.f_peak_n, "force {f}");
                    }
                }
            }
        }
    }
}
