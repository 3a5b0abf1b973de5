//! Symbolic joint models: a [`Joint`]'s configuration map, motion subspace
//! and the products with it that the recursive algorithms need, over the
//! expression graph. The algorithms (`kinematics`, `rnea`, `crba`) never ask
//! which kind a joint is; joint kinds differ only here, as in Pinocchio's
//! `JointModel`s. Where a product has a sparse closed form for a kind (`a × a
//! = 0` for a rotation axis), it is written out, so that the emitted code has
//! no operation the algebra can remove.

use symdyn_model::{Joint, JointKind};

use crate::expr::{Graph, Id};
use crate::spatial::{SymForce, SymInertia, SymMotion};
use crate::sym::{SymOps, SymTransform};

/// A joint of the model, seen by the symbolic algorithms.
#[derive(Clone, Copy, Debug)]
pub struct SymJoint<'m> {
    /// The joint.
    pub joint: &'m Joint,
}

impl<'m> SymJoint<'m> {
    /// The joint model of `joint`.
    pub fn new(joint: &'m Joint) -> Self {
        Self { joint }
    }

    /// Parent body frame → body frame for the configuration `q` (the whole
    /// vector; the joint reads its own coordinates from `idx_q`).
    pub fn transform(&self, g: &mut Graph, q: &[Id]) -> SymTransform {
        let origin = g.tc(&self.joint.origin);
        let motion = self.joint_motion(g, q);
        g.compose(&origin, &motion)
    }

    /// True for the free-flyer root of a floating base, whose six velocity
    /// coordinates the algorithms treat as a block (`S = 1₆`, parent the world).
    pub fn is_free_flyer(&self) -> bool {
        self.joint.kind == JointKind::FreeFlyer
    }

    /// The free-flyer's part of a velocity-sized vector as a motion: `v` is
    /// `[vx vy vz, wx wy wz]`, linear first, so `S v = (v[3..6], v[0..3])`.
    pub fn free_motion(&self, v: &[Id]) -> SymMotion {
        let k = self.joint.idx_v;
        SymMotion {
            angular: [v[k + 3], v[k + 4], v[k + 5]],
            linear: [v[k], v[k + 1], v[k + 2]],
        }
    }

    /// `Sᵀ f` for the free-flyer: the force in the velocity order, `[f, n]`.
    pub fn free_components(f: &SymForce) -> [Id; 6] {
        [
            f.linear[0],
            f.linear[1],
            f.linear[2],
            f.angular[0],
            f.angular[1],
            f.angular[2],
        ]
    }

    /// The free-flyer's six motion columns (unit linear, then unit angular).
    pub fn free_columns(g: &mut Graph) -> [SymMotion; 6] {
        let (zero, one) = (g.zero(), g.one());
        std::array::from_fn(|k| {
            let mut e = [zero; 3];
            e[k % 3] = one;
            if k < 3 {
                SymMotion {
                    angular: [zero; 3],
                    linear: e,
                }
            } else {
                SymMotion {
                    angular: e,
                    linear: [zero; 3],
                }
            }
        })
    }

    /// The joint's velocity columns in its own frame, each with the
    /// coordinate that drives it and the factor ([`Self::driver`]): the
    /// free-flyer's six unit twists, or the one motion subspace.
    pub fn columns(&self, g: &mut Graph) -> Vec<(SymMotion, usize, f64)> {
        if self.is_free_flyer() {
            let k = self.joint.idx_v;
            Self::free_columns(g)
                .into_iter()
                .enumerate()
                .map(|(c, s)| (s, k + c, 1.0))
                .collect()
        } else {
            let (k, f) = self.driver();
            vec![(self.motion_subspace(g), k, f)]
        }
    }

