//! The exported MJCF and URDF read back as the tools read them: a rigid-body tree of frames,
//! joints and inertias, whose foot positions, joint-space mass matrix (`Σ m J_vᵀ J_v +
//! J_ωᵀ I J_ω` plus the armature) and gravity torque (`−Σ m J_vᵀ g`) are computed here from the
//! files alone, by the general method over the tree, and compared with leg-dynamics' closed
//! forms. The joint data (limits, friction, armature, torque and speed limits) and the
//! quadruped's body (its mass, and the inertia of a uniform slab integrated by Gauss
//! quadrature) are read back too. Python's tests load the same files in MuJoCo and Pinocchio;
//! these keep a wrong number in the writer from passing the Rust tests.

use std::collections::HashMap;

use leg_dynamics::nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Unit, Vector3};
use leg_dynamics::{BodyPose, Leg, LegId, LegParams, Quadruped, QuadrupedParams};
use leg_sim::model_files::{leg_mjcf, leg_urdf, quadruped_mjcf, quadruped_urdf};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use roxmltree::{Document, Node};

/// One body of the tree, its frame given in its parent's by a translation and a rotation, then
/// turned by its joint (if any) about `axis` (in the body's frame, through its origin).
#[derive(Debug)]
struct Body {
    name: String,
    parent: Option<usize>,
    translation: Vector3<f64>,
    rotation: Rotation3<f64>,
    joint: Option<(usize, Vector3<f64>)>,
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

/// What a joint carries besides its axis.
#[derive(Debug, Default, Clone)]
struct JointData {
    name: String,
    lower: Option<f64>,
    upper: Option<f64>,
    armature: f64,
    damping: f64,
    friction: f64,
    effort: Option<f64>,
    velocity: Option<f64>,
}

#[derive(Debug, Default)]
struct Tree {
    bodies: Vec<Body>,
    joints: Vec<JointData>,
    /// Named points (a URDF frame link, an MJCF site): body and position in its frame.
    points: HashMap<String, (usize, Vector3<f64>)>,
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace()
        .map(|s| {
            s.parse()
                .unwrap_or_else(|e| panic!("{s:?} is not a number: {e}"))
        })
        .collect()
}

fn vector(node: Node<'_, '_>, key: &str) -> Option<Vector3<f64>> {
    node.attribute(key).map(|s| {
        let v = numbers(s);
        assert_eq!(v.len(), 3, "{key}=\"{s}\" has three numbers");
        Vector3::new(v[0], v[1], v[2])
    })
}

fn number(node: Node<'_, '_>, key: &str) -> Option<f64> {
    node.attribute(key).map(|s| {
        s.parse()
            .unwrap_or_else(|e| panic!("{key}=\"{s}\" is not a number: {e}"))
    })
}

fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(tag))
}

fn axis_rotation(axis: &Vector3<f64>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(*axis), angle)
}

impl Tree {
    /// The URDF's links and joints from its root link (the one no joint has as child).
    fn from_urdf(text: &str) -> Self {
        let doc = Document::parse(text).expect("the URDF is well-formed XML");
        let robot = doc.root_element();
        let links: HashMap<&str, Node<'_, '_>> = robot
            .children()
            .filter(|n| n.has_tag_name("link"))
            .map(|n| (n.attribute("name").expect("a link has a name"), n))
            .collect();
        let joints: Vec<Node<'_, '_>> = robot
            .children()
            .filter(|n| n.has_tag_name("joint"))
            .collect();
        let children: Vec<&str> = joints
            .iter()
            .map(|j| {
                child(*j, "child")
                    .and_then(|c| c.attribute("link"))
                    .expect("child")
            })
            .collect();
        let roots: Vec<&str> = links
            .keys()
            .copied()
            .filter(|l| !children.contains(l))
            .collect();
        assert_eq!(roots.len(), 1, "one root link: {roots:?}");
        let mut tree = Self::default();
        tree.add_urdf_link(&links, &joints, roots[0], None, None);
        tree
    }

