//! Lanes: `N` independent evaluations of forward dynamics in lockstep.
//!
//! A simulation pays the latency of forward dynamics, not its throughput: each RK4 stage
//! waits for the last. Evaluating `N` independent states together (the full and the
//! simplified plant of a study, or several manoeuvres) turns `N` dependent chains into one
//! chain of `N`-wide operations, which the compiler maps onto SIMD registers.
//!
//! - [`Lanes<T, N>`]: `N` scalars; `+ − × ÷` and negation lane by lane, [`Lanes::splat`],
//!   [`Lanes::select`].
//! - [`to_lanes`], [`from_lanes`]: `N` vectors to one vector of lanes and back.
//! - [`LegLanes`]: `N` legs, each with its model, and their forward dynamics.
//!
//! The formulas are the crate's own, written once for scalars and lanes alike; each lane's
//! result is bit for bit what the scalar call gives, for every input (Rust never fuses a
//! multiply and an add behind the code's back, and each sine and cosine depends on its own
//! angle only).

use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use nalgebra::Vector3;

use crate::configuration::{JointTrig, Kernel};
use crate::leg::{Coefficients, Leg, Model};
use crate::scalar::{Arithmetic, Real};

/// `N` scalars operated on together, lane by lane: lane `i` of `a + b` is `a.0[i] + b.0[i]`,
/// and likewise for `−`, `×`, `÷` and negation (IEEE 754, as the scalar operation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes<T, const N: usize>(pub [T; N]);

impl<T: Real, const N: usize> Lanes<T, N> {
    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(x: T) -> Self {
        Self([x; N])
    }

    /// Lane `i` of `a` where `mask[i]`, else of `b` (by bit masks, without a branch).
    #[inline(always)]
    pub fn select(mask: &[bool; N], a: Self, b: Self) -> Self {
        let mut out = b.0;
        for ((o, a), m) in out.iter_mut().zip(a.0).zip(mask) {
            *o = T::choose(*m, a, *o);
        }
        Self(out)
    }

    /// `f` applied to every lane.
    #[inline(always)]
    fn map(self, f: impl Fn(T) -> T) -> Self {
        Self(self.0.map(f))
    }
}

/// `N` vectors as one vector of lanes: lane `i` of component `j` is `v[i][j]`.
#[inline(always)]
pub fn to_lanes<T: Real, const N: usize>(v: &[Vector3<T>; N]) -> Vector3<Lanes<T, N>> {
    Vector3::new(
        Lanes(v.map(|v| v.x)),
        Lanes(v.map(|v| v.y)),
        Lanes(v.map(|v| v.z)),
    )
}

/// The `N` vectors held in a vector of lanes: vector `i` is lane `i` of each component
/// (the inverse of [`to_lanes`]).
#[inline(always)]
pub fn from_lanes<T: Real, const N: usize>(v: &Vector3<Lanes<T, N>>) -> [Vector3<T>; N] {
    let mut out = [Vector3::zeros(); N];
    for (i, o) in out.iter_mut().enumerate() {
        let lane = |x: &Lanes<T, N>| x.0.get(i).copied().unwrap_or_else(T::zero);
        *o = Vector3::new(lane(&v.x), lane(&v.y), lane(&v.z));
    }
    out
}

macro_rules! lane_op {
    ($op:ident, $method:ident, $assign:ident, $assign_method:ident) => {
        impl<T: Real, const N: usize> $op for Lanes<T, N> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, rhs: Self) -> Self {
                let mut out = self.0;
                for (o, r) in out.iter_mut().zip(rhs.0) {
                    *o = $op::$method(*o, r);
                }
                Self(out)
            }
        }

        impl<T: Real, const N: usize> $assign for Lanes<T, N> {
            #[inline(always)]
            fn $assign_method(&mut self, rhs: Self) {
                *self = $op::$method(*self, rhs);
            }
        }
    };
}

lane_op!(Add, add, AddAssign, add_assign);
lane_op!(Sub, sub, SubAssign, sub_assign);
lane_op!(Mul, mul, MulAssign, mul_assign);
lane_op!(Div, div, DivAssign, div_assign);

impl<T: Real, const N: usize> Neg for Lanes<T, N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|x| -x)
    }
}

impl<T: Real, const N: usize> Arithmetic for Lanes<T, N> {
    type Mask = [bool; N];

    #[inline(always)]
    fn constant(x: f64) -> Self {
        Self::splat(T::cast_f64(x))
    }

    #[inline(always)]
    fn sin_cos_of(self) -> (Self, Self) {
        let (s, c) = T::sin_cos_n(self.0);
        (Self(s), Self(c))
    }

    #[inline(always)]
    fn sin_cos_of_pair(a: Self, b: Self) -> ([Self; 2], [Self; 2]) {
        // One lane: both angles in one two-lane pass, as the scalar code does.
        if let ([x], [y]) = (a.0.as_slice(), b.0.as_slice()) {
            let ([sa, sb], [ca, cb]) = T::sin_cos2([*x, *y]);
            return (
                [Self::splat(sa), Self::splat(sb)],
                [Self::splat(ca), Self::splat(cb)],
            );
        }
        let (sa, ca) = a.sin_cos_of();
        let (sb, cb) = b.sin_cos_of();
        ([sa, sb], [ca, cb])
    }

