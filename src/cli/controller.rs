//! The controllers of `circle` and `simulate`: which law, its gains, and the
//! boxed controller built from them.

use clap::ValueEnum;
use symdyn::runtime::control::{
    CastReference, ComputedTorque, Controller, Gains, PdGravity, Pid, PidGains, Reference,
};
use symdyn::runtime::{Dynamics, Jacobian, JointMatrix, JointVector, Kinematics, RigidTransform};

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

/// The `kind` controller in `f32` on the `f32` `model`, tracking the `f64`
/// `reference` with `gains` rounded to `f32`, seen from the `f64` loop: the
/// measured state and each reference sample are rounded to `f32` at the
/// controller's input, the torque widened (exactly) at its output. What a
/// controller on a single-precision FPU does between `f64` sensors and plant.
pub fn build_f32<'m, const N: usize, M, T>(
    kind: ControllerKind,
    model: &'m M,
    reference: T,
    gains: &ControllerGains<N>,
) -> Box<dyn Controller<N> + 'm>
where
    M: Dynamics<N, f32> + ?Sized,
    T: Reference<N> + 'm,
{
    let reference = CastReference(reference);
    let inner: Box<dyn Controller<N, f32> + 'm> = match kind {
        ControllerKind::Pd => Box::new(PdGravity::new(model, reference, gains.pd.cast())),
        ControllerKind::Pid => Box::new(Pid::new(model, reference, gains.pid.cast())),
        ControllerKind::Ct => Box::new(ComputedTorque::new(model, reference, gains.ct.cast())),
    };
    Box::new(InF32(inner))
}

/// An `f32` controller in an `f64` loop (see [`build_f32`]).
struct InF32<C>(C);

impl<const N: usize, C: Controller<N, f32> + ?Sized> Controller<N> for InF32<Box<C>> {
    fn torque(&mut self, t: f64, q: &JointVector<N>, qd: &JointVector<N>) -> JointVector<N> {
        let round = |v: &JointVector<N>| v.map(|x| x as f32);
        self.0.torque(t, &round(q), &round(qd)).map(f64::from)
    }

    fn reset(&mut self) {
        self.0.reset();
    }
}

/// No `f32` model: the type of `circle`'s `f32` model for robots that have
/// none (every robot but the UR5e). It has no values, so its methods cannot
/// be called.
#[derive(Debug, Clone, Copy)]
pub enum NoF32 {}

impl<const N: usize> Kinematics<N, f32> for NoF32 {
    fn joint_names(&self) -> [&str; N] {
        match *self {}
    }
    fn q_min(&self) -> JointVector<N, f32> {
        match *self {}
    }
    fn q_max(&self) -> JointVector<N, f32> {
        match *self {}
    }
    fn fk(&self, _: &JointVector<N, f32>) -> RigidTransform<f32> {
        match *self {}
    }
    fn jacobian(&self, _: &JointVector<N, f32>) -> Jacobian<N, f32> {
        match *self {}
    }
}

impl<const N: usize> Dynamics<N, f32> for NoF32 {
    fn mass_matrix(&self, _: &JointVector<N, f32>) -> JointMatrix<N, f32> {
        match *self {}
    }
    fn gravity(&self, _: &JointVector<N, f32>) -> JointVector<N, f32> {
        match *self {}
    }
    fn coriolis_matrix(
        &self,
        _: &JointVector<N, f32>,
        _: &JointVector<N, f32>,
    ) -> JointMatrix<N, f32> {
        match *self {}
    }
    fn inverse_dynamics(
        &self,
        _: &JointVector<N, f32>,
        _: &JointVector<N, f32>,
        _: &JointVector<N, f32>,
    ) -> JointVector<N, f32> {
        match *self {}
    }
    fn forward_dynamics(
        &self,
        _: &JointVector<N, f32>,
        _: &JointVector<N, f32>,
        _: &JointVector<N, f32>,
    ) -> JointVector<N, f32> {
        match *self {}
    }
    fn kinetic_energy(&self, _: &JointVector<N, f32>, _: &JointVector<N, f32>) -> f32 {
        match *self {}
    }
    fn potential_energy(&self, _: &JointVector<N, f32>) -> f32 {
        match *self {}
    }
}
