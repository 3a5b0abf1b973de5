//! Property tests of the generic dynamics algorithms on random URDF robots
//! (chains and trees, 1..=8 DoF, see `symdyn_runtime::testing`), and closed
//! forms for a planar 2R arm and a prismatic joint.
//!
//! Every check compares against an independent computation: the Lagrangian
//! identities (`RNE = M q̈ + C q̇ + g`, `g = ∂U/∂q`, `Ṁ = C + Cᵀ`, the
//! Christoffel formula), energies summed over bodies, mass matrix and gravity
//! from Jacobians of the generic kinematics, and textbook closed forms.
//!
//! Tolerances: identities that hold exactly in real arithmetic are checked to
//! 1e-10 relative to the size of the terms (rounding is ~1e-14). Tolerances
//! against finite differences follow from the step size; each is derived
//! where it is used.

use std::f64::consts::PI;

use nalgebra::{Cholesky, DMatrix, Matrix3, SMatrix, Vector3};
use rand_chacha::ChaCha8Rng;
use symdyn_runtime::kinematics::{body_poses, fk_jacobian};
use symdyn_runtime::testing::{RandomRobotSpec, random_model, random_vector, rng};
use symdyn_runtime::{
    Dynamics, ForwardDynamicsError, GenericRobot, JointMatrix, JointVector, LinkFrame, Model,
    RigidTransform, christoffel, coriolis_matrix, crba, dispatch_dof, forward_dynamics,
    generalized_gravity, kinetic_energy, potential_energy, rnea, try_forward_dynamics,
};

/// Random states per robot.
const STATES: usize = 12;

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -9.81)
}

/// The random robots of every property test: chains and trees of each DoF
/// `1..=8`, three of each, all bodies with mass.
fn robots(seed: u64) -> Vec<Model> {
    let mut r = rng(seed);
    let mut out = Vec::new();
    for dof in 1..=8 {
        for _ in 0..3 {
            out.push(random_model(&mut r, &RandomRobotSpec::chain(dof)));
            out.push(random_model(&mut r, &RandomRobotSpec::tree(dof)));
        }
    }
    out
}

/// Robots whose leaf links have no `<inertial>`: some joints move no mass.
fn massless_leaf_robots(seed: u64) -> Vec<Model> {
    let mut r = rng(seed);
    let mut out = Vec::new();
    for dof in 1..=8 {
        for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
            let spec = RandomRobotSpec {
                massless_leaves: true,
                ..spec
            };
            out.push(random_model(&mut r, &spec));
        }
    }
    out
}

/// A random state: `q` in `[−π, π]`, `q̇` in `[−2, 2]`, `q̈` in `[−3, 3]`.
fn state<const N: usize>(r: &mut ChaCha8Rng) -> (JointVector<N>, JointVector<N>, JointVector<N>) {
    (
        random_vector(r, PI),
        random_vector(r, 2.0),
        random_vector(r, 3.0),
    )
}

/// Fourth-order central difference `f'(0) ≈ (f(−2h) − 8 f(−h) + 8 f(h) − f(2h)) / 12h`.
/// Truncation error `h⁴ |f⁽⁵⁾| / 30`; rounding error `≈ 1.5 ε |f| / h`.
fn derivative<const R: usize, const C: usize>(
    f: impl Fn(f64) -> SMatrix<f64, R, C>,
    h: f64,
) -> SMatrix<f64, R, C> {
    (f(-2.0 * h) - f(-h) * 8.0 + f(h) * 8.0 - f(2.0 * h)) / (12.0 * h)
}

/// Panics unless `‖a − b‖_max ≤ tol`, showing both.
fn assert_close<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    tol: f64,
    what: &str,
) {
    let err = (a - b).amax();
    assert!(
        err <= tol,
        "{what}: error {err:e} > tolerance {tol:e}\n left: {a}\nright: {b}"
    );
}

// ---------------------------------------------------------------------------
// RNE = M q̈ + C q̇ + g

