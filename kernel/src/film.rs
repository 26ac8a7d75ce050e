//! The dimensionless film problem and its finite-volume discretisation.
//!
//! Both cavitation formulations solve the same discrete mass balance; they
//! differ only in how they impose `P ≥ 0, r ≥ 0, P r = 0` and in the
//! algorithm. Per free node `k` (control volume of area `A_k`, see
//! [`crate::grid`]), with `θ_f = 1 − r` and `m_old` the liquid content
//! `θ_f H` of the previous time step:
//!
//! ```text
//! R_k = Σ_faces [ C_f (P_k − P_nb) + Q_f θ_up ] + 12 A_k (θ_f,k H_k − m_old,k)/Δτ = 0
//! ```
//!
//! * `C_f = H_f³ L_f / d_f`: Poiseuille conductance of the face, `H_f` the
//!   mean of the two node gaps, `L_f` the face length, `d_f` the node distance
//!   (circumferential faces: `L_f = Δζ w_j`, `d_f = Δθ`; axial faces:
//!   `L_f = Δθ`, `d_f = Δζ`).
//! * `Q_f = ±6 Ω H_f L_f`: Couette coefficient of a circumferential face,
//!   signed as an outflow from `k`; zero on axial faces. The film content is
//!   **upwinded**: `θ_up` is the content of the node the Couette flow comes
//!   from (`k` when `Q_f > 0`, the neighbour otherwise), while `H_f` is
//!   centred, so the scheme is second order in the full film and stable in the
//!   cavitated zone, where the equation is pure transport of `θ_f H`
//!   ([`CouetteScheme::Centred`], the default). [`CouetteScheme::Upwind`]
//!   takes the gap from the upwind node too, `Q_f = ±6 Ω H_up L_f`: the
//!   first-order scheme of classic p-θ codes.
//! * The steady problem drops the time term.
//!
//! **Average Reynolds** ([`AverageFlow`], Patir & Cheng with the Wu & Zheng
//! contact factor, [`crate::flow_factors`]): with `σ̃ = σ/c` and the film
//! parameter `H/σ̃`, the conductances carry the pressure flow factors
//! (`φ_x(H_f/σ̃)` circumferential, `φ_z(H_f/σ̃)` axial), the film content
//! is carried on the mean gap `H_T = φ_c(H/σ̃) H` (Couette and storage terms),
//! and the shear-flow term `(U/2) σ ∂x φ_s` adds `6 Ω σ̃ φ_s(H_f/σ̃) L_f` to the
//! Couette coefficient. That term is scaled by the upwind film content like
//! the Couette term (`PHYSICS.md` writes it unscaled; in the full film the two
//! agree, and in a cavity no more liquid can be carried than is there). As
//! `σ̃ → 0`, `φ_x, φ_z, φ_c → 1` and `φ_s → 0`: the smooth film.
//!
//! `R_k` is 12 times the net dimensionless volume outflow of the control
//! volume; a dimensional flow is `c ω_ref R² · F/12` in m³/s. Dirichlet nodes
//! (axial edges, supply regions: [`crate::supply`]) hold `P` fixed and
//! `θ_f = 1`; the flows across faces between free and Dirichlet nodes are the
//! boundary flows ([`BoundaryFlows`]), so the liquid volume of the free nodes
//! changes by exactly their net inflow (discrete conservation).
//!
//! The residual's derivative in the gap, `∂R/∂H`, for the border columns of
//! a coupled Newton step: [`residual_gap_derivative`] (a journal move) and
//! [`fill_gap_operator`] (any change of the gap, such as modal amplitudes).

use crate::error::{InputField, KernelError, check_len};
use crate::flow_factors::{FlowFactors, dphi_c, phi_c};
use crate::grid::Grid;
use crate::memory::{MemReq, Memory};
use crate::scalar::{Real, all_finite, cst};
use crate::supply::{NodeCondition, SupplyRegion, for_each_node_condition, node_condition};

/// Time discretisation of the film equation.
///
/// A transient step writes the rate of the liquid content `m = θ_f H_T` as
/// one backward-differentiation formula,
///
/// ```text
/// ∂m/∂τ ≈ (a₀ m − m_hist)/Δτ,
/// ```
///
/// with the lead coefficient `a₀` and the history `m_hist` (a combination of
/// earlier contents) prepared by the caller: backward Euler `a₀ = 1`,
/// `m_hist = m_n`; BDF2 with step ratio `ω = Δτ_n/Δτ_{n−1}`
/// `a₀ = (1 + 2ω)/(1 + ω)`, `m_hist = (1 + ω) m_n − ω²/(1 + ω) m_{n−1}`
/// ([`crate::stepper::Integrator`]). The storage term of node `k` is then
/// `12 A_k (a₀ θ_k H_T,k − m_hist,k)/Δτ` ([`FilmProblem::storage`]), the one
/// place every formulation takes it from.
#[derive(Debug, Clone, Copy)]
pub enum TimeTerm<'a, T> {
    /// Steady state: no storage term.
    Steady,
    /// One implicit step of dimensionless length `dt = ω_ref Δt`.
    Transient {
        /// Dimensionless step `ω_ref Δt` (positive).
        dt: T,
        /// Lead coefficient `a₀` of the new content (positive).
        lead: T,
        /// History `m_hist` at every node (see the type docs).
        history: &'a [T],
    },
}

impl<'a, T: Real> TimeTerm<'a, T> {
    /// One backward-Euler step of dimensionless length `dt` from the liquid
    /// content `θ_f H_T` per node of the previous step.
    pub fn backward_euler(dt: T, content_old: &'a [T]) -> Self {
        Self::Transient {
            dt,
            lead: T::one(),
            history: content_old,
        }
    }
}

/// Discretisation of the Couette (sliding) flux `Q_f θ_up` on a circumferential face.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CouetteScheme {
    /// Film content upwinded, gap centred (`H_f` = mean of the two nodes):
    /// second order in the full film. The default.
    #[default]
    Centred,
    /// Film content and gap both from the upwind node, `(θ_f H)_up`: the
    /// first-order scheme of Elrod (1981) and Ausas et al. (2007, 2009), as in
    /// classic p-θ codes. Offered for method comparison.
    Upwind,
}

/// Convergence and discretisation settings of a film solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings<T> {
    /// Tolerance on both the scaled mass residual ([`FilmReport::mass_residual`])
    /// and the complementarity residual.
    pub tolerance: T,
    /// Iteration limit: Newton iterations for Newton-type models; relaxation
    /// models allow a documented number of sweeps per unit (p-θ: 1000).
    pub max_iterations: u32,
    /// Relative tolerance of the load balance ([`crate::bearing::Bearing::solve_load`]):
    /// `|W(e) − W_target| ≤ load_tolerance |W_target|`, but never tighter than
    /// the film's own precision, `10 · tolerance · p_ref L D`.
    pub load_tolerance: T,
    /// Discretisation of the Couette flux.
    pub couette: CouetteScheme,
    /// How a prescribed load is balanced ([`crate::coupled`]).
    pub load_balance: LoadBalance,
    /// Tolerance of the elastic iteration ([`crate::elastic`]) on
    /// `max |C f − δ| / c`, the gap the deflection is still off by. Not the
    /// film tolerance: a film solved to a mass residual `tol` knows its
    /// pressures only to about `κ tol` (κ the condition of the discrete
    /// Reynolds operator, 10³–10⁵ on working grids), and the deflection
    /// inherits that floor (seen at 1–2e-10 of c for a film at 1e-10).
    pub elastic_tolerance: T,
    /// How a modal compliance joins a prescribed-load solve ([`crate::elastic`]).
    pub elastic_coupling: ElasticCoupling,
}

