//! `coachgym reproduce vra|ball-return [--learners N] [--seed S] [--threads N] [--json]`: the papers'
//! protocols on synthetic populations, side by side with the papers' figures.

use clap::{Args, ValueEnum};

use super::args::{whole, whole_usize};
use super::output::{emit, outln};
use crate::reproduce::{ball_return, coaching, subjects, vra, DEFAULT_LEARNERS, MAX_LEARNERS};
use crate::rollout::MAX_THREADS;

/// The studies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Study {
    /// The VT paper: VRA-trained group I against group II, target hitting.
    Vra,
    /// The PV paper: alpha = 0.5 guidance in set 2 against control, ball return.
    BallReturn,
    /// Ball return: baseline schedules against no help on the same learners, by thirds of baseline skill.
    BallReturnCoaching,
    /// Target hitting: baseline schedules against no help on the same learners, by thirds of baseline skill.
    TargetHittingCoaching,
}

/// Arguments of `coachgym reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Which paper's experiment.
    #[arg(value_enum)]
    pub study: Study,
    /// Learners per group, 2 to 10000.
    #[arg(long, default_value_t = DEFAULT_LEARNERS, allow_negative_numbers = true,
          value_parser = whole::<2, MAX_LEARNERS>)]
    pub learners: u64,
    /// Master seed.
    #[arg(long, default_value_t = 1, value_parser = whole::<0, { u64::MAX }>, allow_negative_numbers = true)]
    pub seed: u64,
    /// Worker threads, 0 to 1024 (0: one per core).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true,
          value_parser = whole_usize::<0, { MAX_THREADS as u64 }>)]
    pub threads: usize,
    /// Learners from this population file instead of the embedded default.
    #[arg(long, value_name = "FILE")]
    pub population: Option<std::path::PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// A paper's subjects placed among samples of simulated learners ([`subjects::place`]): a title, then one
/// row per statistic, or a note when the groups were too small to sample.
fn subject_table<'a>(
    out: &mut String,
    title: &str,
    rows: impl Iterator<Item = (String, &'a subjects::SubjectCheck)>,
) {
    outln!(out, "{title} ({} draws a group)", subjects::DRAWS);
    outln!(
        out,
        "  {:<28} {:>9} {:>9} {:>8} {:>7}",
        "statistic",
        "paper",
        "sim",
        "share<=",
        "p"
    );
    let mut any = false;
    for (label, c) in rows {
        any = true;
        outln!(
            out,
            "  {label:<28} {:>9.4} {:>9.4} {:>8.3} {:>7.3}",
            c.paper,
            c.simulated,
            c.share_at_or_below,
            c.p
        );
    }
    if !any {
        outln!(
            out,
            "  (fewer learners than the paper's subjects: no samples)"
        );
    }
}

fn list(v: &[f64], digits: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.digits$}"))
        .collect::<Vec<_>>()
        .join("  ")
}

