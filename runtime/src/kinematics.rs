//! Generic forward kinematics and geometric Jacobian over a [`Model`], for one
//! coordinate per body: `symdyn_algorithms::kinematics` through
//! [`crate::floating`] with `NQ = NV = N`.

use crate::robot::{Jacobian, JointVector};
use symdyn_model::{LinkFrame, Model, RigidTransform};

/// Base-frame pose of every body at `q` (body `i` after joint `i`'s motion).
pub fn body_poses<const N: usize>(model: &Model, q: &JointVector<N>) -> [RigidTransform; N] {
    crate::floating::body_poses::<N, N>(model, q)
}

/// Base-frame pose of `link` at `q`.
pub fn fk<const N: usize>(model: &Model, link: &LinkFrame, q: &JointVector<N>) -> RigidTransform {
    crate::floating::fk::<N, N>(model, link, q)
}

/// Pose of `link` and its geometric Jacobian (rows `vx vy vz wx wy wz`, base
/// axes, at the link origin).
pub fn fk_jacobian<const N: usize>(
    model: &Model,
    link: &LinkFrame,
    q: &JointVector<N>,
) -> (RigidTransform, Jacobian<N>) {
    crate::floating::fk_jacobian::<N, N>(model, link, q)
}
