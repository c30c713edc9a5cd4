//! `coachgym tune`: search assist schedules for the best retention on training learners, prove the winner on
//! learners the tuner never saw, and write it as a policy file the rig loads.
//!
//! Steps, each resumable: the hand-written baselines on the training learners (a sweep, `train/`), one CMA-ES
//! run per search space (`search-<name>.json` checkpoints), the winner and the papers' methods, no help and the
//! best hand-written baseline on the held-out learners (a sweep, `test/`), then the paired statistics, plots,
//! the report and the policy file.

mod compare;
mod config;
mod family;
mod objective;
mod plot;
mod remote;
mod report;

pub use compare::{Comparison, Third};
pub use config::{
    BaselineConfig, SearchConfig, TestConfig, TuneConfig, BALL_RETURN_TOML, TARGET_HITTING_TOML,
};
pub use family::{Param, SearchPolicy, Shape};
pub use objective::{evaluate_policy, Measure, RetentionObjective, Score};
pub use remote::{
    evaluate_candidate, tune_config_from_wire, tune_config_to_wire, CandidateEvaluator,
};
pub use report::{text, TuneReport, FORMAT};

use crate::optimise::{minimise, Outcome, RunOptions};
use crate::rollout::pool;
use crate::sweep::{
    execute, ExecuteOptions, ScheduleConfig, SweepConfig, SweepResults, RESULTS_FILE,
};
use crate::{Error, Result};
use coachgym_baselines::{Constant, PolicyFile, PolicySpec};
use coachgym_env::session::{Task, TrialKind};
use coachgym_rig::{BallReturnTask, RigTask, TargetHittingTask};
use indicatif::ProgressBar;
use report::{CurveLine, Deploy, GenerationLine, SearchLine, TestLine, TrainLine};
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// How to run a tune.
pub struct TuneOptions<'a> {
    /// Out dir (checkpoints, results, plots, report, policy file).
    pub out: &'a Path,
    /// Worker threads; 0 = one per core. The report does not depend on it.
    pub threads: usize,
    /// Continue an interrupted tune from the out dir.
    pub resume: bool,
    /// Ctrl-C: stop after the running generation or chunk, keeping finished work.
    pub stop: &'a AtomicBool,
    /// Draw progress bars on stderr.
    pub progress: bool,
    /// Evaluates every generation's candidates elsewhere (Ray workers) instead of on the local pool
    /// (`None`: locally). The report is the same bits either way.
    pub evaluator: Option<&'a dyn CandidateEvaluator>,
}

/// Learners per results-file line of the tune's sweeps.
const CHUNK: u64 = 8;

fn bar(show: bool, len: u64, what: &str) -> ProgressBar {
    crate::progress::bar(
        show,
        len,
        &format!("{{spinner}} [{{elapsed_precise}}] {what} {{wide_bar}} {{pos}}/{{len}} {{msg}}"),
    )
}

/// Runs a sweep of `schedules` into `dir` (resuming its results file when asked and present).
fn sweep(
    c: &TuneConfig,
    schedules: Vec<ScheduleConfig>,
    seed: u64,
    learners: u64,
    dir: &Path,
    o: &TuneOptions<'_>,
    what: &str,
) -> Result<SweepResults> {
    let config = SweepConfig {
        seed,
        learners,
        chunk: CHUNK,
        level: c.level,
        schedules,
    };
    let b = bar(o.progress, learners * config.schedules.len() as u64, what);
    let resume = o.resume && dir.join(RESULTS_FILE).exists();
    let options = ExecuteOptions {
        out: dir,
        threads: o.threads,
        resume,
        stop: o.stop,
        // Tune's sweeps are small (its learner counts): JSON lines, whole in memory for the scores.
        format: crate::sweep::Format::Jsonl,
    };
    let r = execute(&config, &options, &mut |done, _| b.set_position(done));
    b.finish_and_clear();
    r
}

