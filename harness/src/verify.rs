//! `bigend verify`: the reference cases of a folder (default
//! `fixtures/verification/`) against their published or closed-form values.
//!
//! The folder's `references.csv` (`case,quantity,reference,tolerance,source`,
//! `#` lines are comments) lists the checks: `quantity` is a key of the
//! case's `summary.json` (a steady or a cycle case), `tolerance` relative.
//! Every case named there runs as `bigend run` would (no plots) into
//! `DIR/<case>/`; a case that fails to run fails its checks. The optional
//! `convergence.csv` (`case,quantity,grid,levels,factor,order,tolerance,source`)
//! lists grid-convergence studies: the steady case on `levels` grids from
//! `grid` ([`refine`]), checked by the observed order of a refinement
//! quantity from the last three grids. `DIR/verification.md` has one table
//! (case, quantity, reference, bigend, error, tolerance, pass; a failing row
//! reads **FAIL**) and a section per study (value per grid, error against
//! the Richardson limit, observed order). `DIR/plots/` gets each quantity
//! checked on several cases against the eccentricity ratio, each study, and
//! for a cycle case with a reference curve `<case>.curve.csv`
//! (`crank_deg,COLUMN`) that `timeseries.csv` column against it. The command
//! exits non-zero when any check fails.

use core::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::case::{Case, GridSize};
use crate::error::Error;
use crate::refine::{Convergence, LEVEL_QUANTITIES, Refinement, refine};
use crate::run::{Outputs, run_case};

/// One check of `references.csv` and its outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Case name (file `<case>.toml` in the folder).
    pub case: String,
    /// The summary key checked.
    pub quantity: String,
    /// The reference value.
    pub reference: f64,
    /// Relative tolerance.
    pub tolerance: f64,
    /// Where the reference comes from.
    pub source: String,
    /// bigend's value (`None` when the case failed or has no such key).
    pub value: Option<f64>,
    /// The case's eccentricity ratio, for the plots.
    pub eccentricity_ratio: Option<f64>,
    /// Why there is no value, if there is none.
    pub problem: Option<String>,
}

impl Check {
    /// Relative error `|bigend − reference| / |reference|`.
    pub fn error(&self) -> Option<f64> {
        self.value
            .map(|v| (v - self.reference).abs() / self.reference.abs())
    }

    /// Whether the check passes.
    pub fn pass(&self) -> bool {
        self.error().is_some_and(|e| e <= self.tolerance)
    }
}

/// A finished verification.
#[derive(Debug, Clone)]
pub struct Verification {
    /// The checks, in the order of `references.csv`, then one per study of
    /// `convergence.csv`.
    pub checks: Vec<Check>,
    /// The grid-convergence studies, in the order of `convergence.csv`.
    pub studies: Vec<Study>,
    /// `verification.md`.
    pub report: PathBuf,
    /// The plots written.
    pub plots: Vec<PathBuf>,
}

/// A grid-convergence study of `convergence.csv`: one steady case of the
/// folder solved by [`refine`] on `levels` grids from `grid`.
#[derive(Debug, Clone)]
pub struct Study {
    /// Case name (file `<case>.toml` in the folder).
    pub case: String,
    /// The studied quantity, a key of [`LEVEL_QUANTITIES`].
    pub quantity: String,
    /// The coarsest grid.
    pub grid: GridSize,
    /// Number of grids.
    pub levels: u32,
    /// Refinement factor between grids.
    pub factor: u32,
    /// The refinement (`None` until it ran, or when it failed: its check
    /// says why).
    pub refinement: Option<Refinement>,
}

impl Study {
    /// The studied quantity per level, coarse to fine, with the
    /// circumferential spacing `360°/Nθ` (empty before the run).
    pub fn values(&self) -> Vec<(f64, f64)> {
        self.refinement.as_ref().map_or_else(Vec::new, |r| {
            r.levels
                .iter()
                .filter_map(|l| Some((360.0 / l.grid[0] as f64, l.quantity(&self.quantity)?)))
                .collect()
        })
    }

    /// The convergence of the three levels ending at `level` (0-based;
    /// `None` below level 2 or beyond the levels run).
    pub fn convergence(&self, level: usize) -> Option<Convergence> {
        let v = self.values();
        (level >= 2 && level < v.len()).then(|| {
            Convergence::of(
                [v[level - 2].1, v[level - 1].1, v[level].1],
                f64::from(self.factor),
            )
        })
    }

    /// The Richardson limit of the last three levels.
    pub fn limit(&self) -> Option<f64> {
        self.convergence(self.values().len().saturating_sub(1))
            .and_then(|c| c.extrapolated)
    }

