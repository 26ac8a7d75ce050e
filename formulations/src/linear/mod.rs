//! Linear solvers of the reduced Newton system of the complementarity film.
//!
//! After the local elimination of the pair conditions
//! ([`crate::complementarity`]) the Newton system has one unknown per node
//! and the 5-point sparsity of the mass balance on the θ-periodic grid
//! (axial-fastest numbering, `k = i n_z + j`):
//!
//! ```text
//! (A u)_k = c_k u_k + n_k u_{k+1} + s_k u_{k−1} + e_k u_{(i+1 mod n_θ), j} + w_k u_{(i−1 mod n_θ), j},
//! ```
//!
//! stored as five node arrays ([`Stencil`]; the axial coefficients are 0 at
//! the edges). A [`LinearSolver`] is chosen at compile time like the other
//! plug-ins: it states its memory, carves its factor storage from the
//! caller's [`Memory`] once per solve ([`LinearSolver::factors`]), and the
//! factorisation ([`Factorization`]) can then be refreshed any number of
//! times and applied to any number of right-hand sides.
//!
//! [`BlockCyclic`] is the dense block-tridiagonal-cyclic LU of
//! [`bigend_kernel::linalg`]: `O(n_θ n_z³)` work, `O(n_θ n_z²)` memory, no
//! allocation, available everywhere (also without `alloc`).
//!
//! `SparseLu` (module `sparse_lu`, feature `sparse`, on faer) is a sparse
//! direct LU with a nested-dissection ordering of the grid, its symbolic
//! analysis kept in the solver value: `O((n_θ n_z)^1.5)` work,
//! `O(n_θ n_z log(n_θ n_z))` memory, heap storage.

use bigend_kernel::Real;
use bigend_kernel::error::KernelError;
use bigend_kernel::grid::Grid;
use bigend_kernel::linalg::{
    BlockCyclicLu, LinalgError, block_cyclic_factor_len, block_cyclic_pivots_len,
    factor_block_cyclic,
};
use bigend_kernel::memory::{MemReq, Memory};

#[cfg(feature = "sparse")]
pub mod sparse_lu;
#[cfg(feature = "sparse")]
pub use sparse_lu::SparseLu;

/// The reduced Newton matrix as five node arrays (module docs).
#[derive(Debug, Clone, Copy)]
pub struct Stencil<'a, T> {
    /// Nodes around the circumference `n_θ`.
    pub n_theta: usize,
    /// Nodes across the width `n_z`.
    pub n_z: usize,
    /// `c_k`, the node's own coefficient.
    pub centre: &'a [T],
    /// `n_k`, coefficient of the axial neighbour `j + 1` (0 at the edge).
    pub z_next: &'a [T],
    /// `s_k`, coefficient of the axial neighbour `j − 1` (0 at the edge).
    pub z_prev: &'a [T],
    /// `e_k`, coefficient of the circumferential neighbour `i + 1`.
    pub theta_next: &'a [T],
    /// `w_k`, coefficient of the circumferential neighbour `i − 1`.
    pub theta_prev: &'a [T],
    /// 1 where the row's unknown is a pressure increment: an elliptic
    /// (diffusion) row, the space multigrid coarsens; 0 for transport rows
    /// (a void-fraction increment) and fixed nodes. Direct solvers ignore it.
    pub elliptic: &'a [u8],
}

