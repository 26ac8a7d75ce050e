//! Complementarity formulation of the mass-conserving (JFO) film.
//!
//! Unknowns at every free node: pressure `P_k` and void fraction `r_k`
//! (`θ_f = 1 − r`). Equations: the discrete mass balance `R_k(P, r) = 0` of
//! [`bigend_kernel::film`] and the pair condition written with the
//! Fischer–Burmeister function
//!
//! ```text
//! Φ_k = φ_FB(P_k, r_k) = P_k + r_k − √(P_k² + r_k²) = 0  ⇔  P_k ≥ 0, r_k ≥ 0, P_k r_k = 0.
//! ```
//!
//! The whole system `F = (R, Φ)` is solved by Newton's method. At
//! `P_k = r_k = 0`, where `φ_FB` has a kink, the element
//! `(1 − 1/√2, 1 − 1/√2)` of its generalised Jacobian is used.
//!
//! **Pair function** ([`PairFunction`], `solver.pair_function`). The
//! default writes the pair conditions first with the natural residual
//! `Φ_k = min(P_k, r_k)`, which is piecewise linear: with the gap fixed the
//! mass balance is linear in `(P, r)`, so a Newton step is exact once it has
//! guessed which nodes are pressurised (the primal–dual active-set method,
//! Hintermüller, Ito & Kunisch 2002), where Fischer–Burmeister steps land
//! off the axes (`φ_FB` curves sharply where `P_k` and `r_k` are both
//! small) and converge only linearly while the cavitation boundary moves.
//! This pays where the guess is nearly right: a warm start
//! ([`BorderedFilm::warm`], an engine-cycle step from the last converged
//! one). On the cycle of `hp-steel-12500` (rigid, exact solves) a step took
//! 4.7 Newton iterations instead of 8.3. From a cold start (a flooded film)
//! the first min step takes every node as pressurised and overshoots, and
//! the minimum's merit is not differentiable, so the line search stalls; a
//! cold solve therefore runs Fischer–Burmeister throughout. On a warm start
//! a min step that the line search cuts to `2^-MIN_STEP_HALVINGS`, or more
//! than `MIN_ITERATIONS` of them, restarts the solve with
//! Fischer–Burmeister from the better, in Fischer–Burmeister's merit, of
//! its initial guess and the last min iterate the line search accepted
//! (always restarting from the min iterate failed on the heavy-contact
//! fixture; always from the start threw away min steps that had cut the
//! mass residual a thousandfold: on the rigid `hp-steel-12500` cycle the
//! choice takes 3259 Newton iterations instead of 3356, on the rigid
//! `hp-titanium-12500` 2823 instead of 2878, and the same within 0.2 % with
//! ring compliances). Both functions have the same zeros: the converged
//! film is the same discrete solution.
//!
//! **Local elimination.** `Φ_k` involves only node `k`:
//! `a_k δP_k + b_k δr_k = −Φ_k` with `a_k = 1 − P_k/ρ_k`, `b_k = 1 − r_k/ρ_k`,
//! `ρ_k = √(P_k² + r_k²)`. Since `(1 − a)² + (1 − b)² = 1`, the larger of
//! `a_k, b_k` is at least `1 − 1/√2`, so the other increment is eliminated
//! exactly through the larger one (`δr_k = (−Φ_k − a_k δP_k)/b_k` in the full
//! film, `δP_k = (−Φ_k − b_k δr_k)/a_k` in the cavitated zone). What is left is
//! one unknown per node with the 5-point sparsity of the mass balance
//! ([`crate::linear::Stencil`]), solved by the linear solver `L` chosen at
//! compile time ([`crate::linear`]). This is the Schur complement of the
//! Newton system, not an approximation of it: with a direct solver the
//! iterates are those of Newton on `(P, r)`.
//!
//! **Linear solvers and inexact Newton.** A direct solver
//! ([`crate::linear::BlockCyclic`], `O(Nθ Nz³)`) factors the reduced
//! Jacobian at every iteration. An iterative one
//! ([`crate::multigrid::Multigrid`], `O(N)` per cycle) preconditions
//! flexible GMRES ([`bigend_kernel::krylov`]) on the bordered system; the
//! sparse LU keeps its factors of an earlier iteration as that
//! preconditioner while GMRES converges ([`crate::linear::Refresh`]), and
//! the multigrid its hierarchy while, besides, the active set holds (see
//! "Kept preconditioners" below). GMRES
//! runs on the rows scaled as in the merit `ψ` (mass rows by `1/(12 A_k)`,
//! load rows by the load weight below; the preconditioner undoes the
//! scaling), because the linearised residual of the pair rows is zero after
//! the elimination: the weighted residual of the reduced system *is* the
//! linearised residual of `F` in the merit's norm. The step is an inexact
//! Newton step with forcing term `η = min(ETA_MAX, ‖F‖)`, `‖F‖ = √(2ψ)`
//! (Eisenstat & Walker 1996): GMRES stops at `‖b − A u‖ ≤ η ‖F‖`, which makes
//! the step a descent direction of `ψ` and the convergence superlinear
//! (quadratic forcing). Measured on the default bearing, `ETA_MAX` = 0.1
//! took 53/82/147 GMRES iterations at 96×24/192×48/384×96 for the same
//! Newton counts as 10⁻² (65/115/171), and with the nested start (3, 4, 5
//! Newton iterations) 16/17/19 against 16/19/24. With the border in the
//! system the first steps also move the journal, by as loose an amount as
//! the linear solve is loose, and the film's response to the position is
//! far from linear: there `ETA_MAX_BORDERED` = 10⁻² saves Newton
//! iterations for about the same GMRES work (1° cycles, 0.1 → 10⁻²:
//! titanium rigid 3190 → 2878 Newton, 11 219 → 11 203 GMRES; titanium
//! with 31 ring modes 3727 → 3226, 12 804 → 13 187; `hp-steel-12500` with
//! its ring 4407 → 3835, 17 636 → 18 207; the figures of every time series
//! within 2·10⁻¹⁰; steady loads: the ROSS point
//! 6 (37) → 4 (32), L/D = ½ under 3000 N 6 (33) → 5 (30), `ld1-load`
//! 5 (35) → 4 (36), `heavy-contact` 4 (23) → 4 (21); 10⁻³ was no better:
//! 2807 Newton but 12 181 GMRES on the rigid cycle, 5 (49) on the ROSS
//! point; without border 10⁻² cost GMRES iterations for the same Newton
//! ones, 17 → 19 and 19 → 24 at 192 × 48 and 384 × 96 above, 34 → 40 on
//! `reformation`). No linear solve goes below
//! `EXACT_SHARE` of the tolerances in the merit's weighting (the film's
//! tolerance for the mass rows, the load tolerance times the load weight
//! for the position's rows, the elastic tolerance times its weight over
//! `√m` for `m` rows past the position, whose measure is at most the sum
//! of their magnitudes): a linear residual that small already passes
//! the convergence test, and the quadratic forcing `η ‖F‖ = ‖F‖²` of the
//! last iteration would otherwise ask for ‖F‖² far below it (the safeguard
//! against oversolving, Kelley 1995, §6.3; on the rigid `hp-steel-12500`
//! cycle 15 % fewer GMRES iterations, the same Newton iterations). One exception: a min step without
//! border whose start already satisfies every pair condition exactly
//! (`Φ = 0`, a consistent active set) solves its system to `EXACT_SHARE`
//! of the tolerance at once (`‖b − A u‖ ≤ ½ tol`): with the gap fixed that
//! system is the mass balance itself, linear in `(P, r)`, so its solution
//! is the film unless the set changes, and the Eisenstat–Walker sequence
//! would only spread the same GMRES work over more Newton iterations (the
//! nested start of a cold position solve, [`bigend_kernel::bearing::nested`]:
//! 3 instead of 5 fine iterations at 96 × 24). The same holds, nearly, for
//! a bordered min step with the journal position as border (a load
//! balance) once an earlier min step of the same solve has landed on a
//! consistent set: the system is then the mass balance and load balance
//! linearised in the position alone, whose change by then is small (a
//! warm engine-cycle step: scaled mass residual 2·10⁻⁴, load residual
//! 10⁻¹¹ of the load), so its quadratic remainder lies far below the
//! tolerance, and the solve to `EXACT_SHARE` of it is the last iteration
//! (10⁻¹¹ after it) where the quadratic forcing left 5·10⁻⁸ for one more.
//! Not at a solve's first iteration, whose consistent set is the start's
//! (the last step's, which the new load and time move), and not for a
//! wider border: with the modal amplitudes too (titanium cycle, 1° steps),
//! 3725 → 3203 Newton but 12 736 → 14 867 GMRES iterations at 31 modes
//! and 3762 → 3205 Newton, 13 123 → 15 239 GMRES at 11 modes, CPU time
//! within the noise at 31 modes and 3 % more at 11. On the titanium rigid cycle
//! (1° steps) 3654 → 3190 Newton and 9840 → 11 185 GMRES iterations.
//!
//! **Kept preconditioners.** A kept factorisation is a preconditioner of
//! GMRES, whose operator is always the current Jacobian, so keeping it
//! changes the linear solves' work, never the Newton step's accuracy. The
//! multigrid hierarchy ([`Refresh::Preconditioner`]) is rebuilt when a node
//! changed its primary unknown since the last iteration (`δP` ↔ `δr`: the
//! rows of the reduced Jacobian change kind, elliptic or not, and the
//! hierarchy built for the other set preconditions badly) or when GMRES
//! did not converge within [`LinearSolver::KRYLOV_MAX`] with it, and kept
//! otherwise: within a step the journal's move changes every row of the
//! Jacobian, but only a little once the set has settled. Kept regardless
//! of the set, GMRES failed so often that the titanium rigid 1° cycle took
//! 36 178 GMRES iterations instead of 11 185 (and 3329 Newton instead of
//! 3190). With a border, the position's columns `X = M⁻¹ B` of the
//! preconditioner `M` are solved when `M` is factored and kept with it:
//! the preconditioner is then the bordered matrix `[M, M X; G, E]` of
//! `X` and the current `G`, `E`, whose Schur complement `E − G X` is
//! updated at every iteration; the operator's `B` is the current one.
//! The columns past the position (modal amplitudes) are kept, too, while
//! GMRES converges with them, and then re-solved before the factorisation
//! is.
//!
//! **Load balance in the same Newton system** ([`bigend_kernel::coupled`]).
//! For a prescribed load the journal position `x = e/c` joins the unknowns
//! and the load balance `F(P, x) = 0` the equations. With the reduced film
//! Jacobian `J` (one unknown `u_k` per node), the border columns
//! `B = ∂R/∂x`, the load rows `G = ∂F/∂u` (through the elimination:
//! `∂F/∂P_k` where `u_k = δP_k`, times the elimination slope where
//! `u_k = δr_k`) and `E = ∂F/∂x`:
//!
//! ```text
//! [ J  B ] [δu]   [−R]        J X₀ = −R,  J X_c = B_c  (one factorisation),
//! [ G  E ] [δx] = [−F]   ⇒    (E − G X) δx = −F − G X₀,   δu = X₀ − X δx.
//! ```
//!
//! The line search then runs on the merit with the relative load residual
//! added, `N (F/|W|)²` (of order one per node at the start, like the film
//! residuals; a weight that made the parts equal only at convergence let the
//! film residual veto every move of the journal, and without the node count
//! `N` the film's sum of squares, which grows with the grid, did the same on
//! fine grids: the ROSS case took 22/40/92 Newton iterations at
//! 96×40/192×80/384×160 and failed at 768×320, against 19/25/40 with it),
//! moving the gap with `x` at
//! every trial (the step is capped at three quarters of the way to the bore
//! wall). The border joins once the
//! film at the start position has settled (scaled residuals below
//! `COUPLING_THRESHOLD`; a warm start, a step from the last converged
//! one, is coupled at once); if a bordered line search still stalls (far from
//! a heavy load's position on a cold start, where the load map is strongly
//! nonlinear), the solve goes on with the outer iteration
//! ([`bigend_kernel::coupled::solve_outer`]) from the start position.
//!
//! **Globalisation.** Backtracking line search ("backstepping") on the merit
//! `ψ = ½ Σ_k [(R_k/(12 A_k))² + Φ_k²]` with the non-monotone Armijo
//! condition of Grippo, Lampariello & Lucidi (1986),
//! `ψ(x + λ δ) ≤ (1 − 2·10⁻⁴ λ) max(ψ(x_k), …, ψ(x_{k−M+1}))` over the
//! last `M = NONMONOTONE_WINDOW` iterates of the pass (the current one
//! included: `M = 1` is the monotone test), halving `λ` down to `2⁻³⁰`.
//! With the journal in contact (linear complementarity contact, a film gap
//! held at its floor), the merit has a kink wherever a node enters or
//! leaves the contact, and a monotone test cut every step that crossed
//! kinks to a few per cent for a dozen iterations and more: on the rigid
//! `hp-steel-12500` cycle 3259 Newton iterations with `M = 1`, 3012 with
//! `M = 4` (3009 with `M = 6`); its steps with ten iterations or more went
//! from 22 to 5, all but two of them (the cold first step, gas-exchange
//! TDC, where the cap on the journal's step binds) under a dozen. The
//! rigid titanium cycle takes 2766 instead of 2823, with its ring
//! compliance `hp-steel-12500` 3718 instead of 3843.
//!
//! **Convergence** when `max_k |R_k|/(12 A_k)` and `max_k |Φ_k|` are both
//! below the tolerance of [`bigend_kernel::film::SolverSettings`] (and
//! `|F|` below the load tolerance of the border).

