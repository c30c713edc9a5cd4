//! Drawing primitives on an RGB pixel buffer (plotters' bitmap backend) and the world-to-pixel map.

use coachgym_env::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::sync::Once;

/// Registers the bundled DejaVu Sans as `sans-serif` (once per process).
pub fn fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are valid TrueType fonts shipped by the crate; a failure would surface as a draw error.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// A drawing area over the frame's pixels.
pub struct Canvas<'a, 'b> {
    area: &'a DrawingArea<BitMapBackend<'b>, Shift>,
}

fn failed<E: std::fmt::Display>(e: E) -> Error {
    Error::Invalid {
        name: "render",
        reason: e.to_string(),
    }
}

/// A pixel position (x right, y down).
pub type Px = (i32, i32);

impl<'a, 'b> Canvas<'a, 'b> {
    /// The canvas over `area`.
    pub fn new(area: &'a DrawingArea<BitMapBackend<'b>, Shift>) -> Self {
        Self { area }
    }

    /// Fills the whole frame.
    pub fn clear(&self, color: RGBColor) -> Result<()> {
        self.area.fill(&color).map_err(failed)
    }

    /// Text with its top-left corner at `at`, `size` px, bold or not.
    pub fn text(&self, s: &str, at: Px, size: u32, color: RGBColor, bold: bool) -> Result<()> {
        let style = if bold {
            FontStyle::Bold
        } else {
            FontStyle::Normal
        };
        let font = ("sans-serif", size as f64)
            .into_font()
            .style(style)
            .color(&color);
        self.area
            .draw(&Text::new(s.to_owned(), at, font))
            .map_err(failed)
    }

    /// A polyline `width` px wide.
    pub fn line(&self, points: &[Px], color: RGBColor, width: u32) -> Result<()> {
        let style = ShapeStyle::from(color).stroke_width(width);
        self.area
            .draw(&PathElement::new(points.to_vec(), style))
            .map_err(failed)
    }

    /// A circle of radius `r` px, filled or outlined.
    pub fn circle(&self, at: Px, r: i32, color: RGBColor, filled: bool) -> Result<()> {
        let style = if filled {
            color.filled()
        } else {
            color.stroke_width(2)
        };
        self.area
            .draw(&Circle::new(at, r.max(1), style))
            .map_err(failed)
    }

    /// A rectangle from corner `a` to corner `b`.
    pub fn rect(&self, a: Px, b: Px, color: RGBColor, filled: bool) -> Result<()> {
        let style = if filled {
            color.filled()
        } else {
            color.stroke_width(1)
        };
        self.area
            .draw(&Rectangle::new([a, b], style))
            .map_err(failed)
    }

    /// An arrow from `from` to `to` with a head of `head` px.
    pub fn arrow(&self, from: Px, to: Px, color: RGBColor, width: u32) -> Result<()> {
        let (dx, dy) = ((to.0 - from.0) as f64, (to.1 - from.1) as f64);
        let len = dx.hypot(dy);
        if len < 1.0 {
            return Ok(());
        }
        self.line(&[from, to], color, width)?;
        let head = (len * 0.35).clamp(3.0, 8.0);
        let (ux, uy) = (dx / len, dy / len);
        let side = |s: f64| {
            (
                (to.0 as f64 - head * (ux - s * 0.5 * uy)).round() as i32,
                (to.1 as f64 - head * (uy + s * 0.5 * ux)).round() as i32,
            )
        };
        self.area
            .draw(&Polygon::new(
                vec![to, side(1.0), side(-1.0)],
                color.filled(),
            ))
            .map_err(failed)
    }
}

/// The map from a world rectangle (m, y up) onto a pixel box (y down), same scale on both axes, centred.
#[derive(Debug, Clone, Copy)]
pub struct World {
    /// Pixels per metre.
    pub scale: f64,
    x0: f64,
    y0: f64,
    px: f64,
    py: f64,
}

impl World {
    /// `x` and `y` ranges (m) fitted into the pixel box `top_left`-`bottom_right`.
    pub fn fit(x: [f64; 2], y: [f64; 2], top_left: Px, bottom_right: Px) -> Self {
        let (w, h) = (
            (bottom_right.0 - top_left.0) as f64,
            (bottom_right.1 - top_left.1) as f64,
        );
        let scale = (w / (x[1] - x[0])).min(h / (y[1] - y[0]));
        let (used_w, used_h) = (scale * (x[1] - x[0]), scale * (y[1] - y[0]));
        Self {
            scale,
            x0: x[0],
            y0: y[1],
            px: top_left.0 as f64 + (w - used_w) / 2.0,
            py: top_left.1 as f64 + (h - used_h) / 2.0,
        }
    }

    /// The pixel of world point `p` (m).
    pub fn px(&self, p: [f64; 2]) -> Px {
        (
            (self.px + (p[0] - self.x0) * self.scale).round() as i32,
            (self.py + (self.y0 - p[1]) * self.scale).round() as i32,
        )
    }

    /// A length of `m` metres in pixels.
    pub fn len(&self, m: f64) -> i32 {
        (m * self.scale).round() as i32
    }
}
