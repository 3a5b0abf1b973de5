//! The generator's floating-base expressions (a model loaded with `Base::Floating`) on
//! random floating trees (chains and trees of 1..=6 joints: revolute,
//! continuous, prismatic, fixed joints merged, rotated inertias; every tip),
//! interpreted numerically and compared with the generic floating-base
//! reference (`symdyn_runtime::floating`) and with identities of mechanics
//! (`RNE = M v̇ + C v + g`, `FD(ID) = v̇`, `A_G v` = the momentum
//! summed body by body, `½ vᵀ M v` = kinetic energy). Emission itself is
//! checked by the compiled bundled quadruped (tests/floating_robots.rs).
//!
//! Tolerance: the two sides are the same quantities by different algorithms,
//! in floating point; 1e-10 relative to the largest entry (rounding is 1e-14).

// Index loops mirror the formulas (J[r][c], M[i][j]).
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use symdyn_codegen::{CoriolisForm, GenerateErrorKind, Lowered, Options, generate, lower};
use symdyn_runtime::Base;
use symdyn_runtime::Model;
use symdyn_runtime::dispatch_floating;
use symdyn_runtime::floating;
use symdyn_runtime::testing::{RandomRobotSpec, random_configuration, random_urdf, rng};

fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn row_major<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<f64> {
    (0..R)
        .flat_map(|r| (0..C).map(move |c| m[(r, c)]))
        .collect()
}

fn opts() -> Options {
    Options {
        tips: vec!["all".into()],
        ..Options::default()
    }
}

fn check<const NQ: usize, const NV: usize>(model: &Model, r: &mut ChaCha8Rng) {
    let lowered: Lowered = lower(model, &opts()).unwrap();
    let names: Vec<&str> = lowered.specs.iter().map(|s| s.name.as_str()).collect();
    for f in [
        "mass_matrix",
        "gravity",
        "inverse_dynamics",
        "forward_dynamics",
        "kinetic_energy",
        "potential_energy",
        "centroidal_momentum_matrix",
        "coriolis_matrix",
    ] {
        assert!(names.contains(&f), "{f} missing: {names:?}");
    }
    assert!(!names.contains(&"christoffel"));
    let g = Vector3::new(0.0, 0.0, -9.81);
    for _ in 0..8 {
        let q = SVector::<f64, NQ>::from_column_slice(&random_configuration(r, model, 2.0));
        let v = SVector::<f64, NV>::from_fn(|_, _| r.random_range(-2.0..2.0));
        let a = SVector::<f64, NV>::from_fn(|_, _| r.random_range(-5.0..5.0));
        let tau = SVector::<f64, NV>::from_fn(|_, _| r.random_range(-10.0..10.0));
        let eval = |name: &str, args: &[&[f64]]| lowered.eval(name, args).unwrap();
        let (qs, vs, as_, ts) = (q.as_slice(), v.as_slice(), a.as_slice(), tau.as_slice());
        let m = floating::crba::<NQ, NV>(model, &q);
        let mut checks: Vec<(String, Vec<f64>, Vec<f64>)> = vec![
            (
                "mass_matrix".into(),
                eval("mass_matrix", &[qs]),
                row_major(&m),
            ),
            (
                "gravity".into(),
                eval("gravity", &[qs]),
                floating::generalized_gravity::<NQ, NV>(model, &g, &q)
                    .as_slice()
                    .to_vec(),
            ),
            (
                "inverse_dynamics".into(),
                eval("inverse_dynamics", &[qs, vs, as_]),
                floating::rnea(model, &g, &q, &v, &a).as_slice().to_vec(),
            ),
            (
                "forward_dynamics".into(),
                eval("forward_dynamics", &[qs, vs, ts]),
                floating::forward_dynamics(model, &g, &q, &v, &tau)
                    .unwrap()
                    .as_slice()
                    .to_vec(),
            ),
            (
                "coriolis_matrix".into(),
                eval("coriolis_matrix", &[qs, vs]),
                row_major(&floating::coriolis_matrix::<NQ, NV>(model, &q, &v)),
            ),
            (
                "kinetic_energy".into(),
                eval("kinetic_energy", &[qs, vs]),
                vec![0.5 * v.dot(&(m * v))],
            ),
            (
                "potential_energy".into(),
                eval("potential_energy", &[qs]),
                vec![floating::potential_energy::<NQ, NV>(model, &g, &q)],
            ),
            (
                "centroidal_momentum_matrix".into(),
                eval("centroidal_momentum_matrix", &[qs]),
                row_major(&floating::centroidal_momentum_matrix::<NQ, NV>(model, &q)),
            ),
        ];
        // A_G v against the momentum summed body by body.
        let ag = eval("centroidal_momentum_matrix", &[qs]);
        let agv: Vec<f64> = (0..6)
            .map(|r| (0..NV).map(|c| ag[r * NV + c] * v[c]).sum())
            .collect();
        checks.push((
            "A_G v".into(),
            agv,
            floating::centroidal_momentum(model, &q, &v)
                .as_slice()
                .to_vec(),
        ));
        // FD(ID) = v̇, generated on both sides.
        let id = eval("inverse_dynamics", &[qs, vs, as_]);
        checks.push((
            "FD(ID)".into(),
            eval("forward_dynamics", &[qs, vs, &id]),
            as_.to_vec(),
        ));
        // RNE(q, v, a) − RNE(q, v, 0) = M a, generated on both sides.
        let zero = [0.0; NV];
        let bias = eval("inverse_dynamics", &[qs, vs, &zero]);
        let mg = eval("mass_matrix", &[qs]);
        let ma: Vec<f64> = (0..NV)
            .map(|i| (0..NV).map(|j| mg[i * NV + j] * a[j]).sum())
            .collect();
        checks.push((
            "RNE − bias = M a".into(),
            id.iter().zip(&bias).map(|(x, y)| x - y).collect(),
            ma,
        ));
        for (t, tip) in lowered.tips.iter().enumerate() {
            let suffix = if lowered.tips.len() > 1 {
                format!(
                    "_{}",
                    lowered
                        .specs
                        .iter()
                        .filter(|s| s.name.starts_with("fk_") && !s.name.starts_with("fk_jacobian"))
                        .nth(t)
                        .unwrap()
                        .name
                        .trim_start_matches("fk_")
                )
            } else {
                String::new()
            };
            let (pose, jac) = floating::fk_jacobian::<NQ, NV>(model, tip, &q);
            checks.push((
                format!("fk{suffix}"),
                eval(&format!("fk{suffix}"), &[qs]),
                pose.to_homogeneous().iter().flatten().copied().collect(),
            ));
            checks.push((
                format!("jacobian{suffix}"),
                eval(&format!("jacobian{suffix}"), &[qs]),
                row_major(&jac),
            ));
        }
        for (name, got, want) in checks {
            let e = rel(&got, &want);
            assert!(
                e < 1e-10,
                "{name}: relative error {e:e}\n got {got:?}\nwant {want:?}"
            );
        }
    }
}

