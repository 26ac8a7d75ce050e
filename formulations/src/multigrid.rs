//! Aggregation multigrid on the structured grid: the preconditioner of GMRES
//! for the reduced Newton system ([`crate::linear`]), `O(N)` work per cycle.
//!
//! **Hierarchy.** Level `l + 1` aggregates the nodes of level `l` in 2 × 2
//! blocks, `(I, J) = (⌊i/2⌋, ⌊j/2⌋)` (an odd count leaves a last row or
//! column of singletons; θ stays periodic), until a level has at most
//! [`COARSEST_NODES`] nodes or fewer than 8 nodes around. The prolongation
//! `P` is piecewise constant on the *coupled* nodes (a row with at least one
//! off-diagonal coefficient); a row without any (a Dirichlet node of the
//! film, an isolated node) is solved exactly by the smoother and left out of
//! the coarse space. The coarse matrix is the Galerkin product
//! `A_{l+1} = Pᵀ A_l P`, which for a 5-point stencil and 2 × 2 aggregates
//! is again a 5-point stencil on the coarse grid:
//!
//! ```text
//! (A_{l+1})_{IJ} = Σ_{k ∈ I, m ∈ J} (A_l)_{km},
//! ```
//!
//! each fine coefficient going to the coarse centre when both nodes share an
//! aggregate and to the coarse neighbour in its direction otherwise. An
//! aggregate with no coupled node gets the identity row. The coarsest level
//! is factored by [`BlockCyclic`].
//!
//! **Smoother: line Gauss–Seidel along z.** A sweep visits the columns (one
//! circumferential index `i`, its `n_z` nodes) in increasing θ (forward) or
//! decreasing θ (backward) and solves each column's rows exactly for its own
//! unknowns, with the circumferential neighbours at their latest values:
//!
//! ```text
//! s_j x_{j−1} + c_j x_j + n_j x_{j+1} = t_j,   t_j = b_j − e_j x_{i+1,j} − w_j x_{i−1,j}.
//! ```
//!
//! The tridiagonal block of every column is factored once per hierarchy
//! (Thomas, from `j = 0`; every other column from the last row, "Alternating
//! lines" below): `d_j = c_j − s_j u_{j−1}`, `u_j = n_j / d_j`,
//! `l_j = s_j / d_j`; a sweep then takes `y_j = t_j / d_j − l_j y_{j−1}` up
//! and `x_j = y_j − u_j x_{j+1}` down (two rows per step: "Short chains"
//! below), about as many operations per node as a point sweep. Along θ
//! this is Gauss–Seidel in the flow direction, which solves the transport
//! rows of the cavitated zone (first-order upwind in θ, no axial coupling
//! among themselves) nearly exactly; along z it is exact,
//! which pays where the axial couplings dominate (a narrow shell, thin films
//! in contact): on the `hp-steel-12500` cycle (96 × 24, L/D = 0.44)
//! GMRES took 13 556 iterations instead of 17 434 with point Gauss–Seidel
//! (4155 Newton iterations instead of 4357), on the cold solves of
//! `ld1-eps06` 15, 17, 18, 24 instead of 14, 17, 23, 25 at 96×24 … 768×192.
//!
//! **Short chains.** Each line solve is one chain of dependent
//! operations per lane, `y_j` waiting for `y_{j−1}` (a multiplication and a
//! subtraction) and `x_j` for `x_{j+1}`, so with one right-hand side the
//! smoother runs at the latency of that chain, not at the machine's
//! throughput: a quarter of the rigid titanium cycle's time (`perf`,
//! software clock) against a seventh of its instructions. The recursions
//! therefore advance two rows per step,
//!
//! ```text
//! y_{j+1} = (a_{j+1} − l_{j+1} a_j) + (l_{j+1} l_j) y_{j−1},   a_j = t_j / d_j,
//! x_{j−1} = (y_{j−1} − u_{j−1} y_j) + (u_{j−1} u_j) x_{j+1},
//! ```
//!
//! with `y_j = a_j − l_j y_{j−1}` and `x_j = y_j − u_j x_{j+1}` computed
//! beside the chain: the same line solve, rounded differently, with a chain
//! half as long (the products `l_{j+1} l_j` and the brackets do not depend
//! on it). A row whose pivot vanished still cuts the chain (`l_j = 0`,
//! `a_j = 0`). Rigid titanium cycle (1° steps, `bigend run`, user time,
//! alternated): 1.31 → 1.18 s, the same 3190 Newton iterations, every
//! figure of the time series within 10⁻¹¹ relative (but the near-zero
//! `W_y` and side flow). Likewise the GCR steps' products (`dots`) keep
//! eight partial sums per lane, in the order of
//! [`bigend_kernel::krylov::dot_lanes`], instead of one chain of additions.
//!
//! **Alternating lines.** Even so, one column's solve waited for the whole
//! of its neighbour's: the elimination of column `i` starts on row 0 with
//! `x_{i−1,0}`, the last value the back substitution of column `i − 1`
//! produces. Every other column (`descending`, odd `i`) is therefore
//! factored and eliminated from its last row down (the same tridiagonal
//! solve, `s` and `n` swapped) and substituted from row 0 up; each column's
//! elimination then begins with the value its neighbour's substitution
//! produced first, so the two chains can run side by side in the
//! processor (nothing in the code interleaves them: the out-of-order
//! execution overlaps them as far as its window reaches). An odd column count
//! leaves one pair of like columns across `i = 0`. Cold 96 × 24 solve of
//! `ld1-eps06` (criterion medians, eight alternated runs): median of the
//! medians 1.37 → 1.29 ms, fastest 1.28 → 1.15 ms, for 1.5 % more
//! instructions (the descending rows' index arithmetic); rigid titanium
//! cycle (`bigend run`, user time, eight alternated runs) median
//! 1.26 → 1.18 s; the same Newton iterations on every fixture, GMRES within
//! 0.3 %, every figure of the summaries within 10⁻¹² relative but the
//! near-zero `W_y`.
//!
//! **Cycle (K-cycle, Notay & Vassilevski 2008).** On every level a forward
//! sweep from `x = 0`, the residual restricted by `Pᵀ` (column by column,
//! while the column is in cache), the coarse problem, the correction
//! prolonged by `P`, and a backward sweep, so that the cycle carries
//! transport both ways round the bearing, as the Couette flow of either sign
//! needs. The coarse problem of a level with more than [`KRYLOV_NODES`]
//! nodes (the coarsest excepted) is not solved by one cycle (a V-cycle) but
//! by two steps of GCR, each preconditioned by a cycle on the coarse level:
//! the Krylov steps repair the weak coarse correction of plain aggregation.
//! On a film-like diffusion problem GMRES then takes 10–12 iterations to
//! 10⁻⁸ on 48×12 … 384×96, against 10, 13, 15, 18 with a V-cycle (unit
//! test). The levels of at most [`KRYLOV_NODES`] nodes take one cycle each, down
//! to a direct solve of at most [`COARSEST_NODES`] nodes: a direct solve of
//! the 144 or 240 nodes of the third level of 96 × 24 or 96 × 40 (the
//! block-cyclic LU, `O(n_θ n_z³)`, factored at every Newton iteration) cost
//! more than the whole rest of the hierarchy's setup (callgrind: 9 % of a
//! cold solve at 96 × 24, 8.6 % of the ROSS point at 96 × 40), and two
//! more levels cost a few GMRES iterations at most (15 → 16 and 37 → 38 on
//! those solves). The coarse space holds only the
//! pressure rows ([`Stencil::elliptic`]): an aggregate that mixed pressure
//! rows (positive centre, diffusion) with the transport rows of the
//! cavitated zone (a primary `δr`, negative centre) summed them into nearly
//! singular coarse rows; restricting it halved GMRES iterations on the
//! 192×48 film (229 → 115).
//!
//! The cycle is not one fixed linear map (the GCR steps depend on their
//! input), so GMRES runs in its flexible form ([`bigend_kernel::krylov`]);
//! the hierarchy is refreshed in `O(N)` from the Jacobian of a Newton
//! iteration whose active set moved, and kept otherwise while GMRES
//! converges with it ([`Refresh::Preconditioner`]).
//!
//! **Refresh.** [`Factorization::factor`] recomputes only what depends on a
//! column (one `i`, its `n_z` rows) that differs from the matrix it
//! factored last: that column's line factors, the coarse columns that sum
//! it (`I = ⌊i/2⌋`) or read its coupled flags (those of `i ± 1`), and so on
//! down, and the coarsest factors if the coarsest level changed. Every
//! refreshed entry is computed as in a full setup (the same sums in the
//! same order), so the hierarchy is the same to the bit. At a prescribed
//! position the gap is fixed and a min step's Jacobian changes only where
//! nodes change sides: on the cold solve of `ld1-eps06` at 96 × 24 the
//! fine grid's second Newton iteration changes 3 of its 96 columns and the
//! third none (the same on the coarse grid of the nested start), which
//! saves 3 % of the solve's instructions (5 % at 192 × 48). Where the
//! journal moves (a prescribed load, an engine-cycle step) every column
//! but the groove's changes and the refresh is a full setup.
//!
//! **Work per cycle**: two sweeps and a residual on the fine level and
//! twice that on each coarser one, which a 2 × 2 coarsening keeps at about
//! twice the fine level's; no vector is cleared and only the right-hand
//! side is copied (into the fine level; the correction is formed in the
//! caller's vector, the GCR residual lives in the level's right-hand side,
//! each cycle's result is swapped into its search direction): about 200
//! instructions per fine node and cycle at 768 × 192 (callgrind; 294 before
//! these changes, of which 60 in copies and fills).
//!
//! **Residual of the first sweep.** The forward sweep from `x = 0` solves
//! column `i` exactly with its circumferential neighbours at the values they
//! had then; only a neighbour swept after it (counted as 0) changes its
//! rows afterwards. So the residual that is restricted needs no stencil
//! product: `r_i = −e_i x_{i+1}` for `i < n_θ − 1` (and `− w_0 x_{n_θ−1}`
//! more for `i = 0`), `r_{n_θ−1} = 0`, exactly but for rounding; a row
//! whose line pivot vanished (not relaxed) gets its full residual.
//!
//! **Several right-hand sides.** [`Factorization::solve_columns`] (the
//! border columns `X = M⁻¹ B` of a coupled Newton step: the journal
//! position's two, a compliance's modal ones) runs one cycle on up to
//! [`LANES`] columns at once, interleaved node by node (lane `l` of node `k`
//! at `k L + l`): every sweep, restriction, prolongation, stencil product
//! and GCR step does for each lane what the cycle of one vector does, in
//! the same order, so each column's result is that of
//! [`Factorization::solve`] to the bit (unit test). The line smoother's
//! chains along z are one dependent sequence per column, the coefficients
//! the same for every lane: with four lanes each step of the chain is one
//! vector operation for four right-hand sides. Instructions for one cycle
//! at 96 × 24 (callgrind): 390 k for one vector, 530 k for two, 660 k for
//! four (165 k each, of which the coarsest direct solve, lane by lane, is
//! 14 %).
//!
//! **Mixed precision.** The hierarchy is stored and cycled in
//! [`Real::Narrow`] (`f32`) whatever the solver's scalar `T`: the fine
//! level takes the Jacobian's coefficients rounded to nearest, a solve
//! rounds its right-hand side into the fine level and widens the
//! correction back. GMRES, its basis, its residuals and the operator it
//! applies stay in `T`, and GMRES is flexible, so the cycle is only the
//! preconditioner of each step: it cuts the residual it is given by a
//! factor (about 10 here), which single precision does as well as double,
//! and the rounding of the cycle (about 10⁻⁷ of that residual) puts no
//! floor under what GMRES reaches (unit test: 10⁻¹³ with an `f32`
//! hierarchy on an `f64` system). Half the bytes are half the memory
//! traffic of the smoother and the coarse levels, which on the grids whose
//! hierarchy no longer fits in the caches is what a cycle waits for
//! (768 × 192: 1.5 · 10⁵ nodes, 25 MB of level data in `f64`). On every
//! solve and cycle of the fixtures the Newton iterations are the same as
//! with an `f64` hierarchy, the GMRES iterations the same or (four cycles)
//! at most 0.13 % more, and the results agree to 5 · 10⁻¹² relative (`docs/performance.md`, "Mixed-precision multigrid"). A column
//! counts as changed for the refresh where its rounded coefficients do.
//!
//! The Jacobian is multiplied by the power of two `2⁻ᵉ` that brings its
//! largest magnitude to about 1 before it is rounded, and every right-hand
//! side by its own (each lane of [`Factorization::solve_columns`] by its
//! own); the correction is scaled back in `T`. Powers of two round nothing,
//! so within `f32`'s range this changes no bit of the result, and it keeps
//! a Jacobian or a residual of any magnitude from overflowing. What `f32`
//! cannot hold is a Jacobian whose entries span more than its range, about
//! 10³⁸ (a step of 10⁻¹³⁹ s, whose storage term outweighs the film's
//! conductances by 10¹³⁸): its small pivots round to zero, and the coarsest
//! level's factorisation reports the hierarchy singular
//! ([`bigend_kernel::linalg::LinalgError::Singular`]), an error of the
//! solve, where an `f64` hierarchy did not; no physical input comes near.
//!
//! Memory: `(8 + 8 LANES) N · 4/3` narrow scalars (eight coefficient and
//! factor arrays, eight vectors of [`LANES`] lanes), half as many `f64`
//! scalars of the caller's memory, and `(N + n_θ) · 4/3` flags for the
//! levels, plus the block-cyclic factors of the coarsest level (in narrow
//! scalars too).

