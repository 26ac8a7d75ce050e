//! Damage laws: observers of the committed steps of a [`crate::stepper::Stepper`].
//!
//! A damage law never changes the film: it reads each committed step and
//! adds to per-node maps (`PHYSICS.md` §6). The bearing knows nothing of
//! it; the stepper calls it on [`crate::stepper::Stepper::start`] (the
//! initial film, no damage) and on every [`crate::stepper::Stepper::commit`]:
//!
//! ```text
//! stepper.start(&bearing, supplies, &elastic, &mut state, &mut damage)?;
//! loop {
//!     stepper.step(&bearing, &inputs, &mut state)?;
//!     stepper.commit(&bearing, &state, &mut damage);   // the law observes the step
//! }
//! ```
//!
//! A law sees a [`CommittedStep`]: the kernel's dimensionless fields as they
//! are (gap `H = h/c`, void fraction `r`, film pressure `P = p/p_ref`), the
//! asperity pressure in Pa, the [`Scales`] that turn them into SI, the
//! sliding speed `U = ω_rel R` and the step length `Δt` (s). It writes
//! [`DamageLaw::MAPS`] maps of one value per node and may keep
//! [`DamageLaw::STATE`] values per node of its own (for the cavitation
//! damage index: the vapour volume before the step). Both live in caller
//! storage handed to [`Damage::new`], so a step never allocates.
//!
//! Several laws at once are a tuple: `(A, B)` is a damage law whose maps are
//! `A`'s then `B`'s, and whose state is `A`'s then `B`'s; nest tuples for
//! more. The choice is made at compile time, like the other plug-ins.
//! [`NoDamage`] (no maps, no state) and the unit observer `()` are the free
//! no-ops.

use crate::error::{InputField, KernelError, check_len};
use crate::grid::Grid;
use crate::scalar::Real;
use crate::supply::{NodeCondition, SupplyRegion, node_condition};

/// The scales that turn the kernel's dimensionless fields into SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales<T> {
    /// Operating radial clearance `c`, m (`h = c H`).
    pub clearance: T,
    /// Bearing radius `R`, m (node area `A = R² A_ζθ`).
    pub radius: T,
    /// Pressure scale `p_ref`, Pa (`p = p_ref P`).
    pub pressure: T,
}

/// One committed film state and the step that led to it, as a damage law sees it.
#[derive(Debug, Clone, Copy)]
pub struct CommittedStep<'a, T> {
    /// The film grid (node `k = i n_z + j`).
    pub grid: &'a Grid<T>,
    /// Gap the film sees per node, `H = h/c` (dimensionless).
    pub gap: &'a [T],
    /// Void fraction `r` per node (vapour share of the gap).
    pub void_fraction: &'a [T],
    /// Film pressure per node, `P = p/p_ref` (dimensionless).
    pub pressure: &'a [T],
    /// Asperity contact pressure per node, Pa.
    pub asperity_pressure: &'a [T],
    /// The supply regions of the step (dimensionless, [`crate::supply`]):
    /// the nodes they flood are not film nodes ([`CommittedStep::is_film`]).
    pub supplies: &'a [SupplyRegion<T>],
    /// Scales to SI.
    pub scales: Scales<T>,
    /// Sliding speed `U = ω_rel R` of the journal surface over the bore at the end of the step, m/s.
    pub sliding_speed: T,
    /// Step length `Δt`, s; zero for the initial state ([`DamageLaw::start`]).
    pub dt: T,
}

impl<T: Real> CommittedStep<'_, T> {
    /// Gap at node `k`, m.
    #[inline]
    pub fn gap_m(&self, k: usize) -> T {
        self.gap[k] * self.scales.clearance
    }

    /// Film pressure at node `k`, Pa.
    #[inline]
    pub fn pressure_pa(&self, k: usize) -> T {
        self.pressure[k] * self.scales.pressure
    }

    /// Whether node `k` is a film node at the end of the step: neither in
    /// a supply region nor on an ambient edge, whose pressure and void
    /// fraction the boundary condition sets.
    pub fn is_film(&self, k: usize) -> bool {
        let n_z = self.grid.n_z();
        matches!(
            node_condition(self.grid, self.supplies, T::zero(), k / n_z, k % n_z),
            NodeCondition::Free
        )
    }

    /// Control-volume area of node `k`, m².
    #[inline]
    pub fn node_area_m2(&self, k: usize) -> T {
        let r = self.scales.radius;
        self.grid.area(k % self.grid.n_z()) * r * r
    }
}

/// The name and unit of one damage map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MapInfo {
    /// Column name in output files (`cdi_m3_per_s`, …).
    pub name: &'static str,
    /// What the map holds, with its unit.
    pub description: &'static str,
}

/// A damage law: accumulates per-node maps over committed steps (module docs).
pub trait DamageLaw<T: Real> {
    /// Maps per node the law writes.
    const MAPS: usize;
    /// Values per node of the law's own state.
    const STATE: usize;

    /// Name and unit of map `index` (`index < MAPS`; `None` beyond).
    fn map_info(&self, index: usize) -> Option<MapInfo>;

