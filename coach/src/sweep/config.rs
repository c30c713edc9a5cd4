//! The sweep config: which schedules run on which task, how many learners, which seed; TOML or JSON, validated.
//!
//! A config is one document of at most [`MAX_CONFIG_BYTES`]; every table refuses unknown keys, and every bad
//! value is a one-line error naming its key the way the file spells it, with the schedule's name, for example
//! `schedules[2] "br-c".policy.alpha: alpha = 1.5 is out of range: 0 <= alpha <= 1`. The checks themselves
//! (bounds, each policy against its task) are in `check.rs`.

use crate::{Error, Result};
use coachgym_baselines::input::read_limited;
use coachgym_baselines::PolicySpec;
use coachgym_env::learner::Preset;
use coachgym_env::learner::TaskPopulation;
use coachgym_env::session::EnvOptions;
use coachgym_env::session::{Protocol, Task, TrialKind};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The embedded default config (`coach/sweep-default.toml`): every baseline on both tasks.
pub const DEFAULT_TOML: &str = include_str!("../../sweep-default.toml");

/// Most learners a config may ask for per schedule (the sweep as a whole is bounded too, see
/// [`MAX_LEARNER_TRIALS`](super::MAX_LEARNER_TRIALS)).
pub const MAX_LEARNERS: u64 = 1_000_000;

/// Largest config file read: 1 MiB (the default config is 4 KB); read with that limit, so `--config
/// /dev/zero` is refused at once.
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// One assist schedule: a policy run on one task for every learner of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleConfig {
    /// Unique name, used in tables, plots and the results file (no default; non-empty, one line: commas and
    /// quotes are fine, the CSV tables quote them).
    pub name: String,
    /// The task (no default).
    pub task: Task,
    /// The learner population. Default novice.
    #[serde(default)]
    pub preset: Preset,
    /// The session protocol. Default: the task's paper's (the VT paper's VRA protocol for target hitting,
    /// the PV paper's 3 x 104 trials for ball return).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub protocol: Option<Protocol>,
    /// A population file whose learners replace the preset's (`population = "br.json"`, relative to the
    /// config file's directory). Default none: the preset's (the embedded default for novices).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub population: Option<PathBuf>,
    /// The learners read from `population` when the config was read (kept in results headers, so that a
    /// resume after the file changed is refused). Default none.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        rename = "population_learners"
    )]
    pub loaded: Option<TaskPopulation>,
    /// The coaching policy (no default).
    pub policy: PolicySpec,
    /// Test trials the post-washout rebound is taken to last; the plateau retention is the mean of the test
    /// trials after them. Default `min(15, n_test / 2)` (see [`ScheduleConfig::rebound_trials`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rebound_trials: Option<usize>,
}

impl ScheduleConfig {
    /// The protocol this schedule runs: its own or the task's default.
    pub fn protocol(&self) -> Protocol {
        self.protocol
            .clone()
            .unwrap_or_else(|| self.task.paper_protocol())
    }

    /// The environment options.
    pub fn env_options(&self) -> EnvOptions {
        EnvOptions {
            task: self.task,
            preset: self.preset,
            protocol: Some(self.protocol()),
            population: self.loaded,
            reward: Default::default(),
        }
    }

    /// Test trials counted as the rebound: the configured value, else `min(15, n_test / 2)` with `n_test` the
    /// length of the protocol's last (test) segment. 15 trials cover the rebound of the PV paper's learners after
    /// washout (the paper saw recovery within about ten trials; `coach/tests/reproduce_papers.rs` holds the
    /// synthetic learners to 15); short tests (the VT paper's 5) keep their later half.
    pub fn rebound_trials(&self) -> usize {
        let n_test = test_len(&self.protocol());
        self.rebound_trials.unwrap_or((n_test / 2).min(15))
    }
}

/// Length of the protocol's last segment (the test), 0 if it has none.
pub(crate) fn test_len(p: &Protocol) -> usize {
    p.segments
        .last()
        .filter(|s| s.kind == TrialKind::Test)
        .map_or(0, |s| s.trials)
}

