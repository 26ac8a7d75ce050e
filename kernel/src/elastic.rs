//! Elastic deformation of the bore (`PHYSICS.md` §5) and the partitioned
//! iteration that solves it together with the film.
//!
//! ```text
//! δ_el = C (p + p_asp) + δ_off(φ)
//! h    = c − e_x cos θ − e_y sin θ + h_prof + δ_el
//! ```
//!
//! * `C` ([`Compliance`]) maps the nodal radial forces `f_j = (p_j + p_asp,j) A_j`
//!   (N; `A_j` the node area, m²) to nodal radial displacements (m, positive
//!   opens the gap), symmetric positive semidefinite:
//!   * [`Compliance::Rigid`]: `C = 0`;
//!   * [`Compliance::Winkler`]: a column (Winkler) liner, `δ_k = k (p_k + p_asp,k)`
//!     with `k = t_liner / E_eff` (m/Pa): local, no spreading;
//!   * [`Compliance::Full`]: a dense `N × N` matrix (m/N), for small grids;
//!   * [`Compliance::Modal`]: `C ≈ Ψ Λ Ψᵀ` with `m` shapes `Ψ` (`N × m`) and
//!     values `Λ` (m/N): `O(N m)` per product instead of `O(N²)`.
//! * `δ_off` ([`Elastic::offset`]): a pressure-independent extra gap per node
//!   that the caller supplies per solve (m): the rod's distributed inertia
//!   deformation at the step's crank angle, an imported bore shape, or both.
//!
//! ## Monolithic or partitioned
//!
//! A modal compliance in a prescribed-load solve of a cavitation model with
//! a Newton system ([`crate::models::CavitationModel::WIDE_BORDER`]) is
//! solved in that Newton system: its amplitudes are border unknowns next to
//! the journal position (`crate::bearing`'s monolithic module,
//! [`crate::film::ElasticCoupling::Monolithic`], the default). Everything
//! else (p-θ, Winkler and full compliances, prescribed positions, a
//! monolithic solve whose line search stalls, and
//! [`crate::film::ElasticCoupling::Partitioned`]) takes the partitioned
//! iteration below. Both stop at the same tolerances.
//!
//! ## The partitioned iteration
//!
//! The film, the contact and the load balance are solved at a frozen
//! deflection `δ` (the cavitation model's coupled solve), which gives the
//! pressures and so `G(δ) = C f(δ)`; the deflection is the fixed point
//! `δ = G(δ)`. Plain substitution diverges once the film is stiff against
//! the structure (`‖C ∂f/∂δ‖ > 1`, heavily loaded films), so the update is
//! Anderson's acceleration ([`Anderson`], depth [`ANDERSON_DEPTH`]): with the
//! residuals `r_k = G(δ_k) − δ_k` and the differences of the last iterates
//! `ΔΔ`, `ΔR`,
//!
//! ```text
//! γ      = argmin ‖r_k − ΔR γ‖₂
//! δ_k+1  = δ_k + β r_k − (ΔΔ + β ΔR) γ
//! ```
//!
//! a secant (multisecant Broyden) method on `δ` that needs nothing from the
//! cavitation model but its solves, so both formulations use it unchanged.
//! It is preconditioned by the local stiffness of film against structure:
//! a film pressure falls with the gap about as `p ∝ h^−α` (α ≈ 3 in the
//! Poiseuille-dominated loaded zone), so a node of local compliance `k`
//! (m/Pa) feeds back `k ∂p/∂h ≈ −α k p/h` on itself, and the plain step is
//! scaled per node by `M = 1/(1 + α k p/h)` ([`LOCAL_STIFFNESS_EXPONENT`]):
//! the Newton step of the diagonal of that estimate.
//! The mixing `β` starts at 1 and halves (history cleared) whenever the
//! residual grows. A modal compliance is solved by Newton's method on its
//! `m` amplitudes instead (`crate::bearing`'s partitioned module): the fixed
//! point of a stiff film against a soft ring is out of Anderson's reach.
//! The iteration stops when
//!
//! ```text
//! max_k |G(δ)_k − δ_k| / c ≤ elastic_tolerance     (SolverSettings, 1e-8)
//! ```
//!
//! and the solution is the film at the last `δ`: every film, contact and
//! load-balance residual holds to its tolerance there, and the deflection
//! is consistent with the pressures to `elastic_tolerance` in the gap
//! (`CoupledReport::elastic_residual`). It cannot be the film tolerance:
//! the pressures of a film solved to a mass residual `tol` are only known
//! to about `κ tol` (`κ` the condition of the discrete Reynolds operator).

