//! One full engine cycle of `fixtures/hp-steel-12500.toml` (seed 000's steel
//! rod at 12500 rpm: 96 × 24 nodes, 1° steps, BDF2, linear complementarity
//! contact, crankpin hole moved every step, monolithic load balance where
//! the formulation has a Jacobian) under each cavitation formulation.
//!
//! Each measured iteration is one `bigend_harness::cycle::run_cycle` of the
//! case with `cycle.max_cycles = 1`: setup, the journal at the bore centre
//! with a flooded film, then 720 steps. Every iteration starts from the same
//! state, so the samples are independent and comparable. One cycle takes
//! about 9 s with complementarity (monolithic load balance) and about 22 s
//! with p-θ (outer iteration around whole p-θ solves) on the development
//! machine, so the group uses criterion's smallest sample size (10) with
//! flat sampling, one cycle per sample: about 3 and 7 minutes with warm-up.
//!
//! Set `BIGEND_BENCH_QUICK=1` for a smoke test: each formulation runs one
//! cycle, timed once and printed, instead of ten samples. `--test` (what CI
//! runs) also runs each cycle once.

use core::hint::black_box;
use core::time::Duration;
use std::path::Path;
use std::time::Instant;

use bigend_harness::Case;
use bigend_harness::case::Cavitation;
use bigend_harness::cycle::{CycleOutcome, run_cycle};
use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};

/// The benched case file.
const CASE_FILE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../fixtures/hp-steel-12500.toml"
);

/// Expected length of one cycle per formulation, s (sets the measurement time).
const CYCLE_SECONDS: [(Cavitation, u64); 2] =
    [(Cavitation::Complementarity, 16), (Cavitation::PTheta, 26)];

/// The case with formulation `cavitation`, stopped after one cycle.
fn one_cycle_case(file: &Path, cavitation: Cavitation) -> Case {
    let mut case = Case::load(file).expect("fixture loads");
    case.cavitation = cavitation;
    case.cycle.as_mut().expect("a cycle case").max_cycles = 1;
    case
}

/// One cycle of `case` from the centred, flooded start.
fn run(case: &Case, file: &Path) -> CycleOutcome {
    run_cycle(case, file, case.grid, "").expect("the cycle runs")
}

fn benches(c: &mut Criterion) {
    let file = Path::new(CASE_FILE);
    let quick = std::env::var_os("BIGEND_BENCH_QUICK").is_some();
    let mut group = c.benchmark_group("cycle/hp-steel-12500/96x24");
    group.sample_size(10).sampling_mode(SamplingMode::Flat);
    for (cavitation, seconds) in CYCLE_SECONDS {
        let case = one_cycle_case(file, cavitation);
        if quick {
            let start = Instant::now();
            let outcome = run(&case, file);
            println!(
                "cycle/hp-steel-12500/96x24/{}: one cycle in {:.2} s (BIGEND_BENCH_QUICK: one run, not sampled; {} film iterations)",
                cavitation.name(),
                start.elapsed().as_secs_f64(),
                outcome.total_newton_iterations
            );
            continue;
        }
        group
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(10 * seconds));
        group.bench_function(cavitation.name(), |bench| {
            bench.iter(|| black_box(run(&case, file)))
        });
    }
    group.finish();
}

criterion_group!(cycle, benches);
criterion_main!(cycle);
