//! The bundled robot descriptions (`generated/robots/*.urdf`) and the vendor-shaped
//! fixture (`tests/data/vendor_ur5e.urdf`), checked against their published
//! sources and against computations that share nothing with the runtime's
//! kinematics:
//!
//! - every file: loads; every body inertia is physical; FK of every link equals a
//!   direct walk over the raw URDF (urdf-rs output, nalgebra rotations, no merging);
//!   every lumped body inertia equals the sum over its rigidly attached links;
//! - planar2r: FK equals the lecture's closed form `x = L1 c1 + L2 c12, y = L1 s1 + L2 s12`;
//! - ur5e: FK equals Universal Robots' standard-DH table; CoMs and tensors sit in
//!   the DH frames where UR publishes them; the flagship demo's pose is reachable;
//! - panda: FK equals Franka's modified-DH (Craig) table including the flange;
//! - awkward: the tree, two tips, normalised axes, continuous limits, lumping;
//! - vendor_ur5e: loads despite meshes/transmissions/gazebo tags, and its tool0
//!   equals ur5e's up to the exact base rotation Rz(pi).

use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::path::PathBuf;

use nalgebra::{Matrix3, Rotation3, SMatrix, SymmetricEigen, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_runtime::kinematics::{body_poses, fk, fk_jacobian};
use symdyn_runtime::{JointKind, JointVector, Model, ModelErrorKind, RigidTransform};

/// Random configurations per FK comparison.
const SAMPLES: usize = 200;
/// Agreement required between two exact computations of the same pose.
const TOL: f64 = 1e-12;

const PLANAR2R: &str = "../generated/robots/planar2r.urdf";
const UR5E: &str = "../generated/robots/ur5e.urdf";
const PANDA: &str = "../generated/robots/panda.urdf";
const AWKWARD: &str = "../generated/robots/awkward.urdf";
const VENDOR_UR5E: &str = "../tests/data/vendor_ur5e.urdf";
const ALL: [&str; 5] = [PLANAR2R, UR5E, PANDA, AWKWARD, VENDOR_UR5E];

// ---------------------------------------------------------------------------
// Published parameters (the sources are cited in the URDF files' headers).

/// UR5e, Universal Robots' "DH Parameters for calculations of kinematics and dynamics".
const UR5E_D: [f64; 6] = [0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996];
const UR5E_A: [f64; 6] = [0.0, -0.425, -0.3922, 0.0, 0.0, 0.0];
const UR5E_ALPHA: [f64; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
const UR5E_MASS: [f64; 6] = [3.761, 8.058, 2.846, 1.37, 1.3, 0.365];
/// Centres of mass in DH frame i.
const UR5E_COM: [[f64; 3]; 6] = [
    [0.0, -0.02561, 0.00193],
    [0.2125, 0.0, 0.11336],
    [0.15, 0.0, 0.0265],
    [0.0, -0.0018, 0.01634],
    [0.0, 0.0018, 0.01634],
    [0.0, 0.0, -0.001159],
];
/// Inertia about the CoM in DH-frame-i axes, `[ixx, ixy, ixz, iyy, iyz, izz]`
/// (Universal_Robots_ROS2_Description, config/ur5e/physical_parameters.yaml).
const UR5E_TENSOR: [[f64; 6]; 6] = [
    [
        0.00700210,
        0.00000073,
        -0.00001053,
        0.00648091,
        0.00049994,
        0.00657286,
    ],
    [
        0.01505885,
        -0.00005400,
        0.00000563,
        0.33388086,
        -0.00000181,
        0.33247207,
    ],
    [
        0.00399632,
        -0.00001365,
        0.00137272,
        0.07879254,
        -0.00000660,
        0.07848510,
    ],
    [
        0.00165491,
        -0.00000282,
        -0.00000438,
        0.00135962,
        0.00010157,
        0.00126279,
    ],
    [
        0.00135617,
        -0.00000274,
        0.00000444,
        0.00127827,
        -0.00005048,
        0.00096614,
    ],
    [
        0.00018694,
        0.00000006,
        -0.00000017,
        0.00018908,
        -0.00000092,
        0.00025756,
    ],
];
const UR5E_JOINTS: [&str; 6] = [
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
];

/// Panda, Franka's modified-DH table (row i: a_{i-1}, d_i, alpha_{i-1}); row 8 is the flange.
const PANDA_A: [f64; 8] = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088, 0.0];
const PANDA_D: [f64; 8] = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0, 0.107];
const PANDA_ALPHA: [f64; 8] = [
    0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, 0.0,
];
/// Gaz et al., RA-L 2019, identified link masses.
const PANDA_MASS: [f64; 7] = [
    4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522,
];
const PANDA_LOWER: [f64; 7] = [
    -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973,
];
const PANDA_UPPER: [f64; 7] = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973];
const PANDA_EFFORT: [f64; 7] = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];
const PANDA_VELOCITY: [f64; 7] = [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61];

