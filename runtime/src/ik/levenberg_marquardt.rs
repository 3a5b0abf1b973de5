//! The default IK solver: Levenberg-Marquardt with Sugihara's adaptive damping,
//! joint limits inside the iteration and seeded random restarts.

use nalgebra::Vector6;

use super::pseudo_inverse::damped_solve;
use super::rng::SplitMix64;
use super::{
    IkError, IkSolution, IkSolver, JointLimits, Task, Tolerances, check_tolerances, limited_step,
    path_joints, prepare, rotational_joints,
};
use crate::robot::{Jacobian, JointVector, Kinematics};
use symdyn_model::RigidTransform;

/// Levenberg-Marquardt IK (Sugihara 2011, "Solvability-unconcerned inverse
/// kinematics by the Levenberg-Marquardt method"), the crate's default.
///
/// With `e = [p_des − p; R log(Rᵀ R_des)]` (base axes, the so(3) error) and
/// `E = ½ ‖e‖²`, each step is
///
/// ```text
/// Δq = Jᵀ (J Jᵀ + λ I₆)⁻¹ e  =  (JᵀJ + λ Iₙ)⁻¹ Jᵀ e,     λ = μ · (w E + λ̄),
/// ```
///
/// solved by a 6×6 Cholesky factorisation whatever `N` is (redundant arms
/// included). The damping follows the error (Sugihara's `w E + λ̄`): large far
/// from the target (gradient-like, robust), vanishing near it (Gauss-Newton,
/// fast). A trial point is accepted only if it lowers `E`; the factor `μ ≥ 1`
/// grows tenfold on rejection and shrinks tenfold on acceptance (classic LM
/// trust control).
///
/// Joint limits ([`JointLimits::Clamp`]) are enforced inside the step, not
/// after it: a rotational joint that would leave its range is first shifted by
/// a multiple of 2π if that lands inside (the same pose; rotational joints are
/// recognised by their unit angular Jacobian column); a joint that still would
/// leave it is fixed at the limit, its motion is taken out of the error and
/// its column out of `J`, and the step is re-solved for the other joints (an
/// active set). Plain clamping instead halves the first-attempt success on a
/// Panda-like arm.
///
/// [`Task`] selects what of the target is met (`e` and `J` are then the
/// task's rows, see [`Task`]); joints off the base → tip path (zero Jacobian
/// column) are not moved and keep their seed values in the restarts. On a
/// redundant tip path (more joints than the task's constraints) each step also
/// carries the null-space pull of [`null_space_gain`](Self::null_space_gain).
///
/// An attempt ends when both tolerances are met, after `max_iterations` trial
/// steps, or when it stalls (`E` not 1 % below its last reference value for 3
/// consecutive trial steps: a local minimum or a limit in the way). Then the
/// solver restarts from a configuration drawn uniformly within the joint
/// limits (`[−π, π]` for unbounded joints) by a [`SplitMix64`] seeded with
/// `seed`, up to `max_restarts` times. Results are deterministic for a given
/// seed.
///
/// ```
/// use symdyn_runtime::{GenericRobot, Kinematics, Model};
/// use symdyn_runtime::ik::{IkSolver, LevenbergMarquardt};
/// let urdf = r#"<robot name="two">
///   <link name="base"/><link name="a"/><link name="b"/>
///   <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
///     <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
///   <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
///     <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
///     <limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>"#;
/// let robot = GenericRobot::<2>::new(Model::from_urdf_str(urdf, "<doc>").unwrap(), None).unwrap();
/// let target = robot.fk(&[2.0, -1.0].into());
/// let sol = LevenbergMarquardt::default().solve(&robot, &target, &[0.0, 0.0].into()).unwrap();
/// assert!(sol.converged && sol.orientation_error < 1e-6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevenbergMarquardt {
    /// Convergence tolerances.
    pub tolerances: Tolerances,
    /// Trial steps per attempt.
    pub max_iterations: usize,
    /// Random restarts after the attempt from the seed.
    pub max_restarts: usize,
    /// `w` in `λ = μ (w E + λ̄)`.
    pub error_damping: f64,
    /// `λ̄` in `λ = μ (w E + λ̄)`, the damping floor.
    pub min_damping: f64,
    /// Seed of the restart generator.
    pub seed: u64,
    /// Joint-limit handling inside the iteration.
    pub joint_limits: JointLimits,
    /// What of the target to meet (default: the full pose).
    pub task: Task,
    /// Redundant arms only (more joints on the tip path than the task has
    /// constraints): each step adds `β ‖e‖ (I − J⁺J) d`, the null-space
    /// projection of `d_i = (mid_i − q_i)` (the pull to the middle of each
    /// bounded joint's range; 0 for unbounded ones), with `β` this value.
    /// It keeps iterates away from the limits, where attempts stall; it fades
    /// with the error `‖e‖` and is left out once `‖e‖ < 0.01`, so the last
    /// steps stay Gauss-Newton. 0 turns it off.
    pub null_space_gain: f64,
}

