//! p-θ (Elrod–Adams) formulation of the mass-conserving (JFO) film.
//!
//! Unknowns at every free node: pressure `P_k` and film content
//! `θ_k = 1 − r_k`, with the *switching* form of the pair condition: a node is
//! either **pressurised** (`θ_k = 1`, `P_k ≥ 0`) or **cavitated** (`P_k = 0`,
//! `θ_k ≤ 1`). The equation is exactly the kernel's discrete mass balance of
//! [`bigend_kernel::film`],
//!
//! ```text
//! R_k = Σ_f [ C_f (P_k − P_nb) + Q_f θ_up ] + 12 A_k (θ_k H_k − m_old,k)/Δτ = 0,
//! ```
//!
//! with `θ_up = θ_k` on faces where the Couette flow leaves `k` (`Q_f > 0`)
//! and `θ_nb` otherwise, and the time term only for a backward-Euler step. So
//! the flows, the liquid volume and the residuals reported are those of the
//! complementarity model; only the algorithm differs (Elrod 1981; Ausas, Jai
//! & Buscaglia 2009, the finite-volume relaxation of Ausas et al. 2007).
//!
//! **Local problem.** With the neighbours' current values, `R_k` is affine in
//! the node's own unknowns:
//!
//! ```text
//! R_k = a_k P_k + b_k θ_k + c_k,
//! a_k = Σ_f C_f > 0,
//! b_k = Σ_{f: Q_f > 0} Q_f + 12 A_k H_k/Δτ ≥ 0,
//! c_k = −Σ_f C_f P_nb + Σ_{f: Q_f < 0} Q_f θ_nb − 12 A_k m_old,k/Δτ ≤ 0.
//! ```
//!
//! Its complementarity solution is unique and is what one relaxation step
//! computes (Gauss–Seidel form: neighbours already visited in the sweep carry
//! their new values):
//!
//! * pressurised trial `θ_k = 1`: `P* = −(b_k + c_k)/a_k`. If `P* > 0` the node
//!   is pressurised and the pressure is over-relaxed,
//!   `P_k ← max(P_k + ω_p (P* − P_k), 0)`, `θ_k = 1`;
//! * otherwise (`P* ≤ 0` ⇔ `R_k(0, 1) ≥ 0` ⇔ the cavitated solution has
//!   `θ_k ≤ 1`) the node is cavitated: `P_k = 0`,
//!   `θ_k = −c_k/b_k ∈ [0, 1]` (exact, no relaxation of `θ`).
//!
//! The state test on the unrelaxed `P*` is the same as "solve for `P`; if
//! negative, solve for `θ`; if `θ ≥ 1`, pressurise" of Ausas et al., made
//! independent of the node's previous state, so that a node never bounces
//! between the two states because of the over-relaxation alone. Every iterate
//! satisfies `P ≥ 0`, `0 ≤ r ≤ 1` and `P r = 0` exactly: the
//! Fischer–Burmeister residual is zero and convergence is decided by the mass
//! residual.
//!
//! In the code the pressurised trial is taken in residual form,
//! `P* = P_k − R_k(P_k, 1)/a_k`, with the Poiseuille terms written as the
//! differences `C_f (P_k − P_nb)` like [`bigend_kernel::film::node_residual`]:
//! a supply pressure far above the pressure variations then costs no digits.
//!
//! **Two schemes** apply this local rule. [`Scheme::Multigrid`] (the
//! default) relaxes whole axial lines and corrects the pressure from coarser
//! grids: its cost grows about linearly with the node count.
//! [`Scheme::PointSor`] is the classic point relaxation with
//! over-relaxation, cost about `N^1.6`, kept for comparison. Both visit the
//! columns in the direction of the Couette flow (increasing `θ` for `Ω ≥ 0`,
//! decreasing for `Ω < 0`): in the cavitated zone the equation is pure
//! transport of `θ H`, and the upwind neighbour has already been updated, so
//! the film content is carried round the whole ring in one sweep. Dirichlet
//! nodes are written once with [`bigend_kernel::film::apply_dirichlet`]. The
//! face coefficients, `a_k` and the storage terms are computed once per
//! solve with [`bigend_kernel::film::for_each_face`] into the scratch slice
//! (9 scalars per node; what follows from them, such as `b_k` and `1/b_k`,
//! is recomputed where it is used, to the bit the value a record would hold).
//!
//! ## Multigrid
//!
//! A **cycle** is two axial-line sweeps, a coarse-grid correction of the
//! pressure, and one more line sweep.
//!
//! **Line sweep.** With the values of the two neighbouring columns fixed
//! (the upwind one already updated), the equations of the `Nz` nodes of a
//! column couple only through the axial Poiseuille terms. With `R⁰_j` the
//! residual of the pressurised trial `R_j(P, θ_j = 1)` at the current
//! pressures and `δ` the change of the line's pressures,
//!
//! ```text
//! w_j = R_j(P + δ, θ_j = 1) = R⁰_j + a_j δ_j − C_{j−1/2} δ_{j−1} − C_{j+1/2} δ_{j+1},
//! pressurised:  w_j = 0,  P_j + δ_j ≥ 0;    cavitated:  P_j + δ_j = 0,  w_j ≥ 0,  r_j = w_j / b_j,
//! ```
//!
//! a one-dimensional complementarity problem with a tridiagonal M-matrix
//! (the local rule above, for a whole line at once). It is solved by primal–
//! dual active sets: trial states from the current `r` (`r = 0`:
//! pressurised), one tridiagonal solve (Thomas algorithm) with the rows of
//! cavitated and Dirichlet nodes replaced by `δ_j = −P_j` and `δ_j = 0`;
//! then a pressurised node with `P_j + δ_j ≤ 0` becomes cavitated and a
//! cavitated node with `w_j < 0` (it would hold more than a full film)
//! becomes pressurised, and the line is solved again, until no node switches
//! (at most `LINE_PASSES` = 12 passes; a line whose nodes keep their states
//! costs one). As in the
//! point rule, the solve is in residual form (`δ`, `R⁰`), every iterate is
//! admissible (`P ≥ 0`, `0 ≤ r ≤ 1`, `P r = 0`), and `θ` is exact.
//!
//! **Coarse-grid correction.** On the pressurised set `S` (free nodes with
//! `θ = 1`, `P > 0`) the pressure error `δ` satisfies the linear problem
//! `A_SS δ = −R_S`, `A_SS` the Poiseuille operator of `S` with every node
//! outside `S` held (its conductances stay on the diagonal); `θ` and the
//! Couette terms are frozen. One V(1,1) cycle on coarse levels solves it
//! approximately, then `P ← max(P + δ, 0)` on `S` (the next line sweep sorts
//! out nodes pushed to zero). The coarse levels coarsen in `θ` only (every
//! other column, all axial rows; `p_theta/multigrid.rs`): line relaxation
//! in `ζ` with coarsening in `θ` smooths for any ratio of circumferential to
//! axial conductance, and every coarsening makes the axial coupling
//! stronger, which the line solves take exactly. Interpolation is linear in
//! `θ`, the coarse operators are Galerkin products `Pᵀ A P` (9-point
//! stencils, lines factored once per build), the smoother is axial-line Gauss–Seidel (forward
//! before, backward after the coarser correction), the coarsest level (fewer
//! than 8 columns) gets 6 sweeps. The operators are rebuilt only once more
//! than 1/32 of `S` has changed state since the last build (in practice in the
//! first few cycles only). The coarse levels (operators, corrections,
//! right-hand sides) are stored and cycled in [`Real::Narrow`] (`f32`),
//! rounded from the fine conductances and residuals and widened into the
//! correction: the correction is approximate anyway (one V-cycle), and the
//! fine sweeps decide convergence in `T`, so this changes no sweep count of
//! the steady fixtures, and half the bytes are half the coarse levels'
//! memory traffic (`bigend_formulations::multigrid`, "Mixed precision").
//! Unlike that multigrid's, the restricted residual is rounded without a
//! power-of-two scaling (its largest value is known only after the pass
//! that restricts it): a residual beyond `f32`'s range (about 3 · 10³⁸ in
//! the records' dimensionless units, where a cold start's residual, the
//! Couette term, is of order 1) would round to an infinite correction. No
//! physical film comes near; it is not guarded.
//!
//! **Nested start.** From a cold start (no pressure at any free node) the
//! cavity boundaries of the first iterate are far from their final place, and
//! the truncated correction moves them by only a column or two per cycle
//! (measured with one line sweep before the correction: 12 cycles at
//! 96 × 24 growing to 21 at 768 × 192 on the default bearing). So a cold solve first builds coarser versions of the film itself
//! — every other column, the circumferential conductances of the two fine
//! faces in series, the axial conductances, Couette coefficients and storage
//! terms of the fine columns `2I − 1, 2I, 2I + 1` with weights `½, 1, ½`: a
//! rediscretisation on `2Δθ`, conservative like the fine one — while the
//! column count is even and the coarser one has at least 12 columns, solves
//! them from the coarsest up with 2 cycles each, and interpolates `P` and `r`
//! linearly to the next finer level (`P > 0` → pressurised). A warm start
//! (any pressure given) is used as it is.
//!
//! **Why lines.** Point Gauss–Seidel as the fine-grid smoother costs less
//! per sweep, but its smoothing of circumferentially oscillating errors fails
//! as the axial coupling grows (conductance ratio `(Δθ/Δζ)²`). Cold solves to
//! 10⁻¹⁰, cycles with one point sweep before and after the correction vs.
//! the line cycle above: default bearing 96 × 24 (ratio 0.56) 9 vs. 8;
//! L/D = 0.3, 96 × 24 and 192 × 48 (ratio 6.2) 30 and 33 vs. 7 and 8; Ocvirk
//! L/D = 1/8, 240 × 33 (ratio 11) 45 vs. 7.
//!
//! **Safeguard.** A multigrid solve that has not converged after
//! `MAX_CYCLES` = 100 cycles, or whose residual has grown between two full
//! tests, continues from its current (admissible) state with point SOR
//! sweeps ([`Scheme::PointSor`] with [`PTheta::relaxation`]). Observed on
//! the engine cycle `fixtures/hp-steel-12500.toml` for a few solves per
//! cycle (there the outer load balance asks for a mass residual of 10⁻¹¹,
//! near the rounding level of its high pressures; a few of those solves
//! exhaust the sweep budget under either scheme); no steady verification
//! case needs it.
//!
//! **Measured** (criterion, cold steady solves of the default bearing
//! `fixtures/ld1-eps06.toml` at ε = 0.6, bench `scaling`, group
//! `p_theta_scaling`, median; cycles to 10⁻¹⁰):
//!
//! | grid      | cycles | multigrid | point SOR (before) | speed-up |
//! |-----------|--------|-----------|--------------------|----------|
//! | 96 × 24   | 8      | 1.9 ms    | 3.3 ms             | 1.8      |
//! | 192 × 48  | 8      | 8.0 ms    | 30 ms              | 3.8      |
//! | 384 × 96  | 9      | 45 ms     | 289 ms             | 6.4      |
//! | 768 × 192 | 9      | 180 ms    | 2.48 s             | 13.8     |
//!
//! Log-log slope of the medians against the node count: 1.11 (pairwise
//! 1.04, 1.25, 1.00) against 1.60 for point SOR. The instruction count
//! (callgrind) grows as `N^1.04` from 96 × 24 to 384 × 96; the wall-clock
//! slope above that comes from memory traffic once the fields and records
//! (about 43 scalars per node then, 33 since the records are leaner) leave
//! the caches, and varies with the load of the (shared, 2-core) machine:
//! the same group measured 305 ms at 768 × 192 in another run. Where the
//! time goes at 96 × 24 (callgrind): line sweeps about 45 %, coarse-level line Gauss–Seidel and residuals
//! 20 %, restriction and prolongation 15 %, Galerkin builds 8 %, the
//! convergence tests 5 %. On the engine cycle `fixtures/hp-steel-12500.toml`
//! (96 × 24, warm-started BDF2 steps, outer load balance at a film tolerance
//! of 10⁻¹¹) the gain is small: 3 cycles in 72 s of CPU time against 87 s.
//!
//! ## Point SOR
//!
//! Nodes are visited column by column, axial rows in order within a column,
//! each with the local rule and the pressure over-relaxed by `ω_p`.
//!
//! **Over-relaxation.** [`Relaxation::Auto`] takes, before every batch of
//! sweeps, the optimal SOR factor of the model problem "Laplacian with the
//! grid's anisotropy on the current pressurised region":
//!
//! ```text
//! ρ_J = (c_θ cos(π/m_θ) + c_ζ cos(π/m_ζ)) / (c_θ + c_ζ),   c_θ = Δζ/Δθ,  c_ζ = Δθ/Δζ,
//! ω_p = 2 / (1 + √(1 − ρ_J²)),
//! ```
//!
//! with `m_θ`, `m_ζ` the numbers of node intervals of the longest run of
//! pressurised nodes along a row and along a column. Dirichlet nodes and
//! cavitated nodes (`P = 0`) bound a run; a sealed edge is a symmetry plane
//! (the run counts twice), and a column pressurised between two sealed edges
//! gives `cos(π/m_ζ) = 1`. On a fully pressurised ring with one groove this is
//! `m_θ = Nθ`, `m_ζ = Nz − 1`. The longest run over-estimates the size of a
//! curved region, so `ω_p` errs on the high side, where SOR loses much less
//! than below the optimum. Measured against fixed factors 1.0–1.98 on the
//! verification cases (sweeps to a mass residual of 10⁻¹⁰):
//!
//! | case                                   | `Auto`  | best fixed          | `ω = 1` |
//! |----------------------------------------|---------|---------------------|---------|
//! | Raimondi–Boyd L/D = 1, 144 × 36, ε 0.2–0.9 | 220–250 | 1.9: 260–280     | ~5000   |
//! | Ocvirk L/D = 1/8, 240 × 33, ε 0.2–0.9  | 190–210 | 1.85: 160–200       | ~2500   |
//! | oscillating squeeze, 400 steps (total) | 238 000 | 1.97: 302 000       |         |
//!
//! [`Relaxation::Fixed`] overrides it.
//!
//! **Rounding.** With `ω_p` close to 2 the over-relaxed update amplifies
//! rounding: the mass residual of a full film at a high supply pressure
//! stalls at a few times `10⁻¹⁰` (the long-bearing squeeze case, `P ≈ 290`,
//! `ω_p = 1.97`). The last sweep of every batch is therefore a plain
//! Gauss–Seidel sweep (`ω_p = 1`), which brings the residual down to the
//! rounding level of the discrete operator (~10⁻¹¹ there) and costs nothing
//! measurable in convergence.
//!
//! ## Both schemes
//!
//! **Convergence** is decided with [`bigend_kernel::film::residual_norms`],
//! the measure the complementarity model reports: `max_k |R_k|/(12 A_k)` and
//! `max_k |φ_FB(P_k, r_k)|` both below
//! [`bigend_kernel::film::SolverSettings::tolerance`]. So the converged
//! state is the same discrete solution whatever the scheme, to that
//! tolerance. The test costs about two sweeps, so it is made once before the
//! first sweep (a converged warm start costs nothing) and then only when the
//! residual estimate of the closing sweep of a batch or cycle
//! (`max_k |R_k|/(12 A_k)` with each `R_k` taken just before node `k` (its
//! line) is updated, free to compute) is below ten times the tolerance, or
//! after eight batches or cycles without a test. An SOR batch is
//! [`PTheta::check_interval`] sweeps (10 by default).
//!
//! **Iteration limit.** Relaxation needs far more sweeps than Newton needs
//! iterations, so [`bigend_kernel::film::SolverSettings::max_iterations`] (a
//! Newton count, 200 by default) is read as a budget of
//! [`SWEEPS_PER_ITERATION`] sweeps each: at most
//! `SWEEPS_PER_ITERATION · max_iterations` sweeps (200 000 by default; no
//! multigrid cycle is started that would exceed it), after which
//! [`KernelError::NotConverged`] reports the sweeps done.
//! [`FilmReport::iterations`] counts sweeps on the grid of the problem (point
//! sweeps, or line sweeps: 3 per cycle; the cycles of the nested start on
//! coarser grids are not counted).
//!
//! **Memory** ([`CavitationModel::memory`]): 9 scalars and a flag per node
//! for the coefficients; multigrid adds 13 narrow scalars per coarse-level
//! node (about `Nθ Nz` in all, half as many `f64` scalars) and 11 scalars
//! and a flag per nested-start node (about `Nθ Nz`), `4 Nz + 2 Nz` line
//! scalars, and `Nθ Nz + Nz` flags: about 27 scalars and 3 flags per node
//! in `f64` (37 scalars while the records held 14, their derived values
//! included).

