//! The leg and the quadruped as model files for other tools (`docs/model.md` §20): MJCF for
//! MuJoCo and URDF for Pinocchio, ROS and the rest, written from the parameters alone.
//!
//! Frames, joints and angles are the project's: H with z along the hip's yaw axis, `q1`
//! about `z_H`, `q2` and `q3` about `−y` of their parent links, every angle zero with both
//! links along `x_H`, so that a joint position in the file is the project's `q`. Each link's
//! mass sits at its centre of mass (link 1 at `d1/2` on its axis, links 2 and 3 at `r2`, `r3`
//! along their length) with the principal moments of the parameters along the link's axes;
//! the foot is a frame (URDF: a massless link on a fixed joint; MJCF: a site and a small
//! sphere for contact) at `a3` along link 3.
//!
//! What each format cannot say, and what is written instead:
//! - URDF has no rotor inertia (armature) and no gravity: the armature is given in a comment
//!   per joint (set it as Pinocchio's `model.armature`), and gravity is the tool's (Pinocchio:
//!   `model.gravity`). MJCF carries both (`armature`, `<option gravity>`).
//! - Viscous friction is `damping` in both; Coulomb friction is URDF's `friction` and MJCF's
//!   `frictionloss`, which those tools treat as dry friction without leg-dynamics'
//!   `tanh(q̇/ω_s)` smoothing.
//! - An infinite torque limit: no actuator range in MJCF, and URDF's required `effort` (and
//!   `velocity`, which a leg alone does not have) as the largest float.
//!
//! The quadruped's body is the platform, a uniform slab of side `L_B`, thickness `t_B` and
//! mass `m_B` with its centre of mass at B's origin (where the statics put it), on a free
//! joint; its legs are mounted at the hips, turned by their mounting yaw. The MJCF adds the
//! ground, the plane `z_W = 0` facing `−z_W` (z is down in W), motors with the torque limits,
//! and a keyframe `stance`: the nominal stance with the feet on the ground.

use std::fmt::Write as _;

use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{Leg, LegId, LegParams, Quadruped, QuadrupedParams};

/// A number as the files write it: the shortest decimal that reads back as the same `f64`
/// (zero as `0`, whatever its sign); an infinite one as the largest float.
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string() // and not "-0.0"
    } else if x.is_finite() {
        format!("{x:?}")
    } else {
        format!("{:?}", f64::MAX.copysign(x))
    }
}

fn vec3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", num(v.x), num(v.y), num(v.z))
}

/// The names of one leg's joints, links and foot, prefixed (`"FR_"`, or `""` for a leg alone).
struct Names<'a>(&'a str);

impl Names<'_> {
    fn joint(&self, i: usize) -> String {
        format!("{}{}", self.0, ["hip_yaw", "hip_pitch", "knee"][i])
    }
    fn link(&self, i: usize) -> String {
        format!("{}link{}", self.0, i + 1)
    }
    fn foot(&self) -> String {
        format!("{}foot", self.0)
    }
}

/// Each link's far end in its own frame: where the next joint is, and for link 3 the foot.
fn link_ends(p: &LegParams<f64>) -> [Vector3<f64>; 3] {
    [
        Vector3::new(0.0, 0.0, p.d1),
        Vector3::new(p.a2, 0.0, 0.0),
        Vector3::new(p.a3, 0.0, 0.0),
    ]
}

/// Each joint's axis in its parent's frame and its origin there (the parent's far end).
fn joint_frames(p: &LegParams<f64>) -> [(Vector3<f64>, Vector3<f64>); 3] {
    let ends = link_ends(p);
    [
        (Vector3::z(), Vector3::zeros()),
        (-Vector3::y(), ends[0]),
        (-Vector3::y(), ends[1]),
    ]
}

/// The MJCF file's opening: the model's name, the compiler's conventions and gravity.
fn mjcf_header(out: &mut String, model: &str, gravity: &Vector3<f64>) {
    let _ = writeln!(out, "<mujoco model=\"{model}\">");
    out.push_str("  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>\n");
    let _ = writeln!(
        out,
        "  <option gravity=\"{}\" timestep=\"0.001\"/>",
        vec3(gravity)
    );
}

/// Each link's mass, centre of mass (in its own frame) and principal moments.
fn link_inertias(p: &LegParams<f64>) -> [(f64, Vector3<f64>, Vector3<f64>); 3] {
    [
        (p.m1, Vector3::new(0.0, 0.0, 0.5 * p.d1), p.inertia1),
        (p.m2, Vector3::new(p.r2, 0.0, 0.0), p.inertia2),
        (p.m3, Vector3::new(p.r3, 0.0, 0.0), p.inertia3),
    ]
}