impl Default for LevenbergMarquardt {
    /// 1e-6 m / 1e-6 rad, 50 trial steps per attempt, 100 restarts,
    /// `w = 0.1`, `λ̄ = 1e-10`, seed 0, clamped limits, the full pose,
    /// null-space gain `β = 0.3`.
    ///
    /// `w` and `λ̄` were tuned on random reachable targets of a UR5e- and a
    /// Panda-like arm (see `tests/ik.rs`); a floor `λ̄` much above `1e-10`
    /// stalls the last Gauss-Newton steps at targets near a singularity
    /// (`σ_min² ≈ 1e-8`), and `w = 1` takes about 25 % (UR5e) and 60 %
    /// (Panda) more iterations from random seeds. `β = 0.3` was chosen on the
    /// Panda's 10 000 benchmark problems (`cargo bench -p symdyn-benches
    /// --bench ik -- sweep panda 0,0.2,0.3,0.4,0.5,0.7`): it raised the
    /// first-attempt success from 60 % to 68 % and cut the mean restarts from
    /// 0.90 to 0.56; 0.7 and more pull too hard and fail more often.
    fn default() -> Self {
        Self {
            tolerances: Tolerances::default(),
            max_iterations: 50,
            max_restarts: 100,
            error_damping: 0.1,
            min_damping: 1e-10,
            seed: 0,
            joint_limits: JointLimits::Clamp,
            task: Task::Pose,
            null_space_gain: 0.3,
        }
    }
}

impl LevenbergMarquardt {
    fn validate(&self) -> Result<(), IkError> {
        check_tolerances(&self.tolerances)?;
        self.task.validate()?;
        for (name, value) in [
            ("error_damping", self.error_damping),
            ("min_damping", self.min_damping),
            ("null_space_gain", self.null_space_gain),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(IkError::InvalidParameter {
                    name,
                    value,
                    reason: "a damping weight or gain must be finite and non-negative",
                });
            }
        }
        if self.error_damping == 0.0 && self.min_damping == 0.0 {
            return Err(IkError::InvalidParameter {
                name: "min_damping",
                value: 0.0,
                reason: "error_damping and min_damping cannot both be zero",
            });
        }
        Ok(())
    }
}

/// An attempt stalls when `E` has not fallen below `STALL_DECREASE` times its
/// last reference value for `STALL_STEPS` consecutive trial steps.
const STALL_STEPS: usize = 3;
const STALL_DECREASE: f64 = 0.99;

/// Task Jacobian and error at one configuration.
struct Eval<const N: usize> {
    q: JointVector<N>,
    j: Jacobian<N>,
    e: Vector6<f64>,
    cost: f64,
    /// The constrained position and orientation errors (m, rad).
    errors: (f64, f64),
}

