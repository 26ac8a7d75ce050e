//! The structured film grid.
//!
//! Nodes sit at `θ_i = i Δθ`, `i = 0 … Nθ−1`, `Δθ = 2π/Nθ` (periodic), and at
//! `ζ_j = −L/(2R) + j Δζ`, `j = 0 … Nz−1`, `Δζ = (L/R)/(Nz−1)`, so the first
//! and last axial rows lie on the bearing edges `z = ±L/2`. The flat node index
//! is axial-fastest, `k = i Nz + j`: the Newton matrix of a 5-point stencil is
//! then block-tridiagonal in `i` with cyclic corner blocks.
//!
//! Each node owns a vertex-centred control volume of dimensionless area
//! `A_j = Δθ Δζ w_j` (times `R²` in SI), with `w_j = ½` on the two edge rows
//! and 1 inside. Sums `Σ_k f_k A_k` are the trapezoidal rule: spectrally
//! accurate in the periodic direction, second order axially.

use crate::error::{InputField, KernelError};
use crate::scalar::{Real, cst, from_usize};

/// Smallest circumferential node count accepted.
pub const MIN_CIRCUMFERENTIAL: usize = 8;
/// Smallest axial node count accepted (two edge rows and one interior row).
pub const MIN_AXIAL: usize = 3;

/// What holds at the axial edges `z = ±L/2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AxialBoundary {
    /// Flooded at ambient pressure (`p = p_amb`, `θ_f = 1`): the usual open bearing.
    #[default]
    Ambient,
    /// Sealed (`∂p/∂z = 0`, no flow): makes the problem one-dimensional in θ
    /// when nothing else varies axially.
    Sealed,
}

/// The `Nθ × Nz` film grid in dimensionless coordinates (`θ`, `ζ = z/R`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid<T> {
    n_theta: usize,
    n_z: usize,
    half_width: T,
    axial: AxialBoundary,
    /// `Δθ`, computed once (residual sweeps read it at every node).
    d_theta: T,
    /// `Δζ`, computed once.
    d_zeta: T,
}