/// How the amplitudes of a modal compliance are solved with the film.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ElasticCoupling {
    /// As border unknowns of the film's Newton system, next to the journal
    /// position, where the cavitation model solves such borders
    /// ([`crate::models::CavitationModel::WIDE_BORDER`]) and the load is
    /// prescribed; the partitioned iteration otherwise, and after a failed
    /// monolithic solve. The default.
    #[default]
    Monolithic,
    /// The partitioned iteration always: Newton on the amplitudes around
    /// whole film solves ([`crate::elastic`]), for method comparison.
    Partitioned,
}

/// How the journal position is found for a prescribed load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LoadBalance {
    /// One Newton system for film and journal position (bordered Jacobian,
    /// Schur complement) where the cavitation model has a Jacobian; models
    /// without one (p-θ) use [`LoadBalance::Outer`]. The default.
    #[default]
    Monolithic,
    /// An outer Newton iteration on the position around whole film solves
    /// (finite-difference Jacobian, warm starts), for method comparison.
    Outer,
}

impl<T: Real> Default for SolverSettings<T> {
    fn default() -> Self {
        Self {
            tolerance: cst(1e-10),
            max_iterations: 200,
            // The film tolerance 1e-10 leaves the load ~1e-10 precise at small
            // eccentricity but only ~1e-9 near the wall (ε ≈ 0.98).
            load_tolerance: cst(1e-9),
            couette: CouetteScheme::Centred,
            load_balance: LoadBalance::Monolithic,
            // A 1e-8 c gap error moves the film pressure by ~1e-8
            // relative: far below the discretisation error, above the floor.
            elastic_tolerance: cst(1e-8),
            elastic_coupling: ElasticCoupling::Monolithic,
        }
    }
}

impl<T: Real> SolverSettings<T> {
    /// Checks that the tolerances are positive and finite and the limit non-zero.
    ///
    /// # Errors
    /// [`InputField::SolverSettings`].
    pub fn validate(&self) -> Result<(), KernelError> {
        let positive = |t: T| t > T::zero() && t.is_finite();
        if positive(self.tolerance)
            && positive(self.load_tolerance)
            && positive(self.elastic_tolerance)
            && self.max_iterations > 0
        {
            Ok(())
        } else {
            Err(KernelError::InvalidInput {
                field: InputField::SolverSettings,
            })
        }
    }
}

/// Rough-surface data of the average Reynolds equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AverageFlow<T> {
    /// Composite RMS roughness over the clearance, `σ̃ = σ/c` (positive).
    pub sigma: T,
    /// Patir–Cheng flow factors.
    pub factors: FlowFactors<T>,
}

impl<T: Real> AverageFlow<T> {
    /// Mean gap `H_T = φ_c(H/σ̃) H` that carries the film content.
    #[inline]
    pub fn content_gap(&self, h: T) -> T {
        phi_c(h / self.sigma) * h
    }

    /// `dH_T/dH = φ_c(H/σ̃) + φ_c'(H/σ̃) H/σ̃`.
    #[inline]
    pub fn content_gap_slope(&self, h: T) -> T {
        let x = h / self.sigma;
        phi_c(x) + dphi_c(x) * x
    }
}

/// Everything a cavitation model needs for one film solve, dimensionless.
#[derive(Debug, Clone, Copy)]
pub struct FilmProblem<'a, T> {
    /// The grid.
    pub grid: &'a Grid<T>,
    /// Supply regions (Dirichlet, flooded).
    pub supplies: &'a [SupplyRegion<T>],
    /// Ambient pressure at the axial edges, dimensionless.
    pub ambient: T,
    /// Gap `H` at every node (positive).
    pub gap: &'a [T],
    /// Sum of surface speeds `Ω = U/(R ω_ref)` (sign gives the direction).
    pub speed: T,
    /// Steady or one transient step.
    pub time: TimeTerm<'a, T>,
    /// Convergence settings.
    pub settings: SolverSettings<T>,
    /// Average-Reynolds roughness data; `None` for smooth surfaces.
    pub average_flow: Option<AverageFlow<T>>,
    /// Precomputed face coefficients ([`fill_face_cache`]) for this gap,
    /// speed and settings; `None` computes them on the fly.
    pub face_cache: Option<&'a [T]>,
    /// Node conditions ([`fill_conditions`]) for these supplies; `None`
    /// scans the supplies at every lookup.
    pub conditions: Option<&'a [u8]>,
}

/// Node-mask code of a free node ([`fill_conditions`]).
pub const NODE_FREE: u8 = 0;
/// Node-mask code of an axial edge node.
pub const NODE_EDGE: u8 = 1;
/// Node-mask code of the first supply region; region `i` is `NODE_SUPPLY + i`.
pub const NODE_SUPPLY: u8 = 2;

/// Writes the condition of every node (free, edge, supply `i`) as a mask
/// code, once per set of supplies, so that residuals need not scan them.
///
/// # Errors
/// [`KernelError::BufferTooSmall`] if `out` is short.
pub fn fill_conditions<T: Real>(
    grid: &Grid<T>,
    supplies: &[SupplyRegion<T>],
    out: &mut [u8],
) -> Result<(), KernelError> {
    check_len("node conditions", out, grid.len())?;
    let mut result = Ok(());
    for_each_node_condition(grid, supplies, T::zero(), |k, condition| {
        out[k] = match condition {
            NodeCondition::Free => NODE_FREE,
            NodeCondition::Edge(_) => NODE_EDGE,
            NodeCondition::Supply { index, .. } => {
                match u8::try_from(index)
                    .ok()
                    .and_then(|i| NODE_SUPPLY.checked_add(i))
                {
                    Some(code) => code,
                    None => {
                        result = Err(KernelError::CapacityExceeded {
                            which: "supply regions in a node mask",
                            capacity: usize::from(u8::MAX - NODE_SUPPLY),
                        });
                        NODE_FREE
                    }
                }
            }
        };
    });
    result
}

impl<'a, T: Real> FilmProblem<'a, T> {
    /// Mean gap `H_T` at node `k` that carries the film content (`H` for smooth surfaces).
    #[inline]
    pub fn content_gap(&self, k: usize) -> T {
        content_gap(self.average_flow.as_ref(), self.gap[k])
    }

