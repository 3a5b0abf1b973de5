//! Symbolic recursive Newton-Euler: inverse dynamics, gravity, bias forces,
//! and the generalised momentum.
//!
//! Body-frame formulation (Featherstone, RBDA §5.3), the same loop as the
//! runtime's `rnea` over the same names: a forward pass per body
//! (`v_i = X⁻¹ v_λ + S q̇`, `a_i = X⁻¹ a_λ + S q̈ + v_i × S q̇`,
//! `f_i = I_i a_i + v_i ×* I_i v_i`) with gravity entering as the base
//! acceleration `−g`, and a backward pass (`τ_i = Sᵀ f_i`, `f_λ += X f_i`).
//! With symbolic `q̇` and `q̈` this is O(n) expressions; zero `q̇`/`q̈` fold
//! away, leaving gravity alone.

use nalgebra::Vector3;

use crate::expr::Id;
use crate::kinematics::SymModel;
use crate::spatial::{SymForce, SymMotion};
use crate::sym::SymOps;

/// Spatial velocity of every body frame, body coordinates.
pub fn velocities(sm: &mut SymModel, qd: &[Id]) -> Vec<SymMotion> {
    let mut v: Vec<SymMotion> = Vec::with_capacity(sm.model.bodies());
    for i in 0..sm.model.bodies() {
        let joint = sm.joint(i);
        let x = sm.local[i];
        let g = &mut sm.g;
        if joint.is_free_flyer() {
            // The root of a floating base: its velocity is its coordinates'.
            v.push(joint.free_motion(qd));
            continue;
        }
        let v_in = match joint.joint.parent {
            Some(p) => x.inv_act_motion(g, &v[p]),
            None => SymMotion::zero(g),
        };
        let s = joint.motion_subspace(g);
        let qd_j = joint.rate(g, qd);
        let vj = s.scale(g, qd_j);
        v.push(v_in.add(g, &vj));
    }
    v
}

/// `τ = ID(q, q̇, q̈)` under `gravity`; pass zero ids for `q̇`/`q̈` to get
/// gravity or bias forces.
pub fn rnea(sm: &mut SymModel, qd: &[Id], qdd: &[Id], gravity: &Vector3<f64>) -> Vec<Id> {
    let v = velocities(sm, qd);
    let mut a: Vec<SymMotion> = Vec::with_capacity(sm.model.bodies());
    let mut f: Vec<SymForce> = Vec::with_capacity(sm.model.bodies());
    for i in 0..sm.model.bodies() {
        let joint = sm.joint(i);
        let x = sm.local[i];
        let inertia = sm.inertia(i);
        let g = &mut sm.g;
        let (a_parent, v_parent) = match joint.joint.parent {
            Some(p) => (a[p], v[p]),
            None => {
                let base = SymMotion {
                    angular: g.v3zero(),
                    linear: g.v3c(&(-gravity)),
                };
                (base, SymMotion::zero(g))
            }
        };
        // The parent's acceleration seen in this body's frame.
        let a_in = x.inv_act_motion(g, &a_parent);
        if joint.is_free_flyer() {
            // The world at rest is the parent: a = X⁻¹(−g) + S q̈, and the
            // velocity product v × S q̇ = v × v vanishes.
            let s_qdd = joint.free_motion(qdd);
            a.push(a_in.add(g, &s_qdd));
            let ia = inertia.mul_motion(g, &a[i]);
            let iv = inertia.mul_motion(g, &v[i]);
            f.push(v[i].add_cross_force(g, &ia, &iv));
            continue;
        }
        let s = joint.motion_subspace(g);
        let (qd_j, qdd_j) = (joint.rate(g, qd), joint.rate(g, qdd));
        let s_qd = s.scale(g, qd_j);
        let s_qdd = s.scale(g, qdd_j);
        let v_in = x.inv_act_motion(g, &v_parent);
        a.push(joint.accelerate(g, &a_in, &v_in, &v[i], &s_qd, &s_qdd));
        let ia = inertia.mul_motion(g, &a[i]);
        let iv = inertia.mul_motion(g, &v[i]);
        f.push(v[i].add_cross_force(g, &ia, &iv));
    }
    backward_pass(sm, f)
}

/// The backward pass shared by [`rnea`] and [`generalized_momentum`]: from
/// the leaves, each joint projects the force of its whole subtree on its
/// motion subspace (`τ_i = Sᵀ f_i`) and hands it to its parent (`f_λ += X f_i`).
/// A mimic joint's projection goes to its source, times the multiplier
/// (`τ_r = Sᵀ τ` with the constant selection matrix of the mimic constraint).
fn backward_pass(sm: &mut SymModel, mut f: Vec<SymForce>) -> Vec<Id> {
    let mut tau = vec![sm.g.zero(); sm.model.nv()];
    for i in (0..sm.model.bodies()).rev() {
        let joint = sm.joint(i);
        let g = &mut sm.g;
        if joint.is_free_flyer() {
            // The base wrench, base frame, force first (a root: nothing above).
            let k = joint.joint.idx_v;
            for (c, x) in crate::joint::SymJoint::free_components(&f[i])
                .into_iter()
                .enumerate()
            {
                tau[k + c] = g.add(tau[k + c], x);
            }
            continue;
        }
        let s = joint.motion_subspace(g);
        let t = s.dot(g, &f[i]);
        let (k, a) = joint.driver();
        let a = g.constant(a);
        let at = g.mul(a, t);
        tau[k] = g.add(tau[k], at);
        if let Some(p) = joint.joint.parent {
            let to_parent = sm.local[i].act_force(g, &f[i]);
            f[p] = f[p].add(g, &to_parent);
        }
    }
    tau
}

/// Generalised momentum `p = M(q) q̇` in O(n): each body's spatial momentum
/// `I v`, accumulated from the leaves like the forces of the backward pass and
/// projected on the motion subspaces.
pub fn generalized_momentum(sm: &mut SymModel, qd: &[Id]) -> Vec<Id> {
    let v = velocities(sm, qd);
    let mut momentum: Vec<SymForce> = Vec::with_capacity(sm.model.bodies());
    for (i, vi) in v.iter().enumerate() {
        let inertia = sm.inertia(i);
        momentum.push(inertia.mul_motion(&mut sm.g, vi));
    }
    backward_pass(sm, momentum)
}
