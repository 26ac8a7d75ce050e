//! Nested iteration: the cold start of a steady solve.
//!
//! A steady solve from the flooded zero guess (`P = 0`, `r = 0` at every
//! node: a cold start) on a rigid bore first solves the same bearing on a
//! coarser grid, interpolates that solution onto the fine grid and starts
//! the fine Newton iteration from it (full-multigrid style nested
//! iteration). The coarser grid halves the node counts,
//!
//! ```text
//! Nθ' = ⌊Nθ/2⌋,   Nz' = ⌊(Nz + 1)/2⌋,
//! ```
//!
//! each direction only while it keeps at least [`MIN_COARSE_THETA`]
//! (respectively [`MIN_COARSE_AXIAL`]) nodes, and it is solved the same
//! way, recursively, down to the coarsest grid, whose solve is the cold one
//! of before. The coarse solves stop at the looser tolerances
//! [`COARSE_TOLERANCE`] and [`COARSE_LOAD_TOLERANCE`]: their solution only
//! has to be as good as its discretisation error (`O(Δθ², Δζ²)`, about
//! 10⁻³ of the pressure on working grids). The fine solve then runs to the
//! caller's tolerances, so the converged film is the same discrete solution
//! as from a cold start.
//!
//! **Transfers.** Node fields move between the grids by bilinear
//! interpolation in `(θ, ζ)`, periodic in `θ`: with the fine node at
//! `θ = (i₀ + s) Δθ'`, `ζ = ζ'_{j₀} + t Δζ'`,
//!
//! ```text
//! u(θ, ζ) = (1 − s)(1 − t) u'_{i₀ j₀} + s (1 − t) u'_{i₀+1, j₀}
//!         + (1 − s) t u'_{i₀, j₀+1} + s t u'_{i₀+1, j₀+1},
//! ```
//!
//! for the pressure `P` and the void fraction `r` (the cavitation set moves
//! with them: the fine Newton's first active set is `P ≥ r` ⇒ pressurised),
//! and the other way for an imported bore shape (the elastic offset of a
//! rigid bore). The coarse bearing computes its own gap from the geometry
//! and its own node conditions from the supplies (every supply covers at
//! least its nearest node on any grid, [`crate::supply`]).
//!
//! **Fine solve.** From the interpolant the fine Newton runs as from a warm
//! start ([`crate::models::CavitationModel::solve_warm`],
//! [`crate::coupled::BorderedFilm::warm`]): min steps first (with their
//! Fischer–Burmeister restart from the interpolant), and, for a prescribed
//! load, with the load balance in the Newton system from the first
//! iteration at the coarse grid's equilibrium position. If a coarse solve
//! fails, or the fine solve from its interpolant does, the fine grid is
//! solved cold from the zero guess, as without nesting.
//!
//! A model that builds its own coarse start of the film
//! ([`crate::models::CavitationModel::NESTED_POSITION_START`]: p-θ) skips
//! the nested start at a prescribed position. The reports count the fine
//! grid's iterations only; the coarse solves cost a fifth to a quarter of
//! the whole (instruction counts in `docs/performance.md`).

use super::{Bearing, FilmState, OperatingPoint};
use crate::elastic::{Compliance, Elastic};
use crate::error::KernelError;
use crate::film::SolverSettings;
use crate::grid::Grid;
use crate::memory::{MemReq, Memory};
use crate::models::{AsperityModel, CavitationModel};
use crate::scalar::{Real, cst, from_usize};

/// Fewest circumferential nodes of a coarser grid: below, `θ` is not coarsened.
pub const MIN_COARSE_THETA: usize = 24;

/// Fewest axial nodes of a coarser grid: below, `ζ` is not coarsened.
pub const MIN_COARSE_AXIAL: usize = 6;

/// Film tolerance of the coarse solves (or the caller's, if looser).
pub const COARSE_TOLERANCE: f64 = 1e-3;

/// Relative load tolerance of the coarse solves (or the caller's, if looser).
pub const COARSE_LOAD_TOLERANCE: f64 = 1e-4;

/// Node fields stored per coarse node: pressure, void fraction, gap,
/// asperity pressure, deflection (the coarse film state) and the
/// interpolated offset.
const COARSE_FIELDS: usize = 6;

/// The node counts of the grid coarser than `nt × nz`, if there is one.
fn coarse_counts(nt: usize, nz: usize) -> Option<(usize, usize)> {
    let nt_c = if nt / 2 >= MIN_COARSE_THETA {
        nt / 2
    } else {
        nt
    };
    let nz_c = if nz.div_ceil(2) >= MIN_COARSE_AXIAL {
        nz.div_ceil(2)
    } else {
        nz
    };
    (nt_c * nz_c < nt * nz).then_some((nt_c, nz_c))
}

