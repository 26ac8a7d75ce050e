//! Valid cases mutated into invalid ones: a required key removed, a value
//! out of range or not finite, a value of the wrong type, an unknown key, a
//! malformed line in the load curve. Each gives one error line naming the
//! case file and exactly the key, and for a CSV the file and its line.

use std::path::Path;

use bigend_harness::Error;
use proptest::prelude::*;
use toml::Value;

use crate::cases::{CaseFiles, DIR, any_case, cycle_case};
use crate::one_line;

/// Keys without a default where the case has them, with the key that
/// makes them required when they are only sometimes (`None`: always).
const REQUIRED: &[(&str, Option<&str>)] = &[
    ("case.name", None),
    ("case.kind", None),
    ("bearing.diameter", None),
    ("bearing.length", None),
    ("bearing.radial_clearance", None),
    ("lubricant.viscosity", None),
    ("grid.circumferential", None),
    ("grid.axial", None),
    ("model.cavitation", None),
    ("supply[0].kind", None),
    ("supply[0].angle_deg", None),
    ("supply[0].diameter", None),
    ("bearing.thermal.temperature_rise", None),
    ("bearing.thermal.alpha_pin", None),
    ("surface.roughness", None),
    ("surface.asperity_radius", None),
    ("surface.contact_stiffness", None),
    ("surface.elastic_modulus_bore", None),
    ("elastic.liner_thickness", None),
    ("elastic.modulus", None),
    ("elastic.ring_thickness", None),
    ("elastic.matrix", None),
    ("elastic.nodes", None),
    ("steady.speed_rpm", None),
    ("engine.speed_rpm", None),
    ("engine.piston_diameter", Some("load.cylinder_pressure")),
    ("engine.rotating_mass", Some("load.cylinder_pressure")),
    ("cycle.step_deg", None),
    ("cycle.wear_update.cycles_per_update", None),
];

fn float(x: f64) -> Value {
    Value::Float(x)
}

fn int(x: i64) -> Value {
    Value::Integer(x)
}

fn string(x: &str) -> Value {
    Value::String(x.to_owned())
}

/// Out-of-range values per key (applied where the case has the key).
fn out_of_range() -> Vec<(&'static str, Value)> {
    vec![
        ("bearing.diameter", float(0.0)),
        ("bearing.diameter", float(-0.05)),
        ("bearing.length", float(-0.01)),
        ("bearing.radial_clearance", float(0.0)),
        ("bearing.radial_clearance", float(1.0)),
        ("bearing.ambient_pressure", float(-1.0)),
        ("bearing.axial_boundary", string("open")),
        ("bearing.profile.lemon_angle_deg", float(90.0)),
        ("bearing.profile.lemon_depth", float(-1e-6)),
        ("bearing.profile.crush_width", float(-1e-3)),
        ("bearing.thermal.alpha_pin", float(-1e-5)),
        ("lubricant.viscosity", float(0.0)),
        ("grid.circumferential", int(7)),
        ("grid.circumferential", int(100_001)),
        ("grid.axial", int(2)),
        ("grid.axial", int(-3)),
        ("model.cavitation", string("foo")),
        ("model.asperity", string("foo")),
        ("model.flow_factors", string("foo")),
        ("solver.couette", string("downwind")),
        ("solver.max_iterations", int(0)),
        ("solver.pair_function", string("fb")),
        ("solver.memory_limit_gib", float(0.0)),
        ("surface.roughness", float(-1e-6)),
        ("surface.contact_stiffness", float(0.0)),
        ("surface.poisson_ratio_bore", float(0.5)),
        ("surface.boundary_friction", float(-0.1)),
        ("surface.cavitated_shear", string("none")),
        ("elastic.model", string("rubber")),
        ("elastic.liner_modulus", float(-1.0)),
        ("elastic.ring_orders", int(65)),
        ("elastic.ring_orders", int(1)),
        ("elastic.modes", int(0)),
        ("elastic.energy", float(1.5)),
        ("steady.eccentricity_ratio", float(1.0)),
        ("steady.eccentricity_ratio", float(-0.1)),
        ("steady.load_n", Value::Array(vec![float(0.0), float(0.0)])),
        ("steady.load_n", Value::Array(vec![float(1.0)])),
        ("engine.speed_rpm", float(0.0)),
        ("engine.crank_radius", float(-0.04)),
        ("engine.rod_length", float(0.01)),
        ("engine.reciprocating_mass", float(-0.5)),
        ("cycle.step_deg", float(0.0)),
        ("cycle.step_deg", float(7.0)),
        ("cycle.integrator", string("rk4")),
        ("cycle.max_cycles", int(0)),
        ("cycle.max_step_halvings", int(31)),
        ("cycle.periodicity_tolerance", float(0.0)),
        ("cycle.wear_update.updates", int(0)),
        ("supply[0].kind", string("slot")),
        ("supply[0].pressure", float(-1.0)),
        ("supply[0].diameter", float(0.0)),
        ("supply[1].pressure", float(-2e5)),
        ("damage.fretting_coefficient", float(-1.0)),
        ("case.name", string("a/b")),
        ("case.kind", string("transient")),
    ]
}

/// The path of `p` with its table, if the case has the table.
fn has_table(c: &CaseFiles, path: &str) -> bool {
    let parent = path.rsplit_once('.').map_or("", |(p, _)| p);
    parent.is_empty()
        || c.paths()
            .iter()
            .any(|k| k.starts_with(&format!("{parent}.")))
}

