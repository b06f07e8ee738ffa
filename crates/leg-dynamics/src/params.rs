//! Leg parameters (`docs/model.md` §3 geometry, §4 parameters, §13 the paper's leg) and their
//! validation.

use nalgebra::Vector3;

use crate::error::LegError;
use crate::scalar::{Real, first_non_finite, lit};

/// Physical parameters of one 3-joint leg, in SI units, as plain data.
///
/// Geometry (hip frame H, z toward the ground): joint 1 is a yaw joint about z_H at the
/// origin; link 1 of length `d1` runs along z_H; joints 2 and 3 pitch about
/// `a = (sin q1, −cos q1, 0)`; link 2 (`a2`) ends at the knee, link 3 (`a3`) at the foot.
/// Each inertia is `(Ixx, Iyy, Izz)` about the link's centre of mass in its link frame
/// (x along the link, y along `a`, z = x × y; link 1's x is `(cos q1, sin q1, 0)`).
///
/// Build a [`crate::Leg`] from it with [`crate::Leg::new`], which validates every field.
///
/// With the `serde` feature it is the one schema of a leg for every format and front end
/// (scenario files, reports, Python): the field names below, vectors as 3-element arrays, a
/// missing field taking the paper's value ([`LegParams::paper_default`]) and an unknown one
/// an error. A `torque_limit` component may be `null` (JSON's spelling of `+inf`, "no
/// limit"). Deserializing does not validate: [`crate::Leg::new`] does.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Real + serde::Serialize",
            deserialize = "T: Real + serde::Deserialize<'de>"
        )
    )
)]
pub struct LegParams<T> {
    /// Length of link 1 along z_H, hip yaw to hip pitch (m).
    pub d1: T,
    /// Length of link 2, the thigh (m).
    pub a2: T,
    /// Length of link 3, the shank (m).
    pub a3: T,
    /// Distance of link 2's centre of mass from joint 2 along the link (m), in `[0, a2]`.
    pub r2: T,
    /// Distance of link 3's centre of mass from joint 3 along the link (m), in `[0, a3]`.
    pub r3: T,
    /// Mass of link 1 (kg); its centre of mass is at `(0, 0, d1/2)`.
    pub m1: T,
    /// Mass of link 2 (kg).
    pub m2: T,
    /// Mass of link 3 (kg).
    pub m3: T,
    /// Principal moments `(Ixx, Iyy, Izz)` of link 1 about its centre of mass (kg m²).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "three::vector"))]
    pub inertia1: Vector3<T>,
    /// Principal moments of link 2 about its centre of mass (kg m²).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "three::vector"))]
    pub inertia2: Vector3<T>,
    /// Principal moments of link 3 about its centre of mass (kg m²).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "three::vector"))]
    pub inertia3: Vector3<T>,
    /// Gravitational acceleration in H (m/s²); `(0, 0, 9.81)` for a level body.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "three::vector"))]
    pub gravity: Vector3<T>,
    /// Reflected rotor inertia `N² J_m` per joint (kg m²), added to D's diagonal.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "three::vector"))]
    pub armature: Vector3<T>,
    /// Viscous friction coefficient `b` per joint (N m s/rad).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "three::vector"))]
    pub viscous: Vector3<T>,
    /// Coulomb friction torque `f_c` per joint (N m).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "three::vector"))]
    pub coulomb: Vector3<T>,
    /// Speed `ω_s` (rad/s) of the smooth Coulomb model `f_c tanh(q̇/ω_s)`.
    pub friction_smoothing: T,
    /// Actuator torque limit `τ_max` per joint (N m); `+inf` for none.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "unlimited_as_null::deserialize")
    )]
    pub torque_limit: Vector3<T>,
    /// Lower joint limit per joint (rad).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "three::vector"))]
    pub joint_lower: Vector3<T>,
    /// Upper joint limit per joint (rad).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "three::vector"))]
    pub joint_upper: Vector3<T>,
}

/// Principal moments `(Ixx, Iyy, Izz)` of a bar of mass `m`, length `l` along x and square
/// cross-section `t × t`, about its centre (kg m²).
#[must_use]
pub fn bar_inertia<T: Real>(m: T, l: T, t: T) -> Vector3<T> {
    let twelfth = lit::<T>(1.0 / 12.0);
    let side = m * (l * l + t * t) * twelfth;
    Vector3::new(m * t * t * lit(1.0 / 6.0), side, side)
}

