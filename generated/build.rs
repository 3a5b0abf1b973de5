//! Regenerates the bundled robots' modules into OUT_DIR on every build in
//! which a URDF (or the generator) changed.

// The robots and how each is compiled: the crate's own list (src/bundled.rs),
// read here as a module of the build script.
#[allow(dead_code)]
#[path = "src/bundled.rs"]
mod bundled;

fn main() {
    for robot in bundled::BUNDLED.iter().filter(|r| r.compiled) {
        let mut builder = symdyn_codegen::Builder::new(format!("robots/{}", robot.file))
            .module_name(robot.name)
            .floating_base(robot.floating)
            .derivatives(robot.derivatives);
        for tip in robot.tips {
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
    // The UR5e in single precision, with an 8-lane batch (eight f32 fill an
    // AVX2 register): the f32 controllers (`circle --controller-scalar f32`),
    // the tests of f32 against f64 and the f32 benches.
    if let Err(e) = symdyn_codegen::Builder::new("robots/ur5e.urdf")
        .module_name("ur5e_f32")
        .scalar(symdyn_codegen::ScalarType::F32)
        .lanes(8)
        .generate()
    {
        eprintln!("error: {e}");
        std::process::exit(1);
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
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/bundled.rs");
}
