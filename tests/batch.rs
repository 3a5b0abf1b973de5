//! Batched functions (`Options::lanes`) against the scalar ones, lane for
//! lane and bit for bit: the batched statements are the scalar statements
//! with every `f64` operation done once per lane (and Rust never fuses a
//! multiply and an add on its own), so there is no tolerance to justify.
//!
//! - the bundled UR5e and Panda (`symdyn::generated::{ur5e_lanes, panda_lanes}`,
//!   4 lanes, compiled with the workspace's release settings, so vectorised)
//!   against the bundled scalar `ur5e`, `panda`: every default function;
//! - one crate compiled with rustc holding the awkward tree (two tips,
//!   prismatic and fixed joints), a gripper with mimic joints (scaled angles),
//!   random trees with the parametric family and the derivatives, 2, 4 and 8
//!   lanes, split functions and the libm trig path: every function of each.

#[path = "common/lanes.rs"]
mod lanes;

use lanes::{Rand, compare, flat, soa};
use symdyn::generated::{panda, panda_lanes, ur5e, ur5e_lanes};

/// One batched function of module `$m` against the scalar one on every lane.
macro_rules! one {
    ($m:ident, $mb:ident, $l:expr, $f:ident($($a:ident / $b:ident),*)) => {{
        let scalar: Vec<Vec<f64>> = (0..$l).map(|k| flat(&$m::$f($(&$a[k]),*))).collect();
        let batch = flat(&$mb::batch::$f($(&$b),*));
        compare(concat!(stringify!($m), "::", stringify!($f)), &batch, &scalar).unwrap();
        1
    }};
}

/// Every batched function of a bundled module against its scalar twin, on
/// `rounds` random batches (q within ±3.5 rad, so every sincos quadrant).
macro_rules! check_bundled {
    ($m:ident, $mb:ident, $rounds:expr) => {{
        const N: usize = $m::DOF;
        const L: usize = $mb::batch::LANES;
        let mut r = Rand(0x5eed_0000 + N as u64);
        let mut checked = 0;
        for _ in 0..$rounds {
            let q: [[f64; N]; L] = r.lanes(3.5);
            let qd: [[f64; N]; L] = r.lanes(2.0);
            let qdd: [[f64; N]; L] = r.lanes(5.0);
            let tau: [[f64; N]; L] = r.lanes(20.0);
            let (qs, qds, qdds, taus) = (soa(&q), soa(&qd), soa(&qdd), soa(&tau));
            checked += one!($m, $mb, L, fk(q / qs));
            checked += one!($m, $mb, L, jacobian(q / qs));
            checked += one!($m, $mb, L, fk_jacobian(q / qs));
            checked += one!($m, $mb, L, mass_matrix(q / qs));
            checked += one!($m, $mb, L, christoffel(q / qs));
            checked += one!($m, $mb, L, coriolis_matrix(q / qs, qd / qds));
            checked += one!($m, $mb, L, gravity(q / qs));
            checked += one!($m, $mb, L, inverse_dynamics(q / qs, qd / qds, qdd / qdds));
            checked += one!($m, $mb, L, forward_dynamics(q / qs, qd / qds, tau / taus));
            checked += one!($m, $mb, L, kinetic_energy(q / qs, qd / qds));
            checked += one!($m, $mb, L, potential_energy(q / qs));
        }
        checked
    }};
}

#[test]
fn bundled_batched_functions_equal_the_scalar_ones_bit_for_bit() {
    assert_eq!(check_bundled!(ur5e, ur5e_lanes, 50), 50 * 11);
    assert_eq!(check_bundled!(panda, panda_lanes, 50), 50 * 11);
}

/// One module of the compiled harness: a model and the options to generate it with.
struct Case {
    label: &'static str,
    model: symdyn::runtime::Model,
    opts: symdyn::codegen::Options,
}

/// The harness's check of one module: every function, `rounds` batches.
fn harness_block(k: usize, case: &Case, rounds: usize) -> String {
    use symdyn::codegen::Arg;
    let lowered = symdyn::codegen::lower(&case.model, &case.opts).unwrap();
    let mut calls = String::new();
    for spec in &lowered.specs {
        let scalar_args: Vec<String> = spec
            .args
            .iter()
            .map(|a| format!("&{}[k]", a.name()))
            .collect();
        let batch_args: Vec<String> = spec
            .args
            .iter()
            .map(|a| format!("&{}s", a.name()))
            .collect();
        calls.push_str(&format!(
            "        let scalar: Vec<Vec<f64>> = (0..L).map(|k| flat(&m::{f}({sa}))).collect();\n\
             \x20       let batch = flat(&m::batch::{f}({ba}));\n\
             \x20       if let Err(e) = compare(\"{label}::{f}\", &batch, &scalar) {{ failures.push(e); }}\n\
             \x20       checked += 1;\n",
            f = spec.name,
            sa = scalar_args.join(", "),
            ba = batch_args.join(", "),
            label = case.label,
        ));
    }
    let uses_params = lowered.specs.iter().any(|s| s.args.contains(&Arg::Params));
    let params = if uses_params {
        // The URDF's parameters, scaled per lane: other inertias, same shapes.
        "        let params: [[f64; 10 * m::BODIES]; L] = std::array::from_fn(|_| {\n\
         \x20           let s = 1.0 + 0.2 * r.sym(1.0);\n\
         \x20           m::PARAMS.map(|p| p * s)\n\
         \x20       });\n\
         \x20       let paramss = soa(&params);\n"
    } else {
        ""
    };
    format!(
        "    {{\n\
         \x20   use m{k} as m;\n\
         \x20   const N: usize = m::DOF;\n\
         \x20   const L: usize = m::batch::LANES;\n\
         \x20   let mut r = Rand({seed});\n\
         \x20   for _ in 0..{rounds} {{\n\
         \x20       let q: [[f64; N]; L] = r.lanes(3.5);\n\
         \x20       let qd: [[f64; N]; L] = r.lanes(2.0);\n\
         \x20       let qdd: [[f64; N]; L] = r.lanes(5.0);\n\
         \x20       let tau: [[f64; N]; L] = r.lanes(20.0);\n\
         \x20       let (qs, qds, qdds, taus) = (soa(&q), soa(&qd), soa(&qdd), soa(&tau));\n\
         \x20       let _ = (&qs, &qds, &qdds, &taus);\n\
         {params}{calls}\
         \x20   }}\n\
         \x20   }}\n",
        seed = 0x1234_5678 + k as u64,
    )
}

