//! Computed-torque (inverse-dynamics) control.

use super::{Controller, Gains, Reference};
use crate::robot::{Dynamics, JointVector, Real};

/// Computed-torque control:
/// `τ = M(q)(q̈_d + Kp e + Kd ė) + C(q, q̇) q̇ + g(q)`.
///
/// With an exact model the closed loop is `ë + Kd ė + Kp e = 0` for every
/// joint, independent of the pose; gains are accelerations per error (see
/// [`Gains::from_natural_frequency`]). Evaluated as one inverse-dynamics call
/// `ID(q, q̇, v)` with `v = q̈_d + Kp e + Kd ė`, which equals the formula above
/// because `ID(q, q̇, v) = M v + C q̇ + g` by definition.
#[derive(Debug, Clone)]
///
/// The scalar `T` (default `f64`) is the model's: on a `Dynamics<N, f32>`
/// model with `f32` gains and reference the controller runs in `f32`.
pub struct ComputedTorque<'m, M: ?Sized, R, const N: usize, T = f64> {
    model: &'m M,
    reference: R,
    gains: Gains<N, T>,
}

impl<'m, M, R, const N: usize, T: Real> ComputedTorque<'m, M, R, N, T>
where
    M: Dynamics<N, T> + ?Sized,
    R: Reference<N, T>,
{
    /// A computed-torque controller using `model`, tracking `reference`.
    pub fn new(model: &'m M, reference: R, gains: Gains<N, T>) -> Self {
        Self {
            model,
            reference,
            gains,
        }
    }

    /// The gains.
    pub fn gains(&self) -> &Gains<N, T> {
        &self.gains
    }
}

impl<M, R, const N: usize, T: Real> Controller<N, T> for ComputedTorque<'_, M, R, N, T>
where
    M: Dynamics<N, T> + ?Sized,
    R: Reference<N, T>,
{
    #[inline]
    fn torque(
        &mut self,
        t: f64,
        q: &JointVector<N, T>,
        qd: &JointVector<N, T>,
    ) -> JointVector<N, T> {
        let r = self.reference.at(t);
        let v = r.qdd
            + self.gains.kp.component_mul(&(r.q - q))
            + self.gains.kd.component_mul(&(r.qd - qd));
        self.model.inverse_dynamics(q, qd, &v)
    }
}