    /// The coordinate of this joint whose rate drives it, and the factor:
    /// `(idx_v, 1)`, or `(source idx_v, multiplier)` for a mimic joint.
    pub fn driver(&self) -> (usize, f64) {
        match &self.joint.mimic {
            Some(m) => (m.idx_v, m.multiplier),
            None => (self.joint.idx_v, 1.0),
        }
    }

    /// The joint's rate from a velocity-sized vector (`q̇` or `q̈`):
    /// its own entry, or `multiplier ·` the source's for a mimic joint.
    pub fn rate(&self, g: &mut Graph, v: &[Id]) -> Id {
        let (k, a) = self.driver();
        let a = g.constant(a);
        g.mul(a, v[k])
    }

    /// `(multiplier · q_source, offset)` for a mimic joint, `(q_own, 0)` otherwise.
    fn position(&self, g: &mut Graph, q: &[Id]) -> (Id, f64) {
        match &self.joint.mimic {
            Some(m) => {
                let a = g.constant(m.multiplier);
                (g.mul(a, q[m.idx_q]), m.offset)
            }
            None => (q[self.joint.idx_q], 0.0),
        }
    }

    /// The configuration map: joint frame → body frame.
    fn joint_motion(&self, g: &mut Graph, q: &[Id]) -> SymTransform {
        if self.joint.kind == JointKind::FreeFlyer {
            return free_flyer_pose(g, &q[self.joint.q_range()]);
        }
        assert!(
            self.joint.kind.nq() == 1,
            "the generator does not lower {} joints yet",
            self.joint.kind.as_str()
        );
        let axis = &self.joint.axis;
        let (x, offset) = self.position(g, q);
        let one = g.one();
        let zero = g.zero();
        match self.joint.kind {
            JointKind::FreeFlyer | JointKind::Spherical | JointKind::Planar => {
                unreachable!("multi-coordinate joints are handled above")
            }
            JointKind::Prismatic => {
                let a = g.v3c(axis);
                let b = g.constant(offset);
                let d = g.add(x, b);
                SymTransform {
                    r: [[one, zero, zero], [zero, one, zero], [zero, zero, one]],
                    p: g.vscale(d, &a),
                }
            }
            JointKind::Revolute | JointKind::Continuous => {
                // Rodrigues in coefficient form, R = a aᵀ + cos q (1 − a aᵀ) + sin q [a]×:
                // every entry is k0 + k1·cos + k2·sin with constant k's, so an axis-aligned
                // axis folds to the familiar sparse matrix.
                let (s, c) = (g.sin(x), g.cos(x));
                // A mimic offset b by the angle-sum identities: sin(x + b), cos(x + b).
                let (s, c) = if offset == 0.0 {
                    (s, c)
                } else {
                    let (sb, cb) = (g.constant(offset.sin()), g.constant(offset.cos()));
                    let (s_cb, c_sb) = (g.mul(s, cb), g.mul(c, sb));
                    let (c_cb, s_sb) = (g.mul(c, cb), g.mul(s, sb));
                    (g.add(s_cb, c_sb), g.sub(c_cb, s_sb))
                };
                let aat = axis * axis.transpose();
                let skew = axis.cross_matrix();
                let r = std::array::from_fn(|i| {
                    std::array::from_fn(|j| {
                        let delta = if i == j { 1.0 } else { 0.0 };
                        let k0 = g.constant(aat[(i, j)]);
                        let k1 = g.constant(delta - aat[(i, j)]);
                        let k2 = g.constant(skew[(i, j)]);
                        let tc = g.mul(k1, c);
                        let ts = g.mul(k2, s);
                        let t = g.add(tc, ts);
                        g.add(k0, t)
                    })
                });
                SymTransform { r, p: [zero; 3] }
            }
        }
    }

    /// The motion subspace `S` in body coordinates (constant): `(a, 0)` for
    /// a rotational joint, `(0, a)` for a prismatic one.
    pub fn motion_subspace(&self, g: &mut Graph) -> SymMotion {
        let axis = g.v3c(&self.joint.axis);
        let zero = g.v3zero();
        if self.joint.kind.is_rotational() {
            SymMotion {
                angular: axis,
                linear: zero,
            }
        } else {
            SymMotion {
                angular: zero,
                linear: axis,
            }
        }
    }

