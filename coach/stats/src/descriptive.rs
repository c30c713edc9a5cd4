//! Descriptive statistics: mean, sample SD, standard error, Student-t interval of the mean, and the per-trial
//! learning curve (mean and interval per trial over learners).

use statrs::distribution::{ContinuousCDF, StudentsT};
use statrs::statistics::Statistics;

use super::check::{err, level as check_level, same_length, samples};
use crate::Result;

/// Arithmetic mean of `x` (at least 1 finite value).
pub fn mean(x: &[f64]) -> Result<f64> {
    samples("x", x, 1)?;
    Ok(x.iter().sum::<f64>() / x.len() as f64)
}

/// Sample standard deviation of `x` (divisor n - 1; at least 2 finite values).
pub fn sample_sd(x: &[f64]) -> Result<f64> {
    samples("x", x, 2)?;
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let ss: f64 = x.iter().map(|v| (v - m) * (v - m)).sum();
    Ok((ss / (x.len() - 1) as f64).sqrt())
}

/// Pearson's product-moment correlation of `x` and `y` (the same length, at least 2 finite values each, neither
/// constant), as R's `cor(x, y)` gives; covariance and SDs from `statrs`.
pub fn pearson(x: &[f64], y: &[f64]) -> Result<f64> {
    samples("x", x, 2)?;
    samples("y", y, 2)?;
    same_length("y", y.len(), "x", x.len())?;
    let (sx, sy) = (x.std_dev(), y.std_dev());
    for (name, s) in [("x", sx), ("y", sy)] {
        if s == 0.0 || !s.is_finite() {
            return Err(err(name, "is constant; the correlation is undefined"));
        }
    }
    Ok(x.covariance(y) / (sx * sy))
}

/// Standard error of the mean of `x`, `sd / sqrt(n)` (at least 2 finite values).
pub fn standard_error(x: &[f64]) -> Result<f64> {
    Ok(sample_sd(x)? / (x.len() as f64).sqrt())
}

/// A mean with its two-sided Student-t confidence interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanCi {
    /// Number of values.
    pub n: usize,
    /// Arithmetic mean, in the data's units.
    pub mean: f64,
    /// Sample standard deviation (divisor n - 1).
    pub sd: f64,
    /// Standard error of the mean, `sd / sqrt(n)`.
    pub se: f64,
    /// Lower end of the interval, `mean - t_{(1+level)/2, n-1} * se`.
    pub lower: f64,
    /// Upper end of the interval.
    pub upper: f64,
    /// Confidence level of the interval (for example 0.95).
    pub level: f64,
}

/// Two-sided Student-t quantile `t_{(1+level)/2, df}`, the half-width of a `level` interval in standard errors.
pub(crate) fn t_half_width(level: f64, df: f64) -> f64 {
    // df >= 1 and 0 < level < 1 are checked by the callers, so the distribution is valid.
    let t = StudentsT::new(0.0, 1.0, df).expect("df >= 1 checked by caller");
    t.inverse_cdf(0.5 + 0.5 * level)
}

/// Mean of `x` with its `level` (for example 0.95) Student-t confidence interval, as R's `t.test(x)` gives.
/// Needs at least 2 finite values and `0 < level < 1`.
pub fn mean_ci(x: &[f64], level: f64) -> Result<MeanCi> {
    samples("x", x, 2)?;
    let n = x.len();
    let m = x.iter().sum::<f64>() / n as f64;
    let ss = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>();
    mean_ci_from_moments(n, m, ss, level)
}

/// [`mean_ci`] from moments gathered elsewhere (a stream read twice): `n` values (at least 2), their `mean`
/// (`sum / n`, the sum taken left to right) and `ss`, the sum of `(v - mean) * (v - mean)` taken left to
/// right. From the same values in the same order it returns the same bits as [`mean_ci`]; the values'
/// finiteness is the caller's to check.
pub fn mean_ci_from_moments(n: usize, mean: f64, ss: f64, level: f64) -> Result<MeanCi> {
    if n < 2 {
        return Err(err("x", format!("has {n} values; need at least 2")));
    }
    check_level("level", level)?;
    let m = mean;
    let sd = (ss / (n - 1) as f64).sqrt();
    let se = sd / (n as f64).sqrt();
    let h = t_half_width(level, (n - 1) as f64) * se;
    Ok(MeanCi {
        n,
        mean: m,
        sd,
        se,
        lower: m - h,
        upper: m + h,
        level,
    })
}

/// A learning curve over a population: per trial, the mean over learners and its confidence interval.
#[derive(Debug, Clone, PartialEq)]
pub struct LearningCurve {
    /// Number of learners averaged per trial.
    pub learners: usize,
    /// Confidence level of the intervals (for example 0.95).
    pub level: f64,
    /// Mean over learners, one per trial, in the data's units.
    pub mean: Vec<f64>,
    /// Standard error of the mean, one per trial.
    pub se: Vec<f64>,
    /// Lower end of the Student-t interval, one per trial.
    pub lower: Vec<f64>,
    /// Upper end of the Student-t interval, one per trial.
    pub upper: Vec<f64>,
}

