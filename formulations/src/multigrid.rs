//! Aggregation multigrid on the structured grid: the preconditioner of GMRES
//! for the reduced Newton system ([`crate::linear`]), `O(N)` work per cycle.
//!
//! **Hierarchy.** Level `l + 1` aggregates the nodes of level `l` in 2 × 2
//! blocks, `(I, J) = (⌊i/2⌋, ⌊j/2⌋)` (an odd count leaves a last row or
//! column of singletons; θ stays periodic), until a level has at most
//! [`COARSEST_NODES`] nodes or fewer than 8 nodes around. The prolongation
//! `P` is piecewise constant on the *coupled* nodes (a row with at least one
//! off-diagonal coefficient); a row without any (a Dirichlet node of the
//! film, an isolated node) is solved exactly by the smoother and left out of
//! the coarse space. The coarse matrix is the Galerkin product
//! `A_{l+1} = Pᵀ A_l P`, which for a 5-point stencil and 2 × 2 aggregates
//! is again a 5-point stencil on the coarse grid:
//!
//! ```text
//! (A_{l+1})_{IJ} = Σ_{k ∈ I, m ∈ J} (A_l)_{km},
//! ```
//!
//! each fine coefficient going to the coarse centre when both nodes share an
//! aggregate and to the coarse neighbour in its direction otherwise. An
//! aggregate with no coupled node gets the identity row. The coarsest level
//! is factored by [`BlockCyclic`].
//!
//! **Cycle (K-cycle, Notay & Vassilevski 2008).** On every level a forward
//! Gauss–Seidel sweep (increasing θ, then z), the residual restricted by
//! `Pᵀ`, the coarse problem, the correction prolonged by `P`, and a backward
//! sweep (the reverse order), so that the cycle carries transport both ways
//! round the bearing, as the Couette flow of either sign needs. The coarse
//! problem of every level but the last two is not solved by one cycle (a
//! V-cycle) but by two steps of GCR, each preconditioned by a cycle on the
//! coarse level: the Krylov steps repair the weak coarse correction of plain
//! aggregation. On a film-like diffusion problem GMRES then takes 10
//! iterations to 10⁻⁸ on 48×12 … 384×96, against 10, 13, 15, 18 with a
//! V-cycle (unit test). The coarse space holds only the pressure rows
//! ([`Stencil::elliptic`]): an aggregate that mixed pressure rows (positive
//! centre, diffusion) with the transport rows of the cavitated zone (a
//! primary `δr`, negative centre) summed them into nearly singular coarse
//! rows; restricting it halved GMRES iterations on the 192×48 film (229 →
//! 115). Gauss–Seidel in the flow direction solves the transport rows nearly
//! exactly.
//!
//! The cycle is not one fixed linear map (the GCR steps depend on their
//! input), so GMRES runs in its flexible form ([`bigend_kernel::krylov`]);
//! the hierarchy is rebuilt from each Newton iteration's Jacobian, in
//! `O(N)` ([`Refresh::Preconditioner`]). Work per cycle: two sweeps and a
//! residual on the fine level and twice that on each coarser one, which a
//! 2 × 2 coarsening keeps at about twice the fine level's.
//!
//! Memory: `14 N · 4/3` scalars and `N · 4/3` flags for the levels, plus the
//! block-cyclic factors of the coarsest level.

use bigend_kernel::Real;
use bigend_kernel::error::KernelError;
use bigend_kernel::grid::Grid;
use bigend_kernel::krylov::{axpy, dot};
use bigend_kernel::memory::{MemReq, Memory};
use heapless::Vec;

use crate::linear::{
    BlockCyclic, BlockCyclicFactors, Factorization, LinearSolver, Refresh, Stencil,
};

/// A level with at most this many nodes is solved directly.
pub const COARSEST_NODES: usize = 256;

/// Most levels (a grid of 2¹⁶ nodes around needs 14).
const MAX_LEVELS: usize = 16;

/// Aggregation multigrid V-cycle preconditioner (module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Multigrid;

