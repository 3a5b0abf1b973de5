//! Inverse kinematics, generic over any robot implementing [`Kinematics`].
//!
//! - [`planar_2r`]: the lecture's closed-form 2R planar solution (both branches).
//! - [`NewtonRaphson`]: the lecture's `q ← q + κ J⁺ e`, with the ZYZ-Euler error
//!   and analytic Jacobian (task 1) or the so(3) error and geometric Jacobian
//!   (task 2), Moore-Penrose or damped-least-squares `J⁺`.
//! - [`LevenbergMarquardt`]: the fast, robust default ([`solve`] uses it):
//!   adaptive damping, joint limits enforced inside the iteration, seeded
//!   random restarts, a task mask ([`Task`]: pose, position, position + tool
//!   axis, weights) and a null-space pull off the limits on redundant arms.
//!
//! Every solver takes a target pose (base → tip, [`RigidTransform`]) and a seed
//! configuration and returns an [`IkSolution`]; not converging is reported in
//! the solution (`converged == false`, with the best configuration found), not
//! as an error. Invalid input is an [`IkError`]. No solver allocates on the
//! heap.
//!
//! Input handling, shared by the numerical solvers:
//! - the target must be finite, and its rotation orthonormal with det +1 to
//!   within [`ROTATION_TOLERANCE`]; within that it is projected onto the
//!   nearest rotation before solving;
//! - the seed must be finite; a seed outside the joint limits is **clamped**
//!   into them (reported in [`IkSolution::seed_clamped`]) rather than refused,
//!   because a seed is only a starting guess and readings slightly past a limit
//!   are common;
//! - joint limits must satisfy `lower ≤ upper` (infinite bounds are fine).
//!
//! ```
//! use nalgebra::Vector3;
//! use symdyn_runtime::{GenericRobot, Kinematics, Model, ik};
//! let urdf = r#"<robot name="two">
//!   <link name="base"/><link name="a"/><link name="b"/>
//!   <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
//!     <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
//!   <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
//!     <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
//!     <limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>"#;
//! let robot = GenericRobot::<2>::new(Model::from_urdf_str(urdf, "<doc>").unwrap(), None).unwrap();
//! let target = robot.fk(&[0.3, -0.2].into());
//! let sol = ik::solve(&robot, &target, &[0.0, 0.0].into()).unwrap();
//! assert!(sol.converged && sol.position_error < 1e-6);
//! ```

mod closed_form;
mod levenberg_marquardt;
mod newton;
mod orientation;
mod pseudo_inverse;
mod rng;
mod task;

pub use closed_form::{PLANAR_2R_REACH_TOL, Planar2rSolutions, planar_2r};
pub use levenberg_marquardt::{LevenbergMarquardt, LmIterate, LmProblem, LmStep};
pub use newton::NewtonRaphson;
pub use orientation::{OrientationError, analytic_jacobian, so3_error, zyz_error};
pub use pseudo_inverse::PseudoInverse;
pub use rng::SplitMix64;
pub use task::Task;
pub(crate) use task::basis_across;

use crate::robot::{JointVector, Kinematics, Real};
use crate::so3;
use symdyn_model::RigidTransform;

/// How far a target rotation may be from orthonormal (`max |RᵀR − I|`) and its
/// determinant from 1 before it is refused.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// Convergence tolerances: `‖p_des − p‖ ≤ position` (m) and the geodesic
/// angle `‖log(Rᵀ R_des)‖ ≤ orientation` (rad), whichever error the solver
/// iterates on.
///
/// ```
/// use symdyn_runtime::ik::{LevenbergMarquardt, Tolerances};
/// let strict = LevenbergMarquardt {
///     tolerances: Tolerances { position: 1e-9, orientation: 1e-9 },
///     ..LevenbergMarquardt::default()
/// };
/// assert_eq!(Tolerances::default().position, 1e-6);
/// # let _ = strict;
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Position tolerance, metres.
    pub position: f64,
    /// Orientation tolerance, radians.
    pub orientation: f64,
}

impl Default for Tolerances {
    /// 1e-6 m and 1e-6 rad.
    fn default() -> Self {
        Self {
            position: 1e-6,
            orientation: 1e-6,
        }
    }
}

