//! coachgym-stats: descriptive summaries, the PV Eq. 1 learning-curve fit, ANOVA with Tukey HSD, rank tests.
//!
//! The statistics the two papers ran, and the paired ones their designs allow: the PV paper's exponential
//! learning curve (PV Eq. 1) fitted by Levenberg-Marquardt, two-way ANOVA with Tukey's HSD (PV paper), Wilcoxon
//! rank-sum and signed-rank tests with Bonferroni correction (VT paper), means with Student-t intervals; for
//! designs where every subject meets every condition, the paired comparison ([`paired`]: mean difference,
//! signed-rank test, effect sizes) and the Friedman test ([`friedman`]); and, to read a small published study
//! against a large simulated one, the share of random subsamples of the study's size whose statistic falls at
//! or beyond the published value ([`subsample_checks`]).
//!
//! Every function validates its input and returns an [`Error`] naming the argument for empty input, NaN or
//! infinite values, too few samples or an unbalanced design. Distributions come from `statrs`, except the
//! studentized range, which `statrs` lacks ([`ptukey`], [`qtukey`]; cross-checked against `anofox-statistics`).
//! The crate depends on nothing of coachgym; its tests check it against R's published outputs.
//!
//! ```
//! use coachgym_stats::{signed_rank, WilcoxonOptions};
//! // R: wilcox.test(x, y, paired = TRUE) gives V = 40, p = 0.0390625 (Hollander & Wolfe's depression data).
//! let x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30];
//! let y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29];
//! let t = signed_rank(&x, &y, WilcoxonOptions::default()).unwrap();
//! assert_eq!(t.statistic, 40.0);
//! assert!((t.p - 0.0390625).abs() < 1e-12);
//! ```

mod anova;
mod check;
mod correction;
mod curve_fit;
mod descriptive;
mod error;
mod friedman;
mod paired;
mod rank_null;
mod ranks;
mod studentized_range;
mod subsample;
mod tukey;
mod wilcoxon;

pub use error::{Error, Result};
pub use ranks::Ranks;

pub use anova::{one_way_anova, two_way_anova, AnovaRow, OneWayAnova, ResidualRow, TwoWayAnova};
pub use correction::bonferroni;
pub use curve_fit::{
    eq1, fit_learning_curve, fit_learning_curve_at, CurveFit, FitStatus, FitSummary,
};
pub use descriptive::{
    learning_curve, mean, mean_ci, mean_ci_from_moments, pearson, sample_sd, standard_error,
    LearningCurve, MeanCi,
};
pub use friedman::{friedman, Friedman};
pub use paired::{paired, Paired};
pub use studentized_range::{ptukey, qtukey};
pub use subsample::{subsample_checks, SubsampleCheck};
pub use tukey::{tukey_hsd, TukeyComparison};
pub use wilcoxon::{rank_sum, signed_rank, Alternative, PMethod, RankTest, WilcoxonOptions};
