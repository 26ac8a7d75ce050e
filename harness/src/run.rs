//! One run of a case (`bigend run`, each point of `bigend sweep`, each run
//! of `bigend compare` and `bigend verify`): the solve, its tables and maps,
//! the damage outputs, the ParaView fields and the plots, written into one
//! folder.
//!
//! A cycle run that stops early (a step that fails after its halvings, or
//! Ctrl-C) writes the same files from the steps it committed, its
//! `summary.json` marked `"status": "failed"` or `"interrupted"`, and the
//! plots from those steps (none when it stopped before the first step of a
//! cycle was committed); [`Ran::stopped`] then holds the error to report.

use std::path::{Path, PathBuf};

use crate::case::{Case, CaseKind};
use crate::cycle::run_cycle;
use crate::cycle_report::{CycleSummary, write_pressure_maps, write_timeseries};
use crate::damage::fretting::fretting_of;
use crate::damage::{write_damage_maps, write_fretting};
use crate::error::Error;
use crate::plots::{write_cycle_plots, write_steady_plots};
use crate::report::{Summary, write_json};
use crate::solve::run_steady;
use crate::vtk::{Frame, Surface, write_cycle_vtk, write_steady_vtk};

/// The optional outputs of a run.
#[derive(Debug, Clone, Copy)]
pub struct Outputs {
    /// Write the plots.
    pub plots: bool,
    /// Write the ParaView fields.
    pub vtk: bool,
}

/// What a run wrote and printed.
#[derive(Debug)]
pub struct Ran {
    /// The result table.
    pub table: String,
    /// Lines after the table (time spent on plots and fields).
    pub notes: Vec<String>,
    /// The files written.
    pub paths: Vec<PathBuf>,
    /// The content of `summary.json`.
    pub summary: serde_json::Value,
    /// Why a cycle run stopped before its end (its outputs are partial and
    /// marked so); `None` for a complete run.
    pub stopped: Option<Error>,
}

/// A solved case, kept for the outputs written after the solve.
enum Solved {
    Steady(Box<crate::solve::Outcome>),
    Cycle(Box<crate::cycle::CycleOutcome>),
}

/// A run's `summary.json` content: steady or cycle.
trait RunSummary: serde::Serialize {
    /// Its damage figures.
    fn damage_mut(&mut self) -> &mut crate::damage::DamageSummary;
    /// Its result table.
    fn table(&self) -> String;
}

impl RunSummary for Summary {
    fn damage_mut(&mut self) -> &mut crate::damage::DamageSummary {
        &mut self.damage
    }
    fn table(&self) -> String {
        Summary::table(self)
    }
}

impl RunSummary for CycleSummary {
    fn damage_mut(&mut self) -> &mut crate::damage::DamageSummary {
        &mut self.damage
    }
    fn table(&self) -> String {
        CycleSummary::table(self)
    }
}

/// Adds the fretting wear `fretting` to `summary` (writing `fretting.csv`),
/// writes `summary.json`, and returns the table and the JSON.
fn finish<S: RunSummary>(
    dir: &Path,
    mut summary: S,
    fretting: Option<&crate::damage::fretting::Fretting>,
    paths: &mut Vec<PathBuf>,
) -> Result<(String, serde_json::Value), Error> {
    if let Some(f) = fretting {
        summary.damage_mut().add_fretting(f);
        paths.push(write_fretting(dir, f)?);
    }
    paths.push(write_json(dir, "summary.json", &summary)?);
    let value = serde_json::to_value(&summary).map_err(|e| Error::Write {
        path: dir.join("summary.json"),
        source: e.into(),
    })?;
    Ok((summary.table(), value))
}