use bigend_kernel::Real;
use bigend_kernel::error::KernelError;
use bigend_kernel::grid::Grid;
use bigend_kernel::krylov::sum_partials;
use bigend_kernel::memory::{MemReq, Memory};
use bigend_kernel::scalar::{cst, to_f64};
use heapless::Vec;

use crate::linear::{
    BlockCyclic, BlockCyclicFactors, Factorization, LinearSolver, Refresh, Stencil,
};

/// Right-hand sides solved together by [`Factorization::solve_columns`]
/// (module docs, "Several right-hand sides").
pub const LANES: usize = 4;

/// A level with at most this many nodes is solved directly.
pub const COARSEST_NODES: usize = 64;

/// A coarse level with more nodes than this is solved by the K-cycle's GCR
/// steps, a smaller one by one cycle (a V-cycle).
pub const KRYLOV_NODES: usize = 256;

/// Most levels (a grid of 2¹⁶ nodes around needs 14).
const MAX_LEVELS: usize = 16;

/// Aggregation multigrid K-cycle preconditioner (module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Multigrid;

/// Grid sizes `(n_θ, n_z)` of the levels, finest first.
fn level_sizes(n_theta: usize, n_z: usize) -> Vec<(usize, usize), MAX_LEVELS> {
    let mut sizes = Vec::new();
    let (mut nt, mut nz) = (n_theta, n_z);
    // The capacity bounds the depth; a full list only stops the coarsening.
    while sizes.push((nt, nz)).is_ok() {
        if nt * nz <= COARSEST_NODES || nt < 8 || nz < 2 {
            break;
        }
        nt = nt.div_ceil(2);
        nz = nz.div_ceil(2);
    }
    sizes
}

