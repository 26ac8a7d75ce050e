//! Transient squeeze with cavitation and reformation: over a run of
//! backward-Euler steps, the liquid volume in the film changes by exactly the
//! net boundary inflow, `V_N − V_0 = Σ_n Δt (Q_supply − Q_side)_n`. The
//! discrete scheme is conservative by construction, so the only error is the
//! film solver's residual: the tolerance 1e-9 of the film volume is the
//! issue's, and leaves room for 200 steps at a film tolerance of 1e-10.

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::{Bearing, OperatingPoint, SupplySpec};
use bigend_kernel::elastic::{Compliance, Elastic};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::CavitationModel;
use bigend_kernel::stepper::{Integrator, StepInputs, StepState, StepTarget, Stepper};
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, bearing};

/// Shell angle of the supply groove of the whirling bearing.
const GROOVE_ANGLE: f64 = 0.5 * core::f64::consts::PI;

/// The whirling bearing of this test (L/D = 1/2, 48 × 9, groove at 90°).
pub fn whirling_bearing<C: CavitationModel<f64>>(model: C) -> Bearing<f64, C> {
    let groove = [SupplySpec::AxialGroove {
        angle: GROOVE_ANGLE,
        pressure: 0.0,
    }];
    bearing(
        model,
        0.5 * DIAMETER,
        48,
        9,
        AxialBoundary::Ambient,
        &groove,
    )
}

fn check<C: CavitationModel<f64>>(model: C) {
    let b = whirling_bearing(model);
    conserves_mass(&b, Integrator::BackwardEuler);
    conserves_mass(&b, Integrator::Bdf2);
}

/// The whirl: a prescribed journal path, half-speed whirl while the
/// eccentricity breathes 0.3 ↔ 0.8 (two journal revolutions).
fn whirl(t: f64) -> [f64; 2] {
    let eps = 0.55 + 0.25 * (OMEGA * t).sin();
    let a = 0.5 * OMEGA * t;
    [eps * CLEARANCE * a.cos(), eps * CLEARANCE * a.sin()]
}

/// Conservation through rupture and reformation on the whirl of [`whirl`]
/// (prescribed positions), for either integrator.
pub fn conserves_mass<C: CavitationModel<f64>>(b: &Bearing<f64, C>, integrator: Integrator) {
    let target = |t: f64| StepTarget::Displacement(whirl(t));
    conserves_mass_along(b, integrator, &target, &Elastic::RIGID, 1e-9);
}

/// An engine-like load cycle (two journal revolutions, the "720°"): a load
/// whose magnitude swings 0.4–1.6 kN twice while it turns at 0.3 of the
/// journal speed, with the position found by the load balance at every step.
fn load_cycle(t: f64) -> StepTarget<f64> {
    let a = 0.3 * OMEGA * t;
    let w = 1000.0 * (1.0 + 0.6 * (OMEGA * t).cos());
    StepTarget::Load([w * a.cos(), w * a.sin()])
}

/// Issue item: mass balance over a whole load cycle with cavitation,
/// relative ≤ 1e-8 of the film volume (the film tolerance 1e-10 over 200
/// steps leaves far less).
fn conserves_mass_over_a_load_cycle<C: CavitationModel<f64>>(model: C) {
    let b = whirling_bearing(model);
    for integrator in [Integrator::BackwardEuler, Integrator::Bdf2] {
        conserves_mass_along(&b, integrator, &load_cycle, &Elastic::RIGID, 1e-8);
    }
}

/// Issue 9 item: the same load cycle on a deforming bore (a Winkler liner
/// giving way by about 0.1 c at 3 MPa, and ring-like modes), with the same
/// tolerance as rigid: the storage term sees the deformed gap, so the
/// squeeze of the deforming bore is in the balance; the load balance holds
/// at every step (the step converges only when it does).
fn conserves_mass_with_elasticity<C: CavitationModel<f64>>(model: C) {
    let b = whirling_bearing(model);
    let (shapes, values) = crate::elastic::ring_modes(48, 9, 1e-8);
    let compliances = [
        Compliance::Winkler {
            per_pressure: 0.1 * CLEARANCE / 3e6,
        },
        Compliance::Modal {
            shapes: &shapes,
            values: &values,
        },
    ];
    for compliance in compliances {
        let elastic = Elastic {
            compliance,
            offset: None,
        };
        conserves_mass_along(&b, Integrator::Bdf2, &load_cycle, &elastic, 1e-8);
    }
}

#[test]
fn complementarity_conserves_mass_with_elasticity() {
    conserves_mass_with_elasticity(Complementarity::new());
}

#[test]
fn p_theta_conserves_mass_with_elasticity() {
    conserves_mass_with_elasticity(PTheta::default());
}

