//! The residual's derivative in the gap, `∂R/∂H`, for the border columns of
//! a journal position ([`residual_gap_derivative`]) and as a 5-point
//! operator for changes of the gap that are not one node factor times a
//! column factor, such as modal amplitudes ([`fill_gap_operator`]).
//!
//! `∂R/∂H` is the 5-point operator of the residual's faces and storage
//! term (module docs of [`crate::film`]): a face between `k` and `m` with
//! face gap `H_f = (H_k + H_m)/2` carries the outflow
//! `C_f (P_k − P_m) + Q_f θ_up` from `k` (and its negative from `m`), whose
//! slopes are
//!
//! ```text
//! ∂/∂H_k = ½ C_f' (P_k − P_m) + ∂Q_f/∂H_k θ_up,    ∂/∂H_m = ½ C_f' (P_k − P_m) + ∂Q_f/∂H_m θ_up,
//! C_f' = (3 φ + φ' H_f) H_f² L_f/d_f,    ∂Q_f/∂H = ±6 Ω L_f (∂H_T/∂H, φ_s' H_f)   (centred: half to each node),
//! ```
//!
//! and the storage term `12 A_k a₀ θ_k H_T,k/Δτ` adds
//! `12 A_k a₀ θ_k H_T'(H_k)/Δτ`. Exact for every gap law of the residual.
//! Every entry is taken times the gap law's slope `∂H/∂H_rigid` of the
//! node it differentiates by (1 where the contact does not deform, 0 where
//! it holds the gap at its floor).
//!
//! **Evaluation.** The entries are formed a block of up to [`BLOCK_ROWS`]
//! axial rows of one grid column at a time ([`FaceBlock`], on the stack):
//! each face's slopes once, for both of its nodes, in loops over slices of
//! the two grid columns that hold no writes to the result (the edge rows
//! and the inner ones apart), then added to the rows of the result in one
//! pass without a dependence from row to row ([`add_rows`]), so that the
//! compiler can vectorise both.
//! Each row of the result receives its storage entry first and then the
//! faces' entries in a fixed order: the `θ − 1` face, the `z − 1` face, the
//! `θ + 1` face, the `z + 1` face (column 0: its `θ − 1` face last).

use core::ops::Range;

use super::{FaceLaw, FilmProblem, TimeTerm, content_gap_slope, neighbour_columns};
use crate::error::{KernelError, check_len};
use crate::flow_factors::FlowFactors;
use crate::grid::Grid;
use crate::scalar::{Real, cst};

/// Axial rows of one [`FaceBlock`].
const BLOCK_ROWS: usize = 32;

/// The face entries of `∂R/∂H` (times the slopes) of a block of axial rows
/// of one grid column `i`: per row `j`, the slopes of the outflow from
/// node `k = (i, j)` through its `θ + 1` face (to `(i + 1, j)`) and its
/// `z + 1` face (to `(i, j + 1)`; 0 on the last row), by the gap of `k`
/// (`[0]`) and of the neighbour (`[1]`).
struct FaceBlock<T> {
    circumferential: [[T; BLOCK_ROWS]; 2],
    axial: [[T; BLOCK_ROWS]; 2],
}

impl<T: Real> FaceBlock<T> {
    /// Adds the entries of the block along one change of the gap, which
    /// is `here` on the block's grid column and `there` on the next, to the
    /// result's rows of that column (`own`, by [`add_rows`]) and of the
    /// next (`ahead`).
    #[inline(always)]
    fn add_along(&self, (here, there): (T, T), rows: Range<usize>, own: &mut [T], ahead: &mut [T]) {
        let len = rows.len();
        let mut circumferential = [T::zero(); BLOCK_ROWS];
        let mut axial = [T::zero(); BLOCK_ROWS];
        let [c_k, c_m] = &self.circumferential;
        let [a_k, a_m] = &self.axial;
        for t in 0..len {
            circumferential[t] = c_k[t] * here + c_m[t] * there;
            axial[t] = a_k[t] * here + a_m[t] * here;
        }
        subtract(&mut ahead[rows.clone()], &circumferential[..len]);
        add_rows(own, rows, &circumferential, &axial, &axial);
    }
}

