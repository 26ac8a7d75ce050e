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
//! **Sweeps.** Nodes are visited column by column in the direction of the
//! Couette flow (increasing `θ` for `Ω ≥ 0`, decreasing for `Ω < 0`), axial
//! rows in order within a column. In the cavitated zone the equation is pure
//! transport of `θ H`, and the upwind neighbour has already been updated, so
//! the film content is carried round the whole ring in one sweep. Dirichlet
//! nodes are written once with [`bigend_kernel::film::apply_dirichlet`]. The
//! face coefficients (and `1/a_k`, `1/b_k`) are computed once per solve with
//! [`bigend_kernel::film::for_each_face`] into the scratch slice
//! (13 scalars per node).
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
//! **Convergence** is decided with [`bigend_kernel::film::residual_norms`],
//! the measure the complementarity model reports: `max_k |R_k|/(12 A_k)` and
//! `max_k |φ_FB(P_k, r_k)|` both below
//! [`bigend_kernel::film::SolverSettings::tolerance`]. That test costs about
//! two sweeps, so it is made once before the first sweep (a converged warm
//! start costs nothing) and then only when the residual estimate of the
//! closing Gauss–Seidel sweep of a batch (`max_k |R_k|/(12 A_k)` with each
//! `R_k` taken just before node `k` is updated, free to compute) is below ten
//! times the tolerance, or after eight batches without a test. A batch is
//! [`PTheta::check_interval`] sweeps (10 by default).
//!
//! **Iteration limit.** Relaxation needs far more sweeps than Newton needs
//! iterations, so [`bigend_kernel::film::SolverSettings::max_iterations`] (a
//! Newton count, 200 by default) is read as a budget of
//! [`SWEEPS_PER_ITERATION`] sweeps each: at most
//! `SWEEPS_PER_ITERATION · max_iterations` sweeps (200 000 by default), after
//! which [`KernelError::NotConverged`] reports the sweeps done.
//! [`FilmReport::iterations`] counts sweeps.

use bigend_kernel::Real;
use bigend_kernel::error::{InputField, KernelError, Solver};
use bigend_kernel::film::{
    FilmFields, FilmProblem, FilmReport, apply_dirichlet, for_each_face, prepare_fields,
    residual_norms,
};
use bigend_kernel::grid::{AxialBoundary, Grid};
use bigend_kernel::memory::{MemReq, Memory};
use bigend_kernel::models::CavitationModel;
use bigend_kernel::scalar::{cst, from_usize, to_f64};
use bigend_kernel::supply::NodeCondition;

/// Sweeps allowed per unit of [`bigend_kernel::film::SolverSettings::max_iterations`].
pub const SWEEPS_PER_ITERATION: u32 = 1000;

/// Largest number of sweep batches between two full convergence tests.
const PROXY_BATCHES: u32 = 8;

/// A full convergence test is made once the in-sweep residual estimate is
/// below this multiple of the tolerance.
const PROXY_FACTOR: f64 = 10.0;

/// Scratch scalars per node (see [`slot`]): 4 conductances, 2 Couette
/// coefficients, `1/a_k`, the Couette outflow coefficient, `b_k`, `1/b_k`, the
/// two storage terms and the free-node flag.
const PER_NODE: usize = 13;

/// How the pressure over-relaxation factor `ω_p` is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Relaxation {
    /// Optimal SOR factor of the current pressurised region, re-estimated
    /// before every batch of sweeps (module docs).
    #[default]
    Auto,
    /// A fixed factor, `0 < ω_p < 2`.
    Fixed(f64),
}

/// Mass-conserving JFO film by Elrod–Adams p-θ relaxation sweeps (see the
/// module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PTheta {
    /// Pressure over-relaxation.
    pub relaxation: Relaxation,
    /// Sweeps per batch (at least 1): `ω_p` is re-estimated and the
    /// residual estimated once per batch.
    pub check_interval: u32,
}

