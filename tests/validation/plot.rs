//! Line charts as PNG: plotters' bitmap backend draws into a buffer (text by `ab_glyph`, with a
//! font whose bytes come from a crate, so no system fontconfig or freetype), and `image` encodes
//! it.

use crate::atomic;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use plotters::coord::Shift;
use plotters::coord::combinators::{BindKeyPoints, LogCoord, WithKeyPoints};
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;
use std::error::Error;
use std::path::Path;

/// A font family name for plotters, registered by [`register_font`].
const FONT: &str = "sans-serif";

/// One line of a panel; NaN points break the line.
pub struct Series {
    /// Legend text.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub colour: RGBColor,
}

/// One chart of a figure.
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// X-axis description.
    pub x_label: String,
    /// Y-axis description.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Both axes logarithmic.
    pub log: bool,
    /// The x-axis extent; the data's, padded, when `None`.
    pub x_range: Option<(f64, f64)>,
    /// Where to label the x axis (log axes); 1, 2 and 5 per decade when `None`.
    pub x_ticks: Option<Vec<f64>>,
    /// Where to draw the legend in this panel, if at all.
    pub legend: Option<SeriesLabelPosition>,
}

/// A titled grid of panels, filled row by row.
pub struct Figure {
    /// Title over the whole figure.
    pub title: String,
    /// The charts.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
    /// Width and height, pixels.
    pub size: (u32, u32),
}

/// Eight colours after the Tableau 10 palette, distinct in print and for most colour-blind readers.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Gives plotters its font: Ubuntu Light from `epaint_default_fonts`.
///
/// # Errors
/// When the font bytes do not parse (they are fixed at compile time, so never in practice).
pub fn register_font() -> Result<(), Box<dyn Error>> {
    plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
        .map_err(|_| "the built-in font does not parse".into())
}

/// Draws `fig` and writes it to `path` as PNG (through a temporary file).
///
/// # Errors
/// When drawing, encoding or writing fails.
pub fn save(fig: &Figure, path: &Path) -> Result<(), Box<dyn Error>> {
    let (w, h) = fig.size;
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(&fig.title, (FONT, 30))?;
        let rows = fig.panels.len().div_ceil(fig.columns);
        for (area, panel) in root
            .split_evenly((rows, fig.columns))
            .iter()
            .zip(&fig.panels)
        {
            draw_panel(area, panel)?;
        }
        root.present()?;
    }
    let mut png = Vec::new();
    let encoder =
        PngEncoder::new_with_quality(&mut png, CompressionType::Best, FilterType::Adaptive);
    encoder.write_image(&buf, w, h, ExtendedColorType::Rgb8)?;
    atomic::write(path, &png)?;
    Ok(())
}

/// The finite data's bounds, padded: 5 % on linear axes, a factor 1.3 on log axes.
fn bounds(p: &Panel) -> (f64, f64, f64, f64) {
    let pts = || {
        p.series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    };
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts() {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if !x0.is_finite() {
        return (0.0, 1.0, 0.0, 1.0);
    }
    if p.log {
        return (x0 / 1.3, x1 * 1.3, y0 / 1.3, y1 * 1.3);
    }
    let pad = |a: f64, b: f64| {
        let d = if b > a {
            0.05 * (b - a)
        } else {
            a.abs().max(1e-300) * 0.5
        };
        (a - d, b + d)
    };
    let ((x0, x1), (y0, y1)) = ((x0, x1), pad(y0, y1));
    (x0 - 0.5, x1 + 0.5, y0, y1)
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    p: &Panel,
) -> Result<(), Box<dyn Error>> {
    let (x0, x1, y0, y1) = bounds(p);
    let (x0, x1) = p.x_range.unwrap_or((x0, x1));
    let mut b = ChartBuilder::on(area);
    b.caption(&p.title, (FONT, 22))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(86);
    if p.log {
        let (x, y) = (log_axis(x0, x1, p.x_ticks.clone()), log_axis(y0, y1, None));
        let mut chart = b.build_cartesian_2d(x, y)?;
        lines(&mut chart, p, &|v| tick(v, None), &|v| tick(v, None))
    } else {
        let mut chart = b.build_cartesian_2d(x0..x1, y0..y1)?;
        let (xs, ys) = (Some(x1 - x0), Some(y1 - y0));
        lines(&mut chart, p, &|v| tick(v, xs), &|v| tick(v, ys))
    }
}

/// A log axis with labels at `ticks` (or 1, 2 and 5 per decade) and light lines at every
/// integer multiple of a power of ten.
fn log_axis(lo: f64, hi: f64, ticks: Option<Vec<f64>>) -> WithKeyPoints<LogCoord<f64>> {
    let decades = lo.log10().floor() as i32..=hi.log10().ceil() as i32;
    let at = |ms: &[u32]| -> Vec<f64> {
        decades
            .clone()
            .flat_map(|k| ms.iter().map(move |m| f64::from(*m) * 10f64.powi(k)))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    };
    let bold = ticks.unwrap_or_else(|| at(&[1, 2, 5]));
    (lo..hi)
        .log_scale()
        .with_key_points(bold)
        .with_light_points(at(&[1, 2, 3, 4, 5, 6, 7, 8, 9]))
}

fn lines<'a, 'b: 'a, X, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'b>, Cartesian2d<X, Y>>,
    p: &Panel,
    x_tick: &dyn Fn(f64) -> String,
    y_tick: &dyn Fn(f64) -> String,
) -> Result<(), Box<dyn Error>>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .x_label_formatter(&|v| x_tick(*v))
        .y_label_formatter(&|v| y_tick(*v))
        .label_style((FONT, 17))
        .axis_desc_style((FONT, 19))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for s in &p.series {
        let style = s.colour.stroke_width(2);
        let pieces = s
            .points
            .split(|(x, y)| !(x.is_finite() && y.is_finite()))
            .filter(|c| !c.is_empty());
        for (k, piece) in pieces.enumerate() {
            let ann =
                chart.draw_series(LineSeries::new(piece.iter().copied(), style).point_size(3))?;
            if k == 0 {
                ann.label(&s.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
            }
        }
    }
    if let Some(at) = &p.legend {
        chart
            .configure_series_labels()
            .position(at.clone())
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 17))
            .draw()?;
    }
    Ok(())
}

/// A tick label. On a linear axis of extent `span`, decimals follow the tick spacing (and a
/// value within round-off of 0 is "0"); on a log axis (`None`) they follow the value. Tiny or
/// huge numbers are in scientific notation.
fn tick(v: f64, span: Option<f64>) -> String {
    let scale = span.unwrap_or(v.abs());
    if v == 0.0 || span.is_some_and(|s| v.abs() < 1e-9 * s) {
        return "0".to_owned();
    }
    if !(1e-3..1e5).contains(&scale) {
        return format!("{v:.1e}");
    }
    let unit = if span.is_some() { scale / 10.0 } else { scale };
    let decimals = (1 - unit.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}
