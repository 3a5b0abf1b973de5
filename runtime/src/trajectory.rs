//! Cartesian paths, smooth timing, and their joint-space trajectories by IK
//! (lecture practice task 3: draw a circle holding an orientation).
//!
//! - [`Circle`]: a circle in a plane, traversed once with [`quintic`] timing
//!   (starts and ends at rest, zero acceleration at both ends), holding a
//!   fixed tool orientation. [`Circle::default_task`] is the lecture's (and
//!   `symdyn circle`'s default): radius 0.1 m, centre (0.4, 0, 0.4), ZYZ
//!   (0°, 90°, 0°).
//! - [`solve_path`] solves IK ([`ik::LevenbergMarquardt`])
//!   at every sample of a [`CartesianPath`], each solve
//!   warm-started from the previous sample (via a second-order predictor), so
//!   the joint path is continuous; joint velocities and accelerations from the
//!   Cartesian velocity and acceleration: `q̇ = J⁺ ẋ` and its exact derivative
//!   `q̈ = J⁺ (ẍ − J̇ q̇) + (I − J⁺J) J̇ᵀ (J Jᵀ)⁻¹ ẋ` ([`min_norm_rates`]).
//! - [`JointPath`]: the result, usable as a controller
//!   [`Reference`].
//!
//! ```
//! use symdyn_runtime::trajectory::{quintic, Circle, CartesianPath};
//! let c = Circle::default_task(4.0);
//! let (s, sd, sdd) = quintic(0.0);
//! assert_eq!((s, sd, sdd), (0.0, 0.0, 0.0));
//! let p = c.sample(0.0);
//! // The lecture circle starts at centre + radius · u, u = +y for the default plane.
//! assert!((p.position - nalgebra::Vector3::new(0.4, 0.1, 0.4)).norm() < 1e-15);
//! ```

use core::f64::consts::PI;

#[cfg(all(feature = "alloc", not(feature = "std")))]
use alloc::vec::Vec;
use nalgebra::{Matrix3, SMatrix, Vector3, Vector6};

#[cfg(feature = "alloc")]
use crate::control::{JointTarget, Reference};
#[cfg(feature = "alloc")]
use crate::ik::IkSolver;
use crate::ik::{self, IkError, Tolerances};
#[cfg(not(feature = "std"))]
use crate::math::Float;
#[cfg(feature = "alloc")]
use crate::robot::Kinematics;
use crate::robot::{Jacobian, JointVector};
use symdyn_model::RigidTransform;

/// Time derivative of the geometric Jacobian, `J̇ = Σ_k ∂J/∂q_k q̇_k`, from the
/// Jacobian itself (base axes, rows `[v; ω]`, at a point fixed in the tip body).
///
/// For column `i`, with `ω_{i−1} = Σ_{j<i} J_ω,j q̇_j` the angular velocity of
/// the body carrying joint `i`'s axis:
/// - `J̇_ω,i = ω_{i−1} × J_ω,i` (the axis turns with that body),
/// - `J̇_v,i = ω_{i−1} × J_v,i + J_ω,i × Σ_{j≥i} J_v,j q̇_j`
///   (from `J_v,i = z_i × (p − o_i)`, the Jacobi identity and
///   `d/dt (p − o_i) = ω_{i−1} × (p − o_i) + Σ_{j≥i} J_v,j q̇_j`; for a
///   prismatic joint `J_ω,i = 0` and only the first term remains).
///
/// Columns of joints that do not move the tip are zero, and the joints that
/// do are ordered ancestor-first, so the sums over `j < i` are sums over the
/// tip's ancestors: this holds for trees as well as chains.
pub fn jacobian_dot<const N: usize>(j: &Jacobian<N>, qd: &JointVector<N>) -> Jacobian<N> {
    let v_tip: Vector3<f64> = j.fixed_view::<3, N>(0, 0) * qd;
    let mut jd = Jacobian::<N>::zeros();
    let mut omega = Vector3::zeros();
    let mut v_before = Vector3::zeros();
    for i in 0..N {
        let jv: Vector3<f64> = j.fixed_view::<3, 1>(0, i).into_owned();
        let jw: Vector3<f64> = j.fixed_view::<3, 1>(3, i).into_owned();
        let v_from_i = v_tip - v_before;
        let djv = omega.cross(&jv) + jw.cross(&v_from_i);
        let djw = omega.cross(&jw);
        jd.fixed_view_mut::<3, 1>(0, i).copy_from(&djv);
        jd.fixed_view_mut::<3, 1>(3, i).copy_from(&djw);
        omega += jw * qd[i];
        v_before += jv * qd[i];
    }
    jd
}