impl Default for PTheta {
    fn default() -> Self {
        Self {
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
fn pressurised_extent<T: Real>(grid: &Grid<T>, co: &[T], r: &[T]) -> (usize, Option<usize>) {
    let (nt, nz) = (grid.n_theta(), grid.n_z());
    let active = |k: usize| co[PER_NODE * k + slot::FREE] != T::zero() && r[k] == T::zero();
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
    /// `1/a_k`, `a_k = Σ C_f`.
    pub const INV_DIAG: usize = 6;
    /// `Σ_{f: Q_f > 0} Q_f`: Couette outflow per unit `θ_k`.
    pub const OUTFLOW: usize = 7;
    /// `b_k`: coefficient of `θ_k` (Couette outflow plus `12 A_k H_k/Δτ`).
    pub const THETA_COEF: usize = 8;
    /// `1/b_k` (0 when `b_k = 0`).
    pub const INV_THETA_COEF: usize = 9;
    /// Storage term of a full node, `12 A_k (a₀ H_k − m_hist,k)/Δτ` (0 when steady).
    pub const STORAGE_FULL: usize = 10;
    /// `12 A_k m_hist,k/Δτ` (0 when steady).
    pub const STORAGE_OLD: usize = 11;
    /// 1 for a free node, 0 for a Dirichlet node.
    pub const FREE: usize = 12;
}

/// Fills the per-node coefficient records (`PER_NODE` scalars per node, node
/// after node) from the kernel's face discretisation.
fn fill_coefficients<T: Real>(problem: &FilmProblem<'_, T>, co: &mut [T]) {
    let grid = problem.grid;
    let nz = grid.n_z();
    for i in 0..grid.n_theta() {
        let next = grid.index(grid.next(i), 0);
        let prev = grid.index(grid.prev(i), 0);
        for j in 0..nz {
            let k = grid.index(i, j);
            let rec = &mut co[PER_NODE * k..PER_NODE * (k + 1)];
            rec.fill(T::zero());
            let free = problem.condition(i, j) == NodeCondition::Free;
            rec[slot::FREE] = if free { T::one() } else { T::zero() };
            let mut diag = T::zero();
            let mut out = T::zero();
            for_each_face(problem, i, j, |f| {
                diag += f.conductance;
                if f.node_is_upwind() {
                    out += f.couette;
                }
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
            let (s_gap, s_old) = problem.storage(k, j);
            let s_full = s_gap - s_old;
            let b = out + s_gap;
            rec[slot::INV_DIAG] = T::one() / diag;
            rec[slot::OUTFLOW] = out;
            rec[slot::THETA_COEF] = b;
            rec[slot::INV_THETA_COEF] = if b > T::zero() {
                T::one() / b
            } else {
                T::zero()
            };
            rec[slot::STORAGE_FULL] = s_full;
            rec[slot::STORAGE_OLD] = s_old;
        }
    }
}

/// One Gauss–Seidel sweep over the free nodes in the Couette direction; with
/// `ESTIMATE`, returns the in-sweep residual estimate `max_k |R_k|/(12 A_k)`,
/// each `R_k` taken just before node `k` is updated (0 otherwise).
///
/// The pressurised trial is computed in residual form,
/// `P* = P_k − R_k(P_k, 1)/a_k` with the Poiseuille terms as differences
/// `C_f (P_k − P_nb)` like [`bigend_kernel::film::node_residual`], so that the
/// update does not lose digits to a large absolute pressure level (a supply
/// pressure far above the pressure variations).
fn sweep<T: Real, const ESTIMATE: bool>(
    grid: &Grid<T>,
    co: &[T],
    forward: bool,
    omega: T,
    p: &mut [T],
    r: &mut [T],
) -> T {
    let nt = grid.n_theta();
    let nz = grid.n_z();
    let inv_scale_inner = T::one() / (cst::<T>(12.0) * grid.d_theta() * grid.d_zeta());
    let inv_scale_edge = inv_scale_inner + inv_scale_inner;
    let mut proxy = T::zero();
    for step in 0..nt {
        let i = if forward { step } else { nt - 1 - step };
        let next = grid.index(grid.next(i), 0);
        let prev = grid.index(grid.prev(i), 0);
        for j in 0..nz {
            let k = grid.index(i, j);
            let rec = &co[PER_NODE * k..PER_NODE * (k + 1)];
            if rec[slot::FREE] == T::zero() {
                continue;
            }
            let cond = &rec[slot::CONDUCTANCE..slot::CONDUCTANCE + 4];
            let cou = &rec[slot::COUETTE..slot::COUETTE + 2];
            let pk = p[k];
            let (p_next, p_prev) = (p[next + j], p[prev + j]);
            let p_low = if j > 0 { p[k - 1] } else { T::zero() };
            let p_high = if j + 1 < nz { p[k + 1] } else { T::zero() };
            // Couette inflow from upwind neighbours.
            let inflow_next = if cou[0] < T::zero() {
                cou[0] * (T::one() - r[next + j])
            } else {
                T::zero()
            };
            let inflow_prev = if cou[1] < T::zero() {
                cou[1] * (T::one() - r[prev + j])
            } else {
                T::zero()
            };
            let inflow = inflow_next + inflow_prev;
            // Residual of the pressurised trial θ_k = 1 at the current P_k. The
            // terms of the neighbours just updated (previous column, row below)
            // come last, off the critical path of the sweep's dependency chain.
            let r_full = cond[0] * (pk - p_next)
                + cond[3] * (pk - p_high)
                + rec[slot::OUTFLOW]
                + rec[slot::STORAGE_FULL]
                + inflow
                + cond[1] * (pk - p_prev)
                + cond[2] * (pk - p_low);
            if ESTIMATE {
                // R_k before the update (affine in θ_k with slope b_k).
                let inv_scale = if grid.is_edge_row(j) {
                    inv_scale_edge
                } else {
                    inv_scale_inner
                };
                proxy = proxy.max((r_full - rec[slot::THETA_COEF] * r[k]).abs() * inv_scale);
            }
            let step_full = r_full * rec[slot::INV_DIAG];
            if pk > step_full {
                // P* = P_k − R_k(P_k, 1)/a_k > 0: pressurised.
                p[k] = (pk - omega * step_full).max(T::zero());
                r[k] = T::zero();
            } else {
                p[k] = T::zero();
                let inv_b = rec[slot::INV_THETA_COEF];
                if inv_b > T::zero() {
                    // R_k(0, θ) = b θ + c = 0.
                    let c = inflow
                        - rec[slot::STORAGE_OLD]
                        - (cond[0] * p_next
                            + cond[1] * p_prev
                            + cond[2] * p_low
                            + cond[3] * p_high);
                    let theta = (-c * inv_b).min(T::one()).max(T::zero());
                    r[k] = T::one() - theta;
                }
                // b = 0 (steady, no Couette outflow): R_k = c = 0 for any θ; keep r.
            }
        }
    }
    proxy
}

impl<T: Real> CavitationModel<T> for PTheta {
    const NAME: &'static str = "p-theta";

    fn memory(&self, grid: &Grid<T>) -> MemReq {
        MemReq::reals(PER_NODE * grid.len())
    }

    fn solve(
        &self,
        problem: &FilmProblem<'_, T>,
        fields: &mut FilmFields<'_, T>,
        mut memory: Memory<'_, T>,
    ) -> Result<FilmReport<T>, KernelError> {
        let grid = problem.grid;
        let n = grid.len();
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
        apply_dirichlet(problem, p, r);
        let co = memory.take_reals(PER_NODE * n)?;
        fill_coefficients(problem, co);
        let co = &*co;
        let forward = problem.speed >= T::zero();
        let tol = problem.settings.tolerance;
        let limit = SWEEPS_PER_ITERATION.saturating_mul(problem.settings.max_iterations);
        let interval = self.check_interval.max(1);
        let mut sweeps = 0u32;
        // A bad fixed factor is reported before any work.
        self.omega(grid, grid.n_theta(), None)?;
        loop {
            let norms = residual_norms(problem, p, r);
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
            if sweeps >= limit || !mass.is_finite() {
                return Err(KernelError::NotConverged {
                    solver: Solver::Film,
                    iterations: sweeps,
                    residual: to_f64(mass.max(comp)),
                });
            }
            // Batches of sweeps until the in-sweep residual estimate says a
            // full test is worth making (or PROXY_BATCHES batches have passed).
            for _ in 0..PROXY_BATCHES {
                let (m_theta, m_zeta) = pressurised_extent(grid, co, r);
                let omega = self.omega(grid, m_theta, m_zeta)?;
                let batch = interval.min(limit - sweeps);
                for _ in 1..batch {
                    sweep::<T, false>(grid, co, forward, omega, p, r);
                }
                // The last sweep of a batch is plain Gauss–Seidel (see the module docs).
                let proxy = sweep::<T, true>(grid, co, forward, T::one(), p, r);
                sweeps += batch;
                if proxy <= cst::<T>(PROXY_FACTOR) * tol || sweeps >= limit || !proxy.is_finite() {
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
    use bigend_kernel::film::{SolverSettings, TimeTerm, residual_norms};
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
        let (mut reals, mut indices, mut flags) = ([0.0; 16384], [0usize; N], [0u8; 2 * N]);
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
        assert!(p.iter().all(|v| (v - 2.0).abs() < 1e-9) && r.iter().all(|v| *v == 0.0));
        // A gap opening fast from 0.8 to 0.9 drains the film far from the groove.
        let content = [0.9; N];
        let opened = [1.0; N];
        problem.gap = &opened;
        problem.time = TimeTerm::backward_euler(1e-3, &content);
        let (p, r, _) = solve(&PTheta::default(), &problem).unwrap();
        let (pc, rc, _) = solve(&Complementarity::new(), &problem).unwrap();
        assert!(r.iter().any(|v| *v > 0.05), "a cavity opens");
        let norms = residual_norms(&problem, &p, &r);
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
        // One iteration unit buys SWEEPS_PER_ITERATION sweeps, not enough for 1e-300.
        problem.settings.tolerance = 1e-300;
        problem.settings.max_iterations = 1;
        assert!(matches!(
            solve(&PTheta::default(), &problem),
            Err(KernelError::NotConverged {
                solver: Solver::Film,
                iterations: SWEEPS_PER_ITERATION,
                ..
            })
        ));
    }
}
