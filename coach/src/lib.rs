//! coachgym-coach: deciding and deploying assistance — the `coachgym` CLI, parallel rollouts, sweeps, the papers'
//! reproductions, benchmarks, reports and plots.
//!
//! Statistics live in `coachgym-stats` (coach/stats), the rig runtime in `coachgym-rig` (coach/rig), the policy
//! types in `coachgym-baselines`, the environments in `coachgym-env`.
//!
//! Rollouts run many `(policy, learner)` sessions in parallel, with the same bits whatever the thread count:
//!
//! ```
//! use coachgym_baselines::{Constant, PolicySpec};
//! use coachgym_coach::rollout::{pool, rollouts};
//! use coachgym_env::session::{TargetHittingEnv, TargetHittingEnvConfig};
//!
//! let make = || TargetHittingEnv::new(TargetHittingEnvConfig::default());
//! let policy = PolicySpec::Constant(Constant { alpha: 1.0, c: 0.8 });
//! let one = rollouts(&pool(1)?, make, &policy, 11, 0..3)?;
//! let two = rollouts(&pool(2)?, make, &policy, 11, 0..3)?;
//! // Debug prints every float exactly (NaN marks what a task does not report, and NaN != NaN).
//! assert_eq!(format!("{one:?}"), format!("{two:?}"));
//! assert_eq!(one.iter().map(|s| s.learner).collect::<Vec<_>>(), [0, 1, 2]);
//! assert!(one.iter().all(|s| s.trials.len() == 55)); // the VT paper's group I protocol
//! assert_ne!(one[0].trials, one[1].trials); // each learner is its own person
//! # Ok::<(), coachgym_coach::Error>(())
//! ```

pub mod bench;
pub mod calibrate;
pub mod cli;
mod document;
mod error;
pub mod optimise;
pub mod population;
mod progress;
pub mod reproduce;
pub mod returns;
pub mod rollout;
pub mod sweep;
pub mod tune;

pub use error::{Error, Result};
