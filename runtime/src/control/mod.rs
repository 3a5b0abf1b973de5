//! Joint-space controllers (lecture section 3) and model-mismatch wrappers.
//!
//! - [`PdGravity`]: gravity-compensated PD, `τ = ĝ(q) + K e + D ė`, the
//!   lecture's "joint compliance" controller. Exponentially stable when
//!   `ĝ = g`; with `ĝ ≠ g` the equilibrium moves to `K e = g − ĝ`.
//! - [`Pid`]: the same plus `I ∫e dt`, with a clamped integral (anti-windup);
//!   it rejects the constant disturbance `g − ĝ`.
//! - [`ComputedTorque`]: `τ = M(q)(q̈_d + Kp e + Kd ė) + C(q, q̇) q̇ + g(q)`,
//!   which makes the error dynamics `ë + Kd ė + Kp e = 0` exactly when the
//!   model is exact.
//!
//! Errors are `e = q_d − q`, `ė = q̇_d − q̇`. Gains are diagonal (one value per
//! joint), stored as [`JointVector`]s.
//!
//! Every controller holds a *model* (any [`Dynamics`]) that may differ from the
//! simulated *plant*: wrap the model in [`ScaledGravity`] (`ĝ = α g`) or the
//! plant in [`WithPayload`] (an unmodelled point mass at the tip) to reproduce
//! the lecture's claims about imperfect gravity compensation.
//!
//! No controller allocates on the heap in [`Controller::torque`].
//!
//! ```
//! use symdyn_runtime::control::{Controller, Gains, PdGravity, JointTarget};
//! use symdyn_runtime::{Dynamics, JointVector, Kinematics, JointMatrix, Jacobian, RigidTransform};
//! // A 1-DoF pendulum model: M = 1, g(q) = 9.81 sin q.
//! struct Pendulum;
//! impl Kinematics<1> for Pendulum {
//!     fn joint_names(&self) -> [&str; 1] { ["j"] }
//!     fn q_min(&self) -> JointVector<1> { [-10.0].into() }
//!     fn q_max(&self) -> JointVector<1> { [10.0].into() }
//!     fn fk(&self, _q: &JointVector<1>) -> RigidTransform { RigidTransform::identity() }
//!     fn jacobian(&self, _q: &JointVector<1>) -> Jacobian<1> { Jacobian::zeros() }
//! }
//! impl Dynamics<1> for Pendulum {
//!     fn mass_matrix(&self, _q: &JointVector<1>) -> JointMatrix<1> { JointMatrix::identity() }
//!     fn gravity(&self, q: &JointVector<1>) -> JointVector<1> { [9.81 * q[0].sin()].into() }
//!     fn coriolis_matrix(&self, _q: &JointVector<1>, _qd: &JointVector<1>) -> JointMatrix<1> { JointMatrix::zeros() }
//!     fn inverse_dynamics(&self, q: &JointVector<1>, _qd: &JointVector<1>, qdd: &JointVector<1>) -> JointVector<1> { qdd + self.gravity(q) }
//!     fn forward_dynamics(&self, q: &JointVector<1>, _qd: &JointVector<1>, tau: &JointVector<1>) -> JointVector<1> { tau - self.gravity(q) }
//!     fn kinetic_energy(&self, _q: &JointVector<1>, qd: &JointVector<1>) -> f64 { 0.5 * qd[0] * qd[0] }
//!     fn potential_energy(&self, q: &JointVector<1>) -> f64 { -9.81 * q[0].cos() }
//! }
//! let target = JointTarget::hold([0.5].into());
//! let mut pd = PdGravity::new(&Pendulum, target, Gains::uniform(100.0, 20.0));
//! // At the target and at rest the controller outputs exactly the gravity torque.
//! let tau = pd.torque(0.0, &[0.5].into(), &[0.0].into());
//! assert!((tau[0] - 9.81 * 0.5f64.sin()).abs() < 1e-12);
//! ```

mod computed_torque;
mod mismatch;
mod pd;
mod pid;

pub use computed_torque::ComputedTorque;
pub use mismatch::{ScaledGravity, WithPayload};
pub use pd::PdGravity;
pub use pid::{Pid, PidGains};

use crate::robot::{Dynamics, JointMatrix, JointVector};

/// Produces the joint torque command from the measured state, once per
/// control period. Called by [`Simulator::run`](crate::simulate::Simulator::run).
///
/// Any `FnMut(f64, &JointVector<N>, &JointVector<N>) -> JointVector<N>`
/// closure is a controller too.
pub trait Controller<const N: usize> {
    /// The torque command at time `t` (s) for the measured `q`, `q̇`.
    fn torque(&mut self, t: f64, q: &JointVector<N>, qd: &JointVector<N>) -> JointVector<N>;

    /// Clears internal state (integrators, last sample time). No-op by default.
    fn reset(&mut self) {}
}

impl<const N: usize, F> Controller<N> for F
where
    F: FnMut(f64, &JointVector<N>, &JointVector<N>) -> JointVector<N>,
{
    fn torque(&mut self, t: f64, q: &JointVector<N>, qd: &JointVector<N>) -> JointVector<N> {
        self(t, q, qd)
    }
}

/// A desired joint state `(q_d, q̇_d, q̈_d)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTarget<const N: usize> {
    /// Desired position, rad (m for prismatic joints).
    pub q: JointVector<N>,
    /// Desired velocity.
    pub qd: JointVector<N>,
    /// Desired acceleration (feed-forward for [`ComputedTorque`]).
    pub qdd: JointVector<N>,
}

