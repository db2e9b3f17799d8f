//! A small figure description (panels of line series) drawn with plotters to PNG and
//! SVG, and written as long-format CSV. One palette: the same colour for the same model in
//! every figure.

use crate::atomic_file::{write_atomically, write_atomically_with};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;

/// The font every text is drawn with (DejaVu Sans, committed with its licence).
pub const FONT: &str = "sans-serif";

/// Registers the committed font with plotters (idempotent).
pub fn register_font() {
    let _ = plotters::style::register_font(FONT, FontStyle::Normal, crate::fonts::DEJAVU_SANS);
}

/// The model palette (Okabe-Ito, colour-blind safe).
pub fn model_colour(model: &str) -> RGBColor {
    match model {
        "mfm" => RGBColor(0, 114, 178),     // blue
        "sa" => RGBColor(0, 158, 115),      // green
        "nsa" => RGBColor(213, 94, 0),      // vermilion
        "nsa-c" => RGBColor(204, 121, 167), // purple
        "static" => RGBColor(90, 90, 90),
        _ => RGBColor(0, 0, 0),
    }
}

/// The printed name of a model.
pub fn model_label(model: &str) -> &'static str {
    match model {
        "mfm" => "MFM",
        "sa" => "SA",
        "nsa" => "NSA (paper)",
        "nsa-c" => "NSA-C (consistent)",
        "static" => "quasi-static",
        _ => "?",
    }
}

/// `colour` lightened towards white by `t` in [0, 1].
pub fn shade(colour: RGBColor, t: f64) -> RGBColor {
    let m = |c: u8| (f64::from(c) + (255.0 - f64::from(c)) * t).round() as u8;
    RGBColor(m(colour.0), m(colour.1), m(colour.2))
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mark {
    /// Line only.
    Line,
    /// Dashed line.
    Dashed,
    /// Line with circles.
    Circles,
    /// Line with triangles.
    Triangles,
    /// Line with squares.
    Squares,
    /// Line with crosses.
    Crosses,
    /// Crosses only (diverged cases).
    DivergedCrosses,
}

impl Mark {
    /// The n-th marked style (parameter curves).
    pub fn nth(i: usize) -> Self {
        [Self::Circles, Self::Triangles, Self::Squares, Self::Crosses][i % 4]
    }
}

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry (empty: none).
    pub label: String,
    /// Colour.
    pub colour: RGBColor,
    /// Style.
    pub mark: Mark,
    /// Width in px.
    pub width: u32,
    /// Points; NaN breaks the line.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A series.
    pub fn new(
        label: impl Into<String>,
        colour: RGBColor,
        mark: Mark,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            label: label.into(),
            colour,
            mark,
            width: 2,
            points,
        }
    }
}

/// One chart.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// x axis label.
    pub x_label: String,
    /// y axis label.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Logarithmic y axis.
    pub y_log: bool,
    /// Fixed x range.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range.
    pub y_range: Option<(f64, f64)>,
    /// Secondary x axis on top: label and factor (x2 = factor · x).
    pub secondary_x: Option<(String, f64)>,
    /// Text lines in the upper left corner.
    pub notes: Vec<String>,
    /// Vertical reference lines (x, label).
    pub vlines: Vec<(f64, String)>,
    /// Same scale on both axes (mode shapes).
    pub equal_aspect: bool,
    /// Legend position: upper right (default) or lower right.
    pub legend_low: bool,
}

/// A figure: panels on a grid.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem, e.g. `fig05_daf_displacement`.
    pub stem: String,
    /// Title across the top.
    pub title: String,
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Columns of the grid.
    pub cols: usize,
    /// Size of one panel, px.
    pub panel_size: (u32, u32),
}

fn finite_bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    (lo <= hi).then_some((lo, hi))
}