/// Asserts that `c` is rejected at exactly `key`, and that the message
/// through the harness error is one line `case.toml: <key>: …`.
fn assert_rejected_at(c: &CaseFiles, key: &str, message_part: &str) -> Result<(), TestCaseError> {
    let issue = match c.parse() {
        Ok(_) => {
            return Err(TestCaseError::fail(format!(
                "accepted (expected an error at {key}):\n{}",
                c.toml()
            )));
        }
        Err(issue) => issue,
    };
    prop_assert_eq!(&issue.key, key, "{}\n{}", issue, c.toml());
    prop_assert!(
        issue.message.contains(message_part),
        "{issue} does not contain {message_part:?}"
    );
    let line = one_line(&Error::invalid(Path::new("case.toml"), issue));
    prop_assert!(line.starts_with(&format!("case.toml: {key}: ")), "{line}");
    prop_assert!(!line.contains('\n') && !line.contains('\r'), "{line:?}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn generated_cases_are_valid(c in any_case()) {
        if let Err(e) = c.parse() {
            return Err(TestCaseError::fail(format!("{e}\n{}", c.toml())));
        }
    }

    #[test]
    fn a_missing_required_key_is_named(c in any_case(), pick in any::<prop::sample::Index>()) {
        let present: Vec<&str> = REQUIRED
            .iter()
            .filter(|(k, when)| c.get(k).is_some() && when.is_none_or(|w| c.get(w).is_some()))
            .map(|(k, _)| *k)
            .collect();
        let key = *pick.get(&present);
        let mut bad = c.clone();
        bad.remove(key);
        assert_rejected_at(&bad, key, "missing required")?;
    }

    #[test]
    fn an_out_of_range_value_is_named(c in any_case(), pick in any::<prop::sample::Index>()) {
        let candidates: Vec<(&str, Value)> = out_of_range()
            .into_iter()
            .filter(|(k, _)| c.get(k).is_some())
            .collect();
        let (key, value) = pick.get(&candidates).clone();
        let mut bad = c.clone();
        bad.set(key, value);
        assert_rejected_at(&bad, key, "")?;
    }

    #[test]
    fn a_non_finite_number_is_named(
        c in any_case(),
        pick in any::<prop::sample::Index>(),
        value in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
    ) {
        let floats: Vec<String> = c
            .paths()
            .into_iter()
            .filter(|k| matches!(c.get(k), Some(Value::Float(_))))
            .collect();
        let key = pick.get(&floats).clone();
        let mut bad = c.clone();
        bad.set(&key, float(value));
        assert_rejected_at(&bad, &key, "finite")?;
    }

    #[test]
    fn a_value_of_the_wrong_type_is_named(c in any_case(), pick in any::<prop::sample::Index>()) {
        let paths = c.paths();
        let key = pick.get(&paths).clone();
        let wrong = match c.get(&key) {
            Some(Value::Boolean(_)) => string("yes"),
            _ => Value::Boolean(true),
        };
        let mut bad = c.clone();
        bad.set(&key, wrong);
        // (The message says what was expected; `invalid type` for most keys.)
        assert_rejected_at(&bad, &key, "")?;
    }

    #[test]
    fn an_unknown_key_is_named(c in any_case(), pick in any::<prop::sample::Index>()) {
        let mut tables: Vec<String> = c
            .paths()
            .iter()
            .filter_map(|k| k.rsplit_once('.').map(|(t, _)| t.to_owned()))
            .collect();
        tables.dedup();
        let key = format!("{}.unknwn", pick.get(&tables));
        prop_assume!(has_table(&c, &key));
        let mut bad = c.clone();
        bad.set(&key, float(1.0));
        assert_rejected_at(&bad, &key, "unknown key")?;
    }

    #[test]
    fn a_malformed_load_curve_line_is_named(
        c in cycle_case(),
        row in any::<prop::sample::Index>(),
        damage in 0usize..4,
        blank_lines in 0usize..3,
    ) {
        let (key, name) = match c.get("load.cylinder_pressure") {
            Some(_) => ("load.cylinder_pressure", "p.csv"),
            None => ("load.diagram", "w.csv"),
        };
        let mut bad = c.clone();
        let text = bad.file_mut(name);
        // Blank and comment lines before the data shift the line numbers.
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        let header = lines.iter().position(|l| l.starts_with("crank_deg")).expect("header");
        for _ in 0..blank_lines {
            lines.insert(header + 1, String::new());
            lines.insert(header + 1, "# a comment".into());
        }
        let first_data = header + 1 + 2 * blank_lines;
        let data = lines.len() - first_data;
        let at = first_data + row.index(data - 1) + 1;
        let fields = lines[at].split(',').count();
        let (broken, expected) = match damage {
            0 => (lines[at].replacen(',', ",x", 1), "not a number"),
            1 => (lines[at].split(',').next().expect("a field").to_owned(), "fields"),
            2 => (format!("{},1", lines[at]), "fields"),
            _ => {
                let previous: f64 = lines[at - 1].split(',').next().expect("angle").parse().expect("number");
                let rest: Vec<&str> = lines[at].split(',').skip(1).collect();
                (format!("{},{}", previous, rest.join(",")), "must increase")
            }
        };
        prop_assume!(fields > 1);
        lines[at] = broken;
        *text = lines.join("\n") + "\n";
        let file = Path::new(DIR).join(name);
        let want = format!("{} line {}:", file.display(), at + 1);
        assert_rejected_at(&bad, key, &want)?;
        assert_rejected_at(&bad, key, expected)?;
    }
}