    fn add_urdf_link(
        &mut self,
        links: &HashMap<&str, Node<'_, '_>>,
        joints: &[Node<'_, '_>],
        name: &str,
        parent: Option<usize>,
        joint: Option<Node<'_, '_>>,
    ) {
        let link = links[name];
        let (mut translation, mut rotation, mut joint_axis) =
            (Vector3::zeros(), Rotation3::identity(), None);
        if let Some(j) = joint {
            let origin = child(j, "origin").expect("a joint has an origin");
            translation = vector(origin, "xyz").expect("xyz");
            let rpy = vector(origin, "rpy").expect("rpy");
            rotation = Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z);
            match j.attribute("type") {
                Some("revolute") => {
                    let axis = vector(child(j, "axis").expect("axis"), "xyz").expect("xyz");
                    joint_axis = Some((self.joints.len(), axis));
                    self.joints.push(urdf_joint_data(j));
                }
                Some("fixed") => {}
                other => panic!("unexpected joint type {other:?}"),
            }
        }
        let (mass, com, inertia) = match child(link, "inertial") {
            Some(inertial) => {
                let origin = child(inertial, "origin").expect("origin");
                assert_eq!(vector(origin, "rpy"), Some(Vector3::zeros()));
                let i = child(inertial, "inertia").expect("inertia");
                let at = |k: &str| number(i, k).expect("an inertia entry");
                let inertia = Matrix3::new(
                    at("ixx"),
                    at("ixy"),
                    at("ixz"),
                    at("ixy"),
                    at("iyy"),
                    at("iyz"),
                    at("ixz"),
                    at("iyz"),
                    at("izz"),
                );
                let mass = number(child(inertial, "mass").expect("mass"), "value").expect("value");
                (mass, vector(origin, "xyz").expect("xyz"), inertia)
            }
            None => (0.0, Vector3::zeros(), Matrix3::zeros()),
        };
        let index = self.bodies.len();
        self.bodies.push(Body {
            name: name.to_string(),
            parent,
            translation,
            rotation,
            joint: joint_axis,
            mass,
            com,
            inertia,
        });
        self.points
            .insert(name.to_string(), (index, Vector3::zeros()));
        for j in joints {
            let parent_link = child(*j, "parent").and_then(|p| p.attribute("link"));
            if parent_link == Some(name) {
                let link = child(*j, "child")
                    .and_then(|c| c.attribute("link"))
                    .expect("child");
                self.add_urdf_link(links, joints, link, Some(index), Some(*j));
            }
        }
    }

    /// The MJCF's world body, bodies, frames and sites; a free joint is left at its body's
    /// `pos` (the keyframe is checked separately).
    fn from_mjcf(text: &str) -> Self {
        let doc = Document::parse(text).expect("the MJCF is well-formed XML");
        let world = child(doc.root_element(), "worldbody").expect("worldbody");
        let mut tree = Self::default();
        tree.bodies.push(Body {
            name: "world".into(),
            parent: None,
            translation: Vector3::zeros(),
            rotation: Rotation3::identity(),
            joint: None,
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        });
        tree.add_mjcf_children(world, 0);
        tree
    }

    fn add_mjcf_children(&mut self, node: Node<'_, '_>, index: usize) {
        for c in node.children().filter(Node::is_element) {
            match c.tag_name().name() {
                "body" | "frame" => self.add_mjcf_body(c, index),
                "site" => {
                    let name = c.attribute("name").expect("a site has a name");
                    let at = vector(c, "pos").expect("pos");
                    self.points.insert(name.to_string(), (index, at));
                }
                "inertial" => {
                    let body = &mut self.bodies[index];
                    body.mass = number(c, "mass").expect("mass");
                    body.com = vector(c, "pos").expect("pos");
                    body.inertia =
                        Matrix3::from_diagonal(&vector(c, "diaginertia").expect("diaginertia"));
                }
                "joint" => {
                    assert_eq!(c.attribute("type"), Some("hinge"));
                    let axis = vector(c, "axis").expect("axis");
                    assert!(self.bodies[index].joint.is_none(), "one joint per body");
                    self.bodies[index].joint = Some((self.joints.len(), axis));
                    let range = c.attribute("range").map(numbers);
                    self.joints.push(JointData {
                        name: c.attribute("name").expect("name").to_string(),
                        lower: range.as_ref().map(|r| r[0]),
                        upper: range.as_ref().map(|r| r[1]),
                        armature: number(c, "armature").unwrap_or(0.0),
                        damping: number(c, "damping").unwrap_or(0.0),
                        friction: number(c, "frictionloss").unwrap_or(0.0),
                        effort: None,
                        velocity: None,
                    });
                }
                "freejoint" | "geom" => {}
                other => panic!("unexpected element <{other}>"),
            }
        }
    }

    fn add_mjcf_body(&mut self, node: Node<'_, '_>, parent: usize) {
        // MuJoCo's default Euler sequence, `xyz` about the moving axes.
        let rotation = vector(node, "euler").map_or(Rotation3::identity(), |e| {
            axis_rotation(&Vector3::x(), e.x)
                * axis_rotation(&Vector3::y(), e.y)
                * axis_rotation(&Vector3::z(), e.z)
        });
        let index = self.bodies.len();
        self.bodies.push(Body {
            name: node.attribute("name").unwrap_or("").to_string(),
            parent: Some(parent),
            translation: vector(node, "pos").unwrap_or_else(Vector3::zeros),
            rotation,
            joint: None,
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        });
        self.add_mjcf_children(node, index);
    }

    /// Every body's position and rotation in the root's frame at joint angles `q`.
    fn poses(&self, q: &[f64]) -> Vec<(Vector3<f64>, Rotation3<f64>)> {
        assert_eq!(q.len(), self.joints.len());
        let mut poses: Vec<(Vector3<f64>, Rotation3<f64>)> = Vec::new();
        for body in &self.bodies {
            let (p, r) = body
                .parent
                .map_or((Vector3::zeros(), Rotation3::identity()), |i| poses[i]);
            let turn = body.joint.map_or(Rotation3::identity(), |(j, axis)| {
                axis_rotation(&axis, q[j])
            });
            poses.push((p + r * body.translation, r * body.rotation * turn));
        }
        poses
    }

    fn point(&self, name: &str, q: &[f64]) -> Vector3<f64> {
        let (body, at) = self.points[name];
        let (p, r) = self.poses(q)[body];
        p + r * at
    }

    /// The joints between the root and body `b`.
    fn ancestors(&self, mut b: usize) -> Vec<usize> {
        let mut out = Vec::new();
        loop {
            out.push(b);
            match self.bodies[b].parent {
                Some(p) => b = p,
                None => return out,
            }
        }
    }

    /// Linear and angular Jacobians (3×n each) of the point `at` (root frame) on body `b`.
    fn jacobians(
        &self,
        poses: &[(Vector3<f64>, Rotation3<f64>)],
        b: usize,
        at: &Vector3<f64>,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.joints.len();
        let (mut jv, mut jw) = (DMatrix::zeros(3, n), DMatrix::zeros(3, n));
        for a in self.ancestors(b) {
            if let Some((j, axis)) = self.bodies[a].joint {
                let (origin, rotation) = poses[a];
                let w = rotation * axis;
                jv.column_mut(j).copy_from(&w.cross(&(at - origin)));
                jw.column_mut(j).copy_from(&w);
            }
        }
        (jv, jw)
    }

    /// `D(q) = Σ mᵢ J_vᵢᵀ J_vᵢ + J_ωᵢᵀ Rᵢ Iᵢ Rᵢᵀ J_ωᵢ + diag(armature)`.
    fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        let poses = self.poses(q);
        let n = self.joints.len();
        let mut d = DMatrix::from_diagonal(&DVector::from_iterator(
            n,
            self.joints.iter().map(|j| j.armature),
        ));
        for (b, body) in self.bodies.iter().enumerate() {
            let (p, r) = poses[b];
            let (jv, jw) = self.jacobians(&poses, b, &(p + r * body.com));
            let inertia = r.matrix() * body.inertia * r.matrix().transpose();
            let inertia = DMatrix::from_column_slice(3, 3, inertia.as_slice());
            d += jv.transpose() * &jv * body.mass + jw.transpose() * inertia * &jw;
        }
        d
    }

    /// `G(q) = −Σ mᵢ J_vᵢᵀ g` (`g` in the root's frame).
    fn gravity_torque(&self, q: &[f64], g: &Vector3<f64>) -> DVector<f64> {
        let poses = self.poses(q);
        let g = DVector::from_column_slice(g.as_slice());
        let mut out = DVector::zeros(self.joints.len());
        for (b, body) in self.bodies.iter().enumerate() {
            let (p, r) = poses[b];
            let (jv, _) = self.jacobians(&poses, b, &(p + r * body.com));
            out -= jv.transpose() * &g * body.mass;
        }
        out
    }

    fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    fn body(&self, name: &str) -> &Body {
        self.bodies
            .iter()
            .find(|b| b.name == name)
            .unwrap_or_else(|| panic!("no body {name}"))
    }
}

