//! 3-D algebra over a [`Scalar`]: vectors, row-major matrices and rigid
//! transforms, as plain arrays.
//!
//! Plain arrays rather than nalgebra types, because the order of every
//! product and sum is part of the contract with the symbolic scalar (it is
//! the order of the emitted statements): a dot product forms its three
//! products first and sums them left to right.

use nalgebra::{Matrix3, Vector3};
use symdyn_model::RigidTransform;

use crate::scalar::Scalar;

/// A 3-vector.
pub type Vec3<S> = [S; 3];
/// A 3×3 matrix, row-major.
pub type Mat3<S> = [[S; 3]; 3];

/// The constant vector `v`.
pub fn vconst<S: Scalar>(v: &Vector3<f64>) -> Vec3<S> {
    [S::constant(v[0]), S::constant(v[1]), S::constant(v[2])]
}

/// The constant matrix `m`.
pub fn mconst<S: Scalar>(m: &Matrix3<f64>) -> Mat3<S> {
    core::array::from_fn(|i| core::array::from_fn(|j| S::constant(m[(i, j)])))
}

/// The zero vector.
pub fn vzero<S: Scalar>() -> Vec3<S> {
    [S::zero(); 3]
}

/// The identity matrix.
pub fn identity<S: Scalar>() -> Mat3<S> {
    let (o, z) = (S::one(), S::zero());
    [[o, z, z], [z, o, z], [z, z, o]]
}

/// `a · b`: the three products, then their sum from the left.
pub fn dot<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> S {
    let t: [S; 3] = core::array::from_fn(|i| a[i] * b[i]);
    t[0] + t[1] + t[2]
}

/// `a × b`.
pub fn cross<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    core::array::from_fn(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let x = a[j] * b[k];
        let y = a[k] * b[j];
        x - y
    })
}

/// `a + b`.
pub fn vadd<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    core::array::from_fn(|i| a[i] + b[i])
}

/// `a − b`.
pub fn vsub<S: Scalar>(a: &Vec3<S>, b: &Vec3<S>) -> Vec3<S> {
    core::array::from_fn(|i| a[i] - b[i])
}

/// `k · a`.
pub fn vscale<S: Scalar>(k: S, a: &Vec3<S>) -> Vec3<S> {
    core::array::from_fn(|i| k * a[i])
}

/// `m · v`.
pub fn mv<S: Scalar>(m: &Mat3<S>, v: &Vec3<S>) -> Vec3<S> {
    core::array::from_fn(|i| dot(&m[i], v))
}

/// `mᵀ · v`.
pub fn mtv<S: Scalar>(m: &Mat3<S>, v: &Vec3<S>) -> Vec3<S> {
    core::array::from_fn(|i| dot(&[m[0][i], m[1][i], m[2][i]], v))
}

/// `a · b`.
pub fn mm<S: Scalar>(a: &Mat3<S>, b: &Mat3<S>) -> Mat3<S> {
    core::array::from_fn(|i| core::array::from_fn(|j| dot(&a[i], &[b[0][j], b[1][j], b[2][j]])))
}

/// The symmetric matrix whose upper triangle is `entry(i, j)`, `i ≤ j`,
/// formed row by row.
pub fn symmetric<S: Scalar>(mut entry: impl FnMut(usize, usize) -> S) -> Mat3<S> {
    let mut m = [[S::zero(); 3]; 3];
    for i in 0..3 {
        for j in i..3 {
            let e = entry(i, j);
            m[i][j] = e;
            m[j][i] = e;
        }
    }
    m
}

/// A rigid transform `x_parent = r · x_child + p`.
#[derive(Clone, Copy, Debug)]
pub struct Transform<S> {
    /// Rotation, row-major.
    pub r: Mat3<S>,
    /// Translation.
    pub p: Vec3<S>,
}

impl<S: Scalar> Transform<S> {
    /// The identity.
    pub fn identity() -> Self {
        Self {
            r: identity(),
            p: vzero(),
        }
    }

    /// The model's constant transform `t`.
    pub fn constant(t: &RigidTransform) -> Self {
        Self {
            r: mconst(&t.rotation),
            p: vconst(&t.translation),
        }
    }

    /// `self · other`.
    pub fn compose(&self, other: &Transform<S>) -> Transform<S> {
        let r = mm(&self.r, &other.r);
        let rp = mv(&self.r, &other.p);
        let p = vadd(&rp, &self.p);
        Transform { r, p }
    }
}

impl Transform<f64> {
    /// As the model's [`RigidTransform`].
    pub fn to_rigid(&self) -> RigidTransform {
        RigidTransform {
            rotation: Matrix3::from_fn(|i, j| self.r[i][j]),
            translation: Vector3::from(self.p),
        }
    }
}
