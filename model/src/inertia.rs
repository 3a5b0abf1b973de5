//! Mass properties of a rigid body as a URDF gives them: mass, centre of
//! mass, rotational inertia about the centre of mass. The spatial form used by
//! the algorithms is [`SpatialInertia`](crate::SpatialInertia).

use nalgebra::{Matrix3, Vector3};

use crate::transform::RigidTransform;

/// Mass properties of a rigid body, in the body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass in body coordinates, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, in body axes, kg·m².
    pub inertia: Matrix3<f64>,
}

impl Inertia {
    /// A massless body.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The same body seen from a frame in which the body's frame sits at `t`.
    pub fn transformed(&self, t: &RigidTransform) -> Self {
        Self {
            mass: self.mass,
            com: t.transform_point(&self.com),
            inertia: t.rotation * self.inertia * t.rotation.transpose(),
        }
    }

    /// Two bodies rigidly joined, both given in the same frame
    /// (parallel-axis theorem about the common centre of mass).
    pub fn combined(&self, other: &Inertia) -> Self {
        let mass = self.mass + other.mass;
        if mass == 0.0 {
            return Self {
                mass: 0.0,
                com: Vector3::zeros(),
                inertia: self.inertia + other.inertia,
            };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |b: &Inertia| {
            let d = b.com - com;
            b.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * b.mass
        };
        Self {
            mass,
            com,
            inertia: shift(self) + shift(other),
        }
    }

    /// Rotational inertia about the body frame's origin:
    /// `I_o = I_c + m (|c|² 1 − c cᵀ)`.
    pub fn inertia_about_origin(&self) -> Matrix3<f64> {
        let c = self.com;
        self.inertia + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * self.mass
    }
}
