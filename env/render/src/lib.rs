//! coachgym-render: a session's frame — the task's scene, its labelled quantities and the session's progress.
//!
//! [`draw`] turns an env's [`Scene`] (from `AnyEnv::scene`, with scene recording on) and the [`SessionLog`]
//! into a `HEIGHT x WIDTH x 3` RGB frame (row-major `u8`, NumPy's `(H, W, 3)`):
//! - left, the scene in the task's world frame: ball return (PV paper) the ball's path from release to apex,
//!   the racket's path and face, the four apex targets with the trial's highlighted, the guidance force on
//!   the stylus as arrows along the racket's path; target hitting (VT paper) the court with ground, wall and
//!   target, the racket about its pivot at contact, the ball's path, and below it the 1-DOF handle on its rail
//!   with the teaching force;
//! - right, labels: task and paper, trial `k / N` and kind, `alpha` and `c` with gauges, error (m), score,
//!   peak guidance force (N), the next trial, and a legend;
//! - bottom, the session: every trial of the protocol coloured by kind, each done trial's score as a bar.
//!
//! Pure: no files, clocks or threads; text is drawn from the DejaVu fonts bundled in the `dejavu` crate.

mod ball_return;
mod canvas;
mod log;
mod panel;
mod target_hitting;

pub use canvas::fonts;
pub use log::{Mark, SessionLog};

use canvas::{Canvas, Px};
use coachgym_env::session::{Scene, Stage};
use coachgym_env::Result;
use plotters::prelude::*;

/// Frame height, px.
pub const HEIGHT: usize = 400;
/// Frame width, px.
pub const WIDTH: usize = 600;
/// Bytes in a frame (`HEIGHT * WIDTH * 3`).
pub const FRAME_BYTES: usize = HEIGHT * WIDTH * 3;

/// The scene's box, px (left part, above the progress strip).
pub(crate) const SCENE_BOX: (Px, Px) = ((0, 0), (400, 300));
/// The labels' box, px.
pub(crate) const LABEL_BOX: (Px, Px) = ((400, 0), (600, 300));
/// The progress strip's box, px.
pub(crate) const PROGRESS_BOX: (Px, Px) = ((0, 300), (600, 400));

/// Colours, shared by the scene and its legend.
pub(crate) mod colour {
    use plotters::style::RGBColor;
    /// Background.
    pub const PAPER: RGBColor = RGBColor(252, 252, 250);
    /// Panel background.
    pub const PANEL: RGBColor = RGBColor(238, 240, 244);
    /// Grid lines.
    pub const GRID: RGBColor = RGBColor(222, 222, 222);
    /// Text.
    pub const INK: RGBColor = RGBColor(30, 30, 30);
    /// Secondary text.
    pub const MUTED: RGBColor = RGBColor(110, 110, 110);
    /// The ball and its path.
    pub const BALL: RGBColor = RGBColor(235, 120, 20);
    /// The ball's path.
    pub const PATH: RGBColor = RGBColor(245, 185, 130);
    /// The racket or handle.
    pub const TOOL: RGBColor = RGBColor(40, 70, 160);
    /// The tool's earlier positions.
    pub const TOOL_FAINT: RGBColor = RGBColor(170, 185, 225);
    /// The target.
    pub const TARGET: RGBColor = RGBColor(30, 140, 60);
    /// The other targets.
    pub const TARGET_FAINT: RGBColor = RGBColor(170, 210, 180);
    /// The guidance force.
    pub const FORCE: RGBColor = RGBColor(210, 30, 60);
    /// Unassisted trials.
    pub const UNASSISTED: RGBColor = RGBColor(150, 150, 150);
    /// Coached trials.
    pub const COACHED: RGBColor = RGBColor(240, 160, 30);
    /// Test trials.
    pub const TEST: RGBColor = RGBColor(120, 60, 170);
    /// A miss.
    pub const MISS: RGBColor = RGBColor(200, 40, 40);
}

/// The frame of `scene` and `log`: `HEIGHT * WIDTH * 3` bytes, rows top to bottom, RGB. The same inputs give
/// the same bytes. An error only if a font cannot be drawn.
pub fn draw(scene: &Scene, log: &SessionLog) -> Result<Vec<u8>> {
    fonts();
    let mut pixels = vec![0u8; FRAME_BYTES];
    {
        let area = BitMapBackend::with_buffer(&mut pixels, (WIDTH as u32, HEIGHT as u32))
            .into_drawing_area();
        let canvas = Canvas::new(&area);
        canvas.clear(colour::PAPER)?;
        match scene.stage {
            Stage::BallReturn { .. } => ball_return::draw(&canvas, scene)?,
            Stage::TargetHitting { .. } => target_hitting::draw(&canvas, scene)?,
        }
        panel::labels(&canvas, scene, log)?;
        panel::progress(&canvas, scene, log)?;
        area.present().map_err(|e| coachgym_env::Error::Invalid {
            name: "render",
            reason: e.to_string(),
        })?;
    }
    Ok(pixels)
}

#[cfg(test)]
mod tests;