impl<T: Real> LegParams<T> {
    /// The paper's leg (`docs/model.md` §13, from Table 1): a 2.0 kg leg with a 0.12 m thigh and an
    /// 0.08 m shank of 0.02 m square section, `d1 = 0.03` m, level gravity 9.81 m/s²,
    /// no armature, no friction, no torque limit and joint limits of ±π.
    pub fn paper_default() -> Self {
        let t = lit::<T>(0.02);
        let (a2, a3) = (lit::<T>(0.12), lit::<T>(0.08));
        let (m2, m3) = (lit::<T>(0.9), lit::<T>(0.5));
        let zero = Vector3::zeros();
        let pi = lit::<T>(core::f64::consts::PI);
        Self {
            d1: lit(0.03),
            a2,
            a3,
            r2: lit(0.06),
            r3: lit(0.04),
            m1: lit(0.6),
            m2,
            m3,
            inertia1: Vector3::repeat(lit(1.6e-4)),
            inertia2: bar_inertia(m2, a2, t),
            inertia3: bar_inertia(m3, a3, t),
            gravity: Vector3::new(T::zero(), T::zero(), lit(9.81)),
            armature: zero,
            viscous: zero,
            coulomb: zero,
            friction_smoothing: lit(0.01),
            torque_limit: Vector3::repeat(lit(f64::INFINITY)),
            joint_lower: Vector3::repeat(-pi),
            joint_upper: Vector3::repeat(pi),
        }
    }

    /// This leg with its thigh (link 2) a uniform bar of length `length` (m), mass `mass`
    /// (kg) and square section `thickness × thickness` (m): `a2`, `m2`, and the values that
    /// follow from them, `r2 = a2 / 2` and `inertia2 = bar_inertia(m2, a2, thickness)`.
    /// Every other field is kept; nothing is validated ([`crate::Leg::new`] does).
    #[must_use]
    pub fn with_thigh_bar(self, length: T, mass: T, thickness: T) -> Self {
        Self {
            a2: length,
            m2: mass,
            r2: length * lit(0.5),
            inertia2: bar_inertia(mass, length, thickness),
            ..self
        }
    }

    /// This leg with its shank (link 3) a uniform bar of length `length` (m), mass `mass`
    /// (kg) and square section `thickness × thickness` (m): `a3`, `m3`, and the values that
    /// follow from them, `r3 = a3 / 2` and `inertia3 = bar_inertia(m3, a3, thickness)`.
    /// Every other field is kept; nothing is validated ([`crate::Leg::new`] does).
    #[must_use]
    pub fn with_shank_bar(self, length: T, mass: T, thickness: T) -> Self {
        Self {
            a3: length,
            m3: mass,
            r3: length * lit(0.5),
            inertia3: bar_inertia(mass, length, thickness),
            ..self
        }
    }

    /// Checks every field; the first violation found is returned.
    ///
    /// # Errors
    /// The [`LegError`] variant naming the offending field and value.
    pub fn validate(&self) -> Result<(), LegError> {
        // Every test in T: an f32 leg validates without software f64 arithmetic on a
        // microcontroller; values are widened only into the error.
        let zero = T::zero();
        let f = |x: T| x.as_f64();
        for (name, v) in [("d1", self.d1), ("a2", self.a2), ("a3", self.a3)] {
            if !(v > zero && v.is_finite()) {
                return Err(LegError::NonPositiveLength { name, value: f(v) });
            }
        }
        for (name, v) in [("m1", self.m1), ("m2", self.m2), ("m3", self.m3)] {
            if !(v > zero && v.is_finite()) {
                return Err(LegError::NonPositiveMass { name, value: f(v) });
            }
        }
        for (name, r, l) in [("r2", self.r2, self.a2), ("r3", self.r3, self.a3)] {
            if !(r >= zero && r <= l) {
                return Err(LegError::ComBeyondLink {
                    name,
                    value: f(r),
                    link_length: f(l),
                });
            }
        }
        for (name, inertia) in [
            ("inertia1", self.inertia1),
            ("inertia2", self.inertia2),
            ("inertia3", self.inertia3),
        ] {
            check_inertia(name, &inertia)?;
        }
        if let Some((axis, value)) = first_non_finite(&self.gravity) {
            return Err(LegError::NonFiniteGravity { axis, value });
        }
        for (name, coeffs) in [
            ("armature", self.armature),
            ("viscous", self.viscous),
            ("coulomb", self.coulomb),
        ] {
            for (joint, &value) in coeffs.iter().enumerate() {
                if !(value >= zero && value.is_finite()) {
                    return Err(LegError::NegativeCoefficient {
                        name,
                        joint,
                        value: f(value),
                    });
                }
            }
        }
        let ws = self.friction_smoothing;
        // The friction law multiplies by 1/ω_s, which must be positive and finite: that
        // refuses a NaN, a zero, a negative, an infinite and a subnormal ω_s alike.
        let inv = T::one() / ws;
        if !(inv > zero && inv.is_finite()) {
            return Err(LegError::NonPositiveSmoothing { value: f(ws) });
        }
        check_limits(&self.torque_limit, &self.joint_lower, &self.joint_upper)?;
        Ok(())
    }
}

