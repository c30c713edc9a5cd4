//! Saving a session in progress and restoring it: the episode as JSON text, so a restored env continues bit for bit.

use super::episode::Episode;
use super::{AnyEnv, Env, Task};
use crate::{Error, Result};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use serde_json::Value;

/// The `format` field of a saved env state.
pub const STATE_FORMAT: &str = "coachgym-env-state";

/// The state version this build writes and reads.
pub const STATE_VERSION: u32 = 1;

/// A saved env: its task and the episode in progress (`None` before the first reset).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Saved<T> {
    format: String,
    version: u32,
    task: Task,
    episode: Option<T>,
}

fn bad(reason: impl Into<String>) -> Error {
    Error::Invalid {
        name: "state",
        reason: reason.into(),
    }
}

fn save<T: Serialize>(task: Task, episode: Option<&T>) -> Value {
    let saved = Saved {
        format: STATE_FORMAT.into(),
        version: STATE_VERSION,
        task,
        episode,
    };
    // Floats are written with the shortest digits that read back to the same bits (serde_json's
    // `float_roundtrip` makes the reading exact), so a restored episode is the saved one, bit for bit.
    serde_json::to_value(&saved).expect("an episode serialises")
}

/// Reads a saved episode for `env`, refusing one of another task, version, learner configuration or
/// protocol; `fresh` rebuilds the episode `env` would start for the saved learner, to compare with.
fn load<const N: usize, E: Env>(
    env: &mut E,
    task: Task,
    saved: &Value,
    fresh: impl Fn(&E) -> Option<Episode<N>>,
) -> Result<Option<Episode<N>>> {
    // The header first, so a state of another task or version is named as such, not as a shape mismatch.
    let header: Saved<serde::de::IgnoredAny> = parse(saved)?;
    check(&header, task)?;
    let saved: Saved<Episode<N>> = parse(saved)?;
    let Some(episode) = saved.episode else {
        return Ok(None);
    };
    let (seed, learner) = episode.key();
    env.reset_learner(seed, learner);
    let len = env.protocol().len();
    match fresh(env) {
        Some(f) if f.accepts(&episode, len) => Ok(Some(episode)),
        _ => Err(bad(format!(
            "it does not belong to this env: learner ({seed}, {learner}) after {} trials differs from this \
             env's population, preset, protocol or reward options",
            episode.trial
        ))),
    }
}

fn check<T>(saved: &Saved<T>, task: Task) -> Result<()> {
    if saved.format != STATE_FORMAT || saved.version != STATE_VERSION {
        return Err(bad(format!(
            "this is {:?} version {}, not {STATE_FORMAT:?} version {STATE_VERSION}",
            saved.format, saved.version
        )));
    }
    if saved.task != task {
        return Err(bad(format!(
            "it was saved from a {} env, not {}",
            saved.task.name(),
            task.name()
        )));
    }
    Ok(())
}

fn parse<T: DeserializeOwned>(saved: &Value) -> Result<T> {
    T::deserialize(saved).map_err(|e| bad(format!("not a saved env state: {e}")))
}

impl AnyEnv {
    /// The session in progress as JSON text (format [`STATE_FORMAT`], version [`STATE_VERSION`]): the
    /// episode's learner, trial index, observation and reward bookkeeping. [`AnyEnv::restore_state`] on an env
    /// built with the same options continues it bit for bit.
    pub fn save_state(&self) -> String {
        self.state_value().to_string()
    }

    /// [`AnyEnv::save_state`] as a JSON value (what the vector env's state nests, without printing it).
    pub(crate) fn state_value(&self) -> Value {
        match self {
            AnyEnv::BallReturn(e) => save(Task::BallReturn, e.episode()),
            AnyEnv::TargetHitting(e) => save(Task::TargetHitting, e.episode()),
        }
    }

    /// Continues the session saved by [`AnyEnv::save_state`]. A state of another task or version, or whose
    /// learner this env's population would not draw (another preset, population file or protocol), is an
    /// error naming `state`, and the env is then reset to no episode.
    pub fn restore_state(&mut self, text: &str) -> Result<()> {
        let saved: Value =
            serde_json::from_str(text).map_err(|e| bad(format!("not a saved env state: {e}")))?;
        self.restore_value(&saved)
    }

