//! The default IK solver: Levenberg-Marquardt with Sugihara's adaptive damping,
//! joint limits inside the iteration and seeded random restarts.

use nalgebra::Vector6;

use super::pseudo_inverse::damped_solve;
use super::rng::SplitMix64;
use super::{
    IkError, IkSolution, IkSolver, JointLimits, Task, Tolerances, check_tolerances, limited_step,
    path_joints, prepare, rotational_joints,
};
use crate::robot::{Jacobian, JointVector, Kinematics, Real};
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

/// The fixed data of one solve, for [`LevenbergMarquardt::step`]: the
/// validated target (its rotation projected onto the nearest rotation), the
/// joint limits, and the structure read off the Jacobian at the seed (which
/// joints are rotational, which are on the tip path, whether the tip path is
/// redundant for the task). Built by [`LevenbergMarquardt::problem`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmProblem<const N: usize, T = f64> {
    target: RigidTransform<T>,
    seed: JointVector<N, T>,
    seed_clamped: bool,
    lower: JointVector<N, T>,
    upper: JointVector<N, T>,
    /// Mid-range of the joints the null-space term pulls (bounded, on the
    /// tip path); zero for the others.
    mid: JointVector<N, T>,
    pulled: [bool; N],
    rotational: [bool; N],
    on_path: [bool; N],
    redundant: bool,
}

impl<const N: usize, T: Real> LmProblem<N, T> {
    /// The seed moved into the joint limits (see the [module docs](super)).
    pub fn seed(&self) -> &JointVector<N, T> {
        &self.seed
    }

    /// Whether the seed lay outside the limits and was moved.
    pub fn seed_clamped(&self) -> bool {
        self.seed_clamped
    }

    /// The target the steps aim at (the given one, its rotation orthonormalised).
    pub fn target(&self) -> &RigidTransform<T> {
        &self.target
    }

    /// Joints on the base → tip path.
    pub fn path_joints(&self) -> usize {
        self.on_path.iter().filter(|&&p| p).count()
    }
}

/// A Levenberg-Marquardt iterate: the configuration with its task error and
/// Jacobian, and the trust factor `μ` the next step starts from.
/// [`LevenbergMarquardt::step`] advances it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmIterate<const N: usize, T = f64> {
    q: JointVector<N, T>,
    /// The task Jacobian at `q`.
    j: Jacobian<N, T>,
    /// The task error at `q`.
    e: Vector6<T>,
    /// `E = ½ ‖e‖²`.
    cost: T,
    /// The constrained position and orientation errors (m, rad).
    errors: (T, T),
    mu: T,
}

impl<const N: usize, T: Real> LmIterate<N, T> {
    /// The configuration.
    pub fn q(&self) -> &JointVector<N, T> {
        &self.q
    }

    /// The cost `E = ½ ‖e‖²` at [`q`](Self::q).
    pub fn cost(&self) -> T {
        self.cost
    }

    /// The constrained position error at [`q`](Self::q), m.
    pub fn position_error(&self) -> T {
        self.errors.0
    }

    /// The constrained orientation error at [`q`](Self::q), rad.
    pub fn orientation_error(&self) -> T {
        self.errors.1
    }

    /// The trust factor `μ ≥ 1` of `λ = μ (w E + λ̄)`.
    pub fn mu(&self) -> T {
        self.mu
    }
}

/// What one [`LevenbergMarquardt::step`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LmStep {
    /// The trial point lowered `E` and is the new iterate; `μ` shrank.
    Accepted,
    /// The trial point did not lower `E`; the iterate stays, `μ` grew.
    Rejected,
    /// The damped system was not positive definite: no trial point was
    /// evaluated, `μ` grew.
    Singular,
    /// Both tolerances were already met: nothing was done.
    Converged,
}

