//! One task feature of a learner: its parameters and its fast, slow and use-dependent processes.

use super::rate_decay::RateDecay;
use crate::{finite, in_range, Result};
use serde::{Deserialize, Serialize};

/// Parameters of one feature (timing, racket angle, hand velocity, ...). Units are the feature's own (s, rad,
/// m/s, m); the defaults are a ball-return hand fit to the PV paper's Table 1 (Smith et al. 2006 two-process model,
/// values in its reported range) expressed per unit of `bias`, and each task scales them to its features.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeatureParams {
    /// Initial deviation from the ideal, `b` (feature units, any sign, finite). Default 1.
    pub bias: f64,
    /// Execution noise SD at `c = 1`, `sigma` (feature units, >= 0). Default 0.2 (the hand fit: 0.061 m
    /// against a 0.31 m bias).
    pub sigma_exec: f64,
    /// Error-signal saturation scale `e_s` (feature units, > 0). Default 0.77 (0.24 m / 0.31 m).
    pub e_s: f64,
    /// Fast-process retention `A_f` in `[0, 1)`. Default 0.68 (the hand fit; recovery in about ten trials).
    pub a_f: f64,
    /// Fast-process learning rate `B_f` in `[0, 1]`. Default 0.067.
    pub b_f: f64,
    /// Slow-process retention `A_s` in `[0, 1]`, with `A_s > A_f`. Default 0.994.
    pub a_s: f64,
    /// Slow-process learning rate `B_s` in `[0, 1]`, with `B_s < B_f`. Default 0.0068.
    pub b_s: f64,
    /// Use-dependent retention `A_u` in `[0, 1]`. Default 0.998 (use-dependent biases last; Diedrichsen 2010).
    pub a_u: f64,
    /// Use-dependent rate `B_u` in `[0, 1]`: how far the plan drifts toward the movement made. Default 0.01.
    pub b_u: f64,
    /// Slow-process state (planning) noise SD per trial, `eta` (feature units, >= 0); it carries into the next
    /// plan (van Beers 2009). Default 0.003 (0.001 m / 0.31 m).
    pub eta: f64,
    /// Error-relevance scale `s_r` (feature units, > 0): errors far beyond it teach little (see
    /// `relevance`). Default `None`: every error counts in full.
    #[serde(default)]
    pub relevance_sd: Option<f64>,
    /// Reward-process retention `A_r` in `[0, 1]`. Default 0.9995: reward-based learning is kept well
    /// (Therrien et al. 2016).
    #[serde(default = "default_a_r")]
    pub a_r: f64,
    /// Reward-process rate `B_r` in `[0, 1]` (see `reward`). Default 0 (off).
    #[serde(default)]
    pub b_r: f64,
    /// How the error-learning rates fall with practice (see `rate_decay`). Default `None`: they stay fixed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_decay: Option<RateDecay>,
    /// Share of its remaining deviation a learner corrects at once when it discovers an explicit strategy,
    /// in `[0, 1]` (see `discovery`). Default 0 (off).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub explicit: f64,
    /// Chance of discovering that strategy on a trial with an outcome after 100 such trials, unassisted, in
    /// `[0, 1]`; it grows in proportion to practice (see `discovery`). Default 0 (off).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub discovery: f64,
}

pub(super) fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn default_a_r() -> f64 {
    0.9995
}

/// What drives one feature's processes on one trial (feature units).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drive {
    /// The perceived error (NaN: no outcome, nothing to learn from).
    pub sensed: f64,
    /// How far the movement was brought toward the ideal (`m - r`), already weighted by participation.
    pub pulled: f64,
    /// The reward process's step before its rate (see `reward::reinforcement`).
    pub reinforced: f64,
}

impl Default for FeatureParams {
    fn default() -> Self {
        Self {
            bias: 1.0,
            sigma_exec: 0.2,
            e_s: 0.77,
            a_f: 0.68,
            b_f: 0.067,
            a_s: 0.994,
            b_s: 0.0068,
            a_u: 0.998,
            b_u: 0.01,
            eta: 0.003,
            relevance_sd: None,
            a_r: default_a_r(),
            b_r: 0.0,
            rate_decay: None,
            explicit: 0.0,
            discovery: 0.0,
        }
    }
}

impl FeatureParams {
    /// The same parameters in units `scale` times larger (bias, noises and saturation scale with it; rates and
    /// retentions do not).
    pub fn scaled(self, scale: f64) -> Self {
        Self {
            bias: self.bias * scale,
            sigma_exec: self.sigma_exec * scale.abs(),
            e_s: self.e_s * scale.abs(),
            eta: self.eta * scale.abs(),
            relevance_sd: self.relevance_sd.map(|r| r * scale.abs()),
            ..self
        }
    }

    /// Checks every field, naming the first that is out of range.
    pub fn validate(&self) -> Result<()> {
        finite("bias", self.bias)?;
        in_range("sigma_exec", self.sigma_exec, 0.0, f64::MAX)?;
        crate::positive("e_s", self.e_s)?;
        in_range("a_f", self.a_f, 0.0, 0.999_999)?;
        in_range("b_f", self.b_f, 0.0, 1.0)?;
        in_range("a_s", self.a_s, 0.0, 1.0)?;
        in_range("b_s", self.b_s, 0.0, 1.0)?;
        in_range("a_u", self.a_u, 0.0, 1.0)?;
        in_range("b_u", self.b_u, 0.0, 1.0)?;
        in_range("eta", self.eta, 0.0, f64::MAX)?;
        if let Some(r) = self.relevance_sd {
            crate::positive("relevance_sd", r)?;
        }
        in_range("a_r", self.a_r, 0.0, 1.0)?;
        in_range("b_r", self.b_r, 0.0, 1.0)?;
        if let Some(d) = &self.rate_decay {
            d.validate()?;
        }
        in_range("explicit", self.explicit, 0.0, 1.0)?;
        in_range("discovery", self.discovery, 0.0, 1.0)?;
        Ok(())
    }
}

