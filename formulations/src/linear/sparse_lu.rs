//! Sparse direct LU of the reduced Newton system, on faer (feature `sparse`).
//!
//! **Algorithm.** The 5-point periodic stencil ([`Stencil`]) is copied into
//! a compressed-column matrix `A` whose pattern is the full stencil of
//! every node: Dirichlet (identity) rows and the couplings to fixed nodes
//! are explicit zeros, so the pattern depends on the grid only. `A` is
//! factored `P A Q = L U` by faer's supernodal LU with partial pivoting
//! (`faer::sparse::linalg::lu::supernodal`), `Q` the fill-reducing column
//! ordering, `P` the row pivoting of each numeric factorisation. The
//! symbolic analysis (ordering, column elimination tree and column counts
//! of `AᵀA`, supernodes; an upper bound of the fill of any row pivoting) is
//! done once per grid and kept in the [`SparseLu`] value, keyed by
//! `(n_θ, n_z)`: it serves every numeric factorisation of every Newton
//! iteration, solve and time step on that grid (a solve on another grid
//! replaces it). The numeric factorisation copies the stencil into the
//! values of `A` and `Aᵀ` through precomputed slots and refactors into
//! the factor storage of the last one. The Newton iteration keeps a
//! factorisation as the GMRES preconditioner while GMRES converges
//! ([`Refresh::WhileKrylovConverges`]).
//!
//! **Ordering.** [`Ordering::NestedDissection`] (the default) is computed
//! from the structured grid, no graph algorithm: the cylinder is cut by two
//! axial bands (at θ-index 0 and `n_θ/2`) into two rectangles, and each
//! rectangle recursively in two halves by a band across its longer side
//! (an axial band or a θ-segment band), down to leaves of at most 16 nodes;
//! the halves are numbered first and the separator last. A band is two grid
//! lines wide: one line separates the 5-point graph of `A`, but the
//! supernodal symbolic LU bounds the fill by the Cholesky factor of `AᵀA`,
//! whose 13-point graph needs two (one-line separators gave 4–17× slower
//! factorisations than COLAMD). It replaces faer's COLAMD
//! ([`Ordering::Colamd`]), which has no notion of the cylinder: measured
//! on a test stencil (faer without `std`, as built here; one run on a
//! shared 2-core machine under load, best of 5), numeric factorisation /
//! solve
//!
//! | grid      | nested dissection | COLAMD          | block-cyclic     |
//! |-----------|-------------------|-----------------|------------------|
//! | 96 × 24   | 2.5 / 0.18 ms     | 2.3 / 0.14 ms   | 1.1 / 0.16 ms    |
//! | 96 × 40   | 8.4 / 0.34 ms     | 8.7 / 0.49 ms   | 12 / 0.8 ms      |
//! | 192 × 48  | 16 / 1.4 ms       | 26 / 1.7 ms     | 26 / 2.5 ms      |
//! | 384 × 96  | 169 / 12 ms       | 176 / 10 ms     | 396 / 33 ms      |
//! | 768 × 192 | 1.21 s / 51 ms    | 2.64 s / 81 ms  | —                |
//!
//! and symbolic analysis 180 ms instead of 415 ms at 768 × 192. faer's
//! own entry point (`factorize_symbolic_lu`) picks the simplicial LU below
//! a flop-per-entry threshold, which is what made its small grids slow (6
//! ms at 96 × 24): [`Method::Supernodal`] is always used here (the
//! simplicial LU, [`Method::Simplicial`], is 2–5× slower from 96 × 24 up).
//! With faer's `std` feature (not enabled: runtime SIMD dispatch and
//! thread-local gemm buffers) the supernodal factorisations were about
//! 1.7× faster (nested dissection 1.4 ms at 96 × 24, 88 ms at 384 × 96,
//! 0.72 s at 768 × 192).
//!
//! **Memory** (heap, owned by the [`SparseLu`] value, not carved from the
//! caller's [`Memory`]: [`LinearSolver::memory`] is empty): the pattern
//! (`n + 1 + nnz` indices, `nnz ≈ 5 n`), the slots of the stencil
//! coefficients (`10 n` indices), the values of `A` and `Aᵀ` (`2 nnz`
//! scalars), four permutations (`4 n` indices), the supernodal symbolic
//! structure, the factors `L` and `U` (`O(n log n)` with nested
//! dissection) and faer's scratch for one factorisation and one solve.
//!
//! **Allocation.** After the first factorisation on a grid, the simplicial
//! LU allocates nothing (it refills its vectors in place; tested). The
//! supernodal LU does allocate at every numeric factorisation: faer
//! collects the update matrices of the supernodes in fresh vectors, and
//! without faer's `std` feature gemm allocates its packing buffer at every
//! call (`formulations/tests/verification/no_alloc.rs` counts them: 40
//! steps of a 48 × 9 bearing, 24852 allocations of 3.9 GB in all; with
//! faer's `std`, 20064 allocations of 14 MB). The solve allocates nothing.
//!
//! **Numbers** (`benches/benches/scaling.rs`, group `linear_scaling`: cold
//! steady solves of the default bearing, ε = 0.6, median of 10, on a shared
//! 2-core machine under a load of about 5, so ±20 %):
//!
//! | grid      | block-cyclic | sparse LU (ND) | sparse LU (COLAMD) |
//! |-----------|--------------|----------------|--------------------|
//! | 96 × 24   | 0.030 s      | 0.041 s        | 0.057 s            |
//! | 192 × 48  | 0.59 s       | 0.31 s         | 0.47 s             |
//! | 384 × 96  | 7.3 s        | 3.4 s          | 3.9 s              |
//! | 768 × 192 | (≈ 2 min)    | 24.7 s         | —                  |
//!
//! Fitted in the node count `N = n_θ n_z`: block-cyclic `∝ N^1.98`, sparse LU
//! `∝ N^1.56` (nested dissection's `N^1.5`). The sparse LU is faster from
//! about 3600 nodes on (log-log interpolation between 96 × 24 and 192 × 48;
//! e.g. 120 × 30), so on the 120 × 40 grid of `fixtures/ld1-eps06.toml`.