/// The lecture's planar 2R arm.
const L1: f64 = 1.0;
const L2: f64 = 0.8;

// ---------------------------------------------------------------------------
// Independent building blocks (no runtime code: plain sin/cos matrices).

fn path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn load(rel: &str) -> Model {
    Model::from_urdf_file(path(rel)).unwrap_or_else(|e| panic!("{e}"))
}

fn pure_rotation(rotation: Matrix3<f64>) -> RigidTransform {
    RigidTransform {
        rotation,
        translation: Vector3::zeros(),
    }
}

fn rot_x(a: f64) -> RigidTransform {
    let (s, c) = a.sin_cos();
    pure_rotation(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))
}

fn rot_z(a: f64) -> RigidTransform {
    let (s, c) = a.sin_cos();
    pure_rotation(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
}

fn translation(x: f64, y: f64, z: f64) -> RigidTransform {
    RigidTransform {
        rotation: Matrix3::identity(),
        translation: Vector3::new(x, y, z),
    }
}

/// Standard DH: `Rz(theta) Tz(d) Tx(a) Rx(alpha)`.
fn dh_standard(theta: f64, d: f64, a: f64, alpha: f64) -> RigidTransform {
    rot_z(theta)
        .compose(&translation(0.0, 0.0, d))
        .compose(&translation(a, 0.0, 0.0))
        .compose(&rot_x(alpha))
}

/// Modified DH (Craig): `Rx(alpha) Tx(a) Rz(theta) Tz(d)`.
fn dh_modified(alpha: f64, a: f64, theta: f64, d: f64) -> RigidTransform {
    rot_x(alpha)
        .compose(&translation(a, 0.0, 0.0))
        .compose(&rot_z(theta))
        .compose(&translation(0.0, 0.0, d))
}

/// UR5e base → DH frame `k` (k = 0..=6) at `q`.
/// DH frame `k` seen from ur5e.urdf's REP-103 base_link, which is Rz(π) from DH frame 0.
fn ur5e_rep103_frame(q: &[f64], k: usize) -> RigidTransform {
    rot_z(PI).compose(&ur5e_dh_frame(q, k))
}

fn ur5e_dh_frame(q: &[f64], k: usize) -> RigidTransform {
    (0..k).fold(RigidTransform::identity(), |t, i| {
        t.compose(&dh_standard(q[i], UR5E_D[i], UR5E_A[i], UR5E_ALPHA[i]))
    })
}

/// Panda base → flange (modified DH, 7 joints plus the fixed flange row).
fn panda_dh_flange(q: &[f64]) -> RigidTransform {
    (0..8).fold(RigidTransform::identity(), |t, i| {
        let theta = if i < 7 { q[i] } else { 0.0 };
        t.compose(&dh_modified(PANDA_ALPHA[i], PANDA_A[i], theta, PANDA_D[i]))
    })
}

/// Largest entry-wise difference of rotation and translation.
fn pose_distance(a: &RigidTransform, b: &RigidTransform) -> f64 {
    let dr = (a.rotation - b.rotation).abs().max();
    let dt = (a.translation - b.translation).abs().max();
    dr.max(dt)
}

fn assert_pose_eq(actual: &RigidTransform, expected: &RigidTransform, tol: f64, what: &str) {
    let d = pose_distance(actual, expected);
    assert!(
        d <= tol,
        "{what}: poses differ by {d:e} (tolerance {tol:e})\nactual   {actual:?}\nexpected {expected:?}"
    );
}

fn rng() -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(0x5eed_5d1f)
}

/// A configuration drawn uniformly within the limits (`[-pi, pi]` where unbounded).
fn random_q<const N: usize>(rng: &mut ChaCha8Rng, model: &Model) -> JointVector<N> {
    JointVector::<N>::from_fn(|i, _| {
        let j = &model.joints[i];
        let lo = if j.lower.is_finite() { j.lower } else { -PI };
        let hi = if j.upper.is_finite() { j.upper } else { PI };
        rng.random_range(lo..=hi)
    })
}

fn total_mass(model: &Model) -> f64 {
    model.joints.iter().map(|j| j.inertia.mass).sum()
}

fn names(model: &Model) -> Vec<&str> {
    model.joints.iter().map(|j| j.name.as_str()).collect()
}

