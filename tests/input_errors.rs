//! Every bad input gives one clear message and no panic.
//!
//! One test per file of the corpus `tests/bad_urdf/`: the CLI (`symdyn info FILE`
//! and `symdyn generate FILE`) exits non-zero and prints exactly one line on
//! stderr, `error: FILE: ELEMENT: PROBLEM`, naming the file, the element at
//! fault and the problem, and never "panicked at". `generate` writes nothing to
//! stdout when it fails. A last group checks the kind the library reports for
//! each file (`ModelErrorKind`), which is what programs match on.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use symdyn::codegen::{GenerateError, GenerateErrorKind as G, Options, generate};
use symdyn::runtime::{Model, ModelErrorKind as K};

fn corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/bad_urdf")
        .join(name)
}

fn symdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .output()
        .expect("the symdyn binary runs")
}

/// Runs `symdyn ARGS` and checks it refuses with one `error: FILE: ELEMENT…PHRASE…` line.
fn check_refused(args: &[&str], file: &str, element: &str, phrase: &str) -> String {
    let out = symdyn(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !out.status.success(),
        "symdyn {args:?} succeeded; stderr:\n{stderr}"
    );
    assert_eq!(
        out.status.code(),
        Some(1),
        "symdyn {args:?}: exit status 1 (an error, not a crash)"
    );
    assert!(
        !stderr.contains("panicked at"),
        "symdyn {args:?} panicked:\n{stderr}"
    );
    assert_eq!(
        stderr.lines().count(),
        1,
        "symdyn {args:?}: exactly one line on stderr, got:\n{stderr}"
    );
    let prefix = format!("error: {file}: {element}");
    assert!(
        stderr.starts_with(&prefix),
        "symdyn {args:?}: stderr starts with `{prefix}`, got:\n{stderr}"
    );
    assert!(
        stderr.contains(phrase),
        "symdyn {args:?}: stderr mentions `{phrase}`, got:\n{stderr}"
    );
    if args[0] == "generate" {
        assert!(
            out.stdout.is_empty(),
            "symdyn {args:?}: a failed generate prints no code"
        );
    }
    stderr
}

/// `symdyn info FILE` and `symdyn generate FILE` both refuse the corpus file.
fn refused(name: &str, element: &str, phrase: &str) {
    let path = corpus(name);
    let file = path.to_str().unwrap();
    for cmd in ["info", "generate"] {
        check_refused(&[cmd, file], file, element, phrase);
    }
}

macro_rules! corpus_case {
    ($($test:ident: $file:literal, $element:literal, $phrase:literal;)*) => {
        $(
            #[test]
            fn $test() {
                refused($file, $element, $phrase);
            }
        )*
    };
}

