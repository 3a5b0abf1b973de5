//! Joint models: what a joint kind contributes to the recursions, over a
//! [`Scalar`]. One implementation of [`JointModel`] per kind (revolute and
//! continuous, prismatic, spherical, planar, free-flyer); the algorithms call
//! the trait through [`JointView`] and never ask which kind a joint is, as in
//! Pinocchio's `JointModel`s.
//!
//! Where a product has a sparse closed form for a kind (`a × a = 0` for a
//! rotation axis), it is written out, so that a symbolic scalar records no
//! operation the algebra could remove, and a numeric one does none.
//!
//! A mimic joint ([`symdyn_model::Mimic`]) stays a constraint on top: it moves
//! as its kind says, driven by `multiplier · q_source + offset`.

use nalgebra::Vector3;
use symdyn_model::{Joint, JointKind};

use crate::algebra::{Transform, Vec3, cross, identity, mv, vadd, vconst, vscale, vzero};
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion};

/// Up to six velocity-sized values of one joint (`Sᵀ f`), the first `nv` used.
#[derive(Clone, Copy, Debug)]
pub struct JointValues<S> {
    /// The values; entries past `len` are zero.
    pub values: [S; 6],
    /// The joint's `nv`.
    pub len: usize,
}

impl<S: Scalar> JointValues<S> {
    fn new(values: &[S]) -> Self {
        let mut v = [S::zero(); 6];
        v[..values.len()].copy_from_slice(values);
        Self {
            values: v,
            len: values.len(),
        }
    }
}

/// One kind of joint: its configuration map, its motion subspace `S`
/// (constant in the child frame for every kind here) and the products with
/// `S` that the recursions need.
pub trait JointModel<S: Scalar> {
    /// Number of configuration coordinates.
    fn nq(&self) -> usize;
    /// Number of velocity coordinates.
    fn nv(&self) -> usize;
    /// Joint frame → child frame for the joint's own coordinates `q`
    /// (`offset` is a mimic joint's, zero otherwise; only one-coordinate
    /// kinds have mimics).
    fn joint_motion(&self, q: &[S], offset: f64) -> Transform<S>;
    /// Column `k` of `S`, child coordinates.
    fn column(&self, k: usize) -> Motion<S>;
    /// `S v` for the joint's own velocity coordinates `v` (by default column
    /// by column; kinds with a sparse form override it).
    fn motion(&self, v: &[S]) -> Motion<S> {
        let mut m = self.column(0).scale(v[0]);
        for (k, &vk) in v.iter().enumerate().take(self.nv()).skip(1) {
            m = m.add(&self.column(k).scale(vk));
        }
        m
    }
    /// `Sᵀ f` (by default column by column).
    fn transpose(&self, f: &Force<S>) -> JointValues<S> {
        let mut t = JointValues::new(&[]);
        for k in 0..self.nv() {
            t.values[k] = self.column(k).dot(f);
        }
        t.len = self.nv();
        t
    }
    /// The body's acceleration `a = a_in + S q̈ + v × (S q̇)`, where `a_in`
    /// and `v_in` are the parent's acceleration and velocity, and `v` the
    /// body's, all in body coordinates; `s_qd = S q̇`, `s_qdd = S q̈`.
    fn accelerate(
        &self,
        a_in: &Motion<S>,
        v_in: &Motion<S>,
        v: &Motion<S>,
        s_qd: &Motion<S>,
        s_qdd: &Motion<S>,
    ) -> Motion<S>;
    /// `I S_k`: the force a unit acceleration of column `k` asks of inertia `c`.
    fn inertia_times_column(&self, c: &Inertia<S>, k: usize) -> Force<S>;
    /// The tangent map into `out` (`nq` entries): `d/dε integrate(q, ε v)`
    /// at `ε = 0`, the configuration's rate for the velocity `v` (by default
    /// `v` itself, for Euclidean coordinates).
    fn tangent(&self, _q: &[S], v: &[S], out: &mut [S]) {
        out[..self.nv()].copy_from_slice(&v[..self.nv()]);
    }
}

