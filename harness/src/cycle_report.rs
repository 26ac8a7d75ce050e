//! What a cycle run writes: `summary.json` (the figures bearing engineers
//! look at first), `timeseries.csv` (one row per crank-angle step of the
//! last cycle) and `pressure_mean.csv` (the cycle-averaged film, asperity
//! and total pressure on the grid, the averages seed 000 compares with
//! EXCITE); with damage laws `damage.csv` ([`crate::damage`]).

use core::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::case::{Case, Linear, couette_name, integrator_name};
use crate::cycle::{CycleOutcome, CycleRow, Ending};
use crate::damage::DamageSummary;
use crate::error::Error;
use crate::report::{linear_note, pair_function_of};

/// The content of `summary.json` for one cycle run (SI units unless the key
/// says otherwise; crank angles in degrees of the 720° cycle).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleSummary {
    /// Case name.
    pub case: String,
    /// Path of the case file.
    pub case_file: String,
    /// Case kind (`"cycle"`).
    pub kind: &'static str,
    /// How the run ended: `"ok"`, `"failed"` (a step failed after its
    /// halvings) or `"interrupted"` (Ctrl-C); the figures of a stopped run
    /// are those of the steps of its last cycle up to the last committed one.
    pub status: &'static str,
    /// A stopped run's crank angle: the end of the failed step, or of the
    /// last committed step when interrupted, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_at_crank_deg: Option<f64>,
    /// The cycle it stopped in.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_in_cycle: Option<u32>,
    /// The solver's error of the failed step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Steps of the last cycle in the outputs (the whole cycle unless it
    /// stopped early).
    pub steps_completed: usize,
    /// Cavitation formulation.
    pub cavitation: &'static str,
    /// Linear solver of the complementarity Newton (`solver.linear` resolved
    /// for the grid; `"none"` for p-θ).
    pub linear_solver: &'static str,
    /// Pair function of the complementarity Newton (`solver.pair_function`;
    /// `"none"` for p-θ).
    pub pair_function: &'static str,
    /// Asperity contact model.
    pub asperity: &'static str,
    /// Average-flow model.
    pub flow_factors: &'static str,
    /// Couette scheme.
    pub couette: &'static str,
    /// Time integrator.
    pub integrator: &'static str,
    /// Grid `[circumferential, axial]`.
    pub grid: [usize; 2],
    /// Crank speed, rpm.
    pub speed_rpm: f64,
    /// Crank-angle step, degrees.
    pub step_deg: f64,
    /// Operating radial clearance, m.
    pub clearance_m: f64,
    /// Cold (assembly) radial clearance, m.
    pub cold_clearance_m: f64,
    /// Minimum oil film thickness over the last cycle (MOFT), m.
    pub min_film_m: f64,
    /// Crank angle of the MOFT, degrees.
    pub min_film_crank_deg: f64,
    /// Shell angle of the MOFT, degrees.
    pub min_film_angle_deg: f64,
    /// Peak oil-film pressure over the last cycle (POFP), Pa.
    pub max_pressure_pa: f64,
    /// Crank angle of the POFP, degrees.
    pub max_pressure_crank_deg: f64,
    /// Peak asperity contact pressure over the last cycle (PACP), Pa.
    pub max_asperity_pressure_pa: f64,
    /// Crank angle of the PACP, degrees.
    pub max_asperity_pressure_crank_deg: f64,
    /// Largest eccentricity ratio over the last cycle.
    pub max_eccentricity_ratio: f64,
    /// Cycle-mean friction power, W.
    pub mean_friction_power_w: f64,
    /// Largest friction power, W.
    pub max_friction_power_w: f64,
    /// Cycles run.
    pub cycles_run: u32,
    /// Largest `|e(φ) − e(φ − 720°)|/c` between the last two cycles (`null` after one cycle).
    pub periodicity_error: Option<f64>,
    /// Whether `cycle.periodicity_tolerance` was met.
    pub periodic: bool,
    /// Film iterations (Newton iterations or p-θ sweeps) over all steps.
    pub total_newton_iterations: u64,
    /// Film-Jacobian factorisations over all steps.
    pub total_factorizations: u64,
    /// GMRES iterations over all steps (0 for direct solves).
    pub total_krylov_iterations: u64,
    /// Film solves over all steps (one per step for the monolithic balance).
    pub total_film_solves: u64,
    /// Steps retried as two half steps.
    pub step_halvings: u32,
    /// Compliance model (`elastic.model`).
    pub elastic: &'static str,
    /// Modes of a modal compliance (0 otherwise).
    pub elastic_modes: usize,
    /// Elastic (partitioned) iterations over all steps (0 when rigid).
    pub total_elastic_iterations: u64,
    /// Largest elastic deflection over the last cycle, m (0 when rigid).
    pub max_deflection_m: f64,
    /// Wall time of setup and all cycles, s.
    pub wall_time_s: f64,
    /// The damage figures (`model.damage`, `damage.fretting_history`).
    #[serde(flatten)]
    pub damage: DamageSummary,
}

