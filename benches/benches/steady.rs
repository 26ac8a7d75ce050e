//! Steady solves of an L/D = 1 journal bearing (the default case: D = 50 mm,
//! c = 50 µm, μ = 0.01 Pa s, 3000 rpm, flooded groove at 180° at 0 Pa,
//! ambient edges), from a cold start, at the default tolerances (1e-10 on
//! the scaled mass residual and the complementarity residual, 1e-9 on the
//! relative load residual):
//!
//! * `steady_forward`: prescribed position ε = 0.6, at 96 × 24 and
//!   192 × 48 nodes, under both cavitation formulations;
//! * `steady_asperity`: the cost of the contact models and flow factors;
//! * `steady_load`: the prescribed load of the ROSS comparison case
//!   (2583 N along +x, start ε = 0.5 at 45°), at 96 × 24 and 96 × 40:
//!   complementarity with the monolithic load balance (film and journal
//!   position in one bordered Newton system; on the block-cyclic LU and on
//!   multigrid-preconditioned GMRES) and with the outer iteration
//!   (`LoadBalance::Outer`), and p-θ, which always uses the outer iteration.
//!
//! Set `BIGEND_BENCH_QUICK=1` for a short run (CI smoke test).

use bigend_benches::{CLEARANCE, OMEGA, default_bearing};
use core::hint::black_box;
use core::time::Duration;

use bigend_formulations::greenwood_tripp::{F52, GreenwoodTripp, composite_modulus};
use bigend_formulations::multigrid::Multigrid;
use bigend_formulations::{Complementarity, LinearContact, PTheta};
use bigend_kernel::bearing::{Bearing, OperatingPoint};
use bigend_kernel::film::{LoadBalance, SolverSettings};
use bigend_kernel::flow_factors::{FlowFactors, GammaRule};
use bigend_kernel::models::{AsperityModel, CavitationModel, NoContact};
use bigend_kernel::workspace::Workspace;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};

fn bearing<C: CavitationModel<f64>>(model: C, nt: usize, nz: usize) -> Bearing<f64, C> {
    bearing_with(model, NoContact, SolverSettings::default(), nt, nz)
}

fn bearing_with<C: CavitationModel<f64>, A: AsperityModel<f64>>(
    model: C,
    asperity: A,
    settings: SolverSettings<f64>,
    nt: usize,
    nz: usize,
) -> Bearing<f64, C, A> {
    default_bearing(model, asperity, settings, nt, nz)
}

/// Short runs with `BIGEND_BENCH_QUICK` (CI smoke test), 20 samples otherwise.
fn configure(group: &mut BenchmarkGroup<'_, WallTime>) {
    if std::env::var_os("BIGEND_BENCH_QUICK").is_some() {
        group
            .sample_size(10)
            .measurement_time(Duration::from_secs(1))
            .warm_up_time(Duration::from_millis(200));
    } else {
        group.sample_size(20);
    }
}

