//! The sines and cosines of the joint angles: the crate's own `sin_cos`, private to it.
//!
//! Every configuration needs the sines and cosines of its joint angles, and in a closed-form
//! leg model they are most of the cost: two calls of the platform's `sin_cos` take longer
//! than the whole mass matrix, Coriolis vector and solve together. The kernels here reduce
//! an angle by π/2 (Cody–Waite: two parts of π/2 for `f64`, three for `f32`) and evaluate
//! minimax polynomials on [−π/4, π/4] (the fdlibm kernels for `f64` by Estrin's scheme, the
//! Cephes kernels for `f32`), branch-free, so that the compiler vectorises them across the
//! angles of one call. Beyond the Cody–Waite range, an `f32` angle is reduced in integer
//! arithmetic against 224 bits of 2/π (Payne–Hanek) and goes through the same polynomials:
//! no `f32` angle reaches the platform's trigonometry, which on a microcontroller without
//! a double-precision unit computes in software `f64` (tens of times the kernel's cost and
//! about 8 KB of code).
//!
//! # Contract
//!
//! For every float `x` with `|x| ≤ LIMIT` (1e5 rad for `f64`; for `f32` every finite
//! float, the kernel's own reduction up to 8192 rad and the integer one beyond), with `ε`
//! the type's machine epsilon (2⁻⁵² for `f64`, 2⁻²³ for `f32`) and `sin x`, `cos x` the
//! exact values of the real functions at `x`:
//!
//! ```text
//! |sin_fast(x) − sin x| ≤ ε   and   |cos_fast(x) − cos x| ≤ ε      (absolute error)
//! ```
//!
//! The bound is absolute, not relative: next to a zero of sin or cos (x near a multiple of
//! π/2) the result is tiny and off by many of its own ulps, while its absolute error is far
//! below ε. Why it holds:
//!
//! - `f64`: `k·PIO2_HI` and `x − k·PIO2_HI` are exact for |k| < 2²⁰, so the reduced angle
//!   `r` carries only the rounding of its last step, at most `ulp(r)/2 ≤ 2⁻⁵⁴` (ε/4) for
//!   `|r| ≤ π/4`, and the truncated tail of π/2, `|k|·2⁻⁸⁷ < 2⁻⁷⁰`. The fdlibm polynomials
//!   approximate sin and cos on [−π/4, π/4] to 2⁻⁵⁸, and their evaluation rounds to within
//!   an ulp of the result, ε/2 below 1. In all, at most about 0.75 ε. Measured against a
//!   double-double reference (the unit tests of this module): 0.56 ε at worst over 8·10⁷
//!   angles spread over the range and next to (±64 floats) every multiple of π/2 up to
//!   the limit; at and next to the multiples, 0.23 ε.
//! - `f32`: checked exhaustively, every float in [−8192, 8192] against the platform's
//!   `f64` functions: 0.79 ε at worst (sin at 2100.9021, cos at 3.9085). Beyond, the integer
//!   reduction's `r` is off by under 2⁻²⁹ rad before its one rounding, so the same bound
//!   holds; checked exhaustively too, every finite float beyond 8192: 0.80 ε at worst (sin at
//!   5.968e16, cos at 5.617e14).
//!
//! The unit tests assert `≤ ε` (for `f64` the analysis' 0.75 ε) on dense grids, at and next
//! to the multiples of π/2, and for `f32` on a stride through every binade beyond 8192, in
//! every run; the exhaustive and the denser sweeps are `#[ignore]`d tests for a release
//! build.
//!
//! Beyond the limit of `f64`, the platform's `sin` and `cos` are used. A NaN or ±∞ gives
//! NaN, in `f32` without calling any function. The decision is made per angle: each angle's
//! result is a function of that angle alone, whichever other angles share its call, so a
//! lane of [`crate::LegLanes`] computes exactly the bits of the scalar call.

// The kernels' coefficients are quoted as their sources print them.
#![allow(clippy::excessive_precision)]

use nalgebra::RealField;

/// The `sin_cos` of one float type. A `pub` trait in a private module: outside code can
/// neither name nor implement it.
pub trait FastTrig: RealField + Copy {
    /// Largest |x| (rad) the kernel is used for.
    const LIMIT: Self;

    /// The reduced kernel alone: meaningful for |x| ≤ [`FastTrig::LIMIT`] only, but
    /// harmless (no trap, no panic) for any `x`.
    fn sin_cos_kernel(x: Self) -> (Self, Self);

