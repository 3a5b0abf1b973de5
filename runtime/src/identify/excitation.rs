//! Exciting trajectories: finite Fourier series within the joint limits.

use std::f64::consts::PI;

use nalgebra::{DMatrix, Vector3};

use super::{IdentifyError, regressor};
use crate::ik::SplitMix64;
use symdyn_model::Model;
use symdyn_model::params::BaseParams;

/// A periodic joint trajectory, per joint `i` (Swevers et al., IEEE TRA 1997):
///
/// `q_i(t) = q0_i + Σ_{l=1..L} [a_il/(ω l) sin(ω l t) − b_il/(ω l) cos(ω l t)]`,
///
/// so `q̇_i = Σ a_il cos(ω l t) + b_il sin(ω l t)` and
/// `q̈_i = Σ ω l (b_il cos(ω l t) − a_il sin(ω l t))`. It is periodic with
/// period `2π/ω` and, unlike a point-to-point motion, does not start at
/// rest: record whole periods once the motion is steady.
#[derive(Debug, Clone, PartialEq)]
pub struct FourierTrajectory {
    /// Base angular frequency `ω = 2π / period`, rad/s.
    pub omega: f64,
    /// Offsets `q0_i`.
    pub q0: Vec<f64>,
    /// Sine coefficients `a[i][l − 1]` (of the velocity's cosines), per joint.
    pub a: Vec<Vec<f64>>,
    /// Cosine coefficients `b[i][l − 1]`, per joint.
    pub b: Vec<Vec<f64>>,
}

impl FourierTrajectory {
    /// The period `2π/ω`, s.
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega
    }

    /// `(q, q̇, q̈)` at time `t`.
    pub fn sample(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = self.q0.len();
        let (mut q, mut qd, mut qdd) = (self.q0.clone(), vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            for (l, (&a, &b)) in self.a[i].iter().zip(&self.b[i]).enumerate() {
                let w = self.omega * (l + 1) as f64;
                let (s, c) = (w * t).sin_cos();
                q[i] += (a * s - b * c) / w;
                qd[i] += a * c + b * s;
                qdd[i] += w * (b * c - a * s);
            }
        }
        (q, qd, qdd)
    }

    /// Guaranteed bounds of joint `i`, for every `t`: `(max |q_i − q0_i|,
    /// max |q̇_i|, max |q̈_i|) ≤ (Σ r_l/(ω l), Σ r_l, Σ ω l r_l)` with
    /// `r_l = √(a_il² + b_il²)`, the amplitude of harmonic `l`.
    pub fn bounds(&self, i: usize) -> (f64, f64, f64) {
        let mut out = (0.0, 0.0, 0.0);
        for (l, (&a, &b)) in self.a[i].iter().zip(&self.b[i]).enumerate() {
            let (w, r) = (self.omega * (l + 1) as f64, a.hypot(b));
            out.0 += r / w;
            out.1 += r;
            out.2 += w * r;
        }
        out
    }
}

/// How [`excitation`] draws the trajectory. URDFs give position and velocity
/// limits but no acceleration limit, so that one is chosen here.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationSpec {
    /// Period of the Fourier series, s. Default 10.
    pub period: f64,
    /// Number of harmonics `L`. Default 5.
    pub harmonics: usize,
    /// Acceleration bound of every joint, rad/s² (m/s² for prismatic
    /// joints). Default 5.
    pub acceleration_limit: f64,
    /// Velocity bound where the URDF gives none, rad/s or m/s. Default 1.
    pub default_velocity_limit: f64,
    /// Fraction of each joint's half range the motion may use, around the
    /// middle of the range. The half range is capped at π (rotational) or
    /// 0.5 m (prismatic), which is also used for unbounded joints. Default 0.9.
    pub range_fraction: f64,
    /// Random draws; the one with the smallest condition number is kept. Default 16.
    pub draws: usize,
    /// Samples over one period at which a draw's condition number is
    /// evaluated. Default 100.
    pub samples: usize,
    /// Seed of the draws. Default 1.
    pub seed: u64,
}

impl Default for ExcitationSpec {
    fn default() -> Self {
        Self {
            period: 10.0,
            harmonics: 5,
            acceleration_limit: 5.0,
            default_velocity_limit: 1.0,
            range_fraction: 0.9,
            draws: 16,
            samples: 100,
            seed: 1,
        }
    }
}