fn tensor(t: &[f64; 6]) -> Matrix3<f64> {
    Matrix3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5])
}

// ---------------------------------------------------------------------------
// The raw URDF, walked directly: no fixed-joint merging, nalgebra's own
// roll-pitch-yaw and axis-angle rotations.

struct RawUrdf {
    robot: urdf_rs::Robot,
}

impl RawUrdf {
    fn load(rel: &str) -> Self {
        Self {
            robot: urdf_rs::read_file(path(rel)).expect("urdf-rs reads the file"),
        }
    }

    fn parent_joint(&self, link: &str) -> Option<&urdf_rs::Joint> {
        self.robot.joints.iter().find(|j| j.child.link == link)
    }

    fn origin(pose: &urdf_rs::Pose) -> RigidTransform {
        let [r, p, y] = pose.rpy.0;
        RigidTransform {
            rotation: *Rotation3::from_euler_angles(r, p, y).matrix(),
            translation: Vector3::from(pose.xyz.0),
        }
    }

    fn motion(joint: &urdf_rs::Joint, q: f64) -> RigidTransform {
        let axis = Unit::new_normalize(Vector3::from(joint.axis.xyz.0));
        match joint.joint_type {
            urdf_rs::JointType::Fixed => RigidTransform::identity(),
            urdf_rs::JointType::Prismatic => RigidTransform {
                rotation: Matrix3::identity(),
                translation: axis.into_inner() * q,
            },
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                pure_rotation(*Rotation3::from_axis_angle(&axis, q).matrix())
            }
            ref other => panic!("unexpected joint type {other:?}"),
        }
    }

    /// Joints from the root down to `link`.
    fn chain(&self, link: &str) -> Vec<&urdf_rs::Joint> {
        let mut chain = Vec::new();
        let mut cur = link.to_string();
        while let Some(j) = self.parent_joint(&cur) {
            chain.push(j);
            cur = j.parent.link.clone();
        }
        chain.reverse();
        chain
    }

    /// Root → `link` at the joint positions `q` (by joint name; fixed joints absent).
    fn fk(&self, link: &str, q: &HashMap<&str, f64>) -> RigidTransform {
        self.chain(link)
            .into_iter()
            .fold(RigidTransform::identity(), |t, j| {
                let qj = q.get(j.name.as_str()).copied().unwrap_or(0.0);
                t.compose(&Self::origin(&j.origin))
                    .compose(&Self::motion(j, qj))
            })
    }

    /// Mass, first moment and inertia about the origin of every link rigidly
    /// attached to `link` (itself included), in `link`'s frame.
    fn lumped(&self, link: &str) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let mut mass = 0.0;
        let mut moment = Vector3::zeros();
        let mut inertia = Matrix3::zeros();
        let mut stack = vec![(link.to_string(), RigidTransform::identity())];
        while let Some((name, offset)) = stack.pop() {
            let l = self.robot.links.iter().find(|l| l.name == name).unwrap();
            let i = &l.inertial;
            let frame = offset.compose(&Self::origin(&i.origin));
            let t = &i.inertia;
            let local = tensor(&[t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz]);
            let m = i.mass.value;
            let c = frame.translation;
            mass += m;
            moment += c * m;
            inertia += frame.rotation * local * frame.rotation.transpose()
                + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
            for j in &self.robot.joints {
                if j.parent.link == name && matches!(j.joint_type, urdf_rs::JointType::Fixed) {
                    stack.push((
                        j.child.link.clone(),
                        offset.compose(&Self::origin(&j.origin)),
                    ));
                }
            }
        }
        (mass, moment, inertia)
    }
}

fn q_map<'a, const N: usize>(model: &'a Model, q: &JointVector<N>) -> HashMap<&'a str, f64> {
    model
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), q[i]))
        .collect()
}

/// Every link's FK equals the raw walk; every body's inertia equals the raw lumped sum.
fn check_against_raw<const N: usize>(rel: &str) {
    let model = load(rel);
    assert_eq!(model.dof(), N, "{rel}: dof");
    let raw = RawUrdf::load(rel);
    assert_eq!(
        model.links.len(),
        raw.robot.links.len(),
        "{rel}: every link is kept"
    );
    let mut rng = rng();
    for _ in 0..SAMPLES {
        let q = random_q::<N>(&mut rng, &model);
        let qm = q_map(&model, &q);
        for link in &model.links {
            let expected = raw.fk(&link.link, &qm);
            assert_pose_eq(
                &fk(&model, link, &q),
                &expected,
                TOL,
                &format!("{rel}: link {}", link.link),
            );
        }
    }
    for joint in &model.joints {
        let (m, h, i_o) = raw.lumped(&joint.child_link);
        let b = &joint.inertia;
        let what = format!("{rel}: body of {}", joint.name);
        assert!((b.mass - m).abs() <= TOL, "{what}: mass {} vs {m}", b.mass);
        assert!(
            (b.com * b.mass - h).abs().max() <= TOL,
            "{what}: first moment"
        );
        assert!(
            (b.inertia_about_origin() - i_o).abs().max() <= TOL,
            "{what}: inertia about origin"
        );
    }
}

