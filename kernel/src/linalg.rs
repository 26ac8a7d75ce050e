//! Allocation-free direct solver for block-tridiagonal systems with cyclic
//! (periodic) corner blocks, plus the small dense LU it is built on.
//!
//! # The system
//!
//! There are `n >= 3` block rows of block size `m >= 1`. The unknown `x` has
//! `n*m` scalars; block `i` is `x_i = x[i*m .. (i+1)*m]`. Block row `i`
//! (indices taken mod `n`) reads
//!
//! ```text
//! L_i x_{i-1} + D_i x_i + U_i x_{i+1} = b_i ,        i = 0 .. n-1
//! ```
//!
//! where `D_i` is a dense `m×m` block (row-major in
//! `diag[i*m*m .. (i+1)*m*m]`) and `L_i`, `U_i` are *diagonal* blocks given by
//! their diagonals (`lower[i*m .. (i+1)*m]`, `upper[i*m .. (i+1)*m]`). The
//! cyclic corners are `L_0` (row 0 couples to `x_{n-1}`) and `U_{n-1}`
//! (row `n-1` couples to `x_0`).
//!
//! # Algorithm: bordered block Thomas elimination
//!
//! The last unknown `x_{n-1}` is treated as a border. Block rows `0 .. n-2`
//! then form an ordinary (non-cyclic) block-tridiagonal chain in
//! `x_0 .. x_{n-2}` with an extra dense right-hand-side column
//! multiplying `x_{n-1}`: `L_0` in row 0 and `U_{n-2}` in row `n-2`.
//!
//! **Forward sweep** (`i = 0 .. n-2`). With `D~_0 = D_0`, `b~_0 = b_0`,
//! `C_0 = L_0`, each step factors `P_i D~_i = L U` (dense LU with scaled
//! partial pivoting, see below) and forms
//!
//! ```text
//! G_i = D~_i^{-1} U_i                      (i < n-2)
//! H_i = D~_i^{-1} C_i                      (C_{n-2} gets U_{n-2} added first)
//! y_i = D~_i^{-1} b~_i
//! D~_{i+1} = D_{i+1} - L_{i+1} G_i
//! C_{i+1}  =         - L_{i+1} H_i
//! b~_{i+1} = b_{i+1} - L_{i+1} y_i
//! ```
//!
//! so that block row `i` has become `x_i + G_i x_{i+1} + H_i x_{n-1} = y_i`
//! (with no `G` term for `i = n-2`).
//!
//! The factorisation forms the inverse `X_i = D~_i^{-1} = U^{-1} L^{-1} P_i`
//! explicitly from the LU (`L^{-1}` using its triangle, then `U^{-1}`,
//! then the row interchanges as column interchanges). Because `U_i` and
//! `L_i` are diagonal, `G_i = X_i U_i` is then a column scaling of `X_i`,
//! and the border chain `H_i = -(X_i L_i) H_{i-1}` is one dense product,
//! instead of two triangular solves with `m` right-hand sides each. The
//! right-hand side `y_i` of a solve still goes through the LU factors.
//!
//! **Backward sweep** (`i = n-3 .. 0`). Writing `x_i = z_i - Z_i x_{n-1}`
//! with `Z_{n-2} = H_{n-2}`, `z_{n-2} = y_{n-2}`:
//!
//! ```text
//! Z_i = H_i - G_i Z_{i+1}
//! z_i = y_i - G_i z_{i+1}
//! ```
//!
//! **Border.** Substituting `x_0` and `x_{n-2}` into block row `n-1` gives
//! the `m×m` Schur complement system
//!
//! ```text
//! S = D_{n-1} - U_{n-1} Z_0 - L_{n-1} Z_{n-2}
//! S x_{n-1} = b_{n-1} - U_{n-1} z_0 - L_{n-1} z_{n-2}
//! ```
//!
//! which is solved by one more dense LU with scaled partial pivoting; finally
//! `x_i = z_i - Z_i x_{n-1}` for `i = 0 .. n-2`. Products with `L_i`, `U_i`
//! are row or column scalings (they are diagonal), costing `O(m^2)`.
//!
//! # Pivoting
//!
//! Pivoting is done only *within* each `m×m` block (row interchanges inside
//! `D~_i` and `S`); there is no pivoting across blocks, so the method relies
//! on the chain being block diagonally dominant "enough" (as for the Thomas
//! algorithm), which is the case for the finite-volume Jacobians it targets.
//!
//! Inside a block the pivot rule is *scaled* partial pivoting: before
//! factoring, each row gets the scale `s_r = max_j |a_rj|` (`O(m^2)`), and at
//! step `k` the pivot row is the candidate `r >= k` maximising
//! `|a_rk| / s_r`. Row interchanges only, exactly like partial pivoting, but
//! the choice does not depend on how the equations are scaled. This matters
//! here: a row of the global system scaled by `s` scales the same row of
//! `D~_i` (and of `G_i`, `H_i`, `y_i`), so with scaled pivoting the computed
//! `x` is unchanged by row scaling (bit for bit for powers of two), while
//! plain partial pivoting lets a row with a large scale win the pivot on a
//! relatively small entry (in the tests, rows scaled by up to `10^±6` raise
//! the relative error of plain partial pivoting from `~1e-16` to as much as
//! `3e-10`; scaled pivoting stays at `~1e-16`).
//! Blocks with small or zero diagonal entries are handled as with ordinary
//! partial pivoting.
//!
//! # Cost
//!
//! Per block row: one LU (`2/3 m^3` flops), the inverse from it
//! (`4/3 m^3`: `1/3` for `L^{-1}`, `1` for `U^{-1} L^{-1}`), the product
//! `(X_i L_i) H_{i-1}` (`2 m^3`) and the product `G_i Z_{i+1}` of the
//! backward sweep (`2 m^3`): about `6 n m^3` flops overall, plus `O(n m^2)`
//! for the diagonal couplings. A solve with the factors costs `6 m^2`
//! flops per block row and right-hand side.
//!
//! # Kernels
//!
//! Two thirds of the flops are in the two dense products, the rest in the
//! LU and the inverse; all of them go through one register-tiled kernel
//! (`Product`: `C -= A B` with a `4×4` block of `C`, `4×8` for `f32`, held
//! in registers while `k` runs, so every loaded element of `A` and `B`
//! serves several multiply-adds; the compiler vectorises it). The LU is
//! blocked (panels of 8 columns, trailing update through the kernel), the
//! triangular solves work in blocks of 4 rows (kernel for everything left
//! of or below the block, row `axpy`s inside it). One right-hand side is
//! substituted with dot products in eight partial sums. Everything is
//! safe, portable code: on x86-64 the default target (SSE2) gets about
//! 13–14 GFlop/s on the products and 4–9 GFlop/s on the LU (m = 24 … 96,
//! one core of the development machine); the LU panels, pivot searches and
//! the `O(m^2)` passes over each block are the remaining overhead.
//!
//! Measured against the previous implementation (row `axpy`s everywhere,
//! `G_i` and `H_i` by `m`-column triangular solves, 6.7 n m^3 flops) on the
//! systems of the `linalg` bench of `bigend-benches` (factor + one solve,
//! and one more solve; x86-64 baseline target). The development machine
//! was shared (load 5–6 on 2 cores), so the table gives medians of
//! per-thread CPU time with old and new code interleaved in one process.
//! Criterion's wall-clock medians in the same period scattered by up to a
//! factor of 1.6 between runs (ratios 1.1–2.3× for factor + solve, 2–4.4×
//! for the solve). The solutions agree with the old code's to `2e-15`
//! relative (rounding: the summation order changed).
//!
//! ```text
//! (n, m)      factor + solve           solve
//!             before     after        before    after
//! (96, 24)    1.46 ms    1.02 ms      179 µs     67 µs
//! (96, 40)    5.57 ms    3.80 ms      533 µs    204 µs
//! (192, 48)   23.0 ms    17.3 ms      4.07 ms   2.83 ms
//! (384, 96)   278 ms     185 ms       20.0 ms   11.6 ms
//! ```
//!
//! A 2× gain is out of reach on the baseline target: the new code does
//! `6 n m^3` flops, and at the products' 13–14 GFlop/s that alone is
//! ≈ 0.6 ms for (96, 24). Built with `-C target-cpu=native` (AVX-512
//! machine) the new code took 0.74 ms there (old: 1.34 ms).
//!
//! The border chain `H_i` shrinks geometrically along the chain. With
//! strongly dominant blocks (diagonal of order `m`) and a few hundred
//! block rows it passes through the subnormal range, where x86 arithmetic
//! is far slower: (384, 96) with such blocks took 0.72 s, with the bench's
//! moderately dominant ones 0.23 s for the same flops, before and after
//! this rewrite alike. Nothing is done about it (flushing tiny entries of
//! `H_i` to zero would change results, if only below `1e-300`).
//!
//! # Factor and solve
//!
//! [`factor_block_cyclic`] keeps what a solve needs: the caller's `diag`
//! holds the `G_i`, and a factor buffer of [`block_cyclic_factor_len`]
//! scalars the LU factors of every `D~_i` and of `S`, the `Z_i` and the
//! row scales; the row interchanges go to a `&mut [usize]` of
//! [`block_cyclic_pivots_len`] entries (LAPACK `getrf` convention), so no
//! integer is ever encoded as a `T`. [`BlockCyclicLu::solve`] then
//! solves for any number of right-hand sides (a bordered Newton system needs
//! three: the residual and two border columns). Nothing is allocated.
//!
//! The dense [`lu_factor_in_place`] / [`lu_factor_scaled_in_place`] and
//! [`lu_solve_in_place`] / [`lu_solve_multi_in_place`] are the same block
//! LU for a single dense matrix.

