//! The arc tangent of inverse kinematics: the crate's own `atan2`, private to it.
//!
//! Inverse kinematics is three arc tangents and little else, and the platform's `atan2`
//! takes most of its time (on a microcontroller without a double-precision unit, libm's
//! `f32` functions are also kilobytes of code). The kernel here is fdlibm's `atan`: the
//! ratio `t = min(|x|, |y|) / max(|x|, |y|)` in [0, 1] is reduced to |x'| ≤ 7/16 about 0 or
//! 1/2 (`atan t = atan c + atan((t − c)/(1 + c t))`, with `atan c` in two parts) and
//! an odd minimax polynomial of degree 23 (`f64`) or 11 (`f32`, fdlibm's `atanf`) gives
//! `atan x'`; the quadrant then adds or subtracts π/2 and π, in two parts. Unlike fdlibm,
//! `x'` is formed from the two terms of the ratio, with one division instead of two: the
//! division's latency is most of the function's. The common case (finite, unequal terms,
//! the larger below the scaling threshold) is inline at each call behind one compound test;
//! the rest (zeros, equal, huge or infinite terms, NaN) goes to an out-of-line copy of the
//! whole function: a call, with its spilled registers, cost inverse kinematics more than
//! the arithmetic.
//!
//! # Contract
//!
//! For all floats `y`, `x` (zeros, subnormals and infinities included), `atan2(y, x)` is
//! the angle of the point `(x, y)` in (−π, π], with the signs of zero and the special values
//! of C's `atan2` (`atan2(±0, −0) = ±π`, `atan2(±∞, −∞) = ±3π/4`, …); NaN in, NaN out.
//! Its relative error is at most 2ε (`ε`: 2⁻⁵² for `f64`, 2⁻²³ for `f32`), or one smallest
//! subnormal where the angle underflows. Measured in the unit tests on grids over every
//! quadrant and binade: `f64` within 1.27ε of the platform's `atan2`, `f32` within 0.98ε
//! of the exact angle (the platform's `f64` function); the `f32` kernel on every float ratio
//! in [0, 1] (an ignored test) within 0.81ε.

// The kernels' coefficients are quoted as fdlibm prints them (π/2 and π/4 among them, as
// the heads of two-part constants).
#![allow(clippy::excessive_precision, clippy::approx_constant)]

use nalgebra::RealField;

/// The arc tangent of one float type. A `pub` trait in a private module: outside code can
/// neither name nor implement it.
pub trait FastAtan: RealField + Copy {
    /// π/2 in two parts, `PIO2_HI + PIO2_LO`.
    const PIO2_HI: Self;
    /// The tail of π/2.
    const PIO2_LO: Self;
    /// `atan(1/2)` (the reduction's centre) and `atan(1) = π/4` (the answer for equal
    /// terms, infinite ones included), in two parts: the heads.
    const ATAN_HI: [Self; 2];
    /// Their tails.
    const ATAN_LO: [Self; 2];
    /// A power of two: a ratio whose larger term exceeds it has both terms divided by it
    /// before the sums of the reduction.
    const LARGE: Self;

    /// `x − atan x` for |x| ≤ 7/16: `x · (odd + even)`, fdlibm's polynomial in `x²`.
    fn atan_tail(x: Self) -> Self;
}

/// `atan2(y, x)` (rad, in (−π, π]): see the module's contract.
#[inline(always)]
pub(crate) fn atan2<T: FastAtan>(y: T, x: T) -> T {
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay > ax;
    let (num, den) = if steep { (ax, ay) } else { (ay, ax) };
    // Finite, unequal terms, the larger at most LARGE, inline; the rest (zeros, equal or
    // huge terms, infinities, NaN, which fails both comparisons) out of line.
    if !(num < den && den <= T::LARGE) {
        return atan2_special(y, x);
    }
    quadrant(atan_of_unscaled(num, den), steep, x, y)
}

/// [`atan2`] for every pair, the special ones included.
#[cold]
#[inline(never)]
fn atan2_special<T: FastAtan>(y: T, x: T) -> T {
    // NaN is the one float unequal to itself: a NaN argument is the answer.
    #[allow(clippy::eq_op)]
    if y != y {
        return y;
    }
    #[allow(clippy::eq_op)]
    if x != x {
        return x;
    }
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay > ax;
    let (num, den) = if steep { (ax, ay) } else { (ay, ax) };
    quadrant(atan_of_ratio(num, den), steep, x, y)
}

