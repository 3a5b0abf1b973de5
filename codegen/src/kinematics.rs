//! Symbolic forward kinematics and geometric Jacobian.

use symdyn_model::{JointKind, LinkFrame, Model};

use crate::expr::{Graph, Id};
use crate::sym::{SymOps, SymTransform, V3};

/// Argument index of `q` in emitted functions.
pub const ARG_Q: u8 = 0;
/// Argument index of `qd`.
pub const ARG_QD: u8 = 1;
/// Argument index of `qdd`.
pub const ARG_QDD: u8 = 2;
/// Argument index of `tau`.
pub const ARG_TAU: u8 = 3;

/// A model lowered into an expression graph: joint variables, each body's
/// transform relative to its parent and to the base.
pub struct SymModel<'m> {
    /// The model.
    pub model: &'m Model,
    /// The graph every expression of this robot lives in.
    pub g: Graph,
    /// `q[i]`.
    pub q: Vec<Id>,
    /// `qd[i]`.
    pub qd: Vec<Id>,
    /// `qdd[i]`.
    pub qdd: Vec<Id>,
    /// `tau[i]`.
    pub tau: Vec<Id>,
    /// Parent body → body `i` at `q`.
    pub local: Vec<SymTransform>,
    /// Base → body `i` at `q`.
    pub pose: Vec<SymTransform>,
}

impl<'m> SymModel<'m> {
    /// Lowers `model`: inputs, joint transforms, body poses.
    pub fn new(model: &'m Model) -> Self {
        let mut g = Graph::new();
        let n = model.dof();
        let q: Vec<Id> = (0..n).map(|i| g.input(ARG_Q, i)).collect();
        let qd = (0..n).map(|i| g.input(ARG_QD, i)).collect();
        let qdd = (0..n).map(|i| g.input(ARG_QDD, i)).collect();
        let tau = (0..n).map(|i| g.input(ARG_TAU, i)).collect();
        let mut local = Vec::with_capacity(n);
        let mut pose: Vec<SymTransform> = Vec::with_capacity(n);
        for (i, joint) in model.joints.iter().enumerate() {
            let origin = g.tc(&joint.origin);
            let motion = g.joint_motion(joint.kind, &joint.axis, q[i]);
            let t = g.compose(&origin, &motion);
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
            q,
            qd,
            qdd,
            tau,
            local,
            pose,
        }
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

    /// Geometric Jacobian of `link` (rows vx vy vz wx wy wz, base axes, link origin), 6 × n.
    pub fn jacobian(&mut self, link: &LinkFrame) -> Vec<[Id; 6]> {
        let n = self.model.dof();
        let tip = self.link_pose(link).p;
        let zero = self.g.zero();
        let mut cols = vec![[zero; 6]; n];
        let Some(b) = link.body else { return cols };
        for j in self.model.path_to(b) {
            let joint = &self.model.joints[j];
            let axis = self.g.v3c(&joint.axis);
            let z: V3 = self.g.mv(&self.pose[j].r, &axis);
            cols[j] = if joint.kind == JointKind::Prismatic {
                [z[0], z[1], z[2], zero, zero, zero]
            } else {
                let r = self.g.vsub(&tip, &self.pose[j].p);
                let v = self.g.cross(&z, &r);
                [v[0], v[1], v[2], z[0], z[1], z[2]]
            };
        }
        cols
    }
}
