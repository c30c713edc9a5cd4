//! The reward options on both environments: the progress probe changes nothing the learner does, its rewards
//! telescope to the first probe less the retention, and the assistance cost is charged per coached trial.

use coachgym_env::session::{
    Action, ActionSpace, AnyEnv, Env, EnvOptions, Protocol, RewardMode, RewardOptions, Segment,
    TargetHittingEnv, TargetHittingEnvConfig, Task, TrialKind,
};

fn protocol() -> Protocol {
    let seg = |kind, trials| Segment { kind, trials };
    Protocol {
        segments: vec![
            seg(TrialKind::Unassisted, 4),
            seg(TrialKind::Coached, 8),
            seg(TrialKind::Test, 4),
        ],
    }
}

fn run(task: Task, reward: RewardOptions) -> Vec<coachgym_env::session::Step> {
    let mut env = AnyEnv::new(&EnvOptions {
        protocol: Some(protocol()),
        reward,
        ..EnvOptions::new(task)
    })
    .unwrap();
    env.reset_learner(11, 3);
    let action = Action { alpha: 0.6, c: 0.8 };
    (0..protocol().len())
        .map(|_| env.step(action).unwrap())
        .collect()
}

#[test]
fn progress_is_dense_aligned_with_retention_and_leaves_the_learner_alone() {
    for task in [Task::BallReturn, Task::TargetHitting] {
        let retention = run(task, RewardOptions::default());
        let progress = run(
            task,
            RewardOptions {
                mode: RewardMode::Progress,
                ..RewardOptions::default()
            },
        );
        for (r, p) in retention.iter().zip(&progress) {
            let same = format!("{:?}", r.info) == format!("{:?}", p.info);
            assert!(same, "{task:?}: the probe must not change the trial");
            assert_eq!(r.terms.retention.to_bits(), p.terms.retention.to_bits());
            assert!(p.terms.probe_error_m.is_finite() && p.reward == p.terms.progress);
        }
        let coached: Vec<f64> = progress
            .iter()
            .filter(|s| s.info.kind == TrialKind::Coached)
            .map(|s| s.reward)
            .collect();
        assert!(
            coached.iter().any(|r| *r != 0.0),
            "{task:?}: coached trials are paid"
        );
        // The sum telescopes: (P_0 - retention) / error_ref, P_0 recovered from the first trial's term.
        let first = &progress[0];
        let p0 = first.terms.probe_error_m + first.reward * 0.3;
        let miss = if task == Task::BallReturn { 0.5 } else { 1.0 };
        let tests: Vec<f64> = progress
            .iter()
            .filter(|s| s.info.kind == TrialKind::Test)
            .map(|s| s.info.error_m.unwrap_or(miss))
            .collect();
        let measured = tests.iter().sum::<f64>() / tests.len() as f64;
        let sum: f64 = progress.iter().map(|s| s.reward).sum();
        assert!(
            (sum - (p0 - measured) / 0.3).abs() < 1e-9,
            "{task:?}: {sum}"
        );
    }
}

#[test]
fn the_assistance_cost_is_charged_on_coached_trials_in_the_reward() {
    for task in [Task::BallReturn, Task::TargetHitting] {
        let plain = run(task, RewardOptions::default());
        let cost = RewardOptions {
            mode: RewardMode::Retention,
            assist_cost: 0.05,
            ..RewardOptions::default()
        };
        for (a, b) in plain.iter().zip(run(task, cost)) {
            let want = if a.info.kind == TrialKind::Coached {
                -0.03
            } else {
                0.0
            };
            assert!((b.terms.assist - want).abs() < 1e-12);
            assert!((b.reward - (a.reward + want)).abs() < 1e-12, "{task:?}");
        }
    }
}

/// Regression: the probe showed a slacking learner as it is while guided, so a dense-reward agent saw help's
/// cost at once and what it taught only at the test trials. The gap between the probes of a heavily guided
/// and an unhelped learner after the coached block narrows once the copy practises before its probe.
#[test]
fn a_settled_probe_shows_what_a_slacking_learner_keeps() {
    for task in [Task::BallReturn, Task::TargetHitting] {
        let probe_after_coaching = |probe_settle, alpha| {
            let mut env = AnyEnv::new(&EnvOptions {
                protocol: Some(protocol()),
                reward: RewardOptions {
                    mode: RewardMode::Progress,
                    probe_settle,
                    ..RewardOptions::default()
                },
                ..EnvOptions::new(task)
            })
            .unwrap();
            env.reset_learner(11, 3);
            let steps: Vec<_> = (0..12)
                .map(|_| env.step(Action { alpha, c: 1.0 }).unwrap())
                .collect();
            assert_eq!(steps[11].info.kind, TrialKind::Coached);
            steps[11].terms.probe_error_m
        };
        let gap = |settle| probe_after_coaching(settle, 1.0) - probe_after_coaching(settle, 0.0);
        let (now, settled) = (gap(0), gap(10));
        assert!(
            now > 0.0 && settled < now,
            "{task:?}: guided minus unhelped probe {now} m unsettled, {settled} m settled"
        );
    }
}

/// Regression: the target-hitting probe runs at c = 1, so with a `c` range above 1 its trial is longer than
/// any the env sized its buffer for; the progress mode must still run.
#[test]
fn the_probe_runs_when_every_action_is_faster_than_c_1() {
    let mut env = TargetHittingEnv::new(TargetHittingEnvConfig {
        protocol: protocol(),
        reward: RewardOptions {
            mode: RewardMode::Progress,
            ..RewardOptions::default()
        },
        space: ActionSpace::new(1.1, 1.5).unwrap(),
        ..TargetHittingEnvConfig::default()
    })
    .unwrap();
    env.reset_learner(11, 3);
    for _ in 0..protocol().len() {
        let s = env.step(Action { alpha: 0.5, c: 1.2 }).unwrap();
        assert!(s.terms.progress.is_finite());
    }
}
