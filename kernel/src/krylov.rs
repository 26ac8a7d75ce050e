//! Flexible GMRES with right preconditioning on caller memory (no restarts).
//!
//! Solves `A x = b` from `x₀ = 0` (Saad & Schultz 1986; the flexible
//! variant of Saad 1993). With the preconditioner `M ≈ A` applied on the
//! right, the Arnoldi process builds an orthonormal basis `V_k` started at
//! `v₁ = b/β`, `β = ‖b‖₂` (modified Gram–Schmidt), keeping the
//! preconditioned vectors `z_i = M⁻¹ v_i`:
//!
//! ```text
//! A Z_k = V_{k+1} H̄_k,      x_k = Z_k y_k,   y_k = argmin_y ‖β e₁ − H̄_k y‖₂.
//! ```
//!
//! Keeping `Z_k` costs `k` more vectors and makes the iteration exact for a
//! preconditioner that is not one fixed linear map (a multigrid cycle with
//! Krylov steps of its own): each `z_i` is whatever `M⁻¹` returned.
//!
//! the least-squares problem being reduced by Givens rotations as the
//! columns of the Hessenberg matrix `H̄_k` arrive, so that `|g_{k+1}|`, the
//! last entry of the rotated `β e₁`, is the residual norm `‖b − A x_k‖₂`
//! without forming `x_k`. The iteration stops when it is at most
//! `tolerance · β`, at a breakdown (`h_{k+1,k} = 0`: the solution is exact
//! in the space), or after `max_iterations`, and returns the last iterate
//! with its residual either way. Since the residual is taken on the rows as
//! the operator writes them, a caller that wants a weighted norm scales its
//! rows (and undoes the scaling in `M`).
//!
//! Memory ([`gmres_memory`]): `2 max_iterations + 1` vectors of length `n`
//! (the two bases) and `(max_iterations + 1)(max_iterations + 3)`
//! scalars for `H̄`, the rotations and `g`.
//!
//! **Dense kernels** of wide bordered systems (and of the Gram–Schmidt
//! products above): [`dot_lanes`] keeps eight partial sums
//!
//! ```text
//! s_l = Σ_{i ≡ l (mod 8)} a_i b_i,   a · b ≈ ((s₀ + s₄) + (s₂ + s₆)) + ((s₁ + s₅) + (s₃ + s₇)) + rest,
//! ```
//!
//! in vector registers. [`row_products`] (`G v` for the rows `g_q` of a
//! border, four rows per pass over `v`) and [`subtract_products`]
//! (`S −= G X`, tiles of 2 × 2 products, each chunk of `g_q` and `x_c`
//! loaded once for two products) compute each of their products exactly
//! as [`dot_lanes`] would, so the tiles change the instruction count, not
//! the result. [`add_columns`] adds four columns per pass over `y`.

use crate::Real;
use crate::error::{KernelError, check_len};
use crate::memory::{MemReq, Memory};

/// Memory of [`gmres`] for `n` unknowns and at most `max_iterations` iterations.
#[must_use]
pub const fn gmres_memory(n: usize, max_iterations: usize) -> MemReq {
    let m = if max_iterations == 0 {
        1
    } else {
        max_iterations
    };
    MemReq::reals(
        (2 * m + 1)
            .saturating_mul(n)
            .saturating_add((m + 1) * (m + 3)),
    )
}

/// How a [`gmres`] solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KrylovReport<T> {
    /// Iterations (products with `A M⁻¹`) done.
    pub iterations: u32,
    /// `‖b − A x‖₂ / ‖b‖₂` of the returned iterate (0 for `b = 0`).
    pub relative_residual: T,
    /// Whether the relative residual reached the tolerance (or the space
    /// held the exact solution).
    pub converged: bool,
}

