//! The parametric family (`Options::parameters`): the regressor, the
//! `*_with(params, ..)` variants and the base parameters, checked on the
//! bundled robots and random trees against the constant-folded functions and
//! against the generic runtime built from a model carrying other parameters.

mod common;

use std::path::Path;

use nalgebra::DMatrix;
use rand::Rng;
use symdyn::codegen::params::model_params;
use symdyn::codegen::{Lowered, Options, generate, lower};
use symdyn::runtime::testing::{RandomRobotSpec, random_inertia, random_model, rng};
use symdyn::runtime::{Dynamics, GenericRobot, JointVector, Model, dispatch_dof};

fn bundled(name: &str) -> Model {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots");
    Model::from_urdf_file(dir.join(format!("{name}.urdf"))).unwrap()
}

fn options(model: &Model) -> Options {
    Options {
        tips: vec![model.tip_candidates()[0].to_string()],
        parameters: true,
        ..Options::default()
    }
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

fn state(model: &Model, r: &mut impl Rng) -> State {
    let n = model.dof();
    State {
        q: model
            .independent_joints()
            .map(|j| r.random_range(j.lower.max(-3.0)..=j.upper.min(3.0)))
            .collect(),
        qd: (0..n).map(|_| r.random_range(-2.0..2.0)).collect(),
        qdd: (0..n).map(|_| r.random_range(-4.0..4.0)).collect(),
        tau: (0..n).map(|_| r.random_range(-10.0..10.0)).collect(),
    }
}

fn eval(l: &Lowered, name: &str, args: &[&[f64]]) -> Vec<f64> {
    l.eval(name, args)
        .unwrap_or_else(|| panic!("{name} is generated"))
}

/// `Y · π` for the row-major regressor `y` of `n` rows.
fn times(y: &[f64], n: usize, pi: &[f64]) -> Vec<f64> {
    let p = pi.len();
    (0..n)
        .map(|i| (0..p).map(|k| y[i * p + k] * pi[k]).sum())
        .collect()
}

fn models() -> Vec<Model> {
    let mut out: Vec<Model> = ["planar2r", "ur5e", "panda", "awkward"]
        .iter()
        .map(|n| bundled(n))
        .collect();
    let mut r = rng(77);
    for dof in 1..=6 {
        out.push(random_model(&mut r, &RandomRobotSpec::chain(dof)));
        out.push(random_model(&mut r, &RandomRobotSpec::tree(dof)));
    }
    out
}

#[test]
fn regressor_times_params_is_inverse_dynamics_and_the_with_forms_are_the_constant_ones() {
    let mut r = rng(5);
    for model in models() {
        let l = lower(&model, &options(&model)).unwrap();
        let pi = model_params(&model);
        let n = model.dof();
        for _ in 0..10 {
            let s = state(&model, &mut r);
            let id = eval(&l, "inverse_dynamics", &[&s.q, &s.qd, &s.qdd]);
            let y = eval(&l, "regressor", &[&s.q, &s.qd, &s.qdd]);
            let ctx = &model.source;
            assert!(rel(&times(&y, n, &pi), &id) < 1e-10, "{ctx}: Y·PARAMS ≠ ID");
            let pairs: [(&str, Vec<f64>, Vec<f64>); 4] = [
                (
                    "inverse_dynamics_with",
                    eval(&l, "inverse_dynamics_with", &[&pi, &s.q, &s.qd, &s.qdd]),
                    id,
                ),
                (
                    "mass_matrix_with",
                    eval(&l, "mass_matrix_with", &[&pi, &s.q]),
                    eval(&l, "mass_matrix", &[&s.q]),
                ),
                (
                    "gravity_with",
                    eval(&l, "gravity_with", &[&pi, &s.q]),
                    eval(&l, "gravity", &[&s.q]),
                ),
                (
                    "forward_dynamics_with",
                    eval(&l, "forward_dynamics_with", &[&pi, &s.q, &s.qd, &s.tau]),
                    eval(&l, "forward_dynamics", &[&s.q, &s.qd, &s.tau]),
                ),
            ];
            for (name, with, constant) in pairs {
                assert!(
                    rel(&with, &constant) < 1e-12,
                    "{ctx}: {name}(PARAMS) differs by {:e}",
                    rel(&with, &constant)
                );
            }
        }
    }
}

fn against_generic<const N: usize>(model: &Model, l: &Lowered, seed: u64) {
    let mut r = rng(seed);
    let mut other = model.clone();
    for j in &mut other.joints {
        j.inertia = random_inertia(&mut r, (0.2, 5.0));
    }
    let pi = model_params(&other);
    let robot = GenericRobot::<N>::new(other.clone(), None)
        .or_else(|_| GenericRobot::<N>::new(other.clone(), Some(other.tip_candidates()[0])))
        .unwrap();
    for _ in 0..10 {
        let s = state(model, &mut r);
        let (q, qd, qdd) = (
            JointVector::<N>::from_column_slice(&s.q),
            JointVector::<N>::from_column_slice(&s.qd),
            JointVector::<N>::from_column_slice(&s.qdd),
        );
        let ctx = &model.source;
        let id = eval(l, "inverse_dynamics_with", &[&pi, &s.q, &s.qd, &s.qdd]);
        assert!(
            rel(&id, robot.inverse_dynamics(&q, &qd, &qdd).as_slice()) < 1e-10,
            "{ctx}: ID"
        );
        let y = eval(l, "regressor", &[&s.q, &s.qd, &s.qdd]);
        assert!(rel(&times(&y, N, &pi), &id) < 1e-10, "{ctx}: Y·π ≠ ID(π)");
        let m = eval(l, "mass_matrix_with", &[&pi, &s.q]);
        let want: Vec<f64> = robot.mass_matrix(&q).transpose().as_slice().to_vec();
        assert!(rel(&m, &want) < 1e-10, "{ctx}: M");
        let g = eval(l, "gravity_with", &[&pi, &s.q]);
        assert!(rel(&g, robot.gravity(&q).as_slice()) < 1e-10, "{ctx}: g");
        let fd = eval(l, "forward_dynamics_with", &[&pi, &s.q, &s.qd, &s.tau]);
        let back = robot.inverse_dynamics(&q, &qd, &JointVector::<N>::from_column_slice(&fd));
        assert!(rel(back.as_slice(), &s.tau) < 1e-9, "{ctx}: ID(FD(τ)) ≠ τ");
    }
}

#[test]
fn parametric_functions_with_other_parameters_equal_the_generic_runtime() {
    for (k, model) in models().into_iter().enumerate() {
        let l = lower(&model, &options(&model)).unwrap();
        dispatch_dof!(
            model.dof(),
            against_generic::<N>(&model, &l, 300 + k as u64)
        );
    }
}

#[test]
fn base_parameters_have_the_known_counts_full_rank_and_the_same_torques() {
    // planar2r (horizontal, gravity does no work): ZZ1 + L1² m2, MX2, MY2, ZZ2 —
    // Khalil & Dombre, Modeling, Identification and Control of Robots (2002),
    // the planar 2R example without gravity. UR-type arm: 36 of 60, as
    // FIGAROH's UR10 example reports (same kinematic structure as the UR5e).
    for (name, expected) in [("planar2r", 4), ("ur5e", 36)] {
        let model = bundled(name);
        let l = lower(&model, &options(&model)).unwrap();
        let base = l.base_params.as_ref().unwrap();
        assert_eq!(base.columns.len(), expected, "{name}: {:?}", base.names);
    }
    let mut r = rng(11);
    for model in models() {
        let l = lower(&model, &options(&model)).unwrap();
        let base = l.base_params.clone().unwrap();
        let (n, b) = (model.dof(), base.columns.len());
        let pi: Vec<f64> = model_params(&model)
            .iter()
            .map(|x| x * r.random_range(0.5..1.5))
            .collect();
        let beta: Vec<f64> = base
            .map
            .iter()
            .map(|row| row.iter().zip(&pi).map(|(a, p)| a * p).sum())
            .collect();
        let mut stacked = Vec::new();
        for _ in 0..(4 * b).div_ceil(n).max(4) {
            let s = state(&model, &mut r);
            let y = eval(&l, "regressor", &[&s.q, &s.qd, &s.qdd]);
            let yb = eval(&l, "base_regressor", &[&s.q, &s.qd, &s.qdd]);
            let ctx = &model.source;
            assert!(
                rel(&times(&yb, n, &beta), &times(&y, n, &pi)) < 1e-9,
                "{ctx}: Y_b β ≠ Y π"
            );
            stacked.extend(yb);
        }
        let rows = stacked.len() / b;
        let svd = DMatrix::from_row_slice(rows, b, &stacked).svd(false, false);
        let (min, max) = (svd.singular_values.min(), svd.singular_values.max());
        assert!(
            min > 1e-7 * max,
            "{}: base regressor rank-deficient ({min:e} / {max:e})",
            model.source
        );
    }
}

#[test]
fn a_module_with_parameters_compiles() {
    let model = bundled("ur5e");
    let module = generate(&model, &options(&model)).unwrap();
    if let Err(e) = common::rustc_check("ur5e_params.rs", &module.source) {
        panic!("rustc failed or warned:\n{e}");
    }
}
