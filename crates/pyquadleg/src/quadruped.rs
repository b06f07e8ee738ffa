//! `QuadrupedParams` and `Quadruped`: the quadruped of docs/model.md §16 on numpy arrays,
//! W-frame positions (m) and angles (rad), four legs in the order FR, FL, HR, HL.

use leg_dynamics::nalgebra::Vector3;
use leg_dynamics::{BodyPose, KneeBend, LegError, LegId};
use leg_sim::forces::Load;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::args::{float, instance, text};
use crate::arrays::{Rows, array, array_out, matrix_row, vector, vector_row};
use crate::errors::{argument_error, argument_error_text, params_error, value_error};
use crate::leg::Leg;
use crate::params::LegParams;

/// `knee`: a string; its value is read by [`knee_bend`].
pub fn knee<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<&'a str> {
    text("knee", obj)
}

/// `knee`: "preset" or "positive" (q3 ≥ 0, the preset's), or "negative" (q3 ≤ 0).
pub fn knee_bend(name: &str) -> PyResult<KneeBend> {
    match name {
        "preset" => Ok(KneeBend::Positive),
        _ => name.parse().map_err(|_| {
            argument_error(
                "knee",
                format!("is not valid (\"preset\", \"positive\" or \"negative\"), got {name:?}"),
            )
        }),
    }
}

/// A `(3,)` argument that may hold infinities (a limit of "none"): its values are the
/// core's to check.
fn limits3(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    let a = array(name, obj)?;
    let rows = Rows::shaped(name, &a)?;
    if rows.batch {
        return Err(argument_error(name, "must have shape (3,)"));
    }
    Ok(rows.get(0))
}

/// A `(4,)` argument, one value per leg.
fn per_leg(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; 4]> {
    let a = array(name, obj)?;
    let view = a.as_array();
    match (
        view.shape(),
        view.iter().copied().collect::<Vec<f64>>().as_slice(),
    ) {
        ([4], &[a, b, c, d]) => Ok([a, b, c, d]),
        (shape, _) => Err(argument_error(
            name,
            format!(
                "must have shape (4,), one value per leg (FR, FL, HR, HL), got {}",
                tuple(shape)
            ),
        )),
    }
}

/// A shape as Python writes it: `(3,)`, `(4, 2)`.
fn tuple(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", dims.join(", "))
        }
    }
}

/// A `(4, 3)` argument of finite values, one row per leg.
fn four_rows(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<[Vector3<f64>; 4]> {
    let a = array(name, obj)?;
    let rows = Rows::shaped(name, &a)?;
    if !rows.batch || rows.len() != 4 {
        let shape = a.as_array().shape().to_vec();
        return Err(argument_error(
            name,
            format!(
                "must have shape (4, 3), one row per leg (FR, FL, HR, HL), got {}",
                tuple(&shape)
            ),
        ));
    }
    rows.check_finite(name, 0..4)?;
    Ok(core::array::from_fn(|i| rows.get(i)))
}

/// Four vectors as a `(4, 3)` array.
fn four_out<'py>(py: Python<'py>, rows: [Vector3<f64>; 4]) -> PyResult<Bound<'py, PyAny>> {
    array_out(
        py,
        rows.iter().flat_map(|v| vector_row(*v)).collect(),
        3,
        true,
    )
}

/// The body pose from `body_position` (m, in W) and `body_rpy` (rad).
fn pose(position: &Bound<'_, PyAny>, rpy: &Bound<'_, PyAny>) -> PyResult<BodyPose<f64>> {
    Ok(BodyPose::new(
        vector("body_position", position)?,
        vector("body_rpy", rpy)?,
    ))
}

/// A core error about a quadruped field as an `ArgumentError` naming it.
fn field_error(e: &LegError) -> PyErr {
    match *e {
        LegError::InvalidQuadrupedParameter { name, .. }
        | LegError::NonPositiveLength { name, .. }
        | LegError::NonPositiveMass { name, .. } => argument_error_text(name, e.to_string()),
        _ => value_error(e),
    }
}

