//! The batched functions compile to packed vector instructions: the UR5e's
//! 8-lane module, built by rustc for an AVX-512 target (`x86-64-v4`, as
//! `-C target-cpu=native` is on this machine), disassembled with objdump;
//! in every `batch::` function the floating-point arithmetic must be mostly
//! packed (`vmulpd`/`vaddpd`/`vsubpd`/`vdivpd`/`vsqrtpd`/`vfmadd…pd` on ymm or
//! zmm registers) rather than scalar (`…sd`). Skipped, with a message, without objdump or
//! on a host that is not x86-64.

use std::process::Command;

use symdyn::codegen::{Function, Options, generate};
use symdyn::runtime::Model;

/// Packed and scalar double-precision arithmetic in one function's disassembly.
#[derive(Debug, Default, Clone, Copy)]
struct Counts {
    packed: usize,
    scalar: usize,
}

fn count(lines: &[&str]) -> Counts {
    let mut c = Counts::default();
    for l in lines {
        let Some(op) = l.split_whitespace().nth(1) else {
            continue;
        };
        let arith = [
            "add", "sub", "mul", "div", "sqrt", "fmadd", "fmsub", "fnmadd", "fnmsub",
        ];
        let base = op.trim_start_matches('v');
        let is = |suffix: &str| {
            base.ends_with(suffix)
                && arith.iter().any(|a| {
                    base.starts_with(a)
                        && base[a.len()..]
                            .trim_end_matches(suffix)
                            .chars()
                            .all(|ch| ch.is_ascii_digit())
                })
        };
        if is("pd") && (l.contains("%ymm") || l.contains("%zmm")) {
            c.packed += 1;
        } else if is("sd") {
            c.scalar += 1;
        }
    }
    c
}

#[test]
fn batched_functions_use_packed_vector_instructions() {
    if !cfg!(target_arch = "x86_64") {
        eprintln!("skipped: not an x86-64 host");
        return;
    }
    if Command::new("objdump").arg("--version").output().is_err() {
        eprintln!("skipped: objdump not found (install binutils to run this check)");
        return;
    }
    let model = Model::from_urdf_file(format!(
        "{}/generated/robots/ur5e.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let opts = Options {
        lanes: Some(8),
        // Γ and C are the same code as M, n³ of it: compile time only.
        skip: vec![Function::Christoffel, Function::CoriolisMatrix],
        ..Options::default()
    };
    let source = generate(&model, &opts).unwrap().source;
    let dir = tempfile::tempdir().unwrap();
    // `#[inline]` functions are only emitted where used: export one wrapper each.
    let wrappers = "
pub fn fk(q: &[[f64; 8]; 6]) -> [[[f64; 8]; 4]; 4] { ur5e::batch::fk(q) }
pub fn jacobian(q: &[[f64; 8]; 6]) -> [[[f64; 8]; 6]; 6] { ur5e::batch::jacobian(q) }
pub fn mass_matrix(q: &[[f64; 8]; 6]) -> [[[f64; 8]; 6]; 6] { ur5e::batch::mass_matrix(q) }
pub fn gravity(q: &[[f64; 8]; 6]) -> [[f64; 8]; 6] { ur5e::batch::gravity(q) }
pub fn inverse_dynamics(q: &[[f64; 8]; 6], qd: &[[f64; 8]; 6], qdd: &[[f64; 8]; 6]) -> [[f64; 8]; 6] { ur5e::batch::inverse_dynamics(q, qd, qdd) }
pub fn forward_dynamics(q: &[[f64; 8]; 6], qd: &[[f64; 8]; 6], tau: &[[f64; 8]; 6]) -> [[f64; 8]; 6] { ur5e::batch::forward_dynamics(q, qd, tau) }
";
    std::fs::write(dir.path().join("ur5e.rs"), source).unwrap();
    std::fs::write(
        dir.path().join("lib.rs"),
        format!("#[allow(dead_code)]\nmod ur5e {{ include!(\"ur5e.rs\"); }}\n{wrappers}"),
    )
    .unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc)
        .current_dir(dir.path())
        .args([
            "--edition",
            "2021",
            "--crate-type",
            "lib",
            "-C",
            "opt-level=3",
            "-C",
            "target-cpu=x86-64-v4",
            "--emit",
            "obj=batch.o",
            "lib.rs",
        ])
        .output()
        .expect("rustc runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dump = Command::new("objdump")
        .current_dir(dir.path())
        .args(["-d", "--no-show-raw-insn", "batch.o"])
        .output()
        .expect("objdump runs");
    assert!(dump.status.success());
    let text = String::from_utf8_lossy(&dump.stdout);
    // Split into functions at `<symbol>:` lines.
    let mut functions: Vec<(String, Vec<&str>)> = Vec::new();
    for line in text.lines() {
        if line.ends_with(">:") {
            let name = line[line.find('<').unwrap() + 1..line.len() - 2].to_string();
            functions.push((name, Vec::new()));
        } else if let Some(f) = functions.last_mut() {
            f.1.push(line);
        }
    }
    for f in [
        "fk",
        "jacobian",
        "mass_matrix",
        "gravity",
        "inverse_dynamics",
        "forward_dynamics",
    ] {
        // The wrapper (with everything inlined into it) and any out-of-line parts.
        let mut c = Counts::default();
        for (_, lines) in functions
            .iter()
            .filter(|(name, _)| name.contains(&format!("{}{f}", f.len())) || name == f)
        {
            let k = count(lines);
            c.packed += k.packed;
            c.scalar += k.scalar;
        }
        eprintln!("batch::{f}: {} packed, {} scalar", c.packed, c.scalar);
        // Every statement is a lane loop of 8, which LLVM unrolls and packs
        // again (two ymm instructions: `x86-64-v4` prefers 256-bit vectors).
        // It packs all of FK, J, M, g and ID; in FD (the LDLᵀ solve after
        // the CRBA) it leaves about 10 % scalar (measured: 2514 packed, 260
        // scalar with rustc 1.95). Require at least 80 % packed everywhere.
        assert!(c.packed > 0, "batch::{f}: no packed arithmetic at all");
        assert!(
            c.scalar * 5 <= c.packed + c.scalar,
            "batch::{f}: {} scalar against {} packed instructions",
            c.scalar,
            c.packed
        );
    }
}
