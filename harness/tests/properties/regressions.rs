//! Every input the fuzz targets (`fuzz/`, `docs/robustness.md`) or the
//! properties found that broke a promise, reduced to a named test.

use bigend_formulations::Complementarity;
use bigend_formulations::multigrid::Multigrid;
use bigend_harness::case::Case;
use bigend_harness::elastic::bore_shape::parse_bore_shape;
use bigend_harness::elastic::import::FeCompliance;
use bigend_kernel::bearing::{Bearing, BearingSpec, OperatingPoint, SupplySpec};
use bigend_kernel::elastic::Elastic;
use bigend_kernel::film::{CouetteScheme, SolverSettings};
use bigend_kernel::gap::{BoreProfile, Clearance};
use bigend_kernel::grid::{AxialBoundary, Grid};
use bigend_kernel::linalg::LinalgError;
use bigend_kernel::models::NoContact;
use bigend_kernel::stepper::{Integrator, StepInputs, StepState, StepTarget, Stepper};
use bigend_kernel::workspace::Workspace;
use bigend_kernel::{InputField, KernelError};

/// The axial groove at 180° of [`grooved_bearing`].
const GROOVE: [SupplySpec<f64>; 1] = [SupplySpec::AxialGroove {
    angle: core::f64::consts::PI,
    pressure: 0.0,
}];

/// A 16 × 5 bearing (D = 50 mm, L/D = ½, c = 50 µm, [`GROOVE`]) of oil
/// viscosity `viscosity` (Pa s).
fn grooved_bearing(viscosity: f64) -> Bearing<f64, Complementarity> {
    let spec = BearingSpec {
        diameter: 0.05,
        length: 0.025,
        clearance: Clearance::fixed(50e-6),
        profile: BoreProfile::default(),
        viscosity,
        ambient_pressure: 0.0,
    };
    Bearing::new(
        spec,
        16,
        5,
        AxialBoundary::Ambient,
        &GROOVE,
        SolverSettings::default(),
        Complementarity::new(),
        NoContact,
    )
    .expect("a valid bearing")
}

/// `kernel_steady` crash-3de56896: a converged film of a bearing whose
/// pressure scale `μ ω (R/c)²` is near the top of the `f64` range
/// integrated to an infinite load and friction power, returned as a
/// solution. It is now `KernelError::NotFinite`.
#[test]
fn a_solution_beyond_the_float_range_is_a_typed_error() {
    let b = grooved_bearing(1e300);
    let mut ws = Workspace::new(&b);
    let (mut state, mut memory) = ws.split();
    let result = b.solve_position(
        &OperatingPoint::steady(314.0),
        [25e-6, 0.0],
        &mut state,
        &mut memory,
    );
    assert!(
        matches!(result, Err(KernelError::NotFinite { .. })),
        "{result:?}"
    );
}

/// Found while reducing `kernel_stepper` crash-5364f0da (below): a bearing
/// whose pressure scale `μ ω_ref (R/c)²` underflows (a viscosity near the
/// smallest float) divides the load by a force unit without a float
/// reciprocal, an infinite dimensionless load. Such scales are now an
/// input error.
#[test]
fn a_step_whose_pressure_scale_underflows_is_a_typed_error() {
    let b = grooved_bearing(5e-324);
    let mut ws = Workspace::with_memory(b.grid().len(), Stepper::memory(&b));
    let (film, memory) = ws.split();
    let mut stepper = Stepper::new(&b, Integrator::Bdf2, 300.0, memory).expect("stepper");
    let mut state = StepState {
        film,
        displacement: [0.0, 0.0],
    };
    let started = stepper.start(&b, &GROOVE, &Elastic::RIGID, &mut state, &mut ());
    assert!(started.is_ok(), "{started:?}");
    let inputs = StepInputs {
        target: StepTarget::Load([100.0, 0.0]),
        journal_speed: 300.0,
        dt: 1e-4,
        supplies: &GROOVE,
        elastic: Elastic::RIGID,
    };
    let step = stepper.step(&b, &inputs, &mut state);
    assert!(
        matches!(
            step,
            Err(KernelError::InvalidInput {
                field: InputField::Speed
            })
        ),
        "{step:?}"
    );
}

