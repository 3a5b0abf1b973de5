//! Fixed-step forward-dynamics simulation of `(q, q̇)` under a controller.
//!
//! The plant is any [`Dynamics`] robot (a generated one, a
//! [`GenericRobot`](crate::GenericRobot), or a wrapper such as
//! [`WithPayload`](crate::control::WithPayload)). Each step:
//!
//! 1. the [`Controller`] is sampled at `t_k = k·dt` with the measured state;
//! 2. the command is clamped to the torque limits (actuator saturation) and
//!    held constant over `[t_k, t_{k+1})` (zero-order hold, as in a digital
//!    controller running at `1/dt`);
//! 3. the state is advanced with `q̈ = FD(q, q̇, τ − b∘q̇)` (viscous damping `b`
//!    is part of the plant, so it is evaluated inside every integrator stage);
//! 4. the new state is checked: a NaN/infinity or `|q̇_i|` above the
//!    divergence bound stops the run with a [`SimError`] naming the time and
//!    the joint.
//!
//! A step allocates nothing; recording is the caller's business through the
//! observer callback (or [`Simulator::record`], which preallocates).
//!
//! The state, torques and settings are in the plant's scalar `T` (`f64`
//! unless named; a plant implementing `Dynamics<N, f32>` is simulated in
//! `f32`, for a plant model on the controller's own single-precision FPU).
//! Time is `f64` whatever `T` is (see [`Controller`]), and errors report
//! their values widened to `f64` (exact).
//!
//! ```
//! use symdyn_runtime::simulate::{SimConfig, Simulator, State};
//! # use symdyn_runtime::{Dynamics, JointVector, Kinematics, JointMatrix, Jacobian, RigidTransform};
//! # struct Pendulum;
//! # impl Kinematics<1> for Pendulum {
//! #     fn joint_names(&self) -> [&str; 1] { ["j"] }
//! #     fn q_min(&self) -> JointVector<1> { [-10.0].into() }
//! #     fn q_max(&self) -> JointVector<1> { [10.0].into() }
//! #     fn fk(&self, _q: &JointVector<1>) -> RigidTransform { RigidTransform::identity() }
//! #     fn jacobian(&self, _q: &JointVector<1>) -> Jacobian<1> { Jacobian::zeros() }
//! # }
//! # impl Dynamics<1> for Pendulum {
//! #     fn mass_matrix(&self, _q: &JointVector<1>) -> JointMatrix<1> { JointMatrix::identity() }
//! #     fn gravity(&self, q: &JointVector<1>) -> JointVector<1> { [9.81 * q[0].sin()].into() }
//! #     fn coriolis_matrix(&self, _q: &JointVector<1>, _qd: &JointVector<1>) -> JointMatrix<1> { JointMatrix::zeros() }
//! #     fn inverse_dynamics(&self, q: &JointVector<1>, _qd: &JointVector<1>, qdd: &JointVector<1>) -> JointVector<1> { qdd + self.gravity(q) }
//! #     fn forward_dynamics(&self, q: &JointVector<1>, _qd: &JointVector<1>, tau: &JointVector<1>) -> JointVector<1> { tau - self.gravity(q) }
//! #     fn kinetic_energy(&self, _q: &JointVector<1>, qd: &JointVector<1>) -> f64 { 0.5 * qd[0] * qd[0] }
//! #     fn potential_energy(&self, q: &JointVector<1>) -> f64 { -9.81 * q[0].cos() }
//! # }
//! // A pendulum (M = 1, g = 9.81 sin q) released at 0.3 rad, no torque.
//! let sim = Simulator::new(&Pendulum, SimConfig::default()).unwrap();
//! let mut unforced = |_t: f64, _q: &JointVector<1>, _qd: &JointVector<1>| JointVector::<1>::zeros();
//! let start = State::at_rest([0.3].into());
//! let end = sim.run(start, 2.0, &mut unforced, |_| {}).unwrap();
//! let e0 = Pendulum.potential_energy(&start.q);
//! let e1 = Pendulum.kinetic_energy(&end.q, &end.qd) + Pendulum.potential_energy(&end.q);
//! assert!((e1 - e0).abs() < 1e-9 * e0.abs());
//! ```

