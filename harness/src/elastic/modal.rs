//! Modal reduction of an FE compliance and the film-grid compliance.
//!
//! The symmetric FE compliance is decomposed once (faer's self-adjoint
//! eigensolver),
//!
//! ```text
//! C_fe = Φ Λ Φᵀ,   Λ = diag(λ_1 ≥ λ_2 ≥ … ≥ λ_N),   Φᵀ Φ = 1,
//! ```
//!
//! and must be positive semidefinite: `λ_N ≥ −INDEFINITE_TOLERANCE · λ_1`
//! ([`INDEFINITE_TOLERANCE`] = 1e-10); eigenvalues within that tolerance of
//! zero count as zero. Keeping the `m` largest modes and mapping their shapes
//! to the film grid with the interpolation operator `I`,
//!
//! ```text
//! Ψ = I Φ_m,   C_film ≈ C_m = Ψ Λ_m Ψᵀ,   C_N = I C_fe Iᵀ (all modes).
//! ```
//!
//! `m` is given as a count or as an energy fraction `f ∈ (0, 1]`: the
//! smallest `m` with `Σ_{k≤m} λ_k ≥ f Σ_k λ_k` (trace fraction). The
//! truncation error on the film grid is
//!
//! ```text
//! e_m = ‖C_m − C_N‖_F / ‖C_N‖_F,   ‖Σ_{k,l∈S} ...‖_F² = Σ_{k,l∈S} λ_k λ_l G_kl²,   G = Ψ_Nᵀ Ψ_N,
//! ```
//!
//! (the tail `S = {m+1 … N}` for the numerator, all modes for the
//! denominator), so one Gram matrix gives the whole table.

use super::import::{ElasticDataError, FeCompliance};
use super::mapping::Interpolation;
use faer::{Mat, Side};

/// Relative tolerance of semidefiniteness: the smallest eigenvalue may not be
/// below `−INDEFINITE_TOLERANCE · λ_max`.
pub const INDEFINITE_TOLERANCE: f64 = 1e-10;

/// A compliance on the film grid, mapping nodal radial forces (N) to nodal
/// radial displacements (m, positive opens the gap), in film node order.
#[derive(Debug, Clone, PartialEq)]
pub enum FilmCompliance {
    /// Dense N×N, row-major, m/N.
    Full(Vec<f64>),
    /// C ≈ Ψ Λ Ψᵀ: `shapes` N×m column-major (mode c is shapes[c*N..(c+1)*N]), `values` m (m/N after scaling with shapes), sorted by decreasing value.
    Modal {
        /// Film-grid mode shapes `Ψ`, column-major.
        shapes: Vec<f64>,
        /// Modal compliances `λ_k` (m/N), decreasing.
        values: Vec<f64>,
    },
}

/// How much of the compliance to keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reduction {
    /// The dense `I C_fe Iᵀ`.
    Full,
    /// The `m` largest modes.
    Modes(usize),
    /// The fewest modes holding this fraction of `Σ λ` (in `(0, 1]`).
    Energy(f64),
}

/// The eigendecomposition `C_fe = Φ Λ Φᵀ` with decreasing eigenvalues.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalBasis {
    file: String,
    n: usize,
    values: Vec<f64>,
    vectors: Vec<f64>,
}

impl ModalBasis {
    /// Decomposes `compliance` and checks it is positive semidefinite.
    ///
    /// # Errors
    /// The matrix file's name with `not positive semidefinite: eigenvalue …`
    /// or a non-converged eigensolver.
    pub fn new(compliance: &FeCompliance) -> Result<Self, ElasticDataError> {
        let n = compliance.len();
        let c = compliance.matrix();
        let file = compliance.matrix_file();
        let a = Mat::from_fn(n, n, |i, j| c[i * n + j]);
        let evd = a.self_adjoint_eigen(Side::Lower).map_err(|e| {
            ElasticDataError::file(file, format!("eigendecomposition failed: {e:?}"))
        })?;
        let (s, u) = (evd.S().column_vector(), evd.U());
        // faer sorts increasing: reverse.
        let order: Vec<usize> = (0..n).rev().collect();
        let (largest, smallest) = (s[n - 1], s[0]);
        if smallest < -INDEFINITE_TOLERANCE * largest.max(0.0) {
            return Err(ElasticDataError::file(
                file,
                format!(
                    "not positive semidefinite: eigenvalue {smallest:e} m/N (largest {largest:e})"
                ),
            ));
        }
        let values = order.iter().map(|&k| s[k].max(0.0)).collect();
        let vectors = order
            .iter()
            .flat_map(|&k| (0..n).map(move |i| u[(i, k)]))
            .collect();
        Ok(Self {
            file: file.to_owned(),
            n,
            values,
            vectors,
        })
    }