corpus_case! {
    not_xml: "not_xml.urdf", "XML at line 1, column 1", "is not XML";
    not_urdf: "not_urdf.urdf", "<html> (line 3)", "not URDF";
    empty_file: "empty.urdf", "file", "is empty";
    not_utf8: "not_utf8.urdf", "file", "UTF-8";
    truncated: "truncated.urdf", "<joint> (line 6)", "is never closed";
    second_root: "second_root.urdf", "<robot> (line 6)", "second root element";
    deep_nesting: "deep_nesting.urdf", "<a>", "nested more than 32";
    unknown_entity: "unknown_entity.urdf", "<link> (line 4)", "unrecognized entity";
    no_links: "no_links.urdf", "robot", "has no <link> elements";
    link_without_name: "link_without_name.urdf", "link (line 5)", "has no name attribute";
    joint_without_child: "joint_without_child.urdf", "joint \"j1\" (line 12)", "has no <child";
    missing_link: "missing_link.urdf", "joint \"j2\" (line 26)", "child link \"ghost\", which does not exist";
    two_parents: "two_parents.urdf", "link \"l2\"", "is the child of two joints, \"j2\" and \"j3\"";
    cycle: "cycle.urdf", "robot", "form a cycle";
    cycle_no_root: "cycle_no_root.urdf", "robot", "every link has a parent";
    several_roots: "several_roots.urdf", "robot", "has 2 root links (\"base\", \"stray\")";
    floating_joint: "floating_joint.urdf", "joint \"j2\"", "type floating, which symdyn does not model";
    planar_joint: "planar_joint.urdf", "joint \"j2\"", "type planar, which symdyn does not model";
    spherical_joint: "spherical_joint.urdf", "joint \"j2\"", "type spherical, which symdyn does not model";
    unknown_joint_type: "unknown_joint_type.urdf", "joint \"j2\"", "\"hinge\", which is not a URDF joint type";
    zero_axis: "zero_axis.urdf", "joint \"j2\"", "has zero length";
    nan_axis: "nan_axis.urdf", "joint \"j2\" <axis> (line 30)", "contains NaN";
    inf_axis: "inf_axis.urdf", "joint \"j2\" <axis>", "contains an infinity";
    junk_in_vector: "junk_in_vector.urdf", "joint \"j2\" <axis>", "\"junk\", which is not a number";
    wrong_count: "wrong_count.urdf", "joint \"j1\" <origin>", "has 2 numbers; expected 3";
    nan_origin: "nan_origin.urdf", "joint \"j1\" <origin>", "contains NaN";
    inf_origin: "inf_origin.urdf", "joint \"j2\" <origin>", "rpy=\"0 -inf 0\" contains an infinity";
    nan_mass: "nan_mass.urdf", "link \"l2\" <mass>", "contains NaN";
    overflow_mass: "overflow_mass.urdf", "link \"l1\" <mass>", "overflows a 64-bit float";
    nan_inertia: "nan_inertia.urdf", "link \"l1\" <inertia>", "ixx=\"nan\" contains NaN";
    inf_inertia: "inf_inertia.urdf", "link \"l2\" <inertia>", "contains an infinity";
    nan_com: "nan_com.urdf", "link \"l1\" <origin>", "contains NaN";
    nan_limit: "nan_limit.urdf", "joint \"j1\" <limit>", "lower=\"NaN\" contains NaN";
    inf_limit: "inf_limit.urdf", "joint \"j2\" <limit>", "upper=\"inf\" contains an infinity";
    nan_velocity: "nan_velocity.urdf", "joint \"j2\" <limit>", "velocity=\"nan\" contains NaN";
    negative_velocity: "negative_velocity.urdf", "joint \"j2\" <limit>", "velocity is -2; it must be ≥ 0";
    limits_reversed: "limits_reversed.urdf", "joint \"j1\" <limit>", "lower 1.5 is above upper -1.5";
    negative_mass: "negative_mass.urdf", "link \"l2\"", "mass cannot be negative";
    mimic_cycle: "mimic_cycle.urdf", "joint \"j1\"", "follow each other in a cycle";
    duplicate_link: "duplicate_link.urdf", "link \"l1\" (line 33)", "is defined twice (first at line 5)";
    duplicate_joint: "duplicate_joint.urdf", "joint \"j1\" (line 40)", "is defined twice (first at line 19)";
    two_origins: "two_origins.urdf", "joint \"j2\"", "second <origin> (the first is at line 29)";
    no_moving_joints: "no_moving_joints.urdf", "robot", "has no moving joints";
    massless_dynamics: "massless.urdf", "robot", "the mass matrix is singular";
    overflow_while_generating: "overflow_energy.urdf", "robot", "overflows a 64-bit float";
}

#[test]
fn missing_file() {
    let path = corpus("does_not_exist.urdf");
    let file = path.to_str().unwrap();
    for cmd in ["info", "generate"] {
        check_refused(&[cmd, file], file, "file", "cannot read: No such file");
    }
}

#[test]
fn directory_instead_of_file() {
    let path = corpus("");
    let file = path.to_str().unwrap();
    check_refused(&["info", file], file, "file", "cannot read");
}

#[test]
fn tip_that_does_not_exist() {
    let path = corpus("tip_target.urdf");
    let file = path.to_str().unwrap();
    for cmd in ["info", "generate"] {
        check_refused(
            &[cmd, file, "--tip", "nope"],
            file,
            "link \"nope\"",
            "no such link; links are: base, l1, l2, mount",
        );
    }
}

#[test]
fn tip_fixed_to_the_root() {
    let path = corpus("tip_target.urdf");
    let file = path.to_str().unwrap();
    for cmd in ["info", "generate"] {
        check_refused(
            &[cmd, file, "--tip", "mount"],
            file,
            "link \"mount\"",
            "is fixed to the root link",
        );
    }
}

/// A serial chain of `n` revolute joints.
fn chain(n: usize) -> String {
    let mut s = String::from("<robot name=\"chain\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        s.push_str(&format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"0.05 0 0\"/><mass value=\"1\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n\
             <joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0.1 0 0\"/><axis xyz=\"0 {} {}\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1,
            i % 2,
            (i + 1) % 2
        ));
    }
    s.push_str("</robot>\n");
    s
}

/// Larger than the generator's limit: refused at once with a message, not
/// after minutes and gigabytes (64 joints take ~74 s and ~10 GB to generate).
#[test]
fn robot_larger_than_the_codegen_limit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("chain65.urdf");
    std::fs::write(&path, chain(65)).unwrap();
    let file = path.to_str().unwrap();
    let started = std::time::Instant::now();
    for cmd in ["info", "generate"] {
        check_refused(
            &[cmd, file],
            file,
            "robot",
            "has 65 moving joints, more than the generator's limit of 64",
        );
    }
    assert!(
        started.elapsed().as_secs() < 30,
        "refused without generating anything"
    );
}

