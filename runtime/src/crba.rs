//! The composite-rigid-body algorithm for the joint-space mass matrix
//! (Featherstone, *Rigid Body Dynamics Algorithms*, §6.2), for kinematic trees:
//! `symdyn_algorithms::crba` through [`crate::floating::crba`] with `NQ = NV = N`.

use crate::robot::{JointMatrix, JointVector};
use symdyn_model::Model;

/// The joint-space mass matrix `M(q)`, symmetric positive semi-definite
/// (definite unless some joint moves no mass, see
/// [`try_forward_dynamics`](crate::forward_dynamics::try_forward_dynamics)).
///
/// `M_ij = S_iᵀ I^c_j S_j` for `i` an ancestor of `j` (or `i = j`), where `I^c_j`
/// is the inertia of the whole subtree under joint `j`; entries of joints on
/// different branches are zero. Walking up the parent array from each body
/// visits exactly the non-zero entries, so the cost is `O(N d)` for tree depth `d`.
/// No allocation.
///
/// # Panics
/// If `model.dof() != N`.
pub fn crba<const N: usize>(model: &Model, q: &JointVector<N>) -> JointMatrix<N> {
    assert_eq!(model.dof(), N, "model DoF does not match N");
    crate::floating::crba::<N, N>(model, q)
}