impl<const N: usize> JointTarget<N> {
    /// Hold `q` at rest (zero desired velocity and acceleration).
    pub fn hold(q: JointVector<N>) -> Self {
        Self {
            q,
            qd: JointVector::zeros(),
            qdd: JointVector::zeros(),
        }
    }
}

/// A desired joint motion: `(q_d, q̇_d, q̈_d)` as a function of time.
pub trait Reference<const N: usize> {
    /// The desired state at time `t` (s).
    fn at(&self, t: f64) -> JointTarget<N>;
}

/// A constant set-point.
impl<const N: usize> Reference<N> for JointTarget<N> {
    fn at(&self, _t: f64) -> JointTarget<N> {
        *self
    }
}

impl<const N: usize, T: Reference<N> + ?Sized> Reference<N> for &T {
    fn at(&self, t: f64) -> JointTarget<N> {
        (**self).at(t)
    }
}

/// Diagonal PD gains: `kp` (stiffness `K`) and `kd` (damping `D`).
///
/// For [`PdGravity`] and [`Pid`] the gains are torques per error (N·m/rad,
/// N·m·s/rad); for [`ComputedTorque`] they are accelerations per error
/// (1/s², 1/s), because its feedback is multiplied by `M(q)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains<const N: usize> {
    /// Proportional gain per joint.
    pub kp: JointVector<N>,
    /// Derivative gain per joint.
    pub kd: JointVector<N>,
}

impl<const N: usize> Gains<N> {
    /// The same `kp`, `kd` on every joint.
    pub fn uniform(kp: f64, kd: f64) -> Self {
        Self {
            kp: JointVector::repeat(kp),
            kd: JointVector::repeat(kd),
        }
    }

    /// Acceleration-level gains for [`ComputedTorque`]: each joint's error
    /// obeys `ë + 2ζω ė + ω² e = 0`.
    pub fn from_natural_frequency(omega: f64, zeta: f64) -> Self {
        Self::uniform(omega * omega, 2.0 * zeta * omega)
    }

    /// Torque-level gains for [`PdGravity`] / [`Pid`] that give joint `i`
    /// natural frequency `omega` and damping ratio `zeta` *if it moved alone*
    /// with inertia `M_ii`: `kp_i = M_ii ω²`, `kd_i = 2 ζ M_ii ω`.
    ///
    /// Scaling by the diagonal of the mass matrix (at the pose being held)
    /// keeps the wrist joints, whose inertia is 10² to 10⁴ times smaller than
    /// the shoulder's (UR5e), from being overdamped or, at a fixed control
    /// rate, unstable.
    pub fn from_mass_matrix(m: &JointMatrix<N>, omega: f64, zeta: f64) -> Self {
        let d = m.diagonal();
        Self {
            kp: d * (omega * omega),
            kd: d * (2.0 * zeta * omega),
        }
    }

    /// [`from_mass_matrix`](Self::from_mass_matrix) at `q` for `model`.
    pub fn for_pose<M: Dynamics<N> + ?Sized>(
        model: &M,
        q: &JointVector<N>,
        omega: f64,
        zeta: f64,
    ) -> Self {
        Self::from_mass_matrix(&model.mass_matrix(q), omega, zeta)
    }
}

/// The steady-state error that PD with imperfect gravity compensation settles
/// at, to first order: `e_ss ≈ K⁻¹ (g(q_d) − ĝ(q_d))` (element-wise for a
/// diagonal `K`). At equilibrium `q̇ = 0` and `ĝ(q) + K e = g(q)`.
pub fn predicted_steady_state_error<const N: usize>(
    kp: &JointVector<N>,
    g_true: &JointVector<N>,
    g_model: &JointVector<N>,
) -> JointVector<N> {
    (g_true - g_model).component_div(kp)
}

/// The steady-state error that computed torque with imperfect gravity
/// settles at, to first order: at rest `M̂ Kp e + ĝ = g`, so
/// `e = Kp⁻¹ M̂⁻¹ (g − ĝ)` (element-wise `Kp`, `M̂` the model's mass matrix
/// at the target). `None` when `M̂` is not positive definite.
pub fn computed_torque_steady_state_error<const N: usize>(
    m_model: &JointMatrix<N>,
    kp: &JointVector<N>,
    g_true: &JointVector<N>,
    g_model: &JointVector<N>,
) -> Option<JointVector<N>> {
    m_model
        .cholesky()
        .map(|c| c.solve(&(g_true - g_model)).component_div(kp))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn computed_torque_settles_where_the_gravity_error_is_balanced() {
        let m = JointMatrix::<2>::new(2.0, 0.5, 0.5, 1.0);
        let kp = JointVector::<2>::new(400.0, 100.0);
        let (g, g_hat) = (
            JointVector::<2>::new(10.0, 3.0),
            JointVector::<2>::new(9.0, 3.5),
        );
        let e = computed_torque_steady_state_error(&m, &kp, &g, &g_hat).unwrap();
        // The balance it is derived from: M̂ Kp e = g − ĝ.
        let r = m * e.component_mul(&kp) - (g - g_hat);
        assert!(r.amax() < 1e-12, "{r}");
        // Exact gravity: no error. No positive-definite mass matrix: no prediction.
        assert_eq!(
            computed_torque_steady_state_error(&m, &kp, &g, &g),
            Some(JointVector::zeros())
        );
        let singular = JointMatrix::<2>::new(1.0, 1.0, 1.0, 1.0);
        assert_eq!(
            computed_torque_steady_state_error(&singular, &kp, &g, &g_hat),
            None
        );
    }
}
