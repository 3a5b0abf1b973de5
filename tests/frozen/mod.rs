//! Frozen reference: the runtime's kinematics, RNEA and CRBA as they were
//! before the algorithms were written once over a scalar (the f64-only,
//! nalgebra implementations over `Joint::transform` and
//! `Joint::motion_column`). The runtime and the generator now share one
//! source, so comparing them checks the scalar, not the algorithm; this copy
//! shares no code with `symdyn_algorithms` and stays as an oracle.
//!
//! Do not edit it to make a test pass: a disagreement is a bug in one of the
//! two, to be found.
#![allow(dead_code)]

use nalgebra::{SMatrix, SVector, Vector3};

use symdyn_model::{Force, Joint, LinkFrame, Model, Motion, RigidTransform, SpatialInertia};

/// `NV`-vector.
pub type VelocityVector<const NV: usize> = SVector<f64, NV>;
/// `NV × NV` matrix.
pub type VelocityMatrix<const NV: usize> = SMatrix<f64, NV, NV>;

fn check<const NQ: usize, const NV: usize>(model: &Model) {
    assert_eq!(model.nq(), NQ, "model nq does not match NQ");
    assert_eq!(model.nv(), NV, "model nv does not match NV");
    assert!(
        model.mimic_joints().next().is_none(),
        "the generic algorithms model independent joints only"
    );
}

/// `S v_j`: the joint's velocity from a velocity-sized vector.
fn joint_motion<const NV: usize>(joint: &Joint, x: &VelocityVector<NV>) -> Motion {
    joint
        .v_range()
        .enumerate()
        .fold(Motion::zero(), |m, (k, i)| {
            m + joint.motion_column(k) * x[i]
        })
}

/// Parent → body transforms at `q`.
fn local_transforms<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
) -> [RigidTransform; NV] {
    let mut x = [RigidTransform::identity(); NV];
    for (i, joint) in model.joints.iter().enumerate() {
        x[i] = joint.transform(q.as_slice());
    }
    x
}

/// World pose of every body at `q` (entries past `model.bodies()` are identity).
pub fn body_poses<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
) -> [RigidTransform; NV] {
    check::<NQ, NV>(model);
    let local = local_transforms::<NQ, NV>(model, q);
    let mut poses = [RigidTransform::identity(); NV];
    for (i, joint) in model.joints.iter().enumerate() {
        poses[i] = match joint.parent {
            Some(p) => poses[p].compose(&local[i]),
            None => local[i],
        };
    }
    poses
}

/// Spatial velocity of every body, body coordinates.
pub fn body_velocities<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
) -> [Motion; NV] {
    check::<NQ, NV>(model);
    let x = local_transforms::<NQ, NV>(model, q);
    let mut vel = [Motion::zero(); NV];
    for (i, joint) in model.joints.iter().enumerate() {
        let v_parent = match joint.parent {
            Some(p) => x[i].inv_act_motion(&vel[p]),
            None => Motion::zero(),
        };
        vel[i] = v_parent + joint_motion(joint, v);
    }
    vel
}

/// World pose of `link` at `q`.
pub fn fk<const NQ: usize, const NV: usize>(
    model: &Model,
    link: &LinkFrame,
    q: &SVector<f64, NQ>,
) -> RigidTransform {
    match link.body {
        Some(b) => body_poses::<NQ, NV>(model, q)[b].compose(&link.offset),
        None => link.offset,
    }
}

