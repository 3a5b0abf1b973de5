//! `f32` modules (`Options::scalar = F32`, `--scalar f32`): every bundled
//! robot's compiles under `#![no_std]` with `-D warnings` and has no `f64`
//! in its text; the UR5e's object code, scalar and 8-lane batch, has no
//! double-precision instruction, and its batch runs on packed single
//! precision in 256-bit (AVX2) registers. The object-code check is skipped,
//! with a message, without objdump or on a host that is not x86-64.

mod common;

use std::path::Path;
use std::process::Command;

use symdyn::codegen::{Options, ScalarType, generate};
use symdyn::model::Base;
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
}

/// The f32 no_std module of a bundled robot, as the generated crate compiles
/// it (its tips; a floating base for the legged robots; the humanoid, which is
/// not compiled there, with its default options).
fn f32_module(robot: &symdyn::generated::BundledRobot, lanes: Option<usize>) -> String {
    let base = if robot.floating {
        Base::Floating
    } else {
        Base::Fixed
    };
    let model = Model::from_urdf_str_with_base(robot.urdf, robot.file, base).unwrap();
    let mut tips: Vec<String> = robot.tips.iter().map(|t| t.to_string()).collect();
    if tips.is_empty() && model.tip_candidates().len() > 1 {
        tips = vec!["all".into()];
    }
    let opts = Options {
        tips,
        scalar: ScalarType::F32,
        no_std: true,
        derivatives: robot.derivatives,
        lanes,
        ..Options::default()
    };
    generate(&model, &opts).unwrap().source
}

/// Every bundled robot's f32 module, with its derivatives where the bundled
/// module has them, in one `#![no_std]` crate checked by rustc with
/// warnings denied: it compiles on `core` (and `libm` for `sqrtf` where a
/// function takes a square root), and its text never names `f64`.
#[test]
fn every_bundled_robot_compiles_in_f32_under_no_std_without_f64() {
    let dir = tempfile::tempdir().unwrap();
    let mut lib = String::from("#![no_std]\n#![deny(warnings)]\n");
    let mut needs_libm = false;
    for robot in symdyn::generated::BUNDLED {
        let src = f32_module(robot, None);
        assert!(
            !src.contains("f64"),
            "{}: the f32 module names f64 at line {}",
            robot.name,
            src.lines().position(|l| l.contains("f64")).unwrap() + 1
        );
        assert!(src.contains("pub type Scalar = f32;"), "{}", robot.name);
        assert!(!src.contains(".sqrt()") && !src.contains("libm::sqrt("));
        needs_libm |= src.contains("libm::");
        std::fs::write(dir.path().join(format!("{}.rs", robot.name)), &src).unwrap();
        lib.push_str(&format!(
            "#[allow(dead_code)]\npub mod {0} {{ include!(\"{0}.rs\"); }}\n",
            robot.name
        ));
    }
    std::fs::write(dir.path().join("lib.rs"), lib).unwrap();
    let (rlib, deps) = common::libm_rlib();
    let extern_arg = format!("libm={}", rlib.display());
    let dep_arg = format!("dependency={}", deps.display());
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
    args.push("lib.rs");
    rustc(&args, dir.path());
}

/// A mnemonic that computes with or converts to or from `f64` (moves of
/// eight bytes, `movsd`/`movapd`, carry no arithmetic and may move two `f32`s).
fn is_double_precision(op: &str) -> bool {
    let base = op.trim_start_matches('v');
    let arith = [
        "add", "sub", "mul", "div", "sqrt", "min", "max", "fmadd", "fmsub", "fnmadd", "fnmsub",
        "round", "hadd", "hsub",
    ];
    let arithmetic = ["sd", "pd"].iter().any(|suffix| {
        base.ends_with(suffix)
            && arith.iter().any(|a| {
                base.starts_with(a)
                    && base[a.len()..]
                        .trim_end_matches(suffix)
                        .chars()
                        .all(|c| c.is_ascii_digit())
            })
    });
    let compare = ["ucomisd", "comisd", "cmpsd", "cmppd"]
        .iter()
        .any(|c| base.starts_with(c));
    let convert = base.starts_with("cvt") && (base.contains("sd") || base.contains("pd"));
    arithmetic || compare || convert
}