/// Quintic time scaling `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` on `τ ∈ [0, 1]`, with
/// `ds/dτ` and `d²s/dτ²`: `s` goes from 0 to 1 with zero velocity and
/// acceleration at both ends. Clamped outside `[0, 1]`.
pub fn quintic(tau: f64) -> (f64, f64, f64) {
    if tau <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    if tau >= 1.0 {
        return (1.0, 0.0, 0.0);
    }
    let t2 = tau * tau;
    let t3 = t2 * tau;
    (
        t3 * (10.0 - 15.0 * tau + 6.0 * t2),
        30.0 * t2 * (1.0 - tau) * (1.0 - tau),
        60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau),
    )
}

/// A tip pose with its velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianSample {
    /// Desired tip position (base frame), m.
    pub position: Vector3<f64>,
    /// Desired tip orientation (base frame).
    pub rotation: Matrix3<f64>,
    /// `[ṗ; ω]`, base axes.
    pub velocity: Vector6<f64>,
    /// `[p̈; ω̇]`, base axes.
    pub acceleration: Vector6<f64>,
}

impl CartesianSample {
    /// The pose as a transform.
    pub fn pose(&self) -> RigidTransform {
        RigidTransform {
            rotation: self.rotation,
            translation: self.position,
        }
    }
}

/// A timed tip motion.
pub trait CartesianPath {
    /// Duration, s; the path is defined on `[0, duration]`.
    fn duration(&self) -> f64;
    /// Desired pose, velocity and acceleration at `t`.
    fn sample(&self, t: f64) -> CartesianSample;
}

/// The plane a [`Circle`] is drawn in, by its normal.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Plane {
    /// Normal to the held tool axis (the rotation's z column): the tool points
    /// at the drawing surface, as a pen would. For the lecture's orientation
    /// the tool axis is base +x, so this is the plane `x = 0.4` (y-z).
    #[default]
    NormalToTool,
    /// The base y-z plane (normal +x).
    Yz,
    /// The base z-x plane (normal +y).
    Zx,
    /// The base x-y plane (normal +z, horizontal).
    Xy,
    /// Any unit normal.
    Normal(Vector3<f64>),
}

impl Plane {
    /// Orthonormal in-plane axes `(u, v)` with `u × v = n`.
    ///
    /// The named planes use the cyclic base axes: Yz → (y, z), Zx → (z, x),
    /// Xy → (x, y). For a normal `n` (given, or the tool axis),
    /// `u = normalize(e_z × n)` (horizontal) or `e_x` when `n ∥ e_z`, and
    /// `v = n × u`; for `n = +x` that is again `u = +y`, `v = +z`.
    pub fn axes(&self, tool_rotation: &Matrix3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let n = match self {
            Plane::Yz => return (Vector3::y(), Vector3::z()),
            Plane::Zx => return (Vector3::z(), Vector3::x()),
            Plane::Xy => return (Vector3::x(), Vector3::y()),
            Plane::NormalToTool => tool_rotation.column(2).into_owned(),
            Plane::Normal(n) => *n,
        }
        .normalize();
        let c = Vector3::z().cross(&n);
        let u = if c.norm() > 1e-9 {
            c.normalize()
        } else {
            Vector3::x()
        };
        (u, n.cross(&u))
    }
}

/// A circle traversed once in `period` seconds with [`quintic`] timing,
/// holding the tool orientation `rotation`.
///
/// Position at phase `φ = 2π s(t/T)`: `c + r (cos φ u + sin φ v)` with `(u, v)`
/// from [`Plane::axes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre, base frame, m.
    pub center: Vector3<f64>,
    /// Radius, m.
    pub radius: f64,
    /// In-plane unit axes; `u` points from the centre to the start point.
    pub u: Vector3<f64>,
    /// Second in-plane axis, `v = n × u`.
    pub v: Vector3<f64>,
    /// The held tool orientation.
    pub rotation: Matrix3<f64>,
    /// Duration of the lap, s.
    pub period: f64,
}