#[cfg(all(feature = "alloc", not(feature = "std")))]
use alloc::vec::Vec;

use crate::control::Controller;
#[cfg(not(feature = "std"))]
use crate::math::Float;
use crate::robot::{Dynamics, JointVector, Real};

/// Time integration scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Integrator {
    /// Classical 4th-order Runge–Kutta (four forward-dynamics calls per step).
    #[default]
    Rk4,
    /// Semi-implicit Euler: `q̇' = q̇ + dt q̈(q, q̇)`, `q' = q + dt q̇'`. One
    /// forward-dynamics call per step and first order. (It is symplectic only
    /// for a constant mass matrix; for an arm, whose `M(q)` varies, its
    /// energy error is not bounded in general: prefer RK4 for accuracy.)
    SemiImplicitEuler,
}

impl Integrator {
    /// A lower-case name (`rk4`, `euler`).
    pub fn as_str(self) -> &'static str {
        match self {
            Integrator::Rk4 => "rk4",
            Integrator::SemiImplicitEuler => "euler",
        }
    }
}

/// Simulation settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimConfig<const N: usize, T = f64> {
    /// Fixed step, s (default 1e-3: 1 kHz, the control rate too). Always
    /// `f64`, like time; a step converts it to `T`.
    pub dt: f64,
    /// Integration scheme (default RK4).
    pub integrator: Integrator,
    /// Viscous joint damping `b_i ≥ 0` (N·m·s/rad): the plant sees `τ − b∘q̇`.
    /// Default zero. The explicit integrators need `b_i · dt / m_i ≲ 2`
    /// (`m_i` the joint's effective inertia) to stay stable: a UR5e's wrist 3
    /// (`m ≈ 2.6e-4 kg·m²`) tolerates `b ≲ 0.5` at 1 kHz.
    pub damping: JointVector<N, T>,
    /// Symmetric torque limits `|τ_i| ≤ limit_i` applied to the controller's
    /// command (`None`: unlimited, the default). Use `f64::INFINITY` for an
    /// unlimited joint.
    pub torque_limit: Option<JointVector<N, T>>,
    /// Divergence bound on every `|q̇_i|` (rad/s); exceeding it stops the run
    /// with [`SimError::Diverged`]. Default 1000 rad/s: far above any rating
    /// (a UR5e joint is rated π rad/s, yet its light wrist whips to ~120 rad/s
    /// when the unforced arm falls), and where `ω·dt = 1` at 1 kHz, so no
    /// fixed-step result means anything beyond it.
    pub max_speed: T,
}

impl<const N: usize, T: Real> Default for SimConfig<N, T> {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            integrator: Integrator::Rk4,
            damping: JointVector::zeros(),
            torque_limit: None,
            max_speed: T::of_f64(1000.0),
        }
    }
}

/// The simulated state at time `t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const N: usize, T = f64> {
    /// Time, s (`f64` whatever `T` is).
    pub t: f64,
    /// Joint positions.
    pub q: JointVector<N, T>,
    /// Joint velocities.
    pub qd: JointVector<N, T>,
}

impl<const N: usize, T: Real> State<N, T> {
    /// At `q`, at rest, at `t = 0`.
    pub fn at_rest(q: JointVector<N, T>) -> Self {
        Self {
            t: 0.0,
            q,
            qd: JointVector::zeros(),
        }
    }
}

