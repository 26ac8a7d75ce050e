//! Typed caller memory, the faer way: every entry point states what it
//! needs as a [`MemReq`] (scalars, indices, flags), and the caller passes a
//! [`Memory`] of three typed slices that the kernel carves without
//! allocating. Pivots live in `usize`, node masks in `u8`: nothing is encoded
//! as a float.
//!
//! An embedded caller backs a [`Memory`] with three static arrays; with the
//! `alloc` feature, [`crate::workspace::Workspace`] owns three `Vec`s sized
//! from a requirement. (The `dyn-stack` crate of faer does the same with one
//! untyped byte buffer; three typed slices need no `unsafe` and no alignment
//! bookkeeping, and are what a `static` array gives directly.)

use crate::error::{KernelError, check_len};

/// How much memory an operation needs, by kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MemReq {
    /// Scalars (`T`).
    pub reals: usize,
    /// Indices (`usize`: pivots).
    pub indices: usize,
    /// Flags (`u8`: node conditions).
    pub flags: usize,
}

impl MemReq {
    /// `n` scalars.
    #[must_use]
    pub const fn reals(n: usize) -> Self {
        Self {
            reals: n,
            indices: 0,
            flags: 0,
        }
    }

    /// `n` indices.
    #[must_use]
    pub const fn indices(n: usize) -> Self {
        Self {
            reals: 0,
            indices: n,
            flags: 0,
        }
    }

    /// `n` flags.
    #[must_use]
    pub const fn flags(n: usize) -> Self {
        Self {
            reals: 0,
            indices: 0,
            flags: n,
        }
    }

    /// Both requirements at once (side by side), saturating on overflow so an
    /// absurd request fails the length check instead of wrapping.
    #[must_use]
    pub const fn and(self, other: Self) -> Self {
        Self {
            reals: self.reals.saturating_add(other.reals),
            indices: self.indices.saturating_add(other.indices),
            flags: self.flags.saturating_add(other.flags),
        }
    }
}

impl MemReq {
    /// Room for either requirement (one at a time, in the same memory).
    #[must_use]
    pub const fn either(self, other: Self) -> Self {
        const fn max(a: usize, b: usize) -> usize {
            if a > b { a } else { b }
        }
        Self {
            reals: max(self.reals, other.reals),
            indices: max(self.indices, other.indices),
            flags: max(self.flags, other.flags),
        }
    }
}

/// Caller-owned memory: three typed slices carved front to back.
#[derive(Debug)]
pub struct Memory<'a, T> {
    reals: &'a mut [T],
    indices: &'a mut [usize],
    flags: &'a mut [u8],
}

impl<'a, T> Memory<'a, T> {
    /// Memory over the three slices.
    pub fn new(reals: &'a mut [T], indices: &'a mut [usize], flags: &'a mut [u8]) -> Self {
        Self {
            reals,
            indices,
            flags,
        }
    }

    /// Checks that the memory holds at least `req`.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] naming the short kind.
    pub fn check(&self, req: MemReq) -> Result<(), KernelError> {
        check_len("scratch (scalars)", self.reals, req.reals)?;
        check_len("scratch (indices)", self.indices, req.indices)?;
        check_len("scratch (flags)", self.flags, req.flags)
    }

    /// The next `n` scalars.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] if fewer are left.
    pub fn take_reals(&mut self, n: usize) -> Result<&'a mut [T], KernelError> {
        check_len("scratch (scalars)", self.reals, n)?;
        let (head, tail) = core::mem::take(&mut self.reals).split_at_mut(n);
        self.reals = tail;
        Ok(head)
    }

    /// The next `n` indices.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] if fewer are left.
    pub fn take_indices(&mut self, n: usize) -> Result<&'a mut [usize], KernelError> {
        check_len("scratch (indices)", self.indices, n)?;
        let (head, tail) = core::mem::take(&mut self.indices).split_at_mut(n);
        self.indices = tail;
        Ok(head)
    }

    /// The next `n` flags.
    ///
    /// # Errors
    /// [`KernelError::BufferTooSmall`] if fewer are left.
    pub fn take_flags(&mut self, n: usize) -> Result<&'a mut [u8], KernelError> {
        check_len("scratch (flags)", self.flags, n)?;
        let (head, tail) = core::mem::take(&mut self.flags).split_at_mut(n);
        self.flags = tail;
        Ok(head)
    }

    /// A shorter-lived view of the rest, for a call that carves its own part.
    pub fn reborrow(&mut self) -> Memory<'_, T> {
        Memory {
            reals: &mut *self.reals,
            indices: &mut *self.indices,
            flags: &mut *self.flags,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn carves_in_order_and_reports_shortfalls() {
        let (mut r, mut i, mut f) = ([0.0f64; 5], [0usize; 2], [0u8; 3]);
        let mut mem = Memory::new(&mut r, &mut i, &mut f);
        assert!(mem.check(MemReq::reals(5).and(MemReq::indices(2))).is_ok());
        assert!(mem.check(MemReq::flags(4)).is_err());
        assert_eq!(
            MemReq::reals(5).either(MemReq::reals(2).and(MemReq::flags(3))),
            MemReq::reals(5).and(MemReq::flags(3))
        );
        let a = mem.take_reals(3).unwrap();
        a[0] = 1.0;
        assert_eq!(mem.take_reals(2).unwrap().len(), 2);
        assert!(matches!(
            mem.take_reals(1),
            Err(KernelError::BufferTooSmall {
                needed: 1,
                got: 0,
                ..
            })
        ));
        assert_eq!(mem.take_indices(2).unwrap().len(), 2);
        assert_eq!(mem.reborrow().take_flags(3).unwrap().len(), 3);
        assert_eq!(r[0], 1.0);
    }
}