extern crate alloc;

use alloc::vec;
use alloc::vec::Vec;
use core::cell::{RefCell, RefMut};

use bigend_kernel::Real;
use bigend_kernel::error::KernelError;
use bigend_kernel::grid::Grid;
use bigend_kernel::linalg::LinalgError;
use bigend_kernel::memory::{MemReq, Memory};
use bigend_kernel::scalar::all_finite;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::factor::PartialPivLuParams;
use faer::mat::MatMut;
use faer::perm::PermRef;
use faer::sparse::linalg::lu::simplicial::{
    self, SimplicialLu, factorize_simplicial_numeric_lu, factorize_simplicial_numeric_lu_scratch,
};
use faer::sparse::linalg::lu::supernodal::{
    self, SupernodalLu, SymbolicSupernodalLu, factorize_supernodal_numeric_lu,
    factorize_supernodal_numeric_lu_scratch, factorize_supernodal_symbolic_lu,
    factorize_supernodal_symbolic_lu_scratch,
};
use faer::sparse::linalg::lu::{LuSymbolicParams, factorize_symbolic_lu};
use faer::sparse::linalg::{LuError, SymbolicSupernodalParams, qr};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::traits::ComplexField;
use faer::{Conj, Par, Spec};

use super::{Factorization, LinearSolver, Refresh, Stencil};

/// The fill-reducing column ordering of [`SparseLu`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ordering {
    /// Nested dissection of the θ-periodic grid (module docs).
    #[default]
    NestedDissection,
    /// faer's COLAMD of the sparsity pattern.
    Colamd,
}

/// The numeric factorisation of [`SparseLu`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Left-looking column-by-column LU (Gilbert–Peierls).
    Simplicial,
    /// Supernodal LU on dense blocks.
    #[default]
    Supernodal,
}

/// Sparse direct LU with partial pivoting (faer) of the reduced Newton
/// system; the symbolic analysis of the last grid is cached in the value
/// (module docs).
#[derive(Debug, Default)]
pub struct SparseLu<T = f64> {
    ordering: Ordering,
    method: Method,
    cache: RefCell<Option<Cache<T>>>,
}

impl<T> SparseLu<T> {
    /// With the fill-reducing `ordering` and the numeric `method`.
    #[must_use]
    pub const fn new(ordering: Ordering, method: Method) -> Self {
        Self {
            ordering,
            method,
            cache: RefCell::new(None),
        }
    }

    /// With the default ordering and the numeric `method`.
    #[must_use]
    pub const fn with_method(method: Method) -> Self {
        Self::new(Ordering::NestedDissection, method)
    }

