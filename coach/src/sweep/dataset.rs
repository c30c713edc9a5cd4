//! The results as a Parquet dataset: `DIR/results/`, one file per finished chunk
//! (`s0003-c0000012.parquet`: schedule 3, chunk 12; see [`super::parquet`] for the columns), each written
//! aside (`.s0003-c0000012.parquet.tmp`) and renamed into place, so a file under its final name is always
//! whole. `--resume` lists the whole files, checks each against the config, and removes what a kill left
//! behind (a `.tmp` file, or a file that is not whole Parquet); those chunks run again.

use super::config::SweepConfig;
use super::parquet::{decode, encode};
use super::store::{check_chunk, Chunk, ResultsSink};
use crate::{Error, Result};
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Name of the dataset dir inside the out dir.
pub const DATASET_DIR: &str = "results";

/// A finished chunk's id: (schedule index, chunk index).
pub type ChunkId = (usize, u64);

/// The file name of chunk `k` of schedule `s`.
pub fn file_name(s: usize, k: u64) -> String {
    format!("s{s:04}-c{k:07}.parquet")
}

/// The chunk id a dataset file name stands for, `None` for any other name.
fn parse_name(name: &str) -> Option<ChunkId> {
    let rest = name.strip_prefix('s')?.strip_suffix(".parquet")?;
    let (s, k) = rest.split_once("-c")?;
    let digits = |x: &str, n: usize| x.len() == n && x.bytes().all(|b| b.is_ascii_digit());
    (digits(s, 4) && digits(k, 7)).then(|| Some((s.parse().ok()?, k.parse().ok()?)))?
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Reads the file at `path` as a chunk of `config`, checking it belongs there (its name, schedule, learners
/// and trials). `Ok(None)` when the file is not whole Parquet (a torn or partial file).
fn read_file(path: &Path, config: &SweepConfig, id: ChunkId) -> Result<Option<Chunk>> {
    let bad = |m: String| Error::Argument(format!("--resume: {}: {m}", path.display()));
    let file = File::open(path).map_err(io(path))?;
    let chunk = match decode(file, config) {
        Ok((_, c)) => c,
        Err(m) if m.starts_with("it is not a whole Parquet file") => return Ok(None),
        Err(m) => {
            return Err(bad(format!(
            "{m}; use the same arguments, or start over with --force (which moves this run aside)"
        )))
        }
    };
    if (chunk.schedule, chunk.chunk) != id {
        return Err(bad(format!(
            "it holds chunk {} of schedule {}, not what its name says",
            chunk.chunk, chunk.schedule
        )));
    }
    check_chunk(&chunk, config).map_err(bad)?;
    Ok(Some(chunk))
}

/// The whole, checked chunk files of `config` in the dataset dir `dir`, sorted by (schedule, chunk); a missing
/// dir holds none. With `clean`, removes what a kill left (`.tmp` files, files that are not whole Parquet);
/// without it leaves them (another process may be writing). Reads one file at a time.
pub fn done_chunks(dir: &Path, config: &SweepConfig, clean: bool) -> Result<Vec<ChunkId>> {
    let mut done = Vec::new();
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(done),
        Err(e) => return Err(io(dir)(e)),
    };
    for entry in entries {
        let entry = entry.map_err(io(dir))?;
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') && name.ends_with(".parquet.tmp") {
            if clean {
                std::fs::remove_file(&path).map_err(io(&path))?;
            }
            continue;
        }
        let Some(id) = parse_name(&name) else {
            continue;
        };
        match read_file(&path, config, id)? {
            Some(_) => done.push(id),
            None if clean => std::fs::remove_file(&path).map_err(io(&path))?,
            None => {}
        }
    }
    done.sort_unstable();
    Ok(done)
}

/// Reads chunk `id` of `config` from the dataset dir `dir`.
pub fn read_chunk(dir: &Path, config: &SweepConfig, id: ChunkId) -> Result<Chunk> {
    let path = dir.join(file_name(id.0, id.1));
    read_file(&path, config, id)?.ok_or_else(|| {
        Error::Argument(format!(
            "{}: it is not a whole Parquet file; run the sweep again with --resume",
            path.display()
        ))
    })
}

/// Writes `chunk` of `config` into the dataset dir `dir` (created if needed): aside, synced, renamed into
/// place, the dir synced. A whole file of the chunk already there is kept: returns `false` (nothing written),
/// so saving a chunk twice is harmless.
pub fn write_chunk(dir: &Path, config: &SweepConfig, chunk: &Chunk) -> Result<bool> {
    let id = (chunk.schedule, chunk.chunk);
    let name = file_name(id.0, id.1);
    let path = dir.join(&name);
    if path.exists() && read_file(&path, config, id)?.is_some() {
        return Ok(false);
    }
    check_chunk(chunk, config).map_err(Error::Argument)?;
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let bytes = encode(config, chunk)?;
    let tmp = dir.join(format!(".{name}.tmp"));
    let mut f = File::create(&tmp).map_err(io(&tmp))?;
    let written = f.write_all(&bytes).and_then(|()| f.sync_all());
    drop(f);
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(&tmp)(e));
    }
    std::fs::rename(&tmp, &path).map_err(io(&path))?;
    // Make the rename durable (on Unix a dir opens read-only and syncs; elsewhere this is skipped).
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(true)
}

/// The dataset as a [`ResultsSink`]: [`write_chunk`] per chunk.
#[derive(Debug)]
pub struct DatasetWriter {
    /// The dataset dir.
    pub dir: PathBuf,
    /// The sweep's config.
    pub config: SweepConfig,
}

impl ResultsSink for DatasetWriter {
    fn append(&mut self, chunk: &Chunk) -> Result<()> {
        write_chunk(&self.dir, &self.config, chunk).map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_round_trip_and_others_are_ignored() {
        assert_eq!(parse_name(&file_name(3, 12)), Some((3, 12)));
        assert_eq!(file_name(3, 12), "s0003-c0000012.parquet");
        for other in [
            "s3-c12.parquet",
            ".s0003-c0000012.parquet.tmp",
            "x.parquet",
            "s0003-c000001x.parquet",
        ] {
            assert_eq!(parse_name(other), None, "{other}");
        }
    }
}