impl<T: Real> Stencil<'_, T> {
    /// Number of unknowns `n_θ n_z`.
    #[must_use]
    pub fn len(&self) -> usize {
        self.n_theta * self.n_z
    }

    /// Whether the stencil has no nodes.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `y = A x`.
    ///
    /// Column by column (`apply_column_lanes`).
    pub fn apply(&self, x: &[T], y: &mut [T]) {
        self.apply_lanes::<1>(x, y);
    }

    /// `y = A x` for `L` vectors at once, stored by node (lane `l` of node
    /// `k` at `k L + l`): each lane summed as [`Stencil::apply`] sums it.
    pub fn apply_lanes<const L: usize>(&self, x: &[T], y: &mut [T]) {
        let span = self.n_z * L;
        for (i, y) in y[..self.len() * L].chunks_exact_mut(span).enumerate() {
            self.apply_column_lanes::<L>(i, x, y);
        }
    }

    /// Row `(i, j)` of `A x` in lane `lane` of `L` vectors stored by node
    /// ([`Stencil::apply_lanes`]), summed in the order of
    /// `apply_column_lanes`.
    #[must_use]
    pub fn row_lane<const L: usize>(&self, i: usize, j: usize, x: &[T], lane: usize) -> T {
        let (nt, nz) = (self.n_theta, self.n_z);
        let k = i * nz + j;
        let (next, prev) = ((i + 1) % nt * nz + j, (i + nt - 1) % nt * nz + j);
        let at = |node: usize| x[node * L + lane];
        let mut y =
            self.centre[k] * at(k) + self.theta_next[k] * at(next) + self.theta_prev[k] * at(prev);
        if j + 1 < nz {
            y += self.z_next[k] * at(k + 1);
        }
        if j > 0 {
            y += self.z_prev[k] * at(k - 1);
        }
        y
    }

    /// Column `i` of `A x` (one circumferential index, the `n_z` rows
    /// `i n_z … i n_z + n_z − 1`) for `L` vectors stored by node
    /// ([`Stencil::apply_lanes`]) into `y`, which holds the column's `n_z L`
    /// values.
    ///
    /// The inner loops run over contiguous axial slices without branches;
    /// each row sums its terms in the order centre, `θ + 1`, `θ − 1`,
    /// `z + 1`, `z − 1`.
    fn apply_column_lanes<const L: usize>(&self, i: usize, x: &[T], y: &mut [T]) {
        let (nt, nz) = (self.n_theta, self.n_z);
        let span = nz * L;
        fn col<T>(a: &[T], i: usize, len: usize) -> &[T] {
            &a[i * len..(i + 1) * len]
        }
        let (next, prev) = ((i + 1) % nt, (i + nt - 1) % nt);
        let (xc, xn, xp) = (col(x, i, span), col(x, next, span), col(x, prev, span));
        let (c, tn, tp) = (
            col(self.centre, i, nz),
            col(self.theta_next, i, nz),
            col(self.theta_prev, i, nz),
        );
        let (zn, zp) = (col(self.z_next, i, nz), col(self.z_prev, i, nz));
        let (xc, xn, xp) = (
            xc.as_chunks::<L>().0,
            xn.as_chunks::<L>().0,
            xp.as_chunks::<L>().0,
        );
        let yc = y[..span].as_chunks_mut::<L>().0;
        let neighbours = xc.iter().zip(xn).zip(xp);
        for ((y, c), (((xc, xn), xp), (tn, tp))) in
            yc.iter_mut().zip(c).zip(neighbours.zip(tn.iter().zip(tp)))
        {
            for l in 0..L {
                y[l] = *c * xc[l] + *tn * xn[l] + *tp * xp[l];
            }
        }
        let last = nz.saturating_sub(1);
        for ((y, zn), above) in yc[..last].iter_mut().zip(zn).zip(&xc[1..]) {
            for l in 0..L {
                y[l] += *zn * above[l];
            }
        }
        for ((y, zp), below) in yc.iter_mut().skip(1).zip(&zp[1..]).zip(xc) {
            for l in 0..L {
                y[l] += *zp * below[l];
            }
        }
    }
}

/// When the Newton iteration refreshes a [`Factorization`], and how it uses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refresh {
    /// An exact factorisation at every Newton iteration, solved directly.
    EveryIteration,
    /// An exact factorisation kept over Newton iterations as the
    /// preconditioner of GMRES on the current Jacobian, while GMRES
    /// converges within [`LinearSolver::KRYLOV_MAX`] iterations; then
    /// refactored and solved directly. Pays where a factorisation costs many
    /// solves.
    WhileKrylovConverges,
    /// An approximate inverse (multigrid), the preconditioner of GMRES:
    /// rebuilt at a Newton iteration whose active set moved or where GMRES
    /// did not converge with it, kept otherwise (`complementarity` module
    /// docs, "Kept preconditioners").
    Preconditioner,
}

/// A solver of the reduced system (module docs).
pub trait LinearSolver<T: Real> {
    /// Name in reports and case files.
    const NAME: &'static str;
    /// How the Newton iteration refreshes and uses the factorisation.
    const REFRESH: Refresh;
    /// Most GMRES iterations per Newton iteration (unused by
    /// [`Refresh::EveryIteration`] except for its memory).
    const KRYLOV_MAX: usize;
    /// The factor storage of one solve.
    type Factors<'w>: Factorization<T>
    where
        Self: 'w,
        T: 'w;

    /// Memory [`LinearSolver::factors`] carves for `grid`.
    fn memory(&self, grid: &Grid<T>) -> MemReq;

    /// Factor storage for `grid`, carved from `memory` (nothing factored yet).
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] when `memory` is short.
    fn factors<'w, 'm: 'w>(
        &'w self,
        grid: &Grid<T>,
        memory: &mut Memory<'m, T>,
    ) -> Result<Self::Factors<'w>, KernelError>;
}