/// Adds the entries of a block of rows `rows` to their rows of one grid
/// column `own` (all of it): row `j` takes `− below[j − 1]` (its `z − 1`
/// face), `+ centre[j]`, `+ above[j]` (its `z + 1` face), in this order (the
/// module docs' order of the faces), in one pass without a dependence from
/// row to row (indices relative to the block). The first row's `z − 1`
/// entry came with the block below; the row above the block takes the last
/// row's; the column's last row has no `z + 1` face.
#[inline(always)]
fn add_rows<T: Real>(own: &mut [T], rows: Range<usize>, centre: &[T], above: &[T], below: &[T]) {
    let nz = own.len();
    let len = rows.len();
    let with_up = if rows.end == nz { len - 1 } else { len };
    let block = &mut own[rows.clone()];
    block[0] += centre[0];
    if with_up > 0 {
        block[0] += above[0];
    }
    for t in 1..with_up {
        block[t] = ((block[t] - below[t - 1]) + centre[t]) + above[t];
    }
    if with_up < len && len > 1 {
        block[len - 1] = (block[len - 1] - below[len - 2]) + centre[len - 1];
    }
    if rows.end < nz {
        own[rows.end] -= below[len - 1];
    }
}

/// `to += v`, element by element.
#[inline(always)]
fn add<T: Real>(to: &mut [T], v: &[T]) {
    for (t, v) in to.iter_mut().zip(v) {
        *t += *v;
    }
}

/// `to −= v`, element by element.
#[inline(always)]
fn subtract<T: Real>(to: &mut [T], v: &[T]) {
    for (t, v) in to.iter_mut().zip(v) {
        *t -= *v;
    }
}

/// The factors of a row's circumferential faces that depend on its axial
/// weight `w_j` alone ([`FaceLaw::row_factors`]).
#[derive(Clone, Copy)]
struct RowFactors<T> {
    /// `w_j`.
    weight: T,
    /// `L_f/d_f = Δζ w_j/Δθ`.
    ratio: T,
    /// `6 Ω Δζ w_j`, the Couette coefficient per unit of carried gap.
    scale: T,
}

/// The axial rows `0..nz` in blocks of at most [`BLOCK_ROWS`].
fn row_blocks(nz: usize) -> impl Iterator<Item = Range<usize>> {
    (0..nz)
        .step_by(BLOCK_ROWS)
        .map(move |j| j..(j + BLOCK_ROWS).min(nz))
}

/// Grid columns `a` and `b` (different) of the node-ordered `v`, mutably.
fn column_pair<T>(v: &mut [T], nz: usize, a: usize, b: usize) -> (&mut [T], &mut [T]) {
    if a < b {
        let (low, high) = v.split_at_mut(b * nz);
        (&mut low[a * nz..(a + 1) * nz], &mut high[..nz])
    } else {
        let (low, high) = v.split_at_mut(a * nz);
        (&mut high[..nz], &mut low[b * nz..(b + 1) * nz])
    }
}

impl<T: Real, const ROUGH: bool> FaceLaw<'_, '_, T, ROUGH> {
    /// `dC_f/dH_f = (3 φ + φ' H_f/σ̃) H_f² L_f/d_f` of a face with face gap
    /// `hf`, flow factor `factor` (`φ_x` or `φ_z`: value and derivative
    /// in `H/σ̃`) and geometric ratio `ratio = L_f/d_f`.
    #[inline(always)]
    fn conductance_slope(
        &self,
        hf: T,
        ratio: T,
        factor: impl Fn(&FlowFactors<T>, T) -> (T, T),
    ) -> T {
        let (phi, dphi) = self.flow().map_or((T::one(), T::zero()), |f| {
            let (phi, dphi) = factor(&f.factors, hf / f.sigma);
            (phi, dphi / f.sigma)
        });
        (cst::<T>(3.0) * phi + dphi * hf) * hf * hf * ratio
    }

