//! The generic algorithms for models whose joints have any `nq`, `nv`: the
//! floating-base reference (a free-flyer root, `NQ = NV + 1`) that the
//! generated floating-base code is checked against.
//!
//! Kinematics, RNEA and CRBA are `symdyn_algorithms`' (the source the
//! generator also lowers), run on `f64` with stack arenas. Everything is
//! indexed by body, each joint reading its coordinates through
//! `idx_q`/`idx_v`, so the same loops serve a fixed base (`NQ = NV`), a
//! free-flyer and ball joints. Conventions: see [`crate::free_flyer`];
//! gravity is in the world frame; poses and Jacobians are in the world frame
//! (the root link's frame for a fixed base).
//!
//! Body arrays are sized `NV` (a model without mimic joints has at most one
//! body per velocity coordinate), so nothing allocates.
//!
//! # Panics
//! Every function panics if `model.nq() != NQ` or `model.nv() != NV`, or if
//! the model has mimic joints (generated code handles those).

use nalgebra::{SMatrix, SVector, Vector3};

use crate::forward_dynamics::ForwardDynamicsError;
use symdyn_algorithms::{
    Inertia, Placements, Stack, coriolis as generic_coriolis, crba as generic_crba,
    energy as generic_energy, rnea as generic_rnea,
};
use symdyn_model::{Force, LinkFrame, Model, Motion, RigidTransform, SpatialInertia};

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

/// The placements of every body at `q` (the generic algorithm, on the stack).
fn placements<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
) -> Placements<f64, Stack<NV>> {
    check::<NQ, NV>(model);
    Placements::new(model, q.as_slice())
}

/// The model's constant inertia of body `i`, for the generic algorithms.
fn inertia(model: &Model, i: usize) -> Inertia<f64> {
    Inertia::constant(&model.joints[i].inertia)
}

/// Parent → body transforms at `q`.
fn local_transforms<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
) -> [RigidTransform; NV] {
    let x = placements::<NQ, NV>(model, q);
    core::array::from_fn(|i| x.local[i].to_rigid())
}

/// World pose of every body at `q` (entries past `model.bodies()` are identity).
pub fn body_poses<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
) -> [RigidTransform; NV] {
    let x = placements::<NQ, NV>(model, q);
    core::array::from_fn(|i| x.pose[i].to_rigid())
}

/// Spatial velocity of every body, body coordinates.
pub fn body_velocities<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
) -> [Motion; NV] {
    let x = placements::<NQ, NV>(model, q);
    let vel = generic_rnea::velocities::<f64, Stack<NV>>(model, &x.local, v.as_slice());
    vel.v.map(Motion::from)
}

/// World pose of `link` at `q`.
pub fn fk<const NQ: usize, const NV: usize>(
    model: &Model,
    link: &LinkFrame,
    q: &SVector<f64, NQ>,
) -> RigidTransform {
    placements::<NQ, NV>(model, q).link_pose(link).to_rigid()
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
    let x = placements::<NQ, NV>(model, q);
    let mut cols = [[0.0; 6]; NV];
    let tip = x.jacobian(model, link, &mut cols);
    let jac = SMatrix::<f64, 6, NV>::from_fn(|r, c| cols[c][r]);
    (tip.to_rigid(), jac)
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
    let x = placements::<NQ, NV>(model, q);
    let mut tau = [0.0; NV];
    generic_rnea::rnea::<f64, Stack<NV>>(
        model,
        &x.local,
        |i| inertia(model, i),
        v.as_slice(),
        a.as_slice(),
        gravity,
        &mut tau,
    );
    VelocityVector::<NV>::from(tau)
}

/// `C(q, v) v + g(q) = RNE(q, v, 0)`.
pub fn nonlinear_effects<const NQ: usize, const NV: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
) -> VelocityVector<NV> {
    rnea(model, gravity, q, v, &VelocityVector::<NV>::zeros())
}

/// `g(q) = RNE(q, 0, 0)`.
pub fn generalized_gravity<const NQ: usize, const NV: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &SVector<f64, NQ>,
) -> VelocityVector<NV> {
    let zero = VelocityVector::<NV>::zeros();
    rnea(model, gravity, q, &zero, &zero)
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
    let x = placements::<NQ, NV>(model, q);
    let mut m = VelocityMatrix::<NV>::zeros();
    // M is symmetric and written whole, so nalgebra's column-major storage
    // holds it as the algorithm's row-major one.
    generic_crba::crba::<f64, Stack<NV>>(model, &x.local, |i| inertia(model, i), m.as_mut_slice());
    m
}

/// Forward dynamics `v̇ = M⁻¹ (τ − C v − g)` by CRBA, RNE and Cholesky; for a
/// free-flyer with `τ[0..6] = 0`, free flight. Fails when `M` is not
/// positive definite (a joint that moves no mass).
pub fn forward_dynamics<const NQ: usize, const NV: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
    tau: &VelocityVector<NV>,
) -> Result<VelocityVector<NV>, ForwardDynamicsError> {
    let m = crba::<NQ, NV>(model, q);
    let rhs = tau - nonlinear_effects(model, gravity, q, v);
    crate::forward_dynamics::solve_definite(&m, &rhs)
}

