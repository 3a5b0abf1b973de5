//! Shared helpers of the integration tests.
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use symdyn::runtime::{JointVector, Kinematics};

/// The seeded generator every test uses.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A random configuration inside the limits (unbounded joints: [−π, π]).
pub fn random_q<const N: usize, R: Kinematics<N>>(
    robot: &R,
    rng: &mut ChaCha8Rng,
) -> JointVector<N> {
    let (lo, hi) = (robot.q_min(), robot.q_max());
    JointVector::from_fn(|i, _| {
        let a = if lo[i].is_finite() {
            lo[i]
        } else {
            -std::f64::consts::PI
        };
        let b = if hi[i].is_finite() {
            hi[i]
        } else {
            std::f64::consts::PI
        };
        rng.random_range(a..=b)
    })
}

/// A random vector with entries in [−s, s].
pub fn random_vec<const N: usize>(s: f64, rng: &mut ChaCha8Rng) -> JointVector<N> {
    JointVector::from_fn(|_, _| rng.random_range(-s..=s))
}

/// Path of a bundled URDF.
pub fn urdf(name: &str) -> String {
    format!(
        "{}/generated/robots/{name}.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// Largest absolute entry-wise difference, relative to max(1, largest entry).
pub fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// Runs the `symdyn` binary with `args`.
pub fn symdyn(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_symdyn"))
        .args(args)
        .output()
        .expect("the symdyn binary runs")
}

/// A command's output as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Type-checks `src` as a crate of its own, the way a user's build would see
/// a generated module: `rustc --edition 2021 --crate-type lib -D warnings
/// --emit metadata`, the file written as `name` in a temporary directory.
/// `Err` with rustc's output when it fails or warns.
pub fn rustc_check(name: &str, src: &str) -> Result<(), String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let file = dir.path().join(name);
    std::fs::write(&file, src).map_err(|e| e.to_string())?;
    let out = std::process::Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .args([
            "--edition",
            "2021",
            "--crate-type",
            "lib",
            "-D",
            "warnings",
            "--emit",
            "metadata",
        ])
        .arg(&file)
        .current_dir(dir.path())
        .output()
        .map_err(|e| format!("rustc did not run: {e}"))?;
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    if !out.status.success() || stderr.contains("warning") {
        return Err(stderr);
    }
    Ok(())
}

/// The `libm` rlib cargo built for this test crate (a dev-dependency).
pub fn libm_rlib() -> (std::path::PathBuf, std::path::PathBuf) {
    let deps = std::env::current_exe()
        .unwrap()
        .parent()
        .unwrap()
        .to_path_buf();
    let rlib = std::fs::read_dir(&deps)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| {
            let n = p.file_name().unwrap().to_string_lossy();
            n.starts_with("liblibm-") && n.ends_with(".rlib")
        })
        .expect("libm rlib next to the test binary (libm is a dev-dependency)");
    (rlib, deps)
}