/// The row of `rows` with the largest `key` (the first on ties).
fn arg_max(rows: &[CycleRow], key: impl Fn(&CycleRow) -> f64) -> Option<&CycleRow> {
    rows.iter()
        .fold(None, |best: Option<&CycleRow>, r| match best {
            Some(b) if key(b) >= key(r) => Some(b),
            _ => Some(r),
        })
}

impl CycleSummary {
    /// The summary of `outcome`, a run of `case` read from `file`.
    pub fn new(case: &Case, file: &Path, outcome: &CycleOutcome) -> Self {
        let cycle = case.cycle.as_ref();
        let rows = &outcome.rows;
        let nan = f64::NAN;
        let moft = arg_max(rows, |r| -r.min_film_m);
        let pofp = arg_max(rows, |r| r.max_pressure_pa);
        let pacp = arg_max(rows, |r| r.max_asperity_pressure_pa);
        let powers = rows.iter().map(|r| r.friction_power_w);
        Self {
            case: case.name.clone(),
            case_file: file.display().to_string(),
            kind: case.kind.name(),
            status: match outcome.ending {
                Ending::Complete => "ok",
                Ending::Failed(_) => "failed",
                Ending::Interrupted { .. } => "interrupted",
            },
            stopped_at_crank_deg: match outcome.ending {
                Ending::Complete => None,
                Ending::Failed(f) => Some(f.crank_deg),
                Ending::Interrupted { crank_deg, .. } => Some(crank_deg),
            },
            stopped_in_cycle: match outcome.ending {
                Ending::Complete => None,
                Ending::Failed(f) => Some(f.cycle),
                Ending::Interrupted { cycle, .. } => Some(cycle),
            },
            error: match outcome.ending {
                Ending::Failed(f) => Some(f.error.to_string()),
                _ => None,
            },
            steps_completed: rows.len(),
            cavitation: outcome.cavitation.name(),
            linear_solver: outcome.linear.map_or("none", Linear::name),
            pair_function: pair_function_of(case, outcome.linear),
            asperity: outcome.asperity.name(),
            flow_factors: outcome.flow_factors.name(),
            couette: couette_name(case.solver.couette),
            integrator: cycle.map_or("", |c| integrator_name(c.integrator)),
            grid: [outcome.grid.circumferential, outcome.grid.axial],
            speed_rpm: cycle.map_or(nan, |c| c.engine.speed_rpm),
            step_deg: cycle.map_or(nan, |c| c.step_deg),
            clearance_m: outcome.clearance,
            cold_clearance_m: case.bearing.radial_clearance,
            min_film_m: moft.map_or(nan, |r| r.min_film_m),
            min_film_crank_deg: moft.map_or(nan, |r| r.crank_deg),
            min_film_angle_deg: moft.map_or(nan, |r| r.min_film_angle_deg),
            max_pressure_pa: pofp.map_or(nan, |r| r.max_pressure_pa),
            max_pressure_crank_deg: pofp.map_or(nan, |r| r.crank_deg),
            max_asperity_pressure_pa: pacp.map_or(nan, |r| r.max_asperity_pressure_pa),
            max_asperity_pressure_crank_deg: pacp.map_or(nan, |r| r.crank_deg),
            max_eccentricity_ratio: rows
                .iter()
                .map(|r| r.eccentricity_ratio)
                .fold(0.0, f64::max),
            mean_friction_power_w: powers.clone().sum::<f64>() / rows.len().max(1) as f64,
            max_friction_power_w: powers.fold(f64::NEG_INFINITY, f64::max),
            cycles_run: outcome.cycles_run,
            periodicity_error: outcome
                .periodicity_error
                .is_finite()
                .then_some(outcome.periodicity_error),
            periodic: outcome.periodic,
            total_newton_iterations: outcome.total_newton_iterations,
            total_factorizations: outcome.total_factorizations,
            total_krylov_iterations: outcome.total_krylov_iterations,
            total_film_solves: outcome.total_film_solves,
            step_halvings: outcome.step_halvings,
            elastic: outcome.elastic,
            elastic_modes: outcome.elastic_modes,
            total_elastic_iterations: outcome.total_elastic_iterations,
            max_deflection_m: rows.iter().map(|r| r.max_deflection_m).fold(0.0, f64::max),
            wall_time_s: outcome.wall_time.as_secs_f64(),
            damage: DamageSummary {
                wear_updates: cycle
                    .and_then(|c| c.wear_update)
                    .map(|_| outcome.wear_updates),
                ..DamageSummary::new(&case.damage, &outcome.damage, outcome.maps.grid())
            },
        }
    }

