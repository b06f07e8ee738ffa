//! The scalar types the crate is generic over (`f32`, `f64`), and the arithmetic its closed
//! forms are written in (scalars, or lanes of them).

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use nalgebra::RealField;

use crate::trig::FastTrig;

pub(crate) mod sealed {
    /// What [`super::Real`] needs beyond nalgebra's `RealField`: the crate's arithmetic, its
    /// `sin_cos` and its `atan2`. A `pub` trait in a private module, so that outside code can neither
    /// name nor implement it: `Real` is implemented for `f32` and `f64` only.
    pub trait Sealed:
        super::Arithmetic<Mask = bool> + crate::trig::FastTrig + crate::atan2::FastAtan
    {
    }
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// The arithmetic the closed forms of D, C q̇, G and the dynamics are written in: a [`Real`]
/// scalar, or [`crate::Lanes`] of them evaluated in lockstep. Crate-private (a `pub` trait
/// in a private module): implemented for `f32`, `f64` and their lanes only.
///
/// The method names differ from nalgebra's so that a [`Real`] never sees two candidates.
pub trait Arithmetic:
    Copy
    + PartialEq
    + Debug
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// One flag per lane: `bool` for a scalar.
    type Mask: Copy + Debug + PartialEq;

    /// An `f64` constant (in every lane).
    fn constant(x: f64) -> Self;

    /// `(sin x, cos x)` (rad), by [`FastTrig::sin_cos_n`] (each lane on its own).
    fn sin_cos_of(self) -> (Self, Self);

    /// `([sin a, sin b], [cos a, cos b])`, evaluated together.
    fn sin_cos_of_pair(a: Self, b: Self) -> ([Self; 2], [Self; 2]);

    /// `tanh x`.
    fn tanh_of(self) -> Self;

    /// Lane by lane, `a` where `mask` is set, else `b`, by bit masks rather than a branch.
    fn choose(mask: Self::Mask, a: Self, b: Self) -> Self;

    /// Whether `mask` is set in every lane.
    fn all_set(mask: Self::Mask) -> bool;

    /// Whether `mask` is set in any lane.
    fn any_set(mask: Self::Mask) -> bool;
}

/// A real scalar the leg model is computed in: `f32` or `f64`, and no other (the trait is
/// sealed).
///
/// It adds to nalgebra's [`RealField`] the conversion of `f64` constants. Every sine and
/// cosine the crate computes is accurate to `ε` absolute (`ε` = `T::EPSILON`, 2⁻⁵² for `f64`,
/// 2⁻²³ for `f32`) for angles up to 1e5 rad (`f64`) or any finite angle (`f32`), by the
/// crate's own kernels; an `f64` angle beyond 1e5 rad goes to the platform's `sin` and
/// `cos`. A NaN or ±∞ angle gives NaN.
pub trait Real: RealField + Copy + sealed::Sealed {
    /// Converts an `f64` constant or parameter (rounding to nearest for `f32`).
    fn cast_f64(x: f64) -> Self;

    /// Converts to `f64` (exact).
    fn as_f64(self) -> f64;

    /// The smallest positive normal value (`MIN_POSITIVE`).
    #[doc(hidden)]
    fn smallest_normal() -> Self;

    /// The largest finite value (`MAX`).
    #[doc(hidden)]
    fn largest_finite() -> Self;
}

macro_rules! scalar {
    ($($float:ty, $bits:ty);*) => {$(
        impl Real for $float {
            #[inline(always)]
            fn cast_f64(x: f64) -> Self {
                x as $float
            }

            #[inline(always)]
            fn as_f64(self) -> f64 {
                self.into()
            }

            #[inline(always)]
            fn smallest_normal() -> Self {
                <$float>::MIN_POSITIVE
            }

            #[inline(always)]
            fn largest_finite() -> Self {
                <$float>::MAX
            }
        }

        impl Arithmetic for $float {
            type Mask = bool;

            #[inline(always)]
            fn constant(x: f64) -> Self {
                <$float as Real>::cast_f64(x)
            }

            #[inline(always)]
            fn sin_cos_of(self) -> (Self, Self) {
                self.sin_cos_fast()
            }

            #[inline(always)]
            fn sin_cos_of_pair(a: Self, b: Self) -> ([Self; 2], [Self; 2]) {
                <$float as FastTrig>::sin_cos2([a, b])
            }

            #[inline(always)]
            fn tanh_of(self) -> Self {
                <$float as nalgebra::ComplexField>::tanh(self)
            }

            #[inline(always)]
            fn choose(mask: bool, a: Self, b: Self) -> Self {
                let mask = <$bits>::from(mask).wrapping_neg();
                Self::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
            }

            #[inline(always)]
            fn all_set(mask: bool) -> bool {
                mask
            }

            #[inline(always)]
            fn any_set(mask: bool) -> bool {
                mask
            }
        }
    )*};
}
scalar!(f32, u32; f64, u64);

/// The first NaN or infinite component of `v`: its index and its value (as `f64`, for an
/// error to carry).
pub(crate) fn first_non_finite<T: Real>(v: &nalgebra::Vector3<T>) -> Option<(usize, f64)> {
    v.iter()
        .enumerate()
        .find(|(_, x)| !x.is_finite())
        .map(|(axis, x)| (axis, x.as_f64()))
}

/// Shorthand for converting a constant into the generic scalar.
#[inline(always)]
pub(crate) fn lit<T: Real>(x: f64) -> T {
    <T as Real>::cast_f64(x)
}