/// The four process states of one feature (feature units). All start at 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FeatureState {
    /// Fast process `x_f`.
    pub x_f: f64,
    /// Slow process `x_s`.
    pub x_s: f64,
    /// Use-dependent process `x_u`.
    pub x_u: f64,
    /// Reward (success-based) process `x_r`.
    pub x_r: f64,
    /// Trials with an outcome learned from so far (for `rate_decay`).
    #[serde(default)]
    pub outcomes: u32,
    /// Explicit (strategic) correction `x_e`, set once when the strategy is discovered (see `discovery`).
    #[serde(default)]
    pub x_e: f64,
    /// Whether the explicit strategy has been discovered.
    #[serde(default)]
    pub discovered: bool,
}

impl FeatureState {
    /// What has been learned, `z = x_f + x_s + x_u + x_r + x_e`.
    pub fn total(&self) -> f64 {
        self.x_f + self.x_s + self.x_u + self.x_r + self.x_e
    }

    /// One trial's update from `drive`; `g_c` is the time-scale transfer, `eta_draw` a standard normal draw
    /// for the slow process's state noise. The error signal saturates (`e_s tanh(y / e_s)`, Herzfeld et al.
    /// 2014) and is weighted by its relevance; the error rates fall with the trials with an outcome so far
    /// (`rate_decay`, off by default). A non-finite sensed error (a trial with no outcome) teaches the error
    /// processes nothing and is not counted; retention still applies.
    pub fn update(&mut self, p: &FeatureParams, drive: &Drive, g_c: f64, eta_draw: f64) {
        let y = drive.sensed;
        let g = if y.is_finite() {
            p.e_s * (y / p.e_s).tanh() * super::relevance::relevance(y, p.relevance_sd)
        } else {
            0.0
        };
        let finite_or_0 = |x: f64| if x.is_finite() { x } else { 0.0 };
        let (k_f, k_s) = super::rate_decay::factors(p.rate_decay, self.outcomes);
        self.x_f = p.a_f * self.x_f + k_f * p.b_f * g;
        self.x_s = p.a_s * self.x_s + g_c * k_s * p.b_s * g + p.eta * eta_draw;
        if y.is_finite() {
            self.outcomes = self.outcomes.saturating_add(1);
        }
        self.x_u = p.a_u * self.x_u + g_c * p.b_u * finite_or_0(drive.pulled);
        self.x_r = p.a_r * self.x_r + g_c * p.b_r * finite_or_0(drive.reinforced);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive(sensed: f64, pulled: f64) -> Drive {
        Drive {
            sensed,
            pulled,
            reinforced: 0.0,
        }
    }

    #[test]
    fn two_process_update_matches_smith_2006() {
        let p = FeatureParams {
            eta: 0.0,
            ..FeatureParams::default()
        };
        let mut s = FeatureState::default();
        s.update(&p, &drive(0.5, 0.0), 1.0, 0.0);
        let g = 0.77 * (0.5f64 / 0.77).tanh();
        assert!((s.x_f - 0.067 * g).abs() < 1e-15);
        assert!((s.x_s - 0.0068 * g).abs() < 1e-15);
        assert_eq!(s.x_u, 0.0);
        let before = s;
        s.update(&p, &drive(0.0, 0.2), 0.5, 0.0);
        assert!((s.x_f - 0.68 * before.x_f).abs() < 1e-15);
        assert!((s.x_u - 0.5 * 0.01 * 0.2).abs() < 1e-15);
    }

    #[test]
    fn error_signal_saturates() {
        let p = FeatureParams {
            eta: 0.0,
            ..FeatureParams::default()
        };
        let mut small = FeatureState::default();
        let mut huge = FeatureState::default();
        small.update(&p, &drive(10.0, 0.0), 1.0, 0.0);
        huge.update(&p, &drive(1e6, 0.0), 1.0, 0.0);
        assert!((small.x_f - huge.x_f).abs() < 1e-6);
        assert!(huge.x_f <= p.b_f * p.e_s + 1e-15);
    }

    #[test]
    fn a_missed_trial_teaches_nothing_but_still_forgets() {
        let p = FeatureParams {
            eta: 0.0,
            ..FeatureParams::default()
        };
        let mut s = FeatureState {
            x_f: 1.0,
            x_s: 1.0,
            x_u: 1.0,
            x_r: 1.0,
            ..FeatureState::default()
        };
        s.update(&p, &drive(f64::NAN, f64::NAN), 1.0, 0.0);
        assert_eq!(
            s,
            FeatureState {
                x_f: 0.68,
                x_s: 0.994,
                x_u: 0.998,
                x_r: 0.9995,
                ..FeatureState::default()
            }
        );
    }

    #[test]
    fn validate_names_the_field() {
        let p = FeatureParams {
            a_f: 1.0,
            ..FeatureParams::default()
        };
        assert!(p.validate().unwrap_err().to_string().contains("a_f"));
    }
}