/// The rate of a quaternion `[u, s]` (child-frame rotation) for the body
/// angular velocity `w`: `½ (u, s) ⊗ (w, 0) = ½ (s w + u × w, −u·w)`.
fn quaternion_rate<S: Scalar>(q: &[S], w: &Vec3<S>, out: &mut [S]) {
    let (u, s) = ([q[0], q[1], q[2]], q[3]);
    let sw = vscale(s, w);
    let uxw = cross(&u, w);
    let vec = vadd(&sw, &uxw);
    let d = crate::algebra::dot(&u, w);
    let (half, minus_half) = (S::constant(0.5), S::constant(-0.5));
    for k in 0..3 {
        out[k] = half * vec[k];
    }
    out[3] = minus_half * d;
}

/// Rotation about a unit axis (revolute and continuous joints).
#[derive(Clone, Copy, Debug)]
pub struct Revolute {
    /// Unit axis, joint frame.
    pub axis: Vector3<f64>,
}

/// Translation along a unit axis.
#[derive(Clone, Copy, Debug)]
pub struct Prismatic {
    /// Unit axis, joint frame.
    pub axis: Vector3<f64>,
}

/// A ball joint: `q = [qx qy qz qw]`, `v` the angular velocity in the child frame.
#[derive(Clone, Copy, Debug)]
pub struct Spherical;

/// Motion in the joint frame's xy plane: `q = [x y, cos θ, sin θ]`,
/// `v = [vx vy ω]` in the child frame.
#[derive(Clone, Copy, Debug)]
pub struct Planar;

/// The free-flyer root: `q = [x y z, qx qy qz qw]`, `v = [v, ω]` in the body frame.
#[derive(Clone, Copy, Debug)]
pub struct FreeFlyer;

/// The rotation of the quaternion `[x, y, z, w]` by the unit formula, taken as
/// given (not normalised, as in Pinocchio) and without a branch.
pub fn quaternion_rotation<S: Scalar>(q: &[S]) -> [[S; 3]; 3] {
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    let two = S::constant(2.0);
    let one = S::one();
    let (tx, ty, tz) = (two * x, two * y, two * z);
    let (twx, twy, twz) = (tx * w, ty * w, tz * w);
    let (txx, txy, txz) = (tx * x, ty * x, tz * x);
    let (tyy, tyz, tzz) = (ty * y, tz * y, tz * z);
    let d0 = tyy + tzz;
    let d1 = txx + tzz;
    let d2 = txx + tyy;
    [
        [one - d0, txy - twz, txz + twy],
        [txy + twz, one - d1, tyz - twx],
        [txz - twy, tyz + twx, one - d2],
    ]
}

fn unit<S: Scalar>(k: usize) -> Vec3<S> {
    let mut e = vzero();
    e[k] = S::one();
    e
}

/// `a + b + c` componentwise, in that order.
fn vadd3<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>, c: &Vec3<S>) -> Vec3<S> {
    let t = vadd(a, b);
    vadd(&t, c)
}

/// The acceleration of a joint whose `S` has no linear part (revolute,
/// spherical): `(a_in + S q̈ + ω_in × w, a_in + v × w)` with `w` the angular
/// rate (`ω × w = ω_in × w` because `w × w = 0`).
fn accelerate_rotational<S: Scalar>(
    a_in: &Motion<S>,
    v_in: &Motion<S>,
    v: &Motion<S>,
    s_qd: &Motion<S>,
    s_qdd: &Motion<S>,
) -> Motion<S> {
    let wxs = cross(&v_in.angular, &s_qd.angular);
    let angular = vadd3(&a_in.angular, &s_qdd.angular, &wxs);
    let vxs = cross(&v.linear, &s_qd.angular);
    Motion {
        angular,
        linear: vadd(&a_in.linear, &vxs),
    }
}

