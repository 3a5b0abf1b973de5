//! Armature (reflected rotor inertia) through the generator, the runtime and
//! identification:
//!
//! - the generator's expressions with armature (interpreted, on random
//!   chains and trees with prismatic and fixed joints, and on floating bases)
//!   against the generic runtime on the same model, and `M(a) − M(0) =
//!   diag(a)`, `ID(a) − ID(0) = a ∘ q̈`, `g` unchanged, between the module
//!   with and without it;
//! - equivalent physics: a rotor modelled as a body, coaxial with the first
//!   joint, fixed to the base and spinning at `n` times the joint's rate (a
//!   mimic joint with multiplier `n`), gives the dynamics of the armature
//!   `n² J_zz` on that joint (`M`, ID, FD, `T`, `g`), all with no armature
//!   anywhere in the rotor model;
//! - the option: `Options::armature` (`*` and names, later entries win), the
//!   Builder's `armature`, `lower` refusing a model it was not applied to,
//!   unknown joints named with the nearest, out-of-range values refused;
//! - identification: `Y π + a ∘ q̈ = ID`, `measure` includes the armature,
//!   `stack_base` takes it out, and the least-squares estimate recovers the
//!   base parameters of noise-free data exactly.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rand::Rng;
use symdyn_codegen::{Builder, GenerateErrorKind, Options, Setting, generate, lower};
use symdyn_model::{
    Base, Inertia, JointKind, JointSpec, MimicSpec, ModelBuilder, ModelErrorKind, RigidTransform,
};
use symdyn_runtime::identify::{
    Sample, armature_torque, base_params, least_squares, measure, model_params, regressor,
    stack_base,
};
use symdyn_runtime::testing::{
    RandomRobotSpec, random_configuration, random_floating_model, random_model, rng,
};
use symdyn_runtime::{Dynamics, GenericRobot, JointVector, Model, dispatch_dof, floating};

const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// nalgebra is column-major; the generated outputs are row-major.
fn row_major(m: &[f64], rows: usize, cols: usize) -> Vec<f64> {
    (0..rows * cols)
        .map(|k| m[(k % cols) * rows + k / cols])
        .collect()
}

fn random_armature(model: &Model, r: &mut impl Rng) -> Vec<(String, f64)> {
    model
        .independent_joints()
        .filter(|j| j.kind != JointKind::FreeFlyer)
        .map(|j| (j.name.clone(), r.random_range(0.01..0.5)))
        .collect()
}

