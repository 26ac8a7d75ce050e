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
//! and the face cache, once per position, not per residual.

use super::{Bearing, FilmState, OperatingPoint};
use crate::coupled::{BorderedFilm, border_fd_step, norm2};
use crate::elastic::Elastic;
use crate::error::{InputField, KernelError};
use crate::film::{
    AverageFlow, FilmProblem, NODE_FREE, SolverSettings, TimeTerm, apply_dirichlet,
    fill_conditions, fill_face_cache, for_each_residual,
};
use crate::gap::{BoreProfile, GapInputs, fill_gap};
use crate::grid::Grid;
use crate::memory::Memory;
use crate::models::{AsperityModel, CavitationModel};
use crate::scalar::{Real, cst};
use crate::supply::SupplyRegion;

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
    /// Elastic deflection and offset per node, m ([`crate::elastic`]).
    elastic: Option<&'a [T]>,
}

impl<T: Real, A: AsperityModel<T>> GapLaw<'_, T, A> {
    /// Checks that border `x` leaves a positive film gap at every node: a
    /// positive rigid gap (uniform along z, so one node per column), unless
    /// the contact model keeps the film open by itself
    /// ([`AsperityModel::film_gap_floor`]) or an elastic field shapes the
    /// gap (then [`fill_gap`] checks every node: a deforming bore may take
    /// the journal past `|x| = 1`). A cylindrical bore also needs `|x| < 1`
    /// (its wall is the clearance circle, between the nodes too); a
    /// profiled one (lemon, crush relief) gives the journal room past
    /// `|x| = 1` towards its relieved parts, so there the nodes decide.
    ///
    /// # Errors
    /// [`InputField::Eccentricity`] for `|x| ≥ 1` (rigid surfaces, a
    /// cylindrical bore) or a non-finite `x`, [`KernelError::FilmCollapse`]
    /// where the profile cannot keep the gap open.
    fn check(&self, x: [T; 2]) -> Result<(), KernelError> {
        if !(x[0].is_finite() && x[1].is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::Eccentricity,
            });
        }
        if self.asperity.film_gap_floor().is_some() || self.elastic.is_some() {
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
            let th = g.theta(i);
            let (s, c) = th.sin_cos();
            let h = T::one() + self.profile.extra_gap(th, self.radius) / self.clearance
                - x[0] * c
                - x[1] * s;
            if h <= T::zero() || !h.is_finite() {
                return Err(KernelError::FilmCollapse {
                    node: g.index(i, 0),
                });
            }
        }
        Ok(())
    }

    /// Fills the film gap at border `x` into `gap` (and the contact pressure
    /// into `asperity_pressure`, Pa, when given); returns the asperity force
    /// on the bore in the film's force unit `p_ref R²`.
    fn fill(
        &self,
        x: [T; 2],
        gap: &mut [T],
        mut asperity_pressure: Option<&mut [T]>,
    ) -> Result<[T; 2], KernelError> {
        self.check(x)?;
        let inputs = GapInputs {
            radius: self.radius,
            clearance: self.clearance,
            displacement: [x[0] * self.clearance, x[1] * self.clearance],
            profile: self.profile,
            elastic: self.elastic,
            may_close: self.asperity.film_gap_floor().is_some(),
        };
        fill_gap(self.grid, &inputs, gap)?;
        let g = self.grid;
        let mut force = [T::zero(); 2];
        for i in 0..g.n_theta() {
            let (s, c) = g.theta(i).sin_cos();
            for j in 0..g.n_z() {
                let k = g.index(i, j);
                let rigid = gap[k] * self.clearance;
                let pa = self.asperity.pressure(rigid);
                gap[k] = self.asperity.deformed_gap(rigid) / self.clearance;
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
    gap: &'a mut [T],
    asperity_pressure: &'a mut [T],
    face_cache: &'a mut [T],
    /// A perturbed gap (Jacobian columns).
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
pub(crate) struct SetupBuffers<'a, T> {
    pub(crate) gap: &'a mut [T],
    pub(crate) asperity_pressure: &'a mut [T],
    pub(crate) face_cache: &'a mut [T],
    pub(crate) work: &'a mut [T],
    pub(crate) conditions: &'a [u8],
    /// The fields are the last step's converged film ([`BorderedFilm::warm`]).
    pub(crate) warm: bool,
    /// Elastic deflection and offset per node, m (frozen for this setup).
    pub(crate) elastic: Option<&'a [T]>,
}

impl<T: Real, C: CavitationModel<T>, A: AsperityModel<T>> Bearing<T, C, A> {
    /// The gap law of this bearing at operating point `op` with elastic
    /// field `elastic` (m per node).
    fn gap_law<'a>(&'a self, op: &OperatingPoint<T>, elastic: Option<&'a [T]>) -> GapLaw<'a, T, A> {
        GapLaw {
            grid: &self.grid,
            radius: self.radius,
            clearance: self.clearance,
            profile: &self.spec.profile,
            asperity: &self.asperity,
            inv_p_ref: T::one() / self.pressure_scale(op),
            elastic,
        }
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
        self.gap_law(op, field.as_deref())
            .fill(x, film.gap, Some(&mut *film.asperity_pressure))?;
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

    /// A setup at border `x` for supplies `supplies` (dimensionless, with
    /// their node mask in `buffers.conditions`), time term `time` and
    /// prescribed load `load` (N; `None`: prescribed position).
    pub(crate) fn film_setup<'a>(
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
                law: self.gap_law(op, buffers.elastic),
                supplies,
                conditions: buffers.conditions,
                ambient: self.spec.ambient_pressure / p_ref,
                speed: op.journal_speed / op.reference_speed,
                time,
                settings: self.settings,
                average_flow: self.average_flow(),
            },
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
        setup.set_border(x)?;
        Ok(setup)
    }
}

impl<T: Real, A: AsperityModel<T>> FilmSetup<'_, T, A> {
    /// The contact pressure per node, Pa.
    pub(crate) fn asperity_pressure(&self) -> &[T] {
        self.asperity_pressure
    }

    /// One residual sweep on gap `gap` (with its face cache, if given):
    /// `out[k] = update(out[k], R_k)` at the free nodes, 0 elsewhere.
    fn sweep(
        &self,
        (gap, face_cache): (&[T], Option<&[T]>),
        p: &[T],
        r: &[T],
        out: &mut [T],
        update: impl Fn(T, T) -> T,
    ) {
        let problem = self.ctx.problem(gap, face_cache);
        for (o, &c) in out.iter_mut().zip(self.ctx.conditions) {
            if c != NODE_FREE {
                *o = T::zero();
            }
        }
        for_each_residual(&problem, p, r, |k, v| out[k] = update(out[k], v));
    }
}