/// The stencil, vectors and coupled mask of one level.
#[derive(Debug)]
struct Level<'w, T> {
    n_theta: usize,
    n_z: usize,
    /// Centre, `z + 1`, `z − 1`, `θ + 1`, `θ − 1` coefficients.
    a: [&'w mut [T]; 5],
    /// Correction.
    x: &'w mut [T],
    /// Right-hand side.
    b: &'w mut [T],
    /// Residual.
    r: &'w mut [T],
    /// The K-cycle's solution on this level, its two search directions `z`
    /// and their images `A z` (its residual is kept in `b`).
    ksol: &'w mut [T],
    z: [&'w mut [T]; 2],
    v: [&'w mut [T]; 2],
    /// The line factors of each column ([`Level::line_factor`]): `1/d_k`,
    /// `l_k` and `u_k`.
    inv_pivot: &'w mut [T],
    lower: &'w mut [T],
    upper: &'w mut [T],
    /// 1 for a row with an off-diagonal coefficient (in the coarse space).
    coupled: &'w mut [u8],
    /// 1 for a column whose rows changed at the last [`Factorization::factor`]
    /// (module docs, "Refresh").
    changed: &'w mut [u8],
}

impl<'w, T: Real> Level<'w, T> {
    fn carve<'m: 'w>(
        n_theta: usize,
        n_z: usize,
        memory: &mut Memory<'m, T>,
    ) -> Result<Self, KernelError> {
        let n = n_theta * n_z;
        let lanes = n * LANES;
        Ok(Self {
            n_theta,
            n_z,
            a: [
                memory.take_reals(n)?,
                memory.take_reals(n)?,
                memory.take_reals(n)?,
                memory.take_reals(n)?,
                memory.take_reals(n)?,
            ],
            x: memory.take_reals(lanes)?,
            b: memory.take_reals(lanes)?,
            r: memory.take_reals(lanes)?,
            ksol: memory.take_reals(lanes)?,
            z: [memory.take_reals(lanes)?, memory.take_reals(lanes)?],
            v: [memory.take_reals(lanes)?, memory.take_reals(lanes)?],
            inv_pivot: memory.take_reals(n)?,
            lower: memory.take_reals(n)?,
            upper: memory.take_reals(n)?,
            coupled: memory.take_flags(n)?,
            changed: memory.take_flags(n_theta)?,
        })
    }

    fn stencil(&self) -> Stencil<'_, T> {
        stencil_of(self.n_theta, self.n_z, &self.a)
    }

    /// Takes column `i` of the fine matrix `a`, times `scale` and rounded
    /// to the level's scalar (module docs, "Mixed precision"), with its
    /// coupled rows (the elliptic rows with an off-diagonal coefficient),
    /// and returns whether any of it differs from what the level held.
    fn take_column<U: Real<Narrow = T>>(&mut self, a: &Stencil<'_, U>, scale: U, i: usize) -> bool {
        let range = i * self.n_z..(i + 1) * self.n_z;
        let source = [a.centre, a.z_next, a.z_prev, a.theta_next, a.theta_prev];
        let mut changed = false;
        for (dst, src) in self.a.iter_mut().zip(source) {
            let (dst, src) = (&mut dst[range.clone()], &src[range.clone()]);
            for (d, s) in dst.iter_mut().zip(src) {
                let s = (*s * scale).narrow();
                changed |= *d != s;
                *d = s;
            }
        }
        for k in range {
            let off = (1..5).any(|c| self.a[c][k] != T::zero());
            let coupled = u8::from(off && a.elliptic.get(k).is_none_or(|&e| e != 0));
            changed |= self.coupled[k] != coupled;
            self.coupled[k] = coupled;
        }
        changed
    }

    /// The LU factors of column `i`'s tridiagonal block (its axial
    /// couplings), by the Thomas algorithm from `j = 0` (module docs):
    /// `d_j = c_j − s_j u_{j−1}`, `l_j = s_j / d_j`, `u_j = n_j / d_j`; on a
    /// [`descending`] column from `j = n_z − 1`, the roles of `s` and `n`
    /// swapped (module docs, "Alternating lines"). A row
    /// with `d_j = 0` (a zero centre: no equation to relax) gets
    /// `1/d_j = l_j = u_j = 0`, so the smoother sets its unknown to 0 and
    /// the next row starts afresh.
    fn line_factor(&mut self, i: usize) {
        let nz = self.n_z;
        let [centre, z_next, z_prev, _, _] = &self.a;
        let down = descending(i);
        // The couplings to the row eliminated before and to the one after.
        let (before, after) = if down {
            (z_next, z_prev)
        } else {
            (z_prev, z_next)
        };
        let mut u = T::zero();
        for step in 0..nz {
            let k = i * nz + row_of(down, nz, step);
            let d = centre[k] - before[k] * u;
            let inv = if d == T::zero() {
                T::zero()
            } else {
                T::one() / d
            };
            u = after[k] * inv;
            (self.inv_pivot[k], self.lower[k], self.upper[k]) = (inv, before[k] * inv, u);
        }
    }

    /// One line Gauss–Seidel sweep on `A x = b` (module docs): the columns
    /// in increasing θ (`forward`) or decreasing θ, each solved exactly
    /// along z with its circumferential neighbours' latest values.
    /// `from_zero` takes `x = 0` on entry without reading it (the first
    /// sweep of a cycle): the neighbours not yet swept count as 0.
    ///
    /// A column's elimination forms each row's right-hand side as it goes
    /// and writes `y_j` to `r` (scratch here: the cycle reads a level's
    /// residual only between its two sweeps), then the back substitution.
    fn smooth<const L: usize>(&mut self, forward: bool, from_zero: bool) {
        let (nt, nz) = (self.n_theta, self.n_z);
        let [_, _, _, tn, tp] = &self.a;
        let (x, b, t) = (&mut *self.x, &*self.b, &mut *self.r);
        let (inv, low, up) = (&*self.inv_pivot, &*self.lower, &*self.upper);
        let span = nz * L;
        for step in 0..nt {
            let i = if forward { step } else { nt - 1 - step };
            let row = i * nz;
            let next = if i + 1 == nt { 0 } else { i + 1 };
            let prev = if i == 0 { nt - 1 } else { i - 1 };
            // Whether each circumferential neighbour holds a value yet.
            let (has_next, has_prev) = match (from_zero, forward) {
                (false, _) => (true, true),
                (true, true) => (i + 1 == nt, i > 0),
                (true, false) => (i + 1 < nt, i == 0),
            };
            let range = row..row + nz;
            let (tn, tp) = (&tn[range.clone()], &tp[range.clone()]);
            let (inv, low, up) = (&inv[range.clone()], &low[range.clone()], &up[range]);
            let lanes = |c: usize| c * span..(c + 1) * span;
            let b = b[lanes(i)].as_chunks::<L>().0;
            let t = t[lanes(i)].as_chunks_mut::<L>().0;
            {
                let xn = x[lanes(next)].as_chunks::<L>().0;
                let xp = x[lanes(prev)].as_chunks::<L>().0;
                let line = Line {
                    b,
                    xn,
                    xp,
                    tn,
                    tp,
                    inv,
                    low,
                };
                if descending(i) {
                    line.eliminate_with::<true>((has_next, has_prev), t);
                } else {
                    line.eliminate_with::<false>((has_next, has_prev), t);
                }
            }
            let x = x[lanes(i)].as_chunks_mut::<L>().0;
            if descending(i) {
                substitute::<T, L, true>(x, t, up);
            } else {
                substitute::<T, L, false>(x, t, up);
            }
        }
    }

    /// `v[step] = A z[step]` (`L` lanes).
    fn stencil_apply_z<const L: usize>(&mut self, step: usize) {
        let Self { a, z, v, .. } = self;
        stencil_of(self.n_theta, self.n_z, a).apply_lanes::<L>(z[step], v[step]);
    }
}

/// One column's line solve of [`Level::smooth`] in `L` lanes: its
/// right-hand side `b`, the circumferential neighbours' values `xn`, `xp`
/// and coefficients `tn`, `tp`, and its line factors.
struct Line<'a, T, const L: usize> {
    b: &'a [[T; L]],
    xn: &'a [[T; L]],
    xp: &'a [[T; L]],
    tn: &'a [T],
    tp: &'a [T],
    inv: &'a [T],
    low: &'a [T],
}

