//! Seeded populations of learners: each learner is one draw around a preset, never a copy.

use super::{FeatureParams, LearnerParams};
use crate::rng::{stream, Purpose, Rng};
use crate::{in_range, Result};
use rand::Rng as _;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Which kind of person the population holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// People new to the task (the papers' participants). The default.
    #[default]
    Novice,
    /// Practised people: each task's adapter defines smaller biases and noise (for example the 7 ms timing SD
    /// of skilled hitters, Brenner et al. 2014).
    Skilled,
}

/// How much learners differ from one another: log-normal SDs (in `[0, 2]`) of multiplicative factors.
///
/// Every magnitude parameter (bias size, noises, rates, time constants `1/(1 - A)`) gets its own factor of
/// SD `relative`. On top of that each group draws one factor per learner, shared by all of that learner's
/// features: people differ as whole people (one is sloppier, one learns faster everywhere), which keeps
/// between-learner differences from averaging out over features. The group defaults are 0 (no shared
/// factors), so the default spread is the per-parameter 0.15 alone.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spread {
    /// Per-parameter log-normal SD of each magnitude parameter. Default 0.15 (a hand fit used +-15%).
    pub relative: f64,
    /// Whether each feature's bias sign is drawn at random (early or late, left or right). Default true.
    pub random_sign: bool,
    /// Shared factor on every feature's initial bias size. Default 0.
    #[serde(default)]
    pub bias: f64,
    /// Shared factor on execution and planning noise. Default 0.
    #[serde(default)]
    pub noise: f64,
    /// Shared factor on the learning rates `B_f`, `B_s`, `B_u`, `B_r`. Default 0.
    #[serde(default)]
    pub rates: f64,
    /// Shared factor on the time constants `1/(1 - A)` of `A_f`, `A_s`, `A_u`, `A_r`. Default 0.
    #[serde(default)]
    pub retention: f64,
    /// Shared factor on engagement: a factor above 1 multiplies the effort gain (less slacking) and the
    /// share `1 - lambda` a learner keeps of its own drive under guidance. Default 0.
    #[serde(default)]
    pub effort: f64,
    /// Shared factor on the error-relevance scales `s_r`. Default 0.
    #[serde(default)]
    pub relevance: f64,
}

impl Default for Spread {
    fn default() -> Self {
        Self {
            relative: 0.15,
            random_sign: true,
            bias: 0.0,
            noise: 0.0,
            rates: 0.0,
            retention: 0.0,
            effort: 0.0,
            relevance: 0.0,
        }
    }
}

impl Spread {
    /// Checks every field, naming the first that is out of range.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("spread.relative", self.relative),
            ("spread.bias", self.bias),
            ("spread.noise", self.noise),
            ("spread.rates", self.rates),
            ("spread.retention", self.retention),
            ("spread.effort", self.effort),
            ("spread.relevance", self.relevance),
        ] {
            in_range(name, v, 0.0, 2.0)?;
        }
        Ok(())
    }
}

/// A population: the nominal learner of a preset and the spread around it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Population<const N: usize> {
    /// The nominal learner (each task's adapter provides one per preset).
    pub nominal: LearnerParams<N>,
    /// The spread around it.
    pub spread: Spread,
}

impl<const N: usize> Population<N> {
    /// Checks the nominal learner and the spread.
    pub fn validate(&self) -> Result<()> {
        self.nominal.validate()?;
        self.spread.validate()
    }

    /// Learner `learner` of the population drawn with master seed `seed`. The draw depends only on
    /// `(seed, learner)`. The per-parameter factors are drawn first, in a fixed order, then the shared ones.
    pub fn sample(&self, seed: u64, learner: u64) -> LearnerParams<N> {
        let mut rng = stream(seed, learner, 0, Purpose::Population);
        let sp = &self.spread;
        let s = sp.relative;
        let mut out = self.nominal;
        for f in &mut out.features {
            *f = perturb(f, s, sp.random_sign, &mut rng);
        }
        out.effort.retention = perturb_retention(out.effort.retention, s, &mut rng);
        out.effort.gain *= lognormal(s, &mut rng);
        out.guidance_acceptance = perturb_rate(out.guidance_acceptance, s, &mut rng);
        for f in &mut out.features {
            f.relevance_sd = f.relevance_sd.map(|r| r * lognormal(s, &mut rng));
            f.a_r = perturb_retention(f.a_r, s, &mut rng);
            f.b_r = perturb_rate(f.b_r, s, &mut rng);
        }
        let [bias, noise, rates, retention, effort, relevance] = [
            sp.bias,
            sp.noise,
            sp.rates,
            sp.retention,
            sp.effort,
            sp.relevance,
        ]
        .map(|g| lognormal(g, &mut rng));
        for f in &mut out.features {
            f.bias *= bias;
            f.sigma_exec *= noise;
            f.eta *= noise;
            for b in [&mut f.b_f, &mut f.b_s, &mut f.b_u, &mut f.b_r] {
                *b = (*b * rates).min(1.0);
            }
            for a in [&mut f.a_f, &mut f.a_s, &mut f.a_u, &mut f.a_r] {
                *a = scale_retention(*a, retention);
            }
            f.relevance_sd = f.relevance_sd.map(|r| r * relevance);
        }
        out.effort.gain *= effort;
        out.guidance_acceptance = 1.0 - ((1.0 - out.guidance_acceptance) * effort).min(1.0);
        // Drawn last and only when on, so the populations without it draw exactly as before.
        let f = &mut out.mechanisms.fluctuation;
        if f.on() {
            let z: f64 = StandardNormal.sample(&mut rng);
            f.start = f.sd * z;
        }
        out
    }
}

