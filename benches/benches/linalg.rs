//! The cyclic block-tridiagonal direct solver on its own: one
//! [`factor_block_cyclic`] plus one [`BlockCyclicLu::solve`] of a random,
//! block diagonally dominant, non-symmetric system (dense `m×m` diagonal
//! blocks, diagonal couplings), for `(n, m)` = (96, 24), (96, 40), (192, 48)
//! and (384, 96) block rows × block size. The 96 × 24 case is the film
//! Jacobian of the default 96 × 24 grid. The copy of the input blocks that
//! the factorisation overwrites is set up outside the timed region.
//! `solve/…` times one more solve with the same factors (the right-hand
//! side copy is inside the timed region, `n m` scalars).
//!
//! Set `BIGEND_BENCH_QUICK=1` for a short run (CI smoke test).

use core::hint::black_box;
use core::time::Duration;

use bigend_kernel::linalg::{
    BlockCyclicLu, block_cyclic_factor_len, block_cyclic_pivots_len, factor_block_cyclic,
};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};

/// Deterministic 64-bit LCG (Knuth MMIX constants), uniform in [-1, 1).
struct Lcg(u64);

impl Lcg {
    fn sym(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        2.0 * ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

/// `(lower, diag, upper, rhs)` of a random, row diagonally dominant system
/// shaped like a finite-volume Jacobian: couplings `L_i`, `U_i` of
/// magnitude in [0.5, 1), off-diagonal entries of `D_i` uniform in
/// [-1/m, 1/m), diagonal entries of magnitude in [3, 4), random signs.
///
/// The dominance is deliberately moderate: with a diagonal of order `m`
/// the border coupling `H_i` of the forward sweep shrinks by a factor of
/// order `m` per block row, and from about n = 200 block rows on it passes
/// through the subnormal range, where every operation is an order of
/// magnitude slower on x86; that would time the floating-point assists,
/// not the solver.
fn system(n: usize, m: usize) -> [Vec<f64>; 4] {
    let mut rng = Lcg(0x5eed ^ (n * 1000 + m) as u64);
    let coupling = |rng: &mut Lcg| {
        let v = rng.sym();
        v.signum() * (0.5 + 0.5 * v.abs())
    };
    let lower = (0..n * m).map(|_| coupling(&mut rng)).collect();
    let upper = (0..n * m).map(|_| coupling(&mut rng)).collect();
    let mut diag: Vec<f64> = (0..n * m * m).map(|_| rng.sym() / m as f64).collect();
    for i in 0..n {
        for r in 0..m {
            let v = rng.sym();
            diag[i * m * m + r * m + r] = v.signum() * (3.0 + v.abs());
        }
    }
    let rhs = (0..n * m).map(|_| rng.sym()).collect();
    [lower, diag, upper, rhs]
}

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("block_cyclic");
    if std::env::var_os("BIGEND_BENCH_QUICK").is_some() {
        group
            .sample_size(10)
            .measurement_time(Duration::from_secs(1))
            .warm_up_time(Duration::from_millis(200));
    } else {
        group
            .sample_size(20)
            .measurement_time(Duration::from_secs(3))
            .warm_up_time(Duration::from_millis(500));
    }
    for (n, m) in [(96, 24), (96, 40), (192, 48), (384, 96)] {
        let [lower, diag, upper, rhs] = system(n, m);
        let mut factors = vec![0.0; block_cyclic_factor_len(n, m)];
        let mut pivots = vec![0; block_cyclic_pivots_len(n, m)];
        group.bench_function(format!("factor_solve/{n}x{m}"), |b| {
            b.iter_batched_ref(
                || (diag.clone(), rhs.clone()),
                |(d, x)| {
                    factor_block_cyclic(n, m, &lower, d, &upper, &mut factors, &mut pivots)
                        .expect("nonsingular bench system");
                    let lu = BlockCyclicLu {
                        n,
                        m,
                        lower: &lower,
                        diag: d,
                        upper: &upper,
                        factors: &factors,
                        pivots: &pivots,
                    };
                    lu.solve(x).expect("valid lengths");
                    black_box(&x[0]);
                },
                BatchSize::PerIteration,
            );
        });
        // One more solve with the factors left by the last iteration (the
        // bordered Newton system solves three right-hand sides per factor).
        let mut d = diag.clone();
        factor_block_cyclic(n, m, &lower, &mut d, &upper, &mut factors, &mut pivots)
            .expect("nonsingular bench system");
        let lu = BlockCyclicLu {
            n,
            m,
            lower: &lower,
            diag: &d,
            upper: &upper,
            factors: &factors,
            pivots: &pivots,
        };
        let mut x = rhs.clone();
        group.bench_function(format!("solve/{n}x{m}"), |b| {
            b.iter(|| {
                x.copy_from_slice(&rhs);
                lu.solve(&mut x).expect("valid lengths");
                black_box(&x[0]);
            });
        });
    }
    group.finish();
}

criterion_group!(linalg, benches);
criterion_main!(linalg);