use core::fmt;

use nalgebra::RealField;

/// Errors of the linear solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinalgError {
    /// A pivot was zero or not finite while factoring block row `block`
    /// (row `row` inside it).
    ///
    /// For `block < n-1` the failing matrix is the eliminated diagonal block
    /// `D~_block`; for `block == n-1` it is the final Schur complement `S`.
    /// `row` is the elimination step (pivot position) at which no usable
    /// pivot was found.
    Singular {
        /// Block row being factored.
        block: usize,
        /// Pivot position inside that block.
        row: usize,
    },
    /// A slice had the wrong length: `which` names it ("diag", "lower",
    /// "upper", "rhs", "scratch"), with the needed and given lengths.
    BadLength {
        /// Name of the offending argument.
        which: &'static str,
        /// Length required (for "scratch": the minimum length).
        needed: usize,
        /// Length passed in.
        got: usize,
    },
    /// Fewer than three block rows.
    TooFewBlocks {
        /// Number of block rows passed in.
        n: usize,
    },
    /// A solve was asked of a factorisation that holds no factors.
    NotFactored,
}

impl fmt::Display for LinalgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            LinalgError::Singular { block, row } => write!(
                f,
                "singular or non-finite pivot in block row {block} (pivot row {row})"
            ),
            LinalgError::BadLength { which, needed, got } => {
                write!(f, "slice `{which}` has length {got}, needed {needed}")
            }
            LinalgError::TooFewBlocks { n } => {
                write!(
                    f,
                    "cyclic block solver needs at least 3 block rows, got {n}"
                )
            }
            LinalgError::NotFactored => write!(f, "solve before any factorisation"),
        }
    }
}

impl core::error::Error for LinalgError {}

/// Factor storage (in scalars) that [`factor_block_cyclic`] needs for `n`
/// blocks of size `m`: `(2n - 1) m^2 + m` (saturating on overflow, so an
/// absurd request fails the length check instead of wrapping).
///
/// Layout: the LU factors of the `n - 1` eliminated diagonal blocks and of
/// the border Schur complement (`n m^2`), the `n - 1` blocks `Z_i` of the
/// backward sweep, and `m` row scales for the scaled partial pivoting.
#[must_use]
pub const fn block_cyclic_factor_len(n: usize, m: usize) -> usize {
    n.saturating_mul(2)
        .saturating_sub(1)
        .saturating_mul(m)
        .saturating_mul(m)
        .saturating_add(m)
}

/// Row interchanges [`factor_block_cyclic`] records: `m` per block row.
#[must_use]
pub const fn block_cyclic_pivots_len(n: usize, m: usize) -> usize {
    n.saturating_mul(m)
}

/// `dst -= alpha * src` (elementwise over the common length).
#[inline]
fn sub_scaled<T: RealField + Copy>(dst: &mut [T], alpha: T, src: &[T]) {
    if alpha == T::zero() {
        return;
    }
    for (d, &s) in dst.iter_mut().zip(src) {
        *d -= alpha * s;
    }
}

/// `Σ x_j y_j` over the common length, accumulated in eight interleaved
/// partial sums (lane `j mod 8`) that are added pairwise at the end, so the
/// loop vectorises. The order is fixed, so the result is deterministic.
#[inline]
fn dot<T: RealField + Copy>(x: &[T], y: &[T]) -> T {
    let len = x.len().min(y.len());
    let (xs, ys) = (x[..len].chunks_exact(8), y[..len].chunks_exact(8));
    let mut tail = T::zero();
    for (&a, &b) in xs.remainder().iter().zip(ys.remainder()) {
        tail += a * b;
    }
    let mut acc = [T::zero(); 8];
    for (a, b) in xs.zip(ys) {
        for j in 0..8 {
            acc[j] += a[j] * b[j];
        }
    }
    let [a0, a1, a2, a3, a4, a5, a6, a7] = acc;
    ((a0 + a4) + (a2 + a6)) + ((a1 + a5) + (a3 + a7)) + tail
}

/// Swaps rows `k < p` of a row-major matrix with `c` columns.
#[inline]
fn swap_rows<T>(b: &mut [T], c: usize, k: usize, p: usize) {
    debug_assert!(k < p);
    let (top, bottom) = b.split_at_mut(p * c);
    top[k * c..(k + 1) * c].swap_with_slice(&mut bottom[..c]);
}

/// Sets the `m×m` row-major block `a` to the identity.
#[inline]
fn set_identity<T: RealField + Copy>(a: &mut [T], m: usize) {
    a.fill(T::zero());
    for r in 0..m {
        a[r * m + r] = T::one();
    }
}

/// Largest `|x_j|` of a row (NaN entries are ignored), in four lanes so
/// that the loop vectorises.
#[inline]
fn row_abs_max<T: RealField + Copy>(x: &[T]) -> T {
    let larger = |s: T, v: T| if v > s { v } else { s };
    let chunks = x.chunks_exact(4);
    let tail = chunks.remainder();
    let mut acc = [T::zero(); 4];
    for c in chunks {
        for (s, &v) in acc.iter_mut().zip(c) {
            *s = larger(*s, v.abs());
        }
    }
    let [a, b, c, d] = acc;
    tail.iter()
        .fold(larger(larger(a, b), larger(c, d)), |s, &v| {
            larger(s, v.abs())
        })
}

/// Rows of the register tile of [`Product`]. Its width is 4 scalars, or 8
/// for `f32` on targets with at least sixteen 128-bit vector registers
/// (x86, aarch64), so a tile row is two vector registers there; on x86-64
/// baseline (SSE2) `4 × 4` measured fastest for `f64`, `6 × 4` and `2 × 4`
/// were 5–10 % and 20–50 % slower.
const TILE_ROWS: usize = 4;

/// Row block of the blocked triangular solves: the triangle inside a block
/// is done with row `axpy`s, everything else goes through [`Product`]
/// (4 measured faster than 8 and 16 for `m` = 24 … 96).
const BLOCK: usize = 4;

/// Panel width of the blocked LU: the panel is eliminated with short row
/// `axpy`s, the trailing matrix gets its rank-`LU_BLOCK` update through
/// [`Product`].
const LU_BLOCK: usize = 8;

/// A matrix operand of a [`Product`]: element `(r, k)` is
/// `data[off + r * ld + k]`.
#[derive(Clone, Copy)]
struct Operand<'a, T> {
    /// `Some(s)`: stored in `s`; `None`: stored in the output slice itself,
    /// in a region the product does not write.
    data: Option<&'a [T]>,
    /// Offset of element `(0, 0)`.
    off: usize,
    /// Row stride.
    ld: usize,
}

impl<'a, T> Operand<'a, T> {
    /// An operand in its own slice.
    fn of(data: &'a [T], off: usize, ld: usize) -> Self {
        Self {
            data: Some(data),
            off,
            ld,
        }
    }

    /// An operand inside the output slice.
    fn inner(off: usize, ld: usize) -> Self {
        Self {
            data: None,
            off,
            ld,
        }
    }
}

/// The update `C -= A B` of a `rows×cols` block `C` (offset `c_off`, row
/// stride `ldc` in the output slice) by `A` (`rows×depth`) times `B`
/// (`depth×cols`).
///
/// Every element of `C` gets its `depth` products subtracted one by one in
/// order of `k` (the same rounding as a sequence of row `axpy`s), but a
/// `TILE_ROWS × W` block of `C` is held in registers meanwhile, so each
/// loaded element of `A` and `B` serves several multiply-adds. This is the
/// inner kernel of the LU, the triangular solves, the inverse and the two
/// products of the sweeps.
#[derive(Clone, Copy)]
struct Product<'a, T> {
    c_off: usize,
    ldc: usize,
    rows: usize,
    cols: usize,
    depth: usize,
    a: Operand<'a, T>,
    b: Operand<'a, T>,
}

