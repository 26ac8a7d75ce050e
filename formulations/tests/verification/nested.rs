//! The nested cold start (`bigend_kernel::bearing::nested`) ends on the same
//! discrete solution as the cold solve, in fewer fine-grid iterations, at a
//! prescribed position and for a prescribed load, on bearings other than the
//! bench's (L/D = ½ and 2, supplies at 90° and 270°).
//!
//! The cold reference: the same solve from a guess that is not the zero one
//! only at an axial-edge node (its pressure is overwritten by the edge
//! condition before the first iteration), which skips the nested start.

use bigend_formulations::Complementarity;
use bigend_formulations::multigrid::Multigrid;
use bigend_kernel::bearing::{Bearing, Equilibrium, OperatingPoint, SupplySpec};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::CavitationModel;
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, bearing, rel};

/// A bearing of `L/D = ld` on `nt × nz` with an ambient groove at `groove` (rad).
fn grooved<C: CavitationModel<f64>>(
    model: C,
    ld: f64,
    groove: f64,
    nt: usize,
    nz: usize,
) -> Bearing<f64, C> {
    let supply = [SupplySpec::AxialGroove {
        angle: groove,
        pressure: 0.0,
    }];
    bearing(
        model,
        DIAMETER * ld,
        nt,
        nz,
        AxialBoundary::Ambient,
        &supply,
    )
}

/// The steady solve of `b` (at displacement `e`, or for `load` from `e`),
/// nested (zero guess) or cold.
fn solve<C: CavitationModel<f64>>(
    b: &Bearing<f64, C>,
    e: [f64; 2],
    load: Option<[f64; 2]>,
    nested: bool,
) -> Equilibrium<f64> {
    let mut ws = Workspace::new(b);
    if !nested {
        // Node (0, 0) lies on an axial edge: the solve overwrites it.
        ws.pressure[0] = 1.0;
    }
    let (mut state, mut memory) = ws.split();
    let op = OperatingPoint::steady(OMEGA);
    let elastic = bigend_kernel::elastic::Elastic::RIGID;
    match load {
        None => b.solve_position_with(&op, e, &elastic, &mut state, &mut memory),
        Some(w) => b.solve_load_with(&op, w, e, &elastic, &mut state, &mut memory),
    }
    .expect("steady solve converges")
}

fn agree<C: CavitationModel<f64>>(b: &Bearing<f64, C>, e: [f64; 2], load: Option<[f64; 2]>) {
    let cold = solve(b, e, load, false);
    let nested = solve(b, e, load, true);
    let (c, n) = (&cold.solution, &nested.solution);
    // The film tolerance 1e-10 on the scaled residuals leaves the integrals
    // about 1e-8 apart (the discrete operator's condition).
    assert!(
        rel(n.load_magnitude, c.load_magnitude) < 1e-7,
        "{n:?} {c:?}"
    );
    assert!(rel(n.max_pressure, c.max_pressure) < 1e-7);
    assert!((n.attitude_angle - c.attitude_angle).abs() < 1e-7);
    assert!((n.eccentricity_ratio - c.eccentricity_ratio).abs() < 1e-8);
    assert!(
        nested.balance.film.iterations < cold.balance.film.iterations,
        "nested {} vs cold {} fine iterations",
        nested.balance.film.iterations,
        cold.balance.film.iterations
    );
}

#[test]
fn position_solves_agree_with_the_cold_solve() {
    let pi = core::f64::consts::PI;
    for (ld, groove, eps) in [(0.5, 0.5 * pi, 0.8), (2.0, 1.5 * pi, 0.3)] {
        let e = [eps * CLEARANCE, 0.0];
        agree(
            &grooved(Complementarity::new(), ld, groove, 48, 13),
            e,
            None,
        );
        agree(
            &grooved(Complementarity::with_linear(Multigrid), ld, groove, 96, 24),
            e,
            None,
        );
    }
}

#[test]
fn load_solves_agree_with_the_cold_solve() {
    let pi = core::f64::consts::PI;
    let start = [0.5 * CLEARANCE * core::f64::consts::FRAC_1_SQRT_2; 2];
    agree(
        &grooved(
            Complementarity::with_linear(Multigrid),
            0.5,
            0.5 * pi,
            96,
            24,
        ),
        start,
        Some([3000.0, 0.0]),
    );
    agree(
        &grooved(Complementarity::new(), 1.0, pi, 64, 17),
        start,
        Some([2583.0, 0.0]),
    );
}