/// A log-normal factor of log-SD `s`. It always consumes one draw (and is 1 when `s = 0`), so the order of
/// later draws does not depend on which spreads are zero.
fn lognormal(s: f64, rng: &mut Rng) -> f64 {
    let z: f64 = StandardNormal.sample(rng);
    (s * z).exp()
}

/// Perturbs a retention `A` through its time constant `1/(1 - A)`, so it stays below 1.
fn perturb_retention(a: f64, s: f64, rng: &mut Rng) -> f64 {
    if a >= 1.0 {
        return a;
    }
    scale_retention(a, lognormal(s, rng))
}

/// A retention whose time constant `1/(1 - A)` is multiplied by `factor` (> 0); 1 stays 1.
fn scale_retention(a: f64, factor: f64) -> f64 {
    if a >= 1.0 {
        return a;
    }
    let tau = 1.0 / (1.0 - a) * factor;
    1.0 - 1.0 / tau.max(1.0)
}

/// A rate stays a rate: the log-normal draw is truncated at 1 (its support), which at the default spread is
/// beyond 15 SDs of every default rate.
fn perturb_rate(b: f64, s: f64, rng: &mut Rng) -> f64 {
    (b * lognormal(s, rng)).min(1.0)
}

fn perturb(f: &FeatureParams, s: f64, random_sign: bool, rng: &mut Rng) -> FeatureParams {
    let sign = if random_sign && rng.random::<bool>() {
        -1.0
    } else {
        1.0
    };
    FeatureParams {
        bias: sign * f.bias * lognormal(s, rng),
        sigma_exec: f.sigma_exec * lognormal(s, rng),
        e_s: f.e_s,
        a_f: perturb_retention(f.a_f, s, rng),
        b_f: perturb_rate(f.b_f, s, rng),
        a_s: perturb_retention(f.a_s, s, rng),
        b_s: perturb_rate(f.b_s, s, rng),
        a_u: perturb_retention(f.a_u, s, rng),
        b_u: perturb_rate(f.b_u, s, rng),
        eta: f.eta * lognormal(s, rng),
        ..*f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learner::EffortParams;

    fn population() -> Population<2> {
        let f = FeatureParams::default();
        Population {
            nominal: LearnerParams {
                features: [f, f.scaled(0.3)],
                effort: EffortParams::default(),
                transfer_width: 0.6,
                guidance_acceptance: 0.8,
                noise_speed_exponent: 1.0,
                mechanisms: Default::default(),
            },
            spread: Spread::default(),
        }
    }

    #[test]
    fn same_seed_same_learner_other_index_other_learner() {
        let p = population();
        assert_eq!(p.sample(5, 3), p.sample(5, 3));
        assert_ne!(p.sample(5, 3), p.sample(5, 4));
        assert_ne!(p.sample(5, 3), p.sample(6, 3));
    }

    #[test]
    fn draws_are_valid_and_spread_as_documented() {
        let p = population();
        let n = 4000;
        let mut log_bias = Vec::with_capacity(n);
        let mut negative = 0;
        for i in 0..n as u64 {
            let l = p.sample(1, i);
            l.validate().unwrap();
            log_bias.push(l.features[0].bias.abs().ln());
            negative += usize::from(l.features[0].bias < 0.0);
        }
        let mean = log_bias.iter().sum::<f64>() / n as f64;
        let sd = (log_bias.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        assert!(mean.abs() < 0.01, "log-bias mean {mean}");
        assert!((sd - 0.15).abs() < 0.01, "log-bias sd {sd}");
        assert!((negative as f64 / n as f64 - 0.5).abs() < 0.03);
    }

    #[test]
    fn zero_spread_gives_the_nominal_learner_up_to_sign() {
        let mut p = population();
        p.spread = Spread {
            relative: 0.0,
            random_sign: false,
            ..Spread::default()
        };
        let l = p.sample(9, 9);
        for (a, b) in l.features.iter().zip(&p.nominal.features) {
            assert!((a.a_f - b.a_f).abs() < 1e-12 && (a.bias - b.bias).abs() < 1e-12);
        }
    }

    /// A shared group factor moves all of a learner's features together: their log-rates correlate, and
    /// their spread grows as documented.
    #[test]
    fn shared_factors_move_a_learners_features_together() {
        let mut p = population();
        p.spread.rates = 0.5;
        let n = 3000;
        let (mut xs, mut ys) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n as u64 {
            let l = p.sample(2, i);
            l.validate().unwrap();
            xs.push(l.features[0].b_s.ln());
            ys.push(l.features[1].b_s.ln());
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let (mx, my) = (mean(&xs), mean(&ys));
        let cov = xs
            .iter()
            .zip(&ys)
            .map(|(x, y)| (x - mx) * (y - my))
            .sum::<f64>()
            / n as f64;
        let var = xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>() / n as f64;
        // Shared variance 0.25 of a total 0.25 + 0.0225.
        assert!(
            (cov / var - 0.25 / 0.2725).abs() < 0.05,
            "correlation {}",
            cov / var
        );
        assert!(
            (var.sqrt() - 0.2725f64.sqrt()).abs() < 0.02,
            "sd {}",
            var.sqrt()
        );
        p.spread.noise = 2.5;
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .contains("spread.noise"));
    }
}
