//! Derivatives of forward dynamics and the discrete-time linearisation of one
//! simulation step, for optimal control (iLQR/DDP, linear MPC).
//!
//! [`linearize`] returns the Jacobians `A = ∂x'/∂x`, `B = ∂x'/∂u` of the
//! step `x' = step(x, u)` with `x = (q, q̇)` and `u = τ`, exact for the
//! integrators of [`Simulator`](crate::simulate::Simulator): the chain rule is
//! carried through every stage of RK4 (or the one of semi-implicit Euler)
//! with the analytical `∂q̈/∂q`, `∂q̈/∂q̇`, `∂q̈/∂τ` of
//! [`DynamicsDerivatives`], so `A` and `B` are the derivatives of the very
//! function the simulator evaluates, not of the continuous dynamics.
//!
//! ```
//! use symdyn_runtime::linearize::{linearize, DynamicsDerivatives};
//! use symdyn_runtime::simulate::{Integrator, State};
//! use symdyn_runtime::{GenericRobot, JointVector, Model};
//!
//! let urdf = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
//!     <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
//!   <joint name="j" type="continuous"><parent link="base"/><child link="arm"/>
//!     <axis xyz="0 1 0"/></joint>
//! </robot>"#;
//! let robot = GenericRobot::<1>::new(Model::from_urdf_str(urdf, "pendulum.urdf")?, None)?;
//! let x = State::at_rest(JointVector::<1>::new(0.3));
//! let step = linearize(&robot, &x, &JointVector::zeros(), 1e-3, Integrator::Rk4);
//! // ∂q'/∂q̇ ≈ dt for a small step.
//! assert!((step.dq_dqd[(0, 0)] - 1e-3).abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use nalgebra::SMatrix;

use crate::robot::{Dynamics, JointMatrix, JointVector, Real};
use crate::simulate::{Integrator, Simulator, State};

/// `∂q̈/∂q`, `∂q̈/∂q̇`, `∂q̈/∂τ = M⁻¹` of forward dynamics at one state, in
/// the robot's scalar `T` (default `f64`; the linearisation and iLQR below
/// take `f64` robots).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardDynamicsDerivatives<const N: usize, T = f64> {
    /// `q̈ = FD(q, q̇, τ)`.
    pub qdd: JointVector<N, T>,
    /// `∂q̈/∂q`, `[(i, j)] = ∂q̈_i/∂q_j`.
    pub dqdd_dq: JointMatrix<N, T>,
    /// `∂q̈/∂q̇`.
    pub dqdd_dqd: JointMatrix<N, T>,
    /// `∂q̈/∂τ = M(q)⁻¹`.
    pub dqdd_dtau: JointMatrix<N, T>,
}

/// A robot whose forward dynamics has analytical derivatives: the generated
/// `forward_dynamics_derivatives` (modules generated with `--derivatives`,
/// [`impl_generated_derivatives!`](crate::impl_generated_derivatives)) or the
/// generic runtime's (`−M⁻¹ ∂ID` by the RSS 2018 recursions).
pub trait DynamicsDerivatives<const N: usize, T: Real = f64>: Dynamics<N, T> {
    /// `q̈` and its derivatives at `(q, q̇, τ)`.
    fn forward_dynamics_derivatives(
        &self,
        q: &JointVector<N, T>,
        qd: &JointVector<N, T>,
        tau: &JointVector<N, T>,
    ) -> ForwardDynamicsDerivatives<N, T>;
}

/// The Jacobians of one simulation step `(q, q̇) ↦ (q', q̇')` under a constant
/// torque `τ`: `A = [[dq_dq, dq_dqd], [dqd_dq, dqd_dqd]]`, `B = [[dq_dtau], [dqd_dtau]]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepJacobians<const N: usize> {
    /// The state after the step.
    pub next: State<N>,
    /// `∂q'/∂q`.
    pub dq_dq: JointMatrix<N>,
    /// `∂q'/∂q̇`.
    pub dq_dqd: JointMatrix<N>,
    /// `∂q̇'/∂q`.
    pub dqd_dq: JointMatrix<N>,
    /// `∂q̇'/∂q̇`.
    pub dqd_dqd: JointMatrix<N>,
    /// `∂q'/∂τ`.
    pub dq_dtau: JointMatrix<N>,
    /// `∂q̇'/∂τ`.
    pub dqd_dtau: JointMatrix<N>,
}

