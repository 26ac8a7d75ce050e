//! A modal compliance inside the film's Newton system: the modal
//! amplitudes as border unknowns next to the journal position
//! ([`crate::coupled`], [`crate::elastic`]).
//!
//! With `δ = Ψ a` (`m` shapes `ψ_c`, values `λ_c`), the border is
//! `(x, b)`, `b_c = w_c a_c`, where `w_c = max_k |ψ_ck| / c` is the largest
//! gap change of a unit amplitude in clearances (so that `b_c` is a gap in
//! clearances, like `x`), and the border rows after the load balance are
//! the compliance's
//!
//! ```text
//! f_{2+c} = w_c λ_c Σ_k ψ_ck (p_ref P_k + p_asp,k) A_k R² − b_c = 0,
//! ```
//!
//! `w_c` times the partitioned iteration's modal residual `Λ Ψᵀ f − a`.
//! Their derivatives:
//!
//! * the rows `∂f_{2+c}/∂P_k = w_c λ_c ψ_ck p_ref A_k R²`, exact;
//! * the columns `∂R/∂b_c = D ψ_c/(w_c c)` and `∂R/∂x = −D (cos θ, sin θ)`,
//!   with `D = ∂R/∂H · ∂H/∂H_rigid` the residual's analytic 5-point gap
//!   derivative ([`crate::film::fill_gap_operator`]) times the gap law's
//!   slope, stored once per Newton iteration (one pass over the faces).
//!   The position's columns are stored at every iteration, the modal ones
//!   only where the film Jacobian is solved for them
//!   ([`BorderedFilm::further_columns`]); a product with the border's
//!   columns is one product with `D` of the combined gap change,
//!   `B v = D (Σ_c v_c ∂H/∂x_c)` ([`BorderedFilm::add_column_product`]);
//! * the block `∂f/∂(x, b)`: the asperity force and contact pressure move
//!   with the gap, by the contact law's slope per node (a forward
//!   difference of its node law, step [`crate::coupled::border_fd_step`]),
//!   and `∂f_{2+c}/∂b_c` carries the `−1` of the amplitude itself.
//!
//! The solve has converged when the film, the load balance and
//!
//! ```text
//! max_k |Σ_c ψ_ck f_{2+c} / w_c| / c ≤ elastic_tolerance,
//! ```
//!
//! the gap the deflection is still off by, meet their tolerances: the same
//! criterion as the partitioned iteration's, so both find the same
//! solution to it. One Newton iteration costs the rigid one's plus `m`
//! products with `D` and `m` more solves with the factored (or
//! preconditioning) film Jacobian (behind GMRES, once a step: the
//! complementarity Newton keeps them while GMRES converges), an `(m + 2)²`
//! dense Schur complement, and per GMRES iteration the combination of the
//! `m` shapes, instead of a whole film solve per amplitude update.
//!
//! **Shapes constant along z** (the thin ring's, a plane model's): then
//! `ψ_ck = φ_c(θ_i)` and the rows `∂f_{2+c}/∂P_k = ĝ_c(i) A_j`, with
//! `ĝ_c = w_c λ_c R² p_ref φ_c`, as the load balance's rows are
//! `A_j (cos θ_i, sin θ_i)`. The shapes are checked once a solve
//! ([`ShapeValues`]); where they are so, every combination `Σ_c a_c ψ_c`
//! (the elastic field, the gap direction of a column product, the gap
//! residual) is formed on the `n_θ` column values and spread along z, the
//! compliance rows take the column sums `Σ_j A_j (p_ref P + p_asp)` first,
//! and the rows go to the Newton solver as their profiles `ĝ`
//! ([`RowLayout::Axial`]): `m n_θ` operations where `m N` were. An FE
//! compliance with shapes that vary along z takes every product node by
//! node ([`RowLayout::Nodal`]).

use super::film_setup::FilmSetup;
use super::{Bearing, Equilibrium, FilmRequest, FilmState, setup_memory};
use crate::coupled::{BorderedFilm, RowLayout, wall_cap};
use crate::elastic::{Compliance, Elastic, ModalState};
use crate::error::{InputField, KernelError};
use crate::film::{
    ElasticCoupling, FilmFields, FilmProblem, GAP_SLOTS, add_gap_operator, apply_gap_operator,
};
use crate::grid::Grid;
use crate::krylov::{Strided, add_columns, row_products};
use crate::memory::{MemReq, Memory};
use crate::models::{AsperityModel, CavitationModel};
use crate::scalar::Real;