fn rne_identity<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
    let g = gravity();
    for _ in 0..STATES {
        let (q, qd, qdd) = state::<N>(r);
        let tau = rnea(model, &g, &q, &qd, &qdd);
        let mqdd = crba(model, &q) * qdd;
        let cqd = coriolis_matrix(model, &q, &qd) * qd;
        let gq = generalized_gravity(model, &g, &q);
        let scale = mqdd.amax() + cqd.amax() + gq.amax();
        assert_close(
            &tau,
            &(mqdd + cqd + gq),
            1e-10 * scale,
            "RNE vs M q̈ + C q̇ + g",
        );
    }
}

#[test]
fn rne_equals_m_qdd_plus_c_qd_plus_g() {
    for model in robots(11).iter().chain(massless_leaf_robots(12).iter()) {
        dispatch_dof!(model.dof(), rne_identity::<N>(model, &mut rng(13)));
    }
}

// ---------------------------------------------------------------------------
// M symmetric positive definite

fn mass_matrix_spd<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
    for _ in 0..STATES {
        let (q, _, _) = state::<N>(r);
        let m = crba(model, &q);
        // CRBA writes both triangles from one number: symmetry is exact.
        assert_eq!(m, m.transpose(), "M is not symmetric");
        let eig = DMatrix::from_column_slice(N, N, m.as_slice()).symmetric_eigenvalues();
        let (lo, hi) = (eig.min(), eig.max());
        // Every body has mass and a definite rotational inertia, and the
        // joints of a tree are independent: λ_min is well above rounding.
        assert!(
            lo > 1e-10 * hi,
            "M not positive definite: λ ∈ [{lo:e}, {hi:e}]"
        );
        assert!(Cholesky::new(m).is_some(), "Cholesky of M fails");
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for model in &robots(21) {
        dispatch_dof!(model.dof(), mass_matrix_spd::<N>(model, &mut rng(22)));
    }
}

// ---------------------------------------------------------------------------
// g = ∂U/∂q

/// `Σ_b m_b |g| (1 + |c_b|)`: the size of `U` and of its derivatives in q
/// (each is a sum of `m_b gᵀ` times a lever arm or the com itself).
fn potential_scale<const N: usize>(model: &Model, g: &Vector3<f64>, q: &JointVector<N>) -> f64 {
    let poses = body_poses(model, q);
    model
        .joints
        .iter()
        .zip(poses.iter())
        .map(|(j, p)| j.inertia.mass * g.norm() * (1.0 + p.transform_point(&j.inertia.com).norm()))
        .sum()
}

fn gravity_gradient<const N: usize>(model: &Model, g: &Vector3<f64>, r: &mut ChaCha8Rng) {
    // U(q + t e_k) is a + b cos t + c sin t (revolute) or linear (prismatic),
    // so |∂⁵U/∂t⁵| ≤ scale, and with h = 1e-3 the truncation error is
    // ≤ 3e-14 scale; rounding adds 1.5 ε scale / h ≈ 3e-13 scale.
    // 1e-10 scale leaves a margin of 300.
    let h = 1e-3;
    for _ in 0..STATES {
        let (q, _, _) = state::<N>(r);
        let gq = generalized_gravity(model, g, &q);
        let fd = JointVector::<N>::from_fn(|k, _| {
            derivative(
                |t| {
                    let mut qt = q;
                    qt[k] += t;
                    SMatrix::<f64, 1, 1>::new(potential_energy(model, g, &qt))
                },
                h,
            )[0]
        });
        let tol = 1e-10 * potential_scale(model, g, &q);
        assert_close(&gq, &fd, tol, "g vs ∂U/∂q");
    }
}

