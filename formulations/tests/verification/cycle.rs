//! The transient stepper with a prescribed load: pure squeeze against the
//! integrated closed form, temporal order of both integrators, and a
//! rotating load against the static one.

use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::{Bearing, OperatingPoint, SupplySpec};
use bigend_kernel::elastic::Elastic;
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::CavitationModel;
use bigend_kernel::stepper::{Integrator, StepInputs, StepState, StepTarget, Stepper};
use bigend_kernel::workspace::Workspace;

use crate::common::{CLEARANCE, DIAMETER, OMEGA, VISCOSITY, bearing, rel};

/// Runs `steps` steps of length `dt` under load `load(t)` at journal speed
/// `omega`, from the journal at the centre with a flooded film; returns the
/// eccentricity ratio after every step (`None` from the step that failed).
#[allow(clippy::too_many_arguments)]
fn run<C: CavitationModel<f64>>(
    b: &Bearing<f64, C>,
    integrator: Integrator,
    supplies: &[SupplySpec<f64>],
    omega: f64,
    reference_speed: f64,
    dt: f64,
    steps: usize,
    load: impl Fn(f64) -> [f64; 2],
) -> Vec<Option<f64>> {
    let mut ws = Workspace::with_memory(b.grid().len(), Stepper::memory(b));
    let (film, memory) = ws.split();
    let mut stepper = Stepper::new(b, integrator, reference_speed, memory).expect("stepper");
    let mut state = StepState {
        film,
        displacement: [0.0, 0.0],
    };
    stepper
        .start(b, supplies, &Elastic::RIGID, &mut state, &mut ())
        .expect("start");
    let mut eps = Vec::with_capacity(steps);
    for step in 1..=steps {
        let inputs = StepInputs {
            target: StepTarget::Load(load(step as f64 * dt)),
            journal_speed: omega,
            dt,
            supplies,
            elastic: Elastic::RIGID,
        };
        match stepper.step(b, &inputs, &mut state) {
            Ok(report) => {
                stepper.commit(b, &state, &mut ());
                eps.push(Some(report.solution.eccentricity_ratio));
            }
            Err(e) => {
                eprintln!("step {step} failed: {e}");
                eps.push(None);
                break;
            }
        }
    }
    eps
}

/// Pure squeeze of a long journal under a constant load `W` along `x`
/// (sealed ends, a groove at a pressure that keeps the film full): the
/// closed form `W/L = 12 π μ R³ ė/(c³ (1 − ε²)^1.5)` integrates to
/// `t(ε) = (12 π μ R³ L/(W c²)) ε/√(1 − ε²)`, so ε = 0.5 is reached at
/// `t* = K/√3`, `K = 12 π μ R³ L/(W c²)`.
///
/// Tolerance 2 % on the time (issue); the spatial error at 180 nodes is
/// ~5e-5 (long-bearing squeeze test). The temporal order is observed on
/// the same grid from `ε(t*)` at 20, 40 and 80 steps,
/// `log2(|ε₂₀ − ε₄₀| / |ε₄₀ − ε₈₀|)` (the spatial error cancels): ≈ 1 for
/// backward Euler and ≈ 2 for BDF2 (accepted within ±0.2).
fn squeeze_time_and_order<C: CavitationModel<f64> + Copy>(model: C) {
    let r = DIAMETER / 2.0;
    let length = DIAMETER;
    let w = 2000.0;
    let k = 12.0 * core::f64::consts::PI * VISCOSITY * r.powi(3) * length / (w * CLEARANCE.powi(2));
    let t_star = k / 3f64.sqrt();
    let supply = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 20.0 * w / (length * DIAMETER),
    }];
    let b = bearing(model, length, 180, 3, AxialBoundary::Sealed, &supply);
    let reference_speed = 1.0 / t_star;
    for (integrator, order) in [(Integrator::BackwardEuler, 1.0), (Integrator::Bdf2, 2.0)] {
        let mut ends = Vec::new();
        for steps in [20usize, 40, 80] {
            let eps = run(
                &b,
                integrator,
                &supply,
                0.0,
                reference_speed,
                t_star / steps as f64,
                steps,
                |_| [w, 0.0],
            );
            let eps: Vec<f64> = eps.into_iter().map(|e| e.expect("squeeze step")).collect();
            let end = eps[steps - 1];
            // Time at which ε = 0.5 by linear interpolation between steps.
            let dt = t_star / steps as f64;
            let i = eps.iter().position(|e| *e >= 0.5).unwrap_or(steps - 1);
            let (e0, t0) = if i == 0 {
                (0.0, 0.0)
            } else {
                (eps[i - 1], i as f64 * dt)
            };
            let t_half = t0 + (0.5 - e0) / (eps[i] - e0) * dt;
            eprintln!(
                "{} {integrator:?} {steps} steps: eps(t*) = {end:.6}, t(0.5) = {t_half:.6e} s vs {t_star:.6e} s ({:+.3} %)",
                C::NAME,
                100.0 * (t_half / t_star - 1.0)
            );
            assert!(
                rel(t_half, t_star) < 0.02,
                "time to eps 0.5: {t_half} vs {t_star}"
            );
            ends.push(end);
        }
        let observed = ((ends[0] - ends[1]) / (ends[1] - ends[2])).abs().log2();
        eprintln!("{} {integrator:?}: observed order {observed:.3}", C::NAME);
        assert!(
            (observed - order).abs() < 0.2,
            "order {observed} vs {order}"
        );
    }
}