/// The modal compliance `C ≈ Ψ Λ Ψᵀ` on a grid, as the monolithic border
/// sees it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Modes<'a, T> {
    /// `Ψ` column-major: mode `c` at `shapes[c N .. (c + 1) N]`.
    pub(crate) shapes: &'a [T],
    /// `Ψ` as its products read it ([`ShapeValues`]).
    pub(crate) layout: ShapeValues<'a, T>,
    /// `Λ`, m/N.
    pub(crate) values: &'a [T],
    /// `w_c = max_k |ψ_ck| / c`, clearances per unit amplitude.
    pub(crate) scales: &'a [T],
    /// The pressure-independent offset of the gap, m per node.
    pub(crate) offset: Option<&'a [T]>,
    /// `p_ref`, Pa.
    pub(crate) p_ref: T,
    /// `R²`, m².
    pub(crate) r2: T,
    /// `c`, m.
    pub(crate) clearance: T,
    /// The compliance rows' weights without the node areas, `w_c λ_c R²
    /// ψ_ck` (m per Pa per unit area), laid out as [`Modes::layout`]: the
    /// weight of node `k = (i, j)` is this times `A_j`.
    pub(crate) weighted: &'a [T],
    /// The node areas `A_j` along a grid column.
    pub(crate) areas: &'a [T],
}

/// The mode shapes as their products read them: mode `c` at `data[c len ..
/// (c + 1) len]`, one value per node (`run` = 1, `len` = N) or, where
/// every shape is constant along z (the ring model's), one per grid column
/// (`run` = n_z, `len` = n_θ). The combinations `Σ_c a_c ψ_c` and the
/// products with the rows then take `m n_θ` operations instead of `m N`;
/// every value a node reads is the same, so a combination is the same to
/// the bit either way.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ShapeValues<'a, T> {
    data: &'a [T],
    len: usize,
    /// `n_z`.
    nz: usize,
    /// Whether the values are one per grid column.
    axial: bool,
}

impl<'a, T: Real> ShapeValues<'a, T> {
    /// The values of `shapes` (`m` modes of `grid.len()` nodes): one per
    /// grid column on `memory` if every shape is constant along z, else
    /// `shapes` itself.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] when `memory` is short of
    /// [`ShapeValues::memory`].
    pub(crate) fn new<'m: 'a>(
        shapes: &'a [T],
        grid: &Grid<T>,
        memory: &mut Memory<'m, T>,
    ) -> Result<Self, KernelError> {
        let nz = grid.n_z();
        // Without a branch per value (vectorised): a cycle step runs this
        // once, over every value of every shape.
        let axial = shapes.chunks_exact(nz).all(|column| {
            let first = column[0];
            column.iter().fold(true, |same, v| same & (*v == first))
        });
        if !axial {
            return Ok(Self {
                data: shapes,
                len: grid.len(),
                nz,
                axial,
            });
        }
        let profiles = memory.take_reals(shapes.len() / nz)?;
        for (p, column) in profiles.iter_mut().zip(shapes.chunks_exact(nz)) {
            *p = column[0];
        }
        Ok(Self {
            data: profiles,
            len: grid.n_theta(),
            nz,
            axial,
        })
    }

    /// The most memory [`ShapeValues::new`] takes for `m` modes on `grid`.
    pub(crate) fn memory(grid: &Grid<T>, m: usize) -> MemReq {
        MemReq::reals(m * grid.n_theta())
    }

