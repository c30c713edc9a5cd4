//! A trial's info as named fields, each present only where the trial defines it (Python's info dicts).

use super::TrialInfo;

/// The value of one info field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InfoValue {
    /// A count or index (Python `int`).
    Int(i64),
    /// A finite number (Python `float`).
    Float(f64),
    /// A flag (Python `bool`).
    Bool(bool),
    /// A name (Python `str`).
    Str(&'static str),
    /// Two finite numbers (a float64 array of shape `(2,)`).
    Pair([f64; 2]),
}

impl TrialInfo {
    /// Every field name [`TrialInfo::fields`] can give, in its order.
    pub const FIELD_NAMES: [&'static str; 13] = [
        "trial",
        "kind",
        "alpha",
        "c",
        "hit",
        "error_m",
        "score",
        "skill",
        "skill_error",
        "timing_error_s",
        "velocity_rmse_m_per_s",
        "max_force_n",
        "ticks",
    ];

    /// The info table (key, meaning, when present), Markdown, one row per [`TrialInfo::FIELD_NAMES`] entry in
    /// its order, then one per [`RewardTerms::FIELD_NAMES`](super::RewardTerms::FIELD_NAMES) entry (the
    /// step's reward terms): the docs of Python's environments.
    pub const FIELD_DOC: &'static str = include_str!("doc/info.md");

    /// The fields the trial defines, by name, in the order of [`TrialInfo::FIELD_NAMES`]. A field whose value
    /// is undefined (a miss's `error_m`; `skill`, `skill_error` and `timing_error_s` without contact; the
    /// quantities a task does not measure, such as ball return's `velocity_rmse_m_per_s` or target hitting's
    /// `max_force_n`) is left out rather than given as NaN, so two identical runs give equal infos (NaN is
    /// not equal to itself). Every number given is finite.
    pub fn fields(&self) -> impl Iterator<Item = (&'static str, InfoValue)> {
        let finite = |v: f64| v.is_finite().then_some(InfoValue::Float(v));
        let pair = |v: [f64; 2]| {
            v.iter()
                .all(|x| x.is_finite())
                .then_some(InfoValue::Pair(v))
        };
        let values = [
            Some(InfoValue::Int(self.trial as i64)),
            Some(InfoValue::Str(self.kind.name())),
            Some(InfoValue::Float(self.alpha)),
            Some(InfoValue::Float(self.c)),
            Some(InfoValue::Bool(self.hit)),
            self.error_m.and_then(finite),
            Some(InfoValue::Float(self.score)),
            pair(self.skill),
            pair(self.skill_error),
            finite(self.timing_error_s),
            finite(self.velocity_rmse_m_per_s),
            finite(self.max_force_n),
            Some(InfoValue::Int(self.ticks as i64)),
        ];
        Self::FIELD_NAMES
            .into_iter()
            .zip(values)
            .filter_map(|(k, v)| v.map(|v| (k, v)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The documented info keys are exactly the fields, in order (a new field must be documented).
    #[test]
    fn the_info_table_documents_every_field_in_order() {
        let keys: Vec<&str> = TrialInfo::FIELD_DOC
            .lines()
            .skip(2)
            .map(|row| row.split('|').nth(1).unwrap().trim().trim_matches('`'))
            .collect();
        let names: Vec<&str> = TrialInfo::FIELD_NAMES
            .into_iter()
            .chain(crate::session::RewardTerms::FIELD_NAMES)
            .collect();
        assert_eq!(keys, names);
    }
    use crate::session::{Action, AnyEnv, Env, EnvOptions, Task};

    fn names(info: &TrialInfo) -> Vec<&'static str> {
        info.fields().map(|(k, _)| k).collect()
    }

    #[test]
    fn fields_are_present_only_where_defined_and_always_finite() {
        for task in [Task::BallReturn, Task::TargetHitting] {
            let mut env = AnyEnv::new(&EnvOptions::new(task)).unwrap();
            env.reset(2);
            let mut hits = 0;
            for _ in 0..30 {
                let info = env.step(Action::UNASSISTED).unwrap().info;
                let got = names(&info);
                for always in ["trial", "kind", "alpha", "c", "hit", "score", "ticks"] {
                    assert!(got.contains(&always), "{task:?} {always}");
                }
                assert_eq!(
                    got.contains(&"error_m"),
                    info.error_m.is_some_and(f64::is_finite)
                );
                assert_eq!(
                    got.contains(&"skill"),
                    info.skill.iter().all(|x| x.is_finite())
                );
                assert_eq!(
                    got.contains(&"velocity_rmse_m_per_s"),
                    task == Task::TargetHitting
                );
                assert_eq!(got.contains(&"max_force_n"), task == Task::BallReturn);
                hits += usize::from(info.hit);
                for (k, v) in info.fields() {
                    let finite = match v {
                        InfoValue::Float(x) => x.is_finite(),
                        InfoValue::Pair(p) => p.iter().all(|x| x.is_finite()),
                        InfoValue::Int(_) | InfoValue::Bool(_) | InfoValue::Str(_) => true,
                    };
                    assert!(finite, "{task:?} {k} = {v:?}");
                }
                assert!(got.iter().all(|k| TrialInfo::FIELD_NAMES.contains(k)));
            }
            assert!(hits > 0, "{task:?}: the run must include hits");
        }
    }

    #[test]
    fn a_miss_has_no_error_and_no_skill() {
        let info = TrialInfo {
            trial: 3,
            kind: crate::session::TrialKind::Test,
            alpha: 0.0,
            c: 1.0,
            hit: false,
            error_m: None,
            score: 0.0,
            skill: [f64::NAN; 2],
            skill_error: [f64::NAN; 2],
            timing_error_s: f64::NAN,
            velocity_rmse_m_per_s: f64::NAN,
            max_force_n: 4.5,
            ticks: 1200,
        };
        assert_eq!(
            names(&info),
            [
                "trial",
                "kind",
                "alpha",
                "c",
                "hit",
                "score",
                "max_force_n",
                "ticks"
            ]
        );
        assert_eq!(info.fields().nth(1), Some(("kind", InfoValue::Str("test"))));
    }
}