impl<T: Real, const L: usize> Line<'_, T, L> {
    /// [`Line::eliminate`] with the neighbours that hold a value (`next`,
    /// `prev`) chosen at run time.
    #[inline(always)]
    fn eliminate_with<const DESCENDING: bool>(&self, (next, prev): (bool, bool), y: &mut [[T; L]]) {
        match (next, prev) {
            (true, true) => self.eliminate::<true, true, DESCENDING>(y),
            (true, false) => self.eliminate::<true, false, DESCENDING>(y),
            (false, true) => self.eliminate::<false, true, DESCENDING>(y),
            (false, false) => self.eliminate::<false, false, DESCENDING>(y),
        }
    }

    /// The elimination: `y_j = t_j / d_j − l_j y_{j−1}` into `y`, with the
    /// right-hand side `t_j = b_j − e_j x_{i+1,j} − w_j x_{i−1,j}` formed as
    /// it is needed, without the neighbours that hold no value yet
    /// (`NEXT`, `PREV` false). Two rows per step (module docs, "Short
    /// chains"): `y_{j+1} = (a_{j+1} − l_{j+1} a_j) + l_{j+1} l_j y_{j−1}`
    /// with `a_j = t_j / d_j`, and `y_j` beside it.
    #[inline(always)]
    fn eliminate<const NEXT: bool, const PREV: bool, const DESCENDING: bool>(
        &self,
        y: &mut [[T; L]],
    ) {
        let n = y.len();
        let (b, xn, xp) = (&self.b[..n], &self.xn[..n], &self.xp[..n]);
        let (tn, tp, inv, low) = (&self.tn[..n], &self.tp[..n], &self.inv[..n], &self.low[..n]);
        // `a_j = t_j / d_j`, off the recursion's chain.
        let scaled = |j: usize| {
            let mut a = [T::zero(); L];
            for (l, a) in a.iter_mut().enumerate() {
                let mut t = b[j][l];
                if NEXT {
                    t -= tn[j] * xn[j][l];
                }
                if PREV {
                    t -= tp[j] * xp[j][l];
                }
                *a = t * inv[j];
            }
            a
        };
        let row = |step: usize| row_of(DESCENDING, n, step);
        let mut last = [T::zero(); L];
        let mut step = 0;
        while step + 1 < n {
            let (j0, j1) = (row(step), row(step + 1));
            let (a0, a1) = (scaled(j0), scaled(j1));
            let (l0, l1) = (low[j0], low[j1]);
            let l10 = l1 * l0;
            let mut first = [T::zero(); L];
            for l in 0..L {
                first[l] = a0[l] - l0 * last[l];
                last[l] = (a1[l] - l1 * a0[l]) + l10 * last[l];
            }
            (y[j0], y[j1]) = (first, last);
            step += 2;
        }
        if step < n {
            let j = row(step);
            let a0 = scaled(j);
            for l in 0..L {
                last[l] = a0[l] - low[j] * last[l];
            }
            y[j] = last;
        }
    }
}

/// The back substitution of a line solve ([`Level::smooth`]): `x_j = y_j −
/// u_j x_{j+1}` from the last row up, two rows per step (module docs, "Short
/// chains"): `x_{j−1} = (y_{j−1} − u_{j−1} y_j) + u_{j−1} u_j
/// x_{j+1}` with `x_j` beside it.
#[inline]
fn substitute<T: Real, const L: usize, const DESCENDING: bool>(
    x: &mut [[T; L]],
    y: &[[T; L]],
    up: &[T],
) {
    let n = x.len();
    let (y, up) = (&y[..n], &up[..n]);
    let row = |step: usize| row_of(DESCENDING, n, step);
    let mut after = [T::zero(); L];
    let mut step = n;
    while step >= 2 {
        let (j1, j0) = (row(step - 1), row(step - 2));
        let (u1, u0) = (up[j1], up[j0]);
        let u01 = u0 * u1;
        let mut second = [T::zero(); L];
        for l in 0..L {
            second[l] = y[j1][l] - u1 * after[l];
            after[l] = (y[j0][l] - u0 * y[j1][l]) + u01 * after[l];
        }
        (x[j1], x[j0]) = (second, after);
        step -= 2;
    }
    if step == 1 {
        let j = row(0);
        for l in 0..L {
            after[l] = y[j][l] - up[j] * after[l];
        }
        x[j] = after;
    }
}

/// Whether column `i`'s line solve eliminates from its last row down
/// (module docs, "Alternating lines"): every other column, so that the
/// elimination of a column starts on the row its neighbour's back
/// substitution finished first.
#[inline(always)]
pub(crate) fn descending(i: usize) -> bool {
    i % 2 == 1
}

/// The row of a line solve's `step`-th elimination step on a column of
/// `n` rows: `step` ascending, `n − 1 − step` descending.
#[inline(always)]
pub(crate) fn row_of(descending: bool, n: usize, step: usize) -> usize {
    if descending { n - 1 - step } else { step }
}

/// The stencil of a level's five coefficient arrays.
fn stencil_of<'a, T>(n_theta: usize, n_z: usize, a: &'a [&mut [T]; 5]) -> Stencil<'a, T> {
    Stencil {
        n_theta,
        n_z,
        centre: a[0],
        z_next: a[1],
        z_prev: a[2],
        theta_next: a[3],
        theta_prev: a[4],
        elliptic: &[],
    }
}

/// `coarse.b = Pᵀ (fine.b − A fine.x)` after the zero-start forward sweep
/// of a cycle ([`Level::smooth`] with `forward` and `from_zero`), column by
/// column, each column's residual (into `fine.r`) summed into its
/// aggregates while it is in cache. The aggregates come from the grid
/// indices (halved).
///
/// The residual is not formed from the stencil but from what the sweep
/// left unsatisfied (module docs, "Residual of the first sweep"): column
/// `i` was solved exactly with its circumferential neighbours at the values
/// they had then, so only the neighbours swept after it (and counted as 0)
/// leave a residual, `r_i = −e_i x_{i+1}` for `i < n_θ − 1` (and
/// `− w_0 x_{n_θ−1}` more for `i = 0`), `r_{n_θ−1} = 0`. A row whose
/// line pivot vanished (`1/d_j = 0`, not relaxed) gets its full residual.
fn restrict_residual<T: Real, const L: usize>(fine: &mut Level<'_, T>, coarse: &mut Level<'_, T>) {
    let (nt, nz, nzc) = (fine.n_theta, fine.n_z, coarse.n_z);
    let Level {
        a,
        x,
        b,
        r,
        inv_pivot,
        coupled,
        ..
    } = fine;
    let stencil = stencil_of(nt, nz, a);
    let column = |c: usize| c * nz..(c + 1) * nz;
    let lanes = |c: usize, nz: usize| c * nz * L..(c + 1) * nz * L;
    for i in 0..nt {
        let rc = r[lanes(i, nz)].as_chunks_mut::<L>().0;
        if i + 1 < nt {
            let e = &stencil.theta_next[column(i)];
            let xn = x[lanes(i + 1, nz)].as_chunks::<L>().0;
            for ((rc, e), xn) in rc.iter_mut().zip(e).zip(xn) {
                for l in 0..L {
                    rc[l] = -(*e * xn[l]);
                }
            }
        } else {
            rc.fill([T::zero(); L]);
        }
        if i == 0 && nt > 1 {
            let w = &stencil.theta_prev[column(i)];
            let xp = x[lanes(nt - 1, nz)].as_chunks::<L>().0;
            for ((rc, w), xp) in rc.iter_mut().zip(w).zip(xp) {
                for l in 0..L {
                    rc[l] -= *w * xp[l];
                }
            }
        }
        let pivots = &inv_pivot[column(i)];
        if pivots.contains(&T::zero()) {
            for j in (0..nz).filter(|&j| pivots[j] == T::zero()) {
                for (l, rc) in rc[j].iter_mut().enumerate() {
                    let k = (i * nz + j) * L + l;
                    *rc = b[k] - stencil.row_lane::<L>(i, j, x, l);
                }
            }
        }
        let aggregates = coarse.b[lanes(i / 2, nzc)].as_chunks_mut::<L>().0;
        if i % 2 == 0 {
            aggregates.fill([T::zero(); L]);
        }
        // Row pairs `(2 J, 2 J + 1)` into aggregate `J`, in row order; an
        // odd count leaves the last row alone.
        let (pairs, last) = rc.as_chunks::<2>();
        let (coupled_pairs, coupled_last) = coupled[column(i)].as_chunks::<2>();
        for ((aggregate, r), c) in aggregates.iter_mut().zip(pairs).zip(coupled_pairs) {
            for l in 0..L {
                aggregate[l] = add_coupled(add_coupled(aggregate[l], r[0][l], c[0]), r[1][l], c[1]);
            }
        }
        if let ([r], [c]) = (last, coupled_last) {
            for l in 0..L {
                aggregates[nz / 2][l] = add_coupled(aggregates[nz / 2][l], r[l], *c);
            }
        }
    }
}

