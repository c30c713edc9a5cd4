//! The results file: JSON lines, a header with the resolved config, then one line per finished chunk of
//! learners of one schedule, appended as chunks finish; `--resume` reads it back and continues.
//!
//! ```text
//! {"format":"coachgym-sweep-results","version":2,"config":{...}}
//! {"schedule":3,"name":"br-stepped","chunk":0,"records":[{"learner":0,"error_m":[0.21,null,...],...},...]}
//! ```
//! Each line is written whole in one write and synced before the next, and the out dir is locked, so lines
//! never interleave. A kill can still leave a torn last line; resuming drops it (and truncates the file
//! there) and runs that chunk again. Chunks are keyed, so the order of lines does not matter.

use super::check::MAX_CHUNK_TRIALS;
use super::config::{SweepConfig, MAX_CONFIG_BYTES};
use super::record::LearnerRecord;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};

/// Name of the results file inside the out dir.
pub const RESULTS_FILE: &str = "results.jsonl";
/// The `format` of the header line.
pub const FORMAT: &str = "coachgym-sweep-results";
/// The version this build writes and reads: 2 since records hold their measured values in single precision
/// (`LearnerRecord`), so a version-1 file, whose doubles would mix with them, is refused on `--resume`.
pub const VERSION: u32 = 2;

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    format: String,
    version: u32,
    config: SweepConfig,
}

/// One finished chunk: learners `config.chunk_learners(chunk)` of schedule `schedule`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Chunk {
    /// Index of the schedule in the config.
    pub schedule: usize,
    /// Its name (checked on resume).
    pub name: String,
    /// Chunk index within the schedule.
    pub chunk: u64,
    /// One record per learner of the chunk, in learner order.
    pub records: Vec<LearnerRecord>,
}

/// Where a sweep's finished chunks go, one call per chunk: a chunk is saved whole and durably, or not at all.
/// The JSON-lines [`ResultsWriter`] is the one store today; another format needs only another implementation.
pub trait ResultsSink {
    /// Saves one finished chunk before returning.
    fn append(&mut self, chunk: &Chunk) -> Result<()>;
}

/// Appends chunks to the results file: each line goes out in one write of the whole line and is synced to
/// disk before the next; a write that fails part-way is cut back, so the file always ends at a line boundary
/// while this process lives. (A kill in the middle of a write can still leave a torn last line, without its
/// newline: [`ResultsWriter::resume`] drops it.)
#[derive(Debug)]
pub struct ResultsWriter {
    file: File,
    path: PathBuf,
    /// Length of the file up to the last whole line, bytes.
    len: u64,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Longest line `--resume` reads back, bytes: a results line of [`MAX_CHUNK_TRIALS`] learner-trials at 128
/// bytes each, or a header with the largest config, with room to spare. A longer line is not a results file.
fn max_line(config: &SweepConfig) -> usize {
    let trials = config
        .schedules
        .iter()
        .map(|s| s.protocol().len() as u64)
        .max()
        .unwrap_or(0);
    let chunk_trials = config.chunk.min(config.learners).saturating_mul(trials);
    let chunk_line = chunk_trials.min(MAX_CHUNK_TRIALS).saturating_mul(128) + (1 << 16);
    chunk_line.max(4 * MAX_CONFIG_BYTES) as usize
}

impl ResultsWriter {
    /// Starts a new results file at `path` with the header for `config`. An existing file is an error: the
    /// sweep refuses it first, naming `--resume` and `--force`; this never truncates one.
    pub fn create(path: &Path, config: &SweepConfig) -> Result<Self> {
        let file = OpenOptions::new()
            .append(true)
            .create_new(true)
            .open(path)
            .map_err(io(path))?;
        let mut w = Self {
            file,
            path: path.to_owned(),
            len: 0,
        };
        let header = Header {
            format: FORMAT.into(),
            version: VERSION,
            config: config.clone(),
        };
        w.line(&serde_json::to_string(&header)?)?;
        Ok(w)
    }

