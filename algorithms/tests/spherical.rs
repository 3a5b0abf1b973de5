//! A ball joint against the equivalent chain of three revolute joints (z, y,
//! x through one point, massless links between them), both built through the
//! format-neutral `ModelBuilder`, and against finite differences.
//!
//! At `q_ball = quat(Rz(a) Ry(b) Rx(c))` the two robots are in the same pose,
//! and the ball's body angular velocity is `ω = W(b, c) (ȧ, ḃ, ċ)` with the
//! matrix `W` of ZYX rates written out here from its definition. Then, with
//! `T = diag(W, 1)` over the ball and the revolute elbow after it:
//! `M₃ = Tᵀ M T`, `g₃ = Tᵀ g` and `τ₃ = Tᵀ τ(q, T q̇₃, T q̈₃ + Ṫ q̇₃)` (Ṫ by
//! central differences). Tolerances: 1e-11 where only rounding separates the
//! two sides; Ṫ with step 1e-5 carries ~1e-10 of truncation, so 1e-8.

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn_algorithms::configuration::{difference, integrate, random};
use symdyn_algorithms::{Heap, Inertia, Placements, crba::crba, rnea::rnea};
use symdyn_model::{
    Base, Inertia as BodyInertia, JointKind, JointSpec, Model, ModelBuilder, RigidTransform,
};

fn body(mass: f64, com: [f64; 3], rpy: [f64; 3], diag: [f64; 3]) -> BodyInertia {
    let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner();
    BodyInertia {
        mass,
        com: Vector3::from(com),
        inertia: r * Matrix3::from_diagonal(&Vector3::from(diag)) * r.transpose(),
    }
}

fn place(rpy: [f64; 3], xyz: [f64; 3]) -> RigidTransform {
    RigidTransform::from_rpy_xyz(rpy, xyz)
}

/// Ball (or z-y-x chain) at a rotated shoulder, a rotated-inertia upper arm,
/// a revolute elbow and a forearm.
fn robot(ball: bool) -> Model {
    let upper = body(
        2.0,
        [0.05, -0.02, 0.3],
        [0.3, -0.2, 0.5],
        [0.08, 0.06, 0.01],
    );
    let fore = body(1.2, [0.0, 0.03, 0.2], [-0.4, 0.1, 0.2], [0.03, 0.02, 0.004]);
    let shoulder = place([0.2, -0.1, 0.4], [0.1, 0.2, 0.3]);
    let mut b = ModelBuilder::new(if ball { "ball.urdf" } else { "zyx.urdf" });
    b.add_link("base", BodyInertia::zero()).unwrap();
    if ball {
        let spec = JointSpec::new("shoulder", JointKind::Spherical, Vector3::z());
        b.add_body(Some("base".into()), shoulder, spec, "upper", upper)
            .unwrap();
    } else {
        let rev = |n: &str, axis| JointSpec::new(n, JointKind::Continuous, axis);
        let none = BodyInertia::zero();
        b.add_body(
            Some("base".into()),
            shoulder,
            rev("sz", Vector3::z()),
            "lz",
            none,
        )
        .unwrap();
        let id = RigidTransform::identity();
        b.add_body(Some("lz".into()), id, rev("sy", Vector3::y()), "ly", none)
            .unwrap();
        b.add_body(
            Some("ly".into()),
            id,
            rev("sx", Vector3::x()),
            "upper",
            upper,
        )
        .unwrap();
    }
    let elbow = JointSpec::new("elbow", JointKind::Continuous, Vector3::new(0.0, 0.6, 0.8));
    b.add_body(
        Some("upper".into()),
        place([0.0, 0.3, 0.0], [0.0, 0.05, 0.5]),
        elbow,
        "fore",
        fore,
    )
    .unwrap();
    b.finish(Base::Fixed).unwrap()
}

/// The ball's body angular velocity per ZYX rate, `ω = W (ȧ, ḃ, ċ)`, from
/// `R = Rz(a) Ry(b) Rx(c)`: `ω = Rxᵀ Ryᵀ e_z ȧ + Rxᵀ e_y ḃ + e_x ċ`.
fn w_matrix(b: f64, c: f64) -> Matrix3<f64> {
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), b).into_inner();
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), c).into_inner();
    let col_a = rx.transpose() * ry.transpose() * Vector3::z();
    let col_b = rx.transpose() * Vector3::y();
    Matrix3::from_columns(&[col_a, col_b, Vector3::x()])
}

