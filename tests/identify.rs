//! Run-time identification (`symdyn_runtime::identify`): the generic
//! regressor against the generic RNE and the generated regressor, base
//! parameters against the generated ones, payloads against the point-mass
//! wrapper and against a merged URDF body, exciting trajectories within their
//! limits, and least squares recovering the base parameters of a simulated
//! robot to within bounds derived from the noise.

use std::path::Path;

use nalgebra::{DVector, Matrix3, Vector3};
use rand::Rng;
use symdyn::codegen::{Options, lower};
use symdyn::runtime::control::WithPayload;
use symdyn::runtime::identify::{
    self, ExcitationSpec, IdentifyError, add_noise, least_squares, measure, model_params,
    perturbed_masses, prediction_rms, regressor, stack_base, torque_rms, with_payload,
    with_payload_at,
};
use symdyn::runtime::ik::SplitMix64;
use symdyn::runtime::testing::{RandomRobotSpec, random_inertia, random_model, rng};
use symdyn::runtime::{Dynamics, GenericRobot, Inertia, JointVector, Model, dispatch_dof};

mod common;
use common::rel_diff;

const G: [f64; 3] = [0.0, 0.0, -9.81];

fn gravity() -> Vector3<f64> {
    Vector3::from(G)
}

fn bundled(name: &str) -> Model {
    Model::from_urdf_file(common::urdf(name)).unwrap()
}

fn data(name: &str) -> Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    Model::from_urdf_file(p).unwrap()
}

/// Bundled robots and random chains and trees (fixed joints, prismatic,
/// continuous, skewed axes).
fn models() -> Vec<Model> {
    let mut out: Vec<Model> = ["planar2r", "ur5e", "panda", "awkward"]
        .iter()
        .map(|n| bundled(n))
        .collect();
    let mut r = rng(91);
    for dof in 1..=7 {
        out.push(random_model(&mut r, &RandomRobotSpec::chain(dof)));
        out.push(random_model(&mut r, &RandomRobotSpec::tree(dof)));
    }
    out
}

fn state(model: &Model, r: &mut impl Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = model.nv();
    (
        model
            .independent_joints()
            .map(|j| r.random_range(j.lower.max(-3.0)..=j.upper.min(3.0)))
            .collect(),
        (0..n).map(|_| r.random_range(-2.0..2.0)).collect(),
        (0..n).map(|_| r.random_range(-4.0..4.0)).collect(),
    )
}

fn times(y: &nalgebra::DMatrix<f64>, pi: &[f64]) -> Vec<f64> {
    (y * DVector::from_column_slice(pi))
        .iter()
        .copied()
        .collect()
}

fn against_rnea<const N: usize>(model: &Model, seed: u64) {
    let mut r = rng(seed);
    let mut other = model.clone();
    for j in &mut other.joints {
        j.inertia = random_inertia(&mut r, (0.2, 5.0));
    }
    let ctx = &model.source;
    for m in [model, &other] {
        let robot = GenericRobot::<N>::new(m.clone(), Some(m.tip_candidates()[0])).unwrap();
        let pi = model_params(m);
        for _ in 0..20 {
            let (q, qd, qdd) = state(m, &mut r);
            let y = regressor(m, &gravity(), &q, &qd, &qdd).unwrap();
            assert_eq!(y.shape(), (N, 10 * m.bodies()));
            let want = robot.inverse_dynamics(
                &JointVector::<N>::from_column_slice(&q),
                &JointVector::<N>::from_column_slice(&qd),
                &JointVector::<N>::from_column_slice(&qdd),
            );
            let d = rel_diff(&times(&y, &pi), want.as_slice());
            assert!(d < 1e-12, "{ctx}: Y·π ≠ RNE by {d:e}");
        }
    }
}

#[test]
fn generic_regressor_times_params_is_the_generic_rnea() {
    for (k, model) in models().into_iter().enumerate() {
        dispatch_dof!(model.dof(), against_rnea::<N>(&model, 500 + k as u64));
    }
}