/// Grid sizes `(n_θ, n_z)` of the levels, finest first.
fn level_sizes(n_theta: usize, n_z: usize) -> Vec<(usize, usize), MAX_LEVELS> {
    let mut sizes = Vec::new();
    let (mut nt, mut nz) = (n_theta, n_z);
    // The capacity bounds the depth; a full list only stops the coarsening.
    while sizes.push((nt, nz)).is_ok() {
        if nt * nz <= COARSEST_NODES || nt < 8 || nz < 2 {
            break;
        }
        nt = nt.div_ceil(2);
        nz = nz.div_ceil(2);
    }
    sizes
}

/// The stencil, vectors and coupled mask of one level.
#[derive(Debug)]
struct Level<'w, T> {
    n_theta: usize,
    n_z: usize,
    /// Centre, `z + 1`, `z − 1`, `θ + 1`, `θ − 1` coefficients.
    a: [&'w mut [T]; 5],
    /// Correction.
    x: &'w mut [T],
    /// Right-hand side.
    b: &'w mut [T],
    /// Residual.
    r: &'w mut [T],
    /// The K-cycle's residual and solution on this level, its two search
    /// directions `z` and their images `A z`.
    kres: &'w mut [T],
    ksol: &'w mut [T],
    z: [&'w mut [T]; 2],
    v: [&'w mut [T]; 2],
    /// `1/c_k`, 0 where the centre is 0 (such a row is left alone).
    inv_centre: &'w mut [T],
    /// 1 for a row with an off-diagonal coefficient (in the coarse space).
    coupled: &'w mut [u8],
}

impl<'w, T: Real> Level<'w, T> {
    fn carve<'m: 'w>(
        n_theta: usize,
        n_z: usize,
        memory: &mut Memory<'m, T>,
    ) -> Result<Self, KernelError> {
        let n = n_theta * n_z;
        Ok(Self {
            n_theta,
            n_z,
            a: [
                memory.take_reals(n)?,
                memory.take_reals(n)?,
                memory.take_reals(n)?,
                memory.take_reals(n)?,
                memory.take_reals(n)?,
            ],
            x: memory.take_reals(n)?,
            b: memory.take_reals(n)?,
            r: memory.take_reals(n)?,
            kres: memory.take_reals(n)?,
            ksol: memory.take_reals(n)?,
            z: [memory.take_reals(n)?, memory.take_reals(n)?],
            v: [memory.take_reals(n)?, memory.take_reals(n)?],
            inv_centre: memory.take_reals(n)?,
            coupled: memory.take_flags(n)?,
        })
    }

    fn stencil(&self) -> Stencil<'_, T> {
        stencil_of(self.n_theta, self.n_z, &self.a)
    }

    /// Marks the elliptic rows with an off-diagonal coefficient.
    fn mark_coupled(&mut self, elliptic: &[u8]) {
        for k in 0..self.n_theta * self.n_z {
            let off = (1..5).any(|c| self.a[c][k] != T::zero());
            self.coupled[k] = u8::from(off && elliptic.get(k).is_none_or(|&e| e != 0));
        }
    }

    /// One Gauss–Seidel sweep on `A x = b`, forward (increasing θ, then z)
    /// or backward (the reverse order).
    ///
    /// Column by column: first the terms of each row of the column that do
    /// not wait for the column's own updates (its circumferential
    /// neighbours, and in a forward sweep the axial neighbour not yet
    /// updated) as one branch-free pass into `r` (scratch here: the cycle
    /// reads a level's residual only between its two sweeps), then the
    /// sequential pass along z. Every row subtracts its terms in the same
    /// order as a node-by-node sweep, so the result is the same.
    fn sweep(&mut self, forward: bool) {
        let (nt, nz) = (self.n_theta, self.n_z);
        let [_, zn, zp, tn, tp] = &self.a;
        let (x, b, inv, t) = (&mut *self.x, &*self.b, &*self.inv_centre, &mut *self.r);
        for step in 0..nt {
            let i = if forward { step } else { nt - 1 - step };
            let row = i * nz;
            let next = if i + 1 == nt { 0 } else { row + nz };
            let prev = if i == 0 { (nt - 1) * nz } else { row - nz };
            let range = row..row + nz;
            let (b, inv, t) = (
                &b[range.clone()],
                &inv[range.clone()],
                &mut t[range.clone()],
            );
            let (zn, zp, tn, tp) = (
                &zn[range.clone()],
                &zp[range.clone()],
                &tn[range.clone()],
                &tp[range.clone()],
            );
            {
                let (xn, xp) = (&x[next..next + nz], &x[prev..prev + nz]);
                for j in 0..nz {
                    t[j] = b[j] - tn[j] * xn[j] - tp[j] * xp[j];
                }
            }
            let xc = &mut x[range];
            if forward {
                for j in 0..nz.saturating_sub(1) {
                    t[j] -= zn[j] * xc[j + 1];
                }
                let mut last = T::zero();
                for j in 0..nz {
                    if inv[j] != T::zero() {
                        let v = if j > 0 { t[j] - zp[j] * last } else { t[j] };
                        xc[j] = v * inv[j];
                    }
                    last = xc[j];
                }
            } else {
                let mut last = T::zero();
                for j in (0..nz).rev() {
                    if inv[j] != T::zero() {
                        let mut v = t[j];
                        if j + 1 < nz {
                            v -= zn[j] * last;
                        }
                        if j > 0 {
                            v -= zp[j] * xc[j - 1];
                        }
                        xc[j] = v * inv[j];
                    }
                    last = xc[j];
                }
            }
        }
    }

    /// `v[step] = A z[step]`.
    fn stencil_apply_z(&mut self, step: usize) {
        let Self { a, z, v, .. } = self;
        stencil_of(self.n_theta, self.n_z, a).apply(z[step], v[step]);
    }

    /// `r = b − A x`.
    fn residual(&mut self) {
        let Self { a, x, b, r, .. } = self;
        stencil_of(self.n_theta, self.n_z, a).apply(x, r);
        for (rk, bk) in r.iter_mut().zip(b.iter()) {
            *rk = *bk - *rk;
        }
    }
}

/// The stencil of a level's five coefficient arrays.
fn stencil_of<'a, T>(n_theta: usize, n_z: usize, a: &'a [&mut [T]; 5]) -> Stencil<'a, T> {
    Stencil {
        n_theta,
        n_z,
        centre: a[0],
        z_next: a[1],
        z_prev: a[2],
        theta_next: a[3],
        theta_prev: a[4],
        elliptic: &[],
    }
}