/// The angle of `(x, y)` from `a = atan(min(|x|, |y|) / max(|x|, |y|))`, `steep` if
/// `|y| > |x|`: the quadrant, with π/2 and π in two parts (π's are twice π/2's, exactly).
#[inline(always)]
fn quadrant<T: FastAtan>(a: T, steep: bool, x: T, y: T) -> T {
    let two = T::one() + T::one();
    let angle = match (steep, x.is_sign_negative()) {
        (false, false) => a,
        (true, false) => T::PIO2_HI - (a - T::PIO2_LO),
        (true, true) => T::PIO2_HI + (a + T::PIO2_LO),
        (false, true) => two * T::PIO2_HI - (a - two * T::PIO2_LO),
    };
    if y.is_sign_negative() { -angle } else { angle }
}

/// `atan(num / den)` for `0 ≤ num ≤ den`, with one division: fdlibm's reduction of
/// `t = num/den` about 1/2, `(2t − 1)/(2 + t)`, is formed from `num` and `den` directly.
#[inline(always)]
pub(crate) fn atan_of_ratio<T: FastAtan>(num: T, den: T) -> T {
    if den == T::zero() {
        return T::zero();
    }
    if num == den {
        // Also both infinite, where ∞/∞ would be NaN.
        return T::ATAN_HI[1] + T::ATAN_LO[1];
    }
    // Large terms scaled down by a power of two, so that the products and sums below (up to
    // 16 den) do not overflow; where `num` then loses a subnormal's bits, the ratio is below the
    // smallest subnormal. Small terms need nothing: sums and differences of subnormals are
    // exact.
    let (num, den) = if den > T::LARGE {
        (num / T::LARGE, den / T::LARGE)
    } else {
        (num, den)
    };
    atan_of_unscaled(num, den)
}

/// [`atan_of_ratio`] for `0 ≤ num < den ≤ LARGE` (an infinite `den` gives 0, as it should).
#[inline(always)]
fn atan_of_unscaled<T: FastAtan>(num: T, den: T) -> T {
    let lit = |v: f64| T::from_subset(&v);
    let two = T::one() + T::one();
    // t < 7/16 (as 16 num < 7 den: exact for subnormal terms too, where 0.4375 den is not):
    // x = t about 0, and `0 − (tail − x)` is `x − tail` exactly. t in [7/16, 1]: about 1/2,
    // x = (2t − 1)/(2 + t) in [−1/9, 1/3] (fdlibm reduces t ≥ 11/16 about 1 instead, for a
    // little accuracy: 1.0 ε at worst on the tests' grid rather than 1.27 ε, well inside the
    // contract, for one more case). One expression for both, so that the compiler may select
    // rather than branch.
    let (n, d, hi, lo) = if lit(16.0) * num < lit(7.0) * den {
        (num, den, T::zero(), T::zero())
    } else {
        (
            two * num - den,
            two * den + num,
            T::ATAN_HI[0],
            T::ATAN_LO[0],
        )
    };
    let x = n / d;
    hi - ((T::atan_tail(x) - lo) - x)
}

impl FastAtan for f64 {
    const PIO2_HI: f64 = 1.57079632679489655800e+00;
    const PIO2_LO: f64 = 6.12323399573676603587e-17;
    const ATAN_HI: [f64; 2] = [4.63647609000806093515e-01, 7.85398163397448278999e-01];
    const ATAN_LO: [f64; 2] = [2.26987774529616870924e-17, 3.06161699786838301793e-17];
    const LARGE: f64 = 1.3407807929942597e154; // 2^512

    #[inline(always)]
    fn atan_tail(x: f64) -> f64 {
        const AT: [f64; 11] = [
            3.33333333333329318027e-01,
            -1.99999999998764832476e-01,
            1.42857142725034663711e-01,
            -1.11111104054623557880e-01,
            9.09088713343650656196e-02,
            -7.69187620504482999495e-02,
            6.66107313738753120669e-02,
            -5.83357013379057348645e-02,
            4.97687799461593236017e-02,
            -3.65315727442169155270e-02,
            1.62858201153657823623e-02,
        ];
        let z = x * x;
        let w = z * z;
        let odd = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
        let even = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
        x * (odd + even)
    }
}

impl FastAtan for f32 {
    const PIO2_HI: f32 = 1.5707962513e+00;
    const PIO2_LO: f32 = 7.5497894159e-08;
    const ATAN_HI: [f32; 2] = [4.6364760399e-01, 7.8539812565e-01];
    const ATAN_LO: [f32; 2] = [5.0121582440e-09, 3.7748947079e-08];
    const LARGE: f32 = 1.8446744e19; // 2^64

    #[inline(always)]
    fn atan_tail(x: f32) -> f32 {
        const AT: [f32; 5] = [
            3.3333328366e-01,
            -1.9999158382e-01,
            1.4253635705e-01,
            -1.0648017377e-01,
            6.1687607318e-02,
        ];
        let z = x * x;
        let w = z * z;
        let odd = z * (AT[0] + w * (AT[2] + w * AT[4]));
        let even = w * (AT[1] + w * AT[3]);
        x * (odd + even)
    }
}

