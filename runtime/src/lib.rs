//! # symdyn-runtime
//!
//! The run-time half of symdyn: the robot [`Model`] loaded from URDF, the
//! [`Kinematics`] and [`Dynamics`] traits that generated robots and the
//! generic [`GenericRobot`] both implement, and the generic numeric
//! algorithms that serve as baseline and cross-check of the generated code.
//!
//! ```
//! use symdyn_runtime::{GenericRobot, Kinematics, Model};
//! let urdf = r#"<robot name="one">
//!   <link name="base"/><link name="arm"/>
//!   <joint name="j" type="revolute">
//!     <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
//!     <limit lower="-3" upper="3" effort="1" velocity="1"/>
//!   </joint></robot>"#;
//! let model = Model::from_urdf_str(urdf, "<doc>").unwrap();
//! let robot = GenericRobot::<1>::new(model, None).unwrap();
//! let pose = robot.fk(&[0.5].into());
//! assert!((pose.rotation[(1, 0)] - 0.5f64.sin()).abs() < 1e-15);
//! ```

pub mod adapter;
pub mod control;
pub mod coriolis;
pub mod crba;
pub mod energy;
pub mod forward_dynamics;
pub mod generic;
pub mod identify;
pub mod ik;
pub mod kinematics;
pub mod rnea;
pub mod robot;
pub mod simulate;
pub mod so3;
pub mod trajectory;

/// The robot model this crate's algorithms run on (re-exported `symdyn-model`).
pub use symdyn_model as model;
pub use symdyn_model::spatial;
/// Random robots for property tests (re-exported `symdyn_model::testing`).
#[cfg(feature = "testing")]
pub use symdyn_model::{dispatch_dof, testing};

pub use coriolis::{christoffel, coriolis_matrix};
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use forward_dynamics::{ForwardDynamicsError, forward_dynamics, try_forward_dynamics};
pub use generic::GenericRobot;
pub use ik::{IkError, IkSolution, IkSolver};
pub use rnea::{generalized_gravity, nonlinear_effects, rnea};
pub use robot::{Dynamics, Jacobian, JointMatrix, JointVector, Kinematics};
pub use symdyn_model::{
    Force, Inertia, Joint, JointKind, LinkFrame, Model, ModelError, ModelErrorKind, Motion,
    RigidTransform, SpatialInertia,
};
