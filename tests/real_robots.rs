//! Robot files written the way vendors and labs ship them (`tests/data/`):
//! CAD-exported inertias with rounding noise, a placeholder and a
//! triangle-violating link; a gripper with a mimic finger and a chain of two
//! mimics; meshes without filenames, simulator tags and namespaced
//! extensions; a four-legged tree and a two-armed torso. Each loads with the
//! expected warnings, generates for every leaf, compiles, and agrees with the
//! generic runtime — for mimic joints through the independent computation
//! `M_r = Sᵀ M S`, `τ_r = Sᵀ τ` on the model without the constraint.

use std::path::{Path, PathBuf};
use std::process::Command;

use nalgebra::{DMatrix, DVector};
use rand::Rng;
use symdyn::codegen::{GenerateErrorKind, Lowered, Options, generate, lower, sanitize_ident};
use symdyn::runtime::testing::rng;
use symdyn::runtime::{
    Dynamics, GenericRobot, JointVector, Kinematics, Model, ModelErrorKind, dispatch_dof,
};

const ROBOTS: &[&str] = &[
    "cad_export_arm",
    "gripper_arm",
    "quadruped",
    "torso_two_arms",
];

fn path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/{name}.urdf"))
}

fn load(name: &str) -> Model {
    Model::from_urdf_file(path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn all_tips() -> Options {
    Options {
        tips: vec!["all".into()],
        ..Options::default()
    }
}

#[test]
fn vendor_files_load_with_exactly_the_expected_warnings() {
    // (file, [(element, kind, phrase)]).
    type Expected<'a> = &'a [(&'a str, ModelErrorKind, &'a str)];
    let expect: &[(&str, Expected)] = &[
        (
            "cad_export_arm",
            &[
                (
                    "link \"base_link\"",
                    ModelErrorKind::InvalidInertia,
                    "triangle inequality",
                ),
                (
                    "link \"sensor_mount\"",
                    ModelErrorKind::InvalidInertia,
                    "triangle inequality",
                ),
            ],
        ),
        (
            "gripper_arm",
            &[(
                "joint \"camera_fix\"",
                ModelErrorKind::Mimic,
                "means nothing; ignored",
            )],
        ),
        ("quadruped", &[]),
        ("torso_two_arms", &[]),
    ];
    for (name, warnings) in expect {
        let model = load(name);
        let got = model.warnings();
        assert_eq!(got.len(), warnings.len(), "{name}: {got:?}");
        for (w, (element, kind, text)) in got.iter().zip(warnings.iter()) {
            assert!(w.element.starts_with(element), "{name}: {w}");
            assert_eq!(w.kind, *kind, "{name}: {w}");
            assert!(w.problem.contains(text), "{name}: {w}");
        }
    }
    // Rounding noise on link2 (moments of 1e-19 next to 1e-2) is not a warning.
    assert!(
        !load("cad_export_arm")
            .warnings()
            .iter()
            .any(|w| w.element.contains("link2"))
    );
}

#[test]
fn strict_refuses_what_warns_and_the_cli_says_so() {
    let model = load("cad_export_arm");
    let strict = Options {
        strict: true,
        ..Options::default()
    };
    let err = generate(&model, &strict).unwrap_err();
    assert_eq!(
        err.kind,
        GenerateErrorKind::Model(ModelErrorKind::InvalidInertia),
        "{err}"
    );
    assert!(err.to_string().contains("link \"base_link\""), "{err}");
    assert!(generate(&model, &Options::default()).is_ok());

    let exe = env!("CARGO_BIN_EXE_symdyn");
    let file = path("cad_export_arm");
    let lenient = Command::new(exe)
        .arg("generate")
        .arg(&file)
        .output()
        .unwrap();
    assert!(lenient.status.success());
    let stderr = String::from_utf8_lossy(&lenient.stderr);
    assert_eq!(
        stderr
            .lines()
            .filter(|l| l.starts_with("warning: "))
            .count(),
        2,
        "{stderr}"
    );
    let refused = Command::new(exe)
        .args(["generate", "--strict"])
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("error: ") && stderr.contains("(refused: strict)"),
        "{stderr}"
    );
}

#[test]
fn mimic_joints_reduce_the_coordinates() {
    let model = load("gripper_arm");
    assert_eq!(model.dof(), 6, "j1..j4, finger_joint1, knuckle_joint");
    let source = generate(&model, &all_tips()).unwrap().source;
    assert!(source.contains(
        "pub const JOINT_NAMES: [&str; DOF] = [\n    \"j1\",\n    \"j2\",\n    \"j3\",\n    \"j4\",\n    \"finger_joint1\",\n    \"knuckle_joint\",\n];"
    ), "{}", &source[..3000]);
    // The chain inner_finger -> inner_knuckle -> knuckle composes: 0.5 (−q + 0.1).
    assert!(source.contains("(\"inner_finger_joint\", \"knuckle_joint\", -0.5, 0.05)"));
    assert!(source.contains("(\"finger_joint2\", \"finger_joint1\", 1.0, 0.0)"));

    // What is refused: a cycle, a missing source, a fixed source.
    let text = std::fs::read_to_string(path("gripper_arm")).unwrap();
    let with = |from: &str, to: &str| Model::from_urdf_str(&text.replace(from, to), "g.urdf");
    let cycle = with(
        "<mimic joint=\"knuckle_joint\" multiplier=\"-1\" offset=\"0.1\"/>",
        "<mimic joint=\"inner_finger_joint\"/>",
    )
    .unwrap_err();
    assert_eq!(cycle.kind, ModelErrorKind::Mimic);
    assert!(cycle.problem.contains("cycle"), "{cycle}");
    let missing = with("<mimic joint=\"finger_joint1\"", "<mimic joint=\"nope\"").unwrap_err();
    assert!(
        missing.problem.contains("\"nope\", which does not exist"),
        "{missing}"
    );
    let fixed = with(
        "<mimic joint=\"finger_joint1\"",
        "<mimic joint=\"tool_fix\"",
    )
    .unwrap_err();
    assert!(fixed.problem.contains("which is fixed"), "{fixed}");
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Row-major entries of a column-major nalgebra matrix.
fn rows(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

/// The generated expressions of `model` against the generic runtime on the
/// same tree without the mimic constraint, mapped through `S`.
fn agree<const N: usize>(model: &Model, lowered: &Lowered, seed: u64) {
    let full = model.without_mimics();
    let (s_rows, b) = model.mimic_map();
    let n = model.dof();
    let s = DMatrix::from_fn(N, n, |i, j| s_rows[i][j]);
    let robots: Vec<GenericRobot<N>> = lowered
        .tips
        .iter()
        .map(|t| GenericRobot::<N>::new(full.clone(), Some(&t.link)).unwrap())
        .collect();
    let robot = &robots[0];
    let mut r = rng(seed);
    for _ in 0..20 {
        let qr: Vec<f64> = model
            .independent_joints()
            .map(|j| r.random_range(j.lower.max(-3.0)..=j.upper.min(3.0)))
            .collect();
        let qdr: Vec<f64> = (0..n).map(|_| r.random_range(-2.0..2.0)).collect();
        let qddr: Vec<f64> = (0..n).map(|_| r.random_range(-4.0..4.0)).collect();
        let taur: Vec<f64> = (0..n).map(|_| r.random_range(-10.0..10.0)).collect();
        let lift = |x: &[f64], offset: bool| -> JointVector<N> {
            let v = &s * DVector::from_column_slice(x);
            JointVector::<N>::from_fn(|i, _| v[i] + if offset { b[i] } else { 0.0 })
        };
        let (q, qd, qdd) = (lift(&qr, true), lift(&qdr, false), lift(&qddr, false));
        let st = s.transpose();
        let reduce_v = |v: &JointVector<N>| {
            (&st * DVector::from_column_slice(v.as_slice()))
                .as_slice()
                .to_vec()
        };
        let reduce_m = |m: DMatrix<f64>| rows(&(&st * m * &s));
        let dm = |m: &nalgebra::SMatrix<f64, N, N>| DMatrix::from_column_slice(N, N, m.as_slice());
        let eval = |name: &str, args: &[&[f64]]| {
            lowered
                .eval(name, args)
                .unwrap_or_else(|| panic!("{name} is generated"))
        };
        let ctx = &model.source;
        let mut checks: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
        for (t, tip) in lowered.tips.iter().enumerate() {
            let suffix = if lowered.tips.len() > 1 {
                format!("_{}", sanitize_ident(&tip.link))
            } else {
                String::new()
            };
            let pose = robots[t].fk(&q).to_homogeneous();
            checks.push((
                format!("fk{suffix}"),
                eval(&format!("fk{suffix}"), &[&qr]),
                pose.iter().flatten().copied().collect(),
            ));
            let j = robots[t].jacobian(&q);
            let jr = DMatrix::from_column_slice(6, N, j.as_slice()) * &s;
            checks.push((
                format!("jacobian{suffix}"),
                eval(&format!("jacobian{suffix}"), &[&qr]),
                rows(&jr),
            ));
        }
        checks.push((
            "mass_matrix".into(),
            eval("mass_matrix", &[&qr]),
            reduce_m(dm(&robot.mass_matrix(&q))),
        ));
        checks.push((
            "gravity".into(),
            eval("gravity", &[&qr]),
            reduce_v(&robot.gravity(&q)),
        ));
        checks.push((
            "inverse_dynamics".into(),
            eval("inverse_dynamics", &[&qr, &qdr, &qddr]),
            reduce_v(&robot.inverse_dynamics(&q, &qd, &qdd)),
        ));
        checks.push((
            "coriolis_matrix".into(),
            eval("coriolis_matrix", &[&qr, &qdr]),
            reduce_m(dm(&robot.coriolis_matrix(&q, &qd))),
        ));
        checks.push((
            "kinetic_energy".into(),
            eval("kinetic_energy", &[&qr, &qdr]),
            vec![robot.kinetic_energy(&q, &qd)],
        ));
        checks.push((
            "potential_energy".into(),
            eval("potential_energy", &[&qr]),
            vec![robot.potential_energy(&q)],
        ));
        for (name, got, want) in checks {
            let e = rel(&got, &want);
            assert!(
                e < 1e-10,
                "{ctx}: {name} differs from the generic runtime by {e:e}"
            );
        }
        // Forward dynamics: the reduced equation of motion holds for its q̈,
        // checked with the full model's inverse dynamics.
        let fd = eval("forward_dynamics", &[&qr, &qdr, &taur]);
        let back = reduce_v(&robot.inverse_dynamics(&q, &qd, &lift(&fd, false)));
        let e = rel(&back, &taur);
        assert!(e < 1e-9, "{ctx}: Sᵀ ID(S FD(τ)) − τ = {e:e}");
    }
}

fn check(name: &str, seed: u64) {
    let model = load(name);
    let lowered = lower(&model, &all_tips()).unwrap();
    assert_eq!(
        lowered.tips.len(),
        model.tip_candidates().len(),
        "{name}: every leaf"
    );
    let full = model.without_mimics().dof();
    dispatch_dof!(full, agree::<N>(&model, &lowered, seed));
}

#[test]
fn vendor_files_agree_with_the_generic_runtime() {
    for (k, name) in ROBOTS.iter().enumerate() {
        check(name, 100 + k as u64);
    }
}

#[test]
fn vendor_files_generate_for_every_leaf_and_compile() {
    let dir = tempfile::tempdir().unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let jobs: Vec<_> = ROBOTS
        .iter()
        .map(|name| {
            let module = generate(&load(name), &all_tips()).unwrap();
            let src = dir.path().join(format!("{name}.rs"));
            std::fs::write(&src, &module.source).unwrap();
            let out = dir.path().join(name);
            std::fs::create_dir_all(&out).unwrap();
            let rustc = rustc.clone();
            std::thread::spawn(move || {
                let o = Command::new(rustc)
                    .args(["--edition", "2021", "--crate-type", "lib", "-D", "warnings"])
                    .arg("--out-dir")
                    .arg(&out)
                    .arg(&src)
                    .output()
                    .unwrap();
                (
                    o.status.success(),
                    String::from_utf8_lossy(&o.stderr).into_owned(),
                )
            })
        })
        .collect();
    for (name, job) in ROBOTS.iter().zip(jobs) {
        let (ok, stderr) = job.join().unwrap();
        assert!(ok, "{name} does not compile:\n{stderr}");
    }
}

/// The bundled humanoid (`generated/robots/humanoid.urdf`: 31 joints, five
/// leaves, rotated joint origins and inertia frames) loads without warnings
/// and every generated function, for every leaf, agrees with the generic
/// runtime (by interpretation of the graph; the compiled module is exercised
/// by `benches/pinocchio.rs` against Pinocchio).
#[test]
fn bundled_humanoid_agrees_with_the_generic_runtime() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/robots/humanoid.urdf");
    let model = Model::from_urdf_file(&path).unwrap();
    assert!(model.warnings.is_empty(), "{:?}", model.warnings);
    assert_eq!(model.dof(), 31);
    let lowered = lower(&model, &all_tips()).unwrap();
    assert_eq!(lowered.tips.len(), 5);
    agree::<31>(&model, &lowered, 18);
}
