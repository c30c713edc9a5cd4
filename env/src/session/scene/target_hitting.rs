//! A target-hitting trial's scene from the handle velocity the env records every tick: the handle's path is
//! replayed through VT Eq. 1 and the teaching PID, the ball's flight is closed form (VT Eq. 2).

use super::{stride, SceneSample, TrialScene, FLIGHT_SAMPLES, SCENE_SAMPLES};
use crate::session::TrialInfo;
use crate::target_hitting::{
    ball_at, ground_time, HandleState, Manipulandum, MinJerkReference, Outcome, Pid, PidGains,
    TaskConfig, TrialResult, THETA_PER_X,
};
use crate::Result;

/// The last trial's scene (no scratch: the env's velocity buffer is the trace).
#[derive(Debug, Clone, Default)]
pub struct TargetHittingRecorder {
    /// The last trial's scene.
    pub last: Option<TrialScene>,
}

/// A sample to take: at tick `tick`, the ball before contact (`None`) or `Some(tau)` virtual s into the return.
type Request = (usize, Option<f64>);

impl TargetHittingRecorder {
    /// Reduces the trial `result` (time scale `c`, handle velocity `v` every tick, teaching `(reference,
    /// gains)` if the robot helped) to its scene.
    pub fn finish(
        &mut self,
        cfg: &TaskConfig,
        c: f64,
        teaching: TeachingRef<'_>,
        v: &[f64],
        result: &TrialResult,
        info: &TrialInfo,
    ) -> Result<()> {
        let mut scene = TrialScene::new(*info, cfg.target_m);
        let last_tick = v.len().saturating_sub(1);
        let contact = result.outcome.contact().copied();
        let before = result.contact_sample.unwrap_or(last_tick).min(last_tick);
        let mut requests: [Request; SCENE_SAMPLES] = [(0, None); SCENE_SAMPLES];
        let mut n = 0;
        let step = stride(before + 1, SCENE_SAMPLES - FLIGHT_SAMPLES);
        for k in (0..=before)
            .step_by(step)
            .chain((before % step != 0).then_some(before))
        {
            requests[n] = (k, None);
            n += 1;
        }
        // The return flight, from a throw at the contact with the ball's outgoing velocity.
        let flight = contact.map(|k| TaskConfig {
            ball_start_m: k.ball_m,
            ball_velocity_m_per_s: k.ball_out_m_per_s,
            ..*cfg
        });
        let mut flight_end = 0.0;
        if let (Some(k), Some(f)) = (contact, flight.as_ref()) {
            let u = k.ball_out_m_per_s[0];
            let to_wall = (cfg.target_m[0] - cfg.r_b_m - k.ball_m[0]) / u;
            flight_end = match result.outcome {
                Outcome::Hit { .. } if u > 0.0 => to_wall,
                _ => ground_time(f),
            };
            scene.flight_from = Some(n);
            for j in 1..=FLIGHT_SAMPLES.min(SCENE_SAMPLES - n) {
                let tau = flight_end * j as f64 / FLIGHT_SAMPLES as f64;
                let tick = ((k.t_c_s + tau / c) / cfg.dt_s).round() as usize;
                requests[n] = (tick.clamp(before, last_tick), Some(tau));
                n += 1;
            }
        }
        let handle = Manipulandum::new(cfg)?;
        let mut pid = match teaching {
            Some((r, gains)) => Some((r, Pid::new(gains, cfg.dt_s)?)),
            None => None,
        };
        let nu_ground = ground_time(cfg);
        let mut s = HandleState::default();
        let mut next = 0;
        for k in 0..=last_tick {
            let t = k as f64 * cfg.dt_s;
            let force = pid.as_mut().map_or(0.0, |(r, p)| p.force(r.state(t), s));
            while next < n && requests[next].0 == k {
                let ball_m = match (requests[next].1, flight.as_ref()) {
                    (Some(tau), Some(f)) => ball_at(f, tau).0,
                    _ => ball_at(cfg, (c * t - cfg.release_s).clamp(0.0, nu_ground)).0,
                };
                scene.push(SceneSample {
                    t_s: t,
                    ball_m,
                    tool: [s.x_m, THETA_PER_X * s.x_m],
                    force_n: [force, 0.0],
                });
                next += 1;
            }
            if next == n {
                break;
            }
            if let Some(&v_next) = v.get(k + 1) {
                s = handle.step(s, handle.force_for_velocity(s.v_m_per_s, v_next));
            }
        }
        if let (Outcome::Hit { .. }, Some(f)) = (result.outcome, flight.as_ref()) {
            scene.end_m = Some(ball_at(f, flight_end).0);
        }
        self.last = Some(scene);
        Ok(())
    }
}

/// The teaching of a trial as the recorder takes it.
pub type TeachingRef<'a> = Option<(&'a MinJerkReference, PidGains)>;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::{Action, TrialKind};
    use crate::session::{Env, TargetHittingEnv, TargetHittingEnvConfig};

    #[test]
    fn a_coached_trial_is_traced_with_its_teaching_force_and_the_handle_replayed() {
        let mut env = TargetHittingEnv::new(TargetHittingEnvConfig::default()).unwrap();
        env.record_scenes(true);
        env.reset(1);
        let mut last = None;
        for _ in 0..12 {
            let step = env.step(Action { alpha: 0.8, c: 1.0 }).unwrap();
            if step.info.kind == TrialKind::Coached {
                last = env.scene().last;
                break;
            }
        }
        let s = last.expect("a coached trial in the first 12");
        assert!(s.len > 40 && s.len <= SCENE_SAMPLES, "{}", s.len);
        assert!(s.samples().iter().any(|p| p.force_n[0].abs() > 0.1));
        let start = s.samples()[0];
        assert_eq!(
            (start.tool, start.ball_m),
            ([0.0, 0.0], TaskConfig::default().ball_start_m)
        );
        assert!(s.samples().windows(2).all(|w| w[1].t_s >= w[0].t_s));
        if s.info.hit {
            let end = s.end_m.unwrap();
            assert!((end[1] - 1.0).abs() - s.info.error_m.unwrap() < 1e-6);
        }
    }
}
