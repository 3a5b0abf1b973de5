//! Adding a generated function is one table entry plus its builder: here a
//! `total_mass()` defined outside the crate's table, emitted with
//! `generate_with`, checked against the model and compiled.

use std::path::Path;
use std::process::Command;

use symdyn_codegen::{
    Arg, Function, FunctionDef, Needs, Options, Scope, generate, generate_with, lower_with,
};
use symdyn_model::Model;

/// The entry: a robot-wide function of no arguments returning an `f64`.
const TOTAL_MASS: FunctionDef = FunctionDef {
    name: "total_mass",
    scope: Scope::Robot,
    needs: Needs::Dynamics,
    args: &[],
    shape: &[&[]],
    doc: &[" Total mass of the moving bodies, kg."],
    // The builder: the masses through the one inertial-parameter accessor.
    build: |l, _tip| {
        let masses: Vec<_> = (0..l.sm.model.bodies())
            .map(|b| l.sm.inertia(b).mass.0)
            .collect();
        Ok(vec![l.sm.g.sum(masses)])
    },
};

/// A per-tip entry with an argument: the tip's x coordinate in the base frame.
const TIP_X: FunctionDef = FunctionDef {
    name: "tip_x",
    scope: Scope::Tip,
    needs: Needs::Kinematics,
    args: &[Arg::Q],
    shape: &[&[]],
    doc: &[" x coordinate of {tip} in the base frame, m."],
    build: |l, tip| Ok(vec![l.fk(tip)[0][3]]),
};

fn robot(name: &str) -> Model {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/robots");
    Model::from_urdf_file(dir.join(format!("{name}.urdf"))).unwrap()
}

#[test]
fn extra_functions_are_emitted_evaluated_and_leave_the_rest_unchanged() {
    for name in ["planar2r", "ur5e", "panda"] {
        let model = robot(name);
        let opts = Options::default();
        let extra = [TOTAL_MASS, TIP_X];
        let lowered = lower_with(&model, &opts, &extra).unwrap();

        let mass = lowered.eval("total_mass", &[]).unwrap()[0];
        let expected: f64 = model.joints.iter().map(|j| j.inertia.mass).sum();
        assert!((mass - expected).abs() <= 1e-12 * expected, "{name}");
        let q: Vec<f64> = (0..model.nq()).map(|k| 0.3 - 0.2 * k as f64).collect();
        let fk = lowered.eval("fk", &[&q]).unwrap();
        let x = lowered.eval("tip_x", &[&q]).unwrap()[0];
        assert_eq!(x, fk[3], "{name}: row 0, column 3 of the pose");

        let with = generate_with(&model, &opts, &extra).unwrap();
        assert!(with.source.contains("pub fn total_mass() -> f64"));
        assert!(with.source.contains("pub fn tip_x(q: &[f64; DOF]) -> f64"));
        // Per-tip extras follow the table's per-tip functions, robot-wide
        // ones come last; the table's functions are the same code as without.
        let plain = generate(&model, &opts).unwrap();
        let names: Vec<&str> = with.functions.iter().map(|f| f.name.as_str()).collect();
        let mut expected: Vec<&str> = Function::ALL
            .iter()
            .filter(|f| f.def().needs.met(&model, &opts))
            .map(|f| f.name())
            .collect();
        expected.insert(3, "tip_x");
        expected.push("total_mass");
        assert_eq!(names, expected, "{name}");
        for f in &plain.functions {
            let w = with.functions.iter().find(|w| w.name == f.name).unwrap();
            assert_eq!(
                (w.ops, w.statements),
                (f.ops, f.statements),
                "{name}: {}",
                f.name
            );
        }
    }
}

#[test]
fn a_module_with_an_extra_function_compiles() {
    let model = robot("planar2r");
    let module = generate_with(&model, &Options::default(), &[TOTAL_MASS]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("planar2r.rs");
    std::fs::write(&src, &module.source).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = Command::new(rustc)
        .args(["--edition", "2021", "--crate-type", "lib", "-D", "warnings"])
        .arg("--out-dir")
        .arg(dir.path())
        .arg(&src)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