/// Bilinear interpolation (periodic in `θ`) of the node field `src` on
/// grid `from` onto the nodes of grid `to` (the same bearing surface),
/// into `dst` (module docs).
///
/// # Panics
/// If `src` or `dst` is shorter than its grid.
pub fn interpolate<T: Real>(from: &Grid<T>, src: &[T], to: &Grid<T>, dst: &mut [T]) {
    let (ntf, nzf) = (from.n_theta(), from.n_z());
    let (ntt, nzt) = (to.n_theta(), to.n_z());
    let src = &src[..from.len()];
    let dst = &mut dst[..to.len()];
    for i in 0..ntt {
        // θ_i = (i ntf/ntt) Δθ_from, split exactly in integers.
        let num = i * ntf;
        let i0 = num / ntt;
        let s: T = from_usize::<T>(num % ntt) / from_usize(ntt);
        let (c0, c1) = (
            &src[from.index(i0, 0)..][..nzf],
            &src[from.index(from.next(i0), 0)..][..nzf],
        );
        // ζ_j = (j (nzf − 1)/(nzt − 1)) Δζ_from, the same split, counted up.
        let (mut j0, mut rem) = (0, 0);
        for out in &mut dst[to.index(i, 0)..][..nzt] {
            let t: T = from_usize::<T>(rem) / from_usize(nzt - 1);
            let j1 = (j0 + 1).min(nzf - 1);
            let lo = c0[j0] + (c1[j0] - c0[j0]) * s;
            let hi = c0[j1] + (c1[j1] - c0[j1]) * s;
            *out = lo + (hi - lo) * t;
            rem += nzf - 1;
            while rem >= nzt - 1 && j0 + 1 < nzf {
                rem -= nzt - 1;
                j0 += 1;
            }
        }
    }
}

/// The next `n` scalars of `mem`, zeroed.
fn zeroed<'m, T: Real>(mem: &mut Memory<'m, T>, n: usize) -> Result<&'m mut [T], KernelError> {
    let f = mem.take_reals(n)?;
    f.fill(T::zero());
    Ok(f)
}

impl<T: Real, C: CavitationModel<T>, A: AsperityModel<T>> Bearing<T, C, A> {
    /// The same bearing on the next coarser grid, with the coarse
    /// tolerances (module docs); `None` on the coarsest grid.
    fn coarse(&self) -> Option<Self> {
        let (nt_c, nz_c) = coarse_counts(self.grid.n_theta(), self.grid.n_z())?;
        let grid = Grid::new(
            nt_c,
            nz_c,
            self.grid.half_width() + self.grid.half_width(),
            self.grid.axial_boundary(),
        )
        .ok()?;
        let settings = SolverSettings {
            tolerance: self.settings.tolerance.max(cst(COARSE_TOLERANCE)),
            load_tolerance: self.settings.load_tolerance.max(cst(COARSE_LOAD_TOLERANCE)),
            ..self.settings
        };
        let mut coarse = self.clone();
        coarse.grid = grid;
        coarse.settings = settings;
        Some(coarse)
    }

    /// Memory of the nested start with elastic inputs `elastic` (nothing
    /// unless the bore is rigid): the coarse fields and the coarse solve's
    /// memory, recursively. It is released before the fine solve.
    pub(super) fn nested_memory(&self, elastic: &Elastic<'_, T>) -> MemReq {
        // (Also for a model without a nested start at a prescribed position:
        // the memory serves both kinds of solve.)
        if !elastic.compliance.is_rigid() {
            return MemReq::default();
        }
        let Some(coarse) = self.coarse() else {
            return MemReq::default();
        };
        let nc = coarse.grid.len();
        let offset = if elastic.offset.is_some() {
            MemReq::reals(nc)
        } else {
            MemReq::default()
        };
        let coarse_elastic = Elastic {
            compliance: Compliance::Rigid,
            offset: elastic.offset,
        };
        MemReq::reals(COARSE_FIELDS * nc)
            .and(coarse.memory_with(&coarse_elastic))
            .and(offset)
    }

