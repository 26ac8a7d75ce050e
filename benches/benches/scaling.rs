//! Scaling of the film solvers with the grid: cold-start steady solves of
//! the default bearing
//! (`fixtures/ld1-eps06.toml`: L/D = 1, D = 50 mm, c = 50 µm,
//! μ = 0.01 Pa s, 3000 rpm, flooded groove at 180° at 0 Pa, ambient edges,
//! prescribed position ε = 0.6 along θ = 0; default tolerances) at
//! 96 × 24, 192 × 48, 384 × 96 and 768 × 192 nodes:
//!
//! * `p_theta_scaling`: the p-θ (Elrod–Adams) formulation (multigrid
//!   cycles of axial-line sweeps by default);
//! * `linear_scaling/multigrid`: `Complementarity::with_linear(Multigrid)`,
//!   GMRES preconditioned by the aggregation multigrid K-cycle (the
//!   harness's choice above 1024 nodes);
//! * `linear_scaling/block-cyclic`: `Complementarity::new()`, the dense
//!   block-tridiagonal-cyclic LU, `O(n_θ n_z³)` (not at 768 × 192: about a
//!   minute per solve);
//! * `linear_scaling/sparse-lu`: `Complementarity::with_linear(SparseLu)`,
//!   faer's supernodal LU on the nested-dissection ordering (the default);
//! * `linear_scaling/sparse-lu-colamd`: the same on faer's COLAMD ordering
//!   (up to 384 × 96), for the choice of the ordering; only with
//!   `BIGEND_BENCH_ORDERING=1`.
//!
//! The fitted exponent `b` of `time ∝ N^b` is the log-log slope of the
//! medians (`log₄(t₂/t₁)` between neighbours). One solve per sample (flat
//! sampling), 10 samples. Set
//! `BIGEND_BENCH_QUICK=1` for a short run (CI smoke test: the two small
//! grids only).

use bigend_benches::{CLEARANCE, OMEGA, default_bearing};
use core::hint::black_box;
use core::time::Duration;

use bigend_formulations::linear::sparse_lu::{Method, Ordering, SparseLu};
use bigend_formulations::multigrid::Multigrid;
use bigend_formulations::{Complementarity, PTheta};
use bigend_kernel::bearing::{Bearing, OperatingPoint};
use bigend_kernel::film::SolverSettings;
use bigend_kernel::models::{CavitationModel, NoContact};
use bigend_kernel::workspace::Workspace;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, SamplingMode, criterion_group, criterion_main};

/// The grids, and the largest `n_θ n_z` of the block-cyclic LU.
const GRIDS: [(usize, usize); 4] = [(96, 24), (192, 48), (384, 96), (768, 192)];
const BLOCK_CYCLIC_MAX: usize = 384 * 96;

/// The default bearing on an `nt × nz` grid with cavitation model `model`.
fn bearing<C: CavitationModel<f64>>(model: C, nt: usize, nz: usize) -> Bearing<f64, C> {
    default_bearing(model, NoContact, SolverSettings::default(), nt, nz)
}

/// Benches cold steady solves at ε = 0.6 on the grids up to `max_nodes`,
/// with the cavitation model made by `model` (a fresh one per grid: the
/// sparse LU's symbolic analysis is then done in the first, warm-up, solve).
fn scaling<C: CavitationModel<f64>>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    label: &str,
    max_nodes: usize,
    model: impl Fn() -> C,
) {
    let quick = std::env::var_os("BIGEND_BENCH_QUICK").is_some();
    let op = OperatingPoint::steady(OMEGA);
    let e = [0.6 * CLEARANCE, 0.0];
    for (nt, nz) in GRIDS {
        if nt * nz > max_nodes || (quick && nt * nz > 192 * 48) {
            continue;
        }
        let b = bearing(model(), nt, nz);
        let mut ws = Workspace::new(&b);
        group.bench_function(format!("{label}/{nt}x{nz}"), |bench| {
            bench.iter(|| {
                ws.pressure.fill(0.0);
                ws.void_fraction.fill(0.0);
                let (mut state, mut scratch) = ws.split();
                black_box(
                    b.solve_position(&op, e, &mut state, &mut scratch)
                        .expect("solve"),
                )
            })
        });
    }
}

/// A group of flat-sampled, 10-sample benches.
fn group<'c>(c: &'c mut Criterion, name: &str) -> BenchmarkGroup<'c, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    group
}

fn benches(c: &mut Criterion) {
    let mut p_theta = group(c, "p_theta_scaling");
    scaling(&mut p_theta, "p-theta", usize::MAX, PTheta::default);
    p_theta.finish();
    let mut linear = group(c, "linear_scaling");
    scaling(&mut linear, "multigrid", usize::MAX, || {
        Complementarity::with_linear(Multigrid)
    });
    scaling(
        &mut linear,
        "block-cyclic",
        BLOCK_CYCLIC_MAX,
        Complementarity::new,
    );
    scaling(&mut linear, "sparse-lu", usize::MAX, || {
        Complementarity::with_linear(SparseLu::<f64>::default())
    });
    if std::env::var_os("BIGEND_BENCH_ORDERING").is_some() {
        scaling(&mut linear, "sparse-lu-colamd", 384 * 96, || {
            Complementarity::with_linear(SparseLu::<f64>::new(Ordering::Colamd, Method::Supernodal))
        });
    }
    linear.finish();
}

criterion_group!(scaling_benches, benches);
criterion_main!(scaling_benches);
