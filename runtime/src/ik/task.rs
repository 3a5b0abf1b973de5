//! What of the target pose an IK solve must meet: the task specification.
//!
//! A 6-joint arm can meet a full pose; a 5-joint arm generally cannot, and
//! many jobs need less anyway (a drill needs its axis, not its roll about
//! it; a suction cup its position). [`Task`] selects the constraints, in the
//! manner of roboticstoolbox's `mask` (per-component weights on the pose
//! error), plus the pointing task (position and one tool axis) that weights on
//! base-axis components cannot express.

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::robot::{Jacobian, Real};
use symdyn_model::RigidTransform;

use super::IkError;
use super::orientation::so3_error;

/// The constraints an IK solve meets (default: the full pose).
///
/// ```
/// use nalgebra::Vector3;
/// use symdyn_runtime::ik::Task;
/// assert_eq!(Task::default(), Task::Pose);
/// assert_eq!(Task::Position.constraints(), 3);
/// assert_eq!(Task::PositionAxis(Vector3::z()).constraints(), 5);
/// assert_eq!(Task::Weighted([1.0, 1.0, 1.0, 0.0, 0.0, 0.5]).constraints(), 4);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Task {
    /// Position and orientation: 6 constraints.
    #[default]
    Pose,
    /// Position only: 3 constraints; the orientation is free.
    Position,
    /// Position plus the direction of one tool axis (pointing): 5
    /// constraints; the rotation about that axis is free. The vector is the
    /// axis in the tip frame (e.g. `+z`, the tool's approach axis); it is
    /// normalised, and must not be zero. The target's axis is the target
    /// rotation times the same vector.
    PositionAxis(Vector3<f64>),
    /// Per-component weights `[x, y, z, rx, ry, rz]` on the pose error
    /// `[p_des − p; R log(Rᵀ R_des)]` (base axes): the solver minimises
    /// `‖W e‖²`; a weight of 0 drops the component. Weights must be finite
    /// and non-negative, and not all zero.
    Weighted([f64; 6]),
}

/// The error of one pose against a target under a [`Task`], with the task's
/// Jacobian rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TaskError<const N: usize, T = f64> {
    /// The task error; rows the task does not constrain are zero.
    pub e: Vector6<T>,
    /// The task Jacobian (`∂e/∂q` up to sign, the rows of `J` that matter);
    /// unconstrained rows are zero.
    pub j: Jacobian<N, T>,
    /// The constrained part of the position error, m.
    pub position: T,
    /// The constrained part of the orientation error, rad: the geodesic angle
    /// (pose), the angle between tool axis and target axis (pointing), the
    /// norm of the weighted rotation components (weights), 0 (position).
    pub orientation: T,
}

impl Task {
    /// How many scalar constraints the task imposes.
    pub fn constraints(&self) -> usize {
        match self {
            Task::Pose => 6,
            Task::Position => 3,
            Task::PositionAxis(_) => 5,
            Task::Weighted(w) => w.iter().filter(|&&x| x != 0.0).count(),
        }
    }

    /// Whether the task constrains the orientation fully (needs 6 joints).
    pub fn is_full_pose(&self) -> bool {
        self.constraints() == 6
    }

