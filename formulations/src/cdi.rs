//! The Cavitation Damage Index (seed 000, eq. 1; Dini et al. 2014).
//!
//! Per node `k`, the vapour volume of the control volume is
//!
//! ```text
//! V_k = r_k h_k A_k          (r the void fraction, h the gap, A the node area)
//! ```
//!
//! and at every **reformation event** — vapour before the step, none after —
//! the collapse rate is added:
//!
//! ```text
//! CDI_k += |ΔV_k / Δt| = V_k,before / Δt      when V_k,before > 0 and V_k,after = 0
//! ```
//!
//! summed over the steps the caller observes (a periodic cycle: the caller
//! clears the maps at the cycle's start). A node holds vapour when its void
//! fraction exceeds [`CavitationDamageIndex::threshold`] (by default the
//! kernel's [`CAVITATED_THRESHOLD`], the one of the cavitated fraction): a
//! converged film carries `r` exactly zero only up to the solver tolerance,
//! so "none after" means `r ≤ threshold`, and the vapour volume of such a
//! node counts as zero.
//!
//! Only film nodes count: a node that a moving supply region (a crankpin
//! oil hole) floods during the step loses its vapour by the boundary
//! condition, in one step whatever the step length, which would make the
//! index grow as `1/Δt` under refinement; its vapour is dropped without an
//! event ([`CommittedStep::is_film`]).
//!
//! Maps (m³/s and a count per node): the index itself and the number of
//! collapse events. State: the vapour volume after the last observed step
//! (m³). The index is per node, so it scales with the node area: compare
//! maps on one grid, or the normalised map across grids.

use bigend_kernel::bearing::CAVITATED_THRESHOLD;
use bigend_kernel::damage::{CommittedStep, DamageLaw, MapInfo};
use bigend_kernel::scalar::{Real, cst};

/// The Cavitation Damage Index law (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CavitationDamageIndex<T> {
    /// Void fraction above which a node holds vapour.
    pub threshold: T,
}

impl<T: Real> Default for CavitationDamageIndex<T> {
    fn default() -> Self {
        Self {
            threshold: cst(CAVITATED_THRESHOLD),
        }
    }
}

impl<T: Real> CavitationDamageIndex<T> {
    /// Name as used in case files (`damage = ["cdi"]`).
    pub const NAME: &'static str = "cdi";

    /// Vapour volume of node `k` (m³): zero when it holds no vapour.
    fn vapour_volume(&self, step: &CommittedStep<'_, T>, k: usize) -> T {
        let r = step.void_fraction[k];
        if r > self.threshold {
            r * step.gap_m(k) * step.node_area_m2(k)
        } else {
            T::zero()
        }
    }
}

impl<T: Real> DamageLaw<T> for CavitationDamageIndex<T> {
    const MAPS: usize = 2;
    const STATE: usize = 1;

    fn map_info(&self, index: usize) -> Option<MapInfo> {
        match index {
            0 => Some(MapInfo {
                name: "cdi_m3_per_s",
                description: "cavitation damage index: vapour collapse rate summed over the reformation events, m³/s",
            }),
            1 => Some(MapInfo {
                name: "collapse_events",
                description: "number of reformation (vapour collapse) events",
            }),
            _ => None,
        }
    }

    fn start(&self, initial: &CommittedStep<'_, T>, state: &mut [T]) {
        for (k, v) in state.iter_mut().enumerate() {
            *v = self.vapour_volume(initial, k);
        }
    }

    fn accumulate(&self, step: &CommittedStep<'_, T>, maps: &mut [T], state: &mut [T]) {
        let n = step.grid.len();
        let (index, events) = maps.split_at_mut(n);
        for k in 0..n {
            let before = state[k];
            let after = self.vapour_volume(step, k);
            // The node's condition last: it is dearer than the test
            // (the supply regions' covers), and a collapse is rare.
            let collapse = before > T::zero() && after == T::zero() && step.dt > T::zero();
            if collapse && step.is_film(k) {
                index[k] += before / step.dt;
                events[k] += T::one();
            }
            state[k] = after;
        }
    }
}