    /// Checks lengths and values of the problem data.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] for short fields; [`KernelError::InvalidInput`]
    /// for a non-finite speed or ambient pressure, a non-positive time step, or
    /// bad settings; [`KernelError::FilmCollapse`] for a non-positive gap.
    pub fn validate(&self) -> Result<(), KernelError> {
        let n = self.grid.len();
        check_len("gap", self.gap, n)?;
        if let Some(k) = self.gap[..n]
            .iter()
            .position(|h| !(*h > T::zero() && h.is_finite()))
        {
            return Err(KernelError::FilmCollapse { node: k });
        }
        if !self.speed.is_finite() {
            return Err(KernelError::InvalidInput {
                field: InputField::Speed,
            });
        }
        if !(self.ambient.is_finite() && self.ambient >= T::zero()) {
            return Err(KernelError::InvalidInput {
                field: InputField::AmbientPressure,
            });
        }
        if let Some(cache) = self.face_cache {
            check_len("face cache", cache, FACE_CACHE_PER_NODE * n)?;
        }
        if let TimeTerm::Transient { dt, lead, history } = self.time {
            let positive = |v: T| v > T::zero() && v.is_finite();
            if !(positive(dt) && positive(lead)) {
                return Err(KernelError::InvalidInput {
                    field: InputField::TimeStep,
                });
            }
            check_len("content history", history, n)?;
        }
        if let Some(mask) = self.conditions {
            check_len("node conditions", mask, n)?;
        }
        self.settings.validate()
    }

    /// Condition (free, edge, supply) of node `(i, j)`: from the node mask
    /// when it is set, else by scanning the supplies.
    #[inline]
    pub fn condition(&self, i: usize, j: usize) -> NodeCondition<T> {
        match self.conditions {
            Some(mask) => self.decode(mask[self.grid.index(i, j)]),
            None => self.scanned_condition(self.grid.index(i, j)),
        }
    }

    /// [`FilmProblem::condition`] of flat node `k`.
    #[inline]
    pub fn condition_at(&self, k: usize) -> NodeCondition<T> {
        match self.conditions {
            Some(mask) => self.decode(mask[k]),
            None => self.scanned_condition(k),
        }
    }

    /// The condition of flat node `k` by scanning the supplies: the path
    /// without a node mask, kept out of line so that the sweeps with one
    /// (every solve's) inline the mask lookup alone.
    #[cold]
    #[inline(never)]
    fn scanned_condition(&self, k: usize) -> NodeCondition<T> {
        let nz = self.grid.n_z();
        node_condition(self.grid, self.supplies, self.ambient, k / nz, k % nz)
    }

    /// The condition of node-mask code `code` ([`fill_conditions`]).
    #[inline]
    fn decode(&self, code: u8) -> NodeCondition<T> {
        match code {
            NODE_FREE => NodeCondition::Free,
            NODE_EDGE => NodeCondition::Edge(self.ambient),
            code => {
                let index = usize::from(code - NODE_SUPPLY);
                NodeCondition::Supply {
                    index,
                    pressure: self.supplies[index].pressure,
                }
            }
        }
    }

    /// Whether flat node `k` is free (an unknown): from the node mask when
    /// it is set, else by scanning the supplies.
    #[inline]
    pub fn is_free(&self, k: usize) -> bool {
        match self.conditions {
            Some(mask) => mask[k] == NODE_FREE,
            None => self.scanned_condition(k) == NodeCondition::Free,
        }
    }

    /// The storage term of node `k` (axial row `j`) as `(s_new, s_old)`:
    /// `12 A_k (a₀ θ_k H_T,k − m_hist,k)/Δτ = s_new θ_k − s_old` ([`TimeTerm`]);
    /// `(0, 0)` when steady.
    #[inline]
    pub fn storage(&self, k: usize, j: usize) -> (T, T) {
        self.storage_from(self.storage_factor(j), k)
    }

    /// [`FilmProblem::storage`] for a sweep over many nodes: its factor
    /// `12 A_j/Δτ` (a division) once for the inner rows and once for the
    /// edge rows instead of at every node.
    #[inline]
    pub fn storage_rows(&self) -> StorageRows<'_, 'a, T> {
        StorageRows {
            problem: self,
            // Row 1 is inner, row 0 an edge: `Nz ≥ 3`.
            factor: [self.storage_factor(1), self.storage_factor(0)],
        }
    }

    /// The factor `12 A_j/Δτ` of row `j`'s storage term (0 when steady).
    #[inline]
    fn storage_factor(&self, j: usize) -> T {
        match self.time {
            TimeTerm::Steady => T::zero(),
            TimeTerm::Transient { dt, .. } => cst::<T>(12.0) * self.grid.area(j) / dt,
        }
    }

    /// The storage term of node `k` with the factor `s` of its row.
    #[inline]
    fn storage_from(&self, s: T, k: usize) -> (T, T) {
        match self.time {
            TimeTerm::Steady => (T::zero(), T::zero()),
            TimeTerm::Transient { lead, history, .. } => {
                (s * lead * self.content_gap(k), s * history[k])
            }
        }
    }
}

/// The storage terms of a problem with their row factors computed once
/// ([`FilmProblem::storage_rows`]).
#[derive(Debug, Clone, Copy)]
pub struct StorageRows<'p, 'a, T> {
    problem: &'p FilmProblem<'a, T>,
    /// The factors of the inner rows and of the edge rows.
    factor: [T; 2],
}

impl<T: Real> StorageRows<'_, '_, T> {
    /// [`FilmProblem::storage`] of node `k` in row `j`, the same values.
    #[inline]
    pub fn at(&self, k: usize, j: usize) -> (T, T) {
        let edge = usize::from(self.problem.grid.is_edge_row(j));
        self.problem.storage_from(self.factor[edge], k)
    }
}

/// Caller-owned film fields; on entry the initial guess, on exit the solution.
#[derive(Debug)]
pub struct FilmFields<'a, T> {
    /// Dimensionless pressure `P` per node.
    pub pressure: &'a mut [T],
    /// Void fraction `r = 1 − θ_f` per node.
    pub void_fraction: &'a mut [T],
}

/// What a film solve reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmReport<T> {
    /// Newton iterations (complementarity) or relaxation sweeps (p-θ).
    pub iterations: u32,
    /// Factorisations of a film Jacobian (0 for relaxation models).
    pub factorizations: u32,
    /// GMRES iterations on the Newton systems (0 when every system is
    /// solved directly, and for relaxation models).
    pub krylov_iterations: u32,
    /// Largest local mass imbalance `max_k |R_k| / (12 A_k)`, a rate of change of
    /// `H` in units of `ω_ref`.
    pub mass_residual: T,
    /// Largest violation of the pair condition, `max_k |φ(P_k, r_k)|` of the
    /// [`PairFunction`] the solve converged with (Fischer–Burmeister for
    /// relaxation models).
    pub complementarity_residual: T,
}

/// One face of a node's control volume.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Face<T> {
    /// Flat index of the neighbour across the face.
    pub neighbour: usize,
    /// Poiseuille conductance `C_f`.
    pub conductance: T,
    /// Couette coefficient `Q_f`, signed as an outflow from the node.
    pub couette: T,
}

impl<T: Real> Face<T> {
    /// Whether the Couette flow crosses from the node to the neighbour (then
    /// the node itself is upwind).
    #[inline]
    pub fn node_is_upwind(&self) -> bool {
        self.couette > T::zero()
    }

    /// Outflow `C_f (P_k − P_nb) + Q_f θ_up` across the face.
    #[inline]
    pub fn outflow(&self, p_node: T, p_nb: T, theta_node: T, theta_nb: T) -> T {
        let up = if self.node_is_upwind() {
            theta_node
        } else {
            theta_nb
        };
        self.conductance * (p_node - p_nb) + self.couette * up
    }
}

/// Mean gap of gap `h`: `φ_c(h/σ̃) h` with average flow, `h` without.
#[inline]
pub fn content_gap<T: Real>(average_flow: Option<&AverageFlow<T>>, h: T) -> T {
    average_flow.map_or(h, |a| a.content_gap(h))
}