use bigend_kernel::Real;
use bigend_kernel::coupled::{BorderedFilm, CoupledReport, RowLayout, norm2, solve_outer};
use bigend_kernel::error::{InputField, KernelError, Solver};
pub use bigend_kernel::film::PairFunction;
use bigend_kernel::film::{
    FilmFields, FilmProblem, FilmReport, LoadBalance, apply_dirichlet, node_faces, prepare_fields,
    residual_norms_into,
};
use bigend_kernel::grid::Grid;
use bigend_kernel::krylov::{
    Strided, add_columns, dot, gmres, gmres_memory, norm, row_products, subtract_products,
};
use bigend_kernel::linalg::{lu_factor_in_place, lu_solve_in_place};
use bigend_kernel::memory::{MemReq, Memory};
use bigend_kernel::models::CavitationModel;
use bigend_kernel::scalar::{cst, to_f64};
use bigend_kernel::supply::NodeCondition;

use crate::linear::{BlockCyclic, Factorization, LinearSolver, Refresh, Stencil};

/// Mass-conserving JFO film with complementarity pair conditions, Newton
/// with backtracking (see the module docs), on the linear solver `L` of
/// the reduced Newton system ([`crate::linear`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Complementarity<L = BlockCyclic> {
    linear: L,
    pair: PairFunction,
}

impl Complementarity<BlockCyclic> {
    /// On the dense block-cyclic LU (available without `alloc`), with
    /// min steps first ([`PairFunction::Minimum`]).
    #[must_use]
    pub const fn new() -> Self {
        Self::with_linear(BlockCyclic)
    }
}

impl Default for Complementarity<BlockCyclic> {
    fn default() -> Self {
        Self::new()
    }
}

impl<L> Complementarity<L> {
    /// On the linear solver `linear`, with min steps first
    /// ([`PairFunction::Minimum`]).
    #[must_use]
    pub const fn with_linear(linear: L) -> Self {
        Self {
            linear,
            pair: PairFunction::Minimum,
        }
    }

    /// The same with pair function `pair`: [`PairFunction::Minimum`] (min
    /// steps, then Fischer–Burmeister if they stall) or
    /// [`PairFunction::FischerBurmeister`] throughout (module docs).
    #[must_use]
    pub const fn with_pair(mut self, pair: PairFunction) -> Self {
        self.pair = pair;
        self
    }

    /// The linear solver.
    pub const fn linear(&self) -> &L {
        &self.linear
    }

    /// The pair function its Newton iteration starts with.
    pub const fn pair(&self) -> PairFunction {
        self.pair
    }
}

/// Film residual (scaled mass and pair residuals) below which the load
/// balance joins the Newton system of a bordered steady solve: until then
/// the film's own Newton runs at the start position, whose linearisation is
/// far off (a cold start) and would mislead the position. (A warm start,
/// [`BorderedFilm::warm`], is coupled from its first iteration.)
const COUPLING_THRESHOLD: f64 = 1e-2;

/// Line-search halvings after which a bordered Newton step counts as
/// stalled: the load map is too nonlinear for its linearisation here (a cold
/// start far from a heavy load's position), and the solve falls back to the
/// outer iteration, which re-solves the film at every trial position. (At 6
/// a tenth of the steps of an hp cycle in contact fell back, for 1.65× the
/// factorisations of a cycle at 12, where none does.)
const STALL_HALVINGS: u32 = 12;

/// Line-search halvings after which a step is taken regardless.
const MAX_STEP_HALVINGS: u32 = 30;

/// Iterates whose largest merit the line search's sufficient decrease is
/// measured from, the current one included (module docs, "Globalisation").
const NONMONOTONE_WINDOW: usize = 4;