/// A whole sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepConfig {
    /// Master seed: learner `i` of every schedule is the same person (population draw `(seed, i)`). Default 1.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Learners per schedule, `[2, 1e6]`. Default 64.
    #[serde(default = "default_learners")]
    pub learners: u64,
    /// Learners per chunk, the unit of work saved at once (one Parquet file, or one line with `--format jsonl`)
    /// and of one Ray task, `[1, 1e6]`. Default 50: enough work that a task's fixed cost stays small. Part of
    /// the results' identity for `--resume`, but not of the numbers.
    #[serde(default = "default_chunk")]
    pub chunk: u64,
    /// Confidence level of every interval, `(0, 1)`. Default 0.95.
    #[serde(default = "default_level")]
    pub level: f64,
    /// The schedules, at least one.
    pub schedules: Vec<ScheduleConfig>,
}

fn default_seed() -> u64 {
    1
}
fn default_learners() -> u64 {
    64
}
fn default_chunk() -> u64 {
    50
}
fn default_level() -> f64 {
    0.95
}

impl SweepConfig {
    /// The embedded default config.
    pub fn default_config() -> Self {
        Self::from_toml(DEFAULT_TOML).expect("the embedded default config is valid")
    }

    /// Parses and validates TOML text. Errors are one line starting `config: ` and the key.
    pub fn from_toml(text: &str) -> Result<Self> {
        let mut c = Self::parse_toml(text).map_err(|m| Error::Config(format!("config: {m}")))?;
        c.read_populations(Path::new(""))
            .map_err(|m| Error::Config(format!("config: {m}")))?;
        Ok(c)
    }

    /// Parses and validates JSON text: one document (trailing data is an error), every key known.
    pub fn from_json(text: &str) -> Result<Self> {
        let mut c = Self::parse_json(text).map_err(|m| Error::Config(format!("config: {m}")))?;
        c.read_populations(Path::new(""))
            .map_err(|m| Error::Config(format!("config: {m}")))?;
        Ok(c)
    }

    /// Reads a config file of at most [`MAX_CONFIG_BYTES`] (read with that limit): JSON if its name ends in
    /// `.json`, TOML otherwise. Errors are one line starting with the path: `sweep.toml: schedules[3]
    /// "th-slow".policy.c: c = 3 is out of range: 0.5 <= c <= 1`.
    pub fn load(path: &Path) -> Result<Self> {
        let at = |m: String| Error::Config(format!("{}: {m}", path.display()));
        let text = read_limited(path, MAX_CONFIG_BYTES).map_err(|e| at(e.into()))?;
        let mut c = if path.extension().is_some_and(|e| e == "json") {
            Self::parse_json(&text)
        } else {
            Self::parse_toml(&text)
        }
        .map_err(at)?;
        let dir = path.parent().unwrap_or(Path::new(""));
        c.read_populations(dir).map_err(at)?;
        Ok(c)
    }

    /// Reads every schedule's `population` file (relative to `dir`), checking its task.
    fn read_populations(&mut self, dir: &Path) -> std::result::Result<(), String> {
        for (i, s) in self.schedules.iter_mut().enumerate() {
            if let Some(p) = &s.population {
                let file = dir.join(p);
                let loaded = crate::population::load(&file, s.task).map_err(|e| {
                    let m = e.to_string();
                    let m = m.strip_prefix("--population: ").unwrap_or(&m).to_string();
                    format!("schedules[{i}] {:?}.population: {m}", s.name)
                })?;
                s.loaded = Some(loaded);
            }
        }
        Ok(())
    }

    fn parse_toml(text: &str) -> std::result::Result<Self, String> {
        let c: Self = crate::document::from_toml(text, "schedules")?;
        c.check()?;
        Ok(c)
    }

    /// Parses and validates config text whose format is not named: JSON if it starts with `{` (after
    /// whitespace), TOML otherwise (Python's `coachgym.sweep(text)`).
    pub fn from_text(text: &str) -> Result<Self> {
        if crate::document::looks_like_json(text) {
            Self::from_json(text)
        } else {
            Self::from_toml(text)
        }
    }

    fn parse_json(text: &str) -> std::result::Result<Self, String> {
        let c: Self = crate::document::from_json(text, "schedules")?;
        c.check()?;
        Ok(c)
    }

    /// Number of chunks (saved results files) per schedule.
    pub fn chunks(&self) -> u64 {
        self.learners.div_ceil(self.chunk)
    }

