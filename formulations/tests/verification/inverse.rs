//! Prescribed-load inverse problem: the equilibrium position returned by
//! `solve_load` reproduces the load in an independent forward solve from a
//! cold start (relative residual ≤ 1e-8, from the issue; the film tolerance
//! is 1e-10).

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::{OperatingPoint, SupplySpec};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::CavitationModel;
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, bearing};

fn check<C: CavitationModel<f64> + Copy>(model: C) {
    let groove = [SupplySpec::AxialGroove {
        angle: 1.5 * core::f64::consts::PI,
        pressure: 0.0,
    }];
    let b = bearing(model, DIAMETER, 72, 18, AxialBoundary::Ambient, &groove);
    let op = OperatingPoint::steady(OMEGA);
    for target in [[2000.0f64, 0.0], [-3000.0, 8000.0]] {
        let mut ws = Workspace::new(&b);
        let (mut state, mut scratch) = ws.split();
        let dir = target[1].atan2(target[0]) + core::f64::consts::FRAC_PI_4;
        let start = [0.5 * CLEARANCE * dir.cos(), 0.5 * CLEARANCE * dir.sin()];
        let eq = b
            .solve_load(&op, target, start, &mut state, &mut scratch)
            .expect("equilibrium");
        let mut cold = Workspace::new(&b);
        let (mut state, mut scratch) = cold.split();
        let fwd = b
            .solve_position(&op, eq.solution.displacement, &mut state, &mut scratch)
            .expect("forward");
        let w = target[0].hypot(target[1]);
        let residual = (fwd.load[0] - target[0]).hypot(fwd.load[1] - target[1]) / w;
        eprintln!(
            "{}: load {target:?}: eps {:.6}, {} Newton iterations on e, {} film solves, forward residual {residual:.2e}",
            C::NAME,
            eq.solution.eccentricity_ratio,
            eq.balance.iterations,
            eq.balance.film_solves
        );
        assert!(residual <= 1e-8, "forward residual {residual}");
    }
}

#[test]
fn complementarity_inverse_problem_reproduces_the_load() {
    check(Complementarity);
}

#[test]
fn p_theta_inverse_problem_reproduces_the_load() {
    check(PTheta::default());
}
