//! Bad inputs of cycle cases (`case.kind = "cycle"`): the `[engine]`,
//! `[load]` and `[cycle]` tables, the CSV curves and the supply holes. Each
//! is rejected by `bigend run` with the one-line error of `bad_input`, before
//! any run. A valid cycle case runs and writes its outputs.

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

/// A coarse run of the valid case (4° steps, at most 3 cycles): exit 0,
/// one time-series row per step, the pressure maps on the grid, and the
/// summary figures of the issue, all finite.
#[test]
fn valid_cycle_case_runs_and_writes_its_outputs() {
    let dir = TempDir::new("cycle-ok");
    let text = cycle_with("step_deg = 1.0", "step_deg = 4.0\nmax_cycles = 3");
    let file = dir.write("cycle-ok.toml", &text);
    dir.write("cycle-pressure.csv", PRESSURE);
    let out_dir = dir.path().join("out");
    let out = bigend_to(&["run", &file.display().to_string()], &out_dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let series = std::fs::read_to_string(out_dir.join("timeseries.csv")).expect("timeseries");
    let mut lines = series.lines();
    let header = lines.next().expect("header");
    assert!(header.starts_with("crank_deg,wx_n,wy_n,ex_m,ey_m,eccentricity_ratio,min_film_m"));
    assert!(
        header.ends_with("cavitated_fraction,newton_iterations,max_deflection_m"),
        "{header}"
    );
    assert_eq!(lines.count(), 180, "one row per 4° step");
    let maps = std::fs::read_to_string(out_dir.join("pressure_mean.csv")).expect("maps");
    assert_eq!(maps.lines().count(), 1 + 48 * 9);
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out_dir.join("summary.json")).expect("summary"),
    )
    .expect("json");
    for key in [
        "min_film_m",
        "min_film_crank_deg",
        "max_pressure_pa",
        "max_pressure_crank_deg",
        "max_asperity_pressure_pa",
        "max_asperity_pressure_crank_deg",
        "mean_friction_power_w",
        "max_friction_power_w",
        "cycles_run",
        "periodicity_error",
        "total_newton_iterations",
        "wall_time_s",
    ] {
        let v = summary[key].as_f64().unwrap_or(f64::NAN);
        assert!(v.is_finite(), "{key}: {}", summary[key]);
    }
    assert!(summary["min_film_m"].as_f64().unwrap() > 0.0);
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

/// A step that cannot converge (one Newton iteration allowed) is halved
/// `cycle.max_step_halvings` times, then the run stops with one error line
/// naming the case key, the crank angle, the cycle, the iterations and the
/// residual. It failed at the first step: the summary says so, with no
/// figures, the time series has its header only, and there are no plots.
#[test]
fn failed_step_names_the_crank_angle() {
    let dir = TempDir::new("cycle-fail");
    let text = cycle_with("step_deg = 1.0", "step_deg = 4.0\nmax_step_halvings = 2")
        .replace("[model]", "[solver]\nmax_iterations = 1\n[model]");
    let file = dir.write("cycle-fail.toml", &text);
    dir.write("cycle-pressure.csv", PRESSURE);
    let file_s = file.display().to_string();
    let out_dir = dir.path().join("out");
    let out = bigend_to(&["run", &file_s], &out_dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    let line = stderr.trim_end();
    assert!(
        line.starts_with(&format!(
            "error: {file_s}: cycle at crank angle 4.000° (cycle 1): "
        )),
        "{line}"
    );
    assert!(line.contains("did not converge in"), "{line}");
    assert!(line.contains("(residual "), "{line}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["status"], "failed");
    assert_eq!(summary["stopped_at_crank_deg"], 4.0);
    assert_eq!(summary["steps_completed"], 0);
    assert!(summary["min_film_m"].is_null(), "no figure without a step");
    let series = std::fs::read_to_string(out_dir.join("timeseries.csv")).unwrap();
    assert_eq!(series.lines().count(), 1, "the header only");
    assert!(!out_dir.join("moft.png").exists());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("none: no step of the last cycle was committed"),
        "{stdout}"
    );
}

/// `bigend compare` runs cycle cases: both formulations on the coarse case
/// agree on the cycle figures to the solver tolerance (same discretisation;
/// 1e-6 relative leaves room for the load-balance tolerance 1e-9 over 540
/// steps), and each run writes its time series.
#[test]
fn compare_runs_cycle_cases() {
    let dir = TempDir::new("cycle-compare");
    let text = cycle_with("step_deg = 1.0", "step_deg = 4.0\nmax_cycles = 3");
    let file = dir.write("cycle-compare.toml", &text);
    dir.write("cycle-pressure.csv", PRESSURE);
    let out_dir = dir.path().join("out");
    let out = bigend_to(
        &[
            "compare",
            &file.display().to_string(),
            "--cavitation",
            "complementarity,p-theta",
        ],
        &out_dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(out_dir.join("comparison.json")).expect("comparison");
    let c: serde_json::Value = serde_json::from_str(&text).expect("json");
    for key in ["min_film_m", "max_pressure_pa", "mean_friction_power_w"] {
        let rel = c["differences"][key][0]["rel"].as_f64().expect(key);
        assert!(rel.abs() < 1e-6, "{key}: {rel}");
    }
    assert!(out_dir.join("p-theta/timeseries.csv").exists());
}