use crate::error::{InputField, KernelError, Solver, check_len};
use crate::grid::Grid;
use crate::memory::{MemReq, Memory};
use crate::scalar::{Real, all_finite, cst, to_f64};

/// Depth (number of kept differences) of the Anderson acceleration.
pub const ANDERSON_DEPTH: usize = 16;

/// The exponent `α` of the local film stiffness `∂p/∂h ≈ −α p/h` in the
/// preconditioner of the Anderson iteration (module docs).
pub const LOCAL_STIFFNESS_EXPONENT: f64 = 3.0;

/// Iteration limit of the elastic iteration, in passes (frozen-gap solves,
/// a modal Jacobian's included). Anderson's convergence is linear, and slow
/// where the cavitation boundary moves with the deflection (11–40 passes per
/// step of a load cycle on a soft liner, 80 at worst seen); a modal Newton
/// step costs one pass and a fresh Jacobian `m`.
pub const MAX_ELASTIC_ITERATIONS: u32 = 200;

/// Halvings of an elastic step whose film solve failed, before giving up.
pub const MAX_RETREATS: u32 = 8;

/// Smallest mixing factor `β` before the iteration gives up.
const MIN_MIXING: f64 = 1.0 / 64.0;

/// Growth of the residual over the last accepted iterate's beyond which an
/// Anderson step is rejected: Anderson's residuals need not decrease
/// monotonically, so a mild rise is let through.
pub const GROWTH_LIMIT: f64 = 10.0;

/// The radial compliance of bore and pin on the film grid (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Compliance<'a, T> {
    /// Rigid surfaces.
    #[default]
    Rigid,
    /// Winkler (column) liner: `δ = per_pressure · (p + p_asp)`.
    Winkler {
        /// `t_liner / E_eff`, m/Pa (non-negative).
        per_pressure: T,
    },
    /// Dense compliance `C` (`N × N`, row-major, m/N).
    Full {
        /// The matrix, row `i` at `matrix[i N .. (i + 1) N]`.
        matrix: &'a [T],
    },
    /// Modal compliance `C ≈ Ψ Λ Ψᵀ`.
    Modal {
        /// `Ψ` column-major: mode `c` at `shapes[c N .. (c + 1) N]`.
        shapes: &'a [T],
        /// `Λ`, one value per mode, m/N (non-negative).
        values: &'a [T],
    },
}