    /// The fill-reducing ordering.
    #[must_use]
    pub const fn ordering(&self) -> Ordering {
        self.ordering
    }

    /// The numeric method.
    #[must_use]
    pub const fn method(&self) -> Method {
        self.method
    }
}

/// A solver with the same ordering and method and no analysis yet (the
/// cache is storage, not part of the value).
impl<T> Clone for SparseLu<T> {
    fn clone(&self) -> Self {
        Self::new(self.ordering, self.method)
    }
}

/// Equal ordering and method (the cache is storage, not part of the value).
impl<T> PartialEq for SparseLu<T> {
    fn eq(&self, other: &Self) -> bool {
        (self.ordering, self.method) == (other.ordering, other.method)
    }
}

/// Marks a stencil coefficient outside the grid (axial edges).
const NONE: usize = usize::MAX;

/// The symbolic analysis and the factor storage of one grid.
struct Cache<T> {
    n_theta: usize,
    n_z: usize,
    /// CSC pattern of `A` (structurally symmetric: also that of `Aᵀ`).
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Slot of each stencil coefficient (centre, z_next, z_prev,
    /// theta_next, theta_prev; node-major) in `values` and `values_t`.
    slot: [Vec<usize>; 5],
    slot_t: [Vec<usize>; 5],
    /// Values of `A` and of `Aᵀ` (the supernodal LU reads both).
    values: Vec<T>,
    values_t: Vec<T>,
    /// The fill-reducing column ordering `Q` (`col_perm[new] = old`).
    col_perm: Vec<usize>,
    col_perm_inv: Vec<usize>,
    /// The row pivoting `P` of the last factorisation.
    row_perm: Vec<usize>,
    row_perm_inv: Vec<usize>,
    numeric: Numeric<T>,
    /// faer's scratch of one factorisation or one solve.
    stack: RefCell<MemBuffer>,
    /// Whether `numeric` holds the factors of a matrix.
    factored: bool,
}

impl<T> core::fmt::Debug for Cache<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Cache")
            .field("n_theta", &self.n_theta)
            .field("n_z", &self.n_z)
            .field("nnz", &self.row_idx.len())
            .field("factored", &self.factored)
            .finish_non_exhaustive()
    }
}

/// The numeric factors, with the supernodal symbolic structure.
enum Numeric<T> {
    Simplicial(SimplicialLu<usize, T>),
    Supernodal {
        symbolic: SymbolicSupernodalLu<usize>,
        lu: SupernodalLu<usize, T>,
    },
}

/// The column of `A` of coefficient array `a` (stencil order) in row `k`.
fn column(a: usize, k: usize, nt: usize, nz: usize) -> usize {
    let (i, j) = (k / nz, k % nz);
    match a {
        0 => k,
        1 if j + 1 < nz => k + 1,
        2 if j > 0 => k - 1,
        3 => ((i + 1) % nt) * nz + j,
        4 => ((i + nt - 1) % nt) * nz + j,
        _ => NONE,
    }
}

/// CSC pattern of `(major, minor)` pairs of the stencil coefficients and
/// the slot of each coefficient: `major` is the column of `A` (`transpose`
/// false) or the row (`transpose`: the CSC of `Aᵀ`).
fn pattern(nt: usize, nz: usize, transpose: bool) -> (Vec<usize>, Vec<usize>, [Vec<usize>; 5]) {
    let n = nt * nz;
    let mut entries = Vec::with_capacity(5 * n);
    for a in 0..5 {
        for k in 0..n {
            let c = column(a, k, nt, nz);
            if c != NONE {
                let (major, minor) = if transpose { (k, c) } else { (c, k) };
                entries.push((major, minor, a, k));
            }
        }
    }
    entries.sort_unstable();
    let mut col_ptr = vec![0; n + 1];
    let mut row_idx = Vec::with_capacity(entries.len());
    let mut slot: [Vec<usize>; 5] = core::array::from_fn(|_| vec![NONE; n]);
    let mut last = (NONE, NONE);
    for &(major, minor, a, k) in &entries {
        if (major, minor) != last {
            row_idx.push(minor);
            col_ptr[major + 1] = row_idx.len();
            last = (major, minor);
        }
        slot[a][k] = row_idx.len() - 1;
    }
    for c in 1..=n {
        col_ptr[c] = col_ptr[c].max(col_ptr[c - 1]);
    }
    (col_ptr, row_idx, slot)
}

