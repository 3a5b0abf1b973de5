//! Errors name an option in the words of the interface they came through: a
//! build script is told to call `.tip("LINK")`, a library caller to set
//! `Options::tips`, neither to pass `--tip LINK`. The option is data
//! (`GenerateError::remedy`), which each interface words itself.

use symdyn_codegen::{BuildError, Builder, Options, Setting, generate};
use symdyn_model::Model;

fn awkward() -> String {
    format!(
        "{}/../generated/robots/awkward.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn ambiguous_tip_names_the_builder_method() {
    let err = Builder::new(awkward()).generate_source().unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, BuildError::Generate(_)), "{err:?}");
    assert!(text.contains("Builder::tip(\"LINK\")"), "{text}");
    assert!(text.contains("tip_left, tip_right"), "{text}");
    assert!(!text.contains("--tip"), "{text}");
}

#[test]
fn massless_robot_names_kinematics_only_method() {
    let (_dir, urdf) = massless();
    let text = Builder::new(&urdf)
        .generate_source()
        .unwrap_err()
        .to_string();
    assert!(text.contains("Builder::kinematics_only()"), "{text}");
    assert!(!text.contains("--kinematics-only"), "{text}");
    // And the Builder method that the message names does work.
    assert!(
        Builder::new(&urdf)
            .kinematics_only()
            .generate_source()
            .is_ok()
    );
}

#[test]
fn zero_max_statements_is_refused() {
    let err = Builder::new(awkward())
        .tip("tip_left")
        .max_statements(0)
        .generate_source()
        .unwrap_err();
    assert!(
        err.to_string()
            .starts_with("Builder::max_statements: must be at least 1"),
        "{err}"
    );
}

/// `generate` (what build scripts call) checks the settings as
/// `generate_source` does, and writes nothing when they are refused.
#[test]
fn zero_max_statements_is_refused_by_generate_too() {
    let out = tempfile::tempdir().unwrap();
    let err = Builder::new(awkward())
        .tip("tip_left")
        .max_statements(0)
        .out_dir(out.path())
        .emit_rerun_if_changed(false)
        .generate()
        .unwrap_err();
    assert!(matches!(err, BuildError::InvalidSetting(..)), "{err:?}");
    assert!(
        err.to_string()
            .starts_with("Builder::max_statements: must be at least 1"),
        "{err}"
    );
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
}

/// Through `generate`, errors are worded for the Builder as through
/// `generate_source`.
#[test]
fn generate_words_errors_for_the_builder() {
    let out = tempfile::tempdir().unwrap();
    let text = Builder::new(awkward())
        .out_dir(out.path())
        .emit_rerun_if_changed(false)
        .generate()
        .unwrap_err()
        .to_string();
    assert!(text.contains("Builder::tip(\"LINK\")"), "{text}");
    assert!(!text.contains("--tip"), "{text}");
}

fn massless() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("bare.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="bare"><link name="base"/><link name="a"/>
           <joint name="j" type="revolute"><parent link="base"/><child link="a"/>
           <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    )
    .unwrap();
    (dir, urdf)
}

/// Through the library, the same errors name the `Options` field, and any
/// interface can word the option its own way.
#[test]
fn library_errors_name_the_options_field() {
    let model = Model::from_urdf_file(awkward()).unwrap();
    let err = generate(&model, &Options::default()).unwrap_err();
    assert_eq!(err.remedy.as_ref().map(|r| r.setting), Some(Setting::Tips));
    let text = err.to_string();
    assert!(
        text.contains("name the tip (Options::tips), one of: tip_left, tip_right"),
        "{text}"
    );
    assert!(
        !text.contains("--tip") && !text.contains("Builder::"),
        "{text}"
    );
    let flags = |s: Setting| match s {
        Setting::Tips => "--tip LINK",
        _ => "?",
    };
    let shown = err.worded(flags).to_string();
    assert!(
        shown.ends_with("name the tip (--tip LINK), one of: tip_left, tip_right"),
        "{shown}"
    );

    let (_dir, urdf) = massless();
    let model = Model::from_urdf_file(&urdf).unwrap();
    let err = generate(&model, &Options::default()).unwrap_err();
    assert_eq!(
        err.remedy.as_ref().map(|r| r.setting),
        Some(Setting::Dynamics)
    );
    let text = err.to_string();
    assert!(
        text.ends_with("generate kinematics only (Options::dynamics = false)"),
        "{text}"
    );
}

/// The library refuses the values that the Builder refuses, naming the option.
#[test]
fn library_refuses_zero_max_statements() {
    let model = Model::from_urdf_file(awkward()).unwrap();
    let opts = Options {
        tips: vec!["tip_left".into()],
        max_statements: 0,
        ..Options::default()
    };
    let err = generate(&model, &opts).unwrap_err();
    assert_eq!(err.element, "option max_statements");
    assert!(err.problem.starts_with("must be at least 1"), "{err}");
}