#[test]
fn gravity_is_gradient_of_potential_energy() {
    for model in &robots(31) {
        dispatch_dof!(
            model.dof(),
            gravity_gradient::<N>(model, &gravity(), &mut rng(32))
        );
    }
    // A gravity vector off the z axis, so no component is special.
    let tilted = Vector3::new(1.5, -2.0, -9.0);
    for model in &robots(33) {
        dispatch_dof!(
            model.dof(),
            gravity_gradient::<N>(model, &tilted, &mut rng(34))
        );
    }
}

// ---------------------------------------------------------------------------
// Ṁ = C + Cᵀ

fn mdot_identity<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
    // Along the unit direction u = q̇/|q̇|, M(q + t u) is a sum of terms of
    // exponential type ≤ 2|u|₁ ≤ 2√8 < 6 (each joint angle enters twice, as
    // in cos²), so |∂⁵M/∂t⁵| ≤ 6⁵ max|M| ≈ 7800 max|M|. With h = 3e-4 the
    // truncation error is ≤ 2.1e-12 max|M| and rounding ≈ 1.5 ε/h ≈ 1.1e-12
    // max|M|; times |q̇| for Ṁ = |q̇| D_u M. Tolerance 1e-10 max|M| |q̇|.
    let h = 3e-4;
    for _ in 0..STATES {
        let (q, qd, _) = state::<N>(r);
        let speed = qd.norm();
        let u = qd / speed;
        let mdot = derivative(|t| crba(model, &(q + u * t)), h) * speed;
        let c = coriolis_matrix(model, &q, &qd);
        let tol = 1e-10 * crba(model, &q).amax() * speed;
        assert_close(&mdot, &(c + c.transpose()), tol, "Ṁ vs C + Cᵀ");
    }
}

#[test]
fn mdot_equals_c_plus_c_transpose() {
    for model in robots(41).iter().chain(massless_leaf_robots(42).iter()) {
        dispatch_dof!(model.dof(), mdot_identity::<N>(model, &mut rng(43)));
    }
}

// ---------------------------------------------------------------------------
// Christoffel symbols

fn christoffel_checks<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
    // M(q + t e_k) has exponential type ≤ 2 in t (cos², sin cos of q_k, or a
    // quadratic for a prismatic joint), so |∂⁵M/∂t⁵| ≤ 32 max|M|; with
    // h = 1e-3, truncation ≤ 1.1e-12 max|M| and rounding ≈ 3.3e-13 max|M|
    // per derivative. Γ combines three: tolerance 1e-10 max|M|.
    let h = 1e-3;
    for _ in 0..STATES {
        let (q, qd, _) = state::<N>(r);
        let gamma = christoffel(model, &q);
        let scale = crba(model, &q).amax();
        let dm: [JointMatrix<N>; N] = core::array::from_fn(|k| {
            derivative(
                |t| {
                    let mut qt = q;
                    qt[k] += t;
                    crba(model, &qt)
                },
                h,
            )
        });
        for i in 0..N {
            for j in 0..N {
                for k in 0..N {
                    // The algorithm does not symmetrise: this is a property
                    // of its B factor, true to rounding.
                    let asym = (gamma[i][j][k] - gamma[i][k][j]).abs();
                    assert!(
                        asym <= 1e-12 * scale,
                        "Γ[{i}][{j}][{k}] − Γ[{i}][{k}][{j}] = {asym:e} (scale {scale:e})"
                    );
                    let formula = 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]);
                    let err = (gamma[i][j][k] - formula).abs();
                    assert!(
                        err <= 1e-10 * scale,
                        "Γ[{i}][{j}][{k}] = {:e}, formula {formula:e}, error {err:e}",
                        gamma[i][j][k]
                    );
                }
            }
        }
        // C_ij = Σ_k Γ_ijk q̇_k.
        let c = coriolis_matrix(model, &q, &qd);
        let from_gamma =
            JointMatrix::<N>::from_fn(|i, j| (0..N).map(|k| gamma[i][j][k] * qd[k]).sum());
        assert_close(
            &c,
            &from_gamma,
            1e-12 * scale * qd.amax() * N as f64,
            "C vs Σ Γ q̇",
        );
    }
}

