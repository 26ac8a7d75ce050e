//! The scalar bound of the kernel and small numeric helpers.

use nalgebra::RealField;

/// Scalar type of the kernel: `f64` (the default choice) or `f32`.
///
/// Transcendentals go through `libm` (nalgebra's `libm` feature), so this
/// works without `std`.
///
/// [`Real::Narrow`] is the scalar a preconditioner may store its data in:
/// `f32` for both. A preconditioner only has to bring the residual of a
/// flexible Krylov iteration down by a factor at each application, which
/// single precision does as well as double, while the iteration itself
/// (its basis, residuals and the operator) stays in `T`; half the bytes are
/// half the memory traffic where a grid's hierarchy no longer fits in the
/// caches (`bigend_formulations::multigrid`, "Mixed precision").
pub trait Real: RealField + Copy {
    /// The storage scalar of preconditioners (`f32`).
    type Narrow: Real;
    /// How many [`Real::Narrow`] values one `Self` value's memory holds.
    const NARROW_PER_REAL: usize;
    /// `self` rounded to [`Real::Narrow`] (to nearest).
    fn narrow(self) -> Self::Narrow;
    /// `x` as `Self` (exact).
    fn widen(x: Self::Narrow) -> Self;
    /// The memory of `values` as [`Real::NARROW_PER_REAL`] times as many
    /// [`Real::Narrow`] values (their contents are meaningless until
    /// written).
    fn narrow_slice(values: &mut [Self]) -> &mut [Self::Narrow];
}

impl Real for f64 {
    type Narrow = f32;
    const NARROW_PER_REAL: usize = 2;
    #[inline]
    fn narrow(self) -> f32 {
        // Rounds to nearest (to ±∞ outside f32's range).
        self as f32
    }
    #[inline]
    fn widen(x: f32) -> f64 {
        f64::from(x)
    }
    fn narrow_slice(values: &mut [f64]) -> &mut [f32] {
        bytemuck::cast_slice_mut(values)
    }
}

impl Real for f32 {
    type Narrow = f32;
    const NARROW_PER_REAL: usize = 1;
    #[inline]
    fn narrow(self) -> f32 {
        self
    }
    #[inline]
    fn widen(x: f32) -> f32 {
        x
    }
    fn narrow_slice(values: &mut [f32]) -> &mut [f32] {
        values
    }
}

/// Converts an `f64` constant to the scalar type.
#[inline]
pub fn cst<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Converts a scalar back to `f64` (for reports and error values).
#[inline]
pub fn to_f64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN)
}

/// Converts a count to the scalar type.
#[inline]
pub fn from_usize<T: Real>(n: usize) -> T {
    // Grid sizes are far below 2^52, so the conversion is exact in f64.
    cst(n as f64)
}

/// Values per block of [`all_finite`].
const FINITE_BLOCK: usize = 64;

/// Whether every value is finite (neither NaN nor infinite).
///
/// The test of a block has no early exit, so it runs as vector compares:
/// a solve checks its inputs (a modal compliance's shapes, `N m` values)
/// at every step, and a test that stops at the first bad value cannot be
/// vectorised. The blocks stop at the first bad one.
#[inline]
pub fn all_finite<T: Real>(values: &[T]) -> bool {
    values
        .chunks(FINITE_BLOCK)
        .all(|block| block.iter().fold(true, |ok, v| ok & v.is_finite()))
}

#[cfg(test)]
mod tests {
    use super::all_finite;

    #[test]
    fn all_finite_finds_a_bad_value_in_any_block() {
        let mut values = [1.5f64; 200];
        assert!(all_finite(&values));
        assert!(all_finite::<f64>(&[]));
        for (k, bad) in [
            (0, f64::NAN),
            (63, f64::INFINITY),
            (130, f64::NEG_INFINITY),
            (199, f64::NAN),
        ] {
            values[k] = bad;
            assert!(!all_finite(&values), "value {k}");
            assert!(!all_finite(&values.map(|v| v as f32)), "value {k} in f32");
            values[k] = 1.5;
        }
    }
}