/// Pose of `link` and its `6 × NV` geometric Jacobian (rows `vx vy vz wx wy
/// wz`, world axes, at the link origin): `J v` is the link's velocity for the
/// velocity `v`. Each supporting joint's motion columns, in world axes, the
/// linear part moved to the link origin.
pub fn fk_jacobian<const NQ: usize, const NV: usize>(
    model: &Model,
    link: &LinkFrame,
    q: &SVector<f64, NQ>,
) -> (RigidTransform, SMatrix<f64, 6, NV>) {
    let mut jac = SMatrix::<f64, 6, NV>::zeros();
    let Some(b) = link.body else {
        check::<NQ, NV>(model);
        return (link.offset, jac);
    };
    let poses = body_poses::<NQ, NV>(model, q);
    let tip = poses[b].compose(&link.offset);
    let mut cur = Some(b);
    while let Some(j) = cur {
        let joint = &model.joints[j];
        for (k, col) in joint.v_range().enumerate() {
            let s = joint.motion_column(k);
            let w = poses[j].rotation * s.angular;
            let lin =
                poses[j].rotation * s.linear + w.cross(&(tip.translation - poses[j].translation));
            jac.fixed_view_mut::<3, 1>(0, col).copy_from(&lin);
            jac.fixed_view_mut::<3, 1>(3, col).copy_from(&w);
        }
        cur = joint.parent;
    }
    (tip, jac)
}

/// Inverse dynamics `τ = M(q) v̇ + C(q, v) v + g(q)` by recursive
/// Newton–Euler (Featherstone, RBDA §5.3), body coordinates. `gravity` is in
/// the world frame (the root's parent) and enters as the fictitious
/// acceleration `−g` of the world. For a free-flyer, `τ[0..6]` is the wrench
/// on the base in the base frame, force first.
pub fn rnea<const NQ: usize, const NV: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
    a: &VelocityVector<NV>,
) -> VelocityVector<NV> {
    check::<NQ, NV>(model);
    let x = local_transforms::<NQ, NV>(model, q);
    let world_acceleration = Motion::new(Vector3::zeros(), -gravity);
    let mut vel = [Motion::zero(); NV];
    let mut acc = [Motion::zero(); NV];
    let mut f = [Force::zero(); NV];
    for (i, joint) in model.joints.iter().enumerate() {
        let (v_parent, a_parent) = match joint.parent {
            Some(p) => (vel[p], acc[p]),
            None => (Motion::zero(), world_acceleration),
        };
        let vj = joint_motion(joint, v);
        vel[i] = x[i].inv_act_motion(&v_parent) + vj;
        // S is constant in body coordinates: d/dt (S v_j) = S a_j + v × S v_j.
        acc[i] = x[i].inv_act_motion(&a_parent) + joint_motion(joint, a) + vel[i].cross(&vj);
        let inertia = SpatialInertia::from(&joint.inertia);
        f[i] = inertia * acc[i] + vel[i].cross_force(&(inertia * vel[i]));
    }
    let mut tau = VelocityVector::<NV>::zeros();
    for (i, joint) in model.joints.iter().enumerate().rev() {
        for (k, col) in joint.v_range().enumerate() {
            tau[col] = joint.motion_column(k).dot(&f[i]);
        }
        if let Some(p) = joint.parent {
            let to_parent = x[i].act_force(&f[i]);
            f[p] += to_parent;
        }
    }
    tau
}

/// Composite inertias (each body's subtree, body coordinates) and the local
/// transforms they were folded with.
fn composite_inertias<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
) -> ([SpatialInertia; NV], [RigidTransform; NV]) {
    let x = local_transforms::<NQ, NV>(model, q);
    let mut composite = [SpatialInertia::zero(); NV];
    for (i, joint) in model.joints.iter().enumerate() {
        composite[i] = SpatialInertia::from(&joint.inertia);
    }
    for (i, joint) in model.joints.iter().enumerate().rev() {
        if let Some(p) = joint.parent {
            let moved = x[i].act_inertia(&composite[i]);
            composite[p] += moved;
        }
    }
    (composite, x)
}

