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
//!   `q̈ = J⁺ (ẍ − J̇ q̇) + (I − J⁺J) J̇ᵀ (J Jᵀ)⁻¹ ẋ` ([`min_norm_rates`]); on a
//!   redundant tip path with null-space joint-limit avoidance
//!   `q̇ = J⁺ẋ + (I − J⁺J) q̇₀` ([`NullSpace`]), and for task masks
//!   ([`ik::Task`]), with their exact derivatives ([`path_rates`]).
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
use crate::ik::{self, IkError, Task, Tolerances};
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
    /// The rate `ṡ` of the path's normalised progress `s ∈ [0, 1]` at `t`,
    /// and its derivative `s̈`. A redundant arm's null-space motion in
    /// [`solve_path`] is scaled by `ṡ`, so it moves only while the path
    /// does and a path that starts and ends at rest keeps the arm at rest
    /// there. Default: uniform progress, `(1 / duration, 0)`.
    fn progress(&self, t: f64) -> (f64, f64) {
        let _ = t;
        (1.0 / self.duration(), 0.0)
    }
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

    /// The quintic timing: `ṡ = s'(t/T)/T`, `s̈ = s''(t/T)/T²`.
    fn progress(&self, t: f64) -> (f64, f64) {
        let (_, sd, sdd) = quintic(t / self.period);
        (sd / self.period, sdd / (self.period * self.period))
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
    /// What of the path's pose the tip must follow (default the full pose).
    pub task: Task,
    /// Joint-limit avoidance of a redundant arm (more joints on the tip path
    /// than the task has constraints): the gain `k` of the null-space
    /// velocity `q̇₀ = −k ṡ ∇H(q)` (see [`path_rates`]); default 1.0.
    /// 0 gives the minimum-norm path `q̇ = J⁺ẋ`.
    pub null_space_gain: f64,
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
            task: Task::Pose,
            null_space_gain: 1.0,
        }
    }
}

/// Why [`solve_path`] failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PathError {
    /// The tip has fewer joints on its path than the task has constraints.
    #[error(
        "the tip has {joints} joints on its path, fewer than the {constraints} constraints of the \
         task, so the path is generally unreachable; hold less of the pose (position and one \
         tool axis: 5 constraints; position only: 3)"
    )]
    TooFewJoints {
        /// Joints on the base → tip path.
        joints: usize,
        /// The task's constraints.
        constraints: usize,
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

/// Joint-limit avoidance for a redundant arm in [`path_rates`]: the
/// null-space velocity `q̇₀ = −k ṡ ∇H(q)` with the joint-limit cost
///
/// `H(q) = Σ_i d_i² / (1 − d_i²)`, `d_i = 2 (q_i − m_i) / (q_max,i − q_min,i)`
///
/// (`m_i` the middle of the range; `|d_i| = 1` at a limit), summed over the
/// joints with a finite range that move the tip: the gradient projection of
/// Liégeois (1977) with a cost that, unlike his quadratic one, grows without
/// bound at a limit (the form of Zghal et al. 1990, `Σ 1/(1 − d²)`, less its
/// constant): a quadratic cost lets the best compromise sit on one joint's
/// limit, which on the Panda's lecture circle it does. Scaling by
/// the progress rate `ṡ` makes the self-motion a function of the path
/// position (`k` is the rate per lap): it stops when the path stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NullSpace<const N: usize> {
    /// `k`, dimensionless (≈ how far, in units of `∇H`, the self-motion may
    /// carry the joints over one lap).
    pub gain: f64,
    /// Lower joint limits.
    pub lower: JointVector<N>,
    /// Upper joint limits.
    pub upper: JointVector<N>,
    /// `(ṡ, s̈)` at the sample ([`CartesianPath::progress`]).
    pub progress: (f64, f64),
}

impl<const N: usize> NullSpace<N> {
    /// `d_i` and its range factor `2 / (q_max,i − q_min,i)` for the joints in
    /// `joints` with a finite range; `d_i` is kept inside `(−1, 1)` (the IK
    /// may return a joint exactly at its limit).
    fn offsets(&self, q: &JointVector<N>, joints: &[bool; N]) -> [(f64, f64); N] {
        core::array::from_fn(|i| {
            let range = self.upper[i] - self.lower[i];
            if joints[i] && range.is_finite() && range > 0.0 {
                let d = 2.0 * (q[i] - 0.5 * (self.lower[i] + self.upper[i])) / range;
                (d.clamp(-LIMIT_D, LIMIT_D), 2.0 / range)
            } else {
                (0.0, 0.0)
            }
        })
    }