    /// [`AnyEnv::restore_state`] from a JSON value.
    pub(crate) fn restore_value(&mut self, saved: &Value) -> Result<()> {
        match self {
            AnyEnv::BallReturn(e) => {
                let r = load(e.as_mut(), Task::BallReturn, saved, |e| {
                    e.episode().copied()
                });
                e.set_episode(r.as_ref().ok().copied().flatten());
                r.map(|_| ())
            }
            AnyEnv::TargetHitting(e) => {
                let r = load(e.as_mut(), Task::TargetHitting, saved, |e| {
                    e.episode().copied()
                });
                e.set_episode(r.as_ref().ok().copied().flatten());
                r.map(|_| ())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::{Action, EnvOptions, Protocol, Segment, TrialKind};

    fn short(task: Task) -> EnvOptions {
        let mut o = EnvOptions::new(task);
        o.protocol = Some(Protocol {
            segments: vec![
                Segment {
                    kind: TrialKind::Unassisted,
                    trials: 3,
                },
                Segment {
                    kind: TrialKind::Coached,
                    trials: 3,
                },
                Segment {
                    kind: TrialKind::Test,
                    trials: 3,
                },
            ],
        });
        o
    }

    /// A restored env continues bit for bit: the same steps as the env it was saved from.
    #[test]
    fn a_restored_env_continues_bit_for_bit() {
        for task in [Task::BallReturn, Task::TargetHitting] {
            let mut a = AnyEnv::new(&short(task)).unwrap();
            a.reset_learner(7, 3);
            let act = Action { alpha: 0.6, c: 0.8 };
            for _ in 0..4 {
                a.step(act).unwrap();
            }
            let text = a.save_state();
            let mut b = AnyEnv::new(&short(task)).unwrap();
            b.restore_state(&text).unwrap();
            assert_eq!(b.save_state(), text);
            for _ in 0..5 {
                let (sa, sb) = (a.step(act).unwrap(), b.step(act).unwrap());
                assert_eq!(format!("{sa:?}"), format!("{sb:?}"));
            }
        }
    }

    #[test]
    fn a_state_from_another_task_preset_or_version_is_refused() {
        let mut br = AnyEnv::new(&short(Task::BallReturn)).unwrap();
        br.reset_learner(1, 0);
        br.step(Action { alpha: 0.0, c: 1.0 }).unwrap();
        let text = br.save_state();
        let mut th = AnyEnv::new(&short(Task::TargetHitting)).unwrap();
        let e = th.restore_state(&text).unwrap_err().to_string();
        assert!(e.contains("saved from a ball-return env"), "{e}");
        let mut skilled = short(Task::BallReturn);
        skilled.preset = crate::learner::Preset::Skilled;
        let e = AnyEnv::new(&skilled)
            .unwrap()
            .restore_state(&text)
            .unwrap_err()
            .to_string();
        assert!(e.contains("does not belong to this env"), "{e}");
        let e = br
            .restore_state(&text.replace("\"version\":1", "\"version\":2"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("version 2"), "{e}");
        let e = br.restore_state("{}").unwrap_err().to_string();
        assert!(e.starts_with("invalid state: not a saved env state"), "{e}");
    }

    /// Regression: a state saved before `probe_settle` existed ran the former probe, so it restores as 0:
    /// into a retention env it restores (no probe is run), into a progress env only with `probe_settle` 0.
    #[test]
    fn a_state_saved_before_probe_settle_continues_with_the_probe_it_ran() {
        use crate::session::{RewardMode, RewardOptions};
        for mode in [RewardMode::Retention, RewardMode::Progress] {
            let with = |probe_settle| {
                let mut o = short(Task::BallReturn);
                o.reward = RewardOptions {
                    mode,
                    probe_settle,
                    ..RewardOptions::default()
                };
                AnyEnv::new(&o).unwrap()
            };
            let mut old = with(0);
            old.reset_learner(1, 0);
            old.step(Action { alpha: 0.5, c: 1.0 }).unwrap();
            let text = old.save_state();
            assert!(text.contains(",\"probe_settle\":0"), "{text}");
            let before = text.replace(",\"probe_settle\":0", "");
            let restored = with(10).restore_state(&before);
            assert_eq!(restored.is_ok(), mode == RewardMode::Retention, "{mode:?}");
            if mode == RewardMode::Progress {
                let e = restored.unwrap_err().to_string();
                assert!(e.contains("reward options"), "{e}");
                let mut zero = with(0);
                zero.restore_state(&before).unwrap();
                let act = Action { alpha: 0.5, c: 1.0 };
                let (a, b) = (old.step(act).unwrap(), zero.step(act).unwrap());
                assert_eq!(format!("{a:?}"), format!("{b:?}"));
            }
        }
    }
}
