//! Linear multigrid of the p-θ pressure correction: semi-coarsening in `θ`,
//! axial line Gauss–Seidel, Galerkin coarse operators (see the module docs of
//! [`super`]).
//!
//! A level has `n` columns (periodic in `θ`) of `Nz` nodes, numbered
//! axial-fastest like the fine grid. Its operator is a 9-point stencil per
//! node, [`STENCIL`] scalars, entry `(a, b)` (offset `a` in `θ`, `b` in `ζ`,
//! each in `−1..=1`) at [`entry`]`(a, b)`. A node whose centre entry is zero
//! is *inactive*: its row and column are zero and its unknown stays 0.
//!
//! The next coarser level keeps the even columns, `n_c = ⌈n/2⌉` (an odd `n`
//! puts two coarse columns side by side across `θ = 0`, which the Galerkin
//! product handles like any other pair), with linear interpolation in `θ`
//! and none in `ζ`: column `2I` takes coarse column `I`, an odd column `i`
//! the mean of its two even neighbours. The coarse operator is
//! `A_c = Pᵀ A P`, again a 9-point stencil; a level is coarsened while it has
//! at least [`MIN_COARSENED`] columns, so every coarse level has at least 4
//! and its three `θ` offsets are distinct columns.
//!
//! A V-cycle restricts the residual of its first sweep from `x = 0`, which
//! needs no product with the whole stencil: only the columns swept after a
//! column have moved since it was solved (`first_sweep_residual`; a third
//! of the multiplications of `f − A x`, 2 % of a cold solve's instructions
//! at 96 × 24, the same sweeps).
//!
//! Every other column's line (odd `i`) is factored and eliminated from its
//! last row down, as in the complementarity multigrid's smoother
//! ([`crate::multigrid`], "Alternating lines"): a column's elimination then
//! starts on the rows its neighbour's back substitution finished first, and
//! the two dependency chains can overlap. The same sweep counts on the
//! steady p-θ fixtures, their results within 4·10⁻¹⁶ relative but the
//! near-zero load components (and the peak pressure of `ld1-eps06`, which
//! moves between its two mirror nodes, equal to the rounding); the rigid
//! steel cycle 332 340 → 332 334 sweeps, its figures within 10⁻¹³; the
//! coarse real-time cycle (loose tolerance) 47 976 → 47 757, within 10⁻⁵.

use crate::multigrid::{descending, row_of};
use bigend_kernel::Real;
use bigend_kernel::scalar::cst;

/// Scalars of a 9-point stencil.
pub const STENCIL: usize = 9;

/// Scalars per node of a level record: the stencil, then the line factors.
pub const RECORD: usize = STENCIL + 2;

/// Record slot of the eliminated upper coefficient of the line factors.
const UPPER: usize = STENCIL;

/// Record slot of the inverse pivot of the line factors.
const INV_PIVOT: usize = STENCIL + 1;

/// A level with at least this many columns gets a coarser level.
pub const MIN_COARSENED: usize = 8;

/// Line Gauss–Seidel sweeps on the coarsest level (alternating directions).
const COARSEST_SWEEPS: usize = 6;

/// Offset of stencil entry `(a, b)` (`θ` and `ζ` offsets, each `−1`, `0` or `1`).
#[inline]
pub const fn entry(a: isize, b: isize) -> usize {
    ((a + 1) * 3 + (b + 1)).unsigned_abs()
}

/// Columns of the coarse level of a level with `n` columns.
#[inline]
pub const fn coarse_columns(n: usize) -> usize {
    n.div_ceil(2)
}

/// Total columns of all coarse levels below a fine level of `n_theta`
/// columns (the fine level itself not counted).
pub fn coarse_column_total(n_theta: usize) -> usize {
    let mut n = n_theta;
    let mut total = 0;
    while n >= MIN_COARSENED {
        n = coarse_columns(n);
        total += n;
    }
    total
}

/// The coarse columns that interpolate to column `i` of a level of `n`
/// columns, with their weights: one for an even column, two halves for an
/// odd one (the second may wrap round to coarse column 0).
#[inline]
fn parents<T: Real>(i: usize, n: usize) -> [(usize, T); 2] {
    if i.is_multiple_of(2) {
        [(i / 2, T::one()), (i / 2, T::zero())]
    } else {
        let half = cst::<T>(0.5);
        [((i - 1) / 2, half), (((i + 1) % n) / 2, half)]
    }
}