    /// The factors of the circumferential faces of row `j` that depend on
    /// its axial weight `w_j` alone.
    #[inline(always)]
    fn row_factors(&self, j: usize) -> RowFactors<T> {
        let w = self.problem.grid.row_weight(j);
        RowFactors {
            weight: w,
            ratio: self.d_zeta * w / self.d_theta,
            scale: self.six_omega * self.d_zeta * w,
        }
    }

    /// The slopes of the outflow `C_f (P_k − P_m) + Q_f θ_up` from node `k`
    /// through its `θ + 1` face to `m` in `H_k` and `H_m`, from the factors
    /// of their row, their gaps, `P_k − P_m` and their void fractions.
    #[inline(always)]
    fn circumferential_slopes(
        &self,
        row: RowFactors<T>,
        (gap_k, gap_m): (T, T),
        dp: T,
        (r_k, r_m): (T, T),
    ) -> (T, T) {
        let half = cst::<T>(0.5);
        let hf = (gap_k + gap_m) * half;
        let dc = self.conductance_slope(hf, row.ratio, |f, h| (f.phi_x(h), f.dphi_x(h)));
        let poiseuille = dc * half * dp;
        let (w, scale) = (row.weight, row.scale);
        if scale == T::zero() {
            return (poiseuille, poiseuille);
        }
        let theta_up = if self.couette_of(T::one(), hf, (gap_k, gap_m), w) > T::zero() {
            T::one() - r_k
        } else {
            T::one() - r_m
        };
        let average_flow = self.flow();
        let content = |h| content_gap_slope(average_flow, h);
        let shear = average_flow.map_or(T::zero(), |f| f.factors.dphi_s(hf / f.sigma) * half);
        let (on_k, on_m) = match self.problem.settings.couette {
            super::CouetteScheme::Centred => {
                let both = content(hf) * half + shear;
                (both, both)
            }
            super::CouetteScheme::Upwind if scale > T::zero() => (content(gap_k) + shear, shear),
            super::CouetteScheme::Upwind => (shear, content(gap_m) + shear),
        };
        let carried = scale * theta_up;
        (poiseuille + carried * on_k, poiseuille + carried * on_m)
    }

    /// The storage entries of grid column `i`, `12 A_j a₀ θ_k H_T'(H_k)/Δτ
    /// · slope_k` per row `j`, handed to `set(j, value)` (0 when steady,
    /// without forming them).
    #[inline(always)]
    fn storage_entries(&self, i: usize, r: &[T], slope: &[T], mut set: impl FnMut(usize, T)) {
        let problem = self.problem;
        let grid = problem.grid;
        let nz = grid.n_z();
        let column = grid.index(i, 0)..grid.index(i, 0) + nz;
        let factor = match problem.time {
            TimeTerm::Steady => T::zero(),
            TimeTerm::Transient { dt, lead, .. } => cst::<T>(12.0) * lead / dt,
        };
        let (gap, r, slope) = (
            &problem.gap[column.clone()],
            &r[column.clone()],
            &slope[column],
        );
        for (j, ((g, r), s)) in gap.iter().zip(r).zip(slope).enumerate() {
            let value = if factor == T::zero() {
                T::zero()
            } else {
                let content = content_gap_slope(self.flow(), *g);
                factor * grid.area(j) * (T::one() - *r) * content * *s
            };
            set(j, value);
        }
    }

