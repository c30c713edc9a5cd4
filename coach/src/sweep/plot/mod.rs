//! The sweep's plots (plotters), SVG and PNG: learning curves per task, per-schedule panels past six schedules,
//! and retention per schedule as bars with intervals. PNG text uses DejaVu Sans from the `dejavu` crate
//! (Bitstream Vera licence, shipped with the crate), so no system font is needed.
//!
//! Layout rules every figure keeps (the tests in `check.rs` render them and read the layout back): text never
//! overlaps text, a legend swatch or a data area; everything is drawn opaque, so no colour is a blend of two
//! others; every colour drawn is in a legend swatch; greys mean what all schedules share or the frame.

#[cfg(test)]
mod check;
mod curves;
mod retention;

use super::metrics::ScheduleMetrics;
use super::report::Summary;
use crate::{Error, Result};
use coachgym_env::session::Task;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Plot size, pixels (the retention bars grow taller past 14 schedules).
const SIZE: (u32, u32) = (1280, 720);

/// One colour per schedule of a task, in config order: Tableau 10 with its grey replaced by indigo, since
/// grey here means what every schedule shares.
pub(crate) const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(57, 59, 121),
];

/// Text.
const INK: RGBColor = RGBColor(20, 20, 20);
/// The mean curve of trials every schedule shares.
const SHARED: RGBColor = RGBColor(80, 80, 80);
/// Their interval's outline.
const SHARED_BAND: RGBColor = RGBColor(185, 185, 185);
/// The no-assist control in the panels.
const CONTROL: RGBColor = RGBColor(140, 140, 140);
/// Background of coached trials.
const COACHED: RGBColor = RGBColor(238, 238, 238);
/// Grid lines.
const MESH: RGBColor = RGBColor(224, 224, 224);
/// Boundaries between protocol segments.
const BOUNDARY: RGBColor = RGBColor(160, 160, 160);
/// Bar-kind swatches in the retention legend.
const KEY: RGBColor = RGBColor(110, 110, 110);

/// How much of white an interval outline mixes into its schedule's colour.
const TINT: f64 = 0.55;

/// Registers the bundled DejaVu Sans as `sans-serif` for PNG text (once per process; the env's frames use the
/// same registration).
pub(crate) fn fonts() {
    coachgym_render::fonts();
}

pub(crate) fn plot_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    }
}

type Drawn<DB, T = ()> =
    std::result::Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A rectangle in canvas pixels, `[x0, y0, x1, y1]` (ends included).
pub(crate) type PixelRect = [i32; 4];

/// A legend entry as drawn: its label, the colours its swatch shows and where the swatch is. Only the layout
/// tests read it.
#[derive(Debug, Clone)]
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) struct Swatch {
    /// The entry's text.
    pub label: String,
    /// Every colour of the swatch.
    pub colours: Vec<RGBColor>,
    /// The swatch, canvas pixels.
    pub rect: PixelRect,
}

/// What a figure drew, for the layout tests.
#[derive(Debug, Clone, Default)]
pub(crate) struct Figure {
    /// Its legend entries (the schedule entries and the keys of greys and bar kinds).
    pub legend: Vec<Swatch>,
    /// The data areas (charts), canvas pixels.
    pub data: Vec<PixelRect>,
    /// The schedules drawn in colour.
    pub schedules: Vec<String>,
}

/// A legend key's mark, 30 pixels wide.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Mark {
    /// A curve: the mean as a thick line and, with a band colour, the interval's outlines above and below.
    Curve(RGBColor, Option<RGBColor>),
    /// A filled block.
    Block(RGBColor),
    /// An outlined block.
    Outline(RGBColor),
    /// An interval's whisker.
    Whisker(RGBColor),
    /// A dashed vertical line.
    Dashed(RGBColor),
    /// No mark: the text alone.
    Text,
}