/// What a solver does with joint limits inside its iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum JointLimits {
    /// Keep every iterate inside `[q_min, q_max]` (the default): a rotational
    /// joint is first shifted by a multiple of 2π (the same pose) when that
    /// lands inside; otherwise it is held at the limit (see each solver).
    #[default]
    Clamp,
    /// Ignore the limits (the lecture's plain iteration). The seed is still
    /// clamped, and random restarts still sample inside the limits.
    Ignore,
}

/// The outcome of a numerical IK solve.
///
/// ```
/// use nalgebra::Vector3;
/// use symdyn_runtime::{GenericRobot, Model, RigidTransform, ik};
/// # let urdf = r#"<robot name="one"><link name="base"/><link name="a"/><link name="b"/>
/// #   <joint name="j" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
/// #   <joint name="f" type="fixed"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/></joint></robot>"#;
/// # let robot = GenericRobot::<1>::new(Model::from_urdf_str(urdf, "<doc>").unwrap(), None).unwrap();
/// // A 1-DoF arm cannot reach (0, 0, 1): reported, not an error.
/// let far = RigidTransform { translation: Vector3::new(0.0, 0.0, 1.0), ..RigidTransform::identity() };
/// let sol = ik::solve(&robot, &far, &[0.0].into()).unwrap();
/// assert!(!sol.converged && sol.restarts > 0);
/// assert!((sol.position_error - 2f64.sqrt()).abs() < 1e-6); // the best it could do
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution<const N: usize> {
    /// The joint vector: the solution if `converged`, else the best found
    /// (smallest error over all attempts).
    pub q: JointVector<N>,
    /// Both tolerances met.
    pub converged: bool,
    /// Updates of `q` computed, summed over all attempts (for Levenberg-Marquardt
    /// including rejected trial steps; each costs one FK + Jacobian).
    pub iterations: usize,
    /// `‖p_des − p(q)‖`, metres.
    pub position_error: f64,
    /// `‖log(R(q)ᵀ R_des)‖`, radians.
    pub orientation_error: f64,
    /// Random restarts used (0: solved from the seed).
    pub restarts: usize,
    /// ZYZ error only: iterations at which the ZYZ parametrisation was within
    /// the singularity threshold (`sin θ` small, at the current or the target
    /// orientation) and the step switched to the so(3) error; 0 otherwise.
    pub singular_iterations: usize,
    /// The seed lay outside the joint limits and was moved into them (2π shift
    /// or clamp, see the [module docs](self)).
    pub seed_clamped: bool,
    /// Joints on the base → tip path (those that move the tip). The others
    /// are left out of the step and keep their seed values. Fewer than 6
    /// cannot meet a general 6-D pose: see [`Task`].
    pub path_joints: usize,
}

impl<const N: usize> IkSolution<N> {
    /// True if the ZYZ solver met its singularity at any iteration.
    pub fn hit_singularity(&self) -> bool {
        self.singular_iterations > 0
    }
}