/// Symmetric, positive semi-definite, principal moments obeying the triangle inequality.
fn assert_physical(model: &Model) {
    for j in &model.joints {
        let i = j.inertia.inertia;
        let what = format!("{}: body of {}", model.source, j.name);
        assert!(j.inertia.mass > 0.0, "{what}: massless moving body");
        assert!(
            (i - i.transpose()).abs().max() <= 1e-15,
            "{what}: not symmetric"
        );
        let e = SymmetricEigen::new(i).eigenvalues;
        for k in 0..3 {
            assert!(e[k] > 0.0, "{what}: principal moments {e:?}");
            let (a, b, c) = (e[k], e[(k + 1) % 3], e[(k + 2) % 3]);
            assert!(a + b >= c - 1e-15, "{what}: triangle inequality, {e:?}");
        }
    }
}

// ---------------------------------------------------------------------------

#[test]
fn every_file_loads_is_physical_and_matches_a_raw_urdf_walk() {
    for rel in ALL {
        assert_physical(&load(rel));
    }
    check_against_raw::<2>(PLANAR2R);
    check_against_raw::<6>(UR5E);
    check_against_raw::<7>(PANDA);
    check_against_raw::<8>(AWKWARD);
    check_against_raw::<6>(VENDOR_UR5E);
}

/// Every bundled URDF (symdyn-generated's list) and the fixture: a header
/// comment citing the source of the numbers, or saying they are no vendor's.
#[test]
fn every_bundled_urdf_cites_its_source() {
    let fixture = std::fs::read_to_string(path(VENDOR_UR5E)).unwrap();
    let files = symdyn_generated::BUNDLED
        .iter()
        .map(|r| (r.file, r.urdf))
        .chain([(VENDOR_UR5E, fixture.as_str())]);
    for (file, text) in files {
        let head = &text[..text.find("<robot").expect("a <robot> element")];
        assert!(head.contains("<!--"), "{file}: no header comment");
        assert!(
            head.contains("Source")
                || head.contains("taken from")
                || head.contains("NOT A VENDOR'S MODEL"),
            "{file}: the header comment must cite its source"
        );
    }
}

#[test]
fn planar2r_matches_the_closed_form() {
    let model = load(PLANAR2R);
    assert_eq!(model.dof(), 2);
    assert_eq!(names(&model), ["joint1", "joint2"]);
    for j in &model.joints {
        assert_eq!(j.kind, JointKind::Revolute);
        assert_eq!((j.lower, j.upper), (-PI, PI));
        assert_eq!(j.axis, Vector3::z());
    }
    assert!((total_mass(&model) - 1.8).abs() <= TOL);
    assert_eq!(model.tip_candidates(), ["tip"]);
    let tip = model.tip(None).unwrap();
    assert_eq!(tip.link, "tip");

    // Uniform rods: CoM at the middle, m L^2 / 12 across the rod.
    for (j, (m, l)) in model.joints.iter().zip([(1.0, L1), (0.8, L2)]) {
        assert_eq!(j.inertia.mass, m);
        assert!((j.inertia.com - Vector3::new(l / 2.0, 0.0, 0.0)).norm() <= TOL);
        let expected =
            Matrix3::from_diagonal(&Vector3::new(1e-6, m * l * l / 12.0, m * l * l / 12.0));
        assert!((j.inertia.inertia - expected).abs().max() <= TOL);
    }

    let mut rng = rng();
    for _ in 0..SAMPLES {
        let q = random_q::<2>(&mut rng, &model);
        let (q1, q2) = (q[0], q[1]);
        let expected = RigidTransform {
            rotation: rot_z(q1 + q2).rotation,
            translation: Vector3::new(
                L1 * q1.cos() + L2 * (q1 + q2).cos(),
                L1 * q1.sin() + L2 * (q1 + q2).sin(),
                0.0,
            ),
        };
        assert_pose_eq(&fk(&model, tip, &q), &expected, TOL, "planar2r tip");
    }
}

