//! Regenerates the bundled robots' modules into OUT_DIR on every build in
//! which a URDF (or the generator) changed.

/// (URDF stem, tip links; empty = the single leaf).
const ROBOTS: &[(&str, &[&str])] = &[
    ("planar2r", &[]),
    ("ur5e", &[]),
    ("panda", &[]),
    ("awkward", &["tip_left", "tip_right"]),
    ("hobby5", &["tool"]),
];

fn main() {
    for (name, tips) in ROBOTS {
        // The arms with the derivatives: the runtime's `linearize` (iLQR, MPC)
        // runs on them. (awkward's would double its module, to 48 k lines.)
        let mut builder = symdyn_codegen::Builder::new(format!("robots/{name}.urdf"))
            .module_name(name)
            .derivatives(matches!(*name, "planar2r" | "ur5e" | "panda"));
        for tip in *tips {
            builder = builder.tip(tip);
        }
        if let Err(e) = builder.generate() {
            // A build script reports through its exit status; the message names the file.
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
    // The UR5e and the Panda again with a 4-lane `batch` of the default
    // functions (`symdyn eval`, `runtime::batch`): a module of their own, so
    // that options of the bundled modules (derivatives) are not batched too,
    // which would only add compile time.
    for name in ["ur5e", "panda"] {
        if let Err(e) = symdyn_codegen::Builder::new(format!("robots/{name}.urdf"))
            .module_name(&format!("{name}_lanes"))
            .lanes(4)
            .generate()
        {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
    // The same UR5e with every function split into parts of at most 64
    // statements: tests check it is bit-identical to the unsplit module, which
    // exercises the splitting that large robots rely on.
    if let Err(e) = symdyn_codegen::Builder::new("robots/ur5e.urdf")
        .module_name("ur5e_split")
        .max_statements(64)
        .generate()
    {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
    // The quadruped on a floating base (a free-flyer at the trunk), with the
    // four feet as tips and the derivatives (about 6 s more CPU to compile:
    // 9.4 s against 3.0 s for the module alone, BENCHMARKS.md).
    let mut quadruped = symdyn_codegen::Builder::new("robots/quadruped.urdf")
        .module_name("quadruped")
        .floating_base(true)
        .derivatives(true);
    for foot in ["FR_foot", "FL_foot", "RR_foot", "RL_foot"] {
        quadruped = quadruped.tip(foot);
    }
    if let Err(e) = quadruped.generate() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
    println!("cargo:rerun-if-changed=build.rs");
}
