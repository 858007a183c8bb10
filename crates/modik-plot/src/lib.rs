#![doc = include_str!("../README.md")]
//!
//! Logarithmic axes plot `log10` of the data on a linear axis and label the
//! ticks `1e<k>`; non-positive values are left out of a log axis.

use plotters::coord::Shift;
use plotters::prelude::*;

/// A plot that could not be drawn (plotters' message).
#[derive(Debug, thiserror::Error)]
#[error("cannot draw the plot: {0}")]
pub struct Error(String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for Error {
    fn from(error: DrawingAreaErrorKind<E>) -> Self {
        Error(error.to_string())
    }
}

/// Short for `Result<T, modik_plot::Error>`.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Where the legend sits inside the plotting area.
pub use plotters::chart::SeriesLabelPosition as LegendPosition;

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Base-10 logarithmic.
    Log,
}

/// One axis: its label (with the unit, e.g. "t (s)") and scale.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Axis description.
    pub label: String,
    /// Scale.
    pub scale: Scale,
}

impl Axis {
    /// A linear axis.
    pub fn linear(label: &str) -> Self {
        Self {
            label: label.to_owned(),
            scale: Scale::Linear,
        }
    }

    /// A logarithmic axis.
    pub fn log(label: &str) -> Self {
        Self {
            label: label.to_owned(),
            scale: Scale::Log,
        }
    }
}

/// The geometry of one series.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A polyline through the points.
    Line(Vec<(f64, f64)>),
    /// A filled circle at each point.
    Circles(Vec<(f64, f64)>),
    /// A hollow square at each point.
    Squares(Vec<(f64, f64)>),
    /// An arrow from the first point of each pair to the second.
    Arrows(Vec<((f64, f64), (f64, f64))>),
    /// A filled bar per `(x, bottom, top)`, 0.7 x-units wide (stack bars by
    /// giving a series' bottoms the tops of the one below).
    Bars(Vec<(f64, f64, f64)>),
}

/// One legend entry and its geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text; empty for no legend entry.
    pub label: String,
    /// What to draw.
    pub shape: Shape,
}

impl Series {
    /// A labelled series.
    pub fn new(label: &str, shape: Shape) -> Self {
        Self {
            label: label.to_owned(),
            shape,
        }
    }
}

/// A figure (`cargo xtask reproduce` writes it to `<artifact>/<name>.svg`).
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// A short name (the file stem of `cargo xtask reproduce`).
    pub name: String,
    /// Caption.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Series, drawn in order with colours from a fixed palette.
    pub series: Vec<Series>,
    /// Same scale on both axes (for paths in a plane).
    pub equal_aspect: bool,
    /// Legend placement (pick the corner the data leave empty).
    pub legend: LegendPosition,
}

impl Plot {
    /// The SVG file name.
    pub fn file_name(&self) -> String {
        format!("{}.svg", self.name)
    }
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 0, 0),
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 140, 70),
    RGBColor(230, 140, 0),
    RGBColor(120, 60, 160),
];

/// `plot` as SVG text.
///
/// # Errors
/// When plotters cannot draw it.
pub fn svg(plot: &Plot) -> Result<String> {
    let size = if plot.equal_aspect {
        (760, 800)
    } else {
        (900, 600)
    };
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(plot, &root)?;
        root.present()?;
    }
    Ok(xml_chars(text))
}

/// `plots` side by side, `columns` to a row, under one `title`, as SVG
/// text.
///
/// # Errors
/// When plotters cannot draw them.
pub fn svg_grid(title: &str, plots: &[Plot], columns: usize) -> Result<String> {
    let columns = columns.clamp(1, plots.len().max(1));
    let rows = plots.len().div_ceil(columns).max(1);
    let mut text = String::new();
    {
        let root =
            SVGBackend::with_string(&mut text, (620 * columns as u32, 480 * rows as u32 + 40))
                .into_drawing_area();
        root.fill(&WHITE)?;
        let body = root.titled(title, ("sans-serif", 24))?;
        for (plot, area) in plots.iter().zip(body.split_evenly((rows, columns))) {
            draw(plot, &area)?;
        }
        root.present()?;
    }
    Ok(xml_chars(text))
}

/// `svg` with every character XML 1.0 cannot hold (the control characters
/// other than tab, line feed and carriage return; U+FFFE and U+FFFF)
/// replaced by U+FFFD, the replacement character. Such characters come
/// only from the caller's text (titles, axis and legend labels, which may
/// be any module label): plotters writes text as it is, escaping only
/// markup.
fn xml_chars(svg: String) -> String {
    let forbidden = |c: char| {
        matches!(
            c,
            '\u{0}'..='\u{8}' | '\u{b}' | '\u{c}' | '\u{e}'..='\u{1f}' | '\u{fffe}' | '\u{ffff}'
        )
    };
    if svg.contains(forbidden) {
        svg.replace(forbidden, "\u{fffd}")
    } else {
        svg
    }
}

