//! Checking a whole sweep config before anything runs: bounds on every size, names, each schedule's protocol
//! and its policy against its task's action space, and that every environment builds.

use super::config::{test_len, SweepConfig, MAX_LEARNERS};
use crate::document::named;
use crate::{Error, Result};
use coachgym_baselines::input::check_name;
use coachgym_env::session::{AnyEnv, TrialKind};
use coachgym_env::Compact;

/// Most schedules in one sweep: 256 (a 16 x 16 grid; the default config has 15). The group tests compare
/// every pair of a task's schedules.
pub const MAX_SCHEDULES: usize = 256;

/// Most learner-trials in one sweep, `learners x trials` summed over the schedules: 1 billion. The
/// statistics stream the results from disk and keep 48 bytes per learner and schedule, so memory does not
/// bound a sweep; disk and time do: this bound is about 3 million ball-return sessions, some 30 GB of Parquet
/// (as JSON lines, three times that) and days of CPU. The default config (15 schedules, 100 learners) is
/// 220 500.
pub const MAX_LEARNER_TRIALS: u64 = 1_000_000_000;

/// Most learner-trials in one chunk (`chunk x` a protocol's trials): 1 million, about 100 MB of JSON lines or
/// 15 MB of Parquet (ball return), which the writer builds and `--resume` reads back whole.
pub const MAX_CHUNK_TRIALS: u64 = 1_000_000;

/// An env error after its key: the reason of an `Invalid` on that key, else the whole message.
fn after_key(prefix: &str, e: &coachgym_env::Error) -> String {
    match (e.root(), e.param_name()) {
        (coachgym_env::Error::Invalid { name, reason }, _) => format!("{prefix}.{name}: {reason}"),
        (_, Some(name)) => format!("{prefix}.{name}: {e}"),
        (_, None) => format!("{prefix}: {e}"),
    }
}

impl SweepConfig {
    /// Checks every value, naming the first bad key (`config: schedules[2] "br-c".policy.alpha: ...`).
    pub fn validate(&self) -> Result<()> {
        self.validate_as("config")
    }

    /// [`SweepConfig::validate`] with errors starting `origin: ` (the config file's path).
    pub fn validate_as(&self, origin: &str) -> Result<()> {
        self.check()
            .map_err(|m| Error::Config(format!("{origin}: {m}")))
    }