use bigend_kernel::Real;
use bigend_kernel::error::{InputField, KernelError, Solver};
use bigend_kernel::film::{
    FilmFields, FilmProblem, FilmReport, PairFunction, apply_dirichlet, for_each_face,
    prepare_fields, residual_norms,
};
use bigend_kernel::grid::{AxialBoundary, Grid};
use bigend_kernel::memory::{MemReq, Memory};
use bigend_kernel::models::CavitationModel;
use bigend_kernel::scalar::{cst, from_usize, to_f64};
use bigend_kernel::supply::NodeCondition;

mod multigrid;

use multigrid::thomas;

/// Sweeps allowed per unit of [`bigend_kernel::film::SolverSettings::max_iterations`].
pub const SWEEPS_PER_ITERATION: u32 = 1000;

/// Largest number of sweep batches between two full convergence tests.
const PROXY_BATCHES: u32 = 8;

/// A full convergence test is made once the in-sweep residual estimate is
/// below this multiple of the tolerance.
const PROXY_FACTOR: f64 = 10.0;

/// Scratch scalars per node (see [`slot`]): 4 conductances, 2 Couette
/// coefficients, `a_k` and the two storage terms. What follows from them
/// (the Couette outflow, `b_k`, the storage of a full node, `1/a_k`, `1/b_k`)
/// is recomputed where it is used ([`outflow`], [`theta_coefficient`],
/// [`full_storage`]), to the bit what a stored value would be: the
/// records are the sweeps' largest stream, and on the grids that do not fit
/// in the caches their traffic sets the time. The free-node flags are
/// bytes of their own ([`Level::free`]).
const PER_NODE: usize = 9;