/// The generated expressions of a fixed-base robot with armature against
/// the generic runtime on the model with the same armature, and against the
/// expressions without it.
fn fixed_base<const N: usize>(plain: &Model, seed: u64) {
    let mut r = rng(seed);
    let tip = plain.tip_candidates()[0].to_string();
    let armature = random_armature(plain, &mut r);
    let opts = Options {
        tips: vec![tip.clone()],
        armature: armature.clone(),
        ..Options::default()
    };
    let mut model = plain.clone();
    opts.apply_armature(&mut model).unwrap();
    let a: Vec<f64> = armature.iter().map(|x| x.1).collect();
    assert_eq!(model.armature_diagonal(), a, "{}", plain.source);
    let with = lower(&model, &opts).unwrap();
    let without = lower(
        plain,
        &Options {
            armature: Vec::new(),
            ..opts.clone()
        },
    )
    .unwrap();
    let robot = GenericRobot::<N>::new(model.clone(), Some(&tip)).unwrap();
    for _ in 0..10 {
        let q: JointVector<N> = JointVector::from_fn(|_, _| r.random_range(-3.0..3.0));
        let qd: JointVector<N> = JointVector::from_fn(|_, _| r.random_range(-2.0..2.0));
        let qdd: JointVector<N> = JointVector::from_fn(|_, _| r.random_range(-5.0..5.0));
        let tau: JointVector<N> = JointVector::from_fn(|_, _| r.random_range(-10.0..10.0));
        let (q_, qd_, qdd_, tau_) = (q.as_slice(), qd.as_slice(), qdd.as_slice(), tau.as_slice());
        let eval = |name: &str, args: &[&[f64]]| with.eval(name, args).unwrap();
        let eval0 = |name: &str, args: &[&[f64]]| without.eval(name, args).unwrap();

        let m = eval("mass_matrix", &[q_]);
        let want = row_major(robot.mass_matrix(&q).as_slice(), N, N);
        assert!(rel(&m, &want) < 1e-12, "M: {:e}", rel(&m, &want));
        let mut m0 = eval0("mass_matrix", &[q_]);
        for k in 0..N {
            m0[k * N + k] += a[k];
        }
        assert!(rel(&m, &m0) < 1e-13, "M(a) = M(0) + diag(a)");

        let id = eval("inverse_dynamics", &[q_, qd_, qdd_]);
        let want = robot.inverse_dynamics(&q, &qd, &qdd);
        assert!(rel(&id, want.as_slice()) < 1e-12, "ID");
        let mut id0 = eval0("inverse_dynamics", &[q_, qd_, qdd_]);
        for k in 0..N {
            id0[k] += a[k] * qdd[k];
        }
        assert!(rel(&id, &id0) < 1e-13, "ID(a) = ID(0) + a∘q̈");
        assert_eq!(eval("gravity", &[q_]), eval0("gravity", &[q_]), "g");

        let t = eval("kinetic_energy", &[q_, qd_])[0];
        let mut t0 = eval0("kinetic_energy", &[q_, qd_])[0];
        for k in 0..N {
            t0 += 0.5 * a[k] * qd[k] * qd[k];
        }
        assert!(rel(&[t], &[robot.kinetic_energy(&q, &qd)]) < 1e-12, "T");
        assert!(rel(&[t], &[t0]) < 1e-13, "T(a) = T(0) + ½ Σ a q̇²");

        // FD through the generated LᵀDL solve of M(a): the residual of the
        // equation of motion in the runtime, and the runtime's own FD.
        let fd = JointVector::<N>::from_column_slice(&eval("forward_dynamics", &[q_, qd_, tau_]));
        let back = robot.inverse_dynamics(&q, &qd, &fd);
        assert!(rel(back.as_slice(), tau_) < 1e-9, "ID(FD(τ)) = τ");
        let fd_rt = robot.forward_dynamics(&q, &qd, &robot.inverse_dynamics(&q, &qd, &qdd));
        assert!(rel(fd_rt.as_slice(), qdd_) < 1e-9, "runtime FD(ID(q̈)) = q̈");
    }
}

#[test]
fn generated_dynamics_with_armature_match_the_runtime_on_random_robots() {
    let mut r = rng(31);
    let mut prismatic = false;
    for dof in 1..=6usize {
        for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
            let model = random_model(&mut r, &spec);
            prismatic |= model.joints.iter().any(|j| j.kind == JointKind::Prismatic);
            let seed = r.random();
            dispatch_dof!(dof, fixed_base::<N>(&model, seed));
        }
    }
    assert!(prismatic);
}