impl<S: Scalar> JointModel<S> for Revolute {
    fn nq(&self) -> usize {
        1
    }
    fn nv(&self) -> usize {
        1
    }
    fn joint_motion(&self, q: &[S], offset: f64) -> Transform<S> {
        // Rodrigues in coefficient form, R = a aᵀ + cos q (1 − a aᵀ) + sin q [a]×:
        // every entry is k0 + k1·cos + k2·sin with constant k's, so an
        // axis-aligned axis folds to the familiar sparse matrix.
        let x = q[0];
        let (s, c) = (x.sin(), x.cos());
        // A mimic offset b by the angle-sum identities, so that sin and cos of
        // the source coordinate stay shared.
        let (s, c) = if offset == 0.0 {
            (s, c)
        } else {
            let (sb, cb) = (S::constant(offset.sin()), S::constant(offset.cos()));
            let (s_cb, c_sb) = (s * cb, c * sb);
            let (c_cb, s_sb) = (c * cb, s * sb);
            (s_cb + c_sb, c_cb - s_sb)
        };
        let axis = &self.axis;
        let aat = axis * axis.transpose();
        let skew = axis.cross_matrix();
        let r = core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                let delta = if i == j { 1.0 } else { 0.0 };
                let k0 = S::constant(aat[(i, j)]);
                let k1 = S::constant(delta - aat[(i, j)]);
                let k2 = S::constant(skew[(i, j)]);
                let tc = k1 * c;
                let ts = k2 * s;
                let t = tc + ts;
                k0 + t
            })
        });
        Transform { r, p: vzero() }
    }
    fn column(&self, _k: usize) -> Motion<S> {
        Motion {
            angular: vconst(&self.axis),
            linear: vzero(),
        }
    }
    fn accelerate(
        &self,
        a_in: &Motion<S>,
        v_in: &Motion<S>,
        v: &Motion<S>,
        s_qd: &Motion<S>,
        s_qdd: &Motion<S>,
    ) -> Motion<S> {
        accelerate_rotational(a_in, v_in, v, s_qd, s_qdd)
    }
    fn inertia_times_column(&self, c: &Inertia<S>, _k: usize) -> Force<S> {
        // (I_o a, a × h)
        let axis = vconst(&self.axis);
        Force {
            angular: mv(&c.rotational, &axis),
            linear: cross(&axis, &c.first_moment),
        }
    }
}

impl<S: Scalar> JointModel<S> for Prismatic {
    fn nq(&self) -> usize {
        1
    }
    fn nv(&self) -> usize {
        1
    }
    fn joint_motion(&self, q: &[S], offset: f64) -> Transform<S> {
        let a = vconst(&self.axis);
        let d = q[0] + S::constant(offset);
        Transform {
            r: identity(),
            p: vscale(d, &a),
        }
    }
    fn column(&self, _k: usize) -> Motion<S> {
        Motion {
            angular: vzero(),
            linear: vconst(&self.axis),
        }
    }
    fn accelerate(
        &self,
        a_in: &Motion<S>,
        _v_in: &Motion<S>,
        v: &Motion<S>,
        s_qd: &Motion<S>,
        s_qdd: &Motion<S>,
    ) -> Motion<S> {
        // v × (0, a q̇) = (0, ω × a q̇).
        let wxs = cross(&v.angular, &s_qd.linear);
        Motion {
            angular: a_in.angular,
            linear: vadd3(&a_in.linear, &s_qdd.linear, &wxs),
        }
    }
    fn inertia_times_column(&self, c: &Inertia<S>, _k: usize) -> Force<S> {
        // (h × a, m a)
        let axis = vconst(&self.axis);
        Force {
            angular: cross(&c.first_moment, &axis),
            linear: vscale(c.mass, &axis),
        }
    }
}

