//! The emitted module compiles on its own: `rustc --edition 2021 --crate-type lib`
//! with `-D warnings` and no dependencies, and with the no_std option under
//! `#![no_std]` with only `libm`.

mod common;

use std::path::Path;
use std::process::Command;

use symdyn::codegen::{Options, generate};
use symdyn::runtime::Model;

fn rustc(args: &[&str], dir: &Path) {
    let out = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("rustc runs");
    assert!(
        out.status.success(),
        "rustc {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("warning"), "rustc warned:\n{stderr}");
}

fn module(name: &str, tips: &[&str], no_std: bool) -> String {
    module_with(name, tips, no_std, true)
}

fn module_with(name: &str, tips: &[&str], no_std: bool, fast_trig: bool) -> String {
    let model = Model::from_urdf_file(common::urdf(name)).unwrap();
    let opts = Options {
        tips: tips.iter().map(|t| t.to_string()).collect(),
        no_std,
        fast_trig,
        ..Options::default()
    };
    generate(&model, &opts).unwrap().source
}

#[test]
fn std_module_compiles_standalone_without_warnings() {
    let dir = tempfile::tempdir().unwrap();
    for (name, tips) in [
        ("ur5e", &[][..]),
        ("awkward", &["tip_left", "tip_right"][..]),
    ] {
        let file = dir.path().join(format!("{name}.rs"));
        std::fs::write(&file, module(name, tips, false)).unwrap();
        rustc(
            &[
                "--edition",
                "2021",
                "--crate-type",
                "lib",
                "-D",
                "warnings",
                "--emit",
                "metadata",
                file.to_str().unwrap(),
            ],
            dir.path(),
        );
    }
}

#[test]
fn no_std_module_compiles_under_no_std() {
    let (rlib, deps) = common::libm_rlib();
    let extern_arg = format!("libm={}", rlib.display());
    let dep_arg = format!("dependency={}", deps.display());
    // With the module's own sincos (the default) nothing outside `core` is
    // needed; with fast_trig off, trig comes from libm.
    for (fast_trig, needs_libm) in [(true, false), (false, true)] {
        let dir = tempfile::tempdir().unwrap();
        let src = module_with("panda", &[], true, fast_trig);
        assert!(
            !src.contains(".sin_cos()") && !src.contains(".sqrt()"),
            "no std f64 methods"
        );
        assert_eq!(src.contains("libm::"), needs_libm);
        std::fs::write(dir.path().join("panda.rs"), &src).unwrap();
        let root = dir.path().join("lib.rs");
        std::fs::write(
            &root,
            "#![no_std]\n#![deny(warnings)]\npub mod panda { include!(\"panda.rs\"); }\n",
        )
        .unwrap();
        let mut args = vec![
            "--edition",
            "2021",
            "--crate-type",
            "lib",
            "--emit",
            "metadata",
        ];
        if needs_libm {
            args.extend(["--extern", &extern_arg, "-L", &dep_arg]);
        }
        args.push(root.to_str().unwrap());
        rustc(&args, dir.path());
    }
}

/// No heap, no panicking constructs, no branches on joint values in emitted code.
#[test]
fn emitted_code_has_no_allocation_panics_or_branches() {
    for (name, tips) in [
        ("ur5e", &[][..]),
        ("panda", &[][..]),
        ("awkward", &["tip_left", "tip_right"][..]),
    ] {
        let src = module(name, tips, false);
        for bad in [
            "Vec", "Box", "vec!", "String", "unwrap", "panic!", "expect(", " if ", "match ",
            "loop", "while ", "for ",
        ] {
            let code: String = src
                .lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .collect::<Vec<_>>()
                .join("\n");
            assert!(!code.contains(bad), "{name}: emitted code contains `{bad}`");
        }
    }
}

/// A URDF shaped the way vendors publish it (meshes, transmissions, gazebo
/// tags, massless links) goes through the CLI and the result compiles.
#[test]
fn cli_generates_a_compiling_module_from_a_vendor_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("vendor_ur5e.rs");
    let urdf = format!("{}/tests/data/vendor_ur5e.urdf", env!("CARGO_MANIFEST_DIR"));
    let status = Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args([
            "generate",
            &urdf,
            "--tip",
            "tool0",
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let src = std::fs::read_to_string(&out).unwrap();
    assert!(src.contains("// URDF: vendor_ur5e.urdf"));
    assert!(src.contains("pub const DOF: usize = 6;"));
    rustc(
        &[
            "--edition",
            "2021",
            "--crate-type",
            "lib",
            "-D",
            "warnings",
            "--emit",
            "metadata",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
}

/// A module with a `batch` submodule compiles under `#![no_std]` with
/// `-D warnings`: with the module's own sincos on `core` alone, with libm
/// trig through `libm` (whose sin/cos/sincos the lane type then calls).
#[test]
fn no_std_batched_module_compiles_under_no_std() {
    let (rlib, deps) = common::libm_rlib();
    let extern_arg = format!("libm={}", rlib.display());
    let dep_arg = format!("dependency={}", deps.display());
    for (fast_trig, needs_libm) in [(true, false), (false, true)] {
        let dir = tempfile::tempdir().unwrap();
        let model = Model::from_urdf_file(common::urdf("awkward")).unwrap();
        let opts = Options {
            tips: vec!["tip_left".into(), "tip_right".into()],
            no_std: true,
            fast_trig,
            lanes: Some(4),
            skip: vec![
                symdyn::codegen::Function::Christoffel,
                symdyn::codegen::Function::CoriolisMatrix,
            ],
            ..Options::default()
        };
        let src = generate(&model, &opts).unwrap().source;
        assert!(src.contains("pub mod batch {"));
        assert_eq!(src.contains("libm::"), needs_libm);
        std::fs::write(dir.path().join("awkward.rs"), &src).unwrap();
        let root = dir.path().join("lib.rs");
        std::fs::write(
            &root,
            "#![no_std]\n#![deny(warnings)]\npub mod awkward { include!(\"awkward.rs\"); }\n",
        )
        .unwrap();
        let mut args = vec![
            "--edition",
            "2021",
            "--crate-type",
            "lib",
            "--emit",
            "metadata",
        ];
        if needs_libm {
            args.extend(["--extern", &extern_arg, "-L", &dep_arg]);
        }
        args.push(root.to_str().unwrap());
        rustc(&args, dir.path());
    }
}
