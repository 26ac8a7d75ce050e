//! Bad case files: one `error: <file>: <key path>: …` line on stderr, a
//! non-zero exit status, no panic, nothing on stdout.

use super::{BASE, GT_SURFACE, TempDir, base_with, bigend, bigend_to, on_grid, with_contact};

/// Runs `bigend run` on `text` and checks the error contract; returns the stderr line.
fn rejects(label: &str, text: &str, key: &str, what: &str) -> String {
    rejected_run(label, text, key, what).1
}

/// [`rejects`], returning the path of the case file too.
fn rejected_run(label: &str, text: &str, key: &str, what: &str) -> (String, String) {
    let dir = TempDir::new(label);
    let file = dir.write(&format!("{label}.toml"), text);
    let file_s = file.display().to_string();
    let out = bigend_to(&["run", &file_s], &dir.path().join("out"));
    let line = check_error(&out, &file_s, key, what);
    (file_s, line)
}

/// Checks the error contract on the output `out` of a `bigend` run on
/// `file`: failure, one `error: <file>: <key>…` line containing `what` on
/// stderr, nothing on stdout; returns the line.
pub(super) fn check_error(out: &std::process::Output, file: &str, key: &str, what: &str) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !out.status.success(),
        "exit status {:?}, stderr {stderr}",
        out.status
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "not one line: {stderr:?}");
    assert!(stderr.ends_with('\n'));
    let line = stderr.trim_end();
    assert!(line.starts_with("error: "), "{line}");
    let expected_start = format!("error: {file}: {key}");
    assert!(
        line.starts_with(&expected_start),
        "{line:?} does not start with {expected_start:?}"
    );
    assert!(line.contains(what), "{line:?} does not contain {what:?}");
    assert!(
        out.stdout.is_empty(),
        "stdout: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    line.to_owned()
}

#[test]
fn zero_clearance() {
    let t = base_with("radial_clearance = 50e-6", "radial_clearance = 0.0");
    rejects(
        "zero-clearance",
        &t,
        "bearing.radial_clearance: ",
        "must be positive, got 0",
    );
}

#[test]
fn negative_clearance() {
    let t = base_with("radial_clearance = 50e-6", "radial_clearance = -5e-5");
    let line = rejects(
        "negative-clearance",
        &t,
        "bearing.radial_clearance: ",
        "must be positive",
    );
    assert!(
        line.ends_with("bearing.radial_clearance: must be positive, got -5e-05"),
        "{line}"
    );
}

#[test]
fn eccentricity_one() {
    let t = base_with("eccentricity_ratio = 0.6", "eccentricity_ratio = 1.0");
    rejects(
        "eps-1",
        &t,
        "steady.eccentricity_ratio: ",
        "must be less than 1",
    );
}

#[test]
fn eccentricity_above_one() {
    let t = base_with("eccentricity_ratio = 0.6", "eccentricity_ratio = 1.5");
    rejects("eps-1.5", &t, "steady.eccentricity_ratio: ", "got 1.5");
}

#[test]
fn grid_too_coarse_circumferentially() {
    let t = base_with("circumferential = 120", "circumferential = 4");
    rejects(
        "grid-4x40",
        &t,
        "grid.circumferential: ",
        "must be at least 8, got 4",
    );
}

#[test]
fn grid_too_coarse_axially() {
    let t = base_with("axial = 40", "axial = 2");
    rejects("axial-2", &t, "grid.axial: ", "must be at least 3, got 2");
}

#[test]
fn unknown_formulation() {
    let t = base_with("cavitation = \"complementarity\"", "cavitation = \"foo\"");
    let line = rejects(
        "formulation",
        &t,
        "model.cavitation: ",
        "unknown formulation",
    );
    assert!(
        line.ends_with(
            "model.cavitation: unknown formulation \"foo\" (known: complementarity, p-theta)"
        ),
        "{line}"
    );
}

