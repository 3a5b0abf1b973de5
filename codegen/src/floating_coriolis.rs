//! The Coriolis matrix for any velocity coordinates, a floating base's
//! body-frame twist included (where the Christoffel symbols of `M` do not
//! apply, because `q̇ ≠ v`): the body-level factorisation of Echeverri,
//! Wensing et al., `C = Σ_b J_bᵀ (I_b J̇_b + B(v_b) J_b)` with
//! `B(v) s = ½ (v ×* (I s) − I (v × s) + s ×* (I v))`, so that `C v` is the
//! bias without gravity and `Ṁ − 2C` is skew-symmetric. The same loops as the
//! runtime's `floating::coriolis_matrix`: each body's Jacobian columns (and
//! their rates `ᵇX_j (v_j × S_j)`) in its own coordinates, walking up the tree.

use symdyn_algorithms::Motion;

use crate::expr::{Graph, Id};
use crate::joint::SymJoint;
use crate::kinematics::SymModel;
use crate::rnea::velocities;
use crate::spatial::{SymForce, SymInertia, SymMotion};
use crate::sym::{SymOps, SymTransform};

/// `a × b` of two motions (`symdyn_algorithms`' `Motion::cross`).
fn cross_motion(g: &mut Graph, a: &SymMotion, b: &SymMotion) -> SymMotion {
    let (a, b) = (Motion::from(a), Motion::from(b));
    SymMotion::from(&g.scope(|| a.cross(&b)))
}

/// `I sdot + B(v) s`.
fn column_force(
    g: &mut Graph,
    inertia: &SymInertia,
    v: &SymMotion,
    s: &SymMotion,
    sdot: &SymMotion,
) -> SymForce {
    let zero = SymForce::zero(g);
    let is = inertia.mul_motion(g, s);
    let iv = inertia.mul_motion(g, v);
    let vxs = cross_motion(g, v, s);
    let ivxs = inertia.mul_motion(g, &vxs);
    let a = v.add_cross_force(g, &zero, &is);
    let ac = s.add_cross_force(g, &a, &iv);
    let b = ac.sub(g, &ivxs);
    let half = g.constant(0.5);
    let b = SymForce {
        angular: g.vscale(half, &b.angular),
        linear: g.vscale(half, &b.linear),
    };
    let isd = inertia.mul_motion(g, sdot);
    isd.add(g, &b)
}

/// `C(q, v)`, row-major `nv × nv`.
pub fn coriolis_matrix(sm: &mut SymModel) -> Vec<Id> {
    let model = sm.model;
    let nv = model.nv();
    let qd = sm.qd.clone();
    let vel = velocities(sm, &qd);
    let zero = sm.g.zero();
    let mut c = vec![zero; nv * nv];
    for i in 0..model.bodies() {
        let inertia = sm.inertia(i);
        let g = &mut sm.g;
        // (coordinate, factor, J column, J̇ column), body i coordinates.
        let mut cols: Vec<(usize, f64, SymMotion, SymMotion)> = Vec::new();
        let mut t = g.tc(&symdyn_model::RigidTransform::identity());
        let mut j = i;
        loop {
            let joint = SymJoint::new(&model.joints[j]);
            for (s, k, a) in joint.columns(g) {
                let sdot = cross_motion(g, &vel[j], &s);
                let col = t.inv_act_motion(g, &s);
                let cold = t.inv_act_motion(g, &sdot);
                cols.push((k, a, col, cold));
            }
            let Some(p) = model.joints[j].parent else {
                break;
            };
            let local: SymTransform = sm.local[j];
            t = g.compose(&local, &t);
            j = p;
        }
        for (kb, ab, sb, sdb) in &cols {
            let f = column_force(g, &inertia, &vel[i], sb, sdb);
            for (ka, aa, sa, _) in &cols {
                let e = sa.dot(g, &f);
                let k = g.constant(aa * ab);
                let ke = g.mul(k, e);
                c[ka * nv + kb] = g.add(c[ka * nv + kb], ke);
            }
        }
    }
    c
}
