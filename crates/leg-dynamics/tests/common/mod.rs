//! Shared proptest strategies: legs within ±50 % of the paper's, and states.
#![allow(dead_code)]

use leg_dynamics::nalgebra::{Matrix3, Vector3};
use leg_dynamics::{Leg, LegParams};
use proptest::prelude::*;

/// A factor in [0.5, 1.5].
fn spread() -> impl Strategy<Value = f64> {
    0.5f64..1.5
}

fn vec3(range: core::ops::Range<f64>) -> impl Strategy<Value = Vector3<f64>> {
    [range.clone(), range.clone(), range].prop_map(|[x, y, z]| Vector3::new(x, y, z))
}

/// Principal moments within ±50 % of `base` that a rigid body can have.
fn inertia(base: Vector3<f64>) -> impl Strategy<Value = Vector3<f64>> {
    [spread(), spread(), spread()]
        .prop_map(move |[a, b, c]| Vector3::new(base.x * a, base.y * b, base.z * c))
        .prop_filter("triangle inequality", |i| {
            i.x <= i.y + i.z && i.y <= i.x + i.z && i.z <= i.x + i.y
        })
}

/// Lengths, masses, inertias within ±50 % of the paper's leg, centres of mass anywhere in
/// the middle half of their links, armature, a gravity vector tilted up to 30°; frictionless.
pub fn leg() -> impl Strategy<Value = Leg<f64>> {
    let d = LegParams::<f64>::paper_default();
    (
        [spread(), spread(), spread(), spread(), spread(), spread()],
        [0.25f64..0.75, 0.25f64..0.75],
        (
            inertia(d.inertia1),
            inertia(d.inertia2),
            inertia(d.inertia3),
        ),
        vec3(0.0..1e-3),
        (0.0f64..0.52, -3.2f64..3.2),
    )
        .prop_map(
            move |(f, [fr2, fr3], (i1, i2, i3), armature, (tilt, heading))| {
                let (a2, a3) = (d.a2 * f[1], d.a3 * f[2]);
                let g = 9.81;
                let params = LegParams {
                    d1: d.d1 * f[0],
                    a2,
                    a3,
                    r2: a2 * fr2,
                    r3: a3 * fr3,
                    m1: d.m1 * f[3],
                    m2: d.m2 * f[4],
                    m3: d.m3 * f[5],
                    inertia1: i1,
                    inertia2: i2,
                    inertia3: i3,
                    armature,
                    gravity: Vector3::new(
                        g * tilt.sin() * heading.cos(),
                        g * tilt.sin() * heading.sin(),
                        g * tilt.cos(),
                    ),
                    ..d
                };
                Leg::new(params).expect("strategy makes valid legs")
            },
        )
}

/// The same legs with viscous and Coulomb friction.
pub fn leg_with_friction() -> impl Strategy<Value = Leg<f64>> {
    (leg(), vec3(0.001..0.05), vec3(0.001..0.2), 0.01f64..0.1).prop_map(|(leg, b, fc, ws)| {
        let params = LegParams {
            viscous: b,
            coulomb: fc,
            friction_smoothing: ws,
            ..*leg.params()
        };
        Leg::new(params).expect("valid friction")
    })
}

/// Joint angles anywhere in (−π, π] (rad).
pub fn angles() -> impl Strategy<Value = Vector3<f64>> {
    vec3(-core::f64::consts::PI..core::f64::consts::PI)
}

/// Joint velocities (rad/s).
pub fn velocities() -> impl Strategy<Value = Vector3<f64>> {
    vec3(-5.0..5.0)
}

/// Joint accelerations (rad/s²) or torques (N m).
pub fn accelerations() -> impl Strategy<Value = Vector3<f64>> {
    vec3(-50.0..50.0)
}

/// Foot forces (N).
pub fn forces() -> impl Strategy<Value = Vector3<f64>> {
    vec3(-20.0..20.0)
}