fn pad((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let d = (hi - lo).abs().max(1e-9 * hi.abs().max(1.0));
    (lo - frac * d, hi + frac * d)
}

/// The axes, labels and grid of a chart (linear or logarithmic y).
macro_rules! mesh {
    ($chart:expr, $p:expr, $font:expr) => {
        $chart
            .configure_mesh()
            .x_desc(&$p.x_label)
            .y_desc(&$p.y_label)
            .label_style($font.clone())
            .axis_desc_style($font)
            .light_line_style(RGBColor(238, 238, 238))
            .y_label_formatter(&|v| tick(*v))
            .draw()?
    };
}

type DrawResult<E> = Result<(), DrawingAreaErrorKind<E>>;

/// A chart of f64 x against `Y`.
type Chart<'a, DB, Y> =
    ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>;

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> DrawResult<DB::ErrorType> {
    let xs = p.series.iter().flat_map(|s| s.points.iter().map(|q| q.0));
    let (x0, x1) = p
        .x_range
        .or_else(|| finite_bounds(xs).map(|b| pad(b, 0.02)))
        .unwrap_or((0.0, 1.0));
    let ys = p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1));
    let positive = p.y_log;
    let (mut y0, mut y1) = p
        .y_range
        .or_else(|| {
            finite_bounds(ys.filter(|y| !positive || *y > 0.0)).map(|(a, b)| {
                if positive {
                    (a / 1.25, b * 1.25)
                } else {
                    pad((a, b), 0.06)
                }
            })
        })
        .unwrap_or((0.0, 1.0));
    if p.equal_aspect {
        // Stretch the y range so that one metre is as long on both axes.
        let (w, h) = area.dim_in_pixel();
        let (w, h) = (
            f64::from(w.saturating_sub(90)),
            f64::from(h.saturating_sub(70)),
        );
        let needed = (x1 - x0) * h / w.max(1.0);
        let mid = 0.5 * (y0 + y1);
        if needed > y1 - y0 {
            y0 = mid - 0.5 * needed;
            y1 = mid + 0.5 * needed;
        }
    }
    let title_font = (FONT, 17).into_font();
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&p.title, title_font)
        .margin(8)
        // Room for half the last x tick label ("500.0" is 32 px wide at 14 px), which
        // plotters centres on its tick at the plot's right edge.
        .margin_right(24)
        .x_label_area_size(if p.secondary_x.is_some() { 62 } else { 40 })
        .y_label_area_size(62);
    let label_font = (FONT, 14).into_font();
    if p.y_log {
        let y0 = y0.max(1e-6);
        let y1 = y1.max(y0 * 1.01);
        let keys: Vec<f64> = (-3..4)
            .flat_map(|e| [1.0, 1.5, 2.0, 3.0, 5.0, 7.0].map(|m| m * 10f64.powi(e)))
            .filter(|v| *v >= y0 && *v <= y1)
            .collect();
        let mut chart =
            builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale().with_key_points(keys))?;
        mesh!(chart, p, label_font);
        draw_series_on(&mut chart, p, (x0, x1), (y0, y1))
    } else {
        let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1)?;
        mesh!(chart, p, label_font);
        draw_series_on(&mut chart, p, (x0, x1), (y0, y1))
    }
}