/// Awkward (two tips, prismatic, fixed joints), a gripper with mimic joints
/// (scaled angles), random trees with the parametric family, derivatives and
/// split functions, the std trig path, and 2, 4 and 8 lanes: generated,
/// compiled into one program with rustc (unoptimised: IEEE operations give
/// the same bits at every optimisation level, and the bundled robots above
/// check the vectorised build), run; every batched function must
/// equal its scalar twin bit for bit on every lane.
#[test]
fn batched_functions_of_awkward_mimic_and_random_robots_equal_the_scalar_ones() {
    use symdyn::codegen::{Function, Options, generate};
    use symdyn::runtime::Model;
    use symdyn::runtime::testing::{RandomRobotSpec, random_model, rng};

    let bundled = |name: &str| {
        Model::from_urdf_file(format!(
            "{}/generated/robots/{name}.urdf",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
    };
    let data = |name: &str| {
        Model::from_urdf_file(format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
    };
    // Γ and C are straight-line algebra like M, n³ of it, and are checked on
    // the bundled UR5e and Panda: here they would only cost compile time.
    let cubic = vec![Function::Christoffel, Function::CoriolisMatrix];
    let cases = [
        Case {
            label: "awkward",
            model: bundled("awkward"),
            opts: Options {
                tips: vec!["tip_left".into(), "tip_right".into()],
                lanes: Some(4),
                skip: cubic.clone(),
                ..Options::default()
            },
        },
        Case {
            label: "planar2r",
            model: bundled("planar2r"),
            opts: Options {
                lanes: Some(8),
                ..Options::default()
            },
        },
        Case {
            label: "gripper_mimic",
            model: data("gripper_arm.urdf"),
            opts: Options {
                tips: vec!["all".into()],
                lanes: Some(8),
                skip: cubic.clone(),
                ..Options::default()
            },
        },
        Case {
            label: "random_tree_split",
            model: random_model(&mut rng(17), &RandomRobotSpec::tree(3)),
            opts: Options {
                tips: vec!["all".into()],
                lanes: Some(2),
                parameters: true,
                derivatives: true,
                max_statements: 64,
                ..Options::default()
            },
        },
        Case {
            label: "random_chain_std_trig",
            model: random_model(&mut rng(18), &RandomRobotSpec::chain(3)),
            opts: Options {
                lanes: Some(4),
                fast_trig: false,
                parameters: true,
                ..Options::default()
            },
        },
    ];
    let dir = tempfile::tempdir().unwrap();
    let mut main = String::from(
        "#[path = \"lanes.rs\"]\nmod lanes;\nuse lanes::{Rand, compare, flat, soa};\n",
    );
    let mut body = String::new();
    let mut expected = 0;
    const ROUNDS: usize = 8;
    for (k, case) in cases.iter().enumerate() {
        let generated = generate(&case.model, &case.opts).unwrap();
        expected += generated.functions.len() * ROUNDS;
        std::fs::write(dir.path().join(format!("m{k}.rs")), &generated.source).unwrap();
        main.push_str(&format!(
            "#[allow(dead_code)]\nmod m{k} {{ include!(\"m{k}.rs\"); }}\n"
        ));
        body.push_str(&harness_block(k, case, ROUNDS));
    }
    main.push_str(&format!(
        "fn main() {{\n    let mut checked = 0usize;\n    let mut failures: Vec<String> = Vec::new();\n{body}\
         \x20   println!(\"checked {{checked}}\");\n\
         \x20   for f in &failures {{ eprintln!(\"{{f}}\"); }}\n\
         \x20   if !failures.is_empty() {{ std::process::exit(1); }}\n}}\n"
    ));
    std::fs::write(dir.path().join("main.rs"), &main).unwrap();
    std::fs::write(dir.path().join("lanes.rs"), include_str!("common/lanes.rs")).unwrap();
    let exe = dir.path().join("harness");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = std::process::Command::new(rustc)
        .current_dir(dir.path())
        .args(["--edition", "2021", "-C", "opt-level=0", "-o"])
        .arg(&exe)
        .arg("main.rs")
        .output()
        .expect("rustc runs");
    assert!(
        out.status.success(),
        "the harness does not compile:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = std::process::Command::new(&exe)
        .output()
        .expect("the harness runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "batched and scalar differ:\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert_eq!(stdout.trim(), format!("checked {expected}"));
}
