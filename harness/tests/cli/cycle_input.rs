//! Bad inputs of cycle cases (`case.kind = "cycle"`): the `[engine]`,
//! `[load]` and `[cycle]` tables, the CSV curves and the supply holes. Each
//! is rejected by `bigend run` with the one-line error of `bad_input`, before
//! any run; a valid cycle case is refused as not runnable yet.

use super::TempDir;
use super::bad_input::check_error;
use super::bigend_to;

/// A valid cycle case (`tests/data/cycle-case.toml`); its pressure curve is
/// `cycle-pressure.csv` beside it.
const CYCLE: &str = include_str!("../data/cycle-case.toml");
/// The valid pressure curve of [`CYCLE`].
const PRESSURE: &str = include_str!("../data/cycle-pressure.csv");

/// `CYCLE` with `from` replaced by `to`.
fn cycle_with(from: &str, to: &str) -> String {
    assert!(CYCLE.contains(from), "{from}");
    CYCLE.replacen(from, to, 1)
}

/// Runs `bigend run` on the case `text` with the pressure curve `csv` (none
/// if `None`) beside it and checks the error contract at `key` (after the
/// file) with a message containing `what`; returns the stderr line.
fn rejects(label: &str, text: &str, csv: Option<&str>, key: &str, what: &str) -> String {
    let dir = TempDir::new(label);
    let file = dir.write(&format!("{label}.toml"), text);
    if let Some(csv) = csv {
        dir.write("cycle-pressure.csv", csv);
    }
    let file_s = file.display().to_string();
    let out = bigend_to(&["run", &file_s], &dir.path().join("out"));
    check_error(&out, &file_s, key, what)
}

#[test]
fn valid_cycle_case_is_not_runnable_yet() {
    rejects(
        "cycle-ok",
        CYCLE,
        Some(PRESSURE),
        "case.kind: ",
        "cycle runs are not implemented in this build",
    );
}

#[test]
fn pressure_curve_not_covering_the_cycle() {
    let csv = "crank_deg,pressure_pa\n0,0\n90,1e5\n180,0\n360,5e6\n";
    let line = rejects(
        "short",
        CYCLE,
        Some(csv),
        "load.cylinder_pressure: ",
        "must cover the 720° cycle",
    );
    assert!(
        line.contains("cycle-pressure.csv: the crank angles span 360°"),
        "{line}"
    );
}

#[test]
fn non_monotonic_crank_angles() {
    let csv = "crank_deg,pressure_pa\n0,0\n180,0\n170,1e5\n360,5e6\n540,0\n";
    let line = rejects(
        "order",
        CYCLE,
        Some(csv),
        "load.cylinder_pressure: ",
        "cycle-pressure.csv line 4: crank angles must increase (170 after 180)",
    );
    assert!(line.ends_with("(170 after 180)"), "{line}");
}

#[test]
fn negative_pressure() {
    let csv = "crank_deg,pressure_pa\n0,0\n180,-1\n360,5e6\n540,0\n";
    rejects(
        "neg-p",
        CYCLE,
        Some(csv),
        "load.cylinder_pressure: ",
        "line 3: pressure_pa must be non-negative",
    );
}

#[test]
fn bad_csv_header() {
    let csv = "angle,pressure_pa\n0,0\n180,0\n360,5e6\n540,0\n";
    rejects(
        "header",
        CYCLE,
        Some(csv),
        "load.cylinder_pressure: ",
        "line 1: header must be crank_deg,pressure_pa, got angle,pressure_pa",
    );
}

#[test]
fn missing_csv() {
    rejects(
        "no-csv",
        CYCLE,
        None,
        "load.cylinder_pressure: ",
        "cycle-pressure.csv: cannot read: ",
    );
}

#[test]
fn negative_mass() {
    let t = cycle_with("reciprocating_mass = 0.5", "reciprocating_mass = -0.5");
    rejects(
        "neg-mass",
        &t,
        Some(PRESSURE),
        "engine.reciprocating_mass: ",
        "must be non-negative, got -0.5",
    );
}

#[test]
fn negative_speed() {
    let t = cycle_with("speed_rpm = 6000.0", "speed_rpm = -6000.0");
    rejects(
        "neg-speed",
        &t,
        Some(PRESSURE),
        "engine.speed_rpm: ",
        "must be positive, got -6000",
    );
}

#[test]
fn rod_not_longer_than_the_crank() {
    let t = cycle_with("rod_length = 0.14", "rod_length = 0.04");
    rejects(
        "lambda",
        &t,
        Some(PRESSURE),
        "engine.rod_length: ",
        "must be longer than engine.crank_radius",
    );
}

#[test]
fn step_not_dividing_the_cycle() {
    let t = cycle_with("step_deg = 1.0", "step_deg = 0.7");
    rejects(
        "step",
        &t,
        Some(PRESSURE),
        "cycle.step_deg: ",
        "must divide the 720° cycle",
    );
}

#[test]
fn oil_hole_off_the_bearing() {
    // |z| + d/2 = 0.009 + 0.002 > L/2 = 0.01.
    let t = cycle_with("diameter = 0.004", "diameter = 0.004\nz = 0.009");
    rejects(
        "off",
        &t,
        Some(PRESSURE),
        "supply[0].z: ",
        "the hole must lie on the bearing",
    );
}

#[test]
fn steady_table_in_a_cycle_case() {
    let t = format!("{CYCLE}[steady]\nspeed_rpm = 3000\neccentricity_ratio = 0.5\n");
    rejects(
        "steady-in-cycle",
        &t,
        Some(PRESSURE),
        "steady: ",
        "only applies to case.kind = \"steady\"",
    );
}