    /// Takes the initial film `initial` (`dt = 0`) into the law's state;
    /// adds no damage. `state` holds `STATE` blocks of `n` values.
    fn start(&self, initial: &CommittedStep<'_, T>, state: &mut [T]);

    /// Adds the damage of the step that ended in `step` to `maps` (`MAPS`
    /// blocks of `n` values, block `m` is map `m`) and moves `state` on.
    fn accumulate(&self, step: &CommittedStep<'_, T>, maps: &mut [T], state: &mut [T]);
}

/// No damage accounting: no maps, no state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoDamage;

impl<T: Real> DamageLaw<T> for NoDamage {
    const MAPS: usize = 0;
    const STATE: usize = 0;

    fn map_info(&self, _index: usize) -> Option<MapInfo> {
        None
    }

    fn start(&self, _initial: &CommittedStep<'_, T>, _state: &mut [T]) {}

    fn accumulate(&self, _step: &CommittedStep<'_, T>, _maps: &mut [T], _state: &mut [T]) {}
}

/// Two laws at once: `A`'s maps and state first, then `B`'s.
impl<T: Real, A: DamageLaw<T>, B: DamageLaw<T>> DamageLaw<T> for (A, B) {
    const MAPS: usize = A::MAPS + B::MAPS;
    const STATE: usize = A::STATE + B::STATE;

    fn map_info(&self, index: usize) -> Option<MapInfo> {
        if index < A::MAPS {
            self.0.map_info(index)
        } else {
            self.1.map_info(index - A::MAPS)
        }
    }

    fn start(&self, initial: &CommittedStep<'_, T>, state: &mut [T]) {
        let (a, b) = state.split_at_mut(A::STATE * initial.grid.len());
        self.0.start(initial, a);
        self.1.start(initial, b);
    }

    fn accumulate(&self, step: &CommittedStep<'_, T>, maps: &mut [T], state: &mut [T]) {
        let n = step.grid.len();
        let (maps_a, maps_b) = maps.split_at_mut(A::MAPS * n);
        let (state_a, state_b) = state.split_at_mut(A::STATE * n);
        self.0.accumulate(step, maps_a, state_a);
        self.1.accumulate(step, maps_b, state_b);
    }
}

/// What observes the committed steps of a stepper: a [`Damage`], or `()` for nothing.
pub trait StepObserver<T> {
    /// Checks that the observer fits a grid of `nodes` nodes.
    ///
    /// # Errors
    /// [`KernelError::InvalidInput`] (`InputField::Damage`) when it was made for another grid.
    fn validate(&self, _nodes: usize) -> Result<(), KernelError> {
        Ok(())
    }
    /// Sees the initial film of [`crate::stepper::Stepper::start`].
    fn start(&mut self, initial: &CommittedStep<'_, T>);
    /// Sees a committed step.
    fn commit(&mut self, step: &CommittedStep<'_, T>);
}

impl<T> StepObserver<T> for () {
    fn start(&mut self, _initial: &CommittedStep<'_, T>) {}
    fn commit(&mut self, _step: &CommittedStep<'_, T>) {}
}

/// A damage law with its maps and state on caller storage.
#[derive(Debug)]
pub struct Damage<'a, T, D> {
    law: D,
    nodes: usize,
    maps: &'a mut [T],
    state: &'a mut [T],
}

impl<'a, T: Real, D: DamageLaw<T>> Damage<'a, T, D> {
    /// Map storage `law` needs on `nodes` nodes (values).
    pub const fn maps_len(nodes: usize) -> usize {
        D::MAPS * nodes
    }

    /// State storage `law` needs on `nodes` nodes (values).
    pub const fn state_len(nodes: usize) -> usize {
        D::STATE * nodes
    }

    /// `law` on `grid`, with its maps in `maps` (at least
    /// [`Damage::maps_len`], zeroed here) and its state in `state` (at least
    /// [`Damage::state_len`]; filled by the stepper's start).
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] for short storage.
    pub fn new(
        law: D,
        grid: &Grid<T>,
        maps: &'a mut [T],
        state: &'a mut [T],
    ) -> Result<Self, KernelError> {
        let nodes = grid.len();
        check_len("damage maps", maps, Self::maps_len(nodes))?;
        check_len("damage state", state, Self::state_len(nodes))?;
        let maps = &mut maps[..Self::maps_len(nodes)];
        maps.fill(T::zero());
        Ok(Self {
            law,
            nodes,
            maps,
            state: &mut state[..Self::state_len(nodes)],
        })
    }

    /// The law.
    pub fn law(&self) -> &D {
        &self.law
    }

    /// Map `index` (one value per node), `None` beyond [`DamageLaw::MAPS`].
    pub fn map(&self, index: usize) -> Option<&[T]> {
        (index < D::MAPS).then(|| &self.maps[index * self.nodes..(index + 1) * self.nodes])
    }

    /// Sets every map to zero (the law's state is kept), e.g. at the start
    /// of a cycle, so the maps hold the damage of that cycle alone.
    pub fn clear_maps(&mut self) {
        self.maps.fill(T::zero());
    }
}

impl<T: Real, D: DamageLaw<T>> StepObserver<T> for Damage<'_, T, D> {
    fn validate(&self, nodes: usize) -> Result<(), KernelError> {
        if nodes == self.nodes {
            Ok(())
        } else {
            Err(KernelError::InvalidInput {
                field: InputField::Damage,
            })
        }
    }

    fn start(&mut self, initial: &CommittedStep<'_, T>) {
        self.law.start(initial, self.state);
    }

    fn commit(&mut self, step: &CommittedStep<'_, T>) {
        self.law.accumulate(step, self.maps, self.state);
    }
}