/// The tool orientation with tool z along base +x (and tool x along base −z):
/// ZYZ Euler (0°, 90°, 0°) = `R_y(90°)`, the lecture's. Equal to
/// [`so3::zyz_to_matrix`](crate::so3::zyz_to_matrix)`(0, π/2, 0)` with the
/// `cos(π/2) = 6e-17` entries exactly zero.
pub fn tool_z_along_base_x() -> Matrix3<f64> {
    Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0)
}

impl Circle {
    /// A circle of `radius` about `center` in `plane`, holding `rotation`.
    pub fn new(
        center: Vector3<f64>,
        radius: f64,
        rotation: Matrix3<f64>,
        plane: Plane,
        period: f64,
    ) -> Self {
        let (u, v) = plane.axes(&rotation);
        Self {
            center,
            radius,
            u,
            v,
            rotation,
            period,
        }
    }

    /// The default drawing task, the lecture's circle and `symdyn circle`'s
    /// defaults: radius 0.1 m, centre (0.4, 0, 0.4), tool z along base +x
    /// ([`tool_z_along_base_x`], ZYZ (0°, 90°, 0°)), in the plane normal to
    /// the tool axis (base y-z).
    pub fn default_task(period: f64) -> Self {
        Self::new(
            Vector3::new(0.4, 0.0, 0.4),
            0.1,
            tool_z_along_base_x(),
            Plane::NormalToTool,
            period,
        )
    }

    /// The ideal circle point at phase `phi` (rad).
    pub fn point(&self, phi: f64) -> Vector3<f64> {
        let (s, c) = phi.sin_cos();
        self.center + (self.u * c + self.v * s) * self.radius
    }

    /// Distance of `p` from the ideal circle (the nearest point on it, not
    /// the point at the current time).
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        let d = p - self.center;
        let n = self.u.cross(&self.v);
        let h = d.dot(&n);
        let in_plane = (d.dot(&self.u).powi(2) + d.dot(&self.v).powi(2)).sqrt();
        (h * h + (in_plane - self.radius).powi(2)).sqrt()
    }

    /// In-plane coordinates `(u, v)` of `p` relative to the centre, m.
    pub fn plane_coordinates(&self, p: &Vector3<f64>) -> (f64, f64) {
        let d = p - self.center;
        (d.dot(&self.u), d.dot(&self.v))
    }
}

impl CartesianPath for Circle {
    fn duration(&self) -> f64 {
        self.period
    }

    fn sample(&self, t: f64) -> CartesianSample {
        let (s, sd, sdd) = quintic(t / self.period);
        let w = 2.0 * PI;
        let (phi, phid, phidd) = (
            w * s,
            w * sd / self.period,
            w * sdd / (self.period * self.period),
        );
        let (sn, cs) = phi.sin_cos();
        let radial = self.u * cs + self.v * sn;
        let tangent = self.v * cs - self.u * sn;
        let p = self.center + radial * self.radius;
        let v = tangent * (self.radius * phid);
        let a = tangent * (self.radius * phidd) - radial * (self.radius * phid * phid);
        CartesianSample {
            position: p,
            rotation: self.rotation,
            velocity: Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0),
            acceleration: Vector6::new(a.x, a.y, a.z, 0.0, 0.0, 0.0),
        }
    }
}

/// The lecture's so(3) pose error `[p_des − p; R log(Rᵀ R_des)]` (base axes,
/// [`ik::so3_error`]) and its two norms: position error (m) and the geodesic
/// orientation error (rad).
pub fn pose_error(pose: &RigidTransform, target: &RigidTransform) -> (Vector6<f64>, f64, f64) {
    let e = ik::so3_error(pose, target);
    let (p, r) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
    (e, p, r)
}

