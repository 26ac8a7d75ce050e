//! Maps on the unrolled bearing: shell angle θ from 0° to 360° across,
//! axial position z across the width, a colour bar with its unit, the split
//! lines (90°, 270°) and the supply features marked.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use super::figure::{DrawResult, FAMILY, Figure, format_tick};

/// A supply feature drawn on a map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Feature {
    /// An axial groove line at a shell angle, degrees.
    Groove(f64),
    /// A bore hole: centre angle (degrees), centre z and diameter (mm).
    Hole(f64, f64, f64),
    /// The track a crankpin hole sweeps: its centre z and diameter (mm).
    Track(f64, f64),
}

/// A scalar field on the film grid as an unrolled map.
#[derive(Debug, Clone)]
pub(crate) struct MapFigure {
    /// Title.
    pub(crate) title: String,
    /// What the colour shows, with its unit (colour-bar label).
    pub(crate) unit: String,
    /// Shell angle of each node column, degrees (uniform from 0).
    pub(crate) theta_deg: Vec<f64>,
    /// Axial position of each node row, mm (edge rows on the edges).
    pub(crate) z_mm: Vec<f64>,
    /// One value per node, axial fastest, already in the unit.
    pub(crate) values: Vec<f64>,
    /// Supply features to mark.
    pub(crate) features: Vec<Feature>,
    /// Degrees of shell angle per mm of arc, `180 / (π R)` with R in mm.
    pub(crate) deg_per_mm: f64,
}

/// The edges of the cells around `centres` (midpoints, the ends clipped to
/// the first and last centre).
fn axial_edges(centres: &[f64]) -> Vec<(f64, f64)> {
    let n = centres.len();
    (0..n)
        .map(|j| {
            let lo = if j == 0 {
                centres[0]
            } else {
                0.5 * (centres[j - 1] + centres[j])
            };
            let hi = if j + 1 == n {
                centres[n - 1]
            } else {
                0.5 * (centres[j] + centres[j + 1])
            };
            (lo, hi)
        })
        .collect()
}

impl MapFigure {
    fn value_range(&self) -> (f64, f64) {
        let (lo, hi) = self
            .values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            (0.0, 1.0)
        } else if hi - lo <= f64::EPSILON * hi.abs().max(1e-300) {
            (lo, lo + hi.abs().max(1.0) * 1e-9 + 1e-300)
        } else {
            (lo, hi)
        }
    }

    fn color(&self, v: f64, (lo, hi): (f64, f64)) -> RGBColor {
        let t = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
        ViridisRGB.get_color(t as f32)
    }

    fn draw_map<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        range: (f64, f64),
    ) -> DrawResult<DB> {
        let (z0, z1) = (self.z_mm[0], self.z_mm[self.z_mm.len() - 1]);
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, (FAMILY, 22))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..360.0, z0..z1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(9)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .x_desc("shell angle θ [deg] (rod shell −90…90°, cap shell 90…270°)")
            .y_desc("axial position z [mm]")
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 17))
            .draw()?;
        let n_z = self.z_mm.len();
        let d_theta = 360.0 / self.theta_deg.len() as f64;
        let rows = axial_edges(&self.z_mm);
        let mut cells = Vec::with_capacity(self.values.len() + self.theta_deg.len());
        for (i, &theta) in self.theta_deg.iter().enumerate() {
            let (a, b) = (theta - 0.5 * d_theta, theta + 0.5 * d_theta);
            // The first column straddles 0°: its left half is drawn at 360°.
            let spans = if a < 0.0 {
                vec![(0.0, b), (360.0 + a, 360.0)]
            } else {
                vec![(a, b.min(360.0))]
            };
            for (j, &(lo, hi)) in rows.iter().enumerate() {
                let color = self.color(self.values[i * n_z + j], range);
                for &(x0, x1) in &spans {
                    cells.push(Rectangle::new([(x0, lo), (x1, hi)], color.filled()));
                }
            }
        }
        chart.draw_series(cells)?;
        let white = WHITE.stroke_width(2);
        for split in [90.0, 270.0] {
            chart.draw_series(DashedLineSeries::new(
                [(split, z0), (split, z1)],
                8,
                5,
                white,
            ))?;
            chart.draw_series([Text::new(
                if split < 180.0 {
                    "split 90°"
                } else {
                    "split 270°"
                },
                (split + 1.5, z1 - 0.04 * (z1 - z0)),
                (FAMILY, 14).into_font().color(&WHITE),
            )])?;
        }
        for feature in &self.features {
            match *feature {
                Feature::Groove(theta) => {
                    chart.draw_series(LineSeries::new(
                        [(theta, z0), (theta, z1)],
                        RED.stroke_width(2),
                    ))?;
                }
                Feature::Hole(theta, z, d) => {
                    // A circle of diameter d mm on the unrolled surface: the
                    // angle axis is in degrees, so draw it as a polygon.
                    let radius_deg = self.mm_to_deg(0.5 * d);
                    let ring: Vec<(f64, f64)> = (0..=48)
                        .map(|k| {
                            let a = f64::from(k) / 48.0 * core::f64::consts::TAU;
                            (theta + radius_deg * a.cos(), z + 0.5 * d * a.sin())
                        })
                        .collect();
                    chart.draw_series(LineSeries::new(ring, RED.stroke_width(2)))?;
                }
                Feature::Track(z, d) => {
                    for edge in [z - 0.5 * d, z + 0.5 * d] {
                        chart.draw_series(DashedLineSeries::new(
                            [(0.0, edge), (360.0, edge)],
                            4,
                            4,
                            RED.stroke_width(1),
                        ))?;
                    }
                    chart.draw_series([Text::new(
                        "crankpin oil-hole track",
                        (3.0, z + 0.5 * d),
                        (FAMILY, 13).into_font().color(&WHITE),
                    )])?;
                }
            }
        }
        Ok(())
    }

    /// Shell angle (degrees) of an arc of `mm` millimetres.
    fn mm_to_deg(&self, mm: f64) -> f64 {
        mm * self.deg_per_mm
    }

    fn draw_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (lo, hi): (f64, f64),
    ) -> DrawResult<DB> {
        let mut bar = ChartBuilder::on(area)
            .margin_top(46)
            .margin_bottom(60)
            .margin_right(8)
            .y_label_area_size(78)
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(8)
            .y_label_formatter(&|v| format_tick(*v, hi.abs().max(lo.abs())))
            .y_desc(&self.unit)
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 16))
            .draw()?;
        let steps = 200;
        bar.draw_series((0..steps).map(|k| {
            let a = lo + (hi - lo) * f64::from(k) / f64::from(steps);
            let b = lo + (hi - lo) * f64::from(k + 1) / f64::from(steps);
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                self.color(0.5 * (a + b), (lo, hi)).filled(),
            )
        }))?;
        Ok(())
    }
}

impl Figure for MapFigure {
    fn size(&self) -> (u32, u32) {
        (1200, 520)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let range = self.value_range();
        let (map, bar) = root.split_horizontally(1030);
        self.draw_map(&map, range)?;
        self.draw_bar(&bar, range)
    }
}
