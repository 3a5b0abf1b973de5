//! Closed-form IK of the 2R planar arm (the lecture's example).
//!
//! Convention (the one the lecture's formulas imply, checked against FK): both
//! joints rotate about `+z`, `θ1` is link 1's angle from the base `x` axis and
//! `θ2` is link 2's angle *relative to link 1*, counter-clockwise positive, so
//!
//! ```text
//! x = L1 cos θ1 + L2 cos(θ1 + θ2),   y = L1 sin θ1 + L2 sin(θ1 + θ2).
//! ```
//!
//! With `r = √(x² + y²)`, `γ = atan2(y, x)`, the elbow's interior angle `β`
//! (law of cosines, `cos β = (L1² + L2² − r²) / (2 L1 L2)`) and the angle `α`
//! between link 1 and the line to the target:
//!
//! - righty (elbow clockwise of the base→target line, `θ2 ∈ [0, π]`):
//!   `θ1 = γ − α`, `θ2 = π − β`;
//! - lefty (the mirror image, `θ2 ∈ [−π, 0]`): `θ1 = γ + α`, `θ2 = −π + β`.
//!
//! Since `θ2 = ±(π − β)` gives `cos θ2 = −cos β`, these agree with the FK above.

use core::f64::consts::PI;

use super::IkError;
#[cfg(not(feature = "std"))]
use crate::math::Float;
use crate::so3::wrap_angle;

/// Relative tolerance (of `L1 + L2`) within which a target on the boundary of
/// the workspace counts as on it, and `acos` arguments are clamped to `[−1, 1]`.
pub const PLANAR_2R_REACH_TOL: f64 = 1e-12;

/// The two solutions of [`planar_2r`], each `[θ1, θ2]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planar2rSolutions {
    /// `θ1 = γ − α`, `θ2 = π − β ∈ [0, π]`.
    pub righty: [f64; 2],
    /// `θ1 = γ + α`, `θ2 = −π + β ∈ [−π, 0]`.
    pub lefty: [f64; 2],
}

/// Both closed-form solutions of the 2R planar arm with link lengths `l1`, `l2`
/// for the tip position `(x, y)`; see the module docs for the convention.
///
/// `θ1` is wrapped into `(−π, π]`. `α` is computed as
/// `atan2(L2 sin β, L1 − L2 cos β)`, which equals the lecture's
/// `acos((L1² + r² − L2²) / (2 L1 r))` but is consistent with the computed `β`,
/// so the tip lands on the base→target line to rounding even where `acos`
/// loses half its digits (near the workspace boundary).
///
/// Boundary cases give defined answers:
/// - fully stretched (`r = L1 + L2`): both solutions are `[γ, 0]`;
/// - folded (`r = |L1 − L2| > 0`): `θ2 = π` (righty) and `−π` (lefty), and
///   `θ1 = γ` if `L1 > L2`, `γ ± π` (the same angle, wrapped) if `L1 < L2`;
/// - target at the origin with `L1 = L2`: every `θ1` works; `θ1 = 0` is returned,
///   with `θ2 = ±π`.
///
/// # Errors
/// [`IkError::InvalidParameter`] for non-positive or non-finite link lengths,
/// [`IkError::NonFiniteTarget`] for a non-finite target, and
/// [`IkError::Unreachable`] when `r ∉ [|L1 − L2|, L1 + L2]` (beyond the relative
/// tolerance [`PLANAR_2R_REACH_TOL`]).
///
/// ```
/// use symdyn_runtime::ik::planar_2r;
/// let s = planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
/// // Righty: link 1 along x, link 2 along y.
/// assert!(s.righty[0].abs() < 1e-15 && (s.righty[1] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// assert!((s.lefty[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// assert!(planar_2r(1.0, 1.0, 3.0, 0.0).is_err());
/// ```
pub fn planar_2r(l1: f64, l2: f64, x: f64, y: f64) -> Result<Planar2rSolutions, IkError> {
    for (name, value) in [("l1", l1), ("l2", l2)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(IkError::InvalidParameter {
                name,
                value,
                reason: "a link length must be finite and positive",
            });
        }
    }
    if !(x.is_finite() && y.is_finite()) {
        return Err(IkError::NonFiniteTarget);
    }
    let r = x.hypot(y);
    let (min, max) = ((l1 - l2).abs(), l1 + l2);
    let tol = PLANAR_2R_REACH_TOL * max;
    if r > max + tol || r < min - tol {
        return Err(IkError::Unreachable {
            distance: r,
            min_reach: min,
            max_reach: max,
        });
    }
    // At the origin (reachable only with L1 = L2) γ is undefined; take 0
    // (not atan2(0, −0) = π).
    let gamma = if r == 0.0 { 0.0 } else { y.atan2(x) };
    // Inside the tolerance the arguments can leave [−1, 1] by rounding only.
    let cos_beta = ((l1 * l1 + l2 * l2 - r * r) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let beta = cos_beta.acos();
    let (sin_b, cos_b) = beta.sin_cos();
    let alpha = (l2 * sin_b).atan2(l1 - l2 * cos_b);
    Ok(Planar2rSolutions {
        righty: [wrap_angle(gamma - alpha), PI - beta],
        lefty: [wrap_angle(gamma + alpha), -PI + beta],
    })
}