#[cfg(test)]
mod tests {
    use std::vec;
    use std::vec::Vec;

    use super::{atan_of_ratio, atan2};

    /// ε and the smallest subnormal of each type.
    const F64: (f64, f64) = (f64::EPSILON, 5e-324);
    const F32: (f64, f64) = (f32::EPSILON as f64, 1.401298464324817e-45);

    /// `|got − want| / max(ε |want|, tiny)`: the relative error in units of ε, or where the
    /// result underflows in units of the type's smallest subnormal `tiny` (a NaN must be
    /// NaN and signs must agree, zeros included).
    fn relative_error(got: f64, want: f64, (epsilon, tiny): (f64, f64), at: (f64, f64)) -> f64 {
        if want.is_nan() {
            assert!(got.is_nan(), "atan2{at:?} = {got:e}, want NaN");
            return 0.0;
        }
        assert_eq!(
            got.is_sign_negative(),
            want.is_sign_negative(),
            "sign at {at:?}"
        );
        if got == want {
            return 0.0;
        }
        (got - want).abs() / (epsilon * want.abs()).max(tiny)
    }

    /// Floats from the smallest subnormal to the largest, a few per binade, the special
    /// values, and a dense run over [0, 20] (every branch of the kernel).
    fn values(smallest: f64, largest: f64) -> Vec<f64> {
        let mut values = vec![0.0, smallest, 1.0, largest, f64::INFINITY, f64::NAN];
        let mut v = smallest;
        while v < largest / 8.0 {
            values.extend([v, v * 1.37, v * 2.9]);
            v *= 8.0;
        }
        values.extend((0..=4_000).map(|k| f64::from(k) / 200.0));
        // Next to the largest float, where the reduction's sums would overflow unscaled, and
        // next to the scaling's threshold (2^512 for f64, 2^64 for f32).
        for top in [largest, 2f64.powi(512), 2f64.powi(64)]
            .into_iter()
            .filter(|t| *t <= largest)
        {
            values.extend([0.999, 0.9, 0.7, 0.6, 0.5, 0.45, 0.4].map(|f| f * top));
        }
        values
    }

    /// Each pair in every quadrant and both orders.
    fn quadrants(a: f64, b: f64) -> [(f64, f64); 8] {
        [
            (a, b),
            (b, a),
            (-a, b),
            (a, -b),
            (-a, -b),
            (-b, a),
            (b, -a),
            (-b, -a),
        ]
    }

    #[test]
    fn f64_is_within_two_epsilon_of_the_platform_everywhere() {
        let values = values(5e-324, f64::MAX);
        let mut worst = (0.0, (0.0, 0.0));
        for &a in &values {
            for &b in values.iter().step_by(7) {
                for (y, x) in quadrants(a, b) {
                    let e = relative_error(atan2(y, x), y.atan2(x), F64, (y, x));
                    if e > worst.0 {
                        worst = (e, (y, x));
                    }
                }
            }
        }
        assert!(worst.0 <= 2.0, "{worst:?}");
    }

    #[test]
    fn f32_is_within_two_epsilon_of_the_exact_angle_everywhere() {
        let values = values(f64::from(f32::from_bits(1)), f64::from(f32::MAX));
        let mut worst = (0.0, (0.0, 0.0));
        for &a in &values {
            for &b in values.iter().step_by(7) {
                for (y, x) in quadrants(a, b) {
                    let (y, x) = (y as f32, x as f32);
                    let want = f64::from(y).atan2(f64::from(x));
                    let at = (f64::from(y), f64::from(x));
                    let e = relative_error(f64::from(atan2(y, x)), want, F32, at);
                    if e > worst.0 {
                        worst = (e, at);
                    }
                }
            }
        }
        assert!(worst.0 <= 2.0, "{worst:?}");
    }

    /// Every `stride`-th float ratio in [0, 1] through the `f32` kernel, against the `f64`
    /// platform function: the worst relative error in units of ε.
    fn f32_kernel_worst(stride: usize) -> (f64, f32) {
        let mut worst = (0.0, 0.0);
        for bits in (0..=1.0f32.to_bits()).step_by(stride) {
            let t = f32::from_bits(bits);
            let want = f64::from(t).atan();
            let e = relative_error(
                f64::from(atan_of_ratio(t, 1.0)),
                want,
                F32,
                (f64::from(t), 1.0),
            );
            if e > worst.0 {
                worst = (e, t);
            }
        }
        worst
    }

