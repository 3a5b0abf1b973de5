//! PID with gravity compensation and a clamped integral.

use super::{Controller, Gains, Reference};
use crate::robot::{Dynamics, JointMatrix, JointVector, Real};

/// PID gains: the PD part, the integral gain and the anti-windup clamp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains<const N: usize, T = f64> {
    /// Proportional and derivative gains (N·m/rad, N·m·s/rad).
    pub pd: Gains<N, T>,
    /// Integral gain `I` per joint (N·m/(rad·s)).
    pub ki: JointVector<N, T>,
    /// Anti-windup: each `|∫e_i dt|` is clamped to `integral_limit[i]` (rad·s),
    /// so the integral torque never exceeds `ki[i] · integral_limit[i]`.
    pub integral_limit: JointVector<N, T>,
}

impl<const N: usize, T: Real> PidGains<N, T> {
    /// PID gains whose integral torque is limited to `max_integral_torque`
    /// per joint (N·m): `integral_limit = max_integral_torque / ki`.
    ///
    /// The limit must exceed the constant disturbance to be rejected (for
    /// imperfect gravity compensation, `|g − ĝ|`), or a residual error remains.
    pub fn new(
        pd: Gains<N, T>,
        ki: JointVector<N, T>,
        max_integral_torque: JointVector<N, T>,
    ) -> Self {
        Self {
            pd,
            ki,
            integral_limit: max_integral_torque.zip_map(&ki, |t, k| {
                if k > T::zero() {
                    (t / k).abs()
                } else {
                    T::zero()
                }
            }),
        }
    }

    /// Gains as in [`Gains::from_mass_matrix`] plus `ki_i = k_i · M_ii ω³`.
    ///
    /// For a single joint of inertia `m` the closed loop is
    /// `m s³ + kd s² + kp s + ki`; in units of `ω` it is
    /// `σ³ + 2ζσ² + σ + k_i`, stable (Routh–Hurwitz) for `k_i < 2ζ`. Small
    /// `k_i` gives a slow integral pole near `σ ≈ −k_i`; `k_i = 0.25` with
    /// `ζ = 1` keeps all poles real-ish and well damped.
    pub fn from_mass_matrix(
        m: &JointMatrix<N, T>,
        omega: T,
        zeta: T,
        k_i: T,
        max_integral_torque: JointVector<N, T>,
    ) -> Self {
        let pd = Gains::from_mass_matrix(m, omega, zeta);
        let ki = m.diagonal() * (k_i * omega * omega * omega);
        Self::new(pd, ki, max_integral_torque)
    }

    /// The same gains in another scalar, each entry converted.
    pub fn cast<U: Real>(&self) -> PidGains<N, U> {
        let c = |v: &JointVector<N, T>| v.map(|x| U::of_f64(x.as_f64()));
        PidGains {
            pd: self.pd.cast(),
            ki: c(&self.ki),
            integral_limit: c(&self.integral_limit),
        }
    }
}

/// Gravity-compensated PID: `τ = ĝ(q) + K e + D ė + I ∫e dt` (lecture,
/// section 3), with the integral of each joint clamped to
/// `±integral_limit` (anti-windup by clamping).
///
/// The integral advances by `e(t_k) · (t_k − t_{k−1})` on each call (the
/// first call after construction or [`reset`](Controller::reset) only
/// records the time), so the controller works at any call rate. The time
/// step is taken in `f64` and then converted to the scalar `T` (default
/// `f64`; `f32` on an `f32` model), so it stays exact to `T`'s precision
/// however long the controller runs.
#[derive(Debug, Clone)]
pub struct Pid<'m, M: ?Sized, R, const N: usize, T = f64> {
    model: &'m M,
    reference: R,
    gains: PidGains<N, T>,
    integral: JointVector<N, T>,
    last_t: Option<f64>,
}

impl<'m, M, R, const N: usize, T: Real> Pid<'m, M, R, N, T>
where
    M: Dynamics<N, T> + ?Sized,
    R: Reference<N, T>,
{
    /// A PID controller with gravity compensation from `model`, tracking `reference`.
    pub fn new(model: &'m M, reference: R, gains: PidGains<N, T>) -> Self {
        Self {
            model,
            reference,
            gains,
            integral: JointVector::zeros(),
            last_t: None,
        }
    }

    /// The current integral `∫e dt` (rad·s), after clamping.
    pub fn integral(&self) -> &JointVector<N, T> {
        &self.integral
    }

    /// The gains.
    pub fn gains(&self) -> &PidGains<N, T> {
        &self.gains
    }
}

impl<M, R, const N: usize, T: Real> Controller<N, T> for Pid<'_, M, R, N, T>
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
        if let Some(last) = self.last_t {
            let dt = T::of_f64(t - last);
            let lim = &self.gains.integral_limit;
            for i in 0..N {
                // Clamping the state (not just the output) is what stops
                // windup: after saturation the integral unwinds at once when
                // the error changes sign.
                self.integral[i] = (self.integral[i] + e[i] * dt).clamp(-lim[i], lim[i]);
            }
        }
        self.last_t = Some(t);
        let g = &self.gains;
        self.model.gravity(q)
            + g.pd.kp.component_mul(&e)
            + g.pd.kd.component_mul(&ed)
            + g.ki.component_mul(&self.integral)
    }

    fn reset(&mut self) {
        self.integral = JointVector::zeros();
        self.last_t = None;
    }
}