/// Nested dissection of the `nt × nz` θ-periodic grid: `order[new] = old`
/// (module docs).
fn nested_dissection(nt: usize, nz: usize) -> Vec<usize> {
    let mut order = Vec::with_capacity(nt * nz);
    if nt < 2 * (SEPARATOR + 1) {
        order.extend(0..nt * nz);
        return order;
    }
    // Two axial bands cut the cylinder into two rectangles.
    let half = nt / 2;
    dissect(&mut order, nz, (SEPARATOR, half), (0, nz));
    dissect(&mut order, nz, (half + SEPARATOR, nt), (0, nz));
    for i in (half..half + SEPARATOR).chain(0..SEPARATOR) {
        order.extend((0..nz).map(|j| i * nz + j));
    }
    order
}

/// Leaves of the dissection: ordered naturally.
const LEAF: usize = 16;

/// Width of a separator in grid lines: 2 separates the graph of `AᵀA`
/// (13-point), on which the symbolic LU bounds the fill of any pivoting.
const SEPARATOR: usize = 2;

/// Orders the rectangle `θ ∈ [i0, i1) × z ∈ [j0, j1)`: its two halves, then
/// the separator band across its longer side.
fn dissect(order: &mut Vec<usize>, nz: usize, (i0, i1): (usize, usize), (j0, j1): (usize, usize)) {
    let (a, b) = (i1.saturating_sub(i0), j1.saturating_sub(j0));
    if a == 0 || b == 0 {
        return;
    }
    if a * b <= LEAF || a.max(b) < SEPARATOR + 2 {
        for i in i0..i1 {
            order.extend((j0..j1).map(|j| i * nz + j));
        }
    } else if a >= b {
        let mid = i0 + (a - SEPARATOR) / 2;
        dissect(order, nz, (i0, mid), (j0, j1));
        dissect(order, nz, (mid + SEPARATOR, i1), (j0, j1));
        for i in mid..mid + SEPARATOR {
            order.extend((j0..j1).map(|j| i * nz + j));
        }
    } else {
        let mid = j0 + (b - SEPARATOR) / 2;
        dissect(order, nz, (i0, i1), (j0, mid));
        dissect(order, nz, (i0, i1), (mid + SEPARATOR, j1));
        for j in mid..mid + SEPARATOR {
            order.extend((i0..i1).map(|i| i * nz + j));
        }
    }
}

/// A failure of faer's analysis or storage (out of memory, index
/// overflow): the factor storage could not be set up.
fn storage_error<E>(_: E) -> KernelError {
    KernelError::CapacityExceeded {
        which: "sparse LU storage (faer)",
        capacity: 0,
    }
}

/// A numeric factorisation that failed: no pivot at elimination step
/// `index` (in the column ordering), or storage.
fn lu_error(e: LuError) -> KernelError {
    match e {
        LuError::SymbolicSingular { index } => LinalgError::Singular {
            block: 0,
            row: index,
        }
        .into(),
        LuError::Generic(e) => storage_error(e),
    }
}