#[test]
fn complementarity_conserves_mass_over_a_load_cycle() {
    conserves_mass_over_a_load_cycle(Complementarity::new());
}

#[test]
fn p_theta_conserves_mass_over_a_load_cycle() {
    conserves_mass_over_a_load_cycle(PTheta::default());
}

/// Runs 200 steps over two journal revolutions from the steady film at the
/// whirl's start position, towards `target(t)` (a position or a load), and
/// asserts the volume balance to `tolerance` of the film volume, and that
/// the film ruptured and reformed.
///
/// Summing the discrete mass balance over the free nodes, the internal
/// fluxes cancel and each step gives `(a₀ V_{n+1} − V_hist)/Δt = Q_{n+1}`
/// with `Q` the net boundary inflow. Backward Euler telescopes to
/// `V_N − V_0 = Σ Δt Q`; BDF2 (constant steps, first step backward Euler)
/// to `(3/2 V_N − ½ V_{N−1}) − (3/2 V_1 − ½ V_0) + (V_1 − V_0) = Σ Δt Q`.
fn conserves_mass_along<C: CavitationModel<f64>>(
    b: &Bearing<f64, C>,
    integrator: Integrator,
    target: &dyn Fn(f64) -> StepTarget<f64>,
    elastic: &Elastic<'_, f64>,
    tolerance: f64,
) {
    let n = b.grid().len();
    let mut ws = Workspace::with_memory(n, Stepper::memory_with(b, elastic));
    let steps = 200;
    let period = 2.0 * core::f64::consts::PI / OMEGA;
    let dt = 2.0 * period / steps as f64;
    let position = whirl;
    let supplies = [SupplySpec::AxialGroove {
        angle: GROOVE_ANGLE,
        pressure: 0.0,
    }];
    // The initial film: the steady solution at the start position.
    let v0 = {
        let (mut film, mut memory) = ws.split();
        let op = OperatingPoint::steady(OMEGA);
        b.solve_position_with(&op, position(0.0), elastic, &mut film, &mut memory)
            .expect("initial steady film")
            .solution
            .liquid_volume
    };
    let (film, memory) = ws.split();
    let mut stepper = Stepper::new(b, integrator, OMEGA, memory).expect("stepper");
    let mut state = StepState {
        film,
        displacement: position(0.0),
    };
    stepper
        .start(b, &supplies, elastic, &mut state, &mut ())
        .expect("start");
    let mut was_cavitated = vec![false; n];
    let mut volumes = vec![v0];
    let mut inflow = 0.0;
    let mut reformations = 0;
    let mut elastic_passes = 0;
    for step in 1..=steps {
        for (w, r) in was_cavitated
            .iter_mut()
            .zip(state.film.void_fraction.iter())
        {
            *w = *r > 1e-6;
        }
        let inputs = StepInputs {
            target: target(step as f64 * dt),
            journal_speed: OMEGA,
            dt,
            supplies: &supplies,
            elastic: *elastic,
        };
        let report = stepper
            .step(b, &inputs, &mut state)
            .unwrap_or_else(|e| panic!("step {step} ({}): {e:?}", elastic.compliance.name()));
        let sol = report.solution;
        elastic_passes += report.balance.elastic_iterations;
        stepper.commit(b, &state, &mut ());
        inflow += dt * (sol.supply_flow - sol.side_flow);
        volumes.push(sol.liquid_volume);
        reformations += was_cavitated
            .iter()
            .zip(state.film.void_fraction.iter())
            .filter(|(w, r)| **w && **r <= 1e-6)
            .count();
    }
    let v = |k: usize| volumes[k];
    let change = match integrator {
        Integrator::BackwardEuler => v(steps) - v(0),
        Integrator::Bdf2 => {
            (1.5 * v(steps) - 0.5 * v(steps - 1)) - (1.5 * v(1) - 0.5 * v(0)) + (v(1) - v(0))
        }
    };
    let err = (change - inflow).abs() / v0;
    eprintln!(
        "{} {integrator:?}: volume change {change:.6e} m³, net inflow {inflow:.6e} m³, error {err:.2e} of the film volume, {reformations} node reformations, {elastic_passes} elastic passes, max deflection {:.3e} m",
        C::NAME,
        state
            .film
            .deflection
            .iter()
            .fold(0.0f64, |m, d| m.max(d.abs()))
    );
    assert!(reformations > 0, "the run must reform cavitated film");
    assert!(err <= tolerance, "mass balance error {err}");
}

#[test]
fn complementarity_conserves_mass_through_rupture_and_reformation() {
    check(Complementarity::new());
}

#[test]
fn p_theta_conserves_mass_through_rupture_and_reformation() {
    check(PTheta::default());
}