/// One recorded sample: the state at `t` and the torque applied from `t` on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const N: usize, T = f64> {
    /// Time, s.
    pub t: f64,
    /// Joint positions at `t`.
    pub q: JointVector<N, T>,
    /// Joint velocities at `t`.
    pub qd: JointVector<N, T>,
    /// Torque applied over `[t, t + dt)`, after the torque limits.
    pub tau: JointVector<N, T>,
    /// The controller's command before the limits.
    pub tau_command: JointVector<N, T>,
}

/// Which quantity went bad.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// A joint position.
    Position,
    /// A joint velocity.
    Velocity,
    /// The controller's torque command.
    Torque,
}

impl core::fmt::Display for Quantity {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Quantity::Position => "position",
            Quantity::Velocity => "velocity",
            Quantity::Torque => "torque command",
        })
    }
}

/// Why a simulation stopped. Values are widened to `f64` (exact from `f32`),
/// so one error type serves every scalar.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A state value or the torque command became NaN or infinite.
    #[error("simulation stopped at t = {t:.6} s: the {quantity} of joint {joint} is {value}")]
    NonFinite {
        /// Simulated time, s.
        t: f64,
        /// Joint index (0-based).
        joint: usize,
        /// Which quantity.
        quantity: Quantity,
        /// The value found.
        value: f64,
    },
    /// A joint velocity exceeded [`SimConfig::max_speed`].
    #[error(
        "simulation diverged at t = {t:.6} s: joint {joint} velocity {speed:.4e} rad/s exceeds the bound {bound} rad/s"
    )]
    Diverged {
        /// Simulated time, s.
        t: f64,
        /// Joint index (0-based).
        joint: usize,
        /// `q̇_joint` found.
        speed: f64,
        /// The bound.
        bound: f64,
    },
    /// A setting is out of range.
    #[error("invalid simulation setting {name} = {value}: {reason}")]
    InvalidConfig {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
}

/// A fixed-step simulator of `plant` with the given settings, in the
/// plant's scalar `T` (default `f64`).
#[derive(Debug, Clone, Copy)]
pub struct Simulator<'p, P: ?Sized, const N: usize, T = f64> {
    plant: &'p P,
    config: SimConfig<N, T>,
}

impl<'p, P: Dynamics<N, T> + ?Sized, const N: usize, T: Real> Simulator<'p, P, N, T> {
    /// Checks `config` and builds the simulator.
    ///
    /// # Errors
    /// [`SimError::InvalidConfig`] for a non-positive or non-finite step, a
    /// negative or NaN damping or torque limit, or a non-positive speed bound.
    pub fn new(plant: &'p P, config: SimConfig<N, T>) -> Result<Self, SimError> {
        let bad = |name, value, reason| {
            Err(SimError::InvalidConfig {
                name,
                value,
                reason,
            })
        };
        if !(config.dt.is_finite() && config.dt > 0.0) {
            return bad("dt", config.dt, "must be positive and finite");
        }
        // NaN fails every comparison, so each check is written to be true
        // only for valid values.
        let valid_speed = config.max_speed > T::zero();
        if !valid_speed {
            return bad("max_speed", config.max_speed.as_f64(), "must be positive");
        }
        if let Some(&b) = config
            .damping
            .iter()
            .find(|b| !(b.is_finite() && **b >= T::zero()))
        {
            return bad("damping", b.as_f64(), "must be finite and non-negative");
        }
        // NaN or negative.
        let bad_limit = config.torque_limit.as_ref().and_then(|lim| {
            lim.iter().copied().find(|l| {
                l.partial_cmp(&T::zero())
                    .is_none_or(|o| o == core::cmp::Ordering::Less)
            })
        });
        if let Some(l) = bad_limit {
            return bad(
                "torque_limit",
                l.as_f64(),
                "must be non-negative (inf for none)",
            );
        }
        Ok(Self { plant, config })
    }

    /// The settings.
    pub fn config(&self) -> &SimConfig<N, T> {
        &self.config
    }