/// Solves `A x = b` by right-preconditioned GMRES (module docs).
///
/// `apply(v, y)` writes `y = A v`; `precondition(v)` overwrites `v` with
/// `M⁻¹ v`. Both see vectors of length `b.len()`, and their errors end the
/// solve.
///
/// # Errors
/// [`KernelError::BufferTooSmall`] for a short `x` or memory
/// ([`gmres_memory`]); the errors of `apply` and `precondition`.
pub fn gmres<T: Real, E: From<KernelError>>(
    b: &[T],
    x: &mut [T],
    tolerance: T,
    max_iterations: usize,
    memory: &mut Memory<'_, T>,
    mut apply: impl FnMut(&[T], &mut [T]) -> Result<(), E>,
    mut precondition: impl FnMut(&mut [T]) -> Result<(), E>,
) -> Result<KrylovReport<T>, E> {
    let n = b.len();
    let m = max_iterations.max(1);
    check_len("GMRES solution", x, n)?;
    memory.check(gmres_memory(n, m))?;
    let basis = memory.take_reals((m + 1) * n)?;
    let preconditioned = memory.take_reals(m * n)?;
    let hessenberg = memory.take_reals((m + 1) * m)?;
    let (cosines, sines, g) = (
        memory.take_reals(m)?,
        memory.take_reals(m)?,
        memory.take_reals(m + 1)?,
    );
    let x = &mut x[..n];
    x.fill(T::zero());
    let beta = norm(b);
    if beta == T::zero() {
        return Ok(KrylovReport {
            iterations: 0,
            relative_residual: T::zero(),
            converged: true,
        });
    }
    for (v, bi) in basis[..n].iter_mut().zip(b) {
        *v = *bi / beta;
    }
    g.fill(T::zero());
    g[0] = beta;
    let h = |i: usize, j: usize| i * m + j;
    let mut k = 0;
    let mut converged = false;
    while k < m {
        let z = &mut preconditioned[k * n..(k + 1) * n];
        z.copy_from_slice(&basis[k * n..(k + 1) * n]);
        precondition(z)?;
        let (done, next) = basis.split_at_mut((k + 1) * n);
        let next = &mut next[..n];
        apply(z, next)?;
        for i in 0..=k {
            let vi = &done[i * n..(i + 1) * n];
            let hij = dot_lanes(next, vi);
            hessenberg[h(i, k)] = hij;
            axpy(next, -hij, vi);
        }
        let sub = norm(next);
        if sub > T::zero() {
            for w in next.iter_mut() {
                *w /= sub;
            }
        }
        // The earlier rotations on the new column, then one to zero `sub`.
        for i in 0..k {
            let (a, c) = (hessenberg[h(i, k)], hessenberg[h(i + 1, k)]);
            hessenberg[h(i, k)] = cosines[i] * a + sines[i] * c;
            hessenberg[h(i + 1, k)] = cosines[i] * c - sines[i] * a;
        }
        let diag = hessenberg[h(k, k)];
        let radius = (diag * diag + sub * sub).sqrt();
        let (c, s) = if radius > T::zero() {
            (diag / radius, sub / radius)
        } else {
            (T::one(), T::zero())
        };
        cosines[k] = c;
        sines[k] = s;
        hessenberg[h(k, k)] = radius;
        g[k + 1] = -s * g[k];
        g[k] *= c;
        k += 1;
        if g[k].abs() <= tolerance * beta || sub == T::zero() {
            converged = true;
            break;
        }
    }
    // Back substitution for y (in g), then x = Z y.
    for i in (0..k).rev() {
        let mut yi = g[i];
        for j in i + 1..k {
            yi -= hessenberg[h(i, j)] * g[j];
        }
        let d = hessenberg[h(i, i)];
        g[i] = if d == T::zero() { T::zero() } else { yi / d };
    }
    for (i, yi) in g[..k].iter().enumerate() {
        axpy(x, *yi, &preconditioned[i * n..(i + 1) * n]);
    }
    Ok(KrylovReport {
        iterations: u32::try_from(k).unwrap_or(u32::MAX),
        relative_residual: g[k].abs() / beta,
        converged,
    })
}

/// `Σ a_i b_i` (in order).
pub fn dot<T: Real>(a: &[T], b: &[T]) -> T {
    a.iter().zip(b).fold(T::zero(), |s, (x, y)| s + *x * *y)
}

/// Partial sums of [`dot_lanes`] and of the products built on it.
const LANES: usize = 8;