/// `dH_T/dH` of [`content_gap`]: 1 without average flow.
#[inline]
fn content_gap_slope<T: Real>(average_flow: Option<&AverageFlow<T>>, h: T) -> T {
    average_flow.map_or(T::one(), |a| a.content_gap_slope(h))
}

/// Scalars per node in a face cache ([`fill_face_cache`]): conductance and
/// Couette coefficient of the `i + 1` and `i − 1` faces, conductance of the
/// `j − 1` and `j + 1` faces.
pub const FACE_CACHE_PER_NODE: usize = 6;

/// Calls `f` for each face of free node `(i, j)` of `problem` (2 circumferential, up to 2 axial).
///
/// Reads the coefficients from `problem.face_cache` when it is set, and
/// computes them otherwise ([`face_coefficients`]).
#[inline]
pub fn for_each_face<T: Real>(
    problem: &FilmProblem<'_, T>,
    i: usize,
    j: usize,
    f: impl FnMut(Face<T>),
) {
    faces_of(problem.grid, i, j, &node_faces(problem, i, j), f);
}

/// The [`FACE_CACHE_PER_NODE`] face coefficients of node `(i, j)` of
/// `problem`: from `problem.face_cache` when it is set, else computed
/// ([`face_coefficients`]).
#[inline]
pub fn node_faces<T: Real>(
    problem: &FilmProblem<'_, T>,
    i: usize,
    j: usize,
) -> [T; FACE_CACHE_PER_NODE] {
    let mut c = [T::zero(); FACE_CACHE_PER_NODE];
    match problem.face_cache {
        Some(cache) => {
            let k = problem.grid.index(i, j) * FACE_CACHE_PER_NODE;
            c.copy_from_slice(&cache[k..k + FACE_CACHE_PER_NODE]);
        }
        None => face_coefficients(problem, i, j, &mut c),
    }
    c
}

/// Calls `f` for each face of node `(i, j)` with its coefficients `c`
/// (the [`FACE_CACHE_PER_NODE`] of a face cache), in the order of
/// [`for_each_face`].
#[inline]
fn faces_of<T: Real>(grid: &Grid<T>, i: usize, j: usize, c: &[T], mut f: impl FnMut(Face<T>)) {
    let k = grid.index(i, j);
    f(Face {
        neighbour: grid.index(grid.next(i), j),
        conductance: c[0],
        couette: c[1],
    });
    f(Face {
        neighbour: grid.index(grid.prev(i), j),
        conductance: c[2],
        couette: c[3],
    });
    if j > 0 {
        f(Face {
            neighbour: k - 1,
            conductance: c[4],
            couette: T::zero(),
        });
    }
    if j + 1 < grid.n_z() {
        f(Face {
            neighbour: k + 1,
            conductance: c[5],
            couette: T::zero(),
        });
    }
}

/// Binds `$faces` to the [`FaceLaw`] of `$problem` (specialised to smooth
/// surfaces when it has no average-flow data) and evaluates `$body` with it.
macro_rules! with_face_law {
    ($problem:expr, |$faces:ident| $body:expr) => {
        match $problem.average_flow {
            None => {
                let $faces = FaceLaw::<_, false>::new($problem);
                $body
            }
            Some(_) => {
                let $faces = FaceLaw::<_, true>::new($problem);
                $body
            }
        }
    };
}

mod gap_derivative;
pub use gap_derivative::{
    GAP_SLOTS, add_gap_operator, apply_gap_operator, fill_gap_operator, residual_gap_derivative,
};

/// The [`FACE_CACHE_PER_NODE`] face coefficients of node `(i, j)` (see the
/// module docs for the scheme), written to `out`; absent axial faces get 0.
pub fn face_coefficients<T: Real>(problem: &FilmProblem<'_, T>, i: usize, j: usize, out: &mut [T]) {
    let grid = problem.grid;
    let k = grid.index(i, j);
    with_face_law!(problem, |faces| {
        for (slot, nb, sign) in [
            (0, grid.index(grid.next(i), j), T::one()),
            (2, grid.index(grid.prev(i), j), -T::one()),
        ] {
            let (c, hf) = faces.circumferential(k, nb, j);
            out[slot] = c;
            out[slot + 1] = faces.couette(k, nb, j, hf, sign);
        }
        out[4] = if j > 0 {
            faces.axial(k, k - 1)
        } else {
            T::zero()
        };
        out[5] = if j + 1 < grid.n_z() {
            faces.axial(k, k + 1)
        } else {
            T::zero()
        };
    });
}

/// The face coefficients of a problem, one face at a time: every face is
/// shared by two nodes, and both take its conductance from one call.
///
/// `ROUGH` tells whether the problem has average-flow data: without (smooth
/// surfaces, `ROUGH = false`) the flow factors are known to be 1 at compile
/// time, so the sweeps over the faces carry no test of them per face
/// ([`with_face_law`] picks the variant once per sweep).
struct FaceLaw<'p, 'a, T, const ROUGH: bool> {
    problem: &'p FilmProblem<'a, T>,
    d_theta: T,
    d_zeta: T,
    six_omega: T,
}

impl<'p, 'a, T: Real, const ROUGH: bool> FaceLaw<'p, 'a, T, ROUGH> {
    fn new(problem: &'p FilmProblem<'a, T>) -> Self {
        Self {
            problem,
            d_theta: problem.grid.d_theta(),
            d_zeta: problem.grid.d_zeta(),
            six_omega: cst::<T>(6.0) * problem.speed,
        }
    }

    /// The average-flow data: `None` on smooth surfaces.
    #[inline(always)]
    fn flow(&self) -> Option<&'p AverageFlow<T>> {
        if ROUGH {
            self.problem.average_flow.as_ref()
        } else {
            None
        }
    }

    /// The conductance `C_f` of the circumferential face between nodes `a`
    /// and `b` of axial row `j`, and the face gap `H_f`.
    #[inline]
    fn circumferential(&self, a: usize, b: usize, j: usize) -> (T, T) {
        let problem = self.problem;
        let hf = (problem.gap[a] + problem.gap[b]) * cst::<T>(0.5);
        let circ_len = self.d_zeta * problem.grid.row_weight(j);
        let phi = self
            .flow()
            .map_or(T::one(), |f| f.factors.phi_x(hf / f.sigma));
        (phi * hf * hf * hf * circ_len / self.d_theta, hf)
    }

    /// The Couette coefficient `Q_f` of that face seen from node `k`, whose
    /// neighbour across it is `nb`, signed as an outflow from `k`: `sign`
    /// is 1 when `nb` is the `i + 1` neighbour, −1 for `i − 1`.
    #[inline]
    fn couette(&self, k: usize, nb: usize, j: usize, hf: T, sign: T) -> T {
        let gap = self.problem.gap;
        self.couette_of(sign, hf, (gap[k], gap[nb]), self.problem.grid.row_weight(j))
    }

    /// [`Self::couette`] from the gaps `(H_k, H_nb)` of the two nodes and
    /// the axial weight `w` of their row.
    #[inline(always)]
    fn couette_of(&self, sign: T, hf: T, (gap_k, gap_nb): (T, T), w: T) -> T {
        let circ_len = self.d_zeta * w;
        let outflow = sign * self.six_omega;
        let h_couette = match self.problem.settings.couette {
            CouetteScheme::Centred => hf,
            CouetteScheme::Upwind if outflow > T::zero() => gap_k,
            CouetteScheme::Upwind => gap_nb,
        };
        let carried = match self.flow() {
            None => h_couette,
            Some(f) => f.content_gap(h_couette) + f.sigma * f.factors.phi_s(hf / f.sigma),
        };
        outflow * carried * circ_len
    }

    /// The conductance of the axial face between nodes `a` and `b`.
    #[inline]
    fn axial(&self, a: usize, b: usize) -> T {
        let problem = self.problem;
        let hf = (problem.gap[a] + problem.gap[b]) * cst::<T>(0.5);
        let phi = self
            .flow()
            .map_or(T::one(), |f| f.factors.phi_z(hf / f.sigma));
        phi * hf * hf * hf * self.d_theta / self.d_zeta
    }
}

