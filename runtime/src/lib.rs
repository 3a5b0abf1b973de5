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
//!
//! ## Features and `#![no_std]`
//!
//! - `std` (default): the [`Model`] and URDF loading (symdyn-model's `std`),
//!   [`GenericRobot`] and the generic algorithms over a model
//!   ([`kinematics`], [`rnea`], [`crba`], [`coriolis`], [`forward_dynamics`],
//!   [`energy`]), and [`floating`], the same algorithms for any joint sizes:
//!   the floating-base reference.
//! - `rayon`: [`batch::par_eval`], batched evaluation in parallel chunks.
//! - `alloc` (implied by `std`): what needs a heap, [`trajectory::JointPath`]
//!   and [`trajectory::solve_path`], [`simulate::Simulator::record`], and
//!   [`reach`], which finds the nearest drawable circle.
//!
//! Without them (`default-features = false`) the crate is `#![no_std]` and
//! needs nothing but `core`: the robot traits, the floating-base manifold
//! ([`free_flyer`]: `integrate`, `difference`), [`impl_generated_robot!`], IK
//! ([`ik`], [`so3`]), controllers ([`control`]), the integrators
//! ([`simulate`]) and the Cartesian paths of [`trajectory`] run on generated
//! robots in firmware (`examples/user-crate` is such a crate).

#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(all(feature = "alloc", not(feature = "std")))]
extern crate alloc;

pub mod adapter;
pub mod batch;
pub mod control;
#[cfg(feature = "std")]
pub mod coriolis;
#[cfg(feature = "std")]
pub mod crba;
#[cfg(feature = "std")]
pub mod energy;
#[cfg(feature = "std")]
pub mod floating;
#[cfg(feature = "std")]
pub mod forward_dynamics;
pub mod free_flyer;
#[cfg(feature = "std")]
pub mod generic;
#[cfg(feature = "std")]
pub mod identify;
pub mod ik;
#[cfg(feature = "std")]
pub mod ilqr;
#[cfg(feature = "std")]
pub mod kinematics;
pub mod linearize;
#[cfg(not(feature = "std"))]
mod math;
#[cfg(feature = "alloc")]
pub mod reach;
#[cfg(feature = "std")]
pub mod rnea;
#[cfg(feature = "std")]
pub mod rnea_derivatives;
pub mod robot;
pub mod simulate;
pub mod so3;
pub mod trajectory;

/// The linear algebra of the traits (`JointVector` is an `SVector`,
/// `RigidTransform` holds a `Matrix3` and a `Vector3`), for building targets.
pub use nalgebra;
/// The robot model this crate's algorithms run on (re-exported `symdyn-model`;
/// without `std`, its `core`-only part: transforms, inertias, spatial algebra).
pub use symdyn_model as model;
pub use symdyn_model::spatial;
/// Random robots for property tests (re-exported `symdyn_model::testing`).
#[cfg(feature = "testing")]
pub use symdyn_model::{dispatch_dof, dispatch_floating, testing};

#[cfg(feature = "std")]
pub use coriolis::{christoffel, coriolis_matrix};
#[cfg(feature = "std")]
pub use crba::crba;
#[cfg(feature = "std")]
pub use energy::{kinetic_energy, potential_energy};
#[cfg(feature = "std")]
pub use forward_dynamics::{ForwardDynamicsError, forward_dynamics, try_forward_dynamics};
#[cfg(feature = "std")]
pub use generic::GenericRobot;
pub use ik::{IkError, IkSolution, IkSolver};
#[cfg(feature = "std")]
pub use rnea::{generalized_gravity, nonlinear_effects, rnea};
pub use robot::{Dynamics, Jacobian, JointMatrix, JointVector, Kinematics, Real};
#[cfg(feature = "std")]
pub use symdyn_model::{Base, Joint, JointKind, LinkFrame, Model, ModelError, ModelErrorKind};
pub use symdyn_model::{Force, Inertia, Motion, RigidTransform, SpatialInertia};
