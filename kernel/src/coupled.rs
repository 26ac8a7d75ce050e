//! The film bordered by the journal position (and modal amplitudes): the
//! prescribed-load problem.
//!
//! Unknowns: the film fields `(P, r)` of the free nodes and the border
//! `x = e/c` (journal displacement over the clearance). Equations: the
//! discrete film problem of [`crate::film`] at the gap `H(x)`, and the load
//! balance
//!
//! ```text
//! F(P, x) = Σ_k P_k n_k A_k + W_asp(x)/(p_ref R²) − W/(p_ref R²) = 0,
//! ```
//!
//! the force of the film and the asperities on the bore against the
//! prescribed load `W` (`PHYSICS.md` §4), in the kernel's force unit
//! `p_ref R²`. A [`BorderedFilm`] gives a cavitation model everything it
//! needs: the film problem at the current border, the border residual, its
//! derivatives, and a way to move the border (which refills the gap, the
//! contact pressure and the face cache).
//!
//! The border may be wider than the position: an elastic bore with a modal
//! compliance adds its `m` amplitudes and their compliance rows
//! (`crate::bearing`'s monolithic module,
//! [`crate::film::ElasticCoupling::Monolithic`]), so that film, contact,
//! load balance and deflection are one Newton system.
//!
//! * Newton-type models (complementarity) solve film and border as one
//!   system: the film Jacobian `J` is bordered by the columns `∂R/∂x` and
//!   the rows `∂f/∂P`; per iteration `J` is factored once, solved for the
//!   residual and the border columns, and the border increment follows
//!   from the dense Schur complement `∂f/∂x − (∂f/∂P) J⁻¹ (∂R/∂x)` (2×2
//!   for the position, `(m + 2)²` with modal amplitudes)
//!   ([`crate::film::LoadBalance::Monolithic`]).
//! * Models without a Jacobian (p-θ) use [`solve_outer`]: Newton on `x`
//!   around whole film solves with a finite-difference Jacobian, each
//!   column a warm-started film solve, the step capped at three quarters of
//!   the way to the bore wall (at one clearance where a deforming contact
//!   leaves no wall), backtracking on `|F|`, and wider secant steps
//!   (`10⁻⁴`, then `10⁻²`) after a failed line search to reach across kinks
//!   of the load map (contact onset) ([`crate::film::LoadBalance::Outer`]).
//!
//! `∂R/∂x` of the journal position is `D ∂H/∂x`: `D = ∂R/∂H`, the 5-point
//! operator of the residual's faces and storage term, analytic for every
//! face law ([`crate::film::residual_gap_derivative`]), and
//! `∂H/∂x = −s (cos θ, sin θ)` with the contact law's slope `s = ∂H/∂H_rigid`
//! per node; `s` and the asperity part of `∂F/∂x` are forward differences
//! of the contact's node law, step [`border_fd_step`]. No residual sweep is
//! perturbed: the columns were forward differences of the residual in `x`
//! (two perturbed sweeps per Newton iteration, `10⁻⁵` relative) until the
//! analytic form took the same 4357 Newton iterations on the
//! `hp-steel-12500` cycle (8.5 % fewer instructions on it at 4° steps);
//! central differences (four sweeps, `10⁻¹⁰`) had given the same counts in
//! 22 % more CPU time than the forward ones. The monolithic elastic border
//! takes the same `D` as a 5-point operator ([`crate::film::fill_gap_operator`]),
//! applied to each of its unknowns' gap changes.

use crate::error::{KernelError, Solver};
use crate::film::{FilmFields, FilmProblem, FilmReport};
use crate::grid::Grid;
use crate::krylov::add_columns;
use crate::memory::{MemReq, Memory};
use crate::models::CavitationModel;
use crate::scalar::{Real, cst, to_f64};

/// Step of the forward differences in the border unknowns (`x = e/c`) in
/// f64; [`border_fd_step`] scales it to the scalar type.
pub const BORDER_FD_STEP: f64 = 1e-6;