/// Benches a cold-start steady solve of `b` at eccentricity `eps` along θ = 0, 3000 rpm.
fn bench_cold_solve<C: CavitationModel<f64>, A: AsperityModel<f64>>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    b: &Bearing<f64, C, A>,
    eps: f64,
) {
    let op = OperatingPoint::steady(OMEGA);
    let e = [eps * CLEARANCE, 0.0];
    let mut ws = Workspace::new(b);
    group.bench_function(name, |bench| {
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

fn steady_forward<C: CavitationModel<f64> + Copy>(c: &mut Criterion, model: C) {
    let mut group = c.benchmark_group(format!("steady_forward/{}", C::NAME));
    configure(&mut group);
    for (nt, nz) in [(96, 24), (192, 48)] {
        bench_cold_solve(
            &mut group,
            &format!("{nt}x{nz}"),
            &bearing(model, nt, nz),
            0.6,
        );
    }
    group.finish();
}

/// Cost of an asperity model (and of the average-flow factors) on a steady
/// forward solve at 96 × 24 with contact: ε = 0.95 (minimum film 2.5 µm),
/// σ = 1.2 µm Greenwood–Tripp (β = 10 µm, ηβσ = 0.04, steel on steel) or
/// linear contact below 4 µm at 1e15 Pa/m, complementarity film model.
fn steady_asperity(c: &mut Criterion) {
    let mut group = c.benchmark_group("steady_asperity/96x24");
    configure(&mut group);
    let modulus = composite_modulus(210e9, 0.3, 210e9, 0.3).expect("valid moduli");
    let gt = GreenwoodTripp::from_roughness_parameter(1.2e-6, 10e-6, 0.04, modulus, F52::Exact)
        .expect("valid GT");
    let lc = LinearContact::new(4e-6, 1e15).expect("valid contact");
    let factors = FlowFactors::equal_surfaces(1.0, GammaRule::Table).expect("valid flow factors");
    bench_cold_solve(
        &mut group,
        "none",
        &bearing_with(
            Complementarity::new(),
            NoContact,
            SolverSettings::default(),
            96,
            24,
        ),
        0.95,
    );
    bench_cold_solve(
        &mut group,
        "greenwood-tripp",
        &bearing_with(
            Complementarity::new(),
            gt,
            SolverSettings::default(),
            96,
            24,
        ),
        0.95,
    );
    bench_cold_solve(
        &mut group,
        "linear",
        &bearing_with(
            Complementarity::new(),
            lc,
            SolverSettings::default(),
            96,
            24,
        ),
        0.95,
    );
    bench_cold_solve(
        &mut group,
        "greenwood-tripp+patir-cheng",
        &bearing_with(
            Complementarity::new(),
            gt,
            SolverSettings::default(),
            96,
            24,
        )
        .with_average_flow(1.2e-6, factors)
        .expect("valid roughness"),
        0.95,
    );
    group.finish();
}

/// Benches a cold-start prescribed-load solve of the ROSS comparison case
/// (2583 N along +x) with `model` and `load_balance` at 96 × 24 and 96 × 40.
fn steady_load<C: CavitationModel<f64> + Copy>(
    c: &mut Criterion,
    model: C,
    load_balance: LoadBalance,
    label: &str,
) {
    let mut group = c.benchmark_group(format!("steady_load/{label}"));
    configure(&mut group);
    let op = OperatingPoint::steady(OMEGA);
    let start = [0.5 * CLEARANCE * core::f64::consts::FRAC_1_SQRT_2; 2];
    let settings = SolverSettings {
        load_balance,
        ..SolverSettings::default()
    };
    for (nt, nz) in [(96, 24), (96, 40)] {
        let b = bearing_with(model, NoContact, settings, nt, nz);
        let mut ws = Workspace::new(&b);
        group.bench_function(format!("{nt}x{nz}"), |bench| {
            bench.iter(|| {
                ws.pressure.fill(0.0);
                ws.void_fraction.fill(0.0);
                let (mut state, mut memory) = ws.split();
                black_box(
                    b.solve_load(&op, [2583.0, 0.0], start, &mut state, &mut memory)
                        .expect("equilibrium"),
                )
            })
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    steady_forward(c, Complementarity::new());
    steady_forward(c, PTheta::default());
    steady_asperity(c);
    steady_load(
        c,
        Complementarity::new(),
        LoadBalance::Monolithic,
        "complementarity+monolithic",
    );
    steady_load(
        c,
        Complementarity::with_linear(Multigrid),
        LoadBalance::Monolithic,
        "complementarity+multigrid+monolithic",
    );
    steady_load(
        c,
        Complementarity::new(),
        LoadBalance::Outer,
        "complementarity+outer",
    );
    steady_load(c, PTheta::default(), LoadBalance::Outer, "p-theta+outer");
}

criterion_group!(steady, benches);
criterion_main!(steady);