/// Invalid input to an IK solver.
///
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// use symdyn_runtime::ik::{self, IkError};
/// use symdyn_runtime::{GenericRobot, Model, RigidTransform};
/// # let urdf = r#"<robot name="one"><link name="base"/><link name="a"/>
/// #   <joint name="j" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint></robot>"#;
/// # let robot = GenericRobot::<1>::new(Model::from_urdf_str(urdf, "<doc>").unwrap(), None).unwrap();
/// let squashed = RigidTransform {
///     rotation: Matrix3::identity() * 0.5,
///     translation: Vector3::zeros(),
/// };
/// let err = ik::solve(&robot, &squashed, &[0.0].into()).unwrap_err();
/// assert!(matches!(err, IkError::NotARotation { .. }));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IkError {
    /// The target pose contains NaN or an infinity.
    #[error("the target pose is not finite")]
    NonFiniteTarget,
    /// The target rotation is not a rotation matrix.
    #[error(
        "the target rotation is not a rotation: max |RᵀR − I| = {deviation:e}, det = {determinant} \
         (tolerance {ROTATION_TOLERANCE:e})"
    )]
    NotARotation {
        /// `max |RᵀR − I|`.
        deviation: f64,
        /// `det R`.
        determinant: f64,
    },
    /// A seed joint value is NaN or infinite.
    #[error("seed value of joint {joint} is not finite ({value})")]
    NonFiniteSeed {
        /// Joint index.
        joint: usize,
        /// The value.
        value: f64,
    },
    /// The robot's joint limits are NaN or have `lower > upper`.
    #[error("joint {joint} has invalid limits [{lower}, {upper}]")]
    InvalidLimits {
        /// Joint index.
        joint: usize,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A solver parameter is out of range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// A closed-form target outside the workspace.
    #[error("target at distance {distance} is unreachable: reach is [{min_reach}, {max_reach}]")]
    Unreachable {
        /// Distance of the target from the base.
        distance: f64,
        /// Smallest reachable distance.
        min_reach: f64,
        /// Largest reachable distance.
        max_reach: f64,
    },
    /// The robot's FK or Jacobian returned NaN or an infinity during the solve.
    #[error("the robot's kinematics returned a non-finite value at iteration {iteration}")]
    NonFiniteKinematics {
        /// Iteration at which it happened.
        iteration: usize,
    },
}

/// A numerical IK solver.
///
/// Code generic over the solver as well as the robot:
///
/// ```
/// use symdyn_runtime::ik::{IkError, IkSolution, IkSolver, LevenbergMarquardt, NewtonRaphson};
/// use symdyn_runtime::{JointVector, Kinematics};
/// fn solve_from_zero<S: IkSolver, R: Kinematics<2>>(
///     s: &S, robot: &R, q_target: [f64; 2],
/// ) -> Result<IkSolution<2>, IkError> {
///     let target = robot.fk(&q_target.into());
///     s.solve(robot, &target, &JointVector::zeros())
/// }
/// # use symdyn_runtime::{GenericRobot, Model};
/// # let urdf = r#"<robot name="two"><link name="base"/><link name="a"/><link name="b"/>
/// #   <joint name="j1" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
/// #   <joint name="j2" type="continuous"><parent link="a"/><child link="b"/>
/// #     <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/></joint></robot>"#;
/// # let robot = GenericRobot::<2>::new(Model::from_urdf_str(urdf, "<doc>").unwrap(), None).unwrap();
/// assert!(solve_from_zero(&LevenbergMarquardt::default(), &robot, [0.5, 1.0]).unwrap().converged);
/// assert!(solve_from_zero(&NewtonRaphson::default(), &robot, [0.5, 1.0]).unwrap().converged);
/// ```
pub trait IkSolver {
    /// Solves for a configuration whose tip pose is `target`, starting at `seed`.
    ///
    /// # Errors
    /// See [`IkError`]; not converging is not an error.
    fn solve<const N: usize, R: Kinematics<N> + ?Sized>(
        &self,
        robot: &R,
        target: &RigidTransform,
        seed: &JointVector<N>,
    ) -> Result<IkSolution<N>, IkError>;
}

/// A solver chosen at run time (e.g. from a command-line flag); [`IkSolver`]
/// itself has a generic method and so cannot be a trait object.
///
/// ```
/// use symdyn_runtime::ik::{IkSolver, NewtonRaphson, OrientationError, Solver};
/// let solver: Solver = NewtonRaphson::plain(OrientationError::Zyz).into();
/// assert!(matches!(solver, Solver::NewtonRaphson(_)));
/// assert!(matches!(Solver::default(), Solver::LevenbergMarquardt(_)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Solver {
    /// [`LevenbergMarquardt`], the default.
    LevenbergMarquardt(LevenbergMarquardt),
    /// [`NewtonRaphson`], the lecture's method.
    NewtonRaphson(NewtonRaphson),
}

impl Default for Solver {
    fn default() -> Self {
        Solver::LevenbergMarquardt(LevenbergMarquardt::default())
    }
}

impl From<LevenbergMarquardt> for Solver {
    fn from(s: LevenbergMarquardt) -> Self {
        Solver::LevenbergMarquardt(s)
    }
}

