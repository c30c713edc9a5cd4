//! Performance fluctuations: a learner's execution noise waxes and wanes over tens of trials around its own level.

use serde::{Deserialize, Serialize};

use crate::{in_range, Result};

/// Slow fluctuations of execution noise: the log noise factor `u` follows a stationary AR(1),
/// `u <- rho u + sqrt(1 - rho^2) sd xi`, `rho = exp(-1 / trials)`, `xi ~ N(0, 1)` from the trial's stream,
/// starting at `start` (which a population draws per learner from `N(0, sd^2)`, so the process is stationary
/// from the first trial), and a trial's execution noise is `sigma exp(u - sd^2 / 2)`, so its mean over
/// trials stays `sigma`.
///
/// People's trial-to-trial performance is not independent noise around a learning curve: it wanders
/// slowly (Slifkin & Newell 1998), with correlations that reach over hundreds of trials (Gilden 2001), as
/// attention and arousal change over minutes; an AR(1) is the short-range stand-in for that wandering. A learner's set means then differ by more than its learning, and by about as much in
/// a late set as in an early one, unlike a drift of the plan, which grows over the session. Off (`sd = 0`)
/// in every default population.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluctuationParams {
    /// Stationary SD of the log noise factor `u`, in `[0, 2]`. Default 0 (off).
    #[serde(default)]
    pub sd: f64,
    /// Time constant of `u`, trials, in `[1, 10000]`. Default 30.
    #[serde(default = "default_trials")]
    pub trials: f64,
    /// `u` at the learner's first trial, in `[-20, 20]`. Default 0; a population draws it per learner from
    /// `N(0, sd^2)`.
    #[serde(default)]
    pub start: f64,
}

fn default_trials() -> f64 {
    30.0
}

impl Default for FluctuationParams {
    fn default() -> Self {
        Self {
            sd: 0.0,
            trials: default_trials(),
            start: 0.0,
        }
    }
}

impl FluctuationParams {
    /// Checks every field, naming the first out of range.
    pub fn validate(&self) -> Result<()> {
        in_range("mechanisms.fluctuation.sd", self.sd, 0.0, 2.0)?;
        in_range("mechanisms.fluctuation.trials", self.trials, 1.0, 10_000.0)?;
        in_range("mechanisms.fluctuation.start", self.start, -20.0, 20.0)?;
        Ok(())
    }

    /// Whether these are the defaults (off), which files leave out.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Whether the mechanism is on.
    pub fn on(&self) -> bool {
        self.sd > 0.0
    }

    /// The factor on execution noise at log factor `u`: `exp(u - sd^2 / 2)`, 1 on average over the
    /// stationary `u`.
    pub fn factor(&self, u: f64) -> f64 {
        (u - 0.5 * self.sd * self.sd).exp()
    }

    /// The next log noise factor after `u`, given a standard normal draw `xi`.
    pub fn next(&self, u: f64, xi: f64) -> f64 {
        let rho = (-1.0 / self.trials).exp();
        rho * u + (1.0 - rho * rho).sqrt() * self.sd * xi
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{stream, Purpose};
    use rand_distr::{Distribution, StandardNormal};

    /// The signature effect: `u` keeps the stationary SD it is given, stays correlated over about `trials`
    /// trials, and the noise factor averages 1.
    #[test]
    fn the_log_noise_factor_is_stationary_and_slow() {
        let f = FluctuationParams {
            sd: 0.3,
            trials: 30.0,
            start: 0.0,
        };
        let mut rng = stream(1, 0, 0, Purpose::Trial);
        let mut u = 0.0;
        let xs: Vec<f64> = (0..200_000)
            .map(|_| {
                u = f.next(u, StandardNormal.sample(&mut rng));
                u
            })
            .collect();
        let n = xs.len() as f64;
        let m = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n;
        assert!((var.sqrt() - 0.3).abs() < 0.02, "sd {}", var.sqrt());
        let lag = |k: usize| {
            xs.iter()
                .zip(&xs[k..])
                .map(|(a, b)| (a - m) * (b - m))
                .sum::<f64>()
                / (n - k as f64)
                / var
        };
        assert!(
            (lag(30) - (-1.0f64).exp()).abs() < 0.05,
            "lag-30 correlation {}",
            lag(30)
        );
        assert!(lag(1) > 0.95);
        let mean_factor = xs.iter().map(|&u| f.factor(u)).sum::<f64>() / n;
        assert!(
            (mean_factor - 1.0).abs() < 0.02,
            "mean factor {mean_factor}"
        );
        assert!(!FluctuationParams::default().on(), "off by default");
        assert!(FluctuationParams { sd: 3.0, ..f }.validate().is_err());
        assert!(FluctuationParams {
            start: f64::NAN,
            ..f
        }
        .validate()
        .is_err());
    }
}