/// `a + v` on a coupled row (`c ≠ 0`), `a` on another: a select rather than
/// a branch, so that the loops over a column's rows vectorise (the same
/// sums as skipping the uncoupled rows).
#[inline(always)]
fn add_coupled<T: Real>(a: T, v: T, c: u8) -> T {
    if c != 0 { a + v } else { a }
}

/// `fine.x += P coarse.x`.
fn prolong<T: Real, const L: usize>(coarse: &Level<'_, T>, fine: &mut Level<'_, T>) {
    let (nz, nzc) = (fine.n_z, coarse.n_z);
    for i in 0..fine.n_theta {
        let x = fine.x[i * nz * L..(i + 1) * nz * L].as_chunks_mut::<L>().0;
        let coupled = &fine.coupled[i * nz..(i + 1) * nz];
        let aggregates = coarse.x[(i / 2) * nzc * L..(i / 2 + 1) * nzc * L]
            .as_chunks::<L>()
            .0;
        let (pairs, last) = x.as_chunks_mut::<2>();
        let (coupled_pairs, coupled_last) = coupled.as_chunks::<2>();
        for ((x, c), aggregate) in pairs.iter_mut().zip(coupled_pairs).zip(aggregates) {
            for l in 0..L {
                x[0][l] = add_coupled(x[0][l], aggregate[l], c[0]);
                x[1][l] = add_coupled(x[1][l], aggregate[l], c[1]);
            }
        }
        if let ([x], [c]) = (last, coupled_last) {
            for l in 0..L {
                x[l] = add_coupled(x[l], aggregates[nz / 2][l], *c);
            }
        }
    }
}

/// Column `ic` of `coarse.a = Pᵀ fine.a P` (module docs), from the fine
/// columns `2 ic` and `2 ic + 1`. The aggregates come from the grid
/// indices (halved): a neighbour shares the node's aggregate when it is the
/// other node of the pair, `z + 1` from an even `j`, `z − 1` from an odd
/// `j`, `θ + 1` from an even `i < n_θ − 1`, `θ − 1` from an odd `i`; any
/// other neighbour lies in the coarse neighbour in its direction (a level
/// that is coarsened has at least 8 nodes around, so the two θ neighbours of
/// an aggregate are distinct). The sums run in the order of the fine
/// nodes, whichever columns are refreshed.
fn galerkin_column<T: Real>(fine: &Level<'_, T>, coarse: &mut Level<'_, T>, ic: usize) {
    let (nt, nz) = (fine.n_theta, fine.n_z);
    let nzc = coarse.n_z;
    let column = ic * nzc..(ic + 1) * nzc;
    for c in coarse.a.iter_mut() {
        c[column.clone()].fill(T::zero());
    }
    coarse.coupled[column.clone()].fill(0);
    let coupled = &*fine.coupled;
    let [centre, z_next, z_prev, theta_next, theta_prev] = &fine.a;
    for i in (2 * ic..2 * ic + 2).take_while(|&i| i < nt) {
        let (row, row_c) = (i * nz, ic * nzc);
        let (next, prev) = (((i + 1) % nt) * nz, ((i + nt - 1) % nt) * nz);
        // The coarse slot of the θ + 1 and θ − 1 coefficients of column i.
        let slot_next = if i % 2 == 0 && i + 1 < nt { 0 } else { 3 };
        let slot_prev = if i % 2 == 1 { 0 } else { 4 };
        for j in 0..nz {
            let k = row + j;
            if coupled[k] == 0 {
                continue;
            }
            let kc = row_c + j / 2;
            coarse.coupled[kc] = 1;
            coarse.a[0][kc] += centre[k];
            if j + 1 < nz && coupled[k + 1] != 0 {
                coarse.a[if j % 2 == 0 { 0 } else { 1 }][kc] += z_next[k];
            }
            if j > 0 && coupled[k - 1] != 0 {
                coarse.a[if j % 2 == 1 { 0 } else { 2 }][kc] += z_prev[k];
            }
            if coupled[next + j] != 0 {
                coarse.a[slot_next][kc] += theta_next[k];
            }
            if coupled[prev + j] != 0 {
                coarse.a[slot_prev][kc] += theta_prev[k];
            }
        }
    }
    for (centre, coupled) in coarse.a[0][column.clone()]
        .iter_mut()
        .zip(coarse.coupled[column].iter())
    {
        if *coupled == 0 {
            *centre = T::one();
        }
    }
}

/// Refreshes the columns of `coarse` that depend on a changed column of
/// `fine` (module docs, "Refresh"): coarse column `I` sums the fine columns
/// `2I` and `2I + 1`, which read the coupled flags of their θ neighbours.
/// Marks them changed and returns whether there was any.
fn galerkin<T: Real>(fine: &Level<'_, T>, coarse: &mut Level<'_, T>) -> bool {
    let nt = fine.n_theta;
    let changed = &*fine.changed;
    let mut any = false;
    for ic in 0..coarse.n_theta {
        let stale = (2 * ic..2 * ic + 2).take_while(|&i| i < nt).any(|i| {
            changed[i] != 0 || changed[(i + 1) % nt] != 0 || changed[(i + nt - 1) % nt] != 0
        });
        coarse.changed[ic] = u8::from(stale);
        if stale {
            galerkin_column(fine, coarse, ic);
            coarse.line_factor(ic);
            any = true;
        }
    }
    any
}

/// The hierarchy's memory in [`Real::Narrow`] scalars: eight coefficient
/// arrays and eight vectors of [`LANES`] lanes per level, its flags, and the
/// coarsest level's block-cyclic factors.
fn hierarchy_memory(n_theta: usize, n_z: usize) -> MemReq {
    let sizes = level_sizes(n_theta, n_z);
    let mut req = MemReq::default();
    for &(nt, nz) in &sizes {
        req = req
            .and(MemReq::reals((8 + 8 * LANES) * nt * nz))
            .and(MemReq::flags(nt * nz + nt));
    }
    let &(nt, nz) = sizes.last().unwrap_or(&(n_theta, n_z));
    req.and(BlockCyclic::memory_for(nt, nz))
}

/// Factor storage of [`Multigrid`]: the levels and the coarsest factors,
/// in [`Real::Narrow`] (module docs, "Mixed precision").
#[derive(Debug)]
pub struct MultigridFactors<'w, T: Real> {
    levels: Vec<Level<'w, T::Narrow>, MAX_LEVELS>,
    coarsest: BlockCyclicFactors<'w, T::Narrow>,
    /// The power of two the hierarchy's matrix is the Jacobian times
    /// (module docs, "Mixed precision").
    scale: T,
    /// Whether the levels and the coarsest factors hold a completed
    /// factorisation (of the matrix the fine level holds).
    valid: bool,
}