/// Fills a face cache (`FACE_CACHE_PER_NODE` scalars per node) for `problem`,
/// to be set as its `face_cache`: the coefficients depend only on the gap,
/// speed and settings, so one pass serves a whole film solve. Each face is
/// computed once for both of its nodes (the values are those of
/// [`face_coefficients`]).
///
/// # Errors
/// [`KernelError::BufferTooSmall`] if `out` is short.
pub fn fill_face_cache<T: Real>(
    problem: &FilmProblem<'_, T>,
    out: &mut [T],
) -> Result<(), KernelError> {
    let grid = problem.grid;
    let (nt, nz) = (grid.n_theta(), grid.n_z());
    check_len("face cache", out, FACE_CACHE_PER_NODE * grid.len())?;
    with_face_law!(problem, |faces| {
        let slot = |k: usize, s: usize| k * FACE_CACHE_PER_NODE + s;
        for i in 0..nt {
            let next = grid.index(grid.next(i), 0);
            for j in 0..nz {
                let (k, nb) = (grid.index(i, j), next + j);
                let (c, hf) = faces.circumferential(k, nb, j);
                out[slot(k, 0)] = c;
                out[slot(k, 1)] = faces.couette(k, nb, j, hf, T::one());
                out[slot(nb, 2)] = c;
                out[slot(nb, 3)] = faces.couette(nb, k, j, hf, -T::one());
                if j + 1 < nz {
                    let c = faces.axial(k, k + 1);
                    out[slot(k, 5)] = c;
                    out[slot(k + 1, 4)] = c;
                } else {
                    out[slot(k, 5)] = T::zero();
                }
            }
            out[slot(grid.index(i, 0), 4)] = T::zero();
        }
        Ok(())
    })
}

/// Fischer–Burmeister function `φ_FB(a, b) = a + b − √(a² + b²)`: zero exactly
/// when `a ≥ 0`, `b ≥ 0`, `a b = 0`.
#[inline]
pub fn fischer_burmeister<T: Real>(a: T, b: T) -> T {
    a + b - (a * a + b * b).sqrt()
}

/// A function `φ(P, r)` whose zeros are exactly the pair conditions
/// `P ≥ 0, r ≥ 0, P r = 0` (an NCP function). Both have the same zero set,
/// so a converged film is the same discrete solution under either; they
/// differ in how Newton's method sees them.
///
/// `(2 − √2) |min(a, b)| ≤ |φ_FB(a, b)| ≤ (2 + √2) |min(a, b)|` (Tseng
/// 1996), so a tolerance on either bounds the other within a factor 3.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PairFunction {
    /// [`fischer_burmeister`]: smooth except at the origin, so the merit
    /// `½‖F‖²` is continuously differentiable (seed 000's choice).
    #[default]
    FischerBurmeister,
    /// The natural residual `φ_min(a, b) = min(a, b)`: piecewise linear, so
    /// a Newton step is exact on each piece (the primal–dual active-set
    /// method, Hintermüller, Ito & Kunisch 2002).
    Minimum,
}

impl PairFunction {
    /// `φ(a, b)`.
    #[inline]
    pub fn value<T: Real>(self, a: T, b: T) -> T {
        match self {
            Self::FischerBurmeister => fischer_burmeister(a, b),
            Self::Minimum => a.min(b),
        }
    }

    /// `(∂φ/∂a, ∂φ/∂b)`, an element of the generalised Jacobian where `φ`
    /// has a kink: `(1 − 1/√2, 1 − 1/√2)` at the origin for
    /// Fischer–Burmeister, `(0, 1)` on the tie `a = b` for the minimum (a
    /// node with `P = r` is taken as pressurised, `r → 0`).
    #[inline]
    pub fn gradient<T: Real>(self, a: T, b: T) -> (T, T) {
        match self {
            Self::FischerBurmeister => {
                let rho = (a * a + b * b).sqrt();
                if rho > T::zero() {
                    (T::one() - a / rho, T::one() - b / rho)
                } else {
                    let g = T::one() - cst::<T>(core::f64::consts::FRAC_1_SQRT_2);
                    (g, g)
                }
            }
            Self::Minimum if a < b => (T::one(), T::zero()),
            Self::Minimum => (T::zero(), T::one()),
        }
    }
}

/// Residual `R_k` of free node `(i, j)` for fields `p`, `r` (Dirichlet nodes
/// must already hold their values, with `r = 0`).
#[inline(always)]
pub fn node_residual<T: Real>(
    problem: &FilmProblem<'_, T>,
    p: &[T],
    r: &[T],
    i: usize,
    j: usize,
) -> T {
    let k = problem.grid.index(i, j);
    let faces = node_faces(problem, i, j);
    residual_from_faces(problem, p, r, (i, j), &faces, problem.storage(k, j))
}

/// [`node_residual`] from the node's face coefficients `c` (the
/// [`FACE_CACHE_PER_NODE`] of a face cache) and its storage term
/// `(s_new, s_old)` ([`FilmProblem::storage`]): the outflows through the
/// faces in the order of [`for_each_face`], written out (the axial faces
/// carry no Couette flow), then the storage term.
#[inline(always)]
fn residual_from_faces<T: Real>(
    problem: &FilmProblem<'_, T>,
    p: &[T],
    r: &[T],
    (i, j): (usize, usize),
    c: &[T; FACE_CACHE_PER_NODE],
    storage: (T, T),
) -> T {
    let grid = problem.grid;
    let (p, r) = (neighbour_columns(grid, p, i), neighbour_columns(grid, r, i));
    residual_in_columns(c, p, r, j, storage)
}

/// Grid column `i` of the node-ordered `v`, then its `θ + 1` and `θ − 1`
/// neighbours.
#[inline(always)]
fn neighbour_columns<'v, T: Real>(grid: &Grid<T>, v: &'v [T], i: usize) -> [&'v [T]; 3] {
    let nz = grid.n_z();
    [i, grid.next(i), grid.prev(i)].map(|column| grid_column(v, grid.index(column, 0), nz))
}

