//! The seam every sweep backend shares (the CLI's rayon runner, and any other driver such as a Ray cluster
//! driving `coachgym._core`): compute one chunk, save it into an out dir, list the chunks done, summarise an
//! out dir. A chunk is the learners `config.chunk_learners(k)` of one schedule; its id is `(schedule, k)`.
//!
//! - [`run_chunk`]: `(config, schedule, k, threads)` -> [`Chunk`] (the same bits on any machine and thread
//!   count; [`encode_chunk`] / [`decode_chunk`] turn it into the bytes of its Parquet file and back, to ship
//!   it between processes).
//! - [`append_chunk`]: saves a chunk into the out dir's dataset, atomically; a chunk already there is kept
//!   (returns `false`), so a chunk computed twice is harmless.
//! - [`done_chunks`]: the ids of the chunks saved whole, sorted.
//! - [`summary`]: the summary of a finished out dir (either format), streamed chunk by chunk in chunk order:
//!   the same bytes whatever ran the chunks, in what order, on how many threads or after how many resumes.
//!
//! These functions take no lock: a driver that writes one out dir from several processes must not also run
//! `coachgym sweep` into it.

use super::config::SweepConfig;
use super::dataset::{self, DATASET_DIR};
use super::groups::task_tests;
use super::record::LearnerRecord;
use super::reduce::ScheduleReducer;
use super::report::{rank, Summary};
use super::store::{Chunk, JsonlChunks, RESULTS_FILE};
use crate::rollout::{pool, rollouts};
use crate::{Error, Result};
use coachgym_env::session::AnyEnv;
use std::path::{Path, PathBuf};

pub use super::dataset::ChunkId;

/// How a sweep saves its results in the out dir.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Format {
    /// A Parquet dataset, `DIR/results/`, one file per chunk (the default).
    #[default]
    Parquet,
    /// One JSON-lines file, `DIR/results.jsonl`: for small runs to read by eye or with `jq`.
    Jsonl,
}

impl Format {
    /// Its name on the command line (`--format`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Parquet => "parquet",
            Self::Jsonl => "jsonl",
        }
    }

    /// Where results of this format live in the out dir `out`.
    pub fn path(self, out: &Path) -> PathBuf {
        match self {
            Self::Parquet => out.join(DATASET_DIR),
            Self::Jsonl => out.join(RESULTS_FILE),
        }
    }

    /// The format whose results are in `out`, `None` when neither is there.
    pub fn found_in(out: &Path) -> Option<Self> {
        [Self::Parquet, Self::Jsonl]
            .into_iter()
            .find(|f| f.path(out).exists())
    }
}

/// Runs chunk `k` of schedule `schedule` inside `pool`.
pub(crate) fn run_chunk_in(
    pool: &rayon::ThreadPool,
    config: &SweepConfig,
    schedule: usize,
    k: u64,
) -> Result<Chunk> {
    let s = config
        .schedules
        .get(schedule)
        .ok_or_else(|| Error::Argument(format!("schedule {schedule} is not in the config")))?;
    if k >= config.chunks() {
        return Err(Error::Argument(format!(
            "chunk {k} is past the last ({})",
            config.chunks() - 1
        )));
    }
    let options = s.env_options();
    let sessions = rollouts(
        pool,
        || AnyEnv::new(&options),
        &s.policy,
        config.seed,
        config.chunk_learners(k),
    )?;
    Ok(Chunk {
        schedule,
        name: s.name.clone(),
        chunk: k,
        records: sessions.iter().map(LearnerRecord::from).collect(),
    })
}

/// Computes chunk `k` of schedule `schedule` of `config` (checked first) on `threads` threads (0: one per
/// core).
pub fn run_chunk(config: &SweepConfig, schedule: usize, k: u64, threads: usize) -> Result<Chunk> {
    config.validate()?;
    let pool = pool(threads)?;
    pool.install(|| run_chunk_in(&pool, config, schedule, k))
}

/// The bytes of `chunk`'s Parquet file (what [`append_chunk`] writes).
pub fn encode_chunk(config: &SweepConfig, chunk: &Chunk) -> Result<Vec<u8>> {
    super::parquet::encode(config, chunk)
}

