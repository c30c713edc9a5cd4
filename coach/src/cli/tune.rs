//! `coachgym tune`: find the assist schedule that retains best on training learners, prove it on held-out
//! learners, and write it as a policy file for the rig.

use super::output::emit;
use crate::tune::{text, TuneConfig, TuneOptions};
use crate::{Error, Result};
use clap::{Args, ValueEnum};
use coachgym_env::session::Task;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Set by Ctrl-C: stop after the running generation or chunk, keep finished work, exit telling how to resume.
static STOP: AtomicBool = AtomicBool::new(false);

/// The tasks with an embedded default tune config.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TuneTask {
    /// The PV paper's ball return (`coach/tune-ball-return.toml`).
    BallReturn,
    /// The VT paper's target hitting (`coach/tune-target-hitting.toml`).
    TargetHitting,
}

/// Arguments of `coachgym tune`.
#[derive(Debug, Args)]
pub struct TuneArgs {
    /// Tune config, TOML (or JSON when the name ends in .json).
    #[arg(
        long,
        value_name = "FILE",
        conflicts_with = "task",
        required_unless_present = "task"
    )]
    pub config: Option<PathBuf>,
    /// Run the embedded default config of this task instead of a file.
    #[arg(long, value_enum)]
    pub task: Option<TuneTask>,
    /// Training population seed, overriding the config's (the held-out seed follows unless the config sets it).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Worker threads; 0 = one per core. The report does not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
    /// Out dir: checkpoints, results, tables, plots, report.json and the policy file.
    #[arg(long, value_name = "DIR", default_value = "out/tune")]
    pub out: PathBuf,
    /// Continue an interrupted tune from DIR (same arguments); the report is that of an uninterrupted run.
    #[arg(long)]
    pub resume: bool,
    /// Learners from this population file instead of the config's preset.
    #[arg(long, value_name = "FILE")]
    pub population: Option<PathBuf>,
    /// Print the report as one JSON object on stdout (no progress bars).
    #[arg(long)]
    pub json: bool,
}

/// Runs `coachgym tune`.
pub fn run(a: TuneArgs) -> Result<()> {
    let mut config = match (&a.config, a.task) {
        (Some(p), _) => TuneConfig::load(p)?,
        (None, Some(TuneTask::BallReturn)) => TuneConfig::default_for(Task::BallReturn),
        (None, Some(TuneTask::TargetHitting)) => TuneConfig::default_for(Task::TargetHitting),
        (None, None) => return Err(Error::Argument("give --config FILE or --task TASK".into())),
    };
    if let Some(s) = a.seed {
        config.seed = s;
    }
    config.population = crate::population::load_for(a.population.as_deref(), config.task)?;
    config.validate()?;
    let _ = ctrlc::try_set_handler(|| STOP.store(true, Ordering::SeqCst));
    let started = Instant::now();
    let options = TuneOptions {
        out: &a.out,
        threads: a.threads,
        resume: a.resume,
        stop: &STOP,
        progress: !a.json && std::io::stderr().is_terminal(),
        evaluator: None,
    };
    let report = crate::tune::run(&config, &options)?;
    if a.json {
        emit(&(serde_json::to_string(&report)? + "\n"))
    } else {
        let mut t = text(&report);
        t.push_str(&format!(
            "tables, plots and report.json in {}/ ({} files); {:.1} s\n",
            a.out.display(),
            report.files.len(),
            started.elapsed().as_secs_f64()
        ));
        emit(&t)
    }
}