/// `a · b` with eight interleaved partial sums, which the compiler keeps in
/// vector lanes (the plain [`dot`] is one sequential chain): several times
/// faster on long vectors, rounded differently. For the many dense products
/// of a wide bordered system (its Schur complement).
///
/// Partial sum `s_l` adds the terms `a_i b_i` with `i ≡ l (mod 8)` in
/// order, over the whole chunks of eight; the partial sums are then added
/// as `((s₀ + s₄) + (s₂ + s₆)) + ((s₁ + s₅) + (s₃ + s₇))`, and the
/// remaining `n mod 8` terms, in order, last. [`row_products`] and
/// [`subtract_products`] compute each of their products exactly so.
pub fn dot_lanes<T: Real>(a: &[T], b: &[T]) -> T {
    let n = a.len().min(b.len());
    let [[s]] = lane_sums([&a[..n]], [&b[..n]]);
    finish(s, &a[..n], &b[..n])
}

/// The [`LANES`] partial sums of [`dot_lanes`] over the whole chunks of
/// the `R × C` pairs `(a_i, b_j)`, all of one length: each vector chunk
/// loaded once for its `R` or `C` products (a register tile). Returned,
/// not reduced here: with the reduction in the same function the compiler
/// pairs the lanes into half-width registers (SSE instead of AVX), and
/// kept apart it holds every partial sum in full-width registers.
#[inline(never)]
fn lane_sums<T: Real, const R: usize, const C: usize>(
    a: [&[T]; R],
    b: [&[T]; C],
) -> [[[T; LANES]; C]; R] {
    let mut s = [[[T::zero(); LANES]; C]; R];
    let Some(n) = a.first().or(b.first()).map(|v| v.len() / LANES) else {
        return s;
    };
    // (`from_fn`, not `map`: the compiler then knows every length is `n`
    // and checks no index in the loop.)
    let a: [&[[T; LANES]]; R] = core::array::from_fn(|i| &a[i].as_chunks().0[..n]);
    let b: [&[[T; LANES]]; C] = core::array::from_fn(|j| &b[j].as_chunks().0[..n]);
    for k in 0..n {
        let x: [[T; LANES]; R] = core::array::from_fn(|i| a[i][k]);
        let y: [[T; LANES]; C] = core::array::from_fn(|j| b[j][k]);
        for (si, xi) in s.iter_mut().zip(&x) {
            for (sij, yj) in si.iter_mut().zip(&y) {
                for l in 0..LANES {
                    sij[l] += xi[l] * yj[l];
                }
            }
        }
    }
    s
}

/// The sum of the eight partial sums of [`dot_lanes`], in its order
/// `((s₀ + s₄) + (s₂ + s₆)) + ((s₁ + s₅) + (s₃ + s₇))`: for products
/// elsewhere that keep their partial sums the same way.
#[inline]
pub fn sum_partials<T: Real>(s: [T; LANES]) -> T {
    ((s[0] + s[4]) + (s[2] + s[6])) + ((s[1] + s[5]) + (s[3] + s[7]))
}

/// [`dot_lanes`] from the partial sums `s` of `a · b`: their sum, then the
/// terms after the whole chunks.
fn finish<T: Real>(s: [T; LANES], a: &[T], b: &[T]) -> T {
    let head = a.len() / LANES * LANES;
    let rest = a[head..]
        .iter()
        .zip(&b[head..])
        .fold(T::zero(), |r, (x, y)| r + *x * *y);
    sum_partials(s) + rest
}

/// Vectors stored `stride` apart: the first `len` entries of vector
/// `i < count` are `data[i stride .. i stride + len]` (a block of them
/// from entry `start` on: the same with `data` from `start`).
#[derive(Debug, Clone, Copy)]
pub struct Strided<'a, T> {
    /// The storage, vector `i` from `i stride`.
    pub data: &'a [T],
    /// The distance between the starts of consecutive vectors.
    pub stride: usize,
    /// The number of vectors.
    pub count: usize,
}

impl<'a, T> Strided<'a, T> {
    /// The first `len` entries of vector `i`.
    fn head(&self, i: usize, len: usize) -> &'a [T] {
        &self.data[i * self.stride..i * self.stride + len]
    }
}