#[test]
fn ur5e_matches_the_published_dh_table() {
    let model = load(UR5E);
    assert_eq!(model.dof(), 6);
    assert_eq!(names(&model), UR5E_JOINTS);
    assert_eq!(model.root_link, "base_link");
    for (i, j) in model.joints.iter().enumerate() {
        let limit = if j.name == "elbow_joint" { PI } else { TAU };
        assert_eq!(j.kind, JointKind::Revolute, "{}", j.name);
        assert_eq!((j.lower, j.upper), (-limit, limit), "{}", j.name);
        assert_eq!(
            j.effort_limit,
            if i < 3 { 150.0 } else { 28.0 },
            "{}",
            j.name
        );
        assert_eq!(j.velocity_limit, PI, "{}", j.name);
        assert_eq!(j.parent, i.checked_sub(1), "{}: serial chain", j.name);
        assert_eq!(j.inertia.mass, UR5E_MASS[i], "{}", j.name);
    }
    assert!(
        (total_mass(&model) - 17.7).abs() <= TOL,
        "{}",
        total_mass(&model)
    );
    assert_eq!(model.tip_candidates(), ["tool0"]);
    let tool0 = model.tip(None).unwrap();

    // q = 0 is the DH table at theta = 0.
    assert_pose_eq(
        &fk(&model, tool0, &JointVector::<6>::zeros()),
        &ur5e_rep103_frame(&[0.0; 6], 6),
        TOL,
        "ur5e at q = 0",
    );

    let mut rng = rng();
    for _ in 0..SAMPLES {
        let q = random_q::<6>(&mut rng, &model);
        let qs = q.as_slice();
        assert_pose_eq(
            &fk(&model, tool0, &q),
            &ur5e_rep103_frame(qs, 6),
            TOL,
            "ur5e tool0 vs DH",
        );

        // Mass properties sit where UR publishes them: in DH frame i.
        let poses = body_poses(&model, &q);
        for i in 0..6 {
            let dh = ur5e_rep103_frame(qs, i + 1);
            let body = &model.joints[i].inertia;
            let com = poses[i].transform_point(&body.com);
            let com_dh = dh.transform_point(&Vector3::from(UR5E_COM[i]));
            assert!(
                (com - com_dh).abs().max() <= TOL,
                "ur5e link {}: CoM {com} vs {com_dh}",
                i + 1
            );
            let r = poses[i].rotation;
            let i_base = r * body.inertia * r.transpose();
            let i_dh = dh.rotation * tensor(&UR5E_TENSOR[i]) * dh.rotation.transpose();
            assert!(
                (i_base - i_dh).abs().max() <= TOL,
                "ur5e link {}: inertia tensor",
                i + 1
            );
        }
    }
}

/// `log(R)` as a rotation vector, accurate for small angles (an `acos` of the
/// trace, as in `Rotation3::angle`, resolves angles only to ~1e-8 near zero).
fn so3_log(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let sin = s.norm();
    let cos = (r.trace() - 1.0) * 0.5;
    let angle = sin.atan2(cos);
    if sin < 1e-300 {
        return Vector3::zeros();
    }
    s * (angle / sin)
}

/// The flagship demo starts at `q0` and solves for a horizontal tool pose at
/// (0.4, 0, 0.4) with the tool z axis along base +x.
#[test]
fn ur5e_demo_pose_is_reachable() {
    let model = load(UR5E);
    let tool0 = model.tip(Some("tool0")).unwrap();
    let q0 = JointVector::<6>::from([0.0, PI / 6.0, -2.0 * PI / 3.0, 0.0, -FRAC_PI_2, 0.0]);
    let p0 = fk(&model, tool0, &q0);
    println!("ur5e FK(q0) = {:?}", p0.to_homogeneous());
    assert_pose_eq(&p0, &ur5e_rep103_frame(q0.as_slice(), 6), TOL, "ur5e q0");
    // In the REP-103 base_link (Rz(pi) from the UR controller's DH Base frame) the
    // tool is in front of the robot (x > 0.4), at the height of a table top, pointing down.
    assert!(p0.translation.x > 0.4 && p0.translation.z > 0.2 && p0.translation.z < 0.3);
    assert!((p0.rotation.column(2) - Vector3::new(0.0, 0.0, -1.0)).norm() <= TOL);

    let target = RigidTransform {
        rotation: Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0),
        translation: Vector3::new(0.4, 0.0, 0.4),
    };
    assert_eq!(
        target.rotation.column(2).into_owned(),
        Vector3::x(),
        "tool z along base +x"
    );
    // Damped least squares with the geometric Jacobian, from q0.
    let mut q = q0;
    let mut converged = false;
    for _ in 0..500 {
        let (pose, jac) = fk_jacobian(&model, tool0, &q);
        let dp = target.translation - pose.translation;
        let dw = so3_log(&(target.rotation * pose.rotation.transpose()));
        let e = SMatrix::<f64, 6, 1>::from_iterator(dp.iter().chain(dw.iter()).copied());
        if e.norm() < 1e-14 {
            converged = true;
            break;
        }
        let lambda2 = (1e-2 * e.norm()).powi(2);
        let jjt = jac * jac.transpose() + SMatrix::<f64, 6, 6>::identity() * lambda2;
        let mut dq = jac.transpose() * jjt.lu().solve(&e).expect("damped system is regular");
        let step = dq.abs().max();
        if step > 0.5 {
            dq *= 0.5 / step;
        }
        q += dq;
    }
    println!("ur5e IK for the demo target from q0: {:?}", q.as_slice());
    assert!(converged, "IK did not converge from q0; reached {q:?}");
    for (i, j) in model.joints.iter().enumerate() {
        assert!(
            j.lower <= q[i] && q[i] <= j.upper,
            "{} = {} outside its limits",
            j.name,
            q[i]
        );
    }
    assert_pose_eq(&fk(&model, tool0, &q), &target, TOL, "ur5e IK solution");
}