    /// The study's section of `verification.md`: per grid the value, its
    /// error against the Richardson limit and the observed order of the
    /// three levels ending there.
    fn markdown(&self) -> String {
        let q = &self.quantity;
        let mut t = format!(
            "\n## Grid convergence: {}, {q}\n\n`bigend refine` levels from {}, factor {}. ",
            self.case, self.grid, self.factor
        );
        let Some(r) = &self.refinement else {
            t.push_str("The study failed (see its row above).\n");
            return t;
        };
        let last = self.convergence(r.levels.len().saturating_sub(1));
        let limit = self.limit();
        let _ = writeln!(
            t,
            "Richardson limit of the last three grids {}, observed order {}{}.\n",
            limit.map_or_else(|| "–".to_owned(), sci),
            last.and_then(|c| c.observed_order)
                .map_or_else(|| "–".to_owned(), |p| format!("{p:.3}")),
            if last.is_some_and(|c| c.monotone) {
                " (monotone)"
            } else {
                " (not monotone)"
            }
        );
        let _ = writeln!(
            t,
            "| grid | Δθ [deg] | {q} | error vs Richardson limit | observed order |\n|---|---|---|---|---|"
        );
        for (i, (l, (dtheta, v))) in r.levels.iter().zip(self.values()).enumerate() {
            let _ = writeln!(
                t,
                "| {} x {} | {dtheta:.4} | {} | {} | {} |",
                l.grid[0],
                l.grid[1],
                sci(v),
                limit.map_or_else(
                    || "–".to_owned(),
                    |x| format!("{:.3} %", 100.0 * (v - x).abs() / x.abs())
                ),
                self.convergence(i)
                    .and_then(|c| c.observed_order)
                    .map_or_else(|| "–".to_owned(), |p| format!("{p:.3}"))
            );
        }
        t
    }
}

/// An [`Error::Invalid`] at `line` of `path`.
fn invalid(path: &Path, line: usize, message: String) -> Error {
    Error::Invalid {
        file: path.to_path_buf(),
        key: format!("line {line}"),
        message,
    }
}

/// The data rows of the CSV file `path`, whose header must be `header`:
/// `#` lines and blank lines are skipped, fields are trimmed, and the last
/// field keeps any commas (a free-text source). Each row with its line.
fn read_rows(path: &Path, header: &[&str]) -> Result<Vec<(usize, Vec<String>)>, Error> {
    let text = crate::input::read_text(path, crate::input::DATA_FILE_LIMIT).map_err(|source| {
        Error::Read {
            file: path.to_path_buf(),
            source,
        }
    })?;
    let mut rows = Vec::new();
    let mut seen_header = false;
    for (k, line) in text.lines().enumerate() {
        let line_no = k + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<String> = line
            .splitn(header.len(), ',')
            .map(|f| f.trim().to_owned())
            .collect();
        if !seen_header {
            if fields != header {
                return Err(invalid(
                    path,
                    line_no,
                    format!("header must be `{}`", header.join(",")),
                ));
            }
            seen_header = true;
        } else if fields.len() != header.len() {
            return Err(invalid(
                path,
                line_no,
                format!("{} fields, expected {}", fields.len(), header.len()),
            ));
        } else {
            rows.push((line_no, fields));
        }
    }
    Ok(rows)
}

/// The finite number `s` (the field `what`) at `line` of `path`.
fn number(path: &Path, line: usize, s: &str, what: &str) -> Result<f64, Error> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| invalid(path, line, format!("{what} `{s}` is not a finite number")))
}

/// A reference and its relative tolerance, checked like `references.csv`'s.
fn reference_and_tolerance(
    path: &Path,
    line: usize,
    reference: &str,
    tolerance: &str,
) -> Result<(f64, f64), Error> {
    let reference = number(path, line, reference, "reference")?;
    let tolerance = number(path, line, tolerance, "tolerance")?;
    if reference == 0.0 || tolerance <= 0.0 {
        return Err(invalid(
            path,
            line,
            "reference must be non-zero and tolerance positive (relative)".into(),
        ));
    }
    Ok((reference, tolerance))
}

/// Reads `dir/references.csv`.
fn read_references(dir: &Path) -> Result<Vec<Check>, Error> {
    let path = dir.join("references.csv");
    let rows = read_rows(
        &path,
        &["case", "quantity", "reference", "tolerance", "source"],
    )?;
    rows.into_iter()
        .map(|(line, f)| {
            let (reference, tolerance) = reference_and_tolerance(&path, line, &f[2], &f[3])?;
            Ok(Check {
                case: f[0].clone(),
                quantity: f[1].clone(),
                reference,
                tolerance,
                source: f[4].clone(),
                value: None,
                eccentricity_ratio: None,
                problem: None,
            })
        })
        .collect()
}