/// Calls `f(k, K)` for every coupled node `k` of a level of `n_θ × n_z`
/// nodes and its aggregate `K` on a coarse level with `coarse_nz` nodes
/// across (the action of `P` and `Pᵀ`).
#[inline]
fn for_each_aggregated(
    (n_theta, nz): (usize, usize),
    coupled: &[u8],
    coarse_nz: usize,
    mut f: impl FnMut(usize, usize),
) {
    for i in 0..n_theta {
        let (row, coarse_row) = (i * nz, (i / 2) * coarse_nz);
        for j in 0..nz {
            if coupled[row + j] != 0 {
                f(row + j, coarse_row + j / 2);
            }
        }
    }
}

/// `coarse.a = Pᵀ fine.a P` (module docs). The aggregates come from the
/// grid indices (halved), not from divisions of flat indices.
fn galerkin<T: Real>(fine: &Level<'_, T>, coarse: &mut Level<'_, T>) {
    let (nt, nz) = (fine.n_theta, fine.n_z);
    let (ntc, nzc) = (coarse.n_theta, coarse.n_z);
    for c in coarse.a.iter_mut() {
        c.fill(T::zero());
    }
    coarse.coupled.fill(0);
    for i in 0..nt {
        let (ic, row) = (i / 2, i * nz);
        let (i_next, i_prev) = ((i + 1) % nt, (i + nt - 1) % nt);
        for j in 0..nz {
            let k = row + j;
            if fine.coupled[k] == 0 {
                continue;
            }
            let jc = j / 2;
            let kc = ic * nzc + jc;
            coarse.coupled[kc] = 1;
            coarse.a[0][kc] += fine.a[0][k];
            // Each neighbour as (coefficient, flat index, its aggregate's grid indices).
            let neighbours = [
                (1, (j + 1 < nz).then(|| (k + 1, ic, j.div_ceil(2)))),
                (2, (j > 0).then(|| (k - 1, ic, (j - 1) / 2))),
                (3, Some((i_next * nz + j, i_next / 2, jc))),
                (4, Some((i_prev * nz + j, i_prev / 2, jc))),
            ];
            for (c, m) in neighbours {
                let Some((_, mi, mj)) = m.filter(|&(m, _, _)| fine.coupled[m] != 0) else {
                    continue;
                };
                let slot = if mi == ic && mj == jc {
                    0
                } else if mi == ic {
                    if mj > jc { 1 } else { 2 }
                } else if mi == (ic + 1) % ntc {
                    3
                } else {
                    4
                };
                coarse.a[slot][kc] += fine.a[c][k];
            }
        }
    }
    for kc in 0..ntc * nzc {
        if coarse.coupled[kc] == 0 {
            coarse.a[0][kc] = T::one();
        }
    }
}