    /// The values of mode `c`.
    fn mode(&self, c: usize) -> &'a [T] {
        &self.data[c * self.len..(c + 1) * self.len]
    }

    /// Nodes per value: `n_z` or 1.
    fn run(&self) -> usize {
        if self.axial { self.nz } else { 1 }
    }

    /// The index of the value of node `(i, j)` among a mode's values.
    fn index(&self, i: usize, j: usize) -> usize {
        if self.axial { i } else { i * self.nz + j }
    }

    /// `out[..len] = Σ_c a_c ψ_c` over the `count` modes, `a_c =
    /// coefficient(c)`, added in mode order as [`add_columns`] adds them.
    fn combine(&self, out: &mut [T], count: usize, coefficient: impl Fn(usize) -> T) {
        let out = &mut out[..self.len];
        out.fill(T::zero());
        add_columns(out, self.data, self.len, count, coefficient);
    }

    /// Spreads the values in `out[..len]` over the nodes (in place): node
    /// `k = (i, j)` gets `node(i, k, its value)`.
    fn spread(&self, out: &mut [T], mut node: impl FnMut(usize, usize, T) -> T) {
        let nz = self.nz;
        if !self.axial {
            for (i, column) in out.chunks_exact_mut(nz).enumerate() {
                for (j, v) in column.iter_mut().enumerate() {
                    *v = node(i, i * nz + j, *v);
                }
            }
            return;
        }
        // From the last column down: the nodes `i n_z ..` of column `i` lie
        // at or past value `i`, and the values below `i` are not yet read.
        for i in (0..self.len).rev() {
            let value = out[i];
            for (j, v) in out[i * nz..(i + 1) * nz].iter_mut().enumerate() {
                *v = node(i, i * nz + j, value);
            }
        }
    }
}

/// Nodes per block of the blocked gap residual.
const BLOCK: usize = 64;

impl<T: Real> Modes<'_, T> {
    fn mode(&self, c: usize, n: usize) -> &[T] {
        &self.shapes[c * n..(c + 1) * n]
    }

    /// The elastic field `Ψ a + δ_off` (m per node) of border amplitudes `b`.
    fn field(&self, b: &[T], out: &mut [T]) {
        self.layout.combine(out, b.len(), |c| b[c] / self.scales[c]);
        match self.offset {
            Some(offset) => self.layout.spread(out, |_, k, v| offset[k] + v),
            None => self.layout.spread(out, |_, _, v| v),
        }
    }

    /// Fills [`Modes::weighted`] into `out` (`m` times the values' length).
    fn fill_weights(&self, out: &mut [T]) {
        let len = self.layout.len;
        for (c, row) in out.chunks_exact_mut(len).enumerate() {
            let factor = self.scales[c] * self.values[c] * self.r2;
            for (g, v) in row.iter_mut().zip(self.layout.mode(c)) {
                *g = factor * *v;
            }
        }
    }

    /// The compliance row weight `w_ck` (m per Pa) of mode `c` at node
    /// `k = (i, j)`.
    fn weight(&self, c: usize, i: usize, j: usize) -> T {
        self.weighted[c * self.layout.len + self.layout.index(i, j)] * self.areas[j]
    }

    /// `max_k |Σ_c ψ_ck r_c / w_c| / c` for scaled rows `r`, in blocks of
    /// values (each shape read in order). At most `Σ_c |r_c|`, since
    /// `|ψ_ck| ≤ w_c c` ([`BorderedFilm::extra_residual`]'s bound).
    fn gap_residual(&self, r: &[T]) -> T {
        let len = self.layout.len;
        let mut worst = T::zero();
        let mut start = 0;
        while start < len {
            let end = (start + BLOCK).min(len);
            let gap = &mut [T::zero(); BLOCK][..end - start];
            add_columns(gap, &self.layout.data[start..], len, r.len(), |c| {
                r[c] / self.scales[c]
            });
            worst = gap.iter().fold(worst, |w, g| w.max(g.abs()));
            start = end;
        }
        worst / self.clearance
    }
}

/// A film setup bordered by the journal position and the modal amplitudes
/// (module docs).
#[derive(Debug)]
pub(crate) struct ModalSetup<'a, T, A> {
    film: FilmSetup<'a, T, A>,
    modes: Modes<'a, T>,
    /// `(x, b)`.
    border: &'a mut [T],
    scratch: JacobianScratch<'a, T>,
}

/// What the border Jacobian needs besides the setup's buffers.
#[derive(Debug)]
pub(crate) struct JacobianScratch<'a, T> {
    /// `D = ∂R/∂H` times the gap law's slope, slot-major
    /// ([`crate::film::fill_gap_operator`]).
    operator: &'a mut [T],
    /// The gap change of one border unknown per node (clearances).
    direction: &'a mut [T],
    /// `∂p_asp,k/∂H_rigid,k`, Pa.
    contact_slope: &'a mut [T],
}