/// A floating base: the free-flyer takes no armature (`*` skips it), the
/// base rows of `M` do not change, and the generated `M`, ID, FD and `T`
/// match the runtime's floating-base algorithms with the armature.
#[test]
fn floating_base_generated_dynamics_with_armature_match_the_runtime() {
    const NQ: usize = 10;
    const NV: usize = 9;
    let mut r = rng(8);
    for _ in 0..4 {
        let plain = random_floating_model(&mut r, &RandomRobotSpec::tree(3));
        assert_eq!((plain.nq(), plain.nv()), (NQ, NV));
        let opts = Options {
            tips: vec!["all".into()],
            armature: vec![("*".into(), 0.2)],
            ..Options::default()
        };
        let mut model = plain.clone();
        opts.apply_armature(&mut model).unwrap();
        assert_eq!(model.joints[0].armature, 0.0, "the free-flyer has none");
        let a = model.armature_diagonal();
        assert_eq!(a[..6], [0.0; 6]);
        assert!(a[6..].iter().all(|&x| x == 0.2));
        let err = model.set_armature("root_joint", 1.0).unwrap_err();
        assert_eq!(err.kind, ModelErrorKind::UnknownJoint, "{err}");
        let lowered = lower(&model, &opts).unwrap();
        let g = Vector3::from(GRAVITY);
        for _ in 0..5 {
            let q = random_configuration(&mut r, &model, 1.5);
            let q = nalgebra::SVector::<f64, NQ>::from_column_slice(&q);
            let v = nalgebra::SVector::<f64, NV>::from_fn(|_, _| r.random_range(-2.0..2.0));
            let dv = nalgebra::SVector::<f64, NV>::from_fn(|_, _| r.random_range(-3.0..3.0));
            let m = floating::crba::<NQ, NV>(&model, &q);
            let m0 = floating::crba::<NQ, NV>(&plain, &q);
            assert!(
                (m - m0 - DMatrix::from_diagonal(&DVector::from_vec(a.clone()))).amax() < 1e-13
            );
            let got = lowered.eval("mass_matrix", &[q.as_slice()]).unwrap();
            assert!(rel(&got, &row_major(m.as_slice(), NV, NV)) < 1e-12, "M");
            let tau = floating::rnea::<NQ, NV>(&model, &g, &q, &v, &dv);
            let args: [&[f64]; 3] = [q.as_slice(), v.as_slice(), dv.as_slice()];
            let got = lowered.eval("inverse_dynamics", &args).unwrap();
            assert!(rel(&got, tau.as_slice()) < 1e-12, "ID");
            let fd = floating::forward_dynamics::<NQ, NV>(&model, &g, &q, &v, &tau).unwrap();
            assert!(rel(fd.as_slice(), dv.as_slice()) < 1e-9, "FD(ID(v̇)) = v̇");
            let args: [&[f64]; 3] = [q.as_slice(), v.as_slice(), tau.as_slice()];
            let got = lowered.eval("forward_dynamics", &args).unwrap();
            assert!(rel(&got, dv.as_slice()) < 1e-9, "generated FD");
            let t = floating::kinetic_energy::<NQ, NV>(&model, &q, &v);
            assert!(
                (t - 0.5 * v.dot(&(m * v))).abs() < 1e-12 * t.max(1.0),
                "T = ½vᵀMv"
            );
            let got = lowered
                .eval("kinetic_energy", &[q.as_slice(), v.as_slice()])
                .unwrap();
            assert!(rel(&got, &[t]) < 1e-12, "generated T");
        }
    }
}

/// A two-link arm; with `rotor = Some(n, J)`, a rotor body on the base,
/// coaxial with the shoulder (same placement and axis), spinning at `n` times
/// its rate: a mimic joint with multiplier `n`. Its centre of mass is on the
/// axis, and its inertia about that axis is `J` (other moments arbitrary), so
/// it adds `½ J (n q̇₁)²` to the kinetic energy and nothing else.
fn arm(rotor: Option<(f64, f64)>) -> Model {
    let mut b = ModelBuilder::new("geared.urdf");
    b.add_link("base", Inertia::zero()).unwrap();
    let body = |mass: f64, com: [f64; 3], d: [f64; 3]| Inertia {
        mass,
        com: Vector3::from(com),
        inertia: Matrix3::from_diagonal(&Vector3::from(d)),
    };
    let shoulder_at = RigidTransform::from_rpy_xyz([0.2, -0.1, 0.3], [0.0, 0.1, 0.2]);
    let axis = Vector3::new(0.3, -0.5, 1.0);
    let shoulder = JointSpec::new("shoulder", JointKind::Revolute, axis);
    let upper = body(2.0, [0.1, 0.05, 0.3], [0.05, 0.04, 0.01]);
    b.add_body(Some("base".into()), shoulder_at, shoulder, "upper", upper)
        .unwrap();
    let elbow = JointSpec::new("elbow", JointKind::Revolute, Vector3::y());
    let at = RigidTransform::from_rpy_xyz([0.0; 3], [0.0, 0.0, 0.5]);
    let fore = body(1.0, [0.0, 0.0, 0.25], [0.02, 0.02, 0.002]);
    b.add_body(Some("upper".into()), at, elbow, "fore", fore)
        .unwrap();
    if let Some((n, j)) = rotor {
        // The rotor's axis is the shoulder's: its frame's z along the axis.
        let z = axis.normalize();
        let x = z.cross(&Vector3::x()).normalize();
        let frame = Matrix3::from_columns(&[x, z.cross(&x), z]);
        let moments = Matrix3::from_diagonal(&Vector3::new(0.7 * j, 0.4 * j, j));
        let rotor_inertia = symdyn_model::LinkInertia {
            mass: 0.8,
            frame: RigidTransform {
                rotation: frame,
                translation: z * 0.04,
            },
            moments,
        };
        let spin = JointSpec {
            mimic: Some(MimicSpec {
                joint: "shoulder".into(),
                multiplier: n,
                offset: 0.3,
            }),
            ..JointSpec::new("rotor", JointKind::Continuous, axis)
        };
        b.add_body(
            Some("base".into()),
            shoulder_at,
            spin,
            "rotor",
            rotor_inertia,
        )
        .unwrap();
    }
    b.finish(Base::Fixed).unwrap()
}

