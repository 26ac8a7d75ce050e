//! Pure squeeze of a non-rotating journal, full film, against the long-bearing
//! closed form `W/L = 12 π μ R³ ė / (c³ (1 − ε²)^1.5)`
//! (`fixtures/reference/analytic.md`).
//!
//! The problem is made exactly one-dimensional: sealed axial ends
//! (`∂p/∂z = 0`) and one flooded groove line whose supply pressure is high
//! enough that nothing cavitates (a uniform pressure adds no net force on a
//! full circle). One backward-Euler step from `e − ė Δt` to `e` gives the exact
//! squeeze term, since the gap is linear in `e`. Tolerance 1 % (issue); the
//! discretisation error at 180 nodes is far smaller.

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::{OperatingPoint, SupplySpec};
use bigend_kernel::elastic::Elastic;
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::CavitationModel;
use bigend_kernel::stepper::{Integrator, StepInputs, StepState, StepTarget, Stepper};
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, VISCOSITY, bearing, rel};

fn check<C: CavitationModel<f64>>(model: C) {
    let (eps, e_dot, dt): (f64, f64, f64) = (0.5, 1e-3, 1e-6);
    let r = DIAMETER / 2.0;
    let length = DIAMETER;
    let w_ref = 12.0 * core::f64::consts::PI * VISCOSITY * r.powi(3) * e_dot * length
        / (CLEARANCE.powi(3) * (1.0 - eps * eps).powf(1.5));
    let supply = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 10.0 * w_ref / (length * DIAMETER),
    }];
    let b = bearing(model, length, 180, 3, AxialBoundary::Sealed, &supply);
    let op = OperatingPoint {
        journal_speed: 0.0,
        reference_speed: e_dot / CLEARANCE,
    };
    let mut ws = Workspace::with_memory(b.grid().len(), Stepper::memory(&b));
    let (film, memory) = ws.split();
    let mut stepper =
        Stepper::new(&b, Integrator::BackwardEuler, op.reference_speed, memory).expect("stepper");
    // The previous step: a full film (r = 0) at e_old.
    let mut state = StepState {
        film,
        displacement: [(eps * CLEARANCE) - e_dot * dt, 0.0],
    };
    stepper
        .start(&b, &supply, &Elastic::RIGID, &mut state, &mut ())
        .expect("start");
    let inputs = StepInputs {
        target: StepTarget::Displacement([eps * CLEARANCE, 0.0]),
        journal_speed: 0.0,
        dt,
        supplies: &supply,
        elastic: Elastic::RIGID,
    };
    let sol = stepper
        .step(&b, &inputs, &mut state)
        .expect("squeeze step")
        .solution;
    eprintln!(
        "{}: squeeze W {:.3} N (closed form {w_ref:.3} N), Wy {:.3e}, cavitated {}",
        C::NAME,
        sol.load[0],
        sol.load[1],
        sol.cavitated_fraction
    );
    assert_eq!(
        sol.cavitated_fraction, 0.0,
        "the supply pressure keeps the film full"
    );
    assert!(
        rel(sol.load[0], w_ref) < 0.01,
        "squeeze load {} vs {w_ref}",
        sol.load[0]
    );
    assert!(
        sol.load[1].abs() < 1e-6 * w_ref,
        "no load across the line of motion"
    );
}

#[test]
fn complementarity_matches_long_bearing_squeeze() {
    check(Complementarity::new());
}

#[test]
fn p_theta_matches_long_bearing_squeeze() {
    check(PTheta::default());
}
