//! Inverse kinematics and the so(3) / ZYZ helpers, checked against
//! independent computations: FK of the bundled robots (generic model), finite
//! differences, nalgebra's SVD, and the lecture's formulas.
//!
//! Every random test is seeded. The success-rate tests print their numbers
//! (run with `--nocapture` to see them).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::f64::consts::{FRAC_PI_2, PI};
use std::time::Instant;

use nalgebra::{Matrix3, SMatrix, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_runtime::ik::{
    self, IkError, IkSolver, JointLimits, LevenbergMarquardt, NewtonRaphson, OrientationError,
    PseudoInverse, Tolerances,
};
use symdyn_runtime::model::axis_angle;
use symdyn_runtime::{GenericRobot, Jacobian, JointVector, Kinematics, Model, RigidTransform, so3};

// ---------------------------------------------------------------------------
// A counting allocator: proves the solvers do not touch the heap.

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCS.with(|c| c.get())
}

// ---------------------------------------------------------------------------
// Helpers.

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn bundled(name: &str) -> Model {
    let path = format!(
        "{}/../generated/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    Model::from_urdf_file(&path).unwrap()
}

fn ur5e() -> GenericRobot<6> {
    GenericRobot::new(bundled("ur5e"), None).unwrap()
}

fn panda() -> GenericRobot<7> {
    GenericRobot::new(bundled("panda"), None).unwrap()
}

fn planar2r() -> GenericRobot<2> {
    GenericRobot::new(bundled("planar2r"), None).unwrap()
}

fn random_q<const N: usize, R: Kinematics<N>>(robot: &R, rng: &mut ChaCha8Rng) -> JointVector<N> {
    let (lo, hi) = (robot.q_min(), robot.q_max());
    JointVector::from_fn(|i, _| {
        let a = if lo[i].is_finite() { lo[i] } else { -PI };
        let b = if hi[i].is_finite() { hi[i] } else { PI };
        rng.random_range(a..=b)
    })
}

fn random_unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::from_fn(|_, _| rng.random_range(-1.0..=1.0));
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn random_rotation(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    axis_angle(&random_unit(rng), rng.random_range(0.0..PI))
}

/// Pose error the independent way: distance and geodesic angle from the
/// trace (`acos`, fine away from 0 at the tolerances used here).
fn pose_distance(a: &RigidTransform, b: &RigidTransform) -> (f64, f64) {
    let p = (a.translation - b.translation).norm();
    let r = a.rotation.transpose() * b.rotation;
    let c = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
    // acos is ill-conditioned at 1; use the Frobenius distance there:
    // ‖R − I‖_F = 2√2 sin(θ/2).
    let f = (r - Matrix3::identity()).norm();
    let theta = if c > 0.99 {
        2.0 * (f / (2.0 * 2f64.sqrt())).asin()
    } else {
        c.acos()
    };
    (p, theta)
}

fn within_limits<const N: usize, R: Kinematics<N>>(robot: &R, q: &JointVector<N>) -> bool {
    let (lo, hi) = (robot.q_min(), robot.q_max());
    (0..N).all(|i| q[i] >= lo[i] && q[i] <= hi[i])
}

fn lecture_target() -> RigidTransform {
    RigidTransform {
        rotation: Matrix3::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0),
        translation: Vector3::new(0.4, 0.0, 0.4),
    }
}

fn lecture_q0() -> JointVector<6> {
    JointVector::from_column_slice(&[0.0, PI / 6.0, -2.0 * PI / 3.0, 0.0, -PI / 2.0, 0.0])
}

// ---------------------------------------------------------------------------
// so(3)

#[test]
fn so3_hat_vee() {
    let mut r = rng(1);
    for _ in 0..100 {
        let a = random_unit(&mut r) * 3.0;
        let b = random_unit(&mut r);
        assert_eq!(so3::hat(&a) * b, a.cross(&b));
        assert_eq!(so3::vee(&so3::hat(&a)), a);
        assert_eq!(so3::hat(&a).transpose(), -so3::hat(&a));
    }
}

#[test]
fn so3_exp_matches_rodrigues_and_is_a_rotation() {
    let mut r = rng(2);
    for _ in 0..1000 {
        let k = random_unit(&mut r);
        let t = r.random_range(0.0..2.0 * PI);
        let e = so3::exp(&(k * t));
        // Two roundings of the same formula: a few ulps apart.
        assert!(
            (e - axis_angle(&k, t)).amax() < 8.0 * f64::EPSILON,
            "θ = {t}"
        );
        // A few ulps: each entry of RᵀR sums three products of rounded
        // entries of order 1.
        let (dev, det) = so3::orthonormality_error(&e);
        assert!(dev < 16.0 * f64::EPSILON && (det - 1.0).abs() < 16.0 * f64::EPSILON);
    }
    assert_eq!(so3::exp(&Vector3::zeros()), Matrix3::identity());
}

#[test]
fn so3_log_exp_round_trip() {
    let mut r = rng(3);
    for _ in 0..2000 {
        let w = random_unit(&mut r) * r.random_range(0.0..PI);
        let back = so3::log(&so3::exp(&w));
        assert!((back - w).norm() < 1e-14, "ω = {w:?}, back {back:?}");
        let rot = random_rotation(&mut r);
        assert!((so3::exp(&so3::log(&rot)) - rot).amax() < 1e-14);
        assert!((so3::angle(&rot) - so3::log(&rot).norm()).abs() < 1e-15);
    }
}

#[test]
fn so3_log_near_zero() {
    assert_eq!(so3::log(&Matrix3::identity()), Vector3::zeros());
    let mut r = rng(4);
    for t in [1e-9, 1e-12, 1e-6, 1e-4, 1.1e-4, 1e-3] {
        for _ in 0..50 {
            let w = random_unit(&mut r) * t;
            let back = so3::log(&so3::exp(&w));
            // Relative accuracy: the rotation's entries carry ~1e-16 absolute
            // error, so ω is recovered to ~1e-16 absolute.
            assert!(
                (back - w).norm() < 1e-16 + 1e-14 * t,
                "θ = {t}: {back:?} vs {w:?}"
            );
            assert!((so3::angle(&so3::exp(&w)) - t).abs() < 1e-16 + 1e-14 * t);
        }
    }
}

