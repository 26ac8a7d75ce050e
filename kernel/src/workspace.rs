//! Owned buffers for callers with an allocator (`alloc` feature).
//!
//! Setup may allocate; the solves themselves only borrow these buffers.

use alloc::vec;
use alloc::vec::Vec;

use crate::bearing::{Bearing, FilmState};
use crate::memory::{MemReq, Memory};
use crate::models::{AsperityModel, CavitationModel};
use crate::scalar::Real;

/// Film fields and memory for one bearing, allocated once.
#[derive(Debug, Clone)]
pub struct Workspace<T> {
    /// Dimensionless pressure per node.
    pub pressure: Vec<T>,
    /// Void fraction per node.
    pub void_fraction: Vec<T>,
    /// Dimensionless gap per node.
    pub gap: Vec<T>,
    /// Asperity contact pressure per node, Pa.
    pub asperity_pressure: Vec<T>,
    /// Elastic deflection per node, m.
    pub deflection: Vec<T>,
    /// Solver memory: scalars, indices, flags.
    pub memory: OwnedMemory<T>,
}

/// Owned backing of a [`Memory`].
#[derive(Debug, Clone, Default)]
pub struct OwnedMemory<T> {
    /// Scalars.
    pub reals: Vec<T>,
    /// Indices.
    pub indices: Vec<usize>,
    /// Flags.
    pub flags: Vec<u8>,
}

impl<T: Real> OwnedMemory<T> {
    /// Buffers holding `req`.
    pub fn new(req: MemReq) -> Self {
        Self {
            reals: vec![T::zero(); req.reals],
            indices: vec![0; req.indices],
            flags: vec![0; req.flags],
        }
    }

    /// Borrows the buffers as a [`Memory`].
    pub fn borrow(&mut self) -> Memory<'_, T> {
        Memory::new(&mut self.reals, &mut self.indices, &mut self.flags)
    }
}

impl<T: Real> Workspace<T> {
    /// Fields for `n` nodes and memory holding `req` (e.g.
    /// [`crate::stepper::Stepper::memory`]), with a zero initial guess
    /// (flooded, ambient).
    pub fn with_memory(n: usize, req: MemReq) -> Self {
        Self {
            pressure: vec![T::zero(); n],
            void_fraction: vec![T::zero(); n],
            gap: vec![T::one(); n],
            asperity_pressure: vec![T::zero(); n],
            deflection: vec![T::zero(); n],
            memory: OwnedMemory::new(req),
        }
    }

    /// Buffers sized for the steady solves of `bearing`.
    pub fn new<C: CavitationModel<T>, A: AsperityModel<T>>(bearing: &Bearing<T, C, A>) -> Self {
        Self::with_memory(bearing.grid().len(), bearing.memory())
    }

    /// Borrows the fields as a [`FilmState`] and the memory, for a solve call.
    pub fn split(&mut self) -> (FilmState<'_, T>, Memory<'_, T>) {
        (
            FilmState {
                pressure: &mut self.pressure,
                void_fraction: &mut self.void_fraction,
                gap: &mut self.gap,
                asperity_pressure: &mut self.asperity_pressure,
                deflection: &mut self.deflection,
            },
            self.memory.borrow(),
        )
    }
}