/// Offset `a ∈ {−1, 0, 1}` of coarse column `to` seen from coarse column
/// `from` on a ring of `n ≥ 3` columns.
#[inline]
fn ring_offset(from: usize, to: usize, n: usize) -> isize {
    match (to + n - from) % n {
        0 => 0,
        1 => 1,
        _ => -1,
    }
}

/// Column `i + a` on a ring of `n` columns.
#[inline]
fn shift(i: usize, a: isize, n: usize) -> usize {
    match a {
        1 if i + 1 == n => 0,
        1 => i + 1,
        -1 if i == 0 => n - 1,
        -1 => i - 1,
        _ => i,
    }
}

/// Writes the Galerkin operator `Pᵀ A P` of a level of `n` columns into
/// the records of `coarse` ([`RECORD`] scalars per coarse node) and factors
/// its lines ([`factor_lines`]); `fine(i, j)` is the 9-point stencil of fine
/// node `(i, j)`.
pub fn galerkin<T: Real>(
    n: usize,
    nz: usize,
    fine: impl Fn(usize, usize) -> [T; STENCIL],
    coarse: &mut [T],
) {
    let nc = coarse_columns(n);
    let coarse = &mut coarse[..RECORD * nc * nz];
    coarse.fill(T::zero());
    for i in 0..n {
        let from = parents::<T>(i, n);
        let n_from = if i.is_multiple_of(2) { 1 } else { 2 };
        // links[a][f][t]: stencil offset (in θ) and weight of the pair
        // (parent f of column i, parent t of column i + a − 1).
        let mut links = [[[(0usize, T::zero()); 2]; 2]; 3];
        for (row, a) in links.iter_mut().zip(-1..=1) {
            let to = parents::<T>(shift(i, a, n), n);
            for (link, &(ci, wi)) in row.iter_mut().zip(&from) {
                for (l, &(cj, wj)) in link.iter_mut().zip(&to) {
                    *l = (
                        entry(ring_offset(ci, cj, nc), -1),
                        if wi * wj == T::zero() {
                            T::zero()
                        } else {
                            wi * wj
                        },
                    );
                }
            }
        }
        for j in 0..nz {
            let s = fine(i, j);
            for (a, row) in links.iter().enumerate() {
                for b in 0..3 {
                    let v = s[3 * a + b];
                    if v == T::zero() {
                        continue;
                    }
                    for (f, link) in row.iter().enumerate().take(n_from) {
                        let base = RECORD * (from[f].0 * nz + j) + b;
                        for &(e, w) in link {
                            if w != T::zero() {
                                coarse[base + e] += w * v;
                            }
                        }
                    }
                }
            }
        }
    }
    factor_lines(nc, nz, coarse);
}

/// The stencil entries of a line row's couplings to the row eliminated
/// before it and to the one after: `(0, −1)` and `(0, 1)` from row 0 up,
/// swapped on a [`descending`] line.
#[inline(always)]
fn line_couplings(descending: bool) -> (usize, usize) {
    if descending {
        (entry(0, 1), entry(0, -1))
    } else {
        (entry(0, -1), entry(0, 1))
    }
}

/// Writes the Thomas factors of every axial line of a level of `n` columns
/// into its records: the eliminated coefficient `c_j` of the row solved
/// after it and the inverse pivot `1/(d_j − l_j c_{j−1})`, from row 0 up,
/// or on a [`descending`] column from the last row down (the couplings
/// `(0, ±1)` swapped, module docs); an inactive node gets the identity row.
fn factor_lines<T: Real>(n: usize, nz: usize, level: &mut [T]) {
    for i in 0..n {
        let down = descending(i);
        let (before, after) = line_couplings(down);
        let mut c_prev = T::zero();
        for step in 0..nz {
            let j = row_of(down, nz, step);
            let rec = &mut level[RECORD * (i * nz + j)..RECORD * (i * nz + j + 1)];
            let d = rec[entry(0, 0)];
            if d == T::zero() {
                rec[UPPER] = T::zero();
                rec[INV_PIVOT] = T::one();
                c_prev = T::zero();
            } else {
                let inv = T::one() / (d - rec[before] * c_prev);
                c_prev = rec[after] * inv;
                rec[UPPER] = c_prev;
                rec[INV_PIVOT] = inv;
            }
        }
    }
}