    /// Checks the task's numbers.
    ///
    /// # Errors
    /// [`IkError::InvalidParameter`] for a zero or non-finite axis, or
    /// negative, non-finite or all-zero weights.
    pub fn validate(&self) -> Result<(), IkError> {
        match self {
            Task::Pose | Task::Position => Ok(()),
            Task::PositionAxis(a) => {
                let n = a.norm();
                if n.is_finite() && n > 1e-12 {
                    Ok(())
                } else {
                    Err(IkError::InvalidParameter {
                        name: "task axis",
                        value: n,
                        reason: "the tool axis must be a finite, non-zero vector",
                    })
                }
            }
            Task::Weighted(w) => {
                if let Some(&x) = w.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
                    return Err(IkError::InvalidParameter {
                        name: "task weight",
                        value: x,
                        reason: "weights must be finite and non-negative",
                    });
                }
                if w.iter().all(|&x| x == 0.0) {
                    return Err(IkError::InvalidParameter {
                        name: "task weight",
                        value: 0.0,
                        reason: "at least one weight must be positive",
                    });
                }
                Ok(())
            }
        }
    }

    /// The constrained position error (m) and orientation error (rad) of
    /// `pose` against `target`: what the solver's tolerances apply to (see
    /// [`IkSolution`](super::IkSolution)).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use symdyn_runtime::{RigidTransform, ik::Task, so3};
    /// let pose = RigidTransform::identity();
    /// // Turned about the tool z axis only: the pointing task sees no error.
    /// let target = RigidTransform { rotation: so3::exp(&Vector3::new(0.0, 0.0, 0.7)), ..pose };
    /// assert!(Task::PositionAxis(Vector3::z()).errors(&pose, &target).1 < 1e-15);
    /// assert!((Task::Pose.errors(&pose, &target).1 - 0.7).abs() < 1e-15);
    /// ```
    pub fn errors<T: Real>(&self, pose: &RigidTransform<T>, target: &RigidTransform<T>) -> (T, T) {
        let t = self.error(pose, target, &Jacobian::<1, T>::zeros());
        (t.position, t.orientation)
    }

    /// The task error of `pose` against `target` and the task Jacobian from
    /// the geometric Jacobian `j` (both in base axes), in their scalar `T`
    /// (the task's own axis and weights are rounded to it).
    pub(crate) fn error<const N: usize, T: Real>(
        &self,
        pose: &RigidTransform<T>,
        target: &RigidTransform<T>,
        j: &Jacobian<N, T>,
    ) -> TaskError<N, T> {
        let zero = T::zero();
        match self {
            Task::Pose => {
                let e = so3_error(pose, target);
                TaskError {
                    e,
                    j: *j,
                    position: e.fixed_rows::<3>(0).norm(),
                    orientation: e.fixed_rows::<3>(3).norm(),
                }
            }
            Task::Position => {
                let dp = target.translation - pose.translation;
                let mut jt = *j;
                jt.fixed_rows_mut::<3>(3).fill(zero);
                TaskError {
                    e: Vector6::new(dp.x, dp.y, dp.z, zero, zero, zero),
                    j: jt,
                    position: dp.norm(),
                    orientation: zero,
                }
            }
            Task::PositionAxis(u) => {
                let u = u.map(T::of_f64).normalize();
                let a = pose.rotation * u;
                let ad = target.rotation * u;
                // The rotation turning a onto a_d by the shortest way:
                // angle θ about a × a_d, so ξ ⊥ a. Its two components across
                // a (basis b1, b2 ⊥ a) are what ω can change of the axis;
                // ω along a turns the tool about its own axis and is free.
                let c = a.cross(&ad);
                let angle = c.norm().atan2(a.dot(&ad));
                let xi = if c.norm() > zero {
                    c * (angle / c.norm())
                } else if a.dot(&ad) < zero {
                    // Antiparallel: any direction across a.
                    perpendicular(&a) * angle
                } else {
                    Vector3::zeros()
                };
                let (b1, b2) = basis_across(&a);
                let dp = target.translation - pose.translation;
                let mut jt = *j;
                let jw: Matrix3<T> = Matrix3::from_rows(&[
                    b1.transpose(),
                    b2.transpose(),
                    Vector3::zeros().transpose(),
                ]);
                let rows = jw * j.fixed_rows::<3>(3);
                jt.fixed_rows_mut::<3>(3).copy_from(&rows);
                TaskError {
                    e: Vector6::new(dp.x, dp.y, dp.z, b1.dot(&xi), b2.dot(&xi), zero),
                    j: jt,
                    position: dp.norm(),
                    orientation: angle,
                }
            }
            Task::Weighted(w) => {
                let w = w.map(T::of_f64);
                let full = so3_error(pose, target);
                let mut jt = *j;
                let (mut p2, mut r2) = (zero, zero);
                for r in 0..6 {
                    if w[r] != zero {
                        if r < 3 {
                            p2 += full[r] * full[r];
                        } else {
                            r2 += full[r] * full[r];
                        }
                    }
                    jt.row_mut(r).scale_mut(w[r]);
                }
                TaskError {
                    e: Vector6::from_fn(|r, _| full[r] * w[r]),
                    j: jt,
                    position: p2.sqrt(),
                    orientation: r2.sqrt(),
                }
            }
        }
    }
}

/// A unit vector perpendicular to the unit vector `a`.
pub(crate) fn perpendicular<T: Real>(a: &Vector3<T>) -> Vector3<T> {
    // Cross with the base axis least aligned with a: never degenerate.
    let e = if a.x.abs() <= a.y.abs() && a.x.abs() <= a.z.abs() {
        Vector3::x()
    } else if a.y.abs() <= a.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    a.cross(&e).normalize()
}

/// An orthonormal pair `(b1, b2)` across the unit vector `a`.
pub(crate) fn basis_across<T: Real>(a: &Vector3<T>) -> (Vector3<T>, Vector3<T>) {
    let b1 = perpendicular(a);
    (b1, a.cross(&b1))
}
