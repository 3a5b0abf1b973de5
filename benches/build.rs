//! The UR5e and the Panda with every optional function (`--parameters`,
//! `--derivatives`), for `benches/extras.rs`.

fn main() {
    for name in ["ur5e", "panda"] {
        let result = symdyn_codegen::Builder::new(format!("../generated/robots/{name}.urdf"))
            .module_name(&format!("{name}_extras"))
            .parameters(true)
            .derivatives(true)
            .generate();
        if let Err(e) = result {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