/// Kinetic energy `½ Σ_b v_bᵀ I_b v_b` from the bodies' velocities, plus the
/// joints' armature `½ Σ_k a_k v_k²` (equals `½ vᵀ M v`).
pub fn kinetic_energy<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
) -> f64 {
    let x = placements::<NQ, NV>(model, q);
    let vel = generic_rnea::velocities::<f64, Stack<NV>>(model, &x.local, v.as_slice());
    generic_energy::kinetic_energy::<f64, Stack<NV>>(model, &vel.v, v.as_slice(), |i| {
        inertia(model, i)
    })
}

/// Potential energy `−Σ_b m_b gᵀ c_b`, `c_b` in the world frame.
pub fn potential_energy<const NQ: usize, const NV: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &SVector<f64, NQ>,
) -> f64 {
    let x = placements::<NQ, NV>(model, q);
    generic_energy::potential_energy(model, &x.pose, |i| inertia(model, i), gravity)
}

/// The centre of mass of the moving bodies in the world frame (the origin
/// for a massless model).
pub fn center_of_mass<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
) -> Vector3<f64> {
    let poses = body_poses::<NQ, NV>(model, q);
    let (mut m, mut mc) = (0.0, Vector3::zeros());
    for (j, pose) in model.joints.iter().zip(poses.iter()) {
        m += j.inertia.mass;
        mc += pose.transform_point(&j.inertia.com) * j.inertia.mass;
    }
    if m > 0.0 { mc / m } else { Vector3::zeros() }
}

/// The centroidal momentum `h_G = [linear; angular about the CoM]`, world
/// axes (Pinocchio's `computeCentroidalMomentum`, linear first), summed body
/// by body: `Σ_b ᴳX*_b I_b v_b`.
pub fn centroidal_momentum<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
    v: &VelocityVector<NV>,
) -> SVector<f64, 6> {
    let poses = body_poses::<NQ, NV>(model, q);
    let vel = body_velocities::<NQ, NV>(model, q, v);
    let com = center_of_mass::<NQ, NV>(model, q);
    let mut h = Force::zero();
    for (i, joint) in model.joints.iter().enumerate() {
        let hb = SpatialInertia::from(&joint.inertia) * vel[i];
        // Body frame → a frame at the CoM with world axes.
        let to_g = RigidTransform {
            rotation: poses[i].rotation,
            translation: poses[i].translation - com,
        };
        h += to_g.act_force(&hb);
    }
    SVector::<f64, 6>::from([
        h.linear.x,
        h.linear.y,
        h.linear.z,
        h.angular.x,
        h.angular.y,
        h.angular.z,
    ])
}

/// The centroidal momentum matrix `A_G(q)` (Orin & Goswami), `6 × NV`, with
/// `h_G = A_G v` in the layout of [`centroidal_momentum`]: column block of
/// joint `j` is `ᴳX*_j I^c_j S_j`, the momentum of its subtree's composite
/// inertia moved to the CoM, one CRBA-like pass.
pub fn centroidal_momentum_matrix<const NQ: usize, const NV: usize>(
    model: &Model,
    q: &SVector<f64, NQ>,
) -> SMatrix<f64, 6, NV> {
    check::<NQ, NV>(model);
    let poses = body_poses::<NQ, NV>(model, q);
    let com = center_of_mass::<NQ, NV>(model, q);
    let (composite, _) = composite_inertias::<NQ, NV>(model, q);
    let mut a = SMatrix::<f64, 6, NV>::zeros();
    for (j, joint) in model.joints.iter().enumerate() {
        let to_g = RigidTransform {
            rotation: poses[j].rotation,
            translation: poses[j].translation - com,
        };
        for (k, col) in joint.v_range().enumerate() {
            let h = to_g.act_force(&(composite[j] * joint.motion_column(k)));
            let c = [
                h.linear.x,
                h.linear.y,
                h.linear.z,
                h.angular.x,
                h.angular.y,
                h.angular.z,
            ];
            for (r, x) in c.into_iter().enumerate() {
                a[(r, col)] = x;
            }
        }
    }
    a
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
    let x = placements::<NQ, NV>(model, q);
    let vel = generic_rnea::velocities::<f64, Stack<NV>>(model, &x.local, v.as_slice());
    // The algorithm writes row-major: nalgebra's column-major storage then holds Cᵀ.
    let mut ct = VelocityMatrix::<NV>::zeros();
    generic_coriolis::coriolis_matrix::<f64, Stack<NV>>(
        model,
        &x.local,
        &vel.v,
        |i| inertia(model, i),
        ct.as_mut_slice(),
    );
    ct.transpose()
}
