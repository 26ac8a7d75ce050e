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
//! e_m = ‖C_m − C_N‖_F / ‖C_N‖_F,
//! ‖Σ_{k∈S} λ_k ψ_k ψ_kᵀ‖_F² = Σ_{k,l∈S} λ_k λ_l G_kl²,   G = Ψ_Nᵀ Ψ_N,
//! ```
//!
//! with `S = {m+1 … N}` for the numerator and all modes for the
//! denominator, so one Gram matrix gives the whole table.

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
        let (largest, smallest) = (s[n - 1], s[0]);
        if smallest < -INDEFINITE_TOLERANCE * largest.max(0.0) {
            return Err(ElasticDataError::file(
                file,
                format!(
                    "not positive semidefinite: eigenvalue {} m/N (largest {})",
                    short(smallest),
                    short(largest)
                ),
            ));
        }
        let values = (0..n).rev().map(|k| s[k].max(0.0)).collect();
        let vectors = (0..n)
            .rev()
            .flat_map(|k| (0..n).map(move |i| u[(i, k)]))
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

/// `x` in scientific notation with at most four significant digits
/// (`-3.1e-12`, `4.2e-9`).
fn short(x: f64) -> String {
    let text = format!("{x:.3e}");
    match text.split_once('e') {
        Some((mantissa, exponent)) if mantissa.contains('.') => {
            format!(
                "{}e{exponent}",
                mantissa.trim_end_matches('0').trim_end_matches('.')
            )
        }
        _ => text,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elastic::import::tests::{film_grid, synthetic};

    const R: f64 = 0.025;

    fn frobenius(a: &[f64]) -> f64 {
        a.iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    /// `Ψ Λ Ψᵀ` dense, row-major.
    fn assemble(shapes: &[f64], values: &[f64], n_film: usize) -> Vec<f64> {
        let mut c = vec![0.0; n_film * n_film];
        for (m, lambda) in values.iter().enumerate() {
            let psi = &shapes[m * n_film..(m + 1) * n_film];
            for k in 0..n_film {
                for l in 0..n_film {
                    c[k * n_film + l] += lambda * psi[k] * psi[l];
                }
            }
        }
        c
    }

    fn parts() -> (FeCompliance, ModalBasis, Interpolation) {
        let c = synthetic();
        let basis = ModalBasis::new(&c).unwrap();
        let map = c.interpolation(&film_grid(), R).unwrap();
        (c, basis, map)
    }

    #[test]
    fn all_modes_reproduce_full() {
        let (c, basis, map) = parts();
        let FilmCompliance::Full(full) =
            film_compliance(&c, &basis, &map, Reduction::Full).unwrap()
        else {
            panic!("full")
        };
        let FilmCompliance::Modal { shapes, values } =
            film_compliance(&c, &basis, &map, Reduction::Modes(65)).unwrap()
        else {
            panic!("modal")
        };
        assert!(values.windows(2).all(|w| w[0] >= w[1]));
        let modal = assemble(&shapes, &values, map.n_film());
        let diff: Vec<f64> = modal.iter().zip(&full).map(|(a, b)| a - b).collect();
        let relative = frobenius(&diff) / frobenius(&full);
        println!("all 65 modes vs I C Iᵀ: {relative:.1e}");
        assert!(relative < 1e-12);
    }

    #[test]
    fn truncation_error_decreases_and_matches_the_dense_difference() {
        let (c, basis, map) = parts();
        let counts = [1, 2, 4, 8, 16, 32, 65];
        let table = truncation_errors(&basis, &map, &counts);
        println!("m    ‖C_m − C_full‖_F / ‖C_full‖_F");
        for (m, e) in &table {
            println!("{m:<4} {e:.3e}");
        }
        assert!(table.windows(2).all(|w| w[1].1 < w[0].1));
        assert!(table[6].1 < 1e-7);
        let full = c.film_matrix(&map);
        let FilmCompliance::Modal { shapes, values } =
            film_compliance(&c, &basis, &map, Reduction::Modes(4)).unwrap()
        else {
            panic!("modal")
        };
        let diff: Vec<f64> = assemble(&shapes, &values, map.n_film())
            .iter()
            .zip(&full)
            .map(|(a, b)| a - b)
            .collect();
        let direct = frobenius(&diff) / frobenius(&full);
        assert!(
            (direct - table[2].1).abs() < 1e-9 * direct,
            "{direct} vs {}",
            table[2].1
        );
    }

    #[test]
    fn energy_fraction_keeps_the_fewest_modes() {
        let (_, basis, _) = parts();
        let m = basis.mode_count(Reduction::Energy(0.99)).unwrap();
        println!("energy 0.99 keeps {m} of 65 modes");
        let total: f64 = basis.values().iter().sum();
        let kept = |m: usize| basis.values()[..m].iter().sum::<f64>();
        assert!(kept(m) >= 0.99 * total && kept(m - 1) < 0.99 * total);
        let all = basis.mode_count(Reduction::Energy(1.0)).unwrap();
        assert!(all > m && all <= 65);
        assert_eq!(
            basis
                .mode_count(Reduction::Energy(0.0))
                .unwrap_err()
                .to_string(),
            format!(
                "{}: energy fraction 0 outside (0, 1]",
                synthetic().matrix_file()
            )
        );
        assert!(basis.mode_count(Reduction::Modes(66)).is_err());
        assert!(basis.mode_count(Reduction::Modes(0)).is_err());
    }

    #[test]
    fn indefinite_and_non_symmetric_matrices_are_rejected() {
        let nodes = "node,theta_deg,z_m\n1,0,0\n2,180,0\n";
        let indefinite = "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 1e-9\n2 1 2e-9\n2 2 1e-9\n";
        let c = FeCompliance::parse(indefinite, "c.mtx", nodes, "nodes.csv").unwrap();
        let message = ModalBasis::new(&c).unwrap_err().to_string();
        assert_eq!(
            message,
            "c.mtx: not positive semidefinite: eigenvalue -1e-9 m/N (largest 3e-9)"
        );
        let non_symmetric =
            "%%MatrixMarket matrix array real general\n2 2\n1e-9\n2e-9\n2.1e-9\n1e-9\n";
        assert_eq!(
            FeCompliance::parse(non_symmetric, "c.mtx", nodes, "nodes.csv")
                .unwrap_err()
                .to_string(),
            "c.mtx: matrix is not symmetric: C(1, 2) = 2.1e-9 vs C(2, 1) = 2e-9 (tolerance 1e-8 of max |C| = 2.1e-9)"
        );
        // Semidefinite within the tolerance passes: rank one.
        let rank_one = "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 1e-9\n2 1 1e-9\n2 2 1e-9\n";
        let c = FeCompliance::parse(rank_one, "c.mtx", nodes, "nodes.csv").unwrap();
        assert_eq!(ModalBasis::new(&c).unwrap().values()[1], 0.0);
    }
}