impl<T: Real> Compliance<'_, T> {
    /// Whether the compliance is [`Compliance::Rigid`].
    pub fn is_rigid(&self) -> bool {
        matches!(self, Self::Rigid)
    }

    /// Modes of a modal compliance (0 otherwise).
    pub fn modes(&self) -> usize {
        match self {
            Self::Modal { values, .. } => values.len(),
            _ => 0,
        }
    }

    /// The variant's name: `rigid`, `winkler`, `full` or `modal`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Rigid => "rigid",
            Self::Winkler { .. } => "winkler",
            Self::Full { .. } => "full",
            Self::Modal { .. } => "modal",
        }
    }

    /// Checks sizes against `n` nodes and the values.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] for a matrix or shapes of the wrong
    /// size; [`InputField::Compliance`] for a negative or non-finite value.
    pub fn validate(&self, n: usize) -> Result<(), KernelError> {
        let bad = Err(KernelError::InvalidInput {
            field: InputField::Compliance,
        });
        match *self {
            Self::Rigid => Ok(()),
            Self::Winkler { per_pressure } => {
                if per_pressure >= T::zero() && per_pressure.is_finite() {
                    Ok(())
                } else {
                    bad
                }
            }
            Self::Full { matrix } => {
                check_len("compliance matrix", matrix, n.saturating_mul(n))?;
                if matrix.len() != n * n || !all_finite(matrix) {
                    return bad;
                }
                Ok(())
            }
            Self::Modal { shapes, values } => {
                check_len("compliance shapes", shapes, n.saturating_mul(values.len()))?;
                let finite = all_finite(shapes);
                let positive = values.iter().all(|v| *v >= T::zero() && v.is_finite());
                if values.is_empty() || shapes.len() != n * values.len() || !finite || !positive {
                    return bad;
                }
                Ok(())
            }
        }
    }

    /// The local part of the compliance at node `k` of `grid` (a bore of
    /// `radius`, m), as a pressure compliance (m/Pa): `t/E_eff` of a
    /// Winkler liner, `C_kk A_k` of a matrix (its diagonal), `0` otherwise.
    pub fn local(&self, grid: &Grid<T>, radius: T, k: usize) -> T {
        let n = grid.len();
        match *self {
            Self::Winkler { per_pressure } => per_pressure,
            Self::Full { matrix } => {
                matrix[k * n + k] * grid.area(k % grid.n_z()) * radius * radius
            }
            Self::Rigid | Self::Modal { .. } => T::zero(),
        }
    }

    /// Modal amplitudes `Λ Ψᵀ f` of the nodal pressures `pressure` (Pa)
    /// into `out` (one per mode); nothing for other compliances.
    pub fn modal_image(&self, grid: &Grid<T>, radius: T, pressure: &[T], out: &mut [T]) {
        let Self::Modal { shapes, values } = *self else {
            return;
        };
        let n = grid.len();
        let r2 = radius * radius;
        for ((a, shape), value) in out.iter_mut().zip(shapes.chunks_exact(n)).zip(values) {
            let projection = shape.iter().enumerate().fold(T::zero(), |s, (k, v)| {
                s + *v * pressure[k] * grid.area(k % grid.n_z()) * r2
            });
            *a = *value * projection;
        }
    }

    /// `out = Ψ a`: the deflection of modal amplitudes `a` (m); nothing for
    /// other compliances.
    pub fn modal_field(&self, amplitudes: &[T], out: &mut [T]) {
        let Self::Modal { shapes, values } = *self else {
            return;
        };
        let n = out.len();
        out.fill(T::zero());
        for (a, shape) in amplitudes
            .iter()
            .zip(shapes.chunks_exact(n))
            .take(values.len())
        {
            for (o, v) in out.iter_mut().zip(shape) {
                *o += *a * *v;
            }
        }
    }

    /// Scratch of [`Compliance::deflect`]: the modal amplitudes.
    pub fn memory(&self) -> MemReq {
        MemReq::reals(self.modes())
    }

    /// `out = C f` for the nodal pressures `pressure` (Pa) on `grid` of a
    /// bore of radius `radius` (m): the elastic deflection, m.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] for short slices or scratch.
    pub fn deflect(
        &self,
        grid: &Grid<T>,
        radius: T,
        pressure: &[T],
        out: &mut [T],
        mut memory: Memory<'_, T>,
    ) -> Result<(), KernelError> {
        let n = grid.len();
        check_len("pressure", pressure, n)?;
        check_len("deflection", out, n)?;
        let out = &mut out[..n];
        let r2 = radius * radius;
        let force = |k: usize| pressure[k] * grid.area(k % grid.n_z()) * r2;
        match *self {
            Self::Rigid => out.fill(T::zero()),
            Self::Winkler { per_pressure } => {
                for (o, p) in out.iter_mut().zip(pressure) {
                    *o = per_pressure * *p;
                }
            }
            Self::Full { matrix } => {
                for (i, o) in out.iter_mut().enumerate() {
                    let row = &matrix[i * n..(i + 1) * n];
                    *o = row
                        .iter()
                        .enumerate()
                        .fold(T::zero(), |s, (k, c)| s + *c * force(k));
                }
            }
            Self::Modal { values, .. } => {
                let amplitudes = memory.take_reals(values.len())?;
                self.modal_image(grid, radius, pressure, amplitudes);
                self.modal_field(amplitudes, out);
            }
        }
        Ok(())
    }
}

/// The elastic inputs of a solve: compliance and pressure-independent offset.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Elastic<'a, T> {
    /// The compliance of bore and pin.
    pub compliance: Compliance<'a, T>,
    /// Extra gap per node, m (positive opens): inertia deformation at this
    /// step, an imported bore shape; `None` for none.
    pub offset: Option<&'a [T]>,
}

impl<'a, T: Real> Elastic<'a, T> {
    /// Rigid surfaces without offset.
    pub const RIGID: Self = Self {
        compliance: Compliance::Rigid,
        offset: None,
    };

    /// Whether the gap has anything besides the rigid geometry.
    pub fn is_rigid(&self) -> bool {
        self.compliance.is_rigid() && self.offset.is_none()
    }

