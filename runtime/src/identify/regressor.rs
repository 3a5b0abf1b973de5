//! The joint torque regressor `Y(q, q̇, q̈)` of any model, and its base
//! parameters, by the generic recursive algorithm.

use nalgebra::{DMatrix, Vector3};

use super::IdentifyError;
use symdyn_model::params::{BaseParams, base_params_of, sample_states};
use symdyn_model::{Force, Model, Motion, RigidTransform, SpatialInertia};

/// The joint torque regressor: `nv × 10·bodies` with
/// `inverse_dynamics(q, q̇, q̈) = Y · π + a ∘ q̈` for every parameter vector
/// `π` (layout of [`symdyn_model::params`]) and gravity `gravity` (base
/// frame); `a ∘ q̈` is the joints' armature, which is not an inertial
/// parameter ([`super::armature_torque`]).
///
/// The forward pass is Newton–Euler's (velocities `v_i` and accelerations
/// `a_i` in body coordinates, `−g` as base acceleration). Column `10 i + k`
/// is the torque that body `i` needs when its inertia is `I(e_k)`, the
/// spatial inertia of the `k`-th unit parameter
/// ([`SpatialInertia::from_params`]): the force `f = I(e_k) a_i + v_i ×* I(e_k) v_i`
/// carried to each ancestor `j` and projected, `τ_j += S_jᵀ X f`. Mimic
/// joints are handled as the generated code does (reduced coordinates,
/// `τ_r = Sᵀ τ`): a mimic joint's torque adds to its source's row times the
/// multiplier.
///
/// Identification is offline, so this allocates (the result, and
/// `O(bodies)` scratch); cost `O(bodies · depth · 10)`.
pub fn regressor(
    model: &Model,
    gravity: &Vector3<f64>,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<DMatrix<f64>, IdentifyError> {
    let (nq, nv, n) = (model.nq(), model.nv(), model.bodies());
    for (what, len, want) in [
        ("q", q.len(), nq),
        ("qd", qd.len(), nv),
        ("qdd", qdd.len(), nv),
    ] {
        if len != want {
            return Err(IdentifyError::Length {
                what,
                len,
                expected: want,
            });
        }
    }
    let mut y = DMatrix::zeros(nv, 10 * n);
    let mut x = vec![RigidTransform::identity(); n];
    let mut v = vec![Motion::zero(); n];
    let mut a = vec![Motion::zero(); n];
    // Row of τ each joint's torque lands in, and with which factor.
    let mut row = vec![(0usize, 1.0f64); n];
    let base_acceleration = Motion::new(Vector3::zeros(), -gravity);
    for i in 0..n {
        let joint = &model.joints[i];
        let (r, factor) = match &joint.mimic {
            Some(m) => (m.idx_v, m.multiplier),
            None => (joint.idx_v, 1.0),
        };
        row[i] = (r, factor);
        let (qd_i, qdd_i) = (factor * qd[r], factor * qdd[r]);
        x[i] = joint.transform(q);
        let s = joint.motion_subspace();
        let vj = s * qd_i;
        let (v_parent, a_parent) = match joint.parent {
            Some(p) => (v[p], a[p]),
            None => (Motion::zero(), base_acceleration),
        };
        v[i] = x[i].inv_act_motion(&v_parent) + vj;
        a[i] = x[i].inv_act_motion(&a_parent) + s * qdd_i + v[i].cross(&vj);
    }
    let mut unit = [0.0; 10];
    for i in 0..n {
        for k in 0..10 {
            unit[k] = 1.0;
            let inertia = SpatialInertia::from_params(&unit);
            unit[k] = 0.0;
            let mut f: Force = inertia * a[i] + v[i].cross_force(&(inertia * v[i]));
            let mut j = Some(i);
            while let Some(b) = j {
                let (r, factor) = row[b];
                y[(r, 10 * i + k)] += factor * model.joints[b].motion_subspace().dot(&f);
                f = x[b].act_force(&f);
                j = model.joints[b].parent;
            }
        }
    }
    Ok(y)
}

/// The base parameters of `model` from this regressor, at the same fixed
/// states and by the same column-pivoted QR (threshold
/// [`BASE_PARAM_THRESHOLD`](symdyn_model::params::BASE_PARAM_THRESHOLD)) as
/// the generated `BASE_PARAMS`; see [`symdyn_model::params`].
pub fn base_params(model: &Model, gravity: &Vector3<f64>) -> Result<BaseParams, IdentifyError> {
    let (nv, p) = (model.nv(), 10 * model.bodies());
    if nv == 0 {
        return Err(IdentifyError::NoMovingJoints);
    }
    let states = sample_states(model);
    let mut stacked = DMatrix::zeros(states.len() * nv, p);
    for (s, (q, qd, qdd)) in states.iter().enumerate() {
        let y = regressor(model, gravity, q, qd, qdd)?;
        stacked.view_mut((s * nv, 0), (nv, p)).copy_from(&y);
    }
    Ok(base_params_of(&stacked))
}

/// The base regressor `Y_b`: the columns of `y` that [`BaseParams::columns`]
/// names, so that `Y π = Y_b β` with `β = base.of(π)`.
pub fn base_columns(y: &DMatrix<f64>, base: &BaseParams) -> DMatrix<f64> {
    y.select_columns(base.columns.iter())
}
