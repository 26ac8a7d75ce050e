//! A time step allocates nothing: after setup (bearing, workspace, stepper,
//! start), steps and commits of the stepper run on caller memory only. The
//! test binary's global allocator counts every allocation
//! (`allocation-counter`), and the count over 40 steps must be zero, for a
//! prescribed load (the bordered Newton or the outer iteration) and a
//! prescribed position, with moving supplies, under both formulations and
//! both linear solvers of the complementarity Newton.

use bigend_formulations::multigrid::Multigrid;
use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::SupplySpec;
use bigend_kernel::models::CavitationModel;
use bigend_kernel::stepper::{Integrator, StepInputs, StepState, StepTarget, Stepper};
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, OMEGA};
use crate::mass_balance::whirling_bearing;

fn steps_allocate_nothing<C: CavitationModel<f64>>(model: C) {
    // The counter sees allocations (else the check below could not fail).
    let probe = allocation_counter::measure(|| {
        core::hint::black_box(vec![0u8; 16]);
    });
    assert!(probe.count_total >= 1, "the counting allocator is in place");
    let b = whirling_bearing(model);
    let mut ws = Workspace::with_memory(b.grid().len(), Stepper::memory(&b));
    let (film, memory) = ws.split();
    let mut stepper = Stepper::new(&b, Integrator::Bdf2, OMEGA, memory).expect("stepper");
    let mut state = StepState {
        film,
        displacement: [0.3 * CLEARANCE, 0.0],
    };
    let hole = |angle: f64| {
        [SupplySpec::Hole {
            angle,
            z: 0.0,
            diameter: 0.004,
            pressure: 2e5,
        }]
    };
    stepper.start(&b, &hole(0.0), &mut state).expect("start");
    let dt = 2.0 * core::f64::consts::PI / OMEGA / 72.0;
    let info = allocation_counter::measure(|| {
        for step in 1..=40 {
            let t = step as f64 * dt;
            let a = 0.4 * OMEGA * t;
            let target = if step % 2 == 0 {
                StepTarget::Load([800.0 * a.cos(), 800.0 * a.sin()])
            } else {
                StepTarget::Displacement(state.displacement)
            };
            let supplies = hole(OMEGA * t);
            let inputs = StepInputs {
                target,
                journal_speed: OMEGA,
                dt,
                supplies: &supplies,
            };
            stepper.step(&b, &inputs, &mut state).expect("step");
            stepper.commit(&b, &state);
        }
    });
    eprintln!(
        "{}: {} allocations ({} bytes) in 40 steps",
        C::NAME,
        info.count_total,
        info.bytes_total
    );
    assert_eq!(info.count_total, 0, "a step allocated");
}

#[test]
fn complementarity_steps_allocate_nothing() {
    steps_allocate_nothing(Complementarity::new());
}

#[test]
fn multigrid_complementarity_steps_allocate_nothing() {
    steps_allocate_nothing(Complementarity::with_linear(Multigrid));
}

#[test]
fn p_theta_steps_allocate_nothing() {
    steps_allocate_nothing(PTheta::default());
}
