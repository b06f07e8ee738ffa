//! A leg at one configuration `q`, with the sines and cosines of `q` computed once.

use core::cell::Cell;

use nalgebra::Vector3;

use crate::leg::{Coefficients, Leg};
use crate::scalar::{Arithmetic, Real};

/// Sines and cosines of a configuration: `sᵢ = sin qᵢ`, `cᵢ = cos qᵢ`,
/// `s23 = sin(q2 + q3)`, `c23 = cos(q2 + q3)` (the last two by the angle-sum identities,
/// without further trigonometric calls).
///
/// The pitch joints' (q2, q3) are evaluated on construction, in one two-lane pass: every
/// quantity reads them. The yaw joint's (q1) only on the first [`JointTrig::yaw`]: D and C
/// never need them, G only for gravity with a horizontal component, the dynamics also for a
/// foot force. Either way each sine and cosine is evaluated at most once.
#[derive(Debug, Clone)]
pub(crate) struct JointTrig<S: Copy> {
    q1: S,
    /// `(sin q1, cos q1)`, once evaluated.
    yaw: Cell<Option<(S, S)>>,
    pub(crate) s2: S,
    pub(crate) c2: S,
    pub(crate) s3: S,
    pub(crate) c3: S,
    pub(crate) s23: S,
    pub(crate) c23: S,
}

impl<S: Arithmetic> JointTrig<S> {
    /// The pitch joints' sines and cosines of `q` (rad), now; the yaw joint's on demand.
    #[inline(always)]
    pub(crate) fn new(q: &Vector3<S>) -> Self {
        let ([s2, s3], [c2, c3]) = S::sin_cos_of_pair(q.y, q.z);
        Self {
            q1: q.x,
            yaw: Cell::new(None),
            s2,
            c2,
            s3,
            c3,
            s23: s2 * c3 + c2 * s3,
            c23: c2 * c3 - s2 * s3,
        }
    }

    /// `(s1, c1)`, evaluated on the first call and remembered.
    #[inline(always)]
    pub(crate) fn yaw(&self) -> (S, S) {
        if let Some(yaw) = self.yaw.get() {
            return yaw;
        }
        let yaw = self.q1.sin_cos_of();
        self.yaw.set(Some(yaw));
        yaw
    }
}

/// A [`Leg`] at the joint angles `q` (rad): every quantity of the model at `q` (kinematics,
/// D, C, G, dynamics, energy; see `docs/model.md` §5–§11), all from one evaluation of the
/// sines and cosines of `q`.
///
/// Made by [`Leg::at`]. The methods of [`Leg`] that take `q` are this, one call each:
/// `leg.mass_matrix(&q)` is `leg.at(&q).mass_matrix()`, at the same cost. On construction
/// it evaluates `sin` and `cos` of q2 and q3, which every quantity reads; those of q1 on
/// the first quantity that reads them (foot position and Jacobian, a foot force, or gravity
/// with a horizontal component), once. Holds a reference to the leg; not `Sync`, since it
/// remembers the yaw angle's sine and cosine behind a shared reference.
#[derive(Debug, Clone)]
pub struct Configuration<'a, T: Real> {
    pub(crate) leg: &'a Leg<T>,
    pub(crate) q: Vector3<T>,
    pub(crate) trig: JointTrig<T>,
}

impl<'a, T: Real> Configuration<'a, T> {
    /// The leg at `q` (rad).
    #[inline(always)]
    pub(crate) fn new(leg: &'a Leg<T>, q: &Vector3<T>) -> Self {
        Self {
            leg,
            q: *q,
            trig: JointTrig::new(q),
        }
    }

    /// The joint angles `q = (q1, q2, q3)` (rad): hip yaw, hip pitch, knee pitch.
    pub fn q(&self) -> &Vector3<T> {
        &self.q
    }

    /// The leg.
    pub fn leg(&self) -> &'a Leg<T> {
        self.leg
    }

    /// The closed forms' view of this configuration.
    #[inline(always)]
    pub(crate) fn kernel(&self) -> Kernel<'_, T> {
        Kernel {
            k: &self.leg.k,
            trig: &self.trig,
        }
    }
}

/// What the closed forms of D, C q̇, G and the dynamics read: the leg's constants and the
/// trigonometry of one configuration, in scalars or in lanes (the same code serves both).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kernel<'a, S: Arithmetic> {
    pub(crate) k: &'a Coefficients<S, S::Mask>,
    pub(crate) trig: &'a JointTrig<S>,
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
        let t = self.trig;
        (
            k.moment_thigh * t.c2 + k.moment_shank * t.c23,
            k.moment_thigh * t.s2 + k.moment_shank * t.s23,
        )
    }
}