/// The finite-difference step in `x` for scalar `T`: [`BORDER_FD_STEP`]
/// times `(ε_T / ε_f64)^(1/3)`: exactly `1e-6` in f64, `8.1e-4` in f32,
/// where `1e-6` would be only 8 ulps of `x ≈ 1` and leave the border
/// columns about 10 % off. (The rule keeps the balance of rounding `ε/δ` and
/// truncation that central differences have in f64; for the forward
/// differences used now, `8.1e-4` in f32 sits near their optimum
/// `√ε_f32 ≈ 3.5e-4`, with both errors about `10⁻³` relative.)
pub fn border_fd_step<T: Real>() -> T {
    let ratio = to_f64(T::default_epsilon()) / f64::EPSILON;
    cst(BORDER_FD_STEP * libm::cbrt(ratio))
}

/// Finite-difference steps of the outer load-balance Jacobian, in `x`: the
/// first for Newton, the wider ones after a failed line search.
const OUTER_SECANT_STEPS: [f64; 3] = [1e-6, 1e-4, 1e-2];

/// Factor on the film tolerance of the outer iteration's film solves: the
/// load residual of a film solved to the tolerance scatters by about the
/// film-precision floor of the load tolerance, so without margin the
/// backtracking stalls just above it (seen at 1.06e-9 against 1e-9 in a
/// transient step); a film ten times tighter takes that noise below it.
const OUTER_FILM_TIGHTENING: f64 = 0.1;

/// Iteration limit of the outer load balance.
const OUTER_MAX_ITERATIONS: u32 = 60;

/// How [`BorderedFilm::load_rows`] wrote the border rows `G = ∂f/∂P`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowLayout {
    /// `rows[q n + k] = ∂f_q/∂P_k` for every row `q` and node `k`.
    Nodal,
    /// `rows[q n_θ + i] = ĝ_q(i)`, the rows being `∂f_q/∂P_k = ĝ_q(i) A_j`
    /// at node `k = (i, j)` (`A_j` the node area, [`Grid::area`]): rows
    /// that vary only around the bearing, as the load balance's do
    /// (`ĝ = (cos θ, sin θ)`) and a modal compliance's with shapes constant
    /// along z. A product `G v` is then the column sums `Σ_j A_j v_ij`
    /// followed by `len n_θ` operations instead of `len N`.
    Axial,
}

/// A film problem bordered by the journal position and, for an elastic
/// bore solved in one system, its modal amplitudes.
///
/// The border has [`BorderedFilm::border_len`] unknowns and as many
/// equations: none (a film solve at a prescribed position), the two of the
/// journal position `x = e/c` with the load balance, or those and `m`
/// modal amplitudes with their compliance rows (`crate::bearing`'s
/// monolithic elastic setup). The first two entries of the border are
/// always `x`, the first two rows always the load balance.
pub trait BorderedFilm<T: Real> {
    /// The film problem at the current border.
    fn problem(&self) -> FilmProblem<'_, T>;

    /// The number of border unknowns (and equations).
    fn border_len(&self) -> usize;

    /// The current border: `x = e/c` first, then any further unknowns.
    fn border(&self) -> &[T];

    /// The largest multiplier `λ ≤ 1` of the border step `dx` that keeps the
    /// film open: three quarters of the way to the bore wall, or at most
    /// [`MAX_STEP_WITHOUT_WALL`] where a deforming contact leaves no wall
    /// ([`wall_cap`]).
    fn step_cap(&self, dx: &[T]) -> T;

    /// Whether the fields and border start from the converged solution of a
    /// nearby problem (the last step of a stepper), so that a Newton-type
    /// model may couple the border from its first iteration.
    fn warm(&self) -> bool;

    /// Moves the border to `x`, refilling the gap and what depends on it.
    ///
    /// # Errors
    /// [`KernelError::FilmCollapse`] or [`KernelError::InvalidInput`]
    /// (eccentricity) when `x` touches the bore; the border is then unchanged.
    fn set_border(&mut self, x: &[T]) -> Result<(), KernelError>;

    /// The border residual at the current border into `out`: the load
    /// balance `F(P, x)` in its first two entries.
    fn residual(&self, p: &[T], out: &mut [T]);

    /// Tolerance on the load balance's `|F|`.
    fn tolerance(&self) -> T;

    /// `|W|/(p_ref R²)`, the prescribed load in the residual's unit (for
    /// relative residuals), at least [`BorderedFilm::tolerance`].
    fn load_magnitude(&self) -> T;

    /// The convergence measure of the border rows past the load balance
    /// (`f` a whole border residual): 0 without such rows; converged at
    /// most the settings' `elastic_tolerance`. At most `Σ_{q ≥ 2} |f_q|`:
    /// a Newton solve bounds it by that sum when it chooses how far to
    /// solve its linear systems.
    fn extra_residual(&self, f: &[T]) -> T;

