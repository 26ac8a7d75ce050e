//! Cost against grid size of cold steady solves of the default bearing
//! (`fixtures/ld1-eps06.toml`: L/D = 1, D = 50 mm, c = 50 µm, μ = 0.01 Pa s,
//! 3000 rpm, flooded groove at 180° at 0 Pa, ambient edges) at the
//! prescribed position ε = 0.6 along θ = 0, default tolerances (1e-10 on the
//! scaled mass residual), at 96 × 24, 192 × 48, 384 × 96 and 768 × 192
//! nodes (each step 4× the nodes).
//!
//! * `p_theta_scaling`: the p-θ (Elrod–Adams) formulation.
//!
//! The fitted exponent `b` of `time ∝ N^b` is the log-log slope of the
//! medians (`log(t₂/t₁)/log(N₂/N₁) = log₄(t₂/t₁)` between neighbours).
//! Another formulation gets its own group in this file (same grids, same
//! [`cold_solve`]). Small samples keep the whole group to a few minutes;
//! set `BIGEND_BENCH_QUICK=1` for a smoke test.

use core::hint::black_box;
use core::time::Duration;

use bigend_formulations::PTheta;
use bigend_kernel::bearing::{Bearing, BearingSpec, OperatingPoint, SupplySpec};
use bigend_kernel::film::SolverSettings;
use bigend_kernel::gap::{BoreProfile, Clearance};
use bigend_kernel::grid::AxialBoundary;
use bigend_kernel::models::{CavitationModel, NoContact, NoDamage};
use bigend_kernel::workspace::Workspace;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, SamplingMode, criterion_group, criterion_main};

/// Radial clearance of the bench bearing, m.
const CLEARANCE: f64 = 50e-6;

/// Journal speed, rad/s (3000 rpm).
const OMEGA: f64 = 3000.0 * core::f64::consts::PI / 30.0;

/// The grids `Nθ × Nz` of every scaling group.
const GRIDS: [(usize, usize); 4] = [(96, 24), (192, 48), (384, 96), (768, 192)];

/// The default bearing on an `nt × nz` grid with cavitation model `model`.
fn bearing<C: CavitationModel<f64>>(model: C, nt: usize, nz: usize) -> Bearing<f64, C> {
    let spec = BearingSpec {
        diameter: 0.05,
        length: 0.05,
        clearance: Clearance::fixed(CLEARANCE),
        profile: BoreProfile::default(),
        viscosity: 0.01,
        ambient_pressure: 0.0,
    };
    let groove = [SupplySpec::AxialGroove {
        angle: core::f64::consts::PI,
        pressure: 0.0,
    }];
    Bearing::new(
        spec,
        nt,
        nz,
        AxialBoundary::Ambient,
        &groove,
        SolverSettings::default(),
        model,
        NoContact,
        NoDamage,
    )
    .expect("valid bench bearing")
}

/// Benches a cold-start (zero pressure, flooded) steady solve at ε = 0.6 of
/// `model` on every grid of [`GRIDS`] in a group named `name`.
fn cold_solve<C: CavitationModel<f64> + Copy>(c: &mut Criterion, name: &str, model: C) {
    let quick = std::env::var_os("BIGEND_BENCH_QUICK").is_some();
    let mut group: BenchmarkGroup<'_, WallTime> = c.benchmark_group(name);
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(if quick { 100 } else { 500 }))
        .measurement_time(Duration::from_secs(if quick { 1 } else { 5 }));
    let op = OperatingPoint::steady(OMEGA);
    let e = [0.6 * CLEARANCE, 0.0];
    for (nt, nz) in GRIDS {
        let b = bearing(model, nt, nz);
        let mut ws = Workspace::new(&b);
        group.bench_function(format!("{nt}x{nz}"), |bench| {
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
    group.finish();
}

fn benches(c: &mut Criterion) {
    cold_solve(c, "p_theta_scaling", PTheta::default());
}

criterion_group!(scaling, benches);
criterion_main!(scaling);
