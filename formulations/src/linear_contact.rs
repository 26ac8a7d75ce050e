//! Linear complementarity asperity contact (seed 000).
//!
//! The contact pressure `p_asp` and the gap `g` above a contact threshold
//! `h_c` are a complementary pair,
//!
//! ```text
//! g − h_c ≥ 0,   p_asp ≥ 0,   (g − h_c) p_asp = 0,
//! ```
//!
//! where the surfaces deform linearly under contact, `g = h + p_asp / k_c`
//! (`h` the rigid gap, `k_c` the contact stiffness in Pa/m, e.g. the
//! composite modulus over the thickness of the deforming layer). The pair
//! at a node involves only that node, so its exact solution is closed-form:
//!
//! ```text
//! p_asp = k_c max(0, h_c − h),   g = max(h, h_c),
//! ```
//!
//! i.e. the Fischer–Burmeister equation `φ_FB(g − h_c, p_asp/k_c) = 0` is
//! satisfied exactly, not to a tolerance. The film sees the deformed gap `g`.
//! Without a compliance (`k_c → ∞`) the rigid problem is ill-posed — the
//! contact force would concentrate on the few touching nodes with an
//! undetermined split — so `k_c` must be finite.
//!
//! **With an elastic bore** (`bigend_kernel::elastic`) the gap `h` above is
//! the deformed one, `h_rigid + C (p + p_asp)`, and the layer `k_c` acts in
//! series with the compliance `C`: the pair holds on the coupled gap. With
//! a modal compliance under complementarity the contact pressure and its
//! slope `∂p_asp/∂h = −k_c` sit in the film's Newton system (the modal
//! border, `solver.elastic_coupling = "monolithic"`); otherwise the
//! partitioned iteration converges the same pair. The layer is kept on
//! purpose: without it (`k_c → ∞`) a modal (rank-`m`) `C` leaves the pair
//! ill-posed, since every touching node adds a constraint `h_k = h_c` on
//! only `m + 2` unknowns, so the contact pressures are not unique. Where
//! `C` already contains the surface layer (an FE import with contact
//! elements), choose `k_c` large so that it is not counted twice.

use bigend_kernel::models::AsperityModel;
use bigend_kernel::{InputField, KernelError, Real};

/// Linear complementarity contact with threshold `h_c` and contact stiffness `k_c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearContact<T> {
    threshold: T,
    stiffness: T,
}

impl<T: Real> LinearContact<T> {
    /// Contact below gap `threshold` (m, `h_c ≥ 0`) with stiffness `stiffness` (Pa/m, positive).
    ///
    /// # Errors
    /// [`InputField::ContactThreshold`] for a negative or non-finite threshold,
    /// [`InputField::ContactStiffness`] for a stiffness that is not positive and finite.
    pub fn new(threshold: T, stiffness: T) -> Result<Self, KernelError> {
        if !(threshold >= T::zero() && threshold.is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::ContactThreshold,
            });
        }
        if !(stiffness > T::zero() && stiffness.is_finite()) {
            return Err(KernelError::InvalidInput {
                field: InputField::ContactStiffness,
            });
        }
        Ok(Self {
            threshold,
            stiffness,
        })
    }

    /// The contact threshold `h_c`, m.
    pub fn threshold(&self) -> T {
        self.threshold
    }

    /// The contact stiffness `k_c`, Pa/m.
    pub fn stiffness(&self) -> T {
        self.stiffness
    }
}

impl<T: Real> AsperityModel<T> for LinearContact<T> {
    const NAME: &'static str = "linear";

    fn pressure(&self, h: T) -> T {
        self.stiffness * (self.threshold - h).max(T::zero())
    }

    fn deformed_gap(&self, h: T) -> T {
        h.max(self.threshold)
    }

    /// `h_c` when it is positive: the deformed gap never falls below it.
    fn film_gap_floor(&self) -> Option<T> {
        (self.threshold > T::zero()).then_some(self.threshold)
    }

    /// 1 where the pair is in contact (`p_asp > 0`), 0 elsewhere.
    fn contact_area_ratio(&self, _h: T, pressure: T) -> T {
        if pressure > T::zero() {
            T::one()
        } else {
            T::zero()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bigend_kernel::film::fischer_burmeister;

    #[test]
    fn closed_form_satisfies_the_pair_exactly() {
        let m = LinearContact::new(1e-6, 1e13).unwrap();
        for h in [-2e-6, 0.0, 0.5e-6, 1e-6, 3e-6] {
            let p: f64 = m.pressure(h);
            let g = m.deformed_gap(h);
            // Deformation is linear: g = h + p/k.
            assert!((g - (h + p / 1e13)).abs() < 1e-18);
            assert!(g - 1e-6 >= 0.0 && p >= 0.0);
            assert!((fischer_burmeister((g - 1e-6) / 1e-6, p / (1e13 * 1e-6))).abs() < 1e-15);
        }
        assert!(LinearContact::new(-1.0f64, 1.0).is_err());
        assert!(LinearContact::new(0.0f64, 0.0).is_err());
        assert!(LinearContact::new(0.0f64, f64::NAN).is_err());
    }
}