/// The merits `ψ` of the iterates before the current one in a pass of the
/// Newton iteration, newest first, as far back as [`NONMONOTONE_WINDOW`]
/// needs; none on a cold start, whose line search stays monotone (module
/// docs, "Globalisation").
struct MeritHistory<T> {
    earlier: [T; NONMONOTONE_WINDOW - 1],
    len: usize,
    /// How many earlier merits count: `NONMONOTONE_WINDOW − 1` on a warm
    /// start, 0 on a cold one.
    window: usize,
}

impl<T: Real> MeritHistory<T> {
    /// No earlier iterate (the start of a pass); `warm` as
    /// [`BorderedFilm::warm`].
    fn new(warm: bool) -> Self {
        Self {
            earlier: [T::zero(); NONMONOTONE_WINDOW - 1],
            len: 0,
            window: if warm { NONMONOTONE_WINDOW - 1 } else { 0 },
        }
    }

    /// Records the merit of the iterate a step is leaving.
    fn push(&mut self, psi: T) {
        self.earlier.copy_within(..NONMONOTONE_WINDOW - 2, 1);
        self.earlier[0] = psi;
        self.len = (self.len + 1).min(self.window);
    }

    /// The merit a trial is measured from: the largest of the current
    /// iterate's `now` and the recorded ones.
    fn reference(&self, now: T) -> T {
        self.earlier[..self.len].iter().fold(now, |a, b| a.max(*b))
    }
}

/// Line-search halvings after which a min step is dropped and the solve
/// goes on with Fischer–Burmeister from the same iterate (module docs).
const MIN_STEP_HALVINGS: u32 = 4;

/// Newton iterations with min steps after which the solve goes on with
/// Fischer–Burmeister (a warm engine-cycle step needs 3–5).
const MIN_ITERATIONS: u32 = 12;

/// Largest relative residual (in the merit's weighted norm) of the linear
/// solve of a Newton step without border; the forcing term is
/// `min(ETA_MAX, ‖F‖)` (module docs).
const ETA_MAX: f64 = 1e-1;

/// [`ETA_MAX`] of a Newton step with the border in the system (a load
/// balance, modal amplitudes), where a loosely solved step moves the
/// journal by a loose amount (module docs).
const ETA_MAX_BORDERED: f64 = 1e-2;

/// Share of the tolerances no linear solve goes below, and that a min step
/// on a consistent active set solves its linear system to at once (module
/// docs, "Inexact Newton").
const EXACT_SHARE: f64 = 0.5;

/// Per-node arrays, carved out of the caller's memory.
struct Buffers<'s, T> {
    /// The reduced Jacobian.
    centre: &'s mut [T],
    z_next: &'s mut [T],
    z_prev: &'s mut [T],
    theta_next: &'s mut [T],
    theta_prev: &'s mut [T],
    /// Row weights of the merit: `1/(12 A_k)` on free nodes, 1 on fixed ones.
    weight: &'s mut [T],
    /// Right-hand side `−R` (with the elimination constants), then `δP`.
    rhs: &'s mut [T],
    /// Affine elimination: secondary increment = `offset + slope · primary`.
    offset: &'s mut [T],
    slope: &'s mut [T],
    /// 1 where the primary unknown is `δr`, 0 where it is `δP`, for each node.
    primary_is_void: &'s mut [u8],
    /// 1 on free nodes whose primary unknown is `δP` ([`Stencil::elliptic`]).
    elliptic: &'s mut [u8],
    trial_p: &'s mut [T],
    trial_r: &'s mut [T],
    /// The mass residual `R_k` of the state the merit was last taken at
    /// (0 at fixed nodes): the right-hand side of the next Newton step.
    residual: &'s mut [T],
}

/// The border of a coupled Newton step with `len` border unknowns: the
/// columns `B = ∂R/∂x` and `X = J_f⁻¹ B` for the factored `J_f`, the border
/// rows `G` through the elimination (column or row `c` at `c n`), the block
/// `E = ∂f/∂x` and the Schur complement `S = E − G X`, kept and factored
/// (row-major `len × len`), the border residual and the border at the
/// start of the line search and of the solve.
///
/// `G` is zero at the nodes whose primary unknown is `δr` with a zero
/// elimination slope (every cavitated node of a min step: `δP = −P` does not
/// depend on `δr`), often half the film. Rows in the [`RowLayout::Nodal`]
/// layout are therefore kept compacted to the other, `active` nodes
/// ([`BorderBuffers::eliminate_rows`]), and every product with `G` gathers
/// its vector there first: the same sums without their zero terms. Rows in
/// the [`RowLayout::Axial`] layout, `G_qk = ĝ_q(i) A_j s_k` through the
/// elimination (`s_k` the elimination slope where `u_k = δr_k`, 1
/// elsewhere), are kept as their profiles `ĝ`, and every product with `G`
/// takes the column sums `Σ_j A_j s_ij v_ij` of its vector first (the node
/// weights `A_j s_k` in `active_slope`): `len n_θ` operations for the
/// product instead of `len N`.
struct BorderBuffers<'s, T> {
    len: usize,
    /// The layout [`BorderedFilm::load_rows`] wrote `rows` in.
    layout: RowLayout,
    grid: Grid<T>,
    columns: &'s mut [T],
    solved: &'s mut [T],
    /// `G`, row `q` at `q n`; after [`BorderBuffers::eliminate_rows`] its
    /// first `active_len` entries are those of the `active` nodes. Axial
    /// rows: the profiles, row `q` at `q n_θ`.
    rows: &'s mut [T],
    /// The nodes where `G` can be nonzero, ascending (nodal rows).
    active: &'s mut [usize],
    active_len: usize,
    /// The elimination slope `b_k` at the active nodes where `u_k = δr_k`,
    /// 1 at the others; for axial rows, the node weights `A_j s_k` at every
    /// node.
    active_slope: &'s mut [T],
    /// The elimination offset `a_k` where `u_k = δr_k`, 0 elsewhere.
    void_offset: &'s mut [T],
    /// `X` on the `active` nodes, column `c` at `c active_len`; for axial
    /// rows, the column sums of `X` (column `c` at `c n_θ`).
    solved_active: &'s mut [T],
    e: &'s mut [T],
    /// `S` before its factorisation.
    kept: &'s mut [T],
    schur: &'s mut [T],
    pivots: &'s mut [usize],
    residual: &'s mut [T],
    /// The accepted border of this Newton iteration (the line search's start).
    last: &'s mut [T],
    trial: &'s mut [T],
    start: &'s mut [T],
}

/// Nodes per block of the Schur complement's products
/// ([`BorderBuffers::update_schur`]): 128 doubles of each of 33 columns
/// and a row (34 kB) fit a 64 kB first-level cache.
const SCHUR_BLOCK: usize = 128;

/// Memory of the border buffers of `len` unknowns on `n` nodes, with the
/// two gathered vectors of the products with `G` (none without a border).
const fn border_memory(n: usize, len: usize) -> MemReq {
    let active = if len > 0 { n } else { 0 };
    MemReq::reals(4 * n * len + 3 * len * len + 4 * len + 4 * active)
        .and(MemReq::indices(len + active))
}

/// Memory of the film Newton on `grid` with the linear solver `linear` and
/// a border of `border` unknowns (0: none).
fn film_memory<T: Real, L: LinearSolver<T>>(linear: &L, grid: &Grid<T>, border: usize) -> MemReq {
    let n = grid.len();
    let unknowns = n + border;
    // 14 per node: the reduced Jacobian, weights, elimination, trials, the
    // residual of the merit, and the start kept for a restart with
    // Fischer–Burmeister.
    MemReq::reals(14 * n + unknowns * 2)
        .and(border_memory(n, border))
        .and(MemReq::flags(2 * n))
        .and(linear.memory(grid))
        .and(gmres_memory(unknowns, L::KRYLOV_MAX))
}

impl<'s, T: Real> Buffers<'s, T> {
    fn carve(n: usize, mem: &mut Memory<'s, T>) -> Result<Self, KernelError> {
        Ok(Self {
            centre: mem.take_reals(n)?,
            z_next: mem.take_reals(n)?,
            z_prev: mem.take_reals(n)?,
            theta_next: mem.take_reals(n)?,
            theta_prev: mem.take_reals(n)?,
            weight: mem.take_reals(n)?,
            rhs: mem.take_reals(n)?,
            offset: mem.take_reals(n)?,
            slope: mem.take_reals(n)?,
            primary_is_void: mem.take_flags(n)?,
            elliptic: mem.take_flags(n)?,
            trial_p: mem.take_reals(n)?,
            trial_r: mem.take_reals(n)?,
            residual: mem.take_reals(n)?,
        })
    }

