//! A URDF and an MJCF of the same robot give byte-identical generated code.
//!
//! `tests/data/mjcf_small/ur5e_like.xml` (written by `make_ur5e_like.py` in
//! the same directory) is `generated/robots/ur5e.urdf` in MJCF: the same
//! frames (joint origins as body `pos`/`quat`), inertias (`fullinertia`) and
//! position limits. Axis-aligned rotations come out as the same matrices
//! because both readers snap entries within 4 ulps of 0 and ±1. MJCF joints
//! carry no velocity or effort limit that symdyn reads, so the URDF is
//! compared with them not given (0), as the MJCF has them.

use std::path::Path;

use symdyn::codegen::{Options, generate};
use symdyn::model::Model;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The generated source without its header (the leading `//` lines, which
/// name the input file).
fn body(model: &Model) -> String {
    let src = generate(model, &Options::default()).unwrap().source;
    src.lines()
        .skip_while(|l| l.starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn ur5e_from_mjcf_is_ur5e_from_urdf() {
    let urdf_path = root().join("generated/robots/ur5e.urdf");
    let urdf = std::fs::read_to_string(&urdf_path).unwrap();
    let mjcf = Model::from_file(root().join("tests/data/mjcf_small/ur5e_like.xml")).unwrap();
    assert!(mjcf.warnings().is_empty(), "{:?}", mjcf.warnings());

    // Without the velocity and effort limits MJCF does not carry (0 in a
    // URDF `<limit>` means not given): identical.
    let mut bare = String::new();
    for line in urdf.lines() {
        let mut l = line.to_string();
        for attr in ["effort", "velocity"] {
            if let Some(at) = l.find(&format!(" {attr}=\"")) {
                let start = at + attr.len() + 3;
                let end = start + l[start..].find('"').unwrap();
                l.replace_range(start..end, "0");
            }
        }
        bare.push_str(&l);
        bare.push('\n');
    }
    let from_urdf = Model::from_urdf_str(&bare, "ur5e.urdf").unwrap();
    assert_eq!(
        format!("{:?}", from_urdf.joints),
        format!("{:?}", mjcf.joints)
    );
    assert_eq!(
        format!("{:?}", from_urdf.links),
        format!("{:?}", mjcf.links)
    );
    assert_eq!(
        body(&from_urdf),
        body(&mjcf),
        "byte-identical modulo the header"
    );
}