impl IkSolver for LevenbergMarquardt {
    fn solve<const N: usize, R: Kinematics<N> + ?Sized>(
        &self,
        robot: &R,
        target: &RigidTransform,
        seed: &JointVector<N>,
    ) -> Result<IkSolution<N>, IkError> {
        self.validate()?;
        let input = prepare(robot, target, seed)?;
        let target = input.target;
        let (lower, upper) = (input.lower, input.upper);
        let tol = self.tolerances;
        let task = self.task;
        let mut iterations = 0usize;

        let evaluate =
            |q: JointVector<N>, iterations: usize| -> Result<(Eval<N>, Jacobian<N>), IkError> {
                let (pose, j) = robot.fk_jacobian(&q);
                let t = task.error(&pose, &target, &j);
                let cost = 0.5 * t.e.norm_squared();
                if !(cost.is_finite() && j.iter().all(|x| x.is_finite())) {
                    return Err(IkError::NonFiniteKinematics {
                        iteration: iterations,
                    });
                }
                let eval = Eval {
                    q,
                    j: t.j,
                    e: t.e,
                    cost,
                    errors: (t.position, t.orientation),
                };
                Ok((eval, j))
            };
        let done = |ev: &Eval<N>| ev.errors.0 <= tol.position && ev.errors.1 <= tol.orientation;

        let mut rng = SplitMix64::new(self.seed);
        let mut best: Option<Eval<N>> = None;
        let mut restarts = 0;
        let mut start = input.seed;
        // Fixed by the robot's structure, read off the first Jacobian.
        let mut structure: Option<([bool; N], [bool; N])> = None;
        // The pull to mid-range (zero for unbounded joints and joints off the
        // tip path), for the null-space term.
        let mid = JointVector::<N>::from_fn(|i, _| {
            if lower[i].is_finite() && upper[i].is_finite() {
                0.5 * (lower[i] + upper[i])
            } else {
                f64::NAN
            }
        });
        loop {
            let (mut cur, j0) = evaluate(start, iterations)?;
            let (rotational, on_path) =
                *structure.get_or_insert_with(|| (rotational_joints(&j0), path_joints(&j0)));
            let redundant = self.null_space_gain > 0.0
                && on_path.iter().filter(|&&p| p).count() > task.constraints();
            let mut mu = 1.0f64;
            let mut since_progress = 0usize;
            let mut reference = cur.cost;
            let mut converged = done(&cur);
            for _ in 0..self.max_iterations {
                if converged {
                    break;
                }
                let lambda = mu * (self.error_damping * cur.cost + self.min_damping);
                iterations += 1;
                // Near the target (‖e‖² < 1e-4) the pull is negligible and
                // the last Gauss-Newton steps skip its cost.
                let pull = if redundant && cur.cost > 0.5e-4 {
                    let g = self.null_space_gain * cur.e.norm();
                    Some(JointVector::<N>::from_fn(|i, _| {
                        if on_path[i] && mid[i].is_finite() {
                            g * (mid[i] - cur.q[i])
                        } else {
                            0.0
                        }
                    }))
                } else {
                    None
                };
                let stepped = match self.joint_limits {
                    JointLimits::Clamp => limited_step(
                        &cur.j,
                        &cur.e,
                        lambda,
                        &cur.q,
                        &lower,
                        &upper,
                        &rotational,
                        pull.as_ref(),
                    ),
                    JointLimits::Ignore => match &pull {
                        None => damped_solve(&cur.j, &cur.e, lambda).map(|dq| cur.q + dq),
                        Some(z) => damped_solve(&cur.j, &(cur.e - cur.j * z), lambda)
                            .map(|dq| cur.q + dq + z),
                    },
                };
                let Some(q) = stepped else {
                    mu = (mu * 10.0).min(1e12);
                    continue;
                };
                let (trial, _) = evaluate(q, iterations)?;
                if trial.cost < cur.cost {
                    cur = trial;
                    mu = (mu * 0.1).max(1.0);
                    converged = done(&cur);
                } else {
                    mu = (mu * 10.0).min(1e12);
                }
                if cur.cost < STALL_DECREASE * reference {
                    reference = cur.cost;
                    since_progress = 0;
                } else {
                    since_progress += 1;
                    if since_progress >= STALL_STEPS {
                        break;
                    }
                }
            }
            if converged || best.as_ref().is_none_or(|b| cur.cost < b.cost) {
                best = Some(cur);
            }
            if converged || restarts >= self.max_restarts {
                let b = best.expect("at least one attempt ran");
                let (position_error, orientation_error) = b.errors;
                return Ok(IkSolution {
                    q: b.q,
                    converged,
                    iterations,
                    position_error,
                    orientation_error,
                    restarts,
                    singular_iterations: 0,
                    seed_clamped: input.seed_clamped,
                    path_joints: on_path.iter().filter(|&&p| p).count(),
                });
            }
            restarts += 1;
            let on_path = structure.map(|s| s.1).unwrap_or([true; N]);
            // Joints off the tip path do not move the tip: they keep the
            // seed's values rather than being drawn at random.
            start = JointVector::from_fn(|i, _| {
                if !on_path[i] {
                    return input.seed[i];
                }
                let (lo, hi) = (lower[i], upper[i]);
                match (lo.is_finite(), hi.is_finite()) {
                    (true, true) => rng.uniform(lo, hi),
                    (true, false) => rng.uniform(lo, lo + 2.0 * core::f64::consts::PI),
                    (false, true) => rng.uniform(hi - 2.0 * core::f64::consts::PI, hi),
                    (false, false) => rng.uniform(-core::f64::consts::PI, core::f64::consts::PI),
                }
            });
        }
    }
}