/// Reads `dir/convergence.csv` (no studies when there is no such file):
/// the studies and, for each, its check of the observed order (no value yet).
fn read_studies(dir: &Path) -> Result<Vec<(Study, Check)>, Error> {
    let path = dir.join("convergence.csv");
    if !path.exists() {
        return Ok(Vec::new());
    }
    let rows = read_rows(
        &path,
        &[
            "case",
            "quantity",
            "grid",
            "levels",
            "factor",
            "order",
            "tolerance",
            "source",
        ],
    )?;
    rows.into_iter()
        .map(|(line, f)| {
            if !LEVEL_QUANTITIES.contains(&f[1].as_str()) {
                return Err(invalid(
                    &path,
                    line,
                    format!(
                        "quantity `{}` is not a refinement quantity (known: {})",
                        f[1],
                        LEVEL_QUANTITIES.join(", ")
                    ),
                ));
            }
            let grid = f[2]
                .split_once('x')
                .and_then(|(a, b)| Some((a.trim().parse().ok()?, b.trim().parse().ok()?)))
                .map(|(circumferential, axial)| GridSize {
                    circumferential,
                    axial,
                })
                .ok_or_else(|| invalid(&path, line, format!("grid `{}` is not `NθxNz`", f[2])))?;
            let count = |s: &str, what: &str, min: u32| {
                s.parse::<u32>().ok().filter(|&n| n >= min).ok_or_else(|| {
                    invalid(
                        &path,
                        line,
                        format!("{what} `{s}` is not an integer ≥ {min}"),
                    )
                })
            };
            let levels = count(&f[3], "levels", 3)?;
            let factor = count(&f[4], "factor", 2)?;
            let (order, tolerance) = reference_and_tolerance(&path, line, &f[5], &f[6])?;
            let check = Check {
                case: f[0].clone(),
                quantity: format!("observed order of {}", f[1]),
                reference: order,
                tolerance,
                source: f[7].clone(),
                value: None,
                eccentricity_ratio: None,
                problem: None,
            };
            let study = Study {
                case: f[0].clone(),
                quantity: f[1].clone(),
                grid,
                levels,
                factor,
                refinement: None,
            };
            Ok((study, check))
        })
        .collect()
}

/// The numeric columns of the CSV file `path` (header line first, `#`
/// comments): the column names and the rows.
fn read_numbers(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), Error> {
    let text = crate::input::read_text(path, crate::input::DATA_FILE_LIMIT).map_err(|source| {
        Error::Read {
            file: path.to_path_buf(),
            source,
        }
    })?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let names: Vec<String> = lines
        .next()
        .map(|(_, h)| h.split(',').map(|f| f.trim().to_owned()).collect())
        .ok_or_else(|| invalid(path, 1, "no header line".into()))?;
    let rows = lines
        .map(|(line, l)| {
            let row = l
                .split(',')
                .map(|f| number(path, line, f.trim(), "field"))
                .collect::<Result<Vec<f64>, Error>>()?;
            if row.len() == names.len() {
                Ok(row)
            } else {
                Err(invalid(
                    path,
                    line,
                    format!("{} fields, expected {}", row.len(), names.len()),
                ))
            }
        })
        .collect::<Result<_, _>>()?;
    Ok((names, rows))
}

/// The points `(crank_deg, column)` of the CSV file `path`.
fn read_curve(path: &Path, column: &str) -> Result<Vec<(f64, f64)>, Error> {
    let (names, rows) = read_numbers(path)?;
    let find = |name: &str| {
        names.iter().position(|n| n == name).ok_or_else(|| {
            invalid(
                path,
                1,
                format!("no column `{name}` (columns: {})", names.join(",")),
            )
        })
    };
    let (x, y) = (find("crank_deg")?, find(column)?);
    Ok(rows.iter().map(|r| (r[x], r[y])).collect())
}

/// The reference curve `dir/<case>.curve.csv` (header `crank_deg,COLUMN`)
/// against the column of the run's `timeseries.csv` in `run_dir`, as a plot
/// in `plots`; nothing without a curve file.
fn curve_plot(dir: &Path, case: &str, run_dir: &Path, plots: &Path) -> Result<Vec<PathBuf>, Error> {
    let file = dir.join(format!("{case}.curve.csv"));
    if !file.exists() {
        return Ok(Vec::new());
    }
    let (names, rows) = read_numbers(&file)?;
    let [x, column] = names.as_slice() else {
        return Err(invalid(
            &file,
            1,
            "header must be `crank_deg,COLUMN` (a timeseries.csv column)".into(),
        ));
    };
    if x != "crank_deg" {
        return Err(invalid(
            &file,
            1,
            "the first column must be `crank_deg`".into(),
        ));
    }
    let reference: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
    let bigend = read_curve(&run_dir.join("timeseries.csv"), column)?;
    crate::plots::write_curve_plot(plots, case, column, &bigend, &reference)
}

