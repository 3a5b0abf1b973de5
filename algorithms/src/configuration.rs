//! The configuration space of each joint model (Pinocchio's `integrate`,
//! `difference`, `neutral`, `randomConfiguration`), and of a whole model
//! joint by joint. Numeric (`f64`): these run outside the recorded
//! algorithms, in integrators, IK steps and tests.
//!
//! `integrate(q, v)` follows the constant velocity `v` for unit time on the
//! joint's manifold (the exponential map), and `difference(q₀, q₁)` is its
//! inverse, the `v` with `integrate(q₀, v) = q₁`. Revolute and prismatic
//! joints are Euclidean; a ball joint moves on SO(3) (`quat ⊗ exp(ω/2)`, `ω`
//! in the child frame), a planar joint on SE(2), the free-flyer on SE(3),
//! both with the velocity in the child frame.

use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector4};
use symdyn_model::{JointKind, Model};

use crate::joint::{AnyJoint, FreeFlyer, Planar, Prismatic, Revolute, Spherical};

/// A joint model's configuration manifold.
pub trait ConfigurationSpace {
    /// `out = q ⊕ v`.
    fn integrate(&self, q: &[f64], v: &[f64], out: &mut [f64]);
    /// `out = q₁ ⊖ q₀`.
    fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]);
    /// The neutral configuration (zero, the identity rotation): the model's
    /// [`JointKind::neutral`], the one table of these values.
    fn neutral(&self, out: &mut [f64]);
    /// A random configuration: Euclidean coordinates uniform in
    /// `[−half_width, half_width]`, rotations uniform; `uniform` draws from
    /// `[0, 1)`.
    fn random(&self, uniform: &mut dyn FnMut() -> f64, half_width: f64, out: &mut [f64]);
}

fn euclidean_random(uniform: &mut dyn FnMut() -> f64, half_width: f64) -> f64 {
    (2.0 * uniform() - 1.0) * half_width
}

macro_rules! euclidean {
    ($t:ty) => {
        impl ConfigurationSpace for $t {
            fn integrate(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
                out[0] = q[0] + v[0];
            }
            fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
                out[0] = q1[0] - q0[0];
            }
            fn neutral(&self, out: &mut [f64]) {
                out[0] = JointKind::Revolute.neutral()[0];
            }
            fn random(&self, uniform: &mut dyn FnMut() -> f64, half_width: f64, out: &mut [f64]) {
                out[0] = euclidean_random(uniform, half_width);
            }
        }
    };
}
euclidean!(Revolute);
euclidean!(Prismatic);

fn quat(q: &[f64]) -> UnitQuaternion<f64> {
    // [x y z w] storage, taken as given (integrate keeps it unit to rounding).
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(q[3], q[0], q[1], q[2]))
}

fn store(r: &UnitQuaternion<f64>, out: &mut [f64]) {
    let c = r.as_ref().coords; // [i j k w]
    out[..4].copy_from_slice(&[c[0], c[1], c[2], c[3]]);
}

/// A uniformly random unit quaternion (Shoemake), `[x y z w]`.
fn random_quaternion(uniform: &mut dyn FnMut() -> f64) -> Vector4<f64> {
    let (u1, u2, u3) = (uniform(), uniform(), uniform());
    let tau = 2.0 * core::f64::consts::PI;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    Vector4::new(
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
        b * (tau * u3).cos(),
    )
}

impl ConfigurationSpace for Spherical {
    fn integrate(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        let w = Vector3::new(v[0], v[1], v[2]);
        store(&(quat(q) * UnitQuaternion::from_scaled_axis(w)), out);
    }
    fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        let w = (quat(q0).inverse() * quat(q1)).scaled_axis();
        out[..3].copy_from_slice(w.as_slice());
    }
    fn neutral(&self, out: &mut [f64]) {
        out[..4].copy_from_slice(JointKind::Spherical.neutral());
    }
    fn random(&self, uniform: &mut dyn FnMut() -> f64, _half_width: f64, out: &mut [f64]) {
        out[..4].copy_from_slice(random_quaternion(uniform).as_slice());
    }
}

/// SE(2)'s `V(ω)`: the displacement of a unit-time motion with body rates
/// `(vx, vy, ω)` is `R V(ω) (vx, vy)`.
fn se2_v(w: f64) -> (f64, f64) {
    // V = [[a, −b], [b, a]] with a = sin ω / ω, b = (1 − cos ω) / ω.
    if w.abs() < 1e-6 {
        (1.0 - w * w / 6.0, w / 2.0 - w * w * w / 24.0)
    } else {
        (w.sin() / w, (1.0 - w.cos()) / w)
    }
}