/// The quadruped's parameters (docs/model.md §16): the leg (a LegParams, with its joint and
/// torque limits), the platform, the legs' mounting yaws (FR, FL, HR, HL), the limits and the
/// nominal stance, SI units and radians. Every keyword is optional and defaults to the
/// preset's; invalid values raise `pyquadleg.ArgumentError` naming the field.
///
/// The legs' limits: `torque_limit`, `joint_lower` and `joint_upper` if given; else the
/// `leg`'s, where it sets them; else the preset's. A `LegParams` that leaves a limit at its
/// default (the paper's leg has none: torque inf, joints ±π) keeps the preset's, so that
/// `QuadrupedParams(leg=LegParams(a3=0.1))` keeps the preset's joint and torque limits; pass
/// `torque_limit=[inf, inf, inf]` for a quadruped without torque limits.
#[pyclass(module = "pyquadleg._pyquadleg", frozen, eq, from_py_object)]
#[derive(Debug, Clone, PartialEq)]
pub struct QuadrupedParams {
    pub inner: leg_dynamics::QuadrupedParams<f64>,
}

/// `QuadrupedParams`' keywords, as its constructor's signature lists them.
const KEYWORDS: &str = "leg, side, thickness, body_mass, mounting_yaw, joint_speed_limit, mu, \
                        normal_min, normal_max, nominal_stance, gravity, torque_limit, \
                        joint_lower, joint_upper";

