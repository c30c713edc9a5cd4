//! A sweep's out dir, locked with an OS file lock for the whole run; `--force` moves an earlier run aside.

use super::dataset::DATASET_DIR;
use super::store::RESULTS_FILE;
use crate::{Error, Result};
use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};

/// The lock file inside the out dir. The lock is the OS's advisory lock on it (`flock` on Unix, `LockFileEx`
/// on Windows), released when the process ends however it ends; the file itself stays.
pub const LOCK_FILE: &str = ".coachgym-sweep.lock";

/// Extensions of the files a sweep writes in its out dir (results, tables, plots): what `--force` moves.
const RUN_FILES: [&str; 5] = ["jsonl", "json", "csv", "svg", "png"];

/// An out dir this process holds: no other sweep can write into it until this is dropped.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
    _lock: File,
}

impl OutDir {
    /// Creates the dir `path` if needed and takes its lock without waiting. Another sweep holding it is an
    /// error naming the dir.
    pub fn lock(path: &Path) -> Result<Self> {
        let io = |source| Error::Io {
            path: path.display().to_string(),
            source,
        };
        std::fs::create_dir_all(path).map_err(io)?;
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path.join(LOCK_FILE))
            .map_err(io)?;
        match fs4::FileExt::try_lock(&file) {
            Ok(()) => Ok(Self {
                path: path.to_owned(),
                _lock: file,
            }),
            Err(fs4::TryLockError::WouldBlock) => Err(Error::Argument(format!(
                "--out {}: another coachgym sweep is writing there (it holds {LOCK_FILE}); wait for it to \
                 finish or choose another --out",
                path.display()
            ))),
            Err(fs4::TryLockError::Error(source)) => Err(io(source)),
        }
    }

    /// The dir.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The JSON-lines results file inside it (`--format jsonl`).
    pub fn results(&self) -> PathBuf {
        self.path.join(RESULTS_FILE)
    }

    /// Moves an earlier run (the results dataset `results/`, and the results file, tables and plots: the
    /// dir's own `.jsonl`, `.json`, `.csv`, `.svg` and `.png` files) into `previous-N/` inside the dir, `N` the first unused number from 1.
    /// Nothing is deleted. Returns where they went, `None` when there was nothing to move.
    pub fn move_aside(&self) -> Result<Option<PathBuf>> {
        let io = |p: &Path| {
            let path = p.display().to_string();
            move |source| Error::Io { path, source }
        };
        let mut files = Vec::new();
        for entry in std::fs::read_dir(&self.path).map_err(io(&self.path))? {
            let entry = entry.map_err(io(&self.path))?;
            let p = entry.path();
            let ours = p
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| RUN_FILES.contains(&e));
            let kind = entry.file_type().map_err(io(&p))?;
            let dataset = kind.is_dir() && entry.file_name() == DATASET_DIR;
            if (ours && kind.is_file()) || dataset {
                files.push(p);
            }
        }
        if files.is_empty() {
            return Ok(None);
        }
        let mut n = 1;
        let aside = loop {
            let d = self.path.join(format!("previous-{n}"));
            match std::fs::create_dir(&d) {
                Ok(()) => break d,
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => n += 1,
                Err(e) => return Err(io(&d)(e)),
            }
        };
        for f in files {
            let to = aside.join(f.file_name().unwrap_or_default());
            std::fs::rename(&f, &to).map_err(io(&f))?;
        }
        Ok(Some(aside))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("coachgym-outdir-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_locked_out_dir_refuses_a_second_sweep() {
        // Regression: two sweeps into one --out both exited 0 and left unparseable lines.
        let d = dir("lock");
        let first = OutDir::lock(&d).unwrap();
        let e = OutDir::lock(&d).unwrap_err().to_string();
        assert!(e.contains("another coachgym sweep is writing there"), "{e}");
        drop(first);
        OutDir::lock(&d).unwrap();
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn force_moves_the_old_run_aside_and_deletes_nothing() {
        let d = dir("aside");
        let out = OutDir::lock(&d).unwrap();
        assert_eq!(out.move_aside().unwrap(), None);
        std::fs::create_dir_all(d.join(DATASET_DIR)).unwrap();
        std::fs::write(d.join(DATASET_DIR).join("s0000-c0000000.parquet"), "x").unwrap();
        for f in [
            RESULTS_FILE,
            "summary.json",
            "curves.csv",
            "a.svg",
            "notes.txt",
        ] {
            std::fs::write(d.join(f), f).unwrap();
        }
        let first = out.move_aside().unwrap().unwrap();
        assert_eq!(first, d.join("previous-1"));
        assert_eq!(
            std::fs::read_to_string(first.join(RESULTS_FILE)).unwrap(),
            RESULTS_FILE
        );
        assert!(!d.join(RESULTS_FILE).exists() && !d.join("a.svg").exists());
        assert!(first
            .join(DATASET_DIR)
            .join("s0000-c0000000.parquet")
            .exists());
        assert!(!d.join(DATASET_DIR).exists());
        assert!(
            d.join("notes.txt").exists(),
            "files a sweep does not write stay"
        );
        std::fs::write(d.join(RESULTS_FILE), "again").unwrap();
        assert_eq!(out.move_aside().unwrap().unwrap(), d.join("previous-2"));
        assert_eq!(
            std::fs::read_to_string(d.join("previous-2").join(RESULTS_FILE)).unwrap(),
            "again"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }
}