/// Settings of [`solve_path`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathOptions {
    /// Sample period of the joint path, s (default 1e-3, the simulation step,
    /// so the controller reads the reference on its samples).
    pub dt: f64,
    /// IK tolerances (default 1e-10 m and 1e-10 rad: four orders below the
    /// 1e-6 targets, and the warm-started Gauss-Newton steps reach ~1e-15).
    pub tolerances: Tolerances,
    /// Trial steps per IK attempt (default 100).
    pub max_iterations: usize,
    /// Random restarts allowed for the *first* sample only (default 100). The
    /// later samples never restart: a restart could land on another IK
    /// branch, and the path must stay on the seed's.
    pub first_sample_restarts: usize,
    /// Largest joint change between consecutive samples before the path is
    /// declared discontinuous (rad; default 0.05 per sample, 50 rad/s at 1 kHz).
    pub max_joint_step: f64,
}

impl Default for PathOptions {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            tolerances: Tolerances {
                position: 1e-10,
                orientation: 1e-10,
            },
            max_iterations: 100,
            first_sample_restarts: 100,
            max_joint_step: 0.05,
        }
    }
}

/// Why [`solve_path`] failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PathError {
    /// The robot cannot hold a 6-D pose.
    #[error("the robot has {dof} joints; a pose path needs at least 6")]
    TooFewJoints {
        /// The robot's DoF.
        dof: usize,
    },
    /// The IK solver refused its input.
    #[error("IK failed at t = {t:.4} s: {source}")]
    Ik {
        /// Sample time, s.
        t: f64,
        /// The solver's error.
        source: IkError,
    },
    /// IK did not converge at a sample.
    #[error(
        "IK did not converge at t = {t:.4} s after {iterations} iterations \
         (position error {position_error:.3e} m, orientation error {orientation_error:.3e} rad)"
    )]
    NotConverged {
        /// Sample time, s.
        t: f64,
        /// Iterations spent.
        iterations: usize,
        /// Remaining position error, m.
        position_error: f64,
        /// Remaining orientation error, rad.
        orientation_error: f64,
    },
    /// Consecutive samples are too far apart in joint space (a branch jump).
    #[error("joint path jumps at t = {t:.4} s: joint {joint} moves {step:.4} rad in one sample")]
    Discontinuous {
        /// Sample time, s.
        t: f64,
        /// Joint index.
        joint: usize,
        /// The jump, rad.
        step: f64,
    },
    /// `J Jᵀ` is singular at a sample, so `q̇`, `q̈` are undefined.
    #[error("the Jacobian is singular at t = {t:.4} s")]
    Singular {
        /// Sample time, s.
        t: f64,
    },
    /// The path's duration over the step is not a sample count that fits
    /// in memory (or is not finite).
    #[error("the path needs {samples:e} samples, more than memory holds")]
    TooLong {
        /// `round(duration / dt) + 1`.
        samples: f64,
    },
    /// A setting is out of range.
    #[error("invalid path setting {name} = {value}")]
    InvalidOption {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

/// The minimum-norm joint velocity `q̇ = J⁺ ẋ` (`J⁺ = Jᵀ (J Jᵀ)⁻¹`) and its
/// exact time derivative along the motion, or `None` when `J Jᵀ` is not
/// positive definite.
///
/// With `y = (J Jᵀ)⁻¹ ẋ`, `q̇ = Jᵀ y`, so `q̈ = J̇ᵀ y + Jᵀ ẏ`: its row-space
/// part is fixed by `J q̈ = ẍ − J̇ q̇`, and its null-space part is
/// `(I − J⁺J) J̇ᵀ y`. Hence
///
/// `q̈ = J⁺ (ẍ − J̇ q̇) + (I − J⁺ J) J̇ᵀ y`.
///
/// For a square, non-singular `J` the second term vanishes. For a redundant
/// arm it does not: `J⁺ (ẍ − J̇ q̇)` alone (the minimum-norm *acceleration*)
/// is not the derivative of the minimum-norm *velocity*, and a path
/// integrated with it drifts in the null space away from `q̇ = J⁺ ẋ`.
pub fn min_norm_rates<const N: usize>(
    j: &Jacobian<N>,
    xd: &Vector6<f64>,
    xdd: &Vector6<f64>,
) -> Option<(JointVector<N>, JointVector<N>)> {
    let jjt: SMatrix<f64, 6, 6> = j * j.transpose();
    let ch = jjt.cholesky()?;
    let y = ch.solve(xd);
    let qd = j.transpose() * y;
    let jd = jacobian_dot(j, &qd);
    let row = j.transpose() * ch.solve(&(xdd - jd * qd));
    let w = jd.transpose() * y;
    let null = w - j.transpose() * ch.solve(&(j * w));
    Some((qd, row + null))
}

/// A sampled joint trajectory with its IK record (feature `alloc`).
#[cfg(feature = "alloc")]
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath<const N: usize> {
    /// Sample period, s; sample `k` is at `t = k·dt`.
    pub dt: f64,
    /// Joint positions.
    pub q: Vec<JointVector<N>>,
    /// Joint velocities `J⁺ ẋ`.
    pub qd: Vec<JointVector<N>>,
    /// Joint accelerations, the derivative of `J⁺ ẋ` ([`min_norm_rates`]).
    pub qdd: Vec<JointVector<N>>,
    /// IK iterations per sample.
    pub iterations: Vec<usize>,
    /// IK position error per sample, m.
    pub position_error: Vec<f64>,
    /// IK orientation error per sample, rad.
    pub orientation_error: Vec<f64>,
}

#[cfg(feature = "alloc")]
impl<const N: usize> JointPath<N> {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.q.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    /// Duration, s.
    pub fn duration(&self) -> f64 {
        self.len().saturating_sub(1) as f64 * self.dt
    }

    /// Sample time of sample `k`.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt
    }

    /// Largest joint change between consecutive samples, rad.
    pub fn max_joint_step(&self) -> f64 {
        self.q
            .windows(2)
            .map(|w| (w[1] - w[0]).amax())
            .fold(0.0, f64::max)
    }
}