/// The mass matrix `M(q)` (`NV × NV`) by the composite-rigid-body algorithm
/// (RBDA §6.2), column by column of each joint's motion subspace: for a
/// free-flyer the top-left 6×6 block is the whole robot's composite inertia
/// in the base frame, in the order `[v, ω]`.
pub fn crba<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
) -> VelocityMatrix<NV> {
    check::<NQ, NV>(model);
    let (composite, x) = composite_inertias::<NQ, NV>(model, q);
    let mut m = VelocityMatrix::<NV>::zeros();
    for (i, joint) in model.joints.iter().enumerate() {
        for (k, ci) in joint.v_range().enumerate() {
            let mut f = composite[i] * joint.motion_column(k);
            let mut j = i;
            loop {
                let joint_j = &model.joints[j];
                for (l, cj) in joint_j.v_range().enumerate() {
                    let mij = joint_j.motion_column(l).dot(&f);
                    m[(cj, ci)] = mij;
                    m[(ci, cj)] = mij;
                }
                let Some(p) = joint_j.parent else { break };
                f = x[j].act_force(&f);
                j = p;
            }
        }
    }
    m
}
/// Kinetic energy `½ Σ_b v_bᵀ I_b v_b` from the bodies' velocities (equals `½ vᵀ M v`).
pub fn kinetic_energy<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
) -> f64 {
    let vel = body_velocities::<NQ, NV>(model, q, v);
    model
        .joints
        .iter()
        .zip(vel.iter())
        .map(|(j, vb)| SpatialInertia::from(&j.inertia).kinetic_energy(vb))
        .sum()
}

/// Potential energy `−Σ_b m_b gᵀ c_b`, `c_b` in the world frame.
pub fn potential_energy<const NQ: usize, const NV: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &SVector<f64, NQ>,
) -> f64 {
    let poses = body_poses::<NQ, NV>(model, q);
    model
        .joints
        .iter()
        .zip(poses.iter())
        .map(|(j, pose)| -j.inertia.mass * gravity.dot(&pose.transform_point(&j.inertia.com)))
        .sum()
}

/// `B(v) s = ½ (v ×* (I s) − I (v × s) + s ×* (I v))`: the body-level
/// Coriolis factor of Echeverri, Wensing et al. (`B(v) v = v ×* I v`, and
/// `İ − 2B` skew-symmetric), applied to the motion `s`.
fn coriolis_factor_times(inertia: &SpatialInertia, v: &Motion, s: &Motion) -> Force {
    (v.cross_force(&(*inertia * *s)) - *inertia * v.cross(s) + s.cross_force(&(*inertia * *v)))
        * 0.5
}

/// The Coriolis matrix `C(q, v)` with `C v = RNE(q, v, 0) − g(q)` and `Ṁ − 2C`
/// skew-symmetric, for any velocity coordinates (the free-flyer's body-frame
/// twist included, where Christoffel symbols of `M` do not apply):
/// `C = Σ_b J_bᵀ (I_b J̇_b + B(v_b) J_b)` over the bodies' Jacobians in body
/// coordinates (`J̇` the derivative of the world-frame columns, seen in the
/// body: `ᵇX_j (v_j × S_j)`). `O(n d²)`, `d` the tree depth.
pub fn coriolis_matrix<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
) -> VelocityMatrix<NV> {
    check::<NQ, NV>(model);
    let x = local_transforms::<NQ, NV>(model, q);
    let vel = body_velocities::<NQ, NV>(model, q, v);
    let mut c = VelocityMatrix::<NV>::zeros();
    // (coordinate, J column, J̇ column), body coordinates of the current body.
    let mut cols = [(0usize, Motion::zero(), Motion::zero()); NV];
    for (i, joint) in model.joints.iter().enumerate() {
        let inertia = SpatialInertia::from(&joint.inertia);
        let mut n = 0;
        // Pose of body i in the frame of body j, walking up from j = i.
        let mut t = RigidTransform::identity();
        let mut j = i;
        loop {
            let jj = &model.joints[j];
            for (k, col) in jj.v_range().enumerate() {
                let s = jj.motion_column(k);
                cols[n] = (
                    col,
                    t.inv_act_motion(&s),
                    t.inv_act_motion(&vel[j].cross(&s)),
                );
                n += 1;
            }
            let Some(p) = jj.parent else { break };
            t = x[j].compose(&t);
            j = p;
        }
        for &(cb, sb, sdb) in &cols[..n] {
            let f = inertia * sdb + coriolis_factor_times(&inertia, &vel[i], &sb);
            for &(ca, sa, _) in &cols[..n] {
                c[(ca, cb)] += sa.dot(&f);
            }
        }
    }
    c
}