    /// The nested start of a cold steady solve (module docs): solves the
    /// coarse bearing and interpolates its film into `state`. Returns the
    /// start border `x = e/c` of the fine solve (the coarse equilibrium for
    /// a prescribed `load`, `x` otherwise), or `None` (and `state`
    /// untouched) where there is no nested start: an elastic bore, a guess
    /// that is not the zero one, the coarsest grid, a model without one at
    /// a prescribed position, or a coarse solve that failed.
    ///
    /// # Errors
    /// Short state or memory, and bad elastic inputs: the errors the fine
    /// solve would give.
    pub(super) fn nested_start(
        &self,
        op: &OperatingPoint<T>,
        x: [T; 2],
        load: Option<[T; 2]>,
        elastic: &Elastic<'_, T>,
        state: &mut FilmState<'_, T>,
        memory: &mut Memory<'_, T>,
    ) -> Result<Option<[T; 2]>, KernelError> {
        self.check_state(state)?;
        elastic.validate(self.grid.len())?;
        memory.check(self.memory_with(elastic))?;
        let n = self.grid.len();
        let zero = |v: &[T]| v[..n].iter().all(|p| *p == T::zero());
        let wanted = load.is_some() || C::NESTED_POSITION_START;
        if !wanted
            || !elastic.compliance.is_rigid()
            || !zero(state.pressure)
            || !zero(state.void_fraction)
        {
            return Ok(None);
        }
        let Some(coarse) = self.coarse() else {
            return Ok(None);
        };
        let nc = coarse.grid.len();
        let mut mem = memory.reborrow();
        let pressure = zeroed(&mut mem, nc)?;
        let void_fraction = zeroed(&mut mem, nc)?;
        let gap = zeroed(&mut mem, nc)?;
        let asperity_pressure = zeroed(&mut mem, nc)?;
        let deflection = zeroed(&mut mem, nc)?;
        let offset = zeroed(&mut mem, nc)?;
        let offset = elastic.offset.map(|o| {
            interpolate(&self.grid, o, &coarse.grid, offset);
            &*offset
        });
        let coarse_elastic = Elastic {
            compliance: Compliance::Rigid,
            offset,
        };
        let mut coarse_state = FilmState {
            pressure,
            void_fraction,
            gap,
            asperity_pressure,
            deflection,
        };
        let solved = match load {
            None => coarse.solve_position_with(
                op,
                self.displacement_of(x),
                &coarse_elastic,
                &mut coarse_state,
                &mut mem,
            ),
            Some(w) => coarse.solve_load_with(
                op,
                w,
                self.displacement_of(x),
                &coarse_elastic,
                &mut coarse_state,
                &mut mem,
            ),
        };
        let Ok(eq) = solved else {
            return Ok(None);
        };
        interpolate(
            &coarse.grid,
            coarse_state.pressure,
            &self.grid,
            state.pressure,
        );
        interpolate(
            &coarse.grid,
            coarse_state.void_fraction,
            &self.grid,
            state.void_fraction,
        );
        Ok(Some(match load {
            None => x,
            Some(_) => self.border_of(eq.solution.displacement),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::AxialBoundary;

    #[test]
    fn coarsening_halves_down_to_the_floors() {
        assert_eq!(coarse_counts(96, 24), Some((48, 12)));
        assert_eq!(coarse_counts(48, 12), Some((24, 6)));
        assert_eq!(coarse_counts(24, 6), None);
        assert_eq!(coarse_counts(96, 41), Some((48, 21)));
        // One direction alone once the other is at its floor.
        assert_eq!(coarse_counts(192, 8), Some((96, 8)));
        assert_eq!(coarse_counts(30, 40), Some((30, 20)));
    }

    #[test]
    fn interpolation_is_exact_on_bilinear_fields_and_periodic() {
        let coarse = Grid::<f64>::new(24, 6, 2.0, AxialBoundary::Ambient).unwrap();
        let fine = Grid::<f64>::new(48, 11, 2.0, AxialBoundary::Ambient).unwrap();
        // Linear in ζ, and in θ on each coarse interval of a periodic hat.
        let f = |i: f64, zeta: f64| (1.0 + zeta) * (1.0 + (i - 12.0).abs());
        let mut src = [0.0; 24 * 6];
        for i in 0..24 {
            for j in 0..6 {
                src[coarse.index(i, j)] = f(i as f64, coarse.zeta(j));
            }
        }
        let mut dst = [0.0; 48 * 11];
        interpolate(&coarse, &src, &fine, &mut dst);
        for i in 0..48 {
            for j in 0..11 {
                let want = f(i as f64 / 2.0, fine.zeta(j));
                assert!((dst[fine.index(i, j)] - want).abs() < 1e-12, "{i} {j}");
            }
        }
        // The last fine column interpolates between the last coarse column and the first.
        let last = dst[fine.index(47, 0)];
        let ends = 0.5 * (src[coarse.index(23, 0)] + src[coarse.index(0, 0)]);
        assert!((last - ends).abs() < 1e-12);
    }
}