impl ConfigurationSpace for Planar {
    fn integrate(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        let (c, s) = (q[2], q[3]);
        let (a, b) = se2_v(v[2]);
        let (dx, dy) = (a * v[0] - b * v[1], b * v[0] + a * v[1]);
        let (cw, sw) = (v[2].cos(), v[2].sin());
        out[0] = q[0] + c * dx - s * dy;
        out[1] = q[1] + s * dx + c * dy;
        out[2] = c * cw - s * sw;
        out[3] = s * cw + c * sw;
    }
    fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        let (c, s) = (q0[2], q0[3]);
        let w = (c * q1[3] - s * q1[2]).atan2(c * q1[2] + s * q1[3]);
        let (px, py) = (q1[0] - q0[0], q1[1] - q0[1]);
        // Rᵀ Δp, then V⁻¹ = [[a, b], [−b, a]] / (a² + b²).
        let (lx, ly) = (c * px + s * py, -s * px + c * py);
        let (a, b) = se2_v(w);
        let d = a * a + b * b;
        out[0] = (a * lx + b * ly) / d;
        out[1] = (-b * lx + a * ly) / d;
        out[2] = w;
    }
    fn neutral(&self, out: &mut [f64]) {
        out[..4].copy_from_slice(JointKind::Planar.neutral());
    }
    fn random(&self, uniform: &mut dyn FnMut() -> f64, half_width: f64, out: &mut [f64]) {
        out[0] = euclidean_random(uniform, half_width);
        out[1] = euclidean_random(uniform, half_width);
        let t = (2.0 * uniform() - 1.0) * core::f64::consts::PI;
        out[2] = t.cos();
        out[3] = t.sin();
    }
}

/// SO(3)'s left Jacobian `V(φ) = 1 + (1 − cos θ)/θ² [φ]× + (θ − sin θ)/θ³ [φ]×²`.
fn so3_left_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let t = phi.norm();
    let k = phi.cross_matrix();
    let (a, b) = if t < 1e-4 {
        (0.5 - t * t / 24.0, 1.0 / 6.0 - t * t / 120.0)
    } else {
        ((1.0 - t.cos()) / (t * t), (t - t.sin()) / (t * t * t))
    };
    Matrix3::identity() + k * a + k * k * b
}

impl ConfigurationSpace for FreeFlyer {
    fn integrate(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        let r = quat(&q[3..7]);
        let (rho, phi) = (
            Vector3::new(v[0], v[1], v[2]),
            Vector3::new(v[3], v[4], v[5]),
        );
        let dp = r * (so3_left_jacobian(&phi) * rho);
        for k in 0..3 {
            out[k] = q[k] + dp[k];
        }
        store(&(r * UnitQuaternion::from_scaled_axis(phi)), &mut out[3..7]);
    }
    fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        let (r0, r1) = (quat(&q0[3..7]), quat(&q1[3..7]));
        let phi = (r0.inverse() * r1).scaled_axis();
        let dp = Vector3::new(q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]);
        let v = so3_left_jacobian(&phi)
            .try_inverse()
            .expect("SO(3)'s left Jacobian is invertible for angles below 2π")
            * (r0.inverse() * dp);
        out[..3].copy_from_slice(v.as_slice());
        out[3..6].copy_from_slice(phi.as_slice());
    }
    fn neutral(&self, out: &mut [f64]) {
        out[..7].copy_from_slice(JointKind::FreeFlyer.neutral());
    }
    fn random(&self, uniform: &mut dyn FnMut() -> f64, half_width: f64, out: &mut [f64]) {
        for x in out[..3].iter_mut() {
            *x = euclidean_random(uniform, half_width);
        }
        out[3..7].copy_from_slice(random_quaternion(uniform).as_slice());
    }
}

impl ConfigurationSpace for AnyJoint {
    fn integrate(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        crate::joint::dispatch!(self, j => j.integrate(q, v, out))
    }
    fn difference(&self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        crate::joint::dispatch!(self, j => j.difference(q0, q1, out))
    }
    fn neutral(&self, out: &mut [f64]) {
        crate::joint::dispatch!(self, j => j.neutral(out))
    }
    fn random(&self, uniform: &mut dyn FnMut() -> f64, half_width: f64, out: &mut [f64]) {
        crate::joint::dispatch!(self, j => j.random(uniform, half_width, out))
    }
}

/// Each independent joint's coordinate ranges `(q, v)` and model.
fn joints(
    model: &Model,
) -> impl Iterator<Item = (AnyJoint, core::ops::Range<usize>, core::ops::Range<usize>)> + '_ {
    model
        .independent_joints()
        .map(|j| (AnyJoint::of(j), j.q_range(), j.v_range()))
}

/// `out = q ⊕ v` for the whole model (length `nq`; `v` of length `nv`).
pub fn integrate(model: &Model, q: &[f64], v: &[f64], out: &mut [f64]) {
    for (j, rq, rv) in joints(model) {
        j.integrate(&q[rq.clone()], &v[rv], &mut out[rq]);
    }
}

/// `out = q₁ ⊖ q₀` for the whole model (length `nv`).
pub fn difference(model: &Model, q0: &[f64], q1: &[f64], out: &mut [f64]) {
    for (j, rq, rv) in joints(model) {
        j.difference(&q0[rq.clone()], &q1[rq], &mut out[rv]);
    }
}

/// The neutral configuration of the whole model.
pub fn neutral(model: &Model, out: &mut [f64]) {
    for (j, rq, _) in joints(model) {
        j.neutral(&mut out[rq]);
    }
}

/// A random configuration of the whole model ([`ConfigurationSpace::random`]).
pub fn random(model: &Model, uniform: &mut dyn FnMut() -> f64, half_width: f64, out: &mut [f64]) {
    for (j, rq, _) in joints(model) {
        j.random(uniform, half_width, &mut out[rq]);
    }
}