    /// Checks the compliance and the offset against `n` nodes.
    ///
    /// # Errors
    /// As [`Compliance::validate`]; [`KernelError::BufferTooSmall`] for a
    /// short offset and [`InputField::Compliance`] for a non-finite one.
    pub fn validate(&self, n: usize) -> Result<(), KernelError> {
        self.compliance.validate(n)?;
        if let Some(offset) = self.offset {
            check_len("elastic offset", offset, n)?;
            if !all_finite(&offset[..n]) {
                return Err(KernelError::InvalidInput {
                    field: InputField::Compliance,
                });
            }
        }
        Ok(())
    }

    /// Writes the elastic field of the gap, `δ + δ_off` (m per node), of
    /// deflection `deflection` into `out`.
    pub fn gap_field(&self, deflection: &[T], out: &mut [T]) {
        out.copy_from_slice(deflection);
        if let Some(offset) = self.offset {
            for (f, o) in out.iter_mut().zip(offset) {
                *f += *o;
            }
        }
    }

    /// Memory of a solve with these inputs on `n` nodes besides the rigid
    /// solve's: without a compliance, the gap field (`N`) when there is an
    /// offset; with one, the gap field, the pressures and the last accepted
    /// film (pressure and void fraction, for a retreat), `4 N`, and the
    /// iteration's: the Anderson history ([`Anderson::memory`]) with the
    /// image and the preconditioner (`2 N`), or the modal Newton's, and
    /// [`Compliance::memory`].
    pub fn memory(&self, n: usize) -> MemReq {
        if self.compliance.is_rigid() {
            return if self.is_rigid() {
                MemReq::default()
            } else {
                MemReq::reals(n)
            };
        }
        let iteration = match self.compliance.modes() {
            0 => Anderson::<T>::memory(n).and(MemReq::reals(2 * n)),
            m => ModalNewton::<T>::memory(m).and(ModalState::<T>::memory(m)),
        };
        MemReq::reals(4 * n)
            .and(iteration)
            .and(self.compliance.memory())
    }
}

/// What a modal compliance's Newton iteration keeps from one solve to the
/// next (a stepper's steps): the modal amplitudes `a` (`δ = Ψ a`) of the
/// last commit and of the last solve, and the Jacobian `∂r/∂a` of the
/// residual `r(a) = Λ Ψᵀ f(Ψ a) − a`, reused (with Broyden updates) while
/// it still gives descent.
#[derive(Debug)]
pub struct ModalState<'m, T> {
    pub(crate) amplitudes: &'m mut [T],
    pub(crate) committed: &'m mut [T],
    /// The commit before the last one.
    pub(crate) previous: &'m mut [T],
    /// `m × m`, row-major.
    pub(crate) jacobian: &'m mut [T],
    pub(crate) jacobian_valid: bool,
}

impl<'m, T: Real> ModalState<'m, T> {
    /// Memory of `m` modes: `m² + 3 m`.
    pub const fn memory(m: usize) -> MemReq {
        MemReq::reals(m * m + 3 * m)
    }

    /// Zero amplitudes and no Jacobian, for `m` modes on `memory`.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] when `memory` is short of [`ModalState::memory`].
    pub fn new(m: usize, memory: &mut Memory<'m, T>) -> Result<Self, KernelError> {
        let amplitudes = memory.take_reals(m)?;
        let committed = memory.take_reals(m)?;
        let previous = memory.take_reals(m)?;
        amplitudes.fill(T::zero());
        committed.fill(T::zero());
        previous.fill(T::zero());
        Ok(Self {
            amplitudes,
            committed,
            previous,
            jacobian: memory.take_reals(m * m)?,
            jacobian_valid: false,
        })
    }

    /// Zero amplitudes and no Jacobian (a new start).
    pub fn reset(&mut self) {
        self.amplitudes.fill(T::zero());
        self.committed.fill(T::zero());
        self.previous.fill(T::zero());
        self.jacobian_valid = false;
    }

