//! Recursive Newton–Euler inverse dynamics (Featherstone, *Rigid Body
//! Dynamics Algorithms*, §5.3), in body coordinates.

use nalgebra::Vector3;

use crate::robot::JointVector;
use symdyn_model::{Force, Motion, SpatialInertia};
use symdyn_model::{Model, RigidTransform};

/// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` by the recursive
/// Newton–Euler algorithm.
///
/// `gravity` is the gravitational acceleration in base coordinates (e.g.
/// `[0, 0, −9.81]`). It enters as a fictitious acceleration `−g` of the base,
/// which every body inherits, so no per-body gravity force is needed.
///
/// Cost `O(N)`; no allocation.
///
/// # Panics
/// If `model.dof() != N`.
pub fn rnea<const N: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &JointVector<N>,
    qd: &JointVector<N>,
    qdd: &JointVector<N>,
) -> JointVector<N> {
    assert_eq!(model.dof(), N, "model DoF does not match N");
    let base_acceleration = Motion::new(Vector3::zeros(), -gravity);
    // Parent → body transforms, kept for the backward pass.
    let mut x = [RigidTransform::identity(); N];
    let mut v = [Motion::zero(); N];
    let mut a = [Motion::zero(); N];
    let mut f = [Force::zero(); N];
    // Forward pass: velocities, accelerations and the net force each body needs.
    for i in 0..N {
        let joint = &model.joints[i];
        x[i] = joint.transform(q.as_slice());
        let s = joint.motion_subspace();
        let vj = s * qd[i];
        let (v_parent, a_parent) = match joint.parent {
            Some(p) => (v[p], a[p]),
            None => (Motion::zero(), base_acceleration),
        };
        v[i] = x[i].inv_act_motion(&v_parent) + vj;
        // S is constant in body coordinates, so d/dt (S q̇) = S q̈ + v × S q̇.
        a[i] = x[i].inv_act_motion(&a_parent) + s * qdd[i] + v[i].cross(&vj);
        let inertia = SpatialInertia::from(&joint.inertia);
        f[i] = inertia * a[i] + v[i].cross_force(&(inertia * v[i]));
    }
    // Backward pass: each joint transmits the force of its whole subtree.
    let mut tau = JointVector::<N>::zeros();
    for i in (0..N).rev() {
        let joint = &model.joints[i];
        tau[i] = joint.motion_subspace().dot(&f[i]);
        if let Some(p) = joint.parent {
            let to_parent = x[i].act_force(&f[i]);
            f[p] += to_parent;
        }
    }
    tau
}

/// Velocity-dependent and gravity torques `C(q, q̇) q̇ + g(q) = RNE(q, q̇, 0)`
/// (Pinocchio's "nonlinear effects"): the bias that forward dynamics subtracts.
///
/// # Panics
/// If `model.dof() != N`.
pub fn nonlinear_effects<const N: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &JointVector<N>,
    qd: &JointVector<N>,
) -> JointVector<N> {
    rnea(model, gravity, q, qd, &JointVector::<N>::zeros())
}

/// Gravity torques `g(q) = RNE(q, 0, 0) = ∂U/∂q`.
///
/// # Panics
/// If `model.dof() != N`.
pub fn generalized_gravity<const N: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &JointVector<N>,
) -> JointVector<N> {
    let zero = JointVector::<N>::zeros();
    rnea(model, gravity, q, &zero, &zero)
}