fn draw(plot: &Plot, root: &DrawingArea<SVGBackend<'_>, Shift>) -> Result<()> {
    let transformed: Vec<Shape> = plot
        .series
        .iter()
        .map(|series| transform(plot, &series.shape))
        .collect();
    let (x_range, y_range) = ranges(plot, &transformed);
    let mut chart = ChartBuilder::on(root)
        .caption(&plot.title, ("sans-serif", 22))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    let x_format = tick_formatter(plot.x.scale, x_range.1 - x_range.0);
    let y_format = tick_formatter(plot.y.scale, y_range.1 - y_range.0);
    chart
        .configure_mesh()
        .x_desc(plot.x.label.as_str())
        .y_desc(plot.y.label.as_str())
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 14))
        .draw()?;
    let arrow_head = 0.025 * (x_range.1 - x_range.0).max(y_range.1 - y_range.0);
    for (index, (series, shape)) in plot.series.iter().zip(transformed).enumerate() {
        let color = PALETTE[index % PALETTE.len()];
        let has_label = !series.label.is_empty();
        let label = series.label.as_str();
        match shape {
            Shape::Line(points) => {
                let drawn = chart.draw_series(LineSeries::new(points, color.stroke_width(2)))?;
                if has_label {
                    drawn.label(label).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
            }
            Shape::Circles(points) => {
                let drawn = chart.draw_series(
                    points
                        .into_iter()
                        .map(|point| Circle::new(point, 3, color.filled())),
                )?;
                if has_label {
                    drawn
                        .label(label)
                        .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
                }
            }
            Shape::Squares(points) => {
                let drawn = chart.draw_series(points.into_iter().map(|point| {
                    EmptyElement::at(point)
                        + Rectangle::new([(-4, -4), (4, 4)], color.stroke_width(1))
                }))?;
                if has_label {
                    drawn.label(label).legend(move |(x, y)| {
                        Rectangle::new([(x + 6, y - 4), (x + 14, y + 4)], color.stroke_width(1))
                    });
                }
            }
            Shape::Bars(bars) => {
                let drawn = chart.draw_series(bars.into_iter().map(|(x, bottom, top)| {
                    Rectangle::new([(x - 0.35, bottom), (x + 0.35, top)], color.filled())
                }))?;
                if has_label {
                    drawn.label(label).legend(move |(x, y)| {
                        Rectangle::new([(x + 4, y - 5), (x + 16, y + 5)], color.filled())
                    });
                }
            }
            Shape::Arrows(arrows) => {
                let drawn =
                    chart.draw_series(arrows.into_iter().map(|(from, to)| {
                        PathElement::new(arrow_path(from, to, arrow_head), color)
                    }))?;
                if has_label {
                    drawn.label(label).legend(move |(x, y)| {
                        PathElement::new(arrow_path((x, y), (x + 20, y), 6), color)
                    });
                }
            }
        }
    }
    if plot.series.iter().any(|series| !series.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(plot.legend.clone())
            .label_font(("sans-serif", 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    Ok(())
}

/// The polyline of an arrow: shaft, then a two-stroke head at `to` of length
/// at most `head` (and at most a third of the shaft).
fn arrow_path<T: ArrowCoord>(from: (T, T), to: (T, T), head: T) -> Vec<(T, T)> {
    let [from, to] = [from, to].map(|(x, y)| (x.to_f64(), y.to_f64()));
    arrow_path_f64(from, to, head.to_f64())
        .into_iter()
        .map(|(x, y)| (T::from_f64(x), T::from_f64(y)))
        .collect()
}

/// Data coordinates (`f64`) and pixel coordinates (`i32`, for the legend).
trait ArrowCoord: Copy {
    fn to_f64(self) -> f64;
    fn from_f64(value: f64) -> Self;
}

impl ArrowCoord for f64 {
    fn to_f64(self) -> f64 {
        self
    }
    fn from_f64(value: f64) -> Self {
        value
    }
}

impl ArrowCoord for i32 {
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn from_f64(value: f64) -> Self {
        value.round() as i32
    }
}

fn arrow_path_f64(from: (f64, f64), to: (f64, f64), head: f64) -> Vec<(f64, f64)> {
    let (dx, dy) = (to.0 - from.0, to.1 - from.1);
    let length = dx.hypot(dy);
    if length == 0.0 {
        return vec![from, to];
    }
    let size = head.min(length / 3.0);
    let (ux, uy) = (dx / length, dy / length);
    let (cos, sin) = (0.25_f64.cos(), 0.25_f64.sin());
    let one_side = (
        to.0 - size * (ux * cos - uy * sin),
        to.1 - size * (uy * cos + ux * sin),
    );
    let other_side = (
        to.0 - size * (ux * cos + uy * sin),
        to.1 - size * (uy * cos - ux * sin),
    );
    vec![from, to, one_side, to, other_side]
}

fn transform(plot: &Plot, shape: &Shape) -> Shape {
    let map = |point: (f64, f64)| -> Option<(f64, f64)> {
        let x = to_axis(point.0, plot.x.scale)?;
        let y = to_axis(point.1, plot.y.scale)?;
        Some((x, y))
    };
    let map_all = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
        points.iter().filter_map(|&p| map(p)).collect()
    };
    match shape {
        Shape::Line(points) => Shape::Line(map_all(points)),
        Shape::Circles(points) => Shape::Circles(map_all(points)),
        Shape::Squares(points) => Shape::Squares(map_all(points)),
        Shape::Arrows(arrows) => Shape::Arrows(
            arrows
                .iter()
                .filter_map(|&(from, to)| Some((map(from)?, map(to)?)))
                .collect(),
        ),
        Shape::Bars(bars) => Shape::Bars(
            bars.iter()
                .filter_map(|&(x, bottom, top)| {
                    let (x, bottom) = map((x, bottom))?;
                    Some((x, bottom, map((x, top))?.1))
                })
                .collect(),
        ),
    }
}

fn to_axis(value: f64, scale: Scale) -> Option<f64> {
    match scale {
        Scale::Linear => value.is_finite().then_some(value),
        Scale::Log => (value.is_finite() && value > 0.0).then(|| value.log10()),
    }
}

/// Tick labels; on a linear axis a value within 1e-9 of the span from 0 is
/// printed as 0 (not `-2.22e-16`).
fn tick_formatter(scale: Scale, span: f64) -> impl Fn(&f64) -> String {
    move |&value: &f64| match scale {
        Scale::Linear if value.abs() <= 1e-9 * span => "0".to_owned(),
        Scale::Linear if value != 0.0 && value.abs() < 1e-3 => format!("{value:.2e}"),
        Scale::Linear => format!("{value:.3}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_owned(),
        Scale::Log if (value - value.round()).abs() < 1e-9 => format!("1e{}", value.round()),
        Scale::Log => format!("{:.1e}", 10_f64.powf(value)),
    }
}

type Range = (f64, f64);

fn ranges(plot: &Plot, shapes: &[Shape]) -> (Range, Range) {
    let points: Vec<(f64, f64)> = shapes
        .iter()
        .flat_map(|shape| match shape {
            Shape::Line(points) | Shape::Circles(points) | Shape::Squares(points) => points.clone(),
            Shape::Arrows(arrows) => arrows.iter().flat_map(|&(from, to)| [from, to]).collect(),
            Shape::Bars(bars) => bars
                .iter()
                .flat_map(|&(x, bottom, top)| [(x - 0.5, bottom), (x + 0.5, top)])
                .collect(),
        })
        .collect();
    let x = axis_range(points.iter().map(|point| point.0), plot.x.scale);
    let y = axis_range(points.iter().map(|point| point.1), plot.y.scale);
    if plot.equal_aspect {
        let half = 0.5 * (x.1 - x.0).max(y.1 - y.0);
        let (cx, cy) = (0.5 * (x.0 + x.1), 0.5 * (y.0 + y.1));
        ((cx - half, cx + half), (cy - half, cy + half))
    } else {
        (x, y)
    }
}

fn axis_range(values: impl Iterator<Item = f64>, scale: Scale) -> Range {
    let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), v| {
        (low.min(v), high.max(v))
    });
    if low > high {
        return (0.0, 1.0);
    }
    match scale {
        Scale::Log => {
            let (low, high) = (low.floor(), high.ceil());
            if low == high {
                (low, high + 1.0)
            } else {
                (low, high)
            }
        }
        Scale::Linear => {
            let pad = if high > low {
                0.05 * (high - low)
            } else {
                0.1 * low.abs().max(1.0)
            };
            (low - pad, high + pad)
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    #[test]
    fn log_axes_drop_non_positive_values_and_span_whole_decades() {
        let plot = Plot {
            name: "test".to_owned(),
            title: "test".to_owned(),
            x: Axis::log("dt (s)"),
            y: Axis::log("error (m)"),
            series: vec![Series::new(
                "",
                Shape::Line(vec![(0.0, 1.0), (1e-3, 2e-3), (0.3, 0.16), (0.1, -1.0)]),
            )],
            equal_aspect: false,
            legend: LegendPosition::UpperRight,
        };
        assert_eq!(tick_formatter(Scale::Linear, 2.0)(&-2.2e-16), "0");
        let shapes: Vec<Shape> = plot
            .series
            .iter()
            .map(|s| transform(&plot, &s.shape))
            .collect();
        let Shape::Line(points) = &shapes[0] else {
            panic!("line stays a line")
        };
        assert_eq!(points.len(), 2);
        let ((x_low, x_high), (y_low, y_high)) = ranges(&plot, &shapes);
        assert_eq!((x_low, x_high, y_low, y_high), (-3.0, 0.0, -3.0, 0.0));
        assert_eq!(tick_formatter(Scale::Log, 3.0)(&-3.0), "1e-3");
    }

    #[test]
    fn rendering_writes_an_svg_with_axis_labels_and_legend() {
        let plot = Plot {
            name: "render".to_owned(),
            title: "a test figure".to_owned(),
            x: Axis::linear("x (m)"),
            y: Axis::linear("y (m)"),
            series: vec![
                Series::new("path", Shape::Line(vec![(0.0, 0.0), (1.0, 1.0)])),
                Series::new("points", Shape::Squares(vec![(0.0, 0.0), (1.0, 1.0)])),
                Series::new("centres", Shape::Circles(vec![(0.5, 0.2)])),
                Series::new("vectors", Shape::Arrows(vec![((0.0, 0.0), (0.5, 0.2))])),
            ],
            equal_aspect: true,
            legend: LegendPosition::LowerLeft,
        };
        let text = svg(&plot).unwrap();
        for needle in [
            "<svg",
            "a test figure",
            "x (m)",
            "y (m)",
            "path",
            "centres",
            "vectors",
        ] {
            assert!(text.contains(needle), "svg lacks {needle}");
        }
    }

    #[test]
    fn a_grid_draws_every_panel_and_stacked_bars() {
        let panel = |title: &str, shape| Plot {
            name: String::new(),
            title: title.to_owned(),
            x: Axis::linear("rank"),
            y: Axis::linear("cost"),
            series: vec![Series::new(&format!("{title} series"), shape)],
            equal_aspect: false,
            legend: LegendPosition::UpperLeft,
        };
        let text = svg_grid(
            "two panels",
            &[
                panel("bars", Shape::Bars(vec![(1.0, 0.0, 2.0), (2.0, 0.0, 3.0)])),
                panel("line", Shape::Line(vec![(0.0, 0.0), (1.0, 1.0)])),
            ],
            2,
        )
        .unwrap();
        for needle in [
            "two panels",
            "bars series",
            "line series",
            "<rect",
            "<polyline",
        ] {
            assert!(text.contains(needle), "svg lacks {needle}");
        }
    }

    #[test]
    fn text_xml_cannot_hold_is_replaced_and_markup_is_escaped() {
        // ESC and NUL in a label went into the SVG as they were, which no
        // XML 1.0 reader accepts.
        let plot = Plot {
            name: "labels".to_owned(),
            title: "a\u{1b}b".to_owned(),
            x: Axis::linear("x\u{0}"),
            y: Axis::linear("y\u{ffff}"),
            series: vec![Series::new(
                "<&>\u{7}",
                Shape::Line(vec![(0.0, 0.0), (1.0, 1.0)]),
            )],
            equal_aspect: false,
            legend: LegendPosition::UpperLeft,
        };
        for text in [
            svg(&plot).unwrap(),
            svg_grid("t\u{1f}", &[plot], 1).unwrap(),
        ] {
            let held = |c: char| {
                matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{d7ff}' | '\u{e000}'..='\u{fffd}')
                    || c >= '\u{10000}'
            };
            assert!(text.chars().all(held), "{text}");
            assert!(text.contains("&lt;&amp;&gt;\u{fffd}"), "{text}");
        }
    }

    #[test]
    fn an_arrow_ends_at_its_tip_with_a_head_on_both_sides() {
        let path = arrow_path((0.0, 0.0), (1.0, 0.0), 0.1);
        assert_eq!(path[1], (1.0, 0.0));
        assert!(path[2].0 < 1.0 && path[4].0 < 1.0);
        assert!(
            path[2].1 * path[4].1 < 0.0,
            "head strokes on opposite sides: {path:?}"
        );
    }
}