/// Factor storage of [`Multigrid`]: the levels and the coarsest factors.
#[derive(Debug)]
pub struct MultigridFactors<'w, T> {
    levels: Vec<Level<'w, T>, MAX_LEVELS>,
    coarsest: BlockCyclicFactors<'w, T>,
}

impl<T: Real> LinearSolver<T> for Multigrid {
    const NAME: &'static str = "multigrid";
    const REFRESH: Refresh = Refresh::Preconditioner;
    const KRYLOV_MAX: usize = 40;
    type Factors<'w>
        = MultigridFactors<'w, T>
    where
        T: 'w;

    fn memory(&self, grid: &Grid<T>) -> MemReq {
        let sizes = level_sizes(grid.n_theta(), grid.n_z());
        let mut req = MemReq::default();
        for &(nt, nz) in &sizes {
            req = req
                .and(MemReq::reals(15 * nt * nz))
                .and(MemReq::flags(nt * nz));
        }
        let &(nt, nz) = sizes.last().unwrap_or(&(grid.n_theta(), grid.n_z()));
        req.and(BlockCyclic::memory_for(nt, nz))
    }

    fn factors<'w, 'm: 'w>(
        &'w self,
        grid: &Grid<T>,
        memory: &mut Memory<'m, T>,
    ) -> Result<MultigridFactors<'w, T>, KernelError> {
        memory.check(LinearSolver::<T>::memory(self, grid))?;
        let sizes = level_sizes(grid.n_theta(), grid.n_z());
        let mut levels = Vec::new();
        for &(nt, nz) in &sizes {
            let level = Level::carve(nt, nz, memory)?;
            // `sizes` has the same capacity: this never fails.
            levels
                .push(level)
                .map_err(|_| KernelError::CapacityExceeded {
                    which: "multigrid levels",
                    capacity: MAX_LEVELS,
                })?;
        }
        let &(nt, nz) = sizes.last().unwrap_or(&(grid.n_theta(), grid.n_z()));
        let coarsest = BlockCyclic::factors_for(nt, nz, memory)?;
        Ok(MultigridFactors { levels, coarsest })
    }
}

