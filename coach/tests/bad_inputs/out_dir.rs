//! The out dir: never overwritten without --resume or --force, locked against a second sweep, nothing lost
//! to SIGKILL (the Parquet dataset: a file written aside, a partial file; JSON lines: a torn line) or a
//! parent that ignores SIGINT.

use crate::harness::*;
use std::io::Write as _;
use std::path::Path;
use std::time::Instant;

#[test]
fn a_rerun_into_an_existing_out_without_resume_is_refused_and_loses_nothing() {
    let d = dir("rerun");
    let out = d.to_str().unwrap();
    let r = coachgym(&jsonl_sweep(out, &[]));
    clean("sweep (first run)", &r);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let results = std::fs::read(d.join("results.jsonl")).unwrap();
    let summary = std::fs::read(d.join("summary.json")).unwrap();
    let e = refused(
        "sweep again into the same --out, no --resume",
        &jsonl_sweep(out, &["--seed", "9"]),
        &["--resume", "--force", "results.jsonl"],
    );
    assert!(e.contains("holds an earlier sweep"), "{e}");
    assert_eq!(
        std::fs::read(d.join("results.jsonl")).unwrap(),
        results,
        "results kept"
    );
    assert_eq!(
        std::fs::read(d.join("summary.json")).unwrap(),
        summary,
        "summary kept"
    );

    // --force moves the old run aside, whole, and starts over.
    let r = coachgym(&jsonl_sweep(out, &["--seed", "9", "--force"]));
    clean("sweep --force", &r);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["seed"], 9);
    let aside = d.join("previous-1");
    assert_eq!(v["previous_run"], aside.display().to_string());
    assert_eq!(std::fs::read(aside.join("results.jsonl")).unwrap(), results);
    assert_eq!(std::fs::read(aside.join("summary.json")).unwrap(), summary);
    assert!(aside.join("curves-ball-return.svg").exists());
    let header = std::fs::read_to_string(d.join("results.jsonl")).unwrap();
    assert!(
        header.starts_with("{\"format\":\"coachgym-sweep-results\"")
            && header.contains("\"seed\":9")
    );
    refused(
        "sweep --force --resume",
        &jsonl_sweep(out, &["--force", "--resume"]),
        &["--force", "--resume"],
    );
}

#[test]
fn two_sweeps_into_one_out_at_once_are_refused_by_the_lock() {
    let d = dir("twice");
    let out = d.to_str().unwrap();
    let started = Instant::now();
    let first = spawn(
        &jsonl_sweep(out, &[]),
        &[("COACHGYM_SWEEP_HOLD_AFTER", "2")],
        false,
    );
    wait_for_lines(&d.join("results.jsonl"), 1 + 2);
    let before = std::fs::read(d.join("results.jsonl")).unwrap();
    for extra in [&[][..], &["--resume"][..], &["--force"][..]] {
        refused(
            &format!("a second sweep {extra:?} while the first runs"),
            &jsonl_sweep(out, extra),
            &["another coachgym sweep is writing there"],
        );
    }
    assert_eq!(std::fs::read(d.join("results.jsonl")).unwrap(), before);
    signal(&first, "-INT");
    let r = finish(first, started, "the first sweep");
    clean("the first sweep, interrupted", &r);
    assert_eq!(r.code, Some(130), "{}", r.stderr);
    let r = coachgym(&jsonl_sweep(out, &["--resume"]));
    clean("the first sweep, resumed", &r);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(every_line_parses(&d.join("results.jsonl")), 1 + 5 * 2);
}

