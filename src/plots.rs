//! The program's SVG plots (plotters), in one place: line charts on linear or logarithmic axes
//! ([`chart`], [`line_plot`]) and stacks of panels sharing an x axis ([`panel_plot`]). The
//! reports (the performance profiles of `bench`, the planner's trajectories, the closed loop's
//! time series, the sequences' iterations, the scaling study's log–log timings) all draw here,
//! so they share one look: fitted axes, a palette, a legend.

use std::path::Path;

use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Colours, for [`Series::color`].
pub use plotters::style::RGBColor;

/// The scale of an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Logarithmic: only positive values are drawn.
    Log,
}

/// How a curve's points are marked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Markers {
    /// A line only.
    None,
    /// A line and a filled circle at each point.
    Filled,
    /// A line and a hollow circle at each point.
    Hollow,
}

/// One named curve and how it is drawn.
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Its colour; the palette's next one when `None`.
    pub color: Option<RGBColor>,
    /// Line width; the chart's default when `None`.
    pub width: Option<u32>,
    /// Point markers.
    pub markers: Markers,
}

impl Series {
    /// A curve from a name and points, drawn in the palette's colour as a line.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            color: None,
            width: None,
            markers: Markers::None,
        }
    }

    /// The curve in the given colour.
    pub fn color(mut self, color: RGBColor) -> Self {
        self.color = Some(color);
        self
    }

    /// The curve with the given line width.
    pub fn width(mut self, width: u32) -> Self {
        self.width = Some(width);
        self
    }

    /// The curve with markers at its points.
    pub fn markers(mut self, markers: Markers) -> Self {
        self.markers = markers;
        self
    }
}

/// Where a chart's legend goes.
pub type Legend = SeriesLabelPosition;

/// A chart's frame: its title, axes and size.
pub struct Chart<'a> {
    /// The caption (none in a panel).
    pub title: Option<&'a str>,
    /// The x axis's label.
    pub x_label: &'a str,
    /// The y axis's label.
    pub y_label: &'a str,
    /// The x axis's scale.
    pub x_scale: Scale,
    /// The y axis's scale.
    pub y_scale: Scale,
    /// The x range; fitted to the drawn points when `None`.
    pub x_range: Option<(f64, f64)>,
    /// The y range; fitted to the drawn points when `None`.
    pub y_range: Option<(f64, f64)>,
    /// The legend's place.
    pub legend: Legend,
    /// The default line width.
    pub line_width: u32,
    /// The SVG's size in pixels (a panel's size is its area's).
    pub size: (u32, u32),
}

impl<'a> Chart<'a> {
    /// A linear chart of the given labels, 760 × 420, its legend upper right.
    pub fn new(title: &'a str, x_label: &'a str, y_label: &'a str) -> Self {
        Self {
            title: Some(title),
            x_label,
            y_label,
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            x_range: None,
            y_range: None,
            legend: Legend::UpperRight,
            line_width: 2,
            size: (760, 420),
        }
    }
}

/// Whether a value can be drawn on an axis of the scale.
fn drawable(scale: Scale, v: f64) -> bool {
    v.is_finite() && (scale == Scale::Linear || v > 0.0)
}

/// The range of the drawable values, padded: by 5 % of the span on a linear axis, by a factor
/// on a logarithmic one.
fn fitted(scale: Scale, values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|&v| drawable(scale, v)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    match scale {
        Scale::Linear if lo.is_finite() => {
            let pad = ((hi - lo) * 0.05).max(1e-9);
            (lo - pad, hi + pad)
        }
        Scale::Linear => (0.0, 1.0),
        Scale::Log if lo.is_finite() => {
            let (lo, hi) = if hi > lo {
                (lo, hi)
            } else {
                (lo / 2.0, hi * 2.0)
            };
            (lo / 1.25, hi * 1.25)
        }
        Scale::Log => (1.0, 10.0),
    }
}

/// Draws `series` into `area` on the chart's axes.
fn draw_on<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    series: &[Series],
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = chart.x_range.unwrap_or_else(|| {
        fitted(
            chart.x_scale,
            series.iter().flat_map(|s| s.points.iter().map(|p| p.0)),
        )
    });
    let (y0, y1) = chart.y_range.unwrap_or_else(|| {
        fitted(
            chart.y_scale,
            series.iter().flat_map(|s| s.points.iter().map(|p| p.1)),
        )
    });
    match (chart.x_scale, chart.y_scale) {
        (Scale::Linear, Scale::Linear) => draw_axes(area, chart, x0..x1, y0..y1, series),
        (Scale::Log, Scale::Linear) => draw_axes(area, chart, (x0..x1).log_scale(), y0..y1, series),
        (Scale::Linear, Scale::Log) => draw_axes(area, chart, x0..x1, (y0..y1).log_scale(), series),
        (Scale::Log, Scale::Log) => draw_axes(
            area,
            chart,
            (x0..x1).log_scale(),
            (y0..y1).log_scale(),
            series,
        ),
    }
}