impl ExcitationSpec {
    fn check(&self) -> Result<(), IdentifyError> {
        let positive = |name: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(IdentifyError::InvalidValue(format!(
                    "{name} must be finite and positive, got {x}"
                )))
            }
        };
        positive("the period", self.period)?;
        positive("the acceleration limit", self.acceleration_limit)?;
        positive("the default velocity limit", self.default_velocity_limit)?;
        positive("the range fraction", self.range_fraction)?;
        if self.range_fraction > 1.0 {
            return Err(IdentifyError::InvalidValue(format!(
                "the range fraction must be at most 1, got {}",
                self.range_fraction
            )));
        }
        for (name, n) in [
            ("harmonics", self.harmonics),
            ("draws", self.draws),
            ("samples", self.samples),
        ] {
            if n == 0 {
                return Err(IdentifyError::InvalidValue(format!(
                    "{name} must be at least 1"
                )));
            }
        }
        Ok(())
    }

    /// Each independent joint's `(centre, allowed deviation, velocity
    /// limit)`: the middle of its range, [`ExcitationSpec::range_fraction`]
    /// of its (capped) half range, and its URDF velocity limit (or
    /// [`ExcitationSpec::default_velocity_limit`]).
    pub fn joint_limits(&self, model: &Model) -> Vec<(f64, f64, f64)> {
        model
            .independent_joints()
            .map(|j| {
                let cap = if j.kind.is_rotational() { PI } else { 0.5 };
                let (lo, hi) = (j.lower, j.upper);
                let (centre, half) = if lo.is_finite() && hi.is_finite() {
                    (0.5 * (lo + hi), (0.5 * (hi - lo)).min(cap))
                } else {
                    (0.0, cap)
                };
                let v = j.velocity_limit;
                let v = if v.is_finite() && v > 0.0 {
                    v
                } else {
                    self.default_velocity_limit
                };
                (centre, self.range_fraction * half, v)
            })
            .collect()
    }

    /// One random draw: coefficients uniform in `[−1, 1]`, each joint scaled
    /// so that the tightest of its three [`FourierTrajectory::bounds`] equals
    /// its limit (so the others hold too).
    pub fn draw(
        &self,
        model: &Model,
        rng: &mut SplitMix64,
    ) -> Result<FourierTrajectory, IdentifyError> {
        self.check()?;
        let omega = 2.0 * PI / self.period;
        let limits = self.joint_limits(model);
        let mut t = FourierTrajectory {
            omega,
            q0: limits.iter().map(|l| l.0).collect(),
            a: Vec::new(),
            b: Vec::new(),
        };
        for _ in &limits {
            t.a.push(
                (0..self.harmonics)
                    .map(|_| rng.uniform(-1.0, 1.0))
                    .collect(),
            );
            t.b.push(
                (0..self.harmonics)
                    .map(|_| rng.uniform(-1.0, 1.0))
                    .collect(),
            );
        }
        for (i, &(_, dev, vel)) in limits.iter().enumerate() {
            let (p, v, a) = t.bounds(i);
            let s = (dev / p).min(vel / v).min(self.acceleration_limit / a);
            let s = if s.is_finite() { s } else { 0.0 };
            t.a[i]
                .iter_mut()
                .chain(t.b[i].iter_mut())
                .for_each(|c| *c *= s);
        }
        Ok(t)
    }
}

/// The chosen trajectory and its condition number.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// The best draw.
    pub trajectory: FourierTrajectory,
    /// `σ_max / σ_min` of its base regressor stacked over
    /// [`ExcitationSpec::samples`] samples of one period.
    pub condition: f64,
    /// The worst draw's condition number, for comparison.
    pub worst_condition: f64,
}

/// `σ_max / σ_min` (infinite when rank-deficient or empty).
pub fn condition_number(m: &DMatrix<f64>) -> f64 {
    if m.is_empty() {
        return f64::INFINITY;
    }
    let s = m.clone().svd(false, false).singular_values;
    let (min, max) = (s.min(), s.max());
    if min > 0.0 { max / min } else { f64::INFINITY }
}

/// A persistently exciting trajectory for `model`: the best of
/// [`ExcitationSpec::draws`] random Fourier series by the condition number
/// of the base regressor (columns `base.columns`) stacked over one period.
pub fn excitation(
    model: &Model,
    gravity: &Vector3<f64>,
    base: &BaseParams,
    spec: &ExcitationSpec,
) -> Result<Excitation, IdentifyError> {
    spec.check()?;
    let nv = model.nv();
    if nv == 0 {
        return Err(IdentifyError::NoMovingJoints);
    }
    if spec.samples * nv < base.count() {
        return Err(IdentifyError::TooFewSamples {
            rows: spec.samples * nv,
            params: base.count(),
        });
    }
    let mut rng = SplitMix64::new(spec.seed);
    let mut best: Option<(FourierTrajectory, f64)> = None;
    let mut worst: f64 = 0.0;
    for _ in 0..spec.draws {
        let t = spec.draw(model, &mut rng)?;
        let mut stacked = DMatrix::zeros(spec.samples * nv, base.count());
        for k in 0..spec.samples {
            let (q, qd, qdd) = t.sample(k as f64 * spec.period / spec.samples as f64);
            let y = regressor(model, gravity, &q, &qd, &qdd)?;
            stacked
                .view_mut((k * nv, 0), (nv, base.count()))
                .copy_from(&y.select_columns(base.columns.iter()));
        }
        let c = condition_number(&stacked);
        worst = worst.max(c);
        if best.as_ref().is_none_or(|b| c < b.1) {
            best = Some((t, c));
        }
    }
    let (trajectory, condition) =
        best.ok_or_else(|| IdentifyError::InvalidValue("draws must be at least 1".into()))?;
    Ok(Excitation {
        trajectory,
        condition,
        worst_condition: worst,
    })
}