/// [`residual_of`] of the node in row `j` of a grid column, from the
/// pressures and the void fractions of that column and of its `θ + 1` and
/// `θ − 1` neighbours (in this order).
#[inline(always)]
fn residual_in_columns<T: Real>(
    c: &[T; FACE_CACHE_PER_NODE],
    [p0, p1, p2]: [&[T]; 3],
    [r0, r1, r2]: [&[T]; 3],
    j: usize,
    storage: (T, T),
) -> T {
    let (below, above) = (j > 0, j + 1 < p0.len());
    let pressure = [
        p0[j],
        p1[j],
        p2[j],
        if below { p0[j - 1] } else { p0[j] },
        if above { p0[j + 1] } else { p0[j] },
    ];
    let content = [T::one() - r0[j], T::one() - r1[j], T::one() - r2[j]];
    residual_of(c, pressure, content, (below, above), storage)
}

/// The residual of a node from its face coefficients `c`, the pressures
/// of the node and its `θ + 1`, `θ − 1`, `z − 1`, `z + 1` neighbours, the
/// film contents `θ_f` of the node and its `θ + 1`, `θ − 1` neighbours,
/// whether it has the axial neighbours, and its storage term: the outflows
/// through the faces in the order of [`for_each_face`], written out (the
/// axial faces carry no Couette flow), then the storage term.
#[inline(always)]
fn residual_of<T: Real>(
    c: &[T; FACE_CACHE_PER_NODE],
    p: [T; 5],
    theta: [T; 3],
    (below, above): (bool, bool),
    (s_new, s_old): (T, T),
) -> T {
    let circumferential = |dp: T, conductance: T, couette: T, theta_nb: T| {
        let up = if couette > T::zero() {
            theta[0]
        } else {
            theta_nb
        };
        conductance * dp + couette * up
    };
    let mut res = circumferential(p[0] - p[1], c[0], c[1], theta[1])
        + circumferential(p[0] - p[2], c[2], c[3], theta[2]);
    if below {
        res += c[4] * (p[0] - p[3]);
    }
    if above {
        res += c[5] * (p[0] - p[4]);
    }
    res + s_new * theta[0] - s_old
}

/// Axial rows a [`for_each_residual`] sweep without a face cache keeps the
/// faces of (on the stack).
const RESIDUAL_ROWS: usize = 32;

/// Calls `f(k, R_k)` for every free node `k` of `problem` with the values
/// of [`node_residual`]. Without a face cache each face is computed once
/// for both of its nodes (the order of the nodes is then by blocks of
/// 32 axial rows, each block column by column); with one,
/// the nodes come in flat order.
pub fn for_each_residual<T: Real>(
    problem: &FilmProblem<'_, T>,
    p: &[T],
    r: &[T],
    mut f: impl FnMut(usize, T),
) {
    let grid = problem.grid;
    let (nt, nz) = (grid.n_theta(), grid.n_z());
    let storage = problem.storage_rows();
    if problem.face_cache.is_some() {
        for i in 0..nt {
            for j in 0..nz {
                let k = grid.index(i, j);
                if problem.is_free(k) {
                    let faces = node_faces(problem, i, j);
                    f(
                        k,
                        residual_from_faces(problem, p, r, (i, j), &faces, storage.at(k, j)),
                    );
                }
            }
        }
        return;
    }
    with_face_law!(problem, |faces| {
        for j0 in (0..nz).step_by(RESIDUAL_ROWS) {
            let rows = RESIDUAL_ROWS.min(nz - j0);
            // The `i − 1` face of each node of the current column (conductance
            // and Couette coefficient from the node), and the `i + 1` face of
            // the last column (the first column's `i − 1` face, from the other side).
            let mut prev = [(T::zero(), T::zero()); RESIDUAL_ROWS];
            let mut wrap = [(T::zero(), T::zero()); RESIDUAL_ROWS];
            for (jj, (pv, wr)) in prev.iter_mut().zip(&mut wrap).take(rows).enumerate() {
                let j = j0 + jj;
                let (first, last) = (grid.index(0, j), grid.index(nt - 1, j));
                let (c, hf) = faces.circumferential(last, first, j);
                *pv = (c, faces.couette(first, last, j, hf, -T::one()));
                *wr = (c, faces.couette(last, first, j, hf, T::one()));
            }
            for i in 0..nt {
                let next = grid.index(grid.next(i), 0);
                let start = grid.index(i, j0);
                let mut below = if j0 > 0 {
                    faces.axial(start, start - 1)
                } else {
                    T::zero()
                };
                for jj in 0..rows {
                    let (j, k) = (j0 + jj, start + jj);
                    let (ahead, from_nb) = if i + 1 == nt {
                        (wrap[jj], T::zero())
                    } else {
                        let (c, hf) = faces.circumferential(k, next + j, j);
                        (
                            (c, faces.couette(k, next + j, j, hf, T::one())),
                            faces.couette(next + j, k, j, hf, -T::one()),
                        )
                    };
                    let above = if j + 1 < nz {
                        faces.axial(k, k + 1)
                    } else {
                        T::zero()
                    };
                    if problem.is_free(k) {
                        let c = [ahead.0, ahead.1, prev[jj].0, prev[jj].1, below, above];
                        f(
                            k,
                            residual_from_faces(problem, p, r, (i, j), &c, storage.at(k, j)),
                        );
                    }
                    prev[jj] = (ahead.0, from_nb);
                    below = above;
                }
            }
        }
    })
}

/// Writes the Dirichlet values (`P` fixed, `r = 0`) into the fields.
pub fn apply_dirichlet<T: Real>(problem: &FilmProblem<'_, T>, p: &mut [T], r: &mut [T]) {
    let grid = problem.grid;
    for i in 0..grid.n_theta() {
        for j in 0..grid.n_z() {
            if let Some(pf) = problem.condition(i, j).fixed_pressure() {
                let k = grid.index(i, j);
                p[k] = pf;
                r[k] = T::zero();
            }
        }
    }
}

/// Residual measures of a film state over the free nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualNorms<T> {
    /// `max_k |R_k| / (12 A_k)`, the scaled mass residual.
    pub mass: T,
    /// `max_k |φ(P_k, r_k)|`, the complementarity residual.
    pub complementarity: T,
    /// `Σ_k [(R_k/(12 A_k))² + φ(P_k, r_k)²]`, the least-squares merit (×2).
    pub sum_of_squares: T,
}

/// The residual measures of film state `p`, `r` (Dirichlet nodes must hold
/// their values), with the pair conditions measured by `pair`.
pub fn residual_norms<T: Real>(
    problem: &FilmProblem<'_, T>,
    p: &[T],
    r: &[T],
    pair: PairFunction,
) -> ResidualNorms<T> {
    norms_sweep(problem, p, r, pair, |_, _| {})
}

/// [`residual_norms`], also writing the residual `R_k` of every node into
/// `residual` (0 at the fixed nodes), so that a Newton step can assemble
/// its right-hand side from the sweep that measured the state.
///
/// # Panics
/// If `residual` is shorter than the grid.
pub fn residual_norms_into<T: Real>(
    problem: &FilmProblem<'_, T>,
    p: &[T],
    r: &[T],
    pair: PairFunction,
    residual: &mut [T],
) -> ResidualNorms<T> {
    let residual = &mut residual[..problem.grid.len()];
    norms_sweep(problem, p, r, pair, |k, v| residual[k] = v)
}

