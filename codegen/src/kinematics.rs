//! The model lowered into the expression graph ([`SymModel`]: inputs, joint
//! transforms, body poses), and symbolic forward kinematics and geometric
//! Jacobians.

use symdyn_model::{LinkFrame, Model};

use crate::expr::{Graph, Id};
use crate::joint::SymJoint;
use crate::params::InertialParams;
use crate::signature::{Arg, Sizes};
use crate::sym::{SymOps, SymTransform};

/// A model lowered into an expression graph: joint variables, each body's
/// transform relative to its parent and to the base.
#[derive(Clone)]
pub struct SymModel<'m> {
    /// The model.
    pub model: &'m Model,
    /// The graph every expression of this robot lives in.
    pub g: Graph,
    /// Where the bodies' inertial parameters come from (see [`SymModel::inertia`]).
    pub params: InertialParams,
    /// `q[k]`, `k < nq`.
    pub q: Vec<Id>,
    /// `qd[k]`, `k < nv`.
    pub qd: Vec<Id>,
    /// `qdd[k]`, `k < nv`.
    pub qdd: Vec<Id>,
    /// `tau[k]`, `k < nv`.
    pub tau: Vec<Id>,
    /// Parent body → body `i` at `q`.
    pub local: Vec<SymTransform>,
    /// Base → body `i` at `q`.
    pub pose: Vec<SymTransform>,
}

impl<'m> SymModel<'m> {
    /// Lowers `model`: inputs, joint transforms, body poses; inertial
    /// parameters folded in as constants.
    pub fn new(model: &'m Model) -> Self {
        let mut g = Graph::new();
        let (nq, nv) = (model.nq(), model.nv());
        let q: Vec<Id> = (0..nq).map(|i| g.input(Arg::Q.id(), i)).collect();
        let qd = (0..nv).map(|i| g.input(Arg::Qd.id(), i)).collect();
        let qdd = (0..nv).map(|i| g.input(Arg::Qdd.id(), i)).collect();
        let tau = (0..nv).map(|i| g.input(Arg::Tau.id(), i)).collect();
        let mut local = Vec::with_capacity(model.bodies());
        let mut pose: Vec<SymTransform> = Vec::with_capacity(model.bodies());
        for joint in &model.joints {
            let t = SymJoint::new(joint).transform(&mut g, &q);
            let base = match joint.parent {
                Some(p) => {
                    let parent = pose[p];
                    g.compose(&parent, &t)
                }
                None => t,
            };
            local.push(t);
            pose.push(base);
        }
        Self {
            model,
            g,
            params: InertialParams::Constants,
            q,
            qd,
            qdd,
            tau,
            local,
            pose,
        }
    }

    /// The model's vector lengths.
    pub fn sizes(&self) -> Sizes {
        Sizes {
            nq: self.model.nq(),
            nv: self.model.nv(),
            params: 10 * self.model.bodies(),
            base_params: 0,
            floating: self.model.is_floating(),
        }
    }

    /// The joint model of body `i`'s joint.
    pub fn joint(&self, i: usize) -> SymJoint<'m> {
        SymJoint::new(&self.model.joints[i])
    }

    /// Base → `link` pose.
    pub fn link_pose(&mut self, link: &LinkFrame) -> SymTransform {
        let offset = self.g.tc(&link.offset);
        match link.body {
            Some(b) => {
                let body = self.pose[b];
                self.g.compose(&body, &offset)
            }
            None => offset,
        }
    }

    /// Homogeneous base → `link` matrix, row-major 4×4.
    pub fn fk(&mut self, link: &LinkFrame) -> [[Id; 4]; 4] {
        let t = self.link_pose(link);
        let (zero, one) = (self.g.zero(), self.g.one());
        std::array::from_fn(|i| {
            if i == 3 {
                [zero, zero, zero, one]
            } else {
                [t.r[i][0], t.r[i][1], t.r[i][2], t.p[i]]
            }
        })
    }

    /// Geometric Jacobian of `link` (rows vx vy vz wx wy wz, base axes, link
    /// origin), one column per velocity coordinate: each supporting joint's
    /// motion subspace in base axes, its linear part moved to the link origin.
    pub fn jacobian(&mut self, link: &LinkFrame) -> Vec<[Id; 6]> {
        let tip = self.link_pose(link).p;
        let zero = self.g.zero();
        let mut cols = vec![[zero; 6]; self.model.nv()];
        let Some(b) = link.body else { return cols };
        for j in self.model.path_to(b) {
            let joint = self.joint(j);
            if joint.is_free_flyer() {
                // The base's columns: unit body twists, in world axes, moved to the link.
                let pose = self.pose[j];
                let g = &mut self.g;
                let r = g.vsub(&tip, &pose.p);
                for (c, s) in SymJoint::free_columns(g).iter().enumerate() {
                    let w = g.mv(&pose.r, &s.angular);
                    let lin = g.mv(&pose.r, &s.linear);
                    let wxr = g.cross(&w, &r);
                    let v = g.vadd(&lin, &wxr);
                    cols[joint.joint.idx_v + c] = [v[0], v[1], v[2], w[0], w[1], w[2]];
                }
                continue;
            }
            let s = joint.motion_subspace(&mut self.g);
            let pose = self.pose[j];
            let g = &mut self.g;
            let w = g.mv(&pose.r, &s.angular);
            let mut v = g.mv(&pose.r, &s.linear);
            if w.iter().any(|&x| g.value(x) != Some(0.0)) {
                let r = g.vsub(&tip, &pose.p);
                let wxr = g.cross(&w, &r);
                v = g.vadd(&v, &wxr);
            }
            // A mimic joint's column adds to its source's, times the multiplier.
            let (k, a) = joint.driver();
            let a = g.constant(a);
            let col = [v[0], v[1], v[2], w[0], w[1], w[2]];
            for (r, &x) in col.iter().enumerate() {
                let ax = g.mul(a, x);
                cols[k][r] = g.add(cols[k][r], ax);
            }
        }
        cols
    }
}