    /// Fills `block` with the face entries of rows `rows` of grid column `i`:
    /// the circumferential faces of the edge rows and of the inner ones
    /// apart (the factors of a run of inner rows are the same), then the
    /// axial faces, each a loop over slices of the two columns without
    /// writes but to the block.
    #[inline(always)]
    fn face_block(
        &self,
        i: usize,
        rows: Range<usize>,
        (p, r): (&[T], &[T]),
        slope: &[T],
        block: &mut FaceBlock<T>,
    ) {
        let problem = self.problem;
        let grid = problem.grid;
        let nz = grid.n_z();
        let half = cst::<T>(0.5);
        let columns = |v| {
            let [own, next, _] = neighbour_columns(grid, v, i);
            (own, next)
        };
        let ((gap_k, gap_m), (p_k, p_m)) = (columns(problem.gap), columns(p));
        let ((r_k, r_m), (s_k, s_m)) = (columns(r), columns(slope));
        let [to_k, to_m] = &mut block.circumferential;
        // Row 1 is inner, row 0 an edge: `Nz ≥ 3`.
        let (inner, edge) = (self.row_factors(1), self.row_factors(0));
        let first_inner = rows.start.max(1);
        let last_inner = rows.end.min(nz - 1).max(first_inner);
        let runs = [
            (rows.start..first_inner.min(rows.end), edge),
            (first_inner..last_inner, inner),
            (last_inner.max(rows.start)..rows.end, edge),
        ];
        for (run, factors) in runs {
            let t = run.start - rows.start..run.end - rows.start;
            let (to_k, to_m) = (&mut to_k[t.clone()], &mut to_m[t]);
            let (gap_k, gap_m) = (&gap_k[run.clone()], &gap_m[run.clone()]);
            let (p_k, p_m) = (&p_k[run.clone()], &p_m[run.clone()]);
            let (r_k, r_m) = (&r_k[run.clone()], &r_m[run.clone()]);
            let (s_k, s_m) = (&s_k[run.clone()], &s_m[run]);
            for t in 0..to_k.len().min(to_m.len()) {
                let (on_k, on_m) = self.circumferential_slopes(
                    factors,
                    (gap_k[t], gap_m[t]),
                    p_k[t] - p_m[t],
                    (r_k[t], r_m[t]),
                );
                to_k[t] = on_k * s_k[t];
                to_m[t] = on_m * s_m[t];
            }
        }
        // The axial faces to the row above, of every row of the block but
        // the column's last.
        let axial_ratio = self.d_theta / self.d_zeta;
        let below = rows.start..rows.end.min(nz - 1);
        let [up_k, up_m] = &mut block.axial;
        let t = 0..below.len();
        let (up_k, up_m) = (&mut up_k[t.clone()], &mut up_m[t]);
        let (gap_lo, gap_hi) = (
            &gap_k[below.clone()],
            &gap_k[below.start + 1..below.end + 1],
        );
        let (p_lo, p_hi) = (&p_k[below.clone()], &p_k[below.start + 1..below.end + 1]);
        let (s_lo, s_hi) = (&s_k[below.clone()], &s_k[below.start + 1..below.end + 1]);
        for t in 0..up_k.len().min(up_m.len()) {
            let hf = (gap_lo[t] + gap_hi[t]) * half;
            let dc = self.conductance_slope(hf, axial_ratio, |f, h| (f.phi_z(h), f.dphi_z(h)));
            let both = dc * half * (p_lo[t] - p_hi[t]);
            up_k[t] = both * s_lo[t];
            up_m[t] = both * s_hi[t];
        }
        if rows.end == nz {
            block.axial[0][rows.len() - 1] = T::zero();
            block.axial[1][rows.len() - 1] = T::zero();
        }
    }

    /// Hands the face entries of every grid column to `add(i, rows, block)`
    /// block by block, column by column.
    #[inline(always)]
    fn for_each_face_block(
        &self,
        (p, r): (&[T], &[T]),
        slope: &[T],
        mut add: impl FnMut(usize, Range<usize>, &FaceBlock<T>),
    ) {
        let grid = self.problem.grid;
        let mut block = FaceBlock {
            circumferential: [[T::zero(); BLOCK_ROWS]; 2],
            axial: [[T::zero(); BLOCK_ROWS]; 2],
        };
        for i in 0..grid.n_theta() {
            for rows in row_blocks(grid.n_z()) {
                self.face_block(i, rows.clone(), (p, r), slope, &mut block);
                add(i, rows, &block);
            }
        }
    }
}

