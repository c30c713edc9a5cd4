//! Learning-rate decay: a learner's error sensitivity falls with practice as its uncertainty shrinks.

use crate::{in_range, Result};
use serde::{Deserialize, Serialize};

/// How a feature's error-learning rate falls with the number `n` of trials with an outcome it has learned
/// from: the rate is multiplied by `floor + (1 - floor) / (1 + n / trials)`.
///
/// Adaptation read as estimation: a learner that is unsure of its own deviation weights each observed error
/// by a Kalman gain, and the gain falls as practice shrinks that uncertainty (Kording, Tenenbaum & Shadmehr
/// 2007; Burge, Ernst & Banks 2008, the statistical determinants of adaptation rate). For a fixed deviation
/// with prior variance `P0` and error noise variance `R`, the gain after `n` errors is
/// `K_n = 1 / (R / P0 + 1 + n)`, so `K_n / K_0 = 1 / (1 + n / trials)` with `trials = R / P0 + 1`. With
/// process noise (the deviation keeps drifting) the gain settles at a steady state instead of 0: `floor`.
/// Late in practice noisy errors then move the plan less. Off (`None`) in every default population.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RateDecay {
    /// Trials `tau` (> 0) after which the decaying part of the rate has halved. No default.
    pub trials: f64,
    /// The rate's long-run share, in `[0, 1]` (the Kalman gain's steady state over its initial value).
    /// Default 0: the rate keeps falling.
    #[serde(default)]
    pub floor: f64,
    /// Whether the fast process's rate `B_f` falls too (the slow process's `B_s` always does). Default false.
    #[serde(default)]
    pub fast: bool,
}

impl RateDecay {
    /// Checks every field, naming the first that is out of range.
    pub fn validate(&self) -> Result<()> {
        crate::positive("rate_decay.trials", self.trials)?;
        in_range("rate_decay.floor", self.floor, 0.0, 1.0)?;
        Ok(())
    }

    /// The factor on the learning rate after `n` trials with an outcome, in `(floor, 1]`; 1 at `n = 0`.
    pub fn factor(&self, n: u32) -> f64 {
        self.floor + (1.0 - self.floor) / (1.0 + f64::from(n) / self.trials)
    }
}

/// The factors `(on B_f, on B_s)` for `decay` after `n` trials with an outcome; `(1, 1)` when it is off.
pub fn factors(decay: Option<RateDecay>, n: u32) -> (f64, f64) {
    match decay {
        Some(d) => {
            let k = d.factor(n);
            (if d.fast { k } else { 1.0 }, k)
        }
        None => (1.0, 1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learner::{Drive, FeatureParams, FeatureState};
    use crate::rng::{stream, Purpose};
    use rand_distr::{Distribution, StandardNormal};

    /// How far the same zero-mean noisy errors move the slow process, summed over the trials, starting from a
    /// learner that has already learned from `practised` trials.
    fn slow_wander(p: &FeatureParams, practised: u32, errors: &[f64]) -> f64 {
        let mut s = FeatureState {
            outcomes: practised,
            ..FeatureState::default()
        };
        let mut moved = 0.0;
        for &e in errors {
            let before = s.x_s;
            let d = Drive {
                sensed: e,
                ..Drive::default()
            };
            s.update(p, &d, 1.0, 0.0);
            moved += (s.x_s - before).abs();
        }
        moved
    }

    /// The signature effect: the same noisy error sequence moves the slow process less late in practice than
    /// early, by the factor the gain has fallen to; without decay it moves it the same. A trial with no
    /// outcome is not counted.
    #[test]
    fn the_same_noisy_errors_move_the_slow_process_less_late_in_practice() {
        let mut rng = stream(7, 0, 0, Purpose::Trial);
        let errors: Vec<f64> = (0..20)
            .map(|_| {
                let z: f64 = StandardNormal.sample(&mut rng);
                0.05 * z
            })
            .collect();
        let fixed = FeatureParams {
            a_s: 1.0,
            eta: 0.0,
            ..FeatureParams::default()
        };
        let decaying = FeatureParams {
            rate_decay: Some(RateDecay {
                trials: 30.0,
                floor: 0.0,
                fast: false,
            }),
            ..fixed
        };
        let (early, late) = (
            slow_wander(&decaying, 0, &errors),
            slow_wander(&decaying, 300, &errors),
        );
        assert!(late < 0.2 * early, "late {late} vs early {early}");
        assert!(late > 0.0);
        assert_eq!(
            slow_wander(&fixed, 0, &errors),
            slow_wander(&fixed, 300, &errors)
        );
        let mut s = FeatureState::default();
        s.update(
            &decaying,
            &Drive {
                sensed: f64::NAN,
                ..Drive::default()
            },
            1.0,
            0.0,
        );
        s.update(
            &decaying,
            &Drive {
                sensed: 0.1,
                ..Drive::default()
            },
            1.0,
            0.0,
        );
        assert_eq!(s.outcomes, 1);
        let unscaled = decaying.b_f * 0.77 * (0.1f64 / 0.77).tanh();
        assert!((s.x_f - unscaled).abs() < 1e-15, "the fast rate stays");
    }

    #[test]
    fn the_factor_falls_from_one_toward_its_floor() {
        let d = RateDecay {
            trials: 50.0,
            floor: 0.2,
            fast: false,
        };
        assert_eq!(d.factor(0), 1.0);
        assert!((d.factor(50) - 0.6).abs() < 1e-12, "half the decaying part");
        assert!(d.factor(100) < d.factor(50) && d.factor(100_000) > 0.2);
        assert!((d.factor(u32::MAX) - 0.2).abs() < 1e-6);
        assert_eq!(factors(None, 1000), (1.0, 1.0));
        assert_eq!(factors(Some(d), 50).0, 1.0, "the fast rate is left alone");
    }

    #[test]
    fn validate_names_the_field() {
        let bad = |trials, floor| {
            RateDecay {
                trials,
                floor,
                fast: true,
            }
            .validate()
            .unwrap_err()
            .to_string()
        };
        assert!(bad(0.0, 0.0).contains("rate_decay.trials"));
        assert!(bad(10.0, 1.5).contains("rate_decay.floor"));
    }
}
