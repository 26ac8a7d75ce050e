//! Line and point charts: curves over the crank angle, the polar load
//! diagram, the journal orbit.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::figure::{DrawResult, FAMILY, Figure, format_tick, padded_range};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mark {
    /// A line through the points.
    Line,
    /// A dashed line (a reference such as the clearance circle).
    Dashed,
    /// Dots.
    Dots,
}

/// One series of a chart.
#[derive(Debug, Clone)]
pub(crate) struct Series {
    /// Legend label.
    pub(crate) label: String,
    /// The points `(x, y)`.
    pub(crate) points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub(crate) mark: Mark,
    /// Its colour.
    pub(crate) color: RGBColor,
}

/// One chart: axes, series, labelled markers.
#[derive(Debug, Clone)]
pub(crate) struct Chart {
    /// Title above the chart.
    pub(crate) title: String,
    /// x-axis label with its unit.
    pub(crate) x_label: String,
    /// y-axis label with its unit.
    pub(crate) y_label: String,
    /// x range (`None`: the data's, padded).
    pub(crate) x_range: Option<(f64, f64)>,
    /// y range (`None`: the data's, padded).
    pub(crate) y_range: Option<(f64, f64)>,
    /// Spacing of the x labels (e.g. 90° on a crank-angle axis), if fixed.
    pub(crate) x_step: Option<f64>,
    /// The series.
    pub(crate) series: Vec<Series>,
    /// Labelled points (the crank angle along an orbit); `true` puts the
    /// label below the point (the second revolution of a cycle, whose
    /// points often fall on the first's).
    pub(crate) markers: Vec<(f64, f64, String, bool)>,
    /// Whether the legend sits in the lower right corner (else the upper
    /// right), off the curves that end high on the right.
    pub(crate) legend_lower_right: bool,
}

/// Colours of successive series.
pub(crate) const PALETTE: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

impl Chart {
    /// A chart titled `title` with axis labels, no series yet.
    pub(crate) fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            x_range: None,
            y_range: None,
            x_step: None,
            series: Vec::new(),
            markers: Vec::new(),
            legend_lower_right: false,
        }
    }

    /// The chart with a series `label` of points `points` drawn as `mark`.
    pub(crate) fn with(mut self, label: &str, points: Vec<(f64, f64)>, mark: Mark) -> Self {
        let color = PALETTE[self.series.len() % PALETTE.len()];
        self.series.push(Series {
            label: label.to_owned(),
            points,
            mark,
            color,
        });
        self
    }

    /// The x range and label step of the 720° crank-angle axis.
    pub(crate) fn over_crank_angle(mut self) -> Self {
        self.x_range = Some((0.0, 720.0));
        self.x_step = Some(90.0);
        self
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let all = || self.series.iter().flat_map(|s| s.points.iter());
        let x = self
            .x_range
            .unwrap_or_else(|| padded_range(all().map(|p| p.0), 0.03));
        let y = self
            .y_range
            .unwrap_or_else(|| padded_range(all().map(|p| p.1), 0.05));
        (x, y)
    }

    /// Draws the chart on `area`.
    pub(crate) fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawResult<DB> {
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, (FAMILY, 22))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(78)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        let scale = y0.abs().max(y1.abs());
        let y_format = |v: &f64| format_tick(*v, scale);
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 17))
            .light_line_style(RGBColor(235, 235, 235))
            .y_label_formatter(&y_format);
        if let Some(step) = self.x_step {
            let labels = ((x1 - x0) / step).round() as usize + 1;
            mesh.x_labels(labels)
                .x_label_formatter(&|v| format!("{v:.0}"));
        }
        mesh.draw()?;
        for s in &self.series {
            let color = s.color;
            let drawn = match s.mark {
                Mark::Line => chart.draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))?,
                Mark::Dashed => chart.draw_series(DashedLineSeries::new(
                    s.points.iter().copied(),
                    6,
                    4,
                    color.stroke_width(1),
                ))?,
                Mark::Dots => chart
                    .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, color.filled())))?,
            };
            drawn.label(&s.label).legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
        chart.draw_series(self.markers.iter().map(|(x, y, label, below)| {
            let at = if *below { (6, 4) } else { (6, -16) };
            EmptyElement::at((*x, *y))
                + Circle::new((0, 0), 4, BLACK.filled())
                + Text::new(label.clone(), at, (FAMILY, 14))
        }))?;
        if self.series.len() > 1 {
            chart
                .configure_series_labels()
                .label_font((FAMILY, 15))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(180, 180, 180))
                .position(if self.legend_lower_right {
                    SeriesLabelPosition::LowerRight
                } else {
                    SeriesLabelPosition::UpperRight
                })
                .draw()?;
        }
        Ok(())
    }
}

/// Charts stacked one above the other in one figure.
#[derive(Debug, Clone)]
pub(crate) struct Stack {
    /// The charts, top first.
    pub(crate) charts: Vec<Chart>,
    /// Figure size.
    pub(crate) size: (u32, u32),
}

impl Stack {
    /// A figure of one chart, `size` pixels.
    pub(crate) fn single(chart: Chart, size: (u32, u32)) -> Self {
        Self {
            charts: vec![chart],
            size,
        }
    }
}

impl Figure for Stack {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let areas = root.split_evenly((self.charts.len(), 1));
        for (chart, area) in self.charts.iter().zip(&areas) {
            chart.draw_on(area)?;
        }
        Ok(())
    }
}