#[test]
fn generic_regressor_equals_the_generated_regressor() {
    let mut r = rng(17);
    let mut all = models();
    // Mimic joints (reduced coordinates), which only the generated code and
    // this regressor handle.
    all.push(data("gripper_arm.urdf"));
    for model in all {
        let opts = Options {
            tips: vec![model.tip_candidates()[0].to_string()],
            parameters: true,
            gravity: G,
            ..Options::default()
        };
        let l = lower(&model, &opts).unwrap();
        let p = 10 * model.bodies();
        for _ in 0..10 {
            let (q, qd, qdd) = state(&model, &mut r);
            let generated = l.eval("regressor", &[&q, &qd, &qdd]).unwrap();
            let y = regressor(&model, &gravity(), &q, &qd, &qdd).unwrap();
            assert_eq!(y.shape(), (model.nv(), p));
            let rows: Vec<f64> = (0..model.nv())
                .flat_map(|i| (0..p).map(move |k| (i, k)))
                .map(|(i, k)| y[(i, k)])
                .collect();
            let d = rel_diff(&rows, &generated);
            assert!(
                d < 1e-11,
                "{}: generic ≠ generated regressor by {d:e}",
                model.source
            );
        }
    }
}

#[test]
fn base_parameters_are_the_generated_ones() {
    for (name, expected) in [("planar2r", 4), ("ur5e", 36)] {
        let base = identify::base_params(&bundled(name), &gravity()).unwrap();
        assert_eq!(base.count(), expected, "{name}: {:?}", base.names);
    }
    for model in models() {
        let opts = Options {
            tips: vec![model.tip_candidates()[0].to_string()],
            parameters: true,
            gravity: G,
            ..Options::default()
        };
        let mut l = lower(&model, &opts).unwrap();
        let generated = l.base_params.take().unwrap();
        let base = identify::base_params(&model, &gravity()).unwrap();
        let ctx = &model.source;
        assert_eq!(
            base.count(),
            generated.count(),
            "{ctx}: base parameter count"
        );
        // The same identifiable combinations: the two maps span the same
        // rows. (Which column stands for a combination can differ where two
        // columns tie to rounding, e.g. the UR5e's Ixx_1 and Iyy_1, which
        // enter only as Iyy_1 − Ixx_1; where the columns agree, so do the maps.)
        let rows: Vec<f64> = base
            .map
            .iter()
            .chain(&generated.map)
            .flatten()
            .copied()
            .collect();
        let both = nalgebra::DMatrix::from_row_slice(2 * base.count(), 10 * model.bodies(), &rows);
        let s = both.svd(false, false).singular_values;
        let rank = s.iter().filter(|&&x| x > 1e-9 * s.max()).count();
        assert_eq!(
            rank,
            base.count(),
            "{ctx}: the base maps span different rows"
        );
        if base.columns == generated.columns {
            for (a, b) in base.map.iter().zip(&generated.map) {
                assert!(rel_diff(a, b) < 1e-8, "{ctx}: base map rows differ");
            }
        }
        // Y_b β = Y π at states other than those that chose the columns.
        let mut r = rng(3);
        let pi = model_params(&model);
        let beta = base.of(&pi);
        for _ in 0..5 {
            let (q, qd, qdd) = state(&model, &mut r);
            let y = regressor(&model, &gravity(), &q, &qd, &qdd).unwrap();
            let yb = identify::base_columns(&y, &base);
            assert!(
                rel_diff(&times(&yb, &beta), &times(&y, &pi)) < 1e-9,
                "{ctx}: Y_b β ≠ Y π"
            );
        }
    }
}

