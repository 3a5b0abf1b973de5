//! Forward kinematics: every body's placement relative to its parent and to
//! the base (Pinocchio's `liMi` and `oMi`), link poses and geometric Jacobians.

use symdyn_model::{LinkFrame, Model};

use crate::algebra::{Transform, cross, mv, vadd, vsub};
use crate::joint::{JointModel, JointView};
use crate::scalar::Scalar;
use crate::workspace::Arena;

/// The placements of every body at one configuration.
pub struct Placements<S: Scalar, A: Arena> {
    /// Parent body → body `i`.
    pub local: A::Buf<Transform<S>>,
    /// Base → body `i`.
    pub pose: A::Buf<Transform<S>>,
}

impl<S: Scalar, A: Arena> Placements<S, A> {
    /// The placements at `q`, body by body from the root.
    pub fn new(model: &Model, q: &[S]) -> Self {
        let n = model.bodies();
        let mut local = A::buf(n, Transform::identity());
        let mut pose = A::buf(n, Transform::identity());
        {
            let (l, o) = (local.as_mut(), pose.as_mut());
            for (i, joint) in model.joints.iter().enumerate() {
                let t = JointView::new(joint).transform(q);
                o[i] = match joint.parent {
                    Some(p) => o[p].compose(&t),
                    None => t,
                };
                l[i] = t;
            }
        }
        Self { local, pose }
    }

    /// Base → `link`.
    pub fn link_pose(&self, link: &LinkFrame) -> Transform<S> {
        let offset = Transform::constant(&link.offset);
        match link.body {
            Some(b) => self.pose.as_ref()[b].compose(&offset),
            None => offset,
        }
    }

    /// The homogeneous base → `link` matrix, row-major 4×4.
    pub fn fk(&self, link: &LinkFrame) -> [[S; 4]; 4] {
        let t = self.link_pose(link);
        let (zero, one) = (S::zero(), S::one());
        core::array::from_fn(|i| {
            if i == 3 {
                [zero, zero, zero, one]
            } else {
                [t.r[i][0], t.r[i][1], t.r[i][2], t.p[i]]
            }
        })
    }

    /// The geometric Jacobian of `link` (rows vx vy vz wx wy wz, base axes,
    /// link origin) into `cols`, one column per velocity coordinate: each
    /// supporting joint's motion columns in base axes, the linear part moved
    /// to the link origin. A mimic joint's column adds to its source's, times
    /// the multiplier. Returns the link's pose, which it needs anyway.
    pub fn jacobian(&self, model: &Model, link: &LinkFrame, cols: &mut [[S; 6]]) -> Transform<S> {
        let tip_pose = self.link_pose(link);
        let tip = tip_pose.p;
        for c in cols.iter_mut() {
            *c = [S::zero(); 6];
        }
        let Some(b) = link.body else { return tip_pose };
        let pose = self.pose.as_ref();
        // The supporting bodies, link to root, then walked root to link.
        let mut path = A::buf(model.bodies(), 0usize);
        let path = path.as_mut();
        let (mut depth, mut cur) = (0, Some(b));
        while let Some(j) = cur {
            path[depth] = j;
            depth += 1;
            cur = model.joints[j].parent;
        }
        for &j in path[..depth].iter().rev() {
            let view = JointView::new(&model.joints[j]);
            let x = &pose[j];
            for c in 0..view.columns() {
                let s = view.model.column(c);
                let w = mv(&x.r, &s.angular);
                let mut v = mv(&x.r, &s.linear);
                if !w.iter().all(|e| e.is_structural_zero()) {
                    let r = vsub(&tip, &x.p);
                    let wxr = cross(&w, &r);
                    v = vadd(&v, &wxr);
                }
                let (k, a) = view.driver(c);
                let col = [v[0], v[1], v[2], w[0], w[1], w[2]];
                for (row, &e) in col.iter().enumerate() {
                    let ae = if a == 1.0 { e } else { S::constant(a) * e };
                    cols[k][row] = cols[k][row] + ae;
                }
            }
        }
        tip_pose
    }
}