    /// Fills the border rows `∂f_q/∂P_k` into `rows`, in the layout it
    /// returns: [`RowLayout::Nodal`], `rows[q n + k]` for every row `q` and
    /// node `k` (`n` nodes), or, where every row varies only around the
    /// bearing, [`RowLayout::Axial`], their profiles `rows[q n_θ + i]`.
    fn load_rows(&self, rows: &mut [T]) -> RowLayout;

    /// Linearises the border at the fields `p`, `r`: fills the position's
    /// columns `columns[c n + k] = ∂R_k/∂x_c`, `c < 2` (0 at Dirichlet
    /// nodes), and the border block `e[q len + c] = ∂f_q/∂x_c` (`len` =
    /// [`BorderedFilm::border_len`]). The columns past the position are
    /// written by [`BorderedFilm::further_columns`], on request.
    ///
    /// # Errors
    /// As [`BorderedFilm::set_border`], for a perturbed border at the wall.
    fn jacobian(
        &mut self,
        p: &[T],
        r: &[T],
        columns: &mut [T],
        e: &mut [T],
    ) -> Result<(), KernelError>;

    /// Fills the columns past the position's, `columns[c n + k]` for
    /// `c ≥ 2`, at the last [`BorderedFilm::jacobian`]'s linearisation: only
    /// where a solve needs them stored (a border of the journal position
    /// alone has none). Products with the columns go through
    /// [`BorderedFilm::add_column_product`], which needs none stored.
    fn further_columns(&mut self, _columns: &mut [T]) {}

    /// `y += Σ_c v_c ∂R/∂x_c` for border entries `v` at the last
    /// [`BorderedFilm::jacobian`]'s linearisation (`columns` as it and
    /// [`BorderedFilm::further_columns`] fill them; by default the product
    /// with the stored columns).
    fn add_column_product(&mut self, columns: &[T], v: &[T], y: &mut [T]) {
        add_columns(y, columns, y.len(), v.len(), |c| v[c]);
    }
}

/// What a bordered solve reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledReport<T> {
    /// The last film solve's report (for the monolithic Newton, the whole solve).
    pub film: FilmReport<T>,
    /// Iterations on the border (Newton iterations of the monolithic system,
    /// or outer iterations).
    pub iterations: u32,
    /// Film solves (1 for the monolithic Newton).
    pub film_solves: u32,
    /// Film iterations (Newton iterations or sweeps) over all film solves.
    pub film_iterations: u32,
    /// Film-Jacobian factorisations over all film solves.
    pub factorizations: u32,
    /// GMRES iterations over all film solves.
    pub krylov_iterations: u32,
    /// Final `|F|` over the prescribed load, `|W(e) − W|/|W|`.
    pub load_residual: T,
    /// Iterations of the partitioned elastic iteration ([`crate::elastic`];
    /// 0 for a rigid bore).
    pub elastic_iterations: u32,
    /// Final `max |C f − δ| / c` of the elastic iteration (0 for a rigid bore).
    pub elastic_residual: T,
}

impl<T: Real> CoupledReport<T> {
    /// The report of a single film solve without border.
    pub fn single(film: FilmReport<T>) -> Self {
        Self {
            film,
            iterations: 0,
            film_solves: 1,
            film_iterations: film.iterations,
            factorizations: film.factorizations,
            krylov_iterations: film.krylov_iterations,
            load_residual: T::zero(),
            elastic_iterations: 0,
            elastic_residual: T::zero(),
        }
    }

    /// Adds the counts of `later` (a later solve of the same problem) and
    /// takes its film report and load residual.
    pub fn then(self, later: Self) -> Self {
        Self {
            film: later.film,
            iterations: self.iterations + later.iterations,
            film_solves: self.film_solves + later.film_solves,
            film_iterations: self.film_iterations + later.film_iterations,
            factorizations: self.factorizations + later.factorizations,
            krylov_iterations: self.krylov_iterations + later.krylov_iterations,
            load_residual: later.load_residual,
            elastic_iterations: later.elastic_iterations,
            elastic_residual: later.elastic_residual,
        }
    }
}

