//! What [`crate::Leg::new`] proves of a leg's dynamics before accepting it, for every
//! configuration `q` (`docs/model.md` §6, "Valid legs"), by the bounds of
//! [`DynamicsBounds`]:
//!
//! 1. D(q) is positive definite, with a condition number `κ(D) = λ_max/λ_min` of at most
//!    [`max_condition`] `= 1/(256 ε)` (3.3·10⁴ in `f32`, 1.8·10¹³ in `f64`), so that the
//!    solve of forward dynamics keeps at least 8 bits;
//! 2. D's eigenvalues, and so its entries, are at most [`MAX_INERTIA`] = 10⁶ kg m², and at
//!    least [`MIN_INERTIA`] = 10⁻¹² kg m²;
//! 3. `|C(q, q̇) q̇|_∞ ≤ K_C |q̇|²_∞` with `K_C ≤` [`MAX_CORIOLIS`] = 10⁶ N m s², so within
//!    10¹⁰ N m (the magnitude MuJoCo treats as divergence) for joint speeds up to 100 rad/s;
//! 4. every component of G(q) is at most [`MAX_GRAVITY_TORQUE`] = 10⁸ N m;
//! 5. joint friction `|τ_f,j| ≤ b_j |q̇_j| + f_c,j` stays within 2·10⁸ N m up to 100 rad/s:
//!    viscous coefficients of at most [`MAX_VISCOUS`] = 10⁶ N m s/rad and Coulomb torques of
//!    at most [`MAX_COULOMB_TORQUE`] = 10⁸ N m.
//!
//! The bounds are closed forms, from D's structure (yaw decoupled from a 2×2 pitch block
//! that depends on q3 alone), with `ρ3 = a2 c2 + r3 c23` and `|ρ3| ≤ a2 + r3`:
//!
//! - `D11 = d11_0 + α2 c2² + α3 c23² + m3 ρ3²` lies in
//!   `[d11_0 + min(α2, 0) + min(α3, 0), d11_0 + max(α2, 0) + max(α3, 0) + m3 (a2 + r3)²]`;
//! - the pitch block's determinant `Δ(c3) = (d22_0 + 2 h0 c3) d33 − (d23_0 + h0 c3)²` is
//!   concave in `c3`, so its least value over `c3 ∈ [−1, 1]` is `min(Δ(1), Δ(−1))`; with
//!   `d33 > 0` the block is then positive definite, its least eigenvalue at least
//!   `Δ / trace` and its largest at most `trace ≤ d22_0 + 2|h0| + d33`;
//! - every derivative `∂D_ij/∂q_k` is at most `B = |α2| + |α3| + 2 m3 (a2 + r3)²` in
//!   magnitude (those of D11 by its terms; `|∂D22/∂q3| = 2|h0| sin q3` with
//!   `h0 = m3 a2 r3 ≤ m3 (a2 + r3)²`, and `|∂D23/∂q3|` half that), so each Christoffel
//!   symbol is at most `3B/2` and, summing over the nine `q̇_j q̇_k`, `K_C = 27B/2`;
//! - `|Gᵢ| ≤ |g|₁ (m1 + m2 + m3)(d1 + a2 + a3)`: every centre of mass is within the leg's
//!   length of every joint axis.
//!
//! The bounds hold for all q, so a leg whose true κ is near the limit may be refused by its
//! bound; for the paper's leg the bound is tight (κ ≤ 72 by the bound, 71.6 sampled). They
//! are computed in `T`: the pitch determinant's rounding is a few ε of `λ_max` in absolute
//! terms, which the κ limit keeps below 1 % of `λ_min`.

use crate::error::LegError;
use crate::leg::{Coefficients, Leg};
use crate::params::LegParams;
use crate::scalar::{Real, lit};

/// The largest accepted bound on D's eigenvalues, and so on its entries (kg m²).
pub const MAX_INERTIA: f64 = 1e6;

/// The smallest accepted lower bound on D's eigenvalues (kg m²): a gram at a millimetre is
/// 10⁻⁹. With it, forward dynamics is finite in `f32` too for torques up to 10¹⁰ N m.
pub const MIN_INERTIA: f64 = 1e-12;

/// The largest accepted Coriolis coefficient `K_C` (N m s²).
pub const MAX_CORIOLIS: f64 = 1e6;

/// The largest accepted bound on any component of G(q) (N m).
pub const MAX_GRAVITY_TORQUE: f64 = 1e8;