    /// The checks, in file order; the message starts with the key.
    pub(crate) fn check(&self) -> std::result::Result<(), String> {
        let range = |key: &str, v: u64, lo: u64, hi: u64| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(format!(
                    "{key}: {key} = {v} is out of range: {lo} <= {key} <= {hi}"
                ))
            }
        };
        range("learners", self.learners, 2, MAX_LEARNERS)?;
        range("chunk", self.chunk, 1, MAX_LEARNERS)?;
        if !(self.level > 0.0 && self.level < 1.0) {
            return Err(format!(
                "level: level = {} is out of range: 0 < level < 1",
                Compact(self.level)
            ));
        }
        if self.schedules.is_empty() || self.schedules.len() > MAX_SCHEDULES {
            return Err(format!(
                "schedules: there are {} schedules; a sweep has 1 to {MAX_SCHEDULES}",
                self.schedules.len()
            ));
        }
        let names: Vec<Option<String>> = self
            .schedules
            .iter()
            .map(|s| Some(s.name.clone()))
            .collect();
        let mut learner_trials: u64 = 0;
        for (i, s) in self.schedules.iter().enumerate() {
            let index = format!("schedules[{i}]");
            check_name(&s.name).map_err(|m| format!("{index}.name: {m}"))?;
            let key = named("schedules", &index, &names);
            if let Some(j) = self.schedules[..i].iter().position(|o| o.name == s.name) {
                return Err(format!(
                    "{key}.name: \"{}\" is already the name of schedules[{j}]",
                    s.name
                ));
            }
            let protocol = s.protocol();
            protocol.validate().map_err(|e| after_key(&key, &e))?;
            if protocol.segments.first().map(|g| g.kind) != Some(TrialKind::Unassisted) {
                return Err(format!(
                    "{key}.protocol: it must start with unassisted trials (the baseline improvements are \
                     measured against)"
                ));
            }
            let n_test = test_len(&protocol);
            let r = s.rebound_trials();
            if n_test < 3 || r >= n_test {
                return Err(format!(
                    "{key}.rebound_trials: rebound_trials = {r} is out of range: 0 <= rebound_trials < {n_test} \
                     (the test segment's length, which must be at least 3)"
                ));
            }
            let options = s.env_options();
            s.policy
                .check_for(s.task, &options.action_space())
                .map_err(|e| format!("{key}.policy.{e}"))?;
            AnyEnv::new(&options).map_err(|e| after_key(&key, &e))?;
            let trials = protocol.len() as u64;
            if self.chunk.min(self.learners) * trials > MAX_CHUNK_TRIALS {
                return Err(format!(
                    "chunk: chunk = {} learners x {trials} trials of {key} is more than the {MAX_CHUNK_TRIALS} \
                     learner-trials a results line may hold; lower chunk",
                    self.chunk
                ));
            }
            learner_trials = learner_trials.saturating_add(self.learners * trials);
        }
        if learner_trials > MAX_LEARNER_TRIALS {
            return Err(format!(
                "learners: learners = {} over the schedules' trials makes {} learner-trials, more than the {} a \
                 sweep may run (disk and time: see the README); lower learners \
                 (--learners) or shorten the protocols",
                self.learners,
                Compact(learner_trials as f64),
                Compact(MAX_LEARNER_TRIALS as f64)
            ));
        }
        Ok(())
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

    fn schedule(name: &str, task: &str, policy: &str) -> String {
        format!("\n[[schedules]]\nname = \"{name}\"\ntask = \"{task}\"\npolicy = {policy}\n")
    }

    fn err(text: &str) -> String {
        SweepConfig::from_toml(text).unwrap_err().to_string()
    }

    #[test]
    fn a_c_outside_the_task_range_names_file_schedule_and_key_before_anything_runs() {
        // Regression: the error came after earlier schedules had run 20 chunks, naming no schedule or key.
        let text = format!(
            "{ONE}{}{}{}",
            schedule("b", "ball-return", "{ kind = \"no-assist\" }"),
            schedule("c", "target-hitting", "{ kind = \"vra\" }"),
            schedule(
                "th-slow",
                "target-hitting",
                "{ kind = \"constant\", alpha = 1.0, c = 3 }"
            ),
        );
        assert_eq!(
            err(&text),
            "config: schedules[3] \"th-slow\".policy.c: c = 3 is out of range: 0.5 <= c <= 1.5"
        );
        let dir = std::env::temp_dir().join(format!("coachgym-check-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("sweep.toml");
        std::fs::write(&path, &text).unwrap();
        let e = SweepConfig::load(&path).unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "{}: schedules[3] \"th-slow\".policy.c: c = 3 is out of range: 0.5 <= c <= 1.5",
                path.display()
            )
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_vra_schedule_on_ball_return_is_refused() {
        let e = err(&format!(
            "{ONE}{}",
            schedule("v", "ball-return", "{ kind = \"vra\" }")
        ));
        assert!(
            e.starts_with("config: schedules[1] \"v\".policy.kind: vra "),
            "{e}"
        );
    }

    #[test]
    fn an_empty_step_table_is_refused() {
        let e = err(&format!(
            "{ONE}{}",
            schedule("s", "ball-return", "{ kind = \"stepped\", steps = [] }")
        ));
        assert!(
            e.starts_with(
                "config: schedules[1] \"s\".policy.steps: there must be at least one step"
            ),
            "{e}"
        );
    }

    #[test]
    fn control_characters_in_names_are_refused() {
        // Regression: a NUL in a schedule name made the SVG plots invalid.
        let e = err(&ONE.replace("name = \"a\"", "name = \"a\\u0000b\""));
        assert!(
            e.starts_with("config: schedules[0].name: \"a\\0b\" holds"),
            "{e}"
        );
    }

    #[test]
    fn huge_protocols_are_refused() {
        // Regression: a test segment of 1e8 trials ran for ever.
        let e = err(&format!(
            "{ONE}protocol = {{ segments = [{{ kind = \"unassisted\", trials = 5 }}, {{ kind = \"test\", trials = 100000000 }}] }}\n"
        ));
        assert!(
            e.starts_with(
                "config: schedules[0] \"a\".protocol: segments[1].trials: trials = 100000000"
            ),
            "{e}"
        );
    }

    #[test]
    fn a_sweep_too_large_to_run_is_refused_naming_learners() {
        let more: String = ["b", "c", "d"]
            .iter()
            .map(|n| schedule(n, "ball-return", "{ kind = \"no-assist\" }"))
            .collect();
        let e = err(&(ONE.replace("learners = 4", "learners = 1000000") + &more));
        assert!(
            e.starts_with("config: learners: learners = 1000000 "),
            "{e}"
        );
        assert!(e.contains("1.248e9 learner-trials"), "{e}");
        // One schedule of a million learners streams: it is not refused.
        SweepConfig::from_toml(&ONE.replace("learners = 4", "learners = 1000000")).unwrap();
        let e = err(&ONE.replace("learners = 4", "learners = 100000\nchunk = 100000"));
        assert!(e.starts_with("config: chunk: "), "{e}");
    }

    #[test]
    fn too_many_schedules_are_refused() {
        let mut text = String::from("learners = 2\n");
        for i in 0..=MAX_SCHEDULES {
            text.push_str(&schedule(
                &format!("s{i}"),
                "ball-return",
                "{ kind = \"no-assist\" }",
            ));
        }
        assert!(err(&text).starts_with("config: schedules: there are 257 schedules"));
    }
}