impl<T: Real> Factorization<T> for MultigridFactors<'_, T> {
    fn factor(&mut self, a: &Stencil<'_, T>) -> Result<(), KernelError> {
        let fine = &mut self.levels[0];
        let n = fine.n_theta * fine.n_z;
        let source = [a.centre, a.z_next, a.z_prev, a.theta_next, a.theta_prev];
        for (dst, src) in fine.a.iter_mut().zip(source) {
            dst.copy_from_slice(&src[..n]);
        }
        fine.mark_coupled(a.elliptic);
        for l in 1..self.levels.len() {
            let (done, rest) = self.levels.split_at_mut(l);
            galerkin(&done[l - 1], &mut rest[0]);
        }
        for level in self.levels.iter_mut() {
            for (inv, c) in level.inv_centre.iter_mut().zip(level.a[0].iter()) {
                *inv = if *c == T::zero() {
                    T::zero()
                } else {
                    T::one() / *c
                };
            }
        }
        let last = self.levels.len() - 1;
        self.coarsest.factor(&self.levels[last].stencil())
    }

    fn solve(&mut self, rhs: &mut [T]) -> Result<(), KernelError> {
        let n = self.levels[0].n_theta * self.levels[0].n_z;
        crate::linear::check_rhs(rhs, n)?;
        self.levels[0].b.copy_from_slice(&rhs[..n]);
        self.levels[0].x.fill(T::zero());
        cycle(&mut self.levels, &mut self.coarsest)?;
        rhs[..n].copy_from_slice(self.levels[0].x);
        Ok(())
    }
}

