//! The film plug-in traits and their no-op implementations.
//!
//! A bearing is generic over one implementation of each
//! ([`crate::bearing::Bearing`]`<T, C, A, D>`); the choice is made at compile
//! time, so the inner loops are monomorphised and free of `dyn`. A harness
//! that chooses at run time matches on a name and calls one instance.
//!
//! * [`CavitationModel`]: solves the discrete film problem of
//!   [`crate::film`] for `P` and `r` (complementarity, p-θ).
//! * [`AsperityModel`]: asperity contact pressure from the local gap
//!   (none, Greenwood–Tripp, linear complementarity).
//!
//! The third plug-in, the damage law, observes the stepper's committed
//! steps instead of the bearing's solves: [`crate::damage`].

use crate::coupled::{BorderedFilm, CoupledReport, outer_memory, solve_outer};
use crate::error::KernelError;
use crate::film::{FilmFields, FilmProblem, FilmReport};
use crate::grid::Grid;
use crate::memory::{MemReq, Memory};
use crate::scalar::Real;

/// A cavitation formulation: solves the mass-conserving film problem.
///
/// `Clone` because a cold steady solve clones its bearing onto a coarser
/// grid ([`crate::bearing`]'s nested iteration); the models are small
/// parameter sets.
pub trait CavitationModel<T: Real>: Clone {
    /// Name as used in case files (`cavitation = "…"`).
    const NAME: &'static str;

    /// Whether a cold steady solve at a prescribed position starts from a
    /// coarser grid's solution ([`crate::bearing::nested`]). A model that
    /// builds its own coarse start of the film (p-θ) says no; a prescribed
    /// load starts on the coarser grid regardless, which finds the position
    /// there.
    const NESTED_POSITION_START: bool = true;

    /// Memory [`CavitationModel::solve`] needs on `grid`.
    fn memory(&self, grid: &Grid<T>) -> MemReq;

    /// Solves `problem`, starting from and overwriting `fields`.
    ///
    /// On success every free node satisfies the discrete mass balance and the
    /// pair condition `P ≥ 0, r ≥ 0, P r = 0` to `problem.settings.tolerance`,
    /// and Dirichlet nodes hold their values.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] for short fields or scratch,
    /// [`KernelError::NotConverged`] when the iteration limit is reached,
    /// [`KernelError::Linear`] if a linear solve breaks down, and any error of
    /// [`FilmProblem::validate`].
    fn solve(
        &self,
        problem: &FilmProblem<'_, T>,
        fields: &mut FilmFields<'_, T>,
        memory: Memory<'_, T>,
    ) -> Result<FilmReport<T>, KernelError>;

    /// [`CavitationModel::solve`] from fields that are already close to the
    /// solution: a coarser grid's solution interpolated onto this one (the
    /// nested iteration of a cold steady solve, [`crate::bearing`]). The
    /// default is [`CavitationModel::solve`]; a Newton model may then take
    /// active-set steps first, as on a warm start of a bordered solve
    /// ([`BorderedFilm::warm`]).
    ///
    /// # Errors
    /// As [`CavitationModel::solve`].
    fn solve_warm(
        &self,
        problem: &FilmProblem<'_, T>,
        fields: &mut FilmFields<'_, T>,
        memory: Memory<'_, T>,
    ) -> Result<FilmReport<T>, KernelError> {
        self.solve(problem, fields, memory)
    }

    /// Whether [`CavitationModel::solve_coupled`] solves borders wider than
    /// the journal position (the modal amplitudes of an elastic bore in the
    /// same Newton system); the default outer iteration does not.
    const WIDE_BORDER: bool = false;

    /// Memory [`CavitationModel::solve_coupled`] needs on `grid` for a
    /// border of `_border` unknowns (the outer iteration's does not depend
    /// on it).
    fn coupled_memory(&self, grid: &Grid<T>, _border: usize) -> MemReq
    where
        Self: Sized,
    {
        outer_memory(self, grid)
    }

    /// Solves the film and its border (the journal position of a prescribed
    /// load, [`crate::coupled`], and, where [`CavitationModel::WIDE_BORDER`],
    /// modal amplitudes) together, starting from and overwriting `fields`
    /// and the border. The default is the outer iteration [`solve_outer`]
    /// (the position alone); a model with a Jacobian overrides it with one
    /// bordered Newton system.
    ///
    /// # Errors
    /// As [`CavitationModel::solve`], and [`KernelError::NotConverged`]
    /// (`Solver::LoadBalance`) when the load balance fails.
    fn solve_coupled<B: BorderedFilm<T>>(
        &self,
        border: &mut B,
        fields: &mut FilmFields<'_, T>,
        memory: Memory<'_, T>,
    ) -> Result<CoupledReport<T>, KernelError>
    where
        Self: Sized,
    {
        solve_outer(self, border, fields, memory)
    }
}

/// An asperity contact model: a local law giving the contact pressure at
/// each node from the rigid gap there.
///
/// * **Greenwood–Tripp** (explicit): `p_asp = K E' F_5/2(h/σ)`; the film
///   sees the rigid gap.
/// * **Linear complementarity** (seed 000): the contact pressure and the
///   deformed gap above a threshold are a complementary pair,
///   `g − h_c ≥ 0, p_asp ≥ 0, (g − h_c) p_asp = 0`, with the gap deformed by
///   the contact pressure through a linear contact compliance. The pair is
///   local, so the model returns its exact solution, and
///   [`AsperityModel::deformed_gap`] tells the film the deformed gap.
///
/// The smooth-surface default is [`NoContact`]. `Clone` for the same reason
/// as [`CavitationModel`].
pub trait AsperityModel<T: Real>: Clone {
    /// Name as used in case files (`asperity = "…"`).
    const NAME: &'static str;

    /// Contact pressure (Pa) at rigid gap `h` (m).
    fn pressure(&self, h: T) -> T;

    /// The gap (m) the film sees at rigid gap `h` (m): `h` unless contact deforms the surfaces.
    fn deformed_gap(&self, h: T) -> T {
        h
    }

    /// Real contact area over nominal area at film gap `h` (m) and contact pressure `pressure` (Pa).
    fn contact_area_ratio(&self, _h: T, _pressure: T) -> T {
        T::zero()
    }

    /// The smallest gap the film can see (m), when the contact keeps the
    /// film open by deforming (`deformed_gap(h) ≥ floor > 0` for every rigid
    /// gap `h`, however negative): then the journal may press into the
    /// contact layer beyond the rigid bore (`|e| ≥ c`). `None` (the default)
    /// for rigid surfaces, where the film closes at `h = 0`.
    fn film_gap_floor(&self) -> Option<T> {
        None
    }
}

/// Smooth surfaces: no asperity contact.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoContact;

impl<T: Real> AsperityModel<T> for NoContact {
    const NAME: &'static str = "none";

    #[inline]
    fn pressure(&self, _h: T) -> T {
        T::zero()
    }
}
