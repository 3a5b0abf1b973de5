//! The configuration manifold of a floating-base robot: `integrate` and
//! `difference` (Pinocchio's), for generated and generic robots alike.
//!
//! Conventions (those of Pinocchio's free-flyer):
//! - `q = [x y z, qx qy qz qw, joints…]` (length `NQ = NV + 1`): base position
//!   in the world frame, base orientation as a unit quaternion, joint positions;
//! - `v = [vx vy vz, wx wy wz, joints…]` (length `NV`): the base's spatial
//!   velocity in the base frame, linear first, then joint velocities.
//!
//! The base moves on SE(3): [`integrate`] follows the constant body twist
//! `v dt` exactly, `M(dt) = M(0) · exp(v dt)`, and [`difference`] is its
//! inverse, `log(M₀⁻¹ M₁)`. Joints are Euclidean. Nothing here normalises
//! the quaternion of its input; [`normalize`] does, when asked.
//!
//! ```
//! use nalgebra::SVector;
//! use symdyn_runtime::free_flyer::{difference, integrate};
//! // A base with one joint: NQ = 8, NV = 7.
//! let q0 = SVector::<f64, 8>::from([0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.3]);
//! let v = SVector::<f64, 7>::from([1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -2.0]);
//! let q1 = integrate(&q0, &v, 0.5);
//! assert!((difference(&q0, &q1) - v * 0.5).norm() < 1e-14);
//! ```

#[cfg(not(feature = "std"))]
use crate::math::Float;
use nalgebra::{Matrix3, SVector, Vector3, Vector4};

use crate::so3::hat;

/// `[qx qy qz qw]` of `q[3..7]`.
fn quat_of<const NQ: usize>(q: &SVector<f64, NQ>) -> Vector4<f64> {
    Vector4::new(q[3], q[4], q[5], q[6])
}

/// Hamilton product `a ⊗ b` of quaternions stored `[x y z w]`.
pub fn quat_mul(a: &Vector4<f64>, b: &Vector4<f64>) -> Vector4<f64> {
    let (av, aw) = (a.xyz(), a.w);
    let (bv, bw) = (b.xyz(), b.w);
    let v = bv * aw + av * bw + av.cross(&bv);
    Vector4::new(v.x, v.y, v.z, aw * bw - av.dot(&bv))
}

/// The unit quaternion of the rotation vector `φ` (angle `‖φ‖` about `φ/‖φ‖`).
pub fn quat_exp(phi: &Vector3<f64>) -> Vector4<f64> {
    let t2 = phi.norm_squared();
    let half = if t2 < 1e-8 {
        // sin(θ/2)/θ by its series, exact to rounding below θ = 1e-4.
        0.5 - t2 / 48.0
    } else {
        let t = t2.sqrt();
        (0.5 * t).sin() / t
    };
    let c = if t2 < 1e-8 {
        1.0 - t2 / 8.0
    } else {
        (0.5 * t2.sqrt()).cos()
    };
    Vector4::new(phi.x * half, phi.y * half, phi.z * half, c)
}

/// The rotation vector of the unit quaternion `quat` (`[x y z w]`), of angle
/// in `[0, π]` (`quat` and `−quat` give the same).
pub fn quat_log(quat: &Vector4<f64>) -> Vector3<f64> {
    // Shortest path: q and −q are the same rotation.
    let (u, w) = if quat.w < 0.0 {
        (-quat.xyz(), -quat.w)
    } else {
        (quat.xyz(), quat.w)
    };
    let s = u.norm();
    let t = 2.0 * s.atan2(w); // angle
    let f = if s < 1e-8 {
        // θ / sin(θ/2) → 2 (1 + s²/6 …) / w: 2 atan2(s, w)/s by its series.
        2.0 / w * (1.0 - s * s / (3.0 * w * w))
    } else {
        t / s
    };
    u * f
}

/// The left Jacobian of SO(3) `V(φ) = I + (1 − cos θ)/θ² [φ]× + (θ − sin θ)/θ³ [φ]×²`:
/// the translation of `exp` of the twist `(ρ, φ)` is `V(φ) ρ`.
fn left_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = phi.norm_squared();
    let (a, b) = if t2 < 1e-8 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t = t2.sqrt();
        let (s, c) = t.sin_cos();
        ((1.0 - c) / t2, (t - s) / (t2 * t))
    };
    let k = hat(phi);
    Matrix3::identity() + k * a + k * k * b
}