/// A chunk from the bytes of its Parquet file, checked against `config`.
pub fn decode_chunk(config: &SweepConfig, bytes: Vec<u8>) -> Result<Chunk> {
    let bad = |m: String| Error::Argument(format!("chunk file: {m}"));
    let (_, c) = super::parquet::decode(bytes::Bytes::from(bytes), config).map_err(bad)?;
    super::store::check_chunk(&c, config).map_err(bad)?;
    Ok(c)
}

/// Saves `chunk` of `config` into the Parquet dataset of the out dir `out` (created if needed), atomically.
/// Returns `false` when the chunk was already there whole (nothing written).
pub fn append_chunk(out: &Path, config: &SweepConfig, chunk: &Chunk) -> Result<bool> {
    dataset::write_chunk(&out.join(DATASET_DIR), config, chunk)
}

/// The chunks of `config` saved whole in the Parquet dataset of the out dir `out`, sorted; each file is
/// checked against `config` (a file of another config is an error). Removes nothing.
pub fn done_chunks(out: &Path, config: &SweepConfig) -> Result<Vec<ChunkId>> {
    dataset::done_chunks(&out.join(DATASET_DIR), config, false)
}

/// Reads chunks back from an out dir, in whatever format it holds.
enum Source {
    Parquet(PathBuf),
    Jsonl(JsonlChunks),
}

impl Source {
    fn open(out: &Path, config: &SweepConfig, format: Format) -> Result<Self> {
        Ok(match format {
            Format::Parquet => Self::Parquet(out.join(DATASET_DIR)),
            Format::Jsonl => Self::Jsonl(JsonlChunks::open(&out.join(RESULTS_FILE), config)?),
        })
    }

    fn read(&mut self, config: &SweepConfig, id: ChunkId) -> Result<Chunk> {
        match self {
            Self::Parquet(dir) => dataset::read_chunk(dir, config, id),
            Self::Jsonl(j) => j.read(config, id),
        }
    }
}

/// Calls `f` with every record of schedule `s`, in learner order, one chunk in memory at a time.
fn each_record(
    source: &mut Source,
    config: &SweepConfig,
    s: usize,
    f: &mut dyn FnMut(&LearnerRecord),
) -> Result<()> {
    for k in 0..config.chunks() {
        source
            .read(config, (s, k))?
            .records
            .iter()
            .for_each(&mut *f);
    }
    Ok(())
}

/// The summary of the finished sweep `config` in the out dir `out`, read in `format`.
pub(crate) fn summary_in(out: &Path, config: &SweepConfig, format: Format) -> Result<Summary> {
    let mut source = Source::open(out, config, format)?;
    let mut metrics = Vec::new();
    let mut values = Vec::new();
    for (s, sc) in config.schedules.iter().enumerate() {
        let mut r = ScheduleReducer::new(sc);
        each_record(&mut source, config, s, &mut |x| r.first(x))?;
        each_record(&mut source, config, s, &mut |x| r.second(x))?;
        let (m, v) = r.finish(config.level);
        metrics.push(m);
        values.push(v);
    }
    let tests = task_tests(config, &values);
    Ok(rank(config, metrics, tests))
}

/// The summary of the finished sweep `config` in the out dir `out` (the Parquet dataset, or `results.jsonl`
/// when that is what it holds).
pub fn summary(out: &Path, config: &SweepConfig) -> Result<Summary> {
    let format = Format::found_in(out)
        .ok_or_else(|| Error::Argument(format!("{}: it holds no sweep results", out.display())))?;
    summary_in(out, config, format)
}

/// Every record of `config` in the out dir `out`, per schedule in learner order: the whole sweep in memory,
/// for small sweeps (tune's, Python's arrays).
pub(crate) fn load_records(
    out: &Path,
    config: &SweepConfig,
    format: Format,
) -> Result<Vec<Vec<LearnerRecord>>> {
    let mut source = Source::open(out, config, format)?;
    let mut all = Vec::new();
    for s in 0..config.schedules.len() {
        let mut v = Vec::new();
        each_record(&mut source, config, s, &mut |r| v.push(r.clone()))?;
        all.push(v);
    }
    Ok(all)
}