/// Largest absolute entry.
pub fn max_abs(m: &Matrix3<f64>) -> f64 {
    m.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// `Ḋ` along the velocity `qd` by central differences of D along the path `q + t q̇`.
pub fn mass_matrix_rate(leg: &Leg<f64>, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64> {
    let h = 1e-6;
    (leg.mass_matrix(&(q + qd * h)) - leg.mass_matrix(&(q - qd * h))) / (2.0 * h)
}

/// One classical RK4 step of the unactuated leg `(q, q̇)`: zero torque, the leg's own
/// friction, full model.
pub fn rk4_unactuated(
    leg: &Leg<f64>,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
    h: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let zero = Vector3::zeros();
    let f = |q: &Vector3<f64>, qd: &Vector3<f64>| {
        leg.forward_dynamics(q, qd, &zero, None, leg_dynamics::Model::Full)
    };
    let (k1q, k1v) = (*qd, f(q, qd));
    let (k2q, k2v) = (
        qd + k1v * (h / 2.0),
        f(&(q + k1q * (h / 2.0)), &(qd + k1v * (h / 2.0))),
    );
    let (k3q, k3v) = (
        qd + k2v * (h / 2.0),
        f(&(q + k2q * (h / 2.0)), &(qd + k2v * (h / 2.0))),
    );
    let (k4q, k4v) = (qd + k3v * h, f(&(q + k3q * h), &(qd + k3v * h)));
    (
        q + (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0),
        qd + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0),
    )
}

/// The same legs with level gravity `(±0, ±0, g)` (signed zeros included: both are level).
pub fn level_leg() -> impl Strategy<Value = Leg<f64>> {
    (
        prop_oneof![leg(), leg_with_friction()],
        any::<bool>(),
        any::<bool>(),
        5.0f64..15.0,
    )
        .prop_map(|(leg, neg_x, neg_y, g)| {
            let zero = |negative: bool| if negative { -0.0 } else { 0.0 };
            let params = LegParams {
                gravity: Vector3::new(zero(neg_x), zero(neg_y), g),
                ..*leg.params()
            };
            Leg::new(params).expect("level gravity is valid")
        })
}

/// Legs at the edges of the friction model that are still valid: Coulomb coefficients of
/// `±0` (no Coulomb friction, whatever the sign of zero), viscous friction or none, and a
/// smoothing speed `ω_s` so small that `1/ω_s` is huge (1e40, 1e300: in f32 the first is
/// subnormal and the second zero, so those legs do not convert; a `1/ω_s` that overflows
/// is refused).
pub fn edge_friction_leg() -> impl Strategy<Value = Leg<f64>> {
    (
        prop_oneof![leg(), level_leg()],
        [any::<bool>(), any::<bool>(), any::<bool>()],
        prop_oneof![Just(Vector3::zeros()), vec3(0.001..0.05)],
        prop_oneof![Just(0.01), Just(1e-40), Just(1e-300)],
    )
        .prop_map(|(leg, negative, viscous, smoothing)| {
            let params = LegParams {
                viscous,
                coulomb: Vector3::from(negative.map(|n| if n { -0.0 } else { 0.0 })),
                friction_smoothing: smoothing,
                ..*leg.params()
            };
            Leg::new(params).expect("zero Coulomb friction and a tiny smoothing are valid")
        })
}

/// Any of the legs above: tilted or level gravity, with or without friction (boxed: the
/// unboxed strategy is deep enough to overflow a test thread's stack in arrays of legs).
pub fn any_leg() -> BoxedStrategy<Leg<f64>> {
    prop_oneof![
        3 => leg().boxed(),
        3 => leg_with_friction().boxed(),
        3 => level_leg().boxed(),
        1 => edge_friction_leg().boxed(),
    ]
    .boxed()
}

/// The leg's parameters rounded to `f32`, if they still make a valid leg (rounding can
/// break an inertia's triangle inequality at the edge).
pub fn to_f32(leg: &Leg<f64>) -> Option<Leg<f32>> {
    let p = leg.params();
    let v = |x: &Vector3<f64>| x.cast::<f32>();
    Leg::new(LegParams {
        d1: p.d1 as f32,
        a2: p.a2 as f32,
        a3: p.a3 as f32,
        r2: p.r2 as f32,
        r3: p.r3 as f32,
        m1: p.m1 as f32,
        m2: p.m2 as f32,
        m3: p.m3 as f32,
        inertia1: v(&p.inertia1),
        inertia2: v(&p.inertia2),
        inertia3: v(&p.inertia3),
        gravity: v(&p.gravity),
        armature: v(&p.armature),
        viscous: v(&p.viscous),
        coulomb: v(&p.coulomb),
        friction_smoothing: p.friction_smoothing as f32,
        torque_limit: v(&p.torque_limit),
        joint_lower: v(&p.joint_lower),
        joint_upper: v(&p.joint_upper),
    })
    .ok()
}

/// The paper's leg with a thigh and a shank flatter across than along (`I_xx > I_zz`, so
/// α2, α3 < 0 and D11 is least with both links level, not along the yaw axis), the thigh's
/// centre of mass on the hip axis and a 1 mg shank (its `m3 ρ3²` then vanishes): D11's
/// least value is the links' own inertias at `q2 = q3 = 0`.
pub fn flat_links() -> LegParams<f64> {
    LegParams {
        r2: 0.0,
        inertia2: Vector3::new(2e-3, 1e-3, 1e-3),
        m3: 1e-6,
        inertia3: Vector3::new(2e-4, 1e-4, 1e-4),
        ..LegParams::paper_default()
    }
}