impl<T: RealField + Copy> Product<'_, T> {
    /// Applies the update to `c`.
    fn apply(&self, c: &mut [T]) {
        if self.rows == 0 || self.cols == 0 || self.depth == 0 {
            return;
        }
        let wide = cfg!(any(
            target_arch = "x86",
            target_arch = "x86_64",
            target_arch = "aarch64"
        ));
        if wide && core::mem::size_of::<T>() <= 4 {
            self.rows_of::<8>(c);
        } else {
            self.rows_of::<4>(c);
        }
    }

    /// All row tiles, `W` columns wide.
    fn rows_of<const W: usize>(&self, c: &mut [T]) {
        let mut r = 0;
        while r + TILE_ROWS <= self.rows {
            self.cols_of::<TILE_ROWS, W>(c, r);
            r += TILE_ROWS;
        }
        while r < self.rows {
            self.cols_of::<1, W>(c, r);
            r += 1;
        }
    }

    /// The tiles of rows `r .. r + R`.
    fn cols_of<const R: usize, const W: usize>(&self, c: &mut [T], r: usize) {
        let mut j = 0;
        while j + W <= self.cols {
            self.tile::<R, W>(c, r, j);
            j += W;
        }
        while j < self.cols {
            self.tile::<R, 1>(c, r, j);
            j += 1;
        }
    }

    /// The `R×W` tile of `C` at `(r, j)`.
    #[inline(always)]
    fn tile<const R: usize, const W: usize>(&self, c: &mut [T], r: usize, j: usize) {
        let mut acc = [[T::zero(); W]; R];
        for (q, row) in acc.iter_mut().enumerate() {
            let at = self.c_off + (r + q) * self.ldc + j;
            row.copy_from_slice(&c[at..at + W]);
        }
        {
            let own: &[T] = c;
            let (a, b) = (self.a.data.unwrap_or(own), self.b.data.unwrap_or(own));
            let (lda, ldb, depth) = (self.a.ld, self.b.ld, self.depth);
            let a0 = self.a.off + r * lda;
            let a_rows: [&[T]; R] = core::array::from_fn(|q| &a[a0 + q * lda..][..depth]);
            let mut at = self.b.off + j;
            for k in 0..depth {
                let b_row: &[T; W] = b[at..at + W].try_into().expect("W elements");
                for (acc_q, a_q) in acc.iter_mut().zip(&a_rows) {
                    let aqk = a_q[k];
                    for (v, &bv) in acc_q.iter_mut().zip(b_row) {
                        *v -= aqk * bv;
                    }
                }
                at += ldb;
            }
        }
        for (q, row) in acc.iter().enumerate() {
            let at = self.c_off + (r + q) * self.ldc + j;
            c[at..at + W].copy_from_slice(row);
        }
    }
}

/// LU factorisation with row interchanges of the row-major `m×m` matrix in
/// `a[..m*m]`. Every interchange `(k, p)` (`k < p`) is applied to the whole
/// rows of `a` (LAPACK convention) and reported to `on_swap`.
///
/// With `scale == None` this is plain partial pivoting (largest `|a_rk|`).
/// With `Some(scale)` (length `>= m`) it is scaled partial pivoting: the
/// scale `s_r = max_j |a_rj|` of every row is computed once from the input,
/// and the pivot maximises `|a_rk| / s_r`, which makes the pivot choice
/// invariant under row scaling.
///
/// Blocked right-looking elimination (LAPACK `getrf` order): a panel of
/// [`BLOCK`] columns is eliminated with row `axpy`s restricted to the panel,
/// then the panel's block row of `U` is finished by a small triangular
/// solve, and the trailing matrix gets the panel's rank-`BLOCK` update
/// through [`Product`]. Each entry receives exactly the updates of the
/// unblocked algorithm in the same order, so the factors are the same.
///
/// Returns `Err(k)` if at step `k` no candidate (column `k`, rows `k..m`) is
/// usable: all are zero, or one is not finite.
fn factor_with<T: RealField + Copy>(
    a: &mut [T],
    m: usize,
    mut scale: Option<&mut [T]>,
    mut on_swap: impl FnMut(usize, usize),
) -> Result<(), usize> {
    if m == 0 {
        return Ok(());
    }
    let a = &mut a[..m * m];
    if let Some(s) = scale.as_deref_mut() {
        for (s_r, row) in s[..m].iter_mut().zip(a.chunks_exact(m)) {
            *s_r = row_abs_max(row);
        }
    }
    for k0 in (0..m).step_by(LU_BLOCK) {
        let kend = (k0 + LU_BLOCK).min(m);
        // Panel: columns k0 .. kend, all rows below the diagonal.
        for k in k0..kend {
            // Pivot: the largest |a_rk| / s_r, compared as
            // |a_rk| s_best > |a_best,k| s_r (no division).
            // A zero or infinite row scale can only come with a zero or
            // infinite entry; such a row is never chosen (a zero scale is
            // excluded explicitly, an infinite one fails the comparison).
            let mut p = k;
            let (mut best, mut best_s) = (T::zero(), T::one());
            let mut finite = true;
            for r in k..m {
                let v = a[r * m + k].abs();
                finite &= v.is_finite();
                let s_r = scale.as_deref().map_or(T::one(), |s| s[r]);
                if s_r > T::zero() && v * best_s > best * s_r {
                    (best, best_s) = (v, s_r);
                    p = r;
                }
            }
            if !finite || best == T::zero() {
                return Err(k);
            }
            if p != k {
                swap_rows(a, m, k, p);
                if let Some(s) = scale.as_deref_mut() {
                    s.swap(k, p);
                }
                on_swap(k, p);
            }
            let (top, bottom) = a.split_at_mut((k + 1) * m);
            let pivot_row = &top[k * m..];
            let pivot = pivot_row[k];
            // Multipliers via the reciprocal of the pivot (one division per
            // column, as LAPACK `getf2`), by division if it overflows.
            let recip = Some(T::one() / pivot).filter(|q| q.is_finite());
            for row in bottom.chunks_exact_mut(m) {
                let l = recip.map_or_else(|| row[k] / pivot, |q| row[k] * q);
                row[k] = l;
                for (d, &pv) in row[k + 1..kend].iter_mut().zip(&pivot_row[k + 1..kend]) {
                    *d -= l * pv;
                }
            }
        }
        if kend == m {
            break;
        }
        // Block row of U right of the panel: unit lower triangular solve.
        for r in k0 + 1..kend {
            let (top, rest) = a.split_at_mut(r * m);
            let (l_row, u_row) = rest[..m].split_at_mut(kend);
            for (p, &l) in (k0..r).zip(&l_row[k0..r]) {
                sub_scaled(u_row, l, &top[p * m + kend..(p + 1) * m]);
            }
        }
        // Trailing matrix: A22 -= L21 U12.
        Product {
            c_off: kend * m + kend,
            ldc: m,
            rows: m - kend,
            cols: m - kend,
            depth: kend - k0,
            a: Operand::inner(kend * m + k0, m),
            b: Operand::inner(k0 * m + kend, m),
        }
        .apply(a);
    }
    Ok(())
}

/// Solves `L U X = B` in place for the row-major `m×c` matrix `b`, where `a`
/// holds the unit-lower `L` and upper `U` factors from [`factor_with`] and the
/// row interchanges have already been applied to `b`.
///
/// One right-hand side is substituted with [`dot`] products along the rows
/// of the factors; several go through blocked triangular solves
/// ([`forward_multi`], [`backward_multi`]).
fn lu_substitute<T: RealField + Copy>(a: &[T], m: usize, b: &mut [T], c: usize) {
    if m == 0 || c == 0 {
        return;
    }
    let a = &a[..m * m];
    let b = &mut b[..m * c];
    if c == 1 {
        for r in 1..m {
            let (done, rest) = b.split_at_mut(r);
            rest[0] -= dot(&a[r * m..r * m + r], done);
        }
        for r in (0..m).rev() {
            let (head, tail) = b.split_at_mut(r + 1);
            head[r] = (head[r] - dot(&a[r * m + r + 1..(r + 1) * m], tail)) / a[r * m + r];
        }
    } else {
        forward_multi(a, m, b, c);
        backward_multi(a, m, b, c);
    }
}

/// `X = L^{-1} X` for the row-major `m×c` matrix `x` and the unit lower
/// factor in `a`: blocks of [`BLOCK`] rows first get the contribution of all
/// rows above through [`Product`], then the small triangle inside the block.
fn forward_multi<T: RealField + Copy>(a: &[T], m: usize, x: &mut [T], c: usize) {
    let mut r0 = 0;
    while r0 < m {
        let end = (r0 + BLOCK).min(m);
        Product {
            c_off: r0 * c,
            ldc: c,
            rows: end - r0,
            cols: c,
            depth: r0,
            a: Operand::of(a, r0 * m, m),
            b: Operand::inner(0, c),
        }
        .apply(x);
        for r in r0 + 1..end {
            let (done, rest) = x.split_at_mut(r * c);
            let row = &mut rest[..c];
            for (p, &l) in (r0..r).zip(&a[r * m + r0..r * m + r]) {
                sub_scaled(row, l, &done[p * c..(p + 1) * c]);
            }
        }
        r0 = end;
    }
}

/// `X = U^{-1} X` for the row-major `m×c` matrix `x` and the upper factor
/// in `a`, by blocks of [`BLOCK`] rows from the bottom (as [`forward_multi`]).
fn backward_multi<T: RealField + Copy>(a: &[T], m: usize, x: &mut [T], c: usize) {
    let mut end = m;
    while end > 0 {
        let r0 = end.saturating_sub(BLOCK);
        Product {
            c_off: r0 * c,
            ldc: c,
            rows: end - r0,
            cols: c,
            depth: m - end,
            a: Operand::of(a, r0 * m + end, m),
            b: Operand::inner(end * c, c),
        }
        .apply(x);
        for r in (r0..end).rev() {
            let (head, tail) = x.split_at_mut((r + 1) * c);
            let row = &mut head[r * c..];
            for (row_p, &u) in tail.chunks_exact(c).zip(&a[r * m + r + 1..r * m + end]) {
                sub_scaled(row, u, row_p);
            }
            let d_inv = T::one() / a[r * m + r];
            for v in row.iter_mut() {
                *v *= d_inv;
            }
        }
        end = r0;
    }
}