impl From<NewtonRaphson> for Solver {
    fn from(s: NewtonRaphson) -> Self {
        Solver::NewtonRaphson(s)
    }
}

impl IkSolver for Solver {
    fn solve<const N: usize, R: Kinematics<N> + ?Sized>(
        &self,
        robot: &R,
        target: &RigidTransform,
        seed: &JointVector<N>,
    ) -> Result<IkSolution<N>, IkError> {
        match self {
            Solver::LevenbergMarquardt(s) => s.solve(robot, target, seed),
            Solver::NewtonRaphson(s) => s.solve(robot, target, seed),
        }
    }
}

/// Solves with the default solver, [`LevenbergMarquardt::default`].
///
/// # Errors
/// See [`IkError`]; not converging is not an error.
pub fn solve<const N: usize, R: Kinematics<N> + ?Sized>(
    robot: &R,
    target: &RigidTransform,
    seed: &JointVector<N>,
) -> Result<IkSolution<N>, IkError> {
    LevenbergMarquardt::default().solve(robot, target, seed)
}

/// Validated solver input.
pub(crate) struct Prepared<const N: usize, T = f64> {
    pub target: RigidTransform<T>,
    pub seed: JointVector<N, T>,
    pub seed_clamped: bool,
    pub lower: JointVector<N, T>,
    pub upper: JointVector<N, T>,
}

/// Checks target, seed and limits (see the module docs), in the robot's
/// scalar `T` (errors report values widened to `f64`).
pub(crate) fn prepare<const N: usize, T: Real, R: Kinematics<N, T> + ?Sized>(
    robot: &R,
    target: &RigidTransform<T>,
    seed: &JointVector<N, T>,
) -> Result<Prepared<N, T>, IkError> {
    if !(target.rotation.iter().all(|x| x.is_finite())
        && target.translation.iter().all(|x| x.is_finite()))
    {
        return Err(IkError::NonFiniteTarget);
    }
    let (deviation, determinant) = so3::generic::orthonormality_error(&target.rotation);
    let (deviation, determinant) = (deviation.as_f64(), determinant.as_f64());
    if deviation > ROTATION_TOLERANCE || (determinant - 1.0).abs() > ROTATION_TOLERANCE {
        return Err(IkError::NotARotation {
            deviation,
            determinant,
        });
    }
    let rotation = so3::generic::orthonormalize(&target.rotation).ok_or(IkError::NotARotation {
        deviation,
        determinant,
    })?;
    let (lower, upper) = (robot.q_min(), robot.q_max());
    for j in 0..N {
        let (lo, hi) = (lower[j], upper[j]);
        // NaN in either, or lo > hi.
        if lo
            .partial_cmp(&hi)
            .is_none_or(|o| o == core::cmp::Ordering::Greater)
        {
            return Err(IkError::InvalidLimits {
                joint: j,
                lower: lo.as_f64(),
                upper: hi.as_f64(),
            });
        }
        if !seed[j].is_finite() {
            return Err(IkError::NonFiniteSeed {
                joint: j,
                value: seed[j].as_f64(),
            });
        }
    }
    let outside = (0..N).any(|j| seed[j] < lower[j] || seed[j] > upper[j]);
    let moved = if outside {
        // Rarely needed, so the one extra Jacobian is paid only here.
        enforce_limits(
            seed,
            &lower,
            &upper,
            &rotational_joints(&robot.jacobian(seed)),
        )
    } else {
        *seed
    };
    Ok(Prepared {
        target: RigidTransform {
            rotation,
            translation: target.translation,
        },
        seed: moved,
        seed_clamped: outside,
        lower,
        upper,
    })
}

pub(crate) fn check_tolerances(t: &Tolerances) -> Result<(), IkError> {
    for (name, value) in [
        ("tolerances.position", t.position),
        ("tolerances.orientation", t.orientation),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(IkError::InvalidParameter {
                name,
                value,
                reason: "a tolerance must be finite and non-negative",
            });
        }
    }
    Ok(())
}

