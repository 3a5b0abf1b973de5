//! The lecture's Newton-Raphson IK, `q ← q + κ J⁺(q) e(q)`.

use nalgebra::Vector3;

use super::orientation::{OrientationError, analytic_jacobian, so3_error, zyz_error};
use super::pseudo_inverse::PseudoInverse;
use super::{
    IkError, IkSolution, IkSolver, JointLimits, Tolerances, check_tolerances, enforce_limits,
    path_joints, prepare, rotational_joints,
};
#[cfg(not(feature = "std"))]
use crate::math::Float;
use crate::robot::{JointVector, Kinematics};
use crate::so3;
use symdyn_model::RigidTransform;

/// Newton-Raphson IK (lecture tasks 1 and 2): `q ← q + κ J⁺ e`.
///
/// - [`OrientationError::Zyz`]: `e = [p_des − p; Δ(φ, θ, ψ)]` with the analytic
///   Jacobian `J_r = [J_v; T(φ, θ)⁻¹ J_ω]`. Where `sin θ <` [`zyz_singularity`]
///   at the current orientation, or at the target's (whose ZYZ angles are then
///   not unique), `T⁻¹` blows up; such an iteration **switches** to the so(3)
///   error with the geometric Jacobian and is counted in
///   [`IkSolution::singular_iterations`].
/// - [`OrientationError::So3`]: `e = [p_des − p; R log(Rᵀ R_des)]` with the
///   geometric Jacobian.
///
/// Convergence is judged on the true pose error for both (position distance and
/// geodesic angle against [`Tolerances`]), so the two are comparable.
///
/// [`zyz_singularity`]: NewtonRaphson::zyz_singularity
///
/// ```
/// use nalgebra::Vector3;
/// use symdyn_runtime::{GenericRobot, Kinematics, Model};
/// use symdyn_runtime::ik::{IkSolver, NewtonRaphson, OrientationError};
/// let urdf = r#"<robot name="two">
///   <link name="base"/><link name="a"/><link name="b"/>
///   <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
///     <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
///   <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
///     <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
///     <limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>"#;
/// let robot = GenericRobot::<2>::new(Model::from_urdf_str(urdf, "<doc>").unwrap(), None).unwrap();
/// let target = robot.fk(&[0.3, 0.4].into());
/// let nr = NewtonRaphson::plain(OrientationError::So3);
/// let sol = nr.solve(&robot, &target, &[0.0, 0.1].into()).unwrap();
/// assert!(sol.converged);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonRaphson {
    /// Orientation error and matching Jacobian.
    pub orientation: OrientationError,
    /// How `J⁺` is formed.
    pub pseudo_inverse: PseudoInverse,
    /// Step size `κ ∈ (0, 2]`.
    pub kappa: f64,
    /// Convergence tolerances.
    pub tolerances: Tolerances,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Joint-limit handling inside the iteration: with [`JointLimits::Clamp`]
    /// an iterate outside the limits is moved back by a 2π shift of a
    /// rotational joint if that fits (the same pose), else clamped.
    pub joint_limits: JointLimits,
    /// ZYZ only: `sin θ` below which the step switches to the so(3) error.
    pub zyz_singularity: f64,
}

impl Default for NewtonRaphson {
    /// so(3) error, Moore-Penrose (`rcond = 1e-10`), `κ = 1`, 1e-6 m / 1e-6 rad,
    /// 500 iterations, clamped limits, ZYZ singularity threshold `sin θ < 1e-2`.
    fn default() -> Self {
        Self {
            orientation: OrientationError::So3,
            pseudo_inverse: PseudoInverse::default(),
            kappa: 1.0,
            tolerances: Tolerances::default(),
            max_iterations: 500,
            joint_limits: JointLimits::Clamp,
            zyz_singularity: 1e-2,
        }
    }
}

impl NewtonRaphson {
    /// The plain iteration, as in the lecture: the given orientation error,
    /// Moore-Penrose `J⁺`, a small fixed step `κ = 0.1`, joint limits ignored
    /// ([`JointLimits::Ignore`]), 1e-6 m / 1e-6 rad, 2000 iterations.
    pub fn plain(orientation: OrientationError) -> Self {
        Self {
            orientation,
            kappa: 0.1,
            max_iterations: 2000,
            joint_limits: JointLimits::Ignore,
            ..Self::default()
        }
    }