fn urdf_joint_data(j: Node<'_, '_>) -> JointData {
    let limit = child(j, "limit").expect("a revolute joint has a limit");
    let dynamics = child(j, "dynamics").expect("dynamics");
    // The armature is in a comment: "armature (rotor inertia, kg m²): VALUE".
    let armature = j
        .children()
        .filter(Node::is_comment)
        .find_map(|c| {
            c.text()?
                .split_once("):")
                .map(|(_, v)| v.trim().to_string())
        })
        .expect("an armature comment");
    JointData {
        name: j.attribute("name").expect("name").to_string(),
        lower: number(limit, "lower"),
        upper: number(limit, "upper"),
        armature: armature.parse().expect("the armature is a number"),
        damping: number(dynamics, "damping").expect("damping"),
        friction: number(dynamics, "friction").expect("friction"),
        effort: number(limit, "effort"),
        velocity: number(limit, "velocity"),
    }
}

/// A leg with every parameter its own value, tilted gravity, a joint limited on one side and
/// a joint without a torque limit.
fn distinct_leg() -> Leg<f64> {
    Leg::new(LegParams {
        d1: 0.031,
        a2: 0.105,
        a3: 0.127,
        r2: 0.047,
        r3: 0.061,
        m1: 0.23,
        m2: 0.41,
        m3: 0.17,
        inertia1: Vector3::new(2.1e-4, 1.7e-4, 1.3e-4),
        inertia2: Vector3::new(3.0e-5, 4.1e-4, 3.9e-4),
        inertia3: Vector3::new(1.1e-5, 2.3e-4, 2.25e-4),
        gravity: Vector3::new(0.7, -1.3, 9.6),
        armature: Vector3::new(1.1e-4, 2.3e-4, 3.7e-4),
        viscous: Vector3::new(0.011, 0.023, 0.031),
        coulomb: Vector3::new(0.05, 0.07, 0.09),
        torque_limit: Vector3::new(3.1, f64::INFINITY, 4.3),
        joint_lower: Vector3::new(-1.1, -1.6, 0.1),
        joint_upper: Vector3::new(1.2, 1.5, f64::INFINITY),
        ..LegParams::paper_default()
    })
    .expect("the distinct leg is valid")
}