#[test]
fn missing_viscosity() {
    let t = base_with("viscosity = 0.01\n", "");
    let line = rejects(
        "no-viscosity",
        &t,
        "lubricant.viscosity: ",
        "missing required key",
    );
    assert!(
        line.ends_with("lubricant.viscosity: missing required key"),
        "{line}"
    );
}

#[test]
fn missing_grid_table() {
    let t = base_with("[grid]\ncircumferential = 120\naxial = 40\n", "");
    let line = rejects("no-grid", &t, "grid: ", "missing required table");
    assert!(
        line.ends_with("no-grid.toml: grid: missing required table"),
        "{line}"
    );
}

#[test]
fn nan_viscosity() {
    let t = base_with("viscosity = 0.01", "viscosity = nan");
    rejects(
        "nan-viscosity",
        &t,
        "lubricant.viscosity: ",
        "must be a finite number, got nan",
    );
}

#[test]
fn infinite_diameter() {
    let t = base_with("diameter = 0.05", "diameter = inf");
    rejects("inf-diameter", &t, "bearing.diameter: ", "finite");
}

#[test]
fn unknown_key() {
    let t = base_with("viscosity = 0.01", "viscosty = 0.01");
    rejects("typo", &t, "lubricant.viscosty: ", "unknown key");
}

#[test]
fn unknown_table() {
    let t = format!("{BASE}[bearings]\nx = 1\n");
    rejects("typo-table", &t, "bearings: ", "unknown key");
}

#[test]
fn hole_without_diameter() {
    let t = base_with("kind = \"axial-groove\"", "kind = \"hole\"");
    rejects("hole", &t, "supply[0].diameter: ", "missing required key");
}

#[test]
fn wrong_type() {
    let t = base_with("axial = 40", "axial = \"forty\"");
    rejects("wrong-type", &t, "grid.axial: ", "invalid type");
}

#[test]
fn unsupported_kind() {
    let t = base_with("kind = \"steady\"", "kind = \"transient\"");
    rejects("kind", &t, "case.kind: ", "not supported yet");
}

#[test]
fn toml_syntax_error() {
    let t = base_with("viscosity = 0.01", "viscosity = = 0.01");
    rejects("syntax", &t, "line 9, column", "invalid TOML");
}

#[test]
fn both_position_and_load() {
    let t = base_with(
        "eccentricity_ratio = 0.6",
        "eccentricity_ratio = 0.6\nload_n = [1000.0, 0.0]",
    );
    rejects("both", &t, "steady.load_n: ", "together");
}

#[test]
fn unreadable_file() {
    let dir = TempDir::new("missing");
    let file = dir.path().join("does-not-exist.toml");
    let file_s = file.display().to_string();
    let out = bigend(&["run", &file_s], Some(dir.path()));
    check_error(&out, &file_s, "cannot read: ", "");
    // A folder is not a readable case file either.
    let dir_s = dir.path().display().to_string();
    let out = bigend(&["refine", &dir_s], Some(dir.path()));
    check_error(&out, &dir_s, "cannot read: ", "");
}

#[test]
fn refine_reports_bad_input_the_same_way() {
    let dir = TempDir::new("refine-bad");
    let t = base_with("radial_clearance = 50e-6", "radial_clearance = -5e-5");
    let file_s = dir.write("c.toml", &t).display().to_string();
    let out = bigend_to(&["refine", &file_s], dir.path());
    check_error(
        &out,
        &file_s,
        "bearing.radial_clearance: ",
        "must be positive",
    );
}

#[test]
fn unwritable_output_folder() {
    let dir = TempDir::new("unwritable");
    let file = dir.write("c.toml", &on_grid(BASE, 16, 5));
    // The output "folder" is below a regular file.
    let blocker = dir.write("blocker", "");
    let out_dir = blocker.join("sub");
    let out = bigend_to(&["run", &file.display().to_string()], &out_dir);
    check_error(&out, &out_dir.display().to_string(), "cannot write: ", "");
}