/// The iteration of a p-θ solve (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scheme {
    /// Multigrid cycles: an axial-line node-switching sweep, a coarse-grid
    /// correction of the pressure on the pressurised nodes (semi-coarsening
    /// in `θ`, Galerkin operators, axial-line Gauss–Seidel V-cycle) and a
    /// second line sweep. Cost close to linear in the node count. The
    /// default; [`PTheta::relaxation`] and [`PTheta::check_interval`] are not
    /// used.
    #[default]
    Multigrid,
    /// Point node-switching SOR sweeps with over-relaxation
    /// [`PTheta::relaxation`], in batches of [`PTheta::check_interval`]
    /// sweeps: the classic Elrod–Adams relaxation, cost about `N^1.6`.
    PointSor,
}

/// How the pressure over-relaxation factor `ω_p` of [`Scheme::PointSor`] is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Relaxation {
    /// Optimal SOR factor of the current pressurised region, re-estimated
    /// before every batch of sweeps (module docs).
    #[default]
    Auto,
    /// A fixed factor, `0 < ω_p < 2`.
    Fixed(f64),
}

/// Mass-conserving JFO film by Elrod–Adams p-θ node switching (see the
/// module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PTheta {
    /// The iteration: multigrid cycles (the default) or point SOR sweeps.
    pub scheme: Scheme,
    /// Pressure over-relaxation of [`Scheme::PointSor`].
    pub relaxation: Relaxation,
    /// Sweeps per batch of [`Scheme::PointSor`] (at least 1): `ω_p` is
    /// re-estimated and the residual estimated once per batch.
    pub check_interval: u32,
}

impl Default for PTheta {
    fn default() -> Self {
        Self {
            scheme: Scheme::Multigrid,
            relaxation: Relaxation::Auto,
            check_interval: 10,
        }
    }
}

impl PTheta {
    /// The over-relaxation factor `ω_p` for a pressurised region spanning
    /// `m_theta` circumferential and `m_zeta` axial node intervals between
    /// boundaries of prescribed pressure (`None`: no axial boundary, the
    /// axial mode is undamped): the optimal SOR factor of the model problem of
    /// the module docs. A fixed factor is returned as is.
    ///
    /// # Errors
    /// [`InputField::SolverSettings`] for a fixed factor outside `(0, 2)`.
    pub fn omega<T: Real>(
        &self,
        grid: &Grid<T>,
        m_theta: usize,
        m_zeta: Option<usize>,
    ) -> Result<T, KernelError> {
        match self.relaxation {
            Relaxation::Fixed(w) if w > 0.0 && w < 2.0 => Ok(cst(w)),
            Relaxation::Fixed(_) => Err(KernelError::InvalidInput {
                field: InputField::SolverSettings,
            }),
            Relaxation::Auto => {
                let (dth, dze) = (grid.d_theta(), grid.d_zeta());
                let (c_th, c_ze) = (dze / dth, dth / dze);
                let pi = T::pi();
                let cos_of = |m: usize| (pi / from_usize::<T>(m.max(2))).cos();
                let cos_th = cos_of(m_theta);
                let cos_ze = m_zeta.map_or(T::one(), cos_of);
                let rho = (c_th * cos_th + c_ze * cos_ze) / (c_th + c_ze);
                let two: T = cst(2.0);
                Ok(two / (T::one() + (T::one() - rho * rho).max(T::zero()).sqrt()))
            }
        }
    }
}

/// Extent of the pressurised region (free nodes with `r = 0`) in node
/// intervals: `(m_θ, m_ζ)` for [`PTheta::omega`].
///
/// `m_θ` is one more than the longest run of pressurised nodes along a row
/// (Dirichlet and cavitated nodes bound a run; a row pressurised all round
/// counts as `Nθ`). `m_ζ` is the same along a column, where a run that ends on
/// a sealed edge row (a symmetry plane) counts twice its length; `None` when a
/// run spans a whole sealed column.
fn pressurised_extent<T: Real>(grid: &Grid<T>, free: &[u8], r: &[T]) -> (usize, Option<usize>) {
    let (nt, nz) = (grid.n_theta(), grid.n_z());
    let active = |k: usize| free[k] != 0 && r[k] == T::zero();
    let mut m_theta = 2;
    for j in 0..nz {
        let mut run = 0;
        let mut longest = 0;
        // Two turns, so that a run across i = 0 is counted whole.
        for step in 0..2 * nt {
            if active(grid.index(step % nt, j)) {
                run += 1;
                longest = longest.max(run);
            } else {
                run = 0;
            }
        }
        m_theta = m_theta.max(longest.min(nt) + 1);
    }
    let sealed = grid.axial_boundary() == AxialBoundary::Sealed;
    let mut m_zeta = Some(2);
    for i in 0..nt {
        let mut start = 0;
        for j in 0..=nz {
            if j < nz && active(grid.index(i, j)) {
                continue;
            }
            let len = j - start;
            if len > 0 {
                let ends = usize::from(sealed && start == 0) + usize::from(sealed && j == nz);
                let m = match ends {
                    0 => Some(len + 1),
                    1 => Some(2 * len),
                    _ => None,
                };
                m_zeta = match (m_zeta, m) {
                    (Some(a), Some(b)) => Some(a.max(b)),
                    _ => None,
                };
            }
            start = j + 1;
        }
    }
    (m_theta, m_zeta)
}

/// Offsets of the per-node coefficients in a record of [`PER_NODE`] scalars.
mod slot {
    /// Conductances of the faces to `next`, `prev`, `k − 1`, `k + 1` (0 if absent): 4 scalars.
    pub const CONDUCTANCE: usize = 0;
    /// Couette coefficients (outflow-signed) of the `next` and `prev` faces: 2 scalars.
    pub const COUETTE: usize = 4;
    /// `a_k = Σ C_f`.
    pub const DIAG: usize = 6;
    /// `12 A_k a₀ H_k/Δτ`: the storage coefficient of `θ_k` (0 when steady).
    pub const STORAGE_GAP: usize = 7;
    /// `12 A_k m_hist,k/Δτ` (0 when steady).
    pub const STORAGE_OLD: usize = 8;
}

/// `Σ_{f: Q_f > 0} Q_f`: the Couette outflow per unit `θ_k` of a record
/// (only the circumferential faces carry Couette flow).
#[inline]
fn outflow<T: Real>(rec: &[T]) -> T {
    let cou = &rec[slot::COUETTE..slot::COUETTE + 2];
    cou[0].max(T::zero()) + cou[1].max(T::zero())
}

/// `b_k`: the coefficient of `θ_k` in the residual of a record (Couette
/// outflow plus storage).
#[inline]
fn theta_coefficient<T: Real>(rec: &[T]) -> T {
    outflow(rec) + rec[slot::STORAGE_GAP]
}

