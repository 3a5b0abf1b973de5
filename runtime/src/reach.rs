//! Whether a circle can be drawn, why not, and the nearest circle that can
//! (feature `alloc`).
//!
//! A circle is drawable when [`solve_path`] finds a continuous joint path
//! along it that keeps at least [`Search::min_margin`] from every joint
//! limit: a path that grazes a limit leaves the controller no room to
//! correct, and a torque-limited arm may hit it. When a circle is not
//! drawable, [`diagnose`] says why as data ([`Undrawable`], for the caller to
//! word), and [`nearest_circle`] looks for the circle with the same radius,
//! plane, orientation and timing whose centre is moved least. [`plan_circle`]
//! does the three in order. With the `rayon` feature the search tries the
//! candidates at equal distance in parallel; the result is the same.
//!
//! ```
//! use symdyn_runtime::JointVector;
//! use symdyn_runtime::reach::{Search, limit_margin};
//! let path = [JointVector::<2>::new(0.0, 0.5), JointVector::<2>::new(0.97, -0.2)];
//! let (lower, upper) = (JointVector::repeat(-1.0), JointVector::repeat(1.0));
//! let m = limit_margin(&path, &lower, &upper);
//! assert_eq!((m.joint, m.sample), (0, 1)); // joint 0 comes within 0.03 of +1
//! assert!(m.margin < Search::default().min_margin); // too close to draw
//! ```

#[cfg(not(feature = "std"))]
use alloc::vec::Vec;
use nalgebra::Vector3;

use crate::ik::{self, IkError, IkSolver};
#[cfg(not(feature = "std"))]
use crate::math::Float;
use crate::robot::{JointVector, Kinematics};
use crate::trajectory::{CartesianPath, Circle, JointPath, PathError, PathOptions, solve_path};

/// How a drawable circle is judged, and how far and how finely the nearest
/// one is searched for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// The smallest distance from a joint limit a drawable path keeps (rad;
    /// m for a prismatic joint). Default 0.05.
    pub min_margin: f64,
    /// How far the centre may move, m. Default 0.2.
    pub max_offset: f64,
    /// The grid step of the moved centres, m. Default 0.025.
    pub step: f64,
}

impl Default for Search {
    fn default() -> Self {
        Self {
            min_margin: 0.05,
            max_offset: 0.2,
            step: 0.025,
        }
    }
}

/// The closest approach of a sequence of configurations to the joint limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitMargin {
    /// `min(q_i − lower_i, upper_i − q_i)` over all joints and samples
    /// (negative outside the limits; infinite for no samples).
    pub margin: f64,
    /// The joint that comes closest.
    pub joint: usize,
    /// The sample at which it does (the first, among equals).
    pub sample: usize,
}

/// The smallest distance of any sample's joint from its limits.
pub fn limit_margin<'a, const N: usize>(
    samples: impl IntoIterator<Item = &'a JointVector<N>>,
    lower: &JointVector<N>,
    upper: &JointVector<N>,
) -> LimitMargin {
    let mut worst = LimitMargin {
        margin: f64::INFINITY,
        joint: 0,
        sample: 0,
    };
    for (k, q) in samples.into_iter().enumerate() {
        for i in 0..N {
            let m = (q[i] - lower[i]).min(upper[i] - q[i]);
            if m < worst.margin {
                worst = LimitMargin {
                    margin: m,
                    joint: i,
                    sample: k,
                };
            }
        }
    }
    worst
}

/// Why a circle cannot be drawn. Times are path times (s), joints are
/// indices into the robot's joint order, points are in the base frame (m).
#[derive(Debug, Clone, PartialEq)]
pub enum Undrawable {
    /// The path exists but passes closer than [`Search::min_margin`] to a
    /// joint limit.
    NearLimit {
        /// The closest distance to the limit.
        margin: f64,
        /// The joint that comes that close.
        joint: usize,
        /// When.
        t: f64,
    },
    /// IK jumps between branches: no continuous path within the limits
    /// follows the circle there.
    BranchJump {
        /// When.
        t: f64,
        /// The joint that jumps.
        joint: usize,
        /// How far it moves in one sample, rad.
        step: f64,
    },
    /// The path meets a singularity of the arm.
    Singular {
        /// When.
        t: f64,
    },
    /// The circle point at `t` can be reached within the limits, but only on
    /// another IK branch than the path's (IK started mid-range meets it).
    OtherBranch {
        /// When.
        t: f64,
        /// The circle point.
        point: Vector3<f64>,
    },
    /// The circle point at `t` is out of reach within the joint limits: IK
    /// with restarts from mid-range does not meet it.
    OutOfReach {
        /// When.
        t: f64,
        /// The circle point.
        point: Vector3<f64>,
        /// IK attempts made (the restarts plus the first).
        attempts: usize,
        /// The best attempt's remaining position error, m.
        position_error: f64,
        /// Its remaining orientation error, rad.
        orientation_error: f64,
        /// The joints the best attempt holds at a limit (within 1e-3).
        at_limit: Vec<usize>,
    },
    /// The IK solver refused the point (its settings).
    Ik(IkError),
    /// The path failed for a reason other than reach (its settings, its
    /// length, too few joints on the tip path).
    Path(PathError),
}

