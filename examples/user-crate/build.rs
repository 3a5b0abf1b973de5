// build.rs: the Builder writes $OUT_DIR/<module>.rs for each module.
use symdyn_codegen::{Builder, Function};

fn main() {
    // Every function (the default), as the README shows it.
    symdyn_codegen::Builder::new("scara.urdf")
        .module_name("scara")
        .no_std(true)
        .generate()
        .unwrap_or_else(|e| panic!("{e}"));

    // The other forms of `impl_generated_robot!`, one module each.
    let generate = |builder: Builder| {
        builder
            .no_std(true)
            .generate()
            .unwrap_or_else(|e| panic!("{e}"));
    };
    // FK and Jacobians only: `kinematics_only`.
    generate(
        Builder::new("scara.urdf")
            .module_name("scara_kinematics")
            .kinematics_only(),
    );
    // Without the n³ functions, as for a long chain: `skip [christoffel, coriolis_matrix]`.
    generate(
        Builder::new("scara.urdf")
            .module_name("scara_lean")
            .skip(Function::Christoffel)
            .skip(Function::CoriolisMatrix),
    );
    // Inverse dynamics alone among M, C, g, FD, T (all derived from it),
    // and fk_jacobian alone among the kinematics.
    let mut from_id = Builder::new("scara.urdf").module_name("scara_from_id");
    for f in [
        Function::Fk,
        Function::Jacobian,
        Function::MassMatrix,
        Function::Christoffel,
        Function::CoriolisMatrix,
        Function::Gravity,
        Function::ForwardDynamics,
        Function::KineticEnergy,
    ] {
        from_id = from_id.skip(f);
    }
    generate(from_id);
    // No inverse dynamics (derived from M, C and g), no fk_jacobian.
    generate(
        Builder::new("scara.urdf")
            .module_name("scara_no_id")
            .skip(Function::InverseDynamics)
            .skip(Function::FkJacobian),
    );
}