impl<T: Real> LinearSolver<T> for Multigrid {
    const NAME: &'static str = "multigrid";
    const REFRESH: Refresh = Refresh::Preconditioner;
    const KRYLOV_MAX: usize = 40;
    type Factors<'w>
        = MultigridFactors<'w, T>
    where
        T: 'w;

    fn memory(&self, grid: &Grid<T>) -> MemReq {
        let narrow = hierarchy_memory(grid.n_theta(), grid.n_z());
        MemReq {
            reals: narrow.reals.div_ceil(T::NARROW_PER_REAL),
            ..narrow
        }
    }

    fn factors<'w, 'm: 'w>(
        &'w self,
        grid: &Grid<T>,
        memory: &mut Memory<'m, T>,
    ) -> Result<MultigridFactors<'w, T>, KernelError> {
        memory.check(LinearSolver::<T>::memory(self, grid))?;
        let need = hierarchy_memory(grid.n_theta(), grid.n_z());
        let reals = memory.take_reals(need.reals.div_ceil(T::NARROW_PER_REAL))?;
        let mut narrow = Memory::new(
            T::narrow_slice(reals),
            memory.take_indices(need.indices)?,
            memory.take_flags(need.flags)?,
        );
        let sizes = level_sizes(grid.n_theta(), grid.n_z());
        let mut levels = Vec::new();
        for &(nt, nz) in &sizes {
            let level = Level::carve(nt, nz, &mut narrow)?;
            // `sizes` has the same capacity: this never fails.
            levels
                .push(level)
                .map_err(|_| KernelError::CapacityExceeded {
                    which: "multigrid levels",
                    capacity: MAX_LEVELS,
                })?;
        }
        let &(nt, nz) = sizes.last().unwrap_or(&(grid.n_theta(), grid.n_z()));
        let coarsest = BlockCyclic::factors_for(nt, nz, &mut narrow)?;
        Ok(MultigridFactors {
            levels,
            coarsest,
            scale: T::one(),
            valid: false,
        })
    }
}

impl<T: Real> Factorization<T> for MultigridFactors<'_, T> {
    /// Refreshes the hierarchy where `a` differs from the last factored
    /// matrix (module docs, "Refresh"), all of it the first time.
    fn factor(&mut self, a: &Stencil<'_, T>) -> Result<(), KernelError> {
        let fine = &mut self.levels[0];
        let scale = power_of_two_scale(
            [a.centre, a.z_next, a.z_prev, a.theta_next, a.theta_prev]
                .into_iter()
                .flatten(),
        );
        let valid = core::mem::replace(&mut self.valid, false) && scale == self.scale;
        self.scale = scale;
        let mut any = false;
        for i in 0..fine.n_theta {
            let changed = fine.take_column(a, scale, i) || !valid;
            fine.changed[i] = u8::from(changed);
            if changed {
                fine.line_factor(i);
                any = true;
            }
        }
        for l in 1..self.levels.len() {
            let (done, rest) = self.levels.split_at_mut(l);
            any = galerkin(&done[l - 1], &mut rest[0]);
        }
        if any {
            let last = self.levels.len() - 1;
            self.coarsest.factor(&self.levels[last].stencil())?;
        }
        self.valid = true;
        Ok(())
    }

    /// One cycle with the right-hand side scaled and rounded into the fine
    /// level and the correction widened and scaled back into `rhs` (module
    /// docs, "Mixed precision").
    fn solve(&mut self, rhs: &mut [T]) -> Result<(), KernelError> {
        let n = self.levels[0].n_theta * self.levels[0].n_z;
        crate::linear::check_rhs(rhs, n)?;
        let Some((fine, rest)) = self.levels.split_first_mut() else {
            return Ok(());
        };
        let scale = power_of_two_scale(rhs[..n].iter());
        for (b, v) in fine.b[..n].iter_mut().zip(&rhs[..n]) {
            *b = (*v * scale).narrow();
        }
        cycle::<T::Narrow, 1>(fine, rest, &mut self.coarsest)?;
        let back = self.scale / scale;
        for (v, x) in rhs[..n].iter_mut().zip(&fine.x[..n]) {
            *v = T::widen(*x) * back;
        }
        Ok(())
    }

    /// The columns in groups of up to [`LANES`], each group one cycle of
    /// interleaved vectors (module docs, "Several right-hand sides"): the
    /// result of [`Factorization::solve`] on each column, to the bit.
    fn solve_columns(&mut self, columns: &mut [T], n: usize) -> Result<(), KernelError> {
        let count = crate::linear::check_columns(columns, n)?;
        let nodes = self.levels[0].n_theta * self.levels[0].n_z;
        if count > 0 {
            crate::linear::check_rhs(&columns[..n], nodes)?;
        }
        for group in columns.chunks_mut(LANES * n) {
            match group.len() / n {
                1 => self.solve(group)?,
                2 => self.solve_lanes::<2>(group, n)?,
                3 => self.solve_lanes::<3>(group, n)?,
                _ => self.solve_lanes::<LANES>(group, n)?,
            }
        }
        Ok(())
    }
}

impl<T: Real> MultigridFactors<'_, T> {
    /// One cycle on the `L` columns of `columns` (column `l` at `l n`),
    /// interleaved into the fine level's vectors.
    fn solve_lanes<const L: usize>(
        &mut self,
        columns: &mut [T],
        n: usize,
    ) -> Result<(), KernelError> {
        let Some((fine, rest)) = self.levels.split_first_mut() else {
            return Ok(());
        };
        let nodes = fine.n_theta * fine.n_z;
        let scales: [T; L] =
            core::array::from_fn(|l| power_of_two_scale(columns[l * n..l * n + nodes].iter()));
        for (k, b) in fine.b[..nodes * L].chunks_exact_mut(L).enumerate() {
            for (l, b) in b.iter_mut().enumerate() {
                *b = (columns[l * n + k] * scales[l]).narrow();
            }
        }
        cycle::<T::Narrow, L>(fine, rest, &mut self.coarsest)?;
        let back = scales.map(|s| self.scale / s);
        for (k, x) in fine.x[..nodes * L].chunks_exact(L).enumerate() {
            for (l, x) in x.iter().enumerate() {
                columns[l * n + k] = T::widen(*x) * back[l];
            }
        }
        Ok(())
    }
}

/// The power of two `2⁻ᵉ` that brings the largest magnitude of `values`
/// to `[1, 2)` (about), so that their products with it round to
/// [`Real::Narrow`] without overflow and with the least underflow (module
/// docs, "Mixed precision"); 1 where that is not finite or all are zero.
/// A power of two, so the scaling itself rounds nothing.
fn power_of_two_scale<'v, T: Real>(values: impl Iterator<Item = &'v T>) -> T {
    let largest = values.fold(T::zero(), |m, v| m.max(v.abs()));
    if largest == T::zero() || !largest.is_finite() {
        return T::one();
    }
    let exponent = to_f64(largest.log2().floor());
    // |e| ≤ 1075 for any finite nonzero f64.
    let scale = cst::<T>(2.0).powi(-(exponent as i32));
    if scale.is_finite() && scale > T::zero() {
        scale
    } else {
        T::one()
    }
}