    /// The eigenvalues `λ_k` (m/N), decreasing (tiny negatives set to 0).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Mode `k` on the FE nodes (unit length).
    ///
    /// # Panics
    /// If `k ≥ N`.
    pub fn vector(&self, k: usize) -> &[f64] {
        &self.vectors[k * self.n..(k + 1) * self.n]
    }

    /// The number of modes `reduction` keeps (`N` for [`Reduction::Full`]).
    ///
    /// # Errors
    /// A count outside `1…N`, or a fraction outside `(0, 1]`.
    pub fn mode_count(&self, reduction: Reduction) -> Result<usize, ElasticDataError> {
        match reduction {
            Reduction::Full => Ok(self.n),
            Reduction::Modes(m) if (1..=self.n).contains(&m) => Ok(m),
            Reduction::Modes(m) => Err(ElasticDataError::file(
                &self.file,
                format!("{m} modes asked, the matrix has 1…{}", self.n),
            )),
            Reduction::Energy(f) if f > 0.0 && f <= 1.0 => Ok(self.energy_count(f)),
            Reduction::Energy(f) => Err(ElasticDataError::file(
                &self.file,
                format!("energy fraction {f} outside (0, 1]"),
            )),
        }
    }

    /// The smallest `m` with `Σ_{k≤m} λ_k ≥ f Σ λ` (at least 1).
    fn energy_count(&self, fraction: f64) -> usize {
        let total: f64 = self.values.iter().sum();
        let mut kept = 0.0;
        for (k, v) in self.values.iter().enumerate() {
            kept += v;
            if kept >= fraction * total {
                return k + 1;
            }
        }
        self.n
    }

    /// The film-grid shapes `Ψ = I Φ_m` of the first `m` modes, column-major.
    fn film_shapes(&self, interpolation: &Interpolation, m: usize) -> Vec<f64> {
        (0..m)
            .flat_map(|k| interpolation.apply(self.vector(k)))
            .collect()
    }
}

/// The film-grid compliance of `compliance` (decomposed as `basis`) on the
/// film grid of `interpolation`, kept as `reduction` asks.
///
/// # Errors
/// A bad mode count or energy fraction ([`ModalBasis::mode_count`]).
///
/// # Panics
/// If `interpolation` was not built from the compliance's nodes.
pub fn film_compliance(
    compliance: &FeCompliance,
    basis: &ModalBasis,
    interpolation: &Interpolation,
    reduction: Reduction,
) -> Result<FilmCompliance, ElasticDataError> {
    if reduction == Reduction::Full {
        return Ok(FilmCompliance::Full(compliance.film_matrix(interpolation)));
    }
    let m = basis.mode_count(reduction)?;
    Ok(FilmCompliance::Modal {
        shapes: basis.film_shapes(interpolation, m),
        values: basis.values[..m].to_vec(),
    })
}

/// The truncation errors `(m, ‖C_m − C_N‖_F / ‖C_N‖_F)` on the film grid for
/// each `m` of `counts` (each clamped to `0…N`; module docs).
///
/// # Panics
/// If `interpolation` was not built from the basis' nodes.
pub fn truncation_errors(
    basis: &ModalBasis,
    interpolation: &Interpolation,
    counts: &[usize],
) -> Vec<(usize, f64)> {
    let (n, n_film) = (basis.n, interpolation.n_film());
    let shapes = basis.film_shapes(interpolation, n);
    let psi = Mat::from_fn(n_film, n, |k, c| shapes[c * n_film + k]);
    let gram = psi.transpose() * &psi;
    let lambda = &basis.values;
    // tail[m] = Σ_{k,l ≥ m} λ_k λ_l G_kl², by adding row/column m going down.
    let mut tail = vec![0.0; n + 1];
    for m in (0..n).rev() {
        let term = |l: usize| lambda[m] * lambda[l] * gram[(m, l)].powi(2);
        tail[m] = tail[m + 1] + term(m) + 2.0 * (m + 1..n).map(term).sum::<f64>();
    }
    let full = tail[0].max(0.0).sqrt();
    counts
        .iter()
        .map(|&m| {
            let m = m.min(n);
            let error = tail[m].max(0.0).sqrt();
            (m, if full > 0.0 { error / full } else { 0.0 })
        })
        .collect()
}