/// The largest torque limit of a force polytope's torque box (N m), as large as any G(q)
/// ([`MAX_GRAVITY_TORQUE`]): far beyond any actuator, and small enough that the vertices
/// `J⁻ᵀ (G ± τ)` stay finite (a limit of 10³⁰⁸ overflows to ∞ − ∞ = NaN).
pub const MAX_TORQUE_BOX: f64 = MAX_GRAVITY_TORQUE;

/// The largest accepted viscous friction coefficient of any joint (N m s/rad).
pub const MAX_VISCOUS: f64 = 1e6;

/// The largest accepted Coulomb friction torque of any joint (N m).
pub const MAX_COULOMB_TORQUE: f64 = 1e8;

/// The largest accepted bound on D's condition number for the scalar `T`: `1/(256 ε)`.
pub fn max_condition<T: Real>() -> T {
    lit::<T>(1.0 / 256.0) / T::default_epsilon()
}

/// Bounds of a leg's dynamics over every configuration and velocity (see the module
/// documentation for their closed forms): for all q and q̇,
/// `λ_min ≤ eig(D(q)) ≤ λ_max` (kg m²), `|C(q, q̇) q̇|_∞ ≤ coriolis · |q̇|²_∞` (N m) and
/// `|G(q)|_∞ ≤ gravity` (N m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsBounds<T> {
    /// A lower bound of D's least eigenvalue (kg m²): of the yaw entry and the pitch block.
    pub lambda_min: T,
    /// An upper bound of D's largest eigenvalue (kg m²).
    pub lambda_max: T,
    /// `K_C` (N m s²).
    pub coriolis: T,
    /// A bound of `|G(q)|_∞` (N m).
    pub gravity: T,
    /// The lower bound of the yaw entry D11 alone (kg m²).
    yaw_min: T,
    /// The lower bound of the pitch block's least eigenvalue alone (kg m²).
    pitch_min: T,
}

impl<T: Real> DynamicsBounds<T> {
    /// The bound `λ_max / λ_min` of D's condition number.
    pub fn condition(&self) -> T {
        self.lambda_max / self.lambda_min
    }

    fn of(p: &LegParams<T>, k: &Coefficients<T>) -> Self {
        let zero = T::zero();
        let two = lit::<T>(2.0);
        let min = |a: T, b: T| if a < b { a } else { b };
        let max = |a: T, b: T| if a > b { a } else { b };
        let reach = p.a2 + p.r3;
        let m3_reach2 = k.m3 * reach * reach;
        let yaw_min = k.d11_0 + min(k.alpha2, zero) + min(k.alpha3, zero);
        let yaw_max = k.d11_0 + max(k.alpha2, zero) + max(k.alpha3, zero) + m3_reach2;
        // Δ at c3 = ±1, where D22 = d22_0 ± 2 h0 and D23 = d23_0 ± h0.
        let det = |h: T| {
            let d22 = k.d22_0 + two * h;
            let d23 = k.d23_0 + h;
            d22 * k.d33 - d23 * d23
        };
        let det_min = min(det(k.h0), det(-k.h0));
        let trace_max = k.d22_0 + two * k.h0.abs() + k.d33;
        // A block that is not positive definite gets a non-positive bound.
        let pitch_min = if k.d33 > zero {
            det_min / trace_max
        } else {
            min(k.d33, det_min)
        };
        let b = k.alpha2.abs() + k.alpha3.abs() + two * m3_reach2;
        let g = p.gravity.x.abs() + p.gravity.y.abs() + p.gravity.z.abs();
        Self {
            lambda_min: min(yaw_min, pitch_min),
            lambda_max: max(yaw_max, trace_max),
            coriolis: lit::<T>(13.5) * b,
            gravity: g * (p.m1 + p.m2 + p.m3) * (p.d1 + p.a2 + p.a3),
            yaw_min,
            pitch_min,
        }
    }
}

impl<T: Real> Leg<T> {
    /// The bounds of this leg's dynamics over every configuration ([`DynamicsBounds`]),
    /// which [`Leg::new`] checked against the limits of [`crate::bounds`].
    pub fn dynamics_bounds(&self) -> DynamicsBounds<T> {
        DynamicsBounds::of(&self.params, &self.k)
    }
}

