//! Model mismatch: a plant that differs from the controller's model.

use nalgebra::{SMatrix, Vector3};

use crate::robot::{Dynamics, Jacobian, JointMatrix, JointVector, Kinematics, Real};
use crate::trajectory::jacobian_dot;
use symdyn_model::RigidTransform;

/// A model whose gravity is scaled: `ĝ = α g`, `Û = α U`; mass and Coriolis
/// matrices unchanged. As a controller's model with `α ≠ 1` it is the
/// lecture's "imperfect gravity compensation".
///
/// ```
/// use symdyn_runtime::control::ScaledGravity;
/// # use symdyn_runtime::{Dynamics, Kinematics};
/// # fn demo<R: Dynamics<6>>(robot: R, q: symdyn_runtime::JointVector<6>) {
/// let model = ScaledGravity::new(robot, 0.8); // 20 % too light
/// let g_hat = model.gravity(&q);
/// # }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaledGravity<R> {
    /// The wrapped robot.
    pub robot: R,
    /// The factor `α` applied to gravity.
    pub scale: f64,
}

impl<R> ScaledGravity<R> {
    /// Wraps `robot` with gravity scaled by `scale`.
    pub fn new(robot: R, scale: f64) -> Self {
        Self { robot, scale }
    }
}

/// The wrappers change dynamics only: kinematics are the wrapped robot's.
macro_rules! delegate_kinematics {
    ($wrapper:ident) => {
        impl<R: Kinematics<N, T>, const N: usize, T: Real> Kinematics<N, T> for $wrapper<R> {
            fn joint_names(&self) -> [&str; N] {
                self.robot.joint_names()
            }
            fn q_min(&self) -> JointVector<N, T> {
                self.robot.q_min()
            }
            fn q_max(&self) -> JointVector<N, T> {
                self.robot.q_max()
            }
            fn fk(&self, q: &JointVector<N, T>) -> RigidTransform<T> {
                self.robot.fk(q)
            }
            fn jacobian(&self, q: &JointVector<N, T>) -> Jacobian<N, T> {
                self.robot.jacobian(q)
            }
            fn fk_jacobian(&self, q: &JointVector<N, T>) -> (RigidTransform<T>, Jacobian<N, T>) {
                self.robot.fk_jacobian(q)
            }
        }
    };
}

delegate_kinematics!(ScaledGravity);

/// In the wrapped robot's scalar `T`; `scale` is rounded to it.
impl<R: Dynamics<N, T>, const N: usize, T: Real> Dynamics<N, T> for ScaledGravity<R> {
    fn mass_matrix(&self, q: &JointVector<N, T>) -> JointMatrix<N, T> {
        self.robot.mass_matrix(q)
    }
    fn gravity(&self, q: &JointVector<N, T>) -> JointVector<N, T> {
        self.robot.gravity(q) * T::of_f64(self.scale)
    }
    fn coriolis_matrix(&self, q: &JointVector<N, T>, qd: &JointVector<N, T>) -> JointMatrix<N, T> {
        self.robot.coriolis_matrix(q, qd)
    }
    fn inverse_dynamics(
        &self,
        q: &JointVector<N, T>,
        qd: &JointVector<N, T>,
        qdd: &JointVector<N, T>,
    ) -> JointVector<N, T> {
        // M q̈ + C q̇ + α g = ID(q, q̇, q̈) − (1 − α) g.
        self.robot.inverse_dynamics(q, qd, qdd)
            - self.robot.gravity(q) * T::of_f64(1.0 - self.scale)
    }
    fn forward_dynamics(
        &self,
        q: &JointVector<N, T>,
        qd: &JointVector<N, T>,
        tau: &JointVector<N, T>,
    ) -> JointVector<N, T> {
        // M⁻¹(τ − C q̇ − α g) = FD(q, q̇, τ + (1 − α) g).
        let tau = tau + self.robot.gravity(q) * T::of_f64(1.0 - self.scale);
        self.robot.forward_dynamics(q, qd, &tau)
    }
    fn kinetic_energy(&self, q: &JointVector<N, T>, qd: &JointVector<N, T>) -> T {
        self.robot.kinetic_energy(q, qd)
    }
    fn potential_energy(&self, q: &JointVector<N, T>) -> T {
        self.robot.potential_energy(q) * T::of_f64(self.scale)
    }
}

/// A robot carrying a point mass rigidly attached to its tip frame: the
/// "unmodelled payload" plant.
///
/// The payload at `c(q) = p(q) + R(q) · offset` adds kinetic energy
/// `½ m |J_c q̇|²` and potential energy `−m gᵀ c`, where `J_c` is the linear
/// velocity Jacobian of that point. Its Lagrange equations give
///
/// - `M += m J_cᵀ J_c`,
/// - `C += m J_cᵀ J̇_c` (this *is* the Christoffel-symbol form: with
///   `m_ij = m Σ_a J_ai J_aj`, `Γ_ijk = m Σ_a J_ai ∂²c_a/∂q_j∂q_k`, so
///   `Σ_k Γ_ijk q̇_k = m (J_cᵀ J̇_c)_ij`, and `Ṁ − 2C` stays skew),
/// - `g += −m J_cᵀ g_vec`.
///
/// `J̇_c` comes from [`jacobian_dot`], so only the wrapped robot's tip pose
/// and Jacobian are needed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WithPayload<R> {
    /// The robot without payload.
    pub robot: R,
    /// Payload mass, kg.
    pub mass: f64,
    /// Payload position in the tip frame, m.
    pub offset: Vector3<f64>,
    /// Gravity in the base frame, m/s² (must match the robot's).
    pub gravity: Vector3<f64>,
}