/// The storage term of a full node, `12 A_k (a₀ H_k − m_hist,k)/Δτ` (0 when
/// steady).
#[inline]
fn full_storage<T: Real>(rec: &[T]) -> T {
    rec[slot::STORAGE_GAP] - rec[slot::STORAGE_OLD]
}

/// `1/b` of a positive `b`, else 0: the content of a void node is
/// `θ = −c/b`, and with `b = 0` (steady, no Couette outflow) any `θ` solves.
#[inline]
fn inverse_or_zero<T: Real>(b: T) -> T {
    if b > T::zero() {
        T::one() / b
    } else {
        T::zero()
    }
}

/// Fills the per-node coefficient records (`PER_NODE` scalars per node, node
/// after node) and the free-node flags from the kernel's face
/// discretisation.
fn fill_coefficients<T: Real>(problem: &FilmProblem<'_, T>, co: &mut [T], free: &mut [u8]) {
    let grid = problem.grid;
    let nz = grid.n_z();
    for i in 0..grid.n_theta() {
        let next = grid.index(grid.next(i), 0);
        let prev = grid.index(grid.prev(i), 0);
        for j in 0..nz {
            let k = grid.index(i, j);
            let rec = &mut co[PER_NODE * k..PER_NODE * (k + 1)];
            rec.fill(T::zero());
            free[k] = u8::from(problem.condition(i, j) == NodeCondition::Free);
            let mut diag = T::zero();
            for_each_face(problem, i, j, |f| {
                diag += f.conductance;
                let face = if f.neighbour == next + j {
                    0
                } else if f.neighbour == prev + j {
                    1
                } else if f.neighbour + 1 == k {
                    2
                } else {
                    3
                };
                rec[slot::CONDUCTANCE + face] = f.conductance;
                if face < 2 {
                    rec[slot::COUETTE + face] = f.couette;
                }
            });
            (rec[slot::STORAGE_GAP], rec[slot::STORAGE_OLD]) = problem.storage(k, j);
            rec[slot::DIAG] = diag;
        }
    }
}

/// A free node's view of its neighbours in a sweep: the four neighbour
/// pressures (`next`, `prev`, `k − 1`, `k + 1`; 0 where absent) and the
/// Couette inflow `Σ_{f: Q_f < 0} Q_f θ_nb` from the upwind neighbours.
struct Neighbourhood<T> {
    /// Neighbour pressures in the order of the conductance slots.
    pressure: [T; 4],
    /// Couette inflow (non-positive).
    inflow: T,
}

/// The [`Neighbourhood`] of free node `k = base + j` of column `base`
/// (flat index of row 0), with columns `next`, `prev` (flat indices of row 0).
#[inline]
fn neighbourhood<T: Real>(
    rec: &[T],
    p: &[T],
    r: &[T],
    (k, j, nz): (usize, usize, usize),
    (next, prev): (usize, usize),
) -> Neighbourhood<T> {
    let p_low = if j > 0 { p[k - 1] } else { T::zero() };
    let p_high = if j + 1 < nz { p[k + 1] } else { T::zero() };
    neighbourhood_of(
        rec,
        [p[next + j], p[prev + j], p_low, p_high],
        [r[next + j], r[prev + j]],
    )
}

/// The [`Neighbourhood`] of a free node from its neighbour pressures (in the
/// order of the conductance slots) and the void fractions of its `next` and
/// `prev` neighbours.
#[inline]
fn neighbourhood_of<T: Real>(rec: &[T], pressure: [T; 4], r_nb: [T; 2]) -> Neighbourhood<T> {
    let cou = &rec[slot::COUETTE..slot::COUETTE + 2];
    let inflow = |q: T, r: T| {
        if q < T::zero() {
            q * (T::one() - r)
        } else {
            T::zero()
        }
    };
    Neighbourhood {
        pressure,
        inflow: inflow(cou[0], r_nb[0]) + inflow(cou[1], r_nb[1]),
    }
}

/// Residual `R_k(P_k, θ_k = 1)` of the pressurised trial of a free node at
/// its pressure `pk`, with the Poiseuille terms as differences
/// `C_f (P_k − P_nb)` like [`bigend_kernel::film::node_residual`], so that
/// it loses no digits to a large absolute pressure level (a supply pressure
/// far above the pressure variations). The terms of the neighbours a sweep
/// has just updated (previous column, row below) come last, off the critical
/// path of the sweep's dependency chain.
#[inline]
fn full_residual<T: Real>(rec: &[T], pk: T, nb: &Neighbourhood<T>) -> T {
    let cond = &rec[slot::CONDUCTANCE..slot::CONDUCTANCE + 4];
    cond[0] * (pk - nb.pressure[0])
        + cond[3] * (pk - nb.pressure[3])
        + outflow(rec)
        + full_storage(rec)
        + nb.inflow
        + cond[1] * (pk - nb.pressure[1])
        + cond[2] * (pk - nb.pressure[2])
}

/// Visits the columns of an `nt × nz` level in the Couette direction
/// (`forward`: increasing `θ`): `f(base, next, prev)` with the flat indices
/// of row 0 of a column and of its two neighbours (axial-fastest numbering,
/// like [`Grid::index`]).
#[inline]
fn for_each_column(nt: usize, nz: usize, forward: bool, mut f: impl FnMut(usize, usize, usize)) {
    for step in 0..nt {
        let i = if forward { step } else { nt - 1 - step };
        let (base, next, prev) = column(nt, nz, i);
        f(base, next, prev);
    }
}

/// Flat indices of row 0 of column `i` of an `nt × nz` level and of its two
/// neighbours (periodic).
#[inline]
fn column(nt: usize, nz: usize, i: usize) -> (usize, usize, usize) {
    let next = if i + 1 == nt { 0 } else { i + 1 };
    let prev = if i == 0 { nt - 1 } else { i - 1 };
    (i * nz, next * nz, prev * nz)
}

/// `1/(12 A_j)` of an inner and an edge row: the scales of the mass residual.
#[inline]
fn residual_scales<T: Real>(grid: &Grid<T>) -> [T; 2] {
    let inner = T::one() / (cst::<T>(12.0) * grid.d_theta() * grid.d_zeta());
    [inner, inner + inner]
}

/// One level of the discrete film: the fine grid, or a coarser one for the
/// nested start (module docs): `nt × nz` nodes and their coefficient
/// records.
#[derive(Clone, Copy)]
struct Level<'a, T> {
    /// Columns (periodic).
    nt: usize,
    /// Axial rows.
    nz: usize,
    /// Coefficient records, [`PER_NODE`] scalars per node.
    co: &'a [T],
    /// 1 for a free node, 0 for a Dirichlet node.
    free: &'a [u8],
    /// `1/(12 A)` of an inner and of an edge row.
    scales: [T; 2],
}

impl<T: Real> Level<'_, T> {
    /// Record of node `k`.
    #[inline]
    fn rec(&self, k: usize) -> &[T] {
        &self.co[PER_NODE * k..PER_NODE * (k + 1)]
    }

    /// Whether node `k` is free.
    #[inline]
    fn free(&self, k: usize) -> bool {
        self.free[k] != 0
    }

    /// `1/(12 A)` of row `j`.
    #[inline]
    fn scale(&self, j: usize) -> T {
        self.scales[usize::from(j == 0 || j + 1 == self.nz)]
    }
}

