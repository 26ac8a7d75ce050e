//! Rendering a figure twice, as PNG and as SVG, with the bundled font.
//!
//! The bitmap backend draws text with `ab_glyph` from a font registered
//! once per process: DejaVu Sans, bundled (`harness/assets/`, Bitstream Vera
//! licence) so that a machine without system fonts draws the same labels.
//! The SVG backend writes text as `<text>` elements.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::Error;

/// The bundled sans-serif font.
const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The font family every figure uses.
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers [`FONT`] as [`FAMILY`] (once).
fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bundled font is a valid TrueType file; if it were not, the
        // bitmap backend would report the missing font at the first label.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// A drawing error of backend `DB`.
pub(crate) type DrawResult<DB> =
    Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that draws itself on any plotters backend.
pub(crate) trait Figure {
    /// Size in pixels (SVG user units).
    fn size(&self) -> (u32, u32) {
        (1000, 600)
    }

    /// Draws the figure on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

/// Writes `figure` as `dir/stem.png` and `dir/stem.svg` (each atomically,
/// [`crate::atomic`]).
///
/// # Errors
/// [`Error::Write`] naming the file.
pub(crate) fn render<F: Figure>(figure: &F, dir: &Path, stem: &str) -> Result<[PathBuf; 2], Error> {
    register_font();
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    crate::atomic::replace(&png, |tmp| {
        paint(
            figure,
            BitMapBackend::new(tmp, figure.size()).into_drawing_area(),
        )
    })?;
    crate::atomic::replace(&svg, |tmp| {
        paint(
            figure,
            SVGBackend::new(tmp, figure.size()).into_drawing_area(),
        )
    })?;
    Ok([png, svg])
}

/// Draws `figure` on the white-filled `root` and writes it out.
fn paint<F: Figure, DB: DrawingBackend>(
    figure: &F,
    root: DrawingArea<DB, Shift>,
) -> std::io::Result<()> {
    root.fill(&WHITE).map_err(drawing)?;
    figure.draw(&root).map_err(drawing)?;
    root.present().map_err(drawing)
}

/// A drawing error as an I/O error of the file drawn.
fn drawing(e: impl core::fmt::Display) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

/// The range `[min, max]` of `values` widened by `margin` of its span (and
/// to a unit span around a constant), for an axis.
pub(crate) fn padded_range(values: impl Iterator<Item = f64>, margin: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(1.0) {
        let half = 0.5 * hi.abs().max(1e-12);
        return (lo - half, hi + half);
    }
    (lo - margin * span, hi + margin * span)
}

/// A colour-bar tick with three significant digits: plain for moderate
/// magnitudes, else scientific; 0 for rounding noise against the bar's
/// largest magnitude `scale`.
pub(crate) fn format_tick(v: f64, scale: f64) -> String {
    let a = v.abs();
    if a <= 1e-9 * scale {
        "0".to_owned()
    } else if (1e-2..1e5).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}