/// Whether `e` says something about where the arm can go (IK not meeting a
/// sample, a branch jump, a singularity), as opposed to settings: the
/// failures another circle may not have.
pub fn is_reach_failure(e: &PathError) -> bool {
    matches!(
        e,
        PathError::NotConverged { .. }
            | PathError::Discontinuous { .. }
            | PathError::Singular { .. }
    )
}

/// Why the path along `circle` failed with `e`: for a point IK does not
/// meet, whether IK with restarts from the middle of the joint ranges does
/// (then the point is only on another branch), and if not, the best of its
/// attempts and the joints it holds at a limit.
pub fn diagnose<const N: usize, R>(
    robot: &R,
    circle: &Circle,
    e: &PathError,
    task: ik::Task,
) -> Undrawable
where
    R: Kinematics<N> + ?Sized,
{
    let t = match *e {
        PathError::NotConverged { t, .. } => t,
        PathError::Discontinuous { t, joint, step } => {
            return Undrawable::BranchJump { t, joint, step };
        }
        PathError::Singular { t } => return Undrawable::Singular { t },
        other => return Undrawable::Path(other),
    };
    let target = circle.sample(t);
    let lm = ik::LevenbergMarquardt {
        task,
        ..ik::LevenbergMarquardt::default()
    };
    let (lo, hi) = (robot.q_min(), robot.q_max());
    // Mid-range is away from every limit, so the restarts sample the whole
    // range rather than the branch the path was on.
    let mid = JointVector::<N>::from_fn(|i, _| {
        if lo[i].is_finite() && hi[i].is_finite() {
            0.5 * (lo[i] + hi[i])
        } else {
            0.0
        }
    });
    let point = target.position;
    match lm.solve(robot, &target.pose(), &mid) {
        Ok(sol) if sol.converged => Undrawable::OtherBranch { t, point },
        Ok(sol) => Undrawable::OutOfReach {
            t,
            point,
            attempts: sol.restarts + 1,
            position_error: sol.position_error,
            orientation_error: sol.orientation_error,
            at_limit: (0..N)
                .filter(|&i| (sol.q[i] - lo[i]).abs() < 1e-3 || (hi[i] - sol.q[i]).abs() < 1e-3)
                .collect(),
        },
        Err(e) => Undrawable::Ik(e),
    }
}

/// A drawable circle found by [`nearest_circle`].
#[derive(Debug, Clone, PartialEq)]
pub struct Nearest<const N: usize> {
    /// The circle: the asked one with its centre moved.
    pub circle: Circle,
    /// Its joint path, which keeps [`Search::min_margin`] from every limit.
    pub path: JointPath<N>,
    /// How far the centre moved, m.
    pub offset: f64,
}

/// The nearest drawable circle: the same radius, plane, orientation and
/// timing as `circle`, the centre moved by the smallest offset on a grid of
/// [`Search::step`] in the circle's plane and along its normal, up to
/// [`Search::max_offset`] (nearest first; among equals, the first in a fixed
/// order), whose path from `seed` keeps [`Search::min_margin`] from every
/// limit. `None` when no offset of the grid gives one.
pub fn nearest_circle<const N: usize, R>(
    robot: &R,
    circle: &Circle,
    seed: &JointVector<N>,
    opts: &PathOptions,
    search: &Search,
) -> Option<Nearest<N>>
where
    R: Kinematics<N> + Sync + ?Sized,
{
    let (lower, upper) = (robot.q_min(), robot.q_max());
    let drawable = |d: &Vector3<f64>| -> Option<Nearest<N>> {
        let moved = Circle {
            center: circle.center + *d,
            ..*circle
        };
        let path = solve_path(robot, &moved, seed, opts).ok()?;
        (limit_margin(&path.q, &lower, &upper).margin >= search.min_margin).then(|| Nearest {
            circle: moved,
            path,
            offset: d.norm(),
        })
    };
    let n = circle.u.cross(&circle.v);
    let steps = (search.max_offset / search.step).round() as i32;
    let mut offsets: Vec<Vector3<f64>> = Vec::new();
    for i in -steps..=steps {
        for j in -steps..=steps {
            for k in -steps..=steps {
                let d = (circle.u * i as f64 + circle.v * j as f64 + n * k as f64) * search.step;
                if d.norm() > 0.0 && d.norm() <= search.max_offset + 1e-9 {
                    offsets.push(d);
                }
            }
        }
    }
    offsets.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    // Shells of equal distance; the first shell with a drawable circle
    // wins, and within it the first offset in order.
    let mut start = 0;
    while start < offsets.len() {
        let r = offsets[start].norm();
        let end = offsets[start..]
            .iter()
            .position(|d| d.norm() > r + 1e-9)
            .map_or(offsets.len(), |p| start + p);
        let shell = &offsets[start..end];
        #[cfg(feature = "rayon")]
        let found = {
            use rayon::prelude::*;
            shell.par_iter().find_map_first(drawable)
        };
        #[cfg(not(feature = "rayon"))]
        let found = shell.iter().find_map(drawable);
        if found.is_some() {
            return found;
        }
        start = end;
    }
    None
}

