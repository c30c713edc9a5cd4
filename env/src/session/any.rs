//! One door to both coaching environments, chosen by task at run time (sweeps, the rig, the Python bindings).

use super::{
    Action, ActionSpace, BallReturnEnv, BallReturnEnvConfig, Env, Observation, Protocol, Step,
    TargetHittingEnv, TargetHittingEnvConfig, Task,
};
use super::{RewardOptions, Scene, Segment, TrialKind};
use crate::learner::{Preset, TaskPopulation};
use crate::{Error, Result};
use serde::de::{DeserializeOwned, IntoDeserializer};
use serde::{Deserialize, Serialize};

/// The value called `value` of a type named in files by its serde name (a task, a preset, a trial kind); an
/// unknown name is an error naming `argument` and the names expected.
pub fn parse_name<T: DeserializeOwned>(argument: &str, value: &str) -> Result<T> {
    let de: serde::de::value::StrDeserializer<'_, serde::de::value::Error> =
        value.into_deserializer();
    T::deserialize(de).map_err(|e| Error::Unknown {
        name: argument.to_owned(),
        reason: e.to_string(),
    })
}

/// The options a user can set for an environment without writing Rust: task, learner preset, protocol.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvOptions {
    /// The task.
    pub task: Task,
    /// Which population learners come from. Default novice.
    #[serde(default)]
    pub preset: Preset,
    /// The session protocol. Default: the task's paper's.
    #[serde(default)]
    pub protocol: Option<Protocol>,
    /// The learners, used instead of the preset's when given (a population file's). Default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub population: Option<TaskPopulation>,
    /// The reward's signal and assistance cost. Default: retention, no cost.
    #[serde(default)]
    pub reward: RewardOptions,
}

impl EnvOptions {
    /// The options from names as files spell them (Python's arguments): `task` (`"ball-return"`,
    /// `"target-hitting"`), `preset` (`"novice"`, `"skilled"`) and, if given, the protocol as `(kind, trials)`
    /// segments, validated. Errors name the argument: `preset: unknown variant ...`, `protocol[0].kind: ...`.
    pub fn from_names<S: AsRef<str>>(
        task: &str,
        preset: &str,
        segments: Option<&[(S, usize)]>,
    ) -> Result<Self> {
        let protocol = match segments {
            None => None,
            Some(segments) => {
                let segments = segments
                    .iter()
                    .enumerate()
                    .map(|(i, (kind, trials))| {
                        let kind =
                            parse_name::<TrialKind>(&format!("protocol[{i}].kind"), kind.as_ref())?;
                        Ok(Segment {
                            kind,
                            trials: *trials,
                        })
                    })
                    .collect::<Result<Vec<_>>>()?;
                let p = Protocol { segments };
                p.validate()?;
                Some(p)
            }
        };
        Ok(Self {
            task: parse_name("task", task)?,
            preset: parse_name("preset", preset)?,
            protocol,
            population: None,
            reward: RewardOptions::default(),
        })
    }

    /// The defaults for `task`.
    pub fn new(task: Task) -> Self {
        Self {
            task,
            preset: Preset::Novice,
            protocol: None,
            population: None,
            reward: RewardOptions::default(),
        }
    }

    /// The learners these options build: the given population, else the preset's.
    pub fn population(&self) -> TaskPopulation {
        self.population
            .unwrap_or_else(|| TaskPopulation::preset(self.task, self.preset))
    }

    /// The box of actions the environment these options build accepts (its task's default `c` range: ball
    /// return `[0.5, 1]`, target hitting `[0.5, 1.5]`), known without building it.
    pub fn action_space(&self) -> ActionSpace {
        match self.task {
            Task::BallReturn => BallReturnEnvConfig::default().space,
            Task::TargetHitting => TargetHittingEnvConfig::default().space,
        }
    }
}

/// Either environment, behind the one [`Env`] trait.
#[derive(Debug, Clone)]
pub enum AnyEnv {
    /// The PV paper's ball return.
    BallReturn(Box<BallReturnEnv>),
    /// The VT paper's target hitting.
    TargetHitting(Box<TargetHittingEnv>),
}