    #[test]
    fn f32_kernel_on_a_stride_through_every_ratio() {
        let worst = f32_kernel_worst(4099);
        assert!(worst.0 <= 2.0, "{worst:?}");
    }

    #[test]
    #[ignore = "exhaustive: every f32 in [0, 1], about a minute in a release build"]
    fn f32_kernel_on_every_ratio() {
        let worst = f32_kernel_worst(1);
        assert!(worst.0 <= 2.0, "{worst:?}");
    }

    /// The mean signed error (ulps of the reference) of `atan_of_ratio(t, 1)` over a dense
    /// grid of `t` in [7/16, 1], the range reduced about 1/2, against `reference`.
    fn mean_signed_error<T: super::FastAtan + Into<f64>>(
        reference: impl Fn(f64) -> f64,
        cast: impl Fn(f64) -> T,
        ulp: impl Fn(f64) -> f64,
    ) -> f64 {
        let n = 200_000;
        let sum: f64 = (0..n)
            .map(|k| {
                let t = cast(0.4375 + 0.5625 * f64::from(k) / f64::from(n));
                let want = reference(t.into());
                (atan_of_ratio(t, cast(1.0)).into() - want) / ulp(want)
            })
            .sum();
        sum / f64::from(n)
    }

    #[test]
    fn the_reduction_about_one_half_is_unbiased() {
        // atan(1/2)'s tail ATAN_LO carries less than an ulp: each result moves by a fraction
        // of one, and a wrong tail shows as a bias of the mean, not in the worst case.
        let f64_bias = mean_signed_error(f64::atan, |t| t, |w| f64::EPSILON * w.abs());
        assert!(f64_bias.abs() < 0.05, "{f64_bias}");
        let f32_bias = mean_signed_error(
            f64::atan,
            |t| t as f32,
            |w| f64::from(f32::EPSILON) * w.abs(),
        );
        assert!(f32_bias.abs() < 0.05, "{f32_bias}");
    }

    #[test]
    fn every_octant_is_unbiased() {
        // The quadrant's π/2 and π carry their tails (PIO2_LO) below an ulp too: per octant
        // of the circle, the mean signed error against the platform's f64 atan2 is near zero
        // (at most 0.096 ε, where π/2 − a rounds; a tail with the wrong sign gives 0.25 to 1.1).
        let n = 40_000;
        for octant in 0..8 {
            let (mut sum64, mut sum32) = (0.0, 0.0);
            for k in 0..n {
                let theta = -core::f64::consts::PI
                    + core::f64::consts::FRAC_PI_4
                        * (f64::from(octant) + (f64::from(k) + 0.5) / f64::from(n));
                let (y, x) = theta.sin_cos();
                let want = y.atan2(x);
                sum64 += (atan2(y, x) - want) / (f64::EPSILON * want.abs());
                let (y32, x32) = (y as f32, x as f32);
                let want32 = f64::from(y32).atan2(f64::from(x32));
                sum32 += (f64::from(atan2(y32, x32)) - want32)
                    / (f64::from(f32::EPSILON) * want32.abs());
            }
            let (bias64, bias32) = (sum64 / f64::from(n), sum32 / f64::from(n));
            assert!(
                bias64.abs() < 0.15 && bias32.abs() < 0.15,
                "octant {octant}: {bias64} {bias32}"
            );
        }
    }

    #[test]
    fn the_special_values_of_c() {
        use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        for (y, x, want) in [
            (0.0, 0.0, 0.0),
            (0.0, -0.0, PI),
            (-0.0, -0.0, -PI),
            (-0.0, 1.0, -0.0),
            (1.0, 0.0, FRAC_PI_2),
            (-1.0, -0.0, -FRAC_PI_2),
            (f64::INFINITY, f64::INFINITY, FRAC_PI_4),
            (f64::INFINITY, -f64::INFINITY, 3.0 * FRAC_PI_4),
            (-f64::INFINITY, -f64::INFINITY, -3.0 * FRAC_PI_4),
            (1.0, -f64::INFINITY, PI),
            (-1.0, f64::INFINITY, -0.0),
            (0.0, -1.0, PI),
            (1.0, 1.0, FRAC_PI_4),
        ] {
            let got = atan2(y, x);
            assert!(
                got == want && got.is_sign_negative() == want.is_sign_negative(),
                "atan2({y}, {x}) = {got}, want {want}"
            );
            let got = atan2(y as f32, x as f32);
            assert!(
                got == want as f32 && got.is_sign_negative() == want.is_sign_negative(),
                "f32: atan2({y}, {x}) = {got}"
            );
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
        assert!(atan2(f32::NAN, 1.0).is_nan() && atan2(1.0f32, f32::NAN).is_nan());
    }
}