    fn validate(&self) -> Result<(), IkError> {
        check_tolerances(&self.tolerances)?;
        if !(self.kappa.is_finite() && self.kappa > 0.0 && self.kappa <= 2.0) {
            return Err(IkError::InvalidParameter {
                name: "kappa",
                value: self.kappa,
                reason: "the step size must lie in (0, 2]",
            });
        }
        if !(self.zyz_singularity.is_finite() && (0.0..1.0).contains(&self.zyz_singularity)) {
            return Err(IkError::InvalidParameter {
                name: "zyz_singularity",
                value: self.zyz_singularity,
                reason: "the singularity threshold on sin θ must lie in [0, 1)",
            });
        }
        match self.pseudo_inverse {
            PseudoInverse::MoorePenrose { rcond } if !(rcond.is_finite() && rcond >= 0.0) => {
                Err(IkError::InvalidParameter {
                    name: "rcond",
                    value: rcond,
                    reason: "the singular-value cut-off must be finite and non-negative",
                })
            }
            PseudoInverse::DampedLeastSquares { lambda }
                if !(lambda.is_finite() && lambda > 0.0) =>
            {
                Err(IkError::InvalidParameter {
                    name: "lambda",
                    value: lambda,
                    reason: "the damping must be finite and positive",
                })
            }
            _ => Ok(()),
        }
    }
}

impl IkSolver for NewtonRaphson {
    fn solve<const N: usize, R: Kinematics<N> + ?Sized>(
        &self,
        robot: &R,
        target: &RigidTransform,
        seed: &JointVector<N>,
    ) -> Result<IkSolution<N>, IkError> {
        self.validate()?;
        let input = prepare(robot, target, seed)?;
        let target = input.target;
        let target_zyz: Vector3<f64> = so3::matrix_to_zyz(&target.rotation);
        let target_singular = target_zyz[1].sin() < self.zyz_singularity;

        let mut q = input.seed;
        let mut best = IkSolution {
            q,
            converged: false,
            iterations: 0,
            position_error: f64::INFINITY,
            orientation_error: f64::INFINITY,
            restarts: 0,
            singular_iterations: 0,
            seed_clamped: input.seed_clamped,
            path_joints: 0,
        };
        let mut best_cost = f64::INFINITY;
        let mut singular = 0;
        let mut rotational: Option<[bool; N]> = None;
        for it in 0..=self.max_iterations {
            let (pose, j) = robot.fk_jacobian(&q);
            let e = so3_error(&pose, &target);
            if !(e.iter().all(|x| x.is_finite()) && j.iter().all(|x| x.is_finite())) {
                return Err(IkError::NonFiniteKinematics { iteration: it });
            }
            let rotational = rotational.get_or_insert_with(|| {
                best.path_joints = path_joints(&j).iter().filter(|&&p| p).count();
                rotational_joints(&j)
            });
            let pos = e.fixed_rows::<3>(0).norm();
            let rot = e.fixed_rows::<3>(3).norm();
            let converged = pos <= self.tolerances.position && rot <= self.tolerances.orientation;
            let cost = e.norm_squared();
            if converged || cost < best_cost {
                best_cost = cost;
                best.q = q;
                best.position_error = pos;
                best.orientation_error = rot;
            }
            best.iterations = it;
            best.singular_iterations = singular;
            if converged {
                best.converged = true;
                return Ok(best);
            }
            if it == self.max_iterations {
                break;
            }
            let dq = match self.orientation {
                OrientationError::So3 => self.pseudo_inverse.apply(&j, &e),
                OrientationError::Zyz => {
                    let (ez, zyz) = zyz_error(&pose, &target.translation, &target_zyz);
                    let jr = if target_singular || zyz[1].sin() < self.zyz_singularity {
                        None
                    } else {
                        analytic_jacobian(&j, &zyz)
                    };
                    match jr {
                        Some(jr) => self.pseudo_inverse.apply(&jr, &ez),
                        None => {
                            singular += 1;
                            self.pseudo_inverse.apply(&j, &e)
                        }
                    }
                }
            };
            q += dq * self.kappa;
            if self.joint_limits == JointLimits::Clamp {
                q = enforce_limits(&q, &input.lower, &input.upper, rotational);
            }
        }
        Ok(best)
    }
}