#[test]
fn generated_floating_base_matches_the_generic_reference() {
    let mut r = rng(21);
    for dof in 1..=6 {
        for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
            let urdf = random_urdf(&mut r, &spec);
            let model = Model::from_urdf_str_with_base(&urdf, "<random>", Base::Floating).unwrap();
            dispatch_floating!(dof, check::<NQ, NV>(&model, &mut r));
        }
    }
}

#[test]
fn floating_base_signatures_use_nq_and_nv() {
    let urdf = random_urdf(&mut rng(3), &RandomRobotSpec::chain(2));
    let model = Model::from_urdf_str_with_base(&urdf, "r.urdf", Base::Floating).unwrap();
    let src = generate(&model, &opts()).unwrap().source;
    assert!(src.contains("pub const NQ: usize = 9;"), "{src}");
    assert!(src.contains("pub const NV: usize = 8;"));
    assert!(src.contains("pub fn mass_matrix(q: &[f64; NQ]) -> [[f64; NV]; NV]"));
    assert!(src.contains(
        "pub fn inverse_dynamics(q: &[f64; NQ], qd: &[f64; NV], qdd: &[f64; NV]) -> [f64; NV]"
    ));
    assert!(
        src.contains("-> [[f64; NV]; 6]"),
        "jacobian and A_G are 6 × NV"
    );
    assert!(!src.contains("DOF"));
    // The quaternion is used as given: no square root, no division by its norm.
    let fk = src
        .split("pub fn fk(")
        .nth(1)
        .unwrap()
        .split("\n}\n")
        .next()
        .unwrap();
    assert!(!fk.contains("sqrt") && !fk.contains(" / "), "{fk}");
    assert!(!fk.contains(" if "), "branch-free");
}

