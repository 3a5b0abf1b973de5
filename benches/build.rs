//! The UR5e and the Panda with every optional function (`--parameters`,
//! `--derivatives`), for `benches/extras.rs` and `benches/pinocchio.rs`; the
//! bundled humanoid (every leaf a tip) and a random 32-joint chain (the
//! scaling study's, `support/random_urdf.rs`, seed 7; written to OUT_DIR so
//! that Pinocchio loads the same file), for `benches/pinocchio.rs`.

#[path = "support/random_urdf.rs"]
#[allow(dead_code)]
mod random_urdf;

fn generate(builder: symdyn_codegen::Builder) {
    if let Err(e) = builder.generate() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn main() {
    for name in ["ur5e", "panda"] {
        generate(
            symdyn_codegen::Builder::new(format!("../generated/robots/{name}.urdf"))
                .module_name(&format!("{name}_extras"))
                .parameters(true)
                .derivatives(true),
        );
    }
    generate(
        symdyn_codegen::Builder::new("../generated/robots/humanoid.urdf")
            .module_name("humanoid")
            .tip("all"),
    );
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR"));
    let chain = random_urdf::random_robot(random_urdf::Shape::Chain, 32, 7);
    let path = out.join("chain32.urdf");
    std::fs::write(&path, &chain.urdf).expect("write chain32.urdf");
    std::fs::write(out.join("chain32.tip"), &chain.tip).expect("write chain32.tip");
    // The Christoffel symbols (32³ outputs) are not compared: Pinocchio has none.
    generate(
        symdyn_codegen::Builder::new(&path)
            .module_name("chain32")
            .tip(&chain.tip)
            .skip(symdyn_codegen::Function::Christoffel),
    );
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=support/random_urdf.rs");
}