    /// `(sin x, cos x)` for |x| > [`FastTrig::LIMIT`], NaN and ±∞ (NaN for those two):
    /// the platform's functions for `f64`, the integer reduction and the kernel's
    /// polynomials for `f32`.
    fn sin_cos_beyond(x: Self) -> (Self, Self);

    /// `(sin x, cos x)` of each of `N` angles (rad): the kernel for |x| ≤ the limit,
    /// [`FastTrig::sin_cos_beyond`] otherwise, decided per angle.
    ///
    /// The common path, every angle in range, is the kernel alone, which the compiler
    /// evaluates for all the angles together in SIMD lanes. Otherwise each angle goes
    /// through [`sin_cos_on_its_own`], out of line.
    #[inline(always)]
    fn sin_cos_n<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
        let limit = Self::LIMIT;
        let mut s = x;
        let mut c = x;
        if x.iter().all(|v| v.abs() <= limit) {
            for ((s, c), v) in s.iter_mut().zip(&mut c).zip(x) {
                (*s, *c) = Self::sin_cos_kernel(v);
            }
        } else {
            for ((s, c), v) in s.iter_mut().zip(&mut c).zip(x) {
                // Through locals: pointers into the arrays would keep them in memory on
                // the common path too.
                let (mut sv, mut cv) = (v, v);
                sin_cos_on_its_own(v, &mut sv, &mut cv);
                (*s, *c) = (sv, cv);
            }
        }
        (s, c)
    }

    /// `(sin x, cos x)` of two angles (rad) at once: one pass over two SIMD lanes.
    #[inline(always)]
    fn sin_cos2(x: [Self; 2]) -> ([Self; 2], [Self; 2]) {
        Self::sin_cos_n(x)
    }

    /// `(sin x, cos x)` of one angle (rad), in the two-lane form of [`FastTrig::sin_cos2`].
    #[inline(always)]
    fn sin_cos_fast(self) -> (Self, Self) {
        let (s, c) = Self::sin_cos2([self, self]);
        (s[0], c[0])
    }
}

