//! Symbolic composite-rigid-body algorithm: the joint-space mass matrix
//! (Featherstone, RBDA §6.2), as the runtime's `crba`: composite inertias
//! folded from the leaves (`I^c_λ += X I^c_i`), then each column's force
//! `F = I^c_i S_i` carried up the supporting joints and projected,
//! `M_ij = S_jᵀ X F`. With mimic joints the entries are those of the
//! reduced coordinates, `M_r = Sᵀ M S`: each body pair adds
//! `a_i a_j M_ij` to the entry of the coordinates driving it.

use crate::expr::Id;
use crate::joint::SymJoint;
use crate::kinematics::SymModel;
use crate::spatial::SymInertia;

/// `M(q)`, row-major `nv × nv` (symmetric: `m[i][j]` and `m[j][i]` are one node).
pub fn mass_matrix(sm: &mut SymModel) -> Vec<Vec<Id>> {
    let model = sm.model;
    let bodies = model.bodies();
    let mut composite: Vec<SymInertia> = (0..bodies).map(|i| sm.inertia(i)).collect();
    // Children follow their parents, so in reverse order every subtree is
    // complete by the time its root is reached.
    for i in (0..bodies).rev() {
        if let Some(p) = sm.model.joints[i].parent {
            let moved = sm.local[i].act_inertia(&mut sm.g, &composite[i]);
            composite[p] = composite[p].add(&mut sm.g, &moved);
        }
    }
    let zero = sm.g.zero();
    let nv = model.nv();
    let mut m = vec![vec![zero; nv]; nv];
    for i in 0..bodies {
        let joint_i = SymJoint::new(&model.joints[i]);
        let g = &mut sm.g;
        let mut f = joint_i.inertia_times_subspace(g, &composite[i]);
        let (vi, ai) = joint_i.driver();
        let s = joint_i.motion_subspace(g);
        let e = s.dot(g, &f);
        let k = g.constant(ai * ai);
        let ke = g.mul(k, e);
        m[vi][vi] = g.add(m[vi][vi], ke);
        let mut j = i;
        while let Some(p) = model.joints[j].parent {
            f = sm.local[j].act_force(g, &f);
            j = p;
            let joint_j = SymJoint::new(&model.joints[j]);
            let s = joint_j.motion_subspace(g);
            let e = s.dot(g, &f);
            let (vj, aj) = joint_j.driver();
            // Both ordered pairs (i, j) and (j, i) of Sᵀ M S land here.
            let k = g.constant(if vi == vj { 2.0 * ai * aj } else { ai * aj });
            let ke = g.mul(k, e);
            m[vi][vj] = g.add(m[vi][vj], ke);
            m[vj][vi] = m[vi][vj];
        }
    }
    m
}
