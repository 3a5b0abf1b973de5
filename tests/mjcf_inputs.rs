//! Every bad MJCF input gives one clear error naming the file, the element
//! with its line, and the problem, and no panic: through the library
//! (`Model::from_file`, which tells MJCF by its `<mujoco>` root) and through
//! the CLI (`symdyn info FILE`: exit status 1, one `error:` line). The corpus
//! is `tests/bad_mjcf/`. The UR5e's MJCF twin loads to the URDF's model.

use std::path::{Path, PathBuf};
use std::process::Command;

use symdyn::model::{Model, ModelErrorKind as K};

fn corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/bad_mjcf")
        .join(name)
}

/// (file, kind, element as the message names it, a phrase of the problem)
const CASES: &[(&str, K, &str, &str)] = &[
    (
        "missing_include.xml",
        K::Io,
        "<include> (line 2)",
        "no_such_file.xml\", which cannot be read",
    ),
    (
        "unknown_class.xml",
        K::Parse,
        "joint \"j\" (line 9)",
        "names class \"amr\", which no <default class> defines",
    ),
    (
        "zero_quaternion.xml",
        K::Parse,
        "body \"link\" (line 3)",
        "zero quaternion",
    ),
    (
        "negative_mass.xml",
        K::InvalidInertia,
        "<inertial> of body \"link\" (line 5)",
        "mass cannot be negative",
    ),
    (
        "inertia_not_psd.xml",
        K::InvalidInertia,
        "<inertial> of body \"link\" (line 5)",
        "not positive semi-definite",
    ),
    (
        "unknown_joint_type.xml",
        K::UnsupportedJoint,
        "joint \"j\" (line 4)",
        "has type \"screw\"",
    ),
    (
        "free_joint_not_root.xml",
        K::UnsupportedJoint,
        "joint \"float\" (line 6)",
        "not a child of the world body",
    ),
    (
        "malformed_number.xml",
        K::Parse,
        "body \"link\" (line 3)",
        "\"0.1O\", which is not a number",
    ),
    (
        "not_finite.xml",
        K::NonFinite,
        "joint \"j\" (line 4)",
        "not a finite number",
    ),
    (
        "missing_mesh.xml",
        K::Io,
        "body \"link\" (line 6)",
        "mesh \"shell\"",
    ),
    (
        "truncated.xml",
        K::Parse,
        "XML at line",
        "is not well-formed XML",
    ),
    (
        "zero_axis.xml",
        K::ZeroAxis,
        "joint \"j\" (line 4)",
        "has zero length",
    ),
    (
        "two_trees.xml",
        K::Roots,
        "body \"door\" (line 7)",
        "symdyn models one tree",
    ),
];

#[test]
fn the_corpus_is_covered() {
    let mut files: Vec<String> = std::fs::read_dir(corpus(""))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut cases: Vec<String> = CASES.iter().map(|c| c.0.to_string()).collect();
    cases.sort();
    assert_eq!(files, cases, "one case per file of tests/bad_mjcf");
}

#[test]
fn each_bad_file_is_one_located_error() {
    for &(name, kind, element, phrase) in CASES {
        let path = corpus(name);
        let err = Model::from_file(&path).expect_err(name);
        let shown = err.to_string();
        assert_eq!(err.kind, kind, "{name}: {shown}");
        assert_eq!(err.file, path.display().to_string(), "{name}: {shown}");
        assert!(
            err.element.starts_with(element),
            "{name}: element {element}: {shown}"
        );
        assert!(
            shown.contains(phrase),
            "{name}: mentions `{phrase}`: {shown}"
        );
        assert_eq!(shown.lines().count(), 1, "{name}: one line");
    }
}

#[test]
fn the_cli_refuses_each_with_one_error_line() {
    for &(name, _, element, phrase) in CASES {
        let path = corpus(name);
        let file = path.display().to_string();
        let out = Command::new(env!("CARGO_BIN_EXE_symdyn"))
            .args(["info", &file])
            .output()
            .expect("the symdyn binary runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(1),
            "{name}: exit status 1; stderr:\n{stderr}"
        );
        assert!(!stderr.contains("panicked at"), "{name}: {stderr}");
        assert_eq!(
            stderr.lines().count(),
            1,
            "{name}: one line on stderr:\n{stderr}"
        );
        let prefix = format!("error: {file}: {element}");
        assert!(
            stderr.starts_with(&prefix),
            "{name}: starts with `{prefix}`:\n{stderr}"
        );
        assert!(
            stderr.contains(phrase),
            "{name}: mentions `{phrase}`:\n{stderr}"
        );
    }
}

/// `symdyn info` on an MJCF file works like on a URDF.
#[test]
fn the_cli_reads_mjcf() {
    let twin = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mjcf_small/ur5e_like.xml");
    let out = Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(["info", &twin.display().to_string()])
        .output()
        .expect("the symdyn binary runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A file's `<option gravity>` is not what the dynamics use: it is warned
/// about, naming the flag that applies it; MuJoCo's default is not.
#[test]
fn a_non_default_gravity_is_warned_about() {
    let xml = |option: &str| {
        format!(
            r#"<mujoco>{option}<worldbody><body name="a"><joint name="j" axis="0 1 0"/>
               <inertial pos="0 0 0" mass="1" diaginertia="0.1 0.1 0.1"/></body></worldbody></mujoco>"#
        )
    };
    let moon = Model::from_mjcf_str(&xml(r#"<option gravity="0 0 -1.62"/>"#), "moon.xml").unwrap();
    let w: Vec<String> = moon.warnings().iter().map(|w| w.to_string()).collect();
    assert!(
        w.iter()
            .any(|w| w.contains("<option gravity>") && w.contains("--gravity 0 0 -1.62")),
        "{w:?}"
    );
    for option in ["", r#"<option gravity="0 0 -9.81"/>"#] {
        let earth = Model::from_mjcf_str(&xml(option), "earth.xml").unwrap();
        assert!(
            earth
                .warnings()
                .iter()
                .all(|w| !w.to_string().contains("gravity")),
            "{:?}",
            earth.warnings()
        );
    }
}
