//! The fixtures of the case tests (also used by the tests of `setup` and
//! `compare`), and the tests of whole case files.

use std::path::Path;

use super::{Asperity, Case, CaseIssue, FlowFactorModel, GridSize, SURFACE_KEYS};

/// The default fixture, inline so that these tests do not depend on the file.
///
/// Its tables after `[case]` are `tests/data/base-tables.toml`, shared with
/// the `bigend` command-line tests.
pub(crate) const BASE: &str = concat!(
    "\n[case]\nname = \"t\"\nkind = \"steady\"\n",
    include_str!("../../tests/data/base-tables.toml"),
);

pub(super) fn issue(text: &str) -> CaseIssue {
    match Case::from_toml(text) {
        Ok(c) => panic!("expected an error, got {c:?}"),
        Err(e) => e,
    }
}

/// The issue of `text`, checked to be at `key` with a message containing `msg`.
pub(super) fn issue_at(text: &str, key: &str, msg: &str) -> CaseIssue {
    let e = issue(text);
    assert_eq!(e.key, key, "{e}");
    assert!(e.message.contains(msg), "{e} does not contain {msg:?}");
    e
}

pub(super) fn with(line_from: &str, line_to: &str) -> String {
    assert!(BASE.contains(line_from), "{line_from}");
    BASE.replacen(line_from, line_to, 1)
}

/// A Greenwood–Tripp surface (the heavy-contact fixture's), the `[surface]`
/// table `tests/data/gt-surface.toml` shared with the `bigend` command-line
/// tests.
pub(super) const GT: &str = concat!("\n", include_str!("../../tests/data/gt-surface.toml"));

/// `BASE` with `model.asperity = model` and the `[surface]` table `surface`.
pub(super) fn contact_case(model: &str, surface: &str) -> String {
    format!(
        "{}{surface}",
        with(
            "cavitation = \"complementarity\"",
            &format!("cavitation = \"complementarity\"\nasperity = \"{model}\""),
        )
    )
}

pub(super) fn gt_with(from: &str, to: &str) -> String {
    assert!(GT.contains(from), "{from}");
    contact_case("greenwood-tripp", &GT.replacen(from, to, 1))
}

/// `BASE` with `model.flow_factors = ff`, `model.asperity = asperity` and
/// the `[surface]` table `surface`.
pub(super) fn flow_case(ff: &str, asperity: &str, surface: &str) -> String {
    format!(
        "{}{surface}",
        with(
            "cavitation = \"complementarity\"",
            &format!(
                "cavitation = \"complementarity\"\nasperity = \"{asperity}\"\nflow_factors = \"{ff}\""
            ),
        )
    )
}

#[test]
fn fixtures_parse() {
    for f in ["ld1-eps06.toml", "ld1-load.toml"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../fixtures")
            .join(f);
        let c = Case::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            c.grid,
            GridSize {
                circumferential: 120,
                axial: 40
            },
            "{f}"
        );
    }
}

#[test]
fn heavy_contact_fixtures_parse() {
    for (f, model) in [
        ("heavy-contact.toml", Asperity::GreenwoodTripp),
        ("heavy-contact-linear.toml", Asperity::Linear),
        ("heavy-contact-mixed.toml", Asperity::GreenwoodTripp),
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../fixtures")
            .join(f);
        let c = Case::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.asperity, model, "{f}");
        let mixed = f == "heavy-contact-mixed.toml";
        assert_eq!(c.flow_factors == FlowFactorModel::PatirCheng, mixed, "{f}");
        assert_eq!(c.surface.flow_factors.is_some(), mixed, "{f}");
    }
}

/// Every key the parser knows is documented in `docs/cases.md`.
#[test]
fn every_key_is_documented() {
    let docs_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/cases.md");
    let docs = std::fs::read_to_string(docs_path).unwrap();
    let keys = [
        "case.name",
        "case.kind",
        "bearing.diameter",
        "bearing.length",
        "bearing.radial_clearance",
        "bearing.axial_boundary",
        "bearing.ambient_pressure",
        "bearing.thermal.temperature_rise",
        "bearing.thermal.alpha_rod",
        "bearing.thermal.alpha_pin",
        "bearing.profile.lemon_depth",
        "bearing.profile.lemon_angle_deg",
        "bearing.profile.crush_depth",
        "bearing.profile.crush_width",
        "lubricant.viscosity",
        "grid.circumferential",
        "grid.axial",
        "model.cavitation",
        "model.asperity",
        "model.flow_factors",
        "model.damage",
        "damage.wear_coefficient",
        "damage.vapour_threshold",
        "damage.fretting_history",
        "damage.fretting_coefficient",
        "solver.tolerance",
        "solver.max_iterations",
        "solver.load_tolerance",
        "solver.couette",
        "solver.memory_limit_gib",
        "steady.speed_rpm",
        "steady.eccentricity_ratio",
        "steady.eccentricity_angle_deg",
        "steady.load_n",
        "supply[i].kind",
        "supply[i].angle_deg",
        "supply[i].pressure",
        "supply[i].z",
        "supply[i].diameter",
        "engine.speed_rpm",
        "engine.crank_radius",
        "engine.rod_length",
        "engine.piston_diameter",
        "engine.reciprocating_mass",
        "engine.rotating_mass",
        "load.cylinder_pressure",
        "load.diagram",
        "cycle.step_deg",
        "cycle.integrator",
        "cycle.periodicity_tolerance",
        "cycle.max_cycles",
        "cycle.max_step_halvings",
        "cycle.void_map_crank_deg",
        "cycle.wear_update.updates",
        "cycle.wear_update.cycles_per_update",
    ];
    let surface = SURFACE_KEYS.iter().map(|(k, _)| format!("surface.{k}"));
    for key in keys.iter().map(|k| (*k).to_owned()).chain(surface) {
        assert!(
            docs.contains(&format!("| `{key}` |")),
            "docs/cases.md lacks a row for {key}"
        );
    }
    // And the parser rejects anything else in each table.
    for (table, bad) in [
        ("[case]", "[case]\nnmae = 1"),
        ("[bearing]", "[bearing]\nwidth = 1"),
        ("[grid]", "[grid]\nradial = 1"),
        ("[model]", "[model]\ndamages = 1"),
        ("[steady]", "[steady]\nspeed = 1"),
        ("[[supply]]", "[[supply]]\nangle = 1"),
    ] {
        let e = issue(&with(table, bad));
        assert!(e.message.starts_with("unknown key"), "{e}");
    }
}