/// `V(φ)⁻¹ = I − ½[φ]× + (1/θ²)(1 − θ sin θ / (2(1 − cos θ))) [φ]×²`.
fn left_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = phi.norm_squared();
    let b = if t2 < 1e-8 {
        1.0 / 12.0 + t2 / 720.0
    } else {
        let t = t2.sqrt();
        let (s, c) = t.sin_cos();
        (1.0 - t * s / (2.0 * (1.0 - c))) / t2
    };
    let k = hat(phi);
    Matrix3::identity() - k * 0.5 + k * k * b
}

/// The rotation of the quaternion `[x y z w]`, by the unit formula (as the
/// model's and the generated code's, without normalising).
pub fn quat_to_rotation(quat: &Vector4<f64>) -> Matrix3<f64> {
    let (x, y, z, w) = (quat.x, quat.y, quat.z, quat.w);
    let (tx, ty, tz) = (2.0 * x, 2.0 * y, 2.0 * z);
    Matrix3::new(
        1.0 - (ty * y + tz * z),
        tx * y - tz * w,
        tx * z + ty * w,
        tx * y + tz * w,
        1.0 - (tx * x + tz * z),
        ty * z - tx * w,
        tx * z - ty * w,
        ty * z + tx * w,
        1.0 - (tx * x + ty * y),
    )
}

fn check_sizes<const NQ: usize, const NV: usize>() {
    assert!(
        NV >= 6 && NQ == NV + 1,
        "a floating-base robot has NQ = NV + 1 and NV ≥ 6 (NQ = {NQ}, NV = {NV})"
    );
}

/// `q ⊕ v dt`: the configuration reached from `q` after moving with the
/// constant velocity `v` for `dt`. The base follows its body twist on SE(3),
/// `(R, p) ← (R exp([ω dt]×), p + R V(ω dt) v_lin dt)`, the quaternion by
/// `quat ⊗ exp(ω dt / 2)` (a product of unit quaternions: unit to rounding,
/// not re-normalised); the joints by `q + v dt`.
///
/// # Panics
/// Unless `NQ = NV + 1` and `NV ≥ 6`.
pub fn integrate<const NQ: usize, const NV: usize>(
    q: &SVector<f64, NQ>,
    v: &SVector<f64, NV>,
    dt: f64,
) -> SVector<f64, NQ> {
    check_sizes::<NQ, NV>();
    let quat = quat_of(q);
    let rho = Vector3::new(v[0], v[1], v[2]) * dt;
    let phi = Vector3::new(v[3], v[4], v[5]) * dt;
    let r = quat_to_rotation(&quat);
    let dp = r * (left_jacobian(&phi) * rho);
    let next_quat = quat_mul(&quat, &quat_exp(&phi));
    let mut out = *q;
    for k in 0..3 {
        out[k] = q[k] + dp[k];
    }
    for k in 0..4 {
        out[3 + k] = next_quat[k];
    }
    for k in 6..NV {
        out[k + 1] = q[k + 1] + v[k] * dt;
    }
    out
}

/// `q₁ ⊖ q₀`: the velocity `v` with `integrate(q₀, v, 1) = q₁`, the base
/// part `log(M₀⁻¹ M₁)` (the rotation of angle in `[0, π]`), the joints `q₁ − q₀`.
///
/// # Panics
/// Unless `NQ = NV + 1` and `NV ≥ 6`.
pub fn difference<const NQ: usize, const NV: usize>(
    q0: &SVector<f64, NQ>,
    q1: &SVector<f64, NQ>,
) -> SVector<f64, NV> {
    check_sizes::<NQ, NV>();
    let (a, b) = (quat_of(q0), quat_of(q1));
    let conj = Vector4::new(-a.x, -a.y, -a.z, a.w);
    let phi = quat_log(&quat_mul(&conj, &b));
    let dp = Vector3::new(q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]);
    let rho = left_jacobian_inverse(&phi) * (quat_to_rotation(&a).transpose() * dp);
    let mut v = SVector::<f64, NV>::zeros();
    for k in 0..3 {
        v[k] = rho[k];
        v[3 + k] = phi[k];
    }
    for k in 6..NV {
        v[k] = q1[k + 1] - q0[k + 1];
    }
    v
}

/// `q` with its quaternion scaled to unit norm: an explicit step, for
/// callers who integrate by other means.
///
/// # Panics
/// Unless `NQ ≥ 7`.
pub fn normalize<const NQ: usize>(q: &SVector<f64, NQ>) -> SVector<f64, NQ> {
    assert!(NQ >= 7, "a floating-base configuration has NQ ≥ 7");
    let n = quat_of(q).norm();
    let mut out = *q;
    for k in 3..7 {
        out[k] = q[k] / n;
    }
    out
}