/// One point Gauss–Seidel/SOR sweep over the free nodes in the Couette
/// direction ([`Scheme::PointSor`]); with `ESTIMATE`, returns the in-sweep
/// residual estimate `max_k |R_k|/(12 A_k)`, each `R_k` taken just before
/// node `k` is updated (0 otherwise).
///
/// The pressurised trial is computed in residual form,
/// `P* = P_k − R_k(P_k, 1)/a_k` ([`full_residual`]).
fn sweep<T: Real, const ESTIMATE: bool>(
    level: &Level<'_, T>,
    forward: bool,
    omega: T,
    p: &mut [T],
    r: &mut [T],
) -> T {
    let nz = level.nz;
    let mut proxy = T::zero();
    for_each_column(level.nt, nz, forward, |base, next, prev| {
        for j in 0..nz {
            let k = base + j;
            let rec = level.rec(k);
            if !level.free(k) {
                continue;
            }
            let pk = p[k];
            let nb = neighbourhood(rec, p, r, (k, j, nz), (next, prev));
            let r_full = full_residual(rec, pk, &nb);
            if ESTIMATE {
                // R_k before the update (affine in θ_k with slope b_k).
                let res = (r_full - theta_coefficient(rec) * r[k]).abs();
                proxy = proxy.max(res * level.scale(j));
            }
            let step_full = r_full * (T::one() / diagonal(rec));
            if pk > step_full {
                // P* = P_k − R_k(P_k, 1)/a_k > 0: pressurised.
                p[k] = (pk - omega * step_full).max(T::zero());
                r[k] = T::zero();
            } else {
                p[k] = T::zero();
                let inv_b = inverse_or_zero(theta_coefficient(rec));
                if inv_b > T::zero() {
                    // R_k(0, θ) = b θ + c = 0.
                    let cond = &rec[slot::CONDUCTANCE..slot::CONDUCTANCE + 4];
                    let c = nb.inflow
                        - rec[slot::STORAGE_OLD]
                        - (cond[0] * nb.pressure[0]
                            + cond[1] * nb.pressure[1]
                            + cond[2] * nb.pressure[2]
                            + cond[3] * nb.pressure[3]);
                    let theta = (-c * inv_b).min(T::one()).max(T::zero());
                    r[k] = T::one() - theta;
                }
                // b = 0 (steady, no Couette outflow): R_k = c = 0 for any θ; keep r.
            }
        }
    });
    proxy
}

/// Trial states of the nodes of a line solve ([`line_sweep`]).
mod trial {
    /// A Dirichlet node: pressure and content fixed.
    pub const FIXED: u8 = 0;
    /// Pressurised: `θ = 1`, the pressure is unknown.
    pub const FULL: u8 = 1;
    /// Cavitated: `P = 0`, the content is unknown.
    pub const VOID: u8 = 2;
}

/// Passes of the active-set iteration of one line solve at most.
const LINE_PASSES: usize = 12;

/// Scratch scalars of a line solve per axial node: the residuals of the
/// pressurised trials, the pressures before the line solve, the pressure
/// changes and the Thomas coefficients.
const LINE_SCRATCH: usize = 4;

/// `a_k = Σ_f C_f` of a record.
#[inline]
fn diagonal<T: Real>(rec: &[T]) -> T {
    rec[slot::DIAG]
}

/// One axial-line node-switching sweep ([`Scheme::Multigrid`]): the columns
/// in the Couette direction, each axial line solved at once for the current
/// values of the neighbouring columns (module docs: a one-dimensional
/// complementarity problem by primal–dual active sets, every pass one
/// tridiagonal solve). With `ESTIMATE`, returns the in-sweep residual
/// estimate `max_k |R_k|/(12 A_k)` of the state before each line's update.
///
/// `line` is scratch of [`LINE_SCRATCH`]` · Nz` scalars, `state` of `Nz` flags.
fn line_sweep<T: Real, const ESTIMATE: bool>(
    level: &Level<'_, T>,
    forward: bool,
    (p, r): (&mut [T], &mut [T]),
    (line, state): (&mut [T], &mut [u8]),
) -> T {
    let nz = level.nz;
    let (r0, rest) = line.split_at_mut(nz);
    let (p0, rest) = rest.split_at_mut(nz);
    let (delta, thomas_c) = rest.split_at_mut(nz);
    let mut proxy = T::zero();
    // R_k(P + δ, θ_k = 1) of a line node from its residual at P.
    let shifted = |rec: &[T], r0: T, delta: &[T], j: usize| {
        let low = if j > 0 { delta[j - 1] } else { T::zero() };
        let high = if j + 1 < nz { delta[j + 1] } else { T::zero() };
        r0 + diagonal(rec) * delta[j]
            - rec[slot::CONDUCTANCE + 2] * low
            - rec[slot::CONDUCTANCE + 3] * high
    };
    // The row (l, d, u, f) of line node j in its trial state.
    let row = |state: u8, rec: &[T], r0: T, p0: T| match state {
        trial::FULL => (
            -rec[slot::CONDUCTANCE + 2],
            rec[slot::DIAG],
            -rec[slot::CONDUCTANCE + 3],
            -r0,
        ),
        trial::VOID => (T::zero(), T::one(), T::zero(), -p0),
        _ => (T::zero(), T::one(), T::zero(), T::zero()),
    };
    for_each_column(level.nt, nz, forward, |base, next, prev| {
        let col = &level.co[PER_NODE * base..PER_NODE * (base + nz)];
        // Residuals of the pressurised trials, trial states, and the
        // forward elimination of the first line solve, in one pass.
        let (mut c_prev, mut x_prev) = (T::zero(), T::zero());
        let (pc, pn, pp) = (
            &p[base..base + nz],
            &p[next..next + nz],
            &p[prev..prev + nz],
        );
        let (rc, rn, rp) = (
            &r[base..base + nz],
            &r[next..next + nz],
            &r[prev..prev + nz],
        );
        let free = &level.free[base..base + nz];
        for (j, (rec, &free)) in col.chunks_exact(PER_NODE).zip(free).enumerate() {
            let pk = pc[j];
            p0[j] = pk;
            let st = if free == 0 {
                r0[j] = T::zero();
                trial::FIXED
            } else {
                let p_low = if j > 0 { pc[j - 1] } else { T::zero() };
                let p_high = if j + 1 < nz { pc[j + 1] } else { T::zero() };
                let nb = neighbourhood_of(rec, [pn[j], pp[j], p_low, p_high], [rn[j], rp[j]]);
                let rf = full_residual(rec, pk, &nb);
                r0[j] = rf;
                if ESTIMATE {
                    let res = (rf - theta_coefficient(rec) * rc[j]).abs();
                    proxy = proxy.max(res * level.scale(j));
                }
                if rc[j] == T::zero() {
                    trial::FULL
                } else {
                    trial::VOID
                }
            };
            state[j] = st;
            let (l, d, u, f) = row(st, rec, r0[j], pk);
            let inv = T::one() / (d - l * c_prev);
            c_prev = u * inv;
            x_prev = (f - l * x_prev) * inv;
            thomas_c[j] = c_prev;
            delta[j] = x_prev;
        }
        for j in (0..nz - 1).rev() {
            let next_delta = delta[j + 1];
            delta[j] -= thomas_c[j] * next_delta;
        }
        for pass in 1..=LINE_PASSES {
            if pass > 1 {
                thomas(
                    |j| {
                        row(
                            state[j],
                            &col[PER_NODE * j..PER_NODE * (j + 1)],
                            r0[j],
                            p0[j],
                        )
                    },
                    thomas_c,
                    delta,
                );
            }
            // Test the switching conditions and write the line; a node that
            // switches is written after the next pass (or, after the last
            // pass, in the admissible state P = 0, θ = 1).
            let last = pass == LINE_PASSES;
            let mut switched = false;
            let (pc, rc) = (&mut p[base..base + nz], &mut r[base..base + nz]);
            for (j, ((st, rec), (pk, rk))) in state[..nz]
                .iter_mut()
                .zip(col.chunks_exact(PER_NODE))
                .zip(pc.iter_mut().zip(rc.iter_mut()))
                .enumerate()
            {
                match *st {
                    trial::FULL => {
                        let pn = p0[j] + delta[j];
                        if pn > T::zero() {
                            *pk = pn;
                            *rk = T::zero();
                        } else {
                            *st = trial::VOID;
                            switched = true;
                            if last {
                                *pk = T::zero();
                                *rk = T::zero();
                            }
                        }
                    }
                    trial::VOID => {
                        let w = shifted(rec, r0[j], delta, j);
                        if w < T::zero() {
                            *st = trial::FULL;
                            switched = true;
                        }
                        if w >= T::zero() || last {
                            // R_k(0, θ) = R_k(0, 1) − b (1 − θ) = 0.
                            *pk = T::zero();
                            let inv_b = inverse_or_zero(theta_coefficient(rec));
                            if inv_b > T::zero() {
                                *rk = (w * inv_b).min(T::one()).max(T::zero());
                            }
                            // b = 0 (steady, no Couette outflow): R_k = c = 0 for any θ; keep r.
                        }
                    }
                    _ => {}
                }
            }
            if !switched {
                break;
            }
        }
    });
    proxy
}

