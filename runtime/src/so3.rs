//! Rotations: the so(3) exponential and logarithm, ZYZ Euler angles and the
//! lecture's ZYZ rate matrix `T(φ, θ)`.
//!
//! Conventions:
//! - a rotation vector `ω ∈ ℝ³` is `θ·k`, the angle `θ = ‖ω‖` about the unit axis `k`;
//!   [`exp`] maps it to `R = exp([ω]×)`, and [`log`] maps `R` back to the `ω` with
//!   `‖ω‖ ∈ [0, π]`;
//! - ZYZ Euler angles `(φ, θ, ψ)` mean `R = Rz(φ) · Ry(θ) · Rz(ψ)` (rotations about
//!   the current, i.e. moving, axes), as in the lecture.
//!
//! All functions work on stack-allocated nalgebra types and never allocate.
//! [`hat`], [`vee`], [`log`], [`orthonormality_error`] and [`orthonormalize`]
//! (what one IK step needs) have versions generic over the scalar in
//! [`generic`] ([`Real`]: `f64` or `f32`); the functions here are their
//! `f64` forms (so `log(&Matrix3::identity())` needs no annotation).
//!
//! ```
//! use nalgebra::Vector3;
//! use symdyn_runtime::so3;
//! let w = Vector3::new(0.1, -0.2, 0.3);
//! let r = so3::exp(&w);
//! assert!((so3::log(&r) - w).norm() < 1e-15);
//! ```

use core::f64::consts::PI;

#[cfg(not(feature = "std"))]
use crate::math::Float;
use nalgebra::{Matrix3, Vector3};

/// Below this `sin θ` (in [`matrix_to_zyz`]) the ZYZ angles `φ` and `ψ` are not
/// separately defined and the fixed choice `ψ = 0` is made.
pub const ZYZ_GIMBAL_EPS: f64 = 1e-12;

/// The skew-symmetric matrix `[v]×` with `[v]× u = v × u`.
///
/// ```
/// use nalgebra::Vector3;
/// use symdyn_runtime::so3::hat;
/// let (a, b) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.5, 2.0));
/// assert_eq!(hat(&a) * b, a.cross(&b));
/// ```
pub fn hat(v: &Vector3<f64>) -> Matrix3<f64> {
    generic::hat(v)
}

/// The vector of the skew-symmetric part of `m`: `vee(m) = ½ (m − mᵀ)∨`, so
/// `vee(hat(v)) = v`.
///
/// ```
/// use nalgebra::Vector3;
/// use symdyn_runtime::so3::{hat, vee};
/// let v = Vector3::new(1.0, 2.0, 3.0);
/// assert_eq!(vee(&hat(&v)), v);
/// ```
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    generic::vee(m)
}

/// The matrix exponential of `[ω]×` (Rodrigues' formula):
/// `R = I + (sin θ / θ) [ω]× + ((1 − cos θ) / θ²) [ω]×²`, `θ = ‖ω‖`.
///
/// Evaluated as `cos θ I + sin θ [k]× + 2 sin²(θ/2) k kᵀ` on the unit axis `k`
/// (no cancellation, intermediates of order 1), and by the Taylor series of
/// the two coefficients below `θ = 1e-4`, so the result is accurate to
/// rounding for every `ω`, including `ω = 0`.
///
/// ```
/// use nalgebra::Vector3;
/// use symdyn_runtime::so3::exp;
/// let r = exp(&Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
/// assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-15);
/// ```
pub fn exp(omega: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = omega.norm_squared();
    if t2 < 1e-8 {
        // θ < 1e-4: the series' next terms are below θ⁶/5040 < 2e-28.
        let a = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
        let b = 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0);
        let k = hat(omega);
        return Matrix3::identity() + k * a + k * k * b;
    }
    // The same formula on the unit axis, R = cos θ I + sin θ [k]× + (1 − cos θ) k kᵀ,
    // keeps every intermediate of order 1 (better rounding near θ = π), with
    // 1 − cos θ = 2 sin²(θ/2) free of cancellation.
    let t = t2.sqrt();
    let k = omega / t;
    let (s, c) = t.sin_cos();
    let h = (0.5 * t).sin();
    let v = 2.0 * h * h;
    let mut r = k * k.transpose() * v + hat(&k) * s;
    r[(0, 0)] += c;
    r[(1, 1)] += c;
    r[(2, 2)] += c;
    r
}

