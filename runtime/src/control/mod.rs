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

use crate::robot::{Dynamics, JointMatrix, JointVector, Real};

/// Produces the joint torque command from the measured state, once per
/// control period. Called by [`Simulator::run`](crate::simulate::Simulator::run).
///
/// Any `FnMut(f64, &JointVector<N, T>, &JointVector<N, T>) -> JointVector<N, T>`
/// closure is a controller too.
///
/// The scalar `T` of the state and the torque is `f64` unless named; every
/// controller here runs in `f32` as well, on a model implementing
/// `Dynamics<N, f32>`. Time stays `f64` whatever `T` is: it grows without
/// bound, and in `f32` a 1 ms step would lose 6 % of itself to rounding
/// after 1000 s (the spacing of `f32` there is 61 µs), which the integral of
/// [`Pid`] would feel.
pub trait Controller<const N: usize, T: Real = f64> {
    /// The torque command at time `t` (s) for the measured `q`, `q̇`.
    fn torque(
        &mut self,
        t: f64,
        q: &JointVector<N, T>,
        qd: &JointVector<N, T>,
    ) -> JointVector<N, T>;

    /// Clears internal state (integrators, last sample time). No-op by default.
    fn reset(&mut self) {}
}

impl<const N: usize, T: Real, F> Controller<N, T> for F
where
    F: FnMut(f64, &JointVector<N, T>, &JointVector<N, T>) -> JointVector<N, T>,
{
    fn torque(
        &mut self,
        t: f64,
        q: &JointVector<N, T>,
        qd: &JointVector<N, T>,
    ) -> JointVector<N, T> {
        self(t, q, qd)
    }
}

/// A desired joint state `(q_d, q̇_d, q̈_d)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointTarget<const N: usize, T = f64> {
    /// Desired position, rad (m for prismatic joints).
    pub q: JointVector<N, T>,
    /// Desired velocity.
    pub qd: JointVector<N, T>,
    /// Desired acceleration (feed-forward for [`ComputedTorque`]).
    pub qdd: JointVector<N, T>,
}

impl<const N: usize, T: Real> JointTarget<N, T> {
    /// Hold `q` at rest (zero desired velocity and acceleration).
    pub fn hold(q: JointVector<N, T>) -> Self {
        Self {
            q,
            qd: JointVector::zeros(),
            qdd: JointVector::zeros(),
        }
    }

    /// The same target in another scalar, each entry converted (rounded to
    /// nearest from `f64` to `f32`): how an `f64` plan feeds an `f32`
    /// controller.
    pub fn cast<U: Real>(&self) -> JointTarget<N, U> {
        let c = |v: &JointVector<N, T>| v.map(|x| U::of_f64(x.as_f64()));
        JointTarget {
            q: c(&self.q),
            qd: c(&self.qd),
            qdd: c(&self.qdd),
        }
    }
}

/// A desired joint motion: `(q_d, q̇_d, q̈_d)` as a function of time (`f64`
/// seconds, see [`Controller`]).
pub trait Reference<const N: usize, T: Real = f64> {
    /// The desired state at time `t` (s).
    fn at(&self, t: f64) -> JointTarget<N, T>;
}

/// A constant set-point.
impl<const N: usize, T: Real> Reference<N, T> for JointTarget<N, T> {
    fn at(&self, _t: f64) -> JointTarget<N, T> {
        *self
    }
}

impl<const N: usize, T: Real, R: Reference<N, T> + ?Sized> Reference<N, T> for &R {
    fn at(&self, t: f64) -> JointTarget<N, T> {
        (**self).at(t)
    }
}

/// An `f64` [`Reference`] seen in another scalar: each target is rounded
/// (to `f32`, say) as it is read, so a plan made in `f64` drives an `f32`
/// controller.
#[derive(Debug, Clone, Copy)]
pub struct CastReference<R>(pub R);

impl<const N: usize, U: Real, R: Reference<N>> Reference<N, U> for CastReference<R> {
    fn at(&self, t: f64) -> JointTarget<N, U> {
        self.0.at(t).cast()
    }
}

