//! Symbolic composite-rigid-body algorithm: the joint-space mass matrix.

use symdyn_model::JointKind;

use crate::expr::{Graph, Id};
use crate::kinematics::SymModel;
use crate::rnea::SymInertia;
use crate::sym::{M3, SymOps, SymTransform, V3};

/// A composite inertia moved from a child frame into its parent frame (`x`
/// places the child in the parent): `h' = R h + m p`,
/// `I' = R I Rᵀ + 2 (p·Rh) 1 − p (Rh)ᵀ − (Rh) pᵀ + m (|p|² 1 − p pᵀ)`.
fn to_parent(g: &mut Graph, x: &SymTransform, c: &SymInertia) -> SymInertia {
    let rh = g.mv(&x.r, &c.h);
    let mp = g.vscale(c.m, &x.p);
    let h = g.vadd(&rh, &mp);
    let ri = g.mm(&x.r, &c.io);
    let prh = g.dot(&x.p, &rh);
    let two_prh = {
        let two = g.constant(2.0);
        g.mul(two, prh)
    };
    let pp = g.dot(&x.p, &x.p);
    let mpp = g.mul(c.m, pp);
    let diag = g.add(two_prh, mpp);
    let zero = g.zero();
    let mut io: M3 = [[zero; 3]; 3];
    for i in 0..3 {
        for j in i..3 {
            let rir = g.dot(&ri[i], &x.r[j]);
            let a = g.mul(x.p[i], rh[j]);
            let b = g.mul(rh[i], x.p[j]);
            let pij = g.mul(x.p[i], x.p[j]);
            let mpij = g.mul(c.m, pij);
            let cross = g.add(a, b);
            let t = g.add(cross, mpij);
            let mut e = g.sub(rir, t);
            if i == j {
                e = g.add(e, diag);
            }
            io[i][j] = e;
            io[j][i] = e;
        }
    }
    SymInertia { m: c.m, h, io }
}

fn add(g: &mut Graph, a: &SymInertia, b: &SymInertia) -> SymInertia {
    SymInertia {
        m: g.add(a.m, b.m),
        h: g.vadd(&a.h, &b.h),
        io: std::array::from_fn(|i| std::array::from_fn(|j| g.add(a.io[i][j], b.io[i][j]))),
    }
}

/// `M(q)`, row-major `n × n` (symmetric: `m[i][j]` and `m[j][i]` are one node).
pub fn mass_matrix(sm: &mut SymModel) -> Vec<Vec<Id>> {
    let n = sm.model.dof();
    let model = sm.model;
    let g = &mut sm.g;
    let mut comp: Vec<SymInertia> = model
        .joints
        .iter()
        .map(|j| SymInertia::of(g, &j.inertia))
        .collect();
    for i in (0..n).rev() {
        if let Some(p) = model.joints[i].parent {
            let moved = to_parent(g, &sm.local[i], &comp[i]);
            comp[p] = add(g, &comp[p], &moved);
        }
    }
    let zero = g.zero();
    let mut m = vec![vec![zero; n]; n];
    let project = |g: &mut Graph, j: usize, n_: &V3, f_: &V3| {
        let axis = g.v3c(&model.joints[j].axis);
        if model.joints[j].kind == JointKind::Prismatic {
            g.dot(&axis, f_)
        } else {
            g.dot(&axis, n_)
        }
    };
    for i in 0..n {
        let joint = &model.joints[i];
        let c = comp[i];
        let axis = g.v3c(&joint.axis);
        // F = I^c S: for S = (a, 0): n = I_o a, f = a × h; for S = (0, a): n = h × a, f = m a.
        let (mut fn_, mut ff) = if joint.kind == JointKind::Prismatic {
            (g.cross(&c.h, &axis), g.vscale(c.m, &axis))
        } else {
            (g.mv(&c.io, &axis), g.cross(&axis, &c.h))
        };
        m[i][i] = project(g, i, &fn_, &ff);
        let mut j = i;
        while let Some(p) = model.joints[j].parent {
            let x = sm.local[j];
            let rf = g.mv(&x.r, &ff);
            let rn = g.mv(&x.r, &fn_);
            let pxf = g.cross(&x.p, &rf);
            fn_ = g.vadd(&rn, &pxf);
            ff = rf;
            j = p;
            let e = project(g, j, &fn_, &ff);
            m[i][j] = e;
            m[j][i] = e;
        }
    }
    m
}