/// The matrix logarithm: the rotation vector `ω = θ k` with `exp(ω) = R` and
/// `θ ∈ [0, π]`.
///
/// `R` must be a rotation matrix (orthonormal, det +1); the result for other
/// matrices is unspecified but finite.
///
/// Robust over the whole range:
/// - the angle is `atan2(sin θ, cos θ)`, never a bare `acos`;
/// - for `θ ≤ π/2` the axis comes from the skew part `½(R − Rᵀ)∨ = sin θ · k`
///   (with the Taylor series of `θ / sin θ` near 0, so `log(I) = 0` exactly);
/// - above `π/2`, where the skew part vanishes, the axis comes from the largest
///   column of the symmetric part `½(R + Rᵀ) − cos θ I = (1 − cos θ) k kᵀ`, and
///   the skew part only chooses its sign and `sin θ`.
///
/// At exactly `θ = π` (`ω` and `−ω` are both logarithms) the one whose
/// largest-magnitude component is positive is returned.
///
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// use symdyn_runtime::so3::log;
/// let half_turn = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
/// let w = log(&half_turn);
/// assert!((w - Vector3::new(std::f64::consts::PI, 0.0, 0.0)).norm() < 1e-15);
/// ```
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    generic::log(r)
}

/// The rotation angle of `R`, `θ = ‖log(R)‖ ∈ [0, π]`, accurate near 0 and π.
///
/// ```
/// use nalgebra::Vector3;
/// use symdyn_runtime::so3::{angle, exp};
/// assert!((angle(&exp(&Vector3::new(0.0, 1e-9, 0.0))) - 1e-9).abs() < 1e-24);
/// ```
pub fn angle(r: &Matrix3<f64>) -> f64 {
    let cos_t = 0.5 * (r.trace() - 1.0);
    if cos_t >= 0.0 {
        vee(r).norm().atan2(cos_t.min(1.0))
    } else {
        log(r).norm()
    }
}

/// The rotation `Rz(φ) · Ry(θ) · Rz(ψ)` of the ZYZ Euler angles.
///
/// ```
/// use symdyn_runtime::so3::zyz_to_matrix;
/// use std::f64::consts::FRAC_PI_2;
/// // The lecture's target orientation is (φ, θ, ψ) = (0, 90°, 0).
/// let r = zyz_to_matrix(0.0, FRAC_PI_2, 0.0);
/// assert!((r[(0, 2)] - 1.0).abs() < 1e-15 && (r[(2, 0)] + 1.0).abs() < 1e-15);
/// ```
pub fn zyz_to_matrix(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    Matrix3::new(
        cf * ct * cp - sf * sp,
        -cf * ct * sp - sf * cp,
        cf * st,
        sf * ct * cp + cf * sp,
        -sf * ct * sp + cf * cp,
        sf * st,
        -st * cp,
        st * sp,
        ct,
    )
}

/// ZYZ Euler angles `[φ, θ, ψ]` of a rotation matrix, with `θ ∈ [0, π]` and
/// `φ, ψ ∈ (−π, π]`.
///
/// `φ = atan2(r23, r13)`, `θ = atan2(√(r13² + r23²), r33)`, and `ψ` from
/// `Rz(φ)ᵀ R = Ry(θ) Rz(ψ)`, whose second row is `[sin ψ, cos ψ, 0]`. Taking
/// `ψ` from there rather than from `r31, r32` makes it consistent with the
/// computed `φ`: near the singularity, where `φ` and `ψ` separately carry
/// errors of order `ε / sin θ`, their combination `φ ± ψ` (all the matrix
/// depends on) stays exact to rounding, so `zyz_to_matrix` gives `R` back to
/// ~1e-15 for every `θ` with `sin θ ≥ ZYZ_GIMBAL_EPS` (below it, to within
/// `sin θ`: see the next paragraph).
///
/// Where `sin θ < ZYZ_GIMBAL_EPS` only `φ ± ψ` is defined (the first and last
/// rotations share an axis); the choice made there is `ψ = 0`,
/// `φ = atan2(−r12, r22)`, and `θ` is exactly 0 or π. This is the lecture's
/// singularity of `T(φ, θ)`.
///
/// ```
/// use symdyn_runtime::so3::{matrix_to_zyz, zyz_to_matrix};
/// let a = matrix_to_zyz(&zyz_to_matrix(0.3, 1.2, -2.0));
/// assert!((a[0] - 0.3).abs() < 1e-15 && (a[1] - 1.2).abs() < 1e-15 && (a[2] + 2.0).abs() < 1e-15);
/// ```
pub fn matrix_to_zyz(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = r[(0, 2)].hypot(r[(1, 2)]);
    if s < ZYZ_GIMBAL_EPS {
        let theta = if r[(2, 2)] >= 0.0 { 0.0 } else { PI };
        let phi = wrap_angle((-r[(0, 1)]).atan2(r[(1, 1)]));
        return Vector3::new(phi, theta, 0.0);
    }
    let phi = r[(1, 2)].atan2(r[(0, 2)]);
    let (sf, cf) = phi.sin_cos();
    let sin_psi = -sf * r[(0, 0)] + cf * r[(1, 0)];
    let cos_psi = -sf * r[(0, 1)] + cf * r[(1, 1)];
    Vector3::new(
        wrap_angle(phi),
        s.atan2(r[(2, 2)]),
        wrap_angle(sin_psi.atan2(cos_psi)),
    )
}