    /// Takes the amplitudes that best fit `deflection` (m per node) with the
    /// modes of `compliance`, `a = (ΨᵀΨ)⁻¹ Ψᵀ δ`, as the committed ones (a
    /// state that starts from a deflected film, e.g. a steady solution);
    /// zero amplitudes for zero deflection, or when `ΨᵀΨ` is singular.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] when `memory` lacks `m` indices.
    pub fn fit(
        &mut self,
        compliance: &Compliance<'_, T>,
        deflection: &[T],
        mut memory: Memory<'_, T>,
    ) -> Result<(), KernelError> {
        self.reset();
        let Compliance::Modal { shapes, .. } = *compliance else {
            return Ok(());
        };
        let m = self.amplitudes.len();
        let n = deflection.len();
        if deflection.iter().all(|d| *d == T::zero()) {
            return Ok(());
        }
        let pivots = memory.take_indices(m)?;
        let modes: &[T] = &shapes[..m * n];
        for (a, shape_a) in modes.chunks_exact(n).enumerate() {
            self.amplitudes[a] = dot(shape_a, deflection);
            for (b, shape_b) in modes.chunks_exact(n).enumerate() {
                self.jacobian[a * m + b] = dot(shape_a, shape_b);
            }
        }
        if crate::linalg::lu_factor_in_place(self.jacobian, m, pivots).is_err() {
            self.reset();
            return Ok(());
        }
        crate::linalg::lu_solve_in_place(self.jacobian, m, pivots, self.amplitudes);
        self.committed.copy_from_slice(self.amplitudes);
        self.previous.copy_from_slice(self.amplitudes);
        self.jacobian_valid = false;
        Ok(())
    }

    /// The start of the next solve: the linear extrapolation
    /// `a_n + w (a_n − a_{n−1})` of the last two commits (`w` the ratio of
    /// the new step to the last; 0 for the last commit alone).
    pub fn predict(&mut self, w: T) {
        for ((a, now), before) in self
            .amplitudes
            .iter_mut()
            .zip(self.committed.iter())
            .zip(self.previous.iter())
        {
            *a = *now + w * (*now - *before);
        }
    }

    /// The amplitudes of the last solve.
    pub fn amplitudes(&self) -> &[T] {
        self.amplitudes
    }

    /// Accepts the last solve's amplitudes as the start of the next.
    pub fn commit(&mut self) {
        self.previous.copy_from_slice(self.committed);
        self.committed.copy_from_slice(self.amplitudes);
    }

    /// Back to the committed amplitudes (after a failed solve), and a fresh
    /// Jacobian at the next solve.
    pub fn restore(&mut self) {
        self.amplitudes.copy_from_slice(self.committed);
        self.jacobian_valid = false;
    }
}

/// Scratch of one modal Newton solve on `m` modes.
#[derive(Debug)]
pub(crate) struct ModalNewton<'m, T> {
    pub(crate) residual: &'m mut [T],
    pub(crate) trial_residual: &'m mut [T],
    pub(crate) step: &'m mut [T],
    pub(crate) trial: &'m mut [T],
    pub(crate) weights: &'m mut [T],
    pub(crate) factors: &'m mut [T],
    pub(crate) pivots: &'m mut [usize],
}

impl<'m, T: Real> ModalNewton<'m, T> {
    /// Memory on `m` modes: `m² + 5 m` scalars, `m` indices.
    pub(crate) const fn memory(m: usize) -> MemReq {
        MemReq::reals(m * m + 5 * m).and(MemReq::indices(m))
    }

    pub(crate) fn new(m: usize, memory: &mut Memory<'m, T>) -> Result<Self, KernelError> {
        Ok(Self {
            residual: memory.take_reals(m)?,
            trial_residual: memory.take_reals(m)?,
            step: memory.take_reals(m)?,
            trial: memory.take_reals(m)?,
            weights: memory.take_reals(m)?,
            factors: memory.take_reals(m * m)?,
            pivots: memory.take_indices(m)?,
        })
    }
}

/// Anderson acceleration of a fixed point `x = G(x)` on caller memory (module docs).
#[derive(Debug)]
pub struct Anderson<'m, T> {
    /// Differences of the iterates, `ANDERSON_DEPTH` columns of `n`.
    dx: &'m mut [T],
    /// Differences of the residuals, same layout.
    dr: &'m mut [T],
    /// The last iterate and residual.
    x_last: &'m mut [T],
    r_last: &'m mut [T],
    /// Columns in use and the next column to overwrite.
    used: usize,
    next: usize,
    /// Whether `x_last`, `r_last` hold an iterate.
    primed: bool,
    mixing: T,
    last_norm: T,
}