/// Solves one tridiagonal line `l_j x_{j−1} + d_j x_j + u_j x_{j+1} = f_j`,
/// `j = 0 … nz−1` (Thomas algorithm, no pivoting: the lines of an M-matrix
/// are diagonally dominant), `row(j) = (l_j, d_j, u_j, f_j)`; `c` is scratch
/// of `nz` scalars, the solution goes to `x`.
#[inline]
pub fn thomas<T: Real>(row: impl Fn(usize) -> (T, T, T, T), c: &mut [T], x: &mut [T]) {
    let nz = x.len();
    let mut c_prev = T::zero();
    let mut x_prev = T::zero();
    for j in 0..nz {
        let (l, d, u, f) = row(j);
        let inv = T::one() / (d - l * c_prev);
        c_prev = u * inv;
        x_prev = (f - l * x_prev) * inv;
        c[j] = c_prev;
        x[j] = x_prev;
    }
    for j in (0..nz.saturating_sub(1)).rev() {
        let next = x[j + 1];
        x[j] -= c[j] * next;
    }
}

/// Writes `out_j = f_j − Σ_{a = ±1, b} s_j(a, b) x(i + a, j + b)` for every
/// node `j` of column `i`: the right-hand side of the column's line equation
/// for the values `xn` of its neighbour column `i + 1` and `xp` of `i − 1`.
#[inline]
fn line_rhs<T: Real>(st: &[T], f: &[T], (xn, xp): (&[T], &[T]), out: &mut [T]) {
    let nz = out.len();
    let (xn, xp) = (&xn[..nz], &xp[..nz]);
    for (j, ((o, s), fj)) in out
        .iter_mut()
        .zip(st.chunks_exact(RECORD))
        .zip(f)
        .enumerate()
    {
        let mut acc = *fj - s[entry(1, 0)] * xn[j] - s[entry(-1, 0)] * xp[j];
        if j > 0 {
            acc -= s[entry(1, -1)] * xn[j - 1] + s[entry(-1, -1)] * xp[j - 1];
        }
        if j + 1 < nz {
            acc -= s[entry(1, 1)] * xn[j + 1] + s[entry(-1, 1)] * xp[j + 1];
        }
        *o = acc;
    }
}

/// One axial-line Gauss–Seidel sweep of `A x = f` on a level of `n` columns
/// (`forward`: increasing `θ`), with the line factors of the records;
/// `scratch` holds `2 nz` scalars. Inactive nodes keep `x = 0` (their
/// right-hand side is 0). `from_zero` (a forward sweep only) takes `x = 0`
/// on entry without reading it: the columns not swept yet are read as the
/// zero column in the second half of `scratch` (the same products as with
/// `x` cleared, without clearing it).
fn line_gauss_seidel<T: Real>(
    (n, nz): (usize, usize),
    st: &[T],
    f: &[T],
    x: &mut [T],
    scratch: &mut [T],
    (forward, from_zero): (bool, bool),
) {
    let (line, zero) = scratch[..2 * nz].split_at_mut(nz);
    if from_zero {
        zero.fill(T::zero());
    }
    for step in 0..n {
        let i = if forward { step } else { n - 1 - step };
        let base = i * nz;
        let (next, prev) = (shift(i, 1, n) * nz, shift(i, -1, n) * nz);
        // Whether each neighbour column holds its value (from_zero: swept already).
        let (has_next, has_prev) = (!from_zero || i + 1 == n, !from_zero || i > 0);
        let xn = if has_next {
            &x[next..next + nz]
        } else {
            &*zero
        };
        let xp = if has_prev {
            &x[prev..prev + nz]
        } else {
            &*zero
        };
        let records = &st[RECORD * base..RECORD * (base + nz)];
        line_rhs(records, &f[base..base + nz], (xn, xp), line);
        let col = &mut x[base..base + nz];
        if descending(i) {
            solve_line::<T, true>(col, line, records);
        } else {
            solve_line::<T, false>(col, line, records);
        }
    }
}

/// The line solve of one column of [`line_gauss_seidel`] with its factors
/// ([`factor_lines`]): `x_j = (rhs_j − l_j x_{j−1}) / d_j` in the order of
/// elimination (`DESCENDING`: from the last row down, [`descending`]), then
/// the back substitution `x_j −= c_j x_{j+1}` in the other order.
#[inline(always)]
fn solve_line<T: Real, const DESCENDING: bool>(col: &mut [T], line: &[T], records: &[T]) {
    let nz = col.len();
    let (line, records) = (&line[..nz], &records[..RECORD * nz]);
    let (before, _) = line_couplings(DESCENDING);
    let mut x_prev = T::zero();
    for step in 0..nz {
        let j = row_of(DESCENDING, nz, step);
        let s = &records[RECORD * j..RECORD * (j + 1)];
        x_prev = (line[j] - s[before] * x_prev) * s[INV_PIVOT];
        col[j] = x_prev;
    }
    for step in (0..nz - 1).rev() {
        let (j, after) = (
            row_of(DESCENDING, nz, step),
            row_of(DESCENDING, nz, step + 1),
        );
        col[j] -= records[RECORD * j + UPPER] * col[after];
    }
}

