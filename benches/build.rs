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
    // The quadruped and the humanoid on a floating base, for benches/floating.rs
    // (the quadruped's module is also the bundled one; the humanoid's is
    // generated here only, to keep its compile time out of the test suite).
    let floating: [(&str, &[&str]); 2] = [
        ("quadruped", &["FR_foot", "FL_foot", "RR_foot", "RL_foot"]),
        (
            "humanoid",
            &["left_ankle_pitch_link", "right_ankle_pitch_link"],
        ),
    ];
    for (name, feet) in floating {
        let mut builder = symdyn_codegen::Builder::new(format!("../generated/robots/{name}.urdf"))
            .module_name(&format!("{name}_floating"))
            .floating_base(true);
        for foot in feet {
            builder = builder.tip(foot);
        }
        if let Err(e) = builder.generate() {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