/// Draws `m` at `(x, y)` in `area` (`y` its middle) and returns its swatch (none for [`Mark::Text`]).
fn mark<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    m: Mark,
    label: &str,
) -> Drawn<DB, Option<Swatch>> {
    let line = |a: (i32, i32), b: (i32, i32), c: RGBColor, w: u32| {
        area.draw(&PathElement::new(vec![a, b], c.stroke_width(w)))
    };
    let colours = match m {
        Mark::Curve(c, band) => {
            if let Some(b) = band {
                line((x, y - 6), (x + 30, y - 6), b, 2)?;
                line((x, y + 6), (x + 30, y + 6), b, 2)?;
            }
            line((x, y), (x + 30, y), c, 3)?;
            std::iter::once(c).chain(band).collect()
        }
        Mark::Block(c) => {
            area.draw(&Rectangle::new([(x, y - 7), (x + 30, y + 7)], c.filled()))?;
            vec![c]
        }
        Mark::Outline(c) => {
            area.draw(&Rectangle::new(
                [(x + 1, y - 6), (x + 29, y + 6)],
                c.stroke_width(2),
            ))?;
            vec![c]
        }
        Mark::Whisker(c) => {
            line((x, y), (x + 30, y), c, 2)?;
            line((x + 1, y - 5), (x + 1, y + 5), c, 2)?;
            line((x + 29, y - 5), (x + 29, y + 5), c, 2)?;
            vec![c]
        }
        Mark::Dashed(c) => {
            line((x + 15, y - 8), (x + 15, y - 2), c, 2)?;
            line((x + 15, y + 2), (x + 15, y + 8), c, 2)?;
            vec![c]
        }
        Mark::Text => return Ok(None),
    };
    let (bx, by) = area.get_base_pixel();
    Ok(Some(Swatch {
        label: label.to_string(),
        colours,
        rect: [bx + x, by + y - 8, bx + x + 30, by + y + 8],
    }))
}

/// Draws legend keys left to right from `(x, y)` in `area` (`y` their middle), each text after its mark and
/// shortened with an ellipsis where the area ends; returns the swatches.
fn key_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (mut x, y): (i32, i32),
    keys: &[(Mark, String)],
) -> Drawn<DB, Vec<Swatch>> {
    let w = area.dim_in_pixel().0 as i32;
    let mut out = Vec::new();
    for (m, text) in keys {
        out.extend(mark(area, (x, y), *m, text)?);
        let tx = if matches!(m, Mark::Text) { x } else { x + 38 };
        let text = fit_text(area, text, &font(16), w - tx - 12);
        if text.is_empty() {
            break;
        }
        area.draw(&Text::new(text.clone(), (tx, mid(y, 16)), font(16)))?;
        x = tx + text_w(area, &text, &font(16)) + 30;
    }
    Ok(out)
}

/// `c` mixed with white, opaque: `f = 0` is `c`, `f = 1` white.
fn tint(c: RGBColor, f: f64) -> RGBColor {
    let m = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * f).round() as u8;
    RGBColor(m(c.0), m(c.1), m(c.2))
}

fn font(size: u32) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&INK)
}

fn bold(size: u32) -> TextStyle<'static> {
    ("sans-serif", size)
        .into_font()
        .style(FontStyle::Bold)
        .color(&INK)
}

/// The top of a `size`-pixel line of text whose capitals are centred on `y`: plotters puts the baseline
/// half a size below the top, and DejaVu's capitals are 0.63 of the size tall.
fn mid(y: i32, size: u32) -> i32 {
    y - (0.19 * f64::from(size)).round() as i32
}

/// Width of `text` in pixels as plotters lays it out.
fn text_w<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, style: &TextStyle) -> i32 {
    area.estimate_text_size(text, style)
        .map_or(0, |(w, _)| w as i32)
}