/// `emit(i, j, a_i · b_j)` for every pair of the vectors `a` and `b`
/// over their first `len` entries, each product as [`dot_lanes`]
/// computes it, in register tiles of `R × C` pairs (row by row of tiles,
/// the leftover rows and columns one at a time).
fn for_each_product<T: Real, const R: usize, const C: usize>(
    a: Strided<'_, T>,
    b: Strided<'_, T>,
    len: usize,
    mut emit: impl FnMut(usize, usize, T),
) {
    let rows = a.count / R * R;
    let columns = b.count / C * C;
    for i in (0..rows).step_by(R) {
        for j in (0..columns).step_by(C) {
            product_tile::<T, R, C>(a, b, i, j, len, &mut emit);
        }
        for j in columns..b.count {
            product_tile::<T, R, 1>(a, b, i, j, len, &mut emit);
        }
    }
    for i in rows..a.count {
        for j in (0..columns).step_by(C) {
            product_tile::<T, 1, C>(a, b, i, j, len, &mut emit);
        }
        for j in columns..b.count {
            product_tile::<T, 1, 1>(a, b, i, j, len, &mut emit);
        }
    }
}

/// The products of the `R × C` tile from vectors `(i, j)` for
/// [`for_each_product`].
fn product_tile<T: Real, const R: usize, const C: usize>(
    a: Strided<'_, T>,
    b: Strided<'_, T>,
    i: usize,
    j: usize,
    len: usize,
    emit: &mut impl FnMut(usize, usize, T),
) {
    let x: [&[T]; R] = core::array::from_fn(|r| a.head(i + r, len));
    let y: [&[T]; C] = core::array::from_fn(|c| b.head(j + c, len));
    let s = lane_sums(x, y);
    for (r, (sr, xr)) in s.into_iter().zip(x).enumerate() {
        for (c, (src, yc)) in sr.into_iter().zip(y).enumerate() {
            emit(i + r, j + c, finish(src, xr, yc));
        }
    }
}

/// `each(i, a_i · v)` for the vectors `a` over the length of `v`, each
/// product as [`dot_lanes`] computes it (four vectors per pass over `v`).
/// For the border rows' products with one vector.
pub fn row_products<T: Real>(a: Strided<'_, T>, v: &[T], mut each: impl FnMut(usize, T)) {
    let single = Strided {
        data: v,
        stride: 0,
        count: 1,
    };
    for_each_product::<T, 4, 1>(a, single, v.len(), |i, _, s| each(i, s));
}

/// `out[i stride + j] −= a_i · b_j` for the vectors `a` and `b` over
/// their first `len` entries, each product as [`dot_lanes`] computes it,
/// in register tiles of 2 × 2 products (each chunk of a vector loaded once
/// for two products). For a Schur complement `E − G X` in blocks of nodes.
pub fn subtract_products<T: Real>(
    out: &mut [T],
    stride: usize,
    a: Strided<'_, T>,
    b: Strided<'_, T>,
    len: usize,
) {
    for_each_product::<T, 2, 2>(a, b, len, |i, j, s| out[i * stride + j] -= s);
}

/// `y += Σ_c a_c column_c` over the columns `column_c =
/// columns[c stride .. c stride + y.len()]`, `c < count`, with the
/// coefficients `a_c = coefficient(c)`: added in column order at each entry
/// as a sequence of `y += a_c column_c` would, but four columns per pass
/// over `y`. For the dense border columns of a wide bordered system.
pub fn add_columns<T: Real>(
    y: &mut [T],
    columns: &[T],
    stride: usize,
    count: usize,
    coefficient: impl Fn(usize) -> T,
) {
    let len = y.len();
    let column = |c: usize| &columns[c * stride..c * stride + len];
    let quads = count / 4 * 4;
    for c in (0..quads).step_by(4) {
        let (c0, c1, c2, c3) = (column(c), column(c + 1), column(c + 2), column(c + 3));
        let a = [
            coefficient(c),
            coefficient(c + 1),
            coefficient(c + 2),
            coefficient(c + 3),
        ];
        for ((((yk, v0), v1), v2), v3) in y.iter_mut().zip(c0).zip(c1).zip(c2).zip(c3) {
            *yk = (((*yk + a[0] * *v0) + a[1] * *v1) + a[2] * *v2) + a[3] * *v3;
        }
    }
    for c in quads..count {
        axpy(y, coefficient(c), column(c));
    }
}

/// `‖a‖₂` (from [`dot_lanes`]).
pub fn norm<T: Real>(a: &[T]) -> T {
    dot_lanes(a, a).sqrt()
}

/// `y += a x`.
pub fn axpy<T: Real>(y: &mut [T], a: T, x: &[T]) {
    for (yk, xk) in y.iter_mut().zip(x) {
        *yk += a * *xk;
    }
}

