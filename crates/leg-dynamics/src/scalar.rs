//! The scalar types the crate is generic over (`f32`, `f64`) and a fast, accurate `sin_cos`.
//!
//! Every configuration needs the sines and cosines of the three joint angles, and in a
//! closed-form leg model they are most of the cost: two calls of the platform's `sin_cos`
//! take longer than the whole mass matrix, Coriolis vector and solve together. This module
//! evaluates the three pairs together with one shared Cody–Waite range reduction by π/2 and
//! minimax polynomials on [−π/4, π/4] (the fdlibm kernels for `f64`, the Cephes kernels for
//! `f32`), branch-free so that the compiler can vectorise across the joints. Accuracy is about
//! one ulp for |x| below [`Real::FAST_TRIG_LIMIT`]; beyond it (and for non-finite input) the
//! platform's `sin` and `cos` are used.

// The kernels' coefficients are quoted as their sources print them.
#![allow(clippy::excessive_precision)]

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use nalgebra::RealField;

pub(crate) mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// The arithmetic the closed forms of D, C q̇, G and the dynamics are written in: a [`Real`]
/// scalar, or [`crate::Lanes`] of them evaluated in lockstep. Sealed: implemented for `f32`,
/// `f64` and their lanes only.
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
    + sealed::Sealed
{
    /// An `f64` constant (in every lane).
    fn constant(x: f64) -> Self;

    /// `(sin x, cos x)`, accurate to about one ulp.
    fn sin_cos_of(self) -> (Self, Self);

    /// `([sin a, sin b], [cos a, cos b])`, evaluated together.
    fn sin_cos_of_pair(a: Self, b: Self) -> ([Self; 2], [Self; 2]);

    /// `tanh x`.
    fn tanh_of(self) -> Self;
}

/// A real scalar the leg model is computed in: implemented for `f32` and `f64` only.
///
/// It adds to nalgebra's [`RealField`] a fast `sin_cos` and lossless-enough conversion of
/// `f64` constants.
pub trait Real: RealField + Copy + Arithmetic + sealed::Sealed {
    /// Largest |x| (rad) for which the fast reduction is used.
    const FAST_TRIG_LIMIT: f64;

    /// Converts an `f64` constant or parameter (rounding to nearest for `f32`).
    fn cast_f64(x: f64) -> Self;

    /// Converts to `f64` (exact).
    fn as_f64(self) -> f64;

    /// `(sin x, cos x)` of three angles at once (rad), accurate to about one ulp.
    #[inline(always)]
    fn sin_cos3(x: [Self; 3]) -> ([Self; 3], [Self; 3]) {
        let ([s1, s2], [c1, c2]) = Self::sin_cos2([x[0], x[1]]);
        let ([s3, _], [c3, _]) = Self::sin_cos2([x[2], x[2]]);
        ([s1, s2, s3], [c1, c2, c3])
    }

    /// `(sin x, cos x)` of two angles at once (rad): one pass of two SIMD lanes.
    #[inline(always)]
    fn sin_cos2(x: [Self; 2]) -> ([Self; 2], [Self; 2]) {
        Self::sin_cos_n(x)
    }

    /// `(sin x, cos x)` of `N` angles at once (rad), the same kernel in every lane: each
    /// result is bit for bit the one a single evaluation gives.
    fn sin_cos_n<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]);

    /// `a` if `choose_a`, else `b`, by bit masks rather than a branch, so that a choice per
    /// SIMD lane stays in the SIMD registers.
    fn choose(choose_a: bool, a: Self, b: Self) -> Self;

    /// `(sin x, cos x)` of one angle (rad), accurate to about one ulp.
    fn sin_cos_fast(self) -> (Self, Self) {
        let (s, c) = Self::sin_cos2([self, self]);
        (s[0], c[0])
    }
}

macro_rules! scalar_arithmetic {
    ($($float:ty),*) => {$(
        impl Arithmetic for $float {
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
                <$float as Real>::sin_cos2([a, b])
            }

            #[inline(always)]
            fn tanh_of(self) -> Self {
                <$float as nalgebra::ComplexField>::tanh(self)
            }
        }
    )*};
}
scalar_arithmetic!(f32, f64);

/// Shorthand for converting a constant into the generic scalar.
#[inline(always)]
pub(crate) fn lit<T: Real>(x: f64) -> T {
    <T as Real>::cast_f64(x)
}