#[test]
fn christoffel_symbols_are_symmetric_and_match_their_definition() {
    for model in &robots(51) {
        dispatch_dof!(model.dof(), christoffel_checks::<N>(model, &mut rng(52)));
    }
}

// ---------------------------------------------------------------------------
// Forward dynamics inverts inverse dynamics

fn forward_inverts_inverse<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
    let g = gravity();
    for _ in 0..STATES {
        let (q, qd, qdd) = state::<N>(r);
        let tau = rnea(model, &g, &q, &qd, &qdd);
        let got = try_forward_dynamics(model, &g, &q, &qd, &tau).expect("M is definite");
        assert_eq!(got, forward_dynamics(model, &g, &q, &qd, &tau));
        // Forward error ≤ cond(M) × backward error, and the backward error of
        // RNE + Cholesky is a few ε relative to the torque terms.
        let m = crba(model, &q);
        let eig = DMatrix::from_column_slice(N, N, m.as_slice()).symmetric_eigenvalues();
        let cond = eig.max() / eig.min();
        let tol = 1e-13 * cond * (qdd.amax() + 1.0);
        assert_close(&got, &qdd, tol, "FD(q, q̇, RNE(q, q̇, q̈)) vs q̈");
    }
}

#[test]
fn forward_dynamics_inverts_rne() {
    for model in &robots(61) {
        dispatch_dof!(
            model.dof(),
            forward_inverts_inverse::<N>(model, &mut rng(62))
        );
    }
}

// ---------------------------------------------------------------------------
// Kinetic energy

fn kinetic_energy_quadratic_form<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
    for _ in 0..STATES {
        let (q, qd, _) = state::<N>(r);
        let t = kinetic_energy(model, &q, &qd);
        let from_m = 0.5 * qd.dot(&(crba(model, &q) * qd));
        assert!(t > 0.0);
        assert!(
            (t - from_m).abs() <= 1e-12 * t,
            "T = {t:e}, ½ q̇ᵀ M q̇ = {from_m:e}"
        );
    }
}

#[test]
fn kinetic_energy_equals_half_qd_m_qd() {
    for model in &robots(71) {
        dispatch_dof!(
            model.dof(),
            kinetic_energy_quadratic_form::<N>(model, &mut rng(72))
        );
    }
}

// ---------------------------------------------------------------------------
// M and g from body Jacobians of the generic kinematics (no spatial algebra)

/// `M = Σ_b m_b J_cᵀ J_c + J_ωᵀ (R I_c Rᵀ) J_ω` and `g = −Σ_b m_b J_cᵀ g`,
/// with `J_c`, `J_ω` the Jacobians of body `b`'s centre of mass from
/// [`fk_jacobian`] and `R I_c Rᵀ` its inertia in base axes.
fn from_jacobians<const N: usize>(
    model: &Model,
    g: &Vector3<f64>,
    q: &JointVector<N>,
) -> (JointMatrix<N>, JointVector<N>) {
    let poses = body_poses(model, q);
    let mut m = JointMatrix::<N>::zeros();
    let mut gq = JointVector::<N>::zeros();
    for (b, joint) in model.joints.iter().enumerate() {
        let inertia = &joint.inertia;
        let com = LinkFrame {
            link: format!("com of body {b}"),
            body: Some(b),
            offset: RigidTransform {
                rotation: Matrix3::identity(),
                translation: inertia.com,
            },
            is_leaf: false,
        };
        let (_, jac) = fk_jacobian(model, &com, q);
        let jc = jac.fixed_rows::<3>(0);
        let jw = jac.fixed_rows::<3>(3);
        let r = poses[b].rotation;
        let i_base = r * inertia.inertia * r.transpose();
        m += jc.transpose() * jc * inertia.mass + jw.transpose() * i_base * jw;
        gq -= jc.transpose() * g * inertia.mass;
    }
    (m, gq)
}

