//! A sweep whose chunks are computed elsewhere (Ray workers), on the seam of [`super::chunk`]: compute one
//! chunk to record bytes (its Parquet file), and a store that saves records into the out dir once per chunk
//! id, lists the chunks done and finishes the sweep with `coachgym sweep`'s summary, tables and plots.
//!
//! The record bytes are opaque to the caller. The store is the out dir of `coachgym sweep --out` (its lock,
//! its Parquet dataset, its streamed summary), so either can continue the other's out dir.

use super::chunk::{
    append_chunk, decode_chunk, encode_chunk, run_chunk, summary_in, ChunkId, Format,
};
use super::config::SweepConfig;
use super::outdir::OutDir;
use super::report::Summary;
use super::table::{table, TableLayout};
use crate::{Error, Result};
use indicatif::ProgressBar;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Every chunk of `config`, schedule by schedule, in chunk order.
pub fn chunk_ids(config: &SweepConfig) -> Vec<ChunkId> {
    (0..config.schedules.len())
        .flat_map(|s| (0..config.chunks()).map(move |k| (s, k)))
        .collect()
}

/// The resolved config as sent to workers: JSON holding any population files' learners, so a worker reads
/// no file.
pub fn config_to_wire(config: &SweepConfig) -> Result<String> {
    Ok(serde_json::to_string(config)?)
}

/// The config a worker received from [`config_to_wire`], validated.
pub fn config_from_wire(text: &str) -> Result<SweepConfig> {
    let c: SweepConfig = serde_json::from_str(text)
        .map_err(|e| Error::Config(format!("config (as sent to a worker): {e}")))?;
    c.validate()?;
    Ok(c)
}

/// Computes chunk `id` of `config` on `threads` threads (0: one per core) and returns its record bytes, for
/// [`ChunkStore::append`]. The same bits as the chunk `coachgym sweep` computes.
pub fn compute_chunk(config: &SweepConfig, id: ChunkId, threads: usize) -> Result<Vec<u8>> {
    let chunk = run_chunk(config, id.0, id.1, threads)?;
    encode_chunk(config, &chunk)
}

/// A finished sweep: its summary, the table `coachgym sweep` prints, and the files written into the out dir.
#[derive(Debug)]
pub struct Finished {
    /// The summary (as `summary.json`).
    pub summary: Summary,
    /// The ranking table, fitting 100 columns.
    pub table: String,
    /// Files written (tables, plots), names inside the out dir.
    pub files: Vec<String>,
}

/// An out dir being filled by records computed elsewhere; locked while it lives.
pub struct ChunkStore {
    dir: OutDir,
    out: PathBuf,
    config: SweepConfig,
    done: BTreeSet<ChunkId>,
    sessions: u64,
    bar: ProgressBar,
}

impl ChunkStore {
    /// Locks `out` (created) and starts its Parquet dataset for `config`, or with `resume` continues it
    /// (removing what a kill left). Existing results without `resume`, or results saved as JSON lines, are
    /// refused. With `progress`, a bar on stderr shows the learners saved, learners per second, the ETA and
    /// the chunks saved.
    pub fn open(out: &Path, config: &SweepConfig, resume: bool, progress: bool) -> Result<Self> {
        config.validate()?;
        let dir = OutDir::lock(out)?;
        let path = Format::Parquet.path(out);
        let bad = |m: String| Err(Error::Argument(format!("--out {}: {m}", out.display())));
        if Format::Jsonl.path(out).exists() {
            return bad(
                "it holds a sweep saved as JSON lines; finish it with `coachgym sweep --format jsonl --resume`"
                    .into(),
            );
        }
        let done: BTreeSet<ChunkId> = match (resume, path.exists()) {
            (true, true) => super::dataset::done_chunks(&path, config, true)?
                .into_iter()
                .collect(),
            (true, false) => {
                return bad("there are no results to continue; run without --resume".into())
            }
            (false, true) => {
                return bad(format!(
                    "{} holds an earlier sweep; continue it with --resume",
                    path.display()
                ))
            }
            (false, false) => {
                std::fs::create_dir_all(&path).map_err(|source| Error::Io {
                    path: path.display().to_string(),
                    source,
                })?;
                BTreeSet::new()
            }
        };
        let sessions = done
            .iter()
            .map(|&(_, k)| config.chunk_learners(k).count() as u64)
            .sum();
        let bar = crate::progress::bar(
            progress,
            config.learners * config.schedules.len() as u64,
            "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} learners, {per_sec}, eta {eta}, {msg}",
        );
        let store = Self {
            dir,
            out: out.to_owned(),
            config: config.clone(),
            done,
            sessions,
            bar,
        };
        store.show();
        store.bar.reset_eta();
        Ok(store)
    }

    fn show(&self) {
        self.bar.set_position(self.sessions);
        self.bar.set_message(format!(
            "{}/{} chunks",
            self.done.len(),
            chunk_ids(&self.config).len()
        ));
    }

    /// The chunks saved so far, in id order.
    pub fn done(&self) -> Vec<ChunkId> {
        self.done.iter().copied().collect()
    }

    /// The chunks still to compute, in id order.
    pub fn missing(&self) -> Vec<ChunkId> {
        chunk_ids(&self.config)
            .into_iter()
            .filter(|id| !self.done.contains(id))
            .collect()
    }

    /// Learner sessions saved so far.
    pub fn sessions(&self) -> u64 {
        self.sessions
    }

