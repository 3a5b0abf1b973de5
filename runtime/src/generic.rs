//! [`GenericRobot`]: the robot traits over a [`Model`] loaded at run time.

use nalgebra::Vector3;

use crate::forward_dynamics::ForwardDynamicsError;
use crate::linearize::{DynamicsDerivatives, ForwardDynamicsDerivatives};
use crate::robot::{Dynamics, Jacobian, JointMatrix, JointVector, Kinematics};
use crate::{coriolis, crba, energy, forward_dynamics, kinematics, rnea, rnea_derivatives};
use symdyn_model::{LinkFrame, Model, RigidTransform};
use symdyn_model::{ModelError, ModelErrorKind};

/// Default gravity in the base frame, m/s².
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// A robot whose kinematics and dynamics are computed by the generic
/// algorithms of this crate from a [`Model`]; `N` must equal the model's DoF.
#[derive(Debug, Clone)]
pub struct GenericRobot<const N: usize> {
    model: Model,
    tip: LinkFrame,
    gravity: Vector3<f64>,
}

impl<const N: usize> GenericRobot<N> {
    /// Wraps `model` with the tip link `tip` (or the single leaf when `None`).
    pub fn new(model: Model, tip: Option<&str>) -> Result<Self, ModelError> {
        // The generic algorithms walk one coordinate per body; mimic joints
        // (no coordinate of their own) are for the generated code.
        let mimics: Vec<String> = model
            .mimic_joints()
            .map(|j| format!("\"{}\"", j.name.escape_debug()))
            .collect();
        if !mimics.is_empty() {
            return Err(ModelError::new(
                &model.source,
                "robot",
                ModelErrorKind::Mimic,
                format!(
                    "has mimic joints ({}); the generic runtime models independent joints only: generate code for the robot (its dynamics are those of the independent joints), or use Model::without_mimics with Model::mimic_map",
                    mimics.join(", ")
                ),
            ));
        }
        if model.is_floating() {
            return Err(ModelError::new(
                &model.source,
                "robot",
                ModelErrorKind::DofMismatch,
                format!(
                    "has a floating base (nq = {}, nv = {}); GenericRobot is for fixed bases: use symdyn_runtime::floating, whose functions take q and v of their own lengths",
                    model.nq(),
                    model.nv()
                ),
            ));
        }
        if model.dof() != N {
            return Err(ModelError::new(
                &model.source,
                "robot",
                ModelErrorKind::DofMismatch,
                format!(
                    "has {} moving joints, but this robot type is for {N}",
                    model.dof()
                ),
            ));
        }
        let tip = model.tip(tip)?.clone();
        Ok(Self {
            model,
            tip,
            gravity: Vector3::from(DEFAULT_GRAVITY),
        })
    }

