//! The coarse real-time cycle (issue 13): one engine cycle of
//! `fixtures/hp-steel-12500-coarse.toml` (48 × 8 nodes, 360 steps of 2°,
//! rigid, linear contact, complementarity on the block-cyclic LU, solver
//! tolerances 1e-4) as the firmware runs it, `bigend_embedded::cycle::run`
//! on its fixed buffers, in f32 (the firmware's scalar) and f64 (the same
//! figures as `bigend run`). The product goal is 9.6 ms per cycle, one
//! cycle of the engine at 12 500 rpm (`docs/embedded.md` has the numbers).
//!
//! Each measured iteration starts from the centred, flooded start, so the
//! samples are independent. A cycle takes 0.3–0.6 s on the development
//! machine: ten flat samples, about 10 s per scalar type.
//!
//! `BIGEND_BENCH_QUICK=1`: each scalar type runs one cycle, timed once and
//! printed, instead of the samples (CI's `--test` also runs each once).

use core::hint::black_box;
use core::time::Duration;
use std::time::Instant;

use bigend_embedded::cycle::{self, Buffers, Figures};
use bigend_kernel::Real;
use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};

/// One coarse cycle in `T` on `buffers`.
fn run<T: Real>(buffers: &mut Buffers<T>) -> Figures<T> {
    let (film, memory) = buffers.split();
    cycle::run(film, memory, |_| {}).expect("the coarse cycle runs")
}

/// Benches (or, quick, times once) the coarse cycle in `T`, named `name`.
fn bench<T: Real>(c: &mut Criterion, quick: bool, name: &str) {
    let mut buffers = Box::new(Buffers::filled(T::zero()));
    if quick {
        let start = Instant::now();
        let figures = run(&mut buffers);
        println!(
            "coarse/hp-steel-12500/48x8/{name}: one cycle in {:.3} s (BIGEND_BENCH_QUICK: one run, not sampled; {} film iterations)",
            start.elapsed().as_secs_f64(),
            figures.newton_iterations
        );
        return;
    }
    let mut group = c.benchmark_group("coarse/hp-steel-12500/48x8");
    group.sample_size(10).sampling_mode(SamplingMode::Flat);
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    group.bench_function(name, |b| b.iter(|| black_box(run(&mut buffers))));
    group.finish();
}

fn benches(c: &mut Criterion) {
    let quick = std::env::var_os("BIGEND_BENCH_QUICK").is_some();
    bench::<f32>(c, quick, "f32");
    bench::<f64>(c, quick, "f64");
}

criterion_group!(coarse, benches);
criterion_main!(coarse);