    /// The plant.
    pub fn plant(&self) -> &'p P {
        self.plant
    }

    /// The command after the torque limits.
    #[inline]
    pub fn limit_torque(&self, tau: &JointVector<N, T>) -> JointVector<N, T> {
        match &self.config.torque_limit {
            Some(lim) => tau.zip_map(lim, |t, l| t.clamp(-l, l)),
            None => *tau,
        }
    }

    /// `q̈` of the plant under the applied torque `tau` plus damping.
    #[inline]
    fn accel(
        &self,
        q: &JointVector<N, T>,
        qd: &JointVector<N, T>,
        tau: &JointVector<N, T>,
    ) -> JointVector<N, T> {
        let tau = tau - self.config.damping.component_mul(qd);
        self.plant.forward_dynamics(q, qd, &tau)
    }

    /// Advances `state` by one step `dt` with the *applied* torque `tau`
    /// (already limited) held constant, then checks the new state.
    ///
    /// # Errors
    /// [`SimError::NonFinite`] or [`SimError::Diverged`] at the new time.
    pub fn step(&self, state: &mut State<N, T>, tau: &JointVector<N, T>) -> Result<(), SimError> {
        let dt = T::of_f64(self.config.dt);
        // The step's fractions in `f64`, then rounded once: for `T = f64`
        // exactly the arithmetic of an `f64`-only integrator.
        let half = T::of_f64(0.5 * self.config.dt);
        let sixth = T::of_f64(self.config.dt / 6.0);
        let two = T::of_f64(2.0);
        let (q, qd) = (state.q, state.qd);
        match self.config.integrator {
            Integrator::Rk4 => {
                let k1q = qd;
                let k1v = self.accel(&q, &qd, tau);
                let q2 = q + k1q * half;
                let v2 = qd + k1v * half;
                let k2v = self.accel(&q2, &v2, tau);
                let q3 = q + v2 * half;
                let v3 = qd + k2v * half;
                let k3v = self.accel(&q3, &v3, tau);
                let q4 = q + v3 * dt;
                let v4 = qd + k3v * dt;
                let k4v = self.accel(&q4, &v4, tau);
                state.q = q + (k1q + v2 * two + v3 * two + v4) * sixth;
                state.qd = qd + (k1v + k2v * two + k3v * two + k4v) * sixth;
            }
            Integrator::SemiImplicitEuler => {
                let a = self.accel(&q, &qd, tau);
                state.qd = qd + a * dt;
                state.q = q + state.qd * dt;
            }
        }
        // `run` then resets the time to t0 + k·dt, so its sample times do not
        // accumulate rounding.
        state.t += self.config.dt;
        self.check(state)
    }

    fn check(&self, s: &State<N, T>) -> Result<(), SimError> {
        for j in 0..N {
            if !s.q[j].is_finite() {
                return Err(SimError::NonFinite {
                    t: s.t,
                    joint: j,
                    quantity: Quantity::Position,
                    value: s.q[j].as_f64(),
                });
            }
            if !s.qd[j].is_finite() {
                return Err(SimError::NonFinite {
                    t: s.t,
                    joint: j,
                    quantity: Quantity::Velocity,
                    value: s.qd[j].as_f64(),
                });
            }
            if s.qd[j].abs() > self.config.max_speed {
                return Err(SimError::Diverged {
                    t: s.t,
                    joint: j,
                    speed: s.qd[j].as_f64(),
                    bound: self.config.max_speed.as_f64(),
                });
            }
        }
        Ok(())
    }

    /// Number of steps for `duration` seconds: `round(duration / dt)`.
    pub fn steps(&self, duration: f64) -> usize {
        (duration / self.config.dt).round().max(0.0) as usize
    }

    /// Runs `steps(duration)` steps from `initial` under `controller` (a
    /// `duration` that is NaN, infinite or negative is
    /// [`SimError::InvalidConfig`]), calling
    /// `observer` with every sample `k = 0 ..= steps` (the last sample's
    /// torque is the command the controller gives at the final state, which
    /// is not applied). Returns the final state.
    ///
    /// Sample times are `initial.t + k·dt` exactly (no accumulated rounding).
    ///
    /// # Errors
    /// The first bad state or torque command, with its time and joint; the
    /// samples before it have been observed.
    pub fn run<C, O>(
        &self,
        initial: State<N, T>,
        duration: f64,
        controller: &mut C,
        mut observer: O,
    ) -> Result<State<N, T>, SimError>
    where
        C: Controller<N, T> + ?Sized,
        O: FnMut(&Sample<N, T>),
    {
        // NaN or infinity would run forever (`steps` saturates).
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(SimError::InvalidConfig {
                name: "duration",
                value: duration,
                reason: "must be finite and non-negative",
            });
        }
        self.check(&initial)?;
        let steps = self.steps(duration);
        let t0 = initial.t;
        let mut state = initial;
        for k in 0..=steps {
            state.t = t0 + k as f64 * self.config.dt;
            let command = controller.torque(state.t, &state.q, &state.qd);
            if let Some(j) = command.iter().position(|x| !x.is_finite()) {
                return Err(SimError::NonFinite {
                    t: state.t,
                    joint: j,
                    quantity: Quantity::Torque,
                    value: command[j].as_f64(),
                });
            }
            let tau = self.limit_torque(&command);
            observer(&Sample {
                t: state.t,
                q: state.q,
                qd: state.qd,
                tau,
                tau_command: command,
            });
            if k < steps {
                self.step(&mut state, &tau)?;
            }
        }
        Ok(state)
    }

    /// [`run`](Self::run), recording every sample into a preallocated `Vec`
    /// (feature `alloc`).
    ///
    /// # Errors
    /// As [`run`](Self::run); the partial recording is dropped.
    #[cfg(feature = "alloc")]
    pub fn record<C>(
        &self,
        initial: State<N, T>,
        duration: f64,
        controller: &mut C,
    ) -> Result<Vec<Sample<N, T>>, SimError>
    where
        C: Controller<N, T> + ?Sized,
    {
        let mut out = Vec::new();
        // Not `with_capacity`: a duration whose samples memory cannot hold
        // is an error, not an abort.
        if duration.is_finite() && out.try_reserve_exact(self.steps(duration) + 1).is_err() {
            return Err(SimError::InvalidConfig {
                name: "duration",
                value: duration,
                reason: "needs more samples than memory holds",
            });
        }
        self.run(initial, duration, controller, |s| out.push(*s))?;
        Ok(out)
    }
}

