//! Python's environment arguments as Rust values: names as files spell them (`EnvOptions::from_names`).

use crate::error::Error;
use coachgym_env::session::{parse_name, ActionScale, AnyEnv, EnvOptions, Protocol, Task};
use coachgym_env::session::{RewardMode, RewardOptions};

/// The task `name` (`"ball-return"` or `"target-hitting"`).
pub fn task(name: &str) -> Result<Task, Error> {
    Ok(parse_name("task", name)?)
}

/// The options for `task` with learner `preset`, an optional protocol of `(kind, trials)` segments and an
/// optional population (a population file's path or JSON text, which replaces the preset's learners).
pub fn env_options(
    task: &str,
    preset: &str,
    segments: Option<&[(String, usize)]>,
    population: Option<&str>,
) -> Result<EnvOptions, Error> {
    let mut o = EnvOptions::from_names(task, preset, segments)?;
    if let Some(p) = population {
        o.population = Some(coachgym_coach::population::from_arg(p, o.task)?);
    }
    Ok(o)
}

/// The reward options from Python's `reward` (a mode's name), `assist_cost` and `probe_settle`, validated.
pub fn reward(mode: &str, assist_cost: f64, probe_settle: i64) -> Result<RewardOptions, Error> {
    let options = RewardOptions {
        mode: parse_name::<RewardMode>("reward", mode)?,
        assist_cost,
        probe_settle: coachgym_env::session::probe_settle(probe_settle)?,
    };
    options.validate()?;
    Ok(options)
}

/// Builds the environment `options` describe.
pub fn build(options: &EnvOptions) -> Result<AnyEnv, Error> {
    Ok(AnyEnv::new(options)?)
}

/// The protocol as `(kind, trials)` pairs.
pub fn segments(protocol: &Protocol) -> Vec<(&'static str, usize)> {
    protocol
        .segments
        .iter()
        .map(|s| (s.kind.name(), s.trials))
        .collect()
}

/// The action scale Python's `unit_actions` flag asks for.
pub fn scale(unit_actions: bool) -> ActionScale {
    if unit_actions {
        ActionScale::Unit
    } else {
        ActionScale::Native
    }
}