    /// Replaces the gravity vector (base frame, m/s²).
    pub fn with_gravity(mut self, gravity: [f64; 3]) -> Self {
        self.gravity = Vector3::from(gravity);
        self
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The tip frame.
    pub fn tip(&self) -> &LinkFrame {
        &self.tip
    }

    /// Gravity in the base frame.
    pub fn gravity_vector(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Forward dynamics that reports a singular mass matrix (a joint that
    /// moves no mass) instead of locking that joint as
    /// [`Dynamics::forward_dynamics`] does; see
    /// [`forward_dynamics::try_forward_dynamics`].
    pub fn try_forward_dynamics(
        &self,
        q: &JointVector<N>,
        qd: &JointVector<N>,
        tau: &JointVector<N>,
    ) -> Result<JointVector<N>, ForwardDynamicsError> {
        forward_dynamics::try_forward_dynamics(&self.model, &self.gravity, q, qd, tau)
    }

    /// The Christoffel symbols `Γ[i][j][k]` at `q`; see [`coriolis::christoffel`].
    pub fn christoffel(&self, q: &JointVector<N>) -> [[[f64; N]; N]; N] {
        coriolis::christoffel(&self.model, q)
    }
}

impl<const N: usize> Kinematics<N> for GenericRobot<N> {
    fn joint_names(&self) -> [&str; N] {
        core::array::from_fn(|i| self.model.joints[i].name.as_str())
    }
    fn q_min(&self) -> JointVector<N> {
        JointVector::from_fn(|i, _| self.model.joints[i].lower)
    }
    fn q_max(&self) -> JointVector<N> {
        JointVector::from_fn(|i, _| self.model.joints[i].upper)
    }
    fn fk(&self, q: &JointVector<N>) -> RigidTransform {
        kinematics::fk(&self.model, &self.tip, q)
    }
    fn jacobian(&self, q: &JointVector<N>) -> Jacobian<N> {
        kinematics::fk_jacobian(&self.model, &self.tip, q).1
    }
    fn fk_jacobian(&self, q: &JointVector<N>) -> (RigidTransform, Jacobian<N>) {
        kinematics::fk_jacobian(&self.model, &self.tip, q)
    }
}

/// The generic algorithms of this crate, with the robot's gravity vector.
impl<const N: usize> Dynamics<N> for GenericRobot<N> {
    /// By the composite-rigid-body algorithm, [`crba::crba`].
    fn mass_matrix(&self, q: &JointVector<N>) -> JointMatrix<N> {
        crba::crba(&self.model, q)
    }
    /// `RNE(q, 0, 0)`, [`rnea::generalized_gravity`].
    fn gravity(&self, q: &JointVector<N>) -> JointVector<N> {
        rnea::generalized_gravity(&self.model, &self.gravity, q)
    }
    /// Exact, by [`coriolis::coriolis_matrix`].
    fn coriolis_matrix(&self, q: &JointVector<N>, qd: &JointVector<N>) -> JointMatrix<N> {
        coriolis::coriolis_matrix(&self.model, q, qd)
    }
    /// By recursive Newton–Euler, [`rnea::rnea`].
    fn inverse_dynamics(
        &self,
        q: &JointVector<N>,
        qd: &JointVector<N>,
        qdd: &JointVector<N>,
    ) -> JointVector<N> {
        rnea::rnea(&self.model, &self.gravity, q, qd, qdd)
    }
    /// By CRBA and Cholesky, [`forward_dynamics::forward_dynamics`]: joints
    /// that move no mass (singular `M`) are locked, `q̈_j = 0`. Use
    /// [`GenericRobot::try_forward_dynamics`] to be told instead.
    fn forward_dynamics(
        &self,
        q: &JointVector<N>,
        qd: &JointVector<N>,
        tau: &JointVector<N>,
    ) -> JointVector<N> {
        forward_dynamics::forward_dynamics(&self.model, &self.gravity, q, qd, tau)
    }
    /// From the bodies' spatial velocities, [`energy::kinetic_energy`].
    fn kinetic_energy(&self, q: &JointVector<N>, qd: &JointVector<N>) -> f64 {
        energy::kinetic_energy(&self.model, q, qd)
    }
    /// [`energy::potential_energy`] with the robot's gravity.
    fn potential_energy(&self, q: &JointVector<N>) -> f64 {
        energy::potential_energy(&self.model, &self.gravity, q)
    }
}

/// `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = FD(q, q̇, τ)`, with `∂τ/∂x` from
/// [`rnea_derivatives::rnea_derivatives`] and a Cholesky factorisation of `M`.
/// Where `M` is singular (a joint that moves no mass), the joints that
/// [`forward_dynamics`](Dynamics::forward_dynamics) locks are locked here too:
/// their rows of `M⁻¹` are zero.
impl<const N: usize> DynamicsDerivatives<N> for GenericRobot<N> {
    fn forward_dynamics_derivatives(
        &self,
        q: &JointVector<N>,
        qd: &JointVector<N>,
        tau: &JointVector<N>,
    ) -> ForwardDynamicsDerivatives<N> {
        let qdd = self.forward_dynamics(q, qd, tau);
        let d = rnea_derivatives::rnea_derivatives(&self.model, &self.gravity, q, qd, &qdd);
        // Column by column, with the locking of forward_dynamics.
        let mut inverse = JointMatrix::<N>::zeros();
        for j in 0..N {
            let mut e = JointVector::<N>::zeros();
            e[j] = 1.0;
            let x = forward_dynamics::solve_locking(&d.mass_matrix, &e);
            inverse.set_column(j, &x);
        }
        ForwardDynamicsDerivatives {
            qdd,
            dqdd_dq: -inverse * d.dtau_dq,
            dqdd_dqd: -inverse * d.dtau_dqd,
            dqdd_dtau: inverse,
        }
    }
}