impl<'a, T: Real> JacobianScratch<'a, T> {
    /// The scratch for `grid` on `memory`.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] when `memory` is short of [`scratch_memory`].
    pub(crate) fn new(grid: &Grid<T>, memory: &mut Memory<'a, T>) -> Result<Self, KernelError> {
        let n = grid.len();
        Ok(Self {
            operator: memory.take_reals(GAP_SLOTS * n)?,
            direction: memory.take_reals(n)?,
            contact_slope: memory.take_reals(n)?,
        })
    }
}

/// Memory of a [`ModalSetup`]'s own scratch on `grid`.
fn scratch_memory<T: Real>(grid: &Grid<T>) -> MemReq {
    let n = grid.len();
    MemReq::reals((GAP_SLOTS + 2) * n)
}

impl<'a, T: Real, A: AsperityModel<T>> ModalSetup<'a, T, A> {
    /// The setup around `film` (whose elastic field is that of the
    /// amplitudes in `border[2..]`, and whose position is `border[..2]`).
    pub(crate) fn new(
        film: FilmSetup<'a, T, A>,
        modes: Modes<'a, T>,
        border: &'a mut [T],
        scratch: JacobianScratch<'a, T>,
    ) -> Self {
        Self {
            film,
            modes,
            border,
            scratch,
        }
    }

    /// The film setup.
    pub(crate) fn film(&self) -> &FilmSetup<'a, T, A> {
        &self.film
    }

    fn grid(&self) -> &Grid<T> {
        self.film.grid()
    }

    /// The compliance rows `f_{2+c} = Σ_k w_ck (p_ref p_k + p_asp,k) − b_c`
    /// at film pressure `p` (dimensionless) into `out`: in blocks of
    /// [`BLOCK`] shape values ([`ShapeValues`]), the block's load `A_j
    /// (p_ref p + p_asp)` summed over each value's nodes once for every
    /// mode, and blocks without load (cavitated, out of contact) skipped.
    fn compliance_rows(&self, p: &[T], out: &mut [T]) {
        let nz = self.grid().n_z();
        let values = &self.modes.layout;
        let contact = self.film.asperity_pressure();
        let p_ref = self.modes.p_ref;
        for (o, b) in out.iter_mut().zip(&self.border[2..]) {
            *o = -*b;
        }
        let run = values.run();
        let mut start = 0;
        while start < values.len {
            let end = (start + BLOCK).min(values.len);
            let load = &mut [T::zero(); BLOCK][..end - start];
            let nodes = start * run..end * run;
            let (p, contact) = (&p[nodes.clone()], &contact[nodes.clone()]);
            // The node's axial index `j`, counted along (`start run` is a
            // multiple of `n_z` for axial values, any node for nodal ones).
            let mut j = nodes.start % nz;
            let value_nodes = p.chunks_exact(run).zip(contact.chunks_exact(run));
            for (l, (p, contact)) in load.iter_mut().zip(value_nodes) {
                for (p, a) in p.iter().zip(contact) {
                    *l += self.modes.areas[j] * (p_ref * *p + *a);
                    j = if j + 1 == nz { 0 } else { j + 1 };
                }
            }
            if load.iter().any(|l| *l != T::zero()) {
                let weights = Strided {
                    data: &self.modes.weighted[start..],
                    stride: values.len,
                    count: out.len(),
                };
                row_products(weights, load, |c, w| out[c] += w);
            }
            start = end;
        }
    }
}