#[test]
fn so3_log_near_pi() {
    let mut r = rng(5);
    for t in [PI - 1e-9, PI - 1e-12, PI - 1e-6, PI - 0.1, 2.0] {
        for _ in 0..200 {
            let w = random_unit(&mut r) * t;
            let back = so3::log(&so3::exp(&w));
            assert!(
                (back - w).norm() < 1e-13,
                "θ = π − {}: {back:?} vs {w:?}",
                PI - t
            );
        }
    }
}

#[test]
fn so3_log_at_exactly_pi() {
    // The half turns about the axes, written exactly.
    let cases = [
        (Vector3::new(1.0, -1.0, -1.0), Vector3::new(PI, 0.0, 0.0)),
        (Vector3::new(-1.0, 1.0, -1.0), Vector3::new(0.0, PI, 0.0)),
        (Vector3::new(-1.0, -1.0, 1.0), Vector3::new(0.0, 0.0, PI)),
    ];
    for (diag, w) in cases {
        let rot = Matrix3::from_diagonal(&diag);
        assert!((so3::log(&rot) - w).norm() < 1e-15);
    }
    // R = 2 k kᵀ − I for random axes: the angle is π, exp(log R) = R, and the
    // sign follows the documented choice (largest component positive).
    let mut r = rng(6);
    for _ in 0..500 {
        let k = random_unit(&mut r);
        let rot = k * k.transpose() * 2.0 - Matrix3::identity();
        let w = so3::log(&rot);
        assert!((w.norm() - PI).abs() < 1e-14);
        assert!(w[w.iamax()] > 0.0);
        let expect = if k[k.iamax()] > 0.0 { k } else { -k } * PI;
        assert!((w - expect).norm() < 1e-13, "{w:?} vs {expect:?}");
        assert!((so3::exp(&w) - rot).amax() < 1e-14);
    }
}

#[test]
fn zyz_round_trip() {
    let mut r = rng(7);
    for _ in 0..2000 {
        let (phi, theta, psi) = (
            r.random_range(-PI..PI),
            r.random_range(1e-6..PI - 1e-6),
            r.random_range(-PI..PI),
        );
        let m = so3::zyz_to_matrix(phi, theta, psi);
        // The definition: Rz(φ) Ry(θ) Rz(ψ).
        let def = axis_angle(&Vector3::z(), phi)
            * axis_angle(&Vector3::y(), theta)
            * axis_angle(&Vector3::z(), psi);
        assert!((m - def).amax() < 1e-15);
        let a = so3::matrix_to_zyz(&m);
        // φ and ψ separately are determined to ~ε / sin θ only (their
        // combination, what the matrix depends on, to ε).
        let tol = 8.0 * f64::EPSILON * (1.0 + 1.0 / theta.sin());
        assert!((a[1] - theta).abs() < 1e-14);
        let comb = if theta < FRAC_PI_2 {
            a[0] + a[2] - phi - psi
        } else {
            a[0] - a[2] - phi + psi
        };
        assert!(so3::wrap_angle(comb).abs() < 1e-14);
        assert!(
            so3::wrap_angle(a[0] - phi).abs() < tol,
            "φ {phi} vs {}",
            a[0]
        );
        assert!(
            so3::wrap_angle(a[2] - psi).abs() < tol,
            "ψ {psi} vs {}",
            a[2]
        );
        // And matrix → angles → matrix for random rotations.
        let rot = random_rotation(&mut r);
        let b = so3::matrix_to_zyz(&rot);
        assert!((so3::zyz_to_matrix(b[0], b[1], b[2]) - rot).amax() < 4e-15);
        assert!((0.0..=PI).contains(&b[1]));
    }
}

#[test]
fn zyz_gimbal_choice() {
    for (phi, psi) in [(0.3, 0.5), (-2.0, 2.5), (3.0, 1.0)] {
        // θ = 0: R = Rz(φ + ψ); the choice is ψ = 0.
        let a = so3::matrix_to_zyz(&so3::zyz_to_matrix(phi, 0.0, psi));
        assert_eq!((a[1], a[2]), (0.0, 0.0));
        assert!((a[0] - so3::wrap_angle(phi + psi)).abs() < 1e-15);
        // θ = π: R = Rz(φ − ψ) Ry(π).
        let a = so3::matrix_to_zyz(&so3::zyz_to_matrix(phi, PI, psi));
        assert_eq!((a[1], a[2]), (PI, 0.0));
        assert!(so3::wrap_angle(a[0] - (phi - psi)).abs() < 1e-15);
        let m = so3::zyz_to_matrix(phi, PI, psi);
        assert!((so3::zyz_to_matrix(a[0], a[1], a[2]) - m).amax() < 1e-15);
    }
}

#[test]
fn zyz_rate_matrix_maps_rates_to_angular_velocity() {
    // [ω]× = Ṙ Rᵀ by central differences along a random rate.
    let mut r = rng(8);
    for _ in 0..200 {
        let a = Vector3::new(
            r.random_range(-PI..PI),
            r.random_range(0.1..PI - 0.1),
            r.random_range(-PI..PI),
        );
        let rates = random_unit(&mut r);
        let h = 1e-6;
        let (p, m) = (a + rates * h, a - rates * h);
        let rdot = (so3::zyz_to_matrix(p[0], p[1], p[2]) - so3::zyz_to_matrix(m[0], m[1], m[2]))
            / (2.0 * h);
        let w = so3::vee(&(rdot * so3::zyz_to_matrix(a[0], a[1], a[2]).transpose()));
        let t = so3::zyz_rate_matrix(a[0], a[1]);
        assert!((t * rates - w).norm() < 1e-9);
        let ti = so3::zyz_rate_matrix_inverse(a[0], a[1]).unwrap();
        assert!((ti * t - Matrix3::identity()).amax() < 1e-13);
        assert!((t.determinant() + a[1].sin()).abs() < 1e-14);
    }
    assert!(so3::zyz_rate_matrix_inverse(0.3, 0.0).is_none());
    assert!(so3::zyz_rate_matrix_inverse(0.3, PI).is_none());
}