    #[inline(always)]
    fn tanh_of(self) -> Self {
        self.map(|x| x.tanh())
    }

    #[inline(always)]
    fn choose(mask: [bool; N], a: Self, b: Self) -> Self {
        Self::select(&mask, a, b)
    }

    #[inline(always)]
    fn all_set(mask: [bool; N]) -> bool {
        mask.iter().fold(true, |all, m| all & m)
    }

    #[inline(always)]
    fn any_set(mask: [bool; N]) -> bool {
        mask.iter().fold(false, |any, m| any | m)
    }
}

/// `N` legs, each with the model its dynamics use, evaluated in lockstep (the same leg `N`
/// times with [`LegLanes::splat`]).
///
/// Lane `i` of every result equals, bit for bit, the scalar call on leg `i` with model `i`,
/// for every input: angles beyond the fast trigonometry's range, NaN and ±∞ included, and
/// lanes that mix full and simplified models, level and tilted gravity, legs with and
/// without Coulomb friction. A lane's result never depends on the other lanes'.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegLanes<T, const N: usize> {
    k: Coefficients<Lanes<T, N>, [bool; N]>,
    full: [bool; N],
    any_full: bool,
}

impl<T: Real, const N: usize> LegLanes<T, N> {
    /// Lane `i` is `legs[i]` with `models[i]` ([`Model::Full`] or [`Model::Simplified`]).
    pub fn new(legs: [&Leg<T>; N], models: [Model; N]) -> Self {
        let k = legs.map(|leg| &leg.k);
        let lanes = |f: &dyn Fn(&Coefficients<T>) -> T| Lanes(k.map(f));
        let vector = |f: &dyn Fn(&Coefficients<T>) -> Vector3<T>| {
            Vector3::new(lanes(&|c| f(c).x), lanes(&|c| f(c).y), lanes(&|c| f(c).z))
        };
        let full = models.map(|m| m == Model::Full);
        Self {
            k: Coefficients {
                d11_0: lanes(&|c| c.d11_0),
                alpha2: lanes(&|c| c.alpha2),
                alpha3: lanes(&|c| c.alpha3),
                d22_0: lanes(&|c| c.d22_0),
                d23_0: lanes(&|c| c.d23_0),
                d33: lanes(&|c| c.d33),
                h0: lanes(&|c| c.h0),
                moment_thigh: lanes(&|c| c.moment_thigh),
                moment_shank: lanes(&|c| c.moment_shank),
                potential_0: lanes(&|c| c.potential_0),
                level_gravity: k.map(|c| c.level_gravity),
                has_coulomb: k.map(|c| c.has_coulomb),
                inv_smoothing: lanes(&|c| c.inv_smoothing),
                m3: lanes(&|c| c.m3),
                a2: lanes(&|c| c.a2),
                r3: lanes(&|c| c.r3),
                gravity: vector(&|c| c.gravity),
                viscous: vector(&|c| c.viscous),
                coulomb: vector(&|c| c.coulomb),
            },
            full,
            any_full: full.iter().any(|f| *f),
        }
    }

    /// `leg` in every lane, lane `i` with `models[i]`.
    pub fn splat(leg: &Leg<T>, models: [Model; N]) -> Self {
        Self::new([leg; N], models)
    }

    /// Joint accelerations `q̈` (rad/s², 3 components of `N` lanes) of each lane's leg at
    /// `(q, q̇)` (rad, rad/s) under the actuator torques `tau` (N m), without foot force:
    /// `q̈ = D⁻¹ (u + τ_f − C q̇ − G)` for a full lane, `D⁻¹ (u + τ_f)` for a simplified one
    /// (`docs/model.md` §11). Lane `i` is, bit for bit,
    /// `legs[i].forward_dynamics(&q_i, &qd_i, &tau_i, None, models[i])`
    /// ([`Leg::forward_dynamics`]).
    ///
    /// Always inlined, so that a caller compiled for wider registers (AVX2 or AVX-512,
    /// chosen at run time) compiles the whole kernel for them.
    #[inline(always)]
    pub fn forward_dynamics(
        &self,
        q: &Vector3<Lanes<T, N>>,
        qd: &Vector3<Lanes<T, N>>,
        tau: &Vector3<Lanes<T, N>>,
    ) -> Vector3<Lanes<T, N>> {
        let trig = JointTrig::new(q);
        let kernel = Kernel {
            k: &self.k,
            trig: &trig,
        };
        let friction = self.k.friction_torque(qd);
        let passive = if self.any_full {
            let with_bias = friction - kernel.bias_torque(qd);
            let pick = |a: Lanes<T, N>, b: Lanes<T, N>| Lanes::select(&self.full, a, b);
            Vector3::new(
                pick(with_bias.x, friction.x),
                pick(with_bias.y, friction.y),
                pick(with_bias.z, friction.z),
            )
        } else {
            friction
        };
        kernel.mass_matrix().solved(&(tau + passive))
    }
}