impl<T: Real, A: AsperityModel<T>> BorderedFilm<T> for ModalSetup<'_, T, A> {
    fn problem(&self) -> FilmProblem<'_, T> {
        self.film.problem()
    }

    fn border_len(&self) -> usize {
        self.border.len()
    }

    fn border(&self) -> &[T] {
        self.border
    }

    fn step_cap(&self, dx: &[T]) -> T {
        wall_cap(self.border, dx, self.film.room())
    }

    fn warm(&self) -> bool {
        self.film.warm()
    }

    fn set_border(&mut self, x: &[T]) -> Result<(), KernelError> {
        let field = self.film.field_mut().ok_or(KernelError::InvalidInput {
            field: crate::error::InputField::Compliance,
        })?;
        self.modes.field(&x[2..], field);
        match self.film.move_to([x[0], x[1]]) {
            Ok(()) => {
                self.border.copy_from_slice(x);
                Ok(())
            }
            Err(e) => {
                // Back to the field of the unchanged border.
                if let Some(field) = self.film.field_mut() {
                    self.modes.field(&self.border[2..], field);
                }
                Err(e)
            }
        }
    }

    fn residual(&self, p: &[T], out: &mut [T]) {
        out[..2].copy_from_slice(&self.film.load_residual(p));
        self.compliance_rows(p, &mut out[2..]);
    }

    fn tolerance(&self) -> T {
        self.film.tolerance()
    }

    fn load_magnitude(&self) -> T {
        self.film.load_magnitude()
    }

    fn extra_residual(&self, f: &[T]) -> T {
        self.modes.gap_residual(&f[2..])
    }

    fn load_rows(&self, rows: &mut [T]) -> RowLayout {
        let grid = *self.grid();
        let values = &self.modes.layout;
        let (len, layout) = if values.axial {
            (grid.n_theta(), RowLayout::Axial)
        } else {
            (grid.len(), RowLayout::Nodal)
        };
        let (position, compliance) = rows.split_at_mut(2 * len);
        let (gx, gy) = position.split_at_mut(len);
        let compliance = compliance[..(self.border.len() - 2) * len].chunks_exact_mut(len);
        if values.axial {
            self.film.fill_load_profiles(gx, gy);
            for (row, weights) in compliance.zip(self.modes.weighted.chunks_exact(len)) {
                for (g, w) in row.iter_mut().zip(weights) {
                    *g = *w * self.modes.p_ref;
                }
            }
        } else {
            self.film.fill_load_rows(gx, gy);
            let nz = grid.n_z();
            for (c, row) in compliance.enumerate() {
                for (i, column) in row.chunks_exact_mut(nz).enumerate() {
                    for (j, g) in column.iter_mut().enumerate() {
                        *g = self.modes.weight(c, i, j) * self.modes.p_ref;
                    }
                }
            }
        }
        layout
    }

    fn jacobian(
        &mut self,
        p: &[T],
        r: &[T],
        columns: &mut [T],
        e: &mut [T],
    ) -> Result<(), KernelError> {
        let grid = *self.grid();
        let n = grid.len();
        let nz = grid.n_z();
        let len = self.border.len();
        let s = &mut self.scratch;
        self.film.gap_operator(p, r, s.operator, s.contact_slope)?;
        // The gap change per unit of border unknown j at node k (clearances).
        let modes = &self.modes;
        let film = &self.film;
        let inv_c = T::one() / modes.clearance;
        let dh = |j: usize, k: usize| match j {
            0 => -film.trig(k / nz).1,
            1 => -film.trig(k / nz).0,
            _ => modes.shapes[(j - 2) * n + k] * inv_c / modes.scales[j - 2],
        };
        for (j, column) in columns.chunks_exact_mut(n).take(2).enumerate() {
            for (k, d) in s.direction.iter_mut().enumerate() {
                *d = dh(j, k);
            }
            apply_gap_operator(&grid, s.operator, s.direction, column);
        }
        // E: the asperity force and the contact's share of the compliance
        // rows move with the contact pressure (zero away from contact), and
        // each amplitude row carries its own −1.
        e.fill(T::zero());
        for c in 0..len - 2 {
            e[(c + 2) * len + c + 2] = -T::one();
        }
        // Row by row of `E`, a contiguous update per row at each node in
        // contact, the node's gap changes `dh` (in the scratch direction)
        // computed once for all rows.
        let inv_p_ref = T::one() / modes.p_ref;
        let (position_rows, modal_rows) = e.split_at_mut(2 * len);
        let (fx_row, fy_row) = position_rows.split_at_mut(len);
        let dh_k = &mut s.direction[..len];
        for (k, slope) in s.contact_slope.iter().enumerate() {
            if *slope == T::zero() {
                continue;
            }
            for (j, d) in dh_k.iter_mut().enumerate() {
                *d = dh(j, k);
            }
            let (sin, cos) = film.trig(k / nz);
            let area = grid.area(k % nz);
            let force = *slope * inv_p_ref * area;
            let rows = [(&mut *fx_row, force * cos), (&mut *fy_row, force * sin)];
            let modal = modal_rows
                .chunks_exact_mut(len)
                .enumerate()
                .map(|(mode, row)| (row, modes.weight(mode, k / nz, k % nz) * *slope));
            for (row, factor) in rows.into_iter().chain(modal) {
                for (ej, d) in row.iter_mut().zip(&*dh_k) {
                    *ej += factor * *d;
                }
            }
        }
        Ok(())
    }

    /// The modal columns `D ψ_c/(w_c c)`, one product with `D` each.
    fn further_columns(&mut self, columns: &mut [T]) {
        let grid = *self.grid();
        let n = grid.len();
        let s = &mut self.scratch;
        let inv_c = T::one() / self.modes.clearance;
        for (c, column) in columns.chunks_exact_mut(n).skip(2).enumerate() {
            let unit = inv_c / self.modes.scales[c];
            for (d, v) in s.direction.iter_mut().zip(self.modes.mode(c, n)) {
                *d = *v * unit;
            }
            apply_gap_operator(&grid, s.operator, s.direction, column);
        }
    }

    /// `y += D dh` with the border's gap change `dh = Σ_c v_c ∂H/∂x_c`:
    /// one product with `D` for the whole border instead of one per column.
    fn add_column_product(&mut self, _columns: &[T], v: &[T], y: &mut [T]) {
        let grid = *self.grid();
        let s = &mut self.scratch;
        let inv_c = T::one() / self.modes.clearance;
        let modes = &self.modes;
        modes.layout.combine(s.direction, v.len() - 2, |c| {
            v[c + 2] * inv_c / modes.scales[c]
        });
        let film = &self.film;
        modes.layout.spread(s.direction, |i, _, d| {
            let (sin, cos) = film.trig(i);
            d - (v[0] * cos + v[1] * sin)
        });
        add_gap_operator(&grid, s.operator, s.direction, y);
    }
}