/// How the error of a regulation run settled ([`settling`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settling {
    /// The settling time: the last time the error was more than the band
    /// away from its final value. `None` when it has not settled by the end,
    /// or the run is unstable.
    pub time: Option<f64>,
    /// The largest error of the run.
    pub peak: f64,
    /// The error grew instead of decaying, or it never settled while the
    /// torque limits cut most commands (a limit cycle).
    pub unstable: bool,
}

/// What [`settling`] judges a run by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettlingCriteria {
    /// The band about the final error within which the error has settled
    /// (for example 1 % of the initial offset).
    pub band: f64,
    /// The closed loop's natural frequency ω, 1/s. The error has settled
    /// when it stayed in the band for five time constants (5/ω) and the arm
    /// has come to rest, `|q̇|∞ ≤ ω · band`: the speed of an error one band
    /// wide decaying at rate ω.
    pub omega: f64,
    /// The largest error expected: the larger of the initial offset and the
    /// predicted steady-state error. A peak above twice this is growth.
    pub expected: f64,
}

/// Judges a regulation run from its `(t, |e|∞)` samples `history`, its
/// final `|e|∞` and `|q̇|∞`, and the number of samples in which a torque
/// limit was active. It is unstable when the error grew (above twice
/// [`SettlingCriteria::expected`]), or when, in a run long enough to settle
/// (5/ω), it never settled while the limits cut the command in most
/// samples; a shorter run is all initial transient.
pub fn settling(
    history: &[(f64, f64)],
    final_error: f64,
    final_rate: f64,
    saturated: usize,
    criteria: &SettlingCriteria,
) -> Settling {
    let SettlingCriteria {
        band,
        omega,
        expected,
    } = *criteria;
    let peak = history.iter().map(|h| h.1).fold(0.0, f64::max);
    let last_out = history
        .iter()
        .rev()
        .find(|(_, e)| (e - final_error).abs() > band)
        .map_or(0.0, |(t, _)| *t);
    let end = history.last().map_or(0.0, |h| h.0);
    let at_rest = end - last_out >= 5.0 / omega && final_rate <= omega * band;
    let grew = peak.is_nan() || peak > 2.0 * expected;
    let cycling = end >= 5.0 / omega && 2 * saturated > history.len() && !at_rest;
    let unstable = grew || cycling;
    Settling {
        time: (!unstable && at_rest).then_some(last_out),
        peak,
        unstable,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `|e|∞ = e0 exp(−ω t)` sampled every `dt` for `duration`.
    fn decay(e0: f64, omega: f64, dt: f64, duration: f64) -> Vec<(f64, f64)> {
        let n = (duration / dt).round() as usize;
        (0..=n)
            .map(|k| {
                let t = k as f64 * dt;
                (t, e0 * (-omega * t).exp())
            })
            .collect()
    }

    const CRITERIA: SettlingCriteria = SettlingCriteria {
        band: 0.001,
        omega: 10.0,
        expected: 0.1,
    };

    #[test]
    fn a_decaying_error_settles_when_it_enters_the_band() {
        let h = decay(0.1, 10.0, 1e-3, 2.0);
        let end = h.last().unwrap().1;
        let s = settling(&h, end, 0.0, 0, &CRITERIA);
        assert!(!s.unstable);
        assert_eq!(s.peak, 0.1);
        // 0.1 e^(−10 t) − end = 0.001 at t = ln(100)/10 = 0.4605 s (end ≈ 2e-10).
        let t = s.time.unwrap();
        assert!((t - 100f64.ln() / 10.0).abs() < 2e-3, "{t}");
    }

    #[test]
    fn not_settled_runs_say_why() {
        // Too short to stay in the band for 5/ω = 0.5 s.
        let h = decay(0.1, 10.0, 1e-3, 0.6);
        let end = h.last().unwrap().1;
        let s = settling(&h, end, 0.0, 0, &CRITERIA);
        assert_eq!((s.time, s.unstable), (None, false));
        // Still moving at the end.
        let h = decay(0.1, 10.0, 1e-3, 2.0);
        let s = settling(&h, h.last().unwrap().1, 1.0, 0, &CRITERIA);
        assert_eq!((s.time, s.unstable), (None, false));
        // Growing past twice the expected error.
        let grown: Vec<(f64, f64)> = h.iter().map(|&(t, e)| (t, 0.1 / e * 1e-3)).collect();
        let s = settling(&grown, grown.last().unwrap().1, 0.0, 0, &CRITERIA);
        assert!(s.unstable && s.time.is_none());
        // A limit cycle: never settled, the limit active in most samples.
        let cycle: Vec<(f64, f64)> = (0..2000)
            .map(|k| (k as f64 * 1e-3, 0.05 + 0.04 * (k as f64 * 0.05).sin()))
            .collect();
        let s = settling(&cycle, cycle.last().unwrap().1, 0.5, 1500, &CRITERIA);
        assert!(s.unstable);
        // The same run with the limits mostly off is merely not settled.
        let s = settling(&cycle, cycle.last().unwrap().1, 0.5, 500, &CRITERIA);
        assert_eq!((s.time, s.unstable), (None, false));
    }
}