/// A quadruped whose legs, mountings and limits are all different from the preset's.
fn distinct_quadruped() -> Quadruped<f64> {
    let mut leg = *distinct_leg().params();
    leg.joint_upper.z = 2.7;
    leg.torque_limit.y = 9.2;
    Quadruped::new(QuadrupedParams {
        leg,
        side: 0.31,
        thickness: 0.047,
        body_mass: 5.3,
        mounting_yaw: [0.7, -0.8, 2.3, -2.4],
        joint_speed_limit: Vector3::new(5.1, 6.2, 7.3),
        nominal_stance: Vector3::new(0.05, 0.1, 1.5),
        gravity: Vector3::new(0.2, -0.1, 9.8),
        ..QuadrupedParams::preset()
    })
    .expect("the distinct quadruped is valid")
}

/// Joint angles spread over and beyond the limits (a fixed sequence).
fn samples() -> Vec<[f64; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    (0..24)
        .map(|_| [0; 3].map(|_| rng.random_range(-3.0..3.0)))
        .collect()
}

fn assert_close(what: &str, file: &[f64], model: &[f64], tol: f64) {
    let scale = model.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    for (i, (a, b)) in file.iter().zip(model).enumerate() {
        assert!(
            (a - b).abs() <= tol * scale,
            "{what}[{i}]: the file gives {a}, leg-dynamics {b}"
        );
    }
    assert_eq!(file.len(), model.len(), "{what}: sizes");
}