/// LU factorisation with partial pivoting (largest `|a_rk|` in the column,
/// as LAPACK `getrf`), in place, of the row-major `m×m` matrix `a`.
///
/// See [`lu_factor_scaled_in_place`] for the row-scaling-invariant variant
/// used by [`factor_block_cyclic`].
///
/// On success `a` holds `L` (unit lower triangle, diagonal not stored) and
/// `U` (upper triangle including the diagonal) with `P A = L U`, and
/// `pivots[k]` (`>= k`) is the row that was interchanged with row `k` at
/// elimination step `k` (LAPACK `getrf` convention, 0-based). Pass both to
/// [`lu_solve_in_place`] or [`lu_solve_multi_in_place`].
///
/// # Errors
///
/// `Err(k)` if at step `k` every pivot candidate is zero or one is not
/// finite (the matrix is singular, or contains NaN/inf). `a` and `pivots`
/// are then only partially updated.
///
/// # Panics
///
/// If `a.len() != m * m` or `pivots.len() != m`.
pub fn lu_factor_in_place<T: RealField + Copy>(
    a: &mut [T],
    m: usize,
    pivots: &mut [usize],
) -> Result<(), usize> {
    assert_eq!(a.len(), m * m, "lu_factor_in_place: a must be m*m");
    assert_eq!(pivots.len(), m, "lu_factor_in_place: pivots must be m");
    for (k, p) in pivots.iter_mut().enumerate() {
        *p = k;
    }
    factor_with(a, m, None, |k, p| pivots[k] = p)
}

/// LU factorisation with *scaled* partial pivoting, in place, of the
/// row-major `m×m` matrix `a`; `scale` (length `m`) is scratch.
///
/// Identical to [`lu_factor_in_place`] (same output format, same solve
/// routines) except for the pivot choice: the scale `s_r = max_j |a_rj|` of
/// every input row is computed once (stored in `scale`, permuted along with
/// the rows), and at step `k` the pivot is the candidate row maximising
/// `|a_rk| / s_r`. The pivot sequence, and hence the accuracy, is therefore
/// unaffected by scaling the rows of `A` (and `b`) by arbitrary factors,
/// which plain partial pivoting is not. The extra cost is `O(m^2)`.
///
/// On return `scale[k]` is the scale of the input row that ended up in
/// position `k`.
///
/// # Errors
///
/// As [`lu_factor_in_place`].
///
/// # Panics
///
/// If `a.len() != m * m`, `pivots.len() != m` or `scale.len() != m`.
pub fn lu_factor_scaled_in_place<T: RealField + Copy>(
    a: &mut [T],
    m: usize,
    pivots: &mut [usize],
    scale: &mut [T],
) -> Result<(), usize> {
    assert_eq!(a.len(), m * m, "lu_factor_scaled_in_place: a must be m*m");
    assert_eq!(
        pivots.len(),
        m,
        "lu_factor_scaled_in_place: pivots must be m"
    );
    assert_eq!(scale.len(), m, "lu_factor_scaled_in_place: scale must be m");
    for (k, p) in pivots.iter_mut().enumerate() {
        *p = k;
    }
    factor_with(a, m, Some(scale), |k, p| pivots[k] = p)
}

/// Solves `A x = b` in place (`b` becomes `x`, length `m`) from the factors
/// computed by [`lu_factor_in_place`] or [`lu_factor_scaled_in_place`].
///
/// # Panics
///
/// If `a.len() != m * m`, `pivots.len() != m` or `b.len() != m`.
pub fn lu_solve_in_place<T: RealField + Copy>(a: &[T], m: usize, pivots: &[usize], b: &mut [T]) {
    lu_solve_multi_in_place(a, m, pivots, b, 1);
}

/// Solves `A X = B` in place for `nrhs` right-hand sides: `b` is the
/// row-major `m×nrhs` matrix `B` and becomes `X`. Uses the factors computed
/// by [`lu_factor_in_place`] or [`lu_factor_scaled_in_place`].
///
/// # Panics
///
/// If `a.len() != m * m`, `pivots.len() != m`, `b.len() != m * nrhs`, or a
/// pivot index is out of range.
pub fn lu_solve_multi_in_place<T: RealField + Copy>(
    a: &[T],
    m: usize,
    pivots: &[usize],
    b: &mut [T],
    nrhs: usize,
) {
    assert_eq!(a.len(), m * m, "lu_solve: a must be m*m");
    assert_eq!(pivots.len(), m, "lu_solve: pivots must be m");
    assert_eq!(b.len(), m * nrhs, "lu_solve: b must be m*nrhs");
    for (k, &p) in pivots.iter().enumerate() {
        assert!(p < m, "lu_solve: pivot index out of range");
        if p > k {
            swap_rows(b, nrhs, k, p);
        }
    }
    lu_substitute(a, m, b, nrhs);
}

/// Length checks shared by [`factor_block_cyclic`] and [`BlockCyclicLu::solve`]:
/// `lower`, `diag`, `upper` exactly, `factors` and `pivots` at least their
/// needed lengths. Returns `[n m, m², factor length]`.
fn check_lengths(
    n: usize,
    m: usize,
    [lower, diag, upper]: [usize; 3],
    [factors, pivots]: [usize; 2],
) -> Result<[usize; 3], LinalgError> {
    if n < 3 {
        return Err(LinalgError::TooFewBlocks { n });
    }
    let nm = n.saturating_mul(m);
    let mm = m.saturating_mul(m);
    let need = block_cyclic_factor_len(n, m);
    let exact = [
        ("diag", n.saturating_mul(mm), diag),
        ("lower", nm, lower),
        ("upper", nm, upper),
    ];
    for (which, needed, got) in exact {
        if got != needed {
            return Err(LinalgError::BadLength { which, needed, got });
        }
    }
    for (which, needed, got) in [("factors", need, factors), ("pivots", nm, pivots)] {
        if got < needed {
            return Err(LinalgError::BadLength { which, needed, got });
        }
    }
    Ok([nm, mm, need])
}

/// Factors the cyclic block-tridiagonal matrix `(lower, diag, upper)` (see
/// the module docs), keeping everything a later [`BlockCyclicLu::solve`]
/// needs for any number of right-hand sides.
///
/// * `lower`, `upper`: diagonals of `L_i`, `U_i`, length `n*m` each (read only).
/// * `diag`: the dense blocks `D_i`, row-major, length `n*m*m`; on return
///   it holds the `G_i = D~_i^{-1} U_i` of the forward sweep (blocks
///   `n-2`, `n-1` unspecified).
/// * `factors`: at least [`block_cyclic_factor_len`]`(n, m)` scalars: the
///   LU factors of every `D~_i` and of the border Schur complement `S`, the
///   `Z_i` of the backward sweep and the row scales (contents on entry do
///   not matter; it may be longer).
/// * `pivots`: at least [`block_cyclic_pivots_len`]`(n, m)` row interchanges
///   (`m` per block, LAPACK `getrf` convention).
///
/// Cost `≈ 6 n m^3` flops; nothing is allocated. For `m == 0` this
/// returns `Ok(())` after the checks.
///
/// # Errors
/// [`LinalgError::TooFewBlocks`] if `n < 3` (checked first);
/// [`LinalgError::BadLength`] for a slice of the wrong length (`diag`,
/// `lower`, `upper` exactly; `factors`, `pivots` at least);
/// [`LinalgError::Singular`] if a block pivot is zero or not finite.
/// Nothing panics on bad input.
pub fn factor_block_cyclic<T: RealField + Copy>(
    n: usize,
    m: usize,
    lower: &[T],
    diag: &mut [T],
    upper: &[T],
    factors: &mut [T],
    pivots: &mut [usize],
) -> Result<(), LinalgError> {
    let [nm, mm, need] = check_lengths(
        n,
        m,
        [lower.len(), diag.len(), upper.len()],
        [factors.len(), pivots.len()],
    )?;
    if m == 0 {
        return Ok(());
    }
    // Factor layout: LU of D~_0 .. D~_{n-2} and S, then Z_0 .. Z_{n-2}, then row scales.
    let (lus, rest) = factors[..need].split_at_mut(n * mm);
    let (zs, scale) = rest.split_at_mut((n - 1) * mm);
    // The LU of S comes last; until then its block is scratch.
    let (lus, s) = lus.split_at_mut((n - 1) * mm);

    // ---- Forward sweep over block rows 0 .. n-2 (H_i kept in zs). ----
    for i in 0..n - 1 {
        let last = i == n - 2;
        let (d_head, d_tail) = diag.split_at_mut((i + 1) * mm);
        let x_i = &mut d_head[i * mm..];
        let lu = &mut lus[i * mm..(i + 1) * mm];
        let piv = &mut pivots[i * m..(i + 1) * m];
        lu.copy_from_slice(x_i);
        factor_block(lu, m, piv, scale).map_err(|row| LinalgError::Singular { block: i, row })?;
        // X_i = D~_i^{-1}, in place of D~_i.
        invert_factored(lu, m, piv, x_i);
        // H_i = X_i C_i with C_0 = L_0, C_i = -L_i H_{i-1} and, for the last
        // row of the chain, U_{n-2} added (it couples to the border directly).
        let (h_done, h_rest) = zs.split_at_mut(i * mm);
        let h_i = &mut h_rest[..mm];
        let l_i = &lower[i * m..(i + 1) * m];
        if i == 0 {
            scale_columns(h_i, x_i, l_i);
        } else {
            // K_i = X_i L_i (in the scratch block), H_i = [X_i U_{n-2}] - K_i H_{i-1}.
            scale_columns(s, x_i, l_i);
            if last {
                scale_columns(h_i, x_i, &upper[i * m..(i + 1) * m]);
            } else {
                h_i.fill(T::zero());
            }
            Product {
                c_off: 0,
                ldc: m,
                rows: m,
                cols: m,
                depth: m,
                a: Operand::of(s, 0, m),
                b: Operand::of(h_done, (i - 1) * mm, m),
            }
            .apply(h_i);
        }
        if !last {
            // G_i = X_i U_i (column scaling) and, eliminating x_i from block
            // row i+1, D~_{i+1} = D_{i+1} - L_{i+1} G_i (row scaling).
            let u_i = &upper[i * m..(i + 1) * m];
            let l_next = &lower[(i + 1) * m..(i + 2) * m];
            for ((g_row, d_row), &l) in x_i
                .chunks_exact_mut(m)
                .zip(d_tail.chunks_exact_mut(m))
                .zip(l_next)
            {
                for ((g, d), &u) in g_row.iter_mut().zip(d_row).zip(u_i) {
                    *g *= u;
                    *d -= l * *g;
                }
            }
        }
    }

    // ---- Backward sweep: Z_i = H_i - G_i Z_{i+1}. ----
    for i in (0..n - 2).rev() {
        let (z_head, z_tail) = zs.split_at_mut((i + 1) * mm);
        Product {
            c_off: i * mm,
            ldc: m,
            rows: m,
            cols: m,
            depth: m,
            a: Operand::of(diag, i * mm, m),
            b: Operand::of(z_tail, 0, m),
        }
        .apply(z_head);
    }

    // ---- Border: S = D_{n-1} - U_{n-1} Z_0 - L_{n-1} Z_{n-2}. ----
    s.copy_from_slice(&diag[(n - 1) * mm..]);
    let u_last = &upper[(n - 1) * m..];
    let l_last = &lower[(n - 1) * m..];
    for r in 0..m {
        let rows = r * m..(r + 1) * m;
        sub_scaled(&mut s[rows.clone()], u_last[r], &zs[rows.clone()]);
        sub_scaled(&mut s[rows.clone()], l_last[r], &zs[(n - 2) * mm..][rows]);
    }
    factor_block(s, m, &mut pivots[(n - 1) * m..nm], scale)
        .map_err(|row| LinalgError::Singular { block: n - 1, row })
}

