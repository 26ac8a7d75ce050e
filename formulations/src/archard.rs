//! Archard wear (seed 001): wear depth proportional to contact pressure
//! times sliding distance,
//!
//! ```text
//! Δh = k p |Δs|          (k in m²/N = 1/Pa, p in Pa, Δs in m: Δh in m)
//! ```
//!
//! * **Running surface** ([`ArchardWear`], a damage law): the asperity
//!   pressure of each committed step and the sliding distance `|U| Δt` of
//!   the journal surface over the bore, `Δh_k = k p_asp,k |U| Δt`, with the
//!   step's end values (the stepper's implicit step ends there).
//! * **Fretting at the shell back**: the contact pressure `p_k^i` and slip
//!   `Δs_k^i` of an imported history (FE, at `M` crank angles; seed 001
//!   uses 26), `Δh_k = Σ_i k_g p_k^i |Δs_k^i|` ([`archard_depth`] per entry),
//!   with seed 001's `k_g = 4.637·10⁻¹² mm²/N` ([`SEED_001_FRETTING_COEFFICIENT`]).
//!
//! Seed 001 states `k_g` in mm²/N with p in MPa (N/mm²) and s in mm, which
//! gives mm: the same product in SI is `k_g = 4.637·10⁻¹⁸ m²/N`.

use bigend_kernel::damage::{CommittedStep, DamageLaw, MapInfo};
use bigend_kernel::scalar::Real;

/// Seed 001's fretting wear coefficient `k_g = 4.637·10⁻¹² mm²/N`, in m²/N.
pub const SEED_001_FRETTING_COEFFICIENT: f64 = 4.637e-18;

/// The Archard wear depth `k p |s|` (m) of one contact pressure `p` (Pa)
/// acting over a slip `s` (m), for a wear coefficient `k` (m²/N).
#[inline]
pub fn archard_depth<T: Real>(k: T, p: T, s: T) -> T {
    k * p * s.abs()
}

/// Archard wear of the running surface (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArchardWear<T> {
    /// Wear coefficient `k`, m²/N.
    pub coefficient: T,
}

impl<T> ArchardWear<T> {
    /// Name as used in case files (`damage = ["archard"]`).
    pub const NAME: &'static str = "archard";
}

impl<T: Real> DamageLaw<T> for ArchardWear<T> {
    const MAPS: usize = 1;
    const STATE: usize = 0;

    fn map_info(&self, index: usize) -> Option<MapInfo> {
        (index == 0).then_some(MapInfo {
            name: "wear_m",
            description: "Archard wear depth of the running surface, m",
        })
    }

    fn start(&self, _initial: &CommittedStep<'_, T>, _state: &mut [T]) {}

    fn accumulate(&self, step: &CommittedStep<'_, T>, maps: &mut [T], _state: &mut [T]) {
        let slip = step.sliding_speed * step.dt;
        for (depth, &p) in maps.iter_mut().zip(step.asperity_pressure) {
            *depth += archard_depth(self.coefficient, p, slip);
        }
    }
}