#[cfg(test)]
mod tests {
    extern crate alloc;

    use super::*;
    use alloc::vec;
    use alloc::vec::Vec;

    /// A nonsymmetric tridiagonal test operator.
    fn apply(v: &[f64], y: &mut [f64]) -> Result<(), KernelError> {
        let n = v.len();
        for i in 0..n {
            let left = if i > 0 { v[i - 1] } else { 0.0 };
            let right = if i + 1 < n { v[i + 1] } else { 0.0 };
            y[i] = 4.0 * v[i] - 1.5 * left - 0.5 * right;
        }
        Ok(())
    }

    fn solve_with(
        b: &[f64],
        tol: f64,
        max: usize,
        precondition: impl FnMut(&mut [f64]) -> Result<(), KernelError>,
    ) -> (Vec<f64>, KrylovReport<f64>) {
        let n = b.len();
        let mut reals = vec![0.0; gmres_memory(n, max).reals];
        let mut mem = Memory::new(&mut reals, &mut [], &mut []);
        let mut x = vec![0.0; n];
        let report = gmres(b, &mut x, tol, max, &mut mem, apply, precondition).unwrap();
        (x, report)
    }

    fn residual(b: &[f64], x: &[f64]) -> f64 {
        let mut y = vec![0.0; b.len()];
        apply(x, &mut y).unwrap();
        norm(&y.iter().zip(b).map(|(a, b)| a - b).collect::<Vec<_>>()) / norm(b)
    }

    #[test]
    fn converges_and_reports_the_true_residual() {
        let b: Vec<f64> = (0..40).map(|i| f64::from(i).sin() + 0.1).collect();
        let (x, report) = solve_with(&b, 1e-10, 40, |_| Ok(()));
        assert!(report.converged);
        // The Givens residual is the true residual (to rounding).
        let true_res = residual(&b, &x);
        assert!(true_res <= 1e-10, "{true_res}");
        assert!((true_res - report.relative_residual).abs() < 1e-12);
    }

    #[test]
    fn an_exact_preconditioner_needs_one_iteration() {
        // M = A: precondition by solving the tridiagonal system (Thomas).
        let n = 30;
        let b: Vec<f64> = (0..n).map(|i| f64::from(i as u32).cos()).collect();
        let thomas = |v: &mut [f64]| {
            let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
            for i in 0..n {
                let lower = if i > 0 { -1.5 } else { 0.0 };
                let prev_c = if i > 0 { c[i - 1] } else { 0.0 };
                let prev_d = if i > 0 { d[i - 1] } else { 0.0 };
                let denom = 4.0 - lower * prev_c;
                c[i] = -0.5 / denom;
                d[i] = (v[i] - lower * prev_d) / denom;
            }
            for i in (0..n).rev() {
                v[i] = d[i] - if i + 1 < n { c[i] * v[i + 1] } else { 0.0 };
            }
            Ok(())
        };
        let (x, report) = solve_with(&b, 1e-12, 10, thomas);
        assert_eq!(report.iterations, 1);
        assert!(residual(&b, &x) < 1e-13);
    }

    #[test]
    fn stops_at_the_iteration_limit_with_its_best_iterate() {
        let b: Vec<f64> = (0..50).map(|i| f64::from(i % 7)).collect();
        let (x, report) = solve_with(&b, 1e-14, 3, |_| Ok(()));
        assert!(!report.converged);
        assert_eq!(report.iterations, 3);
        assert!((residual(&b, &x) - report.relative_residual).abs() < 1e-12);
        assert!(report.relative_residual < 1.0);
    }

    #[test]
    fn zero_right_hand_side_and_short_memory() {
        let (x, report) = solve_with(&[0.0; 5], 1e-10, 4, |_| Ok(()));
        assert!(report.converged && x.iter().all(|v| *v == 0.0));
        let mut reals = vec![0.0; 3];
        let mut mem = Memory::new(&mut reals, &mut [], &mut []);
        let err = gmres(&[1.0; 5], &mut [0.0; 5], 1e-10, 4, &mut mem, apply, |_| {
            Ok(())
        });
        assert!(matches!(err, Err(KernelError::BufferTooSmall { .. })));
    }
}
