//! The VT paper's court: ground, wall and target with its point rings, the racket about its pivot, the
//! ball's path, and below, the 1-DOF handle on its rail with the teaching PID's force.

use crate::canvas::{Canvas, World};
use crate::colour::*;
use crate::SCENE_BOX;
use coachgym_env::session::{Scene, Stage};
use coachgym_env::Result;

/// The rail's range of handle positions drawn, m.
const RAIL_M: [f64; 2] = [-0.1, 0.45];
/// Arrow length per newton of teaching force on the rail, px/N, and the longest arrow, px.
const ARROW_PX_PER_N: f64 = 3.0;
const ARROW_MAX_PX: f64 = 70.0;

/// The racket's far end at angle `theta` (the angle convention of the VT task: 0 hangs straight down).
fn racket_tip(pivot: [f64; 2], len: f64, theta: f64) -> [f64; 2] {
    let phi = theta - std::f64::consts::FRAC_PI_2;
    [pivot[0] + len * phi.cos(), pivot[1] + len * phi.sin()]
}

/// Draws the scene of `scene` (its stage must be target hitting's).
pub fn draw(c: &Canvas, scene: &Scene) -> Result<()> {
    let Stage::TargetHitting {
        pivot_m,
        racket_length_m,
        target_m,
        ground_y_m,
        ball_start_m,
        ball_radius_m,
        theta_per_x,
        desired,
    } = scene.stage
    else {
        return Ok(());
    };
    let (tl, br) = SCENE_BOX;
    let (x_range, y_range) = ([1.3, 3.7], [ground_y_m - 0.05, 1.75]);
    let w = World::fit(
        x_range,
        y_range,
        (tl.0 + 8, tl.1 + 8),
        (br.0 - 8, br.1 - 62),
    );
    // Ground, wall, target rings (10/8/6/4/2 points within 0.1-0.5 m).
    c.line(
        &[
            w.px([x_range[0], ground_y_m]),
            w.px([x_range[1], ground_y_m]),
        ],
        MUTED,
        2,
    )?;
    let wall = target_m[0];
    c.line(
        &[w.px([wall, ground_y_m]), w.px([wall, y_range[1]])],
        MUTED,
        3,
    )?;
    for (i, r) in [0.5, 0.4, 0.3, 0.2, 0.1].iter().enumerate() {
        let colour = if i == 4 { TARGET } else { TARGET_FAINT };
        let a = w.px([wall - 0.02, target_m[1] - r]);
        let b = w.px([wall + 0.02, target_m[1] + r]);
        c.rect(a, b, colour, true)?;
    }
    let (px, py) = w.px([wall, target_m[1] + 0.5]);
    c.text("target", (px - 44, py - 14), 11, TARGET, true)?;
    let (px, py) = w.px([wall, ground_y_m]);
    c.text("wall", (px - 26, py - 16), 10, MUTED, false)?;
    let (px, py) = w.px([1.4, 0.04]);
    c.text("1 m", (px, py - 12), 10, MUTED, false)?;
    c.line(&[(px, py), w.px([2.4, 0.04])], MUTED, 1)?;
    c.circle(w.px(pivot_m), 3, INK, true)?;
    let ideal = racket_tip(pivot_m, racket_length_m, desired[0]);
    c.line(&[w.px(pivot_m), w.px(ideal)], TARGET_FAINT, 2)?;
    let (px, py) = w.px(ideal);
    c.text("taught angle", (px + 4, py + 10), 10, TARGET, false)?;

    // The handle's rail under the court.
    let rail_y = br.1 - 30;
    let rail = |x: f64| {
        let share = (x - RAIL_M[0]) / (RAIL_M[1] - RAIL_M[0]);
        tl.0 + 40 + (share * (br.0 - tl.0 - 80) as f64).round() as i32
    };
    c.line(
        &[(rail(RAIL_M[0]), rail_y), (rail(RAIL_M[1]), rail_y)],
        MUTED,
        2,
    )?;
    c.text("handle X_ex (m)", (tl.0 + 8, rail_y + 8), 10, MUTED, false)?;
    for x in [0.0, 0.2, 0.4] {
        c.line(&[(rail(x), rail_y - 3), (rail(x), rail_y + 3)], MUTED, 1)?;
        c.text(
            &format!("{x:.1}"),
            (rail(x) - 8, rail_y + 8),
            10,
            MUTED,
            false,
        )?;
    }
    let goal = desired[0] / theta_per_x;
    c.line(
        &[(rail(goal), rail_y - 9), (rail(goal), rail_y + 9)],
        TARGET_FAINT,
        2,
    )?;
    c.text("taught", (rail(goal) - 14, rail_y + 19), 10, TARGET, false)?;

    let Some(t) = scene.last else {
        c.line(
            &[
                w.px(pivot_m),
                w.px(racket_tip(pivot_m, racket_length_m, 0.0)),
            ],
            TOOL,
            4,
        )?;
        let (px, py) = w.px(racket_tip(pivot_m, racket_length_m, 0.0));
        c.text("racket", (px + 6, py - 6), 11, TOOL, false)?;
        c.rect(
            (rail(0.0) - 6, rail_y - 7),
            (rail(0.0) + 6, rail_y + 7),
            TOOL,
            true,
        )?;
        let (px, py) = w.px(ball_start_m);
        c.circle((px, py), w.len(ball_radius_m), BALL, true)?;
        c.text("ball", (px + 8, py - 16), 11, BALL, false)?;
        return Ok(());
    };
    let s = t.samples();
    let contact = t
        .flight_from
        .unwrap_or(s.len())
        .saturating_sub(1)
        .min(s.len() - 1);
    for (i, p) in s.iter().enumerate().take(contact + 1) {
        if i % 8 == 0 {
            let tip = racket_tip(pivot_m, racket_length_m, p.tool[1]);
            c.line(&[w.px(pivot_m), w.px(tip)], TOOL_FAINT, 1)?;
        }
    }
    let ball: Vec<_> = s.iter().map(|p| w.px(p.ball_m)).collect();
    c.line(&ball[..=contact], PATH, 2)?;
    c.line(&ball[contact..], BALL, 2)?;
    let at = s[contact];
    c.circle(w.px(at.ball_m), w.len(ball_radius_m), PATH, false)?;
    let tip = racket_tip(pivot_m, racket_length_m, at.tool[1]);
    c.line(&[w.px(pivot_m), w.px(tip)], TOOL, 4)?;
    let (px, py) = w.px(tip);
    c.text("racket", (px + 6, py - 4), 11, TOOL, false)?;
    if let Some(p) = s.last() {
        c.circle(w.px(p.ball_m), w.len(ball_radius_m), BALL, true)?;
    }
    if let Some(end) = t.end_m {
        let (px, py) = w.px(end);
        c.line(&[(px - 5, py - 5), (px + 5, py + 5)], INK, 2)?;
        c.line(&[(px - 5, py + 5), (px + 5, py - 5)], INK, 2)?;
    }
    // The handle at contact (or the trial's end), its path, and the teaching force on it.
    let hx = rail(at.tool[0]);
    let path: Vec<_> = s[..=contact]
        .iter()
        .map(|p| (rail(p.tool[0]), rail_y - 12))
        .collect();
    c.line(&path, TOOL_FAINT, 1)?;
    c.rect((hx - 6, rail_y - 7), (hx + 6, rail_y + 7), TOOL, true)?;
    let peak = s[..=contact]
        .iter()
        .max_by(|a, b| a.force_n[0].abs().total_cmp(&b.force_n[0].abs()))
        .map_or(0.0, |p| p.force_n[0]);
    let f = at.force_n[0];
    let shown = if f.abs() > 0.05 * peak.abs() { f } else { peak };
    let len = (shown * ARROW_PX_PER_N)
        .clamp(-ARROW_MAX_PX, ARROW_MAX_PX)
        .round() as i32;
    c.arrow((hx, rail_y - 16), (hx + len, rail_y - 16), FORCE, 2)?;
    if len != 0 {
        let x = if len > 0 { hx + len + 4 } else { hx + len - 40 };
        c.text(&format!("{shown:.1} N"), (x, rail_y - 22), 10, FORCE, false)?;
    }
    Ok(())
}