#[pymethods]
impl QuadrupedParams {
    #[new]
    #[pyo3(signature = (*, leg=None, side=None, thickness=None, body_mass=None, mounting_yaw=None,
                        joint_speed_limit=None, mu=None, normal_min=None, normal_max=None,
                        nominal_stance=None, gravity=None, torque_limit=None, joint_lower=None,
                        joint_upper=None, **unknown),
           text_signature = "(*, leg=None, side=None, thickness=None, body_mass=None, mounting_yaw=None, joint_speed_limit=None, mu=None, normal_min=None, normal_max=None, nominal_stance=None, gravity=None, torque_limit=None, joint_lower=None, joint_upper=None)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        leg: Option<&Bound<'_, PyAny>>,
        side: Option<&Bound<'_, PyAny>>,
        thickness: Option<&Bound<'_, PyAny>>,
        body_mass: Option<&Bound<'_, PyAny>>,
        mounting_yaw: Option<&Bound<'_, PyAny>>,
        joint_speed_limit: Option<&Bound<'_, PyAny>>,
        mu: Option<&Bound<'_, PyAny>>,
        normal_min: Option<&Bound<'_, PyAny>>,
        normal_max: Option<&Bound<'_, PyAny>>,
        nominal_stance: Option<&Bound<'_, PyAny>>,
        gravity: Option<&Bound<'_, PyAny>>,
        torque_limit: Option<&Bound<'_, PyAny>>,
        joint_lower: Option<&Bound<'_, PyAny>>,
        joint_upper: Option<&Bound<'_, PyAny>>,
        unknown: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        // A misspelt keyword is bad input like a bad value: an ArgumentError naming it.
        if let Some((key, _)) = unknown.and_then(|u| u.iter().next()) {
            let key = key.str()?;
            return Err(argument_error(
                key.to_str()?,
                format_args!("is not a keyword of QuadrupedParams (keywords: {KEYWORDS})"),
            ));
        }
        let mut p = leg_dynamics::QuadrupedParams::<f64>::preset();
        if let Some(leg) = leg {
            let given = instance::<LegParams>("leg", "LegParams", leg)?.get().inner;
            // A limit the leg leaves at LegParams' default (none) is the preset's.
            let unset = leg_dynamics::LegParams::<f64>::paper_default();
            let keep = |mine, default, preset| if mine == default { preset } else { mine };
            p.leg = leg_dynamics::LegParams {
                torque_limit: keep(given.torque_limit, unset.torque_limit, p.leg.torque_limit),
                joint_lower: keep(given.joint_lower, unset.joint_lower, p.leg.joint_lower),
                joint_upper: keep(given.joint_upper, unset.joint_upper, p.leg.joint_upper),
                ..given
            };
        }
        for (name, slot, value) in [
            ("torque_limit", &mut p.leg.torque_limit, torque_limit),
            ("joint_lower", &mut p.leg.joint_lower, joint_lower),
            ("joint_upper", &mut p.leg.joint_upper, joint_upper),
        ] {
            if let Some(value) = value {
                *slot = limits3(name, value)?;
            }
        }
        for (name, slot, value) in [
            ("side", &mut p.side, side),
            ("thickness", &mut p.thickness, thickness),
            ("body_mass", &mut p.body_mass, body_mass),
            ("mu", &mut p.mu, mu),
            ("normal_min", &mut p.normal_min, normal_min),
            ("normal_max", &mut p.normal_max, normal_max),
        ] {
            if let Some(value) = value {
                *slot = float(name, value)?;
            }
        }
        if let Some(yaw) = mounting_yaw {
            p.mounting_yaw = per_leg("mounting_yaw", yaw)?;
        }
        for (name, slot, value) in [
            (
                "joint_speed_limit",
                &mut p.joint_speed_limit,
                joint_speed_limit,
            ),
            ("nominal_stance", &mut p.nominal_stance, nominal_stance),
            ("gravity", &mut p.gravity, gravity),
        ] {
            if let Some(value) = value {
                *slot = limits3(name, value)?;
            }
        }
        // The leg's fields are named under `leg`, the quadruped's by themselves, and a limit
        // given by its keyword by it.
        p.leg.validate().map_err(|e| {
            let keyword = match e {
                LegError::NonPositiveTorqueLimit { .. } => torque_limit.map(|_| "torque_limit"),
                LegError::InvalidJointLimits { upper, .. } => match (joint_lower, joint_upper) {
                    (Some(_), Some(_)) if upper.is_nan() => Some("joint_upper"),
                    (Some(_), _) => Some("joint_lower"),
                    (None, Some(_)) => Some("joint_upper"),
                    (None, None) => None,
                },
                _ => None,
            };
            keyword.map_or_else(
                || params_error(&e, "leg"),
                |k| argument_error_text(k, format!("{k}: {e}")),
            )
        })?;
        p.validate().map_err(|e| field_error(&e))?;
        Ok(Self { inner: p })
    }

    /// The preset of docs/model.md §16.
    #[staticmethod]
    fn preset() -> Self {
        Self {
            inner: leg_dynamics::QuadrupedParams::preset(),
        }
    }

    /// The leg's parameters, with the quadruped's joint and torque limits.
    #[getter]
    fn leg(&self) -> LegParams {
        LegParams {
            inner: self.inner.leg,
        }
    }

    /// Side of the square platform (m).
    #[getter]
    fn side(&self) -> f64 {
        self.inner.side
    }

    /// Thickness of the platform (m).
    #[getter]
    fn thickness(&self) -> f64 {
        self.inner.thickness
    }

    /// Body mass (kg).
    #[getter]
    fn body_mass(&self) -> f64 {
        self.inner.body_mass
    }

    /// Mounting yaw of each leg, FR, FL, HR, HL (rad).
    #[getter]
    fn mounting_yaw(&self) -> (f64, f64, f64, f64) {
        let [a, b, c, d] = self.inner.mounting_yaw;
        (a, b, c, d)
    }

    /// Joint speed limit per joint (rad/s).
    #[getter]
    fn joint_speed_limit(&self) -> (f64, f64, f64) {
        let v = self.inner.joint_speed_limit;
        (v.x, v.y, v.z)
    }

    /// Foot–ground friction coefficient.
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu
    }

    /// Least normal force of a stance foot (N).
    #[getter]
    fn normal_min(&self) -> f64 {
        self.inner.normal_min
    }

    /// Largest normal force of a stance foot (N).
    #[getter]
    fn normal_max(&self) -> f64 {
        self.inner.normal_max
    }

    /// Joint angles of the nominal stance (rad).
    #[getter]
    fn nominal_stance(&self) -> (f64, f64, f64) {
        let v = self.inner.nominal_stance;
        (v.x, v.y, v.z)
    }

    /// Gravity in W (m/s²).
    #[getter]
    fn gravity(&self) -> (f64, f64, f64) {
        let v = self.inner.gravity;
        (v.x, v.y, v.z)
    }

    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        let kw = PyDict::new(py);
        kw.set_item("leg", self.leg())?;
        kw.set_item("side", self.side())?;
        kw.set_item("thickness", self.thickness())?;
        kw.set_item("body_mass", self.body_mass())?;
        kw.set_item("mounting_yaw", self.mounting_yaw())?;
        kw.set_item("joint_speed_limit", self.joint_speed_limit())?;
        kw.set_item("mu", self.mu())?;
        kw.set_item("normal_min", self.normal_min())?;
        kw.set_item("normal_max", self.normal_max())?;
        kw.set_item("nominal_stance", self.nominal_stance())?;
        kw.set_item("gravity", self.gravity())?;
        // The limits by name too: a leg's default limits would otherwise become the preset's.
        let l = &self.inner.leg;
        kw.set_item("torque_limit", vector_row(l.torque_limit))?;
        kw.set_item("joint_lower", vector_row(l.joint_lower))?;
        kw.set_item("joint_upper", vector_row(l.joint_upper))?;
        Ok((PyTuple::empty(py), kw))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let (_, kw) = self.__getnewargs_ex__(py)?;
        let fields: Vec<String> = kw
            .iter()
            .map(|(k, v)| Ok(format!("{k}={}", v.repr()?)))
            .collect::<PyResult<_>>()?;
        Ok(format!("QuadrupedParams({})", fields.join(", ")))
    }
}

