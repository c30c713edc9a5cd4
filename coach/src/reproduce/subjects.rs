//! The PV paper's Table 1 per subject, and where a paper's small-group statistics fall among same-sized samples of a simulated group.
//!
//! Table 1 of the PV paper lists each subject's improvement from set 1 to set 2 and to set 3 (group A, the
//! control group, subjects A-F; group B, the predictive-vision group, G-L) beside the "All data" means. A
//! statistic of six people is itself a draw: the SD of six values falls within 0.41-1.60 times the
//! population's SD (95%, chi-squared with 5 degrees of freedom). So besides comparing a simulated group's statistic with the paper's, this module asks how
//! often six learners drawn at random (without replacement) from the simulated group give a statistic at or
//! below the paper's, and reports the two-sided predictive p-value. A small p says the paper's six people are
//! unlikely to come from the simulated population; a large one says the difference is within what six people
//! vary by. [`place`] does the same for any paper's subjects (the VT paper's five in `vra.rs`).

use coachgym_env::rng::{stream, Purpose};
use coachgym_stats::{pearson, subsample_checks};
use serde::Serialize;

use super::ball_return::ByGroup;
use super::{finite_mean, finite_sd};
use crate::Result;

/// The PV paper's Table 1, group A (control), subjects A-F: improvement (m) from set 1 to set 2 and to set 3.
pub const PAPER_SUBJECTS_CONTROL: [[f64; 2]; 6] = [
    [0.0135, 0.0691],
    [0.0909, 0.0838],
    [0.0608, 0.0507],
    [0.0489, 0.0782],
    [0.0802, 0.0744],
    [0.0178, 0.0258],
];

/// The PV paper's Table 1, group B (alpha = 0.5 guidance in set 2), subjects G-L, as above.
pub const PAPER_SUBJECTS_ASSISTED: [[f64; 2]; 6] = [
    [0.0853, 0.0293],
    [0.170, 0.0346],
    [0.155, 0.0725],
    [0.244, 0.0813],
    [0.0379, 0.0261],
    [0.107, 0.0758],
];

/// Samples drawn per group.
pub const DRAWS: usize = 10_000;

/// The statistics of a group's per-subject improvements, in [`group_statistics`] order.
pub const NAMES: [&str; 6] = [
    "improvement_set2_m",
    "improvement_set3_m",
    "improvement_sd_set2_m",
    "improvement_sd_set3_m",
    "sd_ratio_set3_to_set2",
    "correlation_set2_set3",
];

/// [`NAMES`] as the text output prints them.
pub const LABELS: [&str; 6] = [
    "mean set 2 (m)",
    "mean set 3 (m)",
    "SD set 2 (m)",
    "SD set 3 (m)",
    "SD ratio set 3 / 2",
    "corr. set 2, set 3",
];

/// One statistic of a paper's small group: the paper's value (its subjects), the simulated group's (all its
/// learners), and where the paper's falls among samples of as many learners from the simulated group.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SubjectCheck {
    /// The statistic's name.
    pub statistic: &'static str,
    /// From the paper's subjects.
    pub paper: f64,
    /// Over every learner of the simulated group with complete data (the population value).
    pub simulated: f64,
    /// Share of the samples whose statistic is at or below the paper's.
    pub share_at_or_below: f64,
    /// Two-sided predictive p-value, `min(1, 2 min(share at or below, share at or above))`.
    pub p: f64,
}

