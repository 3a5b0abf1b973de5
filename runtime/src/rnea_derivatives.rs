//! Analytical derivatives of inverse dynamics, `∂τ/∂q` and `∂τ/∂q̇`, by the
//! recursions of Carpentier & Mansard, "Analytical derivatives of rigid body
//! dynamics algorithms" (RSS 2018), in the base frame.
//!
//! Everything is expressed in base coordinates, where moving joint `j`
//! carries its whole subtree rigidly along the motion `S_j`: a spatial
//! quantity `X` of a body below `j` changes by `S_j × X` (motions),
//! `S_j ×* X` (forces), plus the part that is not rigid, which involves only
//! two motions per joint,
//!
//! - `dV_j = v_λ × S_j` (the velocity of every body below `j` changes by
//!   `S_j × v + dV_j`),
//! - `dA_j = a_λ × S_j + v_λ × dV_j` (the acceleration by
//!   `S_j × a + dA_j − v × dV_j`),
//!
//! with `λ` the parent of `j`, and gravity entering as the base acceleration
//! `−g`. The non-rigid change of a body's force `f = I a + v ×* I v` is then
//! `I dA_j + B dV_j` with `B δ = İ δ + δ ×* (I v)`, where `İ = v ×* I − I v×` is
//! the rate of change of the body's base-frame inertia. `İ` has the shape of
//! a spatial inertia with zero mass (first moment `ω × h + m v_o`, rotational
//! part `ω× I_o − I_o ω× − (h v_oᵀ + v_o hᵀ − 2 (v_o·h) 1)`), so it sums over a
//! subtree like an inertia: 9 numbers per body instead of Pinocchio's 6×6
//! matrix. With the subtree sums `I^c`, `İ^c`, momentum `P` and force `F`:
//!
//! - `i` an ancestor of `j` or `j` itself: `∂τ_i/∂q_j = S_i · (I^c_j dA_j +
//!   İ^c_j dV_j + dV_j ×* P_j + S_j ×* F_j)` and `∂τ_i/∂q̇_j = S_i ·
//!   (2 I^c_j dV_j + İ^c_j S_j + S_j ×* P_j)`;
//! - `j` a strict ancestor of `i`: with `ρ_i = I^c_i S_i` and
//!   `β_i = İ^c_i S_i − S_i ×* P_i`, `∂τ_i/∂q_j = ρ_i · dA_j + β_i · dV_j` and
//!   `∂τ_i/∂q̇_j = 2 ρ_i · dV_j + β_i · S_j`;
//! - joints on different branches: zero.
//!
//! `∂τ/∂q̈` is the mass matrix, `M_ij = S_i · ρ_j`, a by-product.

use nalgebra::{Matrix3, Vector3};

use crate::robot::{JointMatrix, JointVector};
use symdyn_model::{Force, Model, Motion, RigidTransform, SpatialInertia};

/// Inverse dynamics and its derivatives at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct RneaDerivatives<const N: usize> {
    /// `τ = ID(q, q̇, q̈)`.
    pub tau: JointVector<N>,
    /// `∂τ/∂q`, `[(i, j)] = ∂τ_i/∂q_j`.
    pub dtau_dq: JointMatrix<N>,
    /// `∂τ/∂q̇`.
    pub dtau_dqd: JointMatrix<N>,
    /// `∂τ/∂q̈ = M(q)`.
    pub mass_matrix: JointMatrix<N>,
}

/// The rate of change `İ = v ×* I − I v×` of a base-frame inertia moving
/// with velocity `v`, as a massless spatial inertia.
pub fn inertia_rate(inertia: &SpatialInertia, v: &Motion) -> SpatialInertia {
    let (w, u) = (&v.angular, &v.linear);
    let (h, io) = (&inertia.first_moment, &inertia.rotational);
    let wio = w.cross_matrix() * io;
    let hu = h * u.transpose();
    let rotational =
        wio + wio.transpose() - (hu + hu.transpose()) + Matrix3::identity() * (2.0 * u.dot(h));
    SpatialInertia {
        mass: 0.0,
        first_moment: w.cross(h) + u * inertia.mass,
        rotational,
    }
}