impl<T: Real> Grid<T> {
    /// A grid of `n_theta × n_z` nodes on a bearing of width-to-radius ratio
    /// `length_over_radius = L/R`.
    ///
    /// # Errors
    /// [`KernelError::InvalidInput`] if `n_theta < MIN_CIRCUMFERENTIAL`,
    /// `n_z < MIN_AXIAL`, or `L/R` is not positive and finite;
    /// [`KernelError::CapacityExceeded`] if `Nθ Nz²` overflows `usize`.
    pub fn new(
        n_theta: usize,
        n_z: usize,
        length_over_radius: T,
        axial: AxialBoundary,
    ) -> Result<Self, KernelError> {
        if n_theta < MIN_CIRCUMFERENTIAL {
            return Err(KernelError::InvalidInput {
                field: InputField::GridCircumferential,
            });
        }
        if n_z < MIN_AXIAL {
            return Err(KernelError::InvalidInput {
                field: InputField::GridAxial,
            });
        }
        // The direct solver stores Nθ blocks of Nz² scalars: that count must exist.
        if n_theta
            .checked_mul(n_z)
            .and_then(|n| n.checked_mul(n_z))
            .is_none()
        {
            return Err(KernelError::CapacityExceeded {
                which: "grid nodes",
                capacity: usize::MAX,
            });
        }
        if !(length_over_radius > T::zero() && length_over_radius.is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::Length,
            });
        }
        let half_width = length_over_radius * cst(0.5);
        Ok(Self {
            n_theta,
            n_z,
            half_width,
            axial,
            d_theta: T::two_pi() / from_usize(n_theta),
            d_zeta: (half_width + half_width) / from_usize(n_z - 1),
        })
    }

    /// Circumferential node count `Nθ`.
    pub fn n_theta(&self) -> usize {
        self.n_theta
    }

    /// Axial node count `Nz`.
    pub fn n_z(&self) -> usize {
        self.n_z
    }

    /// Total node count `Nθ Nz`.
    pub fn len(&self) -> usize {
        self.n_theta * self.n_z
    }

    /// Always `false`: a grid has at least `8 × 3` nodes.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Axial boundary condition.
    pub fn axial_boundary(&self) -> AxialBoundary {
        self.axial
    }

    /// Half width `L/(2R)`.
    pub fn half_width(&self) -> T {
        self.half_width
    }

    /// Circumferential spacing `Δθ = 2π/Nθ`.
    #[inline]
    pub fn d_theta(&self) -> T {
        self.d_theta
    }

    /// Axial spacing `Δζ = (L/R)/(Nz − 1)`.
    #[inline]
    pub fn d_zeta(&self) -> T {
        self.d_zeta
    }

    /// Angle `θ_i` of circumferential index `i`.
    pub fn theta(&self, i: usize) -> T {
        self.d_theta() * from_usize(i)
    }

    /// Axial coordinate `ζ_j = z_j/R` of axial index `j`.
    pub fn zeta(&self, j: usize) -> T {
        -self.half_width + self.d_zeta() * from_usize(j)
    }

    /// Flat index of node `(i, j)`.
    #[inline]
    pub fn index(&self, i: usize, j: usize) -> usize {
        i * self.n_z + j
    }

    /// Circumferential neighbour `i + 1` (periodic).
    #[inline]
    pub fn next(&self, i: usize) -> usize {
        if i + 1 == self.n_theta { 0 } else { i + 1 }
    }

    /// Circumferential neighbour `i − 1` (periodic).
    #[inline]
    pub fn prev(&self, i: usize) -> usize {
        if i == 0 { self.n_theta - 1 } else { i - 1 }
    }

    /// Whether axial row `j` lies on a bearing edge.
    #[inline]
    pub fn is_edge_row(&self, j: usize) -> bool {
        j == 0 || j + 1 == self.n_z
    }

    /// Axial weight `w_j` of row `j` (½ on the edge rows, 1 inside).
    #[inline]
    pub fn row_weight(&self, j: usize) -> T {
        if self.is_edge_row(j) {
            cst(0.5)
        } else {
            T::one()
        }
    }

    /// Dimensionless control-volume area `A_j = Δθ Δζ w_j` of a node in row `j`.
    #[inline]
    pub fn area(&self, j: usize) -> T {
        self.d_theta() * self.d_zeta() * self.row_weight(j)
    }

    /// Total dimensionless area `2π L/R` (the sum of all node areas).
    pub fn total_area(&self) -> T {
        T::two_pi() * (self.half_width + self.half_width)
    }

    /// Circumferential index of the node nearest to angle `theta` (any real angle).
    pub fn nearest_theta_index(&self, theta: T) -> usize {
        let turns = theta / T::two_pi();
        let frac = turns - turns.floor();
        let k = (frac * from_usize(self.n_theta)).round();
        let k = crate::scalar::to_f64(k) as usize;
        if k >= self.n_theta { 0 } else { k }
    }
}

/// Wraps an angle difference into `(−π, π]`.
pub fn wrap_angle<T: Real>(a: T) -> T {
    let two_pi = T::two_pi();
    let mut d = a - two_pi * (a / two_pi).round();
    if d <= -T::pi() {
        d += two_pi;
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn areas_sum_to_the_bearing_surface() {
        let g = Grid::<f64>::new(24, 7, 2.0, AxialBoundary::Ambient).unwrap();
        let s: f64 = (0..g.n_theta())
            .flat_map(|_| (0..g.n_z()).map(|j| g.area(j)))
            .sum();
        assert!((s - g.total_area()).abs() < 1e-12);
        assert!((g.zeta(0) + 1.0).abs() < 1e-15 && (g.zeta(6) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn rejects_small_grids_and_bad_length() {
        assert!(Grid::<f64>::new(4, 7, 2.0, AxialBoundary::Ambient).is_err());
        assert!(Grid::<f64>::new(16, 2, 2.0, AxialBoundary::Ambient).is_err());
        assert!(Grid::<f64>::new(16, 5, f64::NAN, AxialBoundary::Ambient).is_err());
        assert!(Grid::<f64>::new(16, 5, -1.0, AxialBoundary::Ambient).is_err());
    }

    #[test]
    fn nearest_index_and_wrap() {
        let g = Grid::<f64>::new(12, 3, 1.0, AxialBoundary::Ambient).unwrap();
        assert_eq!(g.nearest_theta_index(core::f64::consts::PI), 6);
        assert_eq!(g.nearest_theta_index(-0.01), 0);
        assert_eq!(g.nearest_theta_index(2.0 * core::f64::consts::PI - 0.1), 0);
        assert!((wrap_angle(3.0 * core::f64::consts::PI) - core::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5f64) + 0.5).abs() < 1e-15);
    }
}