fn jacobian_cross_check<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
    let g = gravity();
    for _ in 0..STATES {
        let (q, _, _) = state::<N>(r);
        let (m_ref, g_ref) = from_jacobians(model, &g, &q);
        let m = crba(model, &q);
        assert_close(&m, &m_ref, 1e-12 * m_ref.amax(), "CRBA vs Σ Jᵀ I J");
        let gq = generalized_gravity(model, &g, &q);
        assert_close(
            &gq,
            &g_ref,
            1e-12 * potential_scale(model, &g, &q),
            "RNE g vs −Σ m J_cᵀ g",
        );
    }
}

#[test]
fn mass_matrix_and_gravity_match_jacobian_sums() {
    for model in robots(81).iter().chain(massless_leaf_robots(82).iter()) {
        dispatch_dof!(model.dof(), jacobian_cross_check::<N>(model, &mut rng(83)));
    }
}

// ---------------------------------------------------------------------------
// Singular M: joints that move no mass

/// Joints whose whole subtree has no mass and no rotational inertia.
fn massless_joints(model: &Model) -> Vec<bool> {
    let n = model.dof();
    let mut empty: Vec<bool> = model
        .joints
        .iter()
        .map(|j| j.inertia.mass == 0.0 && j.inertia.inertia == Matrix3::zeros())
        .collect();
    for i in (0..n).rev() {
        if let Some(p) = model.joints[i].parent
            && !empty[i]
        {
            empty[p] = false;
        }
    }
    empty
}

fn singular_mass_matrix<const N: usize>(model: &Model, r: &mut ChaCha8Rng) -> bool {
    let g = gravity();
    let locked = massless_joints(model);
    let Some(first) = locked.iter().position(|&l| l) else {
        return false;
    };
    for _ in 0..STATES {
        let (q, qd, _) = state::<N>(r);
        let tau = random_vector::<_, N>(r, 5.0);
        match try_forward_dynamics(model, &g, &q, &qd, &tau) {
            Err(ForwardDynamicsError::SingularMassMatrix {
                joint,
                pivot,
                tolerance,
            }) => {
                assert_eq!(joint, first, "first singular joint");
                assert!(pivot <= tolerance);
            }
            other => panic!("expected a singular mass matrix, got {other:?}"),
        }
        // The documented fallback: massless joints locked (q̈ = 0), the
        // others' equations of motion exact.
        let qdd = forward_dynamics(model, &g, &q, &qd, &tau);
        assert!(qdd.iter().all(|x| x.is_finite()));
        let achieved = rnea(model, &g, &q, &qd, &qdd);
        let scale = tau.amax()
            + (crba(model, &q) * qdd).amax()
            + rnea(model, &g, &q, &qd, &JointVector::zeros()).amax();
        for i in 0..N {
            if locked[i] {
                assert_eq!(qdd[i], 0.0, "locked joint {i}");
                // A massless subtree needs no torque whatever it does.
                assert_eq!(achieved[i], 0.0);
            } else {
                let err = (achieved[i] - tau[i]).abs();
                assert!(err <= 1e-10 * scale, "joint {i}: τ error {err:e}");
            }
        }
    }
    true
}

#[test]
fn singular_mass_matrix_is_reported_or_locked() {
    let mut seen = 0;
    for model in &massless_leaf_robots(91) {
        seen += usize::from(dispatch_dof!(
            model.dof(),
            singular_mass_matrix::<N>(model, &mut rng(92))
        ));
    }
    // Nearly every such robot has a massless leaf body; make sure the test bites.
    assert!(seen >= 8, "only {seen} robots had a massless joint");
}

// ---------------------------------------------------------------------------
// GenericRobot's Dynamics uses the algorithms and the robot's gravity