/// `τ = ID(q, q̇, q̈)` with `∂τ/∂q`, `∂τ/∂q̇` and `M(q)`, in `O(N d)` for
/// tree depth `d` (see the [module documentation](self) for the recursions).
/// No allocation.
///
/// # Panics
/// If `model.dof() != N` (the generic runtime has no mimic joints).
pub fn rnea_derivatives<const N: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &JointVector<N>,
    qd: &JointVector<N>,
    qdd: &JointVector<N>,
) -> RneaDerivatives<N> {
    assert_eq!(model.dof(), N, "model DoF does not match N");
    let parent = |i: usize| model.joints[i].parent;
    let mut pose = [RigidTransform::identity(); N];
    let mut s = [Motion::zero(); N];
    let mut v = [Motion::zero(); N];
    let mut a = [Motion::zero(); N];
    let mut dv = [Motion::zero(); N];
    let mut da = [Motion::zero(); N];
    let mut ic = [SpatialInertia::zero(); N];
    let mut ic_rate = [SpatialInertia::zero(); N];
    let mut momentum = [Force::zero(); N];
    let mut force = [Force::zero(); N];
    let base_acceleration = Motion::new(Vector3::zeros(), -gravity);
    for i in 0..N {
        let joint = &model.joints[i];
        let local = joint.transform(q.as_slice());
        let (v_p, a_p) = match parent(i) {
            Some(p) => {
                pose[i] = pose[p].compose(&local);
                (v[p], a[p])
            }
            None => {
                pose[i] = local;
                (Motion::zero(), base_acceleration)
            }
        };
        s[i] = pose[i].act_motion(&joint.motion_subspace());
        v[i] = v_p + s[i] * qd[i];
        dv[i] = v_p.cross(&s[i]);
        a[i] = a_p + s[i] * qdd[i] + dv[i] * qd[i];
        da[i] = a_p.cross(&s[i]) + v_p.cross(&dv[i]);
        let inertia = pose[i].act_inertia(&SpatialInertia::from(&joint.inertia));
        momentum[i] = inertia * v[i];
        force[i] = inertia * a[i] + v[i].cross_force(&momentum[i]);
        ic_rate[i] = inertia_rate(&inertia, &v[i]);
        ic[i] = inertia;
    }
    // Subtree sums: children follow their parents.
    for i in (0..N).rev() {
        if let Some(p) = parent(i) {
            ic[p] += ic[i];
            ic_rate[p] += ic_rate[i];
            momentum[p] += momentum[i];
            force[p] += force[i];
        }
    }
    let mut out = RneaDerivatives {
        tau: JointVector::zeros(),
        dtau_dq: JointMatrix::zeros(),
        dtau_dqd: JointMatrix::zeros(),
        mass_matrix: JointMatrix::zeros(),
    };
    for j in 0..N {
        out.tau[j] = s[j].dot(&force[j]);
        let rho = ic[j] * s[j];
        let s_p = s[j].cross_force(&momentum[j]);
        let rate_s = ic_rate[j] * s[j];
        let beta = rate_s - s_p;
        let df_dq = ic[j] * da[j]
            + ic_rate[j] * dv[j]
            + dv[j].cross_force(&momentum[j])
            + s[j].cross_force(&force[j]);
        let df_dqd = ic[j] * dv[j] * 2.0 + rate_s + s_p;
        // Rows of j and of its ancestors i: S_i · (subtree-of-j quantities).
        let mut i = Some(j);
        while let Some(r) = i {
            out.dtau_dq[(r, j)] = s[r].dot(&df_dq);
            out.dtau_dqd[(r, j)] = s[r].dot(&df_dqd);
            let m = s[r].dot(&rho);
            out.mass_matrix[(r, j)] = m;
            out.mass_matrix[(j, r)] = m;
            i = parent(r);
        }
        // Row j, columns of its strict ancestors k.
        let mut k = parent(j);
        while let Some(c) = k {
            out.dtau_dq[(j, c)] = dv[c].dot(&beta) + da[c].dot(&rho);
            out.dtau_dqd[(j, c)] = 2.0 * dv[c].dot(&rho) + s[c].dot(&beta);
            k = parent(c);
        }
    }
    out
}