/// Scratch of the coarse-grid correction: the operators, corrections and
/// right-hand sides of all coarse levels, and the line scratch, in
/// [`Real::Narrow`] (module docs, "Coarse-grid correction").
struct CoarseLevels<'a, T: Real> {
    /// 9-point operators of the coarse levels, level after level.
    operators: &'a mut [T::Narrow],
    /// Corrections of the coarse levels.
    corrections: &'a mut [T::Narrow],
    /// Right-hand sides of the coarse levels.
    rhs: &'a mut [T::Narrow],
    /// Line scratch, `2 Nz` scalars.
    scratch: &'a mut [T::Narrow],
    /// Per node of the current level: 1 in `S` at the last correction, 0
    /// free and not in `S`, [`HELD`] for a Dirichlet node.
    membership: &'a mut [u8],
    /// Whether the operators have been built for the current level.
    built: bool,
    /// Membership changes since the operators were built.
    stale: usize,
}

/// Membership flag of a Dirichlet node ([`CoarseLevels::membership`]).
const HELD: u8 = 2;

impl<T: Real> CoarseLevels<'_, T> {
    /// Prepares the correction for `level`: every free node outside `S`,
    /// Dirichlet nodes held, operators to be built.
    fn reset(&mut self, level: &Level<'_, T>) {
        for (k, flag) in self.membership[..level.nt * level.nz]
            .iter_mut()
            .enumerate()
        {
            *flag = if level.free(k) { 0 } else { HELD };
        }
        self.built = false;
        self.stale = 0;
    }
}

/// The coarse operators are rebuilt once more than this fraction (its
/// inverse) of the pressurised nodes have changed state since the last build.
const STALE_FRACTION: usize = 32;

/// Narrow scalars of the coarse-grid correction of a grid: for every coarse
/// node its record, correction and right-hand side, and the line scratch.
fn coarse_memory(nt: usize, nz: usize) -> usize {
    (multigrid::RECORD + 2) * multigrid::coarse_column_total(nt) * nz + 2 * nz
}

/// A level is given a coarser level for the nested start while it has an
/// even number of columns and the coarser one would have at least this many.
const NESTED_MIN_COLUMNS: usize = 12;

/// Cycles on every coarser level of the nested start.
const NESTED_CYCLES: usize = 2;

/// Columns of all coarser levels of the nested start of a grid of `nt` columns.
fn nested_column_total(nt: usize) -> usize {
    let mut n = nt;
    let mut total = 0;
    while n.is_multiple_of(2) && n / 2 >= NESTED_MIN_COLUMNS {
        n /= 2;
        total += n;
    }
    total
}

/// Coarse-grid correction of the pressure on the pressurised nodes `S`
/// (free, `θ = 1`, `P > 0`): one V-cycle on the coarse levels for
/// `A_SS δ = −R_S` (the Poiseuille operator of the free nodes with every node
/// outside `S` held), then `P ← max(P + δ, 0)` on `S` (module docs). The
/// coarse operators are rebuilt only when `S` has changed since the last
/// build.
fn correct<T: Real>(level: &Level<'_, T>, p: &mut [T], r: &[T], mg: &mut CoarseLevels<'_, T>) {
    use multigrid::{STENCIL, entry};
    let (nt, nz) = (level.nt, level.nz);
    let nc = multigrid::coarse_columns(nt);
    // Update the membership flags; count the changes since the last build.
    let (mut members, mut flips) = (0usize, 0usize);
    for ((flag, pk), rk) in mg.membership[..nt * nz].iter_mut().zip(&*p).zip(r) {
        if *flag == HELD {
            continue;
        }
        let member = u8::from(*rk == T::zero() && *pk > T::zero());
        flips += usize::from(*flag != member);
        members += usize::from(member);
        *flag = member;
    }
    mg.stale += flips;
    let changed = !mg.built || mg.stale * STALE_FRACTION > members;
    if changed {
        mg.stale = 0;
        mg.built = true;
    }
    let in_s = &mg.membership[..nt * nz];
    let p_ro = &*p;
    if changed {
        multigrid::galerkin(
            nt,
            nz,
            |i, j| {
                let (base, next, prev) = column(nt, nz, i);
                let k = base + j;
                let mut s = [T::zero().narrow(); STENCIL];
                if in_s[k] != 1 {
                    return s;
                }
                let rec = level.rec(k);
                let cond = &rec[slot::CONDUCTANCE..slot::CONDUCTANCE + 4];
                s[entry(0, 0)] = diagonal(rec).narrow();
                let links = [
                    (next + j, entry(1, 0), true),
                    (prev + j, entry(-1, 0), true),
                    (k.wrapping_sub(1), entry(0, -1), j > 0),
                    (k + 1, entry(0, 1), j + 1 < nz),
                ];
                for (c, (nb, e, present)) in cond.iter().zip(links) {
                    if present && in_s[nb] == 1 {
                        s[e] = -c.narrow();
                    }
                }
                s
            },
            mg.operators,
        );
        multigrid::build_hierarchy(nc, nz, mg.operators);
    }
    multigrid::restrict(
        (nt, nz),
        |i, values| {
            let (base, next, prev) = column(nt, nz, i);
            for (j, v) in values.iter_mut().enumerate() {
                let k = base + j;
                *v = if in_s[k] != 1 {
                    T::zero().narrow()
                } else {
                    let rec = level.rec(k);
                    let nb = neighbourhood(rec, p_ro, r, (k, j, nz), (next, prev));
                    (-full_residual(rec, p_ro[k], &nb)).narrow()
                };
            }
        },
        mg.rhs,
        mg.scratch,
    );
    multigrid::v_cycle((nc, nz), mg.operators, mg.corrections, mg.rhs, mg.scratch);
    multigrid::prolong(nt, nz, mg.corrections, |i, j, v| {
        let k = i * nz + j;
        if in_s[k] == 1 {
            p[k] = (p[k] + T::widen(v)).max(T::zero());
        }
    });
}

/// Multigrid cycles after which a solve not yet converged continues with
/// point SOR sweeps (module docs).
const MAX_CYCLES: u32 = 100;

/// Fine-level line sweeps per multigrid cycle ([`cycle`]).
const SWEEPS_PER_CYCLE: u32 = 3;

/// Scratch of a multigrid solve: the coarse-grid correction and the line
/// solves.
struct MultigridScratch<'a, T: Real> {
    /// Coarse levels of the pressure correction.
    levels: CoarseLevels<'a, T>,
    /// Line-solve scalars, [`LINE_SCRATCH`]` · Nz`.
    line: &'a mut [T],
    /// Line-solve trial states, `Nz`.
    state: &'a mut [u8],
}

/// One multigrid cycle on `level`: a line sweep, the coarse-grid correction
/// and a second line sweep, whose in-sweep residual estimate is returned
/// with `ESTIMATE` (0 otherwise).
fn cycle<T: Real, const ESTIMATE: bool>(
    level: &Level<'_, T>,
    forward: bool,
    (p, r): (&mut [T], &mut [T]),
    mg: &mut MultigridScratch<'_, T>,
) -> T {
    line_sweep::<T, false>(level, forward, (p, r), (mg.line, mg.state));
    line_sweep::<T, false>(level, forward, (p, r), (mg.line, mg.state));
    correct(level, p, r, &mut mg.levels);
    line_sweep::<T, ESTIMATE>(level, forward, (p, r), (mg.line, mg.state))
}

/// Writes the records of the coarser level of `fine` (every other column,
/// the same rows) into `coarse`: a rediscretisation on the doubled
/// circumferential spacing from the fine records (module docs), and its
/// free-node flags into `free`. `fine.nt` must be even.
fn coarsen_records<T: Real>(fine: &Level<'_, T>, coarse: &mut [T], free: &mut [u8]) {
    let (nt, nz) = (fine.nt, fine.nz);
    let half: T = cst(0.5);
    // Series conductance of two faces.
    let series = |a: T, b: T| {
        if a + b > T::zero() {
            a * b / (a + b)
        } else {
            T::zero()
        }
    };
    for ci in 0..nt / 2 {
        let (i, _, _) = column(nt, nz, 2 * ci);
        let (_, next, prev) = column(nt, nz, 2 * ci);
        for j in 0..nz {
            let (own, up, down) = (fine.rec(i + j), fine.rec(next + j), fine.rec(prev + j));
            let rec = &mut coarse[PER_NODE * (ci * nz + j)..PER_NODE * (ci * nz + j + 1)];
            rec.fill(T::zero());
            free[ci * nz + j] = fine.free[i + j];
            let cd = slot::CONDUCTANCE;
            let cu = slot::COUETTE;
            rec[cd] = series(own[cd], up[cd]);
            rec[cd + 1] = series(own[cd + 1], down[cd + 1]);
            for face in [cd + 2, cd + 3] {
                rec[face] = own[face] + half * (up[face] + down[face]);
            }
            rec[cu] = half * (own[cu] + up[cu]);
            rec[cu + 1] = half * (own[cu + 1] + down[cu + 1]);
            for s in [slot::STORAGE_GAP, slot::STORAGE_OLD] {
                rec[s] = own[s] + half * (up[s] + down[s]);
            }
            rec[slot::DIAG] = (rec[cd] + rec[cd + 1]) + (rec[cd + 2] + rec[cd + 3]);
        }
    }
}