/// The sweep of [`residual_norms`], handing `store(k, R_k)` every node's
/// residual (0 at the fixed nodes): [`norms_sweep_with`] with the pair
/// function chosen once for the sweep instead of at every node.
fn norms_sweep<T: Real>(
    problem: &FilmProblem<'_, T>,
    p: &[T],
    r: &[T],
    pair: PairFunction,
    store: impl FnMut(usize, T),
) -> ResidualNorms<T> {
    match pair {
        PairFunction::FischerBurmeister => {
            norms_sweep_with(problem, p, r, fischer_burmeister, store)
        }
        PairFunction::Minimum => norms_sweep_with(problem, p, r, |a: T, b: T| a.min(b), store),
    }
}

/// [`norms_sweep`] with the pair function `phi` ([`PairFunction::value`]);
/// the scale `12 A_j` of the mass residual is formed once for the inner
/// rows and once for the edge rows (the same products as at every node).
#[inline(always)]
fn norms_sweep_with<T: Real>(
    problem: &FilmProblem<'_, T>,
    p: &[T],
    r: &[T],
    phi: impl Fn(T, T) -> T,
    mut store: impl FnMut(usize, T),
) -> ResidualNorms<T> {
    let grid = problem.grid;
    let twelve: T = cst(12.0);
    // Row 1 is inner, row 0 an edge: `Nz ≥ 3`.
    let scale = [twelve * grid.area(1), twelve * grid.area(0)];
    let storage = problem.storage_rows();
    let mut norms = ResidualNorms {
        mass: T::zero(),
        complementarity: T::zero(),
        sum_of_squares: T::zero(),
    };
    let nz = grid.n_z();
    // A free node's residual `Some(R_k)` (measured), a fixed node's `None` (0, not measured).
    let mut measure = |k: usize, j: usize, res: Option<T>| {
        let Some(res) = res else {
            store(k, T::zero());
            return;
        };
        store(k, res);
        let m = res / scale[usize::from(grid.is_edge_row(j))];
        let c = phi(p[k], r[k]);
        norms.mass = norms.mass.max(m.abs());
        norms.complementarity = norms.complementarity.max(c.abs());
        norms.sum_of_squares += m * m + c * c;
    };
    for i in 0..grid.n_theta() {
        let own = grid.index(i, 0);
        let Some(cache) = problem.face_cache else {
            for j in 0..nz {
                let k = own + j;
                if problem.is_free(k) {
                    let faces = node_faces(problem, i, j);
                    let res = residual_from_faces(problem, p, r, (i, j), &faces, storage.at(k, j));
                    measure(k, j, Some(res));
                } else {
                    measure(k, j, None);
                }
            }
            continue;
        };
        // The node's column and its two neighbours, as slices, once per
        // column instead of at every node.
        let (p_columns, r_columns) = (neighbour_columns(grid, p, i), neighbour_columns(grid, r, i));
        let faces = &cache[own * FACE_CACHE_PER_NODE..(own + nz) * FACE_CACHE_PER_NODE];
        for (j, c) in faces
            .as_chunks::<FACE_CACHE_PER_NODE>()
            .0
            .iter()
            .enumerate()
        {
            let k = own + j;
            if !problem.is_free(k) {
                measure(k, j, None);
                continue;
            }
            let res = residual_in_columns(c, p_columns, r_columns, j, storage.at(k, j));
            measure(k, j, Some(res));
        }
    }
    norms
}

/// The `nz` values of node-ordered `v` from node `start` on (a grid column).
#[inline(always)]
fn grid_column<T>(v: &[T], start: usize, nz: usize) -> &[T] {
    &v[start..start + nz]
}

/// Checks a film problem and the caller's fields before a solve, and returns
/// the pressure and void-fraction slices trimmed to the grid.
///
/// # Errors
/// The errors of [`FilmProblem::validate`], [`KernelError::BufferTooSmall`]
/// for short fields or memory (`needed`), and [`InputField::Field`] for a
/// non-finite initial guess.
pub fn prepare_fields<'f, T: Real>(
    problem: &FilmProblem<'_, T>,
    fields: &'f mut FilmFields<'_, T>,
    memory: &Memory<'_, T>,
    needed: MemReq,
) -> Result<(&'f mut [T], &'f mut [T]), KernelError> {
    problem.validate()?;
    let n = problem.grid.len();
    check_len("pressure", fields.pressure, n)?;
    check_len("void fraction", fields.void_fraction, n)?;
    memory.check(needed)?;
    let p = &mut fields.pressure[..n];
    let r = &mut fields.void_fraction[..n];
    if !(all_finite(p) && all_finite(r)) {
        return Err(KernelError::InvalidInput {
            field: InputField::Field,
        });
    }
    Ok((p, r))
}

/// Flows across the boundary of the film domain (the free nodes), in the
/// kernel's `×12` dimensionless units (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryFlows<T> {
    /// Net flow from supply regions into the film.
    pub supply_net: T,
    /// Gross flow leaving supply regions into the film (faces with outflow from the supply only).
    pub supply_out: T,
    /// Net flow leaving the film through the axial edges (side leakage).
    pub side_out: T,
}

/// Computes the boundary flows of a film state: the outflows of the free
/// nodes through their faces to fixed neighbours. A free node whose four
/// neighbours are all free has no such face and is passed over before its
/// faces are formed (the same sums in the same order: it would add
/// nothing), so the sweep costs a mask test per node and the faces of the
/// nodes along the edges and supplies only.
pub fn boundary_flows<T: Real>(problem: &FilmProblem<'_, T>, p: &[T], r: &[T]) -> BoundaryFlows<T> {
    let grid = problem.grid;
    let nz = grid.n_z();
    let mut flows = BoundaryFlows {
        supply_net: T::zero(),
        supply_out: T::zero(),
        side_out: T::zero(),
    };
    for i in 0..grid.n_theta() {
        let (next, prev) = (grid.index(grid.next(i), 0), grid.index(grid.prev(i), 0));
        for j in 0..nz {
            let k = grid.index(i, j);
            let inner = problem.is_free(next + j)
                && problem.is_free(prev + j)
                && (j == 0 || problem.is_free(k - 1))
                && (j + 1 == nz || problem.is_free(k + 1));
            if inner || !problem.is_free(k) {
                continue;
            }
            for_each_face(problem, i, j, |f| {
                let nb = f.neighbour;
                let out = f.outflow(p[k], p[nb], T::one() - r[k], T::one() - r[nb]);
                match problem.condition_at(nb) {
                    NodeCondition::Free => {}
                    NodeCondition::Edge(_) => flows.side_out += out,
                    NodeCondition::Supply { .. } => {
                        flows.supply_net -= out;
                        if out < T::zero() {
                            flows.supply_out -= out;
                        }
                    }
                }
            });
        }
    }
    flows
}

/// Dimensionless liquid volume `Σ_free θ_f H A` of the film domain.
pub fn liquid_volume<T: Real>(problem: &FilmProblem<'_, T>, r: &[T]) -> T {
    let grid = problem.grid;
    let mut v = T::zero();
    for i in 0..grid.n_theta() {
        for j in 0..grid.n_z() {
            if problem.condition(i, j) == NodeCondition::Free {
                let k = grid.index(i, j);
                v += (T::one() - r[k]) * problem.content_gap(k) * grid.area(j);
            }
        }
    }
    v
}