/// A factorisation that can be refreshed and applied.
pub trait Factorization<T> {
    /// Factors `a` (overwriting any earlier factorisation).
    ///
    /// # Errors
    /// [`KernelError::Linear`] for a singular matrix.
    fn factor(&mut self, a: &Stencil<'_, T>) -> Result<(), KernelError>;

    /// Overwrites `rhs` with `A⁻¹ rhs` for the last factored `A`.
    ///
    /// # Errors
    /// [`KernelError::Linear`] when nothing has been factored or `rhs` is short.
    fn solve(&mut self, rhs: &mut [T]) -> Result<(), KernelError>;

    /// Overwrites each column of `columns` (column `c` at `c n`, `n` the
    /// matrix's unknowns) with `A⁻¹` of it, as [`Factorization::solve`]
    /// does one at a time (the default); a solver may take several columns
    /// in one pass, with the same result to the bit.
    ///
    /// # Errors
    /// As [`Factorization::solve`]; [`KernelError::BufferTooSmall`] when
    /// `columns` is not a whole number of columns.
    fn solve_columns(&mut self, columns: &mut [T], n: usize) -> Result<(), KernelError> {
        if check_columns(columns, n)? > 0 {
            for column in columns.chunks_exact_mut(n) {
                self.solve(column)?;
            }
        }
        Ok(())
    }
}

/// Checks that a right-hand side holds the `n` unknowns.
///
/// # Errors
/// [`KernelError::BufferTooSmall`] when it is short.
pub fn check_rhs<T>(rhs: &[T], n: usize) -> Result<(), KernelError> {
    bigend_kernel::error::check_len("right-hand side", rhs, n)
}

/// The number of columns of `n` unknowns in `columns`.
///
/// # Errors
/// [`KernelError::BufferTooSmall`] when `columns` is not a whole number of
/// them (or not empty with `n = 0`).
pub fn check_columns<T>(columns: &[T], n: usize) -> Result<usize, KernelError> {
    let len = columns.len();
    match (len.checked_div(n), len.checked_rem(n)) {
        (Some(count), Some(0)) => Ok(count),
        _ if len == 0 => Ok(0),
        _ => Err(KernelError::BufferTooSmall {
            which: "columns",
            needed: len.div_ceil(n.max(1)) * n.max(1),
            got: len,
        }),
    }
}

/// The dense block-tridiagonal-cyclic LU ([`bigend_kernel::linalg`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BlockCyclic;

/// Factor storage of [`BlockCyclic`].
#[derive(Debug)]
pub struct BlockCyclicFactors<'w, T> {
    n_theta: usize,
    n_z: usize,
    diag: &'w mut [T],
    lower: &'w mut [T],
    upper: &'w mut [T],
    factors: &'w mut [T],
    pivots: &'w mut [usize],
    factored: bool,
}

impl<T: Real> LinearSolver<T> for BlockCyclic {
    const NAME: &'static str = "block-cyclic";
    // A solve costs about a fifth of a factorisation here, and GMRES
    // preconditioned by the factors of an earlier Newton iteration needed
    // 4–8 iterations: measured on an hp-steel-12500 cycle, 2198 instead of
    // 6110 factorisations took 13.3 s of CPU instead of 10.4 s.
    const REFRESH: Refresh = Refresh::EveryIteration;
    const KRYLOV_MAX: usize = 1;
    type Factors<'w>
        = BlockCyclicFactors<'w, T>
    where
        T: 'w;

    fn memory(&self, grid: &Grid<T>) -> MemReq {
        Self::memory_for(grid.n_theta(), grid.n_z())
    }

    fn factors<'w, 'm: 'w>(
        &'w self,
        grid: &Grid<T>,
        memory: &mut Memory<'m, T>,
    ) -> Result<BlockCyclicFactors<'w, T>, KernelError> {
        Self::factors_for(grid.n_theta(), grid.n_z(), memory)
    }
}

impl BlockCyclic {
    /// [`LinearSolver::memory`] for an `n_theta × n_z` grid.
    #[must_use]
    pub const fn memory_for(n_theta: usize, n_z: usize) -> MemReq {
        let n = n_theta.saturating_mul(n_z);
        MemReq::reals(
            n.saturating_mul(n_z)
                .saturating_add(2 * n)
                .saturating_add(block_cyclic_factor_len(n_theta, n_z)),
        )
        .and(MemReq::indices(block_cyclic_pivots_len(n_theta, n_z)))
    }

