//! One film solve's data on caller memory: the gap law, the dimensionless
//! film problem, and the journal position as a border ([`BorderedFilm`]).
//!
//! A [`FilmSetup`] owns nothing: it borrows the bearing, the state's gap and
//! asperity pressure, and scratch for the face cache, the node mask and a
//! perturbed gap. Moving the border refills
//!
//! ```text
//! H(x) = 1 + h_prof/c − x_x cos θ − x_y sin θ          (rigid gap, x = e/c)
//! p_asp = A::pressure(H c),   H ← A::deformed_gap(H c)/c
//! ```
//!
//! and the face cache, once per position, not per residual. Each grid
//! column's `sin θ`, `cos θ` and profile gap `h_prof` (for the gap, the load
//! balance, its rows and the border columns) come from a table filled once
//! per setup (`COLUMN_TABLE`). The border
//! columns `∂R/∂x = D ∂H/∂x` come from the gap law's slopes
//! ([`GapLaw::slopes`]) and the residual's analytic gap derivative
//! ([`crate::film::residual_gap_derivative`]).

use super::{Bearing, FilmRequest, FilmState, OperatingPoint};
use crate::coupled::{BorderedFilm, RowLayout, border_fd_step, norm2, wall_cap};
use crate::elastic::Elastic;
use crate::error::{InputField, KernelError};
use crate::film::{
    AverageFlow, FACE_CACHE_PER_NODE, FilmProblem, SolverSettings, TimeTerm, apply_dirichlet,
    fill_conditions, fill_face_cache, fill_gap_operator, residual_gap_derivative,
};
use crate::gap::{BoreProfile, GapInputs, fill_gap_columns};
use crate::grid::Grid;
use crate::memory::Memory;
use crate::models::{AsperityModel, CavitationModel};
use crate::scalar::{Real, cst};
use crate::supply::SupplyRegion;

/// Scalars per grid column in a gap law's column table: `sin θ_i`,
/// `cos θ_i` and the profile gap `h_prof(θ_i)` (m,
/// [`BoreProfile::extra_gap`]), computed once per setup instead of at every
/// move of the journal, residual and border column.
const COLUMN_TABLE: usize = 3;

/// The gap law of a bearing: geometry and asperity model.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GapLaw<'a, T, A> {
    grid: &'a Grid<T>,
    radius: T,
    clearance: T,
    profile: &'a BoreProfile<T>,
    asperity: &'a A,
    /// `1/p_ref`, Pa⁻¹: asperity pressure in the film's pressure unit.
    inv_p_ref: T,
    /// The column table ([`COLUMN_TABLE`]).
    columns: &'a [T],
}