#[test]
fn panda_matches_the_published_modified_dh_table() {
    let model = load(PANDA);
    assert_eq!(model.dof(), 7);
    let expected_names: Vec<String> = (1..=7).map(|i| format!("panda_joint{i}")).collect();
    assert_eq!(names(&model), expected_names);
    for (i, j) in model.joints.iter().enumerate() {
        assert_eq!(j.kind, JointKind::Revolute);
        assert_eq!(
            (j.lower, j.upper),
            (PANDA_LOWER[i], PANDA_UPPER[i]),
            "{}",
            j.name
        );
        assert_eq!(j.effort_limit, PANDA_EFFORT[i], "{}", j.name);
        assert_eq!(j.velocity_limit, PANDA_VELOCITY[i], "{}", j.name);
        assert_eq!(j.inertia.mass, PANDA_MASS[i], "{}", j.name);
        assert_eq!(j.parent, i.checked_sub(1));
    }
    let published: f64 = PANDA_MASS.iter().sum();
    assert!((total_mass(&model) - published).abs() <= TOL);
    assert!((published - 16.062132).abs() <= TOL);
    assert_eq!(model.tip_candidates(), ["panda_link8"]);
    let flange = model.tip(None).unwrap();

    let mut rng = rng();
    for _ in 0..SAMPLES {
        let q = random_q::<7>(&mut rng, &model);
        assert_pose_eq(
            &fk(&model, flange, &q),
            &panda_dh_flange(q.as_slice()),
            TOL,
            "panda flange vs DH",
        );
    }
    // At q = 0 the flange is at (0.088, 0, 0.333 + 0.316 + 0.384 - 0.107), pointing down.
    let zero = fk(&model, flange, &JointVector::<7>::zeros());
    assert!((zero.translation - Vector3::new(0.088, 0.0, 0.926)).norm() <= TOL);
    assert!((zero.rotation.column(2) + Vector3::z()).norm() <= TOL);
}

/// The awkward robot's joints in the documented order (README.md,
/// "Conventions": the order in which a depth-first walk from the root link
/// meets the moving joints, children in URDF order): the left arm's whole
/// subtree before the right arm.
const AWKWARD_DFS_ORDER: [&str; 8] = [
    "torso_yaw",
    "lift",
    "waist_roll",
    "left_shoulder",
    "left_elbow",
    "left_extend",
    "right_shoulder",
    "right_elbow",
];