/// `out = x diag(d)` for `m×m` row-major blocks (`out[r][c] = x[r][c] d[c]`).
fn scale_columns<T: RealField + Copy>(out: &mut [T], x: &[T], d: &[T]) {
    let m = d.len();
    for (o_row, x_row) in out.chunks_exact_mut(m).zip(x.chunks_exact(m)) {
        for ((o, &v), &s) in o_row.iter_mut().zip(x_row).zip(d) {
            *o = v * s;
        }
    }
}

/// The inverse `X = A^{-1} = U^{-1} L^{-1} P` of a block factored by
/// [`factor_block`] (`lu`, `pivots`), into `x` (`m×m`, row-major).
///
/// `L^{-1}` is formed in place of the identity, using that it is lower
/// triangular (`m^3/3` flops), then multiplied by `U^{-1}` with
/// [`backward_multi`] (`m^3`), and finally the row interchanges become
/// column interchanges, applied in reverse order.
fn invert_factored<T: RealField + Copy>(lu: &[T], m: usize, pivots: &[usize], x: &mut [T]) {
    set_identity(x, m);
    // W = L^{-1}: row r is e_r - Σ_{k<r} L[r][k] W[k], and W[k] vanishes
    // right of column k. Blocks of BLOCK rows; columns in chunks of BLOCK.
    let mut r0 = 0;
    while r0 < m {
        let end = (r0 + BLOCK).min(m);
        let mut c0 = 0;
        while c0 < r0 {
            let c_end = (c0 + BLOCK).min(r0);
            // Only rows k >= c0 of W have entries in columns c0 .. c_end.
            Product {
                c_off: r0 * m + c0,
                ldc: m,
                rows: end - r0,
                cols: c_end - c0,
                depth: r0 - c0,
                a: Operand::of(lu, r0 * m + c0, m),
                b: Operand::inner(c0 * m + c0, m),
            }
            .apply(x);
            c0 = c_end;
        }
        for r in r0 + 1..end {
            let (done, rest) = x.split_at_mut(r * m);
            let row = &mut rest[..m];
            for (p, &l) in (r0..r).zip(&lu[r * m + r0..r * m + r]) {
                sub_scaled(&mut row[..=p], l, &done[p * m..=p * m + p]);
            }
        }
        r0 = end;
    }
    backward_multi(lu, m, x, m);
    for (k, &p) in pivots.iter().enumerate().rev() {
        if p != k {
            for row in x.chunks_exact_mut(m) {
                row.swap(k, p);
            }
        }
    }
}

/// A factored cyclic block-tridiagonal matrix: `lower`, `upper` as given
/// to [`factor_block_cyclic`], `diag`, `factors` and `pivots` as it left them.
#[derive(Debug, Clone, Copy)]
pub struct BlockCyclicLu<'a, T> {
    /// Number of block rows `n`.
    pub n: usize,
    /// Block size `m`.
    pub m: usize,
    /// Diagonals of `L_i`.
    pub lower: &'a [T],
    /// The `G_i` left in `diag` by the factorisation.
    pub diag: &'a [T],
    /// Diagonals of `U_i`.
    pub upper: &'a [T],
    /// The factor buffer.
    pub factors: &'a [T],
    /// The row interchanges.
    pub pivots: &'a [usize],
}

impl<T: RealField + Copy> BlockCyclicLu<'_, T> {
    /// Solves `A x = b` in place (`rhs`: `b` on entry, `x` on return,
    /// length `n*m`). May be called any number of times for new right-hand
    /// sides; costs `O(n m^2)`.
    ///
    /// # Errors
    /// [`LinalgError::TooFewBlocks`] and [`LinalgError::BadLength`] as
    /// [`factor_block_cyclic`] (and `rhs` must be `n*m` long).
    pub fn solve(&self, rhs: &mut [T]) -> Result<(), LinalgError> {
        solve_factored(self, rhs)
    }
}

/// [`BlockCyclicLu::solve`].
fn solve_factored<T: RealField + Copy>(
    lu: &BlockCyclicLu<'_, T>,
    rhs: &mut [T],
) -> Result<(), LinalgError> {
    let BlockCyclicLu {
        n,
        m,
        lower,
        diag,
        upper,
        factors,
        pivots,
    } = *lu;
    let [nm, mm, need] = check_lengths(
        n,
        m,
        [lower.len(), diag.len(), upper.len()],
        [factors.len(), pivots.len()],
    )?;
    if rhs.len() != nm {
        return Err(LinalgError::BadLength {
            which: "rhs",
            needed: nm,
            got: rhs.len(),
        });
    }
    if m == 0 {
        return Ok(());
    }
    let (lus, rest) = factors[..need].split_at(n * mm);
    let zs = &rest[..(n - 1) * mm];
    // ---- Forward: y_i = D~_i^{-1} (b_i - L_i y_{i-1}). ----
    for i in 0..n - 1 {
        let (head, tail) = rhs.split_at_mut((i + 1) * m);
        let y_i = &mut head[i * m..];
        solve_block(
            &lus[i * mm..(i + 1) * mm],
            m,
            &pivots[i * m..(i + 1) * m],
            y_i,
            1,
        );
        if i + 1 < n - 1 {
            for ((b, &l), &y) in tail[..m].iter_mut().zip(&lower[(i + 1) * m..]).zip(&*y_i) {
                *b -= l * y;
            }
        }
    }
    // ---- Backward: z_i = y_i - G_i z_{i+1}. ----
    for i in (0..n - 2).rev() {
        let (head, tail) = rhs.split_at_mut((i + 1) * m);
        let z_i = &mut head[i * m..];
        let z_next = &tail[..m];
        for (z, g_row) in z_i
            .iter_mut()
            .zip(diag[i * mm..(i + 1) * mm].chunks_exact(m))
        {
            *z -= dot(g_row, z_next);
        }
    }
    // ---- Border: S x_{n-1} = b_{n-1} - U_{n-1} z_0 - L_{n-1} z_{n-2}. ----
    let (x_head, x_last) = rhs.split_at_mut((n - 1) * m);
    for r in 0..m {
        x_last[r] -=
            upper[(n - 1) * m + r] * x_head[r] + lower[(n - 1) * m + r] * x_head[(n - 2) * m + r];
    }
    solve_block(&lus[(n - 1) * mm..], m, &pivots[(n - 1) * m..nm], x_last, 1);
    // ---- x_i = z_i - Z_i x_{n-1}. ----
    for (x_i, z_i) in x_head.chunks_exact_mut(m).zip(zs.chunks_exact(mm)) {
        for (x, z_row) in x_i.iter_mut().zip(z_i.chunks_exact(m)) {
            *x -= dot(z_row, x_last);
        }
    }
    Ok(())
}

/// Scaled-pivoting LU of one `m×m` block in place, interchanges into `pivots`.
fn factor_block<T: RealField + Copy>(
    a: &mut [T],
    m: usize,
    pivots: &mut [usize],
    scale: &mut [T],
) -> Result<(), usize> {
    for (k, p) in pivots.iter_mut().enumerate() {
        *p = k;
    }
    factor_with(a, m, Some(&mut scale[..m]), |k, p| pivots[k] = p)
}