/// `kernel_stepper` crash-5364f0da: a step under a finite load so large
/// (5e303 N) that its squares overflow: `|W|` was infinite, and the step
/// "converged" with a NaN relative load residual. The 2-norm of the load
/// balance now scales before squaring where the squares overflow.
#[test]
fn a_step_under_a_load_near_the_float_limit_reports_finite_results() {
    let spec = BearingSpec {
        diameter: 0.05,
        length: 0.025,
        clearance: Clearance::fixed(50e-6),
        profile: BoreProfile::default(),
        viscosity: 0.01,
        ambient_pressure: 0.0,
    };
    let groove = |angle| SupplySpec::AxialGroove {
        angle,
        pressure: 0.0,
    };
    let at_start = [groove(core::f64::consts::PI); 3];
    let settings = SolverSettings {
        max_iterations: 30,
        couette: CouetteScheme::Upwind,
        ..SolverSettings::default()
    };
    let b = Bearing::new(
        spec,
        10,
        3,
        AxialBoundary::Ambient,
        &at_start,
        settings,
        Complementarity::with_linear(Multigrid),
        NoContact,
    )
    .expect("a valid bearing");
    let mut ws = Workspace::with_memory(b.grid().len(), Stepper::memory(&b));
    let (film, memory) = ws.split();
    let mut stepper = Stepper::new(&b, Integrator::Bdf2, 1000.0, memory).expect("stepper");
    let mut state = StepState {
        film,
        displacement: [0.0, 0.0],
    };
    stepper
        .start(&b, &at_start, &Elastic::RIGID, &mut state, &mut ())
        .expect("start");
    let turned = [groove(3.1540926535897933); 3];
    let inputs = StepInputs {
        target: StepTarget::Load([-5.486124068793689e303, 1681.792830507429]),
        journal_speed: 3.1663878437475586e118,
        dt: 2.008776679223566e-139,
        supplies: &turned,
        elastic: Elastic::RIGID,
    };
    match stepper.step(&b, &inputs, &mut state) {
        Ok(report) => {
            assert!(report.balance.load_residual.is_finite(), "{report:?}");
            assert_eq!(report.solution.non_finite(), None, "{report:?}");
        }
        // Not converging under such a load is a fair answer; NaN was not.
        // Nor is a singular preconditioner: with `dt` = 2e-139 s the storage
        // term outweighs the film's conductances by about 10¹³⁸, which the
        // multigrid's `f32` hierarchy cannot hold (its pivots underflow;
        // `multigrid` module docs, "Mixed precision").
        Err(e) => assert!(
            matches!(
                e,
                KernelError::NotConverged { .. }
                    | KernelError::FilmCollapse { .. }
                    | KernelError::NotFinite { .. }
                    | KernelError::Linear(LinalgError::Singular { .. })
            ),
            "{e:?}"
        ),
    }
}

/// `case_toml` crash-c7faea25: an empty quoted key (`'' = 9`) at the top
/// level was reported at an empty key path (`: unknown key …`). A key that
/// TOML cannot write bare is now quoted in the path.
#[test]
fn an_unknown_key_that_is_not_bare_is_quoted() {
    let e = Case::from_toml("''= 9#'.'?'").expect_err("an unknown key");
    assert_eq!(e.key, "\"\"", "{e}");
    assert!(e.message.starts_with("unknown key"), "{e}");
    let e = Case::from_toml("[case]\n\"na me\" = 1\n").expect_err("an unknown key");
    assert_eq!(e.key, "case.\"na me\"", "{e}");
}

/// `data_csv` crash-45bb0cfc: a Matrix Market entry line ending in a bare
/// carriage return was quoted in the error, which then spanned two lines.
#[test]
fn a_matrix_market_error_quoting_a_carriage_return_is_one_line() {
    let matrix =
        "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 2e-12\r2 1 3,9\n2 2 2e-12\n";
    let nodes = "node,theta_deg,z_m\n1,0,0\n2,180,0\n";
    let e = FeCompliance::parse(matrix, "c.mtx", nodes, "nodes.csv")
        .expect_err("a malformed entry")
        .to_string();
    assert!(e.starts_with("c.mtx line 3: "), "{e}");
    assert!(!e.contains(['\r', '\n']), "{e:?}");
    assert!(e.contains("\\r"), "the carriage return shown escaped: {e}");
}

/// Property `a_malformed_data_file_line_is_named`: the data files read
/// after validation counted lines without the comment and blank lines (the
/// `csv` reader's own count), so an error after them named an earlier line.
#[test]
fn a_bore_shape_error_after_comment_and_blank_lines_names_its_line() {
    let text = "theta_deg,z_m,dh_m\n# measured\n\n0,0,0\n\n180,0,x\n";
    let grid = Grid::new(8, 3, 0.8, AxialBoundary::Ambient).expect("grid");
    let e = parse_bore_shape(text, "bore.csv", &grid, 0.025)
        .expect_err("a bad number")
        .to_string();
    assert!(e.starts_with("bore.csv line 6: "), "{e}");
}

/// Property `an_out_of_range_value_is_named`: an unknown `elastic.model`
/// with the keys of a known one was reported at the first key, "does not
/// apply to elastic.model = \"rubber\"", instead of at the model.
#[test]
fn an_unknown_elastic_model_is_named_before_its_keys() {
    let text = include_str!("../data/cycle-case.toml").replace(
        "[engine]",
        "[elastic]\nmodel = \"rubber\"\nliner_thickness = 1e-3\n[engine]",
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let e = Case::from_toml_in(&text, &dir).expect_err("an unknown model");
    assert_eq!(e.key, "elastic.model", "{e}");
    assert!(e.message.starts_with("unknown model \"rubber\""), "{e}");
}