impl<T: Real, A: AsperityModel<T>> GapLaw<'_, T, A> {
    /// `(sin θ_i, cos θ_i)` of grid column `i`.
    #[inline]
    fn trig(&self, i: usize) -> (T, T) {
        (
            self.columns[COLUMN_TABLE * i],
            self.columns[COLUMN_TABLE * i + 1],
        )
    }

    /// The profile gap `h_prof(θ_i)` (m) of grid column `i`.
    #[inline]
    fn extra(&self, i: usize) -> T {
        self.columns[COLUMN_TABLE * i + 2]
    }

    /// Checks that border `x` leaves a positive film gap at every node: a
    /// positive rigid gap (uniform along z, so one node per column), unless
    /// the contact model keeps the film open by itself
    /// ([`AsperityModel::film_gap_floor`]) or an elastic field shapes the
    /// gap (`elastic`; then [`crate::gap::fill_gap`] checks every node: a deforming bore may take
    /// the journal past `|x| = 1`). A cylindrical bore also needs `|x| < 1`
    /// (its wall is the clearance circle, between the nodes too); a
    /// profiled one (lemon, crush relief) gives the journal room past
    /// `|x| = 1` towards its relieved parts, so there the nodes decide.
    ///
    /// # Errors
    /// [`InputField::Eccentricity`] for `|x| ≥ 1` (rigid surfaces, a
    /// cylindrical bore) or a non-finite `x`, [`KernelError::FilmCollapse`]
    /// where the profile cannot keep the gap open.
    fn check(&self, x: [T; 2], elastic: bool) -> Result<(), KernelError> {
        if !(x[0].is_finite() && x[1].is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::Eccentricity,
            });
        }
        if self.asperity.film_gap_floor().is_some() || elastic {
            // The contact keeps the film open wherever the journal is, or
            // the elastic gap is checked node by node.
            return Ok(());
        }
        if self.profile.is_plain() && norm2(x) >= T::one() {
            return Err(KernelError::InvalidInput {
                field: InputField::Eccentricity,
            });
        }
        let g = self.grid;
        for i in 0..g.n_theta() {
            let (s, c) = self.trig(i);
            let h = T::one() + self.extra(i) / self.clearance - x[0] * c - x[1] * s;
            if h <= T::zero() || !h.is_finite() {
                return Err(KernelError::FilmCollapse {
                    node: g.index(i, 0),
                });
            }
        }
        Ok(())
    }

    /// The inputs of [`crate::gap::fill_gap`] at border `x` with elastic field `elastic`.
    fn inputs<'e>(&'e self, x: [T; 2], elastic: Option<&'e [T]>) -> GapInputs<'e, T> {
        GapInputs {
            radius: self.radius,
            clearance: self.clearance,
            displacement: [x[0] * self.clearance, x[1] * self.clearance],
            profile: self.profile,
            elastic,
            may_close: self.asperity.film_gap_floor().is_some(),
        }
    }

    /// The film gap and the contact pressure (Pa) of a node whose gap
    /// before contact is `h` (clearances).
    #[inline]
    fn node(&self, h: T) -> (T, T) {
        let rigid = h * self.clearance;
        (
            self.asperity.deformed_gap(rigid) / self.clearance,
            self.asperity.pressure(rigid),
        )
    }

    /// Fills the film gap at border `x` with elastic field `elastic` (m per
    /// node) into `gap` (and the contact pressure into `asperity_pressure`,
    /// Pa, when given); returns the asperity force on the bore in the film's
    /// force unit `p_ref R²`.
    pub(crate) fn fill(
        &self,
        x: [T; 2],
        elastic: Option<&[T]>,
        gap: &mut [T],
        mut asperity_pressure: Option<&mut [T]>,
    ) -> Result<[T; 2], KernelError> {
        self.check(x, elastic.is_some())?;
        let inputs = self.inputs(x, elastic);
        fill_gap_columns(
            self.grid,
            &inputs,
            |i| inputs.rigid_gap(self.extra(i), self.trig(i)),
            gap,
        )?;
        let g = self.grid;
        let mut force = [T::zero(); 2];
        for i in 0..g.n_theta() {
            let (s, c) = self.trig(i);
            for j in 0..g.n_z() {
                let k = g.index(i, j);
                let (film, pa) = self.node(gap[k]);
                gap[k] = film;
                if let Some(out) = asperity_pressure.as_deref_mut() {
                    out[k] = pa;
                }
                let w = pa * self.inv_p_ref * g.area(j);
                force[0] += w * c;
                force[1] += w * s;
            }
        }
        Ok(force)
    }

    /// The slopes of the gap law at border `x` with elastic field
    /// `elastic` (m per node) and film gap `gap` ([`GapLaw::fill`]): the
    /// film gap's `∂H/∂H_rigid` per node into `slope` (1 where the contact
    /// does not deform, 0 where it holds the gap at its floor), the contact
    /// pressure's `∂p_asp/∂H_rigid` (Pa) per node into `contact_slope` if
    /// given, and the asperity force's `∂F_asp/∂x` (row-major 2 × 2, in
    /// `p_ref R²`), with `∂H_rigid/∂x = −(cos θ, sin θ)`. The contact law's
    /// slopes are forward differences of its node law in `H_rigid`, step
    /// [`border_fd_step`].
    ///
    /// # Errors
    /// Those of [`GapLaw::fill`] at `x + δ e_c` (`δ` = [`border_fd_step`]):
    /// a difference quotient that reaches the wall has no linearisation
    /// there, as when the columns were differences in `x`.
    fn slopes(
        &self,
        x: [T; 2],
        elastic: Option<&[T]>,
        (gap, asperity_pressure): (&[T], &[T]),
        slope: &mut [T],
        mut contact_slope: Option<&mut [T]>,
    ) -> Result<[T; 4], KernelError> {
        let g = self.grid;
        let inputs = self.inputs(x, elastic);
        let delta: T = border_fd_step();
        for c in 0..2 {
            let mut moved = x;
            moved[c] += delta;
            self.check(moved, elastic.is_some())?;
        }
        let (inv_delta, inv_c) = (T::one() / delta, T::one() / self.clearance);
        let mut e = [T::zero(); 4];
        for i in 0..g.n_theta() {
            let (s, c) = self.trig(i);
            let rigid = inputs.rigid_gap(self.extra(i), (s, c));
            // ∂(p_asp A/p_ref)/∂H_rigid summed over the column's rows.
            let mut column = T::zero();
            for j in 0..g.n_z() {
                let k = g.index(i, j);
                let h = rigid + elastic.map_or(T::zero(), |e| e[k] * inv_c);
                for moved in [h - delta * c, h - delta * s] {
                    if !(moved.is_finite() && (inputs.may_close || moved > T::zero())) {
                        return Err(KernelError::FilmCollapse { node: k });
                    }
                }
                let (film, pa) = self.node(h + delta);
                slope[k] = (film - gap[k]) * inv_delta;
                let pressure_slope = (pa - asperity_pressure[k]) * inv_delta;
                if let Some(out) = contact_slope.as_deref_mut() {
                    out[k] = pressure_slope;
                }
                column += pressure_slope * self.inv_p_ref * g.area(j);
            }
            e[0] -= column * c * c;
            e[1] -= column * c * s;
            e[2] -= column * s * c;
            e[3] -= column * s * s;
        }
        Ok(e)
    }
}

