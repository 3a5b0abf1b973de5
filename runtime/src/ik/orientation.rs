//! Task-space pose errors and their Jacobians: the lecture's two choices.
//!
//! Both return the 6-vector `[position error; orientation error]` with the
//! position error `p_des − p` in base axes.
//!
//! - [`so3_error`]: the orientation error is the rotation vector of
//!   `R_err = Rᵀ R_des` *rotated to base axes*, `ξ = R · log(Rᵀ R_des)`; it
//!   pairs with the geometric Jacobian (whose angular rows are base-axis
//!   angular velocity). `‖ξ‖` is the geodesic angle between the two
//!   orientations.
//! - [`zyz_error`]: the orientation error is the difference of ZYZ Euler angles
//!   `[φ_des − φ, θ_des − θ, ψ_des − ψ]` (φ and ψ differences wrapped into
//!   `(−π, π]`); it pairs with the analytic Jacobian [`analytic_jacobian`]
//!   `J_r = [J_v; T(φ, θ)⁻¹ J_ω]`, singular where `sin θ = 0`.

use nalgebra::{Vector3, Vector6};

use crate::robot::{Jacobian, Real};
use crate::so3;
use symdyn_model::RigidTransform;

/// Which orientation error the Newton-Raphson solver uses (lecture tasks 1 and 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum OrientationError {
    /// Task 1: ZYZ Euler-angle differences with the analytic Jacobian.
    Zyz,
    /// Task 2: `ξ = R log(Rᵀ R_des)` (base axes) with the geometric Jacobian.
    #[default]
    So3,
}

/// `[p_des − p; R · log(Rᵀ R_des)]`, all in base axes.
///
/// ```
/// use nalgebra::Vector3;
/// use symdyn_runtime::{RigidTransform, ik::so3_error, so3};
/// let pose = RigidTransform::identity();
/// let target = RigidTransform {
///     rotation: so3::exp(&Vector3::new(0.0, 0.0, 0.5)),
///     translation: Vector3::new(1.0, 0.0, 0.0),
/// };
/// let e = so3_error(&pose, &target);
/// assert!((e[0] - 1.0).abs() < 1e-15 && (e[5] - 0.5).abs() < 1e-15);
/// ```
pub fn so3_error<T: Real>(pose: &RigidTransform<T>, target: &RigidTransform<T>) -> Vector6<T> {
    let dp = target.translation - pose.translation;
    let r_err = pose.rotation.transpose() * target.rotation;
    let xi = pose.rotation * so3::generic::log(&r_err);
    Vector6::new(dp.x, dp.y, dp.z, xi.x, xi.y, xi.z)
}

/// `[p_des − p; wrap(φ_des − φ), θ_des − θ, wrap(ψ_des − ψ)]` for the target
/// position `target_p` and the target's ZYZ angles `target_zyz` (see
/// [`so3::matrix_to_zyz`]), together with the current ZYZ angles `[φ, θ, ψ]`.
///
/// ```
/// use nalgebra::Vector3;
/// use symdyn_runtime::{RigidTransform, ik::zyz_error, so3};
/// let pose = RigidTransform {
///     rotation: so3::zyz_to_matrix(0.1, 1.0, 0.2),
///     translation: Vector3::zeros(),
/// };
/// let (e, zyz) = zyz_error(&pose, &Vector3::new(0.0, 0.0, 1.0), &Vector3::new(0.3, 1.5, 0.2));
/// assert!((e[2] - 1.0).abs() < 1e-15);
/// assert!((e[3] - 0.2).abs() < 1e-15 && (e[4] - 0.5).abs() < 1e-15 && e[5].abs() < 1e-15);
/// assert!((zyz[1] - 1.0).abs() < 1e-15);
/// ```
pub fn zyz_error(
    pose: &RigidTransform,
    target_p: &Vector3<f64>,
    target_zyz: &Vector3<f64>,
) -> (Vector6<f64>, Vector3<f64>) {
    let dp = target_p - pose.translation;
    let a = so3::matrix_to_zyz(&pose.rotation);
    let d = Vector3::new(
        so3::wrap_angle(target_zyz[0] - a[0]),
        target_zyz[1] - a[1],
        so3::wrap_angle(target_zyz[2] - a[2]),
    );
    (Vector6::new(dp.x, dp.y, dp.z, d.x, d.y, d.z), a)
}

/// The analytic (ZYZ) Jacobian `J_r = [J_v; T(φ, θ)⁻¹ J_ω]` from the geometric
/// Jacobian `j` and the current ZYZ angles `zyz = [φ, θ, ψ]`; `None` at the
/// singularity (`|sin θ| < f64::EPSILON`).
///
/// ```
/// use nalgebra::{SMatrix, Vector3};
/// use symdyn_runtime::ik::analytic_jacobian;
/// let mut j = SMatrix::<f64, 6, 1>::zeros();
/// j[(5, 0)] = 1.0; // rotation about base z
/// let jr = analytic_jacobian(&j, &Vector3::new(0.2, 1.0, 0.3)).unwrap();
/// assert!((jr[(3, 0)] - 1.0).abs() < 1e-15); // only φ̇ changes
/// assert!(jr[(4, 0)].abs() < 1e-15 && jr[(5, 0)].abs() < 1e-15);
/// ```
pub fn analytic_jacobian<const N: usize>(
    j: &Jacobian<N>,
    zyz: &Vector3<f64>,
) -> Option<Jacobian<N>> {
    let t_inv = so3::zyz_rate_matrix_inverse(zyz[0], zyz[1])?;
    let mut jr = *j;
    let jw = t_inv * j.fixed_rows::<3>(3);
    jr.fixed_rows_mut::<3>(3).copy_from(&jw);
    Some(jr)
}