/// The residual `f − A x` of column `i` after the first line sweep from
/// `x = 0` ([`line_gauss_seidel`] forward), into `out`. The sweep solved
/// column `i` exactly with its neighbours at the values they had then, and
/// only those swept after it (counted as 0) have moved since: the next
/// column for `i < n − 1`, and for `i = 0` the last one too. So the residual
/// is `−Σ_b s(1, b) x(i + 1, j + b)` (`− Σ_b s(−1, b) x(n − 1, j + b)` more
/// for `i = 0`), and 0 on the last column, exactly but for rounding; an
/// inactive node (an identity line row, right-hand side 0) has none.
#[inline]
fn first_sweep_residual<T: Real>(
    (n, nz, i): (usize, usize, usize),
    st: &[T],
    x: &[T],
    out: &mut [T],
) {
    let out = &mut out[..nz];
    if i + 1 == n {
        // No column is swept after the last one (nor after the only one).
        out.fill(T::zero());
    }
    let base = i * nz;
    let records = st[RECORD * base..RECORD * (base + nz)].chunks_exact(RECORD);
    // `first`: `out` is not written yet and counts as 0 (`0 − acc`, as the
    // accumulation into a cleared `out` would compute).
    let mut late = |a: isize, column: usize, first: bool| {
        let xs = &x[column * nz..(column + 1) * nz];
        for (j, (o, s)) in out.iter_mut().zip(records.clone()).enumerate() {
            let mut acc = s[entry(a, 0)] * xs[j];
            if j > 0 {
                acc += s[entry(a, -1)] * xs[j - 1];
            }
            if j + 1 < nz {
                acc += s[entry(a, 1)] * xs[j + 1];
            }
            *o = if first { T::zero() } else { *o } - acc;
        }
    };
    if i + 1 < n {
        late(1, i + 1, true);
    }
    if i == 0 && n > 1 {
        late(-1, n - 1, false);
    }
}

/// Builds the operators of all levels coarser than the first coarse level,
/// whose records `st[..RECORD·n·nz]` (for `n` columns) are already written.
pub fn build_hierarchy<T: Real>(n: usize, nz: usize, st: &mut [T]) {
    if n < MIN_COARSENED {
        return;
    }
    let (level, rest) = st.split_at_mut(RECORD * n * nz);
    let level = &*level;
    galerkin(
        n,
        nz,
        |i, j| {
            let k = RECORD * (i * nz + j);
            let mut s = [T::zero(); STENCIL];
            s.copy_from_slice(&level[k..k + STENCIL]);
            s
        },
        rest,
    );
    build_hierarchy(coarse_columns(n), nz, rest);
}

/// Calls `add(i, j, v)` with the interpolation `v` of the coarse values
/// `coarse(I, j)` to every node `(i, j)` of a level of `n` columns.
#[inline]
pub fn prolong<T: Real>(n: usize, nz: usize, coarse: &[T], mut add: impl FnMut(usize, usize, T)) {
    for i in 0..n {
        let [(c0, w0), (c1, w1)] = parents::<T>(i, n);
        for j in 0..nz {
            add(i, j, w0 * coarse[c0 * nz + j] + w1 * coarse[c1 * nz + j]);
        }
    }
}

