//! `coachgym sweep` and `coachgym bench` through the built binary: JSON shape, files written, config errors
//! naming the key, Ctrl-C then --resume equal to an uninterrupted run.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const SMALL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/sweep_small.toml");

fn coachgym(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coachgym"))
        .args(args)
        .output()
        .expect("run coachgym")
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("coachgym-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn ok_json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout.clone()).unwrap();
    assert_eq!(
        text.trim_end().lines().count(),
        1,
        "one JSON object on one line"
    );
    serde_json::from_str(&text).unwrap()
}

#[test]
fn sweep_json_ranks_schedules_and_writes_every_figure() {
    let d = dir("json");
    let out = coachgym(&[
        "sweep",
        "--config",
        SMALL,
        "--learners",
        "4",
        "--seed",
        "3",
        "--threads",
        "2",
        "--out",
        d.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.stderr.is_empty(),
        "no progress bar in --json mode: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j = ok_json(&out);
    assert_eq!(
        (j["seed"].as_u64(), j["learners"].as_u64()),
        (Some(3), Some(4))
    );
    let s = j["schedules"].as_array().unwrap();
    assert_eq!(s.len(), 5);
    for x in s {
        assert!(x["name"].is_string() && x["task"].is_string());
        let e = x["retention_error"].as_f64().unwrap();
        let [lo, hi] = [
            x["retention_ci95"][0].as_f64().unwrap(),
            x["retention_ci95"][1].as_f64().unwrap(),
        ];
        assert!(lo <= e && e <= hi && e > 0.0, "{x}");
    }
    let data = std::fs::read_dir(d.join("results")).unwrap().count();
    assert_eq!(
        data,
        5 * 2,
        "one Parquet file per chunk: 5 schedules x 2 chunks of 2"
    );
    for f in [
        "summary.json",
        "curves.csv",
        "curves.json",
        "segments.csv",
        "retention.csv",
        "retention.json",
        "friedman.csv",
        "paired.csv",
        "tests.json",
        "curves-ball-return.svg",
        "curves-ball-return.png",
        "retention-target-hitting.svg",
        "retention-target-hitting.png",
    ] {
        let m = std::fs::metadata(d.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(m.len() > 100, "{f} is {} bytes", m.len());
    }
    let png = std::fs::read(d.join("curves-ball-return.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // 5 schedules x 24 or 55 trials of curve, plus the header.
    let curves = std::fs::read_to_string(d.join("curves.csv")).unwrap();
    assert_eq!(curves.lines().count(), 1 + 3 * 24 + 2 * 55);
}

fn config_error(text: &str, ext: &str) -> String {
    let d = dir(&format!("cfg{}", text.len()));
    std::fs::create_dir_all(&d).unwrap();
    let path = d.join(format!("bad.{ext}"));
    std::fs::write(&path, text).unwrap();
    let out = coachgym(&[
        "sweep",
        "--config",
        path.to_str().unwrap(),
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    err
}

#[test]
fn config_errors_name_the_key_in_one_line() {
    let good = std::fs::read_to_string(SMALL).unwrap();
    let e = config_error(&good.replace("chunk = 2", "chunk = 2\nthreads = 4"), "toml");
    assert!(e.contains("threads") && e.contains("unknown field"), "{e}");
    let e = config_error(
        &good.replacen("alpha_start = 1.0", "alpha_start = 1.5", 1),
        "toml",
    );
    assert!(
        e.contains("schedules[1] \"br-fading\".policy.alpha_start: alpha_start = 1.5"),
        "{e}"
    );
    let e = config_error(&good.replacen("gain = 0.3", "gian = 0.3", 1), "toml");
    assert!(
        e.contains("schedules[2] \"br-aan\".policy.gian: unknown field `gian`"),
        "{e}"
    );
    let e = config_error(
        r#"{"learners": 4, "schedules": [{"name": "a", "task": "ball-return", "policy": {"kind": "constant", "alpha": 2.0, "c": 1.0}}]}"#,
        "json",
    );
    assert!(e.contains("schedules[0] \"a\".policy.alpha"), "{e}");
    let out = coachgym(&["sweep", "--learners", "1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--learners"));
}

/// The whole chunk files in the dataset dir `dir` (renamed into place).
fn chunk_files(dir: &Path) -> usize {
    std::fs::read_dir(dir).map_or(0, |e| {
        e.flatten()
            .filter(|e| e.path().extension().is_some_and(|x| x == "parquet"))
            .count()
    })
}

fn wait_for_files(dir: &Path, n: usize) {
    for _ in 0..3000 {
        if chunk_files(dir) >= n {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    panic!("{} never held {n} chunk files", dir.display());
}

#[test]
fn ctrl_c_saves_finished_chunks_and_resume_matches_an_uninterrupted_run() {
    let full = dir("full");
    let args = |d: &Path| -> Vec<String> {
        [
            "sweep",
            "--config",
            SMALL,
            "--learners",
            "24",
            "--threads",
            "2",
            "--json",
            "--out",
            d.to_str().unwrap(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let reference = ok_json(&coachgym(
        &args(&full).iter().map(String::as_str).collect::<Vec<_>>(),
    ));

    // The sweep holds after 3 saved chunks (of 5 x 12) until it is interrupted, so the signal always finds
    // it running: at most the 2 chunks in flight are saved after it.
    let d = dir("sigint");
    let child = Command::new(env!("CARGO_BIN_EXE_coachgym"))
        .args(args(&d))
        .env("COACHGYM_SWEEP_HOLD_AFTER", "3")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_files(&d.join("results"), 3);
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("--resume"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    let files = chunk_files(&d.join("results"));
    assert!((3..=3 + 2).contains(&files), "{files} chunk files");

    let mut resume = args(&d);
    resume.push("--resume".into());
    let resumed = ok_json(&coachgym(
        &resume.iter().map(String::as_str).collect::<Vec<_>>(),
    ));
    assert_eq!(resumed["schedules"], reference["schedules"]);
    assert_eq!(resumed["tests"], reference["tests"]);
    let summary = |d: &Path| std::fs::read_to_string(d.join("summary.json")).unwrap();
    assert_eq!(summary(&d), summary(&full));
}

#[test]
fn bench_json_reports_ticks_and_trials_per_second_on_one_and_all_cores() {
    let j = ok_json(&coachgym(&["bench", "--sessions", "2", "--json"]));
    let r = j["results"].as_array().unwrap();
    assert_eq!(r.len(), 4, "{j}");
    for x in r {
        assert!(x["ticks_per_s"].as_f64().unwrap() > 0.0);
        assert!(x["trials_per_s"].as_f64().unwrap() > 0.0);
        assert!(x["threads"].as_u64().unwrap() >= 1);
        // Ticks are counted, not assumed: at least one 1 kHz tick per trial, at most 10 s of them.
        let (ticks, trials) = (x["ticks"].as_u64().unwrap(), x["trials"].as_u64().unwrap());
        assert!(ticks > trials && ticks < trials * 10_000, "{x}");
    }
    assert_eq!(r[0]["threads"], 1);
}

#[test]
fn print_config_writes_the_embedded_default_and_running_it_reproduces_the_default_run() {
    let out = coachgym(&["sweep", "--print-config"]);
    assert!(out.status.success() && out.stderr.is_empty());
    let printed = String::from_utf8(out.stdout).unwrap();
    let shipped =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/sweep-default.toml"))
            .unwrap();
    assert_eq!(printed, shipped, "the file as shipped, comments and all");
    let d = dir("print-config");
    std::fs::create_dir_all(&d).unwrap();
    let mine = d.join("my.toml");
    std::fs::write(&mine, &printed).unwrap();
    // The default run and the printed config's run, on 3 learners (every schedule and protocol of the
    // default): the same summary, byte for byte.
    let run = |extra: &[&str], out: &Path| {
        let mut a = vec!["sweep", "--learners", "3", "--threads", "2", "--json"];
        a.extend_from_slice(extra);
        a.extend(["--out", out.to_str().unwrap()]);
        ok_json(&coachgym(&a));
        std::fs::read(out.join("summary.json")).unwrap()
    };
    let default = run(&[], &d.join("default"));
    let edited = run(&["--config", mine.to_str().unwrap()], &d.join("mine"));
    assert!(default.len() > 10_000);
    assert!(default == edited, "summary.json differs");
    let out = coachgym(&[
        "sweep",
        "--print-config",
        "--config",
        mine.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--print-config") && err.trim_end().lines().count() == 1,
        "{err}"
    );
}

#[test]
fn the_sweep_table_fits_100_columns_and_wide_shows_every_column() {
    let d = dir("table");
    let table = |extra: &[&str]| {
        let mut a = vec![
            "sweep",
            "--config",
            SMALL,
            "--learners",
            "4",
            "--threads",
            "2",
            "--force",
        ];
        a.extend_from_slice(extra);
        a.extend(["--out", d.to_str().unwrap()]);
        let out = coachgym(&a);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let fit = table(&[]);
    let long: Vec<&str> = fit.lines().filter(|l| l.chars().count() > 100).collect();
    assert!(long.is_empty(), "{}", long.join("\n"));
    assert!(
        fit.contains("test error after washout, mm (lower is better)"),
        "{fit}"
    );
    assert!(fit.contains("tests: paired (within-learner)"), "{fit}");
    assert!(
        !fit.contains("p = <") && !fit.contains("lower retention"),
        "{fit}"
    );
    let wide = table(&["--wide"]);
    assert!(
        wide.contains("better for") && wide.contains("improv."),
        "{wide}"
    );
    assert!(wide.lines().any(|l| l.chars().count() > 100));
}