    /// Opens the results file at `path` to continue the sweep `config`: checks the header, drops a torn last
    /// line, validates every chunk, and returns the writer (appending) with the chunks already done. Lines
    /// are read one at a time, each at most a bounded length.
    pub fn resume(path: &Path, config: &SweepConfig) -> Result<(Self, Vec<Chunk>)> {
        let bad = |m: String| Error::Argument(format!("--resume: {}: {m}", path.display()));
        let file = OpenOptions::new()
            .read(true)
            .append(true)
            .open(path)
            .map_err(|e| {
                bad(format!(
                    "cannot open the results file ({e}); run without --resume"
                ))
            })?;
        let limit = max_line(config);
        let mut reader = BufReader::new(&file);
        let mut good_end: u64 = 0;
        let mut chunks: Vec<Chunk> = Vec::new();
        let mut header_seen = false;
        let mut line_no = 0;
        let mut buf = Vec::new();
        loop {
            buf.clear();
            let n = (&mut reader)
                .take(limit as u64 + 1)
                .read_until(b'\n', &mut buf)
                .map_err(io(path))?;
            if n == 0 {
                break;
            }
            line_no += 1;
            if buf.last() != Some(&b'\n') {
                if buf.len() > limit {
                    return Err(bad(format!(
                        "line {line_no} is longer than {limit} bytes: this is not a results file of this config"
                    )));
                }
                break; // torn last line (no newline): the chunk is run again
            }
            let last = reader.fill_buf().map_err(io(path))?.is_empty();
            let line = std::str::from_utf8(&buf[..buf.len() - 1])
                .map_err(|_| "it is not UTF-8 text".to_string());
            if !header_seen {
                let h: Header = line
                    .and_then(|l| serde_json::from_str(l).map_err(|e| e.to_string()))
                    .map_err(|e| bad(format!("line 1 is not a results header ({e})")))?;
                if h.format != FORMAT || h.version != VERSION {
                    return Err(bad(format!(
                        "format {} version {} is not {FORMAT} version {VERSION}",
                        h.format, h.version
                    )));
                }
                if serde_json::to_value(&h.config)? != serde_json::to_value(config)? {
                    return Err(bad(
                        "it was written by a different config (seed, learners, chunk, level or schedules \
                         differ); use the same arguments, or start over with --force (which moves this run \
                         aside)"
                            .into(),
                    ));
                }
                header_seen = true;
            } else {
                match line.and_then(|l| serde_json::from_str::<Chunk>(l).map_err(|e| e.to_string()))
                {
                    Ok(c) => {
                        check_chunk(&c, config).map_err(|m| bad(format!("line {line_no}: {m}")))?;
                        if chunks
                            .iter()
                            .any(|o| o.schedule == c.schedule && o.chunk == c.chunk)
                        {
                            return Err(bad(format!(
                                "line {line_no}: chunk {} of {} is there twice",
                                c.chunk, c.name
                            )));
                        }
                        chunks.push(c);
                    }
                    Err(_) if last => break, // torn last line that happens to end in a newline
                    Err(e) => return Err(bad(format!("line {line_no} is not a chunk ({e})"))),
                }
            }
            good_end += n as u64;
        }
        if !header_seen {
            return Err(bad(
                "it has no complete header line; start over with --force".into(),
            ));
        }
        drop(reader);
        file.set_len(good_end).map_err(io(path))?;
        Ok((
            Self {
                file,
                path: path.to_owned(),
                len: good_end,
            },
            chunks,
        ))
    }