impl<S: Scalar> JointModel<S> for Spherical {
    fn nq(&self) -> usize {
        4
    }
    fn nv(&self) -> usize {
        3
    }
    fn joint_motion(&self, q: &[S], _offset: f64) -> Transform<S> {
        Transform {
            r: quaternion_rotation(q),
            p: vzero(),
        }
    }
    fn column(&self, k: usize) -> Motion<S> {
        Motion {
            angular: unit(k),
            linear: vzero(),
        }
    }
    fn motion(&self, v: &[S]) -> Motion<S> {
        Motion {
            angular: [v[0], v[1], v[2]],
            linear: vzero(),
        }
    }
    fn transpose(&self, f: &Force<S>) -> JointValues<S> {
        JointValues::new(&f.angular)
    }
    fn accelerate(
        &self,
        a_in: &Motion<S>,
        v_in: &Motion<S>,
        v: &Motion<S>,
        s_qd: &Motion<S>,
        s_qdd: &Motion<S>,
    ) -> Motion<S> {
        accelerate_rotational(a_in, v_in, v, s_qd, s_qdd)
    }
    fn inertia_times_column(&self, c: &Inertia<S>, k: usize) -> Force<S> {
        let e = unit(k);
        Force {
            angular: mv(&c.rotational, &e),
            linear: cross(&e, &c.first_moment),
        }
    }
    fn tangent(&self, q: &[S], v: &[S], out: &mut [S]) {
        quaternion_rate(q, &[v[0], v[1], v[2]], out);
    }
}

impl<S: Scalar> JointModel<S> for Planar {
    fn nq(&self) -> usize {
        4
    }
    fn nv(&self) -> usize {
        3
    }
    fn joint_motion(&self, q: &[S], _offset: f64) -> Transform<S> {
        let (x, y, c, s) = (q[0], q[1], q[2], q[3]);
        let (z, o) = (S::zero(), S::one());
        Transform {
            r: [[c, -s, z], [s, c, z], [z, z, o]],
            p: [x, y, z],
        }
    }
    fn column(&self, k: usize) -> Motion<S> {
        if k == 2 {
            Motion {
                angular: unit(2),
                linear: vzero(),
            }
        } else {
            Motion {
                angular: vzero(),
                linear: unit(k),
            }
        }
    }
    fn motion(&self, v: &[S]) -> Motion<S> {
        let z = S::zero();
        Motion {
            angular: [z, z, v[2]],
            linear: [v[0], v[1], z],
        }
    }
    fn transpose(&self, f: &Force<S>) -> JointValues<S> {
        JointValues::new(&[f.linear[0], f.linear[1], f.angular[2]])
    }
    fn accelerate(
        &self,
        a_in: &Motion<S>,
        v_in: &Motion<S>,
        _v: &Motion<S>,
        s_qd: &Motion<S>,
        s_qdd: &Motion<S>,
    ) -> Motion<S> {
        // v × S q̇ = v_in × S q̇, since S q̇ × S q̇ = 0.
        let c = v_in.cross(s_qd);
        a_in.add(s_qdd).add(&c)
    }
    fn inertia_times_column(&self, c: &Inertia<S>, k: usize) -> Force<S> {
        c.mul_motion(&JointModel::<S>::column(self, k))
    }
    fn tangent(&self, q: &[S], v: &[S], out: &mut [S]) {
        // (ẋ, ẏ) = R (vx, vy); (ċ, ṡ) = ω (−s, c).
        let (c, s) = (q[2], q[3]);
        out[0] = c * v[0] - s * v[1];
        out[1] = s * v[0] + c * v[1];
        out[2] = -(s * v[2]);
        out[3] = c * v[2];
    }
}