/// The lecture's `T(φ, θ)`: angular velocity (base axes) from ZYZ Euler-angle
/// rates, `ω = T(φ, θ) · [φ̇, θ̇, ψ̇]ᵀ`, with
///
/// ```text
///     | 0  −sin φ   cos φ sin θ |
/// T = | 0   cos φ   sin φ sin θ |      det T = −sin θ
///     | 1     0        cos θ    |
/// ```
///
/// ```
/// use symdyn_runtime::so3::zyz_rate_matrix;
/// let t = zyz_rate_matrix(0.4, 1.1);
/// assert!((t.determinant() + 1.1f64.sin()).abs() < 1e-15);
/// ```
pub fn zyz_rate_matrix(phi: f64, theta: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    Matrix3::new(0.0, -sf, cf * st, 0.0, cf, sf * st, 1.0, 0.0, ct)
}

/// `T(φ, θ)⁻¹` in closed form: ZYZ rates from angular velocity,
///
/// ```text
///       | −cos φ cos θ / sin θ   −sin φ cos θ / sin θ   1 |
/// T⁻¹ = |        −sin φ                  cos φ          0 |
///       |     cos φ / sin θ          sin φ / sin θ      0 |
/// ```
///
/// `None` where `|sin θ| < f64::EPSILON` (the singularity). Entries grow like
/// `1 / sin θ` near it; callers decide how close is too close.
///
/// ```
/// use nalgebra::Matrix3;
/// use symdyn_runtime::so3::{zyz_rate_matrix, zyz_rate_matrix_inverse};
/// let t = zyz_rate_matrix(0.4, 1.1);
/// let ti = zyz_rate_matrix_inverse(0.4, 1.1).unwrap();
/// assert!((t * ti - Matrix3::identity()).norm() < 1e-15);
/// assert!(zyz_rate_matrix_inverse(0.4, 0.0).is_none());
/// ```
pub fn zyz_rate_matrix_inverse(phi: f64, theta: f64) -> Option<Matrix3<f64>> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    if st.abs() < f64::EPSILON {
        return None;
    }
    let cot = ct / st;
    Some(Matrix3::new(
        -cf * cot,
        -sf * cot,
        1.0,
        -sf,
        cf,
        0.0,
        cf / st,
        sf / st,
        0.0,
    ))
}

/// `x` wrapped into `(−π, π]`.
///
/// ```
/// use symdyn_runtime::so3::wrap_angle;
/// use std::f64::consts::PI;
/// assert_eq!(wrap_angle(PI), PI);
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
/// ```
pub fn wrap_angle(x: f64) -> f64 {
    if x > -PI && x <= PI {
        return x;
    }
    let y = (x + PI).rem_euclid(2.0 * PI) - PI; // [−π, π)
    if y <= -PI { y + 2.0 * PI } else { y }
}

/// How far `m` is from a rotation: `max |(mᵀm − I)_ij|`, and `det m`.
///
/// ```
/// use nalgebra::Matrix3;
/// use symdyn_runtime::so3::orthonormality_error;
/// let (dev, det) = orthonormality_error(&Matrix3::identity());
/// assert_eq!((dev, det), (0.0, 1.0));
/// ```
pub fn orthonormality_error(m: &Matrix3<f64>) -> (f64, f64) {
    generic::orthonormality_error(m)
}

