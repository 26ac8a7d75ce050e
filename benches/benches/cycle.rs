//! One full engine cycle of `fixtures/hp-steel-12500.toml` (seed 000's steel
//! rod at 12500 rpm: 96 × 24 nodes, 1° steps, BDF2, linear complementarity
//! contact, crankpin hole moved every step, monolithic load balance where
//! the formulation has a Jacobian) under each cavitation formulation, on a
//! rigid bore; and one of `hp-titanium-12500` (complementarity) rigid, with
//! its fixture's ring compliance (11 modes) and with 31 ring modes
//! (issue 9: elastic against rigid).
//!
//! Each measured iteration is one `bigend_harness::cycle::run_cycle` of the
//! case with `cycle.max_cycles = 1`: setup, the journal at the bore centre
//! with a flooded film, then 720 steps. Every iteration starts from the same
//! state, so the samples are independent and comparable. One cycle takes
//! 3–4 s rigid with complementarity (monolithic load balance), 6–10 s with
//! the ring compliances and about 22 s with p-θ (outer iteration around
//! whole p-θ solves) on the development machine, so the group uses
//! criterion's smallest sample size (10) with flat sampling and a
//! measurement time of ten times an entry's expected cycle (`Entry::seconds`),
//! about one cycle per sample: a cycle faster than expected is sampled
//! more often (criterion fills the measurement time), so keep the
//! expectations near the measured cycles.
//!
//! Set `BIGEND_BENCH_QUICK=1` for a smoke test: each entry runs one cycle
//! on the grid halved in both directions (48 × 12: the same code paths at
//! about a sixth of the cost), timed once and printed, instead of ten
//! samples; its times are not the bench's. `--test` without it runs each
//! cycle once on the fixture's grid.

use core::hint::black_box;
use core::time::Duration;
use std::path::Path;
use std::time::Instant;

use bigend_harness::Case;
use bigend_harness::case::{Cavitation, ElasticInput};
use bigend_harness::cycle::{CycleOutcome, run_cycle};
use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};

/// A fixture file of this workspace.
fn fixture(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fixtures")
        .join(format!("{name}.toml"))
}

/// One benched cycle: its name, fixture, formulation, compliance, and the
/// expected length of one cycle, s (sets the measurement time).
struct Entry {
    group: &'static str,
    name: &'static str,
    fixture: &'static str,
    cavitation: Cavitation,
    elastic: fn(&ElasticInput) -> ElasticInput,
    seconds: u64,
}

/// The fixture's compliance as it is.
fn as_given(e: &ElasticInput) -> ElasticInput {
    e.clone()
}

/// A rigid bore.
fn rigid(_: &ElasticInput) -> ElasticInput {
    ElasticInput::Rigid
}

/// The fixture's ring with orders up to 16: 31 modes (the "32").
fn ring_31_modes(e: &ElasticInput) -> ElasticInput {
    match e.clone() {
        ElasticInput::Ring {
            modulus,
            thickness,
            width,
            ..
        } => ElasticInput::Ring {
            modulus,
            thickness,
            width,
            orders: 16,
        },
        other => other,
    }
}

/// The benched cycles: the formulations on the rigid steel rod (comparable
/// with the rigid numbers before issue 9), and the titanium rod rigid, with
/// its fixture ring (11 modes) and with 31 ring modes.
const ENTRIES: [Entry; 5] = [
    Entry {
        group: "cycle/hp-steel-12500/96x24",
        name: "complementarity",
        fixture: "hp-steel-12500",
        cavitation: Cavitation::Complementarity,
        elastic: rigid,
        seconds: 4,
    },
    Entry {
        group: "cycle/hp-steel-12500/96x24",
        name: "p-theta",
        fixture: "hp-steel-12500",
        cavitation: Cavitation::PTheta,
        elastic: rigid,
        seconds: 26,
    },
    Entry {
        group: "cycle/hp-titanium-12500/96x24",
        name: "rigid",
        fixture: "hp-titanium-12500",
        cavitation: Cavitation::Complementarity,
        elastic: rigid,
        seconds: 4,
    },
    Entry {
        group: "cycle/hp-titanium-12500/96x24",
        name: "ring-11-modes",
        fixture: "hp-titanium-12500",
        cavitation: Cavitation::Complementarity,
        elastic: as_given,
        seconds: 7,
    },
    Entry {
        group: "cycle/hp-titanium-12500/96x24",
        name: "ring-31-modes",
        fixture: "hp-titanium-12500",
        cavitation: Cavitation::Complementarity,
        elastic: ring_31_modes,
        seconds: 11,
    },
];

/// The case of `entry`, stopped after one cycle.
fn one_cycle_case(entry: &Entry) -> Case {
    let mut case = Case::load(&fixture(entry.fixture)).expect("fixture loads");
    case.cavitation = entry.cavitation;
    case.elastic = (entry.elastic)(&case.elastic);
    case.cycle.as_mut().expect("a cycle case").max_cycles = 1;
    case
}

/// One cycle of `case` from the centred, flooded start.
fn run(case: &Case, file: &Path) -> CycleOutcome {
    let outcome = run_cycle(case, file, case.grid, "", false).expect("the cycle starts");
    if let Some(e) = outcome.stop_error(file, "") {
        panic!("the cycle stopped: {e}");
    }
    outcome
}

fn benches(c: &mut Criterion) {
    let quick = std::env::var_os("BIGEND_BENCH_QUICK").is_some();
    for entry in &ENTRIES {
        let mut case = one_cycle_case(entry);
        if quick {
            case.grid.circumferential /= 2;
            case.grid.axial /= 2;
        }
        let file = fixture(entry.fixture);
        let label = format!("{}/{}", entry.group, entry.name);
        if quick {
            let start = Instant::now();
            let outcome = run(&case, &file);
            println!(
                "{label}: one cycle on {} in {:.2} s (BIGEND_BENCH_QUICK: one run on the halved grid, not sampled; {} film iterations, {} elastic passes)",
                case.grid,
                start.elapsed().as_secs_f64(),
                outcome.total_newton_iterations,
                outcome.total_elastic_iterations
            );
            continue;
        }
        let mut group = c.benchmark_group(entry.group);
        group.sample_size(10).sampling_mode(SamplingMode::Flat);
        group
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(10 * entry.seconds));
        group.bench_function(entry.name, |bench| {
            bench.iter(|| black_box(run(&case, &file)))
        });
        group.finish();
    }
}

criterion_group!(cycle, benches);
criterion_main!(cycle);