    /// The learners of chunk `k`.
    pub fn chunk_learners(&self, k: u64) -> std::ops::Range<u64> {
        let start = k * self.chunk;
        start..(start + self.chunk).min(self.learners)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ONE: &str = r#"
learners = 4
[[schedules]]
name = "a"
task = "ball-return"
policy = { kind = "constant", alpha = 0.5, c = 1.0 }
"#;

    #[test]
    fn a_schedule_population_is_read_relative_to_the_config_file() {
        let dir = std::env::temp_dir().join(format!("coachgym-sweep-pop-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("pops")).unwrap();
        let file = coachgym_baselines::PopulationFile::embedded(Task::BallReturn);
        std::fs::write(dir.join("pops/br.json"), file.to_json()).unwrap();
        let text = ONE.replace(
            "task = \"ball-return\"",
            "task = \"ball-return\"\npopulation = \"pops/br.json\"",
        );
        std::fs::write(dir.join("sweep.toml"), text).unwrap();
        let c = SweepConfig::load(&dir.join("sweep.toml")).unwrap();
        let want = file.population().unwrap();
        assert_eq!(c.schedules[0].loaded, Some(want));
        assert_eq!(c.schedules[0].env_options().population, Some(want));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_default_config_holds_every_baseline_on_both_tasks() {
        let c = SweepConfig::default_config();
        for task in [Task::BallReturn, Task::TargetHitting] {
            let kinds: Vec<String> = c
                .schedules
                .iter()
                .filter(|s| s.task == task)
                .map(|s| serde_json::to_value(&s.policy).unwrap()["kind"].to_string())
                .collect();
            for k in [
                "\"no-assist\"",
                "\"constant\"",
                "\"fading\"",
                "\"stepped\"",
                "\"assist-as-needed\"",
                "\"challenge-point\"",
            ] {
                assert!(kinds.iter().any(|x| x == k), "{task:?} lacks {k}");
            }
            // Both fading shapes.
            let fades = c
                .schedules
                .iter()
                .filter(|s| s.task == task)
                .filter_map(|s| match &s.policy {
                    PolicySpec::Fading(f) => Some(f.fade),
                    _ => None,
                })
                .count();
            assert!(fades >= 2, "{task:?} has {fades} fading schedules");
        }
        // The VT paper's own method on its own task.
        assert!(c
            .schedules
            .iter()
            .any(|s| s.task == Task::TargetHitting && matches!(s.policy, PolicySpec::Vra(_))));
    }

    #[test]
    fn unknown_keys_are_named() {
        let e = SweepConfig::from_toml(&ONE.replace("learners", "learnerz")).unwrap_err();
        assert!(e.to_string().contains("learnerz"), "{e}");
        let e = SweepConfig::from_toml(&ONE.replace("c = 1.0", "c = 1.0, beta = 2")).unwrap_err();
        let m = e.to_string();
        assert!(
            m.starts_with("config: schedules[0] \"a\".policy.beta: unknown field `beta`"),
            "{m}"
        );
        let e = SweepConfig::from_toml(
            &ONE.replace("task =", "preset = \"novice\"\ncolour = 1\ntask ="),
        )
        .unwrap_err();
        assert!(
            e.to_string().contains("schedules[0]") && e.to_string().contains("colour"),
            "{e}"
        );
    }

    #[test]
    fn out_of_range_values_are_named_by_key() {
        let two = format!(
            "{ONE}\n[[schedules]]\nname = \"b\"\ntask = \"ball-return\"\npolicy = {{ kind = \"no-assist\" }}\n\
             [[schedules]]\nname = \"c\"\ntask = \"ball-return\"\npolicy = {{ kind = \"constant\", alpha = 1.5, c = 1.0 }}\n"
        );
        let e = SweepConfig::from_toml(&two).unwrap_err().to_string();
        assert!(
            e.starts_with("config: schedules[2] \"c\".policy.alpha:"),
            "{e}"
        );
        let e = SweepConfig::from_toml(&ONE.replace("learners = 4", "learners = 1")).unwrap_err();
        assert!(e.to_string().starts_with("config: learners:"), "{e}");
        let e = SweepConfig::from_toml(&ONE.replace("learners = 4", "level = 1.0")).unwrap_err();
        assert!(e.to_string().starts_with("config: level:"), "{e}");
        let e = SweepConfig::from_toml(&format!("{ONE}rebound_trials = 104\n")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("config: schedules[0] \"a\".rebound_trials:"),
            "{e}"
        );
        let dup = format!("{ONE}{}", &ONE[ONE.find("[[").unwrap()..]);
        let e = SweepConfig::from_toml(&dup).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("config: schedules[1] \"a\".name:"),
            "{e}"
        );
    }

    #[test]
    fn schedule_names_may_hold_commas_and_quotes_but_not_line_breaks() {
        let named = |n: &str| ONE.replace("name = \"a\"", &format!("name = {n}"));
        let c = SweepConfig::from_toml(&named(r#"'a, "b"; c'"#)).unwrap();
        assert_eq!(c.schedules[0].name, r#"a, "b"; c"#);
        for bad in [r#""a\nb""#, r#""a\tb""#, r#""  ""#] {
            let e = SweepConfig::from_toml(&named(bad)).unwrap_err().to_string();
            assert!(e.starts_with("config: schedules[0].name:"), "{bad}: {e}");
        }
    }

    #[test]
    fn json_configs_are_read_and_checked_the_same_way() {
        let c = SweepConfig::from_toml(ONE).unwrap();
        let text = serde_json::to_string(&c).unwrap();
        assert_eq!(SweepConfig::from_json(&text).unwrap(), c);
        assert_eq!(SweepConfig::from_text(&format!("\n  {text}")).unwrap(), c);
        assert_eq!(SweepConfig::from_text(ONE).unwrap(), c);
        let e = SweepConfig::from_text("learners = ")
            .unwrap_err()
            .to_string();
        assert!(e.contains("TOML") || e.contains("line 1"), "{e}");
        let e =
            SweepConfig::from_json(&text.replace("\"alpha\":0.5", "\"alpha\":-0.1")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("config: schedules[0] \"a\".policy.alpha:"),
            "{e}"
        );
    }

    #[test]
    fn json_with_trailing_data_is_refused() {
        // Regression: a second document or garbage after the config was silently ignored.
        let text = serde_json::to_string(&SweepConfig::from_toml(ONE).unwrap()).unwrap();
        for tail in [" {\"x\": 1}", "garbage", "]"] {
            let e = SweepConfig::from_json(&format!("{text}{tail}"))
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("trailing characters") && e.contains("one JSON document"),
                "{e}"
            );
        }
        SweepConfig::from_json(&format!("\n{text}\n")).unwrap();
    }

    #[test]
    fn json_key_paths_are_not_doubled() {
        // Regression: `{"bogus": 1}` read `bogus.bogus: unknown field`.
        let text = serde_json::to_string(&SweepConfig::from_toml(ONE).unwrap()).unwrap();
        let e = SweepConfig::from_json(&text.replacen('{', "{\"bogus\":1,", 1))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("config: bogus: unknown field `bogus`"), "{e}");
        let e = SweepConfig::from_json(&text.replace("\"task\"", "\"bogus\":2,\"task\""))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("config: schedules[0] \"a\".bogus: unknown field"),
            "{e}"
        );
    }

    #[test]
    fn unknown_keys_on_parameterless_kinds_are_refused() {
        // Regression: `{"kind": "no-assist", "alpha": 1, "c": 0.1}` ran as no-assist.
        let e = SweepConfig::from_toml(&ONE.replace(
            "{ kind = \"constant\", alpha = 0.5, c = 1.0 }",
            "{ kind = \"no-assist\", alpha = 1, c = 0.1 }",
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("config: schedules[0] \"a\".policy.alpha: unknown field `alpha`"),
            "{e}"
        );
        let e = SweepConfig::from_toml(&ONE.replace(
            "{ kind = \"constant\", alpha = 0.5, c = 1.0 }",
            "{ kind = \"fading\", alpha_start = 1.0, alpha_end = 0.0, c = 1.0, fade = { shape = \"linear\", tau = 3 } }",
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("config: schedules[0] \"a\".policy.fade.tau: unknown field `fade.tau`"),
            "{e}"
        );
    }

    #[test]
    fn toml_errors_are_one_line_with_line_and_column() {
        // Regression: a TOML syntax error spanned six lines.
        let e = SweepConfig::from_toml(&format!("{ONE}[[\n"))
            .unwrap_err()
            .to_string();
        assert!(!e.contains('\n'), "{e}");
        assert!(
            e.starts_with("config: ") && e.contains("(line 7, column 3)"),
            "{e}"
        );
    }

    #[test]
    fn chunks_cover_every_learner_once() {
        let mut c = SweepConfig::from_toml(ONE).unwrap();
        c.learners = 10;
        c.chunk = 4;
        let all: Vec<u64> = (0..c.chunks()).flat_map(|k| c.chunk_learners(k)).collect();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
    }
}
