//! Writes one frame per task to `docs/render-<task>.png` (the README's pictures): learner (1, 0) after a
//! few trials, the last of them coached with `alpha = 0.6`, `c = 0.8`.
//!
//! `cargo run --release -p coachgym-render --example frames`

use coachgym_env::session::{Action, AnyEnv, Env, EnvOptions, Task, TrialKind};
use coachgym_render::{draw, SessionLog, HEIGHT, WIDTH};
use plotters::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for task in [Task::BallReturn, Task::TargetHitting] {
        let mut env = AnyEnv::new(&EnvOptions::new(task))?;
        env.record_scenes(true);
        let mut log = SessionLog::new(env.protocol(), env.action_space());
        env.reset(1);
        let action = Action { alpha: 0.6, c: 0.8 };
        loop {
            let step = env.step(action)?;
            log.record(&step.info);
            let coached = step.info.kind == TrialKind::Coached;
            if coached && step.info.trial >= 8 {
                break;
            }
        }
        let pixels = draw(&env.scene(), &log)?;
        let path = format!("docs/render-{}.png", task.name());
        let root = BitMapBackend::new(&path, (WIDTH as u32, HEIGHT as u32)).into_drawing_area();
        let frame = plotters::element::BitMapElement::with_owned_buffer(
            (0, 0),
            (WIDTH as u32, HEIGHT as u32),
            pixels,
        )
        .ok_or("frame size")?;
        root.draw(&frame)?;
        root.present()?;
        println!("{path}");
    }
    Ok(())
}