    fn stencil(&self, grid: &Grid<T>) -> Stencil<'_, T> {
        Stencil {
            n_theta: grid.n_theta(),
            n_z: grid.n_z(),
            centre: self.centre,
            z_next: self.z_next,
            z_prev: self.z_prev,
            theta_next: self.theta_next,
            theta_prev: self.theta_prev,
            elliptic: self.elliptic,
        }
    }
}

impl<'s, T: Real> BorderBuffers<'s, T> {
    fn carve(grid: &Grid<T>, len: usize, mem: &mut Memory<'s, T>) -> Result<Self, KernelError> {
        let n = grid.len();
        // The compaction of `G` (none without a border).
        let active = if len > 0 { n } else { 0 };
        Ok(Self {
            len,
            layout: RowLayout::Nodal,
            grid: *grid,
            columns: mem.take_reals(n * len)?,
            solved: mem.take_reals(n * len)?,
            rows: mem.take_reals(n * len)?,
            active: mem.take_indices(active)?,
            active_len: 0,
            active_slope: mem.take_reals(active)?,
            void_offset: mem.take_reals(active)?,
            solved_active: mem.take_reals(n * len)?,
            e: mem.take_reals(len * len)?,
            kept: mem.take_reals(len * len)?,
            schur: mem.take_reals(len * len)?,
            pivots: mem.take_indices(len)?,
            residual: mem.take_reals(len)?,
            last: mem.take_reals(len)?,
            trial: mem.take_reals(len)?,
            start: mem.take_reals(len)?,
        })
    }

    /// Takes the border rows `∂f/∂P` (as [`BorderedFilm::load_rows`] wrote
    /// them) through the elimination `δP_k = a_k + b_k u_k` of `buf`
    /// where `u_k = δr_k`, and sets the right-hand side `rhs = −f − Σ_k
    /// (∂f/∂P_k) a_k` of the border rows (`f`: the border's residual of the
    /// accepted state, from its merit). The rows are then compacted to the
    /// nodes where they can be nonzero: all but those with `u_k = δr_k`
    /// and `b_k = 0` (struct docs).
    fn eliminate_rows(&mut self, buf: &Buffers<'_, T>, rhs: &mut [T]) {
        if self.layout == RowLayout::Axial {
            self.eliminate_axial_rows(buf, rhs);
            return;
        }
        let n = self.active.len();
        let mut count = 0;
        for k in 0..n {
            let void = buf.primary_is_void[k] != 0;
            self.void_offset[k] = if void { buf.offset[k] } else { T::zero() };
            if !void || buf.slope[k] != T::zero() {
                self.active[count] = k;
                self.active_slope[count] = if void { buf.slope[k] } else { T::one() };
                count += 1;
            }
        }
        self.active_len = count;
        let rows = Strided {
            data: self.rows,
            stride: n,
            count: self.len,
        };
        let residual = &*self.residual;
        row_products(rows, self.void_offset, |q, g| rhs[q] = -residual[q] - g);
        compact_rows(self.rows, n, &self.active[..count], self.active_slope);
    }

    /// [`BorderBuffers::eliminate_rows`] for axial rows: the node weights
    /// `A_j s_k` and the right-hand side `rhs = −f − Σ_i ĝ(i) Σ_j A_j a_ij`
    /// (`a_k` the elimination offset where `u_k = δr_k`, 0 elsewhere).
    fn eliminate_axial_rows(&mut self, buf: &Buffers<'_, T>, rhs: &mut [T]) {
        let nz = self.grid.n_z();
        let columns = self.void_offset.chunks_exact_mut(nz);
        let weights = self.active_slope.chunks_exact_mut(nz);
        for (i, (offsets, weights)) in columns.zip(weights).enumerate() {
            for (j, (offset, weight)) in offsets.iter_mut().zip(weights).enumerate() {
                let k = i * nz + j;
                let void = buf.primary_is_void[k] != 0;
                *offset = if void { buf.offset[k] } else { T::zero() };
                *weight = self.grid.area(j);
            }
        }
        column_sums(
            self.active_slope,
            self.void_offset,
            nz,
            &mut *self.solved_active,
        );
        let sums = &self.solved_active[..self.grid.n_theta()];
        let residual = &*self.residual;
        row_products(self.active_rows(), sums, |q, g| rhs[q] = -residual[q] - g);
        for (k, weight) in self.active_slope.iter_mut().enumerate() {
            if buf.primary_is_void[k] != 0 {
                *weight *= buf.slope[k];
            }
        }
    }

    /// `v` as the products with the rows read it: at the `active` nodes
    /// (nodal rows) or as the weighted column sums `Σ_j A_j s_ij v_ij`
    /// (axial rows), written into `out`.
    fn gather<'o>(&self, v: &[T], out: &'o mut [T]) -> &'o [T] {
        match self.layout {
            RowLayout::Nodal => gather(&self.active[..self.active_len], v, out),
            RowLayout::Axial => column_sums(self.active_slope, v, self.grid.n_z(), out),
        }
    }

    /// `kept = E − G X` on the entries that are not `stale`: every entry,
    /// or with kept columns (`stale`) those of the position's rows and
    /// columns only (module docs). `X` is gathered onto the active nodes
    /// first; the products run in blocks of [`SCHUR_BLOCK`] nodes, so that
    /// the rows and columns of a block stay in cache across its `len²`
    /// products, instead of one pass over every column per row, and within
    /// a block in register tiles of 2 × 2 products
    /// ([`subtract_products`]: each product as
    /// [`dot_lanes`](bigend_kernel::krylov::dot_lanes) computes it).
    fn update_schur(&mut self, stale: bool) {
        let len = self.len;
        let n = self.active.len();
        // The length of the rows' and gathered columns' vectors.
        let m = match self.layout {
            RowLayout::Nodal => {
                let m = self.active_len;
                gather_columns(
                    &self.active[..m],
                    self.solved,
                    n,
                    &mut self.solved_active[..len * m],
                );
                m
            }
            RowLayout::Axial => {
                let (nt, nz) = (self.grid.n_theta(), self.grid.n_z());
                let sums = self.solved_active.chunks_exact_mut(nt);
                for (column, out) in self.solved.chunks_exact(n).zip(sums) {
                    column_sums(self.active_slope, column, nz, out);
                }
                nt
            }
        };
        let row_stride = self.active_rows().stride;
        let fresh = |q: usize, c: usize| !(stale && q >= 2 && c >= 2);
        for q in 0..len {
            for c in (0..len).filter(|c| fresh(q, *c)) {
                self.kept[q * len + c] = self.e[q * len + c];
            }
        }
        // The fresh entries as blocks `rows × columns` of `S`: all of it, or
        // the position's two rows and, below them, its two columns.
        let blocks: &[(usize, usize, usize)] = if stale {
            &[(0, 2, len), (2, len - 2, 2)]
        } else {
            &[(0, len, len)]
        };
        let mut start = 0;
        while start < m {
            let end = (start + SCHUR_BLOCK).min(m);
            for &(first, rows, columns) in blocks {
                let g = Strided {
                    data: &self.rows[first * row_stride + start..],
                    stride: row_stride,
                    count: rows,
                };
                let x = Strided {
                    data: &self.solved_active[start..],
                    stride: m,
                    count: columns,
                };
                subtract_products(&mut self.kept[first * len..], len, g, x, end - start);
            }
            start = end;
        }
    }

    /// The rows of `G` on the active nodes (nodal rows) or their profiles
    /// (axial rows).
    fn active_rows(&self) -> Strided<'_, T> {
        Strided {
            data: self.rows,
            stride: match self.layout {
                RowLayout::Nodal => self.active.len(),
                RowLayout::Axial => self.grid.n_theta(),
            },
            count: self.len,
        }
    }
}

/// `out[i] = Σ_j w_ij v_ij`, the sums of `w v` along each grid column of
/// `nz` nodes (`w`, `v` node by node), each in four interleaved partial
/// sums (`j mod 4`, added as `(s₀ + s₂) + (s₁ + s₃)`, the `nz mod 4` last
/// terms after them): four short chains the compiler keeps in one vector
/// register instead of one chain of `nz` additions.
#[inline]
fn column_sums<'o, T: Real>(w: &[T], v: &[T], nz: usize, out: &'o mut [T]) -> &'o [T] {
    let columns = v.len() / nz;
    let pairs = w.chunks_exact(nz).zip(v.chunks_exact(nz));
    for (o, (w, v)) in out.iter_mut().zip(pairs) {
        let (w4, w_rest) = w.as_chunks::<4>();
        let (v4, v_rest) = v.as_chunks::<4>();
        let mut s = [T::zero(); 4];
        for (a, b) in w4.iter().zip(v4) {
            for l in 0..4 {
                s[l] += a[l] * b[l];
            }
        }
        let rest = w_rest
            .iter()
            .zip(v_rest)
            .fold(T::zero(), |r, (a, b)| r + *a * *b);
        *o = ((s[0] + s[2]) + (s[1] + s[3])) + rest;
    }
    &out[..columns]
}

