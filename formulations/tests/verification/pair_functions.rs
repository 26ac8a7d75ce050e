//! The two pair functions of the complementarity Newton
//! (`PairFunction::Minimum`, the default, and `FischerBurmeister`) have the
//! same zeros, so they must give the same discrete film; the point of the
//! minimum is fewer Newton iterations on warm transient steps (a cold start
//! runs Fischer–Burmeister under either, so only transient steps differ).
//!
//! Tolerance: both solves converge to residuals of 1e-10 (a factor 3.5
//! apart between the two measures) and the load balance to 1e-9 of the
//! load, which the load map turns into positions of order 1e-9 c; `1e-8 c`
//! leaves an order of magnitude.

use bigend_formulations::Complementarity;
use bigend_formulations::complementarity::PairFunction;
use bigend_kernel::bearing::SupplySpec;
use bigend_kernel::elastic::Elastic;
use bigend_kernel::stepper::{Integrator, StepInputs, StepState, StepTarget, Stepper};
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, OMEGA};
use crate::mass_balance::whirling_bearing;

const FB: PairFunction = PairFunction::FischerBurmeister;

/// Runs the load cycle of the mass-balance test (200 BDF2 steps, load
/// balance at every step) and returns the positions and the Newton
/// iterations of all steps.
fn load_cycle_run(model: Complementarity) -> (Vec<[f64; 2]>, u32) {
    let b = whirling_bearing(model);
    let n = b.grid().len();
    let mut ws = Workspace::with_memory(n, Stepper::memory(&b));
    let supplies = [SupplySpec::AxialGroove {
        angle: 0.5 * core::f64::consts::PI,
        pressure: 0.0,
    }];
    let steps = 200;
    let dt = 4.0 * core::f64::consts::PI / OMEGA / f64::from(steps);
    let (film, memory) = ws.split();
    let mut stepper = Stepper::new(&b, Integrator::Bdf2, OMEGA, memory).expect("stepper");
    let mut state = StepState {
        film,
        displacement: [0.5 * CLEARANCE, 0.0],
    };
    stepper
        .start(&b, &supplies, &Elastic::RIGID, &mut state, &mut ())
        .expect("start");
    let (mut positions, mut iterations) = (Vec::new(), 0);
    for step in 1..=steps {
        let t = f64::from(step) * dt;
        let (a, w) = (0.3 * OMEGA * t, 1000.0 * (1.0 + 0.6 * (OMEGA * t).cos()));
        let inputs = StepInputs {
            target: StepTarget::Load([w * a.cos(), w * a.sin()]),
            journal_speed: OMEGA,
            dt,
            supplies: &supplies,
            elastic: Elastic::RIGID,
        };
        let report = stepper
            .step(&b, &inputs, &mut state)
            .unwrap_or_else(|e| panic!("step {step}: {e:?}"));
        stepper.commit(&b, &state, &mut ());
        iterations += report.balance.film_iterations;
        positions.push(state.displacement);
    }
    (positions, iterations)
}

#[test]
fn min_steps_follow_the_same_orbit_in_fewer_iterations() {
    let (orbit_min, it_min) = load_cycle_run(Complementarity::new());
    let (orbit_fb, it_fb) = load_cycle_run(Complementarity::new().with_pair(FB));
    let gap = orbit_min
        .iter()
        .zip(&orbit_fb)
        .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]) / CLEARANCE)
        .fold(0.0f64, f64::max);
    eprintln!(
        "load cycle, 200 steps: max |Δe|/c {gap:.1e}; Newton iterations min {it_min}, FB {it_fb}"
    );
    assert!(gap <= 1e-8, "orbits differ by {gap:e} c");
    assert!(it_min < it_fb, "min {it_min} vs FB {it_fb} iterations");
}