/// Solves with one factored block for the row-major `m×c` matrix `b`.
fn solve_block<T: RealField + Copy>(a: &[T], m: usize, pivots: &[usize], b: &mut [T], c: usize) {
    for (k, &p) in pivots.iter().enumerate() {
        if p > k {
            swap_rows(b, c, k, p);
        }
    }
    lu_substitute(a, m, b, c);
}

#[cfg(test)]
mod tests {
    extern crate alloc;

    use alloc::vec;
    use alloc::vec::Vec;

    use super::*;

    /// Factor and solve in one call (one right-hand side), checking the
    /// `rhs` length first so that a failed call leaves it untouched.
    fn solve_block_cyclic<T: RealField + Copy>(
        n: usize,
        m: usize,
        lower: &[T],
        diag: &mut [T],
        upper: &[T],
        rhs: &mut [T],
        factors: &mut [T],
    ) -> Result<(), LinalgError> {
        let mut pivots = vec![usize::MAX; block_cyclic_pivots_len(n, m)];
        if n >= 3 && rhs.len() != n * m {
            return Err(LinalgError::BadLength {
                which: "rhs",
                needed: n * m,
                got: rhs.len(),
            });
        }
        factor_block_cyclic(n, m, lower, diag, upper, factors, &mut pivots)?;
        let lu = BlockCyclicLu {
            n,
            m,
            lower,
            diag,
            upper,
            factors,
            pivots: &pivots,
        };
        lu.solve(rhs)
    }

    /// One factorisation serves several right-hand sides, each solved to
    /// rounding (the bordered Newton system needs three).
    #[test]
    fn one_factorisation_many_right_hand_sides() {
        let (n, m) = (9, 4);
        let sys = random_system(n, m, 0xfac7, true);
        let mut diag = sys.diag.clone();
        let mut factors = vec![f64::NAN; block_cyclic_factor_len(n, m)];
        let mut pivots = vec![0; block_cyclic_pivots_len(n, m)];
        factor_block_cyclic(
            n,
            m,
            &sys.lower,
            &mut diag,
            &sys.upper,
            &mut factors,
            &mut pivots,
        )
        .unwrap();
        let mut rng = Lcg(99);
        for _ in 0..3 {
            let x: Vec<f64> = (0..n * m).map(|_| rng.sym()).collect();
            let mut b = apply(n, m, &sys.lower, &sys.diag, &sys.upper, &x);
            let lu = BlockCyclicLu {
                n,
                m,
                lower: &sys.lower,
                diag: &diag,
                upper: &sys.upper,
                factors: &factors,
                pivots: &pivots,
            };
            lu.solve(&mut b).unwrap();
            assert!(max_rel_error(&b, &x) < 1e-12, "{}", max_rel_error(&b, &x));
        }
    }

    /// Deterministic 64-bit LCG (Knuth MMIX constants).
    struct Lcg(u64);

    impl Lcg {
        fn next_f64(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }

        /// Uniform in [-1, 1).
        fn sym(&mut self) -> f64 {
            2.0 * self.next_f64() - 1.0
        }
    }

    /// A test system in f64 with its exact solution and right-hand side.
    #[derive(Clone)]
    struct System {
        n: usize,
        m: usize,
        lower: Vec<f64>,
        diag: Vec<f64>,
        upper: Vec<f64>,
        x: Vec<f64>,
        b: Vec<f64>,
    }

    /// `A x` through the sparse cyclic block structure.
    fn apply(
        n: usize,
        m: usize,
        lower: &[f64],
        diag: &[f64],
        upper: &[f64],
        x: &[f64],
    ) -> Vec<f64> {
        let mut b = vec![0.0; n * m];
        for i in 0..n {
            let prev = (i + n - 1) % n;
            let next = (i + 1) % n;
            for r in 0..m {
                let mut acc =
                    lower[i * m + r] * x[prev * m + r] + upper[i * m + r] * x[next * m + r];
                for c in 0..m {
                    acc += diag[i * m * m + r * m + c] * x[i * m + c];
                }
                b[i * m + r] = acc;
            }
        }
        b
    }

    /// Random non-symmetric, block diagonally dominant system. If `shift`,
    /// the dominant entries of each `D_i` sit at column `(r+1) % m` and the
    /// diagonal is exactly zero, so the block LU must pivot.
    fn random_system(n: usize, m: usize, seed: u64, shift: bool) -> System {
        let mut rng = Lcg(seed);
        let lower: Vec<f64> = (0..n * m).map(|_| rng.sym()).collect();
        let upper: Vec<f64> = (0..n * m).map(|_| rng.sym()).collect();
        let mut diag = vec![0.0; n * m * m];
        for i in 0..n {
            for r in 0..m {
                for c in 0..m {
                    diag[i * m * m + r * m + c] = rng.sym();
                }
                let big = (m as f64 + 3.0) * (1.0 + rng.next_f64());
                let sign = if rng.next_f64() < 0.5 { -1.0 } else { 1.0 };
                let col = if shift { (r + 1) % m } else { r };
                diag[i * m * m + r * m + col] = sign * big;
                if shift && m > 1 {
                    diag[i * m * m + r * m + r] = 0.0;
                }
            }
        }
        let x: Vec<f64> = (0..n * m).map(|_| 10.0 * rng.sym()).collect();
        let b = apply(n, m, &lower, &diag, &upper, &x);
        System {
            n,
            m,
            lower,
            diag,
            upper,
            x,
            b,
        }
    }

    fn max_rel_error(got: &[f64], want: &[f64]) -> f64 {
        let scale = want.iter().fold(0.0f64, |a, &v| a.max(v.abs()));
        got.iter()
            .zip(want)
            .fold(0.0f64, |a, (&g, &w)| a.max((g - w).abs()))
            / scale
    }

    fn solve_f64(sys: &System) -> Result<Vec<f64>, LinalgError> {
        let (n, m) = (sys.n, sys.m);
        let mut diag = sys.diag.clone();
        let mut rhs = sys.b.clone();
        let mut scratch = vec![f64::NAN; block_cyclic_factor_len(n, m)];
        solve_block_cyclic(
            n,
            m,
            &sys.lower,
            &mut diag,
            &sys.upper,
            &mut rhs,
            &mut scratch,
        )?;
        Ok(rhs)
    }

    /// Block sizes below, at and above the register tile (4) and the
    /// panel / row blocks (4 and 8) of the blocked kernels, and ones that are
    /// not multiples of either.
    const SIZES: [(usize, usize); 10] = [
        (3, 1),
        (3, 4),
        (4, 2),
        (7, 5),
        (16, 8),
        (50, 3),
        (3, 13),
        (5, 24),
        (4, 37),
        (3, 50),
    ];

    #[test]
    fn random_systems_f64() {
        for (k, &(n, m)) in SIZES.iter().enumerate() {
            let sys = random_system(n, m, 0x1234 + k as u64, false);
            let x = solve_f64(&sys).unwrap();
            let err = max_rel_error(&x, &sys.x);
            assert!(err <= 1e-10, "n={n} m={m}: rel error {err:e}");
        }
    }

    #[test]
    fn zero_diagonal_needs_pivoting() {
        for (k, &(n, m)) in SIZES.iter().enumerate().filter(|(_, s)| s.1 > 1) {
            let sys = random_system(n, m, 0x9876 + k as u64, true);
            // Without row interchanges the very first pivot would be zero.
            assert_eq!(sys.diag[0], 0.0);
            let x = solve_f64(&sys).unwrap();
            let err = max_rel_error(&x, &sys.x);
            assert!(err <= 1e-10, "n={n} m={m}: rel error {err:e}");
        }
    }

    #[test]
    fn badly_scaled_rows() {
        // Scale every scalar row of the global system by 10^e, e in -6..=6.
        for (k, &(n, m)) in SIZES.iter().enumerate() {
            let mut sys = random_system(n, m, 0x5555 + k as u64, k % 2 == 1 && m > 1);
            let mut rng = Lcg(77 + k as u64);
            for row in 0..n * m {
                let e = (rng.next_f64() * 13.0).floor() - 6.0;
                let s = 10f64.powf(e);
                let (i, r) = (row / m, row % m);
                sys.lower[row] *= s;
                sys.upper[row] *= s;
                sys.b[row] *= s;
                for c in 0..m {
                    sys.diag[i * m * m + r * m + c] *= s;
                }
            }
            let x = solve_f64(&sys).unwrap();
            let err = max_rel_error(&x, &sys.x);
            assert!(err <= 1e-10, "n={n} m={m}: rel error {err:e}");
        }
    }

    #[test]
    fn power_of_two_row_scaling_is_bitwise_invariant() {
        // Scaling rows by powers of two is exact, and scaled partial pivoting
        // picks the same pivots, so the computed x must not change at all.
        for (k, &(n, m)) in SIZES.iter().enumerate() {
            let sys = random_system(n, m, 0xABC + k as u64, k % 2 == 0 && m > 1);
            let reference = solve_f64(&sys).unwrap();
            let mut scaled = sys.clone();
            let mut rng = Lcg(99 + k as u64);
            for row in 0..n * m {
                let e = (rng.next_f64() * 61.0) as i32 - 30;
                let s = if e >= 0 {
                    (1u64 << e) as f64
                } else {
                    1.0 / (1u64 << -e) as f64
                };
                let (i, r) = (row / m, row % m);
                scaled.lower[row] *= s;
                scaled.upper[row] *= s;
                scaled.b[row] *= s;
                for c in 0..m {
                    scaled.diag[i * m * m + r * m + c] *= s;
                }
            }
            let got = solve_f64(&scaled).unwrap();
            assert_eq!(got, reference, "n={n} m={m}");
        }
    }

