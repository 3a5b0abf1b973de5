//! The traits every robot implements, generated or generic.
//!
//! Algorithms (IK, control, simulation) are written against these traits, so
//! they run unchanged on a generated robot (see `symdyn-generated`) and on a
//! [`GenericRobot`](crate::GenericRobot) loaded from any URDF at run time.
//!
//! The scalar `T` is `f64` unless named. A robot emitted in `f32` (for a
//! microcontroller whose FPU has single precision only) implements
//! `Kinematics<N, f32>` and `Dynamics<N, f32>`, and the controllers, one
//! Levenberg-Marquardt step ([`LevenbergMarquardt::step`](crate::ik::LevenbergMarquardt::step))
//! and the simulator step run on it in `f32`.

use nalgebra::{RealField, SMatrix, SVector};

use symdyn_model::RigidTransform;

/// The scalar of joint-space quantities: `f64` (the default everywhere) or
/// `f32`. A [`RealField`] with the two conversions the runtime needs to
/// take its `f64` settings (gains, tolerances, time steps) into `T` and to
/// report in `f64` (errors, time).
pub trait Real: RealField + Copy {
    /// `x` rounded to the nearest `Self` (exact for `f64`).
    fn of_f64(x: f64) -> Self;
    /// `self` as `f64` (exact: both implementations widen or keep).
    fn as_f64(self) -> f64;
}

impl Real for f64 {
    #[inline]
    fn of_f64(x: f64) -> Self {
        x
    }
    #[inline]
    fn as_f64(self) -> f64 {
        self
    }
}

impl Real for f32 {
    #[inline]
    fn of_f64(x: f64) -> Self {
        x as f32
    }
    #[inline]
    fn as_f64(self) -> f64 {
        f64::from(self)
    }
}

/// Joint-space vector of a robot with `N` degrees of freedom.
pub type JointVector<const N: usize, T = f64> = SVector<T, N>;
/// `N × N` joint-space matrix.
pub type JointMatrix<const N: usize, T = f64> = SMatrix<T, N, N>;
/// Geometric Jacobian, rows `[vx vy vz wx wy wz]` in base axes.
pub type Jacobian<const N: usize, T = f64> = SMatrix<T, 6, N>;

/// Forward kinematics and the geometric Jacobian of one tip frame.
pub trait Kinematics<const N: usize, T: Real = f64> {
    /// Joint names in model order.
    fn joint_names(&self) -> [&str; N];
    /// Lower joint limits (`-inf` where unbounded).
    fn q_min(&self) -> JointVector<N, T>;
    /// Upper joint limits (`+inf` where unbounded).
    fn q_max(&self) -> JointVector<N, T>;
    /// Base → tip pose.
    fn fk(&self, q: &JointVector<N, T>) -> RigidTransform<T>;
    /// Geometric Jacobian at the tip origin, base axes.
    fn jacobian(&self, q: &JointVector<N, T>) -> Jacobian<N, T>;
    /// Pose and Jacobian together; implementations may share work.
    fn fk_jacobian(&self, q: &JointVector<N, T>) -> (RigidTransform<T>, Jacobian<N, T>) {
        (self.fk(q), self.jacobian(q))
    }
}

/// Rigid-body dynamics in the lecture's form `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`.
pub trait Dynamics<const N: usize, T: Real = f64>: Kinematics<N, T> {
    /// Joint-space mass matrix `M(q)`.
    fn mass_matrix(&self, q: &JointVector<N, T>) -> JointMatrix<N, T>;
    /// Gravity torques `g(q) = ∂U/∂q`.
    fn gravity(&self, q: &JointVector<N, T>) -> JointVector<N, T>;
    /// Coriolis matrix `C[i][j] = Σ_k Γ[i][j][k] q̇_k` (Christoffel symbols of the first kind).
    fn coriolis_matrix(&self, q: &JointVector<N, T>, qd: &JointVector<N, T>) -> JointMatrix<N, T>;
    /// Inverse dynamics `τ = M q̈ + C q̇ + g`.
    fn inverse_dynamics(
        &self,
        q: &JointVector<N, T>,
        qd: &JointVector<N, T>,
        qdd: &JointVector<N, T>,
    ) -> JointVector<N, T>;
    /// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)`.
    fn forward_dynamics(
        &self,
        q: &JointVector<N, T>,
        qd: &JointVector<N, T>,
        tau: &JointVector<N, T>,
    ) -> JointVector<N, T>;
    /// Kinetic energy `½ q̇ᵀ M q̇`.
    fn kinetic_energy(&self, q: &JointVector<N, T>, qd: &JointVector<N, T>) -> T;
    /// Potential energy `U(q) = −Σ m_b gᵀ c_b`.
    fn potential_energy(&self, q: &JointVector<N, T>) -> T;
}