#[test]
fn a_payload_in_the_parameters_is_the_point_mass_wrapper_and_a_merged_body() {
    let mut r = rng(23);
    let ur5e = bundled("ur5e");
    let panda = bundled("panda");
    for model in [ur5e, panda] {
        let tip = model.tip(None).unwrap().clone();
        let mass = 1.7;
        let offset = Vector3::new(0.02, -0.03, 0.08);
        let mut pi = model_params(&model);
        with_payload_at(&model, &mut pi, &tip.link, mass, offset, Matrix3::zeros()).unwrap();
        dispatch_dof!(
            model.dof(),
            check_wrapper::<N>(&model, &pi, mass, offset, &mut r)
        );
        // The same body merged into the URDF model's last body: a payload
        // with inertia about its own centre, in the last body's frame.
        let mut merged = model.clone();
        let payload = Inertia {
            mass: 0.8,
            com: Vector3::new(0.01, 0.05, -0.02),
            inertia: Matrix3::new(2e-3, 1e-4, 0.0, 1e-4, 3e-3, -2e-4, 0.0, -2e-4, 1e-3),
        };
        let last = merged.joints.last_mut().unwrap();
        last.inertia = last.inertia.combined(&payload);
        let mut pi = model_params(&model);
        with_payload(&mut pi, payload.mass, payload.com, payload.inertia).unwrap();
        let want = model_params(&merged);
        assert!(
            rel_diff(&pi, &want) < 1e-14,
            "{}: payload params",
            model.source
        );
    }
}