#[test]
fn analytic_jacobian_matches_finite_differences() {
    let robot = ur5e();
    let mut r = rng(9);
    let mut checked = 0;
    while checked < 50 {
        let q = random_q(&robot, &mut r);
        let (pose, j) = robot.fk_jacobian(&q);
        let zyz = so3::matrix_to_zyz(&pose.rotation);
        if zyz[1].sin() < 0.2 {
            continue;
        }
        let jr = ik::analytic_jacobian(&j, &zyz).unwrap();
        let h = 1e-6;
        for c in 0..6 {
            let mut dq = JointVector::<6>::zeros();
            dq[c] = h;
            let (tp, tm) = (robot.fk(&(q + dq)), robot.fk(&(q - dq)));
            let (ap, am) = (
                so3::matrix_to_zyz(&tp.rotation),
                so3::matrix_to_zyz(&tm.rotation),
            );
            let dp = (tp.translation - tm.translation) / (2.0 * h);
            let da = Vector3::new(
                so3::wrap_angle(ap[0] - am[0]),
                ap[1] - am[1],
                so3::wrap_angle(ap[2] - am[2]),
            ) / (2.0 * h);
            for row in 0..3 {
                assert!((jr[(row, c)] - dp[row]).abs() < 1e-8);
                assert!(
                    (jr[(3 + row, c)] - da[row]).abs() < 1e-7,
                    "row {row} col {c}"
                );
            }
        }
        checked += 1;
    }
}

#[test]
fn wrap_angle_range() {
    assert_eq!(so3::wrap_angle(PI), PI);
    assert_eq!(so3::wrap_angle(-PI), PI);
    assert_eq!(so3::wrap_angle(0.5), 0.5);
    let mut r = rng(10);
    for _ in 0..1000 {
        let x = r.random_range(-50.0..50.0);
        let w = so3::wrap_angle(x);
        assert!(w > -PI && w <= PI);
        let k = (x - w) / (2.0 * PI);
        assert!((k - k.round()).abs() < 1e-12);
    }
}

#[test]
fn orthonormalize_projects_nearby_matrices() {
    let mut r = rng(11);
    for _ in 0..100 {
        let rot = random_rotation(&mut r);
        let noise = Matrix3::from_fn(|_, _| r.random_range(-1e-7..1e-7));
        let fixed = so3::orthonormalize(&(rot + noise)).unwrap();
        let (dev, det) = so3::orthonormality_error(&fixed);
        assert!(dev < 1e-15 && (det - 1.0).abs() < 1e-15);
        assert!((fixed - rot).amax() < 1e-6);
    }
    assert!(so3::orthonormalize(&Matrix3::zeros()).is_none());
}

// ---------------------------------------------------------------------------
// Pseudo-inverses

#[test]
fn moore_penrose_matches_nalgebra_svd() {
    let mut r = rng(12);
    let mp = PseudoInverse::MoorePenrose { rcond: 1e-10 };
    for _ in 0..50 {
        let j6 = SMatrix::<f64, 6, 6>::from_fn(|_, _| r.random_range(-1.0..1.0));
        let expect = j6.pseudo_inverse(1e-12).unwrap();
        assert!((mp.matrix(&j6) - expect).amax() < 1e-9 * expect.amax().max(1.0));
        let j7 = SMatrix::<f64, 6, 7>::from_fn(|_, _| r.random_range(-1.0..1.0));
        let expect = j7.pseudo_inverse(1e-12).unwrap();
        assert!((mp.matrix(&j7) - expect).amax() < 1e-10 * expect.amax().max(1.0));
        // Rank 2 in a 6×3: the cut-off must drop the null singular value.
        let a = SMatrix::<f64, 6, 2>::from_fn(|_, _| r.random_range(-1.0..1.0));
        let b = SMatrix::<f64, 2, 3>::from_fn(|_, _| r.random_range(-1.0..1.0));
        let j3 = a * b;
        let expect = j3.pseudo_inverse(1e-10).unwrap();
        let got = mp.matrix(&j3);
        assert!((got - expect).amax() < 1e-8 * expect.amax().max(1.0));
        // Penrose conditions.
        assert!((j3 * got * j3 - j3).amax() < 1e-12);
        assert!((got * j3 * got - got).amax() < 1e-8 * got.amax().max(1.0));
    }
    // All zeros: J⁺ = 0.
    assert_eq!(
        mp.matrix(&Jacobian::<3>::zeros()),
        SMatrix::<f64, 3, 6>::zeros()
    );
}

#[test]
fn damped_least_squares_matches_its_formula() {
    // Δq = argmin ‖J Δq − e‖² + λ² ‖Δq‖² solves the normal equations
    // (JᵀJ + λ² I) Δq = Jᵀ e; check the residual (the N×N inverse itself has
    // condition ~1/λ² and would be the less accurate side of a comparison).
    let mut r = rng(13);
    for lambda in [1e-3, 0.1, 1.0] {
        let dls = PseudoInverse::DampedLeastSquares { lambda };
        for _ in 0..20 {
            let j = SMatrix::<f64, 6, 7>::from_fn(|_, _| r.random_range(-1.0..1.0));
            let e = Vector6::from_fn(|_, _| r.random_range(-1.0..1.0));
            let dq = dls.apply(&j, &e);
            let lhs = (j.transpose() * j + SMatrix::<f64, 7, 7>::identity() * lambda * lambda) * dq;
            assert!((lhs - j.transpose() * e).amax() < 1e-13, "λ = {lambda}");
            // The push-through form via nalgebra's general inverse.
            let expect = j.transpose()
                * (j * j.transpose() + SMatrix::<f64, 6, 6>::identity() * lambda * lambda)
                    .try_inverse()
                    .unwrap();
            assert!((dls.matrix(&j) - expect).amax() < 1e-12 * expect.amax().max(1.0));
            // N < 6: J Jᵀ is singular, the damping keeps the 6×6 solve definite.
            let j2 = SMatrix::<f64, 6, 2>::from_fn(|_, _| r.random_range(-1.0..1.0));
            let dq = dls.apply(&j2, &e);
            let lhs = (j2.transpose() * j2 + nalgebra::Matrix2::identity() * lambda * lambda) * dq;
            assert!((lhs - j2.transpose() * e).amax() < 1e-13);
        }
    }
}