/// `‖quat‖ − 1` of `q`'s base quaternion: how far it is from the rotation group.
pub fn quaternion_norm_error<const NQ: usize>(q: &SVector<f64, NQ>) -> f64 {
    quat_of(q).norm() - 1.0
}

/// The neutral configuration: the base at the origin, identity orientation,
/// joints at zero.
pub fn neutral<const NQ: usize>() -> SVector<f64, NQ> {
    let mut q = SVector::<f64, NQ>::zeros();
    q[6] = 1.0;
    q
}

/// `ad_ξ x` on se(3) × ℝⁿ in the velocity layout (`ξ = (ρ, φ)`, linear
/// first): `(φ × x_v + ρ × x_ω, φ × x_ω)` for the base, zero for the joints
/// (a commutative group).
fn ad<const NV: usize>(xi: &SVector<f64, NV>, x: &SVector<f64, NV>) -> SVector<f64, NV> {
    let (rho, phi) = (
        Vector3::new(xi[0], xi[1], xi[2]),
        Vector3::new(xi[3], xi[4], xi[5]),
    );
    let (v, w) = (
        Vector3::new(x[0], x[1], x[2]),
        Vector3::new(x[3], x[4], x[5]),
    );
    let lin = phi.cross(&v) + rho.cross(&w);
    let ang = phi.cross(&w);
    let mut out = SVector::<f64, NV>::zeros();
    for k in 0..3 {
        out[k] = lin[k];
        out[3 + k] = ang[k];
    }
    out
}

/// `ξ̇` of `q(t) = q₀ ⊕ ξ(t)` moving with body velocity `v`: the body
/// velocity of `q₀ exp(ξ)` is `dexp_{−ξ}(ξ̇)`, so `ξ̇ = dexp⁻¹_{−ξ}(v) = v + ½
/// ad_ξ v + ¹⁄₁₂ ad_ξ² v + …`, the series truncated after the terms a
/// fourth-order Runge–Kutta–Munthe-Kaas method needs.
fn dexp_inv<const NV: usize>(xi: &SVector<f64, NV>, v: &SVector<f64, NV>) -> SVector<f64, NV> {
    let a1 = ad(xi, v);
    let a2 = ad(xi, &a1);
    v + a1 * 0.5 + a2 * (1.0 / 12.0)
}

/// One step of the classical fourth-order Runge–Kutta–Munthe-Kaas method
/// (RKMK4) for a floating-base robot: `q̇ = q · v` on SE(3) × ℝⁿ and
/// `v̇ = accel(q, v)` (forward dynamics, generated or generic). The stages
/// live in the Lie algebra at `q` (`q ⊕ ξ`, [`integrate`]), with `ξ̇ =
/// dexp⁻¹_ξ(v)`, so the configuration stays on the manifold (the quaternion
/// unit to rounding) and the method is fourth order in `dt`. No allocation.
///
/// # Panics
/// Unless `NQ = NV + 1` and `NV ≥ 6`.
pub fn rkmk4_step<const NQ: usize, const NV: usize>(
    q: &SVector<f64, NQ>,
    v: &SVector<f64, NV>,
    dt: f64,
    mut accel: impl FnMut(&SVector<f64, NQ>, &SVector<f64, NV>) -> SVector<f64, NV>,
) -> (SVector<f64, NQ>, SVector<f64, NV>) {
    check_sizes::<NQ, NV>();
    let kx1 = *v;
    let kv1 = accel(q, v);
    let (x2, v2) = (kx1 * (0.5 * dt), v + kv1 * (0.5 * dt));
    let kx2 = dexp_inv(&x2, &v2);
    let kv2 = accel(&integrate(q, &x2, 1.0), &v2);
    let (x3, v3) = (kx2 * (0.5 * dt), v + kv2 * (0.5 * dt));
    let kx3 = dexp_inv(&x3, &v3);
    let kv3 = accel(&integrate(q, &x3, 1.0), &v3);
    let (x4, v4) = (kx3 * dt, v + kv3 * dt);
    let kx4 = dexp_inv(&x4, &v4);
    let kv4 = accel(&integrate(q, &x4, 1.0), &v4);
    let xi = (kx1 + (kx2 + kx3) * 2.0 + kx4) * (dt / 6.0);
    let v_next = v + (kv1 + (kv2 + kv3) * 2.0 + kv4) * (dt / 6.0);
    (integrate(q, &xi, 1.0), v_next)
}
