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
    check(Complementarity::new());
}

#[test]
fn p_theta_inverse_problem_reproduces_the_load() {
    check(PTheta::default());
}

/// The monolithic load balance (film and position in one bordered Newton
/// system) lands on the outer iteration's answer, to the load tolerance,
/// with fewer film-Jacobian factorisations: the ROSS comparison bearing
/// (D = L = 50 mm, c = 50 µm, μ = 0.01 Pa s, 3000 rpm, 2583 N, groove at 180°).
#[test]
fn monolithic_load_balance_matches_outer_with_fewer_factorisations() {
    use bigend_kernel::film::{LoadBalance, SolverSettings};
    let groove = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 0.0,
    }];
    let target = [2583.0, 0.0];
    let op = OperatingPoint::steady(OMEGA);
    for nz in [24, 40] {
        let solve = |load_balance| {
            let b = bigend_kernel::bearing::Bearing::new(
                crate::common::spec(DIAMETER),
                96,
                nz,
                AxialBoundary::Ambient,
                &groove,
                SolverSettings {
                    load_balance,
                    ..SolverSettings::default()
                },
                Complementarity::new(),
                bigend_kernel::models::NoContact,
            )
            .expect("bearing");
            let mut ws = Workspace::new(&b);
            let (mut state, mut memory) = ws.split();
            let start = [0.5 * CLEARANCE * core::f64::consts::FRAC_1_SQRT_2; 2];
            b.solve_load(&op, target, start, &mut state, &mut memory)
                .expect("equilibrium")
        };
        let mono = solve(LoadBalance::Monolithic);
        let outer = solve(LoadBalance::Outer);
        let de = (mono.solution.displacement[0] - outer.solution.displacement[0])
            .hypot(mono.solution.displacement[1] - outer.solution.displacement[1])
            / CLEARANCE;
        eprintln!(
            "96 x {nz}: eps {:.8} (outer {:.8}), |de|/c {de:.2e}; factorisations {} vs {} (outer: {} film solves); load residual {:.1e} vs {:.1e}",
            mono.solution.eccentricity_ratio,
            outer.solution.eccentricity_ratio,
            mono.balance.factorizations,
            outer.balance.factorizations,
            outer.balance.film_solves,
            mono.balance.load_residual,
            outer.balance.load_residual,
        );
        assert!(mono.balance.load_residual <= 1e-9 && outer.balance.load_residual <= 1e-9);
        // Both satisfy |ΔW| ≤ 1e-9 |W|; the load map's slope at ε ≈ 0.6 turns
        // that into |Δe|/c of order 1e-9.
        assert!(de < 1e-7, "same position: {de}");
        assert!(mono.balance.factorizations < outer.balance.factorizations);
    }
}
