//! Sweeps give the same bits whatever the thread count, and a sweep interrupted and resumed gives the numbers
//! of an uninterrupted one; the summary's statistics are the stats module's on the sweep's own records.

use coachgym_coach::sweep::{
    execute, summarise, ExecuteOptions, Format, SweepConfig, SweepResults, DATASET_DIR,
    RESULTS_FILE,
};
use coachgym_coach::Error;
use coachgym_stats::{friedman, signed_rank, WilcoxonOptions};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

fn config() -> SweepConfig {
    SweepConfig::from_toml(include_str!("../../coach/tests/sweep_small.toml")).unwrap()
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("coachgym-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(
    c: &SweepConfig,
    out: &PathBuf,
    threads: usize,
    resume: bool,
    stop: &AtomicBool,
) -> coachgym_coach::Result<SweepResults> {
    run_as(c, out, threads, resume, stop, Format::Jsonl)
}

fn run_as(
    c: &SweepConfig,
    out: &PathBuf,
    threads: usize,
    resume: bool,
    stop: &AtomicBool,
    format: Format,
) -> coachgym_coach::Result<SweepResults> {
    let o = ExecuteOptions {
        out,
        threads,
        resume,
        stop,
        format,
    };
    execute(c, &o, &mut |_, _| {})
}

fn summary_json(r: &SweepResults) -> String {
    serde_json::to_string(&summarise(r).unwrap()).unwrap()
}

/// The dataset's files and their bytes.
fn dataset(d: &std::path::Path) -> Vec<(std::ffi::OsString, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(d.join(DATASET_DIR))
        .unwrap()
        .flatten()
        .map(|e| (e.file_name(), std::fs::read(e.path()).unwrap()))
        .collect();
    v.sort();
    v
}

#[test]
fn one_and_two_threads_give_bit_equal_records_and_summaries() {
    let c = config();
    let stop = AtomicBool::new(false);
    let (d1, d2) = (dir("threads1"), dir("threads2"));
    let one = run(&c, &d1, 1, false, &stop).unwrap();
    let two = run(&c, &d2, 2, false, &stop).unwrap();
    let records = one.records().unwrap();
    assert_eq!(records.len(), 5);
    assert!(records.iter().all(|s| s.len() == 6));
    // Bit-equal: compare every float by its bits through the exact JSON, and the records structurally.
    assert_eq!(records, two.records().unwrap());
    assert_eq!(summary_json(&one), summary_json(&two));
    // The Parquet dataset: the same files, byte for byte, and the same records and summary as JSON lines.
    let (p1, p2) = (dir("pq1"), dir("pq2"));
    let pq1 = run_as(&c, &p1, 1, false, &stop, Format::Parquet).unwrap();
    run_as(&c, &p2, 2, false, &stop, Format::Parquet).unwrap();
    assert_eq!(dataset(&p1), dataset(&p2));
    assert_eq!(dataset(&p1).len(), 5 * 3);
    assert_eq!(pq1.records().unwrap(), records);
    assert_eq!(summary_json(&pq1), summary_json(&one));
    // Lines finish in different orders, but hold the same chunks.
    let lines = |d: &PathBuf| {
        let mut l: Vec<String> = std::fs::read_to_string(d.join(RESULTS_FILE))
            .unwrap()
            .lines()
            .map(String::from)
            .collect();
        l.sort();
        l
    };
    assert_eq!(lines(&d1), lines(&d2));
}

#[test]
fn resume_after_an_interruption_gives_the_uninterrupted_numbers() {
    let c = config();
    let never = AtomicBool::new(false);
    let full = run(&c, &dir("full"), 2, false, &never).unwrap();

    // Interrupt after the first saved chunk (what Ctrl-C does: stop scheduling, finish running chunks).
    let d = dir("interrupted");
    let stop = AtomicBool::new(false);
    let mut saved = 0;
    let o = ExecuteOptions {
        out: &d,
        threads: 2,
        resume: false,
        stop: &stop,
        format: Format::Jsonl,
    };
    let err = execute(&c, &o, &mut |done, _| {
        if done > 0 {
            stop.store(true, Ordering::SeqCst);
            saved = done;
        }
    })
    .unwrap_err();
    assert!(matches!(err, Error::Interrupted(_)), "{err}");
    assert!(err.to_string().contains("--resume"), "{err}");
    let lines = std::fs::read_to_string(d.join(RESULTS_FILE))
        .unwrap()
        .lines()
        .count();
    assert!(
        (2..1 + 5 * 3).contains(&lines),
        "{lines} lines after the interruption"
    );
    assert!(saved >= 2);

    // A kill mid-write leaves a torn line: cut the last line in half.
    let path = d.join(RESULTS_FILE);
    let text = std::fs::read_to_string(&path).unwrap();
    let torn = text.len() - text.trim_end().rsplit('\n').next().unwrap().len() / 2 - 1;
    std::fs::write(&path, &text[..torn]).unwrap();

    let resumed = run(&c, &d, 2, true, &never).unwrap();
    assert_eq!(resumed.records().unwrap(), full.records().unwrap());
    assert_eq!(summary_json(&resumed), summary_json(&full));
    // The file is complete again: header + every chunk once.
    let n = std::fs::read_to_string(&path).unwrap().lines().count();
    assert_eq!(n, 1 + 5 * 3);
}

#[test]
fn resume_refuses_results_of_another_config() {
    let c = config();
    let never = AtomicBool::new(false);
    let d = dir("otherconfig");
    run(&c, &d, 1, false, &never).unwrap();
    let mut other = c.clone();
    other.seed += 1;
    let e = run(&other, &d, 1, true, &never).unwrap_err().to_string();
    assert!(
        e.contains("--resume") && e.contains("different config"),
        "{e}"
    );
}

#[test]
fn summary_statistics_are_the_stats_modules_on_the_records() {
    let c = config();
    let never = AtomicBool::new(false);
    let r = run(&c, &dir("stats"), 2, false, &never).unwrap();
    let s = summarise(&r).unwrap();
    let records = r.records().unwrap();
    // Plateau retention per learner of ball-return schedules: test trials 16..24 after the rebound (4 of 8).
    let plateau = |k: usize, l: usize| records[k][l].mean_error(16 + 4..24);
    let br = s
        .tests
        .iter()
        .find(|t| t.task.name() == "ball-return")
        .unwrap();
    assert!(br.design.starts_with("paired"), "{}", br.design);
    // Signed-rank of br-aan against br-none, paired by learner (learners with a plateau value under both).
    let w = br.paired.iter().find(|w| w.schedule == "br-aan").unwrap();
    let pairs: Vec<(f64, f64)> = (0..6)
        .filter_map(|l| Some((plateau(2, l)?, plateau(0, l)?)))
        .collect();
    let (x, y): (Vec<f64>, Vec<f64>) = pairs.iter().copied().unzip();
    let direct = signed_rank(&x, &y, WilcoxonOptions::default()).unwrap();
    assert_eq!((w.n, w.v, w.p), (pairs.len(), direct.statistic, direct.p));
    assert_eq!(w.p_bonferroni, (direct.p * 2.0).min(1.0));
    assert_eq!(w.worse_for, pairs.iter().filter(|(a, b)| a > b).count());
    // Friedman across the three ball-return schedules, learners with a plateau value under each as blocks.
    let blocks: Vec<Vec<f64>> = (0..6)
        .filter_map(|l| (0..3).map(|k| plateau(k, l)).collect())
        .collect();
    let direct = friedman(&blocks).unwrap();
    let f = br.friedman.as_ref().unwrap();
    assert_eq!(
        (f.learners_used, f.chi2, f.p),
        (blocks.len(), direct.statistic, direct.p)
    );
    // The ranking is by plateau retention, best first, within each task.
    for t in ["ball-return", "target-hitting"] {
        let e: Vec<f64> = s
            .schedules
            .iter()
            .filter(|x| x.task.name() == t)
            .map(|x| x.retention_error.unwrap())
            .collect();
        assert!(e.windows(2).all(|p| p[0] <= p[1]), "{t}: {e:?}");
    }
    // Misses are discarded and counted.
    let misses: usize = records[0]
        .iter()
        .map(|l| l.error_m.iter().filter(|e| e.is_none()).count())
        .sum();
    let m0 = &s.metrics[0];
    assert_eq!(m0.miss_rate, misses as f64 / (6.0 * 24.0));
}