    /// `∇H` and the diagonal of `∇²H` at `q`, over the joints in `joints`.
    pub fn cost_gradient(
        &self,
        q: &JointVector<N>,
        joints: &[bool; N],
    ) -> (JointVector<N>, JointVector<N>) {
        let o = self.offsets(q, joints);
        let mut g = JointVector::<N>::zeros();
        let mut h = JointVector::<N>::zeros();
        for i in 0..N {
            let (d, c) = o[i];
            let s = 1.0 - d * d;
            g[i] = 2.0 * d / (s * s) * c;
            h[i] = (2.0 / (s * s) + 8.0 * d * d / (s * s * s)) * c * c;
        }
        (g, h)
    }

    /// `H(q)` over the joints in `joints`.
    pub fn cost(&self, q: &JointVector<N>, joints: &[bool; N]) -> f64 {
        self.offsets(q, joints)
            .iter()
            .map(|&(d, _)| d * d / (1.0 - d * d))
            .sum()
    }
}

/// `|d_i|` is clamped to this in the joint-limit cost: finite at a limit.
const LIMIT_D: f64 = 1.0 - 1e-6;

/// The task's velocity rows: `J_t q̇ = v` (unconstrained rows zero, marked
/// in `free`), for [`path_rates`].
struct TaskRows<const N: usize> {
    j: Jacobian<N>,
    v: Vector6<f64>,
    free: [bool; 6],
    /// Pointing task: the tool axis `a = R u` and the target-fixed axes
    /// `b_k = R_d c_k` across it (rows 3 and 4 are `b_k · a = 0`).
    axis: Option<(Vector3<f64>, [Vector3<f64>; 2])>,
}