/// The path's desired state at any `t`: on a sample time exactly the sample;
/// between samples, `q` and `q̇` from the cubic Hermite interpolant of the
/// neighbouring `(q, q̇)` and `q̈` linearly interpolated. Before 0 and after
/// the end, the first/last sample (a path that starts and ends at rest, like
/// [`Circle`]'s, then holds its end points).
#[cfg(feature = "alloc")]
impl<const N: usize> Reference<N> for JointPath<N> {
    fn at(&self, t: f64) -> JointTarget<N> {
        let n = self.len();
        if n == 0 {
            return JointTarget::hold(JointVector::zeros());
        }
        let x = t / self.dt;
        // Also catches a NaN time.
        if x.is_nan() || x <= 0.0 {
            return JointTarget {
                q: self.q[0],
                qd: self.qd[0],
                qdd: self.qdd[0],
            };
        }
        if x >= (n - 1) as f64 {
            return JointTarget {
                q: self.q[n - 1],
                qd: self.qd[n - 1],
                qdd: self.qdd[n - 1],
            };
        }
        let k = x.floor() as usize;
        let s = x - k as f64;
        // Sample times are k·dt, and t = k·dt comes in exactly as k·dt from the
        // simulator, so s is 0 there up to one rounding; snap it.
        if s < 1e-9 {
            return JointTarget {
                q: self.q[k],
                qd: self.qd[k],
                qdd: self.qdd[k],
            };
        }
        if s > 1.0 - 1e-9 {
            return JointTarget {
                q: self.q[k + 1],
                qd: self.qd[k + 1],
                qdd: self.qdd[k + 1],
            };
        }
        let h = self.dt;
        let (q0, q1, v0, v1) = (self.q[k], self.q[k + 1], self.qd[k], self.qd[k + 1]);
        let (s2, s3) = (s * s, s * s * s);
        let (h00, h10, h01, h11) = (
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        );
        let (d00, d10, d01, d11) = (
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        );
        JointTarget {
            q: q0 * h00 + v0 * (h * h10) + q1 * h01 + v1 * (h * h11),
            qd: (q0 * d00 + q1 * d01) / h + v0 * d10 + v1 * d11,
            qdd: self.qdd[k] * (1.0 - s) + self.qdd[k + 1] * s,
        }
    }
}

