//! Grid refinement studies: one case on a sequence of grids, with the
//! observed order of convergence.
//!
//! Level `i` (from 0) uses the case's grid with both node counts multiplied
//! by `factorⁱ`. From the last three levels `f₁, f₂, f₃` (coarse to fine):
//!
//! ```text
//! p = ln(|f₁ − f₂| / |f₂ − f₃|) / ln(factor)
//! f_extrapolated = f₃ + (f₃ − f₂) / (factorᵖ − 1)     (Richardson, when p > 0)
//! ```
//!
//! The circumferential spacing shrinks exactly by `factor` (periodic grid);
//! the axial spacing `L/(Nz − 1)` by slightly more than `factor`, because the
//! edge rows are nodes.

use core::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use crate::case::{Case, GridSize, MAX_AXIAL, MAX_CIRCUMFERENTIAL};
use crate::error::Error;
use crate::solve::{Outcome, run_steady};

/// Results on one grid of a refinement study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Level {
    /// Grid `[Nθ, Nz]`.
    pub grid: [usize; 2],
    /// Load magnitude, N.
    pub load_n: f64,
    /// Attitude angle, degrees.
    pub attitude_angle_deg: f64,
    /// Eccentricity ratio.
    pub eccentricity_ratio: f64,
    /// Largest film pressure, Pa.
    pub max_pressure_pa: f64,
    /// Cavitated area fraction.
    pub cavitated_fraction: f64,
    /// Newton iterations of the (final) film solve.
    pub newton_iterations: u32,
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// The keys of the quantities [`Level::quantity`] knows (those of [`Orders`]).
pub const LEVEL_QUANTITIES: [&str; 4] = [
    "load_n",
    "attitude_angle_deg",
    "eccentricity_ratio",
    "max_pressure_pa",
];

impl Level {
    /// The quantity of this level named by its `refinement.json` key (one of
    /// [`LEVEL_QUANTITIES`]), `None` for another key.
    pub fn quantity(&self, key: &str) -> Option<f64> {
        match key {
            "load_n" => Some(self.load_n),
            "attitude_angle_deg" => Some(self.attitude_angle_deg),
            "eccentricity_ratio" => Some(self.eccentricity_ratio),
            "max_pressure_pa" => Some(self.max_pressure_pa),
            _ => None,
        }
    }

    fn new(o: &Outcome) -> Self {
        let s = &o.solution;
        Self {
            grid: [o.grid.circumferential, o.grid.axial],
            load_n: s.load_magnitude,
            attitude_angle_deg: s.attitude_angle.to_degrees(),
            eccentricity_ratio: s.eccentricity_ratio,
            max_pressure_pa: s.max_pressure,
            cavitated_fraction: s.cavitated_fraction,
            newton_iterations: s.film.iterations,
            wall_time_s: o.wall_time.as_secs_f64(),
        }
    }
}

/// Observed convergence of one quantity over the last three levels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Convergence {
    /// Observed order `p` (`null` when a difference is zero or not finite).
    pub observed_order: Option<f64>,
    /// Richardson-extrapolated value (`null` unless `p > 0`).
    pub extrapolated: Option<f64>,
    /// Whether both differences have the same sign (monotone convergence).
    pub monotone: bool,
}

impl Convergence {
    /// The convergence of `f = [coarse, medium, fine]` on grids refined by `factor`.
    pub fn of(f: [f64; 3], factor: f64) -> Self {
        let (d1, d2) = (f[0] - f[1], f[1] - f[2]);
        let observed_order = (d1 != 0.0 && d2 != 0.0 && factor > 1.0)
            .then(|| (d1.abs() / d2.abs()).ln() / factor.ln())
            .filter(|p| p.is_finite());
        let extrapolated = observed_order
            .filter(|&p| p > 0.0)
            .map(|p| f[2] - d2 / (factor.powf(p) - 1.0))
            .filter(|x| x.is_finite());
        Self {
            observed_order,
            extrapolated,
            monotone: d1 * d2 > 0.0,
        }
    }
}

/// Observed convergence of the reported quantities.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Orders {
    /// Load magnitude (not meaningful for a prescribed load).
    pub load_n: Convergence,
    /// Attitude angle.
    pub attitude_angle_deg: Convergence,
    /// Eccentricity ratio (not meaningful for a prescribed position).
    pub eccentricity_ratio: Convergence,
    /// Largest film pressure.
    pub max_pressure_pa: Convergence,
}

/// The content of `refinement.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Refinement {
    /// Case name.
    pub case: String,
    /// Path of the case file.
    pub case_file: String,
    /// Cavitation formulation.
    pub cavitation: &'static str,
    /// Asperity contact model.
    pub asperity: &'static str,
    /// Average-flow model (`model.flow_factors`).
    pub flow_factors: &'static str,
    /// Refinement factor between levels.
    pub factor: u32,
    /// Results per level, coarse to fine.
    pub levels: Vec<Level>,
    /// Observed orders from the last three levels (`null` with fewer than three).
    pub orders: Option<Orders>,
    /// Total wall time, s.
    pub wall_time_s: f64,
}

/// The grids of a refinement study: `base`, then both counts times `factor`, …
///
/// # Errors
/// A message when a level exceeds the grid limits of [`crate::case`].
pub fn level_grids(base: GridSize, levels: u32, factor: u32) -> Result<Vec<GridSize>, String> {
    let mut out = Vec::new();
    let mut g = base;
    for level in 0..levels {
        if g.circumferential > MAX_CIRCUMFERENTIAL || g.axial > MAX_AXIAL {
            return Err(format!(
                "refinement level {} would need grid {g} (limits {MAX_CIRCUMFERENTIAL} x {MAX_AXIAL}); use fewer --levels or a smaller --factor",
                level + 1
            ));
        }
        out.push(g);
        let f = factor as usize;
        g = GridSize {
            circumferential: g.circumferential.saturating_mul(f),
            axial: g.axial.saturating_mul(f),
        };
    }
    Ok(out)
}