impl<T: Real, A: AsperityModel<T>> BorderedFilm<T> for FilmSetup<'_, T, A> {
    fn problem(&self) -> FilmProblem<'_, T> {
        self.ctx.problem(self.gap, Some(self.face_cache))
    }

    fn border(&self) -> [T; 2] {
        self.x
    }

    fn warm(&self) -> bool {
        self.warm
    }

    fn room(&self) -> Option<T> {
        match (self.ctx.law.asperity.film_gap_floor(), self.ctx.law.elastic) {
            (Some(_), _) => None,
            (None, None) if self.ctx.law.profile.is_plain() => Some(T::one() - norm2(self.x)),
            // A move of the journal by |Δx| closes no gap by more than |Δx|
            // (a profiled or deforming bore: the clearance circle is not
            // its wall).
            _ => self.gap.iter().copied().reduce(|a, b| a.min(b)),
        }
    }

    fn set_border(&mut self, x: [T; 2]) -> Result<(), KernelError> {
        // `fill` checks `x` before it writes, so a position at the wall
        // leaves the setup unchanged.
        self.asperity_force = self
            .ctx
            .law
            .fill(x, self.gap, Some(self.asperity_pressure))?;
        self.x = x;
        let problem = self.ctx.problem(self.gap, None);
        fill_face_cache(&problem, self.face_cache)
    }

    fn residual(&self, p: &[T]) -> [T; 2] {
        let g = self.ctx.law.grid;
        let mut f = [
            self.asperity_force[0] - self.target[0],
            self.asperity_force[1] - self.target[1],
        ];
        for i in 0..g.n_theta() {
            let (s, c) = g.theta(i).sin_cos();
            for j in 0..g.n_z() {
                let w = p[g.index(i, j)] * g.area(j);
                f[0] += w * c;
                f[1] += w * s;
            }
        }
        f
    }

    fn tolerance(&self) -> T {
        self.tolerance
    }

    fn load_magnitude(&self) -> T {
        // Never below the tolerance, so a zero load gives finite relative residuals.
        norm2(self.target).max(self.tolerance)
    }

    fn load_rows(&self, rows: [&mut [T]; 2]) {
        let g = self.ctx.law.grid;
        let [gx, gy] = rows;
        for i in 0..g.n_theta() {
            let (s, c) = g.theta(i).sin_cos();
            for j in 0..g.n_z() {
                let (k, a) = (g.index(i, j), g.area(j));
                gx[k] = a * c;
                gy[k] = a * s;
            }
        }
    }

    fn jacobian(
        &mut self,
        p: &[T],
        r: &[T],
        columns: [&mut [T]; 2],
    ) -> Result<[[T; 2]; 2], KernelError> {
        let delta: T = border_fd_step();
        let inv_delta = T::one() / delta;
        let n = self.ctx.law.grid.len();
        let [first, second] = columns;
        // The base sweep at x (the setup's own gap and contact force, filled
        // at x by `set_border`) into both columns; each then becomes
        // (R(x + δ e_c) − R(x)) / δ.
        let base = self.asperity_force;
        self.sweep((self.gap, Some(self.face_cache)), p, r, first, |_, v| v);
        second[..n].copy_from_slice(&first[..n]);
        let mut dfdx = [[T::zero(); 2]; 2];
        for (c, col) in [first, second].into_iter().enumerate() {
            let mut x = self.x;
            x[c] += delta;
            let force = self.ctx.law.fill(x, self.work, None)?;
            dfdx[0][c] = (force[0] - base[0]) * inv_delta;
            dfdx[1][c] = (force[1] - base[1]) * inv_delta;
            self.sweep((self.work, None), p, r, col, |old, v| (v - old) * inv_delta);
        }
        Ok(dfdx)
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