    /// The fixed-width result table printed by `bigend run`.
    pub fn table(&self) -> String {
        let mut t = String::new();
        let mut line = |label: &str, value: String| {
            let _ = writeln!(t, "  {label:<34} {value}");
        };
        if let (Some(crank), Some(cycle)) = (self.stopped_at_crank_deg, self.stopped_in_cycle) {
            let how = match &self.error {
                Some(error) => format!("failed at {crank:.3}° crank (cycle {cycle}): {error}"),
                None => format!("interrupted after {crank:.3}° crank (cycle {cycle})"),
            };
            line(
                "status",
                format!(
                    "{how}; the figures cover the {} steps run of the last cycle",
                    self.steps_completed
                ),
            );
        }
        line(
            "minimum film (MOFT)",
            format!(
                "{:.4} µm at {:.1}° crank, {:.1}° shell",
                self.min_film_m * 1e6,
                self.min_film_crank_deg,
                self.min_film_angle_deg
            ),
        );
        line(
            "peak film pressure (POFP)",
            format!(
                "{:.3} MPa at {:.1}° crank",
                self.max_pressure_pa * 1e-6,
                self.max_pressure_crank_deg
            ),
        );
        line(
            "peak asperity pressure (PACP)",
            format!(
                "{:.3} MPa at {:.1}° crank",
                self.max_asperity_pressure_pa * 1e-6,
                self.max_asperity_pressure_crank_deg
            ),
        );
        line(
            "largest eccentricity ratio",
            format!("{:.5}", self.max_eccentricity_ratio),
        );
        line(
            "friction power mean / max",
            format!(
                "{:.2} / {:.2} W",
                self.mean_friction_power_w, self.max_friction_power_w
            ),
        );
        line(
            "cycles run / periodicity error",
            format!(
                "{} / {}{}",
                self.cycles_run,
                self.periodicity_error
                    .map_or("-".to_owned(), |e| format!("{e:.3e}")),
                if self.periodic { "" } else { " (not periodic)" }
            ),
        );
        line(
            "film iterations / factorisations",
            format!(
                "{} / {}",
                self.total_newton_iterations, self.total_factorizations
            ),
        );
        if self.total_krylov_iterations > 0 {
            line("GMRES iterations", self.total_krylov_iterations.to_string());
        }
        line("step halvings", self.step_halvings.to_string());
        if self.elastic != "rigid" {
            line(
                "elastic deflection",
                format!(
                    "{} ({} modes): max {:.3} µm, {} elastic iterations",
                    self.elastic,
                    self.elastic_modes,
                    self.max_deflection_m * 1e6,
                    self.total_elastic_iterations
                ),
            );
        }
        for (label, value) in self.damage.lines() {
            line(label, value);
        }
        line("wall time", format!("{:.3} s", self.wall_time_s));
        format!(
            "{} (cycle, {}{}, asperity {}, flow factors {}, {} {}°, {:.0} rpm)\n{t}",
            self.case,
            self.cavitation,
            linear_note(self.linear_solver),
            self.asperity,
            self.flow_factors,
            self.integrator,
            self.step_deg,
            self.speed_rpm
        )
    }
}

