//! `coachgym sweep`: run every schedule of a config on many learners in parallel, save results as they
//! finish, and report the ranking by retention with tables and plots.

use super::args::{whole, whole_usize};
use super::output::emit;
use crate::rollout::MAX_THREADS;
use crate::sweep::{
    execute_in, export, summarise, table, ExecuteOptions, OutDir, SweepConfig, TableLayout,
    DEFAULT_TOML, MAX_LEARNERS,
};
use crate::{Error, Result};
use clap::Args;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Set by Ctrl-C: stop starting chunks, save the running ones, exit telling how to resume.
static STOP: AtomicBool = AtomicBool::new(false);

/// The outcome of installing the Ctrl-C handler, once per process.
static HANDLER: OnceLock<std::result::Result<(), String>> = OnceLock::new();

/// Testing hook: with `COACHGYM_SWEEP_HOLD_AFTER=N` in the environment, the sweep stops saving (and so
/// starting) chunks once N are saved, until it is interrupted. Tests use it to interrupt or kill a sweep
/// that is certainly still running.
pub const HOLD_AFTER_ENV: &str = "COACHGYM_SWEEP_HOLD_AFTER";

/// Installs the Ctrl-C (SIGINT) handler that sets [`STOP`], replacing an inherited "ignore" (a parent that
/// ignores SIGINT must not make the sweep uninterruptible). A sweep whose handler cannot be installed does
/// not start: it could not be stopped without losing its running chunks.
fn install_ctrl_c() -> Result<()> {
    HANDLER
        .get_or_init(|| {
            ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst)).map_err(|e| e.to_string())
        })
        .clone()
        .map_err(|e| {
            Error::Argument(format!(
                "cannot install the Ctrl-C handler ({e}); the sweep does not start, as it could not be \
                 interrupted without losing work"
            ))
        })
}

/// Arguments of `coachgym sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep config, TOML (or JSON when the name ends in .json), at most 1 MiB. Default: the embedded config
    /// (every baseline on both tasks).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Learners per schedule, overriding the config's, 2 to 1000000 (and at most 1 billion learner-trials
    /// over the whole sweep).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<2, MAX_LEARNERS>)]
    pub learners: Option<u64>,
    /// Master seed, overriding the config's.
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = whole::<0, { u64::MAX }>)]
    pub seed: Option<u64>,
    /// Worker threads, 0 to 1024; 0 = one per core. The numbers do not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0, allow_negative_numbers = true,
          value_parser = whole_usize::<0, { MAX_THREADS as u64 }>)]
    pub threads: usize,
    /// Out dir for the results file, tables (CSV, JSON) and plots (SVG, PNG). Locked while the sweep runs:
    /// a second sweep into it is refused.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Print one JSON object on stdout instead of the table (no progress bar).
    #[arg(long)]
    pub json: bool,
    /// Continue an interrupted sweep from its results in DIR (same arguments, same --format); the final
    /// numbers are those of an uninterrupted run. Without it (or --force) existing results are refused.
    #[arg(long)]
    pub resume: bool,
    /// Start over in a DIR that holds an earlier sweep: its results, tables and plots are moved into
    /// DIR/previous-N/ first (nothing is deleted).
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// How results are saved: `parquet` (default), a dataset DIR/results/ with one Parquet file per chunk
    /// (one row per learner and trial; polars, pandas, DuckDB read it), or `jsonl`, one JSON-lines file
    /// DIR/results.jsonl for small runs to read by eye.
    #[arg(long, value_enum, default_value_t = crate::sweep::Format::Parquet)]
    pub format: crate::sweep::Format,
    /// Print the table with every column (intervals of the first 3 trials and of the paired differences,
    /// improvement, learners with a plateau hit, rank-biserial r, raw p) and names in full; by default it fits
    /// 100 columns.
    #[arg(long, conflicts_with = "json")]
    pub wide: bool,
    /// Print the embedded default config (coach/sweep-default.toml) on stdout and exit, to edit and run with
    /// --config: `coachgym sweep --print-config > my.toml`.
    #[arg(long, conflicts_with_all = ["config", "learners", "seed", "threads", "out", "json", "resume", "force", "wide", "format"])]
    pub print_config: bool,
}

/// Runs `coachgym sweep`.
pub fn run(a: SweepArgs) -> Result<()> {
    if a.print_config {
        return emit(DEFAULT_TOML);
    }
    let mut config = match &a.config {
        Some(p) => SweepConfig::load(p)?,
        None => SweepConfig::default_config(),
    };
    if let Some(n) = a.learners {
        config.learners = n;
    }
    if let Some(s) = a.seed {
        config.seed = s;
    }
    let origin = a
        .config
        .as_ref()
        .map_or_else(|| "config".to_string(), |p| p.display().to_string());
    config.validate_as(&origin)?;
    STOP.store(false, Ordering::SeqCst);
    install_ctrl_c()?;
    let hold_after: Option<u64> = std::env::var(HOLD_AFTER_ENV)
        .ok()
        .and_then(|v| v.parse().ok());

    let dir = OutDir::lock(&a.out)?;
    let moved = if a.force { dir.move_aside()? } else { None };

    let show = !a.json && std::io::stderr().is_terminal();
    let bar = crate::progress::bar(
        show,
        config.learners * config.schedules.len() as u64,
        "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} sessions, eta {eta}",
    );
    let started = Instant::now();
    let options = ExecuteOptions {
        out: &a.out,
        threads: a.threads,
        resume: a.resume,
        stop: &STOP,
        format: a.format,
    };
    let mut saved: u64 = 0;
    let mut first = true;
    let results = execute_in(&dir, &config, &options, &mut |done, _| {
        bar.set_position(done);
        if !std::mem::take(&mut first) {
            saved += 1;
        }
        if hold_after.is_some_and(|n| saved >= n) {
            while !STOP.load(Ordering::SeqCst) {
                std::thread::sleep(Duration::from_millis(5));
            }
        }
    });
    bar.finish_and_clear();
    let results = results?;
    let summary = summarise(&results)?;
    let files = export::write_all(&summary, &a.out)?;
    let previous = moved.as_ref().map(|p| p.display().to_string());
    if a.json {
        let v = serde_json::json!({
            "seed": summary.seed,
            "learners": summary.learners,
            "level": summary.level,
            "schedules": summary.schedules,
            "tests": summary.tests,
            "out": a.out.display().to_string(),
            "files": files,
            "previous_run": previous,
        });
        emit(&(serde_json::to_string(&v)? + "\n"))
    } else {
        let layout = if a.wide {
            TableLayout::Wide
        } else {
            TableLayout::Fit
        };
        let mut text = table(&summary, layout);
        if let Some(p) = &previous {
            text.push_str(&format!(
                "the earlier run in {} was moved to {p}/\n",
                a.out.display()
            ));
        }
        text.push_str(&format!(
            "{} sessions in {:.1} s; tables and plots in {}/ ({} files)\n",
            config.learners * config.schedules.len() as u64,
            started.elapsed().as_secs_f64(),
            a.out.display(),
            files.len()
        ));
        emit(&text)
    }
}