fn is_packed_single(line: &str, op: &str) -> bool {
    let base = op.trim_start_matches('v');
    ["add", "sub", "mul", "div", "sqrt"]
        .iter()
        .any(|a| base.starts_with(a) && base.ends_with("ps"))
        && line.contains("%ymm")
}

#[test]
fn the_f32_object_code_has_no_double_precision_and_its_batch_is_packed() {
    if !cfg!(target_arch = "x86_64") {
        eprintln!("skipped: not an x86-64 host");
        return;
    }
    if Command::new("objdump").arg("--version").output().is_err() {
        eprintln!("skipped: objdump not found (install binutils to run this check)");
        return;
    }
    let ur5e = symdyn::generated::bundled("ur5e").unwrap();
    let source = f32_module(ur5e, Some(8));
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("ur5e.rs"), source).unwrap();
    // `#[inline]` functions are only emitted where used: export one wrapper each.
    let mut wrappers = String::new();
    for (f, args, ret) in [
        ("fk", "q", "[[T; 4]; 4]"),
        ("jacobian", "q", "[[T; 6]; 6]"),
        ("mass_matrix", "q", "[[T; 6]; 6]"),
        ("coriolis_matrix", "q, qd", "[[T; 6]; 6]"),
        ("gravity", "q", "[T; 6]"),
        ("inverse_dynamics", "q, qd, qdd", "[T; 6]"),
        ("forward_dynamics", "q, qd, qdd", "[T; 6]"),
    ] {
        let params: Vec<String> = args.split(", ").map(|a| format!("{a}: &[T; 6]")).collect();
        for (prefix, module, t) in [("", "ur5e", "f32"), ("batch_", "ur5e::batch", "[f32; 8]")] {
            wrappers.push_str(&format!(
                "pub fn {prefix}{f}({}) -> {} {{ {module}::{f}({args}) }}\n",
                params.join(", ").replace('T', t),
                ret.replace('T', t),
            ));
        }
    }
    std::fs::write(
        dir.path().join("lib.rs"),
        format!(
            "#![no_std]\n#[allow(dead_code)]\nmod ur5e {{ include!(\"ur5e.rs\"); }}\n{wrappers}"
        ),
    )
    .unwrap();
    rustc(
        &[
            "--edition",
            "2021",
            "--crate-type",
            "lib",
            "-C",
            "opt-level=3",
            "-C",
            "target-cpu=x86-64-v3",
            "--emit",
            "obj=ur5e.o",
            "lib.rs",
        ],
        dir.path(),
    );
    let dump = Command::new("objdump")
        .current_dir(dir.path())
        .args(["-d", "--no-show-raw-insn", "ur5e.o"])
        .output()
        .expect("objdump runs");
    assert!(dump.status.success());
    let text = String::from_utf8_lossy(&dump.stdout);
    let mut function = String::new();
    let mut packed = 0;
    let mut float_ops = 0;
    let mut batch_ops = 0;
    for line in text.lines() {
        if line.ends_with(">:") {
            function = line[line.find('<').unwrap() + 1..line.len() - 2].to_string();
            continue;
        }
        let Some(op) = line.split_whitespace().nth(1) else {
            continue;
        };
        assert!(
            !is_double_precision(op),
            "double-precision instruction in {function}: {line}"
        );
        let base = op.trim_start_matches('v');
        let single = ["add", "sub", "mul", "div"]
            .iter()
            .any(|a| base.starts_with(a) && (base.ends_with("ss") || base.ends_with("ps")));
        float_ops += usize::from(single);
        if function.contains("batch_") {
            batch_ops += usize::from(single);
            packed += usize::from(is_packed_single(line, op));
        }
    }
    assert!(
        float_ops > 1000,
        "the functions were compiled ({float_ops} f32 operations)"
    );
    // Lane loops of 8 f32 become single ymm instructions; what is left scalar
    // is the lane-wise sincos's shuffling, a few percent.
    assert!(
        packed * 10 >= batch_ops * 9,
        "batch arithmetic mostly packed in ymm: {packed} of {batch_ops}"
    );
}