/// A tick label: at most three significant digits, no trailing zeros.
fn tick(v: f64) -> String {
    let digits = (2 - v.abs().max(1e-12).log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Ticks of a nice step covering [lo, hi].
fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).abs().max(1e-12);
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(mag * 10.0);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

fn draw_series_on<'a, DB, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    p: &Panel,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> DrawResult<DB::ErrorType>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64>,
{
    let inside = |q: &(f64, f64)| q.0.is_finite() && q.1.is_finite() && (!p.y_log || q.1 > 0.0);
    for (i, (x, label)) in p.vlines.iter().enumerate() {
        let grey = RGBColor(150, 150, 150);
        chart.draw_series(DashedLineSeries::new(
            [(*x, y0), (*x, y1)],
            4,
            3,
            grey.stroke_width(1),
        ))?;
        if !label.is_empty() {
            let dy = 24 + 14 * (i as i32 % 3);
            chart.plotting_area().draw(
                &(EmptyElement::at((*x, y1))
                    + Text::new(label.clone(), (3, dy), (FONT, 12).into_font().color(&grey))),
            )?;
        }
    }
    for s in &p.series {
        let colour = s.colour;
        let style = colour.stroke_width(s.width);
        // Split at NaN so that gaps stay gaps.
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for q in &s.points {
            if inside(q) {
                if let Some(run) = runs.last_mut() {
                    run.push(*q);
                }
            } else if runs.last().is_some_and(|r| !r.is_empty()) {
                runs.push(Vec::new());
            }
        }
        for run in runs.iter().filter(|r| !r.is_empty()) {
            match s.mark {
                Mark::DivergedCrosses => {}
                Mark::Dashed => {
                    chart.draw_series(DashedLineSeries::new(run.clone(), 6, 4, style))?;
                }
                _ => {
                    chart.draw_series(LineSeries::new(run.clone(), style))?;
                }
            }
            let size = 4;
            let points = run.iter().copied();
            match s.mark {
                Mark::Circles => {
                    chart.draw_series(points.map(|q| Circle::new(q, size, colour.filled())))?;
                }
                Mark::Triangles => {
                    chart.draw_series(
                        points.map(|q| TriangleMarker::new(q, size + 1, colour.filled())),
                    )?;
                }
                Mark::Squares => {
                    chart.draw_series(points.map(|q| {
                        EmptyElement::at(q)
                            + Rectangle::new([(-size, -size), (size, size)], colour.filled())
                    }))?;
                }
                Mark::Crosses | Mark::DivergedCrosses => {
                    chart.draw_series(
                        points.map(|q| Cross::new(q, size + 2, colour.stroke_width(2))),
                    )?;
                }
                _ => {}
            }
        }
        if !s.label.is_empty() {
            legend_entry(chart, s)?;
        }
    }
    if p.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(if p.legend_low {
                SeriesLabelPosition::LowerRight
            } else {
                SeriesLabelPosition::UpperRight
            })
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font((FONT, 13).into_font())
            .draw()?;
    }
    if let Some((label, k)) = &p.secondary_x
        && k.is_finite()
        && *k > 0.0
    {
        draw_secondary_x(chart, label, *k, [x0, x1, y0, y1])?;
    }
    Ok(())
}

/// The legend entry of a series: its line, dot or cross and its label.
fn legend_entry<'a, DB: DrawingBackend + 'a, Y: Ranged<ValueType = f64>>(
    chart: &mut Chart<'a, DB, Y>,
    s: &Series,
) -> DrawResult<DB::ErrorType> {
    let (mark, colour) = (s.mark, s.colour);
    let line = match mark {
        Mark::DivergedCrosses => 0,
        Mark::Dashed => 8,
        _ => 20,
    };
    let dot = match mark {
        Mark::Line | Mark::Dashed | Mark::DivergedCrosses => 0,
        _ => 3,
    };
    let cross = if mark == Mark::DivergedCrosses { 5 } else { 0 };
    let style = colour.stroke_width(s.width);
    chart
        .draw_series(LineSeries::new(std::iter::empty::<(f64, f64)>(), style))?
        .label(s.label.clone())
        .legend(move |(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (line, 0)], colour.stroke_width(2))
                + Circle::new((10, 0), dot, colour.filled())
                + Cross::new(
                    (10, 0),
                    cross,
                    colour.stroke_width(if cross > 0 { 2 } else { 0 }),
                )
        });
    Ok(())
}

