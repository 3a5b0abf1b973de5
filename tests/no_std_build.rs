//! The outside-crate example checked on its own with `bare-metal`: it then
//! defines its own panic handler, which fails to compile if anything in its
//! dependency graph links std. Inside `cargo test --workspace` the other
//! members switch the runtime's `std` feature on, so only a separate build
//! (its own target directory, so as not to wait on this run's lock) sees the
//! no_std path.

use std::path::Path;
use std::process::Command;

#[test]
fn the_user_crate_builds_without_std() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(root)
        .args([
            // `check` is enough: the duplicate `panic_impl` lang item (E0152) is
            // found before code generation.
            "check",
            "--release",
            "-p",
            "symdyn-user-crate-example",
            "--features",
            "bare-metal",
            "--lib",
        ])
        .env("CARGO_TARGET_DIR", root.join("target/bare-metal"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "the bare-metal check failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
