//! Valid cases run: each either converges, with its residuals within the
//! case's tolerances and every number it writes finite, or fails with a
//! typed solver error (non-convergence, film collapse, the load balance at
//! the wall, a singular Newton system) on one line naming the case file and
//! key. A validated case never meets the kernel's input checks.

use std::path::Path;

use bigend_harness::Error;
use bigend_harness::case::Case;
use bigend_harness::run::{Outputs, Ran, run_case};
use bigend_harness::solve::SolveError;
use bigend_kernel::KernelError;
use proptest::prelude::*;
use serde_json::Value;

use crate::cases::{CaseFiles, cycle_case, steady_case};
use crate::{one_line, scratch};

/// Summary keys that are `null` by design (no load, one cycle, no contact).
const NULLABLE: &[&str] = &[
    "asperity_load_share",
    "friction_coefficient",
    "periodicity_error",
];

/// Every number of `v` is finite: serde writes NaN and infinities as
/// `null`, so a `null` outside [`NULLABLE`] is a non-finite output.
fn check_json(v: &Value, at: &str) -> Result<(), TestCaseError> {
    match v {
        Value::Null => prop_assert!(
            NULLABLE.iter().any(|k| at.ends_with(k)),
            "summary.json {at} is null"
        ),
        Value::Number(n) => prop_assert!(n.as_f64().is_some_and(f64::is_finite), "{at} = {n}"),
        Value::Array(items) => {
            for (i, x) in items.iter().enumerate() {
                check_json(x, &format!("{at}[{i}]"))?;
            }
        }
        Value::Object(map) => {
            for (k, x) in map {
                check_json(x, &format!("{at}.{k}"))?;
            }
        }
        Value::Bool(_) | Value::String(_) => {}
    }
    Ok(())
}

/// Every field of every row of the CSV `path` that is not a word is a finite number.
fn check_csv(path: &Path) -> Result<(), TestCaseError> {
    let text = std::fs::read_to_string(path).expect("written CSV");
    for (line, row) in text.lines().enumerate().skip(1) {
        for field in row.split(',') {
            if field.starts_with(|c: char| c.is_ascii_alphabetic()) && !field.contains("inf") {
                // A word column (the shell) is no number; NaN and inf are caught below.
                if !field.eq_ignore_ascii_case("nan") {
                    continue;
                }
            }
            let x: f64 = field.parse().map_err(|_| {
                TestCaseError::fail(format!("{} line {}: {field:?}", path.display(), line + 1))
            })?;
            prop_assert!(
                x.is_finite(),
                "{} line {}: {field}",
                path.display(),
                line + 1
            );
        }
    }
    Ok(())
}

/// A steady run's residuals against the case's tolerances.
fn check_residuals(case: &Case, summary: &Value) -> Result<(), TestCaseError> {
    let tol = case.solver.tolerance;
    let number = |k: &str| summary[k].as_f64().unwrap_or(f64::NAN);
    prop_assert!(
        number("mass_residual") <= tol,
        "mass residual {}",
        summary["mass_residual"]
    );
    prop_assert!(
        number("complementarity_residual") <= tol,
        "complementarity residual {}",
        summary["complementarity_residual"]
    );
    if let Some(steady) = case.steady
        && let bigend_harness::case::SteadyTarget::Load { load_n } = steady.target
    {
        // |W − W_target| ≤ max(load_tolerance |W_target|, 10 tol p_ref L D).
        let target = load_n[0].hypot(load_n[1]);
        let b = &case.bearing;
        let rc = 0.5 * b.diameter / b.operating_clearance();
        let p_ref = case.viscosity * steady.omega().abs() * rc * rc;
        let allowed =
            (case.solver.load_tolerance * target).max(10.0 * tol * p_ref * b.length * b.diameter);
        let off = number("load_residual") * target;
        prop_assert!(
            off <= allowed * (1.0 + 1e-9),
            "load off by {off} N, allowed {allowed} N"
        );
    }
    Ok(())
}

/// A failed run's error is one line at the case file, of a typed solver failure.
fn check_failure(e: &Error, path: &Path) -> Result<(), TestCaseError> {
    let line = one_line(e);
    prop_assert!(!line.contains('\n'), "{line:?}");
    prop_assert!(line.starts_with(&format!("{}: ", path.display())), "{line}");
    let Error::Solve { source, .. } = e else {
        return Err(TestCaseError::fail(format!("not a solver failure: {line}")));
    };
    let typed = matches!(
        source,
        SolveError::WallReached { .. }
            | SolveError::Kernel(
                KernelError::NotConverged { .. }
                    | KernelError::FilmCollapse { .. }
                    | KernelError::Linear(_)
            )
    );
    prop_assert!(typed, "a valid case failed with {line}");
    Ok(())
}

/// Runs `c` from disk and checks the run (module docs).
fn check_run(c: &CaseFiles) -> Result<(), TestCaseError> {
    let dir = scratch("runs");
    let path = c.write(&dir);
    let case = Case::load(&path).map_err(|e| TestCaseError::fail(one_line(&e)))?;
    let outputs = Outputs {
        plots: false,
        vtk: false,
    };
    let result = match run_case(&case, &path, &dir.join("out"), outputs, "") {
        // A cycle that stopped at a step wrote marked partial outputs.
        Ok(Ran {
            stopped: Some(e), ..
        }) => check_failure(&e, &path),
        Ok(ran) => check_json(&ran.summary, "").and_then(|()| {
            if case.steady.is_some() {
                check_residuals(&case, &ran.summary)?;
            }
            ran.paths
                .iter()
                .filter(|p| p.extension().is_some_and(|e| e == "csv"))
                .try_for_each(|p| check_csv(p))
        }),
        Err(e) => check_failure(&e, &path),
    };
    let _ = std::fs::remove_dir_all(&dir);
    result.map_err(|e| TestCaseError::fail(format!("{e}\n{}", c.toml())))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_valid_steady_case_converges_or_fails_typed(c in steady_case()) {
        check_run(&c)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn a_valid_cycle_case_runs_or_fails_typed(c in cycle_case()) {
        check_run(&c)?;
    }
}