/// A quadruped (docs/model.md §16): four legs of `QuadrupedParams.leg` at the corners of
/// the platform. Positions in W (m, z toward the ground), body orientation as (roll, pitch,
/// yaw) (rad) with R_WB = Rz(yaw) Ry(pitch) Rx(roll); legs in the order FR, FL, HR, HL.
#[pyclass(module = "pyquadleg._pyquadleg", frozen, eq)]
#[derive(Debug, PartialEq)]
pub struct Quadruped {
    pub(crate) inner: leg_dynamics::Quadruped<f64>,
}

#[pymethods]
impl Quadruped {
    #[new]
    fn new(params: &Bound<'_, PyAny>) -> PyResult<Self> {
        let params = instance::<QuadrupedParams>("params", "QuadrupedParams", params)?.get();
        Ok(Self {
            inner: leg_dynamics::Quadruped::new(params.inner)
                .map_err(|e| params_error(&e, "params"))?,
        })
    }

    fn __getnewargs__(&self) -> (QuadrupedParams,) {
        (self.params(),)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Quadruped({})",
            self.params().into_pyobject(py)?.repr()?
        ))
    }

    /// The parameters.
    #[getter]
    fn params(&self) -> QuadrupedParams {
        QuadrupedParams {
            inner: *self.inner.params(),
        }
    }

    /// The leg (the same for all four), with the gravity of a level body.
    #[getter]
    fn leg(&self) -> Leg {
        Leg {
            inner: *self.inner.leg(),
        }
    }

    /// The leg names in the order of every (4, 3) array: ("FR", "FL", "HR", "HL").
    #[staticmethod]
    fn leg_names() -> (&'static str, &'static str, &'static str, &'static str) {
        let [a, b, c, d] = LegId::ALL.map(LegId::name);
        (a, b, c, d)
    }

    /// The hips in the body frame B (m): (4, 3).
    fn hip_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        four_out(py, self.inner.hip_positions())
    }

    /// The feet of the nominal stance in W (m) for the body pose: (4, 3).
    fn nominal_feet<'py>(
        &self,
        py: Python<'py>,
        body_position: &Bound<'py, PyAny>,
        body_rpy: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pose = pose(body_position, body_rpy)?;
        four_out(py, self.inner.nominal_feet(&pose))
    }

    /// The feet in W (m) at joint angles `q` (rad, (4, 3)) for the body pose: (4, 3).
    fn feet_in_world<'py>(
        &self,
        py: Python<'py>,
        body_position: &Bound<'py, PyAny>,
        body_rpy: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pose = pose(body_position, body_rpy)?;
        let q = four_rows("q", q)?;
        let mut out = [Vector3::zeros(); 4];
        for ((leg, q), o) in LegId::ALL.into_iter().zip(&q).zip(&mut out) {
            *o = self.inner.foot_in_world(leg, &pose, q);
        }
        four_out(py, out)
    }

    /// Gravity in the hip frame (m/s²) for the body orientation `body_rpy` (rad): of each
    /// leg, (4, 3), or of the leg `leg` ("FR", "FL", "HR" or "HL"), (3,).
    #[pyo3(signature = (body_rpy, leg=None))]
    fn gravity_in_hip<'py>(
        &self,
        py: Python<'py>,
        body_rpy: &Bound<'py, PyAny>,
        leg: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let pose = BodyPose::new(Vector3::zeros(), vector("body_rpy", body_rpy)?);
        match leg {
            Some(leg) => {
                let leg = crate::workspace::leg_id(crate::workspace::leg_name(leg)?)?;
                let g = self.inner.gravity_in_hip(leg, &pose);
                array_out(py, vector_row(g).to_vec(), 3, false)
            }
            None => four_out(
                py,
                LegId::ALL.map(|leg| self.inner.gravity_in_hip(leg, &pose)),
            ),
        }
    }

    /// Deprecated: `gravity_in_hip(body_rpy)`, the core's name.
    fn gravity_in_hips<'py>(
        &self,
        py: Python<'py>,
        body_rpy: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        crate::deprecated::warn(py, "Quadruped.gravity_in_hips", "Quadruped.gravity_in_hip")?;
        self.gravity_in_hip(py, body_rpy, None)
    }

    /// Hip `leg`'s position in the body frame B (m): (3,).
    fn hip_position<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::workspace::leg_name)] leg: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let p = self.inner.hip_position(crate::workspace::leg_id(leg)?);
        array_out(py, vector_row(p).to_vec(), 3, false)
    }

    /// R_BH = Rz(ψ) of leg `leg` (B ← H): p_B = h + R_BH p_H; (3, 3).
    fn mounting_rotation<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::workspace::leg_name)] leg: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let r = self.inner.mounting_rotation(crate::workspace::leg_id(leg)?);
        array_out(py, matrix_row(*r.matrix()).to_vec(), 9, false)
    }

    /// R_HB = Rz(ψ)ᵀ of leg `leg` (H ← B): p_H = R_HB (p_B − h); (3, 3).
    fn hip_rotation<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::workspace::leg_name)] leg: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let r = self.inner.hip_rotation(crate::workspace::leg_id(leg)?);
        array_out(py, matrix_row(*r.matrix()).to_vec(), 9, false)
    }

    /// The point `foot` (m, (3,), in W) in leg `leg`'s hip frame H for the body pose (m):
    /// (3,).
    fn foot_in_hip<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::workspace::leg_name)] leg: &str,
        body_position: &Bound<'py, PyAny>,
        body_rpy: &Bound<'py, PyAny>,
        foot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let leg = crate::workspace::leg_id(leg)?;
        let pose = pose(body_position, body_rpy)?;
        let p = self.inner.foot_in_hip(leg, &pose, &vector("foot", foot)?);
        array_out(py, vector_row(p).to_vec(), 3, false)
    }

    /// Leg `leg`'s foot in W (m) at joint angles `q` (rad, (3,)) for the body pose: (3,).
    fn foot_in_world<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::workspace::leg_name)] leg: &str,
        body_position: &Bound<'py, PyAny>,
        body_rpy: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let leg = crate::workspace::leg_id(leg)?;
        let pose = pose(body_position, body_rpy)?;
        let p = self.inner.foot_in_world(leg, &pose, &vector("q", q)?);
        array_out(py, vector_row(p).to_vec(), 3, false)
    }

    /// Leg `leg` under the body orientation `body_rpy` (rad): the quadruped's leg with the
    /// gravity `gravity_in_hip(body_rpy, leg)`, for its dynamics with the hip held.
    fn leg_under(
        &self,
        #[pyo3(from_py_with = crate::workspace::leg_name)] leg: &str,
        body_rpy: &Bound<'_, PyAny>,
    ) -> PyResult<Leg> {
        let leg = crate::workspace::leg_id(leg)?;
        let pose = BodyPose::new(Vector3::zeros(), vector("body_rpy", body_rpy)?);
        let inner = self
            .inner
            .leg_under(leg, &pose)
            .map_err(|e| crate::errors::leg_error(&e, "body_rpy"))?;
        Ok(Leg { inner })
    }

    /// How leg `leg` at joint angles `q` (rad, (3,)) stands with the platform and the ground
    /// under the body pose (docs/model.md §16): a dict of `platform` (whether link 2 or 3
    /// enters the platform), `knee_clearance` (the knee's height above the ground, m; < 0
    /// is interference) and `clear` (neither).
    fn interference<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::workspace::leg_name)] leg: &str,
        body_position: &Bound<'py, PyAny>,
        body_rpy: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let leg = crate::workspace::leg_id(leg)?;
        let pose = pose(body_position, body_rpy)?;
        let i = self.inner.interference(leg, &pose, &vector("q", q)?);
        let out = PyDict::new(py);
        out.set_item("platform", i.platform)?;
        out.set_item("knee_clearance", i.knee_clearance)?;
        out.set_item("clear", i.is_clear())?;
        Ok(out)
    }

    /// Height of the platform's lowest corner above the ground (m; positive: above) for the
    /// body pose.
    fn platform_clearance(
        &self,
        body_position: &Bound<'_, PyAny>,
        body_rpy: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        Ok(self
            .inner
            .platform_clearance(&pose(body_position, body_rpy)?))
    }

    /// The least distance (m) between adjacent feet (FR–FL, FR–HR, FL–HL, HR–HL) of the four
    /// feet `feet` (m, (4, 3), any one frame), and that pair's names: `(distance, (a, b))`.
    fn adjacent_feet_distance(
        &self,
        feet: &Bound<'_, PyAny>,
    ) -> PyResult<(f64, (&'static str, &'static str))> {
        let feet = four_rows("feet", feet)?;
        let (d, (a, b)) = self.inner.adjacent_feet_distance(&feet);
        Ok((d, (a.name(), b.name())))
    }

    /// Joint angles (rad, (4, 3)) that put the feet at `feet` (m, (4, 3), in W) for the body
    /// pose, within the joint limits. `knee`: "preset" or "positive" (q3 ≥ 0), "negative".
    /// An error names the leg and the joint (or that the foot is out of reach).
    #[pyo3(signature = (body_position, body_rpy, feet, knee="preset"))]
    fn stance_ik<'py>(
        &self,
        py: Python<'py>,
        body_position: &Bound<'py, PyAny>,
        body_rpy: &Bound<'py, PyAny>,
        feet: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = knee)] knee: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let knee = knee_bend(knee)?;
        let pose = pose(body_position, body_rpy)?;
        let feet = four_rows("feet", feet)?;
        let q = self
            .inner
            .stance_ik(&pose, &feet, knee)
            .map_err(|e| argument_error("feet", format_args!("cannot be reached: {e}")))?;
        four_out(py, q)
    }

    /// The ground forces (N, W) that hold the robot with its body at the pose and its feet
    /// at `feet` (m, (4, 3), W; a swing foot's row places its leg), `stance` saying which
    /// feet are down (FR, FL, HR, HL), with an extra force `load` (N, W) at the centre of
    /// mass beside the weight and a `moment` (N m, W) about it, of least Σ‖F‖² within every
    /// foot's torque limits, normal force bounds and friction (docs/model.md §18). `cone`:
    /// "exact" (the second-order cone) or "pyramid" (the inscribed pyramid of `faces` faces,
    /// 4 if None; `faces` with the exact cone is refused). Angles from stance
    /// inverse kinematics (the preset's knee); a foot out of reach or beyond a joint limit
    /// raises an ArgumentError naming `feet`, the leg and the joint.
    #[pyo3(signature = (body_position, body_rpy, feet, stance=[true; 4], load=None, cone="exact", faces=None, moment=None),
           text_signature = "(self, body_position, body_rpy, feet, stance=(True, True, True, True), load=(0.0, 0.0, 0.0), cone='exact', faces=None, moment=(0.0, 0.0, 0.0))")]
    #[allow(clippy::too_many_arguments)]
    fn distribute_forces(
        &self,
        py: Python<'_>,
        body_position: &Bound<'_, PyAny>,
        body_rpy: &Bound<'_, PyAny>,
        feet: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::forces::stance)] stance: [bool; 4],
        load: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = crate::forces::cone)] cone: &str,
        #[pyo3(from_py_with = crate::forces::optional_faces)] faces: Option<usize>,
        moment: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::forces::ForceDistribution> {
        let (pose, feet, load, cone) =
            self.force_args(body_position, body_rpy, feet, (load, moment), cone, faces)?;
        crate::forces::distribute(py, &self.inner, &pose, &feet, stance, load, cone)
    }

    /// The load margin of the stance (docs/model.md §18): the largest factor λ ≥ 0 by which
    /// the weight plus `load` could grow and still be held, `(λ, binding)` with the
    /// constraints binding at λ as `(leg, constraint)` pairs; `(None, [])` when no scale can
    /// be held (the centre of mass outside the support polygon, a normal-force floor that
    /// cannot be met). Arguments as `distribute_forces`. leg-sim's `forces::margin_stance`.
    #[pyo3(signature = (body_position, body_rpy, feet, stance=[true; 4], load=None, cone="exact", faces=None, moment=None),
           text_signature = "(self, body_position, body_rpy, feet, stance=(True, True, True, True), load=(0.0, 0.0, 0.0), cone='exact', faces=None, moment=(0.0, 0.0, 0.0))")]
    #[allow(clippy::too_many_arguments)]
    fn margin_stance(
        &self,
        py: Python<'_>,
        body_position: &Bound<'_, PyAny>,
        body_rpy: &Bound<'_, PyAny>,
        feet: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::forces::stance)] stance: [bool; 4],
        load: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = crate::forces::cone)] cone: &str,
        #[pyo3(from_py_with = crate::forces::optional_faces)] faces: Option<usize>,
        moment: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::forces::Margin> {
        let (pose, feet, load, cone) =
            self.force_args(body_position, body_rpy, feet, (load, moment), cone, faces)?;
        crate::forces::margin(py, &self.inner, &pose, &feet, stance, load, cone)
    }

    /// Deprecated: `margin_stance` (the name of leg-sim's function; its `load_margin` is the
    /// margin of a bare problem). Warns with DeprecationWarning.
    #[pyo3(signature = (body_position, body_rpy, feet, stance=[true; 4], load=None, cone="exact", faces=None, moment=None),
           text_signature = "(self, body_position, body_rpy, feet, stance=(True, True, True, True), load=(0.0, 0.0, 0.0), cone='exact', faces=None, moment=(0.0, 0.0, 0.0))")]
    #[allow(clippy::too_many_arguments)]
    fn load_margin(
        &self,
        py: Python<'_>,
        body_position: &Bound<'_, PyAny>,
        body_rpy: &Bound<'_, PyAny>,
        feet: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::forces::stance)] stance: [bool; 4],
        load: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = crate::forces::cone)] cone: &str,
        #[pyo3(from_py_with = crate::forces::optional_faces)] faces: Option<usize>,
        moment: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::forces::Margin> {
        crate::deprecated::warn(py, "Quadruped.load_margin", "Quadruped.margin_stance")?;
        self.margin_stance(
            py,
            body_position,
            body_rpy,
            feet,
            stance,
            load,
            cone,
            faces,
            moment,
        )
    }

    /// The robot's kinematic workspace (Fig. 3, docs/model.md §19): the level body's
    /// positions (m, W) on the grid from `lower` to `upper` with `counts` points per axis
    /// (x fastest), at each yaw of `yaws` (rad), at which all four legs reach their feet,
    /// fixed on the ground at the nominal stance of the nominal pose, within their joint
    /// limits and clear of the platform and the ground. leg-sim's
    /// `kinematic::robot_workspace`.
    #[pyo3(signature = (lower, upper, counts, yaws=None),
           text_signature = "(self, lower, upper, counts, yaws=(0.0,))")]
    fn robot_workspace(
        &self,
        py: Python<'_>,
        lower: &Bound<'_, PyAny>,
        upper: &Bound<'_, PyAny>,
        counts: &Bound<'_, PyAny>,
        yaws: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::workspace::Workspace> {
        let grid = crate::workspace::grid(lower, upper, counts)?;
        let yaws = match yaws {
            Some(y) => crate::workspace::yaws(y, &grid)?,
            None => vec![0.0],
        };
        crate::workspace::robot(py, &self.inner, &grid, &yaws)
    }

    /// Deprecated: `robot_workspace` (the name of leg-sim's function). Warns with
    /// DeprecationWarning.
    #[pyo3(signature = (lower, upper, counts, yaws=None),
           text_signature = "(self, lower, upper, counts, yaws=(0.0,))")]
    fn kinematic_workspace(
        &self,
        py: Python<'_>,
        lower: &Bound<'_, PyAny>,
        upper: &Bound<'_, PyAny>,
        counts: &Bound<'_, PyAny>,
        yaws: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::workspace::Workspace> {
        crate::deprecated::warn(
            py,
            "Quadruped.kinematic_workspace",
            "Quadruped.robot_workspace",
        )?;
        self.robot_workspace(py, lower, upper, counts, yaws)
    }

    /// Leg `leg`'s kinematic workspace (docs/model.md §19): the foot positions (m, in the
    /// leg's hip frame H) on the grid that it reaches within its joint limits, the body in
    /// the nominal pose and the other feet at the nominal stance, clear of the platform, the
    /// ground and the other feet, with a foot speed of 0.3 m/s and an acceleration of
    /// 3 m/s² in every direction.
    #[pyo3(signature = (lower, upper, counts, leg="FR"))]
    fn leg_workspace(
        &self,
        py: Python<'_>,
        lower: &Bound<'_, PyAny>,
        upper: &Bound<'_, PyAny>,
        counts: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::workspace::leg_name)] leg: &str,
    ) -> PyResult<crate::workspace::Workspace> {
        let grid = crate::workspace::grid(lower, upper, counts)?;
        let leg = crate::workspace::leg_id(leg)?;
        crate::workspace::leg(py, &self.inner, leg, &grid)
    }

    /// The static workspace (Fig. 4, docs/model.md §19): per level body position (m, W) on
    /// the grid, for all four feet and each tripod, whether they hold the robot's actual
    /// weight and the interval of factors on it they hold (least factor to load margin),
    /// the feet on the ground at the nominal stance of the nominal pose. `cone` and `faces`
    /// as `distribute_forces`.
    #[pyo3(signature = (lower, upper, counts, cone="exact", faces=None))]
    fn static_workspace(
        &self,
        py: Python<'_>,
        lower: &Bound<'_, PyAny>,
        upper: &Bound<'_, PyAny>,
        counts: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::forces::cone)] cone: &str,
        #[pyo3(from_py_with = crate::forces::optional_faces)] faces: Option<usize>,
    ) -> PyResult<crate::workspace::StaticWorkspace> {
        let grid = crate::workspace::grid(lower, upper, counts)?;
        crate::workspace::static_ws(py, &self.inner, grid, cone, faces)
    }
}

impl Quadruped {
    /// The arguments shared by `distribute_forces` and `margin_stance`, converted.
    fn force_args(
        &self,
        body_position: &Bound<'_, PyAny>,
        body_rpy: &Bound<'_, PyAny>,
        feet: &Bound<'_, PyAny>,
        (load, moment): (Option<&Bound<'_, PyAny>>, Option<&Bound<'_, PyAny>>),
        cone: &str,
        faces: Option<usize>,
    ) -> PyResult<crate::forces::StanceArgs> {
        let pose = pose(body_position, body_rpy)?;
        let feet = four_rows("feet", feet)?;
        let optional = |name, v: Option<&Bound<'_, PyAny>>| {
            v.map_or(Ok(Vector3::zeros()), |v| vector(name, v))
        };
        let load = Load {
            force: optional("load", load)?,
            moment: optional("moment", moment)?,
        };
        let cone = crate::forces::cone_model(cone, faces)?;
        Ok((pose, feet, load, cone))
    }
}