fn task_rows<const N: usize>(
    task: &Task,
    pose: &RigidTransform,
    j: &Jacobian<N>,
    x: &CartesianSample,
) -> TaskRows<N> {
    match task {
        Task::Pose => TaskRows {
            j: *j,
            v: x.velocity,
            free: [false; 6],
            axis: None,
        },
        Task::Position | Task::Weighted(_) => {
            let w = match task {
                Task::Weighted(w) => *w,
                _ => [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
            };
            let mut jt = *j;
            for (r, &wr) in w.iter().enumerate() {
                jt.row_mut(r).scale_mut(wr);
            }
            TaskRows {
                j: jt,
                v: Vector6::from_fn(|r, _| w[r] * x.velocity[r]),
                free: core::array::from_fn(|r| w[r] == 0.0),
                axis: None,
            }
        }
        Task::PositionAxis(u) => {
            let u = u.normalize();
            let a = pose.rotation * u;
            let (c1, c2) = ik::basis_across(&u);
            let b = [x.rotation * c1, x.rotation * c2];
            let wd: Vector3<f64> = x.velocity.fixed_rows::<3>(3).into_owned();
            let mut jt = *j;
            let mut v = x.velocity;
            for k in 0..2 {
                // f_k = b_k · a: ḟ_k = ḃ_k · a + (a × b_k) · ω = 0.
                let row = a.cross(&b[k]).transpose() * j.fixed_rows::<3>(3);
                jt.row_mut(3 + k).copy_from(&row);
                v[3 + k] = -wd.cross(&b[k]).dot(&a);
            }
            jt.row_mut(5).fill(0.0);
            v[5] = 0.0;
            TaskRows {
                j: jt,
                v,
                free: [false, false, false, false, false, true],
                axis: Some((a, b)),
            }
        }
    }
}

/// Joint velocity and acceleration along a Cartesian path under a [`Task`],
/// with optional null-space joint-limit avoidance ([`NullSpace`]); `None`
/// where the task Jacobian is singular.
///
/// With the task rows `J_t q̇ = v` (`J_t = J`, `v = ẋ` for the full pose) and
/// the null-space velocity `z = q̇₀` (0 without `null`):
///
/// `q̇ = z + J_tᵀ y`, `y = (J_t J_tᵀ)⁻¹ (v − J_t z)`, i.e.
/// `q̇ = J_t⁺ v + (I − J_t⁺ J_t) z`,
///
/// and its exact time derivative along the motion: with the row-space
/// requirement `J_t q̈ = r` (`r = ẍ − J̇ q̇` for the pose rows; the pointing
/// rows' `r` follows from `d²/dt² (b_k · a) = 0`),
///
/// `q̈ = ż + J̇_tᵀ y + J_tᵀ ẏ`, `ẏ = (J_t J_tᵀ)⁻¹ (r − J_t ż − J_t J̇_tᵀ y)`,
///
/// where `ż = −k (s̈ ∇H + ṡ ∇²H q̇)`. Without `null` and for the full pose
/// this is [`min_norm_rates`]. `q` is the configuration (for `∇H`), `pose`
/// and `j` its FK and geometric Jacobian.
pub fn path_rates<const N: usize>(
    task: &Task,
    q: &JointVector<N>,
    pose: &RigidTransform,
    j: &Jacobian<N>,
    x: &CartesianSample,
    null: Option<&NullSpace<N>>,
) -> Option<(JointVector<N>, JointVector<N>)> {
    if null.is_none() && *task == Task::Pose {
        return min_norm_rates(j, &x.velocity, &x.acceleration);
    }
    let rows = task_rows(task, pose, j, x);
    let on_path = ik::path_joints(j);
    let mut a: SMatrix<f64, 6, 6> = rows.j * rows.j.transpose();
    // A relative 1e-12 on the diagonal: a task whose rows are dependent
    // everywhere (a 5-joint yaw-pitch-pitch-pitch-roll arm pointing its roll
    // axis: the roll joint cannot change position or axis) has a singular
    // `J_t J_tᵀ` but consistent rates; the tiny damping returns their
    // minimum-norm solution, and changes a full-rank one by ~1e-12 relative.
    let eps = 1e-12 * (a.trace() / 6.0).max(f64::MIN_POSITIVE);
    for r in 0..6 {
        if rows.free[r] {
            a[(r, r)] = 1.0;
        } else {
            a[(r, r)] += eps;
        }
    }
    let ch = a.cholesky()?;
    let (sd, sdd) = null.map(|n| n.progress).unwrap_or((0.0, 0.0));
    let (grad, hess) = match null {
        Some(n) => n.cost_gradient(q, &on_path),
        None => (JointVector::zeros(), JointVector::zeros()),
    };
    let k = null.map(|n| n.gain).unwrap_or(0.0);
    let z = grad * (-k * sd);
    let y = ch.solve(&(rows.v - rows.j * z));
    let qd = z + rows.j.transpose() * y;

    // Row-space requirement and the derivative of the task rows.
    let jd = jacobian_dot(j, &qd);
    let accel_all = x.acceleration - jd * qd;
    let mut jtd = Jacobian::<N>::zeros();
    let mut r = Vector6::zeros();
    match task {
        Task::Pose => {
            jtd = jd;
            r = accel_all;
        }
        Task::Position | Task::Weighted(_) => {
            let w = match task {
                Task::Weighted(w) => *w,
                _ => [1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
            };
            for row in 0..6 {
                jtd.set_row(row, &(jd.row(row) * w[row]));
                r[row] = w[row] * accel_all[row];
            }
        }
        Task::PositionAxis(_) => {
            let (ax, b) = rows.axis.expect("the pointing task has an axis");
            for row in 0..3 {
                jtd.set_row(row, &jd.row(row));
                r[row] = accel_all[row];
            }
            let jw = j.fixed_rows::<3>(3);
            let jwd = jd.fixed_rows::<3>(3);
            let omega: Vector3<f64> = jw * qd;
            let wd: Vector3<f64> = x.velocity.fixed_rows::<3>(3).into_owned();
            let wdd: Vector3<f64> = x.acceleration.fixed_rows::<3>(3).into_owned();
            let ad = omega.cross(&ax);
            for kk in 0..2 {
                let bd = wd.cross(&b[kk]);
                let bdd = wdd.cross(&b[kk]) + wd.cross(&bd);
                let row = (ad.cross(&b[kk]) + ax.cross(&bd)).transpose() * jw
                    + ax.cross(&b[kk]).transpose() * jwd;
                jtd.row_mut(3 + kk).copy_from(&row);
                r[3 + kk] = -(bdd.dot(&ax) + bd.dot(&ad)) - (row * qd)[0];
            }
        }
    }
    let zd = -(grad * sdd + hess.component_mul(&qd) * sd) * k;
    let jty = jtd.transpose() * y;
    let yd = ch.solve(&(r - rows.j * zd - rows.j * jty));
    let qdd = zd + jty + rows.j.transpose() * yd;
    Some((qd, qdd))
}

/// A sampled joint trajectory with its IK record (feature `alloc`).
#[cfg(feature = "alloc")]
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath<const N: usize> {
    /// Sample period, s; sample `k` is at `t = k·dt`.
    pub dt: f64,
    /// Joint positions.
    pub q: Vec<JointVector<N>>,
    /// Joint velocities ([`path_rates`]: `J⁺ ẋ`, plus the null-space term on a
    /// redundant tip path).
    pub qd: Vec<JointVector<N>>,
    /// Joint accelerations, the time derivative of `qd` ([`path_rates`]).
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

/// The start configuration of a redundant arm moved along its self-motion
/// manifold (the configurations that meet the same first target) to the
/// nearest minimum of the joint-limit cost `H`: projected gradient steps
/// `q ← IK(q − α (I − J⁺J) ∇H)` of at most 0.02 rad per joint, each
/// re-solved onto the target, while `H` falls (at most 500).
#[cfg(feature = "alloc")]
fn best_start<const N: usize, R>(
    robot: &R,
    solver: &ik::LevenbergMarquardt,
    target: &CartesianSample,
    mut q: JointVector<N>,
    null: &NullSpace<N>,
    on_path: &[bool; N],
) -> Result<JointVector<N>, IkError>
where
    R: Kinematics<N> + ?Sized,
{
    let still = CartesianSample {
        velocity: Vector6::zeros(),
        acceleration: Vector6::zeros(),
        ..*target
    };
    let mut cost = null.cost(&q, on_path);
    for _ in 0..500 {
        let (pose, j) = robot.fk_jacobian(&q);
        // (I − J⁺J)(−∇H): path_rates' q̇ at a standstill with ṡ = 1.
        let unit = NullSpace {
            progress: (1.0, 0.0),
            gain: 1.0,
            ..*null
        };
        let Some((dir, _)) = path_rates(&solver.task, &q, &pose, &j, &still, Some(&unit)) else {
            break;
        };
        let big = dir.amax();
        if big < 1e-9 {
            break;
        }
        let trial = q + dir * (0.02 / big).min(1.0);
        let sol = solver.solve(robot, &target.pose(), &trial)?;
        let c = null.cost(&sol.q, on_path);
        if !sol.converged || c >= cost {
            break;
        }
        q = sol.q;
        cost = c;
    }
    Ok(q)
}

/// IK along `path` sampled every `opts.dt`, from `seed` (feature `alloc`).
///
/// Each sample is solved by [`ik::LevenbergMarquardt`] (joint limits inside
/// the iteration). Sample 0 starts from `seed` (random restarts allowed);
/// every later sample from the prediction `q_{k−1} + q̇_{k−1} dt + ½ q̈_{k−1} dt²`
/// with no restarts — a warm start one Taylor step ahead, so one
/// Gauss-Newton step usually suffices and the solution stays on the branch
/// the path started on. Velocities and accelerations are [`path_rates`]
/// under `opts.task` (not finite differences of `q`): for the full pose
/// without a null space the minimum-norm `q̇ = J⁺ ẋ` and its exact derivative
/// ([`min_norm_rates`]); on a tip path with more joints than the task has
/// constraints and `opts.null_space_gain > 0`, `q̇ = J⁺ẋ + (I − J⁺J) q̇₀` with
/// the joint-limit avoidance of [`NullSpace`], after the first sample has
/// been moved along its self-motion to the nearest minimum of the joint-limit
/// cost. For a 6-DoF arm away from singularities these are the derivatives
/// of the unique IK path; for a redundant arm the predictor makes the path
/// follow the velocity field (the IK corrections are row-space steps and add
/// no null-space motion), so they are its derivatives too, to O(dt²).
///
/// # Errors
/// [`PathError`]: fewer joints on the tip path than the task has
/// constraints, IK refusing or not converging, a jump between samples, a
/// singular Jacobian.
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
    if !(opts.dt.is_finite() && opts.dt > 0.0) {
        return Err(PathError::InvalidOption {
            name: "dt",
            value: opts.dt,
        });
    }
    if !(opts.null_space_gain.is_finite() && opts.null_space_gain >= 0.0) {
        return Err(PathError::InvalidOption {
            name: "null_space_gain",
            value: opts.null_space_gain,
        });
    }
    opts.task
        .validate()
        .map_err(|source| PathError::Ik { t: 0.0, source })?;
    let constraints = opts.task.constraints();
    let on_path = ik::path_joints(&robot.jacobian(seed));
    let joints = on_path.iter().filter(|&&p| p).count();
    if joints < constraints {
        return Err(PathError::TooFewJoints {
            joints,
            constraints,
        });
    }
    let redundant = joints > constraints && opts.null_space_gain > 0.0;
    let (lower, upper) = (robot.q_min(), robot.q_max());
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
    // The path's own null-space motion resolves the redundancy; the IK
    // corrections stay row-space steps.
    let first = ik::LevenbergMarquardt {
        tolerances: opts.tolerances,
        max_iterations: opts.max_iterations,
        max_restarts: opts.first_sample_restarts,
        task: opts.task,
        null_space_gain: 0.0,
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
        let mut q = sol.q;
        let null = redundant.then(|| NullSpace {
            gain: opts.null_space_gain,
            lower,
            upper,
            progress: path.progress(t),
        });
        if let (0, Some(n)) = (k, &null) {
            q = best_start(robot, &warm, &target, q, n, &on_path)
                .map_err(|source| PathError::Ik { t, source })?;
        }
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
        let (pose, jac) = robot.fk_jacobian(&q);
        let (qd, qdd) = path_rates(&opts.task, &q, &pose, &jac, &target, null.as_ref())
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