/// Writes into `coarse` (`⌈n/2⌉` columns) the restriction `Pᵀ v` of the
/// values `v` of a level of `n` columns, which `column(i, v_i)` writes
/// column by column into `scratch` (`nz` scalars).
#[inline]
pub fn restrict<T: Real>(
    (n, nz): (usize, usize),
    mut column: impl FnMut(usize, &mut [T]),
    coarse: &mut [T],
    scratch: &mut [T],
) {
    let nc = coarse_columns(n);
    let coarse = &mut coarse[..nc * nz];
    let values = &mut scratch[..nz];
    // A coarse column is not cleared first: its first contribution is
    // written as `0 + w v` (what adding it to a cleared column computes).
    // Column `i`'s first parent was reached before unless `i = 0` (an even
    // `i > 0` shares it with `i − 1`, an odd `i` with `i − 1` or `i − 2`);
    // the second parent of an odd `i` is new unless it wraps round to 0.
    let mut add = |c: usize, w: T, v: &[T], first: bool| {
        for (dst, v) in coarse[c * nz..(c + 1) * nz].iter_mut().zip(v) {
            *dst = if first { T::zero() } else { *dst } + w * *v;
        }
    };
    for i in 0..n {
        column(i, values);
        let [(c0, w0), (c1, w1)] = parents::<T>(i, n);
        add(c0, w0, values, i == 0);
        if w1 != T::zero() {
            add(c1, w1, values, i + 1 < n);
        }
    }
}

/// One V(1,1) cycle for `A x = f` from `x = 0` on a level of `n` columns and
/// all coarser ones: `st`, `x`, `f` hold this level first, then the coarser
/// levels (records of [`RECORD`] scalars per node); `scratch` holds `2 nz`
/// scalars. `x` is written without being read (no clearing). The coarsest level gets `COARSEST_SWEEPS` line sweeps.
pub fn v_cycle<T: Real>(
    (n, nz): (usize, usize),
    st: &[T],
    x: &mut [T],
    f: &mut [T],
    scratch: &mut [T],
) {
    let m = n * nz;
    let (st_l, st_c) = st.split_at(RECORD * m);
    let (x_l, x_c) = x.split_at_mut(m);
    let (f_l, f_c) = f.split_at_mut(m);
    if n < MIN_COARSENED {
        for sweep in 0..COARSEST_SWEEPS {
            let forward = sweep % 2 == 0;
            line_gauss_seidel((n, nz), st_l, f_l, x_l, scratch, (forward, sweep == 0));
        }
        return;
    }
    line_gauss_seidel((n, nz), st_l, f_l, x_l, scratch, (true, true));
    let x_l_ro = &*x_l;
    restrict(
        (n, nz),
        |i, res| first_sweep_residual((n, nz, i), st_l, x_l_ro, res),
        f_c,
        scratch,
    );
    let nc = coarse_columns(n);
    v_cycle((nc, nz), st_c, x_c, f_c, scratch);
    let x_c = &*x_c;
    prolong(n, nz, x_c, |i, j, v| {
        let k = i * nz + j;
        if st_l[RECORD * k + entry(0, 0)] != T::zero() {
            x_l[k] += v;
        }
    });
    line_gauss_seidel((n, nz), st_l, f_l, x_l, scratch, (false, false));
}

#[cfg(test)]
mod tests {
    extern crate alloc;
    use super::*;
    use alloc::vec;
    use alloc::vec::Vec;

    /// Writes the records of a level of `n` columns from the stencils
    /// `stencil(i, j)`, with its line factors.
    fn set_level<T: Real>(
        n: usize,
        nz: usize,
        stencil: impl Fn(usize, usize) -> [T; STENCIL],
        level: &mut [T],
    ) {
        for i in 0..n {
            for j in 0..nz {
                let k = RECORD * (i * nz + j);
                level[k..k + STENCIL].copy_from_slice(&stencil(i, j));
            }
        }
        factor_lines(n, nz, level);
    }

    /// The 5-point Laplacian (unit conductances) on `n × nz` with Dirichlet
    /// rows 0 and nz−1 (inactive).
    fn laplacian(n: usize, nz: usize) -> impl Fn(usize, usize) -> [f64; STENCIL] {
        move |_i, j| {
            let mut s = [0.0; STENCIL];
            if j == 0 || j + 1 == nz {
                return s;
            }
            s[entry(0, 0)] = 4.0;
            s[entry(1, 0)] = -1.0;
            s[entry(-1, 0)] = -1.0;
            if j > 1 {
                s[entry(0, -1)] = -1.0;
            }
            if j + 2 < nz {
                s[entry(0, 1)] = -1.0;
            }
            let _ = n;
            s
        }
    }