/// The foot, D(q) and G(q) of the file's tree against the leg's closed forms.
fn check_leg_dynamics(tree: &Tree, leg: &Leg<f64>, gravity: &Vector3<f64>) {
    let p = leg.params();
    // The file's gravity: MJCF's `<option>`, URDF's none (the caller's).
    assert_eq!(gravity, &p.gravity);
    for q in samples() {
        let qv = Vector3::from(q);
        assert_close(
            "foot",
            tree.point("foot", &q).as_slice(),
            leg.forward_kinematics(&qv).as_slice(),
            1e-12,
        );
        assert_close(
            "D",
            tree.mass_matrix(&q).as_slice(),
            leg.mass_matrix(&qv).as_slice(),
            1e-12,
        );
        assert_close(
            "G",
            tree.gravity_torque(&q, gravity).as_slice(),
            leg.gravity_torque(&qv).as_slice(),
            1e-12,
        );
    }
    // The links' centres of mass, each where the model puts it.
    let com = leg.at(&Vector3::new(0.3, -0.4, 1.1)).com_positions();
    let poses = tree.poses(&[0.3, -0.4, 1.1]);
    for (i, name) in ["link1", "link2", "link3"].iter().enumerate() {
        let b = tree
            .bodies
            .iter()
            .position(|b| b.name.ends_with(name))
            .expect("link");
        let (at, r) = poses[b];
        assert_close(
            name,
            (at + r * tree.bodies[b].com).as_slice(),
            com[i].as_slice(),
            1e-12,
        );
    }
}

fn check_joint_data(joints: &[JointData], p: &LegParams<f64>, prefix: &str, urdf: bool) {
    for (i, name) in ["hip_yaw", "hip_pitch", "knee"].iter().enumerate() {
        let j = &joints[i];
        assert_eq!(j.name, format!("{prefix}{name}"));
        assert_eq!(j.armature, p.armature[i], "{} armature", j.name);
        assert_eq!(j.damping, p.viscous[i], "{} damping", j.name);
        assert_eq!(j.friction, p.coulomb[i], "{} friction", j.name);
        let (lower, upper) = (p.joint_lower[i], p.joint_upper[i]);
        if urdf {
            // URDF requires both limits and an effort: an infinite one is the largest float.
            let finite = |x: f64| {
                if x.is_finite() {
                    x
                } else {
                    f64::MAX.copysign(x)
                }
            };
            assert_eq!(j.lower, Some(finite(lower)), "{} lower", j.name);
            assert_eq!(j.upper, Some(finite(upper)), "{} upper", j.name);
            assert_eq!(
                j.effort,
                Some(finite(p.torque_limit[i])),
                "{} effort",
                j.name
            );
        } else if lower.is_finite() && upper.is_finite() {
            assert_eq!(
                (j.lower, j.upper),
                (Some(lower), Some(upper)),
                "{} range",
                j.name
            );
        } else {
            // MuJoCo's range is both ends or none.
            assert_eq!((j.lower, j.upper), (None, None), "{} range", j.name);
        }
    }
}