#[test]
fn load_too_large_for_the_bearing() {
    let t = on_grid(
        &base_with("eccentricity_ratio = 0.6", "load_n = [1e7, 0.0]"),
        16,
        5,
    );
    // The kernel either reaches the wall or stalls, depending on the grid:
    // pin the contract, not the failure mode.
    rejects("huge-load", &t, "steady.load_n: ", "");
}

#[test]
fn no_supply() {
    let start = BASE.find("[[supply]]").unwrap_or(BASE.len());
    rejects(
        "no-supply",
        &BASE[..start],
        "supply: ",
        "at least one [[supply]]",
    );
}

/// `GT_SURFACE` with `from` replaced by `to`, in a Greenwood–Tripp case.
fn gt_with(from: &str, to: &str) -> String {
    assert!(GT_SURFACE.contains(from), "{from}");
    with_contact("greenwood-tripp", &GT_SURFACE.replacen(from, to, 1))
}

#[test]
fn bad_surface_keys() {
    let cases = [
        (
            with_contact("rough", ""),
            "model.asperity: ",
            "unknown asperity model \"rough\" (known: none, greenwood-tripp, linear)",
        ),
        (
            with_contact("greenwood-tripp", ""),
            "surface: ",
            "missing required table (model.asperity = \"greenwood-tripp\")",
        ),
        (
            gt_with("asperity_radius = 10e-6\n", ""),
            "surface.asperity_radius: ",
            "missing required key",
        ),
        (
            gt_with("roughness = 1.2e-6", "roughness = -1.2e-6"),
            "surface.roughness: ",
            "must be positive, got -1.2e-06",
        ),
        (
            gt_with(
                "roughness_parameter = 0.05",
                "roughness_parameter = 0.05\nasperity_density = 4e9",
            ),
            "surface.roughness_parameter: ",
            "cannot be given together with surface.asperity_density",
        ),
        (
            gt_with("roughness_parameter = 0.05\n", ""),
            "surface.asperity_density: ",
            "missing required key (or give surface.roughness_parameter",
        ),
        (
            gt_with("poisson_ratio_bore = 0.3", "poisson_ratio_bore = 0.5"),
            "surface.poisson_ratio_bore: ",
            "must be in [0, 0.5), got 0.5",
        ),
        (
            gt_with(
                "elastic_modulus_journal = 210e9",
                "elastic_modulus_journal = nan",
            ),
            "surface.elastic_modulus_journal: ",
            "must be a finite number, got nan",
        ),
        (
            gt_with(
                "roughness = 1.2e-6",
                "roughness = 1.2e-6\npattern_ratio = -1",
            ),
            "surface.pattern_ratio: ",
            "must be positive",
        ),
        (
            gt_with("roughness = 1.2e-6", "roughness = 1.2e-6\nf52 = \"fit\""),
            "surface.f52: ",
            "unknown F_5/2 evaluation \"fit\" (known: exact, seed-fit)",
        ),
        (
            gt_with(
                "roughness = 1.2e-6",
                "roughness = 1.2e-6\ncontact_stiffness = 1e15",
            ),
            "surface.contact_stiffness: ",
            "only applies with model.asperity = \"linear\"",
        ),
        (
            gt_with(
                "roughness = 1.2e-6",
                "roughness = 1.2e-6\nboundary_friction = -0.1",
            ),
            "surface.boundary_friction: ",
            "must be non-negative",
        ),
        (
            gt_with(
                "roughness = 1.2e-6",
                "roughness = 1.2e-6\ncavitated_shear = \"none\"",
            ),
            "surface.cavitated_shear: ",
            "unknown cavitated shear \"none\" (known: content, full-film)",
        ),
        (
            with_contact("linear", "[surface]\ncontact_threshold = 4e-6\n"),
            "surface.contact_stiffness: ",
            "missing required key",
        ),
        (
            with_contact(
                "linear",
                "[surface]\ncontact_stiffness = 1e15\ncontact_threshold = -4e-6\n",
            ),
            "surface.contact_threshold: ",
            "must be non-negative",
        ),
        (
            with_contact(
                "linear",
                "[surface]\ncontact_stiffness = 1e15\nasperity_radius = 1e-5\n",
            ),
            "surface.asperity_radius: ",
            "only applies with model.asperity = \"greenwood-tripp\"",
        ),
        (
            format!("{BASE}[surface]\nboundary_friction = 0.1\n"),
            "surface.boundary_friction: ",
            "only applies with model.asperity = \"greenwood-tripp\" or \"linear\"",
        ),
        (
            format!("{BASE}[surface]\nsigma = 1e-6\n"),
            "surface.sigma: ",
            "unknown key",
        ),
    ];
    for (i, (text, key, what)) in cases.iter().enumerate() {
        rejects(&format!("surface-{i}"), text, key, what);
    }
}