/// Writes the liquid content `θ_f H_T` of every node (the `content_old` of
/// the next step); `H_T` is the mean gap with average flow, `H` without.
pub fn liquid_content<T: Real>(
    average_flow: Option<&AverageFlow<T>>,
    gap: &[T],
    r: &[T],
    out: &mut [T],
) {
    for ((o, h), rv) in out.iter_mut().zip(gap).zip(r) {
        *o = (T::one() - *rv) * content_gap(average_flow, *h);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::AxialBoundary;

    #[test]
    fn fischer_burmeister_zero_set() {
        assert_eq!(fischer_burmeister(0.0f64, 3.0), 0.0);
        assert_eq!(fischer_burmeister(2.0f64, 0.0), 0.0);
        assert!(fischer_burmeister(1.0f64, 1.0) > 0.0);
        assert!(fischer_burmeister(-1.0f64, 1.0) < 0.0);
    }

    #[test]
    fn uniform_film_has_zero_residual_and_faces_balance() {
        // Uniform gap and pressure: Couette in = Couette out, no Poiseuille flow.
        let g = Grid::<f64>::new(8, 5, 1.0, AxialBoundary::Ambient).unwrap();
        let gap = [0.7; 40];
        let p = [0.0; 40];
        let r = [0.0; 40];
        let prob = FilmProblem {
            grid: &g,
            supplies: &[],
            ambient: 0.0,
            gap: &gap,
            speed: 1.0,
            time: TimeTerm::Steady,
            settings: SolverSettings::default(),
            average_flow: None,
            face_cache: None,
            conditions: None,
        };
        assert!(node_residual(&prob, &p, &r, 3, 2).abs() < 1e-14);
        let mut n = 0;
        for_each_face(&prob, 0, 0, |_| n += 1);
        assert_eq!(n, 3);
    }

    #[test]
    fn cached_faces_equal_computed_faces() {
        use crate::flow_factors::{FlowFactors, GammaRule};
        let g = Grid::<f64>::new(8, 5, 1.0, AxialBoundary::Ambient).unwrap();
        let gap: [f64; 40] = core::array::from_fn(|k| 0.5 + 0.02 * k as f64);
        let mut prob = FilmProblem {
            grid: &g,
            supplies: &[],
            ambient: 0.0,
            gap: &gap,
            speed: -1.3,
            time: TimeTerm::Steady,
            settings: SolverSettings {
                couette: CouetteScheme::Upwind,
                ..SolverSettings::default()
            },
            average_flow: Some(AverageFlow {
                sigma: 0.2,
                factors: FlowFactors::equal_surfaces(3.0, GammaRule::Table).unwrap(),
            }),
            face_cache: None,
            conditions: None,
        };
        let mut computed = [[0.0; 3]; 160];
        let mut n = 0;
        for i in 0..8 {
            for j in 0..5 {
                for_each_face(&prob, i, j, |f| {
                    computed[n] = [f.neighbour as f64, f.conductance, f.couette];
                    n += 1;
                });
            }
        }
        let mut cache = [0.0; FACE_CACHE_PER_NODE * 40];
        fill_face_cache(&prob, &mut cache).unwrap();
        prob.face_cache = Some(&cache);
        let mut m = 0;
        for i in 0..8 {
            for j in 0..5 {
                for_each_face(&prob, i, j, |f| {
                    assert_eq!(computed[m], [f.neighbour as f64, f.conductance, f.couette]);
                    m += 1;
                });
            }
        }
        assert_eq!(m, n);
        assert!(matches!(
            fill_face_cache(&prob, &mut [0.0; 10]),
            Err(KernelError::BufferTooSmall { .. })
        ));
    }

    #[test]
    fn gap_derivative_matches_central_differences() {
        check_gap_derivative::<40, { GAP_SLOTS * 40 }>(8, 5);
        // Axial lines longer than a block of the evaluation (32 rows).
        check_gap_derivative::<320, { GAP_SLOTS * 320 }>(8, 40);
    }

    /// The gap derivative of an `n_theta × n_z` grid (`N` nodes, `E = 5 N`
    /// operator entries) against central differences of the residual.
    fn check_gap_derivative<const N: usize, const E: usize>(n_theta: usize, n_z: usize) {
        use crate::flow_factors::{FlowFactors, GammaRule};
        assert_eq!(E, GAP_SLOTS * N);
        let g = Grid::<f64>::new(n_theta, n_z, 1.0, AxialBoundary::Ambient).unwrap();
        // Within 0.5–0.91 clearances, the range the central differences
        // resolve; varying along both directions (on 8 × 5 the original data).
        let gap: [f64; N] =
            core::array::from_fn(|k| 0.5 + 0.01 * (k % 40) as f64 + 0.003 * (k / 40) as f64);
        let p: [f64; N] = core::array::from_fn(|k| (0.7 * k as f64).sin().max(0.0));
        let r: [f64; N] = core::array::from_fn(|k| if p[k] > 0.0 { 0.0 } else { 0.3 });
        let dh: [f64; N] = core::array::from_fn(|k| (1.3 * k as f64).cos());
        let history = [0.4; N];
        let smooth = FilmProblem {
            grid: &g,
            supplies: &[],
            ambient: 0.0,
            gap: &gap,
            speed: 1.0,
            time: TimeTerm::Transient {
                dt: 0.05,
                lead: 1.5,
                history: &history,
            },
            settings: SolverSettings::default(),
            average_flow: None,
            face_cache: None,
            conditions: None,
        };
        let rough = FilmProblem {
            speed: -1.3,
            settings: SolverSettings {
                couette: CouetteScheme::Upwind,
                ..SolverSettings::default()
            },
            average_flow: Some(AverageFlow {
                sigma: 0.4,
                factors: FlowFactors::equal_surfaces(3.0, GammaRule::Table).unwrap(),
            }),
            ..smooth
        };
        for prob in [smooth, rough] {
            let mut analytic = [0.0; N];
            residual_gap_derivative(&prob, (&p, &r), &dh, |_| [1.0], &mut analytic);
            let delta = 1e-6;
            let residual = |sign: f64| {
                let moved: [f64; N] = core::array::from_fn(|k| gap[k] + sign * delta * dh[k]);
                let mut out = [0.0; N];
                for_each_residual(
                    &FilmProblem {
                        gap: &moved,
                        ..prob
                    },
                    &p,
                    &r,
                    |k, v| {
                        out[k] = v;
                    },
                );
                out
            };
            let (up, down) = (residual(1.0), residual(-1.0));
            let scale = analytic.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(scale > 1e-3);
            for k in 0..N {
                let fd = (up[k] - down[k]) / (2.0 * delta);
                assert!(
                    (fd - analytic[k]).abs() < 1e-7 * scale,
                    "{k}: {fd} vs {}",
                    analytic[k]
                );
            }
            // The same derivative from the 5-point operator, its slope split
            // off the change: both are exact, so they agree to roundoff.
            let slope: [f64; N] = core::array::from_fn(|k| 0.5 + 0.4 * (0.9 * k as f64).sin());
            let along: [f64; N] = core::array::from_fn(|k| dh[k] / slope[k]);
            let mut entries = [0.0; E];
            fill_gap_operator(&prob, (&p, &r), &slope, &mut entries).unwrap();
            let mut applied = [0.0; N];
            apply_gap_operator(&g, &entries, &along, &mut applied);
            for k in 0..N {
                assert!(
                    (applied[k] - analytic[k]).abs() < 1e-12 * scale,
                    "{k}: {} vs {}",
                    applied[k],
                    analytic[k]
                );
            }
        }
    }
}