/// The motors of an MJCF: joint name → control range.
fn mjcf_motors(text: &str) -> Vec<(String, Option<[f64; 2]>)> {
    let doc = Document::parse(text).expect("XML");
    let actuator = child(doc.root_element(), "actuator").expect("actuator");
    actuator
        .children()
        .filter(|n| n.has_tag_name("motor"))
        .map(|m| {
            assert_eq!(m.attribute("gear"), Some("1"));
            assert_eq!(m.attribute("name"), m.attribute("joint"));
            let range = m.attribute("ctrlrange").map(numbers).map(|r| [r[0], r[1]]);
            (m.attribute("joint").expect("joint").to_string(), range)
        })
        .collect()
}

fn check_motors(text: &str, p: &LegParams<f64>, prefixes: &[&str]) {
    let motors = mjcf_motors(text);
    assert_eq!(motors.len(), 3 * prefixes.len());
    for (k, (joint, range)) in motors.iter().enumerate() {
        let (prefix, i) = (prefixes[k / 3], k % 3);
        assert_eq!(
            joint,
            &format!("{prefix}{}", ["hip_yaw", "hip_pitch", "knee"][i])
        );
        let limit = p.torque_limit[i];
        let expected = limit.is_finite().then_some([-limit, limit]);
        assert_eq!(range, &expected, "{joint} ctrlrange");
    }
}

fn mjcf_gravity(text: &str) -> Vector3<f64> {
    let doc = Document::parse(text).expect("XML");
    vector(
        child(doc.root_element(), "option").expect("option"),
        "gravity",
    )
    .expect("gravity")
}

/// A leg's file read back: three joints with the leg's data, its mass, and its dynamics
/// under `gravity` (the file's, or the caller's for URDF).
fn check_leg_file(tree: &Tree, leg: &Leg<f64>, gravity: &Vector3<f64>, urdf: bool) {
    let p = leg.params();
    assert_eq!(tree.joints.len(), 3);
    check_leg_dynamics(tree, leg, gravity);
    check_joint_data(&tree.joints, p, "", urdf);
    assert_close("mass", &[tree.total_mass()], &[p.m1 + p.m2 + p.m3], 1e-15);
}

#[test]
fn the_leg_urdf_has_the_legs_kinematics_mass_matrix_and_gravity() {
    let leg = distinct_leg();
    let tree = Tree::from_urdf(&leg_urdf(&leg));
    check_leg_file(&tree, &leg, &leg.params().gravity, true);
    // A leg alone has no speed limit: the largest float.
    assert!(tree.joints.iter().all(|j| j.velocity == Some(f64::MAX)));
}

#[test]
fn the_leg_mjcf_has_the_legs_kinematics_mass_matrix_and_gravity() {
    let leg = distinct_leg();
    let text = leg_mjcf(&leg);
    check_leg_file(&Tree::from_mjcf(&text), &leg, &mjcf_gravity(&text), false);
    check_motors(&text, leg.params(), &[""]);
}

/// Each foot in the body's frame from the file at `q` on every leg, against the quadruped's
/// frames and forward kinematics.
fn check_feet(tree: &Tree, quad: &Quadruped<f64>, base: &Vector3<f64>) {
    for q in samples().into_iter().take(6) {
        let all: Vec<f64> = (0..4).flat_map(|_| q).collect();
        for leg in LegId::ALL {
            let expected = quad.foot_in_world(leg, &BodyPose::level(*base), &Vector3::from(q));
            let name = format!("{}_foot", leg.name());
            assert_close(
                &name,
                tree.point(&name, &all).as_slice(),
                expected.as_slice(),
                1e-12,
            );
        }
    }
}

/// The platform's inertia about its centre by two-point Gauss–Legendre quadrature, exact for
/// the quadratic integrands of a uniform box: `I = m ⟨|r|² 1 − r rᵀ⟩` over the box.
fn slab_inertia(q: &QuadrupedParams<f64>) -> Matrix3<f64> {
    let g = 0.5 / 3.0_f64.sqrt();
    let mut inertia = Matrix3::zeros();
    for sx in [-g, g] {
        for sy in [-g, g] {
            for sz in [-g, g] {
                let r = Vector3::new(sx * q.side, sy * q.side, sz * q.thickness);
                inertia += (Matrix3::identity() * r.norm_squared() - r * r.transpose()) / 8.0;
            }
        }
    }
    inertia * q.body_mass
}