impl<T: Real + ComplexField> Cache<T> {
    fn new(nt: usize, nz: usize, ordering: Ordering, method: Method) -> Result<Self, KernelError> {
        let n = nt * nz;
        let (col_ptr, row_idx, slot) = pattern(nt, nz, false);
        let (col_ptr_t, row_idx_t, slot_t) = pattern(nt, nz, true);
        debug_assert!(col_ptr == col_ptr_t && row_idx == row_idx_t);
        let a = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let (col_perm, col_perm_inv) = match ordering {
            Ordering::NestedDissection => {
                let fwd = nested_dissection(nt, nz);
                let mut inv = vec![0; n];
                for (new, &old) in fwd.iter().enumerate() {
                    inv[old] = new;
                }
                (fwd, inv)
            }
            Ordering::Colamd => {
                let symbolic =
                    factorize_symbolic_lu(a, LuSymbolicParams::default()).map_err(storage_error)?;
                let (fwd, inv) = symbolic.col_perm().arrays();
                (fwd.to_vec(), inv.to_vec())
            }
        };
        let perm = PermRef::new_checked(&col_perm, &col_perm_inv, n);
        let par = Par::Seq;
        let params: Spec<PartialPivLuParams, T> = Default::default();
        let (numeric, req) = match method {
            Method::Simplicial => (
                Numeric::Simplicial(SimplicialLu::new()),
                factorize_simplicial_numeric_lu_scratch::<usize, T>(n, n)
                    .or(simplicial::solve_in_place_scratch::<usize, T>(n, 1, par)),
            ),
            Method::Supernodal => {
                let mut etree = vec![0usize; n];
                let mut post = vec![0usize; n];
                let mut col_counts = vec![0usize; n];
                let mut min_col = vec![0usize; n];
                let mut mem = MemBuffer::try_new(StackReq::any_of(&[
                    qr::col_etree_scratch::<usize>(n, n),
                    qr::postorder_scratch::<usize>(n),
                    qr::column_counts_aat_scratch::<usize>(n, n),
                    factorize_supernodal_symbolic_lu_scratch::<usize>(n, n),
                ]))
                .map_err(storage_error)?;
                let stack = MemStack::new(&mut mem);
                let etree = qr::col_etree(a, Some(perm), &mut etree, stack);
                qr::postorder(&mut post, etree, stack);
                qr::column_counts_ata(
                    &mut col_counts,
                    &mut min_col,
                    a,
                    Some(perm),
                    etree,
                    &post,
                    stack,
                );
                let symbolic = factorize_supernodal_symbolic_lu(
                    a,
                    Some(perm),
                    &min_col,
                    etree,
                    &col_counts,
                    stack,
                    SymbolicSupernodalParams::default(),
                )
                .map_err(storage_error)?;
                let req = factorize_supernodal_numeric_lu_scratch::<usize, T>(&symbolic, params)
                    .or(supernodal::solve_in_place_scratch::<usize, T>(n, 1, par));
                (
                    Numeric::Supernodal {
                        symbolic,
                        lu: SupernodalLu::new(),
                    },
                    req,
                )
            }
        };
        let nnz = row_idx.len();
        Ok(Self {
            n_theta: nt,
            n_z: nz,
            col_ptr,
            row_idx,
            slot,
            slot_t,
            values: vec![T::zero(); nnz],
            values_t: vec![T::zero(); nnz],
            col_perm,
            col_perm_inv,
            row_perm: vec![0; n],
            row_perm_inv: vec![0; n],
            numeric,
            stack: RefCell::new(MemBuffer::try_new(req).map_err(storage_error)?),
            factored: false,
        })
    }

    fn len(&self) -> usize {
        self.n_theta * self.n_z
    }

    fn factor(&mut self, a: &Stencil<'_, T>) -> Result<(), KernelError> {
        let n = self.len();
        if a.n_theta != self.n_theta || a.n_z != self.n_z {
            return Err(LinalgError::BadLength {
                which: "stencil",
                needed: n,
                got: a.len(),
            }
            .into());
        }
        self.factored = false;
        let arrays = [a.centre, a.z_next, a.z_prev, a.theta_next, a.theta_prev];
        let transposed = matches!(self.numeric, Numeric::Supernodal { .. });
        for (values, slots) in [
            (&mut self.values, &self.slot),
            (&mut self.values_t, &self.slot_t),
        ]
        .into_iter()
        .take(if transposed { 2 } else { 1 })
        {
            values.fill(T::zero());
            for (coefs, slots) in arrays.iter().zip(slots) {
                for (&c, &s) in coefs[..n].iter().zip(slots) {
                    if s != NONE {
                        values[s] += c;
                    }
                }
            }
        }
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
        let a = SparseColMatRef::new(sym, &self.values);
        let perm = PermRef::new_checked(&self.col_perm, &self.col_perm_inv, n);
        let stack = MemStack::new(self.stack.get_mut());
        match &mut self.numeric {
            Numeric::Simplicial(lu) => factorize_simplicial_numeric_lu(
                &mut self.row_perm,
                &mut self.row_perm_inv,
                lu,
                a,
                perm,
                stack,
            )
            .map_err(lu_error)?,
            Numeric::Supernodal { symbolic, lu } => factorize_supernodal_numeric_lu(
                &mut self.row_perm,
                &mut self.row_perm_inv,
                lu,
                a,
                SparseColMatRef::new(sym, &self.values_t),
                perm,
                symbolic,
                Par::Seq,
                stack,
                Default::default(),
            )
            .map_err(lu_error)?,
        }
        self.factored = true;
        Ok(())
    }