/// Nested start (module docs): solves the coarser levels of `level` from the
/// coarsest up, [`NESTED_CYCLES`] cycles each, and interpolates the result to
/// the free nodes of `level` as its initial state. `memory` holds the
/// records and fields of the coarser levels, [`nested_column_total`] columns
/// of `PER_NODE + 2` scalars per node, and `flags` their free-node flags,
/// one per node.
fn nested_start<T: Real>(
    level: &Level<'_, T>,
    forward: bool,
    (p, r): (&mut [T], &mut [T]),
    (memory, flags): (&mut [T], &mut [u8]),
    mg: &mut MultigridScratch<'_, T>,
) {
    let (nt, nz) = (level.nt, level.nz);
    if !nt.is_multiple_of(2) || nt / 2 < NESTED_MIN_COLUMNS {
        return;
    }
    let nc = nt / 2;
    let m = nc * nz;
    let (co, rest) = memory.split_at_mut(PER_NODE * m);
    let (pc, rest) = rest.split_at_mut(m);
    let (rc, rest) = rest.split_at_mut(m);
    let (free, rest_flags) = flags.split_at_mut(m);
    coarsen_records(level, co, free);
    let coarse = Level {
        nt: nc,
        nz,
        co: &*co,
        free: &*free,
        scales: level.scales.map(|s| s * cst(0.5)),
    };
    for (k, (pk, rk)) in pc.iter_mut().zip(rc.iter_mut()).enumerate() {
        // Coarse node k is fine node 2 k (whole columns): Dirichlet values carry over.
        *pk = if coarse.free(k) {
            T::zero()
        } else {
            p[k + (k / nz) * nz]
        };
        *rk = T::zero();
    }
    nested_start(&coarse, forward, (pc, rc), (rest, rest_flags), mg);
    mg.levels.reset(&coarse);
    for _ in 0..NESTED_CYCLES {
        cycle::<T, false>(&coarse, forward, (pc, rc), mg);
    }
    mg.levels.reset(level);
    let half: T = cst(0.5);
    for i in 0..nt {
        let (lo, hi) = (i / 2, (i + 1) % nt / 2);
        for j in 0..nz {
            let k = i * nz + j;
            if !level.free(k) {
                continue;
            }
            let (pk, rk) = if i.is_multiple_of(2) {
                (pc[lo * nz + j], rc[lo * nz + j])
            } else {
                (
                    half * (pc[lo * nz + j] + pc[hi * nz + j]),
                    half * (rc[lo * nz + j] + rc[hi * nz + j]),
                )
            };
            // An admissible state: P > 0 pressurised, else cavitated.
            if pk > T::zero() {
                p[k] = pk;
                r[k] = T::zero();
            } else {
                p[k] = T::zero();
                r[k] = rk.max(T::zero()).min(T::one());
            }
        }
    }
}

impl<T: Real> CavitationModel<T> for PTheta {
    const NAME: &'static str = "p-theta";
    // A cold solve builds its own coarser films (module docs): the bearing's
    // nested start would only repeat that at a prescribed position (3 more
    // fine sweeps at 96 × 24, +4 % instructions).
    const NESTED_POSITION_START: bool = false;

    fn memory(&self, grid: &Grid<T>) -> MemReq {
        let (nt, nz) = (grid.n_theta(), grid.n_z());
        let records = MemReq::reals(PER_NODE * grid.len()).and(MemReq::flags(grid.len()));
        match self.scheme {
            Scheme::PointSor => records,
            Scheme::Multigrid => {
                let nested = nested_column_total(nt) * nz;
                records
                    .and(MemReq::reals(
                        coarse_memory(nt, nz).div_ceil(T::NARROW_PER_REAL)
                            + LINE_SCRATCH * nz
                            + (PER_NODE + 2) * nested,
                    ))
                    .and(MemReq::flags(grid.len() + nz + nested))
            }
        }
    }