fn trait_matches_free_functions<const N: usize>(model: &Model, r: &mut ChaCha8Rng) {
    let g = Vector3::new(0.5, 1.0, -9.5);
    let tip = model.tip_candidates()[0].to_string();
    let robot = GenericRobot::<N>::new(model.clone(), Some(&tip))
        .unwrap()
        .with_gravity(g.into());
    for _ in 0..4 {
        let (q, qd, qdd) = state::<N>(r);
        let tau = rnea(model, &g, &q, &qd, &qdd);
        assert_eq!(robot.mass_matrix(&q), crba(model, &q));
        assert_eq!(robot.gravity(&q), generalized_gravity(model, &g, &q));
        assert_eq!(
            robot.coriolis_matrix(&q, &qd),
            coriolis_matrix(model, &q, &qd)
        );
        assert_eq!(robot.inverse_dynamics(&q, &qd, &qdd), tau);
        assert_eq!(
            robot.forward_dynamics(&q, &qd, &tau),
            forward_dynamics(model, &g, &q, &qd, &tau)
        );
        assert_eq!(
            robot.try_forward_dynamics(&q, &qd, &tau),
            try_forward_dynamics(model, &g, &q, &qd, &tau)
        );
        assert_eq!(
            robot.kinetic_energy(&q, &qd),
            kinetic_energy(model, &q, &qd)
        );
        assert_eq!(robot.potential_energy(&q), potential_energy(model, &g, &q));
        assert_eq!(robot.christoffel(&q), christoffel(model, &q));
    }
}

#[test]
fn generic_robot_dynamics_uses_its_gravity() {
    for model in robots(101).iter().step_by(5) {
        dispatch_dof!(
            model.dof(),
            trait_matches_free_functions::<N>(model, &mut rng(102))
        );
    }
    // The default gravity is [0, 0, −9.81] in the base frame (README.md, "Conventions").
    let model = &robots(103)[0];
    let robot = GenericRobot::<1>::new(model.clone(), None).unwrap();
    let q = JointVector::<1>::new(0.4);
    assert_eq!(
        robot.gravity(&q),
        generalized_gravity(model, &gravity(), &q)
    );
}

// ---------------------------------------------------------------------------
// Closed forms