impl<R> WithPayload<R> {
    /// `robot` with `mass` kg at its tip-frame origin, gravity `[0, 0, −9.81]`.
    pub fn new(robot: R, mass: f64) -> Self {
        Self {
            robot,
            mass,
            offset: Vector3::zeros(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
        }
    }

    /// Moves the payload to `offset` in the tip frame.
    pub fn with_offset(mut self, offset: Vector3<f64>) -> Self {
        self.offset = offset;
        self
    }

    /// Sets the gravity vector (base frame).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Self {
        self.gravity = gravity;
        self
    }
}

impl<R> WithPayload<R> {
    /// Position of the payload and its full 6×N point Jacobian
    /// (`[J_c; J_ω]`, base axes).
    fn point_jacobian<const N: usize>(&self, q: &JointVector<N>) -> (Vector3<f64>, Jacobian<N>)
    where
        R: Kinematics<N>,
    {
        let (pose, mut j) = self.robot.fk_jacobian(q);
        let r = pose.rotation * self.offset;
        for i in 0..N {
            // v_c = v_tip + ω × r, column by column.
            let w: Vector3<f64> = j.fixed_view::<3, 1>(3, i).into_owned();
            let v: Vector3<f64> = j.fixed_view::<3, 1>(0, i) + w.cross(&r);
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
        }
        (pose.translation + r, j)
    }

    /// `J_c` (3×N) and `J̇_c` (3×N) at `(q, q̇)`.
    fn jc_jcdot<const N: usize>(
        &self,
        q: &JointVector<N>,
        qd: &JointVector<N>,
    ) -> (SMatrix<f64, 3, N>, SMatrix<f64, 3, N>)
    where
        R: Kinematics<N>,
    {
        let (_, j) = self.point_jacobian(q);
        let jd = jacobian_dot(&j, qd);
        (
            j.fixed_view::<3, N>(0, 0).into_owned(),
            jd.fixed_view::<3, N>(0, 0).into_owned(),
        )
    }
}

delegate_kinematics!(WithPayload);

impl<R: Dynamics<N>, const N: usize> Dynamics<N> for WithPayload<R> {
    fn mass_matrix(&self, q: &JointVector<N>) -> JointMatrix<N> {
        let (_, j) = self.point_jacobian(q);
        let jc = j.fixed_view::<3, N>(0, 0);
        self.robot.mass_matrix(q) + jc.transpose() * jc * self.mass
    }
    fn gravity(&self, q: &JointVector<N>) -> JointVector<N> {
        let (_, j) = self.point_jacobian(q);
        let jc = j.fixed_view::<3, N>(0, 0);
        self.robot.gravity(q) - jc.transpose() * self.gravity * self.mass
    }
    fn coriolis_matrix(&self, q: &JointVector<N>, qd: &JointVector<N>) -> JointMatrix<N> {
        let (jc, jcd) = self.jc_jcdot(q, qd);
        self.robot.coriolis_matrix(q, qd) + jc.transpose() * jcd * self.mass
    }
    fn inverse_dynamics(
        &self,
        q: &JointVector<N>,
        qd: &JointVector<N>,
        qdd: &JointVector<N>,
    ) -> JointVector<N> {
        let (jc, jcd) = self.jc_jcdot(q, qd);
        // The payload's Newton equation m (c̈ − g_vec), mapped to the joints by J_cᵀ.
        let acc = jc * qdd + jcd * qd - self.gravity;
        self.robot.inverse_dynamics(q, qd, qdd) + jc.transpose() * acc * self.mass
    }
    fn forward_dynamics(
        &self,
        q: &JointVector<N>,
        qd: &JointVector<N>,
        tau: &JointVector<N>,
    ) -> JointVector<N> {
        let (jc, jcd) = self.jc_jcdot(q, qd);
        let m = self.robot.mass_matrix(q) + jc.transpose() * jc * self.mass;
        // C q̇ + g of the loaded arm = ID(q, q̇, 0).
        let bias = self.robot.inverse_dynamics(q, qd, &JointVector::zeros())
            + jc.transpose() * (jcd * qd - self.gravity) * self.mass;
        let rhs = tau - bias;
        match m.cholesky() {
            Some(ch) => ch.solve(&rhs),
            // A mass matrix that is not positive definite is a model error;
            // NaN makes the simulator stop with a typed error, not a panic.
            None => JointVector::repeat(f64::NAN),
        }
    }
    fn kinetic_energy(&self, q: &JointVector<N>, qd: &JointVector<N>) -> f64 {
        let (_, j) = self.point_jacobian(q);
        let v = j.fixed_view::<3, N>(0, 0) * qd;
        self.robot.kinetic_energy(q, qd) + 0.5 * self.mass * v.norm_squared()
    }
    fn potential_energy(&self, q: &JointVector<N>) -> f64 {
        let (c, _) = self.point_jacobian(q);
        self.robot.potential_energy(q) - self.mass * self.gravity.dot(&c)
    }
}