/// `BASE` with `model.flow_factors = model` and the `[surface]` table
/// `surface` appended (smooth surfaces: no asperity model).
fn with_flow_factors(model: &str, surface: &str) -> String {
    let base = base_with(
        "cavitation = \"complementarity\"",
        &format!("cavitation = \"complementarity\"\nflow_factors = \"{model}\""),
    );
    format!("{base}{surface}")
}

#[test]
fn bad_flow_factor_keys() {
    let gt_plus = |extra: &str| with_contact("greenwood-tripp", &format!("{GT_SURFACE}{extra}"));
    let cases = [
        (
            with_flow_factors("average", "[surface]\nroughness = 1e-6\n"),
            "model.flow_factors",
            "unknown flow-factor model \"average\" (known: none, patir-cheng)",
        ),
        (
            with_flow_factors("patir-cheng", ""),
            "surface",
            "missing required table (model.flow_factors = \"patir-cheng\")",
        ),
        (
            with_flow_factors("patir-cheng", "[surface]\nrough_surface = \"journal\"\n"),
            "surface.roughness",
            "missing required key",
        ),
        (
            with_flow_factors("patir-cheng", "[surface]\nroughness = -1e-6\n"),
            "surface.roughness",
            "must be positive, got -1e-06",
        ),
        (
            with_flow_factors(
                "patir-cheng",
                "[surface]\nroughness = 1e-6\nrough_surface = \"shaft\"\n",
            ),
            "surface.rough_surface",
            "unknown rough surface \"shaft\" (known: both, journal, bore)",
        ),
        (
            with_flow_factors("none", "[surface]\nrough_surface = \"bore\"\n"),
            "surface.rough_surface",
            "only applies with model.flow_factors = \"patir-cheng\"",
        ),
        // Greenwood–Tripp takes the roughness, not the flow-factor keys.
        (
            gt_plus("rough_surface = \"both\"\n"),
            "surface.rough_surface",
            "only applies with model.flow_factors = \"patir-cheng\"",
        ),
        (
            with_flow_factors(
                "patir-cheng",
                "[surface]\nroughness = 1e-6\npattern_ratio = 0\n",
            ),
            "surface.pattern_ratio",
            "must be positive, got 0",
        ),
        (
            with_flow_factors(
                "patir-cheng",
                "[surface]\nroughness = 1e-6\npattern_ratio = -3\n",
            ),
            "surface.pattern_ratio",
            "must be positive, got -3",
        ),
        (
            format!("{BASE}[surface]\nroughness = 1e-6\n"),
            "surface.roughness",
            "only applies with model.asperity = \"greenwood-tripp\" or model.flow_factors = \"patir-cheng\"",
        ),
    ];
    for (i, (text, key, what)) in cases.iter().enumerate() {
        // The whole line: `error: <file>: surface.<key>: <message>`.
        let (file_s, line) = rejected_run(&format!("flow-{i}"), text, key, what);
        assert_eq!(line, format!("error: {file_s}: {key}: {what}"));
    }
}
