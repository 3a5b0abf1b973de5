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
        if joint_i.is_free_flyer() {
            free_flyer_block(g, &joint_i, &composite[i], &mut m);
            continue;
        }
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
            if joint_j.is_free_flyer() {
                // The base's rows: the force reaching the base, [f, n], times
                // the mimic factor of the column.
                let k = joint_j.joint.idx_v;
                let ai_c = g.constant(ai);
                for (r, x) in SymJoint::free_components(&f).into_iter().enumerate() {
                    let e = g.mul(ai_c, x);
                    m[k + r][vi] = g.add(m[k + r][vi], e);
                    m[vi][k + r] = m[k + r][vi];
                }
                continue;
            }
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

/// The floating base's 6×6 block: the whole robot's composite inertia in
/// the base frame, rows and columns in the velocity order `[v, ω]`
/// (`[[m 1, −[h]×], [[h]×, I_o]]` up to the sign conventions of `h = m c`).
fn free_flyer_block(
    g: &mut crate::expr::Graph,
    joint: &SymJoint,
    composite: &SymInertia,
    m: &mut [Vec<Id>],
) {
    let k = joint.joint.idx_v;
    let columns = SymJoint::free_columns(g);
    for (c, s) in columns.iter().enumerate() {
        let f = composite.mul_motion(g, s);
        for (r, x) in SymJoint::free_components(&f).into_iter().enumerate() {
            m[k + r][k + c] = x;
        }
    }
}