    /// Writes `text` and a newline in one write, then syncs; on failure cuts the file back to its last whole
    /// line.
    fn line(&mut self, text: &str) -> Result<()> {
        let mut buf = Vec::with_capacity(text.len() + 1);
        buf.extend_from_slice(text.as_bytes());
        buf.push(b'\n');
        let written = self
            .file
            .write_all(&buf)
            .and_then(|()| self.file.sync_data());
        if let Err(e) = written {
            let _ = self.file.set_len(self.len);
            return Err(io(&self.path)(e));
        }
        self.len += buf.len() as u64;
        Ok(())
    }
}

impl ResultsSink for ResultsWriter {
    fn append(&mut self, chunk: &Chunk) -> Result<()> {
        self.line(&serde_json::to_string(chunk)?)
    }
}

/// Checks that a chunk read back belongs to `config`.
pub(crate) fn check_chunk(c: &Chunk, config: &SweepConfig) -> std::result::Result<(), String> {
    let s = config
        .schedules
        .get(c.schedule)
        .ok_or_else(|| format!("schedule index {} is not in the config", c.schedule))?;
    if s.name != c.name {
        return Err(format!(
            "schedule {} is named {}, not {}",
            c.schedule, s.name, c.name
        ));
    }
    if c.chunk >= config.chunks() {
        return Err(format!(
            "chunk {} is past the last ({})",
            c.chunk,
            config.chunks() - 1
        ));
    }
    let want: Vec<u64> = config.chunk_learners(c.chunk).collect();
    let got: Vec<u64> = c.records.iter().map(|r| r.learner).collect();
    if want != got {
        return Err(format!(
            "chunk {} of {} holds learners {got:?}, expected {want:?}",
            c.chunk, c.name
        ));
    }
    let n = s.protocol().len();
    if let Some(r) = c.records.iter().find(|r| !r.has_trials(n)) {
        return Err(format!(
            "learner {} of {} does not have {n} trials",
            r.learner, c.name
        ));
    }
    Ok(())
}

/// A finished results file read back one chunk at a time: an index of where each chunk's line starts, then
/// one line read and parsed per chunk.
#[derive(Debug)]
pub struct JsonlChunks {
    reader: BufReader<File>,
    path: PathBuf,
    /// `(schedule, chunk)` and the offset of its line, sorted.
    index: Vec<((usize, u64), u64)>,
}

/// The key fields of a chunk line (the records are skipped, not kept).
#[derive(Deserialize)]
struct Key {
    schedule: usize,
    chunk: u64,
}

impl JsonlChunks {
    /// Indexes the results file at `path` (its header must be `config`'s).
    pub fn open(path: &Path, config: &SweepConfig) -> Result<Self> {
        let bad = |m: String| Error::Argument(format!("{}: {m}", path.display()));
        let file = File::open(path).map_err(io(path))?;
        let mut reader = BufReader::new(file);
        let mut index = Vec::new();
        let mut offset = 0u64;
        let mut buf = Vec::new();
        let mut first = true;
        loop {
            buf.clear();
            let n = reader.read_until(b'\n', &mut buf).map_err(io(path))?;
            if n == 0 || buf.last() != Some(&b'\n') {
                break;
            }
            if first {
                let h: Header = serde_json::from_slice(&buf)
                    .map_err(|e| bad(format!("line 1 is not a results header ({e})")))?;
                if serde_json::to_value(&h.config)? != serde_json::to_value(config)? {
                    return Err(bad("it was written by a different config".into()));
                }
                first = false;
            } else {
                let k: Key = serde_json::from_slice(&buf)
                    .map_err(|e| bad(format!("a chunk line does not parse ({e})")))?;
                index.push(((k.schedule, k.chunk), offset));
            }
            offset += n as u64;
        }
        index.sort_unstable();
        Ok(Self {
            reader,
            path: path.to_owned(),
            index,
        })
    }

    /// Reads chunk `id` (checked against `config`).
    pub fn read(&mut self, config: &SweepConfig, id: (usize, u64)) -> Result<Chunk> {
        let bad = |m: String| Error::Argument(format!("{}: {m}", self.path.display()));
        let at = self
            .index
            .binary_search_by_key(&id, |e| e.0)
            .map_err(|_| bad(format!("chunk {} of schedule {} is missing", id.1, id.0)))?;
        let offset = self.index[at].1;
        use std::io::Seek;
        self.reader
            .seek(std::io::SeekFrom::Start(offset))
            .map_err(io(&self.path))?;
        let mut line = Vec::new();
        self.reader
            .read_until(b'\n', &mut line)
            .map_err(io(&self.path))?;
        let c: Chunk = serde_json::from_slice(&line)
            .map_err(|e| bad(format!("chunk {} of schedule {}: {e}", id.1, id.0)))?;
        check_chunk(&c, config).map_err(bad)?;
        Ok(c)
    }
}