/// Places the paper's subjects among [`DRAWS`] samples of `paper.len()` learners of `simulated` (without
/// replacement, from the `Resample` stream of `(seed, key)`), statistic by statistic. Empty when `simulated`
/// has fewer learners than the paper has subjects (a study run with `--learners` below that).
pub fn place<T: Copy, const M: usize>(
    (seed, key): (u64, u64),
    simulated: &[T],
    paper: &[T],
    names: [&'static str; M],
    statistics: fn(&[T]) -> [f64; M],
) -> Result<Vec<SubjectCheck>> {
    if simulated.len() < paper.len() {
        return Ok(Vec::new());
    }
    let observed = statistics(paper);
    let population = statistics(simulated);
    let mut rng = stream(seed, key, 0, Purpose::Resample);
    let placed = subsample_checks(
        simulated,
        paper.len(),
        DRAWS,
        observed,
        &mut rng,
        statistics,
    )?;
    Ok((0..M)
        .map(|m| SubjectCheck {
            statistic: names[m],
            paper: observed[m],
            simulated: population[m],
            share_at_or_below: placed[m].share_at_or_below,
            p: placed[m].p,
        })
        .collect())
}

/// Mean improvement to set 2 and set 3, their sample SDs, the SD ratio (set 3 / set 2) and the correlation of
/// the two improvements (Pearson, the PV paper's Fig. 9), of `subjects` (`[set 2, set 3]` each); NaN where a
/// statistic is undefined (fewer than 2 subjects, or a constant column for the correlation).
pub fn group_statistics(subjects: &[[f64; 2]]) -> [f64; 6] {
    let col = |s: usize| subjects.iter().map(|x| x[s]).collect::<Vec<_>>();
    let (i2, i3) = (col(0), col(1));
    let (s2, s3) = (finite_sd(i2.iter().copied()), finite_sd(i3.iter().copied()));
    [
        finite_mean(i2.iter().copied()),
        finite_mean(i3.iter().copied()),
        s2,
        s3,
        s3 / s2,
        pearson(&i2, &i3).unwrap_or(f64::NAN),
    ]
}

/// The checks of both groups: `control` and `assisted` are the simulated learners' `[set 2, set 3]`
/// improvements (learners with a set of misses only left out), each group sampled from its own stream of
/// `seed`, so the same run gives the same shares.
pub fn checks(
    seed: u64,
    control: &[[f64; 2]],
    assisted: &[[f64; 2]],
) -> Result<ByGroup<Vec<SubjectCheck>>> {
    Ok(ByGroup {
        control: place(
            (seed, 0),
            control,
            &PAPER_SUBJECTS_CONTROL,
            NAMES,
            group_statistics,
        )?,
        assisted: place(
            (seed, 1),
            assisted,
            &PAPER_SUBJECTS_ASSISTED,
            NAMES,
            group_statistics,
        )?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reproduce::ball_return::{PAPER_IMPROVEMENT, PAPER_IMPROVEMENT_SD};

    #[test]
    fn table1_subjects_give_its_all_data_row_and_sds() {
        // Table 1 prints "All data" to three significant figures; the SDs the project quotes are two.
        for (subjects, g) in [(&PAPER_SUBJECTS_CONTROL, 0), (&PAPER_SUBJECTS_ASSISTED, 1)] {
            let s = group_statistics(subjects);
            for k in 0..2 {
                let paper = PAPER_IMPROVEMENT[2 * g + k];
                // Half a unit of the third significant figure.
                let half_unit = 0.5 * 10f64.powi(paper.log10().floor() as i32 - 2);
                assert!((s[k] - paper).abs() <= half_unit, "{k}: {} {paper}", s[k]);
                let paper_sd = PAPER_IMPROVEMENT_SD[2 * g + k];
                assert!(
                    (s[2 + k] - paper_sd).abs() < 0.0006,
                    "{k}: {} {paper_sd}",
                    s[2 + k]
                );
            }
        }
        // Fig. 9's correlations: 0.58 (group A) below 0.64 (group B), as the paper says.
        let (a, b) = (
            group_statistics(&PAPER_SUBJECTS_CONTROL)[5],
            group_statistics(&PAPER_SUBJECTS_ASSISTED)[5],
        );
        assert!(
            (a - 0.5827).abs() < 1e-4 && (b - 0.6417).abs() < 1e-4,
            "{a} {b}"
        );
    }

    #[test]
    fn a_simulated_group_like_the_paper_is_not_flagged_and_an_unlike_one_is() {
        // The paper's own subjects, repeated, are a population whose six-samples straddle its statistics.
        let like: Vec<[f64; 2]> = PAPER_SUBJECTS_CONTROL
            .iter()
            .cycle()
            .take(60)
            .copied()
            .collect();
        let place_control = |sim: &[[f64; 2]]| {
            place(
                (1, 0),
                sim,
                &PAPER_SUBJECTS_CONTROL,
                NAMES,
                group_statistics,
            )
            .unwrap()
        };
        let c = place_control(&like);
        assert!(c[0].p > 0.2 && c[1].p > 0.2, "{c:?}");
        // Shifted up by 5 cm (about 2 SDs of a subject), every six-sample mean lies above the paper's.
        let far: Vec<[f64; 2]> = like.iter().map(|x| [x[0] + 0.05, x[1] + 0.05]).collect();
        let f = place_control(&far);
        for m in &f[..2] {
            assert!(m.share_at_or_below == 0.0 && m.p == 0.0, "{m:?}");
        }
        // A shift moves no SD and no correlation.
        assert!(f[2].p > 0.2 && f[5].p > 0.2, "{f:?}");
        assert_eq!(place_control(&like)[3].p, c[3].p, "same seed, same shares");
    }

    #[test]
    fn fewer_learners_than_subjects_give_no_samples() {
        let five = &PAPER_SUBJECTS_CONTROL[..5];
        let c = place(
            (1, 0),
            five,
            &PAPER_SUBJECTS_CONTROL,
            NAMES,
            group_statistics,
        )
        .unwrap();
        assert!(c.is_empty());
        assert_eq!(checks(1, five, five).unwrap().assisted.len(), 0);
    }
}