    #[test]
    fn longer_scratch_is_accepted() {
        let sys = random_system(5, 3, 42, false);
        let mut diag = sys.diag.clone();
        let mut rhs = sys.b.clone();
        let mut scratch = vec![0.0; block_cyclic_factor_len(5, 3) + 17];
        solve_block_cyclic(
            5,
            3,
            &sys.lower,
            &mut diag,
            &sys.upper,
            &mut rhs,
            &mut scratch,
        )
        .unwrap();
        assert!(max_rel_error(&rhs, &sys.x) <= 1e-12);
    }

    #[test]
    fn random_system_f32() {
        for (k, &(n, m)) in [(3, 4), (7, 5), (16, 8)].iter().enumerate() {
            let sys = random_system(n, m, 0xF32 + k as u64, k == 1);
            let lower: Vec<f32> = sys.lower.iter().map(|&v| v as f32).collect();
            let upper: Vec<f32> = sys.upper.iter().map(|&v| v as f32).collect();
            let mut diag: Vec<f32> = sys.diag.iter().map(|&v| v as f32).collect();
            let mut rhs: Vec<f32> = sys.b.iter().map(|&v| v as f32).collect();
            let mut scratch = vec![0.0f32; block_cyclic_factor_len(n, m)];
            solve_block_cyclic(n, m, &lower, &mut diag, &upper, &mut rhs, &mut scratch).unwrap();
            let got: Vec<f64> = rhs.iter().map(|&v| f64::from(v)).collect();
            let err = max_rel_error(&got, &sys.x);
            assert!(err <= 1e-3, "f32 n={n} m={m}: rel error {err:e}");
        }
    }

    #[test]
    fn periodic_laplacian_m1() {
        // -x_{i-1} + 3 x_i - x_{i+1} = b_i, periodic. For n = 3 the matrix is
        // 4 I - J (J = all ones), whose inverse is (I + J) / 4, so b = e_0
        // gives x = (2, 1, 1) / 4.
        let n = 3;
        let lower = [-1.0f64; 3];
        let upper = [-1.0; 3];
        let mut diag = [3.0; 3];
        let mut rhs = [1.0, 0.0, 0.0];
        let mut scratch = [0.0; block_cyclic_factor_len(3, 1)];
        solve_block_cyclic(n, 1, &lower, &mut diag, &upper, &mut rhs, &mut scratch).unwrap();
        for (g, w) in rhs.iter().zip([0.5, 0.25, 0.25]) {
            assert!((g - w).abs() <= 1e-15, "{rhs:?}");
        }

        // n = 4, x = (1, 0, -1, 0) is an eigenvector (eigenvalue 3): b = 3 x.
        let lower = [-1.0f64; 4];
        let upper = [-1.0; 4];
        let mut diag = [3.0; 4];
        let mut rhs = [3.0, 0.0, -3.0, 0.0];
        let mut scratch = [0.0; block_cyclic_factor_len(4, 1)];
        solve_block_cyclic(4, 1, &lower, &mut diag, &upper, &mut rhs, &mut scratch).unwrap();
        for (g, w) in rhs.iter().zip([1.0, 0.0, -1.0, 0.0]) {
            assert!((g - w).abs() <= 1e-15, "{rhs:?}");
        }

        // Constant solution for a larger, non-symmetric periodic stencil:
        // -x_{i-1} + 4 x_i - 2 x_{i+1} = 1 for x_i = 1.
        let n = 9;
        let lower = [-1.0f64; 9];
        let upper = [-2.0; 9];
        let mut diag = [4.0; 9];
        let mut rhs = [1.0; 9];
        let mut scratch = [0.0; block_cyclic_factor_len(9, 1)];
        solve_block_cyclic(n, 1, &lower, &mut diag, &upper, &mut rhs, &mut scratch).unwrap();
        assert!(rhs.iter().all(|&v| (v - 1.0).abs() <= 1e-14), "{rhs:?}");
    }

    #[test]
    fn too_few_blocks() {
        let mut diag = [1.0; 2];
        let mut rhs = [1.0; 2];
        let mut scratch = [0.0; block_cyclic_factor_len(2, 1)];
        let err = solve_block_cyclic(
            2,
            1,
            &[0.0; 2],
            &mut diag,
            &[0.0; 2],
            &mut rhs,
            &mut scratch,
        );
        assert_eq!(err, Err(LinalgError::TooFewBlocks { n: 2 }));
        let err = solve_block_cyclic::<f64>(0, 1, &[], &mut [], &[], &mut [], &mut []);
        assert_eq!(err, Err(LinalgError::TooFewBlocks { n: 0 }));
    }

    #[test]
    fn bad_lengths() {
        let (n, m) = (4, 2);
        let lower = vec![0.1; n * m];
        let upper = vec![0.1; n * m];
        let mut diag = vec![1.0; n * m * m];
        let mut rhs = vec![1.0; n * m];
        let mut scratch = vec![0.0; block_cyclic_factor_len(n, m)];
        let bad = |which, needed, got| Err(LinalgError::BadLength { which, needed, got });

        let r = solve_block_cyclic(n, m, &lower, &mut diag[1..], &upper, &mut rhs, &mut scratch);
        assert_eq!(r, bad("diag", 16, 15));
        let r = solve_block_cyclic(n, m, &lower[1..], &mut diag, &upper, &mut rhs, &mut scratch);
        assert_eq!(r, bad("lower", 8, 7));
        let long = vec![0.1; n * m + 1];
        let r = solve_block_cyclic(n, m, &lower, &mut diag, &long, &mut rhs, &mut scratch);
        assert_eq!(r, bad("upper", 8, 9));
        let r = solve_block_cyclic(n, m, &lower, &mut diag, &upper, &mut rhs[..3], &mut scratch);
        assert_eq!(r, bad("rhs", 8, 3));
        let r = solve_block_cyclic(n, m, &lower, &mut diag, &upper, &mut rhs, &mut scratch[1..]);
        assert_eq!(r, bad("factors", 30, 29));
        let mut few = [0usize; 7];
        let r = factor_block_cyclic(n, m, &lower, &mut diag, &upper, &mut scratch, &mut few);
        assert_eq!(r, bad("pivots", 8, 7));
        // Nothing was touched by the failed calls.
        assert!(rhs.iter().all(|&v| v == 1.0));
        // Display does not panic and names the slice.
        let msg = alloc::format!(
            "{}",
            LinalgError::BadLength {
                which: "rhs",
                needed: 8,
                got: 3
            }
        );
        assert!(msg.contains("rhs"));
    }

    #[test]
    fn singular_blocks() {
        // Block 0 has two equal rows: step 1 of its LU finds only zeros.
        let (n, m) = (3, 2);
        let lower = vec![0.0; n * m];
        let upper = vec![0.0; n * m];
        let mut diag = vec![1.0, 2.0, 1.0, 2.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0];
        let mut rhs = vec![1.0; n * m];
        let mut scratch = vec![0.0; block_cyclic_factor_len(n, m)];
        let r = solve_block_cyclic(n, m, &lower, &mut diag, &upper, &mut rhs, &mut scratch);
        assert_eq!(r, Err(LinalgError::Singular { block: 0, row: 1 }));

        // A NaN pivot candidate in block 1 is reported, not propagated.
        let mut diag = vec![
            1.0,
            0.0,
            0.0,
            1.0,
            f64::NAN,
            0.0,
            0.0,
            1.0,
            1.0,
            0.0,
            0.0,
            1.0,
        ];
        let mut rhs = vec![1.0; n * m];
        let r = solve_block_cyclic(n, m, &lower, &mut diag, &upper, &mut rhs, &mut scratch);
        assert_eq!(r, Err(LinalgError::Singular { block: 1, row: 0 }));

        // Periodic -x_{i-1} + 2 x_i - x_{i+1} has the constant null vector:
        // every D~_i is fine but the final Schur complement is exactly zero.
        let lower = [-1.0f64; 3];
        let upper = [-1.0; 3];
        let mut diag = [2.0; 3];
        let mut rhs = [1.0; 3];
        let mut scratch = [0.0; block_cyclic_factor_len(3, 1)];
        let r = solve_block_cyclic(3, 1, &lower, &mut diag, &upper, &mut rhs, &mut scratch);
        assert_eq!(r, Err(LinalgError::Singular { block: 2, row: 0 }));
    }

    #[test]
    fn empty_blocks_are_trivial() {
        let r = solve_block_cyclic::<f64>(3, 0, &[], &mut [], &[], &mut [], &mut []);
        assert_eq!(r, Ok(()));
    }

