//! The composite-rigid-body algorithm for the joint-space mass matrix
//! (Featherstone, *Rigid Body Dynamics Algorithms*, §6.2), for kinematic trees.

use crate::robot::{JointMatrix, JointVector};
use symdyn_model::{Model, RigidTransform};
use symdyn_model::{Motion, SpatialInertia};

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
    let x: [RigidTransform; N] = core::array::from_fn(|i| model.joints[i].transform(q.as_slice()));
    let s: [Motion; N] = core::array::from_fn(|i| model.joints[i].motion_subspace());
    // Composite inertias start as the bodies' own and grow as children are folded in.
    let mut composite: [SpatialInertia; N] =
        core::array::from_fn(|i| SpatialInertia::from(&model.joints[i].inertia));
    let mut m = JointMatrix::<N>::zeros();
    // Children follow their parents, so in reverse order every subtree is
    // complete by the time its root is reached.
    for i in (0..N).rev() {
        let mut f = composite[i] * s[i];
        m[(i, i)] = s[i].dot(&f);
        let mut j = i;
        while let Some(p) = model.joints[j].parent {
            f = x[j].act_force(&f);
            j = p;
            let mij = s[j].dot(&f);
            m[(i, j)] = mij;
            m[(j, i)] = mij;
        }
        if let Some(p) = model.joints[i].parent {
            let moved = x[i].act_inertia(&composite[i]);
            composite[p] += moved;
        }
    }
    m
}