/// Memory of [`Bearing::solve_modal_coupled`] on `n` nodes and `m` modes
/// besides the cavitation model's and the partitioned fallback's: a fresh
/// modal state, the saved start (`2 N + m`), the setup's, the elastic
/// field, the border, the mode scales and the compliance rows' weights
/// (`m N`).
pub(crate) fn monolithic_memory<T: Real>(grid: &Grid<T>, m: usize) -> MemReq {
    let n = grid.len();
    ModalState::<T>::memory(m)
        .and(setup_memory(n))
        .and(scratch_memory(grid))
        .and(MemReq::reals(3 * n + 2 + 3 * m + m * n + grid.n_z()))
        .and(ShapeValues::<T>::memory(grid, m))
}

impl<T: Real, C: CavitationModel<T>, A: AsperityModel<T>> Bearing<T, C, A> {
    /// Solves `request` (a prescribed load) with the modal compliance of
    /// `elastic` in one bordered Newton system (module docs), starting from
    /// and updating the amplitudes of `modal`; the deflection `Ψ a` goes
    /// into `state`. The report's `elastic_iterations` is 1 (one coupled
    /// solve) and `elastic_residual` the final gap residual.
    ///
    /// # Errors
    /// [`InputField::Compliance`] for a compliance that is not modal or a
    /// request without load, and the cavitation model's errors.
    pub(super) fn solve_monolithic(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        modal: &mut ModalState<'_, T>,
        state: &mut FilmState<'_, T>,
        mut mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let not_modal = KernelError::InvalidInput {
            field: InputField::Compliance,
        };
        let (Compliance::Modal { shapes, values }, Some(_)) = (elastic.compliance, request.load)
        else {
            return Err(not_modal);
        };
        let FilmRequest { op, x, warm, .. } = *request;
        let n = self.grid.len();
        let m = values.len();
        let scales = mem.take_reals(m)?;
        let inv_c = T::one() / self.clearance;
        for (w, shape) in scales.iter_mut().zip(shapes.chunks_exact(n)) {
            *w = shape.iter().fold(T::zero(), |s, v| s.max(v.abs())) * inv_c;
            if !(*w > T::zero() && w.is_finite()) {
                return Err(not_modal);
            }
        }
        let shape_values = ShapeValues::new(shapes, &self.grid, &mut mem)?;
        let areas = mem.take_reals(self.grid.n_z())?;
        for (j, a) in areas.iter_mut().enumerate() {
            *a = self.grid.area(j);
        }
        let modes = Modes {
            shapes,
            layout: shape_values,
            values,
            scales,
            offset: elastic.offset,
            p_ref: self.pressure_scale(op),
            r2: self.radius * self.radius,
            clearance: self.clearance,
            weighted: &[],
            areas,
        };
        let weighted = mem.take_reals(m * shape_values.len)?;
        modes.fill_weights(weighted);
        let modes = Modes { weighted, ..modes };
        let border = mem.take_reals(2 + m)?;
        border[..2].copy_from_slice(&x);
        for ((b, a), w) in border[2..]
            .iter_mut()
            .zip(modal.amplitudes.iter())
            .zip(modes.scales)
        {
            *b = *a * *w;
        }
        let field = mem.take_reals(n)?;
        modes.field(&border[2..], field);
        let film = self.request_setup(
            request,
            warm,
            (&mut *state.gap, &mut *state.asperity_pressure),
            Some(field),
            &mut mem,
        )?;
        let scratch = JacobianScratch::new(&self.grid, &mut mem)?;
        let mut setup = ModalSetup::new(film, modes, border, scratch);
        let mut fields = FilmFields {
            pressure: &mut *state.pressure,
            void_fraction: &mut *state.void_fraction,
        };
        let mut balance = self
            .cavitation
            .solve_coupled(&mut setup, &mut fields, mem.reborrow())?;
        balance.elastic_iterations = 1;
        for ((a, b), w) in modal
            .amplitudes
            .iter_mut()
            .zip(&setup.border()[2..])
            .zip(modes.scales)
        {
            *a = *b / *w;
        }
        let equilibrium = self.equilibrium(op, setup.film(), &fields, balance);
        elastic
            .compliance
            .modal_field(modal.amplitudes, &mut state.deflection[..n]);
        equilibrium
    }
}