impl<S: Scalar> JointModel<S> for FreeFlyer {
    fn nq(&self) -> usize {
        7
    }
    fn nv(&self) -> usize {
        6
    }
    fn joint_motion(&self, q: &[S], _offset: f64) -> Transform<S> {
        Transform {
            r: quaternion_rotation(&q[3..7]),
            p: [q[0], q[1], q[2]],
        }
    }
    fn column(&self, k: usize) -> Motion<S> {
        // Linear first, as in the velocity order [v, ω].
        if k < 3 {
            Motion {
                angular: vzero(),
                linear: unit(k),
            }
        } else {
            Motion {
                angular: unit(k - 3),
                linear: vzero(),
            }
        }
    }
    fn motion(&self, v: &[S]) -> Motion<S> {
        Motion {
            angular: [v[3], v[4], v[5]],
            linear: [v[0], v[1], v[2]],
        }
    }
    fn transpose(&self, f: &Force<S>) -> JointValues<S> {
        JointValues::new(&[
            f.linear[0],
            f.linear[1],
            f.linear[2],
            f.angular[0],
            f.angular[1],
            f.angular[2],
        ])
    }
    fn accelerate(
        &self,
        a_in: &Motion<S>,
        _v_in: &Motion<S>,
        _v: &Motion<S>,
        _s_qd: &Motion<S>,
        s_qdd: &Motion<S>,
    ) -> Motion<S> {
        // A root: the world at rest is the parent, so v × S q̇ = v × v = 0.
        a_in.add(s_qdd)
    }
    fn inertia_times_column(&self, c: &Inertia<S>, k: usize) -> Force<S> {
        c.mul_motion(&JointModel::<S>::column(self, k))
    }
    fn tangent(&self, q: &[S], v: &[S], out: &mut [S]) {
        // The base-frame translation in world axes, then the quaternion's rate.
        let r = quaternion_rotation(&q[3..7]);
        let dp = mv(&r, &[v[0], v[1], v[2]]);
        out[..3].copy_from_slice(&dp);
        quaternion_rate(&q[3..7], &[v[3], v[4], v[5]], &mut out[3..7]);
    }
}

/// Any joint model (Pinocchio's `JointModelVariant`): the one place that
/// dispatches on the kind.
#[derive(Clone, Copy, Debug)]
pub enum AnyJoint {
    /// Revolute or continuous.
    Revolute(Revolute),
    /// Prismatic.
    Prismatic(Prismatic),
    /// Ball.
    Spherical(Spherical),
    /// Planar.
    Planar(Planar),
    /// Free-flyer.
    FreeFlyer(FreeFlyer),
}

impl AnyJoint {
    /// The joint model of a model joint's kind.
    pub fn of(joint: &Joint) -> Self {
        match joint.kind {
            JointKind::Revolute | JointKind::Continuous => {
                AnyJoint::Revolute(Revolute { axis: joint.axis })
            }
            JointKind::Prismatic => AnyJoint::Prismatic(Prismatic { axis: joint.axis }),
            JointKind::Spherical => AnyJoint::Spherical(Spherical),
            JointKind::Planar => AnyJoint::Planar(Planar),
            JointKind::FreeFlyer => AnyJoint::FreeFlyer(FreeFlyer),
        }
    }
}

macro_rules! dispatch {
    ($self:ident, $j:ident => $e:expr) => {
        match $self {
            AnyJoint::Revolute($j) => $e,
            AnyJoint::Prismatic($j) => $e,
            AnyJoint::Spherical($j) => $e,
            AnyJoint::Planar($j) => $e,
            AnyJoint::FreeFlyer($j) => $e,
        }
    };
}
pub(crate) use dispatch;

