//! Regenerates the bundled robots' modules into OUT_DIR on every build in
//! which a URDF (or the generator) changed.

/// (URDF stem, tip links; empty = the single leaf).
const ROBOTS: &[(&str, &[&str])] = &[
    ("planar2r", &[]),
    ("ur5e", &[]),
    ("panda", &[]),
    ("awkward", &["tip_left", "tip_right"]),
];

fn main() {
    for (name, tips) in ROBOTS {
        let mut builder =
            symdyn_codegen::Builder::new(format!("robots/{name}.urdf")).module_name(name);
        for tip in *tips {
            builder = builder.tip(tip);
        }
        if let Err(e) = builder.generate() {
            // A build script reports through its exit status; the message names the file.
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
    // four feet as tips.
    let mut quadruped = symdyn_codegen::Builder::new("robots/quadruped.urdf")
        .module_name("quadruped")
        .floating_base(true);
    for foot in ["FR_foot", "FL_foot", "RR_foot", "RL_foot"] {
        quadruped = quadruped.tip(foot);
    }
    if let Err(e) = quadruped.generate() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
    println!("cargo:rerun-if-changed=build.rs");
}
