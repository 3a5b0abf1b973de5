//! Ball and planar joints load (the model builder and the generic algorithms
//! take them), but the emitted signatures take one coordinate per velocity:
//! the generator refuses such a model with an error that names the joint,
//! instead of emitting a module that does not compile.

use nalgebra::{Matrix3, Vector3};
use symdyn_codegen::{GenerateErrorKind, Options, generate};
use symdyn_model::{Base, Inertia, JointKind, JointSpec, ModelBuilder, RigidTransform};

#[test]
fn ball_and_planar_joints_are_refused_by_name() {
    for (kind, word) in [
        (JointKind::Spherical, "spherical"),
        (JointKind::Planar, "planar"),
    ] {
        let body = Inertia {
            mass: 1.0,
            com: Vector3::new(0.0, 0.0, 0.2),
            inertia: Matrix3::identity() * 0.01,
        };
        let mut b = ModelBuilder::new("ball.urdf");
        b.add_link("base", Inertia::zero()).unwrap();
        let spec = JointSpec::new("shoulder", kind, Vector3::z());
        b.add_body(
            Some("base".into()),
            RigidTransform::identity(),
            spec,
            "arm",
            body,
        )
        .unwrap();
        let model = b.finish(Base::Fixed).unwrap();
        let err = generate(&model, &Options::default()).unwrap_err();
        assert_eq!(err.kind, GenerateErrorKind::Unsupported);
        let text = err.to_string();
        assert!(
            text.contains("joint \"shoulder\"") && text.contains(word),
            "{text}"
        );
    }
}
