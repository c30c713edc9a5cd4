//! Criterion benchmarks of the simulation at three grains, for both tasks: one tick of the controller the rig
//! runs, one trial of a session (env step), one whole session (the default protocol, alpha = 0.5 on coached
//! trials). Throughput is reported per tick. `cargo bench -p coachgym-coach --bench session`; under
//! `cargo test --bench session` each runs once, as a smoke test.

#![allow(missing_docs)] // criterion_group! and criterion_main! generate undocumented items

use coachgym_baselines::Constant;
use coachgym_coach::rollout::run_session;
use coachgym_env::ball_return::{BallReturnConfig, BallState, Controller, Measurement, DT_S};
use coachgym_env::rng::{stream, Purpose};
use coachgym_env::session::{Action, AnyEnv, Env, EnvOptions, Task};
use coachgym_env::target_hitting::{HandleState, MinJerkReference, Pid, PidGains};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand_distr::{Distribution, Normal};
use std::hint::black_box;

const TASKS: [Task; 2] = [Task::BallReturn, Task::TargetHitting];

/// One tick of the ball-return controller (PV Eqs. 2-16: estimator, planner, blend, force law) on a noisy
/// falling ball, and one tick of the target-hitting teaching controller (minimum-jerk reference + PID).
fn controller_tick(c: &mut Criterion) {
    let mut g = c.benchmark_group("controller_tick");
    g.throughput(Throughput::Elements(1));
    let cfg = BallReturnConfig::default();
    let gravity = cfg.g_eff();
    let ball0 = BallState {
        t_s: 0.0,
        p_m: [0.45, cfg.scene.fall_height_m],
        v_m_per_s: [0.0; 2],
    };
    // A trial's camera samples (1 mm noise, the default), replayed over the ticks of the fall that plan.
    let noise = Normal::new(0.0, cfg.camera.noise_m).expect("noise");
    let mut rng = stream(1, 0, 0, Purpose::Camera);
    let samples: Vec<Measurement> = (0..600)
        .map(|n| {
            let t = n as f64 * DT_S;
            let p = ball0.at(t, gravity).p_m;
            Measurement {
                t_s: t,
                ball_m: Some([p[0] + noise.sample(&mut rng), p[1] + noise.sample(&mut rng)]),
                device_m: [0.001, -0.002],
            }
        })
        .collect();
    let fresh = Controller::new(&cfg, [0.3, 1.2], 0.5).expect("controller");
    let mut ctrl = fresh;
    let mut n = 0;
    g.bench_function("ball_return", |b| {
        b.iter(|| {
            if n == samples.len() {
                (ctrl, n) = (fresh, 0);
            }
            n += 1;
            black_box(ctrl.tick(black_box(&samples[n - 1])).force_n)
        })
    });
    let reference = MinJerkReference::new(0.55, 0.516, 1.683, 3.555).expect("reference");
    let mut pid = Pid::new(PidGains::default().at_assist(0.5), 1e-3).expect("pid");
    let mut k = 0u32;
    g.bench_function("target_hitting", |b| {
        b.iter(|| {
            k = (k + 1) % 3555;
            let t = k as f64 * 1e-3;
            let r = reference.state(black_box(t));
            black_box(pid.force(
                r,
                HandleState {
                    x_m: 0.9 * r.x_m,
                    v_m_per_s: 0.9 * r.v_m_per_s,
                },
            ))
        })
    });
    g.finish();
}

/// Ticks of one session of `task` for learner 0 of seed 1 under the constant policy.
fn session_ticks(env: &mut AnyEnv) -> u64 {
    run_session(env, &mut Constant::default(), 1, 0)
        .expect("session")
        .trials
        .iter()
        .map(|t| t.ticks as u64)
        .sum()
}

/// One trial: an env step at alpha = 0.5, c = 1 (a new learner when the protocol ends).
fn trial(c: &mut Criterion) {
    let mut g = c.benchmark_group("trial");
    for task in TASKS {
        let mut env = AnyEnv::new(&EnvOptions::new(task)).expect("default env");
        let ticks = session_ticks(&mut env);
        let trials = env.protocol().len() as u64;
        g.throughput(Throughput::Elements(ticks / trials));
        let action = Action { alpha: 0.5, c: 1.0 };
        env.reset_learner(1, 0);
        g.bench_function(task.name(), |b| {
            b.iter(|| {
                let step = env.step(black_box(action)).expect("step");
                if step.terminated || step.truncated {
                    env.reset_learner(1, 0);
                }
                black_box(step.reward)
            })
        });
    }
    g.finish();
}

/// One whole session (the task's default protocol) of learner 0.
fn session(c: &mut Criterion) {
    let mut g = c.benchmark_group("session");
    g.sample_size(10);
    for task in TASKS {
        let mut env = AnyEnv::new(&EnvOptions::new(task)).expect("default env");
        let mut policy = Constant::default();
        g.throughput(Throughput::Elements(session_ticks(&mut env)));
        g.bench_function(task.name(), |b| {
            b.iter(|| {
                run_session(&mut env, &mut policy, black_box(1), black_box(0)).expect("session")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, controller_tick, trial, session);
criterion_main!(benches);