fn search_line(name: &str, kind: &str, space: &crate::optimise::Space, o: &Outcome) -> SearchLine {
    let mut so_far = f64::INFINITY;
    let generations = o
        .generations
        .iter()
        .map(|g| {
            let mut v: Vec<f64> = g.candidates.iter().map(|c| c.value).collect();
            v.sort_by(f64::total_cmp);
            let best = v[0];
            so_far = so_far.min(best);
            GenerationLine {
                generation: g.generation,
                best_m: best,
                median_m: if v.len() % 2 == 1 {
                    v[v.len() / 2]
                } else {
                    0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2])
                },
                best_so_far_m: so_far,
                sigma: g.sigma,
            }
        })
        .collect();
    SearchLine {
        name: name.into(),
        kind: kind.into(),
        dims: space.dims.clone(),
        population: o.population,
        generations,
        termination: o.termination.clone(),
        best_objective_m: o.best.value,
        best_generation: o.best_generation,
        best_parameters: space
            .dims
            .iter()
            .map(|d| d.name.clone())
            .zip(o.best.x.iter().copied())
            .collect(),
    }
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Runs the whole tune and writes its files; returns the report (also written as `report.json`).
pub fn run(c: &TuneConfig, o: &TuneOptions<'_>) -> Result<TuneReport> {
    c.validate()?;
    std::fs::create_dir_all(o.out).map_err(io(o.out))?;
    let pool = pool(o.threads)?;
    let probe = c.schedule("probe", PolicySpec::NoAssist);
    let measure = Measure::new(&probe, c.assist_penalty_m);
    let options = probe.env_options();
    let coached = c.protocol().count(TrialKind::Coached);

    // 1. The hand-written baselines on the training learners.
    let baselines = c.baselines();
    let train = sweep(
        c,
        baselines
            .iter()
            .map(|b| c.schedule(&b.name, b.policy.clone()))
            .collect(),
        c.seed,
        c.learners,
        &o.out.join("train"),
        o,
        "baselines (training)",
    )?;
    let train_baselines: Vec<TrainLine> = baselines
        .iter()
        .zip(&train.records()?)
        .map(|(b, r)| TrainLine {
            name: b.name.clone(),
            score: measure.score(r),
        })
        .collect();

    // 2. One CMA-ES run per search space, on the same training learners.
    let mut searches = Vec::new();
    let mut best: Option<(usize, Vec<f64>, f64)> = None;
    for (k, s) in c.search.iter().enumerate() {
        let space = s.policy.space(coached);
        let settings = crate::optimise::Settings {
            seed: c.optimiser.seed.wrapping_add(k as u64),
            ..c.optimiser.clone()
        };
        let objective = remote::search_objective(c, k, &pool);
        let external = o.evaluator.map(|e| remote::Search(e, k));
        let b = bar(
            o.progress,
            settings.generations as u64,
            &format!("search {}", s.name),
        );
        let describe = |v: f64| format!("best {:.2} mm", 1e3 * v);
        let identity = serde_json::json!({
            "task": c.task, "preset": c.preset, "protocol": c.protocol(), "rebound_trials": probe.rebound_trials(),
            "seed": c.seed, "learners": c.learners, "assist_penalty_m": c.assist_penalty_m, "search": s,
        });
        let ck = o.out.join(format!("search-{}.json", s.name));
        let run = RunOptions {
            pool: &pool,
            checkpoint: Some(&ck),
            resume: o.resume,
            identity,
            bar: &b,
            describe: &describe,
            stop: o.stop,
            external: external
                .as_ref()
                .map(|e| e as &dyn crate::optimise::Evaluate),
        };
        let outcome = minimise(&space, &settings, &objective, &run);
        b.finish_and_clear();
        let outcome = outcome?;
        if best
            .as_ref()
            .is_none_or(|(_, _, v)| outcome.best.value < *v)
        {
            best = Some((k, outcome.best.x.clone(), outcome.best.value));
        }
        searches.push(search_line(&s.name, s.policy.kind(), &space, &outcome));
    }
    let (k, x, _) = best.expect("at least one search");
    let winner = &c.search[k];
    let policy = winner.policy.policy(coached, &x);
    let winner_train = evaluate_policy(&pool, &options, &measure, &policy, c.seed, c.learners)?;

    // 3. The held-out comparison: tuned, no help, the papers' methods, the best hand-written baseline.
    let no_help = baselines
        .iter()
        .find(|b| b.policy == PolicySpec::NoAssist)
        .expect("validated");
    let best_baseline = train_baselines
        .iter()
        .zip(&baselines)
        .filter(|(_, b)| b.policy != PolicySpec::NoAssist)
        .min_by(|a, b| a.0.score.objective_m.total_cmp(&b.0.score.objective_m))
        .map(|(_, b)| b.clone())
        .unwrap_or_else(|| no_help.clone());
    let train_note = train_baselines
        .iter()
        .filter(|b| b.score.objective_m < winner_train.objective_m)
        .map(|b| b.name.clone())
        .reduce(|a, b| format!("{a}, {b}"))
        .map(|names| {
            format!(
                "hand-written baselines beat the tuned schedule on the training learners themselves ({names}): the \
                 search spaces do not contain them, or the search did not reach them"
            )
        });
    let tuned_name = format!("tuned-{}", winner.name);
    let mut arms: Vec<(String, String, PolicySpec)> = vec![
        (tuned_name.clone(), "tuned".into(), policy.clone()),
        (no_help.name.clone(), "no help".into(), PolicySpec::NoAssist),
    ];
    let mut push = |name: &str, role: &str, p: PolicySpec| match arms.iter_mut().find(|a| a.2 == p)
    {
        Some(a) if a.1 != "tuned" && a.1 != role => a.1 = format!("{}; {role}", a.1),
        Some(_) => {}
        None => arms.push((name.into(), role.into(), p)),
    };
    let pv = PolicySpec::Constant(Constant { alpha: 0.5, c: 1.0 });
    let pv_name = baselines
        .iter()
        .find(|b| b.policy == pv)
        .map_or("pv-constant-0.5".into(), |b| b.name.clone());
    push(&pv_name, "PV paper: constant alpha = 0.5", pv);
    if c.task == Task::TargetHitting {
        let vt = PolicySpec::Vra(Box::default());
        let vt_name = baselines
            .iter()
            .find(|b| b.policy == vt)
            .map_or("vt-vra".into(), |b| b.name.clone());
        push(&vt_name, "VT paper: VRA", vt);
    }
    push(
        &best_baseline.name,
        "best hand-written baseline (training)",
        best_baseline.policy.clone(),
    );
    let test_seed = c.test_seed();
    let test_dir = o.out.join("test");
    let test = sweep(
        c,
        arms.iter()
            .map(|(n, _, p)| c.schedule(n, p.clone()))
            .collect(),
        test_seed,
        c.test.learners,
        &test_dir,
        o,
        "held-out",
    )?;
    let summary = crate::sweep::summarise(&test)?;
    let test_records = test.records()?;
    let mut files: Vec<String> = crate::sweep::export::write_all(&summary, &test_dir)?
        .into_iter()
        .map(|f| format!("test/{f}"))
        .collect();
    let values: Vec<_> = test
        .config
        .schedules
        .iter()
        .zip(&test_records)
        .map(|(s, r)| crate::sweep::schedule_metrics(s, r, c.level))
        .collect();
    let tuned_plateau = &values[0].1.plateau;
    let others: Vec<compare::Arm<'_>> = arms[1..]
        .iter()
        .zip(&values[1..])
        .map(|((n, role, _), (_, v))| compare::Arm {
            name: n,
            role,
            plateau: &v.plateau,
        })
        .collect();
    let comparisons = compare::overall(tuned_plateau, &others, c.level);
    let skill = &values[1].1.segment_means[0];
    let thirds = compare::by_thirds(tuned_plateau, &others, skill, c.level);
    let verdict = compare::verdict(&comparisons, test_seed, c.test.learners, c.level);
    let test_lines: Vec<TestLine> = arms
        .iter()
        .zip(&values)
        .zip(&test_records)
        .map(|(((n, role, _), (m, _)), r)| TestLine {
            name: n.clone(),
            role: role.clone(),
            retention_m: m.retention.plateau_m,
            score: measure.score(r),
            miss_rate: m.miss_rate,
        })
        .collect();
    let curves: Vec<CurveLine> = values
        .iter()
        .map(|(m, _)| CurveLine {
            name: m.name.clone(),
            error_m: m.curve.iter().map(|p| p.error_m.mean).collect(),
            alpha: m.curve.iter().map(|p| p.alpha).collect(),
            c: m.curve.iter().map(|p| p.c).collect(),
        })
        .collect();

    // 4. The policy file, checked by the rig's own rule.
    let file = PolicyFile::new(c.task, tuned_name.clone(), policy.clone());
    let policy_file = format!("tuned-{}.policy.json", c.task.name());
    file.save(&o.out.join(&policy_file))?;
    let check = match c.task {
        Task::BallReturn => {
            BallReturnTask::new(Default::default()).and_then(|t| t.check_policy(&file))
        }
        Task::TargetHitting => {
            TargetHittingTask::new(Default::default()).and_then(|t| t.check_policy(&file))
        }
    };
    let deploy = Deploy {
        policy_file: policy_file.clone(),
        rig_accepts: check.is_ok(),
        refusal: check.err().map(|e| e.to_string()),
    };
    files.push(policy_file);

    let mut report = TuneReport {
        format: FORMAT,
        config: c.clone(),
        train_seed: c.seed,
        train_learners: c.learners,
        test_seed,
        test_learners: c.test.learners,
        objective: format!(
            "mean over learners of the plateau retention error (test trials after the first {}, misses discarded){}",
            probe.rebound_trials(),
            if c.assist_penalty_m > 0.0 {
                format!(" + {} m x mean coached alpha", c.assist_penalty_m)
            } else {
                String::new()
            }
        ),
        searches,
        train_baselines,
        winner: winner.name.clone(),
        policy,
        winner_train,
        best_baseline: best_baseline.name.clone(),
        train_note,
        test: test_lines,
        comparisons,
        thirds,
        verdict,
        curves,
        deploy,
        files,
    };
    report.files.extend(plot::write_plots(&report, o.out)?);
    report.files.push("report.json".into());
    let path = o.out.join("report.json");
    std::fs::write(&path, serde_json::to_string_pretty(&report)? + "\n").map_err(io(&path))?;
    Ok(report)
}