/// The part of a film problem that does not change with the border.
#[derive(Debug, Clone, Copy)]
struct FilmContext<'a, T, A> {
    law: GapLaw<'a, T, A>,
    supplies: &'a [SupplyRegion<T>],
    conditions: &'a [u8],
    ambient: T,
    speed: T,
    time: TimeTerm<'a, T>,
    settings: SolverSettings<T>,
    average_flow: Option<AverageFlow<T>>,
}

impl<'a, T: Real, A> FilmContext<'a, T, A> {
    /// The film problem on gap `gap` with face cache `face_cache`.
    fn problem<'s>(&self, gap: &'s [T], face_cache: Option<&'s [T]>) -> FilmProblem<'s, T>
    where
        'a: 's,
    {
        FilmProblem {
            grid: self.law.grid,
            supplies: self.supplies,
            ambient: self.ambient,
            gap,
            speed: self.speed,
            time: self.time,
            settings: self.settings,
            average_flow: self.average_flow,
            face_cache,
            conditions: Some(self.conditions),
        }
    }
}

/// A film solve's data (module docs); the border is the journal position
/// `x = e/c`, and the border residual the load balance of a prescribed load.
#[derive(Debug)]
pub(crate) struct FilmSetup<'a, T, A> {
    ctx: FilmContext<'a, T, A>,
    /// Elastic deflection and offset per node, m ([`crate::elastic`]):
    /// frozen for a rigid or partitioned solve, moved with the amplitudes by
    /// the monolithic elastic setup.
    field: Option<&'a mut [T]>,
    gap: &'a mut [T],
    asperity_pressure: &'a mut [T],
    face_cache: &'a mut [T],
    /// The gap law's slopes `∂H/∂H_rigid` (border columns).
    work: &'a mut [T],
    x: [T; 2],
    warm: bool,
    asperity_force: [T; 2],
    /// Prescribed load, in `p_ref R²`.
    target: [T; 2],
    tolerance: T,
}