/// The platform's principal moments about its centre: a uniform slab.
fn platform_inertia(q: &QuadrupedParams<f64>) -> Vector3<f64> {
    let (m, l, t) = (q.body_mass, q.side, q.thickness);
    let across = m * (l * l + t * t) / 12.0;
    Vector3::new(across, across, m * l * l / 6.0)
}

/// The leg as an MJCF model (a fixed hip at the world's origin, gravity the leg's `g`).
pub fn leg_mjcf(leg: &Leg<f64>) -> String {
    let p = leg.params();
    let mut out = String::new();
    mjcf_header(&mut out, "quadleg_leg", &p.gravity);
    out.push_str("  <worldbody>\n");
    mjcf_chain(&mut out, p, &Names(""), "    ");
    out.push_str("  </worldbody>\n");
    mjcf_actuators(&mut out, p, &[Names("")]);
    out.push_str("</mujoco>\n");
    out
}

/// One leg's bodies, joints and foot, nested, at `indent`.
fn mjcf_chain(out: &mut String, p: &LegParams<f64>, names: &Names<'_>, indent: &str) {
    let frames = joint_frames(p);
    let inertias = link_inertias(p);
    let ends = link_ends(p);
    let mut pad = indent.to_string();
    for i in 0..3 {
        let (axis, origin) = &frames[i];
        let (mass, com, moments) = &inertias[i];
        let _ = writeln!(
            out,
            "{pad}<body name=\"{}\" pos=\"{}\">",
            names.link(i),
            vec3(origin)
        );
        let range = if p.joint_lower[i].is_finite() && p.joint_upper[i].is_finite() {
            format!(
                " range=\"{} {}\"",
                num(p.joint_lower[i]),
                num(p.joint_upper[i])
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            out,
            "{pad}  <joint name=\"{}\" type=\"hinge\" axis=\"{}\"{range} armature=\"{}\" \
             damping=\"{}\" frictionloss=\"{}\"/>",
            names.joint(i),
            vec3(axis),
            num(p.armature[i]),
            num(p.viscous[i]),
            num(p.coulomb[i]),
        );
        let _ = writeln!(
            out,
            "{pad}  <inertial pos=\"{}\" mass=\"{}\" diaginertia=\"{}\"/>",
            vec3(com),
            num(*mass),
            vec3(moments)
        );
        // A capsule to look at, colliding with nothing.
        let _ = writeln!(
            out,
            "{pad}  <geom type=\"capsule\" fromto=\"0 0 0 {}\" size=\"0.008\" contype=\"0\" \
             conaffinity=\"0\" mass=\"0\"/>",
            vec3(&ends[i])
        );
        pad.push_str("  ");
    }
    let _ = writeln!(
        out,
        "{pad}<site name=\"{}\" pos=\"{}\" size=\"0.005\"/>",
        names.foot(),
        vec3(&ends[2])
    );
    let _ = writeln!(
        out,
        "{pad}<geom name=\"{}\" type=\"sphere\" pos=\"{}\" size=\"0.005\" mass=\"0\"/>",
        names.foot(),
        vec3(&ends[2])
    );
    for _ in 0..3 {
        pad.truncate(pad.len() - 2);
        let _ = writeln!(out, "{pad}</body>");
    }
}

/// A motor per joint, its control the joint torque (N m), limited where the torque is.
fn mjcf_actuators(out: &mut String, p: &LegParams<f64>, legs: &[Names<'_>]) {
    out.push_str("  <actuator>\n");
    for names in legs {
        for i in 0..3 {
            let limit = p.torque_limit[i];
            let range = if limit.is_finite() {
                format!(" ctrlrange=\"{} {}\"", num(-limit), num(limit))
            } else {
                String::new()
            };
            let _ = writeln!(
                out,
                "    <motor name=\"{}\" joint=\"{}\" gear=\"1\"{range}/>",
                names.joint(i),
                names.joint(i)
            );
        }
    }
    out.push_str("  </actuator>\n");
}

/// The leg as a URDF robot, its root link the hip (`hip`, fixed to whatever holds it).
pub fn leg_urdf(leg: &Leg<f64>) -> String {
    let p = leg.params();
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\"?>\n<robot name=\"quadleg_leg\">\n");
    out.push_str("  <link name=\"hip\"/>\n");
    urdf_chain(&mut out, p, &Names(""), "hip", &Vector3::zeros(), 0.0, None);
    out.push_str("</robot>\n");
    out
}

/// One leg's links and joints, hanging from `parent` at `origin` turned by `yaw` about z.
fn urdf_chain(
    out: &mut String,
    p: &LegParams<f64>,
    names: &Names<'_>,
    parent: &str,
    origin: &Vector3<f64>,
    yaw: f64,
    speed_limit: Option<&Vector3<f64>>,
) {
    let frames = joint_frames(p);
    let inertias = link_inertias(p);
    let mut parent = parent.to_string();
    for i in 0..3 {
        let (axis, joint_origin) = &frames[i];
        let (mass, com, moments) = &inertias[i];
        let (xyz, rpy) = if i == 0 {
            (vec3(origin), format!("0 0 {}", num(yaw)))
        } else {
            (vec3(joint_origin), "0 0 0".to_string())
        };
        let speed = speed_limit.map_or(f64::INFINITY, |v| v[i]);
        let _ = write!(
            out,
            "  <joint name=\"{joint}\" type=\"revolute\">\n    <parent link=\"{parent}\"/>\n    \
             <child link=\"{link}\"/>\n    <origin xyz=\"{xyz}\" rpy=\"{rpy}\"/>\n    <axis \
             xyz=\"{axis}\"/>\n    <limit lower=\"{lower}\" upper=\"{upper}\" effort=\"{effort}\" \
             velocity=\"{speed}\"/>\n    <dynamics damping=\"{damping}\" \
             friction=\"{friction}\"/>\n    <!-- armature (rotor inertia, kg m²): {armature} \
             -->\n  </joint>\n",
            joint = names.joint(i),
            link = names.link(i),
            axis = vec3(axis),
            lower = num(p.joint_lower[i]),
            upper = num(p.joint_upper[i]),
            effort = num(p.torque_limit[i]),
            speed = num(speed),
            damping = num(p.viscous[i]),
            friction = num(p.coulomb[i]),
            armature = num(p.armature[i]),
        );
        let _ = write!(
            out,
            "  <link name=\"{link}\">\n    <inertial>\n      <origin xyz=\"{com}\" rpy=\"0 0 0\"/>\n      \
             <mass value=\"{mass}\"/>\n      <inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" \
             iyy=\"{iyy}\" iyz=\"0\" izz=\"{izz}\"/>\n    </inertial>\n  </link>\n",
            link = names.link(i),
            com = vec3(com),
            mass = num(*mass),
            ixx = num(moments.x),
            iyy = num(moments.y),
            izz = num(moments.z),
        );
        parent = names.link(i);
    }
    let _ = write!(
        out,
        "  <joint name=\"{foot}_joint\" type=\"fixed\">\n    <parent link=\"{parent}\"/>\n    \
         <child link=\"{foot}\"/>\n    <origin xyz=\"{foot_at}\" rpy=\"0 0 0\"/>\n  </joint>\n  \
         <link name=\"{foot}\"/>\n",
        foot = names.foot(),
        foot_at = vec3(&link_ends(p)[2]),
    );
}

/// The quadruped as an MJCF model: the body on a free joint, the four legs, the ground,
/// motors and the `stance` keyframe (module docs).
pub fn quadruped_mjcf(quad: &Quadruped<f64>) -> String {
    let q = quad.params();
    let leg = &q.leg;
    let mut out = String::new();
    mjcf_header(&mut out, "quadleg_quadruped", &q.gravity);
    out.push_str("  <worldbody>\n");
    out.push_str("    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" zaxis=\"0 0 -1\"/>\n");
    // The level body at the height that puts the nominal stance's feet on the ground.
    let height = -quad.leg().forward_kinematics(&q.nominal_stance).z;
    let _ = writeln!(out, "    <body name=\"body\" pos=\"0 0 {}\">", num(height));
    out.push_str("      <freejoint name=\"root\"/>\n");
    let _ = writeln!(
        out,
        "      <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{}\"/>",
        num(q.body_mass),
        vec3(&platform_inertia(q))
    );
    let _ = writeln!(
        out,
        "      <geom type=\"box\" size=\"{half} {half} {t}\" pos=\"0 0 {z}\" contype=\"0\" \
         conaffinity=\"0\" mass=\"0\"/>",
        half = num(0.5 * q.side),
        t = num(0.5 * q.thickness),
        z = num(-0.5 * q.thickness),
    );
    let prefixes = LegId::ALL.map(|l| format!("{}_", l.name()));
    for (i, leg_id) in LegId::ALL.iter().enumerate() {
        let hip = quad.hip_position(*leg_id);
        let _ = writeln!(
            out,
            "      <frame name=\"{}hip\" pos=\"{}\" euler=\"0 0 {}\">",
            prefixes[i],
            vec3(&hip),
            num(q.mounting_yaw[i])
        );
        mjcf_chain(&mut out, leg, &Names(&prefixes[i]), "        ");
        out.push_str("      </frame>\n");
    }
    out.push_str("    </body>\n  </worldbody>\n");
    let names: Vec<_> = prefixes.iter().map(|p| Names(p)).collect();
    mjcf_actuators(&mut out, leg, &names);
    // qpos: the body's position and quaternion (w x y z), then the twelve joints.
    let joints = vec![vec3(&q.nominal_stance); 4].join(" ");
    let _ = writeln!(
        out,
        "  <keyframe>\n    <key name=\"stance\" qpos=\"0 0 {} 1 0 0 0 {joints}\"/>\n  </keyframe>",
        num(height)
    );
    out.push_str("</mujoco>\n");
    out
}

/// The quadruped as a URDF robot, its root link the body (`body`; a floating base is the
/// loading tool's choice, e.g. Pinocchio's `JointModelFreeFlyer`).
pub fn quadruped_urdf(quad: &Quadruped<f64>) -> String {
    let q = quad.params();
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\"?>\n<robot name=\"quadleg_quadruped\">\n");
    let moments = platform_inertia(q);
    let _ = write!(
        out,
        "  <link name=\"body\">\n    <inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      \
         <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" \
         izz=\"{}\"/>\n    </inertial>\n  </link>\n",
        num(q.body_mass),
        num(moments.x),
        num(moments.y),
        num(moments.z),
    );
    for (i, leg_id) in LegId::ALL.iter().enumerate() {
        let prefix = format!("{}_", leg_id.name());
        urdf_chain(
            &mut out,
            &q.leg,
            &Names(&prefix),
            "body",
            &quad.hip_position(*leg_id),
            q.mounting_yaw[i],
            Some(&q.joint_speed_limit),
        );
    }
    out.push_str("</robot>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_as_the_same_float() {
        for x in [0.1, -2.5e-7, 1.0 / 3.0, 12.0, f64::MIN_POSITIVE] {
            assert_eq!(num(x).parse::<f64>(), Ok(x));
        }
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(f64::INFINITY).parse::<f64>(), Ok(f64::MAX));
        assert_eq!(num(f64::NEG_INFINITY).parse::<f64>(), Ok(-f64::MAX));
    }

    #[test]
    fn every_joint_link_and_actuator_is_written_once() {
        let quad = Quadruped::<f64>::preset().expect("the preset is valid");
        let urdf = quadruped_urdf(&quad);
        let mjcf = quadruped_mjcf(&quad);
        for leg in LegId::ALL {
            for joint in ["hip_yaw", "hip_pitch", "knee"] {
                let name = format!("\"{}_{joint}\"", leg.name());
                assert_eq!(urdf.matches(&format!("<joint name={name}")).count(), 1);
                assert_eq!(mjcf.matches(&format!("<joint name={name}")).count(), 1);
                assert_eq!(mjcf.matches(&format!("<motor name={name}")).count(), 1);
            }
        }
        assert_eq!(urdf.matches("type=\"revolute\"").count(), 12);
        assert_eq!(urdf.matches("<inertial>").count(), 13);
        // The stance keyframe: 7 numbers of the free joint and 12 joint angles.
        let key = mjcf
            .split("qpos=\"")
            .nth(1)
            .and_then(|s| s.split('"').next());
        assert_eq!(key.map(|k| k.split(' ').count()), Some(19));
        let leg = quad.leg();
        assert_eq!(leg_urdf(leg).matches("type=\"revolute\"").count(), 3);
        assert_eq!(leg_mjcf(leg).matches("<motor ").count(), 3);
    }

    #[test]
    fn an_infinite_torque_limit_has_no_actuator_range() {
        let mut params = LegParams::<f64>::paper_default();
        params.torque_limit = Vector3::new(3.0, f64::INFINITY, 5.0);
        let leg = Leg::new(params).expect("valid");
        let mjcf = leg_mjcf(&leg);
        assert_eq!(mjcf.matches("ctrlrange=").count(), 2);
        assert!(mjcf.contains("ctrlrange=\"-3.0 3.0\""));
    }
}