/// The derivative of the residual along `N` changes of the gap, each a
/// node factor times a column factor, `dh_{c,k} = slope_k direction(i)_c`
/// (node `k` in grid column `i`; a journal move `x_c` has
/// `slope_k = ∂H/∂H_rigid` and `direction(i) = −(cos θ_i, sin θ_i)`):
/// `out[c n + k] = Σ_m (∂R_k/∂H_m) dh_{c,m}` at the free nodes, 0 at the
/// others (module docs): the border columns `∂R/∂x` of a journal position
/// without perturbed residual sweeps, each face's slopes computed once for
/// all `N` changes.
pub fn residual_gap_derivative<T: Real, const N: usize>(
    problem: &FilmProblem<'_, T>,
    (p, r): (&[T], &[T]),
    slope: &[T],
    direction: impl Fn(usize) -> [T; N],
    out: &mut [T],
) {
    let grid = problem.grid;
    let (n, nz) = (grid.len(), grid.n_z());
    let out = &mut out[..N * n];
    with_face_law!(problem, |faces| {
        for i in 0..grid.n_theta() {
            let d = direction(i);
            let start = grid.index(i, 0);
            faces.storage_entries(i, r, slope, |j, value| {
                for (c, d) in d.into_iter().enumerate() {
                    out[c * n + start + j] = value * d;
                }
            });
        }
        let mut column = usize::MAX;
        let (mut here, mut there) = ([T::zero(); N], [T::zero(); N]);
        faces.for_each_face_block((p, r), slope, |i, rows, block| {
            let next = grid.next(i);
            if column != i {
                (column, here, there) = (i, direction(i), direction(next));
            }
            for c in 0..N {
                let (own, ahead) = column_pair(&mut out[c * n..(c + 1) * n], nz, i, next);
                block.add_along((here[c], there[c]), rows.clone(), own, ahead);
            }
        });
    });
    for column in out.chunks_exact_mut(n) {
        zero_fixed_rows(problem, column);
    }
}

/// Sets the rows of the fixed nodes of `rows` (one value per node) to 0.
fn zero_fixed_rows<T: Real>(problem: &FilmProblem<'_, T>, rows: &mut [T]) {
    for (k, o) in rows.iter_mut().enumerate() {
        if !problem.is_free(k) {
            *o = T::zero();
        }
    }
}

/// Slots of a node in [`fill_gap_operator`]: itself, `θ + 1`, `θ − 1`,
/// `z + 1`, `z − 1`.
pub const GAP_SLOTS: usize = 5;

