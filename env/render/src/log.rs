//! The session so far, as the progress strip shows it: each trial's kind, and the score of those done.

use coachgym_env::session::{ActionSpace, Protocol, TrialInfo, TrialKind};
use serde::{Deserialize, Serialize};

/// One trial done.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mark {
    /// Score in `[0, 1]`.
    pub score: f64,
    /// Whether the trial had an outcome.
    pub hit: bool,
}

/// The protocol's trial kinds and the marks of the trials done in this episode. Serialisable (saved envs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SessionLog {
    kinds: Vec<TrialKind>,
    space: ActionSpace,
    marks: Vec<Mark>,
}

impl SessionLog {
    /// An empty log of a session of `protocol` with actions in `space`.
    pub fn new(protocol: &Protocol, space: ActionSpace) -> Self {
        Self {
            kinds: (0..protocol.len())
                .filter_map(|i| protocol.kind(i))
                .collect(),
            space,
            marks: Vec::with_capacity(protocol.len()),
        }
    }

    /// Forgets the trials done (a new episode).
    pub fn reset(&mut self) {
        self.marks.clear();
    }

    /// Records the trial `info` describes.
    pub fn record(&mut self, info: &TrialInfo) {
        self.marks.push(Mark {
            score: info.score,
            hit: info.hit,
        });
    }

    /// The kind of every trial of the protocol.
    pub fn kinds(&self) -> &[TrialKind] {
        &self.kinds
    }

    /// The trials done.
    pub fn marks(&self) -> &[Mark] {
        &self.marks
    }

    /// The action box (for the `c` gauge).
    pub fn space(&self) -> ActionSpace {
        self.space
    }

    /// Mean score of the last `n` trials done of `kind` (`None` if there are none).
    pub fn recent_mean(&self, kind: TrialKind, n: usize) -> Option<f64> {
        let scores: Vec<f64> = self
            .marks
            .iter()
            .zip(&self.kinds)
            .rev()
            .filter(|(_, k)| **k == kind)
            .take(n)
            .map(|(m, _)| m.score)
            .collect();
        (!scores.is_empty()).then(|| scores.iter().sum::<f64>() / scores.len() as f64)
    }
}
