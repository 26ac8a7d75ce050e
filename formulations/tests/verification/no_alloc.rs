//! A time step allocates nothing: after setup (bearing, workspace, stepper,
//! start), steps and commits of the stepper run on caller memory only. The
//! test binary's global allocator counts every allocation
//! (`allocation-counter`), and the count over 40 steps must be zero, for a
//! prescribed load (the bordered Newton or the outer iteration) and a
//! prescribed position, with moving supplies, under both formulations and
//! the block-cyclic and multigrid linear solvers of the complementarity Newton.
//! Both damage laws (the CDI and Archard wear, as a tuple) observe every
//! commit on storage made before the count.
//!
//! With the sparse LU (feature `sparse`) the symbolic analysis and the
//! factor storage are set up by the first factorisation on a grid, which
//! is the first step here (`start` factors nothing), so that step counts
//! as setup. faer's simplicial LU then refills its vectors in place
//! (measured: no allocation in the following steps); its supernodal LU
//! allocates the update matrices of every supernode at every
//! factorisation, and without faer's `std` feature gemm allocates its
//! packing buffer at every call: the test reports that count rather than
//! forbids it.

use bigend_formulations::multigrid::Multigrid;
use bigend_formulations::{ArchardWear, CavitationDamageIndex, Complementarity, PTheta};
use bigend_kernel::bearing::SupplySpec;
use bigend_kernel::damage::Damage;
use bigend_kernel::elastic::{Compliance, Elastic};
use bigend_kernel::models::CavitationModel;
use bigend_kernel::stepper::{Integrator, StepInputs, StepState, StepTarget, Stepper};
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, OMEGA};
use crate::mass_balance::whirling_bearing;

fn steps_allocate_nothing<C: CavitationModel<f64>>(model: C, setup_steps: usize) {
    assert_eq!(
        step_allocations(model, setup_steps, &Elastic::RIGID),
        0,
        "a step allocated"
    );
}

/// With a compliance (issue 9): the modal Newton and the Anderson iteration
/// run on the stepper's memory too, with a Winkler liner and ring-like
/// modes, under both formulations.
fn elastic_steps_allocate_nothing<C: CavitationModel<f64> + Copy>(model: C) {
    let (shapes, values) = crate::elastic::ring_modes(48, 9, 5e-9);
    for compliance in [
        Compliance::Winkler {
            per_pressure: 0.1 * CLEARANCE / 3e6,
        },
        Compliance::Modal {
            shapes: &shapes,
            values: &values,
        },
    ] {
        let elastic = Elastic {
            compliance,
            offset: None,
        };
        assert_eq!(step_allocations(model, 0, &elastic), 0, "a step allocated");
    }
}

#[test]
fn complementarity_elastic_steps_allocate_nothing() {
    elastic_steps_allocate_nothing(Complementarity::new());
}

#[test]
fn p_theta_elastic_steps_allocate_nothing() {
    elastic_steps_allocate_nothing(PTheta::default());
}

/// Allocations in 40 steps of the stepper after setup and `setup_steps`
/// unmeasured steps (module docs), with elastic inputs `elastic`.
fn step_allocations<C: CavitationModel<f64>>(
    model: C,
    setup_steps: usize,
    elastic: &Elastic<'_, f64>,
) -> u64 {
    // The counter sees allocations (else the check below could not fail).
    let probe = allocation_counter::measure(|| {
        core::hint::black_box(vec![0u8; 16]);
    });
    assert!(probe.count_total >= 1, "the counting allocator is in place");
    let b = whirling_bearing(model);
    let mut ws = Workspace::with_memory(b.grid().len(), Stepper::memory_with(&b, elastic));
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
    // Both damage laws observe every commit, on storage made here.
    type Laws = (CavitationDamageIndex<f64>, ArchardWear<f64>);
    let n = b.grid().len();
    let (mut maps, mut own) = (
        vec![0.0; Damage::<f64, Laws>::maps_len(n)],
        vec![0.0; Damage::<f64, Laws>::state_len(n)],
    );
    let laws = (
        CavitationDamageIndex::default(),
        ArchardWear { coefficient: 1e-17 },
    );
    let mut damage = Damage::new(laws, b.grid(), &mut maps, &mut own).expect("damage storage");
    stepper
        .start(&b, &hole(0.0), elastic, &mut state, &mut damage)
        .expect("start");
    let dt = 2.0 * core::f64::consts::PI / OMEGA / 72.0;
    let mut step_at = |step: usize| {
        let t = step as f64 * dt;
        let a = 0.4 * OMEGA * t;
        let target = if step.is_multiple_of(2) {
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
            elastic: *elastic,
        };
        stepper.step(&b, &inputs, &mut state).expect("step");
        stepper.commit(&b, &state, &mut damage);
    };
    for step in 1..=setup_steps {
        step_at(step);
    }
    let info = allocation_counter::measure(|| {
        for step in setup_steps + 1..=setup_steps + 40 {
            step_at(step);
        }
    });
    eprintln!(
        "{}: {} allocations ({} bytes) in 40 steps",
        C::NAME,
        info.count_total,
        info.bytes_total
    );
    info.count_total
}

#[test]
fn complementarity_steps_allocate_nothing() {
    steps_allocate_nothing(Complementarity::new(), 0);
}

#[test]
fn multigrid_complementarity_steps_allocate_nothing() {
    steps_allocate_nothing(Complementarity::with_linear(Multigrid), 0);
}

#[test]
fn p_theta_steps_allocate_nothing() {
    steps_allocate_nothing(PTheta::default(), 0);
}

#[cfg(feature = "sparse")]
#[test]
fn sparse_simplicial_steps_allocate_nothing() {
    use bigend_formulations::linear::sparse_lu::{Method, SparseLu};
    steps_allocate_nothing(
        Complementarity::with_linear(SparseLu::with_method(Method::Simplicial)),
        1,
    );
}

#[cfg(feature = "sparse")]
#[test]
fn sparse_supernodal_step_allocations_are_bounded() {
    use bigend_formulations::linear::sparse_lu::{Method, SparseLu};
    let count = step_allocations(
        Complementarity::with_linear(SparseLu::with_method(Method::Supernodal)),
        1,
        &Elastic::RIGID,
    );
    // The update matrices of the supernodes and gemm's packing buffers, at
    // every factorisation (module docs).
    eprintln!("supernodal sparse LU: {count} allocations in 40 steps");
    assert!(
        count > 0,
        "faer's supernodal LU allocated nothing: tighten this test"
    );
}
