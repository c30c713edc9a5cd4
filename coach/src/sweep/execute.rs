//! Running a sweep: every (schedule, chunk of learners) pair on rayon, each chunk saved the moment it finishes.

use super::chunk::{load_records, run_chunk_in, ChunkId, Format};
use super::config::SweepConfig;
use super::dataset::{done_chunks, DatasetWriter};
use super::outdir::OutDir;
use super::record::LearnerRecord;
use super::store::{Chunk, ResultsSink, ResultsWriter};
use crate::rollout::pool;
use crate::{Error, Result};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

/// A finished sweep: where its results are. The records stay on disk; [`super::summarise`] streams them.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResults {
    /// The config that produced them.
    pub config: SweepConfig,
    /// The out dir.
    pub out: PathBuf,
    /// The format of the results in it.
    pub format: Format,
}

impl SweepResults {
    /// Every learner's record, per schedule (config order), in learner order: the whole sweep read into
    /// memory, for small sweeps only (tune's, Python's arrays). `records()[s][i]` is learner `i` of schedule
    /// `s`.
    pub fn records(&self) -> Result<Vec<Vec<LearnerRecord>>> {
        load_records(&self.out, &self.config, self.format)
    }
}

/// How to run a sweep.
#[derive(Debug)]
pub struct ExecuteOptions<'a> {
    /// Out dir; the results (`format`'s path inside it) are created with the dir. [`execute`] locks it for
    /// the run.
    pub out: &'a Path,
    /// rayon threads (0: one per core). The numbers do not depend on it.
    pub threads: usize,
    /// Continue from the results there. Without it existing results are an error (naming `--resume` and
    /// `--force`), never overwritten.
    pub resume: bool,
    /// Set (by a Ctrl-C handler) to stop starting chunks; running chunks finish and are saved.
    pub stop: &'a AtomicBool,
    /// How results are saved (default: the Parquet dataset).
    pub format: Format,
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
    let format = options.format;
    let path = format.path(dir.path());
    let other = match format {
        Format::Parquet => Format::Jsonl,
        Format::Jsonl => Format::Parquet,
    };
    if other.path(dir.path()).exists() {
        return Err(Error::Argument(format!(
            "--out {}: {} holds an earlier sweep saved as {}; use --format {}, or start over with --force \
             (which moves the earlier run into {}/previous-N/, deleting nothing)",
            dir.path().display(),
            other.path(dir.path()).display(),
            other.name(),
            other.name(),
            dir.path().display()
        )));
    }
    if !options.resume && path.exists() {
        return Err(Error::Argument(format!(
            "--out {}: {} holds an earlier sweep; continue it with --resume, or start over with --force \
             (which moves the earlier run into {}/previous-N/, deleting nothing)",
            dir.path().display(),
            path.display(),
            dir.path().display()
        )));
    }
    let (writer, mut chunks): (Box<dyn ResultsSink>, Vec<ChunkId>) = match (format, options.resume)
    {
        (Format::Jsonl, true) => {
            let (w, c) = ResultsWriter::resume(&path, config)?;
            (
                Box::new(w),
                c.iter().map(|c| (c.schedule, c.chunk)).collect(),
            )
        }
        (Format::Jsonl, false) => (Box::new(ResultsWriter::create(&path, config)?), Vec::new()),
        (Format::Parquet, resume) => {
            let done = if resume && path.exists() {
                done_chunks(&path, config, true)?
            } else if resume {
                return Err(Error::Argument(format!(
                    "--resume: {}: there are no results to continue; run without --resume",
                    path.display()
                )));
            } else {
                std::fs::create_dir_all(&path).map_err(|source| Error::Io {
                    path: path.display().to_string(),
                    source,
                })?;
                Vec::new()
            };
            let w = DatasetWriter {
                dir: path.clone(),
                config: config.clone(),
            };
            (Box::new(w), done)
        }
    };
    let mut writer = writer;
    chunks.sort_unstable();
    let units: Vec<(usize, u64)> = (0..config.schedules.len())
        .flat_map(|s| (0..config.chunks()).map(move |k| (s, k)))
        .filter(|id| chunks.binary_search(id).is_err())
        .collect();
    let total = config.learners * config.schedules.len() as u64;
    let size = |&(_, k): &ChunkId| config.chunk_learners(k).count() as u64;
    let mut done: u64 = chunks.iter().map(size).sum();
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
                        let _ = tx.send(run_chunk_in(&pool, config, s, k));
                    }
                })
            })
        });
        for result in rx {
            // Only the chunk's id outlives the saving: the records are on disk.
            let saved =
                result.and_then(|c: Chunk| writer.append(&c).map(|()| (c.schedule, c.chunk)));
            match saved {
                Ok(id) => {
                    done += size(&id);
                    chunks.push(id);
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
    Ok(SweepResults {
        config: config.clone(),
        out: dir.path().to_owned(),
        format,
    })
}
