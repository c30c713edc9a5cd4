//! Writing a sweep's figures: CSV (the `csv` crate quotes as needed) and JSON of every table and curve, and the plots.

use super::plot;
use super::report::Summary;
use crate::{Error, Result};
use std::path::Path;

/// An optional number as a CSV field: empty when absent.
fn o(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| x.to_string())
}

/// A CSV row from fields that print themselves.
macro_rules! row {
    ($($field:expr),* $(,)?) => { vec![$($field.to_string()),*] };
}

fn io_error(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source,
    }
}

fn write(dir: &Path, name: &str, text: &str, files: &mut Vec<String>) -> Result<()> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|source| io_error(&path, source))?;
    files.push(name.to_string());
    Ok(())
}

/// Writes one CSV table: the header, then the rows. Fields holding a comma, a quote or a line break are quoted
/// (RFC 4180), so schedule names may hold any of them.
fn write_csv(
    dir: &Path,
    name: &str,
    header: &[&str],
    rows: &[Vec<String>],
    files: &mut Vec<String>,
) -> Result<()> {
    let path = dir.join(name);
    let err = |e: csv::Error| io_error(&path, e.into());
    let mut w = csv::Writer::from_path(&path).map_err(err)?;
    w.write_record(header).map_err(err)?;
    for r in rows {
        w.write_record(r).map_err(err)?;
    }
    w.flush().map_err(|source| io_error(&path, source))?;
    files.push(name.to_string());
    Ok(())
}