/// One cycle on `levels[0]` from its current `x` (module docs).
fn cycle<T: Real>(
    levels: &mut [Level<'_, T>],
    coarsest: &mut BlockCyclicFactors<'_, T>,
) -> Result<(), KernelError> {
    let Some((fine, rest)) = levels.split_first_mut() else {
        return Ok(());
    };
    if rest.is_empty() {
        fine.x.copy_from_slice(fine.b);
        return coarsest.solve(fine.x);
    }
    fine.sweep(true);
    fine.residual();
    let coarse = &mut rest[0];
    coarse.b.fill(T::zero());
    let sizes = (fine.n_theta, fine.n_z);
    for_each_aggregated(sizes, fine.coupled, coarse.n_z, |k, kc| {
        coarse.b[kc] += fine.r[k];
    });
    if rest.len() > 1 {
        krylov_solve(rest, coarsest)?;
    } else {
        rest[0].x.fill(T::zero());
        cycle(rest, coarsest)?;
    }
    let coarse = &rest[0];
    for_each_aggregated(sizes, fine.coupled, coarse.n_z, |k, kc| {
        fine.x[k] += coarse.x[kc];
    });
    fine.sweep(false);
    Ok(())
}

/// The K-cycle's solve of `levels[0]` (`A x = b`, into `x`): two steps of
/// GCR, each preconditioned by one [`cycle`] from that level.
fn krylov_solve<T: Real>(
    levels: &mut [Level<'_, T>],
    coarsest: &mut BlockCyclicFactors<'_, T>,
) -> Result<(), KernelError> {
    levels[0].kres.copy_from_slice(levels[0].b);
    levels[0].ksol.fill(T::zero());
    let mut rho = [T::zero(); 2];
    for step in 0..2 {
        {
            let level = &mut levels[0];
            level.b.copy_from_slice(level.kres);
            level.x.fill(T::zero());
        }
        cycle(levels, coarsest)?;
        let level = &mut levels[0];
        level.z[step].copy_from_slice(level.x);
        level.stencil_apply_z(step);
        if step == 1 {
            // Orthogonalise A z₂ against A z₁.
            if rho[0] > T::zero() {
                let beta = dot(level.v[1], level.v[0]) / rho[0];
                let [z0, z1] = &mut level.z;
                axpy(z1, -beta, z0);
                let [v0, v1] = &mut level.v;
                axpy(v1, -beta, v0);
            }
        }
        rho[step] = dot(level.v[step], level.v[step]);
        if rho[step] > T::zero() {
            let alpha = dot(level.v[step], level.kres) / rho[step];
            axpy(level.ksol, alpha, level.z[step]);
            axpy(level.kres, -alpha, level.v[step]);
        }
    }
    let level = &mut levels[0];
    level.x.copy_from_slice(level.ksol);
    Ok(())
}

#[cfg(test)]
mod tests {
    extern crate alloc;

    use super::*;
    use alloc::vec;
    use alloc::vec::Vec;
    use bigend_kernel::grid::AxialBoundary;
    use bigend_kernel::krylov::{gmres, gmres_memory};

    /// Film-like diffusion: conductances `h³` of `h = 1 + ε cos θ` on faces, identity edge rows.
    fn poisson(nt: usize, nz: usize, eps: f64) -> [Vec<f64>; 5] {
        let dt = 2.0 * core::f64::consts::PI / nt as f64;
        let dz = 2.0 / (nz - 1) as f64;
        let h3 = |th: f64| (1.0 + eps * th.cos()).powi(3);
        let node = |k: usize| -> [f64; 5] {
            let (i, j) = (k / nz, k % nz);
            if j == 0 || j + 1 == nz {
                return [1.0, 0.0, 0.0, 0.0, 0.0];
            }
            let th = i as f64 * dt;
            let ct = [h3(th + 0.5 * dt) * dz / dt, h3(th - 0.5 * dt) * dz / dt];
            let cz = h3(th) * dt / dz;
            // No coupling to the fixed edge rows.
            let north = if j + 2 < nz { -cz } else { 0.0 };
            let south = if j > 1 { -cz } else { 0.0 };
            [ct[0] + ct[1] + 2.0 * cz, north, south, -ct[0], -ct[1]]
        };
        core::array::from_fn(|c| (0..nt * nz).map(|k| node(k)[c]).collect())
    }

    /// On a film-like diffusion problem the K-cycle keeps GMRES at a fixed
    /// iteration count under refinement (10 to 10⁻⁸ on every grid here; a
    /// plain V-cycle needed 10, 13, 15, 18).
    #[test]
    fn iterations_do_not_grow_under_refinement() {
        for (nt, nz) in [(48, 12), (96, 24), (192, 48), (384, 96)] {
            let a = poisson(nt, nz, 0.6);
            let st = Stencil {
                n_theta: nt,
                n_z: nz,
                centre: &a[0],
                z_next: &a[1],
                z_prev: &a[2],
                theta_next: &a[3],
                theta_prev: &a[4],
                elliptic: &[],
            };
            let grid = Grid::<f64>::new(nt, nz, 2.0, AxialBoundary::Ambient).unwrap();
            let req = LinearSolver::<f64>::memory(&Multigrid, &grid);
            let mut reals = vec![0.0; req.reals];
            let mut idx = vec![0; req.indices];
            let mut flags = vec![0u8; req.flags];
            let mut mem = Memory::new(&mut reals, &mut idx, &mut flags);
            let mut mg = Multigrid.factors(&grid, &mut mem).unwrap();
            mg.factor(&st).unwrap();
            let n = nt * nz;
            let b: Vec<f64> = (0..n)
                .map(|k| match k % nz {
                    0 => 0.0,
                    j if j == nz - 1 => 0.0,
                    _ => ((k * 7919) % 13) as f64 - 6.0,
                })
                .collect();
            let mut x = vec![0.0; n];
            let mut gr = vec![0.0; gmres_memory(n, 40).reals];
            let mut gm = Memory::new(&mut gr, &mut [], &mut []);
            let apply = |v: &[f64], y: &mut [f64]| {
                st.apply(v, y);
                Ok::<(), KernelError>(())
            };
            let report = gmres(&b, &mut x, 1e-8, 40, &mut gm, apply, |v| mg.solve(v)).unwrap();
            assert!(report.converged, "{nt}x{nz}: {report:?}");
            assert!(report.iterations <= 12, "{nt}x{nz}: {report:?}");
            // The true residual.
            let mut y = vec![0.0; n];
            st.apply(&x, &mut y);
            let res = y
                .iter()
                .zip(&b)
                .map(|(u, v)| (u - v).powi(2))
                .sum::<f64>()
                .sqrt();
            let bn = b.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!(res <= 1.01e-8 * bn, "{nt}x{nz}: {res:e}");
        }
    }
}