/// What [`plan_circle`] drew, when not the circle asked for.
#[derive(Debug, Clone, PartialEq)]
pub enum Adjusted {
    /// The asked circle is not drawable (`why`); the drawn one is the
    /// nearest that is, its centre moved by `offset` (m).
    Moved {
        /// Why the asked circle is not drawable.
        why: Undrawable,
        /// How far the centre moved, m.
        offset: f64,
    },
    /// The asked circle is drawn although its path comes closer to a limit
    /// than [`Search::min_margin`] (`why` is [`Undrawable::NearLimit`]):
    /// no circle of the search keeps the margin.
    KeptNearLimit {
        /// How close it comes.
        why: Undrawable,
    },
}

/// A planned circle: the one drawn and its joint path.
#[derive(Debug, Clone, PartialEq)]
pub struct Planned<const N: usize> {
    /// The circle drawn.
    pub circle: Circle,
    /// Its joint path.
    pub path: JointPath<N>,
    /// `None` when the circle drawn is the one asked for, as asked.
    pub adjusted: Option<Adjusted>,
}

/// Why [`plan_circle`] drew nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct NotPlanned {
    /// The error of the path along the asked circle.
    pub error: PathError,
    /// Why that circle is not drawable, when the nearest one was searched
    /// for and none was found; `None` when no search was made (none was
    /// asked for, or the error is not about reach, [`is_reach_failure`]).
    pub why: Option<Undrawable>,
}

