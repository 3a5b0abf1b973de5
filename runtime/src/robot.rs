//! The traits every robot implements, generated or generic.
//!
//! Algorithms (IK, control, simulation) are written against these traits, so
//! they run unchanged on a generated robot (see `symdyn-generated`) and on a
//! [`GenericRobot`](crate::GenericRobot) loaded from any URDF at run time.

use nalgebra::{SMatrix, SVector};

use symdyn_model::RigidTransform;

/// Joint-space vector of a robot with `N` degrees of freedom.
pub type JointVector<const N: usize> = SVector<f64, N>;
/// `N × N` joint-space matrix.
pub type JointMatrix<const N: usize> = SMatrix<f64, N, N>;
/// Geometric Jacobian, rows `[vx vy vz wx wy wz]` in base axes.
pub type Jacobian<const N: usize> = SMatrix<f64, 6, N>;

/// Forward kinematics and the geometric Jacobian of one tip frame.
pub trait Kinematics<const N: usize> {
    /// Joint names in model order.
    fn joint_names(&self) -> [&str; N];
    /// Lower joint limits (`-inf` where unbounded).
    fn q_min(&self) -> JointVector<N>;
    /// Upper joint limits (`+inf` where unbounded).
    fn q_max(&self) -> JointVector<N>;
    /// Base → tip pose.
    fn fk(&self, q: &JointVector<N>) -> RigidTransform;
    /// Geometric Jacobian at the tip origin, base axes.
    fn jacobian(&self, q: &JointVector<N>) -> Jacobian<N>;
    /// Pose and Jacobian together; implementations may share work.
    fn fk_jacobian(&self, q: &JointVector<N>) -> (RigidTransform, Jacobian<N>) {
        (self.fk(q), self.jacobian(q))
    }
}

/// Rigid-body dynamics in the lecture's form `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`.
pub trait Dynamics<const N: usize>: Kinematics<N> {
    /// Joint-space mass matrix `M(q)`.
    fn mass_matrix(&self, q: &JointVector<N>) -> JointMatrix<N>;
    /// Gravity torques `g(q) = ∂U/∂q`.
    fn gravity(&self, q: &JointVector<N>) -> JointVector<N>;
    /// Coriolis matrix `C[i][j] = Σ_k Γ[i][j][k] q̇_k` (Christoffel symbols of the first kind).
    fn coriolis_matrix(&self, q: &JointVector<N>, qd: &JointVector<N>) -> JointMatrix<N>;
    /// Inverse dynamics `τ = M q̈ + C q̇ + g`.
    fn inverse_dynamics(
        &self,
        q: &JointVector<N>,
        qd: &JointVector<N>,
        qdd: &JointVector<N>,
    ) -> JointVector<N>;
    /// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)`.
    fn forward_dynamics(
        &self,
        q: &JointVector<N>,
        qd: &JointVector<N>,
        tau: &JointVector<N>,
    ) -> JointVector<N>;
    /// Kinetic energy `½ q̇ᵀ M q̇`.
    fn kinetic_energy(&self, q: &JointVector<N>, qd: &JointVector<N>) -> f64;
    /// Potential energy `U(q) = −Σ m_b gᵀ c_b`.
    fn potential_energy(&self, q: &JointVector<N>) -> f64;
}
