//! The validated leg model: parameters plus the constants the closed forms reuse.

use nalgebra::Vector3;

use crate::configuration::Configuration;
use crate::error::LegError;
use crate::params::LegParams;
use crate::scalar::{Real, first_non_finite, lit};

/// Which model of the leg's dynamics (`docs/model.md` §11) a computation uses.
///
/// Its text form, in [`core::str::FromStr`], [`core::fmt::Display`] and serde, is `"full"`
/// or `"simplified"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Model {
    /// `D q̈ + C q̇ + G = u + τ_f + Jᵀ F_e`.
    #[default]
    Full,
    /// The paper's simplification: `D q̈ = u + τ_f + Jᵀ F_e` (C and G dropped; armature and
    /// friction stay).
    Simplified,
}

impl Model {
    /// Both models, full first.
    pub const ALL: [Self; 2] = [Self::Full, Self::Simplified];

    /// `"full"` or `"simplified"`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Full => "full",
            Self::Simplified => "simplified",
        }
    }
}

impl core::fmt::Display for Model {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not `"full"` or `"simplified"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownModel;

impl core::fmt::Display for UnknownModel {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("a model is \"full\" or \"simplified\"")
    }
}

impl core::error::Error for UnknownModel {}

impl core::str::FromStr for Model {
    type Err = UnknownModel;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or(UnknownModel)
    }
}

/// A leg: validated [`LegParams`] and the parameter combinations of the closed-form D, C
/// and G (`docs/model.md` §6–§8), computed once.
///
/// Every quantity at a configuration `q` (rad) is a method of the [`Configuration`] that
/// [`Leg::at`] returns; the methods of the leg that take `q` (`leg.mass_matrix(&q)`) are
/// `leg.at(&q).mass_matrix()`, the same computation at the same cost. Ask several
/// quantities of one configuration to share its sines and cosines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg<T> {
    pub(crate) params: LegParams<T>,
    pub(crate) k: Coefficients<T>,
}

/// Parameter combinations of `docs/model.md` §6, with `ρ3 = a2 c2 + r3 c23`:
/// `D11 = d11_0 + α2 c2² + α3 c23² + m3 ρ3²`, `D22 = d22_0 + 2 h0 c3`,
/// `D23 = d23_0 + h0 c3`, `D33 = d33`.
/// Also the parameters the closed forms read directly, so that the constants of lanes of
/// legs ([`crate::LegLanes`]) are this same type with lanes for scalars and a flag per lane
/// (`M = [bool; N]`) for each flag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Coefficients<T, M = bool> {
    /// `I1zz + I2xx + I3xx + arm1`.
    pub d11_0: T,
    /// `I2zz + m2 r2² − I2xx`.
    pub alpha2: T,
    /// `I3zz − I3xx`.
    pub alpha3: T,
    /// `I2yy + I3yy + m2 r2² + m3 (a2² + r3²) + arm2`.
    pub d22_0: T,
    /// `I3yy + m3 r3²`.
    pub d23_0: T,
    /// `I3yy + m3 r3² + arm3`.
    pub d33: T,
    /// `m3 a2 r3`.
    pub h0: T,
    /// `m2 r2 + m3 a2`: first moment of the links beyond joint 2 along the thigh.
    pub moment_thigh: T,
    /// `m3 r3`: first moment of the shank about the knee.
    pub moment_shank: T,
    /// Potential energy of the configuration-independent heights:
    /// `−g_z (m1 d1/2 + (m2 + m3) d1)`.
    pub potential_0: T,
    /// Whether gravity is along z_H, so that G does not depend on q1.
    pub level_gravity: M,
    /// Whether any Coulomb coefficient is non-zero (skips three `tanh` otherwise).
    pub has_coulomb: M,
    /// `1/ω_s`.
    pub inv_smoothing: T,
    /// `m3`.
    pub m3: T,
    /// `a2`.
    pub a2: T,
    /// `r3`.
    pub r3: T,
    /// Gravity in H (m/s²).
    pub gravity: Vector3<T>,
    /// Viscous friction `b` per joint (N m s/rad).
    pub viscous: Vector3<T>,
    /// Coulomb friction `f_c` per joint (N m).
    pub coulomb: Vector3<T>,
}

impl<T: Real> Leg<T> {
    /// Validates `params`, precomputes the model's constants and checks that the dynamics
    /// they give are sound at every configuration (see [`crate::bounds`]): D positive
    /// definite and well conditioned, D and G within documented magnitudes.
    ///
    /// # Errors
    /// The [`LegError`] of [`LegParams::validate`], or
    /// [`LegError::IllConditionedMassMatrix`] or [`LegError::DynamicsOutOfRange`].
    pub fn new(params: LegParams<T>) -> Result<Self, LegError> {
        params.validate()?;
        let leg = Self::from_validated(params);
        crate::bounds::check_dynamics(&leg.params, &leg.k)?;
        Ok(leg)
    }

    /// The paper's leg, [`LegParams::paper_default`] (whose validity a test checks).
    pub fn paper_default() -> Self {
        Self::from_validated(LegParams::paper_default())
    }

    fn from_validated(params: LegParams<T>) -> Self {
        let p = &params;
        let half = lit::<T>(0.5);
        let k = Coefficients {
            d11_0: p.inertia1.z + p.inertia2.x + p.inertia3.x + p.armature.x,
            alpha2: p.inertia2.z + p.m2 * p.r2 * p.r2 - p.inertia2.x,
            alpha3: p.inertia3.z - p.inertia3.x,
            d22_0: p.inertia2.y
                + p.inertia3.y
                + p.m2 * p.r2 * p.r2
                + p.m3 * (p.a2 * p.a2 + p.r3 * p.r3)
                + p.armature.y,
            d23_0: p.inertia3.y + p.m3 * p.r3 * p.r3,
            d33: p.inertia3.y + p.m3 * p.r3 * p.r3 + p.armature.z,
            h0: p.m3 * p.a2 * p.r3,
            moment_thigh: p.m2 * p.r2 + p.m3 * p.a2,
            moment_shank: p.m3 * p.r3,
            potential_0: -p.gravity.z * (p.m1 * p.d1 * half + (p.m2 + p.m3) * p.d1),
            level_gravity: p.gravity.x == T::zero() && p.gravity.y == T::zero(),
            has_coulomb: p.coulomb.iter().any(|c| *c != T::zero()),
            inv_smoothing: T::one() / p.friction_smoothing,
            m3: p.m3,
            a2: p.a2,
            r3: p.r3,
            gravity: p.gravity,
            viscous: p.viscous,
            coulomb: p.coulomb,
        };
        Self { params, k }
    }

    /// The same leg under the gravity vector `gravity` (m/s², in H): a leg of the
    /// quadruped under a tilted body ([`crate::Quadruped::leg_under`]).
    ///
    /// Only what depends on `g` is checked again: that it is finite, and the bound of G
    /// (`|G|_∞ ≤ |g|₁ (m1 + m2 + m3)(d1 + a2 + a3)`, [`crate::bounds`]); D, C and friction
    /// do not depend on `g`, so their checks in [`Leg::new`] still hold. A rotated `g` of the
    /// same norm can have a larger `|g|₁` (up to √3 times), hence the check.
    ///
    /// # Errors
    /// [`LegError::NonFiniteGravity`] or [`LegError::DynamicsOutOfRange`] for G.
    pub fn with_gravity(&self, gravity: Vector3<T>) -> Result<Self, LegError> {
        if let Some((axis, value)) = first_non_finite(&gravity) {
            return Err(LegError::NonFiniteGravity { axis, value });
        }
        let leg = self.with_gravity_unchecked(gravity);
        crate::bounds::check_dynamics(&leg.params, &leg.k)?;
        Ok(leg)
    }

    /// The same leg under `gravity`, which the caller has shown finite and within the
    /// bounds of [`crate::bounds`].
    pub(crate) fn with_gravity_unchecked(&self, gravity: Vector3<T>) -> Self {
        Self::from_validated(LegParams {
            gravity,
            ..self.params
        })
    }

    /// The parameters this leg was built from.
    pub fn params(&self) -> &LegParams<T> {
        &self.params
    }

    /// The leg at the joint angles `q = (q1, q2, q3)` (rad; hip yaw, hip pitch, knee pitch):
    /// every quantity of the model at `q` from one evaluation of the sines and cosines of
    /// `q` (those of q1 only if a quantity asked of it needs them).
    #[inline]
    pub fn at(&self, q: &Vector3<T>) -> Configuration<'_, T> {
        Configuration::new(self, q)
    }
}