/// Learning curve of a `learners x trials` table stored row-major in `data` (row = learner, column = trial):
/// per trial, the mean over learners and its `level` Student-t interval on `learners - 1` degrees of freedom.
///
/// Reads `data` in place, one pass (Welford's update per column), without copying columns. Needs
/// `learners >= 2`, `trials >= 1`, `data.len() == learners * trials`, finite values and `0 < level < 1`.
pub fn learning_curve(
    data: &[f64],
    learners: usize,
    trials: usize,
    level: f64,
) -> Result<LearningCurve> {
    if learners < 2 {
        return Err(err(
            "learners",
            format!("= {learners}; need at least 2 learners for an interval"),
        ));
    }
    if trials == 0 {
        return Err(err("trials", "= 0; need at least 1 trial"));
    }
    if data.len() != learners * trials {
        return Err(err(
            "data",
            format!(
                "has {} values; expected learners x trials = {learners} x {trials} = {}",
                data.len(),
                learners * trials
            ),
        ));
    }
    check_level("level", level)?;
    if let Some(i) = data.iter().position(|v| !v.is_finite()) {
        return Err(err(
            "data",
            format!(
                "value at learner {}, trial {} is {}; all values must be finite",
                i / trials,
                i % trials,
                data[i]
            ),
        ));
    }
    let mut mean = vec![0.0; trials];
    let mut m2 = vec![0.0; trials];
    for (r, row) in data.chunks_exact(trials).enumerate() {
        let k = (r + 1) as f64;
        for ((m, s), &v) in mean.iter_mut().zip(m2.iter_mut()).zip(row) {
            let d = v - *m;
            *m += d / k;
            *s += d * (v - *m);
        }
    }
    let n = learners as f64;
    let t = t_half_width(level, n - 1.0);
    let se: Vec<f64> = m2.iter().map(|s| (s / (n - 1.0) / n).sqrt()).collect();
    let lower = mean.iter().zip(&se).map(|(m, s)| m - t * s).collect();
    let upper = mean.iter().zip(&se).map(|(m, s)| m + t * s).collect();
    Ok(LearningCurve {
        learners,
        level,
        mean,
        se,
        lower,
        upper,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// R's `sleep` data, group 1 (extra hours of sleep, drug 1; Cushny & Peebles via Student 1908).
    const SLEEP_1: [f64; 10] = [0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0];
    /// R's `sleep` data, group 2.
    const SLEEP_2: [f64; 10] = [1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4];

    #[test]
    fn mean_ci_matches_r_t_test_on_sleep() {
        // R: sd(sleep$extra[1:10]) = 1.78901; t.test(sleep$extra[1:10]): mean 0.75,
        // 95 percent confidence interval -0.5297804 2.0297804 (widely reproduced R output);
        // SAS-style summary of the same data: STDERR 0.5657345.
        let ci = mean_ci(&SLEEP_1, 0.95).unwrap();
        assert!((ci.mean - 0.75).abs() < 1e-12);
        assert!((ci.sd - 1.78901).abs() < 5e-6);
        assert!((ci.se - 0.5657345).abs() < 5e-8);
        assert!((ci.lower + 0.5297804).abs() < 5e-8, "{}", ci.lower);
        assert!((ci.upper - 2.0297804).abs() < 5e-8, "{}", ci.upper);
        // t.test(sleep$extra[11:20]): 95 percent confidence interval 0.8976775 3.7623225.
        let ci = mean_ci(&SLEEP_2, 0.95).unwrap();
        assert!((ci.lower - 0.8976775).abs() < 5e-8 && (ci.upper - 3.7623225).abs() < 5e-8);
        assert!((mean(&SLEEP_1).unwrap() - 0.75).abs() < 1e-12);
        assert!((standard_error(&SLEEP_1).unwrap() - 0.5657345).abs() < 5e-8);
    }

    #[test]
    fn pearson_matches_r_cor_on_sleep() {
        // R: cor(sleep$extra[1:10], sleep$extra[11:20]) = 0.7951702.
        let r = pearson(&SLEEP_1, &SLEEP_2).unwrap();
        assert!((r - 0.7951702).abs() < 5e-8, "{r}");
        assert!((pearson(&SLEEP_2, &SLEEP_1).unwrap() - r).abs() < 1e-15);
        let e = pearson(&SLEEP_1, &[1.0; 10]).unwrap_err().to_string();
        assert!(e.starts_with("y:") && e.contains("constant"), "{e}");
        assert!(pearson(&SLEEP_1, &SLEEP_2[..9]).is_err());
    }

    #[test]
    fn learning_curve_columns_match_mean_ci_per_trial() {
        // Two trials: column 0 is sleep group 1, column 1 is sleep group 2, interleaved row-major.
        let data: Vec<f64> = SLEEP_1
            .iter()
            .zip(&SLEEP_2)
            .flat_map(|(a, b)| [*a, *b])
            .collect();
        let lc = learning_curve(&data, 10, 2, 0.95).unwrap();
        assert!((lc.lower[0] + 0.5297804).abs() < 5e-8 && (lc.upper[0] - 2.0297804).abs() < 5e-8);
        assert!((lc.lower[1] - 0.8976775).abs() < 5e-8 && (lc.upper[1] - 3.7623225).abs() < 5e-8);
        assert!((lc.mean[1] - 2.33).abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_an_error_naming_the_problem() {
        assert!(mean(&[]).unwrap_err().to_string().contains("at least 1"));
        assert!(sample_sd(&[1.0])
            .unwrap_err()
            .to_string()
            .contains("at least 2"));
        assert!(mean_ci(&[1.0, f64::NAN], 0.95)
            .unwrap_err()
            .to_string()
            .contains("NaN"));
        assert!(mean_ci(&[1.0, 2.0], 1.5)
            .unwrap_err()
            .to_string()
            .starts_with("level"));
        let e = learning_curve(&[1.0, 2.0, 3.0], 2, 2, 0.95)
            .unwrap_err()
            .to_string();
        assert!(e.contains("2 x 2"), "{e}");
        let e = learning_curve(&[1.0, 2.0, 3.0, f64::INFINITY], 2, 2, 0.95)
            .unwrap_err()
            .to_string();
        assert!(e.contains("learner 1, trial 1"), "{e}");
        assert!(learning_curve(&[1.0, 2.0], 1, 2, 0.95)
            .unwrap_err()
            .to_string()
            .starts_with("learners"));
    }
}