/// Inverse dynamics and its derivatives at one state of a model with joints
/// of any size (a floating base), `∂/∂q` in the tangent space.
#[derive(Clone, Debug, PartialEq)]
pub struct FloatingRneaDerivatives<const NV: usize> {
    /// `τ = ID(q, v, v̇)`.
    pub tau: crate::floating::VelocityVector<NV>,
    /// `∂τ/∂q` in the tangent space: column `j` is `d/dε τ(integrate(q, ε e_j), v, v̇)`
    /// at `ε = 0` ([`crate::free_flyer::integrate`]), `NV × NV`.
    pub dtau_dq: crate::floating::VelocityMatrix<NV>,
    /// `∂τ/∂v`.
    pub dtau_dv: crate::floating::VelocityMatrix<NV>,
    /// `∂τ/∂v̇ = M(q)`.
    pub mass_matrix: crate::floating::VelocityMatrix<NV>,
}

/// [`rnea_derivatives`] for joints of any size, the floating-base reference
/// (conventions of [`crate::free_flyer`]; gravity in the world frame): the
/// same recursions in the world frame with one motion `S_j` per velocity
/// coordinate. A free-flyer's columns are its unit twists in the base frame,
/// mapped to the world (`integrate` moves the base by `exp` of a base-frame
/// twist); its parent is the world at rest, so `dV_j = 0` and `dA_j = a₀ ×
/// S_j` with `a₀ = −g`, which vanishes for the translations (a rigid motion
/// of the whole robot changes only the direction of gravity in the base
/// frame). Within one multi-column joint, moving coordinate `j` also turns
/// the joint's own `S_i` (by `S_j × S_i`); that rotation cancels the rigid
/// part `S_j ×* F_j` of the force's change, so those entries pair `S_i` with
/// the non-rigid part only. And the velocity product of a joint is `v_λ × S
/// v_j` (with `v_λ` its parent's velocity), where the one-column derivation
/// may write `v × S_j v_j`: with several columns the difference, `(S v_j) ×
/// S_j`, enters the `∂/∂v` entries as `I^c ((S v_j) × S_j)` (zero for one
/// column). Derived for the free-flyer (a root, its parent the world at
/// rest); the model's other joints have one column. No allocation.
///
/// # Panics
/// If `model.nq() != NQ`, `model.nv() != NV`, or the model has mimic joints.
pub fn floating_rnea_derivatives<const NQ: usize, const NV: usize>(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &nalgebra::SVector<f64, NQ>,
    v: &crate::floating::VelocityVector<NV>,
    a: &crate::floating::VelocityVector<NV>,
) -> FloatingRneaDerivatives<NV> {
    use crate::floating::{VelocityMatrix, VelocityVector};
    assert_eq!(model.nq(), NQ, "model nq does not match NQ");
    assert_eq!(model.nv(), NV, "model nv does not match NV");
    assert!(
        model.mimic_joints().next().is_none(),
        "the generic algorithms model independent joints only"
    );
    let bodies = model.bodies();
    let parent = |i: usize| model.joints[i].parent;
    // Per body (at most NV of them).
    let mut pose = [RigidTransform::identity(); NV];
    let mut vel = [Motion::zero(); NV];
    let mut acc = [Motion::zero(); NV];
    let mut ic = [SpatialInertia::zero(); NV];
    let mut ic_rate = [SpatialInertia::zero(); NV];
    let mut momentum = [Force::zero(); NV];
    let mut force = [Force::zero(); NV];
    // The joint's own velocity `S v_j`, world axes.
    let mut own = [Motion::zero(); NV];
    // Per velocity coordinate.
    let mut s = [Motion::zero(); NV];
    let mut dv = [Motion::zero(); NV];
    let mut da = [Motion::zero(); NV];
    let base_acceleration = Motion::new(Vector3::zeros(), -gravity);
    for i in 0..bodies {
        let joint = &model.joints[i];
        let local = joint.transform(q.as_slice());
        let (v_p, a_p) = match parent(i) {
            Some(p) => {
                pose[i] = pose[p].compose(&local);
                (vel[p], acc[p])
            }
            None => {
                pose[i] = local;
                (Motion::zero(), base_acceleration)
            }
        };
        vel[i] = v_p;
        acc[i] = a_p;
        for (k, c) in joint.v_range().enumerate() {
            s[c] = pose[i].act_motion(&joint.motion_column(k));
            dv[c] = v_p.cross(&s[c]);
            da[c] = a_p.cross(&s[c]) + v_p.cross(&dv[c]);
            own[i] += s[c] * v[c];
            // d/dt (S v_j) in world axes = S v̇_j + v_λ × S v_j.
            acc[i] += s[c] * a[c] + dv[c] * v[c];
        }
        vel[i] += own[i];
        let inertia = pose[i].act_inertia(&SpatialInertia::from(&joint.inertia));
        momentum[i] = inertia * vel[i];
        force[i] = inertia * acc[i] + vel[i].cross_force(&momentum[i]);
        ic_rate[i] = inertia_rate(&inertia, &vel[i]);
        ic[i] = inertia;
    }
    for i in (0..bodies).rev() {
        if let Some(p) = parent(i) {
            let (c, r, m, f) = (ic[i], ic_rate[i], momentum[i], force[i]);
            ic[p] += c;
            ic_rate[p] += r;
            momentum[p] += m;
            force[p] += f;
        }
    }
    let mut out = FloatingRneaDerivatives {
        tau: VelocityVector::<NV>::zeros(),
        dtau_dq: VelocityMatrix::<NV>::zeros(),
        dtau_dv: VelocityMatrix::<NV>::zeros(),
        mass_matrix: VelocityMatrix::<NV>::zeros(),
    };
    for b in 0..bodies {
        for j in model.joints[b].v_range() {
            out.tau[j] = s[j].dot(&force[b]);
            let rho = ic[b] * s[j];
            let s_p = s[j].cross_force(&momentum[b]);
            let rate_s = ic_rate[b] * s[j];
            let beta = rate_s - s_p;
            let non_rigid = ic[b] * da[j] + ic_rate[b] * dv[j] + dv[j].cross_force(&momentum[b]);
            let df_dq = non_rigid + s[j].cross_force(&force[b]);
            // The velocity product of j's joint is `v_λ × S v_j`, not `v × S_j v_j`
            // as the one-column derivation pairs it: `I^c (S v_j × S_j)` restores it.
            let df_dv = ic[b] * dv[j] * 2.0 + rate_s + s_p + ic[b] * own[b].cross(&s[j]);
            // Rows of j's own joint and of the ancestors' joints.
            let mut row = Some(b);
            while let Some(r) = row {
                let f = if r == b { &non_rigid } else { &df_dq };
                for i in model.joints[r].v_range() {
                    out.dtau_dq[(i, j)] = s[i].dot(f);
                    out.dtau_dv[(i, j)] = s[i].dot(&df_dv);
                    let m = s[i].dot(&rho);
                    out.mass_matrix[(i, j)] = m;
                    out.mass_matrix[(j, i)] = m;
                }
                row = parent(r);
            }
            // Row j, columns of the strict ancestors' joints.
            let mut up = parent(b);
            while let Some(r) = up {
                for c in model.joints[r].v_range() {
                    out.dtau_dq[(j, c)] = dv[c].dot(&beta) + da[c].dot(&rho);
                    out.dtau_dv[(j, c)] =
                        2.0 * dv[c].dot(&rho) + s[c].dot(&beta) + own[r].cross(&s[c]).dot(&rho);
                }
                up = parent(r);
            }
        }
    }
    out
}
