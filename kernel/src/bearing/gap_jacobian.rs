//! The film residual's derivative in the gap, `D = ∂R/∂h`, by coloured
//! forward differences (Curtis, Powell & Reid 1974).
//!
//! The residual of node `k` depends on the gap at `k` and its four grid
//! neighbours only (the face conductances and Couette fluxes take the two
//! nodes of a face, the storage term the node itself; [`crate::film`]), so
//! `D` has five entries per row, one per *slot* (the node, `θ + 1`,
//! `θ − 1`, `z + 1`, `z − 1`). Nodes are coloured such that no two nodes of
//! one colour share a neighbourhood (a distance-2 colouring of the 5-point
//! graph: the optimal pattern `(i + 2j) mod 5`, with greedy repairs at the
//! periodic θ seam when 5 does not divide `Nθ`: 5 colours, or up to 10); the
//! residual of the rows next to a colour, with the gap raised by `δ` at
//! every node of that colour, then gives the slot of every such row (a
//! whole sweep for a pattern colour, a few columns for a seam colour):
//!
//! ```text
//! D[k, s] = (R_k(h + δ e_colour) − R_k(h)) / δ,   colour = colour(neighbour_s(k)).
//! ```
//!
//! A directional derivative `∂R/∂u = D ∂h/∂u` is then five products per
//! node, for any number of directions (the journal position, the modal
//! amplitudes): the residual sweeps per Newton iteration are the colours,
//! not the border unknowns.

use crate::error::KernelError;
use crate::grid::Grid;
use crate::memory::{MemReq, Memory};
use crate::scalar::Real;

/// The stencil slots of a node: itself, `θ + 1`, `θ − 1`, `z + 1`, `z − 1`.
pub(crate) const SLOTS: usize = 5;

/// Most colours of the greedy colouring: at most 12 other nodes lie within
/// grid distance 2 of a node.
const MAX_COLOURS: usize = 13;

/// No node (an axial neighbour past the edge).
const NONE: usize = usize::MAX;

/// The neighbours of node `(i, j)` in slot order ([`NONE`] past an edge).
fn neighbours<T: Real>(grid: &Grid<T>, i: usize, j: usize) -> [usize; SLOTS] {
    let nz = grid.n_z();
    [
        grid.index(i, j),
        grid.index(grid.next(i), j),
        grid.index(grid.prev(i), j),
        if j + 1 < nz {
            grid.index(i, j + 1)
        } else {
            NONE
        },
        if j > 0 { grid.index(i, j - 1) } else { NONE },
    ]
}

/// `D = ∂R/∂h` on caller memory, with the node colouring.
#[derive(Debug)]
pub(crate) struct GapJacobian<'a, T> {
    /// Colour per node.
    colours: &'a mut [u8],
    /// Number of colours.
    count: u8,
    /// Nodes per colour.
    sizes: [usize; MAX_COLOURS],
    /// `D[k, s]` at `s N + k` (slot-major, so that [`GapJacobian::apply`]
    /// runs along contiguous slices), per metre of gap.
    entries: &'a mut [T],
}

impl<'a, T: Real> GapJacobian<'a, T> {
    /// Memory on `n` nodes.
    pub(crate) const fn memory(n: usize) -> MemReq {
        MemReq::reals(SLOTS * n).and(MemReq::flags(n))
    }

    /// The colouring of `grid` (greedy: each node takes the smallest colour
    /// not used within grid distance 2) and zero entries.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] when `memory` is short of [`GapJacobian::memory`].
    pub(crate) fn new(grid: &Grid<T>, memory: &mut Memory<'a, T>) -> Result<Self, KernelError> {
        let n = grid.len();
        let colours = memory.take_flags(n)?;
        let entries = memory.take_reals(SLOTS * n)?;
        entries.fill(T::zero());
        colours.fill(u8::MAX);
        let mut count = 0u8;
        let mut sizes = [0; MAX_COLOURS];
        for i in 0..grid.n_theta() {
            for j in 0..grid.n_z() {
                // Colours used within distance 2: the neighbours' neighbours.
                let mut used = 0u32;
                for a in neighbours(grid, i, j).into_iter().filter(|a| *a != NONE) {
                    let (ai, aj) = (a / grid.n_z(), a % grid.n_z());
                    for b in neighbours(grid, ai, aj).into_iter().filter(|b| *b != NONE) {
                        if colours[b] != u8::MAX {
                            used |= 1 << colours[b];
                        }
                    }
                }
                // The 5-colour pattern where it is free (everywhere but at a
                // θ seam that 5 does not divide), else the smallest free
                // one: at most 12 other nodes lie within distance 2, so a
                // colour below 13 is.
                let pattern = ((i + 2 * j) % 5) as u8;
                let colour = if used & (1 << pattern) == 0 {
                    pattern
                } else {
                    (!used).trailing_zeros() as u8
                };
                colours[grid.index(i, j)] = colour;
                sizes[usize::from(colour)] += 1;
                count = count.max(colour + 1);
            }
        }
        Ok(Self {
            colours,
            count,
            sizes,
            entries,
        })
    }

    /// The number of colours (residual sweeps per evaluation).
    pub(crate) fn colours(&self) -> u8 {
        self.count
    }

