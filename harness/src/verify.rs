//! `bigend verify`: the reference cases of a folder (default
//! `fixtures/verification/`) against their published or closed-form values.
//!
//! The folder's `references.csv` (`case,quantity,reference,tolerance,source`,
//! `#` lines are comments) lists the checks: `quantity` is a key of the
//! case's `summary.json`, `tolerance` relative. Every case named there runs
//! as `bigend run` would (no plots) into `DIR/<case>/`; a case that fails
//! to run fails its checks. `DIR/verification.md` has one table (case,
//! quantity, reference, bigend, error, tolerance, pass; a failing row reads
//! **FAIL**), and `DIR/plots/` each quantity checked on several cases,
//! bigend and reference against the eccentricity ratio. The command exits
//! non-zero when any check fails.

use core::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::case::Case;
use crate::error::Error;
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
    /// The checks, in the order of `references.csv`.
    pub checks: Vec<Check>,
    /// `verification.md`.
    pub report: PathBuf,
    /// The plots written.
    pub plots: Vec<PathBuf>,
}

/// Reads `dir/references.csv`.
fn read_references(dir: &Path) -> Result<Vec<Check>, Error> {
    let path = dir.join("references.csv");
    let text = crate::input::read_text(&path, crate::input::DATA_FILE_LIMIT).map_err(|source| {
        Error::Read {
            file: path.clone(),
            source,
        }
    })?;
    let bad = |line: usize, message: String| Error::Invalid {
        file: path.clone(),
        key: format!("line {line}"),
        message,
    };
    let mut checks = Vec::new();
    let mut header = false;
    for (k, line) in text.lines().enumerate() {
        let line_no = k + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.splitn(5, ',').map(str::trim).collect();
        if !header {
            if fields != ["case", "quantity", "reference", "tolerance", "source"] {
                return Err(bad(
                    line_no,
                    "header must be `case,quantity,reference,tolerance,source`".into(),
                ));
            }
            header = true;
            continue;
        }
        if fields.len() != 5 {
            return Err(bad(line_no, format!("{} fields, expected 5", fields.len())));
        }
        let number = |s: &str, what: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(line_no, format!("{what} `{s}` is not a finite number")))
        };
        let reference = number(fields[2], "reference")?;
        let tolerance = number(fields[3], "tolerance")?;
        if reference == 0.0 || tolerance <= 0.0 {
            return Err(bad(
                line_no,
                "reference must be non-zero and tolerance positive (relative)".into(),
            ));
        }
        checks.push(Check {
            case: fields[0].to_owned(),
            quantity: fields[1].to_owned(),
            reference,
            tolerance,
            source: fields[4].to_owned(),
            value: None,
            eccentricity_ratio: None,
            problem: None,
        });
    }
    Ok(checks)
}

/// Runs the checks of `dir` into `out`.
///
/// # Errors
/// [`Error::Read`] / [`Error::Invalid`] for the references, [`Error::Write`].
/// Failed checks are not errors here: see [`Check::pass`].
pub fn verify(dir: &Path, out: &Path) -> Result<Verification, Error> {
    let mut checks = read_references(dir)?;
    // Each case once, in the order of its first check.
    let mut cases: Vec<String> = Vec::new();
    for c in &checks {
        if !cases.contains(&c.case) {
            cases.push(c.case.clone());
        }
    }
    for name in &cases {
        let file = dir.join(format!("{name}.toml"));
        let result = Case::load(&file).and_then(|case| {
            run_case(
                &case,
                &file,
                &out.join(name),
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
    }
    crate::report::create_dir(out)?;
    let report = out.join("verification.md");
    crate::atomic::write_bytes(&report, markdown(&checks).as_bytes())?;
    let plots = crate::plots::write_verification_plots(&out.join("plots"), &checks)?;
    Ok(Verification {
        checks,
        report,
        plots,
    })
}

/// The report.
pub fn markdown(checks: &[Check]) -> String {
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
            "| {} | {} | {:.6e} | {} | {} | {:.1} % | {} |",
            c.case,
            c.quantity,
            c.reference,
            c.value
                .map_or_else(|| "–".to_owned(), |v| format!("{v:.6e}")),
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
    t.push_str("\nSources:\n\n");
    let mut sources: Vec<&str> = checks.iter().map(|c| c.source.as_str()).collect();
    sources.sort_unstable();
    sources.dedup();
    for s in sources {
        let _ = writeln!(t, "- {s}");
    }
    t
}