impl<S: Scalar> JointModel<S> for AnyJoint {
    fn nq(&self) -> usize {
        dispatch!(self, j => JointModel::<S>::nq(j))
    }
    fn nv(&self) -> usize {
        dispatch!(self, j => JointModel::<S>::nv(j))
    }
    fn joint_motion(&self, q: &[S], offset: f64) -> Transform<S> {
        dispatch!(self, j => j.joint_motion(q, offset))
    }
    fn column(&self, k: usize) -> Motion<S> {
        dispatch!(self, j => j.column(k))
    }
    fn motion(&self, v: &[S]) -> Motion<S> {
        dispatch!(self, j => j.motion(v))
    }
    fn transpose(&self, f: &Force<S>) -> JointValues<S> {
        dispatch!(self, j => j.transpose(f))
    }
    fn accelerate(
        &self,
        a_in: &Motion<S>,
        v_in: &Motion<S>,
        v: &Motion<S>,
        s_qd: &Motion<S>,
        s_qdd: &Motion<S>,
    ) -> Motion<S> {
        dispatch!(self, j => j.accelerate(a_in, v_in, v, s_qd, s_qdd))
    }
    fn inertia_times_column(&self, c: &Inertia<S>, k: usize) -> Force<S> {
        dispatch!(self, j => j.inertia_times_column(c, k))
    }
    fn tangent(&self, q: &[S], v: &[S], out: &mut [S]) {
        dispatch!(self, j => j.tangent(q, v, out))
    }
}

/// A model joint as the algorithms see it: its joint model, its place in the
/// tree and its coordinates, with a mimic joint's coupling applied.
#[derive(Clone, Copy, Debug)]
pub struct JointView<'m> {
    /// The model's joint.
    pub joint: &'m Joint,
    /// Its joint model.
    pub model: AnyJoint,
}

impl<'m> JointView<'m> {
    /// The view of `joint`.
    pub fn new(joint: &'m Joint) -> Self {
        Self {
            joint,
            model: AnyJoint::of(joint),
        }
    }

    /// The parent body, `None` at a root.
    pub fn parent(&self) -> Option<usize> {
        self.joint.parent
    }

    /// Number of velocity columns of the joint model (a mimic joint has one,
    /// though it owns no coordinate).
    pub fn columns(&self) -> usize {
        JointModel::<f64>::nv(&self.model)
    }

    /// The velocity coordinate driving column `k`, and the factor:
    /// `(idx_v + k, 1)`, or `(source idx_v, multiplier)` for a mimic joint.
    pub fn driver(&self, k: usize) -> (usize, f64) {
        match &self.joint.mimic {
            Some(m) => (m.idx_v, m.multiplier),
            None => (self.joint.idx_v + k, 1.0),
        }
    }

    /// Parent body frame → body frame for the configuration `q` (the whole
    /// vector; the joint reads its own coordinates).
    pub fn transform<S: Scalar>(&self, q: &[S]) -> Transform<S> {
        let origin = Transform::constant(&self.joint.origin);
        let motion = match &self.joint.mimic {
            Some(m) => {
                let x = S::constant(m.multiplier) * q[m.idx_q];
                self.model.joint_motion(&[x], m.offset)
            }
            None => self.model.joint_motion(
                &q[self.joint.idx_q..self.joint.idx_q + self.joint.kind.nq()],
                0.0,
            ),
        };
        origin.compose(&motion)
    }

    /// `S v_j` from a velocity-sized vector (`q̇` or `q̈`): the joint's own
    /// entries, or `multiplier ·` the source's for a mimic joint.
    pub fn motion<S: Scalar>(&self, v: &[S]) -> Motion<S> {
        match &self.joint.mimic {
            Some(m) => {
                let rate = S::constant(m.multiplier) * v[m.idx_v];
                self.model.motion(&[rate])
            }
            None => {
                let k = self.joint.idx_v;
                self.model.motion(&v[k..k + self.joint.kind.nv()])
            }
        }
    }

    /// Adds `Sᵀ f` (times a mimic joint's multiplier) to the entries of `tau`
    /// of the coordinates driving the joint.
    pub fn add_transpose<S: Scalar>(&self, f: &Force<S>, tau: &mut [S]) {
        let t = self.model.transpose(f);
        for (c, &x) in t.values[..t.len].iter().enumerate() {
            let (k, a) = self.driver(c);
            let ax = if a == 1.0 { x } else { S::constant(a) * x };
            tau[k] = tau[k] + ax;
        }
    }
}
