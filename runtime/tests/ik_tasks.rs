//! IK task specifications ([`Task`]): position only, position + tool axis,
//! per-component weights; joints off the tip path; the 5-joint `hobby5`.
//! Answers of the generated robots are verified with the generic runtime FK
//! over the URDF (an independent implementation).

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_generated::{Hobby5, Panda, Ur5e};
use symdyn_runtime::ik::{IkError, IkSolver, LevenbergMarquardt, Task};
use symdyn_runtime::{GenericRobot, JointVector, Kinematics, Model, RigidTransform};

fn generic<const N: usize>(name: &str, tip: Option<&str>) -> GenericRobot<N> {
    let path = format!(
        "{}/../generated/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    GenericRobot::new(Model::from_urdf_file(path).unwrap(), tip).unwrap()
}

fn random_q<const N: usize, R: Kinematics<N>>(robot: &R, rng: &mut ChaCha8Rng) -> JointVector<N> {
    let (lo, hi) = (robot.q_min(), robot.q_max());
    JointVector::from_fn(|i, _| rng.random_range(lo[i]..=hi[i]))
}

fn inside<const N: usize, R: Kinematics<N>>(robot: &R, q: &JointVector<N>) -> bool {
    let (lo, hi) = (robot.q_min(), robot.q_max());
    (0..N).all(|i| lo[i] <= q[i] && q[i] <= hi[i])
}

fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The acceptance test: 2000 reachable position + tool-axis targets on
/// the 5-joint arm (FK of configurations uniform within the limits, seeds
/// drawn the same way), solved by the default LM with the pointing task, at
/// least 99.9 % verified by the generic FK (1e-6 m, 1e-6 rad between the
/// tool z axes), inside the limits, with the gripper jaw (off the tip path)
/// left at its seed value. Timing: `cargo bench -p symdyn-benches --bench ik
/// -- tasks`.
#[cfg_attr(debug_assertions, ignore = "release only: 2000 IK solves")]
#[test]
fn hobby5_position_and_axis_targets() {
    let check = generic::<6>("hobby5", Some("tool"));
    assert_eq!(check.joint_names(), Hobby5.joint_names());
    let lm = LevenbergMarquardt {
        task: Task::PositionAxis(Vector3::z()),
        ..LevenbergMarquardt::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let (mut ok, n) = (0, 2000);
    for _ in 0..n {
        let target = Hobby5.fk(&random_q(&Hobby5, &mut rng));
        let seed = random_q(&Hobby5, &mut rng);
        let sol = lm.solve(&Hobby5, &target, &seed).unwrap();
        assert_eq!(sol.path_joints, 5);
        if !sol.converged {
            continue;
        }
        let pose = check.fk(&sol.q);
        let dp = (pose.translation - target.translation).norm();
        let da = angle(
            &pose.rotation.column(2).into_owned(),
            &target.rotation.column(2).into_owned(),
        );
        assert!(dp <= 1e-6 && da <= 1e-6, "claimed but {dp:e} m, {da:e} rad");
        assert!(inside(&Hobby5, &sol.q));
        assert_eq!(sol.q[5], seed[5], "the jaw is off the tip path");
        ok += 1;
    }
    eprintln!("hobby5 position + axis: {ok} of {n}");
    assert!(ok * 1000 >= 999 * n, "{ok} of {n}");
}

/// A full pose asked of the 5-joint tip: reported with `path_joints == 5`
/// (the CLI's hint) and not converged when the roll about the tool axis is
/// one the arm cannot give (half a turn from a reached pose whose wrist roll
/// is 0: π is beyond the roll joint's ±2.6 rad); the same target as a
/// pointing task converges.
#[test]
fn full_pose_on_five_joints_fails_and_pointing_succeeds() {
    let q = JointVector::<6>::from([0.3, 0.3, -0.5, 1.77, 0.0, 0.2]);
    let reached = Hobby5.fk(&q);
    // Turn the target half a turn about its own tool axis.
    let roll = symdyn_runtime::so3::exp(&Vector3::new(0.0, 0.0, PI));
    let target = RigidTransform {
        rotation: reached.rotation * roll,
        ..reached
    };
    let seed = JointVector::<6>::from([0.0, 0.0, 0.4, 0.0, 0.0, 0.45]);
    let full = LevenbergMarquardt {
        max_restarts: 5,
        ..LevenbergMarquardt::default()
    };
    let sol = full.solve(&Hobby5, &target, &seed).unwrap();
    assert!(!sol.converged && sol.path_joints == 5);
    let point = LevenbergMarquardt {
        task: Task::PositionAxis(Vector3::z()),
        ..full
    };
    let sol = point.solve(&Hobby5, &target, &seed).unwrap();
    assert!(sol.converged, "{sol:?}");
    assert!((Hobby5.fk(&sol.q).translation - target.translation).norm() < 1e-6);
}

/// Position only on the Panda and a mask without `rz` on the UR5e: the
/// constrained components are met (checked with the generic FK), the free
/// ones are not pinned; weights other than 0/1 are allowed.
#[cfg_attr(debug_assertions, ignore = "release only: 400 IK solves")]
#[test]
fn position_only_and_weighted_masks() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let panda = generic::<7>("panda", None);
    let lm = LevenbergMarquardt {
        task: Task::Position,
        ..LevenbergMarquardt::default()
    };
    let mut free_rotation = 0.0f64;
    for _ in 0..200 {
        let target = RigidTransform {
            rotation: Matrix3::identity(),
            ..Panda.fk(&random_q(&Panda, &mut rng))
        };
        let sol = lm
            .solve(&Panda, &target, &random_q(&Panda, &mut rng))
            .unwrap();
        assert!(sol.converged && sol.orientation_error == 0.0);
        let pose = panda.fk(&sol.q);
        assert!((pose.translation - target.translation).norm() <= 1e-6);
        free_rotation = free_rotation.max(angle(&pose.rotation.column(2).into(), &Vector3::z()));
    }
    assert!(free_rotation > 0.5, "the orientation was left free");

    let ur5e = generic::<6>("ur5e", None);
    for weights in [
        [1.0, 1.0, 1.0, 1.0, 1.0, 0.0],
        [2.0, 2.0, 2.0, 0.5, 0.5, 0.0],
    ] {
        let lm = LevenbergMarquardt {
            task: Task::Weighted(weights),
            ..LevenbergMarquardt::default()
        };
        for _ in 0..100 {
            let target = Ur5e.fk(&random_q(&Ur5e, &mut rng));
            let sol = lm
                .solve(&Ur5e, &target, &random_q(&Ur5e, &mut rng))
                .unwrap();
            assert!(sol.converged);
            let e = symdyn_runtime::ik::so3_error(&ur5e.fk(&sol.q), &target);
            assert!(e.fixed_rows::<3>(0).norm() <= 1e-6);
            assert!(e[3].hypot(e[4]) <= 1e-6, "rx, ry met: {e:?}");
        }
    }
}

/// Bad task numbers are refused with the parameter named.
#[test]
fn invalid_tasks_are_errors() {
    let target = Ur5e.fk(&JointVector::zeros());
    for task in [
        Task::PositionAxis(Vector3::zeros()),
        Task::PositionAxis(Vector3::new(f64::NAN, 0.0, 1.0)),
        Task::Weighted([0.0; 6]),
        Task::Weighted([1.0, -1.0, 1.0, 1.0, 1.0, 1.0]),
        Task::Weighted([1.0, f64::INFINITY, 1.0, 1.0, 1.0, 1.0]),
    ] {
        let lm = LevenbergMarquardt {
            task,
            ..LevenbergMarquardt::default()
        };
        let err = lm.solve(&Ur5e, &target, &JointVector::zeros()).unwrap_err();
        assert!(
            matches!(err, IkError::InvalidParameter { .. }),
            "{task:?}: {err}"
        );
    }
}
