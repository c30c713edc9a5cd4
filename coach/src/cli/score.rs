//! `coachgym score TASK --theta RAD --velocity M_PER_S [--time-scale C] [--json]`: the analytic outcome of one
//! task-related skill.

use clap::{Args, ValueEnum};
use coachgym_env::target_hitting::{self, Outcome, TaskConfig};
use serde_json::json;

use super::args::{f64_in, positive_f64, MAX_SPEED_M_PER_S, MAX_THETA_RAD};
use super::output::{emit, outln};
use coachgym_env::Compact;

/// Tasks that `score` knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScoreTask {
    /// Virtual tennis (VT paper): racket angle and hand velocity at contact.
    TargetHitting,
}

/// Arguments of `coachgym score`.
#[derive(Debug, Args)]
pub struct ScoreArgs {
    /// The task.
    #[arg(value_enum)]
    pub task: ScoreTask,
    /// Racket angle at contact theta*, rad, within [-pi, pi].
    #[arg(long, value_name = "RAD", allow_negative_numbers = true,
          value_parser = f64_in(-MAX_THETA_RAD, MAX_THETA_RAD, false))]
    pub theta: f64,
    /// Hand velocity at contact v*, m/s, within [-10, 10].
    #[arg(long, value_name = "M_PER_S", allow_negative_numbers = true,
          value_parser = f64_in(-MAX_SPEED_M_PER_S, MAX_SPEED_M_PER_S, false))]
    pub velocity: f64,
    /// Time-scale constant c of the ball (VT Eq. 10), 0.1..10; 1 is the published ball.
    #[arg(long = "time-scale", value_name = "C", default_value_t = 1.0, value_parser = positive_f64,
          allow_negative_numbers = true)]
    pub time_scale: f64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `coachgym score`.
pub fn run(a: ScoreArgs) -> crate::Result<()> {
    match a.task {
        ScoreTask::TargetHitting => target_hitting_score(&a),
    }
}

fn target_hitting_score(a: &ScoreArgs) -> crate::Result<()> {
    let cfg = TaskConfig::default();
    let o =
        target_hitting::score(&cfg, a.theta, a.velocity, a.time_scale).map_err(|e| match e {
            coachgym_env::Error::OutOfRange {
                name: "time_scale", ..
            } => crate::Error::Argument(format!("--time-scale: {e}")),
            e => e.into(),
        })?;
    let contact = o.contact();
    // The velocity on the 10-point curve at this angle, scaled like the ball (VT Eq. 13), if there is one.
    let c_d = target_hitting::c_d(&cfg, a.theta)
        .ok()
        .map(|v| v * a.time_scale);
    let mut text = String::new();
    if a.json {
        let obj = json!({
            "task": "target-hitting",
            "theta_rad": a.theta,
            "velocity_m_per_s": a.velocity,
            "time_scale": a.time_scale,
            "outcome": o.kind(),
            "e_p_m": o.e_p_m(),
            "points": o.points(),
            "contact_time_s": contact.map(|c| c.t_c_s),
            "ball_at_contact_m": contact.map(|c| c.ball_m),
            "ball_after_impact_m_per_s": contact.map(|c| c.ball_out_m_per_s),
            "c_d_velocity_m_per_s": c_d,
        });
        outln!(text, "{}", serde_json::to_string(&obj)?);
    } else {
        outln!(
            text,
            "target hitting: theta* = {} rad, v* = {} m/s, c = {}",
            Compact(a.theta),
            Compact(a.velocity),
            Compact(a.time_scale)
        );
        match o {
            Outcome::Hit { contact, e_p_m } => outln!(
                text,
                "  hit at t_c = {:.4} s; ball reaches the wall {:.4} m from the target centre: {} points",
                contact.t_c_s,
                e_p_m,
                o.points()
            ),
            Outcome::Ground { contact: Some(c) } => {
                outln!(text, "  hit at t_c = {:.4} s, but the ball falls to the ground before the wall: 0 points", c.t_c_s)
            }
            Outcome::Ground { contact: None } => outln!(text, "  the racket misses the ball; it falls to the ground: 0 points"),
            Outcome::NoContact => outln!(text, "  no contact: 0 points"),
        }
        if let Some(v) = c_d {
            outln!(text, "  10-point velocity at this angle (C_d): {v:.4} m/s");
        }
    }
    emit(&text)
}