#[test]
fn a_geared_rotor_body_is_the_armature_n_squared_j() {
    let (n, j) = (-50.0, 2.0e-5);
    let rotor = arm(Some((n, j)));
    assert_eq!(rotor.mimic_joints().count(), 1);
    assert!(!rotor.has_armature());
    let mut geared = arm(None);
    geared.set_armature("shoulder", n * n * j).unwrap();
    let opts = Options {
        tips: vec!["fore".into()],
        ..Options::default()
    };
    let bodies = lower(&rotor, &opts).unwrap();
    let robot = GenericRobot::<2>::new(geared, Some("fore")).unwrap();
    let mut r = rng(4);
    for _ in 0..50 {
        let q: JointVector<2> = JointVector::from_fn(|_, _| r.random_range(-3.0..3.0));
        let qd: JointVector<2> = JointVector::from_fn(|_, _| r.random_range(-2.0..2.0));
        let qdd: JointVector<2> = JointVector::from_fn(|_, _| r.random_range(-5.0..5.0));
        let (q_, qd_, qdd_) = (q.as_slice(), qd.as_slice(), qdd.as_slice());
        let eval = |name: &str, args: &[&[f64]]| bodies.eval(name, args).unwrap();
        let m = row_major(robot.mass_matrix(&q).as_slice(), 2, 2);
        assert!(rel(&eval("mass_matrix", &[q_]), &m) < 1e-12, "M");
        let id = robot.inverse_dynamics(&q, &qd, &qdd);
        let got = eval("inverse_dynamics", &[q_, qd_, qdd_]);
        assert!(rel(&got, id.as_slice()) < 1e-12, "ID {got:?} {id:?}");
        let g = robot.gravity(&q);
        assert!(rel(&eval("gravity", &[q_]), g.as_slice()) < 1e-12, "g");
        let fd = eval("forward_dynamics", &[q_, qd_, id.as_slice()]);
        assert!(rel(&fd, qdd_) < 1e-9, "FD");
        let t = eval("kinetic_energy", &[q_, qd_]);
        assert!(rel(&t, &[robot.kinetic_energy(&q, &qd)]) < 1e-12, "T");
    }
}

#[test]
fn the_option_applies_to_the_model_in_order() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/generated/robots/planar2r.urdf"
    );
    let model = Model::from_urdf_file(urdf).unwrap();
    // `*` first, then one joint overridden.
    let opts = Options {
        armature: vec![("*".into(), 0.1), ("joint2".into(), 0.02)],
        ..Options::default()
    };
    let mut m = model.clone();
    opts.apply_armature(&mut m).unwrap();
    assert_eq!(m.armature_diagonal(), [0.1, 0.02]);
    // The Builder's setter is the same option.
    let built = Builder::new(urdf)
        .armature("*", 0.1)
        .armature("joint2", 0.02)
        .generate_source()
        .unwrap();
    let direct = generate(&model, &opts).unwrap();
    assert_eq!(built.source, direct.source);
    assert!(
        direct
            .source
            .contains("//   q[1] joint2 (revolute), armature 0.02\n"),
        "the header names it"
    );
    // `lower` takes the model as it is and refuses to ignore the option.
    let err = lower(&model, &opts).err().expect("refused");
    assert_eq!(err.kind, GenerateErrorKind::InvalidOption, "{err}");
    assert!(err.to_string().contains("apply_armature"), "{err}");
    // An unknown joint is named with the nearest.
    let typo = Options {
        armature: vec![("jiont2".into(), 0.1)],
        ..Options::default()
    };
    let err = generate(&model, &typo).expect_err("refused");
    assert_eq!(
        err.kind,
        GenerateErrorKind::Model(ModelErrorKind::UnknownJoint),
        "{err}"
    );
    assert!(
        err.to_string().contains("the nearest is \"joint2\""),
        "{err}"
    );
    // Out of range: the option check, the parser and the model refuse alike.
    let negative = Options {
        armature: vec![("joint1".into(), -0.1)],
        ..Options::default()
    };
    assert_eq!(negative.check().unwrap_err().setting, Setting::Armature);
    assert!(generate(&model, &negative).is_err());
    let parse = symdyn_codegen::options::parse_armature;
    assert_eq!(parse(" elbow = 0.5 "), Ok(("elbow".into(), 0.5)));
    assert_eq!(parse("*=1e-3"), Ok(("*".into(), 1e-3)));
    for bad in [
        "elbow",
        "=0.1",
        "elbow=",
        "elbow=x",
        "elbow=-1",
        "elbow=inf",
        "elbow=NaN",
    ] {
        assert!(parse(bad).is_err(), "{bad}");
    }
}

