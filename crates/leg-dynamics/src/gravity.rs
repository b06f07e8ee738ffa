//! The gravity torque G(q) = −Σᵢ mᵢ J_{L,i}(q)ᵀ g (`docs/model.md` §8, Eq. 16
//! corrected).

use nalgebra::Vector3;

use crate::configuration::{Configuration, Kernel};
use crate::leg::Leg;
use crate::scalar::{Arithmetic, Real};

impl<S: Arithmetic> Kernel<'_, S> {
    /// Components of gravity in the leg's vertical plane and across it (m/s²):
    /// `g_r = c1 g_x + s1 g_y`, `g_t = c1 g_y − s1 g_x`; exactly zero for level gravity,
    /// without the yaw angle's sine and cosine.
    #[inline(always)]
    pub(crate) fn gravity_in_leg_plane(&self) -> (S, S) {
        let zero = S::constant(0.0);
        let level = self.k.level_gravity;
        if S::all_set(level) {
            return (zero, zero);
        }
        let g = &self.k.gravity;
        let (s1, c1) = self.trig.yaw();
        let (g_r, g_t) = (c1 * g.x + s1 * g.y, c1 * g.y - s1 * g.x);
        if !S::any_set(level) {
            return (g_r, g_t);
        }
        // Lanes that mix level and tilted legs: a level lane takes the zeros its scalar
        // call takes (`c1 · 0 + s1 · 0` may be −0, and is NaN for a non-finite q1).
        (S::choose(level, zero, g_r), S::choose(level, zero, g_t))
    }

    /// G(q); see [`Configuration::gravity_torque`].
    #[inline(always)]
    pub(crate) fn gravity_torque(&self) -> Vector3<S> {
        let (p_c, p_s) = self.first_moments();
        let (g_r, g_t) = self.gravity_in_leg_plane();
        let g_z = self.k.gravity.z;
        let t = self.trig;
        Vector3::new(
            -p_c * g_t,
            p_s * g_r - p_c * g_z,
            self.k.moment_shank * (t.s23 * g_r - t.c23 * g_z),
        )
    }
}

impl<T: Real> Configuration<'_, T> {
    /// The gravity torque G(q) (N m, 3) for the gravity vector `g` (m/s², in H) of the
    /// parameters, `G = −Σᵢ mᵢ J_{L,i}ᵀ g` (`docs/model.md` §8): with `g_r = c1 g_x + s1 g_y`
    /// and `g_t = c1 g_y − s1 g_x` the components of `g` along and across the leg's plane,
    /// and the first moments `P_c = (m2 r2 + m3 a2) c2 + m3 r3 c23` and
    /// `P_s = (m2 r2 + m3 a2) s2 + m3 r3 s23`,
    /// `G = (−P_c g_t, P_s g_r − P_c g_z, m3 r3 (s23 g_r − c23 g_z))`.
    /// For level gravity `(0, 0, g_z)`: `G1 = 0`, `G2 = −g_z P_c`, `G3 = −g_z m3 r3 c23`.
    #[inline]
    pub fn gravity_torque(&self) -> Vector3<T> {
        self.kernel().gravity_torque()
    }
}

impl<T: Real> Leg<T> {
    /// The gravity torque G(q) (N m, 3) at `q` (rad): `self.at(q).gravity_torque()`; see
    /// [`Configuration::gravity_torque`].
    pub fn gravity_torque(&self, q: &Vector3<T>) -> Vector3<T> {
        self.at(q).gravity_torque()
    }
}
