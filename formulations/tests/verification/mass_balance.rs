//! Transient squeeze with cavitation and reformation: over a run of
//! backward-Euler steps, the liquid volume in the film changes by exactly the
//! net boundary inflow, `V_N − V_0 = Σ_n Δt (Q_supply − Q_side)_n`. The
//! discrete scheme is conservative by construction, so the only error is the
//! film solver's residual: the tolerance 1e-9 of the film volume is the
//! issue's, and leaves room for 200 steps at a film tolerance of 1e-10.

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::{Bearing, OperatingPoint, SupplySpec};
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

/// Runs the whirl and asserts the volume balance (and that the film reformed).
///
/// Summing the discrete mass balance over the free nodes, the internal
/// fluxes cancel and each step gives `(a₀ V_{n+1} − V_hist)/Δt = Q_{n+1}`
/// with `Q` the net boundary inflow. Backward Euler telescopes to
/// `V_N − V_0 = Σ Δt Q`; BDF2 (constant steps, first step backward Euler)
/// to `(3/2 V_N − ½ V_{N−1}) − (3/2 V_1 − ½ V_0) + (V_1 − V_0) = Σ Δt Q`.
pub fn conserves_mass<C: CavitationModel<f64>>(b: &Bearing<f64, C>, integrator: Integrator) {
    let n = b.grid().len();
    let mut ws = Workspace::with_memory(n, Stepper::memory(b));
    let steps = 200;
    let period = 2.0 * core::f64::consts::PI / OMEGA;
    let dt = 2.0 * period / steps as f64;
    // Journal whirling at half speed while its eccentricity breathes 0.3 ↔ 0.8.
    let position = |t: f64| {
        let eps = 0.55 + 0.25 * (OMEGA * t).sin();
        let a = 0.5 * OMEGA * t;
        [eps * CLEARANCE * a.cos(), eps * CLEARANCE * a.sin()]
    };
    let supplies = [SupplySpec::AxialGroove {
        angle: GROOVE_ANGLE,
        pressure: 0.0,
    }];
    // The initial film: the steady solution at the start position.
    let v0 = {
        let (mut film, mut memory) = ws.split();
        let op = OperatingPoint::steady(OMEGA);
        b.solve_position(&op, position(0.0), &mut film, &mut memory)
            .expect("initial steady film")
            .liquid_volume
    };
    let (film, memory) = ws.split();
    let mut stepper = Stepper::new(b, integrator, OMEGA, memory).expect("stepper");
    let mut state = StepState {
        film,
        displacement: position(0.0),
    };
    stepper.start(b, &supplies, &mut state).expect("start");
    let mut was_cavitated = vec![false; n];
    let mut volumes = vec![v0];
    let mut inflow = 0.0;
    let mut reformations = 0;
    for step in 1..=steps {
        for (w, r) in was_cavitated
            .iter_mut()
            .zip(state.film.void_fraction.iter())
        {
            *w = *r > 1e-6;
        }
        let inputs = StepInputs {
            target: StepTarget::Displacement(position(step as f64 * dt)),
            journal_speed: OMEGA,
            dt,
            supplies: &supplies,
        };
        let sol = stepper
            .step(b, &inputs, &mut state)
            .expect("transient step")
            .solution;
        stepper.commit(b, &state);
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
        "{} {integrator:?}: volume change {change:.6e} m³, net inflow {inflow:.6e} m³, error {err:.2e} of the film volume, {reformations} node reformations",
        C::NAME
    );
    assert!(reformations > 0, "the run must reform cavitated film");
    assert!(err <= 1e-9, "mass balance error {err}");
}

#[test]
fn complementarity_conserves_mass_through_rupture_and_reformation() {
    check(Complementarity);
}

#[test]
fn p_theta_conserves_mass_through_rupture_and_reformation() {
    check(PTheta::default());
}