/// Runs `case` (read from `file`) on `levels` grids refined by `factor`,
/// calling `progress` after each level.
///
/// # Errors
/// [`Error::Invalid`] (key `grid`) for a level beyond the grid limits, and the
/// errors of [`run_steady`] (with the level in the message).
pub fn refine(
    case: &Case,
    file: &Path,
    levels: u32,
    factor: u32,
    mut progress: impl FnMut(&Level),
) -> Result<Refinement, Error> {
    let grids = level_grids(case.grid, levels, factor).map_err(|message| Error::Invalid {
        file: file.to_path_buf(),
        key: "grid".to_owned(),
        message,
    })?;
    let start = std::time::Instant::now();
    let mut out = Vec::with_capacity(grids.len());
    for (i, grid) in grids.into_iter().enumerate() {
        let context = format!(" (refinement level {}, grid {grid})", i + 1);
        let outcome = run_steady(case, file, grid, &context)?;
        let level = Level::new(&outcome);
        progress(&level);
        out.push(level);
    }
    let orders = (out.len() >= 3).then(|| {
        let last = &out[out.len() - 3..];
        let f = f64::from(factor);
        let pick =
            |g: fn(&Level) -> f64| Convergence::of([g(&last[0]), g(&last[1]), g(&last[2])], f);
        Orders {
            load_n: pick(|l| l.load_n),
            attitude_angle_deg: pick(|l| l.attitude_angle_deg),
            eccentricity_ratio: pick(|l| l.eccentricity_ratio),
            max_pressure_pa: pick(|l| l.max_pressure_pa),
        }
    });
    Ok(Refinement {
        case: case.name.clone(),
        case_file: file.display().to_string(),
        cavitation: case.cavitation.name(),
        asperity: case.asperity.name(),
        flow_factors: case.flow_factors.name(),
        factor,
        levels: out,
        orders,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

/// Header of the per-level table of `bigend refine`.
pub fn level_header() -> String {
    format!(
        "  {:>13}  {:>13}  {:>14}  {:>10}  {:>13}  {:>10}  {:>6}  {:>8}",
        "grid",
        "load [N]",
        "attitude [deg]",
        "ecc. ratio",
        "p_max [Pa]",
        "cav. frac.",
        "Newton",
        "time [s]"
    )
}

/// One row of the per-level table of `bigend refine`.
pub fn level_row(l: &Level) -> String {
    format!(
        "  {:>13}  {:>13.6e}  {:>14.5}  {:>10.6}  {:>13.6e}  {:>10.6}  {:>6}  {:>8.3}",
        format!("{} x {}", l.grid[0], l.grid[1]),
        l.load_n,
        l.attitude_angle_deg,
        l.eccentricity_ratio,
        l.max_pressure_pa,
        l.cavitated_fraction,
        l.newton_iterations,
        l.wall_time_s
    )
}

/// The observed-order table of `bigend refine` (empty with fewer than three levels).
pub fn orders_table(r: &Refinement) -> String {
    let Some(o) = r.orders else {
        return "  (observed orders need at least three levels)\n".to_owned();
    };
    let opt =
        |x: Option<f64>, prec: usize| x.map_or_else(|| "-".to_owned(), |v| format!("{v:.prec$e}"));
    let mut t = format!(
        "  observed order from the last three levels (factor {}):\n  {:<20}{:>10}  {:>16}  {}\n",
        r.factor, "quantity", "order p", "extrapolated", "monotone"
    );
    for (name, c) in [
        ("load [N]", o.load_n),
        ("attitude [deg]", o.attitude_angle_deg),
        ("eccentricity ratio", o.eccentricity_ratio),
        ("max pressure [Pa]", o.max_pressure_pa),
    ] {
        let p = c
            .observed_order
            .map_or_else(|| "-".to_owned(), |p| format!("{p:.3}"));
        let _ = writeln!(
            t,
            "  {name:<20}{p:>10}  {:>16}  {}",
            opt(c.extrapolated, 8),
            if c.monotone { "yes" } else { "no" }
        );
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_order_sequence() {
        // f(h) = 1 + h², h = 1, 1/2, 1/4.
        let c = Convergence::of([2.0, 1.25, 1.0625], 2.0);
        assert!((c.observed_order.unwrap() - 2.0).abs() < 1e-12);
        assert!((c.extrapolated.unwrap() - 1.0).abs() < 1e-12);
        assert!(c.monotone);
        // Oscillating, first order.
        let c = Convergence::of([1.0 + 0.5, 1.0 - 0.25, 1.0 + 0.125], 2.0);
        assert!((c.observed_order.unwrap() - 1.0).abs() < 1e-12);
        assert!(!c.monotone);
        // Converged exactly: no order.
        let c = Convergence::of([1.0, 1.0, 1.0], 2.0);
        assert_eq!(c.observed_order, None);
        assert_eq!(c.extrapolated, None);
    }

    #[test]
    fn grids() {
        let g = level_grids(
            GridSize {
                circumferential: 60,
                axial: 20,
            },
            3,
            2,
        )
        .unwrap();
        let dims: Vec<_> = g.iter().map(|g| (g.circumferential, g.axial)).collect();
        assert_eq!(dims, [(60, 20), (120, 40), (240, 80)]);
        assert!(
            level_grids(
                GridSize {
                    circumferential: 60,
                    axial: 20
                },
                12,
                4
            )
            .is_err()
        );
    }
}