fn t_matrix(q3: &[f64]) -> DMatrix<f64> {
    let mut t = DMatrix::zeros(4, 4);
    t.view_mut((0, 0), (3, 3))
        .copy_from(&w_matrix(q3[1], q3[2]));
    t[(3, 3)] = 1.0;
    t
}

fn ball_q(q3: &[f64]) -> Vec<f64> {
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), q3[0])
        * Rotation3::from_axis_angle(&Vector3::y_axis(), q3[1])
        * Rotation3::from_axis_angle(&Vector3::x_axis(), q3[2]);
    let u = UnitQuaternion::from_rotation_matrix(&r);
    vec![u.i, u.j, u.k, u.w, q3[3]]
}

fn inertias(model: &Model) -> impl Fn(usize) -> Inertia<f64> + '_ {
    |i| Inertia::constant(&model.joints[i].inertia)
}

fn id(model: &Model, q: &[f64], v: &[f64], a: &[f64]) -> DVector<f64> {
    let x = Placements::<f64, Heap>::new(model, q);
    let mut tau = vec![0.0; model.nv()];
    let g = Vector3::new(0.0, 0.0, -9.81);
    rnea::<f64, Heap>(model, &x.local, inertias(model), v, a, &g, &mut tau);
    DVector::from_vec(tau)
}

fn mass(model: &Model, q: &[f64]) -> DMatrix<f64> {
    let x = Placements::<f64, Heap>::new(model, q);
    let n = model.nv();
    let mut m = vec![0.0; n * n];
    crba::<f64, Heap>(model, &x.local, inertias(model), &mut m);
    DMatrix::from_row_slice(n, n, &m)
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / a.abs().max().max(b.abs().max()).max(1.0)
}

#[test]
fn a_ball_joint_is_the_zyx_chain_through_its_centre() {
    let (ball, chain) = (robot(true), robot(false));
    assert_eq!((ball.nq(), ball.nv()), (5, 4));
    assert_eq!((chain.nq(), chain.nv()), (4, 4));
    let mut r = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..50 {
        // b away from ±π/2, where the ZYX map W is singular.
        let q3 = [
            r.random_range(-3.0..3.0),
            r.random_range(-1.2..1.2),
            r.random_range(-3.0..3.0),
            r.random_range(-2.0..2.0),
        ];
        let qd3 = DVector::from_fn(4, |_, _| r.random_range(-2.0..2.0));
        let qdd3 = DVector::from_fn(4, |_, _| r.random_range(-4.0..4.0));
        let qb = ball_q(&q3);

        // Same pose of every link.
        let (xb, xc) = (
            Placements::<f64, Heap>::new(&ball, &qb),
            Placements::<f64, Heap>::new(&chain, &q3),
        );
        for name in ["upper", "fore"] {
            let pb = xb
                .link_pose(ball.link(name).unwrap())
                .to_rigid()
                .to_homogeneous();
            let pc = xc
                .link_pose(chain.link(name).unwrap())
                .to_rigid()
                .to_homogeneous();
            let d = pb
                .iter()
                .flatten()
                .zip(pc.iter().flatten())
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(d < 1e-12, "{name}: poses differ by {d:e}");
        }

        let t = t_matrix(&q3);
        let m3 = mass(&chain, &q3);
        let mb = mass(&ball, &qb);
        let e = rel(&m3, &(t.transpose() * &mb * &t));
        assert!(e < 1e-11, "M₃ = Tᵀ M T fails by {e:e}");

        let zero4 = [0.0; 4];
        let g3 = id(&chain, &q3, &zero4, &zero4);
        let gb = id(&ball, &qb, &zero4, &zero4);
        let e = rel(
            &DMatrix::from_column_slice(4, 1, g3.as_slice()),
            &(t.transpose() * DMatrix::from_column_slice(4, 1, gb.as_slice())),
        );
        assert!(e < 1e-11, "g₃ = Tᵀ g fails by {e:e}");

        // Ṫ along q₃(t) = q₃ + t q̇₃, by central differences.
        let h = 1e-5;
        let shifted =
            |s: f64| -> Vec<f64> { q3.iter().zip(qd3.iter()).map(|(q, v)| q + s * v).collect() };
        let tdot = (t_matrix(&shifted(h)) - t_matrix(&shifted(-h))) / (2.0 * h);
        let vb = &t * &qd3;
        let ab = &t * &qdd3 + &tdot * &qd3;
        let tau3 = id(&chain, &q3, qd3.as_slice(), qdd3.as_slice());
        let taub = id(&ball, &qb, vb.as_slice(), ab.as_slice());
        let e = rel(
            &DMatrix::from_column_slice(4, 1, tau3.as_slice()),
            &(t.transpose() * DMatrix::from_column_slice(4, 1, taub.as_slice())),
        );
        assert!(e < 1e-8, "τ₃ = Tᵀ τ fails by {e:e}");
    }
}

