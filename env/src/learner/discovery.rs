//! Strategy discovery: an explicit correction that arrives at once, at a different trial for each learner.

use super::{FeatureParams, FeatureState};

/// On a trial with an outcome, a learner that has not yet found the explicit strategy finds it with chance
/// `discovery n / 100 s` (`u` a uniform draw in `[0, 1)`), `n` its trials with an outcome so far and `s`
/// its own share of the movement (1 unassisted, `1 - lambda alpha` guided), and then corrects the share
/// `explicit` of its remaining deviation `b - z` at once, for good.
///
/// Individual learning curves are often abrupt where group curves are smooth (Gallistel, Fairhurst &
/// Balsam 2004), and in visuomotor learning an explicit re-aiming strategy joins the slow implicit process
/// (Taylor, Krakauer & Ivry 2014). Learners who find it in the middle of practice have learned little by
/// one point and all of it by a later one. The chance grows with practice, so few find the strategy in
/// their first trials and nearly all within a few hundred; it falls with the share the robot takes, since
/// a strategy is found from one's own errors, and guidance keeps them small. Off (`discovery = 0`) in every
/// default population.
pub fn discover(s: &mut FeatureState, p: &FeatureParams, own_share: f64, u: f64) {
    if s.discovered || u >= p.discovery * f64::from(s.outcomes) / 100.0 * own_share {
        return;
    }
    s.discovered = true;
    s.x_e = p.explicit * (p.bias - s.total());
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The signature effect: the deviation drops by the explicit share at the trial of discovery and only
    /// then; a second discovery draw changes nothing.
    #[test]
    fn discovery_corrects_a_share_of_the_deviation_once() {
        let p = FeatureParams {
            bias: 0.3,
            explicit: 0.5,
            discovery: 0.1,
            ..FeatureParams::default()
        };
        let mut s = FeatureState {
            x_s: 0.1,
            outcomes: 100,
            ..FeatureState::default()
        };
        discover(&mut s, &p, 1.0, 0.5);
        assert!(!s.discovered && s.x_e == 0.0);
        discover(&mut s, &p, 1.0, 0.05);
        assert!(s.discovered);
        assert!((p.bias - s.total() - 0.1).abs() < 1e-15, "half of 0.2 left");
        let before = s;
        discover(&mut s, &p, 1.0, 0.0);
        assert_eq!(s, before);
    }

    /// The chance grows with practice and falls with the robot's share: none before the first outcome, none
    /// while the robot does all of the movement.
    #[test]
    fn no_discovery_without_practice_or_under_full_guidance() {
        let p = FeatureParams {
            explicit: 0.5,
            discovery: 1.0,
            ..FeatureParams::default()
        };
        let mut fresh = FeatureState::default();
        discover(&mut fresh, &p, 1.0, 0.0);
        assert!(!fresh.discovered);
        let mut guided = FeatureState {
            outcomes: 100,
            ..FeatureState::default()
        };
        discover(&mut guided, &p, 0.0, 0.0);
        assert!(!guided.discovered);
        discover(&mut guided, &p, 0.5, 0.49);
        assert!(
            guided.discovered,
            "chance 1.0 * 100 / 100 * 0.5 = 0.5 > 0.49"
        );
    }
}