    #[test]
    fn dense_lu_roundtrip() {
        let m = 6;
        let mut rng = Lcg(2024);
        let a: Vec<f64> = (0..m * m).map(|_| rng.sym()).collect();
        let x: Vec<f64> = (0..m * 2).map(|_| rng.sym()).collect();
        // B = A X for two right-hand sides (row-major m×2).
        let mut b = vec![0.0; m * 2];
        for r in 0..m {
            for c in 0..2 {
                b[r * 2 + c] = (0..m).map(|k| a[r * m + k] * x[k * 2 + c]).sum();
            }
        }
        let mut lu = a.clone();
        let mut piv = vec![0usize; m];
        lu_factor_in_place(&mut lu, m, &mut piv).unwrap();
        assert!(piv.iter().enumerate().all(|(k, &p)| p >= k && p < m));
        let mut b_multi = b.clone();
        lu_solve_multi_in_place(&lu, m, &piv, &mut b_multi, 2);
        assert!(max_rel_error(&b_multi, &x) <= 1e-12);
        let mut b0: Vec<f64> = (0..m).map(|r| b[r * 2]).collect();
        lu_solve_in_place(&lu, m, &piv, &mut b0);
        let x0: Vec<f64> = (0..m).map(|r| x[r * 2]).collect();
        assert!(max_rel_error(&b0, &x0) <= 1e-12);

        // Scaled variant: same solution, and pivots unaffected by row scaling.
        let mut lu_s = a.clone();
        let mut piv_s = vec![0usize; m];
        let mut scale = vec![0.0; m];
        lu_factor_scaled_in_place(&mut lu_s, m, &mut piv_s, &mut scale).unwrap();
        let mut b_s = b.clone();
        lu_solve_multi_in_place(&lu_s, m, &piv_s, &mut b_s, 2);
        assert!(max_rel_error(&b_s, &x) <= 1e-12);
        let mut a2 = a.clone();
        for (r, row) in a2.chunks_exact_mut(m).enumerate() {
            let f = [1e-8, 1e5, 1.0, 3e-3, 7e9, 0.25][r];
            row.iter_mut().for_each(|v| *v *= f);
        }
        let mut piv2 = vec![0usize; m];
        lu_factor_scaled_in_place(&mut a2, m, &mut piv2, &mut scale).unwrap();
        assert_eq!(piv2, piv_s);

        // Degenerate sizes are no-ops, not panics.
        lu_factor_scaled_in_place::<f64>(&mut [], 0, &mut [], &mut []).unwrap();
        lu_factor_in_place::<f64>(&mut [], 0, &mut []).unwrap();
        lu_solve_multi_in_place(&lu, m, &piv, &mut [], 0);
        lu_solve_in_place::<f64>(&[], 0, &[], &mut []);

        // Singular matrix: second column is twice the first.
        let mut s = vec![1.0, 2.0, 3.0, 6.0];
        let mut piv = vec![0usize; 2];
        assert_eq!(lu_factor_in_place(&mut s, 2, &mut piv), Err(1));
    }

    /// The full `nm×nm` matrix of a cyclic block system.
    fn dense_matrix(n: usize, m: usize, lower: &[f64], diag: &[f64], upper: &[f64]) -> Vec<f64> {
        let nm = n * m;
        let mut a = vec![0.0; nm * nm];
        for i in 0..n {
            let (prev, next) = ((i + n - 1) % n, (i + 1) % n);
            for r in 0..m {
                let row = i * m + r;
                a[row * nm + prev * m + r] += lower[row];
                a[row * nm + next * m + r] += upper[row];
                for c in 0..m {
                    a[row * nm + i * m + c] += diag[i * m * m + r * m + c];
                }
            }
        }
        a
    }

    /// Textbook Gaussian elimination with partial pivoting on a dense
    /// row-major `n×n` matrix (independent of the code under test).
    fn dense_reference_solve(mut a: Vec<f64>, mut b: Vec<f64>) -> Vec<f64> {
        let n = b.len();
        for k in 0..n {
            let p = (k..n)
                .max_by(|&x, &y| a[x * n + k].abs().total_cmp(&a[y * n + k].abs()))
                .unwrap();
            for c in 0..n {
                a.swap(k * n + c, p * n + c);
            }
            b.swap(k, p);
            for r in k + 1..n {
                let l = a[r * n + k] / a[k * n + k];
                for c in k..n {
                    a[r * n + c] -= l * a[k * n + c];
                }
                b[r] -= l * b[k];
            }
        }
        for r in (0..n).rev() {
            let s: f64 = (r + 1..n).map(|c| a[r * n + c] * b[c]).sum();
            b[r] = (b[r] - s) / a[r * n + r];
        }
        b
    }

    /// Factor once, solve with two right-hand sides, in f64 and in f32, and
    /// compare with the dense reference solve of the assembled matrix.
    #[test]
    fn matches_dense_reference() {
        let sizes = [
            (3, 1),
            (4, 1),
            (3, 3),
            (5, 9),
            (3, 16),
            (6, 17),
            (4, 33),
            (3, 41),
        ];
        for (k, &(n, m)) in sizes.iter().enumerate() {
            for shift in [false, true] {
                let sys = random_system(n, m, 0xDE45E + k as u64, shift && m > 1);
                let dense = dense_matrix(n, m, &sys.lower, &sys.diag, &sys.upper);
                let mut rng = Lcg(5 + k as u64);
                let b2: Vec<f64> = (0..n * m).map(|_| rng.sym()).collect();
                let want = [
                    dense_reference_solve(dense.clone(), sys.b.clone()),
                    dense_reference_solve(dense, b2.clone()),
                ];

                let mut diag = sys.diag.clone();
                let mut factors = vec![f64::NAN; block_cyclic_factor_len(n, m)];
                let mut pivots = vec![usize::MAX; block_cyclic_pivots_len(n, m)];
                factor_block_cyclic(
                    n,
                    m,
                    &sys.lower,
                    &mut diag,
                    &sys.upper,
                    &mut factors,
                    &mut pivots,
                )
                .unwrap();
                let lu = BlockCyclicLu {
                    n,
                    m,
                    lower: &sys.lower,
                    diag: &diag,
                    upper: &sys.upper,
                    factors: &factors,
                    pivots: &pivots,
                };
                for (b, want) in [&sys.b, &b2].into_iter().zip(&want) {
                    let mut x = b.clone();
                    lu.solve(&mut x).unwrap();
                    let err = max_rel_error(&x, want);
                    assert!(err <= 1e-12, "f64 n={n} m={m} shift={shift}: {err:e}");
                }

                let to32 = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
                let (lower, upper) = (to32(&sys.lower), to32(&sys.upper));
                let mut diag = to32(&sys.diag);
                let mut factors = vec![f32::NAN; block_cyclic_factor_len(n, m)];
                factor_block_cyclic(n, m, &lower, &mut diag, &upper, &mut factors, &mut pivots)
                    .unwrap();
                let lu = BlockCyclicLu {
                    n,
                    m,
                    lower: &lower,
                    diag: &diag,
                    upper: &upper,
                    factors: &factors,
                    pivots: &pivots,
                };
                for (b, want) in [&sys.b, &b2].into_iter().zip(&want) {
                    let mut x = to32(b);
                    lu.solve(&mut x).unwrap();
                    let x: Vec<f64> = x.iter().map(|&v| f64::from(v)).collect();
                    let err = max_rel_error(&x, want);
                    assert!(err <= 1e-4, "f32 n={n} m={m} shift={shift}: {err:e}");
                }
            }
        }
    }

    /// The dense LU (blocked for `m` above the panel width) against the
    /// reference, with and without scaled pivoting, several right-hand sides.
    #[test]
    fn dense_lu_matches_reference() {
        for (k, m) in [1usize, 2, 7, 8, 9, 13, 24, 37, 50].into_iter().enumerate() {
            let mut rng = Lcg(0x1u64 + k as u64);
            let mut a: Vec<f64> = (0..m * m).map(|_| rng.sym()).collect();
            // Row scales over many orders of magnitude.
            for (r, row) in a.chunks_exact_mut(m).enumerate() {
                let f = 10f64.powi((r % 7) as i32 - 3);
                row.iter_mut().for_each(|v| *v *= f);
            }
            let nrhs = 3;
            let x: Vec<f64> = (0..m * nrhs).map(|_| rng.sym()).collect();
            let mut b = vec![0.0; m * nrhs];
            for r in 0..m {
                for c in 0..nrhs {
                    b[r * nrhs + c] = (0..m).map(|j| a[r * m + j] * x[j * nrhs + c]).sum();
                }
            }
            for scaled in [false, true] {
                let mut lu = a.clone();
                let mut piv = vec![0usize; m];
                let mut scale = vec![0.0; m];
                if scaled {
                    lu_factor_scaled_in_place(&mut lu, m, &mut piv, &mut scale).unwrap();
                } else {
                    lu_factor_in_place(&mut lu, m, &mut piv).unwrap();
                }
                let mut multi = b.clone();
                lu_solve_multi_in_place(&lu, m, &piv, &mut multi, nrhs);
                for c in 0..nrhs {
                    let col = |v: &[f64]| (0..m).map(|r| v[r * nrhs + c]).collect::<Vec<_>>();
                    let want = dense_reference_solve(a.clone(), col(&b));
                    let err = max_rel_error(&col(&multi), &want);
                    assert!(err <= 1e-10, "m={m} scaled={scaled} rhs {c}: {err:e}");
                    let mut single = col(&b);
                    lu_solve_in_place(&lu, m, &piv, &mut single);
                    let err = max_rel_error(&single, &want);
                    assert!(err <= 1e-10, "m={m} scaled={scaled} single: {err:e}");
                }
            }
        }
    }
}