#[test]
fn the_ball_joints_jacobian_is_the_derivative_of_its_pose_along_integrate() {
    let ball = robot(true);
    let mut r = ChaCha8Rng::seed_from_u64(5);
    let link = ball.link("fore").unwrap();
    for _ in 0..50 {
        let mut q = vec![0.0; 5];
        random(&ball, &mut || r.random::<f64>(), 2.0, &mut q);
        let x = Placements::<f64, Heap>::new(&ball, &q);
        let mut cols = vec![[0.0; 6]; 4];
        x.jacobian(&ball, link, &mut cols);
        let h = 1e-6;
        for k in 0..4 {
            let pose = |s: f64| {
                let mut v = [0.0; 4];
                v[k] = s;
                let mut qs = vec![0.0; 5];
                integrate(&ball, &q, &v, &mut qs);
                Placements::<f64, Heap>::new(&ball, &qs)
                    .link_pose(link)
                    .to_rigid()
            };
            let (p, m) = (pose(h), pose(-h));
            let lin = (p.translation - m.translation) / (2.0 * h);
            // The axial vector of R₊R₋ᵀ = exp(2h [ω]×): (R − Rᵀ)/2 = sin(2h|ω|) [ω̂]×
            // (acos of the trace would lose half the digits at small angles).
            let d = p.rotation * m.rotation.transpose();
            let ang = Vector3::new(
                d[(2, 1)] - d[(1, 2)],
                d[(0, 2)] - d[(2, 0)],
                d[(1, 0)] - d[(0, 1)],
            ) / (4.0 * h);
            for row in 0..3 {
                assert!(
                    (cols[k][row] - lin[row]).abs() < 1e-8,
                    "column {k} linear {row}: {} vs {}",
                    cols[k][row],
                    lin[row]
                );
                assert!(
                    (cols[k][3 + row] - ang[row]).abs() < 1e-8,
                    "column {k} angular {row}: {} vs {}",
                    cols[k][3 + row],
                    ang[row]
                );
            }
        }
    }
}

#[test]
fn difference_inverts_integrate_for_every_joint_kind() {
    let mut b = ModelBuilder::new("all_kinds");
    let one = BodyInertia {
        mass: 1.0,
        com: Vector3::new(0.1, 0.0, 0.0),
        inertia: Matrix3::identity() * 0.01,
    };
    b.add_link("base", BodyInertia::zero()).unwrap();
    let kinds = [
        JointKind::Revolute,
        JointKind::Prismatic,
        JointKind::Spherical,
        JointKind::Planar,
        JointKind::Continuous,
    ];
    let mut parent = "base".to_string();
    for (i, kind) in kinds.into_iter().enumerate() {
        let mut spec = JointSpec::new(format!("j{i}"), kind, Vector3::z());
        if matches!(kind, JointKind::Revolute | JointKind::Prismatic) {
            spec.limits.lower = Some(-3.0);
            spec.limits.upper = Some(3.0);
            spec.limits.effort = Some(1.0);
            spec.limits.velocity = Some(1.0);
        }
        let link = format!("l{i}");
        b.add_body(
            Some(parent.as_str().into()),
            place([0.1, 0.0, 0.0], [0.0, 0.0, 0.2]),
            spec,
            &link,
            one,
        )
        .unwrap();
        parent = link;
    }
    let model = b.finish(Base::Floating).unwrap();
    assert_eq!(
        (model.nq(), model.nv()),
        (7 + 1 + 1 + 4 + 4 + 1, 6 + 1 + 1 + 3 + 3 + 1)
    );
    let mut r = ChaCha8Rng::seed_from_u64(6);
    let (nq, nv) = (model.nq(), model.nv());
    for _ in 0..200 {
        let mut q0 = vec![0.0; nq];
        random(&model, &mut || r.random::<f64>(), 2.0, &mut q0);
        // Rotations below π, where the logarithm is the inverse of the exponential.
        let v: Vec<f64> = (0..nv).map(|_| r.random_range(-1.0..1.0)).collect();
        let mut q1 = vec![0.0; nq];
        integrate(&model, &q0, &v, &mut q1);
        let mut back = vec![0.0; nv];
        difference(&model, &q0, &q1, &mut back);
        for k in 0..nv {
            assert!(
                (back[k] - v[k]).abs() < 1e-12,
                "coordinate {k}: {} vs {}",
                back[k],
                v[k]
            );
        }
    }
}