#[test]
fn output_into_a_missing_directory() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("no/such/dir/robot.rs");
    let out = target.to_str().unwrap();
    let stderr = check_refused(
        &["generate", "--robot", "planar2r", "-o", out],
        out,
        "cannot write",
        "does not exist",
    );
    assert!(stderr.contains(dir.path().join("no/such/dir").to_str().unwrap()));
    assert!(!dir.path().join("no").exists(), "nothing created");
}

#[test]
fn output_onto_a_directory() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    check_refused(
        &["generate", "--robot", "planar2r", "-o", out],
        out,
        "cannot write",
        "is a directory",
    );
    let parent = dir.path().parent().unwrap();
    let stray = parent.join(format!(
        ".{}.tmp",
        dir.path().file_name().unwrap().to_string_lossy()
    ));
    assert!(!stray.exists(), "no temporary file left behind");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn gravity_not_finite() {
    for g in [["nan", "0", "0"], ["0", "inf", "0"], ["0", "0", "1e999"]] {
        let out = symdyn(&[
            "generate",
            "--robot",
            "planar2r",
            "--gravity",
            g[0],
            g[1],
            g[2],
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && out.stdout.is_empty());
        assert!(!stderr.contains("panicked at"), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.starts_with("error: planar2r.urdf: option gravity: ")
                && stderr.contains("is not finite"),
            "{stderr}"
        );
    }
}

#[test]
fn gravity_not_a_number() {
    let out = symdyn(&[
        "generate",
        "--robot",
        "planar2r",
        "--gravity",
        "x",
        "0",
        "0",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(!stderr.contains("panicked at"), "{stderr}");
    assert!(stderr.contains("invalid value 'x'"), "{stderr}");
}

/// What the checks must not refuse: a huge but valid axis is a direction
/// (its norm overflows unless scaled first), and a massless robot still has
/// kinematics.
#[test]
fn valid_edge_cases_are_accepted() {
    let path = corpus("huge_axis.urdf");
    let out = symdyn(&["info", path.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("[0.707, 0.707, 0.000]"));

    let path = corpus("massless.urdf");
    let out = symdyn(&["generate", "--kinematics-only", path.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("pub fn fk("));
}

/// The kind of every corpus file's error, through the library.
#[test]
fn error_kinds() {
    // Model kinds come from loading, generator kinds from generating.
    let cases: &[(&str, G)] = &[
        ("not_xml.urdf", G::Model(K::Parse)),
        ("not_urdf.urdf", G::Model(K::Parse)),
        ("empty.urdf", G::Model(K::Parse)),
        ("not_utf8.urdf", G::Model(K::Io)),
        ("truncated.urdf", G::Model(K::Parse)),
        ("second_root.urdf", G::Model(K::Parse)),
        ("deep_nesting.urdf", G::Model(K::Parse)),
        ("unknown_entity.urdf", G::Model(K::Parse)),
        ("no_links.urdf", G::Model(K::Roots)),
        ("link_without_name.urdf", G::Model(K::Parse)),
        ("joint_without_child.urdf", G::Model(K::Parse)),
        ("missing_link.urdf", G::Model(K::MissingLink)),
        ("two_parents.urdf", G::Model(K::TwoParents)),
        ("cycle.urdf", G::Model(K::Cycle)),
        ("cycle_no_root.urdf", G::Model(K::Cycle)),
        ("several_roots.urdf", G::Model(K::Roots)),
        ("floating_joint.urdf", G::Model(K::UnsupportedJoint)),
        ("planar_joint.urdf", G::Model(K::UnsupportedJoint)),
        ("spherical_joint.urdf", G::Model(K::UnsupportedJoint)),
        ("unknown_joint_type.urdf", G::Model(K::Parse)),
        ("zero_axis.urdf", G::Model(K::ZeroAxis)),
        ("nan_axis.urdf", G::Model(K::NonFinite)),
        ("inf_axis.urdf", G::Model(K::NonFinite)),
        ("junk_in_vector.urdf", G::Model(K::Parse)),
        ("wrong_count.urdf", G::Model(K::Parse)),
        ("nan_origin.urdf", G::Model(K::NonFinite)),
        ("inf_origin.urdf", G::Model(K::NonFinite)),
        ("nan_mass.urdf", G::Model(K::NonFinite)),
        ("overflow_mass.urdf", G::Model(K::NonFinite)),
        ("nan_inertia.urdf", G::Model(K::NonFinite)),
        ("inf_inertia.urdf", G::Model(K::NonFinite)),
        ("nan_com.urdf", G::Model(K::NonFinite)),
        ("nan_limit.urdf", G::Model(K::NonFinite)),
        ("inf_limit.urdf", G::Model(K::NonFinite)),
        ("nan_velocity.urdf", G::Model(K::NonFinite)),
        ("negative_velocity.urdf", G::Model(K::InvalidLimits)),
        ("limits_reversed.urdf", G::Model(K::InvalidLimits)),
        ("negative_mass.urdf", G::Model(K::InvalidInertia)),
        ("mimic_cycle.urdf", G::Model(K::Mimic)),
        ("duplicate_link.urdf", G::Model(K::DuplicateName)),
        ("duplicate_joint.urdf", G::Model(K::DuplicateName)),
        ("two_origins.urdf", G::Model(K::Parse)),
        ("no_moving_joints.urdf", G::NoMovingJoints),
        ("massless.urdf", G::SingularMassMatrix),
        ("overflow_energy.urdf", G::NonFinite),
        ("does_not_exist.urdf", G::Model(K::Io)),
    ];
    for &(name, kind) in cases {
        let err = Model::from_urdf_file(corpus(name))
            .map_err(GenerateError::from)
            .and_then(|m| generate(&m, &Options::default()).map(|_| ()))
            .expect_err(name);
        assert_eq!(err.kind, kind, "{name}: {err}");
        assert_eq!(err.file, corpus(name).display().to_string(), "{name}");
    }
    // Every corpus file is listed (the valid helpers aside).
    let listed: Vec<&str> = cases.iter().map(|c| c.0).collect();
    for entry in std::fs::read_dir(corpus("")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        // Non-physical inertias load with a warning; `strict_refuses_…` covers them.
        let strict_only = ["inertia_not_psd.urdf", "inertia_triangle.urdf"];
        if name != "tip_target.urdf"
            && name != "huge_axis.urdf"
            && !strict_only.contains(&name.as_str())
        {
            assert!(
                listed.contains(&name.as_str()),
                "{name} has no expected kind"
            );
        }
    }

    let model = Model::from_urdf_file(corpus("tip_target.urdf")).unwrap();
    for (tip, kind) in [("nope", K::UnknownTip), ("mount", K::UnknownTip)] {
        let kind = G::Model(kind);
        let opts = Options {
            tips: vec![tip.into()],
            ..Options::default()
        };
        assert_eq!(generate(&model, &opts).unwrap_err().kind, kind);
    }
    let big = Model::from_urdf_str(&chain(65), "chain65.urdf").unwrap();
    assert_eq!(
        generate(&big, &Options::default()).unwrap_err().kind,
        G::TooLarge
    );
}

/// A non-physical inertia is a warning by default and an error with
/// `--strict` (CLI) or `Options::strict` (library), with the same message.
#[test]
fn strict_refuses_non_physical_inertias_that_otherwise_warn() {
    for (name, link, phrase) in [
        (
            "inertia_not_psd.urdf",
            "link \"l1\"",
            "not positive semi-definite",
        ),
        (
            "inertia_triangle.urdf",
            "link \"l2\"",
            "triangle inequality",
        ),
    ] {
        let file = corpus(name);
        let file = file.to_str().unwrap();
        for cmd in ["info", "generate"] {
            check_refused(&[cmd, "--strict", file], file, link, phrase);
            let out = symdyn(&[cmd, file]);
            assert!(out.status.success(), "{cmd} {name} without --strict");
            let stderr = String::from_utf8_lossy(&out.stderr);
            let warning = format!("warning: {file}: {link}");
            assert!(
                stderr.starts_with(&warning) && stderr.contains(phrase),
                "{stderr}"
            );
            assert_eq!(stderr.lines().count(), 1, "{stderr}");
        }
        let model = Model::from_urdf_file(corpus(name)).unwrap();
        assert_eq!(model.warnings()[0].kind, K::InvalidInertia);
        let strict = Options {
            strict: true,
            ..Options::default()
        };
        let err = generate(&model, &strict).unwrap_err();
        assert_eq!(err.kind, G::Model(K::InvalidInertia), "{err}");
    }
}

/// Messages stay on one line even when names carry newlines.
#[test]
fn messages_are_one_line_whatever_the_names() {
    let text = "<robot name=\"r\"><link name=\"a&#10;b\"/><link name=\"c&#10;d\"/></robot>";
    let err = Model::from_urdf_str(text, "x\ny.urdf").unwrap_err();
    let shown = err.to_string();
    assert_eq!(shown.lines().count(), 1, "{shown}");
    assert!(shown.contains("x\\ny.urdf"), "{shown}");
    assert_eq!(err.kind, K::Roots);
}

/// A reader that goes away (`symdyn info | head`) is not a panic.
#[test]
fn closed_stdout_is_not_a_panic() {
    use std::process::Stdio;
    for args in [
        &["info", "--robot", "panda"][..],
        &["generate", "--robot", "panda"][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_symdyn"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked at"), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: quiet: {stderr}");
    }
}
