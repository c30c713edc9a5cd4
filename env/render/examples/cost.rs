//! What rendering costs: trials per second with scene recording off and on, and milliseconds per frame, for
//! learners (s, 0) of seeds 1, 2, 3 and 11, 22, 33 (wall clock: noisy on a loaded machine).
//!
//! `cargo run --release -p coachgym-render --example cost`

use coachgym_env::session::{Action, AnyEnv, Env, EnvOptions, Task};
use coachgym_render::{draw, SessionLog};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let action = Action { alpha: 0.5, c: 0.9 };
    for task in [Task::BallReturn, Task::TargetHitting] {
        for seeds in [[1, 2, 3], [11, 22, 33]] {
            let mut per_trial = [0.0; 2];
            let mut frame_ms = 0.0;
            let mut frames = 0;
            for (i, record) in [false, true].into_iter().enumerate() {
                let mut trials = 0;
                let start = Instant::now();
                for seed in seeds {
                    let mut env = AnyEnv::new(&EnvOptions::new(task))?;
                    env.record_scenes(record);
                    let mut log = SessionLog::new(env.protocol(), env.action_space());
                    env.reset(seed);
                    for _ in 0..env.protocol().len() {
                        let step = env.step(action)?;
                        log.record(&step.info);
                        trials += 1;
                    }
                    if record {
                        let t = Instant::now();
                        for _ in 0..10 {
                            std::hint::black_box(draw(&env.scene(), &log)?);
                        }
                        frame_ms += t.elapsed().as_secs_f64() * 1e3;
                        frames += 10;
                    }
                }
                let drawing = if record { frame_ms / 1e3 } else { 0.0 };
                per_trial[i] = (start.elapsed().as_secs_f64() - drawing) / trials as f64 * 1e6;
            }
            println!(
                "{} seeds {seeds:?}: {:.0} us/trial recording off, {:.0} us/trial on ({:+.1}%), {:.1} ms/frame",
                task.name(),
                per_trial[0],
                per_trial[1],
                100.0 * (per_trial[1] / per_trial[0] - 1.0),
                frame_ms / frames as f64
            );
        }
    }
    Ok(())
}