/// The rotation nearest to a nearly orthonormal `m` (polar factor), by the
/// Newton iteration `X ← ½ (X + X⁻ᵀ)`; returns `m` unchanged when it is
/// already orthonormal to rounding (4 ulps of `T`), and `None` when `m` is
/// singular.
///
/// ```
/// use nalgebra::Matrix3;
/// use symdyn_runtime::so3::{orthonormalize, orthonormality_error};
/// let m = Matrix3::identity() * (1.0 + 1e-7);
/// let r = orthonormalize(&m).unwrap();
/// assert!(orthonormality_error(&r).0 < 1e-15);
/// ```
pub fn orthonormalize(m: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    generic::orthonormalize(m)
}

/// The functions one IK step needs, generic over the scalar ([`Real`]):
/// the code of their `f64` forms in the parent module, for `f32` too.
pub mod generic {
    use nalgebra::{Matrix3, Vector3};

    use crate::robot::Real;

    /// [`hat`](super::hat) for any scalar.
    pub fn hat<T: Real>(v: &Vector3<T>) -> Matrix3<T> {
        let o = T::zero();
        Matrix3::new(o, -v.z, v.y, v.z, o, -v.x, -v.y, v.x, o)
    }

    /// [`vee`](super::vee) for any scalar.
    pub fn vee<T: Real>(m: &Matrix3<T>) -> Vector3<T> {
        let half = T::of_f64(0.5);
        Vector3::new(
            half * (m[(2, 1)] - m[(1, 2)]),
            half * (m[(0, 2)] - m[(2, 0)]),
            half * (m[(1, 0)] - m[(0, 1)]),
        )
    }

    /// [`log`](super::log) for any scalar.
    pub fn log<T: Real>(r: &Matrix3<T>) -> Vector3<T> {
        let (zero, one) = (T::zero(), T::one());
        let skew = vee(r); // sin θ · k
        let cos_t = (T::of_f64(0.5) * (r.trace() - one)).clamp(-one, one);
        if cos_t >= zero {
            let sin_t = skew.norm();
            let theta = sin_t.atan2(cos_t);
            // θ / sin θ, Taylor below θ = 1e-4 (error < θ⁴·7/360 < 2e-18).
            let f = if theta < T::of_f64(1e-4) {
                one + theta * theta / T::of_f64(6.0)
            } else {
                theta / sin_t
            };
            return skew * f;
        }
        // θ ∈ (π/2, π]: axis from the symmetric part.
        let mut b = (r + r.transpose()) * T::of_f64(0.5);
        b[(0, 0)] -= cos_t;
        b[(1, 1)] -= cos_t;
        b[(2, 2)] -= cos_t;
        let i = if b[(0, 0)] >= b[(1, 1)] && b[(0, 0)] >= b[(2, 2)] {
            0
        } else if b[(1, 1)] >= b[(2, 2)] {
            1
        } else {
            2
        };
        // Column i is (1 − cos θ) k_i k; k_i² = b_ii / (1 − cos θ) ≥ 1/3.
        let mut k = b.column(i).into_owned();
        let n = k.norm();
        k /= n;
        let mut s = k.dot(&skew); // sin θ, up to sign
        if s < zero {
            k = -k;
            s = -s;
        } else if s == zero {
            // Exactly π: choose the sign with the largest component positive.
            let imax = k.iamax();
            if k[imax] < zero {
                k = -k;
            }
        }
        k * s.atan2(cos_t)
    }

    /// [`orthonormality_error`](super::orthonormality_error) for any scalar.
    pub fn orthonormality_error<T: Real>(m: &Matrix3<T>) -> (T, T) {
        let d = m.transpose() * m - Matrix3::identity();
        (d.amax(), m.determinant())
    }

    /// [`orthonormalize`](super::orthonormalize) for any scalar.
    pub fn orthonormalize<T: Real>(m: &Matrix3<T>) -> Option<Matrix3<T>> {
        let mut x = *m;
        let tol = T::of_f64(4.0) * T::default_epsilon();
        for _ in 0..32 {
            if orthonormality_error(&x).0 <= tol {
                return Some(x);
            }
            let inv_t = x.try_inverse()?.transpose();
            x = (x + inv_t) * T::of_f64(0.5);
        }
        Some(x)
    }
}
