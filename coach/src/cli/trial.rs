//! `coachgym trial TASK ...`: run one simulated trial at tick fidelity and print its outcome.

use clap::{Args, Subcommand, ValueEnum};
use coachgym_env::ball_return::BallReturnConfig;
use coachgym_env::ball_return::{
    run_trial, IdealOperator, StillOperator, TrialOutcome, TrialSetup,
};
use coachgym_env::ball_return::{Miss, Outcome};
use coachgym_env::rng::{stream, Purpose};
use serde_json::{json, Value};

use super::args::{finite_f64, flagged, non_negative_f64, point, positive_f64, whole};

/// Arguments of `coachgym trial`.
#[derive(Debug, Args)]
pub struct TrialArgs {
    /// The task.
    #[command(subcommand)]
    pub task: TrialTask,
}

/// The tasks `coachgym trial` can run.
#[derive(Debug, Subcommand)]
pub enum TrialTask {
    /// One ball-return trial (PV paper): predictive-vision guidance, racket, apex.
    BallReturn(BallReturnArgs),
}

/// Who holds the stylus.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OperatorKind {
    /// The racket follows the planner's ideal trajectory exactly.
    Ideal,
    /// A hand that means to hold the stylus still at its home; only the guidance force moves it.
    Still,
}

/// Arguments of `coachgym trial ball-return`.
#[derive(Debug, Args)]
pub struct BallReturnArgs {
    /// Horizontal release position of the ball, m, within [-2, 2] (the paper's fall points are 0.45 and 0.55).
    #[arg(long = "fall-x", value_parser = finite_f64, allow_negative_numbers = true)]
    pub fall_x: f64,
    /// Apex target X,Y, m (the paper's: 0.3 or 0.7 by 1.2 or 1.6): -2 <= X <= 2, hit height 0.9 < Y <= 4.
    #[arg(long, value_parser = point, allow_hyphen_values = true)]
    pub target: [f64; 2],
    /// The operator model.
    #[arg(long, value_enum)]
    pub operator: OperatorKind,
    /// Camera noise, standard deviation per axis and frame, m (default 0.001).
    #[arg(long = "camera-noise-m", value_parser = non_negative_f64, allow_negative_numbers = true)]
    pub camera_noise_m: Option<f64>,
    /// Seed of the camera-noise stream.
    #[arg(long, default_value_t = 0, value_parser = whole::<0, { u64::MAX }>, allow_negative_numbers = true)]
    pub seed: u64,
    /// Assist ratio alpha in [0, 1] (PV Eq. 15).
    #[arg(long, value_parser = finite_f64, default_value_t = 0.5, allow_negative_numbers = true)]
    pub alpha: f64,
    /// Time-scale constant c in [0.1, 1] (virtual ball; c < 1 slows it).
    #[arg(long = "time-scale", value_parser = positive_f64, default_value_t = 1.0, allow_negative_numbers = true)]
    pub time_scale: f64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs the trial and returns its JSON report (`apex_m`, `error_m`, `max_force_n`, ...).
pub fn ball_return_report(a: &BallReturnArgs) -> crate::Result<Value> {
    let mut cfg = BallReturnConfig {
        c: a.time_scale,
        ..Default::default()
    };
    if let Some(s) = a.camera_noise_m {
        cfg.camera.noise_m = s;
    }
    let setup = TrialSetup {
        fall_x_m: a.fall_x,
        target_m: a.target,
        alpha: a.alpha,
    };
    let mut rng = stream(a.seed, 0, 0, Purpose::Camera);
    let flags = [
        ("fall_x", "--fall-x"),
        ("target_x", "--target"),
        ("target_y", "--target"),
        ("target", "--target"),
        ("alpha", "--alpha"),
        ("c", "--time-scale"),
        ("camera.noise_m", "--camera-noise-m"),
    ];
    let out: TrialOutcome = match a.operator {
        OperatorKind::Ideal => run_trial(&cfg, &setup, &mut IdealOperator, &mut rng, &mut []),
        OperatorKind::Still => run_trial(
            &cfg,
            &setup,
            &mut StillOperator::default(),
            &mut rng,
            &mut [],
        ),
    }
    .map_err(|e| flagged(e, &flags))?;
    let (outcome, miss) = match out.outcome {
        Outcome::Hit(_) => ("hit", Value::Null),
        Outcome::Miss(Miss::PassedRacket { x_offset_m }) => {
            ("miss", json!({"passed_racket_x_offset_m": x_offset_m}))
        }
        Outcome::Miss(Miss::Timeout) => ("miss", json!("timeout")),
    };
    let c = out.contact;
    Ok(json!({
        "task": "ball-return",
        "outcome": outcome,
        "miss": miss,
        "apex_m": out.apex_m(),
        "error_m": out.error_m(),
        "max_force_n": out.max_force_n,
        "max_force_norm_n": out.max_force_norm_n,
        "contact_t_s": out.contact_t_s(),
        "hit_time_error_s": c.and_then(|c| c.hit_time_error_s),
        "hit_position_error_m": c.and_then(|c| c.hit_position_error_m),
        "racket_velocity_error_m_per_s": c.and_then(|c| c.racket_velocity_error_m_per_s),
        "planned_t_2_s": out.final_plan.map(|p| p.t_2),
        "planned_hit_m": out.final_plan.map(|p| p.p_h_m),
        "planned_racket_velocity_m_per_s": out.final_plan.map(|p| p.v_r2_m_per_s),
        "ticks": out.ticks,
        "fall_x_m": a.fall_x,
        "target_m": a.target,
        "operator": match a.operator { OperatorKind::Ideal => "ideal", OperatorKind::Still => "still" },
        "alpha": a.alpha,
        "time_scale": a.time_scale,
        "camera_noise_m": cfg.camera.noise_m,
        "seed": a.seed,
    }))
}

/// Parses a whole `coachgym trial ball-return ...` command line (`argv[0]` is the program name) and returns
/// the JSON report it would print: the CLI in-process, for tests and scripts. Bad arguments are errors whose
/// message names the argument.
pub fn ball_return_report_from_argv(argv: &[&str]) -> crate::Result<Value> {
    let cli = <super::Cli as clap::Parser>::try_parse_from(argv)
        .map_err(|e| crate::Error::Argument(e.to_string()))?;
    match cli.command {
        super::Command::Trial(TrialArgs {
            task: TrialTask::BallReturn(a),
        }) => ball_return_report(&a),
        #[allow(unreachable_patterns)]
        _ => Err(crate::Error::Argument(
            "not a `trial ball-return` command line".into(),
        )),
    }
}

/// Runs `coachgym trial`.
pub fn run(args: TrialArgs) -> crate::Result<()> {
    match args.task {
        TrialTask::BallReturn(a) => {
            let v = ball_return_report(&a)?;
            if a.json {
                println!("{}", serde_json::to_string(&v)?);
            } else {
                match (v["apex_m"].as_array(), v["error_m"].as_f64()) {
                    (Some(apex), Some(e)) => println!(
                        "ball-return: hit at t = {:.4} s, apex ({:.4}, {:.4}) m, error {:.4} m, max force {:.3} N",
                        v["contact_t_s"].as_f64().unwrap_or(f64::NAN),
                        apex[0].as_f64().unwrap_or(f64::NAN),
                        apex[1].as_f64().unwrap_or(f64::NAN),
                        e,
                        v["max_force_n"].as_f64().unwrap_or(f64::NAN)
                    ),
                    _ => println!("ball-return: miss ({}), max force {:.3} N", v["miss"], v["max_force_n"].as_f64().unwrap_or(f64::NAN)),
                }
            }
            Ok(())
        }
    }
}