    /// Saves one record from [`compute_chunk`] durably; returns its id and whether it was new (a chunk saved
    /// already, from a retried or duplicated task, is not written again). A record that does not belong to
    /// the config is refused, naming the problem.
    pub fn append(&mut self, record: &[u8]) -> Result<(ChunkId, bool)> {
        let chunk = decode_chunk(&self.config, record.to_vec())
            .map_err(|e| Error::Argument(format!("a worker's chunk record: {e}")))?;
        let id = (chunk.schedule, chunk.chunk);
        if self.done.contains(&id) {
            return Ok((id, false));
        }
        let new = append_chunk(&self.out, &self.config, &chunk)?;
        self.done.insert(id);
        self.sessions += chunk.records.len() as u64;
        self.show();
        Ok((id, new))
    }

    /// With every chunk saved, reads the results back as `coachgym sweep` does and writes the summary, tables
    /// and plots into the out dir. Missing chunks are an error naming how many, keeping the out dir for
    /// `--resume`.
    pub fn finish(self) -> Result<Finished> {
        self.bar.finish_and_clear();
        let missing = self.missing().len();
        if missing > 0 {
            return Err(Error::Interrupted(format!(
                "interrupted: {} of {} chunks are saved in {}; run the same command with --resume to continue",
                self.done.len(),
                self.done.len() + missing,
                Format::Parquet.path(&self.out).display()
            )));
        }
        let summary = summary_in(&self.out, &self.config, Format::Parquet)?;
        let files = super::export::write_all(&summary, &self.out)?;
        let table = table(&summary, TableLayout::Fit);
        drop(self.dir);
        Ok(Finished {
            summary,
            table,
            files,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{execute, summarise, ExecuteOptions};
    use std::sync::atomic::AtomicBool;

    const SMALL: &str = r#"
seed = 7
learners = 5
chunk = 2
[[schedules]]
name = "br-none"
task = "ball-return"
policy = { kind = "no-assist" }
protocol = { segments = [{ kind = "unassisted", trials = 6 }, { kind = "coached", trials = 6 }, { kind = "test", trials = 6 }] }
[[schedules]]
name = "br-constant"
task = "ball-return"
policy = { kind = "constant", alpha = 0.5, c = 1.0 }
protocol = { segments = [{ kind = "unassisted", trials = 6 }, { kind = "coached", trials = 6 }, { kind = "test", trials = 6 }] }
"#;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("coachgym-remote-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn records_appended_in_any_order_and_twice_give_the_local_sweeps_files() {
        let config = SweepConfig::from_toml(SMALL).unwrap();
        let wire = config_from_wire(&config_to_wire(&config).unwrap()).unwrap();
        assert_eq!(wire, config);
        let (local, remote) = (dir("local"), dir("remote"));
        let stop = AtomicBool::new(false);
        let options = ExecuteOptions {
            out: &local,
            threads: 2,
            resume: false,
            stop: &stop,
            format: Format::Parquet,
        };
        let results = execute(&config, &options, &mut |_, _| {}).unwrap();
        let summary = summarise(&results).unwrap();
        let local_files = super::super::export::write_all(&summary, &local).unwrap();

        let ids = chunk_ids(&config);
        assert_eq!(ids.len(), 6);
        let mut store = ChunkStore::open(&remote, &config, false, false).unwrap();
        // Half the chunks, then stop: a resumed store lists them as done.
        for id in ids.iter().rev().take(3) {
            let (got, new) = store
                .append(&compute_chunk(&wire, *id, 1).unwrap())
                .unwrap();
            assert!(new && got == *id);
        }
        drop(store);
        let mut store = ChunkStore::open(&remote, &config, true, false).unwrap();
        assert_eq!(store.done(), ids[3..].to_vec());
        assert_eq!(store.missing(), ids[..3].to_vec());
        assert!(
            ChunkStore::open(&remote, &config, true, false).is_err(),
            "the dir is locked"
        );
        let again = compute_chunk(&wire, ids[5], 2).unwrap();
        assert!(
            !store.append(&again).unwrap().1,
            "a duplicate is not written"
        );
        for id in &ids[..3] {
            store
                .append(&compute_chunk(&wire, *id, 2).unwrap())
                .unwrap();
        }
        assert_eq!(store.sessions(), 10);
        let finished = store.finish().unwrap();
        assert_eq!(finished.files, local_files);
        for f in &local_files {
            let (a, b) = (
                std::fs::read(local.join(f)).unwrap(),
                std::fs::read(remote.join(f)).unwrap(),
            );
            assert!(a == b, "{f} differs");
        }
        assert_eq!(finished.table, table(&summary, TableLayout::Fit));
        let _ = (
            std::fs::remove_dir_all(&local),
            std::fs::remove_dir_all(&remote),
        );
    }

    #[test]
    fn bad_records_and_ids_are_refused_by_name() {
        let config = SweepConfig::from_toml(SMALL).unwrap();
        let out = dir("bad");
        let e = compute_chunk(&config, (2, 0), 1).unwrap_err();
        assert!(e.to_string().contains("not in the config"), "{e}");
        let mut store = ChunkStore::open(&out, &config, false, false).unwrap();
        let e = store.append(b"{}").unwrap_err().to_string();
        assert!(e.contains("a worker's chunk record"), "{e}");
        let mut other = config.clone();
        other.seed = 8;
        other.chunk = 3;
        let wrong = compute_chunk(&other, (0, 0), 1).unwrap();
        assert!(
            store.append(&wrong).is_err(),
            "a chunk of another config is refused"
        );
        let e = store.finish().unwrap_err().to_string();
        assert!(e.contains("0 of 6 chunks") && e.contains("--resume"), "{e}");
        let _ = std::fs::remove_dir_all(&out);
    }
}
