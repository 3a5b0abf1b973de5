//! Generic forward kinematics and geometric Jacobian over a [`Model`].

use nalgebra::Vector3;

use crate::robot::{Jacobian, JointVector};
use symdyn_model::{JointKind, LinkFrame, Model, RigidTransform};

/// Base-frame pose of every body at `q` (body `i` after joint `i`'s motion).
pub fn body_poses<const N: usize>(model: &Model, q: &JointVector<N>) -> [RigidTransform; N] {
    debug_assert_eq!(model.dof(), N);
    let mut poses = [RigidTransform::identity(); N];
    for (i, joint) in model.joints.iter().enumerate() {
        let local = joint.transform(q.as_slice());
        poses[i] = match joint.parent {
            Some(p) => poses[p].compose(&local),
            None => local,
        };
    }
    poses
}

/// Base → `link` pose at `q`.
pub fn fk<const N: usize>(model: &Model, link: &LinkFrame, q: &JointVector<N>) -> RigidTransform {
    match link.body {
        Some(b) => body_poses(model, q)[b].compose(&link.offset),
        None => link.offset,
    }
}

/// Pose of `link` and its geometric Jacobian (rows `vx vy vz wx wy wz`, base
/// axes, at the link origin) at `q`.
pub fn fk_jacobian<const N: usize>(
    model: &Model,
    link: &LinkFrame,
    q: &JointVector<N>,
) -> (RigidTransform, Jacobian<N>) {
    let mut jac = Jacobian::<N>::zeros();
    let Some(b) = link.body else {
        return (link.offset, jac);
    };
    let poses = body_poses(model, q);
    let tip = poses[b].compose(&link.offset);
    let mut cur = Some(b);
    while let Some(j) = cur {
        let joint = &model.joints[j];
        // The joint axis is fixed in the body frame it moves.
        let z: Vector3<f64> = poses[j].rotation * joint.axis;
        if joint.kind == JointKind::Prismatic {
            jac.fixed_view_mut::<3, 1>(0, j).copy_from(&z);
        } else {
            let v = z.cross(&(tip.translation - poses[j].translation));
            jac.fixed_view_mut::<3, 1>(0, j).copy_from(&v);
            jac.fixed_view_mut::<3, 1>(3, j).copy_from(&z);
        }
        cur = joint.parent;
    }
    (tip, jac)
}