/// Everything a [`FilmSetup`] borrows besides the bearing.
#[derive(Debug)]
struct SetupBuffers<'a, T> {
    gap: &'a mut [T],
    asperity_pressure: &'a mut [T],
    face_cache: &'a mut [T],
    work: &'a mut [T],
    /// The column table ([`COLUMN_TABLE`]).
    columns: &'a [T],
    conditions: &'a [u8],
    /// The fields are the last step's converged film ([`BorderedFilm::warm`]).
    warm: bool,
    /// Elastic deflection and offset per node, m.
    elastic: Option<&'a mut [T]>,
}

impl<T: Real, C: CavitationModel<T>, A: AsperityModel<T>> Bearing<T, C, A> {
    /// The gap law of this bearing at operating point `op` with column
    /// table `columns` ([`Bearing::column_table`]).
    fn gap_law<'a>(&'a self, op: &OperatingPoint<T>, columns: &'a [T]) -> GapLaw<'a, T, A> {
        GapLaw {
            grid: &self.grid,
            radius: self.radius,
            clearance: self.clearance,
            profile: &self.spec.profile,
            asperity: &self.asperity,
            inv_p_ref: T::one() / self.pressure_scale(op),
            columns,
        }
    }

    /// The column table of this bearing's grid and bore profile
    /// ([`COLUMN_TABLE`]) on memory taken from `mem` (`3 Nθ` reals, at most
    /// the `N` of [`super::setup_memory`]: `Nz ≥ 3`).
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] for short memory.
    fn column_table<'m>(&self, mem: &mut Memory<'m, T>) -> Result<&'m [T], KernelError> {
        let g = &self.grid;
        let table = mem.take_reals(COLUMN_TABLE * g.n_theta())?;
        for (i, column) in table.chunks_exact_mut(COLUMN_TABLE).enumerate() {
            let th = g.theta(i);
            let (s, c) = th.sin_cos();
            column.copy_from_slice(&[s, c, self.spec.profile.extra_gap(th, self.radius)]);
        }
        Ok(table)
    }

    /// Fills the gap and contact pressure of `film` at border `x` (with the
    /// film's deflection and the offset of `elastic`), and writes the
    /// Dirichlet values of supplies `supplies` (dimensionless) into its
    /// fields: an initial condition for the stepper.
    pub(crate) fn fill_film_gap(
        &self,
        op: &OperatingPoint<T>,
        supplies: &[SupplyRegion<T>],
        elastic: &Elastic<'_, T>,
        x: [T; 2],
        film: &mut FilmState<'_, T>,
        memory: &mut Memory<'_, T>,
    ) -> Result<(), KernelError> {
        let mut mem = memory.reborrow();
        let field = elastic_field(elastic, film.deflection, &mut mem)?;
        let columns = self.column_table(&mut mem)?;
        self.gap_law(op, columns).fill(
            x,
            field.as_deref(),
            film.gap,
            Some(&mut *film.asperity_pressure),
        )?;
        let conditions = mem.take_flags(self.grid.len())?;
        fill_conditions(&self.grid, supplies, conditions)?;
        let problem = FilmProblem {
            grid: &self.grid,
            supplies,
            ambient: self.spec.ambient_pressure / self.pressure_scale(op),
            gap: film.gap,
            speed: T::zero(),
            time: TimeTerm::Steady,
            settings: self.settings,
            average_flow: self.average_flow(),
            face_cache: None,
            conditions: Some(conditions),
        };
        apply_dirichlet(&problem, film.pressure, film.void_fraction);
        Ok(())
    }

    /// The setup of `request` (its border, supplies, time term and load),
    /// counted as a warm start if `warm`, on the film gap and contact
    /// pressure `gap`, `asperity_pressure` with elastic field `elastic`;
    /// its node conditions, face cache and work buffer are taken from
    /// `mem` ([`super::setup_memory`]).
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] for short memory, and those of
    /// [`fill_conditions`] and [`Bearing::film_setup`].
    pub(crate) fn request_setup<'a, 'm: 'a>(
        &'a self,
        request: &FilmRequest<'a, T>,
        warm: bool,
        (gap, asperity_pressure): (&'a mut [T], &'a mut [T]),
        elastic: Option<&'a mut [T]>,
        mem: &mut Memory<'m, T>,
    ) -> Result<FilmSetup<'a, T, A>, KernelError> {
        let n = self.grid.len();
        let conditions = mem.take_flags(n)?;
        fill_conditions(&self.grid, request.supplies, conditions)?;
        let buffers = SetupBuffers {
            gap,
            asperity_pressure,
            face_cache: mem.take_reals(FACE_CACHE_PER_NODE * n)?,
            work: mem.take_reals(n)?,
            columns: self.column_table(mem)?,
            conditions,
            warm,
            elastic,
        };
        self.film_setup(
            request.op,
            request.supplies,
            request.time,
            request.x,
            request.load,
            buffers,
        )
    }

    /// A setup at border `x` for supplies `supplies` (dimensionless, with
    /// their node mask in `buffers.conditions`), time term `time` and
    /// prescribed load `load` (N; `None`: prescribed position).
    fn film_setup<'a>(
        &'a self,
        op: &OperatingPoint<T>,
        supplies: &'a [SupplyRegion<T>],
        time: TimeTerm<'a, T>,
        x: [T; 2],
        load: Option<[T; 2]>,
        buffers: SetupBuffers<'a, T>,
    ) -> Result<FilmSetup<'a, T, A>, KernelError> {
        let p_ref = self.pressure_scale(op);
        let force_unit = p_ref * self.radius * self.radius;
        // The scales must be floats with a float reciprocal (viscosity and
        // speed so small, or large, that they are not would turn loads and
        // contact forces into infinities and NaN).
        let representable = |x: T| x > T::zero() && x.is_finite() && (T::one() / x).is_finite();
        if !(representable(p_ref) && representable(force_unit)) {
            return Err(KernelError::InvalidInput {
                field: InputField::Speed,
            });
        }
        let target = load.map_or([T::zero(); 2], |w| [w[0] / force_unit, w[1] / force_unit]);
        if !(target[0].is_finite() && target[1].is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::Load,
            });
        }
        // |W − W_target| ≤ max(load_tolerance |W|, 10 · tolerance · p_ref L D).
        let film_precision =
            cst::<T>(10.0) * self.settings.tolerance * self.spec.length * self.spec.diameter
                / (self.radius * self.radius);
        let tolerance = (self.settings.load_tolerance * norm2(target)).max(film_precision);
        let mut setup = FilmSetup {
            ctx: FilmContext {
                law: self.gap_law(op, buffers.columns),
                supplies,
                conditions: buffers.conditions,
                ambient: self.spec.ambient_pressure / p_ref,
                speed: op.journal_speed / op.reference_speed,
                time,
                settings: self.settings,
                average_flow: self.average_flow(),
            },
            field: buffers.elastic,
            gap: buffers.gap,
            asperity_pressure: buffers.asperity_pressure,
            face_cache: buffers.face_cache,
            work: buffers.work,
            x,
            warm: buffers.warm,
            asperity_force: [T::zero(); 2],
            target,
            tolerance,
        };
        setup.set_border(&x)?;
        Ok(setup)
    }
}

