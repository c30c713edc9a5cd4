//! A ball-return trial's scene from the trial loop's own per-tick trace, decimated after the trial.

use super::{stride, SceneSample, TrialScene, FLIGHT_SAMPLES, SCENE_SAMPLES};
use crate::ball_return::config::{BallReturnConfig, DT_S};
use crate::ball_return::physics::BallState;
use crate::ball_return::{Outcome, TickTrace, TrialOutcome};
use crate::session::TrialInfo;

/// The scratch trace of the longest trial and the last trial's scene.
#[derive(Debug, Clone)]
pub struct BallReturnRecorder {
    ticks: Vec<TickTrace>,
    /// The last trial's scene.
    pub last: Option<TrialScene>,
}

impl BallReturnRecorder {
    /// A recorder for trials run with time scales down to `c_min` (the longest trial, `t_max / c_min`).
    pub fn new(task: &BallReturnConfig, c_min: f64) -> Self {
        let longest = BallReturnConfig { c: c_min, ..*task };
        let n = (longest.t_max_s() / DT_S).ceil() as usize + 1;
        Self {
            ticks: vec![TickTrace::default(); n],
            last: None,
        }
    }

    /// The buffer the trial loop fills, one entry a tick.
    pub fn trace(&mut self) -> &mut [TickTrace] {
        &mut self.ticks
    }

    /// Reduces the trace of the trial `out` (run with `task`, for `info`) to its scene.
    pub fn finish(
        &mut self,
        task: &BallReturnConfig,
        target_m: [f64; 2],
        out: &TrialOutcome,
        info: &TrialInfo,
    ) {
        let mut scene = TrialScene::new(*info, target_m);
        let traced = &self.ticks[..out.traced];
        let step = stride(traced.len(), SCENE_SAMPLES - FLIGHT_SAMPLES);
        let sample = |t: &TickTrace| SceneSample {
            t_s: t.t_s,
            ball_m: t.ball_m,
            tool: t.racket_m,
            force_n: t.force_n,
        };
        for t in traced.iter().step_by(step) {
            scene.push(sample(t));
        }
        if let Some(t) = traced.last().filter(|_| (traced.len() - 1) % step != 0) {
            scene.push(sample(t));
        }
        if let (Outcome::Hit(hit), Some(c)) = (out.outcome, out.contact) {
            let g = task.g_eff();
            let ball = BallState {
                t_s: c.t_s,
                p_m: c.ball_m,
                v_m_per_s: hit.v_out_m_per_s,
            };
            let rise = (hit.v_out_m_per_s[1] / g).max(0.0);
            scene.flight_from = Some(scene.len);
            for j in 1..=FLIGHT_SAMPLES {
                let t = c.t_s + rise * j as f64 / FLIGHT_SAMPLES as f64;
                scene.push(SceneSample {
                    t_s: t,
                    ball_m: ball.at(t, g).p_m,
                    tool: c.racket_m,
                    force_n: [0.0; 2],
                });
            }
            scene.end_m = Some(hit.apex_m);
        }
        self.last = Some(scene);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ball_return::operator::IdealOperator;
    use crate::ball_return::{run_trial, TrialSetup};
    use crate::rng::{stream, Purpose};
    use crate::session::{TrialInfo, TrialKind};

    #[test]
    fn an_ideal_hit_is_traced_from_release_to_the_apex() {
        let task = BallReturnConfig::default();
        let mut rec = BallReturnRecorder::new(&task, 0.5);
        let setup = TrialSetup::default();
        let mut rng = stream(0, 0, 0, Purpose::Camera);
        let out = run_trial(&task, &setup, &mut IdealOperator, &mut rng, rec.trace()).unwrap();
        let info = TrialInfo {
            trial: 0,
            kind: TrialKind::Coached,
            alpha: 0.5,
            c: 1.0,
            hit: true,
            error_m: out.error_m(),
            score: 1.0,
            skill: [0.0; 2],
            skill_error: [0.0; 2],
            timing_error_s: 0.0,
            velocity_rmse_m_per_s: f64::NAN,
            max_force_n: out.max_force_n,
            ticks: out.ticks,
        };
        rec.finish(&task, setup.target_m, &out, &info);
        let s = rec.last.unwrap();
        assert!(
            s.len <= SCENE_SAMPLES && s.len > FLIGHT_SAMPLES + 20,
            "{}",
            s.len
        );
        let first = s.samples()[0];
        assert_eq!(first.ball_m, [setup.fall_x_m, task.scene.fall_height_m]);
        assert_eq!(first.tool, task.scene.racket_start_m);
        let apex = s.samples()[s.len - 1].ball_m;
        let end = s.end_m.unwrap();
        assert!((apex[0] - end[0]).abs() < 1e-9 && (apex[1] - end[1]).abs() < 1e-9);
        // The ideal operator lands on the target; times increase along the path.
        assert!((end[0] - setup.target_m[0]).hypot(end[1] - setup.target_m[1]) < 0.01);
        assert!(s.samples().windows(2).all(|w| w[1].t_s > w[0].t_s));
        assert!(s.samples().iter().any(|p| p.force_n != [0.0; 2]));
    }
}