fn draw_axes<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    x: X,
    y: Y,
    series: &[Series],
) -> Result<(), Box<dyn std::error::Error>>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut builder = ChartBuilder::on(area);
    if let Some(c) = chart.title {
        builder.caption(c, ("sans-serif", 18));
    }
    let mut ctx = builder
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)?;
    ctx.configure_mesh()
        .x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .draw()?;
    let shown = |p: &&(f64, f64)| drawable(chart.x_scale, p.0) && drawable(chart.y_scale, p.1);
    for (k, s) in series.iter().enumerate() {
        let color = s.color.unwrap_or_else(|| {
            let (r, g, b) = Palette99::pick(k).rgb();
            RGBColor(r, g, b)
        });
        let style = color.stroke_width(s.width.unwrap_or(chart.line_width));
        let points: Vec<(f64, f64)> = s.points.iter().filter(shown).copied().collect();
        ctx.draw_series(LineSeries::new(points.iter().copied(), style))?
            .label(s.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        match s.markers {
            Markers::None => {}
            Markers::Filled => {
                ctx.draw_series(points.iter().map(|p| Circle::new(*p, 3, color.filled())))?;
            }
            Markers::Hollow => {
                ctx.draw_series(
                    points
                        .iter()
                        .map(|p| Circle::new(*p, 3, color.stroke_width(1))),
                )?;
            }
        }
    }
    ctx.configure_series_labels()
        .position(chart.legend.clone())
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Writes an SVG of `series` in the frame `chart`.
pub fn chart(path: &Path, chart: &Chart, series: &[Series]) -> Result<(), String> {
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, chart.size).into_drawing_area();
        root.fill(&WHITE)?;
        draw_on(&root, chart, series)?;
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("cannot draw '{}': {e}", path.display()))
}

/// Writes an SVG with the given curves on linear axes.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    chart(path, &Chart::new(title, x_label, y_label), series)
}

/// One panel of [`panel_plot`]: its y-axis label and its curves.
pub type Panel<'a> = (&'a str, Vec<Series>);

/// Writes an SVG of panels stacked vertically under one title, sharing the x label (linear
/// axes).
pub fn panel_plot(path: &Path, title: &str, x_label: &str, panels: &[Panel]) -> Result<(), String> {
    panel_plot_scaled(path, title, x_label, panels, Scale::Linear)
}

/// [`panel_plot`] with the panels' y axes on the scale `y_scale` (the x axis linear).
pub fn panel_plot_scaled(
    path: &Path,
    title: &str,
    x_label: &str,
    panels: &[Panel],
    y_scale: Scale,
) -> Result<(), String> {
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let height = 220 * panels.len() as u32 + 40;
        let root = SVGBackend::new(path, (900, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, body) = root.split_vertically(36);
        top.titled(title, ("sans-serif", 14))?;
        for (area, (y_label, series)) in body.split_evenly((panels.len(), 1)).iter().zip(panels) {
            let frame = Chart {
                title: None,
                line_width: 1,
                y_scale,
                ..Chart::new("", x_label, y_label)
            };
            draw_on(area, &frame, series)?;
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("cannot draw '{}': {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_ranges_pad_and_keep_what_the_scale_can_draw() {
        let (lo, hi) = fitted(Scale::Linear, [1.0, 3.0, f64::NAN].into_iter());
        assert!((lo - 0.9).abs() < 1e-12 && (hi - 3.1).abs() < 1e-12);
        // Non-positive values are not drawn on a log axis.
        let (lo, hi) = fitted(Scale::Log, [-1.0, 0.0, 10.0, 1000.0].into_iter());
        assert!((lo - 8.0).abs() < 1e-12 && (hi - 1250.0).abs() < 1e-9);
        // Nothing drawable: a default range.
        assert_eq!(fitted(Scale::Log, [0.0].into_iter()), (1.0, 10.0));
        assert_eq!(fitted(Scale::Linear, std::iter::empty()), (0.0, 1.0));
    }

    #[test]
    fn a_log_log_chart_is_written_and_skips_the_points_it_cannot_draw() {
        let dir = std::env::temp_dir().join(format!("hqpbench-plots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("loglog.svg");
        let frame = Chart {
            x_scale: Scale::Log,
            y_scale: Scale::Log,
            legend: Legend::UpperLeft,
            ..Chart::new("t", "n", "µs")
        };
        let series = [
            Series::new("a", vec![(1.0, 1.0), (10.0, 100.0), (0.0, 5.0)]).markers(Markers::Filled),
            Series::new("b", vec![(2.0, -1.0), (20.0, 40.0)])
                .color(RGBColor(150, 150, 150))
                .width(1),
        ];
        chart(&path, &frame, &series).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("<circle"),
            "{}",
            &svg[..80]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