impl<const N: usize> StepJacobians<N> {
    /// The state matrix `A = ∂(q', q̇')/∂(q, q̇)`, `2N × 2N`, for the state
    /// `(q, q̇)` stacked. `NX` is `2 N` (stable Rust cannot write `2 * N` in a
    /// type); panics otherwise, a check that compiles away.
    pub fn a<const NX: usize>(&self) -> SMatrix<f64, NX, NX> {
        assert_eq!(NX, 2 * N, "StepJacobians::<N>::a::<NX> needs NX = 2 N");
        let mut a = SMatrix::<f64, NX, NX>::zeros();
        a.fixed_view_mut::<N, N>(0, 0).copy_from(&self.dq_dq);
        a.fixed_view_mut::<N, N>(0, N).copy_from(&self.dq_dqd);
        a.fixed_view_mut::<N, N>(N, 0).copy_from(&self.dqd_dq);
        a.fixed_view_mut::<N, N>(N, N).copy_from(&self.dqd_dqd);
        a
    }

    /// The input matrix `B = ∂(q', q̇')/∂τ`, `2N × N` (`NX = 2 N`, as for [`Self::a`]).
    pub fn b<const NX: usize>(&self) -> SMatrix<f64, NX, N> {
        assert_eq!(NX, 2 * N, "StepJacobians::<N>::b::<NX> needs NX = 2 N");
        let mut b = SMatrix::<f64, NX, N>::zeros();
        b.fixed_view_mut::<N, N>(0, 0).copy_from(&self.dq_dtau);
        b.fixed_view_mut::<N, N>(N, 0).copy_from(&self.dqd_dtau);
        b
    }
}

/// A quantity's derivatives with respect to the step's inputs `(q, q̇, τ)`.
#[derive(Clone, Copy)]
struct Sensitivity<const N: usize>([JointMatrix<N>; 3]);

impl<const N: usize> Sensitivity<N> {
    fn input(k: usize) -> Self {
        let mut s = [JointMatrix::zeros(); 3];
        s[k] = JointMatrix::identity();
        Self(s)
    }
    /// `self + h · other`.
    fn plus(&self, h: f64, other: &Self) -> Self {
        Self(core::array::from_fn(|k| self.0[k] + other.0[k] * h))
    }
}

/// `q̈` and its sensitivity at a stage whose `(q, q̇)` have sensitivities
/// `sq`, `sv`; viscous damping `b` enters as `τ − b∘q̇`.
fn stage<P: DynamicsDerivatives<N> + ?Sized, const N: usize>(
    plant: &P,
    damping: &JointVector<N>,
    (q, sq): (&JointVector<N>, &Sensitivity<N>),
    (qd, sv): (&JointVector<N>, &Sensitivity<N>),
    tau: &JointVector<N>,
) -> (JointVector<N>, Sensitivity<N>) {
    let applied = tau - damping.component_mul(qd);
    let d = plant.forward_dynamics_derivatives(q, qd, &applied);
    // ∂q̈/∂q̇ through the damping: − M⁻¹ diag(b).
    let mut dv = d.dqdd_dqd;
    for j in 0..N {
        for i in 0..N {
            dv[(i, j)] -= d.dqdd_dtau[(i, j)] * damping[j];
        }
    }
    let s = Sensitivity(core::array::from_fn(|k| {
        let mut m = d.dqdd_dq * sq.0[k] + dv * sv.0[k];
        if k == 2 {
            m += d.dqdd_dtau;
        }
        m
    }));
    (d.qdd, s)
}

/// [`linearize_damped`] without damping.
pub fn linearize<P: DynamicsDerivatives<N> + ?Sized, const N: usize>(
    plant: &P,
    x: &State<N>,
    u: &JointVector<N>,
    dt: f64,
    integrator: Integrator,
) -> StepJacobians<N> {
    linearize_damped(plant, x, u, dt, integrator, &JointVector::zeros())
}