/// Runs `case` (read from `file`) and writes its outputs into `dir`;
/// `context` is appended to the key path of error messages (`" (sweep
/// point 3)"`, or empty).
///
/// # Errors
/// Any [`Error`] of the solve or of writing. A cycle run that stopped early
/// is not an error here: its partial outputs are written and
/// [`Ran::stopped`] says why.
pub fn run_case(
    case: &Case,
    file: &Path,
    dir: &Path,
    outputs: Outputs,
    context: &str,
) -> Result<Ran, Error> {
    // The fretting history first: a bad file fails before the solve.
    let fretting = fretting_of(case.damage.fretting.as_ref()).map_err(|source| Error::Solve {
        file: file.to_path_buf(),
        key: "damage.fretting_history".into(),
        context: context.to_owned(),
        source,
    })?;
    let mut paths = Vec::new();
    let mut plot_note = None;
    let mut vtk_note = None;
    let mut stopped = None;
    let (table, summary, solved) = match case.kind {
        CaseKind::Steady => {
            let outcome = run_steady(case, file, case.grid, context)?;
            let summary = Summary::new(case, file, &outcome);
            let (table, value) = finish(dir, summary, fretting.as_ref(), &mut paths)?;
            (table, value, Solved::Steady(Box::new(outcome)))
        }
        CaseKind::Cycle => {
            let outcome = run_cycle(case, file, case.grid, context, outputs.vtk)?;
            stopped = outcome.stop_error(file, context);
            let summary = CycleSummary::new(case, file, &outcome);
            paths.push(write_timeseries(dir, &outcome.rows)?);
            paths.push(write_pressure_maps(dir, &outcome)?);
            if !outcome.damage.is_empty() {
                paths.push(write_damage_maps(
                    dir,
                    &outcome.damage,
                    outcome.maps.grid(),
                )?);
            }
            let (table, value) = finish(dir, summary, fretting.as_ref(), &mut paths)?;
            (table, value, Solved::Cycle(Box::new(outcome)))
        }
    };
    // After the solve: the ParaView fields and the plots, each timed.
    if outputs.vtk {
        let start = std::time::Instant::now();
        match &solved {
            Solved::Steady(o) => paths.push(write_steady_vtk(
                dir,
                steady_surface(case, o),
                &steady_frame(o),
            )?),
            Solved::Cycle(o) => paths.extend(write_cycle_vtk_of(dir, case, o)?),
        }
        vtk_note = Some(start.elapsed());
    }
    // A cycle stopped before its first committed step has nothing to draw.
    let drawable = match &solved {
        Solved::Steady(_) => true,
        Solved::Cycle(o) => !o.rows.is_empty(),
    };
    if outputs.plots && drawable {
        let start = std::time::Instant::now();
        let figures = match &solved {
            Solved::Steady(o) => write_steady_plots(dir, case, o)?,
            Solved::Cycle(o) => write_cycle_plots(dir, case, o)?,
        };
        plot_note = Some((figures.len(), start.elapsed()));
        paths.extend(figures);
    }
    let mut notes = Vec::new();
    if outputs.plots && !drawable {
        notes.push(format!(
            "  {:<34} none: no step of the last cycle was committed",
            "plots"
        ));
    }
    if let Some(time) = vtk_note {
        notes.push(format!(
            "  {:<34} {:.3} s",
            "ParaView fields (after the solve)",
            time.as_secs_f64()
        ));
    }
    if let Some((n, time)) = plot_note {
        notes.push(format!(
            "  {:<34} {n} files in {:.3} s",
            "plots (after the solve)",
            time.as_secs_f64()
        ));
    }
    Ok(Ran {
        table,
        notes,
        paths,
        summary,
        stopped,
    })
}

/// The bearing surface of a steady outcome.
fn steady_surface<'a>(case: &Case, outcome: &'a crate::solve::Outcome) -> Surface<'a> {
    Surface {
        theta_deg: &outcome.fields.theta_deg,
        z_m: &outcome.fields.z_m,
        radius: 0.5 * case.bearing.diameter,
    }
}

/// The steady film as one VTK frame.
fn steady_frame(outcome: &crate::solve::Outcome) -> Frame {
    let f = &outcome.fields;
    Frame {
        crank_deg: 0.0,
        gap_m: f.gap_m.clone(),
        pressure_pa: f.pressure_pa.clone(),
        void_fraction: f.void_fraction.clone(),
        asperity_pressure_pa: f.asperity_pressure_pa.clone(),
    }
}

/// Writes the frames and cycle averages of a cycle outcome.
fn write_cycle_vtk_of(
    dir: &Path,
    case: &Case,
    outcome: &crate::cycle::CycleOutcome,
) -> Result<Vec<PathBuf>, Error> {
    let m = &outcome.maps;
    let surface = Surface {
        theta_deg: &m.theta_deg,
        z_m: &m.z_m,
        radius: 0.5 * case.bearing.diameter,
    };
    let mut means: Vec<(&str, &[f64])> = vec![
        ("mean_pressure_pa", &m.film),
        ("mean_asperity_pressure_pa", &m.asperity),
    ];
    means.extend(outcome.damage.iter().map(|d| (d.name, &d.values[..])));
    write_cycle_vtk(dir, surface, &outcome.frames, &means)
}