/// `v` at the nodes `active`, written into `out`.
fn gather<'o, T: Copy>(active: &[usize], v: &[T], out: &'o mut [T]) -> &'o [T] {
    for (o, &k) in out.iter_mut().zip(active) {
        *o = v[k];
    }
    &out[..active.len()]
}

/// The columns of `from` (`n` apart) at the nodes `active`, written
/// `active.len()` apart into `out`: four columns per pass over `active`.
fn gather_columns<T: Copy>(active: &[usize], from: &[T], n: usize, out: &mut [T]) {
    let m = active.len();
    if m == 0 {
        return;
    }
    let mut sources = from.chunks_exact(4 * n);
    let mut targets = out.chunks_exact_mut(4 * m);
    for (source, target) in (&mut sources).zip(&mut targets) {
        let (s0, rest) = source.split_at(n);
        let (s1, rest) = rest.split_at(n);
        let (s2, s3) = rest.split_at(n);
        let (t0, rest) = target.split_at_mut(m);
        let (t1, rest) = rest.split_at_mut(m);
        let (t2, t3) = rest.split_at_mut(m);
        for (i, &k) in active.iter().enumerate() {
            t0[i] = s0[k];
            t1[i] = s1[k];
            t2[i] = s2[k];
            t3[i] = s3[k];
        }
    }
    let sources = sources.remainder().chunks_exact(n);
    for (source, target) in sources.zip(targets.into_remainder().chunks_exact_mut(m)) {
        gather(active, source, target);
    }
}

/// Each row of `rows` (`n` apart) compacted in place to its entries at the
/// nodes `active` (ascending, so `active[i] ≥ i`) times `scale`:
/// `row[i] = row[active[i]] · scale[i]`, four rows per pass over `active`.
fn compact_rows<T: Real>(rows: &mut [T], n: usize, active: &[usize], scale: &[T]) {
    let compact = |row: &mut [T]| {
        for (i, (&k, b)) in active.iter().zip(scale).enumerate() {
            row[i] = row[k] * *b;
        }
    };
    if n == 0 {
        return;
    }
    let mut quads = rows.chunks_exact_mut(4 * n);
    for quad in &mut quads {
        let (r0, rest) = quad.split_at_mut(n);
        let (r1, rest) = rest.split_at_mut(n);
        let (r2, r3) = rest.split_at_mut(n);
        for (i, (&k, b)) in active.iter().zip(scale).enumerate() {
            r0[i] = r0[k] * *b;
            r1[i] = r1[k] * *b;
            r2[i] = r2[k] * *b;
            r3[i] = r3[k] * *b;
        }
    }
    for row in quads.into_remainder().chunks_exact_mut(n) {
        compact(row);
    }
}

/// A film problem with no border, for [`CavitationModel::solve`] (and,
/// warm, [`CavitationModel::solve_warm`]).
struct Unbordered<'p, T> {
    problem: FilmProblem<'p, T>,
    warm: bool,
}

impl<T: Real> BorderedFilm<T> for Unbordered<'_, T> {
    fn problem(&self) -> FilmProblem<'_, T> {
        self.problem
    }
    fn border_len(&self) -> usize {
        0
    }
    fn border(&self) -> &[T] {
        &[]
    }
    fn step_cap(&self, _dx: &[T]) -> T {
        T::one()
    }
    fn warm(&self) -> bool {
        self.warm
    }
    fn set_border(&mut self, _x: &[T]) -> Result<(), KernelError> {
        Ok(())
    }
    fn residual(&self, _p: &[T], _out: &mut [T]) {}
    fn tolerance(&self) -> T {
        T::one()
    }
    fn load_magnitude(&self) -> T {
        T::one()
    }
    fn extra_residual(&self, _f: &[T]) -> T {
        T::zero()
    }
    fn load_rows(&self, _rows: &mut [T]) -> RowLayout {
        RowLayout::Nodal
    }
    fn jacobian(
        &mut self,
        _p: &[T],
        _r: &[T],
        _columns: &mut [T],
        _e: &mut [T],
    ) -> Result<(), KernelError> {
        Ok(())
    }
}

/// Merit of a state: `ψ` and the three max-norms (mass, pair, load).
#[derive(Debug, Clone, Copy)]
struct Merit<T> {
    psi: T,
    mass: T,
    comp: T,
    load: T,
}

/// The merit at `(p, r)` and the border's current position (`weight`
/// scales the border rows, the first two the load residual, the others the
/// rows past it; 0 for an uncoupled solve), with the pair conditions written
/// by `pair`; the mass residual per node goes to `residual` (the right-hand
/// side of a Newton step from this state), the border residual to `f`.
fn merit<T: Real, B: BorderedFilm<T>>(
    border: &B,
    p: &[T],
    r: &[T],
    weight: [T; 2],
    pair: PairFunction,
    residual: &mut [T],
    f: &mut [T],
) -> Merit<T> {
    let norms = residual_norms_into(&border.problem(), p, r, pair, residual);
    border.residual(p, f);
    let (load, extra_sq) = match f.split_first_chunk::<2>() {
        Some((position, rest)) => (
            norm2(*position),
            rest.iter().fold(T::zero(), |s, v| s + *v * *v),
        ),
        None => (T::zero(), T::zero()),
    };
    let wf = weight[0] * load;
    Merit {
        psi: (norms.sum_of_squares + wf * wf + weight[1] * weight[1] * extra_sq) * cst(0.5),
        mass: norms.mass,
        comp: norms.complementarity,
        load,
    }
}

/// The merit's weights of the Newton system's rows (module docs,
/// "Linear solvers and inexact Newton"): the film's `n` rows first, then the
/// border's, the position's two by `border[0]` and the rest by `border[1]`.
#[derive(Clone, Copy)]
struct RowWeights<'w, T> {
    nodes: &'w [T],
    border: [T; 2],
}

impl<T: Real> RowWeights<'_, T> {
    /// `v_k ← op(v_k, w_k)` on the rows of `v` (the film's, then as many of
    /// the border's as `v` has), one pass over the film rows that the
    /// compiler vectorises.
    #[inline(always)]
    fn scale(self, v: &mut [T], op: impl Fn(T, T) -> T) {
        let (film, border) = v.split_at_mut(self.nodes.len().min(v.len()));
        for (vk, wk) in film.iter_mut().zip(self.nodes) {
            *vk = op(*vk, *wk);
        }
        for (q, vq) in border.iter_mut().enumerate() {
            *vq = op(*vq, self.border[usize::from(q >= 2)]);
        }
    }
}

/// The merit's row weights of `problem`: `1/(12 A_k)` on free nodes, 1 on
/// fixed ones (they depend on the grid and the node conditions only).
fn fill_row_weights<T: Real>(problem: &FilmProblem<'_, T>, weight: &mut [T]) {
    let grid = problem.grid;
    let twelve: T = cst(12.0);
    for i in 0..grid.n_theta() {
        for j in 0..grid.n_z() {
            weight[grid.index(i, j)] = if problem.condition(i, j) == NodeCondition::Free {
                T::one() / (twelve * grid.area(j))
            } else {
                T::one()
            };
        }
    }
}

/// `x / y`, without the division where `y` is 1: the same value, since a
/// quotient by 1 is exact. The larger component of the pair function's
/// gradient, the eliminations' divisor, is 1 at every node of a min step
/// and wherever `P` or `r` is 0 under Fischer–Burmeister, so most
/// eliminations of an assembly divide by 1.
#[inline(always)]
fn quotient<T: Real>(x: T, y: T) -> T {
    if y == T::one() { x } else { x / y }
}