    fn solve(
        &self,
        problem: &FilmProblem<'_, T>,
        fields: &mut FilmFields<'_, T>,
        mut memory: Memory<'_, T>,
    ) -> Result<FilmReport<T>, KernelError> {
        let grid = problem.grid;
        let (n, nt, nz) = (grid.len(), grid.n_theta(), grid.n_z());
        let (p, r) = prepare_fields(
            problem,
            fields,
            &memory,
            CavitationModel::<T>::memory(self, grid),
        )?;
        // Start from an admissible state: P ≥ 0, 0 ≤ r ≤ 1, P r = 0.
        for (pk, rk) in p.iter_mut().zip(r.iter_mut()) {
            *rk = rk.max(T::zero()).min(T::one());
            if *pk > T::zero() {
                *rk = T::zero();
            } else {
                *pk = T::zero();
            }
        }
        // A cold start: no pressure at any free node (before the Dirichlet values).
        let cold = p.iter().all(|pk| *pk == T::zero());
        apply_dirichlet(problem, p, r);
        let co = memory.take_reals(PER_NODE * n)?;
        let free = memory.take_flags(n)?;
        fill_coefficients(problem, co, free);
        let level = Level {
            nt,
            nz,
            co: &*co,
            free: &*free,
            scales: residual_scales(grid),
        };
        // A bad fixed factor is reported before any work.
        if self.scheme == Scheme::PointSor {
            self.omega(grid, nt, None)?;
        }
        let forward = problem.speed >= T::zero();
        let tol = problem.settings.tolerance;
        let limit = SWEEPS_PER_ITERATION.saturating_mul(problem.settings.max_iterations);
        let mut sweeps = 0u32;
        let mut multigrid = match self.scheme {
            Scheme::PointSor => None,
            Scheme::Multigrid => {
                let coarse = multigrid::coarse_column_total(nt) * nz;
                let narrow =
                    memory.take_reals(coarse_memory(nt, nz).div_ceil(T::NARROW_PER_REAL))?;
                let (operators, rest) =
                    T::narrow_slice(narrow).split_at_mut(multigrid::RECORD * coarse);
                let (corrections, rest) = rest.split_at_mut(coarse);
                let (rhs, rest) = rest.split_at_mut(coarse);
                let mut mg = MultigridScratch {
                    levels: CoarseLevels {
                        operators,
                        corrections,
                        rhs,
                        scratch: &mut rest[..2 * nz],
                        membership: memory.take_flags(n)?,
                        built: false,
                        stale: 0,
                    },
                    line: memory.take_reals(LINE_SCRATCH * nz)?,
                    state: memory.take_flags(nz)?,
                };
                mg.levels.reset(&level);
                if cold {
                    let nodes = nested_column_total(nt) * nz;
                    let nested = memory.take_reals((PER_NODE + 2) * nodes)?;
                    let flags = memory.take_flags(nodes)?;
                    nested_start(&level, forward, (p, r), (nested, flags), &mut mg);
                }
                Some(mg)
            }
        };
        // Sweeps per unit of work: a cycle, or one SOR sweep. No unit is
        // started that would exceed the budget.
        let mut step = if multigrid.is_some() {
            SWEEPS_PER_CYCLE
        } else {
            1
        };
        let (mut cycles, mut last_mass) = (0u32, None);
        loop {
            let norms = residual_norms(problem, p, r, PairFunction::FischerBurmeister);
            let (mass, comp) = (norms.mass, norms.complementarity);
            if mass <= tol && comp <= tol {
                return Ok(FilmReport {
                    iterations: sweeps,
                    factorizations: 0,
                    krylov_iterations: 0,
                    mass_residual: mass,
                    complementarity_residual: comp,
                });
            }
            if sweeps + step > limit || !mass.is_finite() {
                return Err(KernelError::NotConverged {
                    solver: Solver::Film,
                    iterations: sweeps,
                    residual: to_f64(mass.max(comp)),
                });
            }
            // Multigrid that stalls or diverges hands over to point SOR (module docs).
            if multigrid.is_some()
                && (cycles >= MAX_CYCLES || last_mass.is_some_and(|last| mass > last))
            {
                multigrid = None;
                step = 1;
            }
            last_mass = Some(mass);
            // Batches of sweeps (or cycles) until the in-sweep residual
            // estimate says a full test is worth making (or PROXY_BATCHES
            // batches have passed).
            for _ in 0..PROXY_BATCHES {
                let proxy = if let Some(mg) = &mut multigrid {
                    sweeps += SWEEPS_PER_CYCLE;
                    cycles += 1;
                    cycle::<T, true>(&level, forward, (p, r), mg)
                } else {
                    let (m_theta, m_zeta) = pressurised_extent(grid, level.free, r);
                    let omega = self.omega(grid, m_theta, m_zeta)?;
                    let batch = self.check_interval.max(1).min(limit - sweeps);
                    for _ in 1..batch {
                        sweep::<T, false>(&level, forward, omega, p, r);
                    }
                    sweeps += batch;
                    // The last sweep of a batch is plain Gauss–Seidel (see the module docs).
                    sweep::<T, true>(&level, forward, T::one(), p, r)
                };
                if proxy <= cst::<T>(PROXY_FACTOR) * tol
                    || sweeps + step > limit
                    || !proxy.is_finite()
                {
                    break;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Complementarity;
    use bigend_kernel::film::{PairFunction, SolverSettings, TimeTerm, residual_norms};
    use bigend_kernel::supply::{SupplyRegion, SupplyShape};

    const NT: usize = 24;
    const NZ: usize = 5;
    const N: usize = NT * NZ;

    fn groove(pressure: f64) -> [SupplyRegion<f64>; 1] {
        [SupplyRegion {
            shape: SupplyShape::AxialGroove {
                angle: core::f64::consts::PI,
            },
            pressure,
        }]
    }

    /// Pressure, void fraction and report of a solve from a zero start.
    type Solved = ([f64; N], [f64; N], FilmReport<f64>);

    fn solve<C: CavitationModel<f64>>(
        model: &C,
        problem: &FilmProblem<'_, f64>,
    ) -> Result<Solved, KernelError> {
        let mut p = [0.0; N];
        let mut r = [0.0; N];
        let (mut reals, mut indices, mut flags) = ([0.0; 16384], [0usize; N], [0u8; 4 * N]);
        let need = model.memory(problem.grid);
        assert!(
            need.reals <= reals.len() && need.indices <= indices.len() && need.flags <= flags.len()
        );
        let report = model.solve(
            problem,
            &mut FilmFields {
                pressure: &mut p,
                void_fraction: &mut r,
            },
            Memory::new(&mut reals, &mut indices, &mut flags),
        )?;
        Ok((p, r, report))
    }

    #[test]
    fn matches_complementarity_and_mirrors_with_negative_speed() {
        let grid = Grid::<f64>::new(NT, NZ, 1.0, AxialBoundary::Ambient).unwrap();
        let mut gap = [0.0; N];
        for (k, h) in gap.iter_mut().enumerate() {
            *h = 1.0 - 0.6 * grid.theta(k / NZ).cos();
        }
        let supplies = groove(0.0);
        let problem = |speed| FilmProblem {
            grid: &grid,
            supplies: &supplies,
            ambient: 0.0,
            gap: &gap,
            speed,
            time: TimeTerm::Steady,
            settings: SolverSettings::default(),
            average_flow: None,
            face_cache: None,
            conditions: None,
        };
        let (p, r, report) = solve(&PTheta::default(), &problem(1.0)).unwrap();
        let (pc, rc, _) = solve(&Complementarity::new(), &problem(1.0)).unwrap();
        assert!(report.mass_residual <= 1e-10 && report.complementarity_residual == 0.0);
        assert!(r.iter().any(|v| *v > 0.1), "the film cavitates");
        for k in 0..N {
            assert!((p[k] - pc[k]).abs() < 1e-8 && (r[k] - rc[k]).abs() < 1e-8);
        }
        // Reversed rotation on the symmetric gap: the mirror image.
        let (pn, rn, _) = solve(&PTheta::default(), &problem(-1.0)).unwrap();
        for i in 0..NT {
            for j in 0..NZ {
                let (k, m) = (grid.index(i, j), grid.index((NT - i) % NT, j));
                assert!((pn[k] - p[m]).abs() < 1e-8 && (rn[k] - r[m]).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn standstill_steady_and_transient() {
        let grid = Grid::new(NT, NZ, 1.0, AxialBoundary::Sealed).unwrap();
        let gap = [0.8; N];
        let supplies = groove(2.0);
        let mut problem = FilmProblem {
            grid: &grid,
            supplies: &supplies,
            ambient: 0.0,
            gap: &gap,
            speed: 0.0,
            time: TimeTerm::Steady,
            settings: SolverSettings::default(),
            average_flow: None,
            face_cache: None,
            conditions: None,
        };
        // No flow at all: the supply pressure everywhere (b_k = 0 nodes included).
        let (p, r, _) = solve(&PTheta::default(), &problem).unwrap();
        // The mass tolerance 1e-10 leaves a pressure error of a few 1e-9 on
        // this sealed ring (its smoothest mode is weakly damped).
        assert!(p.iter().all(|v| (v - 2.0).abs() < 1e-8) && r.iter().all(|v| *v == 0.0));
        // A gap opening fast from 0.8 to 0.9 drains the film far from the groove.
        let content = [0.9; N];
        let opened = [1.0; N];
        problem.gap = &opened;
        problem.time = TimeTerm::backward_euler(1e-3, &content);
        let (p, r, _) = solve(&PTheta::default(), &problem).unwrap();
        let (pc, rc, _) = solve(&Complementarity::new(), &problem).unwrap();
        assert!(r.iter().any(|v| *v > 0.05), "a cavity opens");
        let norms = residual_norms(&problem, &p, &r, PairFunction::FischerBurmeister);
        let (mass, comp) = (norms.mass, norms.complementarity);
        assert!(mass <= 1e-10 && comp <= 1e-10);
        for k in 0..N {
            assert!((p[k] - pc[k]).abs() < 1e-8 && (r[k] - rc[k]).abs() < 1e-8);
        }
    }

    #[test]
    fn settings_and_errors() {
        let grid = Grid::new(NT, NZ, 1.0, AxialBoundary::Ambient).unwrap();
        let gap = [1.0; N];
        let supplies = groove(1.0);
        let mut problem = FilmProblem {
            grid: &grid,
            supplies: &supplies,
            ambient: 0.0,
            gap: &gap,
            speed: 1.0,
            time: TimeTerm::Steady,
            settings: SolverSettings::default(),
            average_flow: None,
            face_cache: None,
            conditions: None,
        };
        let bad = PTheta {
            scheme: Scheme::PointSor,
            relaxation: Relaxation::Fixed(2.0),
            ..PTheta::default()
        };
        assert_eq!(
            solve(&bad, &problem).err(),
            Some(KernelError::InvalidInput {
                field: InputField::SolverSettings
            })
        );
        let fixed = PTheta {
            scheme: Scheme::PointSor,
            relaxation: Relaxation::Fixed(1.5),
            check_interval: 0,
        };
        assert!(solve(&fixed, &problem).is_ok());
        let mut p = [0.0; N];
        let mut r = [0.0; N];
        let mut short = [0.0; 10];
        assert!(matches!(
            PTheta::default().solve(
                &problem,
                &mut FilmFields {
                    pressure: &mut p,
                    void_fraction: &mut r,
                },
                Memory::new(&mut short, &mut [], &mut []),
            ),
            Err(KernelError::BufferTooSmall { .. })
        ));
        // One iteration unit buys SWEEPS_PER_ITERATION sweeps, not enough for
        // 1e-300: SOR uses them all, and so does multigrid, which hands over
        // to SOR after MAX_CYCLES cycles.
        problem.settings.tolerance = 1e-300;
        problem.settings.max_iterations = 1;
        let sor = PTheta {
            scheme: Scheme::PointSor,
            ..PTheta::default()
        };
        for model in [sor, PTheta::default()] {
            assert!(matches!(
                solve(&model, &problem),
                Err(KernelError::NotConverged {
                    solver: Solver::Film,
                    iterations: SWEEPS_PER_ITERATION,
                    ..
                })
            ));
        }
    }
}