// ---------------------------------------------------------------------------
// Closed-form 2R

fn planar2r_lengths(robot: &GenericRobot<2>) -> (f64, f64) {
    let m = robot.model();
    let l1 = m.joints[1].origin.translation.norm();
    let l2 = robot.tip().offset.translation.norm();
    assert!(l1 > 0.0 && l2 > 0.0);
    (l1, l2)
}

#[test]
fn planar_2r_both_solutions_reproduce_targets() {
    let robot = planar2r();
    let (l1, l2) = planar2r_lengths(&robot);
    let mut r = rng(14);
    for _ in 0..2000 {
        // A random reachable target: FK of a random configuration.
        let q = random_q(&robot, &mut r);
        let t = robot.fk(&q).translation;
        let s = ik::planar_2r(l1, l2, t.x, t.y).unwrap();
        for (name, sol) in [("righty", s.righty), ("lefty", s.lefty)] {
            let p = robot.fk(&JointVector::<2>::from(sol)).translation;
            assert!(
                (p - t).norm() < 1e-12,
                "{name} {sol:?} reaches {p:?}, target {t:?}"
            );
            assert!(sol[0] > -PI && sol[0] <= PI);
        }
        assert!((0.0..=PI).contains(&s.righty[1]));
        assert!((-PI..=0.0).contains(&s.lefty[1]));
        // One of the two is the configuration the target came from.
        let d =
            |a: [f64; 2]| so3::wrap_angle(a[0] - q[0]).abs() + so3::wrap_angle(a[1] - q[1]).abs();
        assert!(d(s.righty).min(d(s.lefty)) < 1e-6);
        // The lecture's α (law of cosines) agrees, away from the boundary.
        let rr = t.x.hypot(t.y);
        if rr > (l1 - l2).abs() + 1e-3 && rr < l1 + l2 - 1e-3 {
            let alpha = ((l1 * l1 + rr * rr - l2 * l2) / (2.0 * l1 * rr)).acos();
            let beta = ((l1 * l1 + l2 * l2 - rr * rr) / (2.0 * l1 * l2)).acos();
            let gamma = t.y.atan2(t.x);
            assert!(so3::wrap_angle(s.righty[0] - (gamma - alpha)).abs() < 1e-9);
            assert!(so3::wrap_angle(s.lefty[0] - (gamma + alpha)).abs() < 1e-9);
            assert!((s.righty[1] - (PI - beta)).abs() < 1e-12);
            assert!((s.lefty[1] - (-PI + beta)).abs() < 1e-12);
        }
    }
}