    fn solve(&self, rhs: &mut [T]) -> Result<(), KernelError> {
        let n = self.len();
        if !self.factored {
            return Err(LinalgError::NotFactored.into());
        }
        if rhs.len() < n {
            return Err(LinalgError::BadLength {
                which: "rhs",
                needed: n,
                got: rhs.len(),
            }
            .into());
        }
        let row_perm = PermRef::new_checked(&self.row_perm, &self.row_perm_inv, n);
        let col_perm = PermRef::new_checked(&self.col_perm, &self.col_perm_inv, n);
        let x = MatMut::from_column_major_slice_mut(&mut rhs[..n], n, 1);
        let mut mem = self.stack.borrow_mut();
        let stack = MemStack::new(&mut mem);
        match &self.numeric {
            Numeric::Simplicial(lu) => {
                lu.solve_in_place_with_conj(row_perm, col_perm, Conj::No, x, Par::Seq, stack);
            }
            Numeric::Supernodal { lu, .. } => {
                lu.solve_in_place_with_conj(row_perm, col_perm, Conj::No, x, Par::Seq, stack);
            }
        }
        if all_finite(&rhs[..n]) {
            Ok(())
        } else {
            Err(LinalgError::Singular { block: 0, row: 0 }.into())
        }
    }
}

/// Factor storage of [`SparseLu`]: the cache of the solver value, borrowed
/// for one film solve (a second solve with the same value while this one
/// is alive is refused with [`KernelError::CapacityExceeded`]).
#[derive(Debug)]
pub struct SparseLuFactors<'w, T> {
    cache: RefMut<'w, Cache<T>>,
}

impl<T: Real + ComplexField> LinearSolver<T> for SparseLu<T> {
    const NAME: &'static str = "sparse-lu";
    // A factorisation costs 8–12 solves here. Cold steady solves of the
    // default bearing (192 × 48 / 384 × 96; factorisations, GMRES
    // iterations) with KRYLOV_MAX 5: 8, 49 / 8, 49; 8: 7, 70 / 8, 77;
    // 10: 6, 94 / 7, 83; 20: 6, 167 / 6, 173; 40: 5, 246 / 6, 272;
    // refactoring every iteration: 12 / 11. Up to 8 costs about as much as
    // refactoring every iteration, more beyond; 8 keeps room for the warm
    // starts of time steps, whose Jacobians change less.
    const REFRESH: Refresh = Refresh::WhileKrylovConverges;
    const KRYLOV_MAX: usize = 8;
    type Factors<'w>
        = SparseLuFactors<'w, T>
    where
        T: 'w;

    /// Nothing: the factor storage is on the heap, in the value (module docs).
    fn memory(&self, _grid: &Grid<T>) -> MemReq {
        MemReq::default()
    }

    fn factors<'w, 'm: 'w>(
        &'w self,
        grid: &Grid<T>,
        _memory: &mut Memory<'m, T>,
    ) -> Result<SparseLuFactors<'w, T>, KernelError> {
        let (nt, nz) = (grid.n_theta(), grid.n_z());
        let mut cache = self
            .cache
            .try_borrow_mut()
            .map_err(|_| KernelError::CapacityExceeded {
                which: "sparse LU (in use by another solve)",
                capacity: 1,
            })?;
        if !matches!(&*cache, Some(c) if c.n_theta == nt && c.n_z == nz) {
            *cache = Some(Cache::new(nt, nz, self.ordering, self.method)?);
        }
        let mut cache = RefMut::map(cache, |c| c.as_mut().expect("set above"));
        cache.factored = false;
        Ok(SparseLuFactors { cache })
    }
}

impl<T: Real + ComplexField> Factorization<T> for SparseLuFactors<'_, T> {
    fn factor(&mut self, a: &Stencil<'_, T>) -> Result<(), KernelError> {
        self.cache.factor(a)
    }

    fn solve(&mut self, rhs: &mut [T]) -> Result<(), KernelError> {
        self.cache.solve(rhs)
    }
}

#[cfg(test)]
mod tests {
    use super::super::BlockCyclic;
    use super::super::tests::{stencil, stencil_arrays};
    use super::*;
    use bigend_kernel::grid::AxialBoundary;

