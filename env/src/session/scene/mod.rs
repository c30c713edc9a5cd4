//! What a renderer draws of a session: the task's stage, the next trial's condition, the last trial's path.
//!
//! Recording is off by default and costs nothing then. Turned on ([`super::AnyEnv::record_scenes`]), the env
//! keeps a scratch buffer allocated once, when recording starts (ball return: the trial's per-tick trace, which
//! the trial loop already knows how to fill; target hitting: the handle velocity it records anyway), and after
//! each trial reduces it to a fixed-size [`TrialScene`] of [`SCENE_SAMPLES`] samples. Nothing is allocated in
//! the tick or per trial.

mod ball_return;
mod target_hitting;

pub(super) use ball_return::BallReturnRecorder;
pub(super) use target_hitting::TargetHittingRecorder;

use super::{TrialInfo, TrialKind};

/// Samples in a [`TrialScene`]: the trial before contact decimated to at most `SCENE_SAMPLES - FLIGHT_SAMPLES`,
/// then the return flight.
pub const SCENE_SAMPLES: usize = 96;
/// Samples of the return flight after contact (closed form).
pub const FLIGHT_SAMPLES: usize = 24;

/// One instant of a trial.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SceneSample {
    /// Time, s: ball return since the ball's release, target hitting since hand onset (real time).
    pub t_s: f64,
    /// Ball centre, m.
    pub ball_m: [f64; 2],
    /// The tool: ball return, the racket position (m, where the ball's centre is at contact); target hitting,
    /// the handle along its rail `X_ex` (m) and the racket angle `theta` (rad).
    pub tool: [f64; 2],
    /// Guidance force, N: ball return, on the stylus (PV Eq. 16, x and y); target hitting, the teaching PID's
    /// force along the rail (the second entry 0).
    pub force_n: [f64; 2],
}

/// The path of one trial, reduced to [`SCENE_SAMPLES`] samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialScene {
    /// What the trial measured (index, kind, the action applied, error, score...).
    pub info: TrialInfo,
    /// The target, m: ball return, the apex target; target hitting, the target centre on the wall.
    pub target_m: [f64; 2],
    /// The samples; the first `len` are meaningful.
    pub samples: [SceneSample; SCENE_SAMPLES],
    /// How many samples were recorded.
    pub len: usize,
    /// Index of the first sample of the return flight (after contact), `None` if the ball was not returned.
    pub flight_from: Option<usize>,
    /// Where the returned ball ended, m: ball return, its apex; target hitting, its point on the wall. `None`
    /// for a miss.
    pub end_m: Option<[f64; 2]>,
}

impl TrialScene {
    /// An empty path for trial `info`.
    pub fn new(info: TrialInfo, target_m: [f64; 2]) -> Self {
        Self {
            info,
            target_m,
            samples: [SceneSample::default(); SCENE_SAMPLES],
            len: 0,
            flight_from: None,
            end_m: None,
        }
    }

    /// The recorded samples.
    pub fn samples(&self) -> &[SceneSample] {
        &self.samples[..self.len]
    }

    /// Appends a sample; ignored once full.
    pub fn push(&mut self, s: SceneSample) {
        if let Some(slot) = self.samples.get_mut(self.len) {
            *slot = s;
            self.len += 1;
        }
    }
}

/// Every `stride`-th of `ticks` ticks fits in `budget` samples, with the last tick added.
pub(super) fn stride(ticks: usize, budget: usize) -> usize {
    ticks.div_ceil(budget.saturating_sub(1).max(1)).max(1)
}

/// The fixed geometry of a task, in the task's world frame (x to the right, y up, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stage {
    /// The PV paper's scene (Fig. 2b).
    BallReturn {
        /// The four apex targets, counter-clockwise from the lower near one, m.
        targets_m: [[f64; 2]; 4],
        /// The two release points, m.
        release_m: [[f64; 2]; 2],
        /// Where the racket starts, m.
        racket_start_m: [f64; 2],
        /// Half-width of the racket face, m.
        racket_half_width_m: f64,
        /// Peak guidance force per axis, N (PV Eq. 16).
        force_peak_n: f64,
    },
    /// The VT paper's virtual tennis court (section 2.4).
    TargetHitting {
        /// Racket pivot S, m.
        pivot_m: [f64; 2],
        /// Racket length, m.
        racket_length_m: f64,
        /// Target centre O on the wall (the wall is the line `x = target_m[0]`), m.
        target_m: [f64; 2],
        /// Height of the ground, m.
        ground_y_m: f64,
        /// Where the ball is thrown from, m.
        ball_start_m: [f64; 2],
        /// Ball radius, m.
        ball_radius_m: f64,
        /// Racket angle per handle displacement, rad/m (`5 pi / 4`).
        theta_per_x: f64,
        /// The skill taught: racket angle (rad) and hand velocity (m/s) at contact.
        desired: [f64; 2],
    },
}

/// The trial the session runs next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NextTrial {
    /// Its index, from 0.
    pub trial: usize,
    /// Its kind.
    pub kind: TrialKind,
    /// Its target, m.
    pub target_m: [f64; 2],
    /// Where its ball starts, m.
    pub release_m: [f64; 2],
}

/// Everything a frame shows of the env now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scene {
    /// The task's geometry.
    pub stage: Stage,
    /// Trials in the protocol.
    pub trials: usize,
    /// The next trial, `None` before reset and after the last trial.
    pub next: Option<NextTrial>,
    /// The last trial's path, `None` before the first trial of the episode, or while not recording.
    pub last: Option<TrialScene>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stride_fits_the_budget() {
        for ticks in [1, 2, 71, 72, 73, 700, 7111] {
            let s = stride(ticks, 72);
            assert!(ticks.div_ceil(s) < 72, "{ticks} {s}");
        }
    }
}