/// Assembles the reduced Newton system `A u = b` at `(p, r)` into `buf`,
/// with the pair conditions written by `pair`; `buf.residual` must hold the
/// mass residual at `(p, r)` ([`merit`]). Returns whether every node kept
/// the primary unknown of the last assembly into `buf` (the active set
/// held; module docs, "Kept preconditioners").
fn assemble<T: Real>(
    problem: &FilmProblem<'_, T>,
    p: &[T],
    r: &[T],
    pair: PairFunction,
    buf: &mut Buffers<'_, T>,
) -> bool {
    let grid = problem.grid;
    let (nt, nz) = (grid.n_theta(), grid.n_z());
    let mut same = true;
    // Elimination coefficients of every node first (a row needs its neighbours').
    for k in 0..nt * nz {
        if !problem.is_free(k) {
            buf.offset[k] = T::zero();
            buf.slope[k] = T::zero();
            buf.primary_is_void[k] = 0;
            buf.elliptic[k] = 0;
            continue;
        }
        let phi = pair.value(p[k], r[k]);
        let (a, b) = pair.gradient(p[k], r[k]);
        same &= buf.primary_is_void[k] == u8::from(b.abs() < a.abs());
        if b.abs() >= a.abs() {
            // Primary δP, δr = (−Φ − a δP)/b.
            buf.primary_is_void[k] = 0;
            buf.elliptic[k] = 1;
            buf.offset[k] = quotient(-phi, b);
            buf.slope[k] = quotient(-a, b);
        } else {
            // Primary δr, δP = (−Φ − b δr)/a.
            buf.primary_is_void[k] = 1;
            buf.elliptic[k] = 0;
            buf.offset[k] = quotient(-phi, a);
            buf.slope[k] = quotient(-b, a);
        }
    }
    let (offset, slope, void_primary) = (&*buf.offset, &*buf.slope, &*buf.primary_is_void);
    // Coefficient of node m's primary unknown given raw ∂R/∂P_m, ∂R/∂r_m; constants go to rhs.
    let fold = |jp: T, jr: T, m: usize, rhs: &mut T| -> T {
        if void_primary[m] != 0 {
            *rhs -= jp * offset[m];
            jp * slope[m] + jr
        } else {
            *rhs -= jr * offset[m];
            jp + jr * slope[m]
        }
    };
    // The coefficient of neighbour `m` across a face with conductance `c`
    // and Couette coefficient `q` (outflow from the row's node; 0 on axial
    // faces): `∂R/∂P_m = −c`, and `∂R/∂r_m = −q` where `m` is upwind.
    let face = |m: usize, c: T, q: T, rhs: &mut T| -> T {
        if !problem.is_free(m) {
            return T::zero();
        }
        let jr = if q > T::zero() { T::zero() } else { -q };
        fold(-c, jr, m, rhs)
    };
    let storage = problem.storage_rows();
    for i in 0..nt {
        let next = grid.index(grid.next(i), 0);
        let prev = grid.index(grid.prev(i), 0);
        for j in 0..nz {
            let k = grid.index(i, j);
            if !problem.is_free(k) {
                buf.centre[k] = T::one();
                buf.rhs[k] = T::zero();
                buf.theta_next[k] = T::zero();
                buf.theta_prev[k] = T::zero();
                buf.z_next[k] = T::zero();
                buf.z_prev[k] = T::zero();
                continue;
            }
            // The faces θ + 1, θ − 1, z − 1, z + 1 ([`node_faces`]).
            let c = node_faces(problem, i, j);
            let mut rhs = -buf.residual[k];
            buf.theta_next[k] = face(next + j, c[0], c[1], &mut rhs);
            buf.theta_prev[k] = face(prev + j, c[2], c[3], &mut rhs);
            let (below, above) = (j > 0, j + 1 < nz);
            buf.z_prev[k] = if below {
                face(k - 1, c[4], T::zero(), &mut rhs)
            } else {
                T::zero()
            };
            buf.z_next[k] = if above {
                face(k + 1, c[5], T::zero(), &mut rhs)
            } else {
                T::zero()
            };
            // Raw ∂R/∂P_k (every face's conductance) and ∂R/∂r_k (the
            // storage term s_new θ_k − s_old, and the Couette outflow
            // where the node is upwind).
            let mut jp_self = c[0] + c[2];
            if below {
                jp_self += c[4];
            }
            if above {
                jp_self += c[5];
            }
            let mut jr_self = -storage.at(k, j).0;
            for q in [c[1], c[3]] {
                if q > T::zero() {
                    jr_self -= q;
                }
            }
            buf.centre[k] = fold(jp_self, jr_self, k, &mut rhs);
            buf.rhs[k] = rhs;
        }
    }
    same
}

impl<T: Real, L: LinearSolver<T> + Clone> CavitationModel<T> for Complementarity<L> {
    const NAME: &'static str = "complementarity";

    fn memory(&self, grid: &Grid<T>) -> MemReq {
        film_memory(&self.linear, grid, 0)
    }

    fn solve(
        &self,
        problem: &FilmProblem<'_, T>,
        fields: &mut FilmFields<'_, T>,
        memory: Memory<'_, T>,
    ) -> Result<FilmReport<T>, KernelError> {
        self.solve_unbordered(problem, false, fields, memory)
    }

    /// Min steps first (with the Fischer–Burmeister restart), as on a warm
    /// start of a bordered solve (module docs).
    fn solve_warm(
        &self,
        problem: &FilmProblem<'_, T>,
        fields: &mut FilmFields<'_, T>,
        memory: Memory<'_, T>,
    ) -> Result<FilmReport<T>, KernelError> {
        self.solve_unbordered(problem, true, fields, memory)
    }

    const WIDE_BORDER: bool = true;

    fn coupled_memory(&self, grid: &Grid<T>, border: usize) -> MemReq {
        // The bordered Newton, then (after a stall) the outer iteration.
        film_memory(&self.linear, grid, border)
            .either(bigend_kernel::coupled::outer_memory(self, grid))
    }

    fn solve_coupled<B: BorderedFilm<T>>(
        &self,
        border: &mut B,
        fields: &mut FilmFields<'_, T>,
        mut memory: Memory<'_, T>,
    ) -> Result<CoupledReport<T>, KernelError> {
        let wide = border.border_len() > 2;
        if border.problem().settings.load_balance == LoadBalance::Outer && !wide {
            return solve_outer(self, border, fields, memory);
        }
        match newton(&self.linear, self.pair, border, fields, memory.reborrow())? {
            Newton::Converged(report) => Ok(report),
            Newton::Stalled { iterations, .. } if wide => {
                // The outer iteration moves the position alone: the caller
                // falls back to its own iteration of the wider border.
                Err(KernelError::NotConverged {
                    solver: Solver::LoadBalance,
                    iterations,
                    residual: f64::NAN,
                })
            }
            Newton::Stalled {
                iterations,
                factorizations,
                krylov_iterations,
            } => {
                // Fall back to the outer iteration from the start position
                // (the stall left the border there).
                let mut report = solve_outer(self, border, fields, memory)?;
                report.iterations += iterations;
                report.film_iterations += iterations;
                report.factorizations += factorizations;
                report.krylov_iterations += krylov_iterations;
                Ok(report)
            }
        }
    }
}

impl<L> Complementarity<L> {
    /// Newton on `problem` without border, from a start that is `warm`
    /// ([`BorderedFilm::warm`]) or not.
    fn solve_unbordered<T: Real>(
        &self,
        problem: &FilmProblem<'_, T>,
        warm: bool,
        fields: &mut FilmFields<'_, T>,
        memory: Memory<'_, T>,
    ) -> Result<FilmReport<T>, KernelError>
    where
        L: LinearSolver<T>,
    {
        let mut film = Unbordered {
            problem: *problem,
            warm,
        };
        match newton(&self.linear, self.pair, &mut film, fields, memory)? {
            Newton::Converged(report) => Ok(report.film),
            // Only a bordered line search stalls; kept total for the type.
            Newton::Stalled { iterations, .. } => Err(KernelError::NotConverged {
                solver: Solver::Film,
                iterations,
                residual: f64::NAN,
            }),
        }
    }
}

/// The exact bordered solve with the factored `J_f` (module docs), in place
/// on `v = (v_u, v_x)`: `y = J_f⁻¹ v_u`, `δx = S⁻¹ (v_x − G y)`,
/// `u = y − X δx`, with `S = E − G X` (factored) and `X = J_f⁻¹ B`.
fn bordered_solve<T: Real, F: Factorization<T>>(
    lu: &mut F,
    border: Option<&BorderBuffers<'_, T>>,
    gathered: &mut [T],
    v: &mut [T],
) -> Result<(), KernelError> {
    let len = border.map_or(0, |b| b.len);
    let n = v.len() - len;
    let (u, x) = v.split_at_mut(n);
    lu.solve(u)?;
    if let Some(bb) = border {
        let u_active = bb.gather(u, gathered);
        row_products(bb.active_rows(), u_active, |q, g| x[q] -= g);
        lu_solve_in_place(bb.schur, len, bb.pivots, x);
        add_columns(u, bb.solved, n, len, |c| -x[c]);
    }
    Ok(())
}

/// Whether `e` says the journal position reached the bore wall.
fn at_wall(e: &KernelError) -> bool {
    matches!(
        e,
        KernelError::FilmCollapse { .. }
            | KernelError::InvalidInput {
                field: InputField::Eccentricity
            }
    )
}

