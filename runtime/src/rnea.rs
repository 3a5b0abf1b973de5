//! Recursive Newton–Euler inverse dynamics (Featherstone, *Rigid Body
//! Dynamics Algorithms*, §5.3), in body coordinates, for one coordinate per
//! body: `symdyn_algorithms::rnea` through [`crate::floating::rnea`] with
//! `NQ = NV = N`.

use nalgebra::Vector3;

use crate::robot::JointVector;
use symdyn_model::Model;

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
    crate::floating::rnea::<N, N>(model, gravity, q, qd, qdd)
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