/// `|v|` of a 2-vector.
///
/// Finite for every finite `v` whose norm is: where the squares overflow,
/// the vector is scaled by its largest component first.
#[inline]
pub fn norm2<T: Real>(v: [T; 2]) -> T {
    let plain = (v[0] * v[0] + v[1] * v[1]).sqrt();
    if plain.is_finite() {
        return plain;
    }
    let m = v[0].abs().max(v[1].abs());
    if !m.is_finite() {
        return plain;
    }
    let (a, b) = (v[0] / m, v[1] / m);
    m * (a * a + b * b).sqrt()
}

/// Longest border step `|λ δx|` (in clearances) where no wall limits it
/// (a deforming contact, `room` `None` in [`wall_cap`]): one clearance.
///
/// Without it a Newton step from a nearly flat load map (a journal near
/// the centre, or a film that barely responds to the first secant step)
/// can land many clearances deep in the contact, and the line search then
/// halves its way back with one film solve per halving: seen in the outer
/// load balance of a p-θ engine cycle at 48 × 12, where a step to
/// `|x| ≈ 10⁹` cost about 30 film solves (each exhausting multigrid's
/// cycles on the absurd gap) at a few steps of every cycle.
pub const MAX_STEP_WITHOUT_WALL: f64 = 1.0;

/// Largest step multiplier `λ ≤ 1` that keeps `|x + λ δx|` within three
/// quarters of the remaining `room` to the wall (how far `|x|` may still
/// grow before the film closes: `1 − |x|` for a rigid cylindrical bore, the
/// smallest gap for a profiled or elastic one), or, without a wall
/// (`None`: a deforming contact keeps the film open), keeps the step within
/// [`MAX_STEP_WITHOUT_WALL`].
///
/// `x` and `dx` are whole borders: the journal position first, then any
/// modal amplitudes, each scaled to the largest gap change it makes (in
/// clearances), so that an amplitude step `δb` closes no gap by more than
/// `|δb|` and counts as that much growth.
pub fn wall_cap<T: Real>(x: &[T], dx: &[T], room: Option<T>) -> T {
    let Some(room) = room else {
        let length = dx.iter().fold(T::zero(), |s, d| s + *d * *d).sqrt();
        let most = cst::<T>(MAX_STEP_WITHOUT_WALL);
        return if length > most {
            most / length
        } else {
            T::one()
        };
    };
    let room = room * cst::<T>(0.75);
    let amplitudes = dx[2..].iter().fold(T::zero(), |s, d| s + d.abs());
    let grow = norm2([x[0] + dx[0], x[1] + dx[1]]) - norm2([x[0], x[1]]) + amplitudes;
    if grow > room && grow > T::zero() {
        room / grow
    } else {
        T::one()
    }
}

/// Memory of [`solve_outer`] for `model` on `grid`: the model's own and a
/// saved film (`2 N`).
pub fn outer_memory<T: Real, C: CavitationModel<T>>(model: &C, grid: &Grid<T>) -> MemReq {
    model.memory(grid).and(MemReq::reals(2 * grid.len()))
}