#[test]
fn awkward_tree_exercises_every_hard_case() {
    let model = load(AWKWARD);
    assert_eq!(model.dof(), 8);
    let mut sorted = names(&model);
    sorted.sort_unstable();
    let mut expected_names = AWKWARD_DFS_ORDER;
    expected_names.sort_unstable();
    assert_eq!(sorted, expected_names);

    // Structure by name, whatever the numbering: kind and parent joint of each.
    let idx = model.joint_index();
    use JointKind::{Continuous as C, Prismatic as P, Revolute as R};
    for (name, kind, parent) in [
        ("torso_yaw", R, None),
        ("lift", P, Some("torso_yaw")),
        ("waist_roll", C, Some("lift")),
        ("left_shoulder", R, Some("waist_roll")),
        ("left_elbow", R, Some("left_shoulder")),
        ("left_extend", P, Some("left_elbow")),
        ("right_shoulder", R, Some("waist_roll")),
        ("right_elbow", R, Some("right_shoulder")),
    ] {
        let j = &model.joints[idx[name]];
        assert_eq!(j.kind, kind, "{name}");
        assert_eq!(
            j.parent.map(|p| model.joints[p].name.as_str()),
            parent,
            "{name}"
        );
        // Parents come first, so one forward pass computes every pose.
        assert!(j.parent.is_none_or(|p| p < idx[name]), "{name}");
    }

    // Axes are normalised, whatever their written length.
    let axis = |name: &str| model.joints[idx[name]].axis;
    let unit = |v: Vector3<f64>| v.normalize();
    for (name, written) in [
        ("lift", Vector3::new(0.3, -0.5, 0.8)),
        ("waist_roll", Vector3::new(1.0, 1.0, 0.0)),
        ("left_elbow", Vector3::new(0.2, 0.9, -0.4)),
        ("left_extend", Vector3::new(0.0, 0.0, 2.0)),
        ("right_elbow", Vector3::new(-3.0, 0.0, 4.0)),
    ] {
        assert!(
            (axis(name) - unit(written)).norm() <= 1e-15,
            "{name}: axis {}",
            axis(name)
        );
        assert!((axis(name).norm() - 1.0).abs() <= 1e-15);
    }
    // The continuous joint has no limits; the others keep theirs.
    let waist = &model.joints[idx["waist_roll"]];
    assert_eq!(
        (waist.lower, waist.upper),
        (f64::NEG_INFINITY, f64::INFINITY)
    );
    let lift = &model.joints[idx["lift"]];
    assert_eq!((lift.lower, lift.upper), (-0.1, 0.25));
    let extend = &model.joints[idx["left_extend"]];
    assert_eq!((extend.lower, extend.upper), (0.0, 0.08));

    // Fixed links are lumped into the body that moves them; the root's mass is not a body's.
    for (name, e) in [
        ("torso_yaw", 2.5),
        ("lift", 1.2 + 0.8),
        ("waist_roll", 1.5),
        ("left_shoulder", 1.0),
        ("left_elbow", 0.7),
        ("left_extend", 0.25),
        ("right_shoulder", 0.9),
        ("right_elbow", 0.6 + 0.3),
    ] {
        let m = model.joints[idx[name]].inertia.mass;
        assert!((m - e).abs() <= TOL, "{name}: mass {m} vs {e}");
    }
    assert!((total_mass(&model) - 9.75).abs() <= TOL);

    // Two tips; the camera bolted to the base is a leaf but no joint moves it.
    assert_eq!(model.tip_candidates(), ["tip_left", "tip_right"]);
    let err = model.tip(None).unwrap_err();
    assert_eq!(err.kind, ModelErrorKind::AmbiguousTip);
    let msg = err.to_string();
    assert!(
        msg.contains("tip_left") && msg.contains("tip_right"),
        "{msg}"
    );
    let camera = model.link("base_camera").unwrap();
    assert!(camera.is_leaf && camera.body.is_none());
    assert_eq!(
        model.tip(Some("base_camera")).unwrap_err().kind,
        ModelErrorKind::UnknownTip
    );
    assert_eq!(
        model.tip(Some("tip_left")).unwrap().body,
        Some(idx["left_extend"])
    );
    assert_eq!(
        model.tip(Some("tip_right")).unwrap().body,
        Some(idx["right_elbow"])
    );

    // The prismatic axis "0 0 2" moves the finger by q, not 2q.
    let tip_left = model.tip(Some("tip_left")).unwrap();
    let mut q = JointVector::<8>::zeros();
    let p0 = fk(&model, tip_left, &q).translation;
    q[idx["left_extend"]] = 0.05;
    let p1 = fk(&model, tip_left, &q).translation;
    assert!(((p1 - p0).norm() - 0.05).abs() <= TOL);
}