/// Diagonal PD gains: `kp` (stiffness `K`) and `kd` (damping `D`).
///
/// For [`PdGravity`] and [`Pid`] the gains are torques per error (N·m/rad,
/// N·m·s/rad); for [`ComputedTorque`] they are accelerations per error
/// (1/s², 1/s), because its feedback is multiplied by `M(q)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains<const N: usize, T = f64> {
    /// Proportional gain per joint.
    pub kp: JointVector<N, T>,
    /// Derivative gain per joint.
    pub kd: JointVector<N, T>,
}

impl<const N: usize, T: Real> Gains<N, T> {
    /// The same `kp`, `kd` on every joint.
    pub fn uniform(kp: T, kd: T) -> Self {
        Self {
            kp: JointVector::repeat(kp),
            kd: JointVector::repeat(kd),
        }
    }

    /// Acceleration-level gains for [`ComputedTorque`]: each joint's error
    /// obeys `ë + 2ζω ė + ω² e = 0`.
    pub fn from_natural_frequency(omega: T, zeta: T) -> Self {
        Self::uniform(omega * omega, T::of_f64(2.0) * zeta * omega)
    }

    /// Torque-level gains for [`PdGravity`] / [`Pid`] that give joint `i`
    /// natural frequency `omega` and damping ratio `zeta` *if it moved alone*
    /// with inertia `M_ii`: `kp_i = M_ii ω²`, `kd_i = 2 ζ M_ii ω`.
    ///
    /// Scaling by the diagonal of the mass matrix (at the pose being held)
    /// keeps the wrist joints, whose inertia is 10² to 10⁴ times smaller than
    /// the shoulder's (UR5e), from being overdamped or, at a fixed control
    /// rate, unstable.
    pub fn from_mass_matrix(m: &JointMatrix<N, T>, omega: T, zeta: T) -> Self {
        let d = m.diagonal();
        Self {
            kp: d * (omega * omega),
            kd: d * (T::of_f64(2.0) * zeta * omega),
        }
    }

    /// [`from_mass_matrix`](Self::from_mass_matrix) at `q` for `model`.
    pub fn for_pose<M: Dynamics<N, T> + ?Sized>(
        model: &M,
        q: &JointVector<N, T>,
        omega: T,
        zeta: T,
    ) -> Self {
        Self::from_mass_matrix(&model.mass_matrix(q), omega, zeta)
    }

    /// The same gains in another scalar, each entry converted.
    pub fn cast<U: Real>(&self) -> Gains<N, U> {
        Gains {
            kp: self.kp.map(|x| U::of_f64(x.as_f64())),
            kd: self.kd.map(|x| U::of_f64(x.as_f64())),
        }
    }
}

/// The steady-state error that PD with imperfect gravity compensation settles
/// at, to first order: `e_ss ≈ K⁻¹ (g(q_d) − ĝ(q_d))` (element-wise for a
/// diagonal `K`). At equilibrium `q̇ = 0` and `ĝ(q) + K e = g(q)`.
pub fn predicted_steady_state_error<const N: usize, T: Real>(
    kp: &JointVector<N, T>,
    g_true: &JointVector<N, T>,
    g_model: &JointVector<N, T>,
) -> JointVector<N, T> {
    (g_true - g_model).component_div(kp)
}

/// The steady-state error that computed torque with imperfect gravity
/// settles at, to first order: at rest `M̂ Kp e + ĝ = g`, so
/// `e = Kp⁻¹ M̂⁻¹ (g − ĝ)` (element-wise `Kp`, `M̂` the model's mass matrix
/// at the target). `None` when `M̂` is not positive definite.
pub fn computed_torque_steady_state_error<const N: usize, T: Real>(
    m_model: &JointMatrix<N, T>,
    kp: &JointVector<N, T>,
    g_true: &JointVector<N, T>,
    g_model: &JointVector<N, T>,
) -> Option<JointVector<N, T>> {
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