impl<'m, T: Real> Anderson<'m, T> {
    /// Memory on `n` unknowns: `2 (depth + 1) n`.
    pub const fn memory(n: usize) -> MemReq {
        MemReq::reals(2 * (ANDERSON_DEPTH + 1) * n)
    }

    /// An empty history for `n` unknowns on `memory`.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] when `memory` is short of [`Anderson::memory`].
    pub fn new(n: usize, memory: &mut Memory<'m, T>) -> Result<Self, KernelError> {
        Ok(Self {
            dx: memory.take_reals(ANDERSON_DEPTH * n)?,
            dr: memory.take_reals(ANDERSON_DEPTH * n)?,
            x_last: memory.take_reals(n)?,
            r_last: memory.take_reals(n)?,
            used: 0,
            next: 0,
            primed: false,
            mixing: T::one(),
            last_norm: T::zero(),
        })
    }

    /// The current mixing factor `β`.
    pub fn mixing(&self) -> T {
        self.mixing
    }

    /// Given the iterate `x` and its image `g = G(x)`, overwrites `x` with
    /// the next iterate, preconditioned by the diagonal `weights` (`M`, one
    /// per unknown: `x + β M r − (ΔX + β M ΔR) γ`; ones for none). `norm`
    /// is the size of the residual `g − x` the caller measures. When it grew
    /// by more than [`GROWTH_LIMIT`] over the last accepted iterate's, the
    /// history is cleared, `β` halves, and the next iterate is a damped step
    /// from the last accepted one instead.
    ///
    /// # Errors
    /// [`KernelError::NotConverged`] (`Solver::Elastic`) when the mixing
    /// would fall below its floor (the residual keeps growing).
    pub fn update(
        &mut self,
        x: &mut [T],
        g: &[T],
        norm: T,
        weights: &[T],
    ) -> Result<(), KernelError> {
        let n = self.x_last.len();
        if self.primed && norm > self.last_norm * cst(GROWTH_LIMIT) {
            self.mixing *= cst(0.5);
            self.used = 0;
            self.next = 0;
            if self.mixing < cst(MIN_MIXING) {
                return Err(KernelError::NotConverged {
                    solver: Solver::Elastic,
                    iterations: 0,
                    residual: to_f64(norm),
                });
            }
            for (((x, last), r), m) in x
                .iter_mut()
                .zip(self.x_last.iter())
                .zip(self.r_last.iter())
                .zip(weights)
            {
                *x = *last + self.mixing * *m * *r;
            }
            return Ok(());
        }
        if self.primed {
            let c = self.next;
            let dx = &mut self.dx[c * n..(c + 1) * n];
            let dr = &mut self.dr[c * n..(c + 1) * n];
            for k in 0..n {
                dx[k] = x[k] - self.x_last[k];
                dr[k] = (g[k] - x[k]) - self.r_last[k];
            }
            self.next = (c + 1) % ANDERSON_DEPTH;
            self.used = (self.used + 1).min(ANDERSON_DEPTH);
        }
        for (((last, r), x), g) in self
            .x_last
            .iter_mut()
            .zip(self.r_last.iter_mut())
            .zip(x.iter())
            .zip(g)
        {
            *last = *x;
            *r = *g - *x;
        }
        self.primed = true;
        self.last_norm = norm;
        let gamma = self.coefficients();
        let beta = self.mixing;
        for (((x, last), r), m) in x
            .iter_mut()
            .zip(self.x_last.iter())
            .zip(self.r_last.iter())
            .zip(weights)
        {
            *x = *last + beta * *m * *r;
        }
        for (i, g) in gamma.iter().enumerate().take(self.used) {
            let c = self.slot(i);
            let dx = &self.dx[c * n..(c + 1) * n];
            let dr = &self.dr[c * n..(c + 1) * n];
            for (((x, a), b), m) in x.iter_mut().zip(dx).zip(dr).zip(weights) {
                *x -= *g * (*a + beta * *m * *b);
            }
        }
        Ok(())
    }

    /// Halves the last step: `x ← x_last + (x − x_last)/2`, after the
    /// solve at `x` failed (the history is kept: `x_last` is accepted).
    ///
    /// # Errors
    /// [`KernelError::NotConverged`] (`Solver::Elastic`) before any iterate.
    pub fn retreat(&mut self, x: &mut [T]) -> Result<(), KernelError> {
        if !self.primed {
            return Err(KernelError::NotConverged {
                solver: Solver::Elastic,
                iterations: 0,
                residual: f64::INFINITY,
            });
        }
        let half: T = cst(0.5);
        for (x, last) in x.iter_mut().zip(self.x_last.iter()) {
            *x = *last + half * (*x - *last);
        }
        Ok(())
    }