impl<T: Real, C: CavitationModel<T>, A: AsperityModel<T>> Bearing<T, C, A> {
    /// Whether `request` with `elastic` is solved monolithically: a modal
    /// compliance, a prescribed load, a cavitation model that solves wide
    /// borders, and [`ElasticCoupling::Monolithic`].
    pub(super) fn is_monolithic(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
    ) -> bool {
        C::WIDE_BORDER
            && request.load.is_some()
            && elastic.compliance.modes() > 0
            && self.settings.elastic_coupling == ElasticCoupling::Monolithic
    }

    /// [`Bearing::solve_monolithic`] from the amplitudes of `modal` (fresh
    /// ones on `mem` when `None`), and, where it fails, the partitioned
    /// iteration from the same start: the monolithic Newton falls back
    /// where its line search stalls (far from the solution, where the load
    /// map is strongly nonlinear), the partitioned one re-solves the film at
    /// every trial and reaches further.
    pub(super) fn solve_modal_coupled(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        modal: Option<&mut ModalState<'_, T>>,
        state: &mut FilmState<'_, T>,
        mut mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        match modal {
            Some(modal) => self.solve_modal_from(request, elastic, modal, state, mem),
            None => {
                let mut fresh = ModalState::new(elastic.compliance.modes(), &mut mem)?;
                self.solve_modal_from(request, elastic, &mut fresh, state, mem)
            }
        }
    }

    /// [`Bearing::solve_modal_coupled`] from the amplitudes of `modal`.
    fn solve_modal_from(
        &self,
        request: &FilmRequest<'_, T>,
        elastic: &Elastic<'_, T>,
        modal: &mut ModalState<'_, T>,
        state: &mut FilmState<'_, T>,
        mut mem: Memory<'_, T>,
    ) -> Result<Equilibrium<T>, KernelError> {
        let m = elastic.compliance.modes();
        let n = self.grid.len();
        let saved_pressure = mem.take_reals(n)?;
        let saved_void = mem.take_reals(n)?;
        let saved_amplitudes = mem.take_reals(m)?;
        saved_pressure.copy_from_slice(&state.pressure[..n]);
        saved_void.copy_from_slice(&state.void_fraction[..n]);
        saved_amplitudes.copy_from_slice(modal.amplitudes);
        match self.solve_monolithic(request, elastic, modal, state, mem.reborrow()) {
            Err(e @ KernelError::BufferTooSmall { .. }) => Err(e),
            Err(_) => {
                state.pressure[..n].copy_from_slice(saved_pressure);
                state.void_fraction[..n].copy_from_slice(saved_void);
                modal.amplitudes.copy_from_slice(saved_amplitudes);
                let mut report =
                    self.solve_partitioned(request, elastic, Some(modal), state, mem)?;
                report.balance.elastic_iterations += 1;
                Ok(report)
            }
            ok => ok,
        }
    }
}