impl LevenbergMarquardt {
    /// Validates the input and evaluates the seed: the problem and its
    /// first iterate, for [`step`](Self::step). In the robot's scalar `T`
    /// (`f64`, or `f32` on a robot implementing `Kinematics<N, f32>`); the
    /// solver's `f64` parameters are rounded to `T` where used.
    ///
    /// # Errors
    /// As [`IkSolver::solve`].
    pub fn problem<const N: usize, T: Real, R: Kinematics<N, T> + ?Sized>(
        &self,
        robot: &R,
        target: &RigidTransform<T>,
        seed: &JointVector<N, T>,
    ) -> Result<(LmProblem<N, T>, LmIterate<N, T>), IkError> {
        self.validate()?;
        let input = prepare(robot, target, seed)?;
        let (pose, j0) = robot.fk_jacobian(&input.seed);
        let (rotational, on_path) = (rotational_joints(&j0), path_joints(&j0));
        let (lower, upper) = (input.lower, input.upper);
        let pulled: [bool; N] =
            core::array::from_fn(|i| on_path[i] && lower[i].is_finite() && upper[i].is_finite());
        let half = T::of_f64(0.5);
        let mid = JointVector::<N, T>::from_fn(|i, _| {
            if pulled[i] {
                half * (lower[i] + upper[i])
            } else {
                T::zero()
            }
        });
        let problem = LmProblem {
            target: input.target,
            seed: input.seed,
            seed_clamped: input.seed_clamped,
            lower,
            upper,
            mid,
            pulled,
            rotational,
            on_path,
            redundant: self.null_space_gain > 0.0
                && on_path.iter().filter(|&&p| p).count() > self.task.constraints(),
        };
        let first = self.evaluated(&problem, input.seed, &pose, &j0, 0)?;
        Ok((problem, first))
    }

    /// The iterate at `q` with `μ = 1`: the start of an attempt from `q`
    /// (a restart, or the next control period's warm start).
    ///
    /// # Errors
    /// [`IkError::NonFiniteKinematics`] if FK or the Jacobian at `q` is not finite.
    pub fn iterate_at<const N: usize, T: Real, R: Kinematics<N, T> + ?Sized>(
        &self,
        robot: &R,
        problem: &LmProblem<N, T>,
        q: &JointVector<N, T>,
    ) -> Result<LmIterate<N, T>, IkError> {
        let (pose, j) = robot.fk_jacobian(q);
        self.evaluated(problem, *q, &pose, &j, 0)
    }

    /// The task error and Jacobian of `pose`, `j` at `q`.
    fn evaluated<const N: usize, T: Real>(
        &self,
        problem: &LmProblem<N, T>,
        q: JointVector<N, T>,
        pose: &RigidTransform<T>,
        j: &Jacobian<N, T>,
        iteration: usize,
    ) -> Result<LmIterate<N, T>, IkError> {
        let t = self.task.error(pose, &problem.target, j);
        let cost = T::of_f64(0.5) * t.e.norm_squared();
        if !(cost.is_finite() && j.iter().all(|x| x.is_finite())) {
            return Err(IkError::NonFiniteKinematics { iteration });
        }
        Ok(LmIterate {
            q,
            j: t.j,
            e: t.e,
            cost,
            errors: (t.position, t.orientation),
            mu: T::one(),
        })
    }

    /// Whether `it` meets both [`tolerances`](Self::tolerances).
    pub fn converged<const N: usize, T: Real>(&self, it: &LmIterate<N, T>) -> bool {
        it.errors.0.as_f64() <= self.tolerances.position
            && it.errors.1.as_f64() <= self.tolerances.orientation
    }