/// Writes every figure of `s` into `dir` and returns the file names written.
pub fn write_all(s: &Summary, dir: &Path) -> Result<Vec<String>> {
    let mut files = Vec::new();
    write(
        dir,
        "summary.json",
        &(serde_json::to_string_pretty(s)? + "\n"),
        &mut files,
    )?;

    let kind = |k| {
        serde_json::to_value(k)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default()
    };
    let (mut curves, mut segments) = (Vec::new(), Vec::new());
    for m in &s.metrics {
        let task = m.task.name();
        for p in &m.curve {
            curves.push(row![
                m.name,
                task,
                p.trial,
                kind(p.kind),
                p.error_m.n,
                o(p.error_m.mean),
                o(p.error_m.lower),
                o(p.error_m.upper),
                p.miss_rate,
                p.alpha,
                p.c,
            ]);
        }
        for g in &m.segments {
            let imp = g.improvement_m;
            let fit = g.fit.as_ref();
            segments.push(row![
                m.name,
                task,
                g.index,
                kind(g.kind),
                g.first_trial,
                g.trials,
                g.error_m.n,
                o(g.error_m.mean),
                o(g.error_m.lower),
                o(g.error_m.upper),
                g.miss_rate,
                imp.map_or(String::new(), |i| i.n.to_string()),
                o(imp.and_then(|i| i.mean)),
                o(imp.and_then(|i| i.lower)),
                o(imp.and_then(|i| i.upper)),
                o(fit.map(|f| f.a)),
                o(fit.map(|f| f.b)),
                o(fit.map(|f| f.c)),
                o(fit.map(|f| f.rms)),
                fit.map_or(String::new(), |f| f.converged.to_string()),
            ]);
        }
    }
    write_csv(
        dir,
        "curves.csv",
        &[
            "schedule",
            "task",
            "trial",
            "kind",
            "hits",
            "mean_error_m",
            "lower_m",
            "upper_m",
            "miss_rate",
            "alpha",
            "c",
        ],
        &curves,
        &mut files,
    )?;
    let curves_json: Vec<_> = s
        .metrics
        .iter()
        .map(|m| serde_json::json!({"name": m.name, "task": m.task, "curve": m.curve}))
        .collect();
    write(
        dir,
        "curves.json",
        &(serde_json::to_string(&curves_json)? + "\n"),
        &mut files,
    )?;
    write_csv(
        dir,
        "segments.csv",
        &[
            "schedule",
            "task",
            "segment",
            "kind",
            "first_trial",
            "trials",
            "learners",
            "mean_error_m",
            "lower_m",
            "upper_m",
            "miss_rate",
            "improvement_learners",
            "improvement_m",
            "improvement_lower_m",
            "improvement_upper_m",
            "fit_a_m",
            "fit_b_per_trial",
            "fit_c_m",
            "fit_rms_m",
            "fit_converged",
        ],
        &segments,
        &mut files,
    )?;

    let mut retention = Vec::new();
    for r in &s.schedules {
        let m = s
            .metrics
            .iter()
            .find(|m| m.name == r.name)
            .expect("ranked schedules have metrics");
        let t = &m.retention;
        retention.push(row![
            r.task.name(),
            r.rank,
            r.name,
            r.policy,
            o(t.plateau_m.mean),
            o(t.plateau_m.lower),
            o(t.plateau_m.upper),
            o(t.immediate_m.mean),
            o(t.immediate_m.lower),
            o(t.immediate_m.upper),
            t.plateau_m.n,
            t.rebound_trials,
            t.recovery_trial.map_or(String::new(), |k| k.to_string()),
            r.miss_rate,
        ]);
    }
    write_csv(
        dir,
        "retention.csv",
        &[
            "task",
            "rank",
            "schedule",
            "policy",
            "retention_error_m",
            "retention_lower_m",
            "retention_upper_m",
            "immediate_error_m",
            "immediate_lower_m",
            "immediate_upper_m",
            "learners",
            "rebound_trials",
            "recovery_trial",
            "miss_rate",
        ],
        &retention,
        &mut files,
    )?;
    write(
        dir,
        "retention.json",
        &(serde_json::to_string_pretty(&s.schedules)? + "\n"),
        &mut files,
    )?;

    let (mut friedman, mut paired) = (Vec::new(), Vec::new());
    for t in &s.tests {
        let task = t.task.name();
        if let Some(f) = &t.friedman {
            friedman.push(row![
                task,
                "paired",
                f.learners_used,
                f.learners_dropped,
                f.schedules,
                f.chi2,
                f.df,
                f.p,
                f.kendall_w
            ]);
        }
        for w in &t.paired {
            paired.push(row![
                task,
                w.schedule,
                w.control,
                w.n,
                w.mean_diff_m,
                w.diff_ci_m[0],
                w.diff_ci_m[1],
                w.v,
                w.p,
                w.p_bonferroni,
                w.rank_biserial,
                w.worse_for,
                w.better_for
            ]);
        }
    }
    write_csv(
        dir,
        "friedman.csv",
        &[
            "task",
            "design",
            "learners_used",
            "learners_dropped",
            "schedules",
            "chi2",
            "df",
            "p",
            "kendall_w",
        ],
        &friedman,
        &mut files,
    )?;
    write_csv(
        dir,
        "paired.csv",
        &[
            "task",
            "schedule",
            "control",
            "n_pairs",
            "mean_diff_m",
            "diff_lower_m",
            "diff_upper_m",
            "v",
            "p",
            "p_bonferroni",
            "rank_biserial",
            "worse_for",
            "better_for",
        ],
        &paired,
        &mut files,
    )?;
    write(
        dir,
        "tests.json",
        &(serde_json::to_string_pretty(&s.tests)? + "\n"),
        &mut files,
    )?;
    files.extend(plot::write_plots(s, dir)?);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{execute, summarise, ExecuteOptions, SweepConfig};
    use std::sync::atomic::AtomicBool;

    /// Two short ball-return schedules, one named with a comma, quotes and a semicolon.
    const TRICKY: &str = r#"
seed = 7
learners = 3
[[schedules]]
name = 'br "none", baseline; v2'
task = "ball-return"
policy = { kind = "no-assist" }
protocol = { segments = [{ kind = "unassisted", trials = 6 }, { kind = "coached", trials = 6 }, { kind = "test", trials = 6 }] }
[[schedules]]
name = "br-constant"
task = "ball-return"
policy = { kind = "constant", alpha = 0.5, c = 1.0 }
protocol = { segments = [{ kind = "unassisted", trials = 6 }, { kind = "coached", trials = 6 }, { kind = "test", trials = 6 }] }
"#;

    fn read(path: &Path) -> (csv::StringRecord, Vec<csv::StringRecord>) {
        let mut r = csv::Reader::from_path(path).unwrap();
        let header = r.headers().unwrap().clone();
        let rows = r.records().map(|x| x.unwrap()).collect();
        (header, rows)
    }

    #[test]
    fn csv_tables_quote_schedule_names_with_commas_and_quotes() {
        let config = SweepConfig::from_toml(TRICKY).unwrap();
        let name = config.schedules[0].name.clone();
        assert!(name.contains(',') && name.contains('"'));
        let dir = std::env::temp_dir().join(format!("coachgym-csv-quoting-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let stop = AtomicBool::new(false);
        let options = ExecuteOptions {
            out: &dir,
            threads: 1,
            resume: false,
            stop: &stop,
            format: Default::default(),
        };
        let results = execute(&config, &options, &mut |_, _| {}).unwrap();
        let files = write_all(&summarise(&results).unwrap(), &dir).unwrap();
        for file in ["curves.csv", "segments.csv", "retention.csv", "paired.csv"] {
            assert!(files.iter().any(|f| f == file), "{file} not written");
            let (header, rows) = read(&dir.join(file));
            assert!(!rows.is_empty(), "{file} has no rows");
            // Every row parses back to the header's width: no field was split at the name's comma.
            assert!(rows.iter().all(|r| r.len() == header.len()), "{file}");
            assert!(
                rows.iter().any(|r| r.iter().any(|f| f == name)),
                "{file} lost the name {name:?}"
            );
        }
        // The curve has one row per schedule and trial (6 + 6 + 6 each).
        assert_eq!(read(&dir.join("curves.csv")).1.len(), 2 * 18);
        let raw = std::fs::read_to_string(dir.join("curves.csv")).unwrap();
        assert!(
            raw.contains(r#""br ""none"", baseline; v2""#),
            "RFC 4180 quoting"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