/// `null` for `+inf` in a torque limit: JSON has no infinity and writes it as `null`.
#[cfg(feature = "serde")]
mod unlimited_as_null {
    use nalgebra::Vector3;
    use serde::{Deserialize, Deserializer};

    use crate::scalar::{Real, lit};

    pub(super) fn deserialize<'de, D, T>(deserializer: D) -> Result<Vector3<T>, D::Error>
    where
        D: Deserializer<'de>,
        T: Real + Deserialize<'de>,
    {
        let limits: [Option<T>; 3] = super::three::array(deserializer)?;
        Ok(Vector3::from(
            limits.map(|x| x.unwrap_or_else(|| lit(f64::INFINITY))),
        ))
    }
}

/// Exactly three elements: serde's fixed-size arrays stop reading after the third and
/// leave any further element unchecked; this reads them all and refuses a fourth.
#[cfg(feature = "serde")]
pub(crate) mod three {
    use core::fmt;
    use core::marker::PhantomData;

    use nalgebra::Vector3;
    use serde::de::{Error, IgnoredAny, SeqAccess, Visitor};
    use serde::{Deserialize, Deserializer};

    use crate::scalar::Real;

    pub(crate) fn vector<'de, D, T>(deserializer: D) -> Result<Vector3<T>, D::Error>
    where
        D: Deserializer<'de>,
        T: Real + Deserialize<'de>,
    {
        array(deserializer).map(Vector3::from)
    }

    /// `[E; 3]` from a sequence of exactly three elements.
    pub fn array<'de, D, E>(deserializer: D) -> Result<[E; 3], D::Error>
    where
        D: Deserializer<'de>,
        E: Deserialize<'de>,
    {
        struct Three<E>(PhantomData<E>);
        impl<'de, E: Deserialize<'de>> Visitor<'de> for Three<E> {
            type Value = [E; 3];
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an array of 3 numbers")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[E; 3], A::Error> {
                let missing = |n: usize| A::Error::invalid_length(n, &"an array of 3 numbers");
                let x = seq.next_element()?.ok_or_else(|| missing(0))?;
                let y = seq.next_element()?.ok_or_else(|| missing(1))?;
                let z = seq.next_element()?.ok_or_else(|| missing(2))?;
                let mut len = 3;
                while seq.next_element::<IgnoredAny>()?.is_some() {
                    len += 1;
                }
                if len > 3 {
                    return Err(missing(len));
                }
                Ok([x, y, z])
            }
        }
        deserializer.deserialize_seq(Three(PhantomData))
    }
}

/// Checks actuator and joint limits: each torque limit positive (`+inf` allowed, NaN not),
/// each joint's limits ordered `lower < upper`.
pub(crate) fn check_limits<T: Real>(
    torque: &Vector3<T>,
    lower: &Vector3<T>,
    upper: &Vector3<T>,
) -> Result<(), LegError> {
    for joint in 0..3 {
        let (value, lower, upper) = (torque[joint], lower[joint], upper[joint]);
        if !(value > T::zero()) {
            return Err(LegError::NonPositiveTorqueLimit {
                joint,
                value: value.as_f64(),
            });
        }
        if !(lower < upper) {
            return Err(LegError::InvalidJointLimits {
                joint,
                lower: lower.as_f64(),
                upper: upper.as_f64(),
            });
        }
    }
    Ok(())
}

/// Checks one link's principal moments of inertia (kg m², 3): each non-negative and finite,
/// and none above the sum of the other two (the triangle inequality of a rigid body), with
/// a relative slack of `max(1e-9, 4ε)` for moments rounded from a shape's formula (`ε` the
/// type's machine epsilon; the sums are in `T`).
fn check_inertia<T: Real>(name: &'static str, inertia: &Vector3<T>) -> Result<(), LegError> {
    for (axis, &value) in inertia.iter().enumerate() {
        if !(value >= T::zero() && value.is_finite()) {
            return Err(LegError::NegativeInertia {
                name,
                axis,
                value: value.as_f64(),
            });
        }
    }
    let slack = lit::<T>(1e-9).max(lit::<T>(4.0) * T::default_epsilon());
    let total = inertia.x + inertia.y + inertia.z;
    for (axis, &value) in inertia.iter().enumerate() {
        let sum_of_others = total - value;
        if value > sum_of_others * (T::one() + slack) + T::smallest_normal() {
            return Err(LegError::InertiaTriangle {
                name,
                axis,
                value: value.as_f64(),
                sum_of_others: sum_of_others.as_f64(),
            });
        }
    }
    Ok(())
}

impl<T: Real> Default for LegParams<T> {
    /// The paper's leg, [`LegParams::paper_default`].
    fn default() -> Self {
        Self::paper_default()
    }
}