#[test]
fn vendor_ur5e_loads_and_equals_ur5e() {
    let vendor = load(VENDOR_UR5E);
    let ur5e = load(UR5E);
    assert_eq!(vendor.dof(), 6);
    assert_eq!(names(&vendor), UR5E_JOINTS);
    assert_eq!(vendor.root_link, "world");
    for (v, u) in vendor.joints.iter().zip(&ur5e.joints) {
        assert_eq!(
            (v.kind, v.lower, v.upper),
            (u.kind, u.lower, u.upper),
            "{}",
            v.name
        );
        assert_eq!(
            (v.effort_limit, v.velocity_limit),
            (u.effort_limit, u.velocity_limit)
        );
        // Same link frames, same published numbers.
        assert_eq!(v.inertia.mass, u.inertia.mass, "{}", v.name);
        assert!(
            (v.inertia.com - u.inertia.com).abs().max() <= TOL,
            "{}",
            v.name
        );
        assert!(
            (v.inertia.inertia - u.inertia.inertia).abs().max() <= TOL,
            "{}",
            v.name
        );
    }
    // base_link_inertia's 4 kg are fixed to the root: in no body.
    assert!((total_mass(&vendor) - 17.7).abs() <= TOL);

    // `base` is a second leaf, fixed to the root: not a tip candidate.
    assert_eq!(vendor.tip_candidates(), ["tool0"]);
    let base = vendor.link("base").unwrap();
    assert!(base.is_leaf && base.body.is_none());
    assert_eq!(
        vendor.tip(Some("base")).unwrap_err().kind,
        ModelErrorKind::UnknownTip
    );
    for name in ["world", "base_link", "base_link_inertia"] {
        assert_eq!(vendor.link(name).unwrap().body, None, "{name}");
    }
    assert_eq!(vendor.tip(None).unwrap().link, "tool0");

    // The exact relation: ur_description's base_link is REP-103, Rz(pi) from the
    // UR Base frame (= DH frame 0 = ur5e.urdf's base_link); `base` undoes it.
    let rz_pi = rot_z(PI);
    assert_pose_eq(&base.offset, &rz_pi, TOL, "vendor base frame");
    let exact = {
        // The vendor writes pi/2 as 1.570796327 (10 digits) and compensates part
        // of that in the positions. Replacing those numbers by exact ones must
        // give the DH robot to rounding.
        let mut text = std::fs::read_to_string(path(VENDOR_UR5E)).unwrap();
        for (from, to, count) in [
            (
                "rpy=\"1.570796327 0 0\"",
                "rpy=\"1.5707963267948966 0 0\"",
                2,
            ),
            ("\"1.570796326589793 3.14", "\"1.5707963267948966 3.14", 1),
            ("-2.044881182297852e-11", "0", 1),
            ("-2.042830148012698e-11", "0", 1),
            ("0.09959999999999999", "0.0996", 1),
        ] {
            assert_eq!(text.matches(from).count(), count, "{from}");
            text = text.replace(from, to);
        }
        Model::from_urdf_str(&text, "vendor_ur5e (exact pi/2)").unwrap()
    };
    // The rounding's effect is bounded by its size: three joint frames are tilted by
    // at most delta = |1.570796327 - pi/2| = 2.05e-10 rad each, with lever arms
    // below the arm's total length, plus the two ~2e-11 m position residuals.
    // The vendor's rounded value is the point here, not an approximation of ours.
    #[allow(clippy::approx_constant)]
    let vendor_half_pi = 1.570796327f64;
    let delta = (vendor_half_pi - FRAC_PI_2).abs();
    let reach: f64 = UR5E_A.iter().chain(&UR5E_D).map(|x| x.abs()).sum();
    let rounding_bound = 3.0 * delta * reach + 5e-11;
    let mut worst = 0.0f64;

    let (v_tool0, e_tool0, u_tool0) = (
        vendor.tip(Some("tool0")).unwrap(),
        exact.tip(Some("tool0")).unwrap(),
        ur5e.tip(Some("tool0")).unwrap(),
    );
    let mut rng = rng();
    for _ in 0..SAMPLES {
        let q = random_q::<6>(&mut rng, &ur5e);
        let dh = ur5e_dh_frame(q.as_slice(), 6);
        let u = fk(&ur5e, u_tool0, &q);
        assert_pose_eq(&fk(&exact, e_tool0, &q), &u, TOL, "exact vendor tool0");
        assert_pose_eq(
            &base.offset.inverse().compose(&fk(&exact, e_tool0, &q)),
            &dh,
            TOL,
            "exact vendor base -> tool0 vs DH",
        );
        let v = fk(&vendor, v_tool0, &q);
        worst = worst.max(pose_distance(&v, &u));
        assert_pose_eq(
            &v,
            &u,
            rounding_bound,
            "vendor tool0 (vendor's rounded pi/2)",
        );
    }
    println!("vendor_ur5e vs ur5e: worst difference {worst:e} (rounding bound {rounding_bound:e})");
}

/// The joint order on a tree (README.md, "Conventions"): the order a
/// depth-first walk meets the moving joints (the left arm is finished before
/// the right one starts).
#[test]
fn awkward_joint_order_is_depth_first() {
    assert_eq!(names(&load(AWKWARD)), AWKWARD_DFS_ORDER);
}
