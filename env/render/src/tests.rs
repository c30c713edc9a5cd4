//! The frame: its size, determinism, a scene at reset, labels and the action drawn.

use super::*;
use coachgym_env::session::{Action, AnyEnv, Env, EnvOptions, Task, TrialKind};

fn env(task: Task) -> (AnyEnv, SessionLog) {
    let mut env = AnyEnv::new(&EnvOptions::new(task)).unwrap();
    env.record_scenes(true);
    let log = SessionLog::new(env.protocol(), env.action_space());
    (env, log)
}

/// The frame after `trials` trials with `action` on learner (1, 0).
fn frame(task: Task, trials: usize, action: Action) -> Vec<u8> {
    let (mut env, mut log) = env(task);
    env.reset(1);
    for _ in 0..trials {
        let step = env.step(action).unwrap();
        log.record(&step.info);
    }
    draw(&env.scene(), &log).unwrap()
}

/// Pixels inside the box that differ from `background`.
fn inked(frame: &[u8], (a, b): (Px, Px), background: plotters::style::RGBColor) -> usize {
    let bg = [background.0, background.1, background.2];
    let mut n = 0;
    for y in a.1.max(0) as usize..(b.1 as usize).min(HEIGHT) {
        for x in a.0.max(0) as usize..(b.0 as usize).min(WIDTH) {
            let i = 3 * (y * WIDTH + x);
            n += usize::from(frame[i..i + 3] != bg);
        }
    }
    n
}

/// Pixels where two frames differ inside a box.
fn differ(f: &[u8], g: &[u8], (a, b): (Px, Px)) -> usize {
    (a.1 as usize..b.1 as usize)
        .flat_map(|y| (a.0 as usize..b.0 as usize).map(move |x| 3 * (y * WIDTH + x)))
        .filter(|&i| f[i..i + 3] != g[i..i + 3])
        .count()
}

#[test]
fn a_frame_is_height_by_width_rgb_and_the_same_for_the_same_seed() {
    for task in [Task::BallReturn, Task::TargetHitting] {
        let a = frame(task, 3, Action { alpha: 0.5, c: 1.0 });
        assert_eq!(a.len(), HEIGHT * WIDTH * 3);
        assert_eq!(a, frame(task, 3, Action { alpha: 0.5, c: 1.0 }));
    }
}

#[test]
fn the_reset_frame_shows_the_scene_and_its_labels() {
    for task in [Task::BallReturn, Task::TargetHitting] {
        let f = frame(task, 0, Action::UNASSISTED);
        // The stage (grid or court, targets, racket, ball) covers a real share of the scene box.
        let scene = inked(&f, SCENE_BOX, colour::PAPER);
        assert!(scene > 4_000, "{task:?}: {scene} px drawn in the scene");
        // Text in the label column's title rows and in the progress strip's header.
        assert!(inked(&f, ((400, 0), (600, 40)), colour::PANEL) > 300);
        assert!(inked(&f, ((0, 302), (600, 322)), colour::PANEL) > 300);
    }
}

#[test]
fn the_action_is_drawn_in_its_gauges_and_the_scene() {
    // Trials 0-3 of the PV protocol are unassisted; a protocol of coached trials applies the action at once.
    for task in [Task::BallReturn, Task::TargetHitting] {
        let run = |alpha: f64| {
            let mut options = EnvOptions::new(task);
            options.protocol = Some(coachgym_env::session::Protocol {
                segments: vec![
                    coachgym_env::session::Segment {
                        kind: TrialKind::Coached,
                        trials: 2,
                    },
                    coachgym_env::session::Segment {
                        kind: TrialKind::Test,
                        trials: 1,
                    },
                ],
            });
            let mut env = AnyEnv::new(&options).unwrap();
            env.record_scenes(true);
            let mut log = SessionLog::new(env.protocol(), env.action_space());
            env.reset(1);
            let step = env.step(Action { alpha, c: 1.0 }).unwrap();
            log.record(&step.info);
            draw(&env.scene(), &log).unwrap()
        };
        let (low, high) = (run(0.1), run(0.9));
        // The alpha gauge and its text (rows 64-88 of the label column) differ, and so does the scene.
        assert!(differ(&low, &high, ((400, 64), (600, 88))) > 50, "{task:?}");
        assert!(differ(&low, &high, SCENE_BOX) > 50, "{task:?}");
    }
}

#[test]
fn the_progress_strip_grows_with_the_trials_done() {
    let before = frame(Task::TargetHitting, 1, Action::UNASSISTED);
    let after = frame(Task::TargetHitting, 20, Action::UNASSISTED);
    let strip = ((10, 326), (590, 378));
    assert!(inked(&after, strip, colour::PANEL) > inked(&before, strip, colour::PANEL) + 50);
}

#[test]
fn the_session_log_round_trips_through_json() {
    let (mut env, mut log) = env(Task::BallReturn);
    env.reset(2);
    log.record(&env.step(Action::UNASSISTED).unwrap().info);
    let text = serde_json::to_string(&log).unwrap();
    assert_eq!(serde_json::from_str::<SessionLog>(&text).unwrap(), log);
}