    #[test]
    fn galerkin_keeps_zero_row_sums() {
        // Linear interpolation prolongs constants to constants, so a row of
        // Pᵀ A P sums to (Pᵀ A 1)_I: zero where the rows of A sum to zero
        // (row 2 of nz = 5, both axial neighbours active).
        for n in [8usize, 9, 13] {
            let nz = 5;
            let nc = coarse_columns(n);
            let mut c = vec![0.0; RECORD * nc * nz];
            galerkin(n, nz, laplacian(n, nz), &mut c);
            for ci in 0..nc {
                let s = &c[RECORD * (ci * nz + 2)..RECORD * (ci * nz + 2) + STENCIL];
                let total: f64 = s.iter().sum();
                assert!(total.abs() < 1e-12, "n {n}: coarse row sum {total}");
            }
        }
    }

    /// Without circumferential coupling every column is one tridiagonal
    /// line, which one line Gauss–Seidel sweep solves exactly: in both
    /// orders of elimination (every other column descends), with unequal
    /// couplings up and down the line and an inactive row in the middle.
    #[test]
    fn a_line_sweep_solves_uncoupled_columns_exactly() {
        let (n, nz) = (6usize, 9usize);
        let stencil = |i: usize, j: usize| {
            let mut s = [0.0; STENCIL];
            if j == 4 {
                return s;
            }
            s[entry(0, 0)] = 3.0 + 0.1 * i as f64;
            if j > 0 && j != 5 {
                s[entry(0, -1)] = -0.5;
            }
            if j + 1 < nz && j != 3 {
                s[entry(0, 1)] = -1.5;
            }
            s
        };
        let mut st = vec![0.0; RECORD * n * nz];
        set_level(n, nz, stencil, &mut st);
        let exact: Vec<f64> = (0..n * nz)
            .map(|k| {
                if k % nz == 4 {
                    0.0
                } else {
                    (k as f64 * 0.37).cos()
                }
            })
            .collect();
        let mut f = vec![0.0; n * nz];
        for i in 0..n {
            for j in 0..nz {
                let k = i * nz + j;
                let s = &st[RECORD * k..RECORD * k + STENCIL];
                let below = if j > 0 { exact[k - 1] } else { 0.0 };
                let above = if j + 1 < nz { exact[k + 1] } else { 0.0 };
                f[k] = s[entry(0, 0)] * exact[k] + s[entry(0, -1)] * below + s[entry(0, 1)] * above;
            }
        }
        let mut x = vec![0.0; n * nz];
        let mut scratch = vec![0.0; 2 * nz];
        line_gauss_seidel((n, nz), &st, &f, &mut x, &mut scratch, (true, true));
        for (k, (x, e)) in x.iter().zip(&exact).enumerate() {
            assert!((x - e).abs() < 1e-14, "node {k}: {x} against {e}");
        }
    }

    #[test]
    fn v_cycles_converge_fast_on_a_periodic_laplacian() {
        let (n, nz) = (64usize, 17usize);
        let total = n + coarse_column_total(n);
        let mut st = vec![0.0; RECORD * total * nz];
        set_level(n, nz, laplacian(n, nz), &mut st);
        build_hierarchy(n, nz, &mut st);
        let mut f = vec![0.0; total * nz];
        for i in 0..n {
            for j in 1..nz - 1 {
                f[i * nz + j] = ((i * 7 + j * 3) % 5) as f64 - 2.0;
            }
        }
        let rhs: Vec<f64> = f[..n * nz].to_vec();
        let mut u = vec![0.0; n * nz];
        let mut x = vec![0.0; total * nz];
        let mut scratch = vec![0.0; 2 * nz];
        let residual = |u: &[f64]| {
            let mut worst = 0.0f64;
            let mut r = vec![0.0; n * nz];
            for i in 0..n {
                for j in 0..nz {
                    let k = RECORD * (i * nz + j);
                    let mut v = rhs[i * nz + j];
                    for a in -1..=1 {
                        for b in -1..=1isize {
                            if let Some(jb) = j.checked_add_signed(b).filter(|&jb| jb < nz) {
                                v -= st[k + entry(a, b)] * u[shift(i, a, n) * nz + jb];
                            }
                        }
                    }
                    r[i * nz + j] = v;
                    worst = worst.max(v.abs());
                }
            }
            (worst, r)
        };
        let (r0, _) = residual(&u);
        for _ in 0..8 {
            let (_, r) = residual(&u);
            f[..n * nz].copy_from_slice(&r);
            v_cycle((n, nz), &st, &mut x, &mut f, &mut scratch);
            for k in 0..n * nz {
                u[k] += x[k];
            }
        }
        let (r8, _) = residual(&u);
        assert!(r8 < 1e-6 * r0, "8 V-cycles: {r0:e} -> {r8:e}");
    }
}