/// A planar 2R arm in the vertical x–z plane, both axes `−y` so that positive
/// angles lift the arm against gravity `−z`; uniform rods (inertia `m l²/12`
/// about the com, zero about the rod) with the com at `lc` along the link, a
/// massless tool frame on a fixed joint at the tip.
fn planar_2r_urdf(m1: f64, m2: f64, l1: f64, l2: f64, lc1: f64, lc2: f64) -> String {
    let (i1, i2) = (m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    format!(
        r#"<robot name="planar_2r">
  <link name="world"/>
  <link name="upper">
    <inertial><origin xyz="{lc1} 0 0"/><mass value="{m1}"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="{i1}" iyz="0" izz="{i1}"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="{lc2} 0 0"/><mass value="{m2}"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="{i2}" iyz="0" izz="{i2}"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="world"/><child link="upper"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="50" velocity="3"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/><origin xyz="{l1} 0 0"/><axis xyz="0 -1 0"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="fore"/><child link="tool"/><origin xyz="{l2} 0 0"/>
  </joint>
</robot>"#
    )
}

#[test]
fn planar_2r_matches_closed_form() {
    let (m1, m2, l1, l2, lc1, lc2) = (1.3, 0.8, 0.55, 0.4, 0.3, 0.15);
    let (i1, i2) = (m1 * l1 * l1 / 12.0, m2 * l2 * l2 / 12.0);
    let g0 = 9.81;
    let model = Model::from_urdf_str(&planar_2r_urdf(m1, m2, l1, l2, lc1, lc2), "<2r>").unwrap();
    let robot = GenericRobot::<2>::new(model, None).unwrap();
    let mut r = rng(111);
    for _ in 0..50 {
        let (q, qd, qdd) = state::<2>(&mut r);
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        let c12 = (q[0] + q[1]).cos();
        let s12 = (q[0] + q[1]).sin();
        // Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control", §7.4.
        let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m22 = m2 * lc2 * lc2 + i2;
        let m = JointMatrix::<2>::new(m11, m12, m12, m22);
        // h = −m2 l1 lc2 sin q2; Christoffel C = [[h q̇2, h (q̇1 + q̇2)], [−h q̇1, 0]].
        let h = -m2 * l1 * lc2 * s2;
        let c = JointMatrix::<2>::new(h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0);
        let gv = JointVector::<2>::new(
            (m1 * lc1 + m2 * l1) * g0 * c1 + m2 * lc2 * g0 * c12,
            m2 * lc2 * g0 * c12,
        );
        let u = m1 * g0 * (0.3 + lc1 * s1) + m2 * g0 * (0.3 + l1 * s1 + lc2 * s12);
        let gamma = robot.christoffel(&q);
        let gamma_ref = [[[0.0, h], [h, h]], [[-h, 0.0], [0.0, 0.0]]];

        let tol = 1e-12 * m11;
        assert_close(&robot.mass_matrix(&q), &m, tol, "2R M");
        assert_close(&robot.coriolis_matrix(&q, &qd), &c, tol * 2.0, "2R C");
        assert_close(
            &robot.gravity(&q),
            &gv,
            1e-12 * u.abs().max(g0 * (m1 + m2)),
            "2R g",
        );
        for i in 0..2 {
            for j in 0..2 {
                for k in 0..2 {
                    assert!(
                        (gamma[i][j][k] - gamma_ref[i][j][k]).abs() <= tol,
                        "2R Γ[{i}][{j}][{k}]"
                    );
                }
            }
        }
        assert!((robot.potential_energy(&q) - u).abs() <= 1e-12 * u.abs().max(1.0));
        let tau = m * qdd + c * qd + gv;
        assert_close(
            &robot.inverse_dynamics(&q, &qd, &qdd),
            &tau,
            1e-12 * tau.amax().max(1.0),
            "2R τ",
        );
        assert_close(
            &robot.forward_dynamics(&q, &qd, &tau),
            &qdd,
            1e-11 * qdd.amax(),
            "2R q̈",
        );
        let t = 0.5 * qd.dot(&(m * qd));
        assert!(
            (robot.kinetic_energy(&q, &qd) - t).abs() <= 1e-12 * t,
            "2R T"
        );
    }
}

/// A mass on a prismatic joint with an unnormalised, tilted axis, carrying a
/// second body on a revolute joint about that same axis: `M`, `C`, `g` by hand.
#[test]
fn prismatic_joint_matches_closed_form() {
    let urdf = r#"<robot name="slider">
  <link name="base"/>
  <link name="carriage"><inertial><origin xyz="0.1 0.2 0"/><mass value="2.0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="spinner"><inertial><origin xyz="0 0 0"/><mass value="0.5"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="carriage"/><axis xyz="0 3 4"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="carriage"/><child link="spinner"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
  </joint>
</robot>"#;
    let model = Model::from_urdf_str(urdf, "<slider>").unwrap();
    let robot = GenericRobot::<2>::new(model, None).unwrap();
    let mut r = rng(121);
    for _ in 0..20 {
        let (q, qd, _) = state::<2>(&mut r);
        // Translation moves both bodies (2.5 kg) along (0, 0.6, 0.8), gravity's
        // share along it is −9.81·0.8; the spinner's com is on its own axis,
        // so it contributes only its izz and no coupling.
        let m = JointMatrix::<2>::new(2.5, 0.0, 0.0, 0.03);
        let gv = JointVector::<2>::new(2.5 * 9.81 * 0.8, 0.0);
        assert_close(&robot.mass_matrix(&q), &m, 1e-14, "slider M");
        assert_close(&robot.gravity(&q), &gv, 1e-13, "slider g");
        assert_close(
            &robot.coriolis_matrix(&q, &qd),
            &JointMatrix::zeros(),
            1e-14,
            "slider C",
        );
    }
}