/// The joint path along `circle` from `seed`. With `search`, a circle that
/// is not drawable is replaced by the [`nearest_circle`] that is, and one
/// that is drawable only close to a limit is kept when none is; without,
/// the asked circle is drawn or its error returned.
///
/// # Errors
/// [`NotPlanned`]: the path error of the asked circle, and why it is not
/// drawable when the search found nothing.
// The error is as large as its reason; a plan is made once per circle, so
// it is returned as it is rather than boxed.
#[allow(clippy::result_large_err)]
pub fn plan_circle<const N: usize, R>(
    robot: &R,
    circle: &Circle,
    seed: &JointVector<N>,
    opts: &PathOptions,
    search: Option<&Search>,
) -> Result<Planned<N>, NotPlanned>
where
    R: Kinematics<N> + Sync + ?Sized,
{
    let first = solve_path(robot, circle, seed, opts);
    let Some(search) = search else {
        return match first {
            Ok(path) => Ok(Planned {
                circle: *circle,
                path,
                adjusted: None,
            }),
            Err(error) => Err(NotPlanned { error, why: None }),
        };
    };
    let why = match &first {
        Ok(path) => {
            let m = limit_margin(&path.q, &robot.q_min(), &robot.q_max());
            if m.margin >= search.min_margin {
                return Ok(Planned {
                    circle: *circle,
                    path: first.expect("matched Ok"),
                    adjusted: None,
                });
            }
            Undrawable::NearLimit {
                margin: m.margin,
                joint: m.joint,
                t: path.time(m.sample),
            }
        }
        Err(error) if !is_reach_failure(error) => {
            return Err(NotPlanned {
                error: *error,
                why: None,
            });
        }
        Err(error) => diagnose(robot, circle, error, opts.task),
    };
    if let Some(nearest) = nearest_circle(robot, circle, seed, opts, search) {
        return Ok(Planned {
            circle: nearest.circle,
            path: nearest.path,
            adjusted: Some(Adjusted::Moved {
                why,
                offset: nearest.offset,
            }),
        });
    }
    match first {
        Ok(path) => Ok(Planned {
            circle: *circle,
            path,
            adjusted: Some(Adjusted::KeptNearLimit { why }),
        }),
        Err(error) => Err(NotPlanned {
            error,
            why: Some(why),
        }),
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use crate::trajectory::Plane;
    use crate::{GenericRobot, Model};
    use nalgebra::Matrix3;

    /// A 3-joint arm (yaw, shoulder and elbow pitch, two 0.5 m links from a
    /// shoulder 0.3 m up), reach 1 m, the elbow limited to [0.05, 2.8] rad.
    fn arm() -> GenericRobot<3> {
        let link = |name: &str, l: f64| {
            format!(
                r#"<link name="{name}"><inertial><origin xyz="{} 0 0"/><mass value="1"/>
                   <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>"#,
                l / 2.0
            )
        };
        let joint = |name: &str, parent: &str, child: &str, xyz: &str, axis: &str, lo, hi| {
            format!(
                r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
                   <origin xyz="{xyz}"/><axis xyz="{axis}"/>
                   <limit lower="{lo}" upper="{hi}" effort="10" velocity="3"/></joint>"#
            )
        };
        let urdf = format!(
            r#"<robot name="arm"><link name="base"/>{}{}{}<link name="tip"/>{}{}{}
               <joint name="tool" type="fixed"><parent link="lower"/><child link="tip"/>
               <origin xyz="0.5 0 0"/></joint></robot>"#,
            link("turret", 0.0),
            link("upper", 0.5),
            link("lower", 0.5),
            joint("yaw", "base", "turret", "0 0 0.3", "0 0 1", -3.0, 3.0),
            joint("shoulder", "turret", "upper", "0 0 0", "0 -1 0", -3.0, 3.0),
            joint("elbow", "upper", "lower", "0.5 0 0", "0 -1 0", 0.05, 2.8),
        );
        GenericRobot::new(
            Model::from_urdf_str(&urdf, "arm.urdf").unwrap(),
            Some("tip"),
        )
        .unwrap()
    }

    /// A horizontal circle (x-y plane) of 5 cm about `center`, one lap in 1 s.
    fn circle(center: [f64; 3]) -> Circle {
        Circle::new(
            Vector3::from(center),
            0.05,
            Matrix3::identity(),
            Plane::Xy,
            1.0,
        )
    }

    fn opts() -> PathOptions {
        PathOptions {
            dt: 0.01,
            task: ik::Task::Position,
            max_joint_step: 0.2,
            ..PathOptions::default()
        }
    }

    /// Upper arm down and forward, elbow bent up: the seed of every test path.
    const SEED: [f64; 3] = [0.0, -0.5, 1.0];

    /// A coarse search (few candidates) for the tests.
    const SEARCH: Search = Search {
        min_margin: 0.05,
        max_offset: 0.2,
        step: 0.05,
    };

    #[test]
    fn limit_margin_is_the_first_closest_approach() {
        let (lo, hi) = (
            JointVector::<2>::repeat(-1.0),
            JointVector::<2>::repeat(1.0),
        );
        let qs = [
            JointVector::<2>::new(0.0, 0.0),
            JointVector::<2>::new(-0.8, 0.5),
            JointVector::<2>::new(0.2, 0.8),
        ];
        let m = limit_margin(&qs, &lo, &hi);
        assert_eq!((m.joint, m.sample), (0, 1), "{m:?}");
        assert!((m.margin - 0.2).abs() < 1e-15);
        // Outside the limits the margin is negative.
        let out = [JointVector::<2>::new(0.0, 1.5)];
        assert_eq!(limit_margin(&out, &lo, &hi).margin, -0.5);
        let none: [JointVector<2>; 0] = [];
        assert_eq!(limit_margin(&none, &lo, &hi).margin, f64::INFINITY);
    }

    #[test]
    fn diagnose_keeps_the_path_errors_data() {
        let (robot, c) = (arm(), circle([0.5, 0.0, 0.3]));
        let task = ik::Task::Position;
        let jump = PathError::Discontinuous {
            t: 0.25,
            joint: 2,
            step: 0.4,
        };
        assert_eq!(
            diagnose(&robot, &c, &jump, task),
            Undrawable::BranchJump {
                t: 0.25,
                joint: 2,
                step: 0.4
            }
        );
        let singular = PathError::Singular { t: 0.5 };
        assert_eq!(
            diagnose(&robot, &c, &singular, task),
            Undrawable::Singular { t: 0.5 }
        );
        let long = PathError::TooLong { samples: 1e30 };
        assert_eq!(diagnose(&robot, &c, &long, task), Undrawable::Path(long));
        assert!(!is_reach_failure(&long) && is_reach_failure(&singular));
    }

    #[test]
    fn a_point_beyond_the_reach_is_out_of_reach_with_the_best_attempt() {
        let robot = arm();
        // Centred 1.2 m from the shoulder: every point is beyond the 1 m reach.
        let c = circle([1.2, 0.0, 0.3]);
        let e = solve_path(&robot, &c, &SEED.into(), &opts()).unwrap_err();
        let Undrawable::OutOfReach {
            t,
            point,
            attempts,
            position_error,
            at_limit,
            ..
        } = diagnose(&robot, &c, &e, ik::Task::Position)
        else {
            panic!("not out of reach: {e}");
        };
        assert_eq!(point, c.sample(t).position);
        assert!(attempts > 1, "{attempts}");
        // The arm stretched towards it falls short by at least 0.15 m.
        assert!(position_error > 0.15 - 1e-6, "{position_error}");
        // Stretched out, the elbow is at its 0.05 rad limit.
        assert_eq!(at_limit, vec![2]);
    }

    #[test]
    fn a_point_reachable_from_mid_range_is_on_another_branch() {
        let robot = arm();
        let c = circle([0.5, 0.0, 0.3]);
        // As if the path had stopped at a point IK can meet.
        let e = PathError::NotConverged {
            t: 0.5,
            iterations: 100,
            position_error: 0.1,
            orientation_error: 0.0,
        };
        assert_eq!(
            diagnose(&robot, &c, &e, ik::Task::Position),
            Undrawable::OtherBranch {
                t: 0.5,
                point: c.sample(0.5).position
            }
        );
    }

    #[test]
    fn a_drawable_circle_is_planned_as_asked() {
        let robot = arm();
        let c = circle([0.5, 0.0, 0.3]);
        let p = plan_circle(&robot, &c, &SEED.into(), &opts(), Some(&SEARCH)).unwrap();
        assert_eq!((p.circle, p.adjusted), (c, None));
        assert_eq!(p.path.len(), 101);
    }

    #[test]
    fn a_circle_out_of_reach_moves_to_the_nearest_drawable_one() {
        let robot = arm();
        // Its far side is 1.05 m from the shoulder, beyond the 1 m reach.
        let c = circle([1.0, 0.0, 0.3]);
        let seed = SEED.into();
        // Exactly: the error, no search.
        let exact = plan_circle(&robot, &c, &seed, &opts(), None).unwrap_err();
        assert!(is_reach_failure(&exact.error) && exact.why.is_none());

        let p = plan_circle(&robot, &c, &seed, &opts(), Some(&SEARCH)).unwrap();
        let Some(Adjusted::Moved { why, offset }) = &p.adjusted else {
            panic!("not moved: {:?}", p.adjusted);
        };
        assert!(matches!(why, Undrawable::OutOfReach { .. }), "{why:?}");
        // On the grid, within the search, and the moved circle keeps the margin.
        let steps = offset / SEARCH.step;
        assert!(*offset > 0.0 && *offset <= SEARCH.max_offset + 1e-9);
        assert!(
            (steps * steps - (steps * steps).round()).abs() < 1e-9,
            "{offset}"
        );
        assert!((p.circle.center - c.center).norm() - offset < 1e-12);
        assert_eq!(
            (p.circle.radius, p.circle.u, p.circle.v),
            (c.radius, c.u, c.v)
        );
        let m = limit_margin(&p.path.q, &robot.q_min(), &robot.q_max());
        assert!(m.margin >= SEARCH.min_margin, "{m:?}");
        // Two steps in: one step leaves the far side at the full stretch,
        // past the elbow's limit, and so does any offset of length √2 step.
        assert!((offset - 2.0 * SEARCH.step).abs() < 1e-12, "{offset}");
        // The search is deterministic (in parallel too, with `rayon`).
        let again = nearest_circle(&robot, &c, &seed, &opts(), &SEARCH).unwrap();
        assert_eq!((again.circle, again.offset), (p.circle, *offset));
    }

    #[test]
    fn nothing_drawable_near_is_an_error_with_the_reason() {
        let robot = arm();
        // 0.5 m beyond the reach: no centre within 0.2 m helps.
        let c = circle([1.5, 0.0, 0.3]);
        let e = plan_circle(&robot, &c, &SEED.into(), &opts(), Some(&SEARCH)).unwrap_err();
        assert!(
            matches!(e.why, Some(Undrawable::OutOfReach { .. })),
            "{e:?}"
        );
        assert!(nearest_circle(&robot, &c, &SEED.into(), &opts(), &SEARCH).is_none());
    }
}
