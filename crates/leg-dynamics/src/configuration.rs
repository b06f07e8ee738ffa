//! A leg at one configuration `q`, with the sines and cosines of `q` computed once.

use nalgebra::Vector3;

use crate::leg::{Coefficients, Leg};
use crate::scalar::{Arithmetic, Real};

/// Sines and cosines of a configuration: `sᵢ = sin qᵢ`, `cᵢ = cos qᵢ`,
/// `s23 = sin(q2 + q3)`, `c23 = cos(q2 + q3)` (the last two by the angle-sum identities,
/// without further trigonometric calls).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointTrig<T> {
    /// `sin q1`.
    pub s1: T,
    /// `cos q1`.
    pub c1: T,
    /// `sin q2`.
    pub s2: T,
    /// `cos q2`.
    pub c2: T,
    /// `sin q3`.
    pub s3: T,
    /// `cos q3`.
    pub c3: T,
    /// `sin(q2 + q3)`.
    pub s23: T,
    /// `cos(q2 + q3)`.
    pub c23: T,
}

impl<T: Real> JointTrig<T> {
    /// Evaluates the sines and cosines of `q` (rad): the pitch joints' in one two-lane
    /// [`crate::trig::FastTrig::sin_cos2`], the yaw joint's by
    /// [`crate::trig::FastTrig::sin_cos_fast`].
    #[inline]
    pub(crate) fn new(q: &Vector3<T>) -> Self {
        Self::with_yaw(q, true)
    }
}

impl<S: Arithmetic> JointTrig<S> {
    /// As [`JointTrig::new`], but with `s1 = c1 = NaN` unless `yaw`, so that a use of the
    /// yaw angle's sine or cosine where it was skipped would show.
    #[inline(always)]
    pub(crate) fn with_yaw(q: &Vector3<S>, yaw: bool) -> Self {
        let ([s2, s3], [c2, c3]) = S::sin_cos_of_pair(q.y, q.z);
        let (s1, c1) = if yaw {
            q.x.sin_cos_of()
        } else {
            let nan = S::constant(f64::NAN);
            (nan, nan)
        };
        Self {
            s1,
            c1,
            s2,
            c2,
            s3,
            c3,
            s23: s2 * c3 + c2 * s3,
            c23: c2 * c3 - s2 * s3,
        }
    }
}

/// A [`Leg`] at the configuration `q`: every quantity of the model at `q` (kinematics, D, C,
/// G, dynamics, energy) from one evaluation of the trigonometry.
///
/// Made by [`Leg::at`]; cheap to copy, holds a reference to the leg.
#[derive(Debug, Clone, Copy)]
pub struct Configuration<'a, T> {
    pub(crate) leg: &'a Leg<T>,
    pub(crate) q: Vector3<T>,
    pub(crate) trig: JointTrig<T>,
}

impl<'a, T: Real> Configuration<'a, T> {
    /// The leg at `q` (rad).
    #[inline]
    pub(crate) fn new(leg: &'a Leg<T>, q: &Vector3<T>) -> Self {
        Self {
            leg,
            q: *q,
            trig: JointTrig::new(q),
        }
    }

    /// The leg at `q` for quantities that need the yaw angle's sines and cosines only when
    /// `yaw_needed`: D and C never do (D depends on q2 and q3 alone), G only for gravity with
    /// a horizontal component, the dynamics also for a foot force.
    #[inline]
    pub(crate) fn for_pitch(leg: &'a Leg<T>, q: &Vector3<T>, yaw_needed: bool) -> Self {
        let trig = JointTrig::with_yaw(q, yaw_needed);
        Self { leg, q: *q, trig }
    }

    /// The joint angles `q` (rad).
    pub fn q(&self) -> &Vector3<T> {
        &self.q
    }

    /// The leg.
    pub fn leg(&self) -> &'a Leg<T> {
        self.leg
    }

    /// The closed forms' view of this configuration.
    #[inline(always)]
    pub(crate) fn kernel(&self) -> Kernel<'a, T> {
        Kernel {
            k: &self.leg.k,
            trig: self.trig,
        }
    }
}

/// What the closed forms of D, C q̇, G and the dynamics read: the leg's constants and the
/// trigonometry of one configuration, in scalars or in lanes (the same code serves both).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kernel<'a, S> {
    pub(crate) k: &'a Coefficients<S>,
    pub(crate) trig: JointTrig<S>,
}

impl<S: Arithmetic> Kernel<'_, S> {
    /// `ρ3 = a2 c2 + r3 c23`: horizontal distance of link 3's centre of mass from the yaw
    /// axis (m).
    #[inline(always)]
    pub(crate) fn rho3(&self) -> S {
        self.k.a2 * self.trig.c2 + self.k.r3 * self.trig.c23
    }

    /// `ζ3 = a2 s2 + r3 s23`: depth of link 3's centre of mass below joint 2 (m).
    #[inline(always)]
    pub(crate) fn zeta3(&self) -> S {
        self.k.a2 * self.trig.s2 + self.k.r3 * self.trig.s23
    }

    /// `(m2 ρ2 + m3 ρ3, m2 ζ2 + m3 ζ3)`: first moments of links 2 and 3 about joint 2,
    /// horizontal and vertical (kg m).
    #[inline(always)]
    pub(crate) fn first_moments(&self) -> (S, S) {
        let k = self.k;
        let t = &self.trig;
        (
            k.moment_thigh * t.c2 + k.moment_shank * t.c23,
            k.moment_thigh * t.s2 + k.moment_shank * t.s23,
        )
    }
}