/// IK along `path` sampled every `opts.dt`, from `seed` (feature `alloc`).
///
/// Each sample is solved by [`ik::LevenbergMarquardt`] (joint limits inside
/// the iteration). Sample 0 starts from `seed` (random restarts allowed);
/// every later sample from the prediction `q_{k−1} + q̇_{k−1} dt + ½ q̈_{k−1} dt²`
/// with no restarts — a warm start one Taylor step ahead, so one
/// Gauss-Newton step usually suffices and the solution stays on the branch
/// the path started on. Velocities and accelerations are the minimum-norm
/// `q̇ = J⁺ ẋ` and its exact derivative ([`min_norm_rates`]; not finite
/// differences of `q`): for a 6-DoF arm away from singularities these are the
/// derivatives of the unique IK path; for a redundant arm the predictor makes
/// the path follow the minimum-norm velocity field (the IK corrections are
/// row-space steps and add no null-space motion), so they are its derivatives
/// too, to O(dt²).
///
/// # Errors
/// [`PathError`]: too few joints, IK refusing or not converging, a jump
/// between samples, a singular Jacobian.
#[cfg(feature = "alloc")]
pub fn solve_path<const N: usize, R, P>(
    robot: &R,
    path: &P,
    seed: &JointVector<N>,
    opts: &PathOptions,
) -> Result<JointPath<N>, PathError>
where
    R: Kinematics<N> + ?Sized,
    P: CartesianPath + ?Sized,
{
    if N < 6 {
        return Err(PathError::TooFewJoints { dof: N });
    }
    if !(opts.dt.is_finite() && opts.dt > 0.0) {
        return Err(PathError::InvalidOption {
            name: "dt",
            value: opts.dt,
        });
    }
    // The sample count, and the memory for it, before any work: a duration
    // that is not finite, or more samples than memory holds, is an error,
    // not an abort.
    let count = (path.duration() / opts.dt).round() + 1.0;
    let too_long = PathError::TooLong { samples: count };
    if !(count >= 1.0 && count <= (isize::MAX as usize / (24 * N + 32)) as f64) {
        return Err(too_long);
    }
    let samples = count as usize;
    let mut out = JointPath {
        dt: opts.dt,
        q: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
        iterations: Vec::new(),
        position_error: Vec::new(),
        orientation_error: Vec::new(),
    };
    let reserved = out.q.try_reserve_exact(samples).is_ok()
        && out.qd.try_reserve_exact(samples).is_ok()
        && out.qdd.try_reserve_exact(samples).is_ok()
        && out.iterations.try_reserve_exact(samples).is_ok()
        && out.position_error.try_reserve_exact(samples).is_ok()
        && out.orientation_error.try_reserve_exact(samples).is_ok();
    if !reserved {
        return Err(too_long);
    }
    let first = ik::LevenbergMarquardt {
        tolerances: opts.tolerances,
        max_iterations: opts.max_iterations,
        max_restarts: opts.first_sample_restarts,
        ..ik::LevenbergMarquardt::default()
    };
    let warm = ik::LevenbergMarquardt {
        max_restarts: 0,
        ..first
    };
    let mut guess = *seed;
    for k in 0..samples {
        let t = k as f64 * opts.dt;
        let target = path.sample(t);
        let solver = if k == 0 { &first } else { &warm };
        let sol = solver
            .solve(robot, &target.pose(), &guess)
            .map_err(|source| PathError::Ik { t, source })?;
        if !sol.converged {
            return Err(PathError::NotConverged {
                t,
                iterations: sol.iterations,
                position_error: sol.position_error,
                orientation_error: sol.orientation_error,
            });
        }
        let q = sol.q;
        if let Some(prev) = out.q.last() {
            let step: JointVector<N> = q - prev;
            let j = step.iamax();
            if step[j].abs() > opts.max_joint_step {
                return Err(PathError::Discontinuous {
                    t,
                    joint: j,
                    step: step[j].abs(),
                });
            }
        }
        let jac = robot.jacobian(&q);
        let (qd, qdd) = min_norm_rates(&jac, &target.velocity, &target.acceleration)
            .ok_or(PathError::Singular { t })?;
        guess = q + qd * opts.dt + qdd * (0.5 * opts.dt * opts.dt);
        out.q.push(q);
        out.qd.push(qd);
        out.qdd.push(qdd);
        out.iterations.push(sol.iterations);
        out.position_error.push(sol.position_error);
        out.orientation_error.push(sol.orientation_error);
    }
    Ok(out)
}
