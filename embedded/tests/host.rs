//! The embedded cycle against the harness's reading and run of
//! `fixtures/hp-steel-12500-coarse.toml`: the same case (every constant),
//! the same loads, the same f64 cycle, and the f32 cycle within the stated
//! agreement (`bigend_embedded::agreement`).

use bigend_embedded::agreement::{self, F64_RELATIVE};
use bigend_embedded::case;
use bigend_harness::case::{
    Asperity, Cavitation, DamageInput, ElasticInput, FlowFactorModel, GridSize, Linear, SupplyKind,
};
use bigend_harness::setup::{self, Contact};
use bigend_kernel::memory::MemReq;
use bigend_kernel::stepper::Stepper;

mod common;

use common::{embedded_run, fixture, harness_run};

#[test]
fn constants_are_the_fixtures() {
    let c = fixture();
    assert_eq!(
        c.grid,
        GridSize {
            circumferential: case::N_THETA,
            axial: case::N_Z
        }
    );
    assert_eq!(setup::bearing_spec(&c), case::spec::<f64>());
    assert_eq!(setup::solver_settings(&c), case::settings::<f64>());
    assert_eq!(
        c.bearing.axial_boundary,
        bigend_kernel::grid::AxialBoundary::Ambient
    );
    assert_eq!(c.cavitation, Cavitation::Complementarity);
    assert_eq!(setup::linear_solver(&c, c.grid), Some(Linear::BlockCyclic));
    assert_eq!(c.solver.pair_function, case::Cavitation::new().pair());
    assert_eq!(c.asperity, Asperity::Linear);
    assert_eq!(
        Contact::of(&c),
        Ok(Contact::Linear(case::contact().unwrap()))
    );
    assert_eq!(c.surface.friction, case::friction::<f64>());
    assert_eq!(c.flow_factors, FlowFactorModel::None);
    assert!(matches!(c.elastic, ElasticInput::Rigid));
    assert!(c.bore_shape.is_none());
    assert_eq!(c.damage, DamageInput::default());
    let hole = case::HOLE_ANGLE_DEG.to_radians();
    assert_eq!(setup::supply_specs(&c), vec![case::supply::<f64>(hole)]);
    assert!(matches!(
        c.supplies[0].kind,
        SupplyKind::CrankpinHole { .. }
    ));
    let cy = c.cycle.as_ref().expect("a cycle case");
    assert_eq!(cy.step_deg, case::STEP_DEG);
    assert_eq!(cy.steps_per_cycle, case::STEPS);
    assert_eq!(cy.integrator, case::INTEGRATOR);
    assert_eq!(cy.max_step_halvings, case::MAX_STEP_HALVINGS);
    assert_eq!(cy.max_cycles, 1, "the embedded cycle is one engine cycle");
    assert!(cy.wear_update.is_none());
    assert_eq!(cy.crank_slider(), Some(case::crank::<f64>()));
    assert_eq!(cy.engine.speed_rpm, case::SPEED_RPM);
}

#[test]
fn memory_constants_are_the_steppers_need() {
    let need = MemReq {
        reals: case::REALS,
        indices: case::INDICES,
        flags: case::FLAGS,
    };
    assert_eq!(Stepper::memory(&case::bearing::<f64>().unwrap()), need);
    assert_eq!(Stepper::memory(&case::bearing::<f32>().unwrap()), need);
}

#[test]
fn loads_and_hole_are_the_harnesss() {
    let c = fixture();
    let cy = c.cycle.as_ref().unwrap();
    let hole = case::HOLE_ANGLE_DEG.to_radians();
    // Every step end, half step and an angle off the samples, past 720° too.
    for k in 0..=2 * 800 {
        let deg = 0.5 * k as f64 + 0.125;
        let (w, omega) = cy.load_at(deg);
        let (we, omega_e) = case::load_at(deg);
        // One curve, one formula: equal to the last bits.
        assert!(
            (w[0] - we[0]).abs() <= 1e-12 * w[0].abs().max(1.0),
            "{deg}: {w:?} {we:?}"
        );
        assert!(
            (w[1] - we[1]).abs() <= 1e-12 * w[1].abs().max(1.0),
            "{deg}: {w:?} {we:?}"
        );
        assert_eq!(omega, omega_e);
        let angle = cy.crankpin_hole_angle(hole, deg).unwrap();
        assert_eq!(case::supply_at(deg), case::supply(angle));
    }
}

#[test]
fn f64_cycle_is_the_harnesss() {
    // The same kernel calls in the same order: the same numbers.
    let (embedded, harness) = (embedded_run::<f64>(), harness_run());
    assert_eq!(embedded, harness);
}

#[test]
fn f32_cycle_agrees_with_f64() {
    let (f32_run, f64_run) = (embedded_run::<f32>().to_f64(), embedded_run::<f64>());
    assert_eq!(agreement::check(&f32_run, &f64_run, F64_RELATIVE), Ok(()));
    assert_eq!(f32_run.step_halvings, 0);
}

#[test]
fn agreement_catches_a_moved_figure() {
    let f = embedded_run::<f64>();
    let mut moved = f;
    moved.pofp *= 1.0 + 2.0 * F64_RELATIVE;
    assert_eq!(
        agreement::check(&moved, &f, F64_RELATIVE)
            .unwrap_err()
            .figure,
        "pofp_pa"
    );
    let mut shifted = f;
    shifted.moft_crank_deg += case::STEP_DEG;
    assert_eq!(
        agreement::check(&shifted, &f, F64_RELATIVE)
            .unwrap_err()
            .figure,
        "moft_crank_deg"
    );
    let mut nan = f;
    nan.max_eccentricity_ratio = f64::NAN;
    assert!(agreement::check(&nan, &f, F64_RELATIVE).is_err());
}