impl<'a, T: Real, A: AsperityModel<T>> FilmSetup<'a, T, A> {
    /// The contact pressure per node, Pa.
    pub(crate) fn asperity_pressure(&self) -> &[T] {
        self.asperity_pressure
    }

    /// The journal position `x = e/c`.
    pub(crate) fn position(&self) -> [T; 2] {
        self.x
    }

    /// The grid.
    pub(crate) fn grid(&self) -> &'a Grid<T> {
        self.ctx.law.grid
    }

    /// `(sin θ_i, cos θ_i)` of grid column `i`, from the column table.
    pub(crate) fn trig(&self, i: usize) -> (T, T) {
        self.ctx.law.trig(i)
    }

    /// The elastic field (m per node) for the monolithic elastic setup to
    /// move with its amplitudes; `None` for a setup without one.
    pub(crate) fn field_mut(&mut self) -> Option<&mut [T]> {
        self.field.as_deref_mut()
    }

    /// How far `|x|` may still grow before the film closes: `1 − |x|` for
    /// a rigid cylindrical bore, the smallest gap for a profiled or elastic
    /// one, `None` when a deforming contact keeps it open.
    pub(crate) fn room(&self) -> Option<T> {
        match (self.ctx.law.asperity.film_gap_floor(), self.field.is_some()) {
            (Some(_), _) => None,
            (None, false) if self.ctx.law.profile.is_plain() => Some(T::one() - norm2(self.x)),
            // A move of the journal by |Δx| closes no gap by more than |Δx|
            // (a profiled or deforming bore: the clearance circle is not
            // its wall).
            _ => self.gap.iter().copied().reduce(|a, b| a.min(b)),
        }
    }

    /// `∂R/∂H` at the current border as a 5-point operator
    /// ([`fill_gap_operator`], per unit of the gap before contact, in
    /// clearances) into `entries`, and the contact pressure's slope
    /// `∂p_asp/∂H_rigid` (Pa) per node into `contact_slope`.
    ///
    /// # Errors
    /// Those of the gap law's slopes (a difference quotient at the wall).
    pub(crate) fn gap_operator(
        &mut self,
        p: &[T],
        r: &[T],
        entries: &mut [T],
        contact_slope: &mut [T],
    ) -> Result<(), KernelError> {
        self.ctx.law.slopes(
            self.x,
            self.field.as_deref(),
            (self.gap, self.asperity_pressure),
            self.work,
            Some(contact_slope),
        )?;
        let problem = self.ctx.problem(self.gap, Some(self.face_cache));
        fill_gap_operator(&problem, (p, r), self.work, entries)
    }

    /// Moves the position to `x` with the current elastic field.
    pub(crate) fn move_to(&mut self, x: [T; 2]) -> Result<(), KernelError> {
        // `fill` checks `x` before it writes, so a position at the wall
        // leaves the setup unchanged.
        self.asperity_force = self.ctx.law.fill(
            x,
            self.field.as_deref(),
            self.gap,
            Some(self.asperity_pressure),
        )?;
        self.x = x;
        let problem = self.ctx.problem(self.gap, None);
        fill_face_cache(&problem, self.face_cache)
    }

    /// The load balance `F(P, x)` at the current border.
    pub(crate) fn load_residual(&self, p: &[T]) -> [T; 2] {
        let g = self.ctx.law.grid;
        let mut f = [
            self.asperity_force[0] - self.target[0],
            self.asperity_force[1] - self.target[1],
        ];
        for i in 0..g.n_theta() {
            let (s, c) = self.ctx.law.trig(i);
            for j in 0..g.n_z() {
                let w = p[g.index(i, j)] * g.area(j);
                f[0] += w * c;
                f[1] += w * s;
            }
        }
        f
    }

    /// The profiles of the load rows `∂F/∂P_k = A_j (cos θ_i, sin θ_i)`
    /// ([`RowLayout::Axial`]) into `gx`, `gy`.
    pub(crate) fn fill_load_profiles(&self, gx: &mut [T], gy: &mut [T]) {
        for (i, (x, y)) in gx.iter_mut().zip(gy.iter_mut()).enumerate() {
            (*y, *x) = self.ctx.law.trig(i);
        }
    }

    /// The load rows `∂F/∂P` into `gx`, `gy`.
    pub(crate) fn fill_load_rows(&self, gx: &mut [T], gy: &mut [T]) {
        let g = self.ctx.law.grid;
        for i in 0..g.n_theta() {
            let (s, c) = self.ctx.law.trig(i);
            for j in 0..g.n_z() {
                let (k, a) = (g.index(i, j), g.area(j));
                gx[k] = a * c;
                gy[k] = a * s;
            }
        }
    }
}

