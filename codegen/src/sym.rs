//! Small symbolic 3-D algebra over the expression graph: vectors, matrices,
//! rigid transforms. The symbolic algorithms (`kinematics`, `rnea`, `crba`)
//! are written with these, mirroring the numeric ones of the runtime.

use nalgebra::{Matrix3, Vector3};
use symdyn_model::{JointKind, RigidTransform};

use crate::expr::{Graph, Id};

/// A symbolic 3-vector.
pub type V3 = [Id; 3];
/// A symbolic 3×3 matrix, row-major.
pub type M3 = [[Id; 3]; 3];

/// A symbolic rigid transform `p_parent = r · p_child + p`.
#[derive(Clone, Copy, Debug)]
pub struct SymTransform {
    /// Rotation, row-major.
    pub r: M3,
    /// Translation.
    pub p: V3,
}

/// Constructors and operations; `&mut Graph` first, like the graph's own methods.
pub trait SymOps {
    /// Constant vector.
    fn v3c(&mut self, v: &Vector3<f64>) -> V3;
    /// Constant matrix.
    fn m3c(&mut self, m: &Matrix3<f64>) -> M3;
    /// Constant transform.
    fn tc(&mut self, t: &RigidTransform) -> SymTransform;
    /// Zero vector.
    fn v3zero(&mut self) -> V3;
    /// `a · b`.
    fn dot(&mut self, a: &V3, b: &V3) -> Id;
    /// `a × b`.
    fn cross(&mut self, a: &V3, b: &V3) -> V3;
    /// `a + b`.
    fn vadd(&mut self, a: &V3, b: &V3) -> V3;
    /// `a − b`.
    fn vsub(&mut self, a: &V3, b: &V3) -> V3;
    /// `k · a`.
    fn vscale(&mut self, k: Id, a: &V3) -> V3;
    /// `m · v`.
    fn mv(&mut self, m: &M3, v: &V3) -> V3;
    /// `mᵀ · v`.
    fn mtv(&mut self, m: &M3, v: &V3) -> V3;
    /// `a · b`.
    fn mm(&mut self, a: &M3, b: &M3) -> M3;
    /// `a · b` of transforms.
    fn compose(&mut self, a: &SymTransform, b: &SymTransform) -> SymTransform;
    /// The motion of a joint with unit `axis` at coordinate `q`: rotation about
    /// or translation along the axis.
    fn joint_motion(&mut self, kind: JointKind, axis: &Vector3<f64>, q: Id) -> SymTransform;
}

impl SymOps for Graph {
    fn v3c(&mut self, v: &Vector3<f64>) -> V3 {
        [
            self.constant(v[0]),
            self.constant(v[1]),
            self.constant(v[2]),
        ]
    }
    fn m3c(&mut self, m: &Matrix3<f64>) -> M3 {
        std::array::from_fn(|i| std::array::from_fn(|j| self.constant(m[(i, j)])))
    }
    fn tc(&mut self, t: &RigidTransform) -> SymTransform {
        SymTransform {
            r: self.m3c(&t.rotation),
            p: self.v3c(&t.translation),
        }
    }
    fn v3zero(&mut self) -> V3 {
        let z = self.zero();
        [z; 3]
    }
    fn dot(&mut self, a: &V3, b: &V3) -> Id {
        let t: [Id; 3] = std::array::from_fn(|i| self.mul(a[i], b[i]));
        self.sum(t)
    }
    fn cross(&mut self, a: &V3, b: &V3) -> V3 {
        std::array::from_fn(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let x = self.mul(a[j], b[k]);
            let y = self.mul(a[k], b[j]);
            self.sub(x, y)
        })
    }
    fn vadd(&mut self, a: &V3, b: &V3) -> V3 {
        std::array::from_fn(|i| self.add(a[i], b[i]))
    }
    fn vsub(&mut self, a: &V3, b: &V3) -> V3 {
        std::array::from_fn(|i| self.sub(a[i], b[i]))
    }
    fn vscale(&mut self, k: Id, a: &V3) -> V3 {
        std::array::from_fn(|i| self.mul(k, a[i]))
    }
    fn mv(&mut self, m: &M3, v: &V3) -> V3 {
        std::array::from_fn(|i| self.dot(&m[i], v))
    }
    fn mtv(&mut self, m: &M3, v: &V3) -> V3 {
        std::array::from_fn(|i| {
            let col = [m[0][i], m[1][i], m[2][i]];
            self.dot(&col, v)
        })
    }
    fn mm(&mut self, a: &M3, b: &M3) -> M3 {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let col = [b[0][j], b[1][j], b[2][j]];
                self.dot(&a[i], &col)
            })
        })
    }
    fn compose(&mut self, a: &SymTransform, b: &SymTransform) -> SymTransform {
        let r = self.mm(&a.r, &b.r);
        let rp = self.mv(&a.r, &b.p);
        let p = self.vadd(&rp, &a.p);
        SymTransform { r, p }
    }
    fn joint_motion(&mut self, kind: JointKind, axis: &Vector3<f64>, q: Id) -> SymTransform {
        let one = self.one();
        let zero = self.zero();
        if kind == JointKind::Prismatic {
            let a = self.v3c(axis);
            return SymTransform {
                r: [[one, zero, zero], [zero, one, zero], [zero, zero, one]],
                p: self.vscale(q, &a),
            };
        }
        // Rodrigues in coefficient form, R = a aᵀ + cos q (1 − a aᵀ) + sin q [a]×:
        // every entry is k0 + k1·cos + k2·sin with constant k's, so an axis-aligned
        // axis folds to the familiar sparse matrix.
        let (s, c) = (self.sin(q), self.cos(q));
        let aat = axis * axis.transpose();
        let skew = axis.cross_matrix();
        let r = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let delta = if i == j { 1.0 } else { 0.0 };
                let k0 = self.constant(aat[(i, j)]);
                let k1 = self.constant(delta - aat[(i, j)]);
                let k2 = self.constant(skew[(i, j)]);
                let tc = self.mul(k1, c);
                let ts = self.mul(k2, s);
                let t = self.add(tc, ts);
                self.add(k0, t)
            })
        });
        SymTransform { r, p: [zero; 3] }
    }
}
