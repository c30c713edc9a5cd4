//! `coachgym tune` end to end on a small config: the same bytes on 1 and 2 threads and after an interruption
//! resumed, a held-out population that is not the training one, and a policy file the rig runs unchanged.

use coachgym_coach::cli::rig::rig_report_from_argv;
use coachgym_coach::tune::{run, TuneConfig, TuneOptions};
use coachgym_coach::Error;
use std::ffi::{c_char, c_void, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

fn config() -> TuneConfig {
    TuneConfig::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tune_small.toml")).unwrap()
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("tune-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn tune(
    c: &TuneConfig,
    out: &Path,
    threads: usize,
    resume: bool,
    stop: &AtomicBool,
) -> coachgym_coach::Result<String> {
    let o = TuneOptions {
        out,
        threads,
        resume,
        stop,
        progress: false,
        evaluator: None,
    };
    run(c, &o)?;
    Ok(std::fs::read_to_string(out.join("report.json")).unwrap())
}

#[test]
fn tune_report_is_byte_identical_on_one_and_two_threads() {
    let never = AtomicBool::new(false);
    let c = config();
    let (a, b) = (dir("t1"), dir("t2"));
    let one = tune(&c, &a, 1, false, &never).unwrap();
    let two = tune(&c, &b, 2, false, &never).unwrap();
    assert!(one == two, "report.json differs between 1 and 2 threads");
    let policy = |d: &Path| std::fs::read(d.join("tuned-ball-return.policy.json")).unwrap();
    assert_eq!(policy(&a), policy(&b));
    let r: serde_json::Value = serde_json::from_str(&one).unwrap();
    // The held-out learners are another population, and the report says what the winner does there.
    assert_eq!(
        (r["train_seed"].as_u64(), r["test_seed"].as_u64()),
        (Some(1), Some(11))
    );
    // No help, the PV paper's constant 0.5 and the best hand-written baseline, each once (the best baseline
    // may be one of the other two).
    let best = r["best_baseline"].as_str().unwrap();
    let arms = 2 + usize::from(!["none", "pv-0.5"].contains(&best));
    assert_eq!(
        r["comparisons"].as_array().unwrap().len(),
        arms,
        "no help, PV constant 0.5, best baseline ({best})"
    );
    assert_eq!(r["thirds"].as_array().unwrap().len(), 3);
    assert!(r["verdict"]
        .as_str()
        .unwrap()
        .contains("held-out population (seed 11, 9 learners"));
    for s in r["searches"].as_array().unwrap() {
        assert_eq!(
            s["generations"].as_array().unwrap().len(),
            3,
            "{}",
            s["name"]
        );
    }
    for f in r["files"].as_array().unwrap() {
        let f = f.as_str().unwrap();
        assert!(
            a.join(f).metadata().map(|m| m.len() > 50).unwrap_or(false),
            "{f}"
        );
    }
}

#[test]
fn tune_resumed_after_an_interruption_gives_the_uninterrupted_report() {
    let never = AtomicBool::new(false);
    let c = config();
    let whole = dir("whole");
    let expected = tune(&c, &whole, 2, false, &never).unwrap();

    // Ctrl-C before anything finished: the error says how to resume, and the resume completes the run.
    let stopped = AtomicBool::new(true);
    let d = dir("ctrlc");
    let e = tune(&c, &d, 2, false, &stopped).unwrap_err();
    assert!(
        matches!(e, Error::Interrupted(_)) && e.to_string().contains("--resume"),
        "{e}"
    );
    assert_eq!(tune(&c, &d, 1, true, &never).unwrap(), expected);

    // A kill in the first search after its first generation: keep that checkpoint and a torn baseline file.
    let d = dir("killed");
    std::fs::create_dir_all(d.join("train")).unwrap();
    let results = std::fs::read_to_string(whole.join("train/results.jsonl")).unwrap();
    let lines: Vec<&str> = results.lines().collect();
    std::fs::write(
        d.join("train/results.jsonl"),
        format!("{}\n{}\n{}", lines[0], lines[1], &lines[2][..40]),
    )
    .unwrap();
    let mut ck: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("search-fading.json")).unwrap())
            .unwrap();
    ck["generations"].as_array_mut().unwrap().truncate(1);
    std::fs::write(d.join("search-fading.json"), ck.to_string()).unwrap();
    assert_eq!(tune(&c, &d, 1, true, &never).unwrap(), expected);
}