fn check_wrapper<const N: usize>(
    model: &Model,
    pi: &[f64],
    mass: f64,
    offset: Vector3<f64>,
    r: &mut impl Rng,
) {
    let robot = GenericRobot::<N>::new(model.clone(), None).unwrap();
    let plant = WithPayload::new(robot, mass).with_offset(offset);
    for _ in 0..10 {
        let (q, qd, qdd) = state(model, r);
        let y = regressor(model, &gravity(), &q, &qd, &qdd).unwrap();
        let want = plant.inverse_dynamics(
            &JointVector::<N>::from_column_slice(&q),
            &JointVector::<N>::from_column_slice(&qd),
            &JointVector::<N>::from_column_slice(&qdd),
        );
        let d = rel_diff(&times(&y, pi), want.as_slice());
        assert!(
            d < 1e-11,
            "{}: Y·π(payload) ≠ WithPayload by {d:e}",
            model.source
        );
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let model = bundled("ur5e");
    let g = gravity();
    assert!(matches!(
        regressor(&model, &g, &[0.0; 5], &[0.0; 6], &[0.0; 6]),
        Err(IdentifyError::Length { what: "q", .. })
    ));
    assert!(matches!(
        with_payload(&mut [0.0; 9], 1.0, Vector3::zeros(), Matrix3::zeros()),
        Err(IdentifyError::ParamLength(9))
    ));
    assert!(with_payload(&mut [0.0; 10], f64::NAN, Vector3::zeros(), Matrix3::zeros()).is_err());
    assert!(with_payload(&mut [0.0; 10], -1.0, Vector3::zeros(), Matrix3::zeros()).is_err());
    let mut pi = model_params(&model);
    assert!(
        with_payload_at(
            &model,
            &mut pi,
            "base",
            1.0,
            Vector3::zeros(),
            Matrix3::zeros()
        )
        .is_err()
    );
    assert!(
        with_payload_at(
            &model,
            &mut pi,
            "nope",
            1.0,
            Vector3::zeros(),
            Matrix3::zeros()
        )
        .is_err()
    );
    let base = identify::base_params(&model, &g).unwrap();
    // A robot that does not move excites nothing.
    let still: Vec<_> = (0..50)
        .map(|_| identify::Sample {
            q: vec![0.1; 6],
            qd: vec![0.0; 6],
            qdd: vec![0.0; 6],
            tau: vec![1.0; 6],
        })
        .collect();
    let (yb, tau) = stack_base(&model, &g, &base, &still).unwrap();
    assert!(matches!(
        least_squares(&yb, &tau, 6, None),
        Err(IdentifyError::NotExciting { .. })
    ));
    assert!(matches!(
        least_squares(
            &yb.rows(0, 30).into_owned(),
            &tau.rows(0, 30).into_owned(),
            6,
            None
        ),
        Err(IdentifyError::TooFewSamples {
            rows: 30,
            params: 36
        })
    ));
    let bad = ExcitationSpec {
        period: 0.0,
        ..ExcitationSpec::default()
    };
    assert!(identify::excitation(&model, &g, &base, &bad).is_err());
}

#[test]
fn the_excitation_stays_within_its_limits() {
    for name in ["ur5e", "panda", "awkward"] {
        let model = bundled(name);
        let base = identify::base_params(&model, &gravity()).unwrap();
        let spec = ExcitationSpec::default();
        let e = identify::excitation(&model, &gravity(), &base, &spec).unwrap();
        assert!(e.condition.is_finite() && e.condition <= e.worst_condition);
        let limits = spec.joint_limits(&model);
        let t = &e.trajectory;
        let mut used: f64 = 0.0;
        for k in 0..=2000 {
            let (q, qd, qdd) = t.sample(k as f64 * t.period() / 2000.0);
            for (i, j) in model.independent_joints().enumerate() {
                let (centre, dev, vel) = limits[i];
                assert!((q[i] - centre).abs() <= dev * (1.0 + 1e-12), "{name}: q{i}");
                assert!(
                    q[i] >= j.lower && q[i] <= j.upper,
                    "{name}: q{i} outside the URDF limits"
                );
                assert!(qd[i].abs() <= vel * (1.0 + 1e-12), "{name}: qd{i}");
                assert!(
                    qdd[i].abs() <= spec.acceleration_limit * (1.0 + 1e-12),
                    "{name}: qdd{i}"
                );
                used = used
                    .max(qd[i].abs() / vel)
                    .max(qdd[i].abs() / spec.acceleration_limit);
            }
        }
        // The scaling makes some limit binding: the motion is not timid.
        assert!(used > 0.5, "{name}: uses only {used} of its limits");
    }
}

/// The whole experiment: returns `(max |β̂ − β| / σ(β̂), max over joints of
/// RMS(τ_val − Y_b β̂) / σ_j, relative error of β̂, relative error of the URDF's β)`.
fn experiment(model: &Model, noise: f64, seed: u64) -> (f64, f64, f64, f64) {
    let g = gravity();
    let base = identify::base_params(model, &g).unwrap();
    let spec = ExcitationSpec {
        seed,
        ..ExcitationSpec::default()
    };
    let e = identify::excitation(model, &g, &base, &spec).unwrap();
    let urdf = model_params(model);
    let (mut truth, _) = perturbed_masses(&urdf, 0.2, seed + 1);
    with_payload(
        &mut truth,
        1.0,
        Vector3::new(0.0, 0.0, 0.05),
        Matrix3::identity() * 1e-3,
    )
    .unwrap();
    let t: Vec<f64> = (0..1000).map(|k| k as f64 * 0.01).collect();
    let mut samples = measure(model, &g, &truth, &e.trajectory, &t).unwrap();
    let sigma: Vec<f64> = torque_rms(&samples).iter().map(|r| noise * r).collect();
    add_noise(&mut samples, &sigma, seed + 2);
    let (yb, tau) = stack_base(model, &g, &base, &samples).unwrap();
    let est = least_squares(&yb, &tau, model.nv(), Some(&sigma)).unwrap();
    let beta = base.of(&truth);
    let z = (0..base.count())
        .map(|k| (est.beta[k] - beta[k]).abs() / est.std_dev[k])
        .fold(0.0f64, f64::max);
    // A fresh trajectory with fresh noise.
    let fresh = spec.draw(model, &mut SplitMix64::new(seed + 3)).unwrap();
    let mut val = measure(model, &g, &truth, &fresh, &t).unwrap();
    add_noise(&mut val, &sigma, seed + 4);
    let (yv, tau_v) = stack_base(model, &g, &base, &val).unwrap();
    let rms = prediction_rms(&yv, &tau_v, model.nv(), &est.beta);
    let ratio = rms
        .iter()
        .zip(&sigma)
        .map(|(r, s)| r / s)
        .fold(0.0f64, f64::max);
    let beta = DVector::from_vec(beta);
    let rel = |b: &DVector<f64>| (b - &beta).norm() / beta.norm();
    (
        z,
        ratio,
        rel(&est.beta),
        rel(&DVector::from_vec(base.of(&urdf))),
    )
}

#[test]
fn least_squares_recovers_the_base_parameters_within_the_noise() {
    for (name, seed) in [
        ("ur5e", 1),
        ("ur5e", 2),
        ("panda", 1),
        ("planar2r", 1),
        ("awkward", 1),
    ] {
        let model = bundled(name);
        let (z, ratio, rel, rel_urdf) = experiment(&model, 0.01, seed);
        // β̂ − β ~ N(0, σ²(YᵀWY)⁻¹) exactly here (τ = Y π_true + Gaussian
        // noise): 5 standard deviations bound every one of ≤ 60 parameters.
        assert!(
            z <= 5.0,
            "{name}/{seed}: a parameter is {z:.2} standard deviations off"
        );
        // Prediction error on fresh data: the noise (σ) plus the estimate's
        // small share; 1.5 σ leaves room for the sampling of RMS alone.
        assert!(
            ratio <= 1.5,
            "{name}/{seed}: prediction RMS is {ratio:.3} σ"
        );
        assert!(
            rel < rel_urdf,
            "{name}/{seed}: identified {rel:e} no better than the URDF {rel_urdf:e}"
        );
    }
    // Without noise the base parameters come out to rounding.
    let model = bundled("ur5e");
    let g = gravity();
    let base = identify::base_params(&model, &g).unwrap();
    let e = identify::excitation(&model, &g, &base, &ExcitationSpec::default()).unwrap();
    let (truth, _) = perturbed_masses(&model_params(&model), 0.2, 9);
    let t: Vec<f64> = (0..500).map(|k| k as f64 * 0.02).collect();
    let samples = measure(&model, &g, &truth, &e.trajectory, &t).unwrap();
    let (yb, tau) = stack_base(&model, &g, &base, &samples).unwrap();
    let est = least_squares(&yb, &tau, 6, None).unwrap();
    let beta = base.of(&truth);
    let d = rel_diff(est.beta.as_slice(), &beta);
    assert!(d < 1e-9, "noise-free estimate off by {d:e}");
}

#[test]
fn the_noise_estimate_of_the_two_step_fit_matches_the_noise() {
    let model = bundled("ur5e");
    let g = gravity();
    let base = identify::base_params(&model, &g).unwrap();
    let e = identify::excitation(&model, &g, &base, &ExcitationSpec::default()).unwrap();
    let truth = model_params(&model);
    let t: Vec<f64> = (0..1000).map(|k| k as f64 * 0.01).collect();
    let mut samples = measure(&model, &g, &truth, &e.trajectory, &t).unwrap();
    let sigma = [0.5, 1.0, 0.3, 0.05, 0.02, 0.01];
    add_noise(&mut samples, &sigma, 77);
    let (yb, tau) = stack_base(&model, &g, &base, &samples).unwrap();
    let est = least_squares(&yb, &tau, 6, None).unwrap();
    assert!(est.sigma_estimated);
    for (s, want) in est.sigma.iter().zip(sigma) {
        // 1000 residuals per joint: the estimate's relative spread is ≈ 1/√2000 ≈ 2.2 %.
        assert!((s / want - 1.0).abs() < 0.1, "σ estimated {s}, true {want}");
    }
}