/// Which joints are on the base → tip path, read off the geometric Jacobian:
/// such a joint's column is a unit axis (angular part, revolute) or a unit
/// translation (prismatic) in every configuration; a joint off the path has
/// a zero column in every configuration.
pub(crate) fn path_joints<const N: usize, T: Real>(j: &crate::robot::Jacobian<N, T>) -> [bool; N] {
    core::array::from_fn(|i| j.column(i).norm_squared() > T::of_f64(0.25))
}

/// Which joints are rotational, read off the geometric Jacobian: a revolute
/// joint's angular column is its unit axis, a prismatic joint's is zero.
pub(crate) fn rotational_joints<const N: usize, T: Real>(
    j: &crate::robot::Jacobian<N, T>,
) -> [bool; N] {
    core::array::from_fn(|i| j.fixed_view::<3, 1>(3, i).norm_squared() > T::of_f64(0.25))
}

/// `q` moved into the limits: a rotational joint outside them is first shifted
/// by a multiple of 2π (the same pose) if that lands inside; what is still
/// outside is clamped.
pub(crate) fn enforce_limits<const N: usize, T: Real>(
    q: &JointVector<N, T>,
    lower: &JointVector<N, T>,
    upper: &JointVector<N, T>,
    rotational: &[bool; N],
) -> JointVector<N, T> {
    let tau = T::of_f64(2.0 * core::f64::consts::PI);
    JointVector::from_fn(|i, _| {
        let (x, lo, hi) = (q[i], lower[i], upper[i]);
        if x >= lo && x <= hi {
            return x;
        }
        if rotational[i] {
            let y = if x < lo {
                x + tau * ((lo - x) / tau).ceil()
            } else {
                x - tau * ((x - hi) / tau).ceil()
            };
            if y >= lo && y <= hi {
                return y;
            }
        }
        x.clamp(lo, hi)
    })
}

/// One damped step `Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e` that respects the joint limits
/// by an active set: a joint the step would push past a limit (after trying a
/// 2π shift) is fixed at that limit, its motion is taken out of the error,
/// its column out of `J`, and the step is recomputed for the others.
/// With `pull = Some(z)` the step is `J⁺(e − J z) + z`, i.e. `J⁺e` plus the
/// null-space projection `(I − J⁺J) z` (for the free joints; a fixed joint's
/// share of `z` is dropped).
/// Returns the new configuration, or `None` if the 6×6 system is not positive
/// definite.
#[allow(clippy::too_many_arguments)]
pub(crate) fn limited_step<const N: usize, T: Real>(
    j: &crate::robot::Jacobian<N, T>,
    e: &nalgebra::Vector6<T>,
    lambda: T,
    q: &JointVector<N, T>,
    lower: &JointVector<N, T>,
    upper: &JointVector<N, T>,
    rotational: &[bool; N],
    pull: Option<&JointVector<N, T>>,
) -> Option<JointVector<N, T>> {
    let mut jm = *j;
    let mut r = *e;
    let mut fixed = [false; N];
    let mut out = *q;
    for _ in 0..=N {
        let dq = match pull {
            None => pseudo_inverse::damped_solve(&jm, &r, lambda)?,
            Some(z) => {
                let z =
                    JointVector::<N, T>::from_fn(|i, _| if fixed[i] { T::zero() } else { z[i] });
                pseudo_inverse::damped_solve(&jm, &(r - jm * z), lambda)? + z
            }
        };
        let trial = enforce_limits(&(q + dq), lower, upper, rotational);
        let mut changed = false;
        for i in 0..N {
            if fixed[i] {
                continue;
            }
            let unclamped = q[i] + dq[i];
            // enforce_limits clamps only when no 2π shift fits.
            let shifted = (trial[i] - unclamped).abs() > T::one();
            if trial[i] != unclamped && !shifted {
                fixed[i] = true;
                changed = true;
                let moved = trial[i] - q[i];
                r -= j.column(i) * moved;
                jm.column_mut(i).fill(T::zero());
                out[i] = trial[i];
            }
        }
        if !changed {
            for i in 0..N {
                if !fixed[i] {
                    out[i] = trial[i];
                }
            }
            return Some(out);
        }
    }
    Some(enforce_limits(&out, lower, upper, rotational))
}