#[test]
fn complementarity_squeeze_time_and_order() {
    squeeze_time_and_order(Complementarity::new());
}

#[test]
fn p_theta_squeeze_time_and_order() {
    squeeze_time_and_order(PTheta::default());
}

/// A load of constant magnitude rotating at the journal speed: in the frame
/// of the load the journal stands still and the bore turns backwards at the
/// same speed, so once periodic the eccentricity ratio is that of the same
/// static load (mirrored). Rotating at half the journal speed the wedge
/// vanishes (`ω_j + ω_b − 2 ω_load = 0`) and the journal sinks towards the
/// wall. No groove: the film is fed from the axial edges at 0.2 MPa (a
/// groove fixed in the bore would break the equivalence). Tolerance 1 %
/// (issue); 72 steps per revolution of BDF2.
fn rotating_load<C: CavitationModel<f64> + Copy>(model: C) {
    let spec_length = 0.5 * DIAMETER;
    let mut spec = crate::common::spec(spec_length);
    spec.ambient_pressure = 2e5;
    let b = Bearing::new(
        spec,
        48,
        9,
        AxialBoundary::Ambient,
        &[],
        bigend_kernel::film::SolverSettings::default(),
        model,
        bigend_kernel::models::NoContact,
    )
    .expect("bearing");
    let w0 = 1500.0;
    // A cycle may pass through zero load: the centred journal stays centred.
    let period = 2.0 * core::f64::consts::PI / OMEGA;
    let floating = run(
        &b,
        Integrator::Bdf2,
        &[],
        OMEGA,
        OMEGA,
        period / 72.0,
        5,
        |_| [0.0; 2],
    );
    assert!(
        floating.iter().all(|e| e.is_some_and(|e| e < 1e-6)),
        "zero load: {floating:?}"
    );
    // The static reference.
    let mut ws = Workspace::new(&b);
    let (mut state, mut memory) = ws.split();
    let steady = b
        .solve_load(
            &OperatingPoint::steady(OMEGA),
            [w0, 0.0],
            [0.3 * CLEARANCE, 0.3 * CLEARANCE],
            &mut state,
            &mut memory,
        )
        .expect("static load")
        .solution
        .eccentricity_ratio;
    let per_rev = 72;
    let revolutions = 6;
    let dt = period / per_rev as f64;
    let rotating = |speed: f64| {
        move |t: f64| {
            let a = speed * t;
            [w0 * a.cos(), w0 * a.sin()]
        }
    };
    let orbit = |load_speed: f64| {
        run(
            &b,
            Integrator::Bdf2,
            &[],
            OMEGA,
            OMEGA,
            dt,
            per_rev * revolutions,
            rotating(load_speed),
        )
    };
    let synchronous = orbit(OMEGA);
    let last = synchronous
        .last()
        .copied()
        .flatten()
        .expect("synchronous run");
    let one_rev_before = synchronous[synchronous.len() - 1 - per_rev].expect("periodic");
    eprintln!(
        "{}: synchronous load eps {last:.5} (one revolution before {one_rev_before:.5}), static {steady:.5}",
        C::NAME
    );
    assert!(
        rel(last, steady) < 0.01,
        "synchronous {last} vs static {steady}"
    );
    let half = orbit(0.5 * OMEGA);
    let reached: Vec<f64> = half.iter().flatten().copied().collect();
    let top = reached.iter().fold(0.0f64, |a, e| a.max(*e));
    eprintln!(
        "{}: half-speed load: eps climbs to {top:.4} in {} steps{}",
        C::NAME,
        reached.len(),
        if reached.len() < half.len() {
            " (then a step failed at the wall)"
        } else {
            ""
        }
    );
    // Climbing all the way (not periodic): every revolution ends higher, up
    // to ε > 0.85 (where p-θ's outer load balance, limited by the film
    // tolerance, stops converging at the wall; complementarity goes on to
    // ε ≈ 0.99).
    let ends: Vec<f64> = reached.iter().step_by(per_rev / 4).copied().collect();
    assert!(ends.windows(2).all(|w| w[1] > w[0]), "climbing: {ends:?}");
    assert!(
        top > 0.85 && top > steady + 0.05,
        "a half-speed load sinks the journal: eps {top}"
    );
}

#[test]
fn complementarity_rotating_load() {
    rotating_load(Complementarity::new());
}

#[test]
fn p_theta_rotating_load() {
    rotating_load(PTheta::default());
}
