//! Gravity-compensated PD control.

use super::{Controller, Gains, Reference};
use crate::robot::{Dynamics, JointVector, Real};

/// Gravity-compensated PD (the lecture's joint compliance control):
/// `τ = ĝ(q) + K e + D ė` with `e = q_d − q`, `ė = q̇_d − q̇`.
///
/// `ĝ` is the gravity of the controller's `model`, which need not be the
/// plant (see [`ScaledGravity`](super::ScaledGravity)). With `ĝ = g` the
/// set-point is exponentially stable; with `ĝ ≠ g` the arm settles where
/// `K e = g(q) − ĝ(q)` ([`predicted_steady_state_error`](super::predicted_steady_state_error)).
#[derive(Debug, Clone)]
///
/// The scalar `T` (default `f64`) is the model's: on a `Dynamics<N, f32>`
/// model with `f32` gains and reference the controller runs in `f32`.
pub struct PdGravity<'m, M: ?Sized, R, const N: usize, T = f64> {
    model: &'m M,
    reference: R,
    gains: Gains<N, T>,
}

impl<'m, M, R, const N: usize, T: Real> PdGravity<'m, M, R, N, T>
where
    M: Dynamics<N, T> + ?Sized,
    R: Reference<N, T>,
{
    /// A PD controller with gravity compensation from `model`, tracking `reference`.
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

    /// The reference being tracked.
    pub fn reference(&self) -> &R {
        &self.reference
    }
}

impl<M, R, const N: usize, T: Real> Controller<N, T> for PdGravity<'_, M, R, N, T>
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
        let e = r.q - q;
        let ed = r.qd - qd;
        self.model.gravity(q) + self.gains.kp.component_mul(&e) + self.gains.kd.component_mul(&ed)
    }
}