extern "C" {
    fn coachgym_create_from_file(
        path: *const c_char,
        err: *mut c_char,
        err_len: usize,
    ) -> *mut c_void;
    fn coachgym_destroy(ctl: *mut c_void);
}

#[test]
fn a_tuned_policy_file_runs_on_the_simulated_rig_and_loads_through_the_c_abi() {
    let never = AtomicBool::new(false);
    let mut c = config();
    let d = dir("deploy");
    tune(&c, &d, 2, false, &never).unwrap();
    // Target hitting too, with a time scale in the search (that rig can slow its virtual ball).
    c.task = coachgym_env::session::Task::TargetHitting;
    c.protocol = None;
    c.baselines = None;
    c.learners = 3;
    c.test.learners = 6;
    c.optimiser.generations = 2;
    c.search.truncate(1);
    c.search[0] = toml::from_str(
        "name = \"stepped\"\npolicy = { kind = \"stepped\", steps = 2, alpha = [0.0, 1.0], c = [0.6, 1.2] }",
    )
    .unwrap();
    let d2 = dir("deploy-th");
    let report = tune(&c, &d2, 2, false, &never).unwrap();
    assert!(
        report.contains("\"rig_accepts\": true"),
        "the rig's own check refused the tuned file"
    );
    for (out, task) in [(&d, "ball-return"), (&d2, "target-hitting")] {
        let file = out.join(format!("tuned-{task}.policy.json"));
        let path = file.to_str().unwrap();
        let r = rig_report_from_argv(&[
            "coachgym", "rig", "--sim", "--task", task, "--policy", path, "--trials", "4", "--json",
        ])
        .unwrap();
        assert_eq!(r["trials"].as_u64(), Some(4), "{r}");
        assert_eq!(r["faults"].as_array().map(Vec::len), Some(0), "{task}: {r}");
        assert_eq!(r["stopped_by_fault"].as_bool(), Some(false), "{r}");
        if task != "ball-return" {
            continue; // the C ABI serves the ball-return rig (OpenHaptics servo callbacks) only
        }
        let cpath = CString::new(path).unwrap();
        let mut err = [0 as c_char; 256];
        // SAFETY: a NUL-terminated path and a writable 256-byte buffer, as the header asks.
        let ctl = unsafe { coachgym_create_from_file(cpath.as_ptr(), err.as_mut_ptr(), err.len()) };
        assert!(
            !ctl.is_null(),
            "the C ABI refused the tuned ball-return file"
        );
        // SAFETY: a live handle from coachgym_create_from_file, destroyed once.
        unsafe { coachgym_destroy(ctl) };
    }
}

/// Evaluates candidates the way a Ray worker does: from the config as sent over the wire, one at a time.
struct Worker(String, std::cell::Cell<usize>);

impl coachgym_coach::tune::CandidateEvaluator for Worker {
    fn evaluate(&self, search: usize, xs: &[Vec<f64>]) -> coachgym_coach::Result<Vec<f64>> {
        self.1.set(self.1.get() + xs.len());
        let c = coachgym_coach::tune::tune_config_from_wire(&self.0)?;
        xs.iter()
            .map(|x| coachgym_coach::tune::evaluate_candidate(&c, search, x, 1))
            .collect()
    }
}

#[test]
fn tune_with_candidates_evaluated_elsewhere_writes_the_same_report_and_policy() {
    let never = AtomicBool::new(false);
    let c = config();
    let (a, b) = (dir("local"), dir("external"));
    let local = tune(&c, &a, 2, false, &never).unwrap();
    let worker = Worker(
        coachgym_coach::tune::tune_config_to_wire(&c).unwrap(),
        std::cell::Cell::new(0),
    );
    let o = TuneOptions {
        out: &b,
        threads: 1,
        resume: false,
        stop: &never,
        progress: false,
        evaluator: Some(&worker),
    };
    run(&c, &o).unwrap();
    let external = std::fs::read_to_string(b.join("report.json")).unwrap();
    assert!(local == external, "report.json differs");
    let policy = |d: &Path| std::fs::read(d.join("tuned-ball-return.policy.json")).unwrap();
    assert_eq!(policy(&a), policy(&b));
    // Every candidate of every search went to the worker: two searches of 3 generations of 4.
    assert_eq!(worker.1.get(), 2 * 3 * 4);
}
