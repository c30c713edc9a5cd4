//! The ball-return task (the PV paper): predictive-vision haptic guidance at 1 kHz, from camera sample to apex.
//!
//! Split by idea (private modules; their items are re-exported here): `config` (all settings), `scene` (fall
//! points, targets, trial order), `physics` (fall, contact, apex), `estimator` (PV Eqs. 2-4), `planner`
//! (PV Eqs. 5-14), `force_law` (PV Eqs. 15-16), `devices` (Touch + hand, teleoperation, robot arm), `operator`
//! (the pluggable operator), `controller` (the per-tick controller the rig runs) and `trial` (one simulated
//! trial). `docs/equations.md` maps each equation to its item.

pub(crate) mod config;
pub(crate) mod controller;
pub(crate) mod devices;
pub(crate) mod estimator;
pub(crate) mod force_law;
pub(crate) mod operator;
pub(crate) mod physics;
pub(crate) mod planner;
pub(crate) mod scene;
pub(crate) mod trial;

pub use config::{
    BallReturnConfig, CameraConfig, ContactConfig, DevicesConfig, EstimatorConfig, ForceLawConfig,
    PlannerConfig, SceneConfig, DT_S,
};
pub use controller::{Command, Controller, Measurement, TickOut, MAX_TARGET_X_M, MAX_TARGET_Y_M};
pub use devices::{HandDevice, RobotArm, Teleop};
pub use estimator::Estimator;
pub use operator::{IdealOperator, Operator, OperatorObs, StillOperator};
pub use physics::{apex, crossing, rebound, BallState};
pub use scene::condition;
pub use trial::{run_trial, Miss, Outcome, TickTrace, TrialOutcome, TrialSetup};