/// `text` shortened with an ellipsis until it is at most `w` pixels wide.
fn fit_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
    w: i32,
) -> String {
    if text_w(area, text, style) <= w {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    (0..chars.len())
        .rev()
        .map(|n| chars[..n].iter().collect::<String>() + "…")
        .find(|s| text_w(area, s, style) <= w)
        .unwrap_or_default()
}

/// Absolute pixel rectangle of a drawing area.
fn rect_of<DB: DrawingBackend, C: CoordTranslate>(area: &DrawingArea<DB, C>) -> PixelRect {
    let (x, y) = area.get_pixel_range();
    [x.start, y.start, x.end - 1, y.end - 1]
}

/// A task's schedules as the figures show them: colour by config order within the task, rank, the control
/// and the trials every schedule shares.
pub(crate) struct TaskView<'a> {
    task: Task,
    /// Colour and metrics of each schedule, config order.
    ms: Vec<(RGBColor, &'a ScheduleMetrics)>,
    /// Rank of each (1 = best plateau retention).
    rank: Vec<usize>,
    /// Index in `ms` of the no-assist control, if the task has one.
    control: Option<usize>,
    /// Trials at which every schedule's curve is the same, bit for bit.
    shared: Vec<bool>,
    /// Interval level, percent.
    pct: f64,
}

impl<'a> TaskView<'a> {
    fn new(s: &'a Summary, task: Task) -> Self {
        let ms: Vec<(RGBColor, &ScheduleMetrics)> = s
            .metrics
            .iter()
            .filter(|m| m.task == task)
            .enumerate()
            .map(|(j, m)| (COLOURS[j % COLOURS.len()], m))
            .collect();
        let rank = ms
            .iter()
            .map(|(_, m)| {
                s.schedules
                    .iter()
                    .find(|r| r.name == m.name)
                    .map_or(usize::MAX, |r| r.rank)
            })
            .collect();
        let control_name = s
            .tests
            .iter()
            .find(|t| t.task == task)
            .and_then(|t| t.paired.first())
            .map(|w| w.control.clone());
        let control = ms
            .iter()
            .position(|(_, m)| Some(&m.name) == control_name.as_ref())
            .or_else(|| ms.iter().position(|(_, m)| m.policy == "no-assist"));
        let shared = curves::shared_trials(&ms.iter().map(|(_, m)| *m).collect::<Vec<_>>());
        Self {
            task,
            ms,
            rank,
            control,
            shared,
            pct: (100.0 * s.level).round(),
        }
    }

    /// Indices in rank order, best first.
    fn ranked(&self) -> Vec<usize> {
        let mut idx: Vec<usize> = (0..self.ms.len()).collect();
        idx.sort_by_key(|&i| (self.rank[i], i));
        idx
    }

    /// Panel pages past [`curves::PANELS_ABOVE`] schedules, else none.
    fn panel_pages(&self) -> usize {
        if self.ms.len() > curves::PANELS_ABOVE {
            self.ms.len().div_ceil(curves::PANELS_PER_PAGE)
        } else {
            0
        }
    }
}

/// Which figure of a task.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// Every schedule's learning curve on one chart.
    Curves,
    /// A page of per-schedule panels, `page` from 1.
    Panels { page: usize, pages: usize },
    /// Retention bars.
    Retention,
}

impl Kind {
    /// The figures of a task, in the order they are written.
    fn all(v: &TaskView) -> Vec<Kind> {
        let pages = v.panel_pages();
        let mut k = vec![Kind::Curves];
        k.extend((1..=pages).map(|page| Kind::Panels { page, pages }));
        k.push(Kind::Retention);
        k
    }

    /// The file name without extension.
    fn stem(self, task: Task) -> String {
        match self {
            Kind::Curves => format!("curves-{}", task.name()),
            Kind::Panels { pages: 1, .. } => format!("curves-{}-panels", task.name()),
            Kind::Panels { page, .. } => format!("curves-{}-panels-{page}", task.name()),
            Kind::Retention => format!("retention-{}", task.name()),
        }
    }

    fn size(self, v: &TaskView) -> (u32, u32) {
        match self {
            Kind::Retention => retention::size(v.ms.len()),
            _ => SIZE,
        }
    }
}

/// Draws one figure of a task.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    v: &TaskView,
    kind: Kind,
) -> Drawn<DB, Figure> {
    let f = match kind {
        Kind::Curves => curves::combined(root, v)?,
        Kind::Panels { page, pages } => curves::panels(root, v, page, pages)?,
        Kind::Retention => retention::bars(root, v)?,
    };
    root.present()?;
    Ok(f)
}

/// Writes every figure of every task into `dir` as SVG and PNG: `curves-<task>`, past six schedules
/// `curves-<task>-panels` (`-panels-1`, `-panels-2`, ... when eight panels do not hold them all) and
/// `retention-<task>`; returns the file names.
pub fn write_plots(s: &Summary, dir: &Path) -> Result<Vec<String>> {
    fonts();
    let mut files = Vec::new();
    for t in &s.tests {
        let v = TaskView::new(s, t.task);
        for kind in Kind::all(&v) {
            let name = kind.stem(t.task);
            let size = kind.size(&v);
            let svg = dir.join(format!("{name}.svg"));
            let png = dir.join(format!("{name}.png"));
            {
                let root = SVGBackend::new(&svg, size).into_drawing_area();
                draw(&root, &v, kind).map_err(|e| plot_err(&svg, e))?;
            }
            {
                let root = BitMapBackend::new(&png, size).into_drawing_area();
                draw(&root, &v, kind).map_err(|e| plot_err(&png, e))?;
            }
            files.push(format!("{name}.svg"));
            files.push(format!("{name}.png"));
        }
    }
    Ok(files)
}