/// The step of [`Simulator::step`](crate::simulate::Simulator::step) from
/// `x` under the applied torque `u` (held over the step), with viscous
/// damping `b` (the plant sees `u − b∘q̇`), and its exact Jacobians. Four
/// derivative evaluations for RK4, one for semi-implicit Euler; no
/// allocation.
pub fn linearize_damped<P: DynamicsDerivatives<N> + ?Sized, const N: usize>(
    plant: &P,
    x: &State<N>,
    u: &JointVector<N>,
    dt: f64,
    integrator: Integrator,
    damping: &JointVector<N>,
) -> StepJacobians<N> {
    let (q, qd) = (x.q, x.qd);
    let (sq, sv) = (Sensitivity::input(0), Sensitivity::input(1));
    let (q1, v1, s_q1, s_v1) = match integrator {
        Integrator::SemiImplicitEuler => {
            let (a, sa) = stage(plant, damping, (&q, &sq), (&qd, &sv), u);
            let v1 = qd + a * dt;
            let s_v1 = sv.plus(dt, &sa);
            (q + v1 * dt, v1, sq.plus(dt, &s_v1), s_v1)
        }
        Integrator::Rk4 => {
            // The same stages as Simulator::step: k_iq = v_i.
            let h = 0.5 * dt;
            let (k1, s_k1) = stage(plant, damping, (&q, &sq), (&qd, &sv), u);
            let (q2, s_q2) = (q + qd * h, sq.plus(h, &sv));
            let (v2, s_v2) = (qd + k1 * h, sv.plus(h, &s_k1));
            let (k2, s_k2) = stage(plant, damping, (&q2, &s_q2), (&v2, &s_v2), u);
            let (q3, s_q3) = (q + v2 * h, sq.plus(h, &s_v2));
            let (v3, s_v3) = (qd + k2 * h, sv.plus(h, &s_k2));
            let (k3, s_k3) = stage(plant, damping, (&q3, &s_q3), (&v3, &s_v3), u);
            let (q4, s_q4) = (q + v3 * dt, sq.plus(dt, &s_v3));
            let (v4, s_v4) = (qd + k3 * dt, sv.plus(dt, &s_k3));
            let (k4, s_k4) = stage(plant, damping, (&q4, &s_q4), (&v4, &s_v4), u);
            let w = dt / 6.0;
            let q1 = q + (qd + v2 * 2.0 + v3 * 2.0 + v4) * w;
            let v1 = qd + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * w;
            let s_q1 = sq
                .plus(w, &sv)
                .plus(2.0 * w, &s_v2)
                .plus(2.0 * w, &s_v3)
                .plus(w, &s_v4);
            let s_v1 = sv
                .plus(w, &s_k1)
                .plus(2.0 * w, &s_k2)
                .plus(2.0 * w, &s_k3)
                .plus(w, &s_k4);
            (q1, v1, s_q1, s_v1)
        }
    };
    StepJacobians {
        next: State {
            t: x.t + dt,
            q: q1,
            qd: v1,
        },
        dq_dq: s_q1.0[0],
        dq_dqd: s_q1.0[1],
        dq_dtau: s_q1.0[2],
        dqd_dq: s_v1.0[0],
        dqd_dqd: s_v1.0[1],
        dqd_dtau: s_v1.0[2],
    }
}

impl<P: DynamicsDerivatives<N> + ?Sized, const N: usize> Simulator<'_, P, N> {
    /// [`Simulator::step`] from `state` under the applied torque `tau` (already
    /// limited), with its exact Jacobians for this simulator's step, integrator
    /// and damping ([`linearize_damped`]). The state is not checked.
    pub fn linearize(&self, state: &State<N>, tau: &JointVector<N>) -> StepJacobians<N> {
        let c = self.config();
        linearize_damped(self.plant(), state, tau, c.dt, c.integrator, &c.damping)
    }
}
