//! The kernels' absolute-error contract, against a double-double reference.
//!
//! The reference reduces `x` by a 152-bit π/2 and sums the Taylor series of sin and cos in
//! double-double arithmetic (about 106 bits): its absolute error is below 1e-30 for every
//! angle tested, some twenty orders of magnitude under the errors measured. It needs no
//! fused multiply-add and no platform function, so it is the same on every target.

use super::FastTrig;

/// An unevaluated sum `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Clone, Copy, Debug)]
struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd {
        hi: s,
        lo: (a - (s - bb)) + (b - bb),
    }
}

fn fast_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

/// Dekker's split: `a = hi + lo` with both halves of at most 26 bits.
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a; // 2^27 + 1
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a b` exactly, as a double-double (Dekker), without a fused multiply-add.
fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    Dd {
        hi: p,
        lo: ((ah * bh - p) + ah * bl + al * bh) + al * bl,
    }
}

impl Dd {
    fn from(x: f64) -> Self {
        Self { hi: x, lo: 0.0 }
    }

    fn add(self, y: Self) -> Self {
        let s = two_sum(self.hi, y.hi);
        let t = two_sum(self.lo, y.lo);
        let u = fast_two_sum(s.hi, s.lo + t.hi);
        fast_two_sum(u.hi, u.lo + t.lo)
    }

    fn neg(self) -> Self {
        Self {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    fn mul(self, y: Self) -> Self {
        let p = two_prod(self.hi, y.hi);
        fast_two_sum(p.hi, p.lo + (self.hi * y.lo + self.lo * y.hi))
    }

    fn div_f64(self, b: f64) -> Self {
        let q1 = self.hi / b;
        let p = two_prod(q1, b);
        let r = ((self.hi - p.hi) - p.lo) + self.lo;
        fast_two_sum(q1, r / b)
    }
}

/// `(sin x, cos x)` in double-double, for |x| < 2^20.
fn reference(x: f64) -> (Dd, Dd) {
    // π/2 in three 33-bit parts and a tail (fdlibm's __ieee754_rem_pio2): k·part is exact.
    const PIO2: [u64; 4] = [
        0x3FF9_21FB_5440_0000,
        0x3DD0_B461_1A60_0000,
        0x3BA3_198A_2E00_0000,
        0x397B_839A_2520_49C1,
    ];
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let k = (x * core::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let mut r = Dd::from(x);
    for part in PIO2 {
        r = r.add(two_prod(k, f64::from_bits(part)).neg());
    }
    let r2 = r.mul(r);
    let (mut sin, mut sin_term) = (r, r);
    let (mut cos, mut cos_term) = (Dd::from(1.0), Dd::from(1.0));
    for n in 1..=15 {
        let n = f64::from(n);
        sin_term = sin_term.mul(r2).div_f64(-(2.0 * n) * (2.0 * n + 1.0));
        cos_term = cos_term.mul(r2).div_f64(-(2.0 * n - 1.0) * (2.0 * n));
        sin = sin.add(sin_term);
        cos = cos.add(cos_term);
    }
    match (k as i64).rem_euclid(4) {
        0 => (sin, cos),
        1 => (cos, sin.neg()),
        2 => (sin.neg(), cos.neg()),
        _ => (cos.neg(), sin),
    }
}

/// `|y − exact|` (as f64) for a result `y` and the reference `exact`.
fn error(y: f64, exact: Dd) -> f64 {
    ((y - exact.hi) - exact.lo).abs()
}

/// A float type's kernel, seen in `f64`.
trait Tested: FastTrig {
    const EPSILON: f64;
    fn widen(self) -> f64;
    fn narrow(x: f64) -> Self;
    fn next_up(self, ulps: i32) -> Self;
}

impl Tested for f64 {
    const EPSILON: f64 = f64::EPSILON;
    fn widen(self) -> f64 {
        self
    }
    fn narrow(x: f64) -> Self {
        x
    }
    fn next_up(self, ulps: i32) -> Self {
        // Positive finite arguments only.
        f64::from_bits(self.to_bits().wrapping_add_signed(i64::from(ulps)))
    }
}

impl Tested for f32 {
    const EPSILON: f64 = f32::EPSILON as f64;
    fn widen(self) -> f64 {
        f64::from(self)
    }
    fn narrow(x: f64) -> Self {
        x as f32
    }
    fn next_up(self, ulps: i32) -> Self {
        f32::from_bits(self.to_bits().wrapping_add_signed(ulps))
    }
}

/// Worst absolute errors `(sin, cos)` in units of ε, and where, over `points`.
#[derive(Debug, Default)]
struct Worst {
    sin: f64,
    sin_at: f64,
    cos: f64,
    cos_at: f64,
}

impl Worst {
    fn of<F: Tested>(&mut self, x: F) {
        let (s, c) = F::sin_cos_kernel(x);
        let (rs, rc) = reference(x.widen());
        let (es, ec) = (
            error(s.widen(), rs) / F::EPSILON,
            error(c.widen(), rc) / F::EPSILON,
        );
        if !(es <= self.sin) {
            (self.sin, self.sin_at) = (es, x.widen());
        }
        if !(ec <= self.cos) {
            (self.cos, self.cos_at) = (ec, x.widen());
        }
    }

    fn both_signs<F: Tested>(&mut self, x: F) {
        self.of(x);
        self.of(-x);
    }

    fn assert_within(&self, bound: f64, what: &str) {
        // Shown with `--nocapture`: the figures the module documentation quotes.
        std::eprintln!("{what}: {self:?}");
        assert!(
            self.sin <= bound && self.cos <= bound,
            "{what}: worst |error| sin {} ε at {}, cos {} ε at {}",
            self.sin,
            self.sin_at,
            self.cos,
            self.cos_at
        );
    }
}

/// The contract of the module documentation: absolute error at most ε.
const BOUND: f64 = 1.0;

/// The error analysis' figure for `f64` in the module documentation (about 0.75 ε; 0.56 ε
/// measured): a lost compensation or a coarser reduction that still stays under ε shows
/// here (`1 − z/2` computed as `1 + z/2` and compensated back gives 0.79 ε).
const F64_BOUND: f64 = 0.75;

/// A dense grid over [−LIMIT, LIMIT], a finer one over [−2π, 2π], and pseudo-random angles
/// spread over every binade from 2⁻³⁰ rad to the limit.
fn grids<F: Tested>(coarse: u32, fine: u32, random: u32) -> Worst {
    let limit = F::LIMIT.widen();
    let mut worst = Worst::default();
    for i in 0..=coarse {
        worst.of(F::narrow(
            -limit + 2.0 * limit * f64::from(i) / f64::from(coarse),
        ));
    }
    let two_pi = 2.0 * core::f64::consts::PI;
    for i in 0..=fine {
        worst.of(F::narrow(
            -two_pi + 2.0 * two_pi * f64::from(i) / f64::from(fine),
        ));
    }
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let log2_limit = limit.log2();
    for _ in 0..random {
        // xorshift64*: a uniform exponent in [−30, log2 LIMIT] and a uniform mantissa.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        let bits = state.wrapping_mul(0x2545_F491_4F6C_DD1D);
        let unit = (bits >> 11) as f64 / (1u64 << 53) as f64;
        let exponent = -30.0 + (log2_limit + 30.0) * unit;
        let magnitude = exponent.exp2().min(limit);
        worst.both_signs(F::narrow(magnitude));
    }
    worst
}

/// At and next to (±`ulps` floats) every multiple of π/2, and so of π, from 0 to the limit,
/// both signs; and at the limit itself.
fn multiples_of_half_pi<F: Tested>(ulps: i32) -> Worst {
    let limit = F::LIMIT.widen();
    let mut worst = Worst::default();
    let count = (limit / core::f64::consts::FRAC_PI_2) as u32;
    for k in 1..=count {
        // The float nearest k·π/2, from the double-double k·π/2.
        let exact = Dd::from(f64::from(k)).mul(Dd {
            hi: core::f64::consts::FRAC_PI_2,
            lo: 6.123_233_995_736_766e-17,
        });
        let nearest = F::narrow(exact.hi + exact.lo);
        for step in -ulps..=ulps {
            let x = nearest.next_up(step);
            if x.widen() <= limit {
                worst.both_signs(x);
            }
        }
    }
    for step in -ulps..=0 {
        worst.both_signs(F::LIMIT.next_up(step));
    }
    worst.both_signs(F::narrow(0.0));
    worst
}

#[test]
fn reference_agrees_with_the_platform() {
    // A check of the reference itself: the platform's functions are within an ulp or two.
    for i in -2000..=2000 {
        let x = f64::from(i) * 0.0437;
        let (s, c) = reference(x);
        let ulp = f64::EPSILON;
        assert!(
            error(nalgebra::ComplexField::sin(x), s) <= 2.0 * ulp,
            "sin {x}"
        );
        assert!(
            error(nalgebra::ComplexField::cos(x), c) <= 2.0 * ulp,
            "cos {x}"
        );
    }
}

#[test]
fn f64_absolute_error_on_grids() {
    let worst = grids::<f64>(400_000, 200_000, 200_000);
    worst.assert_within(F64_BOUND, "f64 grids");
}

#[test]
fn f64_absolute_error_at_and_next_to_multiples_of_half_pi() {
    let worst = multiples_of_half_pi::<f64>(3);
    worst.assert_within(F64_BOUND, "f64 multiples of π/2");
}

#[test]
fn f32_absolute_error_on_grids() {
    let worst = grids::<f32>(400_000, 200_000, 200_000);
    worst.assert_within(BOUND, "f32 grids");
}

#[test]
fn f32_absolute_error_at_and_next_to_multiples_of_half_pi() {
    let worst = multiples_of_half_pi::<f32>(8);
    worst.assert_within(BOUND, "f32 multiples of π/2");
}

#[test]
fn each_angle_decides_for_itself() {
    let inside = 0.5f64;
    let kernel = f64::sin_cos_kernel(inside);
    for far in [1.0e7, -3.0e9, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = f64::sin_cos2([inside, far]);
        assert_eq!(
            (s[0].to_bits(), c[0].to_bits()),
            (kernel.0.to_bits(), kernel.1.to_bits())
        );
        let platform = (
            nalgebra::ComplexField::sin(far),
            nalgebra::ComplexField::cos(far),
        );
        assert_eq!(s[1].to_bits(), platform.0.to_bits(), "sin {far}");
        assert_eq!(c[1].to_bits(), platform.1.to_bits(), "cos {far}");
    }
    let (s, c) = f32::sin_cos_n([9000.0f32, 1.0, f32::NAN]);
    assert_eq!(
        (s[0].to_bits(), c[0].to_bits()),
        (
            f32::sin_cos_beyond(9000.0).0.to_bits(),
            f32::sin_cos_beyond(9000.0).1.to_bits()
        )
    );
    assert_eq!((s[1].to_bits(), c[1].to_bits()), {
        let (s, c) = f32::sin_cos_kernel(1.0);
        (s.to_bits(), c.to_bits())
    });
    assert!(s[2].is_nan() && c[2].is_nan());
    for far in [f32::INFINITY, f32::NEG_INFINITY, -f32::NAN] {
        let (s, c) = f32::sin_cos_n([far, 1.0]);
        assert!(s[0].is_nan() && c[0].is_nan(), "{far}");
    }
}

/// Worst absolute errors, in ε, of the `f32` functions (kernel and reduction beyond the
/// limit, as [`FastTrig::sin_cos_n`] chooses) at `x` and `−x`, against the platform's `f64`
/// `sin` and `cos`, which reduce every `f64` exactly (Payne–Hanek) and round within an `f64`
/// ulp: 2⁻²⁹ of an `f32` ε.
fn f32_against_f64(worst: &mut Worst, x: f32) {
    for x in [x, -x] {
        let (s, c) = f32::sin_cos_n([x]);
        let wide = f64::from(x);
        let es =
            (f64::from(s[0]) - nalgebra::ComplexField::sin(wide)).abs() / f64::from(f32::EPSILON);
        let ec =
            (f64::from(c[0]) - nalgebra::ComplexField::cos(wide)).abs() / f64::from(f32::EPSILON);
        if !(es <= worst.sin) {
            (worst.sin, worst.sin_at) = (es, wide);
        }
        if !(ec <= worst.cos) {
            (worst.cos, worst.cos_at) = (ec, wide);
        }
    }
}

/// Beyond 8192 rad, every finite `f32` is reduced by the crate's own integer reduction:
/// the same ε contract, from the limit to `f32::MAX`, over every binade (a stride through
/// the bit patterns) and at the floats next to the limit and to the largest.
#[test]
fn f32_absolute_error_beyond_the_limit() {
    let mut worst = Worst::default();
    let (first, last) = (f32::LIMIT.to_bits() + 1, f32::MAX.to_bits());
    for bits in (first..=last).step_by(1999) {
        f32_against_f64(&mut worst, f32::from_bits(bits));
    }
    for bits in (first..first + 4096).chain(last - 4096..=last) {
        f32_against_f64(&mut worst, f32::from_bits(bits));
    }
    worst.assert_within(BOUND, "f32 beyond the limit");
}

/// The floats nearest the multiples of π/2 in each binade beyond the limit are where the
/// reduction cancels most: sin or cos there is tiny, and must be tiny to within ε.
#[test]
fn f32_beyond_the_limit_next_to_multiples_of_half_pi() {
    let mut worst = Worst::default();
    let mut x = 8192.0f64;
    while x < f64::from(f32::MAX) / 2.0 {
        // A few hundred multiples of π/2 from the start of each binade.
        let k0 = (x / core::f64::consts::FRAC_PI_2).ceil();
        for j in 0..256 {
            let multiple = (k0 + f64::from(j)) * core::f64::consts::FRAC_PI_2;
            let nearest = multiple as f32;
            for step in -2..=2 {
                let y = Tested::next_up(nearest, step);
                if y.is_finite() && y > f32::LIMIT {
                    f32_against_f64(&mut worst, y);
                }
            }
        }
        x *= 2.0;
    }
    worst.assert_within(BOUND, "f32 beyond the limit, next to multiples of π/2");
}

/// The table of 2/π bits the reduction reads, recomputed: π by Machin's formula in
/// 320-bit fixed point, then `table · π = 2` to within the table's truncation.
#[test]
#[allow(clippy::indexing_slicing)] // limb arithmetic; a test may panic
fn two_over_pi_table_is_two_over_pi() {
    // Little-endian 32-bit limbs of a fixed-point number with `FRAC` fraction limbs.
    const FRAC: usize = 10;
    fn div_small(a: &[u32], d: u64) -> std::vec::Vec<u32> {
        let mut out = std::vec![0u32; a.len()];
        let mut rem = 0u64;
        for i in (0..a.len()).rev() {
            let cur = (rem << 32) | u64::from(a[i]);
            out[i] = (cur / d) as u32;
            rem = cur % d;
        }
        out
    }
    fn add(a: &mut [u32], b: &[u32], subtract: bool) {
        let mut carry = 0i64;
        for i in 0..a.len() {
            let v = i64::from(a[i])
                + carry
                + if subtract {
                    -i64::from(b[i])
                } else {
                    i64::from(b[i])
                };
            a[i] = v.rem_euclid(1 << 32) as u32;
            carry = v.div_euclid(1 << 32);
        }
    }
    fn arctan_inverse(x: u64) -> std::vec::Vec<u32> {
        // atan(1/x) = Σ (−1)^k / ((2k+1) x^(2k+1)).
        let mut one = std::vec![0u32; FRAC + 1];
        one[FRAC] = 1;
        let mut power = div_small(&one, x);
        let mut sum = std::vec![0u32; FRAC + 1];
        let mut k = 0u64;
        while power.iter().any(|&w| w != 0) {
            add(&mut sum, &div_small(&power, 2 * k + 1), k % 2 == 1);
            power = div_small(&power, x * x);
            k += 1;
        }
        sum
    }
    let mut pi = std::vec![0u32; FRAC + 1];
    for (x, weight, subtract) in [(5u64, 16u64, false), (239, 4, true)] {
        let term = arctan_inverse(x);
        let mut scaled = std::vec![0u32; FRAC + 1];
        for _ in 0..weight {
            add(&mut scaled, &term, false);
        }
        add(&mut pi, &scaled, subtract);
    }
    // table = Σ TWO_OVER_PI[j] 2^(−32 j): seven words of fraction after the zero word.
    let table = &super::TWO_OVER_PI;
    assert_eq!(table[0], 0);
    let mut product = std::vec![0u64; FRAC + 1 + table.len()];
    for (j, &t) in table.iter().enumerate().skip(1) {
        for (i, &p) in pi.iter().enumerate() {
            // Weight of limb i of π is 2^(32(i − FRAC)); of table word j, 2^(−32 j).
            let at = i + table.len() - j;
            let wide = u64::from(t) * u64::from(p);
            let mut k = at;
            let mut carry = wide;
            while carry != 0 {
                let v = u128::from(product[k]) + u128::from(carry & 0xffff_ffff);
                product[k] = (v & 0xffff_ffff) as u64;
                carry = (carry >> 32) + (v >> 32) as u64;
                k += 1;
            }
        }
    }
    // Limb `at` weighs 2^(32(at − table.len() − FRAC)): the units are at FRAC + table.len().
    let unit = FRAC + table.len();
    // 2 − 2^(−32·6): the table truncates 2/π after 224 bits, so table·π is just below 2.
    assert_eq!(product[unit], 1, "integer part of table·π");
    for limb in (unit - 6..unit).rev() {
        assert_eq!(
            product[limb], 0xffff_ffff,
            "fraction limb {limb} of table·π"
        );
    }
    // The last: 2 − table·π = π (2/π − table) is below π·2⁻²²⁴, under 4 of its units.
    assert!(product[unit - 7] >= 0xffff_fffc, "last limb of table·π");
}

/// Every `f32` in [−8192, 8192] (2.3·10⁹ of them), against the platform's `f64` `sin` and
/// `cos` (within an `f64` ulp, 2⁻³⁰ of an `f32` ε): the `f32` contract without sampling.
/// A minute or two in a release build:
/// `cargo test -p leg-dynamics --lib --release -- --ignored f32_exhaustive --nocapture`.
#[test]
#[ignore = "exhaustive: run in a release build"]
fn f32_exhaustive() {
    let mut worst = Worst::default();
    let last = f32::LIMIT.to_bits();
    for bits in 0..=last {
        for x in [f32::from_bits(bits), -f32::from_bits(bits)] {
            let (s, c) = f32::sin_cos_kernel(x);
            let wide = f64::from(x);
            let (rs, rc) = (
                nalgebra::ComplexField::sin(wide),
                nalgebra::ComplexField::cos(wide),
            );
            let es = (f64::from(s) - rs).abs() / f64::from(f32::EPSILON);
            let ec = (f64::from(c) - rc).abs() / f64::from(f32::EPSILON);
            if !(es <= worst.sin) {
                (worst.sin, worst.sin_at) = (es, wide);
            }
            if !(ec <= worst.cos) {
                (worst.cos, worst.cos_at) = (ec, wide);
            }
        }
    }
    worst.assert_within(BOUND, "f32 exhaustive");
}

/// Every finite `f32` beyond 8192 rad (1.9·10⁹ of them, both signs), against the
/// platform's `f64` functions: the reduction's contract without sampling. A few minutes in a
/// release build:
/// `cargo test -p leg-dynamics --lib --release -- --ignored f32_exhaustive_beyond --nocapture`.
#[test]
#[ignore = "exhaustive: run in a release build"]
fn f32_exhaustive_beyond_the_limit() {
    let mut worst = Worst::default();
    for bits in f32::LIMIT.to_bits() + 1..=f32::MAX.to_bits() {
        f32_against_f64(&mut worst, f32::from_bits(bits));
    }
    worst.assert_within(BOUND, "f32 exhaustive beyond the limit");
}

/// The f64 grids a hundred times denser, and next to the multiples of π/2 up to 64 floats
/// either side: a few minutes in a release build,
/// `cargo test -p leg-dynamics --lib --release -- --ignored f64_dense --nocapture`.
#[test]
#[ignore = "long: run in a release build"]
fn f64_dense() {
    grids::<f64>(40_000_000, 20_000_000, 20_000_000).assert_within(F64_BOUND, "f64 dense grids");
    multiples_of_half_pi::<f64>(64).assert_within(F64_BOUND, "f64 multiples of π/2, ±64 floats");
}
