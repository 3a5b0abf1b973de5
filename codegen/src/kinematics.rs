//! The model lowered into the expression graph ([`SymModel`]: inputs, joint
//! transforms, body poses), and symbolic forward kinematics and geometric
//! Jacobians.

use symdyn_model::{LinkFrame, Model};

use symdyn_algorithms::{Heap, Placements, Scalar, Transform};

use crate::expr::{Graph, Id};
use crate::params::InertialParams;
use crate::scalar::{Sym, syms};
use crate::signature::{Arg, Sizes};

/// A model lowered into an expression graph: joint variables, each body's
/// transform relative to its parent and to the base.
#[derive(Clone)]
pub struct SymModel<'m> {
    /// The model.
    pub model: &'m Model,
    /// The graph every expression of this robot lives in.
    pub g: Graph,
    /// Where the bodies' inertial parameters come from (see [`SymModel::inertia_sym`]).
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
    pub local: Vec<Transform<Sym>>,
    /// Base → body `i` at `q`.
    pub pose: Vec<Transform<Sym>>,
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
        let q_sym = syms(&q);
        let placements = g.scope(|| Placements::<Sym, Heap>::new(model, &q_sym));
        let (local, pose) = (placements.local, placements.pose);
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

    /// The placements as handles, for the generic algorithms.
    pub fn placements(&self) -> Placements<Sym, Heap> {
        Placements {
            local: self.local.clone(),
            pose: self.pose.clone(),
        }
    }

    /// Base → `link` pose.
    pub fn link_pose(&mut self, link: &LinkFrame) -> Transform<Sym> {
        let x = self.placements();
        self.g.scope(|| x.link_pose(link))
    }

    /// Homogeneous base → `link` matrix, row-major 4×4.
    pub fn fk(&mut self, link: &LinkFrame) -> [[Id; 4]; 4] {
        let x = self.placements();
        self.g.scope(|| x.fk(link)).map(|row| row.map(|s| s.0))
    }

    /// Geometric Jacobian of `link` (rows vx vy vz wx wy wz, base axes, link
    /// origin), one column per velocity coordinate.
    pub fn jacobian(&mut self, link: &LinkFrame) -> Vec<[Id; 6]> {
        let x = self.placements();
        let model = self.model;
        self.g.scope(|| {
            let mut cols = vec![[Sym::zero(); 6]; model.nv()];
            x.jacobian(model, link, &mut cols);
            cols.into_iter().map(|c| c.map(|s| s.0)).collect()
        })
    }
}