    /// `A⁻¹ b` by `linear` on `grid`.
    fn solve_with<L: LinearSolver<f64>>(linear: &L, a: &Stencil<'_, f64>, b: &[f64]) -> Vec<f64> {
        let grid = Grid::<f64>::new(a.n_theta, a.n_z, 1.0, AxialBoundary::Ambient).unwrap();
        let req = linear.memory(&grid);
        let (mut reals, mut idx) = (vec![0.0; req.reals], vec![0; req.indices]);
        let mut mem = Memory::new(&mut reals, &mut idx, &mut []);
        let mut lu = linear.factors(&grid, &mut mem).unwrap();
        let mut x = b.to_vec();
        assert!(lu.solve(&mut x).is_err(), "solve before factor");
        lu.factor(a).unwrap();
        lu.solve(&mut x).unwrap();
        x
    }

    fn all_solvers() -> [SparseLu<f64>; 4] {
        [
            SparseLu::new(Ordering::NestedDissection, Method::Supernodal),
            SparseLu::new(Ordering::NestedDissection, Method::Simplicial),
            SparseLu::new(Ordering::Colamd, Method::Supernodal),
            SparseLu::new(Ordering::Colamd, Method::Simplicial),
        ]
    }

    #[test]
    fn nested_dissection_is_a_permutation() {
        for (nt, nz) in [(4, 3), (9, 5), (24, 7), (96, 24), (31, 40)] {
            let mut order = nested_dissection(nt, nz);
            order.sort_unstable();
            assert!(order.iter().copied().eq(0..nt * nz), "{nt}x{nz}");
        }
    }

    #[test]
    fn inverts_the_stencil_to_rounding() {
        for (nt, nz) in [(9, 5), (40, 13)] {
            let a = stencil_arrays(nt, nz);
            let st = stencil(nt, nz, &a);
            let x: Vec<f64> = (0..nt * nz).map(|k| (k as f64 * 0.37).cos()).collect();
            let mut b = vec![0.0; nt * nz];
            st.apply(&x, &mut b);
            for lu in all_solvers() {
                let y = solve_with(&lu, &st, &b);
                for (u, v) in y.iter().zip(&x) {
                    assert!((u - v).abs() < 1e-12, "{lu:?} {nt}x{nz}: {u} vs {v}");
                }
            }
        }
    }

    #[test]
    fn agrees_with_block_cyclic_where_pivoting_is_needed() {
        // Weak diagonals (|c| < the off-diagonal sum), signs mixed: partial
        // pivoting leaves the diagonal.
        let (nt, nz) = (17, 6);
        let mut a = stencil_arrays(nt, nz);
        for (k, c) in a[0].iter_mut().enumerate() {
            if k % nz != 0 {
                *c = 0.3 * (k as f64 * 1.7).sin();
            }
        }
        let st = stencil(nt, nz, &a);
        let b: Vec<f64> = (0..nt * nz).map(|k| 1.0 + (k as f64).sin()).collect();
        let reference = solve_with(&BlockCyclic, &st, &b);
        let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for lu in all_solvers() {
            let y = solve_with(&lu, &st, &b);
            for (u, v) in y.iter().zip(&reference) {
                assert!((u - v).abs() < 1e-10 * scale, "{lu:?}: {u} vs {v}");
            }
        }
    }

    #[test]
    fn symbolic_analysis_is_kept_per_grid() {
        let lu = SparseLu::<f64>::default();
        for (nt, nz) in [(9, 5), (9, 5), (12, 5)] {
            let a = stencil_arrays(nt, nz);
            let st = stencil(nt, nz, &a);
            let b = vec![1.0; nt * nz];
            let first = solve_with(&lu, &st, &b);
            let ptr = lu.cache.borrow().as_ref().map(|c| c.col_ptr.as_ptr());
            let again = solve_with(&lu, &st, &b);
            assert_eq!(first, again);
            let cache = lu.cache.borrow();
            let cache = cache.as_ref().unwrap();
            assert_eq!((cache.n_theta, cache.n_z), (nt, nz));
            assert_eq!(Some(cache.col_ptr.as_ptr()), ptr, "not rebuilt");
        }
    }

    #[test]
    fn a_busy_cache_is_an_error_not_a_panic() {
        let lu = SparseLu::<f64>::default();
        let grid = Grid::<f64>::new(9, 5, 1.0, AxialBoundary::Ambient).unwrap();
        let mut mem = Memory::new(&mut [], &mut [], &mut []);
        let _held = lu.factors(&grid, &mut mem).unwrap();
        let mut mem = Memory::new(&mut [], &mut [], &mut []);
        assert!(lu.factors(&grid, &mut mem).is_err());
    }
}
