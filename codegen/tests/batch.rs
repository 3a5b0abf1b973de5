//! The `batch` submodule's interface: what `Options::lanes` emits and refuses.
//! (Lane-for-lane equality with the scalar functions is checked on compiled
//! code: tests/batch.rs at the workspace root.)

use std::path::Path;

use symdyn_codegen::{GenerateErrorKind, Options, generate};
use symdyn_model::Model;

fn model(name: &str) -> Model {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/robots");
    Model::from_urdf_file(robots.join(format!("{name}.urdf"))).unwrap()
}

#[test]
fn lanes_add_a_batch_module_with_every_function_and_leave_the_scalar_part_alone() {
    let m = model("awkward");
    let tips = vec!["tip_left".to_string(), "tip_right".to_string()];
    let plain = generate(
        &m,
        &Options {
            tips: tips.clone(),
            parameters: true,
            derivatives: true,
            ..Options::default()
        },
    )
    .unwrap();
    let batched = generate(
        &m,
        &Options {
            tips,
            parameters: true,
            derivatives: true,
            lanes: Some(4),
            ..Options::default()
        },
    )
    .unwrap();
    if let Some(dir) = std::env::var_os("SYMDYN_BATCH_DUMP") {
        std::fs::write(Path::new(&dir).join("awkward_l4.rs"), &batched.source).unwrap();
    }
    let (scalar, batch) = batched
        .source
        .split_once("pub mod batch {")
        .expect("a batch module");
    // The scalar part is the plain module's, after one more header line.
    let header = "// Batched: module `batch`, 4 lanes (structure of arrays)\n";
    assert!(scalar.contains(header));
    assert!(
        batched
            .source
            .replacen(header, "", 1)
            .starts_with(&plain.source)
    );
    assert!(batch.contains("pub const LANES: usize = 4;"));
    for f in &plain.functions {
        assert!(
            batch.contains(&format!("pub fn {}(", f.name)),
            "batch::{} missing",
            f.name
        );
    }
    // Signatures, whitespace aside (prettyplease wraps long ones).
    let squash = |s: &str| s.split_whitespace().collect::<String>();
    let flat = squash(batch);
    for sig in [
        "pub fn fk(q: &[[f64; LANES]; DOF]) -> [[[f64; LANES]; 4]; 4]",
        "pub fn inverse_dynamics(q: &[[f64; LANES]; DOF], qd: &[[f64; LANES]; DOF], qdd: &[[f64; LANES]; DOF],) -> [[f64; LANES]; DOF]",
        "pub fn kinetic_energy(q: &[[f64; LANES]; DOF], qd: &[[f64; LANES]; DOF],) -> [f64; LANES]",
        "pub fn fk_jacobian(q: &[[f64; LANES]; DOF]",
    ] {
        assert!(flat.contains(&squash(sig)), "{sig}");
    }
    assert!(!batched.source.contains("unsafe"));
}

#[test]
fn other_lane_counts_are_refused_naming_the_option() {
    let m = model("planar2r");
    for l in [0, 1, 3, 16] {
        let e = generate(
            &m,
            &Options {
                lanes: Some(l),
                ..Options::default()
            },
        )
        .unwrap_err();
        assert_eq!(e.kind, GenerateErrorKind::InvalidOption);
        assert_eq!(e.element, "option lanes");
        assert!(e.to_string().contains("2, 4 or 8"), "{e}");
    }
}