    /// One trial step of the iteration (see the type's docs): the damped
    /// step from `it` with the joint limits and the null-space pull, one FK
    /// and Jacobian at the trial point, and the trust update. It allocates
    /// nothing and runs in the robot's scalar `T`, so one step per control
    /// period fits a single-precision FPU. [`solve`](IkSolver::solve) is
    /// these steps with the stall test and the random restarts around them
    /// (in `f64` only: restarts draw `f64` configurations from [`SplitMix64`]).
    ///
    /// ```
    /// use symdyn_runtime::{GenericRobot, Kinematics, Model};
    /// use symdyn_runtime::ik::{LevenbergMarquardt, LmStep};
    /// # let urdf = r#"<robot name="two"><link name="base"/><link name="a"/><link name="b"/>
    /// #   <joint name="j1" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
    /// #   <joint name="j2" type="continuous"><parent link="a"/><child link="b"/>
    /// #     <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/></joint></robot>"#;
    /// # let robot = GenericRobot::<2>::new(Model::from_urdf_str(urdf, "<doc>").unwrap(), None).unwrap();
    /// let lm = LevenbergMarquardt { task: symdyn_runtime::ik::Task::Position, ..Default::default() };
    /// let target = robot.fk(&[0.5, 1.0].into());
    /// let (problem, mut it) = lm.problem(&robot, &target, &[0.3, 0.8].into()).unwrap();
    /// for _ in 0..20 {
    ///     if lm.step(&robot, &problem, &mut it).unwrap() == LmStep::Converged {
    ///         break;
    ///     }
    /// }
    /// assert!(lm.converged(&it) && it.position_error() < 1e-6);
    /// ```
    ///
    /// # Errors
    /// [`IkError::NonFiniteKinematics`] (with `iteration` 0) if FK or the
    /// Jacobian at the trial point is not finite.
    pub fn step<const N: usize, T: Real, R: Kinematics<N, T> + ?Sized>(
        &self,
        robot: &R,
        problem: &LmProblem<N, T>,
        it: &mut LmIterate<N, T>,
    ) -> Result<LmStep, IkError> {
        if self.converged(it) {
            return Ok(LmStep::Converged);
        }
        let c = T::of_f64;
        let (grow, cap) = (c(10.0), c(1e12));
        let lambda = it.mu * (c(self.error_damping) * it.cost + c(self.min_damping));
        // Near the target (‖e‖² < 1e-4) the pull is negligible and the last
        // Gauss-Newton steps skip its cost.
        let pull = if problem.redundant && it.cost > c(0.5e-4) {
            let g = c(self.null_space_gain) * it.e.norm();
            Some(JointVector::<N, T>::from_fn(|i, _| {
                if problem.pulled[i] {
                    g * (problem.mid[i] - it.q[i])
                } else {
                    T::zero()
                }
            }))
        } else {
            None
        };
        let stepped = match self.joint_limits {
            JointLimits::Clamp => limited_step(
                &it.j,
                &it.e,
                lambda,
                &it.q,
                &problem.lower,
                &problem.upper,
                &problem.rotational,
                pull.as_ref(),
            ),
            JointLimits::Ignore => match &pull {
                None => damped_solve(&it.j, &it.e, lambda).map(|dq| it.q + dq),
                Some(z) => damped_solve(&it.j, &(it.e - it.j * z), lambda).map(|dq| it.q + dq + z),
            },
        };
        let Some(q) = stepped else {
            it.mu = (it.mu * grow).min(cap);
            return Ok(LmStep::Singular);
        };
        let (pose, j) = robot.fk_jacobian(&q);
        let trial = self.evaluated(problem, q, &pose, &j, 0)?;
        if trial.cost < it.cost {
            let mu = (it.mu * c(0.1)).max(T::one());
            *it = LmIterate { mu, ..trial };
            Ok(LmStep::Accepted)
        } else {
            it.mu = (it.mu * grow).min(cap);
            Ok(LmStep::Rejected)
        }
    }
}

impl IkSolver for LevenbergMarquardt {
    fn solve<const N: usize, R: Kinematics<N> + ?Sized>(
        &self,
        robot: &R,
        target: &RigidTransform,
        seed: &JointVector<N>,
    ) -> Result<IkSolution<N>, IkError> {
        let (problem, first) = self.problem(robot, target, seed)?;
        let (lower, upper) = (problem.lower, problem.upper);
        let mut iterations = 0usize;
        // The error of a step carries the solve's iteration count.
        let at = |e: IkError, iterations: usize| match e {
            IkError::NonFiniteKinematics { .. } => IkError::NonFiniteKinematics {
                iteration: iterations,
            },
            other => other,
        };

        let mut rng = SplitMix64::new(self.seed);
        let mut best: Option<LmIterate<N>> = None;
        let mut restarts = 0;
        let mut start: Option<JointVector<N>> = None;
        loop {
            let mut cur = match start {
                None => first,
                Some(q) => self
                    .iterate_at(robot, &problem, &q)
                    .map_err(|e| at(e, iterations))?,
            };
            let mut since_progress = 0usize;
            let mut reference = cur.cost;
            let mut converged = self.converged(&cur);
            for _ in 0..self.max_iterations {
                if converged {
                    break;
                }
                iterations += 1;
                match self
                    .step(robot, &problem, &mut cur)
                    .map_err(|e| at(e, iterations))?
                {
                    // No trial point: the stall test does not count it.
                    LmStep::Singular => continue,
                    LmStep::Accepted => converged = self.converged(&cur),
                    LmStep::Rejected | LmStep::Converged => {}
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
                    seed_clamped: problem.seed_clamped,
                    path_joints: problem.path_joints(),
                });
            }
            restarts += 1;
            let on_path = problem.on_path;
            // Joints off the tip path do not move the tip: they keep the
            // seed's values rather than being drawn at random.
            start = Some(JointVector::from_fn(|i, _| {
                if !on_path[i] {
                    return problem.seed[i];
                }
                let (lo, hi) = (lower[i], upper[i]);
                match (lo.is_finite(), hi.is_finite()) {
                    (true, true) => rng.uniform(lo, hi),
                    (true, false) => rng.uniform(lo, lo + 2.0 * core::f64::consts::PI),
                    (false, true) => rng.uniform(hi - 2.0 * core::f64::consts::PI, hi),
                    (false, false) => rng.uniform(-core::f64::consts::PI, core::f64::consts::PI),
                }
            }));
        }
    }
}