/// The outer load balance (module docs): Newton on the border around whole
/// film solves of `model`, for a border of the journal position alone
/// (`border_len() == 2`).
///
/// # Errors
/// [`KernelError::NotConverged`] (`Solver::LoadBalance`) when the iteration
/// limit is reached, the line search fails at the widest secant step or the
/// border has more than the position, and the errors of the film solves.
pub fn solve_outer<T: Real, C: CavitationModel<T>, B: BorderedFilm<T>>(
    model: &C,
    border: &mut B,
    fields: &mut FilmFields<'_, T>,
    mut mem: Memory<'_, T>,
) -> Result<CoupledReport<T>, KernelError> {
    if border.border_len() != 2 {
        return Err(KernelError::NotConverged {
            solver: Solver::LoadBalance,
            iterations: 0,
            residual: f64::NAN,
        });
    }
    let n = border.problem().grid.len();
    let saved = mem.take_reals(2 * n)?;
    let target_scale = border.tolerance();
    let mut totals = (0u32, 0u32, 0u32, 0u32); // film solves, film iterations, factorisations, Krylov iterations
    let mut film_solve = |border: &mut B,
                          fields: &mut FilmFields<'_, T>,
                          mem: &mut Memory<'_, T>|
     -> Result<([T; 2], FilmReport<T>), KernelError> {
        let mut problem = border.problem();
        problem.settings.tolerance *= cst::<T>(OUTER_FILM_TIGHTENING);
        let report = model.solve(&problem, fields, mem.reborrow())?;
        totals.0 += 1;
        totals.1 += report.iterations;
        totals.2 += report.factorizations;
        totals.3 += report.krylov_iterations;
        let mut f = [T::zero(); 2];
        border.residual(fields.pressure, &mut f);
        Ok((f, report))
    };
    let save = |saved: &mut [T], fields: &FilmFields<'_, T>| {
        saved[..n].copy_from_slice(&fields.pressure[..n]);
        saved[n..].copy_from_slice(&fields.void_fraction[..n]);
    };
    let restore = |saved: &[T], fields: &mut FilmFields<'_, T>| {
        fields.pressure[..n].copy_from_slice(&saved[..n]);
        fields.void_fraction[..n].copy_from_slice(&saved[n..]);
    };
    let mut x = [border.border()[0], border.border()[1]];
    let (mut f, mut report) = film_solve(border, fields, &mut mem)?;
    let mut widening = 0;
    let scale = border.load_magnitude();
    for iteration in 0..OUTER_MAX_ITERATIONS {
        if norm2(f) <= target_scale {
            let (film_solves, film_iterations, factorizations, krylov_iterations) = totals;
            return Ok(CoupledReport {
                film: report,
                iterations: iteration,
                film_solves,
                film_iterations,
                factorizations,
                krylov_iterations,
                load_residual: norm2(f) / scale,
                elastic_iterations: 0,
                elastic_residual: T::zero(),
            });
        }
        save(saved, fields);
        let h: T = cst(OUTER_SECANT_STEPS[widening]);
        let mut jac = [[T::zero(); 2]; 2];
        for col in 0..2 {
            // Perturb towards the centre, away from the wall.
            let hc = if x[col] > T::zero() { -h } else { h };
            let mut xp = x;
            xp[col] += hc;
            restore(saved, fields);
            border.set_border(&xp)?;
            let (fp, _) = film_solve(border, fields, &mut mem)?;
            jac[0][col] = (fp[0] - f[0]) / hc;
            jac[1][col] = (fp[1] - f[1]) / hc;
        }
        let not_converged = |iterations, f: [T; 2]| KernelError::NotConverged {
            solver: Solver::LoadBalance,
            iterations,
            residual: to_f64(norm2(f) / scale),
        };
        let Some(step) = solve2(jac, [-f[0], -f[1]]) else {
            // A film already converged within the tightened tolerance
            // does not move for the smallest step: difference wider.
            restore(saved, fields);
            border.set_border(&x)?;
            if widening + 1 < OUTER_SECANT_STEPS.len() {
                widening += 1;
                continue;
            }
            return Err(not_converged(iteration, f));
        };
        let mut lambda = border.step_cap(&step);
        let mut accepted = false;
        for _ in 0..30 {
            let trial = [x[0] + lambda * step[0], x[1] + lambda * step[1]];
            restore(saved, fields);
            if border.set_border(&trial).is_ok()
                && let Ok((ft, rt)) = film_solve(border, fields, &mut mem)
                && norm2(ft) < norm2(f) * (T::one() - cst::<T>(1e-4) * lambda)
            {
                (x, f, report, accepted) = (trial, ft, rt, true);
                break;
            }
            lambda *= cst(0.5);
        }
        if !accepted {
            // Back to the last accepted point before widening or giving up.
            restore(saved, fields);
            border.set_border(&x)?;
            if widening + 1 < OUTER_SECANT_STEPS.len() {
                widening += 1;
                continue;
            }
            return Err(not_converged(iteration + 1, f));
        }
        widening = 0;
    }
    Err(KernelError::NotConverged {
        solver: Solver::LoadBalance,
        iterations: OUTER_MAX_ITERATIONS,
        residual: to_f64(norm2(f) / scale),
    })
}

/// Solves the 2×2 system `a x = b`; `None` when it is singular.
pub fn solve2<T: Real>(a: [[T; 2]; 2], b: [T; 2]) -> Option<[T; 2]> {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if det.abs() > T::zero() && det.is_finite() {
        Some([
            (a[1][1] * b[0] - a[0][1] * b[1]) / det,
            (a[0][0] * b[1] - a[1][0] * b[0]) / det,
        ])
    } else {
        None
    }
}