/// `(sin, cos)` of each of `x` by the reduced `kernel` when every |x| is within
/// [`Real::FAST_TRIG_LIMIT`] (one branch for all lanes, so that they vectorise), else by the
/// platform's functions.
#[inline(always)]
fn sin_cos_each<F: Real, const N: usize>(
    x: [F; N],
    kernel: impl Fn(F) -> (F, F),
) -> ([F; N], [F; N]) {
    let limit = F::cast_f64(F::FAST_TRIG_LIMIT);
    let mut s = x;
    let mut c = x;
    if x.iter().all(|v| v.abs() <= limit) {
        for ((s, c), v) in s.iter_mut().zip(&mut c).zip(x) {
            (*s, *c) = kernel(v);
        }
    } else {
        for ((s, c), v) in s.iter_mut().zip(&mut c).zip(x) {
            (*s, *c) = (v.sin(), v.cos());
        }
    }
    (s, c)
}

/// Applies the quadrant `n mod 4` to `(sin r, cos r)`.
macro_rules! quadrant {
    ($n:expr, $sr:expr, $cr:expr, $float:ty, $bits:ty, $sign:expr) => {{
        let n = $n;
        let odd = n & 1 != 0;
        let (a, b) = if odd { ($cr, $sr) } else { ($sr, $cr) };
        // sin flips sign in quadrants 2 and 3, cos in quadrants 1 and 2.
        let sin_flip: $bits = ((n >> 1) & 1) as $bits * $sign;
        let cos_flip: $bits = ((n.wrapping_add(1) >> 1) & 1) as $bits * $sign;
        (
            <$float>::from_bits(a.to_bits() ^ sin_flip),
            <$float>::from_bits(b.to_bits() ^ cos_flip),
        )
    }};
}

impl Real for f64 {
    // Cody–Waite with a 33-bit leading part keeps k·PIO2_HI exact for |k| < 2^20.
    const FAST_TRIG_LIMIT: f64 = 1.0e5;

    #[inline(always)]
    fn cast_f64(x: f64) -> Self {
        x
    }

    #[inline(always)]
    fn as_f64(self) -> f64 {
        self
    }

    #[inline(always)]
    fn choose(choose_a: bool, a: Self, b: Self) -> Self {
        let mask = u64::from(choose_a).wrapping_neg();
        Self::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
    }

    #[inline(always)]
    fn sin_cos_n<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
        sin_cos_each(x, sin_cos_f64_reduced)
    }
}

/// `a b + c`: fused (one rounding) where the target has FMA instructions, else a multiply
/// and an add. Fusing shortens the kernels' dependency chains; results then differ from a
/// build without FMA in the last bit.
#[inline(always)]
fn fma(a: f64, b: f64, c: f64) -> f64 {
    #[cfg(all(feature = "std", target_feature = "fma"))]
    {
        a.mul_add(b, c)
    }
    #[cfg(not(all(feature = "std", target_feature = "fma")))]
    {
        a * b + c
    }
}

#[inline(always)]
fn sin_cos_f64_reduced(x: f64) -> (f64, f64) {
    const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
    const PIO2_HI: f64 = 1.570_796_326_734_125_6; // first 33 bits of π/2
    const PIO2_LO: f64 = 6.077_100_506_506_192e-11; // π/2 − PIO2_HI
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5·2^52: adding it rounds to an integer
    // fdlibm __kernel_sin and __kernel_cos coefficients, |r| ≤ π/4.
    const S1: f64 = -1.666_666_666_666_663_2e-1;
    const S2: f64 = 8.333_333_333_322_49e-3;
    const S3: f64 = -1.984_126_982_985_795e-4;
    const S4: f64 = 2.755_731_370_707_006_8e-6;
    const S5: f64 = -2.505_076_025_340_686_3e-8;
    const S6: f64 = 1.589_690_995_211_55e-10;
    const C1: f64 = 4.166_666_666_666_660_2e-2;
    const C2: f64 = -1.388_888_888_887_411e-3;
    const C3: f64 = 2.480_158_728_947_673e-5;
    const C4: f64 = -2.755_731_435_139_066_3e-7;
    const C5: f64 = 2.087_572_321_298_175e-9;
    const C6: f64 = -1.135_964_755_778_819_5e-11;

    let shifted = fma(x, FRAC_2_PI, ROUND);
    let k = shifted - ROUND;
    // The low mantissa bits of `shifted` hold k mod 2^51 in two's complement.
    let n = shifted.to_bits() as u32;
    let r = fma(-k, PIO2_LO, fma(-k, PIO2_HI, x));
    let z = r * r;
    // Estrin's scheme: the polynomials in z = r² evaluated as a tree, not Horner's chain,
    // which halves the latency of the longest dependency chain.
    let z2 = z * z;
    let z4 = z2 * z2;
    let sin_poly = fma(z4, fma(z, S6, S5), fma(z2, fma(z, S4, S3), fma(z, S2, S1)));
    let cos_poly = fma(z4, fma(z, C6, C5), fma(z2, fma(z, C4, C3), fma(z, C2, C1)));
    let sr = fma(r * z, sin_poly, r);
    let hz = 0.5 * z;
    let one_minus_hz = 1.0 - hz;
    // fdlibm's compensation keeps 1 − z/2 accurate to the last bit.
    let cr = one_minus_hz + fma(z2, cos_poly, (1.0 - one_minus_hz) - hz);
    quadrant!(n, sr, cr, f64, u64, 1u64 << 63)
}