    /// Whether colour `colour` is so rare (a θ seam's) that the rows next
    /// to it, at most five per node, are fewer than half the grid: then
    /// they are cheaper evaluated one by one than by a whole sweep.
    pub(crate) fn is_sparse(&self, colour: u8) -> bool {
        let n = self.colours.len();
        10 * self.sizes[usize::from(colour)] < n
    }

    /// Whether node `k` has colour `colour`.
    pub(crate) fn has_colour(&self, k: usize, colour: u8) -> bool {
        self.colours[k] == colour
    }

    /// Takes the slots of colour `colour` from the forward difference
    /// `(perturbed(k) − base[k]) / δ` of one coloured perturbation, where
    /// `perturbed(k)` is the residual of row `k` on the perturbed gap: each
    /// node of the colour is the neighbour of at most five rows, one slot
    /// each, and each row has at most one neighbour of a colour, so every
    /// row next to the colour is evaluated once and no other (the colours
    /// of a θ seam touch a few columns only).
    pub(crate) fn take_colour(
        &mut self,
        grid: &Grid<T>,
        colour: u8,
        base: &[T],
        perturbed: impl Fn(usize) -> T,
        inv_delta: T,
    ) {
        let nz = grid.n_z();
        for i in 0..grid.n_theta() {
            for j in 0..nz {
                if self.colours[i * nz + j] != colour {
                    continue;
                }
                // The rows around node (i, j), and the slot in which each
                // sees it: itself, the row at θ − 1 sees it at θ + 1, …
                let rows = [
                    (i * nz + j, 0),
                    (grid.prev(i) * nz + j, 1),
                    (grid.next(i) * nz + j, 2),
                    (if j > 0 { i * nz + j - 1 } else { NONE }, 3),
                    (if j + 1 < nz { i * nz + j + 1 } else { NONE }, 4),
                ];
                let n = base.len();
                for (k, slot) in rows {
                    if k != NONE {
                        self.entries[slot * n + k] = (perturbed(k) - base[k]) * inv_delta;
                    }
                }
            }
        }
    }

    /// `out = D dh`: the residual's change per unit of a border unknown
    /// that moves the gap by `dh[k]` (m) at node `k`.
    pub(crate) fn apply(&self, grid: &Grid<T>, dh: &[T], out: &mut [T]) {
        let nz = grid.n_z();
        let n = out.len();
        let slot = |s: usize| &self.entries[s * n..(s + 1) * n];
        let (own, next, prev, up, down) = (slot(0), slot(1), slot(2), slot(3), slot(4));
        for i in 0..grid.n_theta() {
            let column = i * nz..(i + 1) * nz;
            let (at_next, at_prev) = (grid.next(i) * nz, grid.prev(i) * nz);
            let o = &mut out[column.clone()];
            let h = &dh[column.clone()];
            let h_next = &dh[at_next..at_next + nz];
            let h_prev = &dh[at_prev..at_prev + nz];
            let (d0, d1, d2) = (
                &own[column.clone()],
                &next[column.clone()],
                &prev[column.clone()],
            );
            for (((((o, h), a), b), d0), (d1, d2)) in o
                .iter_mut()
                .zip(h)
                .zip(h_next)
                .zip(h_prev)
                .zip(d0)
                .zip(d1.iter().zip(d2))
            {
                *o = *d0 * *h + *d1 * *a + *d2 * *b;
            }
            // The axial neighbours, inside the column only.
            let (d3, d4) = (&up[column.clone()], &down[column]);
            for ((o, d), h) in o.iter_mut().zip(d3).zip(&h[1..]) {
                *o += *d * *h;
            }
            for ((o, d), h) in o[1..].iter_mut().zip(&d4[1..]).zip(h) {
                *o += *d * *h;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate alloc;
    use super::*;
    use crate::grid::AxialBoundary;
    use alloc::vec;

    /// No two nodes within grid distance 2 share a colour, on grids whose
    /// θ count is and is not a multiple of 5, and few colours are used.
    #[test]
    fn colouring_separates_every_neighbourhood() {
        for (nt, nz) in [(96, 24), (48, 8), (17, 5), (9, 3), (8, 3)] {
            let grid = Grid::new(nt, nz, 1.0, AxialBoundary::Ambient).unwrap();
            let mut reals = vec![0.0; GapJacobian::<f64>::memory(grid.len()).reals];
            let mut flags = vec![0u8; grid.len()];
            let mut memory = Memory::new(&mut reals, &mut [], &mut flags);
            let jac = GapJacobian::new(&grid, &mut memory).unwrap();
            for i in 0..nt {
                for j in 0..nz {
                    let around = neighbours(&grid, i, j);
                    for (a, &x) in around.iter().enumerate() {
                        for &y in &around[a + 1..] {
                            if x != NONE && y != NONE && x != y {
                                assert_ne!(
                                    jac.colours[x], jac.colours[y],
                                    "{nt}×{nz} at ({i}, {j})"
                                );
                            }
                        }
                    }
                }
            }
            // The pattern's 5 where 5 divides Nθ, a few more for the seam.
            let most = if nt % 5 == 0 { 5 } else { 10 };
            assert!(
                jac.colours() <= most,
                "{nt}×{nz}: {} colours",
                jac.colours()
            );
        }
    }
}