/// `∂R/∂H` times the gap law's `slope` as a 5-point operator, slot-major:
/// `entries[s n + k] = ∂R_k/∂H_m · slope_m` for the neighbour `m` of `k` in
/// slot `s` ([`GAP_SLOTS`]), 0 past an axial edge and on the rows of fixed
/// nodes (module docs). For changes of the gap that are not one node
/// factor times a column factor (modal amplitudes), applied to each change
/// in turn.
///
/// # Errors
/// [`KernelError::BufferTooSmall`] if `entries` is shorter than
/// `GAP_SLOTS · N`.
pub fn fill_gap_operator<T: Real>(
    problem: &FilmProblem<'_, T>,
    (p, r): (&[T], &[T]),
    slope: &[T],
    entries: &mut [T],
) -> Result<(), KernelError> {
    let grid = problem.grid;
    let (n, nz) = (grid.len(), grid.n_z());
    check_len("gap operator", entries, GAP_SLOTS * n)?;
    let entries = &mut entries[..GAP_SLOTS * n];
    entries.fill(T::zero());
    with_face_law!(problem, |faces| {
        for i in 0..grid.n_theta() {
            let start = grid.index(i, 0);
            faces.storage_entries(i, r, slope, |j, value| entries[start + j] += value);
        }
        let (own, rest) = entries.split_at_mut(n);
        let (forward, rest) = rest.split_at_mut(n);
        let (back, rest) = rest.split_at_mut(n);
        let (upward, downward) = rest.split_at_mut(n);
        faces.for_each_face_block((p, r), slope, |i, rows, block| {
            let next = grid.next(i);
            let [c_k, c_m] = &block.circumferential;
            let [a_k, a_m] = &block.axial;
            let (up, len) = (rows.start..rows.end.min(nz - 1), rows.len());
            let (own_i, own_next) = column_pair(own, nz, i, next);
            // Row k: its own entry and its `θ + 1`, `z + 1` neighbours'; row
            // m (the `θ + 1` neighbour): its own and its `θ − 1` neighbour's;
            // the row above k: its `z − 1` neighbour's.
            add_rows(own_i, rows.clone(), &c_k[..len], &a_k[..len], &a_m[..len]);
            subtract(&mut own_next[rows.clone()], &c_m[..len]);
            add(
                &mut forward[i * nz + rows.start..i * nz + rows.end],
                &c_m[..len],
            );
            subtract(
                &mut back[next * nz + rows.start..next * nz + rows.end],
                &c_k[..len],
            );
            add(
                &mut upward[i * nz + up.start..i * nz + up.end],
                &a_m[..up.len()],
            );
            subtract(
                &mut downward[i * nz + up.start + 1..i * nz + up.end + 1],
                &a_k[..up.len()],
            );
        });
    });
    for s in 0..GAP_SLOTS {
        zero_fixed_rows(problem, &mut entries[s * n..(s + 1) * n]);
    }
    Ok(())
}

/// `out = D dh` for an operator `D` of [`fill_gap_operator`]: the
/// residual's change along the gap change `dh` (per node, in the gap's
/// units), along contiguous slices of each grid column.
pub fn apply_gap_operator<T: Real>(grid: &Grid<T>, entries: &[T], dh: &[T], out: &mut [T]) {
    gap_product::<T, false>(grid, entries, dh, out);
}

/// `out += D dh`, as [`apply_gap_operator`] but added to `out`.
pub fn add_gap_operator<T: Real>(grid: &Grid<T>, entries: &[T], dh: &[T], out: &mut [T]) {
    gap_product::<T, true>(grid, entries, dh, out);
}

/// `out = D dh`, or `out += D dh` when `ADD`.
fn gap_product<T: Real, const ADD: bool>(grid: &Grid<T>, entries: &[T], dh: &[T], out: &mut [T]) {
    let nz = grid.n_z();
    let n = grid.len();
    let slot = |s: usize| &entries[s * n..(s + 1) * n];
    let (own, next, prev, up, down) = (slot(0), slot(1), slot(2), slot(3), slot(4));
    for i in 0..grid.n_theta() {
        let column = i * nz..(i + 1) * nz;
        let (at_next, at_prev) = (grid.next(i) * nz, grid.prev(i) * nz);
        let o = &mut out[column.clone()];
        let h = &dh[column.clone()];
        let h_next = &dh[at_next..at_next + nz];
        let h_prev = &dh[at_prev..at_prev + nz];
        let (d0, d1, d2) = (
            &own[column.clone()],
            &next[column.clone()],
            &prev[column.clone()],
        );
        for (((((o, h), a), b), d0), (d1, d2)) in o
            .iter_mut()
            .zip(h)
            .zip(h_next)
            .zip(h_prev)
            .zip(d0)
            .zip(d1.iter().zip(d2))
        {
            let product = *d0 * *h + *d1 * *a + *d2 * *b;
            *o = if ADD { *o + product } else { product };
        }
        // The axial neighbours, inside the column only.
        let (d3, d4) = (&up[column.clone()], &down[column]);
        for ((o, d), h) in o.iter_mut().zip(d3).zip(&h[1..]) {
            *o += *d * *h;
        }
        for ((o, d), h) in o[1..].iter_mut().zip(&d4[1..]).zip(h) {
            *o += *d * *h;
        }
    }
}