/// The model decides the base: the same options give a fixed-base module
/// for a fixed model and a floating-base one for a floating model, and what
/// a floating base cannot take (the parameters, the Christoffel and
/// momentum forms of `C`) is refused with the option named.
#[test]
fn the_model_decides_the_base() {
    let urdf = random_urdf(&mut rng(4), &RandomRobotSpec::chain(2));
    let fixed = Model::from_urdf_str(&urdf, "r.urdf").unwrap();
    let floating = Model::from_urdf_str_with_base(&urdf, "r.urdf", Base::Floating).unwrap();
    let names = |model: &Model, opts: &Options| -> Vec<String> {
        lower(model, opts)
            .unwrap()
            .specs
            .iter()
            .map(|s| s.name.clone())
            .collect()
    };
    let on_fixed = names(&fixed, &opts());
    let on_floating = names(&floating, &opts());
    assert!(on_fixed.iter().any(|n| n == "christoffel"));
    assert!(!on_fixed.iter().any(|n| n == "centroidal_momentum_matrix"));
    assert!(!on_floating.iter().any(|n| n == "christoffel"));
    assert!(
        on_floating
            .iter()
            .any(|n| n == "centroidal_momentum_matrix")
    );
    let e = lower(
        &floating,
        &Options {
            parameters: true,
            ..opts()
        },
    )
    .err()
    .unwrap();
    assert_eq!(e.kind, GenerateErrorKind::Unsupported);
    assert!(
        e.to_string().contains("parameters") && e.to_string().contains("derivatives do work"),
        "{e}"
    );
    for form in [CoriolisForm::Christoffel, CoriolisForm::Momentum] {
        let e = lower(
            &floating,
            &Options {
                coriolis: form,
                ..opts()
            },
        )
        .err()
        .unwrap();
        assert_eq!(e.kind, GenerateErrorKind::Unsupported);
        assert!(
            e.to_string().contains("r.urdf") && e.to_string().contains("Options::coriolis"),
            "{e}"
        );
    }
    // The derivatives and the composite form are accepted.
    for opts in [
        Options {
            derivatives: true,
            ..opts()
        },
        Options {
            coriolis: CoriolisForm::Composite,
            ..opts()
        },
    ] {
        lower(&floating, &opts).unwrap();
    }
}

/// Both formulations of the floating-base Coriolis matrix, body by body
/// (`floating_coriolis`) and summed over subtrees (`coriolis_composite`),
/// whichever the generator takes: against each other and `C v = ID(q, v, 0) − g(q)`
/// (the RNE, generated) on random floating chains and trees, the quadruped,
/// the humanoid and a gripper arm with mimic joints; against the runtime's
/// `floating::coriolis_matrix` wherever that applies (no mimic joints).
#[test]
fn both_floating_coriolis_formulations_match() {
    use symdyn_codegen::kinematics::SymModel;
    use symdyn_codegen::{Arg, coriolis_composite, floating_coriolis};
    fn one<const NQ: usize, const NV: usize>(model: &Model, r: &mut ChaCha8Rng) {
        let mut sm = SymModel::new(model);
        let composite = coriolis_composite::coriolis_matrix(&mut sm);
        let body_level = floating_coriolis::coriolis_matrix(&mut sm);
        let lowered = lower(model, &opts()).unwrap();
        for _ in 0..4 {
            let q = SVector::<f64, NQ>::from_column_slice(&random_configuration(r, model, 2.0));
            let v = SVector::<f64, NV>::from_fn(|_, _| r.random_range(-2.0..2.0));
            let at = |ids: &[symdyn_codegen::expr::Id]| {
                sm.g.eval(ids, |input| match Arg::from_id(input.arg) {
                    Arg::Q => q[input.index as usize],
                    Arg::Qd => v[input.index as usize],
                    other => unreachable!("C reads q and v, not {other:?}"),
                })
            };
            let (a, b) = (at(&composite), at(&body_level));
            assert!(
                rel(&a, &b) < 1e-12,
                "composite against body-level: {:e}",
                rel(&a, &b)
            );
            let (qs, vs, zero) = (q.as_slice(), v.as_slice(), [0.0; NV]);
            let id = lowered.eval("inverse_dynamics", &[qs, vs, &zero]).unwrap();
            let g = lowered.eval("gravity", &[qs]).unwrap();
            let bias: Vec<f64> = id.iter().zip(&g).map(|(x, y)| x - y).collect();
            let cv: Vec<f64> = (0..NV)
                .map(|i| (0..NV).map(|j| a[i * NV + j] * v[j]).sum())
                .collect();
            assert!(
                rel(&cv, &bias) < 1e-10,
                "C v against the bias: {:e}",
                rel(&cv, &bias)
            );
            if model.mimic_joints().next().is_none() {
                let want = row_major(&floating::coriolis_matrix::<NQ, NV>(model, &q, &v));
                assert!(
                    rel(&a, &want) < 1e-10,
                    "against the runtime: {:e}",
                    rel(&a, &want)
                );
            }
        }
    }
    let mut r = rng(22);
    for dof in 1..=6 {
        for spec in [RandomRobotSpec::chain(dof), RandomRobotSpec::tree(dof)] {
            let urdf = random_urdf(&mut r, &spec);
            let model = Model::from_urdf_str_with_base(&urdf, "<random>", Base::Floating).unwrap();
            dispatch_floating!(dof, one::<NQ, NV>(&model, &mut r));
        }
    }
    let load = |path: String| Model::from_urdf_file_with_base(&path, Base::Floating).unwrap();
    let dir = env!("CARGO_MANIFEST_DIR");
    one::<19, 18>(
        &load(format!("{dir}/generated/robots/quadruped.urdf")),
        &mut r,
    );
    one::<38, 37>(
        &load(format!("{dir}/generated/robots/humanoid.urdf")),
        &mut r,
    );
    let gripper = load(format!("{dir}/tests/data/gripper_arm.urdf"));
    assert!(gripper.mimic_joints().next().is_some());
    one::<13, 12>(&gripper, &mut r);
}