    /// The body's acceleration `a = a_in + S q̈ + v × (S q̇)`, where `a_in`
    /// is the parent's acceleration and `v_in` the parent's velocity, both in
    /// body coordinates, `v` the body's velocity, `s_qd = S q̇`, `s_qdd = S q̈`.
    ///
    /// The velocity product is the joint's: for `S q̇ = (a q̇, 0)` it is
    /// `(ω_in × a q̇, v × a q̇)` (`ω × a q̇ = ω_in × a q̇` because `a × a = 0`); for
    /// `S q̇ = (0, a q̇)` it is `(0, ω × a q̇)`.
    pub fn accelerate(
        &self,
        g: &mut Graph,
        a_in: &SymMotion,
        v_in: &SymMotion,
        v: &SymMotion,
        s_qd: &SymMotion,
        s_qdd: &SymMotion,
    ) -> SymMotion {
        if self.joint.kind.is_rotational() {
            let wxs = g.cross(&v_in.angular, &s_qd.angular);
            let t = g.vadd(&a_in.angular, &s_qdd.angular);
            let angular = g.vadd(&t, &wxs);
            let vxs = g.cross(&v.linear, &s_qd.angular);
            SymMotion {
                angular,
                linear: g.vadd(&a_in.linear, &vxs),
            }
        } else {
            let wxs = g.cross(&v.angular, &s_qd.linear);
            let t = g.vadd(&a_in.linear, &s_qdd.linear);
            SymMotion {
                angular: a_in.angular,
                linear: g.vadd(&t, &wxs),
            }
        }
    }

    /// `I S`: the force that a unit joint acceleration asks of inertia `c`,
    /// `(I_o a, a × h)` for `S = (a, 0)` and `(h × a, m a)` for `S = (0, a)`.
    pub fn inertia_times_subspace(&self, g: &mut Graph, c: &SymInertia) -> SymForce {
        let axis = g.v3c(&self.joint.axis);
        if self.joint.kind.is_rotational() {
            SymForce {
                angular: g.mv(&c.rotational, &axis),
                linear: g.cross(&axis, &c.first_moment),
            }
        } else {
            SymForce {
                angular: g.cross(&c.first_moment, &axis),
                linear: g.vscale(c.mass, &axis),
            }
        }
    }
}

/// The free-flyer's pose `(R(quat), p)` from `[x y z, qx qy qz qw]`: the
/// quaternion by the unit formula (as `symdyn_model::quaternion_to_rotation`),
/// taken as given and without a branch.
pub fn free_flyer_pose(g: &mut Graph, q: &[Id]) -> SymTransform {
    let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
    let two = g.constant(2.0);
    let one = g.one();
    let (tx, ty, tz) = (g.mul(two, x), g.mul(two, y), g.mul(two, z));
    let (twx, twy, twz) = (g.mul(tx, w), g.mul(ty, w), g.mul(tz, w));
    let (txx, txy, txz) = (g.mul(tx, x), g.mul(ty, x), g.mul(tz, x));
    let (tyy, tyz, tzz) = (g.mul(ty, y), g.mul(tz, y), g.mul(tz, z));
    let d0 = g.add(tyy, tzz);
    let d1 = g.add(txx, tzz);
    let d2 = g.add(txx, tyy);
    let r = [
        [g.sub(one, d0), g.sub(txy, twz), g.add(txz, twy)],
        [g.add(txy, twz), g.sub(one, d1), g.sub(tyz, twx)],
        [g.sub(txz, twy), g.add(tyz, twx), g.sub(one, d2)],
    ];
    SymTransform {
        r,
        p: [q[0], q[1], q[2]],
    }
}