/// The fixture folder.
fn fixtures() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures")
}

/// Every case file in `fixtures/` and `fixtures/verification/` (steady and
/// cycle) is valid.
#[test]
fn every_fixture_is_valid() {
    let mut n = 0;
    for dir in [fixtures(), fixtures().join("verification")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                Case::load(&path).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
    }
    assert!(n >= 14, "found only {n} fixtures");
}

/// The bearing loads of the cycle fixtures from their pressure curves and
/// the two-mass model, sampled every 0.1° (run with `--nocapture` for the
/// table quoted in the fixtures' headers): the marine diesel peaks at
/// 650 kN near firing TDC (seed 001), to 0.5 % (the curve was tuned on its
/// 1° samples; 0.1° sampling of the interpolated curve finds the same peak
/// to well within that); every fixture's load at gas-exchange TDC is the
/// inertia of PHYSICS.md §4, `W_x = −(m_rec (1 + λ) + m_rot) R_c ω²` plus
/// the gas force of the gauge pressure there, to 1e-9 relative.
#[test]
fn cycle_fixture_loads() {
    let names = [
        "marine-diesel-1000",
        "hp-steel-8500",
        "hp-steel-10500",
        "hp-steel-11500",
        "hp-steel-12500",
        "hp-titanium-12500",
    ];
    println!(
        "{:<20} {:>12} {:>8} {:>24} {:>24} {:>10} {:>10}",
        "fixture", "peak |W| N", "at deg", "W(0) N", "W(360) N", "ω_rel min", "ω_rel max"
    );
    for name in names {
        let case = Case::load(&fixtures().join(format!("{name}.toml"))).unwrap();
        let cycle = case.cycle.as_ref().unwrap();
        let crank = cycle.crank_slider().unwrap();
        let (mut peak, mut at) = (0.0f64, 0.0);
        let (mut w_min, mut w_max) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..7200 {
            let deg = f64::from(i) * 0.1;
            let (w, omega_rel) = cycle.load_at(deg);
            let m = w[0].hypot(w[1]);
            if m > peak {
                (peak, at) = (m, deg);
            }
            w_min = w_min.min(omega_rel);
            w_max = w_max.max(omega_rel);
        }
        let (w0, _) = cycle.load_at(0.0);
        let (w360, _) = cycle.load_at(360.0);
        println!(
            "{name:<20} {peak:>12.4e} {at:>8.1} [{:>11.4e},{:>11.4e}] [{:>11.4e},{:>11.4e}] {w_min:>10.2} {w_max:>10.2}",
            w0[0], w0[1], w360[0], w360[1]
        );
        let lambda = crank.rod_ratio();
        let inertia = -(crank.reciprocating_mass * (1.0 + lambda) + crank.rotating_mass)
            * crank.crank_radius
            * crank.crank_speed
            * crank.crank_speed;
        let crate::case::LoadInput::CylinderPressure { pressure, .. } = &cycle.load else {
            panic!("{name}: a pressure case");
        };
        let gas = pressure.at(0.0)[0] * core::f64::consts::PI * crank.piston_diameter.powi(2) / 4.0;
        assert!(
            (w0[0] - (inertia + gas)).abs() <= 1e-9 * inertia.abs(),
            "{name}: {w0:?} vs {inertia} + {gas}"
        );
        // The extremes ω(1 ± λ) sit at the dead centres, which are samples:
        // exact to rounding (1e-6 relative is loose).
        assert!((w_min - crank.crank_speed * (1.0 - lambda)).abs() < 1e-6 * w_min);
        assert!((w_max - crank.crank_speed * (1.0 + lambda)).abs() < 1e-6 * w_max);
        if name == "marine-diesel-1000" {
            assert!((peak - 650e3).abs() <= 0.005 * 650e3, "{peak}");
            assert!((355.0..=380.0).contains(&at), "{at}");
        }
    }
}
