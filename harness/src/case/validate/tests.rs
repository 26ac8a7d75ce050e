use bigend_kernel::film::{CouetteScheme, ElasticCoupling, PairFunction};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::supply::MAX_SUPPLIES;

use crate::case::tests::{BASE, issue, issue_at, with};
use crate::case::{
    Case, Cavitation, GridSize, Linear, Profile, SolverInput, SteadyTarget, SupplyKind,
};

#[test]
fn base_case_parses_with_defaults() {
    let c = Case::from_toml(BASE).unwrap();
    assert_eq!(c.name, "t");
    assert_eq!(
        c.grid,
        GridSize {
            circumferential: 120,
            axial: 40
        }
    );
    assert_eq!(c.cavitation, Cavitation::Complementarity);
    assert_eq!(c.bearing.axial_boundary, AxialBoundary::Ambient);
    assert_eq!(c.bearing.ambient_pressure, 0.0);
    assert_eq!(c.solver, SolverInput::default());
    assert_eq!(c.bearing.profile, Profile::default());
    assert_eq!(
        c.steady.unwrap().target,
        SteadyTarget::Position {
            eccentricity_ratio: 0.6,
            angle_deg: 0.0
        }
    );
    assert!((c.steady.unwrap().omega() - 100.0 * core::f64::consts::PI).abs() < 1e-12);
    assert_eq!(c.supplies.len(), 1);
    assert_eq!(c.supplies[0].kind, SupplyKind::AxialGroove);
    assert_eq!(c.bearing.operating_clearance(), 50e-6);
}

#[test]
fn every_key_parses() {
    let full = r#"
[case]
name = "full-1.0_x"
kind = "steady"
[bearing]
diameter = 0.05
length = 0.02
radial_clearance = 30e-6
axial_boundary = "sealed"
ambient_pressure = 1e5
[bearing.thermal]
temperature_rise = 120.0
alpha_rod = 8.6e-6
alpha_pin = 11.5e-6
[bearing.profile]
lemon_depth = 5e-6
lemon_angle_deg = 30.0
crush_depth = 8e-6
crush_width = 0.004
[lubricant]
viscosity = 0.008
[grid]
circumferential = 64
axial = 11
[model]
cavitation = "complementarity"
[solver]
tolerance = 1e-9
max_iterations = 50
load_tolerance = 1e-8
couette = "upwind"
linear = "multigrid"
pair_function = "fischer-burmeister"
elastic_coupling = "partitioned"
memory_limit_gib = 20
[steady]
speed_rpm = -2000
load_n = [0.0, 1500]
[[supply]]
kind = "hole"
angle_deg = 45.0
pressure = 3e5
z = 0.005
diameter = 0.004
[[supply]]
kind = "axial-groove"
angle_deg = 270
"#;
    let c = Case::from_toml(full).unwrap();
    assert_eq!(c.bearing.axial_boundary, AxialBoundary::Sealed);
    assert!((c.bearing.operating_clearance() - (30e-6 - 120.0 * 2.9e-6 * 0.025)).abs() < 1e-15);
    assert_eq!(
        c.steady.unwrap().target,
        SteadyTarget::Load {
            load_n: [0.0, 1500.0]
        }
    );
    assert_eq!(
        c.solver,
        SolverInput {
            tolerance: 1e-9,
            max_iterations: 50,
            load_tolerance: 1e-8,
            elastic_tolerance: 1e-8,
            couette: CouetteScheme::Upwind,
            linear: Linear::Multigrid,
            pair_function: PairFunction::FischerBurmeister,
            elastic_coupling: ElasticCoupling::Partitioned,
            memory_limit_gib: 20.0,
        }
    );
    assert_eq!(
        c.supplies[0].kind,
        SupplyKind::Hole {
            z: 0.005,
            diameter: 0.004
        }
    );
    assert_eq!(c.supplies[1].angle_deg, 270.0);
    assert_eq!(c.bearing.profile.crush_width, 0.004);
}

