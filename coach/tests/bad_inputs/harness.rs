//! Running the binary under the limits, and the checks every case shares.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

pub const SMALL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/sweep_small.toml");
pub const LIMIT: Duration = Duration::from_secs(60);
pub const MEMORY_KIB: u64 = 4 << 20;

/// How one run of the binary ended.
#[derive(Debug)]
pub struct Run {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    pub seconds: f64,
}

/// Starts `coachgym ARGS` under the memory limit, with `env` set.
pub fn spawn(args: &[&str], env: &[(&str, &str)], ignore_sigint: bool) -> Child {
    let script = if ignore_sigint {
        format!("ulimit -v {MEMORY_KIB}; trap '' INT; exec \"$0\" \"$@\"")
    } else {
        format!("ulimit -v {MEMORY_KIB}; exec \"$0\" \"$@\"")
    };
    let mut c = Command::new("sh");
    c.arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_coachgym"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    for (k, v) in env {
        c.env(k, v);
    }
    c.spawn().expect("start coachgym")
}

/// Reads a pipe to its end on another thread (so that a child writing much never blocks on it).
pub fn drain(pipe: Option<impl std::io::Read + Send + 'static>) -> std::thread::JoinHandle<String> {
    std::thread::spawn(move || {
        let mut text = String::new();
        if let Some(mut p) = pipe {
            let _ = p.read_to_string(&mut text);
        }
        text
    })
}

/// Waits for `child` at most [`LIMIT`]; a hang is killed and fails the test.
pub fn finish(mut child: Child, started: Instant, what: &str) -> Run {
    let (stdout, stderr) = (drain(child.stdout.take()), drain(child.stderr.take()));
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if started.elapsed() > LIMIT {
            let _ = child.kill();
            panic!("HANG: {what} ran past {LIMIT:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    Run {
        code: status.code(),
        stdout: stdout.join().expect("stdout"),
        stderr: stderr.join().expect("stderr"),
        seconds: started.elapsed().as_secs_f64(),
    }
}

pub fn coachgym(args: &[&str]) -> Run {
    finish(spawn(args, &[], false), Instant::now(), &args.join(" "))
}

/// The checks every case shares: no panic (exit 101 or a panic message), no abort or other signal death, and
/// an error (exit 2) on exactly one line of stderr. Prints the case's row.
pub fn clean(case: &str, r: &Run) {
    let first = r.stderr.lines().next().unwrap_or("");
    println!(
        "| {case} | exit {} | {:.2} s | {} |",
        r.code.map_or("signal".into(), |c| c.to_string()),
        r.seconds,
        if first.is_empty() {
            "(result on stdout)"
        } else {
            first
        }
    );
    assert!(
        !r.stderr.contains("panicked") && r.code != Some(101),
        "PANIC in {case}: {}",
        r.stderr
    );
    assert!(
        r.code.is_some(),
        "ABORT: {case} died of a signal: {}",
        r.stderr
    );
    if r.code == Some(2) {
        assert_eq!(
            r.stderr.trim_end().lines().count(),
            1,
            "{case}: {}",
            r.stderr
        );
        assert!(first.starts_with("coachgym: error: "), "{case}: {first}");
    }
}

/// A one-line error (exit 2) containing every one of `names`.
pub fn refused(case: &str, args: &[&str], names: &[&str]) -> String {
    let r = coachgym(args);
    clean(case, &r);
    assert_eq!(
        r.code,
        Some(2),
        "{case} was not refused: {}{}",
        r.stdout,
        r.stderr
    );
    for n in names {
        assert!(
            r.stderr.contains(n),
            "{case}: {:?} does not name {n}",
            r.stderr
        );
    }
    r.stderr
}

pub fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("coachgym-bad-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn file(d: &Path, name: &str, text: &str) -> String {
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// `sweep --config SMALL --learners 4 --threads 2 --json --out DIR` plus `extra`.
pub fn small_sweep<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "sweep",
        "--config",
        SMALL,
        "--learners",
        "4",
        "--threads",
        "2",
        "--json",
        "--out",
        out,
    ];
    a.extend_from_slice(extra);
    a
}

/// [`small_sweep`] saving its results as JSON lines (`--format jsonl`).
pub fn jsonl_sweep<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = small_sweep(out, &["--format", "jsonl"]);
    a.extend_from_slice(extra);
    a
}

/// Waits until the dataset dir `dir` holds `n` whole chunk files (`.parquet`, renamed into place).
pub fn wait_for_files(dir: &Path, n: usize) {
    let started = Instant::now();
    while started.elapsed() < LIMIT {
        if parquet_files(dir).len() >= n {
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    panic!("HANG: {} never held {n} chunk files", dir.display());
}

/// The `.parquet` files of the dataset dir `dir`, sorted (none when it does not exist).
pub fn parquet_files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .map(|e| {
            e.flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "parquet"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

pub fn wait_for_lines(path: &Path, n: usize) {
    let started = Instant::now();
    while started.elapsed() < LIMIT {
        // Whole lines only: a line is counted once its newline is written.
        if std::fs::read_to_string(path).is_ok_and(|t| t.matches('\n').count() >= n) {
            return;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    panic!("HANG: {} never reached {n} lines", path.display());
}

pub fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {sig}");
}

/// Every line of a results file is whole JSON, and chunks are there once each.
pub fn every_line_parses(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.ends_with('\n'), "the file ends at a line boundary");
    let mut keys = std::collections::HashSet::new();
    for (i, l) in text.lines().enumerate() {
        let v: serde_json::Value = serde_json::from_str(l)
            .unwrap_or_else(|e| panic!("LOST: line {} does not parse: {e}", i + 1));
        if i > 0 {
            assert!(
                keys.insert((v["schedule"].clone(), v["chunk"].clone())),
                "line {} twice",
                i + 1
            );
        }
    }
    text.lines().count()
}

pub fn policy(d: &Path, task: &str, spec: &str, tail: &str) -> String {
    file(
        d,
        "policy.json",
        &format!(
            "{{\"format\":\"coachgym-policy\",\"version\":1,\"task\":\"{task}\",\"name\":\"p\",\"policy\":{spec}}}{tail}"
        ),
    )
}

pub fn rig(p: &str) -> Vec<&str> {
    vec![
        "rig",
        "--sim",
        "--task",
        "ball-return",
        "--trials",
        "1",
        "--policy",
        p,
    ]
}

/// A sweep of `schedules` (TOML tables) into a fresh out dir inside `d`: the error, and that nothing ran.
pub fn config_refused(case: &str, d: &Path, schedules: &str, names: &[&str]) -> String {
    let cfg = file(d, "sweep.toml", &format!("learners = 2\n{schedules}"));
    let out = d.join("out");
    let e = refused(
        case,
        &["sweep", "--config", &cfg, "--out", out.to_str().unwrap()],
        names,
    );
    assert!(!out.exists(), "{case}: something ran before the error");
    e
}