/// Runs `coachgym reproduce`.
pub fn run(a: ReproduceArgs) -> crate::Result<()> {
    let mut out = String::new();
    let task = match a.study {
        Study::Vra | Study::TargetHittingCoaching => coachgym_env::session::Task::TargetHitting,
        Study::BallReturn | Study::BallReturnCoaching => coachgym_env::session::Task::BallReturn,
    };
    let population = crate::population::load_for(a.population.as_deref(), task)?;
    let population = population.as_ref();
    match a.study {
        Study::Vra => {
            let s = vra::run(a.learners, a.seed, a.threads, population)?;
            if a.json {
                return emit(&(serde_json::to_string(&s)? + "\n"));
            }
            outln!(
                out,
                "VT paper (VRA, target hitting): {} learners per group, seed {}",
                s.learners,
                s.seed
            );
            outln!(
                out,
                "final-block RMSE reduction: {:.3} (paper about {:.2})",
                s.final_block_rmse_reduction,
                s.paper_final_block_rmse_reduction
            );
            outln!(
                out,
                "blocks                      1      2      3      4      5      6"
            );
            outln!(
                out,
                "points        VRA      {}",
                list(&s.score_by_block.vra, 3)
            );
            outln!(
                out,
                "              control  {}",
                list(&s.score_by_block.control, 3)
            );
            outln!(
                out,
                "skill index   VRA      {}",
                list(&s.skill_index_by_block.vra, 3)
            );
            outln!(
                out,
                "              control  {}",
                list(&s.skill_index_by_block.control, 3)
            );
            outln!(
                out,
                "RMSE (m/s)    VRA      {}",
                list(&s.rmse_by_block.vra, 3)
            );
            outln!(
                out,
                "              control  {}",
                list(&s.rmse_by_block.control, 3)
            );
            outln!(
                out,
                "c (blocks 2-6)  sim           {}",
                list(&s.time_scale_by_block, 3)
            );
            outln!(
                out,
                "                paper Table 1 {}",
                list(&s.paper_time_scale_by_block, 3)
            );
            outln!(
                out,
                "SD of c         sim           {}",
                list(&s.time_scale_sd_by_block, 3)
            );
            outln!(
                out,
                "                paper Table 1 {}",
                list(&s.paper_time_scale_sd_by_block, 3)
            );
            outln!(
                out,
                "c >= 0.99 before block 6: {:.0}% of group I",
                100.0 * s.share_reaching_c_one
            );
            subject_table(
                &mut out,
                "five-subject samples: where Table 1's five subjects fall among five learners of group I",
                s.five_subjects.iter().map(|c| (c.statistic.to_string(), c)),
            );
            outln!(
                out,
                "RMSE p (Wilcoxon, Bonferroni x6) {}",
                list(&s.p_by_block.rmse, 4)
            );
            let w = &s.rmse_block1_vs_block6;
            outln!(
                out,
                "RMSE block 1 -> 6 (paired signed-rank): VRA {:+.4} m/s p = {:.2e}, control {:+.4} m/s p = {:.2e}",
                w.vra.mean_change,
                w.vra.p,
                w.control.mean_change,
                w.control.p
            );
        }
        Study::BallReturn => {
            let s = ball_return::run(a.learners, a.seed, a.threads, population)?;
            if a.json {
                return emit(&(serde_json::to_string(&s)? + "\n"));
            }
            let (i, p) = (&s.improvement, &s.paper_improvement);
            outln!(
                out,
                "PV paper (ball return): {} learners per group, seed {}",
                s.learners,
                s.seed
            );
            outln!(
                out,
                "improvement (m)      set 2 sim  paper   set 3 sim  paper"
            );
            outln!(
                out,
                "  control            {:.4}    {:.4}  {:.4}    {:.4}",
                i.control.set2,
                p.control.set2,
                i.control.set3,
                p.control.set3
            );
            outln!(
                out,
                "  assisted           {:.4}    {:.4}  {:.4}    {:.4}",
                i.assisted.set2,
                p.assisted.set2,
                i.assisted.set3,
                p.assisted.set3
            );
            let (sd, ps) = (&s.improvement_sd, &s.paper_improvement_sd);
            outln!(
                out,
                "SD of improvement    {:.4}    {:.4}  {:.4}    {:.4}  (control)",
                sd.control.set2,
                ps.control.set2,
                sd.control.set3,
                ps.control.set3
            );
            outln!(
                out,
                "                     {:.4}    {:.4}  {:.4}    {:.4}  (assisted)",
                sd.assisted.set2,
                ps.assisted.set2,
                sd.assisted.set3,
                ps.assisted.set3
            );
            let w = &s.washout;
            outln!(
                out,
                "washout (assisted): end of set 2 {:.4} m, first washout trial {:.4} m, plateau (trials 21-40) {:.4} m; half way back after {} trials",
                w.end_of_set2_m,
                w.first_trial_m,
                w.plateau_m,
                w.half_way_trials
            );
            outln!(out, "rebound: back within 10% of the post-rebound level after {} trials (PV Eq. 1 fit: {:.1})", s.rebound_recovery_trials, s.eq1_fit_recovery_trials);
            match s.recovery_to_set2_level_trials {
                Some(k) => outln!(
                    out,
                    "         back within 10% of the guided set-2 level after {k} trials"
                ),
                None => outln!(
                    out,
                    "         never back within 10% of the guided set-2 level in set 3"
                ),
            }
            outln!(
                out,
                "miss rate by set: control {}, assisted {}",
                list(&s.miss_rate.control, 3),
                list(&s.miss_rate.assisted, 3)
            );
            let t = &s.anova;
            outln!(out, "ANOVA on improvements: group F {:.2} p {:.3}; set F {:.2} p {:.3}; interaction F {:.2} p {:.3}",
                t.group[0], t.group[1], t.set[0], t.set[1], t.interaction[0], t.interaction[1]);
            let rows = [
                ("control", &s.six_subjects.control),
                ("assisted", &s.six_subjects.assisted),
            ]
            .into_iter()
            .flat_map(|(group, checks)| {
                checks
                    .iter()
                    .zip(subjects::LABELS)
                    .map(move |(c, label)| (format!("{group} {label}"), c))
            });
            subject_table(
                &mut out,
                "six-subject samples: where Table 1's six subjects fall among six learners of each group",
                rows,
            );
        }
        Study::BallReturnCoaching | Study::TargetHittingCoaching => {
            let s = if a.study == Study::BallReturnCoaching {
                coaching::run(a.learners, a.seed, a.threads, population)?
            } else {
                coaching::run_target_hitting(a.learners, a.seed, a.threads, population)?
            };
            if a.json {
                return emit(&(serde_json::to_string(&s)? + "\n"));
            }
            if a.study == Study::BallReturnCoaching {
                outln!(
                    out,
                    "ball return coaching: {} learners, seed {}; retention = mean error of test trials {}-{}",
                    s.learners,
                    s.seed,
                    coaching::REBOUND + 1,
                    ball_return::SET
                );
            } else {
                outln!(
                    out,
                    "target hitting coaching: {} learners, seed {}; retention = mean wall error of the test block (a miss 1 m)",
                    s.learners,
                    s.seed
                );
            }
            outln!(out, "no help: {:.4} m", s.no_help_retention_m);
            outln!(out, "schedule            retention  diff all (p)        least-skilled third  most-skilled third");
            for r in &s.schedules {
                let d =
                    |v: &coaching::VsNoHelp| format!("{:+.4} ({:.1e})", v.mean_difference_m, v.p);
                outln!(
                    out,
                    "{:<18}  {:.4}     {:<18}  {:<19}  {}",
                    r.name,
                    r.retention_m,
                    d(&r.all),
                    d(&r.least_skilled),
                    d(&r.most_skilled)
                );
            }
        }
    }
    emit(&out)
}