/// `τ = Y π + a ∘ q̈`; measurements include the armature, `stack_base` takes
/// it out, and least squares recovers the base parameters of noise-free
/// data. Without taking it out the fit would not be exact: checked too.
#[test]
fn identification_accounts_for_the_known_armature() {
    const N: usize = 4;
    let mut r = rng(12);
    let mut model = random_model(&mut r, &RandomRobotSpec::chain(N));
    for (name, a) in random_armature(&model.clone(), &mut r) {
        model.set_armature(&name, a).unwrap();
    }
    let g = Vector3::from(GRAVITY);
    let robot = GenericRobot::<N>::new(model.clone(), None).unwrap();
    let pi = model_params(&model);
    let base = base_params(&model, &g).unwrap();
    let mut samples = Vec::new();
    for _ in 0..60 {
        let q: Vec<f64> = (0..N).map(|_| r.random_range(-3.0..3.0)).collect();
        let qd: Vec<f64> = (0..N).map(|_| r.random_range(-2.0..2.0)).collect();
        let qdd: Vec<f64> = (0..N).map(|_| r.random_range(-5.0..5.0)).collect();
        let (qv, qdv, qddv) = (
            JointVector::<N>::from_column_slice(&q),
            JointVector::<N>::from_column_slice(&qd),
            JointVector::<N>::from_column_slice(&qdd),
        );
        let tau = robot.inverse_dynamics(&qv, &qdv, &qddv);
        let y = regressor(&model, &g, &q, &qd, &qdd).unwrap();
        let mut yp: Vec<f64> = (&y * DVector::from_column_slice(&pi))
            .iter()
            .copied()
            .collect();
        let known = armature_torque(&model, &qdd);
        assert!(known.iter().all(|&x| x != 0.0));
        for (t, k) in yp.iter_mut().zip(&known) {
            *t += k;
        }
        assert!(rel(&yp, tau.as_slice()) < 1e-12, "Y π + a∘q̈ = ID");
        samples.push(Sample {
            q,
            qd,
            qdd,
            tau: tau.as_slice().to_vec(),
        });
    }
    let sigma = [1.0; N];
    let (yb, tau) = stack_base(&model, &g, &base, &samples).unwrap();
    let est = least_squares(&yb, &tau, N, Some(&sigma)).unwrap();
    let beta = base.of(&pi);
    assert!(rel(est.beta.as_slice(), &beta) < 1e-9, "β̂ = β");
    // The same fit on the raw torques (armature left in) is off.
    let raw = DVector::from_iterator(
        samples.len() * N,
        samples.iter().flat_map(|s| s.tau.iter().copied()),
    );
    let off = least_squares(&yb, &raw, N, Some(&sigma)).unwrap();
    assert!(
        rel(off.beta.as_slice(), &beta) > 1e-4,
        "the test sees the armature"
    );

    // `measure` is the model's inverse dynamics, armature included.
    let trajectory = symdyn_runtime::identify::FourierTrajectory {
        omega: 1.3,
        q0: vec![0.1; N],
        a: vec![vec![0.5, -0.2]; N],
        b: vec![vec![0.3, 0.1]; N],
    };
    let m = measure(&model, &g, &pi, &trajectory, &[0.0, 0.4, 1.7]).unwrap();
    for s in &m {
        let want = robot.inverse_dynamics(
            &JointVector::<N>::from_column_slice(&s.q),
            &JointVector::<N>::from_column_slice(&s.qd),
            &JointVector::<N>::from_column_slice(&s.qdd),
        );
        assert!(rel(&s.tau, want.as_slice()) < 1e-12, "measure");
    }
}