#[test]
fn planar_2r_righty_is_positive_theta2_in_the_fk_convention() {
    // The lecture's formulas, checked on the textbook case L1 = L2 = 1,
    // target (1, 1): righty has the elbow at (1, 0), lefty at (0, 1).
    let s = ik::planar_2r(1.0, 1.0, 1.0, 1.0).unwrap();
    assert!(s.righty[0].abs() < 1e-15 && (s.righty[1] - FRAC_PI_2).abs() < 1e-15);
    assert!((s.lefty[0] - FRAC_PI_2).abs() < 1e-15 && (s.lefty[1] + FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn planar_2r_unreachable_and_invalid() {
    let robot = planar2r();
    let (l1, l2) = planar2r_lengths(&robot);
    assert_ne!(l1, l2, "the bundled arm has an inner hole");
    let far = ik::planar_2r(l1, l2, l1 + l2 + 1e-6, 0.0);
    assert!(matches!(far, Err(IkError::Unreachable { .. })), "{far:?}");
    let inner = (l1 - l2).abs();
    let near = ik::planar_2r(l1, l2, 0.0, inner * 0.5);
    match near {
        Err(IkError::Unreachable {
            distance,
            min_reach,
            max_reach,
        }) => {
            assert!((distance - inner * 0.5).abs() < 1e-15);
            assert!((min_reach - inner).abs() < 1e-15 && (max_reach - (l1 + l2)).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        ik::planar_2r(l1, l2, 0.0, 0.0),
        Err(IkError::Unreachable { .. })
    ));
    assert!(matches!(
        ik::planar_2r(l1, l2, f64::NAN, 0.0),
        Err(IkError::NonFiniteTarget)
    ));
    assert!(matches!(
        ik::planar_2r(l1, l2, 0.5, f64::INFINITY),
        Err(IkError::NonFiniteTarget)
    ));
    for (a, b) in [
        (0.0, 1.0),
        (-1.0, 1.0),
        (1.0, f64::NAN),
        (f64::INFINITY, 1.0),
    ] {
        assert!(matches!(
            ik::planar_2r(a, b, 0.5, 0.5),
            Err(IkError::InvalidParameter { .. })
        ));
    }
}

#[test]
fn planar_2r_boundary_cases() {
    let robot = planar2r();
    let (l1, l2) = planar2r_lengths(&robot);
    let mut r = rng(15);
    for _ in 0..100 {
        let g = r.random_range(-PI..PI);
        let (c, s) = (g.cos(), g.sin());
        // Fully stretched: both [γ, 0].
        let st = ik::planar_2r(l1, l2, (l1 + l2) * c, (l1 + l2) * s).unwrap();
        for sol in [st.righty, st.lefty] {
            assert!(so3::wrap_angle(sol[0] - g).abs() < 1e-7, "{sol:?} vs γ {g}");
            assert!(sol[1].abs() < 1e-7);
            let p = robot.fk(&JointVector::<2>::from(sol)).translation;
            assert!((p.x - (l1 + l2) * c).abs() < 1e-12 && (p.y - (l1 + l2) * s).abs() < 1e-12);
        }
        // A hair outside (rounding) is the same answer, not an error.
        let out = ik::planar_2r(l1, l2, (l1 + l2) * (1.0 + 1e-14) * c, (l1 + l2) * s).unwrap();
        assert!(out.righty[1].abs() < 1e-6);
        // Folded (L1 > L2 here): θ2 = ±π, θ1 = γ.
        let inner = (l1 - l2).abs();
        let fo = ik::planar_2r(l1, l2, inner * c, inner * s).unwrap();
        assert!((fo.righty[1] - PI).abs() < 1e-7 && (fo.lefty[1] + PI).abs() < 1e-7);
        for sol in [fo.righty, fo.lefty] {
            assert!(so3::wrap_angle(sol[0] - g).abs() < 1e-7);
            let p = robot.fk(&JointVector::<2>::from(sol)).translation;
            assert!((p.x - inner * c).abs() < 1e-12 && (p.y - inner * s).abs() < 1e-12);
        }
        // Folded with L1 < L2: link 1 points away from the target.
        let fo = ik::planar_2r(l2, l1, inner * c, inner * s).unwrap();
        assert!(so3::wrap_angle(fo.righty[0] - (g + PI)).abs() < 1e-7);
        // γ − π and γ + π, wrapped: the same angle up to rounding.
        assert!(so3::wrap_angle(fo.righty[0] - fo.lefty[0]).abs() < 1e-15);
    }
    // Target at the origin with L1 = L2: θ1 = 0, θ2 = ±π, for ±0 alike.
    for (x, y) in [(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0)] {
        let s = ik::planar_2r(0.7, 0.7, x, y).unwrap();
        assert_eq!(s.righty, [0.0, PI]);
        assert_eq!(s.lefty, [0.0, -PI]);
    }
}

// ---------------------------------------------------------------------------
// Newton-Raphson

#[test]
fn lecture_example_converges_with_both_orientation_errors() {
    let robot = ur5e();
    let target = lecture_target();
    let q0 = lecture_q0();
    for orientation in [OrientationError::Zyz, OrientationError::So3] {
        let nr = NewtonRaphson::plain(orientation);
        assert_eq!(nr.kappa, 0.1);
        let t0 = Instant::now();
        let s = nr.solve(&robot, &target, &q0).unwrap();
        let us = t0.elapsed().as_secs_f64() * 1e6;
        println!(
            "lecture example, {orientation:?}, κ = 0.1, Moore-Penrose: converged {} in {} iterations \
             ({us:.0} µs; pos {:.1e} m, rot {:.1e} rad, singular iterations {}), q = {:?}",
            s.converged,
            s.iterations,
            s.position_error,
            s.orientation_error,
            s.singular_iterations,
            s.q.as_slice()
        );
        assert!(s.converged);
        let (p, rot) = pose_distance(&robot.fk(&s.q), &target);
        assert!(p <= 1e-6 && rot <= 1e-6, "{p} {rot}");
        assert!((p - s.position_error).abs() < 1e-12);
        // κ = 0.1 shrinks the error by ~10 % per step: about 130 steps to 1e-6.
        assert!(s.iterations > 100 && s.iterations < 400, "{}", s.iterations);
        // The seed's orientation has sin θ = 0 (tool z along −z): the ZYZ run
        // must have met and reported the singularity.
        if orientation == OrientationError::Zyz {
            assert!(s.hit_singularity());
        } else {
            assert_eq!(s.singular_iterations, 0);
        }

        // The same with the limits kept (2π shifts only): same task-space
        // path, joint values inside the limits.
        let kept = NewtonRaphson {
            joint_limits: JointLimits::Clamp,
            ..nr
        }
        .solve(&robot, &target, &q0)
        .unwrap();
        println!(
            "  with limits kept: converged {} in {} iterations",
            kept.converged, kept.iterations
        );
        assert!(kept.converged && within_limits(&robot, &kept.q));

        // Damped least squares and full steps converge too.
        for pinv in [
            PseudoInverse::DampedLeastSquares { lambda: 1e-2 },
            PseudoInverse::default(),
        ] {
            for kappa in [0.1, 1.0] {
                let s = NewtonRaphson {
                    pseudo_inverse: pinv,
                    kappa,
                    ..nr
                }
                .solve(&robot, &target, &q0)
                .unwrap();
                println!(
                    "  {pinv:?}, κ = {kappa}: converged {} in {} iterations",
                    s.converged, s.iterations
                );
                assert!(s.converged);
            }
        }
    }
    let lm = LevenbergMarquardt::default()
        .solve(&robot, &target, &q0)
        .unwrap();
    println!(
        "lecture example, Levenberg-Marquardt: converged {} in {} iterations, {} restarts",
        lm.converged, lm.iterations, lm.restarts
    );
    assert!(lm.converged && within_limits(&robot, &lm.q));
}

/// Newton-Raphson on a 6-DoF arm from seeds near a solution: both errors,
/// both pseudo-inverses.
#[test]
fn newton_raphson_converges_from_nearby_seeds() {
    let robot = ur5e();
    let mut r = rng(16);
    for orientation in [OrientationError::Zyz, OrientationError::So3] {
        for pinv in [
            PseudoInverse::default(),
            PseudoInverse::DampedLeastSquares { lambda: 1e-3 },
        ] {
            let nr = NewtonRaphson {
                orientation,
                pseudo_inverse: pinv,
                max_iterations: 200,
                ..NewtonRaphson::default()
            };
            let mut converged = 0;
            let mut iterations = 0;
            let n = 200;
            for _ in 0..n {
                let qt = random_q(&robot, &mut r);
                let target = robot.fk(&qt);
                let seed = qt + JointVector::<6>::from_fn(|_, _| r.random_range(-0.2..0.2));
                let s = nr.solve(&robot, &target, &seed).unwrap();
                if s.converged {
                    let (p, rot) = pose_distance(&robot.fk(&s.q), &target);
                    assert!(p <= 1e-6 && rot <= 1e-6);
                    converged += 1;
                    iterations += s.iterations;
                }
            }
            println!(
                "NR {orientation:?} {pinv:?}: {converged}/{n} converged, mean {:.1} iterations",
                iterations as f64 / converged as f64
            );
            assert!(converged >= n * 98 / 100, "{converged}/{n}");
        }
    }
}

#[test]
fn newton_raphson_zyz_switches_at_a_singular_target() {
    // Tool z pointing straight down (θ = π) is the ZYZ singularity.
    let robot = ur5e();
    let mut r = rng(17);
    let mut hits = 0;
    for _ in 0..20 {
        let qt = random_q(&robot, &mut r);
        let mut target = robot.fk(&qt);
        target.rotation = so3::zyz_to_matrix(r.random_range(-PI..PI), PI, 0.0);
        let seed = LevenbergMarquardt::default()
            .solve(&robot, &target, &qt)
            .unwrap();
        if !seed.converged {
            continue; // the position may not admit that orientation
        }
        let start = seed.q + JointVector::<6>::from_fn(|_, _| r.random_range(-0.1..0.1));
        let nr = NewtonRaphson {
            orientation: OrientationError::Zyz,
            ..NewtonRaphson::default()
        };
        let s = nr.solve(&robot, &target, &start).unwrap();
        assert!(s.converged, "{s:?}");
        assert!(s.hit_singularity());
        assert!(s.q.iter().all(|x| x.is_finite()));
        hits += 1;
    }
    assert!(hits >= 10);
}

// ---------------------------------------------------------------------------
// Levenberg-Marquardt

struct Stats {
    success: f64,
    mean_iterations: f64,
    mean_restarts: f64,
    median_us: f64,
}

fn success_rate<const N: usize>(robot: &GenericRobot<N>, n: usize, seed: u64) -> Stats {
    let lm = LevenbergMarquardt::default();
    let mut r = rng(seed);
    let (mut ok, mut iterations, mut restarts) = (0, 0, 0);
    let mut times = Vec::with_capacity(n);
    for _ in 0..n {
        let qt = random_q(robot, &mut r);
        let target = robot.fk(&qt);
        let seed = random_q(robot, &mut r);
        let t0 = Instant::now();
        let s = lm.solve(robot, &target, &seed).unwrap();
        times.push(t0.elapsed().as_secs_f64() * 1e6);
        iterations += s.iterations;
        restarts += s.restarts;
        if s.converged {
            // Verified independently: FK of the answer, and the limits.
            let (p, rot) = pose_distance(&robot.fk(&s.q), &target);
            assert!(
                p <= 1e-6 && rot <= 1e-6,
                "claimed convergence: {p} m {rot} rad"
            );
            assert!(within_limits(robot, &s.q), "{:?}", s.q);
            ok += 1;
        }
    }
    times.sort_by(f64::total_cmp);
    Stats {
        success: ok as f64 / n as f64,
        mean_iterations: iterations as f64 / n as f64,
        mean_restarts: restarts as f64 / n as f64,
        median_us: times[n / 2],
    }
}

fn report(name: &str, s: &Stats) {
    println!(
        "LM {name}: success {:.2} %, mean {:.1} iterations, mean {:.2} restarts, median {:.1} µs/solve{}",
        100.0 * s.success,
        s.mean_iterations,
        s.mean_restarts,
        s.median_us,
        if cfg!(debug_assertions) {
            " (debug build)"
        } else {
            ""
        }
    );
}

#[test]
fn levenberg_marquardt_success_rate_ur5e() {
    let s = success_rate(&ur5e(), 2000, 100);
    report("ur5e", &s);
    assert!(s.success >= 0.999);
}

#[test]
fn levenberg_marquardt_success_rate_panda() {
    let s = success_rate(&panda(), 2000, 101);
    report("panda (7-DoF)", &s);
    assert!(s.success >= 0.999);
}

#[test]
fn levenberg_marquardt_success_rate_vendor_style_ur5e() {
    // Vendor-shaped joint origins (rpy everywhere, 10-digit π/2, a world root).
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/vendor_ur5e.urdf"
    );
    let robot = GenericRobot::<6>::new(Model::from_urdf_file(path).unwrap(), None).unwrap();
    let s = success_rate(&robot, 2000, 102);
    report("vendor-style ur5e", &s);
    assert!(s.success >= 0.999);
}

#[test]
fn levenberg_marquardt_on_an_underactuated_arm() {
    // N = 2 < 6: J Jᵀ is singular, the damping keeps the 6×6 solve definite.
    let robot = planar2r();
    let mut r = rng(18);
    for _ in 0..200 {
        let target = robot.fk(&random_q(&robot, &mut r));
        let s = ik::solve(&robot, &target, &random_q(&robot, &mut r)).unwrap();
        assert!(s.converged, "{s:?}");
    }
}

#[test]
fn levenberg_marquardt_handles_continuous_joints() {
    let urdf = r#"<robot name="cont">
      <link name="base"/><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="continuous"><parent link="base"/><child link="a"/>
        <axis xyz="0 0 1"/></joint>
      <joint name="j2" type="continuous"><parent link="a"/><child link="b"/>
        <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/></joint>
      <joint name="j3" type="prismatic"><parent link="b"/><child link="c"/>
        <origin xyz="0.2 0 0"/><axis xyz="1 0 0"/>
        <limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
    </robot>"#;
    let robot =
        GenericRobot::<3>::new(Model::from_urdf_str(urdf, "<cont>").unwrap(), None).unwrap();
    let mut r = rng(19);
    let lm = LevenbergMarquardt {
        tolerances: Tolerances {
            position: 1e-9,
            orientation: 1e-9,
        },
        ..LevenbergMarquardt::default()
    };
    for _ in 0..200 {
        let qt = random_q(&robot, &mut r);
        let target = robot.fk(&qt);
        let s = lm
            .solve(&robot, &target, &random_q(&robot, &mut r))
            .unwrap();
        assert!(s.converged, "{s:?}");
        assert!((0.0..=0.5).contains(&s.q[2]));
        let (p, rot) = pose_distance(&robot.fk(&s.q), &target);
        assert!(p <= 1e-9 && rot <= 1e-8);
    }
}

#[test]
fn levenberg_marquardt_is_deterministic_and_reports_failure() {
    let robot = ur5e();
    let mut r = rng(20);
    let target = robot.fk(&random_q(&robot, &mut r));
    let seed = random_q(&robot, &mut r);
    let lm = LevenbergMarquardt::default();
    assert_eq!(
        lm.solve(&robot, &target, &seed).unwrap(),
        lm.solve(&robot, &target, &seed).unwrap()
    );
    // Out of reach: not converged, best effort returned, restarts used up.
    let far = RigidTransform {
        rotation: Matrix3::identity(),
        translation: Vector3::new(5.0, 0.0, 0.0),
    };
    let lm = LevenbergMarquardt {
        max_restarts: 5,
        ..LevenbergMarquardt::default()
    };
    let s = lm.solve(&robot, &far, &seed).unwrap();
    assert!(!s.converged);
    assert_eq!(s.restarts, 5);
    assert!(s.position_error > 3.0 && s.position_error < 5.0);
    assert!(s.q.iter().all(|x| x.is_finite()) && within_limits(&robot, &s.q));
    let (p, _) = pose_distance(&robot.fk(&s.q), &far);
    assert!((p - s.position_error).abs() < 1e-12);
}

#[test]
fn solvers_do_not_allocate() {
    let robot = panda();
    let mut r = rng(21);
    let targets: Vec<_> = (0..50)
        .map(|_| {
            (
                robot.fk(&random_q(&robot, &mut r)),
                random_q(&robot, &mut r),
            )
        })
        .collect();
    let lm = LevenbergMarquardt::default();
    let nr_zyz = NewtonRaphson {
        orientation: OrientationError::Zyz,
        ..NewtonRaphson::default()
    };
    let nr_dls = NewtonRaphson {
        pseudo_inverse: PseudoInverse::DampedLeastSquares { lambda: 0.05 },
        ..NewtonRaphson::default()
    };
    let before = allocations();
    let mut total_iterations = 0;
    for (target, seed) in &targets {
        total_iterations += lm.solve(&robot, target, seed).unwrap().iterations;
        total_iterations += nr_zyz.solve(&robot, target, seed).unwrap().iterations;
        total_iterations += nr_dls.solve(&robot, target, seed).unwrap().iterations;
    }
    let after = allocations();
    assert!(total_iterations > 1000);
    assert_eq!(
        after - before,
        0,
        "allocations during {total_iterations} iterations"
    );
}

// ---------------------------------------------------------------------------
// Input validation

/// A 1-DoF robot whose FK can be made to misbehave, and whose limits are
/// whatever the test says.
struct Odd {
    lower: f64,
    upper: f64,
    nan_fk: bool,
}

impl Kinematics<1> for Odd {
    fn joint_names(&self) -> [&str; 1] {
        ["j"]
    }
    fn q_min(&self) -> JointVector<1> {
        JointVector::from([self.lower])
    }
    fn q_max(&self) -> JointVector<1> {
        JointVector::from([self.upper])
    }
    fn fk(&self, q: &JointVector<1>) -> RigidTransform {
        let mut t = RigidTransform {
            rotation: axis_angle(&Vector3::z(), q[0]),
            translation: Vector3::new(q[0].cos(), q[0].sin(), 0.0),
        };
        if self.nan_fk {
            t.translation.x = f64::NAN;
        }
        t
    }
    fn jacobian(&self, q: &JointVector<1>) -> Jacobian<1> {
        Jacobian::<1>::from_column_slice(&[-q[0].sin(), q[0].cos(), 0.0, 0.0, 0.0, 1.0])
    }
}

fn all_solvers() -> (LevenbergMarquardt, NewtonRaphson, NewtonRaphson) {
    (
        LevenbergMarquardt::default(),
        NewtonRaphson::default(),
        NewtonRaphson::plain(OrientationError::Zyz),
    )
}

fn check_all<F: Fn(Result<ik::IkSolution<1>, IkError>)>(
    robot: &Odd,
    target: &RigidTransform,
    seed: f64,
    check: F,
) {
    let (lm, nr, nrz) = all_solvers();
    let q = JointVector::from([seed]);
    check(lm.solve(robot, target, &q));
    check(nr.solve(robot, target, &q));
    check(nrz.solve(robot, target, &q));
}

fn good() -> Odd {
    Odd {
        lower: -3.0,
        upper: 3.0,
        nan_fk: false,
    }
}

#[test]
fn invalid_targets_are_errors() {
    let robot = good();
    let ok = robot.fk(&JointVector::from([0.5]));
    let mut t = ok;
    t.translation.y = f64::NAN;
    check_all(&robot, &t, 0.0, |r| {
        assert!(matches!(r, Err(IkError::NonFiniteTarget)))
    });
    let mut t = ok;
    t.rotation[(1, 1)] = f64::INFINITY;
    check_all(&robot, &t, 0.0, |r| {
        assert!(matches!(r, Err(IkError::NonFiniteTarget)))
    });
    // Scaled: not orthonormal.
    let mut t = ok;
    t.rotation *= 1.01;
    check_all(&robot, &t, 0.0, |r| {
        assert!(matches!(r, Err(IkError::NotARotation { .. })), "{r:?}")
    });
    // A reflection is orthonormal but not a rotation.
    let mut t = ok;
    t.rotation.column_mut(2).neg_mut();
    check_all(&robot, &t, 0.0, |r| match r {
        Err(IkError::NotARotation { determinant, .. }) => {
            assert!((determinant + 1.0).abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    });
    // Within 1e-6 of orthonormal: accepted, projected, solved.
    let mut t = ok;
    t.rotation[(0, 1)] += 5e-7;
    check_all(&robot, &t, 0.0, |r| assert!(r.unwrap().converged));
    let mut t = ok;
    t.rotation[(0, 1)] += 2e-6;
    check_all(&robot, &t, 0.0, |r| {
        assert!(matches!(r, Err(IkError::NotARotation { .. })))
    });
}

#[test]
fn invalid_seeds_limits_and_kinematics_are_errors() {
    let robot = good();
    let target = robot.fk(&JointVector::from([0.5]));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        check_all(&robot, &target, bad, |r| {
            assert!(
                matches!(r, Err(IkError::NonFiniteSeed { joint: 0, .. })),
                "{r:?}"
            )
        });
    }
    // A seed outside the limits is clamped, and says so.
    check_all(&robot, &target, 10.0, |r| {
        let s = r.unwrap();
        assert!(s.seed_clamped && s.converged);
    });
    check_all(&robot, &target, 0.1, |r| assert!(!r.unwrap().seed_clamped));
    for (lower, upper) in [(1.0, -1.0), (f64::NAN, 1.0), (0.0, f64::NAN)] {
        let robot = Odd {
            lower,
            upper,
            nan_fk: false,
        };
        check_all(&robot, &target, 0.0, |r| {
            assert!(
                matches!(r, Err(IkError::InvalidLimits { joint: 0, .. })),
                "{r:?}"
            )
        });
    }
    let robot = Odd {
        nan_fk: true,
        ..good()
    };
    check_all(&robot, &target, 0.0, |r| {
        assert!(
            matches!(r, Err(IkError::NonFiniteKinematics { iteration: 0 })),
            "{r:?}"
        )
    });
}

#[test]
fn invalid_parameters_are_errors() {
    let robot = good();
    let target = robot.fk(&JointVector::from([0.5]));
    let q = JointVector::from([0.0]);
    let is_param = |r: Result<ik::IkSolution<1>, IkError>, name: &str| match r {
        Err(IkError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
        other => panic!("{name}: {other:?}"),
    };
    let nr = NewtonRaphson::default();
    for kappa in [0.0, -1.0, 3.0, f64::NAN] {
        is_param(
            NewtonRaphson { kappa, ..nr }.solve(&robot, &target, &q),
            "kappa",
        );
    }
    for lambda in [0.0, -1.0, f64::INFINITY] {
        let pinv = PseudoInverse::DampedLeastSquares { lambda };
        is_param(
            NewtonRaphson {
                pseudo_inverse: pinv,
                ..nr
            }
            .solve(&robot, &target, &q),
            "lambda",
        );
    }
    let pinv = PseudoInverse::MoorePenrose { rcond: -1.0 };
    is_param(
        NewtonRaphson {
            pseudo_inverse: pinv,
            ..nr
        }
        .solve(&robot, &target, &q),
        "rcond",
    );
    is_param(
        NewtonRaphson {
            zyz_singularity: 1.0,
            ..nr
        }
        .solve(&robot, &target, &q),
        "zyz_singularity",
    );
    let bad_tol = Tolerances {
        position: f64::NAN,
        orientation: 1e-6,
    };
    is_param(
        NewtonRaphson {
            tolerances: bad_tol,
            ..nr
        }
        .solve(&robot, &target, &q),
        "tolerances.position",
    );
    let lm = LevenbergMarquardt::default();
    is_param(
        LevenbergMarquardt {
            tolerances: Tolerances {
                position: 1e-6,
                orientation: -1.0,
            },
            ..lm
        }
        .solve(&robot, &target, &q),
        "tolerances.orientation",
    );
    is_param(
        LevenbergMarquardt {
            error_damping: f64::NAN,
            ..lm
        }
        .solve(&robot, &target, &q),
        "error_damping",
    );
    is_param(
        LevenbergMarquardt {
            error_damping: 0.0,
            min_damping: 0.0,
            ..lm
        }
        .solve(&robot, &target, &q),
        "min_damping",
    );
}

#[test]
fn errors_display_their_cause() {
    let e = ik::planar_2r(1.0, 0.8, 3.0, 0.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "target at distance 3 is unreachable: reach is [0.19999999999999996, 1.8]"
    );
    let e = IkError::NonFiniteSeed {
        joint: 2,
        value: f64::NAN,
    };
    assert_eq!(e.to_string(), "seed value of joint 2 is not finite (NaN)");
}

#[test]
fn seed_outside_limits_is_shifted_by_two_pi_or_clamped() {
    // Panda joint 1 has limits ±2.8973: 3.2 is outside, 3.2 − 2π = −3.08 too,
    // so it is clamped; joint 6 has [−0.0175, 3.7525]: −1.0 + 2π = 5.28 is
    // outside, clamped; a UR5e elbow (±π) at 3.5 becomes 3.5 − 2π, the same
    // pose.
    let robot = ur5e();
    let mut r = rng(22);
    let qt = random_q(&robot, &mut r);
    let target = robot.fk(&qt);
    let mut seed = qt;
    seed[2] = 3.5;
    let nr = NewtonRaphson {
        max_iterations: 0,
        ..NewtonRaphson::default()
    };
    let s = nr.solve(&robot, &target, &seed).unwrap();
    assert!(s.seed_clamped);
    assert!((s.q[2] - (3.5 - 2.0 * PI)).abs() < 1e-15);
    let p = pose_distance(&robot.fk(&s.q), &robot.fk(&seed));
    assert!(p.0 < 1e-14 && p.1 < 1e-14, "{p:?}");

    let robot = panda();
    let mut seed = random_q(&robot, &mut r);
    seed[0] = 3.2;
    seed[5] = -1.0;
    let s = nr.solve(&robot, &robot.fk(&seed), &seed).unwrap();
    assert!(s.seed_clamped);
    assert_eq!(s.q[0], robot.q_max()[0]);
    assert_eq!(s.q[5], robot.q_min()[5]);
}