/// Newton on the film, bordered by the border's unknowns and equations
/// (none for an unbordered problem), its pair conditions written by `pair`
/// (module docs).
fn newton<T: Real, L: LinearSolver<T>, B: BorderedFilm<T>>(
    linear: &L,
    mut pair: PairFunction,
    border: &mut B,
    fields: &mut FilmFields<'_, T>,
    mut mem: Memory<'_, T>,
) -> Result<Newton<T>, KernelError> {
    let (n, settings, grid) = {
        let problem = border.problem();
        (problem.grid.len(), problem.settings, *problem.grid)
    };
    let len = border.border_len();
    let bordered = len > 0;
    if !border.warm() {
        // Min steps from a cold start overshoot (module docs).
        pair = PairFunction::FischerBurmeister;
    }
    let need = film_memory(linear, &grid, len);
    let (p, r) = prepare_fields(&border.problem(), fields, &mem, need)?;
    apply_dirichlet(&border.problem(), p, r);
    let mut buf = Buffers::carve(n, &mut mem)?;
    fill_row_weights(&border.problem(), buf.weight);
    let mut lu = linear.factors(&grid, &mut mem)?;
    let mut bb = BorderBuffers::carve(&grid, len, &mut mem)?;
    // The vectors of the products with `G`, gathered (`BorderBuffers`).
    let active = if bordered { n } else { 0 };
    let gathered_solve = mem.take_reals(active)?;
    let gathered_apply = mem.take_reals(active)?;
    let system_rhs = mem.take_reals(n + len)?;
    let step = mem.take_reals(n + len)?;
    // The start, for the restart with Fischer–Burmeister when min steps
    // give up (module docs); a Fischer–Burmeister solve never restarts.
    let start_p = mem.take_reals(n)?;
    let start_r = mem.take_reals(n)?;
    if pair == PairFunction::Minimum {
        start_p.copy_from_slice(p);
        start_r.copy_from_slice(r);
    }
    bb.start.copy_from_slice(border.border());
    let tol = settings.tolerance;
    let tol_load = border.tolerance();
    let tol_extra = settings.elastic_tolerance;
    // The load residual relative to the load: O(1) at the start like the
    // film residuals, and ≤ load_tolerance at convergence; counted as often
    // as there are nodes, so that the film's sum of squares, which grows
    // with the node count, does not veto the journal's moves on fine grids.
    // The rows past it (modal amplitudes, a gap in clearances) likewise.
    let nodes: T = cst(n as f64);
    let load_weight = [
        nodes.sqrt() / border.load_magnitude().max(tol_load),
        nodes.sqrt(),
    ];
    let mut iterations = 0u32;
    let mut factorizations = 0u32;
    let mut krylov_iterations = 0u32;
    // Whether `lu` holds the Jacobian of an earlier iteration (kept as the
    // preconditioner; module docs, "Kept preconditioners").
    let mut factored = false;
    // Whether `bb.solved` holds `X` of the columns past the position (modal
    // amplitudes) from an earlier iteration: kept as the preconditioner's
    // while GMRES converges with it (module docs).
    let mut wide_solved = false;
    // Whether `bb.solved` holds `X` of the position's columns solved with
    // the factorisation in `lu` (kept with it).
    let mut position_solved = false;
    // The rows past the load balance are measured last, only once the rest
    // has converged (`f`: the border residual of the merit `m`).
    let converged = |m: &Merit<T>, coupled: bool, border: &B, f: &[T]| {
        m.mass <= tol
            && m.comp <= tol
            && (!bordered
                || (coupled && m.load <= tol_load && border.extra_residual(f) <= tol_extra))
    };
    // A stalled bordered Newton: back to the start border for the caller's
    // fallback.
    macro_rules! stalled {
        () => {{
            border.set_border(bb.start)?;
            return Ok(Newton::Stalled {
                iterations,
                factorizations,
                krylov_iterations,
            });
        }};
    }
    // Iterations before this pass (the min pass, then Fischer–Burmeister).
    let mut pass_start = 0u32;
    let mut coupled;
    let mut weight;
    let mut now;
    loop {
        // A cold start: the border joins once the film at the start position
        // has settled. A warm start (the last converged step): coupled at once.
        coupled = bordered && border.warm();
        weight = if coupled { load_weight } else { [T::zero(); 2] };
        // (A cold start, the only one that couples later, keeps no history:
        // merits weighted otherwise before the coupling are never compared.)
        let mut history = MeritHistory::new(border.warm());
        now = merit(border, p, r, weight, pair, buf.residual, bb.residual);
        // The min steps give up by leaving `'iterate` unconverged. An error
        // of a min step's linear algebra (a singular Jacobian or Schur
        // complement) gives them up too; the restart with Fischer–Burmeister
        // meets the same error if it is not theirs.
        macro_rules! attempt {
            ($label:lifetime, $e:expr) => {
                match $e {
                    Ok(v) => v,
                    Err(e)
                        if pair == PairFunction::Minimum
                            && !matches!(e, KernelError::BufferTooSmall { .. }) =>
                    {
                        break $label;
                    }
                    Err(e) => return Err(e),
                }
            };
        }
        'iterate: while !converged(&now, coupled, border, bb.residual) {
            if iterations >= settings.max_iterations {
                let film_done = now.mass <= tol && now.comp <= tol;
                return Err(KernelError::NotConverged {
                    solver: if film_done {
                        Solver::LoadBalance
                    } else {
                        Solver::Film
                    },
                    iterations,
                    residual: to_f64(if film_done {
                        (now.load / border.load_magnitude()).max(border.extra_residual(bb.residual))
                    } else {
                        now.mass.max(now.comp)
                    }),
                });
            }
            if bordered && !coupled && now.mass.max(now.comp) <= cst::<T>(COUPLING_THRESHOLD) {
                coupled = true;
                weight = load_weight;
                now = merit(border, p, r, weight, pair, buf.residual, bb.residual);
                if converged(&now, coupled, border, bb.residual) {
                    break;
                }
            }
            if pair == PairFunction::Minimum && iterations - pass_start >= MIN_ITERATIONS {
                break;
            }
            iterations += 1;
            // The accepted border (for the line search, and for the
            // restart if the min steps give up).
            bb.last.copy_from_slice(border.border());
            let problem = border.problem();
            let same_set = assemble(&problem, p, r, pair, &mut buf);
            system_rhs[..n].copy_from_slice(buf.rhs);
            system_rhs[n..].fill(T::zero());
            // The border rows and columns of this iterate.
            if coupled {
                match border.jacobian(p, r, bb.columns, bb.e) {
                    Ok(()) => {}
                    // The position's difference quotient reaches the wall: the
                    // linearisation is unavailable here, as after a stall.
                    Err(e) if at_wall(&e) => {
                        if pair == PairFunction::Minimum {
                            break 'iterate;
                        }
                        stalled!();
                    }
                    Err(e) => attempt!('iterate, Err(e)),
                }
                // Border rows through the elimination: δP_k = a_k + b_k u_k;
                // `bb.residual` is the border's residual of the accepted
                // state, from its merit.
                bb.layout = border.load_rows(bb.rows);
                bb.eliminate_rows(&buf, &mut system_rhs[n..]);
            }
            let dim = if coupled { n + len } else { n };
            // Merit weights: rows scaled as in ψ (the preconditioner undoes them).
            let row_weights = RowWeights {
                nodes: &*buf.weight,
                border: weight,
            };
            row_weights.scale(&mut system_rhs[..dim], |v, w| v * w);
            // Inexact Newton: the linearised residual, which is the weighted
            // residual of the reduced system (the pair rows are eliminated
            // exactly), at most η ‖F‖ with η = min(ETA_MAX, ‖F‖) in the merit's
            // norm ‖F‖ = √(2ψ); GMRES measures it relative to ‖b‖.
            let merit_norm = (now.psi + now.psi).sqrt();
            let b_norm = norm(&system_rhs[..dim]);
            // The linear residual the convergence test cannot tell from
            // zero: `EXACT_SHARE` of the tolerances in the merit's weighting
            // (the film's for the mass rows, the load's times its weight for
            // the position's rows), which bounds their max-norms. The `m`
            // rows past the position are measured by at most the sum of
            // their magnitudes ([`BorderedFilm::extra_residual`]), at most
            // `√m` times their 2-norm, so there the share of the elastic
            // tolerance is divided by `√m`. No solve goes below it (module
            // docs).
            let share = cst::<T>(EXACT_SHARE);
            let floor = match (coupled, len > 2) {
                (false, _) => share * tol,
                (true, false) => share * tol.min(tol_load * weight[0]),
                (true, true) => {
                    let rows: T = cst((len - 2) as f64);
                    share
                        * tol
                            .min(tol_load * weight[0])
                            .min(tol_extra * weight[1] / rows.sqrt())
                }
            };
            // Min steps on a consistent active set (every pair condition
            // exact) with no border: the Newton system is the linear mass
            // balance itself, whose solution is the film if the set holds, so
            // it is solved to the tolerance at once. With the position as
            // border, once a min step of this solve has landed on such a
            // set: what is left of the nonlinearity is the gap's in the
            // position, which by then has nearly stopped moving (module docs).
            let settled = coupled && len == 2 && iterations > pass_start + 1;
            let target =
                if pair == PairFunction::Minimum && (!bordered || settled) && now.comp == T::zero()
                {
                    floor
                } else {
                    let eta_max = if coupled { ETA_MAX_BORDERED } else { ETA_MAX };
                    (cst::<T>(eta_max).min(merit_norm) * merit_norm).max(floor)
                };
            let forcing = if b_norm > T::zero() {
                target / b_norm
            } else {
                T::one()
            };
            let stencil = buf.stencil(&grid);
            // A new factorisation for a direct solver, and for the multigrid
            // where the active set moved (module docs, "Kept
            // preconditioners"); the others are kept while GMRES converges.
            if L::REFRESH == Refresh::EveryIteration
                || (L::REFRESH == Refresh::Preconditioner && !same_set)
            {
                factored = false;
            }
            let mut fresh = false;
            loop {
                if !factored {
                    attempt!('iterate, lu.factor(&stencil));
                    factorizations += 1;
                    factored = true;
                    fresh = true;
                }
                // The preconditioner's border: X = J_f⁻¹ B and S = E − G X;
                // behind GMRES, the columns past the position from an
                // earlier iteration.
                let direct = fresh && L::REFRESH != Refresh::Preconditioner;
                let stale = coupled && wide_solved && !direct && len > 2;
                if coupled {
                    // The position's columns with the factorisation that
                    // solved them, the columns past it while GMRES converges.
                    let keep_position = position_solved && !fresh;
                    let from = if keep_position { 2 * n } else { 0 };
                    let solve = if stale { 2 * n } else { len * n };
                    if !stale {
                        border.further_columns(bb.columns);
                    }
                    if from < solve {
                        bb.solved[from..solve].copy_from_slice(&bb.columns[from..solve]);
                        attempt!('iterate, lu.solve_columns(&mut bb.solved[from..solve], n));
                    }
                    wide_solved = true;
                    position_solved = true;
                    // With kept columns, the Schur block between the wide
                    // unknowns is kept too: it is a preconditioner's then.
                    bb.update_schur(stale);
                    bb.schur.copy_from_slice(bb.kept);
                    attempt!(
                        'iterate,
                        lu_factor_in_place(bb.schur, len, bb.pivots).map_err(|_| {
                            KernelError::NotConverged {
                                solver: Solver::LoadBalance,
                                iterations,
                                residual: f64::NAN,
                            }
                        })
                    );
                }
                let pre = if coupled { Some(&bb) } else { None };
                let mut precondition = |v: &mut [T]| -> Result<(), KernelError> {
                    row_weights.scale(v, |v, w| v / w);
                    bordered_solve(&mut lu, pre, gathered_solve, v)
                };
                if fresh && L::REFRESH != Refresh::Preconditioner {
                    // An exact factorisation of this Jacobian: solve directly.
                    step[..dim].copy_from_slice(&system_rhs[..dim]);
                    attempt!('iterate, precondition(&mut step[..dim]));
                    break;
                }
                let apply = |v: &[T], y: &mut [T]| -> Result<(), KernelError> {
                    let (vu, vx) = v.split_at(n);
                    stencil.apply(vu, &mut y[..n]);
                    if let Some(bb) = pre {
                        border.add_column_product(bb.columns, vx, &mut y[..n]);
                        let vu_active = bb.gather(vu, gathered_apply);
                        let border_rows = &mut y[n..];
                        row_products(bb.active_rows(), vu_active, |q, g| {
                            border_rows[q] = g + dot(&bb.e[q * len..(q + 1) * len], vx);
                        });
                    }
                    row_weights.scale(y, |y, w| y * w);
                    Ok(())
                };
                let report = attempt!('iterate, gmres(
                    &system_rhs[..dim],
                    &mut step[..dim],
                    forcing,
                    L::KRYLOV_MAX,
                    &mut mem.reborrow(),
                    apply,
                    precondition,
                ));
                krylov_iterations += report.iterations;
                if report.converged || (fresh && !stale) {
                    break;
                }
                if stale {
                    // The earlier columns no longer precondition well enough.
                    wide_solved = false;
                } else {
                    // The earlier factorisation no longer preconditions well enough.
                    factored = false;
                }
            }
            // Recover (δP, δr) in place: rhs ← δP, offset ← δr.
            for (k, &u) in step[..n].iter().enumerate() {
                let other = buf.offset[k] + buf.slope[k] * u;
                if buf.primary_is_void[k] != 0 {
                    buf.rhs[k] = other;
                    buf.offset[k] = u;
                } else {
                    buf.rhs[k] = u;
                    buf.offset[k] = other;
                }
            }
            let dx = &step[n..n + if coupled { len } else { 0 }];
            let mut lambda = if coupled {
                border.step_cap(dx)
            } else {
                T::one()
            };
            let mut halvings = 0;
            loop {
                if pair == PairFunction::Minimum && halvings >= MIN_STEP_HALVINGS {
                    break 'iterate;
                }
                let moved = !coupled || {
                    for ((t, x), d) in bb.trial.iter_mut().zip(bb.last.iter()).zip(dx) {
                        *t = *x + lambda * *d;
                    }
                    border.set_border(bb.trial).is_ok()
                };
                if moved {
                    for k in 0..n {
                        buf.trial_p[k] = p[k] + lambda * buf.rhs[k];
                        buf.trial_r[k] = r[k] + lambda * buf.offset[k];
                    }
                    let trial = merit(
                        border,
                        buf.trial_p,
                        buf.trial_r,
                        weight,
                        pair,
                        buf.residual,
                        bb.residual,
                    );
                    let armijo = trial.psi
                        <= (T::one() - cst::<T>(2e-4) * lambda) * history.reference(now.psi);
                    if (armijo && trial.psi.is_finite()) || halvings >= MAX_STEP_HALVINGS {
                        p.copy_from_slice(buf.trial_p);
                        r.copy_from_slice(buf.trial_r);
                        history.push(now.psi);
                        now = trial;
                        break;
                    }
                }
                if coupled && halvings >= STALL_HALVINGS {
                    // The linearised load map is too far off here: let the
                    // caller fall back.
                    stalled!();
                }
                lambda *= cst(0.5);
                halvings += 1;
            }
        }
        if converged(&now, coupled, border, bb.residual) {
            break;
        }
        // Min steps gave up: the same solve with Fischer–Burmeister, from the
        // better of the start and the last accepted min iterate in its merit
        // (module docs).
        pair = PairFunction::FischerBurmeister;
        let fb_weight = if bordered {
            load_weight
        } else {
            [T::zero(); 2]
        };
        border.set_border(bb.last)?;
        let reached = merit(border, p, r, fb_weight, pair, buf.residual, bb.residual).psi;
        border.set_border(bb.start)?;
        let from_start = merit(
            border,
            start_p,
            start_r,
            fb_weight,
            pair,
            buf.residual,
            bb.residual,
        )
        .psi;
        if from_start <= reached || !reached.is_finite() {
            p.copy_from_slice(start_p);
            r.copy_from_slice(start_r);
        } else {
            border.set_border(bb.last)?;
        }
        factored = false;
        pass_start = iterations;
    }
    let film = FilmReport {
        iterations,
        factorizations,
        krylov_iterations,
        mass_residual: now.mass,
        complementarity_residual: now.comp,
    };
    Ok(Newton::Converged(CoupledReport {
        film,
        iterations,
        film_solves: 1,
        film_iterations: iterations,
        factorizations,
        krylov_iterations,
        load_residual: if bordered {
            now.load / border.load_magnitude()
        } else {
            T::zero()
        },
        elastic_iterations: 0,
        elastic_residual: border.extra_residual(bb.residual),
    }))
}

/// How the Newton iteration ended.
enum Newton<T> {
    /// Converged.
    Converged(CoupledReport<T>),
    /// A bordered line search stalled (fields and border at the last
    /// accepted point).
    Stalled {
        /// Newton iterations done.
        iterations: u32,
        /// Factorisations done.
        factorizations: u32,
        /// GMRES iterations done.
        krylov_iterations: u32,
    },
}
