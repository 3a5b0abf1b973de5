//! Recursive Newton-Euler: inverse dynamics, gravity, bias forces and the
//! generalised momentum (Featherstone, RBDA §5.3; Pinocchio's `rnea`).
//!
//! Body coordinates. A forward pass per body (`v_i = X⁻¹ v_λ + S q̇`,
//! `a_i = X⁻¹ a_λ + S q̈ + v_i × S q̇`, `f_i = I_i a_i + v_i ×* I_i v_i`) with
//! gravity entering as the base acceleration `−g`, and a backward pass
//! (`τ_i = Sᵀ f_i`, `f_λ += X f_i`). With a symbolic scalar, zero `q̇`/`q̈`
//! fold away and leave gravity alone.
//!
//! The joints' armature adds `armature · q̈` to the coordinate it drives (for
//! a mimic joint `multiplier² · armature · q̈_source`) in [`rnea`], and
//! `armature · q̇` in [`generalized_momentum`], so that `τ = M q̈ + b` and
//! `p = M q̇` hold with `M` from [`crate::crba`]. Gravity and bias forces
//! (`q̈ = 0`) do not change.

use nalgebra::Vector3;
use symdyn_model::Model;

use crate::algebra::{Transform, vconst, vzero};
use crate::joint::{JointModel, JointView};
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion};
use crate::workspace::Arena;

/// Every body's velocity, with what it is made of.
pub struct Velocities<S: Scalar, A: Arena> {
    /// The parent's velocity in body coordinates, `X⁻¹ v_λ` (zero at a root).
    pub v_in: A::Buf<Motion<S>>,
    /// The joint's velocity `S q̇`.
    pub vj: A::Buf<Motion<S>>,
    /// The body's velocity `v_in + S q̇`.
    pub v: A::Buf<Motion<S>>,
}

/// The spatial velocity of every body, body coordinates, from the
/// parent → body transforms `local` at `q`.
pub fn velocities<S: Scalar, A: Arena>(
    model: &Model,
    local: &[Transform<S>],
    qd: &[S],
) -> Velocities<S, A> {
    let n = model.bodies();
    let mut out = Velocities::<S, A> {
        v_in: A::buf(n, Motion::zero()),
        vj: A::buf(n, Motion::zero()),
        v: A::buf(n, Motion::zero()),
    };
    {
        let (v_in, vj, v) = (out.v_in.as_mut(), out.vj.as_mut(), out.v.as_mut());
        for (i, joint) in model.joints.iter().enumerate() {
            let view = JointView::new(joint);
            v_in[i] = match joint.parent {
                Some(p) => local[i].inv_act_motion(&v[p]),
                None => Motion::zero(),
            };
            vj[i] = view.motion(qd);
            v[i] = v_in[i].add(&vj[i]);
        }
    }
    out
}

/// `τ = ID(q, q̇, q̈)` under `gravity` (base coordinates) into `tau`, given
/// the parent → body transforms `local` at `q` and each body's inertia;
/// zero `q̇`/`q̈` give gravity or bias forces. The joints' armature adds
/// `armature · q̈`.
pub fn rnea<S: Scalar, A: Arena>(
    model: &Model,
    local: &[Transform<S>],
    mut inertia: impl FnMut(usize) -> Inertia<S>,
    qd: &[S],
    qdd: &[S],
    gravity: &Vector3<f64>,
    tau: &mut [S],
) {
    let n = model.bodies();
    let vel = velocities::<S, A>(model, local, qd);
    let (v_in, vj, v) = (vel.v_in.as_ref(), vel.vj.as_ref(), vel.v.as_ref());
    let mut a = A::buf(n, Motion::zero());
    let mut f = A::buf(n, Force::zero());
    {
        let (a, f) = (a.as_mut(), f.as_mut());
        for (i, joint) in model.joints.iter().enumerate() {
            let view = JointView::new(joint);
            let inertia = inertia(i);
            let a_parent = match joint.parent {
                Some(p) => a[p],
                None => Motion {
                    angular: vzero(),
                    linear: vconst(&(-gravity)),
                },
            };
            // The parent's acceleration seen in this body's frame.
            let a_in = local[i].inv_act_motion(&a_parent);
            let s_qdd = view.motion(qdd);
            a[i] = view
                .model
                .accelerate(&a_in, &v_in[i], &v[i], &vj[i], &s_qdd);
            let ia = inertia.mul_motion(&a[i]);
            let iv = inertia.mul_motion(&v[i]);
            f[i] = v[i].add_cross_force(&ia, &iv);
        }
    }
    backward_pass(model, local, f.as_mut(), tau);
    add_armature_times(model, qdd, tau);
}

/// `out_k += a_k x_k` for the diagonal `a` the armature adds to `M`
/// ([`crate::crba::add_armature`]); nothing at all without armature.
pub fn add_armature_times<S: Scalar>(model: &Model, x: &[S], out: &mut [S]) {
    crate::crba::add_armature(model, |k, a| {
        let ax = S::constant(a) * x[k];
        out[k] = out[k] + ax;
    });
}

/// Generalised momentum `p = M(q) q̇` in O(n) into `p`: each body's spatial
/// momentum `I v`, accumulated from the leaves like the forces of the
/// backward pass and projected on the motion subspaces, plus the armature's
/// `armature · q̇`.
pub fn generalized_momentum<S: Scalar, A: Arena>(
    model: &Model,
    local: &[Transform<S>],
    mut inertia: impl FnMut(usize) -> Inertia<S>,
    qd: &[S],
    p: &mut [S],
) {
    let n = model.bodies();
    let vel = velocities::<S, A>(model, local, qd);
    let mut momentum = A::buf(n, Force::zero());
    let momentum = &mut momentum.as_mut()[..n];
    for (i, (vi, h)) in vel.v.as_ref().iter().zip(momentum.iter_mut()).enumerate() {
        *h = inertia(i).mul_motion(vi);
    }
    backward_pass(model, local, momentum, p);
    add_armature_times(model, qd, p);
}

/// The backward pass: from the leaves, each joint projects the force of its
/// whole subtree on its motion subspace (`τ_i = Sᵀ f_i`) and hands it to its
/// parent (`f_λ += X f_i`). A mimic joint's projection goes to its source,
/// times the multiplier (`τ_r = Sᵀ τ` with the constant selection matrix of
/// the mimic constraint).
pub fn backward_pass<S: Scalar>(
    model: &Model,
    local: &[Transform<S>],
    f: &mut [Force<S>],
    tau: &mut [S],
) {
    for t in tau.iter_mut() {
        *t = S::zero();
    }
    for (i, joint) in model.joints.iter().enumerate().rev() {
        JointView::new(joint).add_transpose(&f[i], tau);
        if let Some(p) = joint.parent {
            let to_parent = local[i].act_force(&f[i]);
            f[p] = f[p].add(&to_parent);
        }
    }
}