impl Real for f32 {
    // The three-part reduction of Cephes `sinf` is exact below 8192.
    const FAST_TRIG_LIMIT: f64 = 8192.0;

    #[inline(always)]
    fn cast_f64(x: f64) -> Self {
        x as f32
    }

    #[inline(always)]
    fn as_f64(self) -> f64 {
        f64::from(self)
    }

    #[inline(always)]
    fn choose(choose_a: bool, a: Self, b: Self) -> Self {
        let mask = u32::from(choose_a).wrapping_neg();
        Self::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
    }

    #[inline(always)]
    fn sin_cos_n<const N: usize>(x: [f32; N]) -> ([f32; N], [f32; N]) {
        sin_cos_each(x, sin_cos_f32_reduced)
    }
}

#[inline(always)]
fn sin_cos_f32_reduced(x: f32) -> (f32, f32) {
    const FRAC_2_PI: f32 = core::f32::consts::FRAC_2_PI;
    // π/2 in three parts with trailing zeros, so that k·P1 and k·P2 are exact.
    const P1: f32 = 1.570_312_5;
    const P2: f32 = 4.837_513e-4;
    const P3: f32 = 7.549_79e-8;
    const ROUND: f32 = 12_582_912.0; // 1.5·2^23
    // Cephes sinf / cosf kernels, |r| ≤ π/4.
    const S1: f32 = -1.666_665_5e-1;
    const S2: f32 = 8.332_161e-3;
    const S3: f32 = -1.951_529_6e-4;
    const C1: f32 = 4.166_664_6e-2;
    const C2: f32 = -1.388_731_6e-3;
    const C3: f32 = 2.443_315_7e-5;

    let shifted = x * FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    let n = shifted.to_bits();
    let r = ((x - k * P1) - k * P2) - k * P3;
    let z = r * r;
    let sr = r + r * z * (S1 + z * (S2 + z * S3));
    let cr = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * C3));
    quadrant!(n, sr, cr, f32, u32, 1u32 << 31)
}

#[cfg(test)]
mod tests {
    use super::Real;

    fn ulps64(a: f64, b: f64) -> f64 {
        ((a - b) / f64::EPSILON).abs()
    }

    #[test]
    fn f64_matches_platform_within_two_ulp_of_unit_scale() {
        let mut worst: f64 = 0.0;
        let n = 200_001;
        for i in 0..n {
            let x = -50.0 + 100.0 * (i as f64) / (n as f64 - 1.0);
            let (s, c) = x.sin_cos_fast();
            worst = worst.max(ulps64(s, x.sin())).max(ulps64(c, x.cos()));
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
    }

    #[test]
    fn f64_quadrant_signs_at_multiples_of_half_pi() {
        for k in -8i32..=8 {
            let x = f64::from(k) * core::f64::consts::FRAC_PI_2;
            let (s, c) = x.sin_cos_fast();
            assert!((s - x.sin()).abs() < 1e-15, "sin at k={k}");
            assert!((c - x.cos()).abs() < 1e-15, "cos at k={k}");
        }
    }

    #[test]
    fn f32_matches_f64_reference() {
        let mut worst: f32 = 0.0;
        let n = 100_001;
        for i in 0..n {
            let x = -50.0f32 + 100.0 * (i as f32) / (n as f32 - 1.0);
            let (s, c) = x.sin_cos_fast();
            let xr = f64::from(x);
            worst = worst
                .max((f64::from(s) - xr.sin()).abs() as f32)
                .max((f64::from(c) - xr.cos()).abs() as f32);
        }
        assert!(worst <= 2.5 * f32::EPSILON, "worst abs error {worst}");
    }

    #[test]
    fn large_and_non_finite_arguments_fall_back() {
        let (s, c) = 1.0e7f64.sin_cos_fast();
        assert!((s - 1.0e7f64.sin()).abs() < 1e-15 && (c - 1.0e7f64.cos()).abs() < 1e-15);
        let (s, c) = f64::NAN.sin_cos_fast();
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = f32::INFINITY.sin_cos_fast();
        assert!(s.is_nan() && c.is_nan());
    }
}