#[test]
fn sigkill_and_a_torn_line_then_resume_lose_no_result() {
    let full = dir("killfull");
    let r = coachgym(&jsonl_sweep(full.to_str().unwrap(), &[]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let d = dir("kill");
    let out = d.to_str().unwrap();
    let started = Instant::now();
    let child = spawn(
        &jsonl_sweep(out, &[]),
        &[("COACHGYM_SWEEP_HOLD_AFTER", "3")],
        false,
    );
    let path = d.join("results.jsonl");
    wait_for_lines(&path, 1 + 3);
    signal(&child, "-KILL");
    let r = finish(child, started, "the killed sweep");
    assert_eq!(r.code, None, "killed");
    assert_eq!(every_line_parses(&path), 1 + 3, "3 chunks saved, none torn");
    // A torn line as a kill in the middle of a write leaves it.
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(&path)
        .unwrap();
    f.write_all(b"{\"schedule\":4,\"name\":\"th-vra\",\"chunk\":1,\"records\":[{\"lear")
        .unwrap();
    drop(f);
    let r = coachgym(&jsonl_sweep(out, &["--resume"]));
    clean("resume after SIGKILL and a torn line", &r);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(every_line_parses(&path), 1 + 5 * 2);
    let summary = |d: &Path| std::fs::read_to_string(d.join("summary.json")).unwrap();
    assert_eq!(
        summary(&d),
        summary(&full),
        "the numbers of an uninterrupted run"
    );
}

/// The files a sweep writes besides its results, byte for byte.
fn outputs(d: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(d)
        .unwrap()
        .flatten()
        .filter(|e| e.file_type().unwrap().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .map(|n| (n.clone(), std::fs::read(d.join(&n)).unwrap()))
        .collect();
    v.sort();
    v
}

#[test]
fn sigkill_mid_run_then_resume_from_the_dataset_gives_the_uninterrupted_bytes() {
    let full = dir("pqfull");
    let r = coachgym(&small_sweep(full.to_str().unwrap(), &[]));
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let d = dir("pqkill");
    let out = d.to_str().unwrap();
    let started = Instant::now();
    let child = spawn(
        &small_sweep(out, &[]),
        &[("COACHGYM_SWEEP_HOLD_AFTER", "3")],
        false,
    );
    let data = d.join("results");
    wait_for_files(&data, 3);
    signal(&child, "-KILL");
    let r = finish(child, started, "the killed sweep");
    assert_eq!(r.code, None, "killed");
    let saved = parquet_files(&data);
    assert!((3..10).contains(&saved.len()), "{} files", saved.len());
    // What a kill in the middle of a write leaves (a file written aside), and a partial file under a final
    // name (half of a whole one, as a copy cut short would leave).
    let whole = std::fs::read(&saved[0]).unwrap();
    let missing: Vec<String> = (0..5)
        .flat_map(|s| (0..2).map(move |k| format!("s{s:04}-c{k:07}.parquet")))
        .filter(|n| !data.join(n).exists())
        .collect();
    let tmp = data.join(format!(".{}.tmp", missing[0]));
    std::fs::write(&tmp, &whole[..whole.len() / 2]).unwrap();
    std::fs::write(data.join(&missing[1]), &whole[..whole.len() / 2]).unwrap();
    let r = coachgym(&small_sweep(out, &["--resume"]));
    clean(
        "resume after SIGKILL, a file written aside and a partial file",
        &r,
    );
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(parquet_files(&data).len(), 5 * 2, "every chunk once");
    assert!(!tmp.exists(), "the leftover is gone");
    assert_eq!(
        outputs(&d),
        outputs(&full),
        "summary, tables and plots of an uninterrupted run"
    );
    for (a, b) in parquet_files(&data)
        .iter()
        .zip(parquet_files(&full.join("results")))
    {
        assert_eq!(
            std::fs::read(a).unwrap(),
            std::fs::read(&b).unwrap(),
            "{}",
            a.display()
        );
    }
}

#[test]
fn sigint_interrupts_a_sweep_whose_parent_ignores_sigint() {
    // Regression: the handler's setup error was discarded, so under `trap '' INT` SIGINT stayed ignored.
    let d = dir("ignored");
    let started = Instant::now();
    let child = spawn(
        &jsonl_sweep(d.to_str().unwrap(), &[]),
        &[("COACHGYM_SWEEP_HOLD_AFTER", "1")],
        true,
    );
    wait_for_lines(&d.join("results.jsonl"), 1 + 1);
    signal(&child, "-INT");
    let r = finish(child, started, "the sweep under a parent ignoring SIGINT");
    clean("sweep under trap '' INT, then SIGINT", &r);
    assert_eq!(r.code, Some(130), "{}", r.stderr);
    assert!(r.stderr.contains("--resume"), "{}", r.stderr);
}
