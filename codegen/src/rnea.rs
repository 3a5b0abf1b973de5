//! Symbolic recursive Newton-Euler: inverse dynamics, gravity, bias forces.
//!
//! Body-frame formulation (Featherstone, RBDA ch. 5) in 3-vector pieces:
//! spatial velocity `(ω, v)` of each body frame's origin, spatial
//! acceleration `(α, a)` with gravity entering as base acceleration `−g`,
//! forces `(n, f)` about the body origin. With symbolic `q̇` and `q̈` this is
//! O(n) expressions; zero `q̇`/`q̈` fold away, leaving gravity alone.

use nalgebra::Vector3;
use symdyn_model::{Inertia, JointKind};

use crate::expr::{Graph, Id};
use crate::kinematics::SymModel;
use crate::sym::{M3, SymOps, V3};

/// A body's mass properties as constants: mass, first moment `h = m c`,
/// rotational inertia about the body origin.
#[derive(Clone, Copy)]
pub struct SymInertia {
    /// Mass.
    pub m: Id,
    /// First moment of mass `m c`.
    pub h: V3,
    /// Rotational inertia about the body origin.
    pub io: M3,
}

impl SymInertia {
    /// Constants of `inertia`.
    pub fn of(g: &mut Graph, inertia: &Inertia) -> Self {
        Self {
            m: g.constant(inertia.mass),
            h: g.v3c(&(inertia.com * inertia.mass)),
            io: g.m3c(&inertia.inertia_about_origin()),
        }
    }

    /// Momentum `(n, f)` of the body moving with spatial velocity `(ω, v)`:
    /// `n = I_o ω + h × v`, `f = m v − h × ω`.
    pub fn apply(&self, g: &mut Graph, w: &V3, v: &V3) -> (V3, V3) {
        let iw = g.mv(&self.io, w);
        let hv = g.cross(&self.h, v);
        let n = g.vadd(&iw, &hv);
        let mv = g.vscale(self.m, v);
        let hw = g.cross(&self.h, w);
        let f = g.vsub(&mv, &hw);
        (n, f)
    }
}

/// Spatial velocity `(ω, v)` of every body frame, body coordinates.
pub fn velocities(sm: &mut SymModel, qd: &[Id]) -> Vec<(V3, V3)> {
    let n = sm.model.dof();
    let mut out: Vec<(V3, V3)> = Vec::with_capacity(n);
    for i in 0..n {
        let joint = &sm.model.joints[i];
        let x = sm.local[i];
        let g = &mut sm.g;
        let (wc, vc) = match joint.parent {
            Some(p) => {
                let (wp, vp) = out[p];
                let wc = g.mtv(&x.r, &wp);
                let wxp = g.cross(&wp, &x.p);
                let vsum = g.vadd(&vp, &wxp);
                (wc, g.mtv(&x.r, &vsum))
            }
            None => (g.v3zero(), g.v3zero()),
        };
        let axis = g.v3c(&joint.axis);
        let sq = g.vscale(qd[i], &axis);
        out.push(if joint.kind == JointKind::Prismatic {
            (wc, g.vadd(&vc, &sq))
        } else {
            (g.vadd(&wc, &sq), vc)
        });
    }
    out
}

