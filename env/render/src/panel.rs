//! The labels beside the scene (task, trial, alpha, c, error, score, force, legend) and the progress strip.

use crate::canvas::{Canvas, Px};
use crate::colour::*;
use crate::{SessionLog, LABEL_BOX, PROGRESS_BOX};
use coachgym_env::session::{Scene, Stage, TrialKind};
use coachgym_env::Result;
use plotters::style::RGBColor;

/// The colour of a trial kind in the strip and the labels.
pub(crate) fn kind_colour(kind: TrialKind) -> RGBColor {
    match kind {
        TrialKind::Unassisted => UNASSISTED,
        TrialKind::Coached => COACHED,
        TrialKind::Test => TEST,
    }
}

/// A labelled gauge: `label` above a bar filled to `share` (0-1).
fn gauge(c: &Canvas, at: Px, label: &str, share: f64, colour: RGBColor) -> Result<()> {
    c.text(label, at, 12, INK, false)?;
    let (x, y) = (at.0, at.1 + 16);
    c.rect((x, y), (x + 180, y + 6), GRID, true)?;
    let filled = (share.clamp(0.0, 1.0) * 180.0).round() as i32;
    if filled > 0 {
        c.rect((x, y), (x + filled, y + 6), colour, true)?;
    }
    Ok(())
}

/// The labels' column.
pub fn labels(c: &Canvas, scene: &Scene, log: &SessionLog) -> Result<()> {
    let ((x0, y0), (x1, y1)) = LABEL_BOX;
    c.rect((x0, y0), (x1, y1), PANEL, true)?;
    let x = x0 + 10;
    let (task, paper, tool) = match scene.stage {
        Stage::BallReturn { .. } => ("Ball return", "PV paper: predictive vision", "racket"),
        Stage::TargetHitting { .. } => (
            "Target hitting",
            "VT paper: virtual tennis",
            "racket, handle",
        ),
    };
    c.text(task, (x, y0 + 6), 16, INK, true)?;
    c.text(paper, (x, y0 + 25), 11, MUTED, false)?;
    let n = scene.trials;
    let space = log.space();
    match &scene.last {
        Some(t) => {
            let i = &t.info;
            let head = format!("trial {} / {n}: {}", i.trial + 1, i.kind.name());
            c.text(&head, (x, y0 + 44), 13, kind_colour(i.kind), true)?;
            let alpha = format!("alpha (assist ratio) = {:.2}", i.alpha);
            gauge(c, (x, y0 + 64), &alpha, i.alpha, COACHED)?;
            let share = (i.c - space.c_min) / (space.c_max - space.c_min).max(1e-12);
            let cs = format!(
                "c (time scale) = {:.2}  [{}, {}]",
                i.c, space.c_min, space.c_max
            );
            gauge(c, (x, y0 + 90), &cs, share, TEST)?;
            let error = match (scene.stage, i.error_m) {
                (Stage::BallReturn { .. }, Some(e)) => format!("apex error = {e:.3} m"),
                (Stage::BallReturn { .. }, None) => "miss: no apex".to_owned(),
                (Stage::TargetHitting { .. }, Some(e)) => {
                    format!("wall error e_p = {e:.3} m ({:.0} pts)", i.score * 10.0)
                }
                (Stage::TargetHitting { .. }, None) => "miss: no wall hit".to_owned(),
            };
            c.text(
                &error,
                (x, y0 + 118),
                12,
                if i.hit { INK } else { MISS },
                false,
            )?;
            c.text(
                &format!("score = {:.2}", i.score),
                (x, y0 + 134),
                12,
                INK,
                false,
            )?;
            let peak = match scene.stage {
                Stage::BallReturn { .. } => i.max_force_n,
                Stage::TargetHitting { .. } => t
                    .samples()
                    .iter()
                    .map(|s| s.force_n[0].abs())
                    .fold(0.0, f64::max),
            };
            let force = format!("peak guidance force = {peak:.2} N");
            c.text(&force, (x, y0 + 150), 12, FORCE, false)?;
        }
        None => {
            c.text(
                &format!("trial 0 / {n}: not started"),
                (x, y0 + 44),
                13,
                INK,
                true,
            )?;
            gauge(c, (x, y0 + 64), "alpha (assist ratio): -", 0.0, COACHED)?;
            let cs = format!("c (time scale): -  [{}, {}]", space.c_min, space.c_max);
            gauge(c, (x, y0 + 90), &cs, 0.0, TEST)?;
            c.text(
                "error, score: after a trial",
                (x, y0 + 118),
                12,
                MUTED,
                false,
            )?;
        }
    }
    let next = match &scene.next {
        Some(t) => format!("next: trial {} ({})", t.trial + 1, t.kind.name()),
        None if scene.last.is_some() => "session over".to_owned(),
        None => "call reset".to_owned(),
    };
    c.text(&next, (x, y0 + 168), 12, MUTED, false)?;
    legend(c, (x, y0 + 190), tool, scene)?;
    let _ = y1;
    Ok(())
}