/// Writes `timeseries.csv` (the last cycle, or its steps up to a stop) to `dir`.
///
/// # Errors
/// [`Error::Write`].
pub fn write_timeseries(dir: &Path, rows: &[CycleRow]) -> Result<PathBuf, Error> {
    let path = dir.join("timeseries.csv");
    write_csv(&path, |w| {
        if rows.is_empty() {
            // A run that stopped before its first step: the header alone.
            return w.write_record(CycleRow::COLUMNS);
        }
        rows.iter().try_for_each(|r| w.serialize(r))
    })?;
    Ok(path)
}

/// One row of `pressure_mean.csv`.
#[derive(Debug, Clone, Copy, Serialize)]
struct MapRow {
    theta_deg: f64,
    z_m: f64,
    film_pressure_pa: f64,
    asperity_pressure_pa: f64,
    total_pressure_pa: f64,
}

/// Writes `pressure_mean.csv` (cycle-averaged pressures per node) to `dir`.
///
/// # Errors
/// [`Error::Write`].
pub fn write_pressure_maps(dir: &Path, outcome: &CycleOutcome) -> Result<PathBuf, Error> {
    let path = dir.join("pressure_mean.csv");
    let m = &outcome.maps;
    let nz = m.z_m.len();
    write_csv(&path, |w| {
        for (k, (film, asperity)) in m.film.iter().zip(&m.asperity).enumerate() {
            w.serialize(MapRow {
                theta_deg: m.theta_deg[k / nz],
                z_m: m.z_m[k % nz],
                film_pressure_pa: *film,
                asperity_pressure_pa: *asperity,
                total_pressure_pa: film + asperity,
            })?;
        }
        Ok(())
    })?;
    Ok(path)
}

/// Writes a CSV file through `fill`, creating its folder (atomically,
/// [`crate::atomic`]).
pub(crate) fn write_csv(
    path: &Path,
    fill: impl FnOnce(&mut csv::Writer<std::fs::File>) -> Result<(), csv::Error>,
) -> Result<(), Error> {
    crate::atomic::replace(path, |tmp| {
        let mut w = csv::Writer::from_path(tmp).map_err(std::io::Error::other)?;
        fill(&mut w).map_err(std::io::Error::other)?;
        w.flush()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The header written for no rows is the one the rows serialise to.
    #[test]
    fn timeseries_columns_are_the_row_fields() {
        let dir = std::env::temp_dir().join(format!("bigend-ts-{}", std::process::id()));
        let row = CycleRow {
            crank_deg: 4.0,
            wx_n: 0.0,
            wy_n: 0.0,
            ex_m: 0.0,
            ey_m: 0.0,
            eccentricity_ratio: 0.0,
            min_film_m: 0.0,
            min_film_angle_deg: 0.0,
            max_pressure_pa: 0.0,
            max_pressure_angle_deg: 0.0,
            max_asperity_pressure_pa: 0.0,
            asperity_load_share: 0.0,
            friction_power_w: 0.0,
            side_flow_m3s: 0.0,
            supply_flow_m3s: 0.0,
            cavitated_fraction: 0.0,
            newton_iterations: 0,
            max_deflection_m: 0.0,
        };
        let header = |rows: &[CycleRow]| {
            let text = std::fs::read_to_string(write_timeseries(&dir, rows).unwrap()).unwrap();
            text.lines().next().unwrap().to_owned()
        };
        assert_eq!(header(&[]), header(&[row]));
        assert_eq!(header(&[]), CycleRow::COLUMNS.join(","));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