fn check_quadruped_joints(tree: &Tree, quad: &Quadruped<f64>, urdf: bool) {
    let q = quad.params();
    assert_eq!(tree.joints.len(), 12);
    for (k, leg) in LegId::ALL.iter().enumerate() {
        let prefix = format!("{}_", leg.name());
        let joints = &tree.joints[3 * k..3 * k + 3];
        check_joint_data(joints, &q.leg, &prefix, urdf);
        if urdf {
            let speeds: Vec<_> = joints.iter().map(|j| j.velocity).collect();
            let limits: Vec<_> = q.joint_speed_limit.iter().map(|v| Some(*v)).collect();
            assert_eq!(speeds, limits, "{prefix} velocity");
        }
    }
    let p = &q.leg;
    let legs = p.m1 + p.m2 + p.m3;
    assert_close(
        "mass",
        &[tree.total_mass()],
        &[q.body_mass + 4.0 * legs],
        1e-15,
    );
    let body = tree.body("body");
    assert_eq!(body.mass, q.body_mass);
    assert_eq!(body.com, Vector3::zeros());
    assert_close(
        "platform inertia",
        body.inertia.as_slice(),
        slab_inertia(q).as_slice(),
        1e-14,
    );
}

#[test]
fn the_quadruped_urdf_has_its_hips_mountings_legs_and_body() {
    let quad = distinct_quadruped();
    let tree = Tree::from_urdf(&quadruped_urdf(&quad));
    assert_eq!(tree.bodies[0].name, "body");
    check_feet(&tree, &quad, &Vector3::zeros());
    check_quadruped_joints(&tree, &quad, true);
}

#[test]
fn the_quadruped_mjcf_has_its_hips_mountings_legs_body_and_standing_keyframe() {
    let quad = distinct_quadruped();
    let q = quad.params();
    let text = quadruped_mjcf(&quad);
    let tree = Tree::from_mjcf(&text);
    assert_eq!(mjcf_gravity(&text), q.gravity);
    check_quadruped_joints(&tree, &quad, false);
    let prefixes: Vec<String> = LegId::ALL
        .iter()
        .map(|l| format!("{}_", l.name()))
        .collect();
    let prefixes: Vec<&str> = prefixes.iter().map(String::as_str).collect();
    check_motors(&text, &q.leg, &prefixes);

    // The keyframe: the body level at its `pos`, every leg at the nominal stance, every foot
    // on the ground plane z = 0.
    let doc = Document::parse(&text).expect("XML");
    let key = child(
        child(doc.root_element(), "keyframe").expect("keyframe"),
        "key",
    )
    .expect("key");
    assert_eq!(key.attribute("name"), Some("stance"));
    let qpos = numbers(key.attribute("qpos").expect("qpos"));
    assert_eq!(qpos.len(), 7 + 12);
    let base = tree.body("body").translation;
    assert_eq!(&qpos[..7], &[base.x, base.y, base.z, 1.0, 0.0, 0.0, 0.0]);
    check_feet(&tree, &quad, &base);
    for leg in LegId::ALL {
        let name = format!("{}_foot", leg.name());
        let foot = tree.point(&name, &qpos[7..]);
        assert!(
            foot.z.abs() < 1e-12,
            "{name} at z = {} in the stance keyframe",
            foot.z
        );
        for (k, angle) in qpos[7..].iter().enumerate() {
            assert_eq!(*angle, q.nominal_stance[k % 3]);
        }
    }

    // The platform drawn where it is: −t_B ≤ z_B ≤ 0, side L_B.
    let body = doc
        .descendants()
        .find(|n| n.attribute("name") == Some("body"))
        .expect("body");
    let slab = child(body, "geom").expect("the platform's box");
    assert_eq!(
        vector(slab, "size"),
        Some(Vector3::new(0.155, 0.155, 0.0235))
    );
    assert_eq!(vector(slab, "pos"), Some(Vector3::new(0.0, 0.0, -0.0235)));
}