/// One cycle on `fine` (with the coarser levels `rest`) from `x = 0`
/// (module docs), on `L` interleaved vectors; `b` is left as it was.
fn cycle<T: Real, const L: usize>(
    fine: &mut Level<'_, T>,
    rest: &mut [Level<'_, T>],
    coarsest: &mut BlockCyclicFactors<'_, T>,
) -> Result<(), KernelError> {
    if rest.is_empty() {
        // The direct solve lane by lane, through the level's scratch `r`.
        let n = fine.n_theta * fine.n_z;
        for l in 0..L {
            let lane = &mut fine.r[..n];
            for (v, b) in lane.iter_mut().zip(fine.b.iter().skip(l).step_by(L)) {
                *v = *b;
            }
            coarsest.solve(lane)?;
            for (x, v) in fine.x.iter_mut().skip(l).step_by(L).zip(lane.iter()) {
                *x = *v;
            }
        }
        return Ok(());
    }
    fine.smooth::<L>(true, true);
    restrict_residual::<T, L>(fine, &mut rest[0]);
    if rest.len() > 1 && rest[0].n_theta * rest[0].n_z > KRYLOV_NODES {
        krylov_solve::<T, L>(rest, coarsest)?;
    } else if let Some((next, deeper)) = rest.split_first_mut() {
        cycle::<T, L>(next, deeper, coarsest)?;
    }
    prolong::<T, L>(&rest[0], fine);
    fine.smooth::<L>(false, false);
    Ok(())
}

/// `a · b` in each of `L` interleaved lanes, each lane with the partial
/// sums of [`bigend_kernel::krylov::dot_lanes`]: eight over the nodes
/// `k ≡ p (mod 8)`, added by [`sum_partials`], then the last `n mod 8`
/// nodes added to that sum in order. The in-order sum is one chain of
/// dependent additions, which the GCR steps of a K-cycle waited for
/// (module docs, "Short chains").
fn dots<T: Real, const L: usize>(a: &[T], b: &[T]) -> [T; L] {
    let (a, b) = (a.as_chunks::<L>().0, b.as_chunks::<L>().0);
    let (a8, a_rest) = a.as_chunks::<8>();
    let (b8, b_rest) = b.as_chunks::<8>();
    let mut part = [[T::zero(); L]; 8];
    for (a, b) in a8.iter().zip(b8) {
        for p in 0..8 {
            for l in 0..L {
                part[p][l] += a[p][l] * b[p][l];
            }
        }
    }
    let mut sum: [T; L] = core::array::from_fn(|l| sum_partials(part.map(|p| p[l])));
    for (a, b) in a_rest.iter().zip(b_rest) {
        for l in 0..L {
            sum[l] += a[l] * b[l];
        }
    }
    sum
}

/// `y += a x` in each of `L` interleaved lanes, with lane `l`'s factor `a[l]`.
fn axpys<T: Real, const L: usize>(y: &mut [T], a: [T; L], x: &[T]) {
    for (y, x) in y
        .as_chunks_mut::<L>()
        .0
        .iter_mut()
        .zip(x.as_chunks::<L>().0)
    {
        for l in 0..L {
            y[l] += a[l] * x[l];
        }
    }
}

/// The K-cycle's solve of `levels[0]` (`A x = b`, into `x`) on `L`
/// interleaved vectors: two steps of GCR in each lane, each preconditioned
/// by one [`cycle`] from that level. The GCR residual is kept in `b`
/// (overwritten); each cycle's result is swapped into its search direction,
/// not copied.
fn krylov_solve<T: Real, const L: usize>(
    levels: &mut [Level<'_, T>],
    coarsest: &mut BlockCyclicFactors<'_, T>,
) -> Result<(), KernelError> {
    let Some((level, rest)) = levels.split_first_mut() else {
        return Ok(());
    };
    let len = level.n_theta * level.n_z * L;
    let ratio = |num: T, den: T| {
        if den > T::zero() {
            num / den
        } else {
            T::zero()
        }
    };
    let mut rho = [[T::zero(); L]; 2];
    for step in 0..2 {
        cycle::<T, L>(level, rest, coarsest)?;
        core::mem::swap(&mut level.x, &mut level.z[step]);
        level.stencil_apply_z::<L>(step);
        if step == 1 {
            // Orthogonalise A z₂ against A z₁.
            let cross = dots::<T, L>(&level.v[1][..len], &level.v[0][..len]);
            let beta: [T; L] = core::array::from_fn(|l| -ratio(cross[l], rho[0][l]));
            let [z0, z1] = &mut level.z;
            axpys::<T, L>(&mut z1[..len], beta, &z0[..len]);
            let [v0, v1] = &mut level.v;
            axpys::<T, L>(&mut v1[..len], beta, &v0[..len]);
        }
        rho[step] = dots::<T, L>(&level.v[step][..len], &level.v[step][..len]);
        let along = dots::<T, L>(&level.v[step][..len], &level.b[..len]);
        let alpha: [T; L] = core::array::from_fn(|l| ratio(along[l], rho[step][l]));
        if step == 0 {
            let z = level.z[0][..len].as_chunks::<L>().0;
            for (s, z) in level.ksol[..len].as_chunks_mut::<L>().0.iter_mut().zip(z) {
                for l in 0..L {
                    s[l] = alpha[l] * z[l];
                }
            }
            // The residual the second step starts from.
            let minus: [T; L] = core::array::from_fn(|l| -alpha[l]);
            axpys::<T, L>(&mut level.b[..len], minus, &level.v[0][..len]);
        } else {
            axpys::<T, L>(&mut level.ksol[..len], alpha, &level.z[1][..len]);
        }
    }
    core::mem::swap(&mut level.x, &mut level.ksol);
    Ok(())
}

#[cfg(test)]
mod tests {
    extern crate alloc;

    use super::*;
    use crate::linear::tests::stencil;
    use alloc::vec;
    use alloc::vec::Vec;
    use bigend_kernel::grid::AxialBoundary;
    use bigend_kernel::krylov::{gmres, gmres_memory};

    /// Film-like diffusion: conductances `h³` of `h = 1 + ε cos θ` on faces,
    /// identity edge rows; the film is `width` radii wide (2 for L/D = 1).
    fn poisson(nt: usize, nz: usize, eps: f64, width: f64) -> [Vec<f64>; 5] {
        let dt = 2.0 * core::f64::consts::PI / nt as f64;
        let dz = width / (nz - 1) as f64;
        let h3 = |th: f64| (1.0 + eps * th.cos()).powi(3);
        let node = |k: usize| -> [f64; 5] {
            let (i, j) = (k / nz, k % nz);
            if j == 0 || j + 1 == nz {
                return [1.0, 0.0, 0.0, 0.0, 0.0];
            }
            let th = i as f64 * dt;
            let ct = [h3(th + 0.5 * dt) * dz / dt, h3(th - 0.5 * dt) * dz / dt];
            let cz = h3(th) * dt / dz;
            // No coupling to the fixed edge rows.
            let north = if j + 2 < nz { -cz } else { 0.0 };
            let south = if j > 1 { -cz } else { 0.0 };
            [ct[0] + ct[1] + 2.0 * cz, north, south, -ct[0], -ct[1]]
        };
        core::array::from_fn(|c| (0..nt * nz).map(|k| node(k)[c]).collect())
    }

    /// Runs `f` on the multigrid factors of `st`.
    fn with_factors<R>(
        st: &Stencil<'_, f64>,
        f: impl FnOnce(&mut MultigridFactors<'_, f64>) -> R,
    ) -> R {
        let grid = Grid::<f64>::new(st.n_theta, st.n_z, 2.0, AxialBoundary::Ambient).unwrap();
        let req = LinearSolver::<f64>::memory(&Multigrid, &grid);
        let mut reals = vec![0.0; req.reals];
        let mut idx = vec![0; req.indices];
        let mut flags = vec![0u8; req.flags];
        let mut mem = Memory::new(&mut reals, &mut idx, &mut flags);
        let mut mg = Multigrid.factors(&grid, &mut mem).unwrap();
        mg.factor(st).unwrap();
        f(&mut mg)
    }

    /// `‖b − A x‖ / ‖b‖`.
    fn relative_residual(st: &Stencil<'_, f64>, x: &[f64], b: &[f64]) -> f64 {
        let mut y = vec![0.0; b.len()];
        st.apply(x, &mut y);
        let res = y.iter().zip(b).map(|(u, v)| (u - v).powi(2)).sum::<f64>();
        (res / b.iter().map(|v| v * v).sum::<f64>()).sqrt()
    }

    /// GMRES iterations to `tolerance` on `st` with a fixed right-hand side
    /// (0 on the edge rows), preconditioned by one cycle; the true relative
    /// residual is checked against the tolerance.
    fn gmres_iterations(st: &Stencil<'_, f64>, tolerance: f64) -> u32 {
        let (n, nz) = (st.len(), st.n_z);
        let b: Vec<f64> = (0..n)
            .map(|k| match k % nz {
                0 => 0.0,
                j if j == nz - 1 => 0.0,
                _ => ((k * 7919) % 13) as f64 - 6.0,
            })
            .collect();
        let mut x = vec![0.0; n];
        let mut gr = vec![0.0; gmres_memory(n, 40).reals];
        let mut gm = Memory::new(&mut gr, &mut [], &mut []);
        let apply = |v: &[f64], y: &mut [f64]| {
            st.apply(v, y);
            Ok::<(), KernelError>(())
        };
        let report = with_factors(st, |mg| {
            gmres(&b, &mut x, tolerance, 40, &mut gm, apply, |v| mg.solve(v)).unwrap()
        });
        let (nt, nz) = (st.n_theta, st.n_z);
        assert!(report.converged, "{nt}x{nz}: {report:?}");
        let res = relative_residual(st, &x, &b);
        assert!(res <= 1.01 * tolerance, "{nt}x{nz}: {res:e}");
        report.iterations
    }

    /// On a film-like diffusion problem the K-cycle keeps GMRES at a fixed
    /// iteration count under refinement, to 10⁻⁸ on 48×12 … 384×96: 12, 11,
    /// 10, 10 at L/D = 1 (10, 11, 10, 10 with a direct solve of up to 256
    /// nodes, which 48 × 12 reaches on its second level; point Gauss–Seidel:
    /// 10 on every grid; a plain V-cycle with it 10, 13, 15, 18) and 8, 8, 9,
    /// 9 at L/D = 0.44, the engine bearing's shell, whose axial couplings are
    /// the stronger ones (point Gauss–Seidel: 9, 10, 10, 10).
    #[test]
    fn iterations_do_not_grow_under_refinement() {
        for (width, most) in [(2.0, 12), (0.88, 9)] {
            for (nt, nz) in [(48, 12), (96, 24), (192, 48), (384, 96)] {
                let a = poisson(nt, nz, 0.6, width);
                let iterations = gmres_iterations(&stencil(nt, nz, &a), 1e-8);
                assert!(iterations <= most, "width {width}, {nt}x{nz}: {iterations}");
            }
        }
    }

    /// The `f32` hierarchy of an `f64` system (module docs, "Mixed
    /// precision") puts no floor under flexible GMRES: it reaches 10⁻¹³,
    /// a millionth of `f32`'s rounding (`6 · 10⁻⁸`), on the film-like
    /// diffusion problem, with the true residual checked in `f64`; and the
    /// hierarchy's share of the caller's `f64` memory is half its count of
    /// `f32` scalars.
    #[test]
    fn an_f32_hierarchy_reaches_f64_precision() {
        let (nt, nz) = (96, 24);
        let a = poisson(nt, nz, 0.6, 2.0);
        gmres_iterations(&stencil(nt, nz, &a), 1e-13);
        let grid = Grid::<f64>::new(nt, nz, 2.0, AxialBoundary::Ambient).unwrap();
        let wide = LinearSolver::<f64>::memory(&Multigrid, &grid);
        let narrow = LinearSolver::<f32>::memory(
            &Multigrid,
            &Grid::<f32>::new(nt, nz, 2.0, AxialBoundary::Ambient).unwrap(),
        );
        assert_eq!(wide.reals, narrow.reals.div_ceil(2));
        assert_eq!((wide.indices, wide.flags), (narrow.indices, narrow.flags));
    }

    /// A refresh after a change in a few columns gives the hierarchy of a
    /// fresh setup to the bit: the same cycle, bit for bit, on a matrix
    /// reached through an earlier one as on a fresh factorisation of it.
    #[test]
    fn refresh_equals_a_fresh_setup() {
        let (nt, nz) = (48, 12);
        let first = poisson(nt, nz, 0.6, 2.0);
        let mut second = first.clone();
        // Column 17: other coefficients; column 30: a row decoupled (its
        // coupled flag changes, which reaches the neighbouring aggregates).
        for j in 1..nz - 1 {
            second[0][17 * nz + j] *= 1.5;
        }
        let k = 30 * nz + 5;
        second[0][k] = 1.0;
        for coefficients in &mut second[1..] {
            coefficients[k] = 0.0;
        }
        let b: Vec<f64> = (0..nt * nz).map(|k| (k as f64 * 0.61).sin()).collect();
        let fresh = with_factors(&stencil(nt, nz, &second), |mg| {
            let mut u = b.clone();
            mg.solve(&mut u).unwrap();
            u
        });
        let refreshed = with_factors(&stencil(nt, nz, &first), |mg| {
            let mut u = b.clone();
            mg.solve(&mut u).unwrap();
            assert_ne!(u, fresh);
            mg.factor(&stencil(nt, nz, &second)).unwrap();
            let changed = mg.levels[0].changed.iter().filter(|&&c| c != 0).count();
            assert_eq!(changed, 2);
            let mut u = b.clone();
            mg.solve(&mut u).unwrap();
            u
        });
        assert_eq!(refreshed, fresh);
    }

    /// Several columns solved together (groups of [`LANES`], 3 and 2, on a
    /// grid whose second level takes the K-cycle's GCR steps, with a row
    /// the smoother does not relax) give each column's own solve to the bit.
    #[test]
    fn columns_together_equal_columns_one_by_one() {
        let (nt, nz) = (96, 24);
        let mut a = poisson(nt, nz, 0.6, 2.0);
        let k = 40 * nz + 7;
        for coefficients in &mut a {
            coefficients[k] = 0.0;
        }
        let n = nt * nz;
        let st = stencil(nt, nz, &a);
        for count in [1, 2, 3, 4, 7] {
            let columns: Vec<f64> = (0..count * n)
                .map(|k| (k as f64 * 0.61).sin() + (k % 5) as f64)
                .collect();
            let (together, alone) = with_factors(&st, |mg| {
                let mut together = columns.clone();
                mg.solve_columns(&mut together, n).unwrap();
                let mut alone = columns.clone();
                for column in alone.chunks_exact_mut(n) {
                    mg.solve(column).unwrap();
                }
                (together, alone)
            });
            assert_eq!(together, alone, "{count} columns");
        }
        let mut short = vec![0.0; n + 1];
        let e = with_factors(&st, |mg| mg.solve_columns(&mut short, n).unwrap_err());
        assert!(matches!(e, KernelError::BufferTooSmall { .. }), "{e:?}");
    }

    /// Without circumferential coupling every column is one tridiagonal
    /// system, which the line smoother solves exactly: one cycle is the
    /// inverse, to the rounding of the `f32` hierarchy (module docs, "Mixed
    /// precision": `f32`'s `6 · 10⁻⁸` times these lines' small condition;
    /// an inexact line solve would leave a residual of order 1). Unequal
    /// couplings up and down the lines, an odd row count, and columns
    /// eliminated in both directions (module docs, "Alternating lines").
    #[test]
    fn columns_are_solved_exactly() {
        let (nt, nz) = (32, 9);
        let mut a = poisson(nt, nz, 0.6, 2.0);
        a[1].iter_mut().for_each(|v| *v *= 1.5);
        a[2].iter_mut().for_each(|v| *v *= 0.5);
        a[3].fill(0.0);
        a[4].fill(0.0);
        let st = stencil(nt, nz, &a);
        let x: Vec<f64> = (0..nt * nz).map(|k| (k as f64 * 0.37).cos()).collect();
        let mut b = vec![0.0; nt * nz];
        st.apply(&x, &mut b);
        let mut u = b.clone();
        with_factors(&st, |mg| mg.solve(&mut u).unwrap());
        assert!(relative_residual(&st, &u, &b) < 1e-6);
    }
}
