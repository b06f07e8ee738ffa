//! Interference of a leg with the robot and the ground (`docs/model.md` §16): the tests that,
//! with the joint limits, bound the kinematic workspace.
//!
//! - **Platform**: no point of link 2 or link 3 inside the platform, the box
//!   `|x_B| ≤ L_B/2, |y_B| ≤ L_B/2, −t_B ≤ z_B ≤ 0` of the body frame. Each link is a segment
//!   (joint 2 to the knee, the knee to the foot) clipped against the box's three slabs
//!   (Liang–Barsky); touching the box's surface is not interference.
//! - **Ground**: the knee above the ground plane `z_W = 0` (z toward the ground), and the
//!   platform too ([`Quadruped::platform_clearance`]).
//! - **Feet**: adjacent feet (FR–FL, FR–HR, FL–HL, HR–HL) at least
//!   [`MIN_FOOT_SEPARATION`] apart.

use nalgebra::Vector3;

use crate::quadruped::{BodyPose, LegId, Quadruped};
use crate::scalar::{Real, lit};

/// The least distance between adjacent feet (m).
pub const MIN_FOOT_SEPARATION: f64 = 0.02;

/// The pairs of adjacent legs, around the platform.
pub const ADJACENT_LEGS: [(LegId, LegId); 4] = [
    (LegId::FR, LegId::FL),
    (LegId::FR, LegId::HR),
    (LegId::FL, LegId::HL),
    (LegId::HR, LegId::HL),
];

/// How one leg at one configuration stands with the platform and the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interference<T> {
    /// Link 2 or link 3 passes through the inside of the platform.
    pub platform: bool,
    /// Height of the knee above the ground (m, positive: above); `< 0` is interference.
    pub knee_clearance: T,
}

impl<T: Real> Interference<T> {
    /// Neither the platform nor the ground is hit.
    pub fn is_clear(&self) -> bool {
        !self.platform && self.knee_clearance >= T::zero()
    }
}

impl<T: Real> Quadruped<T> {
    /// Leg `leg` at joint angles `q` (rad) under the body pose `pose`: does link 2 or 3 enter
    /// the platform, and how high is its knee above the ground (module docs)?
    pub fn interference(&self, leg: LegId, pose: &BodyPose<T>, q: &Vector3<T>) -> Interference<T> {
        let l = self.leg().params();
        let (s1, c1) = q.x.sin_cos_of();
        let (s2, c2) = q.y.sin_cos_of();
        let joint2 = Vector3::new(T::zero(), T::zero(), l.d1);
        let knee = joint2 + Vector3::new(c1 * c2, s1 * c2, s2) * l.a2;
        let foot = self.leg().forward_kinematics(q);
        let (hip, mounting) = (self.hip_position(leg), self.mounting_rotation(leg));
        let in_body = |p: &Vector3<T>| hip + mounting * p;
        let (joint2_b, knee_b, foot_b) = (in_body(&joint2), in_body(&knee), in_body(&foot));
        let half = self.params().side * lit::<T>(0.5);
        let lower = Vector3::new(-half, -half, -self.params().thickness);
        let upper = Vector3::new(half, half, T::zero());
        let platform = segment_enters_box(&joint2_b, &knee_b, &lower, &upper)
            || segment_enters_box(&knee_b, &foot_b, &lower, &upper);
        let knee_w = pose.position + pose.rotation() * knee_b;
        Interference {
            platform,
            knee_clearance: -knee_w.z,
        }
    }

    /// Height of the platform's lowest corner above the ground (m, positive: above) under
    /// `pose`: `−max z_W` over the eight corners of the box of the module docs.
    pub fn platform_clearance(&self, pose: &BodyPose<T>) -> T {
        let half = self.params().side * lit::<T>(0.5);
        let r = pose.rotation();
        let signed = |positive: bool| if positive { half } else { -half };
        let depth_of = |(front, right, top): (bool, bool, bool)| {
            let z = if top {
                -self.params().thickness
            } else {
                T::zero()
            };
            (pose.position + r * Vector3::new(signed(front), signed(right), z)).z
        };
        let corners = [true, false]
            .map(|front| [true, false].map(|right| [true, false].map(|top| (front, right, top))));
        let lowest = corners
            .into_iter()
            .flatten()
            .flatten()
            .map(depth_of)
            .fold(depth_of((true, true, false)), |a, b| a.max(b));
        -lowest
    }

    /// The least distance between adjacent feet (m) of the four feet `feet` (any one frame,
    /// in [`LegId::ALL`] order), and the pair at that distance (the first in
    /// [`ADJACENT_LEGS`] order among equals).
    pub fn adjacent_feet_distance(&self, feet: &[Vector3<T>; 4]) -> (T, (LegId, LegId)) {
        let distance = |(a, b): (LegId, LegId)| ((a.of(feet) - b.of(feet)).norm(), (a, b));
        let [first, rest @ ..] = ADJACENT_LEGS;
        rest.into_iter()
            .map(distance)
            .fold(
                distance(first),
                |least, next| {
                    if next.0 < least.0 { next } else { least }
                },
            )
    }
}

/// Whether the segment `p0 → p1` has a part of positive length strictly inside the box
/// `[lower, upper]`: Liang–Barsky clipping against each axis's slab.
fn segment_enters_box<T: Real>(
    p0: &Vector3<T>,
    p1: &Vector3<T>,
    lower: &Vector3<T>,
    upper: &Vector3<T>,
) -> bool {
    let (mut enter, mut leave) = (T::zero(), T::one());
    let d = p1 - p0;
    for (((&start, &step), &lo), &hi) in p0.iter().zip(d.iter()).zip(lower.iter()).zip(upper.iter())
    {
        if step == T::zero() {
            // Parallel to the slab: inside it throughout, or never.
            if !(start > lo && start < hi) {
                return false;
            }
            continue;
        }
        let (a, b) = ((lo - start) / step, (hi - start) / step);
        let (near, far) = if a < b { (a, b) } else { (b, a) };
        enter = enter.max(near);
        leave = leave.min(far);
    }
    enter < leave
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::segment_enters_box;

    /// Whether one of `n` points spread along `p0 → p1` is strictly inside the box.
    fn sampled(p0: Vector3<f64>, p1: Vector3<f64>, lo: Vector3<f64>, hi: Vector3<f64>) -> bool {
        (0..=1000).any(|k| {
            let p = p0 + (p1 - p0) * (f64::from(k) / 1000.0);
            p.iter()
                .zip(lo.iter().zip(hi.iter()))
                .all(|(x, (l, h))| x > l && x < h)
        })
    }

    #[test]
    fn clipping_agrees_with_sampling_for_segments_parallel_to_the_faces() {
        let (lo, hi) = (Vector3::new(-1.0, -1.0, -0.5), Vector3::new(1.0, 1.0, 0.0));
        // Along x, at heights and sides inside, on and outside the box's slabs.
        for y in [-1.5, -1.0, -0.3, 0.0, 0.7, 1.0, 1.2] {
            for z in [-0.8, -0.5, -0.25, 0.0, 0.1] {
                for (x0, x1) in [(-2.0, 2.0), (-2.0, -1.5), (0.2, 0.4), (1.0, 3.0)] {
                    let (p0, p1) = (Vector3::new(x0, y, z), Vector3::new(x1, y, z));
                    assert_eq!(
                        segment_enters_box(&p0, &p1, &lo, &hi),
                        sampled(p0, p1, lo, hi),
                        "{p0} -> {p1}"
                    );
                }
            }
        }
    }
}
