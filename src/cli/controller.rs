//! The controllers of `circle` and `simulate`: which law, its gains, and the
//! boxed controller built from them.

use clap::ValueEnum;
use symdyn::runtime::control::{
    ComputedTorque, Controller, Gains, PdGravity, Pid, PidGains, Reference,
};
use symdyn::runtime::{Dynamics, JointVector};

/// Which controller tracks the path.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerKind {
    /// Gravity-compensated PD, τ = ĝ(q) + K e + D ė (no feed-forward).
    Pd,
    /// PD + ĝ plus a clamped integral term.
    Pid,
    /// Computed torque with feed-forward, τ = M(q)(q̈_d + Kp e + Kd ė) + C q̇ + g.
    Ct,
}

impl ControllerKind {
    /// A one-line description of the law.
    pub fn describe(self) -> &'static str {
        match self {
            ControllerKind::Pd => "PD + gravity compensation",
            ControllerKind::Pid => "PID + gravity compensation (clamped integral)",
            ControllerKind::Ct => "computed torque with feed-forward",
        }
    }
}

/// The tuning given on the command line.
#[derive(Debug, Clone, Copy)]
pub struct Tuning {
    /// Natural frequency ω, rad/s.
    pub omega: f64,
    /// Damping ratio ζ.
    pub zeta: f64,
    /// PID integral gain in units of `M_ii ω³`.
    pub ki: f64,
}

/// The gains of every [`ControllerKind`], tuned at one pose.
#[derive(Debug, Clone, Copy)]
pub struct ControllerGains<const N: usize> {
    /// PD: `Kp_i = M_ii ω²`, `Kd_i = 2ζ M_ii ω` (N·m/rad, N·m·s/rad).
    pub pd: Gains<N>,
    /// PID: the PD gains plus `Ki_i = ki M_ii ω³`, `|Ki ∫e| ≤ ½ effort`.
    pub pid: PidGains<N>,
    /// Computed torque: `Kp = ω²`, `Kd = 2ζω` (1/s², 1/s).
    pub ct: Gains<N>,
}

impl<const N: usize> ControllerGains<N> {
    /// Gains from the diagonal of `model`'s mass matrix at `q`. The PID
    /// integral torque is capped at half of `effort`, or 1000 N·m on a joint
    /// without an effort limit.
    pub fn at_pose<M: Dynamics<N> + ?Sized>(
        model: &M,
        q: &JointVector<N>,
        effort: &JointVector<N>,
        tuning: Tuning,
    ) -> Self {
        let Tuning { omega, zeta, ki } = tuning;
        let m = model.mass_matrix(q);
        let cap = effort.map(|e| if e.is_finite() { 0.5 * e } else { 1e3 });
        Self {
            pd: Gains::from_mass_matrix(&m, omega, zeta),
            pid: PidGains::from_mass_matrix(&m, omega, zeta, ki, cap),
            ct: Gains::from_natural_frequency(omega, zeta),
        }
    }
}

/// The `kind` controller on `model`, tracking `reference` with `gains`.
pub fn build<'m, const N: usize, M, T>(
    kind: ControllerKind,
    model: &'m M,
    reference: T,
    gains: &ControllerGains<N>,
) -> Box<dyn Controller<N> + 'm>
where
    M: Dynamics<N> + ?Sized,
    T: Reference<N> + 'm,
{
    match kind {
        ControllerKind::Pd => Box::new(PdGravity::new(model, reference, gains.pd)),
        ControllerKind::Pid => Box::new(Pid::new(model, reference, gains.pid)),
        ControllerKind::Ct => Box::new(ComputedTorque::new(model, reference, gains.ct)),
    }
}