fn legend(c: &Canvas, at: Px, tool: &str, scene: &Scene) -> Result<()> {
    let (x, mut y) = at;
    c.text("legend", (x, y), 11, MUTED, true)?;
    y += 16;
    let end = match scene.stage {
        Stage::BallReturn { .. } => "apex of the return",
        Stage::TargetHitting { .. } => "ball on the wall",
    };
    let rows: [(&str, RGBColor); 5] = [
        ("ball: in, then returned", BALL),
        (tool, TOOL),
        ("target", TARGET),
        ("guidance force (arrow)", FORCE),
        (end, INK),
    ];
    for (i, (label, colour)) in rows.iter().enumerate() {
        let yy = y + 16 * i as i32;
        match i {
            0 => c.circle((x + 6, yy + 6), 4, *colour, true)?,
            1 => c.line(&[(x, yy + 6), (x + 12, yy + 6)], *colour, 3)?,
            2 => c.circle((x + 6, yy + 6), 5, *colour, false)?,
            3 => c.arrow((x, yy + 6), (x + 13, yy + 6), *colour, 2)?,
            _ => c.line(&[(x + 2, yy + 2), (x + 10, yy + 10)], *colour, 2)?,
        }
        c.text(label, (x + 20, yy), 11, INK, false)?;
    }
    Ok(())
}

/// The session strip: each trial's kind, each done trial's score.
pub fn progress(c: &Canvas, scene: &Scene, log: &SessionLog) -> Result<()> {
    let ((x0, y0), (x1, y1)) = PROGRESS_BOX;
    c.rect((x0, y0), (x1, y1), PANEL, true)?;
    c.line(&[(x0, y0), (x1, y0)], GRID, 1)?;
    let kinds = log.kinds();
    let marks = log.marks();
    let n = kinds.len().max(1);
    let done = format!("session: {} / {} trials done", marks.len(), kinds.len());
    c.text(&done, (x0 + 10, y0 + 5), 12, INK, true)?;
    let recent = [TrialKind::Coached, TrialKind::Unassisted, TrialKind::Test]
        .into_iter()
        .find_map(|k| log.recent_mean(k, 10).map(|m| (k, m)));
    if let Some((k, m)) = recent {
        let s = format!("mean score, last 10 {}: {m:.2}", k.name());
        c.text(&s, (x0 + 205, y0 + 5), 11, MUTED, false)?;
    }
    let mut lx = x0 + 400;
    for k in TrialKind::ALL {
        c.rect((lx, y0 + 8), (lx + 9, y0 + 17), kind_colour(k), true)?;
        c.text(k.name(), (lx + 12, y0 + 6), 11, INK, false)?;
        lx += 22 + 13 * k.name().len() as i32 / 2;
    }
    // Score bars above a band of kinds; 1 px columns, each showing the trial under it.
    let (sx0, sx1) = (x0 + 10, x1 - 10);
    let (top, base) = (y0 + 26, y0 + 78);
    c.line(&[(sx0, top), (sx1, top)], GRID, 1)?;
    c.text("1", (x0 + 2, top - 5), 9, MUTED, false)?;
    c.text("0", (x0 + 2, base - 8), 9, MUTED, false)?;
    let width = (sx1 - sx0) as usize;
    for col in 0..width {
        let t = col * n / width;
        let x = sx0 + col as i32;
        if let Some(k) = kinds.get(t) {
            c.rect((x, base + 2), (x + 1, base + 9), kind_colour(*k), true)?;
        }
        if let Some(m) = marks.get(t) {
            let h = (m.score.clamp(0.0, 1.0) * (base - top) as f64).round() as i32;
            let colour = if m.hit { kind_colour(kinds[t]) } else { MISS };
            c.rect((x, base - h.max(1)), (x + 1, base), colour, true)?;
        }
    }
    if let Some(next) = &scene.next {
        let x = sx0 + (next.trial * width / n) as i32;
        c.line(&[(x, base + 11), (x, base + 19)], INK, 2)?;
        c.text("next", (x + 4, base + 9), 9, INK, false)?;
    }
    Ok(())
}