impl<T: Real, A: AsperityModel<T>> BorderedFilm<T> for FilmSetup<'_, T, A> {
    fn problem(&self) -> FilmProblem<'_, T> {
        self.ctx.problem(self.gap, Some(self.face_cache))
    }

    fn border_len(&self) -> usize {
        2
    }

    fn border(&self) -> &[T] {
        &self.x
    }

    fn step_cap(&self, dx: &[T]) -> T {
        wall_cap(&self.x, dx, self.room())
    }

    fn warm(&self) -> bool {
        self.warm
    }

    fn set_border(&mut self, x: &[T]) -> Result<(), KernelError> {
        self.move_to([x[0], x[1]])
    }

    fn residual(&self, p: &[T], out: &mut [T]) {
        out[..2].copy_from_slice(&self.load_residual(p));
    }

    fn tolerance(&self) -> T {
        self.tolerance
    }

    fn load_magnitude(&self) -> T {
        // Never below the tolerance, so a zero load gives finite relative residuals.
        norm2(self.target).max(self.tolerance)
    }

    fn extra_residual(&self, _f: &[T]) -> T {
        T::zero()
    }

    /// Node by node: the Newton solver's products with two rows compacted
    /// to the nodes where they do not vanish take about as many
    /// instructions as the column sums of [`RowLayout::Axial`] (callgrind,
    /// the rigid 6° `hp-steel-12500` cycle: 3.549 G against 3.570 G).
    fn load_rows(&self, rows: &mut [T]) -> RowLayout {
        let n = self.ctx.law.grid.len();
        let (gx, gy) = rows.split_at_mut(n);
        self.fill_load_rows(gx, &mut gy[..n]);
        RowLayout::Nodal
    }

    fn jacobian(
        &mut self,
        p: &[T],
        r: &[T],
        columns: &mut [T],
        e: &mut [T],
    ) -> Result<(), KernelError> {
        // ∂R/∂x_c = D (∂H/∂x_c), ∂H/∂x = −(∂H/∂H_rigid) (cos θ, sin θ).
        let law = &self.ctx.law;
        let force = self.ctx.law.slopes(
            self.x,
            self.field.as_deref(),
            (self.gap, self.asperity_pressure),
            self.work,
            None,
        )?;
        e[..4].copy_from_slice(&force);
        let problem = self.ctx.problem(self.gap, Some(self.face_cache));
        residual_gap_derivative(
            &problem,
            (p, r),
            self.work,
            |i| {
                let (s, c) = law.trig(i);
                [-c, -s]
            },
            columns,
        );
        Ok(())
    }
}

/// The elastic field of the gap, `δ + δ_off` (m per node), on memory taken
/// from `memory`; `None` for a rigid gap without offset.
pub(crate) fn elastic_field<'m, T: Real>(
    elastic: &Elastic<'_, T>,
    deflection: &[T],
    memory: &mut Memory<'m, T>,
) -> Result<Option<&'m mut [T]>, KernelError> {
    if elastic.is_rigid() {
        return Ok(None);
    }
    let field = memory.take_reals(deflection.len())?;
    elastic.gap_field(deflection, field);
    Ok(Some(field))
}