/// `(*s, *c) = (sin x, cos x)`: the kernel's if |x| ≤ the limit, else
/// [`FastTrig::sin_cos_beyond`]'s. The same kernel as inline, so the same bits.
///
/// Cold and out of line, and shaped like the platform's `sincos` (results through
/// pointers): the common path of [`FastTrig::sin_cos_n`] then compiles as it does with
/// the platform's functions in this branch. A call that returned the arrays instead made
/// the compiler split the kernel's SIMD lanes in some callers (forward dynamics 3–4 ns
/// slower in f64), and so did the per-angle choice inline.
#[cold]
#[inline(never)]
fn sin_cos_on_its_own<F: FastTrig>(x: F, s: &mut F, c: &mut F) {
    (*s, *c) = if x.abs() <= F::LIMIT {
        F::sin_cos_kernel(x)
    } else {
        F::sin_cos_beyond(x)
    };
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

impl FastTrig for f64 {
    // Cody–Waite with a 33-bit leading part keeps k·PIO2_HI exact for |k| < 2^20.
    const LIMIT: f64 = 1.0e5;

    #[inline(always)]
    fn sin_cos_kernel(x: f64) -> (f64, f64) {
        sin_cos_f64_reduced(x)
    }

    fn sin_cos_beyond(x: f64) -> (f64, f64) {
        (
            nalgebra::ComplexField::sin(x),
            nalgebra::ComplexField::cos(x),
        )
    }
}

impl FastTrig for f32 {
    // The three-part reduction of Cephes `sinf` is exact below 8192.
    const LIMIT: f32 = 8192.0;

    #[inline(always)]
    fn sin_cos_kernel(x: f32) -> (f32, f32) {
        sin_cos_f32_reduced(x)
    }

    fn sin_cos_beyond(x: f32) -> (f32, f32) {
        if x.is_finite() {
            let (n, r) = reduce_f32_large(x);
            sin_cos_f32_of_reduced(n, r)
        } else {
            (f32::NAN, f32::NAN)
        }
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

#[inline(always)]
fn sin_cos_f32_reduced(x: f32) -> (f32, f32) {
    const FRAC_2_PI: f32 = core::f32::consts::FRAC_2_PI;
    // π/2 in three parts with trailing zeros, so that k·P1 and k·P2 are exact.
    const P1: f32 = 1.570_312_5;
    const P2: f32 = 4.837_513e-4;
    const P3: f32 = 7.549_79e-8;
    const ROUND: f32 = 12_582_912.0; // 1.5·2^23

    let shifted = x * FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    let n = shifted.to_bits();
    let r = ((x - k * P1) - k * P2) - k * P3;
    sin_cos_f32_of_reduced(n, r)
}

/// `(sin x, cos x)` of `x = n·π/2 + r`, |r| ≤ π/4 (the quadrant `n` taken mod 4).
#[inline(always)]
fn sin_cos_f32_of_reduced(n: u32, r: f32) -> (f32, f32) {
    // Cephes sinf / cosf kernels, |r| ≤ π/4.
    const S1: f32 = -1.666_665_5e-1;
    const S2: f32 = 8.332_161e-3;
    const S3: f32 = -1.951_529_6e-4;
    const C1: f32 = 4.166_664_6e-2;
    const C2: f32 = -1.388_731_6e-3;
    const C3: f32 = 2.443_315_7e-5;

    let z = r * r;
    let sr = r + r * z * (S1 + z * (S2 + z * S3));
    let cr = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * C3));
    quadrant!(n, sr, cr, f32, u32, 1u32 << 31)
}

/// The bits of 2/π, most significant first, behind one word of zeros: bit `i` of the
/// expansion `2/π = Σ bᵢ 2⁻ⁱ` (i ≥ 1) is bit `i + 31` of the table, counted from the top of
/// its first word. (The unit tests recompute them.)
const TWO_OVER_PI: [u32; 8] = [
    0x0000_0000,
    0xA2F9_836E,
    0x4E44_1529,
    0xFC27_57D1,
    0xF534_DDC0,
    0xDB62_9599,
    0x3C43_9041,
    0xFE51_63AB,
];

/// `(n, r)` with `x = n·π/2 + r` (n mod 4), |r| ≤ π/4, for a finite `|x| > 8192`, in
/// integer arithmetic (Payne–Hanek): no float is formed until `r`.
///
/// With `|x| = m·2^(e−23)` (m the 24-bit significand, 13 ≤ e ≤ 127), `|x|·2/π mod 4` needs
/// the bits of 2/π from `b_(e−24)` on: the earlier ones contribute multiples of 4. A
/// 64-bit window of them times `m`, modulo 2⁶⁴, gives the quadrant (2 bits) and the fraction
/// in Q62; the bits of 2/π beyond the window add under 2⁻³⁸ of a quadrant. The fraction,
/// rounded to Q32 and multiplied by π/2 in Q30, gives `r` in Q30 (an error below 2⁻²⁹ rad,
/// ε/64), which one conversion to `f32` rounds to within half an ulp: `r` is as accurate as
/// the kernel's own reduction below 8192.
#[inline(always)]
fn reduce_f32_large(x: f32) -> (u32, f32) {
    const PIO2_Q30: i64 = 0x6487_ED51; // ⌊π/2 · 2³⁰⌋
    let bits = x.to_bits();
    let e = ((bits >> 23) & 0xff) as usize; // biased: 140..=254 here
    let m = u64::from((bits & 0x007f_ffff) | 0x0080_0000);
    // Position of b_(e−24) in the table: (e_unbiased − 24) + 31 = e_biased − 120.
    let start = e.saturating_sub(120);
    let (word, shift) = ((start >> 5).min(4), start & 31);
    // `word + 2 ≤ 6`: every read is in the table (`get` keeps the code free of a panic path).
    let bits_at = |j: usize| u64::from(TWO_OVER_PI.get(word + j).copied().unwrap_or(0));
    let window = |i: usize| {
        let pair = (bits_at(i) << 32) | bits_at(i + 1);
        (pair >> (32 - shift)) as u32 as u64
    };
    let (w1, w0) = (window(0), window(1));
    // m·(w1:w0) mod 2⁶⁴: 2 bits of quadrant, 62 of fraction (the window's next word would
    // add under 2⁻³⁸ of a quadrant, far below the Q32 fraction kept).
    let q = ((m * w1) << 32).wrapping_add(m * w0);
    // Round to the nearest quadrant; the fraction is then in [−1/2, 1/2).
    let n = (q.wrapping_add(1 << 61) >> 62) as u32;
    // q's low 62 bits read as signed: the fraction from that quadrant, in Q62, to Q32.
    let fraction_q32 = (((q << 2) as i64) >> 32) as i32;
    let r_q62 = i64::from(fraction_q32) * PIO2_Q30;
    let r = ((r_q62 >> 32) as i32) as f32 * (1.0 / 1_073_741_824.0); // · 2⁻³⁰
    if x < 0.0 {
        (n.wrapping_neg(), -r)
    } else {
        (n, r)
    }
}

#[cfg(test)]
mod tests;
