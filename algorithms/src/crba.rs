//! The composite-rigid-body algorithm: the joint-space mass matrix
//! (Featherstone, RBDA §6.2; Pinocchio's `crba`). Composite inertias folded
//! from the leaves (`I^c_λ += X I^c_i`), then each column's force
//! `F = I^c_i S_i` carried up the supporting joints and projected,
//! `M_ij = S_jᵀ X F`. With mimic joints the entries are those of the reduced
//! coordinates, `M_r = Sᵀ M S`: each body pair adds `a_i a_j M_ij` to the
//! entry of the coordinates driving it.
//!
//! Each joint's armature ([`symdyn_model::Joint::armature`]) is added to the
//! diagonal entry of each coordinate driving it (times `multiplier²` for a
//! mimic joint); none at all is added where it is zero, so a model without
//! armature gives the same expressions as before it existed.

use symdyn_model::Model;

use crate::algebra::Transform;
use crate::joint::{JointModel, JointView};
use crate::scalar::Scalar;
use crate::spatial::Inertia;
use crate::workspace::Arena;

/// `M(q)` into `m`, row-major `nv × nv`, from the parent → body transforms
/// `local` at `q` and each body's inertia. Symmetric: with a symbolic scalar,
/// `m[i][j]` and `m[j][i]` are one node.
pub fn crba<S: Scalar, A: Arena>(
    model: &Model,
    local: &[Transform<S>],
    mut inertia: impl FnMut(usize) -> Inertia<S>,
    m: &mut [S],
) {
    let bodies = model.bodies();
    let nv = model.nv();
    let mut composite = A::buf(
        bodies,
        Inertia {
            mass: S::zero(),
            first_moment: [S::zero(); 3],
            rotational: [[S::zero(); 3]; 3],
        },
    );
    let composite = &mut composite.as_mut()[..bodies];
    for (i, c) in composite.iter_mut().enumerate() {
        *c = inertia(i);
    }
    // Children follow their parents, so in reverse order every subtree is
    // complete by the time its root is reached.
    for i in (0..bodies).rev() {
        if let Some(p) = model.joints[i].parent {
            let moved = local[i].act_inertia(&composite[i]);
            composite[p] = composite[p].add(&moved);
        }
    }
    for e in m.iter_mut() {
        *e = S::zero();
    }
    let add = |m: &mut [S], r: usize, c: usize, k: f64, e: S| {
        let ke = if k == 1.0 { e } else { S::constant(k) * e };
        m[r * nv + c] = m[r * nv + c] + ke;
        m[c * nv + r] = m[r * nv + c];
    };
    for i in 0..bodies {
        let joint_i = JointView::new(&model.joints[i]);
        for c in 0..joint_i.columns() {
            let mut f = joint_i.model.inertia_times_column(&composite[i], c);
            let (vi, ai) = joint_i.driver(c);
            // The joint's own block.
            let t = joint_i.model.transpose(&f);
            for (r, &e) in t.values[..t.len].iter().enumerate() {
                let (vr, ar) = joint_i.driver(r);
                let ke = if ai * ar == 1.0 {
                    e
                } else {
                    S::constant(ai * ar) * e
                };
                m[vr * nv + vi] = m[vr * nv + vi] + ke;
            }
            // The rows of the supporting joints.
            let mut j = i;
            while let Some(p) = model.joints[j].parent {
                f = local[j].act_force(&f);
                j = p;
                let joint_j = JointView::new(&model.joints[j]);
                let t = joint_j.model.transpose(&f);
                for (r, &e) in t.values[..t.len].iter().enumerate() {
                    let (vj, aj) = joint_j.driver(r);
                    // Both ordered pairs (i, j) and (j, i) of Sᵀ M S land here.
                    let k = if vi == vj { 2.0 * ai * aj } else { ai * aj };
                    add(m, vi, vj, k, e);
                }
            }
        }
    }
    add_armature(model, |k, a| {
        m[k * nv + k] = m[k * nv + k] + S::constant(a);
    });
}

/// Calls `add(k, a)` for every velocity coordinate `k` a joint's nonzero
/// armature acts on, with what it adds to `M_kk`: the armature on a joint's
/// own coordinates, `multiplier² · armature` on a mimic joint's source
/// (`M_r = Sᵀ M S` with `M` the full coordinates' diagonal armature). The
/// free-flyer has none.
pub fn add_armature(model: &Model, mut add: impl FnMut(usize, f64)) {
    for joint in &model.joints {
        if joint.armature == 0.0 {
            continue;
        }
        let view = JointView::new(joint);
        for c in 0..view.columns() {
            let (k, a) = view.driver(c);
            add(k, a * a * joint.armature);
        }
    }
}