#[test]
fn value_errors_name_the_key() {
    let cases = [
        (
            with("radial_clearance = 50e-6", "radial_clearance = -5e-5"),
            "bearing.radial_clearance",
            "must be positive, got -5e-05",
        ),
        (
            with("radial_clearance = 50e-6", "radial_clearance = 0.0"),
            "bearing.radial_clearance",
            "must be positive, got 0",
        ),
        (
            with("radial_clearance = 50e-6", "radial_clearance = 0.03"),
            "bearing.radial_clearance",
            "smaller than the bore radius",
        ),
        (
            with("eccentricity_ratio = 0.6", "eccentricity_ratio = 1.0"),
            "steady.eccentricity_ratio",
            "less than 1",
        ),
        (
            with("eccentricity_ratio = 0.6", "eccentricity_ratio = -0.1"),
            "steady.eccentricity_ratio",
            "non-negative",
        ),
        (
            with("circumferential = 120", "circumferential = 4"),
            "grid.circumferential",
            "at least 8, got 4",
        ),
        (
            with("axial = 40", "axial = -2"),
            "grid.axial",
            "at least 3, got -2",
        ),
        (
            with("axial = 40", "axial = 1000000"),
            "grid.axial",
            "at most 10000",
        ),
        (
            with("cavitation = \"complementarity\"", "cavitation = \"foo\""),
            "model.cavitation",
            "unknown formulation \"foo\" (known: complementarity, p-theta)",
        ),
        (
            with("viscosity = 0.01", "viscosity = nan"),
            "lubricant.viscosity",
            "finite number, got nan",
        ),
        (
            with("viscosity = 0.01", "viscosity = -inf"),
            "lubricant.viscosity",
            "finite number, got -inf",
        ),
        (
            with("viscosity = 0.01", ""),
            "lubricant.viscosity",
            "missing required key",
        ),
        (
            with("[model]", "[solver]\ncouette = \"central\"\n[model]"),
            "solver.couette",
            "unknown scheme \"central\" (known: centred, upwind)",
        ),
        (
            with("[model]", "[solver]\npair_function = \"fb\"\n[model]"),
            "solver.pair_function",
            "unknown pair function \"fb\" (known: min, fischer-burmeister)",
        ),
        (
            with(
                "[model]",
                "[solver]\nelastic_coupling = \"newton\"\n[model]",
            ),
            "solver.elastic_coupling",
            "unknown elastic coupling \"newton\" (known: monolithic, partitioned)",
        ),
        (
            with("kind = \"steady\"", "kind = \"transient\""),
            "case.kind",
            "not supported yet (supported: steady, cycle)",
        ),
        (
            with("name = \"t\"", "name = \"../x\""),
            "case.name",
            "output folder",
        ),
        (
            with("speed_rpm = 3000", "speed_rpm = inf"),
            "steady.speed_rpm",
            "finite",
        ),
        (
            with(
                "eccentricity_ratio = 0.6",
                "eccentricity_ratio = 0.6\nload_n = [1.0, 0.0]",
            ),
            "steady.load_n",
            "together",
        ),
        (
            with("eccentricity_ratio = 0.6", ""),
            "steady",
            "exactly one",
        ),
        (
            with("eccentricity_ratio = 0.6", "load_n = [1.0]"),
            "steady.load_n",
            "two numbers",
        ),
        (
            with("eccentricity_ratio = 0.6", "load_n = [1.0, nan]"),
            "steady.load_n[1]",
            "finite",
        ),
        (
            with("eccentricity_ratio = 0.6", "load_n = [0.0, 0.0]"),
            "steady.load_n",
            "must not be zero",
        ),
        (
            with("[model]", "[solver]\nmax_iterations = 0\n[model]"),
            "solver.max_iterations",
            "between 1",
        ),
        (
            with("[model]", "[solver]\ntolerance = 0.0\n[model]"),
            "solver.tolerance",
            "positive",
        ),
        (
            with("kind = \"axial-groove\"", "kind = \"hole\""),
            "supply[0].diameter",
            "missing required key",
        ),
        (
            with("kind = \"axial-groove\"", "kind = \"slot\""),
            "supply[0].kind",
            "unknown supply kind",
        ),
        (
            with("angle_deg = 180.0", "angle_deg = 180.0\ndiameter = 0.004"),
            "supply[0].diameter",
            "only applies",
        ),
        (
            with("angle_deg = 180.0", ""),
            "supply[0].angle_deg",
            "missing required key",
        ),
        (
            with("angle_deg = 180.0", "angle_deg = 180.0\npressure = -1.0"),
            "supply[0].pressure",
            "non-negative",
        ),
        (
            with(
                "length = 0.05",
                "length = 0.05\naxial_boundary = \"closed\"",
            ),
            "bearing.axial_boundary",
            "unknown axial boundary",
        ),
        (
            with(
                "[lubricant]",
                "[bearing.thermal]\ntemperature_rise = 120.0\nalpha_rod = 1e-6\n[lubricant]",
            ),
            "bearing.thermal.alpha_pin",
            "missing required key",
        ),
        (
            with(
                "[lubricant]",
                "[bearing.thermal]\ntemperature_rise = 1e4\nalpha_rod = 0.0\nalpha_pin = 11.5e-6\n[lubricant]",
            ),
            "bearing.thermal",
            "closes the clearance",
        ),
        (
            with(
                "[lubricant]",
                "[bearing.profile]\ncrush_depth = 1e-6\n[lubricant]",
            ),
            "bearing.profile.crush_width",
            "positive when crush_depth",
        ),
        (
            with(
                "[lubricant]",
                "[bearing.profile]\nlemon_angle_deg = 90\n[lubricant]",
            ),
            "bearing.profile.lemon_angle_deg",
            "[0, 90)",
        ),
    ];
    for (text, key, msg) in cases {
        issue_at(&text, key, msg);
    }
}

#[test]
fn missing_tables() {
    for table in ["case", "bearing", "lubricant", "grid", "model"] {
        let header = format!("[{table}]");
        let start = BASE.find(&header).unwrap();
        let end = BASE[start + 1..]
            .find("\n[")
            .map_or(BASE.len(), |e| start + 1 + e);
        let text = format!("{}{}", &BASE[..start], &BASE[end..]);
        let e = issue(&text);
        assert_eq!(e.key, table, "{e}");
        assert_eq!(e.message, "missing required table");
    }
}

#[test]
fn too_many_supplies() {
    let mut text = BASE.to_owned();
    for _ in 0..MAX_SUPPLIES {
        text.push_str("[[supply]]\nkind = \"axial-groove\"\nangle_deg = 0.0\n");
    }
    let e = issue(&text);
    assert_eq!(e.key, "supply");
    let sealed = with(
        "length = 0.05",
        "length = 0.05\naxial_boundary = \"sealed\"",
    );
    let start = sealed.find("[[supply]]").unwrap();
    let e = issue(&sealed[..start]);
    assert_eq!(e.key, "supply");
}