/// Checks the module's five properties for the validated `p` and its coefficients `k`.
pub(crate) fn check_dynamics<T: Real>(
    p: &LegParams<T>,
    k: &Coefficients<T>,
) -> Result<(), LegError> {
    let bounds = DynamicsBounds::of(p, k);
    if !(bounds.lambda_max <= lit(MAX_INERTIA)) {
        return Err(LegError::DynamicsOutOfRange {
            quantity: "mass matrix eigenvalue (kg m^2)",
            bound: bounds.lambda_max.as_f64(),
            limit: MAX_INERTIA,
            name: largest_inertia_term(p),
        });
    }
    let kappa = max_condition::<T>();
    let conditioned = |lower: T| lower >= lit(MIN_INERTIA) && bounds.lambda_max <= lower * kappa;
    for (block, lower, fields) in [
        (
            "yaw",
            bounds.yaw_min,
            "inertia1, inertia2, inertia3, armature[0]",
        ),
        (
            "pitch",
            bounds.pitch_min,
            "inertia2, inertia3, m2, m3, r2, r3, a2, armature[1], armature[2]",
        ),
    ] {
        if !conditioned(lower) {
            return Err(LegError::IllConditionedMassMatrix {
                block,
                lambda_min: lower.as_f64(),
                lambda_max: bounds.lambda_max.as_f64(),
                limit: kappa.as_f64(),
                fields,
            });
        }
    }
    if !(bounds.coriolis <= lit(MAX_CORIOLIS)) {
        return Err(LegError::DynamicsOutOfRange {
            quantity: "Coriolis coefficient (N m s^2)",
            bound: bounds.coriolis.as_f64(),
            limit: MAX_CORIOLIS,
            name: largest_inertia_term(p),
        });
    }
    if !(bounds.gravity <= lit(MAX_GRAVITY_TORQUE)) {
        // The factor furthest from the paper's scale (9.81 m/s², 1 kg, 0.1 m) is named.
        let heaviest = largest(&[("m1", p.m1), ("m2", p.m2), ("m3", p.m3)]);
        let longest = largest(&[("d1", p.d1), ("a2", p.a2), ("a3", p.a3)]);
        let g = p.gravity.x.abs() + p.gravity.y.abs() + p.gravity.z.abs();
        let candidates = [
            ("gravity", g / lit(9.81)),
            heaviest,
            (longest.0, longest.1 / lit(0.1)),
        ];
        return Err(LegError::DynamicsOutOfRange {
            quantity: "gravity torque (N m)",
            bound: bounds.gravity.as_f64(),
            limit: MAX_GRAVITY_TORQUE,
            name: largest(&candidates).0,
        });
    }
    for (name, coefficients, limit, quantity) in [
        (
            "viscous",
            p.viscous,
            MAX_VISCOUS,
            "viscous friction coefficient (N m s/rad)",
        ),
        (
            "coulomb",
            p.coulomb,
            MAX_COULOMB_TORQUE,
            "Coulomb friction torque (N m)",
        ),
    ] {
        let worst = coefficients.x.max(coefficients.y).max(coefficients.z);
        if !(worst <= lit(limit)) {
            return Err(LegError::DynamicsOutOfRange {
                quantity,
                bound: worst.as_f64(),
                limit,
                name,
            });
        }
    }
    Ok(())
}

/// The `(name, value)` with the largest value (NaN and ∞ win).
fn largest<T: Real>(items: &[(&'static str, T)]) -> (&'static str, T) {
    let mut best = ("", T::zero());
    for &(name, value) in items {
        if !(value <= best.1) || best.0.is_empty() {
            best = (name, value);
        }
    }
    best
}

/// The field behind the largest term of D's bound: an inertia, the armature, or for a
/// mass times a squared length whichever factor is further from 1 (kg, m²).
fn largest_inertia_term<T: Real>(p: &LegParams<T>) -> &'static str {
    let sum = |v: &nalgebra::Vector3<T>| v.x + v.y + v.z;
    let square = |x: T| x * x;
    // A point mass's term m l² is named by its mass or its lever arm, whichever is further
    // from 1 kg at 1 m in the term.
    let mass_or_length = |m: (&'static str, T), l: (&'static str, T)| {
        if m.1 >= square(l.1) { m.0 } else { l.0 }
    };
    let reach = p.a2 + p.r3;
    let terms = [
        ("inertia1", sum(&p.inertia1)),
        ("inertia2", sum(&p.inertia2)),
        ("inertia3", sum(&p.inertia3)),
        ("armature", sum(&p.armature)),
        (
            mass_or_length(("m2", p.m2), ("r2", p.r2)),
            p.m2 * square(p.r2),
        ),
        (
            mass_or_length(
                ("m3", p.m3),
                (if p.a2 >= p.r3 { "a2" } else { "r3" }, reach),
            ),
            p.m3 * square(reach),
        ),
    ];
    largest(&terms).0
}