    /// The storage slot of the `i`-th newest difference.
    fn slot(&self, i: usize) -> usize {
        (self.next + ANDERSON_DEPTH - 1 - i) % ANDERSON_DEPTH
    }

    // Index loops over the small symmetric Gram matrix read as the formulas.
    #[allow(clippy::needless_range_loop)]
    /// `γ = argmin ‖r − ΔR γ‖` by the normal equations (at most
    /// [`ANDERSON_DEPTH`] unknowns, `γ_i` for the `i`-th newest
    /// difference), dropping the oldest differences while the Gram matrix
    /// is numerically singular (near convergence the differences become
    /// dependent).
    fn coefficients(&mut self) -> [T; ANDERSON_DEPTH] {
        let n = self.x_last.len();
        let mut gamma = [T::zero(); ANDERSON_DEPTH];
        while self.used > 0 {
            let m = self.used;
            let mut gram = [[T::zero(); ANDERSON_DEPTH]; ANDERSON_DEPTH];
            let mut rhs = [T::zero(); ANDERSON_DEPTH];
            for a in 0..m {
                let sa = self.slot(a);
                let da = &self.dr[sa * n..(sa + 1) * n];
                rhs[a] = dot(da, self.r_last);
                for b in 0..=a {
                    let sb = self.slot(b);
                    let v = dot(da, &self.dr[sb * n..(sb + 1) * n]);
                    gram[a][b] = v;
                    gram[b][a] = v;
                }
            }
            if cholesky_solve(&mut gram, &mut rhs, m) {
                gamma[..m].copy_from_slice(&rhs[..m]);
                return gamma;
            }
            self.used -= 1;
        }
        gamma
    }
}

fn dot<T: Real>(a: &[T], b: &[T]) -> T {
    a.iter().zip(b).fold(T::zero(), |s, (x, y)| s + *x * *y)
}

/// Solves `a x = b` for a symmetric positive definite `m × m` block in
/// place (`b` becomes `x`); `false` when a pivot is not safely positive
/// (relative to the diagonal, `10⁻¹²`).
// Index loops of the textbook factorisation read as its formulas.
#[allow(clippy::needless_range_loop)]
fn cholesky_solve<T: Real>(
    a: &mut [[T; ANDERSON_DEPTH]; ANDERSON_DEPTH],
    b: &mut [T; ANDERSON_DEPTH],
    m: usize,
) -> bool {
    let scale = (0..m).fold(T::zero(), |s, i| s.max(a[i][i]));
    if !(scale > T::zero() && scale.is_finite()) {
        return false;
    }
    for j in 0..m {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if !d.is_finite() || d <= scale * cst(1e-12) {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..m {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i][k] * b[k];
        }
        b[i] = s / a[i][i];
    }
    for i in (0..m).rev() {
        let mut s = b[i];
        for k in i + 1..m {
            s -= a[k][i] * b[k];
        }
        b[i] = s / a[i][i];
    }
    true
}

#[cfg(test)]
mod tests {
    extern crate alloc;
    use super::*;
    use crate::grid::AxialBoundary;

    /// A linear contraction `G(x) = A x + b` with a spread of rates: the
    /// accelerated iteration reaches the fixed point far sooner than plain
    /// substitution (which needs ~ log(1e-12)/log(0.95) ≈ 540 iterations).
    #[test]
    fn anderson_solves_a_slow_linear_fixed_point() {
        const N: usize = 6;
        let rates = [0.95, -0.9, 0.5, 0.2, 0.8, -0.3];
        let b = [1.0, 2.0, -1.0, 0.5, 0.25, -2.0];
        let exact: [f64; N] = core::array::from_fn(|i| b[i] / (1.0 - rates[i]));
        let mut reals = [0.0; 2 * (ANDERSON_DEPTH + 1) * N];
        let (mut indices, mut flags) = ([0usize; 0], [0u8; 0]);
        let mut memory = Memory::new(&mut reals, &mut indices, &mut flags);
        let mut mixer = Anderson::new(N, &mut memory).unwrap();
        let mut x = [0.0; N];
        let mut iterations = 0;
        loop {
            let g: [f64; N] = core::array::from_fn(|i| rates[i] * x[i] + b[i]);
            let norm = (0..N).fold(0.0f64, |m, i| m.max((g[i] - x[i]).abs()));
            if norm < 1e-12 {
                break;
            }
            mixer.update(&mut x, &g, norm, &[1.0; N]).unwrap();
            iterations += 1;
            assert!(iterations < 40, "not converged: {x:?}");
        }
        for i in 0..N {
            assert!(
                (x[i] - exact[i]).abs() < 1e-10,
                "{i}: {} vs {}",
                x[i],
                exact[i]
            );
        }
    }

