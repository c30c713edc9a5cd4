//! `coachgym reference --theta RAD --velocity M_PER_S --tc S --tf S [--json]`: the closed-form minimum-jerk
//! reference (VT Eqs. 6-7) sampled every 1 ms from 0 to t_f inclusive.

use clap::Args;
use coachgym_env::target_hitting::MinJerkReference;
use serde_json::json;

use super::args::{f64_in, flagged, MAX_SPEED_M_PER_S, MAX_THETA_RAD};
use super::output::{emit, outln};
use coachgym_env::target_hitting::MAX_T_F_S;
use coachgym_env::Compact;

/// Sample spacing of the printed reference, s.
const DT_S: f64 = 0.001;

/// Arguments of `coachgym reference`.
#[derive(Debug, Args)]
pub struct ReferenceArgs {
    /// Desired racket angle at contact Theta*_d, rad, within [-pi, pi].
    #[arg(long, value_name = "RAD", allow_negative_numbers = true,
          value_parser = f64_in(-MAX_THETA_RAD, MAX_THETA_RAD, false))]
    pub theta: f64,
    /// Desired hand velocity at contact V*_d, m/s, within [-10, 10].
    #[arg(long, value_name = "M_PER_S", allow_negative_numbers = true,
          value_parser = f64_in(-MAX_SPEED_M_PER_S, MAX_SPEED_M_PER_S, false))]
    pub velocity: f64,
    /// Contact time t_c after hand onset, s (0 < t_c < t_f).
    #[arg(long = "tc", value_name = "S", allow_negative_numbers = true,
          value_parser = f64_in(0.0, MAX_T_F_S, true))]
    pub t_c: f64,
    /// End of the movement t_f, s (t_c < t_f <= 60: one sample a millisecond, at most 60 001).
    #[arg(long = "tf", value_name = "S", allow_negative_numbers = true,
          value_parser = f64_in(0.0, MAX_T_F_S, true))]
    pub t_f: f64,
    /// Print one JSON object {"t_s", "x_m", "v_m_per_s"} instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `coachgym reference`.
pub fn run(a: ReferenceArgs) -> crate::Result<()> {
    if a.t_c >= a.t_f {
        return Err(crate::Error::Argument(format!(
            "--tc ({}) must be less than --tf ({})",
            Compact(a.t_c),
            Compact(a.t_f)
        )));
    }
    let flags = [
        ("theta", "--theta"),
        ("velocity", "--velocity"),
        ("t_c", "--tc"),
        ("t_f", "--tf"),
    ];
    let r =
        MinJerkReference::new(a.theta, a.velocity, a.t_c, a.t_f).map_err(|e| flagged(e, &flags))?;
    let s = r.sample(DT_S)?;
    let mut text = String::new();
    if a.json {
        outln!(
            text,
            "{}",
            serde_json::to_string(
                &json!({ "t_s": s.t_s, "x_m": s.x_m, "v_m_per_s": s.v_m_per_s })
            )?
        );
    } else {
        let (k_min, v_min) = extreme(&s.v_m_per_s, |a, b| a < b);
        let (k_max, v_max) = extreme(&s.v_m_per_s, |a, b| a > b);
        outln!(
            text,
            "minimum-jerk reference through theta = {} rad, v = {} m/s at t_c = {} s, rest at 0 and t_f = {} s",
            Compact(a.theta),
            Compact(a.velocity),
            Compact(a.t_c),
            Compact(a.t_f)
        );
        outln!(text, "  {} samples every {} ms", s.t_s.len(), DT_S * 1e3);
        outln!(
            text,
            "  peak velocity {v_max:.4} m/s at {:.3} s; lowest {v_min:.4} m/s at {:.3} s",
            s.t_s[k_max],
            s.t_s[k_min]
        );
        outln!(text, "  {:>7} {:>9} {:>9}", "t_s", "x_m", "v_m_per_s");
        let step = (s.t_s.len() / 20).max(1);
        for k in (0..s.t_s.len())
            .step_by(step)
            .chain(std::iter::once(s.t_s.len() - 1))
        {
            outln!(
                text,
                "  {:>7.3} {:>9.5} {:>9.5}",
                s.t_s[k],
                s.x_m[k],
                s.v_m_per_s[k]
            );
        }
    }
    emit(&text)
}

fn extreme(v: &[f64], better: impl Fn(f64, f64) -> bool) -> (usize, f64) {
    v.iter().enumerate().fold(
        (0, v[0]),
        |m, (k, &x)| if better(x, m.1) { (k, x) } else { m },
    )
}