impl AnyEnv {
    /// Builds the environment `options` describe (validated); a population of another task is an error.
    pub fn new(options: &EnvOptions) -> Result<Self> {
        let population = options.population();
        if population.task() != options.task {
            return Err(Error::Unknown {
                name: "population".into(),
                reason: format!(
                    "it is a {} population, the task is {}",
                    population.task().name(),
                    options.task.name()
                ),
            });
        }
        match population {
            TaskPopulation::BallReturn(population) => {
                let mut c = BallReturnEnvConfig {
                    population,
                    reward: options.reward,
                    ..BallReturnEnvConfig::default()
                };
                if let Some(p) = &options.protocol {
                    c.protocol = p.clone();
                }
                Ok(AnyEnv::BallReturn(Box::new(BallReturnEnv::new(c)?)))
            }
            TaskPopulation::TargetHitting(population) => {
                let mut c = TargetHittingEnvConfig {
                    population,
                    reward: options.reward,
                    ..TargetHittingEnvConfig::default()
                };
                if let Some(p) = &options.protocol {
                    c.protocol = p.clone();
                }
                Ok(AnyEnv::TargetHitting(Box::new(TargetHittingEnv::new(c)?)))
            }
        }
    }

    /// Starts or stops recording each trial's scene (see [`Scene`]). Default off; off, the trial costs
    /// nothing more.
    pub fn record_scenes(&mut self, on: bool) {
        match self {
            AnyEnv::BallReturn(e) => e.record_scenes(on),
            AnyEnv::TargetHitting(e) => e.record_scenes(on),
        }
    }

    /// What a frame shows now: the task's stage, the next trial, the last trial's path (while recording).
    pub fn scene(&self) -> Scene {
        match self {
            AnyEnv::BallReturn(e) => e.scene(),
            AnyEnv::TargetHitting(e) => e.scene(),
        }
    }

    /// The task.
    pub fn task(&self) -> Task {
        match self {
            AnyEnv::BallReturn(_) => Task::BallReturn,
            AnyEnv::TargetHitting(_) => Task::TargetHitting,
        }
    }
}

impl Env for AnyEnv {
    fn action_space(&self) -> ActionSpace {
        match self {
            AnyEnv::BallReturn(e) => e.action_space(),
            AnyEnv::TargetHitting(e) => e.action_space(),
        }
    }

    fn protocol(&self) -> &Protocol {
        match self {
            AnyEnv::BallReturn(e) => e.protocol(),
            AnyEnv::TargetHitting(e) => e.protocol(),
        }
    }

    fn reset_learner(&mut self, seed: u64, learner: u64) -> Observation {
        match self {
            AnyEnv::BallReturn(e) => e.reset_learner(seed, learner),
            AnyEnv::TargetHitting(e) => e.reset_learner(seed, learner),
        }
    }

    fn step(&mut self, action: Action) -> Result<Step> {
        match self {
            AnyEnv::BallReturn(e) => e.step(action),
            AnyEnv::TargetHitting(e) => e.step(action),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_know_the_action_space_of_the_env_they_build() {
        for task in [Task::BallReturn, Task::TargetHitting] {
            let o = EnvOptions::new(task);
            assert_eq!(o.action_space(), AnyEnv::new(&o).unwrap().action_space());
        }
    }

    #[test]
    fn names_are_parsed_as_files_spell_them_and_errors_name_the_argument() {
        let o = EnvOptions::from_names(
            "ball-return",
            "skilled",
            Some(&[("coached", 3), ("test", 2)]),
        )
        .unwrap();
        assert_eq!((o.task, o.preset), (Task::BallReturn, Preset::Skilled));
        assert_eq!(o.protocol.unwrap().len(), 5);
        let none: Option<&[(&str, usize)]> = None;
        assert_eq!(
            EnvOptions::from_names("target-hitting", "novice", none).unwrap(),
            EnvOptions::new(Task::TargetHitting)
        );
        let e = |task: &str, preset: &str, segs: &[(&str, usize)]| {
            EnvOptions::from_names(task, preset, Some(segs))
                .unwrap_err()
                .to_string()
        };
        let ok = [("test", 1)];
        assert!(e("juggling", "novice", &ok).starts_with("task: unknown variant `juggling`"));
        assert!(e("ball-return", "expert", &ok).starts_with("preset: unknown variant `expert`"));
        let msg = e("ball-return", "novice", &[("coached", 2), ("warmup", 3)]);
        assert!(
            msg.starts_with("protocol[1].kind: unknown variant `warmup`, expected"),
            "{msg}"
        );
        assert!(e("ball-return", "novice", &[("coached", 3)]).contains("must end in test trials"));
        assert!(e("ball-return", "novice", &[("unassisted", 0), ("test", 2)]).contains("0 trials"));
        assert_eq!(
            parse_name::<TrialKind>("kind", "coached").unwrap(),
            TrialKind::Coached
        );
    }
}
