//! The PV paper's scene: release points, apex targets, the ball's path, the racket's path and face, and the
//! guidance force on the stylus (PV Eq. 16) as arrows along the racket's path.

use crate::canvas::{Canvas, World};
use crate::colour::*;
use crate::SCENE_BOX;
use coachgym_env::session::{Scene, Stage};
use coachgym_env::Result;

/// Length of the trial's largest guidance-force arrow, m (the others in proportion; its label gives N).
const ARROW_M: f64 = 0.12;
/// Radius of the target discs, m.
const TARGET_R_M: f64 = 0.03;

/// Draws the scene of `scene` (its stage must be ball return's).
pub fn draw(c: &Canvas, scene: &Scene) -> Result<()> {
    let Stage::BallReturn {
        targets_m,
        release_m,
        racket_start_m,
        racket_half_width_m,
        ..
    } = scene.stage
    else {
        return Ok(());
    };
    let (tl, br) = SCENE_BOX;
    let w = World::fit(
        [0.05, 0.95],
        [0.55, 2.0],
        (tl.0 + 30, tl.1 + 8),
        (br.0 - 8, br.1 - 24),
    );
    // A 0.1 m grid with the axes labelled in metres.
    for i in 1..=9 {
        let x = i as f64 * 0.1;
        c.line(&[w.px([x, 0.55]), w.px([x, 2.0])], GRID, 1)?;
        if i % 2 == 0 {
            let (px, py) = w.px([x, 0.55]);
            c.text(&format!("{x:.1}"), (px - 8, py + 3), 10, MUTED, false)?;
        }
    }
    for i in 6..=20 {
        let y = i as f64 * 0.1;
        c.line(&[w.px([0.05, y]), w.px([0.95, y])], GRID, 1)?;
        if i % 2 == 0 {
            let (px, py) = w.px([0.05, y]);
            c.text(&format!("{y:.1}"), (px - 24, py - 6), 10, MUTED, false)?;
        }
    }
    let (ax, ay) = w.px([0.95, 0.55]);
    c.text("x (m)", (ax + 2, ay + 3), 10, MUTED, false)?;
    let (ax, ay) = w.px([0.05, 1.9]);
    c.text("y (m)", (ax - 28, ay - 6), 10, MUTED, false)?;

    let shown = scene
        .last
        .map(|t| t.target_m)
        .or(scene.next.map(|t| t.target_m));
    for t in targets_m {
        let on = shown == Some(t);
        let colour = if on { TARGET } else { TARGET_FAINT };
        c.circle(w.px(t), w.len(TARGET_R_M), colour, on)?;
    }
    if let Some(t) = shown {
        let (px, py) = w.px(t);
        c.text("target", (px + 10, py - 6), 11, TARGET, true)?;
    }
    for r in release_m {
        let (px, py) = w.px(r);
        c.line(&[(px - 5, py - 8), (px + 5, py - 8)], MUTED, 2)?;
    }
    let (px, py) = w.px(release_m[1]);
    c.text("release", (px + 10, py - 14), 10, MUTED, false)?;
    let face = |at: [f64; 2], colour, width| {
        let a = w.px([at[0] - racket_half_width_m, at[1]]);
        let b = w.px([at[0] + racket_half_width_m, at[1]]);
        c.line(&[a, b], colour, width)
    };
    let Some(t) = scene.last else {
        // Before the first trial: the racket at its start, the next ball at its release point.
        face(racket_start_m, TOOL, 4)?;
        let (px, py) = w.px(racket_start_m);
        c.text("racket", (px + 14, py - 5), 11, TOOL, false)?;
        if let Some(next) = scene.next {
            c.circle(w.px(next.release_m), 5, BALL, true)?;
            let (px, py) = w.px(next.release_m);
            c.text("ball", (px + 8, py - 5), 11, BALL, false)?;
        }
        return Ok(());
    };
    let s = t.samples();
    let contact = t.flight_from.unwrap_or(s.len()).saturating_sub(1);
    let racket: Vec<_> = s[..=contact.min(s.len().saturating_sub(1))]
        .iter()
        .map(|p| w.px(p.tool))
        .collect();
    c.line(&racket, TOOL_FAINT, 2)?;
    let norm = |p: &coachgym_env::session::SceneSample| p.force_n[0].hypot(p.force_n[1]);
    let peak = s[..=contact].iter().map(norm).fold(0.0, f64::max);
    if peak > 0.0 {
        let scale = ARROW_M / peak;
        let mut longest = None;
        for (i, p) in s.iter().enumerate().take(contact + 1) {
            if norm(p) == peak {
                longest = Some(p);
            }
            if i % 5 == 0 || norm(p) == peak {
                let to = [
                    p.tool[0] + scale * p.force_n[0],
                    p.tool[1] + scale * p.force_n[1],
                ];
                c.arrow(w.px(p.tool), w.px(to), FORCE, 2)?;
            }
        }
        if let Some(p) = longest {
            let tip = [
                p.tool[0] + scale * p.force_n[0],
                p.tool[1] + scale * p.force_n[1],
            ];
            let (px, py) = w.px(tip);
            c.text(&format!("{peak:.2} N"), (px + 4, py - 12), 10, FORCE, false)?;
        }
    }
    let ball: Vec<_> = s.iter().map(|p| w.px(p.ball_m)).collect();
    c.line(&ball[..=contact], PATH, 2)?;
    c.line(&ball[contact..], BALL, 2)?;
    if let Some(p) = s.get(contact) {
        face(p.tool, TOOL, 4)?;
        let (px, py) = w.px(p.tool);
        c.text("racket", (px + 14, py - 2), 11, TOOL, false)?;
    }
    if let Some(p) = s.last() {
        c.circle(w.px(p.ball_m), 5, BALL, true)?;
    }
    if let Some(apex) = t.end_m {
        let (px, py) = w.px(apex);
        c.line(&[(px - 5, py - 5), (px + 5, py + 5)], INK, 2)?;
        c.line(&[(px - 5, py + 5), (px + 5, py - 5)], INK, 2)?;
        c.line(&[w.px(apex), w.px(t.target_m)], INK, 1)?;
        c.text("apex", (px + 8, py + 2), 11, INK, false)?;
    }
    Ok(())
}