/// Runs the checks of `dir` into `out`.
///
/// # Errors
/// [`Error::Read`] / [`Error::Invalid`] for the references, the studies and
/// the reference curves, [`Error::Write`].
/// Failed checks are not errors here: see [`Check::pass`].
pub fn verify(dir: &Path, out: &Path) -> Result<Verification, Error> {
    let mut checks = read_references(dir)?;
    let (mut studies, study_checks): (Vec<Study>, Vec<Check>) =
        read_studies(dir)?.into_iter().unzip();
    let plot_dir = out.join("plots");
    let mut plots = Vec::new();
    // Each case once, in the order of its first check.
    let mut cases: Vec<String> = Vec::new();
    for c in &checks {
        if !cases.contains(&c.case) {
            cases.push(c.case.clone());
        }
    }
    for name in &cases {
        let file = dir.join(format!("{name}.toml"));
        let run_dir = out.join(name);
        let result = Case::load(&file).and_then(|case| {
            run_case(
                &case,
                &file,
                &run_dir,
                Outputs {
                    plots: false,
                    vtk: false,
                },
                "",
            )
            .and_then(|mut ran| ran.stopped.take().map_or(Ok(ran), Err))
        });
        for check in checks.iter_mut().filter(|c| &c.case == name) {
            match &result {
                Ok(ran) => {
                    check.value = ran.summary[&check.quantity].as_f64();
                    check.eccentricity_ratio = ran.summary["eccentricity_ratio"].as_f64();
                    if check.value.is_none() {
                        check.problem =
                            Some(format!("no number `{}` in summary.json", check.quantity));
                    }
                }
                Err(e) => check.problem = Some(e.to_string()),
            }
        }
        if result.is_ok() {
            plots.extend(curve_plot(dir, name, &run_dir, &plot_dir)?);
        }
    }
    for (study, mut check) in studies.iter_mut().zip(study_checks) {
        let file = dir.join(format!("{}.toml", study.case));
        let result = Case::load(&file).and_then(|mut case| {
            case.grid = study.grid;
            refine(&case, &file, study.levels, study.factor, |_| {})
        });
        match result {
            Ok(r) => {
                study.refinement = Some(r);
                check.value = study
                    .convergence(study.levels as usize - 1)
                    .and_then(|c| c.observed_order);
                if check.value.is_none() {
                    check.problem = Some("no observed order (a difference is zero)".into());
                }
                plots.extend(crate::plots::write_convergence_plot(&plot_dir, study)?);
            }
            Err(e) => check.problem = Some(e.to_string()),
        }
        checks.push(check);
    }
    crate::report::create_dir(out)?;
    let report = out.join("verification.md");
    crate::atomic::write_bytes(&report, markdown(&checks, &studies).as_bytes())?;
    plots.extend(crate::plots::write_verification_plots(&plot_dir, &checks)?);
    Ok(Verification {
        checks,
        studies,
        report,
        plots,
    })
}

/// A number as the report writes it.
fn sci(v: f64) -> String {
    format!("{v:.6e}")
}

/// The report: the table of checks, a section per grid-convergence study,
/// the sources.
pub fn markdown(checks: &[Check], studies: &[Study]) -> String {
    let failed = checks.iter().filter(|c| !c.pass()).count();
    let mut t = format!(
        "# bigend verification\n\n{} of {} checks pass{}.\n\n| case | quantity | reference | bigend | error | tolerance | pass |\n|---|---|---|---|---|---|---|\n",
        checks.len() - failed,
        checks.len(),
        if failed == 0 {
            String::new()
        } else {
            format!(", {failed} **FAIL**")
        }
    );
    for c in checks {
        let _ = writeln!(
            t,
            "| {} | {} | {} | {} | {} | {:.1} % | {} |",
            c.case,
            c.quantity,
            sci(c.reference),
            c.value.map_or_else(|| "–".to_owned(), sci),
            c.error()
                .map_or_else(|| "–".to_owned(), |e| format!("{:.2} %", e * 100.0)),
            c.tolerance * 100.0,
            if c.pass() {
                "yes".to_owned()
            } else {
                format!(
                    "**FAIL**{}",
                    c.problem
                        .as_ref()
                        .map_or(String::new(), |p| format!(" ({p})"))
                )
            }
        );
    }
    for s in studies {
        t.push_str(&s.markdown());
    }
    t.push_str("\nSources:\n\n");
    let mut sources: Vec<&str> = checks.iter().map(|c| c.source.as_str()).collect();
    sources.sort_unstable();
    sources.dedup();
    for s in sources {
        let _ = writeln!(t, "- {s}");
    }
    t
}