/// The secondary x axis (x2 = k · x, e.g. α) along the top edge: ticks at nice values of
/// x2, labelled `label`.
fn draw_secondary_x<'a, DB: DrawingBackend + 'a, Y: Ranged<ValueType = f64>>(
    chart: &Chart<'a, DB, Y>,
    label: &str,
    k: f64,
    [x0, x1, y0, y1]: [f64; 4],
) -> DrawResult<DB::ErrorType> {
    let area = chart.plotting_area();
    let font = (FONT, 13).into_font();
    let black = RGBColor(40, 40, 40);
    area.draw(&PathElement::new(
        vec![(x0, y1), (x1, y1)],
        black.stroke_width(1),
    ))?;
    for a in nice_ticks(x0 * k, x1 * k) {
        let x = a / k;
        area.draw(
            &(EmptyElement::at((x, y0))
                + PathElement::new(vec![(0, 0), (0, -6)], black.stroke_width(1))
                + Text::new(
                    format!("{a}"),
                    (-8, 22),
                    font.clone().color(&RGBColor(120, 60, 0)),
                )),
        )?;
    }
    area.draw(
        &(EmptyElement::at((x0, y0))
            + Text::new(
                format!("{label}:"),
                (-58, 22),
                font.color(&RGBColor(120, 60, 0)),
            )),
    )
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
) -> DrawResult<DB::ErrorType> {
    root.fill(&WHITE)?;
    let (body, notes_height) = (root.clone(), 0);
    let _ = notes_height;
    let width = f64::from(root.dim_in_pixel().0);
    let size = (width / (0.56 * fig.title.chars().count() as f64)).clamp(12.0, 22.0);
    let body = body.titled(&fig.title, (FONT, size).into_font())?;
    let rows = fig.panels.len().div_ceil(fig.cols.max(1));
    let areas = body.split_evenly((rows, fig.cols.max(1)));
    for (area, panel) in areas.iter().zip(&fig.panels) {
        draw_panel(area, panel)?;
        // Notes in the upper left corner of the plotting area.
        let (w, _) = area.dim_in_pixel();
        for (i, line) in panel.notes.iter().enumerate() {
            let _ = w;
            area.draw(&Text::new(
                line.clone(),
                (74, 38 + 16 * i as i32),
                (FONT, 13).into_font().color(&RGBColor(60, 60, 60)),
            ))?;
        }
    }
    root.present()
}

impl Figure {
    /// The figure's pixel size.
    pub fn size(&self) -> (u32, u32) {
        let cols = self.cols.max(1) as u32;
        let rows = self.panels.len().div_ceil(self.cols.max(1)) as u32;
        (self.panel_size.0 * cols, self.panel_size.1 * rows + 40)
    }

    /// Writes `<stem>.png`, `<stem>.svg` and `<stem>.csv` into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), String> {
        let size = self.size();
        let png = dir.join(format!("{}.png", self.stem));
        let svg = dir.join(format!("{}.svg", self.stem));
        // plotters writes to a path: it is handed the temporary one (atomic_file).
        write_atomically_with(&png, |tmp| {
            draw_figure(BitMapBackend::new(tmp, size).into_drawing_area(), self)
                .map_err(|e| std::io::Error::other(e.to_string()))
        })
        .map_err(|e| format!("{}: {e}", png.display()))?;
        let text = self.svg().map_err(|e| format!("{}: {e}", svg.display()))?;
        write_atomically(&svg, text).map_err(|e| format!("{}: {e}", svg.display()))?;
        let csv = dir.join(format!("{}.csv", self.stem));
        write_atomically(&csv, self.csv()).map_err(|e| format!("{}: {e}", csv.display()))
    }

    /// The figure as SVG text.
    pub fn svg(&self) -> Result<String, String> {
        let mut text = String::new();
        draw_figure(
            SVGBackend::with_string(&mut text, self.size()).into_drawing_area(),
            self,
        )
        .map_err(|e| e.to_string())?;
        Ok(text)
    }

    /// Every plotted point, one line each: panel, series, x, y (the panel's axis labels
    /// name the units); every label quoted.
    pub fn csv(&self) -> String {
        let rows = self.panels.iter().flat_map(|p| {
            p.series.iter().flat_map(move |s| {
                s.points.iter().map(move |(x, y)| {
                    [
                        p.title.clone(),
                        p.x_label.clone(),
                        p.y_label.clone(),
                        s.label.clone(),
                        x.to_string(),
                        y.to_string(),
                    ]
                })
            })
        });
        let header = "panel,x_label,y_label,series,x,y";
        crate::csv_text::text_with(header, csv::QuoteStyle::NonNumeric, rows)
    }
}