    /// [`LinearSolver::factors`] for an `n_theta × n_z` grid.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] when `memory` is short.
    pub fn factors_for<'w, T: Real>(
        n_theta: usize,
        n_z: usize,
        memory: &mut Memory<'w, T>,
    ) -> Result<BlockCyclicFactors<'w, T>, KernelError> {
        let (n, nt, nz) = (n_theta * n_z, n_theta, n_z);
        memory.check(Self::memory_for(nt, nz))?;
        Ok(BlockCyclicFactors {
            n_theta: nt,
            n_z: nz,
            diag: memory.take_reals(n * nz)?,
            lower: memory.take_reals(n)?,
            upper: memory.take_reals(n)?,
            factors: memory.take_reals(block_cyclic_factor_len(nt, nz))?,
            pivots: memory.take_indices(block_cyclic_pivots_len(nt, nz))?,
            factored: false,
        })
    }
}

impl<T: Real> Factorization<T> for BlockCyclicFactors<'_, T> {
    fn factor(&mut self, a: &Stencil<'_, T>) -> Result<(), KernelError> {
        let (nt, nz) = (self.n_theta, self.n_z);
        self.factored = false;
        self.diag.fill(T::zero());
        for i in 0..nt {
            let block = &mut self.diag[i * nz * nz..(i + 1) * nz * nz];
            for j in 0..nz {
                let k = i * nz + j;
                block[j * nz + j] = a.centre[k];
                if j + 1 < nz {
                    block[j * nz + j + 1] = a.z_next[k];
                }
                if j > 0 {
                    block[j * nz + j - 1] = a.z_prev[k];
                }
            }
        }
        self.lower.copy_from_slice(&a.theta_prev[..nt * nz]);
        self.upper.copy_from_slice(&a.theta_next[..nt * nz]);
        factor_block_cyclic(
            nt,
            nz,
            self.lower,
            self.diag,
            self.upper,
            self.factors,
            self.pivots,
        )?;
        self.factored = true;
        Ok(())
    }

    fn solve(&mut self, rhs: &mut [T]) -> Result<(), KernelError> {
        if !self.factored {
            return Err(LinalgError::NotFactored.into());
        }
        BlockCyclicLu {
            n: self.n_theta,
            m: self.n_z,
            lower: self.lower,
            diag: self.diag,
            upper: self.upper,
            factors: self.factors,
            pivots: self.pivots,
        }
        .solve(rhs)?;
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    extern crate alloc;

    use super::*;
    use alloc::vec;
    use alloc::vec::Vec;
    use bigend_kernel::grid::{AxialBoundary, Grid};

    /// A diagonally dominant nonsymmetric stencil with an identity edge row.
    pub(crate) fn stencil_arrays(nt: usize, nz: usize) -> [Vec<f64>; 5] {
        let node = |k: usize| -> [f64; 5] {
            let (i, j) = (k / nz, k % nz);
            let h = 1.0 + 0.5 * (i as f64).sin();
            match j {
                0 => [1.0, 0.0, 0.0, 0.0, 0.0],
                _ if j + 1 == nz => [4.5 * h, 0.0, -h, -0.7 * h, -1.3 * h],
                _ => [4.5 * h, -h, -h, -0.7 * h, -1.3 * h],
            }
        };
        core::array::from_fn(|c| (0..nt * nz).map(|k| node(k)[c]).collect())
    }

    /// The stencil of five arrays (centre, z + 1, z − 1, θ + 1, θ − 1).
    pub(crate) fn stencil(nt: usize, nz: usize, a: &[Vec<f64>; 5]) -> Stencil<'_, f64> {
        Stencil {
            n_theta: nt,
            n_z: nz,
            centre: &a[0],
            z_next: &a[1],
            z_prev: &a[2],
            theta_next: &a[3],
            theta_prev: &a[4],
            elliptic: &[],
        }
    }

    #[test]
    fn block_cyclic_inverts_the_stencil() {
        let (nt, nz) = (9, 5);
        let grid = Grid::<f64>::new(nt, nz, 1.0, AxialBoundary::Ambient).unwrap();
        let a = stencil_arrays(nt, nz);
        let stencil = stencil(nt, nz, &a);
        let req = LinearSolver::<f64>::memory(&BlockCyclic, &grid);
        let (mut reals, mut idx) = (vec![0.0; req.reals], vec![0; req.indices]);
        let mut mem = Memory::new(&mut reals, &mut idx, &mut []);
        let mut lu = BlockCyclic.factors(&grid, &mut mem).unwrap();
        let x: Vec<f64> = (0..nt * nz).map(|k| (k as f64 * 0.37).cos()).collect();
        let mut b = vec![0.0; nt * nz];
        stencil.apply(&x, &mut b);
        assert!(lu.solve(&mut b.clone()).is_err(), "solve before factor");
        lu.factor(&stencil).unwrap();
        lu.solve(&mut b).unwrap();
        for (u, v) in b.iter().zip(&x) {
            assert!((u - v).abs() < 1e-12, "{u} vs {v}");
        }
    }
}
