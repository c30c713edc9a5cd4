//! Running a sweep: every (schedule, chunk of learners) pair on rayon, each chunk saved the moment it finishes.

use super::config::SweepConfig;
use super::outdir::OutDir;
use super::record::LearnerRecord;
use super::store::{Chunk, ResultsSink, ResultsWriter};
use crate::rollout::{pool, rollouts};
use crate::{Error, Result};
use coachgym_env::session::AnyEnv;
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

/// Every learner's record, per schedule (config order), in learner order.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResults {
    /// The config that produced them.
    pub config: SweepConfig,
    /// `records[s][i]`: learner `i` of schedule `s`.
    pub records: Vec<Vec<LearnerRecord>>,
}

/// How to run a sweep.
#[derive(Debug)]
pub struct ExecuteOptions<'a> {
    /// Out dir; the results file is `RESULTS_FILE` inside it (created with the dir). [`execute`] locks it
    /// for the run.
    pub out: &'a Path,
    /// rayon threads (0: one per core). The numbers do not depend on it.
    pub threads: usize,
    /// Continue from the results file. Without it an existing results file is an error (naming `--resume`
    /// and `--force`), never overwritten.
    pub resume: bool,
    /// Set (by a Ctrl-C handler) to stop starting chunks; running chunks finish and are saved.
    pub stop: &'a AtomicBool,
}

/// Runs one chunk of one schedule.
pub(crate) fn run_chunk(
    pool: &rayon::ThreadPool,
    config: &SweepConfig,
    schedule: usize,
    chunk: u64,
) -> Result<Chunk> {
    let s = &config.schedules[schedule];
    let options = s.env_options();
    let learners = config.chunk_learners(chunk);
    // Called from inside `pool`, so the learners of the chunk share its threads with the other chunks.
    let sessions = rollouts(
        pool,
        || AnyEnv::new(&options),
        &s.policy,
        config.seed,
        learners,
    )?;
    Ok(Chunk {
        schedule,
        name: s.name.clone(),
        chunk,
        records: sessions.iter().map(LearnerRecord::from).collect(),
    })
}

/// Runs (or, with `resume`, finishes) `config`, calling `progress(sessions_done, sessions_total)` after every
/// saved chunk. Interrupted through `options.stop`, it returns [`Error::Interrupted`] once running chunks
/// are saved, with a message telling how to resume. The whole config is checked before anything runs, and
/// the out dir is locked ([`OutDir::lock`]) while it runs.
pub fn execute(
    config: &SweepConfig,
    options: &ExecuteOptions<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<SweepResults> {
    config.validate()?;
    let dir = OutDir::lock(options.out)?;
    execute_in(&dir, config, options, progress)
}

/// [`execute`] in an out dir the caller has locked (and keeps locked, for example while it writes tables and
/// plots after the run); `options.out` is ignored for `dir`.
pub fn execute_in(
    dir: &OutDir,
    config: &SweepConfig,
    options: &ExecuteOptions<'_>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<SweepResults> {
    config.validate()?;
    let path = dir.results();
    if !options.resume && path.exists() {
        return Err(Error::Argument(format!(
            "--out {}: {} holds an earlier sweep; continue it with --resume, or start over with --force \
             (which moves the earlier run into {}/previous-N/, deleting nothing)",
            dir.path().display(),
            path.display(),
            dir.path().display()
        )));
    }
    let (mut writer, mut chunks) = if options.resume {
        ResultsWriter::resume(&path, config)?
    } else {
        (ResultsWriter::create(&path, config)?, Vec::new())
    };
    let writer: &mut dyn ResultsSink = &mut writer;
    let units: Vec<(usize, u64)> = (0..config.schedules.len())
        .flat_map(|s| (0..config.chunks()).map(move |k| (s, k)))
        .filter(|&(s, k)| !chunks.iter().any(|c| c.schedule == s && c.chunk == k))
        .collect();
    let total = config.learners * config.schedules.len() as u64;
    let mut done: u64 = chunks.iter().map(|c| c.records.len() as u64).sum();
    progress(done, total);

    let pool = pool(options.threads)?;
    let abort = AtomicBool::new(false);
    let halted = || options.stop.load(Ordering::SeqCst) || abort.load(Ordering::SeqCst);
    // A worker hands its finished chunk over and waits until the saver has taken it: finished chunks never
    // pile up unsaved, and a saver that pauses (between chunks) pauses the starting of new ones.
    let (tx, rx) = mpsc::sync_channel::<Result<Chunk>>(0);
    let mut first_error: Option<Error> = None;
    std::thread::scope(|scope| {
        scope.spawn(|| {
            pool.install(|| {
                units.par_iter().for_each_with(tx, |tx, &(s, k)| {
                    if !halted() {
                        let _ = tx.send(run_chunk(&pool, config, s, k));
                    }
                })
            })
        });
        for result in rx {
            let saved = result.and_then(|c| writer.append(&c).map(|()| c));
            match saved {
                Ok(c) => {
                    done += c.records.len() as u64;
                    chunks.push(c);
                    progress(done, total);
                }
                Err(e) => {
                    abort.store(true, Ordering::SeqCst);
                    first_error.get_or_insert(e);
                }
            }
        }
    });
    if let Some(e) = first_error {
        return Err(e);
    }
    let expected = config.schedules.len() as u64 * config.chunks();
    if (chunks.len() as u64) < expected {
        return Err(Error::Interrupted(format!(
            "interrupted: {done} of {total} sessions are saved in {}; run the same command with --resume to \
             continue",
            path.display()
        )));
    }
    chunks.sort_by_key(|c| (c.schedule, c.chunk));
    let mut records = vec![Vec::with_capacity(config.learners as usize); config.schedules.len()];
    for c in chunks {
        records[c.schedule].extend(c.records);
    }
    Ok(SweepResults {
        config: config.clone(),
        records,
    })
}
