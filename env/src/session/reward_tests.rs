//! Tests of the reward terms.

use super::*;

fn info(kind: TrialKind, e: Option<f64>, alpha: f64) -> TrialInfo {
    TrialInfo {
        trial: 0,
        kind,
        alpha,
        c: 1.0,
        hit: e.is_some(),
        error_m: e,
        score: 0.0,
        skill: [f64::NAN; 2],
        skill_error: [f64::NAN; 2],
        timing_error_s: f64::NAN,
        velocity_rmse_m_per_s: f64::NAN,
        max_force_n: 0.0,
        ticks: 0,
    }
}

fn options(mode: RewardMode, assist_cost: f64) -> RewardOptions {
    RewardOptions {
        mode,
        assist_cost,
        ..RewardOptions::default()
    }
}

#[test]
fn retention_pays_for_unassisted_improvement_and_retention_only() {
    let mut r = Reward::new(0.3, 0.5, RewardOptions::default(), None);
    let t = |r: &mut Reward, kind, e, last| r.trial(&info(kind, e, 0.0), last, None).total;
    assert_eq!(t(&mut r, TrialKind::Unassisted, Some(0.3), false), 0.0);
    let a = t(&mut r, TrialKind::Unassisted, Some(0.15), false);
    assert!((a - 0.2 * 0.15 / 0.3).abs() < 1e-12, "{a}");
    let coached = t(&mut r, TrialKind::Coached, Some(0.0), false);
    assert_eq!(coached, 0.0, "help is not learning");
    let worse = t(&mut r, TrialKind::Test, None, false);
    assert!(worse < 0.0, "a miss counts as 0.5 m");
    let last = t(&mut r, TrialKind::Test, Some(0.1), true);
    // baseline (0.3 + 0.15) / 2 = 0.225, retention (0.5 + 0.1) / 2 = 0.3: retention term -0.25.
    let running_before = 0.27 + 0.2 * (0.5 - 0.27);
    let step = (running_before - (running_before + 0.2 * (0.1 - running_before))) / 0.3;
    assert!((last - (step - 0.075 / 0.3)).abs() < 1e-12, "{last}");
}

#[test]
fn progress_is_dense_and_its_sum_is_the_first_probe_less_retention() {
    let mut r = Reward::new(0.3, 0.5, options(RewardMode::Progress, 0.0), Some(0.4));
    let trials = [
        (TrialKind::Unassisted, Some(0.35), Some(0.38)),
        (TrialKind::Coached, Some(0.05), Some(0.30)),
        (TrialKind::Coached, Some(0.02), None),
        (TrialKind::Test, Some(0.25), Some(0.26)),
        (TrialKind::Test, Some(0.15), Some(0.2)),
    ];
    let mut sum = 0.0;
    for (i, (kind, e, probe)) in trials.into_iter().enumerate() {
        let t = r.trial(&info(kind, e, 0.5), i == 4, probe);
        if i == 1 {
            assert!(
                (t.total - 0.08 / 0.3).abs() < 1e-12,
                "coached trials are paid: {t:?}"
            );
        }
        if i == 2 {
            assert!(
                t.total < 0.0 && t.probe_error_m == 0.5,
                "a probe miss is 0.5 m"
            );
        }
        assert_eq!(t.total, t.progress);
        assert!(t.retention.is_finite() && t.assist == 0.0);
        sum += t.total;
    }
    assert!((sum - (0.4 - 0.2) / 0.3).abs() < 1e-12, "{sum}");
}

#[test]
fn assistance_costs_alpha_on_coached_trials_only_and_is_recorded() {
    for mode in [RewardMode::Retention, RewardMode::Progress] {
        let mut r = Reward::new(0.3, 0.5, options(mode, 0.1), Some(0.3));
        let u = r.trial(
            &info(TrialKind::Unassisted, Some(0.3), 0.0),
            false,
            Some(0.3),
        );
        assert_eq!(u.assist, 0.0);
        let c = r.trial(&info(TrialKind::Coached, Some(0.1), 0.8), false, Some(0.3));
        assert!((c.assist + 0.08).abs() < 1e-12, "{c:?}");
        assert!(
            (c.total - (c.assist + 0.0)).abs() < 1e-12,
            "nothing learned: {c:?}"
        );
        let names: Vec<_> = c.fields().map(|(k, _)| k).collect();
        let progress = mode == RewardMode::Progress;
        assert_eq!(names.contains(&"reward_progress"), progress);
        assert_eq!(names.contains(&"probe_error_m"), progress);
        assert!(names.contains(&"reward_assist") && names.contains(&"reward_retention"));
    }
}

#[test]
fn a_negative_or_nan_assist_cost_is_refused_by_name() {
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let e = options(RewardMode::Retention, bad).validate().unwrap_err();
        assert!(e.to_string().contains("assist_cost"), "{e}");
    }
}

#[test]
fn probe_settle_outside_0_to_100_is_an_error_naming_it() {
    assert_eq!(super::probe_settle(0).unwrap(), 0);
    assert_eq!(super::probe_settle(100).unwrap(), 100);
    for bad in [-1, 101, i64::MAX] {
        let e = super::probe_settle(bad).unwrap_err().to_string();
        assert!(
            e.contains("probe_settle") && e.contains(&bad.to_string()),
            "{e}"
        );
    }
    let mut o = RewardOptions::default();
    assert_eq!(o.probe_settle, super::DEFAULT_PROBE_SETTLE);
    o.probe_settle = 101;
    assert!(o
        .validate()
        .unwrap_err()
        .to_string()
        .contains("probe_settle"));
}