/// `τ = ID(q, q̇, q̈)` under `gravity`; pass zero ids for `q̇`/`q̈` to get
/// gravity or bias forces.
pub fn rnea(sm: &mut SymModel, qd: &[Id], qdd: &[Id], gravity: &Vector3<f64>) -> Vec<Id> {
    let n = sm.model.dof();
    let vel = velocities(sm, qd);
    let mut acc: Vec<(V3, V3)> = Vec::with_capacity(n);
    let mut force: Vec<(V3, V3)> = Vec::with_capacity(n);
    for i in 0..n {
        let joint = &sm.model.joints[i];
        let x = sm.local[i];
        let inertia = SymInertia::of(&mut sm.g, &joint.inertia);
        let g = &mut sm.g;
        let (ap_w, ap_v, wp) = match joint.parent {
            Some(p) => (acc[p].0, acc[p].1, vel[p].0),
            None => (g.v3zero(), g.v3c(&(-gravity)), g.v3zero()),
        };
        // Parent acceleration seen in this body's frame.
        let alc = g.mtv(&x.r, &ap_w);
        let axp = g.cross(&ap_w, &x.p);
        let asum = g.vadd(&ap_v, &axp);
        let ac = g.mtv(&x.r, &asum);
        let axis = g.v3c(&joint.axis);
        let sqd = g.vscale(qd[i], &axis);
        let sqdd = g.vscale(qdd[i], &axis);
        let (w, v) = vel[i];
        // Velocity-product term v × (S q̇): for S = (a, 0) it is (ω × a q̇, v × a q̇);
        // ω × a q̇ equals (ω_parent-in-body) × a q̇ since a × a = 0.
        let (al, a) = if joint.kind == JointKind::Prismatic {
            let wxs = g.cross(&w, &sqd);
            let t = g.vadd(&ac, &sqdd);
            (alc, g.vadd(&t, &wxs))
        } else {
            let wc = g.mtv(&x.r, &wp);
            let wxs = g.cross(&wc, &sqd);
            let t = g.vadd(&alc, &sqdd);
            let al = g.vadd(&t, &wxs);
            let vxs = g.cross(&v, &sqd);
            (al, g.vadd(&ac, &vxs))
        };
        // f = I a + v ×* (I v)
        let (ia_n, ia_f) = inertia.apply(g, &al, &a);
        let (iv_n, iv_f) = inertia.apply(g, &w, &v);
        let wn = g.cross(&w, &iv_n);
        let vf = g.cross(&v, &iv_f);
        let wf = g.cross(&w, &iv_f);
        let t = g.vadd(&ia_n, &wn);
        let nn = g.vadd(&t, &vf);
        let ff = g.vadd(&ia_f, &wf);
        acc.push((al, a));
        force.push((nn, ff));
    }
    let mut tau = vec![sm.g.zero(); n];
    for i in (0..n).rev() {
        let joint = &sm.model.joints[i];
        let g = &mut sm.g;
        let axis = g.v3c(&joint.axis);
        let (nn, ff) = force[i];
        tau[i] = if joint.kind == JointKind::Prismatic {
            g.dot(&axis, &ff)
        } else {
            g.dot(&axis, &nn)
        };
        if let Some(p) = joint.parent {
            let x = sm.local[i];
            let rf = g.mv(&x.r, &ff);
            let rn = g.mv(&x.r, &nn);
            let pxf = g.cross(&x.p, &rf);
            let nsum = g.vadd(&rn, &pxf);
            let (pn, pf) = force[p];
            force[p] = (g.vadd(&pn, &nsum), g.vadd(&pf, &rf));
        }
    }
    tau
}

/// Generalised momentum `p = M(q) q̇` in O(n): each body's spatial momentum
/// `I v`, accumulated from the leaves like the forces of the backward pass and
/// projected on the joint axes.
pub fn generalized_momentum(sm: &mut SymModel, qd: &[Id]) -> Vec<Id> {
    let n = sm.model.dof();
    let vel = velocities(sm, qd);
    let mut momentum: Vec<(V3, V3)> = Vec::with_capacity(n);
    for (i, (w, v)) in vel.iter().enumerate() {
        let inertia = SymInertia::of(&mut sm.g, &sm.model.joints[i].inertia);
        momentum.push(inertia.apply(&mut sm.g, w, v));
    }
    let mut p = vec![sm.g.zero(); n];
    for i in (0..n).rev() {
        let joint = &sm.model.joints[i];
        let g = &mut sm.g;
        let axis = g.v3c(&joint.axis);
        let (nn, ff) = momentum[i];
        p[i] = if joint.kind == JointKind::Prismatic {
            g.dot(&axis, &ff)
        } else {
            g.dot(&axis, &nn)
        };
        if let Some(parent) = joint.parent {
            let x = sm.local[i];
            let rf = g.mv(&x.r, &ff);
            let rn = g.mv(&x.r, &nn);
            let pxf = g.cross(&x.p, &rf);
            let nsum = g.vadd(&rn, &pxf);
            let (pn, pf) = momentum[parent];
            momentum[parent] = (g.vadd(&pn, &nsum), g.vadd(&pf, &rf));
        }
    }
    p
}