    /// The amplitudes of a deflection made of the modes are recovered, and
    /// the prediction extrapolates the last two commits.
    #[test]
    fn modal_state_fits_a_deflection_and_extrapolates() {
        let n = 12;
        let shapes: alloc::vec::Vec<f64> = (0..2 * n).map(|i| ((i * 5 % 7) as f64) - 3.0).collect();
        let values = [1e-9, 2e-9];
        let compliance = Compliance::Modal {
            shapes: &shapes,
            values: &values,
        };
        let truth = [2.5e-6, -1.0e-6];
        let mut deflection = alloc::vec![0.0; n];
        compliance.modal_field(&truth, &mut deflection);
        let mut reals = alloc::vec![0.0; ModalState::<f64>::memory(2).reals];
        let mut indices = [0usize; 2];
        let mut memory = Memory::new(&mut reals, &mut [], &mut []);
        let mut state = ModalState::new(2, &mut memory).unwrap();
        state
            .fit(
                &compliance,
                &deflection,
                Memory::new(&mut [], &mut indices, &mut []),
            )
            .unwrap();
        for (a, t) in state.amplitudes().iter().zip(truth) {
            assert!((a - t).abs() < 1e-18, "{a} vs {t}");
        }
        // Commit a second state 1e-7 further on each mode: a step of ratio
        // ½ predicts half that step further.
        state.amplitudes[0] += 1e-7;
        state.amplitudes[1] += 1e-7;
        state.commit();
        state.predict(0.5);
        assert!((state.amplitudes()[0] - (truth[0] + 1.5e-7)).abs() < 1e-18);
        assert!((state.amplitudes()[1] - (truth[1] + 1.5e-7)).abs() < 1e-18);
    }

    #[test]
    fn modal_with_all_modes_equals_the_full_matrix_and_winkler_is_local() {
        let g = Grid::<f64>::new(8, 3, 1.0, AxialBoundary::Ambient).unwrap();
        let n = g.len();
        // Two modes Ψ (N × 2) and values: C = Ψ Λ Ψᵀ built densely.
        let shapes: alloc::vec::Vec<f64> =
            (0..2 * n).map(|i| ((i * 7 % 11) as f64) - 5.0).collect();
        let values = [2e-9, 5e-10];
        let mut full = alloc::vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                full[i * n + j] = (0..2)
                    .map(|c| shapes[c * n + i] * values[c] * shapes[c * n + j])
                    .sum();
            }
        }
        let p: alloc::vec::Vec<f64> = (0..n).map(|k| 1e6 * (1.0 + k as f64)).collect();
        let radius = 0.02;
        let run = |c: Compliance<'_, f64>| {
            c.validate(n).unwrap();
            let mut out = alloc::vec![0.0; n];
            let mut reals = [0.0; 2];
            let (mut i, mut f) = ([0usize; 0], [0u8; 0]);
            c.deflect(
                &g,
                radius,
                &p,
                &mut out,
                Memory::new(&mut reals, &mut i, &mut f),
            )
            .unwrap();
            out
        };
        let modal = run(Compliance::Modal {
            shapes: &shapes,
            values: &values,
        });
        let dense = run(Compliance::Full { matrix: &full });
        let scale = dense.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        assert!(scale > 0.0);
        for (a, b) in modal.iter().zip(&dense) {
            assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
        }
        let winkler = run(Compliance::Winkler {
            per_pressure: 1e-13,
        });
        for (d, p) in winkler.iter().zip(&p) {
            assert!((d - 1e-13 * p).abs() < 1e-25);
        }
        assert!(
            Compliance::Winkler {
                per_pressure: -1.0f64
            }
            .validate(n)
            .is_err()
        );
        assert!(Compliance::Full { matrix: &full[..n] }.validate(n).is_err());
    }
}
